"""Levant's quasi-continuous high-order sliding-mode controller of any order r: (1.41)-(1.44)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.controllers.base import Controller
from slidingmode.controllers.tuning import (
    Bounds,
    Condition,
    condition,
    given_bounds,
    warn_unmet_given,
)
from slidingmode.errors import ParameterError
from slidingmode.numerics import sign
from slidingmode.registry import register

# beta_1, ..., beta_{r-1} of Levant (2005b) for r <= 3; (1.43)-(1.44) leave them free.
DEFAULT_BETAS = {1: (), 2: (1.0,), 3: (1.0, 2.0)}


@compiled
def quasi_continuous_core(t, s, p, st, info, u):
    """u = -alpha psi_{r-1,r}(sigma, ..., sigma^(r-1)) by the recursion (1.41)-(1.42).

    params: ``(alpha, r, beta_1, ..., beta_{r-1})``; info: ``(psi, N)`` with
    ``psi = psi_{r-1,r}`` and ``N = N_{r-1,r}``. ``psi = 0`` where ``N = 0``
    (then ``phi = 0`` too): the control is continuous except at the origin.
    """
    alpha = p[0]
    r = int(p[1])
    phi = s[0]
    N = abs(s[0])
    psi = sign(s[0])
    for i in range(1, r):
        Np = N ** ((r - i) / (r - i + 1.0))
        beta = p[1 + i]
        phi = s[i] + beta * Np * psi
        N = abs(s[i]) + beta * Np
        psi = phi / N if N > 0.0 else 0.0
    u[0] = -alpha * psi
    info[0] = psi
    info[1] = N


@register("controller", "quasi-continuous")
class QuasiContinuous(Controller):
    """Quasi-continuous r-sliding controller (Levant 2005b), any order r: (1.41)-(1.44).

    For ``sigma^(r) = a + b u`` (1.39)-(1.40), with the recursion (1.41)::

        phi_0 = sigma, N_0 = |sigma|, psi_0 = sign(sigma)
        phi_i = sigma^(i) + beta_i N_{i-1}^((r-i)/(r-i+1)) psi_{i-1}
        N_i   = |sigma^(i)| + beta_i N_{i-1}^((r-i)/(r-i+1))
        psi_i = phi_i / N_i,                    i = 1, ..., r-1
        u     = -alpha psi_{r-1}                                   (1.42)

    which gives (1.43) for r = 2 and (1.44) for r = 3.

    Parameters
    ----------
    Te : float
        Sampling period (s), > 0.
    alpha : float
        Gain, > 0; "large enough depending on a_M, b_m, b_M" (Section 1.3.2).
    r : int
        Sliding order = relative degree of sigma, >= 1. The controller reads
        ``sigma, sigma', ..., sigma^(r-1)``.
    beta : sequence of r - 1 floats, optional
        beta_1, ..., beta_{r-1}, each > 0. Defaults for r <= 3 are Levant's
        (2005b) tested values: ``(1,)`` for r = 2, ``(1, 2)`` for r = 3.
    a_M, b_m : float, optional
        Bounds (1.40); when given, an unmet condition of :meth:`conditions`
        gives a :class:`~slidingmode.errors.TheoremConditionWarning`.

    Notes
    -----
    ``psi_{r-1}`` lies in [-1, 1], so ``|u| <= alpha`` and ``alpha b_m > a_M`` is
    necessary for the input to dominate the perturbation; :meth:`conditions`
    reports it (the thesis gives no explicit sufficient bound). In real
    sliding, ``|sigma^(i)| = O(Te^(r-i))`` (Definition 1.3.2). Where ``N_i = 0``,
    ``phi_i = 0`` as well and ``psi_i`` is taken as 0.
    """

    info_names: ClassVar[tuple[str, ...]] = ("psi", "N")
    core = staticmethod(quasi_continuous_core)

    def __init__(self, *, Te: float, alpha: float, r: int = 2,
                 beta: Sequence[float] | None = None, a_M: float | None = None,
                 b_m: float | None = None) -> None:
        alpha = validation.positive("alpha", alpha)
        r = validation.integer("r", r, minimum=1)
        if beta is None:
            if r not in DEFAULT_BETAS:
                raise ParameterError(f"beta must be given for r={r} (r - 1 = {r - 1} values): "
                                     "defaults exist only for r <= 3")
            beta = DEFAULT_BETAS[r]
        betas = [validation.positive(f"beta[{i}]", b) for i, b in enumerate(beta)]
        if len(betas) != r - 1:
            raise ParameterError(f"beta={list(beta)!r} has {len(betas)} values; r={r} needs "
                                 f"r - 1 = {r - 1} (beta_1, ..., beta_{{r-1}} of (1.41))")
        self.alpha = alpha
        self.r = r
        self.beta = tuple(betas)
        self.order = r  # type: ignore[misc] - sliding order and inputs depend on r
        self.needs = r  # type: ignore[misc]
        given = given_bounds(a_M=a_M, b_m=b_m)
        super().__init__(Te=Te, params=(alpha, r, *betas), alpha=alpha, r=r, beta=list(betas),
                         **given)
        warn_unmet_given(self, given)

    def conditions(self, bounds: Bounds) -> list[Condition]:
        """alpha > a_M/b_m: the bounded input |u| <= alpha can dominate |a|/b (necessary)."""
        a_M, b_m = bounds.require("a_M", "b_m")
        return [condition("alpha", "alpha > a_M/b_m (necessary; (1.42) asks alpha large enough)",
                          self.alpha, ">", a_M / b_m, "(1.39)-(1.42)")]

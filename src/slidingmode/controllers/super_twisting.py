"""The super-twisting algorithm (1.37)-(1.38), with its U_M branch and the form of (10.35)."""

from __future__ import annotations

import math
from typing import ClassVar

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
from slidingmode.numerics import sign, spow
from slidingmode.params import Param, Signal, nonnegative, positive, real
from slidingmode.registry import register


@compiled
def super_twisting_core(t, s, p, st, info, u):
    """u_k = -lambda |sigma_k|^(1/2) sign(sigma_k) + u1_k, then one step of u1' (1.38).

    params: ``(lambda, alpha, U_M, Te)``; state: ``(u1,)``; info: ``(u1, limited)``.
    """
    lam = p[0]
    alpha = p[1]
    U_M = p[2]
    Te = p[3]
    u1 = st[0]
    uk = -lam * spow(s[0], 0.5) + u1
    u[0] = uk
    info[0] = u1
    if abs(uk) > U_M:
        info[1] = 1.0
        st[0] = u1 - Te * uk  # u1' = -u pulls the input back inside |u| <= U_M
    else:
        info[1] = 0.0
        st[0] = u1 - Te * alpha * sign(s[0])


@register("controller", "super-twisting")
class SuperTwisting(Controller):
    """Super-twisting control (STWC), (1.37)-(1.38); gains as (lambda, alpha) or (p, q) (10.35).

    For ``sigma' = a + b u`` (relative degree 1, (1.36))::

        u   = -lambda |sigma|^(1/2) sign(sigma) + u1
        u1' = -u                 if |u| > U_M
        u1' = -alpha sign(sigma) if |u| <= U_M                      (1.38)

    The input is continuous; sigma and sigma' reach zero in finite time.

    Parameters
    ----------
    Te : float
        Sampling period (s), > 0.
    lam, alpha : float
        lambda and alpha of (1.38), both > 0 (``lambda`` is a Python keyword).
        Sufficient: ``alpha > C/b_m`` and lambda large enough (Section 1.3.1).
    p, q : float
        The gains of (10.35), ``w = -p |sigma|^(1/2) sign(sigma) - int q/2 sign(sigma)``,
        an alternative to ``lam, alpha`` through ``lambda = p``, ``alpha = q/2``; they
        settle to that form (the attributes and the config hold ``lam, alpha`` and
        ``p = q = None``).
    U_M : float, optional
        Bound of the input in (1.37)-(1.38), > 0. None (the default) drops the
        branch ``|u| > U_M``, as (10.35) does.
    u1_0 : float
        Initial value of the integral term u1.
    C, b_m, b_M, a_M : float, optional
        Bounds (1.37); when given, each unmet condition of :meth:`conditions`
        gives a :class:`~slidingmode.errors.TheoremConditionWarning`.

    Notes
    -----
    **Discrete update at Te.** The integral term is advanced by one explicit
    Euler step per sample, with the branch chosen from the input ``u_k`` that is
    applied over the sample::

        u_k      = -lambda |sigma_k|^(1/2) sign(sigma_k) + u1_k
        u1_{k+1} = u1_k - Te u_k                  if |u_k| > U_M
        u1_{k+1} = u1_k - Te alpha sign(sigma_k)  otherwise

    Under the zero-order hold this integrates the held derivative exactly over
    the sample. In real sliding, ``|sigma| = O(Te^2)`` and ``|sigma'| = O(Te)``
    (Definition 1.3.2, r = 2); the thesis gives no constants, so
    :meth:`final_domain` is None.

    The lambda bound reported by :meth:`conditions` is the classical one of
    Levant (1998), ``lambda^2 >= 4 C b_M (b_m alpha + C) / (b_m^3 (b_m alpha - C))``,
    written in the form that is homogeneous in the units of sigma, u and t
    (the thesis only says "large enough").
    """

    order: ClassVar[int] = 2
    needs: ClassVar[int] = 1
    info_names: ClassVar[tuple[str, ...]] = (
        Signal("u1", "integral term u1 of (1.37)-(1.38)"),
        Signal("limited", "1 when |u| > U_M and u1' = -u pulls the input back (1.38)"))
    core = staticmethod(super_twisting_core)

    lam = Param("lambda of (1.38) ('lambda' is a Python keyword); Levant's bound in conditions()",
                default=None, check=positive)
    alpha = Param("alpha of (1.38); sufficient: alpha > C/b_m", default=None, check=positive)
    p = Param("gain p of (10.35), instead of lam, alpha: lambda = p (the config keeps lam)",
              default=None, check=positive)
    q = Param("gain q of (10.35), given with p: alpha = q/2 (the config keeps alpha)",
              default=None, check=positive)
    U_M = Param("bound U_M of the input in (1.37)-(1.38); None drops the branch |u| > U_M, "
                "as (10.35) does", default=None, check=positive)
    u1_0 = Param("initial value of the integral term u1 of (1.38)", default=0.0, check=real)
    C = Param("bound C of |a'| + U_M |b'| (1.37), for the theorem check", default=None,
              check=nonnegative)
    b_m = Param("lower bound b_m of b (1.37)", default=None, check=positive)
    b_M = Param("upper bound b_M of b (1.37)", default=None, check=positive)
    a_M = Param("bound |a| <= a_M (1.37), for the input-bound check", default=None,
                check=nonnegative)

    def setup(self) -> None:
        if self.p is not None or self.q is not None:
            if self.lam is not None or self.alpha is not None:
                raise ParameterError("give either (lam, alpha) of (1.38) or (p, q) of (10.35), "
                                     "not both")
            if self.p is None or self.q is None:
                raise ParameterError("p and q of (10.35) must be given together")
            self.settle(lam=self.p, alpha=0.5 * self.q, p=None, q=None)
        if self.lam is None or self.alpha is None:
            raise ParameterError("super-twisting needs lam and alpha (1.38), or p and q (10.35)")
        warn_unmet_given(self, given_bounds(C=self.C, b_m=self.b_m, b_M=self.b_M, a_M=self.a_M))

    def pack(self) -> tuple[float, ...]:
        return (self.lam, self.alpha, math.inf if self.U_M is None else self.U_M, self.Te)

    def initial_state(self) -> tuple[float, ...]:
        return (self.u1_0,)

    def control_bound(self, samples: int, s_max: float) -> float:
        """``lambda |sigma|^(1/2) + |u1|``: u1 moves by alpha Te per sample, and with U_M by
        at most Te |u| in the other branch, so ``|u1| + c`` grows at most by (1 + Te) per
        sample with ``c = lambda s_max^(1/2) + alpha``."""
        root = self.lam * math.sqrt(s_max)
        if self.U_M is None:
            return root + abs(self.u1_0) + samples * self.Te * self.alpha
        try:
            growth = (1.0 + self.Te) ** samples
        except OverflowError:
            return math.inf
        c = root + self.alpha
        return root + growth * (abs(self.u1_0) + c) - c

    def conditions(self, bounds: Bounds) -> list[Condition]:
        """alpha > C/b_m (1.38), Levant's lambda bound and, with U_M, |a/b| < U_M (1.37)."""
        C, b_m, b_M = bounds.require("C", "b_m", "b_M")
        # Levant's sqrt(4 C b_M (b_m alpha + C) / (b_m^3 (b_m alpha - C))), written with
        # c = C/b_m so that no product under- or overflows for extreme bounds
        c = C / b_m
        lam_min = (2.0 * math.sqrt(c * b_M * (self.alpha + c) / (self.alpha - c)) / b_m
                   if self.alpha > c else math.inf)
        conds = [
            condition("alpha", "alpha > C/b_m", self.alpha, ">", C / b_m, "(1.38)"),
            condition("lambda",
                      "lambda >= sqrt(4 C b_M (b_m alpha + C) / (b_m^3 (b_m alpha - C)))",
                      self.lam, ">=", lam_min, "Levant (1998); (1.38) asks lambda large enough"),
        ]
        if self.U_M is not None and bounds.a_M is not None:
            conds.append(condition("input_bound", "|a/b| <= a_M/b_m < q U_M with q < 1",
                                   bounds.a_M / b_m, "<", self.U_M, "(1.37)"))
        return conds

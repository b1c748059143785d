"""First-order sliding-mode control (1.18) and its smoothed variants (1.26)-(1.28)."""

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
from slidingmode.numerics import switching
from slidingmode.params import Param, Signal, nonnegative, one_of, positive
from slidingmode.registry import register

SWITCHING_FUNCTIONS = ("sign", "sat", "atan", "tanh")

# Slope at 0 of v(x) for x = sigma/delta: the Lipschitz constant of each smooth function.
SLOPE_AT_ZERO = {"sat": 1.0, "atan": 2.0 / math.pi, "tanh": 1.0}


@compiled
def first_order_core(t, s, p, st, info, u):
    """u = -K v(sigma, delta), v one of sign (1.18), sat (1.26), atan (1.27), tanh (1.28)."""
    u[0] = -p[0] * switching(int(p[1]), s[0], p[2])
    info[0] = p[0]


def inverse_switching(function: str, y: float) -> float:
    """The x with v(x) = y, 0 <= y < 1, for the smooth functions (1.26)-(1.28)."""
    if function == "sat":
        return y
    if function == "atan":
        return math.tan(0.5 * math.pi * y)
    return math.atanh(y)


@register("controller", "first-order")
class FirstOrderSMC(Controller):
    """First-order SMC u = -K s(sigma), s = sign, sat, atan or tanh: (1.18), (1.26)-(1.28).

    Parameters
    ----------
    Te : float
        Sampling period (s), > 0.
    K : float
        Gain, > 0. Sufficient for the eta-attractive condition (1.12) under
        ``sigma' = a + b u``, ``|a| <= a_M``, ``0 < b_m <= b <= b_M`` (1.7)-(1.9):
        ``K >= (a_M + eta) / b_m`` (1.20) for some ``eta > 0``, which then bounds
        the reaching time by ``|sigma(0)| / eta`` (1.17).
    function : {"sign", "sat", "atan", "tanh"}
        Switching function: sign (1.18), saturation (1.26), ``2/pi atan(sigma/delta)``
        (1.27) or ``tanh(sigma/delta)`` (1.28).
    delta : float
        Boundary-layer width of the smooth functions, > 0 (ignored by sign).
    a_M, b_m, b_M : float, optional
        Bounds (1.9); when given, each unmet condition of :meth:`conditions`
        gives a :class:`~slidingmode.errors.TheoremConditionWarning`.

    Notes
    -----
    With the sign function and a sampled input a real first-order sliding mode
    (Definition 1.3.2, r = 1) is established: once sigma has changed sign, the
    input reverses at the next sample, so ``|sigma| <= (a_M + b_M K) Te``.

    The smooth functions give a "pseudo" sliding motion (Section 1.2): sigma
    settles where ``b_m K v(sigma/delta) = a_M``, i.e. at the samples
    ``|sigma| <= delta v^{-1}(a_M / (K b_m))``, provided the sampled loop does not
    overshoot inside the layer, ``b_M K Te v'(0) / delta <= 1``. That bound and
    its condition are derived here (the thesis states none): with
    ``sigma_{k+1} = sigma_k + Te (a + b u_k)`` averaged over the sample, the map
    ``sigma -> sigma - Te b K v(sigma/delta)`` is then non-decreasing, so the band
    is invariant.
    """

    order: ClassVar[int] = 1
    needs: ClassVar[int] = 1
    info_names: ClassVar[tuple[str, ...]] = (Signal("K", "gain K of (1.18)"),)
    core = staticmethod(first_order_core)

    K = Param("gain K of (1.18); (1.20) asks K > a_M / b_m", check=positive)
    function = Param("switching function: sign (1.18), sat (1.26), atan (1.27), tanh (1.28)",
                     default="sign", check=one_of(*SWITCHING_FUNCTIONS))
    delta = Param("boundary-layer width of the smooth functions (1.26)-(1.28)", default=0.01,
                  check=positive)
    a_M = Param("bound |a| <= a_M of (1.9), for the theorem check", default=None,
                check=nonnegative)
    b_m = Param("lower bound b_m of (1.9)", default=None, check=positive)
    b_M = Param("upper bound b_M of (1.9)", default=None, check=positive)

    def setup(self) -> None:
        warn_unmet_given(self, given_bounds(a_M=self.a_M, b_m=self.b_m, b_M=self.b_M))

    def pack(self) -> tuple[float, ...]:
        return (self.K, SWITCHING_FUNCTIONS.index(self.function), self.delta)

    def control_bound(self, samples: int, s_max: float) -> float:
        """K: every switching function lies in [-1, 1]."""
        return self.K

    def conditions(self, bounds: Bounds) -> list[Condition]:
        """(1.20) and, for the smooth functions, the sampled-layer condition."""
        a_M, b_m = bounds.require("a_M", "b_m")
        eta = self.K * b_m - a_M
        conds = [condition(
            "eta_attractive",
            f"K >= (a_M + eta)/b_m for some eta > 0, i.e. K > a_M/b_m (eta = K b_m - a_M "
            f"= {eta:.6g})",
            self.K, ">", a_M / b_m, "(1.20)")]
        if self.function != "sign":
            (b_M,) = bounds.require("b_M")
            conds.append(condition(
                "sampled_layer",
                f"the sampled {self.function} layer does not overshoot: "
                "b_M K Te v'(0)/delta <= 1",
                b_M * self.K * self.Te * SLOPE_AT_ZERO[self.function] / self.delta, "<=", 1.0,
                "derived; see the class notes"))
        return conds

    def final_domain(self, bounds: Bounds) -> dict[str, float] | None:
        """Bound on |sigma| in steady state (real sliding for sign, the layer otherwise).

        None when a condition it rests on is not met.
        """
        if not all(c.met for c in self.conditions(bounds)):
            return None
        a_M, b_m, b_M = bounds.require("a_M", "b_m", "b_M")
        if self.function == "sign":
            return {"sigma": (a_M + b_M * self.K) * self.Te}
        return {"sigma": self.delta * inverse_switching(self.function, a_M / (self.K * b_m))}

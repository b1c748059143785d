"""Integral twisting-like control (Section 10.4): TWLC on the derivative of the input,
(10.17)-(10.24), for a sliding variable of relative degree one.

The switching part is the switching-gain implementation of
:mod:`slidingmode.controllers.switching_gain` with the TWLC policy.
"""

from __future__ import annotations

from typing import ClassVar

from slidingmode.compiled import compiled
from slidingmode.controllers import tuning
from slidingmode.controllers.base import Controller
from slidingmode.controllers.switching_gain import (
    PLANNED,
    SG_STATE,
    SWITCHING_INFO,
    TAU_INFO,
    TWISTING_LIKE,
    large_gain_ratio,
    sign_triggered_step,
)
from slidingmode.controllers.tuning import SETUP_STACKLEVEL, Bounds, Condition
from slidingmode.params import Param, Signal, nonnegative, positive
from slidingmode.registry import register

INTEGRAL = SG_STATE  # state index of v(kTe)


@compiled
def integral_twisting_like_core(t, s, p, st, info, u):
    """(10.17)-(10.24); ``info = (K, large, tau, v, v_dot)``.

    params: ``(K_m, gamma, alpha, Te, dphi_M)``. ``v_dot = u(kTe)`` is the TWLC law on
    sigma with the bounds ``a_M = dphi_M``, ``b_m = b_M = 1`` of (10.20); the output
    held over ``[kTe, (k+1)Te)`` is ``-alpha sigma + v(kTe) + Te u(kTe)/2``, whose
    integral over the sample equals that of the ramp ``v(t)``; then ``v`` advances
    by ``Te u(kTe)``, exactly (10.17).
    """
    Te = p[3]
    sign_triggered_step(TWISTING_LIKE, p[0], p[1], p[4], 1.0, 1.0, s[0], st, info, u)
    v_dot = u[0]
    v = st[INTEGRAL]
    u[0] = -p[2] * s[0] + v + 0.5 * Te * v_dot
    st[INTEGRAL] = v + Te * v_dot
    info[2] = st[PLANNED] * Te
    info[3] = v
    info[4] = v_dot


@register("controller", "integral-twisting-like")
class IntegralTwistingLike(Controller):
    """Integral twisting-like control: continuous input, TWLC on its derivative, (10.17)-(10.24).

    For ``sigma' = phi(x, t) + w`` (10.15), ``w = -phi_0 - alpha sigma + v``,
    ``v' = u(kTe) = -K sign(sigma(kTe))`` with ``K`` switched as TWLC (10.18)-(10.24).
    This block returns ``-alpha sigma + v``; the known nominal term ``-phi_0`` is the
    scheme's equivalent control. Only sigma is read (``needs = 1``).

    Parameters
    ----------
    Te : float
        Sampling period (s).
    K_m, gamma : float
        Small gain ``K_m > 0`` and ratio ``gamma > 1``; Theorem 10.1 asks
        ``K_m > dphi_M`` and ``gamma > 2``.
    alpha : float
        Linear gain on sigma in (10.17), > 0. It is not the alpha of (10.23),
        ``sqrt(K_m^min) / (sqrt(K_M^max) + sqrt(K_m^min))``, which sizes tau_i and is
        computed internally.
    dphi_M : float
        Bound of ``|d(Delta phi)/dt|`` (Assumption 10.4.2), >= 0; it enters tau_i
        through ``K_m^min = K_m - dphi_M`` and its kin (10.20).

    Notes
    -----
    tau'_i uses (4.6), ``tau K_M^min + taubar K_m^min``; (10.22) swaps tau and
    taubar, which contradicts the bound ``L >= K_M^min tau + K_m^min taubar`` of
    Lemma 4.2.1 on which Theorem 10.1's proof rests (see
    docs/controllers/twisting-like.md). A real second-order sliding mode
    ``|sigma| = O(Te^2)`` is established.
    """

    order: ClassVar[int] = 2
    needs: ClassVar[int] = 1
    info_names: ClassVar[tuple[str, ...]] = (
        *SWITCHING_INFO, TAU_INFO, Signal("v", "integral term v(kTe) of (10.17)"),
        Signal("v_dot", "its derivative u(kTe), the TWLC law on sigma (10.17)-(10.18)"))
    core = staticmethod(integral_twisting_like_core)

    K_m = Param("small gain K_m of the switched v' = u(kTe) (10.18)-(10.19); Theorem 10.1 asks "
                "K_m > dphi_M", check=positive)
    gamma = Param("ratio gamma of the large gain to the small one (10.19); Theorem 10.1 asks "
                  "gamma > 2", check=large_gain_ratio)
    alpha = Param("linear gain on sigma in (10.17) (not the alpha of (10.23))", check=positive)
    dphi_M = Param("bound of |d(Delta phi)/dt| (Assumption 10.4.2); enters tau_i through "
                   "(10.20)", check=nonnegative)

    def setup(self) -> None:
        tuning.warn_unmet(self.conditions(Bounds(dphi_M=self.dphi_M)),
                          stacklevel=SETUP_STACKLEVEL + 1)

    def pack(self) -> tuple[float, ...]:
        return (self.K_m, self.gamma, self.alpha, self.Te, self.dphi_M)

    def initial_state(self) -> tuple[float, ...]:
        return (0.0,) * (SG_STATE + 1)

    def control_bound(self, samples: int, s_max: float) -> float:
        """``alpha |sigma| + |v| + Te |v'|/2`` with ``|v'| <= gamma K_m`` and v starting at 0."""
        return self.alpha * s_max + (samples + 1) * self.Te * self.gamma * self.K_m

    def conditions(self, bounds: Bounds) -> list[Condition]:
        """Theorem 10.1 (``K_m > dphi_M``, ``gamma > 2``) and the ordering (10.20) it claims.

        (10.20), ``K_M^min > K_m^max`` i.e. ``(gamma - 1) K_m > 2 dphi_M``, does not follow
        from ``K_m > dphi_M`` and ``gamma > 2`` (``K_m = 1.1``, ``dphi_M = 1``, ``gamma = 2.5``
        break it); it does from ``gamma > 3``, Theorem 3.1's ``2 + b_M/b_m`` with ``b = 1``.
        It is reported on its own.
        """
        (dphi_M,) = bounds.require("dphi_M")
        K_m, gamma = self.K_m, self.gamma
        return [tuning.condition("K_m", "K_m > dphi_M", K_m, ">", dphi_M, "Theorem 10.1"),
                tuning.condition("gamma", "gamma > 2", gamma, ">", 2.0, "Theorem 10.1"),
                tuning.condition("gamma", "K_M^min > K_m^max: gamma K_m - dphi_M > K_m + dphi_M",
                                 gamma * K_m - dphi_M, ">", K_m + dphi_M, "(10.20)")]

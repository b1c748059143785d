"""Academic chains of integrators with uncertain control gain: (7.2)/(7.28), (8.53), (10.15)."""

from __future__ import annotations

import math
from typing import ClassVar

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.controllers.tuning import Bounds
from slidingmode.numerics import sign
from slidingmode.plants.base import Plant
from slidingmode.registry import register


@compiled
def uncertain_double_integrator_rhs(t, x, w, p, dx):
    """(7.2): z1' = z2, z2' = a(t) + b(t) u, (7.29) a and b; a scaled by p[6] from t = p[7]."""
    s = math.sin(p[2] * t)
    a = p[0] * s + p[1] * sign(s)
    if t >= p[7]:
        a *= p[6]
    b = p[3] + p[4] * math.sin(p[5] * t)
    dx[0] = x[1]
    dx[1] = a + b * w[0]


@register("plant", "uncertain-double-integrator")
class UncertainDoubleIntegrator(Plant):
    """Double integrator z1' = z2, z2' = a(t) + b(t) u with (7.29)'s a and b, (7.2)/(7.28).

    ``a(t) = A sin(omega t) + A_sign sign(sin(omega t))``, ``b(t) = b0 + b1 sin(omega_b t)``;
    the thesis's values (Tables 7.2, 7.5) are the defaults: ``a = 6 sin(10t) + 0.5
    sign(sin(10t))``, ``b = 1 + 0.1 sin(40t)``, so ``a_M = 6.5``, ``b_m = 0.9``,
    ``b_M = 1.1`` (7.17).

    Parameters
    ----------
    A, A_sign, omega : float
        Perturbation amplitudes and pulsation (rad/s).
    b0, b1, omega_b : float
        Control gain ``b(t)``; ``b0 > |b1|`` keeps it positive (2.5).
    scale_after, t_change : float
        From ``t >= t_change`` the perturbation ``a(t)`` is multiplied by
        ``scale_after`` (default: never), to test that an adaptive gain rises
        when the perturbation grows.
    """

    state_names: ClassVar[tuple[str, ...]] = ("z1", "z2")
    rhs_core = staticmethod(uncertain_double_integrator_rhs)

    def __init__(self, *, A: float = 6.0, A_sign: float = 0.5, omega: float = 10.0,
                 b0: float = 1.0, b1: float = 0.1, omega_b: float = 40.0,
                 scale_after: float = 1.0, t_change: float = math.inf) -> None:
        A, A_sign, omega = (validation.real(n, v) for n, v in
                            (("A", A), ("A_sign", A_sign), ("omega", omega)))
        b1, omega_b = validation.real("b1", b1), validation.real("omega_b", omega_b)
        b0 = validation.greater("b0", b0, abs(b1), "b(t) = b0 + b1 sin(omega_b t) must stay > 0")
        scale_after = validation.real("scale_after", scale_after)
        if t_change != math.inf:
            t_change = validation.real("t_change", t_change)
        super().__init__(params=(A, A_sign, omega, b0, b1, omega_b, scale_after, t_change),
                         A=A, A_sign=A_sign, omega=omega, b0=b0, b1=b1, omega_b=omega_b,
                         scale_after=scale_after, t_change=t_change)

    def bounds(self) -> Bounds:
        """Bounds (7.4) over all time: ``a_M``, ``b_m``, ``b_M``."""
        p = self.params
        scale = max(1.0, abs(p[6])) if math.isfinite(p[7]) else 1.0
        return Bounds(a_M=(abs(p[0]) + abs(p[1])) * scale, b_m=p[3] - abs(p[4]),
                      b_M=p[3] + abs(p[4]))


@compiled
def triple_integrator_rhs(t, x, w, p, dx):
    """(8.53): z1' = z2, z2' = z3, z3' = (b1 sin z1 + b0) u + A sin(omega t)."""
    dx[0] = x[1]
    dx[1] = x[2]
    dx[2] = (p[1] * math.sin(x[0]) + p[0]) * w[0] + p[2] * math.sin(p[3] * t)


@register("plant", "triple-integrator")
class TripleIntegrator(Plant):
    """Triple integrator z3' = (b1 sin z1 + b0) u + A sin(omega t), (8.53) by default.

    Parameters
    ----------
    b0, b1 : float
        Control gain ``b = b1 sin(z1) + b0`` with ``b0 > |b1|`` (2 and 1 in (8.53):
        ``b_m = 1``, ``b_M = 3``).
    A, omega : float
        Perturbation ``A sin(omega t)`` (20 and 1 rad/s in (8.53): ``a_M = 20``).
    """

    state_names: ClassVar[tuple[str, ...]] = ("z1", "z2", "z3")
    rhs_core = staticmethod(triple_integrator_rhs)

    def __init__(self, *, b0: float = 2.0, b1: float = 1.0, A: float = 20.0,
                 omega: float = 1.0) -> None:
        b1 = validation.real("b1", b1)
        b0 = validation.greater("b0", b0, abs(b1), "b = b1 sin(z1) + b0 must stay > 0")
        A, omega = validation.real("A", A), validation.real("omega", omega)
        super().__init__(params=(b0, b1, A, omega), b0=b0, b1=b1, A=A, omega=omega)

    def bounds(self) -> Bounds:
        """Bounds (8.4): ``a_M = |A|``, ``b_m = b0 - |b1|``, ``b_M = b0 + |b1|``."""
        b0, b1, A, _ = self.params
        return Bounds(a_M=abs(A), b_m=b0 - abs(b1), b_M=b0 + abs(b1))


@compiled
def perturbed_integrator_rhs(t, x, w, p, dx):
    """(10.15) with sigma = x: x' = phi(t) + w, phi = A sin(omega t) + c."""
    dx[0] = w[0] + p[0] * math.sin(p[1] * t) + p[2]


@register("plant", "perturbed-integrator")
class PerturbedIntegrator(Plant):
    """Relative-degree-one plant x' = A sin(omega t) + c + w: (10.15) with sigma = x.

    The uncertain term ``phi = A sin(omega t) + c`` has ``|phi'| <= |A omega|``
    (the bound dphi_M of Theorem 10.1).
    """

    state_names: ClassVar[tuple[str, ...]] = ("x",)
    rhs_core = staticmethod(perturbed_integrator_rhs)

    def __init__(self, *, A: float = 1.0, omega: float = 2.0, c: float = 0.5) -> None:
        A, omega, c = (validation.real(n, v) for n, v in (("A", A), ("omega", omega), ("c", c)))
        super().__init__(params=(A, omega, c), A=A, omega=omega, c=c)

    def bounds(self) -> Bounds:
        """``dphi_M = |A omega|`` (Assumption 10.4.2)."""
        return Bounds(dphi_M=abs(self.params[0] * self.params[1]))

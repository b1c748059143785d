"""Academic chains of integrators with uncertain control gain: (7.2)/(7.28), (8.53), (10.15)."""

from __future__ import annotations

import math
from typing import ClassVar

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.controllers.tuning import Bounds
from slidingmode.numerics import sign
from slidingmode.params import Check, Param, Signal
from slidingmode.plants.base import Plant
from slidingmode.registry import register

#: a finite time, or inf for "never"
finite_or_never = Check(lambda name, v: v if v == math.inf else validation.real(name, v),
                        "finite real, or inf for never")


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

    state_names: ClassVar[tuple[str, ...]] = (Signal("z1", "sliding variable of (7.2)"),
                                              Signal("z2", "its derivative"))
    rhs_core = staticmethod(uncertain_double_integrator_rhs)

    A = Param("amplitude A of the sine part of a(t) (7.29)", default=6.0)
    A_sign = Param("amplitude of the sign(sin(omega t)) part of a(t) (7.29)", default=0.5)
    omega = Param("pulsation omega of a(t) (7.29)", default=10.0, unit="rad/s")
    b0 = Param("mean b0 of the control gain b(t) (7.29); b0 > |b1| keeps b > 0 (2.5)",
               default=1.0)
    b1 = Param("amplitude b1 of the control gain's sine (7.29)", default=0.1)
    omega_b = Param("pulsation of the control gain's sine (7.29)", default=40.0, unit="rad/s")
    scale_after = Param("factor on a(t) from t_change on", default=1.0)
    t_change = Param("time from which a(t) is scaled by scale_after; inf: never",
                     default=math.inf, unit="s", check=finite_or_never)

    def setup(self) -> None:
        validation.greater("b0", self.b0, abs(self.b1),
                           "b(t) = b0 + b1 sin(omega_b t) must stay > 0")

    def bounds(self) -> Bounds:
        """Bounds (7.4) over all time: ``a_M``, ``b_m``, ``b_M``."""
        scale = max(1.0, abs(self.scale_after)) if math.isfinite(self.t_change) else 1.0
        return Bounds(a_M=(abs(self.A) + abs(self.A_sign)) * scale,
                      b_m=self.b0 - abs(self.b1), b_M=self.b0 + abs(self.b1))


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

    state_names: ClassVar[tuple[str, ...]] = (Signal("z1", "sliding variable of (8.53)"),
                                              Signal("z2", "its first derivative"),
                                              Signal("z3", "its second derivative"))
    rhs_core = staticmethod(triple_integrator_rhs)

    b0 = Param("constant part b0 of the control gain b = b1 sin(z1) + b0 (2 in (8.53)); "
               "b0 > |b1|", default=2.0)
    b1 = Param("amplitude b1 of the control gain's sin(z1) term (1 in (8.53))", default=1.0)
    A = Param("perturbation amplitude A (20 in (8.53))", default=20.0)
    omega = Param("perturbation pulsation omega (1 in (8.53))", default=1.0, unit="rad/s")

    def setup(self) -> None:
        validation.greater("b0", self.b0, abs(self.b1), "b = b1 sin(z1) + b0 must stay > 0")

    def bounds(self) -> Bounds:
        """Bounds (8.4): ``a_M = |A|``, ``b_m = b0 - |b1|``, ``b_M = b0 + |b1|``."""
        return Bounds(a_M=abs(self.A), b_m=self.b0 - abs(self.b1), b_M=self.b0 + abs(self.b1))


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

    state_names: ClassVar[tuple[str, ...]] = (Signal("x", "sliding variable sigma of (10.15)"),)
    rhs_core = staticmethod(perturbed_integrator_rhs)

    A = Param("amplitude A of the uncertain term phi = A sin(omega t) + c (10.15)",
              default=1.0)
    omega = Param("pulsation omega of phi (10.15)", default=2.0, unit="rad/s")
    c = Param("constant part c of phi (10.15)", default=0.5)

    def bounds(self) -> Bounds:
        """``dphi_M = |A omega|`` (Assumption 10.4.2)."""
        return Bounds(dphi_M=abs(self.A * self.omega))

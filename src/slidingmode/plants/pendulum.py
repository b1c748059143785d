"""Variable-length pendulum (5.6) of Section 5.2 (Levant 2007)."""

from __future__ import annotations

import math
from typing import ClassVar

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.plants.base import Plant
from slidingmode.registry import register

# index of each parameter in Pendulum.params
MASS, GRAVITY, R_MEAN, R_SIN, R_SIN_OMEGA, R_COS, R_COS_OMEGA = range(7)


@compiled
def rod_length(t, p):
    """R(t) = R_0 + a sin(omega_a t) + c cos(omega_c t) and its derivative (Section 5.2.1)."""
    R = p[R_MEAN] + p[R_SIN] * math.sin(p[R_SIN_OMEGA] * t) + p[R_COS] * math.cos(
        p[R_COS_OMEGA] * t)
    R_dot = (p[R_SIN] * p[R_SIN_OMEGA] * math.cos(p[R_SIN_OMEGA] * t)
             - p[R_COS] * p[R_COS_OMEGA] * math.sin(p[R_COS_OMEGA] * t))
    return R, R_dot


@compiled
def pendulum_rhs(t, x, w, p, dx):
    """(5.6): x1' = x2, x2' = -2 R'/R x2 - g/R sin(x1) + u/(m R^2)."""
    R, R_dot = rod_length(t, p)
    dx[0] = x[1]
    dx[1] = (-2.0 * R_dot / R * x[1] - p[GRAVITY] / R * math.sin(x[0])
             + w[0] / (p[MASS] * R * R))


@register("plant", "pendulum")
class Pendulum(Plant):
    """Variable-length pendulum in a vertical plane, (5.6), R(t) unmeasured (Levant 2007).

    State ``(x1, x2)``: rod angle (rad) and angular velocity (rad/s); input the
    torque ``u`` (N m). (5.6) is ``d/dt (m R^2 x2) = -m g R sin(x1) + u``: the
    angular momentum about the pivot changes by the gravity torque and ``u``.

    Parameters
    ----------
    m, g : float
        Load mass (1 kg) and gravity (9.81 m/s^2), Section 5.2.1.
    R_mean, R_sin, R_sin_omega, R_cos, R_cos_omega : float
        ``R(t) = R_mean + R_sin sin(R_sin_omega t) + R_cos cos(R_cos_omega t)``;
        Section 5.2.1: ``1 + 0.01 sin(8t) + 0.02 cos(4t)`` m. ``R`` must stay
        positive: ``R_mean > |R_sin| + |R_cos|``.
    """

    state_names: ClassVar[tuple[str, ...]] = ("x1", "x2")
    rhs_core = staticmethod(pendulum_rhs)

    def __init__(self, *, m: float = 1.0, g: float = 9.81, R_mean: float = 1.0,
                 R_sin: float = 0.01, R_sin_omega: float = 8.0, R_cos: float = 0.02,
                 R_cos_omega: float = 4.0) -> None:
        m = validation.positive("m", m)
        g = validation.nonnegative("g", g)
        R_sin = validation.real("R_sin", R_sin)
        R_cos = validation.real("R_cos", R_cos)
        R_mean = validation.greater("R_mean", R_mean, abs(R_sin) + abs(R_cos),
                                    "the rod length R(t) must stay positive")
        R_sin_omega = validation.real("R_sin_omega", R_sin_omega)
        R_cos_omega = validation.real("R_cos_omega", R_cos_omega)
        super().__init__(params=(m, g, R_mean, R_sin, R_sin_omega, R_cos, R_cos_omega),
                         m=m, g=g, R_mean=R_mean, R_sin=R_sin, R_sin_omega=R_sin_omega,
                         R_cos=R_cos, R_cos_omega=R_cos_omega)

    def rod_length(self, t: float) -> tuple[float, float]:
        """``(R(t), R'(t))`` in m and m/s."""
        R, R_dot = rod_length(float(t), self.params)
        return float(R), float(R_dot)

    def energy(self, t: float, x1: float, x2: float) -> float:
        """Mechanical energy ``m R^2 x2^2 / 2 + m g R (1 - cos x1)`` (J), constant for
        a fixed ``R`` without torque."""
        R, _ = self.rod_length(t)
        m, g = self.params[MASS], self.params[GRAVITY]
        return float(0.5 * m * R * R * x2 * x2 + m * g * R * (1.0 - math.cos(x1)))

"""Variable-length pendulum (5.6) of Section 5.2 (Levant 2007)."""

from __future__ import annotations

import math
from typing import ClassVar

from slidingmode import validation
from slidingmode.compiled import compiled
from slidingmode.params import Param, Signal, nonnegative, positive
from slidingmode.plants.base import Plant
from slidingmode.registry import register

# index of each parameter in Pendulum.params: the declaration order (Block.pack)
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

    state_names: ClassVar[tuple[str, ...]] = (Signal("x1", "pendulum angle of (5.6)", "rad"),
                                              Signal("x2", "angular velocity", "rad/s"))
    rhs_core = staticmethod(pendulum_rhs)

    m = Param("load mass m (1 kg, Section 5.2.1)", default=1.0, unit="kg", check=positive)
    g = Param("gravity g (9.81, Section 5.2.1)", default=9.81, unit="m/s^2", check=nonnegative)
    R_mean = Param("mean rod length R_0 of R(t) (1 m); R_0 > |R_sin| + |R_cos| keeps R > 0",
                   default=1.0, unit="m")
    R_sin = Param("amplitude of the sine term of R(t) (0.01 m)", default=0.01, unit="m")
    R_sin_omega = Param("pulsation of the sine term of R(t) (8 rad/s)", default=8.0,
                        unit="rad/s")
    R_cos = Param("amplitude of the cosine term of R(t) (0.02 m)", default=0.02, unit="m")
    R_cos_omega = Param("pulsation of the cosine term of R(t) (4 rad/s)", default=4.0,
                        unit="rad/s")

    def setup(self) -> None:
        validation.greater("R_mean", self.R_mean, abs(self.R_sin) + abs(self.R_cos),
                           "the rod length R(t) must stay positive")

    def rod_length(self, t: float) -> tuple[float, float]:
        """``(R(t), R'(t))`` in m and m/s."""
        R, R_dot = rod_length(float(t), self.params)
        return float(R), float(R_dot)

    def energy(self, t: float, x1: float, x2: float) -> float:
        """Mechanical energy ``m R^2 x2^2 / 2 + m g R (1 - cos x1)`` (J), constant for
        a fixed ``R`` without torque."""
        R, _ = self.rod_length(t)
        return float(0.5 * self.m * R * R * x2 * x2 + self.m * self.g * R * (1.0 - math.cos(x1)))

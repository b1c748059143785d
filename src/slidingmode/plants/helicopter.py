"""3-DOF Quanser helicopter, (10.1)-(10.4), Table 10.1, angle ranges of Section 10.2."""

from __future__ import annotations

import math
from typing import ClassVar

from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError
from slidingmode.params import Param, Signal, nonnegative, positive, reals_of
from slidingmode.plants.base import Plant
from slidingmode.plants.end_stops import stop_acceleration, stop_projection
from slidingmode.registry import register

# index of each parameter in Helicopter3DOF.params
K_F, GRAVITY, M_H, M_W, L_A, L_W, L_H, J_EPS, J_THETA, J_PSI, V_MAX = range(11)
EPS_MIN, EPS_MAX, THETA_MIN, THETA_MAX = range(11, 15)
# perturbations: viscous joint friction, then the gust (start, duration, torque per axis)
C_EPS, C_THETA, C_PSI, GUST_START, GUST_DURATION, GUST_EPS, GUST_THETA, GUST_PSI = range(15, 23)

# states
EPS, EPS_DOT, THETA, THETA_DOT, PSI, PSI_DOT = range(6)


@compiled
def gust_profile(t, p):
    """Raised-sine pulse sin^2(pi (t - t_g)/T_g) on [t_g, t_g + T_g], 0 elsewhere."""
    s = (t - p[GUST_START]) / p[GUST_DURATION]
    if s <= 0.0 or s >= 1.0:
        return 0.0
    v = math.sin(math.pi * s)
    return v * v  # not ** 2: numba multiplies, Python's pow rounds otherwise (slidingmode fuzz)


@compiled
def elevation_gravity_torque(p):
    """G = g (M_w L_w - M_h L_a) of (10.6), N m (negative: the body outweighs the counterweight)."""
    return p[GRAVITY] * (p[M_W] * p[L_W] - p[M_H] * p[L_A])


@compiled
def helicopter_rhs(t, x, w, p, dx):
    """(10.2) with u1, u2 from the saturated voltages by (10.1), (10.3).

    F_eps, F_theta, F_psi = -c x' + gust torque; the elevation and pitch stay in
    their ranges (the arm rests on its stops).
    """
    V_f = max(-p[V_MAX], min(p[V_MAX], w[0]))
    V_b = max(-p[V_MAX], min(p[V_MAX], w[1]))
    u1 = p[K_F] * (V_f + V_b)
    u2 = p[K_F] * (V_f - V_b)
    eps, theta = x[EPS], x[THETA]
    gust = gust_profile(t, p)
    F_eps = -p[C_EPS] * x[EPS_DOT] + p[GUST_EPS] * gust
    F_theta = -p[C_THETA] * x[THETA_DOT] + p[GUST_THETA] * gust
    F_psi = -p[C_PSI] * x[PSI_DOT] + p[GUST_PSI] * gust
    eps_ddot = (elevation_gravity_torque(p) * math.cos(eps) + p[L_A] * math.cos(theta) * u1
                + F_eps) / p[J_EPS]
    theta_ddot = (p[L_H] * u2 + F_theta) / p[J_THETA]
    dx[EPS] = x[EPS_DOT]
    dx[EPS_DOT] = stop_acceleration(eps, x[EPS_DOT], eps_ddot, p[EPS_MIN], p[EPS_MAX])
    dx[THETA] = x[THETA_DOT]
    dx[THETA_DOT] = stop_acceleration(theta, x[THETA_DOT], theta_ddot, p[THETA_MIN],
                                      p[THETA_MAX])
    dx[PSI] = x[PSI_DOT]
    dx[PSI_DOT] = (p[L_A] * math.cos(eps) * math.sin(theta) * u1 + F_psi) / p[J_PSI]


@compiled
def helicopter_stops(t, x, p):
    """Elevation and pitch stops of Section 10.2; travel turns freely."""
    stop_projection(x, EPS, EPS_DOT, p[EPS_MIN], p[EPS_MAX])
    stop_projection(x, THETA, THETA_DOT, p[THETA_MIN], p[THETA_MAX])


@register("plant", "helicopter-3dof")
class Helicopter3DOF(Plant):
    """3-DOF Quanser tandem helicopter: elevation, pitch and travel, (10.1)-(10.4).

    State ``(epsilon, epsilon', theta, theta', psi, psi')`` in rad and rad/s
    (all measured: encoders and their derivatives); inputs the front and back
    motor voltages ``(V_f, V_b)``, saturated at ``+-V_max``.

    Parameters
    ----------
    K_F, g, M_h, M_w, L_a, L_w, L_h, J_eps, J_theta, J_psi : float
        Table 10.1 (Quanser 2006): 0.1188 N/V, 9.81, 1.426 kg, 1.87 kg,
        0.660 m, 0.470 m, 0.178 m, 1.0348, 0.0451, 1.0348 kg m^2.
    V_max : float
        Motor voltage saturation, 24 V (Table 10.1).
    eps_range, theta_range : (float, float)
        Elevation and pitch ranges in degrees, (-27.5, 30) and (-45, 45)
        (Section 10.2); the arm rests on a stop at each end.
    friction : (float, float, float)
        Viscous joint friction (N m s/rad) on (epsilon, theta, psi), the part of
        F_eps, F_theta, F_psi that (10.2) neglects. Not given by the thesis;
        the defaults (0.01, 0.002, 0.01) are a small, assumed uncertainty.
    gust_start, gust_duration : float
        The fan's wind gust of Section 10.5: a sin^2 pulse from ``gust_start``
        (100 s) lasting ``gust_duration`` (10 s).
    gust_torque : (float, float, float)
        Peak gust torques (N m) on (epsilon, theta, psi). The fan blows sideways,
        "mainly acting on the travel and pitch angles" (Section 10.5); the
        defaults (0, 0.001, 0.02) keep the rate of F/J under the small gains
        K_m of Table 10.2 (Theorem 10.1 asks K_m > dphi_M).
    """

    state_names: ClassVar[tuple[str, ...]] = (
        Signal("epsilon", "elevation angle, (10.2)", "rad"),
        Signal("epsilon_dot", "elevation rate", "rad/s"),
        Signal("theta", "pitch angle, (10.2)", "rad"),
        Signal("theta_dot", "pitch rate", "rad/s"),
        Signal("psi", "travel angle, (10.2)", "rad"),
        Signal("psi_dot", "travel rate", "rad/s"))
    input_names: ClassVar[tuple[str, ...]] = (Signal("V_f", "front motor voltage (10.1)", "V"),
                                              Signal("V_b", "back motor voltage (10.1)", "V"))
    rhs_core = staticmethod(helicopter_rhs)
    project_core = staticmethod(helicopter_stops)

    K_F = Param("propeller force constant K_F of (10.1) (Table 10.1)", default=0.1188,
                unit="N/V", check=positive)
    g = Param("gravity g (Table 10.1)", default=9.81, unit="m/s^2", check=positive)
    M_h = Param("mass of the helicopter body M_h (Table 10.1)", default=1.426, unit="kg",
                check=positive)
    M_w = Param("mass of the counterweight M_w (Table 10.1)", default=1.87, unit="kg",
                check=positive)
    L_a = Param("distance from the pivot to the body L_a (Table 10.1)", default=0.660,
                unit="m", check=positive)
    L_w = Param("distance from the pivot to the counterweight L_w (Table 10.1)",
                default=0.470, unit="m", check=positive)
    L_h = Param("distance from the pitch axis to each motor L_h (Table 10.1)", default=0.178,
                unit="m", check=positive)
    J_eps = Param("moment of inertia about the elevation axis J_eps (Table 10.1)",
                  default=1.0348, unit="kg m^2", check=positive)
    J_theta = Param("moment of inertia about the pitch axis J_theta (Table 10.1)",
                    default=0.0451, unit="kg m^2", check=positive)
    J_psi = Param("moment of inertia about the travel axis J_psi (Table 10.1)",
                  default=1.0348, unit="kg m^2", check=positive)
    V_max = Param("motor voltage saturation V_max (Table 10.1)", default=24.0, unit="V",
                  check=positive)
    eps_range = Param("elevation range (lo, hi), -90 < lo < 0 < hi < 90 (Section 10.2)",
                      default=(-27.5, 30.0), unit="deg", check=reals_of(length=2))
    theta_range = Param("pitch range (lo, hi), -90 < lo < 0 < hi < 90 (Section 10.2)",
                        default=(-45.0, 45.0), unit="deg", check=reals_of(length=2))
    friction = Param("viscous joint friction on (epsilon, theta, psi), neglected by (10.2)",
                     default=(0.01, 0.002, 0.01), unit="N m s/rad",
                     check=reals_of(nonnegative, length=3))
    gust_start = Param("start of the wind gust of Section 10.5", default=100.0, unit="s")
    gust_duration = Param("duration of the wind gust of Section 10.5", default=10.0, unit="s",
                          check=positive)
    gust_torque = Param("peak gust torques on (epsilon, theta, psi) (Section 10.5)",
                        default=(0.0, 0.001, 0.02), unit="N m", check=reals_of(length=3))

    def setup(self) -> None:
        for name in ("eps_range", "theta_range"):
            lo, hi = getattr(self, name)
            if not -90.0 < lo < 0.0 < hi < 90.0:
                raise ParameterError(f"{name}=({lo!r}, {hi!r}) must satisfy -90 < lo < 0 < "
                                     "hi < 90 degrees")

    def pack(self) -> list[float]:
        ranges = [math.radians(a) for a in (*self.eps_range, *self.theta_range)]
        return [self.K_F, self.g, self.M_h, self.M_w, self.L_a, self.L_w, self.L_h,
                self.J_eps, self.J_theta, self.J_psi, self.V_max, *ranges, *self.friction,
                self.gust_start, self.gust_duration, *self.gust_torque]

    @property
    def G(self) -> float:
        """G = g (M_w L_w - M_h L_a) of (10.6), N m."""
        return float(elevation_gravity_torque(self.params))

    def hover_voltage(self, eps: float = 0.0) -> float:
        """V_f = V_b holding elevation ``eps`` (rad) at theta = 0: (10.2) with eps'' = 0.

        ``L_a u1 = -G cos(eps)`` and ``u1 = 2 K_F V`` by (10.1), (10.3).
        """
        return float(-self.G * math.cos(eps) / (2.0 * self.K_F * self.L_a))

    def angle_range(self, angle: str) -> tuple[float, float]:
        """(lo, hi) in rad of ``"epsilon"`` or ``"theta"``."""
        if angle == "epsilon":
            return float(self.params[EPS_MIN]), float(self.params[EPS_MAX])
        if angle == "theta":
            return float(self.params[THETA_MIN]), float(self.params[THETA_MAX])
        raise ParameterError(f"angle={angle!r} must be 'epsilon' or 'theta' (travel is free)")

    def gust(self, t: float) -> float:
        """The gust profile in [0, 1] at time ``t``."""
        return float(gust_profile(float(t), self.params))


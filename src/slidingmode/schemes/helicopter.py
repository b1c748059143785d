"""Attitude control scheme of the 3-DOF helicopter: decoupling (10.5)-(10.13), sliding
variables (10.31)-(10.33) and the turned-8 desired trajectory of Section 10.5.

Three loops, each a sliding variable of relative degree one,

    sigma_psi   = (psi' - psi_d') + lambda_psi (psi - psi_d)
    sigma_eps   = (eps' - eps_d') + lambda_eps (eps - eps_d)          (10.31)
    sigma_theta = (theta' - theta_d') + lambda_theta (theta - theta_d),

are driven by a :class:`~slidingmode.controllers.multi_loop.MultiLoop` whose
outputs ``(w1*, w2*, w2)`` (integral TWLC (10.34) or super-twisting (10.35))
enter (10.33); (10.8)-(10.11) turn ``(nu1*, nu2*)`` into the collective thrust
u1, (10.4) gives the motor voltages and (10.13) the pitch reference theta_d.

theta_d comes from the controller's output, so it is known only after the
controller has run; it is smoothed by a critically damped second-order filter
of pulsation ``omega_f`` that also yields theta_d' and theta_d'' for (10.31)
and (10.33), and used from the next sample on. The filter is the scheme's only
memory; it lives in the state array ``st`` (layout ``T_PREV ... THETA_F_DOT``),
starts at rest on theta_d = 0 and is reset by the simulator before every run,
so ``params`` stay fixed and one scheme object may serve concurrent runs.
"""

from __future__ import annotations

import math

from slidingmode import registry
from slidingmode.block import as_params
from slidingmode.compiled import compiled
from slidingmode.controllers.multi_loop import MultiLoop
from slidingmode.errors import ParameterError
from slidingmode.params import Param, anything, positive, reals_of
from slidingmode.plants import helicopter as heli
from slidingmode.plants.helicopter import Helicopter3DOF
from slidingmode.registry import register
from slidingmode.schemes.base import Scheme, nominal_plant

# params layout
J_PSI, J_EPS, J_THETA, L_A, L_H, G, K_F = range(7)
PSI_AMP, PSI_OMEGA, PSI_OFFSET, EPS_AMP, EPS_OMEGA, EPS_OFFSET = range(7, 13)
LAM_PSI, LAM_EPS, LAM_THETA, OMEGA_F, THETA_MIN, THETA_MAX, V_MAX = range(13, 20)
Z_INDEX = 20  # six indices: epsilon, epsilon', theta, theta', psi, psi' in z
# state layout: time of the last filter update, filter input (10.13), output and its rate
T_PREV, THETA_RAW, THETA_F, THETA_F_DOT = range(4)
N_STATE = 4

STATES = ("epsilon", "epsilon_dot", "theta", "theta_dot", "psi", "psi_dot")
LOOPS = ("psi", "epsilon", "theta")


@compiled
def turned_eight(t, p):
    """(psi_d, psi_d', psi_d'', eps_d, eps_d', eps_d''): two sine waves, the elevation
    period twice the travel period (Section 10.5)."""
    a, w = p[PSI_AMP], p[PSI_OMEGA]
    b, v = p[EPS_AMP], p[EPS_OMEGA]
    sp, cp = math.sin(w * t), math.cos(w * t)
    se, ce = math.sin(v * t), math.cos(v * t)
    return (p[PSI_OFFSET] + a * sp, a * w * cp, -a * w * w * sp,
            p[EPS_OFFSET] + b * se, b * v * ce, -b * v * v * se)


@compiled
def _advance_pitch_filter(t, p, st):
    """Advance the theta_d filter state ``st`` to ``t`` with its input held (exact solution)."""
    h = t - st[T_PREV]
    if h <= 0.0:
        return
    w = p[OMEGA_F]
    e0 = st[THETA_F] - st[THETA_RAW]
    c = st[THETA_F_DOT] + w * e0
    decay = math.exp(-w * h)
    st[THETA_F] = st[THETA_RAW] + (e0 + c * h) * decay
    st[THETA_F_DOT] = (st[THETA_F_DOT] - w * c * h) * decay
    st[T_PREV] = t


@compiled
def _pitch_filter_acceleration(p, st):
    w = p[OMEGA_F]
    return w * w * (st[THETA_RAW] - st[THETA_F]) - 2.0 * w * st[THETA_F_DOT]


@compiled
def helicopter_sliding(t, z, r, p, st, s):
    """(10.31) with the theta_d filter advanced to ``t``; ``s[3]``, when present,
    records the filtered theta_d."""
    i = Z_INDEX
    psi_d, psi_d1, _, eps_d, eps_d1, _ = turned_eight(t, p)
    _advance_pitch_filter(t, p, st)
    s[0] = (z[int(p[i + 5])] - psi_d1) + p[LAM_PSI] * (z[int(p[i + 4])] - psi_d)
    s[1] = (z[int(p[i + 1])] - eps_d1) + p[LAM_EPS] * (z[int(p[i])] - eps_d)
    s[2] = ((z[int(p[i + 3])] - st[THETA_F_DOT])
            + p[LAM_THETA] * (z[int(p[i + 2])] - st[THETA_F]))
    if s.size > 3:
        s[3] = st[THETA_F]


@compiled
def helicopter_decoupling(t, z, r, u, p, st, w):
    """(10.33), (10.8), (10.10)-(10.11), (10.13) and (10.4): (w1*, w2*, w2) -> (V_f, V_b);
    the new theta_d (10.13) becomes the filter's input ``st[THETA_RAW]``."""
    i = Z_INDEX
    eps, eps_dot = z[int(p[i])], z[int(p[i + 1])]
    theta_dot = z[int(p[i + 3])]
    psi_dot = z[int(p[i + 5])]
    _, psi_d1, psi_d2, _, eps_d1, eps_d2 = turned_eight(t, p)
    nu1_star = p[J_PSI] / p[L_A] * (u[0] - p[LAM_PSI] * (psi_dot - psi_d1) + psi_d2)
    nu2_star = p[J_EPS] / p[L_A] * (u[1] - p[LAM_EPS] * (eps_dot - eps_d1) + eps_d2)
    u2 = p[J_THETA] / p[L_H] * (u[2] - p[LAM_THETA] * (theta_dot - st[THETA_F_DOT])
                                + _pitch_filter_acceleration(p, st))
    nu1 = nu1_star
    cos_eps = math.cos(eps)
    nu2 = nu2_star - p[G] * cos_eps / p[L_A]  # (10.8)
    S = 1.0 if nu2 > 0.0 else (-1.0 if nu2 < 0.0 else 0.0)  # (10.11)
    u1 = S * math.sqrt(nu1 * nu1 / (cos_eps * cos_eps) + nu2 * nu2)  # (10.10)
    # (10.13), kept inside the pitch range; nu2 = 0 asks for a vertical body
    if nu2 != 0.0:
        theta_raw = math.atan(nu1 / (cos_eps * nu2))
    else:
        theta_raw = 0.5 * math.pi if nu1 > 0.0 else (-0.5 * math.pi if nu1 < 0.0 else 0.0)
    st[THETA_RAW] = max(p[THETA_MIN], min(p[THETA_MAX], theta_raw))
    # (10.4), saturated as the motor amplifiers do, so that w is the applied voltage
    w[0] = max(-p[V_MAX], min(p[V_MAX], (u1 + u2) / (2.0 * p[K_F])))
    w[1] = max(-p[V_MAX], min(p[V_MAX], (u1 - u2) / (2.0 * p[K_F])))


@register("scheme", "helicopter-3dof")
class HelicopterScheme(Scheme):
    """Decoupled attitude control of the 3-DOF helicopter, (10.5)-(10.13), (10.31)-(10.33).

    The controller must be a three-loop
    :class:`~slidingmode.controllers.multi_loop.MultiLoop` over
    ``(sigma_psi, sigma_eps, sigma_theta)`` (each loop reading sigma only), its
    outputs ``(w1*, w2*, w2)``. The plant input is ``(V_f, V_b)``. The desired
    trajectory is part of the scheme, so the simulator's reference is unused.
    The recorded ``s`` has a fourth column ``theta_d`` (the filtered (10.13)).

    Parameters
    ----------
    nominal : Helicopter3DOF or dict, optional
        The model of the decoupling (Table 10.1 by default), or its keyword arguments.
    lam : (float, float, float)
        lambda of (10.31) for (psi, epsilon, theta); Table 10.2: (2, 3, 1).
    travel_amplitude, travel_period : float
        psi_d = travel_amplitude sin(2 pi t / travel_period), degrees and s;
        defaults 30 deg, 20 s (travel turns freely).
    elevation_amplitude, elevation_offset : float
        eps_d = elevation_offset + elevation_amplitude sin(pi t / travel_period)
        in degrees, the period twice the travel one; defaults 10 and 0 deg,
        inside the elevation range (-27.5, 30) deg with the pitch and travel
        demands they imply well inside (-45, 45) deg.
    omega_f : float
        Pulsation (rad/s) of the filter giving theta_d and its derivatives.
        Its lag enters the travel loop (psi moves only once theta follows
        theta_d): with the Table 10.2 gains, 4 rad/s makes the travel loop
        oscillate, 10 (the default) tracks; 20 lets the sampled-control
        ripple of theta_d'' through to a pitch loop as slow as Table 10.2's.

    Attributes
    ----------
    nominal_model : Helicopter3DOF
        The model built from ``nominal`` (``config`` holds its keyword arguments).
    """

    sliding_core = staticmethod(helicopter_sliding)
    actuate_core = staticmethod(helicopter_decoupling)

    nominal = Param("model of the decoupling (Table 10.1)", default=None,
                    check=anything("a Helicopter3DOF or its keyword arguments; None: its "
                                   "defaults"))
    lam = Param("lambda of (10.31) for (psi, epsilon, theta); Table 10.2: (2, 3, 1)",
                default=(2.0, 3.0, 1.0), unit="1/s", check=reals_of(positive, length=3))
    travel_amplitude = Param("amplitude of psi_d = A sin(2 pi t / travel_period)",
                             default=30.0, unit="deg")
    travel_period = Param("period of psi_d", default=20.0, unit="s", check=positive)
    elevation_amplitude = Param("amplitude of eps_d = offset + A sin(pi t / travel_period)",
                                default=10.0, unit="deg")
    elevation_offset = Param("offset of eps_d", default=0.0, unit="deg")
    omega_f = Param("pulsation of the filter giving theta_d and its derivatives",
                    default=10.0, unit="rad/s", check=positive)

    def setup(self) -> None:
        self.nominal_model = nominal_plant(Helicopter3DOF, self.nominal)
        self.settle(nominal=dict(self.nominal_model.config))
        lo, hi = (math.degrees(a) for a in self.nominal_model.angle_range("epsilon"))
        low = self.elevation_offset - abs(self.elevation_amplitude)
        high = self.elevation_offset + abs(self.elevation_amplitude)
        if not lo < low <= high < hi:
            raise ParameterError(
                f"elevation_offset +- elevation_amplitude = {self.elevation_offset!r} +- "
                f"{self.elevation_amplitude!r} deg must lie inside the elevation range "
                f"({lo:g}, {hi:g}) deg (Section 10.2)")

    def pack(self) -> list[float]:
        # the channels in z (Z_INDEX on) are known only once bound to the loop (bind)
        nominal = self.nominal_model
        np_ = nominal.params
        omega = 2.0 * math.pi / self.travel_period
        return [
            np_[heli.J_PSI], np_[heli.J_EPS], np_[heli.J_THETA], np_[heli.L_A], np_[heli.L_H],
            nominal.G, np_[heli.K_F],
            math.radians(self.travel_amplitude), omega, 0.0,
            math.radians(self.elevation_amplitude), 0.5 * omega,
            math.radians(self.elevation_offset),
            *self.lam, self.omega_f, *nominal.angle_range("theta"), np_[heli.V_MAX],
            *range(6)]

    def initial_state(self) -> list[float]:
        """The theta_d filter at rest on theta_d = 0."""
        return [0.0] * N_STATE

    def bind(self, estimates: tuple[str, ...], needs: int, n_controls: int,
             plant_inputs: tuple[str, ...]) -> tuple[str, ...]:
        missing = [n for n in STATES if n not in estimates]
        if missing:
            raise ParameterError(f"the helicopter scheme needs the estimates {', '.join(STATES)};"
                                 f" missing {', '.join(missing)}")
        if needs != 3 or n_controls != 3:
            raise ParameterError(
                f"the helicopter scheme needs a three-loop controller reading sigma only "
                f"(needs 3, 3 outputs); got needs {needs}, {n_controls} output(s)")
        if len(plant_inputs) != 2:
            raise ParameterError(f"the plant must take (V_f, V_b); it has {plant_inputs}")
        params = self.pack()
        params[Z_INDEX:Z_INDEX + 6] = [estimates.index(n) for n in STATES]
        self.params = as_params(params)
        self.sliding_names = ("sigma_psi", "sigma_epsilon", "sigma_theta", "theta_d")
        return self.sliding_names

    def desired(self, t: float) -> tuple[float, float]:
        """(psi_d(t), eps_d(t)) in rad."""
        d = turned_eight(float(t), self.params)
        return float(d[0]), float(d[3])


# (psi, epsilon, theta) loops: integral TWLC of Table 10.2 and STWC of Table 10.3
INTEGRAL_TWLC_GAINS = ({"K_m": 0.05, "gamma": 5.0, "alpha": 2.0, "dphi_M": 1.25e-3},
                       {"K_m": 0.05, "gamma": 5.0, "alpha": 2.0, "dphi_M": 1.25e-3},
                       {"K_m": 0.0125, "gamma": 5.0, "alpha": 1.0, "dphi_M": 1.25e-3})
STWC_GAINS = ({"p": 0.25, "q": 0.05}, {"p": 0.35, "q": 0.07}, {"p": 0.3, "q": 0.06})
REST_STATE = (math.radians(-27.5), 0.0, 0.0, 0.0, 0.0, 0.0)  # on the elevation stop


def attitude_loops(controller_id: str, Te: float) -> MultiLoop:
    """The three loops (10.34) or (10.35) with the gains of Table 10.2 or 10.3."""
    gains = {"integral-twisting-like": INTEGRAL_TWLC_GAINS, "super-twisting": STWC_GAINS}
    if controller_id not in gains:
        raise ParameterError(f"controller_id={controller_id!r} must be one of "
                             f"{', '.join(gains)} (Section 10.5)")
    cls = registry.get("controller", controller_id)
    return MultiLoop({name: cls(Te=Te, **g)
                      for name, g in zip(LOOPS, gains[controller_id], strict=True)})

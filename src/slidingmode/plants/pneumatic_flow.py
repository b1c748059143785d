"""Substitute mass-flow model of a three-way servodistributor: ISO 6358 sonic conductance.

The thesis writes the mass flow entering chamber X of the electropneumatic
actuator as (9.3),

    q_mX = alpha(p_X) + beta(p_X, sign(w)) w,

with alpha and beta fifth-order polynomials identified on the bench (Belgharbi
et al. 1999) that the thesis does not print. This module replaces them by the
standard ISO 6358-1:2013 flow law of a pneumatic restriction,

    q_m = C p_u rho_0 sqrt(T_0 / T_u) phi(p_d / p_u),

    phi(r) = 1                                        r <= b         (choked)
    phi(r) = sqrt(1 - ((r - b) / (1 - b))^2)          b < r <= r_l   (subsonic)
    phi(r) = (1 - r) / (1 - r_l) phi(r_l)             r_l < r <= 1   (laminar)

with the sonic conductance ``C``, the critical pressure ratio ``b`` and the
laminar limit ``r_l = 0.999`` of the 2013 standard (which makes the law
Lipschitz at equal pressures, where the square root has an infinite slope).

A three-way valve connects its chamber to the supply for ``w > 0`` and to the
exhaust for ``w < 0``, with an opening proportional to ``w`` up to ``w_max``.
The chamber flow is then exactly of the form (9.3):

    beta(p, +) = C / w_max * flow(p_s -> p),   beta(p, -) = C / w_max * flow(p -> p_e),
    alpha(p)   = lambda_l C (flow(p_s -> p) - flow(p -> p_e)),

``alpha`` being the leakage of the spool at null (a fraction ``lambda_l`` of the
full conductance to each port). The same compiled functions serve the plant
(true parameters) and the control scheme (nominal parameters), so that the
uncertain parts Delta Psi, Delta Phi of (9.10) are the difference of two
parameter sets.

params layout (``ServoValveFlow.params``):
``(p_supply, p_exhaust, C, b, w_max, leakage, T)``.
"""

from __future__ import annotations

import inspect
import math

from slidingmode import validation
from slidingmode.block import as_params
from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError

RHO_0 = 1.185  # kg/m^3, ANR reference density (ISO 8778: 20 C, 1 bar, 65 % RH)
T_0 = 293.15  # K, ANR reference temperature
LAMINAR_RATIO = 0.999  # ISO 6358-1:2013 limit of the subsonic region

# index of each parameter in the layout
P_SUPPLY, P_EXHAUST, CONDUCTANCE, CRITICAL_RATIO, W_MAX, LEAKAGE, TEMPERATURE = range(7)


@compiled
def iso6358_phi(r, b):
    """Flow function phi(p_d/p_u) of ISO 6358-1:2013 for 0 <= r <= 1 (1 when choked)."""
    if r <= b:
        return 1.0
    if r <= LAMINAR_RATIO:
        x = (r - b) / (1.0 - b)
        return math.sqrt(1.0 - x * x)
    x = (LAMINAR_RATIO - b) / (1.0 - b)
    return (1.0 - r) / (1.0 - LAMINAR_RATIO) * math.sqrt(1.0 - x * x)


@compiled
def iso6358_mass_flow(p_up, p_down, C, b, T):
    """Mass flow (kg/s) from ``p_up`` to ``p_down`` through a restriction of conductance C.

    Negative when ``p_down > p_up`` (the flow reverses), zero at equal pressures.
    """
    if p_up >= p_down:
        return C * p_up * RHO_0 * math.sqrt(T_0 / T) * iso6358_phi(p_down / p_up, b)
    return -C * p_down * RHO_0 * math.sqrt(T_0 / T) * iso6358_phi(p_up / p_down, b)


@compiled
def flow_alpha(p, fp, i0):
    """Null-position leakage alpha(p) of (9.3), kg/s (params at ``fp[i0:]``)."""
    C_l = fp[i0 + LEAKAGE] * fp[i0 + CONDUCTANCE]
    b = fp[i0 + CRITICAL_RATIO]
    T = fp[i0 + TEMPERATURE]
    return (iso6358_mass_flow(fp[i0 + P_SUPPLY], p, C_l, b, T)
            - iso6358_mass_flow(p, fp[i0 + P_EXHAUST], C_l, b, T))


@compiled
def flow_beta(p, side, fp, i0):
    """Flow gain beta(p, side) of (9.3), kg/(s V): side > 0 opens to supply, else exhaust."""
    C_w = fp[i0 + CONDUCTANCE] / fp[i0 + W_MAX]
    b = fp[i0 + CRITICAL_RATIO]
    T = fp[i0 + TEMPERATURE]
    if side > 0.0:
        return iso6358_mass_flow(fp[i0 + P_SUPPLY], p, C_w, b, T)
    return iso6358_mass_flow(p, fp[i0 + P_EXHAUST], C_w, b, T)


@compiled
def valve_opening(w, fp, i0):
    """The command ``w`` clipped to the spool travel ``[-w_max, w_max]``."""
    w_max = fp[i0 + W_MAX]
    return max(-w_max, min(w_max, w))


@compiled
def chamber_mass_flow(p, w, fp, i0):
    """q_m = alpha(p) + beta(p, sign(w)) w (9.3), w clipped to the spool travel."""
    wc = valve_opening(w, fp, i0)
    return flow_alpha(p, fp, i0) + flow_beta(p, wc, fp, i0) * wc


class ServoValveFlow:
    """ISO 6358 model of a three-way servodistributor, substitute for the flow of (9.3).

    Parameters
    ----------
    p_supply, p_exhaust : float
        Absolute supply and exhaust pressures (Pa); 7 bar and 1 bar on the
        IRCCyN bench (Section 9.2, the domain of Section 9.2 is 1-7 bar).
    C : float
        Sonic conductance of the fully open valve, m^3/(s Pa). Default 1.5e-8
        (1.5 dm^3/(s bar)): a choked flow of 12 g/s (about 620 Nl/min) from
        7 bar, the size of a proportional servovalve on a 80 mm bore jack.
    b : float
        Critical pressure ratio, 0 <= b < 1 (0.3, typical of spool valves).
    w_max : float
        Command giving the full opening (V); larger commands saturate (10 V).
    leakage : float
        Conductance of each port at null as a fraction of ``C`` (0.005), giving
        the alpha(p) term of (9.3); 0 for a leak-free valve.
    T : float
        Air temperature (K), 293 as in Table 9.1.
    """

    def __init__(self, *, p_supply: float = 7.0e5, p_exhaust: float = 1.0e5,
                 C: float = 1.5e-8, b: float = 0.3, w_max: float = 10.0,
                 leakage: float = 0.005, T: float = 293.0) -> None:
        p_exhaust = validation.positive("p_exhaust", p_exhaust)
        p_supply = validation.greater("p_supply", p_supply, p_exhaust,
                                      "the supply pressure must exceed the exhaust pressure")
        C = validation.positive("C", C)
        b = validation.nonnegative("b", b)
        if not b < LAMINAR_RATIO:
            raise ParameterError(f"b={b!r} must be < {LAMINAR_RATIO} (critical pressure ratio)")
        w_max = validation.positive("w_max", w_max)
        leakage = validation.nonnegative("leakage", leakage)
        T = validation.positive("T", T)
        self.p_supply, self.p_exhaust, self.C, self.b = p_supply, p_exhaust, C, b
        self.w_max, self.leakage, self.T = w_max, leakage, T
        self.params = as_params((p_supply, p_exhaust, C, b, w_max, leakage, T))

    @property
    def config(self) -> dict[str, float]:
        """The keyword arguments that rebuild this model."""
        return {"p_supply": self.p_supply, "p_exhaust": self.p_exhaust, "C": self.C,
                "b": self.b, "w_max": self.w_max, "leakage": self.leakage, "T": self.T}

    def mass_flow(self, p: float, w: float) -> float:
        """Mass flow (kg/s) into a chamber at pressure ``p`` under the command ``w``."""
        return float(chamber_mass_flow(float(p), float(w), self.params, 0))

    def alpha(self, p: float) -> float:
        """alpha(p) of (9.3): the flow at null (leakage), kg/s."""
        return float(flow_alpha(float(p), self.params, 0))

    def beta(self, p: float, side: float) -> float:
        """beta(p, sign(w)) of (9.3), kg/(s V); ``side`` > 0 for the supply side."""
        return float(flow_beta(float(p), float(side), self.params, 0))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.config.items())
        return f"ServoValveFlow({args})"


def flow_from(value: ServoValveFlow | dict[str, float] | None, name: str) -> ServoValveFlow:
    """A flow model from an instance, its keyword arguments or None (the defaults)."""
    if value is None:
        return ServoValveFlow()
    if isinstance(value, ServoValveFlow):
        return value
    if isinstance(value, dict):
        known = inspect.signature(ServoValveFlow).parameters
        unknown = sorted(set(value) - set(known))
        if unknown:
            raise ParameterError(f"{name} has no parameter {', '.join(map(repr, unknown))}; "
                                 f"ServoValveFlow accepts {', '.join(known)}")
        return ServoValveFlow(**value)
    raise ParameterError(f"{name}={value!r} must be a ServoValveFlow or its keyword arguments")


"""Electropneumatic actuator of the IRCCyN bench, (9.1)-(9.3), Table 9.1."""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from slidingmode.block import as_params
from slidingmode.compiled import compiled
from slidingmode.errors import ParameterError
from slidingmode.params import Param, Signal, anything, nonnegative, one_of, positive
from slidingmode.plants.base import Plant
from slidingmode.plants.end_stops import stop_acceleration, stop_projection
from slidingmode.plants.pneumatic_flow import chamber_mass_flow, flow_from
from slidingmode.registry import register

# index of each parameter in Electropneumatic.params; the valve parameters follow
MASS, AREA, HALF_VOLUME, GAS_CONSTANT, TEMPERATURE, POLYTROPIC, FRICTION = range(7)
F_AMPLITUDE, F_FREQUENCY, F_PHASE, STROKE, FULL_STATE = range(7, 12)
FLOW = 12

PRESSURE_MIN = 1.0e5  # Pa, the physical domain of Section 9.2
PRESSURE_MAX = 7.0e5
VELOCITY_MAX = 1.0  # m/s


@compiled
def external_force(t, p):
    """F_ext(t) = F sin(2 pi f t + phase): the perturbation actuator of Section 9.3."""
    return p[F_AMPLITUDE] * math.sin(2.0 * math.pi * p[F_FREQUENCY] * t + p[F_PHASE])


@compiled
def external_force_rate(t, p):
    """dF_ext/dt, which enters Psi in (9.9) and (9.17)."""
    omega = 2.0 * math.pi * p[F_FREQUENCY]
    return p[F_AMPLITUDE] * omega * math.cos(omega * t + p[F_PHASE])


@compiled
def electropneumatic_rhs(t, x, w, p, dx):
    """(9.1)-(9.3) with x = (p_P, p_N, v, y) and a rigid end-of-stroke stop at +-stroke.

    The N chamber's valve is driven by -w, so q_mN = alpha(p_N) - beta(p_N, -sign w) w.
    """
    p_P, p_N, v, y = x[0], x[1], x[2], x[3]
    S = p[AREA]
    rT = p[GAS_CONSTANT] * p[TEMPERATURE]
    k = p[POLYTROPIC]
    # (9.2); the projection keeps |y| <= stroke < V_0/S, so both volumes stay positive
    V_P = p[HALF_VOLUME] + S * y
    V_N = p[HALF_VOLUME] - S * y
    q_P = chamber_mass_flow(p_P, w[0], p, FLOW)
    q_N = chamber_mass_flow(p_N, -w[0], p, FLOW)
    force = S * (p_P - p_N) - p[FRICTION] * v - external_force(t, p)
    # at a stop, the end cap takes any force pushing the piston further out
    dv = stop_acceleration(y, v, force / p[MASS], -p[STROKE], p[STROKE])
    dx[0] = k * rT / V_P * (q_P - S * p_P * v / rT)
    dx[1] = k * rT / V_N * (q_N + S * p_N * v / rT)
    dx[2] = dv
    dx[3] = v


@compiled
def electropneumatic_stop(t, x, p):
    """End-of-stroke stop: the piston rests on the cap, an outward velocity is absorbed."""
    stop_projection(x, 3, 2, -p[STROKE], p[STROKE])


@compiled
def electropneumatic_measure(t, x, p, y):
    """(y, p_P, p_N), the sensors of the bench (Section 9.2), or (y, v, p_P, p_N)."""
    y[0] = x[3]
    if p[FULL_STATE] > 0.0:
        y[1] = x[2]
        y[2] = x[0]
        y[3] = x[1]
    else:
        y[1] = x[0]
        y[2] = x[1]


@register("plant", "electropneumatic")
class Electropneumatic(Plant):
    """Double-acting electropneumatic actuator with two 3-way servodistributors, (9.1)-(9.3).

    State ``x = (p_P, p_N, v, y)``: chamber pressures (Pa, absolute), piston
    velocity (m/s) and position (m); input ``w`` the servodistributor command
    (V). Chamber P is fed for ``w > 0`` and exhausted for ``w < 0``; chamber N
    the other way round.

    Parameters
    ----------
    M, S, V0, r, T, k, b_v : float
        Table 9.1: load mass 3.4 kg, piston area 0.0045 m^2, half-cylinder
        volume 3.40e-4 m^3, gas constant 287 J/(kg K), temperature 293 K,
        polytropic constant 1.2, viscous friction 50 N s/m.
    F_amplitude, F_frequency, F_phase : float
        External force ``F_ext(t) = F sin(2 pi f t + phase)`` of the
        perturbation actuator; Section 9.3: 500 N at 0.1 Hz.
    stroke : float
        Half stroke (m): the piston stops at ``|y| = stroke`` (72 mm, Section 9.2).
        Must stay below ``V0/S`` (75.6 mm) so that no chamber volume vanishes.
    flow : ServoValveFlow or dict, optional
        The servodistributor model (substitute for the polynomials of (9.3));
        the defaults of :class:`ServoValveFlow` otherwise. ``config`` holds its
        keyword arguments.
    outputs : {"measured", "full-state"}
        ``"measured"``: ``(y, p_P, p_N)``, the sensors of the bench;
        ``"full-state"``: ``(y, v, p_P, p_N)``.

    Attributes
    ----------
    valve : ServoValveFlow
        The servodistributor model built from ``flow``.

    Notes
    -----
    (9.3) writes ``beta(p_P, sign(w))`` in the flow of chamber N; the flow of a
    valve depends on the pressure of the chamber it feeds, so this model uses
    ``beta(p_N, -sign(w))`` (the N valve is driven by ``-w``).
    """

    state_names: ClassVar[tuple[str, ...]] = (
        Signal("p_P", "pressure of chamber P (9.1)", "Pa"),
        Signal("p_N", "pressure of chamber N (9.1)", "Pa"),
        Signal("v", "piston velocity (9.1)", "m/s"),
        Signal("y", "piston position (9.1)", "m"))
    input_names: ClassVar[tuple[str, ...]] = (Signal("w", "servodistributor input (9.3)", "V"),)
    rhs_core = staticmethod(electropneumatic_rhs)
    measure_core = staticmethod(electropneumatic_measure)
    project_core = staticmethod(electropneumatic_stop)

    M = Param("load mass M (Table 9.1)", default=3.4, unit="kg", check=positive)
    S = Param("piston area S (Table 9.1)", default=0.0045, unit="m^2", check=positive)
    V0 = Param("half-cylinder volume V_0 of (9.2) (Table 9.1)", default=3.40e-4, unit="m^3",
               check=positive)
    r = Param("gas constant r of air (Table 9.1)", default=287.0, unit="J/(kg K)",
              check=positive)
    T = Param("air temperature T (Table 9.1)", default=293.0, unit="K", check=positive)
    k = Param("polytropic constant k of (9.1) (Table 9.1)", default=1.2, check=positive)
    b_v = Param("viscous friction b_v of (9.1) (Table 9.1)", default=50.0, unit="N s/m",
                check=nonnegative)
    F_amplitude = Param("amplitude F of the external force F sin(2 pi f t + phase) "
                        "(Section 9.3)", default=500.0, unit="N")
    F_frequency = Param("frequency f of the external force (Section 9.3)", default=0.1,
                        unit="Hz", check=nonnegative)
    F_phase = Param("phase of the external force", default=0.0, unit="rad")
    stroke = Param("half stroke: the piston stops at |y| = stroke (Section 9.2); < V0/S",
                   default=0.072, unit="m", check=positive)
    flow = Param("servodistributor model, substitute for (9.3)", default=None,
                 check=anything("a ServoValveFlow or its keyword arguments; None: its "
                                "defaults"))
    outputs = Param("measured outputs: 'measured' (y, p_P, p_N), the sensors of the bench, "
                    "or 'full-state' (y, v, p_P, p_N)", default="measured",
                    check=one_of("measured", "full-state"))

    def setup(self) -> None:
        if not self.stroke < self.V0 / self.S:
            raise ParameterError(
                f"stroke={self.stroke!r} must be < V0/S = {self.V0 / self.S:.6g} m, or a "
                "chamber volume (9.2) vanishes at the end of stroke")
        self.valve = flow_from(self.flow, "flow")
        self.settle(flow=self.valve.config)
        # position first: a single-channel differentiator reads channel 0 by default
        self.output_names = (("y", "v", "p_P", "p_N") if self.outputs == "full-state"
                             else ("y", "p_P", "p_N"))

    def pack(self) -> list[float]:
        return [self.M, self.S, self.V0, self.r, self.T, self.k, self.b_v, self.F_amplitude,
                self.F_frequency, self.F_phase, self.stroke,
                1.0 if self.outputs == "full-state" else 0.0, *self.valve.params]

    def external_force(self, t: float) -> float:
        """F_ext(t) in N."""
        return float(external_force(float(t), self.params))

    def in_domain(self, x: np.ndarray, tol: float = 0.0) -> bool:
        """True when ``x`` lies in the physical domain of Section 9.2 (to ``tol`` relative)."""
        x = as_params(x)
        lo, hi = PRESSURE_MIN * (1.0 - tol), PRESSURE_MAX * (1.0 + tol)
        return bool(lo <= x[0] <= hi and lo <= x[1] <= hi
                    and abs(x[2]) <= VELOCITY_MAX * (1.0 + tol)
                    and abs(x[3]) <= self.stroke * (1.0 + tol))

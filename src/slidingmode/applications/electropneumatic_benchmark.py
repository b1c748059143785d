"""The electropneumatic benchmark of Section 9.3: reference (9.5), initial state (9.4), settings."""

from __future__ import annotations

import math
from typing import Any

from slidingmode import registry, validation
from slidingmode.applications.base import Scheme
from slidingmode.applications.electropneumatic import ElectropneumaticRD2, ElectropneumaticRD3
from slidingmode.compiled import compiled
from slidingmode.controllers.tuning import Bounds
from slidingmode.differentiators.twisting_like import TwistingLike
from slidingmode.errors import ParameterError
from slidingmode.plants.electropneumatic import Electropneumatic
from slidingmode.references import Reference
from slidingmode.registry import register

TE = 1.0e-3  # s, sampling period of the experiments (Section 9.3)
INITIAL_STATE = (1.0e5, 1.0e5, 0.0, 0.07)  # (p_P, p_N, v, y) of (9.4)
# sigma'' = a + b u bounds used on the bench (after (9.14))
BOUNDS = Bounds(a_M=500.0, b_m=0.99, b_M=1.01)
# twisting-like differentiator of the velocity (and of the acceleration for TWC), (9.6)
DIFFERENTIATOR = {"K_m": 0.5, "gamma": 6.0, "a_M": 0.1, "b_m": 1.0, "b_M": 1.0}
# the gains used here instead (see docs/plants/electropneumatic.md): (9.6) follows
# accelerations up to gamma K_m = 3 m/s^2 only, an order below those of the first
# second, and its velocity lag destabilises every loop of the simulated bench
SIMULATION_DIFFERENTIATOR = {"L": 20.0, "K_m": 40.0, "gamma": 6.0}
# the quasi-continuous controller reads sigma' with full weight: a quieter estimate
QUIET_DIFFERENTIATOR = {"L": 5.0, "K_m": 10.0, "gamma": 6.0}
RESPONSE_TOLERANCE = 5.0e-3  # m: converged once |y - y_ref| stays below 5 mm (Section 9.4.2)
WAVEFORM_CHANGES = (0.0, 20.0, 30.0)  # s, instants after which response times are measured


@compiled
def benchmark_reference_core(t, p, r):
    """(9.5): A cos(omega_1 t) up to t_1, 0 until t_2, A cos(omega_2 t) after.

    params: ``(A, omega_1, omega_2, t_1, t_2)``; derivatives exact between the jumps.
    """
    A = p[0]
    if t <= p[3]:
        omega = p[1]
    elif t < p[4]:
        r[0] = 0.0
        r[1] = 0.0
        r[2] = 0.0
        r[3] = 0.0
        return
    else:
        omega = p[2]
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    r[0] = A * c
    r[1] = -A * omega * s
    r[2] = -A * omega * omega * c
    r[3] = A * omega * omega * omega * s


@register("reference", "electropneumatic-benchmark")
class ElectropneumaticBenchmark(Reference):
    """Position reference (9.5): 0.04 cos(0.2 pi t), then 0 on (20, 30) s, then 0.04 cos(0.4 pi t).

    Parameters
    ----------
    amplitude : float
        A in m (0.04).
    omega_1, omega_2 : float
        Pulsations of the slow and fast waves, rad/s (0.2 pi and 0.4 pi).
    t_1, t_2 : float
        End of the slow wave and start of the fast one, s (20 and 30).

    Notes
    -----
    (9.5) is printed with reversed inequalities ("0 >= t >= 20 s"); the
    reading ``0 <= t <= 20``, ``30 <= t <= 50`` is the only one that defines a
    signal, and it matches Figure 9.3. After 50 s the fast wave continues.
    """

    core = staticmethod(benchmark_reference_core)

    def __init__(self, *, amplitude: float = 0.04, omega_1: float = 0.2 * math.pi,
                 omega_2: float = 0.4 * math.pi, t_1: float = 20.0, t_2: float = 30.0) -> None:
        amplitude = validation.real("amplitude", amplitude)
        omega_1 = validation.positive("omega_1", omega_1)
        omega_2 = validation.positive("omega_2", omega_2)
        t_1 = validation.nonnegative("t_1", t_1)
        t_2 = validation.real("t_2", t_2)
        if t_2 < t_1:
            raise ParameterError(f"t_2={t_2!r} must be >= t_1={t_1!r}")
        super().__init__(params=(amplitude, omega_1, omega_2, t_1, t_2), amplitude=amplitude,
                         omega_1=omega_1, omega_2=omega_2, t_1=t_1, t_2=t_2)


# controller parameters on the bench: Table 9.2, Table 9.4 and Section 9.5.2
_TWLC_BOUNDS = {"a_M": BOUNDS.a_M, "b_m": BOUNDS.b_m, "b_M": BOUNDS.b_M}
CONTROLLERS: dict[str, dict[str, float]] = {
    "twisting": {"K1": 7500.0, "K2": 5000.0},
    "2smofc": {"K_m": 2500.0, "gamma": 5.0},
    "twisting-like": {"K_m": 2500.0, "gamma": 5.0, **_TWLC_BOUNDS},
    "adaptive-2smofc": {"K_m0": 2000.0, "gamma": 5.0, "Gamma": 800.0, "beta": 4.1},
    "adaptive-twisting-like": {"K_m0": 2000.0, "gamma": 5.0, "Gamma": 800.0, "beta": 8.0,
                               "epsilon": 100.0, "K_max": 3500.0, **_TWLC_BOUNDS},
    "adaptive-3smc": {"K_m0": 2000.0, "K_mm": 100.0, "mu": 150.0, "alpha": 2.0, "gamma": 5.0,
                      "Lambda": 800.0},
    "quasi-continuous": {"r": 3, "alpha": 3500.0},
}
RELATIVE_DEGREE_3 = ("adaptive-3smc", "3smc", "quasi-continuous")


def benchmark_loop(controller_id: str, plant: Electropneumatic | None = None) -> dict[str, Any]:
    """The blocks of the benchmark under ``controller_id``, as keyword arguments of simulate.

    The scheme is (9.7)-(9.12) (relative degree 2) or (9.15)-(9.19) (3SMC and
    the quasi-continuous controller); the velocity comes from the twisting-like
    differentiator of the measured position, and for the twisting control the
    acceleration from a second, cascaded one (Figure 9.4). ``plant`` defaults
    to the bench of Table 9.1 with the 500 N, 0.1 Hz force.
    """
    if controller_id not in CONTROLLERS:
        raise ParameterError(f"controller_id={controller_id!r} must be one of "
                             f"{', '.join(CONTROLLERS)} (the controllers of Chapter 9)")
    cls = registry.get("controller", controller_id)
    if controller_id in RELATIVE_DEGREE_3:
        scheme: Scheme = ElectropneumaticRD3()
    else:
        scheme = ElectropneumaticRD2(
            acceleration="estimate" if controller_id == "twisting" else "model")
    gains = QUIET_DIFFERENTIATOR if controller_id == "quasi-continuous" else (
        SIMULATION_DIFFERENTIATOR)
    order = 2 if controller_id == "twisting" else 1
    return {"plant": plant or Electropneumatic(), "controller": cls(Te=TE, **CONTROLLERS[
        controller_id]), "estimator": TwistingLike(Te=TE, order=order, **gains),
            "scheme": scheme, "reference": ElectropneumaticBenchmark(), "Te": TE, "dt": 1e-4,
            "x0": INITIAL_STATE}

"""The electropneumatic benchmark of Section 9.3: reference (9.5), initial state (9.4), settings."""

from __future__ import annotations

from typing import Any

from slidingmode import registry
from slidingmode.controllers.tuning import Bounds
from slidingmode.differentiators.twisting_like import TwistingLike
from slidingmode.errors import ParameterError
from slidingmode.plants.electropneumatic import Electropneumatic
from slidingmode.references.electropneumatic_benchmark import ElectropneumaticBenchmark
from slidingmode.schemes.base import Scheme
from slidingmode.schemes.electropneumatic import ElectropneumaticRD2, ElectropneumaticRD3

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

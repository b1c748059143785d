"""slidingmode: sliding-mode control, after X. Yan's 2016 thesis.

Controllers, differentiators, plants and control schemes behind one
discrete-time interface, and a compiled sampled-data simulator.
"""

from slidingmode import (
    controllers,
    differentiators,
    plants,
    references,
    registry,
    schemes,
)
from slidingmode._version import __version__
from slidingmode.checker import check_block
from slidingmode.digital import DigitalController
from slidingmode.errors import (
    BlockError,
    ConfigError,
    ParameterError,
    SimulationDiverged,
    TheoremConditionWarning,
)
from slidingmode.sim import BatchResult, Noise, SimResult, load_run, simulate, simulate_batch
from slidingmode.stepper import PlantStepper

__all__ = [
    "BatchResult",
    "BlockError",
    "ConfigError",
    "DigitalController",
    "Noise",
    "ParameterError",
    "PlantStepper",
    "SimResult",
    "SimulationDiverged",
    "TheoremConditionWarning",
    "__version__",
    "check_block",
    "controllers",
    "differentiators",
    "load_run",
    "plants",
    "references",
    "registry",
    "schemes",
    "simulate",
    "simulate_batch",
]

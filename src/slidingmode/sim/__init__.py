"""The sampled-data simulation engine."""

from slidingmode.sim.batch import BatchResult, simulate_batch
from slidingmode.sim.engine import simulate
from slidingmode.sim.noise import Noise
from slidingmode.sim.result import SimResult, load, load_run

__all__ = ["BatchResult", "Noise", "SimResult", "load", "load_run", "simulate",
           "simulate_batch"]

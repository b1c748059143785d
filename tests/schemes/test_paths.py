"""The compiled and pure-Python loops compute the same bits for the plants and schemes here."""

import numpy as np
import pytest

from slidingmode.plants.helicopter import Helicopter3DOF
from slidingmode.schemes.electropneumatic_benchmark import benchmark_loop
from slidingmode.schemes.helicopter import REST_STATE, HelicopterScheme, attitude_loops
from slidingmode.sim.engine import simulate


@pytest.mark.parametrize("controller_id", ["twisting-like", "quasi-continuous"])
def test_electropneumatic_paths_agree(controller_id):
    runs = [simulate(**benchmark_loop(controller_id), t_final=0.05, path=path)
            for path in ("compiled", "python")]
    assert np.array_equal(runs[0].x, runs[1].x) and np.array_equal(runs[0].w, runs[1].w)


def test_helicopter_paths_agree():
    runs = [simulate(Helicopter3DOF(), attitude_loops("integral-twisting-like", 0.01), Te=0.01,
                     dt=0.005, t_final=1.0, x0=REST_STATE, scheme=HelicopterScheme(), path=path)
            for path in ("compiled", "python")]
    assert np.array_equal(runs[0].x, runs[1].x) and np.array_equal(runs[0].s, runs[1].s)

"""The loop at its exact boundaries: a divergence limit is inclusive (|x_i| <= limit_i
passes, one step beyond stops), and the sensor rounds to the nearest quantization level."""

from __future__ import annotations

import pytest

from slidingmode import Noise, simulate
from slidingmode.errors import SimulationDiverged
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator

from .loop_blocks import ConstantInput

# z1'' = 1 from rest with dyadic steps: RK4 is exact on the quadratic, z1(t) = t^2/2 to the bit
LOOP = {"Te": 0.25, "dt": 0.25, "x0": [0.0, 0.0], "limits": {"z1": 0.5}}


@pytest.mark.parametrize("path", ["compiled", "python"])
def test_a_state_exactly_on_its_limit_is_inside(path: str) -> None:
    plant, ctrl = PerturbedDoubleIntegrator(A=0.0), ConstantInput(Te=0.25, c=1.0)
    res = simulate(plant, ctrl, t_final=1.0, path=path, **LOOP)
    assert res.x_final.tolist() == [0.5, 1.0]  # z1(1) = 1/2 = the limit
    with pytest.raises(SimulationDiverged) as caught:
        simulate(plant, ctrl, t_final=1.25, path=path, **LOOP)
    assert (caught.value.time, caught.value.state, caught.value.value) == (1.25, "z1", 1.25**2 / 2)


@pytest.mark.parametrize(("z1", "level"), [(0.3, 0.25), (0.4, 0.5), (0.375, 0.5), (-0.375, -0.25),
                                           (-0.4, -0.5)])
def test_quantization_rounds_to_the_nearest_level_ties_up(z1: float, level: float) -> None:
    """y = q floor(y/q + 1/2): the nearest multiple of q = 0.25, a tie (1.5 q) going up."""
    res = simulate(PerturbedDoubleIntegrator(A=0.0), ConstantInput(Te=0.25, c=0.0), Te=0.25,
                   dt=0.25, t_final=0.5, x0=[z1, 0.0], noise=Noise("none", 0.0, 0.25))
    assert res.y[:, 0].tolist() == [level, level]

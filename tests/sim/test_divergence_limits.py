"""The divergence limits are inclusive: |x_i| <= limit_i passes, one step beyond it stops."""

from __future__ import annotations

import pytest

from slidingmode import simulate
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

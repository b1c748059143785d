"""Each registered integrator has the order it declares and computes the same bits on both paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slidingmode import simulate
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from slidingmode.sim import engine
from slidingmode.sim.integrators import INTEGRATORS

from .loop_blocks import ConstantInput

A, OMEGA, C, T = 5.0, 2.0, -1.5, 2.0
X0 = (1.0, 0.5)


def exact(t: float) -> np.ndarray:
    """(5.1) with b = 1 under u = C, a linear ODE: z2' = C + A sin(omega t), z1' = z2."""
    z2 = X0[1] + C * t + A / OMEGA * (1.0 - math.cos(OMEGA * t))
    z1 = (X0[0] + X0[1] * t + C * t * t / 2.0 + A / OMEGA * t
          - A / OMEGA**2 * math.sin(OMEGA * t))
    return np.array([z1, z2])


def final_error(method: str, dt: float) -> float:
    res = simulate(PerturbedDoubleIntegrator(A=A, omega=OMEGA), ConstantInput(Te=0.1, c=C),
                   Te=0.1, dt=dt, t_final=T, x0=X0, method=method)
    return float(np.max(np.abs(res.x_final - exact(res.t_end))))


def test_the_registry_is_what_simulate_accepts() -> None:
    assert engine.METHODS is INTEGRATORS
    assert {name: i.order for name, i in INTEGRATORS.items()} == {"rk4": 4, "euler": 1}
    assert all(i.name == name for name, i in INTEGRATORS.items())


@pytest.mark.parametrize("method", sorted(INTEGRATORS))
def test_each_integrator_converges_with_its_order(method: str) -> None:
    dts = [0.1 / m for m in (1, 2, 4, 8)]
    errs = [final_error(method, dt) for dt in dts]
    slope = float(np.polyfit(np.log(dts), np.log(errs), 1)[0])
    assert abs(slope - INTEGRATORS[method].order) < 0.2, (slope, errs)


@pytest.mark.parametrize("method", sorted(INTEGRATORS))
def test_each_integrator_computes_the_same_bits_on_both_paths(method: str) -> None:
    args = {"Te": 0.1, "dt": 0.025, "t_final": T, "x0": X0, "method": method,
            "record_steps": 1}
    plant, ctrl = PerturbedDoubleIntegrator(A=A, omega=OMEGA), ConstantInput(Te=0.1, c=C)
    fast, slow = simulate(plant, ctrl, **args), simulate(plant, ctrl, path="python", **args)
    assert fast.path == "compiled" and slow.path == "python"
    assert np.array_equal(fast.step_x, slow.step_x)

"""A scheme's memory is its state array: params stay fixed, concurrent runs stay apart."""

import numpy as np
import pytest

from slidingmode.plants.helicopter import Helicopter3DOF
from slidingmode.schemes.base import LinearScheme
from slidingmode.schemes.helicopter import (
    N_STATE,
    REST_STATE,
    THETA_F,
    HelicopterScheme,
    attitude_loops,
)
from slidingmode.sim.batch import simulate_batch
from slidingmode.sim.engine import simulate
from slidingmode.sim.noise import Noise

TE = 0.01
STATES = ("epsilon", "epsilon_dot", "theta", "theta_dot", "psi", "psi_dot")
LOOP = {"Te": TE, "dt": 0.005, "noise": Noise("uniform", 1e-4)}
# two runs that differ: another start on the travel axis, another noise seed
X0 = np.array([REST_STATE, (*REST_STATE[:4], 0.3, 0.0)])
SEEDS = (0, 1)


@pytest.mark.parametrize("path", ["compiled", "python"])
def test_a_run_leaves_the_helicopter_params_unchanged(path):
    scheme = HelicopterScheme()
    scheme.bind(STATES, 3, 3, ("V_f", "V_b"))  # what simulate binds: the same params
    bound = scheme.params.copy()
    res = simulate(Helicopter3DOF(), attitude_loops("super-twisting", TE), t_final=2.0,
                   x0=REST_STATE, scheme=scheme, path=path, **LOOP)
    assert np.array_equal(scheme.params, bound)
    # the run did move the pitch filter, in the state array
    assert scheme.state[THETA_F] != 0.0
    assert scheme.state[THETA_F] == res.s[-1, 3]


def test_concurrent_batch_runs_of_one_scheme_equal_sequential_runs():
    """Both runs share one scheme (and controller) object and run on two threads at once."""
    scheme = HelicopterScheme()
    controller = attitude_loops("integral-twisting-like", TE)
    batch = simulate_batch(Helicopter3DOF(), controller, t_final=120.0, x0=X0, scheme=scheme,
                           seed=list(SEEDS), decimate=1, workers=2, **LOOP)
    sequential = [simulate(Helicopter3DOF(), controller, t_final=120.0, x0=x0, scheme=scheme,
                           seed=seed, **LOOP) for x0, seed in zip(X0, SEEDS, strict=True)]
    assert not np.array_equal(sequential[0].x, sequential[1].x)
    for run, alone in zip(batch.trajectories, sequential, strict=True):
        for group in ("x", "z", "s", "u", "w"):
            assert np.array_equal(getattr(run, group), getattr(alone, group)), group
        assert np.array_equal(run.x_final, alone.x_final)


def test_reset_restores_the_initial_state_in_place():
    scheme = HelicopterScheme()
    state = scheme.state
    assert state.dtype == np.float64 and np.array_equal(state, np.zeros(N_STATE))
    simulate(Helicopter3DOF(), attitude_loops("super-twisting", TE), t_final=2.0,
             x0=REST_STATE, scheme=scheme, **LOOP)
    assert scheme.state is state and np.any(state != 0.0)
    scheme.reset()
    assert scheme.state is state and np.array_equal(state, np.zeros(N_STATE))


def test_a_scheme_without_memory_has_one_zero_of_state():
    scheme = LinearScheme()
    assert scheme.state.dtype == np.float64 and np.array_equal(scheme.state, [0.0])
    scheme.state[0] = 5.0
    scheme.reset()
    assert np.array_equal(scheme.state, [0.0])

"""simulate_batch: each run is simulate()'s run, metrics streamed equal metrics recorded."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slidingmode import Noise, ParameterError, SimulationDiverged, metrics, simulate
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from slidingmode.sim import engine
from slidingmode.sim.batch import simulate_batch, window_samples

LOOP = {"Te": 0.01, "dt": 0.001, "t_final": 6.0}
GAINS = (10.0, 15.0, 20.0)
X0 = np.array([[10.0, 10.0], [-4.0, 2.0], [1.0, -8.0]])
SEEDS = (3, 4, 5)
NOISE = Noise("uniform", 1e-3)


@pytest.fixture(scope="module")
def batch():
    controllers = [Twisting(Te=0.01, K_m=k, gamma=5.0) for k in GAINS]
    return simulate_batch(PerturbedDoubleIntegrator(), controllers, x0=X0, seed=SEEDS,
                          noise=NOISE, band=0.02, decimate=1, workers=2, **LOOP)


@pytest.fixture(scope="module")
def singles():
    return [simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=k, gamma=5.0), x0=x0,
                     seed=seed, noise=NOISE, **LOOP)
            for k, x0, seed in zip(GAINS, X0, SEEDS, strict=True)]


def test_every_run_is_the_single_run_bit_for_bit(batch, singles) -> None:
    assert list(batch.metrics["run"]) == [0, 1, 2]
    assert list(batch.metrics["seed"]) == list(SEEDS)
    for traj, single in zip(batch.trajectories, singles, strict=True):
        for group in ("x", "y", "s", "u"):
            assert np.array_equal(getattr(traj, group), getattr(single, group)), group
        assert np.array_equal(traj.info["K"], single.info["K"])
        assert np.array_equal(traj.x_final, single.x_final)


def test_streamed_metrics_equal_the_recorded_ones(batch, singles) -> None:
    first, stop = window_samples(0.01, 600, None)
    for (_, row), single in zip(batch.metrics.iterrows(), singles, strict=True):
        mask = metrics.window_mask(single.t, (0.9 * single.t_end, single.t[-1]))
        assert np.flatnonzero(mask)[0] == first and np.flatnonzero(mask)[-1] == stop - 1
        for col, values in (("s.sigma", single.s[:, 0]), ("s.sigma_dot", single.s[:, 1]),
                            ("x.z1", single.x[:, 0]), ("u.u", single.u[:, 0]),
                            ("info.K", single.info["K"])):
            expected = metrics.signal_stats(values[mask])
            for stat, value in expected.items():
                assert row[f"{col}.{stat}"] == pytest.approx(value, rel=1e-12, abs=1e-15), col
        assert row["convergence_time"] == metrics.convergence_time(single.t, single.s[:, 0], 0.02)
        assert row["total_variation_u"] == metrics.total_variation(single.u[mask, 0])
        assert row["x_final.z2"] == single.x_final[1]


def test_results_do_not_depend_on_the_number_of_threads(batch) -> None:
    controllers = [Twisting(Te=0.01, K_m=k, gamma=5.0) for k in GAINS]
    serial = simulate_batch(PerturbedDoubleIntegrator(), controllers, x0=X0, seed=SEEDS,
                            noise=NOISE, band=0.02, workers=1, **LOOP)
    assert serial.trajectories is None
    assert serial.metrics.equals(batch.metrics)


def test_decimated_trajectories_do_not_depend_on_the_chunk_size(batch, monkeypatch) -> None:
    monkeypatch.setattr(engine, "CHUNK_SAMPLES", 37)
    controllers = [Twisting(Te=0.01, K_m=k, gamma=5.0) for k in GAINS]
    chunked = simulate_batch(PerturbedDoubleIntegrator(), controllers, x0=X0, seed=SEEDS,
                             noise=NOISE, band=0.02, decimate=7, **LOOP)
    assert chunked.metrics.equals(batch.metrics)
    for thin, full in zip(chunked.trajectories, batch.trajectories, strict=True):
        assert np.array_equal(thin.t, full.t[::7]) and np.array_equal(thin.x, full.x[::7])


def test_runs_reach_the_real_sliding_set_from_anywhere() -> None:
    # Theorem 3.3: |z1| = O(Te^2), |z2| = O(Te) once sliding; 12 random starts.
    x0 = np.random.default_rng(1).uniform(-10.0, 10.0, (12, 2))
    res = simulate_batch(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15.0, gamma=5.0),
                         x0=x0, window=(5.0, 6.0), **LOOP).metrics
    assert (res["status"] == "ok").all()
    assert res["x.z1.max_abs"].max() < 0.05 and res["x.z2.max_abs"].max() < 1.5
    assert res["s.sigma.max_abs"].max() < 100 * 0.01**2


def test_a_diverged_run_is_reported_and_the_others_finish() -> None:
    ctrl = Twisting(Te=0.01, K_m=15.0, gamma=5.0)
    x0 = [[10.0, 10.0], [0.1, 0.0]]
    res = simulate_batch(PerturbedDoubleIntegrator(), ctrl, x0=x0, limits={"z1": 10.5},
                         **LOOP).metrics
    with pytest.raises(SimulationDiverged) as info:
        simulate(PerturbedDoubleIntegrator(), ctrl, x0=x0[0], limits={"z1": 10.5}, **LOOP)
    assert list(res["status"]) == ["diverged", "ok"]
    assert res.loc[0, "t_end"] == info.value.time and res.loc[0, "diverged_state"] == "z1"
    assert math.isnan(res.loc[0, "s.sigma.rms"]) and not math.isnan(res.loc[1, "s.sigma.rms"])


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"seed": [1, 2]}, "seed has 2 entries; the batch has 3 runs"),
    ({"x0": [[1.0, 0.0], [2.0, 0.0]]}, "x0 has 2 rows; the batch has 3 runs"),
    ({"window": (7.0, 8.0)}, r"window=\[7.0, 8.0\] holds no sample"),
    ({"window": (3.0, 2.0)}, r"must have window\[1\] >= window\[0\]"),
    ({"band": -1.0}, "band=-1.0 must be > 0"),
    ({"workers": 0}, "workers=0 must be >= 1"),
])
def test_bad_batch_arguments_are_named(kwargs, match) -> None:
    args = {"x0": [1.0, 0.0], "seed": (1, 2, 3)} | LOOP | kwargs
    controllers = [Twisting(Te=0.01, K_m=k, gamma=5.0) for k in GAINS]
    with pytest.raises(ParameterError, match=match):
        simulate_batch(PerturbedDoubleIntegrator(), controllers, **args)


def failing_plant(fail_at: int, calls: list):
    """A plain-Python double integrator whose ``fail_at``-th evaluation raises."""
    from slidingmode.plants.base import Plant

    def failing_rhs(t, x, w, p, dx):
        calls.append(t)
        if len(calls) == fail_at:
            raise RuntimeError("plant failed")
        dx[0] = x[1]
        dx[1] = w[0]

    class Failing(Plant):
        state_names = ("z1", "z2")
        rhs_core = staticmethod(failing_rhs)

    return Failing()


@pytest.mark.parametrize("workers", [1, 2])
def test_an_error_inside_a_run_reaches_the_caller_and_no_run_starts_after_it(workers) -> None:
    calls: list = []
    with pytest.raises(RuntimeError, match="plant failed"):
        simulate_batch(failing_plant(40, calls), Twisting(Te=0.01, K_m=15.0, gamma=5.0),
                       x0=np.ones((20, 2)), workers=workers, Te=0.01, dt=0.01, t_final=1.0)
    if workers == 1:  # 400 evaluations a run: the first run fails, no other starts
        assert len(calls) == 40

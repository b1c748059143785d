"""The engine against exact solutions: integration, hold, noise, paths, divergence."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from slidingmode import Noise, ParameterError, SimulationDiverged, simulate
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.plants.double_integrators import FirstOrderExample, PerturbedDoubleIntegrator
from slidingmode.references import Sines
from slidingmode.schemes.base import LinearScheme
from slidingmode.sim import engine

from .loop_blocks import (
    BlowUp,
    ConstantInput,
    PlainPythonDoubleIntegrator,
    ReciprocalInput,
    SampleTimeInput,
)


def slope(xs, ys) -> float:
    return float(np.polyfit(np.log(xs), np.log(ys), 1)[0])


def test_double_integrator_under_constant_input_is_exact_with_rk4() -> None:
    plant = PerturbedDoubleIntegrator(A=0.0)
    res = simulate(plant, ConstantInput(Te=0.1, c=-2.0), Te=0.1, dt=0.01, t_final=3.0,
                   x0=[1.0, 0.5])
    t = res.t
    np.testing.assert_allclose(res.x[:, 0], 1.0 + 0.5 * t - t**2, atol=1e-12)
    np.testing.assert_allclose(res.x[:, 1], 0.5 - 2.0 * t, atol=1e-12)
    T = res.t_end
    np.testing.assert_allclose(res.x_final, [1.0 + 0.5 * T - T**2, 0.5 - 2.0 * T], atol=1e-12)


def test_euler_matches_its_own_discrete_solution() -> None:
    # x1_{n+1} = x1_n + dt x2_n gives x1(t_n) = x10 + x20 t + c (t^2 - t dt) / 2 exactly.
    dt = 0.01
    res = simulate(PerturbedDoubleIntegrator(A=0.0), ConstantInput(Te=0.05, c=3.0), Te=0.05,
                   dt=dt, t_final=2.0, x0=[0.0, 1.0], method="euler")
    t = res.t
    np.testing.assert_allclose(res.x[:, 0], t + 1.5 * (t**2 - t * dt), atol=1e-11)


def test_rk4_converges_with_order_four() -> None:
    # x1'' = u + sin(x1) with u = 0.3: compared with an independent tight solve_ivp.
    plant = FirstOrderExample(alpha=1.0)
    x0, T, c = [1.0, 0.0], 2.0, 0.3
    ref = solve_ivp(lambda t, x: [x[1], c + math.sin(x[0])], (0.0, T), x0, method="DOP853",
                    rtol=1e-13, atol=1e-13).y[:, -1]
    dts, errs = [0.2, 0.1, 0.05, 0.025], []
    for dt in dts:
        res = simulate(plant, ConstantInput(Te=0.2, c=c), Te=0.2, dt=dt, t_final=T, x0=x0)
        errs.append(np.max(np.abs(res.x_final - ref)))
    assert 3.5 <= slope(dts, errs) <= 4.5


def test_euler_converges_with_order_one() -> None:
    plant = FirstOrderExample(alpha=1.0)
    ref = solve_ivp(lambda t, x: [x[1], math.sin(x[0])], (0.0, 2.0), [1.0, 0.0],
                    method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    dts = [0.02, 0.01, 0.005]
    errs = [np.max(np.abs(simulate(plant, ConstantInput(Te=0.02, c=0.0), Te=0.02, dt=dt,
                                   t_final=2.0, x0=[1.0, 0.0], method="euler").x_final - ref))
            for dt in dts]
    assert 0.8 <= slope(dts, errs) <= 1.2


def test_zero_order_hold_holds_the_input_over_each_sample() -> None:
    # u_k = t_k applied to z2' = u: z2 is piecewise linear, z2(t_k) = Te * sum_{j<k} t_j.
    Te, dt = 0.1, 0.01
    res = simulate(PerturbedDoubleIntegrator(A=0.0), SampleTimeInput(Te=Te), Te=Te, dt=dt,
                   t_final=1.0, x0=[0.0, 0.0], record_steps=1)
    k = np.arange(res.t.size)
    np.testing.assert_allclose(res.u[:, 0], k * Te, atol=1e-15)
    np.testing.assert_allclose(res.x[:, 1], Te * Te * k * (k - 1) / 2, atol=1e-12)
    # within sample k the slope of z2 is u_k: constant over the 10 steps
    slopes = np.diff(res.step_x[:, 1]) / dt
    held = np.repeat(res.u[:, 0], round(Te / dt))
    np.testing.assert_allclose(slopes, held, atol=1e-9)
    assert res.info["calls"][-1] == res.t.size  # one controller call per sample


def test_te_must_be_a_whole_multiple_of_dt() -> None:
    with pytest.raises(ParameterError, match=r"Te=0\.01 must be a whole multiple of dt=0\.003"):
        simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15, gamma=5), Te=0.01,
                 dt=0.003, t_final=1.0, x0=[1.0, 0.0])


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"x0": [1.0]}, "x0 has 1 values"),
    ({"t_final": -1.0}, "t_final=-1.0 must be > 0"),
    ({"method": "rk45"}, "method='rk45'"),
    ({"decimate": 0}, "decimate=0 must be >= 1"),
    ({"limits": {"zz": 1.0}}, "limits names state 'zz'"),
    ({"limits": [1.0]}, "limits has 1 values; the plant has 2 states"),
    # the controller is sampled at its own Te: a loop at another Te is refused
    ({"Te": 0.02}, r"controller Te=0\.01 differs from the loop Te=0\.02"),
    # twisting reads (sigma, sigma'): a one-row C cannot give sigma'
    ({"scheme": LinearScheme(C=[[1.0, 1.0]])},
     r"the controller needs 2 sliding variable\(s\) .* but C gives 1"),
    ({"scheme": LinearScheme(C=[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])},
     r"C has 3 columns but the estimator gives 2 estimates \(z1, z2\)"),
])
def test_bad_simulation_arguments_are_named(kwargs, match) -> None:
    args = {"Te": 0.01, "dt": 0.001, "t_final": 1.0, "x0": [1.0, 0.0]} | kwargs
    with pytest.raises(ParameterError, match=match):
        simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15, gamma=5), **args)


def noisy_twisting_run(seed, **kw):
    return simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15, gamma=5), Te=0.01,
                    dt=0.001, t_final=5.0, x0=[10.0, 10.0], seed=seed,
                    noise=Noise("uniform", 1e-3), **kw)


def test_seeded_runs_repeat_bit_for_bit_and_seeds_differ() -> None:
    a, b, c = noisy_twisting_run(7), noisy_twisting_run(7), noisy_twisting_run(8)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.y, b.y)
    assert not np.array_equal(a.y, c.y)


def test_results_do_not_depend_on_the_chunk_size(monkeypatch) -> None:
    whole = noisy_twisting_run(3)
    monkeypatch.setattr(engine, "CHUNK_SAMPLES", 37)
    chunked = noisy_twisting_run(3)
    assert np.array_equal(whole.x, chunked.x) and np.array_equal(whole.u, chunked.u)


def test_compiled_and_python_paths_agree() -> None:
    fast = noisy_twisting_run(5)
    slow = noisy_twisting_run(5, path="python")
    assert fast.path == "compiled" and slow.path == "python"
    np.testing.assert_allclose(slow.x, fast.x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(slow.u, fast.u, rtol=0, atol=1e-12)


def test_a_plain_python_plant_runs_on_the_python_path_with_identical_results() -> None:
    ctrl = Twisting(Te=0.01, K_m=15, gamma=5)
    args = {"Te": 0.01, "dt": 0.001, "t_final": 5.0, "x0": [10.0, 10.0]}
    plain = simulate(PlainPythonDoubleIntegrator(), ctrl, **args)
    compiled = simulate(PerturbedDoubleIntegrator(), ctrl, **args)
    assert plain.path == "python"
    np.testing.assert_allclose(plain.x, compiled.x, rtol=0, atol=1e-12)
    with pytest.raises(ParameterError, match="path='compiled' needs compiled blocks"):
        simulate(PlainPythonDoubleIntegrator(), ctrl, path="compiled", **args)


def test_noise_is_bounded_by_its_amplitude_and_quantized() -> None:
    res = simulate(PerturbedDoubleIntegrator(A=0.0), ConstantInput(Te=0.01, c=0.0), Te=0.01,
                   dt=0.01, t_final=20.0, x0=[0.3, 0.0], noise=Noise("uniform", 0.05))
    err = res.y[:, 0] - res.x[:, 0]
    assert np.max(np.abs(err)) <= 0.05 and np.max(np.abs(err)) > 0.045
    assert abs(np.mean(err)) < 0.003
    q = simulate(PerturbedDoubleIntegrator(A=0.0), ConstantInput(Te=0.01, c=0.0), Te=0.01,
                 dt=0.01, t_final=1.0, x0=[0.3, 0.0], noise=Noise("none", 0.0, 0.25))
    np.testing.assert_array_equal(q.y[:, 0], 0.25)  # 0.3 rounds to the 0.25 grid


def test_gaussian_noise_has_the_stated_standard_deviation() -> None:
    res = simulate(PerturbedDoubleIntegrator(A=0.0), ConstantInput(Te=0.01, c=0.0), Te=0.01,
                   dt=0.01, t_final=100.0, x0=[0.0, 0.0], noise=Noise("gaussian", 0.02))
    assert abs(np.std(res.y[:, 0]) - 0.02) < 0.001


def test_scheme_subtracts_the_reference() -> None:
    ref = Sines(amplitudes=[0.5, 0.5], omegas=[0.5, 1.0], phases=[0.0, math.pi / 2])
    res = simulate(PerturbedDoubleIntegrator(A=0.0), ConstantInput(Te=0.01, c=1.0), Te=0.01,
                   dt=0.001, t_final=2.0, x0=[0.0, 0.0], reference=ref,
                   scheme=LinearScheme(C=[[2.0, 1.0]]))
    t = res.t
    r = 0.5 * np.sin(0.5 * t) + 0.5 * np.cos(t)
    dr = 0.25 * np.cos(0.5 * t) - 0.5 * np.sin(t)
    np.testing.assert_allclose(res.s[:, 0], 2.0 * (res.x[:, 0] - r) + (res.x[:, 1] - dr),
                               atol=1e-12)


def test_decimation_keeps_every_nth_sample() -> None:
    full = noisy_twisting_run(1)
    thin = noisy_twisting_run(1, decimate=7)
    np.testing.assert_array_equal(thin.t, full.t[::7])
    np.testing.assert_array_equal(thin.x, full.x[::7])
    np.testing.assert_array_equal(thin.x_final, full.x_final)


def test_leaving_a_bound_raises_with_time_state_and_partial_result() -> None:
    with pytest.raises(SimulationDiverged) as info:
        simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15, gamma=5), Te=0.01,
                 dt=0.001, t_final=10.0, x0=[10.0, 10.0], limits={"z1": 10.5})
    err = info.value
    assert err.state == "z1" and err.value > 10.5
    assert 0.05 < err.time < 0.3
    assert "t=" in str(err) and "z1" in str(err)
    part = err.result
    assert part.diverged and part.t[-1] <= err.time
    assert part.t.size == math.floor(err.time / 0.01) + 1
    assert np.all(np.abs(part.x[:, 0]) <= 10.5)


def test_a_non_finite_state_raises() -> None:
    with pytest.raises(SimulationDiverged, match="non-finite") as info:
        simulate(BlowUp(), ConstantInput(Te=0.01, c=0.0), Te=0.01, dt=0.001, t_final=5.0,
                 x0=[1.0])
    assert info.value.state == "x" and 0.9 < info.value.time < 1.2


def test_a_division_by_zero_in_a_compiled_block_stops_the_run_as_a_divergence() -> None:
    # @compiled blocks divide with numpy's error model: 1/0 = inf, which the first
    # integration step carries into the state, where the divergence check stops it
    with pytest.raises(SimulationDiverged) as info:
        simulate(PerturbedDoubleIntegrator(A=0.0), ReciprocalInput(Te=0.01), Te=0.01,
                 dt=0.001, t_final=1.0, x0=[0.0, 0.0])
    err = info.value
    assert err.time == pytest.approx(0.001) and not np.isfinite(err.value)
    assert err.result.u[0, 0] == np.inf and err.result.diverged

"""metrics.py against values computed by hand (the batch tests only compare the streamed
statistics with these functions, so they need their own check)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slidingmode import metrics, simulate
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator


def test_signal_stats_by_hand() -> None:
    # x = (3, -4): mean|x| = 3.5, mean -0.5 so std = 3.5, rms = sqrt(25/2), max|x| = 4
    assert metrics.signal_stats(np.array([3.0, -4.0])) == pytest.approx(
        {"mean_abs": 3.5, "std": 3.5, "rms": math.sqrt(12.5), "max_abs": 4.0}, rel=1e-15)


def test_signal_stats_of_a_sampled_sine_period() -> None:
    # N equally spaced samples of one period of A sin: sum sin^2 = N/2, so rms = A/sqrt(2)
    # exactly; std = rms (zero mean); mean|x| -> 2A/pi
    A, N = 3.0, 4000
    x = A * np.sin(2 * math.pi * np.arange(N) / N + 0.3)
    stats = metrics.signal_stats(x)
    assert stats["rms"] == pytest.approx(A / math.sqrt(2), rel=1e-12)
    assert stats["std"] == pytest.approx(A / math.sqrt(2), rel=1e-12)
    assert stats["mean_abs"] == pytest.approx(2 * A / math.pi, rel=1e-6)
    assert stats["max_abs"] == pytest.approx(A, rel=1e-6)


def test_convergence_time_is_the_entry_into_the_band_for_good() -> None:
    t = np.arange(10) * 0.5
    x = np.array([5.0, 4.0, 0.1, 3.0, 0.1, -0.05, 0.0, 0.2, 0.0, 0.0])
    # the last sample outside |x| <= 0.2 is index 3 (0.2 itself is inside): t[4] = 2.0
    assert metrics.convergence_time(t, x, 0.2) == 2.0
    assert metrics.convergence_time(t, x, 0.19) == t[8]
    assert metrics.convergence_time(t, np.zeros(10), 0.1) == 0.0  # in the band from t[0]
    assert metrics.convergence_time(t, x[::-1], 0.2) == math.inf  # leaves it at the end


def test_total_variation_of_a_relay() -> None:
    # u = +-K alternating over n samples: n - 1 jumps of 2K
    K, n = 15.0, 11
    u = K * (-1.0) ** np.arange(n)
    assert metrics.total_variation(u) == 2 * K * (n - 1)
    assert metrics.total_variation(np.array([1.0, 1.0, 3.0, 2.0])) == 3.0


def test_large_gain_energy_is_the_integral_of_the_held_large_input() -> None:
    """(5.5): E_i = sum over the i-th run of large-gain samples of |u_k| Te."""
    Te = 0.01
    t = np.arange(8) * Te
    large = np.array([0, 1, 1, 0, 1, 0, 0, 1])
    u = np.array([-15.0, 75.0, 75.0, -15.0, -75.0, 15.0, 15.0, 75.0])
    starts, energies = metrics.large_gain_energy(t, u, large, Te)
    np.testing.assert_array_equal(starts, t[[1, 4, 7]])
    np.testing.assert_allclose(energies, [2 * 75 * Te, 75 * Te, 75 * Te], rtol=1e-15)


def test_window_mask_refuses_reversed_and_empty_windows() -> None:
    t = np.arange(5) * 0.1
    np.testing.assert_array_equal(metrics.window_mask(t, (0.1, 0.3)),
                                  [False, True, True, True, False])
    with pytest.raises(ValueError, match=r"window=\[0.3, 0.1\] must have window\[1\] >= "):
        metrics.window_mask(t, (0.3, 0.1))
    with pytest.raises(ValueError, match=r"holds no sample \(t spans \[0, 0.4\]\)"):
        metrics.window_mask(t, (1.0, 2.0))


def test_summary_defaults_are_the_last_tenth_and_twice_the_steady_band() -> None:
    res = simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15.0, gamma=5.0),
                   Te=0.01, dt=0.001, t_final=10.0, x0=[10.0, 10.0])
    summary = metrics.summarize(res)
    # the last 10 % of the 10 s run: samples t = 9.00, ..., 9.99 (the run ends at t_end = 10)
    last = res.t >= 9.0 - 1e-12
    assert res.t_end == 10.0 and summary["window"] == pytest.approx([9.0, 9.99])
    assert summary["samples"] == int(last.sum()) == 100
    z1 = res.x[last, 0]
    assert summary["signals"]["x.z1"]["rms"] == pytest.approx(np.sqrt(np.mean(z1**2)),
                                                              rel=1e-14)
    band = 2 * np.abs(res.s[last, 0]).max()
    assert summary["convergence"]["band"] == pytest.approx(band, rel=1e-15)
    outside = np.nonzero(np.abs(res.s[:, 0]) > band)[0]
    assert summary["convergence"]["time"] == res.t[outside[-1] + 1]
    jumps = np.abs(np.diff(res.u[last, 0])).sum()
    assert summary["chattering_total_variation_u"] == pytest.approx(jumps, rel=1e-15)


def test_the_default_window_of_a_ten_sample_run_holds_its_last_sample() -> None:
    # 0.9 * 0.1 = 0.09000000000000001 lies past the last sample t = 0.09
    res = simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15.0, gamma=5.0),
                   Te=0.01, dt=0.001, t_final=0.1, x0=[1.0, 0.0])
    summary = metrics.summarize(res)
    assert summary["window"] == [0.09, 0.09] and summary["samples"] == 1

"""Adaptive 2SMOFC (7.5)-(7.9) and adaptive twisting-like control (7.18)-(7.25)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import slidingmode as sm
from slidingmode.controllers.adaptive import AdaptiveSecondOrderOutputFeedback, AdaptiveTwistingLike
from slidingmode.controllers.switching_gain import SecondOrderOutputFeedback, TwistingLike
from slidingmode.errors import ParameterError, TheoremConditionWarning
from slidingmode.plants.uncertain_integrators import UncertainDoubleIntegrator
from slidingmode.references import Square
from tests.controllers.large_gain import SIGNS, WIDE_BOUNDS, assert_large_gain_follows_4_5_to_4_8

TABLE_7_1 = {"gamma": 10.0, "K_m0": 100.0, "Gamma": 100.0}
TABLE_7_4 = {"gamma": 10.0, "K_m0": 20.0, "Gamma": 100.0, "beta": 3.1, "epsilon": 10.0,
             "K_max": 200.0, "a_M": 6.5, "b_m": 0.9, "b_M": 1.1}


def adaptive_smofc(beta: float, Te: float = 0.01) -> AdaptiveSecondOrderOutputFeedback:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TheoremConditionWarning)
        return AdaptiveSecondOrderOutputFeedback(Te=Te, beta=beta, **TABLE_7_1)


def run(ctrl, t_final=20.0, plant=None, **kw) -> sm.SimResult:
    plant = plant or UncertainDoubleIntegrator()
    return sm.simulate(plant, ctrl, Te=ctrl.Te, dt=ctrl.Te / 10, t_final=t_final, x0=[1.0, 0.0],
                       **kw)


def first_fast_switching(r: sm.SimResult, threshold: float, t0: float = 0.0) -> float:
    """Table 7.2's convergence time: the first T_s^(i+1) - T_s^i < threshold (in samples)."""
    sgn = np.sign(r.s[:, 0])
    detections = np.nonzero(sgn[1:] != sgn[:-1])[0] + 1
    detections = detections[r.t[detections] >= t0]
    gaps = np.diff(detections)
    return float(r.t[detections[1:][gaps < threshold][0]] - t0)


@pytest.fixture(scope="module")
def table_7_2() -> dict[str, sm.SimResult]:
    return {"adaptive": run(adaptive_smofc(3.1)),
            "standard": run(SecondOrderOutputFeedback(Te=0.01, K_m=17.0, gamma=10.0))}


def test_gain_update_is_7_9_integrated_over_each_sample():
    """No sign change: ceil(beta) samples of decrease, then increase, by Gamma Te (7.11)-(7.13)."""
    ctrl = adaptive_smofc(2.5)
    gains = []
    for k in range(8):
        ctrl.step(k * 0.01, [1.0])
        gains.append(ctrl.info["K_m"])
    assert gains == pytest.approx([100.0, 99.0, 98.0, 97.0, 98.0, 99.0, 100.0, 101.0])
    ctrl.step(0.08, [-1.0])  # detection: the interval restarts, large gain for one sample
    assert ctrl.info == pytest.approx({"K": 10 * 102.0, "large": 1.0, "K_m": 102.0})
    ctrl.step(0.09, [-1.0])
    assert ctrl.info["K_m"] == pytest.approx(101.0)


def test_table_7_2_gain_lowered_once_sliding_is_established(table_7_2):
    ad, std = table_7_2["adaptive"], table_7_2["standard"]
    K = ad.info["K_m"]
    assert K[0] == 100.0
    assert K[ad.t >= 5.0].max() < 40.0  # lowered from 100 (thesis: mean K_m = 17.14)
    assert 10.0 < K.mean() < 25.0
    # faster convergence and better accuracy than the standard law (thesis 0.3 s vs 2 s)
    t_ad = first_fast_switching(ad, 2 * math.ceil(3.1))
    t_std = first_fast_switching(std, 2 * math.ceil(3.1))
    assert t_ad < 1.0 < t_std
    assert np.abs(ad.x[:, 0]).mean() < np.abs(std.x[:, 0]).mean()


def test_gain_rises_when_the_perturbation_grows():
    plant = UncertainDoubleIntegrator(scale_after=3.0, t_change=10.0)
    r = run(adaptive_smofc(3.1), plant=plant)
    K, t = r.info["K_m"], r.t
    before = K[(t >= 5.0) & (t < 10.0)].mean()
    after = K[t >= 15.0].mean()
    assert after > 1.8 * before
    assert after > 3 * 6.5 / 0.9 * 0.5  # of the order of the new a_M/b_m = 21.7


def test_beta_below_one_diverges_beta_above_one_converges():
    """Table 7.3's remark: beta = 0.9 makes K_m rise for ever; beta > 1 keeps it bounded."""
    runs = {beta: run(adaptive_smofc(beta)) for beta in (0.9, 1.1, 3.1)}
    for beta, r in runs.items():
        K = r.info["K_m"]
        late = r.t >= 10.0
        if beta < 1.0:
            assert K[-1] > K[r.t >= 10.0][0] + 100.0  # still rising, ~13/s
            assert np.all(np.diff(K[late][::100]) > 0.0)
        else:
            assert K[late].max() < 30.0
            assert np.sqrt(np.mean(r.x[late, 0] ** 2)) < 0.05
    rms = {b: np.sqrt(np.mean(r.x[r.t >= 10.0, 0] ** 2)) for b, r in runs.items()}
    assert rms[0.9] > 3 * rms[3.1]


def test_accuracy_improves_with_the_sampling_period():
    """Table 7.3: rms(z1) falls by about 100 from Te = 0.01 to Te = 0.001."""
    rms = []
    for Te in (0.01, 0.001):
        r = run(adaptive_smofc(1.1, Te))
        rms.append(np.sqrt(np.mean(r.x[r.t >= 10.0, 0] ** 2)))
    assert rms[0] / rms[1] > 50.0


def test_theorem_7_1_conditions():
    conds = adaptive_smofc(3.1).conditions(sm.controllers.tuning.Bounds())
    assert all(c.met for c in conds)
    with pytest.warns(TheoremConditionWarning, match="beta > 1: 0.9 > 1"):
        AdaptiveSecondOrderOutputFeedback(Te=0.01, beta=0.9, **TABLE_7_1)
    with pytest.warns(TheoremConditionWarning, match="not an integer"):
        AdaptiveSecondOrderOutputFeedback(Te=0.01, beta=2.0, **TABLE_7_1)
    with pytest.raises(ParameterError, match=r"Gamma=0\.0 must be > 0"):
        AdaptiveSecondOrderOutputFeedback(Te=0.01, gamma=10.0, K_m0=1.0, Gamma=0.0, beta=3.1)
    with pytest.raises(ParameterError, match=r"K_m0=-1\.0 must be > 0"):
        AdaptiveSecondOrderOutputFeedback(Te=0.01, gamma=10.0, K_m0=-1.0, Gamma=1.0, beta=3.1)


def test_adaptive_twisting_like_update_and_jump():
    """(7.25): K_m^i from the interval length, K_max after epsilon times the last interval."""
    ctrl = AdaptiveTwistingLike(Te=0.01, **{**TABLE_7_4, "epsilon": 2.0})
    ctrl.step(0.0, [1.0])
    assert ctrl.info["K_m"] == 20.0  # t - T_s^0 = 0 <= epsilon * 0
    ctrl.step(0.01, [1.0])
    assert ctrl.info["K_m"] == 200.0  # no sign change since T_s^0 = T_s^-1 = 0: the jump
    for k in range(2, 10):
        ctrl.step(k * 0.01, [1.0])
    ctrl.step(0.10, [-1.0])  # T_s^1 after 10 samples, from the jumped gain
    assert ctrl.info["K_m"] == pytest.approx(min(200.0 + 100 * 0.01 * (10 - 3.1), 200.0))
    for k in range(11, 13):
        ctrl.step(k * 0.01, [-1.0])
    ctrl.step(0.13, [1.0])  # T_s^2 after 3 samples: the gain falls by Gamma Te (beta - 3)
    assert ctrl.info["K_m"] == pytest.approx(200.0 - 100 * 0.01 * 0.1)
    for k in range(14, 22):
        ctrl.step(k * 0.01, [1.0])
        assert ctrl.info["K_m"] == (199.9 if k - 13 <= 6 else 200.0)


def test_adaptive_twisting_like_large_gain_with_b_M_above_b_m():
    """(7.18)-(7.24) with b_M = 3 b_m: tau_i planned with K_m^i and the bounds in their
    places of (3.6), reported as a duration ``tau = n Te``."""
    ctrl = AdaptiveTwistingLike(Te=0.01, K_m0=20.0, gamma=6.0, Gamma=100.0, beta=3.1,
                                epsilon=10.0, K_max=50.0, a_M=5.0, b_m=0.5, b_M=1.5)
    planned = assert_large_gain_follows_4_5_to_4_8(ctrl, SIGNS, WIDE_BOUNDS)
    assert planned == [5, 1, 1, 1, 1, 3, 1]


def test_table_7_5_adaptive_twisting_like_beats_standard():
    """Square reference -5 sign(sin(0.2 pi t)): the jump to K_max shortens convergence."""
    ref = Square(amplitude=-5.0, omega=0.2 * math.pi)
    ad = run(AdaptiveTwistingLike(Te=0.01, **TABLE_7_4), reference=ref)
    std = run(TwistingLike(Te=0.01, K_m=100.0, gamma=10.0, a_M=6.5, b_m=0.9, b_M=1.1),
              reference=ref)
    times = [[first_fast_switching(r, 3.1, t0) for t0 in (0.5, 5.5, 10.5, 15.5)]
             for r in (ad, std)]
    assert np.mean(times[0]) < np.mean(times[1])  # thesis: 1.32 s vs 2.12 s
    assert np.abs(ad.s[:, 0]).mean() < np.abs(std.s[:, 0]).mean()  # thesis: 0.97 vs 1.26
    K = ad.info["K_m"]
    for t_jump in (5.0, 10.0, 15.0):
        after = (ad.t > t_jump) & (ad.t < t_jump + 1.0)
        assert K[after].max() == 200.0  # the jump to K_max after each reference step
        assert K[(ad.t > t_jump + 3.0) & (ad.t < t_jump + 5.0)].min() < 150.0  # then lowered


def test_theorem_7_2_conditions():
    ctrl = AdaptiveTwistingLike(Te=0.01, **TABLE_7_4)
    conds = {c.statement: c for c in ctrl.conditions(ctrl.bounds)}
    assert conds["K_max > a_M/b_m"].met
    assert conds["epsilon >= 1"].met
    assert conds["gamma > 2 + b_M/b_m"].rhs == pytest.approx(2 + 1.1 / 0.9)
    with pytest.warns(TheoremConditionWarning, match="epsilon >= 1"):
        AdaptiveTwistingLike(Te=0.01, **{**TABLE_7_4, "epsilon": 0.5})
    with pytest.raises(ParameterError, match=r"K_m0=300\.0 must be <= K_max=200\.0"):
        AdaptiveTwistingLike(Te=0.01, **{**TABLE_7_4, "K_m0": 300.0})


@pytest.mark.parametrize("beta", [3.1, 3.6, 7.25])
def test_adaptive_twisting_like_takes_any_beta_linearly(beta):
    """Reading of docs/controllers/adaptive-twisting-like.md: Theorem 7.2 says beta in N*,
    Table 7.4 uses 3.1; (7.25) is linear in beta, so a non-integer beta is accepted without a
    warning and moves the gain by Gamma Te (n - beta) at the end of an interval of n samples.
    Sign changes every 3 samples (the epsilon jump would need epsilon * 3 = 30 samples
    without one): after the jump to K_max,
    the m-th detection leaves K_m = K_max - m Gamma Te (beta - 3)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ctrl = AdaptiveTwistingLike(Te=0.01, **{**TABLE_7_4, "beta": beta})
    assert [c.statement for c in ctrl.conditions(ctrl.bounds)] == [
        "K_max > a_M/b_m", "gamma > 2 + b_M/b_m", "epsilon >= 1"]  # no integrality condition
    gains = []
    for k in range(30):
        ctrl.step(k * 0.01, [1.0 if (k // 3) % 2 == 0 else -1.0])
        gains.append(ctrl.info["K_m"])
    assert gains[:3] == [20.0, 200.0, 200.0]
    for m in range(1, 10):
        expected = 200.0 - m * 100.0 * 0.01 * (beta - 3.0)
        assert gains[3 * m: 3 * m + 3] == pytest.approx([expected] * 3, rel=1e-12)


@pytest.mark.parametrize("ctrl", [adaptive_smofc(3.1), AdaptiveTwistingLike(Te=0.01, **TABLE_7_4)],
                         ids=["adaptive-2smofc", "adaptive-twisting-like"])
def test_compiled_and_python_paths_identical(ctrl):
    runs = [run(ctrl, t_final=2.0, path=path) for path in ("compiled", "python")]
    np.testing.assert_array_equal(runs[0].x, runs[1].x)
    np.testing.assert_array_equal(runs[0].info["K_m"], runs[1].info["K_m"])


def test_remark_7_2_4_same_behaviour_for_beta_in_k_k_plus_1():
    """The discrete (7.9) depends on beta only through ceil(beta), as Remark 7.2.4 states."""
    a, b = (run(adaptive_smofc(beta), t_final=5.0) for beta in (3.1, 3.9))
    np.testing.assert_array_equal(a.x, b.x)
    c = run(adaptive_smofc(2.9), t_final=5.0)
    assert not np.array_equal(a.x, c.x)

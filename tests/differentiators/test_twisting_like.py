"""The twisting-like differentiator (4.37)-(4.39) and its cascade (Remark 9.4.1)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from slidingmode import registry
from slidingmode.differentiators.offline import differentiate
from slidingmode.differentiators.twisting_like import TwistingLike
from slidingmode.errors import ParameterError, TheoremConditionWarning
from tests.differentiators.signals import slope

# Figure 4.2: F = 20 sin t + 5 cos 2t, noise amplitude 5e-3, Te = 1e-3,
# a_M = L = 40, b_m = b_M = 1, K_m = 120, gamma = 6.
FIG_4_2 = {"L": 40.0, "K_m": 120.0, "gamma": 6.0}


def signal(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    F = 20 * np.sin(t) + 5 * np.cos(2 * t)
    return F, 20 * np.cos(t) - 10 * np.sin(2 * t), -20 * np.sin(t) - 20 * np.cos(2 * t)


def test_registered() -> None:
    assert registry.get("estimator", "twisting-like") is TwistingLike


def test_figure_4_2_estimate_converges_and_stays_close() -> None:
    Te = 1e-3
    t = np.arange(10_000) * Te
    F, dF, _ = signal(t)
    noisy = F + 5e-3 * np.random.default_rng(42).uniform(-1, 1, t.size)
    z = differentiate(noisy, Te, "twisting-like", **FIG_4_2)
    err = np.abs(z[:, 1] - dF)
    assert err[0] == pytest.approx(20.0)  # xi_2(0) = 0 while F'(0) = 20
    # converged after a finite time, within a few K_M^max Te = 0.76 (4.39)
    K_M_max = 6.0 * 120.0 + 40.0
    assert err[t >= 1.0].max() < 3 * K_M_max * Te
    assert err[t >= 5.0].mean() < 0.05 * np.abs(dF).max()
    # and sigma = xi_1 - F is in the real-sliding domain (4.36) up to the noise
    sigma_bound = (1 + K_M_max / (2 * 80.0)) * K_M_max * Te**2
    assert np.abs(z[:, 0] - F)[t >= 1.0].max() < sigma_bound + 5e-3


def test_accuracy_is_of_order_Te() -> None:
    """(4.39): |xi_2 - F'| <= mu Te, checked by the slope of log error vs log Te."""
    Tes = [4e-3, 2e-3, 1e-3]
    # (3.6) with a_M = L = 40, b = 1: K_m^min = K_m - L = 80, K_M^max = gamma K_m + L = 760
    K_m_min, K_M_max = 120.0 - 40.0, 6.0 * 120.0 + 40.0
    errors = []
    for Te in Tes:
        t = np.arange(round(8.0 / Te)) * Te
        F, dF, _ = signal(t)
        z = differentiate(F, Te, "twisting-like", **FIG_4_2)
        errors.append(np.abs(z[:, 1] - dF)[t >= 4.0].max())
        # without noise, sigma = xi_1 - F stays in Lemma 4.2.3's domain (4.36)
        sigma_bound = (1 + K_M_max / (2 * K_m_min)) * K_M_max * Te**2
        assert np.abs(z[:, 0] - F)[t >= 4.0].max() <= sigma_bound
    assert abs(slope(Tes, np.array(errors)) - 1.0) < 0.15


def test_cascade_estimates_the_second_derivative() -> None:
    """Velocity, then acceleration from it (Figure 9.4)."""
    Te = 1e-3
    t = np.arange(10_000) * Te
    F, _, ddF = signal(t)
    noisy = F + 5e-3 * np.random.default_rng(1).uniform(-1, 1, t.size)
    z = differentiate(noisy, Te, "twisting-like", order=2, L=[40.0, 200.0],
                      K_m=[120.0, 600.0], gamma=6.0)
    assert z.shape == (t.size, 3)
    tail = t >= 5.0
    np.testing.assert_array_equal(
        z[:, :2], differentiate(noisy, Te, "twisting-like", **FIG_4_2))  # stage 1 unchanged
    assert np.abs(z[tail, 2] - ddF[tail]).mean() < 0.15 * np.abs(ddF).max()


def test_theorem_4_2_conditions_warn() -> None:
    with pytest.warns(TheoremConditionWarning, match=r"K_m\[0\]=30 should exceed L\[0\]=40"):
        TwistingLike(Te=1e-3, L=40.0, K_m=30.0, gamma=6.0)
    with pytest.warns(TheoremConditionWarning, match=r"gamma\[0\]=2.5 should exceed 3"):
        TwistingLike(Te=1e-3, L=40.0, K_m=120.0, gamma=2.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        TwistingLike(Te=1e-3, **FIG_4_2)


def test_bad_parameters() -> None:
    with pytest.raises(ParameterError, match=r"^L is required"):
        TwistingLike(Te=1e-3, K_m=120.0)
    with pytest.raises(ParameterError, match=r"^L\[0\]=-1.0 must be > 0"):
        TwistingLike(Te=1e-3, L=-1.0, K_m=120.0)
    with pytest.raises(ParameterError, match=r"^K_m is required"):
        TwistingLike(Te=1e-3, L=40.0)
    with pytest.raises(ParameterError, match=r"gamma\[0\]=1.0 must be > 1"):
        TwistingLike(Te=1e-3, L=40.0, K_m=120.0, gamma=1.0)
    with pytest.raises(ParameterError, match=r"K_m has 3 values; order=2 needs 1 or 2"):
        TwistingLike(Te=1e-3, L=40.0, K_m=[1.0, 2.0, 3.0], order=2)


def test_paths_agree_and_input_is_robust() -> None:
    Te = 1e-3
    t = np.arange(3000) * Te
    F, _, _ = signal(t)
    F[1000:] += 1e9  # a huge jump
    F[2000:2005] = np.nan  # a dropout
    kw = {"order": 2, "L": [40.0, 200.0], "K_m": [120.0, 600.0], "gamma": 6.0}
    compiled = differentiate(F, Te, "twisting-like", **kw)
    np.testing.assert_array_equal(compiled,
                                  differentiate(F, Te, "twisting-like", path="python", **kw))
    assert np.all(np.isfinite(compiled))


def test_a_dropout_coasts_with_the_velocity_held() -> None:
    """NaN samples apply u = 0: xi_1 += Te xi_2 with xi_2 held, the copy (4.37) coasting."""
    Te = 1e-3
    t = np.arange(3100) * Te
    F, dF, _ = signal(t)
    F[3000:3020] = np.nan
    z = differentiate(F, Te, "twisting-like", **FIG_4_2)
    # z[k] is the estimate before sample k: z[3001:3021] follow the dropped samples
    xi1, xi2 = z[3000:3021, 0], z[3000:3021, 1]
    assert np.all(xi2 == xi2[0]) and xi2[0] == pytest.approx(dF[3000], abs=1.0)  # F' = -17
    np.testing.assert_array_equal(xi1[1:], xi1[:-1] + Te * xi2[:-1])

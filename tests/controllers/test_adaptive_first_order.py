"""Adaptive first-order SMC (1.47)-(1.49): the discrete gain law and what it promises."""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pytest
from numba import njit

from slidingmode import simulate
from slidingmode.controllers.adaptive_first_order import AdaptiveFirstOrderSMC
from slidingmode.controllers.tuning import Bounds
from slidingmode.errors import ParameterError
from slidingmode.params import Param
from slidingmode.plants.base import Plant

T_STEP = 10.0


@njit(cache=True)
def stepped_perturbation_rhs(t, x, w, p, dx):
    """sigma' = u + d(t), d = D (0.8 + 0.2 sin 5t), D = p[0] before p[2] and p[1] after."""
    D = p[0] if t < p[2] else p[1]
    dx[0] = w[0] + D * (0.8 + 0.2 * np.sin(5.0 * t))


class SteppedPerturbation(Plant):
    """A relative-degree-one plant (1.45) whose perturbation bound jumps from D1 to D2."""

    state_names: ClassVar[tuple[str, ...]] = ("sigma",)
    rhs_core = staticmethod(stepped_perturbation_rhs)

    D1 = Param("perturbation bound D before T_STEP")
    D2 = Param("perturbation bound D from T_STEP on")

    def pack(self) -> tuple[float, ...]:
        return (self.D1, self.D2, T_STEP)


def test_discrete_update_by_hand() -> None:
    ctrl = AdaptiveFirstOrderSMC(Te=0.01, K0=1.0, Gamma=10.0, epsilon=0.1, mu=0.5)
    # |sigma| = 1 > epsilon: u = -K0, then K = 1 + 0.01 * 10 * 1 = 1.1
    assert ctrl.step(0.0, [1.0]) == -1.0
    assert ctrl.info == {"K": 1.0, "sliding": 0.0}
    assert ctrl.K == pytest.approx(1.1, rel=1e-15)
    # |sigma| = 0.05 < epsilon: u = +K (sigma < 0), then K = 1.1 - 0.01 * 10 * 0.05 = 1.095
    assert ctrl.step(0.01, [-0.05]) == pytest.approx(1.1, rel=1e-15)
    assert ctrl.info["sliding"] == 1.0
    assert ctrl.K == pytest.approx(1.095, rel=1e-15)
    # a large decrease is floored at mu, then the second branch K' = mu applies
    ctrl.state[0] = 0.6
    ctrl.step(0.02, [0.099])  # 0.6 - 0.01 * 10 * 0.099 = 0.5901 > mu
    assert ctrl.K == pytest.approx(0.5901, rel=1e-12)
    big = AdaptiveFirstOrderSMC(Te=0.01, K0=0.51, Gamma=1000.0, epsilon=0.1, mu=0.5)
    big.step(0.0, [0.09])  # 0.51 - 0.01 * 1000 * 0.09 = -0.39: floored at mu = 0.5
    assert big.K == 0.5
    big.step(0.01, [0.09])  # K <= mu: K' = mu, K = 0.5 + 0.01 * 0.5
    assert big.K == pytest.approx(0.505, rel=1e-15)


@pytest.fixture(scope="module")
def stepped_run():
    # sliding first with D1 = 1, then the perturbation bound triples at t = 10 s
    Te = 0.002
    ctrl = AdaptiveFirstOrderSMC(Te=Te, K0=5.0, Gamma=200.0, epsilon=0.05, mu=0.01)
    (band,) = ctrl.conditions(Bounds(a_M=3.0, b_m=1.0, b_M=1.0))
    assert band.met
    return simulate(SteppedPerturbation(D1=1.0, D2=3.0), ctrl, Te=Te, dt=Te, t_final=20.0,
                    x0=[0.5], method="euler")


def window(res, t0, t1):
    return (res.t >= t0) & (res.t < t1)


def test_gain_decreases_once_sliding_is_established(stepped_run) -> None:
    res = stepped_run
    K = res.info["K"]
    before = window(res, 6.0, T_STEP)
    # the gain grows while sigma is far from 0, then sliding is established and it falls
    assert res.info["sliding"][before].mean() > 0.95
    assert K[before].max() < 0.5 * K.max()
    assert K[res.t < T_STEP][-1] < K[before][0]
    # towards what the perturbation needs, max d = D1 = 1
    assert 0.8 < K[res.t < T_STEP][-1] < 1.5
    assert steady_max(res, before) < 0.05


def test_gain_rises_when_the_perturbation_grows(stepped_run) -> None:
    res = stepped_run
    K = res.info["K"]
    before = window(res, 6.0, T_STEP)
    after = window(res, 16.0, 20.0)
    assert K[after].mean() > 1.5 * K[before].mean()
    assert K[after].mean() > 0.8 * 3.0  # it follows the new bound D2 = 3
    # and the real sliding mode is recovered with the larger gain
    assert res.info["sliding"][after].mean() > 0.85
    assert steady_max(res, after) < 0.1


def steady_max(res, mask):
    return float(np.max(np.abs(res.sigma[mask])))


def test_too_narrow_detector_band_makes_the_gain_grow_without_bound() -> None:
    # epsilon below the chattering K Te of every sufficient gain K >= 1: K only
    # grows; conditions() says so beforehand
    Te = 0.005
    ctrl = AdaptiveFirstOrderSMC(Te=Te, K0=5.0, Gamma=50.0, epsilon=0.002, mu=0.01)
    (band,) = ctrl.conditions(Bounds(a_M=1.0, b_m=1.0, b_M=1.0))
    assert band.rhs == pytest.approx(2.0 * Te) and not band.met
    res = simulate(SteppedPerturbation(D1=1.0, D2=1.0), ctrl, Te=Te, dt=Te, t_final=20.0,
                   x0=[0.5], method="euler")
    K = res.info["K"]
    per_second = [K[(res.t >= t0) & (res.t < t0 + 1.0)].mean() for t0 in range(20)]
    assert np.all(np.diff(per_second) > 0.0)
    assert K[-1] > 10.0 * ctrl.K0


@pytest.mark.parametrize(("Gamma", "runs_away"), [(100.0, False), (400.0, True)])
def test_detector_band_condition_is_not_sufficient(Gamma, runs_away) -> None:
    # epsilon = 0.03 > 2 Te = 0.01 in both runs, but with Gamma = 400 the reaching phase
    # takes K past K_crit = (epsilon/Te - a_M)/b_M = 5 and the gain runs away
    Te = 0.005
    ctrl = AdaptiveFirstOrderSMC(Te=Te, K0=5.0, Gamma=Gamma, epsilon=0.03, mu=0.01)
    (band,) = ctrl.conditions(Bounds(a_M=1.0, b_m=1.0, b_M=1.0))
    assert band.met
    res = simulate(SteppedPerturbation(D1=1.0, D2=1.0), ctrl, Te=Te, dt=Te, t_final=10.0,
                   x0=[0.5], method="euler")
    K = res.info["K"]
    assert bool(K[-1] > 100.0 * ctrl.K0) is runs_away
    if not runs_away:
        assert K[res.t >= 5.0].max() < 2.0 * ctrl.K0


def test_detector_band_condition_with_the_numbers() -> None:
    ctrl = AdaptiveFirstOrderSMC(Te=0.005, K0=5.0, Gamma=50.0, epsilon=0.05)
    (band,) = ctrl.conditions(Bounds(a_M=1.0, b_m=0.5, b_M=2.0))
    # (a_M + b_M a_M/b_m) Te = (1 + 4) * 0.005
    assert (band.lhs, band.op, band.met, band.source) == (
        0.05, ">", True, "(1.48), Definition 1.3.2; derived")
    assert band.rhs == pytest.approx(0.025)
    assert ctrl.final_domain(Bounds(a_M=1.0, b_m=0.5, b_M=2.0)) is None


@pytest.mark.parametrize(("name", "value"), [
    ("K0", 0.0), ("Gamma", -1.0), ("epsilon", 0.0), ("mu", -1e-3), ("Te", 0.0)])
def test_hard_constraints_raise_naming_the_parameter(name, value) -> None:
    kwargs = {"Te": 0.01, "K0": 1.0, "Gamma": 1.0, "epsilon": 0.1, "mu": 1e-3, name: value}
    with pytest.raises(ParameterError, match=f"{name}={value!r} must be > 0"):
        AdaptiveFirstOrderSMC(**kwargs)

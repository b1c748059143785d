"""Third-order sliding-mode control (8.5)-(8.12) and its gain adaptation (8.38)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import slidingmode as sm
from slidingmode.controllers.third_order import (
    AdaptiveThirdOrderSMC,
    ThirdOrderSMC,
    layer_excursion,
)
from slidingmode.controllers.tuning import Bounds
from slidingmode.errors import ParameterError, TheoremConditionWarning
from slidingmode.plants.uncertain_integrators import TripleIntegrator
from tests.controllers.order_fit import fitted_order, steady_max

SHAPE = {"gamma": 10.0, "alpha": 2.0, "mu": 55.0}  # (8.54)
TABLE_8_2 = {**SHAPE, "K_m0": 100.0, "K_mm": 20.0, "Lambda": 500.0}


def test_real_third_order_sliding_on_8_53():
    """max|z1| = O(Te^3), max|z2| = O(Te^2), max|z3| = O(Te) with a fixed gain."""
    plant = TripleIntegrator()
    Tes = [0.005, 0.01, 0.02]
    amplitudes = []
    for Te in Tes:
        r = sm.simulate(plant, ThirdOrderSMC(Te=Te, K_m=100.0, **SHAPE), Te=Te, dt=Te / 10,
                        t_final=20.0, x0=[0.5, 0.0, 0.0])
        amplitudes.append([steady_max(r.t, r.x[:, i], 10.0) for i in range(3)])
        assert np.mean(r.info["layer"][r.t >= 10.0] == 2.0) > 0.8  # mostly inside L2
    orders = [fitted_order(Tes, a) for a in np.array(amplitudes).T]
    assert orders == pytest.approx([3.0, 2.0, 1.0], abs=0.3)


@pytest.mark.parametrize("Te", [0.01, 0.02])
def test_lemma_8_3_4_domain_contains_the_steady_state(Te):
    """Unperturbed chain (a = 0, b = 1): mu0 = mu + L of (8.30)."""
    plant = TripleIntegrator(b0=1.0, b1=0.0, A=0.0)
    ctrl = ThirdOrderSMC(Te=Te, K_m=100.0, **SHAPE)
    r = sm.simulate(plant, ctrl, Te=Te, dt=Te / 10, t_final=20.0, x0=[0.5, 0.0, 0.0])
    domain = ctrl.final_domain(Bounds(a_M=0.0, b_m=1.0, b_M=1.0))
    mu0 = 55.0 + layer_excursion(10.0)
    assert domain["z1"] == pytest.approx(mu0 * 100.0 * Te**3)
    for i, name in enumerate(("z1", "z2", "z3")):
        assert steady_max(r.t, r.x[:, i], 10.0) <= domain[name], name


def test_layer_excursion_8_30():
    """(8.30) at gamma = 10, from eta = (gamma^2 - gamma - 2) / (2 (gamma - 3)) = 44/7."""
    eta, g = 44.0 / 7.0, 10.0
    expected = (4 * eta**3 - 12 * eta**2 * g + 24 * eta**2 + 9 * eta * g**2 - 12 * eta * g
                - 9 * eta - 2 * g**3 + 5 * g - 1) / 6
    assert layer_excursion(10.0) == pytest.approx(expected)
    assert 2 * eta - g - 1 == pytest.approx((g + 1) / (g - 3))  # the identity below (8.28)


@pytest.fixture(scope="module")
def table_8_2() -> dict[float, sm.SimResult]:
    plant = TripleIntegrator()
    return {Te: sm.simulate(plant, AdaptiveThirdOrderSMC(Te=Te, **TABLE_8_2), Te=Te,
                            dt=Te / 10, t_final=20.0, x0=[5.0, 0.0, -10.0])
            for Te in (0.01, 0.02, 0.04)}


def test_table_8_2_accuracy_over_gain_scales_as_te_powers(table_8_2):
    """mean|z_i| / mean K_m on [15, 20] s: x8, x4, x2 per doubling of Te (Table 8.2)."""
    ratios = []
    for r in table_8_2.values():
        w = r.t >= 15.0
        K = r.info["K_m"][w].mean()
        ratios.append([np.abs(r.x[w, i]).mean() / K for i in range(3)])
    ratios = np.array(ratios)
    Tes = list(table_8_2)
    assert fitted_order(Tes, ratios[:, 0]) == pytest.approx(3.0, abs=0.3)
    assert fitted_order(Tes, ratios[:, 1]) == pytest.approx(2.0, abs=0.4)
    assert fitted_order(Tes, ratios[:, 2]) == pytest.approx(1.0, abs=0.4)
    # the thesis's own numbers at Te = 0.01: 6.34e-5, 0.0022, 0.12
    np.testing.assert_allclose(ratios[0], [6.34e-5, 0.0022, 0.12], rtol=0.7)


def test_adaptive_gain_follows_the_layers(table_8_2):
    r = table_8_2[0.01]
    K, layer, t = r.info["K_m"], r.info["layer"], r.t
    assert np.all(K >= 20.0)  # the floor K_mm
    step = np.diff(K)
    rising = layer[:-1] == 1.0
    np.testing.assert_allclose(step[rising], 5.0)  # + Lambda Te after a sample in L1
    falling = (layer[:-1] == 2.0) & (K[1:] > 20.0)
    np.testing.assert_allclose(step[falling], -5.0)  # - Lambda Te after one in L2
    assert layer[0] == 1.0 and np.mean(layer[t >= 15.0] == 2.0) > 0.5
    assert K[t >= 15.0].mean() < 100.0  # lowered once z is in L2
    sigma_bar = r.info["sigma_bar"]
    in_l2 = layer == 2.0
    np.testing.assert_array_equal(sigma_bar[in_l2], r.s[in_l2, 1])  # (8.7)


def test_adaptive_gain_rises_with_the_perturbation():
    means = []
    for A in (10.0, 40.0):
        r = sm.simulate(TripleIntegrator(A=A), AdaptiveThirdOrderSMC(Te=0.01, **TABLE_8_2),
                        Te=0.01, dt=1e-3, t_final=20.0, x0=[5.0, 0.0, -10.0])
        means.append(r.info["K_m"][r.t >= 15.0].mean())
    assert means[1] > 1.3 * means[0]


def test_internal_sliding_variable_in_l1():
    ctrl = ThirdOrderSMC(Te=0.01, K_m=100.0, **SHAPE)
    u = ctrl.step(0.0, [8.0, -1.0])
    assert ctrl.info["layer"] == 1.0
    assert ctrl.info["sigma_bar"] == pytest.approx(-1.0 + 2.0 * 8.0 ** (2 / 3))  # (8.6)
    assert u == -100.0
    ctrl.step(0.01, [1e-5, -1.0])  # |z1| <= mu K_m Te^3 = 5.5e-3: L2, sigma_bar = z2
    assert ctrl.info["layer"] == 2.0
    assert ctrl.info == pytest.approx({"K": 1000.0, "large": 1.0, "layer": 2.0,
                                       "sigma_bar": -1.0, "K_m": 100.0})


def test_the_layer_boundary_belongs_to_l2():
    """(8.5): |z1| = mu K_m Te^3 exactly is in L2 (sigma_bar = z2); the next float is in L1.

    Te = 2^-6 makes mu K_m Te^3 exact however it is computed."""
    Te = 2.0**-6
    ctrl = ThirdOrderSMC(Te=Te, K_m=100.0, **SHAPE)
    edge = 55.0 * 100.0 * Te**3
    for z1, layer in ((edge, 2.0), (-edge, 2.0), (np.nextafter(edge, 1.0), 1.0),
                      (-np.nextafter(edge, 1.0), 1.0)):
        ctrl.reset()
        ctrl.step(0.0, [z1, -0.5])
        sigma_bar = -0.5 if layer == 2.0 else -0.5 + 2.0 * np.sign(z1) * abs(z1) ** (2 / 3)
        assert (ctrl.info["layer"], ctrl.info["sigma_bar"]) == pytest.approx(
            (layer, sigma_bar), rel=1e-15), z1


def test_conditions_propositions_8_5_1_and_8_5_2():
    bounds = Bounds(a_M=20.0, b_m=1.0, b_M=3.0, noise_M=1e-3)
    ctrl = AdaptiveThirdOrderSMC(Te=0.01, **TABLE_8_2)
    conds = {c.source: c for c in ctrl.conditions(bounds)}
    assert conds["Theorem 8.1"].met
    # the thesis's own gamma = 10 does not meet gamma > 3 b_M/b_m + 4 = 13 for (8.53)
    assert not conds["Proposition 8.5.1"].met and conds["Proposition 8.5.1"].rhs == 13.0
    assert conds["Proposition 8.5.2"].lhs == pytest.approx(55 * 20 * 1e-6)
    assert conds["Proposition 8.5.2"].met is True
    with pytest.warns(TheoremConditionWarning, match="Proposition 8.5.1"):
        ThirdOrderSMC(Te=0.01, K_m=100.0, **SHAPE, a_M=20.0, b_m=1.0, b_M=3.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ThirdOrderSMC(Te=0.01, K_m=100.0, **{**SHAPE, "gamma": 14.0}, a_M=20.0, b_m=1.0,
                      b_M=3.0)
    with pytest.raises(ParameterError, match="mu=0"):
        ThirdOrderSMC(Te=0.01, K_m=100.0, gamma=10.0, alpha=2.0, mu=0)
    with pytest.raises(ParameterError, match="K_mm=-1"):
        AdaptiveThirdOrderSMC(Te=0.01, **{**TABLE_8_2, "K_mm": -1})


def test_compiled_and_python_paths_identical():
    runs = [sm.simulate(TripleIntegrator(), AdaptiveThirdOrderSMC(Te=0.01, **TABLE_8_2), Te=0.01,
                        dt=1e-3, t_final=2.0, x0=[5.0, 0.0, -10.0], path=path)
            for path in ("compiled", "python")]
    np.testing.assert_array_equal(runs[0].x, runs[1].x)
    np.testing.assert_array_equal(runs[0].info["K_m"], runs[1].info["K_m"])


def test_constant_gain_is_the_initial_gain_of_the_shared_core():
    ctrl = ThirdOrderSMC(Te=0.01, K_m=10.0, **SHAPE)
    assert (ctrl.K_m0, ctrl.K_mm, ctrl.Lambda) == (10.0, 0.0, 0.0)
    assert "K_m0" not in ctrl.config and "K_mm" not in ctrl.config
    stronger = ctrl.replace(K_m=20.0)
    assert stronger.params[0] == 20.0 and stronger.state[5] == 20.0 and ctrl.params[0] == 10.0
    with pytest.raises(AttributeError, match="replace"):
        ctrl.K_m = 20.0

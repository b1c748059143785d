"""The switching-gain family (3.1)-(3.2): twisting, 2SMOFC and twisting-like control."""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np
import pytest

import slidingmode as sm
from slidingmode.controllers.switching_gain import (
    SecondOrderOutputFeedback,
    Twisting,
    TwistingLike,
    smofc_eta,
    standard_gains,
    twisting_like_samples,
)
from slidingmode.controllers.tuning import Bounds
from slidingmode.errors import ParameterError, TheoremConditionWarning
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from tests.controllers.large_gain import (
    SIGNS,
    WIDE_BOUNDS,
    assert_large_gain_follows_4_5_to_4_8,
    planned_samples,
)
from tests.controllers.order_fit import ORDER_TOLERANCE, fitted_order, steady_max

TABLE_5_1 = Bounds(a_M=5.0, b_m=1.0, b_M=1.0)
GAINS = {"K_m": 15.0, "gamma": 5.0}


def make(kind: str, Te: float) -> sm.controllers.base.Controller:
    """TWC, 2SMOFC or TWLC with the gains of Table 5.1."""
    if kind == "TWC":
        return Twisting(Te=Te, **GAINS)
    if kind == "2SMOFC":
        return SecondOrderOutputFeedback(Te=Te, **GAINS)
    return TwistingLike(Te=Te, **GAINS, a_M=5.0, b_m=1.0)


def convergence_time(t: np.ndarray, z1: np.ndarray, band: float = 0.05) -> float:
    """First time after which |z1| stays below ``band``."""
    outside = np.nonzero(np.abs(z1) > band)[0]
    return float(t[outside[-1] + 1]) if outside.size else 0.0


@pytest.fixture(scope="module")
def table_5_1() -> dict[str, sm.SimResult]:
    """The set-up of Table 5.1: (5.1), z0 = (10, 10), Te = 0.01, dt = 1e-3, 80 s."""
    plant = PerturbedDoubleIntegrator()
    return {kind: sm.simulate(plant, make(kind, 0.01), Te=0.01, dt=1e-3, t_final=80.0,
                              x0=[10.0, 10.0]) for kind in ("TWC", "2SMOFC", "TWLC")}


def last_ten_seconds(r: sm.SimResult) -> np.ndarray:
    return r.t >= r.t_end - 10.0


def test_table_5_1_convergence_times(table_5_1):
    times = {k: convergence_time(r.t, r.x[:, 0]) for k, r in table_5_1.items()}
    assert times["TWC"] < 5.0
    assert times["TWLC"] < 10.0
    assert times["2SMOFC"] > 50.0


def test_table_5_1_twisting_like_equals_2smofc_in_steady_state(table_5_1):
    twlc, smofc = table_5_1["TWLC"], table_5_1["2SMOFC"]
    w = last_ten_seconds(twlc)
    assert np.all(twlc.info["tau"][w] == 0.01)  # tau_i = Te: one large-gain sample
    for r in (twlc, smofc):
        sgn = np.sign(r.s[:, 0])
        detected = np.r_[False, sgn[1:] != sgn[:-1]]
        np.testing.assert_array_equal(r.info["large"][w] == 1.0, detected[w])
    figures = [(np.abs(r.x[w, 0]).mean(), np.abs(r.u[w, 0]).mean()) for r in (twlc, smofc)]
    np.testing.assert_allclose(figures[0], figures[1], rtol=1e-9)
    # the thesis: mean|z1| = 0.0035, mean|u| = 34.2581 for both
    assert figures[0][0] == pytest.approx(0.0035, rel=0.3)
    assert figures[0][1] == pytest.approx(34.2581, rel=0.1)


def test_large_interval_is_half_open_so_tau_te_is_2smofc():
    """(4.3) read as tau_i/Te samples: with tau_i = Te throughout, TWLC is 2SMOFC bit for bit."""
    plant = PerturbedDoubleIntegrator()
    runs = [sm.simulate(plant, make(kind, 0.01), Te=0.01, dt=1e-3, t_final=20.0, x0=[0.0, 0.0])
            for kind in ("2SMOFC", "TWLC")]
    assert runs[1].info["tau"].max() == 0.01  # 0 before the first detection, then Te
    np.testing.assert_array_equal(runs[0].x, runs[1].x)
    np.testing.assert_array_equal(runs[0].u, runs[1].u)


def test_lemma_4_2_1_distance_bound_agrees_with_4_6_not_10_22(table_5_1):
    """L = |z2(T_s^i) - z2(T_s^(i-1))| >= K_M^min tau + K_m^min taubar, the weights of (4.6).

    The swapped weights of (10.22) overestimate L on intervals with taubar > tau.
    """
    r = table_5_1["TWLC"]
    _, Kmin, _, KMmin = make("TWLC", 0.01).extremes(TABLE_5_1)
    sgn = np.sign(r.s[:, 0])
    detections = np.nonzero(sgn[1:] != sgn[:-1])[0] + 1
    ok_46 = []
    ok_1022 = []
    for a, b in itertools.pairwise(detections):
        L = abs(r.x[b, 1] - r.x[a, 1])
        tau = r.info["large"][a:b].sum() * r.Te
        taubar = (b - a) * r.Te - tau
        ok_46.append(L >= (KMmin * tau + Kmin * taubar) * (1 - 1e-9))
        ok_1022.append(L >= (KMmin * taubar + Kmin * tau) * (1 - 1e-9))
    assert len(ok_46) > 100
    assert all(ok_46)
    assert not all(ok_1022)


@pytest.mark.parametrize("kind", ["TWC", "2SMOFC", "TWLC"])
def test_real_second_order_sliding(kind):
    """max|z1| = O(Te^2) and max|z2| = O(Te) on (5.1), inside the predicted domain."""
    plant = PerturbedDoubleIntegrator()
    Tes = [0.005, 0.01, 0.02, 0.04]
    z1, z2 = [], []
    for Te in Tes:
        ctrl = make(kind, Te)
        r = sm.simulate(plant, ctrl, Te=Te, dt=Te / 10, t_final=30.0, x0=[0.0, 0.0])
        z1.append(steady_max(r.t, r.x[:, 0], 20.0))
        z2.append(steady_max(r.t, r.x[:, 1], 20.0))
        domain = ctrl.final_domain(TABLE_5_1)
        assert z1[-1] <= domain["z1"]
        assert z2[-1] <= domain["z2"]
    assert fitted_order(Tes, z1) == pytest.approx(2.0, abs=ORDER_TOLERANCE)
    assert fitted_order(Tes, z2) == pytest.approx(1.0, abs=ORDER_TOLERANCE)


def test_table_5_1_steady_states_inside_domains(table_5_1):
    for kind, r in table_5_1.items():
        w = last_ten_seconds(r)
        domain = make(kind, 0.01).final_domain(TABLE_5_1)
        assert np.abs(r.x[w, 0]).max() <= domain["z1"], kind
        assert np.abs(r.x[w, 1]).max() <= domain["z2"], kind


def test_2smofc_unperturbed_domain_lemma_3_4_1():
    """(3.53)-(3.54) with a = 0, b = 1: |z1| < K_m (eta-1)^2 Te^2/2, |z2| < K_m eta Te."""
    plant = PerturbedDoubleIntegrator(A=0.0)
    ctrl = SecondOrderOutputFeedback(Te=0.01, **GAINS)
    r = sm.simulate(plant, ctrl, Te=0.01, dt=1e-3, t_final=30.0, x0=[0.5, 0.0])
    domain = ctrl.final_domain(Bounds(a_M=0.0, b_m=1.0, b_M=1.0))
    eta = smofc_eta(5.0)
    assert eta == pytest.approx(4.5)
    assert domain == pytest.approx({"z1": 0.5 * 15 * 3.5**2 * 1e-4, "z2": 15 * 4.5 * 0.01})
    assert steady_max(r.t, r.x[:, 0], 20.0) < domain["z1"]
    assert steady_max(r.t, r.x[:, 1], 20.0) < domain["z2"]


def test_twisting_domain_formula_3_40():
    """mu1 solves (3.40); (3.41) follows from it."""
    ctrl = Twisting(Te=0.01, **GAINS)
    d = ctrl.final_domain(TABLE_5_1)
    Kmax, Kmin, KMmax, KMmin = 20.0, 10.0, 80.0, 70.0
    mu1 = d["z2"] / 0.01
    lhs = (1 / Kmax - 1 / KMmin) * mu1**2 - 4 * mu1 - 2.5 * Kmax
    assert lhs == pytest.approx((1 / Kmax - 1 / KMmax) * KMmax**2)
    assert d["z1"] == pytest.approx((mu1**2 / (2 * Kmin) + mu1 - Kmin / 2) * 1e-4)
    assert ctrl.final_domain(Bounds(a_M=20.0, b_m=1.0, b_M=1.0)) is None


def test_twisting_like_samples_formula():
    """(4.5)-(4.7) by hand: K_m = 15, gamma = 5, a_M = 5, b = 1."""
    Kmin, KMmax, KMmin = 10.0, 80.0, 70.0
    alpha = math.sqrt(Kmin) / (math.sqrt(KMmax) + math.sqrt(Kmin))
    for n_large, n_small in [(0, 40), (3, 25), (10, 0), (1, 2)]:
        expected = max(math.floor(2 * alpha * (n_large * KMmin + n_small * Kmin) / KMmax - 1), 1)
        assert twisting_like_samples(n_large, n_small, 15.0, 5.0, 5.0, 1.0, 1.0) == expected
    assert twisting_like_samples(0, 40, 4.0, 5.0, 5.0, 1.0, 1.0) == 1  # K_m^min < 0
    # K_m^min = 0.5, small but positive: (4.6) still applies, 12 samples after 4000 small ones
    assert twisting_like_samples(0, 4000, 5.5, 5.0, 5.0, 1.0, 1.0) == planned_samples(
        0, 4000, 5.5, 5.0, TABLE_5_1) == 12
    # K_m = a_M = 0 (an adaptive gain fallen to 0): alpha of (4.7) would be 0/0; one sample
    # on both paths (numpy scalars, as the Python path's cores get them)
    args = np.array([0.0, 40.0, 0.0, 5.0, 0.0, 1.0, 1.0])
    assert twisting_like_samples(*args) == twisting_like_samples.py_func(*args) == 1


def test_twisting_like_large_gain_with_b_M_above_b_m():
    """(4.5)-(4.8) with b_M = 3 b_m: K_m^min and K_M^min take b_m, K_M^max takes b_M (3.6)."""
    ctrl = TwistingLike(Te=0.01, K_m=50.0, gamma=6.0, a_M=5.0, b_m=0.5, b_M=1.5)
    planned = assert_large_gain_follows_4_5_to_4_8(ctrl, SIGNS, WIDE_BOUNDS)
    assert planned == [5, 1, 1, 1, 1, 3, 1]  # tau_6 cut short: 2 of its 3 samples applied


@pytest.mark.parametrize("path", ["compiled", "python"])
@pytest.mark.parametrize("form", ["switching-gain", "standard"])
def test_twisting_info_is_the_applied_gain_and_3_34(form, path):
    """``large`` is 1 exactly on T_H = {sign(z1) sign(z2) = 1} (3.34), also where z1 or z2
    is 0; ``K`` is the gain of (3.2) in the switching-gain form (3.33) and the magnitude
    of the input in the standard form (3.30). The same on the Python path, whose core
    divides as Python does (a zero divisor raises there)."""
    ctrl = Twisting(Te=0.01, **GAINS, form=form)
    core = type(ctrl).core if path == "compiled" else type(ctrl).core.py_func
    K1, K2 = standard_gains(15.0, 5.0)
    for z1, z2 in itertools.product([-2.0, -0.0, 0.0, 3.0], repeat=2):
        info, u = np.zeros(2), np.zeros(1)
        core(0.0, np.array([z1, z2]), ctrl.params, ctrl.state, info, u)
        in_T_H = np.sign(z1) * np.sign(z2) == 1.0
        K = 75.0 if in_T_H else 15.0
        if form == "standard":
            assert u[0] == -K1 * np.sign(z1) - K2 * np.sign(z2)  # (3.30)
            K = abs(u[0])
        else:
            assert u[0] == -K * np.sign(z1)  # (3.33)
        assert info.tolist() == [K, 1.0 if in_T_H else 0.0], (z1, z2)


def test_standard_and_switching_gain_forms():
    ctrl = Twisting(Te=0.01, K1=45.0, K2=30.0)
    assert (ctrl.K_m, ctrl.gamma) == pytest.approx((15.0, 5.0))
    std = Twisting(Te=0.01, K1=45.0, K2=30.0, form="standard")
    for s in ([1.0, 2.0], [1.0, -2.0], [-1.0, -2.0], [-0.5, 3.0]):
        assert ctrl.step(0.0, s) == std.step(0.0, s)
    assert ctrl.step(0.0, [1.0, 1.0]) == -75.0
    assert ctrl.info == {"K": 75.0, "large": 1.0}
    assert ctrl.step(0.0, [1.0, -1.0]) == -15.0


def test_2smofc_large_gain_one_sample_after_sign_change():
    ctrl = SecondOrderOutputFeedback(Te=0.01, **GAINS)
    u = [ctrl.step(k * 0.01, [z]) for k, z in enumerate([1.0, 0.5, -0.1, -0.2, 0.3, 0.4])]
    assert u == [-15.0, -15.0, 75.0, 15.0, -75.0, -15.0]
    ctrl.reset()
    assert ctrl.step(0.0, [-1.0]) == 15.0  # the first sample is never a detection


def test_conditions_and_warnings():
    twc = Twisting(Te=0.01, **GAINS)
    conds = twc.conditions(TABLE_5_1)
    assert [c.source for c in conds] == ["Theorem 3.3", "Theorem 3.3", "(3.31)", "(3.31)"]
    assert all(c.met for c in conds)
    assert conds[1].rhs == 3.0
    smofc = SecondOrderOutputFeedback(Te=0.01, K_m=15.0, gamma=2.5)
    assert [c.met for c in smofc.conditions(TABLE_5_1)] == [True, False]
    with pytest.warns(TheoremConditionWarning, match=r"gamma > 2 \+ b_M/b_m: 2.5 > 3"):
        TwistingLike(Te=0.01, K_m=15.0, gamma=2.5, a_M=5.0, b_m=1.0)
    with pytest.warns(TheoremConditionWarning) as caught:
        Twisting(Te=0.01, K_m=4.0, gamma=5.0, a_M=5.0, b_m=1.0)
    # K_m = K1 - K2 = 4 < a_M/b_m breaks Theorem 3.3 and (3.31) alike: one warning each
    assert sorted(str(w.message).split(":")[0] for w in caught) == [
        "(K1 - K2) b_m > a_M", "K_m > a_M/b_m"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        TwistingLike(Te=0.01, **GAINS, a_M=5.0, b_m=1.0)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"K_m": -1.0, "gamma": 5.0}, "K_m=-1.0 must be > 0"),
    ({"K_m": 15.0, "gamma": 1.0}, "gamma=1.0 must be > 1"),
    ({"K_m": 15.0, "gamma": 5.0, "Te": 0.0}, "Te=0.0 must be > 0"),
    ({"K_m": 15.0, "gamma": 5.0, "a_M": 5.0}, "a_M and b_m together"),
    ({"K_m": 15.0, "gamma": 5.0, "a_M": 5.0, "b_m": 2.0, "b_M": 1.0}, "b_M=1.0 must be >= b_m"),
])
def test_hard_constraints_raise(kwargs, match):
    kwargs = {"Te": 0.01, **kwargs}
    with pytest.raises(ParameterError, match=match):
        SecondOrderOutputFeedback(**kwargs)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"K1": 30.0, "K2": 45.0}, r"K1=30.0 must be > 45 \(K1 > K2 > 0 \(3.31\)\)"),
    ({"K1": 45.0, "K2": 0.0}, "K2=0.0 must be > 0"),
    ({"K1": 45.0}, "K1 and K2 must be given together"),
    ({"K_m": 15.0, "K1": 45.0, "K2": 30.0}, r"give either \(K_m, gamma\) or \(K1, K2\), not both"),
    ({"K_m": 15.0}, r"twisting needs K_m and gamma \(or K1 and K2\)"),
    ({"K_m": 15.0, "gamma": 5.0, "form": "std"}, "form='std' must be one of"),
])
def test_twisting_gain_forms_are_checked(kwargs, match):
    """docs/controllers/twisting.md: K1 > K2 > 0 in the standard gains, one form at a time."""
    with pytest.raises(ParameterError, match=match):
        Twisting(Te=0.01, **kwargs)


def test_compiled_and_python_paths_identical():
    plant = PerturbedDoubleIntegrator()
    runs = [sm.simulate(plant, make("TWLC", 0.01), Te=0.01, dt=1e-3, t_final=3.0,
                        x0=[10.0, 10.0], path=path) for path in ("compiled", "python")]
    np.testing.assert_array_equal(runs[0].x, runs[1].x)
    np.testing.assert_array_equal(runs[0].info["tau"], runs[1].info["tau"])


def test_tau_recursion_uses_the_large_gain_time_actually_applied():
    """A sign change before tau_(i-1) has elapsed cuts the large gain short, (3.8)."""
    ctrl = make("TWLC", 0.01)
    signs = [1.0] * 400 + [-1.0] * 10 + [1.0]
    for k, s in enumerate(signs):
        ctrl.step(k * 0.01, [s])
        if k == 400:
            assert ctrl.info["tau"] == pytest.approx(0.25)  # floor(2 alpha 400 K_m^min/K_M^max - 1)
    # 10 large-gain samples applied, not the 25 planned: floor(2 alpha 10 K_M^min/K_M^max - 1) = 3
    assert ctrl.info["tau"] == pytest.approx(0.03)
    assert twisting_like_samples(25, 0, 15.0, 5.0, 5.0, 1.0, 1.0) == 10  # the planned reading


def test_standard_gains_settle_to_the_switching_gain_form():
    """(3.32): K1, K2 become K_m, gamma in the config, which rebuilds the same law."""
    ctrl = Twisting(Te=0.01, K1=45.0, K2=30.0, form="standard")
    assert {k: ctrl.config[k] for k in ("K_m", "gamma", "K1", "K2", "form")} == {
        "K_m": 15.0, "gamma": 5.0, "K1": None, "K2": None, "form": "standard"}
    twin = Twisting(**ctrl.config)
    np.testing.assert_array_equal(twin.params, ctrl.params)
    with pytest.raises(ParameterError, match="not both"):
        ctrl.replace(K1=50.0, K2=30.0)
    assert ctrl.replace(K_m=None, gamma=None, K1=50.0, K2=30.0).K_m == 20.0


def test_bounds_default_b_M_to_b_m_and_are_immutable():
    ctrl = TwistingLike(Te=0.01, **GAINS, a_M=5.0, b_m=1.0)
    assert ctrl.bounds == TABLE_5_1 and ctrl.config["b_M"] == 1.0
    assert ctrl.params[4:].tolist() == [5.0, 1.0, 1.0]
    with pytest.raises(AttributeError, match=r"replace\(a_M=6.0\)"):
        ctrl.a_M = 6.0
    wider = ctrl.replace(b_M=2.0)
    assert wider.bounds == Bounds(a_M=5.0, b_m=1.0, b_M=2.0) and ctrl.bounds == TABLE_5_1
    assert SecondOrderOutputFeedback(Te=0.01, **GAINS).bounds is None

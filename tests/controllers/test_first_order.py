"""First-order SMC (1.18), (1.26)-(1.28): real sliding of order 1, boundary layers, (1.20)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from slidingmode import simulate
from slidingmode.controllers.first_order import FirstOrderSMC
from slidingmode.controllers.tuning import Bounds, warn_unmet
from slidingmode.errors import ParameterError, TheoremConditionWarning
from slidingmode.plants.double_integrators import FirstOrderExample, PerturbedDoubleIntegrator
from slidingmode.schemes.base import LinearScheme
from tests.controllers.order_fit import ORDER_TOLERANCE, fitted_order, steady_max

TES = (0.02, 0.01, 0.005, 0.0025)
K = 3.0
SURFACE = LinearScheme(C=[[1.0, 1.0]])  # sigma = x2 + c1 x1 with c1 = 1 (1.22)


@pytest.fixture(scope="module")
def sign_runs():
    """(1.21) with alpha = 1 under u = -3 sign(sigma), from x0 = (1, 0) as for Figure 1.1."""
    runs = []
    for Te in TES:
        res = simulate(FirstOrderExample(alpha=1.0), FirstOrderSMC(Te=Te, K=K), Te=Te,
                       dt=Te / 4, t_final=6.0, x0=[1.0, 0.0], scheme=SURFACE)
        # sigma' = u + alpha sin(x1) + c1 x2 just after each sample, from the exact state
        sigma_dot = res.w[:, 0] + np.sin(res.x[:, 0]) + res.x[:, 1]
        runs.append((Te, res, sigma_dot))
    return runs


def test_sign_gives_real_first_order_sliding(sign_runs) -> None:
    sigma = [steady_max(r.t, r.sigma, 4.0) for _, r, _ in sign_runs]
    sigma_dot = [steady_max(r.t, sd, 4.0) for _, r, sd in sign_runs]
    assert fitted_order(TES, sigma) == pytest.approx(1.0, abs=ORDER_TOLERANCE)
    # one order lower: sigma' keeps switching between about +-K whatever Te
    assert fitted_order(TES, sigma_dot) == pytest.approx(0.0, abs=ORDER_TOLERANCE)
    assert min(sigma_dot) > 0.9 * K


def test_sign_stays_inside_the_predicted_real_sliding_band(sign_runs) -> None:
    for Te, res, _ in sign_runs:
        window = res.t >= 4.0
        # a = alpha sin(x1) + c1 x2 (1.8), bounded over the steady window
        a_M = float(np.max(np.abs(np.sin(res.x[window, 0]) + res.x[window, 1])))
        ctrl = FirstOrderSMC(Te=Te, K=K)
        band = ctrl.final_domain(Bounds(a_M=a_M, b_m=1.0, b_M=1.0))["sigma"]
        observed = steady_max(res.t, res.sigma, 4.0)
        assert observed <= band
        assert observed >= 0.4 * band  # the band is the real chattering, not a loose bound


@pytest.mark.parametrize("function", ["sat", "atan", "tanh"])
def test_smooth_functions_settle_on_the_boundary_layer_closed_form(function) -> None:
    # (5.1) with A = 1, omega = 1 and sigma = z2 + z1: sigma' = u + sin(t) + z2, a persistent a
    Te, delta = 0.005, 0.05
    ctrl = FirstOrderSMC(Te=Te, K=K, function=function, delta=delta)
    res = simulate(PerturbedDoubleIntegrator(A=1.0, omega=1.0), ctrl, Te=Te, dt=Te / 5,
                   t_final=10.0, x0=[1.0, 0.0], scheme=SURFACE)
    a = np.sin(res.t) + res.x[:, 1]
    bounds = Bounds(a_M=steady_max(res.t, a, 5.0), b_m=1.0, b_M=1.0)
    assert all(c.met for c in ctrl.conditions(bounds))
    layer = ctrl.final_domain(bounds)["sigma"]
    inverse = {"sat": lambda y: y, "atan": lambda y: math.tan(math.pi * y / 2),
               "tanh": math.atanh}[function]
    assert layer == pytest.approx(delta * inverse(bounds.a_M / K), rel=1e-12)
    observed = steady_max(res.t, res.sigma, 6.0)
    assert 0.8 * layer <= observed <= layer


def test_condition_1_20_reports_eta_and_warns_when_unmet() -> None:
    ctrl = FirstOrderSMC(Te=0.01, K=3.0)
    (met,) = ctrl.conditions(Bounds(a_M=2.0, b_m=1.0, b_M=1.0))
    assert (met.lhs, met.op, met.rhs, met.met, met.source) == (3.0, ">", 2.0, True, "(1.20)")
    assert "eta = K b_m - a_M = 1)" in met.statement
    (unmet,) = ctrl.conditions(Bounds(a_M=2.0, b_m=0.5, b_M=1.0))
    assert unmet.rhs == 4.0 and not unmet.met
    assert ctrl.final_domain(Bounds(a_M=2.0, b_m=0.5, b_M=1.0)) is None
    with pytest.warns(TheoremConditionWarning, match=r"K > a_M/b_m.*: 3 > 4 -- NOT met"):
        warn_unmet([unmet])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warn_unmet([met])


def test_bounds_given_at_construction_warn_about_unmet_conditions() -> None:
    with pytest.warns(TheoremConditionWarning, match=r"\(1.20\)") as record:
        ctrl = FirstOrderSMC(Te=0.01, K=1.0, a_M=2.0, b_m=1.0)
    assert len(record) == 1 and record[0].filename == __file__
    assert ctrl.config["a_M"] == 2.0  # the bounds are part of the rebuildable config
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        FirstOrderSMC(Te=0.01, K=3.0, a_M=2.0, b_m=1.0)
        FirstOrderSMC(Te=0.01, K=1.0)  # no bounds: nothing to check
    with pytest.raises(ParameterError, match="bounds b_M are needed"):
        FirstOrderSMC(Te=0.01, K=3.0, function="sat", a_M=2.0, b_m=1.0)


def test_sampled_layer_condition_for_a_thin_layer() -> None:
    # b_M K Te v'(0)/delta = 2 * 3 * 0.01 * (2/pi) / 0.01 > 1: the sampled atan layer overshoots
    ctrl = FirstOrderSMC(Te=0.01, K=3.0, function="atan", delta=0.01)
    _, layer = ctrl.conditions(Bounds(a_M=1.0, b_m=1.0, b_M=2.0))
    assert layer.lhs == pytest.approx(12.0 / math.pi) and not layer.met
    assert ctrl.final_domain(Bounds(a_M=1.0, b_m=1.0, b_M=2.0)) is None


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"K": 0.0}, "K=0.0 must be > 0"),
    ({"K": -1.0}, "K=-1.0 must be > 0"),
    ({"K": 1.0, "Te": 0.0}, "Te=0.0 must be > 0"),
    ({"K": 1.0, "delta": -0.1}, "delta=-0.1 must be > 0"),
    ({"K": 1.0, "function": "relay"}, "function='relay' must be one of"),
    ({"K": float("nan")}, "K=nan must be finite"),
])
def test_hard_constraints_raise_naming_the_parameter(kwargs, message) -> None:
    kwargs = {"Te": 0.01, **kwargs}
    with pytest.raises(ParameterError, match=message):
        FirstOrderSMC(**kwargs)


def test_missing_bounds_are_named() -> None:
    with pytest.raises(ParameterError, match="bounds b_m are needed"):
        FirstOrderSMC(Te=0.01, K=1.0).conditions(Bounds(a_M=1.0))

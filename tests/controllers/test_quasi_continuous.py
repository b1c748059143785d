"""Quasi-continuous HOSM (1.41)-(1.44): the recursion, its closed forms, real r-sliding."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slidingmode import simulate
from slidingmode.controllers.quasi_continuous import QuasiContinuous
from slidingmode.controllers.tuning import Bounds
from slidingmode.errors import ParameterError
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from slidingmode.plants.uncertain_integrators import TripleIntegrator
from tests.controllers.order_fit import ORDER_TOLERANCE, fitted_order, steady_max

# Te from 0.02 to 0.0025 by factors sqrt(2): the steady max over a window varies with the
# phase of the limit cycle, and seven points average that out of the fitted slope
TES = tuple(0.02 * 2.0 ** (-k / 2) for k in range(7))
values = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False, allow_infinity=False)


def spow(x: float, p: float) -> float:
    return math.copysign(abs(x) ** p, x) if x != 0.0 else 0.0


def closed_form_r2(alpha, beta1, s0, s1):
    """(1.43)."""
    den = abs(s1) + beta1 * abs(s0) ** 0.5
    return 0.0 if den == 0.0 else -alpha * (s1 + beta1 * spow(s0, 0.5)) / den


def closed_form_r3(alpha, beta1, beta2, s0, s1, s2):
    """(1.44)."""
    n1 = abs(s1) + beta1 * abs(s0) ** (2.0 / 3.0)
    phi1 = s1 + beta1 * spow(s0, 2.0 / 3.0)
    num = s2 + (beta2 * n1 ** -0.5 * phi1 if n1 > 0.0 else 0.0)
    den = abs(s2) + beta2 * n1**0.5
    return 0.0 if den == 0.0 else -alpha * num / den


def closed_form_r4(alpha, s0, s1, s2, s3):
    """Levant (2005b), the r = 4 controller written out (beta = 0.5, 1, 3):

    u = -alpha [s3 + 3 (s2 + (|s1| + 0.5|s0|^(3/4))^(-1/3) (s1 + 0.5|s0|^(3/4) sign s0))
                 (|s2| + (|s1| + 0.5|s0|^(3/4))^(2/3))^(-1/2)]
        / [|s3| + 3 (|s2| + (|s1| + 0.5|s0|^(3/4))^(2/3))^(1/2)]
    """
    n1 = abs(s1) + 0.5 * abs(s0) ** 0.75
    phi1 = s1 + 0.5 * spow(s0, 0.75)
    n2 = abs(s2) + n1 ** (2.0 / 3.0)
    phi2 = s2 + (n1 ** (-1.0 / 3.0) * phi1 if n1 > 0.0 else 0.0)
    num = s3 + (3.0 * phi2 * n2 ** -0.5 if n2 > 0.0 else 0.0)
    den = abs(s3) + 3.0 * n2**0.5
    return 0.0 if den == 0.0 else -alpha * num / den


@settings(max_examples=300, deadline=None)
@given(values, values)
def test_recursion_equals_the_closed_form_1_43(s0, s1) -> None:
    ctrl = QuasiContinuous(Te=0.01, alpha=7.0, r=2, beta=[1.5])
    expected = closed_form_r2(7.0, 1.5, s0, s1)
    assert ctrl.step(0.0, [s0, s1]) == pytest.approx(expected, rel=1e-12, abs=1e-12)
    # N_{1,2} = |sigma'| + beta_1 |sigma|^(1/2) of (1.41)
    assert ctrl.info["N"] == pytest.approx(abs(s1) + 1.5 * abs(s0) ** 0.5, rel=1e-12)


@settings(max_examples=300, deadline=None)
@given(values, values, values)
def test_recursion_equals_the_closed_form_1_44(s0, s1, s2) -> None:
    ctrl = QuasiContinuous(Te=0.01, alpha=7.0, r=3, beta=[1.0, 2.0])
    expected = closed_form_r3(7.0, 1.0, 2.0, s0, s1, s2)
    u = ctrl.step(0.0, [s0, s1, s2])
    assert u == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert abs(u) <= 7.0 and ctrl.info["psi"] == pytest.approx(-u / 7.0)
    # N_{2,3} = |sigma''| + beta_2 N_{1,3}^(1/2), N_{1,3} = |sigma'| + beta_1 |sigma|^(2/3) (1.41)
    N1 = abs(s1) + abs(s0) ** (2.0 / 3.0)
    assert ctrl.info["N"] == pytest.approx(abs(s2) + 2.0 * N1**0.5, rel=1e-12)


def test_order_one_is_the_relay_and_the_origin_gives_zero() -> None:
    relay = QuasiContinuous(Te=0.01, alpha=3.0, r=1)
    assert [relay.step(0.0, [s]) for s in (-2.0, 0.0, 0.5)] == [3.0, 0.0, -3.0]
    assert QuasiContinuous(Te=0.01, alpha=3.0, r=3).step(0.0, [0.0, 0.0, 0.0]) == 0.0
    # on the r-sliding set of lower order the control is still defined: psi_1 = 0/0 -> 0
    assert QuasiContinuous(Te=0.01, alpha=3.0, r=3).step(0.0, [0.0, 0.0, 2.0]) == -3.0


def test_real_second_order_sliding_for_r_2() -> None:
    # (5.1) with A = 2, omega = 1: sigma = z1, sigma'' = u + 2 sin(t), a_M = 2 < alpha b_m
    z1, z2 = [], []
    for Te in TES:
        res = simulate(PerturbedDoubleIntegrator(A=2.0, omega=1.0),
                       QuasiContinuous(Te=Te, alpha=10.0, r=2), Te=Te, dt=Te / 4,
                       t_final=10.0, x0=[1.0, 0.0])
        z1.append(steady_max(res.t, res.s[:, 0], 5.0))
        z2.append(steady_max(res.t, res.s[:, 1], 5.0))
    assert fitted_order(TES, z1) == pytest.approx(2.0, abs=ORDER_TOLERANCE)
    assert fitted_order(TES, z2) == pytest.approx(1.0, abs=ORDER_TOLERANCE)


def test_real_third_order_sliding_for_r_3() -> None:
    # (8.53)'s triple integrator with b = 2 + sin(z1) in [1, 3] and a = 2 sin(t)
    s = [[], [], []]
    for Te in TES:
        res = simulate(TripleIntegrator(b0=2.0, b1=1.0, A=2.0, omega=1.0),
                       QuasiContinuous(Te=Te, alpha=10.0, r=3), Te=Te, dt=Te / 4,
                       t_final=10.0, x0=[1.0, 0.0, 0.0])
        for i in range(3):
            s[i].append(steady_max(res.t, res.s[:, i], 5.0))
    assert fitted_order(TES, s[0]) == pytest.approx(3.0, abs=ORDER_TOLERANCE)
    assert fitted_order(TES, s[1]) == pytest.approx(2.0, abs=ORDER_TOLERANCE)
    assert fitted_order(TES, s[2]) == pytest.approx(1.0, abs=ORDER_TOLERANCE)


def test_the_gain_condition_with_the_numbers() -> None:
    ctrl = QuasiContinuous(Te=0.01, alpha=10.0, r=3)
    (cond,) = ctrl.conditions(Bounds(a_M=20.0, b_m=1.0, b_M=3.0))
    assert (cond.lhs, cond.op, cond.rhs, cond.met) == (10.0, ">", 20.0, False)
    (cond,) = ctrl.conditions(Bounds(a_M=2.0, b_m=1.0, b_M=3.0))
    assert cond.met
    assert ctrl.final_domain(Bounds(a_M=2.0, b_m=1.0, b_M=3.0)) is None


def test_order_sets_the_inputs_read_and_the_defaults() -> None:
    ctrl = QuasiContinuous(Te=0.01, alpha=1.0, r=3)
    assert (ctrl.order, ctrl.needs, ctrl.beta) == (3, 3, (1.0, 2.0))
    assert QuasiContinuous.needs == 1  # the class default is untouched
    assert QuasiContinuous(Te=0.01, alpha=1.0, r=5, beta=[1, 6, 5, 3]).needs == 5
    with pytest.raises(ValueError, match="needs 3"):
        ctrl.step(0.0, [1.0, 2.0])


@settings(max_examples=300, deadline=None)
@given(values, values, values, values)
def test_recursion_for_r_4_equals_levants_closed_form(s0, s1, s2, s3) -> None:
    ctrl = QuasiContinuous(Te=0.01, alpha=7.0, r=4, beta=[0.5, 1.0, 3.0])
    expected = closed_form_r4(7.0, s0, s1, s2, s3)
    assert ctrl.step(0.0, [s0, s1, s2, s3]) == pytest.approx(expected, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"alpha": 0.0}, "alpha=0.0 must be > 0"),
    ({"alpha": 1.0, "r": 0}, "r=0 must be >= 1"),
    ({"alpha": 1.0, "r": 2.5}, "r=2.5 must be a whole number"),
    ({"alpha": 1.0, "r": 3, "beta": [1.0]}, "has 1 values; r=3 needs r - 1 = 2"),
    ({"alpha": 1.0, "r": 2, "beta": [-1.0]}, r"beta\[0\]=-1.0 must be > 0"),
    ({"alpha": 1.0, "r": 4}, "beta must be given for r=4"),
    ({"alpha": 1.0, "Te": 0.0}, "Te=0.0 must be > 0"),
])
def test_hard_constraints_raise_naming_the_parameter(kwargs, message) -> None:
    kwargs = {"Te": 0.01, **kwargs}
    with pytest.raises(ParameterError, match=message):
        QuasiContinuous(**kwargs)


def test_default_betas_settle_into_the_config() -> None:
    ctrl = QuasiContinuous(Te=0.01, alpha=1.0, r=3)
    assert ctrl.config["beta"] == [1.0, 2.0]
    assert QuasiContinuous(**ctrl.config).params.tolist() == ctrl.params.tolist()
    with pytest.raises(ParameterError, match="has 2 values; r=2 needs r - 1 = 1"):
        ctrl.replace(r=2)
    assert ctrl.replace(r=2, beta=None).beta == (1.0,)

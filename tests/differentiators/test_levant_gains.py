"""Gain sets of Levant's differentiator and the recursive <-> non-recursive conversion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from slidingmode.differentiators.levant import Levant
from slidingmode.differentiators.levant_gains import (
    GAIN_SETS,
    nonrecursive_to_recursive,
    recursive_gains,
    recursive_to_nonrecursive,
)
from slidingmode.differentiators.offline import differentiate
from slidingmode.errors import ParameterError


def test_second_order_matches_substitution_in_1_52() -> None:
    """n = 2: kappa = (lambda_2, lambda_1 lambda_2^(1/2), lambda_0), from (1.50) into (1.52)."""
    kappa = recursive_to_nonrecursive([1.1, 1.5, 2.0])
    np.testing.assert_allclose(kappa, [2.0, 1.5 * 2.0**0.5, 1.1], rtol=1e-15)


def test_seventh_order_matches_published_nonrecursive_gains() -> None:
    """The n = 7 non-recursive gains quoted in the literature for the later set."""
    kappa = recursive_to_nonrecursive(GAIN_SETS["levant2018"][:8])
    published = [12.0, 84.14, 281.37, 455.40, 295.74, 88.78, 14.13, 1.1]
    np.testing.assert_allclose(kappa, published, atol=0.006)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.05, 50.0), min_size=2, max_size=13))
def test_conversion_round_trips(lambdas: list[float]) -> None:
    back = nonrecursive_to_recursive(recursive_to_nonrecursive(lambdas))
    np.testing.assert_allclose(back, lambdas, rtol=1e-11)


@pytest.mark.parametrize("discretization", ["euler", "taylor"])
@pytest.mark.parametrize("order", [1, 3, 7])
def test_recursive_and_nonrecursive_forms_are_one_vector_field(discretization: str,
                                                               order: int) -> None:
    """(1.50) and (1.51) give the same update from any state, up to rounding."""
    rng = np.random.default_rng(order)
    forms = {form: Levant(Te=1e-2, L=20.0, order=order, discretization=discretization,
                          form=form) for form in ("recursive", "non-recursive")}
    for _ in range(200):
        z0 = rng.normal(size=order + 1) * 10.0 ** rng.uniform(-3, 2, order + 1)
        f = z0[0] + rng.normal() * 10.0 ** rng.uniform(-4, 1)
        after = {}
        for form, d in forms.items():
            d.state[: order + 1] = z0
            d.step(0.0, f)
            after[form] = d.state[: order + 1].copy()
        np.testing.assert_allclose(after["recursive"], after["non-recursive"],
                                   rtol=1e-9, atol=1e-9 * np.abs(z0).max())


def test_both_forms_reach_the_same_accuracy() -> None:
    """Rounding makes the chattering sequences differ, not the accuracy."""
    Te = 1e-3
    t = np.arange(16000) * Te
    exact = np.column_stack([np.sin(t + i * np.pi / 2) for i in range(4)])
    err = {form: np.abs(differentiate(np.sin(t), Te, "levant", order=3, L=2.0,
                                      discretization="taylor", form=form)
                        - exact)[t >= 8.0].max(axis=0)
           for form in ("recursive", "non-recursive")}
    np.testing.assert_allclose(err["recursive"], err["non-recursive"], rtol=0.5)


def test_published_sets_and_their_limits() -> None:
    assert recursive_gains(5, "levant2003").tolist() == [1.1, 1.5, 2.0, 3.0, 5.0, 8.0]
    assert recursive_gains(12).tolist()[-1] == 32.0
    with pytest.raises(ParameterError, match=r"order=6 must be <= 5 for gains='levant2003'"):
        recursive_gains(6, "levant2003")
    with pytest.raises(ParameterError, match=r"order=13 must be <= 12"):
        recursive_gains(13)
    with pytest.raises(ParameterError, match=r"gains='levant' must be one of"):
        recursive_gains(2, "levant")


def test_explicit_gains_are_checked() -> None:
    assert recursive_gains(2, [1.2, 1.6, 2.5]).tolist() == [1.2, 1.6, 2.5]
    with pytest.raises(ParameterError, match=r"gains has 2 values; order=2 needs 3"):
        recursive_gains(2, [1.1, 1.5])
    with pytest.raises(ParameterError, match=r"gains\[1\]=-1.5 must be > 0"):
        recursive_gains(2, [1.1, -1.5, 2.0])


def test_order_beyond_the_sets_with_explicit_gains() -> None:
    """Any order works with explicit gains; order 13 with (1.1, 1.5, 2, ...) extended.

    One Taylor step computed by hand from (1.51) (module docstring of levant.py):
    e = z_0 - f, z_i <- sum_j Te^j/j! z_(i+j) - Te kappa_i L^((i+1)/(n+1)) |e|^((n-i)/(n+1))
    sign(e), with kappa from (1.50) by substitution, kappa_0 = lambda_n and
    kappa_i = lambda_(n-i) kappa_(i-1)^((n-i)/(n-i+1)) (as in the n = 2 test above).
    """
    n, Te, L = 13, 1e-2, 3.0
    gains = [*GAIN_SETS["levant2018"], 40.0]
    assert len(gains) == n + 1
    d = Levant(Te=Te, L=L, order=n, gains=gains, discretization="taylor")
    assert d.output_names == (*(f"y_d{i}" for i in range(n + 1)), "y")
    kappa = [gains[n]]
    for i in range(1, n + 1):
        kappa.append(gains[n - i] * kappa[-1] ** ((n - i) / (n - i + 1)))
    np.testing.assert_allclose(d.nonrecursive_gains, kappa, rtol=1e-13)
    rng = np.random.default_rng(13)
    z = rng.normal(size=n + 1)
    f = z[0] - 0.37  # e = 0.37 > 0
    d.reset(0.0)
    d.state[: n + 1] = z
    np.testing.assert_array_equal(d.step(0.0, f), [*z, f])  # a-priori estimate, then f
    e = z[0] - f
    expected = np.empty(n + 1)
    for i in range(n + 1):
        taylor = sum(Te**j / math.factorial(j) * z[i + j] for j in range(n - i + 1))
        expected[i] = taylor - Te * kappa[i] * L ** ((i + 1) / (n + 1)) * e ** ((n - i) / (n + 1))
    np.testing.assert_allclose(d.state[: n + 1], expected, rtol=1e-12, atol=1e-14)

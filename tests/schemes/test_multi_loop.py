"""MultiLoop: N SISO controllers on slices of s, bit-identical to running them apart."""

import numpy as np
import pytest

from slidingmode.controllers.first_order import FirstOrderSMC
from slidingmode.controllers.integral import IntegralTwistingLike
from slidingmode.controllers.multi_loop import MultiLoop
from slidingmode.controllers.super_twisting import SuperTwisting
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.errors import ParameterError


def make():
    return {"a": Twisting(Te=0.01, K_m=2.0, gamma=3.0),
            "b": IntegralTwistingLike(Te=0.01, K_m=0.5, gamma=5.0, alpha=1.0, dphi_M=0.01),
            "c": SuperTwisting(Te=0.01, p=1.0, q=0.5)}


def test_composite_equals_the_loops_stepped_apart():
    alone = make()
    composite = MultiLoop(make())
    assert composite.needs == 4 and composite.n_controls == 3
    assert composite.info_names[:2] == ("a.K", "a.large")
    rng = np.random.default_rng(7)
    for k in range(300):
        s = rng.normal(size=4) * np.exp(-k / 100)
        u = composite.step(k * 0.01, s)
        expected = [alone["a"].step(k * 0.01, s[:2]), alone["b"].step(k * 0.01, s[2:3]),
                    alone["c"].step(k * 0.01, s[3:])]
        assert list(u) == expected
    assert composite.info["b.v"] == alone["b"].info["v"]
    composite.reset()
    fresh = make()
    assert composite.step(0.0, [1.0, 1.0, 0.5, -0.2])[1] == fresh["b"].step(0.0, [0.5])


def test_one_compiled_core_per_combination():
    first, second = MultiLoop(make()), MultiLoop(make())
    assert type(first) is type(second)
    other = MultiLoop({"x": FirstOrderSMC(Te=0.01, K=1.0)})
    assert type(other) is not type(first)
    assert type(first).core is not type(other).core


def test_loops_must_share_the_sampling_period():
    with pytest.raises(ParameterError, match="same Te"):
        MultiLoop({"x": FirstOrderSMC(Te=0.01, K=1.0), "y": FirstOrderSMC(Te=0.02, K=1.0)})
    with pytest.raises(ParameterError, match="non-empty mapping"):
        MultiLoop({})

"""MultiLoop as a declared block: its config is JSON and rebuilds it, loops may be configs."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from slidingmode.controllers.first_order import FirstOrderSMC
from slidingmode.controllers.multi_loop import MultiLoop
from slidingmode.controllers.super_twisting import SuperTwisting
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.errors import ParameterError, TheoremConditionWarning


def loops() -> dict[str, object]:
    return {"a": Twisting(Te=0.01, K1=45.0, K2=30.0),
            "b": {"id": "super-twisting", "Te": 0.01, "p": 1.0, "q": 0.5}}


def outputs(ctrl: MultiLoop) -> np.ndarray:
    rng = np.random.default_rng(3)
    return np.array([ctrl.step(k * 0.01, rng.normal(size=ctrl.needs)) for k in range(100)])


def test_config_is_json_and_rebuilds_the_same_block() -> None:
    ctrl = MultiLoop(loops())
    config = json.loads(json.dumps(ctrl.config))
    assert config["Te"] == 0.01
    assert config["loops"]["a"] == {"id": "twisting", **ctrl.loops["a"].config}
    assert config["loops"]["b"]["lam"] == 1.0  # the loop given as a config, built
    assert isinstance(ctrl.loops["b"], SuperTwisting)
    twin = MultiLoop(**config)
    assert type(twin) is type(ctrl) and twin.config == ctrl.config
    np.testing.assert_array_equal(twin.params, ctrl.params)
    np.testing.assert_array_equal(outputs(twin), outputs(ctrl))


def test_loops_and_te_are_immutable_and_replace_rebuilds() -> None:
    ctrl = MultiLoop(loops())
    with pytest.raises(AttributeError, match=r"loops cannot be assigned.*replace\(loops="):
        ctrl.loops = {}
    stronger = ctrl.replace(loops={**ctrl.loops, "a": ctrl.loops["a"].replace(K_m=30.0)})
    assert stronger.loops["a"].K_m == 30.0 and ctrl.loops["a"].K_m == 15.0
    assert not np.array_equal(outputs(stronger), outputs(ctrl))
    other = ctrl.replace(loops={"x": FirstOrderSMC(Te=0.01, K=1.0)})
    assert other.n_controls == 1 and type(other).core is not type(ctrl).core
    with pytest.raises(ParameterError, match="runs other loops"):
        type(ctrl)(loops={"x": FirstOrderSMC(Te=0.01, K=1.0)})


def test_te_must_be_the_loops_and_entries_controllers_or_configs() -> None:
    assert MultiLoop(loops(), Te=0.01).Te == 0.01
    with pytest.raises(ParameterError, match=r"same Te; got Te=0.02; a: 0.01, b: 0.01"):
        MultiLoop(loops(), Te=0.02)
    with pytest.raises(ParameterError, match=r"loops\['x'\]=3 must be a Controller or its config"):
        MultiLoop({"x": 3})
    with pytest.raises(ParameterError, match=r"K=0\.0 must be > 0"):
        MultiLoop({"x": {"id": "first-order", "Te": 0.01, "K": 0.0}})


def test_a_loop_built_from_its_config_warns_like_the_controller() -> None:
    bad = {"id": "twisting", "Te": 0.01, "K_m": 4.0, "gamma": 5.0, "a_M": 5.0, "b_m": 1.0}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        MultiLoop({"a": bad})
    assert any(issubclass(w.category, TheoremConditionWarning) for w in caught)

"""The declaration layer: one Param per parameter gives validation, the attribute,
config, repr, signature, schema and the packed array."""

from __future__ import annotations

import inspect
import json
import math

import numpy as np
import pytest

from slidingmode import BlockError, ParameterError
from slidingmode.compiled import compiled
from slidingmode.controllers.base import Controller
from slidingmode.params import (
    Param,
    Signal,
    boolean,
    matrix,
    nonnegative,
    one_of,
    positive,
    reals,
    whole,
)


@compiled
def law(t, s, p, st, info, u):
    u[0] = -p[1] * s[0]


class Law(Controller):
    """A law with one parameter of each kind of check."""

    core = staticmethod(law)
    K = Param("gain", check=positive, unit="N")
    mode = Param("switching function", default="sat", check=one_of("sign", "sat"))
    n = Param("a whole number", default=2, check=whole(1))
    flag = Param("a switch", default=False, check=boolean)
    lam = Param("optional bound", default=None, check=nonnegative)


class Weighted(Law):
    """A law with list parameters, which lays out its own array."""

    weights = Param("a list", default=(1.0, 2.0), check=reals)
    C = Param("a matrix", default=None, check=matrix)

    def pack(self) -> list[float]:
        return [self.Te, self.K, *self.weights]


def test_values_are_validated_and_read_as_attributes() -> None:
    law_ = Weighted(Te=0.01, K=2, mode="sign", n=3.0, flag=True, weights=[3, 4], C=[1, 2])
    assert (law_.K, law_.mode, law_.n, law_.flag, law_.lam) == (2.0, "sign", 3, True, None)
    assert law_.weights == (3.0, 4.0) and law_.C == ((1.0, 2.0),)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({}, r"K is required: gain \(> 0\)"),
    ({"K": -1.0}, r"K=-1.0 must be > 0"),
    ({"K": True}, r"K=True must be a real number"),
    ({"K": "2"}, r"K='2' must be a real number"),
    ({"K": math.inf}, r"K=inf must be finite"),
    ({"K": 1.0, "mode": "tanh"}, r"mode='tanh' must be one of 'sign', 'sat'"),
    ({"K": 1.0, "n": 2.5}, r"n=2.5 must be a whole number"),
    ({"K": 1.0, "n": 0}, r"n=0 must be >= 1"),
    ({"K": 1.0, "flag": 1}, r"flag=1 must be true or false"),
    ({"K": 1.0, "lam": -1.0}, r"lam=-1.0 must be >= 0"),
    ({"K": 1.0, "weights": [1.0, "a"]}, r"weights\[1\]='a' must be a real number"),
    ({"K": 1.0, "weights": 3.0}, r"weights=3.0 must be a list of numbers"),
    ({"K": 1.0, "C": [[1.0], [1.0, 2.0]]}, r"C=.* must have rows of equal length"),
    ({"K": 1.0, "Km": 1.0}, r"Law has no parameter 'Km'; it accepts Te, K, mode"),
])
def test_bad_values_name_the_parameter_value_and_rule(kwargs, message) -> None:
    with pytest.raises(ParameterError, match=message.replace("Law has", "Weighted has")):
        Weighted(Te=0.01, **kwargs)


def test_the_default_pack_follows_the_declarations() -> None:
    law_ = Law(Te=0.01, K=2.0, mode="sat", flag=True)
    assert law_.params.tolist()[:5] == [0.01, 2.0, 1.0, 2.0, 1.0]
    assert np.isnan(law_.params[5])  # lam not given


def test_a_list_parameter_needs_its_own_pack() -> None:
    class Listed(Controller):
        core = staticmethod(law)
        weights = Param("a list", default=(1.0,), check=reals)

    with pytest.raises(BlockError, match=r"Listed.pack: parameter weights=\(1.0,\) is not a "
                                         r"number; override pack\(\)"):
        Listed(Te=0.01)


def test_blocks_are_immutable_and_replace_revalidates() -> None:
    law_ = Law(Te=0.01, K=2.0)
    with pytest.raises(AttributeError, match=r"Law.K cannot be assigned.*replace\(K=3\)"):
        law_.K = 3
    assert law_.replace(K=3.0).params[1] == 3.0 and law_.params[1] == 2.0
    with pytest.raises(ParameterError, match=r"K=-3.0 must be > 0"):
        law_.replace(K=-3.0)


def test_config_is_json_and_rebuilds_the_block() -> None:
    law_ = Weighted(Te=0.01, K=2.0, weights=(5.0,), C=[[1.0, 2.0]])
    config = json.loads(json.dumps(law_.config))
    again = Weighted(**config)
    assert again.config == law_.config
    assert again.params.tobytes() == law_.params.tobytes()


def test_repr_signature_and_schema_come_from_the_declarations() -> None:
    assert repr(Law(Te=0.01, K=2.0, n=4)) == "Law(Te=0.01, K=2.0, n=4)"
    sig = inspect.signature(Law)
    assert list(sig.parameters)[:3] == ["Te", "K", "mode"]
    assert sig.parameters["K"].default is inspect.Parameter.empty
    assert sig.parameters["mode"].default == "sat"
    schema = Law.schema()
    assert schema["K"] == {"meaning": "gain", "unit": "N", "constraint": "> 0",
                           "required": True, "default": None}
    assert schema["Te"]["unit"] == "s"
    assert schema["mode"]["constraint"] == "one of 'sign', 'sat'"


def test_signals_carry_meaning_and_unit_and_are_their_names() -> None:
    class Signalled(Controller):
        core = staticmethod(law)
        info_names = (Signal("K", "applied gain", "N"), "large")

    assert Signalled.signals() == {"info_names": [
        {"name": "K", "meaning": "applied gain", "unit": "N"},
        {"name": "large", "meaning": "", "unit": ""}]}
    assert Signalled.info_names[0] == "K" and json.dumps(list(Signalled.info_names)) == (
        '["K", "large"]')


def test_abstract_classes_cannot_be_built() -> None:
    with pytest.raises(TypeError, match=r"Controller is an abstract block class"):
        Controller(Te=0.01)

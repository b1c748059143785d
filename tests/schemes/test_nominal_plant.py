"""Schemes take their nominal model as None, keyword arguments or a plant."""

from __future__ import annotations

import pytest

from slidingmode import ParameterError
from slidingmode.plants.electropneumatic import Electropneumatic
from slidingmode.plants.helicopter import Helicopter3DOF
from slidingmode.schemes.electropneumatic import ElectropneumaticRD2
from slidingmode.schemes.helicopter import HelicopterScheme


@pytest.mark.parametrize(("scheme", "plant", "heavier"), [
    (ElectropneumaticRD2, Electropneumatic, {"M": 5.0}),
    (HelicopterScheme, Helicopter3DOF, {"M_h": 1.6}),
])
def test_the_nominal_model_from_none_keywords_or_an_instance(scheme, plant, heavier) -> None:
    default = scheme().params
    assert (scheme(nominal=plant()).params == default).all()
    assert (scheme(nominal={}).params == default).all()
    from_keywords = scheme(nominal=heavier).params
    from_plant = scheme(nominal=plant(**heavier)).params
    assert (from_keywords == from_plant).all() and not (from_keywords == default).all()
    with pytest.raises(ParameterError, match=rf"nominal=3 must be a {plant.__name__} instance"):
        scheme(nominal=3)

"""The declared parameters of every registered plant, estimator, scheme and reference.

Each block rebuilds from its ``config`` (the sidecar of a saved run) to the same
config and the same packed parameters, bit for bit; its declared parameters
cannot be assigned; ``replace`` of a number packs anew; and every constructor
keyword is in the schema with its meaning.
"""

from __future__ import annotations

import inspect
import math
from typing import Any

import numpy as np
import pytest

from slidingmode import registry
from slidingmode.block import Block
from slidingmode.differentiators.levant import Levant
from slidingmode.differentiators.twisting_like import TwistingLike
from slidingmode.plants.electropneumatic import Electropneumatic
from slidingmode.plants.helicopter import Helicopter3DOF
from slidingmode.plants.pendulum import Pendulum
from slidingmode.plants.pneumatic_flow import ServoValveFlow
from slidingmode.plants.uncertain_integrators import UncertainDoubleIntegrator
from slidingmode.references.sines import Sines
from slidingmode.schemes.base import LinearScheme
from slidingmode.schemes.electropneumatic import ElectropneumaticRD2, ElectropneumaticRD3
from slidingmode.schemes.helicopter import HelicopterScheme

KINDS = ("plant", "estimator", "scheme", "reference")
#: values of the parameters that have no default
REQUIRED = {"Te": 1e-3, "L": 5.0, "K_m": 20.0, "amplitude": 1.0, "omega": 2.0}


def registered() -> list[tuple[str, type[Block]]]:
    """``(kind/id, class)`` of the package's registered blocks of the four kinds."""
    return [(f"{kind}/{i}", registry.get(kind, i)) for kind in KINDS for i in registry.ids(kind)
            if registry.get(kind, i).__module__.startswith("slidingmode.")]


def build(cls: type[Block]) -> Block:
    """``cls`` with its defaults and :data:`REQUIRED` for the parameters without one."""
    return cls(**{n: REQUIRED[n] for n, p in cls.parameters.items() if p.required})


BLOCKS = registered()
DEFAULTS = [pytest.param(build(cls), id=name) for name, cls in BLOCKS]
# blocks with nested models, explicit gains, lists and infinities in their config
CONFIGURED = [
    pytest.param(Electropneumatic(M=3.6, flow={"C": 2e-8, "b": 0.4}, outputs="full-state"),
                 id="electropneumatic-flow-keywords"),
    pytest.param(Electropneumatic(flow=ServoValveFlow(leakage=0.0)), id="electropneumatic-flow"),
    pytest.param(Helicopter3DOF(gust_start=50.0, friction=(0.0, 0.0, 0.1)), id="helicopter"),
    pytest.param(Pendulum(m=2.0, R_cos=0.0), id="pendulum"),
    pytest.param(UncertainDoubleIntegrator(scale_after=2.0, t_change=3.0), id="t_change"),
    pytest.param(Levant(Te=1e-3, L=3.0, order=2, gains=[1.2, 1.6, 2.5], form="recursive",
                        discretization="taylor"), id="levant-gains"),
    pytest.param(TwistingLike(Te=1e-3, L=[20.0, 30.0], K_m=(40.0, 50), order=2, channel=1),
                 id="twisting-like-stages"),
    pytest.param(ElectropneumaticRD2(lam=30.0, nominal=Electropneumatic(M=4.0),
                                     acceleration="estimate"), id="rd2-nominal-plant"),
    pytest.param(ElectropneumaticRD3(nominal={"F_amplitude": 0.0}), id="rd3-nominal-keywords"),
    pytest.param(HelicopterScheme(nominal={"M_h": 1.6}, lam=[1, 2, 3]), id="helicopter-scheme"),
    pytest.param(LinearScheme(C=[[1.0, 1.0]]), id="linear-C"),
    pytest.param(Sines(amplitudes=[0.5, 0.5], omegas=[0.5, 1.0]), id="sines"),
]


def test_every_kind_is_covered() -> None:
    assert {name.split("/")[0] for name, _ in BLOCKS} == set(KINDS)


@pytest.mark.parametrize("block", DEFAULTS + CONFIGURED)
def test_a_block_rebuilds_from_its_config(block: Block) -> None:
    again = type(block)(**block.config)
    assert again.config == block.config
    assert again.params.tobytes() == block.params.tobytes()
    assert getattr(again, "output_names", ()) == getattr(block, "output_names", ())


@pytest.mark.parametrize("block", DEFAULTS)
def test_declared_parameters_cannot_be_assigned(block: Block) -> None:
    for name in type(block).parameters:
        with pytest.raises(AttributeError, match=rf"{name} cannot be assigned.*replace"):
            setattr(block, name, getattr(block, name))


def _numbers() -> list[Any]:
    """``(block, parameter)`` for each parameter of a number value in :data:`DEFAULTS`."""
    return [pytest.param(case.values[0], name, id=f"{case.id}.{name}")
            for case in DEFAULTS for name, value in case.values[0].config.items()
            if isinstance(value, int | float) and not isinstance(value, bool)]


def _changed(value: float) -> tuple[float, ...]:
    """Nearby values to try: whole numbers step by one, others move by 10 %."""
    if isinstance(value, int):
        return (value + 1,)
    if value == 0.0 or not math.isfinite(value):
        return (0.1, -0.1)
    return (0.9 * value, 1.1 * value)


@pytest.mark.parametrize(("block", "name"), _numbers())
def test_replacing_a_number_packs_it(block: Block, name: str) -> None:
    copies = []
    for value in _changed(getattr(block, name)):
        try:
            copies.append(block.replace(**{name: value}))
        except ValueError:  # a relation with another parameter (stroke < V0/S, ...)
            continue
    assert copies, f"no nearby value of {name} is accepted"
    for copy in copies:
        assert not np.array_equal(copy.params, block.params, equal_nan=True)


@pytest.mark.parametrize("cls", [pytest.param(cls, id=name) for name, cls in BLOCKS])
def test_every_keyword_has_a_meaning_in_the_schema(cls: type[Block]) -> None:
    schema = cls.schema()
    keywords = inspect.signature(cls).parameters
    assert set(keywords) == set(schema)
    for name in keywords:
        assert schema[name]["meaning"].strip(), name

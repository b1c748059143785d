"""``check_block`` passes every registered block of the package, and its checks bite.

Runs over ``registry.ids(kind)`` for every kind: a new block is covered as
soon as it registers (controllers with the contract test's examples, the
others with their defaults and the values of ``REQUIRED``), and a scheme
fails until :func:`slidingmode.fuzzing.context` gives the loop it belongs in
(the operating points and loops are the fuzzer's, so both check the same).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from slidingmode import BlockError, ParameterError, check_block, fuzzing, registry
from slidingmode.errors import TheoremConditionWarning
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from tests.contract.test_controller_contract import EXAMPLES, TE
from tests.plants.test_block_parameters import build


def package_ids(kind: str) -> list[str]:
    return [i for i in registry.ids(kind)
            if registry.get(kind, i).__module__.startswith("slidingmode.")]


def quiet(make: Callable[[], Any]) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TheoremConditionWarning)
        return make()


CONTROLLERS = [pytest.param(cid, ex.kwargs, id=f"{cid}[{ex.label}]" if ex.label else cid)
               for cid in package_ids("controller") for ex in EXAMPLES[cid]]


@pytest.mark.parametrize(("cid", "kwargs"), CONTROLLERS)
def test_every_controller_passes(cid: str, kwargs: dict[str, Any]) -> None:
    ctrl = quiet(lambda: registry.get("controller", cid)(Te=TE, **kwargs))
    report = check_block(ctrl, draws=40)
    assert report == {"block": type(ctrl).__qualname__, "cores": ["core"], "draws": 40,
                      "max_abs": report["max_abs"]}
    assert {"st", "u"} <= set(report["max_abs"]) and np.isfinite(report["max_abs"]["u"])


@pytest.mark.parametrize("pid", package_ids("plant"))
def test_every_plant_passes(pid: str) -> None:
    plant = build(registry.get("plant", pid))
    check_block(plant, draws=40, **fuzzing.context("plant", pid))


@pytest.mark.parametrize("eid", package_ids("estimator"))
@pytest.mark.parametrize("order", [1, 2])
def test_every_estimator_passes(eid: str, order: int) -> None:
    cls = registry.get("estimator", eid)
    est = cls(**{**{n: v for n, v in build(cls).config.items()}, "order": order})
    check_block(est, draws=40)


@pytest.mark.parametrize("rid", package_ids("reference"))
def test_every_reference_passes(rid: str) -> None:
    check_block(build(registry.get("reference", rid)), draws=40)


@pytest.mark.parametrize("sid", package_ids("scheme"))
def test_every_scheme_passes(sid: str) -> None:
    loop = fuzzing.context("scheme", sid)  # the plant, controller and estimator it serves
    check_block(build(registry.get("scheme", sid)), draws=40, **loop)


def test_a_scheme_needs_its_loop_and_a_plant_its_dimension() -> None:
    with pytest.raises(ParameterError, match=r"check_block\(scheme\) needs plant= and "
                                             r"controller="):
        check_block(build(registry.get("scheme", "linear")))
    with pytest.raises(ParameterError, match=r"x has 3 values; the plant has 2 states"):
        check_block(PerturbedDoubleIntegrator(), x=(1.0, 2.0, 3.0))
    with pytest.raises(ParameterError, match=r"must be a Plant, Controller"):
        check_block(object())


def test_hidden_memory_outside_the_state_is_caught(tmp_path) -> None:
    from tests.blocks.user_module import HIDDEN_MEMORY, user_module

    mod = user_module(tmp_path, HIDDEN_MEMORY)
    with pytest.raises(BlockError, match=r"Counting.core is not deterministic"):
        check_block(mod.Counting(Te=TE), draws=3)


def test_a_reset_that_forgets_the_initial_state_is_caught(tmp_path) -> None:
    from tests.blocks.user_module import user_module

    mod = user_module(tmp_path, """
@compiled
def integrate(t, s, p, st, info, u):
    st[0] += s[0]
    u[0] = -st[0]


class Forgetful(Controller):
    core = staticmethod(integrate)

    def initial_state(self):
        return (1.0,)

    def reset(self):
        self.state[:] = 0.0
""")
    with pytest.raises(BlockError, match=r"Forgetful.core: reset\(\) does not restore"):
        check_block(mod.Forgetful(Te=TE), draws=3)


def test_a_write_to_an_input_is_refused(tmp_path) -> None:
    from tests.blocks.user_module import user_module

    mod = user_module(tmp_path, """
@compiled
def clamp(t, s, p, st, info, u):
    s[0] = min(s[0], 1.0)
    u[0] = -s[0]


class Clamping(Controller):
    core = staticmethod(clamp)
""")
    with pytest.raises(BlockError, match=r"Clamping.core writes s\[0\], an input"):
        check_block(mod.Clamping(Te=TE), draws=3)

"""The registry: ids, "module:Class" user blocks, entry points, registering again."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import warnings

import pytest

from slidingmode import registry
from slidingmode.cli import main
from slidingmode.config import build, parse_config
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.errors import ConfigError, UnknownBlockError
from slidingmode.plants.base import Plant
from tests.user_blocks import Duffing, SaturatedPD

RUN = {"Te": 0.01, "dt": 0.001, "t_final": 0.5, "x0": [1.0, 0.0],
       "plant": {"id": "tests.user_blocks:Duffing", "beta": 0.5},
       "controller": {"id": "tests.user_blocks:SaturatedPD", "kp": 3.0}}


@pytest.fixture
def isolated(monkeypatch):
    """A copy of the registry's tables, and entry points not yet read: restored after."""
    monkeypatch.setattr(registry, "_REGISTRY", {k: dict(v) for k, v in
                                                registry._REGISTRY.items()})
    monkeypatch.setattr(registry, "_BROKEN", {})
    monkeypatch.setattr(registry, "_entry_points_loaded", False)


def test_a_module_class_id_names_a_user_block() -> None:
    assert registry.get("plant", "tests.user_blocks:Duffing") is Duffing
    assert registry.get("controller", "tests.user_blocks:SaturatedPD") is SaturatedPD
    # the package's own classes can be named so too
    assert registry.get("controller", "slidingmode.controllers.switching_gain:Twisting") \
        is Twisting
    run = build(parse_config(RUN))
    assert isinstance(run.plant, Duffing) and run.plant.config["beta"] == 0.5
    assert run.controller.config == {"Te": 0.01, "kp": 3.0, "kd": 2.0, "U": 10.0}


@pytest.mark.parametrize(("kind", "id_", "match"), [
    ("plant", "nosuch_pkg.plants:Duffing",
     r"^plant id 'nosuch_pkg.plants:Duffing': cannot import module 'nosuch_pkg.plants' "
     r"\(No module named 'nosuch_pkg'\)"),
    ("plant", "tests.user_blocks:Nope",
     r"^plant id 'tests.user_blocks:Nope': module 'tests.user_blocks' has no 'Nope'"),
    ("controller", "tests.user_blocks:Duffing",
     r"^controller id 'tests.user_blocks:Duffing': Duffing is a plant, not a controller \(a "
     r"controller subclasses slidingmode.controllers.base.Controller\)"),
    ("plant", "tests.user_blocks:duffing_rhs", r": duffing_rhs is a CPUDispatcher, not a plant"),
    ("plant", "slidingmode.block:Block", r": Block is a class, not a plant"),
    ("plant", ":Duffing", r"must be 'package.module:ClassName'"),
])
def test_a_wrong_module_class_id_says_what_is_wrong(kind, id_, match) -> None:
    with pytest.raises(UnknownBlockError, match=match):
        registry.get(kind, id_)


def test_a_run_file_naming_a_missing_module_names_the_field_once() -> None:
    bad = RUN | {"plant": {"id": "nosuch_pkg.plants:Duffing"}}
    with pytest.raises(ConfigError) as info:
        build(parse_config(bad))
    assert str(info.value).startswith(
        "plant.id='nosuch_pkg.plants:Duffing': cannot import module 'nosuch_pkg.plants'")
    assert str(info.value).count("nosuch_pkg.plants:Duffing") == 1


def test_an_unknown_id_lists_the_known_ones_and_the_module_form() -> None:
    with pytest.raises(UnknownBlockError,
                       match=r"unknown plant 'duffing'; known plants: .*pendulum.* \(or "
                             r"'package.module:ClassName'\)"):
        registry.get("plant", "duffing")


NOTEBOOK_CELL = textwrap.dedent("""
    from slidingmode.plants.double_integrators import perturbed_double_integrator_rhs
    from slidingmode.plants.base import Plant
    from slidingmode.registry import register

    @register("plant", "cell-plant")
    class CellPlant(Plant):
        '''A plant typed in a notebook cell.'''
        state_names = ("z1", "z2")
        rhs_core = staticmethod(perturbed_double_integrator_rhs)
""")


def test_running_a_notebook_cell_again_replaces_its_block(isolated) -> None:
    first: dict = {"__name__": "__main__"}
    exec(NOTEBOOK_CELL, first)
    again: dict = {"__name__": "__main__"}
    exec(NOTEBOOK_CELL, again)  # the same class, defined anew: no "registered twice"
    assert first["CellPlant"] is not again["CellPlant"]
    assert registry.get("plant", "cell-plant") is again["CellPlant"]


def test_another_class_under_a_registered_id_is_refused_naming_both(isolated) -> None:
    class Other(Plant):
        state_names = ("z1", "z2")
        rhs_core = Duffing.rhs_core

    with pytest.raises(ValueError, match=r"plant id 'pendulum' is registered to "
                       r"slidingmode.plants.pendulum:Pendulum; cannot register "
                       r"tests.test_registry:test_another_class.*<locals>.Other under it"):
        registry.register("plant", "pendulum")(Other)
    assert registry.get("plant", "pendulum").__name__ == "Pendulum"


def test_the_id_of_a_class_in_a_sidecar() -> None:
    assert registry.id_of("controller", Twisting) == "twisting"
    assert registry.id_of("plant", Duffing) == "tests.user_blocks:Duffing"

    class MyTwisting(Twisting):  # inherits the attribute id "twisting", is not that block
        pass

    assert registry.id_of("controller", MyTwisting).endswith("<locals>.MyTwisting")


TINY = textwrap.dedent('''
    """A tiny installed distribution that provides blocks through entry points."""
    from slidingmode.compiled import compiled
    from slidingmode.params import Param
    from slidingmode.plants.base import Plant


    @compiled
    def tiny_rhs(t, x, w, p, dx):
        dx[0] = p[0] * w[0]


    class TinyIntegrator(Plant):
        """x' = b u."""
        state_names = ("x",)
        rhs_core = staticmethod(tiny_rhs)
        b = Param("input gain", default=1.0)


    def not_a_block():
        return None
''')


@pytest.fixture
def installed(tmp_path, monkeypatch, isolated):
    """``tinyblocks`` 0.1 as pip installs it: the package and its ``.dist-info``."""
    (tmp_path / "tinyblocks").mkdir()
    (tmp_path / "tinyblocks" / "__init__.py").write_text(TINY)
    info = tmp_path / "tinyblocks-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: tinyblocks\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[slidingmode.blocks]\ntiny-integrator = tinyblocks:TinyIntegrator\n"
        "not-a-block = tinyblocks:not_a_block\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    sys.modules.pop("tinyblocks", None)


def test_entry_points_provide_blocks_loaded_at_the_first_lookup_they_answer(installed) -> None:
    registry.get("plant", "pendulum")  # a registered id does not read the entry points
    assert "tinyblocks" not in sys.modules
    with pytest.warns(UserWarning, match=r"entry point not-a-block = 'tinyblocks:not_a_block' "
                      r"of tinyblocks is not a block class"):
        cls = registry.get("plant", "tiny-integrator")
    assert cls.__module__ == "tinyblocks" and cls.id == "tiny-integrator"
    assert "tiny-integrator" in registry.ids("plant")
    with pytest.raises(UnknownBlockError, match=r"unknown plant 'not-a-block'; entry point "
                       r"not-a-block .* is not a block class"):
        registry.get("plant", "not-a-block")
    run = build(parse_config(RUN | {"plant": {"id": "tiny-integrator", "b": 2.0},
                                    "controller": {"id": "first-order", "K": 1.0},
                                    "x0": [1.0]}))
    assert run.plant.config == {"b": 2.0} and type(run.plant) is cls


def test_list_shows_the_blocks_of_entry_points(installed, capsys) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the broken entry point, tested above
        assert main(["list", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {"kind": "plant", "id": "tiny-integrator", "summary": "x' = b u."} in rows


def test_a_fresh_process_finds_the_installed_block_by_its_entry_point(installed) -> None:
    run = installed / "run.toml"
    run.write_text('Te = 0.01\ndt = 0.01\nt_final = 0.1\nx0 = [1.0]\n'
                   '[plant]\nid = "tiny-integrator"\n[controller]\nid = "first-order"\n'
                   'K = 1.0\n')
    env = os.environ | {"PYTHONPATH": str(installed)}
    proc = subprocess.run([sys.executable, "-m", "slidingmode", "simulate", str(run), "--out",
                           str(installed / "out"), "--json", "--quiet"],
                          capture_output=True, text=True, timeout=300, env=env)
    assert proc.returncode == 0, proc.stderr
    sidecar = json.loads((installed / "out" / "trajectory.json").read_text())
    assert sidecar["config"]["plant"] == {"id": "tinyblocks:TinyIntegrator", "b": 1.0}
    assert set(sidecar["code"]) == {"tinyblocks"}

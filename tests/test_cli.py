"""The command line: outputs, exit codes and clear errors without tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
from importlib.resources import files

import numpy as np
import pandas as pd
import pytest

from slidingmode import __version__
from slidingmode.cli import main
from slidingmode.sim.result import load

EXAMPLE = files("slidingmode") / "examples" / "first_order_example.toml"

RUN = """
Te = 0.01
dt = 0.001
t_final = 3.0
x0 = [10.0, 10.0]
[plant]
id = "perturbed-double-integrator"
[controller]
id = "twisting"
K_m = {K_m}
gamma = 5.0
"""


def test_version(capsys) -> None:
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"slidingmode {__version__}"


def test_list_names_every_kind_of_block(capsys) -> None:
    assert main(["list", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    ids = {(r["kind"], r["id"]) for r in rows}
    assert {("controller", "twisting"), ("controller", "first-order"),
            ("plant", "perturbed-double-integrator")} <= ids
    assert main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(rows) and any(line.startswith("controller") for line in lines)


def test_simulate_writes_trajectory_metrics_and_figure(tmp_path, capsys) -> None:
    run = tmp_path / "run.toml"
    run.write_text(RUN.format(K_m=15.0))
    assert main(["simulate", str(run), "--out", str(tmp_path / "o"), "--json", "--quiet"]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["signals"]["s.sigma"]["max_abs"] < 0.05
    # the printed metrics are those of the written trajectory over the last 10 % of the run
    df, _ = load(tmp_path / "o" / "trajectory.parquet")
    assert metrics["window"] == pytest.approx([2.7, 2.99])
    window = df[(df["t"] >= 2.7 - 1e-12) & (df["t"] <= 2.99 + 1e-12)]
    assert metrics["samples"] == len(window) == 30
    for col in ("s.sigma", "x.z2", "u.u"):
        values = window[col].to_numpy()
        assert metrics["signals"][col]["max_abs"] == np.abs(values).max()
        assert metrics["signals"][col]["rms"] == pytest.approx(np.sqrt(np.mean(values**2)),
                                                               rel=1e-14)
    assert json.loads((tmp_path / "o" / "metrics.json").read_text()) == metrics
    written = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert written == ["figure.png", "metrics.json", "trajectory.json", "trajectory.parquet"]
    assert (tmp_path / "o" / "figure.png").read_bytes()[:4] == b"\x89PNG"


def test_simulate_the_packaged_example(tmp_path) -> None:
    assert main(["simulate", str(EXAMPLE), "--out", str(tmp_path), "--format", "csv"]) == 0
    assert (tmp_path / "trajectory.csv").exists()


@pytest.mark.parametrize(("text", "match"), [
    (RUN.format(K_m=-15.0), "K_m=-15.0 must be > 0"),
    (RUN.format(K_m=15.0).replace("dt = 0.001", "dt = 0.003"), "must be a whole multiple of dt"),
    (RUN.format(K_m=15.0).replace('"twisting"', '"twistng"'), "unknown controller 'twistng'"),
    ("Te = [oops", "malformed TOML"),
    (RUN.format(K_m=15.0).replace('"twisting"', '"nosuch_pkg.laws:Law"'),
     "controller.id='nosuch_pkg.laws:Law': cannot import module 'nosuch_pkg.laws' (No module "
     "named 'nosuch_pkg')"),
    (RUN.format(K_m=15.0).replace('"twisting"', '"tests.user_blocks:Duffing"'),
     "controller.id='tests.user_blocks:Duffing': Duffing is a plant, not a controller"),
])
def test_bad_input_exits_2_with_a_message_and_no_traceback(tmp_path, text, match) -> None:
    run = tmp_path / "run.toml"
    run.write_text(text)
    proc = subprocess.run([sys.executable, "-m", "slidingmode", "simulate", str(run), "--out",
                           str(tmp_path / "o")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert match in " ".join(proc.stderr.split())  # as one line, however the console wraps
    assert "Traceback" not in proc.stderr + proc.stdout


def test_unknown_command_and_option_exit_2(capsys) -> None:
    assert main(["nope"]) == 2
    assert main(["list", "--nope"]) == 2


def test_a_command_exit_code_is_passed_through() -> None:
    import typer

    from slidingmode import cli

    @cli.app.command("_exit3", hidden=True)
    def _exit3() -> None:
        raise typer.Exit(code=3)

    try:
        assert main(["_exit3"]) == 3
    finally:
        cli.app.registered_commands.pop()


def test_the_progress_bar_appears_only_after_its_delay_and_not_when_quiet() -> None:
    from slidingmode.commands.simulate import DelayedProgress

    late = DelayedProgress("run", delay=3600.0)
    late(1, 10)
    assert late._bar is None  # a short run never shows a bar
    quiet = DelayedProgress("run", delay=0.0, enabled=False)
    quiet(1, 10)
    assert quiet._bar is None
    shown = DelayedProgress("run", delay=0.0)
    shown(1, 10)
    try:
        assert shown._bar is not None
        assert shown._bar.tasks[0].completed == 1 and shown._bar.tasks[0].total == 10
    finally:
        shown.close()


USER_RUN = """
Te = 0.01
dt = 0.001
t_final = 0.5
x0 = [1.0, 0.0]
[plant]
id = "tests.user_blocks:Duffing"
[controller]
id = "tests.user_blocks:SaturatedPD"
kp = 5.0
[bounds]
b_m = 1.0
"""


def test_list_params_shows_a_blocks_declarations_and_signals(capsys) -> None:
    assert main(["list", "--params", "twisting-like", "--json"]) == 0
    blocks = json.loads(capsys.readouterr().out)
    assert [b["kind"] for b in blocks] == ["controller", "estimator"]
    twlc = blocks[0]["parameters"]
    assert twlc["controller.K_m"]["required"] and twlc["controller.K_m"]["constraint"] == "> 0"
    assert "(3.1)" in twlc["controller.K_m"]["meaning"]
    assert blocks[0]["signals"]["info_names"][0]["name"] == "K"
    assert main(["list", "--params", "perturbed-double-integrator"]) == 0
    out = capsys.readouterr().out
    assert "[plant] id = 'perturbed-double-integrator'" in out and "plant.omega" in out
    assert "z1 (sliding variable sigma of (5.1))" in out
    assert main(["list", "--params", "tests.user_blocks:Duffing", "--json"]) == 0
    assert "plant.beta" in json.loads(capsys.readouterr().out)[0]["parameters"]


def test_list_params_of_an_unknown_id_is_one_line_exit_2(capsys) -> None:
    assert main(["list", "--params", "nope"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --params='nope' names no block; plants: ")
    assert err.count("\n") == 1


def test_a_run_file_finds_its_modules_beside_it(tmp_path, monkeypatch, capsys) -> None:
    folder = tmp_path / "rig"
    folder.mkdir()
    (folder / "rig_blocks.py").write_text("from tests.user_blocks import Duffing as RigPlant\n")
    (folder / "run.toml").write_text(USER_RUN.replace("tests.user_blocks:Duffing",
                                                      "rig_blocks:RigPlant"))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [p for p in sys.path if p not in ("", str(tmp_path))])
    assert main(["check", str(folder / "run.toml"), "--json"]) == 0
    assert str(folder.resolve()) == sys.path[0]


def test_check_and_sweep_name_user_blocks(tmp_path, capsys) -> None:
    (tmp_path / "run.toml").write_text(USER_RUN)
    assert main(["check", str(tmp_path / "run.toml"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["conditions"] == [] and report["Te"] == 0.01  # the law states none
    assert report["controller"] == "tests.user_blocks:SaturatedPD"
    (tmp_path / "sweep.toml").write_text('base = "run.toml"\n[grid]\n'
                                         '"controller.kp" = [2.0, 5.0]\n')
    assert main(["sweep", str(tmp_path / "sweep.toml"), "--quiet", "--json"]) == 0
    df = pd.read_parquet(tmp_path / "sweep.parquet")
    assert list(df["controller.kp"]) == [2.0, 5.0] and (df["status"] == "ok").all()

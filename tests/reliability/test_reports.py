"""Honest reports: convergence, theorem conditions, warnings, help text, reproduce's verdict."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from slidingmode.cli import main
from slidingmode.commands.simulate import convergence_line
from slidingmode.experiments.base import Outcome, Row
from slidingmode.experiments.verdict import SECTION, deviations, explanation, verdict
from tests.test_cli import RUN

DOCS = Path(__file__).parents[2] / "docs" / "reproduction.md"


def test_a_run_that_never_left_its_band_is_not_said_to_converge() -> None:
    conv = {"signal": "s.sigma", "band": 301.0, "time": 0.0}
    line = convergence_line(conv, default_band=True)
    assert "converges" not in line and "no convergence to report" in line
    assert "starts within |.| <= 301" in convergence_line(conv, default_band=False)
    never = convergence_line(conv | {"time": float("inf")}, default_band=False)
    assert never.startswith("s.sigma does not converge")
    assert convergence_line(conv | {"time": 2.58}, True) == ("s.sigma converges to |.| <= 301 "
                                                             "at t = 2.580 s")


def test_simulate_of_a_run_that_does_not_converge_says_so(tmp_path, capsys) -> None:
    run = tmp_path / "run.toml"
    # a gain far below the perturbation: sigma grows for the whole run
    run.write_text(RUN.format(K_m=1.0).replace("gamma = 5.0", "gamma = 1.5")
                   .replace('"perturbed-double-integrator"', '"perturbed-double-integrator"\n'
                                                             "A = 50.0"))
    assert main(["simulate", str(run), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "converges" not in out and "no convergence to report" in out


def test_unmet_conditions_of_the_bounds_table_are_short_warning_lines(tmp_path, capsys) -> None:
    run = tmp_path / "run.toml"
    run.write_text(RUN.format(K_m=1.0) + "[bounds]\na_M = 5.0\nb_m = 1.0\nb_M = 1.0\n")
    assert main(["simulate", str(run), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert err[0] == ("warning: K_m > a_M/b_m: 1 > 5 -- NOT met, Theorem 3.3: convergence is not "
                      "guaranteed")
    assert len(err) == 3 and all(e.startswith("warning: ") and "NOT met" in e for e in err)
    run.write_text(RUN.format(K_m=15.0) + "[bounds]\nC = 5.0\n")
    assert main(["simulate", str(run), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    assert capsys.readouterr().err.splitlines() == [
        "warning: [bounds]: the controller's conditions cannot be checked: bounds a_M, b_m, "
        "b_M are needed for this check"]


def test_python_warnings_are_one_line_once_and_numpy_warnings_none(capsys, monkeypatch) -> None:
    import typer

    from slidingmode import cli

    @cli.app.command("_warns", hidden=True)
    def _warns() -> None:
        for _ in range(3):
            warnings.warn("first line\nsecond line", UserWarning, stacklevel=1)
        np.float64(1e308) * 10.0  # overflow: a RuntimeWarning outside the CLI
        np.log(np.zeros(1))
        raise typer.Exit(0)

    try:
        assert main(["_warns"]) == 0
    finally:
        cli.app.registered_commands.pop()
    assert capsys.readouterr().err == "warning: first line\n"


def test_check_help_shows_the_bounds_table_and_no_bool(capsys) -> None:
    assert main(["check", "--help"]) == 0
    text = capsys.readouterr().out
    assert "from the [bounds] table of" in " ".join(text.split())
    for command in ("simulate", "sweep", "reproduce", "cache", "list", "bench", "check"):
        assert main([command, "--help"]) == 0
        assert "<bool>" not in capsys.readouterr().out, command


def _bold_titles(text: str) -> set[str]:
    section = text.split(f"## {SECTION}")[1].split("\n## ")[0]
    return {" ".join(t.split()) for t in re.findall(r"^\*\*(.+?)\*\*", section, re.M | re.S)}


def test_every_explained_deviation_names_a_paragraph_of_the_reproduction_page() -> None:
    titles = _bold_titles(DOCS.read_text())
    for entry in deviations()["explained"]:
        assert entry["place"] in titles, entry["place"]


def _documented_off_rows(text: str):
    """(experiment, Row) of every "OFF" row of the page's complete table, Chapters 1-8."""
    for block in text.split("\n### ")[1:]:
        experiment = block.split(":")[0]
        if int(experiment.split("_")[1]) > 8:
            continue
        for line in block.splitlines():
            cells = [c.strip() for c in line.strip("|").split("|")]
            if len(cells) == 7 and cells[6] == "OFF":
                where = dict(w.split("=") for w in cells[2].split(", ") if w)
                yield experiment, Row(cells[0], cells[1], cells[3], float(cells[4]),
                                      {k: float(v) for k, v in where.items()})


def test_every_value_off_in_the_documented_table_is_explained() -> None:
    rows = list(_documented_off_rows(DOCS.read_text()))
    assert len(rows) == 22
    assert [r for r in rows if explanation(*r) is None] == []


def _outcome(id_: str, rows: list[Row]) -> Outcome:
    return Outcome(id_, id_, rows, [], [], [], 0.0)


def test_the_verdict_counts_explains_and_flags_what_is_not_explained() -> None:
    judged = verdict([_outcome("table_5_1", [
        Row("TWC", "mean_abs_z1", 0.0059, 0.003087),       # off, explained
        Row("2SMOFC", "mean_abs_z1", 0.0035, 0.003003),    # within
        Row("TWLC", "mean_abs_u", 34.26, 100.0),           # off, not explained
        Row("TWLC", "convergence_time", "<10s", 4.86),     # within the inequality
        Row("TWLC", "figure_only", None, 1.0)])])           # not compared
    lines = judged.lines()
    assert lines[0] == ("verdict, Chapters 1-8: 2 of 4 values within 1.5x of the thesis; of the "
                        "other 2, 1 is explained in docs/reproduction.md, \"Values off by more "
                        "than 1.5x, Chapters 1-8\", and 1 is not:")
    assert '  "Tables 5.1-5.2, TWC mean|z1| (0.52-0.64x at Te = 0.01-0.04 s)."' in lines
    assert lines[-2:] == ["  NOT explained in docs/reproduction.md (1):",
                          "    table_5_1 TWLC mean_abs_u: 2.92x the thesis"]


def test_the_verdict_on_chapters_9_and_10_is_which_rankings_hold() -> None:
    judged = verdict([_outcome("table_9_5", [
        Row("adaptive_2SMOFC", "mean_abs_error", 0.0024, 0.0026, {"set_up": "bench-like"}),
        Row("adaptive_TWLC", "mean_abs_error", 0.0015, 0.0034, {"set_up": "bench-like"}),
        Row("adaptive_2SMOFC", "mean_abs_error", 0.0024, 0.0004, {"set_up": "ideal"}),
        Row("adaptive_TWLC", "mean_abs_error", 0.0015, 0.0002, {"set_up": "ideal"}),
        Row("adaptive_TWLC", "mean_K_m", 3137.0, 1244.0, {"set_up": "ideal"})]),
        _outcome("table_10_4", [Row("integral_TWLC", "elevation_convergence_time", "<25s", 1.99),
                                Row("STWC", "elevation_convergence_time", ">32s", 8.27)])])
    assert judged.compared == 0
    assert judged.lines() == [
        "verdict, Chapters 9-10 (simulated bench experiments: the thesis's rankings, not its "
        "measured values): 2 of 3 hold",
        "  table_9_5 (set_up=bench-like): adaptive_TWLC first on mean_abs_error: does not hold "
        "(ours first: adaptive_2SMOFC)",
        "  table_9_5 (set_up=ideal): adaptive_TWLC first on mean_abs_error: holds",
        "  table_10_4: integral_TWLC first on elevation_convergence_time: holds"]


@pytest.mark.slow
def test_reproduce_ends_with_the_verdict(tmp_path, capsys) -> None:
    assert main(["reproduce", "table_7_2", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out.splitlines()
    verdict_line = next(i for i, line in enumerate(out) if line.startswith("verdict,"))
    assert out[verdict_line - 1].startswith("--quick: shortened runs;")
    assert re.match(r"verdict, Chapters 1-8: \d+ of 12 values within 1.5x", out[verdict_line])
    summary = (tmp_path / "summary.md").read_text()
    assert "```\n--quick: shortened runs;" in summary and out[verdict_line] in summary

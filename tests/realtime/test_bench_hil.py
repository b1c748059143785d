"""slidingmode bench-hil: its run file is Section 5.1's, its report has the numbers it names."""

from __future__ import annotations

import json
import tomllib

import pytest

from slidingmode.cli import main
from slidingmode.config import parse_config
from slidingmode.realtime.bench import format_rows, run_file


def test_the_run_file_is_table_5_1s_twlc_at_the_sampling_period() -> None:
    for Te, dt in ((0.01, 1e-3), (0.001, 1e-3), (0.0005, 0.0005), (0.0015, 0.0015)):
        cfg = parse_config(tomllib.loads(run_file(Te, 20.0)))
        assert (cfg.Te, cfg.dt, cfg.t_final, cfg.x0) == (Te, dt, 20.0, [10.0, 10.0])
        assert cfg.controller.id == "twisting-like"
        assert cfg.controller.params == {"K_m": 15.0, "gamma": 5.0, "a_M": 5.0, "b_m": 1.0}


def test_a_short_bench_reports_timing_and_accuracy(tmp_path, capsys) -> None:
    assert main(["bench-hil", "--te", "0.01", "--duration", "0.8", "--window", "0.5",
                 "--json", "--out", str(tmp_path)]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert row["Te"] == 0.01 and row["samples"] == 80 and row["plant"]["commands"] == 80
    assert row["window"] == pytest.approx([0.3, 0.8])
    assert set(row["jitter_us"]) == {"p50", "p99", "max"}
    assert row["mean_abs_z1"]["simulate"] > 0.0
    assert (tmp_path / "bench_hil.json").exists() and (tmp_path / "timing_Te_0.01.png").exists()
    assert "| 10 ms | 80 |" in format_rows([row])


@pytest.mark.parametrize(("args", "message"), [
    (["--window", "20"], "--window=20.0 must be < --duration=20.0"),
    (["--te", "0"], "--te=0.0 must be > 0"),
    (["--spin", "-1"], "--spin=-1.0 must be >= 0"),
])
def test_bad_options_exit_2(args, message, capsys) -> None:
    assert main(["bench-hil", *args]) == 2
    assert message in capsys.readouterr().err

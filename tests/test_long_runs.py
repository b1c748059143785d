"""Long runs end to end: metrics and figures read block by block, the CLI streams."""

from __future__ import annotations

import json
import math

import matplotlib.collections as mcoll
import numpy as np
import pytest
from typer.testing import CliRunner

from slidingmode import Noise, metrics, plotting, simulate
from slidingmode.cli import app
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.envelope import envelope
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator
from slidingmode.sim import recording
from slidingmode.sim.result import StreamedResult
from tests.test_sweep import BASE


def run(**kw):
    return simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15.0, gamma=5.0),
                    Te=0.01, dt=1e-3, t_final=300.0, x0=[10.0, 10.0],
                    noise=Noise("uniform", 1e-4), seed=2, **kw)


@pytest.fixture(scope="module")
def pair():
    """The same 30 000-sample run in memory and streamed in row groups of 4096 rows."""
    memory = run()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(recording, "ROW_GROUP_BYTES", 4096 * 17 * 8)
        mp.setattr("slidingmode.sim.engine.CHUNK_SAMPLES", 4096)
        streamed = run(memory_budget=1)
    assert isinstance(streamed, StreamedResult) and len(list(streamed.chunks(["t"]))) > 5
    return memory, streamed


def test_block_statistics_are_numpy_s_for_one_block_and_agree_for_many() -> None:
    x = np.random.default_rng(0).standard_normal(10_001) * 3.0 + 1.0
    whole = metrics.signal_stats(x)
    assert whole == {"mean_abs": float(np.mean(np.abs(x))), "std": float(np.std(x)),
                     "rms": float(np.sqrt(np.mean(x * x))), "max_abs": float(np.max(np.abs(x)))}
    blocks = metrics.SignalStats()
    for part in np.array_split(x, 7):
        blocks.add(part)
    assert blocks.result() == pytest.approx(whole, rel=1e-13)
    assert blocks.result()["max_abs"] == whole["max_abs"]
    assert blocks.variation == pytest.approx(metrics.total_variation(x), rel=1e-13)
    tracker = metrics.ConvergenceTracker(2.0)
    t = np.arange(x.size) * 0.1
    for tp, xp in zip(np.array_split(t, 7), np.array_split(x, 7), strict=True):
        tracker.add(tp, xp)
    assert tracker.result() == metrics.convergence_time(t, x, 2.0)


def test_convergence_across_blocks_when_the_last_exit_ends_a_block() -> None:
    tracker = metrics.ConvergenceTracker(0.5)
    tracker.add(np.array([0.0, 1.0]), np.array([0.0, 3.0]))  # outside at the block's end
    assert tracker.result() == math.inf
    tracker.add(np.array([2.0, 3.0]), np.array([0.1, 0.1]))
    assert tracker.result() == 2.0


def test_a_streamed_run_is_summarized_as_in_memory(pair) -> None:
    memory, streamed = pair
    a, b = metrics.summarize(memory), metrics.summarize(streamed)
    assert a["window"] == b["window"] and a["samples"] == b["samples"] == 3000
    assert a["convergence"] == b["convergence"]
    for name, stats in a["signals"].items():
        assert b["signals"][name] == pytest.approx(stats, rel=1e-12), name
        assert b["signals"][name]["max_abs"] == stats["max_abs"]
    assert b["chattering_total_variation_u"] == pytest.approx(
        a["chattering_total_variation_u"], rel=1e-12)
    with pytest.raises(ValueError, match=r"holds no sample \(t spans \[0, 299.99\]\)"):
        metrics.summarize(streamed, (400.0, 500.0))


def test_the_envelope_holds_each_bin_s_min_and_max(pair) -> None:
    memory, streamed = pair
    env = envelope(memory, ["s.sigma", "u.u"], bins=1000)  # 30 samples per bin
    sigma = memory.s[:, 0].reshape(1000, 30)
    np.testing.assert_array_equal(env.lo["s.sigma"], sigma.min(axis=1))
    np.testing.assert_array_equal(env.hi["s.sigma"], sigma.max(axis=1))
    np.testing.assert_array_equal(env.t, memory.t[::30])
    assert env.first["s.sigma"] == memory.s[0, 0]
    # blocks of 4096 rows cut bins in the middle: the same envelope
    again = envelope(streamed, ["s.sigma", "u.u"], bins=1000)
    for c in ("s.sigma", "u.u"):
        np.testing.assert_array_equal(again.lo[c], env.lo[c])
        np.testing.assert_array_equal(again.hi[c], env.hi[c])
    np.testing.assert_array_equal(again.t, env.t)
    odd = envelope(memory, ["s.sigma"], bins=7)  # 4286 per bin, the last one shorter
    assert odd.t.size == 7 and odd.hi["s.sigma"][-1] == memory.s[-(30_000 - 6 * 4286):, 0].max()


def test_a_long_run_is_drawn_from_its_envelope(pair, tmp_path) -> None:
    memory, streamed = pair
    assert memory.n_rows > plotting.FULL_ROWS
    for res in (memory, streamed):
        fig = plotting.run_figure(res, title="long")
        lines = [ln for ax in fig.axes for ln in ax.get_lines()]
        assert all(len(ln.get_xdata()) <= 1 for ln in lines)  # only the start marker
        bands = [c for ax in fig.axes[:3] for c in ax.collections
                 if isinstance(c, mcoll.PolyCollection)]
        assert len(bands) == 2 + 1 + 2  # sigma, sigma_dot; u; z1, z2
    plotting.save_figure(fig, tmp_path / "figure.png")
    assert (tmp_path / "figure.png").stat().st_size > 10_000


def test_a_short_run_is_still_drawn_sample_by_sample() -> None:
    short = simulate(PerturbedDoubleIntegrator(), Twisting(Te=0.01, K_m=15.0, gamma=5.0),
                     Te=0.01, dt=1e-3, t_final=5.0, x0=[10.0, 10.0])
    fig = plotting.run_figure(short)
    assert max(len(ln.get_xdata()) for ax in fig.axes for ln in ax.get_lines()) == 500




def test_the_cli_streams_a_run_above_its_budget_and_writes_every_file(tmp_path,
                                                                       monkeypatch) -> None:
    path = tmp_path / "long.toml"
    path.write_text(BASE.replace("t_final = 1.0", "t_final = 400.0"))  # 40 000 samples
    outputs = {}
    for name, budget in (("memory", "1GB"), ("streamed", "1MB")):
        monkeypatch.setenv(recording.BUDGET_ENV, budget)
        out = tmp_path / name
        result = CliRunner().invoke(app, ["simulate", str(path), "--out", str(out), "--quiet"])
        assert result.exit_code == 0, result.output
        assert {"trajectory.parquet", "trajectory.json", "metrics.json",
                "figure.png"} <= {p.name for p in out.iterdir()}
        outputs[name] = out
    import pandas as pd

    a, b = (pd.read_parquet(outputs[n] / "trajectory.parquet") for n in ("memory", "streamed"))
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    ma, mb = (json.loads((outputs[n] / "metrics.json").read_text())
              for n in ("memory", "streamed"))
    assert ma["samples"] == mb["samples"] and ma["convergence"] == mb["convergence"]


def test_the_soak_measures_each_series_in_a_new_process(tmp_path) -> None:
    from slidingmode.cli import main

    out = tmp_path / "soak"
    assert main(["soak", "--steps", "1e4", "--out", str(out)]) == 0
    report = json.loads((out / "soak.json").read_text())
    points = {p["series"]: p for p in report["points"]}
    assert points["every 1000th sample"]["rows"] == 1 and not points[
        "every 1000th sample"]["streamed"]
    assert points["every sample, streamed"]["rows"] == 1000
    assert points["every sample, streamed"]["streamed"]
    assert all(0 < p["import_peak_mb"] <= p["peak_mb"] for p in report["points"])
    assert (out / "soak.png").stat().st_size > 10_000 and not (out / "spool").exists()
    assert main(["soak", "--steps", "lots", "--out", str(out)]) == 2

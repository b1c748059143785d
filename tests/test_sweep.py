"""Sweeps: expansion, point -> run, atomic resumable chunks, a Dask cluster bit for bit."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from slidingmode.cli import main
from slidingmode.config import build, parse_config
from slidingmode.errors import ConfigError, ParameterError
from slidingmode.sweep import chunk_dir, load_sweep, read_sweep, run_sweep

BASE = """\
Te = 0.01
dt = 0.001
t_final = 1.0
x0 = [10.0, 10.0]
[plant]
id = "perturbed-double-integrator"
[controller]
id = "twisting"
K_m = 15.0
gamma = 5.0
[noise]
kind = "uniform"
amplitude = 1e-4
"""

SWEEP = """\
base = "run.toml"
chunk_size = 4
[grid]
"controller.K_m" = [10.0, 20.0]
"x0" = [[10.0, 10.0], [-3.0, 1.0]]
[random]
samples = 3
seed = 1
[random.parameters]
"seed" = { integers = [0, 1000] }
"plant.A" = { uniform = [2.0, 6.0] }
[metrics]
band = 0.05
"""


def write_sweep(folder, text=SWEEP):
    (folder / "run.toml").write_text(BASE)
    path = folder / "sweep.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("sweep")


@pytest.fixture(scope="module")
def local(folder):
    sweep = load_sweep(write_sweep(folder))
    report = run_sweep(sweep, folder / "local.parquet")
    return sweep, report, *read_sweep(folder / "local.parquet")


def test_grid_times_random_points_in_file_order(local) -> None:
    sweep, report, table, _ = local
    assert len(sweep.points) == 2 * 2 * 3 and report.chunks == 3 and report.computed == 3
    assert list(table["point"]) == list(range(12))
    # one column per swept key, named as simulate_batch names its parameter columns
    assert list(table.columns[:6]) == ["point", "chunk", "controller.K_m", "x0", "plant.A",
                                       "seed"]
    assert list(table["controller.K_m"]) == [10.0] * 6 + [20.0] * 6
    assert [list(v) for v in table["x0"][:6]] == [[10.0, 10.0]] * 3 + [[-3.0, 1.0]] * 3
    # the random sample is drawn once and repeated for every grid point
    assert list(table["seed"][:3]) == list(table["seed"][3:6])
    assert list(table["seed"]) == [p["seed"] for p in sweep.points]
    assert table["plant.A"].between(2.0, 6.0).all()
    assert "status" in table.columns and not any(c.startswith("param.") for c in table)


def test_metadata_holds_the_definition_and_version(local) -> None:
    from slidingmode import __version__

    sweep, _, _, meta = local
    assert meta["version"] == __version__
    assert meta["definition"]["grid"]["controller.K_m"] == [10.0, 20.0]
    assert meta["definition"]["base"]["plant"]["id"] == "perturbed-double-integrator"
    assert meta["digest"] == sweep.digest


def test_a_row_is_the_run_of_its_point(local) -> None:
    from slidingmode import simulate

    sweep, _, table, _ = local
    i = 7
    data = json.loads(json.dumps(sweep.definition["base"]))
    for key, value in sweep.points[i].items():
        node = data
        *tables, last = key.split(".")
        for name in tables:
            node = node[name]
        node[last] = value
    run = build(parse_config(data))
    res = simulate(run.plant, run.controller, Te=0.01, dt=0.001, t_final=1.0,
                   x0=run.config.x0, noise=run.noise, seed=run.config.seed)
    row = table.iloc[i]
    assert [row["x_final.z1"], row["x_final.z2"]] == res.x_final.tolist()


def test_a_finished_sweep_is_not_recomputed(local, folder) -> None:
    sweep = local[0]
    again = run_sweep(sweep, folder / "local.parquet")
    assert again.computed == 0 and again.reused == 3


def test_an_interrupted_sweep_resumes_and_gives_the_same_table(local, folder) -> None:
    sweep, _, table, _ = local
    out = folder / "resumed.parquet"
    calls = []

    def stop_after_two_chunks(done, total):
        calls.append(done)
        if len(calls) == 3:  # first call reports 0 done, then one per chunk
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(sweep, out, progress=stop_after_two_chunks)
    assert not out.exists()
    assert len(list(chunk_dir(out).glob("chunk-*.parquet"))) == 2
    report = run_sweep(sweep, out)
    assert report.computed == 1 and report.reused == 2
    assert read_sweep(out)[0].equals(table)
    assert not chunk_dir(out).exists()


def test_chunks_of_another_definition_are_refused(local, folder) -> None:
    sweep = local[0]
    out = folder / "other.parquet"
    chunk_dir(out).mkdir()
    (chunk_dir(out) / "sweep.json").write_text(json.dumps({"digest": "0123"}))
    with pytest.raises(ConfigError, match="another sweep definition"):
        run_sweep(sweep, out)
    assert run_sweep(sweep, out, restart=True).computed == 3


def test_a_dask_cluster_gives_the_local_table_bit_for_bit(local, folder) -> None:
    distributed = pytest.importorskip("distributed")
    sweep, _, table, _ = local
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        report = run_sweep(sweep, folder / "cluster.parquet", scheduler=cluster.scheduler_address)
    assert report.computed == 3
    clustered, meta = read_sweep(folder / "cluster.parquet")
    pd.testing.assert_frame_equal(clustered, table, check_exact=True)
    assert clustered.equals(table) and meta["digest"] == sweep.digest


@pytest.mark.parametrize(("text", "match"), [
    (SWEEP.replace('"controller.K_m"', '"controller.K_mm"'), "has no parameter 'K_mm'"),
    (SWEEP.replace("[10.0, 20.0]", "[10.0, -1.0]"), r"sweep point 6 .*K_m=-1.0 must be > 0"),
    (SWEEP.replace("chunk_size = 4", "chunk_size = 0"), "chunk_size=0"),
    ('base = "run.toml"\n', "needs a \\[grid\\] or a \\[random\\] table"),
    (SWEEP.replace("uniform = [2.0, 6.0]", "uniform = [6.0, 2.0]"), "must have high >= low"),
    (SWEEP.replace('base = "run.toml"', 'base = "missing.toml"'), "cannot read the base"),
    (SWEEP.replace("uniform = [2.0, 6.0]", "uniform = [2.0, 6.0], loguniform = [1.0, 2.0]"),
     "give exactly one of"),
    (SWEEP.replace("uniform = [2.0, 6.0]", "loguniform = [0.0, 6.0]"),
     r"loguniform=\[0.0, 6.0\] must have low > 0"),
    (SWEEP.replace("[10.0, 20.0]", "[]"), r"grid.controller.K_m is empty"),
])
def test_bad_sweeps_are_named(tmp_path, text, match) -> None:
    with pytest.raises((ConfigError, ParameterError), match=match):
        load_sweep(write_sweep(tmp_path, text))


def test_the_command_writes_the_table_and_exits_2_on_bad_input(tmp_path, capsys) -> None:
    path = write_sweep(tmp_path, SWEEP.replace("samples = 3", "samples = 1"))
    assert main(["sweep", str(path), "--quiet", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["points"] == 4 and summary["computed_chunks"] == 1
    df, _ = read_sweep(tmp_path / "sweep.parquet")
    assert len(df) == 4 and np.isfinite(df["s.sigma.rms"]).all()
    bad = write_sweep(tmp_path, SWEEP.replace("chunk_size = 4", "chunk_size = -2"))
    assert main(["sweep", str(bad), "--quiet"]) == 2

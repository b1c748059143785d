"""Large sweeps: points computed on demand, validated up front or before their chunk."""

from __future__ import annotations

import itertools
import time

import numpy as np

from slidingmode import sweep as sweep_module
from slidingmode.cli import main
from slidingmode.sweep import chunk_dir, load_sweep
from tests.test_sweep import write_sweep


def test_the_points_are_the_grid_in_file_order_times_the_random_samples(tmp_path) -> None:
    sweep = load_sweep(write_sweep(tmp_path))
    spec = sweep.definition
    rng = np.random.default_rng(spec["random"]["seed"])
    samples = [{"plant.A": float(rng.uniform(2.0, 6.0)),
                "seed": int(rng.integers(0, 1000, endpoint=True))} for _ in range(3)]
    grid = [dict(zip(spec["grid"], combo, strict=True))
            for combo in itertools.product(*spec["grid"].values())]
    expected = [g | r for g in grid for r in samples]
    assert list(sweep.points) == expected and len(sweep.points) == 12
    assert sweep.points[-1] == expected[-1] and sweep.points[2:4] == expected[2:4]


def test_a_sweep_of_1e7_points_loads_at_once_with_its_grid_values_checked(tmp_path) -> None:
    grid = ('"controller.K_m" = [' + ", ".join(f"{10.0 + i}" for i in range(100)) + "]\n"
            '"controller.gamma" = [' + ", ".join(f"{2.0 + i}" for i in range(100)) + "]\n"
            '"plant.A" = [' + ", ".join(f"{0.01 * i}" for i in range(1000)) + "]\n")
    path = write_sweep(tmp_path, f'base = "run.toml"\nchunk_size = 64\n[grid]\n{grid}')
    calls: list[tuple[int, int]] = []
    start = time.perf_counter()
    sweep = load_sweep(path, progress=lambda done, total: calls.append((done, total)))
    seconds = time.perf_counter() - start
    assert len(sweep.points) == 10**7 and sweep.n_chunks == 156_250
    assert sweep.points[10**7 - 1] == {"controller.K_m": 109.0, "controller.gamma": 101.0,
                                       "plant.A": 9.99}
    # the first chunk and each grid value once: 64 + 100 + 100 + 1000 less the shared ones
    assert calls[-1] == (calls[-1][1], calls[-1][1]) and 1000 < calls[-1][1] < 1300
    assert seconds < 60  # the points built one by one took 83 us each: 14 minutes


def test_a_point_outside_the_checked_ones_stops_its_chunk_naming_it(tmp_path, monkeypatch,
                                                                    capsys) -> None:
    monkeypatch.setattr(sweep_module, "VALIDATE_ALL", 2)
    # (Te, dt) = (0.003, 0.002), the last point, is the only combination that fails
    path = write_sweep(tmp_path, 'base = "run.toml"\nchunk_size = 1\n[grid]\n'
                                 '"Te" = [0.01, 0.003]\n"dt" = [0.001, 0.002]\n')
    assert main(["sweep", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == ["error: sweep point 3 (Te=0.003, dt=0.002): Te=0.003 must be a "
                                "whole multiple of dt=0.002 (Te/dt = 1.5); the zero-order hold "
                                "then never splits an integration step"]
    folder = chunk_dir(tmp_path / "sweep.parquet")
    assert sorted(p.name for p in folder.glob("chunk-*")) == [
        "chunk-000000.parquet", "chunk-000001.parquet", "chunk-000002.parquet"]
    monkeypatch.setattr(sweep_module, "VALIDATE_ALL", 10_000)
    assert main(["sweep", str(path), "--quiet"]) == 2  # checked before anything runs now
    assert "sweep point 3" in capsys.readouterr().err


"""A real ``dask scheduler`` and ``dask worker --nthreads 2``, started as processes on
127.0.0.1, run a sweep on an empty loop cache and give the local table bit for bit."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from slidingmode.sweep import load_sweep, read_sweep, run_sweep
from tests.test_sweep import BASE

pytest.importorskip("distributed")

# one point per chunk: the worker's two threads start two chunks at once
SWEEP = """\
base = "run.toml"
chunk_size = 1
[grid]
"controller.K_m" = [10.0, 20.0]
"seed" = [1, 2]
"""

def _stop(proc: subprocess.Popen) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=15)


def _wait_for(path: Path, proc: subprocess.Popen, seconds: float) -> None:
    deadline = time.monotonic() + seconds
    while not path.exists():
        if proc.poll() is not None or time.monotonic() > deadline:
            raise RuntimeError(f"the scheduler did not start (exit {proc.poll()})")
        time.sleep(0.1)


@pytest.fixture
def cluster(tmp_path):
    """The scheduler's address; the scheduler and the worker end with the test."""
    env = os.environ | {"SLIDINGMODE_CACHE_DIR": str(tmp_path / "empty-cache")}
    info = tmp_path / "scheduler.json"
    logs = [open(tmp_path / f"{name}.log", "w") for name in ("scheduler", "worker")]
    procs = []
    try:
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
             "--port", "0", "--no-dashboard", "--scheduler-file", str(info),
             "--idle-timeout", "300"], env=env, stdout=logs[0], stderr=subprocess.STDOUT))
        _wait_for(info, procs[0], 60)
        address = json.loads(info.read_text())["address"]
        procs.append(subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "2",
             "--no-nanny", "--no-dashboard", "--host", "127.0.0.1", "--death-timeout", "60",
             "--local-directory", str(tmp_path / "worker")],
            env=env, stdout=logs[1], stderr=subprocess.STDOUT))
        yield address
    finally:
        for proc in reversed(procs):
            _stop(proc)
        for log in logs:
            log.close()


def test_a_scheduler_and_a_two_thread_worker_give_the_local_table(tmp_path, cluster) -> None:
    (tmp_path / "run.toml").write_text(BASE.replace("t_final = 1.0", "t_final = 0.5"))
    (tmp_path / "sweep.toml").write_text(SWEEP)
    sweep = load_sweep(tmp_path / "sweep.toml")
    assert run_sweep(sweep, tmp_path / "local.parquet").computed == 4
    # the command in a process of its own, so that a lost worker ends in a timeout
    proc = subprocess.run([sys.executable, "-m", "slidingmode", "sweep",
                           str(tmp_path / "sweep.toml"), "--out", str(tmp_path / "remote.parquet"),
                           "--scheduler", cluster, "--quiet", "--json"],
                          capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["computed_chunks"] == 4
    ours, _ = read_sweep(tmp_path / "local.parquet")
    theirs, meta = read_sweep(tmp_path / "remote.parquet")
    pd.testing.assert_frame_equal(theirs, ours, check_exact=True)
    assert meta["digest"] == sweep.digest and (theirs["status"] == "ok").all()
    # the worker compiled the loop into its own, empty cache
    assert list((tmp_path / "empty-cache").glob("_slidingmode_loop_*.py"))

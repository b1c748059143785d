"""The compiled-loop cache under threads and processes, and a folder others could write."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time

import pytest

from slidingmode import codegen
from slidingmode.errors import ConfigError
from slidingmode.numerics import sign

# a module whose body takes long enough for other threads to arrive while it runs
SLOW = '''import time
time.sleep(0.3)
from slidingmode.numerics import sign


def f(x):
    return 2.0 * sign(x)
'''


def _generate(key: str, text: str = SLOW):
    return codegen.generated_module(f"{codegen.PREFIX}reliability", key, (sign,),
                                    lambda: text)


def test_threads_never_see_a_half_executed_module(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("SLIDINGMODE_CACHE_DIR", str(tmp_path))
    key = f"threads {tmp_path}"
    results: list[object] = []

    def call(delay: float) -> None:
        time.sleep(delay)  # the later threads arrive while the first executes the module
        try:
            results.append(_generate(key).f(-1.0))
        except Exception as exc:
            results.append(exc)

    threads = [threading.Thread(target=call, args=(0.1 * i,)) for i in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=30)
    assert results == [-2.0] * 4


def test_a_published_module_is_kept_and_a_damaged_one_rewritten(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("SLIDINGMODE_CACHE_DIR", str(tmp_path))
    text = SLOW.replace("time.sleep(0.3)", "")
    module = _generate(f"kept {tmp_path}", text)
    path = tmp_path / f"{module.__name__}.py"
    assert path.read_text() == text
    sys.modules.pop(module.__name__)
    stamp = path.stat().st_mtime_ns
    assert _generate(f"kept {tmp_path}", text).f(1.0) == 2.0
    assert path.stat().st_mtime_ns == stamp  # not rewritten: numba's cache of it stays valid
    sys.modules.pop(module.__name__)
    path.write_text("def f(x):\n    return 'planted'\n")
    assert _generate(f"kept {tmp_path}", text).f(1.0) == 2.0
    assert path.read_text() == text
    assert not list(tmp_path.glob(".*.tmp"))


@pytest.mark.parametrize("shared", ["everyone", "another group"])
def test_a_cache_folder_others_can_write_is_refused(tmp_path, monkeypatch, shared) -> None:
    folder = tmp_path / "loops"
    folder.mkdir()
    if shared == "everyone":
        folder.chmod(0o777)
    else:
        try:
            os.chown(folder, -1, os.getegid() + 1)
        except PermissionError:
            pytest.skip("changing a folder's group needs root")
        folder.chmod(0o770)
    monkeypatch.setenv("SLIDINGMODE_CACHE_DIR", str(folder))
    with pytest.raises(ConfigError, match=rf"cache folder {folder} \(mode d.*can be written "
                                          "by other users.*chmod go-w"):
        _generate(f"refused {tmp_path}")
    assert list(folder.glob("*.py")) == []


def test_a_new_cache_folder_is_private(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("SLIDINGMODE_CACHE_DIR", str(tmp_path / "new" / "loops"))
    _generate(f"private {tmp_path}", SLOW.replace("time.sleep(0.3)", ""))
    for folder in (tmp_path / "new" / "loops", tmp_path / "new" / "loops" / "__pycache__"):
        assert folder.stat().st_mode & 0o777 == 0o700


# Every process runs 4 threads that simulate the same loop at once, on an empty cache.
CHILD = '''
import hashlib, sys, threading
from slidingmode import Noise, simulate
from slidingmode.controllers.switching_gain import Twisting
from slidingmode.plants.double_integrators import PerturbedDoubleIntegrator

plant, ctrl = PerturbedDoubleIntegrator(A=5.0), Twisting(Te=0.01, K_m=15.0, gamma=5.0)
start, out = threading.Barrier(4), []

def run():
    start.wait()
    try:
        res = simulate(plant, ctrl, Te=0.01, dt=1e-3, t_final=2.0, x0=[1.0, 0.0],
                       noise=Noise("uniform", 1e-4), seed=2)
        out.append(hashlib.sha256(res.x.tobytes() + res.u.tobytes()).hexdigest())
    except Exception as exc:
        out.append(f"{type(exc).__name__}: {exc}")

threads = [threading.Thread(target=run) for _ in range(4)]
for t in threads:
    t.start()
for t in threads:
    t.join()
print("\\n".join(out))
'''


def test_four_threads_in_two_processes_on_an_empty_cache(tmp_path) -> None:
    env = os.environ | {"SLIDINGMODE_CACHE_DIR": str(tmp_path / "loops")}
    procs = [subprocess.Popen([sys.executable, "-c", CHILD], env=env, text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
             for _ in range(2)]
    outputs = []
    try:
        for proc in procs:
            out, err = proc.communicate(timeout=240)
            assert proc.returncode == 0, err
            outputs += out.split()
    finally:
        for proc in procs:
            proc.kill()
            proc.wait()
    assert len(outputs) == 8 and len(set(outputs)) == 1, outputs  # one result, bit for bit
    assert len(list((tmp_path / "loops").glob(f"{codegen.PREFIX}loop_*.py"))) == 1
    assert not list((tmp_path / "loops").glob(".*.tmp"))


def test_a_nearly_full_cache_folder_is_not_used(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("SLIDINGMODE_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(codegen, "MIN_FREE_BYTES", 2**62)  # more than any disk has
    with pytest.warns(UserWarning, match=rf"cache folder {tmp_path} has .* MB free: the loop "
                                         "is compiled for this process only"):
        assert _generate(f"full {tmp_path}") is None  # the caller compiles in memory
    assert list(tmp_path.glob("*.py")) == []

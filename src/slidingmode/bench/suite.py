"""``slidingmode bench``: every way of running each loop, timed in one process run.

Single-run rates are CPU seconds of the calling thread (``time.thread_time``;
the C loop reads its own process CPU clock), the best of several repeats, so
that other work on the machine does not count against either side; the rounds
that compare the engine with C alternate the two, pinned to each core in turn.
The batch is timed on the wall clock, since it is meant to fill every core.
"""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

from slidingmode import simulate, simulate_batch
from slidingmode.bench import baselines, c_loops
from slidingmode.bench.loops import LOOPS, BenchLoop, counts
from slidingmode.errors import UnknownBlockError

TARGETS = {"vs_c": 0.8, "vs_python": 20.0, "vs_control": 1000.0, "batch_speedup": 1.7,
           "long_peak_mb": 200.0, "first_step_warm_s": 2.0}
#: seconds of work aimed at per timed method (the slow baselines run a few samples)
BUDGET = {"python": 0.5, "scipy": 0.5, "control": 1.0}


def best_cpu(fn: Callable[[], Any], repeats: int) -> float:
    """Least CPU seconds of this thread over ``repeats`` calls of ``fn``."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.thread_time()
        fn()
        best = min(best, time.thread_time() - t0)
    return best


def cores() -> list[int]:
    """The CPUs this process may run on (every CPU where affinity is not supported)."""
    if hasattr(os, "sched_getaffinity"):
        return sorted(os.sched_getaffinity(0))
    return [-1]


@contextlib.contextmanager
def pinned(cpu: int) -> Iterator[None]:
    """Run this process (and the children it starts) on ``cpu`` only; -1: anywhere."""
    if cpu < 0 or not hasattr(os, "sched_setaffinity"):
        yield
        return
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {cpu})
    try:
        yield
    finally:
        os.sched_setaffinity(0, before)


def steps_of(kw: dict[str, Any], n_samples: int | None = None) -> int:
    n, m_sub = counts(kw)
    return (n if n_samples is None else n_samples) * m_sub


def probe(mode: str, arg: str, cache_dir: str) -> dict[str, float]:
    """Run :mod:`slidingmode.bench.probes` in a new process with the numba cache in
    ``cache_dir``.

    It runs as a script, not with ``-m``, which would import ``slidingmode``
    before the probe's clock starts.
    """
    env = os.environ | {"NUMBA_CACHE_DIR": cache_dir}
    env.pop("SLIDINGMODE_CACHE_DIR", None)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, str(Path(__file__).with_name("probes.py")), mode, arg],
                          env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"probe {mode} {arg} failed: {proc.stderr.strip()[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1]) | {"process_s": wall}


def slow_samples(rate_guess: float, kw: dict[str, Any], budget: float) -> int:
    """Samples to run a slow method for about ``budget`` seconds."""
    n, m_sub = counts(kw)
    return max(5, min(n, int(budget / (m_sub / rate_guess))))


def time_python(kw: dict[str, Any], quick: bool) -> dict[str, Any]:
    """The pure-Python path on the first samples, and whether it equals the compiled run."""
    n = slow_samples(2e5, kw, BUDGET["python"] / (4 if quick else 1))
    short = kw | {"t_final": n * kw["Te"]}
    py = simulate(**short, path="python")
    seconds = best_cpu(lambda: simulate(**short, path="python"), 1)
    fast = simulate(**short)
    return {"steps_per_s": steps_of(kw, n) / seconds, "seconds": seconds, "samples": n,
            "bit_identical": bool(np.array_equal(py.x, fast.x))}


def time_baseline(kw: dict[str, Any], name: str, quick: bool) -> dict[str, Any]:
    """scipy or python-control once per sample on the first samples."""
    make, guess = {"scipy": (baselines.scipy_integrator, 2e4),
                   "control": (baselines.control_integrator, 3e3)}[name]
    try:
        integrate = make(kw)
    except ImportError as exc:
        return {"unavailable": f"not installed ({exc.name}); pip install 'slidingmode[bench]'"}
    n = slow_samples(guess, kw, BUDGET[name] / (4 if quick else 1))
    reference = simulate(**(kw | {"t_final": n * kw["Te"]}))
    t0 = time.thread_time()
    x_end = baselines.per_sample(kw, reference, integrate)
    seconds = time.thread_time() - t0
    return {"steps_per_s": steps_of(kw, n) / seconds, "seconds": seconds, "samples": n,
            "max_abs_diff_x_final": float(np.max(np.abs(x_end - reference.x_final)))}


def time_engine_and_c(loop: BenchLoop, kw: dict[str, Any],
                      rounds: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """The compiled engine and the plain C loop, in alternating rounds.

    Each round times both on each core in turn (the C child inherits the
    pinning): on a shared host one core can run 1.6x slower than the other for
    seconds, which would otherwise count against whichever ran there. Without a
    working C compiler the C side says why it is unavailable and the engine is
    timed alone.
    """
    single = simulate(**kw)
    engine_s = best_cpu(lambda: simulate(**kw), rounds)
    run: c_loops.CRun | None = None
    if loop.c_program is None or loop.c_args is None:
        c: dict[str, Any] = {"unavailable": "no C version of this loop is written yet"}
    elif c_loops.compiler() is None:
        c = {"unavailable": "no C compiler found: set CC or install cc to compare with C"}
    else:
        c_args = (loop.c_program, *counts(kw), kw["Te"], kw["dt"], loop.c_args(kw),
                  kw["plant"].n_states)
        try:
            run = c_loops.run(*c_args, repeats=3)
        except RuntimeError as exc:
            c = {"unavailable": f"the C loop did not build or run: {exc}"}
    for _ in range(rounds):
        for cpu in cores():
            with pinned(cpu):
                if run is not None:
                    again = c_loops.run(*c_args, repeats=3)
                    run = again if again.seconds < run.seconds else run
                engine_s = min(engine_s, best_cpu(lambda: simulate(**kw), 1))
    if run is not None:
        c = {"steps_per_s": steps_of(kw) / run.seconds, "seconds": run.seconds,
             "compiler": f"{c_loops.compiler()} {' '.join(c_loops.FLAGS)}",
             "max_abs_diff_x_final": float(np.max(np.abs(np.array(run.x_final)
                                                         - single.x_final)))}
    return {"steps_per_s": steps_of(kw) / engine_s, "seconds": engine_s}, c


def time_loop(loop: BenchLoop, quick: bool) -> dict[str, Any]:
    """Every method on one loop; rates in integration steps of ``dt`` per CPU second."""
    kw = loop.build()
    engine, c = time_engine_and_c(loop, kw, 3 if quick else 7)
    methods = {"compiled": engine, "python": time_python(kw, quick),
               "scipy": time_baseline(kw, "scipy", quick),
               "control": time_baseline(kw, "control", quick), "c": c}
    one = kw | {"t_final": kw["Te"]}  # the fixed cost of one call: a one-sample run
    with tempfile.TemporaryDirectory(prefix="slidingmode-bench-cache-") as cache:
        cold = probe("first-step", loop.key, cache)
        warm = probe("first-step", loop.key, cache)
        memory = probe("memory", loop.key, cache)
    return {"title": loop.title, "Te": kw["Te"], "dt": kw["dt"], "t_final": kw["t_final"],
            "steps": steps_of(kw), "methods": methods,
            "ratios": {f"vs_{name}": engine["steps_per_s"] / m["steps_per_s"]
                       for name, m in methods.items()
                       if name != "compiled" and "steps_per_s" in m},
            "call_overhead_ms": 1e3 * best_cpu(lambda: simulate(**one), 20),
            "compile": {"first_s": cold["first_step_s"], "cached_s": warm["first_step_s"],
                        "import_s": warm["import_s"],
                        "new_process_to_first_step_s": warm["process_s"]},
            "peak_mb": memory["peak_mb"], "import_peak_mb": memory["import_peak_mb"]}


def batch_scaling(n_runs: int, quick: bool) -> dict[str, Any]:
    """``n_runs`` runs of loop (a) over Table 5.1's 80 s from random starts, on one
    thread and on every core; the best wall time of alternating rounds."""
    kw = LOOPS["a"].build() | {"t_final": 20.0 if quick else 80.0}
    x0 = np.random.default_rng(0).uniform(-10.0, 10.0, (n_runs, 2))
    n_cores = len(cores()) if cores() != [-1] else os.cpu_count() or 1
    times = {1: float("inf"), n_cores: float("inf")}
    cpu = {}
    simulate_batch(**(kw | {"t_final": kw["Te"] * 10}))  # compile or load the loop
    for _ in range(3):
        for workers in times:
            t0, c0 = time.perf_counter(), time.process_time()
            res = simulate_batch(**kw | {"x0": x0}, workers=workers)
            wall = time.perf_counter() - t0
            if wall < times[workers]:
                times[workers], cpu[workers] = wall, time.process_time() - c0
    steps = n_runs * steps_of(kw)
    # CPU seconds per wall second: how many cores the run kept busy, whatever else ran
    return {"runs": n_runs, "cores": n_cores, "steps": steps, "seconds_1": times[1],
            f"seconds_{n_cores}": times[n_cores], "steps_per_s": steps / times[n_cores],
            "speedup": times[1] / times[n_cores], "cores_busy": cpu[n_cores] / times[n_cores],
            "all_ok": bool((res.metrics["status"] == "ok").all())}


def run_bench(keys: list[str], quick: bool) -> dict[str, Any]:
    """The whole bench as a JSON-able dict."""
    import platform

    from slidingmode import __version__

    report: dict[str, Any] = {"slidingmode_version": __version__,
                              "python": platform.python_version(),
                              "machine": platform.machine(), "cores": os.cpu_count(),
                              "quick": quick, "targets": TARGETS, "loops": {}}
    for key in keys:
        try:
            report["loops"][key] = time_loop(LOOPS[key], quick)
        except UnknownBlockError as exc:
            report["loops"][key] = {"title": LOOPS[key].title,
                                    "unavailable": f"blocks not registered: {exc}"}
    report["batch"] = batch_scaling(200 if quick else 1000, quick)
    with tempfile.TemporaryDirectory(prefix="slidingmode-bench-cache-") as cache:
        probe("first-step", "a", cache)
        report["long_run"] = probe("long", "1e7" if quick else "1e8", cache)
    return report


def _fmt(v: float) -> str:
    return f"{v:.3g}"


def format_report(report: dict[str, Any]) -> str:
    """The report as a readable table, each target marked met or missed."""
    lines = [f"slidingmode {report['slidingmode_version']} bench, Python {report['python']}, "
             f"{report['cores']} cores{' (quick)' if report['quick'] else ''}", ""]
    t = report["targets"]

    def mark(value: float, target: float, above: bool = True) -> str:
        ok = value >= target if above else value <= target
        return f"{'met' if ok else 'MISSED'} (target {'>=' if above else '<='} {target:g})"

    for key, lp in report["loops"].items():
        lines.append(f"({key}) {lp['title']}")
        if "unavailable" in lp:
            lines += [f"    unavailable: {lp['unavailable']}", ""]
            continue
        lines.append(f"    Te = {lp['Te']:g} s, dt = {lp['dt']:g} s, {lp['t_final']:g} s: "
                     f"{lp['steps']} RK4 steps")
        lines.append(f"    {'method':<34}{'steps/s':>12}{'compiled is':>14}")
        labels = {"compiled": "compiled engine (simulate)", "c": "plain C, cc -O2",
                  "python": "pure-Python path", "scipy": "scipy solve_ivp per sample",
                  "control": "python-control per sample"}
        for name, m in lp["methods"].items():
            if "unavailable" in m:
                lines.append(f"    {labels[name]:<34}  unavailable: {m['unavailable']}")
                continue
            ratio = lp["ratios"].get(f"vs_{name}")
            rtext = "" if ratio is None else f"{ratio:.3g}x"
            goal = {"c": t["vs_c"], "python": t["vs_python"], "control": t["vs_control"]}
            note = f"  {mark(ratio, goal[name])}" if ratio is not None and name in goal else ""
            c_rate = lp["methods"].get("c", {}).get("steps_per_s")
            if name in ("scipy", "control") and c_rate is not None:
                # what the same loop in C reaches against this baseline: the ceiling of
                # the ratio for any implementation as fast as C
                note += f"; plain C is {c_rate / m['steps_per_s']:.3g}x"
            lines.append(f"    {labels[name]:<34}{_fmt(m['steps_per_s']):>12}{rtext:>14}{note}")
        c = lp["compile"]
        lines.append(f"    one simulate() call costs {lp['call_overhead_ms']:.2f} ms besides the "
                     f"steps; peak memory {lp['peak_mb']:.0f} MB "
                     f"({lp['import_peak_mb']:.0f} MB after import slidingmode)")
        lines.append(f"    compile {c['first_s']:.2f} s first, {c['cached_s']:.2f} s cached; "
                     f"new process to first step {c['new_process_to_first_step_s']:.2f} s "
                     f"{mark(c['new_process_to_first_step_s'], t['first_step_warm_s'], False)}")
        checks = []
        if "max_abs_diff_x_final" in lp["methods"].get("c", {}):
            diff = lp["methods"]["c"]["max_abs_diff_x_final"]
            checks.append(f"C final state differs by {diff:.3g}")
        if "bit_identical" in lp["methods"]["python"]:
            checks.append("pure-Python path bit-identical: "
                          f"{lp['methods']['python']['bit_identical']}")
        lines += [f"    {'; '.join(checks)}", ""]
    b = report["batch"]
    many = b[f"seconds_{b['cores']}"]
    lines.append(f"batch: {b['runs']} runs of (a), {b['steps']} steps: 1 thread "
                 f"{b['seconds_1']:.2f} s, {b['cores']} threads {many:.2f} s"
                 f" = {b['speedup']:.2f}x {mark(b['speedup'], t['batch_speedup'])}; "
                 f"the threads kept {b['cores_busy']:.2f} cores busy")
    lr = report["long_run"]
    lines.append(f"long run: {lr['steps']:.3g} steps recording {lr['rows']} rows, "
                 f"{lr['seconds']:.1f} s, peak {lr['peak_mb']:.0f} MB "
                 f"({lr['import_peak_mb']:.0f} MB of it reached by the imports) "
                 f"{mark(lr['peak_mb'], t['long_peak_mb'], False)}")
    return "\n".join(lines)

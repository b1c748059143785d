"""The soak: peak memory against the length of a run, from 1e6 to 1e9 integration steps.

Each point is a new process (peak resident memory is a process's) that runs
loop (a), twisting on (5.1) with ``Te = 0.01`` and ``dt = 1e-3`` (ten steps
per sample), for a number of steps, recording every 1000th sample (1e5 rows
at 1e9 steps: held in memory) or every sample, streamed to Parquet in the
folder given (``stream_to``; 1e8 rows at 1e9 steps, removed afterwards).
Bounded memory is a flat line; a streamed run's buffer fills (32 MB) by
2.5e5 samples, so the shortest streamed run sits below the others.

Run as ``python <this file> STEPS DECIMATE BUDGET STREAM``: prints one JSON object.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

#: the recordings measured: label, decimation, whether it is streamed to a file
SERIES = (("every 1000th sample", 1000, False), ("every sample, streamed", 1, True))
#: the default lengths, in integration steps
STEPS = (10**6, 10**7, 10**8, 10**9)
#: the decimated 1e8-step run stays under this (it measured 185 MB before streaming existed)
TARGET_MB = 200.0
#: "flat": the longest run's peak within this share of the second shortest's (the
#: shortest streamed run does not fill the buffer)
FLAT_RATIO = 1.1


def child(steps: int, decimate: int, budget: str, stream: bool) -> dict[str, Any]:
    """One run in this process: its peak memory, time and what it recorded."""
    import tempfile

    import slidingmode
    from slidingmode.bench.loops import twisting_double_integrator
    from slidingmode.bench.probes import peak_mb

    kw = twisting_double_integrator()
    m_sub = round(kw["Te"] / kw["dt"])
    target = Path(tempfile.gettempdir()) / f"soak-{steps}.parquet" if stream else None
    kw |= {"t_final": steps // m_sub * kw["Te"], "decimate": decimate, "stream_to": target,
           "memory_budget": None if budget == "default" else budget}
    baseline = peak_mb()
    t0 = time.perf_counter()
    res = slidingmode.simulate(**kw)
    seconds = time.perf_counter() - t0
    file = getattr(res, "file", None)
    return {"steps": steps, "decimate": decimate, "budget": budget, "seconds": seconds,
            "peak_mb": peak_mb(), "import_peak_mb": baseline, "rows": res.n_rows,
            "streamed": file is not None,
            "file_mb": file.stat().st_size / 1e6 if file is not None else 0.0}


def measure(steps: int, decimate: int, budget: str, stream: bool,
            spool: Path) -> dict[str, Any]:
    """:func:`child` in a new process, its streamed file in ``spool`` (removed after)."""
    spool.mkdir(parents=True, exist_ok=True)
    env = os.environ | {"TMPDIR": str(spool)}
    proc = subprocess.run([sys.executable, __file__, str(steps), str(decimate), budget,
                           str(int(stream))], env=env, capture_output=True, text=True,
                          check=False)
    shutil.rmtree(spool, ignore_errors=True)  # a child that died leaves its spool here
    if proc.returncode != 0:
        raise RuntimeError(f"soak run of {steps:g} steps failed: {proc.stderr.strip()[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def run_soak(steps: Sequence[int], budget: str, folder: Path,
             progress: Any = None) -> dict[str, Any]:
    """Every series at every length (``budget``: the memory budget, or "default")."""
    points = []
    for label, decimate, stream in SERIES:
        for n in steps:
            point = measure(n, decimate, budget, stream, folder / "spool")
            points.append(point | {"series": label})
            if progress is not None:
                progress(points[-1])
    verdicts = {}
    for label, _, _ in SERIES:
        peaks = [p["peak_mb"] for p in points if p["series"] == label]
        verdicts[label] = {"min_mb": min(peaks), "max_mb": max(peaks),
                           "flat": peaks[-1] <= FLAT_RATIO * peaks[min(1, len(peaks) - 1)]}
    decimated = [p for p in points if p["decimate"] == 1000 and p["steps"] == 10**8]
    report: dict[str, Any] = {"points": points, "verdicts": verdicts, "budget": budget,
                              "target_mb": TARGET_MB, "flat_ratio": FLAT_RATIO}
    if decimated:
        report["soak_1e8_peak_mb"] = decimated[0]["peak_mb"]
    return report


def figure(report: dict[str, Any], path: Path) -> Path:
    """Peak resident memory against steps, one line per series, as PNG."""
    from slidingmode import plotting

    fig = plotting.plt.figure(figsize=(7, 4.2))
    ax = fig.add_subplot()
    for label, _, _ in SERIES:
        pts = [p for p in report["points"] if p["series"] == label]
        ax.plot([p["steps"] for p in pts], [p["peak_mb"] for p in pts], "o-", label=label)
    imports = min(p["import_peak_mb"] for p in report["points"])
    ax.axhline(imports, color="0.5", lw=0.8, ls="--", label="import slidingmode")
    ax.set_xscale("log")
    ax.set_ylim(0, 1.3 * max(p["peak_mb"] for p in report["points"]))
    ax.set_xlabel("RK4 steps (loop (a), 10 per sample)")
    ax.set_ylabel("peak resident memory (MB)")
    ax.set_title("slidingmode soak: peak memory against the run's length")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return plotting.save_figure(fig, path)


def format_point(p: dict[str, Any]) -> str:
    how = f"streamed {p['file_mb']:.0f} MB of Parquet" if p["streamed"] else "in memory"
    return (f"  {p['series']:<24} {p['steps']:8.0e} steps  {p['rows']:>11,} rows  "
            f"{p['seconds']:7.1f} s  peak {p['peak_mb']:6.0f} MB  ({how})")


def format_verdicts(report: dict[str, Any]) -> list[str]:
    lines = []
    for label, v in report["verdicts"].items():
        lines.append(f"{label}: peak {v['min_mb']:.0f}-{v['max_mb']:.0f} MB, "
                     + ("flat" if v["flat"] else "NOT flat")
                     + f" (longest within {report['flat_ratio']:g}x of the second shortest)")
    if "soak_1e8_peak_mb" in report:
        peak = report["soak_1e8_peak_mb"]
        lines.append(f"soak, 1e8 steps recording every 1000th sample: {peak:.0f} MB "
                     + ("met" if peak <= report["target_mb"] else "MISSED")
                     + f" (target <= {report['target_mb']:.0f})")
    return lines


if __name__ == "__main__":
    print(json.dumps(child(int(float(sys.argv[1])), int(sys.argv[2]), sys.argv[3],
                           sys.argv[4] == "1")))

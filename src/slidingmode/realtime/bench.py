"""The HIL benchmark: Table 5.1's TWLC over UDP on loopback, at the sampling periods asked.

For each ``Te`` it writes the run file of Section 5.1 (the double integrator
(5.1), z(0) = (10, 10), integration step 1e-3 s, TWLC with K_m = 15, gamma =
5, a_M = 5, b_m = 1), starts ``slidingmode hil plant`` on it in a child
process, runs the digital controller against it in this one
(:func:`slidingmode.realtime.hil.control`), and reports the controller's
jitter, latency and deadline misses, the plant's late commands, and mean|z1|
over the last ``window`` seconds beside simulate()'s at the same Te (Table
5.1: the last ten seconds).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from slidingmode import validation
from slidingmode.config import build, load_config
from slidingmode.errors import ParameterError
from slidingmode.realtime.hil import HilRun, control
from slidingmode.realtime.plant_process import plant_process

#: Section 5.1's run, at a sampling period Te and an integration step dt
RUN_FILE = """\
# Table 5.1's TWLC on z1' = z2, z2' = u + 5 sin(0.2 pi t) (5.1), written by slidingmode bench-hil
Te = {Te!r}
dt = {dt!r}
t_final = {t_final!r}
x0 = [10.0, 10.0]
seed = 0

[plant]
id = "perturbed-double-integrator"
A = 5.0
omega = 0.6283185307179586

[controller]
id = "twisting-like"
K_m = 15.0
gamma = 5.0
a_M = 5.0
b_m = 1.0
"""
#: Section 5.1's integration step
DT = 1e-3
#: mean|z1| of the HIL run within this fraction of simulate()'s (issue 13)
TOLERANCE = 0.10


def run_file(Te: float, duration: float) -> str:
    """The run file of Section 5.1 at ``Te`` (its dt when Te is a multiple of it, else Te)."""
    ratio = Te / DT
    dt = DT if ratio >= 1.0 and abs(ratio - round(ratio)) < 1e-9 * ratio else Te
    return RUN_FILE.format(Te=Te, dt=dt, t_final=duration)


def bench_one(Te: float, duration: float, window: float, spin: float, priority: int | None,
              folder: Path) -> tuple[dict[str, Any], HilRun]:
    """One HIL run of Section 5.1 at ``Te`` and its row of the report; ``spin`` and
    ``priority`` apply to both processes."""
    path = folder / f"table_5_1_twlc_Te_{Te:g}.toml"
    path.write_text(run_file(Te, duration), encoding="utf-8")
    try:
        with plant_process(path, idle_timeout=30.0, spin=spin, priority=priority) as plant:
            run = control(build(load_config(path)), plant.address, duration, spin=spin,
                          priority=priority)
    except TimeoutError as exc:  # say what the plant said, if it ended
        raise TimeoutError(f"{exc}; the plant server (exit {plant.returncode}) printed: "
                           f"{''.join(plant.output)}") from None
    if plant.returncode != 0:
        raise RuntimeError(f"the plant server ended with {plant.returncode}: "
                           f"{''.join(plant.output)}")
    comparison = run.comparison((duration - window, duration))
    z1 = comparison["mean_abs"]["x.z1"]
    timing = run.timing.summary()
    row = {"Te": Te, "spin": spin, "priority": priority, "samples": timing["samples"],
           "deadline_misses": timing["deadline_misses"],
           "jitter_us": timing["jitter_us"], "latency_us": timing["latency_us"],
           "compute_us": timing["compute_us"], "plant": run.plant,
           "window": comparison["window"], "mean_abs_z1": z1,
           "identical": comparison["identical"],
           "within_tolerance": abs(z1["ratio"] - 1.0) <= TOLERANCE}
    return row, run


def bench(periods: list[float], duration: float, window: float, spin: float,
          priority: int | None, folder: Path) -> list[tuple[dict[str, Any], HilRun]]:
    """:func:`bench_one` at every period of ``periods``."""
    if not periods:
        raise ParameterError("--te must name at least one sampling period")
    duration = validation.positive("--duration", duration)
    window = validation.positive("--window", window)
    if window >= duration:
        raise ParameterError(f"--window={window!r} must be < --duration={duration!r}")
    for Te in periods:
        validation.positive("--te", Te)
    return [bench_one(Te, duration, window, spin, priority, folder) for Te in periods]


def format_rows(rows: list[dict[str, Any]]) -> str:
    """The report as a table."""
    head = ("| Te | samples | jitter p50 / p99 / max (us) | latency p50 / p99 / max (us) | "
            "misses | late commands | mean|z1| HIL | mean|z1| simulate | ratio |")
    lines = [head, "|" + "---|" * 9]
    for r in rows:
        j, lat, z1 = r["jitter_us"], r["latency_us"], r["mean_abs_z1"]
        late = r["plant"].get("late_commands", float("nan"))
        lines.append(
            f"| {r['Te'] * 1e3:g} ms | {r['samples']} | {j['p50']:.0f} / {j['p99']:.0f} / "
            f"{j['max']:.0f} | {lat['p50']:.0f} / {lat['p99']:.0f} / {lat['max']:.0f} | "
            f"{r['deadline_misses']} | {late:.0f} | {z1['hil']:.4g} | {z1['simulate']:.4g} | "
            f"{z1['ratio']:.3f}{' (bit for bit)' if r['identical'] else ''} |")
    return "\n".join(lines)

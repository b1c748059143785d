"""``slidingmode bench-hil``: Table 5.1's TWLC over UDP on loopback, jitter and accuracy.

The benchmark is :mod:`slidingmode.realtime.bench`: a plant server process
and the digital controller in this one, at each ``--te`` (10 ms and the
thesis's 1 kHz by default).
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import typer


def register(app: typer.Typer) -> None:
    @app.command("bench-hil")
    def bench_hil_command(
        te: list[float] = typer.Option([0.01, 0.001], "--te",
                                       help="Sampling period(s) in seconds (repeat the option)."),
        duration: float = typer.Option(20.0, "--duration", help="Seconds of each run "
                                       "(80 for Table 5.1's run)."),
        window: float = typer.Option(10.0, "--window", help="Seconds at the end of the run "
                                     "for mean|z1| (Table 5.1: the last ten)."),
        spin: float = typer.Option(0.0, "--spin", help="Seconds before each deadline to poll "
                                   "the clock instead of sleeping (both processes)."),
        priority: int | None = typer.Option(None, "--priority", help="Run both processes "
                                            "under SCHED_FIFO at this priority (1-99)."),
        out: Path | None = typer.Option(None, "--out", help="Also write bench_hil.json and a "
                                        "timing figure per Te into this folder."),
        as_json: bool = typer.Option(False, "--json", help="Print the report as JSON."),
    ) -> None:
        """Run Table 5.1's TWLC against a real-time plant process over UDP; report p99
        jitter, deadline misses and mean|z1| beside simulate()'s."""
        from slidingmode import plotting, validation
        from slidingmode.atomic import write_json
        from slidingmode.realtime.bench import bench, format_rows

        spin = validation.nonnegative("--spin", spin)
        with tempfile.TemporaryDirectory() as folder:
            runs = bench(list(te), duration, window, spin, priority, Path(folder))
        rows = [row for row, _ in runs]
        if out is not None:
            write_json(out / "bench_hil.json", rows)
            for row, run in runs:
                plotting.save_figure(run.timing.figure(
                    f"Table 5.1 TWLC over UDP, Te = {row['Te'] * 1e3:g} ms"),
                    out / f"timing_Te_{row['Te']:g}.png")
        typer.echo(json.dumps(rows, indent=2) if as_json else format_rows(rows))

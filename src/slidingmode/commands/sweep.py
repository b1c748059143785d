"""``slidingmode sweep SWEEP.toml``: a grid or random sample of runs, one Parquet table."""

from __future__ import annotations

import json
import time
from pathlib import Path

import typer


def register(app: typer.Typer) -> None:
    @app.command("sweep")
    def sweep_command(
        sweep_file: Path = typer.Argument(..., help="TOML sweep definition."),
        out: Path = typer.Option(None, "--out",
                                 help="Parquet table to write (default: SWEEP.parquet)."),
        scheduler: str = typer.Option(None, "--scheduler",
                                      help="Dask distributed scheduler address, e.g. "
                                           "tcp://host:8786; default: run here."),
        restart: bool = typer.Option(False, "--restart",
                                     help="Discard the finished chunks of an earlier run."),
        quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
        as_json: bool = typer.Option(False, "--json", help="Print a JSON summary."),
    ) -> None:
        """Run every point of SWEEP_FILE in chunks; a re-run resumes where it stopped."""
        from rich.progress import Progress

        from slidingmode.sweep import check_scheduler, check_target, load_sweep, run_sweep

        # what the command line names is checked before the file's points
        if scheduler is not None:
            check_scheduler(scheduler)
        target = check_target(out or sweep_file.with_suffix(".parquet"))
        start = time.perf_counter()
        with Progress(transient=True, disable=quiet) as bar:
            checking = bar.add_task(f"validating {sweep_file.name}", total=None)
            sweep = load_sweep(sweep_file, progress=lambda done, total: bar.update(
                checking, completed=done, total=total))
            bar.remove_task(checking)
            task = bar.add_task(f"sweep {sweep_file.name}", total=len(sweep.points))
            report = run_sweep(sweep, target, scheduler=scheduler, restart=restart,
                               progress=lambda done, total: bar.update(task, completed=done))
        summary = {"out": str(report.out), "points": report.points, "chunks": report.chunks,
                   "computed_chunks": report.computed, "reused_chunks": report.reused,
                   "seconds": round(time.perf_counter() - start, 3),
                   "where": scheduler or "local"}
        if as_json:
            typer.echo(json.dumps(summary, indent=2))
        else:
            typer.echo(f"wrote {report.out}: {report.points} points in {report.chunks} chunks "
                       f"({report.computed} computed, {report.reused} reused) in "
                       f"{summary['seconds']:.1f} s on {summary['where']}")

"""``slidingmode fuzz [--budget N]``: every registered block under random parameters and inputs."""

from __future__ import annotations

import dataclasses
import json

import typer


def register(app: typer.Typer) -> None:
    @app.command("fuzz")
    def fuzz_command(
        budget: int = typer.Option(100_000, "--budget",
                                   help="Random inputs per block (check_block draws)."),
        block: list[str] = typer.Option([], "--block",
                                        help="Only this block (an id, or kind/id); repeat."),
        seed: int = typer.Option(0, "--seed", help="Seed of Hypothesis's draws."),
        workers: int = typer.Option(0, "--workers",
                                    help="Processes; 0: one per core."),
        as_json: bool = typer.Option(False, "--json", help="Print the reports as JSON."),
    ) -> None:
        """Fuzz every registered block with Hypothesis: finite outputs, |u| within the
        declared bound, compiled = Python bit for bit, the same bits after reset(), and
        every bad parameter refused with ParameterError. Exit 1 on any failure."""
        from slidingmode import validation
        from slidingmode.errors import ConfigError

        validation.integer("--budget", budget, minimum=1)
        validation.integer("--seed", seed, minimum=0)
        validation.integer("--workers", workers, minimum=0)
        try:
            from slidingmode import fuzzing
        except ImportError as exc:  # Hypothesis is a test dependency
            raise ConfigError(f"slidingmode fuzz needs Hypothesis ({exc}): pip install "
                              "'slidingmode[fuzz]'") from None
        from slidingmode.sim.batch import default_workers

        def show(report: fuzzing.FuzzReport) -> None:
            if not as_json:
                typer.echo(fuzzing.format_report(report))

        reports = fuzzing.fuzz(block or None, budget=budget, seed=seed,
                               workers=workers or default_workers(), progress=show)
        if as_json:
            typer.echo(json.dumps([dataclasses.asdict(r) for r in reports], indent=2))
        failed = [r for r in reports if not r.ok]
        if not as_json:
            typer.echo(f"{len(reports) - len(failed)} of {len(reports)} blocks passed, "
                       f"{sum(r.inputs for r in reports):,} inputs")
        if failed:
            raise typer.Exit(1)

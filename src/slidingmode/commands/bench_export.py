"""``slidingmode bench-export [--quick] [--json]``: the C export's code size and time per step.

The benchmark is :mod:`slidingmode.bench.export`; it needs a C compiler (``$CC`` or
``cc``), and reports Cortex-M4 sizes when ``arm-none-eabi-gcc`` is installed.
"""

from __future__ import annotations

import json

import typer

from slidingmode.errors import ParameterError


def register(app: typer.Typer) -> None:
    @app.command("bench-export")
    def bench_export_command(
        as_json: bool = typer.Option(False, "--json", help="Print the report as JSON."),
        quick: bool = typer.Option(False, "--quick", help="1e5 timed steps instead of 1e6."),
        loops: str = typer.Option("a,b,c,d", "--loops", help="Comma-separated loops."),
    ) -> None:
        """Export loops (a)-(d), check them against simulate(), time 1e6 steps, size the code."""
        from slidingmode.bench import export  # imported when the command runs
        from slidingmode.export.toolchain import ToolchainError

        keys = [k.strip() for k in loops.split(",") if k.strip()]
        unknown = [k for k in keys if k not in export.EXPORT_LOOPS]
        if unknown or not keys:
            raise ParameterError(f"--loops={loops!r} must name loops among "
                                 f"{', '.join(export.EXPORT_LOOPS)}")
        try:
            report = export.run_export_bench(keys, quick)
        except ToolchainError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(1) from None
        typer.echo(json.dumps(report, indent=2) if as_json else export.format_report(report))

"""``slidingmode export-c RUN.toml -o DIR``: the run's digital controller as C99 source."""

from __future__ import annotations

import tempfile
from pathlib import Path

import typer


def register(app: typer.Typer) -> None:
    @app.command("export-c")
    def export_c_command(
        run_file: Path = typer.Argument(..., help="TOML run configuration."),
        out: Path = typer.Option(..., "-o", "--out", help="Directory for sm_<name>.h/.c."),
        name: str = typer.Option("", "--name",
                                 help="C name (default: the run file's stem, made an "
                                      "identifier)."),
        verify: bool = typer.Option(False, "--verify",
                                    help="Simulate the run, replay its measurements through "
                                         "the C compiled with cc and compare bit for bit."),
    ) -> None:
        """Write sm_<name>.h and sm_<name>.c: the estimator, reference, scheme and
        controller of RUN_FILE as one C99 step function, translated from their cores.

        Exit code 0 on success, 2 for bad input or a core the export cannot translate,
        1 when --verify finds a difference or cannot build the C.
        """
        from slidingmode.config import build, load_config
        from slidingmode.errors import ParameterError
        from slidingmode.export import toolchain
        from slidingmode.export import verify as check
        from slidingmode.export.c_module import export_plan
        from slidingmode.export.plan import c_identifier, plan_run

        if name and c_identifier(name) != name:
            raise ParameterError(f"--name={name!r} must be a C identifier (letters, digits "
                                 "and _, not starting with a digit)")
        run = build(load_config(run_file))
        plan = plan_run(run, name or c_identifier(run_file.stem))
        sources = export_plan(plan, str(run_file))
        header, source = sources.write(out)
        typer.echo(f"wrote {header} and {source} ({len(sources.source.splitlines())} lines)")
        typer.echo(f"build: cc {' '.join(toolchain.STRICT)} {' '.join(toolchain.EXACT)} "
                   f"-c {source}")
        if not verify:
            return
        result = run.simulate()
        with tempfile.TemporaryDirectory(prefix="slidingmode-export-") as tmp:
            try:
                differences = check.against_simulation(sources, plan, result, Path(tmp))
            except toolchain.ToolchainError as exc:
                typer.echo(f"error: --verify: {exc}", err=True)
                raise typer.Exit(1) from None
        if differences:
            typer.echo("error: the C differs from the simulation:\n  " + "\n  ".join(differences),
                       err=True)
            raise typer.Exit(1)
        typer.echo(f"verified: fed the run's {result.t.size} recorded measurements, the C "
                   "gives its w, u, s, z, r and info bit for bit")

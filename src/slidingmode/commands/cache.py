"""``slidingmode cache [--clear]``: the compiled loops kept on disk, and clearing them."""

from __future__ import annotations

import json

import typer


def register(app: typer.Typer) -> None:
    @app.command("cache")
    def cache_command(
        clear: bool = typer.Option(False, "--clear", help="Delete every cached loop."),
        as_json: bool = typer.Option(False, "--json", help="Print JSON."),
    ) -> None:
        """Show where the compiled loops are cached and their size; --clear deletes them.

        One module is written per combination of blocks (and per version of their
        sources), compiled once and loaded by later processes; old ones are never
        used again but stay until cleared. A cleared loop is compiled again on
        its next use.
        """
        from slidingmode import codegen

        folder = codegen.cache_dir()
        files = codegen.cache_files()
        report = {"folder": str(folder),
                  "modules": sum(1 for f in files if f.suffix == ".py"),
                  "files": len(files), "bytes": sum(f.stat().st_size for f in files)}
        if clear:
            removed, size = codegen.clear_cache()
            report |= {"removed_files": removed, "removed_bytes": size}
        if as_json:
            typer.echo(json.dumps(report, indent=2))
            return
        typer.echo(f"{folder}: {report['modules']} compiled loop(s), {report['files']} files, "
                   f"{report['bytes'] / 1e6:.1f} MB")
        if clear:
            typer.echo(f"removed {report['removed_files']} files "
                       f"({report['removed_bytes'] / 1e6:.1f} MB)")

"""``slidingmode list``: every registered block, one line each; ``--params ID``: one
block's declared parameters (the keys of its run-file table and of a sweep)."""

from __future__ import annotations

import json
from typing import Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from slidingmode import registry
from slidingmode.errors import UnknownBlockError

#: kinds whose blocks have a run-file table of the same name
BLOCK_KINDS = ("plant", "controller", "estimator", "scheme", "reference")


def describe(id_: str) -> list[dict[str, Any]]:
    """Every block kind that ``id_`` names, with its parameters' schema and its signals.

    Raises :class:`~slidingmode.errors.UnknownBlockError` when no kind has it.
    """
    found = []
    for kind in BLOCK_KINDS:
        try:
            cls = registry.get(kind, id_)
        except UnknownBlockError:
            continue
        found.append({"kind": kind, "id": id_, "summary": registry.summary(cls),
                      "parameters": {f"{kind}.{n}": p for n, p in cls.schema().items()},
                      "signals": cls.signals()})
    if not found:
        known = "; ".join(f"{k}s: {', '.join(registry.ids(k))}" for k in BLOCK_KINDS)
        raise UnknownBlockError(f"--params={id_!r} names no block; {known}")
    return found


def _print(blocks: list[dict[str, Any]]) -> None:
    console = Console(highlight=False)
    for block in blocks:
        title = f"\\[{block['kind']}] id = {block['id']!r}: {escape(block['summary'])}"
        table = Table(title=title, title_justify="left")
        for column in ("key", "default", "unit", "constraint", "meaning"):
            table.add_column(column, overflow="fold")
        for key, p in block["parameters"].items():
            default = "required" if p["required"] else json.dumps(p["default"])
            table.add_row(key, default, p["unit"], p["constraint"], p["meaning"])
        console.print(table, markup=False)
        for group, names in block["signals"].items():
            if names:
                shown = ", ".join(n["name"] + (f" ({n['meaning']}"
                                               + (f", {n['unit']}" if n["unit"] else "") + ")"
                                               if n["meaning"] else "") for n in names)
                console.print(f"{group}: {shown}", markup=False)


def register(app: typer.Typer) -> None:
    @app.command("list")
    def list_blocks(
        as_json: bool = typer.Option(False, "--json", help="Print JSON."),
        params: str = typer.Option("", "--params", metavar="ID",
                                   help="Show one block's parameters: the keys of its run-file "
                                        "table and of a sweep, with default, unit, constraint "
                                        "and meaning."),
    ) -> None:
        """List every registered controller, estimator, plant, scheme, reference and experiment."""
        import slidingmode  # noqa: F401 - importing the package fills the registry

        if params:
            blocks = describe(params)
            if as_json:
                typer.echo(json.dumps(blocks, indent=2))
            else:
                _print(blocks)
            return
        rows = registry.entries()
        if as_json:
            typer.echo(json.dumps([{"kind": k, "id": i, "summary": s} for k, i, s in rows],
                                  indent=2))
            return
        for kind, id_, text in rows:
            typer.echo(f"{kind:<14} {id_:<28} {text}")

"""The ``slidingmode`` command line.

Every module of :mod:`slidingmode.commands` defines ``register(app)``; this file
only builds the app and maps errors to exit codes: 0 success, 2 bad input,
1 anything else, 130 interrupted (Ctrl-C). Warnings reach the terminal as one
``warning:`` line each, once; numpy's floating-point RuntimeWarnings not at all
(a non-finite metric says it).
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import warnings

import numpy as np
import typer
from rich.console import Console

from slidingmode import commands, interrupts
from slidingmode._version import __version__
from slidingmode.errors import BlockError, ConfigError, ParameterError

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as a shell reports it

err_console = Console(stderr=True)

# plain help: "[bounds]" in a docstring is text, not rich markup, and a flag shows no <bool>
app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Sliding-mode control: simulate, check, reproduce the thesis, benchmark.")


def _version(value: bool) -> None:
    if value:
        typer.echo(f"slidingmode {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """Sliding-mode control after X. Yan (2016)."""


for _mod in pkgutil.iter_modules(commands.__path__):
    importlib.import_module(f"{commands.__name__}.{_mod.name}").register(app)


def _error(message: str) -> None:
    """Print ``message`` to stderr as plain text (brackets in it are not markup), its
    first line unwrapped so that it can be read and searched whole."""
    err_console.print("[bold red]error:[/] ", end="")
    err_console.print(message, markup=False, highlight=False, soft_wrap=True)


def _warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
             file: object = None, line: str | None = None) -> None:
    """``warnings.showwarning`` of the command line: the message's first line, once."""
    text = str(message).strip().splitlines()[0] if str(message).strip() else category.__name__
    if text not in _shown:
        _shown.add(text)
        err_console.print("[yellow]warning:[/] ", end="")
        err_console.print(text, markup=False, highlight=False, soft_wrap=True)


_shown: set[str] = set()


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the app, turning errors into messages and exit codes."""
    _shown.clear()
    with warnings.catch_warnings(), np.errstate(all="ignore"), interrupts.watching():
        warnings.showwarning = _warning
        warnings.simplefilter("ignore", RuntimeWarning)
        return _run(argv)


def _run(argv: list[str] | None) -> int:
    rc = _exit_code(argv)
    if rc == EXIT_INTERRUPTED:  # typer turns Ctrl-C into this code, silently
        err_console.print("interrupted", markup=False, highlight=False)
    return rc


def _exit_code(argv: list[str] | None) -> int:
    try:
        # without standalone mode click returns typer.Exit's code instead of raising it
        rc = app(args=argv, standalone_mode=False)
    except typer.Exit as exc:
        return exc.exit_code
    except (ParameterError, ConfigError, BlockError) as exc:
        _error(str(exc))
        return EXIT_BAD_INPUT
    except typer.Abort:
        return EXIT_FAILURE
    except Exception as exc:
        if hasattr(exc, "show") and hasattr(exc, "exit_code"):  # click usage errors: exit 2
            exc.show()
            return exc.exit_code
        _error(f"{type(exc).__name__}: {exc}")
        return EXIT_FAILURE
    return rc if isinstance(rc, int) else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())

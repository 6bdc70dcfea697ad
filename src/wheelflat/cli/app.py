"""The command line's application: the commands' parser (typer), its root options, and what every command
shares: the user's errors, Ctrl-C after a command has said what it kept, and the program's own process."""

from __future__ import annotations

import signal
import sys
from typing import Annotated

import typer

from .._util.version import __version__

# rich_markup_mode=None: click's own help layout, which keeps the units in square brackets ("[km/h]") that
# rich would read as markup, and shows flags as flags
app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    rich_markup_mode=None,
    help="Freight wagon with a wheel flat on ballasted track.",
)


#: how the program's local Dask workers start: fork copies the program (wheelflat loaded, ~0.1 s), safe
#: here because the program's process holds no threads of anyone else's; fork is unsafe on macOS
PROGRAM_START_METHOD = "fork" if sys.platform.startswith("linux") else "spawn"


class UserError(Exception):
    """A mistake in the command line; reported in one line, exit code 2."""


def as_program(ctx: typer.Context) -> bool:
    """Whether wheelflat runs as the program (:func:`wheelflat.__main__.program`), not in-process."""
    return bool(ctx.obj and ctx.obj.get("program"))


def work_done(ctx: typer.Context) -> None:
    """A command calls this once its results are written. Run as the program, Ctrl-C is ignored from
    then on, so that a late one neither prints a traceback from the interpreter's shutdown nor turns a
    finished command into an interrupted one; in-process (``main([...])``) nothing changes."""
    if as_program(ctx):
        signal.signal(signal.SIGINT, signal.SIG_IGN)


class Interrupted(Exception):
    """Ctrl-C, after which the command has said what it kept (the message)."""


def _print_version(value: bool) -> None:
    if value:
        print(f"wheelflat {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    debug: Annotated[
        bool, typer.Option("--debug", help="Show tracebacks of internal errors (also after the subcommand).")
    ] = False,
    version: Annotated[
        bool, typer.Option("--version", help="Print the version and exit.", callback=_print_version, is_eager=True)
    ] = False,
) -> None:
    """Freight wagon with a wheel flat on ballasted track (--debug is read by :func:`main` before parsing)."""

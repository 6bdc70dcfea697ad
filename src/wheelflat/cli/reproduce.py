"""``wheelflat reproduce``: the seed paper's figures, their data and a summary beside its numbers."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..params.parameters import SolverSettings
from .app import UserError, app, work_done
from .options import DtOption, SolverOption, number


@app.command()
def reproduce(
    ctx: typer.Context,
    out: Annotated[Path, typer.Option(help="Folder for fig4..fig8 (.png, .csv) and summary.md.")] = Path("figs"),
    workers: Annotated[
        int | None, typer.Option(help="Processes for the runs (default: 1 for fast, all CPUs for reference).")
    ] = None,
    dt: DtOption = None,
    solver: SolverOption = "fast",
    force: Annotated[bool, typer.Option("--force", help="Replace existing figures and data in --out.")] = False,
) -> None:
    """Make the seed paper's Figs. 4-8, their data, and a summary beside the paper's numbers."""
    from ..paper.reproduce import OUTPUTS
    from ..paper.reproduce import reproduce as make

    existing = [name for name in OUTPUTS if (out / name).exists()]
    if existing and not force:
        raise UserError(f"--out {out} already holds {', '.join(existing[:3])}...; add --force to replace them")
    step = number(dt, "--dt", "s")
    settings = SolverSettings() if step is None else SolverSettings(dt=step)
    for p in make(out, settings=settings, workers=workers, solver=solver):
        print(f"wrote {p}")
    work_done(ctx)

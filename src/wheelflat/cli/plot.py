"""``wheelflat plot``: a study's figures."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .app import app


@app.command()
def plot(
    studies: Annotated[
        list[Path],
        typer.Argument(
            metavar="STUDY...",
            help="Studies written by `wheelflat sweep` (.nc or .zarr); several are drawn together, a curve each.",
        ),
    ],
    out: Annotated[Path | None, typer.Option(help="Folder for the PNG files (default: beside the study).")] = None,
    metric: Annotated[
        list[str] | None,
        typer.Option(help="Metrics, by study or JSON name (default: peak and dynamic force, acceleration, loss)."),
    ] = None,
    x: Annotated[
        str | None, typer.Option("--x", help="Swept axis on the horizontal axis (default: speed, else the first).")
    ] = None,
    threshold: Annotated[
        list[str] | None,
        typer.Option(
            metavar="METRIC=VALUE",
            help="A threshold line on one metric, in the plot's unit (kN, kN m, MPa, ms, m/s^2) or with its own: "
            "contact_force_max=350, 'rail_foot_stress_max=120 MPa' (repeatable); a plain number is kN, drawn on "
            "the forces only.",
        ),
    ] = None,
    fmt: Annotated[str, typer.Option("--format", help="The figures' file format: png, pdf or svg.")] = "png",
) -> None:
    """Draw a study: each metric against one swept axis, a curve per other value; heat maps for two axes."""
    from ..study.plots import combine_studies, plot_study
    from ..study.sweep import open_study

    opened = []
    try:
        for path in studies:
            opened.append(open_study(path))
        stems = [p.stem for p in studies]
        if len(set(stems)) != len(stems):
            stems = [str(p) for p in studies]
        ds = opened[0] if len(opened) == 1 else combine_studies(opened, stems)
        stem = studies[0].stem if len(studies) == 1 else "_".join(p.stem for p in studies)
        paths = plot_study(ds, out or studies[0].parent, stem=stem, metrics=metric, x=x, thresholds=threshold,
                           fmt=fmt)  # fmt: skip
    finally:
        for d in opened:
            d.close()
    for p in paths:
        print(f"wrote {p}")

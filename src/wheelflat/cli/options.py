"""The options that several commands share, each defined once: the case's parameters and window, and the
instruments' places."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from .app import UserError

SET_HELP = (
    "Any scalar parameter by name or short name, SI units or a value with its unit: wagon.Mc=8000, "
    "contact.kH='1120 MN/m' (repeatable; `wheelflat presets` lists the names)."
)


#: the options `run` and `limit` share: their case's parameters and window
SetOption = Annotated[list[str] | None, typer.Option("--set", metavar="NAME=VALUE", help=SET_HELP)]


SpecOption = Annotated[
    Path | None, typer.Option(help="TOML parameter file: [wagon], [track], [contact], [solver] tables.")
]


RevolutionsOption = Annotated[float | None, typer.Option(help="Simulated window [wheel revolutions] [default: 2].")]


WildCribsOption = Annotated[int, typer.Option(help="The detector's instrumented cribs, a sleeper spacing apart.")]


def positions(text: str, name: str = "--at") -> list[float]:
    """``--at 0,0.3,1.2``: track positions [m] (``name``: the option's, for messages)."""
    values = []
    for item in text.split(","):
        try:
            values.append(float(item))
        except ValueError:
            raise UserError(
                f"{name} = {text!r}: {item.strip()!r} is not a number (track positions [m], comma-separated)"
            ) from None
    if not values or not all(math.isfinite(v) for v in values):
        raise UserError(f"{name} = {text!r}: give finite track positions [m], comma-separated")
    return values


WagonOption = Annotated[str | None, typer.Option(help="Wagon preset (see `wheelflat presets`) [default: esx-loaded].")]
TrackOption = Annotated[
    str | None, typer.Option(help="Track preset (see `wheelflat presets`) [default: ballasted-concrete].")
]
FlatDepthOption = Annotated[
    float | None, typer.Option(help="Flat depth e [mm] [default: 0.2]; a new flat's follows from its length.")
]
FlatLengthOption = Annotated[float | None, typer.Option(help="Flat length 2l [mm] (a new flat's chord) [default: 60].")]
ContactOption = Annotated[str | None, typer.Option(help="Contact law: linear (Eq. 8) or hertz [default: linear].")]
SuspensionOption = Annotated[
    str | None,
    typer.Option(
        help="Friction element: coulomb (the paper's rigid one) or link (friction through a series stiffness, "
        "--set wagon.ks [N/m]) [default: the preset's, coulomb]."
    ),
]
DtOption = Annotated[float | None, typer.Option(help="Time step [s] [default: 1e-5].")]
SolverOption = Annotated[str, typer.Option(help="fast (compiled, default) or reference (direct convolution).")]

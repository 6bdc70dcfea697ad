"""``wheelflat limit``: the highest speed at which a quantity stays below a threshold."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from .app import UserError, app, work_done
from .case import case_from_options, flat_from_options
from .options import (
    ContactOption,
    FlatDepthOption,
    FlatLengthOption,
    RevolutionsOption,
    SetOption,
    SpecOption,
    TrackOption,
    WagonOption,
)


@app.command()
def limit(
    ctx: typer.Context,
    threshold: Annotated[
        float,
        typer.Option(help="The threshold, in the quantity's unit: kN (forces), kN m (moment), MPa (stresses), m/s^2."),
    ],
    quantity: Annotated[
        str,
        typer.Option(
            help="contact_force_max, dynamic_force_max, rail_bending_moment_max, rail_seat_load_max, "
            "rail_foot_stress_max, rail_head_compression_max or carbody_acceleration_max."
        ),
    ] = "contact_force_max",
    speed: Annotated[str, typer.Option(help="Speed range MIN:MAX [km/h].")] = "10:120",
    step: Annotated[float, typer.Option(help="The grid's step over the range [km/h].")] = 5.0,
    resolution: Annotated[float, typer.Option(help="Width of the final bracket [km/h].")] = 0.5,
    wagon: WagonOption = None,
    track: TrackOption = None,
    flat_depth: FlatDepthOption = None,
    flat_length: FlatLengthOption = None,
    flat_shape: Annotated[str, typer.Option(help="cosine (the paper's), new or rounded.")] = "cosine",
    contact: ContactOption = None,
    set_: SetOption = None,
    spec: SpecOption = None,
    revolutions: RevolutionsOption = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout.")] = False,
    plot_to: Annotated[
        Path | None, typer.Option("--plot", help="Write the curve, the threshold and the limit to this PNG file.")
    ] = None,
) -> None:
    """The highest speed in a range at which a quantity stays below a threshold at every speed up to it."""
    from ..study.limit import LIMIT_QUANTITIES, limit_quantity, speed_limit

    key = limit_quantity(quantity)
    lo, sep, hi = speed.partition(":")
    try:
        v_min, v_max = float(lo), float(hi)
    except ValueError:
        raise UserError(f"--speed = {speed!r}: give a range MIN:MAX [km/h], e.g. 10:120") from None
    if not (sep and 0 < v_min < v_max and math.isfinite(v_max)):
        raise UserError(f"--speed = {speed!r}: give a range MIN:MAX [km/h] with 0 < MIN < MAX")
    if not (math.isfinite(step) and 0 < step <= v_max - v_min):
        raise UserError(f"--step = {step:g} km/h: a step above 0 and within the range ({v_max - v_min:g} km/h)")
    case, settings = case_from_options(
        spec, set_, wagon=wagon, track=track, contact=contact, speed_kmh=v_min,
        flats=lambda radius: [flat_from_options(flat_shape, flat_depth, flat_length, None, radius)],
        revolutions=revolutions,
    )  # fmt: skip
    n = int(math.floor((v_max - v_min) / step + 1e-9))
    grid = [(v_min + i * step) / 3.6 for i in range(n + 1)]
    if grid[-1] < v_max / 3.6 - 1e-12:
        grid.append(v_max / 3.6)
    factor = LIMIT_QUANTITIES[key][1]
    found = speed_limit(case, settings, key, threshold * factor, grid, resolution / 3.6)
    files = []
    if plot_to is not None:
        from ..outputs.plots import save_figure

        save_figure(found.plot(), plot_to)
        files.append(str(plot_to))
    work_done(ctx)
    if as_json:
        print(json.dumps(found.to_dict() | {"files": files}))
        return
    unit = found.threshold_unit
    if found.speed_limit_km_h is None:
        print(f"{key} reaches {threshold:g} {unit} already at {v_min:g} km/h, the range's lowest speed")
    elif not found.reached:
        print(f"{key} stays below {threshold:g} {unit} over the whole range: up to {v_max:g} km/h")
    else:
        print(
            f"speed limit {found.speed_limit_km_h:.2f} km/h: {key} stays below {threshold:g} {unit} at every speed "
            f"of the {step:g} km/h grid up to it and reaches it within {found.resolution_km_h:.2g} km/h above"
        )
    for f in files:
        print(f"  wrote {f}")

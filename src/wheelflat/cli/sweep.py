"""``wheelflat sweep``: a parameter study on Dask, resumable."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from .app import PROGRAM_START_METHOD, Interrupted, UserError, app, as_program, work_done
from .options import (
    AllowImplausibleOption,
    DtOption,
    RailBeamOption,
    RevolutionsOption,
    SupportOption,
    SuspensionOption,
    WildCribsOption,
    allow_implausible_here,
    number,
    positions,
)


@app.command()
def sweep(
    ctx: typer.Context,
    out: Annotated[Path, typer.Option(help="Study file: .nc (netCDF) or .zarr.")],
    wagon: Annotated[str | None, typer.Option(help="Wagon presets, comma-separated.")] = None,
    speed: Annotated[
        str | None,
        typer.Option(
            help="Speeds [km/h]: a list 40,80, a range 10:120 (step 10) or 10:120:5; a unit may follow ('10:30 m/s')."
        ),
    ] = None,
    flat_depth: Annotated[str | None, typer.Option(help="Flat depths [mm], list or range.")] = None,
    flat_length: Annotated[str | None, typer.Option(help="Flat lengths [mm], list or range.")] = None,
    flat_shape: Annotated[
        str | None, typer.Option(help="Flat shapes: cosine,new,rounded (a new flat's depth follows its length).")
    ] = None,
    flat_input: Annotated[str | None, typer.Option(help="Flat inputs: raw,trajectory [default: each shape's].")] = None,
    flats: Annotated[
        list[str] | None,
        typer.Option(
            metavar="SHAPE:KEY=VALUE,...",
            help="A flat case, its own shape and sizes [mm], repeatable, an axis of its own (instead of "
            "--flat-shape/--flat-depth/--flat-length): cosine:depth=0.2,length=60, new:length=60, "
            "rounded:depth=0.9,length=100 or rounded:new_length=60,length=100; input=raw|trajectory on any.",
        ),
    ] = None,
    contact: Annotated[str | None, typer.Option(help="Contact laws: linear,hertz.")] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option(
            "--set",
            metavar="NAME=VALUES",
            help="An axis of any scalar parameter, SI: wagon.k=2.0e6,2.57e6 (repeatable).",
        ),
    ] = None,
    spec: Annotated[
        Path | None,
        typer.Option(help="TOML file: [sweep], [sweep.set], and the fixed [wagon], [track], [contact], [solver]."),
    ] = None,
    suspension: SuspensionOption = None,
    track: Annotated[
        str | None,
        typer.Option(
            help="Track presets, comma-separated: several make a track axis (see `wheelflat presets`) "
            "[default: ballasted-concrete]."
        ),
    ] = None,
    rail_beam: RailBeamOption = None,
    support: SupportOption = None,
    revolutions: RevolutionsOption = None,
    dt: DtOption = None,
    workers: Annotated[int | None, typer.Option(help="Local worker processes (default: CPU count).")] = None,
    scheduler: Annotated[
        str | None, typer.Option(help="Existing Dask scheduler tcp://HOST:PORT (or $DASK_SCHEDULER_ADDRESS).")
    ] = None,
    batch_size: Annotated[int | None, typer.Option(help="Cases per task (default: automatic).")] = None,
    start_method: Annotated[
        str | None,
        typer.Option(help="How local workers start: fork (~0.1 s; the default on Linux), spawn or forkserver (~1 s)."),
    ] = None,
    max_cases: Annotated[
        int | None, typer.Option(help="Run a study of more cases than the default limit of 1,000,000.")
    ] = None,
    wait_for_workers: Annotated[
        bool, typer.Option("--wait-for-workers", help="With --scheduler: wait for workers to join, however long.")
    ] = False,
    csv: Annotated[bool, typer.Option("--csv", help="Also write the study as CSV.")] = False,
    rail_metrics: Annotated[
        bool,
        typer.Option(
            "--rail-metrics",
            help="Also make the rail's bending moment, rail-seat load and stresses under the wheels (each case run "
            "with its series: slower) [default: NaN].",
        ),
    ] = False,
    signals: Annotated[
        str | None,
        typer.Option(
            help="Also keep each case's time series, comma-separated: contact_force, axlebox, wild, "
            "rail_acceleration; in <out>.signals.zarr, dimensions the study's axes, wheel, crib or point, and time."
        ),
    ] = None,
    signal_rate: Annotated[
        float, typer.Option(help="The signals' sampling rate [Hz]: the solver's divided by a whole number.")
    ] = 10e3,
    axlebox_cutoff: Annotated[
        float, typer.Option(help="The axlebox accelerometer's cut-off [Hz] (4th-order Butterworth).")
    ] = 2e3,
    wild: Annotated[
        float | None,
        typer.Option(
            help="The wild signal's detector: its first crib [m] (x = 0 where the flat's centre first meets the rail)."
        ),  # fmt: skip
    ] = None,
    wild_cribs: WildCribsOption = 4,
    signal_at: Annotated[
        str | None,
        typer.Option(help="The rail_acceleration signal's accelerometers: track positions, comma-separated [m]."),
    ] = None,
    rail_cutoff: Annotated[
        float, typer.Option(help="The rail accelerometers' cut-off [Hz] (4th-order Butterworth).")
    ] = 3e3,
    force: Annotated[bool, typer.Option("--force", help="Replace an existing study file.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object (counts, files) on stdout.")] = False,
    allow_implausible: AllowImplausibleOption = False,
) -> None:
    """Run a parameter study on Dask; resumable: rerun the same command to finish an interrupted one."""
    allow_implausible_here(ctx, allow_implausible)
    import os

    from ..study.signals import SignalSpec
    from ..study.spec import build_spec
    from ..study.sweep import run_sweep

    signal_spec = None
    if signals is not None:
        names = tuple(n.strip() for n in signals.split(","))
        at = None if signal_at is None else tuple(positions(signal_at, "--signal-at"))
        signal_spec = SignalSpec(names, signal_rate, axlebox_cutoff, wild, wild_cribs, at, rail_cutoff)
    elif wild is not None or signal_at is not None:
        raise UserError(
            f"{'--wild' if wild is not None else '--signal-at'} places an instrument of a signal: add it to --signals"
        )

    remote = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    local_only = [name for name, v in (("--workers", workers), ("--start-method", start_method)) if v is not None]
    if remote and local_only:
        raise UserError(
            f"{' and '.join(local_only)} start local workers and do nothing with the scheduler {remote}: drop them"
        )

    settings: dict[str, Any] = {}
    if revolutions is not None:
        settings["revolutions"] = revolutions
    if dt is not None:
        settings["dt"] = number(dt, "--dt", "s")
    options = {"wagon": wagon, "speed": speed, "flat_depth": flat_depth, "flat_length": flat_length,
               "flat_shape": flat_shape, "flat_input": flat_input, "contact": contact, "flat": flats}  # fmt: skip
    study = build_spec(spec_file=spec, options=options, sets=set_, track=track, settings=settings,
                       suspension=suspension, rail_beam=rail_beam, support=support)  # fmt: skip
    try:
        report = run_sweep(
            study, out, workers=workers, scheduler=scheduler, batch_size=batch_size, csv=csv, force=force,
            start_method=start_method or (PROGRAM_START_METHOD if as_program(ctx) else None),
            wait_for_workers=wait_for_workers, max_cases=max_cases, committing=lambda: work_done(ctx),
            signals=signal_spec, rail_metrics=rail_metrics,
        )  # fmt: skip
    except KeyboardInterrupt:
        from ..study.sweep import CaseStore

        n = len(CaseStore(out).load())
        raise Interrupted(
            f"{n} finished cases are kept in {CaseStore(out).path}; run the same command again to compute the rest"
        ) from None
    work_done(ctx)
    if as_json:
        print(json.dumps(report.to_dict()))
    else:
        print(f"{report.total} cases: {report.computed} computed, {report.reused} already done, {report.seconds:.1f} s")
        for f in report.files:
            print(f"  wrote {f}")

"""Command line: ``wheelflat run | reproduce | presets``. Speaks km/h, mm and kN; SI inside.

Exit codes: 0 success, 2 user error (one line on stderr), 1 internal error (traceback with --debug).
"""

from __future__ import annotations

import errno
import json
import math
import signal
import sys
import traceback
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from . import __version__, presets
from ._signals import INTERRUPTED, from_ctrl_c
from .params import (
    FLAT_INPUTS,
    FLAT_SHAPES,
    AnyFlat,
    Contact,
    EnvironmentFault,
    Flat,
    NewFlat,
    NumericalError,
    ParameterError,
    RoundedFlat,
    SolverSettings,
)

if TYPE_CHECKING:  # pragma: no cover
    from .scenario import Scenario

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


def _as_program(ctx: typer.Context) -> bool:
    """Whether wheelflat runs as the program (:func:`wheelflat.__main__.program`), not in-process."""
    return bool(ctx.obj and ctx.obj.get("program"))


def _work_done(ctx: typer.Context) -> None:
    """A command calls this once its results are written. Run as the program, Ctrl-C is ignored from
    then on, so that a late one neither prints a traceback from the interpreter's shutdown nor turns a
    finished command into an interrupted one; in-process (``main([...])``) nothing changes."""
    if _as_program(ctx):
        signal.signal(signal.SIGINT, signal.SIG_IGN)


class Interrupted(Exception):
    """Ctrl-C, after which the command has said what it kept (the message)."""


def _warning_line(message: Any, category: Any, filename: Any, lineno: Any, file: Any = None, line: Any = None) -> None:
    print(f"warning: {' '.join(str(message).split())}", file=sys.stderr)  # one line, whatever the message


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


def _say_if_long(case: Scenario, settings: SolverSettings, solver: str, metrics_only: bool) -> None:
    """Before a run that would take more than ``LONG_RUN``, say how many steps and about how long (stderr);
    a run that will be refused is refused first (the solvers' own checks), so that nothing is announced."""
    import warnings

    from .checks import LONG_RUN, check_series_memory, duration, run_seconds, steps_per_second
    from .system import compile_system

    with warnings.catch_warnings():  # the run's own compile says them, once
        warnings.simplefilter("ignore")
        steps = compile_system(case, settings).steps  # checks the settings against the case
    if not metrics_only:
        check_series_memory(steps, settings)
    seconds = run_seconds(steps, solver)
    if seconds > LONG_RUN:
        more = "; more where the track's memory takes the direct convolution" if solver == "fast" else ""
        print(f"run: {steps:.3g} time steps: about {duration(seconds)} at {steps_per_second(solver) / 1e6:g} "
              f"M steps/s{more}", file=sys.stderr)  # fmt: skip


def _flat(shape: str, depth_mm: float | None, length_mm: float | None, flat_input: str | None, radius: float,
          angle_deg: float | None = None, profile: Path | None = None,
          new_length_mm: float | None = None) -> AnyFlat:  # fmt: skip
    """The flat of ``wheelflat run``'s options (mm, deg): a new flat's depth is its chord's, and a depth given
    with it that disagrees is refused; a measured profile takes its sizes and angles from its file."""
    if profile is not None and shape not in ("cosine", "profile"):
        raise UserError(f"--flat-profile is a measured profile: it does not go with --flat-shape {shape}")
    if profile is not None:
        shape = "profile"
    if shape not in FLAT_SHAPES:
        raise UserError(f"--flat-shape = {shape!r} is not one of {', '.join(FLAT_SHAPES)}")
    if flat_input is not None and flat_input not in FLAT_INPUTS:
        raise UserError(f"--flat-input = {flat_input!r} is not one of {', '.join(FLAT_INPUTS)}")
    if new_length_mm is not None and shape != "rounded":
        raise UserError("--flat-new-length is the new flat a rounded one wore from: it goes with --flat-shape rounded")
    if shape == "profile":
        given = [n for n, v in (("--flat-depth", depth_mm), ("--flat-length", length_mm), ("--flat-angle", angle_deg))
                 if v is not None]  # fmt: skip
        if profile is None:
            raise UserError("--flat-shape profile needs --flat-profile FILE.csv (the measured wheel)")
        if given:
            raise UserError(f"{', '.join(given)}: a measured profile's sizes and angles are in its file")
        from .profile_csv import read_profile

        return read_profile(profile, radius, input=flat_input or "trajectory")  # type: ignore[arg-type]
    if angle_deg is not None and not 0.0 <= angle_deg < 360.0:
        raise UserError(
            f"--flat-angle = {angle_deg:g} deg is outside [0, 360) deg (the wheel's rotation from the start)"
        )
    length = (60.0 if length_mm is None else length_mm) * 1e-3
    angle = {} if angle_deg is None else {"angle": math.radians(angle_deg)}
    if shape == "new":
        flat: AnyFlat = NewFlat(length=length, input=flat_input or "trajectory", **angle)  # type: ignore[arg-type]
        if depth_mm is not None:
            from .wheel_profile import chord_sagitta

            sagitta = chord_sagitta(radius, length) * 1e3
            if not math.isclose(depth_mm, sagitta, rel_tol=1e-3):
                raise UserError(
                    f"--flat-depth = {depth_mm:g} mm disagrees with a new flat {length * 1e3:g} mm long, whose depth "
                    f"is its chord's, {sagitta:.4g} mm on this wheel (R = {radius * 1e3:g} mm): drop --flat-depth"
                )
        return flat
    if shape == "rounded":
        mode = flat_input or "trajectory"
        if new_length_mm is not None:
            if depth_mm is not None:
                raise UserError("--flat-depth and --flat-new-length: the worn flat keeps the new one's depth; give one")
            return RoundedFlat.worn_from(new_length_mm * 1e-3, length, radius, input=mode, **angle)
        if depth_mm is None:
            raise UserError(
                "--flat-shape rounded needs --flat-depth MM, or --flat-new-length MM (the chord of the new flat it "
                "wore from, whose depth it keeps)"
            )
        return RoundedFlat(depth=depth_mm * 1e-3, length=length, input=mode, **angle)  # type: ignore[arg-type]
    return Flat(depth=(0.2 if depth_mm is None else depth_mm) * 1e-3, length=length,
                input=flat_input or "raw", **angle)  # type: ignore[arg-type]  # fmt: skip


@app.command()
def run(
    ctx: typer.Context,
    wagon: Annotated[
        str | None, typer.Option(help="Wagon preset (see `wheelflat presets`) [default: esx-loaded].")
    ] = None,
    track: Annotated[str | None, typer.Option(help="Track preset [default: ballasted-concrete].")] = None,
    speed: Annotated[float, typer.Option(help="Running speed [km/h].")] = 120.0,
    flat_depth: Annotated[
        float | None, typer.Option(help="Flat depth e [mm] [default: 0.2]; a new flat's follows from its length.")
    ] = None,
    flat_length: Annotated[
        float | None, typer.Option(help="Flat length 2l [mm] (a new flat's chord) [default: 60].")
    ] = None,
    flat_shape: Annotated[
        str,
        typer.Option(
            help="cosine (the paper's 1 - cos flat), new (a chord, as a wheel slide leaves it), rounded (a worn "
            "flat: --flat-depth, or --flat-new-length) or profile (a measured wheel: --flat-profile)."
        ),
    ] = "cosine",
    flat_angle: Annotated[
        list[float] | None,
        typer.Option(
            help="Wheel rotation at which the flat's centre meets the rail [deg] [default: 180]; repeated, as "
            "many flats of this shape and size, the metrics' impacts the first one's."
        ),
    ] = None,
    flat_profile: Annotated[
        Path | None,
        typer.Option(help="Measured wheel profile, CSV: 'angle [deg], depth [mm]' (see wheelflat.profile_csv)."),
    ] = None,
    flat_new_length: Annotated[
        float | None,
        typer.Option(help="Rounded flat: the chord of the new flat it wore from [mm]; its depth is kept."),
    ] = None,
    rail_defect: Annotated[
        list[str] | None,
        typer.Option(
            metavar="KIND:KEY=VALUE,...",
            help="A rail defect, repeatable: joint:angle=10,length=2,at=3 (total angle [mrad], length [m], track "
            "position [m]), dip:depth=0.5,length=50,at=3 (depth [mm], length [mm], position [m]) or "
            "profile:FILE.csv (a measured rail: 'position [m], depth [mm]'); x = 0 where the flat's centre first "
            "meets the rail.",
        ),
    ] = None,
    roughness: Annotated[
        str | None,
        typer.Option(
            metavar="SPECTRUM[:offset=DB,from=M,length=M]",
            help="Random rail roughness, a realisation of iso3095 (the limit of ISO 3095:2013 Fig. 2) shifted by "
            "offset [dB], over from .. from + length [m] of track [default: 0, 20].",
        ),
    ] = None,
    seed: Annotated[int, typer.Option(help="Seed of the roughness realisation: the same seed, the same rail.")] = 0,
    suspension: Annotated[
        str | None,
        typer.Option(
            help="Friction element: coulomb (the paper's rigid one) or link (friction through a series stiffness, "
            "--set wagon.ks=VALUE [N/m]) [default: the preset's, coulomb]."
        ),
    ] = None,
    flat_wheel: Annotated[
        int, typer.Option(help="The wheel with the flats: 1 (leading) or 2 (a two-axle wagon's trailing wheel).")
    ] = 1,
    flat_input: Annotated[
        str | None,
        typer.Option(
            help="raw (the profile at the nominal contact point) or trajectory (the wheel centre's path) "
            "[default: raw for cosine, trajectory for the others]."
        ),
    ] = None,
    contact: Annotated[str | None, typer.Option(help="Contact law: linear (Eq. 8) or hertz [default: linear].")] = None,
    contact_stiffness: Annotated[
        float | None,
        typer.Option(help="Linear contact stiffness kH [MN/m] instead of Eqs. (9)-(10); linear law only."),
    ] = None,
    set_: SetOption = None,
    spec: SpecOption = None,
    revolutions: RevolutionsOption = None,
    dt: Annotated[float | None, typer.Option(help="Time step [s] [default: 1e-5].")] = None,
    solver: Annotated[str, typer.Option(help="fast (compiled, default) or reference (direct convolution).")] = "fast",
    out: Annotated[
        Path | None,
        typer.Option(help="Folder for run.nc and run.json (run.csv with --csv, run.png and flat.png with --plot)."),
    ] = None,
    csv: Annotated[bool, typer.Option("--csv", help="With --out: also write the time series as run.csv.")] = False,
    plot: Annotated[
        bool, typer.Option("--plot", help="With --out: also write run.png and flat.png (the flat, its path, Q).")
    ] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object of metrics on stdout.")] = False,
    metrics_only: Annotated[
        bool, typer.Option("--metrics-only", help="Keep only the metrics (long windows; no --out files).")
    ] = False,
    at: Annotated[
        str | None,
        typer.Option(
            help="Track positions to read the rail at, comma-separated [m]: x = 0 where the flat's centre first "
            "meets the rail, positive in the direction of travel (with --json: points)."
        ),
    ] = None,
    axlebox_cutoff: Annotated[
        float | None,
        typer.Option(
            help="An axlebox accelerometer's cut-off [Hz] (4th-order Butterworth; with --json: "
            "axlebox_acceleration_max_m_s2)."
        ),
    ] = None,
    rail_cutoff: Annotated[
        float | None,
        typer.Option(
            help="Accelerometers on the rail at the --at points, their cut-off [Hz] (4th-order Butterworth; "
            "points gain rail_acceleration_max_m_s2)."
        ),
    ] = None,
    sleepers: Annotated[
        bool,
        typer.Option(
            "--sleepers",
            help="At the --at points also the sleeper's displacement [m] and the load a sleeper puts on the "
            "ballast [N] (points gain sleeper_displacement_max_m and ballast_load_max_N).",
        ),
    ] = False,
    wild: Annotated[
        float | None,
        typer.Option(
            help="A wheel-impact-load detector whose first instrumented crib is centred here [m] (track "
            "positions as --at; with --json: wild)."
        ),
    ] = None,
    wild_cribs: WildCribsOption = 4,
    signal_rate: Annotated[
        float | None,
        typer.Option(
            help="The sensors' sampling rate [Hz] (--axlebox-cutoff, --rail-cutoff, --wild): the solver's divided "
            "by a whole number; default the solver's. Their largest readings are the samples'; in --out, on t_signal."
        ),
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Replace existing run files in --out.")] = False,
) -> None:
    """Simulate one run and print its metrics."""
    from .api import simulate_scenario
    from .paramfile import load_parameters
    from .scenario import Scenario, running_speed

    if (plot or csv) and out is None:
        raise UserError(f"{'--plot' if plot else '--csv'} needs --out DIR to write into")
    if metrics_only and out is not None:
        raise UserError("--metrics-only keeps no time series to write: drop --out or --metrics-only")
    if metrics_only and at is not None:
        raise UserError("--at reads the rail from the run's contact forces, which --metrics-only does not keep")
    if metrics_only and axlebox_cutoff is not None:
        raise UserError("--axlebox-cutoff filters the wheel's acceleration, which --metrics-only does not keep")
    points = None if at is None else _positions(at)
    if metrics_only and wild is not None:
        raise UserError("--wild reads the rail from the run's contact forces, which --metrics-only does not keep")
    if rail_cutoff is not None and points is None:
        raise UserError("--rail-cutoff is the cut-off of accelerometers at the --at points: give --at too")
    if sleepers and points is None:
        raise UserError("--sleepers reads the sleepers and the ballast at the --at points: give --at too")
    if signal_rate is not None and axlebox_cutoff is None and rail_cutoff is None and wild is None:
        raise UserError("--signal-rate is the sensors' sampling rate: give --axlebox-cutoff, --rail-cutoff or --wild")
    if out is not None and not force:
        names = ["run.nc", "run.json"] + ["run.csv"] * csv + ["run.png", "flat.png"] * plot
        existing = [n for n in names if (out / n).exists()]
        if existing:
            raise UserError(f"--out {out} already holds {', '.join(existing)}; add --force to replace them")
    if contact is not None and contact not in ("linear", "hertz"):
        raise UserError(f"--contact = {contact!r} is not one of linear, hertz")
    params = load_parameters(spec, set_)
    law = contact or params.law or "linear"
    if contact_stiffness is not None:
        if law == "hertz":
            raise UserError(
                "--contact-stiffness sets kH of the linear law and does nothing with --contact hertz "
                "(the Hertz law takes CH: --set contact.CH=VALUE [N/m^1.5])"
            )
        params.set("contact.kH", contact_stiffness * 1e6)
    for group, preset in (("wagon", wagon), ("track", track)):
        if preset is not None:  # the command line wins over the file
            params.presets[group] = preset
    if suspension is not None:
        params.changes["wagon"]["suspension"] = suspension
    wagon_ = params.wagon()
    angles: list[float | None] = list(flat_angle) if flat_angle else [None]
    flats = [_flat(flat_shape, flat_depth, flat_length, flat_input, wagon_.wheel_radius, angle, flat_profile,
                   flat_new_length) for angle in angles]  # fmt: skip
    from .rail import parse_rail_defect, parse_roughness

    rail = tuple(parse_rail_defect(text) for text in rail_defect or ())
    if roughness is not None:
        rail += (parse_roughness(roughness, seed),)
    elif seed != 0:
        raise UserError("--seed is the seed of --roughness, which is not given")
    case = Scenario(wagon_, params.track(), params.contact(law), flats[0], running_speed(None, speed),
                    more_flats=tuple(flats[1:]), rail=rail, flat_wheel=flat_wheel)  # fmt: skip
    settings = params.settings(revolutions=revolutions, dt=dt)
    from .instruments import check_instruments

    check_instruments(case, settings, points, rail_cutoff, wild, wild_cribs, axlebox_cutoff, signal_rate)  # first
    if solver in ("fast", "reference"):  # simulate_scenario() refuses another in its own words
        _say_if_long(case, settings, solver=solver, metrics_only=metrics_only)
    res = simulate_scenario(case, settings, solver=solver, metrics_only=metrics_only)
    readings = None
    if points is not None or wild is not None or axlebox_cutoff is not None:
        from .instruments import read_instruments

        readings = read_instruments(res, points, rail_cutoff, wild, wild_cribs, axlebox_cutoff,
                                    with_dataset=out is not None, sleepers=sleepers, rate_hz=signal_rate)  # fmt: skip
    files: list[str] = []
    if out is not None:
        extra = None if readings is None else readings.dataset
        files = [str(p) for p in res.save(out, csv=csv, replace=force, extra=extra)]  # checked as they are written
        if plot:
            from .plots import save_figure

            figures: list[tuple[str, Callable[[], Any]]] = [("run.png", res.plot), ("flat.png", res.plot_flat)]
            if points is not None:
                from .track_plots import plot_points, plot_track_at_impact

                figures += [("points.png", lambda: plot_points(res, points, rail_cutoff)),
                            ("track.png", lambda: plot_track_at_impact(res))]  # fmt: skip
            for name, make in figures:
                save_figure(make(), out / name)
                files.append(str(out / name))
    _work_done(ctx)
    if as_json:
        doc = {**res.metrics, "wheels": res.wheel_metrics, "files": files, "parameters": res.provenance()}
        if readings is not None:
            doc |= readings.to_json()
            readings.wheel_json(doc["wheels"])
        print(json.dumps(doc))
    else:
        print(res.summary())
        for line in [] if readings is None else readings.lines():
            print(line)
        for f in files:
            print(f"  wrote {f}")


def _positions(text: str, name: str = "--at") -> list[float]:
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


@app.command()
def reproduce(
    ctx: typer.Context,
    out: Annotated[Path, typer.Option(help="Folder for fig4..fig8 (.png, .csv) and summary.md.")] = Path("figs"),
    workers: Annotated[
        int | None, typer.Option(help="Processes for the runs (default: 1 for fast, all CPUs for reference).")
    ] = None,
    dt: Annotated[float | None, typer.Option(help="Time step [s] (default 1e-5).")] = None,
    solver: Annotated[str, typer.Option(help="fast (default) or reference.")] = "fast",
    force: Annotated[bool, typer.Option("--force", help="Replace existing figures and data in --out.")] = False,
) -> None:
    """Make the seed paper's Figs. 4-8, their data, and a summary beside the paper's numbers."""
    from .reproduce import OUTPUTS
    from .reproduce import reproduce as make

    existing = [name for name in OUTPUTS if (out / name).exists()]
    if existing and not force:
        raise UserError(f"--out {out} already holds {', '.join(existing[:3])}...; add --force to replace them")
    settings = SolverSettings() if dt is None else SolverSettings(dt=dt)
    for p in make(out, settings=settings, workers=workers, solver=solver):
        print(f"wrote {p}")
    _work_done(ctx)


@app.command()
def sweep(
    ctx: typer.Context,
    out: Annotated[Path, typer.Option(help="Study file: .nc (netCDF) or .zarr.")],
    wagon: Annotated[str | None, typer.Option(help="Wagon presets, comma-separated.")] = None,
    speed: Annotated[str | None, typer.Option(help="Speeds [km/h]: list a,b,c or range start:stop:step.")] = None,
    flat_depth: Annotated[str | None, typer.Option(help="Flat depths [mm], list or range.")] = None,
    flat_length: Annotated[str | None, typer.Option(help="Flat lengths [mm], list or range.")] = None,
    flat_shape: Annotated[
        str | None, typer.Option(help="Flat shapes: cosine,new,rounded (a new flat's depth follows its length).")
    ] = None,
    flat_input: Annotated[str | None, typer.Option(help="Flat inputs: raw,trajectory [default: each shape's].")] = None,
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
    suspension: Annotated[
        str | None,
        typer.Option(
            help="Friction element of every case: coulomb (the paper's rigid one) or link (friction through a series "
            "stiffness, --set wagon.ks=VALUES [N/m]) [default: the preset's, coulomb]."
        ),
    ] = None,
    track: Annotated[str | None, typer.Option(help="Track preset.")] = None,
    revolutions: Annotated[float | None, typer.Option(help="Window [wheel revolutions] of every case.")] = None,
    dt: Annotated[float | None, typer.Option(help="Time step [s].")] = None,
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
) -> None:
    """Run a parameter study on Dask; resumable: rerun the same command to finish an interrupted one."""
    import os

    from .study.signals import SignalSpec
    from .sweep import run_sweep
    from .sweepspec import build_spec

    signal_spec = None
    if signals is not None:
        names = tuple(n.strip() for n in signals.split(","))
        at = None if signal_at is None else tuple(_positions(signal_at, "--signal-at"))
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
        settings["dt"] = dt
    options = {"wagon": wagon, "speed": speed, "flat_depth": flat_depth, "flat_length": flat_length,
               "flat_shape": flat_shape, "flat_input": flat_input, "contact": contact}  # fmt: skip
    study = build_spec(
        spec_file=spec, options=options, sets=set_, track=track, settings=settings, suspension=suspension
    )
    try:
        report = run_sweep(
            study, out, workers=workers, scheduler=scheduler, batch_size=batch_size, csv=csv, force=force,
            start_method=start_method or (PROGRAM_START_METHOD if _as_program(ctx) else None),
            wait_for_workers=wait_for_workers, max_cases=max_cases, committing=lambda: _work_done(ctx),
            signals=signal_spec, rail_metrics=rail_metrics,
        )  # fmt: skip
    except KeyboardInterrupt:
        from .sweep import CaseStore

        n = len(CaseStore(out).load())
        raise Interrupted(
            f"{n} finished cases are kept in {CaseStore(out).path}; run the same command again to compute the rest"
        ) from None
    _work_done(ctx)
    if as_json:
        print(json.dumps(report.to_dict()))
    else:
        print(f"{report.total} cases: {report.computed} computed, {report.reused} already done, {report.seconds:.1f} s")
        for f in report.files:
            print(f"  wrote {f}")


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
    wagon: Annotated[str | None, typer.Option(help="Wagon preset [default: esx-loaded].")] = None,
    track: Annotated[str | None, typer.Option(help="Track preset [default: ballasted-concrete].")] = None,
    flat_depth: Annotated[float | None, typer.Option(help="Flat depth e [mm] [default: 0.2].")] = None,
    flat_length: Annotated[float | None, typer.Option(help="Flat length 2l [mm] [default: 60].")] = None,
    flat_shape: Annotated[str, typer.Option(help="cosine (the paper's), new or rounded.")] = "cosine",
    contact: Annotated[str | None, typer.Option(help="Contact law: linear or hertz [default: linear].")] = None,
    set_: SetOption = None,
    spec: SpecOption = None,
    revolutions: RevolutionsOption = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout.")] = False,
    plot_to: Annotated[
        Path | None, typer.Option("--plot", help="Write the curve, the threshold and the limit to this PNG file.")
    ] = None,
) -> None:
    """The highest speed in a range at which a quantity stays below a threshold at every speed up to it."""
    from .limit import LIMIT_QUANTITIES, limit_quantity, speed_limit
    from .paramfile import load_parameters
    from .scenario import Scenario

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
    params = load_parameters(spec, set_)
    for group, preset in (("wagon", wagon), ("track", track)):
        if preset is not None:
            params.presets[group] = preset
    wagon_ = params.wagon()
    law = contact or params.law or "linear"
    if law not in ("linear", "hertz"):
        raise UserError(f"--contact = {law!r} is not one of linear, hertz")
    flat = _flat(flat_shape, flat_depth, flat_length, None, wagon_.wheel_radius)
    case = Scenario(wagon_, params.track(), params.contact(law), flat, v_min / 3.6)
    settings = params.settings(revolutions=revolutions)
    n = int(math.floor((v_max - v_min) / step + 1e-9))
    grid = [(v_min + i * step) / 3.6 for i in range(n + 1)]
    if grid[-1] < v_max / 3.6 - 1e-12:
        grid.append(v_max / 3.6)
    factor = LIMIT_QUANTITIES[key][1]
    found = speed_limit(case, settings, key, threshold * factor, grid, resolution / 3.6)
    files = []
    if plot_to is not None:
        from .plots import save_figure

        save_figure(found.plot(), plot_to)
        files.append(str(plot_to))
    _work_done(ctx)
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


@app.command()
def plot(
    study: Annotated[Path, typer.Argument(help="A study written by `wheelflat sweep` (.nc or .zarr).")],
    out: Annotated[Path | None, typer.Option(help="Folder for the PNG files (default: beside the study).")] = None,
    metric: Annotated[
        list[str] | None,
        typer.Option(help="Metrics, by study or JSON name (default: peak and dynamic force, acceleration, loss)."),
    ] = None,
    x: Annotated[
        str | None, typer.Option("--x", help="Swept axis on the horizontal axis (default: speed, else the first).")
    ] = None,
    threshold: Annotated[
        list[float] | None,
        typer.Option(help="Horizontal line at this value, in the plot's unit [kN for forces] (repeatable)."),
    ] = None,
) -> None:
    """Draw a study: each metric against one swept axis, a curve per other value; heat maps for two axes."""
    from .plots import plot_study
    from .sweep import open_study

    ds = open_study(study)
    try:
        paths = plot_study(ds, out or study.parent, stem=study.stem, metrics=metric, x=x, thresholds=threshold)
    finally:
        ds.close()
    for p in paths:
        print(f"wrote {p}")


@app.command(name="presets")
def list_presets() -> None:
    """List wagon and track presets with their values, units, short names and sources."""
    from .registry import PARAMETERS

    for group, title, table in (("wagon", "wagons", presets.WAGONS), ("track", "tracks", presets.TRACKS)):
        print(f"{title}:")
        for name, factory in table.items():
            obj = factory()
            print(f"  {name}  ({obj.source})")
            for key, value in obj.to_dict().items():
                if key in ("name", "source"):
                    continue
                p = PARAMETERS[f"{group}.{key}"]
                unit = "" if p.unit == "-" else f" {p.unit}"
                print(f"      {key} ({p.alias}) = {value:g}{unit}".ljust(52) + f"  {p.meaning}")
    c = Contact()
    ch = PARAMETERS["contact.hertz_constant"]
    print("contact (default):")
    print(f"      law = {c.law} (linear, Eq. 8, or hertz)")
    print(f"      hertz_constant ({ch.alias}) = {c.hertz_constant:g} {ch.unit}".ljust(52) + "  seed paper, Sect. 3")
    print("      stiffness (kH) = from Eqs. (9)-(10), kH = Qo / delta_o [N/m]; linear law only")
    print("values are SI; --set takes the field or the short name (wagon.Mc=8000) and accepts units ('8 t').")


#: options whose value is one number
NUMBER_OPTIONS = ("--speed", "--flat-depth", "--flat-length", "--contact-stiffness", "--revolutions", "--dt",
                  "--workers", "--batch-size", "--threshold")  # fmt: skip


def _refuse_odd_numbers(args: list[str]) -> None:
    """Refuse what the parser would misread: Python's float() takes ``1_20`` as 120, and an empty ``--out``
    would be the current folder."""
    for i, arg in enumerate(args):
        option, eq, value = arg.partition("=")
        if not eq:
            value = args[i + 1] if i + 1 < len(args) else ""
        if option in NUMBER_OPTIONS and "_" in value:
            raise UserError(
                f"{option} = {value!r}: write the number without '_' (did you mean {value.replace('_', '')}?)"
            )
        if option == "--out" and (eq or i + 1 < len(args)) and not value.strip():
            raise UserError("--out is empty: give the folder or file to write")


#: operating-system errors that are the environment's, not a bug of ours
ENVIRONMENT_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM, errno.EMFILE, errno.ENOMEM}


def _internal_error(e: BaseException, debug: bool) -> int:
    if debug:
        traceback.print_exception(e)
    print(
        f"internal error: {type(e).__name__}: {e} (wheelflat {__version__}; rerun with --debug for the "
        "traceback and please report it)",
        file=sys.stderr,
    )
    return 1


def main(argv: list[str] | None = None, *, program: bool = False) -> int:
    """The command line on ``argv`` (default ``sys.argv[1:]``); returns the exit code.

    ``program`` says that wheelflat runs as the program (:func:`wheelflat.__main__.program`) and owns its
    process: ``sweep`` then forks its local workers on Linux, and Ctrl-C after a command's work is done
    is ignored. In-process callers (tests, scripts) leave it False."""
    args = sys.argv[1:] if argv is None else list(argv)
    try:
        _refuse_odd_numbers(args)
    except UserError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    debug = "--debug" in args
    if debug:  # taken anywhere on the line, before or after the subcommand
        args = [a for a in args if a != "--debug"]
    warnings.showwarning = _warning_line
    interrupted = "interrupted; files being written were left as they were"
    try:
        rv = app(args=args, prog_name="wheelflat", standalone_mode=False, obj={"program": program})
        if rv == INTERRUPTED:  # typer turns Ctrl-C in a command into typer.Exit(130), returned here
            print(interrupted, file=sys.stderr)
        if isinstance(rv, int) and rv:  # typer.Exit(code) comes back as the return value here
            return rv
    except typer.Exit as e:
        return int(e.exit_code or 0)
    except Interrupted as e:
        print(f"interrupted: {e}", file=sys.stderr)
        return INTERRUPTED
    except (typer.Abort, KeyboardInterrupt):
        print(interrupted, file=sys.stderr)
        return INTERRUPTED
    except (ParameterError, UserError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except EnvironmentFault as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except NumericalError as e:
        print(f"error: {e}; no results were written (try a smaller --dt)", file=sys.stderr)
        return 1
    except OSError as e:
        if e.filename is not None:
            print(f"error: cannot write or read {e.filename}: {e.strerror}", file=sys.stderr)
            return 2
        if e.errno in ENVIRONMENT_ERRNOS:  # the machine's fault, said as such
            print(f"error: {e.strerror or e}", file=sys.stderr)
            return 2
        return _internal_error(e, debug)
    except Exception as e:
        exit_code = getattr(e, "exit_code", None)
        if hasattr(e, "format_message") and isinstance(exit_code, int):
            # a usage error found by the command-line parser (typer / click)
            message = e.format_message()
            if message:
                print(f"error: {message}", file=sys.stderr)
            return exit_code
        if from_ctrl_c(e):
            print(interrupted, file=sys.stderr)
            return INTERRUPTED
        return _internal_error(e, debug)
    return 0

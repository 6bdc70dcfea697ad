"""The entry point for notebooks and scripts: :func:`simulate`."""

from __future__ import annotations

import contextlib

from .inputs.rail import AnyRailDefect
from .model.scenario import Scenario, expect_type, running_speed
from .model.system import System, compile_system
from .outputs.result import Result
from .params.parameters import DEFAULT_CONTACT_LAW, AnyFlat, Contact, ParameterError, SolverSettings, Track, Wagon
from .params.registry import allow_implausible as allowing_implausible
from .solve import reference as _reference
from .track.continuous import GreenFunction

__all__ = ["SOLVERS", "running_speed", "simulate", "simulate_scenario"]

SOLVERS = ("fast", "reference")


def simulate(
    *,
    wagon: str | Wagon = "esx-loaded",
    track: str | Track = "ballasted-concrete",
    speed: float | str | None = None,
    speed_kmh: float | None = None,
    flat: AnyFlat | tuple[AnyFlat, ...] | list[AnyFlat] | None = None,
    contact: str | Contact = DEFAULT_CONTACT_LAW,
    settings: SolverSettings | None = None,
    dt: float | None = None,
    revolutions: float | None = None,
    solver: str = "fast",
    metrics_only: bool = False,
    green: GreenFunction | None = None,
    rail: tuple[AnyRailDefect, ...] | list[AnyRailDefect] = (),
    allow_implausible: bool = False,
) -> Result:
    """Simulate a wagon with a wheel flat running on the track; SI units throughout.

    Parameters
    ----------
    wagon : preset name (``wheelflat.presets.WAGONS``) or a :class:`Wagon`
    track : preset name (``wheelflat.presets.TRACKS``) or a :class:`Track`
    speed : running speed V [m/s] (120 km/h = 33.3 m/s; default 120 km/h), or a string with its unit,
        ``"100 km/h"`` or ``"27.8 m/s"``; a plain number above 60 m/s (216 km/h) is refused as a likely
        km/h (see :func:`running_speed`)
    speed_kmh : the running speed in km/h instead of ``speed`` [km/h]
    flat : the flat, default ``Flat()``: the paper's, depth 0.2 mm, length 60 mm; or ``NewFlat(length=...)``,
        a chord as a wheel slide leaves it (its depth set by the wheel); ``RoundedFlat(depth=..., length=...)``,
        a worn one; ``ProfileFlat`` (a measured wheel, :func:`wheelflat.inputs.profile_csv.read_profile`); each with
        ``input="raw"`` or ``"trajectory"`` (the wheel centre's path over it, the default of every shape but
        the paper's) and, but the profile, an ``angle`` [rad] at which it meets the rail (default pi); or a
        list of flats on the wheel, the metrics' impacts the first one's
    contact : ``"hertz"`` (the default: Q = CH delta^(3/2)), ``"linear"`` (the paper's linearised spring, Eq. 8)
        or a :class:`Contact`
    settings : solver settings; ``dt`` [s] and ``revolutions`` [-] override single fields of it
    solver : ``"fast"`` (compiled, recursive track memory; the default) or ``"reference"`` (the short,
        direct solver that the fast one is tested against)
    metrics_only : keep only the metrics, not the time series (fast solver; memory independent of the window)
    green : for the reference solver, a precomputed Green's function for this (track, speed, dt)
    rail : rail defects at their track positions (:mod:`wheelflat.inputs.rail`; x = 0 where the flat's centre first
        meets the rail), their inputs adding to the flat's
    allow_implausible : take a value outside its plausible range that is physically possible, with one warning
        naming it, recorded in the result's provenance (``implausible``); parameter objects made before the call
        are made within :func:`wheelflat.params.registry.allow_implausible` instead

    Returns
    -------
    Result with ``.metrics``, ``.to_dataset()``, ``.to_dataframe()``, ``.plot()``, ``.save()``

    Examples
    --------
    >>> import wheelflat
    >>> res = wheelflat.simulate(speed_kmh=120, revolutions=0.6)
    >>> round(res.metrics["contact_force_max_N"] / 1e3)  # the Hertz law, the default
    172
    >>> paper = wheelflat.simulate(speed_kmh=120, revolutions=0.6, contact="linear")
    >>> round(paper.metrics["contact_force_max_N"] / 1e3)  # the paper's Eq. 8 (its Fig. 7a: 169 kN)
    167
    """
    if solver not in SOLVERS:
        raise ParameterError(f"solver = {solver!r} is not one of {', '.join(SOLVERS)}")
    with allowing_implausible() if allow_implausible else contextlib.nullcontext():
        scenario = Scenario.build(wagon=wagon, track=track, contact=contact, flat=flat, speed=speed,
                                  speed_kmh=speed_kmh, rail=rail)  # fmt: skip
        expect_type("settings", settings, (SolverSettings, type(None)), "a SolverSettings")
        s = SolverSettings() if settings is None else settings
        if dt is not None:
            s = s.replace(dt=dt)
        if revolutions is not None:
            s = s.replace(revolutions=revolutions)
        return simulate_scenario(scenario, s, solver=solver, metrics_only=metrics_only, green=green)


def simulate_scenario(
    scenario: Scenario,
    settings: SolverSettings,
    *,
    solver: str = "fast",
    metrics_only: bool = False,
    green: GreenFunction | None = None,
) -> Result:
    """Simulate a built :class:`wheelflat.model.scenario.Scenario` with these settings (see :func:`simulate`)."""
    check_solver(solver, metrics_only)  # before the compile's work
    return simulate_system(compile_system(scenario, settings), solver=solver, metrics_only=metrics_only, green=green)


def simulate_system(
    system: System, *, solver: str = "fast", metrics_only: bool = False, green: GreenFunction | None = None
) -> Result:
    """March a compiled system (:func:`wheelflat.model.system.compile_system`) with ``solver`` and wrap it as a
    :class:`Result`: for a caller that compiled it already (the command line, which checks and announces the run
    from it first), so that it is compiled once (see :func:`simulate`)."""
    check_solver(solver, metrics_only)
    if solver == "fast":
        from .solve.fast import solve_system

        if green is not None:
            raise ParameterError("green= is for solver='reference'; the fast solver caches its own track kernel")
        series = solve_system(system, keep_series=not metrics_only)
    else:
        if metrics_only:
            raise ParameterError("metrics_only=True needs solver='fast'")
        series = _reference.solve_system(system, green=green)
    metrics = series.pop("metrics")
    return Result.of(system, series, solver=solver, accumulated=metrics)


def check_solver(solver: str, metrics_only: bool) -> None:
    """Refuse a solver we do not have, or a ``metrics_only`` that is not a bool, in one line."""
    expect_type("metrics_only", metrics_only, (bool,), "True or False")
    if solver not in SOLVERS:
        raise ParameterError(f"solver = {solver!r} is not one of {', '.join(SOLVERS)}")

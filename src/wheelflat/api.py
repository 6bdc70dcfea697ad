"""The entry point for notebooks and scripts: :func:`simulate`."""

from __future__ import annotations

from . import presets
from .contact import linear_stiffness
from .params import Contact, Flat, ParameterError, SolverSettings, Track, Wagon
from .results import Result
from .solver import solve_reference
from .track import GreenFunction

SOLVERS = ("fast", "reference")
#: a plain number above this is refused as a speed in m/s: 60 m/s is 216 km/h, faster than freight wagons
#: run, while 60-150 is where speeds in km/h lie; a speed with its unit is taken as it says [m/s]
UNTAGGED_SPEED_LIMIT = 60.0
_SPEED_UNITS = {"m/s": 1.0, "km/h": 1 / 3.6}


def _expect(name: str, value: object, types: tuple[type, ...], what: str) -> None:
    """Refuse an argument of the wrong type in one line naming it (not an AttributeError from deep inside)."""
    if not isinstance(value, types) or (bool not in types and isinstance(value, bool)):
        raise ParameterError(f"{name} = {value!r} ({type(value).__name__}) is not {what}")


def running_speed(speed: float | str | None = None, speed_kmh: float | None = None) -> float:
    """The running speed [m/s] from ``speed`` (m/s, or a string with its unit: ``"100 km/h"``, ``"27.8 m/s"``)
    or ``speed_kmh`` [km/h]; default 120 km/h.

    A plain number above :data:`UNTAGGED_SPEED_LIMIT` (60 m/s = 216 km/h) is refused: such a number is
    far more likely a speed in km/h than a freight wagon at over 216 km/h. Say the unit to mean m/s.
    """
    if speed_kmh is not None:
        if speed is not None:
            raise ParameterError(f"speed = {speed!r} and speed_kmh = {speed_kmh!r}: give one of them")
        if isinstance(speed_kmh, bool) or not isinstance(speed_kmh, int | float):
            raise ParameterError(f"speed_kmh = {speed_kmh!r} is not a number (expected km/h)")
        return float(speed_kmh) / 3.6
    if speed is None:
        return 120.0 / 3.6
    if isinstance(speed, str):
        number, _, unit = speed.strip().partition(" ")
        factor = _SPEED_UNITS.get(unit.strip().replace(" ", ""))
        try:
            value = float(number)
        except ValueError:
            value = None
        if factor is None or value is None:
            raise ParameterError(f"speed = {speed!r}: give a number [m/s] or a string like '100 km/h' or '27.8 m/s'")
        return value * factor
    if isinstance(speed, bool) or not isinstance(speed, int | float):
        raise ParameterError(f"speed = {speed!r} is not a number (expected m/s)")
    if speed > UNTAGGED_SPEED_LIMIT:
        raise ParameterError(
            f"speed = {speed:g} m/s is {speed * 3.6:g} km/h; did you give km/h? The API takes m/s, and a plain "
            f"number above {UNTAGGED_SPEED_LIMIT:g} m/s ({UNTAGGED_SPEED_LIMIT * 3.6:g} km/h) is refused: pass "
            f"speed_kmh={speed:g} for {speed:g} km/h, or speed='{speed:g} m/s' if you mean m/s"
        )
    return float(speed)


def simulate(
    *,
    wagon: str | Wagon = "esx-loaded",
    track: str | Track = "ballasted-concrete",
    speed: float | str | None = None,
    speed_kmh: float | None = None,
    flat: Flat | None = None,
    contact: str | Contact = "linear",
    settings: SolverSettings | None = None,
    dt: float | None = None,
    revolutions: float | None = None,
    solver: str = "fast",
    metrics_only: bool = False,
    green: GreenFunction | None = None,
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
    flat : the flat, default ``Flat()``: depth 0.2 mm, length 60 mm
    contact : ``"linear"``, ``"hertz"`` or a :class:`Contact`
    settings : solver settings; ``dt`` [s] and ``revolutions`` [-] override single fields of it
    solver : ``"fast"`` (compiled, recursive track memory; the default) or ``"reference"`` (the short,
        direct solver that the fast one is tested against)
    metrics_only : keep only the metrics, not the time series (fast solver; memory independent of the window)
    green : for the reference solver, a precomputed Green's function for this (track, speed, dt)

    Returns
    -------
    Result with ``.metrics``, ``.to_dataset()``, ``.to_dataframe()``, ``.plot()``, ``.save()``

    Examples
    --------
    >>> import wheelflat
    >>> res = wheelflat.simulate(speed_kmh=120, revolutions=0.6)
    >>> round(res.metrics["contact_force_max_N"] / 1e3)
    167
    """
    if solver not in SOLVERS:
        raise ParameterError(f"solver = {solver!r} is not one of {', '.join(SOLVERS)}")
    V = running_speed(speed, speed_kmh)
    _expect("wagon", wagon, (str, Wagon), "a preset name or a Wagon")
    _expect("track", track, (str, Track), "a preset name or a Track")
    _expect("contact", contact, (str, Contact), "'linear', 'hertz' or a Contact")
    _expect("flat", flat, (Flat, type(None)), "a Flat")
    _expect("settings", settings, (SolverSettings, type(None)), "a SolverSettings")
    _expect("metrics_only", metrics_only, (bool,), "True or False")
    w = presets.wagon(wagon) if isinstance(wagon, str) else wagon
    tr = presets.track(track) if isinstance(track, str) else track
    c = Contact(law=contact) if isinstance(contact, str) else contact  # type: ignore[arg-type]
    f = Flat() if flat is None else flat
    s = SolverSettings() if settings is None else settings
    if dt is not None:
        s = s.replace(dt=dt)
    if revolutions is not None:
        s = s.replace(revolutions=revolutions)
    if solver == "fast":
        from .fast import solve_fast

        if green is not None:
            raise ParameterError("green= is for solver='reference'; the fast solver caches its own track kernel")
        series = solve_fast(wagon=w, track=tr, contact=c, flat=f, speed=V, settings=s, keep_series=not metrics_only)
    else:
        if metrics_only:
            raise ParameterError("metrics_only=True needs solver='fast'")
        series = solve_reference(wagon=w, track=tr, contact=c, flat=f, speed=V, settings=s, green=green)
    metrics = series.pop("metrics")
    return Result(
        wagon=w,
        track=tr,
        contact=c,
        flat=f,
        speed=V,
        settings=s,
        contact_stiffness=linear_stiffness(w.static_load, c),
        series=series,
        solver=solver,
        accumulated=metrics,
    )

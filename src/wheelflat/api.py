"""The entry point for notebooks and scripts: :func:`simulate`."""

from __future__ import annotations

from . import presets
from .contact import linear_stiffness
from .params import Contact, Flat, ParameterError, SolverSettings, Track, Wagon
from .results import Result
from .solver import solve_reference
from .track import GreenFunction

SOLVERS = ("fast", "reference")


def simulate(
    *,
    wagon: str | Wagon = "esx-loaded",
    track: str | Track = "ballasted-concrete",
    speed: float = 120.0 / 3.6,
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
    speed : running speed V [m/s] (120 km/h = 33.3 m/s)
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
    >>> res = wheelflat.simulate(speed=120 / 3.6, revolutions=0.6)
    >>> round(res.metrics["contact_force_max_N"] / 1e3)
    167
    """
    if solver not in SOLVERS:
        raise ParameterError(f"solver = {solver!r} is not one of {', '.join(SOLVERS)}")
    w = presets.wagon(wagon) if isinstance(wagon, str) else wagon
    tr = presets.track(track) if isinstance(track, str) else track
    c = Contact(law=contact) if isinstance(contact, str) else contact  # type: ignore[arg-type]
    f = Flat() if flat is None else flat
    s = SolverSettings() if settings is None else settings
    if dt is not None:
        s = s.replace(dt=dt)
    if revolutions is not None:
        s = s.replace(revolutions=revolutions)
    metrics: dict[str, object] | None = None
    if solver == "fast":
        from .fast import solve_fast

        if green is not None:
            raise ParameterError("green= is for solver='reference'; the fast solver caches its own track kernel")
        series = solve_fast(wagon=w, track=tr, contact=c, flat=f, speed=speed, settings=s, keep_series=not metrics_only)
        metrics = series.pop("metrics")
        if not metrics_only:
            metrics = None  # computed from the series, like the reference solver's
    else:
        if metrics_only:
            raise ParameterError("metrics_only=True needs solver='fast'")
        series = solve_reference(wagon=w, track=tr, contact=c, flat=f, speed=speed, settings=s, green=green)
    return Result(
        wagon=w,
        track=tr,
        contact=c,
        flat=f,
        speed=float(speed),
        settings=s,
        contact_stiffness=linear_stiffness(w.static_load, c),
        series=series,
        solver=solver,
        accumulated=metrics,
    )

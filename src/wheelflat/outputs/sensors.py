"""Instruments as they measure (issue 16): accelerometers on the axlebox and on the rail, band-limited like real
ones.

An accelerometer on the axlebox reads the wheel's vertical acceleration through its own and its conditioning's
low-pass response; modelled here as a Butterworth low-pass filter of ``order`` with the cut-off ``cutoff_hz``
[Hz] (-3 dB there), applied causally as the analogue anti-aliasing filter of a data logger is (its phase lag
included, not a zero-phase smoothing), then sampled at ``rate_hz``: the solver's rate, or an integer fraction of
it. The quarter wagon's wheel is the unsprung mass under the suspension, so its acceleration is the
axlebox's; the two-axle wagon's are each wheel's (wheel 1 leading). An accelerometer fixed to the rail at a
track position reads the rail's acceleration there as the wagon passes (:mod:`wheelflat.outputs.points`, the
quantity ``acceleration``), through the same filter.

Reference: S. Butterworth, On the theory of filter amplifiers, *Wireless Engineer* 7 (1930) 536-541: the
gain ``|H(f)| = 1 / sqrt(1 + (f / f_c)^(2 n))``. The filter here is its digital twin at the solver's rate (the
bilinear transform, the cut-off pre-warped): the same gain at the warped ratio ``tan(pi f dt) / tan(pi f_c
dt)``, 2 % below the analogue's at 4 f_c for dt = 10 us (:mod:`wheelflat.outputs.lowpass`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params.parameters import ParameterError, Track

if TYPE_CHECKING:
    from .run import Run


def sampling(dt: float, rate_hz: float | None, name: str = "rate_hz") -> int:
    """Every how many of the solver's steps [s] a signal sampled at ``rate_hz`` [Hz] takes one (1: the solver's
    own rate); refused unless the rate is the solver's divided by a whole number (``name``: the rate's, for the
    message)."""
    solver_rate = 1.0 / dt
    if rate_hz is None:
        return 1
    if not (np.isfinite(rate_hz) and 0 < rate_hz <= solver_rate * (1 + 1e-9)):
        raise ParameterError(
            f"{name} = {rate_hz!r} Hz: a sampling rate above 0 and at most the solver's, {solver_rate:g} Hz"
        )
    every = round(solver_rate / rate_hz)
    if abs(solver_rate / every - rate_hz) > 1e-9 * rate_hz:
        raise ParameterError(
            f"{name} = {rate_hz:g} Hz is not the solver's {solver_rate:g} Hz divided by a whole number: take "
            f"{solver_rate / every:g} or {solver_rate / (every + 1):g} Hz"
        )
    return every


def check_filter(
    dt: float, cutoff_hz: float, order: int = 4, rate_hz: float | None = None, name: str = "cutoff_hz",
    rate_name: str = "rate_hz",
) -> int:  # fmt: skip
    """Refuse (one line) a filter that :func:`band_limited` could not apply at the solver's step ``dt`` [s]: an
    order outside 1-10, a rate ``rate_name`` not a whole fraction of the solver's, a cut-off ``name`` [Hz] not
    below the sampled signal's Nyquist frequency. Returns every how many steps the output takes one
    (:func:`sampling`)."""
    every = sampling(dt, rate_hz, rate_name)
    nyquist = 0.5 / (dt * every)
    if isinstance(order, bool) or not isinstance(order, int) or not 1 <= order <= 10:
        raise ParameterError(f"order = {order!r}: a filter order is a whole number from 1 to 10")
    if not (np.isfinite(cutoff_hz) and 0 < cutoff_hz < nyquist):
        raise ParameterError(
            f"{name} = {cutoff_hz:g} Hz is not below the Nyquist frequency of the sampled signal, {nyquist:g} Hz "
            "(half its rate): give a lower cut-off or a higher rate"
        )
    return every


def band_limited(
    signal: ArrayLike, dt: float, cutoff_hz: float, order: int = 4, rate_hz: float | None = None,
    name: str = "cutoff_hz",
) -> NDArray:  # fmt: skip
    """``signal`` sampled every ``dt`` [s] through a causal Butterworth low-pass (module docstring), then taken
    at ``rate_hz`` [Hz] (default the input's). The last axis is time. The cut-off must be below the output's
    Nyquist frequency, ``rate / 2``: above it the filter would not keep the sampled signal free of aliases
    (``name`` is the cut-off's name in that message)."""
    from .lowpass import butterworth_sections, lowpass

    every = check_filter(dt, cutoff_hz, order, rate_hz, name)
    filtered = lowpass(signal, butterworth_sections(order, float(cutoff_hz), 1.0 / dt))
    return np.asarray(filtered[..., ::every])


def axlebox_acceleration(
    result: Run, cutoff_hz: float, order: int = 4, rate_hz: float | None = None
) -> tuple[NDArray, NDArray]:
    """What an axlebox accelerometer reads through the run: ``(t [s], a [m/s^2])``, ``a[w, i]`` each wheel's
    vertical acceleration (down positive, as the model's) band-limited and sampled (:func:`band_limited`).
    Needs the run's series."""
    if not result.series:
        raise ParameterError("the axlebox acceleration needs the run's series: run it without metrics_only")
    aw = np.atleast_2d(result.series["aw"])
    t = np.asarray(result.series["t"])
    every = sampling(result.settings.dt, rate_hz)
    return t[::every], band_limited(aw, result.settings.dt, cutoff_hz, order, rate_hz)


def rail_acceleration(
    result: Run, at: ArrayLike, cutoff_hz: float, order: int = 4, rate_hz: float | None = None
) -> tuple[NDArray, NDArray]:
    """What accelerometers fixed to the rail at the track positions ``at`` [m] read through the run: ``(t [s],
    a [m/s^2])``, ``a[p, i]`` the rail's vertical acceleration at point p (down positive;
    :func:`wheelflat.outputs.points.point_histories`) band-limited and sampled (:func:`band_limited`)."""
    from .points import point_histories

    every = check_filter(result.settings.dt, cutoff_hz, order, rate_hz)  # refused before the readings are made
    a = point_histories(result, at, ("acceleration",))["acceleration"]
    t = np.asarray(result.series["t"])
    return t[::every], band_limited(a, result.settings.dt, cutoff_hz, order, rate_hz)


#: the distance between the two shear bridges of a crib [m]: either side of the crib's centre, clear of the
#: sleepers (the crib of concrete sleepers 0.6 m apart is about 0.35 m wide)
GAUGE_SPACING = 0.3


@dataclass(frozen=True)
class WildReading:
    """What a wayside wheel-impact-load detector reads of each wheel (:func:`wild`).

    Attributes
    ----------
    cribs : the cribs' centres [m]
    calibration : the factor from the shear difference to the force, set with a static load [-]
    estimate : ``estimate[w][c]``, wheel w's force as crib c estimates it [N]
    contact : ``contact[w][c]``, the largest contact force of wheel w while it is between crib c's bridges [N]
    peak, mean : each wheel's largest and mean estimate over the cribs, as detectors report them [N]
    """

    cribs: list[float]
    calibration: float
    estimate: list[list[float]]
    contact: list[list[float]]
    peak: list[float]
    mean: list[float]


def wild(
    result: Run, first_crib: float, cribs: int = 4, gauge_spacing: float = GAUGE_SPACING,
    readings: tuple[list[float], float, NDArray] | None = None, every: int = 1, cutoff_hz: float | None = None,
) -> WildReading:  # fmt: skip
    """A wheel-impact-load detector of ``cribs`` instrumented cribs, one each sleeper spacing from ``first_crib``
    [m] (track positions, :mod:`wheelflat.outputs.points`), read as such detectors read (the differential-shear
    principle: the difference of the rail's vertical shear force between two points equals the vertical
    forces applied between them; strain-gauge shear bridges on the rail's neutral axis at the two ends of a crib,
    ``gauge_spacing`` [m] apart).

    While a wheel is between a crib's bridges, the crib reads ``S(x_c - g/2) - S(x_c + g/2)`` (behind less
    ahead), scaled by a calibration with a static load rolled over it, which reads most with the wheel at
    either bridge: ``2 / (1 + e^(-b) cos b)``, ``b = beta g``, on the model's beam at rest (Hetenyi), since its
    support is smeared along the rail, between the bridges too, and carries a share of the load there; a real
    crib has none, and a real detector is calibrated the same way with a known load. Its largest reading in
    that window is the crib's estimate of the wheel's force: with ``every`` > 1 of its readings at every
    ``every``-th step (a detector sampling at that rate), the contact force's still of every step.
    ``readings``: :func:`wild_readings`' for the same detector (and ``every``, ``cutoff_hz``), where they are
    made already. ``cutoff_hz`` [Hz]: the detector's low-pass filter on each crib's reading before it is
    sampled (:func:`band_limited`, 4th order), as detectors filter theirs (0.5-1 kHz); none by default.

    References: the differential-shear-strain concept and its bridges on the rail's neutral axis at each end
    of a crib, Transportation Research Record (2023), doi:10.1177/03611981231196151; Boise State University,
    Civil Engineering Faculty Publications 131, "Quantification of vertical and lateral loads using strain
    gauges: eliminating the Wheatstone bridge".
    """
    from .points import wheel_tracks

    centres, calibration, crib_readings = readings or wild_readings(
        result, first_crib, cribs, gauge_spacing, every, cutoff_hz=cutoff_hz
    )
    half = 0.5 * gauge_spacing
    xw = wheel_tracks(result)
    Q = np.atleast_2d(result.series["Q"])
    estimate, contact = [], []
    for w in range(xw.shape[0]):
        est, con = [], []
        for c, x in enumerate(centres):
            inside = np.abs(xw[w] - x) <= half
            sampled = inside[::every]
            if not sampled.any():
                raise ParameterError(f"wheel {w + 1} does not cross the crib at {x:g} m within the run's window")
            est.append(float(crib_readings[c][sampled].max()))
            con.append(float(Q[w][inside].max()))
        estimate.append(est)
        contact.append(con)
    return WildReading(centres, calibration, estimate, contact, [max(e) for e in estimate],
                       [float(np.mean(e)) for e in estimate])  # fmt: skip


def check_cribs(cribs: int, name: str = "cribs") -> None:
    """Refuse (one line) a detector's number of instrumented cribs that is not a whole number from 1 to 50
    (``name``: the parameter's, for the message)."""
    if not (isinstance(cribs, int) and not isinstance(cribs, bool) and 1 <= cribs <= 50):
        raise ParameterError(f"{name} = {cribs!r}: a detector's instrumented cribs are a whole number from 1 to 50")


def wild_readings(
    result: Run, first_crib: float, cribs: int = 4, gauge_spacing: float = GAUGE_SPACING, every: int = 1,
    single: bool = False, cutoff_hz: float | None = None,
) -> tuple[list[float], float, NDArray]:  # fmt: skip
    """What the cribs of :func:`wild`'s detector read through the run, at every ``every``-th step (every step by
    default): ``(centres [m], calibration [-], readings [N])``, ``readings[c, k]`` the calibrated difference of
    the shear forces at crib c's two bridges at step ``k * every``, ``calibration (S(x_c - g/2) - S(x_c +
    g/2))``: a wheel's force while it is between them. ``single``: the readings' near sums in float32, for a
    signal kept in it (:func:`wheelflat.outputs.points.point_differences`). ``cutoff_hz`` [Hz]: each crib's
    reading through the detector's low-pass filter (:func:`band_limited`, 4th order, causal) at every step,
    then sampled."""
    from .points import point_differences

    check_cribs(cribs)
    a = result.track.sleeper_spacing
    if not (np.isfinite(gauge_spacing) and 0.05 <= gauge_spacing < a):
        raise ParameterError(
            f"gauge_spacing = {gauge_spacing!r} m: a crib's bridges are at least 0.05 m apart and within the sleeper "
            f"spacing, {a:g} m"
        )
    half = 0.5 * gauge_spacing
    centres = [round(first_crib + i * a, 12) for i in range(cribs)]  # without the round-off of the sum
    dt = result.settings.dt
    if cutoff_hz is not None:
        check_filter(dt, cutoff_hz, 4, 1.0 / (dt * every), "wild_cutoff")  # before the readings are made
    difference = point_differences(result, [x - half for x in centres], gauge_spacing, "shear",
                                   1 if cutoff_hz is not None else every, single)  # fmt: skip
    calibration = _calibration(result.track, float(gauge_spacing))
    if cutoff_hz is not None:
        filtered = band_limited(calibration * difference, dt, cutoff_hz, 4, 1.0 / (dt * every), "wild_cutoff")
        return centres, calibration, filtered.astype(difference.dtype)
    return centres, calibration, calibration * difference


@functools.lru_cache(maxsize=16)
def _calibration(track: Track, gauge_spacing: float) -> float:
    """The factor from a crib's shear difference to the force [-]: a static load rolled over the crib reads most
    with the wheel at either bridge, ``S(-g) - S(0+)``."""
    from ..track.response import steady_response

    static = steady_response(track, 0.0, [-gauge_spacing, 1e-12], "shear")
    return 1.0 / float(static[0] - static[1])

"""Checks that refuse or flag runs whose numbers the method cannot be trusted for.

Every check raises :class:`wheelflat.params.parameters.ParameterError` with one line naming the parameter, its value
and unit, and what would be accepted; warnings go through :mod:`warnings` (the CLI prints them on stderr).
"""

from __future__ import annotations

import math
import os
import warnings
from typing import TYPE_CHECKING

import numpy as np

from ..inputs.wheel_profile import flat_arc, flat_depth, flat_window
from ..params.geometry import check_slopes, chord_sagitta
from ..params.parameters import (
    AnyFlat,
    Contact,
    Flat,
    ParameterError,
    ProfileFlat,
    RoundedFlat,
    SolverSettings,
    Track,
    Wagon,
)
from ..params.registry import QUANTITIES
from ..track.continuous import critical_speed

if TYPE_CHECKING:  # pragma: no cover
    from ..inputs.passages import Passages

#: fewest time steps per period of the wheel on the contact spring, 2 pi sqrt(Mw / k_contact)
STEPS_PER_CONTACT_PERIOD = 100
#: fewest time steps per period of the wheel on the link law's series stiffness, 2 pi sqrt(Mw / k_s): its
#: force is explicit in the state (velocity Verlet is stable above pi steps a period; 20 keep the period's
#: phase error below 1 %)
STEPS_PER_LINK_PERIOD = 20
#: fewest time steps while the flat rolls over the rail, 2l / V
STEPS_PER_FLAT_PASSAGE = 40
#: a speed above this fraction of the track's critical speed is refused ...
CRITICAL_SPEED_LIMIT = 0.7
#: ... and one above this fraction is warned about
CRITICAL_SPEED_WARNING = 0.5
#: time steps the fast solver marches per second, for the estimate of a long run or study (the 2-core
#: machine of CI: about 4 M/s, linear or Hertz, with the preset track's 8 tail terms; 2.4 M/s with 40)
STEPS_PER_SECOND = 4e6
#: the reference solver's steps per second (a Python loop: about 30 us a step, whatever the memory)
REFERENCE_STEPS_PER_SECOND = 3e4
#: a run or study estimated to take longer than this says so before it starts [s]
LONG_RUN = 60.0
#: time series of one run: arrays of 8 bytes per step
SERIES_ARRAYS = 16
#: series may take at most this fraction of the machine's memory
MEMORY_FRACTION = 0.5


def chord_depth(wheel_radius: float, flat: Flat) -> float:
    """Depth of a flat cut as a chord of length 2l into a wheel of radius R: R - sqrt(R^2 - l^2) [m]
    (:func:`wheelflat.params.geometry.chord_sagitta`).

    A worn (rounded) flat of that length is shallower; none is deeper.
    """
    return chord_sagitta(wheel_radius, flat.length)


def machine_memory() -> float:
    """Physical memory of this machine [bytes] (inf where it cannot be read)."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        return math.inf


def check_series_memory(n_steps: int, settings: SolverSettings) -> None:
    """Refuse a window whose time series would not fit comfortably in memory."""
    need = (n_steps + 1) * SERIES_ARRAYS * 8.0
    have = MEMORY_FRACTION * machine_memory()
    if need > have:
        raise ParameterError(
            f"solver.revolutions = {settings.revolutions:g} rev at dt = {settings.dt:g} s needs "
            f"{need / 2**30:.1f} GiB of time series, more than {have / 2**30:.1f} GiB available; keep only the "
            "metrics (metrics_only=True, CLI --metrics-only) or shorten the window"
        )


def check_case(wagon: Wagon, track: Track, contact: Contact, flat: AnyFlat, speed: float) -> None:
    """Refuse a combination of parameters that the model cannot be trusted for; raise :class:`ParameterError`.

    * speed: plausible, and below ``CRITICAL_SPEED_LIMIT`` of the track's critical speed (warning above
      ``CRITICAL_SPEED_WARNING``);
    * flat: no deeper than a chord of its length allows on this wheel, shorter than the wheel's diameter,
      clear of the point in contact at the start, a measured profile without jumps (:func:`check_flat`);
    * friction: mu_s < mu_c is warned about unless the preset documents it (docs/paper.md, note 6).
    """
    p = QUANTITIES["case.speed"]
    lo, hi = p.lo, p.hi
    if isinstance(speed, bool) or not (math.isfinite(speed) and lo < speed <= hi):
        hint = f"; did you give km/h? {speed:g} km/h = {speed / 3.6:.3g} m/s" if hi < speed <= 3.6 * hi else ""
        raise ParameterError(
            f"speed = {speed:g} m/s ({speed * 3.6:g} km/h) is outside the plausible range ({lo:g}, {hi:g}] m/s "
            f"= ({lo * 3.6:g}, {hi * 3.6:g}] km/h (the API takes m/s, the CLI km/h){hint}"
        )
    v_cr = critical_speed(track)
    if speed >= CRITICAL_SPEED_LIMIT * v_cr:
        raise ParameterError(
            f"speed = {speed * 3.6:g} km/h is too close to the track's critical speed {v_cr * 3.6:.0f} km/h "
            f"(limit {CRITICAL_SPEED_LIMIT:.0%} of it): the moving-load response is near resonance"
        )
    if speed >= CRITICAL_SPEED_WARNING * v_cr:
        warnings.warn(
            f"speed = {speed * 3.6:g} km/h is above {CRITICAL_SPEED_WARNING:.0%} of the track's critical speed "
            f"{v_cr * 3.6:.0f} km/h",
            stacklevel=3,
        )
    check_flat(flat, wagon.wheel_radius)
    from ..params.presets import documented_friction

    if wagon.friction_static < wagon.friction_kinetic and not documented_friction(wagon):
        warnings.warn(
            f"wagon.friction_static = {wagon.friction_static:g} is below wagon.friction_kinetic = "
            f"{wagon.friction_kinetic:g}; stick holds while the demand is at most the larger one "
            "(docs/paper.md, note 6)",
            stacklevel=3,
        )


def check_flat(flat: AnyFlat, R: float) -> None:
    """A flat the wheel of radius ``R`` [m] can have, lying clear of the point in contact at the start."""
    if isinstance(flat, ProfileFlat):
        check_slopes(np.array(flat.angles), np.array(flat.depths), R)
        return
    if flat.length >= 2 * R:
        raise ParameterError(
            f"flat.length = {flat.length * 1e3:g} mm is not shorter than the wheel's diameter {2 * R * 1e3:g} mm"
        )
    if isinstance(flat, Flat | RoundedFlat):
        chord = chord_sagitta(R, flat.length)  # a worn flat of that length is shallower; none is deeper
        if flat.depth > chord * (1 + 1e-9):
            raise ParameterError(
                f"flat.depth = {flat.depth * 1e3:g} mm is deeper than a flat {flat.length * 1e3:g} mm long can be "
                f"on a wheel of radius {R * 1e3:g} mm (chord depth {chord * 1e3:.3g} mm); lengthen it or make it "
                "shallower"
            )
    a, b = flat_window(flat, R)
    if a <= 0.0 or b >= 2 * math.pi:
        half = math.degrees(0.5 * (b - a))
        raise ParameterError(
            f"flat.angle = {math.degrees(flat.angle):.6g} deg puts the flat under the wheel at the start (it spans "
            f"+-{half:.4g} deg about its angle): the run starts from the static state on the intact wheel, so the "
            f"angle must lie in ({half:.4g}, {360 - half:.4g}) deg"
        )


def check_settings(
    wagon: Wagon, flat: AnyFlat, speed: float, settings: SolverSettings, kH: float, passages: Passages
) -> None:
    """Refuse solver settings too coarse for the case; raise :class:`ParameterError`.

    * time step: at least ``STEPS_PER_CONTACT_PERIOD`` steps per contact period (with the contact's tangent
      stiffness ``kH`` [N/m] at the static load: the linear law's kH, 1.5 Qo / delta_o for Hertz's) and
      ``STEPS_PER_FLAT_PASSAGE`` steps per passage of the flat;
    * window: one that holds no complete passage of the flat (``passages``, of this window) is warned about.
    """
    period = 2 * math.pi * math.sqrt(wagon.wheel_mass / kH)
    dt_max = period / STEPS_PER_CONTACT_PERIOD
    passage = flat_arc(flat, wagon.wheel_radius) / speed  # 2l / V for the paper's flat
    depth = flat_depth(flat, wagon.wheel_radius)
    if depth > 0:
        dt_max = min(dt_max, passage / STEPS_PER_FLAT_PASSAGE)
    if settings.dt > dt_max:
        raise ParameterError(
            f"solver.dt = {settings.dt:g} s is too coarse: at most {dt_max:.3g} s for this contact stiffness "
            f"({STEPS_PER_CONTACT_PERIOD} steps per {period * 1e3:.2f} ms contact period) and flat passage "
            f"({STEPS_PER_FLAT_PASSAGE} steps per {passage * 1e3:.2f} ms)"
        )
    ks = wagon.friction_series_stiffness
    if wagon.suspension == "link" and ks is not None:
        # the wheel on the link's series spring: an explicit force of the state, stable and accurate for
        # velocity Verlet only at enough steps per period of that oscillation
        link_period = 2 * math.pi * math.sqrt(wagon.wheel_mass / ks)
        if settings.dt > link_period / STEPS_PER_LINK_PERIOD:
            raise ParameterError(
                f"solver.dt = {settings.dt:g} s is too coarse for wagon.friction_series_stiffness = {ks:g} N/m: at "
                f"most {link_period / STEPS_PER_LINK_PERIOD:.3g} s ({STEPS_PER_LINK_PERIOD} steps per "
                f"{link_period * 1e3:.3g} ms period of the wheel on it)"
            )
    if depth > 0 and passages.complete == 0:
        warnings.warn(
            f"solver.revolutions = {settings.revolutions:g} rev holds no complete passage of the flat (the first ends "
            f"at {passages.xi_plus:.3f} rev): the run's peak is not an impact's (metric flat_passages = 0)",
            stacklevel=3,
        )


def steps_per_second(solver: str = "fast") -> float:
    """Time steps ``solver`` ("fast" or "reference") marches per second on one core, for estimates [1/s]."""
    return STEPS_PER_SECOND if solver == "fast" else REFERENCE_STEPS_PER_SECOND


def run_seconds(steps: float, solver: str = "fast") -> float:
    """Estimated time of a march of ``steps`` time steps with ``solver`` on one core [s]."""
    return steps / steps_per_second(solver)


def duration(seconds: float) -> str:
    """``seconds`` [s] in words: s, min, h or days."""
    for unit, size in (("days", 86400), ("h", 3600), ("min", 60)):
        if seconds >= 2 * size:
            return f"{seconds / size:.0f} {unit}"
    return f"{seconds:.0f} s"

"""Pure geometry of wheel flats and measured profiles that the parameters check: no model, no inputs.

A leaf: the flat parameter classes (:mod:`wheelflat.params.parameters`) and the wheel profiles
(:mod:`wheelflat.inputs.wheel_profile`) both use it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..errors import ParameterError

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np
    from numpy.typing import NDArray

    FloatArray = NDArray[np.float64]


def chord_sagitta(wheel_radius: float, length: float) -> float:
    """Depth of a flat cut as a chord of length L into a circle of radius R, ``R - sqrt(R^2 - (L/2)^2)`` [m]."""
    half = 0.5 * length
    if not 0.0 < half < wheel_radius:
        raise ParameterError(
            f"flat.length = {length * 1e3:g} mm: a chord must be shorter than the wheel's diameter "
            f"{2e3 * wheel_radius:g} mm"
        )
    return wheel_radius - math.sqrt(wheel_radius**2 - half**2)


#: the deepest tread defect a measured profile may have [m]: deeper than any flat a wheel keeps in service
#: (UIC and AAR remove wheels with flats of 1-2 mm depth or 60-75 mm length); a larger number is a unit slip
MAX_PROFILE_DEPTH = 5e-3


#: the steepest slope of a measured profile, |d delta / ds| [-]: at a new flat's edge it is about L / 2R (0.06
#: for 60 mm on R = 0.5 m; 0.5 only for a chord of 0.9 R); a steeper step between two samples is a jump
MAX_PROFILE_SLOPE = 0.5


def check_measured(angles: object, depths: object) -> tuple[FloatArray, FloatArray]:
    """Check a measured profile given as arrays (angles [rad] over [0, 2 pi), depths [m] >= 0); return them as
    float arrays. Each fault is one line naming what is wrong and where."""
    import numpy as np  # here, not when the parameters load: the command line starts without numpy

    try:
        a = np.asarray(angles, dtype=float)
        d = np.asarray(depths, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError("flat profile: the angles and depths must be numbers") from None
    if a.ndim != 1 or a.shape != d.shape or a.size < 8:
        raise ParameterError(f"flat profile: {a.size} angles and {d.size} depths, expected as many, at least 8")
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(d))):
        k = int(np.flatnonzero(~(np.isfinite(a) & np.isfinite(d)))[0])
        raise ParameterError(f"flat profile: sample {k + 1} is not a finite number")
    step = np.diff(a)
    if np.any(step <= 0):
        k = int(np.flatnonzero(step <= 0)[0])
        raise ParameterError(
            f"flat profile: the angles are not increasing at sample {k + 2} ({math.degrees(a[k]):.6g} deg, then "
            f"{math.degrees(a[k + 1]):.6g} deg)"
        )
    if a[0] != 0.0 or a[-1] >= 2 * math.pi:
        raise ParameterError(
            f"flat profile: the angles must run from 0 (the point in contact at the start) to below 360 deg, not "
            f"{math.degrees(a[0]):.6g} to {math.degrees(a[-1]):.6g} deg"
        )
    if 2 * math.pi - a[-1] > 4 * step.max():
        raise ParameterError(
            f"flat profile: it is not closed around the wheel: the samples end at {math.degrees(a[-1]):.6g} deg, "
            f"{math.degrees(2 * math.pi - a[-1]):.4g} deg short of a full turn (the widest spacing is "
            f"{math.degrees(step.max()):.4g} deg)"
        )
    if np.any(d < 0) or d.max() > MAX_PROFILE_DEPTH or d.max() == 0.0:
        raise ParameterError(
            f"flat profile: the depths must lie in [0, {MAX_PROFILE_DEPTH * 1e3:g}] mm with a defect somewhere, not "
            f"[{d.min() * 1e3:g}, {d.max() * 1e3:g}] mm (the depth below the nominal circle, positive into the wheel)"
        )
    if d[0] != 0.0:
        raise ParameterError(
            f"flat profile: the depth at 0 deg is {d[0] * 1e3:g} mm: the run starts from the static state on the "
            "intact wheel, so the point in contact at the start (angle 0) must have depth 0"
        )
    return a, d


def check_slopes(angles: FloatArray, depths: FloatArray, wheel_radius: float) -> None:
    """Refuse a jump: a slope |d depth / ds| above :data:`MAX_PROFILE_SLOPE` between two samples, ds the arc."""
    import numpy as np

    ds = np.diff(np.r_[angles, 2 * math.pi]) * wheel_radius
    slope = np.abs(np.diff(np.r_[depths, depths[0]])) / ds
    if slope.max() > MAX_PROFILE_SLOPE:
        k = int(np.argmax(slope))
        raise ParameterError(
            f"flat profile: a jump of {abs(np.r_[depths, depths[0]][k + 1] - depths[k]) * 1e3:.3g} mm over "
            f"{ds[k] * 1e3:.3g} mm of tread after {math.degrees(angles[k]):.6g} deg (slope {slope[k]:.3g}, at most "
            f"{MAX_PROFILE_SLOPE:g}): is the unit of the depths or the angles wrong?"
        )

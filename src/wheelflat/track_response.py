"""What the track feels of loads riding along it, at any distance from them: the rail's displacement, bending
moment and shear force, the sleeper's displacement, and the forces in the pad and the ballast (issue 16).

The steady response to constant loads riding at the speed V is the static loads of the wheels as they move,
the part of a rail instrument's reading that the flat does not make; :func:`rail_moment_under_wheels` adds
the part that the dynamic contact forces of a run make. Each quantity is a
wavenumber integral in the frame moving with the load, closed by residues
(:func:`wheelflat.track.moving_frame_response`); at V = 0 they are Hetényi's beam on an elastic foundation,
with the pad and the ballast in series as its foundation modulus.

Positions are distances from the load, riding with it: ahead of it for d > 0, behind for d < 0 [m]. Signs as
in engineering practice: displacement downward positive, sagging moment positive, shear ``dM/dx``, the pad
and the ballast positive in compression. Forces of the pad and the ballast are per unit length of rail
[N/m], as the model smears the sleepers along it.

References
----------
M. Hetényi, *Beams on Elastic Foundation*, University of Michigan Press (1946), Ch. II.
L. Frýba, *Vibration of Solids and Structures under Moving Loads*, 3rd ed., Thomas Telford (1999), Ch. 8
(a beam on an elastic foundation under a moving constant force: the steady state in the moving frame).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .params import ParameterError, SolverSettings, Track
from .track import RESPONSES, moving_frame_response, track_green_function

if TYPE_CHECKING:
    from .results import Result


def steady_response(track: Track, speed: float, offsets: ArrayLike, quantity: str, load: float = 1.0) -> NDArray:
    """The steady response to a constant ``load`` [N] riding at ``speed`` [m/s], at ``offsets`` from it [m].

    Returns the real response at each offset, in the unit of :data:`wheelflat.track.RESPONSES` times N:
    displacements [m], moment [N m], shear [N], pad and ballast forces [N/m].
    """
    _check(quantity, speed)
    d = np.asarray(offsets, dtype=float)
    return np.asarray(moving_frame_response(track, speed, 0.0, d, quantity).real * load)


def static_loads_response(
    track: Track, speed: float, loads: Sequence[float], positions: Sequence[float], at: ArrayLike, quantity: str
) -> NDArray:
    """The steady response at track positions ``at`` to several constant loads riding together at ``speed``.

    ``loads`` [N] at ``positions`` [m] along the track (a wagon's wheels with their static loads), ``at`` [m]
    on the same axis riding with them; the responses add (the track is linear).
    """
    if len(loads) != len(positions):
        raise ParameterError(f"{len(loads)} loads at {len(positions)} positions: give one position per load")
    x = np.asarray(at, dtype=float)
    return sum(
        (steady_response(track, speed, x - p, quantity, q) for q, p in zip(loads, positions, strict=True)),
        start=np.zeros(np.shape(x)),
    )


def rail_moment_under_wheels(result: Result) -> NDArray:
    """The rail's bending moment under each wheel during a run, as a strain gauge riding with the wheel reads it:
    ``M[w, i]`` at each step [N m], wheel 1 leading.

    The total: the wheels' static loads riding at V (:func:`static_loads_response`) plus every wheel's dynamic
    contact force convolved with the moment kernel of the pair (:func:`wheelflat.track.green_function`,
    ``quantity="moment"``, at the pair's distance, with the run's solver settings), the same linear track the
    run's rail displacement comes from. Needs the run's series (not a ``metrics_only`` one).
    """
    from scipy.signal import fftconvolve

    from .kernel import kernel_settings
    from .system import pair_offsets, wheel_positions

    if not result.series:
        raise ParameterError("the rail's moment needs the run's contact forces: run it without metrics_only")
    dQ = np.atleast_2d(result.series["dQ"])
    wagon, V = result.wagon, result.speed
    x = wheel_positions(wagon)
    loads = [wagon.static_load] * len(x)
    out = np.array([static_loads_response(result.track, V, loads, x, [xa], "moment")[0] for xa in x])[:, None]
    out = out + np.zeros_like(dQ)
    for a, row in enumerate(pair_offsets(wagon)):
        for b, d in enumerate(row):
            weights = _moment_weights(result.track, V, kernel_settings(result.settings), d)
            out[a] += fftconvolve(dQ[b], weights)[: dQ.shape[1]]
    return out


@functools.lru_cache(maxsize=64)
def _moment_weights(track: Track, speed: float, settings: SolverSettings, offset: float) -> NDArray:
    """The moment kernel's weights for these kernel settings, made once per process (read only)."""
    weights = track_green_function(track, speed, settings, offset, "moment").weights
    weights.setflags(write=False)
    return weights


def _check(quantity: str, speed: float) -> None:
    if quantity not in RESPONSES:
        raise ParameterError(f"track quantity {quantity!r} is not one of {', '.join(RESPONSES)}")
    if not (np.isfinite(speed) and speed >= 0):
        raise ParameterError(f"speed = {speed!r} m/s: a speed is finite and not negative")

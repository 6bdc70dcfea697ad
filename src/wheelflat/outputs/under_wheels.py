"""The track under the wheels through a run, as instruments riding with the wheels read it: the rail's bending
moment and the rail-seat load under each wheel, from the static loads riding at V and the dynamic contact forces
(:mod:`wheelflat.track.response` for the track's side).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..params.parameters import ParameterError
from ..track.response import convolved_rows, kernel_weights, spectra_of, static_loads_response

if TYPE_CHECKING:  # pragma: no cover
    from .run import Run


def under_wheels(result: Run, quantity: str) -> NDArray:
    """A track quantity under each wheel during a run, as an instrument riding with the wheel reads it:
    ``[w, i]`` at each step, wheel 1 leading, in the unit of :data:`wheelflat.track.continuous.RESPONSES` times N.

    The total: the wheels' static loads riding at V (:func:`static_loads_response`) plus every wheel's dynamic
    contact force convolved with the quantity's kernel for the pair
    (:func:`wheelflat.track.continuous.green_function` at
    the pair's distance, with the run's solver settings), the same linear track the run's rail displacement
    comes from. Needs the run's series (not a ``metrics_only`` one). The shear jumps under a wheel and is
    refused.
    """
    from ..model.system import pair_offsets, wheel_positions
    from ..track.kernel import kernel_settings

    if not result.series:
        raise ParameterError(f"the track's {quantity} needs the run's contact forces: run it without metrics_only")
    dQ = np.atleast_2d(result.series["dQ"])
    wagon, V = result.wagon, result.speed
    x = wheel_positions(wagon)
    loads = [wagon.static_load] * len(x)
    out = np.array([static_loads_response(result.track, V, loads, x, [xa], quantity)[0] for xa in x])[:, None]
    out = out + np.zeros_like(dQ)
    settings = kernel_settings(result.settings)
    spectra = spectra_of(dQ, int(round(settings.memory / settings.dt)) + 1)  # each wheel's force, once
    for a, row in enumerate(pair_offsets(wagon)):
        for b, d in enumerate(row):
            weights = kernel_weights(result.track, V, settings, d, quantity)
            out[a] += convolved_rows(spectra[b], weights[None, :], dQ.shape[1])[0]
    return out


def rail_moment_under_wheels(result: Run) -> NDArray:
    """The rail's bending moment under each wheel during a run, as a strain gauge riding with the wheel reads it:
    ``M[w, i]`` at each step [N m], sagging positive (:func:`under_wheels`)."""
    return under_wheels(result, "moment")


def rail_seat_load_under_wheels(result: Run) -> NDArray:
    """The rail-seat load under each wheel during a run [N], ``[w, i]``: the pad's force per unit length under
    the wheel (:func:`under_wheels`) times the sleeper spacing, the load on a sleeper under the wheel as the
    model smears the sleepers along the rail (compression positive)."""
    return result.track.sleeper_spacing * under_wheels(result, "pad_force")


#: the metrics made of a run's series (:mod:`wheelflat.metrics`, accumulates "series"): each one's history under
#: the wheels, whose largest value it is
UNDER_WHEELS = {
    "rail_bending_moment_max_N_m": rail_moment_under_wheels,
    "rail_seat_load_max_N": rail_seat_load_under_wheels,
}


#: the metrics made of the largest moment under the wheels, and where on the rail they are read (the foot's
#: tension, and the head's compression, positive: ``-rail_stress(..., "head")``); None for a track without
#: section moduli
STRESSES_UNDER_WHEELS = {"rail_foot_stress_max_Pa": "foot", "rail_head_compression_max_Pa": "head"}

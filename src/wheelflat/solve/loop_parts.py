"""What the compiled time loops share: the stop check, the slots of their metrics array and the reading of a
sampled input path.

The slots hold what :class:`wheelflat.metrics.Accumulator` accumulates; :func:`close_impact` is its
``_close_impact``.
"""

from __future__ import annotations

import math

import numpy as np

from .._util.jit import njit

#: a march looks at its stop flag every CHECK_EVERY + 1 steps (a few ms of work)
CHECK_EVERY = 0xFFFF
#: what a march keeps of each step (its ``keep``): the metrics only; the contact forces and the accelerations
#: besides (what a signal study's instruments read: fast_any.FORCE_SERIES); every series
KEEP_NONE, KEEP_FORCES, KEEP_ALL = 0, 1, 2

#: slots of the metrics array filled by a march (see metrics.Accumulator for their definitions)
(M_QMAX, M_QMIN, M_DQMAX, M_LOSS, M_ACC, M_SLIPPED, M_TRANSITIONS, M_BAD_STEP, M_LOSS_LONGEST, M_LOSS_COUNT,
 M_FIRST_Q, M_FIRST_A, M_LAST_Q, M_LAST_A, N_METRICS) = range(15)  # fmt: skip


@njit(cache=True, nogil=True)
def close_impact(metrics: np.ndarray, impact: int, complete: int, q: float, a: float) -> None:
    """An impact ends with maxima q [N] and a [m/s^2] (metrics.Accumulator._close_impact): the first complete
    one is kept, and each complete one is the last so far."""
    if 0 <= impact < complete:
        if math.isnan(metrics[M_FIRST_Q]):
            metrics[M_FIRST_Q] = q
            metrics[M_FIRST_A] = a
        metrics[M_LAST_Q] = q
        metrics[M_LAST_A] = a


@njit(cache=True, nogil=True, inline="always")
def along_path(samples: np.ndarray, offset: int, count: int, u: float) -> float:
    """The path of ``count`` samples stored from ``offset`` of ``samples`` [m] at the fractional sample index
    u, linear between samples, 0 outside them (inputs._along)."""
    if u < 0.0 or u > count - 1:
        return 0.0
    j = min(int(math.floor(u)), count - 2)
    w = u - j
    return (1.0 - w) * samples[offset + j] + w * samples[offset + j + 1]

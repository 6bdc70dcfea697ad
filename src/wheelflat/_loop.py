"""What the compiled time loops share: the stop check and the slots of their metrics array.

The slots hold what :class:`wheelflat.metrics.Accumulator` accumulates; :func:`close_impact` is its
``_close_impact``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

#: a march looks at its stop flag every CHECK_EVERY + 1 steps (a few ms of work)
CHECK_EVERY = 0xFFFF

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

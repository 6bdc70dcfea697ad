"""What the compiled time loops share: the stop check, the slots of their metrics array, the reading of a
sampled input path, and the accumulation of each wheel's metrics, written once here for every compiled loop.

The metrics are :class:`wheelflat.model.metrics.Accumulator`'s (the reference march's, its readable
definition): :func:`tally_start`, :func:`tally_step` each step and :func:`tally_end` carry one wheel's running
values as a tuple of scalars (which the compiler keeps in registers in the quarter wagon's and the generated
loops; the array loop keeps a row per wheel, :func:`tally_of` / :func:`put_tally`); :func:`close_impact` is its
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


#: one wheel's running metrics through a march, as a tuple: the largest and smallest contact force [N], the
#: largest dynamic force [N], the steps without contact, the current and the longest run of them, how many runs
#: (integers: kept in integer registers, the loops' floats use the others), the largest acceleration [m/s^2],
#: and the current impact's largest force [N] and acceleration [m/s^2] (metrics.Accumulator's)
(T_QMAX, T_QMIN, T_DQMAX, T_LOSS, T_LOSS_RUN, T_LOSS_LONGEST, T_LOSS_COUNT, T_ACC, T_CUR_Q, T_CUR_A,
 N_TALLY) = range(11)  # fmt: skip
Tally = tuple[float, float, float, int, int, int, int, float, float, float]


@njit(cache=True, nogil=True)
def tally_start(Qo: float) -> Tally:
    """A wheel's running metrics before the first step, at its static load ``Qo`` [N]."""
    return (Qo, Qo, 0.0, 0, 0, 0, 0, 0.0, 0.0, 0.0)


@njit(cache=True, nogil=True)
def tally_step(
    t: Tally, metrics: np.ndarray, new_impact: bool,
    impact: int, complete: int, Q: float, dQ: float, acc: float,
) -> Tally:  # fmt: skip
    """One step of a wheel's metrics (metrics.Accumulator.add), the one writing of it that every compiled loop
    calls: the step's contact force ``Q`` [N], dynamic force ``dQ`` [N] and acceleration ``acc`` [m/s^2];
    ``new_impact``: the step begins the flat's next impact, and the one before, ``impact``, is closed into
    ``metrics`` (:func:`close_impact`). Returns the running metrics after the step."""
    q_max, q_min, dq_max, loss, loss_run, loss_longest, loss_count, acc_max, cur_q, cur_a = t
    if new_impact:
        close_impact(metrics, impact, complete, cur_q, cur_a)
        cur_q = Q
        cur_a = acc
    cur_q = max(cur_q, Q)
    cur_a = max(cur_a, acc)
    q_max = max(q_max, Q)
    q_min = min(q_min, Q)
    dq_max = max(dq_max, dQ)
    if Q == 0.0:
        loss += 1
        loss_run += 1
        if loss_run == 1:
            loss_count += 1
        loss_longest = max(loss_longest, loss_run)
    else:
        loss_run = 0
    acc_max = max(acc_max, acc)
    return (q_max, q_min, dq_max, loss, loss_run, loss_longest, loss_count, acc_max, cur_q, cur_a)


@njit(cache=True, nogil=True)
def tally_end(t: Tally, metrics: np.ndarray, impact: int, complete: int, slipped: bool, transitions: int) -> None:
    """A wheel's metrics at the end of the march into its slots of ``metrics``: its last impact closed, whether
    its suspension slipped and how many stick -> slip transitions it made."""
    close_impact(metrics, impact, complete, t[T_CUR_Q], t[T_CUR_A])
    metrics[M_QMAX] = t[T_QMAX]
    metrics[M_QMIN] = t[T_QMIN]
    metrics[M_DQMAX] = t[T_DQMAX]
    metrics[M_LOSS] = t[T_LOSS]
    metrics[M_ACC] = t[T_ACC]
    metrics[M_SLIPPED] = 1.0 if slipped else 0.0
    metrics[M_TRANSITIONS] = transitions
    metrics[M_LOSS_LONGEST] = t[T_LOSS_LONGEST]
    metrics[M_LOSS_COUNT] = t[T_LOSS_COUNT]


@njit(cache=True, nogil=True)
def tally_of(row: np.ndarray) -> Tally:
    """The running metrics kept in an array's ``row`` of floats (the array loop keeps a row per wheel; the counts
    exact in them)."""
    return (row[0], row[1], row[2], int(row[3]), int(row[4]), int(row[5]), int(row[6]), row[7], row[8], row[9])


@njit(cache=True, nogil=True)
def put_tally(row: np.ndarray, t: Tally) -> None:
    """Keep the running metrics ``t`` in the array's ``row`` of floats."""
    row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7], row[8], row[9] = t

"""Fast solver: the reference algorithm compiled with numba, with the recursive track memory.

Contract: ``solve_fast(...)`` takes the arguments of :func:`wheelflat.solver.solve_reference` and returns
the same dict of series, plus ``"metrics"`` accumulated during the march. With ``keep_series=False`` only
the metrics are kept (memory independent of the window). Each step does the same arithmetic as the
reference solver (velocity Verlet, implicit contact, stick/slip events); only the rail history differs:
the near weights are a direct sum and the tail is the recursion of :mod:`wheelflat.kernel` instead of the
truncated direct convolution. Tests hold it to the reference.
"""

from __future__ import annotations

import math
import threading
from typing import Any

import numpy as np
from numba import njit

from .checks import check_run, check_series_memory
from .contact import linear_stiffness, solve_contact, static_deflection
from .kernel import TrackKernel, track_kernel
from .metrics import Passages, solver_metrics
from .params import Contact, Flat, NumericalError, ParameterError, SolverSettings, Track, Wagon
from .solver import window_steps

# columns of the series array
T_Q, T_ZC, T_ZW, T_VC, T_VW, T_RAIL, T_R, T_FR, T_AC, T_AW, T_STUCK = range(11)


#: a march looks at its stop flag every CHECK_EVERY + 1 steps (a few ms of work)
CHECK_EVERY = 0xFFFF
#: a march of more steps than this runs in a thread that Ctrl-C can stop (a compiled loop holds off signals)
THREAD_STEPS = 2_000_000

#: slots of the metrics array filled by the march (see metrics.Accumulator for their definitions)
(M_QMAX, M_QMIN, M_DQMAX, M_LOSS, M_ACC, M_SLIPPED, M_TRANSITIONS, M_BAD_STEP, M_LOSS_LONGEST, M_LOSS_COUNT,
 M_FIRST_Q, M_FIRST_A, M_LAST_Q, M_LAST_A, N_METRICS) = range(15)  # fmt: skip


@njit(cache=True, nogil=True)
def _close_impact(metrics: np.ndarray, impact: int, complete: int, q: float, a: float) -> None:
    """An impact ends with maxima q [N] and a [m/s^2] (metrics.Accumulator._close_impact): the first complete
    one is kept, and each complete one is the last so far."""
    if 0 <= impact < complete:
        if math.isnan(metrics[M_FIRST_Q]):
            metrics[M_FIRST_Q] = q
            metrics[M_FIRST_A] = a
        metrics[M_LAST_Q] = q
        metrics[M_LAST_A] = a


@njit(cache=True, fastmath=False, nogil=True)
def _march(
    n: int,
    dt: float,
    speed: float,
    radius: float,
    depth: float,
    half_length: float,
    Qo: float,
    hertz: bool,
    kH: float,
    CH: float,
    delta_o: float,
    near: np.ndarray,
    poles: np.ndarray,
    residues: np.ndarray,
    mc: float,
    mw: float,
    k: float,
    mu_kinetic: float,
    mu_stick: float,
    W: float,
    complete: int,
    series: np.ndarray,
    keep: bool,
    metrics: np.ndarray,
    stop: np.ndarray,
) -> None:
    M = mc + mw
    n0 = near.size
    nk = poles.size
    # dQ of the last n0 steps, a ring buffer written twice so that the near sum reads it without wrapping
    buf = np.zeros(2 * n0)
    s_re = np.zeros(nk)
    s_im = np.zeros(nk)
    p_re = poles.real.copy()
    p_im = poles.imag.copy()
    a_re = residues.real.copy()
    a_im = residues.imag.copy()
    c0 = near[0]
    xi_minus = 0.5 * (1.0 - half_length / (math.pi * radius))
    xi_plus = 0.5 * (1.0 + half_length / (math.pi * radius))
    zc = zw = vc = vw = ac = aw = fr = dQ = 0.0
    stuck = True
    direction = 0.0
    q_max = Qo
    q_min = Qo
    dq_max = 0.0
    loss = 0
    loss_run = 0
    loss_longest = 0
    loss_count = 0
    acc_max = 0.0
    slipped = False
    transitions = 0
    impact = -1
    cur_q = 0.0
    cur_a = 0.0
    metrics[M_FIRST_Q : M_LAST_A + 1] = math.nan  # set by _close_impact
    if keep:
        series[0, T_Q] = Qo
        series[0, T_STUCK] = 1.0
    for i in range(1, n + 1):
        if (i & CHECK_EVERY) == 0 and stop[0]:  # asked to stop (Ctrl-C, see _run_march)
            metrics[M_BAD_STEP] = -2.0
            return
        # Eqs. (13)-(15)
        xi = speed * (i * dt) / (2.0 * math.pi * radius)
        whole = math.floor(xi)
        frac = xi - whole
        r = 0.0
        if frac >= xi_minus and frac <= xi_plus:
            r = 0.5 * depth * (1.0 - math.cos(2.0 * math.pi**2 * radius / half_length * (frac - xi_minus)))
        # rail history: recursion of the tail, then the near weights
        pos = i % n0
        old = buf[pos]  # dQ[i - n0]; buf[pos + n0 - j] is dQ[i - j] for 1 <= j < n0
        hist = 0.0
        for kk in range(nk):
            re = p_re[kk] * s_re[kk] - p_im[kk] * s_im[kk] + a_re[kk] * old
            im = p_re[kk] * s_im[kk] + p_im[kk] * s_re[kk] + a_im[kk] * old
            s_re[kk] = re
            s_im[kk] = im
            hist += re
        # four partial sums: a single running sum makes every add wait for the one before (no SIMD without
        # fastmath); the order is fixed, so the result is the same on every run
        base = pos + n0
        h0 = h1 = h2 = h3 = 0.0
        j = 1
        while j + 3 < n0:
            h0 += near[j] * buf[base - j]
            h1 += near[j + 1] * buf[base - j - 1]
            h2 += near[j + 2] * buf[base - j - 2]
            h3 += near[j + 3] * buf[base - j - 3]
            j += 4
        while j < n0:
            h0 += near[j] * buf[base - j]
            j += 1
        hist += (h0 + h1) + (h2 + h3)
        # velocity Verlet: kick, drift (vehicle.WagonModel.step)
        v_start = vc - vw
        u_start = zc - zw
        dQ_start = dQ
        ac_start = ac
        was_stuck = stuck
        vc_h = vc + 0.5 * dt * ac
        vw_h = vw + 0.5 * dt * aw
        zc += dt * vc_h
        zw += dt * vw_h
        dQ = solve_contact(delta_o + zw - hist - r, c0, Qo, hertz, kH, CH) - Qo  # Eq. (18)
        u = zc - zw
        # forces (vehicle.WagonModel.forces)
        broke = False
        N = max(W + k * u, 0.0)
        if stuck:
            demand = k * u - mc * dQ / M
            if abs(demand) <= mu_stick * N:
                fr = demand
                ac = aw = -dQ / M
            else:
                stuck = False
                broke = True
                direction = -1.0 if demand > 0 else 1.0
        if not stuck:
            fr = -mu_kinetic * N * direction
            ac = (-k * u + fr) / mc
            aw = (k * u - fr - dQ) / mw
        vc = vc_h + 0.5 * dt * ac
        vw = vw_h + 0.5 * dt * aw
        v_end = vc - vw
        event_acc = 0.0
        if broke and was_stuck:
            sign = -direction
            N0 = max(W + k * u_start, 0.0)
            g0 = sign * (k * u_start - mc * dQ_start / M) - mu_stick * N0
            g1 = sign * (k * u - mc * dQ / M) - mu_stick * N
            theta = 0.0
            if g1 != g0:
                theta = min(max(g0 / (g0 - g1), 0.0), 1.0)
            u_b = u_start + theta * (u - u_start)
            a_stuck = -(dQ_start + theta * (dQ - dQ_start)) / M
            a_slip = (-k * u_b - mu_kinetic * max(W + k * u_b, 0.0) * direction) / mc
            event_acc = max(abs(a_stuck), abs(a_slip))
            v = (mc * vc + mw * vw) / M
            v_rel = (ac - aw) * (1.0 - theta) * dt
            vc = v + mw / M * v_rel
            vw = v - mc / M * v_rel
        elif (not stuck) and (not broke) and v_end * direction <= 0.0:
            theta = 1.0
            if v_start != v_end:
                theta = min(max(v_start / (v_start - v_end), 0.0), 1.0)
            u_t = u_start + theta * (u - u_start)
            a_slip = ac_start + theta * (ac - ac_start)
            a_stuck = -(dQ_start + theta * (dQ - dQ_start)) / M
            v = (mc * vc + mw * vw) / M
            vc = vw = v
            demand = k * u - mc * dQ / M
            if abs(demand) <= mu_stick * N:
                stuck = True
                fr = demand
                ac = aw = -dQ / M
                event_acc = max(abs(a_slip), abs(a_stuck))
            else:
                direction = -1.0 if demand > 0 else 1.0
                fr = -mu_kinetic * N * direction
                ac = (-k * u + fr) / mc
                aw = (k * u - fr - dQ) / mw
                v_rel = (ac - aw) * (1.0 - theta) * dt
                vc = v + mw / M * v_rel
                vw = v - mc / M * v_rel
                a_rev = (-k * u_t - mu_kinetic * max(W + k * u_t, 0.0) * direction) / mc
                event_acc = max(abs(a_slip), abs(a_rev))
        buf[pos] = dQ
        buf[pos + n0] = dQ
        Q = Qo + dQ
        if not (math.isfinite(zw) and math.isfinite(dQ)):
            metrics[M_BAD_STEP] = i
            return
        # metrics (metrics.Accumulator.add)
        acc = max(abs(ac), event_acc)
        jj = int(whole) if frac >= xi_minus else int(whole) - 1  # floor(xi - xi_minus): the impact of this step
        if jj != impact:
            _close_impact(metrics, impact, complete, cur_q, cur_a)
            impact = jj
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
        if not stuck:
            slipped = True
        if broke:
            transitions += 1
        if keep:
            series[i, T_Q] = Q
            series[i, T_ZC] = zc
            series[i, T_ZW] = zw
            series[i, T_VC] = vc
            series[i, T_VW] = vw
            series[i, T_RAIL] = hist + c0 * dQ
            series[i, T_R] = r
            series[i, T_FR] = fr
            series[i, T_AC] = ac
            series[i, T_AW] = aw
            series[i, T_STUCK] = 1.0 if stuck else 0.0
    _close_impact(metrics, impact, complete, cur_q, cur_a)
    metrics[M_QMAX] = q_max
    metrics[M_QMIN] = q_min
    metrics[M_DQMAX] = dq_max
    metrics[M_LOSS] = loss
    metrics[M_ACC] = acc_max
    metrics[M_SLIPPED] = 1.0 if slipped else 0.0
    metrics[M_TRANSITIONS] = transitions
    metrics[M_BAD_STEP] = -1.0
    metrics[M_LOSS_LONGEST] = loss_longest
    metrics[M_LOSS_COUNT] = loss_count


def warm_up() -> None:
    """Compile (or load from numba's cache) the time loop for the argument types :func:`solve_fast` uses,
    with a one-step march on dummy data; workers forked afterwards inherit the machine code."""
    near = np.full(2, 1e-9)
    poles = np.zeros(1, dtype=np.complex128)
    metrics = np.zeros(N_METRICS)
    _march(1, 1e-5, 1.0, 0.5, 0.0, 0.01, 1e5, True, 1e9, 1e11, 1e-4, near, poles, poles.copy(),
           1e4, 1e3, 1e6, 0.3, 0.3, 1e5, 0, np.zeros((1, 11)), False, metrics, np.zeros(1, dtype=np.bool_))  # fmt: skip


def _run_march(n: int, *args: Any) -> None:
    """``_march(n, *args)``; a long one in a thread (the loop releases the GIL), so that Ctrl-C, which only
    the main thread receives, raises KeyboardInterrupt within a few ms: the loop is told to stop, and
    waited for, so that nothing is left running."""
    stop = np.zeros(1, dtype=np.bool_)
    if n <= THREAD_STEPS or threading.current_thread() is not threading.main_thread():
        _march(n, *args, stop)  # type: ignore[call-arg]
        return
    worker = threading.Thread(target=_march, args=(n, *args, stop), name="wheelflat-march", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.2)
    except BaseException:
        stop[0] = True
        worker.join()
        raise


def solve_fast(
    *,
    wagon: Wagon,
    track: Track,
    contact: Contact,
    flat: Flat,
    speed: float,
    settings: SolverSettings,
    kernel: TrackKernel | None = None,
    keep_series: bool = True,
) -> dict[str, Any]:
    """Simulate one run with the fast solver (see the module docstring for the contract).

    Parameters
    ----------
    wagon, track, contact, flat : model parameters (SI)
    speed : V [m/s]
    settings : time step [s], window [rev], Green's function settings
    kernel : a precomputed :class:`TrackKernel` for (track, speed, dt), else from the cache
    keep_series : False keeps only the metrics (no arrays of the window's length)
    """
    check_run(wagon, track, contact, flat, speed, settings)
    n = window_steps(wagon, speed, settings)
    if keep_series:
        check_series_memory(n, settings)
    if kernel is None:
        kernel = track_kernel(track, speed, settings)
    elif not (math.isclose(kernel.dt, settings.dt) and math.isclose(kernel.speed, speed)):
        raise ParameterError(f"track kernel is for dt={kernel.dt:g} s, V={kernel.speed:g} m/s, not this run")
    Qo = wagon.static_load
    kH = linear_stiffness(Qo, contact)
    hertz = contact.law == "hertz"
    delta_o = static_deflection(Qo, contact.hertz_constant) if hertz else Qo / kH
    series = np.zeros((n + 1 if keep_series else 1, 11))
    metrics = np.zeros(N_METRICS)
    passages = Passages.of(wagon.wheel_radius, flat.length, settings.revolutions)
    _run_march(
        n,
        settings.dt,
        float(speed),
        wagon.wheel_radius,
        flat.depth,
        0.5 * flat.length,
        Qo,
        hertz,
        kH,
        contact.hertz_constant,
        delta_o,
        np.ascontiguousarray(kernel.near),
        np.ascontiguousarray(kernel.poles),
        np.ascontiguousarray(kernel.residues),
        wagon.carbody_mass,
        wagon.wheel_mass,
        wagon.suspension_stiffness,
        wagon.friction_kinetic,
        max(wagon.friction_static, wagon.friction_kinetic),
        wagon.carbody_mass * wagon.gravity,
        passages.complete,
        series,
        keep_series,
        metrics,
    )
    if metrics[M_BAD_STEP] >= 0:
        step = int(metrics[M_BAD_STEP])
        raise NumericalError(f"non-finite state at step {step} (t = {step * settings.dt:.6g} s)")
    dt = settings.dt
    m = metrics
    out: dict[str, Any] = {
        "metrics": solver_metrics(
            m[M_QMAX],
            m[M_QMIN],
            m[M_DQMAX],
            m[M_LOSS] * dt,
            m[M_LOSS_LONGEST] * dt,
            int(m[M_LOSS_COUNT]),
            m[M_ACC],
            bool(m[M_SLIPPED]),
            int(m[M_TRANSITIONS]),
            passages.complete,
            (m[M_FIRST_Q], m[M_FIRST_A]),
            (m[M_LAST_Q], m[M_LAST_A]),
        )  # fmt: skip
    }
    if keep_series:
        s = series
        out.update(
            {
                "t": np.arange(n + 1) * settings.dt,
                "Q": s[:, T_Q].copy(),
                "dQ": s[:, T_Q] - Qo,
                "zc": s[:, T_ZC].copy(),
                "zw": s[:, T_ZW].copy(),
                "vc": s[:, T_VC].copy(),
                "vw": s[:, T_VW].copy(),
                "rail": s[:, T_RAIL].copy(),
                "r": s[:, T_R].copy(),
                "friction": s[:, T_FR].copy(),
                "elastic": wagon.suspension_stiffness * (s[:, T_ZC] - s[:, T_ZW]),
                "ac": s[:, T_AC].copy(),
                "aw": s[:, T_AW].copy(),
                "stuck": s[:, T_STUCK] > 0.5,
            }
        )
    return out

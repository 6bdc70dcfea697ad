"""The compiled time loop for any vehicle layout: bodies, suspension elements and wheels as arrays.

:func:`march_any` does the arithmetic of :func:`wheelflat.model.vehicle.step` over the compiled arrays of a
:class:`wheelflat.model.system.System` (the number of wheels, friction elements and kernels is data). The quarter
wagon runs on :mod:`wheelflat.solve.quarter_loop`, the same step with its state in scalars, which numba keeps in
registers, and other layouts on the same step written out for them by :mod:`wheelflat.solve.layout_loop`, which
calls this module's event routines; tests hold them all to the reference.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._util.jit import njit
from ..inputs.table import (
    COSINE_FLAT,
    P_COUNT,
    P_DEPTH,
    P_HALF,
    P_OFFSET,
    P_RADIUS,
    P_SPEED,
    P_START,
    P_STEP,
    P_XI_MINUS,
    P_XI_PLUS,
    PATH,
    RAIL_PATH,
    check_kinds,
)
from ..model.contact import solve_contact
from ..model.system import System
from ..model.vehicle import link_force, solve_small
from ..track.memory import TrackMemory, commit, history, ring_position, tables
from ..track.ring_memory import RingMemory, no_ring, ring_commit, ring_history
from .loop_parts import (
    CHECK_EVERY,
    KEEP_ALL,
    KEEP_FORCES,
    M_BAD_STEP,
    M_FIRST_Q,
    M_LAST_A,
    N_TALLY,
    along_path,
    put_tally,
    tally_end,
    tally_of,
    tally_start,
    tally_step,
)

compiled_solve_small = njit(cache=True, nogil=True)(solve_small)
compiled_link_force = njit(cache=True, nogil=True)(link_force)


@njit(cache=True, nogil=True, inline="always")
def wheel_inputs(
    i: int, dt: float, in_wheel: np.ndarray, in_kind: np.ndarray, in_par: np.ndarray, in_paths: np.ndarray,
    r: np.ndarray,
) -> None:  # fmt: skip
    """Each wheel's input at step i, Eqs. (13)-(15), into ``r`` [m]: the sum of its terms (the paper's flat in
    closed form, sampled paths over the wheel's turn or along the track; :mod:`wheelflat.inputs.table`). Inlined
    where it is called (the array loop and the generated ones)."""
    r[:] = 0.0
    for term in range(in_kind.size):
        radius = in_par[term, P_RADIUS]
        xi = in_par[term, P_SPEED] * (i * dt) / (2.0 * math.pi * radius)
        frac = xi - math.floor(xi)
        if in_kind[term] == COSINE_FLAT:
            xi_minus = in_par[term, P_XI_MINUS]
            if frac >= xi_minus and frac <= in_par[term, P_XI_PLUS]:
                phase = 2.0 * math.pi**2 * radius / in_par[term, P_HALF] * (frac - xi_minus)
                r[in_wheel[term]] += 0.5 * in_par[term, P_DEPTH] * (1.0 - math.cos(phase))
        elif in_kind[term] == PATH or in_kind[term] == RAIL_PATH:
            # a sampled path: over the wheel's turn (inputs._sample_path) or along the track (_sample_rail_path)
            where = frac if in_kind[term] == PATH else in_par[term, P_SPEED] * (i * dt)
            index = (where - in_par[term, P_START]) / in_par[term, P_STEP]
            off, count = int(in_par[term, P_OFFSET]), int(in_par[term, P_COUNT])
            r[in_wheel[term]] += along_path(in_paths, off, count, index)


@njit(cache=True, nogil=True, inline="always")
def _solve_stuck(
    coupling: np.ndarray, idx: np.ndarray, ns: int, rhs: np.ndarray, lam: np.ndarray, g: np.ndarray
) -> None:  # fmt: skip
    """The constraint forces of several stuck elements, ``G_SS lam = rhs`` (vehicle.forces), with G_SS
    written row by row into the work array ``g``; ``rhs`` is overwritten. Inlined where it is called."""
    for p in range(ns):
        for q in range(ns):
            g[p * ns + q] = coupling[idx[p], idx[q]]
    compiled_solve_small(g, rhs, lam, ns)


@njit(cache=True, nogil=True, inline="always")
def _deflections(
    shape: np.ndarray, z: np.ndarray, preload: np.ndarray, stiffness: np.ndarray, series_k: np.ndarray,
    slider: np.ndarray, mu_stick: np.ndarray, mu_k: np.ndarray, u: np.ndarray, N: np.ndarray, link: np.ndarray,
    stuck: np.ndarray, direction: np.ndarray, broke: np.ndarray, check: bool,
) -> None:  # fmt: skip
    """The first part of vehicle.forces: each element's deflection u and load N, and the link law's forces
    (vehicle.link_force; with ``check`` its sliders break away or stick again, breakaways marked in
    ``broke``). Inlined where it is called (no call a step)."""
    nel, ndof = shape.shape
    for e in range(nel):
        ue = 0.0
        for d in range(ndof):
            ue += shape[e, d] * z[d]
        u[e] = ue
        N[e] = max(preload[e] + stiffness[e] * ue, 0.0)  # Eq. (4)
        if not math.isinf(series_k[e]):  # the link law
            was = stuck[e]
            link[e], stuck[e], direction[e] = compiled_link_force(
                series_k[e], ue, slider[e], N[e], mu_stick[e], mu_k[e], stuck[e], direction[e], check
            )
            if was and not stuck[e]:
                broke[e] = True


@njit(cache=True, nogil=True)
def _forces(
    veh: tuple, z: np.ndarray, dQ: np.ndarray, stuck: np.ndarray, direction: np.ndarray, demand: np.ndarray,
    friction: np.ndarray, a: np.ndarray, broke: np.ndarray, check: bool, work: tuple,
) -> None:  # fmt: skip
    """vehicle.forces over arrays: friction forces and accelerations for z, dQ and the stuck set; with
    ``check``, locked elements over their limit break loose (marked in ``broke``).
    ``veh`` is (mass, shape, stiffness, preload, mu_k, mu_stick, coupling, wheel_dof, series_k, slider,
    springs), ``work`` the work arrays (u, N, f, idx, rhs, lam, link, g)."""
    mass, shape, stiffness, preload, mu_k, mu_stick, coupling, wheel_dof, series_k, slider, springs = veh
    u, N, f, idx, rhs, lam, link, g = work
    nel, ndof = shape.shape
    ns = 0
    _deflections(shape, z, preload, stiffness, series_k, slider, mu_stick, mu_k, u, N, link, stuck, direction, broke,
                 check)  # fmt: skip
    while True:
        for d in range(ndof):
            f[d] = 0.0
        for e in range(nel):
            ue = u[e]
            if not math.isinf(series_k[e]):
                slip = link[e]
            else:
                slip = 0.0 if stuck[e] else -mu_k[e] * N[e] * direction[e]  # Eq. (4), slip
            coef = -stiffness[e] * ue + slip
            for d in range(ndof):
                f[d] += shape[e, d] * coef
        for d in range(ndof):
            ks_z = 0.0
            for j in range(ndof):
                ks_z += springs[d, j] * z[j]
            f[d] -= ks_z
        for w in range(wheel_dof.size):
            f[wheel_dof[w]] -= dQ[w]
        ns = 0
        for e in range(nel):
            if stuck[e] and math.isinf(series_k[e]):
                idx[ns] = e
                ns += 1
        for p in range(ns):
            e = idx[p]
            r = 0.0
            for d in range(ndof):
                r += shape[e, d] * (f[d] / mass[d])
            rhs[p] = -r
        if ns == 1:
            lam[0] = rhs[0] / coupling[idx[0], idx[0]]
        elif ns > 1:
            _solve_stuck(coupling, idx, ns, rhs, lam, g)
        worst = -1
        excess = 0.0
        for p in range(ns):
            e = idx[p]
            demand[e] = lam[p]
            over = abs(lam[p]) - mu_stick[e] * N[e]
            if check and over > excess:
                worst = e
                excess = over
        if worst < 0:
            break
        stuck[worst] = False
        direction[worst] = -1.0 if demand[worst] > 0 else 1.0
        broke[worst] = True
    for p in range(ns):
        e = idx[p]
        for d in range(ndof):
            f[d] += shape[e, d] * lam[p]
    for e in range(nel):
        if not math.isinf(series_k[e]):
            friction[e] = demand[e] = link[e]
        else:
            friction[e] = demand[e] if stuck[e] else -mu_k[e] * N[e] * direction[e]
    for d in range(ndof):
        a[d] = f[d] / mass[d]  # Eq. (3)


@njit(cache=True, nogil=True)
def _observed_at(
    veh: tuple, observed: np.ndarray, z: np.ndarray, dQ: np.ndarray, stuck: np.ndarray, direction: np.ndarray,
    scratch: tuple, work: tuple, event_acc: np.ndarray,
) -> None:  # fmt: skip
    """vehicle.observed_accelerations and _keep_largest: the observed accelerations at (z, dQ) with this stuck
    set and these directions, on copies in ``scratch`` (stuck, direction, demand, friction, a, broke), each
    kept in ``event_acc`` where it is the largest so far."""
    st, dr, dem, fr, acc, br = scratch
    st[:] = stuck
    dr[:] = direction
    _forces(veh, z, dQ, st, dr, dem, fr, acc, br, False, work)
    nobs, ndof = observed.shape
    for k in range(nobs):
        out = 0.0
        for d in range(ndof):
            out += observed[k, d] * acc[d]
        event_acc[k] = max(event_acc[k], abs(out))


@njit(cache=True, nogil=True)
def _along(shape: np.ndarray, mass: np.ndarray, coupling: np.ndarray, e: int, x: np.ndarray, out: np.ndarray) -> None:
    """vehicle._along: the part of x that moves element e, ``M^-1 b (b . x) / (b M^-1 b)``, into out."""
    bx = 0.0
    for d in range(x.size):
        bx += shape[e, d] * x[d]
    scale = bx / coupling[e, e]
    for d in range(x.size):
        out[d] = shape[e, d] / mass[d] * scale


# The events of a step, out of the loop's line: they are rare, and written inline their code made every
# step slower (the compiler keeps less of the state in registers around it).
@njit(cache=True, nogil=True)
def breakaway(
    e: int, dt: float, veh: tuple, observed: np.ndarray, now: tuple, start: tuple, scratch: tuple, work_arrays: tuple,
    event_acc: np.ndarray,
) -> None:  # fmt: skip
    """vehicle.step: element e broke away inside the step. ``now`` is the step's end (z, v, a, dQ, stuck,
    direction, demand, friction, zt, dQt, work, awork, br_work), ``start`` its start (z0, a0, dQ0, fr0, N0,
    N1, bv0, stuck0, dir0; N1 the end's loads)."""
    mass, shape, _, _, _, mu_stick, coupling, _, _, _, _ = veh
    z, v, a, dQ, stuck, direction, demand, _, zt, dQt, work, awork, _ = now
    z0, _, dQ0, fr0, N0, N1, _, stuck0, dir0 = start
    sign = -direction[e]
    g0 = sign * fr0[e] - mu_stick[e] * N0[e]
    g1 = sign * demand[e] - mu_stick[e] * N1[e]
    theta = 0.0
    if g1 != g0:
        theta = min(max(g0 / (g0 - g1), 0.0), 1.0)
    for d in range(z.size):
        zt[d] = z0[d] + theta * (z[d] - z0[d])
    for w in range(dQ.size):
        dQt[w] = dQ0[w] + theta * (dQ[w] - dQ0[w])
    _observed_at(veh, observed, zt, dQt, stuck0, dir0, scratch, work_arrays, event_acc)
    _observed_at(veh, observed, zt, dQt, stuck, direction, scratch, work_arrays, event_acc)
    _along(shape, mass, coupling, e, v, work)
    _along(shape, mass, coupling, e, a, awork)
    for d in range(z.size):
        v[d] = v[d] - work[d] + (1.0 - theta) * dt * awork[d]


@njit(cache=True, nogil=True)
def restick(
    e: int, v_end: float, dt: float, veh: tuple, observed: np.ndarray, now: tuple, start: tuple, scratch: tuple,
    work_arrays: tuple, event_acc: np.ndarray,
) -> None:  # fmt: skip
    """vehicle.step: slipping element e's relative velocity (``v_end`` at the step's end) came to rest inside
    the step: it sticks, or its slip reverses at once. ``now`` and ``start`` as :func:`breakaway` has them."""
    mass, shape, _, _, _, _, coupling, _, _, _, _ = veh
    z, v, a, dQ, stuck, direction, demand, friction, zt, dQt, work, _, br_work = now
    z0, a0, dQ0, _, _, _, bv0, _, _ = start
    nobs, ndof = observed.shape
    v_start = bv0[e]
    theta = 1.0
    if v_start != v_end:
        theta = min(max(v_start / (v_start - v_end), 0.0), 1.0)
    for d in range(ndof):
        zt[d] = z0[d] + theta * (z[d] - z0[d])
    for w in range(dQ.size):
        dQt[w] = dQ0[w] + theta * (dQ[w] - dQ0[w])
    for k in range(nobs):
        o0 = 0.0
        o1 = 0.0
        for d in range(ndof):
            o0 += observed[k, d] * a0[d]
            o1 += observed[k, d] * a[d]
        event_acc[k] = max(event_acc[k], abs(o0 + theta * (o1 - o0)))
    _along(shape, mass, coupling, e, v, work)
    for d in range(ndof):
        v[d] = v[d] - work[d]  # momentum kept, b . v = 0
    stuck[e] = True
    br_work[:] = False
    _forces(veh, z, dQ, stuck, direction, demand, friction, a, br_work, True, work_arrays)
    _observed_at(veh, observed, zt, dQt, stuck, direction, scratch, work_arrays, event_acc)
    if br_work[e]:
        # the slip reverses at once and has slipped the rest of the step the other way
        _along(shape, mass, coupling, e, a, work)
        for d in range(ndof):
            v[d] = v[d] + (1.0 - theta) * dt * work[d]


@njit(cache=True, fastmath=False, nogil=True)
def march_any(
    n: int, dt: float,
    mass: np.ndarray, shape: np.ndarray, stiffness: np.ndarray, preload: np.ndarray, mu_k: np.ndarray,
    mu_stick: np.ndarray, coupling: np.ndarray, wheel_dof: np.ndarray, observed: np.ndarray,
    element_wheel: np.ndarray, series_k: np.ndarray, springs: np.ndarray,
    Qo: np.ndarray, hertz: np.ndarray, kH: np.ndarray, CH: np.ndarray, delta_o: np.ndarray,
    in_wheel: np.ndarray, in_kind: np.ndarray, in_par: np.ndarray, impact_term: int, in_paths: np.ndarray,
    compliance: np.ndarray, near: np.ndarray, lengths: np.ndarray, terms: np.ndarray, tail: np.ndarray,
    ring: tuple, complete: int, series: tuple, keep: int, metrics: np.ndarray, extra: np.ndarray, stop: np.ndarray,
) -> None:  # fmt: skip
    nel, ndof = shape.shape
    nw = wheel_dof.size
    nobs = observed.shape[0]
    n0 = near.size // (nw * nw)
    sz, sv, sa, sq, srail, sr, sfr, sst = series
    # the track memory's state: ring buffers of the last n0 forces, the tail's recursions (MemoryTables.buffers)
    buf = np.zeros(nw * 2 * n0)
    tail_state = np.zeros(tail.size // 2)
    pos = 0  # the ring position of step 0
    # the discrete track's modes (wheelflat.track.ring_memory, RingMemory.arrays), in place of the memory's
    # weights where it has any
    r_coef, r_weights, r_table, r_lag0, r_par, r_start, r_static, r_deflection, r_state, r_work, r_shapes = ring
    on_ring = r_weights.size > 0
    # the vehicle's state and work arrays
    z = np.zeros(ndof)
    v = np.zeros(ndof)
    a = np.zeros(ndof)
    z0 = np.zeros(ndof)
    a0 = np.zeros(ndof)
    vh = np.zeros(ndof)
    zt = np.zeros(ndof)
    work = np.zeros(ndof)
    fwork = np.zeros(ndof)
    awork = np.zeros(ndof)
    friction = np.zeros(nel)
    fr0 = np.zeros(nel)
    stuck = np.ones(nel, dtype=np.bool_)
    stuck0 = np.ones(nel, dtype=np.bool_)
    st_work = np.ones(nel, dtype=np.bool_)
    direction = np.zeros(nel)
    dir0 = np.zeros(nel)
    dir_work = np.zeros(nel)
    demand = np.zeros(nel)
    dem_work = np.zeros(nel)
    fr_work = np.zeros(nel)
    broke = np.zeros(nel, dtype=np.bool_)
    br_work = np.zeros(nel, dtype=np.bool_)
    bv0 = np.zeros(nel)
    N0 = np.zeros(nel)
    N1 = np.zeros(nel)
    u = np.zeros(nel)
    Nw = np.zeros(nel)
    idx = np.zeros(nel, dtype=np.int64)
    rhs = np.zeros(nel)
    lam = np.zeros(nel)
    link = np.zeros(nel)
    slider = np.zeros(nel)
    dQ = np.zeros(nw)
    dQ0 = np.zeros(nw)
    dQt = np.zeros(nw)
    hist = np.zeros(nw)
    r = np.zeros(nw)
    c0 = np.zeros(nw)
    for w in range(nw):
        c0[w] = compliance[w]
    veh = (mass, shape, stiffness, preload, mu_k, mu_stick, coupling, wheel_dof, series_k, slider, springs)
    gwork = np.zeros(nel * nel)
    work_arrays = (u, Nw, fwork, idx, rhs, lam, link, gwork)
    sbroke = np.zeros(nel, dtype=np.bool_)
    scratch = (st_work, dir_work, dem_work, fr_work, awork, sbroke)
    now = (z, v, a, dQ, stuck, direction, demand, friction, zt, dQt, work, awork, br_work)
    start = (z0, a0, dQ0, fr0, N0, N1, bv0, stuck0, dir0)
    imp_speed = in_par[impact_term, P_SPEED] if impact_term >= 0 else 0.0
    imp_radius = in_par[impact_term, P_RADIUS] if impact_term >= 0 else 1.0
    imp_xi_minus = 0.0  # where the impacts' passages start [rev]
    if impact_term >= 0:
        imp_xi_minus = in_par[impact_term, P_XI_MINUS if in_kind[impact_term] == COSINE_FLAT else P_START]
    # each wheel's metrics (metrics.Accumulator), over the flat's impacts
    tally = np.zeros((nw, N_TALLY))  # loop_parts.tally_step's running metrics, a row per wheel
    for w in range(nw):
        put_tally(tally[w], tally_start(Qo[w]))
    slipped = np.zeros(nw, dtype=np.bool_)
    transitions = np.zeros(nw, dtype=np.int64)
    impact = -1
    event_acc = np.zeros(nobs)
    extra[:] = 0.0
    metrics[:, M_FIRST_Q : M_LAST_A + 1] = math.nan  # set by close_impact
    if keep:
        for w in range(nw):
            sq[0, w] = Qo[w]
        for e in range(nel):
            sst[0, e] = True
    for i in range(1, n + 1):
        if (i & CHECK_EVERY) == 0 and stop[0]:  # asked to stop (Ctrl-C, see _run_march)
            metrics[0, M_BAD_STEP] = -2.0
            return
        wheel_inputs(i, dt, in_wheel, in_kind, in_par, in_paths, r)  # Eqs. (13)-(15)
        if on_ring:
            ring_history(i, r_coef, r_weights, r_table, r_lag0, r_par, r_start, r_static, r_deflection, r_state,
                         r_work, r_shapes, hist, c0)  # fmt: skip
        else:
            pos = ring_position(pos, n0)
            history(near, lengths, terms, tail, buf, tail_state, pos, hist)
        # velocity Verlet: kick, drift (vehicle.step)
        for e in range(nel):
            bve = 0.0
            for d in range(ndof):
                bve += shape[e, d] * v[d]
            bv0[e] = bve
            fr0[e] = friction[e]
            stuck0[e] = stuck[e]
            dir0[e] = direction[e]
            N0[e] = max(preload[e] + stiffness[e] * u[e], 0.0)
            broke[e] = False
        for d in range(ndof):
            z0[d] = z[d]
            a0[d] = a[d]
            vh[d] = v[d] + 0.5 * dt * a[d]
            z[d] += dt * vh[d]
        for w in range(nw):
            dQ0[w] = dQ[w]
            dQ[w] = (
                solve_contact(delta_o[w] + z[wheel_dof[w]] - hist[w] - r[w], c0[w], Qo[w], hertz[w], kH[w], CH[w])
                - Qo[w]
            )  # Eq. (18)
        # forces (vehicle.forces, written out here: a call a step with the vehicle's arrays would cost more
        # than the step, as numba counts references to every array argument of a call)
        _deflections(shape, z, preload, stiffness, series_k, slider, mu_stick, mu_k, u, Nw, link, stuck, direction,
                     broke, True)  # fmt: skip
        while True:
            for d in range(ndof):
                fwork[d] = 0.0
            for e in range(nel):
                ue = u[e]
                if not math.isinf(series_k[e]):
                    slip = link[e]
                else:
                    slip = 0.0 if stuck[e] else -mu_k[e] * Nw[e] * direction[e]  # Eq. (4), slip
                coef = -stiffness[e] * ue + slip
                for d in range(ndof):
                    fwork[d] += shape[e, d] * coef
            for d in range(ndof):
                ks_z = 0.0
                for j in range(ndof):
                    ks_z += springs[d, j] * z[j]
                fwork[d] -= ks_z
            for w in range(nw):
                fwork[wheel_dof[w]] -= dQ[w]
            ns = 0
            for e in range(nel):
                if stuck[e] and math.isinf(series_k[e]):
                    idx[ns] = e
                    ns += 1
            for q in range(ns):
                e = idx[q]
                rr = 0.0
                for d in range(ndof):
                    rr += shape[e, d] * (fwork[d] / mass[d])
                rhs[q] = -rr
            if ns == 1:
                lam[0] = rhs[0] / coupling[idx[0], idx[0]]
            elif ns > 1:
                _solve_stuck(coupling, idx, ns, rhs, lam, gwork)
            worst = -1
            excess = 0.0
            for q in range(ns):
                e = idx[q]
                demand[e] = lam[q]
                over = abs(lam[q]) - mu_stick[e] * Nw[e]
                if over > excess:
                    worst = e
                    excess = over
            if worst < 0:
                break
            stuck[worst] = False
            direction[worst] = -1.0 if demand[worst] > 0 else 1.0
            broke[worst] = True
        for q in range(ns):
            e = idx[q]
            for d in range(ndof):
                fwork[d] += shape[e, d] * lam[q]
        for e in range(nel):
            if not math.isinf(series_k[e]):
                friction[e] = demand[e] = link[e]
            else:
                friction[e] = demand[e] if stuck[e] else -mu_k[e] * Nw[e] * direction[e]
        for d in range(ndof):
            a[d] = fwork[d] / mass[d]  # Eq. (3)
        for e in range(nel):
            N1[e] = Nw[e]
        for d in range(ndof):
            v[d] = vh[d] + 0.5 * dt * a[d]
        event_acc[:] = 0.0
        for e in range(nel):
            if not math.isinf(series_k[e]):
                continue  # the link law's force is continuous in the state: no event in the step
            if broke[e]:
                breakaway(e, dt, veh, observed, now, start, scratch, work_arrays, event_acc)
            elif (not stuck0[e]) and (not stuck[e]):
                v_end = 0.0
                for d in range(ndof):
                    v_end += shape[e, d] * v[d]
                if v_end * direction[e] <= 0.0:
                    restick(e, v_end, dt, veh, observed, now, start, scratch, work_arrays, event_acc)
        for e in range(nel):
            u[e] = 0.0
            for d in range(ndof):
                u[e] += shape[e, d] * z[d]
            if not math.isinf(series_k[e]) and not stuck[e]:
                slider[e] = u[e] + friction[e] / series_k[e]  # vehicle.commit_sliders
        if on_ring:
            ring_commit(r_coef, r_static, r_state, r_work, r_shapes, dQ)
        else:
            commit(buf, pos, dQ)
        finite = True
        for d in range(ndof):
            finite = finite and math.isfinite(z[d])
        for w in range(nw):
            finite = finite and math.isfinite(dQ[w])
        if not finite:
            metrics[0, M_BAD_STEP] = i
            return
        # each wheel's metrics (metrics.Accumulator.add), the flat's impacts shared
        xi = imp_speed * (i * dt) / (2.0 * math.pi * imp_radius)
        whole = math.floor(xi)
        jj = int(whole) if xi - whole >= imp_xi_minus else int(whole) - 1  # floor(xi - xi-): this step's impact
        if impact_term < 0:
            jj = -1
        new_impact = jj != impact
        for w in range(nw):
            Q = Qo[w] + dQ[w]
            acc = 0.0
            for d in range(ndof):
                acc += observed[w, d] * a[d]
            acc = max(abs(acc), event_acc[w])
            put_tally(tally[w], tally_step(tally_of(tally[w]), metrics[w], new_impact, impact, complete, Q, Q - Qo[w],
                                           acc))  # fmt: skip
        impact = jj
        for k in range(nw, nobs):
            acc = 0.0
            for d in range(ndof):
                acc += observed[k, d] * a[d]
            extra[k - nw] = max(extra[k - nw], abs(acc), event_acc[k])
        for e in range(nel):
            if not stuck[e]:
                slipped[element_wheel[e]] = True
            if broke[e]:
                transitions[element_wheel[e]] += 1
        if keep:  # KEEP_FORCES and up: the forces and accelerations; KEEP_ALL: the rest too
            for d in range(ndof):
                sa[i, d] = a[d]
            for w in range(nw):
                sq[i, w] = Qo[w] + dQ[w]
        if keep > KEEP_FORCES:
            for d in range(ndof):
                sz[i, d] = z[d]
                sv[i, d] = v[d]
            for w in range(nw):
                srail[i, w] = hist[w] + c0[w] * dQ[w]
                sr[i, w] = r[w]
            for e in range(nel):
                sfr[i, e] = friction[e]
                sst[i, e] = stuck[e]
    for w in range(nw):
        tally_end(tally_of(tally[w]), metrics[w], impact, complete, slipped[w], transitions[w])
    metrics[0, M_BAD_STEP] = -1.0


#: the input kinds the loop evaluates (in its inputs block)
KNOWN_KINDS = {COSINE_FLAT, PATH, RAIL_PATH}


def any_arguments(system: System, memory: TrackMemory | RingMemory) -> tuple[Any, ...]:
    """The arrays of ``system`` and ``memory`` in the order :func:`_march` takes them (after n, dt)."""
    veh, con, inp = system.vehicle, system.contacts, system.inputs
    check_kinds(inp, KNOWN_KINDS, "the fast solver")
    nw = veh.n_wheels
    if isinstance(memory, RingMemory):
        ring = memory.arrays()
        memory = TrackMemory(np.zeros((nw, nw, 2)), np.zeros((nw, nw, 0)), np.zeros((nw, nw, 0)))
        compliance = np.zeros(nw)  # the ring's changes every step: ring_history gives it
    else:
        ring = no_ring(nw)
        compliance = memory.compliance
    flat = tables(memory)
    return (
        veh.mass, veh.shape, veh.stiffness, veh.preload, veh.mu_kinetic, veh.mu_stick, veh.coupling, veh.wheel_dof,
        veh.observed, veh.element_wheel, veh.series_stiffness, veh.springs, con.static_load, con.hertz, con.stiffness,
        con.hertz_constant, con.static_deflection, inp.wheel, inp.kind, np.ascontiguousarray(inp.params, dtype=float),
        inp.impact_term, inp.paths, compliance, flat.near, flat.lengths, flat.terms, flat.tail, ring,
    )  # fmt: skip


#: the series blocks, in the order of the ``series`` tuple: per coordinate, per wheel, per element
SERIES = ("z", "v", "a", "Q", "rail", "r", "friction", "stuck")
#: the series blocks kept with KEEP_FORCES (:data:`wheelflat.solve.loop_parts.KEEP_FORCES`)
FORCE_SERIES = ("a", "Q")


def series_blocks(system: System, rows: int, keep: int = KEEP_ALL) -> tuple[np.ndarray, ...]:
    """Empty series blocks (:data:`SERIES`), rows x (coordinates, wheels or elements); with ``keep`` =
    KEEP_FORCES, those not in :data:`FORCE_SERIES` one row only (the loop's first, never written past)."""
    veh = system.vehicle
    nd, nw, ne = len(veh.dofs), veh.n_wheels, veh.n_elements
    blocks = [np.zeros((rows if keep != KEEP_FORCES or name in FORCE_SERIES else 1, k))
              for name, k in zip(SERIES, (nd, nd, nd, nw, nw, nw, ne, ne), strict=True)]  # fmt: skip
    blocks[-1] = blocks[-1].astype(np.bool_)
    return tuple(blocks)

"""The array loop's step written out for one vehicle layout, its state in scalars (issue 15's speed).

:func:`wheelflat.solve.array_loop.march_any` runs any layout over arrays, and pays for it: every quantity goes
through memory, where the compiler cannot tell one small array from another, and the quarter wagon's own
loop (:mod:`wheelflat.solve.quarter_loop`), the same step with its state in scalars, runs it in a third of the
time. This module writes the same step for a given layout (its numbers of coordinates, elements, wheels and
observed accelerations, which coordinate each wheel is, which wheel each element carries, which elements
carry the link law; :class:`Layout`), every coordinate, element and wheel a scalar of its own, and compiles
it. The numbers (masses, stiffnesses, friction, contacts, track memory) stay arguments: one compiled loop
serves every wagon of a layout. The source is generated from this one template, so that any vehicle of up
to :data:`MAX_ELEMENTS` friction elements is data, not a new loop; it is written to a file in the compiled
code's cache folder (named after its text, rewritten only where the file's text differs) so that numba can
cache what it compiles.

The track memory's history is :func:`wheelflat.track.memory.history` with its loop over the pairs of wheels
written out too (the same sums in the same order). The rare parts of a step stay the array loop's: a
breakaway or a slip coming to rest inside the step packs the scalars into arrays and calls
:func:`wheelflat.solve.array_loop.breakaway` or :func:`~wheelflat.solve.array_loop.restick`.
The stuck set's constraint forces use the inverse of the stuck elements' coupling matrix, one per stuck set,
made before the march (:func:`inverses`), where the array loop solves the same system each step by Gaussian
elimination: the two agree to round-off. Tests hold this loop to the array loop and to the reference.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._util.jit import cache_folder
from ..model.system import System
from ..track.memory import TrackMemory
from .array_loop import any_arguments

#: the most friction elements a generated loop takes (it keeps the inverse of every stuck set's coupling
#: matrix, 2^elements of them); a vehicle with more runs on the array loop
MAX_ELEMENTS = 4


@dataclass(frozen=True)
class Layout:
    """What the generated loop's text depends on: the vehicle's structure, not its numbers.

    Attributes
    ----------
    dofs, elements, wheels, observed : the numbers of coordinates, suspension elements, wheels and observed
        accelerations [-]
    wheel_dof : each wheel's coordinate
    element_wheel : the wheel each element's slip is counted for
    link : whether each element carries the link law (a finite series stiffness)
    springs : the places (row, column) of the linear springs' stiffness matrix that are not zero
        (:attr:`wheelflat.model.vehicle.Vehicle.springs`), in row order
    """

    dofs: int
    elements: int
    wheels: int
    observed: int
    wheel_dof: tuple[int, ...]
    element_wheel: tuple[int, ...]
    link: tuple[bool, ...]
    springs: tuple[tuple[int, int], ...] = ()


def layout_of(system: System) -> Layout | None:
    """The layout of ``system``'s vehicle, or None where a generated loop does not take it (more than
    :data:`MAX_ELEMENTS` elements, or a stuck set whose coupling matrix cannot be inverted)."""
    veh = system.vehicle
    if veh.n_elements > MAX_ELEMENTS:
        return None
    link = _links(system)
    try:
        inverses(veh.coupling, ~link)
    except np.linalg.LinAlgError:
        return None
    assert veh.springs is not None
    return Layout(
        len(veh.dofs), veh.n_elements, veh.n_wheels, len(veh.observed), tuple(int(d) for d in veh.wheel_dof),
        tuple(int(w) for w in veh.element_wheel), tuple(bool(x) for x in link),
        tuple((int(i), int(j)) for i, j in zip(*np.nonzero(veh.springs), strict=True)),
    )  # fmt: skip


def _links(system: System) -> np.ndarray:
    """Whether each element of ``system``'s vehicle carries the link law (a finite series stiffness)."""
    ks = system.vehicle.series_stiffness
    assert ks is not None  # made by Vehicle.__post_init__
    return np.isfinite(ks)


def inverses(coupling: np.ndarray, coulomb: np.ndarray) -> np.ndarray:
    """``out[mask]``: the inverse of the coupling matrix ``G_SS`` of the stuck set S whose elements are the
    bits of ``mask`` (zero outside S; only the paper's elements, ``coulomb``, stick as constraints)
    [1 / (m/s^2 per N)]. Raises numpy's LinAlgError for a singular one."""
    nel = coupling.shape[0]
    out = np.zeros((1 << nel, nel, nel))
    for mask in range(1, 1 << nel):
        s = [e for e in range(nel) if mask >> e & 1]
        if all(coulomb[e] for e in s):
            out[mask][np.ix_(s, s)] = np.linalg.inv(coupling[np.ix_(s, s)])
    return out


def layout_arguments(system: System, memory: TrackMemory) -> tuple[Any, ...]:
    """The arrays the generated loop takes after n, dt: :func:`wheelflat.solve.array_loop.any_arguments`'s but the
    discrete track's (a march on it runs on the array loop) and the stuck sets' inverses."""
    return (*any_arguments(system, memory)[:-1], inverses(system.vehicle.coupling, ~_links(system)))


def _sum(terms: list[str]) -> str:
    """``0.0 + t0 + t1 ...``: the array loop's running sum from zero, in its order."""
    return " + ".join(["0.0", *terms])


def source(lay: Layout) -> str:  # noqa: C901 - one template, read top to bottom
    """The generated loop's Python source for the layout ``lay``: a function ``march`` that takes
    :func:`layout_arguments` as :func:`wheelflat.solve.array_loop.march_any` takes its own, and does its step."""
    D, E, W, K = range(lay.dofs), range(lay.elements), range(lay.wheels), range(lay.observed)
    coulomb = [e for e in E if not lay.link[e]]
    links = [e for e in E if lay.link[e]]
    out: list[str] = []

    def put(level: int, *lines: str) -> None:
        out.extend("    " * level + line for line in lines)

    def each(level: int, template: str, over: range | list[int]) -> None:
        for x in over:
            put(level, template.format(x=x))

    def event(level: int, call: str) -> None:
        """Pack the scalars into the array loop's arrays, call its event routine, unpack what it changes."""
        put(level, "if not ev:")
        put(level + 1, "event_acc[:] = 0.0", "ev = True")
        for d in D:
            put(level, f"z_[{d}] = z{d}; v_[{d}] = v{d}; a_[{d}] = a{d}; z0_[{d}] = zs{d}; a0_[{d}] = as{d}")
        for w in W:
            put(level, f"dQ_[{w}] = dQ{w}; dQ0_[{w}] = dQs{w}")
        for e in E:
            put(level, f"stuck_[{e}] = st{e}; direction_[{e}] = dr{e}; demand_[{e}] = dem{e}; friction_[{e}] = fr{e}")
            put(level, f"slider_[{e}] = sl{e}; fr0_[{e}] = frs{e}; stuck0_[{e}] = sts{e}; dir0_[{e}] = drs{e}")
            put(level, f"N1_[{e}] = N{e}; bv0_[{e}] = {_sum([f'b{e}_{d} * vs{d}' for d in D])}")
            put(level, f"N0_[{e}] = max(p{e} + k{e} * ({_sum([f'b{e}_{d} * zs{d}' for d in D])}), 0.0)")
        put(level, call)
        for d in D:
            put(level, f"v{d} = v_[{d}]; a{d} = a_[{d}]")
        for e in E:
            put(level, f"st{e} = stuck_[{e}]; dr{e} = direction_[{e}]; dem{e} = demand_[{e}]; fr{e} = friction_[{e}]")

    put(0, "import math", "", "import numpy as np", "")
    put(0, "from wheelflat._util.jit import njit")
    put(0, "from wheelflat.solve.loop_parts import CHECK_EVERY, KEEP_FORCES, M_BAD_STEP, M_FIRST_Q, M_LAST_A")
    put(0, "from wheelflat.solve.loop_parts import tally_end, tally_start, tally_step")
    put(0, "from wheelflat.model.contact import solve_contact")
    put(0, "from wheelflat.solve.array_loop import breakaway, compiled_link_force, restick, wheel_inputs")
    put(0, "from wheelflat.inputs.table import COSINE_FLAT, P_RADIUS, P_SPEED, P_START, P_XI_MINUS")
    put(0, "from wheelflat.track.memory import ring_position", "", "")
    put(0, f"# generated by wheelflat.solve.layout_loop.source for {lay!r}", "")
    _history(put, lay.wheels)
    put(0, "@njit(cache=True, fastmath=False, nogil=True)")
    put(0, "def march(")
    put(1, "n, dt, mass, shape, stiffness, preload, mu_k, mu_stick, coupling, wheel_dof, observed, element_wheel,")
    put(1, "series_k, springs, Qo, hertz, kH, CH, delta_o, in_wheel, in_kind, in_par, impact_term, in_paths,")
    put(1, "compliance, near, lengths, terms, tail, inverses, complete, series, keep, metrics, extra, stop,")
    put(0, "):")
    put(1, f"nw, nel, ndof, nobs = {lay.wheels}, {lay.elements}, {lay.dofs}, {lay.observed}")
    put(1, "n0 = near.size // (nw * nw)", "sz, sv, sa, sq, srail, sr, sfr, sst = series")
    put(1, "buf = np.zeros(nw * 2 * n0)", "tail_state = np.zeros(tail.size // 2)", "pos = 0")
    put(1, "hist = np.zeros(nw)", "r = np.zeros(nw)")
    put(1, "# the array loop's arrays, for its event routines")
    for name, size, kind in (
        ("z_ v_ a_ z0_ a0_ zt_ work_ awork_ fwork_", "ndof", ""), ("dQ_ dQ0_ dQt_", "nw", ""),
        ("direction_ demand_ friction_ slider_ fr0_ dir0_ N0_ N1_ bv0_ u_ Nw_ rhs_ lam_ link_ dem_w fr_w dir_w", "nel",
         ""), ("stuck_ stuck0_ br_work_ st_w sbroke", "nel", ", dtype=np.bool_"),
    ):  # fmt: skip
        for a in name.split():
            put(1, f"{a} = np.zeros({size}{kind})")
    put(1, "acc_w = np.zeros(ndof)", "idx_ = np.zeros(nel, dtype=np.int64)", "gwork_ = np.zeros(nel * nel)")
    put(1, "event_acc = np.zeros(nobs)")
    put(1, "veh = (mass, shape, stiffness, preload, mu_k, mu_stick, coupling, wheel_dof, series_k, slider_, springs)")
    put(1, "work_arrays = (u_, Nw_, fwork_, idx_, rhs_, lam_, link_, gwork_)")
    put(1, "scratch = (st_w, dir_w, dem_w, fr_w, acc_w, sbroke)")
    put(1, "now = (z_, v_, a_, dQ_, stuck_, direction_, demand_, friction_, zt_, dQt_, work_, awork_, br_work_)")
    put(1, "start = (z0_, a0_, dQ0_, fr0_, N0_, N1_, bv0_, stuck0_, dir0_)")
    put(1, "# the numbers, as scalars")
    each(1, "m{x} = mass[{x}]", D)
    for e in E:
        put(1, f"k{e} = stiffness[{e}]; p{e} = preload[{e}]; muk{e} = mu_k[{e}]; mus{e} = mu_stick[{e}]")
        put(1, "; ".join(f"b{e}_{d} = shape[{e}, {d}]" for d in D))
    each(1, "ks{x} = series_k[{x}]", links)
    for i, j in lay.springs:
        put(1, f"kk{i}_{j} = springs[{i}, {j}]")
    spring_rows = sorted({i for i, _ in lay.springs})
    for k in K:
        put(1, "; ".join(f"o{k}_{d} = observed[{k}, {d}]" for d in D))
    for w in W:
        put(1, f"Qo{w} = Qo[{w}]; hz{w} = hertz[{w}]; kH{w} = kH[{w}]; CH{w} = CH[{w}]; do{w} = delta_o[{w}]")
        put(1, f"c0{w} = compliance[{w}]")
    put(1, "# the state, at rest")
    each(1, "z{x} = v{x} = a{x} = 0.0", D)
    each(1, "fr{x} = dr{x} = dem{x} = sl{x} = lk{x} = 0.0; st{x} = True", E)
    each(1, "dQ{x} = 0.0", W)
    put(1, "imp_speed = in_par[impact_term, P_SPEED] if impact_term >= 0 else 0.0")
    put(1, "imp_radius = in_par[impact_term, P_RADIUS] if impact_term >= 0 else 1.0")
    put(1, "imp_xi_minus = 0.0")
    put(1, "if impact_term >= 0:")
    put(2, "imp_xi_minus = in_par[impact_term, P_XI_MINUS if in_kind[impact_term] == COSINE_FLAT else P_START]")
    each(1, "tally{x} = tally_start(Qo{x}); trans{x} = 0; slipped{x} = False", W)
    each(1, "ex{x} = 0.0", range(lay.wheels, lay.observed))
    put(1, "impact = -1", "extra[:] = 0.0", "metrics[:, M_FIRST_Q : M_LAST_A + 1] = math.nan")
    put(1, "if keep:")
    each(2, "sq[0, {x}] = Qo{x}", W)
    each(2, "sst[0, {x}] = True", E)
    put(1, "for i in range(1, n + 1):")
    put(2, "if (i & CHECK_EVERY) == 0 and stop[0]:")
    put(3, "metrics[0, M_BAD_STEP] = -2.0", "return")
    put(2, "wheel_inputs(i, dt, in_wheel, in_kind, in_par, in_paths, r)  # Eqs. (13)-(15)")
    put(2, "pos = ring_position(pos, n0)", "history(near, lengths, terms, tail, buf, tail_state, pos, hist)")
    put(2, "# velocity Verlet: kick, drift (vehicle.step); the step's start kept for its events")
    each(2, "frs{x} = fr{x}; sts{x} = st{x}; drs{x} = dr{x}; br{x} = False", E)
    each(2, "zs{x} = z{x}; as{x} = a{x}; vs{x} = v{x}; vh{x} = v{x} + 0.5 * dt * a{x}; z{x} += dt * vh{x}", D)
    for w in W:
        put(2, f"dQs{w} = dQ{w}")
        put(2, f"dQ{w} = solve_contact(do{w} + z{lay.wheel_dof[w]} - hist[{w}] - r[{w}], c0{w}, Qo{w}, hz{w}, kH{w}, "
               f"CH{w}) - Qo{w}  # Eq. (18)")  # fmt: skip
    put(2, "# forces (vehicle.forces): deflections and loads, the link law's forces")
    for e in E:
        put(2, f"u{e} = {_sum([f'b{e}_{d} * z{d}' for d in D])}", f"N{e} = max(p{e} + k{e} * u{e}, 0.0)  # Eq. (4)")
        if lay.link[e]:
            put(2, f"was = st{e}")
            law = f"compiled_link_force(ks{e}, u{e}, sl{e}, N{e}, mus{e}, muk{e}, st{e}, dr{e}, True)"
            put(2, f"lk{e}, st{e}, dr{e} = {law}")
            put(2, f"if was and not st{e}:")
            put(3, f"br{e} = True")
    for i in spring_rows:  # K_s z, the linear springs' forces
        put(2, f"sp{i} = {_sum([f'kk{i}_{j} * z{j}' for r, j in lay.springs if r == i])}")
    each(2, "lam{x} = 0.0", coulomb)
    put(2, "while True:")
    for e in E:
        slip = f"lk{e}" if lay.link[e] else f"(0.0 if st{e} else -muk{e} * N{e} * dr{e})"
        put(3, f"c{e} = -k{e} * u{e} + {slip}")
    for d in D:
        put(3, f"f{d} = {_sum([f'b{e}_{d} * c{e}' for e in E])}")
    each(3, "f{x} -= sp{x}", spring_rows)
    for w in W:
        put(3, f"f{lay.wheel_dof[w]} -= dQ{w}")
    put(3, "mask = 0")
    for e in coulomb:
        put(3, f"if st{e}:")
        put(4, f"mask |= {1 << e}")
    put(3, "worst = -1", "excess = 0.0")
    put(3, "if mask:" if coulomb else "if False:  # no element sticks as a constraint")
    if not coulomb:
        put(4, "pass")
    for e in coulomb:
        put(4, f"q{e} = -({_sum([f'b{e}_{d} * (f{d} / m{d})' for d in D])})")
    for e in coulomb:
        put(4, f"lam{e} = {_sum([f'inverses[mask, {e}, {g}] * q{g}' for g in coulomb])}")
    for e in coulomb:
        put(4, f"if st{e}:")
        put(5, f"dem{e} = lam{e}", f"over = abs(lam{e}) - mus{e} * N{e}", "if over > excess:")
        put(6, f"worst = {e}", "excess = over")
    put(3, "if worst < 0:")
    put(4, "break")
    for e in coulomb:
        put(3, f"if worst == {e}:")
        put(4, f"st{e} = False", f"dr{e} = -1.0 if dem{e} > 0 else 1.0", f"br{e} = True")
    for e in coulomb:
        put(2, f"if st{e}:")
        each(3, f"f{{x}} += b{e}_{{x}} * lam{e}", D)
    for e in E:
        if lay.link[e]:
            put(2, f"fr{e} = dem{e} = lk{e}")
        else:
            put(2, f"fr{e} = dem{e} if st{e} else -muk{e} * N{e} * dr{e}")
    each(2, "a{x} = f{x} / m{x}  # Eq. (3)", D)
    each(2, "v{x} = vh{x} + 0.5 * dt * a{x}", D)
    put(2, "# stick-slip events inside the step: the array loop's routines (fast_any)", "ev = False")
    for e in coulomb:
        put(2, f"if br{e}:")
        event(3, f"breakaway({e}, dt, veh, observed, now, start, scratch, work_arrays, event_acc)")
        put(2, f"elif (not sts{e}) and (not st{e}):")
        put(3, f"v_end = {_sum([f'b{e}_{d} * v{d}' for d in D])}", f"if v_end * dr{e} <= 0.0:")
        event(4, f"restick({e}, v_end, dt, veh, observed, now, start, scratch, work_arrays, event_acc)")
    for e in E:
        put(2, f"u{e} = {_sum([f'b{e}_{d} * z{d}' for d in D])}")
        if lay.link[e]:
            put(2, f"if not st{e}:")
            put(3, f"sl{e} = u{e} + fr{e} / ks{e}  # vehicle.commit_sliders")
    for w in W:
        put(2, f"buf[{w} * 2 * n0 + pos] = dQ{w}", f"buf[{w} * 2 * n0 + pos + n0] = dQ{w}")
    checks = " and ".join([f"math.isfinite(z{d})" for d in D] + [f"math.isfinite(dQ{w})" for w in W])
    put(2, f"if not ({checks}):")
    put(3, "metrics[0, M_BAD_STEP] = i", "return")
    put(2, "# each wheel's metrics (metrics.Accumulator.add), the flat's impacts shared")
    put(2, "xi = imp_speed * (i * dt) / (2.0 * math.pi * imp_radius)", "whole = math.floor(xi)")
    put(2, "jj = int(whole) if xi - whole >= imp_xi_minus else int(whole) - 1", "if impact_term < 0:")
    put(3, "jj = -1")
    put(2, "new_impact = jj != impact")
    for w in W:
        put(2, f"Q = Qo{w} + dQ{w}", f"acc = abs({_sum([f'o{w}_{d} * a{d}' for d in D])})", "if ev:")
        put(3, f"acc = max(acc, event_acc[{w}])")
        put(2, f"tally{w} = tally_step(tally{w}, metrics[{w}], new_impact, impact, complete, Q, Q - Qo{w}, acc)")
    put(2, "impact = jj")
    for k in range(lay.wheels, lay.observed):
        put(2, f"ex{k} = max(ex{k}, abs({_sum([f'o{k}_{d} * a{d}' for d in D])}))", "if ev:")
        put(3, f"ex{k} = max(ex{k}, event_acc[{k}])")
    for e in E:
        w = lay.element_wheel[e]
        put(2, f"if not st{e}:")
        put(3, f"slipped{w} = True")
        put(2, f"if br{e}:")
        put(3, f"trans{w} += 1")
    put(2, "if keep:  # KEEP_FORCES and up: the forces and accelerations; KEEP_ALL: the rest too")
    each(3, "sa[i, {x}] = a{x}", D)
    each(3, "sq[i, {x}] = Qo{x} + dQ{x}", W)
    put(2, "if keep > KEEP_FORCES:")
    each(3, "sz[i, {x}] = z{x}; sv[i, {x}] = v{x}", D)
    each(3, "srail[i, {x}] = hist[{x}] + c0{x} * dQ{x}; sr[i, {x}] = r[{x}]", W)
    each(3, "sfr[i, {x}] = fr{x}; sst[i, {x}] = st{x}", E)
    each(1, "tally_end(tally{x}, metrics[{x}], impact, complete, slipped{x}, trans{x})", W)
    each(1, "extra[{x} - nw] = ex{x}", range(lay.wheels, lay.observed))
    put(1, "metrics[0, M_BAD_STEP] = -1.0")
    return "\n".join(out) + "\n"


def _history(put: Callable[..., None], wheels: int) -> None:
    """:func:`wheelflat.track.memory.history` with its loop over the pairs of wheels written out (their tables'
    offsets constants), as the generated loop's ``history``: the same sums in the same order."""
    put(0, "# the memory's sums in the compiler's order, as memory.history has them (its comment says why)")
    put(0, '@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})')
    put(0, "def history(near, lengths, terms, tail, buf, state, pos, out):")
    put(1, f"n0 = np.uint64(near.size // {wheels * wheels})", f"nk = np.uint64(tail.size // {4 * wheels * wheels})")
    put(1, "upos = np.uint64(pos)")
    for a in range(wheels):
        put(1, "h = 0.0")
        for b in range(wheels):
            pair = a * wheels + b
            put(1, f"m = np.uint64(lengths[{a}, {b}])", f"x0 = np.uint64({2 * b}) * n0 + upos  # dQ_b[i - j] at x0 + j")
            put(1, f"c0 = np.uint64({pair}) * n0", f"t0 = np.uint64({4 * pair}) * nk")
            put(1, f"s0 = np.uint64({2 * pair}) * nk")
            put(1, "old = buf[x0 + m]", "part = 0.0", f"for k in range(np.uint64(terms[{a}, {b}])):")
            put(2, "pr, pi = tail[t0 + k], tail[t0 + nk + k]", "sr, si = state[s0 + k], state[s0 + nk + k]")
            put(2, "re = pr * sr - pi * si + tail[t0 + np.uint64(2) * nk + k] * old")
            put(2, "im = pr * si + pi * sr + tail[t0 + np.uint64(3) * nk + k] * old")
            put(2, "state[s0 + k] = re", "state[s0 + nk + k] = im", "part += re")
            put(1, "h += part", "part = 0.0", "for j in range(m):")
            put(2, "part += near[c0 + j] * buf[x0 + j]")
            put(1, "h += part")
        put(1, f"out[{a}] = h")
    put(0, "", "")


@functools.lru_cache(maxsize=16)
def loop_for(lay: Layout) -> Callable[..., None]:
    """The compiled loop of the layout ``lay``: :func:`source`'s text written to a file named after it in the
    compiled code's cache folder (where numba caches what it compiles from it; a file whose text differs is
    written again, through a temporary name), imported from there."""
    text = source(lay)
    name = "wheelflat_march_" + hashlib.sha256(text.encode()).hexdigest()[:16]
    path = _place(name, text)
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # where numba finds it again when it loads what it cached
    spec.loader.exec_module(module)
    return module.march  # type: ignore[no-any-return]


def _place(name: str, text: str) -> Path:
    """Where the generated source ``text`` lies: the cache folder's ``generated/<name>.py``, written there
    unless it already holds this text; a temporary folder where the cache folder cannot be written."""
    for folder in (Path(cache_folder()) / "generated", None):
        try:
            if folder is None:
                folder = Path(tempfile.mkdtemp(prefix="wheelflat-generated-"))
            folder.mkdir(parents=True, exist_ok=True)
            path = folder / f"{name}.py"
            if path.is_file() and path.read_text() == text:
                return path
            tmp = folder / f".{name}.{os.getpid()}.tmp"
            tmp.write_text(text)
            os.replace(tmp, path)
            return path
        except OSError:
            continue
    raise OSError("no folder to write the generated loop's source into (the cache folder and the temporary one)")

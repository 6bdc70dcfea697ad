"""What a fixed point of the track feels as the wagon passes (issue 16): the rail's displacement, bending moment
and shear force and the rail-seat load at track positions, as instruments fixed to the rail read them.

Track positions ``x`` are in metres along the track, positive in the direction of travel, with x = 0 where the
centre of the flat first meets the rail (under the flatted wheel, wheel 1 by default): the convention of the
rail defects (:attr:`wheelflat.model.scenario.Scenario.origin`). Wheel b is at ``x_b(t) = V t - origin + a_b``,
``a_b`` how far it is ahead of the flatted wheel, and a point x0 sees it at the distance ``xi = x0 - x_b(t)``
ahead of it, in the frame moving with the wheel.

A reading is the total an instrument gives: the static loads riding at V (the residues,
:func:`wheelflat.track.response.steady_response`, at each step's distance) and the dynamic response, every
wheel's dynamic force convolved with the quantity's kernel at that distance. The kernels at all distances come
from one wavenumber sum (:func:`offset_table`): each wavenumber's ramp response in the moving frame, summed
over a uniform grid of wavenumbers by an FFT, gives the kernel on a uniform grid of distances; a point reads it
by linear interpolation between the grid's distances, each side of the wheel apart (the shear jumps there by the
force). The dynamic response is kept within :data:`REACH` of each wheel.

A reading sums the force's history through its distance's kernel, which changes every step: the kernels are
split (:func:`split_table`, :mod:`wheelflat.track.point_kernels`) into exact near weights over 15 ms and a dozen
tail shapes that all distances share, so that a reading costs the near span's lags, and readings every few
steps (a signal's rate) cost that much less. :func:`reference_histories` convolves the whole kernels, the
check of the split.

Cost: the kernels of one (track, speed, dt, memory) take about 1.7 s a quantity to make and split, kept in
memory and in the disk cache (:func:`split_table`); a run's points then cost about 3.5 ms each quantity and point
at every step of a two-revolution run at 120 km/h, and about 2.5 ms each quantity for all points together (the
force's spectrum and the tail shapes' convolutions) (``python benchmarks/bench_points.py``). A pair of points a
whole number of grid spacings apart, read as their difference (:func:`point_differences`, a crib's gauges),
costs about what one point does.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params.parameters import ParameterError, SolverSettings, Track

if TYPE_CHECKING:
    from ..model.scenario import Scenario
    from ..track.point_kernels import SplitKernels
    from .run import Run

#: the quantities a fixed point reads by default (:data:`wheelflat.track.continuous.RESPONSES`): the rail's
#: displacement [m],
#: bending moment [N m] and shear force [N], and the pad's force per unit length [N/m] (times the sleeper
#: spacing: the rail-seat load [N]); any other of RESPONSES on request (the rail's acceleration [m/s^2], ...)
POINT_QUANTITIES = ("displacement", "moment", "shear", "pad_force")
#: what a fixed point reads below the rail where asked (``run --at ... --sleepers``): the sleeper's displacement
#: [m] and the ballast's force per unit length [N/m] (times the sleeper spacing: the load a sleeper puts on the
#: ballast)
SLEEPER_QUANTITIES = ("sleeper_displacement", "ballast_force")
#: the distances from a wheel at which the dynamic response is kept [m]: beyond, a point reads the static loads
#: alone. An impact's bending waves still carry 10 % of the dynamic peak 3.2 m from it (120 km/h, the default
#: flat); kept to 6 m, a point's readings are within 5e-5 of the dynamic peak of those kept to 10 m
#: (tests/closed_form/test_track_points.py)
REACH = 6.0
#: the grid of distances of the kernels [m]: a point between two reads their linear interpolation, within
#: 6e-4 of the dynamic peak of a grid twice as fine (120 km/h, the default flat)
SPACING = 0.02
#: the period of the uniform wavenumber grid, 2 pi / dk [m]: the kernels at a distance d carry their images at
#: d +- PERIOD, which the track's damping has made negligible (their transfer functions match the residues to
#: 3e-5 at 700 Hz, as the point kernels do)
PERIOD = 81.92
#: the wavenumbers the grid sums up to [rad/m]; the rest is added in closed form (track.beyond_k_max)
K_MAX = 160.0


@functools.lru_cache(maxsize=5)  # 48 MB each at the default dt and memory: one speed's point quantities
def offset_table(
    track: Track, speed: float, settings: SolverSettings, quantity: str
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """The kernel of ``quantity`` (:func:`wheelflat.track.continuous.green_function`'s weights) at every distance of a
    uniform grid ahead of and behind the load, up to :data:`REACH`.

    Each wavenumber k of a uniform grid (spacing ``2 pi / PERIOD`` up to :data:`K_MAX`, the trapezoid rule,
    the full line by symmetry) is advanced exactly in the moving frame
    (:func:`wheelflat.track.continuous.quadrature_propagator`);
    at each step ``sum_k w_k R_k e^{i k d}`` is an FFT over k, which gives the ramp response R at the grid's
    distances d at once; the weights are R's second difference over dt, and the wavenumbers beyond K_MAX add
    their quasi-static part to the first weight.

    Returns
    -------
    behind, ahead : the grid's distances [m], from -REACH to 0 and from 0 to REACH
    weights_behind, weights_ahead : the weights at them, one row each (for the shear, the limits at 0 from each
        side; for the other quantities both rows at 0 are the same)
    """
    from threadpoolctl import threadpool_limits

    from ..track.continuous import KERNEL_QUANTITIES, beyond_k_max, kernel_rows, quadrature_propagator

    if quantity not in KERNEL_QUANTITIES:
        raise ParameterError(f"track quantity {quantity!r} is not one of {', '.join(KERNEL_QUANTITIES)}")
    dt = settings.dt
    n = int(round(settings.memory / dt))
    size = int(round(PERIOD / SPACING))
    dk = 2 * np.pi / PERIOD
    k = np.arange(int(K_MAX / dk) + 1, dtype=np.float64) * dk
    w = np.full(k.size, dk)
    w[0] = 0.5 * dk
    k_end = (k.size - 0.5) * dk  # the last node's weight dk reaches to here: the rest in closed form
    reach = int(round(REACH / SPACING))
    rows = np.r_[np.arange(size - reach, size), np.arange(0, reach + 1)]  # -REACH ... 0 ... REACH
    d = np.r_[np.arange(-reach, 0), np.arange(0, reach + 1)] * SPACING
    integrand, factor, direct = kernel_rows(track, quantity, k)
    block = 100
    with threadpool_limits(limits=1, user_api="blas"):
        wk, phi, y0 = quadrature_propagator(track, speed, dt, k, w * factor, integrand)
        states = phi.shape[-1]  # R the last (track.continuous.degrees_of_freedom)
        ramp = np.empty((k.size, block, states), dtype=complex)  # each wavenumber's R row of phi^j, weighted
        row = np.zeros((k.size, 1, states), dtype=complex)
        row[:, 0, states - 1] = 1.0
        for j in range(block):
            ramp[:, j] = wk[:, None] * row[:, 0]
            row = row @ phi
        jump = np.linalg.matrix_power(phi, block)
        n_blocks = -(-(n + 2) // block)
        R = np.empty((n_blocks * block, d.size))
        y = y0  # (k, states, 1)
        # the real part of sum_k c_k e^(i k d) at the grid's distances is an inverse real FFT of the c_k, those
        # past half the FFT's length folded onto their mirror image as conjugates (e^(i k d) = e^(-i (N - k) d)
        # at the grid's points), the first and the middle one doubled (the inverse real FFT counts them once)
        half = size // 2
        folded = np.arange(half + 1, k.size)
        buf = np.zeros((block, half + 1), dtype=complex)  # a lag per row: the FFTs run along contiguous rows
        lags = np.arange(block) * dt
        for b in range(n_blocks):
            c = (ramp @ y)[:, :, 0].T
            if direct:  # the impulse's direct part, a ramp in R, with each wavenumber (track.kernel_rows)
                c = c + (b * block * dt + lags)[:, None] * (direct * wk)[None, :]
            buf[:] = 0.0
            buf[:, : min(k.size, half + 1)] = c[:, : half + 1]
            buf[:, size - folded] += c[:, folded].conj()
            buf[:, 0] *= 2.0
            buf[:, half] *= 2.0
            R[b * block : (b + 1) * block] = np.fft.irfft(buf, size, axis=1)[:, rows] * (size / (2 * np.pi))
            y = jump @ y
        R = R.T
    Rm = np.concatenate([np.zeros((d.size, 1)), R[:, : n + 2]], axis=1)  # R at -dt, 0, dt, ...
    weights = (Rm[:, 2:] - 2 * Rm[:, 1:-1] + Rm[:, :-2])[:, : n + 1] / dt
    behind, ahead = weights[: reach + 1].copy(), weights[reach:].copy()
    for row, x in zip(behind, d[: reach + 1], strict=True):
        row[0] += beyond_k_max(track, k_end, x if x != 0.0 else -1e-300, quantity, speed)
    for row, x in zip(ahead, d[reach:], strict=True):
        row[0] += beyond_k_max(track, k_end, x if x != 0.0 else 1e-300, quantity, speed)
    for a in (behind, ahead):
        a.setflags(write=False)
    return d[: reach + 1], d[reach:], behind, ahead


def wheel_tracks(result: Run) -> NDArray:
    """Each wheel's track position through the run, ``x[b, i]`` [m] (module docstring)."""
    t = np.asarray(result.series["t"])
    return result.speed * t[None, :] + _starts(result.scenario)[:, None]


def _starts(scenario: Scenario) -> NDArray:
    """Each wheel's track position at t = 0 [m]."""
    from ..model.system import wheel_positions

    positions = wheel_positions(scenario.wagon)
    return np.array(positions) - positions[scenario.flat_wheel - 1] - scenario.origin


def covered(scenario: Scenario, settings: SolverSettings) -> tuple[float, float]:
    """The stretch of track the wheels run over in the window of ``settings`` [m]: where a point can be read."""
    from ..model.system import window_steps

    x = _starts(scenario)
    travel = scenario.speed * window_steps(scenario.wagon, scenario.speed, settings) * settings.dt
    return float(x.min()), float(x.max() + travel)


def check_points(at: ArrayLike, scenario: Scenario, settings: SolverSettings, name: str = "--at") -> NDArray:
    """The track positions ``at`` [m] as an array, refused (one line, naming them ``name``) unless each is
    within :func:`covered`."""
    x0 = np.atleast_1d(np.asarray(at, dtype=float))
    lo, hi = covered(scenario, settings)
    outside = [float(v) for v in x0 if not (np.isfinite(v) and lo <= v <= hi)]
    if outside:
        raise ParameterError(
            f"{name} = {outside[0]:g} m is outside the stretch of track the wheels run over in the window, "
            f"{lo:.3f} to {hi:.3f} m (x = 0 where the flat's centre first meets the rail): give points within it"
        )
    return x0


def grid() -> tuple[NDArray, NDArray]:
    """The distances of :func:`offset_table`'s rows [m]: behind the load, from -REACH to 0, and ahead, from 0 to
    REACH, SPACING apart."""
    reach = int(round(REACH / SPACING))
    return np.arange(-reach, 1) * SPACING, np.arange(0, reach + 1) * SPACING


#: splits made elsewhere (:func:`give_splits`), by (track, speed, kernel settings, quantity)
_given: dict[tuple[Track, float, SolverSettings, str], SplitKernels] = {}


def give_splits(splits: dict[tuple[Track, float, SolverSettings, str], SplitKernels]) -> None:
    """Make ``splits`` what :func:`split_table` returns for their (track, speed, kernel settings, quantity), in
    place of any given before: a study's task makes each speed's once for all its workers."""
    _given.clear()
    _given.update(splits)
    split_table.cache_clear()  # what it kept before is not returned in place of what is given now


@functools.lru_cache(maxsize=8)  # 7 MB each at the default dt: the near weights of both sides
def split_table(track: Track, speed: float, settings: SolverSettings, quantity: str) -> SplitKernels:
    """:func:`offset_table`'s kernels, behind then ahead (rows ``0 .. REACH / SPACING`` behind, the rest ahead),
    split into near weights and tail shapes shared by both sides (:mod:`wheelflat.track.point_kernels`): made once per
    process and kept in the disk cache, checked when loaded (:func:`wheelflat.track.point_kernels.load_split`), unless
    given (:func:`give_splits`)."""
    from ..track.kernel import blas_libraries, cache_dir, cached_file
    from ..track.point_kernels import cache_key, load_split, split_kernels, write_split

    given = _given.get((track, speed, settings, quantity))
    if given is not None:
        return given
    behind, ahead = grid()
    table = {"reach": REACH, "spacing": SPACING, "period": PERIOD, "k_max": K_MAX}
    key = cache_key(track, speed, settings, quantity, table)

    def make() -> SplitKernels:
        _, _, w_behind, w_ahead = offset_table(track, speed, settings, quantity)
        with blas_libraries().limit(limits=1):
            return split_kernels(np.vstack([w_behind, w_ahead]), settings.dt)

    return cached_file(
        cache_dir() / f"points-{quantity}-{key}.npz", make,
        lambda path: load_split(path, key, track, speed, settings.dt, quantity, behind, ahead),
        lambda tmp, split: write_split(tmp, key, split, behind, ahead), f"{quantity} point kernels", stacklevel=3,
    )  # fmt: skip


def point_histories(
    result: Run, at: ArrayLike, quantities: Sequence[str] = POINT_QUANTITIES, every: int = 1
) -> dict[str, NDArray]:
    """Each quantity's history at the track positions ``at`` [m] through the run: ``out[q][p, k]`` at the steps
    ``k * every`` (every step by default), in the unit of :data:`wheelflat.track.continuous.RESPONSES` times N (module
    docstring). Needs the run's series.

    Each reading is the static loads' shape at the point's distance from each wheel, plus each wheel's force
    through the kernels of :func:`split_table` (within :attr:`wheelflat.track.point_kernels.SplitKernels.bound` times
    the largest force of :func:`reference_histories`, which convolves the whole kernels): a reading costs the
    near span's lags, so readings at every ``every``-th step cost that much less."""
    return _histories(result, at, quantities, every, 0)


def point_differences(
    result: Run, at: ArrayLike, apart: float, quantity: str, every: int = 1, single: bool = False
) -> NDArray:
    """The history of ``quantity`` at each track position of ``at`` less its history ``apart`` [m] further on:
    ``out[p, k] = h(x_p) - h(x_p + apart)`` at the steps ``k * every`` (:func:`point_histories`' readings), as a
    pair of gauges in a crib reads it (:func:`wheelflat.outputs.sensors.wild_readings`). Where ``apart`` is a whole
    number of the grid's spacings and both points are on one side of a wheel, the two readings are one, through
    the differences of the split kernels' rows (:meth:`wheelflat.track.point_kernels.SplitKernels.differences`): the
    same sums in another order, for half the cost. ``single``: the near sums in float32 (:func:`_histories`)."""
    x0 = np.atleast_1d(np.asarray(at, dtype=float))
    rows = apart / SPACING
    if not (np.isfinite(apart) and apart > 0):
        raise ParameterError(f"apart = {apart!r} m: the second point of a pair is further on, more than 0 m")
    if abs(rows - round(rows)) > 1e-9 or not 1 <= round(rows) <= int(round(REACH / SPACING)) - 1:
        h = _histories(result, np.r_[x0, x0 + apart], (quantity,), every, 0, single)[quantity]
        return np.asarray(h[: x0.size] - h[x0.size :])
    check_points(x0 + apart, result.scenario, result.settings)
    return _histories(result, x0, (quantity,), every, int(round(rows)), single)[quantity]


def _histories(
    result: Run, at: ArrayLike, quantities: Sequence[str], every: int, apart: int, single: bool = False
) -> dict[str, NDArray]:
    """:func:`point_histories` (``apart`` = 0), or with ``apart`` rows of the grid the differences of
    :func:`point_differences`. ``single``: the near sums in float32, the force and the near weights rounded to
    it (:func:`wheelflat.track.point_kernels.side_readings`), and the tail shapes' convolutions by FFTs in single
    precision, for signals kept in float32 (a signal study's detector): about twice as fast; the detector's shear
    differences within a few 1e-7 of their largest value (tests/fast/test_point_readers.py; the rail's
    acceleration, with sharper kernels, within 4e-6)."""
    from ..track.point_kernels import folded_convolutions, side_readings
    from ..track.point_static import steady_differences, steady_rows

    if not (isinstance(every, int | np.integer) and every >= 1):
        raise ParameterError(f"every = {every!r}: readings are taken every whole number of steps, 1 or more")
    x0, dQ, settings, spectra = _reading_inputs(result, at, every, single)
    steps = np.arange(0, dQ.shape[1], every)
    xw = wheel_tracks(result)[:, steps]
    size = 2 * (spectra.shape[1] - 1)  # the FFTs' length
    # each wheel's, backwards: the near sums' order
    forces = [np.ascontiguousarray(f[::-1], dtype=np.float32 if single else np.float64) for f in dQ]
    behind, ahead = grid()
    rows = behind.size
    load = result.wagon.static_load
    out = {}
    for q in quantities:
        total = np.zeros((x0.size, steps.size))
        split = split_table(result.track, result.speed, settings, q)
        assert split.near.shape[0] == behind.size + ahead.size, "split_table's cache is not the grid's"
        near_all = split.near_single() if single else split.near
        for b in range(xw.shape[0]):
            xi = _distances(x0[:, None] - xw[b][None, :], q)  # [point, reading]
            if apart:  # the static loads' shape at both points of each pair, one less the other
                total += steady_differences(result.track, result.speed, xi, apart * SPACING, q, load)
            else:
                total += steady_rows(result.track, result.speed, xi, q, load)
            # each tail shape convolved with the wheel's force, once for all points
            tails = folded_convolutions(spectra[b], split.tail_spectra(size, spectra.dtype), steps.size, every)
            readings = [(xi, total, None)]
            if apart:  # the second points, and where both of a pair are on one side of the wheel, one reading
                xi2 = _distances(x0[:, None] + apart * SPACING - xw[b][None, :], q)
                near, coefficients = split.differences(rows, apart, single)
                last = behind[rows - 1 - apart]  # the furthest first point of a pair that is one reading, each side
                pair_behind = (xi >= behind[0]) & (xi <= last) & (xi2 < 0)
                pair_ahead = (xi >= 0) & (xi <= ahead[rows - 1 - apart]) & (xi2 >= 0) & (xi2 <= ahead[-1])
                for side, first_row, start in ((pair_behind, 0, behind[0]), (pair_ahead, rows - apart, 0.0)):
                    if side.any():
                        side_readings(forces[b], near, coefficients, tails, first_row, rows - apart, float(start),
                                      SPACING, xi, side, steps, total)  # fmt: skip
                alone = ~(pair_behind | pair_ahead)
                second = np.zeros_like(total)
                readings = [(xi, total, alone), (xi2, second, alone)]
            for d, into, where in readings:
                for g, side in _sides(d, behind, ahead):
                    first_row = 0 if g[0] < 0 else behind.size  # split's rows: behind, then ahead
                    side_readings(forces[b], near_all, split.coefficients, tails, first_row, g.size, float(g[0]),
                                  SPACING, d, side if where is None else side & where, steps, into)  # fmt: skip
            if apart:
                total -= second
        out[q] = total
    return out


def reference_histories(result: Run, at: ArrayLike, quantities: Sequence[str] = POINT_QUANTITIES) -> dict[str, NDArray]:
    """:func:`point_histories` at every step with the whole kernels: for each row of the grid of distances that a
    point passes, the wheel's force convolved with the row's kernel (by FFT, 64 rows at a time), read where the
    point is between the rows. The reference the split kernels are checked against; slower (a full
    convolution per row, for the few steps a point spends near it)."""
    from ..track.response import convolved_rows, steady_response

    x0, dQ, settings, spectra = _reading_inputs(result, at)
    xw = wheel_tracks(result)
    out = {}
    for q in quantities:
        total = np.zeros((x0.size, xw.shape[1]))
        table = offset_table(result.track, result.speed, settings, q)
        for b in range(xw.shape[0]):
            xi = _distances(x0[:, None] - xw[b][None, :], q)  # [point, step]
            total += steady_response(result.track, result.speed, xi, q, result.wagon.static_load)
            for g, side in _sides(xi, table[0], table[1]):
                weights = table[2] if g[0] < 0 else table[3]
                pos = (xi - g[0]) / SPACING
                m = np.clip(np.floor(pos).astype(int), 0, g.size - 2)
                needed = np.unique(np.concatenate([m[side], m[side] + 1]))
                field = convolved_rows(spectra[b], weights[needed], dQ.shape[1])  # the rows a point passes
                p, i = np.nonzero(side)
                j = np.searchsorted(needed, m[p, i])
                f = pos[p, i] - m[p, i]
                total[p, i] += (1 - f) * field[j, i] + f * field[j + 1, i]
        out[q] = total
    return out


def _reading_inputs(
    result: Run, at: ArrayLike, every: int = 1, single: bool = False
) -> tuple[NDArray, NDArray, SolverSettings, NDArray]:
    """What both readers take from a run: the points ``at`` (checked), each wheel's dynamic force ``dQ[b, i]``,
    the kernels' settings and the forces' spectra (:func:`wheelflat.track.response.spectra_of`, a length that
    ``every`` divides; of the force rounded to float32 with ``single``, complex64 where numpy's FFT keeps it)."""
    from ..track.kernel import kernel_settings
    from ..track.response import spectra_of

    if not result.series:
        raise ParameterError("a point's readings need the run's contact forces: run it without metrics_only")
    x0 = check_points(at, result.scenario, result.settings)
    dQ = np.atleast_2d(result.series["dQ"])
    settings = kernel_settings(result.settings)
    force = dQ.astype(np.float32) if single else dQ
    return x0, dQ, settings, spectra_of(force, int(round(settings.memory / settings.dt)) + 1, every)


def _distances(xi: NDArray, quantity: str) -> NDArray:
    """Points' distances ahead of a wheel [m], the shear's read just ahead of the wheel where a point is under
    it (the shear jumps there)."""
    return np.where(xi == 0.0, 1e-12, xi) if quantity == "shear" else xi


def _sides(xi: NDArray, behind: NDArray, ahead: NDArray) -> Iterator[tuple[NDArray, NDArray]]:
    """For each side of the wheel, the grid ``behind`` or ``ahead`` of it (:func:`grid`) that some of the
    distances ``xi`` fall on within its reach: the grid, and which distances are there (behind: xi < 0)."""
    for g in (behind, ahead):
        side = (xi >= g[0]) & (xi <= g[-1]) & ((xi < 0) if g[0] < 0 else (xi >= 0))
        if side.any():
            yield g, side


def point_metrics(result: Run, at: ArrayLike, histories: dict[str, NDArray] | None = None) -> list[dict[str, Any]]:
    """Each point's largest readings through the run (``run --json``'s ``points``): its position ``x_m`` [m],
    the rail's largest downward displacement [m], largest sagging bending moment [N m], largest shear force in
    magnitude [N] (its sign is the side of the wheel), the largest rail-seat load (the pad's force times the
    sleeper spacing) [N], the rail's largest velocity in magnitude [m/s] (:func:`rail_velocity`), and the
    bending stress at the rail's foot at its largest and smallest [Pa] (tension
    positive: the foot is stretched with the wheel over the point and squeezed as the rail lifts ahead of and
    behind it, the stress range that fatigues the rail; None for a track without section moduli); from
    ``histories`` (:func:`point_histories`'s for ``at``) where given. Where the histories hold
    :data:`SLEEPER_QUANTITIES`, also the sleeper's largest downward displacement [m] and the largest load a
    sleeper puts on the ballast (the ballast's force per unit length times the sleeper spacing) [N]."""
    from ..track.response import rail_stress

    h = point_histories(result, at) if histories is None else histories
    a = result.track.sleeper_spacing
    track = result.track
    velocity = rail_velocity(h["displacement"], result.settings.dt)
    out = []
    for p, x in enumerate(np.atleast_1d(np.asarray(at, dtype=float))):
        moment = h["moment"][p]
        foot = rail_stress(track, [moment.max(), moment.min()], "foot") if track.has_stresses else [None, None]
        out.append({
            "x_m": float(x),
            "rail_displacement_max_m": float(h["displacement"][p].max()),
            "rail_bending_moment_max_N_m": float(moment.max()),
            "rail_shear_force_max_N": float(np.abs(h["shear"][p]).max()),
            "rail_seat_load_max_N": float(a * h["pad_force"][p].max()),
            "rail_foot_stress_max_Pa": None if foot[0] is None else float(foot[0]),
            "rail_foot_stress_min_Pa": None if foot[1] is None else float(foot[1]),
            "rail_velocity_max_m_s": float(np.abs(velocity[p]).max()),
        })  # fmt: skip
        if "ballast_force" in h:
            out[-1]["sleeper_displacement_max_m"] = float(h["sleeper_displacement"][p].max())
            out[-1]["ballast_load_max_N"] = float(a * h["ballast_force"][p].max())
    return out


def snapshot(result: Run, step: int, at: ArrayLike, quantities: Sequence[str] = POINT_QUANTITIES) -> dict[str, NDArray]:
    """Each quantity along the track at one step of the run: ``out[q][p]`` at the track positions ``at`` [m]
    (the readings :func:`point_histories` gives at that step, made for that step alone)."""
    from ..track.kernel import kernel_settings
    from ..track.response import steady_response

    if not result.series:
        raise ParameterError("the track's response needs the run's contact forces: run it without metrics_only")
    n_steps = result.series["t"].size
    if not (isinstance(step, int | np.integer) and 0 <= step < n_steps):
        raise ParameterError(f"step = {step!r}: a step of the run, 0 to {n_steps - 1}")
    x0 = check_points(at, result.scenario, result.settings)
    xw = wheel_tracks(result)[:, step]
    dQ = np.atleast_2d(result.series["dQ"])
    settings = kernel_settings(result.settings)
    out = {}
    for q in quantities:
        total = np.zeros(x0.size)
        table = offset_table(result.track, result.speed, settings, q)
        for b in range(xw.size):
            xi = _distances(x0 - xw[b], q)
            total += steady_response(result.track, result.speed, xi, q, result.wagon.static_load)
            past = dQ[b, step::-1][: table[3].shape[1]]  # dQ[step - j]
            for g, side in _sides(xi, table[0], table[1]):
                weights = table[2] if g[0] < 0 else table[3]
                rows = weights[:, : past.size] @ past  # every distance's dynamic response at this step
                total[side] += np.interp(xi[side], g, rows)
        out[q] = total
    return out


def rail_velocity(displacement: NDArray, dt: float) -> NDArray:
    """The rail's vertical velocity at fixed points [m/s], down positive, from their displacement histories
    ``displacement[p, i]`` [m] at the solver's step ``dt`` [s]: the time derivative by central differences
    (second order; one-sided at the window's ends), as a velocity transducer on the same rail would read."""
    return np.gradient(displacement, dt, axis=-1)


#: the variables of :func:`readings_dataset`: name, the history's quantity, long name, unit, factor on it
POINT_VARIABLES = (
    ("rail_displacement", "displacement", "rail displacement at the point (down positive)", "m", 1.0),
    ("rail_bending_moment", "moment", "rail bending moment at the point (sagging positive)", "N m", 1.0),
    ("rail_shear_force", "shear", "rail shear force at the point, dM/dx", "N", 1.0),
    ("rail_seat_load", "pad_force", "rail-seat load at the point (pad force times the sleeper spacing)", "N", None),
)
#: the variables of :func:`readings_dataset` where the histories hold :data:`SLEEPER_QUANTITIES`
SLEEPER_VARIABLES = (
    ("sleeper_displacement", "sleeper_displacement", "sleeper displacement at the point (down positive)", "m", 1.0),
    ("ballast_load", "ballast_force", "ballast load under a sleeper at the point (ballast force per unit length "
     "times the sleeper spacing)", "N", None),
)  # fmt: skip


def readings_dataset(result: Run, at: ArrayLike, histories: dict[str, NDArray] | None = None) -> Any:
    """The points' readings as an :class:`xarray.Dataset` on the run's time axis: each of
    :data:`POINT_VARIABLES` (and :data:`SLEEPER_VARIABLES` where the histories hold them) with dimensions
    ``(x, t)``, ``x`` the track positions [m] (``histories``: those of :func:`point_histories` for ``at``, made
    here when not given)."""
    import xarray as xr

    x0 = np.atleast_1d(np.asarray(at, dtype=float))
    h = point_histories(result, x0) if histories is None else histories
    data = {}
    for name, q, long_name, unit, factor in POINT_VARIABLES + (SLEEPER_VARIABLES if "ballast_force" in h else ()):
        scale = result.track.sleeper_spacing if factor is None else factor
        data[name] = (("x", "t"), scale * h[q], {"long_name": long_name, "units": unit})
    data["rail_velocity"] = (("x", "t"), rail_velocity(h["displacement"], result.settings.dt),
                             {"long_name": "rail velocity at the point (down positive)", "units": "m s-1"})  # fmt: skip
    if result.track.has_stresses:
        from ..track.response import rail_stress

        for where in ("foot", "head"):
            long_name = f"bending stress at the rail's {where} at the point (tension positive)"
            values = rail_stress(result.track, h["moment"], where)
            data[f"rail_{where}_stress"] = (("x", "t"), values, {"long_name": long_name, "units": "Pa"})
    coords = {
        "x": ("x", x0, {"long_name": "track position (0: where the flat's centre first meets the rail)", "units": "m"}),
        "t": ("t", np.asarray(result.series["t"]), {"long_name": "time", "units": "s"}),
    }
    return xr.Dataset(data, coords=coords)

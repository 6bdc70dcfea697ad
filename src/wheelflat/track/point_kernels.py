"""A fixed point's kernels split into near weights and a few shared tail shapes, so that a point reads the wheels'
forces in time proportional to the near span rather than the whole memory (issue 16).

A point at the distance ``xi_i`` ahead of a wheel at step i reads ``sum_j K(xi_i, j) dQ[i - j]``, the kernel
``K(xi, j)`` (:func:`wheelflat.outputs.points.offset_table`) changing with the distance every step: no one
convolution serves the whole history, and a sum over the memory's lags (10,001 at the default step) for each
reading costs what the run does in a hundred steps. Past :data:`NEAR_SPAN` the kernels of all distances are
nearly the same few shapes: the track beneath the whole stretch rings at its sleeper-on-ballast modes, the
bending waves' short-lived detail having passed (7 to 12 shapes meet :data:`TAIL_TOLERANCE` for every quantity
of :data:`wheelflat.track.continuous.RESPONSES` at 40-120 km/h, of the 602 distances' rows). So

    K(xi, j) = near(xi, j)                                   for j < J (J steps span NEAR_SPAN)
    K(xi, j) ~ sum_r c_r(xi) v_r(j - J)                      for j >= J (the tail's SVD, truncated)

and a reading is ``sum_{j<J} near(xi_i, j) dQ[i - j] + sum_r c_r(xi_i) T_r[i]``, with ``T_r = v_r * dQ``
shifted by J: R convolutions per wheel (by FFT), shared by every point and every step. The near weights and
the coefficients are read between the grid's distances by the same linear interpolation as the whole kernels.

The truncation is chosen, and bounded, on the table itself: R is the fewest terms for which every distance's
tail error has an L1 norm (the largest error of a reading per newton of the largest force) within
:data:`TAIL_TOLERANCE` of the kernels' largest L1 norm (the largest reading a force of at most a newton can
make). A reading of the split kernels is then within ``bound * max|dQ|`` of the whole kernels', ``bound``
carried by the split (:attr:`SplitKernels.bound`).

A split is kept in the disk cache beside the track kernels (:func:`wheelflat.track.kernel.cache_dir`, about 8 MB a
quantity and speed at the default step; WHEELFLAT_CACHE_DIR=off: not at all) and checked when loaded
(:func:`load_split`) against the residues, a method it was not made by: a cache may make a reading faster,
never different.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._util.jit import njit
from ..params.parameters import SolverSettings, Track

#: the lags kept exactly [s]: past them the tails of all distances are a few shapes (module docstring); a
#: shorter span leaves more of the bending waves in the tails (at 10 ms, up to 60 shapes for the shear)
NEAR_SPAN = 0.015
#: the truncated tail's largest error of a reading per newton of force, relative to the kernels' largest L1 norm
#: (the largest reading a force history of at most a newton can make; for the displacement, the moment and the
#: forces about the static value) [-]: far below the 6e-4 of the dynamic peak that the linear interpolation
#: between the grid's distances leaves
TAIL_TOLERANCE = 1e-6


@dataclass(frozen=True)
class SplitKernels:
    """The kernels of a grid of distances split at ``J`` lags (module docstring).

    Attributes
    ----------
    near : ``near[row, j]``, the exact weights at lags j < J, one row per distance of the grid
    coefficients : ``coefficients[row, r]``, each distance's share of each tail shape
    tails : ``tails[r, j]``, the tail shapes at lags J + j (the first J entries of a convolution's weights are 0)
    bound : the largest L1 norm of a distance's tail error, in the kernels' unit per newton: a reading is within
        ``bound * max|dQ|`` of the whole kernels'
    """

    near: NDArray
    coefficients: NDArray
    tails: NDArray
    bound: float

    @property
    def terms(self) -> int:
        """R, the number of tail shapes."""
        return int(self.tails.shape[0])

    def tail_spectra(self, size: int, dtype: Any = np.complex128) -> NDArray:
        """The rfft of the tail shapes zero-padded to ``size`` (complex128, or rounded to complex64), kept for the
        next runs of that FFT length (the cases of a study at one speed): what
        :func:`wheelflat.track.response.convolved_spectra` and :func:`folded_convolutions` take."""
        kept = self.__dict__.setdefault("_spectra", {})  # not a field: not compared, not stored
        if size not in kept:
            kept.clear()  # one length at a time: 6.5 MB at the default dt and 40 km/h
            kept[size] = np.fft.rfft(self.tails, size, axis=1)
        if np.dtype(dtype) == np.complex128:
            return np.asarray(kept[size])
        if (size, "single") not in kept:
            kept[size, "single"] = kept[size].astype(np.complex64)
        return np.asarray(kept[size, "single"])

    def near_single(self) -> NDArray:
        """The near weights in single precision (float32), for the readings of :func:`side_readings` made in it;
        kept for the next runs."""
        if "_near_single" not in self.__dict__:  # not a field: not compared, not stored
            self.__dict__["_near_single"] = self.near.astype(np.float32)  # 3.6 MB at the default dt
        return np.asarray(self.__dict__["_near_single"])

    def differences(self, rows: int, apart: int, single: bool = False) -> tuple[NDArray, NDArray]:
        """The near weights and tail coefficients of the differences of rows ``apart`` rows apart within each
        side's ``rows`` rows (``near[m] - near[m + apart]``, behind then ahead, ``rows - apart`` each): the
        kernels of a reading at one distance less the reading ``apart`` grid spacings further on, one reading
        for two (:func:`wheelflat.outputs.points.point_differences`); the near weights in float32 with ``single``
        (the differences made in float64, then rounded); kept for the next runs."""
        kept = self.__dict__.setdefault("_differences", {})  # not a field: not compared, not stored
        if (rows, apart) not in kept:
            kept.clear()  # one spacing at a time: 7 MB at the default dt, 3.5 MB more in float32
            pairs = [(np.arange(f, f + rows - apart), np.arange(f + apart, f + rows)) for f in (0, rows)]
            kept[rows, apart] = tuple(
                np.ascontiguousarray(np.vstack([a[lo] - a[hi] for lo, hi in pairs]))
                for a in (self.near, self.coefficients)
            )
        near, coefficients = kept[rows, apart]
        if single:
            if (rows, apart, "single") not in kept:
                kept[rows, apart, "single"] = near.astype(np.float32)
            near = kept[rows, apart, "single"]
        return near, coefficients

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if not k.startswith("_")}  # sent without what it keeps


def split_kernels(weights: NDArray, dt: float, tolerance: float = TAIL_TOLERANCE) -> SplitKernels:
    """Split the kernels ``weights[row, j]`` (one row per distance, the lags of the memory at the step ``dt``
    [s]) at :data:`NEAR_SPAN`, with the fewest tail shapes whose error stays within ``tolerance`` (module
    docstring)."""
    n_near = min(weights.shape[1], max(1, int(round(NEAR_SPAN / dt))))
    near = np.ascontiguousarray(weights[:, :n_near])
    tail = weights[:, n_near:]
    largest = float(np.abs(weights).sum(axis=1).max())
    if tail.shape[1] == 0:
        return SplitKernels(near, np.zeros((weights.shape[0], 0)), np.zeros((0, weights.shape[1])), 0.0)
    # the tail's leading right singular vectors, from the eigenvectors of its Gram matrix over the distances (a
    # fraction of the SVD's cost): inaccurate in the smallest singular values, which are not taken, and the
    # bound is the error of the shapes taken, measured
    lam, U = np.linalg.eigh(tail @ tail.T)
    # fewer shapes than this cannot pass: a row's L1 error is at least its L2 error, and the largest row's L2
    # error at least their mean square, the discarded eigenvalues' sum over the rows
    left = np.sqrt(np.maximum(np.cumsum(lam), 0.0) / tail.shape[0])[::-1]  # left[r]: with r shapes taken
    first = int(np.argmax(left <= tolerance * largest)) if np.any(left <= tolerance * largest) else tail.shape[0]
    shapes = np.linalg.qr((U[:, ::-1][:, :first].T @ tail).T)[0].T if first else np.zeros((0, tail.shape[1]))
    error = tail - (tail @ shapes.T) @ shapes
    bound = float(np.abs(error).sum(axis=1).max())
    while shapes.shape[0] < tail.shape[0] and bound > tolerance * largest:
        v = U[:, -1 - shapes.shape[0]] @ tail
        v -= shapes.T @ (shapes @ v)  # orthonormal to the shapes taken, to round-off
        shapes = np.vstack([shapes, v / np.linalg.norm(v)])
        error -= np.outer(error @ shapes[-1], shapes[-1])
        bound = float(np.abs(error).sum(axis=1).max())
    coefficients = np.ascontiguousarray(tail @ shapes.T)
    shapes = np.hstack([np.zeros((shapes.shape[0], n_near)), shapes])
    return SplitKernels(near, coefficients, shapes, bound)


@njit(cache=True, fastmath=True)
def side_readings(
    reversed_force: NDArray, near: NDArray, coefficients: NDArray, tails: NDArray, first_row: int, rows: int,
    start: float, spacing: float, distances: NDArray, inside: NDArray, steps: NDArray, out: NDArray,
) -> None:  # fmt: skip
    """Add to ``out[p, k]`` each reading of the split kernels where ``inside[p, k]``: the point p at
    ``distances[p, k]`` from the wheel at the step ``steps[k]``, between the two rows of the grid of ``rows``
    distances from ``start``, ``spacing`` apart [m] (``first_row``: the first's row in ``near`` and
    ``coefficients``), each weighted as it is near: ``sum_{j<J} ((1 - f) near[m, j] + f near[m + 1, j]) dQ[i - j]``
    (no force before step 0) plus the tail shapes' convolutions ``tails[r, k]`` (at the steps) with the two
    rows' coefficients alike. ``reversed_force`` is ``dQ[::-1]``, so that the sums run along contiguous memory.

    Up to four readings of a point between the same rows, one after the other, are summed together: each weight
    is read once for them all, and their sums run side by side (the loop is limited by the loads and the
    multiplications' latency, not their number: four at a time run about 1.7 times as fast as two).

    The near sums are made in the precision of ``near`` and ``reversed_force`` (both float64, or both float32:
    twice the numbers to a vector, about twice as fast), the tail terms and ``out`` in float64."""
    n = reversed_force.size
    n_near = near.shape[1]
    readings = distances.shape[1]
    zero = near[0, 0] - near[0, 0]  # 0 in the near weights' precision: the sums run in it
    for p in range(distances.shape[0]):
        k = 0
        while k < readings:
            if not inside[p, k]:
                k += 1
                continue
            m, f = _between(distances[p, k], start, spacing, rows)
            i = steps[k]
            group = 1  # how many readings from k share the rows and a whole near span
            if i + 1 >= n_near:
                while group < 4 and k + group < readings and inside[p, k + group]:
                    if _between(distances[p, k + group], start, spacing, rows)[0] != m:
                        break
                    group += 1
            a = near[first_row + m]
            b = near[first_row + m + 1]
            ca = coefficients[first_row + m]
            cb = coefficients[first_row + m + 1]
            if group == 4:
                f1 = _between(distances[p, k + 1], start, spacing, rows)[1]
                f2 = _between(distances[p, k + 2], start, spacing, rows)[1]
                f3 = _between(distances[p, k + 3], start, spacing, rows)[1]
                x0 = reversed_force[n - 1 - i : n - 1 - i + n_near]
                x1 = reversed_force[n - 1 - steps[k + 1] : n - 1 - steps[k + 1] + n_near]
                x2 = reversed_force[n - 1 - steps[k + 2] : n - 1 - steps[k + 2] + n_near]
                x3 = reversed_force[n - 1 - steps[k + 3] : n - 1 - steps[k + 3] + n_near]
                s0, s1, t0, t1, u0, u1, v0, v1 = zero, zero, zero, zero, zero, zero, zero, zero
                for j in range(n_near):
                    aj = a[j]
                    bj = b[j]
                    s0 += aj * x0[j]
                    s1 += bj * x0[j]
                    t0 += aj * x1[j]
                    t1 += bj * x1[j]
                    u0 += aj * x2[j]
                    u1 += bj * x2[j]
                    v0 += aj * x3[j]
                    v1 += bj * x3[j]
                _add_reading(out, p, k, f, float(s0), float(s1), ca, cb, tails)
                _add_reading(out, p, k + 1, f1, float(t0), float(t1), ca, cb, tails)
                _add_reading(out, p, k + 2, f2, float(u0), float(u1), ca, cb, tails)
                _add_reading(out, p, k + 3, f3, float(v0), float(v1), ca, cb, tails)
                k += 4
                continue
            if group >= 2:
                f1 = _between(distances[p, k + 1], start, spacing, rows)[1]
                x0 = reversed_force[n - 1 - i : n - 1 - i + n_near]
                x1 = reversed_force[n - 1 - steps[k + 1] : n - 1 - steps[k + 1] + n_near]
                s0, s1, t0, t1 = zero, zero, zero, zero
                for j in range(n_near):
                    s0 += a[j] * x0[j]
                    s1 += b[j] * x0[j]
                    t0 += a[j] * x1[j]
                    t1 += b[j] * x1[j]
                _add_reading(out, p, k, f, float(s0), float(s1), ca, cb, tails)
                _add_reading(out, p, k + 1, f1, float(t0), float(t1), ca, cb, tails)
                k += 2
                continue
            length = min(n_near, i + 1)
            x0 = reversed_force[n - 1 - i : n - 1 - i + length]
            s0, s1 = zero, zero
            for j in range(length):
                s0 += a[j] * x0[j]
                s1 += b[j] * x0[j]
            _add_reading(out, p, k, f, float(s0), float(s1), ca, cb, tails)
            k += 1


@njit(cache=True, fastmath=True, inline="always")
def _add_reading(
    out: NDArray, p: int, k: int, f: float, s0: float, s1: float, ca: NDArray, cb: NDArray, tails: NDArray
) -> None:
    """Add to ``out[p, k]`` the reading whose two rows' near sums are ``s0`` and ``s1``: their tail terms
    (coefficients ``ca``, ``cb`` times the shapes' convolutions at reading k) added, interpolated ``f`` of the
    way from the first row to the second."""
    for r in range(tails.shape[0]):
        s0 += ca[r] * tails[r, k]
        s1 += cb[r] * tails[r, k]
    out[p, k] += (1.0 - f) * s0 + f * s1


def folded_convolutions(spectrum: NDArray, weight_spectra: NDArray, count: int, every: int) -> NDArray:
    """``sum_j w_r[j] x[i - j]`` at the steps ``i = 0, every, 2 every, ...`` (``count`` of them) for each row r,
    from x's rfft ``spectrum`` and the rows' own rfft at the same length N (a multiple of ``every``), by one
    inverse FFT N / every long per row: the DFT of a sequence taken every e-th sample is the sum of its
    spectrum's e bands of N / e bins, over e (the aliasing that decimation causes, exactly), so the products
    are folded before the inverse FFT rather than the whole convolution made and most of it dropped."""
    size = 2 * (spectrum.size - 1)
    if size % every:
        raise ValueError(f"the FFTs' length {size} is not a multiple of every = {every}")
    folded = np.empty((weight_spectra.shape[0], size // every // 2 + 1), dtype=np.result_type(spectrum, weight_spectra))
    _fold_products(spectrum, weight_spectra, every, folded)
    return np.fft.irfft(folded, size // every, axis=1)[:, :count] / every


@njit(cache=True)
def _fold_products(spectrum: NDArray, weight_spectra: NDArray, every: int, out: NDArray) -> None:
    """``out[r, q] = sum_l Y_r[q + l M]``, ``Y_r = weight_spectra[r] spectrum`` on the whole circle of N bins
    (past the half, the conjugate of its mirror bin), ``M = N / every``, for q up to M / 2."""
    half = spectrum.size - 1
    size = 2 * half
    m = size // every
    bins = out.shape[1]
    out[:] = 0.0
    for r in range(weight_spectra.shape[0]):
        w = weight_spectra[r]
        o = out[r]
        for band in range(every):  # a band at a time, along contiguous bins
            first = band * m
            below = min(bins, half + 1 - first)  # bins q with first + q <= half: the spectrum itself
            for q in range(max(below, 0)):
                o[q] += w[first + q] * spectrum[first + q]
            for q in range(max(below, 0), bins):  # past the half: the conjugate of the mirror bin
                i = size - first - q
                o[q] += (w[i] * spectrum[i]).conjugate()


@njit(cache=True, inline="always")
def _between(distance: float, start: float, spacing: float, rows: int) -> tuple[int, float]:
    """The grid's row below ``distance`` (of ``rows`` rows from ``start``, ``spacing`` apart [m]) and how far
    towards the next one it is [-]."""
    pos = (distance - start) / spacing
    m = min(max(int(np.floor(pos)), 0), rows - 2)
    return m, pos - m


#: bump when the table or the split changes, so that old disk-cache entries are not used
CACHE_VERSION = 1
#: distances at which a loaded split's rebuilt kernels are checked [m] (the shear's at 0 are its limits from
#: either side, which the residues do not give: read at one grid spacing from it)
CHECK_DISTANCES = (-2.0, -0.3, 0.0, 0.3, 1.0, 5.0)
#: a loaded split's check: each checked distance's rebuilt kernel, its static sum and its transfer function at
#: CHECK_FREQUENCIES against the residues, within this of the quantity's largest static value (the whole kernels
#: measured 1e-11 to 3e-6 static, 1e-4 at 700 Hz: test_track_points)
CHECK_TOLERANCE = 1e-3
CHECK_FREQUENCIES = (50.0, 300.0)  # [Hz]
_ARRAYS = ("near", "coefficients", "tails", "bound", "grid_behind", "grid_ahead")


def cache_key(track: Track, speed: float, settings: SolverSettings, quantity: str, table: dict[str, float]) -> str:
    """The key of a split in the disk cache: everything that makes it (``table``: the grid's settings)."""
    import json

    doc = {"version": CACHE_VERSION, "track": track.dynamics_dict() | {"name": "", "source": ""},
           "speed": float(speed).hex(), "dt": float(settings.dt).hex(), "memory": float(settings.memory).hex(),
           "quantity": quantity, "table": table, "near_span": NEAR_SPAN, "tolerance": TAIL_TOLERANCE}  # fmt: skip
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:32]


def _digest(key: str, arrays: dict[str, NDArray]) -> str:
    h = hashlib.sha256(key.encode())
    for name in _ARRAYS:
        value = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{value.dtype.str}:{value.shape}:".encode())
        h.update(value.tobytes())
    return h.hexdigest()


def write_split(path: Path, key: str, split: SplitKernels, behind: NDArray, ahead: NDArray) -> bool:
    """Write ``split`` (of the kernels at the distances ``behind`` and ``ahead`` [m]) to ``path`` with its key
    and digest."""
    arrays: dict[str, Any] = {"near": split.near, "coefficients": split.coefficients, "tails": split.tails,
              "bound": np.float64(split.bound), "grid_behind": behind, "grid_ahead": ahead}  # fmt: skip
    np.savez(path, key=np.array(key), digest=np.array(_digest(key, arrays)), **arrays)
    return True


def load_split(
    path: Path, key: str, track: Track, speed: float, dt: float, quantity: str, behind: NDArray, ahead: NDArray
) -> SplitKernels:
    """The split stored at ``path``, checked: its key and digest, its shapes (the grid ``behind``, ``ahead``
    [m]), and at :data:`CHECK_DISTANCES` its rebuilt kernels against the residues of the same quantity
    (:func:`wheelflat.track.continuous.moving_frame_response`) at 0 Hz and CHECK_FREQUENCIES. Any failure is a
    ValueError, and the caller makes the split afresh."""
    from .continuous import moving_frame_response

    with np.load(path, allow_pickle=False) as f:
        stored: dict[str, Any] = {name: f[name] for name in (*_ARRAYS, "key", "digest")}
    if str(stored["key"]) != key:
        raise ValueError("it was stored under another key")
    if str(stored["digest"]) != _digest(key, stored):
        raise ValueError("its content is not what was written (digest)")
    if not (np.array_equal(stored["grid_behind"], behind) and np.array_equal(stored["grid_ahead"], ahead)):
        raise ValueError("its grid of distances is not the table's")
    if any(stored[n].dtype != np.float64 for n in _ARRAYS):
        raise ValueError("its arrays are not float64")
    near, coefficients, tails = (np.ascontiguousarray(stored[n]) for n in _ARRAYS[:3])
    rows = behind.size + ahead.size
    if near.shape[0] != rows or coefficients.shape != (rows, tails.shape[0]) or tails.shape[1] < near.shape[1]:
        raise ValueError("its arrays do not have the shapes of a split of the table")
    if not all(np.isfinite(a).all() for a in (near, coefficients, tails)):
        raise ValueError("non-finite values")
    t = np.arange(tails.shape[1]) * dt
    scale = float(np.abs(moving_frame_response(track, speed, 0.0, 1e-3 if quantity == "shear" else 0.0, quantity)))
    step = float(ahead[1] - ahead[0])
    for d in CHECK_DISTANCES:
        if d == 0.0 and quantity == "shear":
            d = step  # the shear's rows at 0 are its limits from either side
        grid, first = (behind, 0) if d < 0 else (ahead, behind.size)
        row = first + int(np.argmin(np.abs(grid - d)))
        at = float(grid[row - first])
        kernel = coefficients[row] @ tails
        kernel[: near.shape[1]] += near[row]
        for f in (0.0, *CHECK_FREQUENCIES):
            om = 2 * np.pi * f
            got = np.sum(kernel * np.exp(-1j * om * t))
            want = complex(moving_frame_response(track, speed, om, at, quantity).ravel()[0])
            if not abs(got - want) < CHECK_TOLERANCE * scale:
                error = abs(got - want) / scale
                raise ValueError(f"its kernel at {at:g} m is {error:.2g} off the residues at {f:g} Hz")
    return SplitKernels(near, coefficients, tails, float(stored["bound"]))

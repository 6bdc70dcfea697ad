"""A fixed point's kernels split into near weights and a few shared tail shapes, so that a point reads the wheels'
forces in time proportional to the near span rather than the whole memory (issue 16).

A point at the distance ``xi_i`` ahead of a wheel at step i reads ``sum_j K(xi_i, j) dQ[i - j]``, the kernel
``K(xi, j)`` (:func:`wheelflat.track_points.offset_table`) changing with the distance every step: no one
convolution serves the whole history, and a sum over the memory's lags (10,001 at the default step) for each
reading costs what the run does in a hundred steps. Past :data:`NEAR_SPAN` the kernels of all distances are
nearly the same few shapes: the track beneath the whole stretch rings at its sleeper-on-ballast modes, the
bending waves' short-lived detail having passed (the tails' singular values fall below 1e-5 of the first
after 7-9 of them, the rail's moment, shear, displacement and pad force alike at 120 km/h). So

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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ._jit import njit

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
    _, U = np.linalg.eigh(tail @ tail.T)
    error = tail.copy()
    bound = float(np.abs(error).sum(axis=1).max())
    shapes = np.zeros((0, tail.shape[1]))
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
    rows' coefficients alike. ``reversed_force`` is ``dQ[::-1]``, so that the sums run along contiguous memory."""
    n = reversed_force.size
    n_near = near.shape[1]
    for p in range(distances.shape[0]):
        for k in range(distances.shape[1]):
            if not inside[p, k]:
                continue
            pos = (distances[p, k] - start) / spacing
            m = min(max(int(np.floor(pos)), 0), rows - 2)
            f = pos - m
            m += first_row
            i = steps[k]
            length = min(n_near, i + 1)
            x = reversed_force[n - 1 - i : n - 1 - i + length]
            a = near[m, :length]
            b = near[m + 1, :length]
            s0 = 0.0
            s1 = 0.0
            for j in range(length):
                s0 += a[j] * x[j]
                s1 += b[j] * x[j]
            for r in range(tails.shape[0]):
                s0 += coefficients[m, r] * tails[r, k]
                s1 += coefficients[m + 1, r] * tails[r, k]
            out[p, k] += (1.0 - f) * s0 + f * s1

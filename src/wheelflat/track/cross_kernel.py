"""Recursive track memory between two wheels: the rail's response under one wheel to another's force.

The cross weights of :func:`wheelflat.track.continuous.green_function` at an offset d (the wheel read, less the wheel
that pushes, along the track) are split as the point kernel's are (:mod:`wheelflat.track.kernel`): exact near
weights, then a sum of damped exponentials found by the matrix pencil on samples of the tail, with the
whole kernel's compliance pinned to the moving-load deflection at d from residues. What differs is the near
part: the response at a distance arrives late, with a front that no few exponentials follow (a fit of the
tail from 0.64 ms misses a 5.7 m cross kernel's transfer function by ~10 %), so the near part is doubled
until the fit passes (its weights within FIT_TOLERANCE of the direct ones at every step of the span, and
the frequency check), up to a quarter of the fitted span. The check is the point kernel's: the transfer
function against ``alpha(Omega; d) sinc^2(Omega dt / 2)`` from residues, relative to the largest of it on
the grid (the cross kernel's own scale: relative to the point receptance, to which it adds under the
wheel, the same targets would let a tail 2 % off its weights pass at 5.7 m).
"""

from __future__ import annotations

import functools
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..params.parameters import SolverSettings, Track
from .continuous import green_function, receptance, track_green_function
from .kernel import (
    FIT_SPAN,
    FREQUENCY_TOLERANCE,
    SAMPLE_INTERVAL,
    STATIC_TOLERANCE,
    TrackKernel,
    best_fit,
    blas_libraries,
    check_grid,
    disk_cached,
    kernel_key,
    kernel_settings,
    near_steps,
    read_entry,
    tail_fits,
)


def cross_truth(track: Track, speed: float, dt: float, offset: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The check grid [rad/s], the cross kernel's discrete receptance there [m/N] and the largest of it on
    the grid, the scale of its errors [m/N]."""
    omega = check_grid(dt)
    truth = np.asarray(receptance(track, speed, omega, offset=offset) * np.sinc(omega * dt / (2 * np.pi)) ** 2)
    return omega, truth, float(np.max(np.abs(truth)))


def cross_kernel(track: Track, speed: float, settings: SolverSettings, offset: float) -> TrackKernel:
    """:func:`fit_cross_kernel`, kept in memory for the process and on disk (the point kernels' cache,
    :func:`wheelflat.track.kernel.disk_cached`), keyed by the settings that define it and the offset."""
    return _cached(track, float(speed), kernel_settings(settings), float(offset))


@functools.lru_cache(maxsize=256)
def _cached(track: Track, speed: float, settings: SolverSettings, offset: float) -> TrackKernel:
    key = kernel_key(track, speed, settings, offset)
    return disk_cached(
        key,
        lambda: fit_cross_kernel(track, speed, settings, offset),
        lambda path: _load_checked(path, key, track, speed, settings, offset),
        "cross kernel",
        keep_direct=True,
    )


def _load_checked(
    path: Path, key: str, track: Track, speed: float, settings: SolverSettings, offset: float
) -> TrackKernel:
    """The cross kernel of the cache entry at ``path``, checked as the fit checks it, from residues: its
    total compliance is the moving-load deflection at the offset and its transfer function is the cross
    receptance within the fit's tolerance (both relative to the largest cross receptance on the grid)."""
    dt = float(settings.dt)
    n0, sizes = near_steps(dt), []
    while n0 <= (int(round(FIT_SPAN / dt)) + 1) // 4:  # the near parts fit_cross_kernel tries (weights 0..span)
        sizes.append(n0)
        n0 *= 2
    direct = int(round(float(settings.memory) / dt)) + 1  # the direct weights' steps, where no fit passed
    kern = read_entry(path, key, speed, dt, tuple(sizes), direct_size=direct)
    omega, truth, scale = cross_truth(track, speed, dt, offset)
    alpha0 = float(receptance(track, speed, 0.0, offset=offset).real)
    if kern.direct:  # the weights no fit replaced: their misses are the memory's, as when they were made
        static = abs(kern.static_compliance - alpha0) / scale
        if not abs(static - kern.static_error) <= 1e-9 * static:  # the sum of the weights it was made with
            raise ValueError("its compliance is not the one its weights had when they were made")
        error = float(np.max(np.abs(kern.response(omega) - truth)) / scale)
        return replace(kern, frequency_error=error, static_error=static)
    if not abs(kern.static_compliance - alpha0) / scale < STATIC_TOLERANCE:
        raise ValueError("its compliance is not the moving-load deflection at its offset")
    error = float(np.max(np.abs(kern.response(omega) - truth)) / scale)
    if not error < FREQUENCY_TOLERANCE:
        raise ValueError(f"its transfer function is {error:.2g} off the cross receptance")
    return replace(kern, frequency_error=error, static_error=abs(kern.static_compliance - alpha0) / scale)


def fit_cross_kernel(track: Track, speed: float, settings: SolverSettings, offset: float) -> TrackKernel:
    """The fitted kernel of the response at ``offset`` [m] from a load riding at ``speed`` [m/s] (module
    docstring); where no fit passes, the direct weights over ``solver.memory``.

    Its ``frequency_error`` and ``static_error`` are relative to the largest cross receptance on the check
    grid."""
    if offset == 0.0:
        raise ValueError("offset 0 is the point kernel: wheelflat.track.kernel.fit_kernel")
    dt = settings.dt
    with blas_libraries().limit(limits=1):
        c = green_function(track, speed, dt, FIT_SPAN, settings.wavenumbers, settings.max_wavenumber, offset).weights
        omega, truth, scale = cross_truth(track, speed, dt, offset)
        alpha0 = float(receptance(track, speed, 0.0, offset=offset).real)
        q = max(1, int(round(SAMPLE_INTERVAL / dt)))
        n0 = near_steps(dt)
        while n0 <= c.size // 4:
            kern = _fit_tail(c, n0, q, speed, dt, alpha0, omega, truth, scale)
            if kern is not None:
                return kern
            n0 *= 2
        G = track_green_function(track, speed, settings, offset)
        none = np.zeros(0, dtype=np.complex128)
        kern = TrackKernel(speed=float(speed), dt=float(dt), near=G.weights, poles=none, residues=none,
                           fit_error=0.0, static_error=abs(G.static_compliance - alpha0) / scale)  # fmt: skip
        error = float(np.max(np.abs(kern.response(omega) - truth)) / scale)
        return replace(kern, frequency_error=error)


def _fit_tail(
    c: np.ndarray, n0: int, q: int, speed: float, dt: float, alpha0: float, omega: np.ndarray, truth: np.ndarray,
    scale: float,
) -> TrackKernel | None:  # fmt: skip
    """The fewest-term fit of the weights ``c`` beyond ``n0`` that passes (:func:`wheelflat.track.kernel.best_fit`),
    else None."""
    near = c[:n0].copy()
    weight_scale = float(np.max(np.abs(c)))

    def checked(z: np.ndarray, zeta: np.ndarray, a: np.ndarray) -> TrackKernel:
        kern = TrackKernel(speed=float(speed), dt=float(dt), near=near, poles=zeta, residues=a, fit_error=0.0,
                           static_error=0.0)  # fmt: skip
        # the misfit at every step of the span, not only at the samples: the front that arrives at a distance
        # still rings above the samples' Nyquist frequency when the near part is short
        return replace(kern, fit_error=float(np.max(np.abs(kern.weights(c.size) - c)) / weight_scale),
                       static_error=abs(kern.static_compliance - alpha0) / scale,
                       frequency_error=float(np.max(np.abs(kern.response(omega) - truth)) / scale))  # fmt: skip

    return best_fit(checked(*t) for t in tail_fits(c[n0::q], q, alpha0 - float(near.sum())))

"""Recursive track memory: the moving-frame Green's function as near weights plus damped exponentials.

The convolution weights of :func:`wheelflat.track.green_function` are split at ``N0`` steps:

* ``c_0 .. c_{N0-1}`` are kept exactly (they carry the ``sqrt(t)`` start of the response and the rail's
  high-frequency compliance);
* the tail ``c_j, j >= N0`` is a sum of K damped exponentials, ``c_j ~ Re sum_k a_k zeta_k^(j - N0)``,
  found by the matrix-pencil method (Hua & Sarkar, IEEE Trans. ASSP 38 (1990) 814-824) on samples of the
  tail taken every ``q`` steps.

N0 and q follow the time step so that the near part spans at least ``NEAR_SPAN`` and the samples are
``SAMPLE_INTERVAL`` apart, whatever dt.

The rail displacement under the wheel is then ``sum_{j<N0} c_j dQ[n-j] + Re sum_k s_k[n]`` with the
recursion ``s_k[n] = zeta_k s_k[n-1] + a_k dQ[n - N0]``: a fixed cost per step, whatever the history.
The fit is checked on its samples and against the static receptance from residues (an independent
method); it is cached in memory and on disk, keyed by everything that defines it.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import warnings
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .params import ParameterError, SolverSettings, Track
from .track import modal_propagator, receptance

#: bump when the algorithm changes, so that old disk-cache entries are not used
KERNEL_VERSION = 4
NEAR_STEPS = 32  # fewest exact near weights [-]
NEAR_SPAN = 0.32e-3  # the exact near weights cover at least this [s]
SAMPLE_INTERVAL = 0.1e-3  # spacing of the tail samples (Nyquist 5 kHz, far above the tail's content) [s]
FIT_SPAN = 0.05  # the tail is fitted on [near, FIT_SPAN] [s]
MAX_TERMS = 40
PENCIL_WIDTH = 100  # pencil parameter L (Hua & Sarkar: between the number of terms and N - terms)
FIT_TOLERANCE = 2e-3  # of the largest weight; the weights themselves are good to ~3e-4
STATIC_TOLERANCE = 1e-4  # relative, against the residue receptance


@dataclass(frozen=True)
class TrackKernel:
    """Track memory at the moving contact point for the recursive convolution.

    Attributes
    ----------
    speed : V [m/s]
    dt : time step [s]
    near : exact weights c_0 .. c_{N0-1} [m/N]
    poles : zeta_k, per-step decay factors of the tail, |zeta_k| < 1 [-]
    residues : a_k [m/N]
    fit_error : largest misfit on the fitted tail samples, relative to the largest weight [-]
    static_error : relative error of the total compliance against the residue receptance [-]
    """

    speed: float
    dt: float
    near: NDArray[np.float64]
    poles: NDArray[np.complex128]
    residues: NDArray[np.complex128]
    fit_error: float
    static_error: float

    def weights(self, n: int) -> NDArray[np.float64]:
        """The convolution weights c_0 .. c_{n-1} this kernel stands for [m/N]."""
        n0 = self.near.size
        out = np.zeros(n)
        out[: min(n, n0)] = self.near[:n]
        if n > n0:
            j = np.arange(n - n0)
            out[n0:] = (self.residues[None, :] * self.poles[None, :] ** j[:, None]).sum(axis=1).real
        return out

    @property
    def static_compliance(self) -> float:
        """Sum of all weights: the steady displacement under a unit load [m/N]."""
        return float(self.near.sum() + (self.residues / (1.0 - self.poles)).sum().real)


def ramp_samples(
    track: Track, speed: float, dt: float, n_near: int, centres: NDArray[np.int64], n_nodes: int, k_max: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Ramp response R(j dt) [m s/N] for j = 0 .. n_near, and at j - 1, j, j + 1 for each of ``centres``.

    The same modal integral as :func:`wheelflat.track.response_histories` (no quasi-static part), advanced
    by the exact propagator: one step at a time over the near part, then by ``phi^q`` from centre to
    centre (``centres`` equally spaced by q, the first after ``n_near``), reading three neighbouring
    values at each with the rows of ``I, phi, phi^2``. The working memory is a few states of all the
    modes (tens of kB), whatever the number of centres: fresh memory is slow to touch on a virtual
    machine, and a version that held the states of every centre at once (tens of MB) took twice as long
    on the first call in each new worker.

    Returns
    -------
    near : R(0 .. n_near), shape (n_near + 1,)
    triples : shape (len(centres), 3)
    """
    wk, phi, y = modal_propagator(track, speed, dt, n_nodes, k_max)
    first = int(centres[0]) - 1  # the propagation to the centres starts from here
    near = np.empty(n_near + 1)
    near[0] = 0.0
    start = y
    for j in range(1, n_near + 1):
        y = phi @ y
        near[j] = wk @ y[:, 5, 0].real / np.pi
        if j == first:
            start = y
    if first > n_near:
        start = np.linalg.matrix_power(phi, first - n_near) @ y
    q = int(centres[1] - centres[0]) if centres.size > 1 else 1
    jump = np.linalg.matrix_power(phi, q)
    e5 = np.zeros((wk.size, 1, 6), dtype=complex)
    e5[:, 0, 5] = 1.0
    rows = np.concatenate([e5, phi[:, 5:6, :], phi[:, 5:6, :] @ phi], axis=1)  # rows 5 of I, phi, phi^2
    triples = np.empty((centres.size, 3))
    values = np.empty((wk.size, 3, 1), dtype=complex)
    y, y_next = start.copy(), np.empty_like(start)
    for m in range(centres.size):  # y is the state at centre m - 1
        np.matmul(rows, y, out=values)
        triples[m] = wk @ values[:, :, 0].real
        np.matmul(jump, y, out=y_next)
        y, y_next = y_next, y
    return near, triples / np.pi


def _pencil_basis(samples: NDArray[np.float64]) -> NDArray[np.complex128]:
    """Right singular vectors of the Hankel matrix of ``samples`` (matrix pencil, step 1)."""
    L = min(samples.size // 2, PENCIL_WIDTH)
    H = np.lib.stride_tricks.sliding_window_view(samples, L + 1)
    return np.asarray(np.linalg.svd(H, full_matrices=False)[2].conj().T)


def _pencil(
    samples: NDArray[np.float64], basis: NDArray[np.complex128], terms: int
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Matrix-pencil fit ``samples[m] ~ sum_k a_k z_k^m`` with ``terms`` terms; returns (z, a)."""
    V = basis[:, :terms]
    z = np.linalg.eigvals(np.linalg.lstsq(V[:-1], V[1:], rcond=None)[0])
    A = np.vander(z, samples.size, increasing=True).T
    a = np.linalg.lstsq(A, samples.astype(complex), rcond=None)[0]
    return z.astype(np.complex128), a.astype(np.complex128)


def fit_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """Compute the recursive track kernel for (track, speed, dt); see the module docstring.

    Raises :class:`ParameterError` if no fit within ``FIT_TOLERANCE`` and ``STATIC_TOLERANCE`` is found.
    BLAS runs single-threaded here: the matrices are small, and threads only add overhead (2.5x slower
    with two threads on a 2-core machine).
    """
    with blas_libraries().limit(limits=1):
        return _fit_kernel(track, speed, settings)


@functools.cache
def blas_libraries() -> Any:
    """The BLAS libraries of numpy and scipy.linalg (threadpoolctl), found once per process: the search
    of the loaded libraries took 2-9 ms, on fits of about 65 ms. A process forked later keeps them."""
    import scipy.linalg  # noqa: F401  (its own BLAS, which expm uses)
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController().select(user_api="blas")


def _fit_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    dt, n_nodes, k_max = settings.dt, settings.wavenumbers, settings.max_wavenumber
    n0 = max(NEAR_STEPS, int(round(NEAR_SPAN / dt)))
    q = max(1, int(round(SAMPLE_INTERVAL / dt)))
    n_fit = max(int(round(FIT_SPAN / dt)), n0 + 40 * q)
    centres = np.arange(n0, n_fit, q)
    R_near, R_tail = ramp_samples(track, speed, dt, n0, centres, n_nodes, k_max)
    R_near = np.concatenate([[0.0], R_near])  # R(-dt) = 0, R(0), ..., R(n0 dt)
    near = (R_near[2:] - 2.0 * R_near[1:-1] + R_near[:-2]) / dt  # c_0 .. c_{n0-1}
    near[0] += 1.0 / (3 * np.pi * track.bending_stiffness * k_max**3)  # quasi-static part, as in track.py
    tail = (R_tail[:, 2] - 2.0 * R_tail[:, 1] + R_tail[:, 0]) / dt
    scale = float(np.max(np.abs(near)))
    alpha0 = float(receptance(track, speed, 0.0).real)
    best: TrackKernel | None = None
    basis = _pencil_basis(tail)
    for terms in range(6, MAX_TERMS + 1, 2):
        z, a = _pencil(tail, basis, terms)
        if np.any(np.abs(z) >= 1.0):
            continue
        fit = (a[None, :] * z[None, :] ** np.arange(tail.size)[:, None]).sum(axis=1).real
        zeta = z ** (1.0 / q)  # principal root: the tail has no content above the decimated Nyquist
        kern = TrackKernel(
            speed=float(speed),
            dt=float(dt),
            near=near,
            poles=zeta,
            residues=a,
            fit_error=float(np.max(np.abs(fit - tail)) / scale),
            static_error=0.0,
        )
        kern = replace(kern, static_error=abs(kern.static_compliance / alpha0 - 1.0))
        if best is None or kern.fit_error + kern.static_error < best.fit_error + best.static_error:
            best = kern
        if kern.fit_error < FIT_TOLERANCE and kern.static_error < STATIC_TOLERANCE:
            return kern
    raise ParameterError(
        f"track kernel for speed = {speed * 3.6:g} km/h, dt = {dt:g} s could not be fitted "
        f"(best misfit {best.fit_error if best else float('nan'):.2g}); use solver='reference'"
    )


def cache_dir() -> Path:
    """Folder of the on-disk kernel cache: $WHEELFLAT_CACHE_DIR, else ~/.cache/wheelflat."""
    env = os.environ.get("WHEELFLAT_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "wheelflat"


def _key(track: Track, speed: float, settings: SolverSettings) -> str:
    doc = {
        "version": KERNEL_VERSION,
        "track": track.to_dict() | {"name": "", "source": ""},
        "speed": float(speed).hex(),
        "dt": float(settings.dt).hex(),
        "wavenumbers": settings.wavenumbers,
        "max_wavenumber": float(settings.max_wavenumber).hex(),
        "near": [NEAR_STEPS, NEAR_SPAN],
        "q": SAMPLE_INTERVAL,
        "span": FIT_SPAN,
    }
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:32]


def _load_checked(path: Path, key: str, track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """The cache entry at ``path``, checked before use: it names the key it was stored under, its arrays have
    the shapes and types a fit gives, its recursion is stable (|pole| < 1) and its total compliance equals the
    static receptance from residues (an independent method) to the fit's own tolerance. A cache may make a run
    faster, never different: any failure raises ValueError, and the caller fits afresh."""
    n0 = max(NEAR_STEPS, int(round(NEAR_SPAN / settings.dt)))
    with np.load(path, allow_pickle=False) as f:
        stored = {name: f[name] for name in ("key", "near", "poles", "residues", "fit_error", "static_error")}
    if str(stored["key"]) != key:
        raise ValueError("it was stored under another key")
    near, poles, residues = stored["near"], stored["poles"], stored["residues"]
    if near.dtype != np.float64 or near.shape != (n0,):
        raise ValueError(f"near weights {near.dtype} {near.shape}, expected float64 ({n0},)")
    if poles.dtype != np.complex128 or residues.dtype != np.complex128 or poles.shape != residues.shape:
        raise ValueError("poles and residues are not two complex arrays of one shape")
    if poles.ndim != 1 or not 1 <= poles.size <= MAX_TERMS:
        raise ValueError(f"{poles.size} poles")
    if not (np.isfinite(near).all() and np.isfinite(poles).all() and np.isfinite(residues).all()):
        raise ValueError("non-finite values")
    if np.any(np.abs(poles) >= 1.0):
        raise ValueError("an unstable pole")
    kern = TrackKernel(speed=speed, dt=float(settings.dt), near=near, poles=poles, residues=residues,
                       fit_error=float(stored["fit_error"]), static_error=float(stored["static_error"]))  # fmt: skip
    alpha0 = float(receptance(track, speed, 0.0).real)
    if not abs(kern.static_compliance / alpha0 - 1.0) < STATIC_TOLERANCE:
        raise ValueError("its compliance is not the track's static receptance")
    return kern


def track_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """:func:`fit_kernel`, cached in memory and in :func:`cache_dir` (WHEELFLAT_CACHE_DIR=off: memory only).

    Only the settings that define the kernel (dt, wavenumbers, max_wavenumber) are part of the key.
    """
    key = SolverSettings(dt=settings.dt, wavenumbers=settings.wavenumbers, max_wavenumber=settings.max_wavenumber)
    return _cached_kernel(track, float(speed), key)


@functools.lru_cache(maxsize=256)
def _cached_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    use_disk = os.environ.get("WHEELFLAT_CACHE_DIR", "").lower() != "off"
    key = _key(track, speed, settings)
    path = cache_dir() / f"kernel-{key}.npz"
    if use_disk and path.exists():
        try:
            return _load_checked(path, key, track, speed, settings)
        except Exception as e:  # whatever is wrong with the entry, the answer comes from a fresh fit
            warnings.warn(f"kernel cache entry {path} is not valid ({e}); computed again", stacklevel=2)
    kern = fit_kernel(track, speed, settings)
    if use_disk:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.npz")
            np.savez(
                tmp,
                key=np.array(key),
                near=kern.near,
                poles=kern.poles,
                residues=kern.residues,
                fit_error=kern.fit_error,
                static_error=kern.static_error,
            )
            os.replace(tmp, path)
        except OSError:
            pass  # a read-only cache is not an error
    return kern

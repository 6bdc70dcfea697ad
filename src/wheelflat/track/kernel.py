"""Recursive track memory: the moving-frame Green's function as near weights plus damped exponentials.

The convolution weights of :func:`wheelflat.track.continuous.green_function` are split at ``N0`` steps:

* ``c_0 .. c_{N0-1}`` are kept exactly (they carry the ``sqrt(t)`` start of the response and the rail's
  high-frequency compliance);
* the tail ``c_j, j >= N0`` is a sum of K damped exponentials, ``c_j ~ Re sum_k a_k zeta_k^(j - N0)``.
  The poles are found by the matrix-pencil method (Hua & Sarkar, IEEE Trans. ASSP 38 (1990) 814-824) on
  samples of the tail taken every ``q`` steps; the residues by least squares on those samples, constrained
  so that the whole kernel's compliance is the static receptance from residues (the tail beyond the
  samples is extrapolated, and this pins its area).

N0 and q follow the time step so that the near part spans at least ``NEAR_SPAN`` and the samples are
``SAMPLE_INTERVAL`` apart, whatever dt.

The rail displacement under the wheel is then ``sum_{j<N0} c_j dQ[n-j] + Re sum_k s_k[n]`` with the
recursion ``s_k[n] = zeta_k s_k[n-1] + a_k dQ[n - N0]``: a fixed cost per step, whatever the history.

Every fit is checked against a truth it was not fitted to: the kernel's discrete transfer function
``H(Omega) = sum_j c_j exp(-i Omega j dt)`` against the moving-frame receptance from residues,
``alpha(Omega) sinc^2(Omega dt / 2)`` (the response to a piecewise-linear force at the steps), on a
logarithmic grid from 0.1 Hz to 1/(4 dt). Where no sum of damped exponentials passes (a track whose
memory hardly decays: lightly damped or undamped layers, very soft ballast), the kernel is the direct
weights over ``solver.memory``, the reference solver's own convolution: slower, never refused. Kernels
are cached in memory and (fitted ones) on disk, keyed by everything that defines them.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import warnings
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from .._util.notice import notice_if_slow
from ..params.parameters import SolverSettings, Track
from .continuous import beyond_k_max, modal_propagator, receptance, track_green_function
from .memory import TrackMemory

#: bump when the algorithm changes, so that old disk-cache entries are not used
KERNEL_VERSION = 6
NEAR_STEPS = 32  # fewest exact near weights [-]
#: the exact near weights cover at least this [s]: before it the rail still rings at several kHz, which
#: tail samples SAMPLE_INTERVAL apart would alias (0.32 ms left errors of 4-7e-3 of the largest weight
#: between the samples at 60-120 km/h; 0.64 ms, 1e-3)
NEAR_SPAN = 0.64e-3
SAMPLE_INTERVAL = 0.1e-3  # spacing of the tail samples (Nyquist 5 kHz, far above the tail's content) [s]
FIT_SPAN = 0.05  # the tail is fitted on [near, FIT_SPAN] [s]
MAX_TERMS = 40
PENCIL_WIDTH = 100  # pencil parameter L (Hua & Sarkar: between the number of terms and N - terms)
FIT_TOLERANCE = 2e-3  # of the largest weight; the weights themselves are good to ~3e-4
#: largest error of H(Omega) against the receptance, relative to the largest receptance on the grid: the
#: contact force is the flat's depth over the sum of the wheel's, the contact's and the track's
#: receptances, so a relative error e of the track's changes the force by less than e. The fewest terms
#: that reach FREQUENCY_TARGET are taken (each term costs time in every step); failing that, the best
#: fit within FREQUENCY_TOLERANCE (half the fast solver's 2e-3 force target against the reference)
FREQUENCY_TARGET = 2e-4
FREQUENCY_TOLERANCE = 1e-3
CHECK_FREQUENCIES = 150  # points of the logarithmic check grid [-]
STATIC_TOLERANCE = 1e-6  # a cached kernel's compliance against the static receptance (the fit pins it)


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
    frequency_error : largest error of :meth:`response` against the receptance on the check grid, relative
        to the largest receptance there [-] (:func:`frequency_error`)

    A kernel without poles is the direct convolution over ``near`` (see the module docstring).
    """

    speed: float
    dt: float
    near: NDArray[np.float64]
    poles: NDArray[np.complex128]
    residues: NDArray[np.complex128]
    fit_error: float
    static_error: float
    frequency_error: float = math.nan

    @property
    def direct(self) -> bool:
        """True for the direct convolution (no recursive tail)."""
        return self.poles.size == 0

    @functools.cached_property
    def memory(self) -> TrackMemory:
        """This kernel as the track memory of one wheel (made once)."""
        return TrackMemory.single(self.near, self.poles, self.residues)

    def weights(self, n: int) -> NDArray[np.float64]:
        """The convolution weights c_0 .. c_{n-1} this kernel stands for [m/N] (:meth:`TrackMemory.weights`)."""
        return self.memory.weights(0, 0, n)

    @property
    def static_compliance(self) -> float:
        """Sum of all weights: the steady displacement under a unit load [m/N]."""
        return float(self.near.sum() + (self.residues / (1.0 - self.poles)).sum().real)

    def response(self, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
        """Discrete transfer function ``H(Omega) = sum_j c_j exp(-i Omega j dt)`` of all the weights [m/N].

        The tail ``c_{N0+i} = Re sum_k a_k zeta_k^i`` sums in closed form: with ``e = exp(-i Omega dt)``,
        ``e^N0 / 2 sum_k (a_k / (1 - zeta_k e) + conj(a_k) / (1 - conj(zeta_k) e))``.
        """
        omega = np.asarray(omega, dtype=float)
        e = np.exp(-1j * omega * self.dt)[:, None]
        H = np.exp(-1j * self.dt * omega[:, None] * np.arange(self.near.size)) @ self.near
        a, z = self.residues[None, :], self.poles[None, :]
        tail = 0.5 * (a / (1.0 - z * e) + a.conj() / (1.0 - z.conj() * e)).sum(axis=1)
        return np.asarray(H + e[:, 0] ** self.near.size * tail)


def ramp_samples(
    track: Track, speed: float, dt: float, n_near: int, centres: NDArray[np.int64], n_nodes: int, k_max: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Ramp response R(j dt) [m s/N] for j = 0 .. n_near, and at j - 1, j, j + 1 for each of ``centres``.

    The same modal integral as :func:`wheelflat.track.continuous.response_histories` (no quasi-static part), advanced
    by the exact propagator: one step at a time over the near part, then by ``phi^q`` from centre to
    centre (``centres`` equally spaced by q, the first after ``n_near``), reading three neighbouring
    values at each with the rows of ``I, phi, phi^2``. The working memory is a few states of all the
    modes (tens of kB), whatever the number of centres: fresh memory is slow to touch on a virtual
    machine, and holding the states of every centre at once (tens of MB) slowed the first call in each
    new worker.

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
        near[j] = wk @ y[:, -1, 0].real / np.pi  # R, the last state
        if j == first:
            start = y
    if first > n_near:
        start = np.linalg.matrix_power(phi, first - n_near) @ y
    q = int(centres[1] - centres[0]) if centres.size > 1 else 1
    jump = np.linalg.matrix_power(phi, q)
    last = phi.shape[-1] - 1  # R, the last state
    e_r = np.zeros((wk.size, 1, last + 1), dtype=complex)
    e_r[:, 0, last] = 1.0
    rows = np.concatenate([e_r, phi[:, last:, :], phi[:, last:, :] @ phi], axis=1)  # R rows of I, phi, phi^2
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


def _pencil_poles(basis: NDArray[np.complex128], terms: int) -> NDArray[np.complex128]:
    """The ``terms`` poles z_k of ``samples[m] ~ sum_k a_k z_k^m`` (matrix pencil, step 2), stable ones only."""
    V = basis[:, :terms]
    z = np.linalg.eigvals(np.linalg.lstsq(V[:-1], V[1:], rcond=None)[0]).astype(np.complex128)
    return z[np.abs(z) < 1.0]  # a growing term fits noise: dropped, the residues are found without it


def _constrained_residues(
    samples: NDArray[np.float64], z: NDArray[np.complex128], zeta: NDArray[np.complex128], area: float
) -> NDArray[np.complex128]:
    """Residues a_k of ``samples[m] ~ Re sum_k a_k z_k^m`` by least squares, subject to the tail's whole
    area ``Re sum_k a_k / (1 - zeta_k) = area`` (null-space method, with real unknowns Re a, Im a)."""
    A = np.vander(z, samples.size, increasing=True).T
    B = np.hstack([A.real, -A.imag])
    c = 1.0 / (1.0 - zeta)
    r = np.concatenate([c.real, -c.imag])
    x0 = r * (area / (r @ r))
    Z = np.linalg.svd(r[None, :])[2][1:].T  # an orthonormal basis of the constraint's null space
    x = x0 + Z @ np.linalg.lstsq(B @ Z, samples - B @ x0, rcond=None)[0]
    return (x[: z.size] + 1j * x[z.size :]).astype(np.complex128)


def check_grid(dt: float) -> NDArray[np.float64]:
    """Circular frequencies of the frequency check, 0.1 Hz to 1/(4 dt), logarithmic [rad/s]."""
    return 2 * np.pi * np.geomspace(0.1, 0.25 / dt, CHECK_FREQUENCIES)


def discrete_receptance(track: Track, speed: float, dt: float, omega: NDArray[np.float64]) -> NDArray[np.complex128]:
    """What the weights' transfer function must be: ``alpha(Omega) sinc^2(Omega dt / 2)`` [m/N].

    A piecewise-linear force through the samples ``exp(i Omega n dt)`` is ``exp(i Omega t)`` times the hat
    function's spectrum ``sinc^2`` (plus images at ``Omega + 2 pi m / dt``, where the rail's receptance is
    negligible); ``alpha`` is :func:`wheelflat.track.continuous.receptance`, from residues.
    """
    return np.asarray(receptance(track, speed, omega) * np.sinc(omega * dt / (2 * np.pi)) ** 2)


def frequency_error(kern: TrackKernel, truth: NDArray[np.complex128], omega: NDArray[np.float64]) -> float:
    """Largest ``|H(Omega) - truth|`` over ``omega``, relative to the largest ``|truth|`` [-]."""
    return float(np.max(np.abs(kern.response(omega) - truth)) / np.max(np.abs(truth)))


def checked_frequency_error(kern: TrackKernel, track: Track) -> float:
    """:func:`frequency_error` of ``kern`` on its check grid, against the receptance of ``track`` [-]."""
    omega = check_grid(kern.dt)
    return frequency_error(kern, discrete_receptance(track, kern.speed, kern.dt, omega), omega)


def fit_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """The track kernel for (track, speed, dt): fitted, else direct (see the module docstring).

    BLAS runs single-threaded here: the matrices are small, and threads only add overhead.
    """
    with blas_libraries().limit(limits=1):
        return _fit_kernel(track, speed, settings) or direct_kernel(track, speed, settings)


@functools.cache
def blas_libraries() -> Any:
    """The BLAS libraries of numpy and scipy.linalg (threadpoolctl), found once per process (the search of
    the loaded libraries is not cheap beside a fit). A process forked later keeps them."""
    import scipy.linalg  # noqa: F401  (its own BLAS, which expm uses)
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController().select(user_api="blas")


def near_steps(dt: float) -> int:
    """N0, the number of exact near weights at the time step dt [s]."""
    return max(NEAR_STEPS, int(round(NEAR_SPAN / dt)))


def _fit_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel | None:
    """The fitted kernel with the fewest terms that passes the checks (module docstring), or None."""
    dt, n_nodes, k_max = settings.dt, settings.wavenumbers, settings.max_wavenumber
    n0 = near_steps(dt)
    q = max(1, int(round(SAMPLE_INTERVAL / dt)))
    n_fit = max(int(round(FIT_SPAN / dt)), n0 + 40 * q)
    centres = np.arange(n0, n_fit, q)
    R_near, R_tail = ramp_samples(track, speed, dt, n0, centres, n_nodes, k_max)
    R_near = np.concatenate([[0.0], R_near])  # R(-dt) = 0, R(0), ..., R(n0 dt)
    near = (R_near[2:] - 2.0 * R_near[1:-1] + R_near[:-2]) / dt  # c_0 .. c_{n0-1}
    near[0] += beyond_k_max(track, k_max, 0.0, "displacement")  # the quasi-static part, as in continuous.py
    tail = (R_tail[:, 2] - 2.0 * R_tail[:, 1] + R_tail[:, 0]) / dt
    scale = float(np.max(np.abs(near)))
    alpha0 = float(receptance(track, speed, 0.0).real)
    omega = check_grid(dt)
    truth = discrete_receptance(track, speed, dt, omega)

    def checked(z: NDArray[np.complex128], zeta: NDArray[np.complex128], a: NDArray[np.complex128]) -> TrackKernel:
        fit = (np.vander(z, tail.size, increasing=True).T @ a).real
        kern = TrackKernel(speed=float(speed), dt=float(dt), near=near, poles=zeta, residues=a,
                           fit_error=float(np.max(np.abs(fit - tail)) / scale), static_error=0.0)  # fmt: skip
        return replace(kern, static_error=abs(kern.static_compliance / alpha0 - 1.0),
                       frequency_error=frequency_error(kern, truth, omega))  # fmt: skip

    return best_fit(checked(*t) for t in tail_fits(tail, q, alpha0 - float(near.sum())))


def tail_fits(
    tail: NDArray[np.float64], q: int, area: float
) -> Iterator[tuple[NDArray[np.complex128], NDArray[np.complex128], NDArray[np.complex128]]]:
    """Fits of the tail samples ``tail`` (every q steps) with 6, 8, ... MAX_TERMS terms, fewest first: the
    poles per sample z, per step zeta and the residues a, the tail's area pinned to ``area`` [m/N]."""
    basis = _pencil_basis(tail)
    for terms in range(6, MAX_TERMS + 1, 2):
        z = _pencil_poles(basis, terms)
        if z.size == 0:
            continue
        zeta = z ** (1.0 / q)  # principal root; the frequency check catches a tail with content above it
        yield z, zeta, _constrained_residues(tail, z, zeta, area)


def best_fit(kernels: Iterable[TrackKernel]) -> TrackKernel | None:
    """The first of ``kernels`` (fewest terms first) that reaches FREQUENCY_TARGET, else the best within
    FREQUENCY_TOLERANCE, else None; a kernel whose fit errs by FIT_TOLERANCE or more never passes."""
    best: TrackKernel | None = None
    for kern in kernels:
        if kern.fit_error >= FIT_TOLERANCE or not kern.frequency_error < FREQUENCY_TOLERANCE:
            continue
        if kern.frequency_error < FREQUENCY_TARGET:
            return kern
        if best is None or kern.frequency_error < best.frequency_error:
            best = kern
    return best


def direct_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """The direct weights over ``settings.memory`` as a kernel without a recursive tail [m/N].

    This is the reference solver's convolution; where it misses the static compliance by more than
    :data:`MEMORY_TOLERANCE`, a warning says that ``solver.memory`` is short for this track.
    """
    G = track_green_function(track, speed, settings)
    kern = TrackKernel(speed=float(speed), dt=float(settings.dt), near=G.weights,
                       poles=np.zeros(0, dtype=np.complex128), residues=np.zeros(0, dtype=np.complex128),
                       fit_error=0.0, static_error=check_memory(G.static_compliance, track, speed))  # fmt: skip
    return replace(kern, frequency_error=checked_frequency_error(kern, track))


def cache_dir() -> Path:
    """Folder of the on-disk kernel cache: $WHEELFLAT_CACHE_DIR, else ~/.cache/wheelflat."""
    env = os.environ.get("WHEELFLAT_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "wheelflat"


def kernel_key(track: Track, speed: float, settings: SolverSettings, offset: float = 0.0) -> str:
    doc = {
        "version": KERNEL_VERSION,
        "track": track.dynamics_dict() | {"name": "", "source": ""},
        "speed": float(speed).hex(),
        "dt": float(settings.dt).hex(),
        "wavenumbers": settings.wavenumbers,
        "max_wavenumber": float(settings.max_wavenumber).hex(),
        "near": [NEAR_STEPS, NEAR_SPAN],
        "q": SAMPLE_INTERVAL,
        "span": FIT_SPAN,
        "frequency": [FREQUENCY_TARGET, FREQUENCY_TOLERANCE, CHECK_FREQUENCIES],
    }
    if offset:  # a cross kernel's (wheelflat.track.cross_kernel); the point kernels keep the key they had
        doc["offset"] = float(offset).hex()
        # a cross kernel that no fit passes is its direct weights over the memory, kept too (disk_cached)
        doc["memory"] = float(settings.memory).hex()
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:32]


def _digest(arrays: dict[str, Any]) -> str:
    """SHA-256 of an entry's key and numbers, as written: any change of a byte of them is seen on loading."""
    h = hashlib.sha256()
    for name in ("key", "near", "poles", "residues", "fit_error", "static_error", "frequency_error"):
        value = np.asarray(arrays[name])
        h.update(f"{name}:{value.dtype.str}:{value.shape}:".encode())
        h.update(value.tobytes())
    return h.hexdigest()


def read_entry(
    path: Path, key: str, speed: float, dt: float, near_sizes: tuple[int, ...], direct_size: int | None = None
) -> TrackKernel:
    """The kernel of the cache entry at ``path``, checked for what any fit gives: it names the key it was
    stored under, its numbers are the ones written (a digest: damage is seen exactly), its arrays have the
    shapes (a near part of one of ``near_sizes``) and types a fit gives, and its recursion is stable
    (|pole| < 1); or, where ``direct_size`` is given, the direct weights no fit replaced (that many, no tail).
    The caller checks it against the track (:func:`disk_cached`); any failure is a ValueError."""
    with np.load(path, allow_pickle=False) as f:
        names = ("key", "near", "poles", "residues", "fit_error", "static_error", "frequency_error", "digest")
        stored = {name: f[name] for name in names}
    if str(stored["key"]) != key:
        raise ValueError("it was stored under another key")
    if str(stored["digest"]) != _digest(stored):
        raise ValueError("its content is not what was written (digest)")
    near, poles, residues = stored["near"], stored["poles"], stored["residues"]
    if direct_size is not None and poles.size == 0:  # the direct weights of a kernel no fit passed
        if near.dtype != np.float64 or near.shape != (direct_size,) or residues.size != 0:
            raise ValueError(f"direct weights {near.dtype} {near.shape}, expected float64 of {direct_size} steps")
        if not np.isfinite(near).all():
            raise ValueError("non-finite values")
        return TrackKernel(speed=speed, dt=dt, near=near, poles=poles.astype(np.complex128),
                           residues=residues.astype(np.complex128), fit_error=float(stored["fit_error"]),
                           static_error=float(stored["static_error"]))  # fmt: skip
    if near.dtype != np.float64 or near.ndim != 1 or near.size not in near_sizes:
        raise ValueError(f"near weights {near.dtype} {near.shape}, expected float64 of {near_sizes} steps")
    if poles.dtype != np.complex128 or residues.dtype != np.complex128 or poles.shape != residues.shape:
        raise ValueError("poles and residues are not two complex arrays of one shape")
    if poles.ndim != 1 or not 1 <= poles.size <= MAX_TERMS:
        raise ValueError(f"{poles.size} poles")
    if not (np.isfinite(near).all() and np.isfinite(poles).all() and np.isfinite(residues).all()):
        raise ValueError("non-finite values")
    if np.any(np.abs(poles) >= 1.0):
        raise ValueError("an unstable pole")
    return TrackKernel(speed=speed, dt=dt, near=near, poles=poles, residues=residues,
                       fit_error=float(stored["fit_error"]), static_error=float(stored["static_error"]))  # fmt: skip


T = TypeVar("T")


def cached_file(
    path: Path, compute: Callable[[], T], load: Callable[[Path], T], write: Callable[[Path, T], bool], what: str,
    stacklevel: int = 4, once: str = "once per track, speed and time step",
) -> T:  # fmt: skip
    """``compute()``, kept in the file ``path`` of :func:`cache_dir` (WHEELFLAT_CACHE_DIR=off: not at all): a
    file there is used only as ``load(path)`` returns it (checked: a cache may make a run faster, never
    different), else the value is computed afresh with a warning naming ``what``. A fresh value is written by
    ``write(tmp, value)`` to a temporary file renamed over ``path``, unless ``write`` says False (a value that a
    later load could not check); a cache that cannot be written is not an error. The warning points
    ``stacklevel`` frames up (4: the caller of the function that called this one's caller); ``once`` says, in
    the notice of a slow computation, how often it is made."""
    use_disk = os.environ.get("WHEELFLAT_CACHE_DIR", "").lower() != "off"
    if use_disk and path.exists():
        try:
            return load(path)
        except Exception as e:  # whatever is wrong with the entry, the answer comes from a fresh computation
            warnings.warn(f"{what} cache entry {path} is not valid ({e}); computed again", stacklevel=stacklevel)
    with notice_if_slow(f"computing the track's {what} ({once}; then read from the disk cache, {cache_dir()}): a "
                        "few seconds each", once=True):  # fmt: skip
        value = compute()
    if use_disk:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.npz")
            if write(tmp, value):
                os.replace(tmp, path)
        except OSError:
            pass  # a read-only cache is not an error
    return value


def disk_cached(
    key: str, fit: Callable[[], TrackKernel], load: Callable[[Path], TrackKernel], what: str = "kernel",
    keep_direct: bool = False,
) -> TrackKernel:  # fmt: skip
    """``fit()``, kept in :func:`cache_dir` under ``key`` (:func:`cached_file`): an entry there is used only as
    ``load(path)`` returns it (checked against what it was not fitted to, see :func:`_load_checked`), else it
    is fitted afresh with a warning. Direct kernels are written only with ``keep_direct`` (a cross kernel's,
    whose key names the memory its weights span)."""

    def write(tmp: Path, kern: TrackKernel) -> bool:
        if kern.direct and not keep_direct:
            return False
        entry: dict[str, Any] = {
            "key": np.array(key),
            "near": kern.near,
            "poles": kern.poles,
            "residues": kern.residues,
            "fit_error": np.float64(kern.fit_error),
            "static_error": np.float64(kern.static_error),
            "frequency_error": np.float64(kern.frequency_error),
        }
        np.savez(tmp, digest=np.array(_digest(entry)), **entry)
        return True

    return cached_file(cache_dir() / f"kernel-{key}.npz", fit, load, write, what)


def _load_checked(path: Path, key: str, track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """The point kernel of the cache entry at ``path`` (:func:`read_entry`), checked before use against what
    it was not fitted to: its total compliance is the static receptance from residues and its transfer
    function passes the fit's frequency check (independent methods: an entry rewritten whole, digest
    included, changes no answer by more than the fit's own tolerance). A cache may make a run faster, never
    different: any failure raises ValueError, and the caller fits afresh."""
    kern = read_entry(path, key, speed, float(settings.dt), (near_steps(settings.dt),))
    alpha0 = float(receptance(track, speed, 0.0).real)
    if not abs(kern.static_compliance / alpha0 - 1.0) < STATIC_TOLERANCE:
        raise ValueError("its compliance is not the track's static receptance")
    error = checked_frequency_error(kern, track)
    if not error < FREQUENCY_TOLERANCE:
        raise ValueError(f"its transfer function is {error:.2g} off the track's receptance")
    return replace(kern, frequency_error=error)


def track_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """:func:`fit_kernel`, cached in memory and in :func:`cache_dir` (WHEELFLAT_CACHE_DIR=off: memory only).

    Only the settings that define the kernel (dt, wavenumbers, max_wavenumber, and memory for a direct
    one) are part of the key; direct kernels are not written to disk (they cost what the reference
    solver's weights cost, and nothing independent could check them on loading).
    """
    return _cached_kernel(track, float(speed), kernel_settings(settings))


def kernel_settings(settings: SolverSettings) -> SolverSettings:
    """The settings that define a kernel (dt, wavenumbers, max_wavenumber, memory), the rest at their
    defaults: the key of the in-memory caches."""
    return SolverSettings(
        dt=settings.dt, wavenumbers=settings.wavenumbers, max_wavenumber=settings.max_wavenumber, memory=settings.memory
    )


@functools.lru_cache(maxsize=256)
def _cached_kernel(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    key = kernel_key(track, speed, settings)
    return disk_cached(key, lambda: fit_kernel(track, speed, settings),
                       lambda path: _load_checked(path, key, track, speed, settings))  # fmt: skip


#: kept convolution weights that miss the track's static compliance by more than this are warned about
MEMORY_TOLERANCE = 1e-3


def check_memory(compliance: float, track: Track, speed: float) -> float:
    """Relative error of the kept convolution weights' sum ``compliance`` [m/N] against the track's static
    receptance (from residues), with a warning above ``MEMORY_TOLERANCE``: the rest of the track's memory is
    cut off by ``solver.memory`` [-]."""
    alpha0 = float(receptance(track, speed, 0.0).real)
    error = abs(compliance / alpha0 - 1.0)
    if not error < MEMORY_TOLERANCE:
        warnings.warn(
            f"solver.memory keeps {compliance / alpha0:.1%} of the track's static compliance at {speed * 3.6:g} "
            "km/h (its memory decays slowly); a longer solver.memory [s] is more exact",
            stacklevel=3,
        )
    return error

"""What the track feels of loads riding along it, at any distance from them: the rail's displacement, bending
moment and shear force, the sleeper's displacement, and the forces in the pad and the ballast (issue 16).

The steady response to constant loads riding at the speed V is the static loads of the wheels as they move,
the part of a rail instrument's reading that the flat does not make;
:func:`wheelflat.outputs.under_wheels.rail_moment_under_wheels` adds
the part that the dynamic contact forces of a run make. Each quantity is a
wavenumber integral in the frame moving with the load, closed by residues
(:func:`wheelflat.track.continuous.moving_frame_response`); at V = 0 they are Hetényi's beam on an elastic foundation,
with the pad and the ballast in series as its foundation modulus.

Positions are distances from the load, riding with it: ahead of it for d > 0, behind for d < 0 [m]. Signs as
in engineering practice: displacement downward positive, sagging moment positive, shear ``dM/dx``, the pad
and the ballast positive in compression. Forces of the pad and the ballast are per unit length of rail
[N/m], as the model smears the sleepers along it.

References
----------
M. Hetényi, *Beams on Elastic Foundation*, University of Michigan Press (1946), Ch. II.
L. Frýba, *Vibration of Solids and Structures under Moving Loads*, 3rd ed., Thomas Telford (1999), Ch. 8
(a beam on an elastic foundation under a moving constant force: the steady state in the moving frame).
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params.parameters import ParameterError, SolverSettings, Track
from .continuous import moving_frame_response, track_green_function


def steady_response(track: Track, speed: float, offsets: ArrayLike, quantity: str, load: float = 1.0) -> NDArray:
    """The steady response to a constant ``load`` [N] riding at ``speed`` [m/s], at ``offsets`` from it [m].

    Returns the real response at each offset, in the unit of :data:`wheelflat.track.continuous.RESPONSES` times N:
    displacements [m], moment [N m], shear [N], pad and ballast forces [N/m].
    """
    _check_speed(speed)  # the quantity is moving_frame_response's to check
    d = np.asarray(offsets, dtype=float)
    return np.asarray(moving_frame_response(track, speed, 0.0, d, quantity).real * load)


def static_loads_response(
    track: Track, speed: float, loads: Sequence[float], positions: Sequence[float], at: ArrayLike, quantity: str
) -> NDArray:
    """The steady response at track positions ``at`` to several constant loads riding together at ``speed``.

    ``loads`` [N] at ``positions`` [m] along the track (a wagon's wheels with their static loads), ``at`` [m]
    on the same axis riding with them; the responses add (the track is linear).
    """
    if len(loads) != len(positions):
        raise ParameterError(f"{len(loads)} loads at {len(positions)} positions: give one position per load")
    x = np.asarray(at, dtype=float)
    return sum(
        (steady_response(track, speed, x - p, quantity, q) for q, p in zip(loads, positions, strict=True)),
        start=np.zeros(np.shape(x)),
    )


def rail_stress(track: Track, moment: ArrayLike, where: str) -> NDArray:
    """The rail's elastic bending stress at the bottom of its foot or the top of its head [Pa], from its bending
    moment ``moment`` [N m] (sagging positive): ``M / W_foot`` at the foot, ``-M / W_head`` at the head, tension
    positive (Navier: ``sigma = M y / I``, y the distance from the neutral axis, ``W = I / y``; a sagging moment
    stretches the foot and squeezes the head). The beam's stress only: not the contact stresses under the wheel,
    nor the rail's residual and thermal stresses.
    """
    if where not in ("foot", "head"):
        raise ParameterError(f"where = {where!r}: the rail's stress is read at its 'foot' or its 'head'")
    if not track.has_stresses:
        raise ParameterError(
            f"track {track.name!r} has no section moduli (track.rail_section_modulus_head, _foot [m^3]): its rail's "
            "stresses are not known; --set them, or use a track preset that has them"
        )
    w = track.rail_section_modulus_foot if where == "foot" else track.rail_section_modulus_head
    assert w is not None
    m = np.asarray(moment, dtype=float)
    return m / w if where == "foot" else -m / w


def spectra_of(x: NDArray, n_weights: int, multiple: int = 1) -> NDArray:
    """The rfft of each row of ``x`` zero-padded past its convolution with ``n_weights`` weights (to a
    ``multiple`` of :func:`fast_length`): what :func:`convolved_rows` takes (numpy's FFT: scipy.signal costs a
    second to import)."""
    return np.fft.rfft(x, multiple * fast_length(-(-(x.shape[-1] + n_weights - 1) // multiple)), axis=-1)


def fast_length(n: int) -> int:
    """The smallest even number at least ``n`` with no prime factor above 5, a length numpy's FFT is fast at
    (a power of 2 can be nearly twice as long: 131,072 for 66,550, where 67,500 serves): scipy.fft.next_fast_len's
    kind of length, made even for the inverse real FFT, without scipy.fft's 0.2 s import beside a run of
    milliseconds."""
    best = 1 << max(1, int(np.ceil(np.log2(max(n, 2)))))
    five = 1
    while five < best:
        three = five
        while three < best:
            m = 2 * three
            while m < n:
                m *= 2
            best = min(best, m)
            three *= 3
        five *= 5
    return best


def convolved_spectra(spectrum: NDArray, weight_spectra: NDArray, n: int) -> NDArray:
    """:func:`convolved_rows` from the weights' own rfft at the same length, ``weight_spectra[r]``."""
    return np.asarray(np.fft.irfft(weight_spectra * spectrum[None, :], 2 * (spectrum.size - 1), axis=1)[:, :n])


def convolved_rows(spectrum: NDArray, weights: NDArray, n: int) -> NDArray:
    """``sum_j weights[r, j] x[i - j]`` for each row r and step i < n, from x's :func:`spectra_of`, in blocks
    of 64 rows."""
    size = 2 * (spectrum.size - 1)
    out = np.empty((weights.shape[0], n))
    for c in range(0, weights.shape[0], 64):
        out[c : c + 64] = convolved_spectra(spectrum, np.fft.rfft(weights[c : c + 64], size, axis=1), n)
    return out


#: a kernel's check on loading from the disk cache: its static sum and its transfer function at
#: CHECK_FREQUENCIES against the residues, within this of the quantity's static value at the load (measured,
#: moment: 5e-9 at 0 and at 0.3-2 m, 3e-5 at 300 Hz, where the hat functions' interpolation error grows as
#: (omega dt)^2; pad force 1.4e-4 at 300 Hz, its damping carrying more of the high frequencies)
KERNEL_TOLERANCE = 1e-3
CHECK_FREQUENCIES = (50.0, 300.0)  # [Hz]
#: 2: the moment's and the shear's wavenumbers beyond the quadrature at an offset added (version 1 lacked them)
KERNEL_VERSION = 2


@functools.lru_cache(maxsize=64)
def kernel_weights(track: Track, speed: float, settings: SolverSettings, offset: float, quantity: str) -> NDArray:
    """The weights of ``quantity``'s kernel (:func:`wheelflat.track.continuous.green_function`) for these kernel
    settings,
    made once per process (read only) and kept in the disk cache beside the track kernels
    (:func:`wheelflat.track.kernel.cache_dir`; WHEELFLAT_CACHE_DIR=off: not at all), checked when loaded
    (:func:`_check_weights`): a cache may make a run faster, never different."""
    import hashlib
    import json

    from .kernel import cache_dir, cached_file

    doc = {"version": KERNEL_VERSION, "track": track.dynamics_dict(),
           "speed": float(speed).hex(), "dt": float(settings.dt).hex(), "memory": float(settings.memory).hex(),
           "wavenumbers": settings.wavenumbers, "max_wavenumber": float(settings.max_wavenumber).hex(),
           "offset": float(offset).hex(), "quantity": quantity}  # fmt: skip
    key = hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:32]

    def load(path: Path) -> NDArray:
        with np.load(path) as entry:
            stored = np.array(entry["weights"], dtype=float)
            if str(entry["key"]) != key or str(entry["digest"]) != hashlib.sha256(stored.tobytes()).hexdigest():
                raise ValueError("its key or digest is not its own")
        _check_weights(stored, track, speed, settings, offset, quantity)
        return stored

    def write(tmp: Path, weights: NDArray) -> bool:
        try:  # written only where a later load can be checked: a memory too short to reach the static value
            _check_weights(weights, track, speed, settings, offset, quantity)  # is computed afresh each time
        except ValueError:
            return False
        np.savez(
            tmp, key=np.array(key), weights=weights, digest=np.array(hashlib.sha256(weights.tobytes()).hexdigest())
        )
        return True

    weights = cached_file(
        cache_dir() / f"{quantity}-{key}.npz",
        lambda: track_green_function(track, speed, settings, offset, quantity).weights,
        load, write, f"{quantity} kernel", stacklevel=3,
    )  # fmt: skip
    weights.setflags(write=False)
    return weights


def _check_weights(
    weights: NDArray, track: Track, speed: float, settings: SolverSettings, offset: float, quantity: str
) -> None:
    """Raise ValueError unless ``weights`` are ``quantity``'s kernel: their length, their static sum and their
    transfer function against the residues of the same quantity (an independent method)."""
    if weights.shape != (int(round(settings.memory / settings.dt)) + 1,) or not np.all(np.isfinite(weights)):
        raise ValueError("its weights have another length, or are not finite")
    at_load = 1e-3 if quantity == "shear" else 0.0  # the shear jumps under the load: its value beside it
    scale = abs(float(moving_frame_response(track, speed, 0.0, at_load, quantity).real))
    t = np.arange(weights.size) * settings.dt
    for f in (0.0, *CHECK_FREQUENCIES):
        om = 2 * np.pi * f
        got = np.sum(weights * np.exp(-1j * om * t))
        want = moving_frame_response(track, speed, om, offset, quantity)
        if not abs(got - want) < KERNEL_TOLERANCE * scale:
            raise ValueError(f"its transfer function at {f:g} Hz is {abs(got - want) / scale:.2g} off the residues")


def _check_speed(speed: float) -> None:
    if not (np.isfinite(speed) and speed >= 0):
        raise ParameterError(f"speed = {speed!r} m/s: a speed is finite and not negative")

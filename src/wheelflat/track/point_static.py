"""The static loads' shape along a fixed point's readings: :func:`wheelflat.track.response.steady_response` at
the distances a point passes, evaluated by its residues as the wheel moves on.

A point's distance from a wheel falls by the same amount every reading, ``d_k = d_0 - k V dt`` (``every`` steps
apart), so each pole's exponential ``exp(i r d_k)`` is the last one times ``exp(-i r V dt)``: one complex
product per pole and reading in place of an exponential, the exponential taken afresh every :data:`ANCHOR`
readings, where the side of the wheel changes, and wherever the distances do not step evenly, which keeps the
products' round-off to a few units in the last place of the largest value (module :mod:`wheelflat.track.continuous`'s
``residue_sum`` gives the same sums, one exponential each).
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from .._util.jit import njit
from ..params.parameters import Track

#: readings between two exponentials taken afresh (each product adds round-off of about 1e-16 of the value)
ANCHOR = 32


def steady_rows(track: Track, speed: float, offsets: NDArray, quantity: str, load: float) -> NDArray:
    """The steady response to a constant ``load`` [N] riding at ``speed`` [m/s] at ``offsets[p, k]`` from it [m],
    each row the distances one point passes (any distances are read right; evenly stepped ones fast): what
    :func:`wheelflat.track.response.steady_response` gives, in the unit of :data:`wheelflat.track.continuous.RESPONSES`
    times N."""
    return _steady(track, speed, offsets, quantity, load, 0.0)


def steady_differences(
    track: Track, speed: float, offsets: NDArray, apart: float, quantity: str, load: float
) -> NDArray:
    """:func:`steady_rows` at ``offsets`` less :func:`steady_rows` at ``offsets + apart`` [m] (a crib's pair of
    gauges, :func:`wheelflat.outputs.points.point_differences`), in one pass: where both are on one side of the
    load, each pole's exponential at the first distance times its residue less the same at the second is one
    term, ``Res (1 - exp(i r apart)) exp(i r d)``; where the load is between them, the second is read alone
    by its own exponentials. A distance of the second at 0 m reads the shear just ahead of the load."""
    return _steady(track, speed, offsets, quantity, load, float(apart))


def _steady(track: Track, speed: float, offsets: NDArray, quantity: str, load: float, apart: float) -> NDArray:
    """:func:`steady_rows` (``apart`` = 0) or :func:`steady_differences`."""
    from .continuous import check_offsets

    d = np.ascontiguousarray(np.atleast_2d(np.asarray(offsets, dtype=float)))
    check_offsets(d, quantity)
    out = np.empty(d.shape)
    _residue_rows(*_poles(track, float(speed), quantity), d, load, out, apart)
    return out.reshape(np.shape(offsets))


@functools.lru_cache(maxsize=32)
def _poles(track: Track, speed: float, quantity: str) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """The constant load's poles and residues (:func:`wheelflat.track.continuous.moving_frame_poles`), those ahead
    of the
    load (decaying for d >= 0) then those behind, made once for the cases at one speed."""
    from .continuous import moving_frame_poles

    roots, terms = moving_frame_poles(track, speed, 0.0, quantity)
    up = roots[0].imag > 0
    return roots[0][up], terms[0][up], roots[0][~up], terms[0][~up]


@njit(cache=True)
def _residue_rows(
    ahead: NDArray, terms_ahead: NDArray, behind: NDArray, terms_behind: NDArray, d: NDArray, load: float,
    out: NDArray, apart: float = 0.0,
) -> None:  # fmt: skip
    """``out[p, k] = load Re(i sum Res exp(i r d))`` over the poles ``ahead`` for ``d >= 0``, ``-i sum`` over
    ``behind`` for d < 0 (track.residue_sum), each exponential the last one's times the step's where the
    distances step evenly (module docstring); with ``apart`` > 0 [m], less the same at ``d + apart``
    (:func:`steady_differences`)."""
    n = max(ahead.size, behind.size)
    poles = np.zeros((2, n), dtype=np.complex128)  # row 0 ahead, row 1 behind; a missing pole has no residue
    terms = np.zeros((2, n), dtype=np.complex128)
    poles[0, : ahead.size] = ahead
    terms[0, : ahead.size] = 1j * load * terms_ahead
    poles[1, : behind.size] = behind
    terms[1, : behind.size] = -1j * load * terms_behind
    reading = terms.copy()  # what each exponential at d is weighted by: with a pair on one side, both readings
    if apart > 0.0:
        reading *= 1.0 - np.exp(1j * poles * apart)
    decay = np.max(np.abs(poles.imag)) if n else 0.0
    e = np.empty(n, dtype=np.complex128)
    f = np.empty(n, dtype=np.complex128)
    for p in range(d.shape[0]):
        anchor = -ANCHOR
        first = 0.0
        step = 0.0
        side = 0
        for k in range(d.shape[1]):
            x = d[p, k]
            here = 0 if x >= 0.0 else 1
            expected = first + (k - anchor) * step
            if k - anchor < ANCHOR and here == side and abs(x - expected) <= 1e-12 * (1.0 + abs(x)):
                for j in range(n):
                    e[j] *= f[j]
            else:
                anchor, first, side = k, x, here
                step = d[p, k + 1] - x if k + 1 < d.shape[1] else 0.0
                if not abs(step) * decay < 20.0:  # a step's factor could overflow: each exponential afresh
                    step = np.nan
                for j in range(n):
                    e[j] = np.exp(1j * poles[here, j] * x)
                    f[j] = np.exp(1j * poles[here, j] * step)
            s = 0.0
            x2 = x + apart
            if apart > 0.0 and (0 if x2 >= 0.0 else 1) != here:  # the load between them: the second alone
                for j in range(n):
                    s += (terms[here, j] * e[j]).real - (terms[0, j] * np.exp(1j * poles[0, j] * x2)).real
            else:
                for j in range(n):
                    s += (reading[here, j] * e[j]).real
            out[p, k] = s

"""The instruments' low-pass (:mod:`wheelflat.outputs.sensors`): a digital Butterworth filter in second-order sections,
designed from its closed form and applied causally by a compiled cascade.

scipy.signal's ``butter`` and ``sosfilt`` do the same, and the tests check these against them
(tests/closed_form/test_lowpass.py); they are not used here because importing scipy.signal costs about a
second in every process that filters (each worker of a signal study, each ``wheelflat run`` with an
instrument), more than a study's worker spends on a hundred cases.

Design (S. Butterworth, On the theory of filter amplifiers, *Wireless Engineer* 7 (1930) 536-541; the bilinear
transform as in A. V. Oppenheim and R. W. Schafer, *Discrete-Time Signal Processing*, 3rd ed., 2010, sec. 7.2):
the analogue low-pass of order n and cut-off W has its poles evenly on the left half of the circle of radius W,

    s_k = W exp(i pi (2 k + n + 1) / (2 n)),   k = 0 .. n - 1,

and no finite zeros. The bilinear transform ``s = 2 f_s (z - 1) / (z + 1)`` maps each pole to ``z_k = (2 f_s +
s_k) / (2 f_s - s_k)`` and the zeros to ``z = -1``; W is pre-warped, ``W = 2 f_s tan(pi f_c / f_s)``, so that the
digital filter is -3 dB at f_c. Each conjugate pair of poles makes a section ``(1 + z^-1)^2 / (1 - 2 Re z_k z^-1
+ |z_k|^2 z^-2)``, a real pole (odd n) a first-order one, each scaled to a gain of 1 at 0 Hz.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._util.jit import njit


@functools.lru_cache(maxsize=16)
def butterworth_sections(order: int, cutoff_hz: float, rate_hz: float) -> NDArray:
    """The low-pass's second-order sections, rows ``[b0, b1, b2, 1, a1, a2]`` (scipy's ``sos`` layout) for a
    filter of ``order`` with the cut-off ``cutoff_hz`` [Hz] at the sampling rate ``rate_hz`` [Hz] (module
    docstring); read only."""
    k = np.arange(order)
    warped = 2 * rate_hz * np.tan(np.pi * cutoff_hz / rate_hz)
    s = warped * np.exp(1j * np.pi * (2 * k + order + 1) / (2 * order))
    z = (2 * rate_hz + s) / (2 * rate_hz - s)
    rows = []
    for p in z[z.imag > 1e-12 * abs(z)]:  # one of each conjugate pair
        a = np.array([1.0, -2 * p.real, abs(p) ** 2])
        rows.append(np.r_[np.array([1.0, 2.0, 1.0]) * a.sum() / 4.0, a])
    for p in z[np.abs(z.imag) <= 1e-12 * abs(z)]:  # the real pole of an odd order
        a = np.array([1.0, -p.real, 0.0])
        rows.append(np.r_[np.array([1.0, 1.0, 0.0]) * a.sum() / 2.0, a])
    sections = np.array(rows)
    sections.setflags(write=False)
    return sections


def lowpass(signal: ArrayLike, sections: NDArray) -> NDArray:
    """``signal`` (time along its last axis) through the cascade of ``sections`` (:func:`butterworth_sections`),
    causally, from rest: each section's transposed direct form II, as scipy.signal's ``sosfilt``."""
    x = np.asarray(signal, dtype=float)
    out = np.ascontiguousarray(x.reshape(-1, x.shape[-1]) if x.ndim else x.reshape(1, 1)).copy()
    _cascade(np.ascontiguousarray(sections), out)
    return out.reshape(x.shape)


@njit(cache=True)
def _cascade(sections: NDArray, out: NDArray) -> None:
    """Each row of ``out`` through each section in turn, in place."""
    for c in range(out.shape[0]):
        for s in range(sections.shape[0]):
            b0, b1, b2 = sections[s, 0], sections[s, 1], sections[s, 2]
            a1, a2 = sections[s, 4], sections[s, 5]
            z0 = 0.0
            z1 = 0.0
            for i in range(out.shape[1]):
                x = out[c, i]
                y = b0 * x + z0
                z0 = b1 * x - a1 * y + z1
                z1 = b2 * x - a2 * y
                out[c, i] = y

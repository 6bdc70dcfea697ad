"""Random rail roughness: a seeded realisation of a published roughness spectrum (issue 14, item 3).

The spectrum is given as roughness levels in one-third-octave bands of wavelength, L_b in dB re 1 um, as the
acoustic-roughness standards give it; a band's mean-square roughness is ``(1e-6 10^(L_b / 20))^2`` [m^2].
Built in: the limit spectrum of ISO 3095:2013 Fig. 2 for the rail of a reference track (the same numbers are
the "2007 TSI limit" of EN 15610:2009 Annex B.9.2; values as transcribed by the phonometry library,
tests/reference_data/rolling_stock_noise.py), 22 bands from 40 cm to 3.15 mm.

The realisation is a Gaussian random process: on the wavenumber grid of a record of length L, each Fourier
coefficient is complex Gaussian with the variance that spreads the band's mean square evenly over the band
(a one-sided PSD constant within each band), drawn from ``numpy.random.default_rng(seed)``; outside the bands
it is zero. The record is real and periodic over L; its first and last :data:`TAPER` metres are faded in and
out with a raised cosine so that it meets the straight rail at both ends. The point contact sees it raw: no
contact filter is applied (the contact patch, about 1 cm long, would average out the shortest wavelengths).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

#: ISO 3095:2013 Fig. 2 (= EN 15610:2009 Annex B.9.2): band centre wavelength [m] -> limit level [dB re 1 um]
ISO3095_LIMIT: dict[float, float] = dict(zip(
    (0.40, 0.315, 0.25, 0.20, 0.16, 0.125, 0.10, 0.08, 0.063, 0.05, 0.04,
     0.0315, 0.025, 0.02, 0.016, 0.0125, 0.01, 0.008, 0.0063, 0.005, 0.004, 0.00315),
    (17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2,
     -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0),
    strict=True,
))  # fmt: skip
SPECTRA: dict[str, dict[float, float]] = {"iso3095": ISO3095_LIMIT}
#: the record's ends, faded in and out [m]
TAPER = 0.2
#: samples per shortest wavelength of the spectrum (linear interpolation between them keeps 99.6 % of its
#: amplitude: sinc^2 of 1/20)
SAMPLES_PER_WAVELENGTH = 20


def band_edges(centre_wavelength: float) -> tuple[float, float]:
    """The wavenumber edges of a one-third-octave band [rad/m] (base-10 bands, 10^(1/20) either side)."""
    k = 2 * math.pi / centre_wavelength
    return k * 10 ** (-1 / 20), k * 10 ** (1 / 20)


def process(levels: dict[float, float], length: float, seed: int,
            offset_db: float = 0.0) -> tuple[NDArray[np.float64], NDArray[np.float64]]:  # fmt: skip
    """The periodic record of ``length`` [m] from position 0, before its ends are faded: positions [m] (the last
    closing the period) and roughness [m] (positive down, a dip). ``levels`` maps band centre wavelengths [m]
    to levels [dB re 1 um]; ``offset_db`` shifts them all."""
    ds = min(levels) / SAMPLES_PER_WAVELENGTH
    n = int(math.ceil(length / ds))
    n += n % 2
    ds = length / n
    k = 2 * math.pi * np.fft.rfftfreq(n, d=ds)  # [rad/m]
    variance = np.zeros(k.size)
    for wavelength, level in levels.items():
        lo, hi = band_edges(wavelength)
        inside = (k >= lo) & (k < hi)
        count = int(np.count_nonzero(inside))
        if count == 0:
            raise ValueError(f"roughness record of {length:g} m is too short for the {wavelength * 1e3:g} mm band")
        rms = 1e-6 * 10 ** ((level + offset_db) / 20)
        variance[inside] = rms**2 / count  # the band's mean square, shared by its bins
    rng = np.random.default_rng(seed)
    # r = 2 Re sum_j c_j exp(i k_j x): each bin carries the mean square 2 |c_j|^2, whose expectation is its
    # share of the band's (E |c_j|^2 = variance_j / 2 for c_j = (g1 + i g2) sqrt(variance_j / 4))
    coef = (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size)) * np.sqrt(variance / 4)
    r = np.fft.irfft(coef * n, n=n)
    x = np.arange(n + 1, dtype=np.float64) * ds
    return x, np.asarray(np.r_[r, r[0]], dtype=np.float64)  # periodic: the last sample closes the record


def realise(levels: dict[float, float], length: float, seed: int,
            offset_db: float = 0.0) -> tuple[NDArray[np.float64], NDArray[np.float64]]:  # fmt: skip
    """:func:`process` with its first and last :data:`TAPER` metres faded in and out (raised cosine), so that
    the record meets the straight rail at both ends."""
    x, r = process(levels, length, seed, offset_db)
    fade = np.clip(np.minimum(x, length - x) / TAPER, 0.0, 1.0)
    out = r * 0.5 * (1 - np.cos(math.pi * fade))
    out[[0, -1]] = 0.0
    return x, out


def band_levels(x: NDArray[np.float64], r: NDArray[np.float64],
                levels: dict[float, float]) -> dict[float, tuple[float, int]]:  # fmt: skip
    """The one-third-octave band levels [dB re 1 um] of a periodic record (its last sample closing it), and
    the number of Fourier bins in each band."""
    y = r[:-1]
    n, ds = y.size, x[1] - x[0]
    c = np.fft.rfft(y) / n
    power = 2 * np.abs(c) ** 2  # mean square carried by each one-sided bin
    k = 2 * math.pi * np.fft.rfftfreq(n, d=ds)
    out = {}
    for wavelength in levels:
        lo, hi = band_edges(wavelength)
        inside = (k >= lo) & (k < hi)
        out[wavelength] = (10 * math.log10(power[inside].sum() / 1e-12), int(np.count_nonzero(inside)))
    return out

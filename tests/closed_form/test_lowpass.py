"""The instruments' low-pass (wheelflat.outputs.lowpass) against scipy.signal's design and filter, an independent
implementation of the same Butterworth filter (butter, sosfilt), for every order the instruments accept and
cut-offs from 1 % to 45 % of the rate."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import butter, sosfilt, sosfreqz

from wheelflat.outputs.lowpass import butterworth_sections, lowpass


@pytest.mark.parametrize("order", range(1, 11))
@pytest.mark.parametrize("fraction", [0.01, 0.02, 0.1, 0.45])
def test_the_sections_are_scipys_butterworth(order, fraction):
    """The same transfer function (its gain and phase on 512 frequencies, to 1e-9 of the DC gain: the sections
    are paired and scaled otherwise than scipy's, which changes only round-off; an order-10 filter's poles at 1 %
    of the rate lie 6e-3 from the unit circle, where that round-off is largest), and the same output for a
    random signal (to 1e-9 of its largest)."""
    rate = 1e5
    ours = butterworth_sections(order, fraction * rate, rate)
    theirs = butter(order, fraction * rate, btype="low", fs=rate, output="sos")
    assert ours.shape == (-(-order // 2), 6)
    w, h_ours = sosfreqz(ours, worN=512)
    _, h_theirs = sosfreqz(theirs, worN=512)
    assert np.abs(h_ours - h_theirs).max() <= 1e-9
    x = np.random.default_rng(order).normal(size=(2, 4000))
    want = sosfilt(theirs, x, axis=-1)
    assert np.abs(lowpass(x, ours) - want).max() <= 1e-9 * np.abs(want).max()


def test_the_filter_keeps_the_shape_of_what_it_filters():
    sections = butterworth_sections(4, 2e3, 1e5)
    x = np.random.default_rng(0).normal(size=(3, 2, 500))
    out = lowpass(x, sections)
    assert out.shape == x.shape
    np.testing.assert_array_equal(out[1, 0], lowpass(x[1, 0], sections))
    assert not butterworth_sections(4, 2e3, 1e5).flags.writeable

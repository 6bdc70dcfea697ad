"""The recursive kernel of the rail's response under one wheel to another's force (issue 15, item 3).

Truths: the moving-frame receptance at a distance from residues (track.receptance with an offset), which
the fit never sees, and the direct cross weights it stands for.
"""

from __future__ import annotations

import numpy as np
import pytest

from wheelflat import presets
from wheelflat.params.parameters import SolverSettings
from wheelflat.track.continuous import green_function, receptance
from wheelflat.track.cross_kernel import cross_kernel, cross_truth, fit_cross_kernel
from wheelflat.track.kernel import FREQUENCY_TARGET


@pytest.mark.parametrize("speed_kmh, offset", [(60.0, -5.7), (120.0, 2.0)])
def test_cross_kernel_is_the_receptance_at_a_distance(speed_kmh, offset):
    # A two-axle wagon's wheelbase (the trailing wheel read, 5.7 m behind the leading one) and a bogie's
    # (2 m ahead). The fit's transfer function against the residues at that distance: within the point
    # kernel's target, 2e-4 of the largest cross receptance; its compliance is pinned to the moving-load
    # deflection at the offset (rounding); its weights follow the direct cross weights to 1e-3 of their
    # largest over the 0.05 s fitted.
    track, V, s = presets.track("ballasted-concrete"), speed_kmh / 3.6, SolverSettings()
    kern = cross_kernel(track, V, s, offset)
    assert not kern.direct and kern.frequency_error < FREQUENCY_TARGET
    omega, truth, scale = cross_truth(track, V, s.dt, offset)
    assert np.max(np.abs(kern.response(omega) - truth)) / scale == pytest.approx(kern.frequency_error, rel=1e-9)
    assert kern.static_compliance == pytest.approx(receptance(track, V, 0.0, offset=offset).real, rel=1e-9)
    direct = green_function(track, V, s.dt, 0.05, offset=offset).weights
    assert np.max(np.abs(kern.weights(direct.size) - direct)) < 1e-3 * np.max(np.abs(direct))
    # the coupling is there to be found: at 2 m the cross term is a sixth of the point one, at 5.7 m 3 %
    point = np.max(np.abs(receptance(track, V, omega) * np.sinc(omega * s.dt / (2 * np.pi)) ** 2))
    assert scale > 0.02 * point


def test_offset_zero_is_the_point_kernel():
    with pytest.raises(ValueError, match="offset 0 is the point kernel"):
        fit_cross_kernel(presets.track("ballasted-concrete"), 20.0, SolverSettings(), 0.0)

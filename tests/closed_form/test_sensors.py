"""Instruments (sensors, issue 16): the accelerometer's band limit against the Butterworth gain, its sampling,
and its refusals."""

from __future__ import annotations

import numpy as np
import pytest

import wheelflat
from wheelflat import ParameterError
from wheelflat.outputs.sensors import axlebox_acceleration, band_limited


@pytest.mark.parametrize("ratio", [0.1, 0.5, 1.0, 2.0, 4.0])
def test_the_band_limit_is_the_butterworth_gain(ratio):
    """A sine through the accelerometer's filter keeps the amplitude 1 / sqrt(1 + r^(2 n)) (Butterworth 1930),
    within 1e-3 once the filter's start has died out: -3 dB at the cut-off, -48 dB at 4 fc for n = 4. The filter
    is digital (the bilinear transform, its cut-off pre-warped), so r is the warped ratio tan(pi f dt) /
    tan(pi fc dt): 4.02 for 4 fc at dt = 10 us, whose gain is 2 % below the analogue's."""
    dt, fc, n = 1e-5, 1000.0, 4
    f = ratio * fc
    t = np.arange(int(0.2 / dt)) * dt
    out = band_limited(np.sin(2 * np.pi * f * t), dt, fc, n)
    late = t > 0.1  # 100 periods of the cut-off and more: the start has died out
    basis = np.column_stack([np.sin(2 * np.pi * f * t[late]), np.cos(2 * np.pi * f * t[late])])
    amplitude = np.hypot(*np.linalg.lstsq(basis, out[late], rcond=None)[0])
    r = np.tan(np.pi * f * dt) / np.tan(np.pi * fc * dt)
    assert amplitude == pytest.approx(1 / np.sqrt(1 + r ** (2 * n)), rel=1e-3)


def test_the_axlebox_reads_the_wheel_band_limited_and_sampled():
    """The loaded wagon's axlebox at 120 km/h through a 2 kHz, 4th-order filter sampled at 25 kHz (every 4th of
    the solver's 100 kHz): a value every 4 steps, each wheel's; the impact's peak is cut (the wheel's
    acceleration at the impact carries energy well above 2 kHz) but keeps most of it."""
    r = wheelflat.simulate(speed_kmh=120, revolutions=1.0)
    t, a = axlebox_acceleration(r, 2000.0, rate_hz=25_000.0)
    assert a.shape == (1, (r.series["t"].size + 3) // 4) and np.allclose(np.diff(t), 4e-5)
    raw = np.abs(r.series["aw"]).max()
    assert 0.3 * raw < np.abs(a).max() < raw


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"cutoff_hz": 60_000.0}, "not below the Nyquist frequency of the sampled signal, 50000 Hz"),
        ({"cutoff_hz": 2000.0, "rate_hz": 2500.0}, "not below the Nyquist frequency of the sampled signal, 1250"),
        ({"cutoff_hz": 500.0, "rate_hz": 30_000.0}, "is not the solver's 100000 Hz divided by a whole number"),
        ({"cutoff_hz": 500.0, "rate_hz": 2e5}, "at most the solver's, 100000 Hz"),
        ({"cutoff_hz": 500.0, "order": 0}, "a filter order is a whole number from 1 to 10"),
    ],
)
def test_bad_instruments_are_one_line_errors(kwargs, needle):
    with pytest.raises(ParameterError, match=needle):
        band_limited(np.zeros(100), 1e-5, **kwargs)
    lean = wheelflat.simulate(speed_kmh=120, revolutions=0.6, metrics_only=True)
    with pytest.raises(ParameterError, match="needs the run's series"):
        axlebox_acceleration(lean, 500.0)


def test_the_wild_detector_is_calibrated_with_a_slow_load():
    """No flat, 10 km/h: every crib of the detector estimates the static wheel load within 3e-4 (measured 1.5e-4,
    the speed's own effect on the rail's shear). Its calibration is Hetenyi's at rest, 2 / (1 + e^(-beta g)
    cos(beta g)) = 1.2116 for bridges 0.3 m apart: the smeared support between the bridges carries 17.5 % of a
    static load there."""
    from wheelflat.outputs.sensors import wild
    from wheelflat.params.parameters import Flat

    r = wheelflat.simulate(speed_kmh=10, revolutions=2.0, flat=Flat(depth=0.0))
    reading = wild(r, first_crib=-0.6, cribs=4)
    assert reading.calibration == pytest.approx(1.2116, abs=1e-4)
    beta = (r.track.static_foundation_stiffness / (4 * r.track.bending_stiffness)) ** 0.25
    b = beta * 0.3  # the bridges' default spacing
    assert reading.calibration == pytest.approx(2 / (1 + np.exp(-b) * np.cos(b)), rel=1e-9)  # Hetenyi at rest
    assert np.allclose(reading.estimate[0], r.wagon.static_load, rtol=3e-4, atol=0)
    assert reading.cribs == pytest.approx([-0.6, 0.0, 0.6, 1.2])


def test_the_wild_detector_under_reads_a_short_impact_and_why():
    """The default flat's impact at 120 km/h in a crib: the detector estimates 5 % less than the contact force's
    peak (158.2 against 166.9 kN), within 3-8 %. The reason, by the rail's vertical equilibrium between the
    bridges (a balance law, held at the peak to 1e-4 of the force, measured 3e-6): the shear difference is the
    force less the support between the bridges and the rail's inertia there, S(a) - S(b) = Q - int q dx -
    m int w_tt dx; the calibration restores the support's static share only, while the short impact also
    accelerates the rail between the bridges (7 kN, 4 % of the force) and works the pads' damping."""
    from scipy.integrate import simpson

    from wheelflat.outputs import points as TP
    from wheelflat.outputs.sensors import wild

    r = wheelflat.simulate(speed_kmh=120, revolutions=1.0)
    reading = wild(r, first_crib=0.0, cribs=1)
    ratio = reading.estimate[0][0] / reading.contact[0][0]
    assert 0.92 < ratio < 0.97
    xs = np.linspace(-0.15, 0.15, 31)
    h = TP.point_histories(r, xs, ("shear", "pad_force", "acceleration"))
    xw, Q = TP.wheel_tracks(r)[0], r.series["Q"]
    inside = np.abs(xw) <= 0.15
    i = np.flatnonzero(inside)[np.argmax(Q[inside])]
    support = simpson(h["pad_force"][:, i], x=xs)
    inertia = r.track.rail_mass * simpson(h["acceleration"][:, i], x=xs)
    assert h["shear"][0, i] - h["shear"][-1, i] == pytest.approx(Q[i] - support - inertia, abs=1e-4 * Q[i])
    assert 0.02 * Q[i] < inertia < 0.08 * Q[i]


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"cribs": 0}, "a detector's instrumented cribs are a whole number from 1 to 50"),
        ({"gauge_spacing": 0.6}, "within the sleeper spacing, 0.6 m"),
        ({"first_crib": 9.0}, "outside the stretch of track"),
    ],
)
def test_bad_detectors_are_one_line_errors(kwargs, needle):
    from wheelflat.outputs.sensors import wild

    r = wheelflat.simulate(speed_kmh=120, revolutions=1.0)
    with pytest.raises(ParameterError, match=needle):
        wild(r, **({"first_crib": 0.0} | kwargs))

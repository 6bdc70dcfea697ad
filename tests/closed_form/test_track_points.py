"""A fixed point of the track as the wagon passes (track_points, issue 16): its kernels against the residues, its
readings against the moving-frame shape in steady running, against the readings under the wheel, and against
finer and wider grids of distances."""

from __future__ import annotations

import numpy as np
import pytest

import wheelflat
from wheelflat import ParameterError, presets
from wheelflat.outputs import points as TP
from wheelflat.outputs.under_wheels import under_wheels
from wheelflat.params.parameters import Flat
from wheelflat.track import continuous as T
from wheelflat.track.kernel import kernel_settings
from wheelflat.track.response import steady_response

TRACK = presets.track("ballasted-concrete")
V = 120 / 3.6


@pytest.fixture(scope="module")
def run():
    return wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=1.0)


@pytest.mark.parametrize(
    "quantity", ["displacement", "moment", "shear", "pad_force", "sleeper_displacement", "ballast_force"]
)
def test_each_distances_kernel_is_its_receptance_in_time(run, quantity):
    """offset_table (a uniform wavenumber grid summed by FFT over all distances at once) at distances ahead and
    behind against the residues of the same quantity at that distance (an independent method): the static sum
    within 1e-5 of the quantity's static value at the load (measured 1e-11 to 3e-6, the shear's the most: the
    wavenumbers beyond the grid's end, in closed form from where the trapezoid's last weight reaches, carry
    1e-4 of it), the transfer function at 50-700 Hz within 1e-3 (measured 1e-4; the hat interpolation's
    (Omega dt)^2 / 12, as the point kernels). The shear's rows at 0 are its limits from either side: they
    differ by the unit force under the load, as it jumps by the force."""
    settings = kernel_settings(run.settings)
    behind, ahead, w_behind, w_ahead = TP.offset_table(TRACK, V, settings, quantity)
    assert behind[-1] == ahead[0] == 0.0 and ahead[-1] == pytest.approx(TP.REACH)
    scale = abs(T.moving_frame_response(TRACK, V, 0.0, 1e-3 if quantity == "shear" else 0.0, quantity).real)
    t = np.arange(w_ahead.shape[1]) * settings.dt
    for d in (-2.0, -0.3, 0.3, 1.0, 5.0):
        grid, weights = (behind, w_behind) if d < 0 else (ahead, w_ahead)
        row = weights[int(np.argmin(np.abs(grid - d)))]
        for f in (0.0, 50.0, 300.0, 700.0):
            om = 2 * np.pi * f
            want = T.moving_frame_response(TRACK, V, om, d, quantity)
            assert abs(np.sum(row * np.exp(-1j * om * t)) - want) < (1e-5 if f == 0 else 1e-3) * scale, (d, f)
    jump = w_behind[-1].sum() - w_ahead[0].sum()
    assert jump == pytest.approx(1.0 if quantity == "shear" else 0.0, abs=1e-6)


def test_a_fixed_point_in_steady_running_reads_the_moving_frame_shape():
    """No flat: the wheel rides at its static load, the dynamic force stays 0 (to round-off), and a fixed point's
    displacement is the moving-frame shape read at x0 - x_wheel(t) (issue 16). Its peak comes when the wheel has
    passed the point by the lag of the deflection behind the load, 8.6 mm at 120 km/h (the moving-frame closed
    form, test_track_response), within the distance the wheel runs in a step."""
    r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=1.0, flat=Flat(depth=0.0))
    assert np.abs(r.series["dQ"]).max() < 1e-6 * r.wagon.static_load
    x0 = np.array([-1.0, 0.0, 0.5])
    h = TP.point_histories(r, x0, ("displacement",))["displacement"]
    xw = TP.wheel_tracks(r)[0]
    shape = steady_response(TRACK, r.speed, x0[:, None] - xw[None, :], "displacement", r.wagon.static_load)
    assert np.abs(h - shape).max() < 1e-9 * shape.max()
    offsets = np.linspace(-0.05, 0.05, 100001)
    lag = -offsets[np.argmax(steady_response(TRACK, r.speed, offsets, "displacement"))]
    assert lag == pytest.approx(8.6e-3, abs=0.1e-3)
    for p in range(x0.size):
        assert xw[np.argmax(h[p])] - x0[p] == pytest.approx(lag, abs=r.speed * r.settings.dt)
    # the rail's velocity there is the shape's slope times -V (w(x0, t) = W(x0 - x_wheel(t))): the slope by
    # central differences of the closed form 1 mm apart, the velocity by the history's in time, a 0.33 mm run
    # of the wheel (both second order: measured 2e-7 of the peak, 29 mm/s, 7e-8 with the slope's differences
    # halved); tolerance 2e-6; the window's ends, one-sided, left out
    v = TP.rail_velocity(h, r.settings.dt)[:, 1:-1]
    d = 0.5e-3
    xi = x0[:, None] - xw[None, 1:-1]
    slope = (steady_response(TRACK, r.speed, xi + d, "displacement", r.wagon.static_load)
             - steady_response(TRACK, r.speed, xi - d, "displacement", r.wagon.static_load)) / (2 * d)  # fmt: skip
    want = -r.speed * slope
    assert np.abs(v - want).max() < 2e-6 * np.abs(want).max()


def test_a_fixed_point_in_steady_running_reads_the_sleepers_moving_frame_shape():
    """No flat: a fixed point's sleeper displacement and ballast force (run --at --sleepers) are their
    moving-frame shapes read at x0 - x_wheel(t), as the rail's displacement is (the test above; the same 1e-9).
    Static check of the shapes themselves: at rest the sleeper sits on the ballast alone, so the ballast's force
    is kb times the sleeper's displacement, and the sleeper moves by the pad's share kp / (kp + kb) of the rail
    (Eq. 6 at Omega = 0), to 1e-12."""
    r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=1.0, flat=Flat(depth=0.0))
    x0 = np.array([-1.0, 0.0, 0.5])
    h = TP.point_histories(r, x0, TP.SLEEPER_QUANTITIES)
    xw = TP.wheel_tracks(r)[0]
    for q in TP.SLEEPER_QUANTITIES:
        shape = steady_response(TRACK, r.speed, x0[:, None] - xw[None, :], q, r.wagon.static_load)
        assert np.abs(h[q] - shape).max() < 1e-9 * shape.max(), q
    d = np.array([-1.0, 0.0, 0.7])
    ws = steady_response(TRACK, 0.0, d, "sleeper_displacement")
    w = steady_response(TRACK, 0.0, d, "displacement")
    kp, kb = TRACK.pad_stiffness, TRACK.ballast_stiffness
    assert np.allclose(ws, kp / (kp + kb) * w, rtol=1e-12, atol=0)
    assert np.allclose(steady_response(TRACK, 0.0, d, "ballast_force"), kb * ws, rtol=1e-12, atol=0)


def test_a_point_the_wheel_is_over_reads_what_the_wheel_does(run):
    """At the step the wheel is over a point, the point's reading is the reading under the wheel
    (track_response.under_wheels: the Gauss-quadrature kernels of the pair, another quadrature than the
    points' FFT grid): displacement, moment and pad force within 1e-6 of their peaks (measured 2e-8), at the
    impact (x = 0) and away from it."""
    xw = TP.wheel_tracks(run)[0]
    for q in ("displacement", "moment", "pad_force"):
        under = under_wheels(run, q)[0]
        for i in (int(np.argmin(np.abs(xw))), int(np.argmin(np.abs(xw - 0.7)))):
            got = TP.point_histories(run, [xw[i]], (q,))[q][0, i]
            assert got == pytest.approx(under[i], abs=1e-6 * np.abs(under).max()), q


def test_the_grid_of_distances_is_fine_and_wide_enough(monkeypatch):
    """The points' dynamic readings (the total less the static loads' shape) against a grid of distances twice as
    fine (within 1e-3 of the dynamic peak: linear interpolation, measured 6e-4 for the pad force) and against one
    kept to 10 m instead of REACH (within 1e-4: measured 5e-5). Two revolutions, so that the second impact comes
    3.2 m from the first, where its bending waves still carry 10 % of the dynamic peak (why REACH is not 3 m)."""
    r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=2.0)
    x0 = np.array([-1.5, 0.0, 3.0, 4.5])
    xw = TP.wheel_tracks(r)[0]

    def dynamic(q):
        TP.offset_table.cache_clear()
        TP.split_table.cache_clear()
        total = TP.point_histories(r, x0, (q,))[q]
        xi = x0[:, None] - xw[None, :]
        return total - steady_response(TRACK, r.speed, np.where(xi == 0, 1e-12, xi), q, r.wagon.static_load)

    q = "pad_force"
    base = dynamic(q)
    peak = np.abs(base).max()
    monkeypatch.setattr(TP, "SPACING", TP.SPACING / 2)
    assert np.abs(dynamic(q) - base).max() < 1e-3 * peak
    monkeypatch.setattr(TP, "SPACING", TP.SPACING * 2)
    monkeypatch.setattr(TP, "REACH", 10.0)
    assert np.abs(dynamic(q) - base).max() < 1e-4 * peak
    TP.offset_table.cache_clear()
    TP.split_table.cache_clear()


def test_a_point_sees_both_wheels_of_the_two_axle_wagon():
    """The empty two-axle wagon, the flat on wheel 1: the wheels run a wheelbase apart, and at the step a wheel is
    over a point, the point reads what is under that wheel (under_wheels, with the other wheel's force through
    the pair's kernel at the wheelbase), within 1e-6 of the peak, for a point each wheel passes after the
    impact."""
    r = wheelflat.simulate(wagon="esx-empty-two-axle", speed_kmh=60, revolutions=2.0)
    xw = TP.wheel_tracks(r)
    assert xw[0, 0] - xw[1, 0] == pytest.approx(r.wagon.wheelbase)
    under = under_wheels(r, "displacement")
    for b in range(2):
        i = int(0.8 * xw.shape[1])
        got = TP.point_histories(r, [xw[b, i]], ("displacement",))["displacement"][0, i]
        assert got == pytest.approx(under[b, i], abs=1e-6 * under.max()), b


def test_points_outside_the_window_are_refused(run):
    with pytest.raises(ParameterError, match=r"--at = 9 m is outside the stretch of track .* -1.571 to 1.571 m"):
        TP.point_histories(run, [0.0, 9.0])
    lean = wheelflat.simulate(speed_kmh=120, revolutions=0.6, metrics_only=True)
    with pytest.raises(ParameterError, match="needs? the run's contact forces"):
        TP.point_histories(lean, [0.0])


def test_the_rail_accelerometer_reads_the_second_rate_of_the_displacement(run):
    """A point's rail acceleration (its own kernels, each wavenumber carrying the impulse's direct part) against
    the second difference in time of the same point's displacement reading (the displacement's kernels): through
    a 1 kHz low-pass, within 5e-3 of the peak (measured 2e-3; the displacement's interpolation between the grid's
    distances leaves kinks that the difference turns into spikes, which the filter removes), at the impact
    (about 1200 m/s^2 at x = 0) and away from it. Without a flat the static loads' part alone: V^2 w'' of the
    moving-frame shape, -V^2 M / EI (1e-12)."""
    from wheelflat.outputs.sensors import band_limited

    x0 = [0.0, 0.3, 1.0]
    h = TP.point_histories(run, x0, ("displacement", "acceleration"))
    dt = run.settings.dt
    w, a = h["displacement"], h["acceleration"]
    second = np.zeros_like(w)
    second[:, 1:-1] = (w[:, 2:] - 2 * w[:, 1:-1] + w[:, :-2]) / dt**2
    fa, fw = band_limited(a, dt, 1000.0)[:, 100:-100], band_limited(second, dt, 1000.0)[:, 100:-100]
    assert np.all(np.abs(fa - fw).max(axis=1) < 5e-3 * np.abs(fa).max(axis=1))
    assert 1000.0 < np.abs(a[0]).max() < 1500.0
    d = np.array([-1.0, 0.3, 2.0])
    M = T.moving_frame_response(TRACK, V, 0.0, d, "moment").real
    assert np.allclose(T.moving_frame_response(TRACK, V, 0.0, d, "acceleration").real,
                       -(V**2) * M / TRACK.bending_stiffness, rtol=1e-12, atol=0)  # fmt: skip


def test_a_snapshot_along_the_track_is_the_points_readings_at_that_step(run):
    # track_points.snapshot (one step, every distance's dynamic response by a dot product) against
    # point_histories (every step, by FFT convolutions) at the impact's step: the same numbers to round-off
    x = np.linspace(-1.5, 1.5, 7)
    i = int(np.argmax(run.series["Q"]))
    s, h = TP.snapshot(run, i, x), TP.point_histories(run, x)
    for q in TP.POINT_QUANTITIES:
        assert np.abs(s[q] - h[q][:, i]).max() < 1e-12 * np.abs(h[q]).max(), q
    with pytest.raises(ParameterError, match="step = -1: a step of the run"):
        TP.snapshot(run, -1, x)

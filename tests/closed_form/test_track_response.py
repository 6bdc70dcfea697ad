"""The track's response at a distance from a load riding along it (issue 16, first part: constant loads), against
truths that are not the residues it is computed by: Hetényi's closed forms at rest, the moving-frame ODE solved
in real space at speed, and vertical equilibrium."""

from __future__ import annotations

import numpy as np
import pytest

from wheelflat import ParameterError, presets
from wheelflat.track.response import static_loads_response, steady_response

TRACK = presets.track("ballasted-concrete")
P = 100e3  # a wheel's static load [N]


def _winkler(track):
    """Hetényi's beam: the pad and the ballast in series are the foundation modulus k [N/m^2], and beta [1/m]."""
    k = track.pad_stiffness * track.ballast_stiffness / (track.pad_stiffness + track.ballast_stiffness)
    return k, (k / (4 * track.bending_stiffness)) ** 0.25


def test_at_rest_it_is_hetenyis_beam_on_an_elastic_foundation():
    """Hetényi (1946) Ch. II, a point load P on an infinite beam: w = P beta / (2k) A(beta x),
    M = P / (4 beta) C(beta x), Q = -sign(x) P / 2 D(beta x), with A = e^-u (cos u + sin u),
    C = e^-u (cos u - sin u), D = e^-u cos u, u = beta |x|; the foundation's pressure is k w, and at rest the
    pad carries what the ballast does. To 1e-10 of each quantity's largest value: the residues' round-off
    (the eigenvalues of a 4 x 4 companion matrix) is ~1e-14."""
    k, beta = _winkler(TRACK)
    x = np.array([-2.5, -1.0, -0.3, 0.0, 0.05, 0.3, 1.0, 2.5, 5.0])
    u = beta * np.abs(x)
    want = {
        "displacement": P * beta / (2 * k) * np.exp(-u) * (np.cos(u) + np.sin(u)),
        "moment": P / (4 * beta) * np.exp(-u) * (np.cos(u) - np.sin(u)),
        "ballast_force": P * beta / 2 * np.exp(-u) * (np.cos(u) + np.sin(u)),
        "pad_force": P * beta / 2 * np.exp(-u) * (np.cos(u) + np.sin(u)),
    }
    for quantity, w in want.items():
        got = steady_response(TRACK, 0.0, x, quantity, P)
        np.testing.assert_allclose(got, w, rtol=0, atol=1e-10 * np.abs(w).max(), err_msg=quantity)
    xs = x[x != 0]
    us = beta * np.abs(xs)
    shear = -np.sign(xs) * P / 2 * np.exp(-us) * np.cos(us)
    np.testing.assert_allclose(steady_response(TRACK, 0.0, xs, "shear", P), shear, rtol=0, atol=1e-10 * P)
    # the sleeper sits on the ballast, under the pad: it moves by kp / (kp + kb) of the rail
    ratio = TRACK.pad_stiffness / (TRACK.pad_stiffness + TRACK.ballast_stiffness)
    np.testing.assert_allclose(steady_response(TRACK, 0.0, x, "sleeper_displacement", P), ratio * want["displacement"],
                               rtol=0, atol=1e-10 * want["displacement"].max())  # fmt: skip


def _moving_frame_ode(track, speed, s, load):
    """The steady state in the frame s = x - V t riding with the load, solved in real space (Frýba 1999, Ch. 8):
    the rail and sleeper equations with d/dt = -V d/ds are y' = A y for y = (W, W', W'', W''', Ws, Ws');
    on each side of the load the solution is the modes that decay away from it, joined at s = 0 by the jump
    EI [W'''] = P. No wavenumber integral, no residues."""
    EI, m, ms = track.bending_stiffness, track.rail_mass, track.sleeper_mass
    kp, cp, kb, cb, V = track.pad_stiffness, track.pad_damping, track.ballast_stiffness, track.ballast_damping, speed
    A = np.zeros((6, 6))
    A[0, 1] = A[1, 2] = A[2, 3] = A[4, 5] = 1.0
    # EI W'''' = -m V^2 W'' + cp V (W' - Ws') - kp (W - Ws)
    A[3, [0, 1, 2, 4, 5]] = np.array([-kp, cp * V, -m * V**2, kp, -cp * V]) / EI
    # ms V^2 Ws'' = cb V Ws' - kb Ws + cp V (Ws' - W') - kp (Ws - W)
    A[5, [0, 1, 4, 5]] = np.array([kp, -cp * V, -kb - kp, cb * V + cp * V]) / (ms * V**2)
    lam, vec = np.linalg.eig(A)
    ahead, behind = lam.real < 0, lam.real > 0
    assert ahead.sum() + behind.sum() == 6  # two decay ahead, four behind: the sleeper's own modes trail
    jump = np.zeros(6)
    jump[3] = load / EI
    coef = np.linalg.solve(np.hstack([vec[:, ahead], -vec[:, behind]]), jump)
    a, b = coef[: ahead.sum()], coef[ahead.sum() :]
    y = np.array([
        (vec[:, ahead] @ (a * np.exp(lam[ahead] * si))) if si > 0 else (vec[:, behind] @ (b * np.exp(lam[behind] * si)))
        for si in s
    ]).real  # fmt: skip
    W, W1, W2, W3, Ws, Ws1 = y.T
    return {
        "displacement": W,
        "moment": -EI * W2,
        "shear": -EI * W3,
        "sleeper_displacement": Ws,
        "pad_force": kp * (W - Ws) - cp * V * (W1 - Ws1),
        "ballast_force": kb * Ws - cb * V * Ws1,
    }


@pytest.mark.parametrize("speed_kmh", [60.0, 120.0, 300.0])
def test_at_speed_it_is_the_moving_frame_ode_and_the_deflection_lags(speed_kmh):
    """The residues against the real-space solution of the same equations (above), every quantity, ahead of and
    behind the load, to 1e-8 of its largest value (both are exact; 1e-8 leaves room for the ODE's eigenvectors,
    whose matrix spans 1e-2 .. 1e9). With the track's damping the deflection's peak lies behind the load, and
    further behind at a higher speed (Frýba 1999, Ch. 8: the lag of a damped foundation)."""
    V = speed_kmh / 3.6
    s = np.array([-4.0, -1.5, -0.6, -0.2, -0.01, 0.01, 0.2, 0.6, 1.5, 4.0])
    want = _moving_frame_ode(TRACK, V, s, P)
    for quantity, w in want.items():
        got = steady_response(TRACK, V, s, quantity, P)
        np.testing.assert_allclose(got, w, rtol=0, atol=1e-8 * np.abs(w).max(), err_msg=quantity)
    grid = np.linspace(-0.3, 0.3, 601)
    peak = grid[np.argmax(steady_response(TRACK, V, grid, "displacement", P))]
    slow = grid[np.argmax(steady_response(TRACK, V / 2, grid, "displacement", P))]
    assert peak < slow < 0.0


@pytest.mark.parametrize("speed_kmh", [0.0, 120.0])
def test_the_foundation_carries_the_whole_load(speed_kmh):
    """Vertical equilibrium: in the steady state the rail's and sleeper's inertia and damping integrate to zero
    along the track, so the pad forces and the ballast forces each add up to the load. Trapezoid over +-30 m at
    2 mm (the response decays as exp(-beta |x|), beta ~ 1.2 /m): to 1e-6 of the load."""
    x = np.linspace(-30.0, 30.0, 30001)
    for quantity in ("pad_force", "ballast_force"):
        total = np.trapezoid(steady_response(TRACK, speed_kmh / 3.6, x, quantity, P), x)
        assert total == pytest.approx(P, rel=1e-6), quantity


def test_loads_riding_together_add():
    """Two wheels' static loads 5.40 m apart (the two-axle presets' wheelbase): the response at any point is the
    sum of each load's alone (linearity), and far from both loads it vanishes."""
    at = np.array([-3.0, 0.0, 1.2, 2.7, 5.4, 9.0])
    both = static_loads_response(TRACK, 20.0, [P, 0.8 * P], [0.0, -5.4], at, "moment")
    one = steady_response(TRACK, 20.0, at, "moment", P) + steady_response(TRACK, 20.0, at + 5.4, "moment", 0.8 * P)
    np.testing.assert_allclose(both, one, rtol=1e-12, atol=0)
    far = static_loads_response(TRACK, 20.0, [P, P], [0.0, -5.4], [40.0], "displacement")
    assert abs(far[0]) < 1e-12 * steady_response(TRACK, 20.0, [0.0], "displacement", P)[0]


@pytest.mark.parametrize(
    ("call", "needle"),
    [
        (lambda: steady_response(TRACK, 10.0, [0.0], "shear"), "shear force jumps by the load"),
        (lambda: steady_response(TRACK, 10.0, [1.0], "stress"), "track quantity 'stress' is not one of"),
        (lambda: steady_response(TRACK, -1.0, [1.0], "moment"), "speed = -1.0 m/s"),
        (lambda: static_loads_response(TRACK, 1.0, [P], [0.0, 1.0], [1.0], "moment"), "1 loads at 2 positions"),
    ],
)
def test_bad_requests_are_one_line_errors(call, needle):
    with pytest.raises(ParameterError, match=needle):
        call()


@pytest.mark.parametrize("speed_kmh", [0.0, 120.0])
def test_the_moment_kernel_is_the_moment_receptance_in_time(speed_kmh):
    """The rail's bending moment under a moving load in the time domain (track.green_function, quantity
    "moment": each wavenumber's ramp response weighted by EI k^2, and 1/(pi k_max) for the wavenumbers beyond
    k_max) against the residues of the same quantity in the frequency domain. Its weights add up to the steady
    moment under a constant load, to 1e-6 (measured 5e-9; without the part beyond k_max it would be 0.5 % off);
    their Fourier transform is the moment receptance within the hat interpolation's (Omega dt)^2 / 12 = 1.6e-4
    at 700 Hz, as the displacement's is (test_track.py)."""
    from wheelflat.track import continuous as T

    V = speed_kmh / 3.6
    G = T.green_function(TRACK, V, 1e-5, quantity="moment")
    assert G.quantity == "moment" and G.quasi_static == pytest.approx(1 / (np.pi * 300.0))
    steady = T.moving_frame_response(TRACK, V, 0.0, 0.0, "moment").real
    assert G.static_compliance == pytest.approx(steady, rel=1e-6)
    t = np.arange(G.weights.size) * G.dt
    for f in (10.0, 50.0, 100.0, 300.0, 700.0):
        om = 2 * np.pi * f
        ft = np.sum(G.weights * np.exp(-1j * om * t))
        assert abs(ft / T.moving_frame_response(TRACK, V, om, 0.0, "moment") - 1) < 3e-4
    with pytest.raises(ParameterError, match="the rail's shear force jumps by the load under it"):
        T.green_function(TRACK, V, 1e-5, memory=0.001, quantity="shear")
    with pytest.raises(ParameterError, match="'stress' has no time-domain kernel"):
        T.green_function(TRACK, V, 1e-5, memory=0.001, quantity="stress")


@pytest.mark.parametrize(
    "quantity, offset",
    [("displacement", 0.3), ("moment", 0.3), ("moment", -1.0), ("shear", 0.3), ("shear", -1.0),
     ("sleeper_displacement", 0.0), ("pad_force", 0.0), ("pad_force", -1.0), ("ballast_force", 0.3),
     ("acceleration", 0.3), ("acceleration", -1.0)],
)  # fmt: skip
def test_every_kernel_is_its_receptance_in_time(quantity, offset):
    """Each quantity's time-domain kernel, under the load and riding at a distance from it, against the residues
    of the same quantity (track.moving_frame_response, an independent method: no time stepping), at 120 km/h.
    Their static sum to 1e-6 of the quantity's static value at the load (measured 1e-10 to 2e-7; the moment's
    and the shear's wavenumbers beyond the quadrature's end add 1.5e-4 and 9e-3 at 0.3 m, and are included in
    closed form); their transfer function at 50-700 Hz within 1e-3 of it, the hat functions' (Omega dt)^2 / 12
    (measured 6e-4 at 700 Hz for the pad, whose damping carries more of the high frequencies). A sleeper-side
    kernel integrates the material rates (at a point of the rail): without them its static sum was 1-3 % off.
    The rail's acceleration, whose value at 700 Hz is 500 times its static one, is held to 3e-3 of that
    (measured 1.6e-3 at this dt of 20 us: its high frequencies weigh more in it, and the hat's error grows as
    (Omega dt)^2), at a distance from the load: under it the acceleration answers the force directly (1/m per
    wavenumber, a response that does not fall with the frequency), whose aliases in the sampled kernel make it
    7e-3 off at 700 Hz (2e-3 at 10 us)."""
    from wheelflat.track import continuous as T

    V, dt = 120 / 3.6, 2e-5
    G = T.green_function(TRACK, V, dt, memory=0.1, offset=offset, quantity=quantity)
    at_load = 1e-3 if quantity == "shear" else 0.0
    scale = max(abs(T.moving_frame_response(TRACK, V, 2 * np.pi * f, at_load, quantity)) for f in (0.0, 700.0))
    steady = T.moving_frame_response(TRACK, V, 0.0, offset, quantity).real
    assert abs(G.static_compliance - steady) < 1e-6 * scale
    t = np.arange(G.weights.size) * dt
    for f in (50.0, 300.0, 700.0):
        om = 2 * np.pi * f
        ft = np.sum(G.weights * np.exp(-1j * om * t))
        tolerance = 3e-3 if quantity == "acceleration" else 1e-3
        assert abs(ft - T.moving_frame_response(TRACK, V, om, offset, quantity)) < tolerance * scale, f


def test_the_moment_under_the_wheel_is_its_static_part_plus_the_convolved_dynamic_force():
    """rail_moment_under_wheels on a run (the loaded quarter wagon, the default flat, 120 km/h): before any
    dynamic force it is the static load's steady moment (20.7 kN m for the preset track, P / (4 beta) at rest
    plus 0.16 % from the speed); at any step it is that plus the direct convolution of the dynamic force with
    the moment kernel (the FFT convolution's round-off, 1e-9 of the peak); a metrics-only run is refused."""
    import wheelflat
    from wheelflat.outputs.under_wheels import rail_moment_under_wheels
    from wheelflat.track.continuous import track_green_function

    r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=0.6)
    M = rail_moment_under_wheels(r)
    static = steady_response(TRACK, r.speed, [0.0], "moment", r.wagon.static_load)[0]
    assert M.shape == (1, r.series["t"].size) and M[0, 0] == pytest.approx(static, rel=1e-12)
    c = track_green_function(TRACK, r.speed, r.settings, 0.0, "moment").weights
    dQ = r.series["dQ"]
    for i in (10, 5000, int(np.argmax(dQ)), dQ.size - 1):
        m = min(i + 1, c.size)
        direct = static + np.dot(c[:m], dQ[i::-1][:m])
        assert M[0, i] == pytest.approx(direct, abs=1e-9 * M.max())
    assert M.max() > 1.2 * static  # the impact bends the rail
    with pytest.raises(ParameterError, match="needs the run's contact forces"):
        rail_moment_under_wheels(wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=0.6,
                                                    metrics_only=True))  # fmt: skip


def test_the_rail_seat_load_under_the_wheel_is_the_pad_force_times_the_spacing():
    """rail_seat_load_under_wheels (loaded quarter wagon, default flat, 120 km/h): the pad's force per unit length
    under the wheel times the sleeper spacing. Before any dynamic force it is the static load's steady pad force
    times a: 36.18 kN of the 100 kN wheel for a = 0.6 m, 0.2 % below Hetenyi's P beta a / 2 = 36.24 kN at rest
    (pad and ballast in series carry the same force); it scales with a alone, and its dynamic part is the pad
    kernel's convolution (1e-9 of the peak)."""
    import wheelflat
    from wheelflat.outputs.under_wheels import rail_seat_load_under_wheels
    from wheelflat.track.continuous import track_green_function

    r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=0.6)
    S = rail_seat_load_under_wheels(r)
    static = 0.6 * steady_response(TRACK, r.speed, [0.0], "pad_force", r.wagon.static_load)[0]
    beta = (TRACK.static_foundation_stiffness / (4 * TRACK.bending_stiffness)) ** 0.25
    assert S[0, 0] == pytest.approx(static, rel=1e-12)
    assert static == pytest.approx(r.wagon.static_load * beta * 0.6 / 2, rel=3e-3)  # the speed's 0.2 %
    c = track_green_function(TRACK, r.speed, r.settings, 0.0, "pad_force").weights
    dQ = r.series["dQ"]
    i = int(np.argmax(dQ))
    m = min(i + 1, c.size)
    assert S[0, i] == pytest.approx(static + 0.6 * np.dot(c[:m], dQ[i::-1][:m]), abs=1e-9 * S.max())
    wider = wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=0.6,
                               track=TRACK.replace(sleeper_spacing=0.65))  # fmt: skip
    assert np.allclose(rail_seat_load_under_wheels(wider), S * 0.65 / 0.6, rtol=1e-12, atol=0)

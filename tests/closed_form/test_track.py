"""Track receptance and Green's function against closed forms, limiting cases and each other."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import find_peaks

from wheelflat.track import continuous as T


def winkler_moving_load(EI: float, kf: float, m: float, V: float) -> float:
    """Deflection under a unit constant load moving at V on an undamped beam on a Winkler foundation.

    (1/2 pi) int dk / (EI k^4 - m V^2 k^2 + kf) = 1 / (2 sqrt(kf) sqrt(2 sqrt(EI kf) - m V^2)) [m/N];
    at V = 0 this is beta / (2 kf), beta = (kf / 4 EI)^(1/4) (Hetenyi, Beams on Elastic Foundation, 1946).
    """
    return 1.0 / (2.0 * np.sqrt(kf) * np.sqrt(2.0 * np.sqrt(EI * kf) - m * V**2))


def test_static_point_receptance_equals_winkler_closed_form(track):
    # V = 0, omega = 0: pad and ballast act in series, kf = kp kb / (kp + kb); the residue sum is exact,
    # so only rounding (a few 1e-15) separates them.
    kf = track.static_foundation_stiffness
    beta = (kf / (4 * track.bending_stiffness)) ** 0.25
    alpha = T.receptance(track, 0.0, 0.0)
    assert alpha.real == pytest.approx(beta / (2 * kf), rel=1e-12)
    assert abs(alpha.imag) < 1e-12 * alpha.real


@pytest.mark.parametrize("rail", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("speed", [0.0, 30.0])
def test_receptance_by_residues_equals_the_wavenumber_integral(track, speed, rail):
    # alpha(Omega) = (1/2 pi) int dk / D(k, Omega - k V) (Eq. 16) by adaptive quadrature on the real k axis,
    # against the residue sum of every frequency at once (one companion matrix per frequency), for the paper's
    # rail and the Timoshenko one (whose polynomial's numerator carries its shear). quad's own error estimate is
    # below 1e-10 of the value here; 1e-8 leaves margin.
    from scipy.integrate import quad

    from wheelflat.params.presets import with_rail_beam

    track = with_rail_beam(track, rail)
    omega = 2 * np.pi * np.array([0.0, 7.0, 80.0, 450.0, 1500.0, 3000.0])
    alpha = T.receptance(track, speed, omega)
    for om, a in zip(omega, alpha, strict=True):
        kk = np.linspace(-80.0, 80.0, 41)  # breakpoints where 1/D has its structure (beta ~ 1.4 rad/m)

        def part(k: float, f=np.real, om=om) -> float:
            return float(f(1.0 / T.dynamic_stiffness(track, k, om - k * speed)))

        total = 0.0j
        for f, unit in ((np.real, 1.0), (np.imag, 1j)):
            pieces = zip(kk[:-1], kk[1:], strict=True)
            inner = sum(quad(part, lo, hi, args=(f,), epsabs=0, epsrel=1e-12, limit=400)[0] for lo, hi in pieces)
            tails = quad(part, -np.inf, kk[0], args=(f,), epsabs=0, epsrel=1e-12)[0]
            tails += quad(part, kk[-1], np.inf, args=(f,), epsabs=0, epsrel=1e-12)[0]
            total += unit * (inner + tails)
        assert abs(total / (2 * np.pi) - a) < 1e-8 * abs(a), om / (2 * np.pi)


def test_moving_load_on_undamped_winkler_beam(track):
    # A (nearly) massless, undamped sleeper layer makes the track a Winkler beam. The sleeper mass
    # left (1 kg/m) stiffens the ballast layer by ms (kV)^2 / kb ~ 6e-4 at V = 200 m/s, hence rel=2e-3;
    # the speed effect itself is ~3.4 %, so the test sees it.
    t = track.replace(sleeper_mass=1.0, pad_damping=0.0, ballast_damping=0.0)
    EI, kf, m = t.bending_stiffness, t.static_foundation_stiffness, t.rail_mass
    for V in (0.0, 100.0, 200.0):
        assert T.receptance(t, V, 0.0).real == pytest.approx(winkler_moving_load(EI, kf, m, V), rel=2e-3)
    assert winkler_moving_load(EI, kf, m, 200.0) / winkler_moving_load(EI, kf, m, 0.0) > 1.03


def test_critical_speed_of_winkler_limit(track):
    # Closed form v_cr = (4 EI kf / m^2)^(1/4); the 1 kg/m sleeper layer left shifts it by ~0.3 %.
    t = track.replace(sleeper_mass=1.0)
    v_cr = (4 * t.bending_stiffness * t.static_foundation_stiffness / t.rail_mass**2) ** 0.25
    assert T.critical_speed(t) == pytest.approx(v_cr, rel=5e-3)


def test_critical_speed_of_ballasted_track_is_far_above_train_speeds(track):
    # Upper-branch minimum, bounded by the rail-on-pad value (4 EI kp / m^2)^(1/4) = 960 m/s from below
    # only through the pad/sleeper coupling; freight speeds (< 40 m/s) are far below.
    v = T.critical_speed(track)
    assert 500.0 < v < 1.1 * (4 * track.bending_stiffness * track.pad_stiffness / track.rail_mass**2) ** 0.25


@pytest.mark.parametrize("speed", [0.0, 120 / 3.6])
def test_green_function_integrates_to_static_receptance(track, speed):
    # The step response after the memory (0.1 s, where g has decayed below 1e-7 of its peak) is the
    # static moving-load receptance, computed independently by residues. Quadrature and truncation
    # errors measured below 1e-8; 1e-6 leaves margin.
    G = T.green_function(track, speed, 1e-5)
    assert G.static_compliance == pytest.approx(T.receptance(track, speed, 0.0).real, rel=1e-6)


@pytest.mark.parametrize("speed", [0.0, 120 / 3.6])
def test_causal_impulse_response_reproduces_receptance(track, speed):
    # Fourier transform of the causal discrete response vs the frequency-domain residues, 10-700 Hz
    # (the model's range). The hat interpolation errs by ~(Omega dt)^2 / 12 = 1.6e-4 at 700 Hz.
    G = T.green_function(track, speed, 1e-5)
    t = np.arange(G.weights.size) * G.dt
    for f in (10.0, 50.0, 100.0, 300.0, 700.0):
        om = 2 * np.pi * f
        ft = np.sum(G.weights * np.exp(-1j * om * t))
        assert abs(ft / T.receptance(track, speed, om) - 1) < 3e-4


def test_response_starts_from_rest(track):
    g, S, R = T.response_histories(track, 33.3, 1e-5, 10)
    assert g[0] == 0.0 and S[0] == 0.0 and R[0] == 0.0
    assert np.all(S[1:] > 0)


def test_short_time_response_is_the_free_beam_sqrt_t(track):
    # For t << m / cp (0.44 ms) the rail does not feel its support: a free Euler-Bernoulli beam has
    # g(t) = sqrt(t / (2 pi a)) / m, a = sqrt(EI / m), so S(t) = (2/3) t^(3/2) / (m sqrt(2 pi a)).
    # The pad damping lowers it by ~0.3 t cp / m: 7e-4 at t = 1 us, vanishing as t -> 0.
    EI, m = track.bending_stiffness, track.rail_mass
    a = np.sqrt(EI / m)
    k_max = 3000.0
    g, S, R = T.response_histories(track, 0.0, 1e-6, 4, n_nodes=2000, k_max=k_max)
    S = S + 1.0 / (3 * np.pi * EI * k_max**3)
    t = np.arange(5) * 1e-6
    ratio = S[1:] / ((2 / 3) * t[1:] ** 1.5 / (m * np.sqrt(2 * np.pi * a)))
    assert np.all(np.abs(ratio - 1) < 3e-3)
    # the deviation is linear in t and extrapolates to zero at t = 0
    slope, intercept = np.polyfit(t[1:], ratio - 1, 1)
    assert abs(intercept) < 2e-4 and slope < 0


def test_passive_track_dissipates(track):
    # e^{i Omega t} convention: a passive, damped structure has Im(alpha) < 0 for Omega > 0.
    f = np.linspace(1.0, 1000.0, 400)
    assert np.all(T.receptance(track, 0.0, 2 * np.pi * f).imag < 0)


def test_receptance_peaks_at_track_cut_on_frequencies(track):
    # With light damping the point receptance of the infinite rail peaks at the k = 0 cut-on
    # frequencies: the 2-DOF rail + sleeper system on pad and ballast (eigenvalues of M^-1 K). The
    # lower one is the sleeper-on-ballast resonance. 0.5 Hz grid -> tolerance 1 Hz.
    light = track.replace(pad_damping=track.pad_damping * 1e-3, ballast_damping=track.ballast_damping * 1e-3)
    M = np.diag([track.rail_mass, track.sleeper_mass])
    K = np.array(
        [
            [track.pad_stiffness, -track.pad_stiffness],
            [-track.pad_stiffness, track.pad_stiffness + track.ballast_stiffness],
        ]
    )
    cut_on = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / (2 * np.pi)
    f = np.arange(20.0, 400.0, 0.5)
    peaks, _ = find_peaks(np.abs(T.receptance(light, 0.0, 2 * np.pi * f)))
    assert f[peaks] == pytest.approx(cut_on, abs=1.0)
    # with the real damping one broad resonance remains, below the lower cut-on
    peaks, _ = find_peaks(np.abs(T.receptance(track, 0.0, 2 * np.pi * f)))
    assert len(peaks) == 1 and 0.6 * cut_on[0] < f[peaks[0]] < cut_on[0]


def test_receptance_is_continuous_as_speed_vanishes(track):
    # V -> 0 limit: degree-6 polynomial -> degree 4; the response changes like V (1e-6 at 1 m/s).
    om = 2 * np.pi * np.array([0.0, 10.0, 100.0, 500.0])
    a0 = T.receptance(track, 0.0, om)
    assert np.all(np.abs(T.receptance(track, 1e-3, om) / a0 - 1) < 1e-9)
    assert np.all(np.abs(T.receptance(track, 1.0, om) / a0 - 1) < 1e-4)


def test_green_function_is_continuous_as_speed_vanishes(track):
    G0 = T.green_function(track, 0.0, 1e-5, memory=0.02)
    G1 = T.green_function(track, 1e-3, 1e-5, memory=0.02)
    assert np.max(np.abs(G1.weights - G0.weights)) < 1e-8 * np.max(np.abs(G0.weights))


def test_wavenumber_quadrature_is_converged(track):
    # Doubling the nodes and the wavenumber range: the step response moves by ~1e-6, the individual
    # weights (second differences, which amplify the quadrature error of the ringing free-rail modes)
    # by ~3e-4 of the largest.
    G = T.green_function(track, 33.3, 1e-5, memory=0.03)
    G2 = T.green_function(track, 33.3, 1e-5, memory=0.03, n_nodes=1536, k_max=600.0)
    assert np.max(np.abs(G2.step - G.step)) < 1e-5 * np.max(G.step)
    assert np.max(np.abs(G2.weights - G.weights)) < 1e-3 * np.max(np.abs(G.weights))

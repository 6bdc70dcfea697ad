"""The rail's response at a distance from a moving load: what one wheel's force does under another wheel.

Truths: Hetenyi's closed form for a beam on an elastic foundation (static), the residue sum against a
direct quadrature of the wavenumber integral (any speed, ahead and behind), the moving-load deflection
of a damped Winkler beam from the roots of its own quartic, and the time-domain weights against the
frequency-domain residues.
"""

from __future__ import annotations

import numpy as np
import pytest

from wheelflat.track import continuous as T


def hetenyi(track, x: float) -> float:
    """Static deflection at x of a unit load on the equivalent Winkler beam [m/N]:
    ``beta / (2 kf) exp(-beta |x|) (cos beta|x| + sin beta|x|)``, beta = (kf / 4 EI)^(1/4), kf the pad and
    ballast in series (Hetenyi, Beams on Elastic Foundation, 1946, Ch. II)."""
    kf = track.static_foundation_stiffness
    beta = (kf / (4 * track.bending_stiffness)) ** 0.25
    bx = beta * abs(x)
    return beta / (2 * kf) * np.exp(-bx) * (np.cos(bx) + np.sin(bx))


@pytest.mark.parametrize("x", [0.5, 1.3, 2.6, 4.0, 6.5])
def test_static_receptance_at_a_distance_is_hetenyis(track, x):
    # V = 0, omega = 0: the residue sum is exact; rounding in the exponentials only (1e-12). Both sides
    # of the load give the same (the static beam is symmetric).
    for d in (x, -x):
        alpha = T.receptance(track, 0.0, 0.0, offset=d)
        assert alpha.real == pytest.approx(hetenyi(track, x), rel=1e-10, abs=1e-12 * hetenyi(track, 0.0))
        assert abs(alpha.imag) < 1e-12 * hetenyi(track, 0.0)


def test_two_static_loads_deflect_the_rail_as_hetenyis_superposition(track):
    # Two wheels 2.5 m apart (where the rail under each is lifted by the other) carrying 60 and 90 kN: the
    # rail under each is sum_b C_ab P_b, with C_ab the cross Green's functions' static values (the weights
    # summed over the memory), against Hetenyi's superposition. The time-domain sums carry the quadrature's
    # error (k up to 160 rad/m, ~1e-5 of the largest weight) and the memory's cut-off at 0.1 s (g decays to
    # below 1e-7 of its peak): 1e-4.
    a, P = 2.5, np.array([60e3, 90e3])
    pos = np.array([a / 2, -a / 2])
    C = np.array([[T.green_function(track, 0.0, 1e-5, offset=float(pi - pj)).static_compliance for pj in pos]
                  for pi in pos])  # fmt: skip
    want = np.array([sum(hetenyi(track, pi - pj) * Pj for pj, Pj in zip(pos, P, strict=True)) for pi in pos])
    assert C @ P == pytest.approx(want, rel=1e-4)
    assert hetenyi(track, a) < -0.02 * hetenyi(track, 0.0)  # the coupling is there to be found


# quad says its 1e-12 request meets round-off on some pieces; what it reaches is checked by the tolerance
@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
@pytest.mark.parametrize("speed, d", [(0.0, 2.0), (30.0, 2.0), (30.0, -2.0), (30.0, 5.0)])
def test_receptance_at_a_distance_by_residues_equals_the_wavenumber_integral(track, speed, d):
    # (1/2 pi) int exp(i k d) dk / D(k, Omega - k V) by adaptive quadrature on the real k axis (QAWF-free:
    # pieces short enough for the oscillation), against the residue sum closed on the side where exp(i k d)
    # decays.
    from scipy.integrate import quad

    omega = 2 * np.pi * np.array([0.0, 30.0, 400.0])
    alpha = T.receptance(track, speed, omega, offset=d)
    scale = abs(T.receptance(track, speed, 0.0))
    for om, al in zip(omega, alpha, strict=True):
        kk = np.linspace(-80.0, 80.0, 161)

        def part(k: float, f=np.real, om=om) -> float:
            return float(f(np.exp(1j * k * d) / T.dynamic_stiffness(track, k, om - k * speed)))

        total = 0.0j
        for f, unit in ((np.real, 1.0), (np.imag, 1j)):
            pieces = zip(kk[:-1], kk[1:], strict=True)
            total += unit * sum(
                quad(part, lo, hi, args=(f,), epsabs=0, epsrel=1e-12, limit=200)[0] for lo, hi in pieces
            )
        # beyond |k| = 80 rad/m, left out, the integrand is below 1 / (EI k^4): the two tails together are
        # below 2 / (3 EI 80^3) / (2 pi) = 3e-16 m/N, 3e-8 of the point value; tolerance 1e-7 of it
        assert abs(total / (2 * np.pi) - al) < 1e-7 * scale


def damped_winkler_moving_load(EI: float, m: float, kf: float, c: float, V: float, x: float) -> float:
    """Deflection at x (riding with the load, x > 0 ahead) of a unit load moving at V on a beam on a damped
    Winkler foundation, ``EI w'''' + m w_tt + c w_t + kf w = delta(x1 - V t)`` (Fryba, Vibration of Solids
    and Structures under Moving Loads, 1972, Ch. 2): ``(1/2 pi) int exp(i k x) dk / (EI k^4 - m V^2 k^2 -
    i c V k + kf)``, by the residues of its quartic's four roots [m/N]."""
    roots = np.roots([EI, 0.0, -m * V**2, -1j * c * V, kf])
    dP = 4 * EI * roots**3 - 2 * m * V**2 * roots - 1j * c * V
    res = np.exp(1j * roots * x) / dP
    up = roots.imag > 0
    w = 1j * res[up].sum() if x >= 0 else -1j * res[~up].sum()
    return float(w.real)


def test_the_moving_load_lifts_less_ahead_than_behind_as_the_damped_winkler_beam(track):
    # A track with a (nearly) massless sleeper layer and undamped pads 100x stiffer than the ballast is a
    # beam on a damped Winkler foundation: the pad and ballast springs in series, kf = kp kb / (kp + kb),
    # and the ballast damping seen through the pad, c = cb (kp / (kp + kb))^2. What that reduction leaves
    # out (second order in kb / kp and cb omega / kp, the 1 kg/m sleeper layer) was measured at 2e-5 of
    # the point value: tolerance 1e-4 of it. At 100 m/s the damping makes the rail sag more behind the
    # load than ahead: the asymmetry the cross Green's functions must carry, far above the tolerance.
    t = track.replace(sleeper_mass=1.0, pad_stiffness=1e10, pad_damping=0.0)
    EI, m, kp, kb, cb = t.bending_stiffness, t.rail_mass, t.pad_stiffness, t.ballast_stiffness, t.ballast_damping
    kf, c = kp * kb / (kp + kb), cb * (kp / (kp + kb)) ** 2
    V = 100.0
    point = damped_winkler_moving_load(EI, m, kf, c, V, 0.0)
    for x in (-3.0, -1.5, -1.0, 0.0, 1.0, 1.5, 3.0):
        ours = T.receptance(t, V, 0.0, offset=x).real
        assert ours == pytest.approx(damped_winkler_moving_load(EI, m, kf, c, V, x), abs=1e-4 * point)
    behind, ahead = (damped_winkler_moving_load(EI, m, kf, c, V, x) for x in (-1.0, 1.0))
    assert behind - ahead > 0.05 * point  # 0.1 of it


@pytest.mark.parametrize("d", [-2.5, 2.5])
def test_cross_green_function_settles_to_the_moving_load_deflection(track, d):
    # The time-domain route (modes advanced exactly, k integral on its own panels) against the residues:
    # after 0.1 s the step response at offset d is the steady deflection of a unit load moving at
    # 120 km/h. Their difference: quadrature ~1e-5 and memory cut-off ~1e-7 of the point value; 1e-4.
    V = 120 / 3.6
    G = T.green_function(track, V, 1e-5, offset=d)
    point = T.receptance(track, V, 0.0).real
    assert G.static_compliance == pytest.approx(T.receptance(track, V, 0.0, offset=d).real, abs=1e-4 * point)
    assert G.offset == d and G.quasi_static == 0.0

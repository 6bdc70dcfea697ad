"""Infinite Euler-Bernoulli rail on pad / sleeper / ballast, seen from a load moving at speed V.

Model (paper Eqs. 5-6 and 16-17, read as in docs/paper.md, note 3)::

    EI w'''' + m w_tt + cp (w - ws)_t + kp (w - ws) = F(t) delta(x1 - V t)
    ms ws_tt + cb ws_t + kb ws + cp (ws - w)_t + kp (ws - w) = 0

A travelling wave ``exp(i(k x1 + omega t))`` sees the dynamic stiffness per unit length

    D(k, omega) = EI k^4 - m omega^2 + Kp Ks / (Kp + Ks),
    Kp = kp + i omega cp,   Ks = kb + i omega cb - ms omega^2.

Two independent routes to the response at the moving contact point are implemented:

* :func:`receptance` -- frequency domain, moving frame (Eq. 16): a load ``F exp(i Omega t)`` riding
  at speed V excites ``omega = Omega - k V``, and the displacement under it is
  ``alpha(Omega) = (1/2 pi) int dk / D(k, Omega - k V)``, evaluated exactly by residues of a
  polynomial in k of degree 6.
* :func:`green_function` -- time domain: the rail displacement under the load at time t after a unit
  impulse is ``g(t) = (1/pi) int_0^inf cos(k V t) h_k(t) dk``, where ``h_k`` is the impulse response of
  wavenumber k (a 2-DOF rail/sleeper oscillator). Each ``h_k`` is integrated exactly in time
  (matrix exponential), twice, giving the ramp response ``R(t) = int_0^t int_0^s g``; the convolution
  weights for a piecewise-linear force follow from second differences of R. This treats the
  ``sqrt(t)`` start of ``g`` exactly, which point samples of ``g`` would not.

The Timoshenko rail (``track.rail_beam = "timoshenko"``) adds the rail's shear deformation and rotary inertia:
with the rotation psi of its sections, shear stiffness ``kGA`` (kappa G A) and rotary inertia ``rI`` (rho I),

    m w_tt - kGA (w'' - psi') + (pad) = F(t) delta(x1 - V t),     rI psi_tt - EI psi'' - kGA (w' - psi) = 0,

so that a travelling wave sees ``EI k^4`` replaced by ``kGA k^2 C / B``, ``C = EI k^2 - rI omega^2``,
``B = C + kGA`` (Timoshenko, Phil. Mag. 41 (1921) 744-746; for a rail on its foundation, Grassie, Gregory,
Harrison & Johnson, J. Mech. Eng. Sci. 24 (1982) 77-90). Its receptance is again a sum of residues of a
polynomial of degree 6 (the numerator carries B); each wavenumber's time response is a 3-DOF oscillator (rail
displacement, section rotation, sleeper). As kGA grows and rI vanishes it is the Euler-Bernoulli rail.

References
----------
Paper: "Dynamic behaviour of a freight wagon with wheel flat when running on the track" (seed paper).
Knothe & Grassie, "Modelling of railway track and vehicle/track interaction at high frequencies",
Vehicle System Dynamics 22 (1993) 209-262 (moving-frame receptance of a continuously supported rail).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..params.parameters import ParameterError, SolverSettings, Track

FloatArray = NDArray[np.float64]


def dynamic_stiffness(track: Track, k: FloatArray | float, omega: FloatArray | complex) -> NDArray[np.complex128]:
    """D(k, omega) of the rail on its foundation [N/m^2] for a wave exp(i(k x + omega t)).

    Parameters
    ----------
    k : wavenumber [rad/m]
    omega : circular frequency in the fixed frame [rad/s]
    """
    k = np.asarray(k, dtype=float)
    omega = np.asarray(omega, dtype=complex)
    kp, ks = support_stiffnesses(track, omega)
    return np.asarray(rail_stiffness(track, k, omega) - track.rail_mass * omega**2 + kp * ks / (kp + ks))


def support_stiffnesses(track: Track, omega: Any) -> tuple[Any, Any]:
    """The pad's and the sleeper-on-ballast's dynamic stiffnesses per unit length at the fixed-frame frequency
    ``omega`` [rad/s]: ``Kp = kp + i omega cp`` and ``Ks = kb + i omega cb - ms omega^2`` [N/m^2]."""
    kp = track.pad_stiffness + 1j * omega * track.pad_damping
    ks = track.ballast_stiffness + 1j * omega * track.ballast_damping - track.sleeper_mass * omega**2
    return kp, ks


def rail_stiffness(track: Track, k: FloatArray | float, omega: FloatArray | complex) -> NDArray[np.complex128]:
    """The free rail's stiffness per unit length for a wave exp(i(k x + omega t)) [N/m^2], its mass's inertia
    apart: ``EI k^4`` (Euler-Bernoulli) or ``kGA k^2 C / B`` with ``C = EI k^2 - rI omega^2``, ``B = C + kGA``
    (Timoshenko; module docstring)."""
    k = np.asarray(k, dtype=float)
    omega = np.asarray(omega, dtype=complex)
    EI = track.bending_stiffness
    if not track.is_timoshenko:
        return np.asarray(EI * k**4 + 0j * omega)
    kga = track.shear_stiffness
    c = EI * k**2 - track.rotary_inertia * omega**2
    return np.asarray(kga * k**2 * c / (c + kga))


def receptance(track: Track, speed: float, omega: FloatArray | float, offset: float = 0.0) -> NDArray[np.complex128]:
    """Receptance of the rail under (or at ``offset`` from) a harmonic load riding at ``speed`` [m/N].

    ``alpha(Omega; d) = (1/2 pi) int_{-inf}^{inf} exp(i k d) dk / D(k, Omega - k V)`` (moving frame, Eq. 16
    at d = 0), closed in the upper half k-plane for d >= 0, ``alpha = i sum Res``, and in the lower one for
    d < 0, ``alpha = -i sum Res``. With ``omega = Omega - k V``, ``1/D = (Kp + Ks) / P(k)`` with P a
    polynomial of degree 6 in k (4 when V = 0).

    Parameters
    ----------
    speed : V [m/s]
    omega : Omega, frequency of the load as seen riding with it [rad/s]
    offset : d, where the rail is read, riding with the load: ahead of it for d > 0, behind for d < 0 [m]

    Returns
    -------
    alpha : complex receptance [m/N], same shape as ``omega``; the response to ``F exp(i Omega t)``
        is ``alpha F exp(i Omega t)``.
    """
    return moving_frame_response(track, speed, omega, offset, "displacement")


#: what :func:`moving_frame_response` gives per unit force, and its unit
RESPONSES = {
    "displacement": "m/N",  # the rail's, w
    "moment": "N m/N",  # the rail's bending moment, -EI d2w/dx2
    "shear": "N/N",  # the rail's shear force, dM/dx
    "sleeper_displacement": "m/N",  # ws
    "pad_force": "N/m/N",  # per unit length of rail: kp (w - ws) + cp (w - ws)_t
    "ballast_force": "N/m/N",  # per unit length: kb ws + cb ws_t
    "acceleration": "m/s^2/N",  # the rail's, w_tt at a point of the rail (the material one)
}


def lumped_track(track: Track, speed: float, band_hz: float = 80.0) -> tuple[float, float, float]:
    """The track at the moving load as one mass on a spring and damper, fitted to its receptance below
    ``band_hz`` [Hz] (least squares: Re 1/alpha = Kt - Mt w^2, Im 1/alpha = Ct w): ``(Kt [N/m], Mt [kg], Ct
    [N s/m])``, the lumped track of Jenkins et al. (1974) for the P2 force of a dipped joint, whose frequency is
    ``sqrt(Kt / (Mu + Mt)) / 2 pi`` with the wheel's unsprung mass Mu.

    Reference: Jenkins, Stephenson, Clayton, Morland & Lyon, "The effect of track and vehicle parameters on
    wheel/rail vertical dynamic forces", Railway Engineering Journal 3 (1974) 2-16.
    """
    om = np.linspace(1.0, 2 * math.pi * band_hz, 300)
    imp = 1.0 / receptance(track, speed, om)
    (kt, mt), *_ = np.linalg.lstsq(np.c_[np.ones(om.size), -(om**2)], imp.real, rcond=None)
    ct = np.linalg.lstsq(om[:, None], imp.imag, rcond=None)[0][0]
    return float(kt), float(mt), float(ct)


def moving_frame_response(
    track: Track, speed: float, omega: FloatArray | float, offset: FloatArray | float, quantity: str
) -> NDArray[np.complex128]:
    """A track quantity at ``offset`` from a harmonic load riding at ``speed``, per unit force (:data:`RESPONSES`).

    Each quantity is the displacement's wavenumber integral (:func:`receptance`) with its own factor, which
    the residues carry: the sleeper moves by ``Kp / (Kp + Ks)`` of the rail (Eq. 6), the ballast pushes with
    ``kb + i omega cb`` times that, the pad with ``Kp`` times the rail's motion relative to the sleeper,
    ``Ks / (Kp + Ks)`` of the rail's; the moment ``-EI w''`` is a factor ``EI k^2`` and the shear ``dM/dx``
    a factor ``i EI k^3``; the acceleration of the rail at a point of it (what an accelerometer fixed to the
    rail reads as the load passes) ``-(Omega - V k)^2``, each wavenumber's frequency in the fixed frame.
    Signs: displacement downward (the load's direction) positive, sagging moment positive, compression of pad
    and ballast positive. The shear jumps by the load at d = 0, where it is refused; the other quantities are
    continuous.

    Parameters
    ----------
    speed : V [m/s]
    omega : Omega, frequency of the load as seen riding with it [rad/s]; 0 for a constant load
    offset : d, ahead of the load for d > 0, behind for d < 0 [m]; an array gives an axis after omega's
    quantity : a key of :data:`RESPONSES`
    """
    offsets = np.atleast_1d(np.asarray(offset, dtype=float)).ravel()
    check_offsets(offsets, quantity)
    om = np.asarray(omega, dtype=float)
    roots, terms = moving_frame_poles(track, speed, om, quantity)
    out = np.stack([residue_sum(roots[j], terms[j], offsets) for j in range(roots.shape[0])])
    at_load = offsets == 0.0
    if np.any(at_load):
        # where the integrand falls only as c / k (the Timoshenko rail's pad damping at speed: its deflection's
        # slope jumps under the load, and with it the pad's rate), the half circle closing the contour adds
        # i pi c, which the value at the load, the mean of its two sides, takes off: -i c / 2 per 2 pi
        out[:, at_load] -= 0.5j * arc_constant(track, speed, om, quantity).reshape(-1, 1)
    return out.reshape(om.shape + np.shape(offset))


def arc_constant(track: Track, speed: float, omega: FloatArray | float, quantity: str) -> NDArray[np.complex128]:
    """``lim k num(k) / den(k)`` of :func:`moving_frame_poles`' integrand for each frequency: nonzero where the
    numerator's degree is the denominator's less one (then the quantity jumps at the load), else 0."""
    num, den = moving_frame_polynomials(track, speed, omega, quantity)
    degree = [int(np.max(np.nonzero(np.any(c != 0, axis=0))[0])) for c in (num, den)]
    if degree[0] != degree[1] - 1:
        return np.zeros(num.shape[0], dtype=complex)
    return np.asarray(num[:, degree[0]] / den[:, degree[1]])


def check_offsets(offsets: NDArray, quantity: str) -> None:
    """Refuse (one line) the shear at an offset of 0 m, under the load, where it jumps by the load."""
    if quantity == "shear" and np.any(offsets == 0.0):
        raise ParameterError("the rail's shear force jumps by the load under it: read it at an offset other than 0 m")


def moving_frame_poles(
    track: Track, speed: float, omega: FloatArray | float, quantity: str
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """The poles in k of :func:`moving_frame_response`'s integrand and their residues, ``roots[j]`` and
    ``terms[j]`` for each frequency ``omega[j]`` [rad/s] (flattened): what :func:`residue_sum` takes."""
    num, den = moving_frame_polynomials(track, speed, omega, quantity)
    deg = int(np.max(np.nonzero(np.any(den != 0, axis=0))[0]))  # 6, or 4 when V = 0
    den = den[:, : deg + 1]
    companion = np.zeros((den.shape[0], deg, deg), dtype=complex)
    companion[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
    companion[:, :, -1] = -den[:, :deg] / den[:, deg:]
    roots = np.linalg.eigvals(companion).astype(complex)
    dden = den[:, 1:] * np.arange(1, deg + 1)
    terms = _polyval(num, roots) / _polyval(dden, roots)
    return roots, terms


def moving_frame_polynomials(
    track: Track, speed: float, omega: FloatArray | float, quantity: str
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """The integrand of :func:`moving_frame_response` as ``num(k) / den(k)``, one row of coefficients (increasing
    powers of k) per frequency ``omega`` [rad/s] (flattened)."""
    if quantity not in RESPONSES:
        raise ParameterError(f"track quantity {quantity!r} is not one of {', '.join(RESPONSES)}")
    if quantity == "acceleration":
        check_rail_acceleration(track)
    om = np.asarray(omega, dtype=float)
    Om = om.reshape(-1, 1)
    V = float(speed)
    EI, m, ms = track.bending_stiffness, track.rail_mass, track.sleeper_mass
    kp0, cp, kb, cb = track.pad_stiffness, track.pad_damping, track.ballast_stiffness, track.ballast_damping
    # polynomials in k, one row per Omega, coefficients in increasing order; w = Omega - V k
    one = np.ones_like(Om)
    zero = 0 * one
    kp = np.hstack([kp0 + 1j * cp * Om, -1j * cp * V * one])
    ks = np.hstack([kb + 1j * cb * Om - ms * Om**2, (2 * ms * Om - 1j * cb) * V, -ms * V**2 * one])
    support = _pad(kp, 3) + ks  # Kp + Ks
    if not track.is_timoshenko:
        rail = np.hstack([kp[:, :1] - m * Om**2, kp[:, 1:] + 2 * m * Om * V, -m * V**2 * one, zero, EI * one])
        num = support  # the rail's displacement: (Kp + Ks) / P
        den = _polymul(rail, num) - _pad(_polymul(kp, kp), 7)
        bend = np.ones_like(Om)  # the numerators' common factor B of the Timoshenko rail: 1 here
        moment = np.hstack([zero, zero, EI * support])  # EI k^2 (Kp + Ks)
        shear = np.hstack([zero, zero, zero, 1j * EI * support])  # i EI k^3 (Kp + Ks)
    else:
        # 1/D = B (Kp + Ks) / P with B = EI k^2 - rI w^2 + kGA and C = B - kGA (module docstring)
        kga, rI = track.shear_stiffness, track.rotary_inertia
        bend = np.hstack([kga - rI * Om**2, 2 * rI * Om * V * one, (EI - rI * V**2) * one])
        c = bend - np.hstack([kga * one, zero, zero])
        mass = np.hstack([kp[:, :1] - m * Om**2, kp[:, 1:] + 2 * m * Om * V, -m * V**2 * one])  # Kp - m w^2
        den = _polymul(bend, _polymul(mass, support) - _pad(_polymul(kp, kp), 5)) + kga * np.hstack(
            [zero, zero, _polymul(c, support)]
        )
        num = _polymul(bend, support)
        moment = np.hstack([zero, zero, EI * kga * support])  # M = -EI psi': EI kGA k^2 (Kp + Ks)
        shear = np.hstack([zero, 1j * kga * _polymul(c, support)])  # kGA (w' - psi): i kGA k C (Kp + Ks)
    if quantity == "moment":
        num = moment
    elif quantity == "shear":
        num = shear
    elif quantity == "sleeper_displacement":
        num = _polymul(bend, kp)
    elif quantity == "ballast_force":
        num = _polymul(bend, _polymul(kp, np.hstack([kb + 1j * cb * Om, -1j * cb * V * one])))
    elif quantity == "pad_force":
        num = _polymul(bend, _polymul(kp, ks))
    elif quantity == "acceleration":  # each wavenumber at its own frequency w = Omega - V k: -w^2 of its motion
        num = _polymul(-np.hstack([Om**2, -2 * Om * V, V**2 * one]), num)
    return num, den


def residue_sum(roots: NDArray[np.complex128], terms: NDArray[np.complex128], offsets: FloatArray) -> NDArray:
    """``(1/2 pi) int exp(i k d) num/den dk`` at each offset d from the poles ``roots`` and their residues
    ``terms``: ``i sum Res exp(i k d)`` over the upper half-plane for d >= 0, ``-i sum`` over the lower for
    d < 0 (the other side's exponentials would overflow)."""
    out = np.empty(offsets.shape, dtype=complex)
    for ahead, sign in ((True, 1j), (False, -1j)):
        at = offsets >= 0 if ahead else offsets < 0
        poles = roots.imag > 0 if ahead else roots.imag < 0  # each side's decaying exponentials alone
        decaying = np.exp((1j * roots[poles])[None, :] * offsets[at][:, None])
        out[at] = sign * np.sum(terms[poles] * decaying, axis=1)
    return out


def _pad(a: NDArray[np.complex128], n: int) -> NDArray[np.complex128]:
    """Rows of polynomial coefficients ``a`` padded with zeros to ``n`` coefficients."""
    return np.pad(a, ((0, 0), (0, n - a.shape[1])))


def _polymul(a: NDArray[np.complex128], b: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Row-wise product of polynomials (coefficients in increasing order)."""
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1), dtype=complex)
    for i in range(a.shape[1]):
        out[:, i : i + b.shape[1]] += a[:, i : i + 1] * b
    return out


def _polyval(c: NDArray[np.complex128], x: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Row-wise values of the polynomials ``c`` (rows) at the points ``x`` (one row of points each), Horner."""
    out = np.zeros_like(x)
    for j in range(c.shape[1] - 1, -1, -1):
        out = out * x + c[:, j : j + 1]
    return out


def dispersion_branches(track: Track, k: FloatArray) -> tuple[FloatArray, ...]:
    """Undamped free-wave frequencies of the track, lower and upper branch [rad/s] (the Timoshenko rail adds a
    third, its sections' rotation, above them).

    Solves ``(EI k^4 + kp - m w^2)(kp + kb - ms w^2) = kp^2`` for ``w^2`` at each wavenumber k [rad/m].
    The lower branch (rail and sleepers on the ballast) starts at the full-track cut-on frequency and
    flattens towards the sleeper frequency sqrt((kp + kb) / ms); the upper branch (rail on the pads)
    grows like sqrt(EI / m) k^2.
    """
    EI, m, ms = track.bending_stiffness, track.rail_mass, track.sleeper_mass
    kp, kb = track.pad_stiffness, track.ballast_stiffness
    if track.is_timoshenko:  # the 3-DOF oscillator of each wavenumber (_augmented_matrices), undamped
        kk = np.asarray(k, dtype=float)
        K, M = _stiffness_and_mass(track, kk)
        scale = 1.0 / np.sqrt(M)
        w2 = np.linalg.eigvalsh(K * scale[None, :, None] * scale[None, None, :])
        low = np.sqrt(np.clip(w2[:, 0], 0.0, None))
        rest = np.sort(np.sqrt(np.clip(w2[:, 1:], 0.0, None)), axis=1)
        return low, rest[:, 0], rest[:, 1]  # type: ignore[return-value]
    a = EI * np.asarray(k, dtype=float) ** 4 + kp
    b = a * ms + (kp + kb) * m
    c = a * (kp + kb) - kp**2
    disc = np.sqrt(b * b - 4 * m * ms * c)
    return np.sqrt((b - disc) / (2 * m * ms)), np.sqrt((b + disc) / (2 * m * ms))


@functools.lru_cache(maxsize=64)
def critical_speed(track: Track) -> float:
    """Critical speed of a constant moving load on the undamped track [m/s].

    The steady response to a load moving at V is resonant when the line ``w = V k`` touches a
    dispersion branch (:func:`dispersion_branches`), i.e. at a local minimum of a phase speed
    ``w(k)/k``; the critical speed is the lowest such minimum over both branches. For ballasted track
    the lower branch is bounded (continuous sleeper layer without shear) and its phase speed falls
    monotonically, so the minimum lies on the upper branch, near ``(4 EI kp / m^2)^(1/4)``; as the
    sleeper mass vanishes the lower branch becomes the Winkler beam, ``(4 EI kf / m^2)^(1/4)``.
    """
    logk = np.linspace(np.log(1e-3), np.log(1e3), 1200)
    best = np.inf
    for branch in range(len(dispersion_branches(track, np.ones(1)))):
        c = dispersion_branches(track, np.exp(logk))[branch] / np.exp(logk)
        for i in np.nonzero((c[1:-1] < c[:-2]) & (c[1:-1] <= c[2:]))[0] + 1:
            lo, hi = logk[i - 1], logk[i + 1]
            for _ in range(3):  # zoom in on the minimum: the bracket shrinks 100-fold each time
                x = np.linspace(lo, hi, 201)
                cx = dispersion_branches(track, np.exp(x))[branch] / np.exp(x)
                j = int(np.argmin(cx))
                lo, hi = x[max(j - 1, 0)], x[min(j + 1, x.size - 1)]
            best = min(best, float(cx[j]))
    return float(best)


def wavenumber_nodes(track: Track, n_nodes: int, k_max: float) -> tuple[FloatArray, FloatArray]:
    """Gauss-Legendre nodes and weights on [0, k_max] for the wavenumber integral [rad/m].

    Panels of 8 nodes: a third of them uniform up to 14 beta (beta = (kf / 4 EI)^(1/4), the track's
    characteristic wavenumber), the rest geometric up to k_max. Above 14 beta the rail is nearly free
    and its modes ring at ``sqrt(EI/m) k^2``, so the integrand oscillates fast in k during the first
    milliseconds; those panels set the accuracy of the early weights (see the convergence tests).
    """
    beta = (track.static_foundation_stiffness / (4 * track.bending_stiffness)) ** 0.25
    n_pan = max(n_nodes // 8, 4)
    n_uni = max(n_pan // 3, 1)
    k1 = min(14 * beta, 0.5 * k_max)
    return _gauss_panels(
        np.concatenate([np.linspace(0, k1, n_uni + 1), np.geomspace(k1, k_max, n_pan - n_uni + 1)[1:]])
    )


def _gauss_panels(edges: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Nodes and weights of 8-point Gauss-Legendre rules on the panels between ``edges`` [rad/m]."""
    x, w = np.polynomial.legendre.leggauss(8)
    a, b = edges[:-1, None], edges[1:, None]
    return (0.5 * (b - a) * x + 0.5 * (b + a)).ravel(), (0.5 * (b - a) * w).ravel()


#: end of the wavenumber integral for the response at a distance from the load [rad/m]: the cross weights
#: change by 1.5e-4 of their largest from 80 to 160 rad/m (their error falls as about k^-3.5), while the
#: panels must follow exp(i k d) at every k, so each doubling doubles the cost
OFFSET_K_MAX = 160.0


def offset_nodes(reach: float, k_max: float = OFFSET_K_MAX) -> tuple[FloatArray, FloatArray]:
    """Gauss-Legendre nodes and weights on [0, k_max] for the response at a distance from the load [rad/m].

    The integrand carries ``cos(k (V t + d))``, which oscillates in k with period ``2 pi / reach``,
    ``reach = |d| + V t`` at the end of the memory: uniform panels of 8 nodes over which its phase turns
    by at most 1 rad (and no wider than 0.25 rad/m, the point integral's own resolution of 14 beta).
    """
    h = min(0.25, 1.0 / max(reach, 1e-9))
    return _gauss_panels(np.linspace(0.0, k_max, int(math.ceil(k_max / h)) + 1))


def _stiffness_and_mass(track: Track, k: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Each wavenumber's undamped stiffness matrices ``K[k]`` and the masses ``M`` of its degrees of freedom: (w,
    ws) of the Euler-Bernoulli rail, (w, psi~, ws) of the Timoshenko one, psi~ = -i psi (real for a real w)."""
    EI, m, ms = track.bending_stiffness, track.rail_mass, track.sleeper_mass
    kp, kb = track.pad_stiffness, track.ballast_stiffness
    n = k.size
    if not track.is_timoshenko:
        K = np.zeros((n, 2, 2))
        K[:, 0, 0], K[:, 0, 1], K[:, 1, 0], K[:, 1, 1] = EI * k**4 + kp, -kp, -kp, kp + kb
        return K, np.array([m, ms])
    kga = track.shear_stiffness
    K = np.zeros((n, 3, 3))
    K[:, 0, 0] = kga * k**2 + kp
    K[:, 0, 1] = K[:, 1, 0] = -kga * k
    K[:, 0, 2] = K[:, 2, 0] = -kp
    K[:, 1, 1] = EI * k**2 + kga
    K[:, 2, 2] = kp + kb
    return K, np.array([m, track.rotary_inertia, ms])


def degrees_of_freedom(track: Track) -> int:
    """The degrees of freedom of each wavenumber's oscillator: 2 (rail, sleeper), 3 with the Timoshenko rail's
    rotation. Its states are the displacements, then the velocities, then S and R (:func:`_augmented_matrices`)."""
    return 3 if track.is_timoshenko else 2


def _augmented_matrices(track: Track, speed: float, k: FloatArray, integrand: Any = None) -> NDArray[np.complex128]:
    """State matrices, one per wavenumber, for y = [q, q_t, S, R] shifted by exp(i k V t), q the degrees of
    freedom (:func:`degrees_of_freedom`: w, ws; or w, psi~, ws), the rail's w first.

    ``exp(i k V t) h_k(t)`` is the rail displacement of the system ``A_k + i k V``; S and R integrate
    ``integrand @ y[:2 n]`` once and twice in time (the rail's displacement by default; another quantity of
    the track, :func:`kernel_rows`). The pad (kp, cp) joins the rail and the sleeper; the ballast (kb, cb) the
    sleeper and the ground.
    """
    cp, cb = track.pad_damping, track.ballast_damping
    K, M = _stiffness_and_mass(track, k)
    n = M.size
    s = 2 * n
    C = np.zeros((n, n))
    C[0, 0], C[0, -1], C[-1, 0], C[-1, -1] = cp, -cp, -cp, cp + cb
    A = np.zeros((k.size, s + 2, s + 2), dtype=complex)
    A[:, np.arange(n), np.arange(n, s)] = 1.0
    A[:, n:s, :n] = -K / M[None, :, None]
    A[:, n:s, n:s] = -C / M[:, None]
    for i in range(s):
        A[:, i, i] += 1j * k * speed
    A[:, s, :s] = np.eye(s)[0] if integrand is None else integrand
    A[:, s + 1, s] = 1.0
    return A


def modal_propagator(
    track: Track, speed: float, dt: float, n_nodes: int, k_max: float
) -> tuple[FloatArray, NDArray[np.complex128], NDArray[np.complex128]]:
    """Quadrature weights, exact one-step propagators and impulse state of the wavenumber modes.

    Returns
    -------
    wk : Gauss-Legendre weights of :func:`wavenumber_nodes` [rad/m]
    phi : ``expm(A_k dt)`` of :func:`_augmented_matrices`, shape (nk, s, s), s = 2 n + 2 states
    y0 : state just after a unit impulse (rail velocity 1/m), shape (nk, s, 1); the response at the
        contact point is ``wk @ (the R row of phi^j y0).real / pi``
    """
    k, wk = wavenumber_nodes(track, n_nodes, k_max)
    return quadrature_propagator(track, speed, dt, k, wk)


def quadrature_propagator(
    track: Track, speed: float, dt: float, k: FloatArray, wk: NDArray[Any], integrand: Any = None
) -> tuple[Any, NDArray[np.complex128], NDArray[np.complex128]]:
    """:func:`modal_propagator` on the nodes k [rad/m] with the weights wk (S and R integrating ``integrand``
    of :func:`_augmented_matrices`)."""
    from scipy.linalg import expm  # imported here: a run from the kernel cache needs no scipy.linalg

    A = _augmented_matrices(track, speed, k, integrand)
    phi = expm(A * dt)
    y0 = np.zeros((k.size, A.shape[1], 1), dtype=complex)
    y0[:, degrees_of_freedom(track), 0] = 1.0 / track.rail_mass  # unit impulse: rail velocity jumps by 1/m
    return wk, phi, y0


#: the quantities whose time-domain responses :func:`response_histories` and :func:`green_function` give (the
#: names of :data:`RESPONSES`)
KERNEL_QUANTITIES = tuple(RESPONSES)


def kernel_rows(track: Track, quantity: str, k: FloatArray) -> tuple[NDArray[Any], NDArray[Any], float]:
    """How :func:`response_histories` reads ``quantity`` off the modes' states [w, ws, w_t, ws_t, S, R] (the Timoshenko
    rail's, with its sections' rotation, [w, psi~, ws, their rates, S, R]: :func:`_timoshenko_rows`) at the wavenumbers
    k: its combination of the displacements and rates (the first four, or six), which S and R integrate
    (:func:`_augmented_matrices`; one row, or one per wavenumber), each wavenumber's factor on it (the moment ``-EI
    w''`` is ``EI k^2`` of the displacement, the shear ``dM/dx`` ``i EI k^3``), and the part of a unit impulse that acts
    on the quantity directly. The pad's force per unit length is ``kp r + cp r_t`` of its compression ``r = w - ws``,
    the ballast's ``kb ws + cb ws_t``. The rates are the material ones (at a point of the rail): the states are the
    fixed frame's, each shifted by ``exp(i k V t)``, so that S and R integrate the quantity itself. The rail's
    acceleration is ``(-(EI k^4 + kp) w + kp ws - cp w_t + cp ws_t) / m`` plus the force itself over m, a unit impulse's
    ``1/m`` direct part, which each wavenumber's must carry with it: apart, their sums over k would each grow without
    end (together they decay as k^-2)."""
    kp, cp, kb, cb = track.pad_stiffness, track.pad_damping, track.ballast_stiffness, track.ballast_damping
    EI, m = track.bending_stiffness, track.rail_mass
    if track.is_timoshenko:
        return _timoshenko_rows(track, quantity, k)
    direct = 0.0
    combination: NDArray[Any] = np.array(
        {
            "sleeper_displacement": [0.0, 1.0, 0.0, 0.0],
            "pad_force": [kp, -kp, cp, -cp],
            "ballast_force": [0.0, kb, 0.0, cb],
        }.get(quantity, [1.0, 0.0, 0.0, 0.0])
    )
    if quantity == "acceleration":
        combination = np.column_stack([-(EI * k**4 + kp), np.full_like(k, kp), np.full_like(k, -cp),
                                       np.full_like(k, cp)]) / m  # fmt: skip
        direct = 1.0 / m
    if quantity == "moment":
        factor: NDArray[Any] = EI * k**2
    elif quantity == "shear":
        factor = 1j * EI * k**3
    else:
        factor = np.ones_like(k)
    return combination, factor, direct


def check_rail_acceleration(track: Track) -> None:
    """Refuse (one line) the rail's acceleration on the Timoshenko rail: under a moving load its deflection's
    slope jumps by F / kGA at the load, so a point's acceleration carries V^2 F / kGA times a delta as the load
    passes, which a kernel on a grid of distances cannot hold; not made yet."""
    if track.is_timoshenko:
        raise ParameterError(
            "the rail's acceleration is not made for the Timoshenko rail yet (its slope jumps under a moving load, "
            "so a point's acceleration has a spike as a wheel passes): use the Euler-Bernoulli rail "
            "(--rail-beam euler-bernoulli) for rail accelerometers"
        )


def _timoshenko_rows(track: Track, quantity: str, k: FloatArray) -> tuple[NDArray[Any], NDArray[Any], float]:
    """:func:`kernel_rows` of the Timoshenko rail, whose states are [w, psi~, ws, their rates, S, R] (psi =
    i psi~): the moment ``-EI psi'`` is ``EI k psi~``, the shear ``kGA (w' - psi)`` is ``i kGA (k w - psi~)``
    and the rail's acceleration ``(-(kGA k^2 + kp) w + kGA k psi~ + kp ws - cp w_t + cp ws_t) / m`` with the
    impulse's direct part ``1/m``."""
    kp, cp, kb, cb = track.pad_stiffness, track.pad_damping, track.ballast_stiffness, track.ballast_damping
    EI, m, kga = track.bending_stiffness, track.rail_mass, track.shear_stiffness
    zero, one = np.zeros_like(k), np.ones_like(k)
    factor: NDArray[Any] = np.ones_like(k)
    direct = 0.0
    rows = {
        "displacement": [one, zero, zero, zero, zero, zero],
        "sleeper_displacement": [zero, zero, one, zero, zero, zero],
        "pad_force": [kp * one, zero, -kp * one, cp * one, zero, -cp * one],
        "ballast_force": [zero, zero, kb * one, zero, zero, cb * one],
        "moment": [zero, EI * k, zero, zero, zero, zero],
        "shear": [kga * k, -kga * one, zero, zero, zero, zero],
        "acceleration": [-(kga * k**2 + kp) / m, kga * k / m, kp / m * one, -cp / m * one, zero, cp / m * one],
    }
    if quantity == "shear":
        factor = 1j * one
    if quantity == "acceleration":
        check_rail_acceleration(track)
        direct = 1.0 / m
    return np.column_stack(rows[quantity]), factor, direct


def response_histories(
    track: Track, speed: float, dt: float, n_steps: int, n_nodes: int = 768, k_max: float = 300.0, block: int = 200,
    offset: float = 0.0, quantity: str = "displacement",
) -> tuple[FloatArray, FloatArray, FloatArray]:  # fmt: skip
    """Impulse, step and ramp responses at the moving contact point (or at ``offset`` from it [m]) on
    t = 0, dt, ..., n_steps dt.

    Each wavenumber is advanced exactly by its matrix exponential; the k integral is a Gauss-Legendre
    sum on [0, k_max] (:func:`wavenumber_nodes`). The part of the rail beyond k_max responds
    quasi-statically (modal frequency far above 1/dt) and is **not** included here; see
    :func:`green_function`.

    At an offset d the response is ``(1/pi) int_0^inf cos(k (V t + d)) h_k(t) dk``: the same modes, each
    weighted by ``exp(i k d)``, on the nodes of :func:`offset_nodes` up to ``min(k_max, OFFSET_K_MAX)``,
    summed over chunks of ``n_nodes`` of them. Each quantity of :data:`KERNEL_QUANTITIES` is read off the same
    modes (:func:`kernel_rows`): the rail's bending moment weights each wavenumber by ``EI k^2`` more (its ramp
    response still decays as k^-2, as the displacement's does), the shear by ``i EI k^3`` (refused at d = 0,
    where it jumps by the load); the rail's acceleration carries the impulse's direct part with each
    wavenumber.

    Returns
    -------
    g : impulse response [m/(N s)] (per unit of the quantity: moment [N m/(N s)], pad force [N/m/(N s)] ...)
    S : step response [m/N]
    R : ramp response, int_0^t S [m s/N]
    """
    if quantity not in KERNEL_QUANTITIES:
        raise ParameterError(
            f"track quantity {quantity!r} has no time-domain kernel; known: {', '.join(KERNEL_QUANTITIES)}"
        )
    if quantity == "shear" and offset == 0.0:
        raise ParameterError("the rail's shear force jumps by the load under it: read it at an offset other than 0 m")
    if offset == 0.0:
        k, wk = wavenumber_nodes(track, n_nodes, k_max)
        chunks = [(k, wk.astype(complex))]
    else:
        k, w = offset_nodes(abs(offset) + speed * n_steps * dt, min(k_max, OFFSET_K_MAX))
        chunks = [(k[c : c + n_nodes], w[c : c + n_nodes] * np.exp(1j * k[c : c + n_nodes] * offset))
                  for c in range(0, k.size, n_nodes)]  # fmt: skip
    out = np.zeros((n_steps + 1, 3))
    t = np.arange(n_steps + 1) * dt
    for kc, wc in chunks:
        integrand, factor, direct = kernel_rows(track, quantity, kc)
        states = 2 * degrees_of_freedom(track)
        rows = np.zeros((kc.size, 1, 3, states + 2), dtype=complex)
        rows[:, 0, 0, :states], rows[:, 0, 1, states], rows[:, 0, 2, states + 1] = integrand, 1.0, 1.0  # q, S, R
        weights = wc * factor
        out += _histories(*quadrature_propagator(track, speed, dt, kc, weights, integrand), n_steps, block, rows)
        if direct:  # the impulse's direct part: a step in S, a ramp in R, each wavenumber's weighted
            part = direct * float(np.sum(weights).real) / np.pi
            out[:, 1] += part
            out[:, 2] += part * t
    return out[:, 0], out[:, 1], out[:, 2]


def _histories(
    wk: Any, phi: NDArray[np.complex128], y0: NDArray[np.complex128], n_steps: int, block: int, rows: NDArray[Any]
) -> Any:
    """The responses (g, S, R as columns) of the modes (phi, y0) summed with the weights wk, ``Re(...) / pi``,
    each the combination ``rows`` (3 x states) of the modes' states."""
    nk, size = wk.size, phi.shape[-1]
    # the rows' combinations (g, S, R) of phi^j for j = 0..block-1, weighted by the quadrature: W[k, j, r, :]
    powers = np.empty((nk, block, size, size), dtype=complex)
    powers[:, 0] = np.eye(size)
    for j in range(1, block):
        powers[:, j] = phi @ powers[:, j - 1]
    picked = rows @ powers
    W = (wk[:, None, None, None] * picked).transpose(1, 2, 0, 3).reshape(block * 3, nk * size)
    Wr, Wi = np.ascontiguousarray(W.real), np.ascontiguousarray(W.imag)
    jump = phi @ powers[:, block - 1]  # phi^block
    n_blocks = -(-(n_steps + 1) // block)
    # the state of every mode at the start of each block, y_b = phi^(b block) y0, as columns: the responses of
    # all blocks are then one matrix product, sum over modes and state entries, out = Re(W Y) / pi
    states = np.empty((n_blocks, nk, size), dtype=complex)
    y = y0
    for b in range(n_blocks):
        states[b] = y[:, :, 0]
        y = jump @ y
    Y = states.reshape(n_blocks, nk * size).T
    Yr, Yi = np.ascontiguousarray(Y.real), np.ascontiguousarray(Y.imag)
    out = np.empty((n_blocks * block, 3))
    chunk = 256  # blocks per product: bounds the temporary to chunk x 3 block complex numbers
    for c in range(0, n_blocks, chunk):
        part = (Wr @ Yr[:, c : c + chunk] - Wi @ Yi[:, c : c + chunk]) / np.pi
        out[c * block : (c + chunk) * block] = part.reshape(block, 3, -1).transpose(2, 0, 1).reshape(-1, 3)
    return out[: n_steps + 1]


@dataclass(frozen=True)
class GreenFunction:
    """Discrete track Green's function at the moving contact point.

    The rail displacement under the wheel at step n, for a contact force interpolated linearly between
    steps, is ``w[n] = sum_{j=0}^{M} weights[j] * dQ[n - j]`` (Eq. 18 through the convolution).

    Attributes
    ----------
    speed : V [m/s]
    dt : time step [s]
    weights : convolution weights c_j [m/N], j = 0..M
    step : step response S(j dt) [m/N], j = 0..M
    quasi_static : compliance of the rail beyond the largest wavenumber, included in ``weights[0]`` [m/N]
    offset : where the rail is read, riding with the load (0: under it) [m]
    quantity : what the weights give (:data:`KERNEL_QUANTITIES`, units :data:`RESPONSES`): the rail's
        displacement [m/N], bending moment [N m/N], shear force [N/N], the sleeper's displacement [m/N], the
        pad's or the ballast's force per unit length [N/m/N]
    """

    speed: float
    dt: float
    weights: FloatArray
    step: FloatArray
    quasi_static: float
    offset: float = 0.0
    quantity: str = "displacement"

    @property
    def memory(self) -> float:
        """Length of the kept response [s]."""
        return (self.weights.size - 1) * self.dt

    @property
    def static_compliance(self) -> float:
        """Sum of the weights: displacement under a constant unit load after the memory [m/N]."""
        return float(np.sum(self.weights))


def green_function(
    track: Track, speed: float, dt: float, memory: float = 0.1, n_nodes: int = 768, k_max: float = 300.0,
    offset: float = 0.0, quantity: str = "displacement",
) -> GreenFunction:  # fmt: skip
    """Convolution weights of the track at the moving contact point (or at ``offset`` from it: the response
    under one wheel to the force of another riding ``-offset`` ahead of it) for a piecewise-linear force.

    For the hat function centred on step j, ``c_j = (R((j+1) dt) - 2 R(j dt) + R((j-1) dt)) / dt`` with
    R the ramp response (R = 0 for t <= 0). Wavenumbers above ``k_max`` add the quasi-static
    compliance ``(1/pi) int_{k_max}^inf dk / (EI k^4) = 1 / (3 pi EI k_max^3)`` to ``c_0``; at an offset d
    their part is ``(1/pi) int_{k_max}^inf cos(k d) dk / (EI k^4)``, below ``1 / (pi EI k_max^4 |d|)``
    (1e-18 m/N at 1 m for UIC 60 rail), and left out. For the rail's bending moment (``quantity="moment"``,
    weights in [N m/N]) the wavenumbers above k_max add ``(1/pi) int_{k_max}^inf dk / k^2 = 1 / (pi k_max)``
    under the load (0.5 % of the static moment for the preset track at 300 rad/m: not negligible, so kept),
    and at an offset below ``1 / (pi k_max^2 |d|)``, left out. The shear's part at an offset,
    ``(1/pi) int_{k_max}^inf sin(k d) dk / k``, is about ``1 / (pi k_max |d|)`` (0.7 % of the force at 0.3 m
    with the offsets' 160 rad/m), left out; the sleeper side's (sleeper, pad, ballast), where the rail's
    quasi-static ``1 / (EI k^4)`` meets a pad of stiffness kp, below ``kp / (3 pi EI k_max^3)`` (1e-7 of
    the pad's static peak), left out. The Timoshenko rail's wavenumbers beyond k_max add more, its shear's
    ``1 / (kGA k^2)`` decaying slowly (:func:`beyond_k_max`): ``1 / (pi kGA k_max)`` to the displacement, the
    sleeper side's by quadrature, and to the pad's force under the load the rate of the pad's damping on them,
    as a difference of the first two weights (:func:`pad_rate_beyond_k_max`).

    Parameters
    ----------
    speed : V [m/s]
    dt : time step [s]
    memory : kept length of the response [s]
    n_nodes : wavenumber quadrature nodes [-]
    k_max : end of the wavenumber quadrature [rad/m]
    """
    from threadpoolctl import threadpool_limits

    n = int(round(memory / dt))
    with threadpool_limits(limits=1, user_api="blas"):  # small matrices: threads only add overhead
        g, S, R = response_histories(track, speed, dt, n + 1, n_nodes, k_max, offset=offset, quantity=quantity)
    Rm = np.concatenate([[0.0], R])  # R at -dt, 0, dt, ...
    weights = (Rm[2:] - 2 * Rm[1:-1] + Rm[:-2]) / dt
    q = beyond_k_max(track, k_max if offset == 0.0 else min(k_max, OFFSET_K_MAX), offset, quantity, speed)
    weights = weights[: n + 1].copy()
    weights[0] += q
    if track.is_timoshenko and quantity == "pad_force" and offset == 0.0 and n >= 1:
        # the pad's damping on the rate of the rail's deflection beyond k_max, a force's derivative (the
        # deflection's slowly decaying 1 / (kGA k^2)): a difference of the first two weights
        rate = pad_rate_beyond_k_max(track, k_max, speed)
        weights[0] += rate / dt
        weights[1] -= rate / dt
    return GreenFunction(speed=float(speed), dt=float(dt), weights=weights, step=S[: n + 1] + q, quasi_static=q,
                         offset=float(offset), quantity=quantity)  # fmt: skip


def beyond_k_max(track: Track, k_max: float, offset: float, quantity: str, speed: float = 0.0) -> float:
    """The quasi-static response of the wavenumbers beyond the quadrature's end ``k_max`` [rad/m] at ``offset``
    [m], per unit force: the rail's ``1 / (EI k^4)`` with each quantity's factor, ``(1/pi) int_{k_max}^inf ...
    cos(k d) dk`` (:func:`green_function`); the terms found negligible there are 0. The rail's acceleration
    there is the quasi-static shape's riding past at ``speed`` [m/s], ``V^2 w''``: ``-V^2 / EI`` times the
    moment's part (the force's own rates add ``1 / k^3`` and ``1 / k^4`` terms, left out)."""
    from scipy.special import sici

    if quantity == "acceleration":
        check_rail_acceleration(track)
        return -(speed**2) / track.bending_stiffness * beyond_k_max(track, k_max, offset, "moment")
    d = abs(offset)
    if track.is_timoshenko and quantity == "displacement":
        # the Timoshenko rail's quasi-static 1 / (kGA k^2) + 1 / (EI k^4): its shear part decays slowly (4e-4
        # of the preset track's static compliance beyond 300 rad/m), so it is kept, at a distance too
        shear_part = beyond_k_max(track, k_max, offset, "moment") / track.shear_stiffness
        return float(shear_part + (1.0 / (3 * np.pi * track.bending_stiffness * k_max**3) if d == 0.0 else 0.0))
    if track.is_timoshenko and quantity in ("sleeper_displacement", "pad_force", "ballast_force"):
        return _sleeper_side_tail(track, k_max, offset, quantity, speed)
    if quantity == "displacement" and d == 0.0:
        return 1.0 / (3 * np.pi * track.bending_stiffness * k_max**3)
    if quantity == "moment":  # (1/pi) int cos(k d) / k^2 dk = (d/pi) (cos a / a - pi/2 + Si(a)), a = k_max d
        if d == 0.0:
            return 1.0 / (np.pi * k_max)
        a = k_max * d
        return float(d / np.pi * (np.cos(a) / a - np.pi / 2 + sici(a)[0]))
    if quantity == "shear":  # (1/pi) Re int i exp(i k d) / k dk = -sign(d) (pi/2 - Si(k_max |d|)) / pi
        return float(-np.sign(offset) * (np.pi / 2 - sici(k_max * d)[0]) / np.pi)
    return 0.0


def _sleeper_side_tail(track: Track, k_max: float, offset: float, quantity: str, speed: float) -> float:
    """The Timoshenko rail's wavenumbers beyond ``k_max`` [rad/m] in a sleeper-side quantity, ``(1/pi) int_k_max^inf
    Re(f(k) exp(i k d)) dk`` of the constant load's integrand f (:func:`moving_frame_response`; w = -k V) by
    quadrature: the rail's 1 / (kGA k^2) decays too slowly to leave out (2e-4 of the pad's force at 300 rad/m), and
    the sleeper follows it by Kp / (Kp + Ks) only where its inertia lets it (at rest all of it, at 120 km/h above
    some 20 rad/m hardly), which no closed form of one term holds."""
    from scipy.integrate import quad

    kb, cb = track.ballast_stiffness, track.ballast_damping

    def f(k: float) -> complex:
        w = -k * speed
        kp, ks = support_stiffnesses(track, w)
        share = {"sleeper_displacement": kp, "pad_force": kp * ks, "ballast_force": (kb + 1j * w * cb) * kp}[quantity]
        return complex(share / (kp + ks) / dynamic_stiffness(track, k, w))

    d = abs(offset)
    if d < 1e-9:  # at the load, or at one side of it (the points' tables read each side apart)
        mean = float(quad(lambda k: f(k).real, k_max, np.inf, limit=200)[0] / np.pi)
        if offset == 0.0:
            return mean
        # a side's limit: where Im f falls as c / k (the pad's force at speed, which jumps at the load), the
        # sine's part tends to -sign(d) c (pi / 2) / pi, half the jump, which the mean leaves out
        big = 1e7 * k_max
        return mean - float(np.sign(offset)) * 0.5 * big * f(big).imag
    side = np.sign(offset)  # Re(f e^(i k d)) = Re f cos(k d) - Im f sin(k d), each by Fourier quadrature
    cos_part = quad(lambda k: f(k).real, k_max, np.inf, weight="cos", wvar=d, limlst=100)[0]
    sin_part = quad(lambda k: f(k).imag, k_max, np.inf, weight="sin", wvar=d, limlst=100)[0]
    return float((cos_part - side * sin_part) / np.pi)


def pad_rate_beyond_k_max(track: Track, k_max: float, speed: float) -> float:
    """The pad's force under the load per unit rate of the force [N/m / (N/s)] that the Timoshenko rail's
    wavenumbers beyond ``k_max`` [rad/m] carry: ``(1/pi) int_k_max^inf Re(cp (Ks / (Kp + Ks))^2 / D) dk``, the
    derivative of the pad's share ``Kp Ks / (Kp + Ks)`` with the load's frequency through Kp's ``i Omega cp`` (w =
    -k V); 1.5 % of the pad's force at 3 kHz were it left out."""
    from scipy.integrate import quad

    def f(k: float) -> float:
        w = -k * speed
        kp, ks = support_stiffnesses(track, w)
        return float((track.pad_damping * (ks / (kp + ks)) ** 2 / dynamic_stiffness(track, k, w)).real)

    return float(quad(f, k_max, np.inf, limit=200)[0] / np.pi)


def track_green_function(
    track: Track, speed: float, settings: SolverSettings, offset: float = 0.0, quantity: str = "displacement"
) -> GreenFunction:
    """The track Green's function for these solver settings (dt, ``solver.memory``, the wavenumber integral's
    nodes and upper end), under the load (``offset`` 0) or ``offset`` [m] ahead of it, of the rail's
    displacement or bending moment (``quantity``)."""
    return green_function(track, speed, settings.dt, settings.memory, n_nodes=settings.wavenumbers,
                          k_max=settings.max_wavenumber, offset=offset, quantity=quantity)  # fmt: skip

"""Out-of-round wheels: the radial profile of a wheel with flats, and the path of its centre on a rigid rail.

A wheel of nominal radius R is described by its radial deviation ``delta(phi) >= 0`` [m] (material missing)
against the angle phi on the wheel [rad], so that its surface is ``rho(phi) = R - delta(phi)``. Rolled by
the angle theta over a rigid straight rail, the point at phi lies ``rho(phi) cos(phi - theta)`` below the
centre, and the wheel rests on whichever point is lowest, so the centre stands at

    h(theta) = max_phi rho(phi) cos(phi - theta)

above the rail. Two inputs to the contact follow from a profile (issue 14):

* ``raw``: the radial deviation at the nominal contact point, ``r = delta(theta)`` (the seed paper's input,
  Eqs. 12-13: the profile fed straight in);
* ``trajectory``: the drop of the wheel centre, ``r = R - h(theta)`` (Pieringer, Kropp & Nielsen, Wear 2014;
  Wu & Thompson, JSV 2002): where the profile is concave or has edges, the wheel does not follow it.

The centre is taken to advance by ``R theta`` (the nominal rolling), also while it pivots on an edge; the
exact horizontal motion of a pivot differs from it by less than ``R (psi - sin psi)`` ~ ``R psi^3 / 6`` for a
pivot through psi (2e-5 m for a 60 mm flat on R = 0.5 m, over 60 mm of rolling), a shift of the path in time, not of
its height. Since the lowest point is at least as low as the nominal one, ``trajectory <= raw`` everywhere.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError
from ..params.geometry import chord_sagitta
from ..params.parameters import AnyFlat, Flat, NewFlat, ProfileFlat, RoundedFlat
from .flat import flat_profile
from .passages import Passages

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class WheelProfile:
    """A wheel's radial deviation sampled around it.

    Attributes
    ----------
    radius : nominal radius R [m]
    phi : sample angles, increasing, within one turn (the last may close it, at phi[0] + 2 pi) [rad]
    delta : radial deviation at each angle, ``>= 0`` [m]; linear between samples, zero outside the
        sampled defects (where two neighbouring samples are zero the wheel is intact between them)
    """

    radius: float
    phi: FloatArray
    delta: FloatArray

    def __post_init__(self) -> None:
        phi = np.asarray(self.phi, dtype=float)
        delta = np.asarray(self.delta, dtype=float)
        if phi.ndim != 1 or phi.shape != delta.shape or phi.size < 2:
            raise ParameterError(f"wheel profile: {phi.size} angles and {delta.size} deviations, expected equal >= 2")
        if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(delta))):
            raise ParameterError("wheel profile: angles and deviations must be finite")
        if np.any(np.diff(phi) <= 0) or phi[-1] - phi[0] > 2 * math.pi:
            raise ParameterError("wheel profile: the angles must increase, within one turn of the wheel")
        if delta[0] != 0.0 or delta[-1] != 0.0:
            raise ParameterError(
                "wheel profile: it must begin and end on the intact wheel (delta = 0), so that every defect "
                "has its two edges"
            )
        if np.any(delta < 0) or np.max(delta) >= self.radius:
            raise ParameterError(
                f"wheel profile: the radial deviation must lie in [0, R) = [0, {self.radius * 1e3:g}) mm, not "
                f"[{np.min(delta) * 1e3:g}, {np.max(delta) * 1e3:g}] mm"
            )
        object.__setattr__(self, "phi", phi)
        object.__setattr__(self, "delta", delta)

    def raw_path(self, theta: ArrayLike) -> FloatArray:
        """The ``raw`` input: the radial deviation at the nominal contact point, delta(theta) [m] (periodic;
        linear between samples, zero on the intact wheel)."""
        th = np.asarray(theta, dtype=float)
        x = np.mod(th - self.phi[0], 2 * math.pi) + self.phi[0]
        return np.interp(x, self.phi, self.delta, left=0.0, right=0.0)

    def defects(self) -> list[tuple[float, float]]:
        """The defects as angle intervals (a, b) [rad]: the intact samples on either side of each run of
        samples with delta > 0."""
        defect = self.delta > 0.0
        out = []
        k, n = 0, defect.size
        while k < n:
            if defect[k]:
                start = k
                while k < n and defect[k]:
                    k += 1
                out.append((float(self.phi[start - 1]), float(self.phi[k])))
            k += 1
        return out

    def centre_path(self, theta: ArrayLike) -> FloatArray:
        """The ``trajectory`` input: the drop ``R - h(theta)`` of the centre on a rigid straight rail [m].

        The centre's height is the support of the wheel's surface in the downward direction,
        ``h = max over phi of rho(phi) cos(phi - theta)`` with ``rho = R - delta`` and delta linear in phi
        between samples, as :meth:`raw_path` reads it. On the intact wheel h = R (r = 0). Within a defect
        (a, b) the candidates are the intact circle's nearest point ``R cos(min(theta - a, b - theta))``
        (an edge where the wheel pivots) and, on each sampled segment within reach, the stationary point
        of ``rho cos(phi - theta)``: ``tan(phi - theta) = rho' / rho``, clipped to the segment.
        """
        th = np.asarray(theta, dtype=float)
        R, phi, delta = self.radius, self.phi, self.delta
        x = np.mod(th - phi[0], 2 * math.pi) + phi[0]  # theta within the turn the samples lie in
        out = np.zeros(x.shape)
        worst = float(np.max(delta))
        if worst == 0.0:
            return out
        # a point further than `reach` from theta lies above the lowest possible centre, R - worst
        reach = math.acos((R - worst) / R)
        rho = R - delta
        slope = np.diff(rho) / np.diff(phi)  # rho' on each segment
        step = np.diff(phi)
        defect = (delta[:-1] > 0.0) | (delta[1:] > 0.0)  # segments off the intact circle
        px, py = rho * np.cos(phi), rho * np.sin(phi)  # the samples in the wheel's frame
        for a, b in self.defects():
            rows = np.flatnonzero((x > a) & (x < b))
            for chunk in range(0, rows.size, _ROWS):  # bounded memory for a long defect sampled finely
                at_rows = rows[chunk : chunk + _ROWS]
                out[at_rows] = self._drop(x[at_rows], a, b, reach, rho, slope, step, defect, px, py)
        return out

    def _drop(self, t: FloatArray, a: float, b: float, reach: float, rho: FloatArray, slope: FloatArray,
              step: FloatArray, defect: NDArray[np.bool_], px: FloatArray, py: FloatArray) -> FloatArray:  # fmt: skip
        """The centre's drop at the angles t within the defect (a, b) [m] (:meth:`centre_path`)."""
        R, phi = self.radius, self.phi
        ct, st = np.cos(t)[:, None], np.sin(t)[:, None]
        h = R * np.cos(np.minimum(t - a, b - t))  # the intact circle's nearest point
        # the segments within reach, on this turn or across 0 / 2 pi (the surface is periodic)
        near = np.zeros(defect.shape, dtype=bool)
        for turn in (-2 * math.pi, 0.0, 2 * math.pi):
            near |= (phi[1:] + turn >= a - reach) & (phi[:-1] + turn <= b + reach)
        seg = np.flatnonzero(defect & near)
        # each segment's ends, rho cos(phi - theta): their best is the surface's to within the segment's
        # bulge, max|g''| dphi^2 / 8 with |g''| <= 2|rho'| + R
        ends = np.maximum(ct * px[seg] + st * py[seg], ct * px[seg + 1] + st * py[seg + 1])
        h = np.maximum(h, ends.max(axis=1))
        bulge = (2.0 * np.abs(slope[seg]) + R) * step[seg] ** 2 / 8.0
        row, col = np.nonzero(ends >= h[:, None] - bulge[None, :])  # segments that may hold the top
        j = seg[col]
        p0, r0, s = phi[j], rho[j], slope[j]
        tj = t[row] + 2 * math.pi * np.round((p0 - t[row]) / (2 * math.pi))  # theta on the segment's turn
        u = np.zeros(tj.shape)
        for _ in range(3):  # u = atan(rho' / rho(theta + u)): contracts by (rho'/rho)^2 per pass
            u = np.arctan(s / (r0 + s * (tj + u - p0)))
        at = np.clip(tj + u, p0, phi[j + 1])  # the segment's highest point below the centre
        np.maximum.at(h, row, (r0 + s * (at - p0)) * np.cos(at - tj))
        return R - h


def cosine_flat_profile(radius: float, depth: float, length: float, centre: float = math.pi,
                        samples: int = 401) -> WheelProfile:  # fmt: skip
    """The seed paper's flat, Eq. (12): ``delta = e/2 (1 - cos(2 pi s / 2l))`` over the arc s in [0, 2l],
    centred at the angle ``centre`` [rad] (pi: met at half a revolution, as Eqs. 13-15 have it)."""
    s = np.linspace(0.0, length, samples)
    delta = flat_profile(s, Flat(depth=depth, length=length))  # Eq. (12)
    return WheelProfile(radius, centre + (s - 0.5 * length) / radius, delta)


def new_flat_profile(radius: float, length: float, centre: float = math.pi, samples: int = 401) -> WheelProfile:
    """A new flat: the chord of length L cut from the wheel circle, ``delta = R - (R - d) / cos(psi)`` for
    ``|psi| <= psi0 = asin(L / 2R)`` from its centre, with d the sagitta (:func:`chord_sagitta`)."""
    d = chord_sagitta(radius, length)
    psi0 = math.asin(0.5 * length / radius)
    psi = np.linspace(-psi0, psi0, samples)
    delta = np.maximum(radius - (radius - d) / np.cos(psi), 0.0)
    delta[[0, -1]] = 0.0  # the edges lie on the circle
    return WheelProfile(radius, centre + psi, delta)


def new_flat_centre_path(radius: float, length: float, beta: ArrayLike) -> FloatArray:
    """Closed form of the centre's drop over a new flat, beta the angle of the flat's centre from the
    downward vertical [rad]: the wheel pivots on the edge nearer the rail, ``R (1 - cos(psi0 - |beta|))``
    for ``|beta| <= psi0``, and the face carries it only at beta = 0, where the drop is the sagitta [m]."""
    b = np.abs(np.asarray(beta, dtype=float))
    psi0 = math.asin(0.5 * length / radius)
    return np.where(b <= psi0, radius * (1.0 - np.cos(psi0 - np.minimum(b, psi0))), 0.0)


#: angles of the centre path evaluated together: bounds the work arrays (angles x segments in reach)
_ROWS = 256
#: samples of a built-in flat's profile; the trajectory over a sampled profile converges at second order in
#: their spacing (max|delta''| dphi^2 / 8: about 1 nm for the paper's 0.4 mm flat, the size of the error of the
#: march's linear interpolation between system.PATH_SAMPLES samples of the path, which is as fine)
PROFILE_SAMPLES = 1001


def flat_profile_of(flat: AnyFlat, wheel_radius: float) -> WheelProfile:
    """The wheel profile of a flat of any shape, centred at its angle (``flat.angle`` [rad])."""
    if isinstance(flat, ProfileFlat):  # closed at 2 pi, where it is at 0 again
        return WheelProfile(wheel_radius, np.r_[flat.angles, 2 * math.pi], np.r_[flat.depths, 0.0])
    if isinstance(flat, NewFlat):
        return new_flat_profile(wheel_radius, flat.length, flat.angle, PROFILE_SAMPLES)
    return cosine_flat_profile(wheel_radius, flat.depth, flat.length, flat.angle, PROFILE_SAMPLES)


def wheel_profile_of(flats: tuple[AnyFlat, ...], wheel_radius: float) -> WheelProfile:
    """The profile of a wheel with several flats, each at its own angle; flats that overlap are refused (their
    depths would not simply add)."""
    parts = sorted((flat_window(f, wheel_radius), i) for i, f in enumerate(flats))
    for ((_, b), i), ((a2, _), j) in zip(parts, parts[1:], strict=False):
        if a2 <= b:
            raise ParameterError(
                f"flats {i + 1} and {j + 1} overlap on the wheel (the first ends at {math.degrees(b):.4g} deg, the "
                f"second begins at {math.degrees(a2):.4g} deg): move one (flat.angle [rad]) or describe both as one "
                "measured profile"
            )
    profiles = [flat_profile_of(flats[i], wheel_radius) for _, i in parts]
    if len(profiles) == 1:
        return profiles[0]
    phi = np.concatenate([p.phi for p in profiles])
    delta = np.concatenate([p.delta for p in profiles])
    return WheelProfile(wheel_radius, phi, delta)


def flat_window(flat: AnyFlat, wheel_radius: float) -> tuple[float, float]:
    """Where the flat lies on the wheel, (a, b) [rad] of rotation from the start: the arc it spans about its
    angle, or for a measured profile its deepest defect."""
    if isinstance(flat, ProfileFlat):  # the defect that holds the deepest sample
        p = flat_profile_of(flat, wheel_radius)
        deepest = p.phi[int(np.argmax(p.delta))]
        return next((a, b) for a, b in p.defects() if a < deepest < b)
    half = 0.5 * flat_arc(flat, wheel_radius) / wheel_radius
    return flat.angle - half, flat.angle + half


def flat_passages(flat: AnyFlat, wheel_radius: float, revolutions: float) -> Passages:
    """The flat's passages in a window of ``revolutions`` [rev] (Eqs. 14-15 about the flat's angle)."""
    a, b = flat_window(flat, wheel_radius)
    return Passages.of(wheel_radius, (b - a) * wheel_radius, revolutions, centre=0.5 * (a + b) / (2 * math.pi))


def flat_arc(flat: AnyFlat, wheel_radius: float) -> float:
    """The length of wheel circumference the flat spans [m]: 2l for the paper's flat (Eq. 12 is written along
    the circumference) and the rounded one, the arc ``2 R asin(L / 2R)`` over a chord L, the deepest defect's
    arc for a measured profile."""
    if isinstance(flat, NewFlat):
        return 2 * wheel_radius * math.asin(0.5 * flat.length / wheel_radius)
    if isinstance(flat, ProfileFlat):
        a, b = flat_window(flat, wheel_radius)
        return (b - a) * wheel_radius
    return flat.length


def flat_depth(flat: AnyFlat, wheel_radius: float) -> float:
    """The flat's largest radial deviation [m]: e or d, the chord's sagitta, a profile's deepest sample."""
    if isinstance(flat, NewFlat):
        return chord_sagitta(wheel_radius, flat.length)
    if isinstance(flat, ProfileFlat):
        return max(flat.depths)
    return flat.depth


def describe_flat(flat: AnyFlat, wheel_radius: float) -> str:
    """The flat in words, in mm (for summaries and plot titles)."""
    angle = getattr(flat, "angle", math.pi)
    at = "" if angle == math.pi else f" at {math.degrees(angle):.4g} deg"
    if isinstance(flat, ProfileFlat):
        n = len(flat_profile_of(flat, wheel_radius).defects())
        return (f"measured profile {flat.source or '(arrays)'} ({n} defect(s), deepest "
                f"{flat_depth(flat, wheel_radius) * 1e3:.3g} mm), {flat.input} input")  # fmt: skip
    if isinstance(flat, NewFlat):
        depth = flat_depth(flat, wheel_radius)
        return f"new flat {flat.length * 1e3:g} mm long ({depth * 1e3:.3g} mm deep, a chord){at}, {flat.input} input"
    if isinstance(flat, RoundedFlat):
        return f"rounded flat {flat.depth * 1e3:g} mm deep x {flat.length * 1e3:g} mm long{at}, {flat.input} input"
    return f"cosine flat {flat.depth * 1e3:g} mm deep x {flat.length * 1e3:g} mm long{at}, {flat.input} input"

"""Out-of-round wheels against closed forms: the chord flat's depth and centre path, the paper's flat as a
profile, and what a rolling wheel can and cannot follow (issue 14, item 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelflat import Flat, ParameterError
from wheelflat.inputs.flat import flat_excitation
from wheelflat.inputs.wheel_profile import (
    WheelProfile,
    chord_sagitta,
    cosine_flat_profile,
    new_flat_centre_path,
    new_flat_profile,
)

R = 0.5  # the Esx wheel [m]


@pytest.mark.parametrize("length", [0.02, 0.06, 0.1, 0.25])
def test_new_flat_depth_is_the_sagitta_of_its_chord(length):
    # the sagitta R - sqrt(R^2 - l^2), l = L/2; for small L it tends to L^2 / 8R with the relative
    # correction (l/R)^2 / 4 (and smaller terms) of its series
    d = chord_sagitta(R, length)
    half = 0.5 * length
    assert (R - d) ** 2 + half**2 == pytest.approx(R**2, rel=1e-14)
    assert d == pytest.approx(length**2 / (8 * R), rel=0.3 * (half / R) ** 2)
    assert new_flat_profile(R, length).delta.max() == pytest.approx(d, rel=1e-12)


@pytest.mark.parametrize("samples", [11, 201, 2001])
@pytest.mark.parametrize("length", [0.04, 0.06, 0.1])
def test_new_flat_centre_path_pivots_on_its_edges(length, samples):
    # on a rigid straight rail the wheel pivots on the leading edge, then on the trailing one: the centre
    # drops R (1 - cos(psi0 - |beta|)), a V with its vertex, the sagitta, where the face is level. The
    # sampled chord, delta linear in phi between samples, bulges out of the chord by at most
    # max|delta''| dpsi^2 / 8 (delta = R - (R - d) sec psi); the support of a surface moves by no more than
    # the surface, so the numerical path is within that bound of the closed form: second order in dpsi
    p = new_flat_profile(R, length, samples=samples)
    psi0 = math.asin(0.5 * length / R)
    d = chord_sagitta(R, length)
    sec = 1.0 / math.cos(psi0)
    bound = (R - d) * (sec * math.tan(psi0) ** 2 + sec**3) * (2 * psi0 / (samples - 1)) ** 2 / 8
    beta = np.linspace(-1.5 * psi0, 1.5 * psi0, 3001)
    path = p.centre_path(math.pi + beta)
    err = np.max(np.abs(path - new_flat_centre_path(R, length, beta)))
    assert err <= bound * (1 + 1e-6)
    assert err >= 0.5 * bound  # the bound is the error itself, not a loose cover: the rate is second order
    assert path.max() == pytest.approx(d, abs=bound)
    # pivoting, the drop grows linearly away from the vertex: slope R sin(psi0) ~ L/2 per radian
    i = np.argmin(np.abs(beta - 0.5 * psi0))
    slope = (path[i + 1] - path[i - 1]) / (beta[i + 1] - beta[i - 1])
    assert slope == pytest.approx(-R * math.sin(0.5 * psi0), rel=1e-3)


def test_a_coarsely_sampled_intact_wheel_has_no_facets():
    # delta = 0 at sparse samples is the circle itself, not the polygon through them: the centre path is zero
    # (the failure hypothesis found: a path over sample points and edges only read a 0.1 rad facet, 0.6 mm)
    p = WheelProfile(R, 3.0 + np.linspace(-0.25, 0.25, 5), np.array([0.0, 0.0, 0.0, 1e-165, 0.0]))
    th = 3.0 + np.linspace(-0.05, 0.3, 701)
    assert np.max(p.centre_path(th)) <= 1e-15


def test_the_paper_flat_as_a_profile_gives_eq_12_as_its_raw_input():
    # Eq. (12)-(13) of the seed paper sampled on the wheel: the raw input is the profile itself, to the
    # linear interpolation's error between samples, (e/2) (2 pi / 2l)^2 ds^2 / 8 at most
    flat = Flat(depth=0.4e-3, length=0.06)
    samples = 801
    p = cosine_flat_profile(R, flat.depth, flat.length, samples=samples)
    x = np.linspace(0.0, 2 * math.pi * R, 200_001)  # rolled distance over one turn [m]
    paper = flat_excitation(x, 1.0, R, flat)  # V = 1 m/s: t [s] equals x [m]
    ds = flat.length / (samples - 1)
    bound = 0.5 * flat.depth * (2 * math.pi / flat.length) ** 2 * ds**2 / 8
    assert np.max(np.abs(p.raw_path(x / R) - paper)) <= bound * 1.001


@pytest.mark.parametrize("depth_mm", [0.1, 0.2, 0.3, 0.6, 1.0])
def test_the_wheel_reaches_the_bottom_of_a_cosine_flat_only_where_the_dip_is_gentler_than_the_wheel(depth_mm):
    # at the flat's centre the surface rho = R - delta bends back inwards when the dip's curvature
    # (e/2)(2 pi / 2l)^2 exceeds the wheel's, rho / R^2 (the curvature of rho(phi) in polar coordinates,
    # (rho - rho'') / rho^2 with rho'' = R^2 delta''): then the wheel bridges the bottom and the centre drops
    # less than e; otherwise the bottom carries it and the drop is e
    e, L = depth_mm * 1e-3, 0.06
    p = cosine_flat_profile(R, e, L, samples=4001)
    beta = np.linspace(-0.02, 0.02, 2001)
    drop = p.centre_path(math.pi + beta).max()
    gentle = 0.5 * e * (2 * math.pi / L) ** 2 < (R - e) / R**2
    # (R - e) / R^2 is about 2.0 /m for the Esx wheel, the dip's curvature 1.1 /m per 0.2 mm at 2l = 60 mm
    assert gentle == (depth_mm <= 0.3)
    if gentle:
        assert drop == pytest.approx(e, rel=1e-6)
    else:
        assert drop < 0.95 * e


def test_an_intact_wheel_rolls_without_a_drop():
    p = WheelProfile(R, np.linspace(0.0, 6.0, 50), np.zeros(50))
    assert np.all(p.centre_path(np.linspace(-10, 10, 1000)) == 0.0)
    assert np.all(p.raw_path(np.linspace(-10, 10, 1000)) == 0.0)


@settings(max_examples=40, deadline=None)
@given(
    depths=st.lists(st.floats(0.0, 2e-3), min_size=3, max_size=40),
    span=st.floats(0.005, 0.3),
    theta=st.floats(-7.0, 7.0),
)
def test_the_centre_never_drops_below_the_nominal_point(depths, span, theta):
    # the lowest point of the wheel is at least as low as the one below the centre: trajectory <= raw,
    # for any profile; and the drop is never negative (the wheel stands on its intact circle at most)
    delta = np.array([0.0, *depths, 0.0])
    phi = 3.0 + np.linspace(-0.5, 0.5, delta.size) * span / R
    p = WheelProfile(R, phi, delta)
    th = theta + np.linspace(-0.05, 0.05, 101)
    traj, raw = p.centre_path(th), p.raw_path(th)
    assert np.all(traj <= raw + 1e-15)
    assert np.all(traj >= -1e-15)


@pytest.mark.parametrize("seed", range(6))
def test_the_centre_path_is_the_support_of_the_densely_sampled_surface(seed):
    # the truth by brute force: the surface rho = R - delta (delta linear in phi) at 4000 points per segment,
    # h = max rho cos(phi - theta), and the intact circle's support in closed form, R cos(distance to the
    # arc). Sampling only misses the top, by at most the bulge of its sub-segments, (2|rho'| + R) ds^2 / 8:
    # our drop is below the brute force's, by no more than that
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 12))
    delta = np.r_[0.0, rng.uniform(0.0, 2e-3, n) * (rng.random(n) < 0.8), 0.0]
    phi = 3.0 + np.linspace(-0.5, 0.5, delta.size) * rng.uniform(0.01, 0.3) / R
    p = WheelProfile(R, phi, delta)
    th = 3.0 + np.linspace(-0.35, 0.35, 141)
    dense = np.linspace(phi[0], phi[-1], 4000 * (delta.size - 1) + 1)
    rho = R - np.interp(dense, phi, delta)
    h = np.max(rho[None, :] * np.cos(dense[None, :] - th[:, None]), axis=1)
    off = np.minimum(np.mod(th - phi[-1], 2 * math.pi), np.mod(phi[0] - th, 2 * math.pi))
    on_arc = np.mod(th - phi[-1], 2 * math.pi) <= 2 * math.pi - (phi[-1] - phi[0])
    h = np.maximum(h, R * np.cos(np.where(on_arc, 0.0, off)))
    ds = np.diff(phi).max() / 4000
    bound = (2 * np.max(np.abs(np.diff(delta) / np.diff(phi))) + R) * ds**2 / 8
    miss = (R - h) - p.centre_path(th)
    assert np.all(miss >= -1e-15)
    assert np.all(miss <= bound + 1e-15)


@pytest.mark.parametrize(
    "phi, delta, needle",
    [
        ([0.0, 1.0, 2.0], [0.0, 1e-3], "expected equal"),
        ([0.0, 2.0, 1.0], [0.0, 1e-3, 0.0], "increase"),
        ([0.0, 1.0, 7.0], [0.0, 1e-3, 0.0], "within one turn"),
        ([0.0, 1.0, 2.0], [1e-3, 1e-3, 0.0], "begin and end on the intact wheel"),
        ([0.0, 1.0, 2.0], [0.0, -1e-3, 0.0], "radial deviation must lie in"),
        ([0.0, 1.0, 2.0], [0.0, float("nan"), 0.0], "finite"),
    ],
)
def test_a_bad_profile_is_refused_in_one_line(phi, delta, needle):
    with pytest.raises(ParameterError, match=needle) as e:
        WheelProfile(R, np.array(phi), np.array(delta))
    assert "\n" not in str(e.value)


def test_a_chord_longer_than_the_wheel_is_refused():
    with pytest.raises(ParameterError, match="shorter than the wheel's diameter"):
        chord_sagitta(R, 1.0)

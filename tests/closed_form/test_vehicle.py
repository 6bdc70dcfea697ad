"""The stick-slip suspension against exact Coulomb solutions."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from wheelflat.model.vehicle import Vehicle, VehicleState, forces, quarter_wagon, step


def free_oscillation(model: Vehicle, u0: float, dt: float, t_end: float):
    """Integrate the wagon with dQ = 0 (wheel unloaded) from rest with spring deflection u0."""
    s = VehicleState.at_rest(model, z=[u0, 0.0])
    forces(model, s)
    n = int(t_end / dt)
    u = np.empty(n + 1)
    v = np.empty(n + 1)
    stuck = np.empty(n + 1, dtype=bool)
    u[0], v[0], stuck[0] = u0, 0.0, s.stuck[0]
    for i in range(1, n + 1):
        step(model, s, dt, lambda zw: [0.0])
        u[i], v[i], stuck[i] = s.z[0] - s.z[1], s.v[0] - s.v[1], s.stuck[0]
    return u, v, stuck


def exact_turning_points(model: Vehicle, u0: float):
    """Exact rest points and half-periods of the friction oscillator with load-dependent friction.

    With the wheel unloaded, the relative coordinate u = zc - zw obeys mu_r u'' = -k u + Ff with the
    reduced mass mu_r = Mc Mw / (Mc + Mw) and Ff = -mu (Mc g + k u) sgn(u'). Each half-cycle is an
    undamped oscillation about a shifted centre:
        u' < 0: centre c- = +mu Mc g / (k (1 - mu)), omega- = sqrt(k (1 - mu) / mu_r)
        u' > 0: centre c+ = -mu Mc g / (k (1 + mu)), omega+ = sqrt(k (1 + mu) / mu_r)
    so the rest points follow u_{n+1} = 2 c - u_n until one falls inside [c+, c-], where it sticks.
    (For k|u| << Mc g the decay per full cycle tends to the textbook 4 F / k, F = mu Mc g.)
    """
    mu, k, W = model.mu_kinetic[0], model.stiffness[0], model.preload[0]
    mc, mw = model.mass
    mu_r = mc * mw / (mc + mw)
    c_minus, c_plus = mu * W / (k * (1 - mu)), -mu * W / (k * (1 + mu))
    w_minus, w_plus = math.sqrt(k * (1 - mu) / mu_r), math.sqrt(k * (1 + mu) / mu_r)
    points, times, t, u = [u0], [0.0], 0.0, u0
    while not (c_plus <= u <= c_minus):
        if u > c_minus:
            u, t = 2 * c_minus - u, t + math.pi / w_minus
        else:
            u, t = 2 * c_plus - u, t + math.pi / w_plus
        points.append(u)
        times.append(t)
    return np.array(points), np.array(times)


@pytest.fixture
def model(loaded):
    # mu_s = mu_c: the exact solution has no band between the two coefficients. Loaded wagon: the
    # normal load Mc g + k u stays positive for u > -36 mm, so the exact solution needs no clamp.
    return quarter_wagon(loaded.replace(friction_static=0.33, friction_kinetic=0.33))


def test_friction_damped_free_vibration_matches_exact_coulomb_solution(model):
    u0, dt = 0.065, 1e-5
    points, times = exact_turning_points(model, u0)
    assert len(points) == 3  # two half-cycles, then it sticks
    assert points.min() > -model.preload[0] / model.stiffness[0]
    u, v, stuck = free_oscillation(model, u0, dt, times[-1] + 0.05)
    rest = np.nonzero((v[1:] * v[:-1] < 0) | (stuck[1:] & ~stuck[:-1]))[0] + 1
    # rest points: velocity Verlet errs by O(dt^2); at dt = 1e-5 s and omega ~ 100 rad/s the phase
    # error is ~1e-7 of a half-period, so 1e-5 m on 2 cm amplitudes is ample and still ~1000 x tighter
    # than the 20-40 mm change per half-cycle.
    t = np.arange(u.size) * dt
    got = [u0] + [u[i] for i in rest[: len(points) - 1]]
    assert np.allclose(got, points, atol=2e-6)
    assert np.allclose(t[rest[: len(points) - 1]], times[1:], atol=3 * dt)
    assert stuck[-1] and u[-1] == pytest.approx(points[-1], abs=2e-6)
    # once stuck it stays stuck with a constant spring deflection
    last = rest[len(points) - 2]
    assert np.all(stuck[last + 1 :]) and np.ptp(u[last + 1 :]) < 1e-12


def test_locked_suspension_moves_as_one_mass(loaded):
    # A constant dynamic contact force F below the stick limit: both bodies move as Mc + Mw,
    # z = -F t^2 / (2 (Mc + Mw)); velocity Verlet is exact for constant acceleration.
    model = quarter_wagon(loaded)
    total = model.mass.sum()
    F, dt, n = 20e3, 1e-5, 2000
    s = VehicleState.at_rest(model, dQ=[F])
    forces(model, s)  # the force acts from t = 0
    for _ in range(n):
        step(model, s, dt, lambda zw: [F])
    t = n * dt
    assert s.stuck[0]
    assert s.z[0] == pytest.approx(-F * t**2 / (2 * total), rel=1e-12)
    assert s.z[1] == s.z[0] and s.v[1] == s.v[0]


@pytest.mark.parametrize("factor, sticks", [(0.999, True), (1.001, False)])
def test_stick_limit_is_mu_times_suspension_load(loaded, factor, sticks):
    # Stuck, the demand is Mc F / (Mc + Mw) (u = 0); it breaks loose when that exceeds
    # max(mu_s, mu_c) Mc g, i.e. for F > mu (Mc + Mw) g.
    model = quarter_wagon(loaded)
    F = factor * max(loaded.friction_static, loaded.friction_kinetic) * loaded.gravity * model.mass.sum()
    s = VehicleState.at_rest(model)
    broke = [step(model, s, 1e-5, lambda zw: [F]) for _ in range(100)]
    assert s.stuck[0] is sticks
    assert sum(broke) == (0 if sticks else 1)


def test_mu_static_below_kinetic_is_warned_about(loaded, track):
    # docs/paper.md note 6: a pair the user sets is warned about; the presets' printed pair is documented in
    # their source instead (tests/cli/test_interfaces.py)
    from wheelflat.model.system import check_run
    from wheelflat.params.parameters import Contact, Flat, SolverSettings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_run(loaded.replace(friction_static=0.25), track, Contact(), Flat(), 33.3, SolverSettings())
    assert any("friction_static = 0.25 is below" in str(w.message) for w in caught)

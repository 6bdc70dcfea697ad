"""The link law (issue 15, item 2): dry friction through a series stiffness, the three-parameter model of the
UIC double-link / leaf-spring suspension.

Truths: the closed form of the three-parameter model's hysteresis loop under a slow imposed deflection,
and its rigid limit (series stiffness to infinity), the paper's Coulomb element.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import wheelflat
from wheelflat import presets
from wheelflat.model.vehicle import VehicleState, commit_sliders, forces, quarter_wagon
from wheelflat.params.parameters import ParameterError


def _loop_closed_form(u: np.ndarray, descending: np.ndarray, U: float, ks: float, mu: float, W: float, k: float):
    """The friction element's resisting force G = -Ff [N] on a cycle u = U sin(.) after the first quarter:
    from a turning point the slider sticks (slope k_s) until |G| reaches the load-dependent limit
    mu N(u) = mu (W + k u), then slides on it. The switch points solve the stick line = the limit line."""
    g = np.empty_like(u)
    down = (ks * U - 2 * mu * W - mu * k * U) / (ks + mu * k)  # from G(U) = mu N(U) down to -mu N(u)
    up = (2 * mu * W - mu * k * U - ks * U) / (ks - mu * k)  # from G(-U) = -mu N(-U) up to +mu N(u)
    for j, (x, d) in enumerate(zip(u, descending, strict=True)):
        if d:
            g[j] = mu * (W + k * U) - ks * (U - x) if x >= down else -mu * (W + k * x)
        else:
            g[j] = -mu * (W - k * U) + ks * (x + U) if x <= up else mu * (W + k * x)
    return g


def test_slow_deflection_traces_the_three_parameter_hysteresis_loop():
    # the quarter wagon's element deflected slowly (the carbody held, the wheel moved, u = zc - zw =
    # U sin(theta)) through Vehicle's own forces and slider commits: the friction force follows the closed-form
    # loop with its load-dependent limits, to rounding (the return mapping is exact for a piecewise-linear
    # law, sample by sample), and the loop's area is the energy the slider dissipates
    mu, ks = 0.33, 2.0e7
    w = presets.wagon("esx-loaded").replace(friction_static=mu, suspension="link", friction_series_stiffness=ks)
    veh = quarter_wagon(w)
    W, k = w.carbody_mass * w.gravity, w.suspension_stiffness
    U = 5 * mu * W / ks  # five times the stick deflection: the slider slides over most of the cycle
    theta = np.linspace(0.0, 2.5 * 2 * math.pi, 20001)
    u = U * np.sin(theta)
    s = VehicleState.at_rest(veh)
    g = np.empty_like(u)
    for j, x in enumerate(u):
        s.z = [0.0, -x]
        forces(veh, s)
        commit_sliders(veh, s)
        g[j] = -s.friction[0]
    after = theta >= 0.5 * math.pi  # the loop, after the first quarter from rest
    descending = np.cos(theta) < 0
    want = _loop_closed_form(u[after], descending[after], U, ks, mu, W, k)
    assert np.max(np.abs(g[after] - want)) < 1e-9 * mu * W
    # the energy one cycle dissipates, the loop's area: the closed form's integral, to the trapezoid rule's
    # error on 8000 samples a cycle (1e-8 measured); with a constant load it would be 4 mu W (U - mu W / k_s)
    # (the slider travels 2 (U - mu W / k_s) each way at the force mu W), which the load's change by k u
    # (+-2 % of W here) moves by 0.7 %
    cycle = (theta >= 0.5 * math.pi) & (theta <= 2.5 * math.pi)
    area = np.trapezoid(g[cycle], u[cycle])
    fine = np.linspace(0.5 * math.pi, 2.5 * math.pi, 400001)
    exact = np.trapezoid(_loop_closed_form(U * np.sin(fine), np.cos(fine) < 0, U, ks, mu, W, k), U * np.sin(fine))
    assert area == pytest.approx(exact, rel=1e-6)
    assert exact == pytest.approx(4 * mu * W * (U - mu * W / ks), rel=0.02)


def test_rigid_limit_is_the_papers_element():
    # the empty wagon, 0.6 mm flat at 60 km/h (slip, loss of contact): as k_s grows the link law's peak force,
    # carbody acceleration and force history tend to the rigid Coulomb element's. Their errors fall as
    # k_s^(-1/2) (measured 2.1-3.2 x per decade from 1e8 to 1e11 N/m): the relative velocity at which a
    # slider sticks goes into its series spring, which moves it by v sqrt(Mw / k_s) before it stops, where
    # the rigid element stops it at once. Tolerance: at least 2x per decade, and the peak within 0.5 % at 1e11
    base = presets.wagon("esx-empty")
    args = {"speed_kmh": 60, "revolutions": 0.6, "flat": wheelflat.Flat(depth=0.6e-3)}
    rigid = wheelflat.simulate(wagon=base, **args)
    errors = []
    for ks in (1e8, 1e9, 1e10, 1e11):
        r = wheelflat.simulate(wagon=base.replace(suspension="link", friction_series_stiffness=ks), **args)
        m, mr = r.metrics, rigid.metrics
        errors.append(
            [
                abs(m["contact_force_max_N"] / mr["contact_force_max_N"] - 1),
                abs(m["carbody_acceleration_max_m_s2"] / mr["carbody_acceleration_max_m_s2"] - 1),
                np.max(np.abs(r.series["Q"] - rigid.series["Q"])) / np.max(rigid.series["Q"]),
            ]
        )
    errors = np.array(errors)
    assert np.all(errors[:-1] > 2 * errors[1:]), errors
    assert errors[-1, 0] < 5e-3


@pytest.mark.parametrize(
    "changes, needle",
    [
        ({"suspension": "link"}, r"wagon.suspension = 'link' needs wagon.friction_series_stiffness"),
        ({"suspension": "link", "friction_series_stiffness": 1e6}, r"= 1e\+06 N/m is below the suspension spring's"),
        ({"friction_series_stiffness": 1e8}, r"is the link law's and does nothing for the paper's rigid element"),
        ({"suspension": "leaf"}, r"wagon.suspension = 'leaf' is not one of 'coulomb'"),
    ],
)
def test_impossible_link_suspensions_are_refused_in_one_line(changes, needle):
    with pytest.raises(ParameterError, match=needle) as e:
        presets.wagon("esx-loaded").replace(**changes)
    assert "\n" not in str(e.value)


def test_a_series_stiffness_too_stiff_for_the_time_step_is_refused():
    w = presets.wagon("esx-loaded").replace(suspension="link", friction_series_stiffness=1e12)
    with pytest.raises(ParameterError, match=r"solver.dt = 1e-05 s is too coarse for wagon.friction_series_stiffness"):
        wheelflat.simulate(wagon=w, revolutions=0.6)
    # and the paper's element keeps its canonical form (no new keys in its cases' digests)
    assert "suspension" not in presets.wagon("esx-loaded").to_dict()

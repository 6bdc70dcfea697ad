"""Wheel-flat geometry (Eqs. 12-15) and contact law (Eqs. 8-11, 18)."""

from __future__ import annotations

import numpy as np
import pytest

from wheelflat.inputs.flat import first_contact_time, flat_excitation, flat_profile
from wheelflat.model.contact import contact_force, linear_stiffness, static_deflection
from wheelflat.params.parameters import Contact, Flat


def test_time_form_equals_profile_form():
    # Eq. (13) is Eq. (12) with x0 = 2 pi R ({xi} - xi-) (docs/paper.md, sign conventions): equal to rounding.
    flat, R, V = Flat(depth=0.4e-3, length=0.08), 0.46, 25.0
    t = np.linspace(0.0, 3 * 2 * np.pi * R / V, 200_001)
    xi = V * t / (2 * np.pi * R)
    x0 = 2 * np.pi * R * ((xi - np.floor(xi)) - 0.5 * (1 - 0.5 * flat.length / (np.pi * R)))
    assert np.allclose(flat_excitation(t, V, R, flat), flat_profile(x0, flat), rtol=0, atol=1e-15)


def test_flat_depth_position_and_period():
    flat, R, V = Flat(), 0.5, 120 / 3.6
    # deepest (r = e) at half a revolution, once per revolution
    t_mid = np.pi * R / V + np.arange(3) * 2 * np.pi * R / V
    assert flat_excitation(t_mid, V, R, flat) == pytest.approx(flat.depth, rel=1e-12)
    t0 = first_contact_time(V, R, flat)
    assert t0 == pytest.approx((np.pi * R - 0.03) / V)
    t = np.linspace(0, 2 * np.pi * R / V, 100_001)
    r = flat_excitation(t, V, R, flat)
    on = t[r > 0]
    assert on.min() >= t0 and on.max() <= t0 + flat.length / V
    assert np.all(r >= 0) and r.max() <= flat.depth


def test_contact_stiffness_of_paper_section_3():
    # Seed paper Sect. 3 prints kH = 1120.44 MN/m for the loaded wagon: Eqs. (9)-(10) with
    # Qo = 100 kN, CH = 11.86e10 N/m^1.5 give it to the printed digits.
    assert linear_stiffness(100e3, Contact()) / 1e6 == pytest.approx(1120.44, abs=0.01)
    # Empty wagon: Qo = 27.5 kN gives 728.6 MN/m; the printed 770.34 MN/m is Qo = 32.5 kN (docs/paper.md, note 2).
    assert linear_stiffness(27.5e3, Contact()) / 1e6 == pytest.approx(728.6, abs=0.1)
    assert linear_stiffness(32.5e3, Contact()) / 1e6 == pytest.approx(770.34, abs=0.01)
    assert linear_stiffness(27.5e3, Contact(law="linear", stiffness=770.34e6)) == 770.34e6


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_contact_force_solves_eq18_with_rail_compliance(law):
    Qo, CH = 100e3, 11.86e10
    kH = linear_stiffness(Qo, Contact())
    delta_o = static_deflection(Qo, CH)
    c = 3e-12
    for d in (-1e-4, 0.0, 0.5 * delta_o, delta_o, 3 * delta_o):
        Q = contact_force(d, c, Qo, law, kH, CH)
        delta = d - c * (Q - Qo)  # the compression with the rail's own response
        if delta <= 0:
            assert Q == 0.0  # Eq. (11): no tension
        else:
            law_Q = kH * delta if law == "linear" else CH * delta**1.5
            assert Q == pytest.approx(law_Q, rel=1e-12)
    # static equilibrium reproduces Qo exactly for both laws
    assert contact_force(delta_o if law == "hertz" else Qo / kH, 0.0, Qo, law, kH, CH) == pytest.approx(Qo)

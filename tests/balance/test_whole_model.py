"""Whole-model checks that do not depend on our numbers: equilibrium, balance laws, the contact law."""

from __future__ import annotations

import numpy as np
import pytest

import wheelflat
from wheelflat.model.contact import static_deflection
from wheelflat.params.parameters import Contact, Flat

SOLVERS = ["reference", "fast"]


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_no_flat_stays_at_static_equilibrium(law, solver):
    res = wheelflat.simulate(flat=Flat(depth=0.0), revolutions=0.3, solver=solver, contact=law)
    s = res.series
    assert np.max(np.abs(s["Q"] - res.wagon.static_load)) <= 1e-9 * res.wagon.static_load
    # the linear spring's static force is exact; the Hertz law's CH delta_o^1.5 is Qo to round-off (~1e-16
    # relative), which moves the carbody by ~1e-19 m in the window: 1e-12 m is that round-off, far below any
    # displacement the model resolves (the contact's static deflection is ~1e-4 m)
    drift = 0.0 if law == "linear" else 1e-12
    assert np.all(s["stuck"]) and np.max(np.abs(s["zc"])) <= drift


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_contact_law_and_no_tension_hold_at_every_step(law, solver):
    # Deep flat: contact is lost and regained. At every step either Q > 0 and Q follows the contact law
    # of the compression delta_o + zw - rail - r (Eq. 18), or Q = 0 and the wheel is off the rail.
    res = wheelflat.simulate(flat=Flat(depth=0.6e-3), contact=law, revolutions=0.6, solver=solver)
    s, Qo, kH = res.series, res.wagon.static_load, res.contact_stiffness
    delta_o = Qo / kH if law == "linear" else static_deflection(Qo, res.contact.hertz_constant)
    delta = delta_o + s["zw"] - s["rail"] - s["r"]
    assert np.all(s["Q"] >= 0)
    on = s["Q"] > 0
    assert (~on).sum() > 10  # contact was lost
    assert np.all(delta[~on] <= 1e-15)
    law_Q = kH * delta[on] if law == "linear" else res.contact.hertz_constant * delta[on] ** 1.5
    assert np.allclose(s["Q"][on], law_Q, rtol=1e-10, atol=1e-6)


@pytest.mark.parametrize("solver", SOLVERS)
def test_momentum_balance_of_the_wagon(solver):
    # Friction is internal: (Mc vc + Mw vw)(t) = -int_0^t dQ dt. Velocity Verlet with the trapezoid rule
    # conserves this exactly, and the stick/slip projections conserve momentum, so only rounding remains.
    res = wheelflat.simulate(wagon="esx-empty", flat=Flat(depth=0.4e-3), revolutions=1.0, solver=solver)
    s, w = res.series, res.wagon
    p = w.carbody_mass * s["vc"] + w.wheel_mass * s["vw"]
    impulse = -np.concatenate([[0.0], np.cumsum(0.5 * (s["dQ"][1:] + s["dQ"][:-1]) * res.settings.dt)])
    assert res.metrics["suspension_slipped"]
    assert np.max(np.abs(p - impulse)) < 1e-9 * np.max(np.abs(impulse))


def test_rail_displacement_is_green_convolution_of_the_force():
    # The stored rail displacement equals an independent np.convolve of the force with the weights:
    # the reference solver's truncated Green's function, and the fast solver's recursive kernel.
    from wheelflat.solve.reference import track_green_function
    from wheelflat.track.kernel import track_kernel

    ref = wheelflat.simulate(revolutions=0.6, solver="reference")
    G = track_green_function(ref.track, ref.speed, ref.settings)
    w = np.convolve(ref.series["dQ"], G.weights)[: ref.series["dQ"].size]
    assert np.allclose(ref.series["rail"], w, rtol=0, atol=1e-12 * np.max(np.abs(w)))
    fast = wheelflat.simulate(revolutions=0.6, solver="fast")
    n = fast.series["dQ"].size
    w = np.convolve(fast.series["dQ"], track_kernel(fast.track, fast.speed, fast.settings).weights(n))[:n]
    assert np.allclose(fast.series["rail"], w, rtol=0, atol=1e-11 * np.max(np.abs(w)))


@pytest.mark.parametrize("solver", SOLVERS)
def test_results_are_bitwise_reproducible(solver):
    a = wheelflat.simulate(revolutions=0.6, solver=solver).series
    b = wheelflat.simulate(revolutions=0.6, solver=solver).series
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_contact_stiffness_override_is_used():
    a = wheelflat.simulate(wagon="esx-empty", revolutions=0.6)
    b = wheelflat.simulate(wagon="esx-empty", contact=Contact(law="linear", stiffness=770.34e6), revolutions=0.6)
    assert b.contact_stiffness == 770.34e6 and a.contact_stiffness != b.contact_stiffness
    assert a.metrics["contact_force_max_N"] != b.metrics["contact_force_max_N"]

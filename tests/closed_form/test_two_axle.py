"""The two-axle half wagon (issue 15): carbody bounce and pitch over two friction suspensions.

Truths: the natural frequencies of the locked wagon on contact springs (closed forms), and the exact
decoupling into two quarter wagons when the carbody's mass sits over its axles.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import wheelflat
from wheelflat import presets
from wheelflat.model.vehicle import VehicleState, forces, quarter_wagon, step, two_axle_wagon
from wheelflat.params.parameters import ParameterError, Wagon

WHEELBASE = 5.7  # [m], the test's choice: any length longer than the wheel's diameter


def _two_axle(quarter: Wagon, inertia: float) -> Wagon:
    """The two-axle wagon of a quarter wagon's parameters: twice its carbody mass (one side's share)."""
    return quarter.replace(carbody_mass=2 * quarter.carbody_mass, wheelbase=WHEELBASE, carbody_pitch_inertia=inertia)


@pytest.mark.parametrize("mode", ["bounce", "pitch"])
def test_locked_wagon_bounces_and_pitches_at_its_closed_form_frequencies(mode, frequency):
    # Friction at mu = 1 against a demand of ~1 % of it (10 um of bounce) locks both suspensions: the wagon
    # is one rigid body on two contact springs kc, bounce (Mc2 + 2 Mw) z'' = -2 kc z and pitch
    # (J + 2 Mw a^2) theta'' = -2 kc a^2 theta. Velocity Verlet runs a harmonic oscillator at
    # (2/dt) asin(omega dt / 2): (omega dt)^2 / 24 = 1e-5 here; the zero-crossing interpolation errs below
    # 1e-6 over 40 periods: tolerance 1e-4.
    w = presets.wagon("esx-loaded").replace(friction_static=1.0, friction_kinetic=1.0)
    J, kc = 3.0e5, 1.0e9
    veh = two_axle_wagon(_two_axle(w, J))
    a, mc, mw = WHEELBASE / 2, 2 * w.carbody_mass, w.wheel_mass
    if mode == "bounce":
        z0, want = [1e-5, 0.0, 1e-5, 1e-5], math.sqrt(2 * kc / (mc + 2 * mw)) / (2 * math.pi)
    else:
        th = 2e-6
        z0, want = [0.0, th, a * th, -a * th], math.sqrt(2 * kc * a**2 / (J + 2 * mw * a**2)) / (2 * math.pi)
    s = VehicleState.at_rest(veh, z=z0, dQ=[kc * z0[2], kc * z0[3]])
    forces(veh, s)
    dt = 2e-5
    n = int(40 / want / dt)
    out = np.empty(n)
    for i in range(n):
        step(veh, s, dt, lambda zw: [kc * zw[0], kc * zw[1]])
        out[i] = s.z[0] if mode == "bounce" else s.z[1]
        assert all(s.stuck)
    assert frequency(out, dt) == pytest.approx(want, rel=1e-4)


def test_carbody_mass_over_the_axles_makes_two_quarter_wagons():
    # With J = Mc2 a^2 the carbody above each axle moves as a quarter wagon's Mc (the coupling of the two
    # constraints, G_12 = 1/Mc2 - a^2/J, vanishes). The leading wheel gets a contact spring and a 0.3 mm
    # drop (the empty wagon's suspension slips, then sticks again); the trailing one sits at its static load.
    # The carbody above axle 1 (zc + a theta) and wheel 1 follow the quarter wagon to rounding (1e-12 of
    # their scale: the same arithmetic, regrouped), and axle 2 stays at rest (to rounding).
    w = presets.wagon("esx-empty")
    a = WHEELBASE / 2
    veh = two_axle_wagon(_two_axle(w, 2 * w.carbody_mass * a**2))
    assert abs(veh.coupling[0, 1]) < 1e-15 * veh.coupling[0, 0]
    q = quarter_wagon(w)
    kc, drop = 1.0e9, 0.3e-3
    s2 = VehicleState.at_rest(veh)
    sq = VehicleState.at_rest(q)
    forces(veh, s2)
    forces(q, sq)
    dt = 1e-5
    above, wheel, ref_c, ref_w, slipped = [], [], [], [], False
    for _ in range(20000):
        step(veh, s2, dt, lambda zw: [kc * (zw[0] - drop), 0.0])
        step(q, sq, dt, lambda zw: [kc * (zw[0] - drop)])
        above.append(s2.z[0] + a * s2.z[1])
        wheel.append(s2.z[2])
        ref_c.append(sq.z[0])
        ref_w.append(sq.z[1])
        slipped |= not s2.stuck[0]
        assert s2.stuck[0] == sq.stuck[0] and s2.stuck[1]
        assert abs(s2.z[3]) < 1e-15 and abs(s2.z[0] - a * s2.z[1]) < 1e-15  # rounding, 1e-11 of the motion
    assert slipped
    for x, y in ((above, ref_c), (wheel, ref_w)):
        assert np.max(np.abs(np.subtract(x, y))) <= 1e-12 * np.max(np.abs(y))


@pytest.mark.parametrize(
    "wheelbase, inertia, needle",
    [
        (1.0, 3e3, r"wagon.wheelbase = 1 m is not longer than the wheel's diameter 1 m"),
        (5.7, 0.0, r"wagon.carbody_pitch_inertia = 0 kg m\^2 is outside the plausible range"),
        # 18700 kg with a radius of gyration of 7.3 m, beyond the 5.7 m wheelbase
        (
            5.7,
            1e6,
            r"wagon.carbody_pitch_inertia = 1e\+06 kg m\^2 is implausible for a two-axle wagon, a carbody "
            r"part of 18700 kg",
        ),
        (5.7, None, r"wagon.wheelbase is set but wagon.carbody_pitch_inertia is not"),
        (None, 3e5, r"wagon.carbody_pitch_inertia is set but wagon.wheelbase is not"),
    ],
)
def test_impossible_two_axle_wagons_are_refused_in_one_line(wheelbase, inertia, needle):
    w = presets.wagon("esx-loaded")
    with pytest.raises(ParameterError, match=needle) as e:
        w.replace(carbody_mass=2 * w.carbody_mass, wheelbase=wheelbase, carbody_pitch_inertia=inertia)
    assert "\n" not in str(e.value)


@pytest.mark.slow
def test_far_apart_axles_with_the_mass_over_them_give_the_quarter_wagon():
    # issue 15: with J = Mc a^2 (no coupling through the carbody) and axles 20 m apart (the registry's
    # longest wheelbase), the flatted wheel of the two-axle wagon is the quarter wagon's (0.4 mm flat at
    # 120 km/h, the loaded wagon: contact lost and regained), and the other wheel stays at its static load.
    # How close, and why: 20 m from the impact the rail's response has not vanished (its moving-frame weights
    # at 20 m peak at 1.6e-3 of the point's: the rail's waves and the slow sleeper-ballast decay), so the
    # other wheel's force moves by ~1e-4 of its static load (measured 1.2e-4 with the fast solver); the
    # flatted wheel feels that back, a second-order effect (measured 2.6e-8 of its peak). Reference solver.
    q = presets.wagon("esx-loaded")
    wb = 20.0
    w = presets.wagon("esx-loaded-two-axle").replace(
        wheelbase=wb, carbody_pitch_inertia=2 * q.carbody_mass * (wb / 2) ** 2
    )
    args = {"speed_kmh": 120, "revolutions": 0.6, "flat": wheelflat.Flat(depth=0.4e-3), "solver": "reference"}
    two, one = wheelflat.simulate(wagon=w, **args), wheelflat.simulate(wagon=q, **args)
    assert one.metrics["contact_loss_count"] >= 1
    assert np.max(np.abs(two.series["Q"][0] - one.series["Q"])) < 1e-6 * np.max(one.series["Q"])
    assert np.max(np.abs(two.series["Q"][1] - q.static_load)) < 5e-4 * q.static_load
    assert two.wheel_metrics[0]["contact_force_max_N"] == pytest.approx(one.metrics["contact_force_max_N"], rel=1e-6)


@pytest.mark.parametrize("law", ["coulomb", "link"])
def test_two_friction_elements_converge_in_dt_at_second_order(law, convergence):
    # issue 15: the stuck set couples through the carbody (J = Mc a^2 / 2: the elements' constraints
    # couple, G_12 = 1/Mc - a^2/J = -1/Mc); the empty wagon on contact springs kc over a rigid rail that
    # dips 1.5 mm under wheel 1, then 12 ms later under wheel 2; both elements slip and stick again, a stuck
    # one's constraint force solved with the other's slip. The histories at dt = 20, 10, 5 us against
    # 1.25 us converge at order 2 (measured 2.0-2.5: events placed inside the step keep velocity Verlet's
    # order; at 40 us the carbody's locked offset, set by where the elements stick again, is not yet in the
    # asymptotic range); tolerance 1.6, the quarter wagon's with stick-slip and loss of contact (test_time_step)
    # The link law (series stiffness 2e8 N/m; issue 15, item 2), with the preset's mu_s = 0.30 below
    # mu_c = 0.33, converges too (measured orders 1.2-3.7, errors 5e-5-2e-3 of each motion): its force is a
    # function of the state, continuous, but its slope jumps where a slider breaks away or sticks, which the
    # step finds at its end instead of placing inside it; tolerance order 1 for it.
    q = presets.wagon("esx-empty")
    if law == "link":
        q = q.replace(suspension="link", friction_series_stiffness=2e8)
    a = WHEELBASE / 2
    veh = two_axle_wagon(_two_axle(q, q.carbody_mass * a**2))
    assert veh.coupling[0, 1] == pytest.approx(-1 / (2 * q.carbody_mass), rel=1e-12)
    kc, delay, end = 1.0e9, 0.012, 0.08
    starts = (0.01, 0.01 + delay)

    errors, slipped = convergence(veh, starts, kc, end)
    assert slipped == {0, 1}
    order = np.log2(errors[:-1] / errors[1:])
    assert np.all(order > (1.6 if law == "coulomb" else 1.0)), f"relative errors {errors}, orders {order}"

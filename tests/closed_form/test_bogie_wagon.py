"""The bogie wagon (issue 32): a carbody part in bounce and pitch on two bogie frames in bounce and pitch over four
half wheelsets, each under a spring with load-dependent dry friction; the frames on linear secondary springs.

Truths: the natural frequencies of the locked wagon on contact springs (closed forms: the roots of a quadratic
for the carbody with its bogies, a single frequency for a frame's pitch); the static balance (every weight
reaches the rail); the exact split into independent parts where the carbody's mass sits over its bogies; the
Lenoir element's break-out force, proportional to the load, and the paper's element as its limit; second-order
convergence in the time step of the coupled wagon with stick and slip.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wheelflat import presets
from wheelflat.model.vehicle import Vehicle, VehicleState, bogie_wagon, forces, quarter_wagon, step
from wheelflat.params.parameters import ParameterError, Wagon

AC, AB = 7.0, 0.9  # half the bogie spacing and half the axle spacing [m] (the Y25 presets')


def _wagon(**changes: float) -> Wagon:
    """The empty Y25 preset with a softer centre bowl (2e7 N/m a side: the test's choice, so that the carbody's
    modes on its bogies lie well apart from the frames'), changed as asked."""
    return presets.wagon("y25-empty").replace(secondary_stiffness=2e7, **changes)


def _two_mass_modes(m1: float, k1: float, m2: float, k2: float) -> list[tuple[float, float]]:
    """Mass m1 on spring k1 to mass m2 on spring k2 to the ground: each mode's omega^2 [1/s^2] and its ratio
    x2 / x1, from the quadratic m1 m2 w^4 - (k1 m2 + (k1 + k2) m1) w^2 + k1 k2 = 0 (closed form)."""
    b, c = k1 * m2 + (k1 + k2) * m1, k1 * k2
    disc = math.sqrt(b * b - 4 * m1 * m2 * c)
    return [(w2, 1.0 - m1 * w2 / k1) for w2 in ((b - disc) / (2 * m1 * m2), (b + disc) / (2 * m1 * m2))]


def _run_locked(veh: Vehicle, z0: list[float], kc: float, dt: float, n: int, coordinate: int) -> np.ndarray:
    """The locked wagon on contact springs kc from z0 at rest: one coordinate's history; every element stays stuck."""
    s = VehicleState.at_rest(veh, z=z0, dQ=[kc * z0[d] for d in veh.wheel_dof])
    forces(veh, s)
    out = np.empty(n)
    for i in range(n):
        step(veh, s, dt, lambda zw: [kc * x for x in zw])
        out[i] = s.z[coordinate]
        assert all(s.stuck)
    return out


@pytest.mark.parametrize("mode", ["bounce-low", "bounce-high", "pitch-low", "pitch-high", "frame-pitch"])
def test_locked_bogie_wagon_vibrates_at_its_closed_form_frequencies(mode, frequency):
    # Friction at mu = 1 against demands below 10 % of it locks every primary element: each frame rides rigidly on
    # its two wheels, a body of mass m1 = Mb + 2 Mw and pitch inertia Jb + 2 Mw ab^2 on two contact springs kc.
    # The carbody's bounce with both frames in phase is a two-mass chain, Mc on 2 k2 (the two centre bowls) on
    # 2 m1 on 4 kc; its pitch with the frames in antiphase, Jc on 2 k2 ac^2 on 2 m1 ac^2 on 4 kc ac^2; a frame's
    # pitch does not reach the carbody (the centre bowl is a pivot): (Jb + 2 Mw ab^2) w^2 = 2 kc ab^2. Each
    # started in its mode shape (the quadratic's ratio); velocity Verlet's (omega dt)^2 / 24 <= 2e-6 and the
    # zero-crossing interpolation below 1e-6 over 40 periods: tolerance 1e-4.
    w = _wagon(friction_static=1.0, friction_kinetic=1.0)
    veh = bogie_wagon(w)
    kc, k2 = 1.0e9, w.secondary_stiffness
    mc, jc, mb, jb, mw = w.carbody_mass, w.carbody_pitch_inertia, w.bogie_mass, w.bogie_pitch_inertia, w.wheel_mass
    m1 = mb + 2 * mw
    if mode.startswith("bounce"):
        w2, ratio = _two_mass_modes(mc, 2 * k2, 2 * m1, 4 * kc)[mode.endswith("high")]
        z0, coordinate = [1.0, 0.0, ratio, 0.0, ratio, 0.0, ratio, ratio, ratio, ratio], 0
    elif mode.startswith("pitch"):
        w2, ratio = _two_mass_modes(jc, 2 * k2 * AC**2, 2 * m1 * AC**2, 4 * kc * AC**2)[mode.endswith("high")]
        y = AC * ratio  # the frames' bounce per radian of carbody pitch: +y under the leading bogie, -y the other
        z0, coordinate = [0.0, 1.0, y, 0.0, -y, 0.0, y, y, -y, -y], 1
    else:
        w2 = 2 * kc * AB**2 / (jb + 2 * mw * AB**2)
        z0, coordinate = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, AB, -AB, 0.0, 0.0], 3
    largest = max(abs(x) for x in z0)
    z0 = [1e-6 * x / largest for x in z0]  # 1 um at most: contact forces of 1 kN against friction limits of 20 kN
    want = math.sqrt(w2) / (2 * math.pi)
    dt = min(2e-5, 0.007 / math.sqrt(w2))
    out = _run_locked(veh, z0, kc, dt, int(40 / want / dt), coordinate)
    assert frequency(out, dt) == pytest.approx(want, rel=1e-4)


def test_a_bogie_wagon_at_rest_carries_every_weight_to_the_rail():
    # Balance law: each wheel's static load is a quarter of the carbody part's weight, half its frame's and its
    # own, and the four add up to the side's weight; at rest (dynamic displacements and forces zero) every
    # acceleration is zero and every element stays stuck with no demand. Exact arithmetic of the preset's numbers.
    for name in ("y25-loaded", "y25-empty"):
        w = presets.wagon(name)
        veh = bogie_wagon(w)
        total = (w.carbody_mass + 2 * w.bogie_mass + 4 * w.wheel_mass) * w.gravity
        assert 4 * w.static_load == pytest.approx(total, rel=1e-15)
        assert veh.preload.tolist() == [w.static_load - w.wheel_mass * w.gravity] * 4
        s = VehicleState.at_rest(veh)
        forces(veh, s)
        assert s.a == [0.0] * 10 and all(s.stuck) and s.demand == [0.0] * 4


def test_the_y25_presets_carry_their_sources_axle_loads():
    # STEM's freight train, half model: carbody part 40.5 / 6.5 t, two half frames of 0.9 t, four half wheelsets of
    # 0.7 t: 22.55 t per axle loaded, 5.55 t empty (its whole wagon's 90.2 / 22.2 t on four axles); exact but for
    # rounding
    loaded, empty = presets.wagon("y25-loaded"), presets.wagon("y25-empty")
    assert 2 * loaded.static_load / loaded.gravity == pytest.approx(22.55e3, rel=1e-12)
    assert 2 * empty.static_load / empty.gravity == pytest.approx(5.55e3, rel=1e-12)
    assert loaded.wheels == empty.wheels == 4


def test_carbody_mass_over_the_bogies_splits_the_wagon_into_two_independent_halves():
    # With Jc = Mc ac^2 the carbody part's mass sits over the two centre bowls: the carbody above each bogie moves
    # as a point mass Mc/2 of its own (the springs' coupling through the carbody, 1/Mc - ac^2/Jc, vanishes). The
    # leading bogie's wheel 1 gets a contact spring and a 0.3 mm drop (its suspension slips, then sticks again),
    # the others sit at their static loads: bogie 2, its wheels and the carbody above it stay at rest (rounding:
    # 1e-15 m), and bogie 1's half follows the same half built on its own (a point mass Mc/2 on the secondary
    # spring, the frame, two wheels) to rounding (1e-12 of its scale: the same arithmetic regrouped).
    w = presets.wagon("y25-empty")
    w = w.replace(carbody_pitch_inertia=w.carbody_mass * AC**2)
    veh = bogie_wagon(w)
    k2 = w.secondary_stiffness
    g = veh.shape / veh.mass
    half = Vehicle(
        dofs=("zc", "zb", "pb", "zw1", "zw2"),
        mass=np.array([w.carbody_mass / 2, w.bogie_mass, w.bogie_pitch_inertia, w.wheel_mass, w.wheel_mass]),
        shape=np.array([[0.0, 1.0, AB, -1.0, 0.0], [0.0, 1.0, -AB, 0.0, -1.0]]),
        stiffness=veh.stiffness[:2], preload=veh.preload[:2], mu_kinetic=veh.mu_kinetic[:2],
        mu_stick=veh.mu_stick[:2], wheel_dof=np.array([3, 4]), observed=np.array([[1.0, 0, 0, 0, 0]] * 2),
        element_wheel=np.arange(2), springs=k2 * np.outer([1.0, -1.0, 0, 0, 0], [1.0, -1.0, 0, 0, 0]),
    )  # fmt: skip
    assert np.allclose(g @ veh.shape.T, veh.coupling)
    kc, drop, dt = 1.0e9, 0.3e-3, 1e-5
    s, h = VehicleState.at_rest(veh), VehicleState.at_rest(half)
    forces(veh, s)
    forces(half, h)
    got, want, slipped = [], [], False
    for _ in range(20000):
        step(veh, s, dt, lambda zw: [kc * (zw[0] - drop), 0.0, 0.0, 0.0])
        step(half, h, dt, lambda zw: [kc * (zw[0] - drop), 0.0])
        got.append([s.z[0] + AC * s.z[1], *s.z[2:4], *s.z[6:8]])
        want.append(h.z)
        slipped |= not s.stuck[0]
        assert s.stuck[:2] == h.stuck and s.stuck[2:] == [True, True]
        assert max(abs(s.z[0] - AC * s.z[1]), *map(abs, s.z[4:6]), *map(abs, s.z[8:])) < 1e-15
    assert slipped
    got, want = np.array(got), np.array(want)
    assert np.all(np.max(np.abs(got - want), axis=0) <= 1e-12 * np.max(np.abs(want), axis=0))


def _breakout(wagon: Wagon) -> tuple[float, float]:
    """The quarter wagon of ``wagon`` locked at rest, pulled apart by a wheel force: the force at which its
    element breaks away (bisection to 1e-9 of it) and the element's load there (its preload) [N]."""
    veh = quarter_wagon(wagon)
    lo, hi = 0.0, 10 * veh.preload[0]
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        s = VehicleState.at_rest(veh, dQ=[-mid])  # the wheel pulled down, the element not yet deflected
        if forces(veh, s):
            hi = mid
        else:
            lo = mid
    s = VehicleState.at_rest(veh, dQ=[-lo])
    forces(veh, s)
    return abs(s.demand[0]), veh.preload[0]


@pytest.mark.parametrize("ratio", [1.0, 0.4])
def test_the_lenoir_elements_break_out_force_is_proportional_to_the_load(ratio):
    # The friction face takes the friction load ratio of the spring's load (the Lenoir link's inclined link): the
    # element breaks away where the demand passes max(mu_s, mu_c) x ratio x N (Eq. 4 with the link's share),
    # whatever the load: the empty and the loaded carbody give one coefficient, to the bisection's 1e-9. Ratio 1
    # is the paper's element itself: the same arrays as the paper's wagon.
    coefficients = []
    for name in ("esx-empty", "esx-loaded"):
        w = presets.wagon(name).replace(friction_load_ratio=ratio)
        demand, load = _breakout(w)
        coefficients.append(demand / load)
    assert coefficients[0] == pytest.approx(coefficients[1], rel=1e-8)
    assert coefficients[0] == pytest.approx(0.33 * ratio, rel=1e-8)
    if ratio == 1.0:
        paper = quarter_wagon(presets.wagon("esx-loaded"))
        mine = quarter_wagon(presets.wagon("esx-loaded").replace(friction_load_ratio=1.0))
        assert (
            mine.mu_kinetic.tolist() == paper.mu_kinetic.tolist() and mine.mu_stick.tolist() == paper.mu_stick.tolist()
        )


def test_the_coupled_bogie_wagons_wheels_converge_in_dt_at_second_order_its_bodies_at_first(convergence):
    # The empty wagon (its carbody's pitch inertia the preset's: the springs couple through the carbody, the
    # elements through their frames) on contact springs kc over a rigid rail that dips 1.5 mm under each wheel
    # in turn, 5 ms apart: the elements slip and stick again, a stuck one's constraint force solved with the
    # others' slip. The histories at dt = 20, 10, 5 us against 1.25 us converge: the wheels at order 2 (measured
    # 1.9-2.2), the carbody and the frames, whose motion is small and set by where several coupled elements stick
    # again, at first order or below (measured from 10 to 5 us: 0.9 and 0.7 for the carbody's bounce and pitch,
    # 0.7-1.3 for the frames' bounce and the leading one's pitch, 0.2 for the trailing frame's pitch, whose error
    # stays near 2e-3 of its motion): the impulse that stops or starts one element's slip is that element's alone,
    # and moves the relative velocity of a stuck one coupled to it through the frame, which then creeps; a trial
    # impulse of the whole stuck set kept them stuck and cut the bodies' error 27x, but left order 1.2-1.3 and made
    # the two-axle wagon's carbody converge at first order below 10 us, so it is not in: issue 32's note.
    # Tolerance: the wheels' order above 1.6 (the two-axle wagon's); every coordinate's error at 5 us no larger than
    # at 10 us, and below 3e-3 of its motion.
    veh = bogie_wagon(_wagon())
    kc, end = 1.0e9, 0.06
    starts = [0.01 + 0.005 * k for k in range(4)]

    errors, slipped = convergence(veh, starts, kc, end)
    assert slipped == {0, 1, 2, 3}
    order = np.log2(errors[:-1] / errors[1:])
    assert np.all(order[:, 6:] > 1.6), f"relative errors {errors}, orders {order}"
    assert np.all(errors[2] <= errors[1]) and np.all(errors[2] < 3e-3), f"relative errors {errors}"


@pytest.mark.parametrize(
    "changes, needle",
    [
        ({"bogie_spacing": 2.5}, r"wagon.bogie_spacing = 2.5 m is outside the plausible range"),
        ({"wheelbase": 3.0, "bogie_spacing": 3.5}, r"wagon.bogie_spacing = 3.5 m is not longer than a bogie's axle "
                                                   r"spacing plus a wheel, 3 \+ 0.92 = 3.92 m"),
        ({"bogie_pitch_inertia": 0.0}, r"wagon.bogie_pitch_inertia = 0 kg m\^2 is outside the plausible range"),
        ({"bogie_pitch_inertia": -5.0}, r"wagon.bogie_pitch_inertia = -5 kg m\^2 is outside the plausible range"),
        ({"bogie_pitch_inertia": 1.5e4}, r"wagon.bogie_pitch_inertia = 15000 kg m\^2 is implausible for a bogie "
                                         r"frame of 900 kg"),
        ({"bogie_mass": None}, r"wagon.bogie_spacing is set but wagon.bogie_mass not"),
        ({"friction_load_ratio": 0.0}, r"wagon.friction_load_ratio = 0 - is outside the plausible range"),
    ],
)  # fmt: skip
def test_impossible_bogie_wagons_are_refused_in_one_line(changes, needle):
    with pytest.raises(ParameterError, match=needle) as e:
        presets.wagon("y25-loaded").replace(**changes)
    assert "\n" not in str(e.value)


@pytest.mark.slow
def test_far_apart_wheels_under_dumbbell_frames_each_give_the_quarter_wagon():
    # issue 32, the decoupled limit: a frame whose pitch inertia puts its mass over its axles (Jb = Mb ab^2) is two
    # point masses Mb / 2, one over each axle; a carbody of a milligram (Mc = 1e-3 kg, Jc = Mc ac^2) on centre
    # bowls of 1e-3 N/m neither loads nor couples them (its share of a wheel's load, 2.5e-4 kg, is 3e-8 of the
    # frame's); with the axles 20 m apart and the bogies 60 m apart (wheels at 40, 20, -20, -40 m), every wheel
    # is the loaded Esx quarter wagon (Mc = Mb / 2 + Mc_bogie / 4 = 9350 kg: the same static load and friction
    # load). The flatted wheel (a 0.4 mm flat at 120 km/h: contact lost and regained, the suspension slips) hits
    # as the quarter wagon's: its history within 1e-6 of the peak, as the two-axle wagon's 20 m apart (the rail's
    # response at 20 m moves the others by ~1e-4 of their static load, which the flatted wheel feels back at
    # second order); the others stay at their static loads within 5e-4. The flat on wheel 3 (the trailing bogie's
    # leading wheel: every wheel position and the flat's own offset in play). Reference solver, 0.02 s of memory.
    import warnings

    from wheelflat.api import simulate_scenario
    from wheelflat.model.scenario import Scenario
    from wheelflat.params.parameters import Contact, Flat, SolverSettings
    from wheelflat.params.registry import allow_implausible

    q = presets.wagon("esx-loaded")
    mc, ab, ac = 1e-3, 10.0, 30.0
    mb = 2 * (q.carbody_mass - mc / 4)
    settings = SolverSettings(revolutions=0.6, memory=0.02)
    track = presets.track("ballasted-concrete")
    with allow_implausible(), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        w = Wagon(
            carbody_mass=mc, wheel_mass=q.wheel_mass, wheel_radius=q.wheel_radius,
            suspension_stiffness=q.suspension_stiffness, friction_static=q.friction_static,
            friction_kinetic=q.friction_kinetic, gravity=q.gravity, wheelbase=2 * ab, carbody_pitch_inertia=mc * ac**2,
            bogie_spacing=2 * ac, bogie_mass=mb, bogie_pitch_inertia=mb * ab**2, secondary_stiffness=1e-3,
        )  # fmt: skip
        assert w.static_load == pytest.approx(q.static_load, rel=1e-15)
        flat, speed, flat_wheel = Flat(depth=0.4e-3), 120 / 3.6, 3
        bogie = simulate_scenario(Scenario(w, track, Contact(), flat, speed, flat_wheel=flat_wheel), settings,
                                  solver="reference")  # fmt: skip
        one = simulate_scenario(Scenario(q, track, Contact(), flat, speed), settings, solver="reference")
    assert one.metrics["contact_loss_count"] >= 1 and one.metrics["suspension_slipped"]
    k = flat_wheel - 1
    peak = np.max(one.series["Q"])
    assert np.max(np.abs(bogie.series["Q"][k] - one.series["Q"])) < 1e-6 * peak
    for other in set(range(4)) - {k}:
        assert np.max(np.abs(bogie.series["Q"][other] - q.static_load)) < 5e-4 * q.static_load

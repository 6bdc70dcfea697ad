"""The one engine: the compiled loops for any layout against the reference step, and several wheels as data.

Truths: the reference solver (:mod:`wheelflat.solve.reference` over :mod:`wheelflat.model.vehicle`), and the limiting
case of two wagons that share nothing (no body, no element, no track memory between them), which must each
move exactly as they do alone.
"""

from __future__ import annotations

import warnings
from dataclasses import fields

import numpy as np
import pytest

from wheelflat import presets
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import Contacts, Inputs, System, compile_system, direct_memory
from wheelflat.model.vehicle import Vehicle
from wheelflat.params.parameters import Contact, Flat, SolverSettings
from wheelflat.solve.fast import march_fast
from wheelflat.solve.reference import march_reference, track_green_function
from wheelflat.track.memory import TrackMemory

#: series of the same arithmetic in two copies (Python, numba) agree to rounding: 1e-12 of each series'
#: scale leaves three orders of magnitude above the 1e-15 they differ by
SAME_ARITHMETIC = 1e-12
SERIES = ("z", "v", "a", "Q", "rail", "friction")

S = SolverSettings(revolutions=0.6, memory=0.02)


def _case(wagon: str, depth_mm: float, law: str, speed_kmh: float) -> System:
    scenario = Scenario(presets.wagon(wagon), presets.track("ballasted-concrete"), Contact(law=law),
                        Flat(depth=depth_mm * 1e-3), speed_kmh / 3.6)  # fmt: skip
    return compile_system(scenario, S)


def _direct(system: System) -> TrackMemory:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 0.02 s of memory is short for the static compliance: the same for all
        G = track_green_function(system.scenario.track, system.speed, S)
    return TrackMemory.single(G.weights)


def _close(a: dict, b: dict, rows_a: slice = slice(None), rows_b: slice = slice(None)) -> None:
    for name in SERIES:
        x, y = a[name][rows_a], b[name][rows_b]
        scale = np.max(np.abs(x)) or 1.0
        assert np.max(np.abs(x - y)) <= SAME_ARITHMETIC * scale, name
    assert np.array_equal(a["stuck"][rows_a], b["stuck"][rows_b])


@pytest.mark.parametrize("law", ["linear", "hertz"])
@pytest.mark.parametrize("wagon, speed_kmh, depth_mm", [("esx-loaded", 20.0, 0.2), ("esx-empty", 60.0, 0.6)])
def test_the_array_loop_is_the_reference_step(law, wagon, speed_kmh, depth_mm):
    # the loop that runs any layout (fast_any), made to run the quarter wagon, against the reference with the
    # same track memory; loaded at 20 km/h the suspension sticks, empty at 60 km/h it slips and the wheel
    # leaves the rail (both stick/slip events and the reversal are exercised)
    system = _case(wagon, depth_mm, law, speed_kmh)
    memory = _direct(system)
    ref = march_reference(system, memory)
    fast = march_fast(system, memory, any_layout=True)
    quarter = march_fast(system, memory)
    generated = march_fast(system, memory, generated=True)  # the template's loop for the quarter's layout
    assert bool(np.any(~ref["stuck"])) == (wagon == "esx-empty")
    _close(ref, fast)
    _close(quarter, fast)
    _close(generated, fast)
    for got, want in zip([generated["metrics"], *generated["metrics"]["wheels"]],
                         [quarter["metrics"], *quarter["metrics"]["wheels"]], strict=True):  # fmt: skip
        for key, value in want.items():
            if key != "wheels":
                assert got[key] == (pytest.approx(value, rel=SAME_ARITHMETIC) if isinstance(value, float) else value)
    for key in ("stick_to_slip_transitions", "contact_loss_count", "flat_passages"):
        assert fast["metrics"][key] == ref["metrics"][key], key
    assert fast["metrics"]["contact_force_max_N"] == pytest.approx(ref["metrics"]["contact_force_max_N"], rel=1e-12)


def _side_by_side(a: System, b: System) -> System:
    """Two wagons as one vehicle of four bodies, two elements and two wheels that share nothing."""
    va, vb = a.vehicle, b.vehicle
    na = len(va.dofs)
    shape = np.zeros((va.n_elements + vb.n_elements, na + len(vb.dofs)))
    shape[: va.n_elements, :na], shape[va.n_elements :, na:] = va.shape, vb.shape
    vehicle = Vehicle(
        dofs=(*va.dofs, *(d + "2" for d in vb.dofs)), mass=np.r_[va.mass, vb.mass], shape=shape,
        stiffness=np.r_[va.stiffness, vb.stiffness], preload=np.r_[va.preload, vb.preload],
        mu_kinetic=np.r_[va.mu_kinetic, vb.mu_kinetic], mu_stick=np.r_[va.mu_stick, vb.mu_stick],
        wheel_dof=np.r_[va.wheel_dof, vb.wheel_dof + na], element_wheel=[0, 1],
        observed=[np.r_[va.observed[0], 0.0 * vb.observed[0]], np.r_[0.0 * va.observed[0], vb.observed[0]]],
    )  # fmt: skip
    contacts = Contacts(*(np.r_[getattr(a.contacts, f.name), getattr(b.contacts, f.name)] for f in fields(Contacts)))
    inputs = Inputs(wheel=np.array([0, 1]), kind=np.r_[a.inputs.kind, b.inputs.kind],
                    params=np.vstack([a.inputs.params, b.inputs.params]), impact_term=0)  # fmt: skip
    return System(a.scenario, a.settings, vehicle, contacts, inputs, a.steps, a.passages)


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_two_wagons_that_share_nothing_move_as_each_does_alone(law):
    # the number of wheels, elements and kernels is data: a system of two uncoupled wagons (the loaded one
    # with a 0.2 mm flat, the empty one with 0.6 mm, slipping and leaving the rail), with a block-diagonal
    # track memory, run by the reference and by the array loop, gives each wagon's single run to rounding
    # (stick -> slip transitions are counted over both wagons' elements)
    a, b = _case("esx-loaded", 0.2, law, 60.0), _case("esx-empty", 0.6, law, 60.0)
    assert a.steps == b.steps
    ma = _direct(a)
    block = np.zeros((2, 2, ma.near.shape[2]))
    block[0, 0] = block[1, 1] = ma.near[0, 0]
    both = _side_by_side(a, b)
    memory = TrackMemory(block, np.zeros((2, 2, 0)), np.zeros((2, 2, 0)))
    alone_a, alone_b = march_reference(a, ma), march_reference(b, ma)
    assert not bool(np.all(alone_b["stuck"]))
    for run in (march_reference(both, memory), march_fast(both, memory)):
        _close(
            {k: run[k][:2] if k in ("z", "v", "a") else run[k][:1] for k in (*SERIES, "stuck")}, alone_a
        )  # fmt: skip
        _close(
            {k: run[k][2:] if k in ("z", "v", "a") else run[k][1:] for k in (*SERIES, "stuck")}, alone_b
        )  # fmt: skip
        # each wheel's metrics are its wagon's alone (the impacts are the loaded wagon's flat's, which both
        # flats share: the same flat length and speed); the wagon's are theirs taken together
        for wheel, alone in zip(run["metrics"]["wheels"], (alone_a, alone_b), strict=True):
            for key, value in alone["metrics"].items():
                if isinstance(value, float):
                    assert wheel[key] == pytest.approx(value, rel=SAME_ARITHMETIC), key
                elif key not in ("wheels", "carbody_pitch_acceleration_max_rad_s2"):
                    assert wheel[key] == value, key
        peaks = [m["metrics"]["contact_force_max_N"] for m in (alone_a, alone_b)]
        assert run["metrics"]["contact_force_max_N"] == pytest.approx(max(peaks), rel=SAME_ARITHMETIC)
        transitions = [m["metrics"]["stick_to_slip_transitions"] for m in (alone_a, alone_b)]
        assert run["metrics"]["stick_to_slip_transitions"] == sum(transitions)


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_every_input_kind_is_the_reference_step(law):
    # the guard over the input kinds: two flats at their angles (sampled paths, one a chord's centre path) and
    # a dipped joint and a rail dip (paths along the track), every term summed in both copies of the step
    from wheelflat import NewFlat, RoundedFlat
    from wheelflat.inputs.rail import DippedJoint, RailDip

    scenario = Scenario(presets.wagon("esx-empty"), presets.track("ballasted-concrete"), Contact(law=law),
                        NewFlat(length=0.05, angle=2.0), 60 / 3.6, more_flats=(RoundedFlat(angle=3.4),),
                        rail=(DippedJoint(angle=0.01, length=1.0, position=0.0), RailDip(position=-0.6)))  # fmt: skip
    system = compile_system(scenario, S)
    assert sorted(set(system.inputs.kind.tolist())) == [1, 2]  # PATH and RAIL_PATH
    memory = _direct(system)
    ref = march_reference(system, memory)
    fast = march_fast(system, memory)
    assert np.max(ref["r"]) > 0.5e-3  # the inputs are met within the window
    _close(ref, fast)


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_the_quarter_loop_runs_a_sampled_path_as_the_reference_does(law):
    # a flat of another shape on the quarter wagon keeps the quarter loop (its path sampled once a case): the
    # same series as the reference and the array loop with the same memory, to rounding
    from wheelflat import NewFlat
    from wheelflat.solve.quarter_loop import is_quarter

    scenario = Scenario(presets.wagon("esx-empty"), presets.track("ballasted-concrete"), Contact(law=law),
                        NewFlat(length=0.05), 60 / 3.6)  # fmt: skip
    system = compile_system(scenario, S)
    assert is_quarter(system) and system.inputs.kind.tolist() == [1]
    memory = _direct(system)
    ref = march_reference(system, memory)
    _close(ref, march_fast(system, memory))
    _close(march_fast(system, memory, any_layout=True), march_fast(system, memory))
    assert np.max(ref["Q"]) > 1.5 * system.contacts.static_load[0]  # the impact is in the window


def test_the_stuck_set_solve_is_lapacks_answer_and_the_same_in_both_loops():
    """The constraint forces of several stuck elements come from one small elimination that the reference
    runs in Python and the compiled loop compiles (vehicle.solve_small). Truth: LAPACK (numpy.linalg.solve)
    on random coupling matrices G = B M^-1 B^T of 2..6 elements, to 1e-12 relative (their condition
    numbers stay below ~1e3, so round-off is ~1e-13 at worst); the compiled twin gives bitwise the same."""
    from wheelflat.model.vehicle import solve_small
    from wheelflat.solve.array_loop import compiled_solve_small

    rng = np.random.default_rng(5)
    for n in range(2, 7):
        for _ in range(20):
            B = rng.normal(size=(n, n + 2))
            G = (B / rng.uniform(500, 5000, n + 2)) @ B.T
            b = rng.normal(size=n) * 1e4
            want = np.linalg.solve(G, b)
            x_py = [0.0] * n
            solve_small(G.ravel().tolist(), b.tolist(), x_py, n)  # G row by row
            x_nb = np.zeros(n)
            compiled_solve_small(G.ravel().copy(), b.copy(), x_nb, n)
            assert np.allclose(x_py, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
            assert np.array_equal(np.asarray(x_py), x_nb)


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_two_axle_wagon_coupled_through_the_rail_is_the_reference_step(law):
    # the two-axle half wagon (bounce, pitch, two friction elements coupled through the carbody, two wheels)
    # on a track memory whose off-diagonal blocks are the rail's response 2 m ahead and behind
    # (track.green_function with an offset), the empty wagon's leading wheel with a 0.6 mm flat at 60 km/h:
    # the array loop against the reference, to rounding. The cross weights' first one (lag 0) is set to 0,
    # as TrackMemory requires: it is checked to be below 1e-5 of the point's (5e-6 at 2 m: an Euler-Bernoulli
    # rail's bending waves have no top speed, so a force reaches any distance within the step, if faintly).
    from wheelflat.model.vehicle import two_axle_wagon
    from wheelflat.track.continuous import green_function

    q = _case("esx-empty", 0.6, law, 60.0)
    w, wheelbase = q.scenario.wagon, 2.0
    w = w.replace(
        carbody_mass=2 * w.carbody_mass, wheelbase=wheelbase, carbody_pitch_inertia=2 * w.carbody_mass * 1.2**2
    )
    vehicle = two_axle_wagon(w)
    contacts = Contacts(*(np.r_[getattr(q.contacts, f.name)][[0, 0]] for f in fields(Contacts)))
    system = System(q.scenario, q.settings, vehicle, contacts, q.inputs, q.steps, q.passages)
    point = _direct(q).near[0, 0]
    near = np.zeros((2, 2, point.size))
    near[0, 0] = near[1, 1] = point
    for a, b, d in ((0, 1, wheelbase), (1, 0, -wheelbase)):  # d: wheel a's place less wheel b's
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            cross = green_function(q.scenario.track, q.speed, S.dt, S.memory, offset=d).weights
        assert abs(cross[0]) < 1e-5 * point[0]
        near[a, b, 1:] = cross[1:]
    memory = TrackMemory(near, np.zeros((2, 2, 0)), np.zeros((2, 2, 0)))
    ref = march_reference(system, memory)
    fast = march_fast(system, memory)
    _close(ref, fast)
    assert not bool(np.all(ref["stuck"]))  # the suspensions slip
    assert np.ptp(ref["Q"][1]) > 1e-3 * contacts.static_load[0]  # the trailing wheel feels the leading one
    assert fast["metrics"]["stick_to_slip_transitions"] == ref["metrics"]["stick_to_slip_transitions"]


@pytest.mark.parametrize("law", ["linear", "hertz"])
def test_two_axle_wagon_with_its_mass_over_the_axles_is_two_quarter_wagons_on_one_rail(law):
    # issue 15, exact decoupling: with J = Mc a^2 the carbody part's mass sits over its axles, the stuck
    # elements' coupling G_12 = 1/Mc - a^2/J vanishes, and the two-axle wagon (compiled from its parameters,
    # the flat on wheel 1) is two quarter wagons of Mc/2 that share nothing but the rail: the same track
    # memory (point and cross weights 5.4 m ahead and behind). Both solvers, every series of both wheels, to
    # rounding (SAME_ARITHMETIC: the carbody above an axle is zc +- a pc here, one coordinate there)
    q = presets.wagon("esx-empty")
    a = 2.7
    w = q.replace(carbody_mass=2 * q.carbody_mass, wheelbase=2 * a, carbody_pitch_inertia=2 * q.carbody_mass * a**2)
    flat = Flat(depth=0.6e-3)
    two = compile_system(Scenario(w, presets.track("ballasted-concrete"), Contact(law=law), flat, 60 / 3.6), S)
    assert abs(two.vehicle.coupling[0, 1]) < 1e-15 * two.vehicle.coupling[0, 0]
    pair = _side_by_side(*(compile_system(two.scenario.replace(wagon=q, flat=f), S) for f in (flat, Flat(0.0))))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 0.02 s of memory is short for the static compliance: the same for both
        G = track_green_function(two.scenario.track, two.speed, S)
        memory = direct_memory(two, G.weights, G.static_compliance)
    assert np.any(memory.near[0, 1]) and np.any(memory.near[1, 0])
    for march in (march_reference, march_fast):
        got, want = march(two, memory), march(pair, memory)
        above = two.vehicle.observed[:2] @ got["z"]  # the carbody above each axle
        for x, y in ((got["Q"], want["Q"]), (got["z"][2:], want["z"][[1, 3]]), (above, want["z"][[0, 2]]),
                     (got["friction"], want["friction"])):  # fmt: skip
            assert np.max(np.abs(x - y)) <= SAME_ARITHMETIC * np.max(np.abs(y))
        assert np.array_equal(got["stuck"], want["stuck"]) and not bool(np.all(got["stuck"]))
        assert np.ptp(got["Q"][1]) > 1e-3 * two.contacts.static_load[1]  # wheel 2 feels wheel 1 through the rail


@pytest.mark.parametrize("wagon", ["esx-empty", "esx-empty-two-axle"])
def test_the_link_law_is_the_reference_step(wagon):
    # the link law (friction through a series stiffness, 2e8 N/m) in the array loop against the reference, to
    # rounding, with the same track memory: the quarter wagon (which then runs on the array loop) and the
    # two-axle one; the 0.6 mm flat at 60 km/h makes both sliders break away and stick again
    w = presets.wagon(wagon).replace(suspension="link", friction_series_stiffness=2e8)
    scenario = Scenario(w, presets.track("ballasted-concrete"), Contact(), Flat(depth=0.6e-3), 60 / 3.6)
    system = compile_system(scenario, S)
    assert system.vehicle.has_links and not system.vehicle.is_quarter
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        G = track_green_function(scenario.track, scenario.speed, S)
        memory = direct_memory(system, G.weights, G.static_compliance)
    ref = march_reference(system, memory)
    fast = march_fast(system, memory)
    _close(ref, fast)
    assert ref["metrics"]["stick_to_slip_transitions"] >= 2
    assert fast["metrics"]["stick_to_slip_transitions"] == ref["metrics"]["stick_to_slip_transitions"]


def _two_axle(
    wagon: str, law: str, speed_kmh: float, link: float | None = None, depth_mm: float = 0.6
) -> tuple[System, TrackMemory]:
    """The two-axle wagon with a flat on wheel 1 (the link law where ``link`` gives k_s [N/m]), and the
    reference's direct track memory of every pair."""
    w = presets.wagon(wagon)
    if link is not None:
        w = w.replace(suspension="link", friction_series_stiffness=link)
    scenario = Scenario(w, presets.track("ballasted-concrete"), Contact(law=law), Flat(depth=depth_mm * 1e-3),
                        speed_kmh / 3.6)  # fmt: skip
    system = compile_system(scenario, S)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 0.02 s of memory is short for the static compliance: the same for all
        G = track_green_function(scenario.track, scenario.speed, S)
        return system, direct_memory(system, G.weights, G.static_compliance)


@pytest.mark.parametrize(
    "wagon, law, speed_kmh, link, depth_mm",
    [("esx-empty-two-axle", "hertz", 60.0, None, 0.6), ("esx-loaded-two-axle", "linear", 20.0, None, 0.2),
     ("esx-empty-two-axle", "linear", 60.0, 5e8, 0.6)],
)  # fmt: skip
def test_the_generated_loop_is_the_array_loops_step(wagon, law, speed_kmh, link, depth_mm):
    # the two-axle wagon's loop written out with its state in scalars (fast_layout, which march_fast runs for
    # it) against the array loop it is generated from and the reference, on the same track memory: the empty
    # wagon slips and its flatted wheel leaves the rail, the loaded one sticks at 20 km/h, the link law (k_s
    # given) runs its sliders. The stuck set's forces come from inverses made once instead of a solve each
    # step, the rest is the same arithmetic: rounding apart (SAME_ARITHMETIC), with the same stick-slip history
    # and each wheel's metrics
    from wheelflat.solve import fast
    from wheelflat.solve import layout_loop as fast_layout

    system, memory = _two_axle(wagon, law, speed_kmh, link, depth_mm)
    assert fast._loop(system, memory)[0] is fast_layout.loop_for(fast_layout.layout_of(system))
    generated = march_fast(system, memory)
    array = march_fast(system, memory, any_layout=True)
    _close(generated, array)
    _close(generated, march_reference(system, memory))
    assert bool(np.any(~array["stuck"])) == (wagon == "esx-empty-two-axle")
    for a, b in zip(generated["metrics"]["wheels"], array["metrics"]["wheels"], strict=True):
        for key, value in b.items():
            assert a[key] == (pytest.approx(value, rel=SAME_ARITHMETIC) if isinstance(value, float) else value), key


def test_a_vehicle_the_generated_loops_do_not_take_runs_on_the_array_loop(monkeypatch):
    # more friction elements than fast_layout.MAX_ELEMENTS (its inverses grow as 2^elements): the array loop
    from wheelflat.solve import fast
    from wheelflat.solve import layout_loop as fast_layout

    system, memory = _two_axle("esx-empty-two-axle", "linear", 60.0)
    assert fast._loop(system, memory)[0] is not fast.march_any
    monkeypatch.setattr(fast_layout, "MAX_ELEMENTS", 1)
    assert fast_layout.layout_of(system) is None
    assert fast._loop(system, memory)[0] is fast.march_any


def test_a_generated_loops_source_file_is_checked_when_loaded(tmp_path, monkeypatch):
    # the generated source lies in the compiled code's cache folder, named after its text; a file there whose
    # text is not the generated one (damaged, or left by another version) is written again before it is
    # imported, and one that holds the text is left as it is (numba keys its cache by the file's time)
    from wheelflat.solve import layout_loop as fast_layout

    monkeypatch.setattr(fast_layout, "cache_folder", lambda: str(tmp_path))
    text = "x = 1\n"
    path = fast_layout._place("wheelflat_march_test", text)
    assert path.parent == tmp_path / "generated" and path.read_text() == text
    stamp = path.stat().st_mtime_ns
    assert fast_layout._place("wheelflat_march_test", text).stat().st_mtime_ns == stamp
    path.write_text("x = 2\n")
    assert fast_layout._place("wheelflat_march_test", text).read_text() == text


@pytest.mark.parametrize("any_layout", [False, True])
@pytest.mark.parametrize("wagon", ["esx-loaded", "esx-empty-two-axle"])
def test_a_march_that_keeps_the_forces_only_keeps_the_same_forces(wagon, any_layout):
    """forces_only (a signal study's march) writes the contact forces and the accelerations only: the same
    values as the march that keeps every series (the same loop, the other series' writes left out), the same
    metrics, and no other series; on the quarter wagon's loop, the generated two-axle loop and the array loop."""
    scenario = Scenario(presets.wagon(wagon), presets.track("ballasted-concrete"), Contact(), Flat(depth=0.6e-3),
                        60 / 3.6)  # fmt: skip
    system = compile_system(scenario, S)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 0.02 s of memory is short for the static compliance: the same for all
        G = track_green_function(scenario.track, scenario.speed, S)
    memory = direct_memory(system, G.weights, G.static_compliance)
    whole = march_fast(system, memory, any_layout=any_layout)
    forces = march_fast(system, memory, any_layout=any_layout, forces_only=True)
    assert set(forces) == {"t", "a", "Q", "dQ", "metrics"}
    for key in ("t", "a", "Q", "dQ"):
        assert np.array_equal(forces[key], whole[key]), key
    assert forces["metrics"] == whole["metrics"]

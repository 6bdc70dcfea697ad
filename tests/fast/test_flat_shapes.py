"""Flat shapes and their inputs through both solvers (issue 14, items 1-2): the sampled path is the closed
form where there is one, the two solvers agree on every shape, and the input mode matters as the
literature says."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import wheelflat
from wheelflat import Flat, ParameterError
from wheelflat.inputs.table import PATH, Inputs
from wheelflat.inputs.wheel_profile import flat_arc, new_flat_centre_path
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import PATH_SAMPLES, compile_system
from wheelflat.params.geometry import chord_sagitta
from wheelflat.params.parameters import NewFlat, SolverSettings
from wheelflat.solve.fast import march_fast
from wheelflat.track.kernel import track_kernel

S = SolverSettings(revolutions=0.6)


def _system(flat, speed_kmh=120.0, **kw):
    return compile_system(Scenario.build(flat=flat, speed_kmh=speed_kmh, **kw), S)


def test_the_paper_flat_raw_stays_the_closed_form():
    # the default input of the paper's flat is its Eq. (13) in closed form, as before (results unchanged)
    assert _system(Flat()).inputs.kind.tolist() == [0]
    assert _system(Flat(input="trajectory")).inputs.kind.tolist() == [PATH]


def test_a_new_flat_s_sampled_path_is_its_closed_form():
    # the input a march reads, sampled at its own times: the centre pivots on the edges (closed form in
    # wheel_profile.new_flat_centre_path), to the linear interpolation between PATH_SAMPLES samples
    system = _system(NewFlat(length=0.06))
    R, V = system.scenario.wagon.wheel_radius, system.speed
    t = np.linspace(0.0, 0.6 * 2 * math.pi * R / V, 400_001)
    r = system.inputs.samples(t, 1)[0]
    beta = V * t / R - math.pi  # the flat's centre from the downward vertical
    exact = new_flat_centre_path(R, 0.06, beta)
    psi0 = math.asin(0.03 / R)
    ds = 2 * psi0 / (PATH_SAMPLES - 1)
    # R (1 - cos) is curved with at most R cos(0) = R per rad^2: linear interpolation errs by R ds^2 / 8
    assert np.max(np.abs(r - exact)) <= R * ds**2 / 8 * 1.01
    # at the instant the face is level (half a revolution) the drop is the sagitta: the vertex is a sample
    at_centre = system.inputs.samples(np.array([math.pi * R / V]), 1)[0, 0]
    assert at_centre == pytest.approx(chord_sagitta(R, 0.06), rel=1e-9)


@pytest.mark.parametrize("law", ["linear", "hertz"])
@pytest.mark.parametrize("flat", [NewFlat(length=0.06), NewFlat(length=0.04, input="raw"),
                                  Flat(depth=0.6e-3, input="trajectory")], ids=str)  # fmt: skip
def test_fast_agrees_with_reference_on_every_shape(flat, law, agree):
    kw = dict(flat=flat, contact=law, speed_kmh=100.0, settings=S)
    agree(wheelflat.simulate(solver="reference", **kw), wheelflat.simulate(solver="fast", **kw), S.dt)


def test_a_path_encoding_the_paper_flat_gives_the_paper_flat_s_result():
    # the paper's flat fed as a sampled path instead of its closed form (what a CSV profile of it would
    # give): the same run to the interpolation error of the path, (e/2)(pi/l)^2 ds^2 / 8 = 5e-10 m against
    # the 0.2 mm flat, i.e. about 2.5e-6 of the input; the peak force follows to a few 1e-6
    closed = _system(Flat())
    path = _system(Flat(input="trajectory"))
    R = closed.scenario.wagon.wheel_radius
    t = np.linspace(0.0, 0.6 * 2 * math.pi * R / closed.speed, 300_001)
    raw_r = closed.inputs.samples(t, 1)[0]
    # the raw profile as a path (the profile, not the trajectory): replace the samples by the raw ones
    profile_r = dataclasses.replace(
        path,
        inputs=Inputs(path.inputs.wheel, path.inputs.kind, path.inputs.params, path.inputs.impact_term,
                      _raw_samples(path)),
    )  # fmt: skip
    assert np.max(np.abs(profile_r.inputs.samples(t, 1)[0] - raw_r)) < 1e-9
    a = wheelflat.simulate_scenario(closed.scenario, S, metrics_only=True).metrics
    memory = track_kernel(closed.scenario.track, closed.speed, S).memory
    b = march_fast(profile_r, memory)["metrics"]
    assert b["contact_force_max_N"] == pytest.approx(a["contact_force_max_N"], rel=2e-5)
    assert b["suspension_slipped"] == a["suspension_slipped"]


def _raw_samples(system):
    from wheelflat.inputs.wheel_profile import flat_profile_of

    p = system.inputs.params[0]
    xi = p[2] + p[3] * np.arange(int(p[4]))
    return flat_profile_of(Flat(), system.scenario.wagon.wheel_radius).raw_path(2 * math.pi * xi)


def test_the_input_mode_matters_for_a_new_flat_and_less_for_a_shallow_rounded_one():
    # Pieringer, Kropp & Nielsen (Wear 2014) and Wu & Thompson (JSV 2002): fed raw, a new flat's profile
    # drops the wheel onto the far edge and overstates the impact; the wheel centre's path, pivoting on the
    # edges, gives a clearly lower peak. At 100 km/h (where the wheel leaves the rail over the flat; at 40
    # km/h, where it follows the path, the kink of the path gives the higher peak: benchmarks/bench_flats.py).
    # For the paper's long, shallow 1 - cos flat (0.2 mm over 60 mm) the wheel follows the profile almost
    # everywhere and the two peaks differ by a few per cent only. Measured with the linear law (385 against
    # 318 kN); with the Hertz law the path's peak is the higher, 415 against 388 kN (tests/fast/test_flat_family)
    def peak(flat):
        return wheelflat.simulate(flat=flat, speed_kmh=100.0, revolutions=0.6, metrics_only=True,
                                  contact="linear").metrics["contact_force_max_N"]  # fmt: skip

    new_raw, new_traj = peak(NewFlat(length=0.06, input="raw")), peak(NewFlat(length=0.06))
    assert new_traj < 0.85 * new_raw
    cos_raw, cos_traj = peak(Flat()), peak(Flat(input="trajectory"))
    assert abs(cos_traj / cos_raw - 1) < 0.1
    assert abs(cos_traj / cos_raw - 1) < 0.5 * abs(new_traj / new_raw - 1)


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda: NewFlat(length=0.6), "flat.length = 600 mm"),
        (lambda: NewFlat(length=-0.01), "flat.length"),
        (lambda: NewFlat(input="centre"), "flat.input = 'centre'"),
        (lambda: Flat(input="Raw"), "flat.input = 'Raw'"),
    ],
)
def test_bad_flats_are_refused_in_one_line(make, needle):
    with pytest.raises(ParameterError, match=needle) as e:
        make()
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("flat", [NewFlat(length=0.06), Flat(depth=0.4e-3)], ids=str)
def test_the_flat_plot_shows_the_input_the_march_applied(flat):
    # issue 14, item 5: profile and path in mm against mm of rolling, beside the force. The solid curve is the
    # input the run applied: the series r over the plotted window, to the sampled path's interpolation
    res = wheelflat.simulate(flat=flat, speed_kmh=80.0, revolutions=0.6)
    fig = res.plot_flat()
    left, right = fig.axes[:2]
    applied = next(line for line in left.get_lines() if line.get_linestyle() == "-")
    x_mm, r_mm = applied.get_data()
    R, V = res.wagon.wheel_radius, res.speed
    x = V * res.series["t"]
    window = np.abs(x - math.pi * R) <= 1.5 * flat_arc(flat, R)
    assert np.allclose(x_mm, (x[window] - math.pi * R) * 1e3)
    assert np.max(np.abs(r_mm - res.series["r"][window] * 1e3)) < 1e-6  # mm: interpolation, below 1 nm
    assert np.allclose(right.get_lines()[0].get_ydata(), res.series["Q"][window] / 1e3)

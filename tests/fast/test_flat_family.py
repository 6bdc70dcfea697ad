"""The flat family beyond the paper's (issue 14): rounded flats, flats at an angle, several flats, measured
profiles, each held to a limit it must contain or a bound it must keep."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wheelflat as wf
from wheelflat import Flat, NewFlat, ParameterError, RoundedFlat
from wheelflat.inputs.profile_csv import read_profile
from wheelflat.params.geometry import chord_sagitta

R = 0.5  # the Esx wheel [m]
V_KMH = 80.0
KW = {"speed_kmh": V_KMH, "metrics_only": True}


def peak(flat, **kw) -> float:
    return float(wf.simulate(flat=flat, **(KW | kw)).metrics["contact_force_max_N"])


def test_a_rounded_flat_fed_raw_is_the_papers_flat():
    # Eq. (12) is the haversine curve of the rounded flat: the same geometry through another code path (the
    # sampled path instead of the closed form). Its linear interpolation between system.PATH_SAMPLES samples
    # errs by e/2 (2 pi / 2l)^2 ds^2 / 8 = 5e-10 m; through the contact spring kH (1.1 GN/m) that is < 1 N
    paper = peak(Flat(depth=0.2e-3, length=0.06))
    rounded = peak(RoundedFlat(depth=0.2e-3, length=0.06, input="raw"))
    assert rounded == pytest.approx(paper, abs=1.0)


def test_a_rounded_flat_worn_from_a_new_one_keeps_its_depth():
    f = RoundedFlat.worn_from(0.06, 0.1, R)
    assert f.depth == pytest.approx(chord_sagitta(R, 0.06), rel=1e-15)
    assert f.length == 0.1 and f.input == "trajectory"
    with pytest.raises(ParameterError, match="grows longer"):
        RoundedFlat.worn_from(0.06, 0.05, R)


def test_pieringer_raw_and_trajectory_differ_for_a_new_flat_and_agree_for_a_long_rounded_one():
    # Pieringer, Kropp & Nielsen (Wear 2014): the input that feeds the contact matters for a sharp-edged new
    # flat and hardly for a long, shallow rounded one, where the wheel follows the dip. Measured here with the
    # linear law: +5.2 % for the 60 mm new flat at 80 km/h, 0.07 % for 0.2 mm x 200 mm rounded. With the Hertz
    # law the new flat's raw peak is 12 % below the path's (336 against 383 kN; at 100 km/h 6.6 % below): the
    # input still matters, the other way round; the rounded flat's 0.07 % is the same under either law
    for law, sign in (("linear", 1), ("hertz", -1)):
        new = peak(NewFlat(length=0.06, input="raw"), contact=law) / peak(NewFlat(length=0.06), contact=law) - 1
        worn = (peak(RoundedFlat(depth=0.2e-3, length=0.2, input="raw"), contact=law)
                / peak(RoundedFlat(depth=0.2e-3, length=0.2), contact=law) - 1)  # fmt: skip
        assert sign * new > 0.03, law  # clearly different: the raw chord is a dip the wheel cannot follow
        assert 0 <= worn < 0.005, law  # trajectory <= raw everywhere, and here nearly equal
        assert worn < abs(new) / 10, law


@pytest.mark.parametrize("make", [lambda **a: Flat(**a), lambda **a: NewFlat(**a)], ids=["cosine", "new"])
def test_a_flat_met_at_another_angle_gives_the_same_impact_up_to_the_time_grid(make):
    # time-invariance: moving the flat only moves the impact in time, from the same static state; what changes
    # is where the flat's ends fall between time steps, an error that shrinks with dt (at 80 km/h: 2e-4 of
    # the new flat's peak at dt = 10 us, 4e-6 at 5 us)
    diffs = []
    for dt in (1e-5, 5e-6):
        a, b = peak(make(), dt=dt), peak(make(angle=2.0), dt=dt)
        diffs.append(abs(b - a) / a)
    assert diffs[0] < 1e-3
    assert diffs[1] < diffs[0] or diffs[1] < 1e-5


def test_a_second_flat_after_the_first_does_not_change_the_first_impact():
    # causality: the flat met later cannot change the impact before it. The second flat makes the first's
    # path come from the sampled profile instead of the chord's closed form: 1e-10 m of difference, < 1 N
    kw = {"speed_kmh": V_KMH, "revolutions": 1.0}
    first = NewFlat(angle=math.pi / 2)
    alone = wf.simulate(flat=first, **kw)
    both = wf.simulate(flat=[NewFlat(angle=3 * math.pi / 2), first], **kw)
    xi = (V_KMH / 3.6) * alone.series["t"] / (2 * math.pi * R)
    w = (xi > 0.2) & (xi < 0.3)
    assert both.series["Q"][w].max() == pytest.approx(alone.series["Q"][w].max(), abs=1.0)
    # the second flat gives its own impact in the same window
    later = (xi > 0.7) & (xi < 0.8)
    assert both.series["Q"][later].max() > 2.5 * wf.presets.wagon("esx-loaded").static_load
    assert alone.series["Q"][later].max() < 1.1 * wf.presets.wagon("esx-loaded").static_load


def test_flats_that_overlap_or_mix_inputs_are_refused():
    with pytest.raises(ParameterError, match="overlap"):
        wf.Scenario.build(flat=[NewFlat(angle=3.0), NewFlat(angle=3.05)])
    with pytest.raises(ParameterError, match="one input mode"):
        wf.Scenario.build(flat=[Flat(), Flat(angle=1.0, input="trajectory")])


def test_an_angle_in_degrees_or_one_that_starts_on_the_flat_is_refused():
    with pytest.raises(ParameterError, match="is it in degrees"):
        NewFlat(angle=180.0)
    with pytest.raises(ParameterError, match="under the wheel at the start"):
        wf.Scenario.build(flat=NewFlat(angle=0.03))


def write_cosine_csv(path, samples: int, depth=0.2e-3, length=0.06, header="angle [deg], depth [mm]"):
    """The paper's flat written as a measured profile, as a gauge would: angle [deg], depth [mm]."""
    ang = np.arange(samples) * 360.0 / samples
    s = (np.radians(ang) - math.pi) * R + 0.5 * length
    d = np.where((s >= 0) & (s <= length), 0.5 * depth * (1 - np.cos(2 * math.pi * s / length)), 0.0)
    lines = ["# the paper's flat, 0.2 mm x 60 mm, at 180 deg", header]
    lines += [f"{float(a)!r}, {float(x) * 1e3!r}" for a, x in zip(ang, d, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return length / (2 * math.pi * R / samples)  # samples over the flat


@pytest.mark.parametrize("mode", ["raw", "trajectory"])
def test_a_csv_profile_of_the_papers_flat_gives_the_built_in_result(tmp_path, mode):
    # the file samples the flat every 0.1 deg (0.87 mm of tread, 69 samples over it); read linearly between
    # samples, the profile differs from Eq. (12) by at most e/2 (2 pi / 2l)^2 ds^2 / 8 = 1.0e-7 m, and the
    # peak force by no more than that difference pressed into the contact spring kH (1.12 GN/m): 117 N
    # (measured: 35 N raw, 32 N trajectory; 8 N with 7200 samples)
    csv = tmp_path / "cosine.csv"
    write_cosine_csv(csv, 3600)
    ds = 2 * math.pi * R / 3600
    bound = 0.5 * 0.2e-3 * (2 * math.pi / 0.06) ** 2 * ds**2 / 8
    kH = wf.simulate(**KW).contact_stiffness
    measured = peak(read_profile(csv, R, input=mode))
    built_in = peak(Flat(depth=0.2e-3, length=0.06, input=mode))
    assert abs(measured - built_in) <= kH * bound


def test_a_csv_profile_in_positions_and_deviations_reads_as_the_same_wheel(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    write_cosine_csv(a, 720)
    ang = np.arange(720) * 0.5
    rows = np.loadtxt(a, delimiter=",", skiprows=2)
    b.write_text(
        "position [m], deviation [um]\n"
        + "\n".join(f"{float(x)!r}, {-float(d) * 1e3!r}" for x, d in zip(np.radians(ang) * R, rows[:, 1], strict=True))
        + "\n"
    )
    pa, pb = read_profile(a, R), read_profile(b, R)
    assert np.allclose(pa.angles, pb.angles, rtol=0, atol=1e-12)
    assert np.allclose(pa.depths, pb.depths, rtol=0, atol=1e-15)
    assert pa.sha256 != "" and pa.file_sha256 != pb.file_sha256

"""Rail defects (issue 14, item 3): a dip in the rail is the same input as the same dip in the wheel, met once;
bad rail defects are refused in one line."""

from __future__ import annotations

import math

import numpy as np
import pytest

import wheelflat as wf
from wheelflat import Flat, ParameterError
from wheelflat.inputs.rail import DIP_SAMPLES, DippedJoint, RailDip, parse_rail_defect

R = 0.5


def test_a_dip_in_the_rail_is_the_same_dip_in_the_wheel_on_its_first_passage():
    # fed raw, the paper's flat at half a revolution and a rail dip of the same shape at x = 0 (where that
    # flat's centre meets the rail) give the wheel the same r(t) over the first passage: the same force to
    # the dip's sampling error, d/2 (2 pi / L)^2 ds^2 / 8 = 7.4e-10 m (ds = L / 1000), times kH (1.1 GN/m): < 1 N
    # (the linear law, whose kH the bound takes; the Hertz law's stiffness at the peak, 1.5 Q / delta, is twice it)
    kw = {"speed_kmh": 80.0, "revolutions": 0.8, "contact": "linear"}
    wheel = wf.simulate(flat=Flat(depth=0.3e-3, length=0.06), **kw)
    rail = wf.simulate(flat=Flat(depth=0.0), rail=[RailDip(depth=0.3e-3, length=0.06, position=0.0)], **kw)
    ds = 0.06 / (DIP_SAMPLES - 1)
    bound = 0.5 * 0.3e-3 * (2 * math.pi / 0.06) ** 2 * ds**2 / 8
    assert np.max(np.abs(wheel.series["r"] - rail.series["r"])) <= bound * 1.001
    assert np.max(np.abs(wheel.series["Q"] - rail.series["Q"])) < 1.0
    assert wheel.metrics["contact_force_max_N"] > 1.2 * wheel.wagon.static_load  # an impact, not a no-op


def test_a_dipped_joint_is_a_v_of_its_total_angle():
    j = DippedJoint(angle=0.012, length=1.5, position=2.0)
    x, r = j.samples()
    slopes = np.diff(r) / np.diff(x)
    assert slopes[0] - slopes[1] == pytest.approx(j.angle, rel=1e-12)  # the running surface turns by 2 alpha
    assert j.depth == pytest.approx(0.5 * j.angle * 0.5 * j.length)


def test_a_rail_defect_met_only_after_the_window_is_warned_about():
    with pytest.warns(UserWarning, match="before it begins"):
        wf.simulate(rail=[RailDip(position=30.0)], speed_kmh=80.0, revolutions=1.0, metrics_only=True)


@pytest.mark.parametrize(
    "text, needle",
    [
        ("squat:depth=1", "the kind 'squat' is not one of joint, dip"),
        ("joint:angel=10", "'angel=10' is not one of angle=, length=, at="),
        ("joint:angle=ten", "angle = 'ten' is not a number"),
        ("joint:angle=100", r"rail.angle = 100 mrad \(0.1 rad\) is outside the plausible range \[0, 60\] mrad"),
        ("dip:depth=50", r"rail.depth = 50 mm .* is outside the plausible range \[0, 5\] mm"),
    ],
)
def test_a_bad_rail_defect_is_refused_in_one_line(text, needle):
    with pytest.raises(ParameterError, match=needle) as e:
        parse_rail_defect(text)
    assert "\n" not in str(e.value)


def test_a_rail_defect_under_the_wheel_at_the_start_or_overlapping_another_is_refused():
    with pytest.raises(ParameterError, match="under the wheel at the start"):
        wf.Scenario.build(rail=[DippedJoint(length=2.0, position=-math.pi * R)])
    with pytest.raises(ParameterError, match="overlap"):
        wf.Scenario.build(rail=[RailDip(position=1.0), RailDip(position=1.02)])


def test_a_measured_rail_read_from_csv_is_the_defect_it_records(tmp_path):
    # a survey of the rail dip, written as a gauge would (position [mm], height [um], the negative of a
    # depth), read back: the same samples, so the same run to rounding
    from wheelflat.inputs.rail import read_rail_profile

    dip = RailDip(depth=0.4e-3, length=0.08, position=0.5)
    x, r = dip.samples()
    f = tmp_path / "rail.csv"
    f.write_text("# a squat\nposition [mm], height [um]\n" + "\n".join(
        f"{float(a) * 1e3!r}, {-float(b) * 1e6!r}" for a, b in zip(x, r, strict=True)) + "\n")  # fmt: skip
    measured = read_rail_profile(f)
    assert np.allclose(measured.positions, x, rtol=0, atol=1e-15) and np.allclose(measured.depths, r, atol=1e-18)
    kw = {"speed_kmh": 80.0, "revolutions": 1.0, "metrics_only": True, "flat": Flat(depth=0.0)}
    a = wf.simulate(rail=[dip], **kw).metrics["contact_force_max_N"]
    b = wf.simulate(rail=[measured], **kw).metrics["contact_force_max_N"]
    assert b == pytest.approx(a, rel=1e-9)
    with pytest.raises(ParameterError, match="increase evenly"):
        read_rail_profile(f.write_text("position [m], depth [mm]\n0, 0\n0.1, 0.1\n0.15, 0\n") and f)

"""Speed advice (wheelflat limit, issue 16): the limit against runs just below and above it, the cases without
one, and bad input."""

from __future__ import annotations

import json

import pytest

import wheelflat
from wheelflat.cli import main
from wheelflat.model.scenario import Scenario
from wheelflat.study.limit import speed_limit


def test_the_limit_is_below_the_threshold_and_a_resolution_above_it_is_not():
    # the loaded wagon, the default flat: the peak force grows with the speed above 25 km/h and passes 150 kN
    # near 95 km/h; the limit's own run stays below, the run a resolution above it reaches it, and so does no
    # grid speed below the limit
    case = Scenario.build(wagon="esx-loaded", speed_kmh=60)
    settings = wheelflat.SolverSettings()
    grid = [v / 3.6 for v in (60.0, 70.0, 80.0, 90.0, 100.0, 110.0)]
    found = speed_limit(case, settings, "contact_force_max_N", 150e3, grid, 1.0 / 3.6)
    assert found.reached and 90.0 < found.speed_limit_km_h < 100.0 and 0 < found.resolution_km_h <= 1.0
    below = wheelflat.simulate(wagon="esx-loaded", speed_kmh=found.speed_limit_km_h, metrics_only=True)
    above = wheelflat.simulate(wagon="esx-loaded", speed_kmh=found.speed_limit_km_h + found.resolution_km_h,
                               metrics_only=True)  # fmt: skip
    assert below.metrics["contact_force_max_N"] < 150e3 <= above.metrics["contact_force_max_N"]
    assert all(q < 150e3 for v, q in found.curve if v <= found.speed_limit_km_h)
    assert found.grid_step_km_h == 10.0 and found.threshold == 150.0 and found.threshold_unit == "kN"


def test_a_limit_on_the_rail_foots_stress_is_checked_by_runs_below_and_above_it():
    # the same wagon and flat, the rail foot's tension (issue 16, item 3: "also for rail stress, MPa"): 65 MPa is
    # passed near 69 km/h (the stress grows with the speed there: 60.8 MPa at 40 km/h, 66.5 at 80)
    case = Scenario.build(wagon="esx-loaded", speed_kmh=60)
    settings = wheelflat.SolverSettings()
    grid = [v / 3.6 for v in (40.0, 60.0, 80.0)]
    found = speed_limit(case, settings, "rail_foot_stress_max_Pa", 65e6, grid, 2.0 / 3.6)
    assert found.reached and 60.0 < found.speed_limit_km_h < 80.0 and found.threshold_unit == "MPa"
    below, above = (wheelflat.simulate(wagon="esx-loaded", speed_kmh=v).metrics["rail_foot_stress_max_Pa"]
                    for v in (found.speed_limit_km_h, found.speed_limit_km_h + found.resolution_km_h))  # fmt: skip
    assert below < 65e6 <= above


def test_a_threshold_never_reached_or_reached_at_once():
    case = Scenario.build(wagon="esx-loaded", speed_kmh=60)
    settings = wheelflat.SolverSettings(revolutions=1.0)
    grid = [v / 3.6 for v in (60.0, 80.0)]
    never = speed_limit(case, settings, "contact_force_max_N", 500e3, grid, 1.0)
    assert not never.reached and never.speed_limit_km_h == 80.0 and never.resolution_km_h == 0.0
    at_once = speed_limit(case, settings, "contact_force_max_N", 101e3, grid, 1.0)
    assert at_once.reached and at_once.speed_limit_km_h is None


def test_limit_json_and_plot(tmp_path, capsys):
    png = tmp_path / "limit.png"
    args = ["limit", "--threshold", "150", "--speed", "80:110", "--step", "10", "--resolution", "2"]
    assert main([*args, "--json", "--plot", str(png)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {"speed_limit_km_h", "resolution_km_h", "quantity", "threshold"} <= set(doc)
    assert doc["quantity"] == "contact_force_max_N" and doc["threshold"] == 150.0
    assert 90.0 < doc["speed_limit_km_h"] < 100.0 and doc["resolution_km_h"] <= 2.0
    assert png.stat().st_size > 10_000 and doc["files"] == [str(png)]


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--threshold", "90"], "--threshold = 90 kN is not above the quantity's static value 100 kN"),
        (["--threshold", "20", "--quantity", "rail_bending_moment_max"], "static value 20.69 kN m"),  # P / (4 beta)
        (["--threshold", "50", "--quantity", "rail_foot_stress_max"], "static value 54.83 MPa"),  # over W_foot
        (["--threshold", "150", "--quantity", "stress"], "--quantity = 'stress' is not one of contact_force_max"),
        (["--threshold", "150", "--speed", "120:10"], "--speed = '120:10': a range start:stop runs up from its start"),
        (["--threshold", "150", "--speed", "fast"], "--speed = 'fast': give a speed [km/h]"),
        (["--threshold", "150", "--step", "0"], "--step = 0 km/h"),
        (["--threshold", "150", "--resolution", "-1"], "--resolution = -1 km/h"),
    ],
)
def test_bad_limits_are_one_line_errors(extra, needle, capsys):
    assert main(["limit", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and "Traceback" not in err[0]

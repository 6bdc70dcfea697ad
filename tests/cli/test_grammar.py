"""One grammar for the command line (issue 29, item 7): speeds read alike in every command, with their unit where
one is written; a bare ``wheelflat`` prints the help."""

from __future__ import annotations

import json

import pytest

from wheelflat.cli import main
from wheelflat.cli.limit import speed_grid
from wheelflat.params.files import speed_values
from wheelflat.params.parameters import ParameterError
from wheelflat.study.spec import build_spec


def test_a_bare_wheelflat_prints_the_help_not_a_usage_error(capsys):
    assert main([]) == 0
    out, err = capsys.readouterr()
    assert out.startswith("Usage: wheelflat") and "Commands:" in out and "run" in out
    assert err == ""


@pytest.mark.parametrize(
    "text, speeds",
    [
        ("120", [120.0]),
        ("120 km/h", [120.0]),
        ("10 m/s", [36.0]),  # 10 m/s = 36 km/h exactly
        ("40,80", [40.0, 80.0]),
        ("40, 80 km/h", [40.0, 80.0]),
        ("10,20 m/s", [36.0, 72.0]),
        ("10:50", [10.0, 20.0, 30.0, 40.0, 50.0]),  # start:stop: the step is 10 km/h
        ("10:30:5", [10.0, 15.0, 20.0, 25.0, 30.0]),
        ("10:35:10", [10.0, 20.0, 30.0]),  # the stop is a bound, not a speed, where the steps do not land on it
        ("10:30 m/s", [36.0, 46.0, 56.0, 66.0, 76.0, 86.0, 96.0, 106.0]),  # 36 to 108 km/h, 10 km/h apart
    ],
)
def test_speeds_are_read_in_one_grammar(text, speeds):
    assert speed_values(text) == pytest.approx(speeds, rel=1e-12)


@pytest.mark.parametrize(
    "text, needle",
    [("fast", "give a speed [km/h]"), ("10:20:30:40", "a range is start:stop"), ("10:120:-10", "goes away"),
     ("10:x", "must be numbers"), ("nan:30", "finite"), ("1:1e9:0.001", "more than")],
)  # fmt: skip
def test_a_speed_that_is_not_one_is_refused_naming_the_option(text, needle):
    with pytest.raises(ParameterError, match="--speed") as e:
        speed_values(text)
    assert needle in str(e.value)


def test_a_study_takes_the_speeds_as_run_and_limit_do():
    # sweep --speed 10:30 used to be refused ("a range is start:stop:step"): the step is 10 km/h, as in limit's
    # grammar; the values of a range with its step are as before, so a study's case keys do not change
    assert build_spec(options={"speed": "10:30"}).axes["speed"] == [10.0, 20.0, 30.0]
    assert build_spec(options={"speed": "10:30:10"}).axes["speed"] == [10.0, 20.0, 30.0]
    assert build_spec(options={"speed": "10,20 m/s"}).axes["speed"] == [36.0, 72.0]
    assert build_spec(options={"speed": "10:120:2.5"}).axes["speed"][-2:] == [117.5, 120.0]


def test_a_speed_limits_grid_is_a_range_with_its_step_or_a_list():
    speeds, name = speed_grid("10:120", None)  # the limit's own step, 5 km/h
    assert speeds == [10.0 + 5 * i for i in range(23)] and name == "the 5 km/h grid"
    assert speed_grid("10:120:5", None) == (speeds, name)
    assert speed_grid("10:120", 5.0) == (speeds, name)
    assert speed_grid("10:118", 5.0)[0][-2:] == [115.0, 118.0]  # the grid ends on the range's stop
    assert speed_grid("120,40,80", None) == ([40.0, 80.0, 120.0], "the grid 40, 80, 120 km/h")
    assert speed_grid("3:33 m/s", None)[0][:2] == pytest.approx([10.8, 15.8], rel=1e-12)


@pytest.mark.parametrize(
    "args, needle",
    [
        (["limit", "--threshold", "150", "--speed", "10:120:5", "--step", "5"], "give the step once"),
        (["limit", "--threshold", "150", "--speed", "120:10:-5"], "a range goes up"),
        (["limit", "--threshold", "150", "--speed", "60"], "at least two speeds"),
        (["limit", "--threshold", "150", "--speed", "40,80", "--step", "5"], "--step is the step of a range"),
        (["limit", "--threshold", "150", "--speed", "10:20", "--step", "50"], "a step within the range"),
        (["run", "--speed", "40,80"], "a run has one"),
        (["run", "--speed", "120 mph"], "--speed = '120 mph'"),
    ],
)
def test_speeds_a_command_cannot_take_are_refused_in_one_line(args, needle, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.strip().splitlines()) == 1, err


def test_a_run_takes_its_speed_with_a_unit(capsys):
    assert main(["run", "--json", "--revolutions", "0.6", "--speed", "80"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(["run", "--json", "--revolutions", "0.6", "--speed", "80 km/h"]) == 0
    assert json.loads(capsys.readouterr().out) == plain
    assert main(["run", "--json", "--revolutions", "0.6", "--speed", "20 m/s"]) == 0  # 72 km/h
    assert json.loads(capsys.readouterr().out)["speed_km_h"] == pytest.approx(72.0, rel=1e-12)


@pytest.mark.parametrize(
    "with_unit, plain",
    [
        (["--flat-depth", "0.4 mm"], ["--flat-depth", "0.4"]),
        (["--flat-depth", "400 um"], ["--flat-depth", "0.4"]),
        (["--flat-length", "8 cm"], ["--flat-length", "80"]),
        (["--dt", "10 us"], ["--dt", "1e-5"]),
        (["--contact-stiffness", "1.12 GN/m"], ["--contact-stiffness", "1120"]),
    ],
)
def test_a_number_option_takes_its_value_with_a_unit(with_unit, plain, capsys):
    # the option's own unit (mm, s, MN/m) or its SI unit with any SI prefix: the same case as the plain number
    base = ["run", "--json", "--revolutions", "0.6"]
    assert main([*base, *with_unit]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main([*base, *plain]) == 0
    assert a == json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("args", [["--flat-depth", "0.4 kg"], ["--flat-depth", "deep"], ["--dt", "10 um"]])
def test_a_number_with_another_unit_is_refused_naming_the_option_and_its_unit(args, capsys):
    assert main(["run", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: {args[0]} = {args[1]!r}: give a number [") and len(err.splitlines()) == 1


def test_the_instruments_positions_cutoffs_and_rates_take_their_units(capsys):
    base = ["run", "--json", "--revolutions", "1.2", "--speed", "80"]
    assert main([*base, "--at", "0.3,0.9", "--wild", "-0.6", "--wild-cutoff", "1000", "--axlebox-cutoff", "2000",
                 "--signal-rate", "50000"]) == 0  # fmt: skip
    plain = json.loads(capsys.readouterr().out)
    assert main([*base, "--at", "30 cm,0.9 m", "--wild", "-60 cm", "--wild-cutoff", "1 kHz", "--axlebox-cutoff",
                 "2 kHz", "--signal-rate", "50 kHz"]) == 0  # fmt: skip
    assert json.loads(capsys.readouterr().out) == plain
    assert main([*base, "--at", "0.3 kg"]) == 2
    assert "'0.3 kg' is not a number (track positions [m]" in capsys.readouterr().err


def test_a_limits_threshold_step_and_resolution_take_their_units(capsys):
    base = ["limit", "--json", "--speed", "40:80"]
    assert main([*base, "--threshold", "160", "--step", "20", "--resolution", "3.6"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main([*base, "--threshold", "0.16 MN", "--step", "20 km/h", "--resolution", "1 m/s"]) == 0
    assert json.loads(capsys.readouterr().out) == plain
    for bad, needle in (("inf", "give a finite threshold [kN]"), ("160 MPa", "give a number [kN] or one with")):
        assert main([*base, "--threshold", bad]) == 2
        assert needle in capsys.readouterr().err


def test_a_studys_flat_sizes_take_their_units_item_by_item():
    from wheelflat.study.spec import parse_values

    assert parse_values("flat_depth", "0.2,400 um,0.06 cm") == [0.2, 0.4, 0.6]
    assert parse_values("flat_length", [60, "8 cm"]) == [60.0, 80.0]
    from wheelflat import ParameterError

    with pytest.raises(ParameterError, match="--flat-depth"):
        parse_values("flat_depth", "0.2,4 kg")

"""Bad input, table-driven, through the CLI and the API: exit code 2, one line, the parameter named."""

from __future__ import annotations

import math
import re
import signal
import subprocess
import sys

import pytest

import wheelflat
from wheelflat import Contact, Flat, ParameterError, SolverSettings, Track, Wagon, presets
from wheelflat.cli import main

# (CLI arguments, text the one-line message must contain)
CLI_CASES = [
    # presets and choices
    (["run", "--wagon", "esx-loded"], "esx-loded"),
    (["run", "--track", "slab-track"], "slab-track"),
    (["run", "--contact", "elastic"], "--contact"),
    (["run", "--solver", "magic"], "solver"),
    # values, units, plausibility
    (["run", "--speed", "3300"], "speed"),
    (["run", "--speed", "0"], "speed"),
    (["run", "--speed", "-40"], "speed"),
    (["run", "--speed", "nan"], "speed"),
    (["run", "--speed", "inf"], "speed"),
    (["run", "--speed", "fast"], "--speed"),
    (["run", "--flat-depth", "60", "--flat-length", "0.2"], "swapped"),
    (["run", "--flat-shape", "oval"], "--flat-shape = 'oval' is not one of cosine, new, rounded, profile"),
    (["run", "--flat-shape", "rounded"], "--flat-shape rounded needs --flat-depth MM, or --flat-new-length MM"),
    (["run", "--flat-shape", "profile"], "--flat-shape profile needs --flat-profile FILE.csv"),
    (["run", "--flat-angle", "400"], "--flat-angle = 400 deg is outside [0, 360) deg"),
    (["run", "--flat-angle", "1"], "flat.angle = 1 deg puts the flat under the wheel at the start"),
    (["run", "--flat-angle", "180", "--flat-angle", "182"], "flats 1 and 2 overlap on the wheel"),
    (["run", "--flat-new-length", "60"], "--flat-new-length is the new flat a rounded one wore from"),
    (["run", "--flat-input", "centre"], "--flat-input = 'centre'"),
    (["run", "--flat-shape", "new", "--flat-depth", "0.2"], "disagrees with a new flat 60 mm long"),
    (["run", "--flat-shape", "new", "--flat-length", "500"], "flat.length = 500 mm"),
    (["run", "--flat-depth", "-0.2"], "flat.depth"),
    (["run", "--flat-depth", "7"], "flat.depth"),
    (["run", "--flat-length", "0"], "flat.length"),
    (["run", "--flat-length", "500"], "flat.length"),
    (["run", "--flat-depth", "1.2", "--flat-length", "60"], "chord depth"),
    (["run", "--contact-stiffness", "1120e6"], "contact.stiffness"),
    (["run", "--contact-stiffness", "0"], "contact.stiffness"),
    # numerical validity
    (["run", "--dt", "1e-4"], "solver.dt"),
    (["run", "--dt", "4e-5", "--contact", "hertz"], "solver.dt"),
    (["run", "--dt", "0"], "solver.dt"),
    (["run", "--dt", "-1e-5"], "solver.dt"),
    (["run", "--revolutions", "0"], "solver.revolutions"),
    (["run", "--revolutions", "1e6"], "solver.revolutions"),
    (["run", "--revolutions", "150", "--speed", "10", "--dt", "1e-7"], "--metrics-only"),
    # command-line mistakes
    (["run", "--plot"], "--out"),
    (["run", "--metrics-only", "--out", "x"], "--metrics-only"),
    (["run", "--no-such-flag"], "no-such-flag"),
    (["sweep", "--out", "s.txt"], ".nc"),
    (["sweep", "--out", "s.nc", "--speed", "10:120:-10"], "--speed"),
    (["sweep", "--out", "s.nc", "--set", "wagon.spring=1e6"], "wagon.spring"),
    (["sweep", "--out", "s.nc", "--set", "track.E=210e6"], "track.rail_modulus"),
    (["sweep", "--out", "s.nc", "--flat-depth", "0.2,1.5"], "flat_depth=1.5"),
    (["sweep", "--out", "s.nc", "--spec", "does-not-exist.toml"], "--spec"),
    (["sweep", "--out", "s.nc", "--start-method", "clone"], "--start-method"),
    (["plot", "does-not-exist.nc"], "does-not-exist.nc"),
    (["run", "--revolutions", "0.3", "--out", "/proc/no-such-dir"], "cannot write"),
    (["sweep", "--out", "s.nc", "--set", "wagon.Mc=-5"], "wagon.carbody_mass = -5 kg"),
]


@pytest.mark.parametrize("args, needle", CLI_CASES, ids=[" ".join(a) for a, _ in CLI_CASES])
def test_cli_bad_input(args, needle, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = [ln for ln in captured.err.strip().splitlines() if not ln.startswith("warning:")]
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err and needle in lines[0]


def test_many_distinct_cases():
    assert len(CLI_CASES) >= 30 and len({tuple(a) for a, _ in CLI_CASES}) == len(CLI_CASES)


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda t: Track(**(t | {"rail_modulus": 210e6})), re.escape("did you mean 2.1e+11 Pa")),
        (lambda t: Track(**(t | {"rail_inertia": 3055.0})), "track.rail_inertia"),
        (lambda t: Track(**(t | {"rail_mass": math.nan})), "track.rail_mass"),
        (lambda t: Track(**(t | {"pad_stiffness": 119.266})), "track.pad_stiffness"),
        (lambda t: Track(**(t | {"ballast_damping": -1.0})), "track.ballast_damping"),
        (lambda t: Track(**(t | {"sleeper_mass": "230"})), "track.sleeper_mass"),
    ],
)
def test_api_track_values(make, needle):
    with pytest.raises(ParameterError, match=needle):
        make(presets.track("ballasted-concrete").to_dict())


@pytest.mark.parametrize(
    "change, needle",
    [
        ({"carbody_mass": -9350.0}, "wagon.carbody_mass"),
        ({"wheel_mass": 65_000.0}, "wagon.wheel_mass"),
        ({"wheel_radius": 500.0}, "did you mean 0.5 m"),
        ({"suspension_stiffness": 2.57}, "wagon.suspension_stiffness"),
        ({"friction_kinetic": 3.3}, "wagon.friction_kinetic"),
        ({"friction_static": True}, "wagon.friction_static"),
        ({"gravity": 1.0}, "wagon.gravity"),
    ],
)
def test_api_wagon_values(change, needle):
    with pytest.raises(ParameterError, match=needle):
        presets.wagon("esx-loaded").replace(**change)


def test_api_other_groups():
    with pytest.raises(ParameterError, match="contact.law"):
        Contact(law="plastic")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="did you mean"):
        Contact(hertz_constant=11.86e7)
    with pytest.raises(ParameterError, match="solver.wavenumbers"):
        SolverSettings(wavenumbers=8)
    with pytest.raises(ParameterError, match="unknown parameter"):
        Wagon.replace(presets.wagon("esx-loaded"), spring=1.0)
    with pytest.raises(ParameterError, match="did you give km/h"):
        wheelflat.simulate(speed=300.0)
    # a light rail on very soft supports: critical speed 93 m/s (336 km/h)
    soft = presets.track("ballasted-concrete").replace(
        rail_inertia=1e-6, rail_mass=120.0, pad_stiffness=1e6, ballast_stiffness=1e6,
        rail_section_modulus_head=None, rail_section_modulus_foot=None,  # (UIC 60's do not fit that I)
    )  # fmt: skip
    with pytest.raises(ParameterError, match="critical speed"):  # 70 m/s said as such: past the km/h guard
        wheelflat.simulate(track=soft, speed="70 m/s", flat=Flat(depth=0.0))
    with pytest.warns(UserWarning, match="critical speed"):
        wheelflat.simulate(track=soft, speed=50.0, flat=Flat(depth=0.0), revolutions=0.1, solver="reference")
    with pytest.raises(ParameterError, match="metrics_only"):
        wheelflat.simulate(solver="reference", metrics_only=True)


def test_non_finite_state_stops_the_run_naming_step_and_time(monkeypatch, tmp_path, capsys):
    import wheelflat.solve.reference
    from wheelflat.params.parameters import NumericalError

    real = wheelflat.solve.reference.contact_force
    calls = {"n": 0}

    def flaky(*args):
        calls["n"] += 1
        return math.nan if calls["n"] == 500 else real(*args)

    monkeypatch.setattr(wheelflat.solve.reference, "contact_force", flaky)
    with pytest.raises(NumericalError, match=r"non-finite state at step 500 \(t = 0.005 s\)"):
        wheelflat.simulate(solver="reference", revolutions=0.1)
    calls["n"] = 0
    assert main(["run", "--solver", "reference", "--revolutions", "0.1", "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert "non-finite state at step 500" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()  # nothing written


def test_existing_results_are_kept_without_force(tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["run", "--revolutions", "0.6", "--out", str(out)]) == 0
    before = (out / "run.json").read_bytes()
    assert main(["run", "--revolutions", "0.7", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err and (out / "run.json").read_bytes() == before
    assert main(["run", "--revolutions", "0.7", "--out", str(out), "--force"]) == 0
    assert (out / "run.json").read_bytes() != before
    (tmp_path / "figs").mkdir()
    (tmp_path / "figs" / "summary.md").write_text("mine")
    assert main(["reproduce", "--out", str(tmp_path / "figs")]) == 2
    assert (tmp_path / "figs" / "summary.md").read_text() == "mine"


def test_settings_types(tmp_path):
    with pytest.raises(ParameterError, match="whole number"):
        SolverSettings(wavenumbers=640.5)  # type: ignore[arg-type]
    f = tmp_path / "s.toml"
    f.write_text('[solver]\ndt = "fast"\n')
    from wheelflat.study.spec import build_spec

    with pytest.raises(ParameterError, match="solver.dt = 'fast' is not a number"):
        build_spec(spec_file=f)
    f.write_text('[solver]\ndt = "10 us"\n')  # a value with its unit, SI-prefixed (u = micro)
    assert build_spec(spec_file=f).settings.dt == 1e-5
    f.write_text("[solver]\ntimestep = 1e-5\n")
    with pytest.raises(ParameterError, match="timestep"):
        build_spec(spec_file=f)


def test_internal_error_hides_traceback_unless_debug(monkeypatch, capsys):
    import wheelflat.solve.reference

    def boom(*args, **kw):
        raise RuntimeError("boom")

    monkeypatch.setattr(wheelflat.solve.reference, "solve_system", boom)
    assert main(["run", "--solver", "reference"]) == 1
    err = capsys.readouterr().err
    assert "internal error: RuntimeError: boom" in err and "Traceback" not in err and "--debug" in err
    assert main(["--debug", "run", "--solver", "reference"]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_ctrl_c_wrapped_in_another_error_is_an_interrupt(monkeypatch, capsys):
    """Python 3.11 wraps a KeyboardInterrupt that lands while an imported module makes a class in a RuntimeError
    ("Error calling __set_name__"; a sweep interrupted at 20 % once said "internal error" so): the command
    ends interrupted (130, one line), and an error that Ctrl-C did not cause is still an internal one."""
    import wheelflat.solve.reference
    from wheelflat._util.signals import INTERRUPTED

    def wrapped(*args, **kw):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as e:
            raise RuntimeError("Error calling __set_name__ on 'Field' instance 'prefix'") from e

    monkeypatch.setattr(wheelflat.solve.reference, "solve_system", wrapped)
    assert main(["run", "--solver", "reference"]) == INTERRUPTED
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("interrupted") and "internal error" not in err[0]

    def unrelated(*args, **kw):
        try:
            raise ValueError("first")
        except ValueError as e:
            raise RuntimeError("boom") from e

    monkeypatch.setattr(wheelflat.solve.reference, "solve_system", unrelated)
    assert main(["run", "--solver", "reference"]) == 1
    assert "internal error: RuntimeError: boom" in capsys.readouterr().err


def test_ctrl_c_before_the_command_line_answers_it_ends_the_program_interrupted():
    """Ctrl-C that lands after the command line has loaded but before its own handler is in place (its first
    lines: once in 200 interrupted sweeps it printed a traceback) ends the program as any Ctrl-C does: one
    `interrupted` line, by SIGINT, no traceback."""
    code = (
        "import sys, wheelflat.cli.entry as cli\n"
        "def early(args):\n    raise KeyboardInterrupt\n"
        "cli._refuse_odd_numbers = early\n"
        "sys.argv = ['wheelflat', 'run']\n"
        "from wheelflat.__main__ import program\nprogram()\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == -signal.SIGINT and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.strip().splitlines() == ["interrupted"]


def test_warnings_go_to_stderr_not_into_json():
    # a window without a complete passage of the flat warns (and says so in the metrics)
    proc = subprocess.run([sys.executable, "-m", "wheelflat", "run", "--json", "--revolutions", "0.4"],
                          capture_output=True, text=True, check=True)  # fmt: skip
    import json

    assert json.loads(proc.stdout)["flat_passages"] == 0  # stdout is exactly the JSON object
    assert "warning: solver.revolutions = 0.4 rev holds no complete passage" in proc.stderr

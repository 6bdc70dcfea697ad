"""The rail's beam on the command line (issue 31, item 4): --rail-beam for run, limit and sweep, the preset
ballasted-concrete-timoshenko, a parameter file's [track] rail_beam, and the refusals."""

from __future__ import annotations

import json

import pytest
import xarray as xr

from wheelflat.cli import main


def run_json(capsys, *args: str) -> dict:
    assert main(["run", "--json", "--revolutions", "0.6", *args]) == 0
    return json.loads(capsys.readouterr().out)


def test_rail_beam_makes_the_seed_track_s_rail_timoshenko_s_and_names_it(capsys):
    doc = run_json(capsys, "--rail-beam", "timoshenko")
    track = doc["parameters"]["track"]
    assert track["rail_beam"] == "timoshenko"
    assert (track["rail_area"], track["rail_shear_modulus"], track["rail_shear_coefficient"]) == (76.70e-4, 81e9, 0.4)
    assert track["name"] == "ballasted-concrete, timoshenko rail"
    # the preset is the same track, and the Euler-Bernoulli rail stays the default, unchanged
    preset = run_json(capsys, "--track", "ballasted-concrete-timoshenko")
    assert preset["contact_force_max_N"] == doc["contact_force_max_N"]
    plain = run_json(capsys)
    assert "rail_beam" not in plain["parameters"]["track"]
    assert plain["contact_force_max_N"] > doc["contact_force_max_N"]  # the shear softens the impact
    back = run_json(capsys, "--track", "ballasted-concrete-timoshenko", "--rail-beam", "euler-bernoulli")
    assert back["contact_force_max_N"] == plain["contact_force_max_N"]


def test_a_parameter_file_takes_the_beam(tmp_path, capsys):
    spec = tmp_path / "t.toml"
    spec.write_text('[track]\nrail_beam = "timoshenko"\nrail_shear_coefficient = 0.34\n')
    doc = run_json(capsys, "--spec", str(spec))
    assert doc["parameters"]["track"]["rail_beam"] == "timoshenko"
    assert doc["parameters"]["track"]["rail_shear_coefficient"] == 0.34


@pytest.mark.serial  # a study starts a Dask worker process
def test_a_study_takes_the_beam(tmp_path, capsys):
    out = tmp_path / "s.nc"
    assert main(["sweep", "--out", str(out), "--speed", "60,120", "--rail-beam", "timoshenko", "--workers", "1",
                 "--revolutions", "0.6"]) == 0  # fmt: skip
    capsys.readouterr()
    with xr.open_dataset(out) as ds:
        base = json.loads(ds.attrs["base_parameters_json"])
        assert base["track"]["rail_beam"] == "timoshenko"
        peak_120 = float(ds.contact_force_max.sel(speed=120.0).squeeze())
    assert peak_120 == pytest.approx(run_json(capsys, "--rail-beam", "timoshenko")["contact_force_max_N"], rel=1e-12)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--rail-beam", "beam"], "track.rail_beam = 'beam' is not one of 'euler-bernoulli'"),
        (["--rail-beam", "timoshenko", "--set", "track.kappa=1.5"], "track.rail_shear_coefficient = 1.5"),
        (["--rail-beam", "timoshenko", "--at", "0,1", "--rail-cutoff", "3000"], "not made for the Timoshenko rail"),
    ],
)
def test_a_rail_beam_that_cannot_be_is_refused_in_one_line_before_the_run(capsys, args, needle):
    # (the rail accelerometers' refusal comes from the instruments' check, before the run and its kernels)
    assert main(["run", *args]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert needle in err and "\n" not in err and "Traceback" not in err and not captured.out

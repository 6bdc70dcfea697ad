"""The command-line contract: names, JSON keys and types, files, exit codes."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from wheelflat.__main__ import SINGLE_THREADED_BLAS
from wheelflat.cli import main

KEYS = {
    "contact_force_max_N": float,
    "contact_force_min_N": float,
    "dynamic_force_max_N": float,
    "static_load_N": float,
    "contact_loss_time_s": float,
    "carbody_acceleration_max_m_s2": float,
    "suspension_slipped": bool,
    "stick_to_slip_transitions": int,
}


def test_run_json_keys_and_types(capsys):
    assert main(["run", "--json", "--revolutions", "0.6"]) == 0
    out = capsys.readouterr().out
    doc = json.loads(out)  # exactly one JSON object
    for key, typ in KEYS.items():
        assert type(doc[key]) is typ, key
    assert doc["static_load_N"] == 100e3
    assert doc["parameters"]["settings"]["dt"] == 1e-5


def test_run_units_km_h_and_mm(capsys):
    assert (
        main(
            [
                "run",
                "--json",
                "--speed",
                "80",
                "--flat-depth",
                "0.4",
                "--flat-length",
                "50",
                "--contact",
                "hertz",
                "--revolutions",
                "0.6",
                "--wagon",
                "esx-empty",
            ]
        )
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    p = doc["parameters"]
    assert p["speed_m_s"] == pytest.approx(80 / 3.6)
    assert p["flat"] == {"shape": "cosine", "depth": pytest.approx(0.4e-3), "length": pytest.approx(0.05),
                         "input": "raw", "angle": pytest.approx(math.pi)}  # fmt: skip
    assert p["contact"]["law"] == "hertz" and p["wagon"]["name"] == "esx-empty"


def test_run_a_new_flat_needs_no_depth(capsys):
    # issue 14: a chord's depth follows from its length and the wheel; it feeds the wheel centre's path
    assert main(["run", "--json", "--flat-shape", "new", "--flat-length", "60", "--revolutions", "0.6"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["parameters"]["flat"] == {"shape": "new", "length": pytest.approx(0.06), "input": "trajectory",
                                         "angle": pytest.approx(math.pi)}  # fmt: skip
    raw = ["run", "--json", "--flat-shape", "new", "--flat-input", "raw", "--flat-depth", "0.9008", "--revolutions"]
    assert main([*raw, "0.6"]) == 0  # a depth that agrees with the chord's is accepted
    doc_raw = json.loads(capsys.readouterr().out)
    assert doc_raw["contact_force_max_N"] > doc["contact_force_max_N"]


def test_run_contact_stiffness_override_in_MN_per_m(capsys):
    assert main(["run", "--json", "--wagon", "esx-empty", "--contact-stiffness", "770.34", "--revolutions", "0.6"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["contact_stiffness_N_m"] == pytest.approx(770.34e6)


def test_run_writes_dataset_and_plot(tmp_path, capsys):
    assert main(["run", "--revolutions", "0.6", "--out", str(tmp_path), "--plot", "--csv"]) == 0
    assert "peak contact force" in capsys.readouterr().out
    for name in ("run.nc", "run.csv", "run.json", "run.png"):
        assert (tmp_path / name).stat().st_size > 0
    ds = xr.open_dataset(tmp_path / "run.nc")
    assert ds["Q"].attrs["units"] == "N" and ds["t"].attrs["units"] == "s"
    params = json.loads(ds.attrs["parameters_json"])
    assert params["wagon"]["carbody_mass"] == 9350.0 and params["settings"]["revolutions"] == 0.6
    assert ds.attrs["metric_contact_force_max_N"] == pytest.approx(float(ds["Q"].max()))
    ds.close()


@pytest.mark.parametrize(
    "args, needle",
    [
        (["run", "--wagon", "esx-loded"], "esx-loded"),
        (["run", "--track", "slab"], "slab"),
        (["run", "--speed", "3000"], "speed"),
        (["run", "--speed", "-5"], "speed"),
        (["run", "--dt", "1e-4"], "solver.dt"),
        (["run", "--flat-depth", "60", "--flat-length", "0.2"], "swapped"),
        (["run", "--contact", "elastic"], "contact"),
        (["run", "--revolutions", "0"], "revolutions"),
        (["run", "--speed", "fast"], "speed"),
        (["run", "--plot"], "--out"),
        (["run", "--no-such-flag"], "no-such-flag"),
        # the two-axle wagon's (issue 15)
        (["run", "--flat-wheel", "2"], "flat_wheel = 2 is not a wheel of wagon 'esx-loaded', which has one wheel"),
        (["run", "--wagon", "esx-loaded-two-axle", "--flat-wheel", "3"], "flat_wheel = 3 is not a wheel"),
        (["run", "--wagon", "esx-loaded-two-axle", "--set", "wagon.wheelbase=0.9"], "wagon.wheelbase = 0.9 m"),
        (["run", "--wagon", "esx-loaded-two-axle", "--set", "wagon.Jc=2e6"], "carbody_pitch_inertia = 2e+06 kg m^2"),
        (["run", "--set", "wagon.wheelbase=5.4"], "wagon.carbody_pitch_inertia is not"),
        (["run", "--suspension", "link", "--set", "wagon.ks=1e6"], "is below the suspension spring's 2.57e+06 N/m"),
        (["run", "--suspension", "link"], "needs wagon.friction_series_stiffness"),
        (["run", "--suspension", "leaf"], "wagon.suspension = 'leaf' is not one of"),
    ],
)
def test_user_errors_exit_2_with_one_line(args, needle, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    lines = [ln for ln in err.splitlines() if not ln.startswith("warning:")]
    assert len(lines) == 1 and needle in lines[0]


def test_console_script_exit_code_and_no_traceback():
    proc = subprocess.run(
        [sys.executable, "-m", "wheelflat", "run", "--wagon", "nope"], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "unknown wagon preset 'nope'" in proc.stderr


_BLAS_AT_EXIT = """
import atexit, os, sys

def report():
    import scipy.linalg  # its own BLAS too
    from threadpoolctl import threadpool_info

    blas = [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
    print("blas threads", max(blas), "OPENBLAS_NUM_THREADS", os.environ.get("OPENBLAS_NUM_THREADS"))

atexit.register(report)
sys.argv = ["wheelflat", "presets"]
"""


def _blas_at_exit(code: str, **env: str) -> str:
    clean = {k: v for k, v in os.environ.items() if k not in SINGLE_THREADED_BLAS}
    proc = subprocess.run([sys.executable, "-c", _BLAS_AT_EXIT + code], env=clean | env, capture_output=True,
                          text=True, check=False)  # fmt: skip
    return proc.stdout.strip().splitlines()[-1]


def test_program_runs_blas_single_threaded():
    """The program sets BLAS to one thread before numpy loads, as Dask does in the workers it spawns (its
    sweep's workers are forked on Linux and keep the program's BLAS); a user's own setting is kept."""
    plain = _blas_at_exit("import numpy")
    if plain.startswith("blas threads 1 "):
        pytest.skip("one CPU: numpy's BLAS starts single-threaded anyway, so the test could not fail")
    program = "from wheelflat.__main__ import program\nprogram()"
    assert _blas_at_exit(program) == "blas threads 1 OPENBLAS_NUM_THREADS 1"
    assert _blas_at_exit(program, OPENBLAS_NUM_THREADS="2").endswith("OPENBLAS_NUM_THREADS 2")


def test_presets_lists_values_and_sources(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for text in ("esx-loaded", "esx-empty", "ballasted-concrete", "9350", "2100", "2.1e+11", "seed paper"):
        assert text in out


@pytest.mark.slow
def test_reproduce_writes_its_files(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path)]) == 0
    for i in range(4, 9):
        assert (tmp_path / f"fig{i}.png").stat().st_size > 10_000
        assert (tmp_path / f"fig{i}.csv").stat().st_size > 100
    summary = (tmp_path / "summary.md").read_text()
    for number in ("169 kN", "273 kN", "470 kN", "1120.44", "770.34", "50-60 km/h"):
        assert number in summary


def test_run_two_axle_wagon_json_lists_each_wheel(capsys):
    # issue 15: the existing keys are the wagon's, over its wheels (the largest force, the sum of the
    # transitions); `wheels` lists each wheel's, wheel 1 leading; the pitch acceleration is added
    args = ["run", "--json", "--wagon", "esx-empty-two-axle", "--flat-wheel", "2", "--flat-depth", "0.6",
            "--speed", "60", "--revolutions", "0.6", "--set", "wagon.wheelbase=4.85"]  # fmt: skip
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    one, two = doc["wheels"]
    assert set(one) == set(two) and set(KEYS) <= set(one) and "speed_km_h" not in one
    assert doc["contact_force_max_N"] == max(one["contact_force_max_N"], two["contact_force_max_N"])
    # the flatted wheel hits (over 3 x its static load); the leading one feels it through the carbody and the
    # rail 4.85 m away (measured +12 %), far less
    assert two["contact_force_max_N"] > 3 * two["static_load_N"]
    assert one["static_load_N"] < one["contact_force_max_N"] < 1.3 * one["static_load_N"]
    assert doc["contact_force_min_N"] == two["contact_force_min_N"] == 0.0  # the flatted wheel leaves the rail
    assert doc["stick_to_slip_transitions"] == one["stick_to_slip_transitions"] + two["stick_to_slip_transitions"]
    assert doc["static_load_N"] == one["static_load_N"] == (4200 / 2 + 650) * 10.0
    assert type(doc["carbody_pitch_acceleration_max_rad_s2"]) is float
    assert doc["parameters"]["flat_wheel"] == 2 and doc["parameters"]["wagon"]["wheelbase"] == 4.85


def test_run_quarter_wagon_json_has_one_wheel_and_no_pitch(capsys):
    assert main(["run", "--json", "--revolutions", "0.6"]) == 0
    doc = json.loads(capsys.readouterr().out)
    (wheel,) = doc["wheels"]
    assert all(wheel[k] == doc[k] for k in wheel)
    assert doc["carbody_pitch_acceleration_max_rad_s2"] is None
    assert "wheelbase" not in doc["parameters"]["wagon"] and "flat_wheel" not in doc["parameters"]


def test_two_axle_run_dataset_has_a_wheel_dimension(tmp_path, capsys):
    # (the empty wagon at 60 km/h: the cross kernels of the other two-axle tests, from the disk cache)
    args = ["run", "--wagon", "esx-empty-two-axle", "--speed", "60", "--revolutions", "0.6", "--out", str(tmp_path),
            "--plot", "--csv"]  # fmt: skip
    assert main(args) == 0
    with xr.open_dataset(tmp_path / "run.nc") as ds:
        assert ds["Q"].dims == ("wheel", "t") and ds["wheel"].values.tolist() == [1, 2]
        assert ds["zc"].dims == ("t",) and ds["pc"].attrs["units"] == "rad" and ds["ac_axle"].dims == ("wheel", "t")
        wheels = json.loads(ds.attrs["wheel_metrics_json"])
        assert wheels[0]["contact_force_max_N"] == pytest.approx(float(ds["Q"][0].max()))
        assert ds.attrs["metric_carbody_pitch_acceleration_max_rad_s2"] == pytest.approx(float(abs(ds["ap"]).max()))
    header = (tmp_path / "run.csv").read_text().splitlines()[0]
    assert "contact_force_wheel_1 [N]" in header and "contact_force_wheel_2 [N]" in header
    assert "carbody_pitch [rad]" in header
    assert (tmp_path / "run.png").stat().st_size > 10_000


def test_run_json_has_the_rail_bending_moment_and_seat_load_under_the_wheels(capsys):
    # issue 16: run --json's rail_bending_moment_max_N_m is the largest rail moment under any wheel (static loads
    # and dynamic response, track_response.rail_moment_under_wheels), each wheel's in `wheels`; a metrics-only run
    # keeps no series to make it from and says null
    import wheelflat
    from wheelflat.outputs.under_wheels import rail_moment_under_wheels, rail_seat_load_under_wheels

    assert main(["run", "--speed", "120", "--revolutions", "0.6", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=0.6)
    want = float(rail_moment_under_wheels(r).max())
    assert doc["rail_bending_moment_max_N_m"] == want == doc["wheels"][0]["rail_bending_moment_max_N_m"]
    assert 20e3 < want < 40e3  # the static 20.7 kN m and the impact's share
    seat = float(rail_seat_load_under_wheels(r).max())
    assert doc["rail_seat_load_max_N"] == seat == doc["wheels"][0]["rail_seat_load_max_N"]
    assert 36e3 < seat < 100e3  # the static 36.2 kN and the impact's share
    assert main(["run", "--speed", "120", "--revolutions", "0.6", "--json", "--metrics-only"]) == 0
    lean = json.loads(capsys.readouterr().out)
    assert lean["rail_bending_moment_max_N_m"] is None and lean["rail_seat_load_max_N"] is None


def test_run_at_points_gives_each_points_largest_readings(capsys):
    # issue 16: `run --at 0,0.3,1.2 --json` gains `points`, one object per position with the contract's keys,
    # each the largest of track_points.point_histories (the shear's in magnitude, the seat load the pad force
    # times the sleeper spacing); the text output has a line per point
    import wheelflat
    from wheelflat.outputs.points import point_histories

    args = ["run", "--speed", "120", "--revolutions", "1", "--at", "0,0.3,1.2"]
    assert main([*args, "--json"]) == 0
    points = json.loads(capsys.readouterr().out)["points"]
    assert [p["x_m"] for p in points] == [0.0, 0.3, 1.2]
    assert set(points[0]) == {"x_m", "rail_displacement_max_m", "rail_bending_moment_max_N_m",
                              "rail_shear_force_max_N", "rail_seat_load_max_N", "rail_foot_stress_max_Pa",
                              "rail_foot_stress_min_Pa", "rail_velocity_max_m_s"}  # fmt: skip
    r = wheelflat.simulate(speed_kmh=120, revolutions=1)
    h = point_histories(r, [0.3])
    assert points[1]["rail_bending_moment_max_N_m"] == float(h["moment"][0].max())
    assert points[1]["rail_shear_force_max_N"] == float(np.abs(h["shear"][0]).max())
    assert points[1]["rail_seat_load_max_N"] == 0.6 * float(h["pad_force"][0].max())
    assert points[1]["rail_foot_stress_max_Pa"] == pytest.approx(float(h["moment"][0].max()) / 377.4e-6, rel=1e-12)
    assert points[1]["rail_foot_stress_min_Pa"] == pytest.approx(float(h["moment"][0].min()) / 377.4e-6, rel=1e-12)
    assert 1.0e-3 < points[0]["rail_displacement_max_m"] < 1.3e-3  # the static 1.1 mm and the impact's share
    assert main(args) == 0
    assert capsys.readouterr().out.count("  rail at x = ") == 3


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--at", "0,9"], "--at = 9 m is outside the stretch of track the wheels run over in the window"),
        (["--at", "0,x"], "'x' is not a number"),
        (["--at", "nan"], "give finite track positions"),
        (["--at", "0", "--metrics-only"], "--at reads the rail from the run's contact forces"),
    ],
)
def test_bad_points_are_one_line_errors(extra, needle, capsys):
    assert main(["run", "--revolutions", "1", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and "Traceback" not in err[0]


def test_run_axlebox_cutoff_gives_the_accelerometers_largest_reading(capsys):
    # issue 16: `run --axlebox-cutoff 2000 --json` adds axlebox_acceleration_max_m_s2 (and each wheel's), the
    # wheel's acceleration through sensors.axlebox_acceleration; a cut-off above the Nyquist frequency is refused
    import wheelflat
    from wheelflat.outputs.sensors import axlebox_acceleration

    assert main(["run", "--revolutions", "1", "--axlebox-cutoff", "2000", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    r = wheelflat.simulate(revolutions=1)
    want = float(np.abs(axlebox_acceleration(r, 2000.0)[1]).max())
    assert doc["axlebox_acceleration_max_m_s2"] == want == doc["wheels"][0]["axlebox_acceleration_max_m_s2"]
    assert doc["axlebox_cutoff_hz"] == 2000.0
    assert main(["run", "--revolutions", "1", "--axlebox-cutoff", "60000"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--axlebox-cutoff = 60000 Hz is not below the Nyquist frequency" in err[0]


def test_run_rail_cutoff_gives_each_points_accelerometer(capsys):
    # issue 16: accelerometers on the rail at the --at points (sensors.rail_acceleration); --rail-cutoff without
    # --at is refused
    import wheelflat
    from wheelflat.outputs.sensors import rail_acceleration

    assert main(["run", "--revolutions", "1", "--at", "0,1", "--rail-cutoff", "3000", "--json"]) == 0
    points = json.loads(capsys.readouterr().out)["points"]
    r = wheelflat.simulate(revolutions=1)
    want = np.abs(rail_acceleration(r, [0.0, 1.0], 3000.0)[1]).max(axis=1)
    assert [p["rail_acceleration_max_m_s2"] for p in points] == [float(v) for v in want]
    assert main(["run", "--revolutions", "1", "--rail-cutoff", "3000"]) == 2
    assert "give --at too" in capsys.readouterr().err


def test_run_sleepers_gives_each_points_sleeper_and_ballast(tmp_path, capsys):
    # issue 16, item 1: `run --at ... --sleepers` adds each point's largest sleeper displacement and ballast load
    # (track_points.point_histories of SLEEPER_QUANTITIES, the ballast's force per unit length times the sleeper
    # spacing) and their histories in run.nc; --sleepers without --at is refused
    import xarray as xr

    import wheelflat
    from wheelflat.outputs.points import SLEEPER_QUANTITIES, point_histories

    args = ["run", "--revolutions", "1", "--at", "0,1", "--sleepers", "--out", str(tmp_path), "--json"]
    assert main(args) == 0
    points = json.loads(capsys.readouterr().out)["points"]
    h = point_histories(wheelflat.simulate(revolutions=1), [0.0, 1.0], SLEEPER_QUANTITIES)
    for p, point in enumerate(points):
        assert point["sleeper_displacement_max_m"] == float(h["sleeper_displacement"][p].max())
        assert point["ballast_load_max_N"] == 0.6 * float(h["ballast_force"][p].max())
    # the sleeper's mass and the ballast below it take the impact's edge off: less than the rail seat's load
    assert points[0]["ballast_load_max_N"] < 0.8 * points[0]["rail_seat_load_max_N"]
    with xr.open_dataset(tmp_path / "run.nc") as ds:
        assert ds["sleeper_displacement"].dims == ("x", "t") and ds["sleeper_displacement"].attrs["units"] == "m"
        assert float(ds["ballast_load"].max(dim="t")[0]) == pytest.approx(points[0]["ballast_load_max_N"])
    assert main(["run", "--revolutions", "1", "--sleepers"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--sleepers reads the sleepers and the ballast at the --at points" in err[0]


def test_run_wild_gives_the_detectors_estimates(capsys):
    # issue 16: `run --wild X0 --wild-cribs N --json` adds `wild` (sensors.wild): the cribs, the calibration and
    # each wheel's estimates, peak and mean; a detector beyond the window is refused in one line
    import wheelflat
    from wheelflat.outputs.sensors import wild

    assert main(["run", "--revolutions", "1", "--wild", "-0.6", "--wild-cribs", "4", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)["wild"]
    reading = wild(wheelflat.simulate(revolutions=1), -0.6, 4)
    assert doc["cribs_m"] == [-0.6, 0.0, 0.6, 1.2] and doc["calibration"] == reading.calibration
    assert doc["wheels"][0]["peak_N"] == reading.peak[0] and doc["wheels"][0]["estimates_N"] == reading.estimate[0]
    assert main(["run", "--revolutions", "1", "--wild", "1.5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--wild = 1.5 m: the detector's 4 cribs span 1.350 to 3.450 m" in err[0]


def test_run_sensors_sample_at_the_signal_rate(tmp_path, capsys):
    # `run --signal-rate 25000`: the sensors (axlebox, rail accelerometers, the wayside detector) sample every 4th
    # of the solver's 100 kHz steps; run.nc carries them on t_signal, the points' track readings stay on t; their
    # largest readings and the detector's estimates are the samples' (sensors.* at rate_hz, every=4), and
    # signal_rate_hz says the rate
    import xarray as xr

    import wheelflat
    from wheelflat.outputs.sensors import axlebox_acceleration, rail_acceleration, wild, wild_readings

    args = ["run", "--revolutions", "1", "--at", "0,1", "--rail-cutoff", "3000", "--axlebox-cutoff", "2000",
            "--wild", "-0.6", "--signal-rate", "25000", "--out", str(tmp_path), "--json"]  # fmt: skip
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    r = wheelflat.simulate(revolutions=1.0)
    axlebox = axlebox_acceleration(r, 2000.0, rate_hz=25e3)[1]
    rail = rail_acceleration(r, [0.0, 1.0], 3000.0, rate_hz=25e3)[1]
    detector = wild(r, -0.6, 4, readings=wild_readings(r, -0.6, 4, every=4), every=4)
    assert doc["signal_rate_hz"] == 25e3
    assert doc["axlebox_acceleration_max_m_s2"] == pytest.approx(np.abs(axlebox).max(), rel=1e-12)
    assert [p["rail_acceleration_max_m_s2"] for p in doc["points"]] == pytest.approx(np.abs(rail).max(axis=1))
    assert doc["wild"]["wheels"][0]["peak_N"] == pytest.approx(detector.peak[0], rel=1e-12)
    with xr.open_dataset(tmp_path / "run.nc") as ds:
        assert ds["axlebox_acceleration"].dims == ("t_signal",) and ds["wild_reading"].dims == ("crib", "t_signal")
        assert ds["rail_acceleration"].dims == ("x", "t_signal") and ds["rail_bending_moment"].dims == ("x", "t")
        np.testing.assert_array_equal(ds["t_signal"].values, ds["t"].values[::4])
        np.testing.assert_allclose(ds["axlebox_acceleration"].values, axlebox[0], rtol=1e-12, atol=0)
    for extra, needle in (
        (["--axlebox-cutoff", "2000", "--signal-rate", "30000"], "--signal-rate = 30000 Hz is not the solver's"),
        (["--axlebox-cutoff", "2000", "--signal-rate", "2500"], "--axlebox-cutoff = 2000 Hz is not below the Nyquist"),
        (["--signal-rate", "25000"], "--signal-rate is the sensors' sampling rate: give --axlebox-cutoff"),
    ):
        assert main(["run", "--revolutions", "1", *extra]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and needle in err[0], err


def test_run_instruments_are_written_with_the_run(tmp_path, capsys):
    # issue 16: with --out, the points' and the sensors' histories are variables of run.nc on the run's time axis
    # (x for the points), with units; --plot adds points.png and track.png
    import xarray as xr

    args = ["run", "--revolutions", "1", "--at", "0,1", "--rail-cutoff", "3000", "--axlebox-cutoff", "2000",
            "--wild", "-0.6", "--out", str(tmp_path), "--plot", "--json"]  # fmt: skip
    assert main(args) == 0
    wild = json.loads(capsys.readouterr().out)["wild"]
    with xr.open_dataset(tmp_path / "run.nc") as ds:
        # the detector's crib readings: the largest of each while the wheel is between its bridges is its estimate
        assert ds["wild_reading"].dims == ("crib", "t") and ds["wild_reading"].attrs["units"] == "N"
        assert list(ds["crib"].values) == pytest.approx([-0.6, 0.0, 0.6, 1.2])
        largest = ds["wild_reading"].max(dim="t").values
        assert np.all(largest >= np.array(wild["wheels"][0]["estimates_N"]) * (1 - 1e-12))
        assert ds["rail_bending_moment"].dims == ("x", "t") and list(ds["x"].values) == [0.0, 1.0]
        assert ds["rail_seat_load"].attrs["units"] == "N" and ds["rail_acceleration"].attrs["units"] == "m s-2"
        assert ds["axlebox_acceleration"].dims == ("t",)
        assert float(ds["rail_seat_load"].max()) > 60e3  # the impact at x = 0
    for name in ("points.png", "track.png"):
        assert (tmp_path / name).stat().st_size > 10_000

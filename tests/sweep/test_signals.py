"""Signal studies (issue 16, item 4): `sweep --signals` keeps each case's time series in a Zarr store, each
what the single run's instruments read; it resumes, checks what it reuses, and refuses bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import wheelflat
from wheelflat.cli import main
from wheelflat.outputs.sensors import axlebox_acceleration, rail_acceleration, wild_readings
from wheelflat.params.parameters import Flat

# studies start processes (Dask workers): run alone (README)
pytestmark = pytest.mark.serial

ARGS = ["--speed", "60,120", "--flat-depth", "0.3,0.6", "--revolutions", "1.2", "--workers", "2",
        "--signals", "contact_force,axlebox,wild,rail_acceleration", "--wild", "-0.6", "--wild-cribs", "2",
        "--signal-at", "0,1", "--json"]  # fmt: skip


def test_a_signal_study_keeps_what_each_runs_instruments_read_and_resumes(tmp_path, capsys):
    out = tmp_path / "s.nc"
    assert main(["sweep", "--out", str(out), *ARGS]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["computed"] == 4 and report["files"] == [str(out), str(tmp_path / "s.signals.zarr")]
    ds = xr.open_zarr(tmp_path / "s.signals.zarr").load()
    assert ds["contact_force"].dims == ("wagon", "speed", "flat_depth", "flat_length", "contact", "wheel", "time")
    assert ds["wild_reading"].dims[-2:] == ("crib", "time") and ds.sizes["crib"] == 2
    assert ds["rail_acceleration"].dims[-2:] == ("point", "time") and list(ds["point"].values) == [0.0, 1.0]
    assert ds["axlebox_acceleration"].attrs["units"] == "m s-2" and ds["time"].attrs["units"] == "s"
    assert json.loads(ds.attrs["signals_json"])["rate_hz"] == 10e3 and "sweep_spec_json" in ds.attrs
    # each case's signals are its single run's instruments, sampled every 10 steps (10 kHz at dt = 10 us), in
    # float32 (rel 1e-6 of the signal's range; the detector's near sums made in float32 too, 2e-7 of its peak:
    # tests/fast/test_point_readers.py); the slower case is longer, the faster padded with NaN
    for v, depth in ((60.0, 0.3), (120.0, 0.6)):
        r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=v, revolutions=1.2, flat=Flat(depth=depth * 1e-3))
        case = ds.sel(speed=v, flat_depth=depth).isel(wagon=0, flat_length=0, contact=0)
        n = int(case["samples"])
        assert n == r.series["t"][::10].size
        want = {
            "contact_force": np.atleast_2d(r.series["Q"])[:, ::10],
            "axlebox_acceleration": axlebox_acceleration(r, 2e3, rate_hz=10e3)[1],
            "wild_reading": wild_readings(r, -0.6, 2)[2][:, ::10],
            "rail_acceleration": rail_acceleration(r, [0.0, 1.0], 3e3, rate_hz=10e3)[1],
        }
        for name, values in want.items():
            got = case[name].values
            scale = np.abs(values).max()
            assert np.max(np.abs(got[:, :n] - values)) < 1e-6 * scale, name
            assert np.isnan(got[:, n:]).all()
        # the labels are the study's metrics, the same as a metrics-only run's
        m = wheelflat.simulate(wagon="esx-loaded", speed_kmh=v, revolutions=1.2, flat=Flat(depth=depth * 1e-3),
                               metrics_only=True).metrics  # fmt: skip
        assert float(case["contact_force_max"]) == m["contact_force_max_N"]
        assert float(case["static_load"]) == m["static_load_N"]
    assert int(ds["samples"].sel(speed=60.0).max()) > int(ds["samples"].sel(speed=120.0).max())
    # a rerun computes nothing; a staged file that does not check is computed again, with a warning, and the
    # store comes out the same
    assert main(["sweep", "--out", str(out), *ARGS]) == 0
    assert json.loads(capsys.readouterr().out)["computed"] == 0
    staged = sorted((tmp_path / "s.signals.d").glob("*.npz"))  # a file per batch
    with np.load(staged[0]) as f:
        in_file = len(f["keys"])
    assert 1 <= len(staged) <= 4 and 1 <= in_file <= 4
    staged[0].write_bytes(staged[0].read_bytes()[:-100])
    assert main(["sweep", "--out", str(out), *ARGS]) == 0
    said = capsys.readouterr()
    assert json.loads(said.out)["computed"] == in_file and "did not check" in said.err
    again = xr.open_zarr(tmp_path / "s.signals.zarr").load()
    for name in ("contact_force", "axlebox_acceleration", "wild_reading", "rail_acceleration"):
        np.testing.assert_array_equal(again[name].values, ds[name].values)


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--signals", "axlebox,sound"], "--signals = 'axlebox,sound': name each of contact_force, axlebox, wild,"),
        (["--signals", "wild"], "--signals wild needs the detector's place: --wild X"),
        (["--wild", "0"], "--wild places an instrument of a signal: add it to --signals"),
        (["--signals", "axlebox", "--signal-rate", "4000"], "--axlebox-cutoff = 2000 Hz is not below the Nyquist"),
        (["--signals", "contact_force", "--signal-rate", "3000"], "is not the solver's 100000 Hz divided by a whole"),
        (["--signals", "wild", "--wild", "40"], "--wild"),
        (["--signals", "rail_acceleration"], "--signals rail_acceleration needs the accelerometers' places"),
        (["--signal-at", "0"], "--signal-at places an instrument of a signal: add it to --signals"),
        (["--signals", "rail_acceleration", "--signal-at", "0,x"], "--signal-at = '0,x': 'x' is not a number"),
        (["--signals", "rail_acceleration", "--signal-at", "0", "--rail-cutoff", "6000"], "--rail-cutoff = 6000 Hz"),
    ],
)
def test_bad_signal_requests_are_one_line_errors(tmp_path, capsys, extra, needle):
    args = ["sweep", "--out", str(tmp_path / "s.nc"), "--speed", "60", "--revolutions", "1", "--workers", "1"]
    assert main([*args, *extra]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "s.signals.zarr").exists()

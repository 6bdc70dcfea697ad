"""Parameter studies: spec parsing, equality with single runs, real Dask clusters, resume, plots."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import wheelflat
from wheelflat.cli import main
from wheelflat.model.metrics import METRICS
from wheelflat.params.parameters import Flat, NewFlat, ParameterError, RoundedFlat
from wheelflat.study.cases import CaseBuilder
from wheelflat.study.plots import study_figures
from wheelflat.study.spec import build_spec, parse_values
from wheelflat.study.sweep import CaseStore, plan_batches, run_sweep

# studies start processes (Dask workers, programs), interrupt and kill them, and time it: run alone (README)
pytestmark = pytest.mark.serial

SMALL = {"wagon": "esx-loaded,esx-empty", "speed": "40,120", "flat_depth": "0.2,0.6"}
SMALL_ARGS = [a for k, v in SMALL.items() for a in (f"--{k.replace('_', '-')}", v)]  # SMALL as CLI options


def test_ranges_and_lists():
    assert parse_values("speed", "10:120:10") == [float(v) for v in range(10, 121, 10)]
    assert parse_values("speed", "120:10:-55") == [120.0, 65.0, 10.0]
    assert parse_values("flat_depth", "0.2,0.4") == [0.2, 0.4]
    spec = build_spec(options=SMALL, sets=["wagon.k=2.0e6,2.57e6"])
    assert spec.shape == (2, 2, 2, 1, 1, 2) and spec.size == 16
    assert list(spec.axes)[-1] == "wagon.suspension_stiffness"


def test_cases_share_their_preset_objects():
    """Cases with equal parameters hold the very same (frozen) objects, so that a batch pickles each once;
    a --set value makes a changed copy, shared by the cases that have it (the study's CaseBuilder holds them)."""
    spec = build_spec(options=SMALL, sets=["wagon.k=2.0e6,2.57e6"])
    builder = CaseBuilder(spec)
    params = [builder.parts(c) for c in spec.cases()]
    loaded = [p for p, c in zip(params, spec.cases(), strict=True) if c["wagon"] == "esx-loaded"]
    assert all(p[1] is params[0][1] for p in params)  # one track object
    assert all(p[2] is params[0][2] for p in params)  # one contact object
    assert {p[0].suspension_stiffness for p in loaded} == {2.0e6, 2.57e6}
    for k in (2.0e6, 2.57e6):  # --set: one changed copy per value
        assert len({id(p[0]) for p in loaded if p[0].suspension_stiffness == k}) == 1
    assert len({id(p[3]) for p in params}) == len({p[3] for p in params}) == 2  # the 2 flat depths


@pytest.mark.parametrize(
    "options, sets, needle",
    [
        ({"speed": "10:120:-10"}, [], "goes away"),
        ({"speed": "10:120:0"}, [], "non-zero"),
        ({"speed": ","}, [], "no values"),
        ({"speed": "10:20:30:40"}, [], "start:stop:step"),
        ({"flat_depth": "0.1:0.5"}, [], "start:stop:step"),  # start:stop is a speed's only (issue 29: step 10 km/h)
        ({"flat_depth": "0.2,abc"}, [], "not a number"),
        ({"wagon": "esx-loaded,esx-full"}, [], "esx-full"),
        ({}, ["wagon.spring=1e6"], "unknown sweep parameter 'wagon.spring'"),
        ({}, ["bogie.k=1e6"], "unknown sweep parameter 'bogie.k'"),
        ({}, ["wagon.k"], "NAME=VALUES"),
        ({"contact": "linear,plastic"}, [], "plastic"),
    ],
)
def test_bad_specs_fail_with_one_line(options, sets, needle, tmp_path, capsys):
    with pytest.raises(ParameterError, match=needle):
        build_spec(options=options, sets=sets)
    args = ["sweep", "--out", str(tmp_path / "s.nc")]
    for k, v in options.items():
        args += [f"--{k.replace('_', '-')}", v]
    for item in sets:
        args += ["--set", item]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0]


def test_toml_spec_file(tmp_path):
    f = tmp_path / "sweep.toml"
    f.write_text('[sweep]\nwagon = ["esx-empty"]\nspeed = "60:120:30"\n[sweep.set]\n"wagon.mu_c" = [0.2, 0.33]\n'
                 "[solver]\nrevolutions = 0.6\n")  # fmt: skip
    spec = build_spec(spec_file=f, options={"flat_depth": "0.3"})
    assert spec.axes["speed"] == [60.0, 90.0, 120.0] and spec.axes["flat_depth"] == [0.3]
    assert spec.axes["wagon.friction_kinetic"] == [0.2, 0.33] and spec.settings.revolutions == 0.6
    f.write_text("[sweep\nspeed = 1")
    with pytest.raises(ParameterError, match="not valid TOML"):
        build_spec(spec_file=f)
    f.write_text("[sweep]\nspeeds = [1]\n")
    with pytest.raises(ParameterError, match=r"unknown key 'speeds' in \[sweep\]"):
        build_spec(spec_file=f)


def test_sweep_equals_single_runs_and_carries_provenance(tmp_path):
    spec = build_spec(options=SMALL, sets=["wagon.k=2.0e6"], settings={"revolutions": 0.6})
    report = run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True)
    assert report.computed == 8 and report.reused == 0
    ds = xr.open_dataset(tmp_path / "s.nc")
    assert ds["dynamic_force_max"].dims == ("wagon", "speed", "flat_depth", "flat_length", "contact",
                                            "wagon_suspension_stiffness")  # fmt: skip
    assert ds["dynamic_force_max"].attrs["units"] == "N" and ds["speed"].attrs["units"] == "km/h"
    assert json.loads(ds.attrs["sweep_spec_json"])["axes"]["speed"] == [40.0, 120.0]
    assert json.loads(ds.attrs["solver_settings_json"])["revolutions"] == 0.6
    for w in ("esx-loaded", "esx-empty"):
        for v in (40.0, 120.0):
            for e in (0.2, 0.6):
                wagon = wheelflat.presets.wagon(w).replace(suspension_stiffness=2.0e6)
                m = wheelflat.simulate(wagon=wagon, speed=v / 3.6, flat=Flat(depth=e * 1e-3), revolutions=0.6,
                                       metrics_only=True).metrics  # fmt: skip
                sel = ds.sel(wagon=w, speed=v, flat_depth=e).squeeze()
                assert float(sel["contact_force_max"]) == m["contact_force_max_N"]
                assert float(sel["carbody_acceleration_max"]) == m["carbody_acceleration_max_m_s2"]
                assert bool(sel["suspension_slipped"]) == m["suspension_slipped"]
                assert int(sel["stick_to_slip_transitions"]) == m["stick_to_slip_transitions"]
    ds.close()
    # a second run of the same study computes nothing; --force rewrites from the stored cases
    assert run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True).computed == 0
    assert run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True, force=True).computed == 0


def test_a_study_of_the_link_law_equals_single_runs(tmp_path):
    # issue 15: the link law for every case (sweep --suspension link) with its series stiffness as an axis; its
    # provenance names the wagon as in the first value of that axis, as no link wagon exists without one
    spec = build_spec(options={"speed": "60"}, sets=["wagon.ks=1e8,1e10"], suspension="link",
                      settings={"revolutions": 0.6})  # fmt: skip
    run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True)
    ds = xr.open_dataset(tmp_path / "s.nc")
    base = json.loads(ds.attrs["base_parameters_json"])
    assert base["set_axes_at"] == "first value" and base["changes"] == {"wagon.suspension": "link"}
    assert base["wagons"]["esx-loaded"]["friction_series_stiffness"] == 1e8
    for ks in (1e8, 1e10):
        wagon = wheelflat.presets.wagon("esx-loaded").replace(suspension="link", friction_series_stiffness=ks)
        m = wheelflat.simulate(wagon=wagon, speed_kmh=60, revolutions=0.6, metrics_only=True).metrics
        sel = ds.sel(wagon_friction_series_stiffness=ks).squeeze()
        assert float(sel["contact_force_max"]) == m["contact_force_max_N"]
    ds.close()


def test_a_study_keeps_each_wheels_metrics_on_a_wheel_dimension(tmp_path):
    # issue 15: a study of the two-axle wagon keeps each wheel's metrics (<variable>_per_wheel on `wheel`), each
    # the single run's wheel's; a quarter wagon in the same study has its own wheel as wheel 1 and NaN for 2
    spec = build_spec(options={"speed": "60", "wagon": "esx-empty,esx-empty-two-axle"},
                      settings={"revolutions": 0.6})  # fmt: skip
    run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True, csv=True)
    ds = xr.open_dataset(tmp_path / "s.nc")
    assert ds["contact_force_max_per_wheel"].dims[-1] == "wheel" and list(ds["wheel"].values) == [1, 2]
    assert ds["contact_force_max_per_wheel"].attrs["units"] == "N"
    two = wheelflat.simulate(wagon="esx-empty-two-axle", speed_kmh=60, revolutions=0.6, metrics_only=True)
    one = wheelflat.simulate(wagon="esx-empty", speed_kmh=60, revolutions=0.6, metrics_only=True)
    sel = ds.sel(wagon="esx-empty-two-axle").squeeze()
    for k, w in enumerate(two.wheel_metrics):
        assert float(sel["contact_force_max_per_wheel"].sel(wheel=k + 1)) == w["contact_force_max_N"]
        assert float(sel["contact_loss_count_per_wheel"].sel(wheel=k + 1)) == w["contact_loss_count"]
    assert float(sel["contact_force_max"]) == two.metrics["contact_force_max_N"]  # the wagon's: over its wheels
    quarter = ds.sel(wagon="esx-empty").squeeze()["contact_force_max_per_wheel"].values
    assert quarter[0] == one.metrics["contact_force_max_N"] and np.isnan(quarter[1])
    assert "comment" in ds["suspension_slipped_per_wheel"].attrs  # a flag with a NaN is stored as a float
    # plotted, a wheel is a curve each, not an axis of the study
    figures = dict(study_figures(ds, metrics=["contact_force_max_per_wheel", "contact_force_max"]))
    assert set(figures) == {"contact_force_max_per_wheel_vs_wagon", "contact_force_max_vs_wagon"}
    assert len(figures["contact_force_max_per_wheel_vs_wagon"].axes[0].lines) == 2
    assert len(figures["contact_force_max_vs_wagon"].axes[0].lines) == 1
    ds.close()
    csv = (tmp_path / "s.csv").read_text().splitlines()
    assert len(csv) == 3 and "contact_force_max_wheel_2 [N]" in csv[0].split(",")
    # a journal record of the two-axle case without its wheels (as an older version wrote it) is not taken
    journal = tmp_path / "s.nc.cases.jsonl"
    lines = journal.read_text().splitlines()
    recs = [json.loads(line) for line in lines]
    for rec in recs:
        rec["metrics"].pop("wheels", None)
        rec["check"] = wheelflat.study.sweep.record_check(rec["key"], rec["metrics"])
    journal.write_text("".join(json.dumps(r) + "\n" for r in recs))
    with pytest.warns(UserWarning, match="1 lines are not valid records"):
        assert run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True, force=True).computed == 1
    ds = xr.open_dataset(tmp_path / "s.nc")
    assert (
        float(ds.sel(wagon="esx-empty-two-axle", wheel=2).squeeze()["contact_force_max_per_wheel"])
        == (two.wheel_metrics[1]["contact_force_max_N"])
    )
    ds.close()


def test_a_study_of_flat_shapes_equals_single_runs(tmp_path):
    # the shape and input axes (issue 14): each case is the single run of its flat
    spec = build_spec(options={"speed": "80", "flat_shape": "new,rounded", "flat_input": "raw,trajectory",
                               "flat_depth": "0.5", "flat_length": "80"}, settings={"revolutions": 1.0})  # fmt: skip
    run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True)
    ds = xr.open_dataset(tmp_path / "s.nc")
    assert ds["contact_force_max"].dims[-2:] == ("flat_shape", "flat_input")
    for shape, make in (("new", lambda i: NewFlat(length=0.08, input=i)),
                        ("rounded", lambda i: RoundedFlat(depth=0.5e-3, length=0.08, input=i))):  # fmt: skip
        for mode in ("raw", "trajectory"):
            m = wheelflat.simulate(speed_kmh=80, flat=make(mode), revolutions=1.0, metrics_only=True).metrics
            sel = ds.sel(flat_shape=shape, flat_input=mode).squeeze()
            assert float(sel["contact_force_max"]) == m["contact_force_max_N"]
    ds.close()


def test_zarr_output_and_csv(tmp_path):
    spec = build_spec(options={"speed": "60,120"}, settings={"revolutions": 0.6})
    report = run_sweep(spec, tmp_path / "s.zarr", workers=1, quiet=True, csv=True)
    ds = xr.open_zarr(tmp_path / "s.zarr")
    assert ds.sizes["speed"] == 2 and "contact_force_max" in ds
    assert (tmp_path / "s.csv").read_text().count("\n") == 3
    assert str(tmp_path / "s.csv") in report.files


def _cli(*args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "wheelflat", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)  # fmt: skip


# a study of ~2-4 s on two workers: 10 km/h cases are the longest
MID = ["--speed", "10:30:2", "--flat-depth", "0.1:0.6:0.1", "--wagon", "esx-loaded,esx-empty"]


def _wait_for_lines(path: Path, n: int, proc: subprocess.Popen, timeout: float = 60.0) -> None:
    t0 = time.time()
    while time.time() - t0 < timeout:
        if path.exists() and path.read_text().count("\n") >= n:
            return
        if proc.poll() is not None:
            raise AssertionError(f"sweep ended early: {proc.stderr.read() if proc.stderr else ''}")
        time.sleep(0.05)
    raise AssertionError("sweep made no progress")


@pytest.mark.parametrize("batch_size", [None, 3])
def test_batch_plan_covers_every_case_once_longest_first(batch_size):
    """Batches partition each kernel group; the plan is longest-first; sizes follow the target or batch_size."""
    rng = np.random.default_rng(4)
    groups = {("track", v): list(range(100 * g, 100 * g + n)) for g, (v, n) in enumerate([(3, 17), (9, 40), (27, 1)])}
    cost = {i: 1e5 / v * rng.uniform(0.9, 1.1) for (_, v), idx in groups.items() for i in idx}
    plan = plan_batches(groups, cost, target=2e5, batch_size=batch_size)
    assert sorted(i for _, b in plan for i in b) == sorted(cost)  # every case once
    assert all(set(b) <= set(groups[g]) for g, b in plan)  # one kernel per batch
    costs = [sum(cost[i] for i in b) for _, b in plan]
    assert costs == sorted(costs, reverse=True)
    for g, idx in groups.items():
        sizes = [len(b) for h, b in plan if h == g]
        assert max(sizes) - min(sizes) <= 1  # nearly equal parts, no tiny remainder
        if batch_size:
            assert len(sizes) == -(-len(idx) // batch_size)
        else:  # round(group cost / target) parts, at least one: 17 cases of ~3.3e4 steps -> 3
            assert len(sizes) == max(1, round(sum(cost[i] for i in idx) / 2e5))
    assert [len([b for h, b in plan if h == g]) for g in groups] == ([6, 14, 1] if batch_size else [3, 2, 1])


def test_batch_plan_ends_on_halved_batches():
    """With ``halved``, the last batches of the longest-first order are cut in two: every case still once, one
    kernel a batch, longest first, and the study ends on batches of half the cost of the others; a batch size
    the caller gives is kept as given."""
    groups = {("track", v): list(range(100 * g, 100 * g + 30)) for g, v in enumerate([1, 2, 3])}
    cost = {i: 1e5 for idx in groups.values() for i in idx}
    whole = plan_batches(groups, cost, target=5e5)
    plan = plan_batches(groups, cost, target=5e5, halved=4)
    assert sorted(i for _, b in plan for i in b) == sorted(cost)
    assert all(set(b) <= set(groups[g]) for g, b in plan)
    sizes = [len(b) for _, b in plan]
    assert sizes == sorted(sizes, reverse=True) and len(plan) == len(whole) + 4
    assert set(sizes[-8:]) == {2, 3} and sum(sizes[-8:]) == 4 * 5 and set(sizes[:-8]) == {5}  # 18 batches of 5
    assert plan_batches(groups, cost, target=5e5, batch_size=5, halved=4) == plan_batches(groups, cost, 5e5, 5)


def _mid_sweep_started(out: Path) -> tuple[subprocess.Popen, CaseStore]:
    """The program sweeping the MID study into ``out``, once 20 cases are stored."""
    proc = _cli("sweep", "--out", str(out), "--workers", "2", "--batch-size", "2", *MID)
    store = CaseStore(out)
    _wait_for_lines(store.path, 20, proc)
    return proc, store


def _rerun_computes_only_the_rest(out: Path, store: CaseStore) -> None:
    """After a stopped MID sweep: some cases kept, no study file; the same command computes the rest."""
    kept = len(store.load())
    total = 11 * 6 * 2
    assert 20 <= kept < total and not out.exists()
    proc = _cli("sweep", "--out", str(out), "--workers", "2", "--json", *MID)
    stdout, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    report = json.loads(stdout)
    assert report["computed"] == total - kept and report["reused"] == kept


@pytest.mark.slow
def test_interrupt_and_resume(tmp_path):
    out = tmp_path / "s.nc"
    proc, store = _mid_sweep_started(out)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGINT, err  # ended by SIGINT after cleaning up: the shell's 130
    assert "interrupted" in err and "Traceback" not in err
    _rerun_computes_only_the_rest(out, store)
    # identical to the study run in one go
    ref = tmp_path / "ref.nc"
    assert main(["sweep", "--out", str(ref), "--workers", "2", *MID]) == 0
    a, b = xr.open_dataset(out), xr.open_dataset(ref)
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
    a.close()
    b.close()


@pytest.mark.slow
def test_killed_client_loses_no_finished_case(tmp_path):
    """Issue 4 item 4, a killed client: SIGKILL of the program mid-sweep keeps every case it had stored
    (a line torn by the kill is skipped), its workers end by themselves, and the same command then
    computes only the rest."""
    import psutil

    out = tmp_path / "s.nc"
    proc, store = _mid_sweep_started(out)
    children = psutil.Process(proc.pid).children(recursive=True)
    proc.kill()
    proc.communicate(timeout=60)
    # each worker watches its parent (wheelflat._util.worker_watch, a 0.2 s poll): gone within seconds
    _, alive = psutil.wait_procs(children, timeout=10)
    assert not alive, f"processes left running after the client was killed: {alive}"
    _rerun_computes_only_the_rest(out, store)
    with xr.open_dataset(out) as ds:
        assert int(ds["contact_force_max"].isnull().sum()) == 0 and ds["contact_force_max"].size == 11 * 6 * 2


@pytest.mark.slow
@pytest.mark.skipif(sys.platform == "win32", reason="needs a pseudo-terminal")
def test_progress_bar_on_a_terminal_only(tmp_path):
    """Issue 4 item 5: cases done, rate and time left on a terminal; nothing on a pipe."""
    import pty

    args = [sys.executable, "-m", "wheelflat", "sweep", "--workers", "1", "--batch-size", "2", *SMALL_ARGS]
    piped = subprocess.run([*args, "--out", str(tmp_path / "p.nc")], capture_output=True, text=True, timeout=120)
    assert piped.returncode == 0, piped.stderr
    assert "cases/s" not in piped.stderr and "8/8" not in piped.stderr
    main_fd, tty_fd = pty.openpty()
    proc = subprocess.Popen([*args, "--out", str(tmp_path / "t.nc")], stdout=subprocess.PIPE, stderr=tty_fd)
    os.close(tty_fd)
    seen = b""
    while True:
        try:
            chunk = os.read(main_fd, 4096)
        except OSError:  # the terminal closed with the process
            break
        if not chunk:
            break
        seen += chunk
    os.close(main_fd)
    assert proc.wait(timeout=120) == 0
    text = seen.decode(errors="replace")
    assert "8/8" in text and "cases/s" in text and "0:00:00" in text, text  # done/total, rate, time left


def _scheduler_address(sched_file: Path, timeout: float = 30.0) -> str:
    """The address in a scheduler file, once the scheduler has written it whole (the file appears before its
    content does)."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        try:
            return str(json.loads(sched_file.read_text())["address"])
        except (OSError, ValueError, KeyError):
            time.sleep(0.1)
    raise AssertionError(f"no scheduler address in {sched_file} after {timeout:g} s")


@contextlib.contextmanager
def _remote_cluster(tmp_path: Path, n_workers: int) -> Iterator[tuple[str, subprocess.Popen, list]]:
    """A real dask-scheduler with ``n_workers`` dask-workers (one thread, no nanny), each its own process, up
    and connected: (address, scheduler process, worker processes). All are killed at the end."""
    sched_file = tmp_path / "scheduler.json"
    env = os.environ | {"PYTHONWARNINGS": "ignore"}
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file)],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)  # fmt: skip
    workers: list[subprocess.Popen] = []
    try:
        address = _scheduler_address(sched_file)
        workers = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file",
                                     str(sched_file), "--nthreads", "1", "--no-nanny", "--no-dashboard"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
                   for _ in range(n_workers)]  # fmt: skip
        from distributed import Client

        with Client(address) as c:
            c.wait_for_workers(n_workers, timeout=60)
        yield address, scheduler, workers
    finally:
        for p in [scheduler, *workers]:
            p.kill()
            p.wait()


@pytest.mark.slow
def test_real_scheduler_two_workers_and_a_killed_worker(tmp_path):
    with _remote_cluster(tmp_path, 2) as (address, _, workers):
        out = tmp_path / "remote.nc"
        proc = _cli("sweep", "--out", str(out), "--scheduler", address, "--batch-size", "2", *MID)
        _wait_for_lines(CaseStore(out).path, 10, proc)
        workers[0].kill()  # one worker dies mid-sweep
        _, err = proc.communicate(timeout=180)
        assert proc.returncode == 0, err
        local = tmp_path / "local.nc"
        assert main(["sweep", "--out", str(local), "--workers", "2", *MID]) == 0
        a, b = xr.open_dataset(out), xr.open_dataset(local)
        assert int(np.isnan(a["contact_force_max"]).sum()) == 0
        xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())
        a.close()
        b.close()


def test_plot_study(tmp_path, capsys):
    spec = build_spec(options={"speed": "40,80,120", "wagon": "esx-loaded,esx-empty"}, settings={"revolutions": 0.6})
    run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True)
    assert main(["plot", str(tmp_path / "s.nc"), "--out", str(tmp_path / "figs")]) == 0
    pngs = sorted(p.name for p in (tmp_path / "figs").glob("*.png"))
    assert "s_dynamic_force_max_vs_speed.png" in pngs and "s_dynamic_force_max_map.png" in pngs
    assert main(["plot", str(tmp_path / "s.nc"), "--metric", "nonsense"]) == 2
    # a netCDF file that is not a study, and a file that is not netCDF
    xr.Dataset({"x": ("t", [1.0])}).to_netcdf(tmp_path / "foreign.nc")
    (tmp_path / "junk.nc").write_text("not netcdf")
    capsys.readouterr()
    for name in ("foreign.nc", "junk.nc", "missing.nc"):
        assert main(["plot", str(tmp_path / name)]) == 2
        assert len(capsys.readouterr().err.strip().splitlines()) == 1


def test_in_process_callers_spawn_their_workers(tmp_path, monkeypatch):
    # fork is the program's default only: a caller's process may hold threads (as pytest's does)
    import wheelflat.study.cluster as cluster_module

    seen = []
    real = cluster_module.local_cluster

    def spy(workers=None, start_method="spawn"):
        seen.append(start_method)
        return real(workers, start_method)

    monkeypatch.setattr(cluster_module, "local_cluster", spy)
    assert main(["sweep", "--out", str(tmp_path / "a.nc"), "--workers", "1", "--speed", "60"]) == 0
    run_sweep(build_spec(options={"speed": "70"}), tmp_path / "b.nc", workers=1, quiet=True)
    assert seen == ["spawn", "spawn"]


def test_heap_frozen_while_the_sweep_runs_and_handed_back(tmp_path, monkeypatch):
    """Python's collector leaves the process's objects alone while a sweep runs (workers forked then
    inherit them frozen), and has them back after it, also after a sweep that failed."""
    import gc

    import wheelflat.study.cluster as cluster_module

    frozen = []
    real = cluster_module.local_cluster

    def spy(workers=None, start_method="spawn"):
        frozen.append(gc.get_freeze_count())
        return real(workers, start_method)

    def broken(workers=None, start_method="spawn"):
        raise RuntimeError("no cluster")

    assert gc.get_freeze_count() == 0
    monkeypatch.setattr(cluster_module, "local_cluster", spy)
    run_sweep(build_spec(options={"speed": "70"}), tmp_path / "a.nc", workers=1, quiet=True)
    assert frozen[0] > 10_000  # the modules loaded here, at the least
    assert gc.get_freeze_count() == 0
    monkeypatch.setattr(cluster_module, "local_cluster", broken)
    with pytest.raises(RuntimeError, match="no cluster"):
        run_sweep(build_spec(options={"speed": "80"}), tmp_path / "b.nc", workers=1, quiet=True)
    assert gc.get_freeze_count() == 0


def test_background_import_loads_what_is_missing_and_defers_errors(tmp_path, monkeypatch):
    """The assembly's modules load in a thread while the workers compute; nothing starts where they are
    loaded already, and a module that fails there raises where it is used, with its own error."""
    from wheelflat.study.cluster import import_in_background

    (tmp_path / "wf_probe_ok.py").write_text("VALUE = 42\n")
    (tmp_path / "wf_probe_bad.py").write_text("raise ImportError('probe is broken')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("wf_probe_ok", "wf_probe_bad"):
        monkeypatch.delitem(sys.modules, name, raising=False)
    thread = import_in_background(("wf_probe_ok", "wf_probe_bad"))
    assert thread is not None
    thread.join(timeout=30)
    assert sys.modules["wf_probe_ok"].VALUE == 42 and "wf_probe_bad" not in sys.modules
    with pytest.raises(ImportError, match="probe is broken"):
        import wf_probe_bad  # noqa: F401
    assert import_in_background(("wf_probe_ok", "json")) is None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="fork start is used on Linux only")
def test_forked_and_spawned_workers_give_the_same_study(tmp_path):
    # fork in the program's own process (the CLI's default on Linux); spawn in this one, which runs
    # threads of pytest's and earlier tests' (fork is refused as a default here for that reason)
    spec = build_spec(options=SMALL)
    proc = _cli("sweep", "--out", str(tmp_path / "fork.nc"), "--workers", "2", "--start-method", "fork", *SMALL_ARGS)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    b = run_sweep(spec, tmp_path / "spawn.nc", workers=2, quiet=True, start_method="spawn")
    assert b.computed == spec.size
    with xr.open_dataset(tmp_path / "fork.nc") as x, xr.open_dataset(tmp_path / "spawn.nc") as y:
        xr.testing.assert_identical(x, y)


@pytest.mark.slow
@pytest.mark.parametrize("start_method", ["fork", "spawn"])
def test_ctrl_c_at_any_moment(tmp_path, start_method):
    """Ctrl-C wherever it lands (loading modules, starting the cluster, mid-study, writing, shutting down):
    ended by SIGINT (the shell's 130) after one `interrupted` line, or exit 0 if the study was already
    written; never a traceback, and never a study file from an interrupted run. The moments are spread
    over one run's length."""
    if start_method == "fork" and not sys.platform.startswith("linux"):
        pytest.skip("fork start is used on Linux only")
    t0 = time.perf_counter()
    proc = _cli("sweep", "--out", str(tmp_path / "full.nc"), "--workers", "2", "--start-method", start_method, *MID)
    proc.communicate(timeout=120)
    length = time.perf_counter() - t0
    for i, frac in enumerate((0.03, 0.2, 0.45, 0.7, 0.95)):
        out = tmp_path / f"s{i}.nc"
        proc = _cli("sweep", "--out", str(out), "--workers", "2", "--start-method", start_method, *MID)
        time.sleep(frac * length)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode in (0, -signal.SIGINT) and "Traceback" not in err, (frac, proc.returncode, err)
        assert out.exists() == (proc.returncode == 0), (frac, err)
        if proc.returncode == -signal.SIGINT:
            assert err.strip().splitlines()[-1].startswith("interrupted"), err


@pytest.mark.slow
def test_ctrl_c_as_the_study_appears_changes_nothing(tmp_path):
    """Ctrl-C the moment the study file is on disk: the command is done, so it ends with exit 0 and its
    report. (CI once caught Ctrl-C landing between the rename and the command's end: exit 130 beside a
    written study.) The file is watched every 0.5 ms, so the signal lands within the last steps."""
    out = tmp_path / "s.nc"
    proc = _cli("sweep", "--out", str(out), "--workers", "2", *MID)
    t0 = time.time()
    while not out.exists() and proc.poll() is None and time.time() - t0 < 120:
        time.sleep(0.0005)
    proc.send_signal(signal.SIGINT)
    stdout, err = proc.communicate(timeout=120)
    assert out.exists() and proc.returncode == 0, (proc.returncode, err)
    assert "Traceback" not in err and "computed" in stdout, (stdout, err)


def _kill_and_count_survivors(
    tmp_path: Path, workers: int, when: str, sig: int = signal.SIGKILL, start_method: str = "fork"
) -> list:
    """Start a sweep of ``workers`` workers (forked or spawned), send ``sig`` to the program ``when`` ("start":
    as soon as its first worker exists; "mid": once cases are stored), and return the worker processes alive
    10 s later. The program's pipes must close too (no worker holds them)."""
    import psutil

    proc = _cli("sweep", "--out", str(tmp_path / "s.nc"), "--workers", str(workers), "--batch-size", "2",
                "--start-method", start_method, *MID)  # fmt: skip
    parent = psutil.Process(proc.pid)
    t0 = time.time()
    children: list = []
    while time.time() - t0 < 60:
        children = parent.children(recursive=True)
        ready = len(children) >= 1 if when == "start" else CaseStore(tmp_path / "s.nc").path.exists()
        if ready or proc.poll() is not None:
            break
        time.sleep(0.01)
    children = parent.children(recursive=True)
    proc.send_signal(sig)
    proc.communicate(timeout=30)  # returns only once nobody holds the program's stdout and stderr
    _, alive = psutil.wait_procs(children, timeout=10)
    return alive


@pytest.mark.slow
@pytest.mark.parametrize(
    "workers, when, start_method",
    [(8, "start", "fork"), (4, "mid", "fork"), (4, "start", "spawn"), (4, "mid", "spawn")],
)
def test_workers_end_within_seconds_of_a_killed_client(tmp_path, workers, when, start_method):
    """Issue 12 item 1: forked workers used to outlive a killed client (inherited keep-alive pipes, the
    last-resort exit disabled in forked workers): 1 of 3 kills at 16 workers, 2 of 2 at 32. Spawned workers
    end by distributed's own safeguards (their nanny's keep-alive pipe is their own)."""
    assert _kill_and_count_survivors(tmp_path, workers, when, start_method=start_method) == []


@pytest.mark.slow
def test_sigterm_ends_a_sweep_like_ctrl_c(tmp_path):
    out = tmp_path / "s.nc"
    proc = _cli("sweep", "--out", str(out), "--workers", "2", "--batch-size", "2", *MID)
    _wait_for_lines(CaseStore(out).path, 10, proc)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGINT, err
    lines = [ln for ln in err.strip().splitlines() if not ln.startswith("warning:")]
    assert len(lines) == 1 and lines[0].startswith("interrupted:") and "finished cases are kept" in lines[0]


def test_workers_are_capped_at_a_multiple_of_the_cpus(tmp_path, capsys):
    from wheelflat.study.cluster import WORKERS_PER_CPU

    n = WORKERS_PER_CPU * (os.cpu_count() or 1) + 1
    assert main(["sweep", "--out", str(tmp_path / "s.nc"), "--workers", str(n)]) == 2
    assert f"--workers = {n}: a whole number from 1 to {n - 1}" in capsys.readouterr().err


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.slow
def test_a_scheduler_without_workers_and_one_that_cannot_be_reached(tmp_path, capsys, monkeypatch):
    """Issue 12 items 2 and 10: said within seconds, in one line, exit 2 (it used to wait for ever, or say
    "internal error" after 22 s)."""
    import wheelflat.study.cluster
    import wheelflat.study.tasks

    monkeypatch.setattr(wheelflat.study.tasks, "WORKER_WAIT", 2.0)
    monkeypatch.setattr(wheelflat.study.cluster, "CONNECT_TIMEOUT", 2)
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    t0 = time.time()
    assert main(["sweep", "--out", str(tmp_path / "a.nc"), "--scheduler", address]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"the Dask scheduler at {address} cannot be reached" in err[0]
    assert time.time() - t0 < 15
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", str(port), "--no-dashboard"], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        t0 = time.time()
        code = 2
        for _ in range(40):  # the scheduler takes a moment to listen
            code = main(["sweep", "--out", str(tmp_path / "b.nc"), "--scheduler", address])
            err = capsys.readouterr().err
            if "has no workers" in err:
                break
            time.sleep(0.25)
        assert code == 2 and "has no workers (waited 2 s)" in err and "--wait-for-workers" in err
        assert time.time() - t0 < 30
    finally:
        scheduler.terminate()
        scheduler.wait(timeout=30)


@pytest.mark.slow
def test_a_scheduler_lost_mid_study_is_said_in_one_line_and_keeps_the_finished_cases(tmp_path):
    with _remote_cluster(tmp_path, 1) as (address, scheduler, _):
        out = tmp_path / "remote.nc"
        proc = _cli("sweep", "--out", str(out), "--scheduler", address, "--batch-size", "1", *MID)
        store = CaseStore(out)
        _wait_for_lines(store.path, 3, proc)
        scheduler.kill()  # the scheduler dies mid-study
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 2, err
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "the Dask scheduler was lost mid-study" in lines[0], err
        assert "run the same command again" in lines[0]
        kept = len(store.load())
        assert kept >= 3 and f"{kept} finished cases" in lines[0]
        assert not out.exists()  # no study file from a part of the cases


def test_a_study_makes_the_rails_metrics_when_asked_and_runs_again_the_cases_without_them(tmp_path):
    # issue 16: the rail's bending moment, rail-seat load and stresses under the wheels are study variables, NaN
    # unless the study runs with its series (--rail-metrics); each is then the single run's. A study stored
    # without them, asked again with them, runs its cases again; asked once more, none
    spec = build_spec(options={"speed": "60,120", "wagon": "esx-loaded"}, settings={"revolutions": 1.0})
    out = tmp_path / "s.nc"
    assert run_sweep(spec, out, workers=1, quiet=True).computed == 2
    with xr.open_dataset(out) as ds:
        assert np.isnan(ds["rail_foot_stress_max"].values).all()
        assert ds["rail_foot_stress_max"].attrs["units"] == "Pa"
    assert run_sweep(spec, out, workers=1, quiet=True, rail_metrics=True).computed == 2
    assert run_sweep(spec, out, workers=1, quiet=True, rail_metrics=True).computed == 0
    with xr.open_dataset(out) as ds:
        for v in (60.0, 120.0):
            m = wheelflat.simulate(wagon="esx-loaded", speed_kmh=v, revolutions=1.0).metrics
            case = ds.sel(speed=v).squeeze()
            for key in ("rail_bending_moment_max_N_m", "rail_seat_load_max_N", "rail_foot_stress_max_Pa",
                        "rail_head_compression_max_Pa"):  # fmt: skip
                assert float(case[METRICS[key].variable]) == m[key], key


def test_a_fleet_study_over_wagons_and_tracks_of_different_structure_equals_single_runs(tmp_path):
    # issue 32, item 4: a study over a quarter wagon and the four-wheel bogie wagon on two tracks (--track a,b: a
    # track axis), each case the single run's; the wheel dimension is the bogie wagon's four wheels, the quarter
    # wagon's wheel 1 and NaN for the others; the dataset names each track's parameters
    tracks = "ballasted-concrete,ballasted-concrete-sleepers"
    spec = build_spec(options={"speed": "60", "wagon": "esx-loaded,y25-loaded"}, track=tracks,
                      settings={"revolutions": 0.6})  # fmt: skip
    assert spec.axes["track"] == ["ballasted-concrete", "ballasted-concrete-sleepers"]
    run_sweep(spec, tmp_path / "s.nc", workers=1, quiet=True)
    ds = xr.open_dataset(tmp_path / "s.nc")
    assert list(ds["track"].values) == spec.axes["track"] and list(ds["wheel"].values) == [1, 2, 3, 4]
    assert set(json.loads(ds.attrs["base_parameters_json"])["tracks"]) == set(spec.axes["track"])
    for track in spec.axes["track"]:
        for wagon in ("esx-loaded", "y25-loaded"):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the paper's CH on the Y25's 0.46 m wheels: said, the same for both
                r = wheelflat.simulate(wagon=wagon, track=track, speed_kmh=60, revolutions=0.6, metrics_only=True)
            sel = ds.sel(wagon=wagon, track=track).squeeze()
            assert float(sel["contact_force_max"]) == r.metrics["contact_force_max_N"]
            per_wheel = sel["contact_force_max_per_wheel"].values
            want = [w["contact_force_max_N"] for w in r.wheel_metrics] if r.wheel_metrics else [r.metrics[
                "contact_force_max_N"]]  # fmt: skip
            assert per_wheel[: len(want)].tolist() == want and np.all(np.isnan(per_wheel[len(want) :]))
    ds.close()


def test_one_track_named_is_the_studys_track_not_an_axis():
    # the dataset of a study of one track keeps the dimensions it had (no track axis of length 1)
    spec = build_spec(options={"speed": "60"}, track="ballasted-concrete-sleepers")
    assert "track" not in spec.axes and spec.track == "ballasted-concrete-sleepers"
    with pytest.raises(ParameterError, match=r"unknown track preset 'nope'"):
        build_spec(options={"speed": "60"}, track="ballasted-concrete,nope")

"""Property-based tests over the valid parameter space (hypothesis), and interrupted writes."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import wheelflat
from wheelflat import Flat, presets
from wheelflat._util.io import write_atomic
from wheelflat.model.checks import chord_depth

wagons = st.sampled_from(["esx-loaded", "esx-empty"])
speeds = st.floats(min_value=15.0, max_value=140.0)  # km/h
depths = st.floats(min_value=0.0, max_value=0.8)  # mm
lengths = st.floats(min_value=30.0, max_value=120.0)  # mm
laws = st.sampled_from(["linear", "hertz"])
stiffness = st.floats(min_value=1.0e6, max_value=5.0e6)  # N/m
friction = st.floats(min_value=0.05, max_value=0.5)

CHEAP = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _case(wagon, v, e, length, law, k, mu):
    w = presets.wagon(wagon).replace(suspension_stiffness=k, friction_kinetic=mu, friction_static=mu)
    flat = Flat(depth=min(e * 1e-3, chord_depth(w.wheel_radius, Flat(depth=0.0, length=length * 1e-3))),
                length=length * 1e-3)  # fmt: skip
    return dict(wagon=w, speed=v / 3.6, flat=flat, contact=law, revolutions=0.6)


@CHEAP
@given(wagons, speeds, depths, lengths, laws, stiffness, friction)
def test_every_valid_run_is_finite_and_never_pulls(wagon, v, e, length, law, k, mu):
    res = wheelflat.simulate(**_case(wagon, v, e, length, law, k, mu))
    s = res.series
    for name in ("Q", "zc", "zw", "rail", "friction", "ac", "aw"):
        assert np.all(np.isfinite(s[name])), name
    assert np.all(s["Q"] >= 0.0)
    m = res.metrics
    assert m["contact_force_min_N"] <= m["static_load_N"] <= m["contact_force_max_N"]


@CHEAP
@given(wagons, speeds, lengths, laws, stiffness, friction)
def test_no_flat_stays_in_static_equilibrium(wagon, v, length, law, k, mu):
    res = wheelflat.simulate(**_case(wagon, v, 0.0, length, law, k, mu))
    Qo = res.wagon.static_load
    assert np.max(np.abs(res.series["Q"] - Qo)) <= 1e-9 * Qo
    assert np.all(res.series["stuck"])


@settings(max_examples=10, deadline=None)
@given(wagons, speeds, depths, lengths, laws, stiffness, friction)
def test_bitwise_reproducible(wagon, v, e, length, law, k, mu):
    a = wheelflat.simulate(**_case(wagon, v, e, length, law, k, mu)).series
    b = wheelflat.simulate(**_case(wagon, v, e, length, law, k, mu)).series
    assert all(np.array_equal(a[n], b[n]) for n in a)


@pytest.mark.parametrize("exists", [True, False])
@pytest.mark.parametrize("error", [KeyboardInterrupt, OSError])
def test_interrupted_write_leaves_old_file_or_none(tmp_path, exists, error):
    target = tmp_path / "run.csv"
    if exists:
        target.write_text("old complete result\n")

    def write(p):
        p.write_text("half of a new res")
        raise error("interrupted")

    with pytest.raises(error):
        write_atomic(target, write)
    assert (target.read_text() == "old complete result\n") if exists else not target.exists()
    assert os.listdir(tmp_path) == (["run.csv"] if exists else [])


@pytest.mark.serial
def test_killed_writer_leaves_old_files(tmp_path):
    # a process killed in the middle of Result.save (here: while it writes the JSON, after the new
    # netCDF is written under its temporary name) leaves the previous files, all of them, intact
    import signal
    import subprocess
    import sys
    import time

    res = wheelflat.simulate(revolutions=0.6)
    res.save(tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    code = (
        "import time, wheelflat, wheelflat._util.io as io\n"
        "orig = io.write_atomic_many\n"
        "def slow(items, **kw):\n"
        "    items = [(p, (lambda w: (lambda q: (w(q), time.sleep(30))))(w)) if p.suffix == '.json' else (p, w)\n"
        "             for p, w in items]\n"
        "    return orig(items, **kw)\n"
        "io.write_atomic_many = slow\n"
        f"wheelflat.simulate(revolutions=2.0, speed=20.0).save({str(tmp_path)!r})\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code])
    t0 = time.time()
    while time.time() - t0 < 60 and not any(p.name.startswith(".run.json.") for p in tmp_path.iterdir()):
        time.sleep(0.05)  # the new JSON is being written under its temporary name
    assert any(p.name.startswith(".run.json.") for p in tmp_path.iterdir()), "the writer never got to the JSON"
    time.sleep(0.3)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    after = {p.name: p.read_bytes() for p in tmp_path.iterdir() if not p.name.startswith(".")}
    assert after == before  # every final file is the old one

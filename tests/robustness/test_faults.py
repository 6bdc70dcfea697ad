"""Issue 12, first items: studies that are never silently stale, specs of the wrong type, API arguments of the
wrong type, numbers the parser would misread."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

import wheelflat
from wheelflat import Contact, Flat, ParameterError, SolverSettings, presets
from wheelflat.cli import main
from wheelflat.study.spec import build_spec


def _one_line_error(args, capsys) -> str:
    assert main(args) == 2
    err = [ln for ln in capsys.readouterr().err.strip().splitlines() if not ln.startswith("warning:")]
    assert len(err) == 1 and "Traceback" not in err[0], err
    return err[0]


@pytest.mark.serial
def test_a_finished_study_is_checked_against_the_one_asked_for(tmp_path, capsys):
    out = str(tmp_path / "r.nc")
    base = ["sweep", "--revolutions", "0.6", "--workers", "1", "--out", out]
    assert main([*base, "--speed", "10:30:10"]) == 0
    capsys.readouterr()
    # a subset of the stored cases used to be reported as written while the file kept the three speeds
    assert "holds another study" in _one_line_error([*base, "--speed", "10,20"], capsys)
    # the same study again: nothing computed, and --csv on the rerun is honoured
    assert main([*base, "--speed", "10:30:10", "--csv", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["computed"] == 0 and report["files"][-1].endswith("r.csv")
    assert len((tmp_path / "r.csv").read_text().splitlines()) == 1 + 3
    # a truncated study file is found out, not reported as written
    data = (tmp_path / "r.nc").read_bytes()
    (tmp_path / "r.nc").write_bytes(data[: len(data) // 2])
    assert "cannot be read" in _one_line_error([*base, "--speed", "10:30:10"], capsys)
    assert main([*base, "--speed", "10:30:10", "--force"]) == 0
    with xr.open_dataset(tmp_path / "r.nc") as ds:
        assert list(ds["speed"].values) == [10.0, 20.0, 30.0]


def test_a_contact_stiffness_axis_does_not_collide_with_its_metric(tmp_path):
    from wheelflat.params.registry import PARAMETERS
    from wheelflat.study.sweep import assemble, dimension_name

    names = [p.name for p in PARAMETERS.values()]
    dims = [dimension_name(n) for n in names]
    from wheelflat.model.metrics import METRICS, STUDY_VARIABLES

    assert not set(dims) & set(STUDY_VARIABLES) and len(set(dims)) == len(dims)
    spec = build_spec(sets=["contact.kH=1e9,1.2e9"], settings={"revolutions": 0.6})
    nan = dict.fromkeys(METRICS, 0.0)
    keys = [str(i) for i in range(spec.size)]
    ds = assemble(spec, keys, dict.fromkeys(keys, nan))
    assert "contact_stiffness_axis" in ds.dims and "contact_stiffness" in ds.data_vars
    ds.to_netcdf(tmp_path / "s.nc")  # used to fail: a dimension and a variable of one name


@pytest.mark.parametrize(
    "text, needle",
    [
        ("[sweep]\nspeed = true\n", "--speed = True (bool): give a list"),
        ("[sweep]\nspeed = {a = 1}\n", "give a list [a, b]"),
        ("[sweep]\nspeed = [[80]]\n", "is not a number or a name"),
        ("[sweep]\nspeed = 1979-05-27\n", "give a list [a, b]"),
        ("[sweep]\nspeed = '10:inf:1'\n", "start and stop must be finite"),
        ("[sweep]\nspeed = '0:1e9:1'\n", "more than 100,000"),
        ("sweep = 5\n", "sweep must be a table"),
        ("solver = 5\n", "solver must be a table"),
        ("[sweep]\nset = [1]\n", "[sweep.set]"),
        ("[sweep.set]\n'wagon.k' = {a = 1}\n", "not tables"),
        ("[sweep.set]\n'wagon.k' = [1e6]\n'wagon.suspension_stiffness' = [2e6]\n", "given twice"),
        ("track = ['a']\n", "track must be a table"),
        ("[sweep]\nspeed = " + "[" * 2000 + "]" * 2000 + "\n", "nested too deeply"),
    ],
)
def test_spec_values_of_the_wrong_type_are_user_errors(text, needle, tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_text(text)
    assert needle in _one_line_error(["sweep", "--spec", str(f), "--out", str(tmp_path / "s.nc")], capsys)


def test_spec_files_in_other_encodings(tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_bytes("\ufeff[sweep]\nspeed = [80]\n".encode())  # a UTF-8 byte-order mark is fine
    assert build_spec(spec_file=f).axes["speed"] == [80.0]
    f.write_bytes("[wagon]\nname = 'W\xe4gen'\n".encode("latin-1"))
    assert "not UTF-8 text" in _one_line_error(["run", "--spec", str(f)], capsys)


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--set", "wagon.k=1e6", "--set", "wagon.suspension_stiffness=2e6"], "given twice"),
        (["--workers", "0"], "--workers = 0"),
        (["--workers", "-1"], "--workers = -1"),
        (["--batch-size", "-5"], "--batch-size = -5"),
        (["--speed", "1_20"], "without '_'"),
    ],
)
def test_sweep_options_that_were_misread(args, needle, tmp_path, capsys):
    assert needle in _one_line_error(["sweep", "--out", str(tmp_path / "s.nc"), *args], capsys)


def test_run_numbers_and_folders_that_were_misread(capsys):
    assert "did you mean 120?" in _one_line_error(["run", "--speed", "1_20"], capsys)
    assert "did you mean 120?" in _one_line_error(["run", "--speed=1_20"], capsys)
    assert "--out is empty" in _one_line_error(["run", "--out", ""], capsys)


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"wagon": 5}, "wagon = 5 (int) is not a preset name or a Wagon"),
        ({"track": None}, "track = None"),
        ({"flat": "x"}, "flat = 'x' (str) is not a Flat"),
        ({"settings": {"dt": 1e-5}}, "settings = {'dt': 1e-05} (dict) is not a SolverSettings"),
        ({"metrics_only": "no"}, "metrics_only = 'no' (str) is not True or False"),
        ({"contact": 1}, "contact = 1"),
    ],
)
def test_api_arguments_of_the_wrong_type(kwargs, needle):
    with pytest.raises(ParameterError, match=needle.replace("(", r"\(").replace(")", r"\)").replace("{", r"\{")):
        wheelflat.simulate(**kwargs)


def test_validators_store_plain_numbers(tmp_path):
    s = SolverSettings(dt=np.float32(1e-5), revolutions=np.int64(1), wavenumbers=np.int64(768))
    c = Contact(law="linear", stiffness=np.array(1.12e9))
    w = presets.wagon("esx-loaded").replace(carbody_mass=np.float64(9000.0))
    for obj in (s, c, w, Flat(depth=np.float32(2e-4))):
        for value in obj.to_dict().values():
            assert value is None or type(value) in (float, int, str), (obj, value)
    res = wheelflat.simulate(wagon=w, contact=c, settings=s)
    res.save(tmp_path)  # used to fail: numpy values are not JSON
    assert json.loads((tmp_path / "run.json").read_text())["parameters"]["settings"]["revolutions"] == 1.0


# ---- the journal and the kernel cache make things faster, never different ------------------------------------

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


def _journal(tmp_path, n: int = 3):
    from wheelflat.study.sweep import CaseStore

    store = CaseStore(tmp_path / "s.nc")
    from wheelflat.study.store import STORED_METRICS

    m = wheelflat.simulate(revolutions=0.6, metrics_only=True).metrics
    m = {key: m[key] for key in STORED_METRICS}  # as a study stores a case (tasks.batch_task)
    records = [(f"{i:032x}", m | {"contact_force_max_N": m["contact_force_max_N"] + i}) for i in range(n)]
    store.append(records)
    store.close()
    return store, dict(records)


@pytest.mark.parametrize(
    "edit",
    [
        lambda r: r.replace('"contact_force_max_N": 1', '"contact_force_max_N": 9'),  # an edited number
        lambda r: r.replace('"contact_loss_count": 0', '"contact_loss_count": NaN'),
        lambda r: r.replace('"contact_loss_time_s": 0.0', '"contact_loss_time_s": Infinity'),
        lambda r: r.replace('"suspension_slipped": true', '"suspension_slipped": "yes"'),
        lambda r: '{"key": "' + "0" * 32 + '", "metrics": null, "check": "x"}',
        lambda r: '{"key": "' + "0" * 32 + '", "metrics": [1, 2], "check": "x"}',
        lambda r: "[" * 5000,
        lambda r: r[: len(r) // 2],  # torn by a killed writer
    ],
)
def test_bad_journal_lines_are_skipped_counted_and_computed_again(edit, tmp_path):
    store, records = _journal(tmp_path)
    lines = store.path.read_text().splitlines()
    lines[0] = edit(lines[0])
    store.path.write_text("\n".join(lines) + "\n")
    done = store.load()
    assert store.bad == 1 and done == {k: v for k, v in records.items() if k != f"{0:032x}"}


def test_conflicting_duplicates_are_both_dropped(tmp_path):
    from wheelflat.study.sweep import record_check

    store, records = _journal(tmp_path)
    key = f"{1:032x}"
    other = records[key] | {"contact_force_max_N": 1.0}
    with store.path.open("a") as f:
        f.write(json.dumps({"key": key, "metrics": other, "check": record_check(key, other)}) + "\n")
    assert key not in store.load() and store.bad == 1


@settings(max_examples=200, deadline=None)
@given(data=st.data())
def test_no_journal_content_changes_a_result(data, tmp_path_factory):
    # property: whatever happens to the bytes of the journal, every case that load() returns is one that was
    # written, with the numbers it was written with
    tmp = tmp_path_factory.mktemp("j")
    if not hasattr(test_no_journal_content_changes_a_result, "base"):
        test_no_journal_content_changes_a_result.base = _journal(tmp)  # one simulation for all examples
    store, records = test_no_journal_content_changes_a_result.base
    text = bytearray(store.path.read_bytes())
    for _ in range(data.draw(st.integers(1, 5))):
        i = data.draw(st.integers(0, len(text) - 1))
        text[i] = data.draw(st.integers(0, 255))
    from wheelflat.study.sweep import CaseStore

    planted = CaseStore(tmp / "x.nc")
    planted.path.write_bytes(bytes(text))
    for key, metrics in planted.load().items():
        assert records[key] == metrics


def _cache_entry(tmp_path, monkeypatch):
    from wheelflat.track import kernel as K

    monkeypatch.setenv("WHEELFLAT_CACHE_DIR", str(tmp_path))
    K._cached_kernel.cache_clear()
    track, s = presets.track("ballasted-concrete"), SolverSettings()
    fresh = K.track_kernel(track, 25.0, s)
    (path,) = tmp_path.glob("kernel-*.npz")
    return K, track, s, fresh, path


def _rewrite(path, digest=True, **changes):
    """Rewrite a cache entry with ``changes``, as a well-formed entry whose digest matches (``digest``), so
    that only the physics checks can see the change, or with the digest of the old content."""
    from wheelflat.track.kernel import _digest

    with np.load(path) as f:
        arrays = {k: f[k] for k in f.files} | changes
    if digest:
        arrays["digest"] = np.array(_digest(arrays))
    np.savez(path.with_suffix(""), **arrays)  # savez adds .npz


@pytest.mark.parametrize(
    "damage",
    [
        lambda p: p.write_bytes(b""),
        lambda p: p.write_bytes(p.read_bytes()[:200]),
        lambda p: p.write_bytes(p.read_bytes()[:-40] + b"\0" * 40),
        lambda p: _rewrite(p, key=np.array("0" * 32)),  # a good entry of another case
        lambda p: _rewrite(p, residues=np.load(p)["residues"] * 1.03),
        lambda p: _rewrite(p, near=np.load(p)["near"] * 1.2),
        lambda p: _rewrite(p, poles=np.load(p)["poles"] * 0 + 1.01),
        lambda p: _rewrite(p, near=np.load(p)["near"][:5]),
        lambda p: _rewrite(p, poles=np.load(p)["poles"].real),
        lambda p: _rewrite(p, digest=False, residues=np.load(p)["residues"] * (1 + 1e-9)),
        lambda p: _rewrite(p, residues=np.load(p)["residues"] * (1 + 1e-4)),  # a digest that matches
    ],
)
def test_a_damaged_kernel_cache_entry_is_computed_again(damage, tmp_path, monkeypatch):
    K, track, s, fresh, path = _cache_entry(tmp_path, monkeypatch)
    damage(path)
    K._cached_kernel.cache_clear()
    with pytest.warns(UserWarning, match="is not valid"):
        again = K.track_kernel(track, 25.0, s)
    assert np.array_equal(again.poles, fresh.poles) and np.array_equal(again.near, fresh.near)
    K._cached_kernel.cache_clear()
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the entry was rewritten: no warning the next time
        assert np.array_equal(K.track_kernel(track, 25.0, s).residues, fresh.residues)
    K._cached_kernel.cache_clear()


@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_no_kernel_cache_content_changes_an_answer(data, tmp_path_factory):
    # property: damage of any bytes of an entry (a digest sees it) gives the fresh kernel, bit for bit; an
    # entry rewritten whole with rescaled or shifted numbers and a matching digest is refused by the physics
    # checks, or (a change within them) moves the peak force by less than the fit's 1e-3 tolerance
    import warnings

    from wheelflat.track import kernel as K

    tmp = tmp_path_factory.mktemp("c")
    mp = pytest.MonkeyPatch()
    mp.setenv("WHEELFLAT_CACHE_DIR", str(tmp))
    try:
        track, s, V = presets.track("ballasted-concrete"), SolverSettings(revolutions=0.6), 25.0
        base = getattr(test_no_kernel_cache_content_changes_an_answer, "base", None)
        if base is None:  # one fit and one run for all examples
            K._cached_kernel.cache_clear()
            fresh = K.track_kernel(track, V, s)
            (entry,) = tmp.glob("kernel-*.npz")
            peak = wheelflat.simulate(speed=V, settings=s, metrics_only=True).metrics["contact_force_max_N"]
            base = test_no_kernel_cache_content_changes_an_answer.base = (fresh, entry.read_bytes(), entry.name, peak)
        fresh, content, name, peak = base
        path = tmp / name
        if data.draw(st.booleans(), label="bytes damaged"):
            text = bytearray(content)
            for _ in range(data.draw(st.integers(1, 5))):
                text[data.draw(st.integers(0, len(text) - 1))] = data.draw(st.integers(0, 255))
            path.write_bytes(bytes(text))
            K._cached_kernel.cache_clear()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                got = K.track_kernel(track, V, s)
            for field in ("near", "poles", "residues"):
                assert np.array_equal(getattr(got, field), getattr(fresh, field))
            return
        path.write_bytes(content)
        field = data.draw(st.sampled_from(["near", "poles", "residues"]))
        with np.load(path) as f:
            value = f[field]
        i = data.draw(st.integers(0, value.size - 1))
        factor = data.draw(st.one_of(st.floats(0.5, 2.0), st.floats(1 - 1e-3, 1 + 1e-3)))
        value = value.copy()
        value[i] *= factor
        _rewrite(path, **{field: value})
        K._cached_kernel.cache_clear()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            got = K.track_kernel(track, V, s)
            new = wheelflat.simulate(speed=V, settings=s, metrics_only=True).metrics["contact_force_max_N"]
        assert abs(new / peak - 1) < 1e-3
        assert got.frequency_error < K.FREQUENCY_TOLERANCE
    finally:
        mp.undo()
        K._cached_kernel.cache_clear()


# ---- a full disk is said as such ------------------------------------------------------------------------------


@pytest.fixture
def small_disk(tmp_path):
    """A 256 KiB file system (tmpfs, where this process may mount one), else a folder whose writes fail with
    ENOSPC (injected)."""
    import subprocess

    mount = tmp_path / "small"
    mount.mkdir()
    ok = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mount)], capture_output=True,
                        check=False).returncode == 0  # fmt: skip
    yield mount, ok
    if ok:
        subprocess.run(["umount", str(mount)], check=False)


def _inject_enospc(monkeypatch, folder):
    import builtins
    import errno

    real = builtins.open

    def full(file, *args, **kw):
        if str(file).startswith(str(folder)) and any(m in (args[0] if args else kw.get("mode", "r")) for m in "wa+"):
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(file, *args, **kw)

    monkeypatch.setattr(builtins, "open", full)
    import xarray

    def nc_full(self, path=None, *a, **k):
        if str(path).startswith(str(folder)):
            raise RuntimeError("NetCDF: HDF error")  # what netCDF says on a full disk
        raise AssertionError("not reached")

    monkeypatch.setattr(xarray.Dataset, "to_netcdf", nc_full)
    import wheelflat._util.io

    monkeypatch.setattr(wheelflat._util.io.shutil, "disk_usage", lambda p: type("U", (), {"free": 0})())


def test_a_full_disk_is_said_plainly_and_leaves_nothing(small_disk, monkeypatch, capsys):
    folder, real = small_disk
    if not real:
        _inject_enospc(monkeypatch, folder)
    out = folder / "run"
    assert main(["run", "--revolutions", "2", "--out", str(out), "--csv"]) == 2
    err = [ln for ln in capsys.readouterr().err.splitlines() if not ln.startswith("warning:")]
    assert len(err) == 1 and "No space left on device" in err[0] and "internal error" not in err[0], err
    assert not any(p.name.startswith(".") for p in out.rglob("*")) if out.exists() else True
    assert not (out / "run.nc").exists()


@pytest.mark.slow
@pytest.mark.serial
def test_a_full_disk_during_a_study_is_said_plainly(small_disk, tmp_path, monkeypatch, capsys):
    folder, real = small_disk
    if not real:
        pytest.skip("needs a real small file system (mount)")
    (folder / "filler").write_bytes(b"\0" * (256 * 1024 - 8192))
    out = folder / "s.nc"
    code = main(["sweep", "--out", str(out), "--speed", "10:120:10", "--flat-depth", "0.1:0.6:0.1",
                 "--revolutions", "0.6", "--workers", "1"])  # fmt: skip
    err = [ln for ln in capsys.readouterr().err.splitlines() if not ln.startswith("warning:")]
    assert code == 2 and len(err) == 1 and "No space left on device" in err[0], err
    assert not out.exists() and not [p for p in folder.iterdir() if p.name.startswith(".")]


def test_run_out_written_meanwhile_is_not_replaced_without_force(tmp_path, monkeypatch, capsys):
    # two `run --out same` at once: the check before the work passed for both; the second must not replace
    import wheelflat.solve.fast

    real = wheelflat.solve.fast.solve_system

    def meanwhile(*args, **kw):
        out = real(*args, **kw)
        (tmp_path / "o").mkdir(exist_ok=True)
        (tmp_path / "o" / "run.json").write_text("the other run's")
        return out

    monkeypatch.setattr(wheelflat.solve.fast, "solve_system", meanwhile)
    assert main(["run", "--revolutions", "0.6", "--out", str(tmp_path / "o")]) == 2
    assert "another process; add --force" in capsys.readouterr().err
    assert (tmp_path / "o" / "run.json").read_text() == "the other run's"
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["run.json"]  # none of ours, no temporaries
    assert main(["run", "--revolutions", "0.6", "--out", str(tmp_path / "o"), "--force"]) == 0


@pytest.mark.serial
def test_huge_studies_are_counted_before_they_are_built(tmp_path, capsys):
    import time

    t0 = time.time()
    args = ["sweep", "--out", str(tmp_path / "s.nc"), "--speed", "10:120:0.01", "--flat-depth", "0.01:0.6:0.001"]
    err = _one_line_error(args, capsys)  # 11,001 x 591 = 6.5 M cases
    assert "6,501,591 cases, more than 1,000,000; add --max-cases 6501591" in err and time.time() - t0 < 5


@pytest.mark.serial
def test_a_long_study_says_how_long_before_it_starts(tmp_path, monkeypatch, capsys):
    import wheelflat.study.sweep
    from wheelflat.study.sweep import run_sweep

    monkeypatch.setattr(wheelflat.study.sweep, "LONG_RUN", 0.0)
    run_sweep(build_spec(options={"speed": "60,120"}, settings={"revolutions": 0.6}), tmp_path / "s.nc", workers=1)
    err = capsys.readouterr().err
    import math

    steps = sum(math.ceil(0.6 * 2 * math.pi * 0.5 / (v / 3.6) / 1e-5) for v in (60, 120))  # 0.6 rev, R = 0.5 m
    assert f"sweep: 2 cases, {steps:.3g} time steps: about 0 s on 1 worker, at 4 M steps/s each" in err


def test_a_cross_kernel_is_cached_on_disk_and_checked_when_loaded(tmp_path, monkeypatch):
    # issue 15: the two-axle wagon's cross kernels are kept in the point kernels' disk cache, under a key
    # that holds the offset; a good entry comes back bit for bit without a fit, a damaged one (its bytes, or
    # numbers rewritten whole with a matching digest that the cross receptance from residues refuses, or
    # another case's) is fitted afresh with a warning
    import warnings

    from wheelflat.track import cross_kernel as KC

    monkeypatch.setenv("WHEELFLAT_CACHE_DIR", str(tmp_path))
    KC._cached.cache_clear()
    track, s, V, d = presets.track("ballasted-concrete"), SolverSettings(), 60 / 3.6, 5.4
    fresh = KC.cross_kernel(track, V, s, d)
    (path,) = tmp_path.glob("kernel-*.npz")
    assert not list(tmp_path.glob("*.tmp.npz"))
    fits = []
    monkeypatch.setattr(KC, "fit_cross_kernel", lambda *a: fits.append(a) or fresh)
    KC._cached.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = KC.cross_kernel(track, V, s, d)
    assert not fits and np.array_equal(again.near, fresh.near) and np.array_equal(again.residues, fresh.residues)
    assert again.frequency_error == pytest.approx(fresh.frequency_error, rel=1e-9)
    good = path.read_bytes()
    for damage in (
        lambda p: p.write_bytes(p.read_bytes()[:-40] + b"\0" * 40),
        lambda p: _rewrite(p, residues=np.load(p)["residues"] * 1.03),
        lambda p: _rewrite(p, near=np.load(p)["near"][:100]),
        lambda p: _rewrite(p, key=np.array("0" * 32)),
    ):
        path.write_bytes(good)
        damage(path)
        KC._cached.cache_clear()
        with pytest.warns(UserWarning, match="cross kernel cache entry .* is not valid"):
            KC.cross_kernel(track, V, s, d)
        assert len(fits) == 1
        fits.clear()
    KC._cached.cache_clear()
    assert KC.cross_kernel(track, V, s, -d) is fresh and fits  # the other offset is another entry
    KC._cached.cache_clear()


def test_compiled_code_is_cached_under_a_key_of_every_source_file(tmp_path):
    """numba checks a cached function against its own file only (numba issue #1833): a change to the track
    memory's history left the time loop, cached from another file, running the old code. Every compiled
    function of the package is cached under a hash of all its source files (wheelflat._util.jit), so any change to
    any of them compiles afresh."""
    from wheelflat._util import jit as _jit
    from wheelflat.model import contact
    from wheelflat.solve import array_loop as fast_any
    from wheelflat.solve import quarter_loop as fast_quarter
    from wheelflat.track import memory

    (tmp_path / "sub").mkdir()
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    key = _jit.source_key(tmp_path)
    assert _jit.source_key(tmp_path) == key  # the same sources, the same compiled code
    (tmp_path / "sub" / "b.py").write_text("y = 3\n")  # a callee's file in another folder
    changed = _jit.source_key(tmp_path)
    assert changed != key
    (tmp_path / "sub" / "b.py").rename(tmp_path / "sub" / "c.py")  # the same text under another name
    assert _jit.source_key(tmp_path) not in (key, changed)
    folder = _jit.cache_folder()
    assert folder.endswith(f"wheelflat-{_jit.source_key()}")
    for func in (memory.history, memory.commit, fast_any.march_any, fast_any.compiled_solve_small,
                 fast_quarter.march_quarter, contact.solve_contact):  # fmt: skip
        assert func._cache._cache_path.startswith(folder), func


def test_a_moment_kernel_is_cached_on_disk_and_checked_when_loaded(tmp_path, monkeypatch):
    """The track quantities' kernels (track_response, here the rail's moment) are kept beside the track kernels:
    a good entry comes back bit for bit; a damaged one, or one rewritten whole with other weights (digest and
    all), is computed again with a warning, since its static sum and transfer function are checked against the
    residues when loaded."""
    import warnings

    from wheelflat.track.kernel import cache_dir, kernel_settings
    from wheelflat.track.response import kernel_weights

    monkeypatch.setenv("WHEELFLAT_CACHE_DIR", str(tmp_path))
    track, s = presets.track("ballasted-concrete"), kernel_settings(SolverSettings())
    kernel_weights.cache_clear()
    first = np.array(kernel_weights(track, 30.0, s, 0.0, "moment"))
    (entry,) = cache_dir().glob("moment-*.npz")
    kernel_weights.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.array_equal(kernel_weights(track, 30.0, s, 0.0, "moment"), first)
    data = dict(np.load(entry))
    entry.write_bytes(entry.read_bytes()[:200])  # damaged
    kernel_weights.cache_clear()
    with pytest.warns(UserWarning, match="moment kernel cache entry .* is not valid"):
        assert np.array_equal(kernel_weights(track, 30.0, s, 0.0, "moment"), first)
    import hashlib

    other = data["weights"] * 1.01  # rewritten whole: a consistent digest, other numbers
    np.savez(entry, key=data["key"], weights=other, digest=np.array(hashlib.sha256(other.tobytes()).hexdigest()))
    kernel_weights.cache_clear()
    with pytest.warns(UserWarning, match="transfer function at 0 Hz is 0.01 off"):
        assert np.array_equal(kernel_weights(track, 30.0, s, 0.0, "moment"), first)
    kernel_weights.cache_clear()


def test_a_points_split_kernels_are_cached_on_disk_and_checked_when_loaded(tmp_path, monkeypatch):
    """A fixed point's split kernels (track_points.split_table) are kept beside the track kernels: a good entry
    comes back bit for bit; a damaged one, or one rewritten whole with other near weights (digest and all), is
    made again with a warning, since its rebuilt kernels are checked against the residues when loaded."""
    import warnings

    from wheelflat.outputs.points import grid, split_table
    from wheelflat.track import point_kernels as point_memory
    from wheelflat.track.kernel import cache_dir, kernel_settings

    monkeypatch.setenv("WHEELFLAT_CACHE_DIR", str(tmp_path))
    track, s, V = presets.track("ballasted-concrete"), kernel_settings(SolverSettings()), 30.0
    split_table.cache_clear()
    first = split_table(track, V, s, "moment")
    (entry,) = cache_dir().glob("points-moment-*.npz")

    def same(a, b):
        return all(np.array_equal(getattr(a, n), getattr(b, n)) for n in ("near", "coefficients", "tails", "bound"))

    split_table.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert same(split_table(track, V, s, "moment"), first)
    data = dict(np.load(entry))
    entry.write_bytes(entry.read_bytes()[:300])  # damaged
    split_table.cache_clear()
    with pytest.warns(UserWarning, match="moment point kernels cache entry .* is not valid"):
        assert same(split_table(track, V, s, "moment"), first)
    other = point_memory.SplitKernels(data["near"] * 1.01, data["coefficients"], data["tails"], float(data["bound"]))
    point_memory.write_split(entry, str(data["key"]), other, *grid())  # rewritten whole, a consistent digest
    split_table.cache_clear()
    with pytest.warns(UserWarning, match=r"its kernel at -2 m is 0.0\d+ off the residues at 0 Hz"):
        assert same(split_table(track, V, s, "moment"), first)
    split_table.cache_clear()


def test_the_ring_modes_are_cached_on_disk_and_checked_when_loaded(tmp_path, monkeypatch):
    """The discrete track's ring modes are kept beside the kernels: a good entry comes back bit for bit and
    silently; a damaged one, or one rewritten whole (digest and all) with a mode lost or rescaled, is made again
    with a warning naming what failed, since its modes are checked against the ring's matrices when loaded."""
    import warnings

    from wheelflat.track import discrete as D
    from wheelflat.track.kernel import cache_dir

    monkeypatch.setenv("WHEELFLAT_CACHE_DIR", str(tmp_path))
    track = presets.track("ballasted-concrete").replace(support="discrete")
    D.cached_modes.cache_clear()
    first = D.cached_modes(track, 0.6, 12)
    (entry,) = cache_dir().glob("ring-*.npz")
    D.cached_modes.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = D.cached_modes(track, 0.6, 12)
    assert np.array_equal(again.shapes, first.shapes) and np.array_equal(again.poles, first.poles)
    data = dict(np.load(entry))

    def rewritten(**changes):
        arrays = {k: v for k, v in data.items() if k != "digest"} | changes
        np.savez(entry.with_suffix(""), digest=np.array(D.modes_digest(arrays)), **arrays)

    lost = data["shapes"].copy()
    lost[:, 3] = lost[:, 4]
    poles = data["poles"].copy()
    poles[3] = poles[4]
    for damage, message in (
        (lambda: entry.write_bytes(entry.read_bytes()[:300]), "is not valid"),
        (lambda: rewritten(shapes=lost, poles=poles), "not all of the ring's"),
        (lambda: rewritten(shapes=data["shapes"] * 1.01), "not normalised"),
        (lambda: rewritten(poles=data["poles"] * 1.001), "off the ring's equations of motion"),
        (lambda: rewritten(key=np.array("0" * 32)), "another key"),
    ):
        damage()
        D.cached_modes.cache_clear()
        with pytest.warns(UserWarning, match=f"ring modes cache entry .*{message}"):
            fresh = D.cached_modes(track, 0.6, 12)
        assert np.array_equal(fresh.shapes, first.shapes)
    assert not list(tmp_path.glob(".*tmp*"))  # no temporary left
    D.cached_modes.cache_clear()


@pytest.mark.parametrize("scale", [None, 1.001, 1.0 + 1e-6])
def test_a_cross_kernel_no_fit_passes_is_kept_whole_and_a_changed_one_is_computed_again(scale, tmp_path, monkeypatch):
    # issue 32: the response 14 m from a wheel (a bogie wagon's wheels on the other bogie) has no fit that passes
    # and is its direct weights over the memory; they are kept on disk (the key names the memory), read back
    # identical, and an entry whose weights were changed, with a digest that matches, is computed again (its
    # compliance is not the one it had: the check sees 1e-6 of the weights)
    import warnings

    from wheelflat.track import cross_kernel as C

    monkeypatch.setenv("WHEELFLAT_CACHE_DIR", str(tmp_path))
    C._cached.cache_clear()
    track, s = presets.track("ballasted-concrete"), SolverSettings()
    fresh = C.cross_kernel(track, 25.0, s, 14.0)
    assert fresh.direct
    (path,) = tmp_path.glob("kernel-*.npz")
    if scale is not None:
        _rewrite(path, near=np.load(path)["near"] * scale)
    C._cached.cache_clear()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        again = C.cross_kernel(track, 25.0, s, 14.0)
    assert np.array_equal(again.near, fresh.near) and again.direct
    assert any("cross kernel cache entry" in str(w.message) for w in caught) == (scale is not None)

"""Interfaces a report can use (issue 11, items 8-16): help text, one name per quantity, presets, files, plots."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import wheelflat
from wheelflat.cli import main


def _help(args: list[str]) -> str:
    proc = subprocess.run([sys.executable, "-m", "wheelflat", *args, "--help"], capture_output=True, text=True,
                          env=os.environ | {"COLUMNS": "200"}, check=True)  # fmt: skip
    return proc.stdout


def test_help_keeps_units_and_shows_flags_as_flags():
    text = _help(["run"])
    for unit in ("Running speed [km/h]", "Flat depth e [mm]", "kH [MN/m]", "[wheel revolutions]", "Time step [s]"):
        assert unit in text, unit
    assert "--plot " in text and "<bool>" not in text and "BOOLEAN" not in text
    assert "Speeds [km/h]" in _help(["sweep"])


def test_version_and_debug_after_the_subcommand(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"wheelflat {wheelflat.__version__}"
    assert main(["run", "--revolutions", "0.6", "--debug"]) == 0  # accepted after the subcommand
    assert "peak contact force" in capsys.readouterr().out


def test_debug_after_the_subcommand_shows_the_traceback(monkeypatch, capsys):
    import wheelflat.solve.reference

    def boom(*args, **kw):
        raise RuntimeError("boom")

    monkeypatch.setattr(wheelflat.solve.reference, "solve_system", boom)
    assert main(["run", "--solver", "reference", "--debug"]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_one_name_per_quantity(tmp_path, capsys):
    from wheelflat.model.metrics import METRICS, study_variable

    # every metric of run --json is a study variable of the same meaning and unit, or the study's speed axis
    assert main(["run", "--json", "--revolutions", "0.6"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(METRICS) <= set(doc)
    assert main(["sweep", "--speed", "40,120", "--out", str(tmp_path / "s.nc"), "--workers", "1", "--csv"]) == 0
    capsys.readouterr()
    ds = xr.open_dataset(tmp_path / "s.nc")
    for key, metric in METRICS.items():
        if metric.variable is not None:
            assert ds[metric.variable].attrs["units"] == metric.cf_unit
            assert study_variable(key) == metric.variable
    ds.close()
    # the JSON names are taken by `plot --metric`, and the CSV header carries the units
    assert main(["plot", str(tmp_path / "s.nc"), "--metric", "contact_force_max_N"]) == 0
    assert "s_contact_force_max_vs_speed.png" in capsys.readouterr().out
    header = (tmp_path / "s.csv").read_text().splitlines()[0].split(",")
    assert "speed [km/h]" in header and "flat_depth [mm]" in header and "contact_force_max [N]" in header
    assert "carbody_acceleration_max [m s-2]" in header and "suspension_slipped" in header
    # run.json holds what run --json prints (issue 29): the metrics' names, "wheels", "parameters"
    assert main(["run", "--revolutions", "0.6", "--out", str(tmp_path / "r")]) == 0
    written = json.loads((tmp_path / "r" / "run.json").read_text())
    assert set(written) == set(doc) and set(METRICS) <= set(written)


def test_presets_show_units_and_short_names(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for text in ("carbody_mass (Mc) = 9350 kg", "suspension_stiffness (k) = 2.57e+06 N/m",
                 "pad_stiffness (kp) = 1.19266e+08 N/m^2", "per metre of rail", "rail_modulus (E) = 2.1e+11 Pa",
                 "hertz_constant (CH) = 1.186e+11 N/m^1.5"):  # fmt: skip
        assert text in out, text


def test_the_papers_preset_does_not_warn_a_users_pair_does(recwarn):
    import warnings

    warnings.simplefilter("always")
    wheelflat.simulate(revolutions=0.6, metrics_only=True)
    assert not [w for w in recwarn if "friction_static" in str(w.message)]
    res = wheelflat.simulate(revolutions=0.6, metrics_only=True)
    assert "mu_s = 0.30 below mu_c = 0.33" in res.provenance()["wagon"]["source"]  # documented instead
    w = wheelflat.presets.wagon("esx-loaded").replace(friction_static=0.2)
    with pytest.warns(UserWarning, match="friction_static = 0.2 is below"):
        wheelflat.simulate(wagon=w, revolutions=0.6, metrics_only=True)


def test_reproduce_does_not_warn_about_the_presets():
    proc = subprocess.run([sys.executable, "-c", "import wheelflat.model.system as c, wheelflat as w\n"
                           "from wheelflat import presets\n"
                           "c.check_run(presets.wagon('esx-empty'), presets.track('ballasted-concrete'), "
                           "w.Contact(), w.Flat(), 20.0, w.SolverSettings())"],
                          capture_output=True, text=True, check=True)  # fmt: skip
    assert "friction" not in proc.stderr


def test_csv_is_opt_in_and_large_files_are_announced(tmp_path, monkeypatch, capsys):
    assert main(["run", "--revolutions", "0.6", "--out", str(tmp_path / "a")]) == 0
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == ["run.json", "run.nc"]
    assert "--csv needs --out" in (main(["run", "--csv"]), capsys.readouterr().err)[1]
    import wheelflat.outputs.result

    monkeypatch.setattr(wheelflat.outputs.result, "LARGE_FILE", 1e5)  # 0.6 rev is 11,000 rows: about 2.5 MB of CSV
    with pytest.warns(UserWarning, match=r"run.csv will take about \d+ MB"):
        wheelflat.simulate(revolutions=0.6).save(tmp_path / "b", csv=True)


def test_documented_names_work_after_a_bare_import():
    code = ("import wheelflat\n"
            "assert {'presets', 'simulate', 'Flat', 'Contact'} <= set(dir(wheelflat))\n"
            "print(wheelflat.presets.wagon('esx-empty').carbody_mass)")  # fmt: skip
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "2100.0"


def test_docs_cited_by_messages_are_in_the_repository():
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    text = (root / "docs" / "paper.md").read_text()
    for note in range(1, 10):
        assert f"\n{note}. **" in text
    readme = (root / "README.md").read_text()
    assert "shared/seed" not in readme and "NOTES.md" not in readme
    for path in (root / "src" / "wheelflat").rglob("*.py"):
        assert "NOTES" not in path.read_text(), path


# ---- plots --------------------------------------------------------------------------------------------------


def _study(values: dict[str, list], metric_shape_fn=None) -> xr.Dataset:
    """A small synthetic study with the layout of run_sweep's datasets (units, long names)."""
    units = {"speed": "km/h", "flat_depth": "mm", "flat_length": "mm", "wagon": "", "contact": ""}
    coords = {d: (d, np.array(v), {"long_name": d.replace("_", " "), "units": units.get(d, "N m-1")})
              for d, v in values.items()}  # fmt: skip
    shape = tuple(len(v) for v in values.values())
    data = np.arange(np.prod(shape), dtype=float).reshape(shape) * 1e3 + 1e5
    return xr.Dataset({"contact_force_max": (list(values), data, {"long_name": "largest contact force",
                                                                    "units": "N"})}, coords=coords)  # fmt: skip


def test_plot_any_axis_with_threshold_and_title():
    from wheelflat.study.plots import study_figures

    ds = _study({"wagon": ["esx-loaded", "esx-empty"], "speed": [40.0, 80.0, 120.0], "flat_depth": [0.2, 0.4, 0.8]})
    figs = dict(study_figures(ds, metrics=["contact_force_max_N"], x="flat_depth", thresholds=[150.0]))
    fig = figs["contact_force_max_vs_flat_depth"]
    ax = fig.axes[0]
    assert ax.get_xlabel() == "flat depth [mm]" and "kN" in ax.get_ylabel()
    assert any(np.allclose(line.get_ydata(), 150.0) for line in ax.get_lines())  # the threshold line
    assert "peak contact force against flat_depth" in fig._suptitle.get_text()
    assert len(ax.get_legend().get_texts()) == 6 + 1  # 2 wagons x 3 speeds, and the threshold
    with pytest.raises(wheelflat.ParameterError, match="--x track: not a swept axis"):
        study_figures(ds, x="track")


def test_plot_keeps_a_key_past_12_curves():
    from wheelflat.study.plots import study_figures

    many = {"speed": [40.0, 80.0], "wagon_suspension_stiffness": list(np.linspace(1e6, 3e6, 20))}
    fig = dict(study_figures(_study(many)))["contact_force_max_vs_speed"]
    assert any(a.get_label() == "<colorbar>" for a in fig.axes)  # 20 curves: a colour bar names them
    cats = {"speed": [40.0, 80.0], "wagon": [f"w{i}" for i in range(5)], "flat_depth": [0.1, 0.2, 0.3, 0.4]}
    fig = dict(study_figures(_study(cats)))["contact_force_max_vs_speed"]
    panels = [a for a in fig.axes if a.get_visible()]
    assert len(panels) == 5 and all(a.get_legend() is not None for a in panels)  # a panel per wagon


def test_heat_map_labels_categories_and_gives_uneven_values_equal_cells():
    from wheelflat.study.plots import study_figures

    ds = _study({"wagon": ["esx-loaded", "esx-empty"], "flat_depth": [0.1, 0.2, 0.6, 1.0]})
    fig = dict(study_figures(ds, x="flat_depth"))["contact_force_max_map"]
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["esx-loaded", "esx-empty"]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["0.1", "0.2", "0.6", "1"]
    assert len(ax.texts) == 8  # each cell labelled with its value
    assert ax.texts[0].get_text() == "100"  # kN


def test_run_png_zooms_on_the_impact_and_labels_the_peak():
    res = wheelflat.simulate(revolutions=2.0)
    fig = res.plot()
    zoom = fig.axes[1]
    peak = res.metrics["contact_force_max_N"] / 1e3
    lo, hi = zoom.get_xlim()
    assert hi - lo < 15.0  # ms, around the impact, out of a 377 ms window
    assert any(f"peak {peak:.1f} kN" in t.get_text() for t in zoom.texts)
    for ax in fig.axes:  # legends sit above the axes, outside the curves
        legend = ax.get_legend()
        assert legend is not None and legend.get_bbox_to_anchor().y0 >= ax.get_window_extent().y1 - 1


@pytest.mark.serial
def test_a_long_run_says_how_long_and_stops_at_ctrl_c(tmp_path):
    # a run estimated above a minute says so before it starts; Ctrl-C in its compiled loop (which holds off
    # signals) ends it within a second or two, with the one-line message, and leaves no thread or process
    import os
    import signal
    import subprocess
    import sys
    import time

    env = os.environ | {"WHEELFLAT_CACHE_DIR": str(tmp_path)}
    cmd = [sys.executable, "-m", "wheelflat", "run", "--speed", "0.5", "--revolutions", "200", "--metrics-only"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        line = p.stderr.readline()
        assert line.startswith("run: 4.52e+08 time steps: about ") and "M steps/s" in line
        time.sleep(4.0)  # the kernel is fitted (about 1 s) and the march has begun
        assert p.poll() is None
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
        assert time.monotonic() - t0 < 5.0
    finally:
        p.kill()
    assert p.returncode in (-signal.SIGINT, 130)
    assert err.strip().splitlines() == ["interrupted; files being written were left as they were"]

"""Answers a practitioner can act on (issue 29): the Hertz law by default with the paper's linear law as its
limit, every answer naming its assumptions, the detector's reading as a limit quantity, figures in the format
their suffix names, files that hold what the screen showed, runs without a flat, research cases on request,
and no silent waits."""

from __future__ import annotations

import contextlib
import io
import json
import time

import numpy as np
import pytest
from matplotlib.text import Text

import wheelflat
from wheelflat import Contact, Flat, ParameterError
from wheelflat.cli import main
from wheelflat.model.scenario import Scenario
from wheelflat.params import presets
from wheelflat.params.registry import allow_implausible


def run_json(capsys, *args: str) -> dict:
    assert main(["run", "--json", *args]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_hertz_law_is_the_default_everywhere(capsys):
    assert Contact().law == "hertz"
    assert Scenario.build().contact.law == "hertz"
    assert wheelflat.simulate(revolutions=0.6, metrics_only=True).contact.law == "hertz"
    doc = run_json(capsys, "--revolutions", "0.6")
    assert doc["parameters"]["contact"]["law"] == "hertz"
    # the paper's law stays an option, and setting its stiffness kH implies it
    assert run_json(capsys, "--revolutions", "0.6", "--contact", "linear")["parameters"]["contact"]["law"] == "linear"
    assert run_json(capsys, "--revolutions", "0.6", "--contact-stiffness", "1000")["parameters"]["contact"] == {
        "law": "linear", "hertz_constant": pytest.approx(11.86e10), "stiffness": pytest.approx(1e9)}  # fmt: skip


def test_the_linear_law_of_the_tangent_stiffness_is_the_hertz_laws_limit_for_a_shallow_flat():
    # Hertz, Q = CH delta^1.5, linearised about the static load is a spring of the tangent stiffness
    # dQ/d delta = 1.5 Qo / delta_o: for a flat ever shallower the two give the same dynamic force, their
    # difference of first order in the depth (the next term of the expansion), halving as the depth halves
    # (measured 4.1e-5, 2.1e-5, 1.0e-5 of it at 4, 2, 1 um). The paper's kH = Qo / delta_o (Eq. 9) is the
    # secant, not the tangent: its dynamic force stays 1.6 % below the Hertz law's however shallow the flat
    from wheelflat.model.contact import linear_stiffness

    tangent = Contact(law="linear", stiffness=1.5 * linear_stiffness(100e3, Contact(law="linear")))

    def dynamic(depth: float, contact) -> float:
        m = wheelflat.simulate(flat=Flat(depth=depth), speed_kmh=60, revolutions=0.6, metrics_only=True,
                               contact=contact).metrics  # fmt: skip
        return m["dynamic_force_max_N"] / m["static_load_N"]

    gaps = []
    for depth in (4e-6, 2e-6, 1e-6):
        hertz = dynamic(depth, "hertz")
        gaps.append(abs(dynamic(depth, tangent) / hertz - 1))
        secant = dynamic(depth, "linear") / hertz - 1
        assert -0.02 < secant < -0.012, depth  # the secant's constant offset, not a limit
    assert gaps[0] < 1e-4
    assert gaps[0] / gaps[1] == pytest.approx(2.0, rel=0.1) and gaps[1] / gaps[2] == pytest.approx(2.0, rel=0.1)


def test_a_speed_limit_names_its_assumptions(capsys):
    args = ["limit", "--threshold", "200", "--speed", "40,80", "--flat-shape", "new", "--flat-length", "40"]
    assert main(args) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].startswith("  for wagon esx-loaded, track ballasted-concrete, new flat 40 mm long")
    assert "trajectory input" in out[1] and "Hertz contact" in out[1]
    assert main([*args, "--json"]) == 0
    a = json.loads(capsys.readouterr().out)["assumptions"]
    assert a["wagon"] == "esx-loaded" and a["track"] == "ballasted-concrete" and a["input"] == "trajectory"
    assert a["contact"].startswith("Hertz") and a["flats"][0].startswith("new flat 40 mm long")
    assert a["dt_s"] == 1e-5 and a["revolutions"] == 2.0


def test_a_limit_on_the_detectors_reading_is_checked_by_the_detector_below_and_above_it(capsys):
    # the detector's reading of the runs at the limit and a resolution above it, read again by run --wild
    # (its own command path): the one below the threshold, the other not
    args = ["limit", "--threshold", "230", "--speed", "40,60", "--resolution", "5", "--quantity", "wild_reading",
            "--flat-shape", "new", "--flat-length", "50", "--wild", "0", "--json"]  # fmt: skip
    assert main(args) == 0
    found = json.loads(capsys.readouterr().out)
    assert found["quantity"] == "wild_reading_N" and found["reached"]
    assert found["assumptions"]["detector"] == {"first_crib_m": 0.0, "cribs": 4, "cutoff_hz": None,
                                                "signal_rate_hz": None}  # fmt: skip
    v, width = found["speed_limit_km_h"], found["resolution_km_h"]
    readings = []
    for speed in (v, v + width):
        doc = run_json(capsys, "--speed", f"{speed}", "--flat-shape", "new", "--flat-length", "50", "--wild", "0")
        readings.append(doc["wild"]["wheels"][0]["peak_N"])
    assert readings[0] < 230e3 <= readings[1]


def test_the_detectors_options_go_with_its_reading_only(capsys):
    assert main(["limit", "--threshold", "300", "--wild-cutoff", "1000"]) == 2
    assert "go with --quantity wild_reading" in capsys.readouterr().err
    assert main(["run", "--wild-cutoff", "1000"]) == 2
    assert "--wild-cutoff is the detector's filter: give --wild too" in capsys.readouterr().err


def test_the_detectors_filter_lowers_the_reading_of_a_short_impact(capsys):
    # a 500 Hz low-pass takes the impact's kHz content out of the crib's reading (its gain falls to 1/sqrt(2) at
    # the cut-off and below 0.06 at twice it): the filtered reading is lower, and still above the static load
    base = ["--speed", "80", "--flat-shape", "new", "--flat-length", "60", "--wild", "-0.6"]
    raw = run_json(capsys, *base)["wild"]
    low = run_json(capsys, *base, "--wild-cutoff", "500")["wild"]
    assert low["cutoff_hz"] == 500.0 and raw["cutoff_hz"] is None
    assert 100e3 < low["wheels"][0]["peak_N"] < 0.9 * raw["wheels"][0]["peak_N"]


@pytest.mark.parametrize("suffix, magic", [("pdf", b"%PDF"), ("svg", b"<?xml"), ("png", b"\x89PNG")])
def test_a_figure_is_written_in_the_format_its_suffix_names(tmp_path, suffix, magic):
    path = tmp_path / f"limit.{suffix}"
    assert main(["limit", "--threshold", "500", "--speed", "40,60", "--plot", str(path)]) == 0
    assert path.read_bytes().startswith(magic)


def test_a_figure_of_an_unknown_format_is_refused_before_the_runs(tmp_path, capsys):
    start = time.perf_counter()
    assert main(["limit", "--threshold", "500", "--plot", str(tmp_path / "limit.jpg")]) == 2
    assert "a figure is written as its suffix says, .png, .pdf or .svg" in capsys.readouterr().err
    assert time.perf_counter() - start < 30  # refused, not run: the 23 runs of the default grid take longer
    assert not list(tmp_path.iterdir())


def test_the_limit_plot_marks_no_limit_where_the_threshold_is_not_reached_and_keeps_its_texts_inside():
    from wheelflat.outputs.plots import pyplot
    from wheelflat.study.limit import speed_limit

    case = Scenario.build(speed_kmh=40)
    found = speed_limit(case, wheelflat.SolverSettings(), "contact_force_max_N", 900e3, [40 / 3.6, 60 / 3.6], 0.5)
    assert not found.reached
    fig = found.plot()
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert not any(label.startswith("limit") for label in labels) and "threshold 900 kN" in labels
    assert fig.axes[0].get_ylabel() == "peak contact force [kN]"
    _texts_inside(fig)
    pyplot().close(fig)


def test_run_json_in_out_is_what_run_json_prints(tmp_path, capsys):
    out = tmp_path / "o"
    args = ["--revolutions", "0.6", "--at", "0.3", "--out", str(out)]
    printed = run_json(capsys, *args)
    assert json.loads((out / "run.json").read_text()) == printed
    assert printed["files"] == [str(out / "run.nc"), str(out / "run.json")] and "points" in printed


def test_a_run_without_a_flat_says_so_and_reports_its_defects_peaks(capsys):
    args = ["--flat-depth", "0", "--rail-defect", "joint:angle=10,length=2,at=3", "--revolutions", "2.5"]
    doc = run_json(capsys, *args)
    assert doc["flat_passages"] == 0 and doc["window_dependent"] is False
    assert doc["contact_force_max_first_impact_N"] is None and doc["contact_force_max_last_impact_N"] is None
    (joint,) = doc["rail_defects"]
    # the joint is the run's only input: its passage holds the run's largest force
    assert joint["defect"].startswith("dipped joint 10 mrad") and joint["contact_force_max_N"] == [
        pytest.approx(doc["contact_force_max_N"], rel=1e-12)]  # fmt: skip
    # its P1 (the contact resonance, first) and P2 (the low-passed peak, below the raw one) told apart
    # (tests/published/test_jenkins_p2.py holds P2 to Jenkins' formula)
    assert 40 < joint["f2_hz"] < 70
    assert doc["static_load_N"] < joint["p1_N"][0] and joint["p2_N"][0] <= joint["contact_force_max_N"][0]
    assert main(["run", *args]) == 0
    text = capsys.readouterr().out
    assert "NO FLAT" in text and "per impact" not in text and "WINDOW-DEPENDENT" not in text
    assert "no flat (depth 0)" in text.splitlines()[0]


def test_a_research_case_runs_on_request_with_a_warning_and_is_recorded(capsys):
    args = ["--wagon", "esx-empty-two-axle", "--set", "wagon.wheelbase=40", "--speed", "60", "--revolutions", "1"]
    assert main(["run", *args]) == 2
    assert "(--allow-implausible runs it as a research case)" in capsys.readouterr().err
    assert main(["run", "--json", *args, "--allow-implausible"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["parameters"]["implausible"] == ["wagon.wheelbase = 40 m"]
    assert captured.err.count("warning: wagon.wheelbase = 40 m is outside the plausible range") == 1
    # what cannot be is still refused
    assert main(["run", "--set", "wagon.Mc=-5", "--allow-implausible"]) == 2
    assert "wagon.carbody_mass = -5 kg" in capsys.readouterr().err


def test_allow_implausible_in_the_api_warns_once_per_value_and_leaves_the_checks_as_they_were():
    with pytest.raises(ParameterError, match="implausible for a two-axle wagon"):
        presets.wagon("esx-empty-two-axle").replace(carbody_pitch_inertia=1e7)
    with pytest.warns(UserWarning, match="wagon.wheelbase = 40 m") as caught, allow_implausible():
        w = presets.wagon("esx-empty-two-axle").replace(wheelbase=40.0)
        w.replace(name="again")  # checked again: no second warning
    assert len(caught) == 1
    with pytest.raises(ParameterError, match="wagon.wheelbase"):  # outside the block, refused again
        w.replace(name="after")
    res = wheelflat.simulate(wagon=w, speed_kmh=60, revolutions=0.6, metrics_only=True, allow_implausible=True)
    assert res.provenance()["implausible"] == ["wagon.wheelbase = 40 m"]
    assert wheelflat.simulate(revolutions=0.6, metrics_only=True).provenance()["implausible"] == []


def test_slow_work_is_announced_while_it_runs_and_quick_work_is_not():
    from wheelflat._util.notice import notice_if_slow

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        with notice_if_slow("a quick thing", after=5.0):
            pass
        with notice_if_slow("a slow thing", after=0.05):
            time.sleep(1.0)  # twenty times the delay: the timer's thread has long printed
    assert err.getvalue() == "wheelflat: a slow thing\n"


def test_wheelflat_compile_builds_the_loops_ahead(capsys):
    assert main(["compile"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("compiling into ") and "the two-axle wagon's loop" in err and "done in" in err
    assert "the bogie wagon's loop" in err


def _texts_inside(fig) -> None:
    # everything drawn, every text included (the union of the drawn artists' boxes, in display units), lies
    # within the figure: nothing clipped at an edge or running off it (1 px of rounding)
    renderer = fig.canvas.get_renderer()
    fig.canvas.draw()
    drawn = fig.get_tightbbox(renderer).transformed(fig.dpi_scale_trans)
    box = fig.bbox
    assert box.x0 - 1 <= drawn.x0 and drawn.x1 <= box.x1 + 1 and box.y0 - 1 <= drawn.y0 and drawn.y1 <= box.y1 + 1
    titles = [t for t in fig.findobj(Text) if t.get_text() and t is getattr(fig, "_suptitle", None)]
    for t in titles:
        e = t.get_window_extent(renderer)
        assert box.x0 - 1 <= e.x0 and e.x1 <= box.x1 + 1, t.get_text()


def test_a_studys_figures_say_what_it_holds_in_report_units(tmp_path, capsys):
    import xarray as xr

    from wheelflat.outputs.plots import pyplot
    from wheelflat.study.plots import study_figures

    path = tmp_path / "new.nc"
    assert main(["sweep", "--out", str(path), "--flat-shape", "new", "--flat-length", "60", "--speed", "40,80",
                 "--flat-length", "50,60", "--rail-metrics", "--workers", "1"]) == 0  # fmt: skip
    capsys.readouterr()
    ds = xr.open_dataset(path)
    metrics = ["contact_force_max", "contact_loss_longest", "rail_foot_stress_max", "rail_bending_moment_max"]
    figs = dict(study_figures(ds, metrics=metrics, thresholds=[350.0, "rail_foot_stress_max=0.12 GPa"]))
    force = figs["contact_force_max_vs_speed"]
    title = force._suptitle.get_text()
    assert "flat_depth = 0.2" not in title and "flat_shape = new" in title
    assert force.axes[0].get_ylabel() == "peak contact force [kN]"
    legend = [t.get_text() for t in force.axes[0].get_legend().get_texts()]
    assert "flat_length = 50 mm" in legend and "threshold 350 kN" in legend
    stress = figs["rail_foot_stress_max_vs_speed"].axes[0]
    assert stress.get_ylabel() == "peak rail-foot stress [MPa]"
    assert any(np.allclose(line.get_ydata(), 120.0) for line in stress.get_lines())  # 0.12 GPa, in MPa
    assert figs["rail_bending_moment_max_vs_speed"].axes[0].get_ylabel() == "peak rail bending moment [kN m]"
    loss = figs["contact_loss_longest_vs_speed"].axes[0]
    assert loss.get_ylabel() == "longest loss of contact [ms]"
    assert not any("threshold" in t.get_text() for t in loss.get_legend().get_texts())  # 350 is a force's
    for fig in figs.values():
        _texts_inside(fig)
        pyplot().close(fig)
    with pytest.raises(ParameterError, match="is not a plotted metric"):
        study_figures(ds, metrics=["contact_force_max"], thresholds=["rail_seat_load_max=80"])
    with pytest.raises(ParameterError, match="'ms' is not a unit of contact_force_max"):
        study_figures(ds, metrics=["contact_force_max"], thresholds=["contact_force_max=80 ms"])
    ds.close()
    # the chord's depth of one length is stated where the study has one
    one = tmp_path / "one.nc"
    assert main(["sweep", "--out", str(one), "--flat-shape", "new", "--flat-length", "60", "--speed", "40,80",
                 "--workers", "1"]) == 0  # fmt: skip
    assert main(["plot", str(one), "--metric", "contact_force_max", "--format", "svg"]) == 0
    assert (tmp_path / "one_contact_force_max_vs_speed.svg").read_bytes().startswith(b"<?xml")
    ds = xr.open_dataset(one)
    title = dict(study_figures(ds, metrics=["contact_force_max"]))["contact_force_max_vs_speed"]._suptitle.get_text()
    assert "flat depth 0.901 mm (the new flat's chord's)" in title.replace("\n", " ")
    ds.close()


def test_the_csv_and_the_spreadsheet_hold_every_series_the_run_made(tmp_path, capsys):
    import pandas as pd
    import xarray as xr

    out = tmp_path / "o"
    args = ["--revolutions", "1.2", "--at", "0.3", "--wild", "-0.6", "--axlebox-cutoff", "2000", "--signal-rate",
            "50000", "--out", str(out), "--csv", "--xlsx"]  # fmt: skip
    doc = run_json(capsys, *args)
    csv = pd.read_csv(out / "run.csv", index_col=0)
    with xr.open_dataset(out / "run.nc") as ds:
        # the same numbers as the netCDF file (to the CSV's 9 digits), under readable headers with their units
        assert np.allclose(csv["contact_force [N]"].to_numpy(), ds["Q"].values, rtol=1e-8)
        assert np.allclose(
            csv["rail_bending_moment at x = 0.3 m [N m]"], ds["rail_bending_moment"].sel(x=0.3), rtol=1e-8
        )  # fmt: skip (the CSV's 9 digits)
        sampled = csv["axlebox_acceleration [m/s^2]"].dropna()
        assert len(sampled) == ds.sizes["t_signal"]  # a 50 kHz sensor: every second row of the 100 kHz series
        assert np.allclose(sampled.to_numpy(), ds["axlebox_acceleration"].values, rtol=1e-8)
        assert [c for c in csv.columns if c.startswith("wild_reading")] == [
            f"wild_reading at crib x = {x:g} m [N]" for x in (-0.6, 0.0, 0.6, 1.2)]  # fmt: skip
    sheets = pd.read_excel(out / "run.xlsx", sheet_name=None)
    assert set(sheets) == {"series", "metrics", "parameters", "points", "wild"}
    assert sheets["series"].shape == (len(csv), len(csv.columns) + 1)
    metrics = dict(zip(sheets["metrics"]["metric"], sheets["metrics"]["value"], strict=True))
    assert metrics["contact_force_max_N"] == pytest.approx(doc["contact_force_max_N"])
    params = dict(zip(sheets["parameters"]["parameter"], sheets["parameters"]["value"], strict=True))
    assert params["contact.law"] == "hertz" and params["wagon.carbody_mass"] == doc["parameters"]["wagon"][
        "carbody_mass"]  # fmt: skip
    assert str(out / "run.xlsx") in doc["files"]


def test_a_spreadsheet_that_cannot_be_written_is_refused_before_the_run(tmp_path, capsys, monkeypatch):
    out = tmp_path / "o"
    assert main(["run", "--speed", "40", "--revolutions", "120", "--out", str(out), "--xlsx"]) == 2
    assert "more than a spreadsheet's 1,048,575 rows" in capsys.readouterr().err
    monkeypatch.setitem(__import__("sys").modules, "openpyxl", None)  # as if not installed
    assert main(["run", "--out", str(out), "--xlsx"]) == 2
    assert "pip install 'wheelflat[xlsx]'" in capsys.readouterr().err
    assert not out.exists()


def test_a_study_of_flat_cases_holds_each_flat_as_a_single_run_makes_it(tmp_path, capsys):
    import xarray as xr

    path = tmp_path / "flats.nc"
    cases = ["cosine:depth=0.2,length=60", "new:length=60", "rounded:new_length=60,length=100"]
    args = ["sweep", "--out", str(path), "--speed", "40,80", "--workers", "1"]
    assert main([*args, *(a for c in cases for a in ("--flats", c))]) == 0
    capsys.readouterr()
    with xr.open_dataset(path) as ds:
        assert ds["flat"].values.tolist() == ["cosine:depth=0.2,length=60", "new:length=60",
                                              "rounded:length=100,new_length=60"]  # fmt: skip
        assert ds["flat_case_shape"].values.tolist() == ["cosine", "new", "rounded"]
        # the worn flat keeps the new one's depth, its chord's sagitta on the 0.5 m wheel: R - sqrt(R^2 - l^2)
        sagitta = (0.5 - (0.5**2 - 0.03**2) ** 0.5) * 1e3
        assert ds["flat_case_depth"].values == pytest.approx([0.2, sagitta, sagitta], rel=1e-12)
        forces = ds["contact_force_max"].squeeze(drop=True)
        # each case is the run of that flat (run's own options, another path to the same flat)
        single = {"new:length=60": ["--flat-shape", "new", "--flat-length", "60"],
                  "rounded:length=100,new_length=60": ["--flat-shape", "rounded", "--flat-length", "100",
                                                       "--flat-new-length", "60"]}  # fmt: skip
        for name, options in single.items():
            doc = run_json(capsys, "--speed", "80", *options, "--metrics-only")
            assert float(forces.sel(flat=name, speed=80.0)) == doc["contact_force_max_N"]
    # the same cases as [[sweep.flats]] tables, sizes with their units
    spec = tmp_path / "f.toml"
    spec.write_text('[sweep]\nspeed = [40, 80]\n[[sweep.flats]]\nshape = "new"\nlength = "6 cm"\n')
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "t.nc"), "--workers", "1"]) == 0
    with xr.open_dataset(tmp_path / "t.nc") as t, xr.open_dataset(path) as ds:
        assert t["flat"].values.tolist() == ["new:length=60"]
        assert np.array_equal(t["contact_force_max"].squeeze(drop=True).values,
                              ds["contact_force_max"].squeeze(drop=True).sel(flat="new:length=60").values)  # fmt: skip


@pytest.mark.parametrize(
    "case, needle",
    [
        ("new:length=60,length=70", "length is given twice"),
        ("new:depth=1,length=60", "a new flat takes length, input, not 'depth'"),
        ("rounded:length=100", "needs depth or new_length"),
        ("cosine:depth=0.2,,length=60", "'' is not KEY=VALUE"),
        ("oval:length=3", "the shape 'oval' is not one of cosine, new, rounded"),
        ("new:length=-4", "a size is a number above 0"),
        ("cosine:length=60", "a cosine flat needs depth"),
        ("new:length=60,input=centre", "input = 'centre' is not one of raw, trajectory"),
        ("new:length=1_20", "write the number without '_'"),
    ],
)
def test_a_bad_flat_case_is_refused_in_one_line(tmp_path, capsys, case, needle):
    assert main(["sweep", "--out", str(tmp_path / "x.nc"), "--flats", case]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_flat_cases_do_not_go_with_the_flat_axes(tmp_path, capsys):
    assert main(["sweep", "--out", str(tmp_path / "x.nc"), "--flats", "new:length=60", "--flat-length", "50"]) == 2
    assert "does not go with --flat-length" in capsys.readouterr().err


def test_several_studies_are_drawn_together_a_curve_each(tmp_path, capsys):
    from wheelflat.study.plots import combine_studies, study_figures
    from wheelflat.study.sweep import open_study

    a, b = tmp_path / "new60.nc", tmp_path / "rounded.nc"
    base = ["sweep", "--speed", "40,80", "--workers", "1", "--out"]
    assert main([*base, str(a), "--flat-shape", "new", "--flat-length", "60"]) == 0
    assert main([*base, str(b), "--flat-shape", "rounded", "--flat-depth", "0.9", "--flat-length", "100"]) == 0
    assert main(["plot", str(a), str(b), "--metric", "contact_force_max"]) == 0
    assert (tmp_path / "new60_rounded_contact_force_max_vs_speed.png").exists()
    capsys.readouterr()
    ds = combine_studies([open_study(a), open_study(b)], ["new60", "rounded"])
    ax = dict(study_figures(ds, metrics=["contact_force_max"]))["contact_force_max_vs_speed"].axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert len(ax.get_lines()) == 2 and len(labels) == 2  # one curve per study: no blank combinations
    assert "flat_depth" not in labels[0] and "flat_shape = new" in labels[0]  # a new flat's depth is its chord's
    with open_study(a) as one:
        mine = ds["contact_force_max"].sel(study="new60")
        for dim in ("flat_depth", "flat_length", "flat_shape"):
            mine = mine.dropna(dim, how="all")
        assert np.array_equal(mine.squeeze(drop=True).values, one["contact_force_max"].squeeze(drop=True).values)
    c = tmp_path / "cases.nc"
    assert main([*base, str(c), "--flats", "new:length=60"]) == 0
    capsys.readouterr()
    assert main(["plot", str(a), str(c)]) == 2
    assert "cannot be drawn together: their axes differ" in capsys.readouterr().err


def test_a_study_runs_research_cases_on_request_and_records_them(tmp_path, capsys):
    import xarray as xr

    path = tmp_path / "heavy.nc"
    args = ["sweep", "--out", str(path), "--set", "wagon.Mc=40000,60000", "--speed", "60", "--revolutions", "0.6",
            "--workers", "1"]  # fmt: skip
    assert main(args) == 2
    assert "wagon.carbody_mass = 60000 kg is outside the plausible range" in capsys.readouterr().err
    assert not path.exists()
    assert main([*args, "--allow-implausible"]) == 0
    assert capsys.readouterr().err.count("warning: wagon.carbody_mass = 60000 kg") == 1
    with xr.open_dataset(path) as ds:
        assert json.loads(ds.attrs["implausible_json"]) == ["wagon.carbody_mass = 60000 kg"]
        assert np.isfinite(ds["contact_force_max"]).all()


def test_slow_work_of_one_kind_said_once_is_not_said_again():
    # a bogie wagon's sixteen kernels: the first slow one is said ("a few seconds each"), the rest are not
    from wheelflat._util.notice import notice_if_slow

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        for _ in range(3):
            with notice_if_slow("a kind of slow thing, a few seconds each", after=0.05, once=True):
                time.sleep(0.5)
        with notice_if_slow("another slow thing", after=0.05, once=True):
            time.sleep(0.5)
    assert err.getvalue() == "wheelflat: a kind of slow thing, a few seconds each\nwheelflat: another slow thing\n"

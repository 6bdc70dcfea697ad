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

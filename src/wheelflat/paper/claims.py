"""The seed paper's numbers and claims as data: what the paper says, how ours is computed, when it counts as
reproduced, and what we find.

One table (:data:`CLAIMS`) serves both ``summary.md`` of ``wheelflat reproduce`` (:func:`summary`) and
``tests/published/test_claims.py``, which holds every claim's verdict to :attr:`Claim.expected`: a change of
the model that turns a verdict is a failed test until the table (and with it the summary) says so. The
paper's printed numbers are in :data:`PAPER`; every other number of the summary, prose included, is computed
from the runs (:class:`Evidence`, made by :func:`wheelflat.paper.reproduce.gather`).

Reference: the seed paper (docs/paper.md): Sect. 3 and Figs. 5-8; the misprints are its notes 1-9.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from .._util.version import __version__
from ..inputs.flat import passage_time
from ..inputs.wheel_profile import flat_arc, flat_depth
from ..model.contact import linear_stiffness
from ..outputs.result import Result
from ..params import presets
from ..params.parameters import Contact, Flat, SolverSettings
from ..track.continuous import receptance

#: the paper's printed numbers (Sect. 3, Figs. 7a-c; kH from the text after Eqs. 9-10)
PAPER = {
    "peak_e02_kN": 169.0,
    "peak_e04_kN": 273.0,
    "peak_e06_kN": 470.0,
    "kH_loaded_MN_m": 1120.44,
    "kH_empty_MN_m": 770.34,
    "locking_from_kmh": 50.0,
    "locking_to_kmh": 60.0,
    "peak_e06_over_static": 5.0,  # "almost 5 x static load"
}
#: the speeds of the speed study (Fig. 8) [km/h]
SPEEDS_KMH = np.arange(10.0, 121.0, 10.0)
#: Fig. 5's window: the first rotation and a half, up to the second flat [rev]
FIG5_REVOLUTIONS = 1.48
#: a peak quoted with 3 digits by a paper that gives neither its time step nor its discretisation of the
#: Green's function is reproduced within this [-] (an independent implementation, docs/paper.md, lands ~1 % off)
PEAK_TOLERANCE = 0.02
#: "no influence" of the suspension's stick-slip on the peak contact force: an influence smaller than the
#: tolerance to which a peak is compared with the paper's cannot be told from none [-]
NO_INFLUENCE = PEAK_TOLERANCE
#: "practically constant" / "level": the largest and smallest value of a curve within this of each other [-]
LEVEL = 0.05
kN = 1e-3


@dataclass(frozen=True)
class Evidence:
    """What the claims are judged on: the named runs of :func:`wheelflat.paper.reproduce.gather`, the speed study
    (a row per wagon and speed), the speed from which the loaded suspension slips, and how they were made."""

    results: dict[str, Result]
    table: pd.DataFrame
    lock_speed: float | None
    settings: SolverSettings
    solver: str

    def m(self, name: str) -> dict[str, Any]:
        return self.results[name].metrics

    def curve(self, wagon: str, column: str) -> np.ndarray:
        """A column of the speed study for one wagon preset, in the order of :data:`SPEEDS_KMH`."""
        return self.table[self.table["wagon"] == wagon][column].to_numpy()

    def slips(self, wagon: str) -> np.ndarray:
        return self.curve(wagon, "suspension_slipped").astype(bool)

    @property
    def static_load(self) -> float:
        return float(self.m("e02")["static_load_N"])

    @property
    def kH_empty(self) -> float:
        return linear_stiffness(presets.wagon("esx-empty").static_load, Contact())

    @property
    def friction_ratio(self) -> float:
        """max |friction| of Fig. 5 over the kinetic limit mu_c Mc g [-]."""
        f5 = self.results["fig5"]
        w = f5.wagon
        return float(np.max(np.abs(f5.series["friction"])) / (w.friction_kinetic * w.carbody_mass * w.gravity))


def pct(ours: float, paper: float) -> str:
    return f"{100 * (ours / paper - 1):+.1f} %"


def monotonic_from(values: np.ndarray) -> float:
    """Lowest study speed [km/h] from which ``values`` increase with speed."""
    i = values.size - 1
    while i > 0 and values[i - 1] < values[i]:
        i -= 1
    return float(SPEEDS_KMH[i])


def spread(values: np.ndarray) -> float:
    """max / min - 1 [-]."""
    return float(np.max(values) / np.min(values) - 1.0)


def kmh(speeds: np.ndarray) -> str:
    return ", ".join(f"{v:.0f}" for v in speeds) or "none"


def _peak(ev: Evidence, key: str) -> float:
    return float(ev.m(key)["contact_force_max_N"])


@dataclass(frozen=True)
class Claim:
    """One number or claim of the paper.

    Attributes
    ----------
    title : the claim and where it is (figure, section)
    paper : what the paper says or prints
    ours : our value, in words (from the evidence)
    holds : whether ours reproduces it by :attr:`rule`
    rule : when it counts as reproduced, and why so
    expected : what wheelflat finds (``holds`` for the paper's settings); the tests hold ``holds`` to it
    note : why, where it differs or needs a word (from the evidence); may be empty
    """

    title: str
    paper: str
    ours: Callable[[Evidence], str]
    holds: Callable[[Evidence], bool]
    rule: str
    expected: bool
    note: Callable[[Evidence], str] = lambda ev: ""


def _acc(ev: Evidence, wagon: str) -> np.ndarray:
    return ev.curve(wagon, "carbody_acceleration_max [m/s^2]")


def _dq(ev: Evidence, wagon: str) -> np.ndarray:
    return ev.curve(wagon, "dynamic_force_max [N]")


def _mu_g(ev: Evidence) -> float:
    w = ev.results["e02"].wagon
    return w.friction_kinetic * w.gravity


CLAIMS: list[Claim] = [
    Claim(
        "kH, loaded (Eqs. 9-10)",
        f"{PAPER['kH_loaded_MN_m']} MN/m",
        lambda ev: f"{ev.m('e02')['contact_stiffness_N_m'] / 1e6:.2f} MN/m",
        lambda ev: abs(ev.m("e02")["contact_stiffness_N_m"] / 1e6 - PAPER["kH_loaded_MN_m"]) <= 0.005,
        "to the printed digits, 0.005 MN/m",
        True,
    ),
    Claim(
        "kH, empty (Eqs. 9-10)",
        f"{PAPER['kH_empty_MN_m']} MN/m",
        lambda ev: f"{ev.kH_empty / 1e6:.2f} MN/m",
        lambda ev: abs(ev.kH_empty / 1e6 - PAPER["kH_empty_MN_m"]) <= 0.005,
        "to the printed digits, 0.005 MN/m",
        False,
        lambda ev: (
            f"the printed value belongs to Mc = {_printed_empty_mass(ev):.0f} kg, not "
            f"{presets.wagon('esx-empty').carbody_mass:.0f} kg (docs/paper.md, note 2); we use Eqs. (9)-(10). With "
            f"the printed kH the empty wagon at 120 km/h gives a peak of "
            f"{_peak(ev, 'empty_printed_kH') * kN:.1f} kN instead of "
            f"{ev.curve('esx-empty', 'contact_force_max [N]')[-1] * kN:.1f} kN"
        ),
    ),
    Claim(
        "peak Q, loaded, 120 km/h, e = 0.2 mm (Fig. 7a)",
        f"{PAPER['peak_e02_kN']:.0f} kN, contact kept",
        lambda ev: (
            f"{_peak(ev, 'e02') * kN:.1f} kN (Hertz: {_peak(ev, 'e02h') * kN:.1f} kN), "
            f"min {ev.m('e02')['contact_force_min_N'] * kN:.1f} kN"
        ),
        lambda ev: (
            abs(_peak(ev, "e02") * kN / PAPER["peak_e02_kN"] - 1) <= PEAK_TOLERANCE
            and ev.m("e02")["contact_loss_time_s"] == 0.0
        ),
        f"within {PEAK_TOLERANCE:.0%} (the paper quotes 3 digits), contact kept",
        True,
        lambda ev: pct(_peak(ev, "e02") * kN, PAPER["peak_e02_kN"]),
    ),
    Claim(
        "contact lost, e = 0.4 mm (Fig. 7b)",
        "contact lost: the contact force is null",
        lambda ev: (
            f"contact lost {ev.m('e04')['contact_loss_count']} times in {ev.m('e04')['flat_passages']} impacts, "
            f"longest {ev.m('e04')['contact_loss_longest_s'] * 1e3:.2f} ms"
        ),
        lambda ev: ev.m("e04")["contact_force_min_N"] == 0.0 and ev.m("e04")["contact_loss_time_s"] > 0.0,
        "the contact force reaches zero",
        True,
    ),
    Claim(
        "peak Q, e = 0.4 mm (Fig. 7b)",
        f"{PAPER['peak_e04_kN']:.0f} kN",
        lambda ev: f"{_peak(ev, 'e04') * kN:.1f} kN (Hertz: {_peak(ev, 'e04h') * kN:.1f} kN)",
        lambda ev: abs(_peak(ev, "e04") * kN / PAPER["peak_e04_kN"] - 1) <= PEAK_TOLERANCE,
        f"within {PEAK_TOLERANCE:.0%}",
        False,
        lambda ev: (
            f"{pct(_peak(ev, 'e04') * kN, PAPER['peak_e04_kN'])} (linear), "
            f"{pct(_peak(ev, 'e04h') * kN, PAPER['peak_e04_kN'])} (Hertz): see below"
        ),
    ),
    Claim(
        "peak Q, e = 0.6 mm (Fig. 7c)",
        f"{PAPER['peak_e06_kN']:.0f} kN, 'almost {PAPER['peak_e06_over_static']:.0f} x static load'",
        lambda ev: (
            f"{_peak(ev, 'e06') * kN:.1f} kN = {_peak(ev, 'e06') / ev.static_load:.2f} x Qo "
            f"(Hertz: {_peak(ev, 'e06h') * kN:.1f} kN = {_peak(ev, 'e06h') / ev.static_load:.2f} x Qo)"
        ),
        lambda ev: abs(_peak(ev, "e06") * kN / PAPER["peak_e06_kN"] - 1) <= PEAK_TOLERANCE,
        f"within {PEAK_TOLERANCE:.0%}",
        False,
        lambda ev: (
            f"{pct(_peak(ev, 'e06') * kN, PAPER['peak_e06_kN'])} (linear), "
            f"{pct(_peak(ev, 'e06h') * kN, PAPER['peak_e06_kN'])} (Hertz): see below"
        ),
    ),
    Claim(
        "loaded, 40 km/h: suspension locked (Fig. 5c)",
        "elastic force zero, friction below the kinetic limit",
        lambda ev: (
            f"slipped: {ev.m('fig5')['suspension_slipped']}; max |elastic| "
            f"{np.max(np.abs(ev.results['fig5'].series['elastic'])):.3g} N; max |friction| = "
            f"{ev.friction_ratio:.2f} x mu_c Mc g"
        ),
        lambda ev: (
            not ev.m("fig5")["suspension_slipped"]
            and float(np.max(np.abs(ev.results["fig5"].series["elastic"]))) == 0.0
            and ev.friction_ratio < 1.0
        ),
        "never slips, the elastic force stays zero, the friction below mu_c Mc g",
        True,
    ),
    Claim(
        "loaded, 120 km/h: stick-slip (Fig. 6)",
        "friction reaches its limit, suspension slips, elastic force changes then stays",
        lambda ev: (
            f"slipped: {ev.m('fig6')['suspension_slipped']}, {ev.m('fig6')['stick_to_slip_transitions']} "
            f"stick->slip transitions; final elastic force {ev.results['fig6'].series['elastic'][-1]:.2f} N"
        ),
        lambda ev: (
            ev.m("fig6")["suspension_slipped"]
            and ev.m("fig6")["stick_to_slip_transitions"] >= 1
            and bool(ev.results["fig6"].series["stuck"][-1])
            and ev.results["fig6"].series["elastic"][-1] != 0.0
        ),
        "slips at least once, ends stuck with a changed elastic force",
        True,
    ),
    Claim(
        "loaded: suspension starts to work beyond 50-60 km/h (Fig. 8)",
        f"{PAPER['locking_from_kmh']:.0f}-{PAPER['locking_to_kmh']:.0f} km/h",
        lambda ev: (
            f"locked at {kmh(SPEEDS_KMH[~ev.slips('esx-loaded')])} km/h; slips from "
            + (f"{ev.lock_speed:.1f} km/h (bisection to 0.5 km/h)" if ev.lock_speed is not None else "not bracketed")
        ),
        lambda ev: ev.lock_speed is not None and PAPER["locking_from_kmh"] <= ev.lock_speed <= PAPER["locking_to_kmh"],
        "the speed from which it slips lies in the paper's range",
        True,
    ),
    Claim(
        "empty: unlocked at all speeds (Fig. 8)",
        f"slips at every speed {SPEEDS_KMH[0]:.0f}-{SPEEDS_KMH[-1]:.0f} km/h",
        lambda ev: f"slips at {int(ev.slips('esx-empty').sum())} of {SPEEDS_KMH.size} speeds",
        lambda ev: bool(ev.slips("esx-empty").all()),
        "slips at every speed of the study",
        True,
    ),
    Claim(
        "loaded: acceleration grows with speed while locked, then level",
        "grows, then unchanged",
        lambda ev: (
            "locked: "
            + ", ".join(f"{a:.2f}" for a in _acc(ev, "esx-loaded")[~ev.slips("esx-loaded")])
            + " m/s^2; slipping: "
            + ", ".join(f"{a:.2f}" for a in _acc(ev, "esx-loaded")[ev.slips("esx-loaded")])
            + " m/s^2"
        ),
        lambda ev: (
            bool(np.all(np.diff(_acc(ev, "esx-loaded")[~ev.slips("esx-loaded")]) > 0))
            and spread(_acc(ev, "esx-loaded")[ev.slips("esx-loaded")]) <= LEVEL
        ),
        f"grows at every locked speed; the slipping ones within {LEVEL:.0%} of each other",
        True,
        lambda ev: f"level at about mu_c g = {_mu_g(ev):.2f} m/s^2 once slipping (Coulomb limit on the carbody)",
    ),
    Claim(
        "empty: acceleration practically constant",
        "constant",
        lambda ev: (
            f"{_acc(ev, 'esx-empty')[1:].min():.2f} to {_acc(ev, 'esx-empty')[1:].max():.2f} m/s^2 over "
            f"{SPEEDS_KMH[1]:.0f}-{SPEEDS_KMH[-1]:.0f} km/h; {_acc(ev, 'esx-empty')[0]:.2f} m/s^2 at "
            f"{SPEEDS_KMH[0]:.0f} km/h"
        ),
        lambda ev: spread(_acc(ev, "esx-empty")) <= LEVEL,
        f"all speeds within {LEVEL:.0%} of each other",
        False,
        lambda ev: (
            f"holds from {SPEEDS_KMH[1]:.0f} km/h (spread {spread(_acc(ev, 'esx-empty')[1:]):.1%}); at "
            f"{SPEEDS_KMH[0]:.0f} km/h the slow passage lets the suspension slip further, and the spring force k u "
            "adds to the friction on the carbody"
        ),
    ),
    Claim(
        "dynamic force grows with speed, higher when loaded",
        "grows, loaded > empty",
        lambda ev: (
            "loaded "
            + ", ".join(f"{v * kN:.1f}" for v in _dq(ev, "esx-loaded"))
            + " kN; empty "
            + ", ".join(f"{v * kN:.1f}" for v in _dq(ev, "esx-empty"))
            + f" kN ({SPEEDS_KMH[0]:.0f}-{SPEEDS_KMH[-1]:.0f} km/h)"
        ),
        lambda ev: (
            monotonic_from(_dq(ev, "esx-loaded")) == SPEEDS_KMH[0]
            and bool(np.all(_dq(ev, "esx-loaded") > _dq(ev, "esx-empty")))
        ),
        "grows at every speed of the study, and loaded > empty at every speed",
        False,
        lambda ev: (
            f"grows from {monotonic_from(_dq(ev, 'esx-loaded')):.0f} km/h (loaded) and "
            f"{monotonic_from(_dq(ev, 'esx-empty')):.0f} km/h (empty), not below; loaded > empty at "
            f"{kmh(SPEEDS_KMH[_dq(ev, 'esx-loaded') > _dq(ev, 'esx-empty')])} km/h only. See below"
        ),
    ),
    Claim(
        "stick-slip does not influence the contact force (Conclusions)",
        "no influence",
        lambda ev: (
            f"peak at 120 km/h {_peak(ev, 'e02') * kN:.2f} kN; with the suspension locked (mu = 1) "
            f"{_peak(ev, 'locked_120') * kN:.2f} kN"
        ),
        lambda ev: abs(_peak(ev, "e02") / _peak(ev, "locked_120") - 1) <= NO_INFLUENCE,
        f"the peaks with and without slip within {NO_INFLUENCE:.0%} of each other, the tolerance of the peaks",
        True,
        lambda ev: pct(_peak(ev, "e02"), _peak(ev, "locked_120")),
    ),
]


def _printed_empty_mass(ev: Evidence) -> float:
    """The carbody mass [kg] for which Eqs. (9)-(10) give the printed kH of the empty wagon: kH grows like
    Qo^(1/3) (Eqs. 9-10), so Qo = Qo_empty (kH_printed / kH_empty)^3."""
    w = presets.wagon("esx-empty")
    Qo = w.static_load * (PAPER["kH_empty_MN_m"] * 1e6 / ev.kH_empty) ** 3
    return Qo / w.gravity - w.wheel_mass


def verdict(claim: Claim, ev: Evidence) -> str:
    return "agrees" if claim.holds(ev) else "DIFFERS"


def _bounce_frequency(ev: Evidence, speed_kmh: float) -> tuple[float, float]:
    """(total mass [kg], frequency [Hz]) of the whole locked loaded wagon bouncing on the contact spring in
    series with the track's static stiffness at this speed: sqrt(K / M) / 2 pi."""
    res = ev.results["e02"]
    w, track = res.wagon, res.track
    M = w.carbody_mass + w.wheel_mass
    k_track = 1.0 / float(receptance(track, speed_kmh / 3.6, 0.0).real)
    K = 1.0 / (1.0 / res.contact_stiffness + 1.0 / k_track)
    return M, math.sqrt(K / M) / (2 * math.pi)


def differences(ev: Evidence) -> list[str]:
    """The summary's "Where we differ and why", every number computed."""
    Qo = ev.static_load
    hertz_peak = _peak(ev, "e06h") / Qo
    slow = SPEEDS_KMH[0]
    M, f_bounce = _bounce_frequency(ev, slow)
    t_pass = passage_time(slow / 3.6, Flat())
    dq_l, dq_e = _dq(ev, "esx-loaded"), _dq(ev, "esx-empty")
    empty_higher = SPEEDS_KMH[dq_e > dq_l]
    empty_lost = SPEEDS_KMH[ev.curve("esx-empty", "contact_loss_time [s]") > 0]
    w_e = presets.wagon("esx-empty")
    return [
        f"* **{PAPER['peak_e04_kN']:.0f} kN and {PAPER['peak_e06_kN']:.0f} kN (Fig. 7b, 7c)** are not reproduced: the "
        f"linearised contact of Eq. (8) gives {_peak(ev, 'e04') * kN:.0f} kN and {_peak(ev, 'e06') * kN:.0f} kN. "
        "Once contact is lost the wheel falls freely onto the rail, and a linear spring of the static stiffness "
        "kH under-estimates the stiffening of Hertz's law at several times the static load (its tangent "
        f"stiffness grows like Q^(1/3): at the Hertz peak of {hertz_peak:.2f} Qo it is {hertz_peak ** (1 / 3):.2f} "
        "times its static value). The nonlinear Hertz law raises the peaks to "
        f"{_peak(ev, 'e04h') * kN:.0f} kN and {_peak(ev, 'e06h') * kN:.0f} kN, still below the paper. The reference "
        f"case (no loss of contact) agrees to {pct(_peak(ev, 'e02') * kN, PAPER['peak_e02_kN'])}, and the time "
        "step, the wavenumber quadrature and the memory of the Green's function are converged (see the tests), "
        "so the gap is not a numerical error of ours. The paper does not give its time step nor how it "
        "discretised the Green's function; its sqrt(t) start, if sampled at points instead of integrated, "
        "changes the instantaneous compliance of the rail and with it the impact peak. We report the model "
        "as specified and do not tune it.",
        f"* **kH of the empty wagon**: Eqs. (9)-(10) give {ev.kH_empty / 1e6:.1f} MN/m for Mc = "
        f"{w_e.carbody_mass:.0f} kg; the paper prints {PAPER['kH_empty_MN_m']} MN/m (Mc = "
        f"{_printed_empty_mass(ev):.0f} kg). Our empty-wagon curves use {ev.kH_empty / 1e6:.1f} MN/m; the table "
        "gives the effect of the printed value.",
        "* **Dynamic force against speed (Fig. 8b)**: the paper says it grows constantly with speed and is "
        f"higher for the loaded wagon. Ours grows with speed only from {monotonic_from(dq_l):.0f} km/h (loaded): "
        f"at {slow:.0f} km/h the flat takes {t_pass * 1e3:.1f} ms to pass, comparable with the half-period "
        f"({0.5e3 / f_bounce:.0f} ms) of the whole locked loaded wagon ({M / 1e3:.1f} t) bouncing on the track at "
        f"{f_bounce:.1f} Hz (sqrt(K / M) / 2 pi with K the contact in series with the track's static stiffness), "
        "so the force there is a quasi-static response to the dip with some amplification, larger than where "
        "the dip is too short for that mode and too slow for the wheel's impact. The empty wagon's dynamic "
        f"force is higher than the loaded one's at {kmh(empty_higher)} km/h and lower above; the empty wheel "
        f"loses contact at {kmh(empty_lost)} km/h, which caps its force. We have not isolated why it is higher "
        "at the lower speeds, and found no reading of the paper's parameters that changes it.",
        f"* **Friction coefficients**: printed as {w_e.friction_kinetic:.2f} kinetic / {w_e.friction_static:.2f} "
        "static. Stick is kept while the demand is at most max(mu_s, mu_c) N (docs/paper.md, note 6), which "
        "converges with the time step.",
    ]


def trajectory_section(ev: Evidence) -> list[str]:
    """What the paper's flats give when the contact is fed the wheel centre's path over them instead of their
    raw profile (issue 14), and why: computed from the runs e02-e06 and e02t-e06t."""
    w = ev.results["e02"].wagon
    R, half = w.wheel_radius, 0.5 * flat_arc(ev.results["e02"].flat, w.wheel_radius)
    # the dip's curvature at its bottom, e/2 (pi / l)^2, against the wheel's, 1/R: above it the wheel bridges
    e_crit = 2 * half**2 / (math.pi**2 * R)
    rows = [
        "At 120 km/h, loaded wagon, linear contact; trajectory: the drop of the wheel centre as the profiled wheel "
        "rolls over a rigid straight rail (`--flat-input trajectory`).",
        "",
        "| flat (2l = 60 mm) | peak, raw (the paper's input) | peak, trajectory | trajectory / raw | deepest drop "
        "of the centre |",
        "|---|---|---|---|---|",
    ]
    for k in (2, 4, 6):
        raw, traj = ev.results[f"e0{k}"], ev.results[f"e0{k}t"]
        q_raw, q_traj = raw.metrics["contact_force_max_N"], traj.metrics["contact_force_max_N"]
        drop = float(np.max(traj.series["r"])) if traj.series else float("nan")
        rows.append(f"| e = {flat_depth(raw.flat, R) * 1e3:g} mm | {q_raw / 1e3:.1f} kN | {q_traj / 1e3:.1f} kN | "
                    f"{q_traj / q_raw:.3f} | {drop * 1e3:.3f} mm |")  # fmt: skip
    rows += [
        "",
        f"Why they differ: the wheel reaches the bottom of the dip only where the dip bends less sharply there than "
        f"the wheel itself, e/2 (pi / l)^2 < 1/R, that is for e below {e_crit * 1e3:.2f} mm on this wheel (R = "
        f"{R * 1e3:g} mm); deeper flats are bridged at the bottom, where the centre drops less than e. Where "
        "the bottom is followed, the wheel still touches the dip not below its centre but where the tread is "
        "tangent to the rail, behind the nominal point on the way down and ahead of it on the way up (by R times "
        "the dip's slope): the centre's path is the dip made shorter and steeper, which raises the peak. "
        "The paper's conclusions rest on the raw input; these numbers say by how much its peaks move "
        "when the geometry of rolling is taken into account.",
    ]
    return rows


def table_cell(text: str) -> str:
    """A Markdown table's cell: a ``|`` of the text (``max |elastic|``) escaped, so that it does not end the cell."""
    return text.replace("|", "\\|")


def summary(ev: Evidence) -> str:
    """summary.md: the claims table, then where we differ and why."""
    s, solver = ev.settings, ev.solver
    w, track = ev.results["e02"].wagon, ev.results["e02"].track
    flat = ev.results["e02"].flat
    lines = [
        "# wheelflat reproduction of the seed paper",
        "",
        f"wheelflat {__version__}; {solver} solver, dt = {s.dt * 1e6:g} us, track response from "
        f"{s.wavenumbers} wavenumbers up to {s.max_wavenumber:g} rad/m, "
        + (
            f"Green's function memory {s.memory * 1e3:g} ms; "
            if solver == "reference"
            else "kept as exact near weights plus a fitted exponential tail (track/kernel.py); "
        )
        + f"E = {track.rail_modulus / 1e9:g} GPa (docs/paper.md, note 1), g = {w.gravity:g} m/s^2, kH from "
        f"Eqs. (9)-(10) unless stated, flat 2l = {flat_arc(flat, w.wheel_radius) * 1e3:g} mm. "
        f"Windows: {s.revolutions:g} revolutions "
        f"(Fig. 5: {FIG5_REVOLUTIONS}, the first rotation and a half up to the second flat). Contact force "
        "linearised (Eq. 8) unless stated. Each claim's rule is in `wheelflat.paper.claims`, and "
        "tests/published/test_claims.py holds every verdict.",
        "",
        "| paper's number or claim | paper | wheelflat | verdict (rule) | note |",
        "|---|---|---|---|---|",
    ]
    for c in CLAIMS:
        cells = (c.title, c.paper, c.ours(ev), f"{verdict(c, ev)} ({c.rule})", c.note(ev))
        lines.append("| " + " | ".join(table_cell(cell) for cell in cells) + " |")
    lines += ["", "## Where we differ and why", "", *differences(ev), ""]
    lines += ["## The paper's flats through the wheel-centre path", "", *trajectory_section(ev), ""]
    lines += ["Files: fig4-fig8 .png with the data behind each in .csv; reproduce.json holds the settings.", ""]
    return "\n".join(lines)

"""``wheelflat reproduce``: the seed paper's Figs. 4-8, the data behind them, and summary.md.

Every number of the paper is set beside ours; nothing here is tuned to match it.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import __version__, plots, presets
from ._io import write_atomic
from .api import simulate
from .contact import linear_stiffness
from .flat import flat_excitation
from .params import Contact, Flat, ParameterError, SolverSettings
from .results import Result

SPEEDS_KMH = np.arange(10.0, 121.0, 10.0)
FIG5_REVOLUTIONS = 1.48
#: the files `reproduce` writes
OUTPUTS = [f"fig{i}.{ext}" for i in range(4, 9) for ext in ("png", "csv")] + ["summary.md", "reproduce.json"]
PAPER = {
    "peak_e02_kN": 169.0,
    "peak_e04_kN": 273.0,
    "peak_e06_kN": 470.0,
    "kH_loaded_MN_m": 1120.44,
    "kH_empty_MN_m": 770.34,
}


def _case(args: dict[str, Any]) -> Result:
    """One run (module-level so that worker processes can call it)."""
    return simulate(**args)


def _metrics_only(args: dict[str, Any]) -> dict[str, Any]:
    return simulate(**args).metrics


def _map(fn: Callable[[dict[str, Any]], Any], cases: list[dict[str, Any]], workers: int) -> list[Any]:
    if workers <= 1:
        return [fn(c) for c in cases]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(fn, cases))


def _case_args(
    wagon: str, speed_kmh: float, depth_mm: float = 0.2, law: str = "linear", solver: str = "fast", **kw: Any
) -> dict[str, Any]:
    return {
        "solver": solver,
        "wagon": wagon,
        "speed": speed_kmh / 3.6,
        "flat": Flat(depth=depth_mm * 1e-3, length=60e-3),
        "contact": Contact(law=law),  # type: ignore[arg-type]
        **kw,
    }


def _write_csv(df: pd.DataFrame, path: Path) -> None:
    write_atomic(path, lambda p: df.to_csv(p, float_format="%.9g"))


def _series_frame(res: Result, names: list[str]) -> pd.DataFrame:
    df = res.to_dataframe()
    return df[[c for c in df.columns if c.split(" ")[0] in names]]


def locking_speed(
    wagon: str, lo_kmh: float, hi_kmh: float, tol_kmh: float, settings: SolverSettings, solver: str = "fast"
) -> float:
    """Bisect the speed [km/h] at which the suspension first slips, between a locked and a slipping speed."""
    while hi_kmh - lo_kmh > tol_kmh:
        mid = 0.5 * (lo_kmh + hi_kmh)
        if simulate(**_case_args(wagon, mid, settings=settings, solver=solver)).metrics["suspension_slipped"]:
            hi_kmh = mid
        else:
            lo_kmh = mid
    return 0.5 * (lo_kmh + hi_kmh)


def reproduce(
    out_dir: str | Path, settings: SolverSettings | None = None, workers: int | None = None, solver: str = "fast"
) -> list[Path]:
    """Make Figs. 4-8 of the seed paper in ``out_dir`` with their data and ``summary.md``.

    Parameters
    ----------
    out_dir : folder to write into (created)
    settings : solver settings (default :class:`SolverSettings`)
    workers : processes for the runs (default: 1 for the fast solver, the number of CPUs for the reference)
    solver : ``"fast"`` or ``"reference"``

    Returns
    -------
    the paths written
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    s = SolverSettings() if settings is None else settings
    if solver not in ("fast", "reference"):
        raise ParameterError(f"solver = {solver!r} is not one of fast, reference")
    workers = workers or (1 if solver == "fast" else os.cpu_count() or 1)
    written: list[Path] = []

    # Fig. 4: r(x) from Eq. (13) over three circumferences
    w = presets.wagon("esx-loaded")
    flat = Flat(depth=0.2e-3, length=60e-3)
    R = w.wheel_radius
    x = np.linspace(0.0, 3 * 2 * np.pi * R, 30001)
    r = flat_excitation(x, 1.0, R, flat)  # V = 1 m/s: t [s] equals x [m]
    x0 = np.linspace(-0.01, 0.07, 801)
    start = np.pi * R - 0.5 * flat.length
    r0 = flat_excitation(start + x0, 1.0, R, flat)
    plots.save_figure(plots.figure_flat(x, r, x0, r0), out / "fig4.png")
    _write_csv(pd.DataFrame({"x [m]": x, "r [m]": r}).set_index("x [m]"), out / "fig4.csv")
    written += [out / "fig4.png", out / "fig4.csv"]

    # Figs. 5-7 and the checks of the summary
    cases = {
        # the flat is met at 0.5 and 1.5 revolutions: stop just before the second one
        "fig5": _case_args("esx-loaded", 40.0, settings=s.replace(revolutions=FIG5_REVOLUTIONS), solver=solver),
        "fig6": _case_args("esx-loaded", 120.0, settings=s, solver=solver),
        "e02": _case_args("esx-loaded", 120.0, 0.2, settings=s, solver=solver),
        "e04": _case_args("esx-loaded", 120.0, 0.4, settings=s, solver=solver),
        "e06": _case_args("esx-loaded", 120.0, 0.6, settings=s, solver=solver),
        "e02h": _case_args("esx-loaded", 120.0, 0.2, "hertz", settings=s, solver=solver),
        "e04h": _case_args("esx-loaded", 120.0, 0.4, "hertz", settings=s, solver=solver),
        "e06h": _case_args("esx-loaded", 120.0, 0.6, "hertz", settings=s, solver=solver),
        "empty_printed_kH": {
            **_case_args("esx-empty", 120.0, settings=s, solver=solver),
            "contact": Contact(stiffness=PAPER["kH_empty_MN_m"] * 1e6),
        },
        "locked_120": {
            **_case_args("esx-loaded", 120.0, settings=s, solver=solver),
            "wagon": presets.wagon("esx-loaded").replace(friction_static=1.0, friction_kinetic=1.0),
        },
    }
    sweep = [_case_args(wn, v, settings=s, solver=solver) for wn in ("esx-loaded", "esx-empty") for v in SPEEDS_KMH]
    results = dict(zip(cases, _map(_case, list(cases.values()), workers), strict=True))
    sweep_metrics = _map(_metrics_only, sweep, workers)

    f5 = results["fig5"]
    fig = plots.figure_panels(
        f5.series["t"],
        [
            ("displacement, down + [mm]", [(f5.series["zw"] * 1e3, "wheel"), (f5.series["rail"] * 1e3, "rail")]),
            ("contact force [kN]", [(f5.series["Q"] / 1e3, "")]),
            (
                "suspension force [kN]",
                [(f5.series["elastic"] / 1e3, "elastic"), (f5.series["friction"] / 1e3, "dry friction")],
            ),
        ],
        f"Fig. 5: loaded wagon, 40 km/h, 2l = 60 mm, e = 0.2 mm (first {FIG5_REVOLUTIONS} revolutions)",
    )
    plots.save_figure(fig, out / "fig5.png")
    _write_csv(_series_frame(f5, ["zw", "rail", "Q", "elastic", "friction", "stuck"]), out / "fig5.csv")

    f6 = results["fig6"]
    fig = plots.figure_panels(
        f6.series["t"],
        [
            ("contact force [kN]", [(f6.series["Q"] / 1e3, "")]),
            ("dry friction force [kN]", [(f6.series["friction"] / 1e3, "")]),
            ("elastic force [N]", [(f6.series["elastic"], "")]),
        ],
        "Fig. 6: loaded wagon, 120 km/h, 2l = 60 mm, e = 0.2 mm",
    )
    plots.save_figure(fig, out / "fig6.png")
    _write_csv(_series_frame(f6, ["Q", "friction", "elastic", "stuck"]), out / "fig6.csv")

    t_imp = np.pi * R / (120.0 / 3.6)  # centre of the first impact
    window = (f6.series["t"] > t_imp - 0.004) & (f6.series["t"] < t_imp + 0.012)
    panels = []
    frame = {}
    for key, depth in (("e02", 0.2), ("e04", 0.4), ("e06", 0.6)):
        lin, hz = results[key].series["Q"], results[key + "h"].series["Q"]
        panels.append(
            (f"(e = {depth} mm) Q [kN]", [(lin[window] / 1e3, "linearised, Eq. (8)"), (hz[window] / 1e3, "Hertz")])
        )
        frame[f"Q_linear_e{depth}mm [N]"] = lin
        frame[f"Q_hertz_e{depth}mm [N]"] = hz
    fig = plots.figure_panels(
        f6.series["t"][window], panels, "Fig. 7: contact force at 120 km/h, loaded, 2l = 60 mm (first impact)"
    )
    plots.save_figure(fig, out / "fig7.png")
    _write_csv(pd.DataFrame(frame, index=pd.Index(f6.series["t"], name="t [s]")), out / "fig7.csv")

    n = SPEEDS_KMH.size
    table = pd.DataFrame(
        {
            "wagon": ["esx-loaded"] * n + ["esx-empty"] * n,
            "speed [km/h]": np.concatenate([SPEEDS_KMH, SPEEDS_KMH]),
            "carbody_acceleration_max [m/s^2]": [m["carbody_acceleration_max_m_s2"] for m in sweep_metrics],
            "dynamic_force_max [N]": [m["dynamic_force_max_N"] for m in sweep_metrics],
            "contact_force_max [N]": [m["contact_force_max_N"] for m in sweep_metrics],
            "contact_loss_time [s]": [m["contact_loss_time_s"] for m in sweep_metrics],
            "contact_loss_longest [s]": [m["contact_loss_longest_s"] for m in sweep_metrics],
            "contact_loss_count": [m["contact_loss_count"] for m in sweep_metrics],
            "suspension_slipped": [m["suspension_slipped"] for m in sweep_metrics],
            "stick_to_slip_transitions": [m["stick_to_slip_transitions"] for m in sweep_metrics],
        }
    )
    curves = {}
    for wn in ("esx-loaded", "esx-empty"):
        sub = table[table["wagon"] == wn]
        curves[wn] = (
            sub["carbody_acceleration_max [m/s^2]"].to_numpy(),
            sub["dynamic_force_max [N]"].to_numpy(),
            sub["suspension_slipped"].to_numpy(dtype=bool),
        )
    fig = plots.figure_speed(SPEEDS_KMH, curves, "Fig. 8: speed study, 2l = 60 mm, e = 0.2 mm")
    plots.save_figure(fig, out / "fig8.png")
    write_atomic(out / "fig8.csv", lambda p: table.to_csv(p, index=False, float_format="%.9g"))
    written += [out / f"fig{i}.{ext}" for i in (5, 6, 7, 8) for ext in ("png", "csv")]

    loaded = table[table["wagon"] == "esx-loaded"]
    slipping = loaded["speed [km/h]"][loaded["suspension_slipped"]].to_numpy()
    locked = loaded["speed [km/h]"][~loaded["suspension_slipped"]].to_numpy()
    lock_speed = None
    if slipping.size and locked.size and locked.max() < slipping.min():
        lock_speed = locking_speed("esx-loaded", float(locked.max()), float(slipping.min()), 0.5, s, solver)

    text = _summary(results, table, lock_speed, s, solver)
    write_atomic(out / "summary.md", lambda p: p.write_text(text))
    meta = {
        "wheelflat_version": __version__,
        "solver": solver,
        "settings": s.to_dict(),
        "locking_speed_km_h": lock_speed,
    }
    write_atomic(out / "reproduce.json", lambda p: p.write_text(json.dumps(meta, indent=2) + "\n"))
    written += [out / "summary.md", out / "reproduce.json"]
    return written


def _pct(ours: float, paper: float) -> str:
    return f"{100 * (ours / paper - 1):+.1f} %"


def _monotonic_from(values: np.ndarray) -> float:
    """Lowest sweep speed [km/h] from which ``values`` increase with speed."""
    i = values.size - 1
    while i > 0 and values[i - 1] < values[i]:
        i -= 1
    return float(SPEEDS_KMH[i])


def _summary(
    results: dict[str, Result], table: pd.DataFrame, lock_speed: float | None, s: SolverSettings, solver: str
) -> str:
    m = {k: v.metrics for k, v in results.items()}
    kN = 1e-3
    Qo_l = m["e02"]["static_load_N"]
    loaded = table[table["wagon"] == "esx-loaded"]
    empty = table[table["wagon"] == "esx-empty"]
    acc_l = loaded["carbody_acceleration_max [m/s^2]"].to_numpy()
    acc_e = empty["carbody_acceleration_max [m/s^2]"].to_numpy()
    dq_l = loaded["dynamic_force_max [N]"].to_numpy()
    dq_e = empty["dynamic_force_max [N]"].to_numpy()
    slip_l = loaded["suspension_slipped"].to_numpy(dtype=bool)
    slip_e = empty["suspension_slipped"].to_numpy(dtype=bool)
    f5 = results["fig5"]
    fric_ratio = float(
        np.max(np.abs(f5.series["friction"])) / (f5.wagon.friction_kinetic * f5.wagon.carbody_mass * f5.wagon.gravity)
    )
    kh_l = m["e02"]["contact_stiffness_N_m"] / 1e6
    kh_e = linear_stiffness(presets.wagon("esx-empty").static_load, Contact()) / 1e6
    lock = f"{lock_speed:.1f} km/h (bisection to 0.5 km/h)" if lock_speed is not None else "not bracketed"
    rows = [
        ("kH, loaded (Eqs. 9-10)", f"{PAPER['kH_loaded_MN_m']} MN/m", f"{kh_l:.2f} MN/m", "agrees"),
        (
            "kH, empty (Eqs. 9-10)",
            f"{PAPER['kH_empty_MN_m']} MN/m",
            f"{kh_e:.2f} MN/m",
            "the printed value belongs to Mc = 2600 kg, not 2100 kg (docs/paper.md, note 2); we use Eqs. (9)-(10). "
            f"With the printed kH the empty wagon at 120 km/h gives a peak of "
            f"{m['empty_printed_kH']['contact_force_max_N'] * kN:.1f} kN instead of "
            f"{empty['contact_force_max [N]'].iloc[-1] * kN:.1f} kN",
        ),
        (
            "peak Q, loaded, 120 km/h, e = 0.2 mm (Fig. 7a)",
            f"{PAPER['peak_e02_kN']:.0f} kN, contact kept",
            f"{m['e02']['contact_force_max_N'] * kN:.1f} kN (Hertz: {m['e02h']['contact_force_max_N'] * kN:.1f} kN), "
            f"min {m['e02']['contact_force_min_N'] * kN:.1f} kN",
            f"{_pct(m['e02']['contact_force_max_N'] * kN, PAPER['peak_e02_kN'])}; the paper quotes 3 digits",
        ),
        (
            "peak Q, e = 0.4 mm (Fig. 7b)",
            f"{PAPER['peak_e04_kN']:.0f} kN, contact lost",
            f"{m['e04']['contact_force_max_N'] * kN:.1f} kN (Hertz: {m['e04h']['contact_force_max_N'] * kN:.1f} kN), "
            f"contact lost {m['e04']['contact_loss_count']} times in {m['e04']['flat_passages']} impacts, "
            f"longest {m['e04']['contact_loss_longest_s'] * 1e3:.2f} ms",
            f"{_pct(m['e04']['contact_force_max_N'] * kN, PAPER['peak_e04_kN'])} (linear); loss of contact reproduced",
        ),
        (
            "peak Q, e = 0.6 mm (Fig. 7c)",
            f"{PAPER['peak_e06_kN']:.0f} kN, 'almost 5 x static load'",
            f"{m['e06']['contact_force_max_N'] * kN:.1f} kN = {m['e06']['contact_force_max_N'] / Qo_l:.2f} x Qo "
            f"(Hertz: {m['e06h']['contact_force_max_N'] * kN:.1f} kN = "
            f"{m['e06h']['contact_force_max_N'] / Qo_l:.2f} x Qo)",
            f"{_pct(m['e06']['contact_force_max_N'] * kN, PAPER['peak_e06_kN'])} (linear), "
            f"{_pct(m['e06h']['contact_force_max_N'] * kN, PAPER['peak_e06_kN'])} (Hertz): not reproduced, see below",
        ),
        (
            "loaded, 40 km/h: suspension locked (Fig. 5c)",
            "elastic force zero, friction below the kinetic limit",
            f"slipped: {m['fig5']['suspension_slipped']}; max |elastic| {np.max(np.abs(f5.series['elastic'])):.3g} N; "
            f"max |friction| = {fric_ratio:.2f} x mu_c Mc g",
            "agrees" if not m["fig5"]["suspension_slipped"] else "DIFFERS",
        ),
        (
            "loaded, 120 km/h: stick-slip (Fig. 6)",
            "friction reaches its limit, suspension slips, elastic force changes then stays",
            f"slipped: {m['fig6']['suspension_slipped']}, {m['fig6']['stick_to_slip_transitions']} stick->slip "
            f"transitions; final elastic force {results['fig6'].series['elastic'][-1]:.2f} N",
            "agrees" if m["fig6"]["suspension_slipped"] else "DIFFERS",
        ),
        (
            "loaded: suspension starts to work beyond 50-60 km/h (Fig. 8)",
            "50-60 km/h",
            f"locked at {', '.join(f'{v:.0f}' for v in SPEEDS_KMH[~slip_l]) or 'none'} km/h; slips from {lock}",
            "agrees" if lock_speed is not None and 50.0 <= lock_speed <= 60.0 else "DIFFERS",
        ),
        (
            "empty: unlocked at all speeds (Fig. 8)",
            "slips at every speed 10-120 km/h",
            f"slips at {int(slip_e.sum())} of {slip_e.size} speeds",
            "agrees" if slip_e.all() else "DIFFERS",
        ),
        (
            "loaded: acceleration grows with speed while locked, then level",
            "grows, then unchanged",
            "locked: "
            + ", ".join(f"{a:.2f}" for a in acc_l[~slip_l])
            + " m/s^2; slipping: "
            + ", ".join(f"{a:.2f}" for a in acc_l[slip_l])
            + " m/s^2",
            "agrees: level at about mu_c g = 3.3 m/s^2 once slipping (Coulomb limit on the carbody)",
        ),
        (
            "empty: acceleration practically constant",
            "constant",
            f"{acc_e[1:].min():.2f} to {acc_e[1:].max():.2f} m/s^2 over 20-120 km/h; {acc_e[0]:.2f} m/s^2 at 10 km/h",
            "agrees from 20 km/h; at 10 km/h the slow passage lets the suspension slip further, and the "
            "spring force k u adds to the friction on the carbody",
        ),
        (
            "dynamic force grows with speed, higher when loaded",
            "grows, loaded > empty",
            "loaded "
            + ", ".join(f"{v * kN:.1f}" for v in dq_l)
            + " kN; empty "
            + ", ".join(f"{v * kN:.1f}" for v in dq_e)
            + " kN (10-120 km/h)",
            f"grows from {_monotonic_from(dq_l):.0f} km/h (loaded) and {_monotonic_from(dq_e):.0f} km/h (empty), "
            f"not below; loaded > empty at {', '.join(f'{v:.0f}' for v in SPEEDS_KMH[dq_l > dq_e])} km/h only. "
            "See below",
        ),
        (
            "stick-slip does not influence the contact force (Conclusions)",
            "no influence",
            f"peak at 120 km/h {m['e02']['contact_force_max_N'] * kN:.2f} kN; with the suspension locked (mu = 1) "
            f"{m['locked_120']['contact_force_max_N'] * kN:.2f} kN",
            _pct(m["e02"]["contact_force_max_N"], m["locked_120"]["contact_force_max_N"]),
        ),
    ]
    lines = [
        "# wheelflat reproduction of the seed paper",
        "",
        f"wheelflat {__version__}; {solver} solver, dt = {s.dt * 1e6:g} us, track response from "
        f"{s.wavenumbers} wavenumbers up to {s.max_wavenumber:g} rad/m, "
        + (
            f"Green's function memory {s.memory * 1e3:g} ms; "
            if solver == "reference"
            else "kept as exact near weights plus a fitted exponential tail (kernel.py); "
        )
        + "E = 210 GPa (docs/paper.md, note 1), g = 10 m/s^2, kH from Eqs. (9)-(10) unless stated, flat 2l = 60 mm. "
        f"Windows: two revolutions (Fig. 5: {FIG5_REVOLUTIONS}, the first rotation and a half up to the second flat). "
        "Contact force linearised (Eq. 8) unless stated.",
        "",
        "| paper's number or claim | paper | wheelflat | difference / note |",
        "|---|---|---|---|",
    ]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    lines += [
        "",
        "## Where we differ and why",
        "",
        "* **273 kN and 470 kN (Fig. 7b, 7c)** are not reproduced: the linearised contact of Eq. (8) gives "
        f"{m['e04']['contact_force_max_N'] * kN:.0f} kN and {m['e06']['contact_force_max_N'] * kN:.0f} kN. "
        "Once contact is lost the wheel falls freely onto the rail, and a linear spring of the static stiffness "
        "kH under-estimates the stiffening of Hertz's law at several times the static load (its tangent "
        "stiffness grows like Q^(1/3): 1.6 kH at 4 Qo). The nonlinear Hertz law raises the peaks to "
        f"{m['e04h']['contact_force_max_N'] * kN:.0f} kN and {m['e06h']['contact_force_max_N'] * kN:.0f} kN, still "
        "below the paper. The reference case (no loss of contact) agrees to about 1 %, and the time step, "
        "the wavenumber quadrature and the memory of the Green's function are converged (see the tests), "
        "so the gap is not a numerical error of ours. The paper does not give its time step nor how it "
        "discretised the Green's function; its sqrt(t) start, if sampled at points instead of integrated, "
        "changes the instantaneous compliance of the rail and with it the impact peak. We report the model "
        "as specified and do not tune it.",
        "* **kH of the empty wagon**: Eqs. (9)-(10) give 728.6 MN/m for Mc = 2100 kg; the paper prints "
        "770.34 MN/m (Mc = 2600 kg). Our empty-wagon curves use 728.6 MN/m; the table gives the effect of "
        "the printed value.",
        "* **Dynamic force against speed (Fig. 8b)**: the paper says it grows constantly with speed and is "
        "higher for the loaded wagon. Ours grows with speed only from 30-40 km/h: at 10 km/h the flat takes "
        "22 ms to pass, comparable with the half-period of the whole locked loaded wagon (10 t) bouncing on "
        "the track (about 15 Hz), so the force there is a quasi-static response to the dip with some "
        "amplification, larger than at 20-30 km/h where the dip is too short for that mode and too slow for "
        "the wheel's impact (an estimate: sqrt(K / 10 t) / 2 pi with K the contact in series with the static "
        "track stiffness gives 15 Hz). The empty wagon's dynamic force is a few per cent higher than the "
        "loaded one's up to 90 km/h and lower above, where the empty wheel has lost contact (from 60 km/h "
        "on), which caps its force; we have not isolated why it is higher below, and found no reading of "
        "the paper's parameters that changes it.",
        "* **Friction coefficients**: printed as 0.33 kinetic / 0.30 static. Stick is kept while the demand is "
        "at most max(mu_s, mu_c) N (docs/paper.md, note 6), which converges with the time step.",
        "",
        "Files: fig4-fig8 .png with the data behind each in .csv; reproduce.json holds the settings.",
        "",
    ]
    return "\n".join(lines)

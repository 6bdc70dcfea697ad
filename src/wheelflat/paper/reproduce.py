"""``wheelflat reproduce``: the seed paper's Figs. 4-8, the data behind them, and summary.md.

:func:`gather` makes the runs the paper's claims are judged on; :mod:`wheelflat.paper.claims` holds the claims and
writes the summary from them; :func:`reproduce` draws the figures and writes the files. Every number of the
paper is set beside ours; nothing here is tuned to match it.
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

from .._util.io import write_atomic
from .._util.version import __version__
from ..api import simulate
from ..inputs.flat import flat_excitation
from ..outputs import plots
from ..outputs.result import Result
from ..params import presets
from ..params.parameters import Contact, Flat, ParameterError, SolverSettings
from .claims import FIG5_REVOLUTIONS, PAPER, SPEEDS_KMH, Evidence, summary

#: the files `reproduce` writes
OUTPUTS = [f"fig{i}.{ext}" for i in range(4, 9) for ext in ("png", "csv")] + ["summary.md", "reproduce.json"]


def _case(args: dict[str, Any]) -> Result:
    """One run (module-level so that worker processes can call it)."""
    return simulate(**args)


def _metrics_only(args: dict[str, Any]) -> dict[str, Any]:
    """The metrics of one run; the fast solver's kept without series (and so without the rail's moment and
    seat load under the wheels, which the figures do not use and which would cost a kernel per speed)."""
    return simulate(**args, metrics_only=args.get("solver", "fast") == "fast").metrics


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
        if _metrics_only(_case_args(wagon, mid, settings=settings, solver=solver))["suspension_slipped"]:
            hi_kmh = mid
        else:
            lo_kmh = mid
    return 0.5 * (lo_kmh + hi_kmh)


def gather(settings: SolverSettings, workers: int = 1, solver: str = "fast") -> Evidence:
    """The runs the paper's claims are judged on (:mod:`wheelflat.paper.claims`): the named cases of Figs. 5-7 and
    of the summary, the speed study of Fig. 8 (both wagons, :data:`SPEEDS_KMH`) and the speed from which the
    loaded suspension slips (bisected to 0.5 km/h where the study brackets it)."""
    s = settings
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
            "contact": Contact(law="linear", stiffness=PAPER["kH_empty_MN_m"] * 1e6),
        },
        # the paper's flats fed through the wheel-centre path instead of raw (issue 14), beside e02-e06
        **{
            f"e0{k}t": {
                **_case_args("esx-loaded", 120.0, settings=s, solver=solver),
                "flat": Flat(depth=k * 1e-4, length=60e-3, input="trajectory"),
            }  # fmt: skip
            for k in (2, 4, 6)
        },
        "locked_120": {
            **_case_args("esx-loaded", 120.0, settings=s, solver=solver),
            "wagon": presets.wagon("esx-loaded").replace(friction_static=1.0, friction_kinetic=1.0),
        },
    }
    sweep = [_case_args(wn, v, settings=s, solver=solver) for wn in ("esx-loaded", "esx-empty") for v in SPEEDS_KMH]
    results = dict(zip(cases, _map(_case, list(cases.values()), workers), strict=True))
    sweep_metrics = _map(_metrics_only, sweep, workers)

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
    loaded = table[table["wagon"] == "esx-loaded"]
    slipping = loaded["speed [km/h]"][loaded["suspension_slipped"]].to_numpy()
    locked = loaded["speed [km/h]"][~loaded["suspension_slipped"]].to_numpy()
    lock_speed = None
    if slipping.size and locked.size and locked.max() < slipping.min():
        lock_speed = locking_speed("esx-loaded", float(locked.max()), float(slipping.min()), 0.5, s, solver)

    return Evidence(results, table, lock_speed, s, solver)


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

    ev = gather(s, workers, solver)
    results, table = ev.results, ev.table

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

    text = summary(ev)
    write_atomic(out / "summary.md", lambda p: p.write_text(text))
    meta = {
        "wheelflat_version": __version__,
        "solver": solver,
        "settings": s.to_dict(),
        "locking_speed_km_h": ev.lock_speed,
    }
    write_atomic(out / "reproduce.json", lambda p: p.write_text(json.dumps(meta, indent=2) + "\n"))
    written += [out / "summary.md", out / "reproduce.json"]
    return written

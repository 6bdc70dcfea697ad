"""Plots in the units engineers read: ms, mm, kN, km/h. matplotlib is imported only here."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from .results import Result


def _pyplot() -> Any:
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        try:
            matplotlib.use("Agg")
        except Exception:  # pragma: no cover - backend already fixed by the user
            pass
    import matplotlib.pyplot as plt

    return plt


def plot_result(result: Result, ax: Any = None) -> Any:
    """Time histories of one run; see :meth:`wheelflat.results.Result.plot`."""
    s = result.series
    t_ms = s["t"] * 1e3
    if ax is not None:
        ax.plot(t_ms, s["Q"] / 1e3)
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("contact force Q [kN]")
        return ax
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    axes[0].plot(t_ms, s["Q"] / 1e3, color="C3")
    axes[0].axhline(result.wagon.static_load / 1e3, color="0.6", lw=0.8, ls="--", label="static load")
    axes[0].set_ylabel("contact force [kN]")
    axes[0].legend(loc="upper right")
    axes[1].plot(t_ms, s["zw"] * 1e3, label="wheel")
    axes[1].plot(t_ms, s["rail"] * 1e3, label="rail under wheel")
    axes[1].plot(t_ms, s["zc"] * 1e3, label="carbody")
    axes[1].set_ylabel("displacement, down + [mm]")
    axes[1].legend(loc="upper right")
    axes[2].plot(t_ms, s["friction"] / 1e3, label="dry friction")
    axes[2].plot(t_ms, s["elastic"] / 1e3, label="elastic k(zc - zw)")
    axes[2].set_ylabel("suspension force [kN]")
    axes[2].set_xlabel("time [ms]")
    axes[2].legend(loc="upper right")
    m = result.metrics
    fig.suptitle(
        f"{result.wagon.name}, {m['speed_km_h']:.0f} km/h, flat {result.flat.depth * 1e3:g} x "
        f"{result.flat.length * 1e3:g} mm, {result.contact.law} contact"
    )
    fig.tight_layout()
    return fig


def save_figure(fig: Any, path: Any) -> None:
    """Save a figure as PNG atomically (temporary name, then rename) and close it."""
    from pathlib import Path

    from .results import _write_atomic

    plt = _pyplot()
    try:
        _write_atomic(Path(path), lambda p: fig.savefig(p, dpi=120, format="png"))
    finally:
        plt.close(fig)


def figure_flat(x: np.ndarray, r: np.ndarray, x_detail: np.ndarray, r_detail: np.ndarray) -> Any:
    """Fig. 4: wheel/rail displacement due to the flat over three circumferences, and its detail."""
    plt = _pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    a.plot(x, r * 1e3)
    a.set_xlabel("distance travelled [m]")
    a.set_ylabel("r [mm]")
    a.set_title("(a) three wheel circumferences")
    b.plot(x_detail * 1e3, r_detail * 1e3)
    b.set_xlabel("distance from flat start [mm]")
    b.set_ylabel("r [mm]")
    b.set_title("(b) flat detail")
    fig.suptitle("Fig. 4: wheel/rail displacement due to the wheel flat (2l = 60 mm, e = 0.2 mm)")
    fig.tight_layout()
    return fig


def figure_panels(t: np.ndarray, panels: Sequence[tuple[str, Sequence[tuple[np.ndarray, str]]]], title: str) -> Any:
    """A stack of panels sharing the time axis [s -> ms]; each panel a (ylabel, [(y, label)]) pair."""
    plt = _pyplot()
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), sharex=True, squeeze=False)
    for ax, (ylabel, curves) in zip(axes[:, 0], panels, strict=True):
        for y, label in curves:
            ax.plot(t * 1e3, y, label=label)
        ax.set_ylabel(ylabel)
        if len(curves) > 1 or curves[0][1]:
            ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("time [ms]")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def figure_speed(
    speeds_kmh: np.ndarray, curves: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]], title: str
) -> Any:
    """Fig. 8: carbody acceleration and dynamic force against speed.

    ``curves[label] = (acceleration [m/s^2], dynamic force [N], slipped [bool])`` per speed.
    """
    plt = _pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    for i, (label, (acc, force, slipped)) in enumerate(curves.items()):
        color = f"C{i}"
        a.plot(speeds_kmh, acc, "-", color=color, label=label)
        a.plot(speeds_kmh[~slipped], acc[~slipped], "o", mfc="none", color=color)
        a.plot(speeds_kmh[slipped], acc[slipped], "o", color=color)
        b.plot(speeds_kmh, force / 1e3, "-o", color=color, label=label)
    a.set_xlabel("speed [km/h]")
    a.set_ylabel("max |carbody acceleration| [m/s^2]")
    a.set_title("(a) carbody acceleration (open: locked, filled: slipped)")
    a.legend()
    b.set_xlabel("speed [km/h]")
    b.set_ylabel("max dynamic force Q - Qo [kN]")
    b.set_title("(b) contact dynamic force")
    b.legend()
    fig.suptitle(title)
    fig.tight_layout()
    return fig


DEFAULT_STUDY_METRICS = ("dynamic_force_max", "carbody_acceleration_max", "contact_loss_time")


def plot_study(ds: Any, out_dir: Any, stem: str = "study", metrics: Any = None) -> list[Any]:
    """Figures of a parameter study (:func:`wheelflat.sweep.run_sweep`); returns the PNG paths.

    For each metric: the metric against speed, one curve per combination of the other swept axes (the
    paper's Fig. 8 style); and, when exactly two axes are swept, a heat map over them.
    """
    from pathlib import Path

    plt = _pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    names = list(metrics) if metrics else [m for m in DEFAULT_STUDY_METRICS if m in ds]
    unknown = [m for m in names if m not in ds.data_vars]
    if unknown:
        from .params import ParameterError

        raise ParameterError(f"unknown metric(s) {unknown}; the study has {sorted(ds.data_vars)}")
    swept = [d for d in ds.dims if ds.sizes[d] > 1]
    paths = []
    for name in names:
        var = ds[name]
        scale, unit = (1e-3, "kN") if var.attrs.get("units") == "N" else (1.0, var.attrs.get("units", ""))
        if "speed" in swept:
            fig, ax = plt.subplots(figsize=(8, 5))
            others = [d for d in swept if d != "speed"]
            flat = var.squeeze(drop=False)
            if others:
                stacked = flat.stack(curve=others).transpose("speed", "curve")
                curves = stacked.sizes["curve"]
                for j in range(min(curves, 40)):
                    sel = stacked.isel(curve=j)
                    label = ", ".join(f"{d} = {sel[d].values} {ds[d].attrs.get('units', '')}".strip() for d in others)
                    ax.plot(ds["speed"], sel.values.ravel() * scale, "-o", ms=3, label=label)
                if curves <= 12:
                    ax.legend(fontsize=7)
            else:
                ax.plot(ds["speed"], flat.values.ravel() * scale, "-o")
            ax.set_xlabel("speed [km/h]")
            ax.set_ylabel(f"{var.attrs.get('long_name', name)} [{unit}]")
            ax.grid(alpha=0.3)
            path = out / f"{stem}_{name}_vs_speed.png"
            save_figure(fig, path)
            paths.append(path)
        if len(swept) == 2:
            y, x = swept
            fig, ax = plt.subplots(figsize=(7, 5))
            grid = var.squeeze().transpose(y, x)
            mesh = ax.pcolormesh(ds[x].values, np.arange(ds.sizes[y]) if ds[y].dtype.kind in "OUS" else ds[y].values,
                                 grid.values * scale, shading="nearest")  # fmt: skip
            if ds[y].dtype.kind in "OUS":
                ax.set_yticks(np.arange(ds.sizes[y]), [str(v) for v in ds[y].values])
            fig.colorbar(mesh, ax=ax, label=f"{var.attrs.get('long_name', name)} [{unit}]")
            ax.set_xlabel(f"{x} [{ds[x].attrs.get('units', '')}]")
            ax.set_ylabel(f"{y} [{ds[y].attrs.get('units', '')}]")
            path = out / f"{stem}_{name}_map.png"
            save_figure(fig, path)
            paths.append(path)
    if not paths:
        from .params import ParameterError

        raise ParameterError("the study sweeps no axis with more than one value: nothing to plot")
    return paths

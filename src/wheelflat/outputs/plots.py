"""Plots in the units engineers read: ms, mm, kN, km/h. matplotlib is imported only here."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..inputs.wheel_profile import describe_flat

if TYPE_CHECKING:  # pragma: no cover
    from .run import Run


def pyplot() -> Any:
    """matplotlib.pyplot on a non-interactive backend (Agg) unless one that draws inline is set: figures are
    written to files, never shown in a window."""
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        try:
            matplotlib.use("Agg")
        except Exception:  # pragma: no cover - backend already fixed by the user
            pass
    import matplotlib.pyplot as plt

    return plt


#: the unit a figure shows an SI unit in, and the factor from SI: forces kN, moments kN m, stresses MPa, times ms
DISPLAY_UNITS = {
    "N": ("kN", 1e-3), "N m": ("kN m", 1e-3), "Pa": ("MPa", 1e-6), "s": ("ms", 1e3), "m/s^2": ("m/s^2", 1.0),
    "rad/s^2": ("rad/s^2", 1.0), "N/m": ("MN/m", 1e-6), "km/h": ("km/h", 1.0), "-": ("", 1.0),
}  # fmt: skip
#: the CF units of a study's variables, as :data:`DISPLAY_UNITS` takes them
CF_UNITS = {"N": "N", "N m": "N m", "Pa": "Pa", "s": "s", "m s-2": "m/s^2", "rad s-2": "rad/s^2", "N m-1": "N/m",
            "km h-1": "km/h", "1": "-", "": "-"}  # fmt: skip
#: short names of the quantities a figure shows, by metric key (the rest take their key's words)
SHORT_NAMES = {
    "contact_force_max_N": "peak contact force", "contact_force_min_N": "least contact force",
    "dynamic_force_max_N": "peak dynamic force", "static_load_N": "static wheel load",
    "contact_stiffness_N_m": "contact stiffness kH", "contact_loss_time_s": "time without contact",
    "contact_loss_longest_s": "longest loss of contact", "contact_loss_count": "losses of contact",
    "carbody_acceleration_max_m_s2": "peak carbody acceleration",
    "carbody_pitch_acceleration_max_rad_s2": "peak carbody pitch acceleration",
    "rail_bending_moment_max_N_m": "peak rail bending moment", "rail_seat_load_max_N": "peak rail-seat load",
    "rail_foot_stress_max_Pa": "peak rail-foot stress", "rail_head_compression_max_Pa": "peak rail-head compression",
    "wild_reading_N": "detector reading", "speed_km_h": "speed",
    "contact_force_max_first_impact_N": "peak contact force, first impact",
    "contact_force_max_last_impact_N": "peak contact force, last impact",
    "carbody_acceleration_max_first_impact_m_s2": "peak carbody acceleration, first impact",
    "carbody_acceleration_max_last_impact_m_s2": "peak carbody acceleration, last impact",
}  # fmt: skip


def display_unit(si: str) -> tuple[str, float]:
    """The unit a figure shows a quantity of SI unit ``si`` in (``"N"`` or the CF ``"m s-2"``), and the factor
    from SI."""
    return DISPLAY_UNITS.get(CF_UNITS.get(si, si), (si, 1.0))


def short_label(key: str, unit: str, fallback: str | None = None) -> str:
    """A short axis label with its display unit: the quantity's short name (:data:`SHORT_NAMES`, by metric key;
    else ``fallback``'s words, else the key's) and ``unit`` (``peak contact force [kN]``)."""
    name = SHORT_NAMES.get(key, (fallback or key).replace("_", " "))
    return f"{name} [{unit}]" if unit else name


def wrapped_title(fig: Any, text: str, width: int = 90) -> Any:
    """A figure's title wrapped to lines of at most ``width`` characters, so that none runs off the figure."""
    import textwrap

    return fig.suptitle("\n".join(textwrap.wrap(text, width)), fontsize=9)


def figure_format(path: Any, name: str = "the figure's file") -> str:
    """The format a figure is written in, from its file's suffix: png, pdf or svg; refused (one line) otherwise."""
    from pathlib import Path

    from ..params.parameters import ParameterError

    fmt = Path(path).suffix.lower().lstrip(".")
    if fmt not in FIGURE_FORMATS:
        raise ParameterError(
            f"{name} = {str(path)!r}: a figure is written as its suffix says, .png, .pdf or .svg; give one of them"
        )
    return fmt


#: the formats a figure may be written in (by the file's suffix)
FIGURE_FORMATS = ("png", "pdf", "svg")


def _legend_above(ax: Any, ncol: int = 3) -> None:
    """A legend in a row above the axes, where it cannot cover a curve."""
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.01), ncol=ncol, fontsize=8, frameon=False, borderaxespad=0.0)


def impact_window(t: np.ndarray, q: np.ndarray, before: float = 3e-3, after: float = 9e-3) -> np.ndarray:
    """Mask of the samples from ``before`` [s] ahead of the largest contact force to ``after`` [s] past it."""
    tp = t[int(np.argmax(q))]
    return (t >= tp - before) & (t <= tp + after)


def plot_result(result: Run, ax: Any = None) -> Any:
    """Time histories of one run; see :meth:`wheelflat.outputs.result.Result.plot`."""
    s = result.series
    t_ms = s["t"] * 1e3
    if ax is not None:
        for k, q in enumerate(np.atleast_2d(s["Q"])):
            ax.plot(t_ms, q / 1e3, label=f"wheel {k + 1}" if s["Q"].ndim > 1 else None)
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("contact force Q [kN]")
        return ax
    if s["Q"].ndim > 1:
        return plot_two_axle(result)
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    Qo = result.wagon.static_load / 1e3
    q = s["Q"] / 1e3
    a = axes[0, 0]
    a.plot(t_ms, q, color="C3", lw=0.9, label="contact force")
    a.axhline(Qo, color="0.5", lw=0.8, ls="--", label="static load")
    a.set_ylabel("contact force [kN]")
    a.set_xlabel("time [ms]")
    _legend_above(a)
    # zoom on the largest impact, the peak labelled
    z = axes[0, 1]
    win = impact_window(s["t"], s["Q"])
    i = int(np.argmax(s["Q"]))
    z.plot(t_ms[win], q[win], color="C3", lw=1.2, label="contact force")
    z.axhline(Qo, color="0.5", lw=0.8, ls="--", label="static load")
    lost = win & (s["Q"] == 0.0)
    if lost.any():
        z.fill_between(t_ms, 0, q.max(), where=lost, color="C0", alpha=0.15, lw=0, label="contact lost")
    z.plot([t_ms[i]], [q[i]], "o", color="k", ms=4)
    z.annotate(f"peak {q[i]:.1f} kN\nat {t_ms[i]:.2f} ms", (t_ms[i], q[i]), xytext=(12, -18),
               textcoords="offset points", fontsize=8, va="top")  # fmt: skip
    z.set_xlim(t_ms[win][0], t_ms[win][-1])
    z.set_ylim(0, q.max() * 1.08)
    z.set_xlabel("time [ms]")
    z.set_ylabel("contact force [kN]")
    _legend_above(z)
    d = axes[1, 0]
    d.plot(t_ms, s["zw"] * 1e3, label="wheel")
    d.plot(t_ms, s["rail"] * 1e3, label="rail under wheel")
    d.plot(t_ms, s["zc"] * 1e3, label="carbody")
    d.set_ylabel("displacement, down + [mm]")
    d.set_xlabel("time [ms]")
    _legend_above(d)
    f = axes[1, 1]
    f.plot(t_ms, s["friction"] / 1e3, label="dry friction")
    f.plot(t_ms, s["elastic"] / 1e3, label="elastic k(zc - zw)")
    f.set_ylabel("suspension force [kN]")
    f.set_xlabel("time [ms]")
    _legend_above(f)
    m = result.metrics
    fig.suptitle(
        f"{result.wagon.name}, {m['speed_km_h']:.0f} km/h, {describe_flat(result.flat, result.wagon.wheel_radius)}, "
        f"{result.contact.law} contact: "
        f"peak {m['contact_force_max_N'] / 1e3:.1f} kN"
    )
    fig.tight_layout()
    return fig


def plot_two_axle(result: Run) -> Any:
    """Time histories of a two-axle run: both wheels' contact forces, the impact's close-up, the carbody's
    bounce and pitch, and each axle's suspension forces."""
    s, plt = result.series, pyplot()
    t_ms = s["t"] * 1e3
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    Qo = result.wagon.static_load / 1e3
    flatted = result.flat_wheel - 1
    names = [f"wheel {k + 1}{' (flat)' if k == flatted else ''}{' leading' if k == 0 else ' trailing'}"
             for k in range(s["Q"].shape[0])]  # fmt: skip
    a = axes[0, 0]
    for k, q in enumerate(s["Q"]):
        a.plot(t_ms, q / 1e3, lw=0.9, color=f"C{3 if k == flatted else 0}", label=names[k])
    a.axhline(Qo, color="0.5", lw=0.8, ls="--", label="static load")
    a.set_ylabel("contact force [kN]")
    a.set_xlabel("time [ms]")
    _legend_above(a)
    z = axes[0, 1]
    win = impact_window(s["t"], s["Q"][flatted])
    for k, q in enumerate(s["Q"]):
        z.plot(t_ms[win], q[win] / 1e3, lw=1.2, color=f"C{3 if k == flatted else 0}", label=names[k])
    z.axhline(Qo, color="0.5", lw=0.8, ls="--", label="static load")
    z.set_xlim(t_ms[win][0], t_ms[win][-1])
    z.set_xlabel("time [ms]")
    z.set_ylabel("contact force [kN]")
    _legend_above(z)
    d = axes[1, 0]
    d.plot(t_ms, s["zc"] * 1e3, color="C2", label="carbody bounce zc")
    d.set_ylabel("carbody bounce, down + [mm]")
    d.set_xlabel("time [ms]")
    p = d.twinx()
    p.plot(t_ms, s["pc"] * 1e3, color="C4", label="carbody pitch (leading end down +)")
    p.set_ylabel("carbody pitch [mrad]")
    lines = d.get_lines() + p.get_lines()
    d.legend(lines, [x.get_label() for x in lines], loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2,
             fontsize=8, frameon=False)  # fmt: skip
    f = axes[1, 1]
    for k in range(s["friction"].shape[0]):
        f.plot(t_ms, s["friction"][k] / 1e3, color=f"C{k}", label=f"dry friction, axle {k + 1}")
        f.plot(t_ms, s["elastic"][k] / 1e3, color=f"C{k}", ls="--", label=f"elastic, axle {k + 1}")
    f.set_ylabel("suspension force [kN]")
    f.set_xlabel("time [ms]")
    _legend_above(f, ncol=2)
    m = result.metrics
    fig.suptitle(
        f"{result.wagon.name}, {m['speed_km_h']:.0f} km/h, {describe_flat(result.flat, result.wagon.wheel_radius)} "
        f"on wheel {result.flat_wheel}, {result.contact.law} contact: peak {m['contact_force_max_N'] / 1e3:.1f} kN, "
        f"pitch acc. {m['carbody_pitch_acceleration_max_rad_s2']:.2f} rad/s^2"
    )
    fig.tight_layout()
    return fig


def plot_flat_path(result: Run, axes: Any = None) -> Any:
    """The flat's profile and the path it feeds the contact, side by side with the force it causes, over the
    first passage of the flat, in mm against mm of rolling (issue 14, item 5).

    Left: the radial deviation of the wheel at the nominal contact point (the ``raw`` input) and the wheel
    centre's drop on a rigid straight rail (the ``trajectory`` input) [mm], the one applied drawn solid.
    Right: the contact force [kN]. With ``axes=None`` a new figure is made and returned; else a pair of
    :class:`matplotlib.axes.Axes` is drawn on and returned.
    """
    from ..inputs.wheel_profile import flat_window, wheel_profile_of

    s, w, flat = result.series, result.wagon, result.flat
    R, V = w.wheel_radius, result.speed
    a, b = flat_window(flat, R)
    x = V * s["t"]  # rolled distance [m]
    centre = 0.5 * (a + b) * R  # where the flat's centre meets the rail the first time
    window = np.abs(x - centre) <= 1.5 * (b - a) * R
    xw = x[window]
    profile = wheel_profile_of(result.scenario.flats, R)
    raw, traj = profile.raw_path(xw / R), profile.centre_path(xw / R)
    fig = None
    if axes is None:
        fig, axes = pyplot().subplots(1, 2, figsize=(11, 4))
    left, right = axes
    mm = (xw - centre) * 1e3
    applied = "raw" if flat.input == "raw" else "trajectory"
    for name, r in (("raw", raw), ("trajectory", traj)):
        label = f"{name}: {'radial deviation at the contact point' if name == 'raw' else 'wheel centre path'}"
        left.plot(
            mm, r * 1e3, "-" if name == applied else "--", label=label + (" (applied)" if name == applied else "")
        )
    left.invert_yaxis()
    left.set_xlabel("rolled distance from the flat's centre [mm]")
    left.set_ylabel("input r, down + [mm]")
    _legend_above(left, ncol=1)
    q = s["Q"] if s["Q"].ndim == 1 else s["Q"][result.flat_wheel - 1]
    right.plot(mm, q[window] / 1e3)
    right.set_xlabel("rolled distance from the flat's centre [mm]")
    right.set_ylabel("contact force [kN]")
    right.set_title(describe_flat(flat, R), fontsize=9)
    if fig is not None:
        fig.tight_layout()
        return fig
    return axes


def save_figure(fig: Any, path: Any) -> None:
    """Save a figure in the format its suffix names (:func:`figure_format`: png, pdf, svg) atomically (temporary
    name, then rename) and close it; the saved area holds every text of the figure (``bbox_inches="tight"``)."""
    from pathlib import Path

    from .._util.io import write_atomic

    plt = pyplot()
    try:
        fmt = figure_format(path)
        write_atomic(Path(path), lambda p: fig.savefig(p, dpi=120, format=fmt, bbox_inches="tight"))
    finally:
        plt.close(fig)


def figure_flat(x: np.ndarray, r: np.ndarray, x_detail: np.ndarray, r_detail: np.ndarray) -> Any:
    """Fig. 4: wheel/rail displacement due to the flat over three circumferences, and its detail."""
    plt = pyplot()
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
    plt = pyplot()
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
    plt = pyplot()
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

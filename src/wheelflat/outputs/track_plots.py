"""Figures of what the track feels (issue 16): the rail along the track at the moment of the impact, and the
readings of fixed points as the wagon passes. Units as engineers read them: kN, kN m, mm, m/s^2, ms."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .run import Run


def plot_track_at_impact(result: Run, half_width: float = 3.0) -> Any:
    """The rail's bending stress at its foot and head [MPa] (its bending moment [kN m] on the right-hand axis;
    the moment alone for a track without section moduli) and the rail-seat load [kN] along the track at the step
    of the largest contact force, ``half_width`` [m] each side of that wheel (within the window), the wheels
    marked."""
    from .plots import pyplot
    from .points import covered, snapshot, wheel_tracks

    plt = pyplot()
    Q = np.atleast_2d(result.series["Q"])
    wheel, step = np.unravel_index(int(np.argmax(Q)), Q.shape)
    xw = wheel_tracks(result)[:, step]
    lo, hi = covered(result.scenario, result.settings)
    x = np.linspace(max(lo, xw[wheel] - half_width), min(hi, xw[wheel] + half_width), 601)
    s = snapshot(result, int(step), x, ("moment", "pad_force"))
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    track = result.track
    if track.has_stresses:
        from ..track.response import rail_stress

        for where, color in (("foot", "C0"), ("head", "C3")):
            axes[0].plot(x, rail_stress(track, s["moment"], where) / 1e6, color=color, label=f"rail {where}")
        axes[0].set_ylabel("rail bending stress [MPa]\n(tension positive)")
        wf = float(track.rail_section_modulus_foot or 0.0) * 1e3  # MPa at the foot -> kN m
        right = axes[0].secondary_yaxis("right", functions=(lambda v: v * wf, lambda v: v / wf))
        right.set_ylabel("bending moment [kN m]")
    else:
        axes[0].plot(x, s["moment"] / 1e3, color="C0")
        axes[0].set_ylabel("rail bending moment [kN m]")
    axes[1].plot(x, result.track.sleeper_spacing * s["pad_force"] / 1e3, color="C2")
    axes[1].set_ylabel(f"rail-seat load [kN]\n(sleepers {result.track.sleeper_spacing:g} m apart)")
    axes[1].set_xlabel("track position x [m] (0: where the flat's centre first meets the rail)")
    for ax in axes:
        for b, xb in enumerate(xw):
            if x[0] <= xb <= x[-1]:
                ax.axvline(xb, color="0.5", lw=0.8, ls=":", label=f"wheel {b + 1}" if ax is axes[0] else None)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    t = result.series["t"][step]
    fig.suptitle(
        f"The rail at the impact: t = {t * 1e3:.2f} ms, contact force {Q[wheel, step] / 1e3:.1f} kN on wheel "
        f"{wheel + 1}, {result.speed * 3.6:.0f} km/h",
        fontsize=10,
    )
    fig.tight_layout()
    return fig


def plot_points(result: Run, at: ArrayLike, cutoff_hz: float | None = None) -> Any:
    """Fixed points' readings through the run [ms]: the rail's displacement [mm], bending moment [kN m], shear
    force [kN] and the rail-seat load [kN], with ``cutoff_hz`` [Hz] the rail's acceleration [m/s^2] through
    an accelerometer too (:func:`wheelflat.outputs.sensors.rail_acceleration`); one curve per point."""
    from .plots import pyplot
    from .points import point_histories

    plt = pyplot()
    x0 = np.atleast_1d(np.asarray(at, dtype=float))
    h = point_histories(result, x0)
    panels = [
        (h["displacement"] * 1e3, "rail displacement [mm]"),
        (h["moment"] / 1e3, "rail bending moment [kN m]"),
        (h["shear"] / 1e3, "rail shear force [kN]"),
        (result.track.sleeper_spacing * h["pad_force"] / 1e3, "rail-seat load [kN]"),
    ]
    if cutoff_hz is not None:
        from .sensors import rail_acceleration

        panels.append((rail_acceleration(result, x0, cutoff_hz)[1], f"rail acceleration [m/s^2]\n({cutoff_hz:g} Hz)"))
    t = result.series["t"] * 1e3
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.1 * len(panels) + 0.8), sharex=True)
    for ax, (values, label) in zip(axes, panels, strict=True):
        for p, x in enumerate(x0):
            ax.plot(t, values[p], lw=0.9, label=f"x = {x:g} m")
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, ncol=min(len(x0), 4))
    axes[-1].set_xlabel("time [ms]")
    fig.suptitle(f"Fixed points of the rail as the wagon passes, {result.speed * 3.6:.0f} km/h", fontsize=10)
    fig.tight_layout()
    return fig

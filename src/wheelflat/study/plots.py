"""Figures of a study: each metric against the swept axis, a curve per value of the others, and heat maps of two
axes; study datasets as :func:`wheelflat.study.dataset.open_study` reads them."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..outputs.plots import pyplot, save_figure

DEFAULT_STUDY_METRICS = ("contact_force_max", "dynamic_force_max", "carbody_acceleration_max", "contact_loss_longest")


#: most curves that one legend lists; beyond, a colour map with a colour bar, or small multiples
MAX_LEGEND = 12


def _scale(var: Any) -> tuple[float, str]:
    """Display factor and unit of a study variable: kN for forces, ms for times."""
    unit = var.attrs.get("units", "")
    return {"N": (1e-3, "kN"), "s": (1e3, "ms")}.get(unit, (1.0, "" if unit == "1" else unit))


def _axis_label(ds: Any, dim: str) -> str:
    unit = ds[dim].attrs.get("units", "")
    name = ds[dim].attrs.get("long_name", dim)
    return f"{name} [{unit}]" if unit and unit != "1" else name


def _positions(values: np.ndarray) -> tuple[np.ndarray, list[str] | None]:
    """Where the values of an axis go on a plot: themselves when numeric and evenly spaced, else equal cells
    0, 1, ... labelled with the values (categories, and uneven numbers in a heat map)."""
    if values.dtype.kind in "OUS":
        return np.arange(values.size, dtype=float), [str(v) for v in values]
    steps = np.diff(values.astype(float))
    if values.size > 1 and np.allclose(steps, steps[0], rtol=1e-6):
        return values.astype(float), None
    return np.arange(values.size, dtype=float), [f"{v:g}" for v in values]


def _fixed(ds: Any) -> str:
    """The study's axes of one value, for a subtitle."""
    parts = []
    for d in ds.dims:
        if ds.sizes[d] == 1:
            v = ds[d].values[0]
            unit = ds[d].attrs.get("units", "")
            parts.append(f"{d} = {v:g} {unit}".strip() if isinstance(v, float | np.floating) else f"{d} = {v}")
    return ", ".join(parts)


def _resolve_axis(ds: Any, x: str | None, swept: list[str]) -> str:
    from ..params.parameters import ParameterError

    if x is None:
        return "speed" if "speed" in swept else swept[0]
    dim = x.replace(".", "_")
    if dim not in ds.dims:
        from .cases import dimension_name
        from .spec import canonical_parameter

        try:
            dim = dimension_name(canonical_parameter(x))
        except ParameterError:
            pass
    if dim not in swept:
        raise ParameterError(f"--x {x}: not a swept axis of the study; it sweeps {', '.join(swept)}")
    return dim


def study_figures(ds: Any, metrics: Any = None, x: str | None = None, thresholds: Any = None) -> list[tuple[str, Any]]:
    """Figures of a parameter study (:func:`wheelflat.study.sweep.run_sweep`), as ``(file suffix, figure)`` pairs.

    For each metric: the metric against the swept axis ``x`` (default speed), one curve per combination of
    the other swept axes (a legend up to :data:`MAX_LEGEND` curves; beyond, a colour map with a colour bar
    for one other numeric axis, else one panel per value of the first other axis); and, when exactly two
    axes are swept, a heat map over them, each cell labelled with its value. ``thresholds`` are drawn as
    horizontal lines (line plots) or contours (heat maps), in the plot's unit (kN for forces, ms for times).
    Metrics are named by their study variable or their JSON key (``contact_force_max`` or
    ``contact_force_max_N``).
    """
    from ..model.metrics import study_variable
    from ..params.parameters import ParameterError

    plt = pyplot()
    names = [study_variable(m) for m in metrics] if metrics else [m for m in DEFAULT_STUDY_METRICS if m in ds]
    unknown = [m for m in names if m not in ds.data_vars]
    if unknown:
        raise ParameterError(f"unknown metric(s) {unknown}; the study has {sorted(ds.data_vars)}")
    swept = [str(d) for d in ds.dims if ds.sizes[d] > 1 and d != "wheel"]  # the axes: a wheel is a curve each
    if not swept:
        raise ParameterError("the study sweeps no axis with more than one value: nothing to plot")
    xdim = _resolve_axis(ds, x, swept)
    axes_others = [d for d in swept if d != xdim]
    fixed = _fixed(ds)
    lines = list(thresholds or [])
    out = []
    for name in names:
        var = ds[name].squeeze(drop=True)
        others = axes_others + ["wheel"] * ("wheel" in var.dims)  # <variable>_per_wheel: a curve per wheel
        scale, unit = _scale(ds[name])
        ylabel = f"{ds[name].attrs.get('long_name', name)}" + (f" [{unit}]" if unit else "")
        xpos, xlabels = _positions(ds[xdim].values)
        stacked = var.stack(curve=others).transpose(xdim, "curve") if others else var.expand_dims("curve", -1)
        n_curves = stacked.sizes["curve"]
        numeric_other = len(others) == 1 and ds[others[0]].dtype.kind in "fiu"
        panels: list[tuple[str, Any]] = [("", stacked)]
        if n_curves > MAX_LEGEND and not numeric_other:
            first = others[0]
            panels = [(f"{first} = {v}", var.sel({first: v}).squeeze(drop=True)) for v in ds[first].values]
            rest = others[1:]
            panels = [(t, p.stack(curve=rest).transpose(xdim, "curve") if rest else p.expand_dims("curve", -1))
                      for t, p in panels]  # fmt: skip
        ncols = min(len(panels), 3)
        nrows = -(-len(panels) // ncols)
        fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols + 2.5, 4.2 * nrows), squeeze=False,
                                 sharex=True, sharey=True)  # fmt: skip
        for ax, (title, block) in zip(axes.flat, panels, strict=False):
            k = block.sizes["curve"]
            colours = plt.get_cmap("viridis")(np.linspace(0, 0.9, k)) if k > MAX_LEGEND else [None] * k
            for j in range(k):
                sel = block.isel(curve=j)
                label = None
                if "curve" in sel.coords and k <= MAX_LEGEND and others:
                    label = ", ".join(f"{d} = {sel[d].values}" for d in others if d in sel.coords)
                ax.plot(xpos, sel.values.ravel() * scale, "-o", ms=3, color=colours[j], label=label)
            if k > MAX_LEGEND and numeric_other:
                vals = ds[others[0]].values.astype(float)
                sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(vals.min(), vals.max()))
                fig.colorbar(sm, ax=ax, label=_axis_label(ds, others[0]))
            for value in lines:
                ax.axhline(value, color="C3", ls="--", lw=1.0, label=f"threshold {value:g} {unit}".strip())
            if title:
                ax.set_title(title, fontsize=9)
            if xlabels is not None:
                ax.set_xticks(xpos, xlabels)
            ax.grid(alpha=0.3)
            handles, _ = ax.get_legend_handles_labels()
            if handles and k <= MAX_LEGEND:
                ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        for ax in axes.flat[len(panels) :]:
            ax.set_visible(False)
        for ax in axes[-1, :]:
            ax.set_xlabel(_axis_label(ds, xdim))
        for ax in axes[:, 0]:
            ax.set_ylabel(ylabel)
        long_name = ds[name].attrs.get("long_name", name)
        fig.suptitle(f"{long_name} against {ds[xdim].attrs.get('long_name', xdim)}" + (f"\n({fixed})" if fixed else ""))
        fig.tight_layout()
        out.append((f"{name}_vs_{xdim}", fig))
        if len(swept) == 2 and "wheel" not in var.dims:
            out.append((f"{name}_map", _heat_map(ds, name, xdim, others[0], scale, unit, lines, fixed)))
    return out


def _heat_map(ds: Any, name: str, xdim: str, ydim: str, scale: float, unit: str, lines: list[float],
              fixed: str) -> Any:  # fmt: skip
    """A heat map of ``name`` over two swept axes, one equal cell per value where the values are uneven."""
    plt = pyplot()
    grid = ds[name].squeeze(drop=True).transpose(ydim, xdim).values * scale
    xpos, xlabels = _positions(ds[xdim].values)
    ypos, ylabels = _positions(ds[ydim].values)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    mesh = ax.pcolormesh(xpos, ypos, grid, shading="nearest", cmap="viridis")
    long_name = ds[name].attrs.get("long_name", name)
    fig.colorbar(mesh, ax=ax, label=f"{long_name}" + (f" [{unit}]" if unit else ""))
    if grid.size <= 120:
        finite = grid[np.isfinite(grid)]
        mid = 0.5 * (finite.min() + finite.max()) if finite.size else 0.0
        for (iy, ix), v in np.ndenumerate(grid):
            ax.text(xpos[ix], ypos[iy], f"{v:.3g}", ha="center", va="center", fontsize=7,
                    color="k" if v > mid else "w")  # fmt: skip
    if lines and xlabels is None and ylabels is None and np.isfinite(grid).all():
        cs = ax.contour(xpos, ypos, grid, levels=sorted(lines), colors="C3", linewidths=1.2)
        ax.clabel(cs, fmt=lambda v: f"{v:g} {unit}", fontsize=7)
    if xlabels is not None:
        ax.set_xticks(xpos, xlabels)
    if ylabels is not None:
        ax.set_yticks(ypos, ylabels)
    ax.set_xlabel(_axis_label(ds, xdim))
    ax.set_ylabel(_axis_label(ds, ydim))
    names = (ds[d].attrs.get("long_name", d) for d in (xdim, ydim))
    ax.set_title(f"{long_name} over {' and '.join(names)}" + (f"\n({fixed})" if fixed else ""), fontsize=10)
    fig.tight_layout()
    return fig


def plot_study(ds: Any, out_dir: Any, stem: str = "study", metrics: Any = None, x: str | None = None,
               thresholds: Any = None) -> list[Any]:  # fmt: skip
    """Write the figures of :func:`study_figures` as ``<stem>_<metric>_vs_<axis>.png`` and
    ``<stem>_<metric>_map.png`` in ``out_dir``; returns the paths."""
    from pathlib import Path

    figures = study_figures(ds, metrics=metrics, x=x, thresholds=thresholds)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for suffix, fig in figures:
        path = out / f"{stem}_{suffix}.png"
        save_figure(fig, path)
        paths.append(path)
    return paths

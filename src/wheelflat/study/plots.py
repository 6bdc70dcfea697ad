"""Figures of a study: each metric against the swept axis, a curve per value of the others, and heat maps of two
axes; study datasets as :func:`wheelflat.study.dataset.open_study` reads them."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..outputs.plots import display_unit, pyplot, save_figure, short_label, wrapped_title

DEFAULT_STUDY_METRICS = ("contact_force_max", "dynamic_force_max", "carbody_acceleration_max", "contact_loss_longest")


#: most curves that one legend lists; beyond, a colour map with a colour bar, or small multiples
MAX_LEGEND = 12


def _scale(var: Any) -> tuple[float, str]:
    """Display factor and unit of a study variable (:func:`wheelflat.outputs.plots.display_unit`): kN for
    forces, kN m for moments, MPa for stresses, ms for times, m/s^2 for accelerations."""
    unit, factor = display_unit(var.attrs.get("units", ""))
    return factor, unit


def _metric_label(name: str, unit: str) -> str:
    """A study variable's short name with its display unit (``peak contact force [kN]``)."""
    from ..model.metrics import METRICS

    key = next((k for k, m in METRICS.items() if m.variable == name), name)
    return short_label(key, unit, fallback=name)


def _axis_unit(ds: Any, dim: str) -> str:
    unit = ds[dim].attrs.get("units", "")
    return "" if unit in ("", "1") else unit.replace("km h-1", "km/h")


def _axis_label(ds: Any, dim: str) -> str:
    unit = _axis_unit(ds, dim)
    name = ds[dim].attrs.get("long_name", dim)
    return f"{name} [{unit}]" if unit else name


def _value(ds: Any, dim: str, v: Any) -> str:
    """An axis value with its unit, for a legend or a title: ``speed = 40 km/h``."""
    unit = _axis_unit(ds, dim)
    text = f"{v:g}" if isinstance(v, float | np.floating | int | np.integer) else str(v)
    return f"{dim} = {text} {unit}".strip()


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
    """The study's axes of one value, for a subtitle: what the study really holds, so a new flat's depth is its
    chord's (the ``flat_depth`` axis does not apply to it) and a depth axis of a flat that has none is left out."""
    parts = []
    shapes = [str(v) for v in ds["flat_shape"].values] if "flat_shape" in ds.dims else ["cosine"]
    cases = "flat" in ds.dims  # a flat axis of cases: each its own shape and sizes, the others' axes not theirs
    for d in ds.dims:
        if ds.sizes[d] != 1 or (cases and d in ("flat_shape", "flat_depth", "flat_length")):
            continue
        v = ds[d].values[0]
        if d == "flat_depth" and shapes == ["new"]:
            depth = _chord_depth_mm(ds)
            if depth is not None:
                parts.append(f"flat depth {depth:.3g} mm (the new flat's chord's)")
            continue
        parts.append(_value(ds, str(d), v))
    return ", ".join(parts)


def _chord_depth_mm(ds: Any) -> float | None:
    """A new flat's depth in a study of one wagon and one length [mm], from its chord and the wheel's radius."""
    import json

    from ..params import presets
    from ..params.geometry import chord_sagitta

    if "flat_length" not in ds.dims or ds.sizes["flat_length"] != 1 or ds.sizes.get("wagon", 1) != 1:
        return None
    base = json.loads(ds.attrs.get("base_parameters_json", "{}")).get("wagon", {})
    radius = base.get("wheel_radius")
    if radius is None:
        name = str(ds["wagon"].values[0]) if "wagon" in ds.dims else "esx-loaded"
        try:
            radius = presets.wagon(name).wheel_radius
        except Exception:  # a wagon named only in the study: no depth to state
            return None
    return chord_sagitta(float(radius), float(ds["flat_length"].values[0]) * 1e-3) * 1e3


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


def _thresholds(ds: Any, given: Any, names: list[str]) -> dict[str, list[float]]:
    """The threshold lines of each plotted metric, in its display unit: ``METRIC=VALUE`` (the metric by study
    or JSON name; the value in the plot's unit, kN, kN m, MPa, ms, m/s^2, or with its own, ``350 kN``, ``0.2
    GPa``) on that metric only; a plain number (the older form) on the metrics shown in kN only, the unit it
    was always in. A metric not plotted, a unit that is not the metric's, a value not a number: refused."""
    from ..model.metrics import study_variable
    from ..params.parameters import ParameterError
    from ..params.registry import unit_factor

    out: dict[str, list[float]] = {}
    for item in given or []:
        if isinstance(item, int | float):
            for name in names:
                if _scale(ds[name])[1] == "kN":
                    out.setdefault(name, []).append(float(item))
            continue
        text = str(item)
        metric, eq, raw = text.partition("=")
        if not eq:
            try:
                value = float(text)
            except ValueError:
                raise ParameterError(
                    f"--threshold = {text!r}: give METRIC=VALUE (contact_force_max=350, a unit may follow: "
                    "'rail_foot_stress_max=120 MPa'), or a number of kN for the forces"
                ) from None
            out_plain = _thresholds(ds, [value], names)
            for k, v in out_plain.items():
                out.setdefault(k, []).extend(v)
            continue
        try:
            name = study_variable(metric.strip())
        except ParameterError:
            name = metric.strip()
        if name not in names:
            raise ParameterError(f"--threshold {text!r}: {metric.strip()} is not a plotted metric ({', '.join(names)})")
        factor, unit = _scale(ds[name])
        parts = raw.strip().split(maxsplit=1)
        try:
            number = float(parts[0]) if parts else float("nan")
        except ValueError:
            number = float("nan")
        if not np.isfinite(number):
            raise ParameterError(f"--threshold {text!r}: the value is not a finite number")
        if len(parts) == 2 and parts[1] != unit:
            si = _scale_units(ds[name])
            to_si = unit_factor(parts[1], si) if si else None
            if to_si is None:
                raise ParameterError(f"--threshold {text!r}: {parts[1]!r} is not a unit of {name} ({unit} or {si})")
            number = number * to_si * factor
        out.setdefault(name, []).append(number)
    return out


def _scale_units(var: Any) -> str:
    """The SI unit of a study variable as the registry writes it (``m/s^2``), from its CF unit."""
    from ..outputs.plots import CF_UNITS

    unit = CF_UNITS.get(var.attrs.get("units", ""), var.attrs.get("units", ""))
    return "" if unit == "-" else unit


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
    per_metric = _thresholds(ds, thresholds, names)

    def lines_of(name: str) -> list[float]:
        return per_metric.get(name, [])

    out = []
    for name in names:
        var = ds[name].squeeze(drop=True)
        others = axes_others + ["wheel"] * ("wheel" in var.dims)  # <variable>_per_wheel: a curve per wheel
        scale, unit = _scale(ds[name])
        ylabel = _metric_label(name, unit)
        xpos, xlabels = _positions(ds[xdim].values)
        stacked = var.stack(curve=others).transpose(xdim, "curve") if others else var.expand_dims("curve", -1)
        if others:  # the combinations no study holds (studies drawn together, joined on their axes): no curve
            stacked = stacked.dropna("curve", how="all")
        n_curves = stacked.sizes["curve"]
        numeric_other = len(others) == 1 and ds[others[0]].dtype.kind in "fiu"
        panels: list[tuple[str, Any]] = [("", stacked)]
        if n_curves > MAX_LEGEND and not numeric_other:
            first = others[0]
            panels = [(_value(ds, first, v), var.sel({first: v}).squeeze(drop=True)) for v in ds[first].values]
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
                    shown = [d for d in others if d in sel.coords]
                    if "flat_shape" in shown and str(sel["flat_shape"].values[()]) == "new":
                        shown.remove("flat_depth") if "flat_depth" in shown else None  # a new flat's is its chord's
                    label = ", ".join(_value(ds, d, sel[d].values[()]) for d in shown)
                if not np.isfinite(sel.values.astype(float)).any():  # a combination no study holds
                    continue
                ax.plot(xpos, sel.values.ravel() * scale, "-o", ms=3, color=colours[j], label=label)
            if k > MAX_LEGEND and numeric_other:
                vals = ds[others[0]].values.astype(float)
                sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(vals.min(), vals.max()))
                fig.colorbar(sm, ax=ax, label=_axis_label(ds, others[0]))
            for value in lines_of(name):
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
        wrapped_title(fig, f"{ylabel.split(' [')[0]} against {xdim}" + (f" ({fixed})" if fixed else ""), 110)
        fig.tight_layout()
        out.append((f"{name}_vs_{xdim}", fig))
        if len(swept) == 2 and "wheel" not in var.dims:
            out.append((f"{name}_map", _heat_map(ds, name, xdim, others[0], scale, unit, lines_of(name), fixed)))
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
    label = _metric_label(name, unit)
    fig.colorbar(mesh, ax=ax, label=label)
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
    wrapped_title(fig, f"{label.split(' [')[0]} over {xdim} and {ydim}" + (f" ({fixed})" if fixed else ""), 90)
    fig.tight_layout()
    return fig


def plot_study(ds: Any, out_dir: Any, stem: str = "study", metrics: Any = None, x: str | None = None,
               thresholds: Any = None, fmt: str = "png") -> list[Any]:  # fmt: skip
    """Write the figures of :func:`study_figures` as ``<stem>_<metric>_vs_<axis>.<fmt>`` and
    ``<stem>_<metric>_map.<fmt>`` in ``out_dir`` (``fmt``: png, pdf or svg); returns the paths."""
    from pathlib import Path

    from ..outputs.plots import FIGURE_FORMATS
    from ..params.parameters import ParameterError

    if fmt not in FIGURE_FORMATS:
        raise ParameterError(f"--format = {fmt!r} is not one of {', '.join(FIGURE_FORMATS)}")
    figures = study_figures(ds, metrics=metrics, x=x, thresholds=thresholds)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for suffix, fig in figures:
        path = out / f"{stem}_{suffix}.{fmt}"
        save_figure(fig, path)
        paths.append(path)
    return paths


def combine_studies(studies: list[Any], names: list[str]) -> Any:
    """Several studies as one dataset to draw together: along a ``study`` axis (labelled ``names``), their
    other axes joined (a value one study lacks is blank there and drawn by none); refused in one line where
    their axes differ in kind (one sweeps a dimension the other has not)."""
    import pandas as pd
    import xarray as xr

    from ..params.parameters import ParameterError

    dims = [set(map(str, ds.dims)) for ds in studies]
    for name, d in zip(names[1:], dims[1:], strict=True):
        if d != dims[0]:
            raise ParameterError(
                f"{names[0]} and {name} cannot be drawn together: their axes differ ({', '.join(sorted(dims[0]))} "
                f"against {', '.join(sorted(d))})"
            )
    return xr.concat(studies, dim=pd.Index(names, name="study"), join="outer", combine_attrs="drop_conflicts",
                     data_vars="all", coords="different", compat="equals")  # fmt: skip

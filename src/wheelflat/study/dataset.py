"""A study's dataset: the cases assembled into one labelled xarray Dataset (one dimension per axis, the metrics
as variables with units, the provenance in attributes), written whole or not at all, and read back."""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .._util.io import write_atomic_many, write_error
from .._util.signals import interrupts_deferred
from .._util.version import __version__
from ..model.metrics import METRICS, STUDY_WHEEL_METRICS
from ..params.parameters import ParameterError
from ..params.registry import lookup
from .cases import CaseBuilder, dimension_name
from .spec import BASIC_AXES, NAME_AXES, NAMED_AXES, SweepSpec
from .store import wheels_of


def _implausible(spec: SweepSpec) -> list[str]:
    """The values of the study's parameter axes and fixed changes outside their plausible ranges (what
    ``--allow-implausible`` let through), as ``"wagon.wheelbase = 40 m"``."""
    from .spec import canonical_parameter

    out = []
    pairs = [(n, v) for n, values in spec.axes.items() if n not in NAMED_AXES for v in values]
    pairs += [(n, v) for n, v in spec.base.items() if isinstance(v, int | float) and not isinstance(v, bool)]
    for name, value in pairs:
        p = lookup(canonical_parameter(name))
        if not p.plausible(float(value)):
            out.append(f"{p.name} = {float(value):g} {p.unit}")
    return out


def _flat_case_coords(spec: SweepSpec, dim: str) -> dict[str, Any]:
    """What each case of the flat axis is: its shape, length and depth [mm] as coordinates on it, the depth the
    flat's own (a new flat's its chord's, on the first wagon's wheel; a worn one's the new flat's it keeps)."""
    from ..inputs.wheel_profile import flat_depth
    from .cases import case_flat
    from .spec import flat_case

    radius = CaseBuilder(spec).parts({name: spec.axes[name][0] for name in spec.axes})[0].wheel_radius
    flats = [case_flat(flat_case(name), radius) for name in spec.axes["flat"]]
    return {
        "flat_case_shape": (dim, np.array([f.shape for f in flats]), {"long_name": "the flat case's shape"}),
        "flat_case_length": (dim, np.array([getattr(f, "length", np.nan) * 1e3 for f in flats]),
                             {"long_name": "the flat case's length 2l", "units": "mm"}),
        "flat_case_depth": (dim, np.array([flat_depth(f, radius) * 1e3 for f in flats]),
                            {"long_name": "the flat case's depth", "units": "mm",
                             "comment": f"a new flat's is its chord's, on a wheel of radius {radius:g} m"}),
    }  # fmt: skip


def assemble(spec: SweepSpec, keys: list[str], done: dict[str, dict[str, Any]]) -> Any:
    """The study as an xarray Dataset: one dimension per axis, metrics as variables, provenance attributes."""
    import xarray as xr

    shape = spec.shape
    dims = [dimension_name(a) for a in spec.axes]
    coords: dict[str, Any] = {}
    for axis, dim in zip(spec.axes, dims, strict=True):
        long_name, unit = NAMED_AXES.get(axis, (axis, ""))
        if axis not in NAMED_AXES:
            unit = _si_unit(axis)
        attrs = {"long_name": long_name} | ({"units": unit} if unit else {})
        if axis == "flat_depth" and "new" in spec.axes.get("flat_shape", ()):
            attrs["comment"] = "not the new flat's: its depth is its chord's sagitta, set by its length"
        values = np.array(spec.axes[axis], dtype=object if axis in NAME_AXES else float)
        coords[dim] = (dim, values.astype(str) if values.dtype == object else values, attrs)
        if axis == "flat":
            coords |= _flat_case_coords(spec, dim)
    data = {}
    for key, metric in METRICS.items():
        if metric.variable is None:  # the speed: an axis of the study
            continue
        values = np.array([np.nan if done[k][key] is None else done[k][key] for k in keys]).reshape(shape)
        if metric.kind == "bool":
            values = values.astype(np.int8)
        elif metric.kind == "int":
            values = values.astype(np.int32)
        data[metric.variable] = (dims, values, {"long_name": metric.meaning, "units": metric.cf_unit})
    n_wheels = max(wheels_of(done[k]) for k in keys)
    if n_wheels > 1:  # each wheel's metrics on a wheel dimension (wheel 1 leading), the one of a quarter wagon its own
        coords["wheel"] = ("wheel", np.arange(1, n_wheels + 1), {"long_name": "wheel, 1 leading", "units": "1"})
        data |= wheel_variables(dims, shape, [done[k].get("wheels", [done[k]]) for k in keys], n_wheels)
    first = {name: spec.axes[name][0] for name in BASIC_AXES}  # the base: no --set axis
    builder = CaseBuilder(spec)
    base: dict[str, Any] = {}
    try:
        parts = {w: builder.parts(first | {"wagon": w}) for w in spec.axes["wagon"]}
    except ParameterError:  # no valid wagon without an axis's value (the link law's series stiffness, say)
        first = {name: values[0] for name, values in spec.axes.items()}
        parts = {w: builder.parts(first | {"wagon": w}) for w in spec.axes["wagon"]}
        base["set_axes_at"] = "first value"
    base |= {
        "track": next(iter(parts.values()))[1].to_dict(),
        "wagons": {w: p[0].to_dict() for w, p in parts.items()},
        "changes": spec.base,
    }
    if "track" in spec.axes:  # a study over several tracks: each one's parameters, by its name
        wagon = spec.axes["wagon"][0]
        tracks = spec.axes["track"]
        base["tracks"] = {t: builder.parts(first | {"wagon": wagon, "track": t})[1].to_dict() for t in tracks}
    attrs = {
        "title": "wheelflat parameter study",
        "source": f"wheelflat {__version__}, fast solver",
        "Conventions": "CF-1.10",
        "wheelflat_version": __version__,
        "sweep_spec_json": json.dumps(spec.to_dict()),
        "implausible_json": json.dumps(_implausible(spec)),
        "base_parameters_json": json.dumps(base),
        "solver_settings_json": json.dumps(spec.settings.to_dict()),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def wheel_variables(dims: list[str], shape: tuple[int, ...], wheels: list[list[dict[str, Any]]],
                    n_wheels: int) -> dict[str, Any]:  # fmt: skip
    """``<variable>_per_wheel`` of each of :data:`STUDY_WHEEL_METRICS`: the cases' ``wheels`` (each a list of
    its wheels' metrics, wheel 1 first) on the study's dimensions and ``wheel``. A case whose wagon has fewer
    wheels has NaN for the others, and then counts and flags are stored as floats."""
    data = {}
    for key in STUDY_WHEEL_METRICS:
        metric = METRICS[key]
        values = np.full((len(wheels), n_wheels), np.nan)
        for i, case in enumerate(wheels):
            values[i, : len(case)] = [np.nan if w[key] is None else w[key] for w in case]
        attrs = {"long_name": f"{metric.meaning}, of each wheel", "units": metric.cf_unit}
        if np.isnan(values).any() and metric.kind != "float":
            attrs["comment"] = "NaN: a wheel the case's wagon does not have"
        elif metric.kind == "bool":
            values = values.astype(np.int8)
        elif metric.kind == "int":
            values = values.astype(np.int32)
        data[f"{metric.variable}_per_wheel"] = ([*dims, "wheel"], values.reshape(*shape, n_wheels), attrs)
    return data


def _si_unit(axis: str) -> str:
    return lookup(axis).cf_unit


def study_frame(ds: Any) -> Any:
    """The study as a pandas DataFrame for CSV: a row per case, every column named with its unit,
    ``speed [km/h]``, ``contact_force_max [N]``, and a column per wheel for each metric of each wheel,
    ``contact_force_max_wheel_2 [N]``."""

    def label(name: str, unit: str) -> str:
        return f"{name} [{unit}]" if unit not in ("", "1") else name

    per_wheel = [str(v) for v in ds.data_vars if "wheel" in ds[v].dims]
    rest = ds.drop_vars([v for v in ds.data_vars if ds[v].ndim == 0] + per_wheel).drop_dims("wheel", errors="ignore")
    df = rest.to_dataframe()
    columns = {str(c): label(str(c), ds[c].attrs.get("units", "")) for c in df.columns}
    for v in per_wheel:  # a column for each wheel: contact_force_max_wheel_1 [N], ...
        for k in ds["wheel"].values:
            name = f"{v.removesuffix('_per_wheel')}_wheel_{k}"
            df[name] = ds[v].sel(wheel=k, drop=True).to_series().reindex(df.index)
            columns[name] = label(name, ds[v].attrs.get("units", ""))
    df.index = df.index.set_names([label(str(n), ds[n].attrs.get("units", "")) for n in df.index.names])
    return df.rename(columns=columns)


def write_dataset(ds: Any, out: Path, csv: bool = False, committing: Callable[[], None] | None = None) -> None:
    """Write atomically: to a temporary name beside ``out``, then rename over it; with ``csv``, the CSV beside
    it too (``.nc``: both or neither). ``committing`` is called once everything is written, before the
    first rename (:func:`wheelflat._util.io.write_atomic_many`)."""
    csv_item = (out.with_suffix(".csv"), lambda p: study_frame(ds).to_csv(p, float_format="%.9g"))
    if out.suffix == ".nc":
        write_atomic_many([(out, lambda p: ds.to_netcdf(p))] + [csv_item] * csv, committing=committing)
        return

    def before_rename() -> None:
        if csv:  # the CSV's rename is the first
            write_atomic_many([csv_item], committing=committing)
        elif committing is not None:
            committing()

    write_zarr(ds, out, before_rename=before_rename)


def write_zarr(
    ds: Any, out: Path, encoding: dict[str, Any] | None = None, before_rename: Callable[[], None] | None = None
) -> None:
    """Write ``ds`` as the Zarr store ``out`` whole or not at all: to a temporary name beside it, then renamed
    over the old one; ``before_rename`` is called once it is written, before the rename."""
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        # Ctrl-C is held while zarr writes (raised once it is done, and the store removed): dask's threads may
        # write its chunks, and would go on writing into the store removed on the way out
        with interrupts_deferred():
            ds.to_zarr(tmp, mode="w", zarr_format=2, consolidated=True, encoding=encoding or {})
        if before_rename is not None:
            before_rename()
    except BaseException as e:
        shutil.rmtree(tmp, ignore_errors=True)  # nothing half-written is left behind
        if isinstance(e, Exception):
            raise write_error(e, out) from None
        raise
    if out.exists():
        old = out.with_name(f".{out.name}.{os.getpid()}.old")
        os.replace(out, old)
        os.replace(tmp, out)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(tmp, out)


def stored_spec(out: Path) -> Any:
    """The sweep spec stored in the study file ``out``; a one-line error when the file cannot be read whole."""
    ds = open_study(out)
    try:
        ds.load()  # every variable read: a truncated file fails here, not later
        return json.loads(ds.attrs["sweep_spec_json"])
    except Exception as e:
        raise ParameterError(f"--out {out} cannot be read ({type(e).__name__}); add --force to rewrite it") from None
    finally:
        ds.close()


def open_study(path: str | Path) -> Any:
    """Open a study written by :func:`run_sweep`; refuse files that are not ours."""
    import xarray as xr

    p = Path(path)
    if not p.exists():
        raise ParameterError(f"{p}: no such file")
    try:
        ds = xr.open_zarr(p) if p.suffix == ".zarr" else xr.open_dataset(p)
    except Exception as e:
        raise ParameterError(f"{p}: cannot be read as netCDF/Zarr ({type(e).__name__})") from None
    if "sweep_spec_json" not in ds.attrs:
        ds.close()
        raise ParameterError(f"{p}: not a wheelflat study (no sweep_spec_json attribute)")
    return ds

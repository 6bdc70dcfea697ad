"""A run's tables as a spreadsheet reader wants them (issue 29): every series it made, the vehicle's, the fixed
points', the sensors' and the detector's, on one time index with readable headers that carry their SI units
(``contact_force_wheel_1 [N]``, ``rail_displacement at x = 0.3 m [m]``), for ``run --csv``; and with the metrics,
each wheel's and the parameters, the sheets of ``run --xlsx``."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import EnvironmentFault, ParameterError

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    import xarray as xr

#: the headers of the vehicle's series (the short names are the netCDF file's and the API's)
READABLE = {
    "Q": "contact_force", "dQ": "dynamic_force", "zc": "carbody_displacement", "zw": "wheel_displacement",
    "vc": "carbody_velocity", "vw": "wheel_velocity", "rail": "rail_displacement_under_wheel",
    "r": "flat_input", "friction": "suspension_friction_force", "elastic": "suspension_spring_force",
    "ac": "carbody_acceleration", "aw": "wheel_acceleration", "stuck": "suspension_locked",
    "pc": "carbody_pitch", "vp": "carbody_pitch_rate", "ap": "carbody_pitch_acceleration",
    "ac_axle": "carbody_acceleration_above_axle",
}  # fmt: skip
#: CF units as a header writes them
UNITS = {"m s-1": "m/s", "m s-2": "m/s^2", "rad s-1": "rad/s", "rad s-2": "rad/s^2", "1": "-"}
#: the rows a spreadsheet's sheet holds (Excel's limit)
XLSX_ROWS = 1_048_576


def _unit(cf: str) -> str:
    return UNITS.get(cf, cf)


def series_table(series: dict[str, np.ndarray], variables: dict[str, tuple[str, str]], names: list[str],
                 extra: xr.Dataset | None = None) -> pd.DataFrame:  # fmt: skip
    """Every series on the run's time ``t`` [s]: the vehicle's ``names`` (of ``variables``: long name, CF unit),
    a column per wheel where there are several, then each variable of ``extra`` (the instruments' dataset of
    :func:`wheelflat.outputs.instruments.read_instruments`) a column per point, crib or wheel; a sensor sampled
    at a lower rate (on ``t_signal``) is blank between its samples."""
    import pandas as pd

    t = np.asarray(series["t"])
    cols: dict[str, np.ndarray] = {}
    for n in names:
        values = np.asarray(series[n])
        unit = _unit(variables[n][1])
        for k, row in enumerate(values if values.ndim > 1 else [values]):
            wheel = "" if values.ndim == 1 else f"_wheel_{k + 1}"
            cols[f"{READABLE.get(n, n)}{wheel} [{unit}]"] = row
    if extra is not None:
        for name, var in extra.data_vars.items():
            time = "t" if "t" in var.dims else "t_signal" if "t_signal" in var.dims else None
            if time is None:
                continue
            unit = _unit(str(var.attrs.get("units", "")))
            other = [str(d) for d in var.dims if d != time]
            rows = [(f"{name} [{unit}]", var.values)] if not other else [
                (f"{name} at {_where(extra, other[0], i)} [{unit}]", var.isel({other[0]: i}).values)
                for i in range(var.sizes[other[0]])
            ]  # fmt: skip
            for header, values in rows:
                if time == "t":
                    cols[header] = np.asarray(values)
                else:
                    full = np.full(t.size, np.nan)
                    full[np.searchsorted(t, np.asarray(extra["t_signal"].values))] = values
                    cols[header] = full
    return pd.DataFrame(cols, index=pd.Index(t, name="t [s]"))


def _where(ds: xr.Dataset, dim: str, i: int) -> str:
    value = ds[dim].values[i] if dim in ds.coords else i + 1
    if dim == "x":
        return f"x = {float(value):g} m"
    if dim == "crib":
        return f"crib x = {float(value):g} m"
    return f"{dim} {value}"


def _flat(prefix: str, value: Any, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for k, v in value.items():
            _flat(f"{prefix}.{k}" if prefix else str(k), v, out)
    elif isinstance(value, list):
        out[prefix] = json.dumps(value)
    else:
        out[prefix] = value


def write_xlsx(path: Any, table: pd.DataFrame, document: dict[str, Any]) -> None:
    """The spreadsheet of a run at ``path``: sheets ``series`` (``table``), ``metrics`` (name, value, each
    wheel's beside), ``parameters`` (each flattened, ``wagon.carbody_mass``) and, where the run has them,
    ``points`` (the fixed points' largest readings) and ``wild`` (the detector's)."""
    import pandas as pd

    check_xlsx(len(table))
    metrics = {k: v for k, v in document.items() if not isinstance(v, dict | list)}
    sheet = pd.DataFrame({"metric": list(metrics), "value": list(metrics.values())})
    for k, wheel in enumerate(document.get("wheels", [])):
        sheet[f"wheel {k + 1}"] = [wheel.get(m) for m in metrics]
    params: dict[str, Any] = {}
    _flat("", document.get("parameters", {}), params)
    with pd.ExcelWriter(path, engine="openpyxl") as writer:
        table.to_excel(writer, sheet_name="series")
        sheet.to_excel(writer, sheet_name="metrics", index=False)
        pd.DataFrame({"parameter": list(params), "value": list(params.values())}).to_excel(
            writer, sheet_name="parameters", index=False
        )
        if document.get("points"):
            pd.DataFrame(document["points"]).to_excel(writer, sheet_name="points", index=False)
        if document.get("wild"):
            wild = [dict(w, wheel=k + 1) for k, w in enumerate(document["wild"]["wheels"])]
            pd.DataFrame(wild).to_excel(writer, sheet_name="wild", index=False)


def check_xlsx(rows: int | None = None) -> None:
    """Refuse (one line) a spreadsheet that cannot be written: openpyxl missing (the optional group ``xlsx``),
    or more rows than a sheet holds."""
    try:
        import openpyxl  # noqa: F401
    except ImportError:
        raise EnvironmentFault(
            "--xlsx writes with openpyxl, which is not installed: pip install 'wheelflat[xlsx]'"
        ) from None
    if rows is not None and rows + 1 > XLSX_ROWS:
        raise ParameterError(
            f"--xlsx: the run has {rows:,} time steps, more than a spreadsheet's {XLSX_ROWS - 1:,} rows; write "
            "--csv, or a shorter window (--revolutions) or a coarser --dt"
        )

"""Measured wheel profiles from CSV files (issue 14): the tread's depth below the nominal circle around the wheel.

The file has one header line naming two columns with their units in brackets, then one sample per line;
lines starting with ``#`` are comments::

    # wheel 3, axle 2, measured 2026-11-02
    angle [deg], depth [mm]
    0, 0
    0.5, 0
    ...
    359.5, 0

* the first column is ``angle`` (``deg`` or ``rad``), the wheel's rotation from the point in contact at the
  start, or ``position`` (``mm`` or ``m``), the distance along the circumference from it;
* the second is ``depth`` (``mm``, ``um`` or ``m``), the material missing below the nominal circle (positive
  into the wheel), or ``deviation`` (same units), the radius minus the nominal one (negative into the wheel),
  as out-of-roundness gauges report it.

The samples must go once around the wheel (closed: the last within four spacings of a full turn, or at the
full turn with the first's depth), increase, be finite, lie in [0, 5] mm deep, have depth 0 at the start and
no jump steeper than :data:`wheelflat.params.geometry.MAX_PROFILE_SLOPE`. The tread is linear between samples;
nothing is smoothed.
"""

from __future__ import annotations

import csv
import hashlib
import math
import re
from pathlib import Path

import numpy as np

from ..errors import EnvironmentFault, ParameterError
from ..params.parameters import FlatInput, ProfileFlat

_ANGLE_UNITS = {"deg": math.pi / 180, "rad": 1.0}
#: the units a column of positions [m] or of depths [m] may be given in, with their factors to SI (the wheel's
#: and the rail's files alike)
POSITION_UNITS = {"mm": 1e-3, "m": 1.0}
DEPTH_UNITS = {"mm": 1e-3, "um": 1e-6, "µm": 1e-6, "m": 1.0}
_HEADER = re.compile(r"^\s*([A-Za-z_]+)\s*\[\s*([^\]]+?)\s*\]\s*$")


def _column(text: str, where: str) -> tuple[str, str]:
    m = _HEADER.match(text)
    if not m:
        raise ParameterError(
            f"{where}: the header {text.strip()!r} is not 'NAME [UNIT]' (e.g. 'angle [deg]', 'depth [mm]')"
        )
    return m.group(1).lower(), m.group(2)


def read_columns(path: str | Path, first: dict[str, dict[str, float]], second: dict[str, dict[str, float]],
                 ) -> tuple[Path, tuple[str, np.ndarray], tuple[str, np.ndarray], str]:  # fmt: skip
    """Read a two-column CSV file with a ``NAME [UNIT]`` header: the path, each column's name and values in SI
    (``first`` and ``second`` map the names each column may have to their units and factors), and the SHA-256
    of the file's bytes."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise ParameterError(f"{p}: no such file") from None
    except OSError as e:
        raise EnvironmentFault(f"{p}: cannot be read ({e.strerror or e})") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ParameterError(f"{p}: not a text (UTF-8) CSV file") from None
    lines = [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")]
    rows = list(csv.reader(lines))

    def expected(names: dict[str, dict[str, float]]) -> str:
        return " or ".join(f"'{n} [{'|'.join(u)}]'" for n, u in names.items())

    if len(rows) < 2 or len(rows[0]) != 2:
        raise ParameterError(f"{p}: expected a header of two columns ({expected(first)}, {expected(second)}) and "
                             "samples below it")  # fmt: skip
    columns = []
    for text_, names in zip(rows[0], (first, second), strict=True):
        name, unit = _column(text_, str(p))
        if name not in names or unit not in names[name]:
            raise ParameterError(f"{p}: the column {text_.strip()!r} is not {expected(names)}")
        columns.append((name, names[name][unit]))
    values = np.empty((len(rows) - 1, 2))
    for k, row in enumerate(rows[1:]):
        try:
            if len(row) != 2:
                raise ValueError
            values[k] = float(row[0]), float(row[1])
        except ValueError:
            raise ParameterError(f"{p}: sample {k + 1}, {','.join(row)!r}, is not two numbers") from None
    (n1, f1), (n2, f2) = columns
    return p, (n1, values[:, 0] * f1), (n2, values[:, 1] * f2), hashlib.sha256(data).hexdigest()


def read_profile(path: str | Path, wheel_radius: float, input: FlatInput = "trajectory") -> ProfileFlat:
    """The measured profile in the CSV file ``path`` as a :class:`wheelflat.params.parameters.ProfileFlat`.

    Parameters
    ----------
    path : the file (see the module's documentation for its form)
    wheel_radius : the wheel's nominal radius R [m], to read positions along the circumference as angles
    input : ``"trajectory"`` (the wheel centre's path) or ``"raw"``
    """
    try:
        p, (xname, x), (yname, y), digest = read_columns(
            path,
            {"angle": _ANGLE_UNITS, "position": POSITION_UNITS},
            {"depth": DEPTH_UNITS, "deviation": DEPTH_UNITS},
        )
    except ParameterError as e:
        raise ParameterError(f"flat profile {e}") from None
    angle = x / wheel_radius if xname == "position" else x
    depth = -y if yname == "deviation" else y
    if xname == "position" and np.all(np.isfinite(angle)) and angle[-1] > 2 * math.pi + 1e-9:
        raise ParameterError(
            f"flat profile {p}: the positions run to {x[-1]:g} m, beyond the wheel's circumference "
            f"{2 * math.pi * wheel_radius:.6g} m (R = {wheel_radius * 1e3:g} mm)"
        )
    if angle.size >= 2 and np.isclose(angle[-1], 2 * math.pi, rtol=0, atol=1e-9):  # closed at the full turn
        if depth[-1] != depth[0]:
            raise ParameterError(
                f"flat profile {p}: it is not closed around the wheel: the depth at the full turn, "
                f"{depth[-1] * 1e3:g} mm, differs from the start's, {depth[0] * 1e3:g} mm"
            )
        angle, depth = angle[:-1], depth[:-1]
    try:
        return ProfileFlat(angles=tuple(angle), depths=tuple(depth), input=input, source=p.name,
                           file_sha256=digest)  # fmt: skip
    except ParameterError as e:
        raise ParameterError(f"{p}: {e}") from None

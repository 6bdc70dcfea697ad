"""One name per quantity: the model parameters with their symbol, unit and meaning.

Every place that names a parameter (``--set`` and TOML files, the dataset units of a study, ``wheelflat
presets``, the unit-tagged values ``"1120 MN/m"``) reads it from :data:`PARAMETERS`; imports nothing heavy.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .params import ParameterError


@dataclass(frozen=True)
class Parameter:
    """A scalar model parameter.

    Attributes
    ----------
    group : ``wagon``, ``track`` or ``contact``
    field : field name of the group's dataclass
    alias : short name accepted by ``--set`` (the paper's symbol)
    unit : SI unit as written in messages and help texts
    cf_unit : the unit in UDUNITS form, for the datasets' ``units`` attributes
    meaning : what it is, with the per-metre reading of the track's values
    """

    group: str
    field: str
    alias: str
    unit: str
    cf_unit: str
    meaning: str

    @property
    def name(self) -> str:
        return f"{self.group}.{self.field}"


_TABLE = [
    ("wagon", "carbody_mass", "Mc", "kg", "kg", "1/4 of the carbody, carried by the modelled wheel"),
    ("wagon", "wheel_mass", "Mw", "kg", "kg", "1/2 of the wheelset"),
    ("wagon", "wheel_radius", "R", "m", "m", "nominal rolling radius"),
    ("wagon", "suspension_stiffness", "k", "N/m", "N m-1", "suspension spring, per wheel"),
    ("wagon", "friction_static", "mu_s", "-", "1", "static coefficient of the suspension dry friction"),
    ("wagon", "friction_kinetic", "mu_c", "-", "1", "kinetic coefficient of the suspension dry friction"),
    ("wagon", "gravity", "g", "m/s^2", "m s-2", "acceleration of gravity"),
    ("track", "rail_modulus", "E", "Pa", "Pa", "Young's modulus of the rail steel"),
    ("track", "rail_inertia", "I", "m^4", "m4", "second moment of area of one rail"),
    ("track", "rail_mass", "m", "kg/m", "kg m-1", "rail mass per metre of rail"),
    ("track", "pad_stiffness", "kp", "N/m^2", "N m-2", "rail-pad stiffness per metre of rail (N/m per m)"),
    ("track", "pad_damping", "cp", "N s/m^2", "N s m-2", "rail-pad damping per metre of rail"),
    ("track", "sleeper_mass", "ms", "kg/m", "kg m-1", "sleeper mass per metre of rail (half sleeper / spacing)"),
    ("track", "ballast_stiffness", "kb", "N/m^2", "N m-2", "ballast stiffness per metre of rail (N/m per m)"),
    ("track", "ballast_damping", "cb", "N s/m^2", "N s m-2", "ballast damping per metre of rail"),
    ("contact", "hertz_constant", "CH", "N/m^1.5", "N m-1.5", "Hertz constant, Q = CH delta^(3/2) (Eq. 10)"),
    ("contact", "stiffness", "kH", "N/m", "N m-1", "linear contact stiffness, overrides Eqs. (9)-(10)"),
]

#: canonical name ``group.field`` -> :class:`Parameter`
PARAMETERS: dict[str, Parameter] = {f"{g}.{f}": Parameter(g, f, a, u, cf, m) for g, f, a, u, cf, m in _TABLE}
GROUPS = ("wagon", "track", "contact")


def lookup(name: str) -> Parameter:
    """``wagon.k`` or ``wagon.suspension_stiffness`` -> its :class:`Parameter`; raise for an unknown name."""
    group, _, field = name.strip().partition(".")
    if group not in GROUPS or not field:
        raise ParameterError(f"unknown parameter {name!r}: use GROUP.NAME with GROUP one of {', '.join(GROUPS)}")
    for p in PARAMETERS.values():
        if p.group == group and field in (p.field, p.alias):
            return p
    known = ", ".join(f"{p.field} ({p.alias})" for p in PARAMETERS.values() if p.group == group)
    raise ParameterError(f"unknown parameter {name!r}; {group} has {known}")


_PREFIXES = {"G": 1e9, "M": 1e6, "k": 1e3, "c": 1e-2, "m": 1e-3, "u": 1e-6}
_VALUE_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S.*?)?\s*$")


def unit_factor(given: str, unit: str) -> float | None:
    """Factor from ``given`` to the SI ``unit`` when ``given`` is ``unit`` with an SI prefix on its first
    symbol (``MN/m`` -> ``N/m``: 1e6; ``mm`` -> ``m``: 1e-3; ``cm^4`` -> ``m^4``: 1e-8; ``GPa`` -> ``Pa``),
    else None."""
    g = given.replace(" ", "")
    u = unit.replace(" ", "")
    if g == u:
        return 1.0
    if unit == "kg" and g == "t":
        return 1e3
    if len(g) > 1 and g[0] in _PREFIXES and g[1:] == u:
        power = re.match(r"^[A-Za-z]+\^([0-9.]+)", u)
        return float(_PREFIXES[g[0]] ** (float(power.group(1)) if power else 1.0))
    return None


def parse_quantity(name: str, value: object, unit: str) -> float:
    """A number [unit], from a number or a string with an optional unit: ``"1120 MN/m"`` -> 1.12e9.

    A unit that is not ``unit`` with an SI prefix is refused, naming the parameter and its unit.
    """
    if isinstance(value, bool):
        raise ParameterError(f"{name} = {value!r} is not a number (expected {unit})")
    if isinstance(value, int | float):
        return float(value)
    if not isinstance(value, str):
        raise ParameterError(f"{name} = {value!r} is not a number (expected {unit})")
    m = _VALUE_UNIT.match(value)
    if m is None:
        try:
            v = float(value)  # nan, inf: refused by the range checks with their own message
        except ValueError:
            raise ParameterError(f"{name} = {value!r} is not a number (expected {unit})") from None
        return v
    number, given = float(m.group(1)), m.group(2)
    if not given:
        return number
    factor = unit_factor(given, unit)
    if factor is None:
        raise ParameterError(
            f"{name} = {value!r}: unit {given!r} is not {unit} nor {unit} with an SI prefix (G M k c m u)"
        )
    out = number * factor
    return float(f"{out:.15g}") if math.isfinite(out) else out  # 1120 * 1e6 without binary noise

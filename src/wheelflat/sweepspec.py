"""Sweep specifications: which parameters take which values, from the command line or a TOML file.

Values are given as comma-separated lists (``10,40,120``) or inclusive ranges ``start:stop:step``
(``10:120:10``). The basic axes speak the CLI's units (speed km/h, flat sizes mm); ``--set`` takes any
scalar model parameter by name, in SI units (``wagon.k=2.0e6,2.57e6``).
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from . import presets
from .params import Contact, ParameterError, SolverSettings, Track, Wagon

#: basic axes: name -> (long name, unit)
BASIC_AXES: dict[str, tuple[str, str]] = {
    "wagon": ("wagon preset", ""),
    "speed": ("running speed", "km/h"),
    "flat_depth": ("flat depth e", "mm"),
    "flat_length": ("flat length 2l", "mm"),
    "contact": ("contact law", ""),
}

#: short names accepted by --set, per group
ALIASES: dict[str, dict[str, str]] = {
    "wagon": {
        "Mc": "carbody_mass",
        "Mw": "wheel_mass",
        "R": "wheel_radius",
        "k": "suspension_stiffness",
        "mu_s": "friction_static",
        "mu_c": "friction_kinetic",
        "g": "gravity",
    },
    "track": {
        "E": "rail_modulus",
        "I": "rail_inertia",
        "m": "rail_mass",
        "kp": "pad_stiffness",
        "cp": "pad_damping",
        "ms": "sleeper_mass",
        "kb": "ballast_stiffness",
        "cb": "ballast_damping",
    },
    "contact": {"CH": "hertz_constant", "kH": "stiffness"},
}
GROUPS: dict[str, type] = {"wagon": Wagon, "track": Track, "contact": Contact}
NOT_SCALAR = {"name", "source", "law"}


def canonical_parameter(name: str) -> str:
    """``wagon.k`` -> ``wagon.suspension_stiffness``; raise for an unknown name."""
    group, _, field_name = name.partition(".")
    if group not in GROUPS or not field_name:
        raise ParameterError(f"unknown sweep parameter {name!r}: use GROUP.NAME with GROUP one of {', '.join(GROUPS)}")
    field_name = ALIASES[group].get(field_name, field_name)
    known = [f.name for f in fields(GROUPS[group]) if f.name not in NOT_SCALAR]
    if field_name not in known:
        raise ParameterError(f"unknown sweep parameter {name!r}; {group} has {', '.join(known)}")
    return f"{group}.{field_name}"


def parse_values(name: str, text: str | list[Any] | float | int) -> list[Any]:
    """Values of one axis from ``a,b,c``, ``start:stop:step`` (inclusive), a list or a scalar."""
    if isinstance(text, list):
        values: list[Any] = list(text)
    elif isinstance(text, int | float):
        values = [text]
    else:
        text = text.strip()
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ParameterError(f"--{name} = {text!r}: a range is start:stop:step")
            try:
                start, stop, step = (float(p) for p in parts)
            except ValueError:
                raise ParameterError(f"--{name} = {text!r}: start, stop and step must be numbers") from None
            if step == 0 or not math.isfinite(step):
                raise ParameterError(f"--{name} = {text!r}: the step must be a finite non-zero number")
            if (stop - start) * step < 0:
                raise ParameterError(f"--{name} = {text!r}: the step {step:g} goes away from the stop {stop:g}")
            n = int(math.floor((stop - start) / step + 1e-9)) + 1
            values = [round(start + i * step, 12) for i in range(n)]
        else:
            values = [v.strip() for v in text.split(",") if v.strip()]
    if not values:
        raise ParameterError(f"--{name} = {text!r} gives no values")
    if name in ("wagon", "contact"):
        return [str(v) for v in values]
    out = []
    for v in values:
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise ParameterError(f"--{name}: {v!r} is not a number") from None
        if not math.isfinite(x):
            raise ParameterError(f"--{name}: {v!r} is not finite")
        out.append(x)
    if len(set(out)) != len(out):
        raise ParameterError(f"--{name}: repeated values in {text!r}")
    return out


@dataclass(frozen=True)
class SweepSpec:
    """A cartesian product of axes over base parameters.

    Attributes
    ----------
    axes : name -> values, in order; basic axes (:data:`BASIC_AXES`, CLI units) then set parameters (SI)
    track : track preset name
    settings : solver settings for every case
    """

    axes: dict[str, list[Any]]
    track: str = "ballasted-concrete"
    settings: SolverSettings = SolverSettings()

    def __post_init__(self) -> None:
        for w in self.axes["wagon"]:
            presets.wagon(w)
        presets.track(self.track)
        for law in self.axes["contact"]:
            Contact(law=law)
        for name in self.axes:
            if name not in BASIC_AXES:
                canonical_parameter(name)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(v) for v in self.axes.values())

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    def cases(self) -> list[dict[str, Any]]:
        """Every case as {axis: value}, in row-major order of the axes."""
        names = list(self.axes)
        return [dict(zip(names, combo, strict=True)) for combo in itertools.product(*self.axes.values())]

    def to_dict(self) -> dict[str, Any]:
        return {"axes": self.axes, "track": self.track, "settings": self.settings.to_dict()}


DEFAULTS: dict[str, list[Any]] = {
    "wagon": ["esx-loaded"],
    "speed": [120.0],
    "flat_depth": [0.2],
    "flat_length": [60.0],
    "contact": ["linear"],
}


def build_spec(
    *,
    spec_file: Path | None = None,
    options: dict[str, str | None] | None = None,
    sets: list[str] | None = None,
    track: str | None = None,
    settings: dict[str, Any] | None = None,
) -> SweepSpec:
    """Combine a TOML sweep file with command-line options (options win).

    The file has a ``[sweep]`` table with the basic axes as lists or range strings, an optional
    ``[sweep.set]`` table of ``"group.name" = [values]``, optional ``track = "preset"`` and a ``[solver]``
    table of :class:`SolverSettings` fields.
    """
    doc: dict[str, Any] = {}
    if spec_file is not None:
        try:
            doc = tomllib.loads(Path(spec_file).read_text())
        except OSError as e:
            raise ParameterError(f"--spec {spec_file}: cannot read it ({e.strerror})") from None
        except tomllib.TOMLDecodeError as e:
            raise ParameterError(f"--spec {spec_file}: not valid TOML ({e})") from None
    sweep = dict(doc.get("sweep", {}))
    file_sets = dict(sweep.pop("set", {}))
    unknown = set(sweep) - set(BASIC_AXES)
    if unknown:
        raise ParameterError(f"--spec {spec_file}: unknown sweep keys {sorted(unknown)}; known {list(BASIC_AXES)}")
    axes: dict[str, list[Any]] = {}
    for name in BASIC_AXES:
        given = (options or {}).get(name)
        raw = given if given is not None else sweep.get(name, DEFAULTS[name])
        axes[name] = parse_values(name, raw)
    for name, raw in file_sets.items():
        axes[canonical_parameter(name)] = parse_values(name, raw)
    for item in sets or []:
        name, eq, raw = item.partition("=")
        if not eq:
            raise ParameterError(f"--set {item!r}: expected NAME=VALUES, e.g. wagon.k=2.0e6,2.57e6")
        axes[canonical_parameter(name.strip())] = parse_values(name.strip(), raw)
    solver = {**doc.get("solver", {}), **(settings or {})}
    try:
        s = SolverSettings(**solver)
    except TypeError as e:
        raise ParameterError(f"solver settings: {e}") from None
    return SweepSpec(axes=axes, track=track or doc.get("track", "ballasted-concrete"), settings=s)

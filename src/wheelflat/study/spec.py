"""Sweep specifications: which parameters take which values, from the command line or a TOML file.

Values are given as comma-separated lists (``10,40,120``) or inclusive ranges ``start:stop:step``
(``10:120:10``). The basic axes speak the CLI's units (speed km/h, flat sizes mm); ``--set`` takes any
scalar model parameter by name, in SI units (``wagon.k=2.0e6,2.57e6``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..params import presets
from ..params.files import Parameters, parse_tables, range_values, read_toml, speed_values
from ..params.parameters import (
    DEFAULT_CONTACT_LAW,
    RAIL_BEAMS,
    SUPPORTS,
    SUSPENSION_LAWS,
    Contact,
    ParameterError,
    SolverSettings,
    parse_sleeper_fault,
)
from ..params.registry import lookup, parse_quantity

#: basic axes: name -> (long name, unit)
BASIC_AXES: dict[str, tuple[str, str]] = {
    "wagon": ("wagon preset", ""),
    "speed": ("running speed", "km/h"),
    "flat_depth": ("flat depth e", "mm"),
    "flat_length": ("flat length 2l", "mm"),
    "contact": ("contact law", ""),
}

#: axes a study has only where they are given (its dataset keeps the dimensions it had without them)
OPTIONAL_AXES: dict[str, tuple[str, str]] = {
    "flat_shape": ("flat shape (cosine, new, rounded)", ""),
    "flat_input": ("what the flat feeds the contact (raw, trajectory)", ""),
    "flat": ("flat case: its shape and sizes [mm]", ""),
    "track": ("track preset", ""),
}
#: every named axis (not a --set parameter): its long name and unit
NAMED_AXES = BASIC_AXES | OPTIONAL_AXES
#: the axes whose values are names, not numbers
NAME_AXES = ("wagon", "contact", "flat_shape", "flat_input", "flat", "track")
#: the keys of a flat case (``--flats "new:length=60"``), each with its unit: sizes in mm, the input by name
FLAT_CASE_KEYS = {"depth": "mm", "length": "mm", "new_length": "mm", "input": ""}
#: the keys each shape of a flat case takes, the first ones needed
FLAT_CASE_SHAPES = {"cosine": (("depth", "length"), ("input",)), "new": (("length",), ("input",)),
                    "rounded": (("length",), ("depth", "new_length", "input"))}  # fmt: skip
#: the shapes a study sweeps (a measured profile is one wheel, not a size to sweep)
SWEPT_SHAPES = ("cosine", "new", "rounded")

NOT_SCALAR = {"name", "source", "law"}


def flat_case(text: str | dict[str, Any]) -> dict[str, Any]:
    """One case of a study's flat axis from ``SHAPE:key=value,...`` (``cosine:depth=0.2,length=60``,
    ``new:length=60``, ``rounded:depth=0.9,length=100`` or ``rounded:new_length=60,length=100``, the worn flat
    keeping the new one's depth; ``input=raw|trajectory`` on any) or a ``[[sweep.flats]]`` table of the same
    keys and ``shape``: its canonical form, ``{"shape": ..., key: value}``, sizes in mm. A key unknown to the
    shape, repeated, missing, empty, or a size not a positive number is refused in one line."""
    where = f"--flats {text!r}"
    if isinstance(text, dict):
        items = dict(text)
        shape = items.pop("shape", None)
        pairs = [(str(k), v) for k, v in items.items()]
    else:
        shape, colon, rest = str(text).strip().partition(":")
        pairs = []
        for part in rest.split(",") if colon else []:
            key, eq, value = part.partition("=")
            if not eq or not key.strip() or not value.strip():
                raise ParameterError(f"{where}: {part!r} is not KEY=VALUE (keys: {', '.join(FLAT_CASE_KEYS)})")
            pairs.append((key.strip(), value.strip()))
    if shape not in FLAT_CASE_SHAPES:
        raise ParameterError(f"{where}: the shape {shape!r} is not one of {', '.join(FLAT_CASE_SHAPES)}")
    needed, optional = FLAT_CASE_SHAPES[shape]
    case: dict[str, Any] = {"shape": shape}
    for key, value in pairs:
        if key in case:
            raise ParameterError(f"{where}: {key} is given twice")
        if key not in needed + optional:
            raise ParameterError(f"{where}: a {shape} flat takes {', '.join(needed + optional)}, not {key!r}")
        if key == "input":
            if value not in ("raw", "trajectory"):
                raise ParameterError(f"{where}: input = {value!r} is not one of raw, trajectory")
            case[key] = value
            continue
        if isinstance(value, str) and "_" in value:  # float() would read 1_20 as 120
            raise ParameterError(f"{where}: {key} = {value!r}: write the number without '_'")
        try:
            if isinstance(value, str) and any(c.isalpha() for c in value):  # with its unit: "6 cm", "600 um"
                number = parse_quantity(f"flat {key}", value, "m") * 1e3
            else:  # a plain number is in mm
                number = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"{where}: {key} = {value!r} is not a number of mm") from None
        if not (math.isfinite(number) and number > 0):
            raise ParameterError(f"{where}: {key} = {value!r} mm: a size is a number above 0")
        case[key] = number
    missing = [k for k in needed if k not in case]
    if shape == "rounded" and ("depth" in case) == ("new_length" in case):
        missing.append("depth or new_length (one of them)")
    if missing:
        raise ParameterError(f"{where}: a {shape} flat needs {', '.join(missing)}")
    return case


def flat_case_name(case: dict[str, Any]) -> str:
    """A flat case's label, its canonical string: ``new:length=60``."""
    keys = [k for k in FLAT_CASE_KEYS if k in case]
    return f"{case['shape']}:" + ",".join(f"{k}={case[k]:g}" if k != "input" else f"{k}={case[k]}" for k in keys)


def canonical_parameter(name: str) -> str:
    """``wagon.k`` -> ``wagon.suspension_stiffness``; raise for an unknown name."""
    try:
        return lookup(name).name
    except ParameterError as e:
        raise ParameterError(str(e).replace("unknown parameter", "unknown sweep parameter", 1)) from None


#: most values one axis may have (a range with a slipped step would otherwise build a list for minutes)
MAX_AXIS_VALUES = 100_000


def parse_values(name: str, text: str | list[Any] | float | int) -> list[Any]:
    """Values of one axis from ``a,b,c``, ``start:stop:step`` (inclusive), a list or a scalar; the speeds also
    from ``start:stop`` (step 10 km/h) and with their unit (:func:`wheelflat.params.files.speed_values`).

    A value of another type (a boolean, a table, a date, a list inside the list) is refused, and so is an axis
    of more than :data:`MAX_AXIS_VALUES` values, before its list is built.
    """
    if isinstance(text, list):
        values: list[Any] = list(text)
        ok = (int, float, str, dict) if name == "flat" else (int, float, str)
        bad = [v for v in values if isinstance(v, bool) or not isinstance(v, ok)]
        if bad:
            raise ParameterError(f"--{name}: {bad[0]!r} ({type(bad[0]).__name__}) is not a number or a name")
    elif isinstance(text, bool) or not isinstance(text, int | float | str):
        raise ParameterError(
            f"--{name} = {text!r} ({type(text).__name__}): give a list [a, b], a range 'start:stop:step' or a number"
        )
    elif isinstance(text, int | float):
        values = [text]
    elif name == "speed":  # the speeds' grammar, every command's (params.files.speed_values)
        values = speed_values(text, f"--{name}", most=MAX_AXIS_VALUES)
    else:
        text = text.strip()
        if ":" in text:
            values = range_values(f"--{name}", text, text.split(":"), MAX_AXIS_VALUES)
        else:
            values = [v.strip() for v in text.split(",") if v.strip()]
    if not values:
        raise ParameterError(f"--{name} = {text!r} gives no values")
    if len(values) > MAX_AXIS_VALUES:
        raise ParameterError(f"--{name}: {len(values):,} values, more than {MAX_AXIS_VALUES:,} an axis may have")
    if name == "flat":  # flat cases: each its own shape and sizes, their labels canonical
        names = [flat_case_name(flat_case(v)) for v in values]
        if len(set(names)) != len(names):
            raise ParameterError(f"--flats: the same flat case twice in {names}")
        return names
    if name in NAME_AXES:
        names = [str(v) for v in values]
        allowed = {"flat_shape": SWEPT_SHAPES, "flat_input": ("raw", "trajectory")}.get(name)
        bad = [v for v in names if allowed is not None and v not in allowed]
        if bad:
            raise ParameterError(f"--{name.replace('_', '-')} = {bad[0]!r} is not one of {', '.join(allowed or ())}")
        if len(set(names)) != len(names):
            raise ParameterError(f"--{name.replace('_', '-')}: repeated values in {text!r}")
        return names
    unit = None if name in NAMED_AXES else lookup(canonical_parameter(name)).unit  # values may carry units
    out = []
    for v in values:
        try:
            if (
                unit is None
                and name in ("flat_depth", "flat_length")
                and isinstance(v, str)
                and any(c.isalpha() for c in v)
            ):  # a size with its unit: '400 um', '6 cm' [mm]
                option = "--" + name.replace("_", "-")
                x = float(f"{parse_quantity(option, v, 'm') * 1e3:.15g}")
            else:
                x = parse_quantity(name, v, unit) if unit is not None else float(v)
        except ParameterError:
            raise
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
    track : track preset name of every case; where the study has a ``track`` axis (several tracks: issue 32's
        fleets), its first
    settings : solver settings for every case
    base : fixed changes of every case, ``group.field`` -> value (SI; a parameter file's tables), applied
        to the presets before the axes' values
    """

    axes: dict[str, list[Any]]
    track: str = "ballasted-concrete"
    settings: SolverSettings = SolverSettings()
    base: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for w in self.axes["wagon"]:
            presets.wagon(w)
        presets.track(self.track)
        for t in self.axes.get("track", ()):
            presets.track(t)
        if "track" in self.axes and self.axes["track"][0] != self.track:
            raise ParameterError(
                f"a study's track {self.track!r} is not the first of its track axis {self.axes['track']}"
            )
        for law in self.axes["contact"]:
            Contact(law=law)
        for name in self.axes:
            if name not in NAMED_AXES:
                canonical_parameter(name)
        if "flat" in self.axes:
            clash = [f"--{n.replace('_', '-')}" for n in ("flat_shape", "flat_depth", "flat_length")
                     if n in self.axes and (n == "flat_shape" or self.axes[n] != DEFAULTS[n])]  # fmt: skip
            if clash:
                raise ParameterError(
                    f"--flats names each flat's shape and sizes: it does not go with {', '.join(clash)}"
                )
        if "new" in self.axes.get("flat_shape", ()) and len(self.axes["flat_depth"]) > 1:
            raise ParameterError(
                "--flat-depth with --flat-shape new: a new flat's depth follows from its length (the chord's "
                "sagitta); study the depths of the other shapes in a study of their own"
            )
        for name, value in self.base.items():
            group, _, fld = name.partition(".")
            if name == "wagon.suspension":
                if value not in SUSPENSION_LAWS:
                    raise ParameterError(f"wagon.suspension = {value!r} is not one of {', '.join(SUSPENSION_LAWS)}")
            elif name == "track.rail_beam":
                if value not in RAIL_BEAMS:
                    raise ParameterError(f"track.rail_beam = {value!r} is not one of {', '.join(RAIL_BEAMS)}")
            elif name == "track.support":
                if value not in SUPPORTS:
                    raise ParameterError(f"track.support = {value!r} is not one of {', '.join(SUPPORTS)}")
            elif name == "track.sleeper_faults":
                for fault in value:
                    parse_sleeper_fault(fault)  # the track checks them against its sleepers
            elif fld not in ("name", "source"):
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
        return {"axes": self.axes, "track": self.track, "settings": self.settings.to_dict(), "base": self.base}


DEFAULTS: dict[str, list[Any]] = {
    "wagon": ["esx-loaded"],
    "speed": [120.0],
    "flat_depth": [0.2],
    "flat_length": [60.0],
    "contact": [DEFAULT_CONTACT_LAW],
}


def build_spec(
    *,
    spec_file: Path | None = None,
    options: dict[str, str | list[str] | None] | None = None,
    sets: list[str] | None = None,
    track: str | None = None,
    settings: dict[str, Any] | None = None,
    suspension: str | None = None,
    rail_beam: str | None = None,
    support: str | None = None,
) -> SweepSpec:
    """Combine a TOML sweep file with command-line options (options win).

    The file is a parameter file (:mod:`wheelflat.params.files`: ``[wagon]``, ``[track]``, ``[contact]``,
    ``[solver]``, whose values are fixed for every case) plus a ``[sweep]`` table with the basic axes as
    lists or range strings and an optional ``[sweep.set]`` table of ``"group.name" = [values]``. A key in
    the wrong place, or in none, is an error naming it and where it belongs. ``suspension`` (the friction
    element's law for every case, as ``[wagon] suspension``) is fixed, not an axis: the link law needs its
    series stiffness, which the paper's rigid element refuses, so the two laws are studied separately.
    ``rail_beam`` (the rail's beam theory, as ``[track] rail_beam``) and ``support`` (continuous or discrete, as
    ``[track] support``) are fixed likewise.
    """
    doc = read_toml(spec_file) if spec_file is not None else {}
    source = f"--spec {spec_file}"
    base: Parameters = parse_tables(doc, source, allow={"sweep"})
    sweep = doc.get("sweep", {})
    if not isinstance(sweep, dict):
        raise ParameterError(f"{source}: sweep must be a table [sweep], not {type(sweep).__name__}")
    sweep = dict(sweep)
    file_sets = sweep.pop("set", {})
    if not isinstance(file_sets, dict):
        raise ParameterError(f'{source}: [sweep] set must be a table [sweep.set] of "group.name" = [values]')
    for key in sweep:
        if key not in NAMED_AXES and key != "flats" or key == "flat":
            hint = f"known: {', '.join(k if k != 'flat' else 'flats' for k in NAMED_AXES)}"
            try:
                p = lookup(key) if "." in key else None
            except ParameterError:
                p = None
            if p is not None:
                hint = f'a parameter axis goes in [sweep.set] as "{p.name}" = [values]'
            raise ParameterError(f"{source}: unknown key {key!r} in [sweep]; {hint}")
    options = dict(options or {})
    if track is not None and "," in track:  # several tracks: an axis (a fleet's study over its lines)
        options["track"], track = track, None
    # within the file, a value given twice is an error; the command line wins over the file, as everywhere
    if base.presets["wagon"] and "wagon" in sweep:
        raise ParameterError(f"{source}: the wagon is given twice, by [wagon] preset and by [sweep] wagon")
    if base.presets["track"] and "track" in sweep:
        raise ParameterError(f"{source}: the track is given twice, by [track] preset and by [sweep] track")
    if base.law and "contact" in sweep:
        raise ParameterError(f"{source}: the contact law is given twice, by [contact] law and by [sweep] contact")
    defaults = DEFAULTS | {
        k: [v] for k, v in (("wagon", base.presets["wagon"]), ("contact", base.law)) if v is not None
    }
    axes: dict[str, list[Any]] = {}
    for name in BASIC_AXES:
        given = options.get(name)
        raw = given if given is not None else sweep.get(name, defaults[name])
        axes[name] = parse_values(name, raw)
    for name in OPTIONAL_AXES:
        given = options.get(name)
        key = "flats" if name == "flat" else name  # [[sweep.flats]]: a table each
        if given is not None or key in sweep:
            axes[name] = parse_values(name, given if given is not None else sweep[key])
    if not isinstance(file_sets, dict) or any(isinstance(v, dict) for v in file_sets.values()):
        raise ParameterError(f'{source}: [sweep.set] takes "group.name" = [values], not tables')
    for where, pairs in (
        (f"{source} [sweep.set]", list(file_sets.items())),
        ("--set", [(i.partition("=")[0].strip(), i) for i in sets or []]),
    ):
        seen: dict[str, str] = {}
        for name, raw in pairs:
            if where == "--set":
                item = raw
                _, eq, raw = item.partition("=")
                if not eq:
                    raise ParameterError(f"--set {item!r}: expected NAME=VALUES, e.g. wagon.k=2.0e6,2.57e6")
            canonical = canonical_parameter(name)
            if canonical in seen:
                raise ParameterError(f"{where}: {canonical} is given twice, as {seen[canonical]} and as {name}")
            seen[canonical] = name
            axes[canonical] = parse_values(name, raw)  # the command line's --set wins over the file's
    fixed = {f"{g}.{k}": v for g, ch in base.changes.items() for k, v in ch.items()}
    if suspension is not None:  # the command line wins over the file's [wagon] suspension
        fixed["wagon.suspension"] = suspension
    if rail_beam is not None:  # and over its [track] rail_beam
        fixed["track.rail_beam"] = rail_beam
    if support is not None:  # and its [track] support
        fixed["track.support"] = support
    if "contact.stiffness" in axes or "contact.stiffness" in fixed:
        law_given = options.get("contact") is not None or "contact" in sweep or base.law is not None
        if not law_given:  # kH is the linear law's: a study that sets it and names no law is of the linear law
            axes["contact"] = ["linear"]
        if "hertz" in axes["contact"]:
            raise ParameterError(
                "contact.stiffness (kH) is the linear law's stiffness and does nothing for the hertz cases of the "
                "contact axis: sweep the two laws separately"
            )
    solver = base.solver | (settings or {})
    try:
        s = SolverSettings(**solver)
    except TypeError as e:
        raise ParameterError(f"solver settings: {e}") from None
    if "track" in axes and len(axes["track"]) == 1:  # one track is the study's track, not an axis
        track = axes.pop("track")[0]
    track_name = axes["track"][0] if "track" in axes else track or base.presets["track"] or "ballasted-concrete"
    return SweepSpec(axes=axes, track=track_name, settings=s, base=fixed)

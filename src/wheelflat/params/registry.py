"""One name per quantity: every scalar parameter of a case with its symbol, unit, plausible range and meaning.

The parameter dataclasses (:mod:`wheelflat.params.parameters`) validate their fields against :data:`QUANTITIES`; every
place that names a parameter (``--set`` and TOML files, the dataset units of a study, ``wheelflat
presets``, the unit-tagged values ``"1120 MN/m"``, the documentation's parameter table) reads it from here.
Imports nothing heavy and nothing of wheelflat but its errors.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import re
import warnings
from collections.abc import Iterator
from dataclasses import dataclass

from ..errors import ParameterError

#: within :func:`allow_implausible`: the values already warned about (each once); None outside it
_ALLOWING: contextvars.ContextVar[set[str] | None] = contextvars.ContextVar("wheelflat_implausible", default=None)


@contextlib.contextmanager
def allow_implausible() -> Iterator[None]:
    """Within it, a value outside its plausible range that is physically possible (:func:`possible`) is taken
    with one warning line naming it (each value once), not refused: a research case (the decoupling limit of
    a very long wheelbase, a carbody heavier than any wagon's). What cannot be (a negative mass, a wheelbase
    shorter than the wheel) is still refused. ``run --allow-implausible``, ``simulate(allow_implausible=True)``;
    the result's provenance lists each such value (``implausible``)."""
    token = _ALLOWING.set(set())
    try:
        yield
    finally:
        _ALLOWING.reset(token)


def allowing_implausible() -> bool:
    """Whether :func:`allow_implausible` is in force."""
    return _ALLOWING.get() is not None


def possible(value: float, lo: float) -> bool:
    """Whether a finite value outside its plausible range could still be physically: of the sign its range's
    lower end has (a range from above 0 holds a quantity that must be above 0, from 0 one that cannot be
    negative)."""
    return math.isfinite(value) and (value > 0 if lo > 0 else value >= 0 if lo == 0 else True)


def take_implausible(name: str, message: str) -> bool:
    """Under :func:`allow_implausible`: warn (once per value of ``name``) that ``message``'s value is taken, and
    say so; outside it: False, the caller refuses."""
    warned = _ALLOWING.get()
    if warned is None:
        return False
    if message not in warned:  # each value once, however often its object is checked again
        warned.add(message)
        warnings.warn(f"{message}: taken, as asked (--allow-implausible: a research case)", stacklevel=2)
    return True


def check_range(name: str, value: float, unit: str, lo: float, hi: float, hint: str = "") -> float:
    """Return ``float(value)`` if it is finite and in ``[lo, hi]``, else raise :class:`ParameterError`.

    Parameters
    ----------
    name : parameter name as the user knows it
    value : the value [unit]
    unit : unit string shown in the message
    lo, hi : plausible bounds [unit]
    hint : extra text appended to the message (e.g. a unit-prefix hint)
    """
    if isinstance(value, bool | str):
        raise ParameterError(f"{name} = {value!r} is not a number (expected {unit})")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {value!r} is not a number (expected {unit})") from None
    if not math.isfinite(v) or not lo <= v <= hi:
        msg = f"{name} = {v:g} {unit} is outside the plausible range [{lo:g}, {hi:g}] {unit}"
        if possible(v, lo) and take_implausible(name, msg):
            return v
        if hint and math.isfinite(v):
            msg += f"; {hint}"
        if possible(v, lo):
            msg += " (--allow-implausible runs it as a research case)"
        raise ParameterError(msg)
    return v


def prefix_hint(value: float, typical: float, unit: str) -> str:
    """Suggest a unit-prefix slip when ``value`` is a power of 1e3 away from ``typical``."""
    if value <= 0:
        return ""
    ratio = typical / value
    for factor, word in ((1e3, "1e3"), (1e6, "1e6"), (1e9, "1e9"), (1e-3, "1e-3"), (1e-6, "1e-6")):
        if 0.1 < ratio / factor < 10:
            return f"did you mean {value * factor:g} {unit} (off by a factor {word})?"
    return ""


@dataclass(frozen=True)
class Parameter:
    """A scalar parameter of a case or of the solver.

    Attributes
    ----------
    group : ``wagon``, ``track``, ``contact`` (settable by ``--set``), ``flat``, ``rail``, ``case`` or
        ``solver``
    field : field name of the group's dataclass (``case.speed``: the scenario's speed)
    alias : short name accepted by ``--set`` (the paper's symbol)
    unit : SI unit as written in messages and help texts
    cf_unit : the unit in UDUNITS form, for the datasets' ``units`` attributes
    meaning : what it is, with the per-metre reading of the track's values
    lo, hi : the plausible range [unit]; a value outside it is refused
    typical : a typical value [unit], for the hint at a unit-prefix slip (None: no hint)
    display_unit, display_scale : the unit the command line and the messages speak where it is not SI
        (``mm``, 1e3 for the flat's sizes); a value [display_unit] = display_scale x value [unit]
    """

    group: str
    field: str
    alias: str
    unit: str
    cf_unit: str
    meaning: str
    lo: float
    hi: float
    typical: float | None = None
    display_unit: str = ""
    display_scale: float = 1.0

    @property
    def name(self) -> str:
        return f"{self.group}.{self.field}"

    @property
    def settable(self) -> bool:
        """True for the model parameters that ``--set`` and parameter files change."""
        return self.group in GROUPS

    def check(self, value: object, hint: str = "") -> float:
        """``float(value)`` if it is a finite number in the plausible range, else a one-line
        :class:`ParameterError` naming the parameter, its value with its unit and the range."""
        if type(value) is float or type(value) is int:  # the common case, checked without building a message
            if self.lo <= value <= self.hi:  # a nan fails this too
                return float(value)
        if not self.display_unit:
            if not hint and self.typical is not None and not isinstance(value, bool | str):
                try:
                    hint = prefix_hint(float(value), self.typical, self.unit)  # type: ignore[arg-type]
                except (TypeError, ValueError):
                    pass  # not a number: check_range says so
            return check_range(self.name, value, self.unit, self.lo, self.hi, hint)  # type: ignore[arg-type]
        try:
            v = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise ParameterError(f"{self.name} = {value!r} is not a number (expected {self.unit})") from None
        shown, s = v * self.display_scale, self.display_scale
        if not (math.isfinite(v) and self.lo <= v <= self.hi):
            msg = (
                f"{self.name} = {shown:g} {self.display_unit} ({v:g} {self.unit}) is outside the plausible range "
                f"[{self.lo * s:g}, {self.hi * s:g}] {self.display_unit}"
            )
            if possible(v, self.lo) and take_implausible(self.name, msg):
                return v
            extra = " (--allow-implausible runs it as a research case)" if possible(v, self.lo) else ""
            raise ParameterError(msg + (f"; {hint}" if hint else "") + extra)
        return v

    def plausible(self, value: float) -> bool:
        """Whether ``value`` lies in the plausible range."""
        return self.lo <= value <= self.hi


# group, field, alias, unit, UDUNITS unit, meaning, lo, hi, typical (prefix hint)
_TABLE: list[tuple[str, str, str, str, str, str, float, float, float | None]] = [
    (
        "wagon",
        "carbody_mass",
        "Mc",
        "kg",
        "kg",
        "the carbody's share carried by the modelled wheels (1/4 of it: quarter wagon; 1/2: two-axle, bogie)",
        50.0,
        50e3,
        None,
    ),
    ("wagon", "wheel_mass", "Mw", "kg", "kg", "1/2 of a wheelset", 100.0, 3e3, None),
    ("wagon", "wheel_radius", "R", "m", "m", "nominal rolling radius", 0.2, 0.7, 0.5),
    (
        "wagon",
        "suspension_stiffness",
        "k",
        "N/m",
        "N m-1",
        "(primary) suspension spring, per wheel",
        1e4,
        1e9,
        2.57e6,
    ),
    ("wagon", "friction_static", "mu_s", "-", "1", "static coefficient of the suspension dry friction", 0.0, 1.0, None),
    (
        "wagon",
        "friction_kinetic",
        "mu_c",
        "-",
        "1",
        "kinetic coefficient of the suspension dry friction",
        0.0,
        1.0,
        None,
    ),
    ("wagon", "gravity", "g", "m/s^2", "m s-2", "acceleration of gravity", 9.0, 10.5, None),
    # two-axle wagons: UIC 571-1 standard ones have 4.85-5.4 m (Es types), the longest two-axle ones about 10 m;
    # the wagon checks besides that the wheelbase is longer than the wheel's diameter
    (
        "wagon",
        "wheelbase",
        "2a",
        "m",
        "m",
        "distance between the axles (two-axle wagon; of a bogie: bogie wagon)",
        1.0,
        20.0,
        None,
    ),
    (
        "wagon",
        "carbody_pitch_inertia",
        "Jc",
        "kg m^2",
        "kg m2",
        "pitch inertia of the carbody part about its centre (two-axle and bogie wagon)",
        100.0,
        1e7,
        None,
    ),
    (
        "wagon",
        "friction_series_stiffness",
        "ks",
        "N/m",
        "N m-1",
        "stiffness in series with the dry friction (the link law, wagon.suspension = link)",
        1e4,
        1e12,
        None,
    ),
    # bogie wagons (issue 32): a bogie's frame is 2-3 t (one side: half), its pitch inertia Mb L^2 / 12 over a
    # 2.5-3.5 m frame; the centre bowl's vertical stiffness is of the order of 1e8-1e9 N/m
    ("wagon", "bogie_spacing", "2ac", "m", "m", "distance between the bogies' centres (bogie wagon)", 3.0, 25.0, None),
    ("wagon", "bogie_mass", "Mb", "kg", "kg", "one side's share of a bogie frame (bogie wagon)", 100.0, 5e3, None),
    (
        "wagon",
        "bogie_pitch_inertia",
        "Jb",
        "kg m^2",
        "kg m2",
        "one side's share of a bogie frame's pitch inertia about its centre (bogie wagon)",
        10.0,
        2e4,
        None,
    ),
    (
        "wagon",
        "secondary_stiffness",
        "k2",
        "N/m",
        "N m-1",
        "one side's share of the carbody-to-bogie vertical stiffness, the centre bowl (bogie wagon)",
        1e5,
        1e11,
        None,
    ),
    (
        "wagon",
        "friction_load_ratio",
        "lr",
        "-",
        "1",
        "friction face's normal load over the spring's load (1: the paper's element; the Y25's Lenoir link: less)",
        0.01,
        2.0,
        None,
    ),
    ("track", "rail_modulus", "E", "Pa", "Pa", "Young's modulus of the rail steel", 150e9, 230e9, 210e9),
    ("track", "rail_inertia", "I", "m^4", "m4", "second moment of area of one rail", 1e-6, 1e-4, 3.055e-5),
    ("track", "rail_mass", "m", "kg/m", "kg m-1", "rail mass per metre of rail", 20.0, 120.0, None),
    (
        "track",
        "pad_stiffness",
        "kp",
        "N/m^2",
        "N m-2",
        "rail-pad stiffness per metre of rail (N/m per m)",
        1e6,
        1e10,
        1.2e8,
    ),
    ("track", "pad_damping", "cp", "N s/m^2", "N s m-2", "rail-pad damping per metre of rail", 0.0, 1e7, None),
    (
        "track",
        "sleeper_mass",
        "ms",
        "kg/m",
        "kg m-1",
        "sleeper mass per metre of rail (half sleeper / spacing)",
        1.0,
        2e3,
        None,
    ),
    (
        "track",
        "ballast_stiffness",
        "kb",
        "N/m^2",
        "N m-2",
        "ballast stiffness per metre of rail (N/m per m)",
        1e6,
        1e10,
        1.0e8,
    ),
    ("track", "ballast_damping", "cb", "N s/m^2", "N s m-2", "ballast damping per metre of rail", 0.0, 1e7, None),
    (
        "track",
        "sleeper_spacing",
        "a",
        "m",
        "m",
        "distance between sleeper centres: the rail-seat load is the pad force per metre times it (the model's "
        "supports are smeared, so it enters nothing else)",
        0.3,
        1.0,
        0.6,
    ),
    (
        "track",
        "rail_section_modulus_head",
        "Wh",
        "m^3",
        "m3",
        "elastic section modulus of the rail at its head, I over the head's distance from the neutral axis: the "
        "head's bending stress is -M / Wh (only the stresses depend on it)",
        2e-5,
        2e-3,
        3.355e-4,
    ),
    (
        "track",
        "rail_section_modulus_foot",
        "Wf",
        "m^3",
        "m3",
        "elastic section modulus of the rail at its foot: the foot's bending stress is M / Wf, tension under a "
        "sagging moment (only the stresses depend on it)",
        2e-5,
        2e-3,
        3.774e-4,
    ),
    (
        "track",
        "rail_area",
        "A",
        "m^2",
        "m2",
        "cross-section of one rail (the Timoshenko rail's)",
        2e-3,
        1.5e-2,
        7.67e-3,
    ),
    (
        "track",
        "rail_shear_modulus",
        "G",
        "Pa",
        "Pa",
        "shear modulus of the rail steel (the Timoshenko rail's)",
        60e9,
        100e9,
        81e9,
    ),
    (
        "track",
        "rail_shear_coefficient",
        "kappa",
        "-",
        "1",
        "shear coefficient of the rail's section: shear stiffness kappa G A (the Timoshenko rail's)",
        0.1,
        1.0,
        None,
    ),
    (
        "track",
        "bay_position",
        "xb",
        "-",
        "1",
        "where in the sleeper bay the track position x = 0 (the flat's first impact) lies, as a fraction of the "
        "sleeper spacing: 0 above a sleeper, 0.5 at mid-span (the discrete support's)",
        0.0,
        1.0,
        None,
    ),
    # the discrete support's values per rail seat and per sleeper: each sets its value per metre of rail, the value
    # over the sleeper spacing (:data:`PER_SLEEPER`); they are not fields of the track. Plausible: pads from some
    # 20 MN/m (soft, under-sleeper-padded track) to 1-2 GN/m (stiff, HDPE), half sleepers from a timber one's
    # some 40 kg to a heavy concrete one's 200 kg (Esveld, Modern Railway Track, 2001, Sect. 7; Thompson, Railway
    # Noise and Vibration, 2009, Table 3.1), ballast per sleeper of some 20-200 MN/m
    (
        "track",
        "rail_seat_stiffness",
        "kps",
        "N/m",
        "N m-1",
        "rail-pad stiffness per rail seat (the discrete support's; sets pad_stiffness = it / sleeper_spacing)",
        1e6,
        1e10,
        7.2e7,
    ),
    (
        "track",
        "rail_seat_damping",
        "cps",
        "N s/m",
        "N s m-1",
        "rail-pad damping per rail seat (sets pad_damping = it / sleeper_spacing)",
        0.0,
        1e7,
        None,
    ),
    (
        "track",
        "half_sleeper_mass",
        "Ms",
        "kg",
        "kg",
        "mass of the half sleeper under one rail (sets sleeper_mass = it / sleeper_spacing)",
        5.0,
        1000.0,
        None,
    ),
    (
        "track",
        "sleeper_ballast_stiffness",
        "kbs",
        "N/m",
        "N m-1",
        "ballast stiffness under one half sleeper (sets ballast_stiffness = it / sleeper_spacing)",
        1e6,
        1e10,
        6.0e7,
    ),
    (
        "track",
        "sleeper_ballast_damping",
        "cbs",
        "N s/m",
        "N s m-1",
        "ballast damping under one half sleeper (sets ballast_damping = it / sleeper_spacing)",
        0.0,
        1e7,
        None,
    ),
    # the rail head's crown radius: UIC 60 (60E1 of EN 13674-1) has 300 mm at the crown (then 80 and 13 mm towards
    # the gauge corner); 54E1 and 49E1 alike
    (
        "track",
        "rail_head_radius",
        "Rr",
        "m",
        "m",
        "rail head's crown radius across the rail (UIC 60: 0.3 m), for the Hertz constant from the profiles",
        0.05,
        2.0,
        0.3,
    ),
    # a wheel tread's radius across the rail: convex (a new profile's tread arcs, some 0.3-1 m and more), flat
    # (None) or hollow (negative, worn); its size at least a few cm, checked by the wagon
    (
        "wagon",
        "wheel_transverse_radius",
        "Rwt",
        "m",
        "m",
        "wheel tread's radius across the rail (negative: a hollow, worn tread), for the Hertz constant from the "
        "profiles; unset: a flat tread",
        -10.0,
        10.0,
        None,
    ),
    (
        "contact",
        "hertz_constant",
        "CH",
        "N/m^1.5",
        "N m-1.5",
        "Hertz constant, Q = CH delta^(3/2) (Eq. 10); 'profiles': from the wheel's and the rail head's radii",
        1e9,
        1e12,
        1.186e11,
    ),
    (
        "contact",
        "poisson_ratio",
        "nu",
        "-",
        "1",
        "Poisson's ratio of the wheel's and the rail's steel, for the Hertz constant from the profiles",
        0.25,
        0.35,
        None,
    ),
    (
        "contact",
        "stiffness",
        "kH",
        "N/m",
        "N m-1",
        "linear contact stiffness, overrides Eqs. (9)-(10)",
        1e7,
        1e11,
        1.1e9,
    ),
    ("solver", "dt", "dt", "s", "s", "time step", 1e-7, 1e-3, None),
    ("solver", "revolutions", "rev", "rev", "1", "simulated window in wheel revolutions", 0.05, 200.0, None),
    (
        "solver",
        "memory",
        "memory",
        "s",
        "s",
        "length of the track Green's function kept in the convolution",
        1e-3,
        2.0,
        None,
    ),
    ("solver", "wavenumbers", "wavenumbers", "-", "1", "Gauss nodes of the wavenumber integral", 64, 20_000, None),
    ("solver", "max_wavenumber", "kmax", "rad/m", "rad m-1", "upper end of the wavenumber integral", 20.0, 5e3, None),
]
# with the unit the command line speaks: group, field, alias, unit, UDUNITS, meaning, lo, hi, display, scale
_DISPLAYED: list[tuple[str, str, str, str, str, str, float, float, str, float]] = [
    ("flat", "depth", "e", "m", "m", "depth of the flat, Eq. (12)", 0.0, 5e-3, "mm", 1e3),
    ("flat", "length", "2l", "m", "m", "whole length of the flat, Eq. (12)", 1e-3, 0.3, "mm", 1e3),
    # pi: the paper's flat, met after half a revolution; the flat must lie clear of the start's contact point
    # (wheelflat.model.checks.check_case), and a number above 2 pi is refused with a hint that it may be degrees
    (
        "flat",
        "angle",
        "theta_f",
        "rad",
        "rad",
        "wheel rotation at which the flat's centre meets the rail",
        0.0,
        2 * math.pi,
        "deg",
        180 / math.pi,
    ),
    # rail defects (wheelflat.inputs.rail): a dipped joint's total angle of 2 alpha up to 60 mrad (Jenkins et al. 1974
    # measured up to about 20 mrad), lengths from a squat's few cm to a dip of some metres, positions along
    # the track from the flat's first impact (x = 0), within a run's reach
    ("rail", "angle", "2alpha", "rad", "rad", "total angle of a dipped joint", 0.0, 0.06, "mrad", 1e3),
    ("rail", "depth", "d", "m", "m", "depth of a rail-head dip or squat", 0.0, 5e-3, "mm", 1e3),
    ("rail", "length", "L", "m", "m", "length of a rail defect along the track", 0.01, 10.0, "m", 1.0),
    ("rail", "position", "x0", "m", "m", "track position of a rail defect's centre", -50.0, 1000.0, "m", 1.0),
    # (0.1, 120] m/s, the low end open: checked by wheelflat.model.checks.check_case with its km/h hint
    ("case", "speed", "V", "m/s", "m s-1", "running speed", 0.1, 120.0, "km/h", 3.6),
]

#: every parameter, canonical name ``group.field`` -> :class:`Parameter`
QUANTITIES: dict[str, Parameter] = {f"{r[0]}.{r[1]}": Parameter(*r) for r in _TABLE} | {
    f"{g}.{f}": Parameter(g, f, a, u, cf, m, lo, hi, None, du, ds) for g, f, a, u, cf, m, lo, hi, du, ds in _DISPLAYED
}
#: the groups whose parameters ``--set`` and parameter files change
GROUPS = ("wagon", "track", "contact")
#: the model parameters that ``--set`` changes, ``group.field`` -> :class:`Parameter`
PARAMETERS: dict[str, Parameter] = {k: p for k, p in QUANTITIES.items() if p.settable}
#: the discrete support's values per rail seat and per half sleeper [N/m, N s/m, kg] -> the track's field per
#: metre of rail that each sets, the value over the sleeper spacing (:meth:`wheelflat.params.parameters.Track.replace`)
PER_SLEEPER: dict[str, str] = {
    "rail_seat_stiffness": "pad_stiffness",
    "rail_seat_damping": "pad_damping",
    "half_sleeper_mass": "sleeper_mass",
    "sleeper_ballast_stiffness": "ballast_stiffness",
    "sleeper_ballast_damping": "ballast_damping",
}


_BY_GROUP: dict[str, dict[str, Parameter]] = {}
for _p in QUANTITIES.values():
    _BY_GROUP.setdefault(_p.group, {})[_p.field] = _p


def implausible_values(**groups: object) -> list[str]:
    """Each value of the parameter objects ``groups`` (by group: ``wagon=``, ``track=``, ..., ``case=`` for the
    speed) outside its plausible range, as ``"wagon.wheelbase = 40 m"``: what :func:`allow_implausible` let
    through, for a result's provenance."""
    out = []
    for group, obj in groups.items():
        for name, p in of_group(group).items():
            v = getattr(obj, name, None)
            if isinstance(v, int | float) and not isinstance(v, bool) and not p.plausible(v):
                out.append(f"{p.name} = {v:g} {p.unit}")
    return out


def of_group(group: str) -> dict[str, Parameter]:
    """The parameters of one group by field name (``of_group("flat")["depth"]``); empty for an unknown group."""
    return _BY_GROUP.get(group, {})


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


def markdown_table() -> str:
    """The parameters' table of the documentation's reference: every parameter with its symbol, unit, plausible
    range and meaning (made from this registry at each build of the site)."""
    lines = [
        "Values are SI; `--set GROUP.NAME=VALUE` takes the field or its symbol for the groups wagon, track and",
        "contact, with an optional unit (`wagon.Mc='8 t'`). A value outside the plausible range is refused in one",
        "line naming it (`--allow-implausible` runs one that could physically be, with a warning).",
        "",
        "| name | symbol | unit | plausible range | meaning |",
        "|---|---|---|---|---|",
    ]
    for p in QUANTITIES.values():
        unit = p.unit if not p.display_unit else f"{p.unit} (CLI: {p.display_unit})"
        lines.append(f"| `{p.name}` | {p.alias} | {unit} | [{p.lo:g}, {p.hi:g}] | {p.meaning} |")
    return "\n".join(lines) + "\n"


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


def counterpart_hint(name: str, given: str) -> str:
    """Where a unit given to a track value per metre of rail is the unit of its value per rail seat or sleeper
    (or the other way round): the hint that names the parameter that takes it; else ""."""
    group, _, fld = name.partition(".")
    per_metre = {v: k for k, v in PER_SLEEPER.items()}
    other = PER_SLEEPER.get(fld) or per_metre.get(fld) if group == "track" else None
    if other is None:
        return ""
    q = QUANTITIES[f"track.{other}"]
    if unit_factor(given, q.unit) is None:
        return ""
    return f"; {given} is the unit of the {q.meaning.split(' (')[0]}: set track.{other} ({q.alias}) instead"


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
            + counterpart_hint(name, given)
        )
    out = number * factor
    return float(f"{out:.15g}") if math.isfinite(out) else out  # 1120 * 1e6 without binary noise


if __name__ == "__main__":  # the site makes it at each build (docs/_ext/wheelflat_docs.py)
    print(markdown_table(), end="")

"""Model parameters as frozen dataclasses, SI units throughout.

Every dataclass validates itself on construction: a bad value raises
:class:`ParameterError` with a one-line message naming the parameter, its value
with its unit, and the plausible range.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass, fields, replace
from typing import Any, Literal

ContactLaw = Literal["linear", "hertz"]


class ParameterError(ValueError):
    """A model or solver parameter is missing, non-finite or implausible."""


class EnvironmentFault(RuntimeError):
    """Something outside wheelflat failed (a scheduler unreachable or lost, a disk full): said in one line,
    exit code 2, not reported as a bug of ours."""


class NumericalError(RuntimeError):
    """The time march produced a non-finite state; nothing is returned or written."""


def check_range(name: str, value: float, unit: str, lo: float, hi: float, hint: str = "") -> float:
    """Return ``float(value)`` if it is finite and in ``[lo, hi]``, else raise.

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
        if hint and math.isfinite(v):
            msg += f"; {hint}"
        raise ParameterError(msg)
    return v


def _prefix_hint(value: float, typical: float, unit: str) -> str:
    """Suggest a unit-prefix slip when ``value`` is a power of 1e3 away from ``typical``."""
    if value <= 0:
        return ""
    ratio = typical / value
    for factor, word in ((1e3, "1e3"), (1e6, "1e6"), (1e9, "1e9"), (1e-3, "1e-3"), (1e-6, "1e-6")):
        if 0.1 < ratio / factor < 10:
            return f"did you mean {value * factor:g} {unit} (off by a factor {word})?"
    return ""


class _Params:
    """Shared helpers for the parameter dataclasses."""

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)  # type: ignore[call-overload, no-any-return]

    def _store_checked(self) -> None:
        """Keep the numbers as the plain Python floats and ints they were checked as: a numpy scalar or 0-d
        array passes the checks but would not survive JSON (provenance, run.json) or hashing."""
        for f in fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if value is None or isinstance(value, str | bool):
                continue
            object.__setattr__(self, f.name, int(value) if f.name == "wavenumbers" else float(value))

    def replace(self, **changes: Any) -> Any:
        names = {f.name for f in fields(self)}  # type: ignore[arg-type]
        unknown = set(changes) - names
        if unknown:
            raise ParameterError(
                f"unknown parameter(s) {sorted(unknown)} for {type(self).__name__}; known: {sorted(names)}"
            )
        return replace(self, **changes)  # type: ignore[type-var]


@dataclass(frozen=True)
class Wagon(_Params):
    """Quarter-wagon: 1/4 carbody over 1/2 wheelset with a friction suspension (paper Sect. 2.1).

    Attributes
    ----------
    carbody_mass : Mc, 1/4 of the carbody [kg]
    wheel_mass : Mw, 1/2 of the wheelset [kg]
    wheel_radius : R [m]
    suspension_stiffness : k [N/m]
    friction_static : mu_s, static coefficient of the suspension dry friction [-]
    friction_kinetic : mu_c, kinetic coefficient [-]
    gravity : g [m/s^2]; the paper uses 10
    name, source : label and citation of the values
    """

    carbody_mass: float
    wheel_mass: float
    wheel_radius: float
    suspension_stiffness: float
    friction_static: float
    friction_kinetic: float
    gravity: float = 10.0
    name: str = "custom"
    source: str = ""

    def __post_init__(self) -> None:
        check_range("wagon.carbody_mass", self.carbody_mass, "kg", 50.0, 50_000.0)
        check_range("wagon.wheel_mass", self.wheel_mass, "kg", 100.0, 3_000.0)
        check_range(
            "wagon.wheel_radius",
            self.wheel_radius,
            "m",
            0.2,
            0.7,
            _prefix_hint(float(self.wheel_radius), 0.5, "m"),
        )
        check_range(
            "wagon.suspension_stiffness",
            self.suspension_stiffness,
            "N/m",
            1e4,
            1e9,
            _prefix_hint(float(self.suspension_stiffness), 2.57e6, "N/m"),
        )
        check_range("wagon.friction_static", self.friction_static, "-", 0.0, 1.0)
        check_range("wagon.friction_kinetic", self.friction_kinetic, "-", 0.0, 1.0)
        check_range("wagon.gravity", self.gravity, "m/s^2", 9.0, 10.5)
        self._store_checked()

    @property
    def static_load(self) -> float:
        """Qo = (Mc + Mw) g, Eq. (1) [N]."""
        return (self.carbody_mass + self.wheel_mass) * self.gravity


@dataclass(frozen=True)
class Track(_Params):
    """Infinite Euler-Bernoulli rail on pad / sleeper mass / ballast, per unit length of rail.

    Attributes
    ----------
    rail_modulus : E [Pa]
    rail_inertia : I, second moment of area [m^4]
    rail_mass : m [kg/m]
    pad_stiffness : kp [N/m^2]
    pad_damping : cp [N s/m^2]
    sleeper_mass : ms [kg/m]
    ballast_stiffness : kb [N/m^2]
    ballast_damping : cb [N s/m^2]
    """

    rail_modulus: float
    rail_inertia: float
    rail_mass: float
    pad_stiffness: float
    pad_damping: float
    sleeper_mass: float
    ballast_stiffness: float
    ballast_damping: float
    name: str = "custom"
    source: str = ""

    def __post_init__(self) -> None:
        check_range(
            "track.rail_modulus",
            self.rail_modulus,
            "Pa",
            150e9,
            230e9,
            _prefix_hint(float(self.rail_modulus), 210e9, "Pa"),
        )
        check_range(
            "track.rail_inertia",
            self.rail_inertia,
            "m^4",
            1e-6,
            1e-4,
            _prefix_hint(float(self.rail_inertia), 3.055e-5, "m^4"),
        )
        check_range("track.rail_mass", self.rail_mass, "kg/m", 20.0, 120.0)
        check_range(
            "track.pad_stiffness",
            self.pad_stiffness,
            "N/m^2",
            1e6,
            1e10,
            _prefix_hint(float(self.pad_stiffness), 1.2e8, "N/m^2"),
        )
        check_range("track.pad_damping", self.pad_damping, "N s/m^2", 0.0, 1e7)
        check_range("track.sleeper_mass", self.sleeper_mass, "kg/m", 1.0, 2_000.0)
        check_range(
            "track.ballast_stiffness",
            self.ballast_stiffness,
            "N/m^2",
            1e6,
            1e10,
            _prefix_hint(float(self.ballast_stiffness), 1.0e8, "N/m^2"),
        )
        check_range("track.ballast_damping", self.ballast_damping, "N s/m^2", 0.0, 1e7)
        self._store_checked()

    @property
    def bending_stiffness(self) -> float:
        """EI [N m^2]."""
        return self.rail_modulus * self.rail_inertia

    @property
    def static_foundation_stiffness(self) -> float:
        """kp kb / (kp + kb): pad and ballast in series [N/m^2]."""
        return self.pad_stiffness * self.ballast_stiffness / (self.pad_stiffness + self.ballast_stiffness)


@dataclass(frozen=True)
class Contact(_Params):
    """Wheel/rail contact (Eqs. 8-11).

    Attributes
    ----------
    law : ``"linear"`` (Eq. 8 with kH = Qo/delta_o) or ``"hertz"`` (Q = CH delta^(3/2))
    hertz_constant : CH [N/m^1.5]
    stiffness : kH override for the linear law [N/m]; ``None`` takes Eqs. (9)-(10)
    """

    law: ContactLaw = "linear"
    hertz_constant: float = 11.86e10
    stiffness: float | None = None

    def __post_init__(self) -> None:
        if self.law not in ("linear", "hertz"):
            raise ParameterError(f"contact.law = {self.law!r} is not one of 'linear', 'hertz'")
        check_range(
            "contact.hertz_constant",
            self.hertz_constant,
            "N/m^1.5",
            1e9,
            1e12,
            _prefix_hint(float(self.hertz_constant), 1.186e11, "N/m^1.5"),
        )
        if self.stiffness is not None:
            check_range(
                "contact.stiffness",
                self.stiffness,
                "N/m",
                1e7,
                1e11,
                _prefix_hint(float(self.stiffness), 1.1e9, "N/m"),
            )
        if self.stiffness is not None and self.law == "hertz":
            raise ParameterError(
                f"contact.stiffness = {float(self.stiffness):g} N/m (kH) is the linear law's stiffness and does "
                "nothing for the hertz law, which takes contact.hertz_constant (CH) [N/m^1.5]"
            )
        self._store_checked()


@dataclass(frozen=True)
class Flat(_Params):
    """Wheel flat of the paper, Eq. (12): r = e/2 (1 - cos(pi x0 / l)) over 0 <= x0 <= 2l.

    Attributes
    ----------
    depth : e [m]
    length : 2l, the whole length of the flat [m]
    """

    depth: float = 0.2e-3
    length: float = 60e-3

    def __post_init__(self) -> None:
        def swapped(name: str, mm: float) -> bool:
            return name == "flat.depth" and mm > float(self.length) * 1e3

        for name, value, hi in (("flat.depth", self.depth, 5.0), ("flat.length", self.length, 300.0)):
            try:
                mm = float(value) * 1e3
            except (TypeError, ValueError):
                raise ParameterError(f"{name} = {value!r} is not a number (expected m)") from None
            lo = 0.0 if name == "flat.depth" else 1.0
            if not (math.isfinite(mm) and lo <= mm <= hi):
                raise ParameterError(
                    f"{name} = {mm:g} mm ({mm / 1e3:g} m) is outside the plausible range [{lo:g}, {hi:g}] mm"
                    + ("; are depth and length swapped?" if swapped(name, mm) else "")
                )
        if self.depth > self.length:
            raise ParameterError(
                f"flat.depth = {self.depth * 1e3:g} mm is larger than flat.length = {self.length * 1e3:g} mm; "
                "are depth and length swapped?"
            )
        self._store_checked()


@dataclass(frozen=True)
class SolverSettings(_Params):
    """Settings of the time marching and of the track Green's function.

    Attributes
    ----------
    dt : time step [s]
    revolutions : simulated window in wheel revolutions [-] (one impact per revolution)
    memory : length of the track Green's function kept in the convolution [s]
    wavenumbers : number of Gauss nodes of the wavenumber integral [-]
    max_wavenumber : upper end of the wavenumber integral [rad/m]; beyond it the rail
        responds quasi-statically and is added in closed form
    """

    dt: float = 1e-5
    revolutions: float = 2.0
    memory: float = 0.1
    wavenumbers: int = 768
    max_wavenumber: float = 300.0

    def __post_init__(self) -> None:
        check_range("solver.dt", self.dt, "s", 1e-7, 1e-3)
        check_range("solver.revolutions", self.revolutions, "rev", 0.05, 200.0)
        check_range("solver.memory", self.memory, "s", 1e-3, 2.0)
        check_range("solver.wavenumbers", self.wavenumbers, "-", 64, 20_000)
        if not isinstance(self.wavenumbers, numbers.Integral) or isinstance(self.wavenumbers, bool):
            raise ParameterError(f"solver.wavenumbers = {self.wavenumbers!r} must be a whole number")
        check_range("solver.max_wavenumber", self.max_wavenumber, "rad/m", 20.0, 5_000.0)
        self._store_checked()

"""Model parameters as frozen dataclasses, SI units throughout.

Every dataclass validates itself on construction: a bad value raises
:class:`ParameterError` with a one-line message naming the parameter, its value
with its unit, and the plausible range.
"""

from __future__ import annotations

import hashlib
import math
import numbers
import struct
from dataclasses import dataclass, field, fields, replace
from typing import Any, ClassVar, Literal

from ..errors import EnvironmentFault, NumericalError, ParameterError
from .geometry import check_measured, chord_sagitta
from .registry import PER_SLEEPER, check_range, of_group, take_implausible

ContactLaw = Literal["linear", "hertz"]
#: the contact law wherever none is named: the nonlinear Hertz law, Q = CH delta^(3/2). The seed paper's
#: linearised spring (Eq. 8) under-predicts large impacts (the paper's own 470 kN at e = 0.6 mm against 320 kN)
#: and so over-states a speed limit; it stays an option, ``"linear"``, and what the paper's figures use
DEFAULT_CONTACT_LAW: ContactLaw = "hertz"
#: what a flat feeds the contact: its radial deviation at the nominal contact point, or the wheel centre's path
FlatInput = Literal["raw", "trajectory"]
FLAT_INPUTS = ("raw", "trajectory")


__all__ = [
    "FLAT_SHAPES", "AnyFlat", "Contact", "ContactLaw", "EnvironmentFault", "Flat", "FlatInput", "NewFlat",
    "NumericalError", "ParameterError", "ProfileFlat", "RoundedFlat", "SolverSettings", "Track", "Wagon",
    "check_range",
]  # fmt: skip


class Params:
    """Shared helpers for the parameter dataclasses: each field that :mod:`wheelflat.registry` names (group
    :attr:`_group`) is checked against its plausible range there."""

    _group: ClassVar[str] = ""

    @classmethod
    def _names(cls) -> tuple[str, ...]:
        """The field names, in order (a property of the class, found once: fields() is slow beside a run)."""
        names = cls.__dict__.get("_field_names")
        if names is None:
            names = tuple(f.name for f in fields(cls))  # type: ignore[arg-type]
            type.__setattr__(cls, "_field_names", names)
        return names  # type: ignore[no-any-return]

    def _check_fields(self) -> None:
        """Check every registered field (in field order) against its range; a None is left to the class."""
        table = of_group(self._group)
        for name in self._names():
            p = table.get(name)
            value = getattr(self, name)
            if p is not None and value is not None:
                p.check(value)

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dict (each is a number, a string or None: no deep copy needed)."""
        return {name: getattr(self, name) for name in self._names()}

    def _store_checked(self) -> None:
        """Keep the numbers as the plain Python floats and ints they were checked as: a numpy scalar or 0-d
        array passes the checks but would not survive JSON (provenance, run.json) or hashing."""
        for name in self._names():
            value = getattr(self, name)
            if type(value) is float or value is None or isinstance(value, str | bool | tuple):
                continue
            object.__setattr__(self, name, int(value) if name == "wavenumbers" else float(value))

    def replace(self, **changes: Any) -> Any:
        names = set(self._names())
        unknown = set(changes) - names
        if unknown:
            raise ParameterError(
                f"unknown parameter(s) {sorted(unknown)} for {type(self).__name__}; known: {sorted(names)}"
            )
        return replace(self, **changes)  # type: ignore[type-var]


@dataclass(frozen=True)
class Wagon(Params):
    """One side of a wagon: the paper's quarter wagon (1/4 carbody over 1/2 wheelset with a friction
    suspension, Sect. 2.1), or, with a ``wheelbase``, the two-axle half wagon (a carbody part in bounce and
    pitch over two half wheelsets, each under its own suspension; :func:`wheelflat.model.vehicle.two_axle_wagon`),
    or, with a ``bogie_spacing`` besides, the bogie wagon (a carbody part in bounce and pitch on two bogie frames
    in bounce and pitch over four half wheelsets; :func:`wheelflat.model.vehicle.bogie_wagon`; issue 32).

    Attributes
    ----------
    carbody_mass : Mc, the share of the carbody carried by the modelled wheels: 1/4 of it for the quarter
        wagon, 1/2 for the two-axle and the bogie one [kg]
    wheel_mass : Mw, 1/2 of a wheelset [kg]
    wheel_radius : R [m]
    suspension_stiffness : k, the (primary) suspension spring over each wheel [N/m]
    friction_static : mu_s, static coefficient of the suspension dry friction [-]
    friction_kinetic : mu_c, kinetic coefficient [-]
    gravity : g [m/s^2]; the paper uses 10
    name, source : label and citation of the values
    wheelbase : distance between the two axles [m] (of a bogie, for the bogie wagon); None (the default) is the
        quarter wagon
    carbody_pitch_inertia : the carbody part's moment of inertia in pitch about its centre [kg m^2], for
        the two-axle and the bogie wagon; ``carbody_mass (wheelbase / 2)^2`` puts a two-axle wagon's mass over
        its axles
    suspension : the friction element's law: ``"coulomb"`` (the paper's rigid element, the default) or
        ``"link"`` (dry friction through a series stiffness: the UIC double-link / leaf-spring suspension as a
        three-parameter model, :func:`wheelflat.model.vehicle.link_force`)
    friction_series_stiffness : k_s of the link law [N/m], at least the suspension spring's; the link law only
    wheel_transverse_radius : the wheel tread's radius across the rail [m] (issue 32): None (the default) a flat
        (conical) tread, negative a hollow (worn) one; with the rail head's radius it makes the Hertz constant
        where the contact asks for it from the profiles (:class:`Contact`)
    bogie_spacing : distance between the two bogies' centres [m]; None (the default) for a wagon without
        bogies; with it, ``wheelbase`` is each bogie's axle spacing
    bogie_mass : Mb, one side's share of a bogie frame (half of it, with what its springs carry: the axle
        boxes excluded, they move with the wheelset) [kg]
    bogie_pitch_inertia : Jb, one side's share of a bogie frame's pitch inertia about its centre [kg m^2]
    secondary_stiffness : k2, one side's share of the vertical stiffness between the carbody and a bogie
        frame (the centre bowl, a pivot in pitch: linear, no friction) [N/m]
    friction_load_ratio : the friction face's normal load over the spring's load [-]: 1 (the default) the
        paper's element, whose friction's normal load is the spring's; the Lenoir link of the Y25 bogie
        presses its friction face with a share of the spring's load through an inclined link (tan of its
        angle times the share the link carries)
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
    wheelbase: float | None = None
    carbody_pitch_inertia: float | None = None
    suspension: str = "coulomb"
    friction_series_stiffness: float | None = None
    wheel_transverse_radius: float | None = None
    bogie_spacing: float | None = None
    bogie_mass: float | None = None
    bogie_pitch_inertia: float | None = None
    secondary_stiffness: float | None = None
    friction_load_ratio: float = 1.0

    _group: ClassVar[str] = "wagon"

    def __post_init__(self) -> None:
        self._check_fields()
        self._store_checked()
        if (self.wheelbase is None) != (self.carbody_pitch_inertia is None):
            given, missing = ("wheelbase", "carbody_pitch_inertia")[:: 1 if self.wheelbase is not None else -1]
            raise ParameterError(
                f"wagon.{given} is set but wagon.{missing} is not: a two-axle wagon needs both (a quarter "
                "wagon neither)"
            )
        _check_bogies(self)
        if self.wheelbase is not None and self.carbody_pitch_inertia is not None and self.bogie_spacing is None:
            _check_two_axle(self)
        _check_suspension(self)
        rt = self.wheel_transverse_radius
        if rt is not None and abs(rt) < 0.02:
            raise ParameterError(
                f"wagon.wheel_transverse_radius = {rt:g} m is not a tread's radius across the rail (at least 0.02 m "
                "either way; unset for a flat tread)"
            )

    @property
    def wheels(self) -> int:
        """The modelled wheels: 1 for the quarter wagon, 2 for the two-axle one, 4 for the bogie one [-]."""
        return 1 if self.wheelbase is None else 2 if self.bogie_spacing is None else 4

    @property
    def static_load(self) -> float:
        """Qo = (Mc / wheels + Mw) g, each wheel's static load, Eq. (1); the bogie wagon's adds half its bogie
        frame's share, Mb / 2 [N]."""
        frame = 0.0 if self.bogie_mass is None else 0.5 * self.bogie_mass
        return (self.carbody_mass / self.wheels + frame + self.wheel_mass) * self.gravity

    @property
    def spring_load(self) -> float:
        """Each (primary) suspension spring's load at rest, the friction's normal load at u = 0 before the
        :attr:`friction_load_ratio`: what the wheel carries less its own mass, (Qo / g - Mw) g [N]."""
        return self.static_load - self.wheel_mass * self.gravity

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dict; a quarter wagon's without the two-axle fields (so that its canonical
        form, and the keys of stored cases, stay what they were)."""
        d = super().to_dict()
        if self.wheelbase is None:
            del d["wheelbase"], d["carbody_pitch_inertia"]
        if self.suspension == "coulomb":
            del d["suspension"], d["friction_series_stiffness"]
        if self.wheel_transverse_radius is None:
            del d["wheel_transverse_radius"]
        if self.bogie_spacing is None:
            for name in BOGIE_FIELDS:
                del d[name]
        if self.friction_load_ratio == 1.0:
            del d["friction_load_ratio"]
        return d


#: the bogie wagon's fields, all set or none (:attr:`Wagon.bogie_spacing`)
BOGIE_FIELDS = ("bogie_spacing", "bogie_mass", "bogie_pitch_inertia", "secondary_stiffness")


def _check_bogies(w: Wagon) -> None:
    """Refuse a bogie wagon with some of its fields only, without the axle spacing and carbody inertia, or
    whose bogies would overlap or whose frame's inertia cannot be."""
    given = [name for name in BOGIE_FIELDS if getattr(w, name) is not None]
    if not given:
        return
    missing = [name for name in (*BOGIE_FIELDS, "wheelbase", "carbody_pitch_inertia") if getattr(w, name) is None]
    if missing:
        raise ParameterError(
            f"wagon.{given[0]} is set but {', '.join('wagon.' + m for m in missing)} not: a bogie wagon needs the "
            "bogie spacing, the frame's mass and pitch inertia, the secondary stiffness, each bogie's axle spacing "
            "(wagon.wheelbase) and the carbody's pitch inertia"
        )
    assert w.bogie_spacing is not None and w.wheelbase is not None and w.bogie_pitch_inertia is not None
    assert w.bogie_mass is not None
    reach = w.wheelbase + 2 * w.wheel_radius
    if not w.bogie_spacing > reach:
        raise ParameterError(
            f"wagon.bogie_spacing = {w.bogie_spacing:g} m is not longer than a bogie's axle spacing plus a wheel, "
            f"{w.wheelbase:g} + {2 * w.wheel_radius:g} = {reach:g} m: the two bogies' inner wheels would overlap "
            "(bogie wagons have 6-20 m between their bogies' centres)"
        )
    if not w.wheelbase > 2 * w.wheel_radius:
        raise ParameterError(
            f"wagon.wheelbase = {w.wheelbase:g} m, a bogie's axle spacing, is not longer than the wheel's diameter "
            f"{2 * w.wheel_radius:g} m (freight bogies have 1.8-2.0 m)"
        )
    _check_gyration(
        "bogie_pitch_inertia", w.bogie_pitch_inertia, w.bogie_mass, w.wheelbase,
        f"a bogie frame of {w.bogie_mass:g} kg over an axle spacing of {w.wheelbase:g} m",
        "about Mb L^2 / 12 for a frame of length L ~ 1.5 x the axle spacing",
    )  # fmt: skip
    assert w.carbody_pitch_inertia is not None
    _check_gyration(
        "carbody_pitch_inertia", w.carbody_pitch_inertia, w.carbody_mass, w.bogie_spacing,
        f"a carbody part of {w.carbody_mass:g} kg on bogies {w.bogie_spacing:g} m apart",
        "about Mc (L^2 + H^2) / 12 for a box of length L ~ 1.4 x the bogie spacing",
    )  # fmt: skip


def _check_gyration(name: str, inertia: float, mass: float, reach: float, what: str, plausible: str) -> None:
    """Refuse a pitch inertia whose radius of gyration sqrt(J / m) puts the mass beyond ``reach`` [m] from the
    centre (taken, with a warning, under --allow-implausible)."""
    gyration = math.sqrt(inertia / mass)
    if gyration > reach:
        message = (
            f"wagon.{name} = {inertia:g} kg m^2 is implausible for {what}: its radius of gyration {gyration:.3g} m "
            f"puts the mass beyond {reach:g} m from the centre; plausible is {plausible}"
        )
        if not take_implausible(f"wagon.{name}", message):
            raise ParameterError(message + " (--allow-implausible runs it as a research case)")


#: the friction element's laws (:attr:`Wagon.suspension`)
SUSPENSION_LAWS = ("coulomb", "link")


def _check_suspension(w: Wagon) -> None:
    """Refuse a suspension law that is unknown, or a series stiffness that it would not use or that is softer
    than the spring."""
    if w.suspension not in SUSPENSION_LAWS:
        raise ParameterError(
            f"wagon.suspension = {w.suspension!r} is not one of 'coulomb' (the paper's rigid friction element) or "
            "'link' (friction through a series stiffness, wagon.friction_series_stiffness [N/m])"
        )
    ks = w.friction_series_stiffness
    if w.suspension == "coulomb" and ks is not None:
        raise ParameterError(
            f"wagon.friction_series_stiffness = {ks:g} N/m is the link law's and does nothing for the paper's rigid "
            "element: choose the link law (wagon.suspension = 'link', CLI --suspension link) or drop it"
        )
    if w.suspension == "link":
        if ks is None:
            raise ParameterError(
                "wagon.suspension = 'link' needs wagon.friction_series_stiffness [N/m], the friction element's own "
                "stiffness (--set wagon.ks=VALUE)"
            )
        if ks < w.suspension_stiffness:
            raise ParameterError(
                f"wagon.friction_series_stiffness = {ks:g} N/m is below the suspension spring's "
                f"{w.suspension_stiffness:g} N/m: a leaf spring sticking between its leaves is stiffer than sliding"
            )


def _check_two_axle(w: Wagon) -> None:
    """Refuse a two-axle wagon whose axles or pitch inertia cannot be."""
    assert w.wheelbase is not None and w.carbody_pitch_inertia is not None
    if not w.wheelbase > 2 * w.wheel_radius:
        raise ParameterError(
            f"wagon.wheelbase = {w.wheelbase:g} m is not longer than the wheel's diameter {2 * w.wheel_radius:g} m "
            "(two-axle wagons have 4-10 m)"
        )
    gyration = math.sqrt(w.carbody_pitch_inertia / w.carbody_mass)
    if gyration > w.wheelbase:
        message = (
            f"wagon.carbody_pitch_inertia = {w.carbody_pitch_inertia:g} kg m^2 is implausible for a two-axle wagon, "
            f"a carbody part of {w.carbody_mass:g} kg over a wheelbase of {w.wheelbase:g} m: its radius of gyration "
            f"{gyration:.3g} m puts the mass beyond a wheelbase from the centre; plausible is about "
            f"Mc (L^2 + H^2) / 12 for a box of length L ~ 2 x wheelbase, at most Mc wheelbase^2 = "
            f"{w.carbody_mass * w.wheelbase**2:g} kg m^2"
        )
        if not take_implausible("wagon.carbody_pitch_inertia", message):
            raise ParameterError(message + " (--allow-implausible runs it as a research case)")


@dataclass(frozen=True)
class Track(Params):
    """The rail (Euler-Bernoulli or Timoshenko) on pad / sleeper mass / ballast, per unit length of rail: smeared
    (the paper's infinite continuous foundation) or on discrete sleepers.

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
    sleeper_spacing : a, distance between sleeper centres [m]; only the rail-seat load (the pad's force per
        unit length times a) depends on it, the supports being smeared
    rail_section_modulus_head, rail_section_modulus_foot : elastic section moduli of the rail about its
        horizontal neutral axis, I over the distance from it to the head's top and to the foot's bottom [m^3];
        the bending stress at the head is -M / W_head and at the foot M / W_foot (tension positive, a sagging
        moment M stretches the foot). Only the stresses depend on them; None (both) where the profile is not
        known, and then the track has no stresses
    rail_beam : the rail's beam theory: ``"euler-bernoulli"`` (the paper's, the default) or ``"timoshenko"``
        (shear deformation and rotary inertia, which matter above some 500 Hz: :mod:`wheelflat.track.continuous`)
    rail_area : A, the rail's cross-section [m^2]; the Timoshenko rail's rotary inertia per metre is m I / A
    rail_shear_modulus : G of the rail steel [Pa]
    rail_shear_coefficient : kappa, the section's shear coefficient [-]: the shear stiffness is kappa G A. The
        three are the Timoshenko rail's, and None (all) for the Euler-Bernoulli rail, which does not use them
    support : how the rail is supported: ``"continuous"`` (the paper's smeared foundation, the default) or
        ``"discrete"`` (a pad at each sleeper, ``sleeper_spacing`` apart, each sleeper a mass on its own ballast;
        the values per sleeper are those per metre times the spacing: :mod:`wheelflat.track.discrete`)
    sleeper_faults : local faults of the discrete support, each ``"missing:at=X"`` (no sleeper at track position
        X [m]), ``"pad:at=X,factor=F"`` or ``"ballast:at=X,factor=F"`` (that sleeper's pad or ballast, stiffness
        and damping, F times its neighbours'), X the track coordinate of ``--at`` (:func:`parse_sleeper_fault`)
    rail_head_radius : the rail head's crown radius across the rail [m] (UIC 60: 0.3 m), for the Hertz constant
        from the profiles (:class:`Contact`); nothing else depends on it
    bay_position : where in the sleeper bay the track position x = 0 lies, the flat's centre first meeting the
        rail, as a fraction of the spacing [-]: 0 (and 1, the next sleeper) above a sleeper, 0.5 at mid-span (the
        discrete support's; its range is the registry's)
    """

    rail_modulus: float
    rail_inertia: float
    rail_mass: float
    pad_stiffness: float
    pad_damping: float
    sleeper_mass: float
    ballast_stiffness: float
    ballast_damping: float
    sleeper_spacing: float = 0.6
    name: str = "custom"
    source: str = ""
    rail_section_modulus_head: float | None = None
    rail_section_modulus_foot: float | None = None
    rail_beam: str = "euler-bernoulli"
    rail_area: float | None = None
    rail_shear_modulus: float | None = None
    rail_shear_coefficient: float | None = None
    support: str = "continuous"
    bay_position: float = 0.0
    sleeper_faults: tuple[str, ...] = ()
    rail_head_radius: float = 0.3

    _group: ClassVar[str] = "track"

    def __post_init__(self) -> None:
        self._check_fields()
        self._store_checked()
        _check_section_moduli(self)
        _check_rail_beam(self)
        _check_support(self)
        _check_sleeper_faults(self)

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dict; without the section moduli where they are not given, and without the beam
        theory and the Timoshenko rail's section where the rail is Euler-Bernoulli's (so that such a track's
        canonical form, and the keys of its stored cases and kernels, stay what they were)."""
        d = super().to_dict()
        if self.rail_section_modulus_head is None:
            del d["rail_section_modulus_head"], d["rail_section_modulus_foot"]
        if self.rail_beam == "euler-bernoulli":
            for key in ("rail_beam", *TIMOSHENKO_SECTION):
                del d[key]
        if self.support == "continuous":
            del d["support"], d["bay_position"]
        if self.rail_head_radius == 0.3:  # UIC 60's: the canonical forms of the tracks before it stay as they were
            del d["rail_head_radius"]
        if not self.sleeper_faults:
            del d["sleeper_faults"]
        else:
            d["sleeper_faults"] = list(self.sleeper_faults)
        return d

    def replace(self, **changes: Any) -> Any:
        """A copy with ``changes``; besides the fields, the discrete support's values per rail seat and per half
        sleeper (:data:`~wheelflat.params.registry.PER_SLEEPER`: ``rail_seat_stiffness`` [N/m],
        ``rail_seat_damping`` [N s/m], ``half_sleeper_mass`` [kg], ``sleeper_ballast_stiffness`` [N/m],
        ``sleeper_ballast_damping`` [N s/m]), each setting its field per metre of rail as the value over the
        sleeper spacing (the changed one, where it is changed too)."""
        given = [k for k in changes if k in PER_SLEEPER]
        if not given:
            return super().replace(**changes)
        table = of_group("track")
        spacing = table["sleeper_spacing"].check(changes.get("sleeper_spacing", self.sleeper_spacing))
        out = dict(changes)
        for key in given:
            per_metre = PER_SLEEPER[key]
            if per_metre in changes:
                raise ParameterError(
                    f"track.{key} and track.{per_metre} give the same value twice (per rail seat or sleeper, and "
                    "per metre of rail): give one of them"
                )
            value = table[key].check(out.pop(key))
            try:
                out[per_metre] = table[per_metre].check(value / spacing)
            except ParameterError as e:  # say which value, given per sleeper, it is
                raise ParameterError(
                    f"track.{key} = {value:g} {table[key].unit} over the sleeper spacing {spacing:g} m: {e}"
                ) from None
        return super().replace(**out)

    def per_sleeper(self, spacing: float | None = None) -> dict[str, float]:
        """The foundation's values per rail seat and per half sleeper at ``spacing`` [m] (default the track's
        sleeper spacing): each value per metre of rail times the spacing, by the names of
        :data:`~wheelflat.params.registry.PER_SLEEPER` [N/m, N s/m, kg]."""
        d = self.sleeper_spacing if spacing is None else spacing
        return {key: getattr(self, per_metre) * d for key, per_metre in PER_SLEEPER.items()}

    def describe_model(self) -> str:
        """The rail's beam and its support in words where they are not the paper's (an Euler-Bernoulli rail on the
        continuous foundation: ""), e.g. "Timoshenko rail on discrete sleepers 0.6 m apart, x = 0 at mid-span"."""
        beam = "Timoshenko rail" if self.is_timoshenko else "Euler-Bernoulli rail"
        if not self.is_discrete:
            return "" if not self.is_timoshenko else f"{beam} on the continuous foundation"
        place = {0.0: "above a sleeper", 0.5: "at mid-span"}.get(self.bay_position, f"{self.bay_position:g} of a bay")
        return f"{beam} on discrete sleepers {self.sleeper_spacing:g} m apart, x = 0 {place}"

    def faulty_sleepers(self) -> list[tuple[int, str, float]]:
        """Each sleeper fault as (the sleeper's number n, at track position ``(n - bay_position) d``; its kind; its
        factor, 0 for a missing sleeper)."""
        out = []
        for text in self.sleeper_faults:
            kind, at, factor = parse_sleeper_fault(text)
            out.append((round(at / self.sleeper_spacing + self.bay_position), kind, factor))
        return out

    @property
    def is_discrete(self) -> bool:
        """Whether the rail rests on discrete sleepers (:mod:`wheelflat.track.discrete`)."""
        return self.support == "discrete"

    @property
    def is_timoshenko(self) -> bool:
        """Whether the rail is a Timoshenko beam (shear deformation and rotary inertia)."""
        return self.rail_beam == "timoshenko"

    @property
    def shear_stiffness(self) -> float:
        """kappa G A of the Timoshenko rail [N]; infinite for the Euler-Bernoulli rail."""
        if not self.is_timoshenko:
            return math.inf
        return self.rail_shear_coefficient * self.rail_shear_modulus * self.rail_area  # type: ignore[operator]

    @property
    def rotary_inertia(self) -> float:
        """rho I = m I / A, the Timoshenko rail's rotary inertia per metre [kg m]; 0 for the Euler-Bernoulli rail."""
        if not self.is_timoshenko:
            return 0.0
        return self.rail_mass * self.rail_inertia / self.rail_area  # type: ignore[operator]

    @property
    def has_stresses(self) -> bool:
        """Whether the rail's section moduli are given, and with them its bending stresses."""
        return self.rail_section_modulus_head is not None

    @property
    def bending_stiffness(self) -> float:
        """EI [N m^2]."""
        return self.rail_modulus * self.rail_inertia

    def dynamics_dict(self) -> dict[str, Any]:
        """The parameters the track's dynamics depend on (the kernels' keys): not its labels, nor, on the
        continuous support, the sleeper spacing, which only scales its rail-seat load."""
        statics = TRACK_STATICS if not self.is_discrete else tuple(k for k in TRACK_STATICS if k != "sleeper_spacing")
        return {k: v for k, v in self.to_dict().items() if k not in statics}

    @property
    def static_foundation_stiffness(self) -> float:
        """kp kb / (kp + kb): pad and ballast in series [N/m^2]."""
        return self.pad_stiffness * self.ballast_stiffness / (self.pad_stiffness + self.ballast_stiffness)


#: the track's fields its dynamics do not depend on: labels, and what only scales a reading (the sleeper
#: spacing the rail-seat load, the section moduli the stresses)
TRACK_STATICS = ("name", "source", "sleeper_spacing", "rail_section_modulus_head", "rail_section_modulus_foot",
                 "rail_head_radius")  # fmt: skip

#: the rail's beam theories (:attr:`Track.rail_beam`)
RAIL_BEAMS = ("euler-bernoulli", "timoshenko")
#: the Timoshenko rail's section data (:class:`Track`), given together and only for it
TIMOSHENKO_SECTION = ("rail_area", "rail_shear_modulus", "rail_shear_coefficient")


def _check_rail_beam(t: Track) -> None:
    """Refuse an unknown beam theory, a Timoshenko rail without its section data, data the Euler-Bernoulli rail
    would not use, and a section whose radius of gyration does not fit a rail."""
    if t.rail_beam not in RAIL_BEAMS:
        raise ParameterError(
            f"track.rail_beam = {t.rail_beam!r} is not one of 'euler-bernoulli' (the paper's rail) or 'timoshenko' "
            "(shear deformation and rotary inertia)"
        )
    given = [name for name in TIMOSHENKO_SECTION if getattr(t, name) is not None]
    if t.rail_beam == "euler-bernoulli" and given:
        raise ParameterError(
            f"track.{given[0]} is set but the rail is Euler-Bernoulli's, which does not use it: choose the "
            "Timoshenko rail (track.rail_beam = 'timoshenko', CLI --rail-beam timoshenko) or drop it"
        )
    if t.rail_beam == "timoshenko":
        missing = [name for name in TIMOSHENKO_SECTION if getattr(t, name) is None]
        if missing:
            raise ParameterError(
                f"track.rail_beam = 'timoshenko' needs {', '.join('track.' + m for m in missing)}: the rail's "
                "area [m^2], shear modulus [Pa] and shear coefficient [-] (UIC 60: 76.70e-4 m^2, 81e9 Pa, 0.4)"
            )
        gyration = math.sqrt(t.rail_inertia / t.rail_area)  # type: ignore[operator]
        if not RAIL_GYRATION[0] <= gyration <= RAIL_GYRATION[1]:
            message = (
                f"track.rail_area = {t.rail_area:g} m^2 with track.rail_inertia = {t.rail_inertia:g} m^4 gives a "
                f"radius of gyration sqrt(I / A) = {gyration * 1e3:.0f} mm; rails have "
                f"{RAIL_GYRATION[0] * 1e3:.0f} to {RAIL_GYRATION[1] * 1e3:.0f} mm (UIC 60: 63 mm): set the area of "
                "the rail whose I it is"
            )
            if not take_implausible("track.rail_area", message):
                raise ParameterError(message + " (--allow-implausible runs it as a research case)")


#: the rail's supports (:attr:`Track.support`)
SUPPORTS = ("continuous", "discrete")
#: the sleeper spacings the discrete support takes [m]: plain track has 0.5-0.75 m; beyond this range the
#: sleepers are not what the model's rigid half sleeper on its own ballast describes
DISCRETE_SPACINGS = (0.4, 1.0)


def _check_support(t: Track) -> None:
    """Refuse an unknown support, a discrete one outside the spacings it is made for, and a bay position outside
    the bay or on a continuous support (which has no bays)."""
    if t.support not in SUPPORTS:
        raise ParameterError(
            f"track.support = {t.support!r} is not one of 'continuous' (the paper's smeared foundation) or "
            "'discrete' (a pad and a sleeper on its ballast every sleeper_spacing)"
        )
    if t.support == "continuous" and t.bay_position != 0.0:
        raise ParameterError(
            f"track.bay_position = {t.bay_position:g} is set but the support is continuous, which has no sleeper "
            "bays: choose track.support = 'discrete' (CLI --support discrete) or drop it"
        )
    lo, hi = DISCRETE_SPACINGS
    if t.support == "discrete" and not lo <= t.sleeper_spacing <= hi:
        raise ParameterError(
            f"track.sleeper_spacing = {t.sleeper_spacing:g} m is outside {lo:g}-{hi:g} m, the spacings the discrete "
            "support is made for (plain track: 0.5-0.75 m; the seed track's 0.6 m)"
        )


#: the sleeper faults' kinds and the keys each takes (:func:`parse_sleeper_fault`)
SLEEPER_FAULTS = {"missing": ("at",), "pad": ("at", "factor"), "ballast": ("at", "factor")}
#: a faulty pad's or ballast's factor on its neighbours' stiffness and damping [-]: from none (a pad or ballast
#: gone, the sleeper hanging on the other) to ten times stiffer (a frozen or cemented bed)
FAULT_FACTORS = (0.0, 10.0)


def parse_sleeper_fault(text: str) -> tuple[str, float, float]:
    """A sleeper fault ``KIND:at=X[,factor=F]`` as (kind, X [m], F [-]; 0 for a missing sleeper), refusing in one
    line an unknown kind or key, a key given twice, an empty item, a missing ``at`` or ``factor`` and a factor
    outside :data:`FAULT_FACTORS`."""
    kind, colon, rest = str(text).partition(":")
    kind = kind.strip()
    if kind not in SLEEPER_FAULTS or not colon:
        raise ParameterError(
            f"sleeper fault {text!r} is not one of missing:at=X, pad:at=X,factor=F, ballast:at=X,factor=F (X the "
            "sleeper's track position [m], F the factor on its neighbours' stiffness and damping)"
        )
    values: dict[str, float] = {}
    for item in rest.split(","):
        key, eq, value = (part.strip() for part in item.partition("="))
        if not eq or key not in SLEEPER_FAULTS[kind]:
            raise ParameterError(f"sleeper fault {text!r}: {item.strip()!r} is not one of "
                                 f"{', '.join(k + '=' for k in SLEEPER_FAULTS[kind])}")  # fmt: skip
        if key in values:
            raise ParameterError(f"sleeper fault {text!r}: {key} is given twice")
        try:
            values[key] = float(value)
        except ValueError:
            raise ParameterError(f"sleeper fault {text!r}: {key} = {value!r} is not a number") from None
        if not math.isfinite(values[key]):
            raise ParameterError(f"sleeper fault {text!r}: {key} = {value} is not finite")
    missing = [k for k in SLEEPER_FAULTS[kind] if k not in values]
    if missing:
        raise ParameterError(f"sleeper fault {text!r} needs {', '.join(k + '=' for k in missing)}")
    factor = values.get("factor", 0.0)
    lo, hi = FAULT_FACTORS
    if not lo <= factor <= hi:
        raise ParameterError(f"sleeper fault {text!r}: factor = {factor:g} is outside {lo:g} to {hi:g} (the "
                             "sleeper's pad or ballast against its neighbours')")  # fmt: skip
    return kind, values["at"], factor


def _check_sleeper_faults(t: Track) -> None:
    """Faults only on the discrete support, each parsed, at most one per sleeper (their canonical forms kept)."""
    faults = tuple(t.sleeper_faults) if isinstance(t.sleeper_faults, list | tuple) else (t.sleeper_faults,)
    if not faults:
        object.__setattr__(t, "sleeper_faults", ())
        return
    if not t.is_discrete:
        raise ParameterError(
            f"track.sleeper_faults {list(faults)} need sleepers: choose track.support = 'discrete' (CLI --support "
            "discrete)"
        )
    canonical: list[str] = []
    seen: dict[int, str] = {}
    for text in faults:
        kind, at, factor = parse_sleeper_fault(text)
        sleeper = round(at / t.sleeper_spacing + t.bay_position)
        nearest = (sleeper - t.bay_position) * t.sleeper_spacing
        if abs(at - nearest) > 0.25 * t.sleeper_spacing:
            raise ParameterError(
                f"sleeper fault {text!r}: no sleeper at x = {at:g} m; the nearest are at "
                f"{nearest - t.sleeper_spacing:.4g}, {nearest:.4g} and {nearest + t.sleeper_spacing:.4g} m (every "
                f"{t.sleeper_spacing:g} m, x = 0 at {t.bay_position:g} of a bay)"
            )
        if sleeper in seen:
            raise ParameterError(f"sleeper faults {seen[sleeper]!r} and {text!r} are on the same sleeper, at "
                                 f"x = {nearest:.4g} m: give one")  # fmt: skip
        seen[sleeper] = text
        canonical.append(f"{kind}:at={nearest:.6g}" + ("" if kind == "missing" else f",factor={factor:g}"))
    object.__setattr__(t, "sleeper_faults", tuple(canonical))


#: the radii of gyration sqrt(I / A) of rails about their horizontal axis [m]: from light rails (30E1, about 40
#: mm) to heavy ones (UIC 60: 63 mm; 136RE: about 70 mm), with a margin
RAIL_GYRATION = (0.03, 0.1)

#: the rail heights that a rail's section moduli may imply, I / W_head + I / W_foot [m]: from light rails
#: (30E1, 108 mm) to the heaviest and to grooved tram rails (about 190 mm), with a margin
RAIL_HEIGHTS = (0.05, 0.3)


def _check_section_moduli(t: Track) -> None:
    """Refuse one section modulus without the other, or moduli that do not fit the rail's second moment."""
    head, foot = t.rail_section_modulus_head, t.rail_section_modulus_foot
    if (head is None) != (foot is None):
        given, missing = ("head", "foot")[:: 1 if head is not None else -1]
        raise ParameterError(
            f"track.rail_section_modulus_{given} is set but track.rail_section_modulus_{missing} is not: the "
            "rail's stresses need both (W_head, W_foot [m^3])"
        )
    if head is None or foot is None:
        return
    height = t.rail_inertia / head + t.rail_inertia / foot
    if not RAIL_HEIGHTS[0] <= height <= RAIL_HEIGHTS[1]:
        raise ParameterError(
            f"track.rail_section_modulus_head = {head:g} m^3 and _foot = {foot:g} m^3 with track.rail_inertia = "
            f"{t.rail_inertia:g} m^4 make a rail {height * 1e3:.0f} mm high (I / W_head + I / W_foot); plausible is "
            f"{RAIL_HEIGHTS[0] * 1e3:.0f} to {RAIL_HEIGHTS[1] * 1e3:.0f} mm: set the moduli of the rail whose I it "
            "is (UIC 60: I 3055 cm^4, W_head 335.5 cm^3, W_foot 377.4 cm^3)"
        )


@dataclass(frozen=True)
class Contact(Params):
    """Wheel/rail contact (Eqs. 8-11).

    Attributes
    ----------
    law : ``"hertz"`` (Q = CH delta^(3/2), Eq. 11; the default) or ``"linear"`` (Eq. 8 with kH = Qo/delta_o, the
        paper's linearisation)
    hertz_constant : CH [N/m^1.5]; the paper's by default (its wheels of 0.5 m on its rail); None: from the
        wheel's and the rail head's profile radii by Hertz's elliptical contact
        (:func:`wheelflat.model.contact.hertz_constant_from_profiles`), which the case makes
        (:class:`wheelflat.model.scenario.Scenario`) and names in ``hertz_from``
    stiffness : kH override for the linear law [N/m]; ``None`` takes Eqs. (9)-(10)
    poisson_ratio : nu of the wheel's and the rail's steel [-], for CH from the profiles
    hertz_from : how CH was made where it was made from the profiles (the radii, E and nu), else ""
    """

    law: ContactLaw = DEFAULT_CONTACT_LAW
    hertz_constant: float | None = 11.86e10
    stiffness: float | None = None
    poisson_ratio: float = 0.3
    hertz_from: str = ""

    _group: ClassVar[str] = "contact"

    def __post_init__(self) -> None:
        if self.law not in ("linear", "hertz"):
            raise ParameterError(f"contact.law = {self.law!r} is not one of 'linear', 'hertz'")
        self._check_fields()
        if self.stiffness is not None and self.law == "hertz":
            raise ParameterError(
                f"contact.stiffness = {float(self.stiffness):g} N/m (kH) is the linear law's stiffness and does "
                "nothing for the hertz law, which takes contact.hertz_constant (CH) [N/m^1.5]"
            )
        self._store_checked()

    @property
    def constant(self) -> float:
        """CH [N/m^1.5] as made; refused while it is still to be made from the profiles, which a case does
        (:class:`wheelflat.model.scenario.Scenario`)."""
        if self.hertz_constant is None:
            raise ParameterError("contact.hertz_constant is to be made from the profiles: build the case with it")
        return self.hertz_constant

    @property
    def from_profiles(self) -> bool:
        """Whether CH is to be made from the wheel's and the rail head's profiles (not yet made)."""
        return self.hertz_constant is None

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dict; the Poisson ratio and the note on CH only where CH is made from the
        profiles (so that a given CH's canonical form, and the keys of stored cases, stay what they were)."""
        d = super().to_dict()
        if not self.hertz_from and self.hertz_constant is not None:
            del d["poisson_ratio"], d["hertz_from"]
        elif not self.hertz_from:
            del d["hertz_from"]
        return d


def _check_input(value: object, shape: str) -> None:
    if value not in FLAT_INPUTS:
        raise ParameterError(
            f"flat.input = {value!r} is not one of 'raw' (the radial deviation at the nominal contact point) or "
            f"'trajectory' (the wheel centre's path over the {shape} flat)"
        )


class _Flat(Params):
    """What the flat shapes share: their registry group, their name, and a canonical form that says which
    shape it is."""

    _group: ClassVar[str] = "flat"
    #: the shape's name (``--flat-shape``)
    shape: ClassVar[str] = ""

    def to_dict(self) -> dict[str, Any]:
        return {"shape": self.shape} | super().to_dict()

    def _check_shape(self, *names: str) -> None:
        """Check the named sizes, the angle and the input; keep plain floats."""
        table = of_group("flat")
        for name in names:
            table[name].check(getattr(self, name))
        angle = getattr(self, "angle", math.pi)
        hint = ""
        if isinstance(angle, int | float) and not isinstance(angle, bool) and 2 * math.pi < angle <= 360:
            hint = f"is it in degrees? {angle:g} deg = {math.radians(angle):.4g} rad (the API takes radians)"
        table["angle"].check(angle, hint)
        _check_input(self.input, self.shape)  # type: ignore[attr-defined]
        self._store_checked()


@dataclass(frozen=True)
class Flat(_Flat):
    """Wheel flat of the paper, Eq. (12): r = e/2 (1 - cos(pi x0 / l)) over 0 <= x0 <= 2l.

    Attributes
    ----------
    depth : e [m]
    length : 2l, the whole length of the flat [m]
    input : ``"raw"`` (default: the profile fed straight into the contact, as the paper does) or
        ``"trajectory"`` (the path of the wheel centre over it, :mod:`wheelflat.inputs.wheel_profile`)
    angle : the wheel's rotation from the start at which the flat's centre meets the rail [rad]; pi, half a
        revolution, as Eqs. (13)-(15) have it
    """

    depth: float = 0.2e-3
    length: float = 60e-3
    input: FlatInput = "raw"
    angle: float = math.pi

    shape: ClassVar[str] = "cosine"

    def __post_init__(self) -> None:
        _check_depth_length(self)
        self._check_shape()


def _check_depth_length(flat: Flat | RoundedFlat) -> None:
    table = of_group("flat")
    for name in ("depth", "length"):
        value = getattr(flat, name)
        swapped = ""
        if name == "depth" and isinstance(value, int | float) and isinstance(flat.length, int | float):
            if value > flat.length:
                swapped = "are depth and length swapped?"
        table[name].check(value, swapped)
    if flat.depth > flat.length:
        raise ParameterError(
            f"flat.depth = {flat.depth * 1e3:g} mm is larger than flat.length = {flat.length * 1e3:g} mm; "
            "are depth and length swapped?"
        )


@dataclass(frozen=True)
class NewFlat(_Flat):
    """A new flat: the chord of length L cut from the wheel circle, as a wheel slide leaves it (issue 14).

    Its depth is the chord's sagitta, ``R - sqrt(R^2 - (L/2)^2)``, which the wheel's radius sets
    (:func:`wheelflat.params.geometry.chord_sagitta`): 0.90 mm for 60 mm on the Esx wheel (R = 0.5 m).

    Attributes
    ----------
    length : L, the chord [m]
    input : ``"trajectory"`` (default: the wheel centre's path, pivoting on the edges) or ``"raw"``
    angle : the wheel's rotation at which the chord's middle meets the rail [rad]; default pi
    """

    length: float = 60e-3
    input: FlatInput = "trajectory"
    angle: float = math.pi

    shape: ClassVar[str] = "new"

    def __post_init__(self) -> None:
        self._check_shape("length")


@dataclass(frozen=True)
class RoundedFlat(_Flat):
    """A worn flat: the edges of a new flat rounded off by traffic, ``delta = d/2 (1 - cos(2 pi s / L))`` over
    the arc 0 <= s <= L of the circumference (the haversine flat of Wu & Thompson, J. Sound Vib. 251 (2002)
    115-139; the paper's Eq. 12 is the same curve).

    It differs from the paper's :class:`Flat` in what it is fed through by default: the wheel centre's path.
    :meth:`worn_from` gives the rounded flat a new flat of chord L0 turns into when it keeps its depth and
    grows to the length L (the relation commonly attributed to Wu & Thompson 2002, not yet checked against
    their text).

    Attributes
    ----------
    depth : d [m]
    length : L, along the circumference [m]
    input : ``"trajectory"`` (default) or ``"raw"``
    angle : the wheel's rotation at which its middle meets the rail [rad]; default pi
    """

    depth: float = 0.9e-3
    length: float = 100e-3
    input: FlatInput = "trajectory"
    angle: float = math.pi

    shape: ClassVar[str] = "rounded"

    def __post_init__(self) -> None:
        _check_depth_length(self)
        self._check_shape()

    @classmethod
    def worn_from(cls, new_length: float, length: float, wheel_radius: float, **kw: Any) -> RoundedFlat:
        """The rounded flat of length ``length`` [m] that a new flat of chord ``new_length`` [m] wears into on a
        wheel of radius ``wheel_radius`` [m], keeping its depth, the chord's sagitta [m]."""
        of_group("flat")["length"].check(new_length)
        if not 0 < new_length < 2 * wheel_radius:
            raise ParameterError(
                f"new flat length = {new_length * 1e3:g} mm is not shorter than the wheel's diameter "
                f"{2 * wheel_radius * 1e3:g} mm"
            )
        if length < new_length:
            raise ParameterError(
                f"flat.length = {length * 1e3:g} mm is shorter than the new flat's {new_length * 1e3:g} mm: a flat "
                "grows longer as its edges wear"
            )
        return cls(depth=chord_sagitta(wheel_radius, new_length), length=length, **kw)


@dataclass(frozen=True)
class ProfileFlat(_Flat):
    """A measured out-of-round wheel: the depth of the tread below the nominal circle sampled around the whole
    wheel (:func:`wheelflat.inputs.profile_csv.read_profile` reads it from a CSV file; any number of defects).

    Attributes
    ----------
    angles : sample angles from the point in contact at the start, increasing over [0, 2 pi) [rad]
    depths : depth below the nominal circle at each angle, >= 0 [m]; linear between samples, periodic
    input : ``"trajectory"`` (default) or ``"raw"``
    source : where it came from (the file's name), for the provenance
    file_sha256 : SHA-256 of the file read [hex], or "" for a profile given as arrays
    """

    angles: tuple[float, ...] = field(default=(), repr=False)
    depths: tuple[float, ...] = field(default=(), repr=False)
    input: FlatInput = "trajectory"
    source: str = ""
    file_sha256: str = ""

    shape: ClassVar[str] = "profile"

    def __post_init__(self) -> None:
        a, d = check_measured(self.angles, self.depths)
        object.__setattr__(self, "angles", tuple(float(x) for x in a))
        object.__setattr__(self, "depths", tuple(float(x) for x in d))
        _check_input(self.input, self.shape)

    @property
    def sha256(self) -> str:
        """SHA-256 of the samples as float64 [hex]: what the case is, whatever file it came from."""
        return samples_sha256(self.angles, self.depths)

    def to_dict(self) -> dict[str, Any]:
        return {"shape": self.shape, "input": self.input, "samples": len(self.angles), "sha256": self.sha256,
                "source": self.source, "file_sha256": self.file_sha256}  # fmt: skip


def samples_sha256(*columns: tuple[float, ...]) -> str:
    """SHA-256 of sampled columns, one after another, as little-endian float64 [hex] (a measured profile's
    identity, whatever file it came from)."""
    h = hashlib.sha256()
    for values in columns:
        h.update(struct.pack(f"<{len(values)}d", *values))
    return h.hexdigest()


#: the flat shapes by name (``--flat-shape``)
FLAT_SHAPES: dict[str, type[Flat] | type[NewFlat] | type[RoundedFlat] | type[ProfileFlat]] = {
    "cosine": Flat, "new": NewFlat, "rounded": RoundedFlat, "profile": ProfileFlat,
}  # fmt: skip
AnyFlat = Flat | NewFlat | RoundedFlat | ProfileFlat


@dataclass(frozen=True)
class SolverSettings(Params):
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

    _group: ClassVar[str] = "solver"

    def __post_init__(self) -> None:
        self._check_fields()
        if not isinstance(self.wavenumbers, numbers.Integral) or isinstance(self.wavenumbers, bool):
            raise ParameterError(f"solver.wavenumbers = {self.wavenumbers!r} must be a whole number")
        self._store_checked()

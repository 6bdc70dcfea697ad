"""The cases of a study: each one's scenario, built from the spec, and its key.

A case is known by :func:`case_key`, the hash of its scenario's canonical form (:meth:`Scenario.to_dict`,
names and sources of the parameter sets left out: they do not change a result) with the solver settings and
the versions of what computes it. The parts that repeat across the cases of a study (the presets, equal
contact laws and flats) are built once by a :class:`CaseBuilder` that lives as long as the study, so a batch
of cases pickles each part once.
"""

from __future__ import annotations

import hashlib
import json
from collections import defaultdict
from typing import Any

from .._util.version import __version__
from ..model.scenario import Scenario
from ..params import presets
from ..params.parameters import (
    AnyFlat,
    Contact,
    Flat,
    NewFlat,
    ParameterError,
    RoundedFlat,
    SolverSettings,
    Track,
    Wagon,
)
from ..solve.reference import MARCH_VERSION
from ..track.kernel import KERNEL_VERSION
from .spec import NAMED_AXES, SweepSpec, canonical_parameter, flat_case

#: most cases a study may have unless asked (``max_cases``, ``--max-cases``): a slipped range step would
#: otherwise build millions of cases before anything is said
MAX_CASES = 1_000_000
#: the fields of a parameter set that label it and do not change a result
LABELS = ("name", "source")


def dimension_name(axis: str) -> str:
    """Axis name -> dataset dimension name: ``wagon.suspension_stiffness`` -> ``wagon_suspension_stiffness``;
    ``contact.stiffness`` -> ``contact_stiffness_axis``, since ``contact_stiffness`` is a metric variable (a
    dimension and a variable of one name cannot be written)."""
    from ..model.metrics import STUDY_VARIABLES

    name = axis.replace(".", "_")
    return f"{name}_axis" if name in STUDY_VARIABLES else name


class CaseBuilder:
    """Builds the scenarios of one study's cases: presets, then the spec's fixed values, then the case's axes.

    Equal parts of different cases are one object (frozen parameters): built once, and pickled once per
    batch instead of once per case. The objects are held by the builder, not by the module: a new study
    starts from nothing.
    """

    def __init__(self, spec: SweepSpec) -> None:
        self.spec = spec
        self._parts: dict[Any, Any] = {}

    def _one(self, obj: Any) -> Any:
        return self._parts.setdefault(obj, obj)

    def _preset(self, group: str, name: str) -> Wagon | Track:
        key = (group, "preset", name)
        if key not in self._parts:
            self._parts[key] = self._one(presets.wagon(name) if group == "wagon" else presets.track(name))
        return self._parts[key]  # type: ignore[no-any-return]

    def parts(self, case: dict[str, Any]) -> tuple[Wagon, Track, Contact, AnyFlat, float]:
        """The model parameters (SI) of one case."""
        spec = self.spec
        groups: dict[str, Any] = {
            "wagon": self._preset("wagon", case["wagon"]),
            "track": self._preset("track", case.get("track", spec.track)),
            "contact": self._one(Contact(law=case["contact"])),
        }
        changes: dict[str, dict[str, Any]] = defaultdict(dict)
        for name, value in spec.base.items():  # a parameter file's fixed values, then the case's axes
            group, _, fld = name.partition(".")
            changes[group][fld] = value
        for name, value in case.items():
            if name not in NAMED_AXES:
                group, fld = canonical_parameter(name).split(".")
                changes[group][fld] = value
        for group, ch in changes.items():
            if group == "contact":
                groups[group] = self._one(Contact(law=case["contact"], **ch))
                continue
            if "rail_beam" in ch:  # the beam first (the seed track's UIC 60 rail takes its Timoshenko section)
                groups[group] = presets.with_rail_beam(groups[group], ch.pop("rail_beam"))
            groups[group] = self._one(groups[group].replace(**ch) if ch else groups[group])
        flat = self._one(swept_flat(case, groups["wagon"].wheel_radius))
        return groups["wagon"], groups["track"], groups["contact"], flat, case["speed"] / 3.6

    def scenario(self, case: dict[str, Any]) -> Scenario:
        """The scenario of one case, checked as a whole."""
        return Scenario(*self.parts(case))


def swept_flat(case: dict[str, Any], wheel_radius: float | None = None) -> AnyFlat:
    """The flat of a study's case: its shape (default the paper's), sizes [mm] and input (default the
    shape's own). A new flat's depth follows from its length, whatever ``flat_depth`` says. A case of the flat
    axis (:func:`wheelflat.study.spec.flat_case`) is its own shape and sizes; a rounded one given by the new
    flat it wore from (``new_length``) takes the wheel's radius [m]."""
    if "flat" in case:
        return case_flat(flat_case(case["flat"]), wheel_radius)
    shape, length = case.get("flat_shape", "cosine"), case["flat_length"] * 1e-3
    mode = {"input": case["flat_input"]} if "flat_input" in case else {}
    if shape == "new":
        return NewFlat(length=length, **mode)
    cls = RoundedFlat if shape == "rounded" else Flat
    return cls(depth=case["flat_depth"] * 1e-3, length=length, **mode)


def case_flat(case: dict[str, Any], wheel_radius: float | None) -> AnyFlat:
    """The flat of a flat case (:func:`wheelflat.study.spec.flat_case`, sizes in mm)."""
    mode = {"input": case["input"]} if "input" in case else {}
    length = case["length"] * 1e-3
    if case["shape"] == "new":
        return NewFlat(length=length, **mode)
    if case["shape"] == "rounded" and "new_length" in case:
        if wheel_radius is None:
            raise ParameterError("a rounded flat worn from a new one needs the wheel's radius")
        return RoundedFlat.worn_from(case["new_length"] * 1e-3, length, wheel_radius, **mode)
    cls = RoundedFlat if case["shape"] == "rounded" else Flat
    return cls(depth=case["depth"] * 1e-3, length=length, **mode)


def case_parameters(spec: SweepSpec, case: dict[str, Any]) -> tuple[Wagon, Track, Contact, AnyFlat, float]:
    """The model parameters (SI) of one case: presets, then the case's ``--set`` values."""
    return CaseBuilder(spec).parts(case)


def case_scenario(spec: SweepSpec, case: dict[str, Any]) -> Scenario:
    """The scenario of one case (SI): presets, then the case's ``--set`` values; checked as a whole."""
    return CaseBuilder(spec).scenario(case)


def canonical_case(scenario: Scenario, settings: SolverSettings) -> dict[str, Any]:
    """What defines a case's result, as plain data: the scenario's canonical form without the labels of its
    parameter sets, the solver settings, and the versions of wheelflat, its kernel and its march."""
    doc = scenario.to_dict()
    for part in doc.values():
        if isinstance(part, dict):
            for label in LABELS:
                part.pop(label, None)
    return {"scenario": doc, "settings": settings.to_dict(), "v": [__version__, KERNEL_VERSION, MARCH_VERSION]}


def case_key(scenario: Scenario, settings: SolverSettings) -> str:
    """Hash of everything that defines a case's result: SHA-256 of :func:`canonical_case` as sorted-key JSON
    (floats as Python writes them, which read back to the same number) [32 hex digits]."""
    return case_keys([scenario], settings)[0]


def case_keys(scenarios: list[Scenario], settings: SolverSettings) -> list[str]:
    """:func:`case_key` of each scenario. The JSON of :func:`canonical_case` is put together from its parts,
    each part written once per call (a study's cases share their parts: :class:`CaseBuilder`); the test
    suite holds it to ``json.dumps(canonical_case(...), sort_keys=True)``."""
    written: dict[int, str] = {}
    held = []  # the parts whose id is a key of ``written``, alive until the end of the call

    def part(obj: Any) -> str:
        text = written.get(id(obj))
        if text is None:
            doc = {k: v for k, v in obj.to_dict().items() if k not in LABELS}
            text = written[id(obj)] = json.dumps(doc, sort_keys=True, separators=(",", ":"))
            held.append(obj)
        return text

    tail = (
        f',"settings":{json.dumps(settings.to_dict(), sort_keys=True, separators=(",", ":"))},'
        f'"v":{json.dumps([__version__, KERNEL_VERSION, MARCH_VERSION], separators=(",", ":"))}}}'
    )
    keys = []
    for sc in scenarios:
        if sc.more_flats or sc.rail:  # not a study's case today: written whole
            text = json.dumps(canonical_case(sc, settings), sort_keys=True, separators=(",", ":"))
            keys.append(hashlib.sha256(text.encode()).hexdigest()[:32])
            continue
        doc = (
            f'{{"scenario":{{"contact":{part(sc.contact)},"flat":{part(sc.flat)},"speed_m_s":{json.dumps(sc.speed)},'
            f'"track":{part(sc.track)},"wagon":{part(sc.wagon)}}}{tail}'
        )
        keys.append(hashlib.sha256(doc.encode()).hexdigest()[:32])
    return keys


def describe(case: dict[str, Any]) -> str:
    """A case in words, with the CLI's units (for messages)."""
    units = {"speed": " km/h", "flat_depth": " mm", "flat_length": " mm"}
    return ", ".join(f"{k}={v:g}{units.get(k, '')}" if isinstance(v, float) else f"{k}={v}" for k, v in case.items())

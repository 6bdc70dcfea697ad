"""One registry per kind of name: the parameters (ranges used by validation, docs) and the input kinds."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import wheelflat
from wheelflat import Contact, Flat, ParameterError, SolverSettings, presets
from wheelflat.inputs.rail import DippedJoint, RailDip
from wheelflat.inputs.table import INPUT_KINDS, Inputs
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import compile_system
from wheelflat.params.registry import GROUPS, PARAMETERS, PER_SLEEPER, QUANTITIES, markdown_table, of_group

DOCS = Path(__file__).resolve().parents[2] / "docs"
# the objects each group's values are tried on: a preset or the defaults
BASES = {
    "wagon": presets.wagon("esx-loaded"),
    "track": presets.track("ballasted-concrete"),
    "contact": Contact(law="linear"),  # the group's every field, kH the linear law's included
    "flat": Flat(),
    "solver": SolverSettings(),
    "rail": DippedJoint(),
}
# a group whose fields several classes share: the class each field is tried on
RAIL = (DippedJoint(), RailDip())


def base_of(group: str, field: str):
    if group == "wagon" and field in ("wheelbase", "carbody_pitch_inertia"):
        # a two-axle wagon that takes either range's ends: the heaviest carbody part, so that the largest
        # inertia has a radius of gyration (14 m) within the wheelbase, and the least inertia, so that the
        # shortest wheelbase holds it, on wheels of less than its 1 m diameter
        return BASES["wagon"].replace(carbody_mass=50e3, wheelbase=15.0, carbody_pitch_inertia=100.0, wheel_radius=0.45)
    if group == "wagon" and field in ("bogie_spacing", "bogie_mass", "bogie_pitch_inertia", "secondary_stiffness"):
        # a bogie wagon that takes each range's ends: bogies of 2 m axle spacing on 0.9 m wheels (the shortest
        # bogie spacing, 3 m, clears them), the heaviest frame with the least inertia (the largest inertia's radius
        # of gyration, 2 m, within the axle spacing; the lightest frame's, 0.3 m, likewise), a carbody part whose
        # radius of gyration (0.5 m) the shortest bogie spacing holds
        return presets.wagon("y25-empty").replace(wheelbase=2.0, wheel_radius=0.45, bogie_mass=5e3,
                                                  bogie_pitch_inertia=10.0, carbody_pitch_inertia=1575.0)  # fmt: skip
    if group == "wagon" and field == "friction_series_stiffness":
        # the link law, over the softest spring, which every series stiffness of the range may stiffen
        return BASES["wagon"].replace(suspension="link", suspension_stiffness=1e4, friction_series_stiffness=1e6)
    if group == "track" and field == "rail_inertia":
        # a rail of unknown profile: the preset's section moduli fit its own I only (a 172 mm high rail)
        return BASES["track"].replace(rail_section_modulus_head=None, rail_section_modulus_foot=None)
    if group == "track" and field.startswith("rail_section_modulus"):
        # a rail 100 mm high that is symmetric about its neutral axis, its I scaled with the modulus tried:
        # the range's ends of I and W fit each other (I = W x 50 mm; within I's own range beyond them)
        def base(value: float):
            w = min(max(value, 2e-5), 2e-3)  # the range's nearest end
            return BASES["track"].replace(rail_section_modulus_head=w, rail_section_modulus_foot=w,
                                          rail_inertia=w * 0.05)  # fmt: skip

        return base
    if group == "track" and field in PER_SLEEPER:
        # sleepers 1 m apart, where each value per sleeper is its value per metre, whose range holds its range
        return presets.track("ballasted-concrete-sleepers").replace(sleeper_spacing=1.0)
    if group == "track" and field == "bay_position":
        return presets.track("ballasted-concrete-sleepers")  # the bays are the discrete support's
    if group == "track" and field == "rail_area":
        # a Timoshenko rail of unknown profile whose I keeps its radius of gyration at 60 mm for the area tried
        def rail(value: float):
            a = min(max(value, 2e-3), 1.5e-2)  # the range's nearest end
            return presets.track("ballasted-concrete-timoshenko").replace(
                rail_section_modulus_head=None, rail_section_modulus_foot=None, rail_area=a, rail_inertia=a * 0.06**2
            )

        return rail
    if group == "track" and field in ("rail_shear_modulus", "rail_shear_coefficient"):
        return presets.track("ballasted-concrete-timoshenko")
    if group == "rail":
        return next(b for b in RAIL if field in {f.name for f in dataclasses.fields(b)})
    return BASES[group]


def test_every_numeric_field_of_every_parameter_class_is_registered_and_nothing_else():
    for group, base in BASES.items():
        numeric = set()
        for b in RAIL if group == "rail" else (base,):
            numeric |= {
                f.name
                for f in dataclasses.fields(b)
                if f.name
                not in (
                    "name",
                    "source",
                    "law",
                    "input",
                    "suspension",
                    "rail_beam",
                    "support",
                    "sleeper_faults",
                    "hertz_from",
                )  # fmt: skip
            }
        settable_only = set(PER_SLEEPER) if group == "track" else set()  # values per sleeper: they set a field
        assert set(of_group(group)) - settable_only == numeric, group
    assert set(QUANTITIES) - {f"{g}.{f}" for g in BASES for f in of_group(g)} == {"case.speed"}
    assert {p.group for p in PARAMETERS.values()} == set(GROUPS)


@pytest.mark.parametrize("name", [n for n in QUANTITIES if not n.startswith("case.")])
def test_the_registered_range_is_the_range_the_class_accepts(name):
    # the ends of the range are accepted and a value 1 % beyond either end is refused, in one line naming the
    # parameter: validation reads the registry, it has no range of its own
    p = QUANTITIES[name]
    make = base_of(p.group, p.field)
    whole = p.field == "wavenumbers"
    for value, ok in ((p.lo, True), (p.hi, True), (p.lo - 0.01 * max(abs(p.lo), 1e-3 * p.hi), False),
                      (p.hi * 1.01, False)):  # fmt: skip
        base = make(value) if callable(make) else make
        value = round(value) if whole and ok else value
        changes = {p.field: value}
        if p.group == "flat" and p.field == "length" and value < base.depth:
            changes["depth"] = 0.0  # keep the depth below the length
        if ok:
            made = base.replace(**changes)
            got = made.per_sleeper()[p.field] if p.field in PER_SLEEPER else getattr(made, p.field)
            assert got == pytest.approx(value)
        else:
            with pytest.raises(ParameterError, match=rf"^{p.name} = ") as e:
                base.replace(**changes)
            assert "\n" not in str(e.value) and "plausible range" in str(e.value)


def test_speed_range_is_the_registry_s():
    p = QUANTITIES["case.speed"]
    # (the upper end itself lies above the preset track's critical-speed limit, refused on its own ground)
    assert Scenario.build(speed=f"{p.lo * 1.01} m/s").speed == pytest.approx(p.lo * 1.01)
    for bad in (p.lo, p.hi * 1.01):
        with pytest.raises(ParameterError, match=rf"plausible range \({p.lo:g}, {p.hi:g}\] m/s"):
            Scenario.build(speed=f"{bad} m/s")


def test_the_site_s_parameter_table_is_made_from_the_registry_with_every_parameter():
    # the site includes the table its build makes (docs/_ext/wheelflat_docs.py), so none is copied by hand
    assert "_work/generated/parameters.md" in (DOCS / "reference" / "parameters.md").read_text()
    rows = [line for line in markdown_table().splitlines() if line.startswith("| `")]
    assert [row.split("`")[1] for row in rows] == list(QUANTITIES)


def test_a_prefix_slip_is_named():
    with pytest.raises(ParameterError, match=r"did you mean 2\.57e\+06 N/m \(off by a factor 1e3\)"):
        presets.wagon("esx-loaded").replace(suspension_stiffness=2570.0)
    with pytest.raises(ParameterError, match=r"flat.depth = 70 mm \(0.07 m\).*swapped"):
        Flat(depth=0.07, length=0.06)


def test_input_kinds_have_distinct_codes_and_their_columns():
    codes = [k.code for k in INPUT_KINDS.values()]
    assert len(set(codes)) == len(codes)
    system = compile_system(Scenario.build(speed_kmh=60), SolverSettings(revolutions=0.6))
    for code, row in zip(system.inputs.kind, system.inputs.params, strict=True):
        kind = next(k for k in INPUT_KINDS.values() if k.code == code)
        assert row.size >= len(kind.columns)


@pytest.mark.parametrize("solver", ["reference", "fast"])
def test_an_input_kind_a_solver_does_not_evaluate_is_refused_not_dropped(solver, monkeypatch):
    # a term of an unknown kind would add nothing to r, silently: both solvers refuse it in one line
    from wheelflat import api

    real = compile_system

    def with_unknown_kind(scenario, settings):
        s = real(scenario, settings)
        inp = s.inputs
        odd = Inputs(inp.wheel, np.full_like(inp.kind, 99), inp.params, inp.impact_term)
        return dataclasses.replace(s, inputs=odd)

    monkeypatch.setattr(api, "compile_system", with_unknown_kind)
    with pytest.raises(ParameterError, match=r"input kind\(s\) \[99\] are not evaluated by") as e:
        wheelflat.simulate(solver=solver, speed_kmh=60, revolutions=0.3)
    assert "\n" not in str(e.value)


def test_the_site_s_metrics_table_is_made_from_the_registry_with_every_metric():
    from wheelflat.model.metrics import METRICS
    from wheelflat.model.metrics import markdown_table as metrics_table

    assert "_work/generated/metrics.md" in (DOCS / "reference" / "metrics.md").read_text()
    rows = [line for line in metrics_table().splitlines() if line.startswith("| `")]
    assert [row.split("`")[1] for row in rows] == list(METRICS)

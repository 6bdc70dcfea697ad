"""The cases of a study: built from the spec, keyed by their scenario's canonical form (no Dask here)."""

from __future__ import annotations

import hashlib
import json

import pytest

from wheelflat import ParameterError, SolverSettings, presets
from wheelflat.model.scenario import Scenario
from wheelflat.study.cases import CaseBuilder, canonical_case, case_key, case_keys
from wheelflat.study.spec import build_spec

SPEC = build_spec(options={"speed": "60,90", "flat_depth": "0.2,0.4", "wagon": "esx-loaded,esx-empty"})


def _scenarios():
    builder = CaseBuilder(SPEC)
    return [builder.scenario(c) for c in SPEC.cases()]


def test_the_key_is_the_hash_of_the_canonical_form():
    # the fast assembly of the JSON (each shared part written once) is the sorted-key JSON of canonical_case
    s = SPEC.settings
    for sc, key in zip(_scenarios(), case_keys(_scenarios(), s), strict=True):
        doc = json.dumps(canonical_case(sc, s), sort_keys=True, separators=(",", ":"))
        assert key == hashlib.sha256(doc.encode()).hexdigest()[:32] == case_key(sc, s)


def test_the_key_changes_with_every_number_and_not_with_a_label():
    base = Scenario.build(speed_kmh=90)
    s = SolverSettings()
    key = case_key(base, s)
    changed = [
        base.replace(speed=base.speed * (1 + 1e-15)),
        base.replace(wagon=base.wagon.replace(suspension_stiffness=base.wagon.suspension_stiffness * 1.001)),
        base.replace(track=base.track.replace(pad_damping=base.track.pad_damping + 1.0)),
        base.replace(contact=base.contact.replace(law="linear")),
        base.replace(flat=base.flat.replace(length=0.061)),
    ]
    keys = {case_key(c, s) for c in changed} | {case_key(base, s.replace(dt=5e-6))}
    assert key not in keys and len(keys) == len(changed) + 1
    relabelled = base.replace(wagon=base.wagon.replace(name="mine", source="a note"),
                              track=base.track.replace(name="other", source=""))  # fmt: skip
    assert case_key(relabelled, s) == key


def test_equal_parts_of_a_study_are_one_object_held_by_the_builder():
    scenarios = _scenarios()
    assert len({id(sc.track) for sc in scenarios}) == 1
    assert len({id(sc.wagon) for sc in scenarios}) == 2
    assert len({id(sc.flat) for sc in scenarios}) == 2
    # a new builder starts from nothing: no module-level cache hands out the objects of an earlier study
    assert CaseBuilder(SPEC).scenario(SPEC.cases()[0]).track is not scenarios[0].track
    assert scenarios[0].track == presets.track(SPEC.track)


def test_a_case_of_a_wagon_preset_equals_the_preset():
    sc = CaseBuilder(SPEC).scenario({"wagon": "esx-empty", "speed": 60.0, "flat_depth": 0.2, "flat_length": 60.0,
                                     "contact": "linear"})  # fmt: skip
    assert sc.wagon == presets.wagon("esx-empty") and sc.speed == pytest.approx(60 / 3.6)


def test_the_flat_shape_and_input_are_axes_only_where_given():
    from wheelflat import Flat, NewFlat, ParameterError, RoundedFlat

    assert "flat_shape" not in SPEC.axes and "flat_input" not in SPEC.axes  # older studies keep their dims
    spec = build_spec(options={"flat_shape": "cosine,new,rounded", "flat_input": "raw,trajectory"})
    builder = CaseBuilder(spec)
    flats = {(c["flat_shape"], c["flat_input"]): builder.scenario(c).flat for c in spec.cases()}
    assert flats["cosine", "raw"] == Flat(depth=0.2e-3, length=0.06)
    assert flats["new", "trajectory"] == NewFlat(length=0.06)
    assert flats["rounded", "raw"] == RoundedFlat(depth=0.2e-3, length=0.06, input="raw")
    # each case keyed by its own flat: six shapes and inputs, six keys
    assert len(set(case_keys([builder.scenario(c) for c in spec.cases()], spec.settings))) == 6
    with pytest.raises(ParameterError, match="a new flat's depth follows from its length"):
        build_spec(options={"flat_shape": "new", "flat_depth": "0.2,0.4"})
    with pytest.raises(ParameterError, match="--flat-shape = 'oval' is not one of cosine, new, rounded"):
        build_spec(options={"flat_shape": "new,oval"})


def test_a_study_takes_the_two_axle_wagons_and_their_parameters_as_axes():
    # issue 15: the two-axle presets on the wagon axis and the wheelbase as a --set axis; each case is its
    # wagon with the value, and the keys tell the cases apart
    spec = build_spec(options={"speed": "60", "wagon": "esx-loaded-two-axle,esx-empty-two-axle"},
                      sets=["wagon.wheelbase=4.85,5.4"])  # fmt: skip
    builder = CaseBuilder(spec)
    scenarios = [builder.scenario(c) for c in spec.cases()]
    assert len(scenarios) == 4
    got = sorted((sc.wagon.carbody_mass, sc.wagon.wheelbase) for sc in scenarios)
    assert got == [(4200.0, 4.85), (4200.0, 5.4), (18700.0, 4.85), (18700.0, 5.4)]
    assert all(sc.wagon.wheels == 2 for sc in scenarios)
    assert len(set(case_keys(scenarios, spec.settings))) == 4


def test_a_study_of_the_link_law_takes_its_series_stiffness_as_an_axis(tmp_path):
    # issue 15: `sweep --suspension link --set wagon.ks=...` (and a spec's [wagon] suspension = "link") used to
    # be refused as an unknown sweep parameter, so the link law could not be studied; the law is fixed for the
    # study (the paper's rigid element refuses a series stiffness, so the two are studied apart)
    spec = build_spec(options={"speed": "60"}, sets=["wagon.ks=1e8,1e10"], suspension="link")
    scenarios = [CaseBuilder(spec).scenario(c) for c in spec.cases()]
    assert [(sc.wagon.suspension, sc.wagon.friction_series_stiffness) for sc in scenarios] == [
        ("link", 1e8),
        ("link", 1e10),
    ]
    assert len(set(case_keys(scenarios, spec.settings))) == 2
    file = tmp_path / "link.toml"
    file.write_text('[wagon]\nsuspension = "link"\n[sweep.set]\n"wagon.ks" = [1e9]\n')
    from_file = build_spec(spec_file=file)
    assert CaseBuilder(from_file).scenario(from_file.cases()[0]).wagon.suspension == "link"
    assert build_spec(spec_file=file, suspension="coulomb", sets=[]).base["wagon.suspension"] == "coulomb"
    with pytest.raises(ParameterError, match="wagon.suspension = 'viscous' is not one of coulomb, link"):
        build_spec(suspension="viscous")

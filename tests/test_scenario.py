"""The scenario: one case checked as a whole once; its canonical form; what it refuses."""

from __future__ import annotations

import pytest

import wheelflat
from wheelflat import presets
from wheelflat.model.scenario import Scenario
from wheelflat.params.parameters import Contact, Flat, ParameterError


def test_a_scenario_built_from_names_is_the_one_built_from_objects():
    a = Scenario.build(wagon="esx-empty", speed="60 km/h", contact="hertz")
    b = Scenario(presets.wagon("esx-empty"), presets.track("ballasted-concrete"), Contact(law="hertz"), Flat(),
                 60 / 3.6)  # fmt: skip
    assert a == b and a.digest() == b.digest()
    # the digest is of the canonical form: any part that changes the case changes it
    assert a.replace(flat=Flat(depth=0.4e-3)).digest() != a.digest()
    assert a.digest({"dt": 1e-5}) != a.digest({"dt": 5e-6})


@pytest.mark.parametrize(
    "build, message",
    [
        (lambda: Scenario.build(wagon=3), "wagon = 3 (int) is not a preset name or a Wagon"),
        (lambda: Scenario.build(speed=100), "did you give km/h"),
        (lambda: Scenario(presets.wagon("esx-empty"), "ballasted-concrete", Contact(), Flat(), 10.0),
         "track = 'ballasted-concrete' (str) is not a Track"),
        (lambda: Scenario.build(flat=Flat(depth=4e-3, length=0.02)), "deeper than a flat 20 mm long can be"),
        (lambda: Scenario.build().replace(sped=3.0), "unknown part(s) ['sped'] of a Scenario"),
    ],
)  # fmt: skip
def test_a_bad_scenario_is_refused_in_one_line(build, message):
    with pytest.raises(ParameterError) as e:
        build()
    assert message in str(e.value) and "\n" not in str(e.value)


def test_a_result_carries_its_scenario():
    case = Scenario.build(wagon="esx-empty", speed_kmh=60)
    res = wheelflat.simulate_scenario(case, wheelflat.SolverSettings(revolutions=0.55), metrics_only=True)
    assert res.scenario == case
    assert res.metrics == wheelflat.simulate(wagon="esx-empty", speed_kmh=60, revolutions=0.55,
                                             metrics_only=True).metrics  # fmt: skip

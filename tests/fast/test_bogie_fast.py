"""The bogie wagon on the fast solver (issue 32): its generated loop and the array loop against the reference step.

Truth: the reference solver (:mod:`wheelflat.solve.reference` over :mod:`wheelflat.model.vehicle`), the same
arithmetic in plain Python, on the same track memory of every pair of the four wheels.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from wheelflat import presets
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import compile_system, direct_memory
from wheelflat.params.parameters import Contact, Flat, ParameterError, SolverSettings
from wheelflat.solve import fast, layout_loop
from wheelflat.solve.fast import march_fast
from wheelflat.solve.reference import march_reference, track_green_function

#: series of the same arithmetic in two copies (Python, numba) agree to rounding: 1e-12 of each series' scale
#: leaves three orders of magnitude above the 1e-15 they differ by
SAME_ARITHMETIC = 1e-12
S = SolverSettings(revolutions=0.6, memory=0.02)


@pytest.mark.parametrize("wagon, depth_mm, flat_wheel", [("y25-empty", 0.6, 1), ("y25-loaded", 0.4, 4)])
def test_the_bogie_wagons_loops_are_the_reference_step(wagon, depth_mm, flat_wheel):
    # four wheels coupled through the rail (16 pairs of direct weights), four friction elements coupled through
    # their frames, the frames on the secondary springs: the empty wagon's flatted leading wheel makes its
    # suspension slip and stick again, the loaded one's trailing wheel (wheel 4) rides its flat stuck. The loop
    # generated for the layout and the array loop against the reference: every series to rounding, the same
    # stick-slip history and metrics.
    scenario = Scenario(presets.wagon(wagon), presets.track("ballasted-concrete"), Contact(),
                        Flat(depth=depth_mm * 1e-3), 60 / 3.6, flat_wheel=flat_wheel)  # fmt: skip
    system = compile_system(scenario, S)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 0.02 s of memory is short for the static compliance: the same for all
        G = track_green_function(scenario.track, scenario.speed, S)
        memory = direct_memory(system, G.weights, G.static_compliance)
    assert system.vehicle.has_springs and system.vehicle.n_wheels == 4
    assert fast._loop(system, memory)[0] is layout_loop.loop_for(layout_loop.layout_of(system))
    ref = march_reference(system, memory)
    for any_layout in (False, True):
        got = march_fast(system, memory, any_layout=any_layout)
        for name in ("z", "v", "a", "Q", "rail", "friction"):
            scale = np.max(np.abs(ref[name])) or 1.0
            assert np.max(np.abs(got[name] - ref[name])) <= SAME_ARITHMETIC * scale, name
        assert np.array_equal(got["stuck"], ref["stuck"])
        assert got["metrics"]["stick_to_slip_transitions"] == ref["metrics"]["stick_to_slip_transitions"]
    assert bool(np.any(~ref["stuck"])) == (wagon == "y25-empty")
    flatted = flat_wheel - 1
    peaks = np.max(ref["Q"], axis=1)
    assert int(np.argmax(peaks)) == flatted  # the flatted wheel hits hardest
    others = [w for w in range(4) if w != flatted]
    assert all(np.ptp(ref["Q"][w]) > 1e-4 * system.contacts.static_load[w] for w in others)  # felt through the rail


def test_a_flat_on_a_wheel_the_wagon_does_not_have_is_refused_in_one_line():
    with pytest.raises(ParameterError, match=r"flat_wheel = 5 .*4") as e:
        Scenario(presets.wagon("y25-loaded"), presets.track("ballasted-concrete"), Contact(), Flat(), 20.0,
                 flat_wheel=5)  # fmt: skip
    assert "\n" not in str(e.value)

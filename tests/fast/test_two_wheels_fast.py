"""The fast solver for two wheels coupled through the rail (issue 15): fitted point and cross kernels
assembled into one track memory, against the reference solver's direct convolution."""

from __future__ import annotations

import numpy as np
import pytest

from wheelflat import presets
from wheelflat.api import simulate_scenario
from wheelflat.model.scenario import Scenario
from wheelflat.params.parameters import Flat, SolverSettings
from wheelflat.track.cross_kernel import cross_kernel
from wheelflat.track.kernel import track_kernel
from wheelflat.track.memory import TrackMemory

WHEELBASE = 5.7  # [m]


def test_assembled_memory_keeps_each_pairs_weights():
    # each pair keeps its own near part and tail (padded with zeros to the longest, which the loop does not
    # read): the weights of every pair come back exactly, and a pair costs what its own kernel does
    track, V, s = presets.track("ballasted-concrete"), 60 / 3.6, SolverSettings()
    point = track_kernel(track, V, s)
    ahead, behind = (cross_kernel(track, V, s, d) for d in (WHEELBASE, -WHEELBASE))
    kernels = [[point, ahead], [behind, point]]
    mem = TrackMemory.assembled([[(k.near, k.poles, k.residues) for k in row] for row in kernels])
    n = 4000
    for a in range(2):
        for b in range(2):
            want = kernels[a][b].weights(n)
            if a != b:
                want[0] = 0.0  # the instantaneous cross term is left out (below 1e-4 of the point's)
            assert np.array_equal(mem.weights(a, b, n), want)
            assert mem.lengths[a, b] == kernels[a][b].near.size and mem.terms[a, b] == kernels[a][b].poles.size
    assert mem.lengths[0, 0] < mem.lengths[0, 1]  # the point kernel keeps its shorter near part


def test_the_compiled_history_is_each_pairs_convolution():
    # memory.history on the flat tables (memory.tables: unsigned indices, lag 0 zeroed, the tail's recursions)
    # against the plain sum over every pair of its first weights (TrackMemory.weights, near and tail) times the
    # forces before the step, at every step of 600 random ones: pairs of different near lengths and tail terms
    # (2 and 3 weights near, 1 and 2 terms), the wrap of the ring buffers passed many times. Tolerance 1e-12 of
    # the sum of the weights' magnitudes times the largest force: the vector sums' order is the compiler's
    from wheelflat.track.memory import commit, history, ring_position, tables

    rng = np.random.default_rng(7)
    z = np.array([[[0.9, 0.0], [0.5 + 0.3j, 0.0]], [[0.7, 0.0], [0.8, -0.2 + 0.1j]]])
    r = rng.normal(size=(2, 2, 2)) + 1j * rng.normal(size=(2, 2, 2))
    near = rng.normal(size=(2, 2, 3))
    near[0, 1, 0] = near[1, 0, 0] = 0.0
    lengths, terms = np.array([[3, 2], [2, 3]]), np.array([[1, 1], [1, 2]])
    mem = TrackMemory(near, z, r * (terms[:, :, None] > np.arange(2)), lengths, terms)
    t = tables(mem)
    buf, state = t.buffers()
    n = 600
    dQ = rng.normal(size=(2, n))
    dQ[:, 0] = 0.0  # at rest at step 0, as the march starts
    weights = [[mem.weights(a, b, n) for b in range(2)] for a in range(2)]
    bound = 1e-12 * max(np.abs(w).sum() for row in weights for w in row) * np.abs(dQ).max()
    pos, out = 0, np.zeros(2)
    for i in range(1, n):
        pos = ring_position(pos, t.n0)
        history(t.near, t.lengths, t.terms, t.tail, buf, state, pos, out)
        for a in range(2):
            want = sum(float(np.dot(weights[a][b][1 : i + 1], dQ[b, i - 1 :: -1][:i])) for b in range(2))
            assert abs(out[a] - want) < bound, (i, a)
        commit(buf, pos, dQ[:, i])


@pytest.mark.slow
@pytest.mark.parametrize("law, flat_wheel", [("hertz", 2)])
def test_two_axle_wagon_fast_agrees_with_reference(law, flat_wheel):
    # the empty two-axle wagon (the preset: axles 5.40 m apart), a 0.6 mm flat on one wheel at 60 km/h (the
    # suspensions slip, the wheel leaves the rail), through simulate(): the fast solver on fitted kernels
    # (point, and the cross ones ahead and behind) against the reference's direct weights over 0.08 s. Both
    # wheels' forces agree within 1e-3 of the peak, the quarter wagon's fast-vs-reference tolerance
    # (test_agreement), which the fits' 2e-4 meet. One case (Hertz's law, the flat on the trailing wheel): the
    # linear law and the leading wheel run the same memory and the same loop, which test_engine holds to the
    # reference at 1e-12
    scenario = Scenario.build(wagon="esx-empty-two-axle", speed_kmh=60, flat=Flat(depth=0.6e-3), contact=law,
                              flat_wheel=flat_wheel)  # fmt: skip
    ref, fast = (simulate_scenario(scenario, SolverSettings(revolutions=0.6), solver=s) for s in ("reference", "fast"))
    flatted, other = flat_wheel - 1, 2 - flat_wheel
    peak = np.max(ref.series["Q"][flatted])
    for wheel in (0, 1):
        assert np.max(np.abs(fast.series["Q"][wheel] - ref.series["Q"][wheel])) < 1e-3 * peak, wheel
    assert not bool(np.all(ref.series["stuck"])) and np.min(ref.series["Q"][flatted]) == 0.0
    # the other wheel feels the impact through the rail and the carbody
    assert np.ptp(ref.series["Q"][other]) > 1e-3 * ref.wagon.static_load
    for key in ("contact_loss_count", "flat_passages", "suspension_slipped"):
        assert fast.metrics[key] == ref.metrics[key], key
    assert fast.metrics["carbody_pitch_acceleration_max_rad_s2"] == pytest.approx(
        ref.metrics["carbody_pitch_acceleration_max_rad_s2"], rel=1e-2
    )

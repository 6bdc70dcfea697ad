"""Every valid track gets a track kernel (issue 12, item 7), held to truths the fit never saw.

Where a sum of damped exponentials holds the track's memory, the kernel is fitted; where none does (a
memory that hardly decays), it is the direct weights, the reference solver's own convolution. Either way the
fast solver is held to the reference solver, case by case, over a grid of tracks, speeds and time steps.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import wheelflat
from wheelflat import presets
from wheelflat.params.parameters import SolverSettings
from wheelflat.track import continuous as T
from wheelflat.track import kernel as K

# the cases the fit of KERNEL_VERSION 4 refused with "track kernel could not be fitted; use
# solver='reference'" (issue 12, item 7): (track changes, speed [km/h], dt [s], carbody mass [kg])
REFUSED = {
    "E 172.6 GPa, kb 230.39 MN/m^2": ({"rail_modulus": 172.6e9, "ballast_stiffness": 230.39e6}, 8.65, 1e-5, 2100.0),
    "default track, dt 3e-6 s": ({}, 60.0, 3e-6, None),
    "cp = cb = 0": ({"pad_damping": 0.0, "ballast_damping": 0.0}, 60.0, 1e-5, None),
    "kb = 1 MN/m^2": ({"ballast_stiffness": 1e6}, 60.0, 1e-5, None),
    "kp = kb = 10 GN/m^2": ({"pad_stiffness": 1e10, "ballast_stiffness": 1e10}, 60.0, 1e-5, None),
}

# a grid over the plausible ranges of each layer (the preset in the middle), speeds and time steps
TRACKS = {
    "preset": {},
    "soft pads": {"pad_stiffness": 30e6, "pad_damping": 30e3},
    "stiff pads": {"pad_stiffness": 1e9, "pad_damping": 50e3},
    "light rail, heavy sleepers": {"rail_mass": 40.0, "rail_inertia": 1.8e-5, "sleeper_mass": 600.0},
    "soft ballast": {"ballast_stiffness": 40e6, "ballast_damping": 60e3},
    "stiff ballast": {"ballast_stiffness": 1e9, "ballast_damping": 200e3},
}
# (speed [km/h], dt [s]): all three for the preset, one each for the others, in turn
STEPS = [(30.0, 4e-6), (90.0, 1e-5), (150.0, 2.5e-5)]
GRID = [("preset", *step) for step in STEPS] + [(name, *STEPS[i % 3]) for i, name in enumerate(TRACKS) if i]


def _compare(agree, changes: dict, speed_kmh: float, dt: float, carbody_mass: float | None = None) -> K.TrackKernel:
    track = presets.track("ballasted-concrete").replace(**changes)
    wagon = presets.wagon("esx-loaded")
    if carbody_mass is not None:
        wagon = wagon.replace(carbody_mass=carbody_mass)
    s = SolverSettings(dt=dt, revolutions=0.6)
    V = speed_kmh / 3.6
    kw = dict(wagon=wagon, track=track, speed=V, settings=s)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a short solver.memory is warned about; both solvers keep the same
        fast = wheelflat.simulate(solver="fast", **kw)
        ref = wheelflat.simulate(solver="reference", **kw)
        kern = K.track_kernel(track, V, s)
    if kern.direct:
        # the same weights, summed in another order: equal to rounding
        assert np.max(np.abs(fast.series["Q"] - ref.series["Q"])) < 1e-9 * ref.metrics["contact_force_max_N"]
    else:
        agree(ref, fast, dt)
        assert np.max(np.abs(fast.series["Q"] - ref.series["Q"])) < 1e-3 * ref.metrics["contact_force_max_N"]
        # and its transfer function against the residue receptance, on points the fit's check did not use
        omega = 2 * np.pi * np.geomspace(0.13, 0.24 / dt, 3 * K.CHECK_FREQUENCIES)
        truth = T.receptance(track, V, omega) * np.sinc(omega * dt / (2 * np.pi)) ** 2
        assert np.max(np.abs(kern.response(omega) - truth)) < K.FREQUENCY_TOLERANCE * np.max(np.abs(truth))
    return kern


@pytest.mark.slow
@pytest.mark.parametrize("case", list(REFUSED))
def test_once_refused_tracks_run_and_agree_with_reference(case, agree):
    changes, speed, dt, mc = REFUSED[case]
    kern = _compare(agree, changes, speed, dt, mc)
    # the damped tracks are fitted; the ones whose memory hardly decays (no damping at all, or a ballast so
    # soft that its creep outlasts the fitted span) take the direct weights
    assert kern.direct == (case in ("cp = cb = 0", "kb = 1 MN/m^2", "kp = kb = 10 GN/m^2"))


@pytest.mark.slow
@pytest.mark.parametrize("name, speed, dt", GRID)
def test_grid_of_tracks_speeds_and_steps_agrees_with_reference(name, speed, dt, agree):
    _compare(agree, TRACKS[name], speed, dt)


def test_no_valid_track_is_refused_a_kernel():
    # the fit never raises: a track without a fitted tail gets the direct weights, and says so
    track = presets.track("ballasted-concrete").replace(pad_damping=0.0, ballast_damping=0.0)
    s = SolverSettings(memory=0.01)
    with pytest.warns(UserWarning, match="solver.memory keeps"):
        kern = K.fit_kernel(track, 60 / 3.6, s)
    assert kern.direct and kern.near.size == round(s.memory / s.dt) + 1
    assert kern.weights(5).tolist() == kern.near[:5].tolist()


def test_memory_of_a_direct_kernel_is_part_of_its_key(monkeypatch):
    monkeypatch.setenv("WHEELFLAT_CACHE_DIR", "off")
    track = presets.track("ballasted-concrete").replace(pad_damping=0.0, ballast_damping=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        a = K.track_kernel(track, 60 / 3.6, SolverSettings(memory=0.005))
        b = K.track_kernel(track, 60 / 3.6, SolverSettings(memory=0.01))
    assert a.near.size == 501 and b.near.size == 1001


@pytest.mark.parametrize("law", ["linear", "hertz"])
@pytest.mark.parametrize("wagon, speed_kmh, depth_mm", [("esx-loaded", 20.0, 0.2), ("esx-empty", 60.0, 0.6)])
def test_the_two_marches_agree_to_rounding_with_the_same_track_memory(law, wagon, speed_kmh, depth_mm):
    # the two copies of the time step (Python reference, numba fast), given the same track memory (the direct
    # weights as a kernel without a tail): every series to 1e-12 of its scale. Loaded at 20 km/h the
    # suspension sticks; empty at 60 km/h with a 0.6 mm flat it slips and the wheel leaves the rail.
    from wheelflat.params.parameters import Contact, Flat
    from wheelflat.solve.fast import solve_fast
    from wheelflat.solve.reference import solve_reference, track_green_function

    track, w = presets.track("ballasted-concrete"), presets.wagon(wagon)
    s = SolverSettings(revolutions=0.6, memory=0.02)
    V = speed_kmh / 3.6
    G = track_green_function(track, V, s)
    kern = K.TrackKernel(speed=V, dt=s.dt, near=G.weights, poles=np.zeros(0, complex), residues=np.zeros(0, complex),
                         fit_error=0.0, static_error=0.0)  # fmt: skip
    kw = dict(wagon=w, track=track, contact=Contact(law=law), flat=Flat(depth=depth_mm * 1e-3), speed=V, settings=s)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 0.02 s of memory is short for the static compliance: the same for both
        ref = solve_reference(green=G, **kw)
        fast = solve_fast(kernel=kern, **kw)
    slipped = bool(np.any(~ref["stuck"]))
    assert slipped == (wagon == "esx-empty")
    for name in ("Q", "zc", "zw", "vc", "vw", "rail", "friction", "ac", "aw"):
        scale = np.max(np.abs(ref[name])) or 1.0
        assert np.max(np.abs(fast[name] - ref[name])) <= 1e-12 * scale, name
    assert np.array_equal(fast["stuck"], ref["stuck"])
    assert fast["metrics"]["stick_to_slip_transitions"] == ref["metrics"]["stick_to_slip_transitions"]
    if law == "linear" and wagon == "esx-empty":
        assert ref["metrics"]["contact_loss_time_s"] > 0

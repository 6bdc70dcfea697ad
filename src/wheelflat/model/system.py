"""The compile step: a scenario and the solver settings -> the plain arrays that a time march needs.

Everything derived from the parameters is derived here, once: the vehicle's matrices and its table of
friction elements (:mod:`wheelflat.model.vehicle`), each wheel's contact constants (Qo, kH, CH, delta_o), each
wheel's inputs, the number of steps and the flat's passages. Both solvers march over a :class:`System` and a
track memory (:mod:`wheelflat.track.memory`: each solver's own, the direct weights or the fitted kernel) and
nothing else, so the number of wheels, friction elements and kernels is data.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..inputs.passages import Passages
from ..inputs.rail import check_window
from ..inputs.table import Inputs, cosine_flat, input_table, rail_path, sampled_path
from ..inputs.wheel_profile import flat_passages, new_flat_centre_path, wheel_profile_of
from ..params.parameters import Contact, Flat, NewFlat, ProfileFlat, SolverSettings, Track, Wagon
from ..track.discrete import cached_modes, ring_size
from ..track.kernel import check_memory
from ..track.memory import TrackMemory
from ..track.ring_memory import RingMemory
from .checks import check_settings
from .contact import linear_stiffness, static_deflection
from .scenario import Scenario
from .vehicle import Vehicle, vehicle_of


@dataclass(frozen=True, eq=False)
class Contacts:
    """Each wheel's contact law and constants (Eqs. 8-11).

    Attributes
    ----------
    static_load : Qo [N]
    hertz : True for ``Q = CH delta^1.5``, False for the linearised law
    stiffness : kH of the linearised law, Eq. (9) or the override [N/m]
    hertz_constant : CH [N/m^1.5]
    static_deflection : delta_o: Qo / kH (linear) or (Qo / CH)^(2/3) (Hertz, Eq. 10) [m]
    """

    static_load: np.ndarray
    hertz: np.ndarray
    stiffness: np.ndarray
    hertz_constant: np.ndarray
    static_deflection: np.ndarray

    @property
    def tangent_stiffness(self) -> np.ndarray:
        """dQ/d(delta) at the static load: kH (linear), 1.5 Qo / delta_o (Hertz) [N/m]."""
        return np.where(self.hertz, 1.5 * self.static_load / self.static_deflection, self.stiffness)


@dataclass(frozen=True, eq=False)
class System:
    """A compiled case: what a march needs, as arrays (SI).

    Attributes
    ----------
    scenario, settings : what it was compiled from
    vehicle : bodies, suspension elements, wheels
    contacts : each wheel's contact constants
    inputs : each wheel's inputs
    steps : time steps in the window, N (the series have N + 1 points, t = 0 ... N dt) [-]
    passages : the flat's passages in the window (the impacts of the metrics)
    """

    scenario: Scenario
    settings: SolverSettings
    vehicle: Vehicle
    contacts: Contacts
    inputs: Inputs
    steps: int
    passages: Passages

    @property
    def dt(self) -> float:
        return self.settings.dt

    @property
    def speed(self) -> float:
        return self.scenario.speed

    @property
    def contact_stiffness(self) -> float:
        """kH of the first wheel, the value the metrics report [N/m]."""
        return float(self.contacts.stiffness[0])

    def revolution(self, i: int) -> float:
        """The wheel's revolutions xi = V t / (2 pi R) at step i (Eq. 14) [rev]."""
        return self.speed * (i * self.dt) / (2.0 * math.pi * self.scenario.wagon.wheel_radius)


def window_steps(wagon: Wagon, speed: float, settings: SolverSettings) -> int:
    """Number of time steps in the window of ``settings.revolutions`` revolutions [-]."""
    duration = settings.revolutions * 2 * math.pi * wagon.wheel_radius / speed
    return int(math.ceil(duration / settings.dt - 1e-9))


def contact_constants(scenario: Scenario, n_wheels: int) -> Contacts:
    """The contact constants of every wheel (all of one law here), Eqs. (9)-(10)."""
    c = scenario.contact
    Qo = scenario.wagon.static_load
    kH = linear_stiffness(Qo, c)  # Eq. (9), or the override
    hertz = c.law == "hertz"
    delta_o = static_deflection(Qo, c.constant) if hertz else Qo / kH  # Eq. (10) / Eq. (9)

    def each(x: float | bool, dtype: type = float) -> np.ndarray:
        return np.full(n_wheels, x, dtype=dtype)

    return Contacts(each(Qo), each(hertz, np.bool_), each(kH), each(c.constant), each(delta_o))


#: samples of a flat's path over its arc: linear interpolation between them errs by r'' ds^2 / 8 (5e-10 m
#: over the paper's flat, 2.5e-6 of its depth), and the chord's kink falls on the middle sample
PATH_SAMPLES = 1001


def wheel_positions(wagon: Wagon) -> list[float]:
    """Each wheel's position along the track relative to the wagon's centre, wheel 1 leading: 0 for the
    quarter wagon, +- wheelbase / 2 for the two-axle one, +- bogie_spacing / 2 +- wheelbase / 2 for the bogie
    one [m]."""
    if wagon.wheelbase is None:
        return [0.0]
    ab = 0.5 * wagon.wheelbase
    if wagon.bogie_spacing is None:
        return [ab, -ab]
    ac = 0.5 * wagon.bogie_spacing
    return [ac + ab, ac - ab, -ac + ab, -ac - ab]


def wheel_inputs(scenario: Scenario) -> Inputs:
    """The inputs of every wheel: the flats of wheel ``scenario.flat_wheel`` (:func:`flat_terms`) and the rail's
    defects, which each wheel meets at its own track position: x = V t - origin for the flatted wheel, a
    wheelbase further on for a wheel ahead of it."""
    flatted = scenario.flat_wheel - 1
    terms, paths, impact = flat_terms(scenario)
    terms = [(flatted, code, row) for _, code, row in terms]
    V, R, origin = scenario.speed, scenario.wagon.wheel_radius, scenario.origin
    positions = wheel_positions(scenario.wagon)
    offset = sum(p.size for p in paths)
    for d in scenario.rail:
        x, r = d.samples()
        for w, position in enumerate(positions):
            ahead = position - positions[flatted]  # wheel w is at x + ahead
            terms.append(rail_path(V, R, float(x[0]) + origin - ahead, float(x[1] - x[0]), r, offset, wheel=w))
        paths.append(r)
        offset += r.size
    return input_table(terms, impact_term=impact, paths=paths)


def pair_offsets(wagon: Wagon) -> list[list[float]]:
    """``offsets[a][b]``: how far wheel a is ahead of wheel b [m], the distance at which the track's response
    under a to b's force is taken (:func:`wheelflat.track.continuous.green_function`'s ``offset``)."""
    x = wheel_positions(wagon)
    return [[xa - xb for xb in x] for xa in x]


Term = tuple[int, int, list[float]]


def flat_terms(scenario: Scenario) -> tuple[list[Term], list[np.ndarray], int]:
    """The flats of wheel 0 as input terms, the samples of their paths and the term of the metrics' impacts:
    the paper's raw flat at half a revolution in closed form (Eqs. 12-15), any other shape, angle, input or
    several flats as paths sampled over each defect of the wheel's profile (:mod:`wheelflat.inputs.wheel_profile`);
    the metrics' impacts are those of ``scenario.flat``."""
    flat, R, V = scenario.flat, scenario.wagon.wheel_radius, scenario.speed
    if not scenario.more_flats and isinstance(flat, Flat) and flat.input == "raw" and flat.angle == math.pi:
        return [cosine_flat(V, R, flat)], [], 0
    # the metrics' flat's passage as they have it (the same numbers, so that both agree at its ends)
    main = flat_passages(flat, R, 1.0)
    if not scenario.more_flats and isinstance(flat, NewFlat) and flat.input == "trajectory":
        theta = 2 * math.pi * np.linspace(main.xi_minus, main.xi_plus, PATH_SAMPLES)
        r = new_flat_centre_path(R, flat.length, theta - flat.angle)  # what the sampled chord's path tends to
        step = (main.xi_plus - main.xi_minus) / (PATH_SAMPLES - 1)
        return [sampled_path(V, R, main.xi_minus, step, r, 0)], [r], 0
    profile = wheel_profile_of(scenario.flats, R)
    centre = 2 * math.pi * 0.5 * (main.xi_minus + main.xi_plus)
    terms: list[Term] = []
    paths: list[np.ndarray] = []
    impact, offset = -1, 0
    for a, b in profile.defects():
        if a < centre < b:  # the metrics' flat: its window as the passages have it
            impact = len(terms)
            a, b = 2 * math.pi * main.xi_minus, 2 * math.pi * main.xi_plus
        n = PATH_SAMPLES
        if isinstance(flat, ProfileFlat):  # a measured defect: two path samples per profile sample at least
            n = max(n, 2 * int(np.count_nonzero((profile.phi > a) & (profile.phi < b))) + 1)
        theta = np.linspace(a, b, n)
        r = profile.raw_path(theta) if flat.input == "raw" else profile.centre_path(theta)
        terms.append(sampled_path(V, R, a / (2 * math.pi), (b - a) / (2 * math.pi) / (n - 1), r, offset))
        paths.append(r)
        offset += n
    return terms, paths, impact


def compile_system(scenario: Scenario, settings: SolverSettings) -> System:
    """Check the settings against the case and build its :class:`System`."""
    w = scenario.wagon
    vehicle = vehicle_of(w)
    contacts = contact_constants(scenario, vehicle.n_wheels)
    passages = flat_passages(scenario.flat, w.wheel_radius, settings.revolutions)
    check_settings(w, scenario.flat, scenario.speed, settings, float(contacts.tangent_stiffness.max()), passages)
    if scenario.rail:
        check_window(scenario.rail, scenario.origin, settings.revolutions * 2 * math.pi * w.wheel_radius)
    return System(
        scenario=scenario,
        settings=settings,
        vehicle=vehicle,
        contacts=contacts,
        inputs=wheel_inputs(scenario),
        steps=window_steps(w, scenario.speed, settings),
        passages=passages,
    )


def direct_memory(system: System, weights: np.ndarray, static_compliance: float) -> TrackMemory:
    """The reference solver's track memory: the direct weights over ``solver.memory``, whose cut-off is
    warned about (:func:`wheelflat.track.kernel.check_memory`); for several wheels, each pair's direct weights at
    its distance (:func:`pair_offsets`, the point ones ``weights``), without the instantaneous cross terms
    that :meth:`TrackMemory.assembled` leaves out."""
    from ..track.continuous import track_green_function

    check_memory(static_compliance, system.scenario.track, system.speed)
    offsets = pair_offsets(system.scenario.wagon)
    if len(offsets) == 1:
        return TrackMemory.single(weights)
    s, track, V = system.settings, system.scenario.track, system.speed
    none = np.zeros(0, dtype=np.complex128)
    pairs = [[(weights if d == 0.0 else track_green_function(track, V, s, d).weights, none, none) for d in row]
             for row in offsets]  # fmt: skip
    return TrackMemory.assembled(pairs)


def discrete_memory(system: System) -> RingMemory:
    """The discrete track's memory for ``system`` (:func:`scenario_ring_memory`)."""
    return scenario_ring_memory(system.scenario, system.settings)


def scenario_ring_memory(scenario: Scenario, settings: SolverSettings) -> RingMemory:
    """The discrete track's memory (:mod:`wheelflat.track.ring_memory`) for the settings' step: the modes of a ring
    that holds the wagon's wheels with :data:`wheelflat.track.discrete.RING_MARGIN` each side (and, with sleeper
    faults, the window's travel: :func:`wheelflat.track.discrete.ring_size`), each wheel placed
    on it where it stands at t = 0: wheel b at track position ``x_b(0) = -origin + a_b``
    (:mod:`wheelflat.outputs.points`), ring position ``x + bay_position d``, so that the sleepers are at track
    positions ``x = (s - bay_position) d``."""
    track, wagon = scenario.track, scenario.wagon
    d = track.sleeper_spacing
    positions = wheel_positions(wagon)
    travel = settings.revolutions * 2.0 * math.pi * wagon.wheel_radius
    lead = positions[scenario.flat_wheel - 1]
    x0 = [p - lead - scenario.origin for p in positions]  # each wheel's track position at t = 0
    modes = cached_modes(track, d, ring_size(track, x0, travel))
    start = np.array([x + track.bay_position * d for x in x0])
    loads = np.full(len(positions), wagon.static_load)
    return RingMemory(modes, settings.dt, scenario.speed, start % modes.ring.length, loads)


#: a body coordinate's velocity and acceleration names in the results (others: v and a for its first letter)
_RATES = {"zc": ("vc", "ac"), "pc": ("vp", "ap"), "pb1": ("vpb1", "apb1"), "pb2": ("vpb2", "apb2")}


def named_series(system: System, raw: dict[str, Any]) -> dict[str, Any]:
    """The raw series of a march (blocks by coordinate, wheel, element) under their result names.

    The body coordinates keep their names (``zc``, the two-axle wagon's pitch ``pc``) with their velocities and
    accelerations (``vc``, ``ac``; ``vp``, ``ap``); per wheel ``Q, dQ, rail, r`` and the wheel's ``zw, vw,
    aw``, per element ``friction, elastic, stuck``. With one wheel each is a series; with several an array
    (wheel, time), the elements' too where each wheel has one (else ``friction_1, ...``), and ``ac_axle``,
    the carbody's vertical acceleration above each axle. Of a march that kept the forces and accelerations
    only: ``t, Q, dQ, aw`` (and ``ac_axle``).
    """
    veh = system.vehicle
    nw = veh.n_wheels
    out: dict[str, Any] = {"t": raw["t"]}

    def per_wheel(block: np.ndarray) -> np.ndarray:
        return block[0] if nw == 1 else block

    for key in ("Q", "dQ", "rail", "r"):
        if key in raw:  # a march that kept the forces and accelerations only (march_fast's forces_only) has Q, dQ
            out[key] = per_wheel(raw[key])
    for key, name in (("z", "zw"), ("v", "vw"), ("a", "aw")):
        if key in raw:
            out[name] = per_wheel(raw[key][veh.wheel_dof])
    if "z" in raw:  # every series kept: the body's coordinates and the suspension's elements
        for d, dof in enumerate(veh.dofs):
            if d not in veh.wheel_dof:
                v, a = _RATES.get(dof, ("v" + dof[1:], "a" + dof[1:]))
                out[dof], out[v], out[a] = raw["z"][d], raw["v"][d], raw["a"][d]
        elastic = veh.stiffness[:, None] * (veh.shape @ raw["z"])
        blocks = {"friction": raw["friction"], "elastic": elastic, "stuck": raw["stuck"]}
        for key, block in blocks.items():
            if veh.n_elements == nw:
                out[key] = per_wheel(block)
            else:
                for e in range(veh.n_elements):
                    out[f"{key}_{e + 1}"] = block[e]
    if nw > 1:
        out["ac_axle"] = veh.observed[:nw] @ raw["a"]
    if "metrics" in raw:
        out["metrics"] = raw["metrics"]
    return out


def check_run(wagon: Wagon, track: Track, contact: Contact, flat: Flat, speed: float, settings: SolverSettings) -> None:
    """Refuse a run whose numbers the method cannot be trusted for; raise :class:`ParameterError`.

    :func:`wheelflat.model.checks.check_case` (what a :class:`wheelflat.model.scenario.Scenario` checks on
    construction), then :func:`wheelflat.model.checks.check_settings` (what compiling the system checks).
    """
    compile_system(Scenario(wagon, track, contact, flat, speed), settings)

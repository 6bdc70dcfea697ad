"""Vehicles as data: rigid bodies, suspension elements (spring and dry friction) and wheels; the readable step.

A vehicle is a set of coordinates z (dynamic displacements from static equilibrium, down positive; a pitch
angle counts as one) with a diagonal mass matrix, joined by suspension elements. Element e acts along its
deflection ``u_e = b_e . z`` (its row of :attr:`Vehicle.shape`) with a linear spring ``k_e`` and Coulomb dry
friction whose normal load is the element's load ``N_e = W_e + k_e u_e`` (docs/paper.md, note 7); wheel w
sits on coordinate ``wheel_dof[w]`` and takes the dynamic contact force ``-dQ_w``::

    M z'' = sum_e b_e (-k_e u_e + Ff_e) - K_s z - sum_w e_w dQ_w                Eq. (3)
    slip  (b_e . z' != 0):  Ff_e = -mu_c N_e sgn(b_e . z')
    stick (b_e . z' == 0):  |Ff_e| <= mu_s N_e                                 Eq. (4)

``K_s`` (:attr:`Vehicle.springs`) holds the linear springs without friction between the bodies: the bogie
wagon's secondary suspension (:func:`bogie_wagon`), zero for the others.

The friction forces of the stuck elements S are the constraint forces that keep ``b_e . z'' = 0``:
``G_SS lambda = -B_S M^-1 f`` with ``G = B M^-1 B^T`` (:attr:`Vehicle.coupling`). For the quarter wagon
(:func:`quarter_wagon`: z = (zc, zw), b = (1, -1)) this is the paper's demand ``k u - Mc dQ / (Mc + Mw)``.
When the printed coefficients have mu_s < mu_c (docs/paper.md, note 6) a demand between mu_s N and mu_c N can
neither stick nor slip consistently; stick is kept while ``|demand| <= max(mu_s, mu_c) N`` (``mu_stick``),
which makes the answer converge with the time step.

An element may instead carry the link law (:func:`link_force`; the UIC double-link / leaf-spring
suspension of two-axle wagons as a three-parameter model): its dry friction acts through a stiffness of its
own, ``k_s`` in series, ``Ff = -k_s (u - s)`` with the slider at s, which moves only while ``|Ff|`` is at the
sliding limit ``mu_c N``; it breaks away where ``|Ff|`` passes ``mu_stick N`` and sticks again as soon as the
deflection turns back. Its force is a function of the state, never a constraint force, so that any pair of
coefficients is well posed; as ``k_s`` grows it tends to the element above (:attr:`Vehicle.series_stiffness`
is infinite there).

The integrator is velocity Verlet (kick-drift-kick), second order for smooth motion. Both events are
placed inside the step, at the fraction theta found by linear interpolation:

* slip -> stick: the element's relative velocity changes sign during the step; the velocities lose their
  component along the element (momentum is conserved: for the quarter wagon both bodies take their common
  velocity) and it sticks if the demand allows it, else the slip reverses and has run the rest of the step,
  (1 - theta) dt, the other way;
* stick -> slip (breakaway): the demand crosses the limit ``mu_stick N`` during the step; the bodies moved
  together up to theta and slip from there, so the relative velocity at the end of the step is that of
  (1 - theta) dt of slip.

At each event the observed (carbody) acceleration jumps; its values on both sides of the jump, at theta,
go into ``event_acc`` so that the largest carbody acceleration converges at the solver's order even where
the jump is the peak (a static coefficient above the kinetic one). Events of several elements in one step
are placed one after the other, each with its own theta.

This module is the reference: short and direct, in plain Python. The fast solver's compiled loop
(:mod:`wheelflat.solve.fast`) repeats it over the same arrays, and the tests hold the two to 1e-12.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..params.parameters import ParameterError, Wagon


@dataclass(frozen=True, eq=False)
class Vehicle:
    """A vehicle as arrays (SI): what the time march needs, whatever the number of bodies and wheels.

    Attributes
    ----------
    dofs : names of the coordinates z, e.g. ``("zc", "zw")``
    mass : diagonal of the mass matrix [kg] (or [kg m^2] for a rotation)
    shape : element deflections ``u = shape @ z`` [-] (or [m] per [rad]), one row per suspension element
    stiffness : spring of each element k [N/m]
    preload : the element's load at static equilibrium W (its friction's normal load at u = 0) [N]
    mu_kinetic : kinetic friction coefficient of each element [-]
    mu_stick : the stick limit's coefficient, max(mu_s, mu_c) (docs/paper.md, note 6) [-]
    wheel_dof : the coordinate each wheel sits on
    observed : rows o, accelerations ``o @ z''`` that the metrics report: row w is the carbody's vertical
        acceleration above wheel w (that wheel's metrics); rows after the wheels' are further ones (the
        two-axle wagon's pitch acceleration) [-] (or [m] per [rad])
    element_wheel : the wheel whose metrics count each element's slips (the one it stands on)
    series_stiffness : the link law's series stiffness k_s of each element [N/m]; infinite (the default) for
        the paper's rigid Coulomb element
    springs : ``K_s``, the stiffness matrix of the linear springs without friction between the bodies (the
        bogie wagon's secondary suspension), symmetric; zero (the default) for the others [N/m] (or [N] per
        [rad], [N m] per [rad^2])
    coupling : ``G = shape M^-1 shape^T``, how the element constraints couple through the bodies [1/kg]
    """

    dofs: tuple[str, ...]
    mass: np.ndarray
    shape: np.ndarray
    stiffness: np.ndarray
    preload: np.ndarray
    mu_kinetic: np.ndarray
    mu_stick: np.ndarray
    wheel_dof: np.ndarray
    observed: np.ndarray
    element_wheel: np.ndarray
    series_stiffness: np.ndarray | None = None
    springs: np.ndarray | None = None
    coupling: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        n, m = len(self.dofs), len(self.stiffness)
        observed = np.atleast_2d(np.asarray(self.observed, dtype=float))
        object.__setattr__(self, "observed", observed)
        wd = np.ascontiguousarray(self.wheel_dof, dtype=np.int64)
        if wd.ndim != 1 or wd.size == 0 or not all(0 <= d < n for d in wd.tolist()):
            raise ParameterError(f"vehicle.wheel_dof = {wd.tolist()} does not name coordinates 0..{n - 1}")
        object.__setattr__(self, "wheel_dof", wd)
        want = {"mass": (n,), "shape": (m, n), "stiffness": (m,), "preload": (m,), "mu_kinetic": (m,),
                "mu_stick": (m,), "observed": (max(observed.shape[0], wd.size), n)}  # fmt: skip
        arrays = {name: np.ascontiguousarray(getattr(self, name), dtype=float) for name in want}
        for name, a in arrays.items():
            if a.shape != want[name] or not math.isfinite(a.sum()):
                raise ParameterError(f"vehicle.{name} has shape {a.shape}, expected {want[name]} finite values")
            object.__setattr__(self, name, a)
        ew = np.ascontiguousarray(self.element_wheel, dtype=np.int64)
        if ew.shape != (m,) or not all(0 <= w < wd.size for w in ew.tolist()):
            raise ParameterError(f"vehicle.element_wheel = {ew.tolist()} does not name wheels 0..{wd.size - 1}")
        object.__setattr__(self, "element_wheel", ew)
        ks = np.full(m, math.inf) if self.series_stiffness is None else np.asarray(self.series_stiffness, dtype=float)
        if ks.shape != (m,) or not all(k > 0 for k in ks.tolist()):
            raise ParameterError(f"vehicle.series_stiffness = {ks.tolist()} [N/m]: one positive value per element")
        object.__setattr__(self, "series_stiffness", np.ascontiguousarray(ks))
        ksm = np.zeros((n, n)) if self.springs is None else np.ascontiguousarray(self.springs, dtype=float)
        if ksm.shape != (n, n) or not np.isfinite(ksm).all() or not np.array_equal(ksm, ksm.T):
            raise ParameterError(
                f"vehicle.springs has shape {ksm.shape}: expected a symmetric ({n}, {n}) finite matrix"
            )
        object.__setattr__(self, "springs", ksm)
        if not all(m > 0 for m in self.mass.tolist()):
            raise ParameterError(f"vehicle.mass = {self.mass.tolist()} [kg]: every mass must be positive")
        object.__setattr__(self, "coupling", np.dot(self.shape / self.mass, self.shape.T))

    @functools.cached_property
    def is_quarter(self) -> bool:
        """Whether this is the quarter wagon's layout (:func:`quarter_wagon`): coordinates (carbody, wheel),
        one element ``u = zc - zw``, the wheel on the second coordinate, the carbody observed."""
        return bool(
            len(self.dofs) == 2 and self.n_elements == 1 and self.wheel_dof.tolist() == [1]
            and self.shape.tolist() == [[1.0, -1.0]] and self.observed.tolist() == [[1.0, 0.0]]
            and not self.has_links and not self.has_springs
        )  # fmt: skip

    @property
    def has_springs(self) -> bool:
        """Whether linear springs join the bodies besides the elements (:attr:`springs` is not zero)."""
        assert self.springs is not None
        return bool(self.springs.any())

    @property
    def has_links(self) -> bool:
        """Whether an element carries the link law (a finite series stiffness)."""
        assert self.series_stiffness is not None
        return bool(np.isfinite(self.series_stiffness).any())

    @functools.cached_property
    def lists(self) -> _Lists:
        """The same numbers as plain Python floats and lists, for the reference step (made once)."""
        return _Lists(
            n=len(self.dofs), m=self.n_elements, mass=self.mass.tolist(), shape=self.shape.tolist(),
            stiffness=self.stiffness.tolist(), preload=self.preload.tolist(), mu_kinetic=self.mu_kinetic.tolist(),
            mu_stick=self.mu_stick.tolist(), wheel_dof=self.wheel_dof.tolist(), observed=self.observed.tolist(),
            element_wheel=self.element_wheel.tolist(), coupling=self.coupling.tolist(),
            series_stiffness=self.series_stiffness.tolist(),  # type: ignore[union-attr]
            link=np.isfinite(self.series_stiffness).tolist(),  # type: ignore[arg-type]
            springs=self.springs.tolist(),  # type: ignore[union-attr]
        )  # fmt: skip

    @property
    def n_wheels(self) -> int:
        return int(self.wheel_dof.size)

    @property
    def n_elements(self) -> int:
        return int(self.stiffness.size)


@dataclass(frozen=True)
class _Lists:
    """:class:`Vehicle`'s arrays as lists (the attributes of the same names; n coordinates, m elements)."""

    n: int
    m: int
    mass: list[float]
    shape: list[list[float]]
    stiffness: list[float]
    preload: list[float]
    mu_kinetic: list[float]
    mu_stick: list[float]
    wheel_dof: list[int]
    observed: list[list[float]]
    element_wheel: list[int]
    coupling: list[list[float]]
    series_stiffness: list[float]
    link: list[bool]  # whether each element carries the link law (a finite series stiffness)
    springs: list[list[float]]  # K_s, row by row


def quarter_wagon(wagon: Wagon) -> Vehicle:
    """The paper's quarter wagon (Sect. 2.1, Eqs. 3-4): 1/4 carbody over 1/2 wheelset, one friction element."""
    return Vehicle(
        dofs=("zc", "zw"),
        mass=np.array([wagon.carbody_mass, wagon.wheel_mass]),
        shape=np.array([[1.0, -1.0]]),  # u = zc - zw
        stiffness=np.array([wagon.suspension_stiffness]),
        preload=np.array([wagon.carbody_mass * wagon.gravity]),  # N = Mc g + k u
        mu_kinetic=np.array([_kinetic_coefficient(wagon)]),
        mu_stick=np.full(1, _stick_coefficient(wagon)),
        wheel_dof=np.array([1]),
        observed=np.array([[1.0, 0.0]]),
        element_wheel=np.array([0]),
        series_stiffness=np.full(1, _series_stiffness(wagon)),
    )


def _stick_coefficient(wagon: Wagon) -> float:
    """The stick limit's coefficient over the spring's load: max(mu_s, mu_c) (docs/paper.md, note 6) times the
    friction face's share of the spring's load (:attr:`Wagon.friction_load_ratio`, 1 for the paper's element)
    [-]."""
    return max(wagon.friction_static, wagon.friction_kinetic) * wagon.friction_load_ratio


def _kinetic_coefficient(wagon: Wagon) -> float:
    """The sliding friction's coefficient over the spring's load: mu_c times the friction face's share of the
    spring's load (:attr:`Wagon.friction_load_ratio`) [-]."""
    return wagon.friction_kinetic * wagon.friction_load_ratio


def _series_stiffness(wagon: Wagon) -> float:
    """Each element's series stiffness: the link law's k_s, or infinite for the paper's rigid element [N/m]."""
    ks = wagon.friction_series_stiffness
    return math.inf if wagon.suspension == "coulomb" or ks is None else float(ks)


def two_axle_wagon(wagon: Wagon) -> Vehicle:
    """One side of a two-axle wagon: a carbody part in bounce and pitch over two half wheelsets, each axle
    under the paper's spring and load-dependent dry friction (issue 15; the paper's closing remark).

    Coordinates z = (zc, pc, zw1, zw2): the carbody part's bounce [m] and pitch [rad], positive when the
    leading end (ahead, at +wheelbase/2) goes down, and the wheels, 1 leading. The carbody part has the mass
    ``wagon.carbody_mass`` (the share of one side: twice the quarter wagon's) and the pitch inertia
    ``wagon.carbody_pitch_inertia`` about its centre; each element's deflection is the carbody's above its
    axle less the wheel's, ``u1 = zc + a pc - zw1``, ``u2 = zc - a pc - zw2``, a = wheelbase / 2, and carries
    half the carbody part's weight. With ``carbody_pitch_inertia = carbody_mass a^2`` the carbody's mass sits
    over the axles and the wagon is two quarter wagons (of ``carbody_mass / 2`` each) that share nothing but
    the track.

    Observed (the metrics' accelerations): the carbody's above axle 1 and above axle 2 (``zc'' +- a pc''``),
    then its pitch ``pc''``.
    """
    if wagon.wheelbase is None or wagon.carbody_pitch_inertia is None:
        raise ParameterError(f"wagon {wagon.name!r} has no wheelbase: it is a quarter wagon (quarter_wagon)")
    a = 0.5 * wagon.wheelbase
    mc = wagon.carbody_mass
    return Vehicle(
        dofs=("zc", "pc", "zw1", "zw2"),
        mass=np.array([mc, wagon.carbody_pitch_inertia, wagon.wheel_mass, wagon.wheel_mass]),
        shape=np.array([[1.0, a, -1.0, 0.0], [1.0, -a, 0.0, -1.0]]),
        stiffness=np.full(2, wagon.suspension_stiffness),
        preload=np.full(2, 0.5 * mc * wagon.gravity),  # N = Mc g / 2 + k u at each axle
        mu_kinetic=np.full(2, _kinetic_coefficient(wagon)),
        mu_stick=np.full(2, _stick_coefficient(wagon)),
        wheel_dof=np.array([2, 3]),
        observed=np.array([[1.0, a, 0.0, 0.0], [1.0, -a, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]),
        element_wheel=np.array([0, 1]),
        series_stiffness=np.full(2, _series_stiffness(wagon)),
    )


def bogie_wagon(wagon: Wagon) -> Vehicle:
    """One side of a bogie wagon: a carbody part in bounce and pitch on two bogie frames in bounce and pitch,
    each over two half wheelsets under a spring with load-dependent dry friction (issue 32: the Y25 bogie's
    primary suspension, its Lenoir link as :attr:`Wagon.friction_load_ratio`).

    Coordinates z = (zc, pc, zb1, pb1, zb2, pb2, zw1, zw2, zw3, zw4): the carbody part's bounce [m] and pitch
    [rad] (leading end down positive, as :func:`two_axle_wagon`'s), bogie 1's (the leading one, its centre at
    ac = bogie_spacing / 2 ahead of the carbody's) and bogie 2's (at -ac) bounce and pitch, and the wheels,
    1 leading: wheels 1, 2 under bogie 1 at ac +- ab, wheels 3, 4 under bogie 2 at -ac +- ab, ab = wheelbase /
    2 (the bogie's axle spacing). The primary elements' deflections are the frame's above its axle less the
    wheel's, ``u1 = zb1 + ab pb1 - zw1``, ``u2 = zb1 - ab pb1 - zw2``, ``u3 = zb2 + ab pb2 - zw3``, ``u4 = zb2 -
    ab pb2 - zw4``, each carrying a quarter of the carbody part's weight and half its frame's. The secondary
    suspension, the centre bowl (a pivot: no stiffness in pitch), is a linear spring of
    ``wagon.secondary_stiffness`` between the carbody above each bogie's centre and the frame,
    ``s_i = zc +- ac pc - zb_i``, without friction (its side bearers act in roll, outside this model; the
    centre bowl's friction turns the bogie in yaw): :attr:`Vehicle.springs`. With ``carbody_pitch_inertia =
    carbody_mass ac^2`` the carbody's mass sits over the bogies and the wagon is two two-axle bogie halves of
    ``carbody_mass / 2`` each that share nothing but the track.

    Observed (the metrics' accelerations): the carbody's above each wheel (``zc'' + x_w pc''``), then its pitch.
    """
    if wagon.bogie_spacing is None or wagon.wheelbase is None or wagon.carbody_pitch_inertia is None:
        raise ParameterError(f"wagon {wagon.name!r} has no bogies (wagon.bogie_spacing)")
    assert wagon.bogie_mass is not None and wagon.bogie_pitch_inertia is not None
    assert wagon.secondary_stiffness is not None
    ac, ab = 0.5 * wagon.bogie_spacing, 0.5 * wagon.wheelbase
    mc, mb, mw = wagon.carbody_mass, wagon.bogie_mass, wagon.wheel_mass
    shape = np.zeros((4, 10))
    for w, (frame, arm) in enumerate(((2, ab), (2, -ab), (4, ab), (4, -ab))):
        shape[w, frame], shape[w, frame + 1], shape[w, 6 + w] = 1.0, arm, -1.0
    secondary = np.zeros((2, 10))
    for i, (frame, at) in enumerate(((2, ac), (4, -ac))):
        secondary[i, 0], secondary[i, 1], secondary[i, frame] = 1.0, at, -1.0
    positions = [ac + ab, ac - ab, -ac + ab, -ac - ab]
    observed = np.zeros((5, 10))
    for w, x in enumerate(positions):
        observed[w, 0], observed[w, 1] = 1.0, x
    observed[4, 1] = 1.0
    return Vehicle(
        dofs=("zc", "pc", "zb1", "pb1", "zb2", "pb2", "zw1", "zw2", "zw3", "zw4"),
        mass=np.array(
            [
                mc,
                wagon.carbody_pitch_inertia,
                mb,
                wagon.bogie_pitch_inertia,
                mb,
                wagon.bogie_pitch_inertia,
                mw,
                mw,
                mw,
                mw,
            ]
        ),  # fmt: skip
        shape=shape,
        stiffness=np.full(4, wagon.suspension_stiffness),
        preload=np.full(4, wagon.spring_load),  # N = (Mc / 4 + Mb / 2) g + k u at each axle box
        mu_kinetic=np.full(4, _kinetic_coefficient(wagon)),
        mu_stick=np.full(4, _stick_coefficient(wagon)),
        wheel_dof=np.array([6, 7, 8, 9]),
        observed=observed,
        element_wheel=np.arange(4),
        series_stiffness=np.full(4, _series_stiffness(wagon)),
        springs=wagon.secondary_stiffness * (secondary.T @ secondary),
    )


@functools.lru_cache(maxsize=256)
def vehicle_of(wagon: Wagon) -> Vehicle:
    """The vehicle a wagon's parameters describe: the quarter wagon, the two-axle one with a wheelbase, the
    bogie one with bogies besides. Made once per wagon (a Vehicle is not changed after it is made; a study's
    cases share their wagons)."""
    if wagon.wheelbase is None:
        return quarter_wagon(wagon)
    return two_axle_wagon(wagon) if wagon.bogie_spacing is None else bogie_wagon(wagon)


@dataclass
class VehicleState:
    """Mutable state of a vehicle during a run (dynamic parts, SI), as plain lists.

    Attributes
    ----------
    z, v, a : displacements [m], velocities [m/s], accelerations [m/s^2] of the coordinates
    friction : friction force Ff of each element [N]
    stuck : whether each element is locked
    direction : sign of each slipping element's relative velocity ``b . z'`` [-]
    demand : the friction force that would keep each element locked, at its last stuck solve [N]
    dQ : dynamic contact force of each wheel [N]
    event_acc : per observed row (:attr:`Vehicle.observed`), the largest |acceleration| at a stick/slip
        event inside the last step, else 0 [m/s^2]
    broke : the elements that went from stick to slip in the last step
    slider : the link law's slider positions s, where each element's series spring is unstretched [m] (the
        paper's elements keep 0)
    """

    z: list[float]
    v: list[float]
    a: list[float]
    friction: list[float]
    stuck: list[bool]
    direction: list[float]
    demand: list[float]
    dQ: list[float]
    event_acc: list[float] = field(default_factory=list)
    broke: list[int] = field(default_factory=list)
    slider: list[float] = field(default_factory=list)

    @classmethod
    def at_rest(
        cls, vehicle: Vehicle, z: Sequence[float] | None = None, dQ: Sequence[float] | None = None
    ) -> VehicleState:
        """At rest with every element locked, at displacements z [m] under dynamic forces dQ [N] (default 0)."""
        n, m = len(vehicle.dofs), vehicle.n_elements
        return cls(
            z=[float(x) for x in (z if z is not None else [0.0] * n)],
            v=[0.0] * n,
            a=[0.0] * n,
            friction=[0.0] * m,
            stuck=[True] * m,
            direction=[0.0] * m,
            demand=[0.0] * m,
            dQ=[float(x) for x in (dQ if dQ is not None else [0.0] * vehicle.n_wheels)],
            event_acc=[0.0] * len(vehicle.observed),
            slider=[0.0] * m,
        )


def dot(row: Sequence[float], x: Sequence[float]) -> float:
    """sum_d row[d] x[d], in order from 0.0, as the compiled loops add (plain loops: a comprehension or a zip
    costs more than the arithmetic at these sizes)."""
    total = 0.0
    for d in range(len(row)):
        total += row[d] * x[d]
    return total


def solve_small(g: Any, b: Any, x: Any, n: int) -> None:
    """Solve ``G x = b[:n]`` into ``x`` by Gaussian elimination with partial pivoting, G the n x n matrix
    stored row by row in ``g`` (``G[i][j] = g[i * n + j]``); ``g`` and ``b`` are overwritten.

    For the constraint forces of a few stuck elements (n is their number). Written with plain indexing
    of flat sequences only, so that the reference runs it on lists and the compiled loops compile the
    same source (:mod:`wheelflat.solve.array_loop`, on a work array made once): the two add and multiply in the
    same order, and LAPACK's solver, which a compiled loop would otherwise call, takes longer to compile
    than the whole rest of the loop.
    """
    for k in range(n):
        piv = k
        for i in range(k + 1, n):
            if abs(g[i * n + k]) > abs(g[piv * n + k]):
                piv = i
        if piv != k:
            for j in range(n):
                g[k * n + j], g[piv * n + j] = g[piv * n + j], g[k * n + j]
            b[k], b[piv] = b[piv], b[k]
        for i in range(k + 1, n):
            f = g[i * n + k] / g[k * n + k]
            for j in range(k + 1, n):
                g[i * n + j] -= f * g[k * n + j]
            b[i] -= f * b[k]
    for i in range(n - 1, -1, -1):
        r = b[i]
        for j in range(i + 1, n):
            r -= g[i * n + j] * x[j]
        x[i] = r / g[i * n + i]


def link_force(
    ks: float, u: float, slider: float, N: float, mu_stick: float, mu_c: float, stuck: bool, direction: float,
    check: bool,
) -> tuple[float, bool, float]:  # fmt: skip
    """The link law's friction force (a three-parameter model: dry friction through a series stiffness).

    ``Ff = -k_s (u - s)`` while the slider sticks, ``-mu_c N d`` while it slides in the direction d (the sign
    of the deflection rate). With ``check`` the state may change: a stuck slider breaks away where ``|Ff|``
    would pass ``mu_stick N`` (then slides at ``mu_c N``), a sliding one sticks again where the deflection
    turns back (the trial force ``-k_s (u - s)`` falls inside the sliding limit: the return mapping of
    elasto-plasticity). Written with plain arithmetic so that the compiled loops compile the same source.

    The model of the UIC double-link / leaf-spring suspension as a spring in parallel with a friction element
    of its own stiffness, break-out force proportional to the load: Iwnicki, Stichel, Orlova & Hecht,
    "Dynamics of railway freight vehicles", Vehicle System Dynamics 53 (2015); P.-A. Jönsson, "Modelling and
    laboratory investigations on freight wagon link suspensions with respect to vehicle-track dynamic
    interaction", licentiate thesis, KTH, TRITA AVE 2004:48. No measured k_s of theirs is built in: a user
    gives it (``wagon.friction_series_stiffness``).

    Parameters
    ----------
    ks : series stiffness k_s [N/m]
    u : the element's deflection [m]
    slider : the slider's position s at the start of the step [m]
    N : the element's normal load [N]
    mu_stick, mu_c : breakaway and sliding coefficients [-]
    stuck, direction : the slider's state: stuck, or sliding in the direction d = +-1
    check : whether the state may change

    Returns
    -------
    (Ff [N], stuck, direction)
    """
    trial = -ks * (u - slider)
    if stuck:
        if check and abs(trial) > mu_stick * N:
            d = 1.0 if trial < 0.0 else -1.0
            return -mu_c * N * d, False, d
        return trial, True, direction
    if check and -direction * trial < mu_c * N:
        return trial, True, direction
    return -mu_c * N * direction, False, direction


def deflections(veh: Vehicle, z: Sequence[float]) -> list[float]:
    """u_e = b_e . z, each element's deflection [m]."""
    p = veh.lists
    u = [0.0] * p.m
    for e in range(p.m):
        u[e] = dot(p.shape[e], z)
    return u


def _loads(p: _Lists, u: Sequence[float]) -> list[float]:
    """N_e = W_e + k_e u_e, never negative, for the deflections u [N] (Eq. 4)."""
    N = [0.0] * p.m
    for e in range(p.m):
        N[e] = max(p.preload[e] + p.stiffness[e] * u[e], 0.0)
    return N


def normal_loads(veh: Vehicle, z: Sequence[float]) -> list[float]:
    """N_e = W_e + k_e u_e, never negative [N] (Eq. 4)."""
    return _loads(veh.lists, deflections(veh, z))


def forces(veh: Vehicle, s: VehicleState, check: bool = True) -> list[int]:
    """Set the friction forces and accelerations of ``s`` for its displacements, contact forces and stuck set.

    With ``check``, a locked element whose demand exceeds ``mu_stick N`` breaks loose (the one furthest over
    its limit first, then the rest are solved again); returns the elements that broke loose here.
    """
    p = veh.lists
    n, m = p.n, p.m
    shape, stiffness, mass = p.shape, p.stiffness, p.mass
    # the deflections and normal loads do not change while elements break loose
    u = deflections(veh, s.z)
    N = _loads(p, u)  # Eq. (4): N = W + k u
    broke = []
    spring = [0.0] * n  # K_s z, the linear springs' forces (the bogie wagon's secondary suspension)
    for d in range(n):
        spring[d] = dot(p.springs[d], s.z)
    # the link law's elements: their force is a function of the state (and breaks away or sticks here)
    link = [0.0] * m
    for e in range(m):
        if not p.link[e]:
            continue
        was = s.stuck[e]
        link[e], s.stuck[e], s.direction[e] = link_force(
            p.series_stiffness[e], u[e], s.slider[e], N[e], p.mu_stick[e], p.mu_kinetic[e], s.stuck[e],
            s.direction[e], check,
        )  # fmt: skip
        if was and not s.stuck[e]:
            broke.append(e)
    while True:
        f = [0.0] * n
        for e in range(m):
            b = shape[e]
            if p.link[e]:
                slip = link[e]
            else:
                slip = 0.0 if s.stuck[e] else -p.mu_kinetic[e] * N[e] * s.direction[e]  # Eq. (4), slip
            coef = -stiffness[e] * u[e] + slip
            for d in range(n):
                f[d] += b[d] * coef
        for d in range(n):
            f[d] -= spring[d]
        for w in range(len(p.wheel_dof)):
            f[p.wheel_dof[w]] -= s.dQ[w]
        S = []  # the stuck set: the paper's elements that stick
        for e in range(m):
            if s.stuck[e] and not p.link[e]:
                S.append(e)
        # the constraint forces of the stuck set: G_SS lambda = -B_S M^-1 f
        f_m = [0.0] * n
        for d in range(n):
            f_m[d] = f[d] / mass[d]
        rhs = [0.0] * len(S)
        for q in range(len(S)):
            rhs[q] = -dot(shape[S[q]], f_m)
        if len(S) > 1:
            g = [p.coupling[e][c] for e in S for c in S]
            lam = [0.0] * len(S)
            solve_small(g, rhs, lam, len(S))
        else:
            lam = [rhs[0] / p.coupling[S[0]][S[0]]] if S else []
        worst, excess = -1, 0.0
        for q in range(len(S)):
            e = S[q]
            s.demand[e] = lam[q]
            over = abs(lam[q]) - p.mu_stick[e] * N[e]
            if check and over > excess:
                worst, excess = e, over
        if worst < 0:
            break
        s.stuck[worst] = False
        # friction keeps its direction, at the kinetic level: it opposes the relative motion that the
        # excess demand starts
        s.direction[worst] = -1.0 if s.demand[worst] > 0 else 1.0
        broke.append(worst)
    for q in range(len(S)):
        b = p.shape[S[q]]
        for d in range(n):
            f[d] += b[d] * lam[q]
    for e in range(m):
        if p.link[e]:
            s.friction[e] = s.demand[e] = link[e]
        else:
            s.friction[e] = s.demand[e] if s.stuck[e] else -p.mu_kinetic[e] * N[e] * s.direction[e]
    a = [0.0] * n
    for d in range(n):
        a[d] = f[d] / p.mass[d]  # Eq. (3)
    s.a = a
    return broke


def observed_accelerations(
    veh: Vehicle, z: Sequence[float], dQ: Sequence[float], stuck: Sequence[bool], direction: Sequence[float],
    slider: Sequence[float],
) -> list[float]:  # fmt: skip
    """The observed accelerations (:attr:`Vehicle.observed`) in the state (z, dQ) with this stuck set, these
    directions and the link law's sliders [m/s^2]."""
    m, n = veh.n_elements, len(z)
    probe = VehicleState(list(z), [0.0] * n, [0.0] * n, [0.0] * m, list(stuck), list(direction), [0.0] * m, list(dQ),
                         slider=list(slider))  # fmt: skip
    forces(veh, probe, check=False)
    return [dot(row, probe.a) for row in veh.lists.observed]


def _keep_largest(s: VehicleState, *accelerations: list[float]) -> None:
    """event_acc[k] = max(event_acc[k], |a[k]|) over the observed rows k of each list a."""
    for acc in accelerations:
        for k in range(len(acc)):
            s.event_acc[k] = max(s.event_acc[k], abs(acc[k]))


def _along(veh: Vehicle, e: int, x: Sequence[float]) -> list[float]:
    """The part of the motion x that moves element e: ``M^-1 b (b . x) / (b M^-1 b)``; x minus it keeps
    ``b . x = 0`` and the momentum of x."""
    p = veh.lists
    b = p.shape[e]
    scale = dot(b, x) / p.coupling[e][e]
    return [b[d] / p.mass[d] * scale for d in range(len(x))]


def _between(x0: Sequence[float], x1: Sequence[float], theta: float) -> list[float]:
    """The state a fraction theta into the step, ``x0 + theta (x1 - x0)``."""
    return [a + theta * (b - a) for a, b in zip(x0, x1, strict=True)]


def step(veh: Vehicle, s: VehicleState, dt: float, contact: Callable[[list[float]], list[float]]) -> int:
    """Advance ``s`` by one step of velocity Verlet; ``contact(z at the wheels)`` returns the wheels' dQ [N].

    The stick/slip events inside the step are placed as the module docstring says. Returns the number of
    elements that went from stick to slip during the step.
    """
    p = veh.lists
    coords = range(p.n)
    # the state at the start (z, v, a and dQ are replaced by new lists below, the element lists change in place)
    z0, v0, a0, dQ0 = s.z, s.v, s.a, s.dQ
    fr0, stuck0, dir0 = list(s.friction), list(s.stuck), list(s.direction)
    vh, z = [0.0] * p.n, [0.0] * p.n
    for d in coords:
        vh[d] = v0[d] + 0.5 * dt * a0[d]
        z[d] = z0[d] + dt * vh[d]
    s.z = z
    s.dQ = list(contact([z[d] for d in p.wheel_dof]))
    broke = forces(veh, s)
    v = [0.0] * p.n
    for d in coords:
        v[d] = vh[d] + 0.5 * dt * s.a[d]
    s.v = v
    s.event_acc = [0.0] * len(p.observed)
    s.broke = broke
    for e in range(p.m):
        if p.link[e]:
            continue  # the link law's force is continuous in the state: no event to place in the step
        if e in broke:
            # the demand crossed the limit at theta (both are linear in z and dQ): stuck before, slipping after
            sign = -s.direction[e]  # the sign of the demand that broke the stick
            g0 = sign * fr0[e] - p.mu_stick[e] * normal_loads(veh, z0)[e]
            g1 = sign * s.demand[e] - p.mu_stick[e] * normal_loads(veh, s.z)[e]
            theta = min(max(g0 / (g0 - g1), 0.0), 1.0) if g1 != g0 else 0.0
            z_t, dQ_t = _between(z0, s.z, theta), _between(dQ0, s.dQ, theta)
            a_stuck = observed_accelerations(veh, z_t, dQ_t, stuck0, dir0, s.slider)
            a_slip = observed_accelerations(veh, z_t, dQ_t, s.stuck, s.direction, s.slider)
            _keep_largest(s, a_stuck, a_slip)
            # friction leaves momentum alone: the relative velocity is that of (1 - theta) dt of slip
            lock, slip = _along(veh, e, s.v), _along(veh, e, s.a)
            s.v = [s.v[d] - lock[d] + (1.0 - theta) * dt * slip[d] for d in coords]
        elif not stuck0[e] and not s.stuck[e]:
            v_end = dot(p.shape[e], s.v)
            if v_end * s.direction[e] > 0.0:
                continue
            v_start = dot(p.shape[e], v0)
            theta = min(max(v_start / (v_start - v_end), 0.0), 1.0) if v_start != v_end else 1.0
            z_t, dQ_t = _between(z0, s.z, theta), _between(dQ0, s.dQ, theta)
            a_slip = [dot(o, a0) + theta * (dot(o, s.a) - dot(o, a0)) for o in p.observed]
            lock = _along(veh, e, s.v)
            s.v = [s.v[d] - lock[d] for d in coords]  # momentum kept, b . v = 0
            s.stuck[e] = True
            if e in forces(veh, s):
                # the demand exceeds the limit: the slip reverses at once (not a new stick -> slip
                # transition) and has slipped the rest of the step in the new direction
                slip = _along(veh, e, s.a)
                s.v = [s.v[d] + (1.0 - theta) * dt * slip[d] for d in coords]
                a_rev = observed_accelerations(veh, z_t, dQ_t, s.stuck, s.direction, s.slider)
                _keep_largest(s, a_slip, a_rev)
            else:
                a_stuck = observed_accelerations(veh, z_t, dQ_t, s.stuck, s.direction, s.slider)
                _keep_largest(s, a_slip, a_stuck)
    commit_sliders(veh, s)
    return len(broke)


def commit_sliders(veh: Vehicle, s: VehicleState) -> None:
    """At the end of a step, each sliding link element's slider is where its force leaves its series spring:
    ``s = u + Ff / k_s``."""
    p = veh.lists
    for e in range(p.m):
        if p.link[e] and not s.stuck[e]:
            s.slider[e] = dot(p.shape[e], s.z) + s.friction[e] / p.series_stiffness[e]

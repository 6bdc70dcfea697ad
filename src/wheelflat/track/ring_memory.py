"""The discrete track's memory in the march: one recursion per mode of the ring, the wheels' positions in the shapes.

The rail under wheel a at step i (:mod:`wheelflat.track.discrete`, module docstring) is

    w_a(i) = sum_j weight_j Re[phi_j(x_a(i)) eta_j(i)] + R Q_a(i),
    eta_j(i) = zeta_j eta_j(i-1) + alpha_j u_j(i-1) + beta_j u_j(i),    u_j(i) = sum_b phi_j(x_b(i)) Q_b(i),

exact for an input ``u_j`` linear over the step (the contact forces are, as the continuous track's ramp weights
take them): ``zeta = exp(lambda dt)``, ``beta = (zeta - 1 - lambda dt) / (lambda^2 dt)``, ``alpha = (zeta - 1) /
lambda - beta``. The forces are the whole contact forces, the static loads with them, so that the rail's
deflection as the wheel rides over the sleepers (the parametric excitation at V / d) is in the history; the march
starts from the static deflection under the loads where the wheels stand at t = 0 (each mode ``eta_j(0) =
-u_j(0) / lambda_j``), and the rail displacement it reports is from there. The lag-0 part ``c0_a(i) = sum_j
weight_j Re[beta_j phi_j(x_a)^2] + R`` is the compliance the contact solves with, which now changes with the
wheel's place in the bay; the response under one wheel to another's force within the same step is left out, as
:data:`RING_INSTANT_CROSS_TOLERANCE` allows (refused above it).

The modes above :data:`MODE_CUTOFF` (the rail's short waves of the series, and the Timoshenko rail's rotation
branch above its cut-on near 5 kHz) are not marched: a force whose content lies well below their frequencies
moves them quasi-statically, so each is replaced by its static part, the residual compliance ``r(x) = -sum_dropped
weight_j Re[phi_j(x)^2 / lambda_j]`` at the wheel's place, added to the lag-0 compliance as the series' tail is
(the static correction of a truncated modal basis: Craig & Kurdila, Fundamentals of Structural Dynamics, 2006,
Sect. 14.3). The statics stay exact; the dynamic error of a mode of frequency ``f_j`` driven at ``f`` is ``(f /
f_j)^2`` of its small share of the compliance (measured: the paper's flat's peak force within 0.05 %, a new 60 mm
flat's within 0.1 %, of the march over every mode, benchmarks/bench_discrete.py --cutoff; tested).

The mode shapes at the wheel are read from a table over the ring by cubic Hermite interpolation (values and
slopes, both exact from the Fourier series): with ``k h`` at most :data:`GRID_KH` for the series' highest
wavenumber, its error is below ``(k h)^4 / 384`` = 4e-6 of that mode's shape.

:func:`ring_history` and :func:`ring_commit` are the fast solver's (compiled); :class:`RingReference` does the same
arithmetic in numpy for the reference solver.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .._util.jit import njit
from ..params.parameters import ParameterError
from .discrete import RingModes

#: a response under one wheel to another's force within the same step, relative to the static deflection under
#: the wheel, below which it is left out (each wheel's contact solved alone within the step). Larger than the
#: continuous track's memory.INSTANT_CROSS_TOLERANCE: on the ring it is mostly the static part of the modes
#: above the cut-off between the two wheels (1.1e-4 at a bogie's 1.8 m axle spacing), an approximation of the
#: same order as the cut-off itself, whose cost on the peak force is 0.03-0.18 % (bench_discrete.py --cutoff;
#: the Y25 wagon's new 60 mm flat at 80 km/h, cut-off 8 kHz against every mode: 0.18 %, issue 32)
RING_INSTANT_CROSS_TOLERANCE = 1e-3

#: the table's step times the series' highest wavenumber [-] (module docstring)
GRID_KH = 0.2
#: the modes of the ring the march keeps: those of frequency |lambda| / 2 pi up to this [Hz]; the others by their
#: static part (module docstring). A flat's impact, the contact resonance and the pinned-pinned resonance lie below
#: 2 kHz
MODE_CUTOFF = 8000.0


def step_weights(poles: NDArray[np.complex128], dt: float) -> tuple[NDArray[np.complex128], ...]:
    """zeta, alpha, beta of each pole for a step dt [s] (module docstring), by series where ``lambda dt`` is
    small (the closed forms cancel there)."""
    z = poles * dt
    zeta = np.exp(z)
    small = np.abs(z) < 1e-3
    zs = np.where(small, 1.0, z)
    beta = np.where(small, dt * (0.5 + z / 6.0 + z**2 / 24.0), (np.expm1(zs) - zs) / (zs * zs) * dt)
    alpha = np.where(small, dt * (0.5 + z / 3.0 + z**2 / 8.0), np.expm1(zs) / zs * dt - beta)
    return zeta, alpha, beta


@dataclass(frozen=True, eq=False)
class RingMemory:
    """The discrete track's memory for one march: the ring's modes, each wheel's start on the ring, the step.

    Attributes
    ----------
    modes : the ring's modes (:func:`wheelflat.track.discrete.ring_modes`)
    dt : the time step [s]
    speed : V [m/s]
    start : each wheel's position on the ring at t = 0 [m] (sleeper s at s d)
    static_load : each wheel's static load Qo [N]
    cutoff : the highest frequency of the modes marched [Hz], the others by their static part; None: every mode
    kept : which of the ring's modes are marched
    coef, weights, table, residual, lag0, par, state0, deflection : the arrays the loops read (made here), over
        the marched modes: coef (6, modes) the real and imaginary parts of zeta, alpha, beta; table (points, 4,
        modes) the shapes' real and imaginary parts and slopes at the grid's points; residual (points, 2) the
        residual compliance of the modes not marched [m/N] and its slope [1/N] there; lag0 (points, 2) the
        instantaneous compliance there (:meth:`lag0_compliance`) and its slope, which the loops interpolate as
        the shapes (once per wheel and step, instead of a sum over the modes); par = (grid step [m], ring length
        [m], V dt [m], tail compliance [m/N]); state0 (4, modes) eta and u at t = 0; deflection the static rail
        deflection under each wheel at t = 0 [m]
    """

    modes: RingModes
    dt: float
    speed: float
    start: NDArray[np.float64]
    static_load: NDArray[np.float64]
    cutoff: float | None = MODE_CUTOFF
    kept: NDArray[np.bool_] = field(init=False)
    coef: NDArray[np.float64] = field(init=False)
    weights: NDArray[np.float64] = field(init=False)
    table: NDArray[np.float64] = field(init=False)
    residual: NDArray[np.float64] = field(init=False)
    lag0: NDArray[np.float64] = field(init=False)
    par: NDArray[np.float64] = field(init=False)
    state0: NDArray[np.float64] = field(init=False)
    deflection: NDArray[np.float64] = field(init=False)

    def __post_init__(self) -> None:
        start = np.ascontiguousarray(self.start, dtype=float)
        load = np.ascontiguousarray(self.static_load, dtype=float)
        if start.shape != load.shape or start.ndim != 1:
            raise ParameterError(f"ring memory: starts {start.shape} and static loads {load.shape} do not match")
        modes, ring = self.modes, self.modes.ring
        L = ring.length
        k_max = 2.0 * math.pi * ring.harmonics / L
        points = max(8, math.ceil(L * k_max / GRID_KH))
        h = L / points
        x = np.arange(points + 1, dtype=float) * h
        kept = np.ones(modes.poles.size, dtype=bool)
        if self.cutoff is not None:
            kept = np.abs(modes.poles) <= 2.0 * math.pi * self.cutoff
        phi_all, slope_all = modes.rail(x), modes.rail(x, slope=True)
        phi, slope = phi_all[:, kept], slope_all[:, kept]
        table = np.ascontiguousarray(np.stack([phi.real, phi.imag, slope.real, slope.imag], axis=1))
        # the modes not marched, by their static part (module docstring)
        w_d, lam_d = modes.weights[~kept], modes.poles[~kept]
        phi_d, slope_d = phi_all[:, ~kept], slope_all[:, ~kept]
        residual = np.stack([-(w_d * (phi_d * phi_d / lam_d).real).sum(axis=1),
                             -(w_d * (2.0 * phi_d * slope_d / lam_d).real).sum(axis=1)], axis=1)  # fmt: skip
        poles, weights = modes.poles[kept], np.ascontiguousarray(modes.weights[kept])
        zeta, alpha, beta = step_weights(poles, self.dt)
        coef = np.ascontiguousarray(np.stack([zeta.real, zeta.imag, alpha.real, alpha.imag, beta.real, beta.imag]))
        par = np.array([h, L, self.speed * self.dt, ring.tail_compliance])
        # the instantaneous compliance on the grid, exact there: the marched modes' lag-0 part, the residual, the tail
        lag0 = np.stack([(weights * (beta * phi * phi).real).sum(axis=1) + residual[:, 0] + par[3],
                         (weights * (2.0 * beta * phi * slope).real).sum(axis=1) + residual[:, 1]], axis=1)  # fmt: skip
        for name, value in (("start", start), ("static_load", load), ("kept", kept), ("coef", coef),
                            ("weights", weights), ("table", table), ("residual", np.ascontiguousarray(residual)),
                            ("lag0", np.ascontiguousarray(lag0)), ("par", par)):  # fmt: skip
            object.__setattr__(self, name, value)
        # the static state under the loads at t = 0, from the table's shapes (what the march reads)
        c = np.array([shape_at(table, par, s) for s in start]).reshape(start.size, poles.size)  # (wheels, modes)
        u = (c * load[:, None]).sum(axis=0)
        eta = -u / poles
        state0 = np.ascontiguousarray(np.stack([eta.real, eta.imag, u.real, u.imag]))
        quasi_static = np.array([tabulated_at(self.residual, par, s) for s in start]) + ring.tail_compliance
        deflection = (weights * (c * eta).real).sum(axis=1) + quasi_static * load
        object.__setattr__(self, "state0", state0)
        object.__setattr__(self, "deflection", np.ascontiguousarray(deflection))
        self._check_instant_cross(c, beta, poles, quasi_static)

    def _check_instant_cross(
        self, c: NDArray[np.complex128], beta: NDArray[np.complex128], poles: NDArray[np.complex128],
        quasi_static: NDArray[np.float64],
    ) -> None:  # fmt: skip
        """Refuse wheels so close that one's force moves the rail under another within a step by more than
        :data:`INSTANT_CROSS_TOLERANCE` of the static deflection the same force makes under itself (the contacts
        are solved each alone), the modes not marched taken as static. Against the static compliance, not the
        lag-0 one: the series' modes leave a response at a distance within the first step, ``dt^2 / 6`` times the
        rail's inverse mass through a truncated series (a Dirichlet kernel; 0.4 % of the lag-0 compliance, 1.4e-6
        of the static one at the two-axle wagon's 5.4 m), which the exact rail has not."""
        static = -(self.weights * (c * c / poles).real).sum(axis=1) + quasi_static
        dropped = ~self.kept
        c_d = self.modes.rail(self.start)[:, dropped].reshape(c.shape[0], int(dropped.sum()))
        w_d, lam_d = self.modes.weights[dropped], self.modes.poles[dropped]
        for a in range(c.shape[0]):
            for b in range(c.shape[0]):
                cross = float((self.weights * (beta * c[a] * c[b]).real).sum())
                cross -= float((w_d * (c_d[a] * c_d[b] / lam_d).real).sum())
                if a != b and abs(cross) > RING_INSTANT_CROSS_TOLERANCE * static.min():
                    raise ParameterError(
                        f"ring memory: wheel {b + 1}'s force moves the rail under wheel {a + 1} within a step by "
                        f"{abs(cross) / static.min():.2g} of its static deflection, more than the "
                        f"{RING_INSTANT_CROSS_TOLERANCE:g} left out (the wheels are "
                        f"{abs(self.start[a] - self.start[b]):.3g} m apart): wheels this close are not supported on "
                        "discrete sleepers"
                    )

    @property
    def n_wheels(self) -> int:
        return int(self.start.size)

    def check_wheels(self, n_wheels: int) -> None:
        """Refuse a memory made for another number of wheels than the vehicle has."""
        if self.n_wheels != n_wheels:
            raise ParameterError(f"track memory is for {self.n_wheels} wheels, the vehicle has {n_wheels}")

    @property
    def compliance(self) -> NDArray[np.float64]:
        """Each wheel's instantaneous compliance at t = 0 [m/N] (it changes with the wheel's place in the bay)."""
        return np.array([self.lag0_compliance(s) for s in self.start])

    def lag0_compliance(self, x: float) -> float:
        """The instantaneous compliance of the rail at ring position x [m/N]: the marched modes' lag-0 response,
        the residual of those not marched and the series' tail, interpolated from the grid as the loops have it
        (what they solve the contact with; within the shapes' interpolation error, 4e-6 of the highest mode's
        part, of the sum over the interpolated shapes)."""
        return tabulated_at(self.lag0, self.par, x)

    @property
    def modes_marched(self) -> int:
        """How many of the ring's modes the march carries (the others by their static part)."""
        return int(self.weights.size)

    def arrays(self) -> tuple[NDArray[np.float64], ...]:
        """What :func:`ring_history` and :func:`ring_commit` read, with fresh state and work arrays: (coef,
        weights, table, lag0, par, start, static_load, deflection, state, work, shapes)."""
        nm = self.weights.size
        return (self.coef, self.weights, self.table, self.lag0, self.par, self.start, self.static_load,
                self.deflection, self.state0.copy(), np.zeros((2, nm)), np.zeros((self.n_wheels, 2, nm)))  # fmt: skip

    def every_mode(self) -> RingMemory:
        """The same memory marching every mode of the ring (what the sleepers' loads are made with)."""
        if self.cutoff is None or self.kept.all():
            return self
        return RingMemory(self.modes, self.dt, self.speed, self.start, self.static_load, cutoff=None)

    def reference(self) -> RingReference:
        """The same recursion in numpy, for the reference solver."""
        return RingReference(self)


@njit(cache=True, nogil=True, inline="always")
def locate(x: float, par: np.ndarray, last: int) -> tuple[int, float, float, float, float]:
    """The table's interval of ring position x [m] (wrapped onto the ring) and the cubic Hermite weights of its
    two ends' values and (times the step) slopes; ``last`` is the table's last interval."""
    h, L = par[0], par[1]
    x -= L * math.floor(x / L)
    g = min(int(x / h), last)
    t = x / h - g
    t2 = t * t
    t3 = t2 * t
    return g, 2.0 * t3 - 3.0 * t2 + 1.0, (t3 - 2.0 * t2 + t) * h, -2.0 * t3 + 3.0 * t2, (t3 - t2) * h


@njit(cache=True, nogil=True, inline="always")
def shape(table: np.ndarray, g: int, w: tuple[float, float, float, float], j: int) -> tuple[float, float]:
    """Mode j's rail shape (real, imaginary) interpolated in interval g with :func:`locate`'s weights w."""
    cr = w[0] * table[g, 0, j] + w[1] * table[g, 2, j] + w[2] * table[g + 1, 0, j] + w[3] * table[g + 1, 2, j]
    ci = w[0] * table[g, 1, j] + w[1] * table[g, 3, j] + w[2] * table[g + 1, 1, j] + w[3] * table[g + 1, 3, j]
    return cr, ci


@njit(cache=True, nogil=True, inline="always")
def scalar(values: np.ndarray, g: int, w: tuple[float, float, float, float]) -> float:
    """A quantity tabulated with its slope, ``values`` (points, 2), interpolated in interval g with
    :func:`locate`'s weights w (the lag-0 compliance [m/N])."""
    return w[0] * values[g, 0] + w[1] * values[g, 1] + w[2] * values[g + 1, 0] + w[3] * values[g + 1, 1]


def tabulated_at(values: NDArray[np.float64], par: NDArray[np.float64], x: float) -> float:
    """A quantity tabulated with its slope (the residual or the lag-0 compliance [m/N]) at ring position x [m],
    interpolated as the loop has it."""
    g, h00, h10, h01, h11 = locate(float(x), par, values.shape[0] - 2)
    return float(scalar(values, g, (h00, h10, h01, h11)))


def shape_at(table: NDArray[np.float64], par: NDArray[np.float64], x: float) -> NDArray[np.complex128]:
    """The modes' rail shapes at ring position x [m] by the table's Hermite interpolation (as the loop has it)."""
    g, *w = locate(float(x), par, table.shape[0] - 2)
    re = w[0] * table[g, 0] + w[1] * table[g, 2] + w[2] * table[g + 1, 0] + w[3] * table[g + 1, 2]
    im = w[0] * table[g, 1] + w[1] * table[g, 3] + w[2] * table[g + 1, 1] + w[3] * table[g + 1, 3]
    return np.asarray(re + 1j * im)


class RingReference:
    """:func:`ring_history` and :func:`ring_commit` in numpy (the reference solver's), stateful over a march."""

    def __init__(self, memory: RingMemory) -> None:
        self.m = memory
        c = memory.coef
        self.zeta, self.alpha, self.beta = c[0] + 1j * c[1], c[2] + 1j * c[3], c[4] + 1j * c[5]
        s = memory.state0
        self.eta, self.u = s[0] + 1j * s[1], s[2] + 1j * s[3]
        self.shapes = np.zeros((memory.n_wheels, memory.weights.size), dtype=complex)
        self.next = self.eta

    def history(self, i: int) -> tuple[list[float], list[float]]:
        """The rail under each wheel at step i from the forces before it [m], and each wheel's compliance [m/N]."""
        m = self.m
        self.next = self.zeta * self.eta + self.alpha * self.u
        hist, comp = [], []
        for a in range(m.n_wheels):
            x = m.start[a] + m.par[2] * i
            c = shape_at(m.table, m.par, x)
            self.shapes[a] = c
            c0 = tabulated_at(m.lag0, m.par, x)
            comp.append(c0)
            hist.append(float((m.weights * (c * self.next).real).sum()) + c0 * m.static_load[a] - m.deflection[a])
        return hist, comp

    def commit(self, dQ: list[float]) -> None:
        """Take step i's dynamic forces [N] into the modes."""
        self.u = (self.shapes * (self.m.static_load + np.asarray(dQ))[:, None]).sum(axis=0)
        self.eta = self.next + self.beta * self.u


def no_ring(wheels: int) -> tuple[np.ndarray, ...]:
    """The discrete track's arrays (:meth:`wheelflat.track.ring_memory.RingMemory.arrays`) of no modes: a march
    on a continuous track's weights (the same types, so one compiled loop serves both tracks)."""
    return (np.zeros((6, 0)), np.zeros(0), np.zeros((2, 4, 0)), np.zeros((2, 2)), np.zeros(4), np.zeros(wheels),
            np.zeros(wheels), np.zeros(wheels), np.zeros((4, 0)), np.zeros((2, 0)),
            np.zeros((wheels, 2, 0)))  # fmt: skip


# fastmath as in wheelflat.track.memory.history: the sums over the modes in the compiler's order
@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def ring_history(
    i: int, coef: np.ndarray, weights: np.ndarray, table: np.ndarray, lag0: np.ndarray, par: np.ndarray,
    start: np.ndarray, static: np.ndarray, deflection: np.ndarray, state: np.ndarray, work: np.ndarray,
    shapes: np.ndarray, hist: np.ndarray, comp: np.ndarray,
) -> None:  # fmt: skip
    """The rail under each wheel at step i from the forces before it, into ``hist`` [m], and each wheel's
    compliance into ``comp`` [m/N]; the modes advanced to the step without its forces into ``work``, the wheels'
    shapes into ``shapes`` (what :func:`ring_commit` needs). Arrays as :meth:`RingMemory.arrays` makes them."""
    nm = weights.size
    for j in range(nm):
        zr, zi, ar, ai = coef[0, j], coef[1, j], coef[2, j], coef[3, j]
        sr, si, ur, ui = state[0, j], state[1, j], state[2, j], state[3, j]
        work[0, j] = zr * sr - zi * si + ar * ur - ai * ui
        work[1, j] = zr * si + zi * sr + ar * ui + ai * ur
    last = table.shape[0] - 2
    for a in range(start.size):
        g, h00, h10, h01, h11 = locate(start[a] + par[2] * i, par, last)
        w = (h00, h10, h01, h11)
        hs = 0.0
        for j in range(nm):
            cr, ci = shape(table, g, w, j)
            shapes[a, 0, j] = cr
            shapes[a, 1, j] = ci
            hs += weights[j] * (cr * work[0, j] - ci * work[1, j])
        comp[a] = scalar(lag0, g, w)
        hist[a] = hs + comp[a] * static[a] - deflection[a]


@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def ring_commit(
    coef: np.ndarray, static: np.ndarray, state: np.ndarray, work: np.ndarray, shapes: np.ndarray, dQ: np.ndarray
) -> None:  # fmt: skip
    """Take step i's dynamic forces dQ [N] into the modes (after :func:`ring_history` of the step)."""
    nm = work.shape[1]
    for j in range(nm):
        ur = 0.0
        ui = 0.0
        for a in range(static.size):
            q = static[a] + dQ[a]
            ur += shapes[a, 0, j] * q
            ui += shapes[a, 1, j] * q
        state[2, j] = ur
        state[3, j] = ui
        state[0, j] = work[0, j] + coef[4, j] * ur - coef[5, j] * ui
        state[1, j] = work[1, j] + coef[4, j] * ui + coef[5, j] * ur


def sleeper_rows(memory: RingMemory) -> NDArray[np.float64]:
    """Each sleeper's rail-seat load, ballast load and displacement as rows over the modes: ``rows[q, s, p, j]``,
    q = 0 the rail-seat (pad) load ``kp (w(x_s) - z_s) + cp (w_t(x_s) - z_s,t)`` [N], 1 the ballast load ``kb z_s
    + cb z_s,t`` [N], 2 the displacement ``z_s`` [m]; p = 0, 1 the real and imaginary parts of the row, the
    quantity being ``sum_j weight_j Re[row_j eta_j]`` (the modes' state is ``[phi_j, lambda_j phi_j] eta_j``)."""
    modes, ring = memory.modes, memory.modes.ring
    phi, lam = modes.shapes, modes.poles
    n = ring.sleepers
    rail = ring.rail_vector(ring.sleeper_positions) @ phi  # (sleepers, modes)
    z = phi[[ring.sleeper_dof(s) for s in range(n)]]
    each = ring.track.per_sleeper(ring.spacing)
    kp = each["rail_seat_stiffness"] * ring.pad_factor[:, None]
    cp = each["rail_seat_damping"] * ring.pad_factor[:, None]
    kb = each["sleeper_ballast_stiffness"] * ring.ballast_factor[:, None]
    cb = each["sleeper_ballast_damping"] * ring.ballast_factor[:, None]
    rows = np.stack([(kp + cp * lam) * (rail - z), (kb + cb * lam) * z, z + 0j * lam])
    return np.ascontiguousarray(np.stack([rows.real, rows.imag], axis=2))


def moment_tables(memory: RingMemory) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The rail's bending moment over the ring for :func:`sleeper_march`, on the memory's grid: the modes' moment
    shapes and their slopes (points, 4, modes), as the shapes' table; and the series' quasi-static tail of a unit
    point force at distance r (points, 2: :meth:`wheelflat.track.discrete.Ring.tail_moment` and its slope, the
    slope at r = 0 the side r > 0's and at r = L the side below's, so that the kink at the force lies on the
    grid's ends). Over every mode (:meth:`RingMemory.every_mode`)."""
    ring = memory.modes.ring
    h, L = memory.par[0], memory.par[1]
    x = np.arange(memory.table.shape[0], dtype=float) * h
    x[-1] = L
    m, slope = memory.modes.moment(x), memory.modes.moment(x, slope=True)
    shapes = np.ascontiguousarray(np.stack([m.real, m.imag, slope.real, slope.imag], axis=1))
    tails = np.ascontiguousarray(np.stack([ring.tail_moment(x), ring.tail_moment(x, slope=True)], axis=1))
    return shapes, tails


@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def sleeper_march(
    ring: tuple, rows: np.ndarray, moments: np.ndarray, tails: np.ndarray, Q: np.ndarray, kept: np.ndarray,
    series: np.ndarray, peaks: np.ndarray, under: np.ndarray, spacing: float,
) -> None:  # fmt: skip
    """The modes' recursion again over a run's contact forces ``Q[w, i]`` [N], by the march's own
    :func:`ring_history` and :func:`ring_commit` over ``ring`` (:meth:`RingMemory.arrays`), and from its state each
    sleeper's loads and displacement (:func:`sleeper_rows`): the series of the sleepers ``kept`` into ``series[k,
    q, i]``, every sleeper's largest into ``peaks[s, q]`` (the displacement's largest downward), each wheel's
    sleeper nearest to it at each step, its loads' largest into ``under[w, q]`` (q = 0, 1), and the rail's
    bending moment under each wheel, its largest (sagging) into ``under[w, 2]`` [N m]: the modes' moment
    (``moments``, :func:`moment_tables`) and the series' quasi-static tails (``tails``) of the wheels' forces and,
    with the opposite sign, of the pads' reactions."""
    coef, weights, table, lag0, par, start, static, deflection, state, work, shapes = ring
    nm = weights.size
    nw = start.size
    ns = rows.shape[1]
    L = par[1]
    hist = np.empty(nw)
    comp = np.empty(nw)
    dQ = np.empty(nw)
    values = np.empty((ns, 3))
    peaks[:, :] = -np.inf
    under[:, :] = -np.inf
    for i in range(Q.shape[1]):
        if i > 0:
            ring_history(i, coef, weights, table, lag0, par, start, static, deflection, state, work, shapes, hist,
                         comp)  # fmt: skip
            for a in range(nw):
                dQ[a] = Q[a, i] - static[a]
            ring_commit(coef, static, state, work, shapes, dQ)
        for s in range(ns):
            for qq in range(3):
                v = 0.0
                for j in range(nm):
                    v += weights[j] * (rows[qq, s, 0, j] * state[0, j] - rows[qq, s, 1, j] * state[1, j])
                values[s, qq] = v
                if v > peaks[s, qq]:
                    peaks[s, qq] = v
        for k in range(kept.size):
            for qq in range(3):
                series[k, qq, i] = values[kept[k], qq]
        last = table.shape[0] - 2
        for a in range(nw):
            x = start[a] + par[2] * i
            x -= L * math.floor(x / L)
            s = int(math.floor(x / spacing + 0.5)) % ns  # the sleeper nearest the wheel
            for qq in range(2):
                if values[s, qq] > under[a, qq]:
                    under[a, qq] = values[s, qq]
            g, h00, h10, h01, h11 = locate(x, par, last)
            w = (h00, h10, h01, h11)
            moment = 0.0
            for j in range(nm):
                cr, ci = shape(moments, g, w, j)
                moment += weights[j] * (cr * state[0, j] - ci * state[1, j])
            for b in range(nw):  # the wheels' tails, at the distance from each (0 for itself)
                gb, b00, b10, b01, b11 = locate(x - (start[b] + par[2] * i), par, last)
                moment += scalar(tails, gb, (b00, b10, b01, b11)) * Q[b, i]
            for t in range(ns):  # the pads' reactions' tails
                gt, t00, t10, t01, t11 = locate(x - t * spacing, par, last)
                moment -= scalar(tails, gt, (t00, t10, t01, t11)) * values[t, 0]
            if moment > under[a, 2]:
                under[a, 2] = moment


@dataclass(frozen=True, eq=False)
class SleeperLoads:
    """The discrete track's sleepers through a run (:func:`sleeper_loads`).

    Attributes
    ----------
    positions : the kept sleepers' track positions [m]
    series : ``series[k, q, i]``, kept sleeper k's rail-seat load (q = 0) [N], ballast load (1) [N] and
        displacement (2) [m] at step i, totals (the static loads with the dynamic response; compression and
        downward positive)
    peaks : ``peaks[s, q]``, every sleeper of the ring's largest of each through the run
    under : ``under[w, q]``, the largest rail-seat (q = 0) and ballast (1) load of the sleeper nearest to wheel w
        at each step, as an instrument riding with the wheel would read the sleeper below it [N], and the
        rail's largest bending moment under the wheel (2, sagging) [N m]
    """

    positions: NDArray[np.float64]
    series: NDArray[np.float64]
    peaks: NDArray[np.float64]
    under: NDArray[np.float64]


#: the sleepers whose loads a run keeps through time: those within this many bays of the first impact (x = 0)
KEPT_BAYS = 2.0


def sleeper_loads(memory: RingMemory, Q: NDArray[np.float64], bay_position: float) -> SleeperLoads:
    """The loads on the sleepers through a run whose contact forces were ``Q[w, i]`` [N] (a run on ``memory``),
    the sleepers within :data:`KEPT_BAYS` of the track's x = 0 kept through time; ``bay_position`` places the ring
    on the track (ring position = x + bay_position d, :func:`wheelflat.model.system.scenario_ring_memory`). Every
    mode of the ring is marched here, those the contact's march left to their static part included: a sleeper's
    load is a sum over the whole ring's modes, not the rail's under the wheel alone."""
    memory = memory.every_mode()
    ring = memory.modes.ring
    d, n = ring.spacing, ring.sleepers
    offsets = np.arange(-math.floor(KEPT_BAYS + bay_position), math.floor(KEPT_BAYS + 1 - bay_position) + 1)
    x = (offsets - bay_position) * d
    keep = np.abs(x) <= KEPT_BAYS * d + 1e-9
    offsets, x = offsets[keep], x[keep]
    kept = np.ascontiguousarray(offsets % n, dtype=np.int64)
    Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=float)
    series = np.zeros((kept.size, 3, Q.shape[1]))
    peaks = np.zeros((n, 3))
    under = np.zeros((memory.n_wheels, 3))
    sleeper_march(memory.arrays(), sleeper_rows(memory), *moment_tables(memory), Q, kept, series, peaks, under, d)
    return SleeperLoads(x, series, peaks, under)

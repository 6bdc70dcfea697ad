"""Quarter wagon with a dry-friction suspension: the 2-DOF oscillator of Eqs. (3)-(4).

Dynamic displacements from static equilibrium, z positive downward::

    Mc zc'' + k (zc - zw) - Ff = 0
    Mw zw'' + k (zw - zc) + Ff = -dQ                                   Eq. (3)

Coulomb friction whose normal load is the suspension load N = Mc g + k (zc - zw) (docs/paper.md, note 7)::

    slip  (zc' != zw'):  Ff = -mu_c N sgn(zc' - zw')
    stick (zc' == zw'):  |Ff| <= mu_s N                                  Eq. (4)

While stuck, both bodies share one acceleration ``-dQ / (Mc + Mw)`` and the friction force is the
demand ``Ff = k u - Mc dQ / (Mc + Mw)`` (u = zc - zw). When the printed coefficients have
mu_s < mu_c (docs/paper.md, note 6), a demand between mu_s N and mu_c N can neither stick nor slip
consistently; stick is kept while ``|demand| <= max(mu_s, mu_c) N``, which makes the answer converge
with the time step.

The integrator is velocity Verlet (kick-drift-kick), second order for smooth motion. Both events are
placed inside the step, at the fraction theta found by linear interpolation:

* slip -> stick: the relative velocity changes sign during the step; the bodies take their common
  (momentum-conserving) velocity and stick if the demand allows it, else the slip reverses and has run
  the rest of the step, (1 - theta) dt, the other way;
* stick -> slip (breakaway): the demand crosses the limit ``mu_stick N`` during the step; the bodies moved
  together up to theta and slip from there, so their relative velocity at the end of the step is that of
  (1 - theta) dt of slip.

At each event the carbody acceleration jumps; its values on both sides of the jump, at theta, go into
``event_acc`` so that the largest carbody acceleration converges at the solver's order even where the
jump is the peak (a static coefficient above the kinetic one).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from .params import Wagon


@dataclass
class WagonState:
    """Mutable state of the quarter wagon during a run (dynamic parts, SI).

    Attributes
    ----------
    zc, zw : carbody and wheel displacement [m]
    vc, vw : their velocities [m/s]
    ac, aw : their accelerations [m/s^2]
    friction : suspension friction force Ff [N]
    dQ : dynamic contact force [N]
    stuck : whether the suspension is locked
    direction : sign of the relative velocity zc' - zw' while slipping [-]
    event_acc : largest |carbody acceleration| at a stick/slip event inside the last step, else 0 [m/s^2]
    """

    zc: float = 0.0
    zw: float = 0.0
    vc: float = 0.0
    vw: float = 0.0
    ac: float = 0.0
    aw: float = 0.0
    friction: float = 0.0
    dQ: float = 0.0
    stuck: bool = True
    direction: float = 0.0
    event_acc: float = 0.0


class WagonModel:
    """Constants of Eqs. (3)-(4) and the per-step update, for one wagon.

    Parameters
    ----------
    wagon : masses [kg], stiffness [N/m], friction coefficients [-], gravity [m/s^2]
    """

    def __init__(self, wagon: Wagon) -> None:
        self.mc = wagon.carbody_mass
        self.mw = wagon.wheel_mass
        self.k = wagon.suspension_stiffness
        self.mu_kinetic = wagon.friction_kinetic
        self.mu_stick = max(wagon.friction_static, wagon.friction_kinetic)  # docs/paper.md, note 6
        self.suspension_load = wagon.carbody_mass * wagon.gravity
        self.total_mass = wagon.carbody_mass + wagon.wheel_mass

    def normal_load(self, u: float) -> float:
        """N = Mc g + k u, never negative [N] (Eq. 4)."""
        return max(self.suspension_load + self.k * u, 0.0)

    def stick_demand(self, u: float, dQ: float) -> float:
        """Friction force that keeps the suspension locked under dQ [N]."""
        return self.k * u - self.mc * dQ / self.total_mass

    def forces(self, s: WagonState, u: float) -> bool:
        """Set friction and accelerations of ``s`` for the spring deflection u [m].

        Returns True when a locked suspension breaks loose here (a stick -> slip transition).
        """
        broke = False
        if s.stuck:
            demand = self.stick_demand(u, s.dQ)
            if abs(demand) <= self.mu_stick * self.normal_load(u):
                s.friction = demand
                s.ac = s.aw = -s.dQ / self.total_mass
                return False
            s.stuck = False
            broke = True
            # friction keeps its direction, at the kinetic level: it opposes the relative motion
            # that the excess demand starts
            s.direction = -1.0 if demand > 0 else 1.0
        s.friction = -self.mu_kinetic * self.normal_load(u) * s.direction  # Eq. (4), slip
        s.ac = (-self.k * u + s.friction) / self.mc  # Eq. (3)
        s.aw = (self.k * u - s.friction - s.dQ) / self.mw  # Eq. (3)
        return broke

    def slip_acceleration(self, u: float, direction: float) -> float:
        """Carbody acceleration while slipping in ``direction`` at deflection u [m/s^2] (Eqs. 3-4)."""
        return (-self.k * u - self.mu_kinetic * self.normal_load(u) * direction) / self.mc

    def step(self, s: WagonState, dt: float, contact: Callable[[float], float]) -> bool:
        """Advance ``s`` by one step of velocity Verlet; ``contact(zw)`` returns dQ at the new step [N].

        The stick/slip events inside the step are placed as the module docstring says. Returns True when
        the suspension went from stick to slip during the step.
        """
        v_start = s.vc - s.vw
        u_start, dQ_start, ac_start = s.zc - s.zw, s.dQ, s.ac
        was_stuck = s.stuck
        vc = s.vc + 0.5 * dt * s.ac
        vw = s.vw + 0.5 * dt * s.aw
        s.zc += dt * vc
        s.zw += dt * vw
        s.dQ = contact(s.zw)
        u = s.zc - s.zw
        broke = self.forces(s, u)
        s.vc = vc + 0.5 * dt * s.ac
        s.vw = vw + 0.5 * dt * s.aw
        v_end = s.vc - s.vw
        s.event_acc = 0.0
        M = self.total_mass
        if broke and was_stuck:
            # the demand crossed the limit at theta (both are linear in u and dQ): stuck before, slipping after
            sign = -s.direction  # the sign of the demand that broke the stick
            g0 = sign * self.stick_demand(u_start, dQ_start) - self.mu_stick * self.normal_load(u_start)
            g1 = sign * self.stick_demand(u, s.dQ) - self.mu_stick * self.normal_load(u)
            theta = min(max(g0 / (g0 - g1), 0.0), 1.0) if g1 != g0 else 0.0
            u_b = u_start + theta * (u - u_start)
            a_stuck = -(dQ_start + theta * (s.dQ - dQ_start)) / M
            s.event_acc = max(abs(a_stuck), abs(self.slip_acceleration(u_b, s.direction)))
            v = (self.mc * s.vc + self.mw * s.vw) / M  # friction leaves momentum alone
            v_rel = (s.ac - s.aw) * (1.0 - theta) * dt
            s.vc = v + self.mw / M * v_rel
            s.vw = v - self.mc / M * v_rel
        elif not s.stuck and not broke and v_end * s.direction <= 0.0:
            theta = min(max(v_start / (v_start - v_end), 0.0), 1.0) if v_start != v_end else 1.0
            u_t = u_start + theta * (u - u_start)
            a_slip = ac_start + theta * (s.ac - ac_start)  # the slip's own acceleration up to the event
            a_stuck = -(dQ_start + theta * (s.dQ - dQ_start)) / M
            v = (self.mc * s.vc + self.mw * s.vw) / M  # friction leaves momentum alone
            s.vc = s.vw = v
            s.stuck = True
            if self.forces(s, u):
                # the demand exceeds the limit: the slip reverses at once (not a new stick -> slip
                # transition) and has slipped the rest of the step in the new direction
                v_rel = (s.ac - s.aw) * (1.0 - theta) * dt
                s.vc = v + self.mw / M * v_rel
                s.vw = v - self.mc / M * v_rel
                s.event_acc = max(abs(a_slip), abs(self.slip_acceleration(u_t, s.direction)))
            else:
                s.event_acc = max(abs(a_slip), abs(a_stuck))
        return broke

"""Quarter wagon with a dry-friction suspension: the 2-DOF oscillator of Eqs. (3)-(4).

Dynamic displacements from static equilibrium, z positive downward::

    Mc zc'' + k (zc - zw) - Ff = 0
    Mw zw'' + k (zw - zc) + Ff = -dQ                                   Eq. (3)

Coulomb friction whose normal load is the suspension load N = Mc g + k (zc - zw) (NOTES item 7)::

    slip  (zc' != zw'):  Ff = -mu_c N sgn(zc' - zw')
    stick (zc' == zw'):  |Ff| <= mu_s N                                  Eq. (4)

While stuck, both bodies share one acceleration ``-dQ / (Mc + Mw)`` and the friction force is the
demand ``Ff = k u - Mc dQ / (Mc + Mw)`` (u = zc - zw). When the printed coefficients have
mu_s < mu_c (NOTES item 6), a demand between mu_s N and mu_c N can neither stick nor slip
consistently; stick is kept while ``|demand| <= max(mu_s, mu_c) N``, which makes the answer converge
with the time step.

The integrator is velocity Verlet (kick-drift-kick), second order for smooth motion. The slip direction
at the new step is the sign of the half-step relative velocity; a relative velocity that changes sign
during a step ends the slip: the bodies take their common (momentum-conserving) velocity and stick if
the demand allows it.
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
        self.mu_stick = max(wagon.friction_static, wagon.friction_kinetic)  # NOTES item 6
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

    def step(self, s: WagonState, dt: float, contact: Callable[[float], float]) -> bool:
        """Advance ``s`` by one step of velocity Verlet; ``contact(zw)`` returns dQ at the new step [N].

        While slipping, friction keeps the direction of the slip through the step; if the relative
        velocity then ends the step reversed, the reversal is placed at the fraction theta of the step
        (linear in time), where the suspension sticks if the demand allows it, or else slips back.
        Returns True when the suspension went from stick to slip during the step.
        """
        v_start = s.vc - s.vw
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
        if not s.stuck and not broke and v_end * s.direction <= 0.0:
            theta = min(max(v_start / (v_start - v_end), 0.0), 1.0) if v_start != v_end else 1.0
            v = (self.mc * s.vc + self.mw * s.vw) / self.total_mass  # friction leaves momentum alone
            s.vc = s.vw = v
            s.stuck = True
            if self.forces(s, u):
                # the demand exceeds the limit: the slip reverses at once (not a new stick -> slip
                # transition) and has slipped the rest of the step in the new direction
                v_rel = (s.ac - s.aw) * (1.0 - theta) * dt
                s.vc = v + self.mw / self.total_mass * v_rel
                s.vw = v - self.mc / self.total_mass * v_rel
        return broke

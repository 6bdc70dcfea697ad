"""Reference time-marching solver: vehicle, contact and track convolution, coupled step by step.

Contract
--------
``solve_reference(wagon=, track=, contact=, flat=, speed=, settings=)`` marches from static equilibrium
(t = 0, all dynamic parts zero, suspension stuck) over ``settings.revolutions`` wheel revolutions with
the fixed step ``settings.dt`` and returns a dict of arrays on ``t = 0, dt, ..., N dt`` (SI units):

``t, Q, dQ, zc, zw, vc, vw, rail, r, friction, elastic, ac, aw, stuck``.

At each step the wagon is advanced by velocity Verlet (:mod:`wheelflat.vehicle`); the rail displacement
under the wheel is the convolution of the dynamic contact force with the track's Green's function for a
piecewise-linear force (:func:`wheelflat.track.green_function`). Its weight for the current step is
treated implicitly, so the contact force solves Eq. (18) with Eq. (11) exactly at every step.

This solver is kept short and direct (O(N M) work for N steps and M memory weights): it is the truth
that faster solvers are checked against.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from .contact import contact_force, linear_stiffness, static_deflection
from .flat import flat_excitation, passage_time
from .params import Contact, Flat, ParameterError, SolverSettings, Track, Wagon
from .track import GreenFunction, critical_speed, green_function
from .vehicle import WagonModel, WagonState

#: fewest time steps per period of the wheel on the contact spring, 2 pi sqrt(Mw / kH)
STEPS_PER_CONTACT_PERIOD = 100
#: fewest time steps while the flat rolls over the rail, 2l / V
STEPS_PER_FLAT_PASSAGE = 40
#: largest speed, as a fraction of the track's critical speed, for which results are returned
CRITICAL_SPEED_LIMIT = 0.7


def check_run(wagon: Wagon, track: Track, contact: Contact, flat: Flat, speed: float, settings: SolverSettings) -> None:
    """Refuse a run whose numbers the method cannot be trusted for; raise :class:`ParameterError`.

    * speed: positive and below ``CRITICAL_SPEED_LIMIT`` of the track's critical speed;
    * time step: at least ``STEPS_PER_CONTACT_PERIOD`` steps per contact period and
      ``STEPS_PER_FLAT_PASSAGE`` steps per passage of the flat.
    """
    if not (math.isfinite(speed) and 0.1 < speed <= 120.0):
        raise ParameterError(
            f"speed = {speed * 3.6:g} km/h is outside the plausible range [0.36, 432] km/h "
            "(the API takes m/s, the CLI km/h)"
        )
    v_cr = critical_speed(track)
    if speed >= CRITICAL_SPEED_LIMIT * v_cr:
        raise ParameterError(
            f"speed = {speed * 3.6:g} km/h is too close to the track's critical speed {v_cr * 3.6:.0f} km/h "
            f"(limit {CRITICAL_SPEED_LIMIT:.0%} of it)"
        )
    kH = linear_stiffness(wagon.static_load, contact)
    period = 2 * math.pi * math.sqrt(wagon.wheel_mass / kH)
    dt_max = period / STEPS_PER_CONTACT_PERIOD
    if flat.depth > 0:
        dt_max = min(dt_max, passage_time(speed, flat) / STEPS_PER_FLAT_PASSAGE)
    if settings.dt > dt_max:
        raise ParameterError(
            f"solver.dt = {settings.dt:g} s is too coarse: at most {dt_max:.3g} s for this contact stiffness "
            f"({STEPS_PER_CONTACT_PERIOD} steps per {period * 1e3:.2f} ms contact period) and flat passage "
            f"({STEPS_PER_FLAT_PASSAGE} steps per {passage_time(speed, flat) * 1e3:.2f} ms)"
        )
    if wagon.friction_static < wagon.friction_kinetic:
        warnings.warn(
            f"wagon.friction_static = {wagon.friction_static:g} is below wagon.friction_kinetic = "
            f"{wagon.friction_kinetic:g}; stick holds while the demand is at most the larger one (NOTES item 6)",
            stacklevel=3,
        )


def window_steps(wagon: Wagon, speed: float, settings: SolverSettings) -> int:
    """Number of time steps in the window of ``settings.revolutions`` revolutions [-]."""
    duration = settings.revolutions * 2 * math.pi * wagon.wheel_radius / speed
    return int(math.ceil(duration / settings.dt - 1e-9))


def track_green_function(track: Track, speed: float, settings: SolverSettings) -> GreenFunction:
    """The track Green's function for these settings."""
    return green_function(
        track, speed, settings.dt, settings.memory, n_nodes=settings.wavenumbers, k_max=settings.max_wavenumber
    )


def solve_reference(
    *,
    wagon: Wagon,
    track: Track,
    contact: Contact,
    flat: Flat,
    speed: float,
    settings: SolverSettings,
    green: GreenFunction | None = None,
) -> dict[str, Any]:
    """Simulate one run with the reference solver; see the module docstring for the contract.

    Parameters
    ----------
    wagon, track, contact, flat : model parameters (SI)
    speed : V [m/s]
    settings : time step [s], window [rev], Green's function settings
    green : a precomputed Green's function for (track, speed, dt), else it is computed
    """
    check_run(wagon, track, contact, flat, speed, settings)
    dt = settings.dt
    if green is None:
        green = track_green_function(track, speed, settings)
    elif not (math.isclose(green.dt, dt) and math.isclose(green.speed, speed)):
        raise ParameterError(f"green function is for dt={green.dt:g} s, V={green.speed:g} m/s, not this run")
    n = window_steps(wagon, speed, settings)
    t = np.arange(n + 1) * dt
    r = flat_excitation(t, speed, wagon.wheel_radius, flat)

    Qo = wagon.static_load
    kH = linear_stiffness(Qo, contact)
    CH = contact.hertz_constant
    delta_o = Qo / kH if contact.law == "linear" else static_deflection(Qo, CH)
    c = green.weights
    c0 = float(c[0])
    c_rev = c[:0:-1].copy()  # c_M, ..., c_1: history weights, oldest first
    M = c_rev.size

    dQ = np.zeros(n + 1)
    rail = np.zeros(n + 1)
    out = {name: np.zeros(n + 1) for name in ("zc", "zw", "vc", "vw", "friction", "ac", "aw")}
    stuck = np.ones(n + 1, dtype=bool)
    model = WagonModel(wagon)
    s = WagonState()

    for i in range(1, n + 1):
        m = min(i, M)
        history = float(np.dot(c_rev[M - m :], dQ[i - m : i]))

        def dynamic_force(zw: float, i: int = i, history: float = history) -> float:
            q = contact_force(delta_o + zw - history - r[i], c0, Qo, contact.law, kH, CH)  # Eq. (18)
            return q - Qo

        model.step(s, dt, dynamic_force)
        dQ[i] = s.dQ
        rail[i] = history + c0 * s.dQ
        out["zc"][i], out["zw"][i], out["vc"][i], out["vw"][i] = s.zc, s.zw, s.vc, s.vw
        out["friction"][i], out["ac"][i], out["aw"][i] = s.friction, s.ac, s.aw
        stuck[i] = s.stuck
        if not (math.isfinite(s.zw) and math.isfinite(s.dQ)):
            raise FloatingPointError(f"non-finite state at step {i} (t = {i * dt:.6g} s)")

    return {
        "t": t,
        "Q": Qo + dQ,
        "dQ": dQ,
        "rail": rail,
        "r": r,
        "elastic": wagon.suspension_stiffness * (out["zc"] - out["zw"]),
        "stuck": stuck,
        **out,
    }

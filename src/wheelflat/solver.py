"""Reference time-marching solver: vehicle, contact and track convolution, coupled step by step.

Contract
--------
``solve_reference(wagon=, track=, contact=, flat=, speed=, settings=)`` marches from static equilibrium
(t = 0, all dynamic parts zero, suspension stuck) over ``settings.revolutions`` wheel revolutions with
the fixed step ``settings.dt`` and returns a dict of arrays on ``t = 0, dt, ..., N dt`` (SI units):

``t, Q, dQ, zc, zw, vc, vw, rail, r, friction, elastic, ac, aw, stuck``, and ``metrics``, a dict of the
run's metrics accumulated during the march by :class:`wheelflat.metrics.Accumulator`.

At each step the wagon is advanced by velocity Verlet (:mod:`wheelflat.vehicle`); the rail displacement
under the wheel is the convolution of the dynamic contact force with the track's Green's function for a
piecewise-linear force (:func:`wheelflat.track.green_function`). Its weight for the current step is
treated implicitly, so the contact force solves Eq. (18) with Eq. (11) exactly at every step.

This solver is kept short and direct (O(N M) work for N steps and M memory weights): it is the truth
that faster solvers are checked against.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .checks import check_memory, check_run, check_series_memory
from .contact import contact_force, linear_stiffness, static_deflection
from .flat import flat_excitation
from .metrics import Accumulator, Passages
from .params import Contact, Flat, NumericalError, ParameterError, SolverSettings, Track, Wagon
from .track import GreenFunction, green_function
from .vehicle import WagonModel, WagonState

#: bump when the time march or a metric's definition changes its results (stored study cases made by another are
#: not reused)
MARCH_VERSION = 3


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
    check_memory(green.static_compliance, track, speed)
    n = window_steps(wagon, speed, settings)
    check_series_memory(n, settings)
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
    acc = Accumulator(Qo, dt, Passages.of(wagon.wheel_radius, flat.length, settings.revolutions))

    for i in range(1, n + 1):
        m = min(i, M)
        history = float(np.dot(c_rev[M - m :], dQ[i - m : i]))

        def dynamic_force(zw: float, i: int = i, history: float = history) -> float:
            q = contact_force(delta_o + zw - history - r[i], c0, Qo, contact.law, kH, CH)  # Eq. (18)
            return q - Qo

        broke = model.step(s, dt, dynamic_force)
        acc.add(speed * (i * dt) / (2.0 * math.pi * wagon.wheel_radius), Qo + s.dQ, s.ac, s.stuck, broke, s.event_acc)
        dQ[i] = s.dQ
        rail[i] = history + c0 * s.dQ
        out["zc"][i], out["zw"][i], out["vc"][i], out["vw"][i] = s.zc, s.zw, s.vc, s.vw
        out["friction"][i], out["ac"][i], out["aw"][i] = s.friction, s.ac, s.aw
        stuck[i] = s.stuck
        if not (math.isfinite(s.zw) and math.isfinite(s.dQ)):
            raise NumericalError(f"non-finite state at step {i} (t = {i * dt:.6g} s)")

    return {
        "t": t,
        "Q": Qo + dQ,
        "dQ": dQ,
        "rail": rail,
        "r": r,
        "elastic": wagon.suspension_stiffness * (out["zc"] - out["zw"]),
        "stuck": stuck,
        **out,
        "metrics": acc.result(),
    }

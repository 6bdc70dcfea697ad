"""On a rigid track, the speed at which the wheel first loses contact over a flat, against the closed form of a
wheel on its contact spring (issue 14).

With the rail held still (a track memory of zero weights), a frictionless suspension and a linear contact of
stiffness kH, the wheel is an undamped oscillator of frequency w = sqrt(kH / Mw) pressed down by its static
load Qo and driven by the input r(t); the suspension spring lets go of ks r as the wheel drops (up to 2.3 kN
over a new flat), which :func:`unloading` keeps. Over the paper's flat (raw) r'' = A cos(W t), A = (e/2) W^2,
W = pi V / l; over a new flat (trajectory) the centre pivots on the entry edge, r = R (1 - cos(V t / R)), so
again r'' = A cos(W t) with A = V^2 / R, W = V / R, up to the instant the face is level. The exact response
from rest unloads the contact by

    Qo - Q(t) = Mw A / (1 - W^2 / w^2) (cos W t - cos w t)

(and, after the paper's flat, by the amplitude of the free oscillation it leaves); contact is first lost at
the speed where its largest value reaches Qo. As kH grows this tends to twice the quasi-static unloading
Mw A (a step of acceleration overshoots twice in an undamped spring): V = (l / pi) sqrt(Qo / (Mw e)) for the
paper's flat, 30.2 km/h for 0.2 mm x 60 mm, and V = sqrt(R Qo / (2 Mw)) for the new flat, 22.3 km/h; a
perfectly rigid, inelastic contact would keep the wheel on the rail up to sqrt(2) times these (the often
quoted sqrt(R Qo / Mw) of a wheel pivoting over an edge).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import wheelflat as wf
from wheelflat import Contact, Flat, NewFlat, SolverSettings
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import compile_system
from wheelflat.solve.fast import march_fast
from wheelflat.track.memory import TrackMemory

WAGON = wf.presets.wagon("esx-loaded").replace(friction_static=0.0, friction_kinetic=0.0)
TRACK = wf.presets.track("ballasted-concrete")
RIGID = TrackMemory.single(np.zeros(2))  # the rail does not move
QO, MW, R = WAGON.static_load, WAGON.wheel_mass, WAGON.wheel_radius
E, HALF = 0.2e-3, 0.03  # the paper's flat: e and l [m]


def march(flat, speed: float, kH: float) -> dict:
    dt = 2 * math.pi * math.sqrt(MW / kH) / 200  # 200 steps a contact period: Verlet's phase error 1e-4
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the settings' and the memory's cut-off warnings: no track here
        system = compile_system(Scenario(WAGON, TRACK, Contact(law="linear", stiffness=kH), flat, speed),
                                SolverSettings(dt=dt, revolutions=0.55))  # fmt: skip
    return march_fast(system, RIGID)


def loses(flat, speed: float, kH: float, until: float = math.inf) -> bool:
    """Whether the contact is lost before the instant ``until`` [s]."""
    out = march(flat, speed, kH)
    return bool(np.any(out["Q"][0][out["t"] < until] <= 0.0))


def bisect(loses, lo: float, hi: float, steps: int = 12) -> float:
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if loses(mid) else (mid, hi)
    return 0.5 * (lo + hi)


def unloading(a: float, W: float, kH: float, duration: float, free_after: bool) -> float:
    """The largest Qo - Q [N] of the wheel driven by r = a (1 - cos W t) over ``duration`` [s], from rest.

    The wheel (Mw) sits on the contact spring kH over the still rail and under the suspension spring ks, whose
    other end, the carbody (Mc, 14 times the wheel), barely moves in the few ms of a flat:
    z'' + Om^2 z = w^2 r, w^2 = kH / Mw, Om^2 = (kH + ks) / Mw, solved exactly from z = z' = 0:
    z = w^2 a / Om^2 (1 - cos Om t) - w^2 a / (Om^2 - W^2) (cos W t - cos Om t), and Qo - Q = kH (r - z).
    """
    w2, O2 = kH / MW, (kH + WAGON.suspension_stiffness) / MW
    Om = math.sqrt(O2)

    def z_and_v(t):
        z = w2 * a / O2 * (1 - np.cos(Om * t)) - w2 * a / (O2 - W**2) * (np.cos(W * t) - np.cos(Om * t))
        v = w2 * a / O2 * Om * np.sin(Om * t) - w2 * a / (O2 - W**2) * (-W * np.sin(W * t) + Om * np.sin(Om * t))
        return z, v

    t = np.linspace(0.0, duration, 400_001)
    z, _ = z_and_v(t)
    worst = float(np.max(kH * (a * (1 - np.cos(W * t)) - z)))
    if free_after:  # r is back to 0: the free oscillation the flat leaves behind
        z1, v1 = z_and_v(duration)
        worst = max(worst, kH * math.hypot(z1, v1 / Om))
    return worst


RESOLUTION = 38.0 / 2**12  # the bisection's bracket after 12 halvings of [2, 40] m/s [m/s]


@pytest.mark.parametrize("kH", [1e10, 1e11])
def test_the_papers_flat_loses_contact_where_the_oscillator_does(kH):
    flat = Flat(depth=E, length=2 * HALF)
    ours = bisect(lambda V: loses(flat, V, kH), 2.0, 40.0)
    exact = bisect(lambda V: unloading(0.5 * E, math.pi * V / HALF, kH, 2 * HALF / V, True) >= QO, 2.0, 40.0, 30)
    assert ours == pytest.approx(exact, abs=RESOLUTION)
    limit = HALF / math.pi * math.sqrt(QO / (MW * E))  # kH -> infinity
    assert abs(exact - limit) < 0.03 * limit


@pytest.mark.parametrize("kH", [1e10, 1e11])
def test_a_new_flat_loses_contact_while_the_wheel_pivots_where_the_oscillator_does(kH):
    # loss before the face is level (after it the wheel strikes the far edge and may bounce: another matter)
    psi0 = math.asin(0.03 / R)
    # the face is level at half a revolution, pi R / V
    ours = bisect(lambda V: loses(NewFlat(length=0.06), V, kH, until=math.pi * R / V), 2.0, 40.0)
    exact = bisect(lambda V: unloading(R, V / R, kH, psi0 * R / V, False) >= QO, 2.0, 40.0, 30)
    assert ours == pytest.approx(exact, abs=RESOLUTION)
    # without the suspension spring's share (it lets go of ks r, 2.3 kN over the whole pivot) the loss would
    # come at the step's overshoot alone, sqrt(R Qo / 2 Mw): 0.7-1.1 % faster
    assert exact == pytest.approx(math.sqrt(R * QO / (2 * MW)), rel=0.02)

"""Time-step convergence of the coupled solver, with the observed order."""

from __future__ import annotations

import numpy as np
import pytest

import wheelflat
from wheelflat.params.parameters import Flat, SolverSettings


def _runs(wagon: str, speed_kmh: float, depth_mm: float, law: str, dts, solver: str = "reference"):
    return [
        wheelflat.simulate(
            solver=solver,
            wagon=wagon,
            speed=speed_kmh / 3.6,
            flat=Flat(depth=depth_mm * 1e-3),
            contact=law,
            settings=SolverSettings(dt=dt, revolutions=0.6, memory=0.05),
        )
        for dt in dts
    ]


def _errors(runs, ref, name="Q"):
    """Max error of a series on the coarse grids against the finest run [unit of the series]."""
    out = []
    for r in runs:
        stride = int(round(r.settings.dt / ref.settings.dt))
        fine = ref.series[name][::stride]
        n = min(fine.size, r.series[name].size)
        out.append(np.max(np.abs(r.series[name][:n] - fine[:n])))
    return np.array(out)


@pytest.mark.parametrize(
    "case, min_order",
    [
        # locked suspension, contact kept: smooth, velocity Verlet + hat convolution -> order 2 (measured 2.02, 2.02)
        (("esx-loaded", 40.0, 0.2, "linear"), 1.8),
        # stick-slip during the impact: event handling keeps it near 2 (measured 1.86, 2.02)
        (("esx-loaded", 120.0, 0.2, "linear"), 1.7),
        # Hertz contact with loss and return of contact (measured 2.18, 1.97)
        (("esx-loaded", 120.0, 0.6, "hertz"), 1.6),
    ],
)
def test_contact_force_history_converges_at_second_order(case, min_order):
    # the reference solver; the fast one is held to it at equal dt in tests/fast (its track kernel is
    # refitted for each dt, which leaves a floor of ~1e-4 Qo in a convergence study of its own)
    dts = [3.2e-5, 1.6e-5, 8e-6]  # the coarsest passes the time-step check for the Hertz stiffness too
    runs = _runs(*case, dts + [1e-6])
    err = _errors(runs[:-1], runs[-1])
    order = np.log2(err[:-1] / err[1:])
    assert np.all(order > min_order), f"errors {err} N, observed orders {order}"
    # at 8 us the force history is within 5e-4 of the peak force of the converged one
    assert err[-1] < 5e-4 * np.max(runs[-1].series["Q"])


def test_peak_force_converges():
    # Peak from the discrete maximum, refined by a parabola through its neighbours.
    runs = _runs("esx-loaded", 120.0, 0.2, "linear", [4e-5, 2e-5, 1e-5, 1.25e-6])

    def peak(r):
        q = r.series["Q"]
        i = int(np.argmax(q))
        a, b, c = q[i - 1 : i + 2]
        return b + 0.125 * (a - c) ** 2 / (2 * b - a - c)

    p = np.array([peak(r) for r in runs])
    err = np.abs(p[:-1] - p[-1])
    assert np.all(err[1:] < err[:-1] / 3)  # ~4x per halving: second order
    assert err[-1] < 1e-4 * p[-1]


def test_stick_slip_converges_with_time_step():
    # docs/paper.md, note 6: with mu_s < mu_c the answer must converge as dt shrinks. The same number of
    # transitions at every step, and the spring deflection left after the slip (about 2 micrometres)
    # converges to the finest run. Its error is first order (measured orders 1.4, 1.0): the stick and
    # reversal events are located within a step only to first order in the positions.
    runs = _runs("esx-loaded", 120.0, 0.2, "linear", [2e-5, 1e-5, 5e-6, 1.25e-6])
    assert {r.metrics["stick_to_slip_transitions"] for r in runs} == {1}
    u_end = np.array([r.series["elastic"][-1] for r in runs]) / runs[0].wagon.suspension_stiffness
    err = np.abs(u_end[:-1] - u_end[-1])
    assert np.all(err[1:] < 0.6 * err[:-1]), f"errors {err} m"
    assert err[1] < 2e-3 * abs(u_end[-1])  # dt = 1e-5 s: within 0.2 %

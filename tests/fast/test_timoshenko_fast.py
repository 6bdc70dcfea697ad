"""The Timoshenko rail in the coupled run (issue 31, item 1): the fast solver against the reference, the second
order in the time step, and the two-axle wagon on it."""

from __future__ import annotations

import numpy as np
import pytest

import wheelflat
from wheelflat import Flat, NewFlat, SolverSettings, presets

TIM = presets.track("ballasted-concrete-timoshenko")


@pytest.mark.parametrize(("speed_kmh", "flat"), [(120.0, Flat()), (80.0, NewFlat(length=0.06))])
def test_the_fast_solver_agrees_with_the_reference_on_the_timoshenko_rail(speed_kmh, flat):
    # the fast solver's fitted recursive memory against the reference's direct convolution with the same Green's
    # function: the peak within 1e-4 of it (the fit is checked to 1e-3 of the receptance; measured 4e-7 for the
    # paper's flat), the contact-force history within 1e-3 of the peak
    fast, ref = (wheelflat.simulate(track=TIM, speed_kmh=speed_kmh, flat=flat, revolutions=0.6, solver=s)
                 for s in ("fast", "reference"))  # fmt: skip
    qf, qr = fast.series["Q"], ref.series["Q"]
    assert fast.metrics["contact_force_max_N"] == pytest.approx(ref.metrics["contact_force_max_N"], rel=1e-4)
    assert np.max(np.abs(qf - qr)) < 1e-3 * np.max(qr)


def test_the_coupled_run_on_the_timoshenko_rail_converges_at_second_order():
    # the contact-force history of a hard impact (Hertz, 0.6 mm flat, 120 km/h: contact lost and regained) with
    # steps of 32, 16 and 8 us against a run at 1 us, reference solver, as tests/convergence/test_time_step.py does
    # for the Euler-Bernoulli rail (measured there 2.18 and 1.97): the Timoshenko rail's stiffer high frequencies
    # do not spoil the order. At least 1.6 each halving
    runs = [wheelflat.simulate(solver="reference", track=TIM, speed_kmh=120.0, flat=Flat(depth=0.6e-3),
                               settings=SolverSettings(dt=dt, revolutions=0.6, memory=0.05))
            for dt in (3.2e-5, 1.6e-5, 8e-6, 1e-6)]  # fmt: skip
    fine = runs[-1].series["Q"]
    errors = []
    for run in runs[:-1]:
        stride = round(run.settings.dt / 1e-6)
        q = run.series["Q"]
        n = min(q.size, fine[::stride].size)
        errors.append(np.max(np.abs(q[:n] - fine[::stride][:n])))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 1.6), (errors, orders)


def test_the_two_axle_wagon_runs_on_the_timoshenko_rail_and_its_wheels_see_each_other():
    # the cross Green's functions of the Timoshenko rail (the same wavenumber integral with exp(i k d)): the wagon
    # runs; its flatted wheel hits as the quarter wagon's on the same rail, within 1e-3 of the peak (measured
    # 1.8e-4: the carbody's pitch and the other wheel's rail move it that little), and the trailing wheel, 5.4 m
    # behind, stays within 3 % of its static load (measured 99.2-101.3 kN)
    two = wheelflat.simulate(wagon="esx-loaded-two-axle", track=TIM, speed_kmh=100, revolutions=0.6)
    one = wheelflat.simulate(track=TIM, speed_kmh=100, revolutions=0.6)
    assert two.wheel_metrics[0]["contact_force_max_N"] == pytest.approx(one.metrics["contact_force_max_N"], rel=1e-3)
    trailing = two.wheel_metrics[1]
    static = two.wagon.static_load
    assert 0.97 * static < trailing["contact_force_min_N"] < trailing["contact_force_max_N"] < 1.03 * static

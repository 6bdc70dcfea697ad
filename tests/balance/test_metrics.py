"""Metrics that mean what they say (issue 11, items 5-7): each one recounted from the time series it
summarises, and the two solvers' accumulators held to each other."""

from __future__ import annotations

import numpy as np
import pytest

import wheelflat
from wheelflat import Flat, presets
from wheelflat.inputs.passages import Passages
from wheelflat.model.metrics import METRICS, WINDOW_TOLERANCE


def _runs_of(mask: np.ndarray) -> list[int]:
    """Lengths of the runs of True in ``mask``."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1))


@pytest.mark.parametrize("solver", ["fast", "reference"])
def test_contact_loss_total_longest_and_count_from_the_series(solver):
    # loaded, 120 km/h, e = 0.6 mm, Hertz: the wheel leaves the rail at each impact and bounces
    res = wheelflat.simulate(flat=Flat(depth=0.6e-3), contact="hertz", revolutions=2.0, solver=solver)
    m, dt = res.metrics, res.settings.dt
    runs = _runs_of(res.series["Q"] == 0.0)
    assert len(runs) >= 2  # at least one loss per impact
    assert m["contact_loss_count"] == len(runs)
    assert m["contact_loss_longest_s"] == pytest.approx(max(runs) * dt, abs=1e-15)
    assert m["contact_loss_time_s"] == pytest.approx(sum(runs) * dt, abs=1e-15)  # the total over the window
    # the total grows with the window, the longest single loss does not (same impact, once a revolution)
    one = wheelflat.simulate(flat=Flat(depth=0.6e-3), contact="hertz", revolutions=1.0, solver=solver).metrics
    assert m["contact_loss_time_s"] > 1.8 * one["contact_loss_time_s"]
    assert m["contact_loss_longest_s"] == pytest.approx(one["contact_loss_longest_s"], abs=2 * dt)


def test_per_impact_maxima_from_the_series():
    res = wheelflat.simulate(wagon="esx-empty", speed_kmh=15, revolutions=4.0)
    m, s = res.metrics, res.series
    p = Passages.of(res.wagon.wheel_radius, res.flat.length, res.settings.revolutions)
    xi = res.speed * s["t"] / (2 * np.pi * res.wagon.wheel_radius)
    impact = np.floor(xi - p.xi_minus)
    assert m["flat_passages"] == p.complete == 4
    first, last = impact == 0, impact == p.complete - 1
    # the stuck/slip events inside a step can only raise the acceleration maxima above the sampled ones
    assert m["contact_force_max_first_impact_N"] == s["Q"][first].max()
    assert m["contact_force_max_last_impact_N"] == s["Q"][last].max()
    assert m["carbody_acceleration_max_first_impact_m_s2"] >= np.abs(s["ac"][first]).max()
    assert m["carbody_acceleration_max_last_impact_m_s2"] >= np.abs(s["ac"][last]).max()
    assert m["contact_force_max_N"] == max(s["Q"].max(), m["contact_force_max_first_impact_N"])
    a1, a2 = m["carbody_acceleration_max_first_impact_m_s2"], m["carbody_acceleration_max_last_impact_m_s2"]
    q1, q2 = m["contact_force_max_first_impact_N"], m["contact_force_max_last_impact_N"]
    differs = abs(a2 - a1) > WINDOW_TOLERANCE * max(a1, a2) or abs(q2 - q1) > WINDOW_TOLERANCE * max(q1, q2)
    assert m["window_dependent"] == differs


def test_the_empty_wagon_at_15_kmh_is_flagged_window_dependent():
    # the case: the carbody acceleration changes by about 15 % between 2 and 10 revolutions
    m = wheelflat.simulate(wagon="esx-empty", speed_kmh=15, revolutions=10.0, metrics_only=True).metrics
    a1, a2 = m["carbody_acceleration_max_first_impact_m_s2"], m["carbody_acceleration_max_last_impact_m_s2"]
    assert abs(a2 - a1) > WINDOW_TOLERANCE * max(a1, a2) and m["window_dependent"]
    # and so it is at the default window of two revolutions already (3.8 % between its two impacts)
    assert wheelflat.simulate(wagon="esx-empty", speed_kmh=15, metrics_only=True).metrics["window_dependent"]
    # the paper's reference case is not: its impacts repeat
    assert not wheelflat.simulate(revolutions=3.0, metrics_only=True).metrics["window_dependent"]


@pytest.mark.parametrize("case", [dict(), dict(wagon="esx-empty", speed_kmh=15, revolutions=3.0),
                                  dict(flat=Flat(depth=0.6e-3), contact="hertz")])  # fmt: skip
def test_both_solvers_accumulate_the_same_metrics(case):
    ref = wheelflat.simulate(solver="reference", **case).metrics
    fast = wheelflat.simulate(solver="fast", metrics_only=True, **case).metrics
    assert ref.keys() == fast.keys() == METRICS.keys()
    from_series = [key for key, m in METRICS.items() if m.accumulates == "series"]
    assert all(fast[key] is None for key in from_series)  # a metrics-only run keeps no series to make them of
    fast |= {key: wheelflat.simulate(solver="fast", **case).metrics[key] for key in from_series}
    for key, value in ref.items():
        if isinstance(value, bool | int) or value is None:
            assert fast[key] == value, key
        else:  # the fast solver's fitted track tail: within 1e-3 (tests/fast hold the forces to it)
            assert fast[key] == pytest.approx(value, rel=1e-3, abs=1e-9), key


def test_breakaway_peak_is_the_static_limit_at_every_time_step():
    # Closed form. With mu_s > mu_c the largest carbody acceleration is at the breakaway from static
    # equilibrium: there the spring is undeflected (u = 0), the friction demand Mc |dQ| / (Mc + Mw) equals
    # mu_s Mc g, and the acceleration of the locked pair is |dQ| / (Mc + Mw) = mu_s g exactly; after the
    # breakaway the kinetic friction gives about mu_c g < mu_s g. Detected at the end of a step, the peak was
    # missed by up to 17 % (2.4 % at the default step); placed inside the step it is exact.
    w = presets.wagon("esx-loaded").replace(friction_static=0.4, friction_kinetic=0.3)
    for dt in (4e-5, 2e-5, 1e-5):
        for solver in ("reference", "fast"):
            # the linear law: the closed form holds for either, and 40 us is coarser than the Hertz law allows
            m = wheelflat.simulate(wagon=w, settings=wheelflat.SolverSettings(dt=dt, revolutions=0.6, memory=0.05),
                                   solver=solver, contact="linear").metrics  # fmt: skip
            assert m["stick_to_slip_transitions"] == 1
            assert m["carbody_acceleration_max_m_s2"] == pytest.approx(0.4 * w.gravity, rel=1e-9), (dt, solver)


def test_breakaway_peak_converges_with_the_spring_deflected():
    # At the second impact the spring is left deflected by the first slip, so the breakaway acceleration has
    # no closed form; it converges at second order (linear contact: measured 1.7, 2.3, 2.6) and is within 1e-6 at 16 us.
    w = presets.wagon("esx-loaded").replace(friction_static=0.4, friction_kinetic=0.3)
    dts = [3.2e-5, 1.6e-5, 8e-6, 1e-6]
    a = np.array([
        wheelflat.simulate(wagon=w, settings=wheelflat.SolverSettings(dt=dt, revolutions=1.6, memory=0.05),
                           solver="reference", contact="linear").metrics["carbody_acceleration_max_last_impact_m_s2"]
        for dt in dts
    ])  # fmt: skip
    err = np.abs(a[:-1] - a[-1])
    assert np.all(np.log2(err[:-1] / err[1:]) > 1.5), err
    assert err[1] < 1e-6 * a[-1]

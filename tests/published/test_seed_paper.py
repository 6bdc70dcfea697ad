"""The seed paper's numbers and claims (Sect. 3, Figs. 5-8), as stated; see docs/paper.md for its misprints."""

from __future__ import annotations

import pytest

import wheelflat
from wheelflat.params.parameters import Flat


def _run(wagon: str, speed_kmh: float, depth_mm: float = 0.2, revolutions: float = 2.0, **kw):
    kw.setdefault("contact", "linear")  # the paper's linearised law (Eq. 8), not wheelflat's default, Hertz
    return wheelflat.simulate(
        wagon=wagon, speed=speed_kmh / 3.6, flat=Flat(depth=depth_mm * 1e-3), revolutions=revolutions, **kw
    )


def test_fig7a_peak_contact_force_169_kN():
    # Fig. 7(a): loaded, 120 km/h, 2l = 60 mm, e = 0.2 mm: "a continuous time function with a maximum
    # value of 169 kN". Ours: 167.3 kN (-1.0 %). Tolerance 2 %: the paper quotes 3 digits and gives
    # neither its time step nor its discretisation of the Green's function (an independent
    # implementation (docs/paper.md) also lands about 1 % off).
    m = _run("esx-loaded", 120.0).metrics
    assert m["contact_force_max_N"] == pytest.approx(169e3, rel=0.02)
    assert m["contact_loss_time_s"] == 0.0


def test_fig7b_contact_is_lost_at_04_mm():
    # Fig. 7(b): "the contact between the wheel and rail is lost - contact force is null". The peak
    # (paper 273 kN) is NOT reproduced (ours 244 kN linear, 270 kN Hertz); see summary.md of
    # `wheelflat reproduce` and docs/paper.md. Only the claim is tested here.
    m = _run("esx-loaded", 120.0, 0.4, revolutions=0.6).metrics
    assert m["contact_force_min_N"] == 0.0 and m["contact_loss_time_s"] > 0.0
    assert m["contact_force_max_N"] > _run("esx-loaded", 120.0, 0.2, revolutions=0.6).metrics["contact_force_max_N"]


def test_fig5_loaded_40_kmh_suspension_stays_locked():
    # Fig. 5(c): "the elastic force in the wagon suspension is zero and the dry friction force is lower
    # than the dynamic dry friction force; the vehicle suspension is locked."
    res = _run("esx-loaded", 40.0, revolutions=1.5)
    m, s, w = res.metrics, res.series, res.wagon
    assert not m["suspension_slipped"]
    assert abs(s["elastic"]).max() == 0.0
    assert abs(s["friction"]).max() < w.friction_kinetic * w.carbody_mass * w.gravity


def test_fig6_loaded_120_kmh_stick_slip():
    # Fig. 6: "the dry friction force reaches the static contact force ... the sliding sequence begins
    # ... the elastic force changes, after which it remains constant resulting another stick sequence."
    res = _run("esx-loaded", 120.0)
    m, s = res.metrics, res.series
    assert m["suspension_slipped"] and m["stick_to_slip_transitions"] >= 1
    assert s["stuck"][-1]  # back in stick
    assert s["elastic"][-1] != 0.0


@pytest.mark.parametrize("speed_kmh", [10.0, 40.0, 70.0, 100.0, 120.0])
def test_fig8_empty_wagon_slips_at_all_speeds(speed_kmh):
    # "In the empty wagon case, the suspension is unlocked within the speed range used in simulation"
    assert _run("esx-empty", speed_kmh, revolutions=0.6).metrics["suspension_slipped"]


def test_fig8_loaded_locked_at_low_speed_acceleration_follows_dynamic_force():
    # "When is loaded, at low speed, carbody acceleration increases with the speed following the
    # similar manner as the dynamic force because the suspension is locked": locked, the carbody's
    # acceleration is the dynamic force over the whole mass, |dQ| / (Mc + Mw), exactly.
    slow, fast = _run("esx-loaded", 30.0, revolutions=0.6), _run("esx-loaded", 50.0, revolutions=0.6)
    for r in (slow, fast):
        assert not r.metrics["suspension_slipped"]
        m = r.wagon.carbody_mass + r.wagon.wheel_mass
        assert r.metrics["carbody_acceleration_max_m_s2"] == pytest.approx(abs(r.series["dQ"]).max() / m, rel=1e-9)
    assert fast.metrics["carbody_acceleration_max_m_s2"] > slow.metrics["carbody_acceleration_max_m_s2"]


def test_fig8_dynamic_force_grows_with_speed_and_is_higher_loaded_at_120_kmh():
    # "Dynamic force constantly increases as the speed increases being higher when the wagon is loaded."
    # Ours grows with speed from 30 km/h on, but not below: at 10 km/h the 22 ms passage of the flat
    # excites the locked 10 t wagon bouncing on the track (~15 Hz), so the force is higher at 10 km/h
    # than at 20-30 km/h. Loaded > empty holds in ours only from 100 km/h (the empty wagon's printed
    # kH would widen the gap the other way). Both differences are reported by `wheelflat reproduce`.
    f = [_run("esx-loaded", v, revolutions=0.6).metrics["dynamic_force_max_N"] for v in (30.0, 60.0, 90.0, 120.0)]
    assert all(b > a for a, b in zip(f, f[1:], strict=False))
    empty = _run("esx-empty", 120.0, revolutions=0.6).metrics["dynamic_force_max_N"]
    assert f[-1] > empty


def test_conclusion_stick_slip_limits_carbody_acceleration_not_contact_force():
    # Conclusions: "Maximum carbody acceleration is limited by the stick-slip phenomenon, but it doesn't
    # influence upon the wheel/rail contact force." Slipping, the carbody feels at most about
    # mu_c (Mc g + k u) / Mc ~ mu_c g; locking the suspension (mu = 1) lets the impact through.
    base = _run("esx-loaded", 120.0, revolutions=0.6)
    w = base.wagon.replace(friction_static=1.0, friction_kinetic=1.0)
    locked = _run(w, 120.0, revolutions=0.6)
    assert not locked.metrics["suspension_slipped"]
    g_mu = base.wagon.friction_kinetic * base.wagon.gravity
    assert base.metrics["carbody_acceleration_max_m_s2"] == pytest.approx(g_mu, rel=0.01)
    assert locked.metrics["carbody_acceleration_max_m_s2"] > 1.5 * g_mu
    # contact force: within 0.5 % of each other (the friction force is a small part of the wheel's load)
    assert base.metrics["contact_force_max_N"] == pytest.approx(locked.metrics["contact_force_max_N"], rel=5e-3)

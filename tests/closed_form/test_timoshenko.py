"""The Timoshenko rail on the continuous foundation (issue 31, item 1): its free waves, its receptance, its
kernels, and the Euler-Bernoulli rail as its limit."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import wheelflat
from wheelflat import ParameterError, presets
from wheelflat.params.registry import allow_implausible
from wheelflat.track import continuous as T
from wheelflat.track.response import steady_response

EB = presets.track("ballasted-concrete")
TIM = presets.track("ballasted-concrete-timoshenko")
P = 100e3  # a wheel's load [N]


def test_the_uic60_area_with_steels_density_gives_the_papers_rail_mass():
    # EN 13674-1's 60E1 area of 76.70 cm^2 times steel's 7850 kg/m^3 is 60.21 kg/m: the paper's 60 kg/m to the
    # 0.35 % by which the profile's own table rounds (60.21 kg/m), which a misread area (76.7 vs 7.67) would miss
    assert TIM.rail_area * 7850.0 == pytest.approx(TIM.rail_mass, rel=5e-3)
    # and the rotary inertia is the rail's mass times its radius of gyration squared, sqrt(I / A) = 63.1 mm
    assert TIM.rotary_inertia == pytest.approx(TIM.rail_mass * 0.0631**2, rel=1e-3)


def test_the_free_timoshenko_rail_obeys_timoshenkos_frequency_equation():
    # Timoshenko (Phil. Mag. 41 (1921) 744), as Graff (Wave Motion in Elastic Solids, 1975, Sect. 3.4) writes it
    # for a wave exp(i(k x + w t)): m rI w^4 - (kGA rI k^2 + m EI k^2 + m kGA) w^2 + kGA EI k^4 = 0. Its two roots
    # at each wavenumber are the zeros of the rail's stiffness less its mass's inertia (track.rail_stiffness), to
    # rounding: 1e-9 of the terms' size
    m, EI, kga, rI = TIM.rail_mass, TIM.bending_stiffness, TIM.shear_stiffness, TIM.rotary_inertia
    for k in (0.5, 2.0, 10.0, 40.0, 150.0):
        b = kga * rI * k**2 + m * EI * k**2 + m * kga
        for w2 in np.roots([m * rI, -b, kga * EI * k**4]):
            w = np.sqrt(w2)
            residual = T.rail_stiffness(TIM, k, w) - m * w**2
            assert abs(residual) < 1e-9 * m * w2, (k, w)
    # the shear's cut-off: the upper branch starts at sqrt(kGA / rI) as k -> 0 (5.1 kHz for UIC 60)
    upper = max(np.roots([m * rI, -(m * kga + 1e-12), 0.0]).real)
    assert np.sqrt(upper) / (2 * np.pi) == pytest.approx(np.sqrt(kga / rI) / (2 * np.pi), rel=1e-9)


def test_the_modes_of_each_wavenumber_are_the_zeros_of_the_dynamic_stiffness():
    # the time domain's oscillators (rail displacement, section rotation, sleeper: track.dispersion_branches from
    # their mass and stiffness matrices) and the frequency domain's dynamic stiffness D(k, w) are two writings of
    # the same equations: on the undamped track each branch frequency is a zero of D, to 1e-8 of EI k^4 + kp
    undamped = TIM.replace(pad_damping=0.0, ballast_damping=0.0)
    k = np.array([0.3, 1.0, 3.0, 10.0, 30.0])
    for branch in T.dispersion_branches(undamped, k):
        d = T.dynamic_stiffness(undamped, k, branch)
        scale = undamped.bending_stiffness * k**4 + undamped.pad_stiffness
        assert np.all(np.abs(d) < 1e-8 * scale), (branch, d / scale)
    assert len(T.dispersion_branches(undamped, k)) == 3 and len(T.dispersion_branches(EB, k)) == 2


# the receptance by residues against the wavenumber integral by quadrature, 0-3 kHz at rest and at speed, for
# both rails: tests/closed_form/test_track.py (test_receptance_by_residues_equals_the_wavenumber_integral)


def test_euler_bernoulli_is_the_limit_as_shear_stiffness_grows_and_rotary_inertia_vanishes():
    # Scaling the area and the shear modulus by s makes kGA grow as s^2 and rI = m I / A fall as 1/s. The static
    # receptance's gap to the Euler-Bernoulli rail's is the shear's compliance, first order in 1/kGA: it falls 100
    # times per decade of s (measured 98, 99, 94 from s = 1 to 1000; within 7 %: at 6e-8 the gap nears the
    # residues' rounding). At 1.5 kHz the rotary inertia's, first order in rI, takes over once the shear's has
    # faded: 10 times per decade (measured 9.8 from s = 1000 to 10^4; within 5 %). The real rail's gaps, for scale:
    # 5.6 % statically, 52 % at 1.5 kHz
    omega = 2 * np.pi * np.array([0.0, 1500.0])
    gaps = []
    for s in (1.0, 10.0, 100.0, 1000.0, 1e4):
        with allow_implausible(), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # each scaled value is said to be implausible, as it is
            t = TIM.replace(rail_area=TIM.rail_area * s, rail_shear_modulus=TIM.rail_shear_modulus * s)
        gaps.append(np.abs(T.receptance(t, 20.0, omega) / T.receptance(EB, 20.0, omega) - 1))
    gap = np.array(gaps)
    assert gap[0, 0] == pytest.approx(0.056, abs=0.002) and gap[0, 1] > 0.4
    static = gap[:3, 0] / gap[1:4, 0]
    assert np.all(np.abs(static / 100 - 1) < 0.07), static
    assert gap[3, 1] / gap[4, 1] == pytest.approx(10.0, rel=0.05)


@pytest.mark.parametrize(
    "quantity, offset",
    [("displacement", 0.0), ("displacement", 0.3), ("moment", 0.0), ("moment", -1.0), ("shear", 0.3),
     ("shear", -1.0), ("sleeper_displacement", 0.0), ("pad_force", 0.0), ("pad_force", -1.0),
     ("ballast_force", 0.3)],
)  # fmt: skip
def test_every_kernel_is_its_receptance_in_time(quantity, offset):
    # Each quantity's time-domain kernel of the Timoshenko rail (3-DOF oscillators, track.green_function) against
    # the residues of the same quantity (no time stepping), at 120 km/h, dt = 10 us. The static sum within 1e-4 of
    # the quantity's largest (0 and 700 Hz) value at the load, over 0.2 s of memory: the sections' rotation has no
    # damping of its own (as the paper's rail has none in bending), so the kernels keep ringing at the shear's
    # cut-off, 5.1 kHz, and settle slowly (measured up to 8e-5, the moment at the load; after 0.1 s the shear at
    # 1 m was still 2e-4 off; the Euler-Bernoulli rail's settle to 1e-8). The wavenumbers beyond the quadrature's
    # end are included: the displacement's 1 / (pi kGA k_max), 4e-4 of the static one, the sleeper side's by
    # quadrature, and for the pad's force at the load the rate of its damping on them (without it, 1.5 % off at
    # 3 kHz). The pad's force jumps at the load at speed (the rail's slope does, and with it the pad's rate): at
    # d = 0 both methods give the mean of its sides. The transfer function, divided by the hat functions' sinc^2,
    # within 1e-3 of it up to 1.5 kHz and 3e-3 at 3 kHz (the pad's at the load: measured 4.6e-4 and 2.1e-3, its
    # rate term first order), where the Timoshenko rail differs from the Euler-Bernoulli one by half
    V, dt = 120 / 3.6, 1e-5
    G = T.green_function(TIM, V, dt, memory=0.2, offset=offset, quantity=quantity)
    at_load = 1e-3 if quantity == "shear" else 0.0
    scale = max(abs(T.moving_frame_response(TIM, V, 2 * np.pi * f, at_load, quantity)) for f in (0.0, 700.0))
    steady = T.moving_frame_response(TIM, V, 0.0, offset, quantity).real
    assert abs(G.static_compliance - steady) < 1e-4 * scale
    t = np.arange(G.weights.size) * dt
    for f in (50.0, 300.0, 700.0, 1500.0, 3000.0):
        om = 2 * np.pi * f
        ft = np.sum(G.weights * np.exp(-1j * om * t)) / np.sinc(om * dt / (2 * np.pi)) ** 2
        tolerance = 1e-3 if f <= 1500.0 else 3e-3
        assert abs(ft - T.moving_frame_response(TIM, V, om, offset, quantity)) < tolerance * scale, f


@pytest.mark.parametrize("speed_kmh", [0.0, 120.0])
def test_the_foundation_carries_the_whole_load(speed_kmh):
    # vertical equilibrium in the steady state, as for the Euler-Bernoulli rail (test_track_response.py): the pad
    # forces and the ballast forces each add up to the load, trapezoid over +-30 m at 2 mm, to 1e-6
    x = np.linspace(-30.0, 30.0, 30001)
    for quantity in ("pad_force", "ballast_force"):
        total = np.trapezoid(steady_response(TIM, speed_kmh / 3.6, x, quantity, P), x)
        assert total == pytest.approx(P, rel=1e-6), quantity


def test_the_shear_bends_the_rail_less_and_the_impact_is_softer():
    # What the Timoshenko rail changes, as a limit the tests above explain: its static compliance is 5.6 % above
    # the Euler-Bernoulli rail's (the shear's) and the moment under a static load 1.8 % below; the paper's flat
    # at 120 km/h hits 6.5 % less hard (161.2 against 172.3 kN, Hertz), the rail's shear softening the impact's
    # high frequencies. Held to the sign and a band around the measured values (a changed model moves them)
    deflection = [steady_response(t, 0.0, [0.0], "displacement", P)[0] for t in (TIM, EB)]
    ratio = deflection[0] / deflection[1]
    assert 1.05 < ratio < 1.065
    moment = steady_response(TIM, 0.0, [0.0], "moment", P)[0] / steady_response(EB, 0.0, [0.0], "moment", P)[0]
    assert 0.97 < moment < 0.995
    peaks = [wheelflat.simulate(track=t, speed_kmh=120, revolutions=0.6, metrics_only=True)
             .metrics["contact_force_max_N"] for t in (EB, TIM)]  # fmt: skip
    assert 0.9 < peaks[1] / peaks[0] < 0.97


def test_the_timoshenko_rail_is_refused_where_it_is_not_whole():
    with pytest.raises(ParameterError, match=r"track.rail_beam = 'timoshenko' needs track.rail_area"):
        EB.replace(rail_beam="timoshenko")
    with pytest.raises(ParameterError, match=r"track.rail_area is set but the rail is Euler-Bernoulli's"):
        EB.replace(rail_area=76.7e-4)
    with pytest.raises(ParameterError, match=r"track.rail_beam = 'beam' is not one of"):
        EB.replace(rail_beam="beam")
    with pytest.raises(ParameterError, match=r"track.rail_shear_coefficient = 1.5 .* outside the plausible range"):
        TIM.replace(rail_shear_coefficient=1.5)
    with pytest.raises(ParameterError, match=r"radius of gyration sqrt\(I / A\) = 200 mm"):
        TIM.replace(rail_area=2.5e-3, rail_inertia=1e-4, rail_section_modulus_head=None, rail_section_modulus_foot=None)
    with pytest.raises(ParameterError, match=r"rail's acceleration is not made for the Timoshenko rail yet"):
        T.moving_frame_response(TIM, 10.0, 0.0, 0.3, "acceleration")
    # the seed track's UIC 60 rail takes its section; another rail must give its own
    assert presets.with_rail_beam(EB, "timoshenko").shear_stiffness == TIM.shear_stiffness
    with pytest.raises(ParameterError, match=r"needs track.rail_area"):
        presets.with_rail_beam(EB.replace(rail_inertia=2337e-8), "timoshenko")
    assert presets.with_rail_beam(TIM, "euler-bernoulli").to_dict() | {"name": "", "source": ""} == EB.to_dict() | {
        "name": "",
        "source": "",
    }

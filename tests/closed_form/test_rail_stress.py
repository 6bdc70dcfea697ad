"""The rail's bending stress at its foot and head (issue 16, item 1).

Truths: the UIC 60 profile's height, which its second moment and section moduli must give together
(I / W_head + I / W_foot = height); Hetényi's beam on an elastic foundation for the largest sagging moment
under a load, P / (4 beta), and the largest hogging moment a distance pi / (2 beta) from it,
-P / (4 beta) exp(-pi / 2) (Hetényi, Beams on Elastic Foundation, 1946, Ch. II); Navier's sigma = M / W.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import wheelflat
from wheelflat import presets
from wheelflat.outputs.points import point_histories
from wheelflat.params.parameters import Flat, ParameterError
from wheelflat.track.response import rail_stress

TRACK = presets.track("ballasted-concrete")


def _beta(track) -> float:
    return (track.static_foundation_stiffness / (4 * track.bending_stiffness)) ** 0.25


def test_the_presets_section_moduli_fit_the_uic60_profiles_height():
    # UIC 60 (60E1) is 172 mm high (UIC Leaflet 861-3; EN 13674-1). The preset's I and moduli are tabulated to
    # four digits (each rounded by up to 1.6e-4 of itself), so the height they give is within 5e-4 of 172 mm;
    # a misread digit of any of them would be far outside.
    t = TRACK
    height = t.rail_inertia / t.rail_section_modulus_head + t.rail_inertia / t.rail_section_modulus_foot
    assert height == pytest.approx(0.172, rel=5e-4)
    # the neutral axis lies below mid-height (the foot is wider than the head), so the foot's modulus is larger
    assert t.rail_section_modulus_foot > t.rail_section_modulus_head


def test_the_stress_under_a_slow_wheel_is_hetenyis_moment_over_the_section_modulus():
    # No flat at 5 km/h: the moment under the wheel is Hetenyi's P / (4 beta) but for the dynamic
    # amplification of a moving load, of order (V / V_cr)^2 (measured 2.7e-6 at 5 km/h, 1.1e-5 at 10 and
    # 9.8e-5 at 30 km/h: it grows as V^2); tolerance 1e-5. The head's compression is the same moment over the
    # head's modulus.
    r = wheelflat.simulate(wagon="esx-loaded", speed_kmh=5, revolutions=1.0, flat=Flat(depth=0.0))
    P, beta = r.wagon.static_load, _beta(r.track)
    m = r.metrics
    assert m["rail_foot_stress_max_Pa"] == pytest.approx(P / (4 * beta) / TRACK.rail_section_modulus_foot, rel=1e-5)
    assert m["rail_head_compression_max_Pa"] == pytest.approx(
        m["rail_bending_moment_max_N_m"] / TRACK.rail_section_modulus_head, rel=1e-12
    )
    # the fixed point the wheel passes over sees the rail lift ahead of and behind the wheel: the foot is
    # squeezed most with the wheel pi / (2 beta) = 1.30 m away, by Hetenyi's exp(-pi/2) of the sagging stress.
    # The track's damping makes the hogging ahead and behind the load differ at first order in V (measured
    # 1.4e-3 at 5 km/h, 2.7e-3 at 10 km/h); tolerance 3e-3
    moment = point_histories(r, [0.0], ("moment",))["moment"][0]
    foot = rail_stress(r.track, moment, "foot")
    sagging = P / (4 * beta) / TRACK.rail_section_modulus_foot
    assert foot.min() == pytest.approx(-sagging * math.exp(-math.pi / 2), rel=3e-3)
    assert foot.max() == pytest.approx(sagging, rel=1e-4)


def test_the_stress_is_the_moment_over_the_modulus_with_tension_positive():
    # Navier: a sagging moment stretches the foot and squeezes the head
    M = np.array([20e3, -5e3])
    assert rail_stress(TRACK, M, "foot") == pytest.approx(M / 377.4e-6, rel=1e-12)
    assert rail_stress(TRACK, M, "head") == pytest.approx(-M / 335.5e-6, rel=1e-12)


@pytest.mark.parametrize(
    "changes, needle",
    [
        ({"rail_section_modulus_foot": None}, "rail_section_modulus_head is set but"),
        ({"rail_section_modulus_head": 30e-6}, "mm high"),
        ({"rail_section_modulus_foot": 5.0}, "rail_section_modulus_foot = 5 m^3 is outside the plausible range"),
    ],
)
def test_section_moduli_that_cannot_be_are_refused(changes, needle):
    with pytest.raises(ParameterError, match=re.escape(needle)):
        TRACK.replace(**changes)


def test_a_track_without_moduli_has_no_stresses_and_keeps_its_canonical_form():
    bare = TRACK.replace(rail_section_modulus_head=None, rail_section_modulus_foot=None)
    assert "rail_section_modulus_head" not in bare.to_dict()
    assert bare.dynamics_dict() == TRACK.dynamics_dict()  # the kernels do not depend on the moduli
    with pytest.raises(ParameterError, match="has no section moduli"):
        rail_stress(bare, 1.0, "foot")
    r = wheelflat.simulate(wagon="esx-loaded", track=bare, speed_kmh=120, revolutions=0.3)
    assert r.metrics["rail_foot_stress_max_Pa"] is None
    assert r.metrics["rail_bending_moment_max_N_m"] > 0

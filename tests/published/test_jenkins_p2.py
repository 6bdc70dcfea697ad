"""A dipped joint's P2 force against the formula of Jenkins et al. (1974) (issue 14, item 3).

Jenkins, Stephenson, Clayton, Morland & Lyon, "The effect of track and vehicle parameters on wheel/rail vertical
dynamic forces", Railway Engineering Journal 3 (1974) 2-16, give for a wheel of unsprung mass Mu meeting a
dipped joint of total angle 2 alpha at speed V on a track of equivalent stiffness Kt, mass Mt and damping Ct:

    P2 = P0 + 2 alpha V sqrt(Mu / (Mu + Mt)) [1 - Ct pi / (4 sqrt(Kt (Mu + Mt)))] sqrt(Kt Mu)

The formula's model is the unsprung mass alone on a lumped track (no suspension above it). Here the wagon's
suspension is made a soft spring without friction (10 kN/m), so that the wheel carries its static load alone
as the formula assumes, and the lumped track is our own: Kt, Mt, Ct fitted to our moving-load receptance below
80 Hz (Re 1/alpha = Kt - Mt w^2, Im 1/alpha = Ct w), not to the result. P2 is the peak of the contact force
low-passed at 3 f2 (f2 = sqrt(Kt / (Mu + Mt)) / 2 pi, 53 Hz here; zero-phase, 4th order): the P2 mode passes
to 0.02 %, the contact resonance of P1 (0.4 ms after the joint) does not.

Tolerance: 15 %. We have not found the accuracy Jenkins et al. state for the formula; the 15 % is what a
single-mode lumped model can be asked to match on a continuous track: the fitted Mt and Ct move by up to 15 % with
the fitting band (60-100 Hz), the formula's damping correction is first order in the track's damping ratio
(0.14 here), and the low-pass cut-off between 2 and 4 f2 moves the measured peak by -8 to +4 %. Measured
(Kt = 91 MN/m, Mt = 177 kg, Ct = 78 kN s/m): ours / Jenkins = 0.94 at 40 and 80 km/h, 0.97 at 120 km/h.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt

import wheelflat as wf
from wheelflat import Flat
from wheelflat.inputs.rail import DippedJoint
from wheelflat.track.continuous import lumped_track

LENGTH = 6.0  # the dip [m]: 3 m of down-slope before the joint, for the transient of its start to decay
X0 = 0.5 + LENGTH / 2  # the joint's track position [m]


def jenkins_p2_increase(angle: float, speed: float, mu: float, kt: float, mt: float, ct: float) -> float:
    """P2 - P0 of Jenkins et al. (1974) [N], angle 2 alpha [rad], speed V [m/s]."""
    return (
        angle
        * speed
        * math.sqrt(mu / (mu + mt))
        * (1 - ct * math.pi / (4 * math.sqrt(kt * (mu + mt))))
        * (math.sqrt(kt * mu))
    )


@pytest.mark.parametrize("speed_kmh", [40.0, 80.0, 120.0])
def test_jenkins_1974_p2_of_a_dipped_joint(speed_kmh):
    wagon = wf.presets.wagon("esx-loaded").replace(friction_static=0.0, friction_kinetic=0.0,
                                                   suspension_stiffness=1e4)  # fmt: skip
    track = wf.presets.track("ballasted-concrete")
    V = speed_kmh / 3.6
    kt, mt, ct = lumped_track(track, V)
    f2 = math.sqrt(kt / (wagon.wheel_mass + mt)) / (2 * math.pi)
    assert 40 < f2 < 70  # the P2 band of a freight wheelset on concrete-sleeper track
    ratios = []
    for angle in (0.005, 0.01, 0.02):
        rolled = X0 + math.pi * wagon.wheel_radius  # the joint, from the wheel's start [m]
        res = wf.simulate(wagon=wagon, track=track, flat=Flat(depth=0.0), speed_kmh=speed_kmh,
                          rail=[DippedJoint(angle=angle, length=LENGTH, position=X0)],
                          revolutions=(rolled + LENGTH / 2 + 0.5) / (2 * math.pi * wagon.wheel_radius))  # fmt: skip
        t, q = res.series["t"], res.series["Q"]
        smooth = sosfiltfilt(butter(4, 3 * f2, fs=1 / res.settings.dt, output="sos"), q)
        tj = rolled / V
        before = smooth[np.argmin(np.abs(t - (tj - 0.01)))]
        p2 = smooth[(t > tj) & (t < tj + 0.03)].max() - before
        assert q.min() > 0  # contact kept: the formula has no loss of contact
        jenkins = jenkins_p2_increase(angle, V, wagon.wheel_mass, kt, mt, ct)
        ratios.append(p2 / jenkins)
        # what a run reports (run --json rail_defects): the same P2 over the static load, and a P1 before it
        reported = res.joint_forces(res.rail[0])
        assert reported["f2_hz"] == pytest.approx(f2, rel=1e-12)
        assert (reported["p2_N"][0] - wagon.static_load) / jenkins == pytest.approx(1.0, abs=0.15)
        assert reported["p1_N"][0] is not None and reported["p1_N"][0] > wagon.static_load
    assert all(r == pytest.approx(1.0, abs=0.15) for r in ratios), ratios
    # the response is linear in the joint's angle while contact holds: P2 - P0 in proportion to 2 alpha V
    assert max(ratios) - min(ratios) < 0.01 * max(ratios)

"""
A dipped joint's P2 force against Jenkins et al. (1974)
=======================================================

The P2 force of a dipped joint (the wheelset and the track's mass bouncing on the track's stiffness, some
50 Hz) by the classic formula of Jenkins, Stephenson, Clayton, Morland & Lyon (*Railway Engineering Journal* 3
(1974) 2-16), with the lumped track (Kt, Mt, Ct) fitted to our receptance below 80 Hz, against the P2 each run
reports. The formula's model is the unsprung mass alone on the lumped track: with the wagon's suspension made a
soft spring without friction, as it assumes, our P2's rise over the static load is 92-94 % of the formula's
(the ratios are printed below; ``tests/published/test_jenkins_p2.py`` holds it to 15 % over three angles and
speeds). With the paper's friction suspension, locked at these loads, part of the carbody moves with the
wheelset: P2 stands 9-23 % above the formula's, its rise over the static load 1.2-2.5 times the formula's, the
most at low speed. A comparison with the formula must use the formula's set-up.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import wheelflat
from wheelflat import Flat, presets
from wheelflat.inputs.rail import DippedJoint
from wheelflat.track.continuous import lumped_track

ANGLE, LENGTH, AT = 0.01, 6.0, 3.5  # total angle [rad], length [m], track position [m]
loaded = presets.wagon("esx-loaded")
wagons = {"paper's friction suspension": loaded,
          "soft spring, no friction (the formula's)": loaded.replace(friction_static=0.0, friction_kinetic=0.0,
                                                                    suspension_stiffness=1e4)}  # fmt: skip
track = presets.track("ballasted-concrete")
speeds = np.array([40.0, 60.0, 80.0, 100.0, 120.0])
revolutions = (AT + math.pi * loaded.wheel_radius + LENGTH / 2 + 0.5) / (2 * math.pi * loaded.wheel_radius)


def jenkins_p2(V):
    """Jenkins et al.'s P2 [N] at speed V [m/s]: the static load plus their formula's increase."""
    kt, mt, ct = lumped_track(track, V)
    mu = loaded.wheel_mass
    return loaded.static_load + ANGLE * V * math.sqrt(mu / (mu + mt)) * (
        1 - ct * math.pi / (4 * math.sqrt(kt * (mu + mt)))) * math.sqrt(kt * mu)  # fmt: skip


fig, ax = plt.subplots(figsize=(6.5, 3.8), layout="constrained")
ax.plot(speeds, [jenkins_p2(v / 3.6) / 1e3 for v in speeds], "k--", label="Jenkins et al. (1974)")
for name, wagon in wagons.items():
    p2 = []
    for v in speeds:
        res = wheelflat.simulate(wagon=wagon, speed_kmh=v, flat=Flat(depth=0.0), revolutions=revolutions,
                                 rail=[DippedJoint(angle=ANGLE, length=LENGTH, position=AT)])  # fmt: skip
        p2.append(res.joint_forces(res.rail[0])["p2_N"][0] / 1e3)
    ax.plot(speeds, p2, "o-", label=f"wheelflat, {name}")
    p0 = loaded.static_load
    increase = (np.array(p2) * 1e3 - p0) / (np.array([jenkins_p2(v / 3.6) for v in speeds]) - p0)
    print(f"{name}: P2 - P0, ours / Jenkins':", np.round(increase, 3))
ax.set(xlabel="running speed [km/h]", ylabel="P2 force [kN]", title="dipped joint, 2 alpha = 10 mrad, loaded Esx")
ax.legend(fontsize=8)

plt.show()

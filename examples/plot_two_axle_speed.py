"""
The two-axle wagon: the carbody against speed
=============================================

The whole two-axle wagon (one side: the carbody part in bounce and pitch over two wheels 5.40 m apart) with a
0.4 mm deep paper's flat on the leading wheel, loaded and empty. At 20 km/h the loaded wagon's suspension stays
locked and the carbody feels less; from 40 km/h the leading suspension slips at each impact and the carbody's
largest acceleration levels off near mu_c g (3.3 m/s^2): the friction limits what the load feels, not the
contact force. The empty wagon's suspension slips at every speed. The trailing wheel, whose suspension stays
locked, feels the impact through the carbody's pitch and the rail: its peak rises a few per cent above its
static load on the loaded wagon, up to some 18 % on the empty one.
"""

import matplotlib.pyplot as plt
import numpy as np

import wheelflat
from wheelflat import Flat

speeds = np.arange(20.0, 121.0, 20.0)
fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6), layout="constrained")
for wagon in ("esx-loaded-two-axle", "esx-empty-two-axle"):
    acc, trailing = [], []
    for v in speeds:
        res = wheelflat.simulate(wagon=wagon, speed_kmh=v, flat=Flat(depth=0.4e-3, length=0.06), metrics_only=True)
        acc.append(res.metrics["carbody_acceleration_max_m_s2"])
        trailing.append(res.wheel_metrics[1]["contact_force_max_N"] / res.wagon.static_load)
    left.plot(speeds, acc, "o-", label=wagon)
    right.plot(speeds, trailing, "o-", label=wagon)
left.set(xlabel="running speed [km/h]", ylabel="peak carbody acceleration [m/s$^2$]")
right.set(xlabel="running speed [km/h]", ylabel="trailing wheel's peak / static load [-]")
left.legend(fontsize=8)
right.legend(fontsize=8)

plt.show()

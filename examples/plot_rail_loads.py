"""
Rail stress and rail-seat load against speed
============================================

What the track owner asks of a flat: the rail's bending stress at the foot and the load one sleeper takes from
the rail, under the flatted wheel, against speed, for a new 60 mm flat on the loaded wagon. Each run keeps its
series, from which its rail quantities are made (``metrics_only=False``). The static values (no flat) are
drawn for scale. The sleepers are smeared in this model: the rail-seat load is the continuous pad's force per
metre times the sleeper spacing.
"""

import matplotlib.pyplot as plt
import numpy as np

import wheelflat
from wheelflat import Flat, NewFlat

speeds = np.arange(20, 121, 20)
stress, seat = [], []
for v in speeds:
    m = wheelflat.simulate(speed_kmh=float(v), flat=NewFlat(length=0.06)).metrics
    stress.append(m["rail_foot_stress_max_Pa"] / 1e6)
    seat.append(m["rail_seat_load_max_N"] / 1e3)
static = wheelflat.simulate(speed_kmh=60, flat=Flat(depth=0.0)).metrics

fig, ax = plt.subplots(figsize=(6.5, 3.8), layout="constrained")
ax.plot(speeds, stress, "o-", color="C0", label="rail-foot stress, new 60 mm flat")
ax.axhline(static["rail_foot_stress_max_Pa"] / 1e6, color="C0", ls=":", label="rail-foot stress, no flat")
ax.set(xlabel="running speed [km/h]", ylabel="peak rail-foot stress [MPa]")
right = ax.twinx()
right.plot(speeds, seat, "s-", color="C1", label="rail-seat load, new 60 mm flat")
right.axhline(static["rail_seat_load_max_N"] / 1e3, color="C1", ls="-.", label="rail-seat load, no flat")
right.set_ylabel("peak rail-seat load [kN]")
lines = ax.get_legend_handles_labels()[0] + right.get_legend_handles_labels()[0]
ax.legend(lines, [h.get_label() for h in lines], fontsize=8, loc="upper left")

plt.show()

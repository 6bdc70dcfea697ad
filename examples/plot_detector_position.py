"""
Where the flat lands on a wayside detector
==========================================

A wheel-impact-load detector reads only what lands between its gauges: four instrumented cribs a sleeper spacing
apart span some 2 m of track, less than the 3.14 m circumference of the wheel, and each crib reads a wheel only
while it is between the crib's two gauges. Whether the detector sees the impact depends on where the flat meets
the rail. One run (a new 60 mm flat, 80 km/h) is read by detectors placed at every position
along the track: the reading swings between the contact force's peak, filtered, and little more than the static
load, in a pattern that repeats with the crib spacing. An alarm threshold on a detector's reading is a statement
about the fraction of passages it catches.
"""

import matplotlib.pyplot as plt
import numpy as np

import wheelflat
from wheelflat import NewFlat
from wheelflat.outputs import sensors

res = wheelflat.simulate(speed_kmh=80, flat=NewFlat(length=0.06), revolutions=2.5)
first_cribs = np.arange(-1.4, 0.61, 0.05)  # the first crib's track position [m]; the impact is at x = 0
fig, ax = plt.subplots(figsize=(9, 3.8), layout="constrained")
for cutoff, label in ((None, "no filter"), (1000.0, "1 kHz low-pass")):
    peaks = [sensors.wild(res, float(x), cribs=4, cutoff_hz=cutoff).peak[0] / 1e3 for x in first_cribs]
    ax.plot(first_cribs, peaks, "o-", ms=3, label=f"detector's peak reading, {label}")
ax.axhline(res.metrics["contact_force_max_N"] / 1e3, color="k", ls="--", lw=0.8, label="peak contact force")
ax.axhline(res.wagon.static_load / 1e3, color="0.5", ls=":", lw=0.8, label="static wheel load")
ax.set(xlabel="detector's first crib, track position [m] (flat's first impact at 0 m)",
       ylabel="force [kN]", title="new 60 mm flat, loaded Esx, 80 km/h")  # fmt: skip
ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))

plt.show()

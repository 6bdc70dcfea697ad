"""
What an axlebox accelerometer reads through its filter
======================================================

An axlebox accelerometer sees the wheel's acceleration through its own and its logger's low-pass response. The
same impact (the paper's flat, 0.4 mm deep, at 100 km/h) read through 4th-order Butterworth filters of 500 Hz to
5 kHz: the peak a threshold would be set on depends on the filter as much as on the flat, so a detection
threshold must name its filter.
"""

import matplotlib.pyplot as plt

import wheelflat
from wheelflat import Flat
from wheelflat.outputs import sensors

res = wheelflat.simulate(speed_kmh=100, flat=Flat(depth=0.4e-3, length=0.06))
t = res.series["t"]
peak = t[res.series["Q"].argmax()]
fig, ax = plt.subplots(figsize=(7, 3.8), layout="constrained")
for cutoff in (500.0, 1000.0, 2000.0, 5000.0):
    ts, a = sensors.axlebox_acceleration(res, cutoff_hz=cutoff)
    window = (ts > peak - 0.003) & (ts < peak + 0.006)
    ax.plot((ts[window] - peak) * 1e3, a[0, window], lw=1,
            label=f"{cutoff:g} Hz: peak {abs(a[0]).max():.0f} m/s$^2$")  # fmt: skip
ax.set(xlabel="time from the peak contact force [ms]", ylabel="axlebox acceleration [m/s$^2$], down positive")
ax.legend(fontsize=8)

plt.show()

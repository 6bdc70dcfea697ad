"""
The track seen from a moving wheel
==================================

The rail's receptance under a load riding at speed V (the moving-frame receptance, by residues), and the same
from the time-domain Green's function that the solvers use: its convolution weights' transfer function, divided
by the piecewise-linear force's ``sinc^2``. Two independent routes to the same curve; the tests hold them to
1e-10. The track's resonance near 80 Hz is the rail and sleepers bouncing on the ballast; above it the rail's
mass and bending take over. At freight speeds the speed changes the receptance little (the track's critical
speed is far above them). The model holds to about 700 Hz (the sleepers are smeared).
"""

import matplotlib.pyplot as plt
import numpy as np

from wheelflat import presets
from wheelflat.track.continuous import green_function, receptance

track = presets.track("ballasted-concrete")
f = np.logspace(0.7, np.log10(2000), 300)  # [Hz]
omega = 2 * np.pi * f
dt = 1e-5
fig, ax = plt.subplots(figsize=(7, 3.8), layout="constrained")
for kmh in (20, 120):
    V = kmh / 3.6
    alpha = receptance(track, V, omega)
    ax.loglog(f, np.abs(alpha) * 1e9, label=f"receptance by residues, {kmh} km/h")
    c = green_function(track, V, dt, memory=0.2).weights
    j = np.arange(c.size)
    H = np.exp(-1j * np.outer(omega, j) * dt) @ c / np.sinc(omega * dt / (2 * np.pi)) ** 2
    ax.loglog(f[::12], np.abs(H[::12]) * 1e9, "o", ms=3, mfc="none", label=f"Green's function weights, {kmh} km/h")
ax.axvline(700, color="0.5", lw=0.8, ls=":")
ax.text(680, ax.get_ylim()[1] * 0.7, "700 Hz: the model's limit", fontsize=8, color="0.4", ha="right")
ax.set(xlabel="frequency in the moving frame [Hz]", ylabel="|receptance| [mm/MN]")
ax.legend(fontsize=8)

plt.show()

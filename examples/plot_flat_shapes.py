"""
Flat shapes and the wheel-centre path
=====================================

A flat's depth is not what the contact feels: the wheel rolls over a rigid rail on whichever point of its tread
is lowest, so its centre follows the *support* of the profile. Over a new flat (a chord, sharp-edged) the wheel
pivots on the edges and the centre's path is smoother than the raw depth; over a rounded flat the two nearly
agree. ``trajectory`` (the centre's drop) is the default input of every shape but the paper's.
"""

import matplotlib.pyplot as plt
import numpy as np

from wheelflat import Flat, NewFlat, RoundedFlat, presets
from wheelflat.inputs.wheel_profile import flat_profile_of

R = presets.wagon("esx-loaded").wheel_radius  # the Esx wheel's radius, 0.5 m
flats = {
    "paper's 1 - cos, 60 x 0.2 mm": Flat(depth=0.2e-3, length=0.06),
    "new 60 mm chord (0.90 mm deep)": NewFlat(length=0.06),
    "rounded, worn to 100 mm": RoundedFlat.worn_from(0.06, 0.10, R),
}
theta = np.pi + np.linspace(-0.15, 0.15, 2001)  # wheel rotation around the flat's centre [rad]
s = (theta - np.pi) * R * 1e3  # rolled distance from the flat's centre [mm]
fig, axes = plt.subplots(1, 3, figsize=(10, 3.2), sharey=True, layout="constrained")
for ax, (name, flat) in zip(axes, flats.items(), strict=True):
    profile = flat_profile_of(flat, R)
    ax.plot(s, -profile.raw_path(theta) * 1e3, label="raw depth")
    ax.plot(s, -profile.centre_path(theta) * 1e3, label="wheel-centre drop")
    ax.set(title=name, xlabel="rolled distance [mm]")
    ax.legend(fontsize=8)
axes[0].set_ylabel("input to the contact [mm], down negative")

plt.show()

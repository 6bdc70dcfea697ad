"""
Second order in the time step
=============================

The contact-force history of a hard impact (the loaded wagon at 120 km/h, a 60 x 0.6 mm flat, Hertz contact: the
wheel leaves the rail and falls back) computed with time steps of 32, 16 and 8 us, each set against a run at
1 us. The error falls by about four each time the step is halved: the scheme is second order, as velocity
Verlet with the friction events placed inside the step and the rail's compliance taken implicitly should be.
The reference solver is used, whose track memory is the exact convolution at every step (the fast solver is held
to it at equal steps; its fitted memory leaves a floor near 1e-4 of the static load in a study of its own).
"""

import matplotlib.pyplot as plt
import numpy as np

import wheelflat
from wheelflat import Flat, SolverSettings

steps = [32e-6, 16e-6, 8e-6]
finest = 1e-6
runs = [wheelflat.simulate(solver="reference", speed_kmh=120, flat=Flat(depth=0.6e-3), contact="hertz",
                           settings=SolverSettings(dt=dt, revolutions=0.6, memory=0.05))
        for dt in steps + [finest]]  # fmt: skip
truth = runs[-1].series["Q"]
errors = []
for dt, run in zip(steps, runs[:-1], strict=True):
    stride = round(dt / finest)
    q = run.series["Q"]
    n = min(q.size, truth[::stride].size)
    errors.append(np.max(np.abs(q[:n] - truth[::stride][:n])))
errors = np.array(errors)
print("largest error of the force history [kN]:", np.round(errors / 1e3, 3))
print("observed order:", np.round(np.log2(errors[:-1] / errors[1:]), 2))

fig, ax = plt.subplots(figsize=(6, 3.8), layout="constrained")
ax.loglog(np.array(steps) * 1e6, errors / 1e3, "o-", label="largest error of the contact force history")
ax.loglog(np.array(steps) * 1e6, errors[0] / 1e3 * (np.array(steps) / steps[0]) ** 2, "k:", label="slope 2")
ax.set(xlabel="time step dt [us]", ylabel="error [kN]")
ax.legend(fontsize=8)

plt.show()

"""
The paper's Fig. 7: the contact force of three flats
====================================================

The seed paper's reference case, the loaded Esx wagon at 120 km/h with a 60 mm flat, at the three depths of its
Fig. 7. The paper computes with the linearised contact (``contact="linear"``, Eq. 8); wheelflat's default is the
Hertz law. The paper's printed peaks are marked: the shallow flat's 169 kN is reproduced to about 1 %, the deep
flats' are not (the linear spring under-predicts the fall back onto the rail; the Hertz law comes closer).
"""

import matplotlib.pyplot as plt

import wheelflat
from wheelflat import Flat

PAPER_PEAK_KN = {0.2: 169.0, 0.4: 273.0, 0.6: 470.0}  # seed paper, Fig. 7a-c

fig, axes = plt.subplots(1, 3, figsize=(10, 3.4), sharey=True, layout="constrained")
for ax, depth in zip(axes, PAPER_PEAK_KN, strict=True):
    for law, style in (("linear", "--"), ("hertz", "-")):
        res = wheelflat.simulate(speed_kmh=120, flat=Flat(depth=depth * 1e-3, length=0.06), contact=law)
        t, q = res.series["t"], res.series["Q"]
        peak = q.argmax()
        window = (t > t[peak] - 0.004) & (t < t[peak] + 0.008)
        ax.plot((t[window] - t[peak]) * 1e3, q[window] / 1e3, style, label=f"{law}: {q.max() / 1e3:.0f} kN")
    ax.axhline(PAPER_PEAK_KN[depth], color="k", lw=0.8, ls=":", label=f"paper: {PAPER_PEAK_KN[depth]:.0f} kN")
    ax.set(title=f"flat 60 mm x {depth} mm", xlabel="time from the peak [ms]")
    ax.legend(fontsize=8)
axes[0].set_ylabel("contact force [kN]")
fig.suptitle("loaded Esx wagon, 120 km/h, ballasted track")

plt.show()

"""Ballasted track with concrete sleepers, per rail.

Source: seed paper, Sect. 3: m = 60 kg/m, E = 210 GPa (printed "210 MPa", a misprint: docs/paper.md, note 1),
I = 3055 cm^4, kp = 119.266 MN/m^2, cp = 137.6 kN s/m^2, ms = 230.3 kg/m, kb = 100.917 MN/m^2,
cb = 91.47 kN s/m^2. The paper gives no sleeper spacing (its supports are smeared): a = 0.60 m, "the most
common distance between sleeper axes" in Europe (Sanudo, Miranda, Alonso & Markine, Sleepers spacing analysis in
railway track infrastructure, Infrastructures 7 (2022) 83, Sect. 1); the paper's ms is then a half sleeper of
138 kg. The spacing enters only the rail-seat load.

The rail's section moduli, for the stresses: the paper's I = 3055 cm^4 is the UIC 60 profile's (UIC Leaflet
861-3, as tabulated in Esveld, Modern Railway Track, 2nd ed., 2001, Sect. 6.2: I_x 3055 cm^4, W_x 335.5 cm^3 at
the head and 377.4 cm^3 at the foot). These were not checked against the leaflet itself here; what was checked
(tests/closed_form/test_rail_stress.py) is that they fit the profile's height of 172 mm (I / W_head + I / W_foot
= 172.0 mm), which a misread value would not. The stresses are the elastic bending stresses of the beam; the
contact stresses under the wheel and the rail's residual and thermal stresses are not in them.
"""

from __future__ import annotations

from ..parameters import Track

SOURCE = (
    "seed paper, Sect. 3: ballasted track with concrete sleepers (E read as 210 GPa, docs/paper.md, note 1); "
    "sleeper spacing 0.60 m, the most common in Europe (Sanudo et al., Infrastructures 7 (2022) 83; the paper "
    "gives none); rail section moduli of UIC 60 (W 335.5 cm^3 head, 377.4 cm^3 foot: UIC Leaflet 861-3, as "
    "tabulated by Esveld, Modern Railway Track, 2001)"
)


def ballasted_concrete() -> Track:
    """UIC60-class rail on pads, concrete sleepers and ballast (seed paper, Sect. 3)."""
    return Track(
        rail_modulus=210e9,
        rail_inertia=3055e-8,
        rail_mass=60.0,
        pad_stiffness=119.266e6,
        pad_damping=137.6e3,
        sleeper_mass=230.3,
        ballast_stiffness=100.917e6,
        ballast_damping=91.47e3,
        sleeper_spacing=0.60,
        rail_section_modulus_head=335.5e-6,
        rail_section_modulus_foot=377.4e-6,
        name="ballasted-concrete",
        source=SOURCE,
    )

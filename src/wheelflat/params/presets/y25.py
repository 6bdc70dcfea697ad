"""A bogie freight wagon on Y25 bogies, one side: carbody part in bounce and pitch on two bogie frames in bounce and
pitch over four half wheelsets, each under a coil spring with the Lenoir link's load-dependent dry friction
(:func:`wheelflat.model.vehicle.bogie_wagon`).

Source of the masses, inertias, spacings and spring rates: the default freight train of STEM (TU Delft / Deltares,
"STEM" documentation, Loads, table "Default train parameters", columns "Freight train (loaded)" and "(unloaded)";
github.com/StemVibrations/STEM, stem/load.py, read 2026-12-25), based on S. Rietmeijer, "STEM parameter overzicht",
Ricardo technical report (2025). It is a half model, as ours: per side half the carbody (40.5 t loaded, 6.5 t
empty) and its pitch inertia (365,000 / 115,000 kg m^2), half a bogie frame (900 kg, 850 kg m^2), a half wheelset
(700 kg), a primary spring per wheel (2.6 MN/m loaded, 0.5 MN/m empty: the Y25 nest's laden and tare stages), a
secondary stiffness per bogie (6 MN/m), bogies 14.0 m apart with axles 1.8 m apart (a Y25's axle spacing: carrimerci.it
"Y25"; Wikipedia "Drehgestell Bauart Y 25"), a carbody 17 m long: a 60 ft container flat of the Sgns family, loaded
to 22.55 t per axle. The Y25's primary damping is the Lenoir link's dry friction, whose force is proportional to the
load on the springs (carrimerci.it; S. Iwnicki, S. Stichel, A. Orlova, M. Hecht, "Dynamics of railway freight
vehicles", Vehicle System Dynamics 53 (2015): "a level of damping which is broadly proportional to the vehicle mass").

What the source does not give, and how each value is made instead (said in every result: it is in the preset's
source):

* the friction: STEM models the suspensions with viscous dampers, which this model has not (its suspension is the
  paper's friction element); the seed paper's coefficients as printed (mu_s = 0.30 below mu_c = 0.33,
  docs/paper.md note 6) with a friction load ratio of 1 (the friction's normal load the spring's, the paper's
  element) stand in for the Lenoir link's (its inclination and the share of the load it takes: no open source
  found gives them); ``--set wagon.lr=...`` sets a measured ratio;
* the secondary suspension is linear and without friction (the centre bowl a pivot: no stiffness in pitch; no
  side-bearer friction), as the issue asks; STEM's secondary damper is left out;
* the wheel's radius, 0.46 m: the 920 mm nominal freight wheel that Y25 bogies run on (STEM gives none);
* the spring's two stages are the two presets' rates, not one bilinear spring: an empty wagon that is loaded in a
  run is not modelled.

Gravity is 9.81 m/s^2 (not the paper's 10: these are not the paper's wagons).
"""

from __future__ import annotations

from ..parameters import Wagon

#: the bogie pivots' and a Y25's axle spacing [m] (STEM's freight train: bogies at +-7.0 m, wheels at +-0.9 m)
BOGIE_SPACING, AXLE_SPACING = 14.0, 1.8

SOURCE = (
    "STEM's default freight train, half model (TU Delft/Deltares STEM documentation, 'Default train parameters', "
    "after Rietmeijer, Ricardo 2025): carbody part, bogie frame, half wheelset, primary k (loaded 2.6 / empty 0.5 "
    "MN/m), secondary k 6 MN/m, bogies 14.0 m and axles 1.8 m apart (Y25); not in it, stood in: the Lenoir "
    "friction as the seed paper's mu_s = 0.30 below mu_c = 0.33 with a friction load ratio of 1 (STEM's dampers "
    "are viscous), a frictionless linear secondary, the wheel radius 0.46 m (920 mm), g = 9.81 m/s^2 "
    "(module wheelflat.params.presets.y25 says how)"
)


def _y25(carbody: float, carbody_inertia: float, primary: float, name: str) -> Wagon:
    return Wagon(
        carbody_mass=carbody,
        wheel_mass=700.0,
        wheel_radius=0.46,
        suspension_stiffness=primary,
        friction_static=0.30,
        friction_kinetic=0.33,
        gravity=9.81,
        name=name,
        source=SOURCE,
        wheelbase=AXLE_SPACING,
        carbody_pitch_inertia=carbody_inertia,
        bogie_spacing=BOGIE_SPACING,
        bogie_mass=900.0,
        bogie_pitch_inertia=850.0,
        secondary_stiffness=6e6,
    )


def y25_loaded() -> Wagon:
    """A 60 ft container flat on Y25 bogies loaded (22.55 t per axle), one side (STEM's loaded freight train)."""
    return _y25(40.5e3, 365e3, 2.6e6, "y25-loaded")


def y25_empty() -> Wagon:
    """The same wagon empty (5.55 t per axle), one side (STEM's unloaded freight train)."""
    return _y25(6.5e3, 115e3, 5.0e5, "y25-empty")

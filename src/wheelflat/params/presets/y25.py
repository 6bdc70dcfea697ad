"""A bogie freight wagon on Y25 bogies, one side: carbody part in bounce and pitch on two bogie frames in bounce
and pitch over four half wheelsets, each under a coil spring with the Lenoir link's load-dependent dry friction
(:func:`wheelflat.model.vehicle.bogie_wagon`).

The wagon is a 22.5 t axle-load container flat of the Sgns family, the Sgmmns 40' whose data sheet gives the
whole wagon: United Wagon Company, "Sgmmns 40' flat car for large-capacity containers", product page
(uniwagon.com, read 2026-12-25): tare 15.5 t, load capacity 74.5 t, length over buffers 13 600 mm, flat car base
(the bogie pivots' spacing) 8 000 mm, Y25 bogies, static axle load 220.5 kN (22.5 t). The Y25's axle spacing is
1.80 m, its L variants carry 22.5 t per axle and its primary suspension is coil springs whose Lenoir friction
damper's force is proportional to the load on the springs (carrimerci.it, "Y25"; Wikipedia, "Drehgestell Bauart
Y 25"; S. Iwnicki, S. Stichel, A. Orlova, M. Hecht, "Dynamics of railway freight vehicles", Vehicle System
Dynamics 53 (2015), Sect. on the Y25: "a level of damping which is broadly proportional to the vehicle mass").

What no open source found in this work gives, and how each value is made instead (say so in every result: it
is in the preset's source):

* the half wheelset, 650 kg: the seed paper's Mw (Sect. 3), a wheelset of 1.3 t as freight wheelsets of 920 mm
  wheels weigh; the wheel's radius 0.46 m, the 920 mm nominal freight wheel that Y25 bogies run on;
* the bogie frame, 2.0 t per bogie (with its springs, Lenoir links and brake rigging; the wheelsets and axle
  boxes apart), 1.0 t a side: an estimate; its pitch inertia Mb L^2 / 12 for a frame 2.6 m long;
* the carbody: the tare less two bogies of 2.0 t frame and two 1.3 t wheelsets, 6.3 t, a side 3.15 t; loaded
  with the 74.5 t capacity, 80.8 t, a side 40.4 t (every wheel then carries 90 / 8 t, the data sheet's 22.5 t
  axle load); its pitch inertia Mc (L^2 + H^2) / 12 over the 40 ft loading length (12.19 m) and a height of
  2.59 m (an ISO container's) loaded, 0.6 m (the frame) empty;
* the primary spring: the seed paper's 2.57 MN/m per wheel stands in for the Y25 spring nest's laden rate (no
  open source gives the nest's rates); the nest's two stages (inner springs that take load only above a
  deflection) are not modelled, the empty wagon has the same rate;
* the friction: the seed paper's coefficients as printed (mu_s = 0.30 below mu_c = 0.33, docs/paper.md note 6)
  and a friction load ratio of 1 (the friction's normal load the spring's: the paper's element) stand in for
  the Lenoir link's (its inclination and the share of the load it takes: no open source gives them);
  ``--set wagon.lr=...`` sets a measured ratio;
* the centre bowl, 5e8 N/m a side: stiff (a steel pivot on a wear liner), linear and without friction in the
  vertical plane (a pivot: no stiffness in pitch), as the issue asks; its value only has to keep the bowl's
  own frequency (about 110 Hz on a frame side) far from the wagon's.

Gravity is 9.81 m/s^2 (not the paper's 10: these are not the paper's wagons).
"""

from __future__ import annotations

from ..parameters import Wagon

#: the bogie pivots' spacing and a Y25's axle spacing [m] (the data sheet; carrimerci.it)
BOGIE_SPACING, AXLE_SPACING = 8.0, 1.80
#: the wagon's tare and load capacity, one wheelset's and one bogie frame's mass [kg] (data sheet; estimates)
TARE, CAPACITY, WHEELSET, FRAME = 15.5e3, 74.5e3, 1.3e3, 2.0e3
#: the frame's length [m] and the carbody's box: the 40 ft loading length, heights loaded and empty [m]
FRAME_LENGTH, BOX_LENGTH, HEIGHT_LOADED, HEIGHT_EMPTY = 2.6, 12.19, 2.59, 0.6

SOURCE = (
    "Sgmmns 40' container flat on Y25 bogies, one side (United Wagon Company data sheet: tare 15.5 t, capacity "
    "74.5 t, bogie pivots 8.0 m, 22.5 t axle load; Y25 axle spacing 1.80 m): masses and spacings sourced; not "
    "sourced, derived or stood in (module wheelflat.params.presets.y25 says how): the bogie frame 2.0 t and its "
    "inertia, the carbody's inertia, the half wheelset 650 kg and k = 2.57 MN/m (the seed paper's), one spring "
    "stage only, the friction mu_s = 0.30 below mu_c = 0.33 as the paper prints them with a friction load ratio "
    "of 1 for the Lenoir link's, a stiff frictionless centre bowl 5e8 N/m a side; g = 9.81 m/s^2"
)


def _y25(carbody: float, height: float, name: str) -> Wagon:
    mc = 0.5 * carbody  # one side of the carbody
    mb = 0.5 * FRAME  # one side of a bogie frame
    return Wagon(
        carbody_mass=mc,
        wheel_mass=0.5 * WHEELSET,
        wheel_radius=0.46,
        suspension_stiffness=2.57e6,
        friction_static=0.30,
        friction_kinetic=0.33,
        gravity=9.81,
        name=name,
        source=SOURCE,
        wheelbase=AXLE_SPACING,
        carbody_pitch_inertia=mc * (BOX_LENGTH**2 + height**2) / 12.0,
        bogie_spacing=BOGIE_SPACING,
        bogie_mass=mb,
        bogie_pitch_inertia=mb * FRAME_LENGTH**2 / 12.0,
        secondary_stiffness=5e8,
    )


def _carbody_tare() -> float:
    """The carbody's tare: the wagon's less two bogies, each a frame and two wheelsets [kg]."""
    return TARE - 2 * (FRAME + 2 * WHEELSET)


def y25_loaded() -> Wagon:
    """Sgmmns 40' on Y25 bogies loaded to its 74.5 t capacity (22.5 t per axle), one side."""
    return _y25(_carbody_tare() + CAPACITY, HEIGHT_LOADED, "y25-loaded")


def y25_empty() -> Wagon:
    """Sgmmns 40' on Y25 bogies empty (its 15.5 t tare), one side."""
    return _y25(_carbody_tare(), HEIGHT_EMPTY, "y25-empty")

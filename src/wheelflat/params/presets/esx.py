"""Two-axle freight wagon of type Esx: the paper's quarter wagon (1/4 carbody over 1/2 wheelset), and one side of
the whole wagon (1/2 carbody in bounce and pitch over two half wheelsets).

Source: seed paper, Sect. 3 ("Numerical application"): Mc = 2100 / 9350 kg (empty / loaded),
Mw = 650 kg, R = 0.5 m, k = 2570000 N/m, friction coefficient 0.33 / 0.30 (kinematic / static),
g = 10 m/s^2. The printed order of the friction coefficients (static below kinetic) is kept as printed
(docs/paper.md, note 6): stick then holds while the friction demand is at most max(mu_s, mu_c) N, which
makes the answer converge with the time step. That is a documented property of these presets, stated in
their source (and so in every result's provenance); a warning is given only for a pair a user sets.
"""

from __future__ import annotations

from ..parameters import Wagon

#: the UIC 571-1 standard two-axle open wagon, class Es, type 2: axle base 5.40 m, length over buffers
#: 10.00 m, loading length 8.76 m (UIC leaflet 571-1, as tabulated in "Open wagon: UIC standard goods
#: wagons", Wikipedia); the paper gives neither length for its Esx wagon
WHEELBASE = 5.40
#: the carbody as a uniform box: the loading length (the length over buffers less two 0.62 m buffers) and
#: a height of 2.0 m (a 1.5 m wall, 36 m^3 over 24 m^2, on a 0.5 m underframe); pitch inertia about its
#: centre M (L^2 + H^2) / 12 (derived: no source gives it)
BOX_LENGTH, BOX_HEIGHT = 8.76, 2.0

TWO_AXLE_SOURCE = (
    "seed paper, Sect. 3: Esx two-axle freight wagon, masses, spring and friction (carbody part = 2 x the "
    "quarter wagon's Mc, one side); wheelbase 5.40 m of the UIC 571-1 standard two-axle open wagon class Es "
    "type 2 (length over buffers 10.00 m, loading length 8.76 m); pitch inertia derived, not sourced: the "
    "carbody part as a uniform box 8.76 m long and 2.0 m high, Mc (L^2 + H^2) / 12 (a loaded wagon's bulk "
    "load fills that box; an empty one's mass lies more at its ends and sides: its inertia is a lower "
    "estimate); friction coefficients as printed, mu_s = 0.30 below mu_c = 0.33 (docs/paper.md, note 6)"
)

SOURCE = (
    "seed paper, Sect. 3: Esx two-axle freight wagon (1/4 carbody, 1/2 wheelset); friction coefficients as "
    "printed, mu_s = 0.30 below mu_c = 0.33: stick holds while the demand is at most max(mu_s, mu_c) N "
    "(docs/paper.md, note 6)"
)


def _esx(carbody_mass: float, name: str) -> Wagon:
    return Wagon(
        carbody_mass=carbody_mass,
        wheel_mass=650.0,
        wheel_radius=0.5,
        suspension_stiffness=2.57e6,
        friction_static=0.30,
        friction_kinetic=0.33,
        gravity=10.0,
        name=name,
        source=SOURCE,
    )


def esx_loaded() -> Wagon:
    """Loaded Esx wagon, Mc = 9350 kg (seed paper, Sect. 3)."""
    return _esx(9350.0, "esx-loaded")


def esx_empty() -> Wagon:
    """Empty Esx wagon, Mc = 2100 kg (seed paper, Sect. 3)."""
    return _esx(2100.0, "esx-empty")


def _esx_two_axle(quarter: Wagon, name: str) -> Wagon:
    mc = 2.0 * quarter.carbody_mass  # one side of the carbody: twice the quarter wagon's
    return quarter.replace(
        carbody_mass=mc,
        wheelbase=WHEELBASE,
        carbody_pitch_inertia=mc * (BOX_LENGTH**2 + BOX_HEIGHT**2) / 12.0,
        name=name,
        source=TWO_AXLE_SOURCE,
    )


def esx_loaded_two_axle() -> Wagon:
    """Loaded Esx wagon, one side: carbody part 18700 kg in bounce and pitch over two axles 5.40 m apart."""
    return _esx_two_axle(esx_loaded(), "esx-loaded-two-axle")


def esx_empty_two_axle() -> Wagon:
    """Empty Esx wagon, one side: carbody part 4200 kg in bounce and pitch over two axles 5.40 m apart."""
    return _esx_two_axle(esx_empty(), "esx-empty-two-axle")

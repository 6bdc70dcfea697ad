"""Two-axle freight wagon of type Esx, reduced to 1/4 carbody over 1/2 wheelset.

Source: seed paper, Sect. 3 ("Numerical application"): Mc = 2100 / 9350 kg (empty / loaded),
Mw = 650 kg, R = 0.5 m, k = 2570000 N/m, friction coefficient 0.33 / 0.30 (kinematic / static),
g = 10 m/s^2. The printed order of the friction coefficients (static below kinetic) is kept as printed
(docs/paper.md, note 6): stick then holds while the friction demand is at most max(mu_s, mu_c) N, which
makes the answer converge with the time step. That is a documented property of these presets, stated in
their source (and so in every result's provenance); a warning is given only for a pair a user sets.
"""

from __future__ import annotations

from ..params import Wagon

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

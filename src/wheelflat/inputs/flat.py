"""Wheel-flat excitation: the paper's 1 - cos flat (Eqs. 12-15)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params.parameters import Flat


def flat_profile(x0: ArrayLike, flat: Flat) -> NDArray[np.float64]:
    """Wheel/rail relative displacement along the flat, Eq. (12) [m].

    ``r(x0) = e/2 (1 - cos(pi x0 / l))`` for ``0 <= x0 <= 2 l``, zero elsewhere.

    Parameters
    ----------
    x0 : coordinate along the flat, measured on the wheel circumference [m]
    flat : depth e [m] and length 2l [m]
    """
    x0 = np.asarray(x0, dtype=float)
    half = 0.5 * flat.length
    inside = (x0 >= 0.0) & (x0 <= flat.length)
    return np.where(inside, 0.5 * flat.depth * (1.0 - np.cos(np.pi * x0 / half)), 0.0)  # Eq. (12)


def flat_excitation(t: ArrayLike, speed: float, wheel_radius: float, flat: Flat) -> NDArray[np.float64]:
    """Wheel/rail displacement r(t) of a flat met once per revolution, Eqs. (13)-(15) [m].

    The flat is centred at half a revolution: with ``xi = V t / (2 pi R)``, it is in contact while the
    fractional part ``{xi}`` lies between ``xi- = (1 - l/(pi R))/2`` and ``xi+ = (1 + l/(pi R))/2``.

    Parameters
    ----------
    t : time [s]
    speed : V [m/s]
    wheel_radius : R [m]
    flat : depth e [m] and length 2l [m]
    """
    t = np.asarray(t, dtype=float)
    R, half = wheel_radius, 0.5 * flat.length
    xi = speed * t / (2 * np.pi * R)  # Eq. (14)
    frac = xi - np.floor(xi)
    xi_minus = 0.5 * (1.0 - half / (np.pi * R))  # Eq. (14)
    xi_plus = 0.5 * (1.0 + half / (np.pi * R))  # Eq. (15)
    on = (frac >= xi_minus) & (frac <= xi_plus)  # f(t), Eq. (14)
    return np.where(on, 0.5 * flat.depth * (1.0 - np.cos(2 * np.pi**2 * R / half * (frac - xi_minus))), 0.0)  # Eq. (13)


def first_contact_time(speed: float, wheel_radius: float, flat: Flat) -> float:
    """Time at which the flat first reaches the rail: V t = pi R - l [s]."""
    return (np.pi * wheel_radius - 0.5 * flat.length) / speed


def passage_time(speed: float, flat: Flat) -> float:
    """Time the flat takes to roll over the rail, 2l / V [s]."""
    return flat.length / speed

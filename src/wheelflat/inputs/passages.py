"""Where a flat meets the rail: its passages in a window of wheel revolutions (Eqs. 13-15)."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Passages:
    """Where the flat meets the rail, in revolutions xi = V t / (2 pi R) (Eqs. 13-15).

    Attributes
    ----------
    xi_minus, xi_plus : start and end of the first passage [rev]
    complete : number of passages complete within the window [-]
    """

    xi_minus: float
    xi_plus: float
    complete: int

    @classmethod
    def of(cls, wheel_radius: float, flat_length: float, revolutions: float, centre: float = 0.5) -> Passages:
        """The passages of a flat spanning ``flat_length`` [m] of the circumference about the revolution
        ``centre`` [rev] (0.5: the paper's, met after half a revolution) in a window of ``revolutions``."""
        half = 0.5 * flat_length
        xi_minus = centre - 0.5 * half / (math.pi * wheel_radius)  # Eq. (14)
        xi_plus = centre + 0.5 * half / (math.pi * wheel_radius)  # Eq. (15)
        complete = int(math.floor(revolutions - xi_plus + 1e-12)) + 1 if revolutions >= xi_plus - 1e-12 else 0
        return cls(xi_minus, xi_plus, complete)

    def impact(self, xi: float) -> int:
        """Index of the impact that the instant ``xi`` [rev] belongs to, floor(xi - xi-); -1 before the first
        passage. Written as the solvers test the flat's phase (Eq. 14), so that both agree at the boundary."""
        whole = math.floor(xi)
        return int(whole) if xi - whole >= self.xi_minus else int(whole) - 1

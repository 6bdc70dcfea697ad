"""wheelflat: vertical interaction of a freight wagon with a wheel flat and a ballasted track.

The model of the seed paper ("Dynamic behaviour of a freight wagon with wheel flat when running on the
track"): a 2-DOF quarter wagon with a stick-slip dry-friction suspension, Hertz contact with loss of
contact, the paper's 1 - cos wheel flat, and an infinite Euler-Bernoulli rail on pad / sleeper /
ballast through its time-domain Green's function in the frame moving with the wheel. SI units inside.
"""

from __future__ import annotations

__version__ = "0.1.0"

from .api import simulate  # noqa: E402
from .params import Contact, Flat, ParameterError, SolverSettings, Track, Wagon  # noqa: E402
from .results import Result  # noqa: E402

__all__ = [
    "Contact",
    "Flat",
    "ParameterError",
    "Result",
    "SolverSettings",
    "Track",
    "Wagon",
    "__version__",
    "simulate",
]

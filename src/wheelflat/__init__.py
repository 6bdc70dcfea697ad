"""wheelflat: vertical interaction of a freight wagon with a wheel flat and a ballasted track.

The model of the seed paper ("Dynamic behaviour of a freight wagon with wheel flat when running on the
track"): a 2-DOF quarter wagon with a stick-slip dry-friction suspension, Hertz contact with loss of
contact, the paper's 1 - cos wheel flat, and an infinite Euler-Bernoulli rail on pad / sleeper /
ballast through its time-domain Green's function in the frame moving with the wheel. SI units inside.

The names below load on first use (PEP 562), so that the command line starts, and answers Ctrl-C,
before numba and scipy are imported.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ._util.version import __version__

_EXPORTS = {
    "Contact": "params.parameters",
    "Flat": "params.parameters",
    "NewFlat": "params.parameters",
    "ParameterError": "params.parameters",
    "ProfileFlat": "params.parameters",
    "RoundedFlat": "params.parameters",
    "SolverSettings": "params.parameters",
    "Track": "params.parameters",
    "Wagon": "params.parameters",
    "Result": "outputs.result",
    "Scenario": "model.scenario",
    "simulate": "api",
    "simulate_scenario": "api",
}
#: submodules that the documentation uses as ``wheelflat.NAME.function(...)``
_SUBMODULES = {"presets": "params.presets", "metrics": "model.metrics", "registry": "params.registry"}

if TYPE_CHECKING:
    from .api import simulate, simulate_scenario
    from .model import metrics
    from .model.scenario import Scenario
    from .outputs.result import Result
    from .params import presets, registry
    from .params.parameters import (
        Contact,
        Flat,
        NewFlat,
        ParameterError,
        ProfileFlat,
        RoundedFlat,
        SolverSettings,
        Track,
        Wagon,
    )

__all__ = [
    "Contact",
    "Flat",
    "NewFlat",
    "ParameterError",
    "ProfileFlat",
    "Result",
    "RoundedFlat",
    "Scenario",
    "SolverSettings",
    "Track",
    "Wagon",
    "__version__",
    "metrics",
    "presets",
    "registry",
    "simulate",
    "simulate_scenario",
]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    if name in _SUBMODULES:
        return importlib.import_module(f".{_SUBMODULES[name]}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))

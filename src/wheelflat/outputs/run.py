"""What the readers of a run read of it: the case, the solver's settings and the time series.

The readers (:mod:`wheelflat.outputs.under_wheels`, :mod:`wheelflat.outputs.points`,
:mod:`wheelflat.outputs.sensors`, :mod:`wheelflat.outputs.instruments`) and the plots take any object that has
these; :class:`wheelflat.outputs.result.Result` is one. They name this protocol rather than the result class so
that the result, which calls them for its metrics, files and plots, is the only one of the two that knows the
other: the imports run one way.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from ..model.scenario import Scenario
    from ..params.parameters import AnyFlat, Contact, SolverSettings, Track, Wagon


class Run(Protocol):
    """A simulated run as its readers see it (SI units)."""

    @property
    def wagon(self) -> Wagon: ...

    @property
    def track(self) -> Track: ...

    @property
    def contact(self) -> Contact: ...

    @property
    def flat(self) -> AnyFlat: ...

    @property
    def flat_wheel(self) -> int: ...

    @property
    def speed(self) -> float:
        """V [m/s]"""
        ...

    @property
    def settings(self) -> SolverSettings: ...

    @property
    def series(self) -> dict[str, np.ndarray]:
        """The time series on ``series["t"]`` [s] (:data:`wheelflat.outputs.result.VARIABLES`); empty for a
        metrics-only run."""
        ...

    @property
    def scenario(self) -> Scenario: ...

    @property
    def metrics(self) -> dict[str, Any]: ...

"""Parameter sets, each a small module whose functions return a fresh object with its citation."""

from __future__ import annotations

import functools
from collections.abc import Callable

from ..parameters import ParameterError, Track, Wagon
from .ballasted import ballasted_concrete, ballasted_concrete_sleepers, ballasted_concrete_timoshenko, with_rail_beam
from .esx import esx_empty, esx_empty_two_axle, esx_loaded, esx_loaded_two_axle
from .y25 import y25_empty, y25_loaded

WAGONS: dict[str, Callable[[], Wagon]] = {
    "esx-loaded": esx_loaded,
    "esx-empty": esx_empty,
    "esx-loaded-two-axle": esx_loaded_two_axle,
    "esx-empty-two-axle": esx_empty_two_axle,
    "y25-loaded": y25_loaded,
    "y25-empty": y25_empty,
}
TRACKS: dict[str, Callable[[], Track]] = {
    "ballasted-concrete": ballasted_concrete,
    "ballasted-concrete-timoshenko": ballasted_concrete_timoshenko,
    "ballasted-concrete-sleepers": ballasted_concrete_sleepers,
}


def documented_friction(wagon: Wagon) -> bool:
    """Whether the wagon's friction coefficients are those of a shipped preset, whose source documents them
    (the paper's printed mu_s < mu_c, docs/paper.md note 6)."""
    return (wagon.friction_static, wagon.friction_kinetic) in _preset_friction()


@functools.cache
def _preset_friction() -> frozenset[tuple[float, float]]:
    """The (mu_s, mu_c) pairs of the shipped presets: constants of this package, read once (building the
    presets to compare with cost every scenario two validated wagons)."""
    return frozenset((w.friction_static, w.friction_kinetic) for w in (f() for f in WAGONS.values()))


def wagon(name: str) -> Wagon:
    """The wagon preset called ``name`` (see :data:`WAGONS`)."""
    try:
        return WAGONS[name]()
    except KeyError:
        raise ParameterError(f"unknown wagon preset {name!r}; known: {', '.join(WAGONS)}") from None


def track(name: str) -> Track:
    """The track preset called ``name`` (see :data:`TRACKS`)."""
    try:
        return TRACKS[name]()
    except KeyError:
        raise ParameterError(f"unknown track preset {name!r}; known: {', '.join(TRACKS)}") from None


__all__ = [
    "TRACKS", "WAGONS", "ballasted_concrete", "ballasted_concrete_timoshenko", "documented_friction", "esx_empty",
    "esx_empty_two_axle", "esx_loaded", "esx_loaded_two_axle", "track", "wagon", "with_rail_beam", "y25_empty",
    "y25_loaded",
]  # fmt: skip

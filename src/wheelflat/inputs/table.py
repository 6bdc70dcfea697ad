"""The wheel/rail displacement inputs r of a case: one registry of input kinds, and the table of terms a march reads.

A case's inputs are a table of terms that add, one row each (:class:`Inputs`): the wheel it acts on, its kind
(an :class:`InputKind` of :data:`INPUT_KINDS`, by code) and its numbers in that kind's columns. The reference
solver samples every term through its kind's ``sample`` (plain numpy, the truth); each compiled loop evaluates
the kinds it knows inline and refuses the others before it starts (:func:`check_kinds`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from ..params.parameters import Flat
from .flat import flat_excitation
from .passages import Passages

#: input kind codes of :attr:`Inputs.kind`
COSINE_FLAT, PATH, RAIL_PATH = 0, 1, 2
#: columns of :attr:`Inputs.params` for a cosine flat
P_SPEED, P_RADIUS, P_DEPTH, P_HALF, P_XI_MINUS, P_XI_PLUS = range(6)
#: columns for a sampled path (after P_SPEED, P_RADIUS): its first sample's revolution [rev], the spacing
#: [rev], the number of samples and where they start in :attr:`Inputs.paths`; for a rail path the same columns
#: hold its first sample's track position [m] and the spacing [m]
P_START, P_STEP, P_COUNT, P_OFFSET = range(2, 6)


def _sample_cosine_flat(p: np.ndarray, t: np.ndarray, paths: np.ndarray) -> np.ndarray:
    flat = Flat(depth=float(p[P_DEPTH]), length=2 * float(p[P_HALF]))
    return flat_excitation(t, float(p[P_SPEED]), float(p[P_RADIUS]), flat)  # Eqs. (13)-(15)


def _along(p: np.ndarray, u: np.ndarray, paths: np.ndarray) -> np.ndarray:
    """The samples of a path term at the fractional sample indices u, linear between them, zero outside."""
    n, off = int(p[P_COUNT]), int(p[P_OFFSET])
    inside = (u >= 0.0) & (u <= n - 1)
    j = np.minimum(np.floor(np.where(inside, u, 0.0)).astype(np.int64), n - 2)
    w = np.where(inside, u, 0.0) - j
    samples = paths[off : off + n]
    return np.where(inside, (1.0 - w) * samples[j] + w * samples[j + 1], 0.0)


def _sample_path(p: np.ndarray, t: np.ndarray, paths: np.ndarray) -> np.ndarray:
    """A path sampled once a revolution, linear between samples, zero outside them; met every revolution at
    the same fractional revolution ``{xi}``, xi = V t / (2 pi R) (Eq. 14)."""
    xi = p[P_SPEED] * t / (2.0 * math.pi * p[P_RADIUS])
    return _along(p, (xi - np.floor(xi) - p[P_START]) / p[P_STEP], paths)


def _sample_rail_path(p: np.ndarray, t: np.ndarray, paths: np.ndarray) -> np.ndarray:
    """A path sampled along the track, linear between samples, zero outside them; met once, where the wheel
    is at x = V t (its position at t = 0 is x = 0)."""
    return _along(p, (p[P_SPEED] * t - p[P_START]) / p[P_STEP], paths)


@dataclass(frozen=True)
class InputKind:
    """One kind of input term.

    Attributes
    ----------
    name : its name
    code : its code in :attr:`Inputs.kind`
    columns : its numbers in :attr:`Inputs.params`, each with its unit
    meaning : what it is, with its source
    sample : ``sample(row, t, paths)`` -> r at the times t [s], for this term's row of numbers and the table's
        sampled paths [m]
    """

    name: str
    code: int
    columns: tuple[str, ...]
    meaning: str
    sample: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


#: every input kind by name
INPUT_KINDS: dict[str, InputKind] = {
    "cosine_flat": InputKind(
        "cosine_flat",
        COSINE_FLAT,
        ("V [m/s]", "R [m]", "e [m]", "l [m]", "xi- [rev]", "xi+ [rev]"),
        "the seed paper's 1 - cos flat of depth e and length 2l, met once a revolution, Eqs. (12)-(15)",
        _sample_cosine_flat,
    ),
    "path": InputKind(
        "path",
        PATH,
        ("V [m/s]", "R [m]", "first sample [rev]", "spacing [rev]", "samples [-]", "offset [-]"),
        "a path sampled over the part of a revolution where it is not zero, met once a revolution: a flat of "
        "any shape, raw or as the wheel centre's trajectory (wheelflat.inputs.wheel_profile)",
        _sample_path,
    ),
    "rail_path": InputKind(
        "rail_path",
        RAIL_PATH,
        ("V [m/s]", "R [m]", "first sample [m]", "spacing [m]", "samples [-]", "offset [-]"),
        "a path sampled along the track where it is not zero, met once: a rail defect or roughness "
        "(wheelflat.inputs.rail)",
        _sample_rail_path,
    ),
}
_BY_CODE = {k.code: k for k in INPUT_KINDS.values()}


@dataclass(frozen=True, eq=False)
class Inputs:
    """The wheel/rail displacement inputs r of each wheel, as a table of terms that add.

    Attributes
    ----------
    wheel : the wheel each term acts on
    kind : each term's :attr:`InputKind.code`
    params : its numbers, one row per term, in its kind's :attr:`InputKind.columns`
    impact_term : the term whose passages define the impacts of the metrics (-1: none)
    paths : the samples of the :data:`PATH` terms, one after another [m]
    """

    wheel: np.ndarray
    kind: np.ndarray
    params: np.ndarray
    impact_term: int
    paths: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def samples(self, t: np.ndarray, n_wheels: int) -> np.ndarray:
        """r of each wheel at the times t [s] -> array (wheels, times) [m] (the reference solver's)."""
        check_kinds(self, set(_BY_CODE), "the reference solver")
        r = np.zeros((n_wheels, t.size))
        for w, code, p in zip(self.wheel, self.kind, self.params, strict=True):
            r[w] += _BY_CODE[int(code)].sample(p, t, self.paths)
        return r


def check_kinds(inputs: Inputs, known: set[int], solver: str) -> None:
    """Refuse a table with a kind that ``solver`` does not evaluate (it would add nothing, silently)."""
    unknown = sorted({int(k) for k in inputs.kind} - known)
    if unknown:
        names = {k.code: k.name for k in INPUT_KINDS.values()}
        raise ParameterError(
            f"input kind(s) {[names.get(k, k) for k in unknown]} are not evaluated by {solver}; it knows "
            f"{sorted(names[k] for k in known if k in names)}"
        )


def cosine_flat(speed: float, wheel_radius: float, flat: Flat, wheel: int = 0) -> tuple[int, int, list[float]]:
    """The paper's flat as one input term (wheel, code, row), centred at half a revolution (Eqs. 14-15)."""
    passage = Passages.of(wheel_radius, flat.length, 1.0)  # xi- and xi+, as the metrics have them
    return wheel, COSINE_FLAT, [speed, wheel_radius, flat.depth, 0.5 * flat.length, passage.xi_minus, passage.xi_plus]


def sampled_path(speed: float, wheel_radius: float, start: float, step: float, samples: np.ndarray, offset: int,
                 wheel: int = 0) -> tuple[int, int, list[float]]:  # fmt: skip
    """A sampled path as one input term (wheel, code, row): ``samples`` [m] from revolution ``start`` every
    ``step`` [rev], stored at ``offset`` of the table's paths."""
    return wheel, PATH, [speed, wheel_radius, start, step, float(len(samples)), float(offset)]


def rail_path(speed: float, wheel_radius: float, start: float, step: float, samples: np.ndarray, offset: int,
              wheel: int = 0) -> tuple[int, int, list[float]]:  # fmt: skip
    """A path along the track as one input term (wheel, code, row): ``samples`` [m] from track position
    ``start`` [m] every ``step`` [m], stored at ``offset`` of the table's paths (the wheel's radius is kept in
    its column, as every term has it, though the path does not turn with the wheel)."""
    return wheel, RAIL_PATH, [speed, wheel_radius, start, step, float(len(samples)), float(offset)]


def input_table(terms: list[tuple[int, int, list[float]]], impact_term: int,
                paths: list[np.ndarray] | None = None) -> Inputs:  # fmt: skip
    """:class:`Inputs` from (wheel, code, row) terms and the samples of their paths, in order; rows are
    padded with zeros to the widest kind."""
    width = max(len(row) for _, _, row in terms)
    params = np.zeros((len(terms), width))
    for j, (_, _, row) in enumerate(terms):
        params[j, : len(row)] = row
    flat_paths = np.concatenate(paths) if paths else np.zeros(0)
    return Inputs(np.array([w for w, _, _ in terms]), np.array([c for _, c, _ in terms]), params, impact_term,
                  np.ascontiguousarray(flat_paths, dtype=float))  # fmt: skip

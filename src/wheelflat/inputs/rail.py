"""Rail defects, the second source of input (issue 14, item 3): an isolated dip of the rail's running surface at
a position along the track, met once by each wheel.

Track positions are in metres along the track, positive in the direction of travel, with x = 0 where the centre
of the wheel's flat first meets the rail (the wheel's rolled distance at that instant is its flat's angle times
R: pi R for the paper's flat). A rail defect's input r(x) >= 0 [m] is the depth of the running surface below
the straight rail, fed raw into the contact: the wheel bridges the bottom of a sharp dip over about R times its
angle (5 mm for a 20 mrad joint on R = 0.5 m), which is not modelled. Wheel and rail inputs add.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..params.parameters import ParameterError, Params, samples_sha256
from ..params.registry import of_group


class _RailDefect(Params):
    """What rail defects share: their registry group and name, and the canonical form that says which."""

    _group: ClassVar[str] = "rail"
    kind: ClassVar[str] = ""

    length: float
    position: float

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind} | super().to_dict()

    def _check(self) -> None:
        table = of_group("rail")
        for name in self._names():
            table[name].check(getattr(self, name))
        self._store_checked()

    def extent(self) -> tuple[float, float]:
        """Where the defect lies, (start, end) [m] of track position."""
        return self.position - 0.5 * self.length, self.position + 0.5 * self.length

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Track positions [m] and the depth r [m] at each, linear between them, zero outside."""
        raise NotImplementedError

    def describe(self) -> str:
        """In words, in the command line's units."""
        raise NotImplementedError


@dataclass(frozen=True)
class DippedJoint(_RailDefect):
    """A dipped rail joint or weld: the two rail ends bent down, each by alpha, over half the length on either
    side, so that the running surface turns through the total angle 2 alpha at the joint (Jenkins et al.,
    Railway Engineering Journal 3 (1974) 2-16): ``r = alpha (L/2 - |x - x0|)`` for ``|x - x0| <= L/2``.

    Attributes
    ----------
    angle : 2 alpha, the total angle [rad]
    length : L, the length of the dip [m]
    position : x0, the joint's track position [m]
    """

    angle: float = 0.01
    length: float = 2.0
    position: float = 1.0

    kind: ClassVar[str] = "joint"

    def __post_init__(self) -> None:
        self._check()

    def describe(self) -> str:
        """In words, in the command line's units."""
        return (f"dipped joint {self.angle * 1e3:g} mrad x {self.length:g} m at x = {self.position:g} m "
                f"({self.depth * 1e3:.3g} mm deep)")  # fmt: skip

    @property
    def depth(self) -> float:
        """The dip's depth at the joint, alpha L / 2 [m]."""
        return 0.5 * self.angle * 0.5 * self.length

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        a, b = self.extent()
        return np.array([a, self.position, b]), np.array([0.0, self.depth, 0.0])  # exact: linear between kinks


#: samples of a rounded rail dip over its length (its linear interpolation errs by d/2 (2 pi / L)^2 ds^2 / 8,
#: 2.5e-6 of its depth)
DIP_SAMPLES = 1001


@dataclass(frozen=True)
class RailDip(_RailDefect):
    """A rounded dip of the rail head, a squat or a worn weld: ``r = d/2 (1 - cos(2 pi (x - x0 + L/2) / L))`` for
    ``|x - x0| <= L/2``.

    Attributes
    ----------
    depth : d [m]
    length : L [m]
    position : x0, its centre's track position [m]
    """

    depth: float = 0.5e-3
    length: float = 0.05
    position: float = 1.0

    kind: ClassVar[str] = "dip"

    def __post_init__(self) -> None:
        self._check()

    def describe(self) -> str:
        """In words, in the command line's units."""
        return f"rail dip {self.depth * 1e3:g} mm x {self.length * 1e3:g} mm at x = {self.position:g} m"

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        a, _ = self.extent()
        s = np.linspace(0.0, self.length, DIP_SAMPLES)
        return a + s, 0.5 * self.depth * (1.0 - np.cos(2 * math.pi * s / self.length))


@dataclass(frozen=True)
class RailProfile(_RailDefect):
    """A measured stretch of rail: the depth of its running surface below the straight line at track
    positions, linear between them, zero outside (a roughness record or a surveyed dip; read from a CSV file by
    :func:`read_rail_profile`).

    Attributes
    ----------
    positions : track positions x, increasing, evenly spaced [m]
    depths : the depth below the straight rail at each [m] (a height above it is a negative depth); the first
        and last are 0, where the measured stretch meets the straight rail
    source : where it came from (the file's name), for the provenance
    file_sha256 : SHA-256 of the file read [hex], or "" for arrays
    """

    positions: tuple[float, ...] = field(default=(), repr=False)
    depths: tuple[float, ...] = field(default=(), repr=False)
    source: str = ""
    file_sha256: str = ""

    kind: ClassVar[str] = "profile"

    def __post_init__(self) -> None:
        x = np.asarray(self.positions, dtype=float)
        d = np.asarray(self.depths, dtype=float)
        if x.ndim != 1 or x.shape != d.shape or x.size < 3:
            raise ParameterError(f"rail profile: {x.size} positions and {d.size} depths, expected as many, at least 3")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(d))):
            raise ParameterError("rail profile: the positions and depths must be finite numbers")
        step = np.diff(x)
        if np.any(step <= 0) or np.ptp(step) > 1e-6 * step.mean():
            raise ParameterError(
                "rail profile: the positions must increase evenly (resample the record to a constant spacing first)"
            )
        if d[0] != 0.0 or d[-1] != 0.0:
            raise ParameterError("rail profile: the first and last depths must be 0, where it meets the straight rail")
        table = of_group("rail")
        if np.max(np.abs(d)) > table["depth"].hi:
            raise ParameterError(
                f"rail profile: a depth of {np.max(np.abs(d)) * 1e3:g} mm is beyond the plausible "
                f"{table['depth'].hi * 1e3:g} mm"
            )
        table["position"].check(float(x[0]))
        table["position"].check(float(x[-1]))
        object.__setattr__(self, "positions", tuple(float(v) for v in x))
        object.__setattr__(self, "depths", tuple(float(v) for v in d))

    @property
    def length(self) -> float:  # type: ignore[override]
        return self.positions[-1] - self.positions[0]

    @property
    def position(self) -> float:  # type: ignore[override]
        return 0.5 * (self.positions[0] + self.positions[-1])

    @property
    def sha256(self) -> str:
        """SHA-256 of the samples as float64 [hex]."""
        return samples_sha256(self.positions, self.depths)

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "samples": len(self.positions), "start_m": self.positions[0],
                "end_m": self.positions[-1], "sha256": self.sha256, "source": self.source,
                "file_sha256": self.file_sha256}  # fmt: skip

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return np.array(self.positions), np.array(self.depths)

    def describe(self) -> str:
        return (f"measured rail {self.source or '(arrays)'} x = {self.positions[0]:g} to {self.positions[-1]:g} m "
                f"(deepest {max(self.depths) * 1e3:.3g} mm)")  # fmt: skip


def read_rail_profile(path: str | Path, offset: float = 0.0) -> RailProfile:
    """A measured rail from a CSV file: a header ``position [m|mm], depth [mm|um|m]`` (or ``height``, a height
    above the straight rail, the negative of a depth), then one sample per line, ``#`` lines being comments;
    ``offset`` [m] is added to the positions (where x = 0 lies in the record)."""
    from .profile_csv import DEPTH_UNITS, POSITION_UNITS, read_columns

    p, (xname, x), (yname, y), digest = read_columns(
        path, {"position": POSITION_UNITS}, {"depth": DEPTH_UNITS, "height": DEPTH_UNITS}
    )
    try:
        return RailProfile(positions=tuple(x + offset), depths=tuple(-y if yname == "height" else y),
                           source=p.name, file_sha256=digest)  # fmt: skip
    except ParameterError as e:
        raise ParameterError(f"{p}: {e}") from None


@dataclass(frozen=True)
class RailRoughness(_RailDefect):
    """Random roughness of the rail over a stretch of track: a seeded realisation of a published spectrum
    (:mod:`wheelflat.inputs.roughness`; ``"iso3095"``, the limit of ISO 3095:2013 Fig. 2), shifted by ``offset_db``.

    Attributes
    ----------
    spectrum : the spectrum's name (:data:`wheelflat.inputs.roughness.SPECTRA`)
    offset_db : added to every band's level [dB]
    start : the stretch's first track position [m]
    length : its length [m]
    seed : the random generator's seed: the same seed, the same rail
    """

    spectrum: str = "iso3095"
    offset_db: float = 0.0
    start: float = 0.0
    length: float = 20.0
    seed: int = 0

    kind: ClassVar[str] = "roughness"

    def __post_init__(self) -> None:
        from .roughness import SPECTRA, TAPER

        if self.spectrum not in SPECTRA:
            raise ParameterError(f"roughness spectrum {self.spectrum!r} is not one of {', '.join(SPECTRA)}")
        if (
            isinstance(self.offset_db, bool)
            or not isinstance(self.offset_db, int | float)
            or not (math.isfinite(self.offset_db) and -40.0 <= self.offset_db <= 40.0)
        ):
            raise ParameterError(f"roughness offset = {self.offset_db!r} dB is outside the plausible [-40, 40] dB")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError(f"roughness seed = {self.seed!r} is not a whole number >= 0")
        table = of_group("rail")
        table["position"].check(self.start)
        if not 4 * TAPER + 0.8 <= self.length <= 200.0:  # room for the 40 cm band between the fades
            raise ParameterError(
                f"roughness length = {self.length!r} m is outside the plausible [{4 * TAPER + 0.8:g}, 200] m"
            )
        object.__setattr__(self, "offset_db", float(self.offset_db))
        object.__setattr__(self, "start", float(self.start))
        object.__setattr__(self, "length", float(self.length))

    @property
    def position(self) -> float:  # type: ignore[override]
        return self.start + 0.5 * self.length

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        from .roughness import SPECTRA, realise

        x, r = realise(SPECTRA[self.spectrum], self.length, self.seed, self.offset_db)
        return self.start + x, r

    def describe(self) -> str:
        return (f"{self.spectrum} roughness {self.offset_db:+g} dB over x = {self.start:g} to "
                f"{self.start + self.length:g} m (seed {self.seed})")  # fmt: skip


#: the rail defects by kind (``--rail-defect KIND:...``)
RAIL_DEFECTS: dict[str, type[DippedJoint] | type[RailDip]] = {"joint": DippedJoint, "dip": RailDip}
AnyRailDefect = DippedJoint | RailDip | RailProfile | RailRoughness


def check_rail(defects: tuple[AnyRailDefect, ...], origin: float) -> None:
    """Refuse a rail defect under the wheel at the start (``origin`` [m]: the wheel's rolled distance where
    x = 0) and defects that overlap."""
    spans = sorted((d.extent(), k) for k, d in enumerate(defects))
    for (a, _), k in spans:
        if a <= -origin:
            raise ParameterError(
                f"rail.position = {defects[k].position:g} m puts the rail defect under the wheel at the start (it "
                f"begins at {a:g} m; the wheel starts at x = {-origin:.4g} m): place it at x0 > "
                f"{-origin + 0.5 * defects[k].length:.4g} m"
            )
    discrete = sorted((d.extent(), k) for k, d in enumerate(defects) if not isinstance(d, RailRoughness))
    for ((_, b), i), ((a2, _), j) in zip(discrete, discrete[1:], strict=False):  # roughness adds to any
        if a2 < b:
            raise ParameterError(f"rail defects {i + 1} and {j + 1} overlap (the first ends at {b:g} m, the second "
                                 f"begins at {a2:g} m)")  # fmt: skip


def check_window(defects: tuple[AnyRailDefect, ...], origin: float, rolled: float) -> None:
    """Warn about a rail defect that the window's ``rolled`` metres from the start [m] do not reach."""
    import warnings

    for d in defects:
        start, end = d.extent()
        if end + origin > rolled:
            warnings.warn(
                f"{d.describe()}: the window ends at x = {rolled - origin:.4g} m, "
                f"{'before it begins' if start + origin >= rolled else 'within it'} "
                f"(x = {start:g} to {end:g} m); run more solver.revolutions [rev]",
                stacklevel=4,
            )


def _options(flag: str, text: str, rest: str, keys: dict[str, tuple[str, float]], hint: str) -> dict[str, float]:
    """The ``key=value,...`` of a command-line option, as ``{field: value x factor}`` for ``keys`` mapping each
    key to its field and the factor to SI; anything else is refused in one line naming ``hint``."""
    values: dict[str, float] = {}
    for item in filter(None, (x.strip() for x in rest.split(","))):
        key, eq, value = item.partition("=")
        key = key.strip()
        if not eq or key not in keys:
            raise ParameterError(f"{flag} {text!r}: {item!r} is not one of {hint}")
        name, factor = keys[key]
        try:
            values[name] = float(value) * factor
        except ValueError:
            raise ParameterError(f"{flag} {text!r}: {key} = {value!r} is not a number") from None
    return values


def parse_roughness(text: str, seed: int) -> RailRoughness:
    """Roughness from the command line's ``SPECTRUM[:offset=DB,from=M,length=M]`` and ``--seed``."""
    name, _, rest = text.partition(":")
    keys = {"offset": ("offset_db", 1.0), "from": ("start", 1.0), "length": ("length", 1.0)}
    values = _options("--roughness", text, rest, keys, "offset= [dB], from= [m], length= [m]")
    return RailRoughness(spectrum=name.strip(), seed=seed, **values)  # type: ignore[arg-type]


def parse_rail_defect(text: str) -> AnyRailDefect:
    """A rail defect from the command line's ``KIND:key=value,...``: ``joint:angle=10,length=2,at=3`` (angle
    [mrad], length [m], at [m]), ``dip:depth=0.5,length=50,at=3`` (depth [mm], length [mm], at [m]) or
    ``profile:FILE.csv`` (a measured rail, :func:`read_rail_profile`; ``profile:FILE.csv,at=2`` shifts it)."""
    kind, _, rest = text.partition(":")
    kind = kind.strip()
    if kind == "profile":
        name, _, shift = rest.partition(",at=")
        try:
            offset = float(shift) if shift else 0.0
        except ValueError:
            raise ParameterError(f"--rail-defect {text!r}: at = {shift!r} is not a number [m]") from None
        return read_rail_profile(name.strip(), offset)
    units = {"joint": {"angle": ("angle", 1e-3), "length": ("length", 1.0), "at": ("position", 1.0)},
             "dip": {"depth": ("depth", 1e-3), "length": ("length", 1e-3), "at": ("position", 1.0)}}  # fmt: skip
    if kind not in units:
        raise ParameterError(f"--rail-defect {text!r}: the kind {kind!r} is not one of joint, dip, profile")
    hint = (f"{', '.join(f'{k}=' for k in units[kind])} (a joint: angle [mrad], length [m], at [m]; a dip: depth "
            "[mm], length [mm], at [m])")  # fmt: skip
    values = _options("--rail-defect", text, rest, units[kind], hint)
    return RAIL_DEFECTS[kind](**values)

"""Signal datasets for detection studies (issue 16, item 4): ``wheelflat sweep --signals contact_force,axlebox,wild``.

Besides its metrics, each case of a study keeps the time series of the chosen instruments, sampled at
``rate_hz`` (a whole fraction of the solver's rate), in one chunked Zarr store beside the study
(``<study>.signals.zarr``): a dimension per axis of the study, the signal's own (``wheel``, ``crib`` or ``point``), and
``time`` from the start of the window [s]. Cases of different lengths (lower speeds run longer windows) share
the time axis, each padded with NaN past its own ``samples``. The store carries the study's metrics and axes as
labels (flat shape, depth and length, speed, wagon and its static load) and its provenance: the sweep spec, the
base parameters, the solver settings and the signals' own settings.

The signals (:data:`SIGNALS`):

``contact_force``
    each wheel's contact force [N], as the model computes it, sampled;
``axlebox``
    each wheel's axlebox acceleration [m/s^2] through the accelerometer's low-pass at ``axlebox_cutoff_hz``
    (:func:`wheelflat.outputs.sensors.axlebox_acceleration`);
``wild``
    the readings of a wheel-impact-load detector's ``wild_cribs`` cribs from ``wild_first_crib`` [m]
    (:func:`wheelflat.outputs.sensors.wild_readings`: each crib's calibrated shear difference [N]), sampled;
``rail_acceleration``
    the rail's acceleration [m/s^2] at the track positions ``rail_points`` [m] through accelerometers cut off
    at ``rail_cutoff_hz`` (:func:`wheelflat.outputs.sensors.rail_acceleration`).

A study resumes as its metrics do: each finished case's signals are kept in ``<study>.signals.d/``
(:mod:`wheelflat.study.stage`: a file per batch of cases, holding the digest of its arrays), and a file that
does not load or whose digest is not its content's has its cases computed again, with a warning.
"""

from __future__ import annotations

import json
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..model.scenario import Scenario
from ..params.parameters import ParameterError, SolverSettings

if TYPE_CHECKING:
    from ..outputs.result import Result
    from .stage import SignalStage

#: signal name -> (its variable in the store, its own dimension, unit, long name)
SIGNALS = {
    "contact_force": ("contact_force", "wheel", "N", "contact force of each wheel"),
    "axlebox": ("axlebox_acceleration", "wheel", "m s-2", "axlebox acceleration, band-limited (down positive)"),
    "wild": ("wild_reading", "crib", "N", "wheel-impact-load detector: each crib's calibrated shear difference"),
    "rail_acceleration": ("rail_acceleration", "point", "m s-2", "rail acceleration at a fixed point, band-limited"),
}


#: a chunk of the store holds about this much of one signal, uncompressed [bytes]: cases next to one another in
#: the study's order (a chunk per case made a 1,000-case store of 2,000 small files, most of its
#: writing time); reading one case reads its chunk
CHUNK_BYTES = 2 << 20

#: the track quantity that fixed points read for each signal that has them (track_points.split_table's)
POINT_SIGNALS = {"wild": "shear", "rail_acceleration": "acceleration"}


@dataclass(frozen=True)
class SignalSpec:
    """What a signal study keeps of each case.

    Attributes
    ----------
    names : the signals, of :data:`SIGNALS`
    rate_hz : sampling rate [Hz], a whole fraction of the solver's
    axlebox_cutoff_hz : the axlebox accelerometer's low-pass cut-off [Hz] (4th-order Butterworth)
    wild_first_crib : the detector's first crib [m] (track positions, x = 0 where the flat's centre first meets
        the rail); needed with ``wild``
    wild_cribs : the detector's instrumented cribs, a sleeper spacing apart
    rail_points : the rail accelerometers' track positions [m]; needed with ``rail_acceleration``
    rail_cutoff_hz : their low-pass cut-off [Hz] (4th-order Butterworth)
    """

    names: tuple[str, ...]
    rate_hz: float = 10e3
    axlebox_cutoff_hz: float = 2e3
    wild_first_crib: float | None = None
    wild_cribs: int = 4
    rail_points: tuple[float, ...] | None = None
    rail_cutoff_hz: float = 3e3

    def __post_init__(self) -> None:
        unknown = [n for n in self.names if n not in SIGNALS]
        if unknown or not self.names or len(set(self.names)) != len(self.names):
            raise ParameterError(
                f"--signals = {','.join(self.names)!r}: name each of {', '.join(SIGNALS)} at most once"
            )
        if "wild" in self.names and self.wild_first_crib is None:
            raise ParameterError("--signals wild needs the detector's place: --wild X [m], its first crib")
        if "wild" not in self.names and self.wild_first_crib is not None:
            raise ParameterError("--wild places a detector whose signal is not asked for: add wild to --signals")
        if ("rail_acceleration" in self.names) != (self.rail_points is not None):
            raise ParameterError(
                "--signals rail_acceleration needs the accelerometers' places, --signal-at X[,X...] [m], and "
                "--signal-at needs rail_acceleration in --signals"
            )

    @property
    def point_quantities(self) -> tuple[str, ...]:
        """The track quantities its signals read at fixed points (:data:`POINT_SIGNALS`)."""
        return tuple(POINT_SIGNALS[n] for n in self.names if n in POINT_SIGNALS)

    @property
    def variables(self) -> list[str]:
        """The store's variables of its signals (:data:`SIGNALS`), sorted."""
        return sorted(SIGNALS[n][0] for n in self.names)

    def to_dict(self) -> dict[str, Any]:
        points = None if self.rail_points is None else list(self.rail_points)
        return asdict(self) | {"names": list(self.names), "rail_points": points}

    def check(self, scenario: Scenario, settings: SolverSettings) -> None:
        """Refuse (one line) a rate, a cut-off or a detector that this case could not have."""
        from ..outputs.instruments import check_instruments
        from ..outputs.sensors import sampling

        sampling(settings.dt, self.rate_hz, "--signal-rate")
        rail = "rail_acceleration" in self.names
        check_instruments(
            scenario, settings, list(self.rail_points) if self.rail_points is not None else None,
            self.rail_cutoff_hz if rail else None, self.wild_first_crib, self.wild_cribs,
            self.axlebox_cutoff_hz if "axlebox" in self.names else None, self.rate_hz, {"at": "--signal-at"},
        )  # fmt: skip


def case_signals(result: Result, spec: SignalSpec) -> dict[str, NDArray]:
    """The signals of one run (with its series): ``{variable: values[channel, sample]}`` (float32: a detection
    study's sensors resolve far less than its 7 digits; the detector's readings are made with their near sums
    in float32, within a few units in its last place of the peak, :func:`wheelflat.outputs.points._histories`)."""
    from ..outputs.sensors import axlebox_acceleration, rail_acceleration, sampling, wild_readings

    every = sampling(result.settings.dt, spec.rate_hz)
    out: dict[str, NDArray] = {}
    for name in spec.names:
        if name == "contact_force":
            values = np.atleast_2d(result.series["Q"])[:, ::every]
        elif name == "axlebox":
            values = axlebox_acceleration(result, spec.axlebox_cutoff_hz, rate_hz=spec.rate_hz)[1]
        elif name == "rail_acceleration":
            assert spec.rail_points is not None
            values = rail_acceleration(result, list(spec.rail_points), spec.rail_cutoff_hz, rate_hz=spec.rate_hz)[1]
        else:
            assert spec.wild_first_crib is not None
            values = wild_readings(result, spec.wild_first_crib, spec.wild_cribs, every=every, single=True)[2]
        out[SIGNALS[name][0]] = np.ascontiguousarray(values, dtype=np.float32)
    return out


def _case_chunks(shape: tuple[int, ...], case_bytes: int) -> tuple[int, ...]:
    """A chunk's extent along the study's axes ``shape``: about :data:`CHUNK_BYTES` of cases of ``case_bytes``
    each, neighbours in the study's C order (the last axis whole before the one before it)."""
    budget = max(1, CHUNK_BYTES // case_bytes)
    chunks = [1] * len(shape)
    for axis in reversed(range(len(shape))):
        chunks[axis] = min(shape[axis], budget)
        if chunks[axis] < shape[axis]:
            break
        budget //= shape[axis]
    return tuple(chunks)


class _Padded:
    """One signal of every case of a study as an array of ``(*study shape, channels, n_time)``, float32, NaN past
    each case's own channels and samples, made a block at a time where it is read (a chunk of the store): the
    whole array is never held. ``cases[i]``: the signal of the i-th case in the study's C order."""

    def __init__(self, shape: tuple[int, ...], channels: int, n_time: int) -> None:
        self.study_shape = shape
        self.shape = (*shape, channels, n_time)
        self.ndim = len(self.shape)
        self.dtype = np.dtype(np.float32)
        self.cases: dict[int, NDArray] = {}

    def __getitem__(self, key: tuple[slice, ...]) -> NDArray:
        ranges = [range(*k.indices(n)) for k, n in zip(key, self.shape, strict=True)]
        out = np.full(tuple(len(r) for r in ranges), np.nan, dtype=np.float32)
        study, (channels, times) = ranges[:-2], ranges[-2:]
        for local in np.ndindex(*(len(r) for r in study)):
            at = tuple(r[i] for r, i in zip(study, local, strict=True))
            a = self.cases.get(int(np.ravel_multi_index(at, self.study_shape)))
            if a is not None:
                part = a[channels.start : channels.stop, times.start : times.stop]
                out[(*local, slice(0, part.shape[0]), slice(0, part.shape[1]))] = part
        return out

    def lazy(self, chunks: tuple[int, ...]) -> Any:
        """A dask array of it, in ``chunks``."""
        import dask.array as da

        meta = np.empty((0,) * self.ndim, dtype=np.float32)
        return da.from_array(self, chunks=chunks, lock=False, asarray=False, meta=meta)


def write_signals(
    study: Any, dims: list[str], spec: SignalSpec, keys: list[str], stage: SignalStage, out: Path, wheels: int
) -> Path:
    """The signal store ``<study>.signals.zarr`` (module docstring) from the staged signals of ``keys`` (the
    study's cases in C order over its dimensions ``dims``, one per axis), the study's dataset ``study`` giving
    its coordinates, labels and provenance; written to a temporary name, then renamed over the old one."""
    import xarray as xr

    from .dataset import write_zarr

    shape = tuple(study.sizes[d] for d in dims)
    every_dt = 1.0 / spec.rate_hz
    lengths = np.zeros(len(keys), dtype=np.int64)
    channels: dict[str, int] = {}
    for i, k in enumerate(keys):  # the sizes first, from the stage's index: the files are read once, below
        staged = stage.shapes(k)
        lengths[i] = next(iter(staged.values()))[1]
        for v, (n_channels, _) in staged.items():
            channels[v] = max(channels.get(v, 0), n_channels)
    n_time = int(lengths.max())
    store = out.with_suffix(".signals.zarr")
    coords: dict[str, Any] = {d: study[d] for d in dims}
    coords["time"] = ("time", np.arange(n_time) * every_dt, {"long_name": "time from the window's start", "units": "s"})
    data: dict[str, Any] = {}
    for name in spec.names:
        var, channel, unit, long_name = SIGNALS[name]
        cdim = channel
        if channel == "point":
            assert spec.rail_points is not None
            coords.setdefault(cdim, (cdim, np.array(spec.rail_points), {"long_name": "track position (0: where "
                                     "the flat's centre first meets the rail)", "units": "m"}))  # fmt: skip
        coords.setdefault(cdim, (cdim, np.arange(1, channels[var] + 1), {"long_name": f"{channel}, 1 first"}))
        attrs = {"long_name": long_name, "units": unit}
        data[var] = ((*dims, cdim, "time"), _Padded(shape, channels[var], n_time), attrs)
    data["samples"] = (dims, lengths.reshape(shape).astype(np.int32), {"long_name": "the case's samples", "units": "1"})
    place = {k: i for i, k in enumerate(keys)}
    for k, arrays in stage.read(keys):
        for v, a in arrays.items():
            data[v][1].cases[place[k]] = a
    encoding = {}
    for var in spec.variables:
        padded = data[var][1]
        chunks = (*_case_chunks(shape, 4 * padded.shape[-2] * n_time), *padded.shape[-2:])  # float32
        encoding[var] = {"chunks": chunks}
        data[var] = (data[var][0], padded.lazy(chunks), data[var][2])
    labels = {v: study[v] for v in study.data_vars}  # the metrics: the labels of each case
    ds = xr.Dataset(data, coords=coords).assign(labels)
    ds.attrs = dict(study.attrs) | {
        "title": "wheelflat signal study",
        "signals_json": json.dumps(spec.to_dict()),
        "sampling_rate_hz": spec.rate_hz,
        "modelled_wheels": wheels,
    }
    import dask

    # the chunks are made from the cases as they are written, by dask's threads (two chunks compress at once)
    with dask.config.set(scheduler="threads"):
        write_zarr(ds, store, encoding)
    if stage.bad:
        warnings.warn(f"{stage.dir}: {stage.bad} files of signals did not check and were computed again", stacklevel=2)
    return store

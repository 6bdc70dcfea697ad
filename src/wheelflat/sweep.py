"""Parameter studies on Dask: resumable, loss-free, one labelled dataset out.

Contract
--------
``run_sweep(spec, out, ...)`` runs every case of ``spec`` (:class:`wheelflat.sweepspec.SweepSpec`) with the
fast solver (metrics only) on a Dask cluster: a LocalCluster of ``workers`` processes (started by
``start_method``, default ``spawn``; see :func:`wheelflat.cluster.local_cluster`), or the cluster at ``scheduler``
(``tcp://HOST:PORT``; also ``$DASK_SCHEDULER_ADDRESS``). The track kernel is one task per
distinct (track, speed), shared by the batches of cases that need it. Each finished case is appended, as
one JSON line, to ``<out>.cases.jsonl`` as soon as its batch returns; a rerun of the same study reads that
file and computes only the cases it lacks (a case is known by a hash of everything that defines it, so
changing any parameter computes it anew). At the end the cases are assembled into one xarray Dataset, one
dimension per axis, written to ``out`` (``.nc`` netCDF or ``.zarr``) with its provenance.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import math
import os
import shutil
import sys
import time
import warnings
from collections import defaultdict
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__, presets
from ._io import write_atomic, write_atomic_many, write_error
from ._signals import interrupts_checked, interrupts_deferred
from .checks import LONG_RUN, duration, run_seconds, steps_per_second
from .cluster import (
    checked_start_method,
    checked_workers,
    connect,
    heap_frozen,
    import_in_background,
    quiet_distributed,
)
from .fast import march_fast
from .kernel import KERNEL_VERSION, TrackKernel, track_kernel
from .metrics import METRICS
from .params import Contact, EnvironmentFault, Flat, ParameterError, SolverSettings, Track, Wagon
from .registry import lookup
from .scenario import Scenario
from .solver import MARCH_VERSION
from .sweepspec import BASIC_AXES, SweepSpec, canonical_parameter
from .system import compile_system, window_steps

# a worker's share of a study's time steps is cut into about this many batches: fewer tasks cost less Dask
# traffic, more keep the end balanced and lose less work to an interrupt
BATCHES_PER_WORKER = 8


def dimension_name(axis: str) -> str:
    """Axis name -> dataset dimension name: ``wagon.suspension_stiffness`` -> ``wagon_suspension_stiffness``;
    ``contact.stiffness`` -> ``contact_stiffness_axis``, since ``contact_stiffness`` is a metric variable (a
    dimension and a variable of one name cannot be written)."""
    from .metrics import STUDY_VARIABLES

    name = axis.replace(".", "_")
    return f"{name}_axis" if name in STUDY_VARIABLES else name


def case_scenario(spec: SweepSpec, case: dict[str, Any]) -> Scenario:
    """The scenario of one case (SI): presets, then the case's ``--set`` values; checked as a whole."""
    return Scenario(*case_parameters(spec, case))


def case_parameters(spec: SweepSpec, case: dict[str, Any]) -> tuple[Wagon, Track, Contact, Flat, float]:
    """The model parameters (SI) of one case: presets, then the case's ``--set`` values."""
    groups: dict[str, Any] = {
        "wagon": _preset("wagon", case["wagon"]),
        "track": _preset("track", spec.track),
        "contact": _shared(Contact(law=case["contact"])),
    }
    changes: dict[str, dict[str, Any]] = defaultdict(dict)
    for name, value in spec.base.items():  # a parameter file's fixed values, then the case's axes
        group, _, fld = name.partition(".")
        changes[group][fld] = value
    for name, value in case.items():
        if name not in BASIC_AXES:
            group, fld = canonical_parameter(name).split(".")
            changes[group][fld] = value
    for group, ch in changes.items():
        if group == "contact":
            groups[group] = _shared(Contact(law=case["contact"], **ch))
        else:
            groups[group] = _shared(groups[group].replace(**ch))
    flat = _shared(Flat(depth=case["flat_depth"] * 1e-3, length=case["flat_length"] * 1e-3))
    return groups["wagon"], groups["track"], groups["contact"], flat, case["speed"] / 3.6


@functools.lru_cache(maxsize=64)
def _preset(group: str, name: str) -> Wagon | Track:
    """One (immutable) object per wagon or track preset for all the cases of a study: built once, and
    pickled once per batch instead of once per case."""
    return presets.wagon(name) if group == "wagon" else presets.track(name)


@functools.lru_cache(maxsize=4096)
def _shared(obj: Any) -> Any:
    """The first object seen that equals ``obj`` (frozen parameters): equal parameters of a study's cases
    become one object, as :func:`_preset` makes of the presets."""
    return obj


def case_key(wagon: Wagon, track: Track, contact: Contact, flat: Flat, speed: float, s: SolverSettings) -> str:
    """Hash of everything that defines a case's result: the SHA-256 of the sorted-key JSON document
    ``{"contact", "flat", "settings", "speed", "track", "v", "wagon"}`` (names of presets left out)."""
    doc = (
        f'{{"contact": {_json_of(contact, ())}, "flat": {_json_of(flat, ())}, "settings": {_json_of(s, ())}, '
        f'"speed": {json.dumps(float(speed).hex())}, "track": {_json_of(track, ("source", "name"))}, '
        f'"v": {json.dumps([__version__, KERNEL_VERSION, MARCH_VERSION])}, "wagon": {_json_of(wagon, ("source",))}}}'
    )
    return hashlib.sha256(doc.encode()).hexdigest()[:32]


@functools.lru_cache(maxsize=1024)
def _json_of(obj: Any, blank: tuple[str, ...]) -> str:
    """``json.dumps(obj.to_dict(), sort_keys=True)`` with the fields ``blank`` emptied; the parameter
    objects of a study repeat across its cases, so each is written once."""
    return json.dumps(obj.to_dict() | dict.fromkeys(blank, ""), sort_keys=True, default=str)


def kernel_task(track: Track, speed: float, settings: SolverSettings) -> TrackKernel:
    """Dask task: the track kernel of one (track, speed)."""
    return track_kernel(track, speed, settings)


def batch_task(items: list[tuple[str, Scenario]], settings: SolverSettings,
               kernel: TrackKernel) -> list[tuple[str, dict[str, Any]]]:  # fmt: skip
    """Dask task: run a batch of cases sharing one kernel; returns (case key, metrics) pairs."""
    import warnings

    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the mu_s < mu_c note is given once, by the client
        for key, scenario in items:
            system = compile_system(scenario, settings)
            m = march_fast(system, kernel.memory, keep_series=False)["metrics"]
            m["static_load_N"] = scenario.wagon.static_load
            m["contact_stiffness_N_m"] = system.contact_stiffness
            out.append((key, m))
    return out


#: the metrics every stored case must have (a store written by another version may lack some)
STORED_METRICS = {key for key, m in METRICS.items() if m.variable is not None}


#: metrics that are None where the window holds no complete impact
OPTIONAL_METRICS = {key for key in STORED_METRICS if "_impact" in key}


def record_check(key: str, metrics: dict[str, Any]) -> str:
    """Digest of one journal record, stored with it, so that an edited number is not taken for a result."""
    return hashlib.sha256(json.dumps([key, metrics], sort_keys=True).encode()).hexdigest()[:16]


def valid_record(line: str) -> tuple[str, dict[str, Any]] | None:
    """(key, metrics) of a journal line, or None unless it is a record as :meth:`CaseStore.append` writes it:
    a 32-digit key, exactly the stored metrics with their types (finite numbers; None only for per-impact
    values), and the digest of both."""
    try:
        rec = json.loads(line)
    except (json.JSONDecodeError, RecursionError):
        return None
    if not isinstance(rec, dict) or set(rec) != {"key", "metrics", "check"}:
        return None
    key, metrics = rec["key"], rec["metrics"]
    if not (isinstance(key, str) and len(key) == 32 and isinstance(metrics, dict) and metrics.keys() == STORED_METRICS):
        return None
    for name, value in metrics.items():
        kind = METRICS[name].kind
        if kind == "bool":
            ok = isinstance(value, bool)
        elif kind == "int":
            ok = isinstance(value, int) and not isinstance(value, bool) and value >= 0
        elif value is None:
            ok = name in OPTIONAL_METRICS
        else:
            ok = isinstance(value, float | int) and not isinstance(value, bool) and math.isfinite(value)
        if not ok:
            return None
    if rec["check"] != record_check(key, metrics):
        return None
    return key, metrics


class CaseStore:
    """Append-only JSON-lines file of finished cases, next to the study's output.

    Every batch is flushed to the operating system as it arrives (a killed process loses nothing), and
    synced to disk at most every ``SYNC_INTERVAL`` seconds and when the store is closed.
    """

    SYNC_INTERVAL = 2.0  # [s]

    def __init__(self, out: Path) -> None:
        self.path = out.with_name(out.name + ".cases.jsonl")
        self.done: dict[str, dict[str, Any]] = {}  #: the cases read by :meth:`load` and written since
        self._file: Any = None
        self._synced = 0.0
        self.bad = 0  #: lines of the file that :meth:`load` skipped

    def load(self) -> dict[str, dict[str, Any]]:
        """Finished cases by key, read from the file and checked line by line (:func:`valid_record`).

        A line that is not a valid record (torn by a killed writer, edited, of another version) is skipped
        and counted in :attr:`bad`, and so are two records of one case that disagree: their cases are computed
        again. The journal makes a study faster, never different.
        """
        done: dict[str, dict[str, Any]] = {}
        conflicting: set[str] = set()
        self.bad = 0
        if self.path.exists():
            with self.path.open(errors="replace") as f:
                for line in f:
                    rec = valid_record(line)
                    if rec is None:
                        self.bad += 1
                    elif rec[0] in done and done[rec[0]] != rec[1]:
                        conflicting.add(rec[0])
                        self.bad += 1
                    else:
                        done[rec[0]] = rec[1]
        for key in conflicting:
            del done[key]
        self.done = dict(done)
        return done

    def append(self, records: list[tuple[str, dict[str, Any]]]) -> None:
        if self._file is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = self.path.open("a")
            if self._file.tell() and not self.path.read_bytes().endswith(b"\n"):
                self._file.write("\n")  # end a line torn by a killed writer
        try:
            for key, metrics in records:
                line = json.dumps({"key": key, "metrics": metrics, "check": record_check(key, metrics)})
                self._file.write(line + "\n")
            self._file.flush()
            if time.monotonic() - self._synced > self.SYNC_INTERVAL:
                os.fsync(self._file.fileno())
                self._synced = time.monotonic()
        except OSError as e:  # a full disk: said as such, and the cases not taken as stored
            raise write_error(e, self.path) from None
        self.done.update(records)

    def close(self) -> None:
        if self._file is not None:
            file, self._file = self._file, None
            try:
                file.flush()
                os.fsync(file.fileno())
            except OSError as e:
                raise write_error(e, self.path) from None
            finally:
                with contextlib.suppress(OSError):
                    file.close()


@dataclass
class SweepReport:
    """What a sweep did: counts [-], wall time [s], files written."""

    total: int
    computed: int
    reused: int
    seconds: float
    files: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"total": self.total, "computed": self.computed, "reused": self.reused,
                "seconds": self.seconds, "files": self.files}  # fmt: skip


#: most cases a study may have unless asked (``max_cases``, ``--max-cases``): a slipped range step would
#: otherwise build millions of cases before anything is said
MAX_CASES = 1_000_000


def _describe(case: dict[str, Any]) -> str:
    units = {"speed": " km/h", "flat_depth": " mm", "flat_length": " mm"}
    return ", ".join(f"{k}={v:g}{units.get(k, '')}" if isinstance(v, float) else f"{k}={v}" for k, v in case.items())


class _NoProgress:
    """The part of rich's Progress that a sweep uses, doing nothing (no bar: rich is not even imported,
    which saves a fresh process about 0.2 s)."""

    def __enter__(self) -> _NoProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def add_task(self, description: str, total: int, completed: int) -> int:
        return 0

    def advance(self, task: int, advance: int) -> None:
        return None


def _progress(quiet: bool) -> Any:
    """A rich progress bar on stderr (cases done, rate, time left); silent when stderr is not a terminal."""
    if quiet or not sys.stderr.isatty():
        return _NoProgress()
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
    from rich.text import Text

    class Rate(TextColumn):
        def __init__(self) -> None:
            super().__init__("")

        def render(self, task: Any) -> Text:
            speed = task.finished_speed or task.speed
            return Text(f"{speed:,.0f} cases/s" if speed else "")

    return Progress(
        TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), Rate(), TimeRemainingColumn(),
        console=Console(stderr=True),
    )  # fmt: skip


def run_sweep(
    spec: SweepSpec,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    batch_size: int | None = None,
    csv: bool = False,
    force: bool = False,
    quiet: bool = False,
    start_method: str | None = None,
    wait_for_workers: bool = False,
    max_cases: int | None = None,
) -> SweepReport:
    """Run (or finish) the study; see the module docstring for the contract."""
    t0 = time.perf_counter()
    out = Path(out)
    start_method = checked_start_method(start_method)  # refused before any work
    remote = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    n_workers = None if remote else checked_workers(workers)  # refused before any work
    if batch_size is not None and (isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1):
        raise ParameterError(f"--batch-size = {batch_size!r}: a whole number of at least 1")
    if out.suffix not in (".nc", ".zarr"):
        raise ParameterError(f"--out {out}: the study is written as .nc (netCDF) or .zarr")
    s = spec.settings
    limit = MAX_CASES if max_cases is None else max_cases
    if spec.size > limit:  # counted from the axes, before the list of cases is built
        raise ParameterError(
            f"the study has {spec.size:,} cases, more than {limit:,}; add --max-cases {spec.size} to run it"
        )
    cases = spec.cases()
    params: list[Scenario] = []
    for c in cases:  # every case is checked here, before any work is sent out
        try:
            p = case_scenario(spec, c)
            compile_system(p, s)  # checks the settings against the case
        except ParameterError as e:
            raise ParameterError(f"case {_describe(c)}: {e}") from None
        params.append(p)
    keys = [case_key(p.wagon, p.track, p.contact, p.flat, p.speed, s) for p in params]
    steps = sum(window_steps(p.wagon, p.speed, s) for p in params)
    seconds = run_seconds(steps) / (n_workers or 1)
    if seconds > LONG_RUN and not quiet:
        on = f"{n_workers} worker{'s' * (n_workers != 1)}" if n_workers else "one worker (divide by their number)"
        print(f"sweep: {len(cases):,} cases, {steps:.3g} time steps: about {duration(seconds)} on {on}, "
              f"at {steps_per_second() / 1e6:g} M steps/s each", file=sys.stderr)  # fmt: skip
    store = CaseStore(out)
    done = store.load()
    if store.bad:
        warnings.warn(
            f"{store.path}: {store.bad} lines are not valid records of finished cases and were skipped; "
            "their cases are computed again",
            stacklevel=2,
        )
    todo = [i for i, k in enumerate(keys) if k not in done]
    reused = len(cases) - len(todo)
    if out.exists() and not force:
        stored = _stored_spec(out)  # the file is opened and read, not trusted for being there
        if stored != json.loads(json.dumps(spec.to_dict())):
            raise ParameterError(f"--out {out} holds another study than the one asked for; add --force to replace it")
        if todo:
            raise ParameterError(
                f"--out {out} exists but {len(todo)} of its cases are not in {store.path} (deleted, or made by another "
                "wheelflat version); add --force to recompute them"
            )
        files = [str(out)]
        csv_path = out.with_suffix(".csv")
        if csv and not csv_path.exists():  # the study is done; the CSV asked for on this run is written
            ds = open_study(out)
            try:
                df = study_frame(ds.load())
            finally:
                ds.close()
            write_atomic(csv_path, lambda p: df.to_csv(p, float_format="%.9g"))
            files.append(str(csv_path))
        return SweepReport(len(cases), 0, reused, time.perf_counter() - t0, files)
    with interrupts_checked() as check, heap_frozen(), quiet_distributed():
        if todo:
            open_client = functools.partial(connect, workers, scheduler, start_method)
            _compute(todo, keys, params, s, store, open_client, batch_size, quiet, reused, len(cases), check,
                     wait_for_workers)  # fmt: skip
            done = store.done
        missing = [k for k in keys if k not in done]
        if missing:  # pragma: no cover - every future was awaited
            raise RuntimeError(f"{len(missing)} cases have no result")
        ds = assemble(spec, keys, done)
        check()
        files = [str(out)] + [str(out.with_suffix(".csv"))] * csv
        write_dataset(ds, out, csv=csv)
    return SweepReport(len(cases), len(todo), reused, time.perf_counter() - t0, files)


def _compute(
    todo: list[int], keys: list[str], params: list[Scenario], s: SolverSettings, store: CaseStore,
    open_client: Callable[[], tuple[Any, Any]], batch_size: int | None, quiet: bool, reused: int, total: int,
    check: Callable[[], None], wait_for_workers: bool = False,
) -> None:  # fmt: skip
    from distributed import as_completed

    groups: dict[tuple[Track, float], list[int]] = defaultdict(list)
    for i in todo:
        groups[(params[i].track, params[i].speed)].append(i)
    cost = {i: window_steps(params[i].wagon, params[i].speed, s) for i in todo}  # time steps of each case
    client = cluster = loading = None
    try:
        with interrupts_deferred():  # a cluster interrupted half-started leaves processes and tracebacks
            client, cluster = open_client()
        n_workers = _workers_of(client, wait_for_workers)
        # batches of about 1/BATCHES_PER_WORKER of a worker's share of the steps (at least 2e5 steps)
        target = max(2e5, sum(cost.values()) / (BATCHES_PER_WORKER * n_workers))
        plan = plan_batches(groups, cost, target, batch_size)
        # the kernels are submitted first, in the order the batches need them (Dask holds tasks that need
        # nothing in its queue and hands one to a worker with a free thread, so kernels and ready batches
        # interleave); the batches follow longest first, so the study ends on its smallest ones. One
        # client.map each, whose tasks Dask ranks in list order: a submit per task costs the scheduler,
        # which shares this process, a graph update each
        needed = list(dict.fromkeys(g for g, _ in plan))
        tracks, speeds = [g[0] for g in needed], [g[1] for g in needed]
        kernels = dict(zip(needed, client.map(kernel_task, tracks, speeds, [s] * len(needed), pure=False), strict=True))
        futures = client.map(
            batch_task, [[(keys[j], params[j]) for j in batch] for _, batch in plan], [s] * len(plan),
            [kernels[g] for g, _ in plan], pure=False,
        )  # fmt: skip
        with _progress(quiet) as bar:
            task = bar.add_task("sweep", total=total, completed=reused)
            loading = import_in_background(ASSEMBLY_MODULES)  # the workers are forked by now
            try:
                for fut in as_completed(futures):
                    records = fut.result()
                    store.append(records)
                    bar.advance(task, len(records))
                    check()
            except _lost_errors() as e:
                raise EnvironmentFault(
                    f"the Dask scheduler was lost mid-study ({type(e).__name__}); {len(store.done)} finished cases "
                    f"are kept in {store.path}: run the same command again to compute the rest"
                ) from None
    finally:
        with interrupts_deferred():  # a second Ctrl-C does not cut the shutdown short
            store.close()
            if client is not None:
                client.close()
            if cluster is not None:
                cluster.close()
            if loading is not None:  # no thread of ours outlives the sweep (a later fork would copy it)
                loading.join()


def _lost_errors() -> tuple[type[BaseException], ...]:
    """The exceptions by which a client learns that its scheduler is gone."""
    from concurrent.futures import CancelledError

    from distributed.comm import CommClosedError

    errors: list[type[BaseException]] = [CancelledError, CommClosedError]
    try:
        from distributed.client import FutureCancelledError

        errors.append(FutureCancelledError)
    except ImportError:  # an older distributed raises CancelledError
        pass
    return tuple(errors)


#: how long a study waits for a scheduler that has no workers before it says so [s]
WORKER_WAIT = 10.0


def _workers_of(client: Any, wait: bool) -> int:
    """The number of workers of the client's cluster; a scheduler with none is waited for WORKER_WAIT seconds,
    or as long as it takes with ``wait`` (``--wait-for-workers``), and else said plainly."""
    n = len(client.scheduler_info()["workers"])
    if n:
        return n
    address = getattr(client.scheduler, "address", "?")
    if wait:
        print(f"waiting for workers to join the Dask scheduler at {address} ...", file=sys.stderr)
    try:
        client.wait_for_workers(1, timeout=None if wait else WORKER_WAIT)
    except TimeoutError:
        raise EnvironmentFault(
            f"the Dask scheduler at {address} has no workers (waited {WORKER_WAIT:g} s): start some, or add "
            "--wait-for-workers to wait for them"
        ) from None
    return max(len(client.scheduler_info()["workers"]), 1)


#: what only the assembly of the study needs: xarray, and dask.array, which xarray loads at its first
#: Dataset where dask is installed (about 0.4 s each in a fresh process)
ASSEMBLY_MODULES = ("xarray", "dask.array")


def plan_batches(
    groups: Mapping[Any, list[int]], cost: Mapping[int, float], target: float, batch_size: int | None = None
) -> list[tuple[Any, list[int]]]:
    """Cut each group of cases (one track kernel each) into batches, longest first.

    A group is cut into batches of nearly equal numbers of cases: as many as its cost (time steps) holds
    ``target`` rounded (at least one), or, when ``batch_size`` is given, the fewest with at most
    ``batch_size`` cases each. Batches come back as ``(group, cases)``, sorted by cost, largest
    first (stable: equal costs keep the order of ``groups``), so that workers taking them in that order
    end together (longest-processing-time-first scheduling).
    """
    planned: list[tuple[float, Any, list[int]]] = []
    for g, idx in groups.items():
        if batch_size:
            parts = -(-len(idx) // batch_size)
        else:
            parts = max(1, round(sum(cost[i] for i in idx) / target))
        parts = min(parts, len(idx))
        for k in range(parts):
            batch = idx[k * len(idx) // parts : (k + 1) * len(idx) // parts]
            planned.append((sum(cost[i] for i in batch), g, batch))
    planned.sort(key=lambda p: -p[0])
    return [(g, batch) for _, g, batch in planned]


def assemble(spec: SweepSpec, keys: list[str], done: dict[str, dict[str, Any]]) -> Any:
    """The study as an xarray Dataset: one dimension per axis, metrics as variables, provenance attributes."""
    import xarray as xr

    shape = spec.shape
    dims = [dimension_name(a) for a in spec.axes]
    coords: dict[str, Any] = {}
    for axis, dim in zip(spec.axes, dims, strict=True):
        long_name, unit = BASIC_AXES.get(axis, (axis, ""))
        if axis not in BASIC_AXES:
            unit = _si_unit(axis)
        attrs = {"long_name": long_name} | ({"units": unit} if unit else {})
        values = np.array(spec.axes[axis], dtype=object if axis in ("wagon", "contact") else float)
        coords[dim] = (dim, values.astype(str) if values.dtype == object else values, attrs)
    data = {}
    for key, metric in METRICS.items():
        if metric.variable is None:  # the speed: an axis of the study
            continue
        values = np.array([np.nan if done[k][key] is None else done[k][key] for k in keys]).reshape(shape)
        if metric.kind == "bool":
            values = values.astype(np.int8)
        elif metric.kind == "int":
            values = values.astype(np.int32)
        data[metric.variable] = (dims, values, {"long_name": metric.meaning, "units": metric.cf_unit})
    first = {name: spec.axes[name][0] for name in BASIC_AXES}  # the base: no --set axis
    base = {
        "track": case_parameters(spec, first)[1].to_dict(),
        "wagons": {w: case_parameters(spec, first | {"wagon": w})[0].to_dict() for w in spec.axes["wagon"]},
        "changes": spec.base,
    }
    attrs = {
        "title": "wheelflat parameter study",
        "source": f"wheelflat {__version__}, fast solver",
        "Conventions": "CF-1.10",
        "wheelflat_version": __version__,
        "sweep_spec_json": json.dumps(spec.to_dict()),
        "base_parameters_json": json.dumps(base),
        "solver_settings_json": json.dumps(spec.settings.to_dict()),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _si_unit(axis: str) -> str:
    return lookup(axis).cf_unit


def study_frame(ds: Any) -> Any:
    """The study as a pandas DataFrame for CSV: a row per case, every column named with its unit,
    ``speed [km/h]``, ``contact_force_max [N]``."""

    def label(name: str) -> str:
        unit = ds[name].attrs.get("units", "")
        return f"{name} [{unit}]" if unit not in ("", "1") else name

    df = ds.drop_vars([v for v in ds.data_vars if ds[v].ndim == 0]).to_dataframe()
    df.index = df.index.set_names([label(str(n)) for n in df.index.names])
    return df.rename(columns={c: label(str(c)) for c in df.columns})


def write_dataset(ds: Any, out: Path, csv: bool = False) -> None:
    """Write atomically: to a temporary name beside ``out``, then rename over it; with ``csv``, the CSV beside
    it too (``.nc``: both or neither)."""
    csv_item = (out.with_suffix(".csv"), lambda p: study_frame(ds).to_csv(p, float_format="%.9g"))
    if out.suffix == ".nc":
        write_atomic_many([(out, lambda p: ds.to_netcdf(p))] + [csv_item] * csv)
        return
    tmp = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    try:
        ds.to_zarr(tmp, mode="w", zarr_format=2, consolidated=True)
        if csv:
            write_atomic_many([csv_item])
    except BaseException as e:
        shutil.rmtree(tmp, ignore_errors=True)  # nothing half-written is left behind
        if isinstance(e, Exception):
            raise write_error(e, out) from None
        raise
    if out.exists():
        old = out.with_name(f".{out.name}.{os.getpid()}.old")
        os.replace(out, old)
        os.replace(tmp, out)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(tmp, out)


def _stored_spec(out: Path) -> Any:
    """The sweep spec stored in the study file ``out``; a one-line error when the file cannot be read whole."""
    ds = open_study(out)
    try:
        ds.load()  # every variable read: a truncated file fails here, not later
        return json.loads(ds.attrs["sweep_spec_json"])
    except Exception as e:
        raise ParameterError(f"--out {out} cannot be read ({type(e).__name__}); add --force to rewrite it") from None
    finally:
        ds.close()


def open_study(path: str | Path) -> Any:
    """Open a study written by :func:`run_sweep`; refuse files that are not ours."""
    import xarray as xr

    p = Path(path)
    if not p.exists():
        raise ParameterError(f"{p}: no such file")
    try:
        ds = xr.open_zarr(p) if p.suffix == ".zarr" else xr.open_dataset(p)
    except Exception as e:
        raise ParameterError(f"{p}: cannot be read as netCDF/Zarr ({type(e).__name__})") from None
    if "sweep_spec_json" not in ds.attrs:
        ds.close()
        raise ParameterError(f"{p}: not a wheelflat study (no sweep_spec_json attribute)")
    return ds

"""Parameter studies on Dask: resumable, loss-free, one labelled dataset out.

Contract
--------
``run_sweep(spec, out, ...)`` runs every case of ``spec`` (:class:`wheelflat.study.spec.SweepSpec`) with the
fast solver (metrics only) on a Dask cluster: a LocalCluster of ``workers`` processes (started by
``start_method``, default ``spawn``; see :func:`wheelflat.study.cluster.local_cluster`), or the cluster at ``scheduler``
(``tcp://HOST:PORT``; also ``$DASK_SCHEDULER_ADDRESS``). The track kernel is one task per
distinct (track, speed), shared by the batches of cases that need it. Each finished case is appended, as
one JSON line, to ``<out>.cases.jsonl`` as soon as its batch returns; a rerun of the same study reads that
file and computes only the cases it lacks (a case is known by a hash of everything that defines it, so
changing any parameter computes it anew). At the end the cases are assembled into one xarray Dataset, one
dimension per axis, written to ``out`` (``.nc`` netCDF or ``.zarr``) with its provenance.
"""

from __future__ import annotations

import functools
import json
import os
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._util.io import write_atomic_many
from .._util.signals import interrupts_checked
from ..model.checks import LONG_RUN, duration, run_seconds, steps_per_second
from ..model.scenario import Scenario
from ..model.system import compile_system, window_steps
from ..params.parameters import ParameterError
from .cases import (
    MAX_CASES,
    CaseBuilder,
    case_key,
    case_keys,
    case_parameters,
    case_scenario,
    describe,
    dimension_name,
)
from .cluster import checked_start_method, checked_workers, connect, heap_frozen, quiet_distributed
from .dataset import assemble, open_study, stored_spec, study_frame, write_dataset
from .signals import SignalSpec, write_signals
from .spec import SweepSpec
from .stage import SignalStage
from .store import CaseStore, record_check, valid_record
from .tasks import batch_task, compute, kernel_task, plan_batches

__all__ = [
    "MAX_CASES", "CaseStore", "SweepReport", "assemble", "batch_task", "case_key", "case_parameters",
    "case_scenario", "dimension_name", "kernel_task", "open_study", "plan_batches", "record_check", "run_sweep",
    "study_frame", "valid_record", "write_dataset",
]  # fmt: skip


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
    committing: Callable[[], None] | None = None,
    signals: SignalSpec | None = None,
    rail_metrics: bool = False,
) -> SweepReport:
    """Run (or finish) the study; see the module docstring for the contract. ``committing`` is called once
    the study is written, just before it is renamed into place: the command line ignores Ctrl-C from
    there on, so that a study file on disk always means a finished command (exit 0). With ``signals``, each
    case's signals go into ``<out>.signals.zarr`` too (:mod:`wheelflat.study.signals`); with ``rail_metrics``,
    the cases run with their series and the study's rail variables (the rail's bending moment, rail-seat load
    and stresses under the wheels) are made, NaN otherwise; a case stored without them is run again."""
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
    builder = CaseBuilder(spec)
    params: list[Scenario] = []
    for c in cases:  # every case is checked here, before any work is sent out
        try:
            p = builder.scenario(c)
            compile_system(p, s)  # checks the settings against the case
            if signals is not None:
                signals.check(p, s)
        except ParameterError as e:
            raise ParameterError(f"case {describe(c)}: {e}") from None
        params.append(p)
    keys = case_keys(params, s)
    steps = sum(window_steps(p.wagon, p.speed, s) for p in params)
    seconds = run_seconds(steps) / (n_workers or 1)
    if seconds > LONG_RUN and not quiet:
        on = f"{n_workers} worker{'s' * (n_workers != 1)}" if n_workers else "one worker (divide by their number)"
        print(f"sweep: {len(cases):,} cases, {steps:.3g} time steps: about {duration(seconds)} on {on}, "
              f"at {steps_per_second() / 1e6:g} M steps/s each", file=sys.stderr)  # fmt: skip
    store = CaseStore(out)
    done = store.load({k: p.wagon.wheels for k, p in zip(keys, params, strict=True)})
    if store.bad:
        warnings.warn(
            f"{store.path}: {store.bad} lines are not valid records of finished cases and were skipped; "
            "their cases are computed again",
            stacklevel=2,
        )
    stage = None if signals is None else SignalStage(out, signals)

    def needed(k: str) -> bool:
        if k not in done or (stage is not None and not stage.has(k)):
            return True
        return rail_metrics and done[k]["rail_bending_moment_max_N_m"] is None

    todo = [i for i, k in enumerate(keys) if needed(k)]
    reused = len(cases) - len(todo)
    # every case may be done, but not their store: it is then written anew from the staged signals
    unstored = signals is not None and not _signals_stored(out.with_suffix(".signals.zarr"), signals, spec)
    if out.exists() and not force:
        stored = stored_spec(out)  # the file is opened and read, not trusted for being there
        if stored != json.loads(json.dumps(spec.to_dict())):
            raise ParameterError(f"--out {out} holds another study than the one asked for; add --force to replace it")
        lost = [i for i in todo if keys[i] not in done]  # (one lacking only its signals or rail is run again)
        if lost:
            raise ParameterError(
                f"--out {out} exists but {len(lost)} of its cases are not in {store.path} (deleted, or made by another "
                "wheelflat version); add --force to recompute them"
            )
    if out.exists() and not force and not todo and not unstored:
        files = [str(out)] + [str(out.with_suffix(".signals.zarr"))] * (signals is not None)
        csv_path = out.with_suffix(".csv")
        if csv and not csv_path.exists():  # the study is done; the CSV asked for on this run is written
            ds = open_study(out)
            try:
                df = study_frame(ds.load())
            finally:
                ds.close()
            write_atomic_many([(csv_path, lambda p: df.to_csv(p, float_format="%.9g"))], committing=committing)
            files.append(str(csv_path))
        return SweepReport(len(cases), 0, reused, time.perf_counter() - t0, files)
    with interrupts_checked() as check, heap_frozen(), quiet_distributed():
        if todo:
            open_client = functools.partial(connect, workers, scheduler, start_method)
            compute(todo, keys, params, s, store, open_client, batch_size, quiet, reused, len(cases), check,
                     wait_for_workers, stage, rail_metrics)  # fmt: skip
            done = store.done
        missing = [k for k in keys if k not in done]
        if missing:  # pragma: no cover - every future was awaited
            raise RuntimeError(f"{len(missing)} cases have no result")
        ds = assemble(spec, keys, done)
        check()
        files = [str(out)] + [str(out.with_suffix(".csv"))] * csv
        if stage is not None:
            wheels = max(p.wagon.wheels for p in params)
            dims = [dimension_name(a) for a in spec.axes]
            files.append(str(write_signals(ds, dims, stage.spec, keys, stage, out, wheels)))
            check()

        def commit() -> None:
            if committing is not None:
                committing()
            check()  # a Ctrl-C that Python dropped before the commit still stops it

        write_dataset(ds, out, csv=csv, committing=commit)
    return SweepReport(len(cases), len(todo), reused, time.perf_counter() - t0, files)


def _signals_stored(path: Path, signals: SignalSpec, spec: SweepSpec) -> bool:
    """Whether ``path`` is a signal store of this study with these signals, read whole."""
    if not path.exists():  # (before xarray's import, half a second a new study need not wait for)
        return False
    import xarray as xr

    try:
        with xr.open_zarr(path) as ds:
            ds.load()
            same = json.loads(ds.attrs["signals_json"]) == signals.to_dict()
            return bool(same and json.loads(ds.attrs["sweep_spec_json"]) == json.loads(json.dumps(spec.to_dict())))
    except Exception:  # not a store, or not ours: written anew
        return False

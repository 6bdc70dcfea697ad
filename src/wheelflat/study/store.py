"""The journal of a study: finished cases, one checked JSON line each, beside the study's output.

A rerun reads it and computes only the cases it lacks; a line that is not a record as :meth:`CaseStore.append`
writes it (torn, edited, of another version) is skipped and its case computed again: the journal makes a study
faster, never different.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .._util.io import write_error
from ..model.metrics import METRICS, STUDY_WHEEL_METRICS

#: the metrics every stored case must have (a store written by another version may lack some)
STORED_METRICS = {key for key, m in METRICS.items() if m.variable is not None}


#: metrics that are None where the window holds no complete impact, or the wagon no pitch (the quarter wagon),
#: or the study no series
OPTIONAL_METRICS = {key for key in STORED_METRICS if "_impact" in key} | {"carbody_pitch_acceleration_max_rad_s2"}
#: the metrics made of a run's series: None in a study's record but with --rail-metrics (or for a track without
#: section moduli, its stresses)
SERIES_METRICS = {key for key in STORED_METRICS if METRICS[key].accumulates == "series"}
OPTIONAL_METRICS |= SERIES_METRICS
#: the metrics every wheel of a record of several has
WHEEL_KEYS = set(STUDY_WHEEL_METRICS)


def record_check(key: str, metrics: dict[str, Any]) -> str:
    """Digest of one journal record, stored with it, so that an edited number is not taken for a result."""
    return hashlib.sha256(json.dumps([key, metrics], sort_keys=True).encode()).hexdigest()[:16]


def valid_record(line: str) -> tuple[str, dict[str, Any]] | None:
    """(key, metrics) of a journal line, or None unless it is a record as :meth:`CaseStore.append` writes it:
    a 32-digit key, exactly the stored metrics with their types (finite numbers; None only for per-impact
    values), for a wagon of several wheels ``wheels``, a list of each wheel's :data:`STUDY_WHEEL_METRICS` checked
    alike, and the digest of all."""
    try:
        rec = json.loads(line)
    except (json.JSONDecodeError, RecursionError):
        return None
    if not isinstance(rec, dict) or set(rec) != {"key", "metrics", "check"}:
        return None
    key, metrics = rec["key"], rec["metrics"]
    if not (isinstance(key, str) and len(key) == 32 and isinstance(metrics, dict)):
        return None
    wheels = metrics.get("wheels", [])
    if metrics.keys() - {"wheels"} != STORED_METRICS or not _valid_values(metrics, STORED_METRICS):
        return None
    if not isinstance(wheels, list) or len(wheels) == 1 or not all(_wheel(w) for w in wheels):
        return None
    if rec["check"] != record_check(key, metrics):
        return None
    return key, metrics


def _wheel(metrics: Any) -> bool:
    return isinstance(metrics, dict) and metrics.keys() == WHEEL_KEYS and _valid_values(metrics, WHEEL_KEYS)


def _valid_values(metrics: dict[str, Any], names: set[str]) -> bool:
    """Whether each of ``names`` in ``metrics`` has its metric's type (finite numbers; None only for the
    :data:`OPTIONAL_METRICS`)."""
    for name in names:
        value = metrics[name]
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
            return False
    return True


def wheels_of(metrics: dict[str, Any]) -> int:
    """The number of wheels a journal record holds metrics of (1: the wagon's are its one wheel's)."""
    return len(metrics.get("wheels", [None]))


def _completed(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any] | None:
    """The record of two of one case where one has the metrics of the series the other lacks (None), and they
    agree on everything else; None where they disagree."""
    if {k: v for k, v in a.items() if k not in SERIES_METRICS} != {
        k: v for k, v in b.items() if k not in SERIES_METRICS
    }:
        return None
    for k in SERIES_METRICS:
        if a[k] is not None and b[k] is not None and a[k] != b[k]:
            return None
    return a | {k: b[k] for k in SERIES_METRICS if a[k] is None}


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

    def load(self, wheels: Mapping[str, int] | None = None) -> dict[str, dict[str, Any]]:
        """Finished cases by key, read from the file and checked line by line (:func:`valid_record`).

        A line that is not a valid record (torn by a killed writer, edited, of another version, or, where
        ``wheels`` gives the number of wheels of a case's wagon, holding another number of wheels' metrics) is
        skipped and counted in :attr:`bad`, and so are two records of one case that disagree: their cases are
        computed again. A record that has the rail's metrics (``sweep --rail-metrics``) completes one of the same
        case without them, the same otherwise. The journal makes a study faster, never different.
        """
        done: dict[str, dict[str, Any]] = {}
        conflicting: set[str] = set()
        self.bad = 0
        if self.path.exists():
            with self.path.open(errors="replace") as f:
                for line in f:
                    rec = valid_record(line)
                    if rec is not None and wheels is not None and rec[0] in wheels:
                        if wheels[rec[0]] != wheels_of(rec[1]):
                            rec = None  # not the metrics of as many wheels as the case's wagon has
                    if rec is None:
                        self.bad += 1
                    elif rec[0] in done and done[rec[0]] != rec[1]:
                        merged = _completed(done[rec[0]], rec[1])
                        if merged is None:
                            conflicting.add(rec[0])
                            self.bad += 1
                        else:
                            done[rec[0]] = merged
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
        for key, metrics in records:  # a record without the rail's metrics keeps those stored of its case
            old = self.done.get(key)
            merged = None if old is None else _completed(metrics, old)
            self.done[key] = metrics if merged is None else merged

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

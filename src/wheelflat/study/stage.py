"""A signal study's finished cases' signals, kept on disk until its store is written, so that it resumes (issue 16,
item 4): one ``.npz`` per batch of cases in ``<study>.signals.d/`` (a file per case cost the study's process a
millisecond each to write and another to read back, beside workers that make a case in a few).

A file holds its cases' keys, the signals' settings (JSON), each signal's values of all its cases end to end
(float32), each case's shapes, and the digest of all of it. It is written to a temporary name and renamed (a file
there is whole), and read whole and checked: a file that does not load, lacks a part, or whose digest is not its
content's is not used, and its cases are computed again, with a warning; a file of other signal settings is
another study's and is left alone.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Generic, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from ..params.parameters import EnvironmentFault


class StagedSignals(Protocol):
    """What the stage needs of a study's signals (a :class:`wheelflat.study.signals.SignalSpec`)."""

    @property
    def variables(self) -> list[str]:
        """The store's variables of the signals, sorted."""
        ...

    def to_dict(self) -> dict[str, Any]:
        """The signals' settings, as plain data."""
        ...


#: the signals of the cases staged in this run that are also kept in memory, for the store [bytes]; past it they
#: are read back from their files
KEPT_BYTES = 512 << 20


def _digest(arrays: dict[str, NDArray]) -> str:
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


Spec = TypeVar("Spec", bound=StagedSignals)


class SignalStage(Generic[Spec]):
    """The finished cases' signals in ``<study>.signals.d/`` (module docstring), for the signals ``spec``."""

    def __init__(self, out: Path, spec: Spec) -> None:
        self.spec = spec
        self.dir = out.with_suffix(".signals.d")
        self.bad = 0  # files that did not check
        self.variables = spec.variables
        self._settings = json.dumps(spec.to_dict(), sort_keys=True)
        self._index: dict[str, tuple[Path, int]] | None = None
        self._shapes: dict[str, dict[str, tuple[int, int]]] = {}
        self._kept: dict[str, dict[str, NDArray]] = {}  # this run's cases, while they fit in KEPT_BYTES
        self._kept_bytes = 0

    def put(self, records: list[tuple[str, dict[str, NDArray]]]) -> None:
        """Keep the signals of a batch of cases ``(case key, {variable: values[channel, sample]})``, in one file."""
        keys = [k for k, _ in records]
        if not keys:
            return
        self._indexed()  # the files there before this one, once (a new study's folder is empty)
        cases = [{v: np.asarray(a[v], dtype=np.float32) for v in self.variables} for _, a in records]
        arrays: dict[str, NDArray] = {"keys": np.array(keys), "settings": np.array(self._settings),
                                      "shapes": self._shapes_of(cases)}  # fmt: skip
        for v in self.variables:
            arrays[v] = np.concatenate([case[v].ravel() for case in cases])
        name = hashlib.sha256(json.dumps([keys, self._settings]).encode()).hexdigest()[:32]
        self.dir.mkdir(parents=True, exist_ok=True)
        final = self.dir / f"{name}.npz"
        tmp = final.with_name(f".{final.stem}.{os.getpid()}.tmp.npz")
        np.savez(tmp, digest=np.array(_digest(arrays)), **arrays)  # type: ignore[arg-type]
        os.replace(tmp, final)
        self._add(final, keys, arrays["shapes"])
        size = sum(arrays[v].nbytes for v in self.variables)
        if self._kept_bytes + size <= KEPT_BYTES:  # read back from memory, not from the file, for the store
            self._kept_bytes += size
            self._kept.update(zip(keys, cases, strict=True))

    def has(self, case_key: str) -> bool:
        """Whether the case's signals are kept, in a file that checks."""
        return case_key in self._indexed()

    def shapes(self, case_key: str) -> dict[str, tuple[int, int]]:
        """The shapes of a kept case's signals, ``{variable: (channels, samples)}``."""
        self._indexed()
        return self._shapes[case_key]

    def read(self, case_keys: list[str]) -> Iterator[tuple[str, dict[str, NDArray]]]:
        """The kept signals of ``case_keys``: those staged by this stage from memory (up to :data:`KEPT_BYTES`),
        the others from their files, each read once; a file that changed since it was checked is an
        EnvironmentFault (something else writes there)."""
        index = self._indexed()
        files: dict[Path, list[str]] = {}
        for k in case_keys:
            if k in self._kept:
                yield k, self._kept[k]
            else:
                files.setdefault(index[k][0], []).append(k)
        for path, wanted in files.items():
            cases = self._load(path)
            if cases is None:
                raise EnvironmentFault(f"{path} changed while the study ran: run the same command again")
            for k in wanted:
                yield k, cases[index[k][1]][1]

    def _indexed(self) -> dict[str, tuple[Path, int]]:
        """Each kept case's file and place in it, from every file that checks (read once)."""
        if self._index is None:
            self._index = {}
            for path in sorted(self.dir.glob("*.npz")) if self.dir.is_dir() else []:
                cases = self._load(path)
                if cases is not None:
                    self._add(path, [k for k, _ in cases], self._shapes_of([a for _, a in cases]))
        return self._index

    def _shapes_of(self, cases: list[dict[str, NDArray]]) -> NDArray:
        """``shapes[case, variable] = (channels, samples)``, the variables in :attr:`variables`' order."""
        return np.array([[case[v].shape for v in self.variables] for case in cases], dtype=np.int64)

    def _add(self, path: Path, keys: list[str], shapes: NDArray) -> None:
        """Index the cases ``keys`` of the file ``path`` with their shapes (:meth:`_shapes_of`)."""
        assert self._index is not None
        for i, k in enumerate(keys):
            self._index.setdefault(k, (path, i))
            pairs = zip(self.variables, shapes[i], strict=True)
            self._shapes.setdefault(k, {v: (int(s[0]), int(s[1])) for v, s in pairs})

    def _load(self, path: Path) -> list[tuple[str, dict[str, NDArray]]] | None:
        """A file's cases, or None where it is not whole and ours (counted in ``bad``) or holds other signal
        settings' (not counted)."""
        try:
            with np.load(path, allow_pickle=False) as f:
                stored = {k: f[k] for k in f.files}
        except Exception:  # torn, truncated, not an npz
            stored = {}
        if "settings" in stored and str(stored["settings"]) != self._settings:
            return None  # another study's signals, or this one's with other settings
        parts = {"keys", "settings", "shapes", "digest", *self.variables}
        if set(stored) != parts or str(stored.pop("digest")) != _digest(stored):
            self.bad += 1
            return None
        keys, shapes = [str(k) for k in stored["keys"]], stored["shapes"]
        if shapes.shape != (len(keys), len(self.variables), 2):
            self.bad += 1
            return None
        cases: list[tuple[str, dict[str, NDArray]]] = [(k, {}) for k in keys]
        for j, v in enumerate(self.variables):
            sizes = shapes[:, j, 0] * shapes[:, j, 1]
            if stored[v].shape != (int(sizes.sum()),):
                self.bad += 1
                return None
            for i, part in enumerate(np.split(stored[v], np.cumsum(sizes)[:-1])):
                cases[i][1][v] = part.reshape(int(shapes[i, j, 0]), int(shapes[i, j, 1]))
        return cases

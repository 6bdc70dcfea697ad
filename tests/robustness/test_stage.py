"""A signal study's staged signals (study.stage): what is kept comes back the same, and a file that is not whole,
not ours or of an older layout is found, not used (its cases are computed again) and counted."""

from __future__ import annotations

import numpy as np
import pytest

from wheelflat.params.parameters import EnvironmentFault
from wheelflat.study.signals import SignalSpec
from wheelflat.study.stage import SignalStage

SPEC = SignalSpec(("contact_force", "wild"), wild_first_crib=-0.6)


def _records(seed: int, cases: int, samples: int) -> list:
    rng = np.random.default_rng(seed)
    return [(f"case{seed}-{i}", {"contact_force": rng.normal(size=(2, samples)).astype(np.float32),
                                 "wild_reading": rng.normal(size=(4, samples)).astype(np.float32)})
            for i in range(cases)]  # fmt: skip


@pytest.mark.parametrize("in_memory", [True, False])
def test_kept_signals_come_back_the_same_from_a_new_stage(tmp_path, monkeypatch, in_memory):
    """Two batches (of other lengths), read back by the stage that wrote them (from memory, or from the files
    where they do not fit) and by a fresh one (a resumed study's), bit for bit, with their shapes; a case not
    kept is not had."""
    if not in_memory:
        monkeypatch.setattr("wheelflat.study.stage.KEPT_BYTES", 0)
    first, second = _records(1, 3, 50), _records(2, 2, 80)
    stage = SignalStage(tmp_path / "s.nc", SPEC)
    stage.put(first)
    assert not stage.has("case2-0")
    stage.put(second)
    assert bool(stage._kept) == in_memory
    for s in (stage, SignalStage(tmp_path / "s.nc", SPEC)):
        keys = [k for k, _ in first + second]
        assert all(s.has(k) for k in keys) and not s.has("other")
        assert s.shapes("case2-1") == {"contact_force": (2, 80), "wild_reading": (4, 80)}
        back = dict(s.read(keys[::-1]))
        for k, arrays in first + second:
            assert back[k].keys() == arrays.keys()
            for v in arrays:
                np.testing.assert_array_equal(back[k][v], arrays[v])
        assert s.bad == 0


def test_a_damaged_an_old_and_another_studys_file_are_not_used(tmp_path):
    """A truncated file, one of the old layout (a case per file, without keys or settings) and one whose digest
    is not its content's are each counted bad and their cases not had; a file of other signal settings is
    another study's: not had, not counted."""
    out = tmp_path / "s.nc"
    SignalStage(out, SPEC).put(_records(1, 2, 40))
    SignalStage(out, SPEC).put(_records(2, 2, 40))
    SignalStage(out, SignalSpec(("contact_force", "wild"), rate_hz=5e3, wild_first_crib=-0.6)).put(_records(3, 1, 40))
    files = {p: p.read_bytes() for p in (tmp_path / "s.signals.d").glob("*.npz")}
    assert len(files) == 3
    stage = SignalStage(out, SPEC)
    assert stage.has("case1-0") and stage.has("case2-1") and not stage.has("case3-0") and stage.bad == 0
    first = next(p for p in files if "case1-0" in str(np.load(p)["keys"]))
    first.write_bytes(files[first][:-100])
    np.savez(tmp_path / "s.signals.d" / "old.npz", _digest=np.array("x"), contact_force=np.zeros((1, 4)))
    stage = SignalStage(out, SPEC)
    assert not stage.has("case1-0") and stage.has("case2-0") and stage.bad == 2
    second = next(p for p in files if p != first and "case2-0" in str(np.load(p)["keys"]))
    with np.load(second) as f:
        stored = {k: f[k] for k in f.files}
    stored["wild_reading"] = stored["wild_reading"] + np.float32(1.0)  # the digest left as it was
    np.savez(tmp_path / "s.signals.d" / "changed.npz", **stored)
    stage = SignalStage(out, SPEC)
    assert stage.has("case2-0") and stage.bad == 3  # the unchanged file still serves


def test_a_file_changed_after_it_was_checked_is_said_plainly(tmp_path):
    SignalStage(tmp_path / "s.nc", SPEC).put(_records(1, 2, 30))
    stage = SignalStage(tmp_path / "s.nc", SPEC)  # a resumed study's: its cases are in the files alone
    assert stage.has("case1-0")
    (path,) = (tmp_path / "s.signals.d").glob("*.npz")
    path.write_bytes(path.read_bytes()[:-50])
    with pytest.raises(EnvironmentFault, match="changed while the study ran"):
        list(stage.read(["case1-0"]))

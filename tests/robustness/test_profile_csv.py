"""A measured profile that is not a wheel is refused in one line naming what and where (issue 14, bad input);
the command line says it with exit 2 and writes nothing."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from wheelflat import ParameterError
from wheelflat.inputs.profile_csv import read_profile
from wheelflat.model.scenario import Scenario

R = 0.5


def body(angles_deg, depths_mm, header="angle [deg], depth [mm]") -> str:
    rows = (f"{float(a)!r}, {float(d)!r}" for a, d in zip(angles_deg, depths_mm, strict=True))
    return header + "\n" + "\n".join(rows) + "\n"


def good() -> tuple[np.ndarray, np.ndarray]:
    a = np.arange(360) * 1.0
    d = np.where(np.abs(a - 180) < 4, 0.2 * (1 + np.cos(np.pi * (a - 180) / 4)) / 2, 0.0)
    return a, d


CASES = {
    "not closed": (lambda a, d: (a[:300], d[:300]), "not closed around the wheel"),
    "not monotonic": (lambda a, d: (np.r_[a[:10], a[8], a[11:]], np.r_[d[:10], d[8], d[11:]]), "not increasing"),
    "absurd depth": (lambda a, d: (a, d * 100), r"must lie in \[0, 5\] mm"),
    "negative depth": (lambda a, d: (a, d - 0.01), r"must lie in \[0, 5\] mm"),
    "starts on a defect": (lambda a, d: (a, np.r_[0.1, d[1:]]), "depth at 0 deg"),
    "past a full turn": (lambda a, d: (np.r_[a, 361.0], np.r_[d, 0.0]), "below 360 deg"),
    "a jump": (lambda a, d: (a, np.where(a == 90, 5.0, d)), "a jump of"),  # 5 mm over 8.7 mm of tread
}


@pytest.mark.parametrize("name", list(CASES))
def test_a_bad_profile_is_refused_in_one_line(tmp_path, name):
    change, needle = CASES[name]
    f = tmp_path / "p.csv"
    f.write_text(body(*change(*good())))
    with pytest.raises(ParameterError, match=needle) as e:
        Scenario.build(flat=read_profile(f, R))
    assert "\n" not in str(e.value)


@pytest.mark.parametrize(
    "text, needle",
    [
        ("angle, depth\n0, 0\n", "is not 'NAME \\[UNIT\\]'"),
        ("angle [grad], depth [mm]\n0, 0\n", "'angle \\[grad\\]' is not 'angle \\[deg\\|rad\\]' or 'position"),
        ("angle [deg], depth [inch]\n0, 0\n", "'depth \\[inch\\]' is not 'depth \\[mm\\|um"),
        ("angle [deg], depth [mm]\n0, zero\n", "sample 1, '0, zero', is not two numbers"),
        ("angle [deg], depth [mm], x [m]\n0, 0, 0\n", "a header of two columns"),
    ],
)
def test_a_file_that_is_not_a_profile_is_refused(tmp_path, text, needle):
    f = tmp_path / "p.csv"
    f.write_text(text)
    with pytest.raises(ParameterError, match=needle):
        read_profile(f, R)


def test_a_missing_file_is_said_plainly(tmp_path):
    with pytest.raises(ParameterError, match="no such file"):
        read_profile(tmp_path / "nope.csv", R)


def test_the_cli_refuses_a_bad_profile_with_exit_2_and_writes_nothing(tmp_path):
    f = tmp_path / "p.csv"
    a, d = good()
    f.write_text(body(a[:300], d[:300]))
    out = tmp_path / "out"
    p = subprocess.run([sys.executable, "-m", "wheelflat", "run", "--flat-profile", str(f), "--out", str(out)],
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert p.returncode == 2
    assert p.stderr.count("\n") == 1 and "not closed around the wheel" in p.stderr
    assert "Traceback" not in p.stderr and not out.exists()

"""The seed paper's claims table (wheelflat.paper.claims), judged on the runs of `wheelflat reproduce`.

Each claim's verdict on the paper's settings must be what the table says wheelflat finds (``expected``):
reproduced where it says so, and different where it says so (the deep-flat peaks, the empty wagon's printed
kH, the dynamic force at low speed, the empty wagon's acceleration at 10 km/h; summary.md says why). A model
change that turns a verdict fails here until the table, and with it summary.md, is changed to say so.
"""

from __future__ import annotations

import re

import pytest

from wheelflat import SolverSettings
from wheelflat.paper.claims import CLAIMS, PAPER, summary, verdict
from wheelflat.paper.reproduce import gather


@pytest.fixture(scope="module")
def evidence():
    return gather(SolverSettings(), workers=1, solver="fast")


@pytest.mark.slow
@pytest.mark.parametrize("claim", CLAIMS, ids=[c.title for c in CLAIMS])
def test_claim(claim, evidence):
    assert claim.holds(evidence) == claim.expected, (claim.title, claim.ours(evidence), claim.rule)


@pytest.mark.slow
def test_summary_is_the_table_and_its_prose_is_computed(evidence):
    text = summary(evidence)
    table = text.split("## Where we differ and why")[0]
    rows = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith("| paper's")]
    assert len(rows) == len(CLAIMS)
    for row in rows:  # five cells each: a '|' in a cell's text (max |elastic|) is escaped, not a cell's end
        assert len(re.split(r"(?<!\\)\|", row)) == 7, row
    for claim, row in zip(CLAIMS, rows, strict=True):
        assert row.startswith(f"| {claim.title} | {claim.paper} | ")
        assert f"| {verdict(claim, evidence)} ({claim.rule}) |" in row
    # the prose's numbers come from the runs: the linear peaks of Fig. 7b-c, rounded as written there
    prose = text.split("## Where we differ and why")[1]
    for key in ("e04", "e06", "e04h", "e06h"):
        assert f"{evidence.m(key)['contact_force_max_N'] / 1e3:.0f} kN" in prose
    # and the paper's printed numbers come from PAPER, not from the prose
    assert f"{PAPER['peak_e04_kN']:.0f} kN and {PAPER['peak_e06_kN']:.0f} kN" in prose
    assert re.search(r"Mc = \d+ kg\)", prose)
    # the paper's flats through the wheel-centre path (issue 14): every number from the runs
    section = text.split("## The paper's flats through the wheel-centre path")[1]
    for k in (2, 4, 6):
        raw, traj = evidence.m(f"e0{k}")["contact_force_max_N"], evidence.m(f"e0{k}t")["contact_force_max_N"]
        assert f"| {raw / 1e3:.1f} kN | {traj / 1e3:.1f} kN | {traj / raw:.3f} |" in section
    assert "for e below 0.36 mm on this wheel" in section  # 2 l^2 / (pi^2 R), l = 30 mm, R = 0.5 m

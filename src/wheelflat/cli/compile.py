"""``wheelflat compile``: build every compiled time loop ahead (numba's disk cache), for a machine set up once."""

from __future__ import annotations

import sys
import time

from .app import app

#: the runs that compile every loop a command can take: the quarter wagon (its own loop), the two-axle and the
#: bogie wagon (the loops generated for their layouts), each with both contact laws and every flat input, and the
#: fixed points' and detector's readers
COMPILE_RUNS = (
    ("the quarter wagon's loop", {"wagon": "esx-loaded"}),
    ("the quarter wagon's loop, Hertz contact and the wheel centre's path",
     {"wagon": "esx-loaded", "contact": "hertz", "flat": "new"}),
    ("the two-axle wagon's loop", {"wagon": "esx-empty-two-axle"}),
    ("the two-axle wagon's loop, Hertz contact and the wheel centre's path",
     {"wagon": "esx-empty-two-axle", "contact": "hertz", "flat": "new"}),
    ("the bogie wagon's loop", {"wagon": "y25-empty"}),
    ("the bogie wagon's loop, Hertz contact and the wheel centre's path",
     {"wagon": "y25-empty", "contact": "hertz", "flat": "new"}),
)  # fmt: skip


@app.command(name="compile")
def compile_loops() -> None:
    """Compile every time loop ahead into numba's disk cache (5 s to a minute each, once per machine and
    wheelflat version); later runs load them in well under a second."""
    from .._util.jit import cache_folder
    from ..api import simulate
    from ..params.parameters import Flat, NewFlat
    from ..solve.fast import warm_up

    print(f"compiling into {cache_folder()}", file=sys.stderr)
    start = time.perf_counter()
    warm_up()
    for what, kw in COMPILE_RUNS:
        t0 = time.perf_counter()
        flat = NewFlat() if kw.get("flat") == "new" else Flat()
        for metrics_only in (True, False):
            simulate(wagon=kw["wagon"], contact=kw.get("contact", "linear"), flat=flat, speed_kmh=60,
                               revolutions=0.6, metrics_only=metrics_only)  # fmt: skip
        print(f"  {what}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    print(f"done in {time.perf_counter() - start:.1f} s", file=sys.stderr)

"""``wheelflat compile``: build every compiled time loop ahead (numba's disk cache), for a machine set up once."""

from __future__ import annotations

import sys
import time

from .app import app

#: the runs that compile every loop a command can take: the quarter wagon (its own loop), the two-axle wagon (the
#: loop generated for its layout), each with both contact laws and every flat input, and the fixed points' and
#: detector's readers
COMPILE_RUNS = (
    ("the quarter wagon's loop", {"wagon": "esx-loaded"}),
    ("the quarter wagon's loop, Hertz contact and the wheel centre's path",
     {"wagon": "esx-loaded", "contact": "hertz", "flat": "new"}),
    ("the two-axle wagon's loop", {"wagon": "esx-empty-two-axle"}),
    ("the two-axle wagon's loop, Hertz contact and the wheel centre's path",
     {"wagon": "esx-empty-two-axle", "contact": "hertz", "flat": "new"}),
)  # fmt: skip
#: the wagons whose generated loop is compiled on a rigid rail's memory (their loop's text is their layout's: the
#: track's numbers are its arguments), so that no track kernel is fitted for it (a bogie wagon's sixteen pairs)
LAYOUT_ONLY = (("the bogie wagon's loop", "y25-empty"),)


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
    for what, wagon in LAYOUT_ONLY:
        t0 = time.perf_counter()
        _compile_layout(wagon)
        print(f"  {what}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    print(f"done in {time.perf_counter() - start:.1f} s", file=sys.stderr)


def _compile_layout(wagon: str) -> None:
    """Compile the loop generated for ``wagon``'s layout: a short march on a rigid rail's memory (each wheel's
    instantaneous compliance only), the same compiled loop every track's march takes."""
    import numpy as np

    from ..model.scenario import Scenario
    from ..model.system import compile_system
    from ..params.parameters import SolverSettings
    from ..solve.fast import march_fast
    from ..track.memory import TrackMemory

    system = compile_system(Scenario.build(wagon=wagon, speed_kmh=60), SolverSettings(revolutions=0.6))
    nw = system.vehicle.n_wheels
    near = np.zeros((nw, nw, 2))
    near[range(nw), range(nw), 0] = 1e-9  # a stiff point compliance [m/N]: the wheels on a near-rigid rail
    empty = np.zeros((nw, nw, 0), dtype=np.complex128)
    march_fast(system, TrackMemory(near, empty, empty), keep_series=False)

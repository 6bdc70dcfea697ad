"""The quarter wagon on its own loop against the loop the template generates for its layout (issue 28, item 3).

    python benchmarks/bench_quarter_loop.py [ROUNDS]

The template (:mod:`wheelflat.solve.layout_loop`) writes out the array loop's step for any layout with its
state in scalars; the quarter wagon also has a loop written by hand (:mod:`wheelflat.solve.quarter_loop`). The
hand-written one stays unless the generated one is within 5 % of its speed. Each case is marched metrics-only
on both, by turns in one process (loops compiled and kernels fitted first), best of ROUNDS (default 15): the
loaded wagon at 120 and 10 km/h and the empty one at 60 km/h, linear contact, and the loaded one at 120 km/h
with Hertz contact. Prints each loop's best time, the ratio generated / own, and the largest difference of
their contact forces over the run relative to its peak (round-off: the two sum in another order).
"""

from __future__ import annotations

import sys
import time
import warnings

import numpy as np

from wheelflat.model.scenario import Scenario
from wheelflat.model.system import compile_system
from wheelflat.params.parameters import SolverSettings
from wheelflat.solve.fast import fast_memory, march_fast
from wheelflat.track.kernel import track_kernel

warnings.filterwarnings("ignore")

CASES = [("esx-loaded", 120.0, "linear"), ("esx-loaded", 10.0, "linear"), ("esx-empty", 60.0, "linear"),
         ("esx-loaded", 120.0, "hertz")]  # fmt: skip


def main(rounds: int = 15) -> None:
    print(f"{'case':34s} {'own loop':>10s} {'generated':>10s} {'ratio':>6s} {'max |dQ| / Q_max':>17s}")
    for wagon, kmh, law in CASES:
        scenario = Scenario.build(wagon=wagon, speed_kmh=kmh, contact=law)
        system = compile_system(scenario, SolverSettings())
        memory = fast_memory(system, track_kernel(scenario.track, scenario.speed, system.settings))
        own, gen = march_fast(system, memory), march_fast(system, memory, generated=True)  # compiled, series
        diff = float(np.max(np.abs(own["Q"] - gen["Q"])) / np.max(np.abs(own["Q"])))
        best = {False: np.inf, True: np.inf}
        for _ in range(rounds):
            for generated in (False, True):
                t0 = time.perf_counter()
                march_fast(system, memory, keep_series=False, generated=generated)
                best[generated] = min(best[generated], time.perf_counter() - t0)
        name = f"{wagon}, {kmh:g} km/h, {law} ({system.steps} steps)"
        print(f"{name:34s} {best[False] * 1e3:8.2f} ms {best[True] * 1e3:8.2f} ms {best[True] / best[False]:6.3f} "
              f"{diff:17.1e}")  # fmt: skip


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15)

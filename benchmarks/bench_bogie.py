"""The bogie wagon on the fast solver: time steps per second against the quarter and the two-axle wagon (issue 32).

    python benchmarks/bench_bogie.py

A 0.6 mm flat at 60 km/h over 2 revolutions, metrics only, on the seed's ballasted track: the empty Esx quarter
wagon (its own loop), the empty two-axle Esx and the empty Y25 bogie wagon (four wheels, four friction elements,
16 point and cross kernels in one memory, the secondary springs), each on the loop generated for its layout (what
march_fast runs) and the bogie wagon again on the array loop (any_layout=True), in one process, loops compiled and
kernels fitted first, run by turns, best of 15. Prints steps per second of each and the ratios; the issue's target
is 1 M steps/s of the whole bogie wagon on one core.
"""

from __future__ import annotations

import functools
import warnings

from turns import best_by_turns  # benchmarks/turns.py, beside this script

from wheelflat import presets
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import compile_system
from wheelflat.params.parameters import Contact, Flat, SolverSettings
from wheelflat.solve.fast import fast_memory, march_fast
from wheelflat.track.kernel import track_kernel

warnings.filterwarnings("ignore")


def main(rounds: int = 15) -> None:
    s = SolverSettings(revolutions=2.0)
    track = presets.track("ballasted-concrete")
    cases = []
    for wagon, any_layout in (("esx-empty", False), ("esx-empty-two-axle", False), ("y25-empty", False),
                              ("y25-empty", True)):  # fmt: skip
        system = compile_system(Scenario(presets.wagon(wagon), track, Contact(), Flat(depth=0.6e-3), 60 / 3.6), s)
        memory = fast_memory(system, track_kernel(track, system.speed, s))
        march_fast(system, memory, keep_series=False, any_layout=any_layout)  # compiled or loaded here
        cases.append((wagon, any_layout, system, memory))
    best = best_by_turns([functools.partial(march_fast, system, memory, keep_series=False, any_layout=any_layout)
                          for _, any_layout, system, memory in cases], rounds)  # fmt: skip
    quarter = cases[0][2].steps / best[0]
    for (wagon, any_layout, system, memory), t in zip(cases, best, strict=True):
        loop = "array loop" if any_layout else "its loop"
        rate = system.steps / t
        print(
            f"{wagon:20s} on {loop:10s}: {system.steps} steps in {t * 1e3:6.1f} ms, {rate / 1e6:5.2f} M steps/s "
            f"({quarter / rate:4.1f}x the quarter wagon's time per step); memory terms per pair "
            f"{memory.terms.ravel().tolist()}"
        )


if __name__ == "__main__":
    main()

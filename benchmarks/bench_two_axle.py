"""The two-axle half wagon on the fast solver: time steps per second against the quarter wagon (issue 15).

    python benchmarks/bench_two_axle.py

The empty Esx wagon with a 0.6 mm flat at 60 km/h over 2 revolutions, metrics only: the quarter wagon
(its own loop, fast_quarter) and the two-axle half wagon (the preset esx-empty-two-axle, axles 5.40 m
apart; two wheels, two friction elements, fitted point and cross kernels assembled into one memory, each
wheel's metrics) on the loop generated for its layout (fast_layout, what march_fast runs), and both again on
the array loop (fast_any, any_layout=True), in one process, loops compiled and kernels fitted first, run by
turns, best of 15. Prints steps per second of each and their ratios.
"""

from __future__ import annotations

import time
import warnings

from wheelflat import presets
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import System, compile_system
from wheelflat.params.parameters import Contact, Flat, SolverSettings
from wheelflat.solve.fast import fast_memory, march_fast
from wheelflat.track.kernel import track_kernel
from wheelflat.track.memory import TrackMemory

warnings.filterwarnings("ignore")


def systems() -> tuple[System, TrackMemory, System, TrackMemory]:
    s = SolverSettings(revolutions=2.0)
    track = presets.track("ballasted-concrete")
    out = []
    for wagon in ("esx-empty", "esx-empty-two-axle"):
        system = compile_system(Scenario(presets.wagon(wagon), track, Contact(), Flat(depth=0.6e-3), 60 / 3.6), s)
        out += [system, fast_memory(system, track_kernel(track, system.speed, s))]
    return out[0], out[1], out[2], out[3]


def best_by_turns(cases: list[tuple[System, TrackMemory, bool]], rounds: int = 15) -> list[float]:
    """Best wall times of metrics-only marches of the cases (system, memory, any_layout), run by turns so that
    all see the same machine (a shared VM's speed drifts by tens of per cent within minutes) [s]."""
    for system, memory, any_layout in cases:
        march_fast(system, memory, keep_series=False, any_layout=any_layout)  # compiled or loaded here
    times: list[list[float]] = [[] for _ in cases]
    for _ in range(rounds):
        for (system, memory, any_layout), out in zip(cases, times, strict=True):
            t0 = time.perf_counter()
            march_fast(system, memory, keep_series=False, any_layout=any_layout)
            out.append(time.perf_counter() - t0)
    return [min(t) for t in times]


def main() -> None:
    q, qm, two, tm = systems()
    tq, ta, tt, tta = best_by_turns([(q, qm, False), (q, qm, True), (two, tm, False), (two, tm, True)])
    print(f"steps {q.steps}; two-axle memory per pair: near steps {tm.lengths.tolist()}, terms {tm.terms.tolist()}")
    print(f"quarter wagon:  {q.steps / tq / 1e6:6.2f} M steps/s")
    print(f"quarter wagon on the array loop (fast_any): {q.steps / ta / 1e6:6.2f} M steps/s ({tq / ta:.2f}x)")
    print(f"two-axle wagon: {two.steps / tt / 1e6:6.2f} M steps/s ({tt / tq:.1f}x the quarter wagon's time)")
    print(f"two-axle wagon on the array loop: {two.steps / tta / 1e6:6.2f} M steps/s ({tta / tt:.2f}x the time)")


if __name__ == "__main__":
    main()

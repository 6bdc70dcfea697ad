"""What the track feels at fixed points, against the run itself (issue 16).

    python benchmarks/bench_points.py

The loaded Esx wagon, the default flat, 120 km/h, 2 revolutions, in one process: a run with its series
(`wheelflat.simulate`), then its readings at 1 and at 10 track positions (track_points.point_histories, the
four quantities of `run --at`) at every step, the 10 at every 10th step too (a signal at 10 kHz), and the
same 1 and 10 by the reference that convolves the whole kernels (track_points.reference_histories). The
kernels of the distances are made and split first (their cost is printed apart: made once per track, speed
and dt). By turns, best of 5. Prints each one's time and its ratio to the run's. The issue's aim: ten points
at most 50 % more time per case.
"""

from __future__ import annotations

import time

import numpy as np

import wheelflat
from wheelflat.outputs import points as TP


def main() -> None:
    run = wheelflat.simulate(speed_kmh=120, revolutions=2.0)  # loops compiled, kernel cached
    t0 = time.perf_counter()
    TP.point_histories(run, [0.0])
    print(f"kernels of the distances (4 quantities, made and split once per track, speed, dt): "
          f"{time.perf_counter() - t0:.2f} s")  # fmt: skip
    ten = np.linspace(-1.5, 4.5, 10)
    cases = {
        "1 point": lambda r: TP.point_histories(r, [0.0]),
        "10 points": lambda r: TP.point_histories(r, ten),
        "10 points, every 10th step": lambda r: TP.point_histories(r, ten, every=10),
        "1 point, reference": lambda r: TP.reference_histories(r, [0.0]),
        "10 points, reference": lambda r: TP.reference_histories(r, ten),
    }
    best = {"run": np.inf} | {name: np.inf for name in cases}
    for _ in range(5):
        t = time.perf_counter()
        r = wheelflat.simulate(speed_kmh=120, revolutions=2.0)
        best["run"] = min(best["run"], time.perf_counter() - t)
        for name, case in cases.items():
            t = time.perf_counter()
            case(r)
            best[name] = min(best[name], time.perf_counter() - t)
    for name, seconds in best.items():
        print(f"{name:28s} {seconds * 1e3:9.1f} ms   {seconds / best['run']:8.1f} x the run")


if __name__ == "__main__":
    main()

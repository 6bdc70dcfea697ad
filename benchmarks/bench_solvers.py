"""Benchmark of the fast solver against the reference solver, in one process.

    python benchmarks/bench_solvers.py            # everything (about 3 minutes on 2 cores)
    python benchmarks/bench_solvers.py --quick    # accuracy on the first impact only (0.6 revolution)

Prints: time-loop steps per second, one 120 km/h case, the track kernel for a new speed, a fresh
`wheelflat run` process with a warm disk cache, the 24-case speed sweep (warm and cold kernels), the
ratio reference/fast on the same case, memory against window length, and the agreement figures
(peak and minimum force, slip decisions, contact-loss time) over the paper's cases and the sweep.
Timings are wall-clock medians on this machine; compare ratios, not absolute numbers, across machines.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
import warnings

import numpy as np

import wheelflat
from wheelflat import presets
from wheelflat.params.parameters import Contact, Flat, SolverSettings
from wheelflat.solve.reference import track_green_function, window_steps
from wheelflat.track import kernel as K

warnings.filterwarnings("ignore", message=".*friction_static.*")
SPEEDS = np.arange(10.0, 121.0, 10.0)


def median_time(fn, repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="accuracy on 0.6 revolution instead of 2")
    args = ap.parse_args()
    os.environ.setdefault("WHEELFLAT_CACHE_DIR", tempfile.mkdtemp(prefix="wheelflat-bench-"))
    track = presets.track("ballasted-concrete")
    loaded = presets.wagon("esx-loaded")
    s = SolverSettings()
    print(f"wheelflat {wheelflat.__version__}, dt = {s.dt:g} s, {os.cpu_count()} CPUs\n")

    # time loop throughput (metrics only, kernel cached, compiled)
    print("time loop, metrics only:")
    for law in ("linear", "hertz"):
        for v in (10.0, 120.0):
            kw = dict(speed=v / 3.6, contact=law, metrics_only=True)
            wheelflat.simulate(**kw)
            t = median_time(lambda kw=kw: wheelflat.simulate(**kw))
            n = window_steps(loaded, v / 3.6, s)
            print(f"  {law:6s} {v:5.0f} km/h: {n:7d} steps in {t * 1e3:7.2f} ms = {n / t / 1e6:5.1f} M steps/s")

    # one case with series
    t_fast = median_time(lambda: wheelflat.simulate())
    print(f"\none case, 120 km/h, 2 revolutions, with series: {t_fast * 1e3:.2f} ms")

    # reference on the same case, same process
    G = track_green_function(track, 120 / 3.6, s)
    t_ref = median_time(lambda: wheelflat.simulate(solver="reference", green=G), repeat=2)
    t_green = median_time(lambda: track_green_function(track, 120 / 3.6, s), repeat=2)
    print(f"reference solver, same case: {t_ref:.2f} s (+ {t_green:.2f} s for its Green's function)")
    print(f"ratio reference / fast (time loop, track response reused): {t_ref / t_fast:,.0f}")

    # track kernel for a new speed
    times = []
    for v in (15.0, 55.0, 95.0, 118.0):
        t0 = time.perf_counter()
        K.fit_kernel(track, v / 3.6, s)
        times.append(time.perf_counter() - t0)
    print(f"\ntrack kernel for a new speed: median {statistics.median(times):.3f} s, max {max(times):.3f} s")

    # fresh process, warm disk cache
    cmd = [sys.executable, "-m", "wheelflat", "run"]
    subprocess.run(cmd, capture_output=True, check=True)
    walls = []
    for _ in range(3):
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        walls.append(time.perf_counter() - t0)
    print(f"fresh `wheelflat run` process, warm disk cache: {statistics.median(walls):.2f} s wall")

    # 24-case speed sweep
    def sweep() -> None:
        for wagon in ("esx-loaded", "esx-empty"):
            for v in SPEEDS:
                wheelflat.simulate(wagon=wagon, speed=v / 3.6, metrics_only=True)

    sweep()
    t_warm = median_time(sweep, repeat=3)
    os.environ["WHEELFLAT_CACHE_DIR"] = "off"
    K._cached_kernel.cache_clear()
    t0 = time.perf_counter()
    sweep()
    t_cold = time.perf_counter() - t0
    n_steps = sum(window_steps(loaded, v / 3.6, s) for v in SPEEDS) * 2
    print(f"\n24-case sweep (loaded + empty, 10-120 km/h, e = 0.2 mm, {n_steps:,} steps):")
    print(f"  kernels cached: {t_warm:.3f} s;  12 kernels computed afresh: {t_cold:.2f} s")

    # memory against window length
    print("\npeak Python memory of a metrics-only run (tracemalloc):")
    for rev in (2.0, 20.0):
        tracemalloc.start()
        wheelflat.simulate(revolutions=rev, metrics_only=True)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        print(f"  {rev:4.0f} revolutions: {peak / 1024:8.1f} KiB")

    # agreement
    rev = 0.6 if args.quick else 2.0
    cs = s.replace(revolutions=rev)
    print(f"\nagreement fast vs reference, same dt, {rev:g} revolutions:")
    worst = {"peak": 0.0, "min": 0.0, "loss_steps": 0.0}
    decisions = same = 0
    cases = [("esx-loaded", 120.0, e, law) for e in (0.2, 0.4, 0.6) for law in ("linear", "hertz")]
    cases += [("esx-loaded", 40.0, 0.2, "linear")]
    cases += [(w, v, 0.2, law) for law in ("linear", "hertz") for w in ("esx-loaded", "esx-empty") for v in SPEEDS]
    greens: dict[float, object] = {}
    for wagon, v, e, law in cases:
        if v not in greens:
            greens[v] = track_green_function(track, v / 3.6, cs)
        kw = dict(wagon=wagon, speed=v / 3.6, flat=Flat(depth=e * 1e-3), contact=Contact(law=law), settings=cs)
        a = wheelflat.simulate(solver="reference", green=greens[v], **kw).metrics  # type: ignore[arg-type]
        b = wheelflat.simulate(solver="fast", **kw).metrics
        worst["peak"] = max(worst["peak"], abs(b["contact_force_max_N"] / a["contact_force_max_N"] - 1))
        if a["contact_force_min_N"] > 0:
            worst["min"] = max(worst["min"], abs(b["contact_force_min_N"] / a["contact_force_min_N"] - 1))
        worst["loss_steps"] = max(worst["loss_steps"], abs(b["contact_loss_time_s"] - a["contact_loss_time_s"]) / s.dt)
        decisions += 1
        same += a["suspension_slipped"] == b["suspension_slipped"] and (
            a["stick_to_slip_transitions"] == b["stick_to_slip_transitions"]
        )
    print(
        f"  {len(cases)} cases: largest peak difference {worst['peak']:.2e}, largest minimum difference "
        f"{worst['min']:.2e} (relative), contact-loss time within {worst['loss_steps']:.0f} steps, "
        f"slip decisions and transition counts equal in {same} of {decisions}"
    )


if __name__ == "__main__":
    main()

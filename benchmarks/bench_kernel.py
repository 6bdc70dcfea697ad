"""Benchmark of the track kernel: fitted tail, direct fallback and reference solver, in one process.

    python benchmarks/bench_kernel.py            # about 4 minutes on 2 cores
    python benchmarks/bench_kernel.py --tracks 0 # without the random tracks

Prints: for the preset track at four speeds, the fit's time, terms and errors; one 60 km/h case (two
revolutions, metrics only) marched with the fitted kernel, with the direct weights (the fallback) and by the
reference solver, as ratios to the fitted march; and over random tracks drawn from the plausible ranges (log-
uniform stiffnesses, dampings and sleeper masses, speeds below 0.7 of the critical speed, dt 2-20 us), how many
are fitted and how many take the direct weights. Timings are medians on this machine: compare ratios.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from wheelflat import presets
from wheelflat.params.parameters import Contact, Flat, SolverSettings, Track
from wheelflat.solve.fast import solve_fast
from wheelflat.solve.reference import solve_reference, track_green_function
from wheelflat.track import continuous as T
from wheelflat.track import kernel as K

sys.path.insert(0, str(Path(__file__).parent))  # run as a script or from elsewhere: its sibling
from bench_solvers import median_time  # noqa: E402

warnings.filterwarnings("ignore")


def random_track(rng: np.random.Generator) -> Track:
    def lu(lo: float, hi: float) -> float:
        return float(10 ** rng.uniform(np.log10(lo), np.log10(hi)))

    return Track(rail_modulus=rng.uniform(150e9, 230e9), rail_inertia=lu(1e-6, 1e-4), rail_mass=rng.uniform(20, 120),
                 pad_stiffness=lu(1e6, 1e10), pad_damping=lu(1e3, 1e7), sleeper_mass=lu(1, 2000),
                 ballast_stiffness=lu(1e6, 1e10), ballast_damping=lu(1e3, 1e7))  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tracks", type=int, default=40, help="random tracks to fit [-]")
    args = ap.parse_args()
    os.environ["WHEELFLAT_CACHE_DIR"] = tempfile.mkdtemp(prefix="wheelflat-bench-")
    track, wagon = presets.track("ballasted-concrete"), presets.wagon("esx-loaded")
    s = SolverSettings()
    print(f"KERNEL_VERSION {K.KERNEL_VERSION}, dt = {s.dt:g} s, {os.cpu_count()} CPUs\n")
    print("preset track, fit of a new speed:")
    for v in (10.0, 60.0, 120.0, 180.0):
        t0 = time.perf_counter()
        kern = K.fit_kernel(track, v / 3.6, s)
        t = time.perf_counter() - t0
        print(f"  {v:5.0f} km/h: {t:.2f} s, {kern.near.size} near weights + {kern.poles.size} terms, "
              f"tail misfit {kern.fit_error:.1e}, frequency error {kern.frequency_error:.1e}")  # fmt: skip

    V = 60 / 3.6
    fitted = K.fit_kernel(track, V, s)
    t0 = time.perf_counter()
    direct = K.direct_kernel(track, V, s)
    t_direct_build = time.perf_counter() - t0
    run = dict(wagon=wagon, track=track, contact=Contact(), flat=Flat(), speed=V, settings=s)
    solve_fast(kernel=fitted, keep_series=False, **run)  # compiled
    t_fit = median_time(lambda: solve_fast(kernel=fitted, keep_series=False, **run))
    t_dir = median_time(lambda: solve_fast(kernel=direct, keep_series=False, **run), repeat=3)
    G = track_green_function(track, V, s)
    t_ref = median_time(lambda: solve_reference(green=G, **run), repeat=1)
    print(f"\n60 km/h, 2 revolutions, metrics only: fitted kernel {t_fit * 1e3:.1f} ms; direct weights "
          f"{t_dir / t_fit:.0f}x that (and {t_direct_build:.1f} s to build); "
          f"reference solver {t_ref / t_fit:.0f}x")  # fmt: skip

    if args.tracks:
        rng = np.random.default_rng(0)
        kinds, times = [], []
        for _ in range(args.tracks):
            tr = random_track(rng)
            v = rng.uniform(0.1, min(120.0, 0.69 * T.critical_speed(tr)))
            st = SolverSettings(dt=float(10 ** rng.uniform(np.log10(2e-6), np.log10(2e-5))))
            t0 = time.perf_counter()
            kern = K.fit_kernel(tr, v, st)
            times.append(time.perf_counter() - t0)
            kinds.append(kern.direct)
        n_direct = sum(kinds)
        print(f"\n{args.tracks} random tracks: {args.tracks - n_direct} fitted, {n_direct} direct weights, 0 refused; "
              f"median {statistics.median(times):.2f} s, max {max(times):.2f} s a kernel")  # fmt: skip


if __name__ == "__main__":
    main()

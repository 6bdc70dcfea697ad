"""Benchmark of `wheelflat sweep` on a LocalCluster: overhead, scaling with workers, a 10,000-case study.

    python benchmarks/bench_sweep.py            # about 3 minutes on 2 cores
    python benchmarks/bench_sweep.py --skip-big # without the 10,000-case study

Prints: the pure compute time of a 1,000-case study (its cases run one after another in this process,
track kernels ready), the wall time of the same study on LocalClusters of 1 and 2 workers (cluster start,
kernels and writing included), the overhead ratio wall x workers / pure compute, the speed-up of two
workers over one, and the wall time of a 9,600-case study (60 speeds x 10 depths x 4 lengths x 2 wagons x
2 contact laws, two revolutions each).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
import warnings
from pathlib import Path

from wheelflat.sweep import batch_task, case_key, case_parameters, local_cluster, run_sweep
from wheelflat.sweepspec import build_spec

warnings.filterwarnings("ignore")

STUDY_1000 = {"speed": "10:120:12.2", "flat_depth": "0.08:0.8:0.08", "flat_length": "60:100:10",
              "wagon": "esx-loaded,esx-empty"}  # fmt: skip
STUDY_10000 = {"speed": "12:130:2", "flat_depth": "0.08:0.8:0.08", "flat_length": "60:120:20",
               "wagon": "esx-loaded,esx-empty", "contact": "linear,hertz"}  # fmt: skip


def pure_compute(spec) -> tuple[float, float]:
    """Seconds to run every case of ``spec`` one after another here: (cases, their track kernels)."""
    from wheelflat.kernel import fit_kernel

    cases = spec.cases()
    params = [case_parameters(spec, c) for c in cases]
    t0 = time.perf_counter()
    kernels = {key: fit_kernel(key[0], key[1], spec.settings) for key in {(p[1], p[4]) for p in params}}
    t_kernels = time.perf_counter() - t0
    items = [(case_key(*p, spec.settings), *p) for p in params]
    batch_task(items[:2], spec.settings, kernels[(params[0][1], params[0][4])])  # compile / warm up
    t0 = time.perf_counter()
    for item in items:
        batch_task([item], spec.settings, kernels[(item[2], item[5])])
    return time.perf_counter() - t0, t_kernels


def timed_sweep(spec, workers: int, warm: bool = False) -> float:
    """Wall time of the study: a fresh LocalCluster each time; with ``warm`` the cluster is started and its
    workers have imported wheelflat before the clock starts."""
    os.environ["WHEELFLAT_CACHE_DIR"] = "off"  # kernels are part of the work
    with tempfile.TemporaryDirectory() as d:
        if not warm:
            t0 = time.perf_counter()
            report = run_sweep(spec, Path(d) / "study.nc", workers=workers, quiet=True)
            wall = time.perf_counter() - t0
        else:
            with local_cluster(workers) as cluster:
                tiny = build_spec(options={"speed": "33"}, settings={"revolutions": 0.1})
                run_sweep(tiny, Path(d) / "warm.nc", scheduler=cluster.scheduler_address, quiet=True)
                t0 = time.perf_counter()
                report = run_sweep(spec, Path(d) / "study.nc", scheduler=cluster.scheduler_address, quiet=True)
                wall = time.perf_counter() - t0
        assert report.computed == spec.size
    return wall


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-big", action="store_true")
    args = ap.parse_args()
    os.environ.setdefault("WHEELFLAT_CACHE_DIR", tempfile.mkdtemp(prefix="wheelflat-bench-"))
    print(f"{os.cpu_count()} CPUs")
    spec = build_spec(options=STUDY_1000)
    cases, kernels = pure_compute(spec)
    compute = cases + kernels
    print(f"\n{spec.size}-case study: pure compute on one core {compute:.2f} s "
          f"({cases:.2f} s cases + {kernels:.2f} s for their {len(spec.axes['speed'])} track kernels)")  # fmt: skip
    for warm in (False, True):
        walls = {n: timed_sweep(spec, n, warm) for n in (1, 2)}
        what = "cluster started and warmed beforehand" if warm else "cluster start included"
        print(f"  {what}:")
        for n, wall in walls.items():
            print(f"    {n} worker(s): {wall:.2f} s wall; wall x workers / pure compute = {wall * n / compute:.2f}")
        print(f"    two workers vs one: {walls[1] / walls[2]:.2f} x the throughput")
    if not args.skip_big:
        big = build_spec(options=STUDY_10000)
        wall = timed_sweep(big, os.cpu_count() or 1)  # cold: cluster start and kernels included
        print(f"\n{big.size}-case study on {os.cpu_count()} workers: {wall:.1f} s wall ({big.size / wall:.0f} cases/s)")


if __name__ == "__main__":
    main()

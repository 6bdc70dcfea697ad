"""Benchmark of `wheelflat sweep` on a LocalCluster: overhead, scaling with workers, a 10,000-case study.

    python benchmarks/bench_sweep.py              # about 3 minutes on 2 cores
    python benchmarks/bench_sweep.py --skip-big   # without the 10,000-case study
    python benchmarks/bench_sweep.py --repeats 5  # more rounds of the 1,000-case measurements

A 1,000-case study (10 speeds x 10 depths x 5 lengths x 2 wagons) is timed in rounds; each round measures,
one right after another (this machine's speed drifts by tens of per cent over minutes, so only numbers
taken close together are compared):

* ``serial``: every case and track kernel of the study run one after another in this process, nothing else
  running. This is the "pure compute time of its cases" of the issue.
* ``plain xN``: the same kernels and cases dealt round-robin to N plain processes (no Dask), forked from
  this one, that run at once: what the hardware gives N fresh processes, the best any scheduler could do.
* ``sweep xN``: :func:`run_sweep` on a fresh LocalCluster of N forked workers, as the ``wheelflat`` program
  starts them on Linux (cluster start, kernels, every task, the netCDF file and the cluster's close
  included). The process has imported wheelflat and xarray beforehand, and runs BLAS single-threaded
  as the program does; the imports of a fresh process are timed on their own (``wheelflat sweep``
  from a shell).

and prints the ratios: overhead ``sweep xN * N / serial`` (target 1.5), ``sweep xN / plain xN`` (the part of
it that is Dask's and ours, not the hardware's or a fresh process's), and the speed-up ``sweep x1 / sweep x2``
(target 1.7) beside the hardware's own ``plain x1 / plain x2``; and ``cpu x2/ser``, the CPU seconds that
every process of the 2-worker sweep used (client, scheduler and nannies in this one, the workers) over those
of the serial run: the overhead in core-seconds spent, waits (for a message, for the end of the slowest
worker) left out. Medians over the rounds close the table.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

from wheelflat.__main__ import program_environment

program_environment()  # BLAS as the `wheelflat` program runs it; before numpy loads

from wheelflat.cli.app import PROGRAM_START_METHOD  # noqa: E402
from wheelflat.study.cases import CaseBuilder, case_key  # noqa: E402
from wheelflat.study.spec import build_spec  # noqa: E402
from wheelflat.study.sweep import batch_task, run_sweep  # noqa: E402
from wheelflat.track.kernel import fit_kernel  # noqa: E402

warnings.filterwarnings("ignore")

START = PROGRAM_START_METHOD  # the workers start as the `wheelflat` program starts them

STUDY_1000 = {"speed": "10:120:12.2", "flat_depth": "0.08:0.8:0.08", "flat_length": "60:100:10",
              "wagon": "esx-loaded,esx-empty"}  # fmt: skip
STUDY_10000 = {"speed": "12:130:2", "flat_depth": "0.08:0.8:0.08", "flat_length": "60:120:20",
               "wagon": "esx-loaded,esx-empty", "contact": "linear,hertz"}  # fmt: skip


def _work(spec):
    """(kernel keys, case items) of the study."""
    builder = CaseBuilder(spec)
    scenarios = [builder.scenario(c) for c in spec.cases()]
    items = [(case_key(sc, spec.settings), sc) for sc in scenarios]
    return sorted({(sc.track, sc.speed) for sc in scenarios}, key=lambda k: k[1]), items


def _prepared(spec):
    """(kernel keys, case items, the kernels fitted), with the time loop compiled and warm."""
    keys, items = _work(spec)
    kernels = {key: fit_kernel(key[0], key[1], spec.settings) for key in keys}
    batch_task(items[:2], spec.settings, kernels[(items[0][1].track, items[0][1].speed)])
    return keys, items, kernels


def _run_share(spec, kernel_keys, items, kernels) -> tuple[float, float]:
    """Seconds for (fitting the kernels of ``kernel_keys`` again, the cases ``items`` with ``kernels``) one
    after another."""
    t0 = time.perf_counter()
    for key in kernel_keys:
        fit_kernel(key[0], key[1], spec.settings)
    t_kernels = time.perf_counter() - t0
    t0 = time.perf_counter()
    for item in items:
        batch_task([item], spec.settings, kernels[(item[1].track, item[1].speed)])
    return t_kernels, time.perf_counter() - t0


def serial(spec) -> tuple[float, float, float]:
    """Pure compute in this process: (kernels, cases) seconds, and the CPU seconds of both."""
    keys, items, kernels = _prepared(spec)
    c0 = time.process_time()
    t_kernels, t_cases = _run_share(spec, keys, items, kernels)
    return t_kernels, t_cases, time.process_time() - c0


def _cpu_all() -> float:
    """CPU seconds (user + system) of this process and of its children that have ended."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def _child(spec, keys, items, kernels, conn) -> None:
    conn.send(_run_share(spec, keys, items, kernels))


def plain(spec, n: int) -> float:
    """Wall time of the study's kernels and cases dealt round-robin to ``n`` forked processes (no Dask).

    Kernels and cases are timed as two phases (every process needs every kernel for its cases): the
    wall time is the slowest process's kernels plus the slowest process's cases."""
    keys, items, kernels = _prepared(spec)
    ctx = multiprocessing.get_context("fork")
    pipes, procs = [], []
    for i in range(n):
        recv, send = ctx.Pipe(duplex=False)
        p = ctx.Process(target=_child, args=(spec, keys[i::n], items[i::n], kernels, send))
        pipes.append(recv)
        procs.append(p)
    for p in procs:
        p.start()
    times = [r.recv() for r in pipes]
    for p in procs:
        p.join()
    return max(t[0] for t in times) + max(t[1] for t in times)


def sweep(spec, workers: int, directory: str) -> tuple[float, float]:
    """Wall time of ``run_sweep`` on a fresh LocalCluster of ``workers`` forked workers (as the ``wheelflat``
    program starts them on Linux; this script runs no threads of its own), kernels computed; and the CPU
    seconds of every process of it (this one: client, scheduler, nannies; the workers, ended and reaped)."""
    out = Path(directory) / f"study-{workers}-{time.monotonic_ns()}.nc"
    c0, t0 = _cpu_all(), time.perf_counter()
    report = run_sweep(spec, out, workers=workers, quiet=True, start_method=START)
    wall, cpu = time.perf_counter() - t0, _cpu_all() - c0
    assert report.computed == spec.size
    return wall, cpu


def fresh_cli(study: dict[str, str], workers: int, directory: str) -> float:
    """Wall time of ``python -m wheelflat sweep`` in a new process (interpreter start and imports included)."""
    args = [a for k, v in study.items() for a in (f"--{k.replace('_', '-')}", v)]
    out = Path(directory) / f"cli-{workers}.nc"
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "wheelflat", "sweep", *args, "--workers", str(workers),
                    "--out", str(out)], check=True, capture_output=True)  # fmt: skip
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-big", action="store_true", help="leave out the 10,000-case study")
    ap.add_argument("--repeats", type=int, default=3, help="rounds of the 1,000-case measurements")
    args = ap.parse_args()
    os.environ["WHEELFLAT_CACHE_DIR"] = "off"  # the track kernels are part of the work
    spec = build_spec(options=STUDY_1000)
    print(f"{os.cpu_count()} CPUs; {spec.size}-case study, {len(spec.axes['speed'])} track kernels")
    with tempfile.TemporaryDirectory() as d:
        # once: the imports (xarray, netCDF) and numba's cache
        tiny = build_spec(options={"speed": "33"}, settings={"revolutions": 0.1})
        run_sweep(tiny, Path(d) / "w.nc", workers=1, quiet=True, start_method=START)
        head = ("round", "serial [s]", "kernels [s]", "plain x1", "plain x2", "sweep x1", "sweep x2",
                "x1/serial", "x2*2/serial", "x1/plain x1", "x2/plain x2", "x1/x2", "plain x1/x2",
                "cpu x2/ser")  # fmt: skip
        print("  ".join(f"{h:>11}" for h in head))
        rows = []
        for r in range(args.repeats):
            t_k, t_c, s_cpu = serial(spec)
            s = t_k + t_c
            p1, p2 = plain(spec, 1), plain(spec, 2)
            (w1, _), (w2, w2_cpu) = sweep(spec, 1, d), sweep(spec, 2, d)
            row = [s, t_k, p1, p2, w1, w2, w1 / s, 2 * w2 / s, w1 / p1, w2 / p2, w1 / w2, p1 / p2, w2_cpu / s_cpu]
            rows.append(row)
            print("  ".join([f"{r + 1:>11}"] + [f"{v:>11.2f}" for v in row]))
        med = [statistics.median(c) for c in zip(*rows, strict=True)]
        print("  ".join([f"{'median':>11}"] + [f"{v:>11.2f}" for v in med]))
        print(f"\nfresh process, `python -m wheelflat sweep` ({spec.size} cases, 2 workers): "
              f"{fresh_cli(STUDY_1000, 2, d):.2f} s wall, interpreter start and imports included")  # fmt: skip
        if not args.skip_big:
            big = build_spec(options=STUDY_10000)
            wall, _ = sweep(big, os.cpu_count() or 1, d)
            print(f"\n{big.size}-case study on {os.cpu_count()} workers: {wall:.1f} s wall "
                  f"({big.size / wall:.0f} cases/s), cluster start and kernels included")  # fmt: skip


if __name__ == "__main__":
    main()

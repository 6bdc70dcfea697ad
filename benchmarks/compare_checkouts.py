"""The time loop, a run's cost besides it and a fresh `wheelflat run` of two checkouts, interleaved, on this machine.

    python benchmarks/compare_checkouts.py --old /old/checkout/src [--rounds 15]

The older checkout's package is imported a second time under the name ``wheelflat_old`` (its imports are
relative), so that both time loops run in one process: each round times one metrics-only run of each case
with the old code and then with the new (linear and Hertz contact, 10 and 120 km/h, the preset track,
kernels cached and loops compiled first), and the table gives each checkout's fastest round and median. The
fastest of many interleaved rounds is what a noisy shared machine disturbs least. The fresh run is the wall
time of ``python -m wheelflat run`` with a warm disk cache, old and new processes alternating; the study the
wall time of a 1,000-case ``wheelflat sweep`` (:data:`STUDY`, local workers), old and new by turns.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path
from types import ModuleType

CASES = [(law, v) for law in ("linear", "hertz") for v in (10.0, 120.0)]


def load_as(name: str, package_dir: Path) -> ModuleType:
    """Import the package in ``package_dir`` under ``name``."""
    spec = importlib.util.spec_from_file_location(
        name, package_dir / "__init__.py", submodule_search_locations=[str(package_dir)]
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def steps(pkg: ModuleType, speed: float) -> int:
    res = pkg.simulate(speed=speed, metrics_only=True)
    rolled = res.settings.revolutions * 2 * 3.141592653589793 * res.wagon.wheel_radius  # [m]
    return int(round(rolled / speed / res.settings.dt))


def fresh(src: Path, env: dict[str, str]) -> float:
    # each checkout's processes keep their compiled loops in a folder of their own: the ones numba cached
    # beside the sources while this process imported the older package as wheelflat_old name that module,
    # which a process importing it as wheelflat cannot load
    numba_cache = Path(env["WHEELFLAT_CACHE_DIR"]) / f"numba-{abs(hash(str(src.resolve())))}"
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "wheelflat", "run"], capture_output=True, check=True,
                   env=dict(env, PYTHONPATH=str(src), NUMBA_CACHE_DIR=str(numba_cache)))  # fmt: skip
    return time.perf_counter() - t0


#: a 1,000-case study: 10 speeds x 10 depths x 5 lengths x 2 wagons, metrics only, the default workers
STUDY = ["--speed", "30,40,50,60,70,80,90,100,110,120",
         "--flat-depth", "0.04,0.08,0.12,0.16,0.2,0.24,0.28,0.32,0.36,0.4",
         "--flat-length", "40,50,60,70,80", "--wagon", "esx-loaded,esx-empty"]  # fmt: skip


def study(src: Path, env: dict[str, str]) -> float:
    """Wall time of ``python -m wheelflat sweep`` of :data:`STUDY` from the checkout ``src``, into a new file."""
    numba_cache = Path(env["WHEELFLAT_CACHE_DIR"]) / f"numba-{abs(hash(str(src.resolve())))}"
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "wheelflat", "sweep", "--out", str(Path(tmp) / "study.nc"), *STUDY],
                       capture_output=True, check=True,
                       env=dict(env, PYTHONPATH=str(src), NUMBA_CACHE_DIR=str(numba_cache)))  # fmt: skip
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", required=True, type=Path, help="the older checkout's src folder")
    ap.add_argument("--new", type=Path, default=Path(__file__).resolve().parent.parent / "src")
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--study-rounds", type=int, default=3, help="rounds of the 1,000-case study (0: none)")
    args = ap.parse_args()
    os.environ.setdefault("WHEELFLAT_CACHE_DIR", tempfile.mkdtemp(prefix="wheelflat-compare-"))
    warnings.filterwarnings("ignore")
    sys.path.insert(0, str(args.new))
    import wheelflat as new

    # the older package compiles under another module's name: it caches into a folder of its own, where it
    # cannot take the place of what that checkout caches when imported as wheelflat (which could not load it)
    # (each package's _jit reads the folder once, when its first compiled function is made: made here)
    importlib.import_module("wheelflat._util.jit").cache_folder()
    before = os.environ.get("NUMBA_CACHE_DIR")
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="wheelflat-compare-numba-")
    try:
        old = load_as("wheelflat_old", args.old / "wheelflat")
        for jit in ("_util.jit", "_jit"):  # where the checkout keeps it: since the rooms (issue 28), before
            if (args.old / "wheelflat" / (jit.replace(".", "/") + ".py")).is_file():
                importlib.import_module(f"wheelflat_old.{jit}").cache_folder()
                break
    finally:
        if before is None:
            del os.environ["NUMBA_CACHE_DIR"]
        else:
            os.environ["NUMBA_CACHE_DIR"] = before
    pkgs = {"old": old, "new": new}
    times: dict[tuple[str, str, float], list[float]] = {}
    n_steps = {v: steps(new, v / 3.6) for _, v in CASES}
    for pkg in pkgs.values():  # compile, fit and cache first
        for law, v in CASES:
            pkg.simulate(speed=v / 3.6, contact=law, metrics_only=True)
    for _ in range(args.rounds):
        for law, v in CASES:
            for name, pkg in pkgs.items():
                t0 = time.perf_counter()
                pkg.simulate(speed=v / 3.6, contact=law, metrics_only=True)
                times.setdefault((name, law, v), []).append(time.perf_counter() - t0)
    print(f"{sys.argv[0]}: {os.cpu_count()} CPUs, {args.rounds} interleaved rounds; time loop in M steps/s")
    head = ("case", "old best", "new best", "new/old", "old med", "new med", "new/old")
    print(f"{head[0]:18s} " + " ".join(f"{h:>9s}" if "/" not in h else f"{h:>8s}" for h in head[1:]))
    for law, v in CASES:
        n = n_steps[v] / 1e6
        ob, nb = n / min(times[("old", law, v)]), n / min(times[("new", law, v)])
        om, nm = n / statistics.median(times[("old", law, v)]), n / statistics.median(times[("new", law, v)])
        print(f"{law + f' {v:.0f} km/h':18s} {ob:9.2f} {nb:9.2f} {nb / ob:8.3f} {om:9.2f} {nm:9.2f} {nm / om:8.3f}")
    # what a run costs besides its time loop: a window of 0.05 revolutions (470 steps at 120 km/h, ~0.1 ms)
    short: dict[str, list[float]] = {"old": [], "new": []}
    for _ in range(20 * args.rounds):
        for name, pkg in pkgs.items():
            t0 = time.perf_counter()
            pkg.simulate(speed=120 / 3.6, metrics_only=True, revolutions=0.05)
            short[name].append(time.perf_counter() - t0)
    so, sn = min(short["old"]) * 1e3, min(short["new"]) * 1e3
    mo, mn = statistics.median(short["old"]) * 1e3, statistics.median(short["new"]) * 1e3
    print(f"{'0.05 rev run [ms]':18s} {so:9.3f} {sn:9.3f} {sn / so:8.3f} {mo:9.3f} {mn:9.3f} {mn / mo:8.3f}")
    env = dict(os.environ)
    walls: dict[str, list[float]] = {"old": [], "new": []}
    for src in (args.old, args.new):  # warm the disk caches
        fresh(src, env)
    for _ in range(max(3, args.rounds // 3)):
        for name, src in (("old", args.old), ("new", args.new)):
            walls[name].append(fresh(src, env))
    o, n = min(walls["old"]), min(walls["new"])
    mo, mn = statistics.median(walls["old"]), statistics.median(walls["new"])
    print(f"{'fresh run [s]':18s} {o:9.2f} {n:9.2f} {n / o:8.3f} {mo:9.2f} {mn:9.2f} {mn / mo:8.3f}")
    if args.study_rounds:
        studies: dict[str, list[float]] = {"old": [], "new": []}
        for _ in range(args.study_rounds):
            for name, src in (("old", args.old), ("new", args.new)):
                studies[name].append(study(src, env))
        o, n = min(studies["old"]), min(studies["new"])
        mo, mn = statistics.median(studies["old"]), statistics.median(studies["new"])
        print(f"{'1,000 cases [s]':18s} {o:9.2f} {n:9.2f} {n / o:8.3f} {mo:9.2f} {mn:9.2f} {mn / mo:8.3f}")


if __name__ == "__main__":
    main()

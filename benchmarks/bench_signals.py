"""A signal study against the same study of metrics only, in one process (issue 16, item 4).

    python benchmarks/bench_signals.py [CASES] [SIGNALS] [TURNS]      # default 1000 cases, axlebox,wild, 3

The loaded Esx wagon, two revolutions, CASES cases (speeds 40-120 km/h by 20, flat depths from 0.1 mm, 4 um
apart) on 2 local workers: first the study of metrics only, then the same study with
``--signals SIGNALS`` (the wild detector's 4 cribs from x = -0.6 m, sampled at 10 kHz), each from an empty
directory, by turns, TURNS times. Prints each one's best time and all of them, the ratio of the best (the
issue's aim: at most 2) and the signal store's size on disk.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _size(path: Path) -> int:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())


def main() -> None:
    cases = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    signals = sys.argv[2] if len(sys.argv) > 2 else "axlebox,wild"
    turns = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    depths = max(1, cases // 5)
    base = ["--speed", "40:120:20", "--flat-depth", f"0.1:{0.1 + 0.004 * (depths - 0.5):.4f}:0.004",
            "--revolutions", "2", "--workers", "2", "--json"]  # fmt: skip
    extra = ["--signals", signals] + (["--wild", "-0.6"] if "wild" in signals else [])
    studies = {"metrics only": [], f"signals {signals}": extra}
    times: dict[str, list[float]] = {name: [] for name in studies}
    sizes = {}
    for _ in range(turns):  # by turns: a slower spell of the machine slows both alike
        for name, more in studies.items():
            with tempfile.TemporaryDirectory() as tmp:
                out = Path(tmp) / "s.nc"
                t = time.perf_counter()
                command = [sys.executable, "-m", "wheelflat", "sweep", "--out", str(out), *base, *more]
                env = os.environ | {"PYTHONWARNINGS": "ignore"}
                subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=env)
                times[name].append(time.perf_counter() - t)
                store = out.with_suffix(".signals.zarr")
                if store.exists():
                    sizes[name] = (_size(store), _size(out.with_suffix(".signals.d")))
    for name, ts in times.items():
        size = ""
        if name in sizes:
            size = f", store {sizes[name][0] / 1e6:.1f} MB (+ {sizes[name][1] / 1e6:.1f} MB staged)"
        print(f"{name:28s} best {min(ts):6.1f} s of {', '.join(f'{t:.1f}' for t in ts)}{size}", flush=True)
    first, second = (min(ts) for ts in times.values())
    print(f"ratio of the best {second / first:.2f} (cases: {5 * depths})")


if __name__ == "__main__":
    main()

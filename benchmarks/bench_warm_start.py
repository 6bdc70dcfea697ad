"""A warm ``wheelflat run`` in a fresh process, and where its time goes (issue 29, item 6).

    python benchmarks/bench_warm_start.py [ROUNDS]

"Warm": the loops compiled and the kernel cached on disk by an earlier run (this script makes one first), as
on a machine set up once (``wheelflat compile``). Each round starts a fresh Python process that does what
``wheelflat run`` does on defaults, timing each phase: the command line's imports (``wheelflat.cli``), the
numerical imports a run needs (numpy, numba, scipy, xarray through the solver and the result), building and
checking the case, the track kernel (a disk-cache load), the loop (numba's cache load), the march, and the
summary. Also the whole ``wheelflat run`` as the console script starts it, and, as the reference measured in the
same rounds, a fresh ``python -c "import numpy"``: a machine twice as slow takes twice as long for both, so the
ratio is what to compare across machines. Prints the best of ROUNDS (default 7) per phase [s].
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

PHASES = r"""
import json, sys, time
t = [time.perf_counter()]
import wheelflat.cli                                      # the command line
t.append(time.perf_counter())
from wheelflat.api import simulate_system                  # numpy, numba, scipy through the solver
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import compile_system
from wheelflat.params.parameters import SolverSettings
from wheelflat.solve.fast import fast_memory, warm_up
from wheelflat.track.kernel import track_kernel
t.append(time.perf_counter())
case = Scenario.build()
settings = SolverSettings()
system = compile_system(case, settings)
t.append(time.perf_counter())
kernel = track_kernel(case.track, case.speed, settings)    # from the disk cache
memory = fast_memory(system, kernel)
t.append(time.perf_counter())
warm_up()                                                  # numba's cache load (a one-step march)
t.append(time.perf_counter())
res = simulate_system(system)                              # the march (and the result)
t.append(time.perf_counter())
text = res.summary()
t.append(time.perf_counter())
print(json.dumps([b - a for a, b in zip(t, t[1:])]))
"""
NAMES = ["imports, command line", "imports, numerical", "case and checks", "kernel (disk cache)",
         "loop (numba cache)", "march and result", "summary"]  # fmt: skip


def fresh(code: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(code, check=True, capture_output=True)
    return time.perf_counter() - start


def main(rounds: int) -> None:
    subprocess.run([sys.executable, "-m", "wheelflat", "run"], check=True, capture_output=True)  # warm the caches
    best = [float("inf")] * len(NAMES)
    run_best = ref_best = float("inf")
    for _ in range(rounds):
        out = subprocess.run([sys.executable, "-c", PHASES], check=True, capture_output=True, text=True).stdout
        best = [min(b, x) for b, x in zip(best, json.loads(out.strip().splitlines()[-1]), strict=True)]
        run_best = min(run_best, fresh([sys.executable, "-m", "wheelflat", "run"]))
        ref_best = min(ref_best, fresh([sys.executable, "-c", "import numpy"]))
    for name, seconds in zip(NAMES, best, strict=True):
        print(f"  {name:24s} {seconds:7.3f} s")
    print(f"  {'sum of the phases':24s} {sum(best):7.3f} s")
    print(f"wheelflat run, fresh process, warm caches: {run_best:.3f} s")
    print(f"reference, python -c 'import numpy':       {ref_best:.3f} s (ratio {run_best / ref_best:.1f})")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)

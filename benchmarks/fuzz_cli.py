"""Fuzz the command line: random `wheelflat run` flags and values, and hostile `wheelflat sweep --spec` files.

    python benchmarks/fuzz_cli.py                       # 150 runs + 40 sweeps, seed 7, this checkout
    python benchmarks/fuzz_cli.py --src /old/checkout/src --seed 7

Each invocation runs in a fresh folder with its own kernel cache, under a time limit; the tally is of exit
codes, tracebacks, "internal error" messages and hangs (over the limit). `--src` puts another checkout's
`src` first on PYTHONPATH, to count the same invocations on older code. Two at a time.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import random
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

NUMBERS = ["120", "0", "-5", "1e9", "nan", "inf", "-inf", "1_20", "", " ", "abc", "1e-300", "0.0001", "60", "300",
           "1e5", "10:30:5", "2,3", "0x10", "١٢٠", "1e400", "12O"]  # fmt: skip
RUN_OPTIONS: dict[str, list[str] | None] = {
    "--speed": NUMBERS,
    "--flat-depth": NUMBERS + ["0.2", "5", "100"],
    "--flat-length": NUMBERS + ["60", "1", "1000"],
    "--revolutions": NUMBERS + ["0.6", "500"],
    "--dt": NUMBERS + ["1e-5", "1e-9", "3e-6"],
    "--contact": ["linear", "hertz", "HERTZ", "", "x"],
    "--contact-stiffness": NUMBERS + ["1100"],
    "--wagon": ["esx-loaded", "esx-empty", "nope", ""],
    "--track": ["ballasted-concrete", "x", ""],
    "--solver": ["fast", "reference", "slow", ""],
    "--set": [
        "wagon.k=1e6",
        "track.kp=1e10",
        "track.kb=1e6",
        "track.cp=0",
        "track.cb=0",
        "contact.kH=1e9",
        "x=1",
        "wagon.k=",
        "track.E=172.6e9",
        "wagon.Mc=2100",
        "wagon.mass=1",
        "solver.dt=1e-6",
        "solver.memory=0.01",
        "track.kp=1 MN/m",
        "wagon.k=nan",
        "track.ms=0",
    ],  # fmt: skip
    "--out": ["", "/proc/x", "OUT"],
    "--json": None,
    "--metrics-only": None,
    "--csv": None,
    "--plot": None,
    "--force": None,
    "--bogus": None,
}
SPEC_LINES = ["[sweep]", "speed = [10, 20]", 'speed = "10:30:10"', "speed = true", "speed = {a=1}", "speed = 5",
              "speed = [[[[1]]]]", "flat_depth = [0.1, 0.2]", "sweep = 5", "[sweep.set]", '"track.kp" = [1e8, 2e8]',
              '"contact.kH" = [1e9, 1.2e9]', '"wagon.k" = "x"', "set = [1]", "[solver]", "dt = 1e-5", 'dt = "fast"',
              "revolutions = 0.6", "revolutions = -1", "[wagon]", 'preset = "esx-empty"', "preset = 3", "[track]",
              "kb = 1e6", "kp = 1e10", "cp = 0", "x = 1", "when = 1979-05-27", "= broken", "[[sweep]]",
              "speed = 1e400"]  # fmt: skip
SWEEP_EXTRAS = [[], ["--workers", "1"], ["--workers", "0"], ["--workers", "-1"], ["--batch-size", "-5"],
                ["--max-cases", "1"], ["--speed", "10:inf:1"], ["--speed", "0:1e9:1"], ["--csv"]]  # fmt: skip


def cases(seed: int, runs: int, sweeps: int) -> list[dict]:
    rng = random.Random(seed)
    out: list[dict] = []
    for _ in range(runs):
        argv = ["run"]
        for _ in range(rng.randint(0, 5)):
            option = rng.choice(list(RUN_OPTIONS))
            argv.append(option)
            values = RUN_OPTIONS[option]
            if values is not None:
                argv.append(rng.choice(values))
        if "--json" not in argv and rng.random() < 0.5:
            argv.append("--json")
        if "--revolutions" not in argv:
            argv += ["--revolutions", "0.6"]
        out.append({"argv": argv})
    for _ in range(sweeps):
        lines = ["[sweep]", "speed = [20, 40]", "[solver]", "revolutions = 0.6"] if rng.random() < 0.3 else []
        lines += [rng.choice(SPEC_LINES) for _ in range(rng.randint(1, 6))]
        argv = ["sweep", "--spec", "SPEC", "--out", "OUT.nc", "--workers", "1", *rng.choice(SWEEP_EXTRAS)]
        out.append({"spec": "\n".join(lines) + "\n", "argv": argv})
    return out


def invoke(case: dict, src: str | None, limit: float) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        argv = [a.replace("OUT", os.path.join(tmp, "out")) for a in case["argv"]]
        if "spec" in case:
            spec = Path(tmp) / "s.toml"
            spec.write_text(case["spec"])
            argv = [str(spec) if a == "SPEC" else a for a in argv]
        env = os.environ | {"WHEELFLAT_CACHE_DIR": os.path.join(tmp, "cache"), "PYTHONWARNINGS": "ignore"}
        if src:
            env["PYTHONPATH"] = src
        try:
            p = subprocess.run([sys.executable, "-m", "wheelflat", *argv], capture_output=True, text=True,
                               timeout=limit, env=env, cwd=tmp)  # fmt: skip
            code, err = str(p.returncode), p.stderr
        except subprocess.TimeoutExpired:
            code, err = "hang", ""
    internal = "internal error" in err
    return {"command": case["argv"][0], "rc": code, "traceback": "Traceback" in err, "internal": internal}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--runs", type=int, default=150)
    ap.add_argument("--sweeps", type=int, default=40)
    ap.add_argument("--src", help="another checkout's src folder, first on PYTHONPATH")
    ap.add_argument("--limit", type=float, default=90.0, help="time limit of one invocation [s]")
    args = ap.parse_args()
    todo = cases(args.seed, args.runs, args.sweeps)
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda c: invoke(c, args.src, args.limit), todo))
    for command in ("run", "sweep"):
        group = [r for r in results if r["command"] == command]
        codes = collections.Counter(r["rc"] for r in group)
        print(f"{command}: {len(group)} invocations, exit codes {json.dumps(dict(sorted(codes.items())))}, "
              f"tracebacks {sum(r['traceback'] for r in group)}, internal errors {sum(r['internal'] for r in group)}, "
              f"hangs {codes.get('hang', 0)}")  # fmt: skip


if __name__ == "__main__":
    main()

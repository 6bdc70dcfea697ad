"""Flat shapes: the peak force of each shape and input, and what each costs a case (issue 14).

    python benchmarks/bench_flats.py [--figure docs/flats.png]

For the loaded Esx wagon on the preset track, a 60 mm flat of each shape (the paper's 0.2 mm cosine flat, a
new flat, whose depth the chord sets, the rounded flat it wears into when it keeps its depth and grows to
100 mm, and a measured profile of 3600 samples with two defects) fed raw and as the wheel centre's path: the
peak contact force at three speeds, and, as ratios to the paper's flat in closed form (measured in the same
process, best of 5), the time to compile a case (where a sampled path is built) and to run its march
(metrics only, kernels cached and loops compiled first). With --figure, a figure of the peak force
against speed for the new, rounded and paper flats (the README's own is made by `wheelflat sweep` and `plot`, as
the README says).
"""

from __future__ import annotations

import argparse
import math
import time
import warnings

import numpy as np

import wheelflat
from wheelflat import Flat
from wheelflat.model.scenario import Scenario
from wheelflat.model.system import compile_system
from wheelflat.params.parameters import NewFlat, ProfileFlat, RoundedFlat, SolverSettings
from wheelflat.solve.fast import march_fast
from wheelflat.track.kernel import track_kernel

warnings.filterwarnings("ignore")
R = 0.5  # the Esx wheel [m]


def measured(samples: int = 3600) -> ProfileFlat:
    """A measured wheel: a rounded 0.5 mm x 80 mm flat at 180 deg and a 0.2 mm x 40 mm one at 60 deg."""
    phi = np.arange(samples) * 2 * math.pi / samples
    depth = np.zeros(samples)
    for centre, d, length in ((math.pi, 0.5e-3, 0.08), (math.pi / 3, 0.2e-3, 0.04)):
        s = (phi - centre) * R + 0.5 * length
        depth += np.where((s >= 0) & (s <= length), 0.5 * d * (1 - np.cos(2 * math.pi * s / length)), 0.0)
    return ProfileFlat(angles=tuple(phi), depths=tuple(depth), source="bench (two rounded flats)")


FLATS = {
    "cosine 0.2 mm, raw (the paper's)": Flat(),
    "cosine 0.2 mm, trajectory": Flat(input="trajectory"),
    "new 60 mm, raw": NewFlat(input="raw"),
    "new 60 mm, trajectory": NewFlat(),
    "rounded from new 60, 100 mm, traj.": RoundedFlat.worn_from(0.06, 0.1, R),
    "rounded from new 60, 100 mm, raw": RoundedFlat.worn_from(0.06, 0.1, R, input="raw"),
    "measured, 3600 samples, trajectory": measured(),
}
SPEEDS = (40.0, 80.0, 120.0)


def best(fn, rounds: int = 5) -> float:
    out = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return min(out)


def figure(path: str) -> None:
    """Peak contact force against speed for the new, rounded and paper flats."""
    from wheelflat.outputs.plots import pyplot, save_figure

    speeds = np.arange(20.0, 121.0, 10.0)
    shown = {
        "new flat, chord 60 mm (0.90 mm deep), trajectory": NewFlat(),
        "new flat, chord 60 mm, raw": NewFlat(input="raw"),
        "rounded, worn from it: 0.90 mm x 100 mm, trajectory": RoundedFlat.worn_from(0.06, 0.1, R),
        "rounded 0.90 mm x 100 mm, raw": RoundedFlat.worn_from(0.06, 0.1, R, input="raw"),
        "the paper's 1 - cos flat, 0.2 mm x 60 mm, raw": Flat(),
    }
    fig, ax = pyplot().subplots(figsize=(7.5, 4.5))
    for label, flat in shown.items():
        peaks = [wheelflat.simulate(flat=flat, speed_kmh=v, metrics_only=True).metrics["contact_force_max_N"]
                 for v in speeds]  # fmt: skip
        ax.plot(speeds, np.array(peaks) / 1e3, "--" if "raw" in label else "-", marker="o", ms=3, label=label)
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("peak contact force [kN]")
    ax.set_title("loaded Esx wagon, ballasted concrete-sleeper track, linear contact (Eq. 8)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path)
    print(f"wrote {path}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--figure", help="write the README's figure to this file (png)")
    args = ap.parse_args()
    if args.figure:
        figure(args.figure)
        return
    s = SolverSettings(revolutions=2.0)
    print("peak contact force [kN], loaded Esx, 2 revolutions")
    print(f"{'flat':36s}" + "".join(f"{v:>10.0f} km/h" for v in SPEEDS))
    for name, flat in FLATS.items():
        peaks = [
            wheelflat.simulate(flat=flat, speed_kmh=v, settings=s, metrics_only=True).metrics["contact_force_max_N"]
            for v in SPEEDS
        ]
        print(f"{name:36s}" + "".join(f"{p / 1e3:15.1f}" for p in peaks))
    scen = {k: Scenario.build(flat=f, speed_kmh=120.0) for k, f in FLATS.items()}
    memory = track_kernel(scen["new 60 mm, raw"].track, 120 / 3.6, s).memory
    systems = {k: compile_system(sc, s) for k, sc in scen.items()}
    for sy in systems.values():
        march_fast(sy, memory, keep_series=False)  # compiled first
    ref = list(FLATS)[0]
    t_compile = {k: best(lambda sc=sc: compile_system(sc, s)) for k, sc in scen.items()}
    t_march = {k: best(lambda sy=sy: march_fast(sy, memory, keep_series=False)) for k, sy in systems.items()}
    print("\nper case, 120 km/h, 2 revolutions (ratio to the paper's flat in closed form)")
    print(f"{'flat':36s} {'compile':>9s} {'ratio':>7s} {'march':>9s} {'ratio':>7s}")
    for k in FLATS:
        print(f"{k:36s} {t_compile[k] * 1e3:7.2f}ms {t_compile[k] / t_compile[ref]:7.1f} "
              f"{t_march[k] * 1e3:7.2f}ms {t_march[k] / t_march[ref]:7.2f}")  # fmt: skip


if __name__ == "__main__":
    main()

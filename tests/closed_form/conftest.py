"""What the vehicles' closed-form tests share: the free vibration's measured frequency and the time-step convergence
of a vehicle on contact springs over a rigid rail that dips under each wheel in turn (fixtures)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import pytest

from wheelflat.model.vehicle import Vehicle, VehicleState, forces, step


def zero_crossing_frequency(series: np.ndarray, dt: float) -> float:
    """Mean frequency from the upward zero crossings (linear interpolation between samples) [Hz]."""
    i = np.nonzero((series[:-1] < 0) & (series[1:] >= 0))[0]
    t = (i + series[i] / (series[i] - series[i + 1])) * dt
    return float((len(t) - 1) / (t[-1] - t[0]))


def rail_dip(t: float, start: float, length: float = 4e-3, depth: float = 1.5e-3) -> float:
    """A 1 - cos dip of the rail under a wheel, over ``length`` [s] from ``start`` [s] [m]."""
    x = (t - start) / length
    return 0.5 * depth * (1.0 - math.cos(2.0 * math.pi * x)) if 0.0 <= x <= 1.0 else 0.0


def dip_convergence(
    veh: Vehicle, starts: Sequence[float], kc: float, end: float, dts: Sequence[float] = (2e-5, 1e-5, 5e-6),
    fine: float = 1.25e-6,
) -> tuple[np.ndarray, set[int]]:  # fmt: skip
    """The vehicle on contact springs kc [N/m] over a rigid rail that dips under wheel w from ``starts[w]`` [s],
    marched to ``end`` [s] at each of ``dts`` and at ``fine`` [s]: each coarse history's largest error against the
    fine one relative to each coordinate's motion (rows: dts; columns: coordinates), and the elements that broke
    away in the fine march."""

    def run(dt: float) -> tuple[np.ndarray, set[int]]:
        s = VehicleState.at_rest(veh)
        forces(veh, s)
        n = int(round(end / dt))
        out, broke = np.empty((n, len(veh.dofs))), set()
        for i in range(1, n + 1):
            t = i * dt
            step(veh, s, dt, lambda zw, t=t: [kc * (zw[k] - rail_dip(t, starts[k])) for k in range(len(starts))])
            out[i - 1] = s.z
            broke.update(s.broke)
        return out, broke

    reference, slipped = run(fine)
    errors = []
    for dt in dts:
        coarse, _ = run(dt)
        stride = int(round(dt / fine))
        errors.append(
            np.max(np.abs(coarse - reference[stride - 1 :: stride]), axis=0) / np.max(np.abs(reference), axis=0)
        )
    return np.array(errors), slipped


@pytest.fixture
def frequency() -> Callable[[np.ndarray, float], float]:
    return zero_crossing_frequency


@pytest.fixture
def convergence() -> Callable[..., tuple[np.ndarray, set[int]]]:
    return dip_convergence

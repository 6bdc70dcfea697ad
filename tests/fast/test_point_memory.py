"""A fixed point's readings through the split kernels (point_memory: near weights and a few shared tail shapes)
against the reference that convolves the whole kernel of every distance a point passes (track_points.
reference_histories, by FFT), and the split's error bound against the error it bounds (issue 16)."""

from __future__ import annotations

import numpy as np
import pytest

import wheelflat
from wheelflat import ParameterError
from wheelflat.outputs import points as TP
from wheelflat.track.kernel import kernel_settings
from wheelflat.track.point_kernels import NEAR_SPAN, TAIL_TOLERANCE, split_kernels


@pytest.fixture(scope="module")
def run():
    return wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=2.0)


def _check_against_reference(r, x0, quantities):
    """Each reading within the split's bound times the largest force of the reference's (the bound is an
    inequality, so no tolerance of its own: 1e-9 of the peak is added for the two sums' round-off, the FFT's
    and the direct sum's), and the bound itself within TAIL_TOLERANCE of the kernels' largest L1 norm."""
    got = TP.point_histories(r, x0, quantities)
    want = TP.reference_histories(r, x0, quantities)
    force = np.abs(r.series["dQ"]).max()
    for q in quantities:
        split = TP.split_table(r.track, r.speed, kernel_settings(r.settings), q)
        peak = np.abs(want[q]).max()
        assert 0 < split.terms < 40, q  # a few shapes, not the distances' 601 rows
        assert np.abs(got[q] - want[q]).max() <= split.bound * force + 1e-9 * peak, q
        behind, ahead, w_behind, w_ahead = TP.offset_table(r.track, r.speed, kernel_settings(r.settings), q)
        largest = max(np.abs(w_behind).sum(axis=1).max(), np.abs(w_ahead).sum(axis=1).max())
        assert split.bound <= TAIL_TOLERANCE * largest, q


@pytest.mark.parametrize("quantities", [TP.POINT_QUANTITIES, TP.SLEEPER_QUANTITIES + ("acceleration",)])
def test_split_readings_are_the_whole_kernels_within_their_bound(run, quantities):
    """Points behind the impact, at it, and ahead, which the wheel passes at the impact and after it, the default
    flat at 120 km/h over two revolutions: every quantity a point reads."""
    _check_against_reference(run, [-1.5, 0.0, 0.35, 3.0, 4.5], quantities)


def test_split_readings_for_both_wheels_of_the_two_axle_wagon():
    r = wheelflat.simulate(wagon="esx-empty-two-axle", speed_kmh=60, revolutions=2.0)
    _check_against_reference(r, [-4.0, 0.0, 2.0], ("displacement", "shear"))


def test_readings_every_few_steps_are_those_of_every_step(run):
    """Readings taken every 7th step (a signal's rate) are the readings of every step at those steps, the same
    sums (to 1e-12 of the peak: the tail shapes' FFT convolutions run over the same force)."""
    x0 = [-0.6, 0.0, 1.2]
    full = TP.point_histories(run, x0, ("moment", "shear"))
    some = TP.point_histories(run, x0, ("moment", "shear"), every=7)
    for q in full:
        assert some[q].shape == (3, -(-full[q].shape[1] // 7))
        assert np.abs(some[q] - full[q][:, ::7]).max() <= 1e-12 * np.abs(full[q]).max()


@pytest.mark.parametrize("every", [0, 2.5, -1])
def test_readings_every_not_a_whole_number_of_steps_are_refused(run, every):
    with pytest.raises(ParameterError, match=r"every = .*: readings are taken every whole number of steps"):
        TP.point_histories(run, [0.0], ("moment",), every=every)


def test_a_tail_of_few_shapes_takes_no_more_and_the_bound_is_its_error():
    """Kernels whose tails are 3 shapes in random proportions: the split takes at most 3 (the limiting case of an
    exact low-rank tail, bound at round-off); tails of 6 shapes truncated to fewer carry a bound that is their
    reconstruction's largest L1 error, measured here apart, and within the tolerance asked."""
    dt, rng = 1e-5, np.random.default_rng(7)
    n_near, lags = int(round(NEAR_SPAN / dt)), 4000
    lag = np.arange(lags - n_near) * dt
    modes = ((0.01, 60.0), (0.02, 110.0), (0.005, 300.0), (0.03, 20.0), (0.004, 500.0), (0.015, 75.0))  # [s, Hz]
    shapes = np.array([np.exp(-lag / tau) * np.cos(2 * np.pi * f * lag) for tau, f in modes])
    near = rng.standard_normal((50, n_near))
    exact = np.hstack([near, rng.standard_normal((50, 3)) @ shapes[:3]])
    split = split_kernels(exact, dt)
    assert split.terms <= 3 and split.bound < 1e-12 * np.abs(exact).sum(axis=1).max()
    assert np.array_equal(split.near, near)
    weights = np.hstack([near, rng.standard_normal((50, 6)) * [1, 1, 1, 1e-3, 1e-5, 1e-7] @ shapes])
    largest = np.abs(weights).sum(axis=1).max()
    for tolerance in (1e-3, 1e-5):
        split = split_kernels(weights, dt, tolerance)
        rebuilt = np.hstack([split.near, np.zeros((50, lags - n_near))]) + split.coefficients @ split.tails
        assert split.bound == pytest.approx(np.abs(rebuilt - weights).sum(axis=1).max(), rel=1e-9)
        assert split.bound <= tolerance * largest and split.terms < 6


def test_kernels_shorter_than_the_near_span_are_kept_whole():
    weights = np.random.default_rng(1).standard_normal((5, 300))
    split = split_kernels(weights, 1e-5)
    assert split.terms == 0 and split.bound == 0.0 and np.array_equal(split.near, weights)


def test_fft_lengths_are_the_smallest_even_ones_with_factors_2_3_5():
    """track_response.fast_length against a search that factors every number from n up (an independent way)."""
    from wheelflat.track.response import fast_length

    def smooth(m):
        for p in (2, 3, 5):
            while m % p == 0:
                m //= p
        return m == 1

    for n in [*range(1, 3000), 66550, 131073]:
        m = n + (n % 2)
        while not smooth(m):
            m += 2
        assert fast_length(n) == m, n

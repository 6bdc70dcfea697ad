"""The fast parts of a fixed point's readings against the direct ones they stand for (issue 16): the static
loads' shape by running products against one exponential per residue (track.residue_sum), the tail shapes'
convolutions at a signal's rate by folded spectra against the direct sums, and a pair of gauges read as one
reading through the split kernels' row differences against the two readings less."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import wheelflat
from wheelflat import ParameterError
from wheelflat.outputs import points as TP
from wheelflat.track.kernel import kernel_settings
from wheelflat.track.point_kernels import folded_convolutions
from wheelflat.track.point_static import steady_differences, steady_rows
from wheelflat.track.response import spectra_of, steady_response


@pytest.fixture(scope="module")
def run():
    return wheelflat.simulate(wagon="esx-loaded", speed_kmh=120, revolutions=2.0)


@pytest.mark.parametrize("quantity", ["shear", "displacement", "moment", "pad_force", "acceleration"])
def test_static_rows_are_the_residue_sums(run, quantity):
    """Rows stepping evenly through the wheel (both sides, the shear's jump read at 1e-12 m), rows of random
    distances, and far ones (50-300 m, where a step's factor exp(-i r step) would overflow): within 1e-13 of
    the largest value (the running products' round-off, a few units in the last place per product; the
    residue sums' own is 1e-16)."""
    rng = np.random.default_rng(3)
    even = rng.uniform(-3.0, 3.0, 6)[:, None] - np.arange(4000) * 1.1e-3
    even[0, 1234] = 1e-12 if quantity == "shear" else 0.0
    for d in (even, rng.uniform(-8.0, 8.0, (3, 400)), np.array([[-300.0, -50.0, 0.3, 50.0, 120.0, 300.0]])):
        want = steady_response(run.track, run.speed, d, quantity, 1e5)
        got = steady_rows(run.track, run.speed, d, quantity, 1e5)
        assert got.shape == want.shape and np.all(np.isfinite(got))
        assert np.abs(got - want).max() <= 1e-13 * np.abs(want).max(), d.shape


@pytest.mark.parametrize("quantity", ["shear", "displacement", "pad_force"])
def test_static_differences_are_the_residue_sums_less(run, quantity):
    """Pairs 0.3 m apart stepping through the load (both ahead, the load between them, both behind; for the
    shear, the second point 1e-12 m ahead of the load) against the residue sums at each less: within 1e-13
    of the largest value of the rows (their round-off; the difference itself may be far smaller)."""
    d = np.array([[1.2], [0.64]]) - np.arange(1500) * 1.1e-3
    d[0, 700] = -0.3 + 1e-12  # the second point just ahead of the load
    first = steady_response(run.track, run.speed, d, quantity, 1e5)
    want = first - steady_response(run.track, run.speed, d + 0.3, quantity, 1e5)
    got = steady_differences(run.track, run.speed, d, 0.3, quantity, 1e5)
    assert got.shape == want.shape and np.any((d < 0) & (d + 0.3 >= 0)) and np.any(d >= 0) and np.any(d < -0.3)
    assert np.abs(got - want).max() <= 1e-13 * np.abs(first).max()


def test_static_rows_refuse_the_shear_under_the_load(run):
    with pytest.raises(ParameterError, match="shear force jumps"):
        steady_rows(run.track, run.speed, np.array([[0.1, 0.0]]), "shear", 1.0)


@pytest.mark.parametrize("every", [1, 3, 10])
def test_folded_convolutions_are_the_direct_sums_at_the_steps(every):
    """Each row's convolution with a force, taken every e-th step, against numpy's direct convolution at those
    steps: to 1e-12 of the largest (the FFTs' round-off over 3,000 samples)."""
    rng = np.random.default_rng(every)
    force = rng.normal(size=(1, 3000))
    weights = rng.normal(size=(4, 700))
    spectrum = spectra_of(force, weights.shape[1], every)[0]
    size = 2 * (spectrum.size - 1)
    assert size % every == 0 and size >= 3000 + 700 - 1
    count = -(-3000 // every)
    got = folded_convolutions(spectrum, np.fft.rfft(weights, size, axis=1), count, every)
    want = np.array([np.convolve(force[0], w)[:3000:every] for w in weights])
    assert got.shape == want.shape
    assert np.abs(got - want).max() <= 1e-12 * np.abs(want).max()
    if every > 1:
        with pytest.raises(ValueError, match="not a multiple"):
            folded_convolutions(spectrum[:-1], np.fft.rfft(weights, size - 2, axis=1), count, every)


@pytest.mark.parametrize("every", [1, 10])
def test_pair_differences_are_the_two_readings_less(run, every):
    """Pairs 0.3 m apart (15 grid spacings: one reading each where both are on one side of the wheel) and 0.31
    m apart (not a whole number of spacings: two readings), through the impact and ahead, against the two
    points' readings less: the same sums in another order, to 1e-12 of the peak; the pair whose points the
    wheel passes between is read by its two points there."""
    x = np.array([-1.5, -0.15, 0.0, 0.45, 4.2])
    for apart in (0.3, 0.31):
        h = TP.point_histories(run, np.r_[x, x + apart], ("shear", "displacement"), every)
        for q in ("shear", "displacement"):
            want = h[q][: x.size] - h[q][x.size :]
            got = TP.point_differences(run, x, apart, q, every)
            assert got.shape == want.shape
            assert np.abs(got - want).max() <= 1e-12 * np.abs(want).max(), (apart, q)


@pytest.mark.parametrize("every", [1, 10])
def test_single_precision_readings_are_within_float32s_rounding_of_the_peak(run, every):
    """The detector's shear differences with the near sums in float32 (a signal study's, kept in float32) against
    those in float64: pairs 0.3 m apart (one reading each side of the wheel, two where it is between them) and
    0.31 m apart (read as two points), within 1e-6 of the peak. The force and the weights rounded to float32
    (6e-8 each) and 1,500 products summed in 8 lanes leave a few 1e-7 (measured 2e-7 at most, 40-120 km/h,
    flats 0.1-0.8 mm, both Esx wagons): a few units in the last place of the float32 the study stores, and far
    below the 6e-4 of the grid's interpolation."""
    x = np.array([-1.5, -0.15, 0.0, 0.45, 4.2])
    for apart in (0.3, 0.31):
        want = TP.point_differences(run, x, apart, "shear", every)
        got = TP.point_differences(run, x, apart, "shear", every, single=True)
        assert got.dtype == np.float64 and got.shape == want.shape
        error = np.abs(got - want).max() / np.abs(want).max()
        assert 0 < error <= 1e-6, (apart, error)  # 0 would mean the sums did not run in float32


def test_pair_differences_for_both_wheels_of_the_two_axle_wagon():
    r = wheelflat.simulate(wagon="esx-empty-two-axle", speed_kmh=60, revolutions=2.0)
    x = np.array([-3.0, 0.9])
    h = TP.point_histories(r, np.r_[x, x + 0.3], ("shear",), 5)["shear"]
    got = TP.point_differences(r, x, 0.3, "shear", 5)
    assert np.abs(got - (h[:2] - h[2:])).max() <= 1e-12 * np.abs(h[:2] - h[2:]).max()


def test_pair_differences_refuse_what_is_no_pair(run):
    with pytest.raises(ParameterError, match="apart = -0.3 m"):
        TP.point_differences(run, [0.0], -0.3, "shear")
    with pytest.raises(ParameterError, match="outside the stretch of track"):
        TP.point_differences(run, [0.0], 50.0, "shear")


def test_what_a_split_keeps_is_not_sent_with_it(run):
    """The tail spectra and row differences a split keeps for the next runs are made again where it is sent (a
    worker's are its own), and the split that arrives is the same."""
    split = TP.split_table(run.track, run.speed, kernel_settings(run.settings), "shear")
    near, _ = split.differences(split.near.shape[0] // 2, 15)
    assert near.shape == (split.near.shape[0] - 30, split.near.shape[1])
    back = pickle.loads(pickle.dumps(split))
    assert "_differences" not in back.__dict__ and "_spectra" not in back.__dict__
    assert np.array_equal(back.near, split.near) and back.bound == split.bound

"""Random rail roughness (issue 14, item 3): the realised spectrum is the target's within the scatter of one
realisation, and a seed is a rail: the same seed gives bitwise the same run.

The target is the limit of ISO 3095:2013 Fig. 2 (the same numbers as EN 15610:2009 Annex B.9.2).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import wheelflat as wf
from wheelflat import Flat, ParameterError
from wheelflat.inputs.rail import RailRoughness, parse_roughness
from wheelflat.inputs.roughness import ISO3095_LIMIT, TAPER, band_levels, process, realise


def test_iso_3095_fig_2_is_the_limit_as_printed():
    # the two ends and the knee of the printed curve: 17.1 dB at 40 cm, -5.0 at 3.15 cm, -11.0 at 3.15 mm
    assert len(ISO3095_LIMIT) == 22
    assert (ISO3095_LIMIT[0.40], ISO3095_LIMIT[0.0315], ISO3095_LIMIT[0.00315]) == (17.1, -5.0, -11.0)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_realised_band_levels_are_the_targets_within_the_scatter_of_one_realisation(seed):
    # a band holding n Fourier bins has a mean square that is the target's times a chi-square of 2n degrees
    # of freedom over 2n: its level scatters by 10 lg(e) / sqrt(n) = 4.34 / sqrt(n) dB (1 sigma). Every
    # band is held to 4 sigma (one of 16,000 bands would fail by chance), the mean over the 22 bands to
    # 4 sigma of a mean
    x, r = process(ISO3095_LIMIT, 20.0, seed)
    got = band_levels(x, r, ISO3095_LIMIT)
    z = []
    for wavelength, target in ISO3095_LIMIT.items():
        level, n = got[wavelength]
        sigma = 10 * math.log10(math.e) / math.sqrt(n)
        assert abs(level - target) <= 4 * sigma, (wavelength, level, target, n)
        z.append((level - target) / sigma)
    assert abs(np.mean(z)) <= 4 / math.sqrt(len(z))
    # and nothing outside the bands: the record's mean square is the sum of theirs
    total = sum(10 ** (level / 10) for level, _ in got.values()) * 1e-12
    assert np.mean(r[:-1] ** 2) == pytest.approx(total, rel=1e-9)


def test_the_offset_shifts_every_band_and_the_fade_only_touches_the_ends():
    x, r = process(ISO3095_LIMIT, 10.0, 7, offset_db=6.0)
    _, r0 = process(ISO3095_LIMIT, 10.0, 7)
    assert np.allclose(r, r0 * 10 ** (6 / 20), rtol=0, atol=1e-12 * np.max(np.abs(r)))  # the same draw, 6 dB up
    xf, rf = realise(ISO3095_LIMIT, 10.0, 7)
    middle = (xf > TAPER) & (xf < 10.0 - TAPER)
    assert np.array_equal(rf[middle], r0[middle]) and rf[0] == rf[-1] == 0.0


def test_a_seed_gives_bitwise_the_same_run_and_another_seed_another_rail():
    kw = {"speed_kmh": 80.0, "revolutions": 1.5, "flat": Flat(depth=0.0)}
    rough = {"start": 0.5, "length": 2.5}  # met whole within the window (x to 3.1 m)
    a = wf.simulate(rail=[RailRoughness(seed=11, **rough)], **kw)
    b = wf.simulate(rail=[RailRoughness(seed=11, **rough)], **kw)
    c = wf.simulate(rail=[RailRoughness(seed=12, **rough)], **kw)
    for name in ("r", "Q", "zw", "zc"):
        assert np.array_equal(a.series[name], b.series[name]), name
    assert not np.array_equal(a.series["r"], c.series["r"])
    assert a.provenance()["rail"][0]["seed"] == 11  # the seed is kept with the result
    # the rail at the ISO 3095 limit is smooth: the force stays within 20 % of the static load at 80 km/h
    assert (
        0.8
        < a.metrics["contact_force_min_N"] / a.wagon.static_load
        < a.metrics["contact_force_max_N"] / (a.wagon.static_load)
        < 1.2
    )


@pytest.mark.parametrize(
    "text, seed, needle",
    [
        ("iso9999", 0, "roughness spectrum 'iso9999' is not one of iso3095"),
        ("iso3095:offset=60", 0, r"roughness offset = 60.0 dB is outside the plausible \[-40, 40\] dB"),
        ("iso3095:length=0.5", 0, r"roughness length = 0.5 m is outside the plausible \[1.6, 200\] m"),
        ("iso3095:lenght=5", 0, "'lenght=5' is not one of offset="),
        ("iso3095", -1, "roughness seed = -1 is not a whole number >= 0"),
    ],
)
def test_bad_roughness_is_refused_in_one_line(text, seed, needle):
    with pytest.raises(ParameterError, match=needle) as e:
        parse_roughness(text, seed)
    assert "\n" not in str(e.value)

"""The Python API: keyword-only entry point, result object, provenance."""

from __future__ import annotations

import json

import numpy as np
import pytest

import wheelflat
from wheelflat import ParameterError, SolverSettings, Track


def test_simulate_result_object(tmp_path):
    res = wheelflat.simulate(revolutions=0.6)
    m = res.metrics
    assert m["contact_force_max_N"] > m["static_load_N"] > m["contact_force_min_N"]
    ds = res.to_dataset()
    assert set(ds.data_vars) >= {"Q", "dQ", "zc", "zw", "rail", "r", "friction", "elastic", "ac", "aw", "stuck"}
    assert ds["ac"].attrs["units"] == "m s-2"
    df = res.to_dataframe()
    assert "Q [N]" in df.columns and len(df) == ds.sizes["t"]
    paths = res.save(tmp_path)
    assert [p.name for p in paths] == ["run.nc", "run.json"]  # CSV only when asked (csv=True)
    doc = json.loads(paths[1].read_text())
    assert doc["parameters"]["track"]["rail_modulus"] == 210e9  # the name run --json uses too
    assert not list(tmp_path.glob(".*"))  # no temporary files left behind


def test_unknown_keyword_raises():
    with pytest.raises(TypeError):
        wheelflat.simulate(sped=30.0)  # type: ignore[call-arg]
    with pytest.raises(ParameterError, match="unknown parameter"):
        SolverSettings().replace(timestep=1e-5)


def test_unit_prefix_slip_is_caught_with_a_hint():
    from wheelflat import presets

    good = presets.track("ballasted-concrete").to_dict()
    good["rail_modulus"] = 210e6
    with pytest.raises(ParameterError, match=r"track.rail_modulus = 2.1e\+08 Pa.*did you mean 2.1e\+11 Pa"):
        Track(**good)


def test_plot_on_given_axes():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    res = wheelflat.simulate(revolutions=0.6)
    fig, ax = plt.subplots()
    assert res.plot(ax=ax) is ax
    fig4 = res.plot()
    assert len(fig4.axes) == 4  # whole window, zoom on the impact, displacements, suspension forces
    plt.close("all")


def test_green_function_can_be_reused():
    from wheelflat.solve.reference import track_green_function

    s = SolverSettings(revolutions=0.6)
    res = wheelflat.simulate(settings=s, solver="reference")
    G = track_green_function(res.track, res.speed, s)
    res2 = wheelflat.simulate(settings=s, green=G, solver="reference")
    assert np.array_equal(res.series["Q"], res2.series["Q"])
    with pytest.raises(ParameterError, match="green function"):
        wheelflat.simulate(settings=s, speed=20.0, green=G, solver="reference")
    with pytest.raises(ParameterError, match="green="):
        wheelflat.simulate(settings=s, green=G, solver="fast")

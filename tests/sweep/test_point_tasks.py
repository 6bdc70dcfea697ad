"""A signal study's fixed points read the split kernels that its task made once per speed (study.tasks.points_task),
handed to the batches (batch_task(points=...), track_points.give_splits) rather than made by each worker: in one
process, without Dask."""

from __future__ import annotations

import dataclasses

import numpy as np

from wheelflat import presets
from wheelflat.model.scenario import Scenario
from wheelflat.outputs.points import give_splits
from wheelflat.params.parameters import Contact, Flat, SolverSettings
from wheelflat.study.signals import SignalSpec
from wheelflat.study.tasks import batch_task, points_task
from wheelflat.track.kernel import track_kernel


def test_batches_read_the_points_split_kernels_they_are_given():
    s = SolverSettings(revolutions=1.2)
    case = Scenario(wagon=presets.wagon("esx-loaded"), track=presets.track("ballasted-concrete"),
                    contact=Contact(), flat=Flat(depth=0.5e-3), speed=100 / 3.6)  # fmt: skip
    spec = SignalSpec(("wild", "rail_acceleration"), wild_first_crib=-0.6, wild_cribs=2, rail_points=(0.0, 1.0))
    assert spec.point_quantities == ("shear", "acceleration")
    kernel = track_kernel(case.track, case.speed, s)
    points = points_task(case.track, case.speed, s, spec.point_quantities)
    try:
        alone = batch_task([("a", case)], s, kernel, spec)[0][2]
        given = batch_task([("a", case)], s, kernel, spec, points=points)[0][2]
        for name in alone:  # the same kernels: the same signals
            assert np.array_equal(alone[name], given[name]), name
        other = {q: dataclasses.replace(k, near=2 * k.near) for q, k in points.items()}
        doubled = batch_task([("a", case)], s, kernel, spec, points=other)[0][2]
        for name in alone:  # kernels given otherwise are the ones read
            assert not np.allclose(doubled[name], alone[name]), name
    finally:
        give_splits({})

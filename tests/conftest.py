"""Shared fixtures: presets and short, cheap runs."""

from __future__ import annotations

import warnings

import pytest

from wheelflat import presets


@pytest.fixture(autouse=True, scope="session")
def _private_kernel_cache(tmp_path_factory):
    # the fast solver's disk cache goes to a fresh folder, not the user's
    mp = pytest.MonkeyPatch()
    mp.setenv("WHEELFLAT_CACHE_DIR", str(tmp_path_factory.mktemp("kernel-cache")))
    yield
    mp.undo()


@pytest.fixture(autouse=True)
def _quiet_friction_warning():
    # The paper's presets have mu_s < mu_c (docs/paper.md, note 6); the warning is tested on its own.
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*friction_static.*below.*")
        yield


@pytest.fixture
def track():
    return presets.track("ballasted-concrete")


@pytest.fixture
def loaded():
    return presets.wagon("esx-loaded")


@pytest.fixture
def empty():
    return presets.wagon("esx-empty")

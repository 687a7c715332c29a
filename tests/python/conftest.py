"""Shared fixtures of the Python bindings' tests: the repository root and the FR3's 'ready' pose."""

import os
import pathlib

import numpy as np
import pytest

REPO = pathlib.Path(os.environ.get("SEMSAFE_DATA_DIR", pathlib.Path(__file__).resolve().parents[2]))

# models/fr3.xml keyframe 'ready' (src/core/fr3_spec.h kReady), rad.
READY = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture()
def ready():
    return READY.copy()

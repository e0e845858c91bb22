"""Markers for tests that need an optional dependency (skipped, with the reason, where it is missing)."""
from __future__ import annotations

import importlib.util

import pytest

#: MuJoCo (the extra ``sim``) is installed.
HAS_MUJOCO = importlib.util.find_spec("mujoco") is not None
try:
    import mujoco  # noqa: F401
except ModuleNotFoundError:
    HAS_MUJOCO = False

#: The test runs the MuJoCo simulation: skipped where MuJoCo is missing.
requires_mujoco = pytest.mark.skipif(not HAS_MUJOCO, reason="requires mujoco (pip install springgrasp[sim])")

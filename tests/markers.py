"""Markers for tests that need an optional dependency (skipped, with the reason, where it is missing)."""
from __future__ import annotations

import pytest

#: Why MuJoCo cannot be used here, or None where it can.
MUJOCO_MISSING: str | None = None
try:
    import mujoco  # noqa: F401
except ModuleNotFoundError:
    MUJOCO_MISSING = "requires mujoco (pip install springgrasp[sim])"
except (ImportError, OSError) as exc:  # installed but broken (a missing shared library, say)
    MUJOCO_MISSING = f"requires mujoco, which is installed but does not import: {exc}"
HAS_MUJOCO = MUJOCO_MISSING is None

#: The test runs the MuJoCo simulation: skipped, with the reason, where MuJoCo cannot be used.
requires_mujoco = pytest.mark.skipif(not HAS_MUJOCO, reason=MUJOCO_MISSING or "")

#: Why pymunk cannot be used here, or None where it can.
PYMUNK_MISSING: str | None = None
try:
    import pymunk  # noqa: F401
except ModuleNotFoundError:
    PYMUNK_MISSING = "requires pymunk (pip install springgrasp[sim])"
except (ImportError, OSError) as exc:  # installed but broken
    PYMUNK_MISSING = f"requires pymunk, which is installed but does not import: {exc}"
HAS_PYMUNK = PYMUNK_MISSING is None

#: The test runs the pymunk simulation: skipped, with the reason, where pymunk cannot be used.
requires_pymunk = pytest.mark.skipif(not HAS_PYMUNK, reason=PYMUNK_MISSING or "")

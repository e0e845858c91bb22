"""Shared helpers of the book's tables (private)."""
from __future__ import annotations

import math
from typing import Any

_GT3 = ("5-point", "4-point", "3-point")
_GT4 = ("5-point", "4-point", "3-point", "2-point")
_K = "N m/rad"


def _f(x: Any) -> float | None:
    """A finite float, or None."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _deg(x: Any) -> float | None:
    x = _f(x)
    return None if x is None else math.degrees(x)


_METRIC_NAMES = {"paper": "paper's rule (Eq. 63)", "coulomb": "Coulomb-aware, whole plane",
                 "coulomb_feasible": "Coulomb-aware, set-up states", "paper_feasible": "paper's rule, set-up states"}

"""springgrasp.book.designer: the designer's guide's tables."""
from __future__ import annotations

import math
from types import SimpleNamespace

from springgrasp.book.designer import robust_convergence


def test_robust_convergence_marks_each_grid_against_the_one_before() -> None:
    nan = math.nan
    crd = SimpleNamespace(
        history=[(3, {"3-point": (3.488, 0.381), "4-point": (2.484, 0.401)}),
                 (5, {"3-point": (nan, 0.0), "4-point": (2.484, 0.401)}),
                 (9, {"3-point": (nan, 0.0), "4-point": (2.484, 0.401)})],
        converged={"3-point": 5, "4-point": 3}, rtol=1e-3, atol=1e-4, spacing=(0.05, 0.05))
    t = robust_convergence(crd)
    assert t.column("as the grid before") == ["-", "-", "no", "yes", "yes", "yes"]
    assert t.column("K_worst")[2] is None  # no robust K: shown as missing, not as NaN
    assert "3-point from 5 x 5" in t.to_text()

"""Tables of the designer's guide."""
from __future__ import annotations

import math
from typing import Any

from .table import Column, Table

__all__ = ["robust_convergence"]

_K = "N m/rad"


def robust_convergence(crd: Any) -> Table:
    """How the robust design converges as the ``(mu, r_obj)`` samples are refined.

    One row per grid and grasp type: the robust K (the maximiser of the worst-case area; none
    where no single K keeps the grasp type for every sample), the worst-case area, and whether
    it agrees with the previous grid.

    Parameters
    ----------
    crd : springgrasp.robust.ConvergedRobustDesign
        A result of :func:`springgrasp.robust.converged_robust_design`.
    """
    rows = []
    prev = None
    for n, row in crd.history:
        for gt, (k, s) in row.items():
            if prev is None:
                same = "-"
            else:
                pk, ps = prev[gt]
                same = "yes" if ((math.isnan(k) and math.isnan(pk)) or
                                 (not math.isnan(k) and not math.isnan(pk) and
                                  abs(k - pk) <= crd.atol + crd.rtol * max(abs(k), abs(pk)) and
                                  abs(s - ps) <= crd.atol + crd.rtol * max(abs(s), abs(ps)))) else "no"
            rows.append([f"{n} x {n}", gt, None if math.isnan(k) else k, s, same])
        prev = row
    conv = ", ".join(f"{gt} from {n} x {n}" if n else f"{gt} not yet" for gt, n in crd.converged.items())
    return Table([Column("samples", align="left"), Column("grasp", align="left"), Column("K_worst", _K, "#.4g"),
                  Column("worst S", "rad", "#.3g"), Column("as the grid before", align="left")], rows,
                 notes=f"Converged (the same K_worst and worst S within {crd.rtol:g} relative, {crd.atol:g} absolute, "
                       f"on two successive grids): {conv}. Finest spacing: mu {crd.spacing[0]:.4g}, "
                       f"r_obj {crd.spacing[1]:.4g} L; a feature narrower than that is not resolved. "
                       "K_worst missing: no single K keeps the grasp type for every sample.")

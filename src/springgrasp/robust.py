"""A robust design whose answer does not depend on the sample count.

:func:`springgrasp.design.robust_design` takes the worst case over ``n x n`` samples of the
``(mu, r_obj)`` box. Its answer can change with ``n``: a sample added between two others may
close the intersection of the K ranges (the robust K disappears) or move the worst case.
:func:`converged_robust_design` refines the samples, ``n = 3, 5, 9, 17, ...`` (each grid
contains the previous one), until every grasp type's robust K and worst-case area agree between
two successive grids, and says how converged the answer is.

Convergence is judged on the samples only: a feature of ``S(K; mu, r_obj)`` narrower than the
finest spacing of the box would be missed; the spacing is reported with the result.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from ._validation import int_arg, real_scalar
from .design import DESIGN_GRASP_TYPES, RobustDesign, robust_design

__all__ = ["ConvergedRobustDesign", "converged_robust_design"]


def _same(a: float, b: float, rtol: float, atol: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= atol + rtol * max(abs(a), abs(b))


@dataclass
class ConvergedRobustDesign:
    """Result of :func:`converged_robust_design`.

    Attributes
    ----------
    design : RobustDesign
        The robust design on the finest grid computed.
    history : list of (int, dict)
        Per grid (samples per range ``n``): grasp type -> ``(K_worst, S_worst)``
        [N m/rad, rad]; ``K_worst`` is NaN where no single K keeps the grasp type for every
        sample.
    converged : dict of str to int or None
        Per grasp type, the ``n`` from which the answer did not change (None: it still
        changed on the finest grid).
    rtol, atol : float
        The agreement required between two successive grids (on K [N m/rad] and S [rad]).
    spacing : (float, float)
        Spacing of the finest grid in ``mu`` and in ``r_obj`` [L].
    """

    design: RobustDesign
    history: list = field(default_factory=list)
    converged: dict = field(default_factory=dict)
    rtol: float = 1e-3
    atol: float = 1e-4
    spacing: tuple = (math.nan, math.nan)

    @property
    def all_converged(self) -> bool:
        """True if every grasp type's answer agreed on the two finest grids."""
        return all(v is not None for v in self.converged.values())


def converged_robust_design(geometry=None, Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5, *,
                            mu_range: Sequence[float] | None = None, r_obj_range: Sequence[float] | None = None,
                            n_start: int = 3, n_max: int = 17, rtol: float = 1e-3, atol: float = 1e-4,
                            metric: str = "paper", n_k: int | None = None) -> ConvergedRobustDesign:
    """The robust design of :func:`springgrasp.design.robust_design`, its samples refined
    until its answer stops changing.

    The samples per range go ``n_start, 2 n_start - 1, ...`` (nested grids) up to ``n_max``;
    the refinement stops when, for every grasp type, the robust K ``K_worst`` [N m/rad] and
    the worst-case area ``S_worst`` [rad] agree with those of the previous grid within
    ``atol + rtol * max(|a|, |b|)`` (a missing robust K agrees only with a missing one).

    Parameters
    ----------
    geometry, Ta, mu, r_obj, mu_range, r_obj_range, metric, n_k
        As for :func:`springgrasp.design.robust_design`.
    n_start : int
        Samples per range of the first grid (>= 2).
    n_max : int
        Largest number of samples per range tried.
    rtol, atol : float
        Agreement between successive grids.

    Returns
    -------
    ConvergedRobustDesign
    """
    n_start = int_arg("n_start", n_start, 2)
    n_max = int_arg("n_max", n_max, n_start)
    rtol = real_scalar("rtol", rtol, nonnegative=True)
    atol = real_scalar("atol", atol, nonnegative=True)
    history: list = []
    converged: dict = {gt: None for gt in DESIGN_GRASP_TYPES}
    n, rd = n_start, None
    while n <= n_max:
        rd = robust_design(geometry, Ta, mu, r_obj, mu_range=mu_range, r_obj_range=r_obj_range,
                           n_mu=n, n_r=n, n_k=n_k, metric=metric)
        row = {gt: (float(r.K_worst), float(r.worst)) for gt, r in rd.grasp_types.items()}
        if history:
            prev_n, prev = history[-1]
            for gt in DESIGN_GRASP_TYPES:
                same = (_same(row[gt][0], prev[gt][0], rtol, atol) and _same(row[gt][1], prev[gt][1], rtol, atol))
                if not same:
                    converged[gt] = None
                elif converged[gt] is None:
                    converged[gt] = prev_n
        history.append((n, row))
        if len(history) > 1 and all(v is not None for v in converged.values()):
            break
        n = 2 * n - 1
    if len(history) == 1:
        converged = {gt: None for gt in DESIGN_GRASP_TYPES}

    def spacing(samples) -> float:
        return float(samples[1] - samples[0]) if len(samples) > 1 else 0.0

    return ConvergedRobustDesign(design=rd, history=history, converged=converged, rtol=rtol, atol=atol,
                                 spacing=(spacing(rd.mu_samples), spacing(rd.r_obj_samples)))

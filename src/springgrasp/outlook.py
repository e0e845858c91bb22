"""What a designed spring will do: the set-up its area assumes, whether the object
can rest on the palm in a 3-point grasp at the chosen ``K``, and how the choice
moves with the friction.

A design (:func:`springgrasp.design.design`) maximises an area that assumes a
set-up of the object: the paper's metric (Eq. 63) and the Coulomb-aware one
follow the object held in space (``"fixed"``); the palm-aware metric lets it
rest on the palm or lift from it (``"palm"``).  A gripper with a palm holds a
3-point grasp only inside the palm window of :func:`springgrasp.palm.palm_grasps`.
Where that window is empty at the chosen ``K`` the distal friction lifts the
object off the palm and a closing ends in a pinch between the distal phalanges
(the simulation chapter of the book shows it for the paper's and the four-bar
finger).  :func:`design_outlook` states this for every grasp type's pick, with
the ``K`` interval in which the window is open, a flag for a pick on the end of
its range and one for a range reaching ``K <= 0``, and ``K_opt`` at ``mu - 0.1``
and ``mu + 0.1``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validation import real_scalar
from .palm import palm_grasps, palm_k_interval

__all__ = ["SETUP_OF_METRIC", "PickOutlook", "Outlook", "design_outlook"]

#: The set-up of the object that each metric's area assumes.
SETUP_OF_METRIC = {"paper": "fixed", "coulomb": "fixed", "palm": "palm"}
#: A ``K_opt`` within this fraction of its range's width from an end counts as on the end.
END_FRACTION = 1e-3


@dataclass(frozen=True)
class PickOutlook:
    """The outlook of one grasp type's ``K_opt``.

    Attributes
    ----------
    grasp_type : str
    K_opt : float
        The design's pick [N m/rad] (NaN if the grasp type has none).
    palm_window : float
        Measure of the 3-point grasps on the palm at ``K_opt`` [rad of ``theta2``].
    palm_reason : str
        Why the window is empty (empty string when it is not).
    at_range_end : str
        ``"lower"`` or ``"upper"`` when ``K_opt`` lies on that end of the range, else ``""``.
    range_reaches_nonpositive : bool
        The grasp type's K range reaches ``K <= 0`` (searched on ``K >= 0`` only).
    K_opt_mu_minus, K_opt_mu_plus : float
        ``K_opt`` of the same metric at ``mu - 0.1`` (at least 0) and ``mu + 0.1`` [N m/rad]
        (NaN where the grasp type has no pick there).
    cliff : float
        The sampled ``K`` within one and a half sweep steps of ``K_opt`` at which the area falls below
        half of ``S_max`` [N m/rad]: ``K_opt`` is a knife edge (NaN when there is none).
    """

    grasp_type: str
    K_opt: float
    palm_window: float
    palm_reason: str
    at_range_end: str
    range_reaches_nonpositive: bool
    K_opt_mu_minus: float
    K_opt_mu_plus: float
    cliff: float = math.nan

    @property
    def pinches_on_a_palm(self) -> bool:
        """No 3-point grasp on the palm exists at ``K_opt``: with a palm, the closing lifts the object into a pinch."""
        return math.isfinite(self.K_opt) and self.palm_window == 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields (NaN as None)."""
        f = lambda v: v if isinstance(v, float) and math.isfinite(v) else None  # noqa: E731
        return {"K_opt": f(self.K_opt), "palm_window": self.palm_window, "palm_window_empty": self.pinches_on_a_palm,
                "palm_reason": self.palm_reason, "at_range_end": self.at_range_end or None,
                "range_reaches_nonpositive": self.range_reaches_nonpositive,
                "K_opt_mu_minus_0.1": f(self.K_opt_mu_minus), "K_opt_mu_plus_0.1": f(self.K_opt_mu_plus),
                "knife_edge_at": f(self.cliff)}


@dataclass(frozen=True)
class Outlook:
    """What a design will do (module docstring).

    Attributes
    ----------
    metric : str
    setup : str
        The set-up the metric's area assumes (:data:`SETUP_OF_METRIC`).
    palm_K_intervals : tuple of (float, float)
        The ``K`` [N m/rad] at which a 3-point grasp on the palm exists (:func:`springgrasp.palm.palm_k_interval`).
    picks : dict of str to PickOutlook
    mu_minus, mu_plus : float
        The friction coefficients of the sensitivity [dimensionless].
    """

    metric: str
    setup: str
    palm_K_intervals: tuple[tuple[float, float], ...]
    picks: dict[str, PickOutlook]
    mu_minus: float
    mu_plus: float

    def warnings(self) -> list[str]:
        """One sentence per thing the user must know about the picks."""
        out = []
        if self.setup == "fixed":
            out.append("the area assumes the object held in space (the paper's set-up); a gripper whose object "
                       "rests on a palm grasps in 3 points only where the palm window is open")
        for gt, p in self.picks.items():
            if not math.isfinite(p.K_opt):
                continue
            if gt == "3-point" and p.pinches_on_a_palm:
                out.append(f"3-point K_opt = {p.K_opt:.4g}: no 3-point grasp on the palm exists at this spring "
                           f"({p.palm_reason}); with a palm the closing lifts the object into a pinch")
            if p.at_range_end:
                out.append(f"{gt} K_opt = {p.K_opt:.4g} sits on the {p.at_range_end} end of its K range: "
                           "the area is largest there, so the range, not the area, chose it")
            if math.isfinite(p.cliff):
                out.append(f"{gt} K_opt = {p.K_opt:.4g} is a knife edge: the area falls below half its maximum at "
                           f"K = {p.cliff:.4g}; a spring a little off the design loses the grasp (see K_opt at "
                           "mu -+ 0.1, or design robustly with --mu-range)")
            if p.range_reaches_nonpositive:
                out.append(f"{gt}: the K range reaches K <= 0; it was searched on K >= 0 only")
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields (an unbounded interval end as None)."""
        f = lambda v: v if math.isfinite(v) else None  # noqa: E731
        return {"setup": self.setup, "palm_K_intervals": [[f(a), f(b)] for a, b in self.palm_K_intervals],
                "mu_sensitivity": [self.mu_minus, self.mu_plus],
                "grasp_types": {gt: p.to_dict() for gt, p in self.picks.items()}, "warnings": self.warnings()}


def _end_of(md) -> str:
    if not md.feasible or not math.isfinite(md.K_opt):
        return ""
    lo, hi = md.K_search
    tol = END_FRACTION * max(hi - lo, 1e-12)
    if md.grasp_type == "5-point":
        return ""
    if md.K_opt - lo <= tol:
        return "lower"
    if hi - md.K_opt <= tol:
        return "upper"
    return ""


def _cliff_of(md) -> float:
    """The sampled K next to ``K_opt`` where the area falls below half of ``S_max`` (NaN if none)."""
    if not md.feasible or md.grasp_type == "5-point" or not md.K.size or not md.S_max > 0:
        return math.nan
    near = np.abs(md.K - md.K_opt) <= 1.5 * md.resolution
    low = near & (md.S < 0.5 * md.S_max)
    if not low.any():
        return math.nan
    return float(md.K[low][np.argmin(np.abs(md.K[low] - md.K_opt))])


def design_outlook(d, *, sensitivity: bool = True) -> Outlook:
    """What the springs of a design will do (module docstring).

    Parameters
    ----------
    d : springgrasp.design.Design
        A result of :func:`springgrasp.design.design`.
    sensitivity : bool
        Also design at ``mu -+ 0.1`` (two more designs with the same metric).

    Returns
    -------
    Outlook
    """
    from .design import design

    mu = real_scalar("mu", d.mu, nonnegative=True)
    mu_m, mu_p = max(mu - 0.1, 0.0), mu + 0.1
    other = {}
    if sensitivity:
        for m in (mu_m, mu_p):
            other[m] = design(d.geometry, d.Ta, m, d.r_obj, metric=d.metric).grasp_types
    picks = {}
    for gt, md in d.grasp_types.items():
        K = float(md.K_opt) if md.feasible else math.nan
        if math.isfinite(K):
            w = palm_grasps(d.geometry, K=max(K, 0.0), Ta=d.Ta, mu=d.mu, r_obj=d.r_obj)
            meas, why = w.measure, w.reason
        else:
            meas, why = 0.0, ""
        ko = {m: (float(o[gt].K_opt) if o[gt].feasible else math.nan) for m, o in other.items()}
        picks[gt] = PickOutlook(gt, K, meas, why, _end_of(md), bool(md.feasible and md.K_min <= 0.0),
                                ko.get(mu_m, math.nan), ko.get(mu_p, math.nan), _cliff_of(md))
    return Outlook(d.metric, SETUP_OF_METRIC.get(d.metric, "fixed"),
                   palm_k_interval(d.geometry, d.Ta, d.mu, d.r_obj), picks, mu_m, mu_p)

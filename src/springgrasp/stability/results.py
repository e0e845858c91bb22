"""Result types of the stability analysis: the outcomes of the motion (their
codes and names, the one vocabulary of the library; the table "Outcomes of the
motion" of the book's nomenclature) and the stability region with its Eq. (63)
decomposition."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["STABLE", "TIP", "BASE", "LIMIT_LOW", "LIMIT_HIGH", "OUTSIDE", "STUCK", "RELEASE", "SINGULAR",
           "OUTCOME_NAMES", "OUTCOME_MEANINGS", "MOTION_OUTCOMES", "outcome_names", "StabilityRegion", "CurveSegments"]

#: Outcome codes of the motion (:mod:`springgrasp.stability.motion`).
STABLE, TIP, BASE, LIMIT_LOW, LIMIT_HIGH, OUTSIDE, STUCK, RELEASE, SINGULAR = range(9)
#: Name of each outcome code: the names every motion of the library reports
#: (:func:`springgrasp.sim.analytic.follow`, :func:`springgrasp.sim.analytic.coulomb_outcomes`).
OUTCOME_NAMES = {STABLE: "stable", STUCK: "stuck", BASE: "joint", TIP: "tip", LIMIT_LOW: "limit",
                 LIMIT_HIGH: "limit", RELEASE: "release", SINGULAR: "singular", OUTSIDE: "outside"}
#: The outcome names; ``"stall"`` (no code): :func:`springgrasp.sim.analytic.follow` gave up.
MOTION_OUTCOMES = ("stable", "stuck", "joint", "tip", "limit", "release", "singular", "stall", "outside")
#: What each outcome code means.
OUTCOME_MEANINGS = {
    STABLE: "stable (reaches the equilibrium)",
    STUCK: "held where it is by static friction (Coulomb rule)",
    TIP: "ejection: contact leaves the distal phalanx at the tip (p2 = L2)",
    BASE: "contact reaches the distal joint (p2 = 0)",
    LIMIT_LOW: "lower joint limit of theta2 reached",
    LIMIT_HIGH: "upper joint limit of theta2 reached",
    RELEASE: "released: the distal contact force F2 = T2 / p2 is not positive (Eq. 10)",
    SINGULAR: "the residual is not finite",
    OUTSIDE: "initial state not in the grasp-state domain",
}
_NAME_OF_CODE = np.array([OUTCOME_NAMES[c] for c in range(9)])


def outcome_names(codes: NDArray[np.integer]) -> NDArray[np.str_]:
    """The names (:data:`OUTCOME_NAMES`) of an array of outcome codes.

    Parameters
    ----------
    codes : ndarray of int
        Outcome codes.

    Returns
    -------
    ndarray of str
        Same shape.
    """
    return _NAME_OF_CODE[np.asarray(codes, dtype=np.intp)]


@dataclass(frozen=True)
class StabilityRegion:
    """The stability region at one stiffness, with its Eq. (63) decomposition.

    Attributes
    ----------
    grasp_type : str
    K, Ta : float
        Stiffness [N m/rad] and motor torque [N m].
    area : float
        ``S`` by method (a) [rad].
    C_star : float
        Largest ``C`` whose trajectory has a non-empty basin [L^2]; the
        bounding trajectory of Eq. (63).  NaN if the region is empty.
    kind : str
        ``"empty"``, ``"tangent"`` (bounding trajectory tangent to the curve),
        ``"truncated"`` (the curve exceeds ``L2``; the bounding trajectory
        passes through the point where it comes back below ``L2``) or
        ``"other"`` (the region is not of the single-hump form of Eq. 63, e.g.
        just after the hump touches ``L2`` the states under its top slide off
        the tip; then ``area_eq63 != area``).
    theta_i1, theta_i2, theta_i3 : float
        Limits of Eq. (63) [rad]: zero of the rising curve, contact point of
        the bounding trajectory with the curve, point where the bounding
        trajectory reaches ``p2 = L2``.
    p_i : float
        ``e(theta_i2)`` [L], the ``p_i`` of Eq. (64).
    eq63_terms : tuple of float
        The four integrals of Eq. (63) [rad] (``f``, ``g``, ``1``, ``C = 0``
        trajectory); ``area_eq63 = t1 + t2 + t3 - t4``.
    area_eq63 : float
        Eq. (63) with the corrected definitions [rad]; equals ``area`` when
        the region has the single-hump structure (tested).
    """

    grasp_type: str
    K: float
    Ta: float
    area: float
    C_star: float
    kind: str
    theta_i1: float
    theta_i2: float
    theta_i3: float
    p_i: float
    eq63_terms: tuple[float, float, float, float]
    area_eq63: float


@dataclass(frozen=True)
class CurveSegments:
    """The equilibrium curve inside the domain D at one or more ``K / Ta``, as
    straight pieces between table points (method a).

    Every array is flat, one entry per piece; ``row`` says which ``K / Ta``
    (index into the evaluated rows) the piece belongs to, pieces of one row in
    increasing ``theta2``.

    Attributes
    ----------
    row : ndarray of int
    theta_a, theta_b : ndarray
        Ends of the piece [rad].
    C_a, C_b : ndarray
        ``C(theta2, e)`` (Eq. 18 invariant) at the ends [L^2].
    open_a, open_b : ndarray of bool
        The end is an end of a connected part of the curve in D.
    """

    row: NDArray[np.intp]
    theta_a: NDArray[np.float64]
    theta_b: NDArray[np.float64]
    C_a: NDArray[np.float64]
    C_b: NDArray[np.float64]
    open_a: NDArray[np.bool_]
    open_b: NDArray[np.bool_]

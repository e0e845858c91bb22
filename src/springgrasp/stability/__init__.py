"""Stability regions in the grasp-state plane ``(theta2, p2 / L2)`` and their
area ``S(K)`` (Section 4.2, Eqs. 63-65), computed two independent ways.

Definitions (from the mechanics; the paper leaves them implicit)
----------------------------------------------------------------
**State and domain.**  A grasp state is ``(theta2, p2)``: distal joint angle
[rad] and distal contact position [L].  The admissible domain is::

    D = { theta_lo <= theta2 <= theta_top,  0 <= p2 <= L2,  C >= 0 }

with the Eq. (18) invariant ``C = p2^2 + 2 L1 p2 cos theta2``.  The joint
limits are ``theta_lo = 0`` (no hyperextension) and ``theta_hi = pi``
(folded), narrowed to the longest interval on which the linkage closes and
the transmission is regular; ``theta_top = min(theta_hi, arccos(-L2 / (2
L1)))`` is the largest ``theta2`` in D.  ``C >= 0`` is the lower boundary of
the paper's Eq. (63) (its last integral, ``p2 = -2 L1 cos theta2``, is the
``C = 0`` trajectory): the contact point lies outside the circle described
by the distal joint O2 about O1.  ``C`` is invariant along the motion, so the
motion never crosses ``C = 0``; states with ``C < 0`` are simply not in the
plane the paper considers.  This is a choice taken from Eq. (63), not a
consequence of the motion rule: for ``mu > 0`` the curve's falling part runs
below ``C = 0`` and the excluded states under it would, by the same rule,
slide up onto it (Table 1, mu = 0.5: 0.12 rad next to S = 0.43 rad for the
3-point optimum, 0.26 rad next to S = 0.51 rad for the 4-point one).

**Motion.**  Between equilibria the state moves along its trajectory
``C = const`` (Eq. 18, the contact point fixed in space).  The direction
follows from the sign of the equilibrium residual ``Q`` of
:mod:`springgrasp.equilibrium`: for the 3-point grasp ``Q = p1 p2 F1``, and by
virtual work the joint torques do positive work on the self-adaptive motion
in the direction in which ``theta1`` grows at the rate ``p1 F1``.  With the
contact point fixed, growing ``theta1`` means shrinking ``p2`` (in the
triangle O1 O2 P the angle at O1 opposite ``p2`` decreases), and along a
``C > 0`` trajectory also shrinking ``theta2``.  So:

* ``Q > 0`` (``F1 > 0``): the proximal phalanx closes onto the object,
  ``theta2`` and ``p2`` decrease;
* ``Q < 0`` (``F1 < 0``): the proximal phalanx opens, the contact slides
  towards the tip, ``theta2`` and ``p2`` increase;
* ``Q = 0``: equilibrium (Eq. 17).

The 4- and 5-point curves (Eqs. 16, 15) are treated with the same rule
applied to their residuals (``Q4 = p1 p2 (F1 C_F1 + F2 C_F2)`` with
``p1 = L1 - p2``; ``Q5 = p2 - (L1 - L0)``), as the paper does ("similar to
the method of the 3-point grasp type").

**Stability region.**  The set of states of D from which this motion reaches
an equilibrium (a sign change of ``Q`` along the trajectory) before the
contact leaves the distal phalanx at the tip (``p2 = L2``) or at the joint
(``p2 = 0``), or a joint limit is hit.  Along one trajectory the crossings of
the equilibrium curve alternate between repelling (``Q`` from + to - as
``theta2`` grows) and attracting ones; every interior segment flows to an
attracting crossing, so only the two end segments can fail: the leftmost if
``Q > 0`` at the left end, the rightmost if ``Q < 0`` at the right end.  The
**basin** of a trajectory is therefore one interval ``[lo(C), hi(C)]``:
``lo`` is the left end or the first crossing, ``hi`` the right end or the
last crossing, and it is empty if there is no crossing.

For a single hump ``e(theta2)`` this is exactly the paper's construction:
the region is bounded by the rising part of ``e`` (from its zero
``theta_i1`` to ``theta_i2``), the trajectory that touches ``e`` at
``theta_i2`` (the tangency, where ``C(theta2, e(theta2))`` is stationary
along ``e``; ``p_i`` of Eq. 64 is ``e(theta_i2)``), ``p2 = L2`` from
``theta_i3`` on, and the ``C = 0`` trajectory.  When the hump is truncated
by ``p2 = L2``, the bounding trajectory is the one through the point where
the curve comes back below ``L2`` (states above it slide off the tip before
they meet the falling part of the curve).

**Area** ``S`` is measured in the paper's plane ``(theta2 [rad], p2 / L2)``,
so ``S`` is in [rad] (the paper does not state units).

The two methods
---------------
The package keeps them apart:

* :mod:`~springgrasp.stability.plane` -- the plane's set-up shared by both:
  the domain D and the tabulated residual of the equilibrium;
* :mod:`~springgrasp.stability.boundary` -- method (a), the boundary integral
  of Eq. (63) built from the equilibrium curve and its crossings with the
  trajectories (:func:`stability_area` with ``method="boundary"``,
  :func:`stability_region`, :func:`in_stability_region`);
* :mod:`~springgrasp.stability.motion` -- method (b), following the motion of
  every cell centre of a grid (:func:`stability_area` with ``method="grid"``,
  :func:`classify_states`).  It imports nothing from ``boundary`` (tested):
  it uses neither the equilibrium curve nor the crossings, so the agreement
  of (a) and (b) is a real cross-check;
* :mod:`~springgrasp.stability.results` -- the result types.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import choice_arg, int_arg, real_array, real_scalar
from ..equilibrium import Theta1Rule
from ..equilibrium import _k_over_ta as _eq_k_over_ta
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry
from .plane import STABILITY_GRASP_TYPES, PlaneSetup
from .results import (
    BASE,
    LIMIT_HIGH,
    LIMIT_LOW,
    MOTION_OUTCOMES,
    OUTCOME_MEANINGS,
    OUTCOME_NAMES,
    OUTSIDE,
    RELEASE,
    SINGULAR,
    STABLE,
    STUCK,
    TIP,
    CurveSegments,
    StabilityRegion,
    outcome_names,
)

__all__ = [
    "STABLE",
    "TIP",
    "BASE",
    "LIMIT_LOW",
    "LIMIT_HIGH",
    "OUTSIDE",
    "STUCK",
    "RELEASE",
    "SINGULAR",
    "OUTCOME_NAMES",
    "OUTCOME_MEANINGS",
    "MOTION_OUTCOMES",
    "outcome_names",
    "STABILITY_GRASP_TYPES",
    "METRICS",
    "GraspPlane",
    "StabilityRegion",
    "CurveSegments",
    "grasp_plane",
    "stability_area",
    "stability_region",
    "classify_states",
    "in_stability_region",
]


class GraspPlane(PlaneSetup):
    """The grasp-state plane of one grasp type for one finger, friction and
    object, with both area methods attached.

    The set-up (:class:`~springgrasp.stability.plane.PlaneSetup`) is computed
    once; :meth:`area_boundary`, :meth:`in_region` and :meth:`region` are
    method (a) (:mod:`springgrasp.stability.boundary`), :meth:`classify` and
    :meth:`area_grid` method (b) (:mod:`springgrasp.stability.motion`).  The
    two modules share only the set-up, so their agreement is a cross-check.
    The parameters are those of the set-up (``geometry, grasp_type, mu, r_obj,
    theta1_rule, n_table, theta2_limits``; see
    :class:`~springgrasp.stability.plane.PlaneSetup`).
    """

    def area_boundary(self, K_over_Ta: ArrayLike, n_gauss: int = 24) -> NDArray[np.float64]:
        """Area ``S`` by method (a); see :func:`springgrasp.stability.boundary.area`."""
        from . import boundary

        k = real_array("K_over_Ta", K_over_Ta)
        return boundary.area(self, k, int_arg("n_gauss", n_gauss, 2))

    def in_region(self, theta2: ArrayLike, p2: ArrayLike, K_over_Ta: float) -> NDArray[np.bool_]:
        """Membership by method (a); see :func:`springgrasp.stability.boundary.in_region`."""
        from . import boundary

        return boundary.in_region(self, *_states(theta2, p2), real_scalar("K_over_Ta", K_over_Ta))

    def region(self, K: float, Ta: float = 1.0) -> Any:
        """The region at ``K`` with its Eq. (63) terms; see :func:`springgrasp.stability.boundary.region`."""
        from . import boundary

        return boundary.region(self, real_scalar("K", K, nonnegative=True), real_scalar("Ta", Ta, positive=True))

    def classify(self, theta2: ArrayLike, p2: ArrayLike, K_over_Ta: float, n_steps: int = 2000):
        """Outcome of the motion (method b); see :func:`springgrasp.stability.motion.classify`."""
        from . import motion

        return motion.classify(self, *_states(theta2, p2), real_scalar("K_over_Ta", K_over_Ta), int_arg("n_steps", n_steps, 4))

    def area_grid(self, K_over_Ta: ArrayLike, n_theta: int = 400, n_p: int | None = None,
                  n_steps: int | None = None) -> NDArray[np.float64]:
        """Area ``S`` by method (b); see :func:`springgrasp.stability.motion.area_grid`."""
        from . import motion

        k = real_array("K_over_Ta", K_over_Ta)
        n_theta = int_arg("n_theta", n_theta, 2)
        n_p = n_theta if n_p is None else int_arg("n_p", n_p, 2)
        n_steps = 4 * n_theta if n_steps is None else int_arg("n_steps", n_steps, 4)
        return motion.area_grid(self, k, n_theta, n_p, n_steps)


def grasp_plane(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
    **kw: Any,
) -> GraspPlane:
    """Build a :class:`GraspPlane`.

    Parameters
    ----------
    geometry : FingerGeometry or None
    grasp_type : {"3-point", "4-point", "5-point"}
    mu : float
        Friction coefficient (any sign).
    r_obj : float
        Object radius [L].
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    **kw :
        ``n_table``, ``theta2_limits`` of :class:`GraspPlane`.
    """
    return GraspPlane(geometry, grasp_type, mu, r_obj, theta1_rule=theta1_rule, **kw)

#: Methods of :func:`stability_area`.
METHODS = ("boundary", "grid")
#: Stability metrics of method (b): ``"paper"`` (the paper's construction),
#: ``"coulomb"`` (Coulomb sign rule, cylinder trajectory, release test) or ``"palm"``
#: (the object free with the palm present, 3-point plane: :mod:`springgrasp.stability.palm_motion`).
METRICS = ("paper", "coulomb", "palm")


def _k_over_ta(K: ArrayLike, Ta: Any) -> tuple[NDArray[np.float64], float]:
    Ta = real_scalar("Ta", Ta, positive=True)
    return _eq_k_over_ta(K, Ta), Ta


def _states(theta2: ArrayLike, p2: ArrayLike) -> list[NDArray[np.float64]]:
    """States ``(theta2 [rad], p2 [L])`` of the public functions, validated and broadcast."""
    return np.broadcast_arrays(real_array("theta2", theta2), real_array("p2", p2))


def _plane_at(geometry: FingerGeometry | None, grasp_type: str, K: Any, Ta: Any, mu: Any, r_obj: Any,
              theta1_rule: Theta1Rule) -> tuple[GraspPlane, float, float]:
    """The plane and the one stiffness ``K`` [N m/rad] and torque ``Ta`` [N m] of the public
    functions at one ``K``, validated."""
    K = real_scalar("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    return GraspPlane(geometry, grasp_type, mu, r_obj, theta1_rule=theta1_rule), K, Ta


def stability_area(
    geometry: FingerGeometry | None,
    grasp_type: str,
    K: ArrayLike,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
    method: str = "boundary",
    metric: str = "paper",
    n_gauss: int = 24,
    n_theta: int = 400,
    n_p: int | None = None,
    n_steps: int | None = None,
    levels: int = 0,
) -> NDArray[np.float64]:
    """Area ``S(K)`` of the stability region [rad], vectorised over ``K``.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``None`` takes :data:`springgrasp.TABLE1`.
    grasp_type : {"3-point", "4-point", "5-point"}
    K : array_like
        Spring stiffness [N m/rad].
    Ta : float
        Motor torque [N m], > 0.  ``S`` depends on ``K`` only via ``K / Ta``.
    mu, r_obj, theta1_rule :
        See :class:`~springgrasp.stability.plane.PlaneSetup`.
    method : {"boundary", "grid"}
        (a) boundary integral or (b) grid classification by following the motion.
    metric : {"paper", "coulomb"}
        Method (b) only: ``"paper"`` is the construction of the paper (the
        only one method (a) computes); ``"coulomb"`` follows the motion with
        the Coulomb sign rule, on the trajectories of a distal phalanx sliding
        on the cylinder of radius ``r_obj``, and ends it where ``F2 <= 0``
        (3- and 4-point grasps); ``"palm"`` counts the states whose motion,
        with the object free on the symmetry line and the palm present, ends
        in a 3-point grasp on the palm (3-point plane only;
        :mod:`springgrasp.stability.palm_motion`).
    n_gauss : int
        Method (a): Gauss-Legendre nodes per interval of ``sqrt(C)``.
    n_theta, n_p, n_steps : int
        Method (b): grid cells and lattice steps (``n_steps`` defaults to
        ``4 n_theta``).
    levels : int
        Method (b) with ``metric="coulomb"`` or ``"palm"``: splits of the cells at the
        region's boundary (default 0, the plain grid count; see
        :func:`springgrasp.stability.motion.area_grid_coulomb`).
    """
    k, Ta = _k_over_ta(K, Ta)
    method = choice_arg("method", method, METHODS)
    metric = choice_arg("metric", metric, METRICS)
    levels = int_arg("levels", levels, 0)
    if levels and not (method == "grid" and metric != "paper"):
        raise InvalidParameterError("levels", "the cells are split with method='grid', metric='coulomb' or 'palm' only")
    if levels > 6:
        raise InvalidParameterError("levels", "must be <= 6 (each level doubles the boundary's cells)")
    plane = GraspPlane(geometry, grasp_type, mu, r_obj, theta1_rule=theta1_rule)
    if method == "boundary":
        if metric != "paper":
            raise InvalidParameterError("metric", "method (a) computes the paper's metric only; use method='grid'")
        from . import boundary

        return boundary.area(plane, k, int_arg("n_gauss", n_gauss, 2))
    from . import motion

    n_theta = int_arg("n_theta", n_theta, 2)
    n_p = n_theta if n_p is None else int_arg("n_p", n_p, 2)
    n_steps = 4 * n_theta if n_steps is None else int_arg("n_steps", n_steps, 4)
    if metric == "coulomb":
        return motion.area_grid_coulomb(plane, k, n_theta, n_p, n_steps, levels)
    if metric == "palm":
        from . import palm_motion

        return palm_motion.area_grid_palm(plane, k, n_theta, n_p, levels)
    return motion.area_grid(plane, k, n_theta, n_p, n_steps)


def stability_region(
    geometry: FingerGeometry | None,
    grasp_type: str,
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
) -> StabilityRegion:
    """The stability region at one ``K`` with the terms of Eq. (63) (method a).

    Parameters
    ----------
    geometry : FingerGeometry or None
    grasp_type : {"3-point", "4-point", "5-point"}
    K : float
        Stiffness [N m/rad].
    Ta : float
        Motor torque [N m], > 0.
    mu, r_obj, theta1_rule :
        See :class:`~springgrasp.stability.plane.PlaneSetup`.

    Returns
    -------
    StabilityRegion
    """
    from . import boundary

    plane, K, Ta = _plane_at(geometry, grasp_type, K, Ta, mu, r_obj, theta1_rule)
    return boundary.region(plane, K, Ta)


def classify_states(
    theta2: ArrayLike,
    p2: ArrayLike,
    geometry: FingerGeometry | None,
    grasp_type: str,
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
    n_steps: int = 2000,
) -> tuple[NDArray[np.int8], NDArray[np.float64]]:
    """Outcome of the self-adaptive motion from initial states (method b); see
    :func:`springgrasp.stability.motion.classify`.

    Parameters
    ----------
    theta2, p2 : array_like
        Initial states [rad], [L].
    geometry : FingerGeometry or None
    grasp_type : {"3-point", "4-point", "5-point"}
    K : float
        Stiffness [N m/rad].
    Ta : float
        Motor torque [N m], > 0.
    mu, r_obj, theta1_rule :
        See :class:`~springgrasp.stability.plane.PlaneSetup`.
    n_steps : int
        Lattice steps of the motion across the ``theta2`` range.

    Returns
    -------
    outcome : ndarray of int8
    theta2_final : ndarray
    """
    from . import motion

    t, p = _states(theta2, p2)
    n_steps = int_arg("n_steps", n_steps, 4)
    plane, K, Ta = _plane_at(geometry, grasp_type, K, Ta, mu, r_obj, theta1_rule)
    return motion.classify(plane, t, p, K / Ta, n_steps)


def in_stability_region(
    theta2: ArrayLike,
    p2: ArrayLike,
    geometry: FingerGeometry | None,
    grasp_type: str,
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
) -> NDArray[np.bool_]:
    """Whether states lie in the stability region (from the basins of method a).

    Parameters
    ----------
    theta2, p2 : array_like
        States [rad], [L].
    geometry : FingerGeometry or None
    grasp_type : {"3-point", "4-point", "5-point"}
    K : float
        Stiffness [N m/rad].
    Ta : float
        Motor torque [N m], > 0.
    mu, r_obj, theta1_rule :
        See :class:`~springgrasp.stability.plane.PlaneSetup`.

    Returns
    -------
    ndarray of bool
    """
    from . import boundary

    t, p = _states(theta2, p2)
    plane, K, Ta = _plane_at(geometry, grasp_type, K, Ta, mu, r_obj, theta1_rule)
    return boundary.in_region(plane, t, p, K / Ta)

"""Bounds of the torque ratio ``R = T2 / T1`` per grasp type (Section 3.2, Eqs. 33-62).

Every bound is a pose at which one contact force of the grasp type vanishes,
re-derived here from the contact constraints (19)-(20), the contact forces of
Eq. (8) and the palm balance of Eqs. (12)-(14).  With ``T1 > 0``:

* ``F1 = T1 / p1 * (1 - R (p2 + L1 G) / p2)``, ``F2 = T1 R / p2`` (Eq. 8),
  ``G = cos th2 + mu sin th2``;
* ``F_palm = -2 (F1 C_F1 + F2 C_F2)`` (Eq. 12 with ``F_obj,y = 0``),
  ``C_F1 = cos th1 + mu sin th1`` (Eq. 13),
  ``C_F2 = cos(th1 + th2) - mu sin(th1 + th2)`` (Eq. 14).

``F1 = 0`` gives ``R = p2 / (p2 + L1 G)`` (Eqs. 35-36, 43, 55, 61);
``F_palm = 0`` with both phalanges in contact gives
``R = p2 C_F1 / ((p2 + L1 G) C_F1 - p1 C_F2)`` (Eqs. 37, 42); ``F1 = 0`` and
``F_palm = 0`` together give ``C_F2 = 0``, i.e. ``theta1 + theta2 =
arccot(mu)`` (the poses of Eqs. 49-54 and 56-60).

Each bound is returned as a :class:`BoundPose` with the pose at which it
occurs and a ``feasible`` mask with a ``reason``; an impossible grasp type or
bound is a result, not an error.  Everything broadcasts over ``mu`` and
``r_obj``.

``variant="printed"`` evaluates the formulas as printed in the paper, for a
comparison table.  Where they differ from the derivation:

* Eq. (37): printed ``R5min > 0`` (i.e. 0) for ``r_obj <= L0``; derived: the
  lower limit is 0 exactly when ``C_F1 <= 0`` (same thing for ``mu = 0``).
* Eq. (42): printed ``L1 (cos th1 + mu sin th1)`` where the derivation gives
  ``L1 G = L1 (cos th2 + mu sin th2)`` (Table 1, ``mu = 0.5``,
  ``r_obj = 1.5``: printed 0.22225, derived 0.21728).
* Eq. (47): wrong sign in front of ``L2 H3`` (see
  :mod:`springgrasp.grasptypes`).
* Eqs. (49)-(54): dimensionally inconsistent as printed (e.g. ``L0^2`` next
  to ``r_obj (1 + 2 mu^2)``).  The intended closed form, derived here, is
  ``sin th2 = (r (1 + mu^2) - H4) / (L1 (1 + mu^2))``,
  ``cos th2 = sqrt(1 - sin^2 th2)``,
  ``p2 = (r - L0 mu) / sqrt(1 + mu^2) - L1 cos th2`` with
  ``H4 = (L0 + r mu) sqrt(1 + mu^2)``; it reproduces the structure of the
  printed Eqs. (49)-(51) once ``H4 = (L0 + r mu) sqrt(1 + mu^2)``,
  ``H5 = L1^2 r (L0 + r mu) (1 + mu^2)^(3/2)``, ``2 L0 r -> 2 L0 r mu``,
  ``r (1 + 2 mu^2) -> r^2 (1 + 2 mu^2)``, and ``H4 -> H5``,
  ``(1 + mu)^2 -> (1 + mu^2)^2`` in Eq. (50).  The printed variant evaluates
  the equations literally.
* Eqs. (56)-(60): as printed, ``H9`` is the square root of
  ``-(1 + mu^2) (L1 sin th1)^2 <= 0`` and the outer square root of Eq. (56)
  that of ``-L1^2 (1 + mu^2) H7 H9``: no real value.  The intended term is
  ``sqrt(-L1^2 (1 + mu^2) H7^2 H9^2) = L1 (1 + mu^2) H7 |L1 sin th1|``; with
  it the printed signs (``-`` in Eq. 56, ``+ mu`` in Eq. 57) select the
  solution with O2 *below* the palm (``theta1 < 0``), and Eq. (56) lacks the
  factor ``(1 + mu^2)`` of the ``L0 L1 mu H7`` term that Eq. (57) has.  The
  printed variant evaluates them literally (infeasible: undefined).

Units: ``R`` [1]; ``r_obj, p1, p2`` [L]; angles [rad]; ``mu`` [1].
A ``geometry`` argument of None means :data:`springgrasp.TABLE1`.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._docstrings import with_sections
from ._validation import real_array
from .errors import InvalidParameterError
from .geometry import FingerGeometry
from .statics import _c_f1, _c_f2, _friction_lever, _friction_lever_cs
from .grasptypes import (
    GRASP_TYPES,
    Pose,
    TOL,
    _MEMO,
    _check_pose,
    _Checks,
    _enveloping,
    _five_point,
    _geometry,
    _grasp_feasibility,
    _memoized,
    _three_point_max,
    _variant,
    _with_checks,
    _ew,
    r_obj5_max,
)

__all__ = [
    "BoundPose",
    "r5_max",
    "r5_min",
    "r4_max",
    "r4_min",
    "r3_max",
    "r3_min",
    "r2_max",
    "r2_min",
    "r_bounds",
]


@dataclass(frozen=True)
class BoundPose:
    """One bound of ``R`` with the pose at which it occurs (arrays, broadcast shape of ``mu`` and ``r_obj``).

    Attributes
    ----------
    R : ndarray
        The bound of ``R = T2 / T1`` [dimensionless].  ``0`` for a lower bound
        that is not active (every small ``R > 0`` is admissible), ``inf`` for
        an upper bound that is not active (``R5max`` when ``F1 > 0`` for every
        ``R``); both cases carry a ``"note: ..."`` in ``reason``.
    pose : Pose
        The pose at which the bound occurs (:class:`springgrasp.grasptypes.Pose`),
        its ``feasible`` and ``reason`` those of the bound: the grasp type can hold
        this object and the bound's pose exists, is admissible (joint ranges,
        contacts on the phalanges, no overlap of the two fingers, no phalanx
        cutting into the object) and has non-negative contact forces at ``R``.
        Where ``feasible`` is False the numbers are diagnostic only (possibly NaN);
        ``p1`` is NaN where the pose has no proximal contact (``R3max``, ``R2max``,
        ``R3min`` for ``r_obj > r_obj,5``; ``R3min`` for ``r_obj <= r_obj,5`` is
        the 5-point pose, where the proximal contact carries ``F1 = 0``).
        Its fields are also attributes of the bound (``bound.theta1``).
    grasp_type : str
        ``"5-point"`` ... ``"2-point"``.
    bound : str
        ``"min"`` or ``"max"``.
    variant : str
        ``"derived"`` or ``"printed"``.
    equations : str
        Equations of the paper the bound implements.
    """

    R: NDArray[np.float64]
    pose: Pose
    grasp_type: str = ""
    bound: str = ""
    variant: str = "derived"
    equations: str = ""

    #: The pose's fields [rad, L, bool, str], as attributes of the bound.
    theta1 = property(lambda self: self.pose.theta1, doc="Proximal joint angle of the pose [rad].")
    theta2 = property(lambda self: self.pose.theta2, doc="Distal joint angle of the pose [rad].")
    p1 = property(lambda self: self.pose.p1, doc="Proximal contact distance [L]; NaN without a proximal contact.")
    p2 = property(lambda self: self.pose.p2, doc="Distal contact distance [L].")
    y_obj = property(lambda self: self.pose.y_obj, doc="Height of the object's centre above the palm [L].")
    feasible = property(lambda self: self.pose.feasible, doc="The bound exists here (see ``pose``).")
    reason = property(lambda self: self.pose.reason, doc="Why not, where not feasible; else ``\"\"`` or a note.")


# --------------------------------------------------------------------------- shared pieces
def _quiet(fn):
    """Run a bound in ``np.errstate(all="ignore")``: undefined values become NaN and are
    reported through ``feasible``/``reason``, never as warnings (e.g. for huge ``mu``)."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)

    return wrapper


def _shared(fn):
    """Inside :func:`r_bounds` (all bounds for the same inputs) compute each bound once:
    several bounds are built from others (Eqs. 38, 55, 62)."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        memo = _MEMO.get()
        if memo is None:
            return fn(*args, **kwargs)
        key = ("bound", fn.__name__)
        if key not in memo:
            memo[key] = fn(*args, **kwargs)
        return memo[key]

    return wrapper


def _inputs(geometry: Any, mu: ArrayLike, r_obj: ArrayLike, variant: Any):
    g = _geometry(geometry)
    variant = _variant(variant)
    mu_a = real_array("mu", mu, nonnegative=True)
    r_a = real_array("r_obj", r_obj, positive=True)
    return (g, variant, *_broadcast(mu_a, r_a))


def _broadcast(mu_a: NDArray, r_a: NDArray) -> tuple[NDArray, NDArray]:
    try:
        shape = np.broadcast_shapes(mu_a.shape, r_a.shape)
    except ValueError:
        raise InvalidParameterError("r_obj", f"shape {r_a.shape} does not broadcast with the shape {mu_a.shape} of mu") from None
    return np.array(np.broadcast_to(mu_a, shape)), np.array(np.broadcast_to(r_a, shape))


def _eq35(L1: float, p2, G):
    """Numerator and denominator of ``R = p2 / (p2 + L1 G)``: ``F1 = 0`` in Eq. (8)
    (Eq. 35), the form of Eqs. 36, 43, 55 and 61; trusts its input (any sign of ``mu`` in ``G``)."""
    return p2, p2 + L1 * G


def _eq37(L1: float, p1, p2, G, cf1, cf2):
    """Numerator and denominator of Eq. (37), ``R = p2 C_F1 / ((p2 + L1 G) C_F1 - p1 C_F2)``
    (``F_palm = 0`` in Eq. 12 with Eq. 8); trusts its input."""
    return p2 * cf1, (p2 + L1 * G) * cf1 - p1 * cf2


def _eq42(L1: float, p2, lever, cf1, mu):
    """Numerator and denominator of Eq. (42), ``R = p2 C_F1 / ((p2 + L1 lever) C_F1 + mu (L1 - p2))``
    (Eq. 37 with ``C_F2 = -mu`` and ``p1 = L1 - p2``); ``lever`` is ``G`` (re-derived) or
    ``C_F1`` (as printed); trusts its input."""
    return p2 * cf1, (p2 + L1 * lever) * cf1 + mu * (L1 - p2)


def _force_terms(g: FingerGeometry, mu, th1, th2, p1, p2, R):
    """Contact forces per unit ``T1``, scaled to avoid dividing by ``p1``, ``p2``.

    Returns ``(p1 p2 F1, p2 F2, p1 p2 F_palm) / T1`` from Eqs. (8), (12)-(14);
    with ``p1 = 1`` where there is no proximal contact.
    """
    G = _ew(_friction_lever, th2, mu)
    cf1 = _ew(_c_f1, th1, mu)  # Eq. 13
    cf2 = _ew(_c_f2, th1, th2, mu)  # Eq. 14
    f1 = p2 - R * (p2 + g.L1 * G)  # Eq. 8, first row times p1 p2 / T1
    f2 = R  # Eq. 8, second row times p2 / T1
    fpalm = -2.0 * (f1 * cf1 + p1 * f2 * cf2)  # Eq. 12 with F_obj,y = 0, times p1 p2 / T1
    return f1, f2, fpalm


def _force_checks(checks: _Checks, g: FingerGeometry, mu, pose, R, *, f1_zero: bool, palm: bool) -> None:
    """Non-negative contact forces at ``(pose, R)`` (finite ``R`` only)."""
    fin = np.isfinite(R)
    Rs = np.where(fin, R, 0.0)
    p1 = pose["p1"] if not f1_zero else np.ones_like(Rs)
    with np.errstate(invalid="ignore"):
        f1, f2, fpalm = _force_terms(g, mu, pose["theta1"], pose["theta2"], p1, pose["p2"], Rs)
        tol = TOL * max(g.L0, g.L1, g.L2) * (1.0 + np.abs(Rs)) * (1.0 + mu)
        checks.fail(fin & (Rs < -TOL), "R < 0: the distal contact force F2 would be negative")
        if not f1_zero:
            checks.fail(fin & (f1 < -tol), "F1 < 0 at this R: the R range of the grasp type is empty here")
        if palm:
            checks.fail(fin & (fpalm < -tol), "F_palm < 0 at this R: the R range of the grasp type is empty here")


def _bound(pose, R, checks: _Checks, gt: str, which: str, variant: str, eqs: str) -> BoundPose:
    return _with_checks(BoundPose(
        R=np.asarray(R, dtype=float),
        pose=Pose(*(np.asarray(pose[k], dtype=float) for k in ("theta1", "theta2", "p1", "p2", "y_obj")),
                  feasible=checks.feasible, reason=checks.reason),
        grasp_type=gt,
        bound=which,
        variant=variant,
        equations=eqs,
    ), checks)


def _type_checks(g: FingerGeometry, r, gt: str, variant: str) -> _Checks:
    gf = _memoized(("grasp_feasibility", variant), lambda: _grasp_feasibility(g, r, variant))[gt]
    ch = _Checks.of(gf)
    ch.code[ch.feasible] = 0  # failures only, no notes
    return ch


def _select(mask, a: BoundPose, b: BoundPose, gt: str, which: str, variant: str, eqs: str, checks: _Checks) -> BoundPose:
    """Elementwise ``a`` where ``mask`` else ``b``; failures of the chosen one go into ``checks``."""
    pick = {k: np.where(mask, getattr(a, k), getattr(b, k)) for k in ("theta1", "theta2", "p1", "p2", "y_obj")}
    R = np.where(mask, a.R, b.R)
    ca, cb = _Checks.of(a), _Checks.of(b)
    checks.absorb(mask, ca)
    checks.absorb(~mask, cb)
    return _bound(pick, R, checks, gt, which, variant, eqs)


def _r_split(g: FingerGeometry) -> float:
    """``r_obj,5`` of Eq. (24) as the case split of Eqs. (55), (62).

    ``+inf`` if ``L1 > L0 + L2`` (no 5-point and no 3-point grasp), ``0`` if
    ``L1 < L0`` (no 5-point and no 4-point grasp).
    """
    r5 = r_obj5_max(g)
    if math.isfinite(r5):
        return r5
    return math.inf if g.L1 > g.L0 + g.L2 else 0.0


# --------------------------------------------------------------------------- the public bounds
#: The parameters of every public bound and of :func:`r_bounds`.
_PARAMETERS = """
    Parameters
    ----------
    geometry : FingerGeometry or None
        Finger geometry; only ``L0``, ``L1``, ``L2`` [L] are used (not the linkage).
    mu : array_like
        Static friction coefficient [dimensionless], ``>= 0``.
    r_obj : array_like
        Object radius [L], ``> 0``; broadcasts with ``mu``.
    variant : {"derived", "printed"}, default "derived"
        R bounds re-derived (default) or as printed in the paper.
"""
_BOUND_RETURNS = """
    Returns
    -------
    BoundPose
        The bound ``R`` [dimensionless] with its pose (angles [rad], contact
        locations [L]), ``feasible`` and ``reason``.
"""
_RAISES = """
    Raises
    ------
    InvalidParameterError
        Non-finite ``mu`` or ``r_obj``, ``mu < 0``, ``r_obj <= 0``, shapes
        that do not broadcast, unknown ``variant``, invalid geometry.
"""


# --------------------------------------------------------------------------- 5-point
@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r5_max(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Upper bound of R in the 5-point grasp, Eqs. (35)-(36).

    At the 5-point pose (Eqs. 15, 22-23, 33-34: ``p1 = L0``, ``p2 = L1 - L0``,
    ``Y_obj = r_obj``) the proximal force vanishes, ``F1 = 0`` (Eq. 35):

    ``R5max = (L1 - L0) / (L1 - L0 + L1 (cos th2 + mu sin th2))``  (Eq. 36).

    If ``L1 - L0 + L1 G <= 0`` (small objects, ``theta2 > pi/2``) ``F1`` is
    positive for every ``R``: ``R5max = inf`` with a note.  Both variants are
    the same (Eq. 36 is correct).

    """
    return _r5_max(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r5_max(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r5_max`: trusts its input."""
    pose, checks = _five_point(g, r)
    with np.errstate(invalid="ignore", divide="ignore"):
        G = _ew(_friction_lever, pose["theta2"], mu)
        num, den = _eq35(g.L1, pose["p2"], G)  # F1 = 0  <=>  R (p2 + L1 G) = p2
        R = np.where(den > 0, num / np.where(den > 0, den, 1.0), np.inf)  # Eq. 36
    checks.note(den <= 0, "p2 + L1 G <= 0: F1 > 0 for every R, no upper limit (R5max = inf)")
    _force_checks(checks, g, mu, pose, R, f1_zero=False, palm=True)
    return _bound(pose, R, checks, "5-point", "max", variant, "Eqs. 15, 22-23, 33-36")


@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r5_min(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Lower bound of R in the 5-point grasp, Eq. (37).

    At the 5-point pose the palm force vanishes, ``F_palm = 0`` in Eq. (12):
    ``F1 C_F1 + F2 C_F2 = 0`` with Eq. (8) gives

    ``R5min = (L1 - L0) C_F1 / ((L1 - L0 + L1 (cos th2 + mu sin th2)) C_F1 - L0 C_F2)``.

    ``F_palm`` at ``R -> 0`` is ``-2 T1 C_F1 / p1``, so the bound is active
    only where ``C_F1 > 0``; where ``C_F1 <= 0`` every small ``R`` keeps the
    palm contact and ``R5min = 0`` (note).  The paper states the case split
    as ``r_obj <= L0`` ("``R5min > 0``"), which is ``C_F1 <= 0`` for
    ``mu = 0`` only; ``variant="printed"`` uses ``r_obj <= L0``.  Where
    ``C_F1 > 0`` and the denominator is ``<= 0`` no ``R > 0`` loads the palm:
    infeasible.

    """
    return _r5_min(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r5_min(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r5_min`: trusts its input."""
    pose, checks = _five_point(g, r)
    th1, th2, p1, p2 = pose["theta1"], pose["theta2"], pose["p1"], pose["p2"]
    with np.errstate(invalid="ignore", divide="ignore"):
        G = _ew(_friction_lever, th2, mu)
        cf1 = _ew(_c_f1, th1, mu)  # Eq. 13
        cf2 = _ew(_c_f2, th1, th2, mu)  # Eq. 14
        num, den = _eq37(g.L1, p1, p2, G, cf1, cf2)
        formula = num / den  # Eq. 37, second case
        if variant == "derived":
            inactive = cf1 <= 0
            checks.fail(~inactive & ~(den > 0), "C_F1 > 0 and (p2 + L1 G) C_F1 - p1 C_F2 <= 0: F_palm < 0 for every R > 0")
            checks.note(inactive, "C_F1 <= 0: the palm stays loaded for every small R > 0 (R5min = 0)")
        else:
            inactive = r <= g.L0  # Eq. 37, first case as printed
            checks.note(inactive, "Eq. 37 as printed: R5min > 0 for r_obj <= L0 (taken as 0)")
        R = np.where(inactive, 0.0, formula)
    _force_checks(checks, g, mu, pose, R, f1_zero=False, palm=True)
    return _bound(pose, R, checks, "5-point", "min", variant, "Eqs. 12-15, 22-23, 33-34, 37")


# --------------------------------------------------------------------------- 4-point
@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r4_max(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Upper bound of R in the 4-point grasp, Eq. (38): ``R4max = R5min`` if ``L1 <= L0 + L2``.

    As R grows the 4-point grasp pulls the object onto the palm; it becomes a
    5-point grasp with ``F_palm = 0``, i.e. :func:`r5_min` at the 5-point pose.
    For ``L1 > L0 + L2`` the paper attributes the limit to closing ejection
    and gives no formula: infeasible with that reason.

    """
    return _r4_max(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r4_max(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r4_max`: trusts its input."""
    b = _r5_min(g, variant, mu, r)
    checks = _type_checks(g, r, "4-point", variant)
    checks.fail(np.full(r.shape, g.L1 > g.L0 + g.L2),
                "Eq. 38 gives R4max only for L1 <= L0 + L2 (otherwise closing ejection, no formula in the paper)")
    sub = _Checks.of(b)
    checks.absorb(np.ones(r.shape, dtype=bool), sub)
    pose = {k: getattr(b, k) for k in ("theta1", "theta2", "p1", "p2", "y_obj")}
    return _bound(pose, b.R, checks, "4-point", "max", variant, "Eq. 38 (= Eq. 37)")


@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r4_min(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Lower bound of R in the 4-point grasp, Eqs. (39)-(42).

    The fingers envelope the object, ``theta1 + theta2 = pi/2`` (pose of
    Eqs. 39-41, ``p1 = L1 - p2``), and ``F_palm = 0`` (Eq. 12).  With
    ``C_F2 = cos(pi/2) - mu sin(pi/2) = -mu`` (Eq. 14):

    ``R4min = p2 C_F1 / ((p2 + L1 G) C_F1 + mu (L1 - p2))``,
    ``C_F1 = cos th1 + mu sin th1``, ``G = cos th2 + mu sin th2``.

    Eq. (42) as printed has ``L1 (cos th1 + mu sin th1)`` in place of
    ``L1 G`` - a misprint (``variant="printed"`` keeps it).  Table 1,
    ``mu = 0.5``, ``r_obj = 1.5``: printed 0.22225, derived 0.21728.

    """
    return _r4_min(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r4_min(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r4_min`: trusts its input."""
    pose, checks = _enveloping(g, r)
    th1, th2, p2 = pose["theta1"], pose["theta2"], pose["p2"]
    with np.errstate(invalid="ignore", divide="ignore"):
        cf1 = _ew(_c_f1, th1, mu)  # Eq. 13
        G = _ew(_friction_lever, th2, mu)  # lever of F2 about O1 (Eq. 2)
        lever = G if variant == "derived" else cf1  # Eq. 42 printed: L1 (c1 + mu s1)
        num, den = _eq42(g.L1, p2, lever, cf1, mu)
        R = num / den  # Eq. 42
    checks.fail(~(den > 0), "denominator of Eq. 42 <= 0")
    _force_checks(checks, g, mu, pose, R, f1_zero=False, palm=False)
    eq = "Eqs. 12-14, 39-42 (Eq. 42 re-derived)" if variant == "derived" else "Eqs. 39-42 (Eq. 42 as printed)"
    return _bound(pose, R, checks, "4-point", "min", variant, eq)


# --------------------------------------------------------------------------- 3-point
@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r3_max(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Upper bound of R in the 3-point grasp, Eq. (43): ``R3max = p2 / (p2 + L1 G)``.

    ``F1 = 0`` (Eq. 35) at the 3-point pose of
    :func:`springgrasp.grasptypes.three_point_max_pose`: ``theta1 = 0``,
    ``p2 = L0 + L1`` if ``L1 <= L2 - L0`` (Eqs. 44-45), else ``p2 = L2``
    (Eqs. 46-48).  ``variant="printed"`` uses the misprinted Eq. (47) for
    ``sin th2`` in ``G``; the pose itself (Eq. 46 and the geometry) is the
    same in both variants.  Infeasible where ``p2 + L1 G <= 0`` (``F1 = 0``
    needs ``R <= 0``) or the palm force would be negative (``C_F2 > 0``).

    """
    return _r3_max(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r3_max(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r3_max`: trusts its input."""
    pose, c2, s2, checks = _three_point_max(g, r, variant)
    with np.errstate(invalid="ignore", divide="ignore"):
        num, den = _eq35(g.L1, pose["p2"], _friction_lever_cs(c2, s2, mu))
        R = num / den  # Eq. 43
    checks.fail(~(den > 0), "p2 + L1 G <= 0: F1 = 0 (Eq. 35) would need R <= 0")
    _force_checks(checks, g, mu, pose, R, f1_zero=True, palm=True)
    if g.L1 <= g.L2 - g.L0:
        eq = "Eqs. 35, 43-45"
    else:
        eq = "Eqs. 35, 43, 46-48" + (" (Eq. 47 re-derived)" if variant == "derived" else " (Eq. 47 as printed)")
    return _bound(pose, R, checks, "3-point", "max", variant, eq)


def _palm_loss_three_point(g: FingerGeometry, mu, r, variant: str):
    """3-point pose with ``F1 = 0`` and ``F_palm = 0`` (``C_F2 = 0``), ``Y_obj = r`` (Eqs. 49-54)."""
    L0, L1 = g.L0, g.L1
    th12 = _ew(np.arctan2, 1.0, mu)  # C_F2 = 0 (Eq. 14): cot(th1 + th2) = mu
    with np.errstate(invalid="ignore", divide="ignore"):
        if variant == "derived":
            sq = _ew(np.hypot, 1.0, mu)  # sqrt(1 + mu^2)
            # Eq. 50, corrected: (r (1 + mu^2) - H4) / (L1 (1 + mu^2)), H4 = (L0 + r mu) sqrt(1 + mu^2)
            s2 = (r - (L0 + r * mu) / sq) / L1
            c2 = np.sqrt(1.0 - s2**2)  # Eq. 49, corrected (the root with O2 above the palm)
            p2 = (r - L0 * mu) / sq - L1 * c2  # Eq. 51, corrected
            th2 = np.arctan2(s2, c2)
        else:
            H4 = np.sqrt((L0 + r * mu) * (1 + mu**2))  # Eq. 52 as printed
            c2 = np.sqrt(1 + (-(L0**2) - 2 * L0 * r + 2 * r * H4 - r * (1 + 2 * mu**2)) / (L1**2 * (1 + mu**2)))  # Eq. 49
            s2 = (L1**2 * r**2 * (1 + mu) ** 2 - H4) / (L1**3 * r * (1 + mu**2) ** 2)  # Eq. 50 as printed
            H5 = np.sqrt(L1**4 * r**2 * (L0 + r * mu) * (1 + mu) ** 3)  # Eq. 53 as printed
            H6 = (1 + mu**2) ** 2 * c2  # Eq. 54
            p2 = (-L0 * mu * H5 - L1**3 * r**2 * mu * H6 + r * (H5 - L0 * L1**3 * H6)) / (
                L1**2 * r * (L0 + r * mu) * (1 + mu**2) ** 2
            )  # Eq. 51 as printed
            th2 = np.arccos(c2)
        th1 = th12 - th2
    pose = {"theta1": th1, "theta2": th2, "p1": np.full(r.shape, np.nan), "p2": p2, "y_obj": r.copy()}
    return pose, c2, s2


@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r3_min(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Lower bound of R in the 3-point grasp, Eq. (55).

    * ``r_obj <= r_obj,5`` (Eq. 24): the proximal phalanx touches the object,
      the grasp becomes 5-point: ``R3min = R5max`` (:func:`r5_max`).
    * ``r_obj > r_obj,5``: the palm contact is lost, ``F_palm = 0`` with
      ``F1 = 0`` (Eq. 35), so Eq. (12) requires ``C_F2 = 0``:
      ``theta1 + theta2 = arccot(mu)``.  With ``Y_obj = r_obj`` in Eq. (20),
      in the frame of the distal phalanx the vector from O1 to the centre is
      ``(L1 cos th2 + p2, r - L1 sin th2)`` and equals ``(-L0, r)`` rotated by
      ``-arccot(mu)``, whence (derived; the printed Eqs. 49-54 are garbled):

      ``sin th2 = (r (1 + mu^2) - H4) / (L1 (1 + mu^2))``,
      ``H4 = (L0 + r mu) sqrt(1 + mu^2)``,
      ``cos th2 = +sqrt(1 - sin^2 th2)`` (the other root puts O2 lower, at
      ``p2`` larger by ``2 L1 cos th2``),
      ``p2 = (r - L0 mu) / sqrt(1 + mu^2) - L1 cos th2``,

      and ``R3min = p2 / (p2 + L1 (cos th2 + mu sin th2))`` (Eq. 55).

    For ``mu > 0`` the palm-loss pose often needs the proximal phalanx inside
    the object (its ``theta1`` exceeds the 5-point ``theta1``): the paper's
    split at ``r_obj,5`` is the frictionless criterion.  Such elements are
    reported infeasible with that reason; no fallback is substituted.

    """
    return _r3_min(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r3_min(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r3_min`: trusts its input."""
    checks = _type_checks(g, r, "3-point", variant)
    small = r <= _r_split(g) * (1 + TOL)

    a = _r5_max(g, variant, mu, r)
    ca = _Checks.of(a)
    ca.fail(~np.isfinite(a.R), "R5max is infinite here: no 3- to 5-point transition")
    a = _with_checks(BoundPose(a.R, dataclasses.replace(a.pose, feasible=ca.feasible, reason=ca.reason)), ca)

    pose, c2, s2 = _palm_loss_three_point(g, mu, r, variant)
    cb = _Checks(r.shape)
    with np.errstate(invalid="ignore", divide="ignore"):
        num, den = _eq35(g.L1, pose["p2"], _friction_lever_cs(c2, s2, mu))
        R = num / den  # Eq. 55, second case
    if variant == "derived":
        cb.fail(~np.isfinite(c2), "no 3-point pose with C_F2 = 0 touching the palm (|sin th2| > 1)")
    else:
        cb.fail(~(np.isfinite(c2) & np.isfinite(s2) & np.isfinite(pose["p2"])),
                "Eqs. 49-54 as printed have no real value here")
    _check_pose(cb, g, r, pose["theta1"], pose["theta2"], None, pose["p2"], pose["y_obj"], palm=True)
    cb.fail(~(den > 0), "p2 + L1 G <= 0: F1 = 0 (Eq. 35) would need R <= 0")
    _force_checks(cb, g, mu, pose, R, f1_zero=True, palm=True)
    b = _bound(pose, R, cb, "3-point", "min", variant, "")
    eq = "Eq. 55 (R5max, Eq. 36) / Eqs. 49-55 " + ("re-derived" if variant == "derived" else "as printed")
    return _select(small, a, b, "3-point", "min", variant, eq, checks)


# --------------------------------------------------------------------------- 2-point
@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r2_max(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Upper bound of R in the 2-point grasp, Eqs. (56)-(61).

    Only the distal phalanges touch the object, ``Y_obj > r_obj``; the
    contact is at the tip, ``p2 = L2``; ``F1 = 0`` (Eq. 35) and
    ``F_palm = 0`` give ``C_F2 = 0``: ``theta1 + theta2 = phi = arccot(mu)``.
    Eq. (20): the contact point is ``(r sin phi, Y - r cos phi)`` and
    ``O2 = contact - L2 (cos phi, sin phi)``; ``|O2 - O1| = L1`` gives
    (derived)

    ``X = O2_x - L0 = (r - L2 mu) / sqrt(1 + mu^2) - L0``,
    ``L1 sin th1 = +sqrt(L1^2 - X^2)`` (O2 above the palm),
    ``cos th2 = (mu X + L1 sin th1) / (L1 sqrt(1 + mu^2))``,
    ``sin th2 = (X - mu L1 sin th1) / (L1 sqrt(1 + mu^2))``,
    ``Y_obj = L1 sin th1 + (r mu + L2) / sqrt(1 + mu^2)``,

    and ``R2max = L2 / (L2 + L1 (cos th2 + mu sin th2))`` (Eq. 61).  The
    printed Eqs. (56)-(60) have no real value (see the module docstring);
    ``variant="printed"`` evaluates them literally.

    """
    return _r2_max(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r2_max(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r2_max`: trusts its input."""
    L0, L1, L2 = g.L0, g.L1, g.L2
    checks = _type_checks(g, r, "2-point", variant)
    th12 = _ew(np.arctan2, 1.0, mu)
    sq = _ew(np.hypot, 1.0, mu)  # sqrt(1 + mu^2)
    with np.errstate(invalid="ignore", divide="ignore"):
        if variant == "derived":
            X = (r - L2 * mu) / sq - L0
            h = np.sqrt(L1**2 - X**2)  # L1 sin th1
            c2 = (mu * X + h) / (L1 * sq)  # Eq. 56, re-derived
            s2 = (X - mu * h) / (L1 * sq)  # Eq. 57, re-derived
            th2 = np.arctan2(s2, c2)
            checks.fail(~np.isfinite(h), "no 2-point pose with the contact at the tip and C_F2 = 0 (|X| > L1)")
        else:
            H7 = np.sqrt(L1**2 * (r - L2 * mu) ** 2 * (1 + mu**2))  # Eq. 58
            H8 = (r - L2 * mu) ** 2 * (1 + mu**2)  # Eq. 59
            H9 = np.sqrt((L0**2 * L1 * (1 + mu**2) - 2 * L0 * H7 + L1 * ((r - L2 * mu) ** 2 - L1**2 * (1 + mu**2))) / L1)  # Eq. 60
            S = np.sqrt(-(L1**2) * (1 + mu**2) * H7 * H9)
            den56 = L1**3 * (r - L2 * mu) * (1 + mu**2) ** 2
            c2 = (L1**2 * mu * H8 - L0 * L1 * mu * H7 - S) / den56  # Eq. 56 as printed
            s2 = (L1**2 * H8 - L0 * L1 * (1 + mu**2) * H7 + mu * S) / den56  # Eq. 57 as printed
            th2 = np.arccos(c2)
            checks.fail(~(np.isfinite(c2) & np.isfinite(s2)),
                        "Eqs. 56-60 as printed have no real value (H9 of Eq. 60 is the square root of a negative number)")
        th1 = th12 - th2
        # Y from Eq. (20), y component, with p2 = L2
        y = L1 * _ew(np.sin, th1) + L2 * _ew(np.sin, th12) + r * _ew(np.cos, th12)
        num, den = _eq35(L1, L2, _friction_lever_cs(c2, s2, mu))
        R = num / den  # Eq. 61
    pose = {"theta1": th1, "theta2": th2, "p1": np.full(r.shape, np.nan), "p2": np.full(r.shape, float(L2)), "y_obj": y}
    _check_pose(checks, g, r, th1, th2, None, pose["p2"], y, palm=False)
    checks.fail(~(den > 0), "L2 + L1 G <= 0: F1 = 0 (Eq. 35) would need R <= 0")
    _force_checks(checks, g, mu, pose, R, f1_zero=True, palm=False)
    eq = "Eqs. 20, 35, 56-61 " + ("re-derived" if variant == "derived" else "as printed")
    return _bound(pose, R, checks, "2-point", "max", variant, eq)


@with_sections(_PARAMETERS, _BOUND_RETURNS)
def r2_min(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> BoundPose:
    """Lower bound of R in the 2-point grasp, Eq. (62).

    * ``r_obj <= L0``: "``R2min > 0``" - no lower limit, ``R = 0`` (note).  The
      pose returned is the 2-point equilibrium in the limit ``R -> 0``, which
      by Eq. (35) is ``p2 -> 0`` (contact at O2) with ``theta1 + theta2 =
      arccot(mu)``; it is checked like any pose (for ``mu >= 0`` it needs
      ``theta2 < 0`` unless ``r_obj`` is close to ``L0``, and is then
      reported infeasible).
    * ``L0 < r_obj < r_obj,5``: the object reaches the proximal phalanx,
      ``R2min = R4min`` (:func:`r4_min`).
    * ``r_obj >= r_obj,5``: it reaches the palm, ``R2min = R3min``
      (:func:`r3_min`).

    ``r_obj,5`` is replaced by ``+inf`` if ``L1 > L0 + L2`` and by 0 if
    ``L1 < L0`` (no 5-point grasp).  Both variants share the structure; the
    branches use the variant's R4min/R3min.

    """
    return _r2_min(*_inputs(geometry, mu, r_obj, variant))


@_shared
@_quiet
def _r2_min(g: FingerGeometry, variant: str, mu, r) -> BoundPose:
    """Kernel of :func:`r2_min`: trusts its input."""
    L0, L1 = g.L0, g.L1
    checks = _type_checks(g, r, "2-point", variant)
    split = _r_split(g)
    tiny = r <= L0
    mid = (~tiny) & (r < split)

    # limit pose R -> 0: p2 = 0, contact at O2, th1 + th2 = arccot(mu)
    th12 = _ew(np.arctan2, 1.0, mu)
    cphi, sphi = _ew(np.cos, th12), _ew(np.sin, th12)
    with np.errstate(invalid="ignore"):
        X = r * sphi - L0
        h = np.sqrt(L1**2 - X**2)
        th1 = np.arctan2(h, X)
    p0 = {"theta1": th1, "theta2": th12 - th1, "p1": np.full(r.shape, np.nan), "p2": np.zeros(r.shape),
          "y_obj": h + r * cphi}
    c0 = _Checks(r.shape)
    c0.fail(~np.isfinite(h), "no 2-point pose with the contact at O2 (|r sin phi - L0| > L1)")
    _check_pose(c0, g, r, p0["theta1"], p0["theta2"], None, p0["p2"], p0["y_obj"], palm=False)
    c0.note(np.ones(r.shape, dtype=bool), "Eq. 62: R2min > 0 for r_obj <= L0 (taken as 0)")
    b0 = _bound(p0, np.zeros(r.shape), c0, "2-point", "min", variant, "")

    b4 = _r4_min(g, variant, mu, r)
    b3 = _r3_min(g, variant, mu, r)
    inner = _Checks(r.shape)
    b43 = _select(mid, b4, b3, "2-point", "min", variant, "", inner)
    out = _select(tiny, b0, b43, "2-point", "min", variant, "Eq. 62 (with Eqs. 42, 55)", checks)
    return out


# --------------------------------------------------------------------------- all
@with_sections(_PARAMETERS, """
    Returns
    -------
    dict
        ``{"5-point": {"min": BoundPose, "max": BoundPose}, "4-point": ...,
        "3-point": ..., "2-point": ...}``.
""", _RAISES)
@_quiet
def r_bounds(geometry: FingerGeometry, mu: ArrayLike, r_obj: ArrayLike, variant: str = "derived") -> dict[str, dict[str, BoundPose]]:
    """All R bounds of Section 3.2 with their poses."""
    g, variant, mu_a, r_a = _inputs(geometry, mu, r_obj, variant)
    return _r_bounds(g, mu_a, r_a, variant)


@_quiet
def _r_bounds(g: FingerGeometry, mu_a, r_a, variant: str) -> dict[str, dict[str, BoundPose]]:
    """Kernel of :func:`r_bounds`: trusts its input (``mu_a``, ``r_a`` finite arrays)."""
    mu_a, r_a = _broadcast(mu_a, r_a)
    token = _MEMO.set({})
    try:
        return _all_bounds(g, mu_a, r_a, variant)
    finally:
        _MEMO.reset(token)


def _all_bounds(g: FingerGeometry, mu_a, r_a, variant: str) -> dict[str, dict[str, BoundPose]]:
    fns = {
        "5-point": (_r5_min, _r5_max),
        "4-point": (_r4_min, _r4_max),
        "3-point": (_r3_min, _r3_max),
        "2-point": (_r2_min, _r2_max),
    }
    return {gt: {"min": fns[gt][0](g, variant, mu_a, r_a), "max": fns[gt][1](g, variant, mu_a, r_a)} for gt in GRASP_TYPES}

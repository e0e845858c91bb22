"""Grasp types of the symmetric two-finger gripper: object-size limits and poses.

Section 3.1 of Cui, Yan, Hu and Chu gives, for a circular object of radius
``r_obj``, the geometric conditions under which each grasp type (Fig. 3) can
exist (Eqs. 21, 25, 29) and the range of object sizes it can hold
(Eqs. 24, 26-28, 30-32).  Section 3.2 gives the closed-form poses at which the
bounds of the torque ratio ``R`` occur: the 5-point pose (Eqs. 15, 22-23,
33-34), the 4-point enveloping pose (Eqs. 39-41) and the 3-point pose at the
upper bound of ``R`` (Eqs. 44-48).  Everything here depends on ``L0``, ``L1``,
``L2`` and ``r_obj`` only - no linkage, no friction.

Frame and conventions (those of Eqs. 19-20):

* origin on the symmetry line, on the palm; the palm is the x axis; the right
  finger is modelled, its proximal joint O1 is at ``(L0, 0)``;
* ``theta1`` is the angle of the proximal phalanx from the +x axis, the
  distal phalanx points along ``theta1 + theta2`` [rad];
* the object's centre is at ``(0, Y_obj)``; ``p1`` (``p2``) is the distance
  from O1 (the distal joint O2) to the contact point on the proximal (distal)
  phalanx [L, the unit of ``L0``].

An impossible configuration is a *result*, not an error: every function
returns a ``feasible`` mask and a ``reason`` string per element; only invalid
*inputs* (non-finite, ``r_obj <= 0``, unknown ``variant`` ...) raise
:class:`~springgrasp.errors.InvalidParameterError`.

Misprints in the paper handled here
-----------------------------------
* Eq. (26), first case, prints the factor ``2/2``; the 4-point size limit
  there is the 5-point limit of Eq. (24) (the enveloping pose reaches the
  palm), i.e. ``1/2``.  ``variant="printed"`` keeps ``2/2``.
* Eq. (47) is not the sine of the angle whose cosine is Eq. (46): the two
  solutions of ``L2 cos th2 - r sin th2 = (L0^2 - L1^2 - L2^2) / (2 L1)`` are
  ``cos th2 = (L2 k' +- r H3) / (2 L1 (L2^2 + r^2))`` with
  ``sin th2 = (-k' r +- L2 H3) / (2 L1 (L2^2 + r^2))`` (same sign,
  ``k' = L0^2 - L1^2 - L2^2``).  Eq. (46) takes ``+``; Eq. (47) takes ``-``,
  so ``cos^2 + sin^2 != 1`` in general.  The derived variant uses ``+ L2 H3``.

Units: ``r_obj, p1, p2, Y_obj`` and the geometry [L]; angles [rad].
A ``geometry`` argument of None means :data:`springgrasp.TABLE1`.
"""
from __future__ import annotations

import contextvars
import math
from dataclasses import dataclass
from os import PathLike
from typing import Any, Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import real_array
from .errors import InvalidParameterError
from .geometry import Finger, FingerGeometry, load_geometry

__all__ = [
    "GRASP_TYPES",
    "VARIANTS",
    "SizeRange",
    "Pose",
    "GraspFeasibility",
    "r_obj5_max",
    "r_obj4_max",
    "r_obj3_max",
    "r_obj2_limits",
    "object_size_limits",
    "grasp_feasibility",
    "five_point_pose",
    "enveloping_pose",
    "three_point_max_pose",
]

#: Grasp types in the order of Section 3.
GRASP_TYPES = ("5-point", "4-point", "3-point", "2-point")
#: ``"derived"``: re-derived from Eqs. (19)-(20); ``"printed"``: as printed.
VARIANTS = ("derived", "printed")

#: Absolute tolerance of the pose checks [rad] and, times the largest
#: phalanx/palm length, [L].
TOL = 1e-9


# --------------------------------------------------------------------------- inputs
def _geometry(geometry: Any) -> Finger:
    if isinstance(geometry, Finger):
        return geometry
    if geometry is None or isinstance(geometry, (Mapping, str, PathLike)):
        return load_geometry(geometry)
    raise InvalidParameterError(
        "geometry", f"must be None, a finger (FingerGeometry, FourBarFinger, ...) or a mapping of its fields, "
                    f"got {type(geometry).__name__}"
    )


def _variant(variant: Any) -> str:
    if not isinstance(variant, str) or variant not in VARIANTS:
        raise InvalidParameterError("variant", f"must be one of {VARIANTS}, got {variant!r}")
    return variant


#: Results shared by the bounds of one :func:`springgrasp.rbounds.r_bounds` call
#: (same geometry, ``mu``, ``r_obj`` and variant), ``None`` outside such a call.
_MEMO: contextvars.ContextVar = contextvars.ContextVar("springgrasp_memo", default=None)


def _memoized(key: Any, compute):
    """``compute()``, computed once per key inside an active :data:`_MEMO`."""
    memo = _MEMO.get()
    if memo is None:
        return compute()
    if key not in memo:
        memo[key] = compute()
    return memo[key]


def _r_array(r_obj: ArrayLike) -> NDArray[np.float64]:
    return real_array("r_obj", r_obj, positive=True)


class _Checks:
    """Accumulate per-element failure conditions; the first failing one is the reason.

    Reasons are kept as integer codes into a table of messages (code 0 is
    ``""``); :attr:`reason` builds the object array of strings on access.
    """

    def __init__(self, shape: tuple[int, ...]) -> None:
        self.feasible = np.ones(shape, dtype=bool)
        self.code = np.zeros(shape, dtype=np.intp)
        self.msgs: list[str] = [""]
        self._idx: dict[str, int] = {"": 0}

    @classmethod
    def of(cls, obj: Any) -> "_Checks":
        """A copy of the checks behind a result (``feasible``, ``reason``)."""
        src = getattr(obj, "_checks", None)
        if src is not None:
            return src.copy()
        out = cls(np.shape(obj.feasible))
        out.feasible = np.array(obj.feasible, dtype=bool)
        flat = np.asarray(obj.reason, dtype=object).reshape(-1)
        out.code = np.array([out._code_of(m) for m in flat], dtype=np.intp).reshape(out.feasible.shape)
        return out

    def copy(self) -> "_Checks":
        out = _Checks.__new__(_Checks)
        out.feasible, out.code = self.feasible.copy(), self.code.copy()
        out.msgs, out._idx = list(self.msgs), dict(self._idx)
        return out

    @property
    def reason(self) -> NDArray[np.object_]:
        table = np.empty(len(self.msgs), dtype=object)
        table[:] = self.msgs
        return table[self.code.reshape(-1)].reshape(self.code.shape)

    def _code_of(self, message: str) -> int:
        c = self._idx.get(message)
        if c is None:
            c = self._idx[message] = len(self.msgs)
            self.msgs.append(message)
        return c

    def fail(self, mask: ArrayLike, message: str) -> None:
        mask = np.broadcast_to(np.asarray(mask, dtype=bool), self.feasible.shape)
        new = mask & self.feasible
        if new.any():
            self.code[new] = self._code_of(message)
        self.feasible &= ~mask

    def absorb(self, select: ArrayLike, other: "_Checks") -> None:
        """Take over ``other``'s failures (and notes) where ``select`` is True."""
        select = np.broadcast_to(np.asarray(select, dtype=bool), self.feasible.shape)
        remap = np.array([self._code_of(m) for m in other.msgs], dtype=np.intp)
        ocode = remap[other.code]
        new = select & self.feasible & ~other.feasible
        self.code[new] = ocode[new]
        self.feasible &= ~(select & ~other.feasible)
        noted = select & self.feasible & (self.code == 0) & (ocode != 0)
        self.code[noted] = ocode[noted]

    def note(self, mask: ArrayLike, message: str) -> None:
        """Attach an explanatory note to feasible elements (``"note: a; b"``)."""
        mask = np.broadcast_to(np.asarray(mask, dtype=bool), self.feasible.shape)
        empty = self.code == 0
        new = mask & self.feasible & empty
        more = mask & self.feasible & ~empty
        if new.any():
            self.code[new] = self._code_of("note: " + message)
        if more.any():
            old = self.code[more]
            for c in np.unique(old):
                old[old == c] = self._code_of(self.msgs[c] + "; " + message)
            self.code[more] = old


_NO_R3 = "Eq. 30 has no real value (2 L1^2 < (L2 - L0)^2): no 3-point pose with theta1 + theta2 = pi/2 and p2 <= L2"


def _constant_axes_slice(*arrays: NDArray) -> tuple[tuple[int, ...], tuple[NDArray, ...]]:
    """Broadcast shape of ``arrays`` and their first slice along every axis on
    which all of them are constant (bit for bit).  Elementwise functions of the
    slices, broadcast back, equal those of the full arrays exactly: on a grid
    of ``(r_obj, mu)`` a pose that depends on ``r_obj`` only is evaluated once
    per ``r_obj``."""
    shape = np.broadcast_shapes(*(np.shape(a) for a in arrays))
    full = [np.broadcast_to(np.asarray(a, dtype=float), shape) for a in arrays]
    for ax, n in enumerate(shape):
        if n < 2:
            continue
        sl0 = tuple(slice(0, 1) if k == ax else slice(None) for k in range(len(shape)))
        sl1 = tuple(slice(1, 2) if k == ax else slice(None) for k in range(len(shape)))
        if all(bool(np.all(a[sl1].view(np.int64) == a[sl0].view(np.int64)))
               and bool(np.all(a.view(np.int64) == a[sl0].view(np.int64))) for a in full):
            full = [a[sl0] for a in full]
    return shape, tuple(np.array(a, dtype=float, order="C") for a in full)


def _ew(fn, *arrays: ArrayLike) -> NDArray[np.float64]:
    """``fn(*arrays)`` (elementwise), evaluated once per distinct slice (see
    :func:`_constant_axes_slice`); a read-only broadcast view."""
    if max(np.size(a) for a in arrays) < 256:  # not worth the search
        return fn(*arrays)
    shape, small = _constant_axes_slice(*arrays)
    if _MEMO.get() is None:
        return np.broadcast_to(fn(*small), shape)
    key = ("_ew", fn.__name__, shape) + tuple((a.shape, a.tobytes()) for a in small)
    return _memoized(key, lambda: np.broadcast_to(fn(*small), shape))


def _with_checks(result: Any, checks: _Checks) -> Any:
    """Keep the coded checks behind a frozen result (not a field: private)."""
    object.__setattr__(result, "_checks", checks)
    return result


def _wrap(angle: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrap to ``(-pi, pi]`` [rad]."""
    return np.pi - np.mod(np.pi - angle, 2 * np.pi)


# --------------------------------------------------------------------------- size limits
def r_obj5_max(geometry: FingerGeometry) -> float:
    """Largest object of the 5-point grasp, Eq. (24) [L].

    ``r_obj,5 = (L1 + sqrt(L1^2 - 4 L0^2 + 4 L0 L1)) / 2``: the 5-point pose
    (Eqs. 22-23) with ``theta1 + theta2 = pi/2``.  Returns NaN if the 5-point
    grasp cannot exist (Eq. 21, ``L0 <= L1 <= L0 + L2``, violated).

    Parameters
    ----------
    geometry : FingerGeometry or None
        Finger geometry; only ``L0``, ``L1``, ``L2`` [L] are used.

    Returns
    -------
    float
        ``r_obj,5`` (Eq. 24) [L], or NaN.
    """
    g = _geometry(geometry)
    L0, L1, L2 = g.L0, g.L1, g.L2
    if not (L0 <= L1 <= L0 + L2):  # Eq. 21
        return math.nan
    return 0.5 * (L1 + math.sqrt(L1 * L1 - 4 * L0 * L0 + 4 * L0 * L1))  # Eq. 24


def _cardano_r4(L0: float, L1: float, L2: float) -> float:
    """Positive root of ``r^3 - L0 r^2 + (L2^2 - 2 L1 L2) r - L0 L2^2 = 0`` (Eqs. 26-28)."""
    H1 = L0 * (L0 * L0 + 9 * L1 * L2 + 9 * L2 * L2) / 27.0  # Eq. 27
    H2 = L2 * (-2 * L1 + L2) / 3.0 - L0 * L0 / 9.0  # Eq. 28
    disc = H1 * H1 + H2**3
    if disc >= 0:  # Eq. 26, second case, one real root (Cardano)
        s = math.sqrt(disc)
        t = float(np.cbrt(H1 + s) + np.cbrt(H1 - s))
    else:  # casus irreducibilis: same root, trigonometric form (largest of three)
        t = 2.0 * math.sqrt(-H2) * math.cos(math.acos(max(-1.0, min(1.0, H1 / (-H2) ** 1.5))) / 3.0)
    return t + L0 / 3.0


def r_obj4_max(geometry: FingerGeometry, variant: str = "derived") -> float:
    """Largest object of the 4-point grasp, Eqs. (26)-(28) [L].

    * ``L0 <= L1 <= L0 + L2``: ``r_obj,4 = r_obj,5`` of Eq. (24) - the
      enveloping pose (Eqs. 39-41) reaches the palm (``Y_obj = r_obj``).  The
      paper prints the factor ``2/2`` (misprint for ``1/2``);
      ``variant="printed"`` reproduces it, i.e. returns ``2 r_obj,5``.
    * ``L1 > L0 + L2``: the enveloping pose with the contact at the distal tip
      (``p2 = L2`` in Eq. 41).  Squaring Eq. (41) with ``p2 = L2`` gives
      ``(r - L0) (r^3 - L0 r^2 + (L2^2 - 2 L1 L2) r - L0 L2^2) = 0``; the cubic
      is Eq. (26) with ``H1``, ``H2`` of Eqs. (27)-(28) (Cardano).  It has
      exactly one positive root; when ``H1^2 + H2^3 < 0`` the printed real
      cube roots are undefined and the same root is taken in trigonometric
      form.

    Returns NaN if the 4-point grasp cannot exist (Eq. 25: ``L1 > L0``).

    Parameters
    ----------
    geometry : FingerGeometry or None
        Finger geometry; only ``L0``, ``L1``, ``L2`` [L] are used.
    variant : {"derived", "printed"}, default "derived"
        Re-derived factor ``1/2`` (default) or the ``2/2`` printed in Eq. (26).

    Returns
    -------
    float
        ``r_obj,4`` (Eqs. 26-28) [L], or NaN.
    """
    g = _geometry(geometry)
    variant = _variant(variant)
    L0, L1, L2 = g.L0, g.L1, g.L2
    if not L1 > L0:  # Eq. 25
        return math.nan
    if L1 <= L0 + L2:
        factor = 1.0 if variant == "derived" else 2.0  # Eq. 26 printed "2/2"
        return 0.5 * factor * (L1 + math.sqrt(L1 * L1 - 4 * L0 * L0 + 4 * L0 * L1))  # Eq. 26, first case
    return _cardano_r4(L0, L1, L2)  # Eqs. 26-28, second case


def r_obj3_max(geometry: FingerGeometry) -> float:
    """Largest object of the 3-point grasp, Eq. (30) [L].

    ``theta1 + theta2 = pi/2`` and ``Y_obj = r_obj`` in Eq. (20), limited by
    ``theta1 >= 0`` (``r = L0 + L1`` if ``L1 <= L2 - L0``) or by the tip
    ``p2 = L2`` (``r = (L2 + L0 + sqrt(2 L1^2 - (L2 - L0)^2)) / 2``).
    Returns NaN if the 3-point grasp cannot exist (Eq. 29: ``L1 <= L0 + L2``)
    or Eq. (30) has no real value (``2 L1^2 < (L2 - L0)^2``, possible only for
    ``L2 < L0``: no 3-point pose has ``theta1 + theta2 = pi/2`` with
    ``p2 <= L2``).

    Parameters
    ----------
    geometry : FingerGeometry or None
        Finger geometry; only ``L0``, ``L1``, ``L2`` [L] are used.

    Returns
    -------
    float
        ``r_obj,3`` (Eq. 30) [L], or NaN.
    """
    g = _geometry(geometry)
    L0, L1, L2 = g.L0, g.L1, g.L2
    if not L1 <= L0 + L2:  # Eq. 29
        return math.nan
    if L1 <= L2 - L0:
        return L0 + L1  # Eq. 30, first case
    disc = 2 * L1 * L1 - (L2 - L0) ** 2
    if disc < 0:  # only if L2 < L0: no pose with theta1 + theta2 = pi/2 and p2 <= L2
        return math.nan
    return 0.5 * (L2 + L0 + math.sqrt(disc))  # Eq. 30, second case


def r_obj2_limits(geometry: FingerGeometry, variant: str = "derived") -> tuple[float, float]:
    """Open interval ``(lower, upper)`` of 2-point object sizes, Eqs. (31)-(32) [L].

    ``upper = r_obj,3`` if ``L1 <= L0 + L2`` else ``r_obj,4`` (Eq. 31);
    ``lower = max(L0 - L1, 0)`` if ``L1 <= L0 + L2`` else 0 (Eq. 32).
    ``variant`` only matters through ``r_obj,4`` (Eq. 26).

    Parameters
    ----------
    geometry : FingerGeometry or None
        Finger geometry; only ``L0``, ``L1``, ``L2`` [L] are used.
    variant : {"derived", "printed"}, default "derived"
        Re-derived factor ``1/2`` (default) or the ``2/2`` printed in Eq. (26).

    Returns
    -------
    lower, upper : float
        Exclusive limits of ``r_obj`` (Eqs. 31-32) [L].
    """
    g = _geometry(geometry)
    variant = _variant(variant)
    L0, L1, L2 = g.L0, g.L1, g.L2
    if L1 <= L0 + L2:
        return max(L0 - L1, 0.0), r_obj3_max(g)  # Eqs. 31-32, first cases
    return 0.0, r_obj4_max(g, variant)  # Eqs. 31-32, second cases


@dataclass(frozen=True)
class SizeRange:
    """Object sizes a grasp type can hold (Eqs. 21-32).

    Attributes
    ----------
    grasp_type : str
        ``"5-point"``, ``"4-point"``, ``"3-point"`` or ``"2-point"``.
    exists : bool
        The geometric existence condition holds (Eq. 21, 25, 29; always True
        for the 2-point grasp).
    condition : str
        That condition, with its equation number.
    r_min, r_max : float
        Size limits [L]; NaN when ``exists`` is False.
    min_inclusive, max_inclusive : bool
        Whether ``r_min`` / ``r_max`` themselves are admissible.
    equations : str
        Equations implemented.
    """

    grasp_type: str
    exists: bool
    condition: str
    r_min: float
    r_max: float
    min_inclusive: bool
    max_inclusive: bool
    equations: str

    def contains(self, r_obj: ArrayLike) -> NDArray[np.bool_]:
        """Elementwise ``r_obj`` within ``[r_min, r_max]`` (ends as flagged)."""
        r = _r_array(r_obj)
        if not self.exists:
            return np.zeros(r.shape, dtype=bool)
        lo = r >= self.r_min if self.min_inclusive else r > self.r_min
        hi = r <= self.r_max if self.max_inclusive else r < self.r_max
        return lo & hi


def object_size_limits(geometry: FingerGeometry, variant: str = "derived") -> dict[str, SizeRange]:
    """Size limits of every grasp type for one geometry (Eqs. 21-32).

    Parameters
    ----------
    geometry : FingerGeometry or None
        Only ``L0``, ``L1``, ``L2`` [L] are used.
    variant : {"derived", "printed"}
        ``"printed"`` keeps the ``2/2`` factor of Eq. (26).

    Returns
    -------
    dict of str to SizeRange
        Keyed by :data:`GRASP_TYPES`.  The 5-point and 3-point limits are
        inclusive (``<=`` in Eqs. 24, 30), the 2-point ones strict (Eqs.
        31-32); Eq. (26) prints no relation, the 4-point limit is taken
        inclusive (at ``r_obj,4`` the enveloping pose just touches the palm or
        the tip).  Lower limits not given by the paper are 0 (exclusive).
    """
    g = _geometry(geometry)
    variant = _variant(variant)
    L0, L1, L2 = g.L0, g.L1, g.L2
    out: dict[str, SizeRange] = {}
    ok5 = L0 <= L1 <= L0 + L2
    out["5-point"] = SizeRange("5-point", ok5, "L0 <= L1 <= L0 + L2 (Eq. 21)", 0.0 if ok5 else math.nan,
                               r_obj5_max(g), False, True, "Eqs. 21, 24")
    ok4 = L1 > L0
    out["4-point"] = SizeRange("4-point", ok4, "L1 > L0 (Eq. 25)", 0.0 if ok4 else math.nan,
                               r_obj4_max(g, variant), False, True, "Eqs. 25-28")
    r3 = r_obj3_max(g)
    ok3 = L1 <= L0 + L2 and math.isfinite(r3)
    out["3-point"] = SizeRange("3-point", ok3, "L1 <= L0 + L2 (Eq. 29) and 2 L1^2 >= (L2 - L0)^2 (Eq. 30 real)",
                               0.0 if ok3 else math.nan, r3, False, True, "Eqs. 29-30")
    lo2, hi2 = r_obj2_limits(g, variant)
    out["2-point"] = SizeRange("2-point", True, "always (Eqs. 31-32)", lo2, hi2, False, False, "Eqs. 31-32")
    return out


# --------------------------------------------------------------------------- poses
@dataclass(frozen=True)
class Pose:
    """A closed-form contact pose, elementwise over ``r_obj``.

    Attributes
    ----------
    theta1, theta2 : ndarray
        Joint angles [rad].
    p1 : ndarray
        Proximal contact distance from O1 [L]; NaN for grasp types
        without a proximal contact (3-point).
    p2 : ndarray
        Distal contact distance from O2 [L].
    y_obj : ndarray
        Height of the object's centre above the palm [L].
    feasible : ndarray of bool
        The pose exists and is admissible (see :func:`_check_pose`).
    reason : ndarray of object (str)
        Why not where not feasible; ``""`` or a ``"note: ..."`` where
        feasible.  Values where ``feasible`` is False are diagnostic only and
        may be NaN.
    """

    theta1: NDArray[np.float64]
    theta2: NDArray[np.float64]
    p1: NDArray[np.float64]
    p2: NDArray[np.float64]
    y_obj: NDArray[np.float64]
    feasible: NDArray[np.bool_]
    reason: NDArray[np.object_]


def _check_pose(
    checks: _Checks,
    g: FingerGeometry,
    r: NDArray[np.float64],
    th1: NDArray[np.float64],
    th2: NDArray[np.float64],
    p1: NDArray[np.float64] | None,
    p2: NDArray[np.float64],
    y: NDArray[np.float64],
    *,
    palm: bool,
) -> None:
    """Admissibility of a contact pose.

    Failures: the paper's own constraints ``0 <= p1 <= L1``, ``0 <= p2 <= L2``
    (below Eq. 2), ``0 <= theta1 <= pi`` (Section 3.2), ``Y_obj = r_obj``
    with palm contact and ``Y_obj >= r_obj`` without; added:
    ``0 <= theta2 <= pi`` (no hyperextension of the distal joint) and,
    without a proximal contact, the proximal phalanx must not cut into the
    object.

    Notes only (``feasible`` stays True, ``reason`` starts with ``"note: "``):
    the distal contact (``theta1 + theta2 > pi``) or the fingertip lies
    beyond the symmetry line.  The paper does not exclude these poses (its
    ``r_obj <= L0`` branch of Eq. 37 needs them for Table 1), and fingers
    offset out of the plane would not collide.
    """
    scale = TOL * max(g.L0, g.L1, g.L2)
    with np.errstate(invalid="ignore"):
        undefined = ~(np.isfinite(th1) & np.isfinite(th2) & np.isfinite(p2) & np.isfinite(y))
        if p1 is not None:
            undefined |= ~np.isfinite(p1)
        checks.fail(undefined, "pose undefined (no real solution of the contact constraints)")
        checks.fail(th1 < -TOL, "theta1 < 0: the proximal phalanx would go below the palm")
        checks.fail(th1 > math.pi + TOL, "theta1 > pi")
        checks.fail(th2 < -TOL, "theta2 < 0: the distal joint would be hyperextended")
        checks.fail(th2 > math.pi + TOL, "theta2 > pi")
        if p1 is not None:
            checks.fail((p1 < -scale) | (p1 > g.L1 + scale), "p1 outside [0, L1]: no contact on the proximal phalanx")
        checks.fail(p2 < -scale, "p2 < 0: the distal contact would lie behind the distal joint")
        checks.fail(p2 > g.L2 + scale, "p2 > L2: the distal contact would lie beyond the fingertip")
        if palm:
            checks.fail(np.abs(y - r) > scale, "Y_obj != r_obj: no palm contact")
        else:
            checks.fail(y < r - scale, "Y_obj < r_obj: the object would cut into the palm")
        if p1 is None:
            # distance from the object's centre (0, y) to the proximal segment O1-O2
            c1, s1 = _ew(np.cos, th1), _ew(np.sin, th1)
            t = -g.L0 * c1 + y * s1  # foot of the perpendicular along the phalanx
            dist = g.L0 * s1 + y * c1  # signed distance to the phalanx line
            cut = (t > scale) & (t < g.L1 - scale) & (dist < r - scale)
            checks.fail(cut, "the proximal phalanx would cut into the object")
        th12 = th1 + th2
        checks.note(th12 > math.pi + TOL, "theta1 + theta2 > pi: the distal contacts of the two fingers lie beyond "
                    "the symmetry line (fingers in one plane would overlap)")
        tip_x = g.L0 + g.L1 * _ew(np.cos, th1) + g.L2 * _ew(np.cos, th12)
        checks.note(tip_x < -scale, "the fingertip crosses the symmetry line (fingers in one plane would collide)")


def _empty_pose(shape: tuple[int, ...]) -> dict[str, NDArray[np.float64]]:
    nan = np.full(shape, np.nan)
    return {"theta1": nan.copy(), "theta2": nan.copy(), "p1": nan.copy(), "p2": nan.copy(), "y_obj": nan.copy()}


def _five_point(g: FingerGeometry, r: NDArray[np.float64]) -> tuple[dict[str, NDArray[np.float64]], _Checks]:
    if _MEMO.get() is None:
        return _five_point_uncached(g, r)
    pose, checks = _memoized("_five_point", lambda: _five_point_uncached(g, r))
    return pose, checks.copy()


def _five_point_uncached(g: FingerGeometry, r: NDArray[np.float64]) -> tuple[dict[str, NDArray[np.float64]], _Checks]:
    L0, L1, L2 = g.L0, g.L1, g.L2
    e = L1 - L0  # Eq. 15
    c1 = (r**2 - L0**2) / (r**2 + L0**2)  # Eq. 22
    s1 = 2 * L0 * r / (r**2 + L0**2)  # Eq. 33
    c2 = (r**2 - e**2) / (e**2 + r**2)  # Eq. 23
    s2 = 2 * e * r / (e**2 + r**2)  # Eq. 34
    pose = {
        "theta1": np.arctan2(s1, c1),
        "theta2": np.arctan2(s2, c2),
        "p1": np.full(r.shape, L0),  # tangent length from O1 (Fig. 5)
        "p2": np.full(r.shape, e),  # Eq. 15
        "y_obj": r.copy(),
    }
    checks = _Checks(r.shape)
    checks.fail(np.full(r.shape, not (L0 <= L1 <= L0 + L2)), "5-point grasp needs L0 <= L1 <= L0 + L2 (Eq. 21)")
    r5 = r_obj5_max(g)
    if math.isfinite(r5):
        checks.fail(r > r5 * (1 + TOL), f"r_obj > r_obj,5 = {r5:.6g} (Eq. 24): theta1 + theta2 < pi/2")
    _check_pose(checks, g, r, pose["theta1"], pose["theta2"], pose["p1"], pose["p2"], pose["y_obj"], palm=True)
    return pose, checks


def five_point_pose(geometry: FingerGeometry, r_obj: ArrayLike) -> Pose:
    """The 5-point pose (Fig. 5; Eqs. 15, 22-23, 33-34).

    The object touches palm, proximal and distal phalanx (``Y_obj = r_obj``);
    equal tangents from O1 and O2 give ``p1 = L0`` and ``p2 = e = L1 - L0``
    (Eq. 15) and

    * ``cos th1 = (r^2 - L0^2) / (r^2 + L0^2)``, ``sin th1 = 2 L0 r / (r^2 + L0^2)``
      (Eqs. 22, 33),
    * ``cos th2 = (r^2 - e^2) / (r^2 + e^2)``, ``sin th2 = 2 e r / (r^2 + e^2)``
      (Eqs. 23, 34).

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``L0``, ``L1``, ``L2`` [L].
    r_obj : array_like
        Object radius [L], ``> 0``.

    Returns
    -------
    Pose
        Infeasible where Eq. (21) fails, ``r_obj > r_obj,5`` (Eq. 24), or the
        pose is not admissible.  For small objects the fingertips cross the
        symmetry line (a note in ``reason``).
    """
    g = _geometry(geometry)
    r = _r_array(r_obj)
    pose, checks = _five_point(g, r)
    return Pose(**pose, feasible=checks.feasible, reason=checks.reason)


def _enveloping(g: FingerGeometry, r: NDArray[np.float64]) -> tuple[dict[str, NDArray[np.float64]], _Checks]:
    L0, L1 = g.L0, g.L1
    checks = _Checks(r.shape)
    checks.fail(np.full(r.shape, not L1 > L0), "4-point grasp needs L1 > L0 (Eq. 25)")
    with np.errstate(invalid="ignore", divide="ignore"):
        c1 = (r - L0) / L1  # Eq. 39: cos th1 = sin th2
        s1 = np.sqrt(L1**2 - (r - L0) ** 2) / L1  # Eq. 40: sin th1 = cos th2
        th1 = np.arctan2(s1, c1)
        th2 = 0.5 * math.pi - th1  # enveloping: th1 + th2 = pi/2
        p2 = r * np.tan(0.5 * th2)  # Eq. 41 (this form is regular at r = L0)
        p1 = L1 - p2  # equal tangents from O2
        y = L1 * s1 + p2  # Eq. 20, y component, th1 + th2 = pi/2
    checks.fail(np.abs(r - L0) > L1, "no enveloping pose: |r_obj - L0| > L1 (Eq. 40)")
    checks.fail(r < L0 * (1 - TOL), "enveloping pose needs r_obj >= L0 (else theta2 < 0, p2 < 0 in Eqs. 39-41)")
    r4 = r_obj4_max(g)
    if math.isfinite(r4):
        checks.fail(r > r4 * (1 + TOL), f"r_obj > r_obj,4 = {r4:.6g} (Eq. 26)")
    _check_pose(checks, g, r, th1, th2, p1, p2, y, palm=False)
    return {"theta1": th1, "theta2": th2, "p1": p1, "p2": p2, "y_obj": y}, checks


def enveloping_pose(geometry: FingerGeometry, r_obj: ArrayLike) -> Pose:
    """The 4-point enveloping pose, ``theta1 + theta2 = pi/2`` (Eqs. 39-41).

    * ``cos th1 = sin th2 = (r - L0) / L1`` (Eq. 39),
    * ``sin th1 = cos th2 = sqrt(L1^2 - (r - L0)^2) / L1`` (Eq. 40),
    * ``p2 = r tan(th2 / 2) = r (L1 - sqrt(L1^2 - (r - L0)^2)) / (r - L0)`` (Eq. 41),
    * ``p1 = L1 - p2`` (equal tangents from O2), ``Y_obj = L1 sin th1 + p2``.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``L0``, ``L1``, ``L2`` [L].
    r_obj : array_like
        Object radius [L], ``> 0``.

    Returns
    -------
    Pose
        Infeasible where ``L1 <= L0`` (Eq. 25), ``r_obj < L0`` (``theta2 <
        0``), ``r_obj > r_obj,4`` (Eq. 26; the pose would cut into the palm or
        need ``p2 > L2``), or ``|r_obj - L0| > L1``.
    """
    g = _geometry(geometry)
    r = _r_array(r_obj)
    pose, checks = _enveloping(g, r)
    return Pose(**pose, feasible=checks.feasible, reason=checks.reason)


def _eq48_square(L0: float, L1: float, L2: float, r):
    """``H3^2`` of Eq. (48), ``4 L1^2 (L2^2 + r^2) - (L0^2 - L1^2 - L2^2)^2`` [L^4]; trusts its input."""
    k = L0**2 - L1**2 - L2**2
    return -(k**2) + 4 * L1**2 * (L2**2 + r**2)


def _eqs46_47(L0: float, L1: float, L2: float, r, H3):
    """``cos th2`` (Eq. 46), ``sin th2`` (its derived partner) and ``sin th2`` as Eq. (47)
    prints it, at the 3-point pose with ``p2 = L2`` touching the palm; trusts its input."""
    k = L0**2 - L1**2 - L2**2
    den = 2 * L1 * (L2**2 + r**2)
    c2 = (L2 * k + r * H3) / den  # Eq. 46
    s2_derived = (-k * r + L2 * H3) / den  # derived partner of Eq. 46
    s2_printed = (r * (-(L0**2) + L1**2 + L2**2) - L2 * H3) / den  # Eq. 47 as printed
    return c2, s2_derived, s2_printed


def _three_point_max(
    g: FingerGeometry, r: NDArray[np.float64], variant: str
) -> tuple[dict[str, NDArray[np.float64]], NDArray[np.float64], NDArray[np.float64], _Checks]:
    """3-point pose of ``R3max``; also returns the (cos th2, sin th2) that Eq. (43) uses."""
    L0, L1, L2 = g.L0, g.L1, g.L2
    checks = _Checks(r.shape)
    checks.fail(np.full(r.shape, not L1 <= L0 + L2), "3-point grasp needs L1 <= L0 + L2 (Eq. 29)")
    r3 = r_obj3_max(g)
    checks.fail(np.full(r.shape, not math.isfinite(r3)), _NO_R3)
    if math.isfinite(r3):
        checks.fail(r > r3 * (1 + TOL), f"r_obj > r_obj,3 = {r3:.6g} (Eq. 30)")
    with np.errstate(invalid="ignore", divide="ignore"):
        if L1 <= L2 - L0:
            # theta1 = 0, p2 = L0 + L1 (equal tangents from O2 = (L0 + L1, 0))
            q = L0 + L1
            c2 = (r**2 - q**2) / (r**2 + q**2)  # Eq. 44
            s2 = 2 * r * q / (r**2 + q**2)  # Eq. 45
            th1 = np.zeros(r.shape)
            th2 = np.arctan2(s2, c2)
            p2 = np.full(r.shape, q)
        else:
            # p2 = L2, Y_obj = r_obj
            H3 = np.sqrt(_eq48_square(L0, L1, L2, r))  # Eq. 48
            c2, s2_derived, s2_printed = _eqs46_47(L0, L1, L2, r, H3)
            th2 = np.arctan2(s2_derived, c2)
            # O1 -> centre is (-L0, r) in the world and (L1 c2 + L2, r - L1 s2) in the
            # frame of the distal phalanx: the difference of the two angles is th1 + th2
            th12 = np.arctan2(r, -L0) - np.arctan2(r - L1 * s2_derived, L1 * c2 + L2)
            th1 = _wrap(th12 - th2)
            p2 = np.full(r.shape, float(L2))
            s2 = s2_derived if variant == "derived" else s2_printed
            checks.fail(~np.isfinite(H3), "no pose with p2 = L2 touching the palm: H3 of Eq. 48 imaginary")
        y = r.copy()
    _check_pose(checks, g, r, th1, th2, None, p2, y, palm=True)
    pose = {"theta1": th1, "theta2": th2, "p1": np.full(r.shape, np.nan), "p2": p2, "y_obj": y}
    return pose, c2, s2, checks


def three_point_max_pose(geometry: FingerGeometry, r_obj: ArrayLike) -> Pose:
    """The 3-point pose at the upper bound of R (Eqs. 43-48).

    Only the distal phalanx and the palm touch the object (``Y_obj = r_obj``).

    * ``L1 <= L2 - L0``: the limit is ``theta1 = 0``; then ``p2 = L0 + L1``
      and ``cos th2 = (r^2 - (L0+L1)^2) / (r^2 + (L0+L1)^2)``,
      ``sin th2 = 2 r (L0+L1) / (r^2 + (L0+L1)^2)`` (Eqs. 44-45).
    * otherwise the contact is at the tip, ``p2 = L2``:
      ``cos th2 = (L2 (L0^2 - L1^2 - L2^2) + r H3) / (2 L1 (L2^2 + r^2))``
      (Eq. 46), ``H3 = sqrt(4 L1^2 (L2^2 + r^2) - (L0^2 - L1^2 - L2^2)^2)``
      (Eq. 48), and - derived, Eq. (47) is misprinted -
      ``sin th2 = (r (L1^2 + L2^2 - L0^2) + L2 H3) / (2 L1 (L2^2 + r^2))``.
      Derivation: in the frame of the distal phalanx the vector from O1 to
      the centre is ``(L1 cos th2 + L2, r - L1 sin th2)``; its length is
      ``sqrt(L0^2 + r^2)``, which gives ``L2 cos th2 - r sin th2 =
      (L0^2 - L1^2 - L2^2) / (2 L1)``.  ``theta1`` follows from the direction
      of that vector.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``L0``, ``L1``, ``L2`` [L].
    r_obj : array_like
        Object radius [L], ``> 0``.

    Returns
    -------
    Pose
        ``p1`` is NaN (no proximal contact).  Infeasible where Eq. (29) fails,
        ``r_obj > r_obj,3`` (Eq. 30) or the pose is not admissible.
    """
    g = _geometry(geometry)
    r = _r_array(r_obj)
    pose, _, _, checks = _three_point_max(g, r, "derived")
    return Pose(**pose, feasible=checks.feasible, reason=checks.reason)


# --------------------------------------------------------------------------- feasibility
@dataclass(frozen=True)
class GraspFeasibility:
    """Whether a grasp type can occur, elementwise over ``r_obj``.

    Attributes
    ----------
    grasp_type : str
    feasible : ndarray of bool
    reason : ndarray of object (str)
        Why not (equation numbers included) where not feasible; ``""`` or a
        ``"note: ..."`` where feasible.
    """

    grasp_type: str
    feasible: NDArray[np.bool_]
    reason: NDArray[np.object_]


def grasp_feasibility(geometry: FingerGeometry, r_obj: ArrayLike, variant: str = "derived") -> dict[str, GraspFeasibility]:
    """Can each grasp type hold an object of radius ``r_obj``?  And if not, why.

    Implements the existence conditions and size limits of Eqs. (21)-(32).
    For the 5-point grasp, whose pose is unique (Eqs. 22-23), the pose is
    also checked (:func:`_check_pose`); for small objects it puts the
    fingertips across the symmetry line, which is reported as a
    ``"note: ..."`` in ``reason`` without making the grasp infeasible.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``L0``, ``L1``, ``L2`` [L].
    r_obj : array_like
        Object radius [L], ``> 0``; any shape.
    variant : {"derived", "printed"}
        ``"printed"`` uses the ``2/2`` of Eq. (26).

    Returns
    -------
    dict of str to GraspFeasibility
        Keyed by :data:`GRASP_TYPES`; arrays have the shape of ``r_obj``.
        Never NaN, never raises for a valid input.

    Raises
    ------
    InvalidParameterError
        Non-finite or non-positive ``r_obj``, unknown ``variant``, bad geometry.
    """
    g = _geometry(geometry)
    variant = _variant(variant)
    r = _r_array(r_obj)
    return _memoized(("grasp_feasibility", variant), lambda: _grasp_feasibility(g, r, variant))


def _grasp_feasibility(g: FingerGeometry, r: NDArray[np.float64], variant: str) -> dict[str, GraspFeasibility]:
    limits = object_size_limits(g, variant)
    out: dict[str, GraspFeasibility] = {}

    _, c5 = _five_point(g, r)
    out["5-point"] = _with_checks(GraspFeasibility("5-point", c5.feasible, c5.reason), c5)

    for gt, cond_msg, r_name, eq in (
        ("4-point", "4-point grasp needs L1 > L0 (Eq. 25)", "r_obj,4", "Eq. 26"),
        ("3-point", "3-point grasp needs L1 <= L0 + L2 (Eq. 29)" if g.L1 > g.L0 + g.L2 else _NO_R3,
         "r_obj,3", "Eq. 30"),
    ):
        lim = limits[gt]
        ch = _Checks(r.shape)
        ch.fail(np.full(r.shape, not lim.exists), cond_msg)
        if lim.exists:
            ch.fail(r > lim.r_max * (1 + TOL), f"r_obj > {r_name} = {lim.r_max:.6g} ({eq})")
        out[gt] = _with_checks(GraspFeasibility(gt, ch.feasible, ch.reason), ch)

    lim = limits["2-point"]
    ch = _Checks(r.shape)
    upper = "r_obj,3 (Eq. 31)" if g.L1 <= g.L0 + g.L2 else "r_obj,4 (Eq. 31)"
    ch.fail(r >= lim.r_max, f"r_obj >= {upper} = {lim.r_max:.6g}")
    ch.fail(r <= lim.r_min, f"r_obj <= L0 - L1 = {lim.r_min:.6g} (Eq. 32)")
    out["2-point"] = _with_checks(GraspFeasibility("2-point", ch.feasible, ch.reason), ch)
    return out

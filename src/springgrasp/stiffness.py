"""Ranges of the spring stiffness K per grasp type (Section 4.1, Eq. 11, Fig. 8).

For each grasp type the R bounds of Section 3.2 (module
:mod:`springgrasp.rbounds`) come with the pose at which they occur.  At that
pose the linkage gives ``gamma`` and J2 (Eqs. 3b, 4), and Eq. (11) turns the
bound on R into a stiffness.  "The ranges of the spring stiffness is the value
between the stiffness in maximal R and the stiffness in minimal R" (Section
4.1), so the range of a grasp type is ``[min, max]`` of ``K(R_min)`` and
``K(R_max)``; both are reported too.

Everything is vectorised: ``mu`` and ``r_obj`` broadcast against each other.

Units: ``K`` [N m/rad]; ``Ta`` [N m]; ``r_obj`` and contact locations [L]; ``R`` [1]; angles [rad].
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import real_array
from .geometry import Finger, FingerGeometry, load_geometry
from .kinematics import _j2_entries, _solve_linkage, wrap_angle
from .grasptypes import GRASP_TYPES
from .rbounds import _r_bounds, _variant
from .palm import _limits as _palm_limits, setup_arg
from .statics import _stiffness_for_ratio, _stiffness_for_transmission

__all__ = ["KRange", "k_ranges", "k_at_bound"]


def _is_linkage(g: Finger) -> bool:
    """The paper's finger: Eq. (11) with J2 of Eq. (3b), exactly as the paper computes it."""
    return g.spring_between_links


_MSG_NO_CLOSE = "the a-b-c linkage cannot close at the pose of this bound"
_MSG_SINGULAR = "Eq. (11) is singular at this pose (gamma = gamma0 or a dead point of the linkage)"
_MSG_SINGULAR_T = "Eq. (11) generalised is singular at this pose (no spring deflection or a singular transmission)"


@dataclass(frozen=True)
class KRange:
    """K range of one grasp type (arrays broadcast over ``mu`` and ``r_obj``).

    Attributes
    ----------
    grasp_type : str
        ``"2-point"`` ... ``"5-point"``.
    K_min, K_max : ndarray
        Lower and upper end of the stiffness range [N m / rad]; NaN where not
        ``feasible``.
    K_at_R_min, K_at_R_max : ndarray
        Eq. (11) at the lower and the upper R bound [N m / rad].
    R_min, R_max : ndarray
        The R bounds [dimensionless].
    feasible : ndarray of bool
        The grasp type can occur for this object, both bound poses lie in the
        linkage's workspace and Eq. (11) is finite there.
    physical : ndarray of bool
        ``feasible`` and Eq. (11) gives ``K > 0`` at both bounds.  Where it is
        False but ``feasible`` is True, part of the range needs a spring of
        negative stiffness, which no spring provides.
    poses : dict
        ``{"R_min": {...}, "R_max": {...}}`` with ``theta1``, ``theta2`` [rad],
        ``p1``, ``p2`` [L] and ``gamma`` [rad] at each bound (the spring angle:
        ``theta2`` for a spring at the distal joint, :mod:`springgrasp.fingers`).
    reason : ndarray of str
        Empty where feasible; otherwise why not (built on first access).
    """

    grasp_type: str
    K_min: NDArray[np.float64]
    K_max: NDArray[np.float64]
    K_at_R_min: NDArray[np.float64]
    K_at_R_max: NDArray[np.float64]
    R_min: NDArray[np.float64]
    R_max: NDArray[np.float64]
    feasible: NDArray[np.bool_]
    physical: NDArray[np.bool_]
    poses: dict = field(repr=False)
    _why: tuple = field(repr=False, default=())

    @functools.cached_property
    def reason(self) -> NDArray[np.str_]:
        """Why the grasp type's K range does not exist, elementwise ('' where feasible)."""
        out = np.full(self.feasible.shape, "", dtype=object)
        for label, code, bound_reason in self._why:
            code = np.broadcast_to(code, out.shape)
            bound_reason = np.broadcast_to(bound_reason, out.shape)
            todo = (out == "") & (code > 0)
            if not todo.any():
                continue
            msgs = np.where(code == 1, bound_reason, np.where(code == 2, _MSG_NO_CLOSE,
                                                              np.where(code == 3, _MSG_SINGULAR, _MSG_SINGULAR_T)))
            out[todo] = [f"{label}: {m}" for m in msgs[todo]]
        return out.astype(str)


class _LinkageCache:
    """Linkage angles and J2 per distinct pose: several R bounds share a pose
    (Eqs. 38, 55), so each pose is solved once; a pose that takes some elements
    from poses already solved (Eqs. 55, 62 select elementwise) is solved only
    where it is new, and a pose constant along an axis once per slice."""

    def __init__(self, g: FingerGeometry) -> None:
        self.g = g
        self._store: dict = {}
        self._solved: list = []

    def _solve(self, t1: NDArray, t2: NDArray):
        finite = np.isfinite(t1) & np.isfinite(t2)
        t1, t2 = np.where(finite, t1, 0.0), np.where(finite, t2, 0.0)
        if not _is_linkage(self.g):  # any finger: its transmission (Eq. T4)
            m11, m12, m21, m22, dgamma, ok = self.g._transmission(t1, t2)
            return (dgamma + self.g.gamma0, ok & finite, m11, m12, m21, m22, dgamma)
        pose = _solve_linkage(t1, t2, self.g, strict=False)
        closes = np.asarray(pose.closes) & finite
        return (pose.gamma, closes, *_j2_entries(pose, self.g))

    def __call__(self, th1: NDArray, th2: NDArray):
        key = (th1.shape, hash(th1.tobytes()), hash(th2.tobytes()))
        hit = self._store.get(key)
        if hit is None:
            shape = np.broadcast_shapes(th1.shape, th2.shape)
            T1, T2 = np.broadcast_to(th1, shape), np.broadcast_to(th2, shape)
            todo = np.ones(shape, dtype=bool)
            parts = []
            for S1, S2, res in self._solved:
                if S1.shape != shape:
                    continue
                m = todo & (T1.view(np.int64) == S1.view(np.int64)) & (T2.view(np.int64) == S2.view(np.int64))
                if m.any():
                    parts.append((m, res))
                    todo &= ~m
            if not parts:
                t1, t2 = _reduce_constant_axes(T1, T2)
                vals = tuple(np.broadcast_to(v, shape) for v in self._solve(t1, t2))
            else:
                n = 6 if _is_linkage(self.g) else 7
                vals = tuple(np.empty(shape, dtype=bool if k == 1 else float) for k in range(n))
                for m, res in parts:
                    for out, v in zip(vals, res):
                        out[m] = v[m]
                if todo.any():
                    for out, v in zip(vals, self._solve(T1[todo], T2[todo])):
                        out[todo] = v
            self._solved.append((T1, T2, vals))
            hit = (vals[0], vals[1], vals[2:])
            self._store[key] = hit
        return hit


def _reduce_constant_axes(th1: NDArray, th2: NDArray) -> tuple[NDArray, NDArray]:
    """The first slice of ``th1``, ``th2`` along every axis on which both are
    constant (bit for bit), as contiguous arrays that broadcast back to the full
    shape: a pose that depends on ``r_obj`` only is solved once per ``r_obj``."""
    for ax, n in enumerate(th1.shape):
        if n > 1:
            sl = tuple(slice(0, 1) if k == ax else slice(None) for k in range(th1.ndim))
            if all(bool(np.all(t.view(np.int64) == t[sl].view(np.int64))) for t in (th1, th2)):
                th1, th2 = th1[sl], th2[sl]
    return np.array(th1, dtype=float, order="C"), np.array(th2, dtype=float, order="C")


def k_at_bound(bound, Ta: ArrayLike, geometry: FingerGeometry | None = None):
    """Eq. (11) evaluated at the pose of one R bound.

    Parameters
    ----------
    bound : springgrasp.rbounds.BoundPose
        R bound with its pose (``R``, ``theta1``, ``theta2``, ``feasible``, ``reason``).
    Ta : array_like
        Motor torque [N m].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    K : ndarray
        Stiffness [N m / rad], NaN where not feasible.
    gamma : ndarray
        Spring angle at the pose [rad].
    feasible : ndarray of bool
        The bound is feasible, the linkage closes and Eq. (11) is finite.
    code : ndarray of int8
        0 feasible, 1 the bound itself is infeasible (see ``bound.reason``),
        2 the linkage cannot close, 3 Eq. (11) is singular, 4 Eq. (11) generalised (Eq. T4, a
        finger other than the paper's) is singular.
    """
    g = load_geometry(geometry)
    return _k_at_bound(bound, real_array("Ta", Ta, positive=True), g, _LinkageCache(g))


def _k_at_bound(bound, Ta: NDArray, g: FingerGeometry, cache: _LinkageCache):
    """Kernel of :func:`k_at_bound`: trusts its input."""
    R = np.asarray(bound.R, dtype=float)
    ok_b = np.asarray(bound.feasible, dtype=bool)
    th1 = np.asarray(bound.theta1, dtype=float)
    th2 = np.asarray(bound.theta2, dtype=float)
    gamma, closes, coeffs = cache(th1, th2)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if _is_linkage(g):
            K = _stiffness_for_ratio(np.where(ok_b, R, 0.0), Ta, wrap_angle(gamma - g.gamma0), *coeffs)  # Eq. 11
        else:
            m11, m12, m21, m22, dgamma = coeffs
            K = _stiffness_for_transmission(np.where(ok_b, R, 0.0), Ta, dgamma, m11, m12, m21, m22)  # Eq. T4
    finite = np.isfinite(K)
    ok = ok_b & closes & finite
    code = np.where(ok_b, np.where(closes, np.where(finite, 0, 3 if _is_linkage(g) else 4), 2), 1).astype(np.int8)
    return np.where(ok, K, np.nan), np.where(ok, gamma, np.nan), ok, code


def k_ranges(
    geometry: FingerGeometry | None = None,
    Ta: ArrayLike = 1.0,
    mu: ArrayLike = 0.5,
    r_obj: ArrayLike = 1.5,
    *,
    variant: str = "derived",
    setup: str = "fixed",
) -> dict[str, KRange]:
    """Stiffness range of every grasp type (Section 4.1, Eq. 11, Fig. 8).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    Ta : array_like
        Motor torque [N m], ``> 0``.  K is exactly proportional to it.
    mu : array_like
        Static friction coefficient [dimensionless], ``>= 0``.
    r_obj : array_like
        Object radius [L], ``> 0``.  Broadcasts against ``mu``.
    variant : {"derived", "printed"}
        R bounds re-derived from the contact constraints (default) or as
        printed in the paper (see :mod:`springgrasp.rbounds`).
    setup : {"fixed", "palm"}
        ``"fixed"`` (default): the paper's ranges -- the object held in space and
        the 3-point friction at the ``+mu`` end of the cone (Eqs. 35, 43, 55).
        ``"palm"``: the object free on the symmetry line with the palm present;
        the 3-point range is then the ``K`` at which a 3-point grasp *on the
        palm* exists with static friction anywhere inside the cone and a palm
        that pushes (:func:`springgrasp.palm.palm_k_interval`; its hull, with
        ``R_min``, ``R_max`` = ``T2 / T1`` and the poses at the two limiting
        states).  The 2-, 4- and 5-point ranges are not derived for this
        set-up (with friction inside the cone their statics are indeterminate):
        they come back not feasible, with that reason.

    Returns
    -------
    dict of str to KRange
        Keyed by ``"5-point"``, ``"4-point"``, ``"3-point"``, ``"2-point"``.
        A grasp type that cannot occur is a result with ``feasible`` False and
        a ``reason``, not an error.

    Raises
    ------
    InvalidParameterError
        On non-finite input, ``mu < 0``, ``r_obj <= 0`` or ``Ta <= 0``.
    """
    g = load_geometry(geometry)
    Ta_a = real_array("Ta", Ta, positive=True)
    mu_a = real_array("mu", mu, nonnegative=True)
    r_a = real_array("r_obj", r_obj, positive=True)
    if setup_arg(setup) == "palm":
        return _palm_k_ranges(g, Ta_a, mu_a, r_a)
    return _k_ranges(g, Ta_a, mu_a, r_a, _variant(variant))


_MSG_PALM_ONLY_3 = ("not derived here: with static friction anywhere inside the cone this "
                    "grasp type's statics are indeterminate (the palm set-up is derived for the 3-point grasp)")


def _palm_k_ranges(g: Finger, Ta_a: NDArray, mu_a: NDArray, r_a: NDArray) -> dict[str, KRange]:
    """Kernel of :func:`k_ranges` with ``setup="palm"``: trusts its input."""
    Ta_b, mu_b, r_b = np.broadcast_arrays(Ta_a, mu_a, r_a)
    shape = Ta_b.shape
    nan = np.full(shape, np.nan)
    keys = ("K_min", "K_max", "K_at_R_min", "K_at_R_max", "R_min", "R_max")
    vals = {k: nan.copy() for k in keys}
    pose_keys = ("theta1", "theta2", "p1", "p2", "gamma")
    poses = {b: {k: nan.copy() for k in pose_keys} for b in ("R_min", "R_max")}
    feas = np.zeros(shape, bool)
    why = np.full(shape, "", dtype=object)
    for idx in np.ndindex(shape):
        lim = _palm_limits(g, float(Ta_b[idx]), float(mu_b[idx]), float(r_b[idx]))
        if not lim["feasible"]:
            why[idx] = lim["reason"]
            continue
        feas[idx] = True
        vals["K_min"][idx], vals["K_max"][idx] = lim["K_min"], lim["K_max"]
        ends = sorted(((lim["lower"], lim["K_min"]), (lim["upper"], lim["K_max"])),
                      key=lambda e: (np.nan_to_num(e[0]["R"], nan=np.inf), e[1]))
        for b, (pose, K) in zip(("R_min", "R_max"), ends):
            vals["K_at_" + b][idx], vals[b][idx] = K, pose["R"]
            for k in ("theta1", "theta2", "p2"):
                poses[b][k][idx] = pose[k]
            poses[b]["gamma"][idx] = pose["dgamma"] + g.gamma0
    out: dict[str, KRange] = {}
    for gt in GRASP_TYPES:
        if gt == "3-point":
            out[gt] = KRange(gt, vals["K_min"], vals["K_max"], vals["K_at_R_min"], vals["K_at_R_max"],
                             vals["R_min"], vals["R_max"], feas, feas & (vals["K_min"] >= 0), poses,
                             (("3-point on the palm", np.where(feas, 0, 1), why.astype(str)),))
        else:
            no = np.zeros(shape, bool)
            out[gt] = KRange(gt, nan, nan, nan, nan, nan, nan, no, no,
                             {b: {k: nan for k in pose_keys} for b in ("R_min", "R_max")},
                             (("palm set-up", np.ones(shape, int), np.full(shape, _MSG_PALM_ONLY_3)),))
    return out


def _k_ranges(g: FingerGeometry, Ta_a: NDArray, mu_a: NDArray, r_a: NDArray, variant: str) -> dict[str, KRange]:
    """Kernel of :func:`k_ranges`: trusts its input."""
    bounds = _r_bounds(g, mu_a, r_a, variant)
    cache = _LinkageCache(g)
    out: dict[str, KRange] = {}
    for gt in GRASP_TYPES:
        lo, hi = bounds[gt]["min"], bounds[gt]["max"]
        K_lo, gam_lo, ok_lo, code_lo = _k_at_bound(lo, Ta_a, g, cache)
        K_hi, gam_hi, ok_hi, code_hi = _k_at_bound(hi, Ta_a, g, cache)
        shape = np.broadcast_shapes(K_lo.shape, K_hi.shape)
        ok = np.broadcast_to(ok_lo & ok_hi, shape)
        K_lo_b, K_hi_b = np.broadcast_to(K_lo, shape), np.broadcast_to(K_hi, shape)
        kmin = np.where(ok, np.fmin(K_lo_b, K_hi_b), np.nan)
        kmax = np.where(ok, np.fmax(K_lo_b, K_hi_b), np.nan)

        def pose_of(b, gam):
            return {
                "theta1": np.broadcast_to(np.asarray(b.theta1, dtype=float), shape),
                "theta2": np.broadcast_to(np.asarray(b.theta2, dtype=float), shape),
                "p1": np.broadcast_to(np.asarray(b.p1, dtype=float), shape),
                "p2": np.broadcast_to(np.asarray(b.p2, dtype=float), shape),
                "gamma": np.broadcast_to(gam, shape),
            }

        out[gt] = KRange(
            grasp_type=gt,
            K_min=kmin,
            K_max=kmax,
            K_at_R_min=K_lo_b,
            K_at_R_max=K_hi_b,
            R_min=np.broadcast_to(np.asarray(lo.R, dtype=float), shape),
            R_max=np.broadcast_to(np.asarray(hi.R, dtype=float), shape),
            feasible=ok,
            physical=ok & (K_lo_b > 0) & (K_hi_b > 0),
            poses={"R_min": pose_of(lo, gam_lo), "R_max": pose_of(hi, gam_hi)},
            _why=(("R_min", code_lo, lo.reason), ("R_max", code_hi, hi.reason)),
        )
    return out

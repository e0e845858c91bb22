"""The 3-point grasp with the object resting on the palm: its equilibria with
static friction anywhere inside the cone, and the palm reaction.

Why this module exists
----------------------
The paper's 3-point equilibrium (Eq. 17) and its R bounds (Eqs. 35, 43, 55)
put the distal friction at the ``+mu`` end of the cone (``G = cos theta2 + mu
sin theta2``, below Eq. 5).  That friction pulls the object along the distal
phalanx towards its tip, i.e. away from the palm whenever the phalanx points
back over the object.  On the curve of the grasp-state plane where the object
rests on the palm the palm would then have to *pull*.  A real 3-point grasp on
a palm is held by static friction somewhere inside the cone, and the palm can
only push.  This module finds those grasps for any finger.

The statics (the book's derivation; any finger of :mod:`springgrasp.fingers`)
-----------------------------------------------------------------------------
The right finger's base O1 is at ``(L0, 0)``, the palm is the line ``y = 0``,
the object's centre is ``(0, Y)``.  With ``phi = theta1 + theta2`` the distal
phalanx points along ``t = (cos phi, sin phi)``; its inner normal is ``n =
(-sin phi, cos phi)``.  The distal contact lies on the object (Eq. 20).  The
force of the finger on the object is ``f = fn n + ft t`` with ``ft = lam fn``
(static friction: ``|lam| <= mu``).  Moments about O2 and O1 of the finger
give its joint torques (the transpose of Eq. 2's ``J0`` with ``F1 = 0`` and
``mu`` replaced by ``lam``)::

    T2 = fn p2                                              (P1)
    T1 = fn (p2 + L1 cos theta2 + lam L1 sin theta2)         (P2)

so ``fn = T2 / p2`` and ``lam = (p2 T1 / T2 - p2 - L1 cos theta2) / (L1 sin
theta2)``; ``lam = +mu`` is Eq. (17).  The object's force balance along the
symmetry line (Eq. 12 with ``F1 = 0``, both fingers)::

    F_palm = -2 fn (cos phi + lam sin phi) >= 0              (P3)

On the palm curve (``Y = r_obj``, the distal line tangent to the object,
:func:`springgrasp.equilibrium.theta1_palm_contact`) a state is a 3-point
grasp on the palm when ``fn > 0``, ``|lam| <= mu``, (P3) holds, the object's
centre lies at least ``r_obj`` from the proximal phalanx (no overlap; touching
would make it a 4- or 5-point grasp) and the contact is off the fingertip
(``0 < p2 < tip L2``, ``tip = 0.99`` as the simulation's label rule).  The
admissible friction band at a state is ``[-mu, min(mu, -cot phi)]``
(``sin phi > 0``); it is empty where ``cot phi > mu``.

The torques are ``T = m_a Ta + m_k K dgamma`` (Eqs. 6, 9, 10; any finger's
transmission), so each condition is linear in ``k = K / Ta`` at a fixed pose
and the set of ``k`` at which a pose is a palm grasp is an interval, found in
closed form (:func:`palm_k_interval`).  The labels P1-P3 are this library's,
not the paper's.

Units: angles [rad], lengths [L], ``K`` [N m/rad], ``Ta`` [N m], forces per
unit of ``Ta`` are [1/L]; ``fn``, ``ft``, ``F_palm`` [N m / L].
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import choice_arg, int_arg, real_array, real_scalar
from .equilibrium import MAX_MU, _transmission_torques
from .errors import InvalidParameterError
from .geometry import Finger, load_geometry

__all__ = ["SETUPS", "TIP", "PalmWindow", "palm_grasps", "palm_k_interval", "palm_window_measure", "palm_window_map",
           "setup_arg"]

#: Set-ups of the object: ``"fixed"`` -- held in space (the paper's assumption,
#: the friction of Eq. 2 as printed); ``"palm"`` -- free on the symmetry line,
#: resting on the palm or lifted from it (a gripper with a palm).
SETUPS = ("fixed", "palm")
#: Fraction of ``L2`` beyond which the contact counts as on the fingertip (the
#: simulation's label rule, :mod:`springgrasp.sim.area`).
TIP = 0.99
#: ``theta2`` samples of the palm curve (midpoints of equal cells of ``(0, pi)``).
N_CURVE = 2001
_NO_OVERLAP = 1.0 - 1e-9  # relative tolerance of the proximal clearance


def setup_arg(setup: Any) -> str:
    """Validate a ``setup`` argument.

    Parameters
    ----------
    setup : str
        One of :data:`SETUPS`.

    Returns
    -------
    str

    Raises
    ------
    InvalidParameterError
        Naming ``setup`` when it is not one of :data:`SETUPS`.
    """
    return choice_arg("setup", setup, SETUPS)


@dataclass(frozen=True)
class PalmWindow:
    """The 3-point grasps on the palm of one finger, spring and object.

    Attributes
    ----------
    intervals : tuple of (float, float)
        The ``theta2`` intervals [rad] of states in equilibrium (sorted, disjoint).
    measure : float
        Their total length [rad].
    reason : str
        Empty when ``intervals`` is not; otherwise why no state qualifies.
    theta2, theta1, p2 : ndarray
        The palm curve [rad], [rad], [L] (NaN where the distal phalanx cannot
        touch the object resting on the palm).
    fn, ft, F_palm : ndarray
        Normal and tangential force of one finger on the object and the palm
        reaction [N m / L] (P1-P3), where the statics are defined.
    lam : ndarray
        ``ft / fn`` that equilibrium needs [dimensionless].
    lam_max : ndarray
        Upper end of the admissible band, ``min(mu, -cot phi)`` (the lower end is ``-mu``).
    ok : ndarray of bool
        The state is a 3-point grasp on the palm (all conditions of the module docstring).
    K, Ta, mu, r_obj : float
        The inputs [N m/rad], [N m], [1], [L].
    """

    intervals: tuple[tuple[float, float], ...]
    measure: float
    reason: str
    theta2: NDArray[np.float64] = field(repr=False)
    theta1: NDArray[np.float64] = field(repr=False)
    p2: NDArray[np.float64] = field(repr=False)
    fn: NDArray[np.float64] = field(repr=False)
    ft: NDArray[np.float64] = field(repr=False)
    F_palm: NDArray[np.float64] = field(repr=False)
    lam: NDArray[np.float64] = field(repr=False)
    lam_max: NDArray[np.float64] = field(repr=False)
    ok: NDArray[np.bool_] = field(repr=False)
    K: float = 0.0
    Ta: float = 1.0
    mu: float = 0.5
    r_obj: float = 1.5

    @property
    def empty(self) -> bool:
        """No 3-point grasp on the palm exists."""
        return not self.intervals

    def to_dict(self) -> dict[str, Any]:
        """The window as JSON-ready numbers (the curve left out)."""
        return {"K": self.K, "Ta": self.Ta, "mu": self.mu, "r_obj": self.r_obj,
                "intervals": [list(iv) for iv in self.intervals], "measure": self.measure,
                "reason": self.reason}


# --------------------------------------------------------------------------- the palm curve
@dataclass(frozen=True)
class _Curve:
    """The palm curve and the K-independent parts of its statics (per unit Ta)."""

    theta2: NDArray[np.float64]
    theta1: NDArray[np.float64]
    p2: NDArray[np.float64]
    phi: NDArray[np.float64]
    geo_ok: NDArray[np.bool_]     # on the palm, tangent, off the tip, clear of the proximal phalanx
    T1a: NDArray[np.float64]
    T1k: NDArray[np.float64]
    T2a: NDArray[np.float64]
    T2k: NDArray[np.float64]
    width: float
    reach: NDArray[np.bool_]      # the distal line can touch the object resting on the palm


def _segment_distance(px, py, ax, ay, bx, by):
    """Distance of the point ``(px, py)`` from the segment ``a b`` [L]."""
    dx, dy = bx - ax, by - ay
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.clip(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    return np.hypot(px - ax - s * dx, py - ay - s * dy)


def _palm_curve(g: Finger, r: float, n: int = N_CURVE) -> _Curve:
    """The palm curve at the midpoints of ``n`` cells of ``(0, pi)`` (trusts its input)."""
    width = np.pi / n
    t2 = (np.arange(n) + 0.5) * width
    arg = (r - g.L1 * np.sin(t2)) / np.hypot(g.L0, r)          # Eq. 20 with Y_obj = r_obj
    reach = np.abs(arg) <= 1.0
    phi = np.where(reach, np.arctan2(g.L0, r) + np.arccos(np.clip(arg, -1.0, 1.0)), np.nan)
    t1 = phi - t2
    p2 = r * np.sin(phi) - g.L0 * np.cos(phi) - g.L1 * np.cos(t2)  # (P - O2) . t
    o2x, o2y = g.L0 + g.L1 * np.cos(t1), g.L1 * np.sin(t1)
    clear = _segment_distance(0.0, r, g.L0, 0.0, o2x, o2y) >= _NO_OVERLAP * r
    with np.errstate(invalid="ignore"):
        geo_ok = reach & (p2 > 0.0) & (p2 < TIP * g.L2) & clear & (t1 > 0.0) & (t1 < np.pi)
    m11, m12, m21, m22, dg, tok = _transmission_torques(np.where(reach, t1, 0.0), t2, g)
    geo_ok &= np.asarray(tok, bool)
    z = lambda a: np.where(geo_ok, a, np.nan)  # noqa: E731
    return _Curve(t2, z(t1), z(p2), z(phi), geo_ok, z(m11), z(m12 * dg), z(m21), z(m22 * dg), width, reach)


def _conditions(c: _Curve, L1: float, mu: float, k: NDArray[np.float64]):
    """The statics (P1-P3) at ``k = K / Ta`` (rows) along the curve (columns), per unit Ta."""
    k = np.asarray(k, float)[..., None]
    T1 = c.T1a + c.T1k * k
    T2 = c.T2a + c.T2k * k
    with np.errstate(invalid="ignore", divide="ignore"):
        fn = T2 / c.p2                                                               # P1
        lam = (c.p2 * T1 / T2 - c.p2 - L1 * np.cos(c.theta2)) / (L1 * np.sin(c.theta2))  # P2
        F_palm = -2.0 * fn * (np.cos(c.phi) + lam * np.sin(c.phi))                    # P3
        lam_max = np.broadcast_to(np.minimum(mu, -np.cos(c.phi) / np.sin(c.phi)), fn.shape)
        ok = c.geo_ok & (fn > 0.0) & (np.abs(lam) <= mu) & (F_palm >= 0.0)
    return fn, lam, F_palm, lam_max, ok


def _intervals(t2: NDArray[np.float64], ok: NDArray[np.bool_], width: float) -> tuple[tuple[float, float], ...]:
    """Runs of ``ok`` as ``theta2`` intervals, each sample standing for its cell [rad]."""
    if not ok.any():
        return ()
    d = np.diff(np.concatenate(([0], ok.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    h = 0.5 * width
    return tuple((float(t2[a] - h), float(t2[b] + h)) for a, b in zip(starts, ends))


def _why_empty(c: _Curve, fn, lam, F_palm, mu: float) -> str:
    """The first condition no state of the palm curve meets (module docstring)."""
    if not c.reach.any():
        return "the object cannot rest on the palm against the distal phalanx (Eq. 20 with Y_obj = r_obj has no pose)"
    if not c.geo_ok.any():
        return ("no pose of the palm curve has the contact on the distal phalanx (0 < p2 < 0.99 L2), "
                "clear of the proximal phalanx, with a regular transmission")
    push = c.geo_ok & (fn > 0.0)
    if not push.any():
        return "the distal phalanx does not push on the object anywhere on the palm curve (fn <= 0)"
    if not (push & (np.abs(lam) <= mu)).any():
        return f"equilibrium on the palm curve needs more friction than mu = {mu:g} (|ft / fn| > mu)"
    return ("every equilibrium on the palm curve within the friction cone needs the palm to pull "
            "(F_palm < 0): the distal friction lifts the object off the palm")


# --------------------------------------------------------------------------- public
def _inputs(geometry, K, Ta, mu, r_obj):
    g = load_geometry(geometry)
    Ta = real_scalar("Ta", Ta, positive=True)
    K = real_scalar("K", K, nonnegative=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    if mu > MAX_MU:
        raise InvalidParameterError("mu", f"must satisfy |mu| <= {MAX_MU:g}")
    r = real_scalar("r_obj", r_obj, positive=True)
    return g, K, Ta, mu, r


def palm_grasps(geometry: Finger | None = None, K: float = 2.5, Ta: float = 1.0, mu: float = 0.5,
                r_obj: float = 1.5, *, n: int = N_CURVE) -> PalmWindow:
    """The 3-point grasps with the object resting on the palm that are in equilibrium.

    The states of the palm curve (``Y_obj = r_obj``, the distal contact only,
    ``F1 = 0``) with ``fn > 0``, static friction inside the cone (``|ft| <= mu
    fn``), a palm that pushes (``F_palm >= 0``), the object's centre at least
    ``r_obj`` from the proximal phalanx and the contact off the fingertip
    (``p2 < 0.99 L2``): conditions P1-P3 of the module docstring.

    Parameters
    ----------
    geometry : Finger, optional
        Any finger (:class:`springgrasp.FingerGeometry`, :class:`springgrasp.FourBarFinger`,
        :class:`springgrasp.TendonFinger`, :class:`springgrasp.NumericFinger`, a mapping or a
        JSON file); default :data:`springgrasp.TABLE1`.
    K : float
        Spring stiffness [N m/rad], ``>= 0``.
    Ta : float
        Motor torque [N m], ``> 0``.
    mu : float
        Static friction coefficient at the distal contact [dimensionless], ``>= 0``.
    r_obj : float
        Object radius [L], ``> 0``.
    n : int
        Samples of the palm curve (midpoints of ``n`` equal cells of ``theta2 in (0, pi)``).

    Returns
    -------
    PalmWindow
        The ``theta2`` intervals [rad], their ``measure`` [rad] and the forces
        along the palm curve.  A finger or object for which no state qualifies
        gets an empty window with its ``reason``, not an error.

    Raises
    ------
    InvalidParameterError
        On a bad number (naming it), ``K < 0``, ``Ta <= 0``, ``mu < 0``, ``r_obj <= 0``, ``n < 8``.
    """
    g, K, Ta, mu, r = _inputs(geometry, K, Ta, mu, r_obj)
    n = int_arg("n", n, 8)
    c = _palm_curve(g, r, n)
    fn, lam, F_palm, lam_max, ok = (a[0] for a in _conditions(c, g.L1, mu, np.array([K / Ta])))
    iv = _intervals(c.theta2, ok, c.width)
    return PalmWindow(iv, float(sum(b - a for a, b in iv)), "" if iv else _why_empty(c, fn, lam, F_palm, mu),
                      c.theta2, c.theta1, c.p2, fn * Ta, lam * fn * Ta, F_palm * Ta, lam, lam_max, ok,
                      K, Ta, mu, r)


def palm_window_measure(geometry: Finger | None = None, K: ArrayLike = 2.5, Ta: float = 1.0, mu: float = 0.5,
                        r_obj: float = 1.5, *, n: int = N_CURVE) -> NDArray[np.float64]:
    """The measure of :func:`palm_grasps` at many ``K`` at once [rad].

    Parameters
    ----------
    geometry, Ta, mu, r_obj, n : see :func:`palm_grasps`
    K : array_like
        Spring stiffnesses [N m/rad], ``>= 0``.

    Returns
    -------
    ndarray
        ``measure`` per ``K`` (the shape of ``K``) [rad].
    """
    g, _, Ta, mu, r = _inputs(geometry, 0.0, Ta, mu, r_obj)
    Ks = real_array("K", K, nonnegative=True)
    n = int_arg("n", n, 8)
    c = _palm_curve(g, r, n)
    ok = _conditions(c, g.L1, mu, Ks.ravel() / Ta)[-1]
    return (ok.sum(axis=-1) * c.width).reshape(Ks.shape)


def palm_window_map(geometry: Finger | None = None, K: ArrayLike = 2.5, Ta: float = 1.0, mu: float = 0.5,
                    r_obj: float = 1.5, *, n: int = 401) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Which states of the palm curve are 3-point grasps on the palm, at many ``K`` at once.

    Parameters
    ----------
    geometry, Ta, mu, r_obj, n : see :func:`palm_grasps`
    K : array_like
        Spring stiffnesses [N m/rad], ``>= 0``, a 1-D sequence.

    Returns
    -------
    theta2 : ndarray (n,)
        The samples of the palm curve [rad].
    ok : ndarray of bool (len(K), n)
        ``ok[i, j]``: the state ``theta2[j]`` is a 3-point grasp on the palm at ``K[i]``.
    """
    g, _, Ta, mu, r = _inputs(geometry, 0.0, Ta, mu, r_obj)
    Ks = real_array("K", K, nonnegative=True)
    if Ks.ndim != 1:
        raise InvalidParameterError("K", "must be a 1-D sequence of stiffnesses here")
    n = int_arg("n", n, 8)
    c = _palm_curve(g, r, n)
    return c.theta2, _conditions(c, g.L1, mu, Ks / Ta)[-1]


def palm_k_interval(geometry: Finger | None = None, Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5, *,
                    n: int = N_CURVE) -> tuple[tuple[float, float], ...]:
    """The stiffnesses ``K`` at which a 3-point grasp on the palm exists [N m/rad].

    At a fixed pose of the palm curve every condition of :func:`palm_grasps`
    is linear in ``k = K / Ta`` (``T = m_a Ta + m_k K dgamma``), so the pose is
    a palm grasp for ``k`` in an interval, intersected with ``K >= 0``.  The
    union of these intervals over the curve's samples is returned, merged.

    Parameters
    ----------
    geometry, Ta, mu, r_obj, n : see :func:`palm_grasps`

    Returns
    -------
    tuple of (float, float)
        Disjoint ``K`` intervals [N m/rad], sorted; ``inf`` as an upper end
        where the window stays open for every larger ``K``; empty when no
        ``K >= 0`` gives one.
    """
    g, _, Ta, mu, r = _inputs(geometry, 0.0, Ta, mu, r_obj)
    n = int_arg("n", n, 8)
    c = _palm_curve(g, r, n)
    lo, hi = _k_bounds(c, g.L1, mu)
    good = lo <= hi
    if not good.any():
        return ()
    order = np.argsort(lo[good])
    ivs: list[list[float]] = []
    for a, b in zip(lo[good][order], hi[good][order]):
        if ivs and a <= ivs[-1][1]:
            ivs[-1][1] = max(ivs[-1][1], b)
        else:
            ivs.append([a, b])
    return tuple((float(a * Ta), float(b * Ta)) for a, b in ivs)


def _limits(g: Finger, Ta: float, mu: float, r: float, n: int = N_CURVE) -> dict:
    """The ``K`` hull of :func:`palm_k_interval` with the poses that attain its ends (trusts its input).

    Returns ``{"feasible", "K_min", "K_max", "gaps", "lower", "upper", "reason"}``; ``lower`` and
    ``upper`` hold ``theta1``, ``theta2`` [rad], ``p2`` [L], ``dgamma`` [rad] and ``R = T2 / T1``
    [1] at the pose whose interval ends the hull.
    """
    c = _palm_curve(g, r, n)
    lo, hi = _k_bounds(c, g.L1, mu)
    good = lo <= hi
    if not good.any():
        if not c.geo_ok.any():
            fn, lam, F_palm, _, _ = (a[0] for a in _conditions(c, g.L1, mu, np.array([1.0])))
            return {"feasible": False, "reason": _why_empty(c, fn, lam, F_palm, mu)}
        return {"feasible": False, "reason": "no K >= 0 gives a 3-point grasp on the palm: at every pose of the "
                f"palm curve equilibrium needs fn <= 0, more friction than mu = {mu:g} or a palm that pulls"}
    i_lo = int(np.flatnonzero(good)[np.argmin(lo[good])])
    i_hi = int(np.flatnonzero(good)[np.argmax(hi[good])])

    def pose(i: int, k: float) -> dict:
        m11, m12, m21, m22, dg, _ = _transmission_torques(np.array([c.theta1[i]]), np.array([c.theta2[i]]), g)
        T1, T2 = c.T1a[i] + c.T1k[i] * k, c.T2a[i] + c.T2k[i] * k
        return {"theta1": float(c.theta1[i]), "theta2": float(c.theta2[i]), "p2": float(c.p2[i]),
                "dgamma": float(dg[0]), "R": float(T2 / T1) if np.isfinite(k) and T1 != 0 else float("nan")}

    ivs = palm_k_interval(g, Ta, mu, r, n=n)
    return {"feasible": True, "K_min": float(lo[i_lo] * Ta), "K_max": float(hi[i_hi] * Ta), "gaps": len(ivs) - 1,
            "lower": pose(i_lo, float(lo[i_lo])), "upper": pose(i_hi, float(hi[i_hi])), "reason": ""}


def _k_bounds(c: _Curve, L1: float, mu: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per pose, the interval ``[lo, hi]`` of ``k = K / Ta >= 0`` satisfying P1-P3 (``lo > hi``: none).

    Each condition reads ``u + v k >= 0`` (strict ones are taken closed, a set of measure zero):
    ``T2 >= 0`` (``fn >= 0``, ``p2 > 0``); with ``T2 > 0`` and ``s = L1 sin theta2 > 0`` the band
    ``lam_lo <= lam <= lam_hi`` reads ``p2 T1 - T2 (p2 + L1 cos theta2) - lam_lo T2 s >= 0`` and
    ``lam_hi T2 s - p2 T1 + T2 (p2 + L1 cos theta2) >= 0``, with ``lam_lo = -mu`` and
    ``lam_hi = min(mu, -cot phi)``, which also covers ``F_palm >= 0`` (P3).
    """
    s = L1 * np.sin(c.theta2)
    w = c.p2 + L1 * np.cos(c.theta2)
    lam_hi = np.minimum(mu, -np.cos(c.phi) / np.sin(c.phi))
    rows = [
        (c.T2a, c.T2k),                                                        # T2 >= 0
        (c.p2 * c.T1a - w * c.T2a + mu * s * c.T2a, c.p2 * c.T1k - w * c.T2k + mu * s * c.T2k),  # lam >= -mu
        (lam_hi * s * c.T2a - c.p2 * c.T1a + w * c.T2a, lam_hi * s * c.T2k - c.p2 * c.T1k + w * c.T2k),  # lam <= hi
    ]
    lo = np.zeros_like(c.theta2)
    hi = np.full_like(c.theta2, np.inf)
    with np.errstate(invalid="ignore", divide="ignore"):
        for u, v in rows:
            root = -u / v
            lo = np.where(v > 0, np.maximum(lo, root), lo)
            hi = np.where(v < 0, np.minimum(hi, root), hi)
            hi = np.where((v == 0) & (u < 0), -np.inf, hi)
    bad = ~c.geo_ok | ~np.isfinite(lam_hi) | (lam_hi < -mu)
    return np.where(bad, np.inf, lo), np.where(bad, -np.inf, hi)

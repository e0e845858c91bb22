"""The palm-aware motion of the 3-point plane: the object free on the symmetry
line with the palm present, Coulomb friction at the distal contact, and the
area of the states from which the quasi-static closing ends in a 3-point
grasp on the palm (``metric="palm"``; the analytic counterpart of the
simulated area ``S_sim`` of :mod:`springgrasp.sim.area`, with its set-up and
its label rules; no simulation).

Set-up
------
A state ``(theta2, p2)`` of the plane places the gripper as the simulation
does (:func:`springgrasp.sim.run.initial_state`): the object's centre at ``(0,
Y)`` on the symmetry line, the distal phalanx tangent to it (Eq. 20: its x
row gives ``theta1``, its y row ``Y``).  A state with ``Y < r_obj`` (the
object would penetrate the palm), an object that overlaps the proximal
phalanx, a linkage that does not close or ``theta2`` outside the joint stops
(:func:`springgrasp.sim.model.theta2_limits`) cannot be set up and counts for
nothing.

Statics (the book's chapter on the palm; Eqs. 2, 5, 10)
-------------------------------------------------------
Right finger, base ``O1 = (L0, 0)``, palm ``y = 0``; ``phi = theta1 +
theta2``, distal direction ``t = (cos phi, sin phi)``, inner normal ``n =
(-sin phi, cos phi)``.  The finger pushes the object with ``f = fn n + ft t``
at ``P = O2 + p2 t``, ``ft = lam fn``.  With the distal contact only (``F1 =
0``) the joint torques of the transmission balance it when

    T2 = fn p2,     T1 = fn (p2 + L1 cos theta2 + lam L1 sin theta2)

(the paper's Eq. 17 is ``lam = +mu``, ``G = cos theta2 + mu sin theta2``).  So
``fn = T2 / p2`` and the friction the finger needs is ``lam_s`` with ``Q(lam)
= p2 (T1 - T2) - L1 (cos theta2 + lam sin theta2) T2 = T2 L1 sin theta2
(lam_s - lam)``.  The object's y balance (both fingers) is ``2 fn (cos phi +
lam sin phi) + F_palm = 0`` with ``F_palm >= 0``: the palm can only push.
Multiplied by ``sin phi``, ``Q(-cot phi)`` is the virtual work

    W = p2 sin(phi) T1 - (L1 sin theta1 + p2 sin phi) T2

(``W > 0``: the contact lifts the object off the palm; ``W <= 0``: ``F_palm >=
0``).  Everything is linear in ``k = K / Ta`` (``T = m Ta + m' K dgamma``).

The motion
----------
* **In the air** (``Y > r_obj``, ``F_palm = 0``) the massless object needs
  ``lam = -cot phi``: the contact force is horizontal.  If ``cos phi - mu sin
  phi > 0`` (``cot phi > mu``) no force inside the cone holds it: the object
  is squeezed away (:data:`EJECTED`).  Otherwise the contact sticks and the
  finger rolls on the object (a distal phalanx rolling on a circle keeps
  ``p2 - r_obj phi`` constant) while the object translates along the
  symmetry line: one degree of freedom, whose virtual work per ``d theta1``
  is ``W`` (times a positive factor), and ``dY = L1 sin(theta2) / sin(phi)
  d theta1``.  ``W > 0`` lifts the object further, into the 2-point pinch
  (:data:`LIFTED`); ``W < 0`` lowers it onto the palm, where it lands at the
  point of the palm curve with the same ``p2 - r_obj phi``.  ``T2 <= 0``: the
  spring opens the distal phalanx away from the object (:data:`RELEASED`).
  ``W`` and ``T2`` are tested at the start and at the landing point (a sign
  change in between, a pinch on the way down, is not looked for).  Where
  ``cot phi < -mu`` (``phi > 90 deg + atan mu``) the contact cannot stick and
  the object is pushed towards the palm while it slides; that descent is taken
  along the rolling path too (an approximation; for Table 1, ``r_obj = 1.5``,
  ``mu = 0.5`` no state of the plane that can be set up starts there).
* **On the palm** (``Y = r_obj``) the finger slides on the object held
  still, along the palm curve (the cylinder trajectory (C2) through the
  object at ``(0, r_obj)``): the state is at rest (a 3-point grasp on the
  palm) where ``T2 > 0``, ``|lam_s| <= mu`` and ``W <= 0``; where ``lam_s <
  -mu`` it opens (``theta1`` decreases) with ``lam = -mu``, which keeps the
  object on the palm if ``cot phi <= mu``; where ``lam_s > mu`` it closes with
  ``lam = +mu`` if ``cot phi <= -mu``; anywhere else the object leaves the
  palm (:data:`LIFTED`).  A walk that leaves the palm curve (its tip end or
  its other end) is :data:`SLID_OFF`.

Labels (those of ``S_sim``, :func:`springgrasp.sim.area.sim_label`)
-------------------------------------------------------------------
A rest on the palm is :data:`PALM_GRASP` (a 3-point grasp) if the contact is
on the phalanx (``p2 < 0.99 L2``) and ``theta2`` is more than 1 deg from a
stop, :data:`PALM_TIP` (held by the fingertip) from ``0.99 L2`` on, and
:data:`AT_STOP` on a stop.  The area counts :data:`PALM_GRASP` only, the
``"3-point"`` area of ``S_sim``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .plane import PlaneSetup

__all__ = ["PALM_GRASP", "PALM_TIP", "LIFTED", "EJECTED", "RELEASED", "SLID_OFF", "AT_STOP", "INFEASIBLE",
           "NO_LANDING", "PALM_OUTCOME_NAMES", "PalmCurve", "palm_curve", "start_states", "palm_outcomes",
           "area_grid_palm", "PALM_N"]

#: Outcome codes of the palm-aware motion (module docstring).
PALM_GRASP, PALM_TIP, LIFTED, EJECTED, RELEASED, SLID_OFF, AT_STOP, INFEASIBLE, NO_LANDING = range(9)
#: Name of each outcome code.
PALM_OUTCOME_NAMES = {PALM_GRASP: "3-point", PALM_TIP: "tip", LIFTED: "lifted", EJECTED: "ejected",
                      RELEASED: "release", SLID_OFF: "slid off", AT_STOP: "limit", INFEASIBLE: "infeasible",
                      NO_LANDING: "no landing"}
#: Points of the lattice of the palm curve: over the joint stops to find where it can be set up, then over that span.
PALM_N = 1025
#: Contacts from this fraction of L2 on are at the fingertip (as :data:`springgrasp.sim.area.TIP_FRACTION`).
_TIP_FRACTION = 0.99
#: Within this of a joint stop a rest counts as on the stop [rad] (as :func:`springgrasp.sim.area.sim_label`).
_STOP_TOL = math.radians(1.0)


@dataclass(frozen=True)
class PalmCurve:
    """The palm curve of a plane: the states with the object resting on the palm
    (``Y = r_obj``) at ``PALM_N`` values of ``theta2`` over the span where they can be set up.

    Attributes
    ----------
    theta2, theta1, phi, p2 : ndarray
        Pose and contact [rad], [L] (``p2`` NaN where the object cannot touch the distal line).
    feasible : ndarray of bool
        The state can be set up (module docstring).
    q : ndarray
        ``p2 - r_obj phi`` [L], the invariant of the rolling descent.
    m1, m1k, m2, m2k : ndarray
        ``T1 = Ta (m1 + k m1k)``, ``T2 = Ta (m2 + k m2k)`` with ``k = K / Ta``.
    open_step : ndarray of int
        The lattice step (+1 or -1) in which ``theta1`` decreases (the opening direction).
    stops : (float, float)
        Joint stops of ``theta2`` [rad].
    """

    theta2: NDArray[np.float64]
    theta1: NDArray[np.float64]
    phi: NDArray[np.float64]
    p2: NDArray[np.float64]
    feasible: NDArray[np.bool_]
    q: NDArray[np.float64]
    m1: NDArray[np.float64]
    m1k: NDArray[np.float64]
    m2: NDArray[np.float64]
    m2k: NDArray[np.float64]
    open_step: NDArray[np.intp]
    stops: tuple[float, float]


def _finger_key(g) -> tuple:
    """A key of the finger for the caches of this module."""
    try:
        return (type(g).__name__, repr(sorted(g.to_dict().items())))
    except (AttributeError, TypeError):  # a finger that does not describe itself: not cached
        return None


def _plane_key(plane: PlaneSetup):
    """:func:`_finger_key` of the plane's finger (kept on the plane)."""
    if "_palm_finger_key" not in plane.__dict__:
        plane.__dict__["_palm_finger_key"] = _finger_key(plane.geometry)
    return plane.__dict__["_palm_finger_key"]


#: Most recently used set-ups (finger, r_obj, cells) whose K- and mu-independent data are kept:
#: the robust design evaluates every friction at every radius.
_SHARED_MAX = 32
_SHARED: dict[tuple, dict] = {}


def _shared(key: tuple) -> dict:
    """The cache entry of ``key`` (the least recently used entry beyond :data:`_SHARED_MAX` is dropped;
    a fresh one, not kept, for a finger without a key)."""
    if key[1] is None:
        return {}
    d = _SHARED.pop(key, None)
    if d is None:
        d = {}
        if len(_SHARED) >= _SHARED_MAX:
            _SHARED.pop(next(iter(_SHARED)))
    _SHARED[key] = d
    return d


def _has_linkage(g) -> bool:
    """The finger has the a-b-c linkage (the paper's and the four-bar finger; the rule of
    :func:`springgrasp.sim.finger_models.has_linkage`, tested equal)."""
    from ..geometry import FingerGeometry

    return isinstance(g, FingerGeometry) or isinstance(getattr(g, "linkage", None), FingerGeometry)


def _joint_stops(g) -> tuple[float, float]:
    """The distal joint's stops of the simulated gripper [rad]: the rule of
    :func:`springgrasp.sim.model.theta2_limits` (tested equal): 0, raised to 2 deg inside the
    longest run of ``theta2`` where the linkage closes at ``theta1 = 0``, and 2 deg inside its
    other end, at most 178 deg; ``(0, 178 deg)`` without a linkage."""
    from ..errors import InvalidParameterError
    from ..kinematics import solve_linkage

    top = math.radians(178.0)
    if not _has_linkage(g):
        return 0.0, top
    th = np.linspace(-math.pi, math.pi, 3601)
    idx = np.flatnonzero(solve_linkage(0.0, th, g, strict=False).closes)
    if idx.size == 0:
        raise InvalidParameterError("geometry", "the a-b-c linkage closes at no theta2")
    run = max(np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1), key=len)
    margin = math.radians(2.0)
    return max(float(th[run[0]]) + margin, 0.0), min(float(th[run[-1]]) - margin, top)


def _stops(g) -> tuple[float, float]:
    """The joint stops of ``theta2`` of the simulated finger [rad] (cached per finger)."""
    key = _finger_key(g)
    if key is None:
        return _joint_stops(g)
    if key not in _STOPS:
        _STOPS[key] = _joint_stops(g)
    return _STOPS[key]


_STOPS: dict[tuple, tuple[float, float]] = {}


def _torque_factors(t1: NDArray[np.float64], t2: NDArray[np.float64], g):
    """``(m1, m1k, m2, m2k)`` of ``T1 / Ta = m1 + k m1k``, ``T2 / Ta = m2 + k m2k`` (NaN where
    the transmission is singular)."""
    from ..equilibrium import _transmission_torques

    m11, m12, m21, m22, dg, ok = _transmission_torques(t1, t2, g)
    nan = np.nan
    return (np.where(ok, m11, nan), np.where(ok, m12 * dg, nan), np.where(ok, m21, nan), np.where(ok, m22 * dg, nan))


def _closes(t1: NDArray[np.float64], t2: NDArray[np.float64], g) -> NDArray[np.bool_]:
    from ..kinematics import solve_linkage

    if not _has_linkage(g):
        return np.ones(t1.shape, bool)
    return np.asarray(solve_linkage(t1, t2, g, strict=False).closes, bool)


def _clear_of_proximal(t2: NDArray[np.float64], p2: NDArray[np.float64], g, r: float) -> NDArray[np.bool_]:
    """The object does not overlap the proximal phalanx (the test of :func:`springgrasp.sim.run.initial_state`)."""
    cx = g.L1 + p2 * np.cos(t2) - r * np.sin(t2)
    cy = p2 * np.sin(t2) + r * np.cos(t2)
    s = np.clip(cx / g.L1, 0.0, 1.0)
    dist = np.hypot(cx - s * g.L1, cy)
    return ~((dist < r - 1e-6) & (cy > -r))


def start_states(g, r: float, theta2: NDArray[np.float64], p2: NDArray[np.float64]):
    """The free object's set-up at states ``(theta2, p2)`` (trusted float arrays): Eq. (20)
    on the symmetry line, vectorised as :func:`springgrasp.sim.run.initial_state` (the root
    with the larger ``Y``; the same feasibility rules).

    Parameters
    ----------
    g : Finger
        The finger.
    r : float
        Object radius [L].
    theta2, p2 : ndarray
        States [rad], [L] (broadcast together).

    Returns
    -------
    theta1, Y : ndarray
        [rad], [L] (NaN where Eq. 20 has no root).
    feasible : ndarray of bool
    """
    t, p = np.broadcast_arrays(np.asarray(theta2, float), np.asarray(p2, float))
    A = g.L1 + p * np.cos(t) - r * np.sin(t)
    B = -p * np.sin(t) - r * np.cos(t)
    rho = np.hypot(A, B)
    root = rho >= g.L0
    with np.errstate(invalid="ignore", divide="ignore"):
        base = np.arctan2(B, A)
        dlt = np.arccos(np.clip(-g.L0 / rho, -1.0, 1.0))
    two_pi = 2.0 * np.pi

    def rem(x):  # math.remainder(x, 2 pi)
        return x - two_pi * np.round(x / two_pi)

    def height(t1):
        phi = t1 + t
        return g.L1 * np.sin(t1) + p * np.sin(phi) + r * np.cos(phi)

    ta, tb = rem(base + dlt), rem(base - dlt)
    ya, yb = height(ta), height(tb)
    first = ~(yb > ya)  # of equal heights the first root, as initial_state
    t1 = np.where(root, np.where(first, ta, tb), np.nan)
    Y = np.where(root, np.where(first, ya, yb), np.nan)
    lo, hi = _stops(g)
    t1s = np.where(root, t1, 0.0)
    feas = (root & _closes(t1s, t, g) & (Y >= r - 1e-9) & _clear_of_proximal(t, p, g, r) & (t >= lo) & (t <= hi))
    return t1, Y, feas


def palm_curve(plane: PlaneSetup) -> PalmCurve:
    """The palm curve of a 3-point plane (cached on the plane; nothing here depends on ``K``).

    Parameters
    ----------
    plane : PlaneSetup
        The plane (its geometry and ``r_obj``).

    Returns
    -------
    PalmCurve
    """
    cache = _shared(("curve", _plane_key(plane), plane.r_obj))
    if "curve" not in cache:
        cache["curve"] = _palm_curve(plane.geometry, plane.r_obj)
    return cache["curve"]


def _palm_curve(g, r: float) -> PalmCurve:
    """The palm curve on :data:`PALM_N` points of the ``theta2`` span where it can be set up (found
    on as many points over the joint stops), with one point beyond each end of the span."""
    lo, hi = _stops(g)
    scan = _palm_points(g, r, np.linspace(lo, hi, PALM_N), (lo, hi))
    f = np.flatnonzero(scan.feasible)
    if f.size < 2:
        return scan
    a, b = scan.theta2[max(f[0] - 1, 0)], scan.theta2[min(f[-1] + 1, PALM_N - 1)]
    return _palm_points(g, r, np.linspace(a, b, PALM_N), (lo, hi))


def _palm_points(g, r: float, t2: NDArray[np.float64], stops: tuple[float, float]) -> PalmCurve:
    # the object at (0, r) tangent to the distal line: theta1 of equilibrium.theta1_palm_contact
    arg = (r - g.L1 * np.sin(t2)) / np.hypot(g.L0, r)
    reach = np.abs(arg) <= 1.0
    phi = np.arctan2(g.L0, r) + np.arccos(np.clip(arg, -1.0, 1.0))
    t1 = phi - t2
    O2x, O2y = g.L0 + g.L1 * np.cos(t1), g.L1 * np.sin(t1)
    p2 = np.where(reach, -O2x * np.cos(phi) + (r - O2y) * np.sin(phi), np.nan)
    on = reach & (p2 > 0) & (p2 < g.L2) & (t2 >= stops[0]) & (t2 <= stops[1])
    feas = on & _closes(t1, t2, g) & _clear_of_proximal(t2, np.where(on, p2, 0.0), g, r)
    m1, m1k, m2, m2k = _torque_factors(t1, t2, g)
    feas &= np.isfinite(m1) & np.isfinite(m1k) & np.isfinite(m2) & np.isfinite(m2k)
    dt1 = np.gradient(t1, t2)
    open_step = np.where(dt1 < 0, 1, -1).astype(np.intp)
    return PalmCurve(t2, t1, phi, p2, feas, p2 - r * phi, m1, m1k, m2, m2k, open_step, stops)


def _palm_walk(cur: PalmCurve, ks: NDArray[np.float64], mu: float, L1: float, L2: float,
               tip_fraction: float = _TIP_FRACTION):
    """The walk along the palm curve (rows ``ks`` x lattice points) of a state that arrives
    on the palm at each lattice point: the lattice point where it ends (``n``: off the
    curve) and its outcome code (the rest it slides to, or why it does not rest)."""
    k = ks[:, None]
    t2, phi, p2, n = cur.theta2, cur.phi, cur.p2, cur.theta2.size
    T1 = cur.m1 + k * cur.m1k
    T2 = cur.m2 + k * cur.m2k
    s2, c2 = np.sin(t2), np.cos(t2)
    with np.errstate(invalid="ignore"):
        Qp = p2 * (T1 - T2) - L1 * (c2 + mu * s2) * T2  # Q(+mu): > 0 needs more than +mu
        Qm = p2 * (T1 - T2) - L1 * (c2 - mu * s2) * T2  # Q(-mu): < 0 needs less than -mu
        W = p2 * np.sin(phi) * T1 - (L1 * np.sin(cur.theta1) + p2 * np.sin(phi)) * T2  # > 0 lifts
        ok = cur.feasible & (T2 > 0)
        rest = ok & (Qp <= 0) & (Qm >= 0) & (W <= 0)
        cphi, sphi = np.cos(phi), np.sin(phi)
        opens = ok & (Qm < 0) & (cphi - mu * sphi <= 0)  # lam = -mu keeps F_palm >= 0: cot phi <= mu
        closes = ok & (Qp > 0) & (cphi + mu * sphi <= 0)  # lam = +mu keeps F_palm >= 0: cot phi <= -mu
    idx = np.arange(n)
    step = np.where(opens, cur.open_step, np.where(closes, -cur.open_step, 0))
    nxt = idx + step
    off = (nxt < 0) | (nxt >= n)
    nxt = np.where(off, n, nxt)  # off the lattice: the sentinel n
    # two neighbours that move towards each other bracket a rest where the friction the finger
    # needs crosses the end of the cone (at mu = 0: the frictionless equilibrium); it is taken
    # at the first of the pair
    back = np.take_along_axis(np.concatenate([step, np.zeros((ks.size, 1), int)], axis=1), nxt, axis=1)
    meet = (step != 0) & ~off & (back == -step)
    first = meet & (step > 0)
    first |= meet & (step < 0) & ~np.take_along_axis(np.concatenate([meet, np.zeros((ks.size, 1), bool)], axis=1),
                                                     nxt, axis=1)
    rest = rest | (first & (W <= 0))
    nxt = np.where(rest | first, idx, nxt)
    nxt = np.concatenate([nxt, np.full((ks.size, 1), n)], axis=1)
    for _ in range(int(np.ceil(np.log2(n + 1))) + 1):  # pointer doubling to the end of each walk
        nxt = np.take_along_axis(nxt, nxt, axis=1)
    end = nxt[:, :n]
    lo, hi = cur.stops
    on_stop = (t2 - lo < _STOP_TOL) | (hi - t2 < _STOP_TOL)
    label = np.where(on_stop, AT_STOP, np.where(p2 >= tip_fraction * L2, PALM_TIP, PALM_GRASP))
    code = np.where(rest, label, np.where(~cur.feasible, SLID_OFF, np.where(~(T2 > 0), RELEASED, LIFTED)))
    code = np.concatenate([code, np.full((ks.size, 1), SLID_OFF)], axis=1).astype(np.int8)
    return end, np.take_along_axis(code, end, axis=1)


def _palm_ends(cur: PalmCurve, ks: NDArray[np.float64], mu: float, L1: float, L2: float,
               tip_fraction: float = _TIP_FRACTION) -> NDArray[np.int8]:
    """The outcome codes of :func:`_palm_walk`."""
    return _palm_walk(cur, ks, mu, L1, L2, tip_fraction)[1]


@dataclass(frozen=True)
class _Starts:
    """K-independent data of initial states (flat arrays): set-up, the start's torque
    factors and geometry, and the landing point on the palm curve (-1: none)."""

    feasible: NDArray[np.bool_]
    eject: NDArray[np.bool_]
    a2: NDArray[np.float64]
    b2: NDArray[np.float64]
    w0: NDArray[np.float64]
    w1: NDArray[np.float64]
    land: NDArray[np.intp]


def _starts(plane: PlaneSetup, t: NDArray[np.float64], p: NDArray[np.float64], mu: float) -> _Starts:
    """:class:`_Starts` of the states ``(t, p)`` with the friction ``mu``."""
    d = _free_starts(plane, t, p)
    eject = np.cos(d["phi"]) - mu * np.sin(d["phi"]) > 0
    return _Starts(d["feasible"], eject, d["a2"], d["b2"], d["w0"], d["w1"], d["land"])


def _free_starts(plane: PlaneSetup, t: NDArray[np.float64], p: NDArray[np.float64]) -> dict:
    """The fields of :class:`_Starts` that do not depend on the friction, and ``phi`` [rad]."""
    g, r = plane.geometry, plane.r_obj
    cur = palm_curve(plane)
    t1, Y, feas = start_states(g, r, t, p)
    t1s = np.where(feas, t1, 0.0)
    m1, m1k, m2, m2k = _torque_factors(t1s, t, g)
    feas = feas & np.isfinite(m1) & np.isfinite(m1k) & np.isfinite(m2) & np.isfinite(m2k)
    phi = t1s + t
    sphi = np.sin(phi)
    Py = g.L1 * np.sin(t1s) + p * sphi  # height of the contact above the palm
    w0 = p * sphi * m1 - Py * m2  # W = w0 + k w1 (module docstring)
    w1 = p * sphi * m1k - Py * m2k
    # landing: the feasible palm point with the same p2 - r phi (the rolling invariant)
    land = np.full(t.shape, -1, dtype=np.intp)
    f = np.flatnonzero(cur.feasible)
    if f.size >= 2:
        qf = cur.q[f]
        c0 = p - r * phi
        inc = qf[-1] > qf[0]
        qs = qf if inc else qf[::-1]
        if np.all(np.diff(qs) >= 0):
            j = np.searchsorted(qs, c0)
            tol = 1e-9 * plane.L2
            inside = (c0 >= qs[0] - tol) & (c0 <= qs[-1] + tol) & feas
            jj = np.clip(j, 1, qs.size - 1)
            near = np.where(np.abs(qs[jj] - c0) <= np.abs(c0 - qs[jj - 1]), jj, jj - 1)  # the nearer of the pair
            land = np.where(inside, f[near if inc else qs.size - 1 - near], -1)
    return {"feasible": feas, "phi": phi, "a2": m2, "b2": m2k, "w0": w0, "w1": w1, "land": land}


def _outcomes(st: _Starts, ends: NDArray[np.int8], ks: NDArray[np.float64], rows: NDArray[np.intp] | None):
    """Codes of the states of ``st`` at every ``k`` of ``ks`` (``rows`` None: shape (nk, n))
    or each at its own row of ``ks`` (shape (n,))."""
    if rows is None:
        k = ks[:, None]
        shape = (ks.size, st.feasible.size)
        land = np.broadcast_to(st.land, shape)
        rowi = np.broadcast_to(np.arange(ks.size)[:, None], shape)
    else:
        k = ks[rows]
        shape = st.feasible.shape
        land, rowi = st.land, rows
    T2 = st.a2 + k * st.b2
    W = st.w0 + k * st.w1
    out = np.full(shape, INFEASIBLE, dtype=np.int8)
    feas = np.broadcast_to(st.feasible, shape)
    ej = np.broadcast_to(st.eject, shape)
    with np.errstate(invalid="ignore"):
        rel = feas & ~(T2 > 0)
        up = feas & ~rel & ej
        lift = feas & ~rel & ~ej & ~(W < 0)
    down = feas & ~rel & ~ej & (W < 0)
    out[rel] = RELEASED
    out[up] = EJECTED
    out[lift] = LIFTED
    nol = down & (land < 0)
    out[nol] = NO_LANDING
    go = down & (land >= 0)
    out[go] = ends[rowi[go], land[go]]
    return out


def palm_outcomes(plane: PlaneSetup, theta2: NDArray[np.float64], p2: NDArray[np.float64],
                  k: float | NDArray[np.float64], tip_fraction: float = _TIP_FRACTION) -> NDArray[np.int8]:
    """Outcome codes (:data:`PALM_OUTCOME_NAMES`) of the palm-aware motion from states
    ``(theta2, p2)`` (trusted float arrays of one shape) at ``k = K / Ta`` (module docstring).

    Parameters
    ----------
    plane : PlaneSetup
        A 3-point plane; ``|mu|`` is the friction coefficient.
    theta2, p2 : ndarray
        Initial states [rad], [L].
    k : float or ndarray (nk,)
        ``K / Ta`` [1/rad].
    tip_fraction : float
        A rest from ``p2 = tip_fraction L2`` on is held by the fingertip (default 0.99, that of ``S_sim``).

    Returns
    -------
    ndarray of int8
        The states' shape, or ``(nk, *shape)`` for an array ``k``.
    """
    t = np.asarray(theta2, float)
    p = np.asarray(p2, float)
    scalar = np.ndim(k) == 0
    ks = np.atleast_1d(np.asarray(k, dtype=float))
    mu = abs(plane.mu)
    st = _starts(plane, t.ravel(), p.ravel(), mu)
    ends = _palm_ends(palm_curve(plane), ks, mu, plane.L1, plane.L2, tip_fraction)
    out = _outcomes(st, ends, ks, None).reshape((ks.size,) + t.shape)
    return out[0] if scalar else out


_FIELDS = ("feasible", "phi", "a2", "b2", "w0", "w1", "land")


def _cell_starts(plane: PlaneSetup, n_theta: int, n_p: int, flat: NDArray[np.int64]) -> _Starts:
    """:func:`_starts` of the centres of the cells ``flat = i n_p + j`` of the ``n_theta x n_p``
    grid of the plane's rectangle, computed once per cell and finger, object and grid (nothing
    here depends on ``K`` or, but for the ejection test, on ``mu``: the design evaluates the
    same cells at many ``K``, the robust design at many ``mu``)."""
    cache = _shared(("cells", _plane_key(plane), plane.r_obj, plane.theta_lo, plane.theta_top, plane.L2,
                     n_theta, n_p))
    u, inv = np.unique(flat, return_inverse=True)
    keys = cache.get("keys", np.empty(0, np.int64))
    pos = np.searchsorted(keys, u)
    have = (pos < keys.size) & (keys[np.minimum(pos, max(keys.size - 1, 0))] == u) if keys.size else np.zeros(u.size, bool)
    new = u[~have]
    if new.size or "keys" not in cache:
        ht = (plane.theta_top - plane.theta_lo) / n_theta
        st = _free_starts(plane, plane.theta_lo + (new // n_p + 0.5) * ht, (new % n_p + 0.5) * (plane.L2 / n_p))
        allk = np.concatenate([keys, new])
        order = np.argsort(allk, kind="stable")
        cache["keys"] = keys = allk[order]
        for f in _FIELDS:
            cache[f] = np.concatenate([cache.get(f, st[f][:0]), st[f]])[order]
        pos = np.searchsorted(keys, u)
    d = {f: cache[f][pos[inv]] for f in _FIELDS}
    eject = np.cos(d["phi"]) - abs(plane.mu) * np.sin(d["phi"]) > 0
    return _Starts(d["feasible"], eject, d["a2"], d["b2"], d["w0"], d["w1"], d["land"])


class _PalmHeld:
    """The ``held`` test of :func:`springgrasp.stability.motion._refined_area` for the palm-aware
    motion: whether the centre of cell ``(i, j)`` lies in D and ends in :data:`PALM_GRASP`."""

    def __init__(self, plane: PlaneSetup, tip_fraction: float = _TIP_FRACTION):
        self.plane = plane
        self.mu = abs(plane.mu)
        self.tip_fraction = tip_fraction
        self._ends: tuple[bytes, NDArray[np.int8]] | None = None

    def ends(self, ks: NDArray[np.float64]) -> NDArray[np.int8]:
        key = ks.tobytes()
        if self._ends is None or self._ends[0] != key:
            self._ends = (key, _palm_ends(palm_curve(self.plane), ks, self.mu, self.plane.L1, self.plane.L2,
                                          self.tip_fraction))
        return self._ends[1]

    def __call__(self, ks, n_theta, n_p, row, i, j):
        pl = self.plane
        t = pl.theta_lo + (i + 0.5) * ((pl.theta_top - pl.theta_lo) / n_theta)
        p = (j + 0.5) * (pl.L2 / n_p)
        dom = p * p + 2.0 * pl.L1 * p * np.cos(t) >= 0.0  # the paper's domain, as S_sim's cells
        st = _cell_starts(pl, n_theta, n_p, i.astype(np.int64) * n_p + j)
        return (_outcomes(st, self.ends(ks), ks, row) == PALM_GRASP) & dom


def area_grid_palm(plane: PlaneSetup, k: NDArray[np.float64], n_theta: int = 80, n_p: int = 40,
                   levels: int = 2, tip_fraction: float = _TIP_FRACTION) -> NDArray[np.float64]:
    """Area of the states of the 3-point plane from which the palm-aware motion ends in a
    3-point grasp on the palm [rad] (trusted input; vectorised over ``k``).

    The cells are those of :func:`springgrasp.stability.motion.area_grid_coulomb`: an
    ``n_theta x n_p`` grid over the plane's rectangle, a centre outside the paper's domain
    (``C < 0``) counting for nothing, the cells at the region's boundary split ``levels``
    times.

    Parameters
    ----------
    plane : PlaneSetup
        A 3-point plane; ``|mu|`` is the friction coefficient.
    k : ndarray
        ``K / Ta`` [1/rad].
    n_theta, n_p : int
        Cells of the base grid.
    levels : int
        Splits of the cells at the region's boundary.
    tip_fraction : float
        A rest from ``p2 = tip_fraction L2`` on is held by the fingertip, not counted (default
        0.99, that of ``S_sim``).
    """
    from .._validation import choice_arg
    from .motion import _refined_area

    choice_arg("grasp_type", plane.grasp_type, ("3-point",))
    k = np.asarray(k, dtype=float)
    flat = k.ravel()
    out = np.empty(flat.size)
    held = _PalmHeld(plane, tip_fraction)
    chunk = max(1, 200_000 // (n_theta * n_p))
    for a in range(0, flat.size, chunk):
        out[a:a + chunk] = _refined_area(plane, flat[a:a + chunk], n_theta, n_p, 0, levels, held=held)[0]
    return out.reshape(k.shape)

"""The ability to hold: the quasi-static pull-out of a grasp along the symmetry line.

The symmetric two-finger gripper holds a cylinder of radius ``r_obj`` centred on the symmetry
line at the height ``Y`` above the palm; a force pulls it along that line, away from the palm or
towards it, slowly enough that every state is an equilibrium, while the motor torque ``Ta``
stays constant.  The curve of the pull force against ``Y`` is the *pull-out curve*; its maximum
before the grasp lets go is the *hold force* (the ability to hold of Kragten and Herder, 2010).

The model (one finger; the other is its mirror image, so the object does not turn and the
pull force is twice one finger's share).  Finger frame: O1 at the origin, x along the palm
away from the symmetry line, the object's centre at ``C = (-L0, Y)``.  A phalanx line of
direction ``u`` touches the object where ``(C - O) . n = r_obj`` with ``n = u`` turned by
+90 deg (the normal into the object).  On the distal phalanx (``phi = theta1 + theta2``) the
normal force ``F2`` and the tangential force ``f2 = lambda2 F2`` along ``u`` (towards the tip)
act on the object, on the proximal phalanx ``F1`` and ``f1 = lambda1 F1``.  The phalanges
carry the joint torques of the transmission (Eq. 6, Eqs. T1-T3 of the fingers chapter),
``T1 = m11 Ta + m12 K Delta``, ``T2 = m21 Ta + m22 K Delta``, and virtual work gives the
finger's equilibrium (Eq. 2 with the friction of each contact free)::

    T2 = p2 F2,    T1 = p1 F1 + F2 (p2 + L1 cos theta2) + f2 L1 sin theta2         (H1)

(the proximal friction has no moment about either joint).  The pull force on the object in
the direction of the pull, ``s = +1`` away from the palm and ``-1`` towards it, balances the
contacts of both fingers::

    F = -2 s [F1 (cos theta1 + lambda1 sin theta1) + F2 (cos phi + lambda2 sin phi)]  (H2)

Coulomb's law: a contact that rolls (no slip) has ``|lambda| <= mu``; one that slips has
``lambda = -mu sign(slip)``.  With the object not turning, the slip of the distal contact is
the rate of ``p2 - r_obj phi`` (of the proximal one, ``p1 - r_obj theta1``): ``p2 - r_obj phi``
is constant while the distal phalanx rolls.

The grasp at each point of the curve:

* ``"5-point"`` and ``"3-point"``: the object rests on the palm (``Y = r_obj``).  Pulled away
  it does not move until the palm force vanishes: the curve rises at ``Y = r_obj`` from 0 to
  the lift-off force.  Pushed towards the palm it never lets go (the palm carries any push).
* ``"4-point"``: both phalanges touch, the finger's pose is fixed by ``Y`` (two tangencies),
  both contacts slip with the signs the kinematics give, (H1) gives ``F2``, then ``F1``.  At
  the start the static friction is mobilised at fixed ``Y`` (a vertical step of the curve).
  Where ``F1`` falls to 0 the proximal contact opens (4 -> 2-point).
* ``"2-point"``: the distal phalanges alone, the object off the palm.  The finger has one
  degree of freedom left at a given ``Y``; it rolls while (H1) needs ``|lambda2| <= mu``, and
  slides on the edge of the friction cone beyond.  Where the distal joint reaches its stop
  (straight, as in the simulation) the finger turns as one body, the contact slips as the
  kinematics say and only the first row of (H1) holds, until the stop would have to pull.  Where the proximal phalanx reaches the
  object the grasp becomes a 4-point one; where it reaches the palm (pushed towards it), a
  3-point one and the curve ends.

The grasp lets go (``end``) when the contact reaches the fingertip (``"tip"``), the distal
contact force vanishes (``"open"``), the equilibrium branch of the finger folds so that it
snaps (``"snap"``), or the distal phalanx can no longer reach the object (``"reach"``).

The starting state of each grasp type is its equilibrium with the pull force zero that needs
the least friction: the frictionless one (``lambda = 0``) where one exists, the one of least
``|lambda|`` inside the cone otherwise (the smallest ``theta2`` of several), with the contacts
off the fingertip (``p2 < 0.99 L2``).  No start is
a result that says why (:attr:`PullOutCurve.reason`).  The equilibria are followed as they
are, whether or not a small disturbance would make the finger leave them.

Units: lengths [L], angles [rad], ``Ta`` [N m], ``K`` [N m / rad], forces [N m / L].
What is new here and not in the paper: all of it (the paper has neither a pull nor a palm
force); the statics (H1) are the paper's Eq. (2) with the friction free inside its cone.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Mapping

import numpy as np
from numpy.typing import NDArray

from ._validation import choice_arg, real_array, real_scalar
from .equilibrium import MAX_MAGNITUDE, _mu, _transmission_torques
from .errors import InvalidParameterError
from .geometry import Finger, load_geometry

__all__ = ["PULL_DIRECTIONS", "HOLD_GRASP_TYPES", "THETA2_RANGE", "PullOutCurve", "pull_out_curve", "hold_force"]

#: Directions of the pull: away from the palm, or towards it (a push).
PULL_DIRECTIONS = ("away", "towards")
#: Grasp types a pull-out starts from.
HOLD_GRASP_TYPES = ("5-point", "4-point", "3-point", "2-point")
#: The ends of a pull-out curve: the ways the grasp lets go, the palm, or the search range.
ENDS = ("tip", "open", "snap", "reach", "joint", "palm", "range", "no equilibrium")
#: Ends after which the object is free (the grasp has let go).  At ``"joint"`` the distal joint
#: reaches its limit, where the model stops following the grasp: its hold force is then a lower bound.
RELEASES = ("tip", "open", "snap", "reach")

#: A start's contact lies before this fraction of L2 (from it on the contact is at the fingertip, the
#: rule of the simulated area, :data:`springgrasp.sim.area.TIP_FRACTION`); the pull goes on to L2.
TIP_FRACTION = 0.99
_STEPS_PER_RADIUS = 400  # pull step: r_obj / 400
_NEWTON_H = 1e-7


@dataclass(frozen=True)
class PullOutCurve:
    """A quasi-static pull-out curve (:func:`pull_out_curve`).

    Attributes
    ----------
    grasp_type : str
        Grasp type the pull starts from.
    direction : {"away", "towards"}
        Direction of the pull along the symmetry line.
    K, Ta, mu, r_obj : float
        Spring stiffness [N m/rad], motor torque [N m], friction coefficient [1], object radius [L].
    y_obj : ndarray
        Height of the object's centre above the palm at each point [L].
    force : ndarray
        Pull force in the direction of the pull that the grasp resists at each point (Eq. H2),
        both fingers [N m / L]; positive: the grasp holds against it.
    grasp : tuple of str
        Grasp type at each point (``"5-point"``, ``"4-point"``, ``"3-point"``, ``"2-point"``).
    theta1, theta2 : ndarray
        Finger pose at each point [rad].
    p1, p2 : ndarray
        Contact locations on the proximal and the distal phalanx [L] (NaN without the contact).
    end : str
        How the curve ends, one of :data:`ENDS`; the grasp lets go for those in :data:`RELEASES`.
    reason : str
        A sentence on the end (why there is no curve, if there is none).
    finger : dict
        The finger (``to_dict`` of it, or its kind).

    Notes
    -----
    :func:`springgrasp.plotting.hold.plot_pull_out` draws it.
    """

    grasp_type: str
    direction: str
    K: float
    Ta: float
    mu: float
    r_obj: float
    y_obj: NDArray[np.float64]
    force: NDArray[np.float64]
    grasp: tuple[str, ...]
    theta1: NDArray[np.float64]
    theta2: NDArray[np.float64]
    p1: NDArray[np.float64]
    p2: NDArray[np.float64]
    end: str
    reason: str
    finger: dict = field(default_factory=dict)

    @property
    def feasible(self) -> bool:
        """Whether the grasp type has a starting equilibrium (the curve has points)."""
        return self.end != "no equilibrium"

    @property
    def released(self) -> bool:
        """Whether the grasp let go at the end of the curve."""
        return self.end in RELEASES

    @property
    def hold_force(self) -> float:
        """The curve's maximum before the grasp lets go [N m / L]; ``inf`` if the pull ends on the
        palm (pushed towards it) and NaN without a starting equilibrium."""
        if not self.feasible or self.force.size == 0:
            return math.nan
        if self.end == "palm":
            return math.inf
        return float(np.max(self.force))

    @property
    def displacement(self) -> NDArray[np.float64]:
        """Displacement of the object from the start in the direction of the pull [L]."""
        s = 1.0 if self.direction == "away" else -1.0
        return s * (self.y_obj - self.y_obj[0]) if self.y_obj.size else self.y_obj

    @property
    def changes(self) -> list[dict[str, Any]]:
        """The changes of grasp type along the curve: ``{"from", "to", "y_obj", "displacement"}``
        ([L]) at the first point of the new grasp."""
        out = []
        d = self.displacement
        for i in range(1, len(self.grasp)):
            if self.grasp[i] != self.grasp[i - 1]:
                out.append({"from": self.grasp[i - 1], "to": self.grasp[i], "y_obj": float(self.y_obj[i]),
                            "displacement": float(d[i])})
        return out

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable dict (arrays as lists, NaN as None; the keys of :meth:`from_dict`)."""
        def lst(a):
            return [None if not math.isfinite(v) else float(v) for v in np.asarray(a, dtype=float)]
        hf = self.hold_force
        return {"grasp_type": self.grasp_type, "direction": self.direction, "K": self.K, "Ta": self.Ta, "mu": self.mu,
                "r_obj": self.r_obj, "finger": dict(self.finger), "end": self.end, "reason": self.reason,
                "hold_force": hf if math.isfinite(hf) else None,
                "y_obj": lst(self.y_obj), "force": lst(self.force), "grasp": list(self.grasp),
                "theta1": lst(self.theta1), "theta2": lst(self.theta2), "p1": lst(self.p1), "p2": lst(self.p2)}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "PullOutCurve":
        """Rebuild from :meth:`to_dict` (``hold_force`` is recomputed)."""
        arr = {k: np.array([math.nan if v is None else v for v in data[k]], dtype=float)
               for k in ("y_obj", "force", "theta1", "theta2", "p1", "p2")}
        return cls(grasp_type=data["grasp_type"], direction=data["direction"], K=float(data["K"]), Ta=float(data["Ta"]),
                   mu=float(data["mu"]), r_obj=float(data["r_obj"]), grasp=tuple(data["grasp"]), end=data["end"],
                   reason=data["reason"], finger=dict(data.get("finger", {})), **arr)

# --------------------------------------------------------------------------- the finger's statics
class _Finger:
    """The statics of one finger against the object (trusted input): the two kinds of contact
    state as vectorised closed forms."""

    def __init__(self, g: Finger, K: float, Ta: float, mu: float, r: float, s: float, theta2_range=None):
        self.g, self.K, self.Ta, self.mu, self.r, self.s = g, K, Ta, mu, r, s
        self.L0, self.L1, self.L2 = g.L0, g.L1, g.L2
        self.table = None if theta2_range is None else _table(g, K, Ta, *theta2_range)
        self.follow_unstable = False

    def torques(self, t1, t2):
        """Joint torques ``T1, T2`` [N m] of the transmission at ``(theta1, theta2)`` and where it is regular."""
        if self.table is not None:
            return self.table(np.asarray(t2, float))
        m11, m12, m21, m22, dg, ok = _transmission_torques(np.asarray(t1, float), np.asarray(t2, float), self.g)
        Tk = self.K * dg  # Eq. 6
        return self.Ta * m11 + m12 * Tk, self.Ta * m21 + m22 * Tk, ok  # Eqs. T1-T3

    def distal(self, t2, Y):
        """The distal phalanx at ``theta2`` tangent to the object at height ``Y``: ``phi, theta1, p2``
        (NaN where it cannot reach the object)."""
        t2, Y = np.broadcast_arrays(np.asarray(t2, float), np.asarray(Y, float))
        hyp = np.hypot(self.L0, Y)
        arg = (self.r - self.L1 * np.sin(t2)) / hyp
        with np.errstate(invalid="ignore"):
            phi = np.arctan2(self.L0, Y) + np.arccos(np.where(np.abs(arg) <= 1.0, arg, np.nan))
        p2 = -self.L0 * np.cos(phi) + Y * np.sin(phi) - self.L1 * np.cos(t2)
        return phi, phi - t2, p2

    def two_point(self, t2, Y):
        """Quantities of the distal contact alone at ``(theta2, Y)`` (Eq. H1 with ``F1 = 0``)."""
        phi, t1, p2 = self.distal(t2, Y)
        T1, T2, ok = self.torques(np.where(np.isfinite(t1), t1, 0.0), t2)
        with np.errstate(divide="ignore", invalid="ignore"):
            F2 = T2 / p2  # Eq. H1
            f2 = (T1 - F2 * (p2 + self.L1 * np.cos(t2))) / (self.L1 * np.sin(t2))  # Eq. H1
            lam = f2 / F2
        force = -2.0 * self.s * (F2 * np.cos(phi) + f2 * np.sin(phi))  # Eq. H2
        good = ok & np.isfinite(phi) & np.isfinite(lam)
        return {"phi": phi, "theta1": t1, "theta2": np.asarray(t2, float) * np.ones_like(phi), "p2": p2, "F2": F2,
                "lam": lam, "force": force, "roll": p2 - self.r * phi, "ok": good}

    def torques1(self, t1: float, t2: float):
        """:meth:`torques` at one pose (floats)."""
        if self.table is not None:
            return self.table.scalar(t2)
        T1, T2, ok = self.torques(np.array(t1), np.array(t2))
        return float(T1), float(T2), bool(ok)

    def two_point1(self, t2: float, Y: float):
        """:meth:`two_point` at one state (floats, the same equations): ``(lam, roll, force, F2, p2,
        theta1, phi, ok)``."""
        nan = math.nan
        hyp = math.hypot(self.L0, Y)
        arg = (self.r - self.L1 * math.sin(t2)) / hyp
        if not abs(arg) <= 1.0:
            return nan, nan, nan, nan, nan, nan, nan, False
        phi = math.atan2(self.L0, Y) + math.acos(arg)
        t1 = phi - t2
        p2 = -self.L0 * math.cos(phi) + Y * math.sin(phi) - self.L1 * math.cos(t2)
        T1, T2, ok = self.torques1(t1, t2)
        if not ok or p2 == 0.0 or T2 == 0.0 or math.sin(t2) == 0.0:
            return nan, p2 - self.r * phi, nan, nan, p2, t1, phi, False
        F2 = T2 / p2  # Eq. H1
        f2 = (T1 - F2 * (p2 + self.L1 * math.cos(t2))) / (self.L1 * math.sin(t2))  # Eq. H1
        force = -2.0 * self.s * (F2 * math.cos(phi) + f2 * math.sin(phi))  # Eq. H2
        return f2 / F2, p2 - self.r * phi, force, F2, p2, t1, phi, math.isfinite(f2)

    def newton1(self, fn, x0: float, *, tol: float = 1e-12, max_step: float = 0.05, max_dev: float = 0.3):
        """A root of the scalar function ``fn`` near ``x0`` (Newton with a forward difference);
        None if there is none within ``max_dev`` of ``x0`` or the iteration diverges."""
        x = x0
        last = math.inf
        for _ in range(16):
            v0, v1 = fn(x), fn(x + _NEWTON_H)
            if not (math.isfinite(v0) and math.isfinite(v1)):
                return None
            d = (v1 - v0) / _NEWTON_H
            if d == 0.0 or abs(v0) > 2.0 * last:
                return None
            last = abs(v0)
            dx = max(-max_step, min(max_step, -v0 / d))
            x += dx
            if abs(x - x0) > max_dev:
                return None
            if abs(dx) < tol:
                return x
        return None

    def four_pose(self, Y):
        """The pose with both phalanges tangent to the object at height ``Y``."""
        Y = np.asarray(Y, float)
        h1 = np.hypot(self.L0, Y)
        with np.errstate(invalid="ignore"):
            t1 = np.arctan2(self.L0, Y) + np.arccos(np.where(h1 >= self.r, self.r / h1, np.nan))
            a = self.L0 + self.L1 * np.cos(t1)
            b = Y - self.L1 * np.sin(t1)
            h2 = np.hypot(a, b)
            phi = np.arctan2(a, b) + np.arccos(np.where(h2 >= self.r, self.r / h2, np.nan))
        t2 = phi - t1
        p1 = -self.L0 * np.cos(t1) + Y * np.sin(t1)
        p2 = -self.L0 * np.cos(phi) + Y * np.sin(phi) - self.L1 * np.cos(t2)
        return t1, t2, phi, p1, p2

    def four_point(self, Y, lam1=None, lam2=None):
        """Quantities of both contacts at height ``Y``; the friction of each contact opposes its
        slip for a pull in the direction ``s`` unless given (``lam1``, ``lam2``)."""
        Y = np.atleast_1d(np.asarray(Y, float))
        t1, t2, phi, p1, p2 = self.four_pose(Y)
        if lam1 is None or lam2 is None:
            h = 1e-6 * max(1.0, self.r)
            a1, a2, ap, ap1, ap2 = self.four_pose(Y + h)
            b1, b2, bp, bp1, bp2 = self.four_pose(Y - h)
            slip1 = self.s * ((ap1 - self.r * a1) - (bp1 - self.r * b1))  # rate of p1 - r theta1
            slip2 = self.s * ((ap2 - self.r * ap) - (bp2 - self.r * bp))  # rate of p2 - r phi
            lam1 = -self.mu * np.sign(slip1)
            lam2 = -self.mu * np.sign(slip2)
        T1, T2, ok = self.torques(np.where(np.isfinite(t1), t1, 0.0), np.where(np.isfinite(t2), t2, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            F2 = T2 / p2  # Eq. H1
            F1 = (T1 - F2 * (p2 + self.L1 * np.cos(t2) + lam2 * self.L1 * np.sin(t2))) / p1  # Eq. H1
        force = -2.0 * self.s * (F1 * (np.cos(t1) + lam1 * np.sin(t1)) + F2 * (np.cos(phi) + lam2 * np.sin(phi)))  # Eq. H2
        good = ok & np.isfinite(t1) & np.isfinite(phi)
        return {"theta1": t1, "theta2": t2, "phi": phi, "p1": p1, "p2": p2, "F1": F1, "F2": F2, "force": force,
                "lam1": lam1 * np.ones_like(Y), "lam2": lam2 * np.ones_like(Y), "ok": good}

    def proximal_gap(self, t1, Y):
        """Signed clearance of the object from the proximal phalanx [L]: negative where they overlap
        (the object's centre projects onto the phalanx and is nearer than ``r_obj`` to its line)."""
        C = np.array([-self.L0, Y], dtype=float)
        e1 = np.array([math.cos(t1), math.sin(t1)])
        n1 = np.array([-math.sin(t1), math.cos(t1)])
        p1 = float(C @ e1)
        if not 0.0 < p1 < self.L1:
            return math.inf
        return float(C @ n1) - self.r

    def newton(self, fn, x0: float, *, tol: float = 1e-12, max_step: float = 0.05, max_dev: float = 0.3):
        """A root of the scalar ``fn`` near ``x0`` (Newton with a forward difference); None if none
        within ``max_dev`` of ``x0``."""
        x = x0
        last = math.inf
        for _ in range(16):
            v = fn(np.array([x, x + _NEWTON_H]))
            if not np.all(np.isfinite(v)):
                return None
            d = (v[1] - v[0]) / _NEWTON_H
            if d == 0.0 or abs(v[0]) > 2.0 * last:  # no derivative, or diverging
                return None
            last = abs(v[0])
            dx = -v[0] / d
            dx = max(-max_step, min(max_step, dx))
            x += dx
            if abs(x - x0) > max_dev:
                return None
            if abs(dx) < tol:
                return x
        return None


_TABLE_POINTS = 8001


@lru_cache(maxsize=16)
def _transmission_table(g: Finger, lo: float, hi: float):
    """The K-independent parts of the joint torques on the knots of :func:`_table`,
    ``(theta2, m11, m12 Delta, m21, m22 Delta, ok)``, or None if the transmission depends on
    ``theta1`` (cached per finger: a finger is an immutable value)."""
    th = np.linspace(lo - 0.02, hi + 0.02, _TABLE_POINTS)
    rows = []
    for t1 in (0.3, 0.9, 1.5):
        m11, m12, m21, m22, dg, ok = _transmission_torques(np.full_like(th, t1), th, g)
        rows.append((m11, m12 * dg, m21, m22 * dg, ok))
    first = rows[0]
    ok = first[4]
    for other in rows[1:]:
        if not np.array_equal(other[4], ok):
            return None
        for a, b in zip(first[:4], other[:4]):
            scale = np.abs(a[ok]).max(initial=1.0)
            if np.abs(a[ok] - b[ok]).max(initial=0.0) > 1e-12 * scale:
                return None
    return (th,) + first


def _table(g: Finger, K: float, Ta: float, lo: float, hi: float):
    """The joint torques tabulated in ``theta2`` alone, if the finger's transmission does not depend
    on ``theta1`` (tested at three ``theta1``: the paper's finger with ``d = 0``, the four-bar and the
    tendon finger): ``theta2 -> (T1, T2, ok)`` by four-point Lagrange interpolation on knots about
    0.02 deg apart (error of order ``h^4``, 1e-14 relative where the transmission is smooth).
    None otherwise (the transmission is then evaluated at every call)."""
    try:
        tab = _transmission_table(g, lo, hi)
    except TypeError:  # a finger that cannot be hashed: no cache
        tab = _transmission_table.__wrapped__(g, lo, hi)
    if tab is None:
        return None
    th, m11, m12d, m21, m22d, ok = tab
    T1 = Ta * m11 + K * m12d  # Eqs. 6, T1-T3
    T2 = Ta * m21 + K * m22d
    idx = np.flatnonzero(ok)
    if idx.size < 4:
        return None
    run = max(np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1), key=len)
    i0, i1 = int(run[0]), int(run[-1])
    x0, h = float(th[0]), float(th[1] - th[0])
    vals = np.stack([T1, T2])

    v1, v2 = T1.tolist(), T2.tolist()

    def scalar(t2: float):
        u = (t2 - x0) / h
        if not (u >= i0 and u <= i1):
            return math.nan, math.nan, False
        j = min(max(int(u), i0 + 1), i1 - 2)
        w = u - j
        c0 = -w * (w - 1) * (w - 2) / 6
        c1 = (w + 1) * (w - 1) * (w - 2) / 2
        c2 = -(w + 1) * w * (w - 2) / 2
        c3 = (w + 1) * w * (w - 1) / 6
        return (v1[j - 1] * c0 + v1[j] * c1 + v1[j + 1] * c2 + v1[j + 2] * c3,
                v2[j - 1] * c0 + v2[j] * c1 + v2[j + 1] * c2 + v2[j + 2] * c3, True)

    def torques(t2):
        t2 = np.asarray(t2, float)
        u = (t2 - x0) / h
        with np.errstate(invalid="ignore"):
            j = np.clip(np.floor(u).astype(np.int64, copy=False) if np.all(np.isfinite(u))
                        else np.floor(np.nan_to_num(u)).astype(np.int64), i0 + 1, i1 - 2)
        inside = np.isfinite(u) & (u >= i0) & (u <= i1)
        w = u - j
        # four-point Lagrange weights on the knots j-1, j, j+1, j+2
        c0 = -w * (w - 1) * (w - 2) / 6
        c1 = (w + 1) * (w - 1) * (w - 2) / 2
        c2 = -(w + 1) * w * (w - 2) / 2
        c3 = (w + 1) * w * (w - 1) / 6
        out = vals[:, j - 1] * c0 + vals[:, j] * c1 + vals[:, j + 1] * c2 + vals[:, j + 2] * c3
        nan = np.where(inside, 1.0, np.nan)
        return out[0] * nan, out[1] * nan, inside

    torques.scalar = scalar
    return torques


# --------------------------------------------------------------------------- starting equilibria
def _start_palm(f: _Finger, lo: float, hi: float):
    """The 3-point start on the palm: ``theta2`` of least friction demand, or a reason."""
    th = np.linspace(lo, hi, 721)
    st = f.two_point(th, f.r)
    lam = st["lam"]
    lift = -2.0 * (st["F2"] * np.cos(st["phi"]) + st["F2"] * lam * np.sin(st["phi"]))  # palm force (away pull 0)
    gaps = np.array([f.proximal_gap(t1, f.r) if np.isfinite(t1) else -1.0 for t1 in st["theta1"]])
    adm = (st["ok"] & (st["F2"] > 0) & (st["p2"] > 0) & (st["p2"] < TIP_FRACTION * f.L2) & (gaps >= 0)
           & (st["theta1"] > 0))
    if not adm.any():
        return None, "the distal phalanx touches the object on the palm nowhere with a positive contact force"
    okl = adm & (np.abs(lam) <= f.mu) & (lift >= 0)
    if not okl.any():
        return None, ("no state on the palm is in equilibrium: the distal contact would need more friction than "
                      f"mu = {f.mu:g} or the palm would have to pull (friction inside the cone, palm force >= 0)")
    # a frictionless equilibrium: a sign change of lambda between admissible neighbours, refined
    for i in np.flatnonzero(okl[:-1] & okl[1:] & (np.sign(lam[:-1]) != np.sign(lam[1:]))):
        x = f.newton(lambda t: f.two_point(t, f.r)["lam"], float(th[i]), max_dev=2 * (th[1] - th[0]))
        if x is not None:
            return x, ""
    i = int(np.flatnonzero(okl)[np.argmin(np.abs(lam[okl]))])
    return float(th[i]), ""


def _start_pinch(f: _Finger, lo: float, hi: float):
    """The 2-point start (object off the palm, zero pull): ``(theta2, Y)`` of least friction
    demand ``|cot phi|``, or a reason."""
    band = math.atan(f.mu)
    best = None
    for dphi in np.concatenate([[0.0], np.linspace(-band, band, 41)]) if f.mu > 0 else [0.0]:
        phi = 0.5 * math.pi + dphi
        lam = -1.0 / math.tan(phi) if dphi else 0.0  # the object's balance with no pull (Eq. H2)
        # tangency with phi fixed: L0 sin phi + Y cos phi + L1 sin theta2 = r; finger (Eq. H1) gives p2, then Y
        th = np.linspace(lo, hi, 361)
        t1 = phi - th
        T1, T2, ok = f.torques(t1, th)
        G = np.cos(th) + lam * np.sin(th)
        with np.errstate(divide="ignore", invalid="ignore"):
            p2 = f.L1 * G * T2 / (T1 - T2)  # Eq. 17 with the friction lambda
            Y = (p2 + f.L0 * np.cos(phi) + f.L1 * np.cos(th)) / math.sin(phi)
            res = f.L0 * math.sin(phi) + Y * math.cos(phi) + f.L1 * np.sin(th) - f.r
        good = ok & np.isfinite(res) & (p2 > 0) & (p2 < TIP_FRACTION * f.L2) & (Y > f.r) & (T2 > 0) & (t1 > 0)
        for i in np.flatnonzero(good[:-1] & good[1:] & (np.sign(res[:-1]) != np.sign(res[1:]))):
            w = res[i] / (res[i] - res[i + 1])
            t2 = float(th[i] + w * (th[i + 1] - th[i]))
            y = float(Y[i] + w * (Y[i + 1] - Y[i]))
            # refine on the finger's own equations: lambda(theta2, Y) = lam with the tangency exact
            for _ in range(30):
                st = f.two_point(np.array([t2, t2 + _NEWTON_H, t2]), np.array([y, y, y + _NEWTON_H]))
                r1 = st["lam"] - lam
                r2 = st["phi"] - phi
                J = np.array([[(r1[1] - r1[0]) / _NEWTON_H, (r1[2] - r1[0]) / _NEWTON_H],
                              [(r2[1] - r2[0]) / _NEWTON_H, (r2[2] - r2[0]) / _NEWTON_H]])
                if not np.all(np.isfinite(J)) or abs(np.linalg.det(J)) < 1e-300:
                    break
                d = np.linalg.solve(J, -np.array([r1[0], r2[0]]))
                t2, y = t2 + float(d[0]), y + float(d[1])
                if np.max(np.abs(d)) < 1e-13:
                    break
            st = f.two_point(t2, y)
            if not (bool(st["ok"]) and 0 < float(st["p2"]) < TIP_FRACTION * f.L2 and y > f.r and float(st["F2"]) > 0
                    and f.proximal_gap(float(st["theta1"]), y) >= 0):
                continue
            if best is None or t2 < best[0]:
                best = (t2, y)
        if best is not None:
            return best, ""
    return None, (f"no pinch (object off the palm, distal contacts only) is in equilibrium with mu = {f.mu:g} "
                  "and no pull")


def _start_four(f: _Finger, on_palm: bool):
    """The 4-point start (the height ``Y`` with zero pull, least friction) or the 5-point one."""
    if on_palm:
        st = f.four_point(f.r, 0.0, 0.0)
        if not (bool(st["ok"][0]) and 0 < st["p1"][0] < f.L1 and 0 < st["p2"][0] < TIP_FRACTION * f.L2 and st["F1"][0] > 0
                and st["F2"][0] > 0):
            return None, "the object on the palm cannot touch both phalanges with positive contact forces"
        # the palm force with no pull, at the friction that needs the least palm force
        palm = [float(f.four_point(f.r, a, b)["force"][0]) / f.s for a in (-f.mu, f.mu) for b in (-f.mu, f.mu)]
        if max(palm) < 0:
            return None, "the palm would have to pull to hold the object against both phalanges"
        return f.r, ""
    ys = f.r + np.linspace(0.0, f.L1 + f.L2, 801)[1:]
    st = f.four_point(ys, np.zeros_like(ys), np.zeros_like(ys))
    good = (st["ok"] & (st["p1"] > 0) & (st["p1"] < f.L1) & (st["p2"] > 0) & (st["p2"] < TIP_FRACTION * f.L2)
            & (st["F1"] > 0) & (st["F2"] > 0))
    R = st["force"] / f.s  # force of an away pull, frictionless
    for i in np.flatnonzero(good[:-1] & good[1:] & (R[:-1] <= 0) & (R[1:] > 0)):  # stable: resists the pull
        lo_, hi_ = float(ys[i]), float(ys[i + 1])
        for _ in range(80):
            mid = 0.5 * (lo_ + hi_)
            if float(f.four_point(mid, 0.0, 0.0)["force"][0]) / f.s <= 0:
                lo_ = mid
            else:
                hi_ = mid
        return 0.5 * (lo_ + hi_), ""
    # with friction: a height whose static friction range holds the object with no pull
    if f.mu > 0 and good.any():
        one = np.ones_like(ys)
        v = np.array([f.four_point(ys, a * one, b * one)["force"] for a in (-f.mu, f.mu) for b in (-f.mu, f.mu)])
        held = good & (v.min(axis=0) <= 0) & (v.max(axis=0) >= 0)
        if held.any():
            i = int(np.flatnonzero(held)[np.argmin(np.abs(R[held]))])
            return float(ys[i]), ""
    return None, ("no height off the palm at which the object touching both phalanges is in equilibrium "
                  f"with mu = {f.mu:g} and no pull")


# --------------------------------------------------------------------------- the pull
#: Range of the distal joint [rad]: straight (the stop of the simulated finger) to 178 deg; where the
#: transmission cannot be assembled inside it (the paper's and the four-bar linkage) it is cut there.
THETA2_RANGE = (1e-3, math.radians(178.0))


def _joint_range(g: Finger) -> tuple[float, float]:
    """``theta2`` range of the search for starts and of the pull [rad] (:data:`THETA2_RANGE`)."""
    return THETA2_RANGE


class _Curve:
    def __init__(self):
        self.rows: list[tuple] = []

    def add(self, y, force, grasp, t1, t2, p1, p2):
        self.rows.append((float(y), float(force), grasp, float(t1), float(t2), float(p1), float(p2)))


def _pull(f: _Finger, grasp_type: str, lo: float, hi: float, dy: float, y_span: float, start=None):
    """The curve's points and its end (trusted input)."""
    cv = _Curve()
    s = f.s
    nan = math.nan
    if grasp_type == "3-point":
        t2, why = _start_palm(f, lo, hi) if start is None else (start[0], "")
        if t2 is None:
            return cv, "no equilibrium", why
        st = f.two_point(t2, f.r)
        cv.add(f.r, 0.0, "3-point", st["theta1"], t2, nan, st["p2"])
        if s < 0:
            return cv, "palm", "the object rests on the palm, which carries any push"
        lift = float(f.two_point(t2, f.r)["force"])
        cv.add(f.r, lift, "3-point", st["theta1"], t2, nan, st["p2"])
        return _two_point_pull(f, cv, t2, f.r, lo, hi, dy, y_span)
    if grasp_type == "2-point":
        if start is None:
            start, why = _start_pinch(f, lo, hi)
        if start is None:
            return cv, "no equilibrium", why
        t2, y = start
        st = f.two_point(t2, y)
        cv.add(y, float(st["force"]), "2-point", st["theta1"], t2, nan, st["p2"])
        return _two_point_pull(f, cv, t2, y, lo, hi, dy, y_span)
    if start is None or grasp_type == "5-point":
        y, why = _start_four(f, grasp_type == "5-point")
    else:
        y, why = start[1], ""
    if y is None:
        return cv, "no equilibrium", why
    name = grasp_type
    if start is None or grasp_type == "5-point":
        st0 = f.four_point(y, 0.0, 0.0)
        cv.add(y, 0.0, name, st0["theta1"][0], st0["theta2"][0], st0["p1"][0], st0["p2"][0])
    if grasp_type == "5-point" and s < 0:
        return cv, "palm", "the object rests on the palm, which carries any push"
    return _four_point_pull(f, cv, y, lo, hi, dy, y_span, first=name)


def _four_point_pull(f: _Finger, cv: _Curve, y: float, lo: float, hi: float, dy: float, y_span: float, first: str):
    s = f.s
    y0 = y
    st = f.four_point(y)
    cv.add(y, st["force"][0], first, st["theta1"][0], st["theta2"][0], st["p1"][0], st["p2"][0])  # static friction mobilised
    prev = st
    while abs(y - y0) < y_span:
        y_new = y + s * dy
        if y_new < f.r:
            return cv, "palm", "the object reaches the palm (5-point grasp), which carries any push"
        st = f.four_point(y_new)
        bad = _four_bad(f, st, lo, hi)
        if bad:
            return cv, bad[0], bad[1]
        if st["F1"][0] <= 0:  # the proximal contact opens: interpolate where F1 = 0
            w = prev["F1"][0] / (prev["F1"][0] - st["F1"][0])
            ym = y + w * (y_new - y)
            # the distal contact alone at the pose of F1 = 0, with the friction it had
            t2m = float(f.four_pose(ym)[1])
            return _two_point_pull(f, cv, t2m, ym, lo, hi, dy, y_span - abs(ym - y0))
        if st["F2"][0] <= 0:
            cv.add(y_new, st["force"][0], "4-point", st["theta1"][0], st["theta2"][0], st["p1"][0], st["p2"][0])
            return cv, "open", "the distal contact opens (its normal force falls to zero)"
        cv.add(y_new, st["force"][0], "4-point", st["theta1"][0], st["theta2"][0], st["p1"][0], st["p2"][0])
        y, prev = y_new, st
    return cv, "range", f"the grasp holds over the whole pull of {y_span:g} L"


def _four_bad(f: _Finger, st, lo: float, hi: float):
    if not bool(st["ok"][0]):
        return "reach", "the phalanges can no longer both reach the object (or the transmission is singular)"
    if st["p2"][0] >= f.L2:
        return "tip", "the distal contact reaches the fingertip"
    if not 0 < st["p1"][0] < f.L1 or st["p2"][0] <= 0:
        return "reach", "a contact leaves its phalanx at a joint"
    if not lo <= st["theta2"][0] <= hi:
        return "joint", "the distal joint reaches its limit"
    return None


def _unstable(f: _Finger, t2: float, y: float) -> bool:
    """A sliding equilibrium at ``(theta2, Y)`` holds only if a slip beyond it is pushed back: the
    friction it needs and the rolling invariant change the same way with ``theta2``."""
    up, dn = f.two_point1(t2 + 1e-6, y), f.two_point1(t2 - 1e-6, y)
    return (up[0] - dn[0]) * (up[1] - dn[1]) < 0


def _two_point_pull(f: _Finger, cv: _Curve, t2: float, y: float, lo: float, hi: float, dy: float, y_span: float):
    """Follow the distal contacts alone from ``(theta2, Y)``: rolling while the friction holds,
    sliding on the edge of the cone beyond (trusted input)."""
    s, mu, nan = f.s, f.mu, math.nan
    y0 = y
    roll = f.two_point1(t2, y)[1]
    t2_prev = t2
    edge = None  # the edge of the cone the contact slid on in the last step (None: it rolled)
    while abs(y - y0) < y_span:
        y_new = y + s * dy
        if y_new < f.r:
            return cv, "palm", "the object reaches the palm (3-point grasp), which carries any push"
        guess = 2.0 * t2 - t2_prev  # predictor: the last step's change again
        c = None
        if edge is not None:  # still sliding on that edge if the slip keeps its sign (friction opposes it)
            x = f.newton1(lambda t: f.two_point1(t, y_new)[0] - edge, guess)
            if x is not None:
                c = f.two_point1(x, y_new)
                if not (c[7] and c[3] > 0 and edge * (c[1] - roll) < 0):
                    c = None
                elif not f.follow_unstable and _unstable(f, x, y_new):
                    return cv, "snap", "the finger's sliding equilibrium becomes unstable (the finger snaps away)"
        if c is None:
            x = f.newton1(lambda t: f.two_point1(t, y_new)[1] - roll, guess)  # roll (no slip)
            edge = None
        if c is None and x is not None:
            c = f.two_point1(x, y_new)
            if not (c[7] and abs(c[0]) <= mu and c[3] > 0):
                c = None
        if c is None:  # slide on the edge of the friction cone, opposite to the slip
            lam_now = f.two_point1(guess, y_new)[0]
            if not math.isfinite(lam_now):
                lam_now = f.two_point1(t2, y_new)[0]
            edge = math.copysign(mu, lam_now) if mu > 0 else 0.0
            x = f.newton1(lambda t: f.two_point1(t, y_new)[0] - edge, guess)
            if x is None:
                return cv, "snap", "the finger's equilibrium branch ends (the finger snaps to another state)"
            c = f.two_point1(x, y_new)
            # a sliding equilibrium holds only if a slip beyond it is pushed back: the friction it
            # needs and the rolling invariant change the same way with theta2 (otherwise it snaps)
            if not f.follow_unstable and _unstable(f, x, y_new):
                return cv, "snap", "the finger's sliding equilibrium becomes unstable (the finger snaps away)"
        lam, roll_new, force, F2, p2, t1, phi, ok = c
        if not ok:
            return cv, "reach", "the distal phalanx can no longer reach the object (or the transmission is singular)"
        if p2 >= f.L2:
            return cv, "tip", "the distal contact reaches the fingertip"
        if p2 <= 0:
            return cv, "reach", "the distal contact reaches the distal joint"
        if F2 <= 0:
            return cv, "open", "the distal contact opens (its normal force falls to zero)"
        if x < lo:  # the distal joint reaches its stop (straight): the finger turns as one body
            return _stop_pull(f, cv, y, lo, hi, dy, y_span - abs(y - y0))
        if x > hi:
            return cv, "joint", "the distal joint reaches its upper limit"
        if f.proximal_gap(t1, y_new) < 0:  # the proximal phalanx reaches the object
            return _four_point_pull(f, cv, y_new, lo, hi, dy, y_span - abs(y_new - y0), first="4-point")
        cv.add(y_new, force, "2-point", t1, x, nan, p2)
        t2_prev, t2, y, roll = t2, x, y_new, roll_new
    return cv, "range", f"the grasp holds over the whole pull of {y_span:g} L"


def _stop_state(f: _Finger, t2: float, Y: float):
    """The distal joint on its stop at ``theta2``, the distal phalanx touching the object at height
    ``Y``: the contact slips as the kinematics say, and (H1) without its ``theta2`` row gives
    ``F2``; the stop's torque ``p2 F2 - T2`` must push (>= 0).  Returns ``(force, F2, stop torque,
    p2, theta1, ok)``."""
    nan = math.nan

    def pose(y):
        arg = (f.r - f.L1 * math.sin(t2)) / math.hypot(f.L0, y)
        if not abs(arg) <= 1.0:
            return None
        phi = math.atan2(f.L0, y) + math.acos(arg)
        return phi, -f.L0 * math.cos(phi) + y * math.sin(phi) - f.L1 * math.cos(t2)

    h = 1e-7 * max(1.0, f.r)
    now, up, down = pose(Y), pose(Y + h), pose(Y - h)
    if now is None or up is None or down is None:
        return nan, nan, nan, nan, nan, False
    phi, p2 = now
    slip = f.s * ((up[1] - f.r * up[0]) - (down[1] - f.r * down[0]))  # rate of p2 - r phi
    lam = -f.mu * math.copysign(1.0, slip) if slip != 0.0 else 0.0
    t1 = phi - t2
    T1, T2, ok = f.torques1(t1, t2)
    if not ok:
        return nan, nan, nan, p2, t1, False
    F2 = T1 / (p2 + f.L1 * math.cos(t2) + lam * f.L1 * math.sin(t2))  # Eq. H1, theta1 row
    force = -2.0 * f.s * F2 * (math.cos(phi) + lam * math.sin(phi))  # Eq. H2
    return force, F2, p2 * F2 - T2, p2, t1, True


def _stop_pull(f: _Finger, cv: _Curve, y: float, lo: float, hi: float, dy: float, y_span: float):
    """Follow the distal contacts with the distal joint on its stop at ``lo`` (trusted input)."""
    y0 = y
    while abs(y - y0) < y_span:
        y_new = y + f.s * dy
        if y_new < f.r:
            return cv, "palm", "the object reaches the palm (3-point grasp), which carries any push"
        force, F2, stop, p2, t1, ok = _stop_state(f, lo, y_new)
        if not ok:
            return cv, "reach", "the distal phalanx can no longer reach the object (or the transmission is singular)"
        if p2 >= f.L2:
            return cv, "tip", "the distal contact reaches the fingertip"
        if p2 <= 0:
            return cv, "reach", "the distal contact reaches the distal joint"
        if F2 <= 0:
            return cv, "open", "the distal contact opens (its normal force falls to zero)"
        if stop < 0:  # the distal joint leaves its stop
            return _two_point_pull(f, cv, lo + 1e-9, y, lo, hi, dy, y_span - abs(y - y0))
        if f.proximal_gap(t1, y_new) < 0:
            return _four_point_pull(f, cv, y_new, lo, hi, dy, y_span - abs(y_new - y0), first="4-point")
        cv.add(y_new, force, "2-point", t1, lo, math.nan, p2)
        y = y_new
    return cv, "range", f"the grasp holds over the whole pull of {y_span:g} L"


def _inputs(geometry, grasp_type, K, Ta, mu, r_obj, direction):
    g = load_geometry(geometry)
    grasp_type = choice_arg("grasp_type", grasp_type, HOLD_GRASP_TYPES)
    K = real_scalar("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    if K / Ta > MAX_MAGNITUDE or Ta > MAX_MAGNITUDE:
        raise InvalidParameterError("K" if K / Ta > MAX_MAGNITUDE else "Ta", f"must not exceed {MAX_MAGNITUDE:g}")
    mu = float(_mu(mu))
    if mu < 0:
        raise InvalidParameterError("mu", f"must be >= 0, got {mu!r}")
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    direction = choice_arg("direction", direction, PULL_DIRECTIONS)
    return g, grasp_type, K, Ta, mu, r_obj, direction


def pull_out_curve(geometry, grasp_type: str, K: float, Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5, *,
                   direction: str = "away", start=None, step: float | None = None,
                   span: float | None = None, follow_unstable: bool = False) -> PullOutCurve:
    """The quasi-static pull-out curve of a grasp at constant motor torque (see the module
    docstring for the model, Eqs. H1-H2).

    Parameters
    ----------
    geometry : Finger or None
        Any finger (:class:`~springgrasp.geometry.FingerGeometry`,
        :class:`~springgrasp.fingers.FourBarFinger`, :class:`~springgrasp.fingers.TendonFinger`,
        :class:`~springgrasp.fingers.NumericFinger`); ``None`` takes :data:`springgrasp.TABLE1`.
    grasp_type : {"5-point", "4-point", "3-point", "2-point"}
        The grasp the pull starts from, at its equilibrium with no pull of least friction demand.
    K : float
        Spring stiffness [N m/rad], >= 0.
    Ta : float
        Motor torque [N m], > 0, constant during the pull.  Default 1.
    mu : float
        Coulomb friction coefficient of the phalanges [1], >= 0.  Default 0.5.
    r_obj : float
        Object radius [L], > 0.  Default 1.5.
    direction : {"away", "towards"}
        Pull the object away from the palm or push it towards it.  Default "away".
    start : (float, float), optional
        The state to start from instead of the equilibrium, ``(theta2 [rad], y_obj [L])``, e.g. the
        end of a closing: a 3-point start uses ``theta2`` (the object on the palm), a 4-point one
        ``y_obj``, a 2-point one both; a 5-point start has no choice.  It need not be an
        equilibrium with no pull (the curve starts at the force it needs).
    step : float, optional
        Step of the object's height [L], > 0; default ``r_obj / 400``.
    span : float, optional
        Longest pull [L], > 0; default ``2 (L1 + L2)``.
    follow_unstable : bool
        Follow a sliding 2-point equilibrium also where a slip beyond it would not be pushed back
        (the finger would snap away; a check of the statics along the whole branch).  Default False:
        the curve ends there (``end == "snap"``).

    Returns
    -------
    PullOutCurve
        ``end == "no equilibrium"`` (and no points) with the reason if the grasp type has no
        equilibrium at this ``K``.

    Raises
    ------
    InvalidParameterError
        On invalid input, naming the parameter (a ``direction`` other than away or towards, a
        grasp type not in :data:`HOLD_GRASP_TYPES`, a negative ``K`` or ``mu``, ...).
    """
    g, grasp_type, K, Ta, mu, r_obj, direction = _inputs(geometry, grasp_type, K, Ta, mu, r_obj, direction)
    dy = r_obj / _STEPS_PER_RADIUS if step is None else real_scalar("step", step, positive=True)
    y_span = 2.0 * (g.L1 + g.L2) if span is None else real_scalar("span", span, positive=True)
    lo, hi = _joint_range(g)
    f = _Finger(g, K, Ta, mu, r_obj, 1.0 if direction == "away" else -1.0, (lo, hi))
    if not isinstance(follow_unstable, bool):
        raise InvalidParameterError("follow_unstable", f"must be True or False, got {follow_unstable!r}")
    f.follow_unstable = follow_unstable
    if start is not None:
        arr = real_array("start", start)
        if arr.shape != (2,):
            raise InvalidParameterError("start", "must be two numbers (theta2 [rad], y_obj [L])")
        start = (float(arr[0]), float(arr[1]))
    cv, end, reason = _pull(f, grasp_type, lo, hi, dy, y_span, start)
    rows = cv.rows
    col = (lambda i: np.array([r[i] for r in rows], dtype=float))
    finger = g.to_dict() if hasattr(g, "to_dict") else {"type": g.kind}
    return PullOutCurve(grasp_type=grasp_type, direction=direction, K=K, Ta=Ta, mu=mu, r_obj=r_obj,
                        y_obj=col(0), force=col(1), grasp=tuple(r[2] for r in rows), theta1=col(3), theta2=col(4),
                        p1=col(5), p2=col(6), end=end, reason=reason, finger=finger)


def hold_force(geometry, grasp_type: str, K: float, Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5, *,
               direction: str = "away", start=None, step: float | None = None, span: float | None = None) -> float:
    """The hold force of a grasp: the maximum of its pull-out curve before the grasp lets go
    [N m / L] (:attr:`PullOutCurve.hold_force`).

    Parameters
    ----------
    geometry, grasp_type, K, Ta, mu, r_obj, direction, start, step, span
        As :func:`pull_out_curve`.

    Returns
    -------
    float
        NaN if the grasp type has no equilibrium at this ``K``; ``inf`` if the push ends on the palm.
    """
    return pull_out_curve(geometry, grasp_type, K, Ta, mu, r_obj, direction=direction, start=start, step=step,
                          span=span).hold_force

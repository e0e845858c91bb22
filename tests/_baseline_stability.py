"""Frozen copy of the stability module before vectorisation over K, used only
by the benchmarks and the regression tests as the baseline (not part of the
library).

Stability regions in the grasp-state plane ``(theta2, p2 / L2)`` and their
area ``S(K)`` (Section 4.2, Eqs. 63-65), computed two independent ways.

Definitions (from the mechanics; the paper leaves them implicit)
----------------------------------------------------------------
**State and domain.**  A grasp state is ``(theta2, p2)``: distal joint angle
[rad] and distal contact position [length unit].  The admissible domain is::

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
(a) :meth:`GraspPlane.area_boundary`, the boundary integral.  In the
coordinates ``(theta2, C)`` the region is ``{lo(C) <= theta2 <= hi(C)}``;
``dp2 = dC / (2 sqrt(L1^2 cos^2 theta2 + C))`` at fixed ``theta2`` so::

    S L2 = int dC [Phi(hi(C), C) - Phi(lo(C), C)],
    Phi(theta, C) = F(theta | L1^2 / (L1^2 + C)) / (2 sqrt(L1^2 + C))

with ``F`` the incomplete elliptic integral of the first kind.  This is
Green's theorem with the primitive ``Phi``: only the parts of the boundary
on the equilibrium curve and on ``p2 = L2`` contribute (``dC = 0`` on the
bounding trajectories and on ``C = 0``), exactly the pieces of Eq. (63).
``lo`` and ``hi`` come from the crossings of each trajectory with the
equilibrium curve (roots of ``C(theta2, e(theta2)) = C``); the ``C``
integral is Gauss-Legendre in ``sqrt(C)`` between the critical values of
``C`` (tangencies, ends of the curve inside D, corners of D).
:meth:`GraspPlane.region` also returns the four terms of Eq. (63) for the
single-hump case.

(b) :meth:`GraspPlane.area_grid`, classification of a grid of initial
states by following the motion (:meth:`GraspPlane.classify`): every cell
centre is moved step by step along its trajectory in the direction given by
the sign of ``Q`` until ``Q`` changes sign (stable) or it leaves D.  It uses
neither the equilibrium curve nor the crossings.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import ellipkinc

from springgrasp._validation import real_array
from springgrasp.equilibrium import Theta1Rule
from springgrasp.equilibrium import residual_coefficients as _residual_coefficients


def residual_coefficients(theta2, mode, geometry, mu, r_obj, theta1_rule):
    """The residual coefficients in the argument order this frozen copy was written for."""
    return _residual_coefficients(theta2, geometry, mode, mu=mu, r_obj=r_obj, theta1_rule=theta1_rule)
from springgrasp.errors import InvalidParameterError
from springgrasp.geometry import FingerGeometry, load_geometry


def _arr(name, value, *, positive=False, nonnegative=False):
    return real_array(name, value, positive=positive, nonnegative=nonnegative)


def _mode(mode):
    if mode not in ("3-point", "4-point", "5-point"):
        raise InvalidParameterError("mode", f"unknown {mode!r}")
    return mode


def _traj(c, C):
    s = np.sqrt(c * c + C)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(c > 0, C / np.where(c > 0, c + s, 1.0), s - c)

__all__ = [
    "STABLE",
    "TIP",
    "BASE",
    "LIMIT_LOW",
    "LIMIT_HIGH",
    "OUTSIDE",
    "OUTCOME_NAMES",
    "GraspPlane",
    "StabilityRegion",
    "grasp_plane",
    "stability_area",
    "stability_region",
    "classify_states",
    "in_stability_region",
]

#: Outcome codes of :meth:`GraspPlane.classify`.
STABLE, TIP, BASE, LIMIT_LOW, LIMIT_HIGH, OUTSIDE = 0, 1, 2, 3, 4, 5
OUTCOME_NAMES = {
    STABLE: "stable (reaches the equilibrium)",
    TIP: "ejection: contact leaves the distal phalanx at the tip (p2 = L2)",
    BASE: "contact reaches the distal joint (p2 = 0)",
    LIMIT_LOW: "lower joint limit of theta2 reached",
    LIMIT_HIGH: "upper joint limit of theta2 reached",
    OUTSIDE: "initial state not in the grasp-state domain",
}

_GL_CACHE: dict[int, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}


def _gauss(n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    if n not in _GL_CACHE:
        _GL_CACHE[n] = np.polynomial.legendre.leggauss(n)
    return _GL_CACHE[n]


def _int_arg(name: str, value: Any, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InvalidParameterError(name, f"must be an integer >= {lo}, got {value!r}")
    if value < lo:
        raise InvalidParameterError(name, f"must be an integer >= {lo}, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class StabilityRegion:
    """The stability region at one stiffness, with its Eq. (63) decomposition.

    Attributes
    ----------
    mode : str
    K, Ta : float
        Stiffness [N m / rad] and motor torque [N m].
    area : float
        ``S`` by method (a) [rad].
    C_star : float
        Largest ``C`` whose trajectory has a non-empty basin [length^2]; the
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
        ``e(theta_i2)`` [length unit], the ``p_i`` of Eq. (64).
    eq63_terms : tuple of float
        The four integrals of Eq. (63) [rad] (``f``, ``g``, ``1``, ``C = 0``
        trajectory); ``area_eq63 = t1 + t2 + t3 - t4``.
    area_eq63 : float
        Eq. (63) with the corrected definitions [rad]; equals ``area`` when
        the region has the single-hump structure (tested).
    """

    mode: str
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


class GraspPlane:
    """The grasp-state plane of one grasp type for one finger, friction and object.

    Everything that does not depend on ``K / Ta`` is computed once here; the
    methods then evaluate the stability region for any number of stiffnesses.

    Parameters
    ----------
    mode : {"3-point", "4-point", "5-point"}
    geometry : FingerGeometry, optional
        Default :data:`springgrasp.TABLE1`.
    mu : float
        Friction coefficient [dimensionless], any sign (see
        :func:`springgrasp.equilibrium.lever`).
    r_obj : float
        Object radius [length unit], > 0 (enters through ``theta1``).
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_table : int
        Points of the ``theta2`` table used by method (a) (default 1025; the
        area changes by < 1e-6 rad from 1025 to 8193 points for Table 1).
    theta2_limits : (float, float)
        Joint limits of ``theta2`` [rad] (default ``(0, pi)``).
    """

    def __init__(
        self,
        mode: str = "3-point",
        geometry: FingerGeometry | None = None,
        mu: float = 0.5,
        r_obj: float = 1.5,
        theta1_rule: Theta1Rule = None,
        n_table: int = 1025,
        theta2_limits: tuple[float, float] = (0.0, np.pi),
    ) -> None:
        self.mode = _mode(mode)
        self.geometry = g = load_geometry(geometry)
        self.mu = float(_arr("mu", mu))
        self.r_obj = float(_arr("r_obj", r_obj, positive=True))
        self.theta1_rule = theta1_rule
        n_table = _int_arg("n_table", n_table, 17)
        lim = _arr("theta2_limits", theta2_limits)
        if lim.shape != (2,) or not (lim[0] < lim[1]):
            raise InvalidParameterError("theta2_limits", "must be two angles [rad] lo < hi")
        self.L1, self.L2 = g.L1, g.L2
        theta_end = float(np.arccos(-g.L2 / (2.0 * g.L1))) if g.L2 < 2.0 * g.L1 else np.pi
        # joint limits narrowed to the longest run where the linkage closes
        probe = np.linspace(lim[0], lim[1], int(min(4097, max(513, 2 * n_table))))
        co = residual_coefficients(probe, self.mode, g, self.mu, self.r_obj, theta1_rule)
        good = co.ok & np.isfinite(co.A0) & np.isfinite(co.A1) & np.isfinite(co.B0) & np.isfinite(co.B1)
        if not good.any():
            raise InvalidParameterError("geometry", "the linkage cannot close anywhere in the theta2 range of the grasp-state plane")
        i0, i1 = _longest_run(good)
        self.theta_lo = float(probe[i0])
        self.theta_hi = float(probe[i1])
        self.theta_top = min(self.theta_hi, theta_end)
        if not self.theta_top > self.theta_lo:
            raise InvalidParameterError("geometry", "the grasp-state domain is empty (no theta2 with 0 <= p2 <= L2 and C >= 0 where the linkage closes)")
        self.C_max = g.L2**2 + 2.0 * g.L1 * g.L2 * np.cos(self.theta_lo)
        self.table = residual_coefficients(np.linspace(self.theta_lo, self.theta_top, n_table), self.mode, g,
                                           self.mu, self.r_obj, theta1_rule)
        self._lattices: dict[int, Any] = {}

    # ------------------------------------------------------------------ helpers
    def domain_area(self) -> float:
        """Area of D in the plane ``(theta2, p2 / L2)`` [rad]."""
        t = np.linspace(self.theta_lo, self.theta_top, 20001)
        low = np.maximum(0.0, -2.0 * self.L1 * np.cos(t))
        return float(np.trapezoid(self.L2 - np.minimum(low, self.L2), t) / self.L2)

    def _phi(self, theta: NDArray[np.float64], C: NDArray[np.float64]) -> NDArray[np.float64]:
        """Primitive ``Phi(theta, C) = int_0^theta dtheta' / (2 sqrt(L1^2 cos^2 + C))``."""
        s = self.L1**2 + C
        m = np.minimum(self.L1**2 / s, 1.0 - 2.0**-52)  # m = 1 only for C = 0 (log singularity at pi/2)
        return ellipkinc(theta, m) / (2.0 * np.sqrt(s))

    def _ends(self, C: NDArray[np.float64]):
        """Left and right ends of trajectories ``C > 0`` inside D and their ``p2``."""
        L1, L2 = self.L1, self.L2
        thL = np.full_like(C, self.theta_lo)
        pL = _traj(L1 * np.cos(thL), C)
        cosR = (C - L2 * L2) / (2.0 * L1 * L2)
        thR_tip = np.where(cosR >= -1.0, np.arccos(np.clip(cosR, -1.0, 1.0)), np.pi)
        tip = thR_tip <= self.theta_top
        thR = np.where(tip, thR_tip, self.theta_top)
        pR = np.where(tip, L2, _traj(L1 * np.cos(thR), C))
        return thL, pL, thR, pR, tip

    def _curve(self, k: float):
        """The equilibrium curve inside D at ``k = K / Ta`` as clipped segments.

        Returns ``(A, B, seg)``: the residual coefficients on the table and the
        segments ``seg = (theta_a, A_a, B_a, C_a, theta_b, A_b, B_b, C_b,
        open_a, open_b)`` of the curve clipped to D.  Inside each table interval
        ``A`` and ``B`` are interpolated linearly (they are smooth; ``e = B / A``
        is not, near a pole); the constraints ``e >= 0``, ``e <= L2`` and
        ``C >= 0`` become ``s_A B >= 0``, ``s_A (L2 A - B) >= 0`` and
        ``s_A (B + 2 L1 cos(theta2) A) >= 0`` (``s_A`` the sign of ``A``), linear
        in the interval's parameter, so the ends of the curve in D are located
        to second order.  ``C_a``, ``C_b`` are ``C(theta2, e)`` at the ends;
        ``open_a`` / ``open_b`` mark ends of a piece of the curve.
        """
        tb = self.table
        th = tb.theta2
        A = tb.A0 + tb.A1 * k
        B = tb.B0 + tb.B1 * k
        fin = tb.ok & np.isfinite(A) & np.isfinite(B)
        both = np.flatnonzero(fin[:-1] & fin[1:])
        a0, a1 = A[both], A[both + 1]
        flip = a0 * a1 < 0
        # an interval in which A changes sign holds a pole of e = B / A: split it there
        sp = np.where(flip, a0 / np.where(flip, a0 - a1, 1.0), 1.0)
        i = np.concatenate([both, both[flip]])
        s0 = np.concatenate([np.zeros(both.size), sp[flip]])
        s1 = np.concatenate([np.where(flip, sp, 1.0), np.ones(int(flip.sum()))])
        sg = np.concatenate([np.where(a0 != 0, np.sign(a0), np.sign(a1)), np.sign(a1[flip])])
        order = np.lexsort((s0, i))
        i, s0, s1, sg = i[order], s0[order], s1[order], sg[order]
        A0, A1, B0, B1 = A[i], A[i + 1], B[i], B[i + 1]
        cos0, cos1 = np.cos(th[i]), np.cos(th[i + 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            for g0, g1 in ((sg * B0, sg * B1),
                           (sg * (self.L2 * A0 - B0), sg * (self.L2 * A1 - B1)),
                           (sg * (B0 + 2 * self.L1 * cos0 * A0), sg * (B1 + 2 * self.L1 * cos1 * A1))):
                # feasible part of the linear g(s) = g0 + s (g1 - g0) >= 0 within [s0, s1]
                dg = g1 - g0
                root = np.where(dg != 0, -g0 / np.where(dg != 0, dg, 1.0), 0.0)
                never = ((g0 < 0) & (g1 < 0)) | (sg == 0)
                s0 = np.where(never, 2.0, np.where((dg > 0) & (g0 < 0), np.maximum(s0, root), s0))
                s1 = np.where(never, -1.0, np.where((dg < 0) & (g1 < 0), np.minimum(s1, root), s1))
        keep = s1 > s0
        i, s0, s1 = i[keep], s0[keep], s1[keep]
        A0, A1, B0, B1 = A[i], A[i + 1], B[i], B[i + 1]
        dt = th[i + 1] - th[i]
        ta, tb_ = th[i] + s0 * dt, th[i] + s1 * dt
        Aa, Ab = A0 + s0 * (A1 - A0), A0 + s1 * (A1 - A0)
        Ba, Bb = B0 + s0 * (B1 - B0), B0 + s1 * (B1 - B0)
        with np.errstate(divide="ignore", invalid="ignore"):
            ea = np.clip(np.nan_to_num(Ba / Aa, nan=0.0), 0.0, self.L2)
            eb = np.clip(np.nan_to_num(Bb / Ab, nan=0.0), 0.0, self.L2)
        Ca = np.maximum(ea * ea + 2 * self.L1 * ea * np.cos(ta), 0.0)
        Cb = np.maximum(eb * eb + 2 * self.L1 * eb * np.cos(tb_), 0.0)
        open_a = s0 > 0
        open_b = s1 < 1
        if i.size:
            cont = (i[1:] == i[:-1] + 1) & ~open_b[:-1] & ~open_a[1:]
            open_b[:-1] |= ~cont
            open_a[1:] |= ~cont
            open_a[0] = True
            open_b[-1] = True
        return A, B, (ta, Aa, Ba, Ca, tb_, Ab, Bb, Cb, open_a, open_b)

    def _basins(self, k: float, C: NDArray[np.float64], curve=None):
        """``(lo, hi, nonempty)`` of the basins of the trajectories ``C > 0``.

        The crossings of trajectory ``C`` with the equilibrium curve are the
        sign changes of the smooth residual ``h = A p2_C(theta2) - B`` along the
        trajectory, located on the table (linear interpolation of ``h`` between
        table points).  Working with ``h`` rather than ``e = B / A`` also catches
        the near-vertical branches where ``A`` and ``B`` vanish close together
        (at a K where ``T1 = T2`` where ``G = 0``, every ``p2`` is an
        equilibrium at that ``theta2``)."""
        A, B = (curve[0], curve[1]) if curve is not None else self._curve(k)[:2]
        th = self.table.theta2
        C = np.asarray(C, dtype=float)
        shape = C.shape
        cf = C.ravel()
        thL, pL, thR, pR, _ = self._ends(cf)
        hL = A[0] * pL - B[0]
        AR = np.interp(thR, th, A)
        BR = np.interp(thR, th, B)
        hR = AR * pR - BR
        n = th.size
        rows = np.arange(cf.size)
        kR = np.clip(np.searchsorted(th, thR, side="right") - 1, 0, n - 1)
        pk = _traj(self.L1 * np.cos(th[kR]), cf)
        hk = np.nan_to_num(A[kR] * pk - B[kR])
        # table intervals that can hold a crossing for some 0 <= p2 <= L2 (Q is linear in p2)
        q0 = -B
        q1 = self.L2 * A - B
        pos = (q0 > 0) & (q1 > 0)
        neg = (q0 < 0) & (q1 < 0)
        cand = np.flatnonzero(~((pos[:-1] & pos[1:]) | (neg[:-1] & neg[1:])))
        if cand.size:
            cols = np.unique(np.concatenate([cand, cand + 1]))
            pt = _traj_matrix(self.L1 * np.cos(th[cols]), cf)
            hc = np.nan_to_num(pt * A[cols][None, :] - B[cols][None, :])
            ja = np.searchsorted(cols, cand)
            jb = ja + 1
            h0, h1 = hc[:, ja], hc[:, jb]
            hit = (h0 * h1 <= 0.0) & (cand[None, :] < kR[:, None])
        else:
            h0 = h1 = np.zeros((cf.size, 0))
            hit = np.zeros((cf.size, 0), bool)
        last_part = (hk * hR <= 0.0) & (thR > th[kR])
        any_full = hit.any(axis=1)
        has = any_full | last_part
        first = np.argmax(hit, axis=1) if hit.shape[1] else np.zeros(cf.size, int)
        lastf = (hit.shape[1] - 1 - np.argmax(hit[:, ::-1], axis=1)) if hit.shape[1] else np.zeros(cf.size, int)

        def root_full(j):
            if not hit.shape[1]:
                return np.full(cf.size, np.nan)
            a0, a1 = h0[rows, j], h1[rows, j]
            den = a0 - a1
            frac = np.where(den != 0, a0 / np.where(den != 0, den, 1.0), 0.5)
            t0 = th[cand[j]]
            return t0 + np.clip(frac, 0.0, 1.0) * (th[cand[j] + 1] - t0)

        den = hk - hR
        frac = np.where(den != 0, hk / np.where(den != 0, den, 1.0), 0.5)
        z_part = th[kR] + np.clip(frac, 0.0, 1.0) * (thR - th[kR])
        z1 = np.where(any_full, root_full(first), z_part)
        z2 = np.where(last_part, z_part, root_full(lastf))
        lo = np.where(hL < 0, thL, z1)
        hi = np.where(hR > 0, thR, z2)
        ne = has & (hi > lo)
        return lo.reshape(shape), hi.reshape(shape), ne.reshape(shape)

    def _critical_C(self, k: float, curve) -> NDArray[np.float64]:
        A, B, (ta, Aa, Ba, Ca, tb, Ab, Bb, Cb, open_a, open_b) = curve
        crit = [0.0, self.C_max]
        if self.theta_top < np.pi:
            crit.append(self.L2**2 + 2 * self.L1 * self.L2 * np.cos(self.theta_top))
        if ta.size:
            crit.extend(Ca[open_a].tolist())
            crit.extend(Cb[open_b].tolist())
            # local extrema of C along the curve (tangencies), refined by a parabola
            d = Cb - Ca
            joint = np.flatnonzero(~open_b[:-1] & (d[:-1] * d[1:] <= 0))
            for jj in joint:
                x = np.array([ta[jj], tb[jj], tb[jj + 1]])
                y = np.array([Ca[jj], Cb[jj], Cb[jj + 1]])
                den = (x[0] - x[1]) * (x[0] - x[2]) * (x[1] - x[2])
                if den != 0:
                    cpar = np.polyfit(x, y, 2)
                    if cpar[0] != 0:
                        xv = -cpar[1] / (2 * cpar[0])
                        if x[0] <= xv <= x[2]:
                            crit.append(float(np.polyval(cpar, xv)))
                            continue
                crit.append(float(Cb[jj]))
        c = np.unique(np.clip(np.asarray(crit, dtype=float), 0.0, self.C_max))
        keep = np.concatenate([[True], np.diff(c) > 1e-9 * max(1.0, self.C_max)])
        return c[keep]

    # ------------------------------------------------------------------ method (a)
    def area_boundary(self, k: ArrayLike, n_gauss: int = 24) -> NDArray[np.float64]:
        """Area ``S`` by method (a), the boundary integral [rad].

        Parameters
        ----------
        k : array_like
            ``K / Ta`` [1 / rad]; any shape.
        n_gauss : int
            Gauss-Legendre nodes in ``sqrt(C)`` per interval between critical
            values of ``C``.
        """
        k = _arr("k", k)
        n_gauss = _int_arg("n_gauss", n_gauss, 2)
        xg, wg = _gauss(n_gauss)
        out = np.empty(k.shape)
        if k.size > 1 and not (np.any(self.table.A1) or np.any(self.table.B1)):
            # the residual does not depend on K (5-point grasp, Eq. 15): one evaluation
            out[...] = float(self.area_boundary(float(k.flat[0]), n_gauss))
            return out
        for i, kk in np.ndenumerate(k):
            curve = self._curve(float(kk))
            crit = np.sqrt(self._critical_C(float(kk), curve))
            a, b = crit[:-1], crit[1:]
            half = 0.5 * (b - a)
            u = (0.5 * (a + b))[:, None] + half[:, None] * xg[None, :]
            w = half[:, None] * wg[None, :]
            u, w = u.ravel(), w.ravel()
            C = u * u
            lo, hi, ne = self._basins(float(kk), C, curve)
            # Green: S L2 = int dC [Phi(hi) - Phi(lo)]
            contrib = np.where(ne, self._phi(np.where(ne, hi, 0.0), C) - self._phi(np.where(ne, lo, 0.0), C), 0.0)
            out[i] = float(np.sum(w * 2.0 * u * contrib)) / self.L2
        return out

    def in_region(self, theta2: ArrayLike, p2: ArrayLike, k: float) -> NDArray[np.bool_]:
        """Membership of states in the stability region from the basins of
        method (a) (no motion is simulated).

        Parameters
        ----------
        theta2, p2 : array_like
            States [rad], [length unit].
        k : float
            ``K / Ta`` [1 / rad].
        """
        t = _arr("theta2", theta2)
        p = _arr("p2", p2)
        t, p = np.broadcast_arrays(t, p)
        k = float(_arr("k", k))
        C = p * p + 2.0 * self.L1 * p * np.cos(t)  # Eq. 18 invariant
        inD = (t >= self.theta_lo) & (t <= self.theta_top) & (p >= 0) & (p <= self.L2) & (C > 0)
        lo, hi, ne = self._basins(k, np.where(inD, C, 1.0))
        return inD & ne & (t >= lo) & (t <= hi)

    def region(self, K: float, Ta: float = 1.0) -> StabilityRegion:
        """The stability region at ``K`` with its Eq. (63) decomposition.

        Parameters
        ----------
        K : float
            Stiffness [N m / rad].
        Ta : float
            Motor torque [N m], > 0.
        """
        K = float(_arr("K", K))
        Ta = float(_arr("Ta", Ta, positive=True))
        k = K / Ta
        area = float(self.area_boundary(k))
        curve = self._curve(k)
        A, B, (ta, _, _, _, tb, _, _, _, open_a, open_b) = curve
        th = self.table.theta2
        with np.errstate(divide="ignore", invalid="ignore"):
            e = B / A
        nan4 = (np.nan,) * 4
        # C_star: largest C with a non-empty basin (scan, then bisect)
        Cs = np.linspace(0.0, self.C_max, 801)[1:]
        _, _, ne = self._basins(k, Cs, curve)
        if not ne.any():
            return StabilityRegion(self.mode, K, Ta, area, np.nan, "empty", np.nan, np.nan, np.nan, np.nan, nan4, np.nan)
        j = int(np.flatnonzero(ne)[-1])
        lo_c = Cs[j]
        hi_c = Cs[j + 1] if j + 1 < Cs.size else self.C_max
        for _ in range(60):
            mid = 0.5 * (lo_c + hi_c)
            if self._basins(k, np.array([mid]), curve)[2][0]:
                lo_c = mid
            else:
                hi_c = mid
        C_star = lo_c
        lo, hi, _ = self._basins(k, np.array([C_star]), curve)
        theta_i2 = float(lo[0])
        _, _, thR, _, tip = self._ends(np.array([C_star]))
        theta_i3 = float(thR[0]) if tip[0] else np.nan
        # theta_i1: start of the piece of the curve on which theta_i2 lies
        js = int(np.clip(np.searchsorted(tb, theta_i2), 0, ta.size - 1))
        while js > 0 and not open_a[js]:
            js -= 1
        theta_i1 = float(ta[js])
        p_i = float(np.interp(theta_i2, th, e))
        # kind: truncated if the curve exceeds L2 between theta_i2 and theta_i3
        t_end = theta_i3 if np.isfinite(theta_i3) else self.theta_top
        between = (th > theta_i2) & (th < t_end) & self.table.ok
        with np.errstate(invalid="ignore"):
            exceeds = bool(np.any(between & ((e > self.L2) | (A * self.L2 - B < 0) & (e < 0))))
        kind = "truncated" if exceeds else "tangent"
        if kind == "tangent":
            # refine the tangency (C stationary along e) on a fine local grid of exact values
            dth = th[1] - th[0]
            loc = np.linspace(max(theta_i2 - 3 * dth, th[0]), min(theta_i2 + 3 * dth, th[-1]), 241)
            co = residual_coefficients(loc, self.mode, self.geometry, self.mu, self.r_obj, self.theta1_rule)
            with np.errstate(divide="ignore", invalid="ignore"):
                el = (co.B0 + co.B1 * k) / (co.A0 + co.A1 * k)
                Cl = el * el + 2 * self.L1 * el * np.cos(loc)
            okl = np.isfinite(Cl) & (el >= 0) & (el <= self.L2)
            if okl.any():
                jm = int(np.nanargmax(np.where(okl, Cl, -np.inf)))
                if 0 < jm < loc.size - 1:
                    theta_i2, p_i, C_star = float(loc[jm]), float(el[jm]), float(Cl[jm])
                    _, _, thR, _, tip = self._ends(np.array([C_star]))
                    theta_i3 = float(thR[0]) if tip[0] else np.nan
                    t_end = theta_i3 if np.isfinite(theta_i3) else self.theta_top
        # Eq. (63) terms
        L1, L2 = self.L1, self.L2
        tt = np.linspace(theta_i1, theta_i2, 2001)
        t1 = float(np.trapezoid(np.clip(np.interp(tt, th, e), 0.0, L2), tt)) / L2  # Eq. 63, 1st term (f = e, Eq. 65)
        tg = np.linspace(theta_i2, t_end, 2001)
        # Eq. 63, 2nd term (g, Eq. 64, p_i = e(theta_i2))
        t2 = float(np.trapezoid(np.minimum(_traj(L1 * np.cos(tg), np.full_like(tg, C_star)), L2), tg)) / L2
        t3 = float(self.theta_top - theta_i3) if np.isfinite(theta_i3) else 0.0  # Eq. 63, 3rd term (integrand 1)
        a0 = max(np.pi / 2, self.theta_lo)
        if self.theta_top > a0:
            t0 = np.linspace(a0, self.theta_top, 2001)
            t4 = float(np.trapezoid(np.minimum(-2 * L1 * np.cos(t0), L2), t0)) / L2  # Eq. 63, last term (C = 0 trajectory)
        else:
            t4 = 0.0
        terms = (t1, t2, t3, t4)
        a63 = t1 + t2 + t3 - t4
        if abs(a63 - area) > max(2e-3 * area, 1e-4):
            kind = "other"  # not the single-hump region of Eq. (63), e.g. a pocket that slides off the tip
        return StabilityRegion(self.mode, K, Ta, area, C_star, kind, theta_i1, theta_i2, theta_i3, p_i, terms, a63)

    # ------------------------------------------------------------------ method (b)
    def _lattice(self, n_steps: int):
        if n_steps not in self._lattices:
            th = np.linspace(self.theta_lo, self.theta_top, n_steps + 1)
            co = residual_coefficients(th, self.mode, self.geometry, self.mu, self.r_obj, self.theta1_rule)
            self._lattices[n_steps] = co
        return self._lattices[n_steps]

    def classify(self, theta2: ArrayLike, p2: ArrayLike, k: float, n_steps: int = 2000) -> tuple[NDArray[np.int8], NDArray[np.float64]]:
        """Follow the self-adaptive motion from initial states (method b).

        Each state moves along its Eq. (18) trajectory in steps of
        ``(theta_top - theta_lo) / n_steps`` in ``theta2``: towards smaller
        ``theta2`` while ``Q > 0``, larger while ``Q < 0``, until ``Q`` changes
        sign (an equilibrium is reached) or the state leaves D.

        Parameters
        ----------
        theta2, p2 : array_like
            Initial states [rad], [length unit] (broadcast together).
        k : float
            ``K / Ta`` [1 / rad].
        n_steps : int
            Lattice steps across the ``theta2`` range.

        Returns
        -------
        outcome : ndarray of int8
            :data:`STABLE`, :data:`TIP`, :data:`BASE`, :data:`LIMIT_LOW`,
            :data:`LIMIT_HIGH` or :data:`OUTSIDE` (see :data:`OUTCOME_NAMES`).
        theta2_final : ndarray
            Where the motion ended [rad] (NaN for ``OUTSIDE``).
        """
        t = _arr("theta2", theta2)
        p = _arr("p2", p2)
        k = float(_arr("k", k))
        n_steps = _int_arg("n_steps", n_steps, 4)
        t, p = np.broadcast_arrays(t, p)
        shape = t.shape
        t = t.ravel().astype(float)
        p = p.ravel().astype(float)
        L1, L2 = self.L1, self.L2
        C = p * p + 2.0 * L1 * p * np.cos(t)  # Eq. 18 invariant
        outcome = np.full(t.size, OUTSIDE, dtype=np.int8)
        final = np.full(t.size, np.nan)
        tol = 1e-12 * (L1 * L1 + L2 * L2)  # states on C = 0 up to rounding belong to D
        inD = (t >= self.theta_lo) & (t <= self.theta_top) & (p >= 0) & (p <= L2) & (C >= -tol)
        C = np.maximum(C, 0.0)
        lat = self._lattice(n_steps)
        thl = lat.theta2
        Al = lat.A0 + lat.A1 * k
        Bl = lat.B0 + lat.B1 * k
        idx = np.flatnonzero(inD)
        if idx.size == 0:
            return outcome.reshape(shape), final.reshape(shape)
        co0 = residual_coefficients(t[idx], self.mode, self.geometry, self.mu, self.r_obj, self.theta1_rule)
        Q0 = (co0.A0 + co0.A1 * k) * p[idx] - (co0.B0 + co0.B1 * k)
        bad = ~np.isfinite(Q0)
        outcome[idx[bad]] = OUTSIDE
        at_eq = np.isfinite(Q0) & (Q0 == 0)
        outcome[idx[at_eq]] = STABLE
        final[idx[at_eq]] = t[idx[at_eq]]
        act = ~bad & ~at_eq
        idx, Q0 = idx[act], Q0[act]
        sgn = np.sign(Q0)
        step = np.where(sgn > 0, -1, 1)
        h = (self.theta_top - self.theta_lo) / n_steps
        pos = (t[idx] - self.theta_lo) / h
        j = np.where(step > 0, np.floor(pos).astype(int) + 1, np.ceil(pos).astype(int) - 1)
        Cc = C[idx]
        while idx.size:
            done = np.zeros(idx.size, bool)
            # limits of the lattice
            hi_lim = j > n_steps
            lo_lim = j < 0
            outcome[idx[hi_lim]] = LIMIT_HIGH
            final[idx[hi_lim]] = self.theta_top
            outcome[idx[lo_lim]] = LIMIT_LOW
            final[idx[lo_lim]] = self.theta_lo
            done |= hi_lim | lo_lim
            jj = np.clip(j, 0, n_steps)
            tj = thl[jj]
            pj = _traj(L1 * np.cos(tj), Cc)
            # leaving at the tip between prev and this lattice point
            over = ~done & (step > 0) & (pj > L2)
            if over.any():
                cosx = (Cc[over] - L2 * L2) / (2 * L1 * L2)
                tx = np.arccos(np.clip(cosx, -1.0, 1.0))
                Qx = np.interp(tx, thl, Al) * L2 - np.interp(tx, thl, Bl)
                flip = Qx * sgn[over] <= 0
                ii = idx[over]
                outcome[ii] = np.where(flip, STABLE, TIP)
                final[ii] = tx
                done |= over
            base = ~done & (pj <= 0)
            outcome[idx[base]] = BASE
            final[idx[base]] = tj[base]
            done |= base
            Qj = Al[jj] * pj - Bl[jj]
            flip = ~done & (Qj * sgn <= 0)
            if flip.any():
                outcome[idx[flip]] = STABLE
                final[idx[flip]] = tj[flip]
                done |= flip
            keep = ~done
            idx, j, step, sgn, Cc = idx[keep], j[keep] + step[keep], step[keep], sgn[keep], Cc[keep]
        return outcome.reshape(shape), final.reshape(shape)

    def grid(self, n_theta: int = 400, n_p: int | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        """Cell centres ``(theta2, p2)`` of an ``n_theta x n_p`` grid over
        ``[theta_lo, theta_top] x [0, L2]`` and the cell area in the plane
        ``(theta2, p2 / L2)`` [rad].

        Parameters
        ----------
        n_theta, n_p : int
            Cells in ``theta2`` and ``p2`` (``n_p`` defaults to ``n_theta``).
        """
        n_theta = _int_arg("n_theta", n_theta, 2)
        n_p = n_theta if n_p is None else _int_arg("n_p", n_p, 2)
        ht = (self.theta_top - self.theta_lo) / n_theta
        hp = self.L2 / n_p
        tc = self.theta_lo + (np.arange(n_theta) + 0.5) * ht
        pc = (np.arange(n_p) + 0.5) * hp
        T, P = np.meshgrid(tc, pc, indexing="ij")
        return T, P, ht * hp / self.L2

    def area_grid(self, k: ArrayLike, n_theta: int = 400, n_p: int | None = None, n_steps: int | None = None) -> NDArray[np.float64]:
        """Area ``S`` by method (b): classify the cell centres of a grid by
        following the motion and count the stable ones [rad].

        Parameters
        ----------
        k : array_like
            ``K / Ta`` [1 / rad].
        n_theta, n_p : int
            Grid cells in ``theta2`` and ``p2`` (``n_p`` defaults to ``n_theta``).
        n_steps : int, optional
            Lattice of the motion (default ``4 n_theta``).
        """
        k = _arr("k", k)
        T, P, cell = self.grid(n_theta, n_p)
        n_steps = 4 * T.shape[0] if n_steps is None else n_steps
        out = np.empty(k.shape)
        for i, kk in np.ndenumerate(k):
            outcome, _ = self.classify(T, P, float(kk), n_steps)
            out[i] = np.count_nonzero(outcome == STABLE) * cell
        return out


def _traj_matrix(c: NDArray[np.float64], C: NDArray[np.float64]) -> NDArray[np.float64]:
    """Trajectory heights ``-c + sqrt(c^2 + C)`` for every ``C`` (rows) and
    ``c = L1 cos theta2`` (columns), without cancellation."""
    s = np.sqrt(c[None, :] ** 2 + C[:, None])
    out = s - c[None, :]
    pos = c > 0
    if pos.any():
        out[:, pos] = C[:, None] / (c[pos][None, :] + s[:, pos])
    return out


def _longest_run(mask: NDArray[np.bool_]) -> tuple[int, int]:
    best = (0, -1)
    start = None
    for i, m in enumerate(list(mask) + [False]):
        if m and start is None:
            start = i
        elif not m and start is not None:
            if i - 1 - start > best[1] - best[0]:
                best = (start, i - 1)
            start = None
    return best


# --------------------------------------------------------------------------- functional API
def grasp_plane(
    mode: str = "3-point",
    geometry: FingerGeometry | None = None,
    mu: float = 0.5,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
    **kw: Any,
) -> GraspPlane:
    """Build a :class:`GraspPlane`.

    Parameters
    ----------
    mode : {"3-point", "4-point", "5-point"}
    geometry : FingerGeometry, optional
    mu : float
        Friction coefficient (any sign).
    r_obj : float
        Object radius [length unit].
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    **kw :
        ``n_table``, ``theta2_limits`` of :class:`GraspPlane`.
    """
    return GraspPlane(mode, geometry, mu, r_obj, theta1_rule, **kw)


def stability_area(
    K: ArrayLike,
    Ta: float = 1.0,
    mu: float = 0.5,
    mode: str = "3-point",
    geometry: FingerGeometry | None = None,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
    method: str = "boundary",
    **kw: Any,
) -> NDArray[np.float64]:
    """Area ``S(K)`` of the stability region [rad], vectorised over ``K``.

    Parameters
    ----------
    K : array_like
        Spring stiffness [N m / rad].
    Ta : float
        Motor torque [N m], > 0.  ``S`` depends on ``K`` only via ``K / Ta``.
    mu, mode, geometry, r_obj, theta1_rule :
        See :class:`GraspPlane`.
    method : {"boundary", "grid"}
        (a) boundary integral or (b) grid classification.
    **kw :
        ``n_gauss`` for (a); ``n_theta``, ``n_p``, ``n_steps`` for (b).
    """
    K = _arr("K", K)
    Ta = float(_arr("Ta", Ta, positive=True))
    plane = GraspPlane(mode, geometry, mu, r_obj, theta1_rule)
    if method == "boundary":
        return plane.area_boundary(K / Ta, **kw)
    if method == "grid":
        return plane.area_grid(K / Ta, **kw)
    raise InvalidParameterError("method", f"must be 'boundary' or 'grid', got {method!r}")


def stability_region(
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    mode: str = "3-point",
    geometry: FingerGeometry | None = None,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
) -> StabilityRegion:
    """The stability region at one ``K`` with the terms of Eq. (63).

    Parameters
    ----------
    K : float
        Stiffness [N m / rad].
    Ta : float
        Motor torque [N m], > 0.
    mu, mode, geometry, r_obj, theta1_rule :
        See :class:`GraspPlane`.

    Returns
    -------
    StabilityRegion
    """
    return GraspPlane(mode, geometry, mu, r_obj, theta1_rule).region(K, Ta)


def classify_states(
    theta2: ArrayLike,
    p2: ArrayLike,
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    mode: str = "3-point",
    geometry: FingerGeometry | None = None,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
    n_steps: int = 2000,
) -> tuple[NDArray[np.int8], NDArray[np.float64]]:
    """Outcome of the self-adaptive motion from initial states (method b); see
    :meth:`GraspPlane.classify`.

    Parameters
    ----------
    theta2, p2 : array_like
        Initial states [rad], [length unit].
    K : float
        Stiffness [N m / rad].
    Ta : float
        Motor torque [N m], > 0.
    mu, mode, geometry, r_obj, theta1_rule :
        See :class:`GraspPlane`.
    n_steps : int
        Lattice steps of the motion across the ``theta2`` range.

    Returns
    -------
    outcome : ndarray of int8
    theta2_final : ndarray
    """
    K = float(_arr("K", K))
    Ta = float(_arr("Ta", Ta, positive=True))
    return GraspPlane(mode, geometry, mu, r_obj, theta1_rule).classify(theta2, p2, K / Ta, n_steps)


def in_stability_region(
    theta2: ArrayLike,
    p2: ArrayLike,
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    mode: str = "3-point",
    geometry: FingerGeometry | None = None,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
) -> NDArray[np.bool_]:
    """Whether states lie in the stability region (from the basins of method a).

    Parameters
    ----------
    theta2, p2 : array_like
        States [rad], [length unit].
    K : float
        Stiffness [N m / rad].
    Ta : float
        Motor torque [N m], > 0.
    mu, mode, geometry, r_obj, theta1_rule :
        See :class:`GraspPlane`.

    Returns
    -------
    ndarray of bool
    """
    K = float(_arr("K", K))
    Ta = float(_arr("Ta", Ta, positive=True))
    return GraspPlane(mode, geometry, mu, r_obj, theta1_rule).in_region(theta2, p2, K / Ta)

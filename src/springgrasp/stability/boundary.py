"""Method (a): the area of the stability region as a boundary integral (Eq. 63),
from the equilibrium curve and its crossings with the contact trajectories.

In the coordinates ``(theta2, C)`` the region is ``{lo(C) <= theta2 <= hi(C)}``
(the basin of each trajectory, see :mod:`springgrasp.stability`);
``dp2 = dC / (2 sqrt(L1^2 cos^2 theta2 + C))`` at fixed ``theta2`` so::

    S L2 = int dC [Phi(hi(C), C) - Phi(lo(C), C)],
    Phi(theta, C) = F(theta | L1^2 / (L1^2 + C)) / (2 sqrt(L1^2 + C))

with ``F`` the incomplete elliptic integral of the first kind.  This is
Green's theorem with the primitive ``Phi``: only the parts of the boundary on
the equilibrium curve and on ``p2 = L2`` contribute (``dC = 0`` on the
bounding trajectories and on ``C = 0``), exactly the pieces of Eq. (63).
``lo`` and ``hi`` come from the crossings of each trajectory with the
equilibrium curve (sign changes of ``h = A p2_C(theta2) - B`` between table
points); the ``C`` integral is Gauss-Legendre in ``sqrt(C)`` between the
critical values of ``C`` (tangencies, ends of the curve inside D, corners of D).

Everything is vectorised over ``K / Ta`` (and over planes of the same finger,
:func:`area_rows`), in blocks of neighbouring ``K``: the residual of a block
is evaluated only on the window of table columns where it can vanish inside
``0 <= p2 <= L2`` (:func:`_window`; elsewhere there is neither curve nor
crossing), the equilibrium curve of every ``K`` is clipped to D at
once, the crossings of all Gauss nodes with the curve are found from the
values ``v_j = C(theta2_j, e_j)`` of the curve at the table points (``h`` at
table point ``j`` has the sign of ``sign(A_j) (C - v_j)``), and ``h`` is
evaluated only at the two ends of the interval that holds a crossing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..equilibrium import _trajectory_invariant
from .plane import PlaneSetup, _traj, trajectory_ends
from .results import CurveSegments, StabilityRegion

__all__ = ["area", "area_rows", "in_region", "region", "curve_segments", "basins"]

_GL_CACHE: dict[int, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
_ROWS = 64  # rows (K values) evaluated together


def _gauss(n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    if n not in _GL_CACHE:
        _GL_CACHE[n] = np.polynomial.legendre.leggauss(n)
    return _GL_CACHE[n]


# --------------------------------------------------------------------------- stacked tables
@dataclass
class _Rows:
    """Tables of the planes and, per row, which plane and which ``K / Ta``.

    ``th``, ``cos``, ``ok``, ``A`` and ``B`` hold only the window of table
    columns ``j0 .. j0 + w - 1`` that can hold a zero of the residual for the
    rows' ``K / Ta`` (:func:`_window`); the ``*_full`` tables and ``k`` give
    any other column (the ends of the trajectories, :func:`_basins`).
    """

    th: NDArray[np.float64]      # (P, w) window of the theta2 table of each plane
    cos: NDArray[np.float64]     # (P, w) cos(theta2)
    ok: NDArray[np.bool_]        # (P, w)
    lo: NDArray[np.float64]      # (P,) theta_lo
    top: NDArray[np.float64]     # (P,) theta_top
    cmax: NDArray[np.float64]    # (P,) C_max
    L1: float
    L2: float
    pid: NDArray[np.intp]        # (R,) plane of each row
    A: NDArray[np.float64]       # (R, w)
    B: NDArray[np.float64]       # (R, w)
    j0: int                      # first table column of the window
    k: NDArray[np.float64]       # (R,) K / Ta of each row [1/rad]
    th_full: NDArray[np.float64]   # (P, n)
    cos_full: NDArray[np.float64]  # (P, n)
    A0: NDArray[np.float64]        # (P, n) residual coefficients, A = A0 + A1 k, B = B0 + B1 k
    A1: NDArray[np.float64]
    B0: NDArray[np.float64]
    B1: NDArray[np.float64]


def _candidates(R: _Rows) -> NDArray[np.bool_]:
    """``(R, w - 1)`` mask of the table intervals where the residual ``Q = A p2 - B``
    can vanish for some ``0 <= p2 <= L2`` (``Q`` is linear in ``p2``: it keeps
    one sign over ``[0, L2]`` at a table point when ``Q(0) = -B`` and ``Q(L2)``
    have that sign; NaN counts as a possible zero)."""
    q0 = -R.B
    q1 = R.L2 * R.A - R.B
    pos = (q0 > 0) & (q1 > 0)
    neg = (q0 < 0) & (q1 < 0)
    return ~((pos[:, :-1] & pos[:, 1:]) | (neg[:, :-1] & neg[:, 1:]))


def _window(A0, A1, B0, B1, L2: float, pid: NDArray[np.intp], k: NDArray[np.float64]) -> tuple[int, int]:
    """Table columns ``j0 .. j1`` that hold every candidate interval
    (:func:`_candidates`) of every row ``(plane pid[i], k[i])``.

    Outside the candidates the residual keeps one sign for all ``0 <= p2 <= L2``
    at both ends of an interval, so the interval holds neither a piece of the
    equilibrium curve in D (:func:`_curve` finds ``B < 0`` or ``L2 A - B < 0``
    times ``sign A`` at both ends) nor a crossing (:func:`_crossings`): the
    window gives the same pieces and crossings as the whole table.  Why: for a
    block of neighbouring ``K`` the curve in D spans a few hundred of the 1025
    table points, and the work per table point is most of the cost of the area.

    The window is found from the smallest and largest ``k`` of each plane only:
    ``B = B0 + B1 k`` and ``L2 A`` are monotone in ``k`` also in floating point
    (each rounding is monotone), so a point where ``B < 0`` and ``L2 A > B`` at
    both extreme ``k``, with the ranges not overlapping, has ``-B > 0`` and
    ``L2 A - B > 0`` at every ``k`` between (likewise for the other sign).
    """
    P, n = A0.shape
    kmin = np.full(P, np.inf)
    kmax = np.full(P, -np.inf)
    np.minimum.at(kmin, pid, k)
    np.maximum.at(kmax, pid, k)
    used = kmin <= kmax
    kk = np.stack([kmin, kmax], axis=1)[used][:, :, None]     # (P', 2, 1)
    with np.errstate(invalid="ignore", over="ignore"):
        A = A0[used][:, None, :] + A1[used][:, None, :] * kk  # the same arithmetic as _rows
        B = B0[used][:, None, :] + B1[used][:, None, :] * kk
        LA = L2 * A
    Bmin, Bmax = B.min(axis=1), B.max(axis=1)
    LAmin, LAmax = LA.min(axis=1), LA.max(axis=1)
    pos = (Bmax < 0) & (LAmin > Bmax)   # -B > 0 and L2 A - B > 0 for every k of the plane's rows
    neg = (Bmin > 0) & (LAmax < Bmin)
    cand = ~((pos[:, :-1] & pos[:, 1:]) | (neg[:, :-1] & neg[:, 1:]))
    cols = np.flatnonzero(cand.any(axis=0))
    if cols.size == 0:
        return 0, 1
    return int(cols[0]), int(cols[-1]) + 1


def _rows(planes: list[PlaneSetup], pid: NDArray[np.intp], k: NDArray[np.float64]) -> _Rows:
    tabs = [p.table for p in planes]
    th = np.stack([t.theta2 for t in tabs])
    A0 = np.stack([t.A0 for t in tabs])
    A1 = np.stack([t.A1 for t in tabs])
    B0 = np.stack([t.B0 for t in tabs])
    B1 = np.stack([t.B1 for t in tabs])
    cs = np.cos(th)
    p0 = planes[0]
    j0, j1 = _window(A0, A1, B0, B1, p0.L2, pid, k)
    w = slice(j0, j1 + 1)
    kk = k[:, None]
    if len(planes) == 1:
        A = A0[0, w] + A1[0, w] * kk
        B = B0[0, w] + B1[0, w] * kk
    else:
        A = A0[pid, w] + A1[pid, w] * kk
        B = B0[pid, w] + B1[pid, w] * kk

    def cut(M):
        return np.ascontiguousarray(M[:, w])  # contiguous for _take

    ok = np.stack([t.ok for t in tabs])
    return _Rows(cut(th), cut(cs), cut(ok), np.array([p.theta_lo for p in planes]),
                 np.array([p.theta_top for p in planes]), np.array([p.C_max for p in planes]), p0.L1, p0.L2, pid, A, B,
                 j0, k, th, cs, A0, A1, B0, B1)


def _ab(R: _Rows, row: NDArray[np.intp], j: NDArray[np.intp]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(A, B)`` of rows ``row`` at table columns ``j`` of the whole table (the
    same arithmetic as :func:`_rows`)."""
    f, kr = _flat(R.A0, R.pid[row], j), R.k[row]
    return R.A0.ravel()[f] + R.A1.ravel()[f] * kr, R.B0.ravel()[f] + R.B1.ravel()[f] * kr


def _flat(M: NDArray, row: NDArray[np.intp], col: NDArray[np.intp]) -> NDArray[np.intp]:
    """Index of ``M[row, col]`` in ``M.ravel()`` for a C-contiguous 2-D ``M``
    (``col`` itself when ``M`` has one row, the table of a single plane)."""
    return col if M.shape[0] == 1 else row * M.shape[1] + col


_FMAX = np.finfo(float).max


def _nan_to_num(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """``np.nan_to_num(x)`` of a float array (NaN to 0, infinities to the largest
    finite floats) with two ufuncs: the NumPy function's own checks cost more
    than the work on the few thousand nodes of a block."""
    return np.minimum(np.maximum(np.where(np.isnan(x), 0.0, x), -_FMAX), _FMAX)


def _take(M: NDArray, row: NDArray[np.intp], col: NDArray[np.intp]) -> NDArray:
    """``M[row, col]`` for a C-contiguous 2-D ``M``."""
    return M.ravel()[_flat(M, row, col)]


def _search_right(th: NDArray[np.float64], pid: NDArray[np.intp], x: NDArray[np.float64]) -> NDArray[np.intp]:
    """``searchsorted(th[pid], x, side="right")`` per element (binary search)."""
    n = th.shape[1]
    lo = np.zeros(x.shape, np.intp)
    hi = np.full(x.shape, n, np.intp)
    flat = th.ravel()
    base = pid * n
    while True:
        act = lo < hi
        if not act.any():
            return lo
        mid = (lo + hi) >> 1
        go = act & (flat[base + np.minimum(mid, n - 1)] <= x)
        lo = np.where(go, mid + 1, lo)
        hi = np.where(act & ~go, mid, hi)


def _interp(th: NDArray[np.float64], pid: NDArray[np.intp], F, x: NDArray[np.float64],
            j: NDArray[np.intp]) -> NDArray[np.float64]:
    """``np.interp(x, th[pid], F)`` with ``j = searchsorted(..., "right") - 1`` given
    (``x`` inside the table), the same arithmetic as NumPy's; ``F(j)`` gives the
    values at the table columns ``j`` (one per element; or ``(q, m)`` for ``q``
    functions at once)."""
    n = th.shape[1]
    jc = np.clip(j, 0, n - 2)
    x0 = _take(th, pid, jc)
    x1 = _take(th, pid, jc + 1)
    f0 = F(jc)
    f1 = F(jc + 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = (f1 - f0) / (x1 - x0)
        out = slope * (x - x0) + f0
        alt = slope * (x - x1) + f1
    out = np.where(np.isnan(out), alt, out)
    out = np.where(x == x0, f0, out)
    last = j >= n - 1
    out = np.where(last, F(np.full_like(j, n - 1)), out)
    return np.where(j < 0, F(np.zeros_like(j)), out)


# --------------------------------------------------------------------------- the curve in D
def _curve(R: _Rows) -> CurveSegments:
    """The equilibrium curve of every row inside D as clipped straight pieces.

    Inside each table interval ``A`` and ``B`` are interpolated linearly (they
    are smooth; ``e = B / A`` is not, near a pole); the constraints ``e >= 0``,
    ``e <= L2`` and ``C >= 0`` become ``s_A B >= 0``, ``s_A (L2 A - B) >= 0``
    and ``s_A (B + 2 L1 cos(theta2) A) >= 0`` (``s_A`` the sign of ``A``),
    linear in the interval's parameter, so the ends of the curve in D are
    located to second order.  An interval in which ``A`` changes sign holds a
    pole of ``e``: it is split there (two slots per interval).
    """
    A, B, L1, L2 = R.A, R.B, R.L1, R.L2
    nr, n = A.shape
    cs = R.cos[R.pid] if R.th.shape[0] > 1 else R.cos[0][None, :]
    okr = R.ok[R.pid] if R.th.shape[0] > 1 else R.ok[0][None, :]
    fin = okr & np.isfinite(A) & np.isfinite(B)
    both = fin[:, :-1] & fin[:, 1:]
    # intervals where the curve stays on one side of a constraint cannot hold a
    # piece in D; intervals with both ends inside every constraint (and no pole)
    # are whole pieces (s0 = 0, s1 = 1); only the others are clipped
    sA = np.sign(A)
    with np.errstate(invalid="ignore", over="ignore"):
        G1 = sA * B
        G2 = sA * (L2 * A - B)
        G3 = sA * (B + 2 * L1 * cs * A)
    out1, out2, out3 = G1 < 0, G2 < 0, G3 < 0
    inside = (G1 >= 0) & (G2 >= 0) & (G3 >= 0) & (sA != 0)
    same = (sA[:, :-1] * sA[:, 1:]) > 0
    never = same & ((out1[:, :-1] & out1[:, 1:]) | (out2[:, :-1] & out2[:, 1:]) | (out3[:, :-1] & out3[:, 1:]))
    full = both & same & inside[:, :-1] & inside[:, 1:]
    fr, fi = np.nonzero(full)
    row, i = np.nonzero(both & ~never & ~full)
    f = _flat(A, row, i)
    a0, a1 = A.ravel()[f], A.ravel()[f + 1]
    b0, b1 = B.ravel()[f], B.ravel()[f + 1]
    prow = R.pid[row]
    c0, c1 = _take(R.cos, prow, i), _take(R.cos, prow, i + 1)
    flip = a0 * a1 < 0
    with np.errstate(divide="ignore", invalid="ignore"):
        sp = np.where(flip, a0 / np.where(flip, a0 - a1, 1.0), 1.0)
    # two slots per interval (the second one only where a pole splits it)
    s0 = np.stack([np.zeros_like(sp), np.where(flip, sp, 2.0)], axis=-1)
    s1 = np.stack([np.where(flip, sp, 1.0), np.where(flip, 1.0, -1.0)], axis=-1)
    sg = np.stack([np.where(a0 != 0, np.sign(a0), np.sign(a1)), np.sign(a1)], axis=-1)
    A0, A1, B0, B1 = a0[:, None], a1[:, None], b0[:, None], b1[:, None]
    cos0, cos1 = c0[:, None], c1[:, None]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for g0, g1 in ((sg * B0, sg * B1),
                       (sg * (L2 * A0 - B0), sg * (L2 * A1 - B1)),
                       (sg * (B0 + 2 * L1 * cos0 * A0), sg * (B1 + 2 * L1 * cos1 * A1))):
            # feasible part of the linear g(s) = g0 + s (g1 - g0) >= 0 within [s0, s1]
            dg = g1 - g0
            root = np.where(dg != 0, -g0 / np.where(dg != 0, dg, 1.0), 0.0)
            nev = ((g0 < 0) & (g1 < 0)) | (sg == 0)
            s0 = np.where(nev, 2.0, np.where((dg > 0) & (g0 < 0), np.maximum(s0, root), s0))
            s1 = np.where(nev, -1.0, np.where((dg < 0) & (g1 < 0), np.minimum(s1, root), s1))
    # merge the whole pieces and the clipped ones in (row, interval, slot) order:
    # the key (row (n - 1) + interval) 2 + slot is unique; each list is sorted by
    # it, so the stable sort merges two runs
    keep = s1 > s0
    kc = (2 * (row * (n - 1) + i))[:, None] + np.arange(2)
    key = np.concatenate([2 * (fr * (n - 1) + fi), kc[keep]])
    o = np.argsort(key, kind="stable")
    idx = key[o]
    s0 = np.concatenate([np.zeros(fr.size), s0[keep]])[o]
    s1 = np.concatenate([np.ones(fr.size), s1[keep]])[o]
    row = idx // (2 * (n - 1))
    i = (idx // 2) % (n - 1)
    prow = R.pid[row]
    f = _flat(A, row, i)
    A0, A1 = A.ravel()[f], A.ravel()[f + 1]
    B0, B1 = B.ravel()[f], B.ravel()[f + 1]
    t0 = _take(R.th, prow, i)
    dt = _take(R.th, prow, i + 1) - t0
    ta, tb = t0 + s0 * dt, t0 + s1 * dt
    Aa, Ab = A0 + s0 * (A1 - A0), A0 + s1 * (A1 - A0)
    Ba, Bb = B0 + s0 * (B1 - B0), B0 + s1 * (B1 - B0)
    with np.errstate(divide="ignore", invalid="ignore"):
        # e clipped to [0, L2], NaN taken as 0 (fmax/fmin drop a NaN operand)
        ea = np.fmin(np.fmax(Ba / Aa, 0.0), L2)
        eb = np.fmin(np.fmax(Bb / Ab, 0.0), L2)
    Ca = np.maximum(_trajectory_invariant(ta, ea, L1), 0.0)
    Cb = np.maximum(_trajectory_invariant(tb, eb, L1), 0.0)
    open_a = s0 > 0
    open_b = s1 < 1
    if i.size:
        cont = (row[1:] == row[:-1]) & (i[1:] == i[:-1] + 1) & ~open_b[:-1] & ~open_a[1:]
        open_b[:-1] |= ~cont
        open_a[1:] |= ~cont
        open_a[0] = True
        open_b[-1] = True
    return CurveSegments(row, ta, tb, Ca, Cb, open_a, open_b)


def _critical_C(R: _Rows, cur: CurveSegments) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """Critical values of ``C`` of every row, sorted within each row: ``(row, C)``."""
    nr = R.A.shape[0]
    rows_all = np.arange(nr)
    cmax = R.cmax[R.pid]
    top = R.top[R.pid]
    parts_r = [rows_all, rows_all]
    parts_c = [np.zeros(nr), cmax]
    has_top = top < np.pi
    if has_top.any():
        parts_r.append(rows_all[has_top])
        parts_c.append(_trajectory_invariant(top, R.L2, R.L1)[has_top])
    parts_r += [cur.row[cur.open_a], cur.row[cur.open_b]]
    parts_c += [cur.C_a[cur.open_a], cur.C_b[cur.open_b]]
    if cur.row.size > 1:
        # local extrema of C along the curve (tangencies), refined by a parabola
        d = cur.C_b - cur.C_a
        jj = np.flatnonzero(~cur.open_b[:-1] & (d[:-1] * d[1:] <= 0))
        if jj.size:
            x0, x1, x2 = cur.theta_a[jj], cur.theta_b[jj], cur.theta_b[jj + 1]
            y0, y1, y2 = cur.C_a[jj], cur.C_b[jj], cur.C_b[jj + 1]
            val = y1.copy()
            den = (x0 - x1) * (x0 - x2) * (x1 - x2)
            with np.errstate(divide="ignore", invalid="ignore"):
                # the interpolating parabola in coordinates centred on x1
                u0, u2 = x0 - x1, x2 - x1
                d0, d2 = (y0 - y1) / u0, (y2 - y1) / u2
                c2 = (d2 - d0) / (u2 - u0)
                c1 = d0 - c2 * u0
                xv = -c1 / (2 * c2)
                yv = y1 + c1 * xv + c2 * xv * xv
            good = (den != 0) & (c2 != 0) & np.isfinite(yv) & (u0 <= xv) & (xv <= u2)
            val = np.where(good, yv, val)
            parts_r.append(cur.row[jj])
            parts_c.append(val)
    r = np.concatenate(parts_r)
    c = np.concatenate(parts_c)
    c = np.clip(c, 0.0, cmax[r])
    o = np.lexsort((c, r))
    r, c = r[o], c[o]
    keep = np.ones(c.size, bool)
    keep[1:] = (r[1:] != r[:-1]) | (np.diff(c) > 1e-9 * np.maximum(1.0, cmax[r[1:]]))
    return r[keep], c[keep]


# --------------------------------------------------------------------------- basins
def _basins(R: _Rows, row: NDArray[np.intp], C: NDArray[np.float64]):
    """``(lo, hi, nonempty)`` of the basins of the trajectories ``C > 0`` (one per
    node, ``row`` its row).

    The crossings of trajectory ``C`` with the equilibrium curve are the sign
    changes of the smooth residual ``h = A p2_C(theta2) - B`` along the
    trajectory, located on the table (linear interpolation of ``h`` between
    table points).  Working with ``h`` rather than ``e = B / A`` also catches
    the near-vertical branches where ``A`` and ``B`` vanish close together
    (at a K where ``T1 = T2`` where ``G = 0``, every ``p2`` is an equilibrium
    at that ``theta2``)."""
    L1, L2 = R.L1, R.L2
    th, cs = R.th_full, R.cos_full  # table columns of the whole table below
    n = th.shape[1]
    pid = R.pid[row]
    lo_th, top = R.lo[pid], R.top[pid]
    # ends of the trajectories in D
    thL = lo_th
    pL = _traj(L1 * np.cos(thL), C)
    cosR = (C - L2 * L2) / (2.0 * L1 * L2)
    thR_tip = np.where(cosR >= -1.0, np.arccos(np.clip(cosR, -1.0, 1.0)), np.pi)
    tip = thR_tip <= top
    thR = np.where(tip, thR_tip, top)
    pR = np.where(tip, L2, _traj(L1 * np.cos(thR), C))
    A_0, B_0 = _ab(R, row, np.zeros_like(row))
    hL = A_0 * pL - B_0
    if th.shape[0] == 1:  # one plane: NumPy's search (the same indices as _search_right)
        jR = np.searchsorted(th[0], thR, side="right") - 1
    else:
        jR = _search_right(th, pid, thR) - 1
    AR, BR = _interp(th, pid, lambda j: np.stack(_ab(R, row, j)), thR, jR)  # both at once, (2, m)
    hR = AR * pR - BR
    kR = np.clip(jR, 0, n - 1)
    thk = _take(th, pid, kR)
    pk = _traj(L1 * _take(cs, pid, kR), C)
    A_k, B_k = _ab(R, row, kR)
    hk = _nan_to_num(A_k * pk - B_k)
    first, last, any_full = _crossings(R, row, C, kR - R.j0)  # on the window of R
    first, last = first + R.j0, last + R.j0

    def root(j):
        jc = np.clip(j, 0, n - 2)
        pa = _traj(L1 * _take(cs, pid, jc), C)
        pb = _traj(L1 * _take(cs, pid, jc + 1), C)
        Aa, Ba = _ab(R, row, jc)
        Ab, Bb = _ab(R, row, jc + 1)
        a0 = _nan_to_num(pa * Aa - Ba)
        a1 = _nan_to_num(pb * Ab - Bb)
        den = a0 - a1
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = np.where(den != 0, a0 / np.where(den != 0, den, 1.0), 0.5)
        t0 = _take(th, pid, jc)
        return t0 + np.clip(frac, 0.0, 1.0) * (_take(th, pid, jc + 1) - t0)

    last_part = (hk * hR <= 0.0) & (thR > thk)
    has = any_full | last_part
    den = hk - hR
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(den != 0, hk / np.where(den != 0, den, 1.0), 0.5)
    z_part = thk + np.clip(frac, 0.0, 1.0) * (thR - thk)
    z1 = np.where(any_full, root(first), z_part)
    z2 = np.where(last_part, z_part, root(last))
    lo = np.where(hL < 0, thL, z1)
    hi = np.where(hR > 0, thR, z2)
    ne = has & (hi > lo)
    return lo, hi, ne


def _crossings(R: _Rows, row: NDArray[np.intp], C: NDArray[np.float64], kR: NDArray[np.intp]):
    """First and last table interval ``j < kR`` in which ``h`` changes sign along
    the trajectory ``C`` of each node, and whether there is one.

    At table point ``j`` the trajectory's height ``p2_C`` is increasing in
    ``C`` and ``h_j = A_j (p2_C - e_j)``, so ``sign h_j = s_j sign(C - v_j)``
    with ``v_j = C(theta2_j, e_j)`` (``-inf`` where ``e_j`` lies below every
    trajectory) and ``s_j = sign A_j`` (``-sign B_j`` where ``A_j = 0``; 0 where
    the residual is undefined, counted as a change as the table search does).
    An interval holds a sign change for ``C`` in one range (``s`` equal at both
    ends) or outside one (``s`` opposite, at a pole of ``e``).
    """
    A, B, L1, L2 = R.A, R.B, R.L1, R.L2
    nr, n = A.shape
    cand = _candidates(R)
    cr, cj = np.nonzero(cand)
    cp = R.pid[cr]

    def point(j):
        f = _flat(A, cr, j)
        a, b = A.ravel()[f], B.ravel()[f]
        c = _take(R.cos, cp, j)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            e = b / a
            v = e * e + 2 * L1 * e * c
            below = ~(e >= -L1 * c)
        v = np.where(below | (a == 0), -np.inf, v)
        sv = np.where(a != 0, np.sign(a), -np.sign(b))
        sv = np.where(np.isfinite(a) & np.isfinite(b), sv, 0.0)  # finite a, b: sv is -1, 0 or 1
        return v, sv

    va, sa = point(cj)
    vb, sb = point(cj + 1)
    vmin, vmax = np.minimum(va, vb), np.maximum(va, vb)
    always = (sa == 0) | (sb == 0)
    same = (sa == sb) & ~always
    opp = ~same & ~always
    inf = np.inf
    cmax = R.cmax[cp]
    # entries (row, j, lo, hi): C in [lo, hi] changes the sign of h in interval j;
    # up to two per interval (e1: in a range, e2: beyond a pole's range), in
    # (row, j, e1 before e2) order: the few e2 entries are inserted after the e1
    # entry of their interval (the candidates are in (row, j) order already)
    e1 = always | (same & (vmax >= 0) & (vmin <= cmax)) | (opp & (vmin >= 0))
    e2 = opp & (vmax <= cmax)
    lo1 = np.where(always, -inf, np.where(same, vmin, -inf))
    hi1 = np.where(always, inf, np.where(same, vmax, vmin))
    flat = cr * n + cj
    ins = np.searchsorted(flat[e1], flat[e2], side="right")

    def entries(x1, x2):
        return np.insert(x1[e1], ins, x2[e2]) if ins.size else x1[e1]

    er, ej = entries(cr, cr), entries(cj, cj)
    elo, ehi = entries(lo1, vmax), entries(hi1, np.full(cr.size, inf))
    isr = entries(same, np.zeros(cr.size, bool))
    va_e, vb_e = entries(va, vmax), entries(vb, vmax)
    m = C.size
    first = np.zeros(m, np.intp)
    last = np.zeros(m, np.intp)
    anyh = np.zeros(m, bool)
    if er.size == 0 or m == 0:
        return first, last, anyh
    # runs of consecutive intervals along which v is monotone: their ranges of C
    # tile the run's range, so a trajectory crosses a run at most once
    inc = isr & (vb_e > va_e)
    dec = isr & (vb_e < va_e)
    mono = inc | dec
    brk = np.ones(er.size, bool)
    brk[1:] = ~((er[1:] == er[:-1]) & (ej[1:] == ej[:-1] + 1) & mono[1:] & mono[:-1] & (inc[1:] == inc[:-1]))
    rs_ = np.flatnonzero(brk)
    re_ = np.concatenate([rs_[1:], [er.size]]) - 1
    run_lo = np.minimum.reduceat(elo, rs_)
    run_hi = np.maximum.reduceat(ehi, rs_)
    run_row = er[rs_]
    run_dec = dec[rs_]
    key = np.where(dec, -va_e, va_e)
    cnt = np.bincount(run_row, minlength=nr)
    emax = int(cnt.max())
    start = np.concatenate([[0], np.cumsum(cnt)[:-1]])
    slot = np.arange(rs_.size) - start[run_row]
    RUN = np.full((nr, emax), -1, np.intp)
    RUN[run_row, slot] = np.arange(rs_.size)
    cand_runs = RUN[row]                                  # (m, emax)
    valid = cand_runs >= 0
    rc = np.where(valid, cand_runs, 0)
    hit = valid & (run_lo[rc] <= C[:, None]) & (C[:, None] <= run_hi[rc])
    hn, hr = np.nonzero(hit)
    rid = rc[hn, hr]
    # position inside the run: entries e_s .. e_t, count the keys <= C' after e_s
    lo_ = rs_[rid] + 1
    hi_ = re_[rid] + 1
    cq = np.where(run_dec[rid], -C[hn], C[hn])
    a, b = lo_.copy(), hi_.copy()
    while True:
        act = a < b
        if not act.any():
            break
        mid = (a + b) >> 1
        go = act & (key[np.minimum(mid, key.size - 1)] <= cq)
        a = np.where(go, mid + 1, a)
        b = np.where(act & ~go, mid, b)
    jstar = ej[a - 1]
    ok = jstar < kR[hn]
    # the hits of a node are in run order (nonzero is row-major) and the runs of
    # a row in table order, so jstar increases along a node's hits: its first
    # and last crossing are the first and last hit kept
    hk, jk = hn[ok], jstar[ok]
    if hk.size:
        new_node = np.ones(hk.size, bool)
        new_node[1:] = hk[1:] != hk[:-1]
        end_node = np.ones(hk.size, bool)
        end_node[:-1] = new_node[1:]
        first[hk[new_node]] = jk[new_node]
        last[hk[end_node]] = jk[end_node]
        anyh[hk] = True
    return first, last, anyh


def _carlson_rf(x: NDArray[np.float64], y: NDArray[np.float64], z: NDArray[np.float64]) -> NDArray[np.float64]:
    """Carlson's symmetric elliptic integral ``R_F(x, y, z)`` (duplication theorem,
    B. C. Carlson, Numer. Algorithms 10 (1995) 13-26), to rounding error."""
    x, y, z = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), np.asarray(z, float))
    x, y, z = x.copy(), y.copy(), z.copy()
    for it in range(64):
        if it >= 6:
            A = (x + y + z) / 3.0
            r = float(np.max(np.maximum(np.abs(A - x), np.maximum(np.abs(A - y), np.abs(A - z))) / A)) if A.size else 0.0
            if r < 1.5e-3:  # truncation error of the series below < r^6 / 4 ~ 3e-18
                break
        sx, sy, sz = np.sqrt(x), np.sqrt(y), np.sqrt(z)
        lam = sx * (sy + sz) + sy * sz
        x, y, z = 0.25 * (x + lam), 0.25 * (y + lam), 0.25 * (z + lam)
    A = (x + y + z) / 3.0
    X, Y = (A - x) / A, (A - y) / A
    Z = -(X + Y)
    E2 = X * Y - Z * Z
    E3 = X * Y * Z
    return (1.0 - E2 / 10.0 + E3 / 14.0 + E2 * E2 / 24.0 - 3.0 * E2 * E3 / 44.0) / np.sqrt(A)


def _ellip_f(phi: NDArray[np.float64], m: NDArray[np.float64]) -> NDArray[np.float64]:
    """Incomplete elliptic integral of the first kind ``F(phi | m)`` for
    ``0 <= phi <= pi``, ``0 <= m < 1``:
    ``F = sin(phi) R_F(cos^2 phi, 1 - m sin^2 phi, 1)`` on ``[0, pi/2]`` and
    ``F(phi) = 2 K(m) - F(pi - phi)`` beyond (``K(m) = R_F(0, 1 - m, 1)``)."""
    phi, m = np.broadcast_arrays(phi, m)
    up = phi > 0.5 * np.pi
    ph = np.where(up, np.pi - phi, phi)
    s, c = np.sin(ph), np.cos(ph)
    F = s * _carlson_rf(c * c, 1.0 - m * s * s, np.ones_like(s))
    if up.any():
        K = _carlson_rf(np.zeros(int(up.sum())), 1.0 - m[up], np.ones(int(up.sum())))
        F = F.copy()
        F[up] = 2.0 * K - F[up]
    return F


def _phi(L1: float, theta: NDArray[np.float64], C: NDArray[np.float64]) -> NDArray[np.float64]:
    """Primitive ``Phi(theta, C) = int_0^theta dtheta' / (2 sqrt(L1^2 cos^2 + C))``."""
    s = L1**2 + C
    m = np.minimum(L1**2 / s, 1.0 - 2.0**-52)  # m = 1 only for C = 0 (log singularity at pi/2)
    return _ellip_f(theta, m) / (2.0 * np.sqrt(s))


# --------------------------------------------------------------------------- areas
def area_rows(planes: list[PlaneSetup], pid: NDArray[np.intp], k: NDArray[np.float64],
              n_gauss: int = 24) -> NDArray[np.float64]:
    """``S`` [rad] of rows ``(planes[pid[i]], k[i])``, all at once (trusted input).

    The planes must be of one finger (same ``L1``, ``L2``) and have tables of
    the same length.

    Parameters
    ----------
    planes : list of PlaneSetup
        The grasp-state planes of one finger.
    pid : ndarray of int
        Index into ``planes`` of each row.
    k : ndarray of float
        ``K / Ta`` of each row [1/rad].
    n_gauss : int, default 24
        Gauss-Legendre nodes per interval of ``sqrt(C)``.

    Returns
    -------
    ndarray
        The area ``S`` of each row [rad].
    """
    if k.size == 0:
        return np.empty(0)
    R = _rows(planes, pid, k)
    cur = _curve(R)
    cr, cc = _critical_C(R, cur)
    u_ = np.sqrt(cc)
    same = cr[1:] == cr[:-1]
    a, b, ir = u_[:-1][same], u_[1:][same], cr[1:][same]
    xg, wg = _gauss(n_gauss)
    half = 0.5 * (b - a)
    u = ((0.5 * (a + b))[:, None] + half[:, None] * xg[None, :]).ravel()
    w = (half[:, None] * wg[None, :]).ravel()
    nrow = np.repeat(ir, n_gauss)
    C = u * u
    lo, hi, ne = _basins(R, nrow, C)
    # Green: S L2 = int dC [Phi(hi) - Phi(lo)]
    contrib = np.zeros(C.size)
    i = np.flatnonzero(ne)
    if i.size:
        # Phi(0, C) = 0: only the basins that start inside the plane need the lower term
        both_ = np.concatenate([hi[i], lo[i]])
        Cb = np.concatenate([C[i], C[i]])
        nz = both_ != 0.0
        ph = np.zeros(both_.size)
        ph[nz] = _phi(R.L1, both_[nz], Cb[nz])
        contrib[i] = ph[:i.size] - ph[i.size:]
    return np.bincount(nrow, weights=w * 2.0 * u * contrib, minlength=k.size) / R.L2


def _constant(plane: PlaneSetup) -> bool:
    return not (np.any(plane.table.A1) or np.any(plane.table.B1))


def area(plane: PlaneSetup, k: NDArray[np.float64], n_gauss: int = 24) -> NDArray[np.float64]:
    """Area ``S`` by method (a), the boundary integral [rad] (trusted input).

    Parameters
    ----------
    plane : PlaneSetup
    k : ndarray
        ``K / Ta`` [1/rad]; any shape.
    n_gauss : int
        Gauss-Legendre nodes in ``sqrt(C)`` per interval between critical
        values of ``C``.
    """
    k = np.asarray(k, dtype=float)
    out = np.empty(k.shape)
    if k.size > 1 and _constant(plane):
        # the residual does not depend on K (5-point grasp, Eq. 15): one evaluation
        out[...] = float(area_rows([plane], np.zeros(1, np.intp), k.ravel()[:1], n_gauss)[0])
        return out
    flat = k.ravel()
    res = np.empty(flat.size)
    for a in range(0, flat.size, _ROWS):  # blocks of rows that stay in the cache
        kk = flat[a:a + _ROWS]
        res[a:a + kk.size] = area_rows([plane], np.zeros(kk.size, np.intp), kk, n_gauss)
    out.ravel()[:] = res
    return out


def curve_segments(plane: PlaneSetup, k: NDArray[np.float64]) -> CurveSegments:
    """The equilibrium curve inside D for every ``K / Ta`` in ``k`` (trusted input).

    Parameters
    ----------
    plane : PlaneSetup
        The grasp-state plane.
    k : ndarray of float
        ``K / Ta`` values [1/rad].

    Returns
    -------
    CurveSegments
    """
    k = np.atleast_1d(np.asarray(k, dtype=float))
    return _curve(_rows([plane], np.zeros(k.size, np.intp), k))


def basins(plane: PlaneSetup, k: float, C: NDArray[np.float64]):
    """``(lo, hi, nonempty)`` of the basins of the trajectories ``C`` at one
    ``K / Ta`` (trusted input; see :func:`_basins`).

    Parameters
    ----------
    plane : PlaneSetup
        The grasp-state plane.
    k : float
        ``K / Ta`` [1/rad].
    C : ndarray of float
        Invariants of the motion (Eq. 18) [L^2].

    Returns
    -------
    (ndarray, ndarray, ndarray)
        ``theta2`` bounds [rad] of each basin and whether it is nonempty, shaped as ``C``.
    """
    C = np.asarray(C, dtype=float)
    R = _rows([plane], np.zeros(1, np.intp), np.array([float(k)]))
    cf = C.ravel()
    lo, hi, ne = _basins(R, np.zeros(cf.size, np.intp), cf)
    return lo.reshape(C.shape), hi.reshape(C.shape), ne.reshape(C.shape)


def in_region(plane: PlaneSetup, t: NDArray[np.float64], p: NDArray[np.float64], k: float) -> NDArray[np.bool_]:
    """Membership of states in the stability region from the basins of method (a)
    (no motion is simulated; trusted input).

    Parameters
    ----------
    plane : PlaneSetup
    t, p : ndarray
        States [rad], [L], broadcast together.
    k : float
        ``K / Ta`` [1/rad].
    """
    C = _trajectory_invariant(t, p, plane.L1)  # Eq. 18
    inD = (t >= plane.theta_lo) & (t <= plane.theta_top) & (p >= 0) & (p <= plane.L2) & (C > 0)
    lo, hi, ne = basins(plane, k, np.where(inD, C, 1.0))
    return inD & ne & (t >= lo) & (t <= hi)


def region(plane: PlaneSetup, K: float, Ta: float = 1.0) -> StabilityRegion:
    """The stability region at ``K`` with its Eq. (63) decomposition (trusted input).

    Parameters
    ----------
    plane : PlaneSetup
    K : float
        Stiffness [N m/rad].
    Ta : float
        Motor torque [N m], > 0.
    """
    k = K / Ta
    area_ = float(area(plane, np.array(k))[()])
    R = _rows([plane], np.zeros(1, np.intp), np.array([k]))
    cur = _curve(R)
    A, B = R.A0[0] + R.A1[0] * k, R.B0[0] + R.B1[0] * k  # the whole table (R holds a window)
    th = plane.table.theta2
    with np.errstate(divide="ignore", invalid="ignore"):
        e = B / A
    nan4 = (np.nan,) * 4

    def ne_of(Cv):
        return _basins(R, np.zeros(Cv.size, np.intp), Cv)[2]

    # C_star: largest C with a non-empty basin (scan, then a 1024-ary search to 2^-60 of the scan step)
    Cs = np.linspace(0.0, plane.C_max, 801)[1:]
    ne = ne_of(Cs)
    if not ne.any():
        return StabilityRegion(plane.grasp_type, K, Ta, area_, np.nan, "empty", np.nan, np.nan, np.nan, np.nan, nan4,
                               np.nan)
    j = int(np.flatnonzero(ne)[-1])
    lo_c = Cs[j]
    hi_c = Cs[j + 1] if j + 1 < Cs.size else plane.C_max
    for _ in range(6):
        mids = lo_c + (hi_c - lo_c) * np.arange(1, 1024) / 1024.0
        nm = ne_of(mids)
        jj = np.flatnonzero(nm)
        # the largest mid with a basin whose next mid has none (monotone in practice)
        if jj.size:
            lo_c_new = mids[jj[-1]]
            hi_c = mids[jj[-1] + 1] if jj[-1] + 1 < mids.size else hi_c
            lo_c = lo_c_new
        else:
            hi_c = mids[0]
    C_star = lo_c
    lo, hi, _ = _basins(R, np.zeros(1, np.intp), np.array([C_star]))
    theta_i2 = float(lo[0])
    _, _, thR, _, tip = trajectory_ends(plane, np.array([C_star]))
    theta_i3 = float(thR[0]) if tip[0] else np.nan
    # theta_i1: start of the piece of the curve on which theta_i2 lies
    ta, tb, open_a = cur.theta_a, cur.theta_b, cur.open_a
    js = int(np.clip(np.searchsorted(tb, theta_i2), 0, ta.size - 1))
    while js > 0 and not open_a[js]:
        js -= 1
    theta_i1 = float(ta[js])
    p_i = float(np.interp(theta_i2, th, e))
    # kind: truncated if the curve exceeds L2 between theta_i2 and theta_i3
    t_end = theta_i3 if np.isfinite(theta_i3) else plane.theta_top
    between = (th > theta_i2) & (th < t_end) & plane.table.ok
    with np.errstate(invalid="ignore"):
        exceeds = bool(np.any(between & ((e > plane.L2) | (A * plane.L2 - B < 0) & (e < 0))))
    kind = "truncated" if exceeds else "tangent"
    if kind == "tangent":
        # refine the tangency (C stationary along e) on a fine local grid of exact values
        dth = th[1] - th[0]
        loc = np.linspace(max(theta_i2 - 3 * dth, th[0]), min(theta_i2 + 3 * dth, th[-1]), 241)
        co = plane.coefficients(loc)
        with np.errstate(divide="ignore", invalid="ignore"):
            el = (co.B0 + co.B1 * k) / (co.A0 + co.A1 * k)
            Cl = _trajectory_invariant(loc, el, plane.L1)
        okl = np.isfinite(Cl) & (el >= 0) & (el <= plane.L2)
        if okl.any():
            jm = int(np.nanargmax(np.where(okl, Cl, -np.inf)))
            if 0 < jm < loc.size - 1:
                theta_i2, p_i, C_star = float(loc[jm]), float(el[jm]), float(Cl[jm])
                _, _, thR, _, tip = trajectory_ends(plane, np.array([C_star]))
                theta_i3 = float(thR[0]) if tip[0] else np.nan
                t_end = theta_i3 if np.isfinite(theta_i3) else plane.theta_top
    # Eq. (63) terms
    L1, L2 = plane.L1, plane.L2
    tt = np.linspace(theta_i1, theta_i2, 2001)
    t1 = float(np.trapezoid(np.clip(np.interp(tt, th, e), 0.0, L2), tt)) / L2  # Eq. 63, 1st term (f = e, Eq. 65)
    tg = np.linspace(theta_i2, t_end, 2001)
    # Eq. 63, 2nd term (g, Eq. 64, p_i = e(theta_i2))
    t2 = float(np.trapezoid(np.minimum(_traj(L1 * np.cos(tg), np.full_like(tg, C_star)), L2), tg)) / L2
    t3 = float(plane.theta_top - theta_i3) if np.isfinite(theta_i3) else 0.0  # Eq. 63, 3rd term (integrand 1)
    a0 = max(np.pi / 2, plane.theta_lo)
    if plane.theta_top > a0:
        t0 = np.linspace(a0, plane.theta_top, 2001)
        t4 = float(np.trapezoid(np.minimum(-2 * L1 * np.cos(t0), L2), t0)) / L2  # Eq. 63, last term (C = 0 trajectory)
    else:
        t4 = 0.0
    terms = (t1, t2, t3, t4)
    a63 = t1 + t2 + t3 - t4
    if abs(a63 - area_) > max(2e-3 * area_, 1e-4):
        kind = "other"  # not the single-hump region of Eq. (63), e.g. a pocket that slides off the tip
    return StabilityRegion(plane.grasp_type, K, Ta, area_, C_star, kind, theta_i1, theta_i2, theta_i3, p_i, terms, a63)

"""Method (b): classify initial states by following the self-adaptive motion.

Every state moves along its contact trajectory in steps of a ``theta2``
lattice, in the direction given by the sign of the equilibrium residual, until
the sign changes (an equilibrium is reached) or it leaves the domain.  It uses
neither the equilibrium curve nor its crossings with the trajectories (it
imports nothing from :mod:`springgrasp.stability.boundary`, tested), so its
agreement with method (a) is a cross-check.

:func:`walk` is the one lattice walker of the library: the paper's metric
(:func:`area_grid`, through its exact shortcut :func:`_walk_paper`), the
Coulomb-aware metric (:func:`area_grid_coulomb`) and the analytic curves of
the simulated-area comparison (:func:`coulomb_motion`, called by
:func:`springgrasp.sim.analytic.coulomb_outcomes`) all end a motion with it.  It
takes a *family of trajectories* ``C_r(theta2, p2) = p2^2 + 2 L1 p2 cos
theta2 - 2 L1 r sin theta2 = const`` (``r = 0``: Eq. 18; ``r = r_obj``: the
distal phalanx sliding on a fixed cylinder), a *rule* for the direction
(``metric="paper"``: the friction of Eq. 2 as printed; ``"coulomb"``: the book's rule
(C1)), the optional release test (C3) and a tip rule.  The Coulomb rule is
stated once, in the book's simulation chapter, (C1)-(C4).

Direction: ``Q > 0`` (``F1 > 0`` for the 3-point grasp) closes the proximal
phalanx, the contact point moves towards the joint, ``theta2`` and ``p2``
decrease along a fixed-contact trajectory; ``Q < 0`` opens it (see
:mod:`springgrasp.stability`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..equilibrium import ResidualCoefficients, _residual_coefficients, _trajectory_invariant
from .plane import STABILITY_GRASP_TYPES, PlaneSetup, _traj
from .results import BASE, LIMIT_HIGH, LIMIT_LOW, OUTSIDE, RELEASE, SINGULAR, STABLE, STUCK, TIP

__all__ = ["Lattice", "walk", "classify", "area_grid", "coulomb_lattice", "coulomb_motion", "area_grid_coulomb",
           "TIP_RULES", "TRAJECTORIES", "COULOMB_GRASP_TYPES"]

#: Tip rules of :func:`walk`.
TIP_RULES = ("sign", "eject")
#: Contact trajectories of the Coulomb-aware motion: the distal phalanx sliding
#: on the fixed cylinder of radius ``r_obj`` (C2), or the contact point fixed in
#: space (Eq. 18).
TRAJECTORIES = ("cylinder", "fixed_point")
#: Planes of the Coulomb-aware motion (those with a residual that depends on the friction's sign).
COULOMB_GRASP_TYPES = tuple(t for t in STABILITY_GRASP_TYPES if t != "5-point")


@dataclass(frozen=True)
class Lattice:
    """Residual tabulated on a ``theta2`` lattice for one or more rows (``K``).

    Attributes
    ----------
    theta2 : ndarray (n,)
        Equidistant lattice [rad].
    A, B : ndarray (rows, n)
        Residual ``Q = A p2 - B`` per unit ``Ta`` with the friction of the
        closing motion (``+mu``).
    A_open, B_open : ndarray (rows, n) or None
        The same with ``-mu`` (``"coulomb"`` rule only).
    F2 : ndarray (rows, n) or None
        A function with the sign of the distal contact force (release test).
    cache : dict
        The search tables :func:`_walk_fast` derives from these (built once per lattice).
    """

    theta2: NDArray[np.float64]
    A: NDArray[np.float64]
    B: NDArray[np.float64]
    A_open: NDArray[np.float64] | None = None
    B_open: NDArray[np.float64] | None = None
    F2: NDArray[np.float64] | None = None
    cache: dict = field(default_factory=dict, compare=False, repr=False)


def _height(L1: float, cos_t: NDArray, sin_t: NDArray | None, C: NDArray, r: float) -> NDArray:
    """``p2`` of the trajectory ``C_r`` at lattice columns [L]."""
    with np.errstate(invalid="ignore"):  # NaN past the fold of a C_r trajectory
        if r == 0.0:
            return _traj(L1 * cos_t, C)
        return _traj(L1 * cos_t, C + 2.0 * L1 * r * sin_t)


def walk(lat: Lattice, L1: float, L2: float, row: NDArray[np.intp], theta0: NDArray[np.float64],
         C: NDArray[np.float64], sgn: NDArray[np.float64], *, r_obj: float = 0.0, release: bool = False,
         metric: str = "paper", tip: str = "sign") -> tuple[NDArray[np.int8], NDArray[np.float64]]:
    """Walk states along their trajectories on the lattice (trusted input).

    Parameters
    ----------
    lat : Lattice
    L1, L2 : float
        Phalanx lengths [L].
    row : ndarray of int
        Row of ``lat`` (the ``K``) of each state.
    theta0 : ndarray
        Initial ``theta2`` [rad].
    C : ndarray
        Trajectory invariant ``C_r`` of each state [L^2].
    sgn : ndarray
        Direction: +1 closes (``theta2`` decreases on the lattice), -1 opens.
        With ``metric="coulomb"`` the residual of the direction of motion is
        used (``+mu`` closing, ``-mu`` opening).
    r_obj : float
        Radius of the cylinder the contact slides on, the trajectory family
        ``C_r`` [L] (0: the contact point fixed in space, Eq. 18).
    release : bool
        End a walk where ``F2 <= 0`` or not finite (outcome :data:`RELEASE`).
    metric : {"paper", "coulomb"}
        Which residual decides the end of a closing or opening walk.
    tip : {"sign", "eject"}
        A walk that reaches the tip (``p2 = L2``) ends stable if the residual
        has changed sign by the tip (``"sign"``, the paper's plane: the
        equilibrium lies on the phalanx) or is ejected in any case
        (``"eject"``: the contact left the phalanx).

    Returns
    -------
    outcome : ndarray of int8
        :data:`STABLE`, :data:`TIP`, :data:`BASE`, :data:`LIMIT_LOW`,
        :data:`LIMIT_HIGH`, :data:`RELEASE` or :data:`SINGULAR`.
    theta2_final : ndarray
        Where the walk ended [rad].

    Notes
    -----
    Each walk visits the lattice points beyond ``theta0`` one after the other
    (blocks of points are evaluated at once; the first end in a block
    counts).  At each point, in this order: beyond the lattice (joint limit),
    past the tip (``p2 > L2``, located exactly on the trajectory: stable if
    the residual changes sign by the tip, else ejection), at the joint
    (``p2 <= 0``, or no real ``p2``: past the fold of a ``C_r`` trajectory),
    released (``F2 <= 0``), residual not finite (singular),
    sign change of the residual (stable).
    """
    r, rule = r_obj, metric
    th = lat.theta2
    n_last = th.size - 1
    h = (th[-1] - th[0]) / n_last
    cos_l = np.cos(th)
    sin_l = np.sin(th) if r != 0.0 else None
    m_all = theta0.size
    outcome = np.full(m_all, OUTSIDE, dtype=np.int8)
    final = np.full(m_all, np.nan)
    step = np.where(sgn > 0, -1, 1)
    pos = (theta0 - th[0]) / h
    j = np.where(step > 0, np.floor(pos).astype(np.intp) + 1, np.ceil(pos).astype(np.intp) - 1)
    idx = np.arange(m_all)
    Cc = C.copy()
    rows = row.copy()
    sg = sgn.copy()
    nl = th.size
    Aflat, Bflat = lat.A.ravel(), lat.B.ravel()
    if rule == "coulomb" and lat.A_open is not None:
        Aoflat, Boflat = lat.A_open.ravel(), lat.B_open.ravel()
    F2flat = lat.F2.ravel() if (release and lat.F2 is not None) else None
    m = 8
    while idx.size:
        offs = np.arange(m)
        J = j[:, None] + step[:, None] * offs[None, :]
        hi_lim = J > n_last
        lo_lim = J < 0
        Jc = np.clip(J, 0, n_last)
        flat = rows[:, None] * nl + Jc
        pj = _height(L1, cos_l[Jc], None if sin_l is None else sin_l[Jc], Cc[:, None], r)
        lim = hi_lim | lo_lim
        over = ~lim & (step[:, None] > 0) & (pj > L2)
        base = ~lim & ~(pj > 0)  # at the joint O2, or past the fold of a C_r trajectory (no real p2)
        if rule == "coulomb" and lat.A_open is not None:
            closing = (sg > 0)[:, None]
            Aj = np.where(closing, Aflat[flat], Aoflat[flat])
            Bj = np.where(closing, Bflat[flat], Boflat[flat])
        else:
            Aj, Bj = Aflat[flat], Bflat[flat]
        Qj = Aj * pj - Bj
        sing = ~lim & ~np.isfinite(Qj)
        flip = ~lim & (Qj * sg[:, None] <= 0)
        term = lim | over | base | flip | sing
        rel = None
        if F2flat is not None:
            rel = ~lim & ~(F2flat[flat] > 0)
            term |= rel
        anyt = term.any(axis=1)
        f = np.argmax(term, axis=1)
        ii = np.flatnonzero(anyt)
        if ii.size:
            fi = f[ii]
            g_ = idx[ii]
            c_hi = hi_lim[ii, fi]
            c_lo = lo_lim[ii, fi]
            c_over = over[ii, fi]
            c_base = base[ii, fi]
            c_rel = rel[ii, fi] if rel is not None else np.zeros(ii.size, bool)
            c_sing = sing[ii, fi]
            tj = th[Jc[ii, fi]]
            res = np.full(ii.size, STABLE, dtype=np.int8)
            fin = tj.copy()
            res[c_hi] = LIMIT_HIGH
            fin[c_hi] = th[-1]
            res[c_lo] = LIMIT_LOW
            fin[c_lo] = th[0]
            if c_over.any():  # only opening walks pass the tip
                o = np.flatnonzero(c_over)
                opening = (lat.A_open, lat.B_open) if rule == "coulomb" and lat.A_open is not None else (lat.A, lat.B)
                res[o], fin[o] = _tip_end(th, *opening, L1, L2, r, Cc[ii[o]], th[np.clip(Jc[ii[o], fi[o]] - 1, 0, n_last)],
                                          tj[o], rows[ii[o]], sg[ii[o]], tip)
            nb = c_base & ~c_over & ~c_hi & ~c_lo
            res[nb] = BASE
            nr_ = c_rel & ~c_base & ~c_over & ~c_hi & ~c_lo
            res[nr_] = RELEASE
            res[c_sing & ~c_rel & ~c_base & ~c_over & ~c_hi & ~c_lo] = SINGULAR
            outcome[g_] = res
            final[g_] = fin
        keep = ~anyt
        idx, j, step, sg, Cc, rows = idx[keep], j[keep] + step[keep] * m, step[keep], sg[keep], Cc[keep], rows[keep]
        m = min(m + 8, 32)
    return outcome, final


def _interp_rows(x: NDArray, th: NDArray, F: NDArray, rows: NDArray) -> NDArray:
    """``np.interp(x, th, F[row])`` per element."""
    if F.shape[0] == 1:
        return np.interp(x, th, F[0])
    out = np.empty(x.size)
    for r_ in np.unique(rows):
        s = rows == r_
        out[s] = np.interp(x[s], th, F[r_])
    return out


def _tip_theta(L1: float, L2: float, r: float, C: NDArray, ta: NDArray, tb: NDArray) -> NDArray:
    """``theta2`` where the trajectory ``C_r`` reaches ``p2 = L2`` between ``ta`` and
    ``tb``: the root of ``L2^2 + 2 L1 L2 cos t - 2 L1 r sin t = C`` there, i.e.
    ``2 L1 sqrt(L2^2 + r^2) cos(t + phi) = C - L2^2`` with ``phi = atan2(r, L2)``
    (the root in ``[0, pi]`` of ``t + phi``, clipped to the interval)."""
    phi = np.arctan2(r, L2)
    c = np.clip((C - L2 * L2) / (2.0 * L1 * np.hypot(L2, r)), -1.0, 1.0)
    t = np.arccos(c) - phi
    return np.clip(t, np.minimum(ta, tb), np.maximum(ta, tb))


def _tip_end(th: NDArray, A: NDArray, B: NDArray, L1: float, L2: float, r: float, C: NDArray, ta: NDArray | None,
             tb: NDArray | None, rows: NDArray[np.intp], sgn: NDArray, tip: str) -> tuple[NDArray[np.int8], NDArray]:
    """End of walks that pass the tip (``p2 > L2``) between lattice points ``ta`` and ``tb``
    (``r = 0``: not needed): where their trajectory ``C_r`` reaches ``p2 = L2`` (exactly)
    and the outcome there, :data:`STABLE` if the residual ``A p2 - B`` (rows ``rows`` of the
    lattice ``th``) has changed sign by the tip under the tip rule ``"sign"``, else :data:`TIP`."""
    if r == 0.0:
        tx = np.arccos(np.clip((C - L2 * L2) / (2 * L1 * L2), -1.0, 1.0))
    else:
        tx = _tip_theta(L1, L2, r, C, ta, tb)
    Qx = _interp_rows(tx, th, A, rows) * L2 - _interp_rows(tx, th, B, rows)
    out = np.where(Qx * sgn <= 0, STABLE, TIP) if tip == "sign" else np.full(C.shape, TIP)
    return out.astype(np.int8), tx


# --------------------------------------------------------------------------- first sign change along a trajectory
def _sparse_max(key: NDArray[np.float64]) -> list[NDArray[np.float64]]:
    """Sparse tables of running maxima over ``2^k`` lattice points, forward
    (``T[k][..., j] = max key[..., j : j + 2^k]``)."""
    T = [key]
    w = 1
    while 2 * w <= key.shape[-1]:
        prev = T[-1]
        nxt = prev.copy()
        nxt[..., :-w] = np.maximum(prev[..., :-w], prev[..., w:])
        T.append(nxt)
        w *= 2
    return T


def _first_at_least(T: list[NDArray], Tb: list[NDArray], slab: NDArray[np.intp], j0: NDArray[np.intp],
                    forward: NDArray[np.bool_], q: NDArray[np.float64]) -> NDArray[np.intp]:
    """First lattice index from ``j0`` on (towards larger indices where
    ``forward``, else smaller) whose key in slab ``slab`` is ``>= q``; ``n``
    (forward) or ``-1`` (backward) if there is none.  Greedy descent over the
    sparse tables: a block whose maximum is below ``q`` is passed in one step."""
    n = T[0].shape[-1]
    flat = [t.reshape(-1, n) for t in T]
    flatb = [t.reshape(-1, n) for t in Tb]
    j = j0.copy()
    for k in range(len(T) - 1, -1, -1):
        w = 1 << k
        # forward: block [j, j + w); backward: block (j - w, j]
        inside_f = forward & (j >= 0) & (j + w <= n)
        inside_b = ~forward & (j - w + 1 >= 0) & (j < n)
        jf = np.clip(j, 0, n - 1)
        mf = np.where(inside_f, flat[k][slab, jf], np.inf)
        mb = np.where(inside_b, flatb[k][slab, jf], np.inf)
        pass_f = inside_f & (mf < q)
        pass_b = inside_b & (mb < q)
        j = np.where(pass_f, j + w, np.where(pass_b, j - w, j))
    # j is now the first candidate; check it (it may lie outside the lattice)
    jc = np.clip(j, 0, n - 1)
    valid = (j >= 0) & (j < n) & (flat[0][slab, jc] >= q)
    return np.where(valid, j, np.where(forward, n, -1))


def _first_along(table: list[NDArray], base: NDArray[np.intp], n: int, j0: NDArray[np.intp], q: NDArray[np.float64],
                 forward: bool) -> NDArray[np.intp]:
    """:func:`_first_at_least` for one direction: the first index from ``j0`` on
    (forward: increasing) whose key is ``>= q``; ``n`` (forward) or ``-1``
    (backward) if none.  ``table[k]``: the flattened sparse tables of level
    ``k`` (forward: maxima over ``[j, j + 2^k)``, backward: over ``(j - 2^k,
    j]``); a state's key row starts at ``base``."""
    if forward:  # j in [0, n]: n passes nothing
        j = np.where(j0 >= 0, j0, n)
        for k in range(len(table) - 1, -1, -1):
            w = 1 << k
            m = table[k].take(base + np.minimum(j, n - 1))
            j = j + w * ((j + w <= n) & (m < q))
        valid = (j < n) & (table[0].take(base + np.minimum(j, n - 1)) >= q)
        return np.where(valid, j, n)
    j = np.where(j0 < n, j0, -1)  # j in [-1, n - 1]: -1 passes nothing
    for k in range(len(table) - 1, -1, -1):
        w = 1 << k
        m = table[k].take(base + np.maximum(j, 0))
        j = j - w * ((j - w + 1 >= 0) & (m < q))
    valid = (j >= 0) & (table[0].take(base + np.maximum(j, 0)) >= q)
    return np.where(valid, j, -1)


def _walk_paper(lat: Lattice, L1: float, L2: float, row: NDArray[np.intp], theta0: NDArray[np.float64],
                C: NDArray[np.float64], sgn: NDArray[np.float64]) -> tuple[NDArray[np.int8], NDArray[np.float64]]:
    """:func:`walk` for the paper's rule on fixed-contact trajectories (``r = 0``,
    no release test), without visiting every lattice point.

    On lattice column ``j`` the residual is linear in ``p2`` and the
    trajectory's height ``p2_C(theta2_j)`` increases with ``C``, so the sign of
    ``Q`` on trajectory ``C`` there is ``sign(A_j) sign(C - v_j)`` with ``v_j``
    the ``C`` of the trajectory through the zero of ``Q`` on that column.  The
    first column along the walk at which ``Q`` changes sign is then the first
    column whose key (``v_j`` or ``-v_j``, by the sign of ``A_j``) reaches
    ``C`` (or ``-C``), found by a search over sparse tables of running maxima.
    The result is the one of stepping through the lattice (up to rounding at
    exact ties); the other ends of a walk (joint limit, tip, joint O2) are
    located directly.
    """
    th = lat.theta2
    nl = th.size
    n_last = nl - 1
    h = (th[-1] - th[0]) / n_last
    cos_l = np.cos(th)
    A, B = lat.A, lat.B
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        e = B / A
        v = e * e + 2 * L1 * e * cos_l[None, :]
        below = ~(e >= -L1 * cos_l[None, :])
    v = np.where(below | (A == 0), -np.inf, v)
    sig = np.where(A != 0, np.sign(A), -np.sign(B))
    finite = np.isfinite(A) & np.isfinite(B)
    zero = finite & (sig == 0)
    pos = finite & (sig > 0)
    neg = finite & (sig < 0)
    ninf = -np.inf
    # slabs: 0: closing (s0 = +1) vs C, 1: closing vs -C, 2: opening vs C, 3: opening vs -C
    keys = np.stack([np.where(zero, np.inf, np.where(pos, v, ninf)),
                     np.where(neg, -v, ninf),
                     np.where(zero, np.inf, np.where(neg, v, ninf)),
                     np.where(pos, -v, ninf)], axis=1)  # (rows, 4, nl)
    T = _sparse_max(keys)
    Tb = [t[..., ::-1] for t in _sparse_max(keys[..., ::-1])]
    Tb = [np.ascontiguousarray(t) for t in Tb]
    # backward table: Tb[k][j] = max key[j - 2^k + 1 : j + 1]
    step = np.where(sgn > 0, -1, 1)
    forward = step > 0
    pos0 = (theta0 - th[0]) / h
    j0 = np.where(forward, np.floor(pos0).astype(np.intp) + 1, np.ceil(pos0).astype(np.intp) - 1)
    closing = sgn > 0
    s1 = row * 4 + np.where(closing, 0, 2)
    s2 = row * 4 + np.where(closing, 1, 3)
    jf = np.where(forward, np.minimum(_first_at_least(T, Tb, s1, j0, forward, C),
                                      _first_at_least(T, Tb, s2, j0, forward, -C)),
                  np.maximum(_first_at_least(T, Tb, s1, j0, forward, C),
                             _first_at_least(T, Tb, s2, j0, forward, -C)))
    big = nl + 1
    # order along the walk: distance from j0
    dist = lambda jj: np.where(forward, jj - j0, j0 - jj)  # noqa: E731
    d_flip = np.where((jf >= 0) & (jf < nl), dist(jf), big + 1)
    j_lim = np.where(forward, np.maximum(j0, n_last + 1), np.minimum(j0, -1))
    d_lim = dist(j_lim)
    # the tip (forward only): first column with p2_C > L2
    cosx = (C - L2 * L2) / (2 * L1 * L2)
    tx_all = np.arccos(np.clip(cosx, -1.0, 1.0))
    jt = np.where(cosx > 1.0, j0, np.floor((tx_all - th[0]) / h).astype(np.intp) + 1)
    jt = np.maximum(jt, j0)
    for _ in range(2):  # make "first column with p2 > L2" exact on the lattice
        jm = np.clip(jt - 1, 0, n_last)
        back = (jt - 1 >= j0) & (_traj(L1 * cos_l[jm], C) > L2)
        jt = np.where(back, jt - 1, jt)
        jc = np.clip(jt, 0, n_last)
        fwd = (jt <= n_last) & ~(_traj(L1 * cos_l[jc], C) > L2)
        jt = np.where(fwd, jt + 1, jt)
    never_tip = cosx < -1.0
    d_tip = np.where(forward & ~never_tip & (jt <= n_last), dist(jt), big + 1)
    # the joint O2 (p2 = 0 only on C = 0 where cos theta2 >= 0)
    zc = C == 0
    j_base = np.full(C.shape, -5, np.intp)
    if zc.any():
        cpos = np.flatnonzero(cos_l >= 0)  # a prefix of the lattice (theta2 <= pi / 2)
        last_pos = int(cpos[-1]) if cpos.size else -1
        jb_f = np.where(j0 <= last_pos, j0, big * 2)
        jb_b = np.where(j0 <= last_pos, j0, last_pos)
        j_base = np.where(zc, np.where(forward, jb_f, jb_b), j_base)
    d_base = np.where(zc & (j_base >= 0) & (j_base <= n_last), dist(j_base), big + 1)
    d_min = np.minimum.reduce([d_lim, d_tip, d_base, d_flip])
    outcome = np.full(C.shape, STABLE, dtype=np.int8)
    jend = np.where(forward, j0 + d_min, j0 - d_min)
    final = th[np.clip(jend, 0, n_last)].copy()
    is_lim = d_lim == d_min
    is_tip = ~is_lim & (d_tip == d_min)
    is_base = ~is_lim & ~is_tip & (d_base == d_min)
    hi_l = is_lim & forward
    lo_l = is_lim & ~forward
    outcome[hi_l] = LIMIT_HIGH
    final[hi_l] = th[-1]
    outcome[lo_l] = LIMIT_LOW
    final[lo_l] = th[0]
    if is_tip.any():
        o = np.flatnonzero(is_tip)
        outcome[o], final[o] = _tip_end(th, A, B, L1, L2, 0.0, C[o], None, None, row[o], sgn[o], "sign")
    outcome[is_base] = BASE
    return outcome, final


def _fast_tables(lat: Lattice, L1: float, L2: float, r_obj: float, metric: str):
    """The search tables of :func:`_walk_fast` for one lattice: the residuals of the
    opening walk, the columns where each residual is not finite and the sparse tables of
    running maxima of the keys, forward and backward."""
    th = lat.theta2
    nl = th.size
    cos_l, sin_l = np.cos(th), np.sin(th)
    Ac, Bc = lat.A, lat.B
    Ao, Bo = (lat.A_open, lat.B_open) if metric == "coulomb" and lat.A_open is not None else (Ac, Bc)
    nr = Ac.shape[0]
    shift = 2.0 * L1 * r_obj * sin_l  # C_r = C - shift on column j

    def crossing(A, B):
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            e = B / A
            v = e * e + 2 * L1 * e * cos_l - shift
            below = ~(e >= -L1 * cos_l)
        v = np.where(below | (A == 0), -np.inf, v)
        sig = np.where(A != 0, np.sign(A), -np.sign(B))
        finite = np.isfinite(A) & np.isfinite(B)
        return v, finite & (sig == 0), finite & (sig > 0), finite & (sig < 0), ~finite

    vc, zc, pc, nc, sing_c = crossing(Ac, Bc)
    vo, zo, po, no, sing_o = crossing(Ao, Bo)
    ninf = -np.inf
    fixed = lambda x: np.broadcast_to(x, (nr, nl))  # noqa: E731  (the same for every row)
    keys = np.stack([np.where(zc, np.inf, np.where(pc, vc, ninf)),  # closing: Q(+mu) <= 0
                     np.where(nc, -vc, ninf),
                     np.where(zo, np.inf, np.where(no, vo, ninf)),  # opening: Q(-mu) >= 0
                     np.where(po, -vo, ninf),
                     # the joint (cos >= 0): p2 <= 0 where C_r <= -2 L1 r sin; past the fold (cos < 0): no
                     # real p2 where C_r < f_j = -L1^2 cos^2 - 2 L1 r sin, i.e. where the float below f_j is >= C_r
                     fixed(np.where(cos_l >= 0, -shift, np.nextafter(-(L1 * cos_l) ** 2 - shift, ninf))),
                     fixed(-(L2 * L2 + 2 * L1 * L2 * cos_l - shift))], axis=1)  # tip: C_r > t_j, as -t_j > -C_r
    T = [t.ravel() for t in _sparse_max(keys)]
    Tb = [np.ascontiguousarray(t[..., ::-1]).ravel() for t in _sparse_max(keys[..., ::-1])]

    def scans(flag):
        """Per column, the next (forward) and the last (backward) column where ``flag`` holds."""
        ar = np.arange(nl)
        nxt = np.minimum.accumulate(np.where(flag, ar, nl)[:, ::-1], axis=1)[:, ::-1].ravel()
        return nxt, np.maximum.accumulate(np.where(flag, ar, -1), axis=1).ravel()

    rel = scans(~(lat.F2 > 0)) if lat.F2 is not None else None
    return Ao, Bo, scans(sing_c), scans(sing_o), rel, T, Tb, keys.shape[1]


def _walk_fast(lat: Lattice, L1: float, L2: float, row: NDArray[np.intp], theta0: NDArray[np.float64],
               C: NDArray[np.float64], sgn: NDArray[np.float64], *, r_obj: float = 0.0, metric: str = "coulomb",
               tip: str = "sign") -> NDArray[np.int8]:
    """:func:`walk` with the release test, without visiting every lattice point
    (the outcomes only; vectorised over the rows of ``lat``, one per ``K``).

    The generalisation of :func:`_walk_paper` to the trajectories ``C_r``, the
    two residuals of the Coulomb rule and the release test: on column ``j`` the
    height ``p2`` of trajectory ``C_r`` increases with ``C_r``, so the residual
    changes sign where ``C_r`` crosses ``v_j`` (the ``C_r`` of the zero of the
    residual there), the contact reaches the joint where ``C_r <= -2 L1 r sin
    theta_j`` (``cos theta_j >= 0``; past the fold, no real ``p2``, where ``C_r <
    -L1^2 cos^2 theta_j - 2 L1 r sin theta_j`` otherwise) and passes the tip
    where ``C_r > L2^2 + 2 L1 L2 cos theta_j - 2 L1 r sin theta_j``; the first
    such column along a walk is found by a search over sparse tables of running
    maxima, the first column with ``F2 <= 0`` (release) or a residual that is
    not finite (singular) from prefix scans.  The ends and their priorities are
    those of :func:`walk`; the outcome agrees with stepping through the lattice
    up to rounding at exact ties (tested).
    """
    th = lat.theta2
    nl = th.size
    n_last = nl - 1
    h = (th[-1] - th[0]) / n_last
    ck = ("fast", L1, L2, r_obj, metric)
    if ck not in lat.cache:
        lat.cache[ck] = _fast_tables(lat, L1, L2, r_obj, metric)
    Ao, Bo, sing_c, sing_o, rel, T, Tb, nkeys = lat.cache[ck]
    step = np.where(sgn > 0, -1, 1)
    forward = step > 0
    pos0 = (theta0 - th[0]) / h
    j0 = np.where(forward, np.floor(pos0).astype(np.intp) + 1, np.ceil(pos0).astype(np.intp) - 1)
    closing = ~forward
    fw, bw = np.flatnonzero(forward), np.flatnonzero(closing)

    def first(k, q, part=None):
        """First column from j0 along the walk whose key k reaches q (of the states ``part``)."""
        out = np.full(C.shape, -1, np.intp)
        for sel, fwd in ((fw, True), (bw, False)):
            if part is not None and part is not sel:
                continue
            if sel.size:
                out[sel] = _first_along(T if fwd else Tb, (row[sel] * nkeys + k) * nl, nl, j0[sel], q[sel], fwd)
        return out

    j_flip = np.where(closing, np.maximum(first(0, C, bw), first(1, -C, bw)),
                      np.minimum(first(2, C, fw), first(3, -C, fw)))
    j_base = first(4, C)
    j_tip = first(5, np.nextafter(-C, np.inf), fw)
    big = nl + 1
    dist = lambda jj: np.where(forward, jj - j0, j0 - jj)  # noqa: E731
    inside = lambda jj: (jj >= 0) & (jj < nl)  # noqa: E731
    jc = np.minimum(np.maximum(j0, 0), n_last)
    at = row * nl + jc

    def flagged(scan):
        """First column from j0 along the walk where a flag holds (``scan``: its next and last columns)."""
        nxt, prv = scan
        return np.where(forward, np.where(j0 > n_last, nl, nxt[at]), np.where(j0 < 0, -1, prv[at]))

    j_rel = flagged(rel) if rel is not None else np.full(C.shape, -1)
    j_sing = np.where(closing, flagged(sing_c), flagged(sing_o))
    d = {name: np.where(inside(jj), dist(jj), big + 1) for name, jj in
         (("tip", j_tip), ("base", j_base), ("release", j_rel), ("singular", j_sing), ("flip", j_flip))}
    d_lim = dist(np.where(forward, np.maximum(j0, nl), np.minimum(j0, -1)))
    d_min = np.minimum.reduce([d_lim, *d.values()])
    outcome = np.full(C.shape, STABLE, dtype=np.int8)
    done = d_lim == d_min
    outcome[done & forward] = LIMIT_HIGH
    outcome[done & ~forward] = LIMIT_LOW
    for name, code in (("tip", TIP), ("base", BASE), ("release", RELEASE), ("singular", SINGULAR), ("flip", STABLE)):
        hit = ~done & (d[name] == d_min)
        if name == "tip" and hit.any():
            o = np.flatnonzero(hit)
            jt = j_tip[o]
            outcome[o] = _tip_end(th, Ao, Bo, L1, L2, r_obj, C[o], th[np.clip(jt - 1, 0, n_last)], th[jt], row[o],
                                  sgn[o], tip)[0]
        elif name != "tip":
            outcome[hit] = code
        done |= hit
    return outcome


# --------------------------------------------------------------------------- stability (method b)
def _lattice(plane: PlaneSetup, k: NDArray[np.float64], n_steps: int) -> Lattice:
    co = plane.lattice(n_steps)
    kk = k[:, None]
    return Lattice(co.theta2, co.A0 + co.A1 * kk, co.B0 + co.B1 * kk)


def _start(plane: PlaneSetup, t: NDArray, p: NDArray, k: NDArray, co0=None):
    """States of D and their residual at each ``K / Ta`` of ``k``:
    ``(idx, C, Q0)`` with ``Q0`` of shape (len(k), len(idx))."""
    L1, L2 = plane.L1, plane.L2
    C = _trajectory_invariant(t, p, L1)  # Eq. 18
    tol = 1e-12 * (L1 * L1 + L2 * L2)  # states on C = 0 up to rounding belong to D
    inD = plane.in_domain(t, p, C, tol)
    C = np.maximum(C, 0.0)
    idx = np.flatnonzero(inD)
    if co0 is None:
        co0 = plane.coefficients(t[idx])
    kk = k[:, None]
    Q0 = (co0.A0 + co0.A1 * kk) * p[idx] - (co0.B0 + co0.B1 * kk)
    return idx, C, Q0


def _classify_rows(plane: PlaneSetup, t: NDArray, p: NDArray, k: NDArray, n_steps: int, co0=None):
    """Outcomes (len(k), t.size) of the motion from states ``(t, p)`` at every ``k``."""
    nk = k.size
    outcome = np.full((nk, t.size), OUTSIDE, dtype=np.int8)
    final = np.full((nk, t.size), np.nan)
    idx, C, Q0 = _start(plane, t, p, k, co0)
    if idx.size == 0:
        return outcome, final
    bad = ~np.isfinite(Q0)
    at_eq = np.isfinite(Q0) & (Q0 == 0)
    rk, cs = np.nonzero(at_eq)
    outcome[rk, idx[cs]] = STABLE
    final[rk, idx[cs]] = t[idx[cs]]
    act = ~bad & ~at_eq
    rk, cs = np.nonzero(act)
    if rk.size == 0:
        return outcome, final
    lat = _lattice(plane, k, n_steps)
    st = idx[cs]
    out, fin = _walk_paper(lat, plane.L1, plane.L2, rk, t[st], C[st], np.sign(Q0[rk, cs]))
    outcome[rk, st] = out
    final[rk, st] = fin
    return outcome, final


def classify(plane: PlaneSetup, t: NDArray[np.float64], p: NDArray[np.float64], k: float,
             n_steps: int = 2000) -> tuple[NDArray[np.int8], NDArray[np.float64]]:
    """Follow the self-adaptive motion from initial states (method b; trusted input).

    Each state moves along its Eq. (18) trajectory in steps of
    ``(theta_top - theta_lo) / n_steps`` in ``theta2``: towards smaller
    ``theta2`` while ``Q > 0``, larger while ``Q < 0``, until ``Q`` changes
    sign (an equilibrium is reached) or the state leaves D.

    Parameters
    ----------
    plane : PlaneSetup
    t, p : ndarray
        Initial states [rad], [L] (same shape).
    k : float
        ``K / Ta`` [1/rad].
    n_steps : int
        Lattice steps across the ``theta2`` range.

    Returns
    -------
    outcome : ndarray of int8
        :data:`STABLE`, :data:`TIP`, :data:`BASE`, :data:`LIMIT_LOW`,
        :data:`LIMIT_HIGH` or :data:`OUTSIDE` (see :data:`~springgrasp.stability.results.OUTCOME_NAMES`).
    theta2_final : ndarray
        Where the motion ended [rad] (NaN for ``OUTSIDE``).
    """
    shape = t.shape
    out, fin = _classify_rows(plane, t.ravel().astype(float), p.ravel().astype(float), np.array([float(k)]), n_steps)
    return out[0].reshape(shape), fin[0].reshape(shape)


def area_grid(plane: PlaneSetup, k: NDArray[np.float64], n_theta: int = 400, n_p: int = 400,
              n_steps: int = 1600) -> NDArray[np.float64]:
    """Area ``S`` by method (b): classify the cell centres of a grid by following
    the motion and count the stable ones [rad] (trusted input; vectorised over ``k``).

    Parameters
    ----------
    plane : PlaneSetup
    k : ndarray
        ``K / Ta`` [1/rad].
    n_theta, n_p : int
        Grid cells in ``theta2`` and ``p2``.
    n_steps : int
        Lattice of the motion.
    """
    k = np.asarray(k, dtype=float)
    T, P, cell = plane._grid(n_theta, n_p)
    t, p = T.ravel(), P.ravel()
    key = ("grid", n_theta, n_p)
    cache = plane._lattices
    if key not in cache:
        C = _trajectory_invariant(t, p, plane.L1)
        inD = plane.in_domain(t, p, C, 1e-12 * (plane.L1**2 + plane.L2**2))
        cache[key] = plane.coefficients(t[inD])
    co0 = cache[key]
    out = np.empty(k.shape)
    flat = k.ravel()
    chunk = max(1, 4 // max(1, (t.size // 40000)))
    for a in range(0, flat.size, chunk):
        kk = flat[a:a + chunk]
        res, _ = _classify_rows(plane, t, p, kk, n_steps, co0)
        out.ravel()[a:a + chunk] = np.count_nonzero(res == STABLE, axis=1) * cell
    return out


def coulomb_lattice(plane: PlaneSetup, k: float, *, theta2_range: tuple[float, float] | None = None,
                    n_steps: int = 1600) -> Lattice:
    """The residuals of the Coulomb-aware motion tabulated on a ``theta2`` lattice,
    one row per ``k = K / Ta`` (trusted input; 3- and 4-point planes).

    Parameters
    ----------
    plane : PlaneSetup
        A 3- or 4-point plane; ``|mu|`` is the friction coefficient.
    k : float or ndarray
        ``K / Ta`` [1/rad].
    theta2_range : (float, float), optional
        Ends of the lattice [rad]; default the plane's ``[theta_lo, theta_top]``.
        A walk that leaves it ends at a joint limit.
    n_steps : int
        Lattice steps.

    Returns
    -------
    Lattice
        ``A, B`` with ``+mu`` (closing), ``A_open, B_open`` with ``-mu``
        (opening) and ``F2`` the distal joint torque ``T2`` per unit ``Ta``
        (the sign of ``F2 = T2 / p2``, Eq. 10).
    """
    from ..equilibrium import _transmission_torques

    lo, hi = (plane.theta_lo, plane.theta_top) if theta2_range is None else theta2_range
    cache = plane.__dict__.setdefault("_coulomb_lattices", {})
    key = (float(lo), float(hi), int(n_steps))
    if key not in cache:  # nothing here depends on K
        th = np.linspace(lo, hi, n_steps + 1)
        cc, co = _signed_planes(plane)
        c, o = cc.coefficients(th), co.coefficients(th)
        _, _, m21, m22, dg, _ = _transmission_torques(c.theta1, th, plane.geometry)
        cache[key] = (th, c, o, m21, m22, dg)
    th, c, o, m21, m22, dg = cache[key]
    k = np.atleast_1d(np.asarray(k, dtype=float))[:, None]
    return Lattice(th, c.A0 + c.A1 * k, c.B0 + c.B1 * k, o.A0 + o.A1 * k, o.B0 + o.B1 * k, m21 + m22 * k * dg)


@dataclass(frozen=True)
class _SignedFriction:
    """The residual coefficients of a plane with the friction of one sign: ``+|mu|`` for
    a closing motion, ``-|mu|`` for an opening one (the plane's domain is the plane's own)."""

    plane: PlaneSetup
    mu: float

    def coefficients(self, theta2: NDArray[np.float64]) -> ResidualCoefficients:
        p = self.plane
        return _residual_coefficients(theta2, p.grasp_type, p.geometry, self.mu, p.r_obj, p.theta1_rule)


def _signed_planes(plane: PlaneSetup) -> tuple[_SignedFriction, _SignedFriction]:
    """The plane's residual with the friction of a closing (``+|mu|``) and of an opening (``-|mu|``) motion."""
    mu = abs(plane.mu)
    return _SignedFriction(plane, mu), _SignedFriction(plane, -mu)


def coulomb_motion(plane: PlaneSetup, t: NDArray[np.float64], p: NDArray[np.float64], k: float, *,
                   metric: str = "coulomb", trajectory: str = "cylinder",
                   theta2_range: tuple[float, float] | None = None,
                   tip: str = "sign", n_steps: int = 1600, start=None) -> NDArray[np.int8]:
    """End of the motion with the Coulomb sign rule and the release test from
    initial states ``(t, p)`` (trusted input; 3- and 4-point planes).

    The rule is the book's (C1)-(C3) (:doc:`simulation`): with
    ``metric="coulomb"`` a state closes if the residual with ``+mu`` is
    positive, opens if the one with ``-mu`` is negative and is otherwise held
    by static friction (:data:`STUCK`); with ``metric="paper"`` the sign of
    the residual with ``+mu`` alone decides (Eq. 2).  A state where ``F2 <=
    0`` is released at once (:data:`RELEASE`); the others follow the
    trajectory ``C_r`` as :func:`walk` with the release test walks them (by
    its exact shortcut :func:`_walk_fast`).

    Parameters
    ----------
    plane : PlaneSetup
        A 3- or 4-point plane.
    t, p : ndarray (n,)
        Initial states [rad], [L].
    k : float or ndarray (nk,)
        ``K / Ta`` [1/rad].
    metric : {"coulomb", "paper"}
        Sign rule of the friction.
    trajectory : {"cylinder", "fixed_point"}
        The contact slides on the fixed cylinder of the plane's ``r_obj``
        (C2), or stays fixed in space (Eq. 18).
    theta2_range : (float, float), optional
        Lattice of the motion (:func:`coulomb_lattice`); states whose
        ``theta2`` lies outside it are :data:`OUTSIDE`.
    tip : {"sign", "eject"}
        Tip rule of :func:`walk`.
    n_steps : int
        Lattice steps.
    start : tuple, optional
        ``(closing, opening, F2)`` coefficients at the states (a cache of
        :func:`area_grid_coulomb`).

    Returns
    -------
    ndarray of int8 (n,), or (nk, n) for an array ``k``
        :data:`STABLE`, :data:`STUCK`, :data:`TIP`, :data:`BASE`,
        :data:`LIMIT_LOW`, :data:`LIMIT_HIGH`, :data:`RELEASE`,
        :data:`SINGULAR` or :data:`OUTSIDE`.
    """
    from ..equilibrium import _transmission_torques

    r = plane.r_obj if trajectory == "cylinder" else 0.0
    scalar = np.ndim(k) == 0
    ks = np.atleast_1d(np.asarray(k, dtype=float))
    lat = coulomb_lattice(plane, ks, theta2_range=theta2_range, n_steps=n_steps)
    lo, hi = lat.theta2[0], lat.theta2[-1]
    out = np.full((ks.size, t.size), OUTSIDE, dtype=np.int8)
    inside = np.flatnonzero((t >= lo) & (t <= hi))
    if inside.size:
        ti, pi = t[inside], p[inside]
        if start is None:
            cc, co = _signed_planes(plane)
            c0, o0 = cc.coefficients(ti), co.coefficients(ti)
            _, _, n21, n22, ndg, _ = _transmission_torques(c0.theta1, ti, plane.geometry)
        else:
            c0, o0, (n21, n22, ndg) = start
        kk = ks[:, None]
        Qc = (c0.A0 + c0.A1 * kk) * pi - (c0.B0 + c0.B1 * kk)
        Qo = (o0.A0 + o0.A1 * kk) * pi - (o0.B0 + o0.B1 * kk)
        F2 = n21 + n22 * kk * ndg  # T2 per unit Ta, the sign of F2 (Eq. 10)
        row = np.repeat(np.arange(ks.size), ti.size)
        Cr = np.tile(_trajectory_invariant(ti, pi, plane.L1, r), ks.size)
        res = _coulomb_ends(lat, plane, Qc.ravel(), Qo.ravel(), F2.ravel(), np.tile(ti, ks.size), Cr, row,
                            r=r, metric=metric, tip=tip)
        out[:, inside] = res.reshape(Qc.shape)
    return out[0] if scalar else out


def _coulomb_ends(lat: Lattice, plane: PlaneSetup, Qc: NDArray, Qo: NDArray, F2: NDArray, t: NDArray,
                  Cr: NDArray, row: NDArray[np.intp], *, r: float, metric: str, tip: str) -> NDArray[np.int8]:
    """Outcomes of states from their residuals (flat arrays of one length; trusted input):
    the rule (C1) picks the direction, (C3) releases, and :func:`_walk_fast` walks the
    others along their trajectory ``C_r = Cr`` on row ``row`` of ``lat``."""
    if metric == "coulomb":
        sgn = np.where(Qc > 0, 1.0, np.where(Qo < 0, -1.0, 0.0))
    else:
        sgn = np.sign(Qc)
    ok = np.isfinite(Qc) & np.isfinite(Qo) & np.isfinite(F2)
    res = np.full(Qc.shape, SINGULAR, dtype=np.int8)
    res[ok & ~(F2 > 0)] = RELEASE
    res[ok & (F2 > 0) & (sgn == 0)] = STUCK if metric == "coulomb" else STABLE
    w = np.flatnonzero(ok & (F2 > 0) & (sgn != 0))
    res[w] = _walk_fast(lat, plane.L1, plane.L2, row[w], t[w], Cr[w], sgn[w], r_obj=r, metric=metric, tip=tip)
    return res


def _column_start(plane: PlaneSetup, n_theta: int):
    """The cell-centre columns ``theta2`` of :meth:`PlaneSetup._grid` with ``n_theta``
    columns and, per column, the closing and opening residual coefficients, the ``F2``
    factors and ``cos``, ``sin`` of ``theta2`` (cached; nothing here depends on ``K``)."""
    from ..equilibrium import _transmission_torques

    cache = plane.__dict__.setdefault("_coulomb_columns", {})
    if n_theta not in cache:
        ht = (plane.theta_top - plane.theta_lo) / n_theta
        tc = plane.theta_lo + (np.arange(n_theta) + 0.5) * ht
        cc, co = _signed_planes(plane)
        c, o = cc.coefficients(tc), co.coefficients(tc)
        _, _, m21, m22, dg, _ = _transmission_torques(c.theta1, tc, plane.geometry)
        cache[n_theta] = np.stack([c.A0, c.A1, c.B0, c.B1, o.A0, o.A1, o.B0, o.B1, m21, m22 * dg, np.cos(tc),
                                   np.sin(tc), tc])
    return cache[n_theta]


def _held(plane: PlaneSetup, lat: Lattice, ks: NDArray, n_theta: int, n_p: int, row: NDArray[np.intp] | None,
          i: NDArray[np.intp], j: NDArray[np.intp]) -> NDArray[np.bool_]:
    """Whether the centre of cell ``(i, j)`` of the ``n_theta x n_p`` grid lies in D and
    ends at rest (:data:`STABLE` or :data:`STUCK`) at ``K / Ta = ks[row]``; with ``row``
    None at every ``K / Ta`` of ``ks`` (one row of the result per ``K``)."""
    cf = _column_start(plane, n_theta)
    L1, L2 = plane.L1, plane.L2
    p = (j + 0.5) * (L2 / n_p)
    C = p * p + 2.0 * L1 * p * cf[10].take(i)  # Eq. 18; the centres lie in the rectangle of D
    d = np.flatnonzero(C >= -1e-12 * (L1**2 + L2**2))
    i, p = i[d], p[d]
    Cr = C[d] - 2.0 * L1 * plane.r_obj * cf[11].take(i)  # the invariant on the cylinder (C2)
    if row is None:  # every state at every K
        c, kk = cf[:, i], ks[:, None]
        Qc = (c[0] + c[1] * kk) * p - (c[2] + c[3] * kk)
        Qo = (c[4] + c[5] * kk) * p - (c[6] + c[7] * kk)
        F2 = c[8] + c[9] * kk  # T2 per unit Ta, the sign of F2 (Eq. 10)
        full = lambda x: np.broadcast_to(x, Qc.shape).ravel()  # noqa: E731
        rw, t, Cr, shape = full(np.arange(ks.size)[:, None]), full(cf[12].take(i)), full(Cr), (ks.size, j.size)
        Qc, Qo, F2 = Qc.ravel(), Qo.ravel(), F2.ravel()
    else:  # each state at its own K: the coefficients at K of each (row, column) first
        kk = ks[:, None]
        rw = row[d]
        f = rw * n_theta + i
        Qc = (cf[0] + cf[1] * kk).take(f) * p - (cf[2] + cf[3] * kk).take(f)
        Qo = (cf[4] + cf[5] * kk).take(f) * p - (cf[6] + cf[7] * kk).take(f)
        F2 = (cf[8] + cf[9] * kk).take(f)
        t, shape = cf[12].take(i), (j.size,)
    res = _coulomb_ends(lat, plane, Qc, Qo, F2, t, Cr, rw, r=plane.r_obj, metric="coulomb", tip="sign")
    held = np.zeros(shape, bool)
    held[..., d] = ((res == STABLE) | (res == STUCK)).reshape(held[..., d].shape)
    return held


def _refined_area(plane: PlaneSetup, ks: NDArray, n_theta: int, n_p: int, n_steps: int, levels: int,
                  rooks: bool = True, held=None) -> tuple[NDArray[np.float64], list[int]]:
    """Area of :func:`area_grid_coulomb` for the ``K / Ta`` of ``ks``, and the cells
    classified at each level (summed over ``ks``).  ``rooks=False``: the last split
    classifies the quarters like the others (then the count is that of the grid
    ``2^levels`` times as fine wherever no feature is missed).  ``held(ks, n_theta, n_p,
    row, i, j)``: another motion's test of :func:`_held` (default: the Coulomb-aware one)."""
    if held is None:
        lat = coulomb_lattice(plane, ks, n_steps=n_steps)
        held = lambda *a: _held(plane, lat, *a)  # noqa: E731
    nk = ks.size
    cell = (plane.theta_top - plane.theta_lo) / (n_theta * n_p)  # [rad] in the plane (theta2, p2 / L2)
    I, J = np.meshgrid(np.arange(n_theta), np.arange(n_p), indexing="ij")
    lab = held(ks, n_theta, n_p, None, I.ravel(), J.ravel()).reshape(nk, n_theta, n_p)
    area = np.count_nonzero(lab, axis=(1, 2)) * cell
    counts = [int(lab.size)]
    if levels == 0:
        return area, counts
    nt, npp = n_theta, n_p
    r_, i_, j_ = _mixed(lab, None)
    for lev in range(1, levels + 1):
        # split the marked cells in four and classify the centres of the quarters
        area -= np.bincount(r_, weights=lab[r_, i_, j_] * cell, minlength=nk)
        last = rooks and lev == levels
        m, (a, b) = (4, _ROOKS) if last else (2, _QUARTERS)
        nt, npp, cell = m * nt, m * npp, cell / 4
        r_ = np.repeat(r_, 4)
        i_ = m * np.repeat(i_, 4) + np.tile(a, i_.size)
        j_ = m * np.repeat(j_, 4) + np.tile(b, j_.size)
        h_ = held(ks, nt, npp, r_, i_, j_)
        counts.append(int(r_.size))
        area += np.bincount(r_, weights=h_ * cell, minlength=nk)
        if lev == levels:
            break
        # the labels of this level: the parent's where not classified
        lab = np.repeat(np.repeat(lab, 2, axis=1), 2, axis=2)
        lab[r_, i_, j_] = h_
        r_, i_, j_ = _mixed(lab, (r_, i_, j_))
    return area, counts


#: The neighbours of a cell that share a side with it.
_NEIGHBOURS = [(-1, 0), (1, 0), (0, -1), (0, 1)]
#: The quarters of a cell, ``(i, j)`` offsets on the grid twice as fine.
_QUARTERS = ([0, 0, 1, 1], [0, 1, 0, 1])
#: Four of the sixteen cells of the grid four times as fine, one in each row and each column.
_ROOKS = ([0, 1, 2, 3], [1, 3, 0, 2])


def _mixed(lab: NDArray[np.bool_], cells):
    """The cells of ``lab`` (rows x n_theta x n_p) with a neighbour (sharing a side) of the
    other label: among all cells (``cells`` None), or among and beside the classified
    ``cells = (row, i, j)``; as ``(row, i, j)`` without repeats."""
    if cells is None:
        nt, npp = lab.shape[1:]
        pad = np.pad(lab, ((0, 0), (1, 1), (1, 1)), mode="edge")
        mixed = np.zeros_like(lab)
        for a, b in _NEIGHBOURS:
            mixed |= pad[:, 1 + a:1 + a + nt, 1 + b:1 + b + npp] != lab
        return np.nonzero(mixed)
    r, i, j = cells
    nt, npp = lab.shape[1:]
    h = lab[r, i, j]
    flag = np.zeros(lab.shape, bool)
    for a, b in _NEIGHBOURS:
        ni, nj = i + a, j + b
        s = np.flatnonzero((ni >= 0) & (ni < nt) & (nj >= 0) & (nj < npp))
        d = s[lab[r[s], ni[s], nj[s]] != h[s]]
        flag[r[d], i[d], j[d]] = True
        flag[r[d], ni[d], nj[d]] = True
    return np.nonzero(flag)


def area_grid_coulomb(plane: PlaneSetup, k: NDArray[np.float64], n_theta: int = 400, n_p: int = 400,
                      n_steps: int = 1600, levels: int = 0) -> NDArray[np.float64]:
    """Area of the region that ends at rest under the Coulomb sign rule [rad]
    (3- and 4-point planes; trusted input; vectorised over ``k``).

    The cell centres of the grid in D follow :func:`coulomb_motion` (the
    trajectory on the cylinder of radius ``r_obj``, the plane's ``theta2``
    range, the tip rule ``"sign"``); the area counts those that end
    :data:`STABLE` or :data:`STUCK`.  With ``mu = 0`` and ``r_obj -> 0`` it
    tends to the paper's construction plus the release test.  On the 4-point
    plane the residual is that of Eq. (16) with ``theta1`` from the plane's
    rule, as the paper treats that plane like the 3-point one.

    With ``levels = L > 0`` the count is refined only near the region's
    boundary: a cell with a neighbour (sharing a side) of the other label
    (at rest or not; a centre outside D is not at rest) is split in four and
    the centres of the quarters are classified; the quarters are tested
    against their neighbours on the grid twice as fine and split again, ``L``
    splits in all.  The last split classifies four of the sixteen cells of
    the grid four times as fine, one in each row and each column of the cell,
    so that a boundary along a grid line is resolved four times as finely,
    not twice.  A cell whose neighbours share its label keeps it.  The cost
    grows with the boundary's length, not with the area: about ``3 n_theta
    n_p`` classified states per ``K`` for ``L = 2``.  A feature of the region
    smaller than a cell of the base grid that covers no centre is missed.

    Parameters
    ----------
    plane : PlaneSetup
        A 3- or 4-point plane; its ``mu`` is the friction coefficient.
    k : ndarray
        ``K / Ta`` [1/rad] (the area depends on ``K`` only through it).
    n_theta, n_p, n_steps : int
        Cells of the (base) grid and lattice steps of the motion.
    levels : int
        Splits of the cells at the region's boundary (0: the plain grid count).
    """
    from .._validation import choice_arg

    choice_arg("grasp_type", plane.grasp_type, COULOMB_GRASP_TYPES)
    k = np.asarray(k, dtype=float)
    flat = k.ravel()
    out = np.empty(flat.size)
    chunk = max(1, 100_000 // (n_theta * n_p))  # K per call (rows of the lattice)
    for a in range(0, flat.size, chunk):
        out[a:a + chunk] = _refined_area(plane, flat[a:a + chunk], n_theta, n_p, n_steps, levels)[0]
    return out.reshape(k.shape)

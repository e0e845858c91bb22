"""Areas of labelled regions of the grasp-state plane by adaptive refinement:
the simulated stability area ``S_sim`` and the analytic areas it is compared
with (:mod:`springgrasp.sim.compare`).

The plane and its cells
-----------------------
:class:`PlaneGrid`: the rectangle ``[theta_lo, theta_top] x [0, L2]`` of
:class:`springgrasp.stability.GraspPlane` (``theta_top = arccos(-L2 / (2
L1))``, the largest ``theta2`` of the paper's domain), cut into ``n_theta x
n_p`` cells at level 0 and into ``2^l n_theta x 2^l n_p`` cells at level
``l``.  A cell stands for its centre.  As in the library's grid method, a
centre with ``C = p2^2 + 2 L1 p2 cos theta2 < 0`` lies outside the paper's
domain (below the last integral of Eq. 63) and counts for nothing.

Labels
------
The label of a state is a bit mask: bit 0 (:data:`BIT`\\ ``["3-point"]``) if
it ends in a stable 3-point grasp, bit 1 if in a stable 4-point grasp.  For a
simulation (:func:`sim_label`): the final contact set is that grasp type and
the distal joint is off its stop (a finger resting on its stop is the
``limit`` category of :mod:`springgrasp.sim.outcome_map`, not the equilibrium of
Eqs. 16-17), and the distal contact lies on the phalanx, ``p2 < 0.99 L2``.
A closing that ends with the object held by the *fingertip* (the end of the
distal phalanx, ``p2 >= 0.99 L2``: the contact has left the phalanx, which
the paper calls an ejection) sets bit 2 (3-point) or bit 3 (4-point) instead
(:data:`TIP_BIT`); the areas are reported both without these tip holds (the
grasps of the paper's plane) and with them (``"3-point+tip"``).  A state that cannot be set up with the object free on the
symmetry line (:func:`springgrasp.sim.run.initial_state`: the cylinder would
overlap the proximal phalanx or the palm) is labelled 0 and not simulated:
that contact state does not exist for this object.

Adaptive area
-------------
:func:`adaptive_area` labels all level-0 cells, then refines 2 x 2 every
cell of the finest level whose label differs from one of its four
neighbours (the cells straddling a boundary of the region), ``levels``
times.  The area of a region is the sum of the cells of its leaves, and the
sampling error is bounded by half the area of the finest leaves on its
boundary (:class:`AreaResult`).  The same code labels analytic outcomes
(:func:`coulomb_labeler`), which checks the error estimates against a fine
uniform grid (tested).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .._docstrings import with_parameters
from .._validation import choice_arg, int_arg, range_arg, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from .analytic import coulomb_outcomes
from .run import initial_state

__all__ = ["BIT", "TIP_BIT", "AREA_MASKS", "TIP_FRACTION", "PlaneGrid", "plane_grid", "sim_label", "record_label",
           "outcome_kind", "AreaResult", "adaptive_area", "seed_points", "coulomb_labeler"]

#: Label bit of each grasp type of the stability planes.
BIT = {"3-point": 1, "4-point": 2}
#: Label bit of a closing that ends held by the fingertip (``p2 >= TIP_FRACTION L2``).
TIP_BIT = {"3-point": 4, "4-point": 8}
#: Areas reported: label masks.
AREA_MASKS = {"3-point": 1, "4-point": 2, "3-point+tip": 1 | 4, "4-point+tip": 2 | 8}
#: Contacts beyond this fraction of L2 are at the fingertip.
TIP_FRACTION = 0.99

_LIMIT_TOL = math.radians(1.0)


@dataclass(frozen=True)
class PlaneGrid:
    """The grasp-state plane as a hierarchy of cells (module docstring).

    Attributes
    ----------
    theta_lo, theta_top : float
        ``theta2`` range [rad].
    L1, L2 : float
        Phalanx lengths [L].
    n_theta, n_p : int
        Cells of level 0 along ``theta2`` and ``p2``.
    shift : float
        Offset of every cell along ``theta2``, as a fraction of a level-0 cell
        (``0.5``: the half-cell-shifted grid, an independent sampling of the
        same plane).  Centres beyond ``theta_top`` lie outside the plane and
        count for nothing, like those outside the paper's domain, and the
        strip ``theta2 < theta_lo + shift`` cells is not sampled: the grid is
        for regions away from the edges ``theta_lo``, ``theta_top``.  (Along
        ``p2`` the regions of stable grasps reach the edge ``p2 = L2``, so the
        grid is not shifted there.)  Default 0.
    """

    theta_lo: float
    theta_top: float
    L1: float
    L2: float
    n_theta: int
    n_p: int
    shift: float = 0.0

    def __post_init__(self) -> None:
        for name in ("theta_lo", "theta_top"):
            object.__setattr__(self, name, real_scalar(name, getattr(self, name)))
        for name in ("L1", "L2"):
            object.__setattr__(self, name, real_scalar(name, getattr(self, name), positive=True))
        for name in ("n_theta", "n_p"):
            object.__setattr__(self, name, int_arg(name, getattr(self, name), 1))
        if not self.theta_lo < self.theta_top:
            raise InvalidParameterError("theta_top", f"must exceed theta_lo = {self.theta_lo:g}, got {self.theta_top:g}")
        object.__setattr__(self, "shift", real_scalar("shift", self.shift, nonnegative=True))
        if not self.shift < 1.0:
            raise InvalidParameterError("shift", f"must lie in [0, 1), got {self.shift!r}")

    def shape(self, level: int) -> tuple[int, int]:
        """Cells ``(n_theta, n_p)`` at ``level``."""
        return self.n_theta << level, self.n_p << level

    def cell_area(self, level: int) -> float:
        """Area of one cell at ``level`` in the plane ``(theta2, p2 / L2)`` [rad]."""
        nt, npp = self.shape(level)
        return (self.theta_top - self.theta_lo) / nt / npp

    def centre(self, level: int, i: int, j: int) -> tuple[float, float]:
        """``(theta2 [rad], p2 [L])`` of the centre of cell ``(i, j)`` at ``level``."""
        nt, npp = self.shape(level)
        s = self.shift * (1 << level)
        return (self.theta_lo + (i + 0.5 + s) * (self.theta_top - self.theta_lo) / nt, (j + 0.5) * self.L2 / npp)

    def cell_of(self, level: int, theta2: float, p2: float) -> tuple[int, int]:
        """``(i, j)`` of the cell at ``level`` that holds the state ``(theta2 [rad], p2 [L])``."""
        nt, npp = self.shape(level)
        s = self.shift * (1 << level)
        return (math.floor((theta2 - self.theta_lo) / (self.theta_top - self.theta_lo) * nt - s),
                math.floor(p2 / self.L2 * npp))

    def in_domain(self, theta2: float, p2: float) -> bool:
        """Whether the state lies in the plane's rectangle and the paper's domain (``C >= 0``)."""
        if self.shift and theta2 > self.theta_top:
            return False
        return p2 * p2 + 2.0 * self.L1 * p2 * math.cos(theta2) >= 0.0

    def to_dict(self) -> dict[str, Any]:
        """The fields as a JSON-serialisable dict (``shift`` only when not 0)."""
        d = {"theta_lo": self.theta_lo, "theta_top": self.theta_top, "L1": self.L1, "L2": self.L2,
             "n_theta": self.n_theta, "n_p": self.n_p}
        if self.shift:
            d["shift"] = self.shift
        return d


def plane_grid(geometry: FingerGeometry | None = None, mu: float = 0.5, r_obj: float = 1.5, *,
               n_theta: int = 24, n_p: int = 24, shift: float = 0.0) -> PlaneGrid:
    """The plane of :class:`springgrasp.stability.GraspPlane` (3-point grasp) cut into cells.

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Default :data:`springgrasp.TABLE1`.
    mu : float
        Friction coefficient (only narrows ``theta2`` where the linkage cannot close).
    r_obj : float
        Object radius [L], > 0.
    n_theta, n_p : int
        Cells of level 0 (>= 2 each).
    shift : float
        :attr:`PlaneGrid.shift` (fraction of a level-0 cell, in [0, 1)).

    Returns
    -------
    PlaneGrid
    """
    from ..stability import GraspPlane

    g = load_geometry(geometry)
    mu, r_obj = real_scalar("mu", mu), real_scalar("r_obj", r_obj, positive=True)
    n_theta = int_arg("n_theta", n_theta, 2)
    n_p = int_arg("n_p", n_p, 2)
    pl = GraspPlane(g, "3-point", mu, r_obj)
    return PlaneGrid(float(pl.theta_lo), float(pl.theta_top), g.L1, g.L2, n_theta, n_p, shift)


def sim_label(outcome: str, theta2: float, theta2_range: tuple[float, float], object_mode: str = "free",
              p2_over_L2: float = 0.5, *, tip_fraction: float = TIP_FRACTION) -> int:
    """Label bits of a simulated end state (module docstring).

    Parameters
    ----------
    outcome : str
        :attr:`SimResult.outcome <springgrasp.sim.run.SimResult.outcome>`.
    theta2 : float
        Final distal joint angle [rad].
    theta2_range : (float, float)
        Joint limits [rad]; within 1 deg of one counts as on the stop.
    object_mode : {"free", "fixed"}
        With the object fixed in space there is no palm: the distal phalanx
        alone in contact (outcome ``"2-point"``) is the equilibrium of the
        3-point plane (Eq. 17, ``F1 = 0``), both phalanges (``"4-point"``) that
        of the 4-point plane.
    p2_over_L2 : float
        Final distal contact ``p2 / L2``; from ``tip_fraction`` on the
        object is held by the fingertip (:data:`TIP_BIT`).
    tip_fraction : float
        Fingertip threshold, in (0, 1]; default :data:`TIP_FRACTION`.

    Returns
    -------
    int
        ``BIT[grasp type]`` (or ``TIP_BIT[grasp type]`` for a fingertip hold)
        if the outcome is a grasp of that plane off the stop, else 0.
    """
    theta2 = real_scalar("theta2", theta2, finite=False)
    theta2_range = range_arg("theta2_range", theta2_range)
    p2_over_L2 = real_scalar("p2_over_L2", p2_over_L2, finite=False)
    tip_fraction = _tip_fraction(tip_fraction)
    gt = {"2-point": "3-point"}.get(outcome, outcome) if object_mode == "fixed" else outcome
    if gt not in BIT or not math.isfinite(theta2):
        return 0
    if theta2 - theta2_range[0] < _LIMIT_TOL or theta2_range[1] - theta2 < _LIMIT_TOL:
        return 0
    if math.isfinite(p2_over_L2) and p2_over_L2 >= tip_fraction:
        return TIP_BIT[gt]
    return BIT[gt]


def _tip_fraction(x: Any, name: str = "tip_fraction") -> float:
    x = real_scalar(name, x, positive=True)
    if x > 1.0:
        raise InvalidParameterError(name, f"must lie in (0, 1], got {x!r}")
    return x


def record_label(record: dict[str, Any], theta2_range: tuple[float, float], L2: float, object_mode: str = "free", *,
                 tip_fraction: float = TIP_FRACTION) -> int:
    """:func:`sim_label` of a stored record.

    Parameters
    ----------
    record : dict
        A record of :func:`read_records`.
    theta2_range : (float, float)
        Joint limits [rad].
    L2 : float
        Distal phalanx length [L].
    object_mode : {"free", "fixed"}
        See :func:`sim_label`.
    tip_fraction : float
        See :func:`sim_label`.

    Returns
    -------
    int
    """
    L2 = real_scalar("L2", L2, positive=True)
    nan = math.nan
    t2 = nan if record["t2"] is None else record["t2"]
    q = nan if record["p2"] is None else record["p2"] / L2
    return sim_label(record["o"], t2, theta2_range, object_mode, q, tip_fraction=tip_fraction)


def outcome_kind(record: dict[str, Any], theta2_range: tuple[float, float], L2: float, *,
                 tip_fraction: float = TIP_FRACTION) -> str:
    """The outcome of a stored record, saying whether the distal joint ended on its stop or the
    object at the fingertip: ``"2-point (on stop)"``, ``"3-point (fingertip)"``, ``"3-point"``.

    Parameters
    ----------
    record : dict
        A record of :func:`springgrasp.sim.area_campaign.read_records`.
    theta2_range : (float, float)
        Joint limits [rad]; within 1 deg of one counts as on the stop.
    L2 : float
        Distal phalanx length [L].
    tip_fraction : float
        See :func:`sim_label`.

    Returns
    -------
    str
    """
    theta2_range = range_arg("theta2_range", theta2_range)
    L2 = real_scalar("L2", L2, positive=True)
    tip_fraction = _tip_fraction(tip_fraction)
    t2 = math.nan if record["t2"] is None else record["t2"]
    on_stop = math.isfinite(t2) and (t2 - theta2_range[0] < _LIMIT_TOL or theta2_range[1] - t2 < _LIMIT_TOL)
    at_tip = record["p2"] is not None and record["p2"] >= tip_fraction * L2
    return record["o"] + (" (on stop)" if on_stop else " (fingertip)" if at_tip else "")


@dataclass
class AreaResult:
    """Result of :func:`adaptive_area`.

    Attributes
    ----------
    area : dict
        Key of :data:`AREA_MASKS` (grasp type, or grasp type + ``"+tip"``
        with the fingertip holds) -> area of the region [rad].
    error : dict
        Grasp type -> bound of the sampling error [rad]: half the area of the
        finest-level leaves with a neighbour of the other label (every one of
        them misjudged by half its area at worst).
    std_error : dict
        Grasp type -> standard error [rad]: ``a sqrt(n / 12)`` for ``n``
        boundary leaves of area ``a`` (a boundary leaf's centre label misjudges
        its covered fraction by an error uniform in ``[-a/2, a/2]``,
        independently from leaf to leaf).
    labels : dict
        ``(level, i, j)`` -> label of every evaluated cell.
    leaves : list
        ``(level, i, j)`` of the cells not refined.
    n_evaluated : int
        Cells labelled inside the domain.
    """

    area: dict[str, float]
    error: dict[str, float]
    std_error: dict[str, float]
    labels: dict[tuple[int, int, int], int] = field(repr=False)
    leaves: list[tuple[int, int, int]] = field(repr=False)
    n_evaluated: int = 0


def _lookup(labels, l, i, j):
    while l >= 0:
        v = labels.get((l, i, j))
        if v is not None:
            return v
        l, i, j = l - 1, i >> 1, j >> 1
    return None


def _differs(labels, plane, l, i, j, mask=None):
    nt, npp = plane.shape(l)
    me = labels[(l, i, j)]
    for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
        if 0 <= a < nt and 0 <= b < npp:
            v = _lookup(labels, l, a, b)
            if v is not None and ((v ^ me) & (mask if mask is not None else ~0)):
                return True
    return False


#: Seed of the random stream of :func:`seed_points`.
SEED_STREAM = 20261217


def seed_points(plane: PlaneGrid, n: int) -> list[tuple[float, float]]:
    """``n`` random states ``(theta2 [rad], p2 [L])`` of the plane's rectangle
    (uniform, numpy's PCG64 with seed :data:`SEED_STREAM`; the first ``m`` of
    ``n`` are those of ``m``).

    A *seed* is labelled beside the level-0 cells; a cell whose label differs
    from that of a seed inside it is refined down to the finest level, so an
    island of the region smaller than a cell, missed by the centres, is found
    where a seed falls into it (:func:`adaptive_area`).

    Parameters
    ----------
    plane : PlaneGrid
        The plane.
    n : int
        Number of states (>= 0).

    Returns
    -------
    list of (float, float)
    """
    n = int_arg("n", n, 0)
    u = np.random.default_rng(SEED_STREAM).random((n, 2))
    return [(plane.theta_lo + float(a) * (plane.theta_top - plane.theta_lo), float(b) * plane.L2) for a, b in u]


def _adaptive(plane: PlaneGrid, specs: dict[str, tuple], label_fn) -> dict[str, AreaResult] | None:
    """Level-by-level refinement of several label maps at once.

    ``specs``: id -> (levels, checker) or (levels, checker, n_seeds);
    ``label_fn(batch)`` labels a list of ``(id, key, theta2, p2)`` (all ids of
    one level together; ``key`` is ``(level, i, j)``, or ``(-1, k, 0)`` for the
    seed ``k`` of :func:`seed_points`) and returns a list of ints, or None to
    stop (then None is returned).
    """
    nt, npp = plane.shape(0)
    st = {}
    for sid, (lev, checker, *more) in specs.items():
        todo = [(0, i, j) for i in range(nt) for j in range(npp) if not checker or (i + j) % 2 == 0]
        seeds = seed_points(plane, more[0]) if more and more[0] else []
        st[sid] = {"labels": {}, "refined": set(), "todo": todo, "n": 0, "levels": 0 if checker else lev,
                   "seeds": seeds, "seed_labels": {}}
    for l in range(max((s["levels"] for s in st.values()), default=0) + 1):
        batch = []
        for sid, s in st.items():
            for key in s["todo"]:
                t, p = plane.centre(*key)
                if plane.in_domain(t, p):
                    batch.append((sid, key, t, p))
                else:
                    s["labels"][key] = 0
            if l == 0:
                for k, (t, p) in enumerate(s["seeds"]):
                    if plane.in_domain(t, p):
                        batch.append((sid, (-1, k, 0), t, p))
                    else:
                        s["seed_labels"][k] = 0
        labs = label_fn(batch) if batch else []
        if labs is None:
            return None
        for (sid, key, _t, _p), lab in zip(batch, labs):
            if key[0] < 0:
                st[sid]["seed_labels"][key[1]] = int(lab)
            else:
                st[sid]["labels"][key] = int(lab)
            st[sid]["n"] += 1
        for s in st.values():
            nxt = []
            if l < s["levels"]:
                odd = {}  # cells at this level holding a seed of another label
                for k, (t, p) in enumerate(s["seeds"]):
                    key = (l, *plane.cell_of(l, t, p))
                    if key in s["labels"] and s["labels"][key] != s["seed_labels"][k]:
                        odd[key] = True
                for key in s["todo"]:
                    if key in odd or _differs(s["labels"], plane, *key):
                        s["refined"].add(key)
                        _, i, j = key
                        nxt += [(l + 1, 2 * i + a, 2 * j + b) for a in (0, 1) for b in (0, 1)]
            s["todo"] = nxt
    return {sid: _areas_from(plane, s["labels"], s["refined"], s["levels"], s["n"], checker=specs[sid][1])
            for sid, s in st.items()}


def _areas_from(plane, labels, refined, levels, n_eval, checker=False):
    leaves = [k for k in labels if k not in refined]
    w = 2.0 if checker else 1.0  # a checkerboard sample stands for twice its cells
    area, error, se = {}, {}, {}
    a = w * plane.cell_area(levels)
    for gt, mask in AREA_MASKS.items():
        area[gt] = w * sum(plane.cell_area(k[0]) for k in leaves if labels[k] & mask)
        n_b = sum(1 for k in leaves if k[0] == levels and _differs(labels, plane, *k, mask=mask))
        error[gt] = 0.5 * n_b * a
        se[gt] = a * math.sqrt(n_b / 12.0)
    return AreaResult(area, error, se, labels, leaves, n_eval)


def adaptive_area(plane: PlaneGrid, label_fn: Callable[[list[tuple[int, int, int, float, float]]], list[int]],
                  levels: int = 2, *, seeds: int = 0) -> AreaResult:
    """Areas of the labelled regions by adaptive refinement (module docstring).

    Parameters
    ----------
    plane : PlaneGrid
        The cells.
    label_fn : callable
        ``label_fn(cells) -> labels``: ``cells`` is a list of
        ``(level, i, j, theta2, p2)`` inside the domain, the result one int
        label per cell.  Called once per level.
    levels : int
        Refinements (>= 0).
    seeds : int
        Random states labelled beside the level-0 cells (:func:`seed_points`;
        their cells are refined where they disagree); they are passed to
        ``label_fn`` with ``level = -1``.  Default 0.

    Returns
    -------
    AreaResult
    """
    levels = int_arg("levels", levels, 0)
    seeds = int_arg("seeds", seeds, 0)
    out = _adaptive(plane, {"": (levels, False, seeds)}, lambda batch: label_fn([(*k, t, p) for _s, k, t, p in batch]))
    return out[""]


@functools.lru_cache(maxsize=200_000)
def _feasible(theta2: float, p2: float, r_obj: float, gkey: tuple, fixed: bool = False) -> bool:
    return initial_state(theta2, p2, load_geometry(dict(gkey)), r_obj, fixed_object=fixed).feasible


@with_parameters
def coulomb_labeler(geometry: FingerGeometry | None, grasp_type: str, K: float, Ta: float = 1.0, mu: float = 0.5,
                    r_obj: float = 1.5, *, metric: str = "coulomb",
                    trajectory: str = "cylinder", feasible_only: bool = False, object_mode: str = "free",
                    **walk: Any) -> Callable:
    """A ``label_fn`` for :func:`adaptive_area` from :func:`coulomb_outcomes`:
    the grasp type's bit where the motion ends ``stable`` or ``stuck``.

    Parameters
    ----------
    <<geometry, grasp_type, K, Ta, mu, r_obj>>
    metric : {"coulomb", "paper"}
        Sign rule of the friction.
    trajectory : {"cylinder", "fixed_point"}
        Contact trajectory (:func:`springgrasp.sim.analytic.coulomb_outcomes`).
    feasible_only : bool
        Label 0 the states that cannot be set up (:func:`springgrasp.sim.run.initial_state`).
    object_mode : {"free", "fixed"}
        Set-up rule with ``feasible_only``: the object free on the symmetry
        line, or held in space (then only the proximal phalanx limits it).
    **walk :
        ``theta2_range``, ``tip``, ``n_steps`` of :func:`coulomb_outcomes`.

    Returns
    -------
    callable
    """
    g = load_geometry(geometry)
    K, Ta = real_scalar("K", K, nonnegative=True), real_scalar("Ta", Ta, positive=True)
    mu, r_obj = real_scalar("mu", mu, nonnegative=True), real_scalar("r_obj", r_obj, positive=True)
    metric = choice_arg("metric", metric, ("coulomb", "paper"))
    fixed = choice_arg("object_mode", object_mode, ("free", "fixed")) == "fixed"
    bit = BIT[choice_arg("grasp_type", grasp_type, tuple(BIT))]

    def fn(cells):
        t = np.array([c[3] for c in cells])
        p = np.array([c[4] for c in cells])
        o = coulomb_outcomes(t, p, g, grasp_type, K, Ta, mu, r_obj, trajectory=trajectory, metric=metric, **walk)
        lab = np.isin(o, ["stable", "stuck"]).astype(int) * bit
        if feasible_only:
            gkey = tuple(sorted(g.to_dict().items()))
            lab = lab * np.array([_feasible(float(a_), float(b_), float(r_obj), gkey, fixed) for a_, b_ in zip(t, p)])
        return lab.tolist()

    return fn

"""The simulated stability area ``S_sim(K)`` against the analytic ``S(K)`` of Eq. (63).

The paper chooses the spring that maximises the area ``S(K)`` of the
stability region in the grasp-state plane ``(theta2 [rad], p2 / L2)``
(Eq. 63, :func:`springgrasp.stability.stability_area`).  This module measures
the same area on the simulated gripper: the area of the plane from which the
closing of :func:`springgrasp.sim.run.simulate` ends in a stable grasp of the
given type, and runs the campaign that sweeps ``K``.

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
``limit`` category of :mod:`springgrasp.sim.campaign`, not the equilibrium of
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

The campaign
------------
:func:`run_area_campaign` simulates a list of cases ``(mu, Ta, K, variant)``
level by level with a process pool.  Every finished simulation is appended
to a JSON-lines file as one record keyed by case and cell, so an interrupted
campaign keeps its finished cases and continues where it stopped, and the
records do not depend on the number of workers (each simulation is
deterministic; tested).  ``variant`` names a change of
:class:`springgrasp.sim.model.SimParams` (:data:`VARIANTS`) for the halving
checks.
"""
from __future__ import annotations

import functools
import json
import math
import time
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from .._stored import is_stored, missing_file
from .._validation import choice_arg, int_arg, range_arg, real_array, real_list, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from .model import SimParams, theta2_limits
from .run import initial_state, simulate

__all__ = [
    "BIT", "TIP_BIT", "AREA_MASKS", "TIP_FRACTION", "record_label", "VARIANTS", "STUDY_PARAMS", "PlaneGrid", "AreaResult", "Case", "plane_grid", "sim_label", "adaptive_area",
    "coulomb_outcomes", "coulomb_labeler", "WALK_OUTCOMES", "record_key", "run_area_campaign", "read_records", "campaign_areas",
    "default_records_path", "default_study_path", "load_study", "verdict",
    "analytic_curves", "compare_curves", "METRICS",
]

#: Label bit of each grasp type of the stability planes.
BIT = {"3-point": 1, "4-point": 2}
#: Label bit of a closing that ends held by the fingertip (``p2 >= TIP_FRACTION L2``).
TIP_BIT = {"3-point": 4, "4-point": 8}
#: Areas reported: label masks.
AREA_MASKS = {"3-point": 1, "4-point": 2, "3-point+tip": 1 | 4, "4-point+tip": 2 | 8}
#: Contacts beyond this fraction of L2 are at the fingertip.
TIP_FRACTION = 0.99

#: Changes of the settings: the halving checks (one at a time) and the object
#: held fixed in space (one finger, no palm: the assumption of Eq. 18).
VARIANTS = {
    "base": {},
    "timestep/2": {"timestep": 1e-3},
    "damping/2": {"damping": 0.5},
    "closing_rate/2": {"ramp": 4.0},
    "fixed_object": {"fixed_object": True},
}

_LIMIT_TOL = math.radians(1.0)

#: Settings of the campaign: the defaults, and the run ends once the outcome is
#: decided (2 tau unchanged, speeds below 10 settle speeds; see SimParams.decide).
#: On 240 closings (60 states x K = 1, 4, 6, 10) this changed no outcome and no label.
STUDY_PARAMS = SimParams(decide=2.0)


def default_records_path() -> Path:
    """``springgrasp/data/sim_area_records.jsonl`` inside the package."""
    return Path(__file__).resolve().parent.parent / "data" / "sim_area_records.jsonl"


def default_study_path() -> Path:
    """``springgrasp/data/sim_area.json`` inside the package (the analysed campaign)."""
    return Path(__file__).resolve().parent.parent / "data" / "sim_area.json"


def load_study(path: str | PathLike[str] | None = None) -> dict[str, Any]:
    """Read the analysed campaign (``scripts/sim_area_campaign.py --analyse``).

    Parameters
    ----------
    path : path-like, optional
        Default :func:`default_study_path`.

    Returns
    -------
    dict

    Raises
    ------
    InvalidParameterError
        If the file cannot be read or is not a study document.
    """
    from .campaign import read_document

    return read_document(default_study_path() if path is None else path, ("sweeps", "config"), "a study document")


def verdict(compare: dict[str, Any], S_sim_se: Sequence[float], K_values: Sequence[float], metric: str) -> str:
    """Does ``metric`` pick the right spring?  ``"yes"`` if the simulated area
    at its ``K_opt`` is within two standard errors of the largest simulated
    area, ``"no"`` otherwise, ``"untestable"`` if no K gives a simulated
    stable grasp of the type.

    Parameters
    ----------
    compare : dict
        Output of :func:`compare_curves`.
    S_sim_se : sequence of float
        Standard errors of ``S_sim`` on ``K_values`` [rad].
    K_values : sequence of float
        The sweep [N m/rad].
    metric : str
        Key of ``compare["metrics"]``.

    Returns
    -------
    str
    """
    Ks = real_list("K_values", K_values).tolist()
    S_sim_se = real_list("S_sim_se", S_sim_se, nonnegative=True).tolist()
    m = compare["metrics"][metric]
    if not compare["S_sim_max"] > 0 or compare["S_sim_max"] <= 2.0 * S_sim_se[Ks.index(compare["K_opt_sim"])]:
        return "untestable"
    if m["K_opt"] is None:
        return "no"
    i_opt, i_max = Ks.index(m["K_opt"]), Ks.index(compare["K_opt_sim"])
    tol = 2.0 * math.hypot(S_sim_se[i_opt], S_sim_se[i_max])
    return "yes" if compare["S_sim_max"] - m["S_sim_at_K_opt"] <= tol else "no"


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
    """

    theta_lo: float
    theta_top: float
    L1: float
    L2: float
    n_theta: int
    n_p: int

    def __post_init__(self) -> None:
        for name in ("theta_lo", "theta_top"):
            object.__setattr__(self, name, real_scalar(name, getattr(self, name)))
        for name in ("L1", "L2"):
            object.__setattr__(self, name, real_scalar(name, getattr(self, name), positive=True))
        for name in ("n_theta", "n_p"):
            object.__setattr__(self, name, int_arg(name, getattr(self, name), 1))
        if not self.theta_lo < self.theta_top:
            raise InvalidParameterError("theta_top", f"must exceed theta_lo = {self.theta_lo:g}, got {self.theta_top:g}")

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
        return (self.theta_lo + (i + 0.5) * (self.theta_top - self.theta_lo) / nt, (j + 0.5) * self.L2 / npp)

    def in_domain(self, theta2: float, p2: float) -> bool:
        """Whether the state lies in the paper's domain (``C >= 0``)."""
        return p2 * p2 + 2.0 * self.L1 * p2 * math.cos(theta2) >= 0.0

    def to_dict(self) -> dict[str, Any]:
        """The fields as a JSON-serialisable dict."""
        return {"theta_lo": self.theta_lo, "theta_top": self.theta_top, "L1": self.L1, "L2": self.L2,
                "n_theta": self.n_theta, "n_p": self.n_p}


def plane_grid(geometry: FingerGeometry | None = None, mu: float = 0.5, r_obj: float = 1.5, *,
               n_theta: int = 24, n_p: int = 24) -> PlaneGrid:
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
    return PlaneGrid(float(pl.theta_lo), float(pl.theta_top), g.L1, g.L2, n_theta, n_p)


def sim_label(outcome: str, theta2: float, theta2_range: tuple[float, float], object_mode: str = "free",
              p2_over_L2: float = 0.5) -> int:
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
        Final distal contact ``p2 / L2``; from :data:`TIP_FRACTION` on the
        object is held by the fingertip (:data:`TIP_BIT`).

    Returns
    -------
    int
        ``BIT[grasp type]`` (or ``TIP_BIT[grasp type]`` for a fingertip hold)
        if the outcome is a grasp of that plane off the stop, else 0.
    """
    theta2 = real_scalar("theta2", theta2, finite=False)
    theta2_range = range_arg("theta2_range", theta2_range)
    p2_over_L2 = real_scalar("p2_over_L2", p2_over_L2, finite=False)
    gt = {"2-point": "3-point"}.get(outcome, outcome) if object_mode == "fixed" else outcome
    if gt not in BIT or not math.isfinite(theta2):
        return 0
    if theta2 - theta2_range[0] < _LIMIT_TOL or theta2_range[1] - theta2 < _LIMIT_TOL:
        return 0
    if math.isfinite(p2_over_L2) and p2_over_L2 >= TIP_FRACTION:
        return TIP_BIT[gt]
    return BIT[gt]


def record_label(record: dict[str, Any], theta2_range: tuple[float, float], L2: float, object_mode: str = "free") -> int:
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

    Returns
    -------
    int
    """
    L2 = real_scalar("L2", L2, positive=True)
    nan = math.nan
    t2 = nan if record["t2"] is None else record["t2"]
    q = nan if record["p2"] is None else record["p2"] / L2
    return sim_label(record["o"], t2, theta2_range, object_mode, q)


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


def _adaptive(plane: PlaneGrid, specs: dict[str, tuple[int, bool]], label_fn) -> dict[str, AreaResult] | None:
    """Level-by-level refinement of several label maps at once.

    ``specs``: id -> (levels, checker); ``label_fn(batch)`` labels a list of
    ``(id, (level, i, j), theta2, p2)`` (all ids of one level together) and
    returns a list of ints, or None to stop (then None is returned).
    """
    nt, npp = plane.shape(0)
    st = {}
    for sid, (lev, checker) in specs.items():
        todo = [(0, i, j) for i in range(nt) for j in range(npp) if not checker or (i + j) % 2 == 0]
        st[sid] = {"labels": {}, "refined": set(), "todo": todo, "n": 0, "levels": 0 if checker else lev}
    for l in range(max((s["levels"] for s in st.values()), default=0) + 1):
        batch = []
        for sid, s in st.items():
            for key in s["todo"]:
                t, p = plane.centre(*key)
                if plane.in_domain(t, p):
                    batch.append((sid, key, t, p))
                else:
                    s["labels"][key] = 0
        labs = label_fn(batch) if batch else []
        if labs is None:
            return None
        for (sid, key, _t, _p), lab in zip(batch, labs):
            st[sid]["labels"][key] = int(lab)
            st[sid]["n"] += 1
        for s in st.values():
            nxt = []
            if l < s["levels"]:
                for key in s["todo"]:
                    if _differs(s["labels"], plane, *key):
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
                  levels: int = 2) -> AreaResult:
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

    Returns
    -------
    AreaResult
    """
    levels = int_arg("levels", levels, 0)
    out = _adaptive(plane, {"": (levels, False)}, lambda batch: label_fn([(*k, t, p) for _s, k, t, p in batch]))
    return out[""]


#: Outcomes of :func:`coulomb_outcomes`.
WALK_OUTCOMES = ("stable", "stuck", "joint", "tip", "limit", "release", "singular")


def coulomb_outcomes(theta2: Any, p2: Any, geometry: FingerGeometry | None, grasp_type: str, K: float, Ta: float = 1.0,
                     mu: float = 0.5, r_obj: float = 1.5, *, r_contact: float | None = None,
                     friction: str = "coulomb", n_steps: int = 2000) -> np.ndarray:
    """End of the self-adaptive motion with Coulomb friction, for the 3- or
    4-point plane (vectorised over the states).

    The residual ``Q = A p2 - B`` of :func:`springgrasp.equilibrium.residual_coefficients`
    (``Q3 = p1 p2 F1``, Eq. 17; ``Q4`` of Eq. 16 with ``theta1`` from the
    plane's rule, :func:`springgrasp.equilibrium.grasp_theta1`) gives the
    direction: with ``friction="coulomb"`` the state closes (``theta2``
    decreases) if ``Q(+mu) > 0``, opens if ``Q(-mu) < 0``, and otherwise static
    friction holds it (``"stuck"``); with ``"paper"`` the sign of ``Q(+mu)``
    alone decides, as in Eq. (2).  It then moves along the contact
    trajectory ``p2^2 + 2 L1 p2 cos theta2 - 2 L1 r sin theta2 = const``
    (``r = r_contact``: 0 for Eq. 18, ``r_obj`` for the cylinder) on a lattice
    of ``n_steps`` steps of ``theta2`` until ``Q`` changes sign (``"stable"``),
    the contact reaches the joint (``"joint"``, ``p2 <= 0``) or the tip
    (``"tip"``), ``theta2`` leaves the joint limits of the simulated finger
    (``"limit"``), or the distal contact force ``F2 = T2 / p2`` is not positive
    (``"release"``: the spring opens the distal phalanx; Eq. 10).  The same
    rules as :func:`springgrasp.sim.analytic.follow`, which walks the 3-point
    plane only (their outcomes agree on the 3-point plane; tested).

    Parameters
    ----------
    theta2, p2 : array_like
        Initial states [rad], [L].
    geometry : FingerGeometry or None
        ``None`` takes Table 1.
    grasp_type : {"3-point", "4-point"}
        Plane.
    K : float
        Spring stiffness [N m/rad].
    Ta : float
        Motor torque [N m].
    mu : float
        Friction coefficient (>= 0).
    r_obj : float
        Object radius [L].
    r_contact : float, optional
        Radius of the contact trajectory [L]; default ``r_obj``.
    friction : {"coulomb", "paper"}
        Friction rule.
    n_steps : int
        Lattice steps over the joint range.

    Returns
    -------
    ndarray of str
        One of :data:`WALK_OUTCOMES` per state.
    """
    from ..equilibrium import residual_coefficients, transmission_torques

    grasp_type = choice_arg("grasp_type", grasp_type, tuple(BIT))
    friction = choice_arg("friction", friction, ("coulomb", "paper"))
    g = load_geometry(geometry)
    K = real_scalar("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    r = r_obj if r_contact is None else real_scalar("r_contact", r_contact, nonnegative=True)
    n_steps = int_arg("n_steps", n_steps, 4)
    t0, q0 = np.broadcast_arrays(real_array("theta2", theta2), real_array("p2", p2))
    shape = t0.shape
    t0, q0 = t0.ravel(), q0.ravel()
    k = K / Ta
    lo, hi = theta2_limits(g)
    lat = np.linspace(lo, hi, n_steps + 1)
    h = (hi - lo) / n_steps
    L1, L2 = g.L1, g.L2

    def Q(th, pp, m):
        co = residual_coefficients(th, g, grasp_type, mu=m, r_obj=r_obj)
        return (co.A0 + co.A1 * k) * pp - (co.B0 + co.B1 * k)

    def T2(th):
        co = residual_coefficients(th, g, grasp_type, mu=mu, r_obj=r_obj)
        _, _, m21, m22, dg, _ = transmission_torques(co.theta1, th, g)
        return m21 + m22 * dg * k  # Eq. 10 per unit Ta

    lat_Qp, lat_Qm, lat_T2 = Q(lat, 0.0, mu), None, T2(lat)
    co_p = residual_coefficients(lat, g, grasp_type, mu=mu, r_obj=r_obj)
    co_m = residual_coefficients(lat, g, grasp_type, mu=-mu, r_obj=r_obj)
    Ap, Bp = co_p.A0 + co_p.A1 * k, co_p.B0 + co_p.B1 * k
    Am, Bm = co_m.A0 + co_m.A1 * k, co_m.B0 + co_m.B1 * k
    del lat_Qp, lat_Qm
    out = np.full(t0.size, "", dtype=object)
    qp, qm = Q(t0, q0, mu), Q(t0, q0, -mu)
    if friction == "paper":
        d = np.sign(qp)
        use_plus = np.ones(t0.size, bool)
    else:
        d = np.where(qp > 0, 1.0, np.where(qm < 0, -1.0, 0.0))
        use_plus = d >= 0
        out[(d == 0) & np.isfinite(qp) & np.isfinite(qm)] = "stuck"
    out[~np.isfinite(qp) | ~np.isfinite(qm)] = "singular"
    out[(out == "") & ~(T2(t0) > 0)] = "release"
    out[(out == "") & (d == 0)] = "stable"
    Cc = q0 * q0 + 2 * L1 * q0 * np.cos(t0) - 2 * L1 * r * np.sin(t0)
    act = np.flatnonzero(out == "")
    pos = (t0[act] - lo) / h
    step = np.where(d[act] > 0, -1, 1)  # closing: theta2 decreases
    j = np.where(step > 0, np.floor(pos).astype(int) + 1, np.ceil(pos).astype(int) - 1)
    sg = d[act]
    while act.size:
        res = np.full(act.size, "", dtype=object)
        res[(j < 0) | (j > n_steps)] = "limit"
        jj = np.clip(j, 0, n_steps)
        tj = lat[jj]
        disc = (L1 * np.cos(tj)) ** 2 + Cc[act] + 2 * L1 * r * np.sin(tj)
        pj = -L1 * np.cos(tj) + np.sqrt(np.maximum(disc, 0.0))
        res[(res == "") & ((disc < 0) | (pj <= 0))] = "joint"
        res[(res == "") & (pj >= L2)] = "tip"
        res[(res == "") & ~(lat_T2[jj] > 0)] = "release"
        up = use_plus[act]
        Qj = np.where(up, Ap[jj] * pj - Bp[jj], Am[jj] * pj - Bm[jj])
        res[(res == "") & ~np.isfinite(Qj)] = "singular"
        res[(res == "") & (Qj * sg <= 0)] = "stable"
        fin = res != ""
        out[act[fin]] = res[fin]
        keep = ~fin
        act, j, step, sg = act[keep], j[keep] + step[keep], step[keep], sg[keep]
    return out.reshape(shape).astype(str)


@functools.lru_cache(maxsize=200_000)
def _feasible(theta2: float, p2: float, r_obj: float, gkey: tuple, fixed: bool = False) -> bool:
    return initial_state(theta2, p2, load_geometry(dict(gkey)), r_obj, fixed_object=fixed).feasible


def coulomb_labeler(geometry: FingerGeometry | None, grasp_type: str, K: float, Ta: float = 1.0, mu: float = 0.5,
                    r_obj: float = 1.5, *, friction: str = "coulomb",
                    r_contact: float | None = None, feasible_only: bool = False, object_mode: str = "free") -> Callable:
    """A ``label_fn`` for :func:`adaptive_area` from :func:`coulomb_outcomes`:
    the grasp type's bit where the motion ends ``stable`` or ``stuck``.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``None`` takes Table 1.
    grasp_type : {"3-point", "4-point"}
        Plane.
    K : float
        Spring stiffness [N m/rad].
    Ta : float
        Motor torque [N m].
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [L].
    friction : {"coulomb", "paper"}
        Friction rule.
    r_contact : float, optional
        Radius of the contact trajectory [L]; default ``r_obj``.
    feasible_only : bool
        Label 0 the states that cannot be set up (:func:`springgrasp.sim.run.initial_state`).
    object_mode : {"free", "fixed"}
        Set-up rule with ``feasible_only``: the object free on the symmetry
        line, or held in space (then only the proximal phalanx limits it).

    Returns
    -------
    callable
    """
    g = load_geometry(geometry)
    K, Ta = real_scalar("K", K, nonnegative=True), real_scalar("Ta", Ta, positive=True)
    mu, r_obj = real_scalar("mu", mu, nonnegative=True), real_scalar("r_obj", r_obj, positive=True)
    r_contact = None if r_contact is None else real_scalar("r_contact", r_contact, nonnegative=True)
    friction = choice_arg("friction", friction, ("coulomb", "paper"))
    fixed = choice_arg("object_mode", object_mode, ("free", "fixed")) == "fixed"
    bit = BIT[choice_arg("grasp_type", grasp_type, tuple(BIT))]

    def fn(cells):
        t = np.array([c[3] for c in cells])
        p = np.array([c[4] for c in cells])
        o = coulomb_outcomes(t, p, g, grasp_type, K, Ta, mu, r_obj, r_contact=r_contact, friction=friction)
        lab = np.isin(o, ["stable", "stuck"]).astype(int) * bit
        if feasible_only:
            gkey = tuple(sorted(g.to_dict().items()))
            lab = lab * np.array([_feasible(float(a_), float(b_), float(r_obj), gkey, fixed) for a_, b_ in zip(t, p)])
        return lab.tolist()

    return fn


# ----------------------------------------------------------------------------- the campaign
@dataclass(frozen=True)
class Case:
    """One sweep point of the campaign.

    Attributes
    ----------
    mu : float
        Friction coefficient.
    Ta : float
        Motor torque [N m].
    K : float
        Spring stiffness [N m/rad].
    variant : str
        Key of :data:`VARIANTS` (``"base"``: the default settings).
    levels : int
        Refinements of the adaptive area.
    subset : str
        ``"all"`` or ``"checker"`` (level-0 cells with ``i + j`` even only,
        no refinement: the halving checks).
    """

    mu: float
    Ta: float
    K: float
    variant: str = "base"
    levels: int = 2
    subset: str = "all"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mu", real_scalar("mu", self.mu, nonnegative=True))
        object.__setattr__(self, "Ta", real_scalar("Ta", self.Ta, positive=True))
        object.__setattr__(self, "K", real_scalar("K", self.K, nonnegative=True))
        choice_arg("variant", self.variant, tuple(VARIANTS))
        object.__setattr__(self, "levels", int_arg("levels", self.levels, 0))
        choice_arg("subset", self.subset, ("all", "checker"))

    def tag(self) -> str:
        """Case part of the record keys."""
        return f"mu={self.mu!r}|Ta={self.Ta!r}|K={self.K!r}|{self.variant}"


def record_key(case: Case, level: int, i: int, j: int) -> str:
    """Key of one simulation in the records file.

    Parameters
    ----------
    case : Case
        The case.
    level, i, j : int
        The cell.

    Returns
    -------
    str
    """
    return f"{case.tag()}|{level}|{i}|{j}"


def _sim_task(args):
    key, t, p, K, Ta, mu, r_obj, gdict, pdict = args
    r = simulate(t, p, load_geometry(gdict), K=K, Ta=Ta, mu=mu, r_obj=r_obj,
                 params=SimParams(**pdict), record_every=10)
    f = lambda x: None if not math.isfinite(x) else float(f"{x:.9g}")  # noqa: E731
    return {"key": key, "o": r.outcome, "t1": f(r.theta1), "t2": f(r.theta2), "p2": f(r.p2), "y": f(r.y_obj),
            "s": bool(r.settled), "w": round(r.wall_time, 4)}


def read_records(path: str | PathLike[str] | None = None) -> tuple[dict[str, Any] | None, dict[str, dict[str, Any]]]:
    """Header and records of a records file (a truncated last line is ignored).

    Parameters
    ----------
    path : path-like, optional
        JSON-lines file written by :func:`run_area_campaign`; default
        :func:`default_records_path` (the stored campaign).

    Returns
    -------
    (dict or None, dict)
        The header line and the records by key.

    Raises
    ------
    FileNotFoundError
        If the stored campaign is missing (the message names the command that
        regenerates it).
    InvalidParameterError
        (``path``) if another file does not exist.
    """
    path = default_records_path() if path is None else Path(path)
    header, recs = None, {}
    if not path.exists():
        if is_stored(path):
            raise missing_file(path)
        raise InvalidParameterError("path", f"cannot read {str(path)!r}: no such file (a records file is written by "
                                            f"run_area_campaign, or python scripts/sim_area_campaign.py --records PATH)")
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                continue
            if r.get("type") == "header":
                header = r
            elif "key" in r:
                recs[r["key"]] = r
    return header, recs


def _header(plane: PlaneGrid, g: FingerGeometry, r_obj: float, params: SimParams) -> dict[str, Any]:
    return {"type": "header", "plane": plane.to_dict(), "geometry": g.to_dict(), "r_obj": r_obj,
            "params": params.to_dict(), "variants": VARIANTS}


def _pool_map(tasks, workers, on_result):
    if workers <= 1 or len(tasks) < 2:
        for tk in tasks:
            on_result(_sim_task(tk))
        return
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=workers) as ex:
        for res in ex.map(_sim_task, tasks, chunksize=2):
            on_result(res)


def run_area_campaign(
    cases: Iterable[Case],
    path: str | PathLike[str],
    *,
    geometry: FingerGeometry | None = None,
    r_obj: float = 1.5,
    n_theta: int = 24,
    n_p: int = 24,
    params: SimParams | None = None,
    workers: int = 1,
    progress: Callable[[int, int, str], None] | None = None,
    max_new: int | None = None,
) -> dict[str, Any]:
    """Simulate the cases level by level, appending every simulation to ``path``.

    Parameters
    ----------
    cases : iterable of Case
        Sweep points.
    path : path-like
        Records file (JSON lines; created, or continued if it exists with the
        same header).
    geometry : FingerGeometry, optional
        Default Table 1.
    r_obj : float
        Object radius [L].
    n_theta, n_p : int
        Cells of level 0.
    params : SimParams, optional
        Baseline settings (default :data:`STUDY_PARAMS`); the variants change them.
    workers : int
        Worker processes (1: in this process).
    progress : callable, optional
        ``progress(done, total, label)`` after each simulation of a level.
    max_new : int, optional
        Stop after this many new simulations (to test resuming).

    Returns
    -------
    dict
        ``{"areas": {case tag: AreaResult}, "n_new": int, "n_reused": int,
        "wall_time_s": float, "sim_cpu_s": float}``.

    Raises
    ------
    InvalidParameterError
        If the file's header belongs to other settings, or on bad input.
    """
    g = load_geometry(geometry)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    n_theta, n_p = int_arg("n_theta", n_theta, 2), int_arg("n_p", n_p, 2)
    workers = int_arg("workers", workers, 1)
    max_new = None if max_new is None else int_arg("max_new", max_new, 0)
    p0 = STUDY_PARAMS if params is None else params
    if not isinstance(p0, SimParams):
        raise InvalidParameterError("params", f"must be a SimParams, got {type(p0).__name__}")
    cases = list(cases)
    for c in cases:
        if not isinstance(c, Case):
            raise InvalidParameterError("cases", f"must hold Case objects, got {type(c).__name__}")
    mu0 = cases[0].mu if cases else 0.5
    plane = plane_grid(g, mu0, r_obj, n_theta=n_theta, n_p=n_p)
    path = Path(path)
    head = _header(plane, g, r_obj, p0)
    old_head, done = read_records(path) if path.exists() else (None, {})
    head = json.loads(json.dumps(head))
    if old_head is not None:
        same = all(old_head.get(k) == head[k] for k in head if k != "variants")
        ov = old_head.get("variants", {})
        if not same or any(head["variants"].get(k) != v for k, v in ov.items()):
            raise InvalidParameterError("path", f"{str(path)!r} holds records of other settings (header differs)")
    path.parent.mkdir(parents=True, exist_ok=True)
    fh = open(path, "a", encoding="utf-8")
    if old_head is None or old_head.get("variants") != head["variants"]:  # new file, or variants added
        fh.write(json.dumps(head, separators=(",", ":")) + "\n")
        fh.flush()
    lim = theta2_limits(g)
    gd = g.to_dict()
    t0 = time.perf_counter()
    stats = {"new": 0, "reused": 0, "cpu": 0.0, "level": 0}
    by_tag = {c.tag(): c for c in cases}
    pdicts = {c.tag(): p0.replace(**VARIANTS[c.variant]).to_dict() for c in cases}
    feas_cache: dict[tuple, bool] = {}
    fixed = {c.tag(): bool(pdicts[c.tag()]["fixed_object"]) for c in cases}

    def label_fn(batch):
        tasks, keys = [], []
        for tag, key, t, pp in batch:
            fk = (key, fixed[tag])
            if fk not in feas_cache:
                feas_cache[fk] = initial_state(t, pp, g, r_obj, fixed_object=fixed[tag]).feasible
            if not feas_cache[fk]:
                keys.append(None)
                continue
            c = by_tag[tag]
            rk = record_key(c, *key)
            keys.append(rk)
            if rk in done:
                stats["reused"] += 1
            else:
                tasks.append((rk, t, pp, c.K, c.Ta, c.mu, r_obj, gd, pdicts[tag]))
        stop = False
        if max_new is not None and len(tasks) > max_new - stats["new"]:
            tasks, stop = tasks[:max(0, max_new - stats["new"])], True
        n_tasks, cnt = len(tasks), [0]
        label = f"level {stats['level']}"

        def on_result(res):
            fh.write(json.dumps(res, separators=(",", ":")) + "\n")
            fh.flush()
            done[res["key"]] = res
            stats["new"] += 1
            stats["cpu"] += res["w"]
            cnt[0] += 1
            if progress is not None:
                progress(cnt[0], n_tasks, label)

        _pool_map(tasks, workers, on_result)
        stats["level"] += 1
        if stop:
            return None
        return [0 if rk is None else record_label(done[rk], lim, g.L2, "fixed" if fixed[tag] else "free")
                for rk, (tag, *_rest) in zip(keys, batch)]

    try:
        areas = _adaptive(plane, {c.tag(): (c.levels, c.subset == "checker") for c in cases}, label_fn)
    finally:
        fh.close()
    return {"areas": areas or {}, "n_new": stats["new"], "n_reused": stats["reused"],
            "wall_time_s": time.perf_counter() - t0, "sim_cpu_s": stats["cpu"], "complete": areas is not None}


def campaign_areas(path: str | PathLike[str], cases: Iterable[Case], **kw: Any) -> dict[str, AreaResult]:
    """Areas of ``cases`` from a finished records file, without simulating.

    Parameters
    ----------
    path : path-like
        Records file.
    cases : iterable of Case
        The cases (all their simulations must be in the file).
    **kw :
        ``geometry``, ``r_obj``, ``n_theta``, ``n_p``, ``params`` as given to
        :func:`run_area_campaign`.

    Returns
    -------
    dict
        Case tag -> :class:`AreaResult`.

    Raises
    ------
    InvalidParameterError
        If a simulation is missing from the file.
    """
    header, recs = read_records(path)
    if header is None:
        raise InvalidParameterError("path", f"{str(path)!r} is not a records file")
    out = run_area_campaign(cases, path, workers=1, max_new=0, **kw)
    if not out["complete"]:
        raise InvalidParameterError("path", f"{str(path)!r} lacks simulations of these cases")
    return out["areas"]


# ----------------------------------------------------------------------------- the comparison
#: Analytic area curves compared with the simulation (see :func:`analytic_curves`).
METRICS = ("paper", "coulomb", "coulomb_feasible", "paper_feasible")


def analytic_curves(geometry: FingerGeometry | None, K_values: Sequence[float], Ta: float = 1.0, mu: float = 0.5,
                    r_obj: float = 1.5, *, levels: int = 3,
                    object_mode: str = "free") -> dict[str, dict[str, list[float]]]:
    """The analytic areas ``S(K)`` of the 3- and 4-point planes [rad].

    * ``paper`` -- Eq. (63), :func:`springgrasp.stability.stability_area`
      (the book's metric: contact point fixed in space, friction of a closing
      motion);
    * ``coulomb`` -- the Coulomb-aware rule (cylinder trajectory, Coulomb
      friction, release test): :func:`springgrasp.stability.stability_area`
      with ``method="grid", metric="coulomb"`` on 400 x 400 cells;
    * ``coulomb_feasible`` -- the same rule (:func:`coulomb_outcomes`, by
      :func:`adaptive_area`: 24 x 24 cells, ``levels`` refinements), counting
      only the states that can be set up in the simulation (``object_mode``: the object free on the
      symmetry line, or held fixed in space);
    * ``paper_feasible`` -- the paper's motion rule (Eq. 18, ``friction="paper"``)
      counting only those states.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``None`` takes Table 1.
    K_values : sequence of float
        Stiffnesses [N m/rad].
    Ta : float
        Motor torque [N m].
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [L].
    levels : int
        Refinements of the adaptive areas.
    object_mode : {"free", "fixed"}
        Set-up rule of the ``*_feasible`` curves.

    Returns
    -------
    dict
        ``{grasp_type: {metric: [S per K], metric + "_se": [standard error per K]}}``.
    """
    from ..stability import stability_area

    g = load_geometry(geometry)
    Ks = real_list("K_values", K_values, nonnegative=True).tolist()
    Ta, mu = real_scalar("Ta", Ta, positive=True), real_scalar("mu", mu, nonnegative=True)
    r_obj, levels = real_scalar("r_obj", r_obj, positive=True), int_arg("levels", levels, 0)
    choice_arg("object_mode", object_mode, ("free", "fixed"))
    plane = plane_grid(g, mu, r_obj)
    out: dict[str, dict[str, list[float]]] = {}
    for gt in BIT:
        cur: dict[str, list[float]] = {"paper": [float(v) for v in stability_area(g, gt, np.asarray(Ks), Ta, mu, r_obj)]}
        # the engine's Coulomb-aware area (method b, 400 x 400 cells); its sampling error is below 1e-3 rad
        cur["coulomb"] = [float(v) for v in stability_area(g, gt, np.asarray(Ks), Ta, mu, r_obj, method="grid",
                                                           metric="coulomb", n_theta=400)]
        for name, kw in (("coulomb_feasible", {"feasible_only": True, "object_mode": object_mode}),
                         ("paper_feasible", {"feasible_only": True, "friction": "paper", "r_contact": 0.0,
                                             "object_mode": object_mode})):
            res = [adaptive_area(plane, coulomb_labeler(g, gt, K, Ta, mu, r_obj, **kw), levels) for K in Ks]
            cur[name] = [r.area[gt] for r in res]
            cur[name + "_se"] = [r.std_error[gt] for r in res]
        out[gt] = cur
    return out


def compare_curves(K_values: Sequence[float], S_sim: Sequence[float], curves: dict[str, Sequence[float]]) -> dict[str, Any]:
    """``K_opt`` of each curve, the regret of choosing it and its rank correlation with ``S_sim``.

    Parameters
    ----------
    K_values : sequence of float
        Stiffnesses [N m/rad] of the sweep.
    S_sim : sequence of float
        Simulated areas [rad].
    curves : dict
        Metric name -> analytic areas [rad] on the same ``K_values``.

    Returns
    -------
    dict
        ``K_opt_sim``, ``S_sim_max`` and per metric ``K_opt``, ``S_sim_at_K_opt``,
        ``regret`` (``S_sim(K_opt) / max S_sim``; None if ``S_sim`` is 0
        everywhere) and ``spearman`` (None if a curve is constant).
    """
    Ks = real_list("K_values", K_values)
    ss = real_list("S_sim", S_sim)
    if ss.shape != Ks.shape:
        raise InvalidParameterError("S_sim", f"must have one value per K ({Ks.size}), got {ss.size}")
    curves = {name: real_list(f"curves[{name!r}]", cur) for name, cur in curves.items()}
    from scipy.stats import spearmanr

    smax = float(ss.max())
    out: dict[str, Any] = {"K_opt_sim": float(Ks[int(np.argmax(ss))]) if smax > 0 else None, "S_sim_max": smax,
                           "metrics": {}}
    for name, cur in curves.items():
        c = np.asarray(cur, dtype=float)
        i = int(np.argmax(c))
        rho = None
        if np.ptp(c) > 0 and np.ptp(ss) > 0:
            rho = float(spearmanr(c, ss).statistic)
        out["metrics"][name] = {"K_opt": float(Ks[i]) if c.max() > 0 else None, "S_sim_at_K_opt": float(ss[i]),
                                "regret": float(ss[i] / smax) if smax > 0 else None, "spearman": rho}
    return out


"""Closings from the two set-ups that lie on curves of the grasp-state plane:
the object resting on the palm, and the object touching both phalanges.

The free object of the area campaign starts where Eq. (20) puts it for the
contact state ``(theta2, p2)``, which is above the palm everywhere except on
one curve.  Two set-ups of a real grasp are curves of the plane:

* ``"palm"`` -- the object rests on the palm (``Y_obj = r_obj``) and the
  distal phalanx touches it: for each ``theta2`` the ``p2`` at which Eq. (20)
  gives ``Y_obj = r_obj`` (the start of a 3-point grasp: palm and distal
  phalanx in contact);
* ``"four_point"`` -- the object touches the proximal and the distal phalanx
  (both phalanges tangent to the circle): ``p2 = r_obj tan(theta2 / 2)``, the
  proximal contact at ``L1 - p2`` from O1 (the start of a 4-point grasp).

:func:`start_curve` samples such a curve at ``n`` values of ``theta2``
(the midpoints of ``n`` equal cells of the ``theta2`` range where the set-up
exists); :func:`run_start_curves` simulates the closings of a list of cases
from it (records as in :mod:`springgrasp.sim.area_campaign`, resumable), and
:func:`curve_measure` gives the measure of the starts that end in a grasp, in
rad of ``theta2`` (the 1-D counterpart of the area ``S_sim``).
"""
from __future__ import annotations

import functools
import math
import time
from concurrent.futures import Executor
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np
from scipy.optimize import brentq

from .._validation import choice_arg, int_arg, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from .area import AREA_MASKS, record_label
from .area_campaign import STUDY_PARAMS, VARIANTS, Case, _append_to, _pool_map, _records_of, _write_line, read_records
from .model import SimParams, theta2_limits
from .run import _initial_state

__all__ = ["SETUPS", "StartCurve", "start_curve", "run_start_curves", "curve_measure", "metric_curve_measure"]

#: The set-ups on curves of the plane (module docstring).
SETUPS = ("palm", "four_point")
_SCAN = 801  # theta2 values of the scan that finds where a set-up exists


@dataclass(frozen=True)
class StartCurve:
    """Starts of a set-up at ``n`` values of ``theta2``.

    Attributes
    ----------
    setup : str
        One of :data:`SETUPS`.
    theta2 : ndarray
        Distal joint angles [rad] (cell midpoints).
    p2 : ndarray
        Distal contact of each start [L] (NaN where the set-up has no start).
    feasible : ndarray of bool
        Whether the start can be set up (:func:`springgrasp.sim.run.initial_state`).
    width : float
        ``theta2`` width of a cell [rad]: a start stands for it.
    theta2_range : (float, float)
        Where the set-up exists [rad].
    """

    setup: str
    theta2: np.ndarray
    p2: np.ndarray
    feasible: np.ndarray
    width: float
    theta2_range: tuple[float, float]


def _p2_of(setup: str, theta2: float, g: FingerGeometry, r: float) -> float:
    if setup == "four_point":
        p2 = r * math.tan(0.5 * theta2)
        return p2 if 0.0 < p2 < min(g.L2, g.L1) else math.nan
    # palm: Y_obj(p2) = r_obj on (0, L2)
    def dy(p):
        s = _initial_state(theta2, p, g, r, True)  # "fixed" so that a pose below the palm is returned too
        return s.y_obj - r if math.isfinite(s.y_obj) else math.nan
    ps = np.linspace(1e-6, g.L2 * (1 - 1e-9), 17)
    ys = [dy(float(p)) for p in ps]
    for a, b, ya, yb in zip(ps[:-1], ps[1:], ys[:-1], ys[1:]):
        if math.isfinite(ya) and math.isfinite(yb) and ya < 0.0 <= yb:
            root = brentq(dy, float(a), float(b), xtol=1e-14, rtol=4 * np.finfo(float).eps)
            return float(root)
    return math.nan


def _start(setup: str, theta2: float, g: FingerGeometry, r: float) -> tuple[float, bool]:
    p2 = _p2_of(setup, theta2, g, r)
    if not math.isfinite(p2):
        return p2, False
    s = _initial_state(theta2, p2, g, r, False)
    if not s.feasible and setup == "palm" and s.y_obj < r:
        # on the palm to rounding: the root's Y_obj may lie an ulp below r_obj
        s = _initial_state(theta2, p2 * (1 + 1e-12), g, r, False)
        p2 = p2 * (1 + 1e-12)
    return p2, bool(s.feasible)


def start_curve(setup: str, geometry: FingerGeometry | None = None, r_obj: float = 1.5, *, n: int = 64) -> StartCurve:
    """The starts of ``setup`` at ``n`` values of ``theta2`` (module docstring).

    Parameters
    ----------
    setup : {"palm", "four_point"}
        The set-up.
    geometry : FingerGeometry or None
        ``None`` takes Table 1.
    r_obj : float
        Object radius [L].
    n : int
        Starts (>= 2).

    Returns
    -------
    StartCurve

    Raises
    ------
    InvalidParameterError
        On bad input, or (``setup``) if the set-up has no start for this finger and object.
    """
    setup = choice_arg("setup", setup, SETUPS)
    g = load_geometry(geometry)
    r = real_scalar("r_obj", r_obj, positive=True)
    n = int_arg("n", n, 2)
    return _start_curve(setup, tuple(sorted(g.to_dict().items())), r, n)


@functools.lru_cache(maxsize=64)
def _start_curve(setup: str, gkey: tuple, r: float, n: int) -> StartCurve:
    g = load_geometry(dict(gkey))
    lo, hi = theta2_limits(g)
    scan = np.linspace(lo, hi, _SCAN)
    ok = [t for t in scan if _start(setup, float(t), g, r)[1]]
    if not ok:
        raise InvalidParameterError("setup", f"{setup!r} has no start for r_obj = {r:g}")
    step = scan[1] - scan[0]
    a, b = max(lo, ok[0] - 0.5 * step), min(hi, ok[-1] + 0.5 * step)
    w = (b - a) / n
    th = a + (np.arange(n) + 0.5) * w
    starts = [_start(setup, float(t), g, r) for t in th]
    return StartCurve(setup, th, np.array([s[0] for s in starts]), np.array([s[1] for s in starts]), float(w),
                      (float(a), float(b)))


def _key(setup: str, case: Case, k: int) -> str:
    return f"{setup}|{case.sim_tag()}|{k}"


def run_start_curves(setups: Iterable[str], cases: Iterable[Case], path: str | PathLike[str], *,
                     geometry: FingerGeometry | None = None, r_obj: float = 1.5, n: int = 64,
                     params: SimParams | None = None, workers: int = 1, executor: Executor | None = None,
                     progress: Callable[[int, int, str], None] | None = None) -> dict[str, Any]:
    """Simulate the closings of ``cases`` from the starts of ``setups``, appending every one to ``path``.

    Parameters
    ----------
    setups : iterable of str
        Keys of :data:`SETUPS`.
    cases : iterable of Case
        The stiffnesses and variants (their ``levels``, ``subset`` and
        ``seeds`` do not apply).
    path : path-like
        Records file (JSON lines; continued if it exists with the same header).
    geometry : FingerGeometry, optional
        Default Table 1.
    r_obj : float
        Object radius [L].
    n : int
        Starts per curve.
    params : SimParams, optional
        Base settings (default :data:`~springgrasp.sim.area_campaign.STUDY_PARAMS`).
    workers : int
        Processes of the local pool.
    executor : concurrent.futures.Executor, optional
        Run on this executor instead.
    progress : callable, optional
        ``progress(done, total, label)``.

    Returns
    -------
    dict
        ``{"n_new", "n_reused", "wall_time_s", "sim_cpu_s"}``.
    """
    setups = [choice_arg("setups", s, SETUPS) for s in setups]
    g = load_geometry(geometry)
    r = real_scalar("r_obj", r_obj, positive=True)
    n = int_arg("n", n, 2)
    workers = int_arg("workers", workers, 1)
    p0 = STUDY_PARAMS if params is None else params
    if not isinstance(p0, SimParams):
        raise InvalidParameterError("params", f"must be a SimParams, got {type(p0).__name__}")
    if executor is not None and not isinstance(executor, Executor):
        raise InvalidParameterError("executor", f"must be a concurrent.futures.Executor, got {type(executor).__name__}")
    cases = list(cases)
    path = Path(path)
    head, old, done = _records_of(path, {"type": "header", "kind": "start curves", "geometry": g.to_dict(), "r_obj": r,
                                         "n": n, "params": p0.to_dict(), "variants": VARIANTS})
    t0 = time.perf_counter()
    tasks = []
    gd = g.to_dict()
    for s in setups:
        cur = start_curve(s, g, r, n=n)
        for c in cases:
            pd = p0.replace(**VARIANTS[c.variant]).to_dict()
            for k, (t, p, ok) in enumerate(zip(cur.theta2, cur.p2, cur.feasible)):
                key = _key(s, c, k)
                if ok and key not in done:
                    tasks.append((key, float(t), float(p), c.K, c.Ta, c.mu, r, gd, pd))
    stats = {"new": 0, "cpu": 0.0}
    with _append_to(path, head, old) as fh:
        def on_result(res):
            _write_line(fh, res)
            stats["new"] += 1
            stats["cpu"] += res["w"]
            if progress is not None:
                progress(stats["new"], len(tasks), "start curves")

        _pool_map(tasks, workers, on_result, executor)
    return {"n_new": stats["new"], "n_reused": len(done), "wall_time_s": time.perf_counter() - t0,
            "sim_cpu_s": stats["cpu"]}


def curve_measure(setup: str, case: Case, path: str | PathLike[str], *, geometry: FingerGeometry | None = None,
                  r_obj: float = 1.5, n: int = 64) -> dict[str, Any]:
    """Measure of the starts of ``setup`` that end in each grasp, from the records [rad].

    Parameters
    ----------
    setup : {"palm", "four_point"}
        The set-up.
    case : Case
        The stiffness and variant (``case.tip``: the fingertip threshold).
    path : path-like
        Records file of :func:`run_start_curves`.
    geometry, r_obj, n :
        As given to :func:`run_start_curves`.

    Returns
    -------
    dict
        ``{"measure": {key of AREA_MASKS: rad}, "se": {...}, "n": starts
        simulated, "outcomes": {outcome: count}, "theta2_range": (lo, hi)}``;
        the standard error counts the label changes along the curve (each
        misplaces its boundary by up to a cell, uniformly: ``w / sqrt(12)`` each).

    Raises
    ------
    InvalidParameterError
        If a closing is missing from the records.
    """
    g = load_geometry(geometry)
    cur = start_curve(setup, g, r_obj, n=n)
    _, recs = read_records(path)
    lim = theta2_limits(g)
    labels, outcomes = [], {}
    for k, ok in enumerate(cur.feasible):
        if not ok:
            labels.append(0)
            continue
        rec = recs.get(_key(cur.setup, case, k))
        if rec is None:
            raise InvalidParameterError("path", f"{str(path)!r} lacks the closing {_key(cur.setup, case, k)!r}")
        outcomes[rec["o"]] = outcomes.get(rec["o"], 0) + 1
        labels.append(record_label(rec, lim, g.L2, tip_fraction=case.tip))
    return _measures(labels, cur) | {"n": int(cur.feasible.sum()), "outcomes": outcomes}


def _measures(labels: list[int], cur: StartCurve) -> dict[str, Any]:
    m, se = {}, {}
    for gt, mask in AREA_MASKS.items():
        on = [bool(lab & mask) for lab in labels]
        m[gt] = cur.width * sum(on)
        se[gt] = cur.width * math.sqrt(sum(a != b for a, b in zip(on[:-1], on[1:])) / 12.0)
    return {"measure": m, "se": se, "theta2_range": cur.theta2_range}


def metric_curve_measure(setup: str, grasp_type: str, K: float, *, metric: str = "paper",
                         geometry: FingerGeometry | None = None, Ta: float = 1.0, mu: float = 0.5,
                         r_obj: float = 1.5, n: int = 64) -> dict[str, Any]:
    """Measure of the starts of ``setup`` that a metric predicts stable [rad].

    The paper's metric (``"paper"``: the fixed contact point of Eq. 18, the
    paper's sign of friction) and the Coulomb-aware one (``"coulomb"``) label
    each start with :func:`springgrasp.sim.area.coulomb_labeler`, as the
    ``*_feasible`` curves of :func:`springgrasp.sim.compare.analytic_curves`.

    Parameters
    ----------
    setup : {"palm", "four_point"}
        The set-up.
    grasp_type : {"3-point", "4-point"}
        Plane of the metric.
    K : float
        Spring stiffness [N m/rad].
    metric : {"paper", "coulomb"}
        The metric.
    geometry, Ta, mu, r_obj, n :
        Finger, motor torque [N m], friction, object radius [L], starts.

    Returns
    -------
    dict
        ``{"measure": rad, "se": rad}``.
    """
    from .area import coulomb_labeler

    metric = choice_arg("metric", metric, ("paper", "coulomb"))
    g = load_geometry(geometry)
    cur = start_curve(setup, g, r_obj, n=n)
    kw = {"metric": "paper", "trajectory": "fixed_point"} if metric == "paper" else {}
    fn = coulomb_labeler(g, grasp_type, K, Ta, mu, r_obj, feasible_only=True, **kw)
    cells = [(0, k, 0, float(t), float(p)) for k, (t, p, ok) in enumerate(zip(cur.theta2, cur.p2, cur.feasible)) if ok]
    lab = iter(fn(cells) if cells else [])
    labels = [next(lab) if ok else 0 for ok in cur.feasible]
    res = _measures(labels, cur)
    return {"measure": res["measure"][grasp_type], "se": res["se"][grasp_type]}

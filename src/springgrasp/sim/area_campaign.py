"""The campaign of simulated areas ``S_sim(K)``: a resumable process pool
whose every simulation is a record of a JSON-lines file.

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

import json
import math
import os
import time
from concurrent.futures import Executor
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any, Callable, Iterable

from .._stored import is_stored, missing_file, stored_path
from .._validation import choice_arg, int_arg, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from .area import TIP_FRACTION, AreaResult, PlaneGrid, _adaptive, _tip_fraction, plane_grid, record_label
from .model import SimParams, theta2_limits
from .run import initial_state, simulate

__all__ = ["VARIANTS", "STUDY_PARAMS", "Case", "record_key", "run_area_campaign", "read_records", "campaign_areas",
           "default_records_path"]

#: Changes of the settings: the halving checks (one at a time), the object
#: held fixed in space (one finger, no palm: the assumption of Eq. 18), every
#: closing run to rest (no early decision), the load protocols of
#: :attr:`SimParams.load <springgrasp.sim.model.SimParams>` and the second engine.
VARIANTS = {
    "base": {},
    "timestep/2": {"timestep": 1e-3},
    "damping/2": {"damping": 0.5},
    "closing_rate/2": {"ramp": 4.0},
    "fixed_object": {"fixed_object": True},
    "to_rest": {"decide": 0.0},
    "ta_ramp": {"load": "ta_ramp"},
    "step": {"load": "step"},
    "pymunk": {"engine": "pymunk"},
}

#: Settings of the campaign: the defaults, and the run ends once the outcome is
#: decided (2 tau unchanged, speeds below 10 settle speeds; see SimParams.decide).
#: On 240 closings (60 states x K = 1, 4, 6, 10) this changed no outcome and no label.
STUDY_PARAMS = SimParams(decide=2.0)


def default_records_path() -> Path:
    """``data/records/sim_area_records.jsonl`` of a checkout of the repository (not in the wheel)."""
    return stored_path("sim_area_records.jsonl")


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
    tip : float
        Fingertip threshold of the labels (:func:`springgrasp.sim.area.sim_label`);
        a label setting only: cases that differ in it share their simulations.
    seeds : int
        Random states labelled beside the level-0 cells, whose cells are
        refined where they disagree (:func:`springgrasp.sim.area.seed_points`).
    """

    mu: float
    Ta: float
    K: float
    variant: str = "base"
    levels: int = 2
    subset: str = "all"
    tip: float = TIP_FRACTION
    seeds: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "mu", real_scalar("mu", self.mu, nonnegative=True))
        object.__setattr__(self, "Ta", real_scalar("Ta", self.Ta, positive=True))
        object.__setattr__(self, "K", real_scalar("K", self.K, nonnegative=True))
        choice_arg("variant", self.variant, tuple(VARIANTS))
        object.__setattr__(self, "levels", int_arg("levels", self.levels, 0))
        choice_arg("subset", self.subset, ("all", "checker"))
        object.__setattr__(self, "tip", _tip_fraction(self.tip, "tip"))
        object.__setattr__(self, "seeds", int_arg("seeds", self.seeds, 0))

    def sim_tag(self) -> str:
        """Case part of the record keys (what is simulated)."""
        return f"mu={self.mu!r}|Ta={self.Ta!r}|K={self.K!r}|{self.variant}"

    def tag(self) -> str:
        """Name of the case: :meth:`sim_tag` and the label settings that differ from the defaults."""
        return (self.sim_tag() + ("" if self.tip == TIP_FRACTION else f"|tip={self.tip!r}")
                + (f"|seeds={self.seeds}" if self.seeds else ""))


def record_key(case: Case, level: int, i: int, j: int) -> str:
    """Key of one simulation in the records file.

    Parameters
    ----------
    case : Case
        The case.
    level, i, j : int
        The cell (``level = -1``: the seed ``i`` of
        :func:`springgrasp.sim.area.seed_points`, ``j = 0``).

    Returns
    -------
    str
    """
    return f"{case.sim_tag()}|{level}|{i}|{j}"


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


def _records_of(path: Path, head: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any] | None, dict[str, Any]]:
    """``head`` as JSON gives it back, the header and records already in ``path``; refuses a file of
    other settings (a header that differs in anything but added variants)."""
    head = json.loads(json.dumps(head))
    old_head, done = read_records(path) if path.exists() else (None, {})
    if old_head is not None:
        same = all(old_head.get(k) == head[k] for k in head if k != "variants")
        ov = old_head.get("variants", {})
        if not same or any(head["variants"].get(k) != v for k, v in ov.items()):
            raise InvalidParameterError("path", f"{str(path)!r} holds records of other settings (header differs)")
    return head, old_head, done


def _append_to(path: Path, head: dict[str, Any], old_head: dict[str, Any] | None):
    """``path`` opened for appending records; the header written if the file is new or its variants grew."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fh = open(path, "a", encoding="utf-8")
    if old_head is None or old_head.get("variants") != head["variants"]:
        _write_line(fh, head)
    return fh


def _write_line(fh, obj: dict[str, Any]) -> None:
    fh.write(json.dumps(obj, separators=(",", ":")) + "\n")
    fh.flush()


def _pool_map(tasks, workers, on_result, executor=None):
    if executor is not None:
        for res in executor.map(_sim_task, tasks):
            on_result(res)
        return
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
    shift: float = 0.0,
    params: SimParams | None = None,
    workers: int = 1,
    executor: Executor | None = None,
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
    shift : float
        :attr:`PlaneGrid.shift <springgrasp.sim.area.PlaneGrid>` (0.5: the half-cell-shifted grid).
    params : SimParams, optional
        Baseline settings (default :data:`STUDY_PARAMS`); the variants change them.
    workers : int
        Worker processes of the local process pool (1: in this process).
    executor : concurrent.futures.Executor, optional
        Run the simulations on this executor instead (any
        ``concurrent.futures.Executor``: a process pool, or a Dask cluster's
        ``distributed.Client(...).get_executor()``); ``workers`` is then
        ignored.  Each simulation is deterministic, so the records do not
        depend on where they ran (tested on a Dask ``LocalCluster``).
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
    plane = plane_grid(g, mu0, r_obj, n_theta=n_theta, n_p=n_p, shift=shift)
    if executor is not None and not isinstance(executor, Executor):
        raise InvalidParameterError("executor", f"must be a concurrent.futures.Executor, got {type(executor).__name__}")
    path = Path(path)
    head, old_head, done = _records_of(path, _header(plane, g, r_obj, p0))
    if max_new == 0:  # a reading of the records (campaign_areas): nothing is written
        if old_head is None:
            raise InvalidParameterError("path", f"{str(path)!r} is not a records file")
        fh = open(os.devnull, "w", encoding="utf-8")
    else:
        fh = _append_to(path, head, old_head)
    lim = theta2_limits(g)
    gd = g.to_dict()
    t0 = time.perf_counter()
    stats = {"new": 0, "reused": 0, "cpu": 0.0, "level": 0}
    by_tag = {c.tag(): c for c in cases}
    pdicts = {c.tag(): p0.replace(**VARIANTS[c.variant]).to_dict() for c in cases}
    feas_cache: dict[tuple, bool] = {}
    fixed = {c.tag(): bool(pdicts[c.tag()]["fixed_object"]) for c in cases}

    def label_fn(batch):
        tasks, keys, queued = [], [], set()  # cases that differ only in label settings share a simulation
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
            if rk in done or rk in queued:
                stats["reused"] += 1
            else:
                queued.add(rk)
                tasks.append((rk, t, pp, c.K, c.Ta, c.mu, r_obj, gd, pdicts[tag]))
        stop = False
        if max_new is not None and len(tasks) > max_new - stats["new"]:
            tasks, stop = tasks[:max(0, max_new - stats["new"])], True
        n_tasks, cnt = len(tasks), [0]
        label = f"level {stats['level']}"

        def on_result(res):
            _write_line(fh, res)
            done[res["key"]] = res
            stats["new"] += 1
            stats["cpu"] += res["w"]
            cnt[0] += 1
            if progress is not None:
                progress(cnt[0], n_tasks, label)

        _pool_map(tasks, workers, on_result, executor)
        stats["level"] += 1
        if stop:
            return None
        return [0 if rk is None else record_label(done[rk], lim, g.L2, "fixed" if fixed[tag] else "free",
                                                  tip_fraction=by_tag[tag].tip)
                for rk, (tag, *_rest) in zip(keys, batch)]

    try:
        areas = _adaptive(plane, {c.tag(): (c.levels, c.subset == "checker", c.seeds) for c in cases}, label_fn)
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

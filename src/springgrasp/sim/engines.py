"""The gripper simulated by two physics engines, MuJoCo (:mod:`springgrasp.sim.model`) and pymunk
(:mod:`springgrasp.sim.pymunk_gripper`): the stored comparison.

``springgrasp/data/sim_engines.json`` (``scripts/sim_engines.py``) holds, for the study's settings
(:data:`~springgrasp.sim.area_campaign.STUDY_PARAMS`, mu 0.5, Ta 1, r_obj 1.5, object free), the
cell-by-cell agreement of the two engines on the level-0 cells of the grasp-state plane, pymunk's
``S_sim(K)`` beside MuJoCo's, pymunk's halving checks, the throughput of both engines and notes on
the cells where they disagree.  pymunk's simulations are stored in
``data/records/sim_area_pymunk_records.jsonl`` (a checkout of the repository)
(:func:`~springgrasp.sim.area_campaign.read_records`).
"""
from __future__ import annotations

import math
from os import PathLike
from pathlib import Path
from typing import Any

from .._stored import stored_path
from .documents import read_document

__all__ = ["default_engines_path", "default_pymunk_records_path", "load_engine_comparison", "end_state_comparison",
           "END_STATE_QUANTILES"]

#: Quantiles of the end-state differences reported by :func:`end_state_comparison`.
END_STATE_QUANTILES = (0.5, 0.9, 0.99, 1.0)
#: Thresholds of the counts of large end-state differences: theta2 [rad], p2 [L], Y_obj [L].
_LARGE = {"theta2": (math.radians(1.0), math.radians(10.0)), "p2": (0.01, 0.05), "y": (0.01, 0.05)}


def default_engines_path() -> Path:
    """``springgrasp/data/sim_engines.json`` inside the package."""
    return stored_path("sim_engines.json")


def default_pymunk_records_path() -> Path:
    """``data/records/sim_area_pymunk_records.jsonl`` of a checkout of the repository (pymunk's records)."""
    return stored_path("sim_area_pymunk_records.jsonl")


def load_engine_comparison(path: str | PathLike[str] | None = None) -> dict[str, Any]:
    """Read the comparison of the two physics engines (``scripts/sim_engines.py --summary``).

    Parameters
    ----------
    path : path-like, optional
        Default :func:`default_engines_path`.

    Returns
    -------
    dict
        ``config`` (settings, pymunk's solver settings :data:`~springgrasp.sim.pymunk_gripper.SOLVER`),
        ``agreement`` (K -> ``n`` level-0 cells, ``same_outcome``, ``same_label``, ``label_confusion``
        ``"mujoco->pymunk"`` -> count of the label bits of :func:`~springgrasp.sim.area.sim_label`,
        ``outcome_confusion``), ``S_sim`` (K -> pymunk's and MuJoCo's areas [rad] of the 3- and
        4-point planes with and without fingertip holds and their standard errors, at the same
        refinement), ``halving`` (variant -> K -> cells, changed labels and outcomes),
        ``decide_check`` (pymunk without the early decision: K -> cells, changed labels and outcomes),
        ``link_mass_check`` (pymunk with links of other masses), ``throughput`` (sims per second
        per core of each engine, with the load average), ``notes`` (the model's choices, and why
        the engines disagree where they do) and ``end_states`` (:func:`end_state_comparison` of the
        two engines' records).

    Raises
    ------
    InvalidParameterError
        If the file cannot be read or is not an engine comparison.
    FileNotFoundError
        If the stored file is missing (the message names the command that writes it).
    """
    return read_document(default_engines_path() if path is None else path,
                         ("config", "agreement", "S_sim", "halving", "throughput", "notes"), "an engine comparison")


def _dist(values: list[float]) -> dict[str, Any]:
    import numpy as np

    v = np.abs(np.asarray(values, dtype=float))
    if v.size == 0:
        return {"n": 0}
    return {"n": int(v.size), **{f"q{int(round(100 * q))}": float(np.quantile(v, q)) for q in END_STATE_QUANTILES}}


def end_state_comparison(mujoco_records: dict[str, dict[str, Any]], pymunk_records: dict[str, dict[str, Any]], *,
                         geometry: Any = None, variant: str = "base") -> dict[str, Any]:
    """The two engines' closings from the same starts compared on their end states, and on the
    cells whose outcome changes with K.

    Every key simulated by both engines (same case, same cell, settings ``variant``) is a pair.
    For each pair the differences ``dtheta2 = theta2_pymunk - theta2_mujoco`` [rad],
    ``dp2`` [L] (where both end with a distal contact) and ``dY`` [L] (the object's height) are
    taken; their absolute values are summarised by quantiles (:data:`END_STATE_QUANTILES`) and by
    counts above thresholds (1 and 10 deg; 0.01 and 0.05 L), over all pairs and per pair of
    outcome kinds (:func:`springgrasp.sim.area.outcome_kind`, which tells a 2-point closing on its
    stop from a pinch off it).  A cell whose MuJoCo outcome kind changes between two consecutive K
    of the sweep carries the information of S_sim(K); for those cells the agreement is counted
    per K and the K step at which each engine changes is compared.

    Parameters
    ----------
    mujoco_records, pymunk_records : dict
        Records by key (:func:`springgrasp.sim.area_campaign.read_records`).
    geometry : Finger, optional
        The finger of both files; default Table 1.
    variant : str
        Settings variant of the compared records.

    Returns
    -------
    dict
        ``n_pairs``, ``all`` (field -> quantiles), ``large`` (field -> threshold -> count),
        ``by_kind`` (``"mujoco kind | pymunk kind"`` -> ``n`` and the field quantiles),
        ``largest`` (the 10 pairs of the same outcome kind whose theta2 differ most), and
        ``changing_cells`` (``n_cells``, ``n_pairs``, ``same_kind``, ``same_label``,
        ``same_step``: cells whose kind changes at the same K step in both engines,
        ``n_changes_mujoco``, ``n_changes_pymunk``).
    """
    from collections import Counter, defaultdict

    from ..geometry import load_geometry
    from .area import outcome_kind, record_label
    from .model import theta2_limits

    g = load_geometry(geometry)
    lim, L2 = theta2_limits(g), g.L2

    def cell(key):
        parts = key.split("|")
        return parts[3], float(parts[2].split("=")[1]), "|".join(parts[4:7])

    pairs = sorted(k for k in mujoco_records if k in pymunk_records and cell(k)[0] == variant)
    diffs: dict[str, list[float]] = {"theta2": [], "p2": [], "y": []}
    by_kind: dict[str, dict[str, list[float]]] = defaultdict(lambda: {"theta2": [], "p2": [], "y": []})
    same_kind_t2 = []
    for k in pairs:
        a, b = mujoco_records[k], pymunk_records[k]
        ka, kb = outcome_kind(a, lim, L2), outcome_kind(b, lim, L2)
        grp = by_kind[f"{ka} | {kb}"]
        for f, rf in (("theta2", "t2"), ("p2", "p2"), ("y", "y")):
            if a[rf] is not None and b[rf] is not None:
                d = b[rf] - a[rf]
                diffs[f].append(d)
                grp[f].append(d)
                if f == "theta2" and ka == kb:
                    same_kind_t2.append((abs(d), k, ka))
    large = {f: {f"{t:.4g}": int(sum(abs(d) > t for d in diffs[f])) for t in ts} for f, ts in _LARGE.items()}
    kinds = {name: {"n": max(len(v["theta2"]), len(v["y"])), **{f: _dist(v[f]) for f in v}}
             for name, v in sorted(by_kind.items())}
    same_kind_t2.sort(reverse=True)
    largest = [{"key": k, "kind": kind, "dtheta2_deg": math.degrees(d)} for d, k, kind in same_kind_t2[:10]]
    # the cells whose MuJoCo outcome kind changes with K
    sweep: dict[str, dict[float, str]] = defaultdict(dict)
    for k in pairs:
        _, K, c = cell(k)
        sweep[c][K] = k
    n_cells = n_p = same_kind = same_label = same_step = ch_mj = ch_pm = 0
    confusion: Counter = Counter()
    for c, byK in sweep.items():
        Ks = sorted(byK)
        km = [outcome_kind(mujoco_records[byK[K]], lim, L2) for K in Ks]
        kp = [outcome_kind(pymunk_records[byK[K]], lim, L2) for K in Ks]
        steps_m = {i for i in range(len(Ks) - 1) if km[i] != km[i + 1]}
        steps_p = {i for i in range(len(Ks) - 1) if kp[i] != kp[i + 1]}
        if not steps_m:
            continue
        n_cells += 1
        ch_mj += len(steps_m)
        ch_pm += len(steps_p)
        same_step += steps_m == steps_p
        for K, a, b in zip(Ks, km, kp):
            n_p += 1
            same_kind += a == b
            same_label += (record_label(mujoco_records[byK[K]], lim, L2) == record_label(pymunk_records[byK[K]], lim, L2))
            if a != b:
                confusion[f"{a} -> {b}"] += 1
    return {"variant": variant, "n_pairs": len(pairs), "all": {f: _dist(v) for f, v in diffs.items()},
            "large": large, "by_kind": kinds, "largest": largest,
            "changing_cells": {"n_cells": n_cells, "n_pairs": n_p, "same_kind": same_kind, "same_label": same_label,
                               "same_step": same_step, "n_changes_mujoco": ch_mj, "n_changes_pymunk": ch_pm,
                               "kind_confusion": dict(sorted(confusion.items()))}}

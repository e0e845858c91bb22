"""The tables and quoted numbers of the chapter on the ability to grasp and to hold."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from .table import Column, Table

__all__ = ["BOOK_FINGERS", "pull_table", "designed_fingers", "designed_table", "holding_quotes"]

#: The fingers of the chapter (those of the fingers and the palm chapters).
BOOK_FINGERS = {"paper": {"type": "paper"}, "four-bar": {"type": "four-bar"},
                "tendon": {"type": "tendon", "r1": 0.3, "r2": 0.15}}


def _pct(x):
    return None if x is None else 100.0 * x


def pull_table(doc: dict[str, Any], engine: str = "mujoco") -> Table:
    """The stored pull-outs: analytic and simulated hold force, their difference, the first change
    of grasp in each and the release displacements.

    Parameters
    ----------
    doc : dict
        The document of ``scripts/sim_pull.py`` (:func:`springgrasp.sim.pull.default_pull_path`).
    engine : {"mujoco", "pymunk"}
        Whose pulls (the document's ``"cases"`` or ``"pymunk"``).
    """
    rows = []
    for r in doc["cases" if engine == "mujoco" else "pymunk"]:
        c = r["comparison"]
        ch = c["change"]
        rows.append([r["finger"], r["grasp_type"], r["K"], c["hold_analytic"], c["hold_sim"], _pct(c["hold_rel_diff"]),
                     "-" if ch is None else f"{ch['from'][0]} -> {ch['to'][0]}", _pct(c["change_diff_r"]),
                     r["analytic"]["release_displacement"], r["sim"]["release_displacement"]])
    st = doc["settings"]
    label = "MuJoCo" if engine == "mujoco" else "pymunk"
    return Table(["finger", "grasp", Column("K", None, "g"), Column("H, analytic", None, ".4f"),
                  Column(f"H, {label}", None, ".4f"), Column("diff.", None, "+.1f"), "change",
                  Column("shift", None, "+.2f"), Column("release, a.", None, ".3f"),
                  Column(f"release, {label[0].lower()}.", None, ".3f")], rows,
                 notes=f"K [N m/rad]; H: the hold force [N m / L]; diff. [%]; shift: of the change of grasp [% of "
                       f"r_obj]; release: displacement where the grasp lets go, analytic and {label} [L]. Ta 1 N m, "
                       f"mu 0.5, r_obj 1.5, pulled away from the palm at {st['speed']:g} L per tau from the analytic "
                       "start; the simulated change is the first after which the new grasp lasts 5 windows of "
                       f"{st['window']:g} tau. Targets: H within 5 %, the change within 2 % of r_obj.")


def designed_fingers(Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5, r_range=(1.0, 2.0), n_r: int = 11
                     ) -> dict[str, dict[str, Any]]:
    """Each finger of :data:`BOOK_FINGERS` at its designed spring: the 3-point ``K_opt`` of the
    palm-aware design (``design(..., metric="palm")``), or, for a finger with no 3-point grasp on
    the palm, the ``K`` of the largest ``S_hold`` over 40 samples of ``[0.05, 2] Ta``; its hold
    forces, ``S``, ``S_hold`` and its ability to grasp over ``r_range``.

    Parameters
    ----------
    Ta : float
        Motor torque [N m].
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius of the design [L].
    r_range : (float, float)
        Radii of the object set [L].
    n_r : int
        Radii of the object set.

    Returns
    -------
    dict
        Finger -> ``K``, ``hold_3``, ``hold_pinch``, ``S``, ``S_pinch``, ``S_hold``, ``grasped`` (mean
        share over the radii), ``grasped_min``, ``graspable`` and the :class:`GraspMap` (``map``).
    """
    from ..design import design
    from ..geometry import load_geometry
    from ..grasp_map import grasp_map, hold_area

    out = {}
    for name, spec in BOOK_FINGERS.items():
        g = load_geometry(spec)
        d = design(g, Ta, mu, r_obj, metric="palm").grasp_types["3-point"]
        K = float(d.K_opt) if d.feasible and math.isfinite(d.K_opt) else math.nan
        by = "palm-aware area"
        if not math.isfinite(K):  # no 3-point grasp on the palm: the spring of the largest S_hold (its pinches)
            sweep = hold_area(g, np.linspace(0.05, 2.0, 40) * Ta, Ta, mu, r_obj)
            if not sweep.S_hold.max() > 0:
                out[name] = {"K": K, "by": by, "reason": d.reason}
                continue
            K, by = sweep.K_opt, "S_hold (no palm grasp)"
        h = hold_area(g, [K], Ta, mu, r_obj)
        m = grasp_map(g, K, Ta, mu, r_range, n_r=n_r)
        gr = m.grasped
        out[name] = {"K": K, "by": by, "hold_3": float(h.hold_3[0]), "hold_pinch": float(h.hold_pinch[0]), "S": float(h.S[0]),
                     "S_pinch": float(h.S_pinch[0]), "S_hold": float(h.S_hold[0]),
                     "grasped": float(np.nanmean(gr)), "grasped_min": float(np.nanmin(gr)),
                     "graspable": m.graspable, "map": m}
    return out


def designed_table(fingers: dict[str, dict[str, Any]]) -> Table:
    """:func:`designed_fingers` as a table.

    Parameters
    ----------
    fingers : dict
        Of :func:`designed_fingers`.
    """
    rows = []
    for name, f in fingers.items():
        if not math.isfinite(f["K"]):
            rows.append([name, f["by"], None, None, None, None, None, None, None, f.get("reason", "")])
            continue
        gr = f["graspable"]
        rows.append([name, f["by"], f["K"], f["hold_3"], f["hold_pinch"], f["S"], f["S_hold"], 100 * f["grasped"],
                     100 * f["grasped_min"], "none" if gr is None else f"{gr[0]:.2f}-{gr[1]:.2f}"])
    return Table(["finger", "designed by", Column("K", None, ".3f"), Column("H3", None, ".3f"),
                  Column("H2", None, ".3f"), Column("S", None, ".3f"), Column("S_hold", None, ".3f"),
                  Column("grasped", None, ".1f"), Column("least", None, ".1f"), "radii"], rows,
                 notes="K [N m/rad]: the palm-aware 3-point design's K_opt, or the largest S_hold (Ta 1 N m, mu 0.5, "
                       "r_obj 1.5); H3, H2: hold forces of the 3-point grasp and the pinch [N m / L], pulled away "
                       "from the palm; S [rad] and S_hold [rad N m / L] on the 80 x 40 cells of the 3-point plane at "
                       "r_obj 1.5; grasped: the mean share [%] of the starting states of the plane that end in a "
                       "grasp that holds, over 11 radii 1-2 L, least: its smallest; radii: the graspable ones [L].")


def holding_quotes(doc: dict[str, Any], fingers: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The numbers the chapter's prose quotes.

    Parameters
    ----------
    doc : dict
        The stored pull-outs.
    fingers : dict
        Of :func:`designed_fingers`.
    """
    cases = doc["cases"]
    diffs = [abs(r["comparison"]["hold_rel_diff"]) for r in cases]
    shifts = [abs(r["comparison"]["change_diff_r"]) for r in cases if r["comparison"]["change_diff_r"] is not None]
    missed = [r for r in cases if False in r["within_targets"].values()]
    q: dict[str, Any] = {"n_pulls": len(cases), "n_within": len(cases) - len(missed),
                         "max_within_pct": 100 * max(d for r, d in zip(cases, diffs) if r not in missed),
                         "max_shift_pct": 100 * max(shifts),
                         "speed": doc["settings"]["speed"], "target_pct": 100 * doc["targets"]["hold_rel_diff"],
                         "target_change_pct": 100 * doc["targets"]["change_diff_r"]}
    if missed:
        q["missed_pct"] = 100 * missed[0]["comparison"]["hold_rel_diff"]
        q["missed_K"] = missed[0]["K"]
    pm = [r for r in doc.get("pymunk", []) if "comparison" in r]
    if pm:
        pm_missed = [r for r in pm if False in r["within_targets"].values()]
        q["pm_n"] = len(pm)
        q["pm_within"] = len(pm) - len(pm_missed)
        q["pm_max_pct"] = 100 * max(abs(r["comparison"]["hold_rel_diff"]) for r in pm)
        sh = [abs(r["comparison"]["change_diff_r"]) for r in pm if r["comparison"]["change_diff_r"] is not None]
        q["pm_max_shift_pct"] = 100 * max(sh) if sh else 0.0
        if pm_missed:
            q["pm_missed_K"] = pm_missed[0]["K"]
            q["pm_missed_pct"] = 100 * pm_missed[0]["comparison"]["hold_rel_diff"]
        if missed:  # the same case in pymunk
            same = [r for r in pm if (r["finger"], r["grasp_type"], r["K"]) ==
                    (missed[0]["finger"], missed[0]["grasp_type"], missed[0]["K"])]
            if same:
                q["pm_at_missed_pct"] = 100 * same[0]["comparison"]["hold_rel_diff"]
    for name, f in fingers.items():
        key = name.replace("-", "")
        q[f"{key}_K"] = f["K"]
        if math.isfinite(f["K"]):
            q[f"{key}_hold3"] = f["hold_3"]
            q[f"{key}_holdpinch"] = f["hold_pinch"]
            q[f"{key}_grasped"] = 100 * f["grasped"]
            q[f"{key}_Shold"] = f["S_hold"]
    return q

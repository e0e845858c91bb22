"""The tables of the chapter on other fingers."""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from .table import Column, Table
from ._common import _K

__all__ = [
    "finger_sim_table", "finger_transmissions", "finger_k_ranges", "rest_angle_ranges", "finger_areas",
    "finger_designs",
]


def finger_sim_table(doc: dict[str, Any], grasp_type: str = "3-point") -> Table:
    """S_sim(K) of one plane of a finger with its standard error, against the paper's S(K) and the
    Coulomb-aware area of the same finger.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.compare.load_finger_study`.
    grasp_type : {"3-point", "4-point"}
        Plane.
    """
    an = doc["analytic"][grasp_type]
    rows = [[K, doc["sim"][grasp_type][i], doc["sim"][grasp_type + "_se"][i], an["paper"][i], an["coulomb"][i]]
            for i, K in enumerate(doc["K"])]
    return Table([Column("K", _K, ".2f"), Column("S_sim", "rad", ".4f"), Column("s.e.", "rad", ".4f"),
                  Column("paper, Eq. 63", "rad", ".4f"), Column("Coulomb-aware", "rad", ".4f")], rows,
                 notes=f"{grasp_type} plane; {doc['n_records']} simulated closings in all (mu = {doc['mu']:g}, "
                       f"Ta = {doc['Ta']:g} N m, r_obj = {doc['r_obj']:g}, object free, {doc['levels']} refinement "
                       f"of the 24 x 24 grid).")


def finger_transmissions(fingers: dict[str, Any], theta1: float, theta2_deg: Sequence[float]) -> Table:
    """The input part ``m21`` and the spring's part ``m22 Delta`` of the distal torque along ``theta2``.

    Parameters
    ----------
    fingers : dict
        Name -> finger (:class:`springgrasp.Finger`).
    theta1 : float
        Proximal joint angle of the pose [rad].
    theta2_deg : sequence of float
        Distal joint angles [deg], one column each.
    """
    from ..equilibrium import transmission_torques

    t2 = np.radians(np.asarray(theta2_deg, dtype=float))
    rows = []
    for name, f in fingers.items():
        m11, m12, m21, m22, dg, ok = transmission_torques(theta1, t2, f)
        rows.append([name, "m21"] + [float(v) + 0.0 for v in np.round(m21, 3)])
        rows.append(["", "m22 Delta"] + [float(v) + 0.0 for v in np.round(m22 * dg, 3)])
    return Table(["finger", "part"] + [Column(f"{d:.0f} deg", None, ".3f") for d in theta2_deg], rows,
                 notes=f"Columns: theta2. Pose theta1 = {theta1:g} rad; m21 is dimensionless, m22 Delta in rad.")


def finger_k_ranges(ranges: dict[str, Any]) -> Table:
    """The R bounds and the K range of each grasp type of each finger (Eq. 11 for its transmission).

    Parameters
    ----------
    ranges : dict
        Finger name -> :func:`springgrasp.stiffness.k_ranges`.
    """
    rows = []
    for name, kr in ranges.items():
        for gt in ("5-point", "4-point", "3-point"):
            r = kr[gt]
            rows.append([name, gt, float(r.R_min), float(r.R_max), float(r.K_min), float(r.K_max),
                         "" if r.physical else "K < 0 in part"])
    return Table(["finger", "grasp type", Column("R_min", None, ".4f"), Column("R_max", None, ".4f"),
                  Column("K_min", _K, ".4f"), Column("K_max", _K, ".4f"), "note"], rows)


def rest_angle_ranges(ranges_by_rest: dict[float, Any]) -> Table:
    """The four-bar finger's K ranges per grasp type against the rest angle of its distal spring.

    Parameters
    ----------
    ranges_by_rest : dict
        Rest angle [deg] -> :func:`springgrasp.stiffness.k_ranges`.
    """
    gts = ("5-point", "4-point", "3-point")
    rows = [[rest] + [v for gt in gts for v in (float(kr[gt].K_min), float(kr[gt].K_max))]
            for rest, kr in ranges_by_rest.items()]
    cols = [Column("rest angle", "deg", ".0f")]
    for gt in gts:
        cols += [Column(f"{gt} K_min", _K, ".4f"), Column(f"{gt} K_max", _K, ".4f")]
    return Table(cols, rows)


def finger_areas(rows: Sequence[tuple[str, str, float, float, float]]) -> Table:
    """S at one K per finger and grasp type by the two methods of the stability package.

    Parameters
    ----------
    rows : sequence of (finger, grasp type, K [N m/rad], S by method (a) [rad], S by method (b) [rad])
    """
    return Table(["finger", "grasp type", Column("K", _K, ".4f"), Column("S, boundary integral", "rad", ".4f"),
                  Column("S, following the motion", "rad", ".4f")], [list(r) for r in rows])


def finger_designs(designs: dict[str, Any]) -> Table:
    """The design of Section 5 for each finger: per grasp type its K range, K_opt and S_max.

    Parameters
    ----------
    designs : dict
        Finger name -> :func:`springgrasp.design.design`.
    """
    rows = []
    for name, d in designs.items():
        for gt in ("5-point", "4-point", "3-point"):
            m = d.grasp_types[gt]
            best = "best" if gt == d.best_grasp_type else ""
            if m.feasible:
                rows.append([name, gt, m.K_min, m.K_max, m.K_opt, m.S_max, best])
            else:
                rows.append([name, gt, None, None, None, None, m.reason])
    return Table(["finger", "grasp type", Column("K_min", _K, ".4f"), Column("K_max", _K, ".4f"),
                  Column("K_opt", _K, ".4f"), Column("S_max", "rad", ".4f"), "note"], rows,
                 notes="best: the grasp type with the largest area.")

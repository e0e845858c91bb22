"""The tables of the chapters on the paper's sections, the replication report and the designer's guide."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from .table import Column, Table
from ._common import _GT3, _GT4, _K, _f, _deg

__all__ = [
    "geometry_table", "table1", "linkage_at_pose", "statics_at_pose", "size_limits", "r_bounds_table",
    "k_ranges_table", "area_methods", "qualitative_claims", "design_table", "optimum_vs_paper",
    "optimum_scaling", "headline", "search_summary", "best_readings", "readings_searched", "ratio_test",
    "fit_summary", "consistency", "closure", "causes", "own_design", "robust_table",
]


# ---------------------------------------------------------------------------------- statics
def geometry_table(g: Any = None) -> Table:
    """Every field of a :class:`~springgrasp.FingerGeometry`, where it comes from, its unit.

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    """
    from ..geometry import TABLE1

    g = TABLE1 if g is None else g
    in_table1 = {"L0", "L1", "L2", "a", "b", "c", "psi_deg", "gamma0_deg"}
    units = {"psi_deg": "deg", "alpha_deg": "deg", "gamma0_deg": "deg", "gamma_offset_deg": "deg",
             "branch": None, "psi_sign": None, "gamma_sign": None}
    rows = [[k, v, units.get(k, "L"), "Table 1" if k in in_table1 else "library default (not in the paper)"]
            for k, v in g.to_dict().items()]
    return Table([Column("field", align="left"), Column("value", fmt="g"), Column("unit", align="left"),
                  Column("source", align="left")], rows)


def table1(g: Any = None) -> Table:
    """The paper's Table 1 (the finger's dimensions) as the library holds it.

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    """
    from ..geometry import TABLE1

    g = TABLE1 if g is None else g
    cols = [Column("L0", "L", ".2f"), Column("L1", "L", ".2f"), Column("L2", "L", ".2f"),
            Column("psi", "deg", ".0f"), Column("a", "L", ".2f"), Column("b", "L", ".2f"),
            Column("c", "L", ".2f"), Column("gamma0", "deg", ".0f")]
    return Table(cols, [[g.L0, g.L1, g.L2, g.psi_deg, g.a, g.b, g.c, g.gamma0_deg]])


def linkage_at_pose(g: Any = None, r_obj: float = 1.5) -> Table:
    """The linkage solved at the 5-point pose: angles, the loop residual, J2 (Eqs. 3b, 4, 15, 22-23).

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    r_obj : float
        Object radius [L].
    """
    from .. import grasptypes, kinematics
    from ..geometry import TABLE1

    g = TABLE1 if g is None else g
    pose5 = grasptypes.five_point_pose(g, r_obj=r_obj)
    th1, th2 = float(pose5.theta1), float(pose5.theta2)
    pose = kinematics.solve_linkage(th1, th2, g)
    X1, Y1, X2, Y2 = kinematics.j2_entries(pose, g)
    res = max(abs(float(kinematics.f3(pose.phi1, pose.phi2, pose.phi3, g))),
              abs(float(kinematics.f4(pose.phi1, pose.phi2, pose.phi4, g))))
    d = lambda x: f"{math.degrees(float(x)):.3f}"
    rows = [["theta1, theta2", f"{d(th1)}, {d(th2)}", "deg", "Eqs. 22-23"],
            ["phi1, phi2, phi3, phi4", ", ".join(d(p) for p in (pose.phi1, pose.phi2, pose.phi3, pose.phi4)), "deg",
             "loop closure"],
            ["gamma (gamma0)", f"{d(pose.gamma)} ({g.gamma0_deg:g})", "deg", "Eq. 6"],
            ["max(|f3|, |f4|) below 1e-12", res < 1e-12, None, "Eq. 4"],
            ["X1, Y1", f"{X1:.4f}, {Y1:.4f}", None, "Eq. 3b"],
            ["X2, Y2", f"{X2:.4f}, {Y2:.4f}", None, "Eq. 3b"],
            ["X1 + Y1, X2 + Y2", f"{X1 + Y1:.12f}, {X2 + Y2:.12f}", None, "= 1 for d = 0"]]
    return Table([Column("quantity", align="left"), Column("value"), Column("unit", align="left"),
                  Column("from", align="left")], rows)


def statics_at_pose(g: Any = None, r_obj: float = 1.5, Ta: float = 1.0, K: float = 1.0, mu: float = 0.5,
                    p1: float = 0.5, p2: float = 1.0) -> Table:
    """Spring torque, contact forces and joint torques at the 5-point pose (Eqs. 1, 5-10).

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    r_obj : float
        Object radius [L] (fixes the pose).
    Ta : float
        Motor torque [N m].
    K : float
        Spring stiffness [N m/rad].
    mu : float
        Friction coefficient.
    p1, p2 : float
        Contact locations on the phalanges [L].
    """
    from .. import grasptypes, kinematics, statics
    from ..geometry import TABLE1

    g = TABLE1 if g is None else g
    pose5 = grasptypes.five_point_pose(g, r_obj=r_obj)
    th1, th2 = float(pose5.theta1), float(pose5.theta2)
    pose = kinematics.solve_linkage(th1, th2, g)
    X1, Y1, X2, Y2 = kinematics.j2_entries(pose, g)
    Tk = statics.spring_torque(K, pose.gamma, g)
    F1, F2 = statics.contact_forces(Ta, Tk, p1, p2, th2, mu, X1, Y1, X2, Y2, g)
    chain = statics.contact_forces_chain(Ta, Tk, p1, p2, th2, mu, kinematics.j2_matrix(pose, g), g)
    T1, T2 = statics.joint_torques(Ta, Tk, X1, Y1, X2, Y2)
    rows = [["T_k", f"{float(Tk):.4f}", "N m", "Eq. 6"],
            ["F1", f"{float(F1):.4f}", "N m/L", "Eq. 5"],
            ["F2", f"{float(F2):.4f}", "N m/L", "Eq. 5"],
            ["|Eq. 5 - Eq. 1| below 1e-12", bool(np.max(np.abs(chain - [F1, F2])) < 1e-12), None, "Eq. 1"],
            ["T1 (= Ta for d = 0)", f"{float(T1):.6f}", "N m", "Eq. 9"],
            ["T2", f"{float(T2):.4f}", "N m", "Eq. 10"],
            ["R = T2/T1", f"{float(statics.torque_ratio(T1, T2)):.4f}", None, "Eq. 7"]]
    return Table([Column("quantity", align="left"), Column("value"), Column("unit", align="left"),
                  Column("from", align="left")], rows,
                 caption=f"Ta = {Ta:g} N m, K = {K:g} N m/rad, mu = {mu:g}, p1 = {p1:g} L, p2 = {p2:g} L")


# ---------------------------------------------------------------------------------- bifurcations
def size_limits(g: Any = None) -> Table:
    """The object-size limit of each grasp type, re-derived and as printed (Eqs. 21-32).

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    """
    from .. import grasptypes
    from ..geometry import TABLE1

    g = TABLE1 if g is None else g
    der, pri = grasptypes.object_size_limits(g, "derived"), grasptypes.object_size_limits(g, "printed")
    rows = [[gt, s.exists, float(s.r_max), float(pri[gt].r_max), s.equations, s.condition] for gt, s in der.items()]
    return Table([Column("grasp", align="left"), Column("exists"), Column("r_obj max, derived", "L", ".5f"),
                  Column("as printed", "L", ".5f"), Column("equations", align="left"),
                  Column("condition", align="left")], rows)


def r_bounds_table(g: Any = None, mu: float = 0.5, r_obj: float = 1.5) -> Table:
    """Every R bound, re-derived and as printed, with the pose at which it occurs (Eqs. 33-62).

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [L].
    """
    from .. import rbounds
    from ..geometry import TABLE1

    g = TABLE1 if g is None else g
    der, pri = rbounds.r_bounds(g, mu, r_obj, variant="derived"), rbounds.r_bounds(g, mu, r_obj, variant="printed")
    rows = []
    for gt in _GT4:
        for end in ("min", "max"):
            x, y = der[gt][end], pri[gt][end]
            name = f"R{gt[0]},{end}"
            if x.feasible:
                rows.append([name, float(x.R), float(y.R) if y.feasible else "no real value", _deg(x.theta1),
                             _deg(x.theta2), _f(x.p1), _f(x.p2), ""])
            else:
                rows.append([name, None, None if not y.feasible else float(y.R), None, None, None, None, x.reason])
    fmt = lambda v: v if isinstance(v, str) else f"{v:.5f}"
    return Table([Column("bound", align="left"), Column("R, derived", fmt=".5f"), Column("R, as printed", fmt=fmt),
                  Column("theta1", "deg", ".3f"), Column("theta2", "deg", ".3f"), Column("p1", "L", ".4f"),
                  Column("p2", "L", ".4f"), Column("note", align="left")], rows,
                 notes="The poses are those of the derived bounds (the printed forms differ only in R).")


# ---------------------------------------------------------------------------------- metric
def k_ranges_table(g: Any = None, mu: float = 0.5, r_obj: float = 1.5, Ta: float = 1.0) -> Table:
    """K at the two R bounds of each grasp type (Eq. 11, Section 4.1).

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [L].
    Ta : float
        Motor torque [N m].
    """
    from ..geometry import TABLE1
    from ..stiffness import k_ranges

    g = TABLE1 if g is None else g
    res = k_ranges(g, mu=mu, r_obj=r_obj, Ta=Ta)
    rows = []
    for gt in _GT4:
        kr = res[gt]
        if kr.feasible:
            rows.append([gt, float(kr.K_at_R_min), float(kr.K_at_R_max),
                         "" if kr.physical else "K < 0 at a bound: not a spring"])
        else:
            rows.append([gt, None, None, f"cannot occur ({kr.reason})"])
    return Table([Column("grasp", align="left"), Column("K(R_min)", _K, "#.4g"), Column("K(R_max)", _K, "#.4g"),
                  Column("note", align="left")], rows)


def area_methods(g: Any = None, mu: float = 0.5, r_obj: float = 1.5) -> Table:
    """The stability area by the boundary integral (live) against the stored 200 x 200 grid.

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [L].
    """
    from ..geometry import TABLE1
    from ..replication import stored_design_table
    from ..stability import grasp_plane

    g = TABLE1 if g is None else g
    rows = []
    for row in stored_design_table()["area_method_agreement"]:
        plane = grasp_plane(g, row["grasp_type"], mu, r_obj)
        rows.append([row["grasp_type"], row["K_over_Ta"], float(plane.area_boundary(row["K_over_Ta"])),
                     row["S_grid_200"], row["difference_in_cells"]])
    return Table([Column("grasp", align="left"), Column("K/Ta", "1/rad", ".3f"),
                  Column("S (a), boundary", "rad", ".5f"), Column("S (b), grid", "rad", ".5f"),
                  Column("difference", "grid cells", "+.1f")], rows)


def qualitative_claims() -> Table:
    """The paper's qualitative claims about S(K) and whether the model bears them out (stored)."""
    from ..replication import stored_design_table

    rows = [[c["claim"], c["source"], c["holds"]] for c in stored_design_table()["qualitative_claims"]]
    return Table([Column("claim", align="left"), Column("source", align="left"),
                  Column("holds in the model", align="left")], rows)


# ---------------------------------------------------------------------------------- example
def design_table(designs: dict[float, Any]) -> Table:
    """K range, optimum and largest area of each grasp type for each Ta (Section 5 procedure).

    Parameters
    ----------
    designs : dict
        ``Ta -> springgrasp.design.design(...)`` results.
    """
    rows = []
    for Ta, d in designs.items():
        for gt in _GT3:
            m = d.grasp_types[gt]
            if m.feasible:
                rows.append([Ta, gt, m.K_min, m.K_max, m.K_opt, m.S_max])
            else:
                rows.append([Ta, gt, None, None, None, None])
    return Table([Column("Ta", "N m", "g"), Column("grasp", align="left"), Column("K_min", _K, "#.4g"),
                  Column("K_max", _K, "#.4g"), Column("K_opt", _K, "#.4g"), Column("S_max", "rad", "#.4g")], rows)


def optimum_vs_paper(designs: dict[float, Any]) -> Table:
    """The model's optimal K against the paper's optimal range (Figs. 18, 21, 23).

    Parameters
    ----------
    designs : dict
        ``Ta -> springgrasp.design.design(...)`` results.
    """
    from ..replication import range_deviation, stored_design_table

    rows = []
    for row in stored_design_table()["rows"]:
        m = designs[row["Ta"]].grasp_types[row["grasp_type"]]
        lo, hi = row["paper"]
        dev = range_deviation(m.K_opt, lo, hi)
        rows.append([row["Ta"], row["grasp_type"], f"{lo:.2f}-{hi:.2f}", m.K_opt,
                     "inside" if dev == 0 else f"{abs(dev):.1%} {'above' if dev > 0 else 'below'}"])
    return Table([Column("Ta", "N m", "g"), Column("grasp", align="left"), Column("paper's range", _K),
                  Column("model K_opt", _K, ".3f"), Column("against the paper's range", align="left")], rows)


def optimum_scaling(designs: dict[float, Any]) -> Table:
    """K_opt(Ta) / K_opt(Ta = 1) for the 4- and 3-point grasps.

    Parameters
    ----------
    designs : dict
        ``Ta -> springgrasp.design.design(...)`` results, with Ta = 1 among them.
    """
    rows = [[Ta, gt, designs[Ta].grasp_types[gt].K_opt / designs[1.0].grasp_types[gt].K_opt]
            for Ta in designs if Ta != 1.0 for gt in ("4-point", "3-point")]
    return Table([Column("Ta", "N m", "g"), Column("grasp", align="left"),
                  Column("K_opt(Ta) / K_opt(Ta = 1)", fmt=".4f")], rows)


# ---------------------------------------------------------------------------------- replication
def headline(table: dict[str, Any] | None = None, mu: float = 0.5, r_obj: float = 1.5) -> Table:
    """Every K bound of Section 5: the paper, this model (live), the best reading, the verdict.

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    mu : float
        Friction coefficient of Section 5.
    r_obj : float
        Object radius of Section 5 [L].
    """
    from ..geometry import TABLE1
    from ..replication import QUANTITY_BOUNDS, stored_table
    from ..stiffness import k_ranges

    table = stored_table() if table is None else table
    live = {Ta: k_ranges(TABLE1, Ta=Ta, mu=mu, r_obj=r_obj) for Ta in sorted({r["Ta"] for r in table["rows"]})}
    rows = []
    for row in table["rows"]:
        gt, end = QUANTITY_BOUNDS[row["quantity"]]
        kr = live[row["Ta"]][gt]
        model = float(kr.K_at_R_min if end == "min" else kr.K_at_R_max)
        rows.append([row["id"].split("_Ta")[0].replace("_", " "), row["Ta"], row["quantity"], row["paper"], model,
                     model / row["paper"] - 1, row["best_joint_reading_value"],
                     row["best_joint_reading_rel_error"], row["verdict"]])
    return Table([Column("bound", align="left"), Column("Ta", "N m", ".1f"), Column("quantity", align="left"),
                  Column("paper", _K, ".4g"), Column("model", _K, ".4g"), Column("rel. error", fmt="+.1%"),
                  Column("best reading", _K, ".4g"), Column("its rel. error", fmt="+.1%"),
                  Column("verdict", align="left")], rows)


def search_summary(table: dict[str, Any] | None = None) -> Table:
    """How many readings of the unstated conventions were searched, and how close they came.

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    s = (stored_table() if table is None else table)["search_summary"]
    names = {"conventions_d0": "conventions (d = 0)", "conventions_and_readings_d0": "conventions and readings (d = 0)"}
    rows = [[names[k], c["n_readings"], c["n_distinct_outcomes"], c["n_all_four_positive"],
             c["n_all_four_within_factor_2"], c["n_all_four_within_2pct"]]
            for k, c in ((k, s[k]) for k in names)]
    return Table([Column("search", align="left"), Column("readings", fmt=","), Column("distinct outcomes", fmt=","),
                  Column("all four K > 0", fmt=","), Column("within a factor 2", fmt=","),
                  Column("within 2 %", fmt=",")], rows)


def best_readings(table: dict[str, Any] | None = None) -> Table:
    """The reading and the d = 0 convention that come closest to all four numbers.

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    s = (stored_table() if table is None else table)["search_summary"]
    b, c = s["best_joint_readings_d0"], s["best_joint_conventions_d0"]
    rows = [["best reading", b["label"], f"worst factor {b['worst_factor']:.3f}"],
            ["best d = 0 convention", c["label"], f"{c['n_wrong_sign_or_undefined']} wrong sign; worst factor "
             f"ignoring sign {c['worst_factor_ignoring_sign']:.2f}"]]
    return Table([Column("", align="left"), Column("label", align="left"), Column("how close", align="left")], rows)


def readings_searched(table: dict[str, Any] | None = None) -> Table:
    """Each axis of the search of readings, its options and why each is plausible.

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    rows = [[a["axis"], ", ".join(str(o) for o in a["options"]) if isinstance(a["options"], list) else a["options"],
             a["reason"]] for a in (stored_table() if table is None else table)["readings_searched"]]
    return Table([Column("axis", align="left"), Column("options", align="left"), Column("why", align="left")], rows)


def ratio_test(table: dict[str, Any] | None = None) -> Table:
    """K(R5min)/K(R5max) for each d = 0 convention (J2 as printed, mu > 0).

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    rt = (stored_table() if table is None else table)["ratio_test"]
    rows = [[c["branch"], c["phi3_offset_deg"], "does not close" if c["ratio"] is None else f"{c['ratio']:.4f}"]
            for c in rt["by_convention_printed_j2_mu_plus"]]
    p = rt["paper_ratio"]
    return Table([Column("branch", fmt="+d"), Column("phi3 offset", "deg", "+.1f"),
                  Column("K(R5min)/K(R5max)")], rows,
                 notes=f"Paper: {p['value']:.4f} (rounding interval {p['low']:.5f}-{p['high']:.5f}); "
                       f"{rt['n_within_rounding_interval']} of {rt['n_conventions']} conventions inside it.")


def fit_summary(table: dict[str, Any] | None = None) -> Table:
    """How many distinct fits of d, alpha and the phi3 offset meet all four numbers within a tolerance.

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    f = (stored_table() if table is None else table)["fit_summary"]
    rows = [[float(k), v] for k, v in f["n_distinct_within"].items()]
    return Table([Column("largest relative error below", fmt=".0%"), Column("distinct fits", fmt="d")], rows,
                 notes=f"Best fit: largest relative error {f['best_max_abs_rel_error']:.2%}.")


def consistency(table: dict[str, Any] | None = None) -> Table:
    """The paper's K bounds at Ta = 0.5 and 1.5 N m against its Ta = 1 values scaled by Eq. (11).

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    rows = [[c["id"].replace("_Ta", " at Ta = ").replace("_", " "), c["paper"], c["implied_by_Ta1_value"],
             c["rel_difference"], "yes" if c["consistent_with_eq11_scaling"] else "NO"]
            for c in (stored_table() if table is None else table)["consistency"]]
    return Table([Column("bound", align="left"), Column("paper", _K, ".4f"),
                  Column("Ta-scaled Ta = 1 value", _K, ".5f"), Column("difference", fmt="+.2%"),
                  Column("consistent", align="left")], rows)


def closure(table: dict[str, Any] | None = None) -> Table:
    """At which of the four bound poses the Table 1 linkage closes, per d = 0 convention.

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    rows = [[c["branch"], c["phi3_offset_deg"], ", ".join(c["closes_at"]) if c["closes_at"] else "none"]
            for c in (stored_table() if table is None else table)["closure_d0"]]
    return Table([Column("branch", fmt="+d"), Column("phi3 offset", "deg", "+.1f"),
                  Column("closes at", align="left")], rows)


def causes(table: dict[str, Any] | None = None) -> Table:
    """The most likely cause of each difference, grouped by cause (stored, computed text).

    Parameters
    ----------
    table : dict, optional
        The stored comparison (default: :func:`springgrasp.replication.stored_table`).
    """
    from ..replication import stored_table

    by: dict[str, list[str]] = {}
    for row in (stored_table() if table is None else table)["rows"]:
        by.setdefault(row["most_likely_cause"].strip(), []).append(row["id"])
    return Table([Column("bounds", align="left"), Column("most likely cause", align="left")],
                 [[", ".join(ids), text] for text, ids in by.items()])


# ---------------------------------------------------------------------------------- designer
def own_design(d: Any) -> Table:
    """K range, optimum and area of each grasp type of one design.

    Parameters
    ----------
    d : springgrasp.design.Design
        A result of :func:`springgrasp.design.design`.
    """
    rows = [[gt, m.K_min, m.K_max, m.K_opt, m.S_max, ""] if m.feasible else [gt, None, None, None, None, m.reason]
            for gt, m in d.grasp_types.items()]
    return Table([Column("grasp", align="left"), Column("K_min", _K, "#.4g"), Column("K_max", _K, "#.4g"),
                  Column("K_opt", _K, "#.4g"), Column("S_max", "rad", "#.4g"), Column("note", align="left")], rows)


def robust_table(rd: Any) -> Table:
    """The robust design: worst-case and mean K, the area lost at the nominal optimum.

    Parameters
    ----------
    rd : springgrasp.design.RobustDesign
        A result of :func:`springgrasp.design.robust_design`.
    """
    rows = []
    for gt, m in rd.grasp_types.items():
        if not m.worst > 0:
            rows.append([gt, None, None, m.K_mean, None, None, None,
                         f"no single K keeps it for every sample; occurs for {m.feasible_fraction:.0%} of them"])
        else:
            rows.append([gt, m.K_worst, m.worst, m.K_mean, m.K_nominal, m.area_loss, m.area_loss_fraction, ""])
    return Table([Column("grasp", align="left"), Column("K_worst", _K, "#.4g"), Column("worst S", "rad", "#.3g"),
                  Column("K_mean", _K, "#.4g"), Column("nominal K", _K, "#.4g"),
                  Column("area lost", "rad", "#.3g"), Column("lost", fmt=".1%"), Column("note", align="left")], rows,
                 caption=f"Grasp type with the largest worst-case area: {rd.grasp_type}")

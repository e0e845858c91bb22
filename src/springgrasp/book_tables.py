"""The tables of results the book shows, one function per table.

Each function computes (with the library) or reads (from the stored data of
``springgrasp/data``) its values and returns a :class:`springgrasp.tables.Table`;
a notebook cell calls one of them.  Units are in the column headers: lengths in
the unit L of Table 1, angles in degrees where a header says so, torques in
N m, stiffnesses in N m/rad, areas of the grasp-state plane in rad.
"""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from .tables import Column, Table

__all__ = [
    "finger_sim_table", "finger_transmissions", "finger_k_ranges", "rest_angle_ranges", "finger_areas",
    "finger_designs",
    "geometry_table", "table1", "linkage_at_pose", "statics_at_pose",
    "size_limits", "r_bounds_table", "k_ranges_table", "area_methods", "qualitative_claims",
    "design_table", "optimum_vs_paper", "optimum_scaling",
    "headline", "search_summary", "best_readings", "readings_searched", "ratio_test", "fit_summary",
    "consistency", "closure", "causes",
    "own_design", "robust_table",
    "campaign_setup", "agreement", "per_category", "equilibrium_error", "halving_campaign",
    "settable", "study_setup", "area_curve", "verdicts", "k_over_ta", "halving_study", "metric_designs",
    "conditions_table", "onset_table", "systematic_table",
    "engine_agreement", "engine_areas", "engine_checks",
]

_GT3 = ("5-point", "4-point", "3-point")
_GT4 = ("5-point", "4-point", "3-point", "2-point")
_K = "N m/rad"


def _f(x: Any) -> float | None:
    """A finite float, or None."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _deg(x: Any) -> float | None:
    x = _f(x)
    return None if x is None else math.degrees(x)


# ---------------------------------------------------------------------------------- statics
def geometry_table(g: Any = None) -> Table:
    """Every field of a :class:`~springgrasp.FingerGeometry`, where it comes from, its unit.

    Parameters
    ----------
    g : FingerGeometry, optional
        Default: :data:`springgrasp.TABLE1`.
    """
    from .geometry import TABLE1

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
    from .geometry import TABLE1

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
    from . import grasptypes, kinematics
    from .geometry import TABLE1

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
    from . import grasptypes, kinematics, statics
    from .geometry import TABLE1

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
    from . import grasptypes
    from .geometry import TABLE1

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
    from . import rbounds
    from .geometry import TABLE1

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
    from .geometry import TABLE1
    from .stiffness import k_ranges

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
    from .geometry import TABLE1
    from .replication import stored_design_table
    from .stability import grasp_plane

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
    from .replication import stored_design_table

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
    from .replication import range_deviation, stored_design_table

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
    from .geometry import TABLE1
    from .replication import QUANTITY_BOUNDS, stored_table
    from .stiffness import k_ranges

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
    from .replication import stored_table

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
    from .replication import stored_table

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
    from .replication import stored_table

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
    from .replication import stored_table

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
    from .replication import stored_table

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
    from .replication import stored_table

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
    from .replication import stored_table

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
    from .replication import stored_table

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


# ---------------------------------------------------------------------------------- simulation
def campaign_setup(doc: dict[str, Any]) -> Table:
    """The settings of the stored MuJoCo outcome-map campaign.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    cfg, S = doc["config"], doc["summary"]
    p, t = cfg["params"], S["time_per_sim"]
    rows = [["K values", ", ".join(f"{k:#.3g}" for k in cfg["K_values"]), _K],
            ["Ta, mu, r_obj", f"{cfg['Ta']:#.3g}, {cfg['mu']:#.3g}, {cfg['r_obj']:#.3g}", "N m, 1, L"],
            ["grid of states", f"{len(cfg['theta2_deg'])} x {len(cfg['p2_frac'])} ({cfg['grid']})", None],
            ["theta2", f"{cfg['theta2_deg'][0]:#.4g} to {cfg['theta2_deg'][-1]:#.4g}", "deg"],
            ["time step", f"{p['timestep']:#.3g}", "s"],
            ["damping (tau)", f"{p['damping']:#.3g} ({p['damping'] / cfg['Ta']:#.3g} s)", "N m s/rad"],
            ["ramp, hold", f"{p['ramp']:#.3g}, {p['hold']:#.3g}", "tau"],
            ["simulations", f"{t['n']}", None],
            ["time per simulation: mean, median, max", f"{t['mean_s']:#.3g}, {t['median_s']:#.3g}, {t['max_s']:#.3g}",
             "s"],
            ["whole campaign", f"{S['total_wall_time_s']:.0f}", "s"]]
    return Table([Column("setting", align="left"), Column("value"), Column("unit", align="left")], rows)


def agreement(doc: dict[str, Any]) -> Table:
    """Agreement of each analytic variant with the simulated outcomes, per object mode and K.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    variants: list[str] = []
    for byK in doc["summary"]["agreement"].values():
        for byv in byK.values():
            variants += [v for v in byv if v not in variants]
    rows = []
    for mode, byK in doc["summary"]["agreement"].items():
        for K, byv in byK.items():
            row: list[Any] = [mode, float(K)]
            for v in variants:
                x = byv.get(v, {})
                cat = x.get("category_agreement")
                row.append(f"{cat:.3f} / {x['stability_agreement']:.3f}" if cat is not None
                           else f"- / {x['stability_agreement']:.3f}")
            rows.append(row)
    return Table([Column("object", align="left"), Column("K", _K, ".2f")] + [Column(v.replace("_", " ")) for v in variants],
                 rows, notes="Each cell: category agreement / stability agreement (fractions of the grid).")


def per_category(doc: dict[str, Any]) -> Table:
    """States per predicted category of the paper's rule: analytic count / simulated count (fraction agreeing).

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    cats: list[str] = []
    rows = []
    for mode, byK in doc["summary"]["agreement"].items():
        for K, byv in byK.items():
            pc = byv["paper"]["per_category"]
            cats += [c for c in pc if c not in cats]
            rows.append((mode, float(K), pc))
    out = [[mode, K] + [f"{pc[c]['n_analytic']}/{pc[c]['n_sim']}" + ("" if pc[c]["fraction"] is None
                                                                       else f" ({pc[c]['fraction']:.3f})")
                        for c in cats] for mode, K, pc in rows]
    return Table([Column("object", align="left"), Column("K", _K, ".2f")] + [Column(c) for c in cats], out,
                 notes="Each cell: states predicted / simulated in the category (fraction of the predicted that agree).")


def equilibrium_error(doc: dict[str, Any]) -> Table:
    """Where simulated 3-point grasps settle, against Eq. (17) and the Coulomb end state.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    rows = []
    for mode, byK in doc["summary"]["equilibrium_error"].items():
        for K, e in byK.items():
            b = e["in_static_friction_band"]
            rows.append([mode, float(K), e["eq17_abs_over_L2"]["n"], e["eq17_abs_over_L2"]["median"],
                         e["eq17_abs_over_L2"]["max"], f"{b['inside']}/{b['n']}",
                         e["vs_coulomb_final_p2_over_L2"]["median"], e["vs_coulomb_final_p2_over_L2"]["max"],
                         e["vs_coulomb_final_theta2_deg"]["median"],
                         f"{e['eq16_4point_abs_over_L2']['n']}, {e['eq15_5point_abs_over_L2']['n']}"])
    return Table([Column("object", align="left"), Column("K", _K, ".2f"), Column("n", fmt="d"),
                  Column("|p2 - e|/L2 median", fmt="#.3g"), Column("max", fmt="#.3g"),
                  Column("in band"), Column("|dp2|/L2 vs Coulomb, median", fmt="#.3g"), Column("max", fmt="#.3g"),
                  Column("|dtheta2| median", "deg", "#.3g"), Column("n Eq. 16, Eq. 15")], rows,
                 notes="e from Eq. (17) with +mu; in band: inside the static-friction band; the Coulomb "
                       "columns compare with the end state of the Coulomb-aware motion.")


def halving_campaign(doc: dict[str, Any]) -> Table:
    """Outcomes that survive halving the time step, damping, closing rate (and two model changes).

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    rows = []
    for v, h in doc["summary"]["halving"].items():
        changed = "; ".join(f"K = {c['K']:#.3g}, theta2 = {c['theta2_deg']:#.4g} deg, p2/L2 = {c['p2_frac']:#.3g}: "
                            f"{c['baseline']} -> {c['halved']}" for c in h["changed"])
        rows.append([v.replace("_", " "), f"{h['same_outcome']}/{h['n']}", h["fraction"], h["max_dp2_over_L2"],
                     changed])
    return Table([Column("change", align="left"), Column("same outcome"), Column("fraction", fmt="#.3f"),
                  Column("max |dp2|/L2", fmt="#.3g"), Column("changed states", align="left")], rows)


def settable(doc: dict[str, Any]) -> Table:
    """How much of each distal-contact region a real cylinder can set up, and where F2 turns positive.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.outcome_map.load_campaign`.
    """
    from .sim.analytic import distal_force_sign

    cfg, fine = doc["config"], doc["fine"]
    feas = np.asarray(fine["feasible_free"], dtype=bool)
    th = np.radians(np.linspace(0.0, 130.0, 1301))
    rows = []
    for K in cfg["K_values"]:
        Kk = f"{K:g}"
        paper = np.isin(np.asarray(fine["paper"][Kk]), [fine["codes"]["stable"], fine["codes"]["stuck"]])
        lib = np.asarray(fine["library"][Kk], dtype=bool) if "library" in fine else None
        flips = np.degrees(th[1:][np.diff(distal_force_sign(th, K, cfg["Ta"])) != 0])
        rows.append([K, paper.mean(), (paper & feas).sum() / max(paper.sum(), 1),
                     None if lib is None else lib.mean(),
                     None if lib is None else (lib & feas).sum() / max(lib.sum(), 1),
                     float(flips[0]) if flips.size else None])
    return Table([Column("K", _K, ".2f"), Column("paper's region", fmt=".3f"), Column("of it set up", fmt=".3f"),
                  Column("library's region", fmt=".3f"), Column("of it set up", fmt=".3f"),
                  Column("F2 > 0 above theta2", "deg", "#.3g")], rows,
                 notes="Regions as fractions of the plane; 'set up': a cylinder can be placed in that state.")


def study_setup(study: dict[str, Any]) -> Table:
    """The settings and the run record of the stored S_sim(K) study.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    """
    scfg = study["config"]
    pl, pp = scfg["plane"], scfg["params"]
    rows = [["plane", f"theta2 {np.degrees(pl['theta_lo']):#.4g} to {np.degrees(pl['theta_top']):#.4g} deg, "
             f"p2/L2 0 to 1; {pl['n_theta']} x {pl['n_p']} cells at level 0, a cell "
             f"{(pl['theta_top'] - pl['theta_lo']) / pl['n_theta'] / pl['n_p']:#.3g} rad"]]
    for name, sw in study["sweeps"].items():
        lev = scfg["sweeps"][name]["levels"]
        rows.append([f"sweep {name}", f"mu = {sw['mu']:#.2g}, Ta = {sw['Ta']:#.2g} N m, {len(sw['K'])} K values "
                     f"{sw['K'][0]:#.3g} to {sw['K'][-1]:#.3g} N m/rad, {lev} refinements, "
                     f"{sum(sw['n_sims'])} simulations"])
    rows.append(["halving checks", f"{', '.join(scfg['variants'])} at K = "
                 f"{', '.join(f'{k:#.3g}' for k in scfg['halving_K'])} N m/rad (every other level-0 cell)"])
    rows.append(["settings", f"time step {pp['timestep']:#.3g} s, damping {pp['damping']:#.3g}, ramp "
                 f"{pp['ramp']:#.3g} tau, a run ends when decided after {pp['decide']:#.3g} tau"])
    rows.append(["records", f"{study['records']['n_records']} simulations, run times summing to "
                 f"{study['records']['sim_cpu_s']:.0f} s"])
    runs = study["runs"].values()
    run_wall, run_new = sum(r["wall_time_s"] for r in runs), sum(r["n_new"] for r in runs)
    rows.append(["campaign, resumed", f"{run_new} simulations in {len(study['runs'])} runs, {run_wall:.0f} s wall on 2 "
                 f"workers ({run_new / run_wall / 2:#.3g} per s per core; machine shared, load average "
                 f"{min(r['loadavg_start'][0] for r in runs):#.2g}-{max(r['loadavg_end'][0] for r in runs):#.2g})"])
    for b in study["throughput"]:
        rows.append(["throughput", f"{b['sims_per_s_per_core']:#.3g} simulations per s per core with {b['workers']} "
                     f"worker(s) (load average {b['loadavg_start'][0]:#.2g} at the start)"])
    rr = study.get("rerun")
    if rr:
        rows.append(["one run from scratch", f"{rr['n_new']} simulations in {rr['wall_time_s']:.0f} s wall on "
                     f"{rr['workers']} workers ({rr['sims_per_s_per_core']:#.3g} per s per core, load average "
                     f"{rr['loadavg_start'][0]:#.2g}-{rr['loadavg_end'][0]:#.2g}); records identical to the stored "
                     f"ones: {'yes' if rr['identical_records'] else 'no'}"])
    return Table([Column("", align="left"), Column("value", align="left")], rows)


def area_curve(study: dict[str, Any], sweep: str = "main") -> Table:
    """S_sim(K) of the 3-point plane with its standard error, against the analytic areas, and the outcomes.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    sweep : str
        Name of the sweep.
    """
    sw = study["sweeps"][sweep]
    an = sw["analytic"]["3-point"]
    rows = []
    for i, K in enumerate(sw["K"]):
        oc = sw["outcomes"][i]
        rows.append([K, sw["sim"]["3-point"][i], sw["sim"]["3-point_se"][i], sw["sim"]["3-point+tip"][i],
                     an["paper"][i], an["coulomb"][i], an["coulomb_feasible"][i], oc.get("3-point", 0),
                     oc.get("3-point (fingertip)", 0), sw["n_sims"][i]])
    s4 = ", ".join(f"{v:.4f}" for v in sorted(set(sw["sim"]["4-point"])))
    return Table([Column("K", _K, ".2f"), Column("S_sim", "rad", ".4f"), Column("s.e.", "rad", ".4f"),
                  Column("S_sim, +tip", "rad", ".4f"), Column("paper, Eq. 63", "rad", ".4f"),
                  Column("Coulomb, whole", "rad", ".4f"), Column("Coulomb, set up", "rad", ".4f"),
                  Column("3-point", fmt="d"), Column("at the tip", fmt="d"), Column("closings", fmt="d")], rows,
                 notes=f"Last three columns: simulated closings ending in a 3-point grasp, at the fingertip, "
                       f"and all. S_sim of the 4-point plane takes only the values {s4} rad.")


_METRIC_NAMES = {"paper": "paper's rule (Eq. 63)", "coulomb": "Coulomb-aware, whole plane",
                 "coulomb_feasible": "Coulomb-aware, set-up states", "paper_feasible": "paper's rule, set-up states"}


def verdicts(study: dict[str, Any], sweep: str = "main") -> Table:
    """For one sweep: the simulated optimum and each metric's spring, regret, rank correlation, verdict.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    sweep : str
        Name of the sweep (``main``, ``mu``, ``ta``, ``fixed``).
    """
    from .sim.compare import verdict

    sw = study["sweeps"][sweep]
    rows = []
    for gt in ("3-point", "4-point", "3-point+tip"):
        c = sw["compare"][gt]
        rows.append([gt, "simulation", c["K_opt_sim"], c["S_sim_max"], None, None, ""])
        for m, x in c["metrics"].items():
            rows.append(["", _METRIC_NAMES[m], x["K_opt"], x["S_sim_at_K_opt"], x["regret"], x["spearman"],
                         verdict(c, sw["sim"][gt + "_se"], sw["K"], m)])
    return Table([Column("plane", align="left"), Column("metric", align="left"), Column("K_opt", _K, ".2f"),
                  Column("S_sim(K_opt)", "rad", ".4f"), Column("regret", fmt=".3f"), Column("Spearman", fmt=".3f"),
                  Column("right spring?", align="left")], rows,
                 caption=f"sweep {sweep}: mu = {sw['mu']:g}, Ta = {sw['Ta']:g} N m")


def k_over_ta(study: dict[str, Any]) -> Table:
    """S_sim at equal K/Ta for Ta = 1 and 1.5 N m, with the difference in standard errors.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    """
    rows = []
    for row in study.get("k_over_ta", []):
        r = [row["K_over_Ta"]]
        for gt in ("3-point", "3-point+tip"):
            x = row[gt]
            r += [f"{x['S_main']:.4f} / {x['S_ta']:.4f}", x["diff"] / x["se"] if x["se"] > 0 else 0.0]
        r.append(f"{row['4-point']['S_main']:.4f} / {row['4-point']['S_ta']:.4f}")
        rows.append(r)
    return Table([Column("K/Ta", "1/rad", ".2f"), Column("3-point", "rad"), Column("diff.", "s.e.", "+.1f"),
                  Column("3-point + tip", "rad"), Column("diff.", "s.e.", "+.1f"), Column("4-point", "rad")], rows,
                 notes="Each area: Ta = 1 N m / Ta = 1.5 N m (mu = 0.5).")


def halving_study(study: dict[str, Any]) -> Table:
    """The study's halving checks: outcomes and areas on the checked cells, base and halved.

    Parameters
    ----------
    study : dict
        :func:`springgrasp.sim.compare.load_study`.
    """
    rows = []
    for v, byK in study["halving"].items():
        for K, h in byK.items():
            a = h["area_checker"]
            rows.append([v.replace("_", " "), float(K), h["n"], h["same_outcome"], h["same_label"],
                         f"{a['base']['3-point']:.4f} → {a['variant']['3-point']:.4f}",
                         f"{a['base']['3-point+tip']:.4f} → {a['variant']['3-point+tip']:.4f}"])
    return Table([Column("change", align="left"), Column("K", _K, ".2f"), Column("cells", fmt="d"),
                  Column("same outcome", fmt="d"), Column("same label", fmt="d"),
                  Column("S_sim, 3-point", "rad"), Column("S_sim, 3-point + tip", "rad")], rows,
                 notes="Areas on the checked cells, base → changed.")


def metric_designs(designs: dict[str, Any]) -> Table:
    """The design with each metric: K range, optimum and that metric's own area at it.

    Parameters
    ----------
    designs : dict
        ``metric -> springgrasp.design.design(metric=...)`` for ``paper`` and ``coulomb``.
    """
    rows = []
    for gt in _GT3:
        p, c = designs["paper"].grasp_types[gt], designs["coulomb"].grasp_types[gt]
        rng = f"{p.K_search[0]:.3f} to {p.K_search[1]:.3f}" if p.feasible else "-"
        rows.append([gt, rng, p.K_opt, p.S_max, c.K_opt, c.S_max])
    return Table([Column("grasp", align="left"), Column("K range", _K), Column("K_opt, paper", _K, ".3f"),
                  Column("S_max, paper", "rad", ".4f"), Column("K_opt, Coulomb", _K, ".3f"),
                  Column("S_max, Coulomb", "rad", ".4f")], rows,
                 notes="Each metric's own area at its own optimum.")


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
    from .equilibrium import transmission_torques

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


# ---------------------------------------------------------------------------------- conditions of the simulation
_VERDICT_TEXT = {"holds": "holds", "fails": "fails", "untestable": "untestable", "no choice": "no K (Eq. 11)"}


def conditions_table(doc: dict[str, Any], metric: str = "paper", grasp_type: str = "3-point") -> Table:
    """One row per condition of the design: the simulated optimum and ``metric``'s choice, with error bars.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.verdict.load_conditions`.
    metric : {"paper", "coulomb"}
        The metric whose choice is judged.
    grasp_type : {"3-point", "4-point"}
        The plane.
    """
    rows = []
    for name, c in doc["conditions"].items():
        j = c["judged"][grasp_type]
        m = j["metrics"][metric]
        i_max = c["K"].index(j["K_opt_sim"]) if j["K_opt_sim"] is not None else None
        rows.append([name, j["K_opt_sim"], j["S_sim_max"], None if i_max is None else j["error"][i_max],
                     m["K_opt"], m["fraction"], _VERDICT_TEXT[m["verdict"]], m["K_opt_area"], m["fraction_area"],
                     m["spearman"], m["spearman_band"]])
    lo, hi = doc["K_band"]
    return Table([Column("condition", align="left"), Column("best K (sim)", _K, ".4g"),
                  Column("max S_sim", "rad", ".3f"), Column("±", "rad", ".3f"),
                  Column("K_opt", _K, ".4g"), Column("there / max", fmt=".2f"), Column("verdict", align="left"),
                  Column("K_opt, area alone", _K, ".4g"), Column("there / max", fmt=".2f"),
                  Column("ρ, all K", fmt="+.2f"), Column(f"ρ, K {lo:g}–{hi:g}", fmt="+.2f")], rows,
                 caption=f"{_METRIC_NAMES.get(metric, metric)}, {grasp_type} plane. K_opt: the design's choice "
                         "(within the range of Eq. 11); area alone: the largest S on every simulated K; ± combines "
                         "the sampling standard error with the systematic spread (two of them decide a verdict)")


def onset_table(doc: dict[str, Any], name: str = "onset", grasp_type: str = "3-point") -> Table:
    """``S_sim`` and both metrics' ``S`` per K of one condition (the onset of grasps near the paper's spring).

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.verdict.load_conditions`.
    name : str
        Condition.
    grasp_type : {"3-point", "4-point"}
        The plane.
    """
    c = doc["conditions"][name]
    j = c["judged"][grasp_type]
    rows = [[K, s, e, n, c["metrics"][grasp_type]["paper"][i], c["metrics"][grasp_type]["coulomb"][i]]
            for i, (K, s, e, n) in enumerate(zip(c["K"], c["sim"][grasp_type], j["error"], c["n_sims"]))]
    return Table([Column("K", _K, ".4g"), Column("S_sim", "rad", ".4f"), Column("±", "rad", ".4f"),
                  Column("closings", fmt="d"), Column("paper's S", "rad", ".4f"), Column("Coulomb-aware S", "rad", ".4f")],
                 rows, caption=f"{name}: {c['label']}; {grasp_type} plane")


def systematic_table(doc: dict[str, Any], grasp_type: str = "3-point") -> Table:
    """``S_sim`` of the reference and its variants per K, and the systematic spread (half their range).

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.verdict.load_conditions`.
    grasp_type : {"3-point", "4-point"}
        The plane.
    """
    ref = doc["conditions"]["reference"]
    sp = doc["systematic"][grasp_type]
    names = [v for v in doc["variant_conditions"] if v in doc["conditions"]]
    rows = []
    for i, K in enumerate(ref["K"]):
        row = [K, ref["sim"][grasp_type][i]]
        for v in names:
            cv = doc["conditions"][v]
            row.append(cv["sim"][grasp_type][cv["K"].index(K)] if K in cv["K"] else None)
        rows.append(row + [sp["spread"][i]])
    return Table([Column("K", _K, ".4g"), Column("reference", "rad", ".3f")]
                 + [Column(v, "rad", ".3f") for v in names] + [Column("spread", "rad", ".3f")], rows,
                 caption=f"{grasp_type} plane: S_sim of the reference and of its variants of labels, settling and load")



def engine_agreement(doc: dict[str, Any]) -> Table:
    """Cell by cell, MuJoCo against pymunk: the same outcome, the same label, and the labels that differ.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.engines.load_engine_comparison`.
    """
    rows = []
    for K, a in doc["agreement"].items():
        diff = ", ".join(f"{k.replace('->', ' to ')} ({n})" for k, n in a["label_confusion"].items()
                         if k.split("->")[0] != k.split("->")[1])
        l1 = a.get("level1", {})
        rows.append([float(K), a["n"], a["same_outcome"], a["same_label"], diff or "none",
                     l1.get("n", 0), l1.get("same_outcome", 0), l1.get("same_label", 0)])
    return Table([Column("K", _K, ".2f"), Column("cells", fmt="d"), Column("same outcome", fmt="d"),
                  Column("same label", fmt="d"), Column("labels that differ, MuJoCo to pymunk", align="left"),
                  Column("level-1 cells", fmt="d"), Column("same outcome", fmt="d"), Column("same label", fmt="d")],
                 rows, notes="Labels: 1 a 3-point grasp off the stop, 4 the same held by the fingertip, 0 neither "
                             "(springgrasp.sim.area.sim_label). Level-1 cells: those both engines refined.")


def engine_areas(doc: dict[str, Any]) -> Table:
    """S_sim(K) of the 3-point plane in both engines at the same refinement, with the fingertip holds.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.engines.load_engine_comparison`.
    """
    rows = []
    for K, r in doc["S_sim"].items():
        m, p = r["mujoco"], r["pymunk"]
        rows.append([float(K), m["3-point"], m["3-point_se"], p["3-point"], p["3-point_se"],
                     m["3-point+tip"], p["3-point+tip"], m["4-point"], p["4-point"]])
    return Table([Column("K", _K, ".2f"), Column("MuJoCo S_sim", "rad", ".4f"), Column("s.e.", "rad", ".4f"),
                  Column("pymunk S_sim", "rad", ".4f"), Column("s.e.", "rad", ".4f"),
                  Column("MuJoCo, +tip", "rad", ".4f"), Column("pymunk, +tip", "rad", ".4f"),
                  Column("MuJoCo, 4-point", "rad", ".4f"), Column("pymunk, 4-point", "rad", ".4f")], rows,
                 notes=f"Both from their records with {doc['config']['levels']} level(s) of refinement.")


def engine_checks(doc: dict[str, Any]) -> Table:
    """pymunk's halving checks and the check of the early decision: labels and outcomes that change.

    Parameters
    ----------
    doc : dict
        :func:`springgrasp.sim.engines.load_engine_comparison`.
    """
    rows = []
    checks = [(v, doc["halving"][v]) for v in doc["halving"]] + [("no early decision", doc.get("decide_check", {}))]
    for name, per_K in checks:
        for K, c in per_K.items():
            mj = c.get("mujoco")
            rows.append([name, float(K), c["n"], len(c["label_changed"]), len(c["outcome_changed"]),
                         None if mj is None else mj["n"] - mj["same_label"],
                         None if mj is None else mj["n"] - mj["same_outcome"]])
    tp = doc["throughput"]
    rate = ", ".join(f"{e} {tp[e]['sims_per_cpu_s']:.1f}" for e in ("mujoco", "pymunk") if e in tp)
    return Table(["check", Column("K", _K, ".2f"), Column("cells", fmt="d"), Column("labels changed", fmt="d"),
                  Column("outcomes changed", fmt="d"), Column("MuJoCo: labels changed", fmt="d"),
                  Column("MuJoCo: outcomes changed", fmt="d")], rows,
                 notes=f"Level-0 checkerboard; MuJoCo's columns: the same check of the stored study. "
                       f"Closings per second per core: {rate}.")


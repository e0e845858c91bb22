"""Figures of the grasp-state plane and of the stiffness design: equilibrium
curves (Figs. 9, 12, 15), stability regions (Figs. 10, 13), their area against
K (Figs. 11, 14, 16, 19) and the design results (Figs. 18, 20-23).

Every function takes an optional ``ax`` (or ``fig``) and returns what it drew
on, so that the book only calls library code.  ``theta2`` is drawn in degrees;
areas ``S`` are in [rad] (the plane ``theta2 [rad] x p2 / L2``).
:func:`paper_figure` maps the paper's figure numbers to these functions.

Units: ``K`` [N m/rad], ``Ta`` [N m], ``K / Ta`` [1/rad], ``r_obj`` [L]; areas ``S`` [rad]
(``theta2`` [rad] times ``p2 / L2`` [1]); ``theta2`` in degrees on the axes.
"""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .._validation import real_array, real_scalar
from ..equilibrium import EQUILIBRIUM_GRASP_TYPES, Theta1Rule, c_zero_trajectory, residual_coefficients, trajectory
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from ..grasptypes import GRASP_TYPES
from ..stability import STABLE, GraspPlane
from .artists import GRASP_COLORS
from .artists import axes as _axes

__all__ = [
    "plot_equilibrium_curves",
    "plot_stability_region",
    "plot_stability_regions",
    "plot_area_vs_k",
    "plot_area_curves",
    "plot_design",
    "plot_design_ranges",
    "plot_methods_agreement",
    "paper_figure",
    "FIGURES",
]


def _conditions(Ta: Any, mu: Any, r_obj: Any) -> tuple[float, float, float]:
    """``Ta`` [N m] > 0, ``mu`` [1] of either sign (Section 4.2), ``r_obj`` [L] > 0, validated."""
    return real_scalar("Ta", Ta, positive=True), real_scalar("mu", mu), real_scalar("r_obj", r_obj, positive=True)




def plot_equilibrium_curves(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    K: Sequence[float] = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0),
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
    ax=None,
    n: int = 801,
    ylim: tuple[float, float] = (0.0, 1.2),
):
    """Equilibrium curves ``e / L2`` against ``theta2`` for several K (Figs. 9,
    12, 15; Eqs. 17, 16, 15), with the geometric limit ``p2 = L2``.

    Parameters
    ----------
    grasp_type : {"3-point", "4-point", "5-point"}
    K : sequence of float
        Stiffnesses [N m / rad].
    Ta : float
        Motor torque [N m].
    mu : float
        Friction coefficient (any sign).
    r_obj : float
        Object radius [L].
    geometry : FingerGeometry, optional
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    ax : matplotlib.axes.Axes, optional
    n : int
        Points in ``theta2``.
    ylim : (float, float)
        Vertical range of ``e / L2``.

    Returns
    -------
    matplotlib.axes.Axes
    """
    K = np.atleast_1d(real_array("K", K, positive=True))
    Ta, mu, r_obj = _conditions(Ta, mu, r_obj)
    g = load_geometry(geometry)
    ax = _axes(ax, figsize=(6, 4))
    th = np.linspace(0.0, np.pi, n)
    co = residual_coefficients(th, g, grasp_type, mu=mu, r_obj=r_obj, theta1_rule=theta1_rule)
    cmap = __import__("matplotlib").colormaps["viridis"]
    Ks = list(K)
    for i, K_i in enumerate(Ks):
        A, B = co.at(float(K_i) / Ta)
        with np.errstate(divide="ignore", invalid="ignore"):
            e = B / A / g.L2
        e = np.where(co.ok & (e > ylim[0] - 0.5) & (e < ylim[1] + 0.5), e, np.nan)
        # break the line at poles
        jump = np.abs(np.diff(e, prepend=e[0])) > 0.5
        e[jump] = np.nan
        ax.plot(np.degrees(th), e, color=cmap(i / max(len(Ks) - 1, 1)), label=f"K = {K_i:g}")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="$p_2 = L_2$")
    ax.set_xlim(0, 180)
    ax.set_ylim(*ylim)
    ax.set_xlabel(r"$\theta_2$ [deg]")
    ax.set_ylabel(r"$e / L_2$")
    ax.set_title(f"Equilibrium curves, {grasp_type} grasp (Ta = {Ta:g} N m, mu = {mu:g})")
    ax.legend(fontsize="small", ncol=2)
    return ax


def plot_stability_region(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    K: float = 2.5,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    theta1_rule: Theta1Rule = None,
    ax=None,
    n_grid: int = 300,
    trajectories: int = 8,
    plane: GraspPlane | None = None,
):
    """The stability region in the grasp-state plane (Figs. 10, 13): shaded
    region (method a membership on a grid), equilibrium curve, bounding
    trajectory of Eq. (63), ``C = 0`` trajectory and a few contact trajectories
    (Eq. 18).

    Parameters
    ----------
    K : float
        Stiffness [N m / rad].
    Ta, mu, grasp_type, geometry, r_obj, theta1_rule :
        See :class:`springgrasp.stability.GraspPlane`.
    ax : matplotlib.axes.Axes, optional
    n_grid : int
        Grid for the shading.
    trajectories : int
        Number of thin contact trajectories drawn.
    plane : GraspPlane, optional
        Reuse a prepared plane (then ``mu, grasp_type, geometry, r_obj, theta1_rule``
        are ignored).

    Returns
    -------
    matplotlib.axes.Axes
    """
    K = real_scalar("K", K, positive=True)
    Ta, mu, r_obj = _conditions(Ta, mu, r_obj)
    ax = _axes(ax, figsize=(6, 4))
    if plane is None:
        plane = GraspPlane(geometry, grasp_type, mu, r_obj, theta1_rule=theta1_rule)
    g = plane.geometry
    K_over_Ta = float(K) / float(Ta)
    T, P, _ = plane.grid(n_grid)
    inside = plane.in_region(T, P, K_over_Ta)
    deg = np.degrees
    ax.contourf(deg(T), P / g.L2, inside.astype(float), levels=[0.5, 1.5], colors=["#cfe8ff"])
    th = np.linspace(plane.theta_lo, plane.theta_top, 800)
    e, reg, bounding, tangency = _region_lines(plane, th, plane.coefficients(th), K, Ta)
    for Cv in np.linspace(0.0, plane.C_max, trajectories + 2)[1:-1]:
        ax.plot(deg(th), np.minimum(trajectory(th, Cv, g), 1e9) / g.L2, color="0.75", lw=0.6)
    ax.plot(deg(th), e, color="k", lw=1.5, label="equilibrium curve $e/L_2$")
    if bounding is not None:
        ax.plot(deg(th), bounding, color="tab:blue", ls="--", lw=1.2, label="bounding trajectory (Eq. 64)")
        ax.plot([tangency[0]], [tangency[1]], "o", color="tab:blue", ms=4)
    ax.plot(deg(th), c_zero_trajectory(th, g) / g.L2, color="tab:green", lw=1.2, label="$C = 0$ trajectory")
    ax.axhline(1.0, color="k", lw=0.8, ls=":")
    ax.set_xlim(deg(plane.theta_lo), deg(plane.theta_top))
    ax.set_ylim(0, 1.05)
    ax.set_xlabel(r"$\theta_2$ [deg]")
    ax.set_ylabel(r"$p_2 / L_2$")
    ax.set_title(f"{plane.grasp_type}, K = {K:g}, mu = {plane.mu:g}: S = {reg.area:.3f} rad ({reg.kind})", fontsize="medium")
    ax.legend(fontsize="x-small", loc="upper left")
    return ax


def _region_lines(plane: GraspPlane, th, co, K: float, Ta: float):
    """The lines of the stability region at ``K`` [N m/rad] on the abscissa ``th``
    [rad] with the plane's coefficients ``co`` there: the equilibrium curve
    ``e / L2`` (NaN off the drawn range and across its poles), the region
    (:class:`springgrasp.stability.StabilityRegion`), the bounding trajectory
    ``p2 / L2`` of Eq. (64) and its tangency point ``(theta2 [deg], p2 / L2)``
    (both None for an empty region).  Shared by :func:`plot_stability_region`
    and the stability explorer."""
    g = plane.geometry
    A, B = co.at(float(K) / float(Ta))
    with np.errstate(divide="ignore", invalid="ignore"):
        e = B / A / g.L2
    e = np.where((e > -0.2) & (e < 1.5), e, np.nan)
    e[np.abs(np.diff(e, prepend=e[0])) > 0.5] = np.nan
    reg = plane.region(K, Ta)
    if not np.isfinite(reg.C_star):
        return e, reg, None, None
    return e, reg, trajectory(th, reg.C_star, g) / g.L2, (np.degrees(reg.theta_i2), reg.p_i / g.L2)


def plot_stability_regions(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    Ta: float = 1.0,
    r_obj: float = 1.5,
    *,
    panels: Sequence[tuple[float, float]] = ((1.5, 0.2), (2.5, 0.2), (1.5, 0.5), (2.5, 0.5)),
    theta1_rule: Theta1Rule = None,
    fig=None,
    n_grid: int = 200,
):
    """Panels of stability regions for pairs ``(K, mu)`` (Figs. 10, 13).

    Parameters
    ----------
    grasp_type : str
    panels : sequence of (float, float)
        ``(K [N m / rad], mu)`` per panel.
    Ta, r_obj, geometry, theta1_rule :
        See :func:`plot_stability_region`.
    fig : matplotlib.figure.Figure, optional
    n_grid : int

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    n = len(panels)
    cols = 2 if n > 1 else 1
    rows = int(np.ceil(n / cols))
    if fig is None:
        fig = plt.figure(figsize=(6 * cols, 4 * rows))
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    planes: dict[float, GraspPlane] = {}
    for ax, (K, mu) in zip(axes, panels):
        if mu not in planes:
            planes[mu] = GraspPlane(geometry, grasp_type, mu, r_obj, theta1_rule=theta1_rule)
        plot_stability_region(geometry, grasp_type, K, Ta, ax=ax, n_grid=n_grid, plane=planes[mu])
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig


def plot_area_vs_k(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    K: ArrayLike | None = None,
    Ta: float = 1.0,
    r_obj: float = 1.5,
    *,
    mus: Sequence[float] = (0.2, 0.5, -0.2, -0.5),
    theta1_rule: Theta1Rule = None,
    ax=None,
):
    """Area ``S`` of the stability region against K for several frictions
    (Figs. 11, 14), the maximum of each curve marked.

    Parameters
    ----------
    grasp_type : str
    mus : sequence of float
        Friction coefficients (any sign, as in the paper's +-0.2, +-0.5).
    K : array_like, optional
        Stiffnesses [N m / rad]; default ``linspace(0.02, 8, 400) * Ta``.
    Ta, r_obj, geometry, theta1_rule :
        See :class:`springgrasp.stability.GraspPlane`.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    mus = np.atleast_1d(real_array("mus", mus))
    K = None if K is None else real_array("K", K, positive=True)
    Ta, _, r_obj = _conditions(Ta, 0.0, r_obj)
    ax = _axes(ax, figsize=(6, 4))
    Ks = np.linspace(0.02, 8.0, 400) * Ta if K is None else K
    for mu in mus:
        plane = GraspPlane(geometry, grasp_type, mu, r_obj, theta1_rule=theta1_rule)
        S = plane.area_boundary(Ks / Ta)
        (line,) = ax.plot(Ks, S, label=f"mu = {mu:g}")
        i = int(np.argmax(S))
        ax.plot([Ks[i]], [S[i]], "o", color=line.get_color(), ms=4)
    ax.set_xlabel("K [N m / rad]")
    ax.set_ylabel("S [rad]")
    ax.set_title(f"Area of the stability region, {grasp_type} grasp (Ta = {Ta:g} N m)")
    ax.legend(fontsize="small")
    return ax


def plot_area_curves(
    geometry: FingerGeometry | None = None,
    K: ArrayLike | None = None,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    grasp_types: Sequence[str] = EQUILIBRIUM_GRASP_TYPES,
    ax=None,
):
    """``S(K)`` of the 3-, 4- and 5-point grasps for one set of conditions
    (Figs. 16, 19), regardless of the K ranges.

    Parameters
    ----------
    Ta : float
    mu : float
    r_obj : float
    geometry : FingerGeometry, optional
    K : array_like, optional
        Default ``linspace(0.02, 10, 400) * Ta`` [N m / rad].
    grasp_types : sequence of str
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    K = None if K is None else real_array("K", K, positive=True)
    Ta, mu, r_obj = _conditions(Ta, mu, r_obj)
    ax = _axes(ax, figsize=(6, 4))
    Ks = np.linspace(0.02, 10.0, 400) * Ta if K is None else np.asarray(K, dtype=float)
    for m in grasp_types:
        S = GraspPlane(geometry, m, mu, r_obj).area_boundary(Ks / Ta)
        ax.plot(Ks, S, color=GRASP_COLORS.get(m), label=m)
    ax.set_xlabel("K [N m / rad]")
    ax.set_ylabel("S [rad]")
    ax.set_title(f"Area of the stability regions (Ta = {Ta:g} N m, mu = {mu:g}, r_obj = {r_obj:g})", fontsize="medium")
    ax.legend(fontsize="small")
    return ax


def plot_design(
    design_result: Any,
    *,
    ax=None,
    paper: dict[str, tuple[float, float]] | None = None,
    grasp_types: Sequence[str] = EQUILIBRIUM_GRASP_TYPES,
):
    """Result of the design procedure (Figs. 18, 21, 23): ``S(K)`` of each grasp
    type inside its K range, the optimum marked; optionally the paper's optimal
    ranges as hatched spans labelled as the paper's.

    Parameters
    ----------
    design_result : springgrasp.design.Design
    ax : matplotlib.axes.Axes, optional
    paper : dict of str to (float, float), optional
        The paper's optimal K ranges [N m / rad] by grasp type (expected values).
    grasp_types : sequence of str

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, figsize=(7, 4))
    for m in grasp_types:
        md = design_result.grasp_types.get(m)
        if md is None or not md.feasible:
            continue
        c = GRASP_COLORS.get(m)
        ax.plot(md.K, md.S, color=c, label=f"{m}: K_opt = {md.K_opt:.3g}, S = {md.S_max:.3f}")
        ax.plot([md.K_opt], [md.S_max], "o", color=c)
        if paper and m in paper:
            lo, hi = paper[m]
            ax.axvspan(lo, hi, color=c, alpha=0.15, hatch="//", label=f"paper's optimum, {m}: {lo:g}-{hi:g}")
    ax.set_xlabel("K [N m / rad]")
    ax.set_ylabel("S [rad]")
    ax.set_title(f"Design result (Ta = {design_result.Ta:g} N m, mu = {design_result.mu:g}, r_obj = {design_result.r_obj:g})",
                 fontsize="medium")
    ax.legend(fontsize="x-small")
    return ax


def plot_design_ranges(design_result: Any, *, ax=None, grasp_types: Sequence[str] = GRASP_TYPES[:3]):
    """K range of each grasp type with the design optimum marked (Figs. 20, 22
    with the design overlaid; the bare ranges are
    :func:`springgrasp.plotting.plot_k_ranges`).

    Parameters
    ----------
    design_result : springgrasp.design.Design
    ax : matplotlib.axes.Axes, optional
    grasp_types : sequence of str

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = _axes(ax, figsize=(6, 3))
    labels = []
    for i, m in enumerate(grasp_types):
        md = design_result.grasp_types.get(m)
        labels.append(m)
        if md is None or not md.feasible:
            ax.text(0.0, i, "  not feasible", va="center", fontsize="small")
            continue
        ax.barh(i, md.K_max - md.K_min, left=md.K_min, height=0.5, color=GRASP_COLORS.get(m), alpha=0.6)
        ax.plot([md.K_opt], [i], "kD", ms=5)
        ax.text(md.K_max, i, f"  [{md.K_min:.3g}, {md.K_max:.3g}], K_opt = {md.K_opt:.3g}", va="center", fontsize="x-small")
    ax.axvline(0.0, color="k", lw=0.6)
    ax.set_yticks(range(len(labels)), labels)
    ax.set_xlabel("K [N m / rad]")
    ax.set_title(f"K ranges and optimum (Ta = {design_result.Ta:g} N m)", fontsize="medium")
    return ax


def plot_methods_agreement(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    K: float = 2.5,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    n_grid: int = 150,
    ax=None,
):
    """Method (b)'s classified grid against method (a)'s region: cells where
    they disagree are marked (they lie along the boundary).

    Parameters
    ----------
    K : float
    grasp_type, Ta, mu, r_obj, geometry :
        See :class:`springgrasp.stability.GraspPlane`.
    n_grid : int
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    K = real_scalar("K", K, positive=True)
    Ta, mu, r_obj = _conditions(Ta, mu, r_obj)
    ax = _axes(ax, figsize=(6, 4))
    plane = GraspPlane(geometry, grasp_type, mu, r_obj)
    K_over_Ta = K / Ta
    T, P, cell = plane.grid(n_grid)
    a = plane.in_region(T, P, K_over_Ta)
    out, _ = plane.classify(T, P, K_over_Ta)
    b = out == STABLE
    g = plane.geometry
    ax.contourf(np.degrees(T), P / g.L2, b.astype(float), levels=[0.5, 1.5], colors=["#cfe8ff"])
    dis = a != b
    ax.plot(np.degrees(T[dis]), P[dis] / g.L2, "r.", ms=2, label=f"cells that disagree: {int(dis.sum())}")
    Sa = float(plane.area_boundary(K_over_Ta))
    Sb = float(np.count_nonzero(b) * cell)
    ax.set_title(f"{grasp_type}, K = {K:g}: S_a = {Sa:.4f}, S_b = {Sb:.4f} rad ({n_grid}^2 grid)", fontsize="medium")
    ax.set_xlabel(r"$\theta_2$ [deg]")
    ax.set_ylabel(r"$p_2 / L_2$")
    ax.legend(fontsize="small")
    return ax


# --------------------------------------------------------------------------- paper figures
def _fig_design(Ta: float, **kw):
    from ..design import design

    d = design(Ta=Ta, n_k=kw.pop("n_k", 201))
    return d


def _paper_opt(Ta: float) -> dict[str, tuple[float, float]]:
    from ..replication.paper import paper_optimum_ranges

    return paper_optimum_ranges(Ta)


FIGURES: dict[int, str] = {
    9: "equilibrium curves, 3-point (plot_equilibrium_curves)",
    10: "stability regions, 3-point (plot_stability_regions)",
    11: "S(K), 3-point, several mu (plot_area_vs_k)",
    12: "equilibrium curves, 4-point",
    13: "stability regions, 4-point",
    14: "S(K), 4-point, several mu",
    15: "equilibrium curves, 5-point",
    16: "S(K) of all grasp types, Ta = 1 (plot_area_curves)",
    18: "design result, Ta = 1 (plot_design)",
    19: "S(K) of all grasp types, Ta = 0.5",
    20: "K ranges with the optimum, Ta = 0.5 (plot_design_ranges)",
    21: "design result, Ta = 0.5",
    22: "K ranges with the optimum, Ta = 1.5",
    23: "design result, Ta = 1.5",
}


def paper_figure(number: int, *, ax=None, paper: bool = True, **kw: Any):
    """Draw the model's version of the paper's figure ``number`` (see :data:`FIGURES`).

    Parameters
    ----------
    number : int
        9-16 or 18-23.
    ax : matplotlib.axes.Axes, optional
        Ignored for the multi-panel Figs. 10 and 13.
    paper : bool
        Overlay the paper's optimal ranges in the design figures (expected values).
    **kw :
        Passed to the underlying function.

    Returns
    -------
    matplotlib.axes.Axes or matplotlib.figure.Figure
    """
    if number in (9, 12, 15):
        grasp_type = {9: "3-point", 12: "4-point", 15: "5-point"}[number]
        return plot_equilibrium_curves(None, grasp_type, ax=ax, **kw)
    if number in (10, 13):
        return plot_stability_regions(None, {10: "3-point", 13: "4-point"}[number], **kw)
    if number in (11, 14):
        return plot_area_vs_k(None, {11: "3-point", 14: "4-point"}[number], ax=ax, **kw)
    if number in (16, 19):
        return plot_area_curves(Ta={16: 1.0, 19: 0.5}[number], ax=ax, **kw)
    if number in (18, 21, 23):
        Ta = {18: 1.0, 21: 0.5, 23: 1.5}[number]
        return plot_design(_fig_design(Ta, **kw), ax=ax, paper=_paper_opt(Ta) if paper else None)
    if number in (20, 22):
        Ta = {20: 0.5, 22: 1.5}[number]
        return plot_design_ranges(_fig_design(Ta, **kw), ax=ax)
    raise InvalidParameterError("number", f"must be one of {sorted(FIGURES)}, got {number!r}")

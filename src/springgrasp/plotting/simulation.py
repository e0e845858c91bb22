"""Figures of the simulation chapter, drawn from a saved campaign document
(:func:`springgrasp.sim.outcome_map.load_campaign`); nothing is re-simulated."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._validation import int_arg, real_array, real_scalar
from ..errors import InvalidParameterError
from ..sim.outcome_map import CATEGORIES, analytic_category, sim_category
from .artists import draw_gripper_artists, figure_axes, finger_points, offline_jshtml

__all__ = ["plot_outcome_maps", "plot_agreement", "plot_history", "plot_simulated_areas", "draw_gripper", "animate_closing", "CATEGORY_COLORS"]

CATEGORY_COLORS = {"distal": "#2ca02c", "enveloping": "#1f77b4", "ejection": "#d62728", "limit": "#7f7f7f"}
_FILL = {"distal": "#d9f2d9", "enveloping": "#d6e6f5", "ejection": "#f7d4d4", "limit": "#ececec"}
_MARK = {"3-point": "o", "2-point": "s", "4-point": "^", "5-point": "*", "proximal-only": "v", "ejection": "x"}


def _nan(x):
    return np.array([[np.nan if v is None else v for v in row] for row in x], dtype=float)


def _require(value: Any, name: str, key: str, message: str) -> None:
    """InvalidParameterError ``name``: ``message``, unless ``value`` is a dict with ``key``."""
    if not isinstance(value, dict) or key not in value:
        raise InvalidParameterError(name, message)


def _history(example: dict[str, Any]) -> dict[str, np.ndarray]:
    """A stored closing's history as float arrays (a stored null is NaN)."""
    return {k: np.asarray([np.nan if v is None else v for v in vals], dtype=float)
            for k, vals in example["history"].items()}


def _check(doc: dict[str, Any], object_mode: str, variant: str) -> None:
    _require(doc, "doc", "sim", "must be a campaign document (load_campaign)")
    if object_mode not in doc["sim"]:
        raise InvalidParameterError("object_mode", f"must be one of {sorted(doc['sim'])}, got {object_mode!r}")
    if variant not in doc["analytic"]:
        raise InvalidParameterError("variant", f"must be one of {sorted(doc['analytic'])}, got {variant!r}")


def plot_outcome_maps(doc: dict[str, Any], object_mode: str = "free", variant: str = "paper", *, axes=None):
    """Outcome maps of the grasp-state plane, one panel per K.

    Background: the analytic category of every state of a fine grid
    (``variant`` of :data:`springgrasp.sim.outcome_map.ANALYTIC_VARIANTS`), the
    equilibrium curves ``e(+mu)`` (solid) and ``e(-mu)`` (dashed) of Eq. (17)
    and the boundary of the states that can be set up with the object on the
    symmetry line (dotted; below it the cylinder would overlap the proximal
    phalanx or the palm) and, when the campaign recorded it, the 3-point
    stability region of :mod:`springgrasp.stability` (magenta).  Markers: the simulated outcome of every grid state,
    coloured by category, shaped by grasp type, black edge where the
    simulation and the analytic category disagree.

    Parameters
    ----------
    doc : dict
        Campaign document (:func:`springgrasp.sim.outcome_map.load_campaign`).
    object_mode : {"free", "fixed"}
        Which simulations to draw.
    variant : str
        Analytic variant for the background.
    axes : sequence of matplotlib Axes, optional
        One per K; default a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D

    _check(doc, object_mode, variant)
    cfg = doc["config"]
    Ks = list(doc["sim"][object_mode])
    fig, axes = figure_axes(axes, len(Ks), figsize=(4.2 * len(Ks), 3.9), sharey=True)
    fine = doc["fine"]
    ft, fq = np.asarray(fine["theta2_deg"]), np.asarray(fine["p2_frac"])
    inv = {v: k for k, v in fine["codes"].items()}
    cats = list(CATEGORIES)
    cmap = ListedColormap([_FILL[c] for c in cats])
    lim = tuple(math.radians(v) for v in cfg["theta2_limits_deg"])
    L2 = cfg["geometry"]["L2"]
    th_grid = np.asarray(cfg["theta2_deg"])
    q_grid = np.asarray(cfg.get("p2_frac_grid", [cfg["p2_frac"]] * len(cfg["theta2_deg"])), dtype=float)
    for ax, Kk in zip(axes, Ks):
        codes = np.asarray(fine[variant][Kk])
        cat_idx = np.vectorize(lambda c: cats.index(analytic_category(inv[int(c)])) if analytic_category(inv[int(c)]) in cats else -1)(codes)
        img = np.ma.masked_less(cat_idx.astype(float), 0)
        ax.pcolormesh(ft, fq, img.T, cmap=cmap, vmin=-0.5, vmax=len(cats) - 0.5, shading="nearest")
        feas = np.asarray(fine["feasible_free"], dtype=float)
        ax.contour(ft, fq, feas.T, levels=[0.5], colors="k", linestyles=":", linewidths=1.0)
        lib = fine.get("library", {}).get(Kk)
        if lib is not None and np.any(lib):
            ax.contour(ft, fq, np.asarray(lib, dtype=float).T, levels=[0.5], colors="m", linewidths=1.0)
        cv = doc["curves"]
        ct = np.asarray(cv["theta2_deg"])
        for key, ls in (("e_plus", "-"), ("e_minus", "--")):
            e = np.asarray([np.nan if v is None else v for v in cv[Kk][key]]) / L2
            e[(e < 0) | (e > 1)] = np.nan
            ax.plot(ct, e, "k", ls=ls, lw=1.2)
        s = doc["sim"][object_mode][Kk]
        a = doc["analytic"][variant][Kk]["outcome"]
        th_fin = _nan(s["theta2"])
        for i, t in enumerate(th_grid):
            for j, qq in enumerate(q_grid[i]):
                o = s["outcome"][i][j]
                if o == "infeasible":
                    ax.plot(t, qq, ".", color="0.6", ms=3)
                    continue
                cs = sim_category(o, th_fin[i, j], lim)
                ca = analytic_category(a[i][j])
                ax.plot(t, qq, _MARK.get(o, "o"), color=CATEGORY_COLORS[cs], ms=7,
                        mec="k" if cs != ca else CATEGORY_COLORS[cs], mew=1.3 if cs != ca else 0.5)
        ax.set_title(f"K = {Kk} N m/rad ({object_mode} object)")
        ax.set_xlabel(r"$\theta_2$ [deg]")
        ax.set_xlim(ft[0], ft[-1])
        ax.set_ylim(0, 1)
    axes[0].set_ylabel(r"$p_2 / L_2$")
    handles = [Line2D([], [], marker="s", ls="", color=_FILL[c], mec="0.5", ms=10, label=f"analytic: {c}") for c in cats]
    handles += [Line2D([], [], marker=m, ls="", color="0.3", label=f"sim: {o}") for o, m in _MARK.items()]
    handles += [Line2D([], [], color="k", label=r"Eq. 17, $e(+\mu)$"), Line2D([], [], color="k", ls="--", label=r"$e(-\mu)$"),
                Line2D([], [], color="k", ls=":", label="set-up boundary"),
                Line2D([], [], color="m", label="springgrasp.stability region")]
    fig.legend(handles=handles, loc="lower center", ncol=7, fontsize=7, frameon=False)
    fig.subplots_adjust(bottom=0.27, wspace=0.08)
    return fig


def plot_agreement(doc: dict[str, Any], *, axes=None):
    """Agreement per object mode (free or fixed; one panel each) and K: bars = category
    agreement of each analytic variant, black dots = stability agreement
    (distal equilibrium or not), magenta diamonds = stability agreement with
    the region of :mod:`springgrasp.stability` (when recorded).

    Parameters
    ----------
    doc : dict
        Campaign document.
    axes : sequence of matplotlib Axes, optional
        One per object mode; default a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    _require(doc, "doc", "summary", "must be a campaign document (load_campaign)")
    ag = doc["summary"]["agreement"]
    object_modes = list(ag)
    fig, axes = figure_axes(axes, len(object_modes), figsize=(5.2 * len(object_modes), 3.4), sharey=True)
    variants = [v for v in doc["analytic"]]
    colors = ["#4c72b0", "#55a868", "#dd8452", "#8172b2"]
    w = 0.8 / len(variants)
    for ax, object_mode in zip(axes, object_modes):
        Ks = list(ag[object_mode])
        xs = np.arange(len(Ks))
        for k, v in enumerate(variants):
            cat = [ag[object_mode][K][v]["category_agreement"] or 0.0 for K in Ks]
            stab = [ag[object_mode][K][v]["stability_agreement"] or 0.0 for K in Ks]
            x = xs - 0.4 + w * (k + 0.5)
            ax.bar(x, cat, w, color=colors[k % len(colors)], label=v)
            ax.plot(x, stab, "k.", ms=8, label="stability agreement" if k == 0 else None)
        lib = [ag[object_mode][K].get("library_3point_region", {}).get("stability_agreement") for K in Ks]
        if any(v is not None for v in lib):
            ax.plot(xs, [np.nan if v is None else v for v in lib], "mD", ms=6, label="vs springgrasp.stability")
        ax.set_xticks(xs)
        ax.set_xticklabels([f"K = {K}" for K in Ks])
        ax.set_title(f"{object_mode} object")
        ax.set_ylim(0, 1.05)
    axes[0].set_ylabel("fraction of grid states")
    axes[-1].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig


def plot_history(example: dict[str, Any], *, axes=None):
    """Time history of one saved simulation (``doc["examples"][k]``):
    joint angles, distal contact point and contact forces.

    Parameters
    ----------
    example : dict
        One entry of ``doc["examples"]``.
    axes : sequence of 3 matplotlib Axes, optional
        Default a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    _require(example, "example", "history", "must be an entry of doc['examples']")
    h = _history(example)
    fig, axes = figure_axes(axes, 3, figsize=(11, 2.9))
    t = h["t"]
    axes[0].plot(t, np.degrees(h["theta1"]), label=r"$\theta_1$")
    axes[0].plot(t, np.degrees(h["theta2"]), label=r"$\theta_2$")
    axes[0].set_ylabel("deg")
    axes[0].legend(fontsize=8)
    axes[1].plot(t, h["p2"] / example.get("L2", 2.0))
    axes[1].set_ylabel(r"$p_2/L_2$")
    axes[1].set_ylim(0, 1)
    for key, lab in (("F_palm", "palm"), ("F_prox", "proximal"), ("F_dist", "distal")):
        axes[2].plot(t, h[key], label=lab)
    axes[2].set_ylabel("normal force [N]")
    axes[2].legend(fontsize=8)
    for a in axes:
        a.set_xlabel("t [s]")
    fig.suptitle(example.get("title", ""), fontsize=9)
    fig.tight_layout()
    return fig


_METRIC_STYLE = {
    "paper": ("Eq. 63, paper's rule (springgrasp.stability)", "#1f77b4", "-"),
    "coulomb": ("Coulomb-aware rule, whole plane", "#ff7f0e", "-"),
    "coulomb_feasible": ("Coulomb-aware rule, states that can be set up", "#ff7f0e", "--"),
    "paper_feasible": ("paper's rule, states that can be set up", "#1f77b4", "--"),
}


def plot_simulated_areas(study: dict[str, Any], grasp_type: str = "3-point", sweep: str = "main", *, ax=None):
    """``S(K)`` of the analytic metrics and the simulated ``S_sim(K)`` (with
    two standard errors; dotted: counting the closings that end held by the
    fingertip) for one plane, from the stored study
    (``springgrasp/data/sim_area.json``); a marker at each ``K_opt``.

    Parameters
    ----------
    study : dict
        The study document written by ``scripts/sim_area_campaign.py --analyse``.
    grasp_type : {"3-point", "4-point"}
        Plane.
    sweep : str
        Sweep of the study (``"main"``, ``"mu"``, ``"ta"``).
    ax : matplotlib Axes, optional
        Default a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    _require(study, "study", "sweeps", "must be the study document (sim_area.json)")
    if sweep not in study["sweeps"]:
        raise InvalidParameterError("sweep", f"must be one of {sorted(study['sweeps'])}, got {sweep!r}")
    sw = study["sweeps"][sweep]
    if grasp_type not in sw["sim"]:
        raise InvalidParameterError("grasp_type", f"must be '3-point' or '4-point', got {grasp_type!r}")
    fig, ax = figure_axes(ax, figsize=(7.5, 4.2))
    K = np.asarray(sw["K"])
    an = sw["analytic"][grasp_type]
    comp = sw["compare"][grasp_type]
    for m, (lab, col, ls) in _METRIC_STYLE.items():
        if m not in an:
            continue
        y = np.asarray(an[m])
        ax.plot(K, y, ls, color=col, lw=1.6, label=lab)
        ko = comp["metrics"][m]["K_opt"]
        if ko is not None:
            ax.plot([ko], [y.max()], "v", color=col, ms=8, mec="k", mew=0.6)
    s = np.asarray(sw["sim"][grasp_type])
    se = np.asarray(sw["sim"][grasp_type + "_se"])
    ax.errorbar(K, s, yerr=2 * se, fmt="o-", color="#2ca02c", lw=1.8, ms=5, capsize=2,
                label="simulation, $S_{sim}$ ($\\pm 2$ s.e.)")
    if comp["K_opt_sim"] is not None:
        ax.plot([comp["K_opt_sim"]], [s.max()], "*", color="#2ca02c", ms=15, mec="k", mew=0.6)
    tip = sw["sim"].get(grasp_type + "+tip")
    if tip is not None and np.any(np.asarray(tip) != s):
        ax.plot(K, tip, "o:", color="#2ca02c", ms=3, lw=1.2, label="simulation, with fingertip holds ($p_2 \\geq 0.99 L_2$)")
    ax.set_xlabel("K [N m/rad]")
    ax.set_ylabel("area of the stability region [rad]")
    ax.set_title(f"{grasp_type} plane, mu = {sw['mu']:g}, Ta = {sw['Ta']:g} N m, r_obj = {study['config']['r_obj']:g}"
                 " (markers: K_opt)", fontsize=9)
    ax.set_xlim(0, K.max() * 1.02)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7.5, loc="best")
    fig.tight_layout()
    return fig


def draw_gripper(ax, theta1: float, theta2: float, y_obj: float, *, geometry=None, r_obj: float = 1.5):
    """Draw the symmetric gripper and the object at one state (palm frame).

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    theta1, theta2 : float
        Finger pose [rad] (both fingers, mirrored about the symmetry line).
    y_obj : float
        Height of the object's centre above the palm [L].
    geometry : FingerGeometry, optional
        Default Table 1.
    r_obj : float
        Object radius [L].

    Returns
    -------
    springgrasp.plotting.artists.GripperArtists
        The palm's, the fingers' and the object's artists (``obj``, ``lines``),
        and ``ax``; :func:`animate_closing` moves them with ``update``.
    """
    theta1, theta2 = real_scalar("theta1", theta1), real_scalar("theta2", theta2)
    y_obj, r_obj = real_scalar("y_obj", y_obj), real_scalar("r_obj", r_obj, positive=True)
    from ..geometry import load_geometry

    g = load_geometry(geometry)
    return draw_gripper_artists(ax, "simulation", g, finger_points(theta1, theta2, g), obj=(y_obj, r_obj))


def animate_closing(example: dict[str, Any], *, geometry=None, r_obj: float = 1.5, frames: int = 36,
                    figsize: tuple[float, float] = (4.6, 4.2), dpi: int = 72) -> str:
    """A self-contained HTML player (no kernel, no network) of one recorded closing.

    Drawn by :func:`draw_gripper` at the first recorded ``theta1``, ``theta2``
    and ``y_obj`` of ``example["history"]`` (a stored simulation) and moved to
    the others frame by frame, with the time,
    the contacts carrying force and the grasp-state ``(theta2, p2 / L2)`` in the
    title; converted with :func:`springgrasp.plotting.artists.offline_jshtml`.

    Parameters
    ----------
    example : dict
        ``{"history": {"t", "theta1", "theta2", "y_obj", "p2", "F_palm", "F_prox", "F_dist"}, "title": str}``.
    geometry : FingerGeometry, optional
        Default Table 1.
    r_obj : float
        Object radius [L].
    frames : int
        Frames of the player (evenly spaced over the recorded samples).
    figsize : (float, float)
        Figure size [in].
    dpi : int
        Resolution of the frames.

    Returns
    -------
    str
        HTML.
    """
    r_obj, frames = real_scalar("r_obj", r_obj, positive=True), int_arg("frames", frames, 2)
    figsize, dpi = real_array("figsize", figsize, positive=True), int_arg("dpi", dpi, 1)
    if figsize.shape != (2,):
        raise InvalidParameterError("figsize", "must be two numbers WIDTH HEIGHT")
    _require(example, "example", "history", "must hold a recorded 'history'")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from ..geometry import load_geometry

    g = load_geometry(geometry)
    h = _history(example)
    n = len(h["t"])
    idx = np.unique(np.linspace(0, n - 1, max(2, min(frames, n))).round().astype(int))
    fig, ax = plt.subplots(figsize=tuple(figsize), dpi=dpi)
    reach = g.L0 + g.L1 + g.L2
    gripper = draw_gripper(ax, h["theta1"][idx[0]], h["theta2"][idx[0]], h["y_obj"][idx[0]], geometry=g, r_obj=r_obj)
    title = ax.set_title("", fontsize=7)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-1.6, reach + 0.3)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])

    def frame(k):
        i = idx[k]
        gripper.update(g, finger_points(h["theta1"][i], h["theta2"][i], g), (h["y_obj"][i], r_obj))
        on = [name for name, key in (("palm", "F_palm"), ("proximal", "F_prox"), ("distal", "F_dist"))
              if h[key][i] > 1e-4]
        q = h["p2"][i] / g.L2
        title.set_text(f"t = {h['t'][i]:5.2f} s, theta2 = {math.degrees(h['theta2'][i]):5.1f} deg, "
                       f"p2/L2 = {'  -  ' if not np.isfinite(q) else f'{q:.2f}'}\ncontacts: {', '.join(on) or 'none'}")
        return gripper.artists + [title]

    anim = FuncAnimation(fig, frame, frames=len(idx), interval=120, blit=False)
    html = anim.to_jshtml(default_mode="once")
    plt.close(fig)
    title = example.get("title", "")
    return offline_jshtml(f"<p style='font-size:90%'>{title}</p>" + html if title else html)

"""Figures of the statics and the K ranges: the finger and its contact forces
(Figs. 1-5), the R bounds against the object size (Fig. 7), K against r_obj and
mu (Fig. 8) and the K ranges of the numerical example (Figs. 17, 20, 22).

Every function takes an optional ``ax`` (or ``fig``); the drawings of the
gripper return their artists (:mod:`springgrasp.plotting.artists`), the plots what they
drew on, so that the book only calls library code.

Units: lengths on the axes in the unit L of the geometry; angles in degrees on the axes, [rad] as
arguments; ``K`` [N m/rad], ``Ta`` [N m], contact forces [N m / L].
"""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .._validation import choice_arg, real_array, real_scalar
from ..geometry import Finger, FingerGeometry, load_geometry
from ..grasptypes import GRASP_TYPES
from ..kinematics import solve_linkage
from ..statics import finger_statics
from .artists import (GRASP_COLORS, GraspArtists, GripperArtists, draw_force_arrows, draw_gripper_artists,
                      finger_points)
from .artists import axes as _axes

__all__ = ["draw_finger", "draw_any_finger", "draw_grasp", "plot_mechanism", "plot_r_bounds", "plot_k_vs_r_obj", "plot_k_ranges"]

#: R above this is drawn as absent in Fig. 7 (an upper bound that is not active, or its pole).
R_CLIP = 3.0


def draw_finger(
    theta1: float,
    theta2: float,
    geometry: FingerGeometry | None = None,
    *,
    ax=None,
    mirror: bool = True,
    linkage: bool = True,
    color: str = "k",
) -> GripperArtists:
    """Draw the palm, both fingers of the symmetric gripper and their a-b-c
    linkage at the pose ``(theta1, theta2)`` [rad] (Figs. 1-2, 5).

    The palm runs from ``-L0`` to ``L0`` on the x axis; the right finger's
    proximal joint O1 is at ``(L0, 0)``; the left finger is the mirror image.
    Where the linkage cannot close at the pose, only the phalanges are drawn.

    Parameters
    ----------
    theta1, theta2 : float
        Proximal phalanx angle from the palm and distal joint angle [rad].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None.
    mirror : bool, default True
        Also draw the left finger, the mirror image about the symmetry line.
    linkage : bool, default True
        Draw the a-b-c actuation linkage (Fig. 1) where it closes.
    color : str, default "k"
        Matplotlib colour of the palm and the phalanges.

    Returns
    -------
    springgrasp.plotting.artists.GripperArtists
        The palm's and the fingers' lines (``lines[("phalanges", 1.0)]`` runs
        O1, O2, tip of the right finger), and ``ax``; move them with its
        ``update``.
    """
    return _gripper_figure("figure", theta1, theta2, load_geometry(geometry), ax, mirror, color, linkage=linkage)


def _gripper_figure(style: str, theta1: Any, theta2: Any, g, ax, mirror: bool, color: str,
                    **points: Any) -> GripperArtists:
    """The gripper alone at the pose ``(theta1, theta2)`` (validated here) in the look ``style``, on
    ``ax`` or a new figure: :func:`draw_finger` and
    :func:`springgrasp.plotting.draw_any_finger`; ``points``: options of :func:`finger_points`."""
    theta1 = real_scalar("theta1", theta1)
    theta2 = real_scalar("theta2", theta2)
    ax = _axes(ax, figsize=(5, 5))
    art = draw_gripper_artists(ax, style, g, finger_points(theta1, theta2, g, **points), mirror=mirror, color=color)
    _finger_axes(ax)
    return art


def draw_any_finger(
    theta1: float,
    theta2: float,
    geometry: Finger | None = None,
    *,
    ax=None,
    mirror: bool = True,
    color: str = "k",
) -> GripperArtists:
    """Draw the palm and both fingers of the symmetric gripper at the pose ``(theta1, theta2)``,
    with the finger's transmission and spring.

    Parameters
    ----------
    theta1, theta2 : float
        Proximal phalanx angle from the palm and distal joint angle [rad].
    geometry : Finger, optional
        Any finger (the paper's, :class:`~springgrasp.fingers.FourBarFinger`,
        :class:`~springgrasp.fingers.TendonFinger`); default :data:`springgrasp.TABLE1`.
        A :class:`~springgrasp.fingers.NumericFinger` is drawn as its phalanges and a distal spring.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None.
    mirror : bool, default True
        Also draw the left finger, the mirror image about the symmetry line.
    color : str, default "k"
        Matplotlib colour of the palm and the phalanges.

    Returns
    -------
    springgrasp.plotting.artists.GripperArtists
        ``ax`` and the artists: the palm, and per drawn finger (``side`` +1
        right, -1 left) ``lines[("phalanges", side)]`` (O1, O2, tip), the
        transmission (``"linkage"``; a tendon finger's ``"tendon"``, ``"wrap"``,
        ``"pulley 1"``, ``"pulley 2"``) and ``lines[("spring", side)]``; move
        them with its ``update`` and ``finger_points(..., transmission=True)``
        (:func:`springgrasp.plotting.artists.finger_points`).
    """
    return _gripper_figure("mechanism", theta1, theta2, load_geometry(geometry), ax, mirror, color, transmission=True)


def _finger_axes(ax) -> None:
    ax.set_aspect("equal")
    ax.set_xlabel("x [L]")
    ax.set_ylabel("y [L]")


def _bound_state(g: FingerGeometry, grasp_type: str, bound: str, K: float | None, Ta: float, mu: float,
                 r_obj: float) -> tuple[dict[str, Any] | None, str | None]:
    """The pose of one R bound, its K (given, else Eq. 11 at the bound) and the
    contact forces of Eq. (5) there (trusted input); or None and the reason the
    grasp type cannot occur."""
    from ..rbounds import _r_bounds
    from ..stiffness import _k_ranges

    b = _r_bounds(g, np.asarray(mu), np.asarray(r_obj), "derived")[grasp_type][bound]
    if not bool(b.feasible):
        return None, str(b.reason)
    th1, th2 = float(b.theta1), float(b.theta2)
    reason = None
    if K is None:
        kr = _k_ranges(g, np.asarray(Ta), np.asarray(mu), np.asarray(r_obj), "derived")[grasp_type]
        K, reason = float(kr.K_at_R_max if bound == "max" else kr.K_at_R_min), str(kr.reason)
    has_p1 = bool(np.isfinite(b.p1))
    p1 = float(b.p1) if has_p1 else 0.0
    p2 = float(b.p2)
    s = finger_statics(th1, th2, max(p1, 1e-9), p2, g, K=K, Ta=Ta, mu=mu)
    F1 = float(s["F1"]) if has_p1 else 0.0
    F2 = float(s["F2"])
    u1 = np.array([np.cos(th1), np.sin(th1)])
    u2 = np.array([np.cos(th1 + th2), np.sin(th1 + th2)])
    rot = np.array([[0.0, -1.0], [1.0, 0.0]])
    o1 = np.array([g.L0, 0.0])
    o2 = o1 + g.L1 * u1
    forces = [(o1 + p1 * u1, F1 * (rot @ u1))] if has_p1 else []
    forces.append((o2 + p2 * u2, F2 * (rot @ u2 + mu * u2)))
    return dict(theta1=th1, theta2=th2, y_obj=float(b.y_obj), K=K, K_reason=reason, F1=F1, F2=F2,
                forces=forces), None


def draw_grasp(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "5-point",
    *,
    K: float | None = None,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    bound: str = "max",
    ax=None,
    force_scale: float = 0.5,
) -> GraspArtists:
    """Draw the gripper holding the object at the pose of one R bound of a grasp
    type, with the contact forces of Eq. (5) as arrows (Figs. 3-5).

    Parameters
    ----------
    grasp_type : {"5-point", "4-point", "3-point", "2-point"}
        Grasp type whose R bound pose is drawn.
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    mu, r_obj, Ta : float
        Friction coefficient [dimensionless], object radius [L], motor torque [N m].
    K : float, optional
        Spring stiffness [N m / rad]; default: the K of Eq. (11) at that bound.
    bound : {"max", "min"}
        Which R bound's pose to draw.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None.
    force_scale : float
        Arrow length per unit contact force [L / (N m / L)].

    Returns
    -------
    springgrasp.plotting.artists.GraspArtists
        The gripper's artists (the object's circle ``gripper.obj``), the force
        arrows and ``ax``, whose title states the grasp type, the pose and the
        forces; where the grasp type cannot occur, only ``message``, the
        reason shown on the axes instead.
    """
    g = load_geometry(geometry)
    grasp_type = choice_arg("grasp_type", grasp_type, GRASP_TYPES)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    K = None if K is None else real_scalar("K", K)
    force_scale = real_scalar("force_scale", force_scale, positive=True)
    bound = choice_arg("bound", bound, ("max", "min"))
    ax = _axes(ax, figsize=(5, 5))
    st, reason = _bound_state(g, grasp_type, bound, K, Ta, mu, r_obj)
    if st is None:
        text = ax.text(0.5, 0.5, f"{grasp_type}: {reason}", ha="center", va="center", wrap=True,
                       transform=ax.transAxes)
        ax.set_axis_off()
        return GraspArtists(ax, None, None, text)
    gripper = draw_gripper_artists(ax, "figure", g, finger_points(st["theta1"], st["theta2"], g),
                                   obj=(st["y_obj"], r_obj))
    _finger_axes(ax)
    forces = draw_force_arrows(ax, 2 * len(st["forces"]))
    forces.update(st["forces"], force_scale)
    ax.set_title(f"{grasp_type} at R_{bound}: theta1 = {np.degrees(st['theta1']):.1f} deg, "
                 f"theta2 = {np.degrees(st['theta2']):.1f} deg\n"
                 f"K = {st['K']:.3g} N m/rad, F1 = {st['F1']:.3g} N, F2 = {st['F2']:.3g} N", fontsize=9)
    return GraspArtists(ax, gripper, forces)


def plot_r_bounds(
    geometry: FingerGeometry | None = None,
    *,
    mu: float = 0.5,
    r_obj: ArrayLike | None = None,
    ax=None,
    variant: str = "derived",
):
    """R bounds of every grasp type against the object radius (Fig. 7).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    mu : float, default 0.5
        Static friction coefficient [dimensionless], >= 0.
    r_obj : array_like, optional
        Object radii [L], > 0; default 400 points in [0.05, 3.5].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None.
    variant : {"derived", "printed"}, default "derived"
        R bounds re-derived (default) or as printed in the paper.

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..rbounds import _r_bounds, _variant

    g = load_geometry(geometry)
    mu = real_scalar("mu", mu, nonnegative=True)
    r = np.linspace(0.05, 3.5, 400) if r_obj is None else real_array("r_obj", r_obj, positive=True)
    variant = _variant(variant)
    ax = _axes(ax, figsize=(6, 4))
    bounds = _r_bounds(g, np.asarray(mu), r, variant)
    for gt, pair in bounds.items():
        ok = pair["min"].feasible & pair["max"].feasible
        # an inactive bound is R = 0 (lower) or inf (upper); drawn only where both are finite
        ok = ok & np.isfinite(pair["min"].R) & np.isfinite(pair["max"].R) & (pair["max"].R < R_CLIP) & (pair["min"].R < R_CLIP)
        lo = np.where(ok, pair["min"].R, np.nan)
        hi = np.where(ok, pair["max"].R, np.nan)
        ax.fill_between(r, lo, hi, color=GRASP_COLORS[gt], alpha=0.25, label=gt)
        ax.plot(r, lo, color=GRASP_COLORS[gt], lw=1)
        ax.plot(r, hi, color=GRASP_COLORS[gt], lw=1, ls="--")
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("object radius r_obj [L]")
    ax.set_ylabel("torque ratio R = T2/T1")
    ax.set_title(f"R bounds per grasp type (mu = {mu:g}); solid: R_min, dashed: R_max", fontsize=9)
    ax.legend(fontsize=8)
    return ax


def plot_k_vs_r_obj(
    geometry: FingerGeometry | None = None,
    *,
    mu_values: Sequence[float] = (0.2, 0.5, 0.8),
    r_obj: ArrayLike | None = None,
    Ta: float = 1.0,
    grasp_types: Sequence[str] = GRASP_TYPES[:3],
    fig=None,
):
    """K at the upper R bound (left column) and at the lower R bound (right
    column) against r_obj for several mu, one row per grasp type (Fig. 8).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    mu_values : sequence of float, default (0.2, 0.5, 0.8)
        Static friction coefficients [dimensionless], >= 0; one curve each.
    r_obj : array_like, optional
        Object radii [L], > 0; default 300 points in [0.3, 3].
    Ta : float, default 1.0
        Motor torque [N m], > 0; K (Eq. 11) is proportional to it.
    grasp_types : sequence of str, default ("5-point", "4-point", "3-point")
        Grasp types to plot, one row each.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on; a new figure if None.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from ..stiffness import _k_ranges

    g = load_geometry(geometry)
    mu_values = real_array("mu_values", mu_values, nonnegative=True)
    r = np.linspace(0.3, 3.0, 300) if r_obj is None else real_array("r_obj", r_obj, positive=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    if fig is None:
        fig = plt.figure(figsize=(9, 2.6 * len(grasp_types)))
    axes = fig.subplots(len(grasp_types), 2, squeeze=False, sharex=True)
    for mu in mu_values:
        res = _k_ranges(g, np.asarray(Ta), np.asarray(mu), r, "derived")
        for i, gt in enumerate(grasp_types):
            kr = res[gt]
            axes[i, 0].plot(r, np.where(kr.feasible, kr.K_at_R_max, np.nan), label=f"mu = {mu:g}")
            axes[i, 1].plot(r, np.where(kr.feasible, kr.K_at_R_min, np.nan), label=f"mu = {mu:g}")
    for i, gt in enumerate(grasp_types):
        axes[i, 0].set_ylabel(f"{gt}\nK [N m/rad]")
        for j in (0, 1):
            axes[i, j].axhline(0, color="k", lw=0.5)
            _clip_poles(axes[i, j])
    axes[0, 0].set_title("K at R_max", fontsize=9)
    axes[0, 1].set_title("K at R_min", fontsize=9)
    axes[-1, 0].set_xlabel("r_obj [L]")
    axes[-1, 1].set_xlabel("r_obj [L]")
    axes[0, 1].legend(fontsize=8)
    fig.tight_layout()
    return fig


def _clip_poles(ax, q: float = 0.1, pad: float = 0.5) -> None:
    """Limit the y range to the central part of the plotted values so that a
    pole of Eq. (11) (where gamma = gamma0) does not flatten every curve."""
    ys = [np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()]
    ys = np.concatenate([y[np.isfinite(y)] for y in ys if y.size]) if ys else np.array([])
    if ys.size < 2:
        return
    lo, hi = np.quantile(ys, [q, 1 - q])
    span = max(hi - lo, 1e-9)
    ax.set_ylim(min(lo - pad * span, 0.0 if lo > 0 else lo - pad * span), hi + pad * span)


def plot_k_ranges(
    geometry: FingerGeometry | None = None,
    *,
    mu: float = 0.5,
    r_obj: float = 1.5,
    Ta: float = 1.0,
    ax=None,
    paper: dict[str, tuple[float, float]] | None = None,
):
    """The K range of each grasp type as a bar (Figs. 17, 20, 22), optionally
    beside the paper's ranges (``paper = {"5-point": (lo, hi), ...}``, drawn
    hatched, labelled as the paper's).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    mu : float, default 0.5
        Static friction coefficient [dimensionless], >= 0.
    r_obj : float, default 1.5
        Object radius [L], > 0.
    Ta : float, default 1.0
        Motor torque [N m], > 0.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None.
    paper : dict of str to (float, float), optional
        K ranges printed in the paper [N m / rad], keyed by grasp type; drawn hatched beside the model's.

    Returns
    -------
    matplotlib.axes.Axes
    """
    from ..stiffness import _k_ranges

    g = load_geometry(geometry)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    ax = _axes(ax, figsize=(6, 3))
    res = _k_ranges(g, np.asarray(Ta), np.asarray(mu), np.asarray(r_obj), "derived")
    labels = []
    for i, gt in enumerate(GRASP_TYPES[:3]):
        kr = res[gt]
        y = i
        if kr.feasible:
            ax.barh(y + 0.18, float(kr.K_max - kr.K_min), left=float(kr.K_min), height=0.34,
                    color=GRASP_COLORS[gt], label="this model" if i == 0 else None)
            ax.text(float(kr.K_max), y + 0.18, f" [{float(kr.K_min):.4g}, {float(kr.K_max):.4g}]", va="center", fontsize=8)
        else:
            ax.text(0, y + 0.18, f" cannot occur: {kr.reason}", va="center", fontsize=8)
        if paper and gt in paper:
            lo, hi = paper[gt]
            ax.barh(y - 0.18, hi - lo, left=lo, height=0.34, color="none", edgecolor=GRASP_COLORS[gt], hatch="//",
                    label="paper (as printed)" if i == 0 else None)
        labels.append(gt)
    ax.set_yticks(range(len(labels)), labels)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("spring stiffness K [N m/rad]")
    ax.set_title(f"K ranges: Ta = {Ta:g} N m, mu = {mu:g}, r_obj = {r_obj:g}", fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="lower right")
    return ax


def plot_mechanism(
    geometry: FingerGeometry | None = None,
    theta1: float | None = None,
    theta2: float | None = None,
    r_obj: float = 1.5,
    *,
    ax=None,
):
    """The mechanism of Fig. 1, drawn from the library's kinematics: palm,
    phalanges ``L1``, ``L2``, links ``a``, ``b``, ``c``, ``d`` with their joints,
    the angles ``theta1``, ``theta2``, ``psi``, ``gamma`` and the torques ``Ta``
    (motor, on link a) and ``Tk = K (gamma - gamma0)`` (spring, between a and b;
    Eq. 6).

    Only the right finger is drawn in full; the left one is its mirror image
    (drawn faintly).  Every label is placed at the point it names, computed by
    :func:`springgrasp.kinematics.solve_linkage`: the drawn ``psi`` and ``gamma``
    arcs are measured from the drawn links, not typed in.

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    theta1, theta2 : float, optional
        Pose [rad]; default the 5-point pose for ``r_obj`` (Eqs. 22-23).
    r_obj : float, default 1.5
        Radius of the object drawn on the symmetry line [L], > 0.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure if None.

    Returns
    -------
    matplotlib.axes.Axes
        Lines carry the labels ``"palm"``, ``"L1"``, ``"L2"``, ``"link a"``,
        ``"link b"``, ``"link c"``, ``"link d"``; angle arcs the gids ``"theta1"``,
        ``"theta2"``, ``"psi"``, ``"gamma"``.  Where the linkage cannot close at
        the pose, only the phalanges are drawn and the title says so.
    """
    import math

    from matplotlib.patches import Arc, Circle, FancyArrowPatch

    from .._validation import real_scalar

    g = load_geometry(geometry)
    r = real_scalar("r_obj", r_obj, positive=True)
    if theta1 is None:
        theta1 = math.acos((r * r - g.L0**2) / (r * r + g.L0**2))  # Eq. 22
    if theta2 is None:
        q = (g.L1 - g.L0) ** 2
        theta2 = math.acos((r * r - q) / (q + r * r))  # Eq. 23
    t1 = real_scalar("theta1", theta1)
    t2 = real_scalar("theta2", theta2)
    ax = _axes(ax, figsize=(7, 6.5))

    def ang(v):
        return math.degrees(math.atan2(v[1], v[0]))

    def unit(deg):
        return np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])

    o1 = np.array([g.L0, 0.0])
    o2 = o1 + g.L1 * unit(math.degrees(t1))
    tip = o2 + g.L2 * unit(math.degrees(t1 + t2))
    pose = solve_linkage(t1, t2, g, strict=False)
    closes = bool(pose.closes)
    scale = g.L1 + g.L2
    fs = 11

    # object, palm, symmetry line, faint left finger
    ax.add_patch(Circle((0.0, r), r, facecolor="0.92", edgecolor="0.6", lw=1, zorder=0))
    ax.text(0.0, r, "object\n$r_{obj}$", ha="center", va="center", fontsize=fs - 1, color="0.4")
    ax.plot([-g.L0, g.L0], [0, 0], color="k", lw=5, solid_capstyle="butt", label="palm")
    ax.axvline(0.0, color="0.6", lw=0.8, ls="--", zorder=0)
    ax.plot(*np.array([o1, o2, tip]).T * np.array([[-1.0], [1.0]]), color="0.75", lw=2.5)
    ax.annotate("", xy=(g.L0, -0.2 * scale), xytext=(0, -0.2 * scale),
                arrowprops=dict(arrowstyle="<->", color="k", lw=0.8))
    ax.text(g.L0 / 2, -0.22 * scale, "$L_0$", ha="center", va="top", fontsize=fs)

    # phalanges
    ax.plot(*np.array([o1, o2]).T, color="k", lw=3.5, label="L1")
    ax.plot(*np.array([o2, tip]).T, color="k", lw=3.5, label="L2")
    n1 = unit(math.degrees(t1) - 90.0)
    n2 = unit(math.degrees(t1 + t2) - 90.0)
    ax.text(*((o1 + o2) / 2 - 0.05 * scale * n1), "$L_1$", fontsize=fs + 1, ha="center", va="center")
    ax.text(*((o2 + tip) / 2 + 0.06 * scale * n2), "$L_2$", fontsize=fs + 1, ha="center", va="center")

    def arc(center, start, stop, radius, gid, label, color="tab:blue"):
        lo, hi = (start, stop) if stop >= start else (stop, start)
        patch = Arc(center, 2 * radius, 2 * radius, theta1=lo, theta2=hi, color=color, lw=1.2, gid=gid)
        ax.add_patch(patch)
        mid = 0.5 * (lo + hi)
        ax.text(*(np.asarray(center) + 1.45 * radius * unit(mid)), label, color=color, fontsize=fs,
                ha="center", va="center")
        return patch

    rad = 0.09 * scale
    ax.plot(*np.array([o1, o1 + 1.6 * rad * unit(0.0)]).T, color="tab:blue", lw=0.8, ls=":")
    arc(o1, 0.0, math.degrees(t1), rad, "theta1", r"$\theta_1$")
    ax.plot(*np.array([o2, o2 + 1.6 * rad * unit(math.degrees(t1))]).T, color="tab:blue", lw=0.8, ls=":")
    arc(o2, math.degrees(t1), math.degrees(t1 + t2), rad, "theta2", r"$\theta_2$")

    if closes:
        m = o1 + g.d * unit(math.degrees(g.alpha))
        a_pt = m + g.a * unit(math.degrees(float(pose.phi1)))
        b_pt = a_pt + g.b * unit(math.degrees(float(pose.phi2)))
        lk = dict(color="tab:gray", lw=2.2)
        ax.plot(*np.array([o1, m]).T, **lk, ls="--", label="link d")
        ax.plot(*np.array([m, a_pt]).T, **lk, label="link a")
        ax.plot(*np.array([a_pt, b_pt]).T, **lk, label="link b")
        ax.plot(*np.array([b_pt, o2]).T, **lk, label="link c")
        for name, p, v in (("a", (m + a_pt) / 2, a_pt - m), ("b", (a_pt + b_pt) / 2, b_pt - a_pt),
                           ("c", (b_pt + o2) / 2, o2 - b_pt)):
            nrm = unit(ang(v) + (-90.0 if name == "b" else 90.0))
            ax.text(*(p + 0.05 * scale * nrm), f"${name}$", color="tab:gray", fontsize=fs + 1, ha="center", va="center")
        if g.d > 0:
            ax.text(*((o1 + m) / 2 + np.array([0.0, -0.05]) * scale), "$d$", color="tab:gray", fontsize=fs + 1)
        else:
            ax.text(0.02, 0.02, "$d = 0$: link $a$ pivots at $O_1$", transform=ax.transAxes, color="tab:gray",
                    fontsize=fs - 1, ha="left", va="bottom")
        ax.plot(*np.array([a_pt, b_pt]).T, "o", color="tab:gray", ms=6, mfc="w")
        ax.text(*(a_pt + np.array([-0.07, -0.06]) * scale), "$A$", fontsize=fs)
        ax.text(*(b_pt + np.array([0.03, -0.05]) * scale), "$B$", fontsize=fs)
        # psi: from the distal phalanx to link c (O2 -> B), both measured at O2
        dir_l2 = math.degrees(t1 + t2)
        dir_c = ang(b_pt - o2)
        psi_span = (dir_c - dir_l2 + 180.0) % 360.0 - 180.0
        arc(o2, dir_l2, dir_l2 + psi_span, 0.6 * rad, "psi", r"$\psi$", color="tab:green")
        # gamma: from link a (its direction M -> A, extended) to link b, at A
        dir_a = float(np.degrees(pose.phi1))
        gam_span = (float(np.degrees(pose.phi2)) - dir_a + 180.0) % 360.0 - 180.0
        ax.plot(*np.array([a_pt, a_pt + 1.6 * rad * unit(dir_a)]).T, color="tab:red", lw=0.8, ls=":")
        arc(a_pt, dir_a, dir_a + gam_span, 0.8 * rad, "gamma", r"$\gamma$", color="tab:red")
        # torques: Ta on link a at its pivot M, Tk of the spring at A
        for centre, label, color, rr, (u0, u1) in ((m, "$T_a$", "tab:purple", 0.8 * rad, (190.0, 290.0)),
                                                   (a_pt, "$T_k$", "tab:red", 0.5 * rad, (110.0, 220.0))):
            p0 = centre + rr * unit(u0)
            p1 = centre + rr * unit(u1)
            ax.add_patch(FancyArrowPatch(p0, p1, connectionstyle="arc3,rad=0.5", arrowstyle="-|>",
                                         mutation_scale=12, color=color, lw=1.3))
            ax.text(*(centre + 2.2 * rr * unit(0.5 * (u0 + u1))), label, color=color, fontsize=fs + 1,
                    ha="center", va="center")
        title = "Fig. 1 re-derived: the finger and its linkage"
    else:
        title = "Fig. 1 re-derived: the linkage cannot close at this pose (phalanges only)"

    ax.plot(*np.array([o1, o2]).T, "o", color="k", ms=7, mfc="w", zorder=5)
    ax.text(*(o1 + np.array([-0.02, 0.04]) * scale), "$O_1$", fontsize=fs, ha="right")
    ax.text(*(o2 + np.array([0.05, -0.03]) * scale), "$O_2$", fontsize=fs)
    ax.set_aspect("equal")
    ax.set_xlim(-g.L0 - 0.35 * scale, max(tip[0], o2[0], g.L0) + 0.35 * scale)
    ax.set_xlabel("x [L]")
    ax.set_ylabel("y [L]")
    ax.set_title(title, fontsize=10)
    return ax

"""Figures of the ability to hold and to grasp: the pull-out curve (:mod:`springgrasp.hold`) and the
map of the objects grasped (:mod:`springgrasp.grasp_map`)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .artists import GRASP_COLORS, axes as _axes

__all__ = ["PullOutArtists", "plot_pull_out", "MAP_COLORS", "grasp_map_image", "plot_grasp_map", "plot_pull_comparison",
           "plot_hold_area"]


@dataclass
class PullOutArtists:
    """The artists of a pull-out curve (:func:`plot_pull_out`); :meth:`update` moves them to
    another curve without drawing anew.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
    lines : dict of str to matplotlib.lines.Line2D
        One line per grasp type (empty where the curve has none of it).
    hold : matplotlib.lines.Line2D
        The marker of the hold force.
    message : matplotlib.text.Text
        Why there is no curve (empty text where there is one).
    """

    ax: Any
    lines: dict
    hold: Any
    message: Any

    @property
    def artists(self) -> list:
        """Every artist, in the order drawn."""
        return [*self.lines.values(), self.hold, self.message]

    def update(self, curve, *, rescale: bool = True) -> None:
        """Show ``curve`` (a :class:`springgrasp.hold.PullOutCurve`).

        Parameters
        ----------
        curve : PullOutCurve
        rescale : bool
            Fit the axes to the new curve.
        """
        d = curve.displacement
        grasp = np.array(curve.grasp, dtype=object)
        for name, line in self.lines.items():
            # the segments of this grasp type, joined to the next point so the curve has no gaps
            on = grasp == name
            keep = on | np.concatenate([[False], on[:-1]])
            x = np.where(keep, d, np.nan)
            y = np.where(keep, curve.force, np.nan)
            line.set_data(x, y)
        hf = curve.hold_force
        if curve.feasible and math.isfinite(hf):
            i = int(np.argmax(curve.force))
            self.hold.set_data([d[i]], [hf])
            self.hold.set_label(f"hold force {hf:.3f} N m / L")
        else:
            self.hold.set_data([], [])
            self.hold.set_label("_hold")
        self.message.set_text("" if curve.feasible else curve.reason)
        if rescale:
            self.ax.relim()
            self.ax.autoscale_view()


def plot_pull_out(curve, ax=None, *, legend: bool = True) -> PullOutArtists:
    """The pull-out curve: the pull force against the displacement of the object, coloured by
    the grasp type, with the hold force marked.

    Parameters
    ----------
    curve : springgrasp.hold.PullOutCurve
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure.
    legend : bool
        Draw the legend.

    Returns
    -------
    PullOutArtists
    """
    ax = _axes(ax, figsize=(6, 3.6))
    lines = {name: ax.plot([], [], color=color, lw=2, label=name)[0] for name, color in GRASP_COLORS.items()}
    hold = ax.plot([], [], "k*", ms=11, zorder=5)[0]
    message = ax.text(0.5, 0.5, "", transform=ax.transAxes, ha="center", va="center", wrap=True, fontsize=9)
    ax.axhline(0.0, color="0.6", lw=0.8)
    direction = "away from" if curve.direction == "away" else "towards"
    ax.set_xlabel(f"displacement of the object {direction} the palm [L]")
    ax.set_ylabel("pull force [N m / L]")
    art = PullOutArtists(ax, lines, hold, message)
    art.update(curve)
    if legend:
        ax.legend(handles=[ln for ln in lines.values() if np.isfinite(ln.get_ydata()).any()] + [hold], fontsize=8,
                  loc="best")
    return art


#: Colour of each outcome of the grasp map (the grasps in their grasp-type colours, the losses grey).
MAP_COLORS = {"3-point": GRASP_COLORS["3-point"], "pinch": GRASP_COLORS["2-point"], "tip": "0.55",
              "ejected": "0.7", "released": "0.82", "other": "0.9"}


def grasp_map_image(gmap, n_y: int = 40):
    """The grid of the grasp-map figure: per radius (row) and bin of the starting height of the
    object (column) the outcome that most of its starts end in (ties: the first in
    :data:`springgrasp.grasp_map.MAP_OUTCOMES`), -1 where there is no start.

    Parameters
    ----------
    gmap : springgrasp.grasp_map.GraspMap
    n_y : int
        Bins of the starting height.

    Returns
    -------
    image : ndarray of int (n_r, n_y)
        Index into ``MAP_OUTCOMES``, or -1.
    edges : ndarray (n_y + 1,)
        Bin edges of the starting height [L].
    """
    from ..grasp_map import MAP_OUTCOMES

    ys = [y for y in gmap.y_start if y.size]
    lo = min((float(y.min()) for y in ys), default=0.0)
    hi = max((float(y.max()) for y in ys), default=1.0)
    edges = np.linspace(lo, hi + 1e-9, n_y + 1)
    img = np.full((gmap.radii.size, n_y), -1, dtype=int)
    for i, (y, out) in enumerate(zip(gmap.y_start, gmap.outcome)):
        if not y.size:
            continue
        b = np.clip(np.searchsorted(edges, y, side="right") - 1, 0, n_y - 1)
        counts = np.zeros((n_y, len(MAP_OUTCOMES)), dtype=int)
        for k, name in enumerate(MAP_OUTCOMES):
            np.add.at(counts[:, k], b[out == name], 1)
        has = counts.sum(axis=1) > 0
        img[i, has] = np.argmax(counts[has], axis=1)
    return img, edges


def plot_grasp_map(gmap, ax=None, *, n_y: int = 40):
    """The ability to grasp: object radius against the starting height of the object, coloured by
    the grasp most of the starts there end in (:func:`grasp_map_image`).

    Parameters
    ----------
    gmap : springgrasp.grasp_map.GraspMap
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure.
    n_y : int
        Bins of the starting height.

    Returns
    -------
    matplotlib.image.AxesImage
        The image (its axes is ``.axes``).
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from ..grasp_map import MAP_OUTCOMES

    ax = _axes(ax, figsize=(6, 3.8))
    img, edges = grasp_map_image(gmap, n_y)
    cmap = ListedColormap(["white"] + [MAP_COLORS[o] for o in MAP_OUTCOMES])
    r = gmap.radii
    dr = (r[1] - r[0]) if r.size > 1 else 0.1
    im = ax.imshow(img + 1, origin="lower", aspect="auto", cmap=cmap, vmin=0, vmax=len(MAP_OUTCOMES),
                   interpolation="nearest", extent=(edges[0], edges[-1], r[0] - dr / 2, r[-1] + dr / 2))
    ax.set_xlabel("starting height of the object's centre above the palm [L]")
    ax.set_ylabel("object radius r_obj [L]")
    present = set(img.ravel().tolist())
    ax.legend(handles=[Patch(color=MAP_COLORS[o], label=o) for k, o in enumerate(MAP_OUTCOMES) if k in present],
              fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return im


def plot_pull_comparison(doc, cases, axes=None):
    """Stored pull-outs: the analytic curve against the simulated one (MuJoCo), one panel per case.

    Parameters
    ----------
    doc : dict
        The document of :func:`springgrasp.sim.pull.default_pull_path` (``scripts/sim_pull.py``).
    cases : sequence of (str, str, float)
        ``(finger, grasp_type, K)`` of the panels.
    axes : sequence of matplotlib.axes.Axes, optional
        One per case; default a new figure with the panels in a row.

    Returns
    -------
    list of matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 3.4), squeeze=False)
        axes = list(axes[0])
    by = {(r["finger"], r["grasp_type"], r["K"]): r for r in doc["cases"]}
    for ax, key in zip(axes, cases):
        r = by[tuple(key)]
        a, s = r["curves"]["analytic"], r["curves"]["sim"]
        ax.plot(a["displacement"], a["force"], color="k", lw=2, label="analytic (springgrasp.hold)")
        ax.plot(s["displacement"], s["force"], color="tab:orange", lw=1.2, label="MuJoCo")
        ax.axhline(0.0, color="0.6", lw=0.8)
        c = r["comparison"]
        ax.set_title(f"{r['finger']}, {r['grasp_type']}, K = {r['K']:g}\nhold {c['hold_analytic']:.3f} vs "
                     f"{c['hold_sim']:.3f} ({100 * c['hold_rel_diff']:+.1f} %)", fontsize=9)
        ax.set_xlabel("displacement [L]")
    axes[0].set_ylabel("pull force [N m / L]")
    axes[0].legend(fontsize=8)
    return list(axes)


def plot_hold_area(areas, ax=None):
    """``S_hold(K)`` beside the palm-aware area ``S(K)`` and the pinch area, for one or more fingers.

    Parameters
    ----------
    areas : dict of str to springgrasp.grasp_map.HoldArea
        Label -> the areas of a finger.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    (matplotlib.axes.Axes, matplotlib.axes.Axes)
        The axes of the areas [rad] and its twin of ``S_hold`` [rad N m / L].
    """
    ax = _axes(ax, figsize=(7, 3.8))
    bx = ax.twinx()
    for i, (label, h) in enumerate(areas.items()):
        color = f"C{i}"
        ax.plot(h.K, h.S, color=color, lw=1.5, ls="--", label=f"{label}: S (3-point on the palm)")
        ax.plot(h.K, h.S_pinch, color=color, lw=1.0, ls=":", label=f"{label}: pinch area")
        bx.plot(h.K, h.S_hold, color=color, lw=2.2, label=f"{label}: S_hold")
    ax.set_xlabel("K [N m/rad]")
    ax.set_ylabel("area [rad]")
    bx.set_ylabel("S_hold [rad N m / L]")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = bx.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left", bbox_to_anchor=(1.12, 1.0))
    return ax, bx

"""Figures of the ability to hold: the pull-out curve (:mod:`springgrasp.hold`)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .artists import GRASP_COLORS, axes as _axes

__all__ = ["PullOutArtists", "plot_pull_out"]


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

"""The explorer of the ability to hold (:mod:`springgrasp.hold`): the pull-out curve of a grasp and
its hold force against the finger, the grasp type, ``K``, ``mu`` and ``r_obj``."""
from __future__ import annotations

import math

import numpy as np

from ..geometry import Finger, load_geometry
from ..hold import pull_out_curve
from .framework import _Explorer, _nice_limits, _slider, _sliders, _toggle

__all__ = ["hold_explorer"]

#: Steps of the explorer's pull per object radius (the library's default is 400).
_STEPS = 100


def _fingers() -> dict[str, Finger]:
    import springgrasp as sg

    return {"paper": sg.TABLE1, "four-bar": sg.FourBarFinger(), "tendon": sg.TendonFinger(r1=0.3, r2=0.15)}


class _HoldExplorer(_Explorer):
    figsize = (8.0, 4.0)
    ncols = 1

    def __init__(self, geometry: Finger | None):
        self.own = geometry is not None
        super().__init__(geometry)

    def _controls(self, w) -> dict:
        c = {}
        if not self.own:
            c["finger"] = _toggle(w, ("paper", "four-bar", "tendon"), "four-bar", "finger")
        c["grasp_type"] = _toggle(w, ("3-point", "4-point", "2-point"), "3-point", "grasp")
        c["K"] = _slider(w, 0.8, 0.0, 10.0, 0.02, "K [N m/rad]")
        c.update(_sliders(w, ("mu", "r_obj")))
        return c

    def _build(self) -> None:
        from ..plotting.artists import GRASP_COLORS
        from ..plotting.hold import PullOutArtists

        ax = self.axes[0]
        lines = {name: ax.plot([], [], color=color, lw=2, label=name)[0] for name, color in GRASP_COLORS.items()}
        hold = ax.plot([], [], "k*", ms=11, zorder=5)[0]
        message = ax.text(0.5, 0.5, "", transform=ax.transAxes, ha="center", va="center", fontsize=9)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel("displacement of the object away from the palm [L]")
        ax.set_ylabel("pull force [N m / L]")
        ax.legend(handles=list(lines.values()), fontsize="small", loc="upper right")
        ax.set_xlim(0.0, 3.5)
        ax.set_ylim(-0.2, 1.0)
        self.art = PullOutArtists(ax, lines, hold, message)
        self.note = ax.text(0.02, 0.96, "", transform=ax.transAxes, va="top", fontsize="medium")
        self.dynamic = [*lines.values(), hold, self.note]

    def _update(self, changed, **values) -> str | None:
        g = self.base if self.own else _fingers()[values["finger"]]
        gt, K, mu, r = values["grasp_type"], values["K"], values["mu"], values["r_obj"]
        key = (values.get("finger"), gt, K, mu, r)
        c = self.cache("curve").get(key, lambda: pull_out_curve(g, gt, K, 1.0, mu, r, step=r / _STEPS))
        if not c.feasible:
            return f"No {gt} grasp to pull at K = {K:.2f}: {c.reason}"
        self.art.update(c, rescale=False)
        ax = self.axes[0]
        d = c.displacement
        # the limits only grow (a redraw of the axes costs more than the curve): the whole pull of
        # the finger along x, the forces seen so far along y
        x0, x1 = ax.get_xlim()
        y0, y1 = ax.get_ylim()
        span = g.L1 + g.L2
        xl = (0.0, max(span, x1 if x0 == 0.0 else span, float(d.max())))
        lo_, hi_ = min(y0, float(np.min(c.force))), max(y1, float(np.max(c.force)))
        yl = (y0, y1) if (lo_ >= y0 and hi_ <= y1) else _nice_limits(min(lo_, -0.1), hi_ * 1.1)
        if (x0, x1) != xl or (y0, y1) != yl:
            ax.set_xlim(*xl)
            ax.set_ylim(*yl)
        hf = c.hold_force
        end = "lets go" if c.released else "ends"
        self.note.set_text(f"hold force {hf:.3f} N m / L; the grasp {end} at {d[-1]:.3f} L ({c.end})"
                           if math.isfinite(hf) else f"the curve ends: {c.reason}")
        return None


def hold_explorer(geometry: Finger | None = None):
    """An explorer of the ability to hold: the pull-out curve of a grasp (the object pulled away
    from the palm at constant ``Ta = 1``) and its hold force; move ``K``, ``mu`` and ``r_obj``,
    switch the grasp type (and, without a geometry, the finger: the paper's, the four-bar, the
    tendon finger).

    Parameters
    ----------
    geometry : Finger, optional
        One's own finger; None offers the three fingers of the book.

    Returns
    -------
    ipywidgets.VBox
        The controls, a message line and the figure (``.explorer`` holds the explorer).
    """
    e = _HoldExplorer(None if geometry is None else load_geometry(geometry))
    return e.widget(list(e.controls.values()))

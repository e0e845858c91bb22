"""The explorer of the palm window (:mod:`springgrasp.palm`): the friction the 3-point equilibrium
on the palm needs against the band it may use, and the window's measure against ``K``."""
from __future__ import annotations

import numpy as np

from ..geometry import Finger, load_geometry
from ..palm import palm_grasps, palm_window_measure
from .framework import _Explorer, _nice_limits, _slider, _sliders, _toggle

__all__ = ["palm_explorer"]

#: K of the measure curve per finger kind [N m/rad] (the fingers' windows lie well inside).
_K_SPAN = {"paper": 20.0, "four-bar": 3.0, "tendon": 3.0}
_N_CURVE = 721


def _fingers() -> dict[str, Finger]:
    import springgrasp as sg

    return {"paper": sg.TABLE1, "four-bar": sg.FourBarFinger(), "tendon": sg.TendonFinger(r1=0.3, r2=0.15)}


class _PalmExplorer(_Explorer):
    figsize = (11.0, 4.0)

    def __init__(self, geometry: Finger | None):
        self.own = geometry is not None
        super().__init__(geometry)

    def _controls(self, w) -> dict:
        c = {}
        if not self.own:
            c["finger"] = _toggle(w, ("paper", "four-bar", "tendon"), "paper", "finger")
        c["K"] = _slider(w, 4.0, 0.0, 20.0, 0.05, "K [N m/rad]")
        c.update(_sliders(w, ("mu", "r_obj")))
        return c

    def _build(self) -> None:
        ax, bx = self.axes
        (self.lam,) = ax.plot([], [], color="0.3", lw=1.2, label="friction needed, ft / fn")
        (self.ok,) = ax.plot([], [], color="tab:green", lw=4.0, solid_capstyle="butt", label="palm window")
        (self.hi,) = ax.plot([], [], color="tab:red", ls="--", lw=1.0, label="upper end: min(mu, -cot phi)")
        (self.lo,) = ax.plot([], [], color="tab:blue", ls="--", lw=1.0, label="lower end: -mu")
        ax.set_xlabel("theta2 on the palm curve [deg]")
        ax.set_ylabel("ft / fn [1]")
        ax.set_ylim(-1.5, 1.5)
        ax.legend(loc="lower left", fontsize="small")
        (self.curve,) = bx.plot([], [], color="k", lw=1.4)
        (self.mark,) = bx.plot([], [], "o", color="tab:green", ms=7)
        bx.set_xlabel("K [N m/rad]")
        bx.set_ylabel("palm window [rad]")
        self.note = ax.text(0.02, 0.96, "", transform=ax.transAxes, va="top", fontsize="medium")
        self.dynamic = [self.lam, self.ok, self.hi, self.lo, self.mark, self.note]

    def _finger(self, values) -> tuple[str, Finger]:
        if self.own:
            return "own", self.base
        name = values["finger"]
        return name, _fingers()[name]

    def _update(self, changed, **values) -> str | None:
        name, g = self._finger(values)
        K, mu, r = values["K"], values["mu"], values["r_obj"]
        w = palm_grasps(g, K=K, mu=mu, r_obj=r, n=_N_CURVE)
        on = np.isfinite(w.lam)
        if not on.any():
            return f"No palm curve for this object: {w.reason}"
        deg = np.degrees(w.theta2)
        self.lam.set_data(deg, np.clip(w.lam, -5, 5))
        self.ok.set_data(deg, np.where(w.ok, w.lam, np.nan))
        self.hi.set_data(deg, np.where(on, w.lam_max, np.nan))
        self.lo.set_data(deg, np.where(on, -mu, np.nan))
        ax, bx = self.axes
        xl = _nice_limits(float(deg[on].min()), float(deg[on].max()))
        if ax.get_xlim() != xl:
            ax.set_xlim(*xl)
        span = _K_SPAN.get(name, 20.0)
        key = (name, mu, r)
        Ks, meas = self.cache("measure").get(key, lambda: (np.linspace(0.0, span, 201),
                                                           palm_window_measure(g, np.linspace(0.0, span, 201), 1.0, mu, r)))
        if getattr(self, "_curve_key", None) != key:
            self.curve.set_data(Ks, meas)
            bx.set_xlim(0.0, span)
            bx.set_ylim(0.0, max(0.1, float(meas.max()) * 1.1))
            self._curve_key = key
            self.epoch += 1
        self.mark.set_data([min(K, span)], [w.measure])
        self.note.set_text(f"window {w.measure:.3f} rad at K = {K:.2f}" if w.measure > 0
                           else f"no 3-point grasp on the palm at K = {K:.2f}")
        return None


def palm_explorer(geometry: Finger | None = None):
    """An explorer of the palm window: move ``K``, ``mu`` and ``r_obj`` (and, without a geometry,
    switch between the paper's, the four-bar and the tendon finger).

    Left: along the palm curve, the friction ``ft / fn`` that the 3-point equilibrium on the palm
    needs (Eq. P2 of the book's palm chapter) between the ends of the band it may use (the friction
    cone and a palm that pushes, Eq. P3); the window where it lies inside.  Right: the window's
    measure against ``K`` with the current ``K`` marked.

    Parameters
    ----------
    geometry : Finger, optional
        One's own finger; None offers the three fingers of the book.

    Returns
    -------
    ipywidgets.VBox
        The controls, a message line and the figure (``.explorer`` holds the explorer).
    """
    e = _PalmExplorer(None if geometry is None else load_geometry(geometry))
    return e.widget(list(e.controls.values()))

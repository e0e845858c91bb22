"""An explorer that switches the finger (ipywidgets): the paper's, the classic four-bar finger or a
tendon finger (:mod:`springgrasp.fingers`), with its mechanism, its ``K`` ranges per grasp type
(Eq. T4, the paper's Eq. 11 for any transmission) and ``S(K)`` of Eq. (63) over the range of the
chosen grasp type, the optimum marked.

An impossible combination (an object too large for the grasp type, a transmission that is
singular over the plane) hides the figure and shows a one-line message, never a traceback.
Units: ``theta2_rest`` [deg], ``K`` [N m/rad], ``mu`` [1], ``r_obj`` [L]; ``Ta = 1`` N m
(``K`` is exactly proportional to ``Ta``).
"""
from __future__ import annotations

import html as _html
import io
from typing import Any

import numpy as np

from .errors import InvalidParameterError
from .geometry import Finger, load_geometry

__all__ = ["finger_explorer"]

_COLORS = {"5-point": "tab:blue", "4-point": "tab:orange", "3-point": "tab:green"}
#: Proximal pulley radius of the explorer's tendon finger [L]; the slider sets ``r2 / r1``.
TENDON_R1 = 0.3
DPI = 72


def _finger(kind: str, given: Finger, theta2_rest_deg: float, ratio: float) -> Finger:
    from .fingers import FourBarFinger, TendonFinger

    if kind == "given":
        return given
    if kind == "paper":
        from .geometry import TABLE1

        return TABLE1
    if kind == "four-bar":
        return FourBarFinger(L0=given.L0, L1=given.L1, L2=given.L2, theta2_rest_deg=theta2_rest_deg)
    return TendonFinger(TENDON_R1, ratio * TENDON_R1, L0=given.L0, L1=given.L1, L2=given.L2,
                        theta2_rest_deg=theta2_rest_deg)


class _FingerExplorer:
    """Controls, one figure redrawn on every change, a PNG image and a message line."""

    figsize = (13.0, 4.0)

    def __init__(self, geometry: Finger | None):
        import ipywidgets as w
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.given = load_geometry(geometry)
        kinds = (["given"] if geometry is not None else []) + ["paper", "four-bar", "tendon"]
        style = {"description_width": "initial"}
        self.controls = {
            "kind": w.ToggleButtons(options=kinds, value=kinds[0], description="finger"),
            "grasp_type": w.ToggleButtons(options=["3-point", "4-point"], value="3-point", description="grasp"),
            "theta2_rest_deg": w.FloatSlider(value=180.0, min=0.0, max=240.0, step=5.0, style=style,
                                             description="distal spring rest [deg]"),
            "ratio": w.FloatSlider(value=0.5, min=0.1, max=0.9, step=0.05, style=style, description="tendon r2/r1"),
            "mu": w.FloatSlider(value=0.5, min=0.0, max=1.0, step=0.05, description="mu"),
            "r_obj": w.FloatSlider(value=1.5, min=0.5, max=3.0, step=0.05, description="r_obj"),
        }
        self.fig = Figure(figsize=self.figsize, dpi=DPI)
        FigureCanvasAgg(self.fig)
        self.axes = list(self.fig.subplots(1, 3))
        self.image = w.Image(format="png", layout=w.Layout(width=f"{self.figsize[0] * DPI:.0f}px"))
        self.msg = w.HTML()
        for c in self.controls.values():
            c.observe(lambda change: self.refresh(), names="value")
        self.refresh()

    def values(self) -> dict[str, Any]:
        return {k: c.value for k, c in self.controls.items()}

    def refresh(self) -> str | None:
        """Redraw for the current control values; returns the message shown, or None."""
        v = self.values()
        self.controls["theta2_rest_deg"].disabled = v["kind"] not in ("four-bar", "tendon")
        self.controls["ratio"].disabled = v["kind"] != "tendon"
        try:
            problem = self._draw(**v)
        except InvalidParameterError as exc:
            problem = f"Cannot draw this combination: {exc}"
        if problem is not None:
            self.msg.value = f"<b>{_html.escape(problem)}</b>"
            self.image.layout.display = "none"
            return problem
        self.msg.value = ""
        buf = io.BytesIO()
        self.fig.savefig(buf, format="png", dpi=DPI)
        self.image.value = buf.getvalue()
        self.image.layout.display = None
        return None

    def _draw(self, kind, grasp_type, theta2_rest_deg, ratio, mu, r_obj) -> str | None:
        from .design import optimal_stiffness
        from .finger_drawing import draw_any_finger
        from .stiffness import k_ranges

        f = _finger(kind, self.given, theta2_rest_deg, ratio)
        kr = k_ranges(f, 1.0, mu, r_obj)
        r = kr[grasp_type]
        if not bool(r.feasible):
            return f"{grasp_type} grasp: {r.reason}"
        lo, hi = max(float(r.K_min), 0.0), float(r.K_max)
        if not hi > 0:
            return f"{grasp_type} grasp: the whole K range is K <= 0 (no spring realises it; move the rest angle)"
        for ax in self.axes:
            ax.clear()
        ax0, ax1, ax2 = self.axes
        pose = r.poses["R_max"]
        draw_any_finger(float(pose["theta1"]), float(pose["theta2"]), f, ax=ax0)
        ax0.set_title(f"{kind} finger at the R_max pose of the {grasp_type} grasp", fontsize=9)
        for i, gt in enumerate(("5-point", "4-point", "3-point")):
            e = kr[gt]
            if bool(e.feasible):
                ax1.barh(i, float(e.K_max) - float(e.K_min), left=float(e.K_min), color=_COLORS[gt], alpha=0.7)
        ax1.axvline(0.0, color="k", lw=0.8)
        ax1.set_yticks(range(3), ["5-point", "4-point", "3-point"])
        ax1.set_xlabel("K [N m/rad] (Ta = 1 N m)")
        ax1.set_title("K ranges (Eq. T4)", fontsize=9)
        K_opt, S_max, Ks, S = optimal_stiffness(f, grasp_type, lo, hi, 1.0, mu, r_obj, n_k=41)
        ax2.plot(Ks, S, color=_COLORS[grasp_type])
        ax2.plot([K_opt], [S_max], "o", color="k")
        ax2.set_xlabel("K [N m/rad]")
        ax2.set_ylabel("S [rad]")
        ax2.set_title(f"S(K) (Eq. 63): K_opt = {K_opt:.4g} N m/rad, S = {S_max:.4g} rad", fontsize=9)
        self.fig.tight_layout()
        return None

    def widget(self):
        import ipywidgets as w

        c = self.controls
        box = w.VBox([c["kind"], c["grasp_type"], w.HBox([c["theta2_rest_deg"], c["ratio"]]),
                      w.HBox([c["mu"], c["r_obj"]]), self.msg, self.image])
        box.explorer = self
        return box


def finger_explorer(geometry: Finger | None = None):
    """Explorer of the metric for the paper's, the classic four-bar and a tendon finger.

    Parameters
    ----------
    geometry : Finger, optional
        A finger of one's own, offered as the first choice ("given"); its phalanges are also those
        of the four-bar and tendon fingers built by the controls.  Default: the phalanges of
        :data:`springgrasp.TABLE1` and no "given" choice.

    Returns
    -------
    ipywidgets.VBox
        The controls, a message line and the figure (``.explorer`` holds the explorer, whose
        ``refresh()`` returns the message shown, or None).
    """
    return _FingerExplorer(geometry).widget()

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

from ..geometry import Finger
from ..plotting.artists import GRASP_COLORS, draw_gripper_artists, finger_points
from .framework import _Explorer

__all__ = ["finger_explorer"]

#: Proximal pulley radius of the explorer's tendon finger [L]; the slider sets ``r2 / r1``.
TENDON_R1 = 0.3


def _finger(kind: str, given: Finger, theta2_rest_deg: float, ratio: float) -> Finger:
    from ..fingers import FourBarFinger, TendonFinger

    if kind == "given":
        return given
    if kind == "paper":
        from ..geometry import TABLE1

        return TABLE1
    if kind == "four-bar":
        return FourBarFinger(L0=given.L0, L1=given.L1, L2=given.L2, theta2_rest_deg=theta2_rest_deg)
    return TendonFinger(TENDON_R1, ratio * TENDON_R1, L0=given.L0, L1=given.L1, L2=given.L2,
                        theta2_rest_deg=theta2_rest_deg)


class _FingerExplorer(_Explorer):
    """The mechanism, the K ranges and S(K), drawn once and updated in place."""

    figsize = (13.0, 4.0)
    ncols = 3

    def __init__(self, geometry: Finger | None):
        self.kinds = (["given"] if geometry is not None else []) + ["paper", "four-bar", "tendon"]
        super().__init__(geometry)

    def _controls(self, w):
        style = {"description_width": "initial"}
        return {
            "kind": w.ToggleButtons(options=self.kinds, value=self.kinds[0], description="finger"),
            "grasp_type": w.ToggleButtons(options=["3-point", "4-point"], value="3-point", description="grasp"),
            "theta2_rest_deg": w.FloatSlider(value=180.0, min=0.0, max=240.0, step=5.0, style=style,
                                             description="distal spring rest [deg]"),
            "ratio": w.FloatSlider(value=0.5, min=0.1, max=0.9, step=0.05, style=style, description="tendon r2/r1"),
            "mu": w.FloatSlider(value=0.5, min=0.0, max=1.0, step=0.05, description="mu"),
            "r_obj": w.FloatSlider(value=1.5, min=0.5, max=3.0, step=0.05, description="r_obj"),
        }

    def _build(self):
        ax0, ax1, ax2 = self.axes
        self.mechanism = draw_gripper_artists(ax0, "mechanism", None)
        ax0.set_aspect("equal")
        ax0.set_xlabel("x [L]")
        ax0.set_ylabel("y [L]")
        self.titles = [ax.set_title("", fontsize=9) for ax in self.axes]
        self.types = ("5-point", "4-point", "3-point")
        self.bars = list(ax1.barh(range(3), [0.0] * 3, left=0.0, color=[GRASP_COLORS[gt] for gt in self.types],
                                  alpha=0.7))
        ax1.axvline(0.0, color="k", lw=0.8)
        ax1.set_yticks(range(3), list(self.types))
        ax1.set_xlabel("K [N m/rad] (Ta = 1 N m)")
        self.titles[1].set_text("K ranges (Eq. T4)")
        self.S_line, = ax2.plot([], [])
        self.S_opt, = ax2.plot([], [], "o", color="k")
        ax2.set_xlabel("K [N m/rad]")
        ax2.set_ylabel("S [rad]")
        # the bars lie under the axes' spines and the K = 0 line: drawn with the background
        self.dynamic = [*self.mechanism.artists, self.S_line, self.S_opt, self.titles[0], self.titles[2]]
        self._bars_key = None

    def _update(self, changed, kind, grasp_type, theta2_rest_deg, ratio, mu, r_obj) -> str | None:
        from ..design import optimal_stiffness
        from ..stiffness import k_ranges

        self.controls["theta2_rest_deg"].disabled = kind not in ("four-bar", "tendon")
        self.controls["ratio"].disabled = kind != "tendon"
        key = (kind, theta2_rest_deg, ratio)
        f = self.cache("finger").get(key, lambda: _finger(kind, self.base, theta2_rest_deg, ratio))
        kr = self.cache("ranges").get(key + (mu, r_obj), lambda: k_ranges(f, 1.0, mu, r_obj))
        r = kr[grasp_type]
        if not bool(r.feasible):
            return f"{grasp_type} grasp: {r.reason}"
        lo, hi = max(float(r.K_min), 0.0), float(r.K_max)
        if not hi > 0:
            return f"{grasp_type} grasp: the whole K range is K <= 0 (no spring realises it; move the rest angle)"
        ax0, ax1, ax2 = self.axes
        pose = r.poses["R_max"]
        self.mechanism.update(f, finger_points(float(pose["theta1"]), float(pose["theta2"]), f, transmission=True))
        self.titles[0].set_text(f"{kind} finger at the R_max pose of the {grasp_type} grasp")
        if key + (mu, r_obj) != self._bars_key:
            self._bars_key = key + (mu, r_obj)
            self.epoch += 1  # the background changes with the bars
            for bar, gt in zip(self.bars, self.types):
                e = kr[gt]
                bar.set_visible(bool(e.feasible))
                if bool(e.feasible):
                    bar.set_x(float(e.K_min))
                    bar.set_width(float(e.K_max) - float(e.K_min))
                    bar.sticky_edges.x[:] = [float(e.K_min)]
        K_opt, S_max, Ks, S = self.cache("S").get(key + (grasp_type, lo, hi, mu, r_obj), lambda: optimal_stiffness(
            f, grasp_type, lo, hi, 1.0, mu, r_obj, n_k=41))
        self.S_line.set_data(Ks, S)
        self.S_line.set_color(GRASP_COLORS[grasp_type])
        self.S_opt.set_data([K_opt], [S_max])
        self.titles[2].set_text(f"S(K) (Eq. 63): K_opt = {K_opt:.4g} N m/rad, S = {S_max:.4g} rad")
        for ax in self.axes:
            ax.relim(visible_only=True)
            ax.autoscale_view()
        before = [ax.get_position().bounds for ax in self.axes]
        self.fig.tight_layout()
        if [ax.get_position().bounds for ax in self.axes] != before:
            self.epoch += 1  # the axes moved: draw the background again
        return None

    def widget(self, rows=None):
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
        ``refresh()`` returns the message shown, or None; its artists are moved in place).
    """
    return _FingerExplorer(geometry).widget()

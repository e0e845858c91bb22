"""The explorers of the book's chapters (see :mod:`springgrasp.widgets`)."""
from __future__ import annotations

import numpy as np

from .._docstrings import with_sections
from ..equilibrium import EQUILIBRIUM_GRASP_TYPES
from ..geometry import FingerGeometry, load_geometry
from ..grasptypes import GRASP_TYPES
from ..plotting.artists import GRASP_COLORS, GraspArtists, draw_force_arrows, draw_gripper_artists
from .framework import _Cache, _Explorer, _nice_limits, _slider, _sliders, _toggle

__all__ = ["statics_explorer", "bounds_explorer", "stability_explorer", "design_explorer", "ranges_explorer",
           "simulation_explorer"]

#: The parameter and the result of every explorer.
_GEOMETRY = """
    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
"""
_RETURNS = """
    Returns
    -------
    ipywidgets.Widget
        The explorer; its ``explorer`` attribute gives the controls and the update path.
"""


# ----------------------------------------------------------------------------- the gripper
def _gripper(ax) -> GraspArtists:
    """The explorers' gripper with the object and the contact forces, drawn
    empty once and moved with ``update`` (:class:`springgrasp.plotting.artists.GraspArtists`)."""
    art = GraspArtists(ax, draw_gripper_artists(ax, "explorer", None, obj=(0.0, 1.0)), draw_force_arrows(ax))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [L]")
    ax.set_ylabel("y [L]")
    return art


def _move_gripper(art: GraspArtists, g: FingerGeometry, theta1: float, theta2: float, y_obj: float, r_obj: float,
                  forces: list) -> None:
    """Move the gripper and keep the whole finger (and the object) in view."""
    art.update(g, theta1, theta2, y_obj, r_obj, forces)
    span = g.L0 + g.L1 + g.L2
    art.ax.set_xlim(*_nice_limits(-span, span))
    art.ax.set_ylim(*_nice_limits(-0.35 * span, max(1.1 * span, y_obj + r_obj + 0.1)))


def _grasp_state(g: FingerGeometry, grasp_type: str, bound: str, Ta: float, mu: float, r_obj: float):
    """Pose, K of Eq. (11) and contact forces at one R bound (as ``draw_grasp``), or the reason it cannot occur."""
    from ..plotting.statics import _bound_state

    st, reason = _bound_state(g, grasp_type, bound, None, Ta, mu, r_obj)
    if st is None:
        return None, f"The {grasp_type} grasp cannot hold this object (r_obj = {r_obj:g}, mu = {mu:g}): {reason}"
    if not np.isfinite(st["K"]):
        return None, (f"Cannot draw this combination: no K of Eq. (11) at the {grasp_type} pose of R_{bound} "
                      f"(theta1 = {np.degrees(st['theta1']):.4g} deg, theta2 = {np.degrees(st['theta2']):.4g} deg): "
                      f"{st['K_reason']}")
    return st, None


class _KBars:
    """Horizontal bars of the K range of each grasp type (Figs. 17, 20, 22), updated in place."""

    def __init__(self, ax):
        from matplotlib.patches import Rectangle

        self.ax = ax
        self.types = GRASP_TYPES[:3]
        self.bars = []
        self.labels = []
        for i, gt in enumerate(self.types):
            r = Rectangle((0, i - 0.2), 0, 0.4, color=GRASP_COLORS[gt])
            ax.add_patch(r)
            self.bars.append(r)
            self.labels.append(ax.text(0, i, "", va="center", fontsize=8))
        self.artists = self.bars + self.labels
        ax.set_yticks(range(len(self.types)), self.types)
        ax.set_ylim(-0.6, len(self.types) - 0.4)
        ax.axvline(0, color="k", lw=0.5)
        ax.set_xlabel("spring stiffness K [N m/rad]")

    def update(self, ranges: dict, scale: float) -> None:
        lo_all, hi_all = [0.0], [1.0]
        for r, t, gt, i in zip(self.bars, self.labels, self.types, range(3)):
            kr = ranges[gt]
            if bool(kr.feasible):
                lo, hi = scale * float(kr.K_min), scale * float(kr.K_max)
                r.set_x(lo)
                r.set_width(hi - lo)
                r.set_visible(True)
                t.set_position((hi, i))
                t.set_text(f" [{lo:.4g}, {hi:.4g}]")
                lo_all.append(lo)
                hi_all.append(hi)
            else:
                r.set_visible(False)
                t.set_position((0, i))
                t.set_text(f" cannot occur: {kr.reason}")
        lo, hi = min(lo_all), max(hi_all)
        pad = 0.1 * (hi - lo)
        self.ax.set_xlim(*_nice_limits(lo - pad, hi + 3 * pad))


def _k_ranges_at_1(cache: _Cache, g: FingerGeometry, mu: float, r_obj: float):
    """K ranges at Ta = 1 N m (every K of Eq. 11 is proportional to Ta)."""
    from ..stiffness import _k_ranges

    return cache.get((g, mu, r_obj), lambda: _k_ranges(g, np.asarray(1.0), np.asarray(mu), np.asarray(r_obj), "derived"))


# ----------------------------------------------------------------------------- Section 2
class _StaticsExplorer(_Explorer):
    figsize = (5.6, 5.6)
    ncols = 1

    def _controls(self, w):
        return dict(
            grasp_type=_toggle(w, GRASP_TYPES, "5-point", "grasp"),
            bound=_toggle(w, ("max", "min"), "max", "R bound"),
            **_sliders(w, ("Ta", "mu", "r_obj")),
        )

    def _build(self):
        self.gripper = _gripper(self.axes[0])
        self.title = self.axes[0].set_title("", fontsize=9)
        self.dynamic = [*self.gripper.artists, self.title]
        self.fig.subplots_adjust(left=0.12, right=0.97, top=0.88, bottom=0.1)

    def _update(self, changed, grasp_type, bound, Ta, mu, r_obj):
        g = self.base
        state, problem = self.cache("state").get(
            (grasp_type, bound, Ta, mu, r_obj), lambda: _grasp_state(g, grasp_type, bound, Ta, mu, r_obj))
        if problem:
            return problem
        s = state
        _move_gripper(self.gripper, g, s["theta1"], s["theta2"], s["y_obj"], r_obj, s["forces"])
        self.title.set_text(
            f"{grasp_type} at R_{bound}: theta1 = {np.degrees(s['theta1']):.1f} deg, theta2 = {np.degrees(s['theta2']):.1f} deg\n"
            f"K = {s['K']:.3g} N m/rad (Eq. 11), F1 = {s['F1']:.3g}, F2 = {s['F2']:.3g} N m/L (Eq. 5)")
        return None


@with_sections(_GEOMETRY, _RETURNS)
def statics_explorer(geometry: FingerGeometry | None = None):
    """The gripper at the pose of an R bound with its contact forces (Section 2,
    Figs. 3-5): controls for the grasp type, the bound, ``Ta``, ``mu`` and ``r_obj``.

    The spring stiffness is the ``K`` of Eq. (11) at that bound; the arrows are
    the forces of Eq. (5) on the object.  A grasp type that cannot hold the
    object shows the reason instead of the figure.

    """
    ex = _StaticsExplorer(geometry)
    c = ex.controls
    import ipywidgets as w

    return ex.widget([w.VBox([c["grasp_type"], c["bound"]]), w.VBox([c["Ta"], c["mu"], c["r_obj"]])])


# ----------------------------------------------------------------------------- Section 3
class _BoundsExplorer(_Explorer):
    figsize = (11.0, 4.2)

    def _controls(self, w):
        return _sliders(w, ("mu", "r_obj"), r_obj=dict(lo=0.3, hi=3.0))

    def _build(self):
        from ..grasptypes import object_size_limits

        self.r_grid = np.linspace(0.05, 3.5, 300)
        self.mu_grid = np.linspace(0.0, 1.0, 101)
        self.lines = {}
        for ax, x in zip(self.axes, (self.r_grid, self.mu_grid)):
            for gt in GRASP_TYPES:
                lo, = ax.plot(x, np.full_like(x, np.nan), color=GRASP_COLORS[gt], lw=1.2, label=gt)
                hi, = ax.plot(x, np.full_like(x, np.nan), color=GRASP_COLORS[gt], lw=1.2, ls="--")
                self.lines[(id(ax), gt)] = (lo, hi)
            ax.set_ylim(0.0, 1.6)
            ax.set_ylabel("torque ratio R = T2/T1")
        limits = object_size_limits(self.base)
        for gt, s in limits.items():
            if s.exists and np.isfinite(s.r_max):
                self.axes[0].axvline(float(s.r_max), color=GRASP_COLORS[gt], lw=0.8, ls=":")
        self.axes[0].set_xlim(self.r_grid[0], self.r_grid[-1])
        self.axes[1].set_xlim(0.0, 1.0)
        self.axes[0].set_xlabel("object radius r_obj [L]  (dotted: size limit of each grasp type, Eqs. 24-32)")
        self.axes[1].set_xlabel("friction coefficient mu")
        self.axes[0].legend(fontsize=8, loc="upper right")
        self.mark_r = self.axes[0].axvline(1.5, color="k", lw=0.8)
        self.mark_mu = self.axes[1].axvline(0.5, color="k", lw=0.8)
        self.titles = [ax.set_title("", fontsize=9) for ax in self.axes]
        self.here = self.fig.text(0.5, 0.975, "", ha="center", va="top", fontsize=9)
        self.dynamic = [a for pair in self.lines.values() for a in pair] + [self.mark_r, self.mark_mu, *self.titles,
                                                                             self.here]
        self.fig.subplots_adjust(left=0.06, right=0.98, top=0.84, bottom=0.14, wspace=0.18)

    @staticmethod
    def _set(lines, bounds):
        from ..plotting.statics import R_CLIP

        for gt, (lo_line, hi_line) in lines.items():
            pair = bounds[gt]
            ok = pair["min"].feasible & pair["max"].feasible
            ok = ok & np.isfinite(pair["min"].R) & np.isfinite(pair["max"].R) & (pair["max"].R < R_CLIP)
            lo_line.set_ydata(np.where(ok, pair["min"].R, np.nan))
            hi_line.set_ydata(np.where(ok, pair["max"].R, np.nan))

    def _update(self, changed, mu, r_obj):
        from ..rbounds import _r_bounds

        g = self.base
        if changed in (None, "mu"):
            b = self.cache("vs_r").get(mu, lambda: _r_bounds(g, np.asarray(mu), self.r_grid, "derived"))
            self._set({gt: self.lines[(id(self.axes[0]), gt)] for gt in GRASP_TYPES}, b)
            self.titles[0].set_text(f"R bounds against r_obj at mu = {mu:g} (solid: R_min, dashed: R_max)")
            self.mark_mu.set_xdata([mu, mu])
        if changed in (None, "r_obj"):
            b = self.cache("vs_mu").get(r_obj, lambda: _r_bounds(g, self.mu_grid, np.asarray(r_obj), "derived"))
            self._set({gt: self.lines[(id(self.axes[1]), gt)] for gt in GRASP_TYPES}, b)
            self.mark_r.set_xdata([r_obj, r_obj])
            self.titles[1].set_text(f"R bounds against mu at r_obj = {r_obj:g}")
        here = self.cache("here").get((mu, r_obj), lambda: _r_bounds(g, np.asarray(mu), np.asarray(r_obj), "derived"))
        parts = []
        for gt in GRASP_TYPES:
            lo, hi = here[gt]["min"], here[gt]["max"]
            if bool(lo.feasible) and bool(hi.feasible):
                parts.append(f"{gt[0]}-pt [{float(lo.R):.3f}, {float(hi.R):.3f}]")
            else:
                parts.append(f"{gt[0]}-pt none")
        self.here.set_text(f"[R_min, R_max] at mu = {mu:g}, r_obj = {r_obj:g}: " + ", ".join(parts))
        return None


@with_sections(_GEOMETRY, _RETURNS)
def bounds_explorer(geometry: FingerGeometry | None = None):
    """The R bounds of every grasp type against the object size and the
    friction (Section 3, Eqs. 33-62, Fig. 7), with the object-size limits of
    Eqs. (21)-(32): sliders for ``mu`` and ``r_obj``.

    """
    ex = _BoundsExplorer(geometry)
    return ex.widget([ex.controls["mu"], ex.controls["r_obj"]])


# ----------------------------------------------------------------------------- Section 4
class _RegionArtists:
    """The stability region in the grasp-state plane (as ``plot_stability_region``)."""

    def __init__(self, ax, n_traj: int = 8):
        from matplotlib.colors import ListedColormap

        self.ax = ax
        self.mask = ax.imshow(np.zeros((2, 2)), origin="lower", aspect="auto", interpolation="nearest",
                              cmap=ListedColormap([(1.0, 1.0, 1.0, 0.0), "#cfe8ff"]), vmin=0, vmax=1, extent=(0, 1, 0, 1), zorder=0)
        self.trajs = [ax.plot([], [], color="0.75", lw=0.6)[0] for _ in range(n_traj)]
        self.curve, = ax.plot([], [], color="k", lw=1.5, label="equilibrium curve $e/L_2$")
        self.bounding, = ax.plot([], [], color="tab:blue", ls="--", lw=1.2, label="bounding trajectory (Eq. 64)")
        self.tangency, = ax.plot([], [], "o", color="tab:blue", ms=4)
        self.czero, = ax.plot([], [], color="tab:green", lw=1.2, label="$C = 0$ trajectory")
        ax.axhline(1.0, color="k", lw=0.8, ls=":")
        ax.set_ylim(0, 1.05)
        ax.set_xlabel(r"$\theta_2$ [deg]")
        ax.set_ylabel(r"$p_2 / L_2$")
        self.legend = ax.legend(fontsize="x-small", loc="upper left")
        self.title = ax.set_title("", fontsize=9)
        self.artists = [self.mask, *self.trajs, self.czero, self.curve, self.bounding, self.tangency, self.legend,
                        self.title]

    @staticmethod
    def setup(plane, n_grid: int, n_traj: int):
        """Everything that depends on the plane only: grid, curves' abscissa, trajectories."""
        from ..equilibrium import c_zero_trajectory, trajectory

        g = plane.geometry
        T, P, _ = plane.grid(n_grid)
        th = np.linspace(plane.theta_lo, plane.theta_top, 400)
        trajs = [np.minimum(trajectory(th, Cv, g), 1e9) / g.L2 for Cv in np.linspace(0.0, plane.C_max, n_traj + 2)[1:-1]]
        return dict(T=T, P=P, th=th, co=plane.coefficients(th), trajs=trajs, czero=c_zero_trajectory(th, g) / g.L2,
                    extent=(np.degrees(T.min()), np.degrees(T.max()), P.min() / g.L2, P.max() / g.L2))

    def set_plane(self, plane, setup) -> None:
        deg = np.degrees(setup["th"])
        for line, y in zip(self.trajs, setup["trajs"]):
            line.set_data(deg, y)
        self.czero.set_data(deg, setup["czero"])
        self.mask.set_extent(setup["extent"])
        g = plane.geometry
        # the largest theta2 of the plane for any grasp type (Eq. 63): the limits stay put
        top = np.degrees(np.arccos(np.clip(-g.L2 / (2.0 * g.L1), -1.0, 1.0)))
        self.ax.set_xlim(*_nice_limits(min(0.0, np.degrees(plane.theta_lo)), max(top, np.degrees(plane.theta_top))))

    @staticmethod
    def state(plane, setup, K: float, Ta: float):
        """Everything that depends on K / Ta: region mask, equilibrium curve, bounding trajectory."""
        from ..plotting.stability import _region_lines

        inside = plane.in_region(setup["T"], setup["P"], K / Ta)
        e, reg, bounding, tang = _region_lines(plane, setup["th"], setup["co"], K, Ta)
        return dict(inside=inside, e=e, bounding=bounding, tangency=tang, area=float(reg.area), kind=reg.kind)

    def set_state(self, setup, st, title: str) -> None:
        deg = np.degrees(setup["th"])
        self.mask.set_data(st["inside"].T.astype(float) if st["inside"].shape[0] == setup["T"].shape[0]
                           and setup["T"][0, 0] != setup["T"][-1, 0] else st["inside"].astype(float))
        self.curve.set_data(deg, st["e"])
        if st["bounding"] is None:
            self.bounding.set_data([], [])
            self.tangency.set_data([], [])
        else:
            self.bounding.set_data(deg, st["bounding"])
            self.tangency.set_data([st["tangency"][0]], [st["tangency"][1]])
        self.title.set_text(title)


class _StabilityExplorer(_Explorer):
    figsize = (11.0, 4.2)
    n_grid = 150
    n_traj = 8

    def _controls(self, w):
        return dict(
            **_sliders(w, ("K", "Ta", "mu", "r_obj"), r_obj=dict(lo=0.8, hi=2.0)),
            grasp_type=_toggle(w, EQUILIBRIUM_GRASP_TYPES, "3-point", "grasp"),
        )

    def _build(self):
        self.region = _RegionArtists(self.axes[0], self.n_traj)
        ax = self.axes[1]
        self.K_grid = np.linspace(0.05, 8.0, 60)
        self.S_line, = ax.plot([], [], color="tab:blue", lw=1.5)
        self.K_mark = ax.axvline(2.5, color="k", lw=0.8, ls=":")
        self.S_point, = ax.plot([], [], "o", color="tab:blue", ms=5)
        ax.set_xlim(0, 8.0)
        ax.set_xlabel("K [N m/rad]")
        ax.set_ylabel("S [rad]")
        self.S_title = ax.set_title("", fontsize=9)
        self.dynamic = [*self.region.artists, self.S_line, self.K_mark, self.S_point, self.S_title]
        self.fig.subplots_adjust(left=0.06, right=0.98, top=0.9, bottom=0.13, wspace=0.2)
        self._plane_key = None

    def _plane(self, grasp_type, mu, r_obj):
        from ..stability import GraspPlane

        key = (grasp_type, mu, r_obj)
        return key, self.cache("plane", 6).get(key, lambda: (
            lambda pl: (pl, _RegionArtists.setup(pl, self.n_grid, self.n_traj)))(GraspPlane(self.base, grasp_type, mu, r_obj)))

    def _update(self, changed, K, Ta, mu, r_obj, grasp_type):
        key, (plane, setup) = self._plane(grasp_type, mu, r_obj)
        if key != self._plane_key:
            self.region.set_plane(plane, setup)
            self._plane_key = key
        st = self.cache("state", 16).get(key + (K / Ta,), lambda: _RegionArtists.state(plane, setup, K, Ta))
        self.region.set_state(setup, st, f"{grasp_type}, K = {K:g}, Ta = {Ta:g}, mu = {mu:g}, r_obj = {r_obj:g}: "
                                         f"S = {st['area']:.3f} rad ({st['kind']})")
        S = self.cache("S", 8).get(key + (Ta,), lambda: plane.area_boundary(self.K_grid / Ta))
        self.S_line.set_data(self.K_grid, S)
        self.K_mark.set_xdata([K, K])
        self.S_point.set_data([K], [st["area"]])
        top = float(np.nanmax(np.append(S, st["area"]))) if np.any(np.isfinite(S)) else 1.0
        self.axes[1].set_ylim(0.0, max(0.75, float(np.ceil(1.1 * top / 0.25)) * 0.25))
        self.S_title.set_text(f"Area of the stability region (Eq. 63), {grasp_type} (Ta = {Ta:g} N m)")
        return None


@with_sections(_GEOMETRY, _RETURNS)
def stability_explorer(geometry: FingerGeometry | None = None):
    """Sliders for K, Ta, mu, r_obj and the grasp type: the equilibrium curve and
    the stability region in the grasp-state plane (Section 4, Figs. 9-10,
    12-13) and the curve S(K) with the current K marked (Figs. 11, 14).

    """
    import ipywidgets as w

    ex = _StabilityExplorer(geometry)
    c = ex.controls
    return ex.widget([w.VBox([c["K"], c["Ta"], c["mu"], c["r_obj"]]),
                      w.VBox([c["grasp_type"]], layout=w.Layout(margin="0 0 0 40px"))])


# ----------------------------------------------------------------------------- Section 5
class _DesignExplorer(_Explorer):
    figsize = (9.0, 4.2)
    ncols = 1
    types = ("4-point", "3-point")

    def _controls(self, w):
        return _sliders(w, ("Ta", "mu", "r_obj"), Ta=dict(lo=0.5, hi=1.5, step=0.05), mu=dict(lo=0.05),
                        r_obj=dict(lo=1.0, hi=1.75))

    def _build(self):
        from matplotlib.patches import Rectangle
        from matplotlib.transforms import blended_transform_factory

        ax = self.axes[0]
        self.k_grid = np.linspace(0.02, 16.0, 160)  # K / Ta [1/rad]
        tr = blended_transform_factory(ax.transData, ax.transAxes)
        self.curves, self.spans, self.opts = {}, {}, {}
        for i, gt in enumerate(self.types):
            self.spans[gt] = Rectangle((0, 0.02 + 0.04 * i), 0, 0.035, transform=tr, color=GRASP_COLORS[gt], alpha=0.6)
            ax.add_patch(self.spans[gt])
            self.curves[gt], = ax.plot([], [], color=GRASP_COLORS[gt], lw=1.5, label=f"{gt}: S(K)")
            self.opts[gt], = ax.plot([], [], "o", color=GRASP_COLORS[gt], ms=7, mec="k")
        ax.set_xlim(0.0, 8.0)
        ax.set_xlabel("K [N m/rad]  (bars: K range of Eq. 11; dots: optimum within it)")
        ax.set_ylabel("S [rad]")
        ax.legend(fontsize=8, loc="upper right")
        self.title = ax.set_title("", fontsize=9)
        self.dynamic = [*self.curves.values(), *self.spans.values(), *self.opts.values(), self.title]
        self.fig.subplots_adjust(left=0.08, right=0.98, top=0.86, bottom=0.14)

    def _update(self, changed, Ta, mu, r_obj):
        from ..stability import GraspPlane

        g = self.base
        ranges = _k_ranges_at_1(self.cache("ranges"), g, mu, r_obj)
        parts, top = [], 0.05
        for gt in self.types:
            S1 = self.cache("S" + gt).get((mu, r_obj), lambda: GraspPlane(g, gt, mu, r_obj).area_boundary(self.k_grid))
            self.curves[gt].set_data(self.k_grid * Ta, S1)  # S depends on K only through K / Ta
            top = max(top, float(np.nanmax(S1)) if np.any(np.isfinite(S1)) else 0.0)
            kr = ranges[gt]
            if bool(kr.feasible):
                lo, hi = max(float(kr.K_min), 0.0), float(kr.K_max)
                self.spans[gt].set_x(Ta * lo)
                self.spans[gt].set_width(Ta * max(hi - lo, 0.0))
                inside = (self.k_grid >= lo) & (self.k_grid <= hi) & np.isfinite(S1)
                if np.any(inside):
                    j = np.flatnonzero(inside)[np.argmax(S1[inside])]
                    self.opts[gt].set_data([Ta * self.k_grid[j]], [S1[j]])
                    parts.append(f"{gt}: K in [{Ta * lo:.3g}, {Ta * hi:.3g}], K_opt ~ {Ta * self.k_grid[j]:.3g} N m/rad")
                else:
                    self.opts[gt].set_data([], [])
                    parts.append(f"{gt}: no S inside its K range")
            else:
                self.spans[gt].set_width(0.0)
                self.opts[gt].set_data([], [])
                parts.append(f"{gt}: cannot occur")
        self.axes[0].set_ylim(*_nice_limits(0.0, 1.15 * top))
        self.title.set_text(f"Ta = {Ta:g} N m, mu = {mu:g}, r_obj = {r_obj:g} (grid optimum)\n" + "; ".join(parts))
        return None


@with_sections(_GEOMETRY, _RETURNS)
def design_explorer(geometry: FingerGeometry | None = None):
    """The paper's design procedure live (Section 5, Figs. 16-23): S(K) of the
    3- and 4-point grasps (Eq. 63), their K ranges (Eq. 11) and the K within
    each range that maximises S (on a grid of 160 values of ``K / Ta``), against
    ``Ta``, ``mu`` and ``r_obj``.

    Moving ``Ta`` only rescales the K axis: the equilibria depend on ``K`` only
    through ``K / Ta`` and Eq. (11) is proportional to ``Ta``.

    """
    ex = _DesignExplorer(geometry)
    c = ex.controls
    return ex.widget([c["Ta"], c["mu"], c["r_obj"]])


# ----------------------------------------------------------------------------- designer's guide
class _RangesExplorer(_Explorer):
    figsize = (11.0, 4.5)

    def _controls(self, w):
        b = self.base_for_controls
        return dict(
            **_sliders(w, ("Ta", "mu", "r_obj")),
            L1=_slider(w, b.L1, 0.8, 2.5, 0.05, "L1 [L]"),
            L2=_slider(w, b.L2, 0.8, 3.0, 0.05, "L2 [L]"),
            a=_slider(w, b.a, 0.3, 1.5, 0.05, "a [L]"),
            b=_slider(w, b.b, 0.3, 2.0, 0.05, "b [L]"),
            c=_slider(w, b.c, 0.2, 1.5, 0.05, "c [L]"),
        )

    def __init__(self, geometry):
        self.base_for_controls = load_geometry(geometry)
        super().__init__(geometry)

    def _build(self):
        self.gripper = _gripper(self.axes[0])
        self.title0 = self.axes[0].set_title("", fontsize=9)
        self.bars = _KBars(self.axes[1])
        self.title1 = self.axes[1].set_title("", fontsize=9)
        self.dynamic = [*self.gripper.artists, self.title0, *self.bars.artists, self.title1]
        self.fig.subplots_adjust(left=0.07, right=0.97, top=0.88, bottom=0.12, wspace=0.3)

    def _update(self, changed, Ta, mu, r_obj, L1, L2, a, b, c):
        g = self.cache("geometry").get((L1, L2, a, b, c), lambda: self.base.replace(L1=L1, L2=L2, a=a, b=b, c=c))
        state, problem = self.cache("state").get(
            (g, Ta, mu, r_obj), lambda: _grasp_state(g, "5-point", "max", Ta, mu, r_obj))
        if problem:
            return problem
        from ..kinematics import _solve_linkage

        pose = _solve_linkage(np.asarray(state["theta1"]), np.asarray(state["theta2"]), g, strict=False)
        if not bool(pose.closes):
            return (f"Cannot draw this combination: the a-b-c linkage cannot close at the 5-point pose "
                    f"(theta1 = {np.degrees(state['theta1']):.4g} deg, theta2 = {np.degrees(state['theta2']):.4g} deg)")
        _move_gripper(self.gripper, g, state["theta1"], state["theta2"], state["y_obj"], r_obj, state["forces"])
        self.title0.set_text(f"5-point at R_max: theta1 = {np.degrees(state['theta1']):.1f} deg, "
                             f"theta2 = {np.degrees(state['theta2']):.1f} deg\nK = {state['K']:.3g} N m/rad, "
                             f"F1 = {state['F1']:.3g}, F2 = {state['F2']:.3g} N m/L")
        self.bars.update(_k_ranges_at_1(self.cache("ranges"), g, mu, r_obj), Ta)
        self.title1.set_text(f"K ranges: Ta = {Ta:g} N m, mu = {mu:g}, r_obj = {r_obj:g}")
        return None


@with_sections(_RETURNS)
def ranges_explorer(geometry: FingerGeometry | None = None):
    """Sliders for Ta, mu, r_obj and the link lengths: the gripper at the
    5-point pose and the K range of every grasp type (Figs. 5, 17).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`; the sliders start at its link lengths.

    """
    import ipywidgets as w

    ex = _RangesExplorer(geometry)
    s = list(ex.controls.values())
    return ex.widget([w.VBox(s[:4]), w.VBox(s[4:])])


# ----------------------------------------------------------------------------- simulation chapter
class _SimulationExplorer(_Explorer):
    figsize = (10.0, 4.0)

    def _controls(self, w):
        return dict(
            theta2=_slider(w, 90.0, 20.0, 120.0, 5.0, "theta2_i [deg]"),
            p2=_slider(w, 0.9, 0.05, 0.95, 0.05, "p2_i / L2"),
            **_sliders(w, ("K", "mu"), K=dict(value=6.0, lo=0.5, hi=12.0, step=0.5), mu=dict(step=0.1)),
        )

    def _build(self):
        ax0, ax1 = self.axes
        self.gripper = _gripper(ax0)
        ax0.set_xlim(-3.2, 3.2)
        ax0.set_ylim(-0.4, 4.2)
        self.title0 = ax0.set_title("", fontsize=9)
        (self.l_theta,) = ax1.plot([], [], color="tab:blue", label="theta2 [rad]")
        (self.l_p2,) = ax1.plot([], [], color="tab:orange", label="p2 / L2")
        ax1.set_xlabel("simulated time t [s]")
        ax1.set_ylim(-0.05, 2.5)
        ax1.legend(loc="upper right", fontsize=8)
        self.title1 = ax1.set_title("", fontsize=9)
        self.dynamic = [*self.gripper.artists, self.title0, self.l_theta, self.l_p2, self.title1]
        self.fig.subplots_adjust(left=0.07, right=0.97, top=0.86, bottom=0.13, wspace=0.25)

    def _update(self, changed, theta2, p2, K, mu):
        from ..sim.run import simulate

        g = self.base
        res = self.cache("run").get((theta2, p2, K, mu), lambda: simulate(
            np.radians(theta2), p2 * g.L2, g, K, 1.0, mu, 1.5, record_every=20))
        if res.outcome == "infeasible":
            why = res.initial.reason if res.initial is not None else "it cannot be set up"
            return (f"This initial state cannot be set up with the object (r_obj = 1.5) on the symmetry line "
                    f"touching the distal phalanx only: {why}")
        _move_gripper(self.gripper, g, res.theta1, res.theta2, res.y_obj, 1.5, [])
        tip = np.isfinite(res.p2) and res.p2 >= 0.99 * g.L2
        self.title0.set_text(f"end of the closing: {res.outcome}{' (held by the fingertip)' if tip else ''}\n"
                             f"theta2 = {np.degrees(res.theta2):.1f} deg, p2/L2 = {res.p2 / g.L2:.2f}"
                             if np.isfinite(res.p2) else f"end of the closing: {res.outcome}")
        h = res.history
        self.l_theta.set_data(h["t"], h["theta2"])
        self.l_p2.set_data(h["t"], np.asarray(h["p2"]) / g.L2)
        self.axes[1].set_xlim(0.0, max(float(h["t"][-1]), 1e-3) if len(h["t"]) else 1.0)
        self.title1.set_text(f"from theta2 = {theta2:g} deg, p2/L2 = {p2:g}; K = {K:g} N m/rad, mu = {mu:g}\n"
                             f"Ta = 1 N m; {res.sim_time:.1f} s simulated in {res.wall_time:.2f} s")
        return None


@with_sections(_GEOMETRY, _RETURNS)
def simulation_explorer(geometry: FingerGeometry | None = None):
    """One simulated closing (MuJoCo, :func:`springgrasp.sim.run.simulate`) from
    a chosen initial contact state of the 3-point plane: the gripper at the end
    and the history of ``theta2`` and ``p2 / L2``, against ``K`` and ``mu``
    (``Ta = 1`` N m, ``r_obj = 1.5``).

    A closing takes 0.05-0.5 s, so the sliders update on release only; a state
    that cannot be set up (the cylinder would overlap a phalanx or the palm)
    shows a one-line message instead of a figure.

    """
    ex = _SimulationExplorer(geometry)
    c = ex.controls
    return ex.widget([c["theta2"], c["p2"], c["K"], c["mu"]])

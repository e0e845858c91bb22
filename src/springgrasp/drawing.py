"""What the figures of the library share: the grasp-type colours, the axes
helper, the joint points of the finger and the offline (kernel-free) player.

The figure modules (:mod:`springgrasp.plotting`,
:mod:`springgrasp.plotting_stability`, :mod:`springgrasp.sim.plotting`) and the
explorers (:mod:`springgrasp.widgets`) draw with these; none of them imports
another's drawing code.
"""
from __future__ import annotations

import re

import numpy as np

from .geometry import FingerGeometry

__all__ = ["GRASP_COLORS", "axes", "finger_points", "GripperArtists", "GRIPPER_STYLES", "offline_jshtml"]

#: Colour of each grasp type in every figure.
GRASP_COLORS = {"5-point": "tab:blue", "4-point": "tab:orange", "3-point": "tab:green", "2-point": "tab:red"}


def axes(ax=None, **kw):
    """``ax``, or the axes of a new pyplot figure made with ``plt.subplots(**kw)``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.
    **kw
        Keyword arguments of ``matplotlib.pyplot.subplots`` (e.g. ``figsize``).

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(**kw)
    return ax


def finger_points(theta1: float, theta2: float, g: FingerGeometry, *, linkage: bool = True) -> dict[str, np.ndarray]:
    """Joint points of the right finger in the palm frame [L] (trusted input).

    ``O1 = (L0, 0)``, ``O2`` and the fingertip at the pose ``(theta1,
    theta2)`` [rad]; with ``linkage`` and where the a-b-c linkage closes (Eq. 4)
    also ``M`` (the motor joint, ``d`` from O1 at angle ``alpha``), ``A`` (end
    of link a) and ``B`` (end of link b).  The left finger is the mirror image
    ``x -> -x``.

    Parameters
    ----------
    theta1, theta2 : float
        Proximal phalanx angle from the palm and distal joint angle [rad].
    g : FingerGeometry
        Finger geometry.
    linkage : bool
        Add the linkage's points where it closes.

    Returns
    -------
    dict
        Point name -> ``array([x, y])``.
    """
    from .kinematics import _solve_linkage

    e = lambda a: np.array([np.cos(a), np.sin(a)])  # noqa: E731
    o1 = np.array([g.L0, 0.0])
    o2 = o1 + g.L1 * e(theta1)
    pts = {"O1": o1, "O2": o2, "tip": o2 + g.L2 * e(theta1 + theta2)}
    if linkage:
        pose = _solve_linkage(np.asarray(theta1, float), np.asarray(theta2, float), g, strict=False)
        if bool(pose.closes):
            m = o1 + g.d * e(g.alpha)
            a = m + g.a * e(float(pose.phi1))
            pts.update(M=m, A=a, B=a + g.b * e(float(pose.phi2)))
    return pts


#: Looks of the gripper: the palm's line, the object's circle and the parts of
#: each finger (name, joint points joined, line properties), drawn in this
#: order; ``side_major``: both parts of the right finger before the left one's
#: (else each part for both fingers); ``object_first``: the object under the
#: fingers.  ``"figure"`` is :func:`springgrasp.plotting.draw_finger` and
#: ``draw_grasp``, ``"explorer"`` the explorers' gripper, ``"simulation"`` the
#: stored closings of :mod:`springgrasp.sim.plotting`.
GRIPPER_STYLES = {
    "figure": dict(
        palm=dict(color="k", lw=4, solid_capstyle="butt"),
        parts=(("phalanges", ("O1", "O2", "tip"), dict(color="k", lw=3)),
               ("joints", ("O1", "O2"), dict(color="k", ls="None", marker="o", ms=5)),
               ("linkage", ("O1", "M", "A", "B", "O2"), dict(color="tab:gray", lw=1.5)),
               ("linkage joints", ("A", "B"), dict(color="tab:gray", ls="None", marker="o", ms=4))),
        side_major=True, object_first=False, obj=dict(fill=False, ec="tab:purple", lw=1.5)),
    "explorer": dict(
        palm=dict(color="k", lw=4, solid_capstyle="butt"),
        parts=(("phalanges", ("O1", "O2", "tip"), dict(color="k", lw=3, marker="o", ms=4)),
               ("linkage", ("O1", "M", "A", "B", "O2"), dict(color="tab:gray", lw=1.5, marker="o", ms=3))),
        side_major=False, object_first=False, obj=dict(fill=False, ec="tab:purple", lw=1.5)),
    "simulation": dict(
        palm=dict(color="0.2", lw=5, solid_capstyle="butt"),
        parts=(("proximal phalanx", ("O1", "O2"), dict(color="#1f77b4", lw=4, solid_capstyle="round")),
               ("distal phalanx", ("O2", "tip"), dict(color="#1f77b4", lw=4, solid_capstyle="round")),
               ("linkage", ("M", "A", "B", "O2"), dict(color="#ff7f0e", lw=1.5)),
               ("joints", ("O1", "O2"), dict(color="k", ls="None", marker="o", ms=3))),
        side_major=True, object_first=True, obj=dict(fc="#f4c7c3", ec="#d62728", lw=1.5)),
}


class GripperArtists:
    """The symmetric gripper (palm, both fingers, their linkage) and optionally
    the object: one set of artists, created once and moved with :meth:`update`.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    style : {"figure", "explorer", "simulation"}
        Look (:data:`GRIPPER_STYLES`).
    g : FingerGeometry or None
        Finger geometry (the palm's length; only with ``points``).
    points : dict, optional
        :func:`finger_points` to draw at once (the axes autoscale to them);
        without it the artists start empty.
    mirror : bool
        Also the left finger.
    obj : (float, float), optional
        ``(y_obj, r_obj)`` [L] of the object, a circle on the symmetry line;
        None: no object.
    color : str, optional
        Colour of the palm and the phalanges (style ``"figure"``).

    Attributes
    ----------
    palm : Line2D
    lines : dict
        ``(part name, side)`` -> Line2D (side +1 right, -1 left).
    obj : Circle or None
    artists : list
        All of them.
    """

    def __init__(self, ax, style: str, g: FingerGeometry | None, points: dict | None = None, *, mirror: bool = True,
                 obj: tuple[float, float] | None = None, color: str | None = None):
        from matplotlib.patches import Circle

        st = GRIPPER_STYLES[style]
        self.ax, self.style = ax, st
        self.sides = (1.0, -1.0) if mirror else (1.0,)
        self.obj = None
        created = []
        if obj is not None and st["object_first"]:
            self.obj = ax.add_patch(Circle((0.0, obj[0]), obj[1], **st["obj"]))
            created.append(self.obj)
        palm = dict(st["palm"], **({"color": color} if color else {}))
        self.palm, = ax.plot(*(([-g.L0, g.L0], [0, 0]) if points is not None else ([], [])), **palm)
        created.append(self.palm)
        order = ([(s, part) for s in self.sides for part in st["parts"]] if st["side_major"]
                 else [(s, part) for part in st["parts"] for s in self.sides])
        self.lines = {}
        for s, (name, keys, kw) in order:
            if color and kw.get("color") == "k":
                kw = dict(kw, color=color)
            xy = self._xy(points, keys, s)
            if points is not None and xy is None:
                continue  # a part the pose does not have (the linkage that does not close)
            self.lines[(name, s)], = ax.plot(*(xy if xy is not None else ([], [])), **kw)
            created.append(self.lines[(name, s)])
        if obj is not None and not st["object_first"]:
            self.obj = Circle((0.0, obj[0]), obj[1], **st["obj"])
            ax.add_patch(self.obj)
            created.append(self.obj)
        self.artists = created

    @staticmethod
    def _xy(points, keys, s):
        if points is None or any(k not in points for k in keys):
            return None
        P = np.array([points[k] for k in keys]) * np.array([s, 1.0])
        return P[:, 0], P[:, 1]

    def update(self, g: FingerGeometry, points: dict, obj: tuple[float, float] | None = None) -> None:
        """Move the artists to the joint points ``points`` (:func:`finger_points`)
        of geometry ``g`` and the object to ``obj = (y_obj, r_obj)`` [L]."""
        self.palm.set_data([-g.L0, g.L0], [0.0, 0.0])
        for s in self.sides:
            for name, keys, _ in self.style["parts"]:
                line = self.lines.get((name, s))
                if line is not None:
                    xy = self._xy(points, keys, s)
                    line.set_data(*(xy if xy is not None else ([], [])))
        if obj is not None and self.obj is not None:
            self.obj.set_center((0.0, obj[0]))
            self.obj.set_radius(obj[1])


#: Text labels for matplotlib's jshtml player buttons, which otherwise need Font Awesome from a CDN.
_JSHTML_ICONS = {
    "fa fa-play fa-flip-horizontal": "&#9664;", "fa fa-fast-backward": "&#9198;", "fa fa-step-backward": "&#9194;",
    "fa fa-fast-forward": "&#9197;", "fa fa-step-forward": "&#9193;", "fa fa-pause": "&#10074;&#10074;",
    "fa fa-minus": "&minus;", "fa fa-plus": "+", "fa fa-play": "&#9654;",
}


def offline_jshtml(html: str) -> str:
    """Make a matplotlib ``to_jshtml`` player self-contained: drop the Font
    Awesome stylesheet it links from a CDN and draw its buttons with text.

    Parameters
    ----------
    html : str
        Output of :meth:`matplotlib.animation.Animation.to_jshtml`.

    Returns
    -------
    str
        The same player with no reference to the network.
    """
    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", html)
    for cls, label in _JSHTML_ICONS.items():
        html = html.replace(f'<i class="{cls}"></i>', label)
    return html

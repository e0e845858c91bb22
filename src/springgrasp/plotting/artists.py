"""What the figures of the library share: the grasp-type colours, the axes
helper, the joint points of the finger, the artists of the gripper and of the
contact forces, and the offline (kernel-free) player.

The figure modules (:mod:`springgrasp.plotting.statics`,
:mod:`springgrasp.plotting.stability`, :mod:`springgrasp.plotting.simulation`)
and the explorers (:mod:`springgrasp.widgets`) draw with these: a figure function returns
the artists it drew, and an explorer moves the same artists (``set_data``,
``set_center``) instead of drawing them again.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..geometry import Finger, FingerGeometry

__all__ = ["GRASP_COLORS", "axes", "figure_axes", "finger_points", "GRIPPER_STYLES", "GripperArtists", "draw_gripper_artists",
           "ForceArrows", "draw_force_arrows", "GraspArtists", "offline_jshtml"]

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


def figure_axes(axes=None, n: int | None = None, **kw):
    """``(figure, axes)``: those of the given ``axes``, or a new pyplot figure.

    Parameters
    ----------
    axes : matplotlib.axes.Axes or sequence of them, optional
        Axes to draw on: one (``n`` None) or a sequence of panels.
    n : int, optional
        Panels of a new figure, in a row (``plt.subplots(1, n, squeeze=False, **kw)``);
        None: one axes.
    **kw
        Keyword arguments of ``matplotlib.pyplot.subplots`` (e.g. ``figsize``).

    Returns
    -------
    (matplotlib.figure.Figure, Axes or array of Axes)
    """
    import matplotlib.pyplot as plt

    if axes is not None:
        return (axes.figure if n is None else axes[0].figure), axes
    if n is None:
        return plt.subplots(**kw)
    fig, grid = plt.subplots(1, n, squeeze=False, **kw)
    return fig, grid[0]


def _e(angle: float) -> np.ndarray:
    return np.array([np.cos(angle), np.sin(angle)])


def _coil(centre: np.ndarray, radius: float, start: float, turns: float = 1.5, n: int = 60) -> np.ndarray:
    """Points of a flat spiral (the symbol of a torsion spring) about ``centre``."""
    t = np.linspace(0.0, 2 * np.pi * turns, n)
    r = radius * (0.35 + 0.65 * t / t[-1])
    return centre + np.stack([r * np.cos(start + t), r * np.sin(start + t)], -1)


def _circle(centre: np.ndarray, radius: float, n: int = 73) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, n)
    return centre + radius * np.stack([np.cos(t), np.sin(t)], -1)


def finger_points(theta1: float, theta2: float, g: Finger, *, linkage: bool = True,
                  transmission: bool = False) -> dict[str, np.ndarray]:
    """Joint points of the right finger in the palm frame [L] (trusted input).

    ``O1 = (L0, 0)``, ``O2`` and the fingertip at the pose ``(theta1,
    theta2)`` [rad]; with ``linkage`` and where the a-b-c linkage of the
    finger (the paper's, or a four-bar finger's with ``d = 0``) closes (Eq. 4)
    also ``M`` (the motor joint, ``d`` from O1 at angle ``alpha``), ``A`` (end
    of link a) and ``B`` (end of link b).  With ``transmission`` also the
    polylines (arrays of shape ``(n, 2)``) of the spring (``"spring"``: between
    links a and b of the paper's finger, Eq. 6, else at the distal joint, Eq. T3)
    and of a tendon finger's pulleys and tendon (``"pulley 1"``, ``"pulley 2"``,
    the straight run ``"T1"`` - ``"T2"`` and ``"wrap"`` on the distal pulley,
    Eq. T2).  The left finger is the mirror image ``x -> -x``.

    Parameters
    ----------
    theta1, theta2 : float
        Proximal phalanx angle from the palm and distal joint angle [rad].
    g : Finger
        Any finger (:mod:`springgrasp.fingers`).
    linkage : bool
        Add the linkage's points where it closes.
    transmission : bool
        Add the spring and the tendon.

    Returns
    -------
    dict
        Point name -> ``array([x, y])`` (a polyline: ``array([[x, y], ...])``).
    """
    from ..kinematics import _linkage_of, _solve_linkage

    o1 = np.array([g.L0, 0.0])
    o2 = o1 + g.L1 * _e(theta1)
    pts = {"O1": o1, "O2": o2, "tip": o2 + g.L2 * _e(theta1 + theta2)}
    if linkage and g.linkage is not None:
        lk = _linkage_of(g)
        pose = _solve_linkage(np.asarray(theta1, float), np.asarray(theta2, float), lk, strict=False)
        if bool(pose.closes):
            m = o1 + lk.d * _e(lk.alpha)
            a = m + lk.a * _e(float(pose.phi1))
            pts.update(M=m, A=a, B=a + lk.b * _e(float(pose.phi2)))
            if transmission and g.spring_between_links:  # the spring between links a and b (Eq. 6)
                pts["spring"] = _coil(a, 0.25 * min(lk.a, lk.b), float(pose.phi1))
    if transmission and hasattr(g, "r1"):  # tendon over the pulleys (Eq. T2)
        n = _e(theta1 + np.pi / 2)  # the tendon on the inner (palm-facing) side of both pulleys
        pts.update({"pulley 1": _circle(o1, g.r1), "pulley 2": _circle(o2, g.r2), "T1": o1 + g.r1 * n,
                    "T2": o2 + g.r2 * n})
        # wrapped on the distal pulley up to where it is fixed to the distal phalanx
        pts["wrap"] = np.array([o2 + g.r2 * _e(theta1 + np.pi / 2 + s) for s in np.linspace(0.0, theta2, 20)])
    if transmission and not g.spring_between_links:  # torsion spring at the distal joint (Eq. T3)
        pts["spring"] = _coil(o2, 0.12 * g.L1, theta1)
    return pts


#: Looks of the gripper: the palm's line, the object's circle and the parts of
#: each finger (name, joint points joined, line properties), drawn in this
#: order; ``side_major``: all parts of the right finger before the left one's
#: (else each part for both fingers); ``object_first``: the object under the
#: fingers.  ``"figure"`` is :func:`springgrasp.plotting.draw_finger` and
#: ``draw_grasp``, ``"explorer"`` the explorers' gripper, ``"simulation"`` the
#: stored closings of :mod:`springgrasp.plotting.simulation`, ``"mechanism"`` any
#: finger with its transmission and spring
#: (:func:`springgrasp.plotting.draw_any_finger`).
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
    "mechanism": dict(
        palm=dict(color="k", lw=4, solid_capstyle="butt"),
        parts=(("phalanges", ("O1", "O2", "tip"), dict(color="k", lw=3, marker="o", ms=4)),
               ("linkage", ("O1", "M", "A", "B", "O2"), dict(color="tab:gray", lw=1.5)),
               ("tendon", ("T1", "T2"), dict(color="tab:gray", lw=1.5)),
               ("wrap", ("wrap",), dict(color="tab:gray", lw=1.5)),
               ("pulley 1", ("pulley 1",), dict(color="tab:blue", lw=1.2, zorder=1)),
               ("pulley 2", ("pulley 2",), dict(color="tab:blue", lw=1.2, zorder=1)),
               ("spring", ("spring",), dict(color="tab:red", lw=1.2))),
        side_major=True, object_first=False, obj=dict(fill=False, ec="tab:purple", lw=1.5)),
}


def _xy(points: dict | None, keys: tuple[str, ...], s: float):
    """The polyline through ``points[k]`` for ``k`` in ``keys``, mirrored by ``s``; None where a key is missing."""
    if points is None or any(k not in points for k in keys):
        return None
    P = np.vstack([np.atleast_2d(points[k]) for k in keys]) * np.array([s, 1.0])
    return P[:, 0], P[:, 1]


@dataclass(frozen=True, eq=False)
class GripperArtists:
    """The artists of the symmetric gripper (palm, both fingers, their
    transmission) and of the object, drawn once by :func:`draw_gripper_artists`
    and moved with :meth:`update`.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
        Where they are drawn.
    style : str
        Their look (a key of :data:`GRIPPER_STYLES`).
    palm : matplotlib.lines.Line2D
        From ``(-L0, 0)`` to ``(L0, 0)``.
    lines : dict
        ``(part name, side)`` -> Line2D through the part's joint points (side
        +1 right, -1 left; parts of :data:`GRIPPER_STYLES`).
    obj : matplotlib.patches.Circle or None
        The object.
    sides : tuple of float
        ``(1.0, -1.0)``, or ``(1.0,)`` for the right finger only.
    """

    ax: Any
    style: str
    palm: Any
    lines: dict
    obj: Any
    sides: tuple

    @property
    def artists(self) -> list:
        """Every artist, in the order drawn."""
        obj = [] if self.obj is None else [self.obj]
        fingers = [self.palm, *self.lines.values()]
        return obj + fingers if GRIPPER_STYLES[self.style]["object_first"] else fingers + obj

    def update(self, g: Finger, points: dict, obj: tuple[float, float] | None = None) -> None:
        """Move the artists to the joint points ``points`` (:func:`finger_points`)
        of the finger ``g`` and the object to ``obj = (y_obj, r_obj)`` [L]; a part
        the points lack (a linkage that does not close) is emptied."""
        self.palm.set_data([-g.L0, g.L0], [0.0, 0.0])
        for (name, s), line in self.lines.items():
            xy = _xy(points, _PART_KEYS[self.style][name], s)
            line.set_data(*(xy if xy is not None else ([], [])))
        if obj is not None and self.obj is not None:
            self.obj.set_center((0.0, obj[0]))
            self.obj.set_radius(obj[1])


_PART_KEYS = {style: {name: keys for name, keys, _ in st["parts"]} for style, st in GRIPPER_STYLES.items()}


def draw_gripper_artists(ax, style: str, g: Finger | None, points: dict | None = None, *, mirror: bool = True,
                         obj: tuple[float, float] | None = None, color: str | None = None) -> GripperArtists:
    """Draw the gripper in the look ``style`` (trusted input).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    style : {"figure", "explorer", "simulation", "mechanism"}
        Look (:data:`GRIPPER_STYLES`).
    g : Finger or None
        The finger (the palm's length; only with ``points``).
    points : dict, optional
        :func:`finger_points` to draw at once (the axes autoscale to them; a
        part they lack is not drawn); without it every part starts empty, to
        be moved with :meth:`GripperArtists.update`.
    mirror : bool
        Also the left finger.
    obj : (float, float), optional
        ``(y_obj, r_obj)`` [L] of the object, a circle on the symmetry line;
        None: no object.
    color : str, optional
        Colour of the palm and the black parts.

    Returns
    -------
    GripperArtists
    """
    from matplotlib.patches import Circle

    st = GRIPPER_STYLES[style]
    sides = (1.0, -1.0) if mirror else (1.0,)
    circle = None if obj is None else Circle((0.0, obj[0]), obj[1], **st["obj"])
    if circle is not None and st["object_first"]:
        ax.add_patch(circle)
    palm, = ax.plot(*(([-g.L0, g.L0], [0, 0]) if points is not None else ([], [])),
                    **dict(st["palm"], **({"color": color} if color else {})))
    order = ([(s, part) for s in sides for part in st["parts"]] if st["side_major"]
             else [(s, part) for part in st["parts"] for s in sides])
    lines = {}
    for s, (name, keys, kw) in order:
        if color and kw.get("color") == "k":
            kw = dict(kw, color=color)
        xy = _xy(points, keys, s)
        if points is not None and xy is None:
            continue  # a part the pose does not have (the linkage that does not close)
        lines[(name, s)], = ax.plot(*(xy if xy is not None else ([], [])), **kw)
    if circle is not None and not st["object_first"]:
        ax.add_patch(circle)
    return GripperArtists(ax, style, palm, lines, circle, sides)


@dataclass(frozen=True, eq=False)
class ForceArrows:
    """Arrows of contact forces on the object (Eq. 5), both fingers'.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
    arrows : tuple of matplotlib.text.Annotation
        Right finger's first, then the left's; unused ones hidden.
    """

    ax: Any
    arrows: tuple

    def update(self, forces: list, scale: float) -> None:
        """Show ``forces``, a list of ``(point, force)`` pairs of the right
        finger [L], [N m / L], and their mirror images, ``scale`` [L per N m / L]
        long per unit force."""
        k = 0
        for s in (1.0, -1.0):
            for base, vec in forces:
                mb = np.asarray(base) * np.array([s, 1.0])
                mv = np.asarray(vec) * np.array([s, 1.0]) * scale
                self.arrows[k].xy = tuple(mb + mv)
                self.arrows[k].set_position(tuple(mb))
                self.arrows[k].set_visible(True)
                k += 1
        for j in range(k, len(self.arrows)):
            self.arrows[j].set_visible(False)


def draw_force_arrows(ax, n: int = 4) -> ForceArrows:
    """``n`` hidden force arrows (:class:`ForceArrows`) on ``ax``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on.
    n : int, default 4
        Number of arrows (one per contact force drawn).

    Returns
    -------
    ForceArrows
    """
    return ForceArrows(ax, tuple(ax.annotate("", xy=(0, 0), xytext=(0, 0), visible=False,
                                             arrowprops=dict(arrowstyle="->", color="tab:red", lw=1.5))
                                 for _ in range(n)))


@dataclass(frozen=True, eq=False)
class GraspArtists:
    """The gripper holding the object with its contact forces
    (:func:`springgrasp.plotting.draw_grasp`, the explorers' gripper).

    Attributes
    ----------
    ax : matplotlib.axes.Axes
    gripper : GripperArtists or None
        None where the grasp cannot occur.
    forces : ForceArrows or None
    message : matplotlib.text.Text or None
        The reason the grasp cannot occur, in place of the drawing.
    """

    ax: Any
    gripper: GripperArtists | None
    forces: ForceArrows | None
    message: Any = None

    @property
    def artists(self) -> list:
        """Every artist, in the order drawn."""
        if self.gripper is None:
            return [self.message]
        return [*self.gripper.artists, *self.forces.arrows]

    def update(self, g: FingerGeometry, theta1: float, theta2: float, y_obj: float, r_obj: float, forces: list,
               scale: float = 0.5) -> None:
        """Move the gripper to the pose ``(theta1, theta2)`` [rad], the object
        to ``(0, y_obj)`` with radius ``r_obj`` [L] and the arrows to ``forces``
        (:meth:`ForceArrows.update`)."""
        self.gripper.update(g, finger_points(theta1, theta2, g), (y_obj, r_obj))
        self.forces.update(forces, scale)


#: Text labels for matplotlib's jshtml player buttons, which otherwise need Font Awesome from a CDN.
#: The player's buttons in glyphs of the Basic Latin and Geometric Shapes blocks, which
#: common fonts have (U+23E9-23EE, the media symbols, are missing from many).
_JSHTML_ICONS = {
    "fa fa-play fa-flip-horizontal": "&#9664;", "fa fa-fast-backward": "|&#9664;&#9664;",
    "fa fa-step-backward": "|&#9664;", "fa fa-fast-forward": "&#9654;&#9654;|",
    "fa fa-step-forward": "&#9654;|", "fa fa-pause": "&#9646;&#9646;",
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

"""Drawing of any finger (:mod:`springgrasp.fingers`): the phalanges, the transmission and the spring.

* the paper's finger: the a-b-c linkage, the spring between links a and b (Fig. 1);
* the four-bar finger: the same links with ``d = 0``, the torsion spring at the distal joint;
* the tendon finger: the pulleys of radii ``r1``, ``r2`` at the joints, the tendon and the
  torsion spring at the distal joint.

Returns the artists, so a caller (an explorer) can update them.  Units: lengths [L], angles [rad].
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import real_scalar
from .geometry import Finger, FingerGeometry, load_geometry

__all__ = ["draw_any_finger"]


def _e(angle: float) -> np.ndarray:
    return np.array([np.cos(angle), np.sin(angle)])


def _coil(centre: np.ndarray, radius: float, start: float, turns: float = 1.5, n: int = 60) -> np.ndarray:
    """Points of a flat spiral (the symbol of a torsion spring) about ``centre``."""
    t = np.linspace(0.0, 2 * np.pi * turns, n)
    r = radius * (0.35 + 0.65 * t / t[-1])
    return centre + np.stack([r * np.cos(start + t), r * np.sin(start + t)], -1)


def _points(g: Finger, theta1: float, theta2: float) -> dict[str, Any]:
    """Joint points, transmission and spring of one finger (right-hand side, O1 at ``(L0, 0)``)."""
    from .kinematics import _linkage_of, _solve_linkage

    o1 = np.array([g.L0, 0.0])
    o2 = o1 + g.L1 * _e(theta1)
    tip = o2 + g.L2 * _e(theta1 + theta2)
    out: dict[str, Any] = {"phalanges": np.array([o1, o2, tip]), "lines": [], "circles": [], "spring": None}
    if isinstance(g, FingerGeometry) or hasattr(g, "linkage"):
        lk = _linkage_of(g)
        pose = _solve_linkage(np.asarray(theta1, float), np.asarray(theta2, float), lk, strict=False)
        if bool(pose.closes):
            m = o1 + lk.d * _e(lk.alpha)
            a = m + lk.a * _e(float(pose.phi1))
            b = a + lk.b * _e(float(pose.phi2))
            out["lines"].append(np.array([o1, m, a, b, o2]))
            if isinstance(g, FingerGeometry):  # the spring between links a and b (Eq. 6)
                out["spring"] = _coil(a, 0.25 * min(lk.a, lk.b), float(pose.phi1))
    if hasattr(g, "r1"):  # tendon over the pulleys (Eq. T2)
        out["circles"] += [(o1, g.r1), (o2, g.r2)]
        n = _e(theta1 + np.pi / 2)  # the tendon on the inner (palm-facing) side of both pulleys
        out["lines"].append(np.vstack([o1 + g.r1 * n, o2 + g.r2 * n]))
        # wrapped on the distal pulley up to where it is fixed to the distal phalanx
        out["lines"].append(np.array([o2 + g.r2 * _e(theta1 + np.pi / 2 + s) for s in np.linspace(0.0, theta2, 20)]))
    if out["spring"] is None and not isinstance(g, FingerGeometry):  # torsion spring at the distal joint (Eq. T3)
        out["spring"] = _coil(o2, 0.12 * g.L1, theta1)
    return out


def draw_any_finger(
    theta1: float,
    theta2: float,
    geometry: Finger | None = None,
    *,
    ax=None,
    mirror: bool = True,
    color: str = "k",
) -> dict[str, Any]:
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
    dict
        ``ax`` and the artists: ``palm``, ``phalanges``, ``transmission``, ``pulleys``, ``spring``
        (lists of matplotlib artists, one entry per drawn finger).
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    g = load_geometry(geometry)
    theta1 = real_scalar("theta1", theta1)
    theta2 = real_scalar("theta2", theta2)
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 5))
    P = _points(g, theta1, theta2)
    art: dict[str, Any] = {"ax": ax, "phalanges": [], "transmission": [], "pulleys": [], "spring": []}
    (art["palm"],) = ax.plot([-g.L0, g.L0], [0, 0], color=color, lw=4, solid_capstyle="butt")
    for s in ((1.0, -1.0) if mirror else (1.0,)):
        flip = np.array([s, 1.0])
        (ph,) = ax.plot(*(P["phalanges"] * flip).T, color=color, lw=3, marker="o", ms=4)
        art["phalanges"].append(ph)
        for line in P["lines"]:
            (ln,) = ax.plot(*(line * flip).T, color="tab:gray", lw=1.5)
            art["transmission"].append(ln)
        for centre, radius in P["circles"]:
            c = Circle(tuple(centre * flip), radius, fill=False, color="tab:blue", lw=1.2)
            ax.add_patch(c)
            art["pulleys"].append(c)
        if P["spring"] is not None:
            (sp,) = ax.plot(*(P["spring"] * flip).T, color="tab:red", lw=1.2)
            art["spring"].append(sp)
    ax.set_aspect("equal")
    ax.set_xlabel("x [L]")
    ax.set_ylabel("y [L]")
    return art

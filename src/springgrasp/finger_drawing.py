"""Drawing of any finger (:mod:`springgrasp.fingers`): the phalanges, the transmission and the spring.

* the paper's finger: the a-b-c linkage, the spring between links a and b (Fig. 1);
* the four-bar finger: the same links with ``d = 0``, the torsion spring at the distal joint;
* the tendon finger: the pulleys of radii ``r1``, ``r2`` at the joints, the tendon and the
  torsion spring at the distal joint.

Returns the artists (:class:`springgrasp.drawing.GripperArtists`), so a caller (an explorer) can
move them.  Units: lengths [L], angles [rad].
"""
from __future__ import annotations

from ._validation import real_scalar
from .drawing import GripperArtists, draw_gripper_artists, finger_points
from .drawing import axes as _axes
from .geometry import Finger, load_geometry

__all__ = ["draw_any_finger"]


def draw_any_finger(
    theta1: float,
    theta2: float,
    geometry: Finger | None = None,
    *,
    ax=None,
    mirror: bool = True,
    color: str = "k",
) -> GripperArtists:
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
    springgrasp.drawing.GripperArtists
        ``ax`` and the artists: the palm, and per drawn finger (``side`` +1
        right, -1 left) ``lines[("phalanges", side)]`` (O1, O2, tip), the
        transmission (``"linkage"``; a tendon finger's ``"tendon"``, ``"wrap"``,
        ``"pulley 1"``, ``"pulley 2"``) and ``lines[("spring", side)]``; move
        them with its ``update`` and ``finger_points(..., transmission=True)``
        (:func:`springgrasp.drawing.finger_points`).
    """
    g = load_geometry(geometry)
    theta1 = real_scalar("theta1", theta1)
    theta2 = real_scalar("theta2", theta2)
    ax = _axes(ax, figsize=(5, 5))
    art = draw_gripper_artists(ax, "mechanism", g, finger_points(theta1, theta2, g, transmission=True), mirror=mirror, color=color)
    ax.set_aspect("equal")
    ax.set_xlabel("x [L]")
    ax.set_ylabel("y [L]")
    return art


"""Drawing of any finger (:mod:`springgrasp.fingers`): the phalanges, the transmission and the spring.

* the paper's finger: the a-b-c linkage, the spring between links a and b (Fig. 1);
* the four-bar finger: the same links with ``d = 0``, the torsion spring at the distal joint;
* the tendon finger: the pulleys of radii ``r1``, ``r2`` at the joints, the tendon and the
  torsion spring at the distal joint.

Returns the artists (:class:`springgrasp.drawing.GripperArtists`), so a caller (an explorer) can
move them.  Units: lengths [L], angles [rad].
"""
from __future__ import annotations

from .drawing import GripperArtists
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
    from .plotting import _gripper_figure

    return _gripper_figure("mechanism", theta1, theta2, load_geometry(geometry), ax, mirror, color, transmission=True)


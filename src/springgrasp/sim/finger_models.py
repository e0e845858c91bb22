"""MJCF parts of the fingers other than the paper's (:mod:`springgrasp.fingers`), for
:func:`springgrasp.sim.model.build_mjcf`.

* four-bar finger: the paper's bodies and loop closure (:mod:`springgrasp.sim.model`) for its
  linkage (``d = 0``), with no stiffness on the hinge between links a and b and the spring on the
  distal hinge instead: ``stiffness = K``, ``springref = theta2_rest`` (Eq. T3);
* tendon finger: the two phalanges only, a fixed tendon ``r1 theta1 + r2 theta2`` (MuJoCo's
  ``<fixed>`` tendon) driven by a motor of gear ``1 / r1`` (control ``Ta``: tension ``Ta / r1``,
  joint torques ``Ta`` and ``Ta r2 / r1``, Eq. T2), the spring on the distal hinge.

Units: lengths [L], angles [rad], ``K`` [N m/rad].
"""
from __future__ import annotations

from typing import Any

from .._docstrings import with_parameters

__all__ = ["spring_joint", "has_linkage"]


@with_parameters
def has_linkage(geometry: Any) -> bool:
    """Whether the finger's model has the a-b-c bodies (the paper's and the four-bar finger).

    Parameters
    ----------
    <<finger>>

    Returns
    -------
    bool
    """
    return geometry.linkage is not None


@with_parameters
def spring_joint(geometry: Any) -> str:
    """Name (without the side prefix) of the hinge that carries the spring: ``"gamma"`` for the
    paper's finger, ``"theta2"`` for a spring at the distal joint.

    Parameters
    ----------
    <<finger>>

    Returns
    -------
    str
    """
    return "gamma" if geometry.spring_between_links else "theta2"


def _f(x: float) -> str:
    return f"{x:.10g}"  # as springgrasp.sim.model writes numbers


def _joint_spring(xml: str, side: str, K: float, rest: float) -> str:
    tag = f'<joint name="{side}_theta2" type="hinge"'
    if xml.count(tag) != 1:  # pragma: no cover - the paper's body layout changed
        raise RuntimeError(f"the distal hinge {side}_theta2 is not unique in the finger's MJCF")
    return xml.replace(tag, f'{tag} stiffness="{_f(K)}" springref="{_f(rest)}"')


def _phalanges_xml(side: str, g: Any, p: Any, th2_range: tuple[float, float], *, distal_joint: str = "",
                   distal_extra: str = "") -> str:
    """The proximal and distal phalanx of one finger (bodies, hinges, boxes): ``distal_joint`` adds
    attributes to the distal hinge, ``distal_extra`` elements to the distal body."""
    t = p.thickness
    depth = 0.5
    damp = _f(p.damping)
    s = side
    return f"""
      <body name="{s}_prox" pos="0 0 0">
        <joint name="{s}_theta1" type="hinge" axis="0 0 1" damping="{damp}" range="-3.1 3.1"/>
        <geom name="{s}_prox_geom" type="box" pos="{_f(g.L1 / 2)} {_f(-t / 2)} 0" size="{_f(g.L1 / 2)} {_f(t / 2)} {depth}" class="finger"/>
        <body name="{s}_dist" pos="{_f(g.L1)} 0 0">
          <joint name="{s}_theta2" type="hinge" axis="0 0 1" damping="{damp}" range="{_f(th2_range[0])} {_f(th2_range[1])}"{distal_joint}/>
          <geom name="{s}_dist_geom" type="box" pos="{_f(g.L2 / 2)} {_f(-t / 2)} 0" size="{_f(g.L2 / 2)} {_f(t / 2)} {depth}" class="finger"/>{distal_extra}
        </body>
      </body>"""


def _tendon_bodies(side: str, g: Any, K: float, p: Any, th2_range: tuple[float, float]) -> str:
    return _phalanges_xml(side, g, p, th2_range, distal_joint=f' stiffness="{_f(K)}" springref="{_f(g.theta2_rest)}"')


def _finger_parts(side: str, geometry: Any, K: float, params: Any, th2_range: tuple[float, float],
                  linkage_xml: Any) -> dict[str, str]:
    """The MJCF of one finger: its bodies, loop closure, tendon and actuator (trusted input).

    Parameters
    ----------
    side : {"R", "L"}
        Prefix of the names.
    geometry : Finger
        Any finger.
    K : float
        Spring stiffness [N m/rad].
    params : SimParams
        Numerical settings.
    th2_range : (float, float)
        Limits of the distal joint [rad].
    linkage_xml : callable
        The bodies of the paper's finger, ``linkage_xml(side, geometry, K, params, th2_range)``
        (:mod:`springgrasp.sim.model`).

    Returns
    -------
    dict of str to str
        ``bodies``, ``equality``, ``tendon``, ``actuator`` (MJCF fragments; empty where the finger has none).
    """
    s = side
    if geometry.spring_between_links:
        return {"bodies": linkage_xml(s, geometry, K, params, th2_range),
                "equality": f'<connect name="{s}_loop" site1="{s}_Bb" site2="{s}_Bc"/>',
                "tendon": "", "actuator": f'<motor name="{s}_motor" joint="{s}_phi1" gear="1"/>'}
    if has_linkage(geometry):  # the four-bar finger (Eq. T3)
        parts = _finger_parts(s, geometry.linkage, 0.0, params, th2_range, linkage_xml)
        parts["bodies"] = _joint_spring(parts["bodies"], s, K, geometry.theta2_rest)
        return parts
    # the tendon finger (Eq. T2)
    return {"bodies": _tendon_bodies(s, geometry, K, params, th2_range), "equality": "",
            "tendon": (f'<fixed name="{s}_tendon"><joint joint="{s}_theta1" coef="{_f(geometry.r1)}"/>'
                       f'<joint joint="{s}_theta2" coef="{_f(geometry.r2)}"/></fixed>'),
            "actuator": f'<motor name="{s}_motor" tendon="{s}_tendon" gear="{_f(1.0 / geometry.r1)}"/>'}

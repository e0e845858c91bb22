"""MJCF model of the symmetric two-finger gripper of Fig. 1 (planar, in MuJoCo).

Everything moves in the x-y plane of MuJoCo's world (the palm frame of
:mod:`springgrasp.geometry`): x along the palm away from the symmetry line, y
out of the palm towards the object; every hinge turns about z.

Bodies of the right finger (the left finger is the same subtree mirrored
about the symmetry line by a 180 deg rotation about y, so that the same
positive joint coordinate closes both fingers):

* ``R_prox`` -- proximal phalanx, hinge ``R_theta1`` at O1 = (L0, 0); its
  coordinate is ``theta1`` (angle from +x).
* ``R_dist`` -- distal phalanx, child of ``R_prox`` at O2 = (L1, 0) in the
  phalanx frame, hinge ``R_theta2`` (coordinate ``theta2``).  It carries link
  c as a rigid arm ending at ``B = c (cos psi, psi_sign sin psi)`` in the
  distal frame, i.e. ``phi3 = theta1 + theta2 + psi_sign psi - pi``.
* ``R_a`` -- motor link a, hinge ``R_phi1`` at M = O1 + d e^{i alpha}
  (coordinate ``phi1``), driven by a torque actuator ``R_motor`` (``Ta``).
* ``R_b`` -- link b, child of ``R_a`` at A, hinge ``R_gamma`` whose
  coordinate is ``q = phi2 - phi1``.  The spring is the joint stiffness ``K`` of
  this hinge with ``springref = gamma_sign (gamma0 - gamma_offset)``, so that
  the potential ``K (q - springref)^2 / 2`` equals ``K (gamma - gamma0)^2 / 2``
  for ``gamma = gamma_sign q + gamma_offset`` (Eq. 6, the convention of
  :mod:`springgrasp.geometry`).
* The loop a-b-c is closed by an equality ``connect`` between the end of
  link b (site ``R_Bb``) and the end of link c (site ``R_Bc``).
* The distal joint has a stop at ``theta2 = 0`` (:func:`theta2_limits`); the
  paper mentions joint limits but gives none.

The phalanges are thin boxes whose *inner* face (the object side, the left
of the phalanx direction) lies exactly on the line through the joints, so the
contact points of the simulation have the meaning of ``p1`` and ``p2`` of the
paper.  The palm is a box whose top face is the line y = 0, ``|x| <= L0``.  Only
object-phalanx and object-palm contacts are simulated (the links and the two
fingers never collide).  The object is a cylinder (axis z) of radius
``r_obj`` on the symmetry line, free to slide along y and to roll about z
(optionally also to slide along x), or fixed in space (``fixed_object``).
Gravity is off (the paper balances forces without weight).  The four-bar and the tendon
finger (:mod:`springgrasp.fingers`) are built by :mod:`springgrasp.sim.finger_models`.  Contacts use
elliptic friction cones with ``impratio`` 10; MuJoCo's stiff frictional
contacts chatter (the normal force switches on and off with a period of
about four steps), so :mod:`springgrasp.sim.run` averages contact forces
over many samples.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, asdict, replace
from typing import Any

from .._docstrings import with_parameters
from .._validation import choice_arg, int_arg, range_arg, real_array, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry

__all__ = ["SimParams", "LOADS", "ENGINES", "build_mjcf", "spring_reference", "theta2_limits"]

#: Load protocols of :class:`SimParams` (``load``).
LOADS = ("ramp", "ta_ramp", "step")
#: Physics engines of :class:`SimParams` (``engine``).
ENGINES = ("mujoco", "pymunk")
#: Fields of :class:`SimParams` that :meth:`SimParams.to_dict` leaves out at these defaults.
LATER_FIELDS = {"load": "ramp", "engine": "mujoco"}


@dataclass(frozen=True)
class SimParams:
    """Numerical and physical settings of a simulation (all validated).

    Parameters
    ----------
    timestep : float
        Integration time step [s].  Default 2e-3.
    substeps : int
        Steps between two updates of the load ramp and two samples of the
        contact forces (odd, so that the period-4 chatter of MuJoCo's stiff
        frictional contacts is not aliased).  Default 5.
    damping : float
        Viscous damping ``c`` of every finger joint [N m s / rad] (and of the
        object's slides, per unit length).  It makes the closing quasi-static
        and does not change an equilibrium (it vanishes at rest).  It sets the
        time unit of the closing, ``tau = c / Ta`` [s]: a torque imbalance of
        order ``Ta`` moves a joint by about 1 rad per ``tau``.  Default 1.
    ramp : float
        Duration of the load ramp in units of ``tau``: the motor torque *and*
        the spring stiffness rise together as ``s(t) = min(1, t / (ramp tau))``,
        so the ratio ``K / Ta`` (the only combination the statics depend on)
        is constant during the closing.  The closing rate is ``1 / ramp``.
        Default 2.
    hold : float
        Time after the ramp, in units of ``tau``, during which the final
        state must settle.  Default 20 (slow frictional creep of a pinched object needs it).
    lost : float
        The run ends as an ejection once, at full load (after the ramp), no
        contact has carried force for this long (units of ``tau``; a free
        finger turns about 1 rad per ``tau``).  Contact lost during the ramp
        is not an ejection: the finger may be reconfiguring (the distal
        phalanx swinging onto its stop) and touch again.  Default 3.
    settle_speed : float
        The run ends early, after the ramp, once every joint speed is below
        ``settle_speed / tau`` for ``settle_window tau``.  Default 1e-3.
    settle_window : float
        See ``settle_speed`` (units of ``tau``).  Default 0.5: a frictional
        contact can stick for a moment before it slips again.
    decide : float
        If > 0, the run also ends after the ramp once the outcome has been
        decided: the set of contacts carrying force and whether the distal
        joint rests on a stop have not changed for ``decide tau``, and every
        joint speed is below ``10 settle_speed / tau``.  Default 0 (off: run
        until settled, ``hold`` or ``lost``).  The end state is then a few
        settle speeds from rest; :mod:`springgrasp.sim.area_campaign` checks on a
        sample that the outcomes do not change.
    thickness : float
        Thickness of the phalanx and palm boxes [length].  Default 0.08.
    density : float
        Density of the phalanges and links [mass / length^3].  Default 1
        (phalanges of mass 0.12 and 0.16).
    object_mass : float
        Mass of the object.  Default 0.1, so that its inertia, like the
        fingers', is negligible against the damping (``m / c << tau``).
    contact_timeconst : float
        ``solref`` time constant of contacts and of the loop closure [s].
        Default 0.005 (at least twice the largest time step used).
    impratio : float
        MuJoCo's friction-to-normal impedance ratio (larger = less creep of
        sticking contacts).  Default 10.
    object_shape : {"cylinder", "sphere"}
        Geometric primitive of the object.  Both have the same planar cross
        section; the sphere uses MuJoCo's exact sphere-box collider.
        Default "cylinder".
    object_free_x : bool
        Let the object also slide along x (breaks the enforced symmetry).
        Default False.
    fixed_object : bool
        Hold the object fixed in space (the assumption behind Eq. 18 that the
        contact location is fixed); only the right finger is built.  Default
        False.
    load : {"ramp", "ta_ramp", "step"}
        Load protocol.  ``"ramp"``: motor torque and spring stiffness rise
        together over ``ramp tau`` (``K / Ta`` constant); ``"ta_ramp"``: the
        spring is at its full stiffness from the start and only the motor
        torque is ramped; ``"step"``: both at full value from the start
        (the hold then starts at once).  Default "ramp".
    engine : {"mujoco", "pymunk"}
        Physics engine of the closing: MuJoCo (soft convex contacts, the
        linkage as bodies with an equality constraint; this module) or pymunk
        (2-D rigid bodies, hard contacts, an impulse solver, the linkage closed
        by a pivot joint; :mod:`springgrasp.sim.pymunk_gripper`, every finger
        of :mod:`springgrasp.fingers`).  ``impratio`` is MuJoCo's only; ``contact_timeconst`` is
        also the time constant with which pymunk corrects joint drift and
        contact overlap.  Default "mujoco".
    """

    timestep: float = 2e-3
    substeps: int = 5
    damping: float = 1.0
    ramp: float = 2.0
    hold: float = 20.0
    lost: float = 3.0
    settle_speed: float = 1e-3
    settle_window: float = 0.5
    decide: float = 0.0
    thickness: float = 0.08
    density: float = 1.0
    object_mass: float = 0.1
    contact_timeconst: float = 0.005
    impratio: float = 10.0
    object_shape: str = "cylinder"
    object_free_x: bool = False
    fixed_object: bool = False
    load: str = "ramp"
    engine: str = "mujoco"

    def __post_init__(self) -> None:
        for name in ("timestep", "damping", "ramp", "settle_speed", "settle_window", "lost", "thickness", "density", "object_mass",
                     "contact_timeconst", "impratio"):
            object.__setattr__(self, name, real_scalar(name, getattr(self, name), positive=True))
        for name in ("hold", "decide"):
            object.__setattr__(self, name, real_scalar(name, getattr(self, name), nonnegative=True))
        object.__setattr__(self, "substeps", int_arg("substeps", self.substeps, 1))
        choice_arg("object_shape", self.object_shape, ("cylinder", "sphere"))
        choice_arg("load", self.load, LOADS)
        choice_arg("engine", self.engine, ENGINES)
        for name in ("object_free_x", "fixed_object"):
            if not isinstance(getattr(self, name), bool):
                raise InvalidParameterError(name, f"must be True or False, got {getattr(self, name)!r}")
        if self.contact_timeconst < 2 * self.timestep:
            raise InvalidParameterError(
                "contact_timeconst", f"must be >= 2 * timestep = {2 * self.timestep:g} s, got {self.contact_timeconst:g}")

    def replace(self, **changes: Any) -> "SimParams":
        """Copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """The fields as a JSON-serialisable dict.

        The fields added after the stored campaigns were written (:data:`LATER_FIELDS`)
        are left out at their default, so a stored header still describes the
        settings it was run with."""
        d = asdict(self)
        for name, default in LATER_FIELDS.items():
            if d[name] == default:
                del d[name]
        return d


@with_parameters
def spring_reference(geometry: FingerGeometry | None = None) -> float:
    """``springref`` of the spring hinge ``q = phi2 - phi1`` [rad]:
    ``gamma_sign * (gamma0 - gamma_offset)`` (see the module docstring).

    Parameters
    ----------
    <<geometry>>

    Returns
    -------
    float
    """
    g = load_geometry(geometry)
    if not g.spring_between_links:
        return g.theta2_rest
    return g.gamma_sign * (g.gamma0 - g.gamma_offset)


def theta2_limits(geometry: FingerGeometry | None = None, *, lower: float = 0.0) -> tuple[float, float]:
    """Limits of the distal joint used by the model [rad].

    The lower limit is a mechanical stop at ``lower`` (default 0: the distal
    phalanx cannot bend backwards past straight; the paper mentions joint
    limits without values), raised if the a-b-c linkage cannot close there.
    The upper limit is 2 deg inside the end of the closing interval of the
    linkage, at most 178 deg.

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    lower : float
        Mechanical stop of the distal joint [rad].  Default 0.

    Returns
    -------
    (float, float)
        ``(low, high)`` [rad].

    Raises
    ------
    InvalidParameterError
        If the linkage closes at no ``theta2``.
    """
    import numpy as np

    from ..kinematics import solve_linkage

    from .finger_models import has_linkage

    g = load_geometry(geometry)
    lower = real_scalar("lower", lower)
    if not has_linkage(g):  # a tendon finger: regular at every pose
        return lower, math.radians(178.0)
    th = np.linspace(-math.pi, math.pi, 3601)
    ok = solve_linkage(0.0, th, g, strict=False).closes
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        raise InvalidParameterError("geometry", "the a-b-c linkage closes at no theta2")
    runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
    run = max(runs, key=len)
    margin = math.radians(2.0)
    lo = max(float(th[run[0]]) + margin, lower)
    hi = min(float(th[run[-1]]) - margin, math.radians(178.0))
    return lo, hi


def _f(x: float) -> str:
    return f"{x:.10g}"


def _finger_xml(side: str, g: FingerGeometry, K: float, p: SimParams, th2_range: tuple[float, float]) -> str:
    from .finger_models import _phalanges_xml

    t = p.thickness
    c_b = (g.c * math.cos(g.psi), g.psi_sign * g.c * math.sin(g.psi))
    m = (g.d * math.cos(g.alpha), g.d * math.sin(g.alpha))
    ref = spring_reference(g)
    damp = _f(p.damping)
    s = side
    link_c = f"""
          <geom name="{s}_c_geom" type="capsule" fromto="0 0 0 {_f(c_b[0])} {_f(c_b[1])} 0" size="{_f(t / 4)}" class="link"/>
          <site name="{s}_Bc" pos="{_f(c_b[0])} {_f(c_b[1])} 0"/>"""
    return _phalanges_xml(s, g, p, th2_range, distal_extra=link_c) + f"""
      <body name="{s}_a" pos="{_f(m[0])} {_f(m[1])} 0">
        <joint name="{s}_phi1" type="hinge" axis="0 0 1" damping="{damp}"/>
        <geom name="{s}_a_geom" type="capsule" fromto="0 0 0 {_f(g.a)} 0 0" size="{_f(t / 4)}" class="link"/>
        <body name="{s}_b" pos="{_f(g.a)} 0 0">
          <joint name="{s}_gamma" type="hinge" axis="0 0 1" damping="{damp}" stiffness="{_f(K)}" springref="{_f(ref)}"/>
          <geom name="{s}_b_geom" type="capsule" fromto="0 0 0 {_f(g.b)} 0 0" size="{_f(t / 4)}" class="link"/>
          <site name="{s}_Bb" pos="{_f(g.b)} 0 0"/>
        </body>
      </body>"""


def build_mjcf(
    geometry: FingerGeometry | None = None,
    *,
    K: float,
    mu: float,
    r_obj: float,
    params: SimParams | None = None,
    object_pos: tuple[float, float] = (0.0, 0.0),
    theta2_range: tuple[float, float] | None = None,
) -> str:
    """MJCF text of the gripper (see the module docstring for its structure).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    K : float
        Spring stiffness [N m / rad], >= 0.
    mu : float
        Coulomb friction coefficient of phalanges, palm and object, >= 0.
    r_obj : float
        Object radius [length], > 0.
    params : SimParams, optional
        Numerical settings; default ``SimParams()``.
    object_pos : (float, float)
        Position of the object's centre (x, y) when it is fixed in space
        (``params.fixed_object``); for a free object its joints start at 0 and
        the position is set through ``qpos``.
    theta2_range : (float, float), optional
        Limits of the distal joint [rad]; default :func:`theta2_limits`.

    Returns
    -------
    str
        The MJCF document.  The motor torque enters as ``ctrl`` of the
        actuators ``R_motor`` (and ``L_motor``) [N m].

    Raises
    ------
    InvalidParameterError
        On a negative ``K`` or ``mu``, a non-positive ``r_obj`` or a bad
        ``params``.
    """
    g = load_geometry(geometry)
    K = real_scalar("K", K, nonnegative=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    object_pos = real_array("object_pos", object_pos)
    if object_pos.shape != (2,):
        raise InvalidParameterError("object_pos", "must be two numbers X Y")
    if theta2_range is not None:
        theta2_range = range_arg("theta2_range", theta2_range)
    p = SimParams() if params is None else params
    if not isinstance(p, SimParams):
        raise InvalidParameterError("params", f"must be a SimParams, got {type(p).__name__}")
    th2 = theta2_limits(g) if theta2_range is None else (float(theta2_range[0]), float(theta2_range[1]))
    if not th2[0] < th2[1]:
        raise InvalidParameterError("theta2_range", f"must be (low, high) with low < high, got {theta2_range!r}")
    t = p.thickness
    tc = _f(p.contact_timeconst)
    fric = f"{_f(mu)} 0 0"
    shape = "cylinder" if p.object_shape == "cylinder" else "sphere"
    osize = f"{_f(r_obj)} 0.5" if shape == "cylinder" else _f(r_obj)
    if p.fixed_object:
        obj = (f'<body name="object" pos="{_f(object_pos[0])} {_f(object_pos[1])} 0">'
               f'<geom name="object_geom" type="{shape}" size="{osize}" class="object"/></body>')
    else:
        xj = f'<joint name="obj_x" type="slide" axis="1 0 0" damping="{_f(p.damping)}"/>' if p.object_free_x else ""
        obj = (f'<body name="object" pos="0 0 0">{xj}'
               f'<joint name="obj_y" type="slide" axis="0 1 0" damping="{_f(p.damping)}"/>'
               f'<joint name="obj_rot" type="hinge" axis="0 0 1" damping="{_f(0.1 * p.damping)}"/>'
               f'<geom name="object_geom" type="{shape}" size="{osize}" class="object"/></body>')
    from .finger_models import _finger_parts  # the paper's finger, the four-bar or the tendon finger

    R = _finger_parts("R", g, K, p, th2, _finger_xml)
    L = ({"bodies": "", "equality": "", "tendon": "", "actuator": ""} if p.fixed_object
         else _finger_parts("L", g, K, p, th2, _finger_xml))
    left = "" if p.fixed_object else (
        f'<body name="L_base" pos="{_f(-g.L0)} 0 0" quat="0 0 1 0">{L["bodies"]}\n    </body>')
    left_eq = L["equality"]
    left_act = L["actuator"]
    tendons = f'\n  <tendon>\n    {R["tendon"]}\n    {L["tendon"]}\n  </tendon>' if R["tendon"] else ""
    palm = "" if p.fixed_object else (
        f'<geom name="palm" type="box" pos="0 {_f(-t / 2)} 0" size="{_f(g.L0)} {_f(t / 2)} 0.5" class="finger"/>')
    return f"""<mujoco model="springgrasp_gripper">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_f(p.timestep)}" gravity="0 0 0" integrator="implicitfast" cone="elliptic" impratio="{_f(p.impratio)}"/>
  <default>
    <geom density="{_f(p.density)}" friction="{fric}" solref="{tc} 1" solimp="0.95 0.99 0.001" condim="3"/>
    <equality solref="{tc} 1" solimp="0.95 0.99 0.001"/>
    <default class="finger"><geom contype="2" conaffinity="1" rgba="0.3 0.5 0.8 1"/></default>
    <default class="link"><geom contype="0" conaffinity="0" rgba="0.8 0.5 0.2 1"/></default>
    <default class="object"><geom contype="1" conaffinity="2" rgba="0.8 0.2 0.2 1" mass="{_f(p.object_mass)}"/></default>
  </default>
  <worldbody>
    {palm}
    <body name="R_base" pos="{_f(g.L0)} 0 0">{R["bodies"]}
    </body>
    {left}
    {obj}
  </worldbody>
  <equality>
    {R["equality"]}
    {left_eq}
  </equality>{tendons}
  <actuator>
    {R["actuator"]}
    {left_act}
  </actuator>
</mujoco>
"""

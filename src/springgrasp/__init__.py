"""springgrasp: the model of Cui, Yan, Hu and Chu, *A metric to design spring
stiffness of underactuated fingers for stable grasp*, as a tested library.

The public API, by the paper's concepts:

* geometry: :class:`FingerGeometry`, :data:`TABLE1` (Table 1 + documented
  defaults for what the paper leaves unstated), :func:`load_geometry`;
* other fingers (any transmission, the same metric): :class:`Finger`,
  :class:`FourBarFinger`, :class:`TendonFinger`, :class:`NumericFinger`
  (:mod:`springgrasp.fingers`);
* kinematics (Eqs. 3-4): :func:`solve_linkage`, :func:`j2_entries`;
* statics (Eqs. 1-14): :func:`friction_lever`, :func:`c_f1`, :func:`c_f2`,
  :func:`contact_forces`, :func:`joint_torques`, :func:`stiffness_for_ratio`,
  :func:`finger_statics`;
* grasp types (Eqs. 19-32): :func:`object_size_limits`, :func:`grasp_feasibility`;
* R bounds (Eqs. 33-62): :func:`r_bounds`;
* stiffness ranges (Section 4.1): :func:`k_ranges`;
* the 3-point grasp with the object on the palm (friction inside the cone, the palm
  reaction; beyond the paper): :func:`springgrasp.palm.palm_grasps`, and what a
  designed spring will do (:mod:`springgrasp.outlook`);
* equilibrium, stability regions and design (Sections 4.2, 5): the modules
  :mod:`springgrasp.equilibrium`, :mod:`springgrasp.stability`,
  :mod:`springgrasp.design`;
* replication of Section 5 (the paper's values, the convention search, the
  fits and the report): :mod:`springgrasp.replication`;
* the simulated gripper: :mod:`springgrasp.sim`; command line: :mod:`springgrasp.cli`.

Above the model, and never imported by it: the figures (:mod:`springgrasp.plotting`),
the notebook explorers (:mod:`springgrasp.widgets`) and the book's tables and quoted
numbers (:mod:`springgrasp.book`).

Units
-----
Lengths are in any consistent unit L: Table 1 is given in it, and the paper's
numbers are in that unit.  Angles are in rad (degrees only where a name ends
in ``_deg``).  The motor torque ``Ta``, the spring torque ``Tk`` and the joint
torques ``T1``, ``T2`` are in [N m]; the stiffness ``K`` in [N m/rad] and the
ratio ``K_over_Ta = K / Ta`` in [1/rad]; the contact forces ``F1``, ``F2`` in
[N m / L] (newtons when L is the metre); areas of the grasp-state plane in
[rad] (``theta2`` [rad] times ``p2 / L2`` [1]).  Docstrings write lengths as
``[L]``.

Invalid input raises :class:`InvalidParameterError` (a :class:`ValueError`)
naming the parameter, with the same message for the same fault at every
public function.
"""
from .errors import InvalidParameterError, LinkageError
from .geometry import TABLE1, Finger, FingerGeometry, load_geometry
from .fingers import FourBarFinger, NumericFinger, TendonFinger
from .grasptypes import grasp_feasibility, object_size_limits
from .kinematics import j2_entries, solve_linkage
from .rbounds import r_bounds
from .statics import c_f1, c_f2, contact_forces, finger_statics, friction_lever, joint_torques, stiffness_for_ratio
from .stiffness import k_ranges

__all__ = [
    "InvalidParameterError",
    "LinkageError",
    "Finger",
    "FingerGeometry",
    "FourBarFinger",
    "TendonFinger",
    "NumericFinger",
    "TABLE1",
    "load_geometry",
    "solve_linkage",
    "j2_entries",
    "friction_lever",
    "c_f1",
    "c_f2",
    "contact_forces",
    "joint_torques",
    "stiffness_for_ratio",
    "finger_statics",
    "object_size_limits",
    "grasp_feasibility",
    "r_bounds",
    "k_ranges",
]
__version__ = "0.1.0"

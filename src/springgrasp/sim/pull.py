"""Simulated pull-out of a grasp: the gripper of :mod:`springgrasp.sim.model` holding the object,
the object pulled slowly along the symmetry line by a stiff position servo, the motor torque
constant; the twin of the analytic pull-out curve (:mod:`springgrasp.hold`).

The gripper starts at the analytic curve's first state (its pose and the object's height), at full
motor torque and stiffness, the servo holding the object there while the fingers settle; then
the servo's set point moves at the constant speed ``speed`` (in L per ``tau = damping / Ta``).
The pull force is the servo's force less the object's own viscous damping, averaged over windows
of ``window`` tau (MuJoCo's stiff frictional contacts chatter); the grasp of each window is read
off the contacts that carry force, as in :func:`springgrasp.sim.run.simulate`.  The run ends
once no contact has carried force for ``lost`` tau, or after the pull ``span``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import choice_arg, real_scalar
from ..errors import InvalidParameterError
from ..geometry import load_geometry
from ..kinematics import solve_linkage
from .finger_models import has_linkage
from .model import SimParams
from .run import InitialState, _classify, _FORCE_TOL, _MujocoGripper

__all__ = ["SimPull", "simulate_pull", "compare_pull", "compare_records", "within_targets", "LASTING_WINDOWS", "pull_case", "default_pull_path", "PULL_CASES", "PULL_FINGERS",
           "PULL_SETTINGS", "PULL_TARGETS"]


@dataclass
class SimPull:
    """A simulated pull-out (:func:`simulate_pull`).

    Attributes
    ----------
    y_obj : ndarray
        Height of the object's centre, window averages [L].
    force : ndarray
        Pull force the grasp resists in the direction of the pull, both fingers [N m / L].
    grasp : list of str
        Grasp of each window (``"5-point"``, ``"4-point"``, ``"3-point"``, ``"2-point"``, or
        ``"proximal-only"``/``"ejection"`` once the distal contact is gone).
    released : bool
        Whether the grasp let go within the pull.
    wall_time : float
        Wall-clock time of the run [s].
    """

    y_obj: np.ndarray
    force: np.ndarray
    grasp: list
    released: bool
    wall_time: float
    direction: str = "away"

    @property
    def displacement(self) -> np.ndarray:
        """Displacement from the first window in the direction of the pull [L]."""
        s = 1.0 if self.direction == "away" else -1.0
        return s * (self.y_obj - self.y_obj[0])

    @property
    def hold_force(self) -> float:
        """The largest pull force before the grasp let go [N m / L]."""
        held = [i for i, g in enumerate(self.grasp) if g in ("5-point", "4-point", "3-point", "2-point")]
        return float(np.max(self.force[held])) if held else math.nan

    @property
    def changes(self) -> list[dict[str, Any]]:
        """Changes of grasp between windows: ``{"from", "to", "displacement"}`` [L]."""
        d = self.displacement
        return [{"from": self.grasp[i - 1], "to": self.grasp[i], "displacement": float(d[i])}
                for i in range(1, len(self.grasp)) if self.grasp[i] != self.grasp[i - 1]]

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable, the arrays rounded to 6 significant digits."""
        return {"y_obj": [float(f"{v:.6g}") for v in self.y_obj], "force": [float(f"{v:.6g}") for v in self.force],
                "grasp": list(self.grasp), "released": self.released, "direction": self.direction}


class _PullGripper(_MujocoGripper):
    """The MuJoCo gripper with a position servo on the object's slide (actuator ``pull``)."""

    def __init__(self, g, K, mu, r_obj, p, obj_pos, init, kp: float, kv: float):
        super().__init__(g, K, mu, r_obj, p, obj_pos, init)
        mj = self.mj
        servo = f'<position name="pull" joint="obj_y" kp="{kp:.10g}" kv="{kv:.10g}"/>\n  </actuator>'
        self.xml = self.xml.replace("</actuator>", servo, 1)
        old = self.data
        self.model = mj.MjModel.from_xml_string(self.xml)
        self.data = mj.MjData(self.model)
        self.data.qpos[:] = old.qpos
        mj.mj_forward(self.model, self.data)
        self.i_pull = mj.mj_name2id(self.model, mj.mjtObj.mjOBJ_ACTUATOR, "pull")
        jid = mj.mj_name2id(self.model, mj.mjtObj.mjOBJ_JOINT, "obj_y")
        self.v_obj = self.model.jnt_dofadr[jid]

    def set_load(self, stiffness: float, torque: float) -> None:
        self.model.jnt_stiffness[self.spring_jnt] = stiffness
        for i in range(self.model.nu):
            if i != self.i_pull:
                self.data.ctrl[i] = torque

    def set_pull(self, y: float) -> None:
        self.data.ctrl[self.i_pull] = y

    def servo_force(self) -> float:
        return float(self.data.actuator_force[self.i_pull])

    def y_speed(self) -> float:
        return float(self.data.qvel[self.v_obj])


class _PymunkPull:
    """The pymunk gripper (:mod:`springgrasp.sim.pymunk_gripper`) with a servo on the object: a
    damped spring along the symmetry line to a kinematic anchor that moves with the set point."""

    _FAR = 10.0  # the anchor sits this far beyond the set point [L]: the spring's line is the symmetry line

    def __init__(self, g, K, mu, r_obj, p, obj_pos, init, kp: float, kv: float):
        from .pymunk_gripper import PymunkGripper

        self.grip = PymunkGripper(g, K, mu, r_obj, p, obj_pos, init)
        pm = self.grip.pm
        self.kp, self.kv, self.c = kp, kv, p.damping
        self.anchor = pm.Body(body_type=pm.Body.KINEMATIC)
        self.anchor.position = (0.0, init.y_obj + self._FAR)
        self.spring = pm.DampedSpring(self.anchor, self.grip.obj, (0.0, 0.0), (0.0, 0.0), self._FAR, kp, kv)
        self.grip.space.add(self.anchor, self.spring)
        self.target, self.v = init.y_obj, 0.0

    def set_load(self, stiffness: float, torque: float) -> None:
        self.grip.set_load(stiffness, torque)

    def set_pull(self, y: float, v: float = 0.0) -> None:
        self.target, self.v = y, v
        self.anchor.position = (0.0, y + self._FAR)
        self.anchor.velocity = (0.0, v)

    def step(self, n: int) -> None:
        self.grip.step(n)

    def finite(self) -> bool:
        return self.grip.finite()

    def contacts(self):
        return self.grip.contacts()

    def y_obj(self) -> float:
        return self.grip.y_obj()

    def y_speed(self) -> float:
        return float(self.grip.obj.velocity.y)

    def servo_force(self) -> float:
        """The spring's force on the object along +y [N m / L] (stiffness and damping terms)."""
        return self.kp * (self.target - self.y_obj()) + self.kv * (self.v - self.y_speed())


def _initial(g, theta1: float, theta2: float, y_obj: float) -> InitialState:
    phi1 = gamma = math.nan
    if has_linkage(g):
        pose = solve_linkage(theta1, theta2, getattr(g, "linkage", g), strict=False)
        phi1, gamma = float(pose.phi1), float(pose.gamma)
    return InitialState(theta2, math.nan, theta1, y_obj, phi1, gamma, True)


def simulate_pull(geometry, theta1: float, theta2: float, y_obj: float, K: float, Ta: float = 1.0, mu: float = 0.5,
                  r_obj: float = 1.5, *, direction: str = "away", params: SimParams | None = None,
                  speed: float = 0.01, settle: float = 5.0, window: float = 0.5, span: float = 4.0,
                  lost: float = 3.0, stiffness: float = 300.0) -> SimPull:
    """Simulate the slow pull-out of the gripper holding the object (see the module docstring).

    Parameters
    ----------
    geometry : Finger or None
        The paper's, the four-bar or the tendon finger; ``None`` takes :data:`springgrasp.TABLE1`.
    theta1, theta2 : float
        Starting pose of the fingers [rad] (e.g. the first point of the analytic curve).
    y_obj : float
        Starting height of the object's centre [L], >= ``r_obj``.
    K : float
        Spring stiffness [N m/rad], >= 0.
    Ta : float
        Motor torque [N m], > 0, constant.
    mu : float
        Friction coefficient, >= 0.
    r_obj : float
        Object radius [L], > 0.
    direction : {"away", "towards"}
        Pull away from the palm or push towards it.
    params : SimParams, optional
        The simulation's settings (free object; ``engine`` MuJoCo, a position servo on the
        object's slide, or pymunk, a damped spring to a kinematic anchor); default ``SimParams()``.
    speed : float
        Speed of the servo's set point [L per tau], > 0.  Default 0.01.
    settle : float
        Time the fingers settle before the pull [tau], >= 0.  Default 5.
    window : float
        Averaging window [tau], > 0.  Default 0.5.
    span : float
        Longest pull [L], > 0.  Default 4.
    lost : float
        End once no contact has carried force for this long [tau], > 0.  Default 3.
    stiffness : float
        Servo stiffness [N m / L per L], > 0 (critically damped with the object's mass).  Default 300.

    Returns
    -------
    SimPull

    Raises
    ------
    InvalidParameterError
        On invalid input, naming the parameter; ``params`` with a fixed object or one free to
        leave the symmetry line.
    """
    import time

    g = load_geometry(geometry)
    theta1, theta2 = real_scalar("theta1", theta1), real_scalar("theta2", theta2)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    y_obj = real_scalar("y_obj", y_obj)
    if y_obj < r_obj - 1e-9:
        raise InvalidParameterError("y_obj", f"must be >= r_obj = {r_obj:g} (the object above the palm), got {y_obj:g}")
    K = real_scalar("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    direction = choice_arg("direction", direction, ("away", "towards"))
    speed = real_scalar("speed", speed, positive=True)
    settle = real_scalar("settle", settle, nonnegative=True)
    window = real_scalar("window", window, positive=True)
    span = real_scalar("span", span, positive=True)
    lost = real_scalar("lost", lost, positive=True)
    stiffness = real_scalar("stiffness", stiffness, positive=True)
    p = SimParams() if params is None else params
    if not isinstance(p, SimParams):
        raise InvalidParameterError("params", f"must be a SimParams, got {type(p).__name__}")
    if p.fixed_object or p.object_free_x:
        raise InvalidParameterError("params", "the pull needs the free object on the symmetry line (fixed_object=False, "
                                              "object_free_x=False)")
    wall0 = time.perf_counter()
    kv = 2.0 * math.sqrt(stiffness * p.object_mass)
    kind = _PymunkPull if p.engine == "pymunk" else _PullGripper
    grip = kind(g, K, mu, r_obj, p, (0.0, y_obj), _initial(g, theta1, theta2, y_obj), stiffness, kv)
    dt, sub = p.timestep, max(1, int(p.substeps))
    tau = p.damping / Ta
    grip.set_load(K, Ta)
    target = y_obj
    grip.set_pull(target)
    grip.step(int(round(settle * tau / dt)))
    s = 1.0 if direction == "away" else -1.0
    v = s * speed / tau  # [L / s]
    n_win = max(1, int(round(window * tau / (dt * sub))))
    n_lost = int(math.ceil(lost / window))
    tol = _FORCE_TOL * Ta
    ys, fs, grasps = [], [], []
    acc = np.zeros(6)
    quiet = 0
    released = False
    while abs(target - y_obj) < span:
        for _ in range(n_win):
            target += v * dt * sub
            if isinstance(grip, _PymunkPull):
                grip.set_pull(target, v)
            else:
                grip.set_pull(target)
            grip.step(sub)
            if not grip.finite():
                break
            forces, _, _ = grip.contacts()
            acc += (grip.y_obj(), grip.servo_force(), grip.y_speed(), forces["palm"], forces["proximal"], forces["distal"])
        if not grip.finite():
            released = True
            break
        a = acc / n_win
        acc[:] = 0.0
        ys.append(a[0])
        fs.append(s * (a[1] - p.damping * a[2]))  # the servo's force less the object's damping
        grasp = _classify({"palm": a[3], "proximal": a[4], "distal": a[5]}, tol)
        grasps.append(grasp)
        quiet = quiet + 1 if a[3:].sum() <= tol or grasp in ("ejection", "proximal-only") else 0
        if quiet >= n_lost:
            released = True
            break
    return SimPull(np.asarray(ys), np.asarray(fs), grasps, released, time.perf_counter() - wall0, direction)


#: A change of grasp in a simulated pull counts once the new grasp lasts this many windows
#: (MuJoCo's contacts chatter: a contact that carries little force flickers on and off).
LASTING_WINDOWS = 5


def _lasting_change(changes: list, first: str, to: str, min_gap: float) -> float | None:
    """Displacement of the first change ``first -> to`` after which the grasp stays ``to`` for
    ``min_gap`` [L] (to the next change, or to the end)."""
    for i, c in enumerate(changes):
        if c["from"] == first and c["to"] == to:
            nxt = changes[i + 1]["displacement"] if i + 1 < len(changes) else math.inf
            if nxt - c["displacement"] >= min_gap:
                return c["displacement"]
    return None


def compare_records(analytic: dict[str, Any], sim: dict[str, Any], r_obj: float, window_length: float) -> dict[str, Any]:
    """The comparison of :func:`compare_pull` from the stored summaries of both pulls.

    Parameters
    ----------
    analytic : dict
        ``hold_force`` [N m / L] and ``changes`` (of :attr:`springgrasp.hold.PullOutCurve.changes`).
    sim : dict
        ``hold_force`` and ``changes`` (of :attr:`SimPull.changes`).
    r_obj : float
        Object radius [L].
    window_length : float
        Pull per averaging window [L].

    Returns
    -------
    dict
        As :func:`compare_pull`.
    """
    ha, hs = analytic["hold_force"], sim["hold_force"]
    out = {"hold_analytic": ha, "hold_sim": hs, "hold_rel_diff": (hs - ha) / ha if ha else None}
    ca = analytic["changes"]
    out["change"] = {"from": ca[0]["from"], "to": ca[0]["to"]} if ca else None
    da = ca[0]["displacement"] if ca else None
    ds = _lasting_change(sim["changes"], ca[0]["from"], ca[0]["to"], LASTING_WINDOWS * window_length) if ca else None
    out.update(change_analytic=da, change_sim=ds,
               change_diff_r=(ds - da) / r_obj if da is not None and ds is not None else None)
    return out


def compare_pull(curve, sim: SimPull, window_length: float) -> dict[str, Any]:
    """The simulated pull against the analytic curve: the peak forces and their relative
    difference, and the displacement of the first change of grasp in each (in the simulation,
    the first after which the new grasp lasts :data:`LASTING_WINDOWS` windows) and their
    difference in units of ``r_obj``.

    Parameters
    ----------
    curve : springgrasp.hold.PullOutCurve
        The analytic curve the simulation started from.
    sim : SimPull
    window_length : float
        Pull per averaging window of the simulation [L] (``speed * window``).

    Returns
    -------
    dict
        ``hold_analytic``, ``hold_sim`` [N m / L], ``hold_rel_diff`` [1], ``change`` (the first
        change of the analytic curve, ``{"from", "to"}``), ``change_analytic``, ``change_sim`` [L]
        and ``change_diff_r`` [1] (None where there is no change).
    """
    return compare_records({"hold_force": curve.hold_force, "changes": curve.changes},
                           {"hold_force": sim.hold_force, "changes": sim.changes}, curve.r_obj, window_length)


#: The stored pull-outs: (finger, grasp type, K) at Ta 1, mu 0.5, r_obj 1.5; each finger at three K
#: or more of a grasp it holds, its pinch and its 4-point grasp where it has them.
PULL_CASES = (
    *(("paper", "3-point", K) for K in (3.0, 5.0, 8.0)),
    *(("four-bar", "3-point", K) for K in (0.6, 0.8, 1.0, 1.5)),
    ("four-bar", "4-point", 0.42), ("four-bar", "2-point", 0.42), ("four-bar", "2-point", 0.6),
    *(("tendon", "4-point", K) for K in (0.2, 0.42, 0.8)),
    ("tendon", "2-point", 0.42),
)
#: The fingers of :data:`PULL_CASES` (the tendon finger of the book: r1 0.3, r2 0.15).
PULL_FINGERS = {"paper": {"type": "paper"}, "four-bar": {"type": "four-bar"},
                "tendon": {"type": "tendon", "r1": 0.3, "r2": 0.15}}
#: Settings of the stored pull-outs (:func:`simulate_pull` keywords).
PULL_SETTINGS = {"speed": 0.003, "settle": 5.0, "window": 0.5, "lost": 3.0, "stiffness": 300.0}
#: Targets of the comparison: the peak force [1, relative] and the displacement of the first
#: change of grasp [1, in units of r_obj].
PULL_TARGETS = {"hold_rel_diff": 0.05, "change_diff_r": 0.02}


def within_targets(comparison: dict[str, Any]) -> dict[str, bool]:
    """Whether a comparison (:func:`compare_records`) meets each of :data:`PULL_TARGETS` (None
    where it does not apply: a pull without a change of grasp).

    Parameters
    ----------
    comparison : dict

    Returns
    -------
    dict of str to bool or None
    """
    return {k: (None if comparison[k] is None else bool(abs(comparison[k]) <= tol)) for k, tol in PULL_TARGETS.items()}


def default_pull_path():
    """``springgrasp/data/sim_pull.json`` inside the package."""
    from .._stored import stored_path

    return stored_path("sim_pull.json")


def _thin(x, n: int = 120) -> list:
    x = np.asarray(x, dtype=float)
    idx = np.unique(np.linspace(0, x.size - 1, min(n, x.size)).round().astype(int)) if x.size else []
    return [float(f"{v:.6g}") for v in x[idx]]


def pull_case(name: str, grasp_type: str, K: float, *, Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5,
              engine: str = "mujoco", **settings: Any) -> dict[str, Any]:
    """One stored pull-out: the analytic curve, the simulated one from its first state and their
    comparison (:func:`compare_pull`), with the release displacements of both.

    Parameters
    ----------
    name : str
        A key of :data:`PULL_FINGERS`.
    grasp_type : str
        Grasp the pull starts from (:data:`springgrasp.hold.HOLD_GRASP_TYPES`).
    K : float
        Spring stiffness [N m/rad].
    Ta : float
        Motor torque [N m].
    mu : float
        Friction coefficient.
    r_obj : float
        Object radius [L].
    engine : {"mujoco", "pymunk"}
        Physics engine of the simulated pull.
    **settings
        Keywords of :func:`simulate_pull` (default :data:`PULL_SETTINGS`).

    Returns
    -------
    dict
        JSON-serialisable record.
    """
    from ..hold import pull_out_curve

    if name not in PULL_FINGERS:
        raise InvalidParameterError("name", f"must be one of {', '.join(PULL_FINGERS)}, got {name!r}")
    g = load_geometry(PULL_FINGERS[name])
    curve = pull_out_curve(g, grasp_type, K, Ta, mu, r_obj)
    rec: dict[str, Any] = {"finger": name, "grasp_type": grasp_type, "K": K, "Ta": Ta, "mu": mu, "r_obj": r_obj,
                           "analytic": {"hold_force": curve.hold_force, "end": curve.end, "changes": curve.changes,
                                        "release_displacement": float(curve.displacement[-1]) if curve.feasible else None}}
    if not curve.feasible:
        rec["analytic"]["reason"] = curve.reason
        return rec
    opts = {**PULL_SETTINGS, **settings}
    span = float(curve.displacement[-1]) + 1.0
    sim = simulate_pull(g, float(curve.theta1[0]), float(curve.theta2[0]), float(curve.y_obj[0]), K, Ta, mu, r_obj,
                        span=span, params=SimParams(engine=choice_arg("engine", engine, ("mujoco", "pymunk"))), **opts)
    held = [i for i, gr in enumerate(sim.grasp) if gr in ("5-point", "4-point", "3-point", "2-point")]
    rec["sim"] = {"hold_force": sim.hold_force, "changes": sim.changes, "released": sim.released,
                  "release_displacement": float(sim.displacement[held[-1]]) if held else None,
                  "wall_time": round(sim.wall_time, 1), "settings": opts}
    cmp_ = compare_pull(curve, sim, opts["speed"] * opts["window"])
    rec["comparison"] = cmp_
    rec["within_targets"] = within_targets(cmp_)
    rec["curves"] = {"analytic": {"displacement": _thin(curve.displacement), "force": _thin(curve.force)},
                     "sim": {"displacement": _thin(sim.displacement), "force": _thin(sim.force)}}
    return rec

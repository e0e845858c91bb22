"""Quasi-static closing of the gripper from an initial contact state.

An initial contact state of the grasp-state plane is ``(theta2, p2)``: the
distal phalanx touches the object at the distance ``p2`` from the distal
joint with the distal joint at ``theta2``.  With the object centred on the
symmetry line, Eq. (20) fixes ``theta1`` (its x row) and the height ``Y_obj``
of the object above the palm (its y row); see :func:`initial_state`.

The closing (:func:`simulate`) ramps the load: motor torque and spring
stiffness rise together as ``s(t) Ta`` and ``s(t) K`` with ``s = min(1,
t / (ramp tau))``, ``tau = damping / Ta``, so ``K / Ta`` is constant (the
other protocols of :attr:`SimParams.load <springgrasp.sim.model.SimParams>`:
the spring at full stiffness with only ``Ta`` ramped, or both as steps), and then
hold until every speed is below ``settle_speed / tau`` (or ``hold tau`` has
passed).  All times scale with ``tau``, so in the quasi-static limit the
outcome does not depend on the damping.  The outcome is read
off the contacts that carry force at the end.  The same closing runs in MuJoCo
(:mod:`springgrasp.sim.model`) or in pymunk (:mod:`springgrasp.sim.pymunk_gripper`),
chosen by :attr:`SimParams.engine <springgrasp.sim.model.SimParams>`.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import int_arg, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from ..kinematics import solve_linkage
from .finger_models import has_linkage, spring_joint
from .model import SimParams, build_mjcf, spring_reference, theta2_limits

__all__ = ["InitialState", "SimResult", "initial_state", "simulate", "OUTCOMES"]

#: Outcome labels.  Free object: which contacts of a finger (and the palm)
#: carry force at the end.  Fixed object: only the finger's contacts count.
OUTCOMES = ("5-point", "4-point", "3-point", "2-point", "proximal-only", "ejection", "infeasible")

_FORCE_TOL = 1e-4
_STOP_TOL = math.radians(1.0)  # within this of a joint limit counts as on the stop (as in the campaign)
_DECIDE_SPEED = 10.0  # speed bound of a decided outcome, in units of settle_speed / tau


@dataclass(frozen=True)
class InitialState:
    """Pose of the gripper at an initial contact state.

    Attributes
    ----------
    theta2, p2 : float
        The requested contact state [rad], [length].
    theta1 : float
        Proximal angle from Eq. (20) (x row) [rad]; NaN if none exists.
    y_obj : float
        Height of the object's centre above the palm (Eq. 20, y row) [length].
    phi1, gamma : float
        Linkage angles at the pose [rad].
    feasible : bool
        Whether the state can be set up: the linkage closes, the object lies
        above the palm (``y_obj >= r_obj``, free object only) and does not
        overlap the proximal phalanx.
    reason : str
        Why not, if not feasible ("" otherwise).
    """

    theta2: float
    p2: float
    theta1: float
    y_obj: float
    phi1: float
    gamma: float
    feasible: bool
    reason: str = ""


def initial_state(
    theta2: float, p2: float, geometry: FingerGeometry | None = None, r_obj: float = 1.5, *, fixed_object: bool = False
) -> InitialState:
    """Finger pose and object height for the contact state ``(theta2, p2)``.

    Parameters
    ----------
    theta2 : float
        Distal joint angle [rad].
    p2 : float
        Contact location on the distal phalanx, ``0 < p2 < L2`` [L].
    geometry : FingerGeometry or None
        ``None`` takes :data:`springgrasp.TABLE1`.
    r_obj : float
        Object radius [L], > 0.  Default 1.5.
    fixed_object : bool
        If True the object need not lie above the palm (it is held in space,
        the palm is not modelled).

    Returns
    -------
    InitialState

    Raises
    ------
    InvalidParameterError
        If ``p2`` is outside ``(0, L2)``, ``r_obj <= 0`` or a value is not finite.

    Notes
    -----
    Eq. (20) with the object centre at ``(0, Y_obj)``: the x row
    ``A cos theta1 + B sin theta1 = -L0`` with ``A = L1 + p2 cos theta2 -
    r sin theta2``, ``B = -p2 sin theta2 - r cos theta2`` has two roots; the
    one with the larger ``Y_obj`` (object above the finger) is used.  When no
    root exists and the object is fixed, ``theta1 = 0`` is used (with
    ``d = 0`` the finger's statics do not depend on ``theta1``).
    """
    g = load_geometry(geometry)
    theta2 = real_scalar("theta2", theta2)
    p2 = _p2(p2, g)
    r = real_scalar("r_obj", r_obj, positive=True)
    if not isinstance(fixed_object, bool):
        raise InvalidParameterError("fixed_object", f"must be True or False, got {fixed_object!r}")
    return _initial_state(theta2, p2, g, r, fixed_object)


def _p2(p2: Any, g: FingerGeometry) -> float:
    p2 = real_scalar("p2", p2)
    if not 0 < p2 < g.L2:
        raise InvalidParameterError("p2", f"must lie in (0, L2) = (0, {g.L2:g}), got {p2!r}")
    return p2


def _initial_state(theta2: float, p2: float, g: FingerGeometry, r: float, fixed_object: bool) -> InitialState:
    """Kernel of :func:`initial_state` (trusts its input)."""
    A = g.L1 + p2 * math.cos(theta2) - r * math.sin(theta2)
    B = -p2 * math.sin(theta2) - r * math.cos(theta2)
    rho = math.hypot(A, B)
    best = None
    if rho >= g.L0:
        base = math.atan2(B, A)
        dlt = math.acos(-g.L0 / rho)
        for t1 in (base + dlt, base - dlt):
            t1 = math.remainder(t1, 2 * math.pi)
            phi = t1 + theta2
            y = g.L1 * math.sin(t1) + p2 * math.sin(phi) + r * math.cos(phi)
            if best is None or y > best[1]:
                best = (t1, y)
    reason = ""
    if best is None:
        if not fixed_object:
            return InitialState(theta2, p2, math.nan, math.nan, math.nan, math.nan, False,
                                "no pose with the object on the symmetry line (Eq. 20)")
        t1 = 0.0
        phi = theta2
        y = g.L1 * math.sin(t1) + p2 * math.sin(phi) + r * math.cos(phi)
        best = (t1, y)
    t1, y = best
    closes, phi1, gamma = True, math.nan, math.nan  # a finger without linkage (the tendon finger)
    if has_linkage(g):
        pose = solve_linkage(t1, theta2, g, strict=False)
        phi1, gamma, closes = float(pose.phi1), float(pose.gamma), bool(pose.closes)
    if not closes:
        reason = "the a-b-c linkage cannot close"
    elif not fixed_object and y < r - 1e-9:
        reason = f"the object would penetrate the palm (Y_obj = {y:.4g} < r_obj)"
    else:
        # overlap of the object with the proximal phalanx (segment O1-O2, inner side)
        ctr = np.array([g.L1 + p2 * math.cos(theta2) - r * math.sin(theta2), p2 * math.sin(theta2) + r * math.cos(theta2)])
        s = float(np.clip(ctr[0] / g.L1, 0.0, 1.0))
        dist = float(np.hypot(ctr[0] - s * g.L1, ctr[1]))
        if dist < r - 1e-6 and ctr[1] > -r:
            reason = "the object would overlap the proximal phalanx"
        else:
            lo, hi = theta2_limits(g)
            if not lo <= theta2 <= hi:
                reason = f"theta2 outside the joint limits [{math.degrees(lo):.4g}, {math.degrees(hi):.4g}] deg"
    return InitialState(theta2, p2, t1, y, phi1, gamma, reason == "", reason)


@dataclass
class SimResult:
    """Outcome and time history of one simulated closing.

    Attributes
    ----------
    outcome : str
        One of :data:`OUTCOMES`.
    contacts : dict
        Normal force [N] carried at the end by ``palm``, ``proximal`` and
        ``distal`` (right finger).
    p1, p2 : float
        Final contact locations on the proximal and distal phalanx [length]
        (NaN without that contact).
    theta1, theta2 : float
        Final joint angles [rad].
    y_obj : float
        Final height of the object centre [length].
    settled : bool
        Whether all speeds fell below ``settle_speed`` before the end.
    decided : bool
        Whether the run ended early because the outcome was decided
        (:attr:`SimParams.decide <springgrasp.sim.model.SimParams>`).
    sim_time, wall_time : float
        Simulated time [s] and wall-clock time of the run [s].
    history : dict of ndarray
        ``t, theta1, theta2, p2, y_obj, F_palm, F_prox, F_dist`` sampled along the run; with the
        pymunk engine also ``loop_gap``, the largest distance between the ends of links b and c of
        a finger [L] (MuJoCo's loop closure is an equality constraint of the model).
    initial : InitialState
    """

    outcome: str
    contacts: dict[str, float]
    p1: float
    p2: float
    theta1: float
    theta2: float
    y_obj: float
    settled: bool
    sim_time: float
    wall_time: float
    history: dict[str, np.ndarray] = field(repr=False)
    initial: InitialState | None = None
    decided: bool = False

    def summary(self) -> dict[str, Any]:
        """JSON-serialisable summary without the history."""
        return {
            "outcome": self.outcome, "contacts": dict(self.contacts), "p1": self.p1, "p2": self.p2,
            "theta1": self.theta1, "theta2": self.theta2, "y_obj": self.y_obj, "settled": self.settled,
            "decided": self.decided, "sim_time": self.sim_time, "wall_time": self.wall_time,
        }


class _Gripper:
    def __init__(self, g: FingerGeometry, K: float, mu: float, r_obj: float, p: SimParams, obj_pos=(0.0, 0.0)):
        try:
            import mujoco
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("springgrasp.sim needs MuJoCo: pip install springgrasp[sim]") from exc

        self.mj = mujoco
        xml = build_mjcf(g, K=K, mu=mu, r_obj=r_obj, params=p, object_pos=obj_pos)
        self.theta2_range = theta2_limits(g)
        self.xml = xml
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        jid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
        gid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n)
        bid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n)
        self.sides = ("R",) if p.fixed_object else ("R", "L")
        joints = ("theta1", "theta2", "phi1", "gamma") if has_linkage(g) else ("theta1", "theta2")
        self.qadr = {f"{s}_{j}": m.jnt_qposadr[jid(f"{s}_{j}")] for s in self.sides for j in joints}
        self.spring_jnt = [jid(f"{s}_{spring_joint(g)}") for s in self.sides]
        self.obj_y = None if p.fixed_object else m.jnt_qposadr[jid("obj_y")]
        self.g_obj = gid("object_geom")
        self.g_palm = -1 if p.fixed_object else gid("palm")
        # the right finger's phalanges: geom -> (contact name, body)
        self.phalanges = {gid("R_prox_geom"): ("proximal", bid("R_prox")), gid("R_dist_geom"): ("distal", bid("R_dist"))}
        self.b_obj = bid("object")

    def contacts(self) -> tuple[dict[str, float], float, float]:
        mj, m, d = self.mj, self.model, self.data
        forces = {"palm": 0.0, "proximal": 0.0, "distal": 0.0}
        at = {"proximal": math.nan, "distal": math.nan}  # location of the largest contact on each phalanx
        best = {"proximal": 0.0, "distal": 0.0}
        f6 = np.zeros(6)
        for i in range(d.ncon):
            con = d.contact[i]
            pair = {con.geom1, con.geom2}
            if self.g_obj not in pair:
                continue
            other = (pair - {self.g_obj}).pop()
            mj.mj_contactForce(m, d, i, f6)
            fn = abs(f6[0])
            if other == self.g_palm:
                forces["palm"] += fn
                continue
            part = self.phalanges.get(other)
            if part is None:
                continue
            name, b = part
            forces[name] += fn
            if fn > best[name]:
                best[name] = fn
                loc = d.xmat[b].reshape(3, 3).T @ (con.pos - d.xpos[b])
                at[name] = float(loc[0])
        return forces, at["proximal"], at["distal"]


class _MujocoGripper(_Gripper):
    """The MuJoCo gripper posed at the initial state, with the interface :func:`simulate` drives
    (that of :class:`springgrasp.sim.pymunk_gripper.PymunkGripper`)."""

    def __init__(self, g, K, mu, r_obj, p, obj_pos, init):
        super().__init__(g, K, mu, r_obj, p, obj_pos)
        self.obj_pos = obj_pos
        mj, m, d = self.mj, self.model, self.data
        lk = getattr(g, "linkage", g)  # the bodies a, b of the paper's or the four-bar finger
        if has_linkage(g):
            ref = spring_reference(lk)
            q_gamma = lk.gamma_sign * (init.gamma - lk.gamma_offset)
            q_gamma = ref + math.remainder(q_gamma - ref, 2 * math.pi)
        for s in self.sides:
            d.qpos[self.qadr[f"{s}_theta1"]] = init.theta1
            d.qpos[self.qadr[f"{s}_theta2"]] = init.theta2
            if has_linkage(g):
                d.qpos[self.qadr[f"{s}_phi1"]] = init.phi1
                d.qpos[self.qadr[f"{s}_gamma"]] = q_gamma
        if self.obj_y is not None:
            d.qpos[self.obj_y] = init.y_obj
        mj.mj_forward(m, d)
        self.ia1, self.ia2 = self.qadr["R_theta1"], self.qadr["R_theta2"]

    @property
    def time(self) -> float:
        return self.data.time

    def set_load(self, stiffness: float, torque: float) -> None:
        self.model.jnt_stiffness[self.spring_jnt] = stiffness
        self.data.ctrl[:] = torque

    def step(self, n: int) -> None:
        self.mj.mj_step(self.model, self.data, n)

    def finite(self) -> bool:
        return bool(np.all(np.isfinite(self.data.qpos)))

    def theta1(self) -> float:
        return float(self.data.qpos[self.ia1])

    def theta2(self) -> float:
        return float(self.data.qpos[self.ia2])

    def y_obj(self) -> float:
        return float(self.data.qpos[self.obj_y]) if self.obj_y is not None else self.obj_pos[1]

    def max_speed(self) -> float:
        return np.max(np.abs(self.data.qvel))


def _classify(forces: dict[str, float], tol: float) -> str:
    palm, prox, dist = (forces[k] > tol for k in ("palm", "proximal", "distal"))
    if dist:
        if palm and prox:
            return "5-point"
        if prox:
            return "4-point"
        if palm:
            return "3-point"
        return "2-point"
    if prox:
        return "proximal-only"
    return "ejection"


def simulate(
    theta2: float,
    p2: float,
    geometry: FingerGeometry | None,
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    *,
    params: SimParams | None = None,
    record_every: int = 10,
) -> SimResult:
    """Simulate the quasi-static closing from the contact state ``(theta2, p2)``.

    Parameters
    ----------
    theta2 : float
        Initial distal joint angle [rad].
    p2 : float
        Initial contact location on the distal phalanx [L], in ``(0, L2)``.
    geometry : FingerGeometry or None
        ``None`` takes :data:`springgrasp.TABLE1`.
    K : float
        Spring stiffness [N m / rad], >= 0.
    Ta : float
        Motor torque [N m], > 0.  Default 1.
    mu : float
        Friction coefficient, >= 0.  Default 0.5.
    r_obj : float
        Object radius [L], > 0.  Default 1.5.
    params : SimParams, optional
        Numerical settings; default ``SimParams()``.
    record_every : int
        Record the history every this many contact samples (>= 1); contacts
        are sampled every ``params.substeps`` steps.

    Returns
    -------
    SimResult
        With ``outcome == "infeasible"`` (and no simulation) if the initial
        state cannot be set up (see :func:`initial_state`).

    Raises
    ------
    InvalidParameterError
        On invalid input (the message names the parameter); ``object_free_x`` if the
        pymunk engine is asked to let the object leave the symmetry line.
    ImportError
        If the engine's package (MuJoCo or pymunk) is not installed.
    """
    g = load_geometry(geometry)
    theta2 = real_scalar("theta2", theta2)
    p2 = _p2(p2, g)
    K = real_scalar("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    p = SimParams() if params is None else params
    if not isinstance(p, SimParams):
        raise InvalidParameterError("params", f"must be a SimParams, got {type(p).__name__}")
    record_every = int_arg("record_every", record_every, 1)
    if p.engine == "pymunk":
        if p.object_free_x:
            raise InvalidParameterError("object_free_x", "the pymunk engine holds the object on the symmetry line")
    init = _initial_state(theta2, p2, g, r_obj, p.fixed_object)
    nan = math.nan
    if not init.feasible:
        return SimResult("infeasible", {"palm": 0.0, "proximal": 0.0, "distal": 0.0}, nan, nan, nan, nan, nan,
                         False, 0.0, 0.0, {}, init)
    wall0 = time.perf_counter()
    t1 = init.theta1
    obj_pos = (0.0, init.y_obj)
    if p.fixed_object:
        # the object centre in the palm frame for the finger at theta1
        phi = t1 + theta2
        ox = g.L0 + g.L1 * math.cos(t1) + p2 * math.cos(phi) - r_obj * math.sin(phi)
        oy = g.L1 * math.sin(t1) + p2 * math.sin(phi) + r_obj * math.cos(phi)
        obj_pos = (ox, oy)
    if p.engine == "pymunk":
        from .pymunk_gripper import PymunkGripper

        grip = PymunkGripper(g, K, mu, r_obj, p, obj_pos, init)
    else:
        grip = _MujocoGripper(g, K, mu, r_obj, p, obj_pos, init)
    dt = p.timestep
    tau = p.damping / Ta
    n_ramp = 0 if p.load == "step" else int(round(p.ramp * tau / dt))
    n_total = n_ramp + int(round(p.hold * tau / dt))
    n_quiet_need = max(1, int(round(p.settle_window * tau / dt)))
    v_settle = p.settle_speed / tau
    quiet = 0
    hist: dict[str, list[float]] = {k: [] for k in ("t", "theta1", "theta2", "p2", "y_obj", "F_palm", "F_prox", "F_dist")}
    tol = _FORCE_TOL * Ta
    loop = [] if p.engine == "pymunk" else None  # the loop-closure gap (pymunk's linkage is closed by a joint)
    settled = False
    step = 0
    lost = 0
    lim2 = grip.theta2_range
    last_cls, since, decided = None, 0, False
    acc = np.zeros(5)  # F_palm, F_prox, F_dist, sum(F_dist * p2), sum(F_prox * p1) over the record window
    nacc = 0
    win: list[np.ndarray] = []  # per-window averages, the last ones give the final state
    n_win_final = max(1, int(round(0.05 * tau / (dt * record_every * max(1, int(p.substeps))))))
    sub = max(1, int(p.substeps))
    while step < n_total:
        sfac = min(1.0, (step + sub) / max(n_ramp, 1))
        grip.set_load(K * (sfac if p.load == "ramp" else 1.0), Ta * sfac)
        grip.step(sub)
        step += sub
        if not grip.finite():
            break
        forces, pp1, pp2 = grip.contacts()
        acc += (forces["palm"], forces["proximal"], forces["distal"],
                forces["distal"] * (pp2 if forces["distal"] > 0 else 0.0),
                forces["proximal"] * (pp1 if forces["proximal"] > 0 else 0.0))
        nacc += 1
        if step % (record_every * sub) < sub or step >= n_total:
            avg = acc / nacc
            win.append(avg.copy())
            acc[:] = 0.0
            nacc = 0
            hist["t"].append(grip.time)
            hist["theta1"].append(grip.theta1())
            hist["theta2"].append(grip.theta2())
            hist["p2"].append(avg[3] / avg[2] if avg[2] > tol else math.nan)
            hist["y_obj"].append(grip.y_obj())
            if loop is not None:
                loop.append(grip.loop_gap())
            hist["F_palm"].append(avg[0])
            hist["F_prox"].append(avg[1])
            hist["F_dist"].append(avg[2])
            # contact lost for good: no force anywhere for ``lost`` tau at full load (after the ramp)
            lost = lost + record_every * sub if (step >= n_ramp and avg[:3].sum() <= tol) else 0
            if lost * dt > p.lost * tau:
                break
            if p.decide > 0 and step >= n_ramp:
                th2 = grip.theta2()
                cls = (_classify({"palm": avg[0], "proximal": avg[1], "distal": avg[2]}, tol),
                       th2 - lim2[0] < _STOP_TOL or lim2[1] - th2 < _STOP_TOL)
                if cls != last_cls:
                    last_cls, since = cls, step
                elif (step - since) * dt >= p.decide * tau and grip.max_speed() < _DECIDE_SPEED * v_settle:
                    decided = True
                    break
        if step > n_ramp:
            if grip.max_speed() < v_settle:
                quiet += sub
                if quiet >= n_quiet_need and len(win) >= n_win_final:
                    settled = True
                    break
            else:
                quiet = 0
    if nacc:
        win.append(acc / nacc)
    fin = np.mean(win[-n_win_final:], axis=0) if win else np.zeros(5)
    forces = {"palm": float(fin[0]), "proximal": float(fin[1]), "distal": float(fin[2])}
    p1_ = float(fin[4] / fin[1]) if fin[1] > tol else math.nan
    p2_ = float(fin[3] / fin[2]) if fin[2] > tol else math.nan
    outcome = _classify(forces, tol) if grip.finite() else "ejection"
    history = {k: np.asarray(v, dtype=float) for k, v in hist.items()}
    if loop is not None:
        history["loop_gap"] = np.asarray(loop, dtype=float)
    return SimResult(
        outcome=outcome, contacts=forces, p1=p1_, p2=p2_, theta1=grip.theta1(), theta2=grip.theta2(),
        y_obj=grip.y_obj(), settled=settled, sim_time=float(grip.time), wall_time=time.perf_counter() - wall0,
        history=history, initial=init, decided=decided,
    )

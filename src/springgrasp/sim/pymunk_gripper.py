"""The gripper of :mod:`springgrasp.sim.model` in pymunk: 2-D rigid bodies, hard contacts, an impulse solver.

The same bodies, joints and loads as the MJCF, built in a :class:`pymunk.Space` (x-y plane of
the palm frame, gravity 0):

* palm: a static box whose top face is the line y = 0, ``|x| <= L0``;
* per finger: the proximal and the distal phalanx as boxes of the MJCF's thickness whose inner face lies
  on the line through the joints (pymunk polygons, so the fingertip is the MJCF's square corner), links a
  and b as bodies without shapes, link c rigid with the distal phalanx (the links have the mass of bars
  of the phalanges' cross-section, not of the MJCF's thin capsules: an impulse solver does not converge
  on a chain whose masses differ by a factor 100, and either inertia is negligible against the damping,
  ``I / c << tau``); pivot joints at O1, O2, M, A and
  the loop closed by a pivot joint between the end of link b and the end of link c (the linkage of
  :func:`springgrasp.kinematics.solve_linkage`); the left finger is the right one mirrored about the
  symmetry line (body angles ``pi - phi``, relative angles negated);
* the torsion spring: a :class:`pymunk.DampedRotarySpring` on ``q = phi2 - phi1`` with the rest angle
  :func:`~springgrasp.sim.model.spring_reference` (Eq. 6); the viscous damping ``c`` of every joint: a
  rotary spring of stiffness 0 (relative-rotation damper); the motor torque ``Ta`` on link a (its
  reaction on the palm);
* the distal stop of :func:`~springgrasp.sim.model.theta2_limits` (a :class:`pymunk.RotaryLimitJoint`;
  the MJCF's range of +-3.1 rad on the proximal joint, which no closing reaches, is left out);
* the object: a circle of radius ``r_obj``, mass ``object_mass`` and the inertia of a uniform cylinder,
  held on the symmetry line by a groove, damped along it by ``c`` and in rotation by ``0.1 c`` (as the
  MJCF's slide and hinge), or static (``fixed_object``: the right finger only, no palm);
* Coulomb friction ``mu`` on object contacts only (pymunk multiplies the friction of the two shapes:
  the fingers and the palm have 1, the object ``mu``); no restitution.

Contact forces are the normal impulses of the last step over the step
(:meth:`PymunkGripper.contacts`), sampled every ``substeps`` steps as in MuJoCo.  The solver
settings (:data:`SOLVER`) are physical choices, not fitted to MuJoCo: a contact may overlap by at
most ``collision_slop`` = 1e-4 L (far below the 0.02 L2 that separates a fingertip hold) before
the solver pushes it apart; joint drift and contact overlap decay with MuJoCo's constraint time
constant; ``iterations`` = 30: on 60 closings (20 level-0 cells at K = 2.5, 6, 8) 10, 30 and 60
iterations, and 30 with half the time step, give the same outcomes and labels (30 costs 13 % more
than 10).

The other fingers of :mod:`springgrasp.fingers`, as in :mod:`springgrasp.sim.finger_models`:

* the four-bar finger: the paper's bodies for its linkage (``d = 0``), the rotary spring between
  links a and b at stiffness 0 (its damper stays), and the torsion spring on the distal joint
  instead, ``K (theta2 - theta2_rest)`` (Eq. T3);
* the tendon finger: the two phalanges only; the tendon's tension ``Ta / r1`` as the joint torques
  it gives, ``Ta`` at the proximal and ``Ta r2 / r1`` at the distal joint (Eq. T2: body torques
  ``Ta (1 - r2 / r1)`` on the proximal and ``Ta r2 / r1`` on the distal phalanx), and the torsion
  spring on the distal joint.

:func:`springgrasp.sim.run.simulate` runs the closing (``SimParams(engine="pymunk")``).
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import InvalidParameterError
from .model import SimParams, spring_reference, theta2_limits

__all__ = ["SOLVER"]

#: Settings of pymunk's solver: ``iterations`` per step and ``collision_slop`` [L] (overlap of a
#: contact left uncorrected).  The drift of a joint or the overlap of a contact decays with the time
#: constant ``SimParams.contact_timeconst`` (MuJoCo's ``solref`` of the same model): pymunk's
#: ``collision_bias`` and ``error_bias`` are ``exp(-1 s / contact_timeconst)``.
SOLVER = {"iterations": 30, "collision_slop": 1e-4}

_FINGER, _OBJECT = 0b01, 0b10


def _bar(length: float, t: float, density: float) -> tuple[float, float]:
    """Mass and moment about the centre of a link: a bar ``length x t x 1`` like the phalanges."""
    m = density * length * t * 1.0
    return m, m * (length * length + t * t) / 12.0


class PymunkGripper:
    """The gripper in a pymunk space, posed at an initial state (trusted input).

    The interface :func:`springgrasp.sim.run.simulate` drives: :meth:`set_load`, :meth:`step`,
    :meth:`contacts`, the right finger's :meth:`theta1`, :meth:`theta2`, the object's :meth:`y_obj`,
    :meth:`max_speed`, :meth:`finite`, :attr:`time`, and :meth:`loop_gap`.
    """

    def __init__(self, g: Any, K: float, mu: float, r_obj: float, p: SimParams, obj_pos: tuple[float, float],
                 init: Any, solver: dict[str, float] | None = None):
        try:
            import pymunk
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("the pymunk engine needs pymunk: pip install springgrasp[sim]") from exc

        if p.object_free_x:
            raise InvalidParameterError("object_free_x", "the pymunk engine holds the object on the symmetry line")
        sv = dict(SOLVER if solver is None else solver)
        self.pm = pymunk
        self.dt = p.timestep
        self.time = 0.0
        self._torque = 0.0
        self.theta2_range = theta2_limits(g)
        sp = pymunk.Space()
        sp.gravity = (0.0, 0.0)
        sp.iterations = int(sv["iterations"])
        sp.collision_slop = float(sv["collision_slop"])
        bias = math.exp(-1.0 / p.contact_timeconst)
        sp.collision_bias = bias
        self.space = sp
        self._jbias = bias
        static = sp.static_body
        t, c = p.thickness, p.damping
        self.g, self.K = g, K
        fin_filter = pymunk.ShapeFilter(categories=_FINGER, mask=_OBJECT)
        obj_filter = pymunk.ShapeFilter(categories=_OBJECT, mask=_FINGER)
        self.sides = ("R",) if p.fixed_object else ("R", "L")
        lk = g.linkage
        ref = q_gamma = math.nan
        if lk is not None:
            ref = spring_reference(lk)
            q_gamma = lk.gamma_sign * (init.gamma - lk.gamma_offset)
            q_gamma = ref + math.remainder(q_gamma - ref, 2 * math.pi)
        self.springs, self.motors, self.fingers = [], [], {}
        self.loop_pins = []
        for s in self.sides:
            sg = 1.0 if s == "R" else -1.0
            self.fingers[s] = self._finger(sg, g, lk, p, init.theta1, init.theta2, init.phi1, init.phi1 + q_gamma, ref,
                                           c, t, fin_filter, static)
        # the object
        if p.fixed_object:
            obj = pymunk.Body(body_type=pymunk.Body.STATIC)
            obj.position = obj_pos
        else:
            obj = pymunk.Body(p.object_mass, 0.5 * p.object_mass * r_obj * r_obj)
            obj.position = (0.0, init.y_obj)
        circ = pymunk.Circle(obj, r_obj)
        circ.friction, circ.elasticity, circ.filter = mu, 0.0, obj_filter
        sp.add(obj, circ)
        self.obj, self.obj_shape = obj, circ
        self.palm = None
        if not p.fixed_object:
            far = 1e6  # the damper's far anchor: its axis is the symmetry line
            self._add(pymunk.GrooveJoint(static, obj, (0.0, -far), (0.0, far), (0.0, 0.0)),
                      pymunk.DampedSpring(static, obj, (0.0, -far), (0.0, 0.0), 0.0, 0.0, c),
                      pymunk.DampedRotarySpring(static, obj, 0.0, 0.0, 0.1 * c))
            palm = pymunk.Poly(static, [(-g.L0, -t), (g.L0, -t), (g.L0, 0.0), (-g.L0, 0.0)], radius=0.0)
            palm.friction, palm.elasticity, palm.filter = 1.0, 0.0, fin_filter
            sp.add(palm)
            self.palm = palm
        R = self.fingers["R"]
        self.prox_shape, self.dist_shape, self.b_prox, self.b_dist = R["prox_shape"], R["dist_shape"], R["prox"], R["dist"]

    def _add(self, *constraints):
        for con in constraints:
            if isinstance(con, (self.pm.PivotJoint, self.pm.GrooveJoint, self.pm.RotaryLimitJoint)):
                con.error_bias = self._jbias
        self.space.add(*constraints)

    def _finger(self, sg, g, lk, p, t1, t2, phi1, phi2, ref, c, t, filt, static):
        """One finger; ``sg = -1`` mirrors it about the symmetry line (x -> -x, angle -> pi - angle);
        ``lk`` is its a-b-c linkage (None: the tendon finger)."""
        pm = self.pm
        ang = (lambda a: a) if sg > 0 else (lambda a: math.pi - a)
        mir = lambda v: (sg * v[0], v[1])  # noqa: E731 - world points
        loc = lambda v: (v[0], sg * v[1])  # noqa: E731 - body points
        O1 = (g.L0, 0.0)
        O2 = (g.L0 + g.L1 * math.cos(t1), g.L1 * math.sin(t1))
        rho = p.density
        # phalanges: boxes L x t x 1 (the MJCF's depth), the inner face on the body's x axis
        def phalanx(L, pos, angle, extra=None):
            m = rho * L * t * 1.0
            cog = np.array([L / 2, -t / 2])
            I = m * (L * L + t * t) / 12.0
            if extra is not None:  # link c, rigid with the distal phalanx
                mc, Ic, cc = extra
                mt = m + mc
                cg = (m * cog + mc * cc) / mt
                I = I + m * float(np.sum((cog - cg) ** 2)) + Ic + mc * float(np.sum((cc - cg) ** 2))
                m, cog = mt, cg
            body = pm.Body(m, I)
            body.center_of_gravity = loc(cog)
            body.angle = ang(angle)
            body.position = mir(pos)
            shape = pm.Poly(body, [loc(v) for v in ((0.0, -t), (L, -t), (L, 0.0), (0.0, 0.0))], radius=0.0)
            shape.friction, shape.elasticity, shape.filter = 1.0, 0.0, filt
            self.space.add(body, shape)
            return body, shape

        lo, hi = self.theta2_range
        prox, prox_shape = phalanx(g.L1, O1, t1)
        out = {"prox": prox, "prox_shape": prox_shape, "sg": sg}
        if lk is None:  # the tendon finger: the phalanges, the tendon's joint torques and the distal spring
            dist, dist_shape = phalanx(g.L2, O2, t1 + t2)
            self._add(pm.PivotJoint(static, prox, mir(O1), (0.0, 0.0)),
                      pm.PivotJoint(prox, dist, (g.L1, 0.0), (0.0, 0.0)),
                      pm.RotaryLimitJoint(prox, dist, lo if sg > 0 else -hi, hi if sg > 0 else -lo))
            spring = pm.DampedRotarySpring(dist, prox, sg * g.theta2_rest, 0.0, 0.0)  # theta2 (Eq. T3)
            self.space.add(spring,
                           pm.DampedRotarySpring(static, prox, 0.0, 0.0, c),  # theta1
                           pm.DampedRotarySpring(prox, dist, 0.0, 0.0, c))  # theta2
            self.springs.append(spring)
            k2 = g.r2 / g.r1
            self.motors += [(prox, sg * (1.0 - k2)), (dist, sg * k2)]  # joint torques Ta, Ta r2 / r1 (Eq. T2)
            return out | {"dist": dist, "dist_shape": dist_shape}
        M = (lk.L0 + lk.d * math.cos(lk.alpha), lk.d * math.sin(lk.alpha))
        A = (M[0] + lk.a * math.cos(phi1), M[1] + lk.a * math.sin(phi1))
        Bc = (lk.c * math.cos(lk.psi), lk.psi_sign * lk.c * math.sin(lk.psi))  # end of link c, distal frame
        mc, Ic = _bar(lk.c, t, rho)
        dist, dist_shape = phalanx(g.L2, O2, t1 + t2, (mc, Ic, np.array(Bc) / 2))

        def link(length, pos, angle):
            m, I = _bar(length, t, rho)
            body = pm.Body(m, I)
            body.center_of_gravity = (length / 2, 0.0)
            body.angle = ang(angle)
            body.position = mir(pos)
            self.space.add(body)
            return body

        la = link(lk.a, M, phi1)
        lb = link(lk.b, A, phi2)
        loop = pm.PivotJoint(lb, dist, (lk.b, 0.0), loc(Bc))
        self._add(pm.PivotJoint(static, prox, mir(O1), (0.0, 0.0)),
                  pm.PivotJoint(prox, dist, (g.L1, 0.0), (0.0, 0.0)),
                  pm.PivotJoint(static, la, mir(M), (0.0, 0.0)),
                  pm.PivotJoint(la, lb, (lk.a, 0.0), (0.0, 0.0)),
                  loop,
                  pm.RotaryLimitJoint(prox, dist, lo if sg > 0 else -hi, hi if sg > 0 else -lo))
        spring = pm.DampedRotarySpring(lb, la, sg * ref, 0.0, c)  # q = phi2 - phi1 (relative angle b - a)
        self.space.add(spring,
                       pm.DampedRotarySpring(static, prox, 0.0, 0.0, c),  # theta1
                       pm.DampedRotarySpring(prox, dist, 0.0, 0.0, c),  # theta2
                       pm.DampedRotarySpring(static, la, 0.0, 0.0, c))  # phi1
        if g.spring_between_links:
            self.springs.append(spring)
        else:  # the four-bar finger: the spring on the distal joint (Eq. T3), the a-b hinge only damped
            distal = pm.DampedRotarySpring(dist, prox, sg * g.theta2_rest, 0.0, 0.0)
            self.space.add(distal)
            self.springs.append(distal)
        self.motors.append((la, sg))
        self.loop_pins.append(loop)
        return out | {"dist": dist, "a": la, "b": lb, "dist_shape": dist_shape}

    # ------------------------------------------------------------------ the interface of run.simulate
    def set_load(self, stiffness: float, torque: float) -> None:
        """Spring stiffness [N m/rad] and motor torque [N m] of both fingers until the next call."""
        for s in self.springs:
            s.stiffness = stiffness
        self._torque = torque

    def step(self, n: int) -> None:
        """``n`` time steps, the motor torque applied at each (pymunk clears forces after a step)."""
        sp, dt = self.space, self.dt
        for _ in range(n):
            for body, share in self.motors:
                body.torque = share * self._torque
            sp.step(dt)
        self.time += n * dt

    def finite(self) -> bool:
        """Whether every pose coordinate is finite."""
        return all(math.isfinite(b.angle) and math.isfinite(b.position.x) and math.isfinite(b.position.y)
                   for b in self.space.bodies)

    def theta1(self) -> float:
        """Proximal angle of the right finger [rad]."""
        return float(self.b_prox.angle)

    def theta2(self) -> float:
        """Distal joint angle of the right finger [rad]."""
        return float(self.b_dist.angle - self.b_prox.angle)

    def y_obj(self) -> float:
        """Height of the object's centre [L]."""
        return float(self.obj.position.y)

    def max_speed(self) -> float:
        """Largest joint speed [rad/s] (and object speed along the groove [L/s], rolling speed [rad/s])."""
        v = []
        for f in self.fingers.values():
            wp, wd = f["prox"].angular_velocity, f["dist"].angular_velocity
            v += [wp, wd - wp]
            if "a" in f:
                wa, wb = f["a"].angular_velocity, f["b"].angular_velocity
                v += [wa, wb - wa]
        if self.obj.body_type == self.pm.Body.DYNAMIC:
            v += [self.obj.velocity.y, self.obj.angular_velocity]
        return float(max(abs(x) for x in v))

    def loop_gap(self) -> float:
        """Largest distance between the end of link b and the end of link c of a finger [L]."""
        gap = 0.0
        for pin in self.loop_pins:
            pa = pin.a.local_to_world(pin.anchor_a)
            pb = pin.b.local_to_world(pin.anchor_b)
            gap = max(gap, math.hypot(pa.x - pb.x, pa.y - pb.y))
        return gap

    def contacts(self) -> tuple[dict[str, float], float, float]:
        """Normal forces [N] on the object from the palm and the right finger's phalanges over the
        last step (normal impulse / dt), and the contact locations ``p1``, ``p2`` [L] of the largest."""
        forces = {"palm": 0.0, "proximal": 0.0, "distal": 0.0}
        out = {"p1": math.nan, "p2": math.nan, "b1": 0.0, "b2": 0.0}
        dt = self.dt
        which = {id(self.prox_shape): ("proximal", self.b_prox, "p1", "b1"),
                 id(self.dist_shape): ("distal", self.b_dist, "p2", "b2")}
        palm = id(self.palm) if self.palm is not None else None

        def visit(arb):
            sa, sb = arb.shapes
            if self.obj_shape not in (sa, sb):  # only object contacts are simulated (collision filters)
                return
            other = sb if sa is self.obj_shape else sa
            n = arb.normal
            J = arb.total_impulse
            fn = abs(J.x * n.x + J.y * n.y) / dt
            if id(other) == palm:
                forces["palm"] += fn
                return
            hit = which.get(id(other))
            if hit is None:
                return
            name, body, pk, bk = hit
            forces[name] += fn
            pts = arb.contact_point_set.points
            if fn > out[bk] and pts:
                pt = pts[0].point_a if other is sa else pts[0].point_b
                out[bk] = fn
                out[pk] = float(body.world_to_local(pt).x)

        if self.obj.body_type == self.pm.Body.DYNAMIC:
            self.obj.each_arbiter(visit)
        else:
            self.b_prox.each_arbiter(visit)
            self.b_dist.each_arbiter(visit)
        return forces, out["p1"], out["p2"]

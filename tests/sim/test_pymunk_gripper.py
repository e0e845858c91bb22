"""springgrasp.sim.pymunk_gripper: the gripper in pymunk, statics at rest, loop closure, halving, the
stored records regenerated."""
from __future__ import annotations

import math

import numpy as np
import pytest

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.sim import SimParams, simulate, theta2_limits
from springgrasp.sim.analytic import equilibrium_3pt
from springgrasp.sim.area_campaign import STUDY_PARAMS

from markers import requires_pymunk


PM = SimParams(engine="pymunk")
STUDY = STUDY_PARAMS.replace(engine="pymunk")
# a state that settles in a 3-point grasp held by static friction (K = 4.5), as in tests/sim/test_run.py
T3, Q3, K3 = math.radians(79.2857142857), 0.6875 * 2.0, 4.5


def _joint_torques(theta1, theta2, K, Ta=1.0):
    from springgrasp.kinematics import j2_entries, solve_linkage
    from springgrasp.statics import joint_torques

    pose = solve_linkage(theta1, theta2)
    X1, Y1, X2, Y2 = j2_entries(pose)
    T1, T2 = joint_torques(Ta, K * (float(pose.gamma) - TABLE1.gamma0), X1, Y1, X2, Y2)  # Eqs. 6, 9, 10
    return float(T1), float(T2)


@pytest.mark.parametrize("call, name", [
    (lambda: SimParams(engine="bullet"), "engine"),
    (lambda: SimParams(engine=None), "engine"),
    (lambda: simulate(1.0, 1.0, None, K=1.0, params=PM.replace(object_free_x=True)), "object_free_x"),
])
def test_invalid_engine_settings_name_the_parameter(call, name):
    with pytest.raises(InvalidParameterError) as exc:
        call()
    assert exc.value.parameter == name


@requires_pymunk
def test_statics_at_rest_balance_the_joint_torques():
    """Object fixed in space, no friction: the closing comes to rest in a 4-point grasp whose contact
    forces balance the joint torques of the library's statics (Eqs. 8-10 with mu = 0) at the end pose:
    ``T2 = F2 p2`` and ``T1 = F1 p1 + F2 (p2 + L1 cos theta2)``.  Measured: 1e-10 and 2e-9 N m (MuJoCo's
    averaged soft contacts: 7e-4); the tolerance, 1e-6 Ta, is far below the damping torque a settled
    joint may still carry (``c settle_speed / tau`` = 1e-3 Ta)."""
    r = simulate(1.5816, 1.54, None, K=2.5, mu=0.0, params=PM.replace(fixed_object=True))
    assert r.outcome == "4-point" and r.settled
    T1, T2 = _joint_torques(r.theta1, r.theta2, 2.5)
    F1, F2 = r.contacts["proximal"], r.contacts["distal"]
    assert 0 < r.p1 < TABLE1.L1 and 0 < r.p2 < TABLE1.L2
    assert abs(T2 - F2 * r.p2) < 1e-6
    assert abs(T1 - F1 * r.p1 - F2 * (r.p2 + TABLE1.L1 * math.cos(r.theta2))) < 1e-6


@requires_pymunk
def test_three_point_grasp_in_the_friction_band_with_the_loop_closed():
    """The state of tests/sim/test_run.py's 3-point grasp ends, as with MuJoCo, in a 3-point grasp whose contact
    lies in the static-friction band of Eq. 17, and the a-b-c loop stays closed to 1e-6 L all along."""
    r = simulate(T3, Q3, None, K=K3, params=PM)
    assert r.outcome == "3-point" and r.settled
    assert r.contacts["palm"] > 0 and r.contacts["distal"] > 0 and r.contacts["proximal"] == 0
    ep = float(equilibrium_3pt(r.theta2, K3, 1.0, 0.5))
    em = float(equilibrium_3pt(r.theta2, K3, 1.0, -0.5))
    assert min(ep, em) - 0.02 <= r.p2 <= max(ep, em) + 0.02 or ep > TABLE1.L2
    # symmetric grasp, y balance of the object (Eq. 12 with F1 = 0): the palm carries what the
    # distal contacts push down, within the friction cone of the distal contact
    phi = r.theta1 + r.theta2
    lo = 2 * r.contacts["distal"] * min(-math.cos(phi) - 0.5 * math.sin(phi), -math.cos(phi) + 0.5 * math.sin(phi))
    hi = 2 * r.contacts["distal"] * max(-math.cos(phi) - 0.5 * math.sin(phi), -math.cos(phi) + 0.5 * math.sin(phi))
    assert lo - 1e-6 <= r.contacts["palm"] <= hi + 1e-6
    gap = r.history["loop_gap"]
    assert len(gap) > 5 and float(np.max(gap)) < 1e-6


@requires_pymunk
def test_loop_reopens_only_for_an_impact():
    """When the object strikes the distal phalanx (the finger snapping onto its stop), the impulse
    opens the loop for a few steps (measured: 3e-5 L), and it closes again with the joints' time
    constant ``contact_timeconst``: within 10 of them it is below 1e-6 L again."""
    from springgrasp.sim.area import plane_grid

    t, p = plane_grid().centre(0, 9, 23)
    r = simulate(t, p, None, K=2.5, params=STUDY, record_every=1)
    h = r.history
    gap, tt = h["loop_gap"], h["t"]
    k = int(np.argmax(gap))
    assert 1e-6 < gap[k] < 1e-4
    later = tt > tt[k] + 10 * STUDY.contact_timeconst
    assert later.sum() > 10 and float(np.max(gap[later])) < 1e-6
    assert float(np.mean(gap > 1e-6)) < 0.02


@requires_pymunk
def test_halving_changes_no_outcome_on_two_states():
    """The 3-point grasp and a release onto the stop keep their outcome when the time step, the
    damping or the closing rate is halved (the stored checkerboard checks: sim_engines.json)."""
    states = ((T3, Q3, K3), (math.radians(40.714), 0.625, 1.0))
    for t, p, K in states:
        base = simulate(t, p, None, K=K, params=STUDY)
        for change in ({"timestep": STUDY.timestep / 2}, {"damping": STUDY.damping / 2}, {"ramp": STUDY.ramp * 2}):
            r = simulate(t, p, None, K=K, params=STUDY.replace(**change))
            assert r.outcome == base.outcome, (t, p, K, change)
            assert abs(r.theta2 - base.theta2) < math.radians(2.0), (t, p, K, change)


@requires_pymunk
def test_stored_pymunk_records_are_regenerated():
    """A few decided records of the stored pymunk campaign, simulated again, give their outcome."""
    from springgrasp.sim.area_campaign import read_records
    from springgrasp.sim.engines import default_pymunk_records_path
    from springgrasp.sim.regeneration import is_decided, resimulate

    header, recs = read_records(default_pymunk_records_path())
    assert header["params"]["engine"] == "pymunk"
    lim, L2 = theta2_limits(), header["plane"]["L2"]
    picked = {}
    for key, rec in sorted(recs.items()):
        if "|base|0|" in key and is_decided(rec, lim, L2) and rec["w"] < 0.3:
            picked.setdefault(rec["o"], rec)
    assert {"3-point", "2-point"} <= set(picked)
    for rec in picked.values():
        assert resimulate(rec, header)["o"] == rec["o"], rec["key"]


@requires_pymunk
@pytest.mark.parametrize("finger, K", [(__import__("springgrasp").FourBarFinger(theta2_rest_deg=60.0), 1.0),
                                       (__import__("springgrasp").TendonFinger(r1=0.3, r2=0.15), 0.5)],
                         ids=["four-bar", "tendon"])
def test_pymunk_fingers_rest_where_the_transmission_balances_the_spring(finger, K):
    """The four-bar and the tendon finger in pymunk, theta1 locked and nothing touching: the distal
    joint comes to rest where the transmission's T2 = m21 Ta + m22 K dgamma vanishes (Eqs. T2, T3;
    the four-bar with a rest angle of 60 deg, so that the root is inside the joint range).
    Measured: 6e-11 rad (four-bar), 4e-10 rad (tendon)."""
    import dataclasses

    from scipy.optimize import brentq

    from springgrasp.equilibrium import transmission_torques
    from springgrasp.kinematics import solve_linkage
    from springgrasp.sim.finger_models import has_linkage
    from springgrasp.sim.pymunk_gripper import PymunkGripper
    from springgrasp.sim.run import _initial_state

    t1, Ta = 0.9, 1.0
    init = dataclasses.replace(_initial_state(0.6, 1.0, finger, 0.1, True), theta1=t1)
    if has_linkage(finger):
        pose = solve_linkage(t1, 0.6, finger)
        init = dataclasses.replace(init, phi1=float(pose.phi1), gamma=float(pose.gamma))
    grip = PymunkGripper(finger, K, 0.5, 0.1, SimParams(fixed_object=True), (0.0, 50.0), init)
    grip.space.add(grip.pm.RotaryLimitJoint(grip.space.static_body, grip.b_prox, t1, t1))
    grip.set_load(K, Ta)
    grip.step(20000)
    assert grip.max_speed() < 1e-6
    T2 = lambda x: float((lambda m: m[2] * Ta + m[3] * K * m[4])(transmission_torques(t1, x, finger)))  # noqa: E731
    assert grip.theta2() == pytest.approx(brentq(T2, 0.05, 3.0), abs=1e-6)
    assert grip.theta1() == pytest.approx(t1, abs=1e-9)


@requires_pymunk
@pytest.mark.parametrize("finger", [__import__("springgrasp").FourBarFinger(),
                                    __import__("springgrasp").TendonFinger(r1=0.3, r2=0.15)], ids=["four-bar", "tendon"])
def test_pymunk_closing_runs_for_the_other_fingers(finger):
    from springgrasp.sim.model import theta2_limits
    from springgrasp.sim.run import OUTCOMES

    r = simulate(1.2, 1.5, finger, K=0.5, params=STUDY)
    assert r.outcome in OUTCOMES and r.outcome != "infeasible"
    lo, hi = theta2_limits(finger)
    assert lo - 1e-3 <= r.theta2 <= hi + 1e-3 and 0.0 < r.p2 <= finger.L2 + 1e-3

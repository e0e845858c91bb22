"""The statics of the MuJoCo fingers with both joints locked: the torques that hold theta1 and
theta2 are the transmission's joint torques ``T1 = m11 Ta + m12 Tk`` and ``T2 = m21 Ta + m22 Tk``
(:func:`springgrasp.equilibrium.transmission_torques`, Eq. 1 by virtual work), for the paper's
finger (spring between links a and b), the four-bar finger (spring at the distal joint) and the
tendon finger (a fixed tendon over both joints).

The locks are MuJoCo joint equalities added to the model of the simulation (the object held far
away, so nothing touches); the closing runs until every joint speed is below 1e-6 rad/s and the
lock torques are read from the constraint forces of the two equality rows.  The locks are soft
(``solref``), so the pose ends a few 1e-5 rad from the commanded one: the transmission is
evaluated at the pose MuJoCo reached.  The loop closure of the linkage is soft as well; this is what
separates the two by up to 7.7e-4 N m at these poses (the paper's finger, K = 2, Ta = 1; 1.3e-4 N m
for the four-bar, K = 0.5; 5e-9 N m for the tendon finger, which has no loop), inside the 1e-3 N m
of the check.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.equilibrium import transmission_torques
from markers import requires_mujoco

pytestmark = requires_mujoco

#: Nine poses (theta1, theta2) [rad] spread over the closing range, 60 deg (where Eqs. 9-10 are
#: 0/0 for Table 1) among them.
POSES = [(0.4 + 0.12 * k, t2) for k, t2 in enumerate(np.radians([10.0, 30.0, 45.0, 60.0, 75.0, 90.0, 105.0,
                                                                 120.0, 135.0]))]
FINGERS = {"paper": (sg.TABLE1, 2.0), "four-bar": (sg.FourBarFinger(), 0.5),
           "tendon": (sg.TendonFinger(r1=0.3, r2=0.15), 0.5)}
TOL = 1e-3  # N m


def _locked(finger, K, Ta, theta1, theta2):
    """(lock torque on theta1, on theta2, theta1, theta2 reached) of the locked finger at rest."""
    import mujoco

    from springgrasp.kinematics import solve_linkage
    from springgrasp.sim.finger_models import has_linkage
    from springgrasp.sim.model import SimParams, build_mjcf, spring_reference

    xml = build_mjcf(finger, K=K, mu=0.5, r_obj=0.1, params=SimParams(fixed_object=True), object_pos=(0.0, 50.0))
    locks = (f'<joint name="lock1" joint1="R_theta1" polycoef="{float(theta1)!r} 0 0 0 0"/>'
             f'<joint name="lock2" joint1="R_theta2" polycoef="{float(theta2)!r} 0 0 0 0"/>')
    assert xml.count("<equality>") == 1
    m = mujoco.MjModel.from_xml_string(xml.replace("<equality>", "<equality>\n    " + locks))
    d = mujoco.MjData(m)
    q = lambda n: m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]  # noqa: E731
    d.qpos[q("R_theta1")], d.qpos[q("R_theta2")] = theta1, theta2
    if has_linkage(finger):  # the a-b dyad assembled at the pose (as springgrasp.sim.run poses it)
        lk = getattr(finger, "linkage", finger)
        pose = solve_linkage(theta1, theta2, lk)
        ref = spring_reference(lk)
        qg = lk.gamma_sign * (float(pose.gamma) - lk.gamma_offset)
        d.qpos[q("R_phi1")], d.qpos[q("R_gamma")] = float(pose.phi1), ref + math.remainder(qg - ref, 2 * math.pi)
    d.ctrl[:] = Ta
    for _ in range(20):
        mujoco.mj_step(m, d, 250)
        if np.abs(d.qvel).max() < 1e-6:
            break
    assert np.abs(d.qvel).max() < 1e-6, "the locked finger did not come to rest"
    mujoco.mj_forward(m, d)
    eq = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, n): n for n in ("lock1", "lock2")}
    f = {eq[int(d.efc_id[r])]: float(d.efc_force[r]) for r in range(d.nefc)
         if d.efc_type[r] == mujoco.mjtConstraint.mjCNSTR_EQUALITY and int(d.efc_id[r]) in eq}
    return f["lock1"], f["lock2"], float(d.qpos[q("R_theta1")]), float(d.qpos[q("R_theta2")])


@pytest.mark.parametrize("name", list(FINGERS))
def test_lock_torques_are_the_transmission_torques(name):
    finger, K = FINGERS[name]
    Ta = 1.0
    err = []
    for theta1, theta2 in POSES:
        f1, f2, t1, t2 = _locked(finger, K, Ta, theta1, theta2)
        assert abs(t1 - theta1) < 1e-3 and abs(t2 - theta2) < 1e-3  # the locks hold
        m11, m12, m21, m22, dg, ok = transmission_torques(t1, t2, finger)
        assert bool(ok)
        T1, T2 = float(m11 * Ta + m12 * K * dg), float(m21 * Ta + m22 * K * dg)
        # the locks hold the joints against the transmission: their torques are -T1, -T2
        err.append((abs(f1 + T1), abs(f2 + T2)))
    assert np.max(err) < TOL, f"{name}: lock torques differ from T1, T2 by up to {np.max(err):.2e} N m"


def test_lock_check_fails_on_a_wrong_transmission():
    """The comparison can fail: the four-bar's lock torques against the paper's finger's transmission."""
    finger, K = FINGERS["four-bar"]
    f1, f2, t1, t2 = _locked(finger, K, 1.0, *POSES[4])
    m11, m12, m21, m22, dg, _ = transmission_torques(t1, t2, sg.TABLE1)
    assert abs(f2 + float(m21 + m22 * K * dg)) > 10 * TOL

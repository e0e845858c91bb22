"""Statics (Eqs. 1-2, 5-11) with independent cross-checks: a world-frame moment
balance of the phalanges, and virtual work along displacements computed by a
scipy solution of the loop equation (no code shared with the library)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.kinematics import j2_entries, j2_matrix, solve_linkage
from springgrasp.statics import (
    contact_forces, contact_forces_chain, friction_lever, finger_statics, j0_matrix,
    joint_torques, spring_torque, stiffness_for_ratio, torque_ratio,
)
from independent import forward_phi34
from strategies import closed_geometry_and_pose

forces = st.tuples(st.floats(0.1, 3.0), st.floats(-3.0, 3.0))  # Ta, Tk
contacts = st.tuples(st.floats(0.05, 1.0), st.floats(0.05, 1.0), st.floats(0.0, 1.0))  # p1/L1, p2/L2, mu


def _rot90(v):
    return np.array([-v[1], v[0]])


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def _usable(X, limit=1e3):
    return all(np.isfinite(x) and abs(x) < limit for x in X) and abs(X[0] * X[3] - X[2] * X[1]) > 1e-3


def test_j0_matches_eq2():
    J0 = j0_matrix(0.4, 0.9, 0.3, 0.5, TABLE1)
    G = math.cos(0.3) + 0.5 * math.sin(0.3)
    np.testing.assert_allclose(J0, [[0.4, 0.0], [0.9 + 1.5 * G, 0.9]])


@given(closed_geometry_and_pose(), forces, contacts)
def test_eq5_equals_matrix_chain_eq1(case, tt, cc):
    g, t1, t2 = case
    Ta, Tk = tt
    p1, p2, mu = cc[0] * g.L1, cc[1] * g.L2, cc[2]
    pose = solve_linkage(t1, t2, g)
    X = j2_entries(pose, g)
    if not _usable(X):
        return
    F1, F2 = contact_forces(Ta, Tk, p1, p2, t2, mu, *X, g)
    chain = contact_forces_chain(Ta, Tk, p1, p2, t2, mu, j2_matrix(pose, g), g)
    scale = 1 + abs(F1) + abs(F2)
    np.testing.assert_allclose(chain, [F1, F2], rtol=1e-9, atol=1e-9 * scale)


@given(closed_geometry_and_pose(), forces, contacts)
def test_eq5_and_eqs9_10_against_world_frame_moment_balance(case, tt, cc):
    """Forces of Eq. 5 (normal + friction towards the distal tip) must produce,
    about O2 and about O1, exactly the joint torques T2 and T1 of Eqs. 9-10."""
    g, t1, t2 = case
    Ta, Tk = tt
    p1, p2, mu = cc[0] * g.L1, cc[1] * g.L2, cc[2]
    X = j2_entries(solve_linkage(t1, t2, g), g)
    if not _usable(X):
        return
    F1, F2 = contact_forces(Ta, Tk, p1, p2, t2, mu, *X, g)
    T1, T2 = joint_torques(Ta, Tk, *X)
    u1 = np.array([math.cos(t1), math.sin(t1)])
    u2 = np.array([math.cos(t1 + t2), math.sin(t1 + t2)])
    f1_vec = F1 * _rot90(u1)
    f2_vec = F2 * (_rot90(u2) + mu * u2)
    r1 = p1 * u1
    r2_o2 = p2 * u2
    r2_o1 = g.L1 * u1 + r2_o2
    scale = 1 + abs(T1) + abs(T2)
    assert math.isclose(_cross(r2_o2, f2_vec), T2, abs_tol=1e-9 * scale)
    assert math.isclose(_cross(r1, f1_vec) + _cross(r2_o1, f2_vec), T1, abs_tol=1e-9 * scale)




@given(closed_geometry_and_pose(), forces, contacts, st.sampled_from([(1.0, 0.0), (0.0, 1.0), (0.6, -0.8)]))
def test_virtual_work(case, tt, cc, direction):
    """Ta dq1 + Tk dq2 = sum of contact forces times contact-point displacements,
    q1 = phi1, q2 = phi1 - phi2 (Eq. 3c), displacements from a scipy solution of
    the loop equation."""
    g, t1, t2 = case
    Ta, Tk = tt
    p1, p2, mu = cc[0] * g.L1, cc[1] * g.L2, cc[2]
    pose = solve_linkage(t1, t2, g)
    X = j2_entries(pose, g)
    if not _usable(X, limit=30):  # near a pole of J2 the finite differences lose accuracy
        return
    F1, F2 = contact_forces(Ta, Tk, p1, p2, t2, mu, *X, g)
    h = 1e-6
    dq1, dq2 = direction[0] * h, direction[1] * h
    guess = [float(pose.phi3), float(pose.phi4)]
    out = []
    for s in (1, -1):
        phi3, phi4 = forward_phi34(g, pose.phi1 + s * dq1, pose.phi2 + s * (dq1 - dq2), guess)
        out.append((phi4, phi3 - phi4))  # theta1, theta2 up to a constant
    dth1 = (out[0][0] - out[1][0]) / 2
    dth2 = (out[0][1] - out[1][1]) / 2
    # velocity of the material contact points (planar rigid-body kinematics)
    u1 = np.array([math.cos(t1), math.sin(t1)])
    u2 = np.array([math.cos(t1 + t2), math.sin(t1 + t2)])
    v1 = dth1 * _rot90(p1 * u1)
    v2 = dth1 * _rot90(g.L1 * u1 + p2 * u2) + dth2 * _rot90(p2 * u2)
    work_contacts = F1 * _rot90(u1) @ v1 + F2 * (_rot90(u2) + mu * u2) @ v2
    work_inputs = Ta * dq1 + Tk * dq2
    scale = h * (1 + abs(F1) + abs(F2)) * (1 + g.L1 + g.L2) * (1 + max(abs(x) for x in X))
    # central differences, h = 1e-6: O(h^3) truncation against O(h) work
    assert abs(work_contacts - work_inputs) < 1e-5 * scale


@given(closed_geometry_and_pose(d_zero=True), forces)
def test_d_zero_gives_T1_equal_Ta(case, tt):
    g, t1, t2 = case
    X = j2_entries(solve_linkage(t1, t2, g), g)
    if not _usable(X):
        return
    T1, _ = joint_torques(tt[0], tt[1], *X)
    assert math.isclose(T1, tt[0], rel_tol=1e-8, abs_tol=1e-8)


@given(closed_geometry_and_pose(), st.floats(0.05, 0.95), st.floats(0.1, 3.0))
def test_eq11_realises_R_and_is_proportional_to_Ta(case, R, Ta):
    g, t1, t2 = case
    pose = solve_linkage(t1, t2, g)
    X = j2_entries(pose, g)
    if not _usable(X) or abs(math.remainder(pose.gamma - g.gamma0, 2 * math.pi)) < 1e-3:
        return
    K = stiffness_for_ratio(R, Ta, pose.gamma, *X, g)  # Eq. 11
    if not np.isfinite(K) or abs(K) > 1e6:
        return
    Tk = spring_torque(K, pose.gamma, g)  # Eq. 6
    T1, T2 = joint_torques(Ta, Tk, *X)  # Eqs. 9-10
    assert math.isclose(torque_ratio(T1, T2), R, rel_tol=1e-7, abs_tol=1e-9)  # Eq. 7
    assert math.isclose(stiffness_for_ratio(R, 2 * Ta, pose.gamma, *X, g), 2 * K, rel_tol=1e-12)


def test_eq8_form_of_the_forces():
    """Eq. 8: F1 = T1/p1 (1 - R (p2 + L1 G)/p2), F2 = T1 R / p2."""
    th1, th2, p1, p2, mu = 0.7, 0.9, 0.6, 1.1, 0.3
    s = finger_statics(th1, th2, p1, p2, TABLE1, K=0.8, Ta=1.0, mu=mu)
    G = friction_lever(th2, mu)
    assert math.isclose(s["F1"], s["T1"] / p1 * (1 - s["R"] * (p2 + TABLE1.L1 * G) / p2), rel_tol=1e-12)
    assert math.isclose(s["F2"], s["T1"] * s["R"] / p2, rel_tol=1e-12)


def test_spring_torque_eq6_and_wrap():
    assert math.isclose(spring_torque(2.0, math.radians(100.0), TABLE1), 2.0 * math.radians(10.0))
    # gamma - gamma0 is wrapped to (-pi, pi]
    assert math.isclose(spring_torque(1.0, math.radians(-170.0), TABLE1), math.radians(100.0))


def test_spring_is_restoring_with_default_sign():
    """With gamma_sign = +1, gamma = phi2 - phi1 decreases when q2 = phi1 - phi2 grows,
    so T_k = K (gamma - gamma0) is the generalised force -dV/dq2 of V = K(gamma-gamma0)^2/2."""
    pose = solve_linkage(0.6, 0.5, TABLE1)
    dgamma_dq2 = -TABLE1.gamma_sign
    K = 1.7
    dV_dq2 = K * (pose.gamma - TABLE1.gamma0) * dgamma_dq2
    assert math.isclose(spring_torque(K, pose.gamma, TABLE1), -dV_dq2)


@pytest.mark.parametrize("name,kwargs", [
    ("mu", dict(mu=-0.1)), ("mu", dict(mu=float("nan"))), ("p1", dict(p1=float("inf"))), ("theta2", dict(theta2="a")),
])
def test_bad_input(name, kwargs):
    args = dict(p1=0.5, p2=1.0, theta2=0.5, mu=0.5)
    args.update(kwargs)
    with pytest.raises(InvalidParameterError, match=name):
        j0_matrix(args["p1"], args["p2"], args["theta2"], args["mu"])
    with pytest.raises(InvalidParameterError, match="K"):
        spring_torque(float("nan"), 1.0)


@given(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0), st.floats(0.0, 2.0))
def test_friction_factors_are_one_family(t1, t2, mu):
    # G (below Eq. 5), C_F1 (Eq. 13) and C_F2 (Eq. 14) are cos x + m sin x at x = theta2,
    # theta1 and theta1 + theta2 with m = mu, mu, -mu; the private kernels take either sign of mu
    from springgrasp.statics import _c_f1, _friction_lever, c_f1, c_f2

    assert float(friction_lever(t2, mu)) == pytest.approx(float(c_f1(t2, mu)), abs=1e-12)
    assert float(c_f2(t1, t2, mu)) == pytest.approx(float(_c_f1(np.float64(t1 + t2), -mu)), abs=1e-12)
    assert float(_friction_lever(np.float64(t2), -mu)) == pytest.approx(math.cos(t2) - mu * math.sin(t2), abs=1e-12)
    assert float(friction_lever(t2, mu)) == pytest.approx(math.hypot(1.0, mu) * math.cos(t2 - math.atan(mu)), abs=1e-12)

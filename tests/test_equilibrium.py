"""Equilibrium curves (Eqs. 15-17), their residuals, the well-conditioned joint
torques, the theta1 rules and the contact trajectories (Eq. 18)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.statics import c_f1, c_f2, friction_lever
from springgrasp.equilibrium import (
    c_zero_trajectory,
    eq15_5point,
    eq16_4point,
    eq17_3point,
    equilibrium_curve,
    equilibrium_residual,
    grasp_theta1,
    residual_coefficients,
    theta1_palm_contact,
    theta1_two_phalanges,
    trajectory,
    trajectory_invariant,
    trajectory_theta2_at,
    trajectory_through,
    transmission_torques,
)
from springgrasp.kinematics import j2_entries, solve_linkage
from springgrasp.statics import contact_forces, joint_torques, spring_torque

from strategies import closed_geometry_and_pose

TH2 = np.linspace(0.05, 2.25, 120)  # avoids the 0/0 of Eq. (3b) at theta2 = 60 deg exactly


def _statics(theta1, theta2, K, Ta, p1, p2, mu, g=TABLE1):
    pose = solve_linkage(theta1, theta2, g)
    X1, Y1, X2, Y2 = j2_entries(pose, g)
    Tk = spring_torque(K, pose.gamma, g)
    T1, T2 = joint_torques(Ta, Tk, X1, Y1, X2, Y2)
    F1, F2 = contact_forces(Ta, Tk, p1, p2, theta2, mu, X1, Y1, X2, Y2, g)
    return T1, T2, F1, F2


# --------------------------------------------------------------------------- torques
@given(closed_geometry_and_pose(), st.floats(-5, 5), st.floats(0.1, 3))
def test_transmission_torques_equal_eqs_9_10(gp, K, Ta):
    g, th1, th2 = gp
    pose = solve_linkage(th1, th2, g)
    X1, Y1, X2, Y2 = j2_entries(pose, g)
    # Eqs. (9)-(10) are 0/0 where L1 and c are parallel and ill-conditioned near it
    if not (np.all(np.isfinite([X1, Y1, X2, Y2])) and max(abs(X1), abs(Y1), abs(X2), abs(Y2)) < 1e3):
        return
    Tk = spring_torque(K, pose.gamma, g)
    T1, T2 = joint_torques(Ta, Tk, X1, Y1, X2, Y2)
    m11, m12, m21, m22, dg, ok = transmission_torques(th1, th2, g)
    if not ok:
        return
    assert np.isclose(m11 * Ta + m12 * K * dg, T1, rtol=1e-6, atol=1e-9 * (abs(Ta) + abs(Tk)))
    assert np.isclose(m21 * Ta + m22 * K * dg, T2, rtol=1e-6, atol=1e-6 * (abs(Ta) + abs(Tk)))


def test_d_zero_gives_T1_equal_Ta():
    m11, m12, m21, m22, dg, ok = transmission_torques(0.4, TH2, TABLE1)
    assert ok.all()
    np.testing.assert_allclose(m11, 1.0, atol=1e-12)
    np.testing.assert_allclose(m12, 0.0, atol=1e-12)


def test_torques_regular_where_eq_3b_is_0_over_0():
    """Table 1: phi3 = phi4 at theta2 = 60 deg (psi = 120 deg).  The mechanism is
    regular there, Eq. (3b) is not: the J2 route returns noise exactly there."""
    t = np.pi / 3 + np.array([-1e-4, 0.0, 1e-4])
    m11, m12, m21, m22, dg, ok = transmission_torques(0.5, t, TABLE1)
    T2 = m21 + m22 * 2.0 * dg
    assert ok.all()
    assert abs(T2[1] - 0.5 * (T2[0] + T2[2])) < 1e-6
    T1s, T2s, _, _ = _statics(0.5, t, 2.0, 1.0, 1.0, 1.0, 0.5)
    assert abs(T2s[0] - T2[0]) < 1e-6 and abs(T2s[2] - T2[2]) < 1e-6
    assert abs(T2s[1] - T2[1]) > 0.1  # the documented defect of the X/Y formulation at the point itself


# --------------------------------------------------------------------------- 3-point, Eq. 17
@pytest.mark.parametrize("K,Ta,mu", [(0.5, 1.0, 0.5), (2.0, 1.0, 0.2), (3.0, 1.5, 0.5), (2.0, 0.5, -0.5)])
def test_eq17_is_zero_set_of_F1(K, Ta, mu):
    th1 = 0.6
    e = equilibrium_curve(TH2, None, "3-point", K=K, Ta=Ta, mu=mu)
    lit = eq17_3point(th1, TH2, K=K, Ta=Ta, mu=mu)
    np.testing.assert_allclose(e, lit, rtol=1e-7, atol=1e-9)
    # the residual p2 (T1 - T2) - L1 G T2 vanishes exactly on Eq. (17) ...
    m11, m12, m21, m22, dg, _ = transmission_torques(th1, TH2)
    T1, T2 = m11 * Ta + m12 * K * dg, m21 * Ta + m22 * K * dg
    G = np.cos(TH2) + mu * np.sin(TH2)
    fin = np.isfinite(e) & (np.abs(e) < 1e3)
    res = e * (T1 - T2) - TABLE1.L1 * G * T2
    assert np.all(np.abs(res[fin]) <= 1e-9 * (1 + np.abs(e[fin])))
    # ... and equals p1 p2 F1 of Eq. (5) everywhere
    p2 = np.linspace(0.1, 1.9, TH2.size)
    p1 = 0.7
    if mu >= 0:
        _, _, F1, _ = _statics(th1, TH2, K, Ta, p1, p2, mu)
        Q = equilibrium_residual(TH2, p2, None, "3-point", K=K, Ta=Ta, mu=mu)
        np.testing.assert_allclose(Q, p1 * p2 * F1, rtol=1e-7, atol=1e-9)
        np.testing.assert_allclose(Q, p2 * (T1 - T2) - TABLE1.L1 * G * T2, rtol=1e-9, atol=1e-12)


def test_eq17_residual_changes_sign_only_across_the_curve():
    K = 2.0
    e = equilibrium_curve(TH2, grasp_type="3-point", K=K)
    inside = (e > 0.05) & (e < 1.95)
    assert inside.sum() > 10
    above = equilibrium_residual(TH2[inside], e[inside] + 0.01, grasp_type="3-point", K=K)
    below = equilibrium_residual(TH2[inside], e[inside] - 0.01, grasp_type="3-point", K=K)
    assert np.all(np.sign(above) == -np.sign(below))


def test_3point_independent_of_theta1_when_d_zero():
    a = equilibrium_curve(TH2, grasp_type="3-point", K=2.0, theta1_rule=0.2)
    b = equilibrium_curve(TH2, grasp_type="3-point", K=2.0, theta1_rule=1.1)
    np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)
    g = TABLE1.replace(d=0.2, alpha_deg=180.0)
    a = equilibrium_curve(TH2, g, "3-point", K=2.0, theta1_rule=0.2)
    b = equilibrium_curve(TH2, g, "3-point", K=2.0, theta1_rule=1.1)
    assert np.nanmax(np.abs(a - b)) > 1e-3


# --------------------------------------------------------------------------- 4-point, Eq. 16
@pytest.mark.parametrize("K,Ta,mu,r", [(1.0, 1.0, 0.5, 1.5), (2.7, 1.0, 0.5, 1.5), (3.0, 1.5, 0.2, 2.0), (2.0, 1.0, 0.0, 1.0)])
def test_eq16_is_zero_set_of_the_object_force(K, Ta, mu, r):
    th1 = theta1_two_phalanges(TH2, TABLE1, r)
    e = equilibrium_curve(TH2, None, "4-point", K=K, Ta=Ta, mu=mu, r_obj=r)
    lit = eq16_4point(th1, TH2, K=K, Ta=Ta, mu=mu)
    np.testing.assert_allclose(e, lit, rtol=1e-7, atol=1e-9)
    # F1 C_F1 + F2 C_F2 = 0 (F_palm = 0, Eq. 12) exactly on Eq. (16), with p1 = L1 - p2
    fin = np.isfinite(e) & (e > 0.01) & (e < TABLE1.L1 - 0.01)
    p2 = e[fin]
    _, _, F1, F2 = _statics(th1[fin], TH2[fin], K, Ta, TABLE1.L1 - p2, p2, mu)
    Fy = F1 * c_f1(th1[fin], mu) + F2 * c_f2(th1[fin], TH2[fin], mu)
    scale = np.abs(F1) + np.abs(F2)
    np.testing.assert_allclose(Fy / scale, 0.0, atol=1e-9)
    # and the residual is p1 p2 (F1 C_F1 + F2 C_F2) off the curve
    q2 = np.linspace(0.1, 1.4, TH2.size)
    _, _, F1, F2 = _statics(th1, TH2, K, Ta, TABLE1.L1 - q2, q2, mu)
    Q = equilibrium_residual(TH2, q2, None, "4-point", K=K, Ta=Ta, mu=mu, r_obj=r)
    ref = (TABLE1.L1 - q2) * q2 * (F1 * c_f1(th1, mu) + F2 * c_f2(th1, TH2, mu))
    np.testing.assert_allclose(Q, ref, rtol=1e-7, atol=1e-9)


def test_5point_is_eq15():
    assert eq15_5point() == pytest.approx(TABLE1.L1 - TABLE1.L0)
    e = equilibrium_curve(TH2, grasp_type="5-point", K=[[0.5], [3.0]])
    np.testing.assert_allclose(e, TABLE1.L1 - TABLE1.L0)


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point", "5-point"])
def test_equilibria_depend_on_K_only_through_K_over_Ta(grasp_type):
    for Ta in (0.5, 1.5):
        a = equilibrium_curve(TH2, grasp_type=grasp_type, K=2.0 * Ta, Ta=Ta)
        b = equilibrium_curve(TH2, grasp_type=grasp_type, K=2.0, Ta=1.0)
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
        qa = equilibrium_residual(TH2, 0.8, grasp_type=grasp_type, K=2.0 * Ta, Ta=Ta)
        qb = equilibrium_residual(TH2, 0.8, grasp_type=grasp_type, K=2.0, Ta=1.0)
        np.testing.assert_allclose(qa, Ta * qb, rtol=1e-12, atol=1e-12)


def test_coefficients_linear_in_k():
    co = residual_coefficients(TH2, None, "4-point")
    A, B = co.at([1.0, 2.0, 3.0])
    np.testing.assert_allclose(A[1], 0.5 * (A[0] + A[2]), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(B[1], 0.5 * (B[0] + B[2]), rtol=1e-12, atol=1e-12)


# --------------------------------------------------------------------------- theta1 rules
def test_theta1_palm_rule_touches_palm_and_distal_line():
    r = 1.5
    t2 = np.linspace(0.9, 2.2, 30)
    t1 = theta1_palm_contact(t2, TABLE1, r)
    g = TABLE1
    o2 = np.stack([g.L0 + g.L1 * np.cos(t1), g.L1 * np.sin(t1)])
    centre = np.array([0.0, r])[:, None]
    n2 = np.stack([-np.sin(t1 + t2), np.cos(t1 + t2)])  # inner normal of the distal phalanx
    np.testing.assert_allclose(np.sum((centre - o2) * n2, axis=0), r, atol=1e-12)


def test_theta1_tangent_rule_touches_both_lines_on_symmetry_line():
    r = 1.5
    t2 = np.linspace(0.1, 1.5, 30)
    t1 = theta1_two_phalanges(t2, TABLE1, r)
    g = TABLE1
    p1 = g.L1 - r * np.tan(t2 / 2)
    centre = np.stack([g.L0 + p1 * np.cos(t1) - r * np.sin(t1), p1 * np.sin(t1) + r * np.cos(t1)])
    np.testing.assert_allclose(centre[0], 0.0, atol=1e-12)  # on the symmetry line (Eq. 19)
    o2 = np.stack([g.L0 + g.L1 * np.cos(t1), g.L1 * np.sin(t1)])
    n2 = np.stack([-np.sin(t1 + t2), np.cos(t1 + t2)])
    np.testing.assert_allclose(np.sum((centre - o2) * n2, axis=0), r, atol=1e-12)  # tangent to the distal line
    # 5-point pose (Eqs. 22-23): theta1 = acos((r^2 - L0^2)/(r^2 + L0^2)) where cos theta2 = Eq. 23
    c2 = (r**2 - (g.L1 - g.L0) ** 2) / ((g.L1 - g.L0) ** 2 + r**2)
    t5 = theta1_two_phalanges(np.arccos(c2), g, r)
    assert math.cos(float(t5)) == pytest.approx((r**2 - g.L0**2) / (r**2 + g.L0**2), abs=1e-12)


def test_theta1_rules_options():
    t2 = np.array([0.3, 1.0])
    np.testing.assert_allclose(grasp_theta1(t2, None, "4-point", theta1_rule=0.7), 0.7)
    np.testing.assert_allclose(grasp_theta1(t2, None, "4-point", theta1_rule=lambda t: 2 * t), 2 * t2)
    np.testing.assert_allclose(grasp_theta1(t2, None, "4-point"), theta1_two_phalanges(t2))
    np.testing.assert_allclose(grasp_theta1(t2, None, "3-point"), theta1_palm_contact(t2))


# --------------------------------------------------------------------------- trajectories, Eq. 18
@given(st.floats(0.0, 3.0), st.floats(0.01, 2.0), st.floats(0.0, 3.0))
def test_eq18_trajectory_through_initial_state(t_i, p_i, t):
    C = float(trajectory_invariant(t_i, p_i))
    if C < 0:
        with pytest.raises(InvalidParameterError):
            trajectory_through(t_i, p_i, t)
        return
    p = float(trajectory_through(t_i, p_i, t))
    L1 = TABLE1.L1
    # Eq. 18: p2^2 - p2i^2 + 2 L1 (p2 cos t2 - p2i cos t2i) = 0
    assert p**2 - p_i**2 + 2 * L1 * (p * math.cos(t) - p_i * math.cos(t_i)) == pytest.approx(0.0, abs=1e-9)
    assert p >= 0
    assert float(trajectory_through(t_i, p_i, t_i)) == pytest.approx(p_i, rel=1e-9)


def test_trajectories_increase_and_c_zero():
    t = np.linspace(0, 3.1, 400)
    for C in (0.0, 0.01, 1.0, 8.0):
        p = trajectory(t, C)
        assert np.all(np.diff(p) >= -1e-12)
    np.testing.assert_allclose(trajectory(t, 0.0), np.maximum(0, -2 * TABLE1.L1 * np.cos(t)), atol=1e-12)
    np.testing.assert_allclose(c_zero_trajectory(t), np.maximum(0, -2 * TABLE1.L1 * np.cos(t)))
    # arccos(-L2 / (2 L1)) is where C = 0 reaches L2 (limit of Eq. 63)
    assert float(trajectory_theta2_at(TABLE1.L2, 0.0)) == pytest.approx(math.acos(-TABLE1.L2 / (2 * TABLE1.L1)))


# --------------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "call,param",
    [
        (lambda: equilibrium_curve(TH2, grasp_type="6-point", K=1.0), "grasp_type"),
        (lambda: equilibrium_curve([0.1, np.nan], K=1.0), "theta2"),
        (lambda: equilibrium_curve(TH2, K=np.inf), "K"),
        (lambda: equilibrium_curve(TH2, K=1.0, Ta=0.0), "Ta"),
        (lambda: equilibrium_curve(TH2, K=1.0, mu="a"), "mu"),
        (lambda: equilibrium_curve(TH2, grasp_type="4-point", K=1.0, r_obj=-1.0), "r_obj"),
        (lambda: equilibrium_curve(TH2, grasp_type="4-point", K=1.0, theta1_rule="foo"), "theta1_rule"),
        (lambda: equilibrium_curve(TH2, grasp_type="4-point", K=1.0, theta1_rule=[1.0, 2.0]), "theta1_rule"),
        (lambda: equilibrium_residual(TH2, "x", K=1.0), "p2"),
        (lambda: trajectory(TH2, -1.0), "C"),
        (lambda: friction_lever(0.1, None), "mu"),
    ],
)
def test_invalid_input_names_parameter(call, param):
    with pytest.raises(InvalidParameterError) as ei:
        call()
    assert ei.value.parameter == param


_anyfloat = st.floats(allow_nan=True, allow_infinity=True, width=64)


@given(
    theta2=st.one_of(st.floats(0.0, math.pi), _anyfloat),
    p2=st.one_of(st.floats(0.0, 2.0), _anyfloat),
    K=st.one_of(st.floats(-20, 20), _anyfloat),
    Ta=st.one_of(st.floats(0.01, 5), _anyfloat),
    mu=st.one_of(st.floats(-1, 1), _anyfloat),
    r=st.one_of(st.floats(0.2, 4), _anyfloat),
    grasp_type=st.sampled_from(["3-point", "4-point", "5-point"]),
)
def test_fuzz_only_invalid_parameter_errors_and_no_silent_nan(theta2, p2, K, Ta, mu, r, grasp_type):
    try:
        e = equilibrium_curve(theta2, None, grasp_type, K=K, Ta=Ta, mu=mu, r_obj=r)
        q = equilibrium_residual(theta2, p2, None, grasp_type, K=K, Ta=Ta, mu=mu, r_obj=r)
    except InvalidParameterError:
        return
    # NaN never comes back silently (a pose where the linkage cannot close raises
    # LinkageError, an InvalidParameterError); e may be +-inf only at a pole
    assert not np.isnan(q)
    assert not np.isnan(e)
    assert np.isfinite(q)


def test_residual_refuses_a_motor_torque_that_overflows():
    """A motor torque near the largest float would make the residual infinite: refused, naming Ta."""
    with pytest.raises(InvalidParameterError) as ei:
        equilibrium_residual(0.0, 0.0, None, "4-point", K=0.0, Ta=9.746282910202822e307, mu=1.0, r_obj=1.0)
    assert ei.value.parameter == "Ta"

"""Loop closure (Eq. 4) and J2 (Eq. 3b), with cross-checks that share no code
with springgrasp.kinematics: a scipy solution of the complex loop equation
(forward kinematics) differentiated by central differences."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given

from springgrasp import TABLE1, InvalidParameterError, LinkageError
from springgrasp.kinematics import (
    f3, f4, j2_entries, j2_matrix, loop_closure_residual, solve_linkage, wrap_angle,
)

from independent import forward_phi34
from strategies import closed_geometry_and_pose




def test_table1_closes_over_working_range():
    th2 = np.radians(np.linspace(0, 90, 91))
    pose = solve_linkage(0.6, th2, TABLE1)
    assert pose.closes.all()
    assert np.max(np.abs(loop_closure_residual(pose, TABLE1))) < 1e-12


def test_linkage_error_names_pose():
    # psi_sign = -1 cannot close the Table 1 linkage at theta2 = 90 deg
    g = TABLE1.replace(psi_sign=-1)
    with pytest.raises(LinkageError, match="cannot close at theta1"):
        solve_linkage(0.6, math.radians(90), g)
    pose = solve_linkage(0.6, math.radians(90), g, strict=False)
    assert not pose.closes and np.isnan(pose.gamma)
    assert issubclass(LinkageError, InvalidParameterError) and issubclass(LinkageError, ValueError)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), "x"])
def test_bad_pose_input(bad):
    with pytest.raises(InvalidParameterError, match="theta2"):
        solve_linkage(0.5, bad)


@given(closed_geometry_and_pose())
def test_loop_closes_and_f3_f4_vanish(case):
    g, t1, t2 = case
    pose = solve_linkage(t1, t2, g)
    assert abs(loop_closure_residual(pose, g)) < 1e-10
    scale = (g.a + g.b + g.c + g.d + g.L1) ** 2
    assert abs(f3(pose.phi1, pose.phi2, pose.phi3, g)) < 1e-10 * scale  # Eq. 4a
    assert abs(f4(pose.phi1, pose.phi2, pose.phi4, g)) < 1e-10 * scale  # Eq. 4b
    assert math.isclose(pose.phi4, wrap_angle(t1), abs_tol=1e-12)
    # the branch is the sign of (A - M) x (B - A)
    m = g.d * np.exp(1j * g.alpha)
    A = m + g.a * np.exp(1j * pose.phi1)
    B = A + g.b * np.exp(1j * pose.phi2)
    assert np.sign(((A - m).conjugate() * (B - A)).imag) == g.branch


@given(closed_geometry_and_pose())
def test_j2_against_finite_differences_of_forward_kinematics(case):
    g, t1, t2 = case
    pose = solve_linkage(t1, t2, g)
    X1, Y1, X2, Y2 = j2_entries(pose, g)
    big = max(abs(X1), abs(Y1), abs(X2), abs(Y2))
    if not np.all(np.isfinite([X1, Y1, X2, Y2])) or big > 30:
        return  # near a pole of J2 (a dead point of the loop) central differences lose their accuracy
    h = 1e-6 / (1 + big)
    guess = [float(pose.phi3), float(pose.phi4)]
    cols = []
    for dp1, dp2 in ((h, 0.0), (0.0, h)):
        plus = forward_phi34(g, pose.phi1 + dp1, pose.phi2 + dp2, guess)
        minus = forward_phi34(g, pose.phi1 - dp1, pose.phi2 - dp2, guess)
        cols.append((plus - minus) / (2 * h))  # (dphi3, dphi4)
    fd = np.array([[cols[0][1], cols[1][1]], [cols[0][0], cols[1][0]]])  # rows: phi4, phi3
    J2 = j2_matrix(pose, g)
    # central differences, h = 1e-6: truncation error ~ h^2 times the third derivative, round-off ~ 1e-16 / h
    np.testing.assert_allclose(J2, fd, rtol=1e-4, atol=1e-5 * (1 + np.abs(fd).max()))


@given(closed_geometry_and_pose(d_zero=True))
def test_d_zero_rows_sum_to_one(case):
    # With d = 0 a rigid rotation of the whole loop about O1 is a motion of the
    # linkage, so X1 + Y1 = X2 + Y2 = 1 (derived in geometry.py)
    g, t1, t2 = case
    X1, Y1, X2, Y2 = j2_entries(solve_linkage(t1, t2, g), g)
    if max(abs(X1), abs(Y1), abs(X2), abs(Y2)) > 1e6:
        return
    assert math.isclose(X1 + Y1, 1.0, abs_tol=1e-9 * (1 + abs(X1)))
    assert math.isclose(X2 + Y2, 1.0, abs_tol=1e-9 * (1 + abs(X2)))


def test_gamma_depends_on_theta2_only_when_d_zero():
    th2 = np.radians([10.0, 40.0, 70.0])
    g1 = solve_linkage(0.3, th2, TABLE1).gamma
    g2 = solve_linkage(1.1, th2, TABLE1).gamma
    np.testing.assert_allclose(g1, g2, atol=1e-12)
    gd = TABLE1.replace(d=0.2, alpha_deg=200.0)
    a1 = solve_linkage(0.3, th2, gd, strict=False).gamma
    a2 = solve_linkage(1.1, th2, gd, strict=False).gamma
    assert np.nanmax(np.abs(a1 - a2)) > 1e-3


def test_vectorised_matches_scalar():
    th1 = np.radians(np.linspace(20, 80, 7))[:, None]
    th2 = np.radians(np.linspace(0, 80, 5))[None, :]
    pose = solve_linkage(th1, th2, TABLE1)
    assert pose.gamma.shape == (7, 5)
    X = j2_entries(pose, TABLE1)
    for i in (0, 3, 6):
        for j in (0, 2, 4):
            p = solve_linkage(float(th1[i, 0]), float(th2[0, j]), TABLE1)
            assert math.isclose(p.gamma, pose.gamma[i, j], abs_tol=1e-13)
            for a, b in zip(j2_entries(p, TABLE1), X):
                assert math.isclose(a, b[i, j], rel_tol=1e-12, abs_tol=1e-12)


def test_wrap_angle():
    np.testing.assert_allclose(wrap_angle([0, math.pi, -math.pi, 3 * math.pi, 1.5 * math.pi]),
                               [0, math.pi, math.pi, math.pi, -0.5 * math.pi])

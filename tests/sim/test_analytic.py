"""springgrasp.sim.analytic: the analytic outcome of a closing (Eqs. 17-18) and the Coulomb walker
against the metric's motion and the simulation."""
from __future__ import annotations

import math

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.equilibrium import transmission_torques
from springgrasp.sim import simulate, theta2_limits
from springgrasp.sim.analytic import coulomb_outcomes, distal_force_sign, equilibrium_3pt, follow, proximal_force_sign
from springgrasp.sim.area import adaptive_area, coulomb_labeler, plane_grid

from markers import requires_mujoco


def test_analytic_equilibrium_is_the_zero_of_F1():
    th = np.radians(np.linspace(80, 110, 7))
    e = equilibrium_3pt(th, 2.0, 1.0, 0.5)
    ok = (e > 0.05) & (e < 1.95)
    assert ok.sum() >= 3
    above = proximal_force_sign(th[ok], e[ok] * 1.02, 2.0)
    below = proximal_force_sign(th[ok], e[ok] * 0.98, 2.0)
    assert np.all(above * below < 0)
    assert np.all(distal_force_sign(th[ok], 2.0) > 0)
    # on the falling side of the hump (theta2 = 105 deg) the equilibrium attracts:
    # a state just above it closes onto it and stops there
    for f in (1.05, 0.95):
        out = follow(th[5], e[5] * f, K=2.0, trajectory="fixed_point")
        assert str(out["outcome"]) == "stable"
        assert float(out["p2"]) == pytest.approx(float(equilibrium_3pt(out["theta2"], 2.0, 1.0, 0.5)), abs=0.01)
    # on the rising side (theta2 = 90 deg) it repels: above it the state closes until F2 = 0 (release)
    assert str(follow(th[2], e[2] * 1.05, K=2.0)["outcome"]) == "release"


def test_coulomb_walker_agrees_with_follow_on_the_3point_plane():
    plane = plane_grid(n_theta=40, n_p=40)
    T = np.array([[plane.centre(0, i, j)[0] for j in range(40)] for i in range(40)])
    P = np.array([[plane.centre(0, i, j)[1] for j in range(40)] for i in range(40)])
    inD = P**2 + 2 * 1.5 * P * np.cos(T) >= 0
    for K in (2.0, 6.0):
        for metric, traj in (("coulomb", "cylinder"), ("paper", "fixed_point")):
            a = coulomb_outcomes(T, P, None, "3-point", K, trajectory=traj, metric=metric,
                                 theta2_range=theta2_limits(), tip="eject", n_steps=2000)
            b = follow(T, P, K=K, trajectory=traj, metric=metric, theta2_range=theta2_limits())["outcome"]
            assert np.mean((a == b)[inD]) > 0.995, (K, metric)


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_coulomb_walker_agrees_with_the_engine_area(grasp_type):
    """The adaptive area of this module's walker and the engine's Coulomb-aware
    area (springgrasp.stability, method b) agree within their sampling errors."""
    from springgrasp.stability import stability_area

    Ks = [2.5, 6.0]
    eng = stability_area(None, grasp_type, Ks, method="grid", metric="coulomb", n_theta=200)
    for K, e in zip(Ks, eng):
        r = adaptive_area(plane_grid(), coulomb_labeler(None, grasp_type, K), levels=2)
        assert abs(r.area[grasp_type] - e) <= 3 * r.std_error[grasp_type] + 0.003, (K, r.area[grasp_type], e)


def test_coulomb_walker_stuck_band():
    """A state between e(-mu) and e(+mu) is held by static friction; with mu = 0 nothing sticks."""
    from springgrasp.sim.analytic import equilibrium_3pt

    th, K = math.radians(85.0), 6.0
    ep, em = float(equilibrium_3pt(th, K, 1.0, 0.5)), float(equilibrium_3pt(th, K, 1.0, -0.5))
    p = 0.5 * (ep + em)
    assert str(coulomb_outcomes(th, p, None, "3-point", K)) == "stuck"
    assert str(coulomb_outcomes(th, p, None, "3-point", K, mu=0.0)) != "stuck"


TENDON = sg.TendonFinger(0.3, 0.15, theta2_rest_deg=10.0)


@requires_mujoco
@pytest.mark.parametrize("finger, K", [(sg.FourBarFinger(), 0.42), (TENDON, 0.05)], ids=["four-bar", "tendon"])
def test_analytic_model_of_the_simulation_uses_the_transmission(finger, K):
    """``sim.analytic``'s Eq. (17) and force signs for a finger other than the paper's are those of
    :mod:`springgrasp.equilibrium` (the transmission does not depend on theta1)."""
    from springgrasp.equilibrium import equilibrium_curve
    from springgrasp.sim.analytic import distal_force_sign, equilibrium_3pt, proximal_force_sign

    th = np.radians(np.linspace(10.0, 150.0, 29))
    e = equilibrium_curve(th, finger, "3-point", K=K, mu=0.3, strict=False)
    np.testing.assert_allclose(equilibrium_3pt(th, K, 1.0, 0.3, finger), e, rtol=1e-12)
    m11, m12, m21, m22, dg, _ = transmission_torques(0.0, th, finger)
    np.testing.assert_array_equal(distal_force_sign(th, K, 1.0, finger), np.sign(m21 + m22 * K * dg))
    p2 = 0.5 * finger.L2
    want = np.sign(p2 - e) * np.sign((m11 - m21) + (m12 - m22) * K * dg)  # F1 p1 p2 = (T1 - T2)(p2 - e)
    np.testing.assert_array_equal(proximal_force_sign(th, p2, K, 1.0, 0.3, finger), want)

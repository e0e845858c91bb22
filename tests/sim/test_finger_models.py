"""springgrasp.sim.finger_models: the MuJoCo model of the fingers other than the paper's applies the
transmission's generalised forces (Eqs. T2, T3); a closing and an area campaign run for any finger."""
from __future__ import annotations

import math

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.equilibrium import transmission_torques

from markers import requires_mujoco


TENDON = sg.TendonFinger(0.3, 0.15, theta2_rest_deg=10.0)


def _model(finger, K, Ta, theta1, theta2):
    import mujoco

    from springgrasp.sim.model import build_mjcf

    m = mujoco.MjModel.from_xml_string(build_mjcf(finger, K=K, mu=0.5, r_obj=1.5))
    d = mujoco.MjData(m)
    adr = lambda n: m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)]  # noqa: E731
    for s in ("R", "L"):
        d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{s}_theta1")]] = theta1
        d.qpos[m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{s}_theta2")]] = theta2
    d.ctrl[:] = Ta
    mujoco.mj_forward(m, d)
    return m, d, adr


@requires_mujoco
@pytest.mark.parametrize("theta2", [0.3, 1.0, 1.7])
def test_tendon_model_applies_the_transmission(theta2):
    Ta, K = 1.3, 0.4
    m, d, adr = _model(TENDON, K, Ta, 0.9, theta2)
    assert m.ntendon == 2 and m.neq == 0
    m11, m12, m21, m22, dg, _ = transmission_torques(0.9, theta2, TENDON)
    for s in ("R", "L"):
        i1, i2 = adr(f"{s}_theta1"), adr(f"{s}_theta2")
        np.testing.assert_allclose([d.qfrc_actuator[i1], d.qfrc_actuator[i2]], [m11 * Ta, m21 * Ta], rtol=1e-9)  # gear 1/r1: 10 digits
        np.testing.assert_allclose([d.qfrc_passive[i1], d.qfrc_passive[i2]], [m12 * K * dg, m22 * K * dg],  # springref: 10 digits
                                   rtol=1e-9, atol=1e-15)


@requires_mujoco
def test_four_bar_model_is_the_paper_linkage_with_the_spring_at_the_distal_joint():
    from springgrasp.sim.model import _f, build_mjcf

    f = sg.FourBarFinger()
    theta2 = 1.1
    m, d, adr = _model(f, 0.45, 1.0, 1.0, theta2)
    i_g, i_2 = adr("R_gamma"), adr("R_theta2")
    assert m.jnt_stiffness[m.dof_jntid[i_g]] == 0.0
    assert d.qfrc_passive[i_2] == pytest.approx(-0.45 * (theta2 - f.theta2_rest), rel=1e-9)  # MJCF: 10 digits
    paper = build_mjcf(f.linkage, K=0.0, mu=0.5, r_obj=1.5)
    mine = build_mjcf(f, K=0.45, mu=0.5, r_obj=1.5)
    assert mine.replace(f' stiffness="0.45" springref="{_f(f.theta2_rest)}"', "") == paper


@requires_mujoco
@pytest.mark.parametrize("finger, K", [(sg.FourBarFinger(), 0.42), (TENDON, 0.05)], ids=["four-bar", "tendon"])
def test_closing_and_area_campaign_run_for_any_finger(finger, K, tmp_path):
    from springgrasp.sim.run import OUTCOMES, initial_state, simulate
    from springgrasp.sim.area_campaign import Case, run_area_campaign

    init = initial_state(1.2, 1.5, finger, 1.5)
    assert init.feasible
    r = simulate(1.2, 1.5, finger, K=K, Ta=1.0, mu=0.5, r_obj=1.5)
    assert r.outcome in OUTCOMES and r.outcome != "infeasible" and math.isfinite(r.theta2)
    from springgrasp.sim.model import theta2_limits

    lo, hi = theta2_limits(finger)
    assert lo - 1e-9 <= r.theta2 <= hi + 1e-9
    res = run_area_campaign([Case(mu=0.5, Ta=1.0, K=K, levels=0)], tmp_path / "records.jsonl", geometry=finger,
                            n_theta=3, n_p=3)
    assert res["n_new"] > 0
    (area,) = res["areas"].values()
    assert all(0.0 <= v <= math.pi for v in area.area.values())

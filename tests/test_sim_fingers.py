"""The MuJoCo model of the fingers other than the paper's (:mod:`springgrasp.sim.finger_models`):
the generalised forces of the motor and the spring are the transmission's (Eqs. T2, T3), the paper's
model is unchanged, and a closing and an area campaign run for any finger."""
from __future__ import annotations

import math

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.equilibrium import transmission_torques
from markers import requires_mujoco

pytestmark = requires_mujoco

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


def test_stored_fourbar_areas_follow_from_the_stored_records():
    """sim_area_fourbar.json (scripts/fingers_sim_area.py --analyse) holds the areas its records give
    (no simulation: every cell is in the records file), and the paper's S(K) of the four-bar now."""
    import springgrasp as sg
    from springgrasp._stored import stored_path
    from springgrasp.sim.area_campaign import Case, campaign_areas
    from springgrasp.sim.compare import load_finger_study
    from springgrasp.stability import stability_area

    doc = load_finger_study()
    f = sg.FourBarFinger()
    assert doc["finger"] == f.to_dict()
    cases = [Case(doc["mu"], doc["Ta"], K, "base", doc["levels"]) for K in doc["K"]]
    areas = campaign_areas(stored_path("sim_area_fourbar_records.jsonl"), cases, geometry=f, r_obj=doc["r_obj"])
    for c, i in zip(cases, range(len(cases))):
        for gt in ("3-point", "4-point"):
            assert areas[c.tag()].area[gt] == pytest.approx(doc["sim"][gt][i], abs=1e-12)
            assert areas[c.tag()].std_error[gt] == pytest.approx(doc["sim"][gt + "_se"][i], abs=1e-12)
    for gt in ("3-point", "4-point"):
        np.testing.assert_allclose(stability_area(f, gt, doc["K"], doc["Ta"], doc["mu"], doc["r_obj"]),
                                   doc["analytic"][gt]["paper"], rtol=0, atol=1e-9)


def test_finger_sim_quotes_follow_from_the_document():
    from springgrasp.sim.compare import load_finger_study
    from springgrasp.book.quotes import finger_sim_quotes

    doc = load_finger_study()
    q = finger_sim_quotes(doc)
    s3 = doc["sim"]["3-point"]
    assert q["fb_S_sim"] == max(s3) and q["fb_S_next"] <= q["fb_S_sim"]
    assert q["fb_K_paper"] == doc["K"][int(np.argmax(doc["analytic"]["3-point"]["paper"]))]
    assert q["fb_K_lo"] <= q["fb_K_sim"] <= q["fb_K_hi"]
    assert q["fb_ratio"] == pytest.approx(q["fb_K_sim"] / q["fb_K_paper"])

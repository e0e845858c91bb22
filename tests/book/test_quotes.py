"""springgrasp.book.quotes: the numbers the prose quotes are the library's and its stored documents'."""
from __future__ import annotations

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.book.quotes import GLANCE_FORMATS, at_a_glance, example_quotes, replication_quotes, simulation_quotes
from springgrasp.design import design
from springgrasp.replication import paper_value, stored_table

from markers import requires_mujoco


@requires_mujoco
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


@pytest.fixture(scope="module")
def glance():
    return at_a_glance()


def test_every_glance_value_has_a_format(glance):
    assert set(glance) == set(GLANCE_FORMATS)


def test_glance_k_range_is_the_model_and_the_paper(glance):
    kr = sg.k_ranges(sg.TABLE1, Ta=1.0, mu=0.5, r_obj=1.5)["5-point"]
    assert glance["k5_min"] == pytest.approx(float(kr.K_at_R_min))
    assert glance["k5_max"] == pytest.approx(float(kr.K_at_R_max))
    assert glance["paper_k5_min"] == paper_value("K5_min_Ta1")
    assert glance["k5_min"] / glance["paper_k5_min"] > 10  # not reproduced, by an order of magnitude


def test_glance_search_is_the_stored_search(glance):
    s = stored_table()["search_summary"]
    assert glance["n_readings"] == s["conventions_and_readings_d0"]["n_readings"]
    assert glance["n_conventions"] == s["conventions_d0"]["n_readings"]
    assert s["conventions_and_readings_d0"]["n_all_four_within_2pct"] == 0


def test_glance_optima(glance):
    assert 0 <= glance["n_kopt4_inside"] <= glance["n_Ta"] == 3
    assert 0 < glance["kopt3_above_min"] <= glance["kopt3_above_max"]
    d = design(Ta=1.0, mu=0.5, r_obj=1.5, metric="coulomb").grasp_types["3-point"]
    assert glance["design_K_coulomb"] == pytest.approx(d.K_opt)


def test_glance_simulation_verdict(glance):
    assert glance["sim_S_paper"] == 0.0
    assert glance["sim_K_paper"] < glance["sim_K_coulomb"] <= glance["sim_K_best"]
    assert 0 < glance["sim_regret_coulomb"] <= 1


def test_replication_quotes():
    q = replication_quotes()
    assert q["n_offsets"] >= 4
    assert q["r5min_consistent"] > q["r5max"]  # Eq. (14) with the friction of Eq. (2) empties the range
    assert q["r4min_rel"] == pytest.approx(q["r4min_printed"] / q["r4min_derived"] - 1)
    assert q["r4_limit_printed"] == pytest.approx(2 * q["r4_limit_derived"])
    assert q["k4min_model"] < 0
    assert q["scaled3_hi"] != q["printed3_hi"]  # the paper's own optima do not scale with Ta
    assert abs(q["psi_near"] - sg.TABLE1.psi_deg) < 5


def test_example_quotes():
    designs = {Ta: design(Ta=Ta, mu=0.5, r_obj=1.5, n_k=101) for Ta in (0.5, 1.0, 1.5)}
    q = example_quotes(designs)
    assert q["kopt4_rule_min"] <= q["kopt4_rule_max"]
    assert q["plateau_lo"] < q["plateau_hi"]
    assert q["paper_opt3_hi_scaled"] == pytest.approx(1.5 * 2.5)


def test_simulation_quotes():
    import springgrasp.sim.compare as sim
    from springgrasp.sim.outcome_map import load_campaign

    q = simulation_quotes(load_campaign(), sim.load_study())
    assert q["K_paper"] < q["K_coulomb"] <= q["K_best"] < q["K_collapse_hi"]
    assert q["K_collapse_lo"] < q["K_collapse_hi"]
    assert q["t2_at_k6"] > 0 and q["K_t2_neg"] < q["K_t2_next"]
    assert q["n_refined"] == 4 * q["n_theta"]
    assert 0 < q["unsettled_frac"] < 1
    assert q["z_bad1_K"] > q["K_face_ok"]

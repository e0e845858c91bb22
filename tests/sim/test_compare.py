"""springgrasp.sim.compare: S_sim(K) against the analytic S(K); the stored studies follow from the
stored records."""
from __future__ import annotations

import json

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.sim import simulate
from springgrasp.sim.area_campaign import Case, default_records_path

from markers import requires_mujoco


def _tiny_study():
    from springgrasp.sim.compare import compare_curves

    K = [1.0, 2.0, 3.0]
    sim = {"3-point": [0.0, 0.1, 0.2], "3-point_se": [0.0, 0.01, 0.01], "3-point_bound": [0.0, 0.02, 0.02],
           "4-point": [0.0, 0.0, 0.0], "4-point_se": [0.0] * 3, "4-point_bound": [0.0] * 3}
    an = {gt: {"paper": [0.3, 0.2, 0.1], "coulomb": [0.1, 0.2, 0.3]} for gt in ("3-point", "4-point")}
    cmp_ = {gt: compare_curves(K, sim[gt], an[gt]) for gt in an}
    return {"config": {"r_obj": 1.5}, "sweeps": {"main": {"mu": 0.5, "Ta": 1.0, "K": K, "sim": sim, "analytic": an,
                                                           "compare": cmp_}}}


def test_compare_curves_and_verdict():
    from springgrasp.sim.compare import verdict

    st = _tiny_study()
    c = st["sweeps"]["main"]["compare"]["3-point"]
    assert c["K_opt_sim"] == 3.0
    assert c["metrics"]["paper"]["K_opt"] == 1.0 and c["metrics"]["paper"]["regret"] == 0.0
    assert c["metrics"]["paper"]["spearman"] == pytest.approx(-1.0)
    assert c["metrics"]["coulomb"]["regret"] == 1.0 and c["metrics"]["coulomb"]["spearman"] == pytest.approx(1.0)
    se = st["sweeps"]["main"]["sim"]["3-point_se"]
    assert verdict(c, se, [1.0, 2.0, 3.0], "coulomb") == "yes"
    assert verdict(c, se, [1.0, 2.0, 3.0], "paper") == "no"
    c4 = st["sweeps"]["main"]["compare"]["4-point"]
    assert c4["metrics"]["paper"]["regret"] is None and c4["metrics"]["paper"]["spearman"] is None
    assert verdict(c4, [0.0] * 3, [1.0, 2.0, 3.0], "paper") == "untestable"


def test_stored_study_areas_follow_from_the_stored_records():
    """The areas of the stored study (sim_area.json) are those the stored
    records give (no simulation: every cell needed is in the file)."""
    from springgrasp.sim.area_campaign import campaign_areas
    from springgrasp.sim.compare import default_study_path, load_study

    study = load_study()
    sw = study["sweeps"]["main"]
    cfg = study["config"]["sweeps"]["main"]
    Ks = sw["K"][::4]
    cases = [Case(sw["mu"], sw["Ta"], K, cfg["variant"], cfg["levels"]) for K in Ks]
    areas = campaign_areas(default_records_path(), cases)
    for c, K in zip(cases, Ks):
        i = sw["K"].index(K)
        for gt in ("3-point", "4-point", "3-point+tip"):
            assert areas[c.tag()].area[gt] == pytest.approx(sw["sim"][gt][i], abs=1e-12), (K, gt)


@requires_mujoco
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

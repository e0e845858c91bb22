"""What a designed spring will do (springgrasp.outlook) and its place in ``springgrasp design``."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.cli import main
from springgrasp.design import design
from springgrasp.outlook import SETUP_OF_METRIC, design_outlook
from springgrasp.palm import palm_grasps, palm_k_interval


@pytest.fixture(scope="module")
def fourbar():
    d = design(sg.FourBarFinger())
    return d, design_outlook(d)


def test_a_pick_whose_palm_window_is_empty_says_so(fourbar):
    d, o = fourbar
    p = o.picks["3-point"]
    assert p.K_opt == d.grasp_types["3-point"].K_opt
    assert p.pinches_on_a_palm and p.palm_window == 0.0 and p.palm_reason
    assert not any(a <= p.K_opt <= b for a, b in o.palm_K_intervals)
    assert any("pinch" in w and "3-point" in w for w in o.warnings())
    assert p.at_range_end == "lower"


def test_a_pick_inside_the_palm_interval_has_an_open_window():
    d = design(None, metric="coulomb")
    o = design_outlook(d, sensitivity=False)
    p = o.picks["3-point"]
    assert not p.pinches_on_a_palm
    assert any(a <= p.K_opt <= b for a, b in o.palm_K_intervals)
    assert p.palm_window == palm_grasps(None, K=p.K_opt).measure > 0
    assert not any("pinch" in w for w in o.warnings())
    assert math.isnan(p.K_opt_mu_minus) and math.isnan(p.K_opt_mu_plus)


def test_the_sensitivity_is_the_design_at_the_shifted_friction(fourbar):
    d, o = fourbar
    assert (o.mu_minus, o.mu_plus) == pytest.approx((0.4, 0.6))
    for gt, p in o.picks.items():
        assert p.K_opt_mu_plus == design(sg.FourBarFinger(), mu=0.6).grasp_types[gt].K_opt


def test_the_setup_follows_the_metric(fourbar):
    assert fourbar[1].setup == "fixed"
    assert SETUP_OF_METRIC["paper"] == SETUP_OF_METRIC["coulomb"] == "fixed"


def test_the_command_states_the_setup_and_the_window(tmp_path, capsys):
    f = tmp_path / "f.json"
    f.write_text(json.dumps({"type": "four-bar"}))
    assert main(["design", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--geometry", str(f), "--json"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["setup"] == "fixed"
    e = res["outlook"]["grasp_types"]["3-point"]
    assert e["palm_window_empty"] is True and e["K_opt"] == res["grasp_types"]["3-point"]["K_opt"]
    lo, hi = res["outlook"]["palm_K_intervals"][0]
    assert (lo, hi) == pytest.approx(palm_k_interval(sg.FourBarFinger())[0])
    assert main(["design", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--geometry", str(f)]) == 0
    text = capsys.readouterr().out
    assert "Set-up the area assumes: fixed" in text and "lifts the object into a pinch" in text


def test_ranges_command_takes_the_setup(tmp_path, capsys):
    f = tmp_path / "f.json"
    f.write_text(json.dumps({"type": "four-bar"}))
    assert main(["ranges", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--geometry", str(f), "--json",
                 "--setup", "palm"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["setup"] == "palm"
    lo, hi = palm_k_interval(sg.FourBarFinger())[0]
    assert (res["grasp_types"]["3-point"]["K_min"], res["grasp_types"]["3-point"]["K_max"]) == pytest.approx((lo, hi))
    assert main(["ranges", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["setup"] == "fixed"
    with pytest.raises(SystemExit) as exc:
        main(["ranges", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--setup", "held"])
    assert exc.value.code == 2
    assert "--setup" in capsys.readouterr().err


def test_the_palm_metric_searches_the_palm_range():
    d = design(sg.FourBarFinger(), metric="palm")
    md = d.grasp_types["3-point"]
    (lo, hi), = palm_k_interval(sg.FourBarFinger())
    assert (md.K_min, md.K_max) == (lo, hi)
    assert lo <= md.K_opt <= hi
    assert not design_outlook(d, sensitivity=False).picks["3-point"].pinches_on_a_palm
    # the other grasp types keep Eq. (11)'s ranges
    assert d.grasp_types["4-point"].K_min == design(sg.FourBarFinger()).grasp_types["4-point"].K_min


def test_a_pick_next_to_a_cliff_of_the_area_is_flagged():
    d = design(None, metric="palm")
    p = design_outlook(d, sensitivity=False).picks["3-point"]
    md = d.grasp_types["3-point"]
    assert math.isfinite(p.cliff) and abs(p.cliff - p.K_opt) <= 1.5 * md.resolution
    assert float(np.interp(p.cliff, md.K, md.S)) < 0.5 * md.S_max
    assert any("knife edge" in w for w in design_outlook(d, sensitivity=False).warnings())
    smooth = design_outlook(design(None, metric="coulomb"), sensitivity=False).picks["3-point"]
    assert math.isnan(smooth.cliff)

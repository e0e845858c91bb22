"""springgrasp.sim.pull: the simulated pull-outs against the analytic ones (stored in
data/sim_pull.json by scripts/sim_pull.py)."""
from __future__ import annotations

import json
import math

import pytest

from markers import requires_mujoco
from springgrasp.errors import InvalidParameterError
from springgrasp.geometry import load_geometry
from springgrasp.hold import pull_out_curve
from springgrasp.sim.model import SimParams
from springgrasp.sim.pull import (PULL_CASES, PULL_FINGERS, PULL_TARGETS, compare_records, default_pull_path,
                                  pull_case, simulate_pull, within_targets)

DOC = json.loads(default_pull_path().read_text(encoding="utf-8"))


def test_the_stored_document_covers_every_case_and_each_finger_at_three_k():
    assert [(r["finger"], r["grasp_type"], r["K"]) for r in DOC["cases"]] == [tuple(c) for c in PULL_CASES]
    for name in PULL_FINGERS:
        assert len({r["K"] for r in DOC["cases"] if r["finger"] == name and "sim" in r}) >= 3
    assert DOC["targets"] == PULL_TARGETS


@pytest.mark.parametrize("i", range(len(PULL_CASES)))
def test_each_stored_comparison_follows_from_its_pulls_and_the_analytic_side_regenerates(i):
    r = DOC["cases"][i]
    c = pull_out_curve(load_geometry(PULL_FINGERS[r["finger"]]), r["grasp_type"], r["K"], r["Ta"], r["mu"], r["r_obj"])
    assert c.hold_force == pytest.approx(r["analytic"]["hold_force"], rel=1e-9)
    assert [(a["from"], a["to"]) for a in c.changes] == [(a["from"], a["to"]) for a in r["analytic"]["changes"]]
    for a, b in zip(c.changes, r["analytic"]["changes"]):
        assert a["displacement"] == pytest.approx(b["displacement"], abs=1e-9)
    st = r["sim"]["settings"]
    cmp_ = compare_records(r["analytic"], r["sim"], r["r_obj"], st["speed"] * st["window"])
    assert cmp_ == r["comparison"]
    assert within_targets(cmp_) == r["within_targets"]


def test_the_targets_are_met_except_where_the_document_says_by_how_much():
    missed = [(r["finger"], r["grasp_type"], r["K"]) for r in DOC["cases"] if False in r["within_targets"].values()]
    # measured: the tendon finger's 4-point grasp at K 0.8 peaks 8.0 % low in MuJoCo (its pinch after the
    # proximal contact opens holds 7-8 % less than the analytic one all along); the 2-point grasps have no change
    assert missed == [("tendon", "4-point", 0.8)]
    for r in DOC["cases"]:
        if r["comparison"]["change"] is not None:
            assert r["within_targets"]["change_diff_r"], r
        else:
            assert r["within_targets"]["change_diff_r"] is None


@requires_mujoco
def test_a_stored_pull_regenerates():
    r = next(x for x in DOC["cases"] if (x["finger"], x["grasp_type"], x["K"]) == ("paper", "3-point", 5.0))
    new = pull_case("paper", "3-point", 5.0)
    assert new["sim"]["hold_force"] == pytest.approx(r["sim"]["hold_force"], rel=0.02)
    assert new["within_targets"] == {"hold_rel_diff": True, "change_diff_r": True}


@pytest.mark.parametrize("kw, name", [({"y_obj": 1.0}, "y_obj"), ({"speed": 0.0}, "speed"), ({"K": -1.0}, "K"),
                                      ({"direction": "up"}, "direction"),
                                      ({"params": SimParams(object_free_x=True)}, "params"),
                                      ({"params": SimParams(fixed_object=True)}, "params")])
def test_bad_input_names_the_parameter(kw, name):
    args = {"theta1": 0.5, "theta2": 1.8, "y_obj": 1.5, "K": 5.0} | kw
    with pytest.raises(InvalidParameterError) as err:
        simulate_pull(None, **args)
    assert err.value.parameter == name


def test_a_grasp_without_equilibrium_is_stored_with_its_reason():
    rec = pull_case("paper", "3-point", 1.0)
    assert "sim" not in rec and rec["analytic"]["reason"] and rec["analytic"]["hold_force"] != rec["analytic"]["hold_force"]
    assert math.isnan(rec["analytic"]["hold_force"])


@pytest.mark.parametrize("i", range(len(PULL_CASES)))
def test_each_stored_pymunk_comparison_follows_from_its_pulls(i):
    r, m = DOC["pymunk"][i], DOC["cases"][i]
    assert (r["finger"], r["grasp_type"], r["K"]) == (m["finger"], m["grasp_type"], m["K"])
    assert r["analytic"] == m["analytic"]  # the same analytic start and curve as the MuJoCo pull
    st = r["sim"]["settings"]
    cmp_ = compare_records(r["analytic"], r["sim"], r["r_obj"], st["speed"] * st["window"])
    assert cmp_ == r["comparison"] and within_targets(cmp_) == r["within_targets"]


def test_pymunk_meets_the_targets_except_where_the_document_says_by_how_much():
    missed = [(r["finger"], r["grasp_type"], r["K"]) for r in DOC["pymunk"] if False in r["within_targets"].values()]
    # measured: the tendon finger's pinch at K 0.42 holds 5.8 % less in pymunk (MuJoCo: +4.3 %); pymunk's
    # 4-point grasp of the tendon finger at K 0.8, which MuJoCo misses by 8.0 %, agrees (-1.2 %)
    assert missed == [("tendon", "2-point", 0.42)]

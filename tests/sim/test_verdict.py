"""springgrasp.sim.verdict: the verdict rule (combined errors), the systematic spread, the settable
states, and the stored verdicts following from the records."""
from __future__ import annotations

import math
import random

import pytest

from springgrasp.errors import InvalidParameterError
from springgrasp.sim.conditions import conditions
from springgrasp.sim.verdict import condition_curves, judge, load_conditions, patched, systematic_spread


def _curve(Ks, sim, paper, coulomb, se=None, rng=(0.0, 100.0)):
    se = [0.0] * len(Ks) if se is None else se
    return {"K": list(Ks), "sim": {"3-point": list(sim), "3-point_se": list(se)},
            "metrics": {"3-point": {"paper": list(paper), "coulomb": list(coulomb)}}, "K_range": {"3-point": rng}}


def test_judge_decides_with_the_combined_error():
    """A choice holds within two combined errors of the best and fails beyond; the range of
    Eq. (11) restricts the design's choice but not the area's own maximiser."""
    from springgrasp.sim.verdict import judge

    Ks = [1.0, 2.0, 3.0, 4.0]
    sim = [0.0, 0.10, 0.20, 0.30]
    paper = [0.5, 0.4, 0.3, 0.2]  # peaks at K = 1: S_sim 0 there
    coul = [0.1, 0.2, 0.3, 0.29]  # peaks at K = 3: 0.1 below the best
    no_spread = {"K": Ks, "S_ref": sim, "protocol": [0.0] * 4, "labels": [0.0] * 4, "spread": [0.0] * 4,
                 "n_variants": [1] * 4}
    j = judge(_curve(Ks, sim, paper, coul, se=[0.0, 0.01, 0.01, 0.01]), no_spread)
    assert j["K_opt_sim"] == 4.0 and j["metrics"]["paper"]["K_opt"] == 1.0
    assert j["metrics"]["paper"]["verdict"] == "fails" and j["metrics"]["paper"]["fraction"] == 0.0
    assert j["metrics"]["coulomb"]["verdict"] == "fails"
    assert j["metrics"]["coulomb"]["spearman"] == pytest.approx(0.8)
    # a protocol spread of 0.04 at the best K, scaled to each K's area: within the error bars
    wide = dict(no_spread, protocol=[0.04] * 4)
    assert judge(_curve(Ks, sim, paper, coul, se=[0.0, 0.01, 0.01, 0.01]), wide)["metrics"]["coulomb"]["verdict"] == "holds"
    # the range excludes K = 1 and 2: the paper's design picks K = 3, the area alone still K = 1
    j = judge(_curve(Ks, sim, paper, coul, rng=(2.5, 10.0)), no_spread)
    assert j["metrics"]["paper"]["K_opt"] == 3.0 and j["metrics"]["paper"]["K_opt_area"] == 1.0
    assert j["metrics"]["paper"]["verdict_area"] == "fails"
    # no K admitted, none of the range simulated, or nothing simulated
    assert judge(_curve(Ks, sim, paper, coul, rng=None), no_spread)["metrics"]["paper"]["verdict"] == "no choice"
    j = judge(_curve(Ks, sim, paper, coul, rng=(0.1, 0.5)), no_spread)
    assert j["metrics"]["paper"]["verdict"] == "not sampled" and j["metrics"]["paper"]["verdict_area"] == "fails"
    assert judge(_curve(Ks, [0.0] * 4, paper, coul), no_spread)["metrics"]["paper"]["verdict"] == "untestable"
    # the thresholds' spread of the condition's own closings widens its error bars
    c = _curve(Ks, sim, paper, coul, se=[0.0, 0.01, 0.01, 0.01])
    c["sim_tip"] = {"0.97": {"3-point": [0.0, 0.1, 0.2, 0.2]}}
    assert judge(c, no_spread)["error"][3] == pytest.approx(math.hypot(0.01, 0.05))


def test_judge_says_whether_the_simulated_optimum_is_found_in_the_sweep():
    """Rising to the last K: not found; a peak inside with both ends lower by more than two
    errors: bracketed; a plateau within the errors: interior but not bracketed."""
    from springgrasp.sim.verdict import judge

    Ks = [1.0, 2.0, 3.0, 4.0]
    flat = [0.1] * 4
    no_spread = {"K": Ks, "S_ref": flat, "protocol": [0.0] * 4, "labels": [0.0] * 4, "spread": [0.0] * 4,
                 "n_variants": [1] * 4}
    se = [0.01] * 4
    j = judge(_curve(Ks, [0.1, 0.2, 0.3, 0.4], flat, flat, se=se), no_spread)
    assert (j["K_opt_sim_position"], j["K_opt_sim_bracketed"]) == ("largest K", False)
    j = judge(_curve(Ks, [0.1, 0.4, 0.3, 0.1], flat, flat, se=se), no_spread)
    assert (j["K_opt_sim_position"], j["K_opt_sim_bracketed"]) == ("interior", True)
    j = judge(_curve(Ks, [0.1, 0.3, 0.31, 0.3], flat, flat, se=se), no_spread)
    assert (j["K_opt_sim_position"], j["K_opt_sim_bracketed"]) == ("interior", False)
    j = judge(_curve(Ks, [0.0] * 4, flat, flat, se=se), no_spread)
    assert (j["K_opt_sim_position"], j["K_opt_sim_bracketed"]) == (None, False)


def test_systematic_spread_is_half_the_range_of_the_variants():
    from springgrasp.sim.verdict import systematic_spread

    curves = {"reference": {"K": [1.0, 2.0], "sim": {"3-point": [0.1, 0.2]},
                            "sim_tip": {"0.97": {"3-point": [0.05, 0.2]}}},
              "to rest": {"K": [2.0], "sim": {"3-point": [0.3]}},
              "Ta ramp": {"K": [1.0, 2.0], "sim": {"3-point": [0.1, 0.1]}}}
    sp = systematic_spread(curves)
    assert sp["protocol"] == pytest.approx([0.0, 0.1]) and sp["labels"] == pytest.approx([0.025, 0.0])
    assert sp["spread"] == pytest.approx([0.025, 0.1]) and sp["n_variants"] == [1, 2]
    with pytest.raises(InvalidParameterError, match="curves"):
        systematic_spread({"to rest": curves["to rest"]})


def test_settable_states_split_at_the_release_angle():
    """The settable states with F2 > 0 and F2 <= 0 add up to the settable area, which does not
    depend on K; the pressing part grows with K (the release angle falls)."""
    from springgrasp.sim.verdict import settable_release

    a, b = settable_release(1.0, levels=1), settable_release(3.0, levels=1)
    for x in (a, b):
        assert x["area_pressing"] + x["area_opening"] == pytest.approx(x["area_settable"], abs=1e-12)
    assert a["area_settable"] == pytest.approx(b["area_settable"], abs=1e-12)
    assert 0.0 < a["area_pressing"] < b["area_pressing"]


#: Conditions whose simulated areas the default run recomputes from the records: three drawn with a
#: fixed seed (``bash tools/run_slow_tests.sh`` recomputes every one).
SAMPLED_CONDITIONS = tuple(sorted(random.Random(0).sample(sorted(conditions()), 3)))


def _areas_follow_from_the_records(doc, names):
    """The stored simulated areas of the conditions ``names`` are exactly the sums of the cell
    areas of their stored labels."""
    for n in names:
        fresh = condition_curves(n, metrics=False)
        c = doc["conditions"][n]
        assert fresh["K"] == c["K"] and fresh["n_sims"] == c["n_sims"], n
        for k, v in c["sim"].items():
            assert fresh["sim"][k] == v, (n, k)


def _metrics_follow(doc, names):
    """The paper's areas to 1e-9, the Coulomb-aware ones to 5e-5 rad (about three cells of its
    400-cell grid: a cell whose walk ends on a knife edge may flip on another CPU)."""
    for n in names:
        m = condition_curves(n)["metrics"]
        for gt, cur in doc["conditions"][n]["metrics"].items():
            for metric, vals in cur.items():
                tol = 1e-9 if metric == "paper" else 5e-5
                assert m[gt][metric] == pytest.approx(vals, abs=tol), (n, gt, metric)


def test_stored_verdicts_follow_from_the_stored_curves():
    """Every condition is stored, and every verdict follows from the stored curves by the rule."""
    doc = load_conditions()
    assert not doc["missing"] and set(doc["conditions"]) == set(conditions())
    for gt in ("3-point", "4-point"):
        sp = systematic_spread(doc["conditions"], gt)
        assert sp["spread"] == pytest.approx(doc["systematic"][gt]["spread"], abs=1e-15)
        for n, c in doc["conditions"].items():
            cur = patched(doc["conditions"]["reference"], c) if conditions()[n].patch else c
            again = judge(cur, sp, gt)
            assert {m: v["verdict"] for m, v in again["metrics"].items()} == \
                {m: v["verdict"] for m, v in c["judged"][gt]["metrics"].items()}, (n, gt)


def test_stored_curves_of_a_sample_follow_from_the_records():
    """The stored simulated areas of :data:`SAMPLED_CONDITIONS` follow exactly from the records,
    and the metrics' areas of the 1.2 L object from the library."""
    doc = load_conditions()
    _areas_follow_from_the_records(doc, SAMPLED_CONDITIONS)
    _metrics_follow(doc, ["r_obj 1.2"])


@pytest.mark.slow
def test_stored_curves_of_every_condition_follow_from_the_records():
    """The whole recomputation: the simulated areas of every condition from the records, the
    metrics' areas of the 1.2 L object and of the object on the palm."""
    doc = load_conditions()
    _areas_follow_from_the_records(doc, list(doc["conditions"]))
    _metrics_follow(doc, ["r_obj 1.2", "on the palm"])

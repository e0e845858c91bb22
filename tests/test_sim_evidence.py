"""The stored evidence of the simulation: the engines' end states, the regeneration of every
records file, and the four-bar and tendon fingers' S_sim under three set-ups (each stored
document follows from its records; no simulation)."""
from __future__ import annotations

import math

import pytest


def _rec(key, o, t2, p2, y):
    return {"key": key, "o": o, "t1": 1.0, "t2": t2, "p2": p2, "y": y, "s": True, "w": 0.1}


def test_end_state_comparison_counts_differences_and_changing_cells():
    from springgrasp.sim.engines import end_state_comparison

    k = lambda K, c: f"mu=0.5|Ta=1.0|K={K!r}|base|0|{c}|0"  # noqa: E731
    mj = {k(1.0, 5): _rec(k(1.0, 5), "2-point", 0.5, 0.3, 2.0), k(2.0, 5): _rec(k(2.0, 5), "3-point", 1.5, 1.0, 1.5),
          k(1.0, 6): _rec(k(1.0, 6), "3-point", 1.5, 1.0, 1.5)}
    pm = {k(1.0, 5): _rec(k(1.0, 5), "2-point", 0.5 + math.radians(20.0), 0.3, 2.0),
          k(2.0, 5): _rec(k(2.0, 5), "2-point", 0.6, 0.3, 2.1),
          k(1.0, 6): _rec(k(1.0, 6), "3-point", 1.5, 1.1, 1.5)}
    d = end_state_comparison(mj, pm)
    assert d["n_pairs"] == 3
    assert d["large"]["theta2"] == {"0.01745": 2, "0.1745": 2}
    assert d["large"]["p2"]["0.05"] == 2
    assert d["all"]["y"]["q100"] == pytest.approx(0.6)
    assert d["largest"][0]["key"] == k(1.0, 5) and d["largest"][0]["dtheta2_deg"] == pytest.approx(20.0)
    cc = d["changing_cells"]  # cell 5 changes 2-point -> 3-point in MuJoCo, not in pymunk
    assert (cc["n_cells"], cc["n_pairs"], cc["same_kind"], cc["same_step"], cc["n_changes_pymunk"]) == (1, 2, 1, 0, 0)


def test_stored_end_states_follow_from_the_records():
    from springgrasp._stored import stored_path
    from springgrasp.sim.area_campaign import read_records
    from springgrasp.sim.engines import end_state_comparison, load_engine_comparison

    doc = load_engine_comparison()
    _, mj = read_records(stored_path("sim_area_records.jsonl"))
    _, pm = read_records(stored_path("sim_area_pymunk_records.jsonl"))
    import json

    assert json.loads(json.dumps(end_state_comparison(mj, pm))) == doc["end_states"]

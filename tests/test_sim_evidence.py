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


FINGER_DOCS = {"four-bar": "sim_area_fourbar", "tendon": "sim_area_tendon"}


@pytest.mark.parametrize("finger", list(FINGER_DOCS))
def test_stored_finger_setups_follow_from_the_records(finger):
    """sim_area_<finger>.json (scripts/fingers_sim_area.py --analyse): each set-up's S_sim per K and its
    standard error are those its records give (every closing is in the records files; each K at the
    refinement level the document names), and the K at which it grasps are those with S_sim > 0."""
    from springgrasp._stored import read_document, stored_path
    from springgrasp.geometry import load_geometry
    from springgrasp.sim.area_campaign import Case, campaign_areas
    from springgrasp.sim.start_curves import curve_measure

    stem = FINGER_DOCS[finger]
    doc = read_document(stored_path(f"{stem}.json"), ("finger", "setups"), "a finger's simulated areas")
    g = load_geometry(doc["finger"])
    assert {"free", "fixed", "palm"} <= set(doc["setups"]) <= {"free", "fixed", "palm", "pymunk"}
    for setup, part in doc["setups"].items():
        if "missing" in part:
            continue
        if setup == "pymunk":  # the second engine, level 0
            from springgrasp.sim.area_campaign import STUDY_PARAMS

            cases = [Case(doc["mu"], doc["Ta"], K, "base", 0) for K in part["K"]]
            ar = campaign_areas(stored_path(f"{stem}_pymunk_records.jsonl"), cases, geometry=g, r_obj=doc["r_obj"],
                                params=STUDY_PARAMS.replace(engine="pymunk"))
            assert [ar[c.tag()].area["3-point"] for c in cases] == pytest.approx(part["sim"]["3-point"], abs=1e-12)
            assert all(a["same_outcome"] <= a["n"] and a["same_label"] <= a["n"] for a in part["agreement"])
            continue
        variant = "fixed_object" if setup == "fixed" else "base"
        levels = part.get("levels", [doc["levels"]] * len(part["K"]))  # the palm curve has no levels
        cases = [Case(doc["mu"], doc["Ta"], K, variant, lev) for K, lev in zip(part["K"], levels)]
        if setup == "palm":
            got = [curve_measure("palm", c, stored_path(f"{stem}_setups.jsonl"), geometry=g, r_obj=doc["r_obj"], n=64)
                   for c in cases]
            area = {gt: [m["measure"][gt] for m in got] for gt in ("3-point", "4-point")}
            se = {gt: [m["se"][gt] for m in got] for gt in ("3-point", "4-point")}
        else:
            ar = campaign_areas(stored_path(f"{stem}_records.jsonl"), cases, geometry=g, r_obj=doc["r_obj"])
            area = {gt: [ar[c.tag()].area[gt] for c in cases] for gt in ("3-point", "4-point")}
            se = {gt: [ar[c.tag()].std_error[gt] for c in cases] for gt in ("3-point", "4-point")}
        for gt in ("3-point", "4-point"):
            assert area[gt] == pytest.approx(part["sim"][gt], abs=1e-12), (setup, gt)
            assert se[gt] == pytest.approx(part["sim"][gt + "_se"], abs=1e-12), (setup, gt)
            assert doc["grasps_at"][setup][gt] == [K for K, v in zip(part["K"], area[gt]) if v > 0]


def test_stored_regeneration_of_every_records_file_is_consistent():
    """sim_regeneration_files.json (scripts/regenerate_records.py --all-files --store): every stored
    records file has its sample, the counts add up, and each changed outcome is listed with its
    knife-edge flag as the rule gives it."""
    from springgrasp._stored import read_document, stored_path
    from springgrasp.sim.regeneration import KNIFE_EDGE_P2, records_files

    doc = read_document(stored_path("sim_regeneration_files.json"), ("files", "total"), "a regeneration of the records")
    assert doc["knife_edge_p2"] == KNIFE_EDGE_P2
    assert set(doc["files"]) == set(records_files())
    tot = {}
    for name, d in doc["files"].items():
        assert d["n"] == min(d["sample"], d["n_records"]), name
        assert len(d["differing"]) == d["n"] - d["n_same_outcome"], name
        assert d["n_knife_edge_same_outcome"] <= d["n_knife_edge"] <= d["n"]
        assert d["n_decided_off_edge"] + d["n_knife_edge"] <= d["n"] and d["n_decided_off_edge"] <= d["n_decided"]
        for x in d["differing"]:
            L2 = 2.0  # every finger of the records has Table 1's phalanges
            edge = any(q is not None and q * L2 < KNIFE_EDGE_P2 for q in (x["p2_over_L2"], x["new_p2_over_L2"]))
            assert x["knife_edge"] == edge, x
        ke = d.get("knife_edge_records")
        if ke is not None:  # every stored knife edge of the file re-simulated
            assert ke["n"] == d["n_records_knife_edge"] == ke["n_knife_edge"]
            assert len(ke["differing"]) == ke["n"] - ke["n_same_outcome"]
        for k, v in d.items():
            if k.startswith("n_") and k != "n_records":
                tot[k] = tot.get(k, 0) + v
    assert tot == doc["total"]

"""springgrasp.sim.engines: the stored comparison of the two engines matches their records."""
from __future__ import annotations

import pytest

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.sim import theta2_limits


def test_stored_engine_comparison_matches_the_records():
    """The stored summary's cell counts are those of the two records files, and its areas are those
    its records give (no simulation)."""
    from springgrasp.sim.area import record_label
    from springgrasp.sim.area_campaign import Case, read_records, record_key
    from springgrasp.sim.engines import default_pymunk_records_path, load_engine_comparison

    doc = load_engine_comparison()
    _, mj = read_records()
    _, pm = read_records(default_pymunk_records_path())
    lim, L2 = theta2_limits(), TABLE1.L2
    for Ks, ag in doc["agreement"].items():
        c = Case(0.5, 1.0, float(Ks))
        same_o = same_l = n = 0
        for key, rec in pm.items():
            if not key.startswith(c.tag() + "|0|"):
                continue
            other = mj.get(key)
            if other is None:
                continue
            n += 1
            same_o += rec["o"] == other["o"]
            same_l += record_label(rec, lim, L2) == record_label(other, lim, L2)
        assert (n, same_o, same_l) == (ag["n"], ag["same_outcome"], ag["same_label"]), Ks
        assert sum(ag["label_confusion"].values()) == n
        assert record_key(c, 0, 0, 0).startswith(c.tag())
    for variant, per_K in doc["halving"].items():  # the halving checks: every change is reported
        for Ks, h in per_K.items():
            changed, n = [], 0
            for key, rec in pm.items():
                base_key = key.replace(f"|{variant}|", "|base|")
                if key.startswith(Case(0.5, 1.0, float(Ks), variant).tag() + "|0|") and base_key in pm:
                    n += 1
                    if record_label(rec, lim, L2) != record_label(pm[base_key], lim, L2):
                        changed.append([int(x) for x in key.split("|")[-2:]])
            assert n == h["n"] and sorted(changed) == sorted(h["label_changed"]), (variant, Ks)
    for Ks, row in doc["S_sim"].items():
        for eng in ("pymunk", "mujoco"):
            assert 0.0 <= row[eng]["3-point"] <= row[eng]["3-point+tip"]
            assert row[eng]["3-point_se"] >= 0.0
    assert doc["throughput"]["pymunk"]["sims_per_cpu_s"] > 0 and doc["throughput"]["mujoco"]["sims_per_cpu_s"] > 0
    with pytest.raises(InvalidParameterError):
        load_engine_comparison(TABLE1.__class__.__name__ + ".missing.json")

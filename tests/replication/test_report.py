"""springgrasp.replication.report: the reproduction table regenerates, holds every number of Section 5
with the paper's value from the stored JSON, and no paper number appears as a model value."""
from __future__ import annotations

import json
from importlib import resources

import pytest

from springgrasp import replication as rp


DATA = resources.files("springgrasp").joinpath("data")


PAPER = json.loads(DATA.joinpath("paper_values.json").read_text())


TABLE = json.loads(DATA.joinpath("reproduction.json").read_text())


PAPER_NUMBERS = sorted({row["value"] for row in PAPER["k_bounds"]})


@pytest.fixture(scope="module")
def full_search():
    return rp.discrete_search()


def _approx_equal(a, b, rel=1e-9, path="") -> None:
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), f"{path}: keys {set(a) ^ set(b)}"
        for k in a:
            _approx_equal(a[k], b[k], rel, f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: length"
        for i, (x, y) in enumerate(zip(a, b)):
            _approx_equal(x, y, rel, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, (int, float)) and not isinstance(b, bool):
        assert b == pytest.approx(a, rel=rel, abs=1e-12), path
    else:
        assert a == b, path


def test_K_is_proportional_to_Ta():
    v1 = rp.quantities(Ta=1.0)
    v05 = rp.quantities(Ta=0.5)
    for k in rp.QUANTITIES:
        assert v05[k] == pytest.approx(0.5 * v1[k], rel=1e-14)


# --------------------------------------------------------------------------- the table
def test_table_regenerates_identically_from_the_quick_path(full_search):
    """reproduction.json (minus the fit-dependent summary) is exactly what build_table gives."""
    table = rp.jsonable(rp.build_table(search=full_search, ratio=rp.ratio_test(),
                                       roots=rp.solve_ratio_offsets(step_deg=0.05),
                                       fit_summary=TABLE["fit_summary"]))
    stored = {k: v for k, v in TABLE.items() if k not in ("search_summary", "fit_summary")}
    _approx_equal(stored, json.loads(json.dumps(table)))


def test_table_has_every_section5_number_with_paper_values_from_json():
    ids = [r["id"] for r in TABLE["rows"]]
    assert sorted(ids) == sorted(r["id"] for r in PAPER["k_bounds"])
    by_id = {r["id"]: r for r in PAPER["k_bounds"]}
    for row in TABLE["rows"]:
        assert row["paper"] == by_id[row["id"]]["value"]
        for key in ("model", "model_rel_error", "best_single_reading_value", "best_joint_reading_value",
                    "best_joint_convention_value", "verdict",
                    "most_likely_cause", "best_single_reading", "best_joint_reading"):
            assert row[key] is not None and row[key] != ""
        assert row["model_rel_error"] == pytest.approx(row["model"] / row["paper"] - 1)
        assert row["model"] == pytest.approx(row["model_via_k_ranges"], rel=1e-12)
        assert row["verdict"] in ("reproduced within printed precision", "not reproduced")


def test_no_paper_number_appears_as_a_model_value():
    computed_keys = ("model", "model_via_k_ranges", "model_range_end", "best_single_reading_value",
                     "best_joint_reading_value", "best_joint_convention_value")
    for row in TABLE["rows"]:
        for key in computed_keys:
            for p in PAPER_NUMBERS:
                assert row[key] != p, (row["id"], key)
    # the verdict is consistent with the values
    for row in TABLE["rows"]:
        ok = rp.within_printed_precision(row["model"], row["paper"]) or \
            rp.within_printed_precision(row["best_joint_reading_value"], row["paper"])
        assert (row["verdict"] == "reproduced within printed precision") == ok


def test_r4min_printed_vs_derived_row():
    r4 = TABLE["r4min_printed_vs_derived"]
    assert r4["printed"]["R4min"] > r4["derived"]["R4min"]
    assert r4["R4min_rel_difference_printed_vs_derived"] == pytest.approx(
        r4["printed"]["R4min"] / r4["derived"]["R4min"] - 1)

"""Replication of Section 5 (springgrasp.replication, data/reproduction.json,
data/convention_search.json).  Fast: the full discrete search takes < 1 s; no fit
with many starts is run here."""
from __future__ import annotations

import json
import math
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from springgrasp import TABLE1
from springgrasp import replication as rp
from springgrasp.kinematics import j2_entries, solve_linkage
from springgrasp.rbounds import r_bounds
from springgrasp.stiffness import k_ranges

DATA = resources.files("springgrasp").joinpath("data")
PAPER = json.loads(DATA.joinpath("paper_values.json").read_text())
TABLE = json.loads(DATA.joinpath("reproduction.json").read_text())
SEARCH = json.loads(DATA.joinpath("convention_search.json").read_text())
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


# --------------------------------------------------------------------------- the model path
def test_default_reading_is_the_library_model():
    """The default reading gives exactly what stiffness.k_ranges gives at the four bounds."""
    q = rp.quantities(rp.DEFAULT_READING)
    kr = k_ranges(TABLE1, mu=0.5, r_obj=1.5, Ta=1.0)
    for name, (gt, end) in rp.QUANTITY_BOUNDS.items():
        lib = float(kr[gt].K_at_R_min if end == "min" else kr[gt].K_at_R_max)
        assert q[name] == pytest.approx(lib, rel=1e-12)


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_section5_bounds_match_rbounds(variant):
    b = rp.section5_bounds(0.5, 1.5, variant)
    ref = r_bounds(TABLE1, 0.5, 1.5, variant=variant)
    for name, (gt, end) in rp.QUANTITY_BOUNDS.items():
        assert b[name]["R"] == pytest.approx(float(ref[gt][end].R), rel=1e-12)


@pytest.mark.parametrize("branch,offset,gsign,goff", [
    (1, -60.0, 1, 0.0), (1, -120.0, -1, 180.0), (-1, -60.0, 1, 180.0), (-1, -120.0, -1, 0.0), (1, 17.5, 1, 0.0),
])
def test_vectorised_offsets_match_geometry_path(branch, offset, gsign, goff):
    """The offset trick of _linkage (theta2 + offset at offset 0) equals a geometry with that psi and
    the library's own gamma convention, through stiffness.k_ranges."""
    rd = rp.Reading(branch=branch, phi3_offset_deg=offset, gamma_sign=gsign, gamma_offset_deg=goff)
    g = rd.geometry().replace(gamma_sign=gsign, gamma_offset_deg=goff)
    kr = k_ranges(g, mu=0.5, r_obj=1.5, Ta=1.0)
    q = rp.quantities(rd)
    for name, (gt, end) in rp.QUANTITY_BOUNDS.items():
        lib = float(kr[gt].K_at_R_min if end == "min" else kr[gt].K_at_R_max)
        if math.isnan(lib):
            assert math.isnan(q[name])
        else:
            assert q[name] == pytest.approx(lib, rel=1e-10)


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


def test_no_paper_number_in_library_source():
    src = Path(rp.__file__).parent.parent
    pattern = re.compile(r"0\.8097|3\.099|5\.355|0\.4068")
    for py in src.rglob("*.py"):
        assert not pattern.search(py.read_text(encoding="utf-8")), py


def test_printed_precision():
    assert rp.printed_decimals(0.8097) == 4 and rp.printed_decimals(1.093) == 3
    assert rp.within_printed_precision(0.80974, 0.8097)
    assert not rp.within_printed_precision(0.80976, 0.8097)
    assert not rp.within_printed_precision(float("nan"), 0.8097)


def test_paper_internal_inconsistency_of_Ta_half():
    cons = {c["id"]: c for c in TABLE["consistency"]}
    assert cons["K5_min_Ta0.5"]["consistent_with_eq11_scaling"] is False
    for k in ("K5_max_Ta0.5", "K5_min_Ta1.5", "K5_max_Ta1.5"):
        assert cons[k]["consistent_with_eq11_scaling"] is True
    for c in cons.values():
        assert c["model_scale_factor"] in (0.5, 1.5)


def test_r4min_printed_vs_derived_row():
    r4 = TABLE["r4min_printed_vs_derived"]
    assert r4["printed"]["R4min"] > r4["derived"]["R4min"]
    assert r4["R4min_rel_difference_printed_vs_derived"] == pytest.approx(
        r4["printed"]["R4min"] / r4["derived"]["R4min"] - 1)


# --------------------------------------------------------------------------- the search
def test_search_counts(full_search):
    assert full_search["n_readings"] == len(rp.discrete_readings(True)) == 2 * 4 * 6 * 2 * 2 * 5 * 2 * 2 * 3
    assert len(rp.discrete_readings(False)) == 64
    assert SEARCH["part2_readings_d0"]["summary"]["n_readings"] == full_search["n_readings"]


def test_stored_search_rows_decode_to_the_same_values():
    part = SEARCH["part2_readings_d0"]
    cols, codes = part["columns"], SEARCH["codes"]
    nq = len(rp.QUANTITIES)
    rows = part["rows"][::997]
    readings = []
    for row in rows:
        kw = {c: (codes[c][v] if c in codes else v) for c, v in zip(cols[:-nq], row[:-nq])}
        readings.append(rp.Reading(**kw))
    vals = rp.evaluate_readings(readings)
    for row, v in zip(rows, vals):
        for stored, new in zip(row[-nq:], v):
            if stored is None:
                assert not np.isfinite(new)
            else:
                assert new == pytest.approx(stored, rel=1e-6)


def test_ratio_depends_only_on_j2_at_the_five_point_pose(full_search):
    """K(R5min)/K(R5max): gamma, gamma0, its unit, the sign of Tk and the R-bound variant all cancel."""
    groups: dict[tuple, set] = {}
    for rd, v in zip(full_search["readings"], full_search["values"]):
        if np.isfinite(v[0]) and np.isfinite(v[1]):
            key = (rd.branch, rd.phi3_offset_deg, rd.j2_order, rd.mu_sign)
            groups.setdefault(key, set()).add(round(v[0] / v[1], 10))
    assert groups
    table = {(r["branch"], r["phi3_offset_deg"], r["j2_order"], r["mu_sign"]): r["ratio"] for r in rp.ratio_test()}
    for key, ratios in groups.items():
        assert len(ratios) == 1, key
        assert next(iter(ratios)) == pytest.approx(table[key], rel=1e-8)


def test_ratio_from_j2_alone_matches_a_direct_computation():
    """Independent path: solve_linkage + j2_entries at the 5-point pose, R bounds from rbounds."""
    b = r_bounds(TABLE1, 0.5, 1.5)
    lo, hi = b["5-point"]["min"], b["5-point"]["max"]
    pose = solve_linkage(float(lo.theta1), float(lo.theta2), TABLE1)
    X1, Y1, X2, Y2 = (float(v) for v in j2_entries(pose, TABLE1))

    def k_over_dgamma(R):
        return -(R * (Y2 - Y1) + Y1) / (R * (X2 + Y2 - X1 - Y1) + X1 + Y1)

    direct = k_over_dgamma(float(lo.R)) / k_over_dgamma(float(hi.R))
    row = [r for r in rp.ratio_test() if r["branch"] == 1 and r["phi3_offset_deg"] == -60.0
           and r["j2_order"] == "printed" and r["mu_sign"] == 1][0]
    assert row["ratio"] == pytest.approx(direct, rel=1e-12)
    q = rp.quantities()
    assert q["K(R5min)"] / q["K(R5max)"] == pytest.approx(direct, rel=1e-12)
    # with d = 0 the transmission sums are 1 (X1 + Y1 = X2 + Y2 = 1)
    assert X1 + Y1 == pytest.approx(1.0) and X2 + Y2 == pytest.approx(1.0)
    # and the ratio test's required Y2/Y1 gives back the paper ratio
    y = rp.required_y2_over_y1()
    R1, R2 = float(lo.R), float(hi.R)
    Y1t = 1.0
    Y2t = y * Y1t
    assert (R1 * (Y2t - Y1t) + Y1t) / (R2 * (Y2t - Y1t) + Y1t) == pytest.approx(rp.paper_ratio()["value"], rel=1e-12)


def test_solved_offsets_give_the_paper_ratio():
    roots = rp.solve_ratio_offsets(step_deg=0.5, j2_orders=("printed",), mu_signs=(1,))
    assert roots
    target = rp.paper_ratio()["value"]
    for r in roots:
        val = rp.conventions._five_point_ratio([r["phi3_offset_deg"]], r["branch"], r["j2_order"], r["mu_sign"])[0]
        assert val == pytest.approx(target, rel=1e-7)
    # the offsets psi = 120 deg suggests are not among them
    assert all(min(abs(r["phi3_offset_deg"] - o) for o in (-60, 60, -120, 120)) > 5 for r in roots)


# --------------------------------------------------------------------------- fits
def test_quick_fit_reports_residuals():
    spec = rp.fit_specs()[0]
    res = rp.fit_hidden_parameters(n_starts=2, specs=[spec], seed=1)
    assert res["kind"].startswith("fit (NOT a reproduction)")
    assert res["n_runs"] == 2
    for f in res["fits"]:
        assert set(f["log_residuals"]) == set(rp.QUANTITIES)
        tgt = rp.paper_targets()
        for k, q in enumerate(rp.QUANTITIES):
            assert f["log_residuals"][q] == pytest.approx(math.log(abs(f["values"][q]) / tgt[k]))
            assert f["rel_errors"][q] == pytest.approx(f["values"][q] / tgt[k] - 1)


def test_stored_fits_are_fits_with_residuals_and_recompute():
    fits = SEARCH["part4_fits"]
    assert fits["kind"].startswith("fit (NOT a reproduction)")
    assert fits["n_runs"] >= 100
    tgt = rp.paper_targets()
    for f in fits["fits"][:5] + fits["best_distinct"][:5]:
        rd = rp.FitSpec(**f["spec"]).reading(f["d"], f["alpha_deg"], f["phi3_offset_deg"])
        K = rp.evaluate_readings([rd])[0]
        for k, q in enumerate(rp.QUANTITIES):
            assert K[k] == pytest.approx(f["values"][q], rel=1e-9)
            assert f["rel_errors"][q] == pytest.approx(K[k] / tgt[k] - 1, rel=1e-6, abs=1e-12)
    assert fits["n_distinct_matching"] == len({(tuple(sorted(f["spec"].items())), round(f["d"], 2),
                                                round(f["alpha_deg"]), round(f["phi3_offset_deg"]))
                                               for f in fits["fits"]
                                               if f["all_positive"] and f["max_abs_rel_error"] < fits["match_tol"]})


@pytest.mark.parametrize("x", [(0.4, -20.0, -10.0), (0.0, 0.0, -60.0), (1.2, 40.0, -100.0), (0.7, 170.0, 30.0)])
def test_lean_fit_path_matches_evaluate_readings(x):
    ref = rp.section5_bounds()
    th1 = np.array([ref[q]["theta1"] for q in rp.QUANTITIES])
    th2 = np.array([ref[q]["theta2"] for q in rp.QUANTITIES])
    poses = (np.concatenate([th1, th1]), np.concatenate([th2, np.zeros(4)]),
             np.array([ref[q]["R"] for q in rp.QUANTITIES]), TABLE1)
    for spec in rp.fit_specs():
        K, closes = rp.fits._fit_values(np.array(x), spec, poses)
        K2 = rp.evaluate_readings([spec.reading(*x)])[0]
        if closes:
            np.testing.assert_allclose(K, K2, rtol=1e-10)
        else:
            assert np.isnan(K2).any()


# --------------------------------------------------------------------------- machine independence
def test_best_reading_is_the_same_under_ulp_perturbations(full_search):
    """Equivalent readings give the same K up to a few ulp, so a bare argmin picks
    whichever is smaller on the machine at hand.  The stored best single reading
    of every quantity and the stored joint ranking must be what the tie rule
    (:data:`TIE_TOLERANCE`, then the simplest reading, then the order searched)
    gives when every K of the search moves by up to 8 ulp (16 draws); and the
    rule must have room: tied errors lie within 1e-12 of each other, the next
    reading at least 1e-6 away (a reading nearer than that would be a knife
    edge of the tie rule itself, and fails here)."""
    from springgrasp.replication.conventions import (TIE_TOLERANCE, _best_reading_index, _logerr, _n_differences,
                                                     _rank_readings)

    readings, vals = full_search["readings"], full_search["values"]
    tgt = rp.paper_targets()
    rng = np.random.default_rng(0)
    simple = np.array([_n_differences(r) for r in readings])
    top = [j["label"] for j in full_search["joint"]]

    def worst_of(v):
        with np.errstate(divide="ignore", invalid="ignore"):
            mag = np.abs(np.log(np.abs(v) / tgt[None, :]))
        return np.where(np.isfinite(mag), mag, np.inf).max(axis=1)

    n_bad = np.sum(~(vals > 0), axis=1)
    err = _logerr(vals, tgt[None, :])
    for k in range(len(rp.QUANTITIES)):  # the rule's room, per quantity
        e = np.sort(err[np.isfinite(err[:, k]), k])
        gaps = e - e[0]
        assert gaps[gaps <= TIE_TOLERANCE].max() < 1e-12 and gaps[gaps > TIE_TOLERANCE].min() > 1e-6
    w = worst_of(vals)
    for nb in np.unique(n_bad[np.argsort(w)][:50]):  # and in the joint ranking's leading groups
        g = np.sort(w[(n_bad == nb) & np.isfinite(w)])
        d = np.diff(g)
        assert not np.any((d > 1e-12) & (d <= 1e-6))
    argmin_picks = {q: set() for q in rp.QUANTITIES}
    for _ in range(16):
        v = vals * (1.0 + rng.integers(-8, 9, vals.shape) * np.finfo(float).eps)
        e = _logerr(v, tgt[None, :])
        for k, q in enumerate(rp.QUANTITIES):
            i = _best_reading_index(e[:, k], readings)
            assert readings[i].label() == full_search["per_quantity"][q]["best_reading_label"]
            argmin_picks[q].add(int(np.argmin(e[:, k])))
        order = _rank_readings(np.sum(~(v > 0), axis=1), worst_of(v), readings, simplicity=simple)[:len(top)]
        assert [readings[i].label() for i in order] == top
    # the rule is needed: a bare argmin is not stable under the same perturbations
    assert any(len(p) > 1 for p in argmin_picks.values())


def test_stored_best_readings_follow_the_tie_rule():
    """reproduction.json's best single readings are the ones the tie rule picks here."""
    from springgrasp.replication.conventions import _best_reading_index, _logerr

    readings = list(rp.discrete_readings(True))
    vals = rp.evaluate_readings(readings)
    for row in TABLE["rows"]:
        k = rp.QUANTITIES.index(row["quantity"])
        i = _best_reading_index(_logerr(row["Ta"] * vals[:, k], row["paper"]), readings)
        assert readings[i].label() == row["best_single_reading"], row["id"]

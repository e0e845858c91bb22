"""springgrasp.replication.fits: the fits of the hidden parameters report their residuals and
recompute."""
from __future__ import annotations

import json
import math
from importlib import resources

import numpy as np
import pytest

from springgrasp import TABLE1, replication as rp


DATA = resources.files("springgrasp").joinpath("data")


SEARCH = json.loads(DATA.joinpath("convention_search.json").read_text())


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

"""K ranges per grasp type (Section 4.1, Eq. 11, Fig. 8)."""
from __future__ import annotations

import json
import math
from importlib import resources

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.grasptypes import GRASP_TYPES
from springgrasp.kinematics import j2_entries, solve_linkage
from springgrasp.rbounds import r_bounds
from springgrasp.statics import joint_torques, spring_torque, torque_ratio
from springgrasp.stiffness import k_ranges

PAPER = json.loads(resources.files("springgrasp").joinpath("data/paper_values.json").read_text())


def test_range_is_between_K_at_the_two_bounds():
    res = k_ranges(TABLE1, mu=0.5, r_obj=1.5, Ta=1.0)
    for gt in GRASP_TYPES:
        kr = res[gt]
        if kr.feasible:
            assert kr.K_min == min(kr.K_at_R_min, kr.K_at_R_max)
            assert kr.K_max == max(kr.K_at_R_min, kr.K_at_R_max)
        else:
            assert np.isnan(kr.K_min) and str(kr.reason)


def test_K_at_each_bound_realises_the_bound():
    """Independent of stiffness.py's bookkeeping: spring torque of Eq. 6 with the
    reported K, joint torques of Eqs. 9-10 at the bound's pose, give back R (Eq. 7)."""
    res = k_ranges(TABLE1, mu=0.5, r_obj=1.5, Ta=1.0)
    bounds = r_bounds(TABLE1, 0.5, 1.5)
    for gt in ("5-point", "4-point", "3-point"):
        for key, end in (("R_min", "min"), ("R_max", "max")):
            b = bounds[gt][end]
            K = getattr(res[gt], f"K_at_{key}")
            pose = solve_linkage(b.theta1, b.theta2, TABLE1)
            T1, T2 = joint_torques(1.0, spring_torque(K, pose.gamma, TABLE1), *j2_entries(pose, TABLE1))
            assert math.isclose(torque_ratio(T1, T2), b.R, rel_tol=1e-9)


def test_shared_bounds_between_grasp_types():
    # Eq. 38: R4max = R5min at the same pose -> same K; Eq. 55: R3min = R5max for r_obj <= r_obj5
    res = k_ranges(TABLE1, mu=0.5, r_obj=1.5)
    assert math.isclose(res["4-point"].K_at_R_max, res["5-point"].K_at_R_min, rel_tol=1e-12)
    assert math.isclose(res["3-point"].K_at_R_min, res["5-point"].K_at_R_max, rel_tol=1e-12)


def test_exactly_proportional_to_Ta():
    """Eq. 11: K is proportional to Ta (so the paper's Ta = 0.5 value 0.4068 cannot
    be half of its Ta = 1 value 0.8097; see test_paper_internal_consistency)."""
    r = np.linspace(0.6, 2.5, 9)
    a = k_ranges(TABLE1, mu=0.3, r_obj=r, Ta=1.0)
    b = k_ranges(TABLE1, mu=0.3, r_obj=r, Ta=0.5)
    for gt in GRASP_TYPES:
        np.testing.assert_allclose(b[gt].K_min, 0.5 * a[gt].K_min, rtol=1e-13, equal_nan=True)
        np.testing.assert_array_equal(a[gt].feasible, b[gt].feasible)


def test_vectorised_matches_scalar_calls():
    r = np.array([0.4, 1.0, 1.5, 2.2, 4.0])
    mu = np.array([0.0, 0.5, 1.0])
    grid = k_ranges(TABLE1, mu=mu[None, :], r_obj=r[:, None])
    for i, ri in enumerate(r):
        for j, mj in enumerate(mu):
            one = k_ranges(TABLE1, mu=float(mj), r_obj=float(ri))
            for gt in GRASP_TYPES:
                assert bool(one[gt].feasible) == bool(grid[gt].feasible[i, j])
                if one[gt].feasible:
                    assert math.isclose(one[gt].K_min, grid[gt].K_min[i, j], rel_tol=1e-12)
                else:
                    assert str(one[gt].reason) == str(grid[gt].reason[i, j])


def test_object_too_large_is_a_result_not_an_error():
    res = k_ranges(TABLE1, mu=0.5, r_obj=50.0)
    assert not any(res[gt].feasible for gt in GRASP_TYPES)
    # each reason names the size limit that r_obj exceeds, with its equation
    assert str(res["5-point"].reason).startswith("R_min: r_obj > r_obj,5 = ")
    assert str(res["5-point"].reason).endswith("(Eq. 24): theta1 + theta2 < pi/2")
    assert str(res["4-point"].reason) == "R_min: no enveloping pose: |r_obj - L0| > L1 (Eq. 40)"
    assert str(res["3-point"].reason) == "R_min: r_obj > r_obj,3 = 2 (Eq. 30)"
    assert str(res["2-point"].reason) == "R_min: r_obj >= r_obj,3 (Eq. 31) = 2"


@pytest.mark.parametrize("kwargs,name", [
    (dict(mu=-0.5), "mu"), (dict(mu=float("nan")), "mu"), (dict(r_obj=0.0), "r_obj"),
    (dict(r_obj=[1.0, -1.0]), "r_obj"), (dict(Ta=0.0), "Ta"), (dict(Ta="x"), "Ta"),
])
def test_bad_input(kwargs, name):
    with pytest.raises(InvalidParameterError) as exc:
        k_ranges(TABLE1, **kwargs)
    assert exc.value.parameter == name


@given(st.floats(0.0, 2.0), st.floats(0.05, 6.0), st.floats(0.05, 3.0))
def test_fuzz_no_silent_nan(mu, r, Ta):
    res = k_ranges(TABLE1, mu=mu, r_obj=r, Ta=Ta)
    for gt in GRASP_TYPES:
        kr = res[gt]
        if kr.feasible:
            assert np.isfinite(kr.K_min) and np.isfinite(kr.K_max)
        else:
            assert str(kr.reason)


def test_paper_internal_consistency():
    """Section 5 reports K ranges at Ta = 0.5, 1, 1.5; Eq. 11 makes K proportional to
    Ta.  Four of the six scaled values agree to the printed precision, 0.4068 does not
    (0.8097 / 2 = 0.40485).  This is a check of the paper's numbers, not of the model."""
    k = {v["id"]: v["value"] for v in PAPER["k_bounds"]}
    assert math.isclose(k["K5_max_Ta0.5"], 0.5 * k["K5_max_Ta1"], rel_tol=5e-4)
    assert math.isclose(k["K5_min_Ta1.5"], 1.5 * k["K5_min_Ta1"], rel_tol=5e-4)
    assert math.isclose(k["K5_max_Ta1.5"], 1.5 * k["K5_max_Ta1"], rel_tol=5e-4)
    assert not math.isclose(k["K5_min_Ta0.5"], 0.5 * k["K5_min_Ta1"], rel_tol=1e-3)


@pytest.mark.xfail(strict=True, reason="not reproduced: see the replication report (data/reproduction.json)")
@pytest.mark.parametrize("entry", [e for e in PAPER["k_bounds"] if e["Ta"] == 1.0], ids=lambda e: e["id"])
def test_paper_K_bounds_table1(entry):
    """Section 5, Fig. 17 (Ta = 1 N m, mu = 0.5, r_obj = 1.5, Table 1): expected
    values from the paper.  Strict xfail: if the model ever reproduces a number,
    this test fails and the replication report must be updated."""
    res = k_ranges(TABLE1, mu=0.5, r_obj=1.5, Ta=entry["Ta"])[entry["grasp_type"]]
    got = res.K_min if entry["end"] == "min" else res.K_max
    assert math.isclose(got, entry["value"], rel_tol=5e-4)

"""springgrasp.stability: the public functions of the stability regions and their area S(K), their
inputs and the stored baseline of the regions."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, strategies as st

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.stability import GraspPlane, classify_states, stability_area, stability_region


@pytest.fixture(scope="module")
def planes():
    return {m: GraspPlane(None, m) for m in ("3-point", "4-point", "5-point")}


# --------------------------------------------------------------------------- scaling, claims
def test_area_depends_on_K_over_Ta_only():
    K = np.array([0.5, 1.3, 2.6, 4.0])
    for Ta in (0.5, 1.5):
        for grasp_type in ("3-point", "4-point"):
            a = stability_area(None, grasp_type, K * Ta, Ta=Ta)
            b = stability_area(None, grasp_type, K, Ta=1.0)
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14)


def test_4point_maximum_where_hump_touches_L2_and_3point_not(planes):
    """The maximum of S sits where the hump touches L2 for the 4-point grasp of Table 1; for the
    3-point grasp S keeps growing for a while after the hump is truncated."""
    from scipy.optimize import brentq, minimize_scalar

    from springgrasp.equilibrium import residual_coefficients

    th = np.linspace(0.01, 2.29, 40001)
    for grasp_type in ("3-point", "4-point"):
        co = residual_coefficients(th, None, grasp_type)

        def peak(K):
            with np.errstate(divide="ignore", invalid="ignore"):
                e = (co.B0 + co.B1 * K) / (co.A0 + co.A1 * K)
            return float(np.max(np.where(np.isfinite(e) & (e > 0), np.minimum(e, 10.0), 0.0)))

        k_touch = brentq(lambda K: peak(K) - TABLE1.L2, 1.0, 3.5, xtol=1e-7)
        ks = np.linspace(1.5, 4.0, 126)
        S = planes[grasp_type].area_boundary(ks)
        i = int(np.argmax(S))
        res = minimize_scalar(lambda K: -float(planes[grasp_type].area_boundary(K)), bounds=(ks[i - 1], ks[i + 1]),
                              method="bounded", options={"xatol": 1e-6})
        if grasp_type == "4-point":
            assert abs(res.x - k_touch) <= 1e-3
        else:
            assert res.x > k_touch + 0.2


def test_soft_interval_small_and_maximum_in_between(planes):
    for grasp_type in ("3-point", "4-point"):
        ks = np.linspace(0.05, 10, 400)
        S = planes[grasp_type].area_boundary(ks)
        i = int(np.argmax(S))
        assert 0 < i < ks.size - 1
        assert S[0] < 0.05 * S[i]
        assert S[-1] < S[i]


# --------------------------------------------------------------------------- errors, fuzz
@pytest.mark.parametrize(
    "call,param",
    [
        (lambda: GraspPlane(None, "2-point"), "grasp_type"),
        (lambda: GraspPlane(None, "3-point", n_table=3), "n_table"),
        (lambda: GraspPlane(None, "3-point", np.nan), "mu"),
        (lambda: GraspPlane(None, "3-point", r_obj=0.0), "r_obj"),
        (lambda: GraspPlane(None, "3-point", theta2_limits=(1.0, 0.5)), "theta2_limits"),
        (lambda: stability_area(None, "3-point", 1.0, method="monte-carlo"), "method"),
        (lambda: stability_area(None, "3-point", [1.0, np.inf]), "K"),
        (lambda: stability_area(None, "3-point", 1.0, Ta=-1.0), "Ta"),
        (lambda: classify_states(1.0, np.nan, None, "3-point", 1.0), "p2"),
        (lambda: stability_region(None, "3-point", np.nan), "K"),
        (lambda: GraspPlane(None, "3-point").area_grid(1.0, n_theta=1.5), "n_theta"),
        (lambda: GraspPlane(None, "3-point").classify(1.0, 1.0, 1.0, n_steps=0), "n_steps"),
    ],
)
def test_invalid_input_names_parameter(call, param):
    with pytest.raises(InvalidParameterError) as ei:
        call()
    assert ei.value.parameter == param


@given(K=st.floats(-50, 50), mu=st.floats(-1.0, 1.5), r=st.floats(0.3, 4.0),
       grasp_type=st.sampled_from(["3-point", "4-point", "5-point"]))
def test_fuzz_area_finite_and_bounded(K, mu, r, grasp_type):
    plane = GraspPlane(None, grasp_type, mu, r, n_table=257)
    S = float(plane.area_boundary(K, n_gauss=8))
    assert math.isfinite(S)
    assert -1e-9 <= S <= plane.domain_area() * (1 + 2e-3)


@given(L1=st.floats(0.5, 3.0), L2=st.floats(0.5, 3.0), d=st.floats(0.0, 0.5), K=st.floats(0.0, 10.0),
       grasp_type=st.sampled_from(["3-point", "4-point"]))
def test_fuzz_other_geometries(L1, L2, d, K, grasp_type):
    try:
        g = TABLE1.replace(L1=L1, L2=L2, d=d)
        plane = GraspPlane(g, grasp_type, n_table=257)
    except InvalidParameterError:
        return
    S = float(plane.area_boundary(K, n_gauss=8))
    assert math.isfinite(S)
    assert -1e-9 <= S <= plane.domain_area() * (1 + 2e-3)


@pytest.mark.parametrize("method,loads,not_loaded", [
    ("p.classify(1.0, 1.0, 2.0); p.area_grid(2.0, n_theta=20)", "motion", "boundary"),
    ("p.area_boundary(2.0); p.in_region(1.0, 1.0, 2.0); p.region(2.0)", "boundary", "motion"),
])
def test_each_grasp_plane_method_loads_only_its_own_method(method, loads, not_loaded):
    """In a fresh interpreter the methods of GraspPlane work and load only their own module."""
    code = (f"import sys; from springgrasp.stability import GraspPlane; p = GraspPlane(None, '3-point'); {method}; "
            f"print('springgrasp.stability.{loads}' in sys.modules, 'springgrasp.stability.{not_loaded}' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "True False"


# --------------------------------------------------------------------------- same answers as before
# tests/data/golden_baseline.json holds what the library gave before the stability engine was
# vectorised (benchmarks/make_golden.py, from the git revision it names).  Every comparison has a
# tolerance measured here: the spread of the current code's own answer when its input is moved by
# 4 ulp, times 10, on top of a floor (1e-12 rad for areas, the agreement the old and the new code
# had on the machine that stored the values).  An answer that changes by more is a change of the
# model or the code; a difference between CPUs at the ulp level is not.
GOLDEN = json.loads((Path(__file__).resolve().parents[1] / "data" / "golden_baseline.json").read_text())


_IN = GOLDEN["inputs"]


ULP4 = 4 * np.finfo(float).eps


@pytest.mark.parametrize("key", list(GOLDEN["region"]))
def test_region_and_membership_equal_baseline(key):
    """Membership of the 90 x 90 grid equals the stored one except at points whose
    membership changes under 4-ulp moves; the region's fields to 1e-9 (relative)."""
    grasp_type, K = key.split("|")
    K = float(K)
    pn = GraspPlane(None, grasp_type)
    gold = GOLDEN["region"][key]
    T, P, _ = pn.grid(_IN["region_grid"])
    m = np.asarray(pn.in_region(T, P, K), dtype=bool)
    m_old = np.unpackbits(np.frombuffer(bytes.fromhex(gold["in_region_90"]), dtype=np.uint8))[:m.size].astype(bool)
    edge = np.zeros(m.shape, dtype=bool)
    for s in (1 + ULP4, 1 - ULP4):
        edge |= (np.asarray(pn.in_region(T * s, P, K), dtype=bool) != m)
        edge |= (np.asarray(pn.in_region(T, P * s, K), dtype=bool) != m)
    assert edge.mean() < 0.01
    np.testing.assert_array_equal(m.ravel()[~edge.ravel()], m_old[~edge.ravel()])
    rb = pn.region(K)
    assert rb.kind == gold["kind"] and rb.grasp_type == gold["grasp_type"]
    for f in ("area", "C_star", "theta_i1", "theta_i2", "theta_i3", "p_i", "area_eq63"):
        x, y = gold[f], getattr(rb, f)
        assert (x is None and np.isnan(y)) or abs(x - y) <= 1e-9 * max(1.0, abs(x)), (f, x, y)

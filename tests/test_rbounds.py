"""Tests of springgrasp.rbounds: the R bounds of Section 3.2 (Eqs. 33-62).

Every closed form is checked against an independent numerical solution of the
contact constraints (19)-(20) plus the bound's condition (F1 = 0 and/or
F_palm = 0 from the joint-torque balance and Eq. 12), implemented from scratch
in tests/conftest_rbounds.py.  Paper-derived numbers appear only as expected
values, with their provenance.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from conftest_rbounds import contact_residuals, forces, grid, numeric_enveloping, numeric_five_point, solve_all
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from springgrasp import TABLE1, FingerGeometry, InvalidParameterError
from springgrasp.grasptypes import r_obj3_max, r_obj5_max
from springgrasp.rbounds import BoundPose, r2_max, r2_min, r3_max, r3_min, r4_max, r4_min, r5_max, r5_min, r_bounds

ALL = [r5_max, r5_min, r4_max, r4_min, r3_max, r3_min, r2_max, r2_min]
MU, R_OBJ = 0.5, 1.5  # Section 5 example: mu = 0.5, r_obj = 1.5, Table 1


def geom(L0, L1, L2):
    return FingerGeometry(L0=L0, L1=L1, L2=L2)


def f(x):
    return float(np.asarray(x))


def reason_ok(s, ok):
    return isinstance(s, str) and ((s == "" or s.startswith("note: ")) if ok else (s != "" and not s.startswith("note")))


def root_in_R(fun, hi=1e3):
    """Root of a function of R on (0, hi) (linear in R for fixed pose)."""
    return brentq(fun, 0.0, hi, xtol=1e-15, rtol=1e-14)


# ============================================================================= expected values, Table 1
def test_table1_r5_max_eq36():
    # exact hand evaluation: cos th2 = 5/13, sin th2 = 12/13 (Eqs. 23, 34), e = 1 (Eq. 15):
    # R5max = 1 / (1 + 1.5 (5/13 + 0.5 * 12/13)) = 26/59 (Eq. 36)
    b = r5_max(TABLE1, MU, R_OBJ)
    assert bool(b.feasible) and b.reason.item() == ""
    assert f(b.R) == pytest.approx(26 / 59, rel=1e-14)


def test_table1_r5_min_eq37():
    # exact hand evaluation of Eq. 37: C_F1 = 0.8 + 0.5 * 0.6 = 1.1,
    # cos(th1+th2) = -3.2/13, sin(th1+th2) = 12.6/13, C_F2 = -9.5/13,
    # R5min = 1.1 / ((1 + 16.5/13) 1.1 + 0.5 * 9.5/13) = 14.3/37.2
    b = r5_min(TABLE1, MU, R_OBJ)
    assert bool(b.feasible)
    assert f(b.R) == pytest.approx(14.3 / 37.2, rel=1e-14)
    assert f(r5_min(TABLE1, MU, R_OBJ, "printed").R) == pytest.approx(14.3 / 37.2, rel=1e-14)


def test_table1_r4_min_eq42_printed_vs_derived():
    # Expected values: Eq. 42 evaluated by hand at Table 1, mu = 0.5, r_obj = 1.5:
    # printed formula 0.22225, re-derived 0.21728.
    printed = r4_min(TABLE1, MU, R_OBJ, variant="printed")
    derived = r4_min(TABLE1, MU, R_OBJ, variant="derived")
    assert f(printed.R) == pytest.approx(0.22225, abs=5e-6)
    assert f(derived.R) == pytest.approx(0.21728, abs=5e-6)
    assert bool(printed.feasible) and bool(derived.feasible)
    # same pose (Eqs. 39-41 are correct), only the formula differs
    assert f(printed.theta2) == f(derived.theta2) and f(printed.p2) == f(derived.p2)


def test_table1_r3_max_eq43_45():
    # Table 1 has L1 = L2 - L0: theta1 = 0, p2 = 2, cos th2 = -0.28, sin th2 = 0.96 (Eqs. 44-45),
    # R3max = 2 / (2 + 1.5 (-0.28 + 0.5 * 0.96)) = 20/23 (Eq. 43); Eq. 47 is not used
    for v in ("derived", "printed"):
        b = r3_max(TABLE1, MU, R_OBJ, v)
        assert bool(b.feasible)
        assert f(b.R) == pytest.approx(20 / 23, rel=1e-14)
        assert f(b.theta1) == 0.0


def test_table1_structure_matches_fig17():
    """Fig. 17 (Section 5): 0.8097 is both the lower K limit of the 5-point and of the 4-point
    range, 1.093 both the upper 5-point and the lower 3-point one.  K depends on (R, pose) only,
    so the R bounds behind them must coincide: R4max = R5min (Eq. 38) and R3min = R5max
    (Eq. 55 with r_obj = 1.5 <= r_obj,5), at the same pose."""
    b = r_bounds(TABLE1, MU, R_OBJ)
    for a, c in ((b["4-point"]["max"], b["5-point"]["min"]), (b["3-point"]["min"], b["5-point"]["max"])):
        for k in ("R", "theta1", "theta2", "p2"):
            assert f(getattr(a, k)) == f(getattr(c, k))
    assert R_OBJ <= r_obj5_max(TABLE1)
    # Eq. 62: L0 < r_obj < r_obj,5 -> R2min = R4min
    assert f(b["2-point"]["min"].R) == f(b["4-point"]["min"].R)


def test_table1_feasibility_summary():
    b = r_bounds(TABLE1, MU, R_OBJ)
    feas = {(gt, w): bool(b[gt][w].feasible) for gt in b for w in b[gt]}
    assert all(v for k, v in feas.items() if k != ("2-point", "max"))
    # 2-point, R2max: theta1 + theta2 = arccot(0.5) = 63.4 deg with the contact at the tip needs theta2 < 0
    assert not feas[("2-point", "max")]
    assert "theta2 < 0" in b["2-point"]["max"].reason.item()
    assert math.degrees(f(b["2-point"]["max"].theta2)) < 0
    bp = r_bounds(TABLE1, MU, R_OBJ, "printed")
    assert not bool(bp["2-point"]["max"].feasible) and "Eqs. 56-60" in bp["2-point"]["max"].reason.item()


def test_r_bounds_keys_and_types():
    b = r_bounds(TABLE1, [0.2, 0.5], [[1.0], [1.5], [1.9]])
    assert list(b) == ["5-point", "4-point", "3-point", "2-point"]
    for gt, d in b.items():
        assert set(d) == {"min", "max"}
        for w, x in d.items():
            assert isinstance(x, BoundPose) and x.grasp_type == gt and x.bound == w
            for k in ("R", "theta1", "theta2", "p1", "p2", "y_obj", "feasible", "reason"):
                assert getattr(x, k).shape == (3, 2)


# ============================================================================= independent numerics
geoms5 = st.tuples(st.floats(0.2, 1.5), st.floats(0.05, 0.95), st.floats(0.5, 3.0)).map(
    lambda t: (t[0], t[0] + t[1] * t[2], t[2]))  # L0 <= L1 <= L0 + L2 (Eq. 21)


@settings(max_examples=12)
@given(g=geoms5, mu=st.floats(0.0, 1.0), t=st.floats(0.3, 1.0))
def test_r5_bounds_vs_numeric(g, mu, t):
    L0, L1, L2 = g
    r = t * r_obj5_max(geom(*g))
    hi, lo = r5_max(geom(*g), mu, r), r5_min(geom(*g), mu, r)
    assume(bool(hi.feasible) and bool(lo.feasible))
    sols = numeric_five_point(L0, L1, L2, r)
    assert len(sols) == 1
    th1, th2, p1, p2 = sols[0]
    assert np.allclose([f(hi.theta1), f(hi.theta2), f(hi.p1), f(hi.p2)], sols[0], atol=1e-7)
    if np.isfinite(hi.R):  # R5max: F1 = 0 (Eq. 35)
        R = root_in_R(lambda R: forces(L1, mu, th1, th2, p1, p2, R)[0])
        assert f(hi.R) == pytest.approx(R, rel=1e-8)
    else:
        assert forces(L1, mu, th1, th2, p1, p2, 1e6)[0] > 0
    if f(lo.R) > 0:  # R5min: F_palm = 0 (Eq. 12)
        R = root_in_R(lambda R: forces(L1, mu, th1, th2, p1, p2, R)[2])
        assert f(lo.R) == pytest.approx(R, rel=1e-8)
    else:
        assert forces(L1, mu, th1, th2, p1, p2, 1e-9)[2] >= 0
    assert f(lo.R) <= f(hi.R) * (1 + 1e-12)


@settings(max_examples=12)
@given(L0=st.floats(0.2, 1.5), L1=st.floats(0.5, 3.0), L2=st.floats(0.3, 3.0), mu=st.floats(0.0, 1.0),
       t=st.floats(0.02, 1.0))
def test_r4_min_vs_numeric(L0, L1, L2, mu, t):
    assume(L1 > L0)
    r = L0 + t * L1
    b = r4_min(geom(L0, L1, L2), mu, r)
    assume(bool(b.feasible))
    sols = numeric_enveloping(L0, L1, L2, r)
    assert len(sols) == 1
    th1, p1, p2, Y = sols[0]
    th2 = 0.5 * math.pi - th1
    assert np.allclose([f(b.theta1), f(b.p1), f(b.p2), f(b.y_obj)], sols[0], atol=1e-7)
    R = root_in_R(lambda R: forces(L1, mu, th1, th2, p1, p2, R)[2])  # F_palm = 0
    assert f(b.R) == pytest.approx(R, rel=1e-8)
    assert forces(L1, mu, th1, th2, p1, p2, R)[0] >= -1e-9  # F1 >= 0 there


@settings(max_examples=20)
@given(L0=st.floats(0.2, 1.2), L1=st.floats(0.3, 3.0), L2=st.floats(0.5, 3.0), mu=st.floats(0.0, 1.0),
       t=st.floats(0.3, 1.0))
def test_r3_max_vs_numeric(L0, L1, L2, mu, t):
    assume(L1 <= L0 + L2)
    g = geom(L0, L1, L2)
    r3 = r_obj3_max(g)
    assume(math.isfinite(r3))
    r = t * r3
    b = r3_max(g, mu, r)
    assume(bool(b.feasible))
    if L1 <= L2 - L0:  # theta1 = 0 limit: unknowns (th2, p2)
        fun = lambda x: contact_residuals(L0, L1, 0.0, x[0], None, x[1], r, r)
        sols = solve_all(fun, grid([0.3, 1.2, 2.4], [0.5 * L2]), [-0.5, -1], [math.pi + 0.5, L2 + 1])
        sols = [s for s in sols if s[1] >= -1e-9]  # p2 >= 0
        assert len(sols) == 1
        th1, (th2, p2) = 0.0, sols[0]
    else:  # p2 = L2: unknowns (th1, th2)
        fun = lambda x: contact_residuals(L0, L1, x[0], x[1], None, L2, r, r)
        sols = solve_all(fun, grid([0.05, 0.6, 1.2], [0.3, 1.2, 2.4]), [-0.5, -0.5], [math.pi + 0.5, math.pi + 0.5])
        sols = [s for s in sols if np.allclose(s, [f(b.theta1), f(b.theta2)], atol=1e-7)]
        assert len(sols) == 1
        (th1, th2), p2 = sols[0], L2
    assert np.allclose([f(b.theta1), f(b.theta2), f(b.p2)], [th1, th2, p2], atol=1e-7)
    R = root_in_R(lambda R: forces(L1, mu, th1, th2, 1.0, p2, R)[0])  # F1 = 0 (Eq. 35)
    assert f(b.R) == pytest.approx(R, rel=1e-8)
    assert forces(L1, mu, th1, th2, 1.0, p2, R)[2] >= -1e-9  # palm loaded


def numeric_palm_loss_3pt(L0, L1, mu, r, x0):
    """Eq. (20) with Y = r, F1 = 0, F_palm = 0; unknowns (th1, th2, p2, R)."""
    def fun(x):
        th1, th2, p2, R = x
        F1, F2, Fp = forces(L1, mu, th1, th2, 1.0, p2, R)
        return contact_residuals(L0, L1, th1, th2, None, p2, r, r) + [F1, Fp]
    return solve_all(fun, x0, [-1.0, -1.0, -5.0, -10.0], [math.pi, math.pi, 10.0, 10.0])


@settings(max_examples=10)
@given(g=geoms5, mu=st.floats(0.0, 0.2), t=st.floats(0.0, 1.0))
def test_r3_min_palm_loss_vs_numeric(g, mu, t):
    L0, L1, L2 = g
    gg = geom(*g)
    r5, r3 = r_obj5_max(gg), r_obj3_max(gg)
    assume(r3 > r5 * 1.001)
    r = r5 + t * (r3 - r5)
    assume(r > r5 * (1 + 1e-6))
    b = r3_min(gg, mu, r)
    assume(bool(b.feasible))
    starts = grid([0.1, 0.5, 1.0], [0.3, 0.9, 1.5], [0.5 * L2], [0.5])
    sols = [s for s in numeric_palm_loss_3pt(L0, L1, mu, r, starts) if s[2] > 0 and s[0] >= 0 and s[1] >= 0]
    assert any(np.allclose(s, [f(b.theta1), f(b.theta2), f(b.p2), f(b.R)], atol=1e-7) for s in sols)
    assert f(b.theta1 + b.theta2) == pytest.approx(math.atan2(1, mu), abs=1e-12)  # C_F2 = 0


def numeric_r2_max(L0, L1, L2, mu, r, x0):
    """Eq. (20) with p2 = L2, F1 = 0, F_palm = 0; unknowns (th1, th2, Y, R)."""
    def fun(x):
        th1, th2, Y, R = x
        F1, F2, Fp = forces(L1, mu, th1, th2, 1.0, L2, R)
        return contact_residuals(L0, L1, th1, th2, None, L2, Y, r) + [F1, Fp]
    return solve_all(fun, x0, [-math.pi, -math.pi, 0.0, -10.0], [math.pi, math.pi, 50.0, 10.0])


@settings(max_examples=10)
@given(L0=st.floats(0.2, 1.5), L1=st.floats(0.5, 3.0), L2=st.floats(0.5, 3.0), mu=st.floats(0.0, 0.5),
       u=st.floats(0.4, 0.99))
def test_r2_max_vs_numeric(L0, L1, L2, mu, u):
    # sample r so that the answer has 0 < theta1 < phi = arccot(mu), i.e. theta2 > 0 (sampling only):
    # the contact is (r sin phi, .), O2 = contact - L2 (cos phi, sin phi) = (L0 + L1 cos th1, .)
    phi = math.atan2(1, mu)
    th1 = u * phi
    r = (L0 + L1 * math.cos(th1) + L2 * math.cos(phi)) / math.sin(phi)
    g = geom(L0, L1, L2)
    b = r2_max(g, mu, r)
    assume(bool(b.feasible))
    starts = grid([0.3, 1.0], [0.3, 1.0], [r + 0.5 * L1, r + L1 + L2], [0.5])
    sols = [s for s in numeric_r2_max(L0, L1, L2, mu, r, starts) if s[0] >= 0]
    assert any(np.allclose(s, [f(b.theta1), f(b.theta2), f(b.y_obj), f(b.R)], atol=1e-7) for s in sols)
    assert f(b.y_obj) > r


# ============================================================================= forces at the bound poses
geometries = st.tuples(st.floats(0.1, 2.0), st.floats(0.2, 3.0), st.floats(0.2, 3.0))


@settings(max_examples=40)
@given(g=geometries, mu=st.floats(0.0, 1.5), r=st.floats(0.05, 5.0), variant=st.sampled_from(["derived", "printed"]))
def test_defining_forces_vanish_and_others_are_nonnegative(g, mu, r, variant):
    L0, L1, L2 = g
    b = r_bounds(geom(*g), mu, r, variant)
    zero_f1 = {("5-point", "max"), ("3-point", "max"), ("3-point", "min"), ("2-point", "max")}
    zero_palm = {("5-point", "min"), ("4-point", "max"), ("2-point", "max")}
    if variant == "derived":
        zero_palm |= {("4-point", "min")}
        if r > r_obj5_max(geom(*g)) or not math.isfinite(r_obj5_max(geom(*g))):
            zero_palm |= {("3-point", "min")}
    for gt in b:
        for w, x in b[gt].items():
            if not x.feasible:
                continue
            R = f(x.R)
            th1, th2, p2, Y = f(x.theta1), f(x.theta2), f(x.p2), f(x.y_obj)
            p1 = f(x.p1) if gt in ("5-point", "4-point") else None
            assert np.allclose(contact_residuals(L0, L1, th1, th2, p1, p2, Y, r), 0, atol=1e-9)
            if not math.isfinite(R) or p2 == 0:
                continue
            F1, F2, Fp = forces(L1, mu, th1, th2, 1.0 if p1 is None else p1, p2, R)
            scale = 1.0 + abs(F2) + abs(F1)
            assert F2 >= -1e-9 * scale
            if (gt, w) in zero_f1 and p1 is not None:
                assert abs(F1) <= 1e-8 * scale
            if (gt, w) in zero_palm and R > 0:
                assert abs(Fp) <= 1e-8 * scale
            if p1 is not None:
                assert F1 >= -1e-8 * scale
            if gt in ("5-point", "3-point"):
                assert Fp >= -1e-8 * scale


# ============================================================================= identities of the paper
@settings(max_examples=30)
@given(g=geometries, mu=st.floats(0.0, 1.0), r=st.floats(0.05, 4.0), variant=st.sampled_from(["derived", "printed"]))
def test_eq38_eq55_eq62_identities(g, mu, r, variant):
    gg = geom(*g)
    b = r_bounds(gg, mu, r, variant)
    L0, L1, L2 = g
    if L1 <= L0 + L2 and b["4-point"]["max"].feasible:  # Eq. 38
        assert f(b["4-point"]["max"].R) == f(b["5-point"]["min"].R)
    r5 = r_obj5_max(gg)
    if math.isfinite(r5) and r <= r5 and b["3-point"]["min"].feasible:  # Eq. 55, first case
        assert f(b["3-point"]["min"].R) == f(b["5-point"]["max"].R)
    m = b["2-point"]["min"]
    if m.feasible:  # Eq. 62
        if r <= L0:
            assert f(m.R) == 0.0
        elif math.isfinite(r5) and r < r5 or (L1 > L0 + L2):
            assert f(m.R) == f(b["4-point"]["min"].R)
        else:
            assert f(m.R) == f(b["3-point"]["min"].R)


@settings(max_examples=30)
@given(g=geometries, mu=st.floats(0.0, 1.0), r=st.floats(0.05, 4.0), lam=st.floats(0.1, 10.0))
def test_derived_bounds_are_dimensionally_consistent(g, mu, r, lam):
    """R and the angles are invariant, p1, p2, Y scale, when all lengths scale by lam."""
    a = r_bounds(geom(*g), mu, r)
    s = r_bounds(geom(*(lam * x for x in g)), mu, lam * r)
    for gt in a:
        for w in a[gt]:
            x, y = a[gt][w], s[gt][w]
            if x.feasible and y.feasible and np.isfinite(x.R):
                assert f(y.R) == pytest.approx(f(x.R), rel=1e-7, abs=1e-9)
                assert f(y.theta2) == pytest.approx(f(x.theta2), abs=1e-7)
                assert f(y.p2) == pytest.approx(lam * f(x.p2), rel=1e-7, abs=1e-9)


# ============================================================================= misprints
def test_eq42_misprint_printed_formula_does_not_balance_the_palm():
    b = r4_min(TABLE1, MU, R_OBJ, "printed")
    th1, th2, p1, p2 = f(b.theta1), f(b.theta2), f(b.p1), f(b.p2)
    _, _, Fp = forces(1.5, MU, th1, th2, p1, p2, f(b.R))
    assert abs(Fp) > 1e-2  # printed Eq. 42: F_palm != 0
    d = r4_min(TABLE1, MU, R_OBJ)
    assert abs(forces(1.5, MU, th1, th2, p1, p2, f(d.R))[2]) < 1e-14
    # the two agree for mu = 0 only where cos th1 = cos th2, i.e. th1 = th2 = pi/4
    r = 0.5 + 1.5 * math.cos(math.pi / 4)
    assert f(r4_min(TABLE1, 0.0, r, "printed").R) == pytest.approx(f(r4_min(TABLE1, 0.0, r).R), rel=1e-12)


def test_eq47_misprint_changes_r3_max():
    g = geom(0.5, 2.0, 2.0)  # L1 > L2 - L0: contact at the tip, Eqs. 46-48
    d, p = r3_max(g, MU, R_OBJ), r3_max(g, MU, R_OBJ, "printed")
    assert bool(d.feasible) and bool(p.feasible)
    th1, th2 = f(d.theta1), f(d.theta2)
    assert abs(forces(2.0, MU, th1, th2, 1.0, 2.0, f(d.R))[0]) < 1e-14  # derived: F1 = 0
    assert abs(forces(2.0, MU, th1, th2, 1.0, 2.0, f(p.R))[0]) > 0.1  # printed: not
    assert f(p.R) - f(d.R) > 0.5  # measured: 1.3534 vs 0.8036


def eqs49_51_corrected(L0, L1, mu, r):
    """Eqs. (49)-(51) with the corrections stated in the rbounds docstring."""
    H4 = (L0 + r * mu) * math.sqrt(1 + mu**2)
    c = math.sqrt(1 + (-(L0**2) - 2 * L0 * r * mu + 2 * r * H4 - r**2 * (1 + 2 * mu**2)) / (L1**2 * (1 + mu**2)))
    H5 = L1**2 * r * (L0 + r * mu) * (1 + mu**2) ** 1.5
    s = (L1**2 * r**2 * (1 + mu**2) ** 2 - H5) / (L1**3 * r * (1 + mu**2) ** 2)
    H6 = (1 + mu**2) ** 2 * c
    p2 = (-L0 * mu * H5 - L1**3 * r**2 * mu * H6 + r * (H5 - L0 * L1**3 * H6)) / (
        L1**2 * r * (L0 + r * mu) * (1 + mu**2) ** 2)
    return c, s, p2


@pytest.mark.parametrize("mu,r", [(0.0, 1.9), (0.05, 1.95), (0.1, 2.0)])
def test_eqs49_54_garbled_and_corrected_reading(mu, r):
    d = r3_min(TABLE1, mu, r)
    assert bool(d.feasible)
    c, s, p2 = eqs49_51_corrected(0.5, 1.5, mu, r)
    assert (c, s, p2) == (pytest.approx(math.cos(f(d.theta2)), abs=1e-12), pytest.approx(math.sin(f(d.theta2)), abs=1e-12),
                          pytest.approx(f(d.p2), abs=1e-12))
    # the printed Eqs. 49-54 give another, non-unit (cos, sin) and are not dimensionally consistent
    p = r3_min(TABLE1, mu, r, "printed")
    assert abs(f(p.R) - f(d.R)) > 1e-2
    q = r3_min(geom(1.0, 3.0, 4.0), mu, 2 * r, "printed")  # all lengths doubled
    assert abs(f(q.R) - f(p.R)) > 1e-3
    assert f(r3_min(geom(1.0, 3.0, 4.0), mu, 2 * r).R) == pytest.approx(f(d.R), rel=1e-12)


@settings(max_examples=30)
@given(g=geometries, mu=st.floats(0.0, 1.5), r=st.floats(0.05, 5.0))
def test_eqs56_60_printed_have_no_real_value(g, mu, r):
    p = r2_max(geom(*g), mu, r, "printed")
    assert not bool(p.feasible)


@pytest.mark.parametrize("mu,r", [(0.0, 1.9), (0.2, 1.5), (0.1, 1.2)])
def test_eqs56_57_corrected_reading_is_the_root_below_the_palm(mu, r):
    L0, L1, L2 = 0.5, 1.5, 2.0
    H7 = math.sqrt(L1**2 * (r - L2 * mu) ** 2 * (1 + mu**2))  # Eq. 58
    H8 = (r - L2 * mu) ** 2 * (1 + mu**2)  # Eq. 59
    H9sq = (L0**2 * L1 * (1 + mu**2) - 2 * L0 * H7 + L1 * ((r - L2 * mu) ** 2 - L1**2 * (1 + mu**2))) / L1  # Eq. 60^2
    assert H9sq < 0  # so the printed H9 = sqrt(H9sq) is imaginary
    S = math.sqrt(-(L1**2) * (1 + mu**2) * H7**2 * H9sq)
    den = L1**3 * (r - L2 * mu) * (1 + mu**2) ** 2
    c = (L1**2 * mu * H8 - L0 * L1 * mu * (1 + mu**2) * H7 - S) / den
    s = (L1**2 * H8 - L0 * L1 * (1 + mu**2) * H7 + mu * S) / den
    assert c * c + s * s == pytest.approx(1.0, abs=1e-12)
    # that (cos th2, sin th2) solves Eq. 20 with p2 = L2, th1 + th2 = arccot(mu), but with th1 < 0
    th12 = math.atan2(1, mu)
    th1 = th12 - math.atan2(s, c)
    Y = L1 * math.sin(th1) + L2 * math.sin(th12) + r * math.cos(th12)
    assert np.allclose(contact_residuals(L0, L1, th1, th12 - th1, None, L2, Y, r), 0, atol=1e-12)
    assert math.sin(th1) < 0
    d = r2_max(TABLE1, mu, r)
    assert f(d.theta1) > 0 and math.sin(f(d.theta1)) == pytest.approx(-math.sin(th1), abs=1e-12)


def test_eq37_printed_case_split_vs_derived():
    g = geom(1.0, 1.5, 2.0)
    r = 0.9  # r <= L0 but C_F1 = cos th1 + mu sin th1 > 0 at mu = 0.5 (th1 = 96 deg)
    d, p = r5_min(g, MU, r), r5_min(g, MU, r, "printed")
    assert bool(d.feasible) and f(d.R) > 0
    assert f(p.R) == 0.0 and not bool(p.feasible)  # printed "R5min > 0": palm force negative at small R
    assert "F_palm < 0" in p.reason.item()
    d0, p0 = r5_min(g, 0.0, r), r5_min(g, 0.0, r, "printed")  # mu = 0: the splits coincide
    assert f(d0.R) == f(p0.R) == 0.0 and bool(d0.feasible) and bool(p0.feasible)


# ============================================================================= reasons
def test_reasons():
    assert "Eq. 24" in r5_max(TABLE1, MU, 1.9).reason.item()
    g = geom(0.5, 3.0, 1.0)
    assert "Eq. 38" in r4_max(g, MU, 1.0).reason.item()
    assert "Eq. 29" in r3_max(g, MU, 1.0).reason.item()
    assert "Eq. 21" in r5_min(g, MU, 1.0).reason.item()
    assert bool(r4_min(g, MU, 1.0).feasible)
    # mu = 0.5, r_obj in (r_obj,5, r_obj,3]: the palm-loss 3-point pose needs the proximal phalanx in the object
    b = r3_min(TABLE1, MU, 1.9)
    assert not bool(b.feasible) and "proximal phalanx" in b.reason.item()
    assert bool(r3_min(TABLE1, 0.0, 1.9).feasible)
    # R5max = inf for small objects (F1 > 0 for every R)
    b = r5_max(TABLE1, 0.0, 0.4)
    assert bool(b.feasible) and f(b.R) == math.inf and b.reason.item().startswith("note: ")


# ============================================================================= vectorisation
def test_broadcasting_matches_scalar_calls():
    mu = np.array([0.0, 0.3, 0.8])[:, None]
    r = np.array([0.4, 1.0, 1.5, 1.9])[None, :]
    for variant in ("derived", "printed"):
        for fn in ALL:
            v = fn(TABLE1, mu, r, variant)
            assert v.R.shape == (3, 4)
            for i in range(3):
                for j in range(4):
                    s = fn(TABLE1, float(mu[i, 0]), float(r[0, j]), variant)
                    assert bool(s.feasible) == bool(v.feasible[i, j])
                    assert s.reason.item() == v.reason[i, j]
                    if s.feasible:
                        assert f(s.R) == v.R[i, j] and f(s.theta2) == v.theta2[i, j]


# ============================================================================= errors and fuzz
BAD_MU = [-0.1, math.nan, math.inf, "0.5", None, 0.5j, [0.1, -1.0], True]
BAD_R = [0.0, -1.0, math.nan, math.inf, "1", None, 1j, [1.0, 0.0], False]


@pytest.mark.parametrize("fn", ALL + [r_bounds], ids=lambda fn: fn.__name__)
def test_invalid_inputs_raise_naming_the_parameter(fn):
    for bad in BAD_MU:
        with pytest.raises(InvalidParameterError) as e:
            fn(TABLE1, bad, 1.0)
        assert e.value.parameter == "mu"
    for bad in BAD_R:
        with pytest.raises(InvalidParameterError) as e:
            fn(TABLE1, 0.5, bad)
        assert e.value.parameter == "r_obj"
    with pytest.raises(InvalidParameterError) as e:
        fn(TABLE1, 0.5, 1.0, "typo")
    assert e.value.parameter == "variant"
    with pytest.raises(InvalidParameterError) as e:
        fn("not a geometry file.json", 0.5, 1.0)
    assert e.value.parameter == "geometry"
    with pytest.raises(InvalidParameterError) as e:
        fn(TABLE1, [0.1, 0.2], [1.0, 1.2, 1.4])
    assert e.value.parameter == "r_obj"


junk = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5), st.text(max_size=3), st.none(),
                 st.lists(st.floats(-1, 3), max_size=3), st.complex_numbers(max_magnitude=2))


@settings(max_examples=30)
@given(mu=junk, r=junk)
def test_fuzz_only_invalid_parameter_error_escapes(mu, r):
    try:
        b = r_bounds(TABLE1, mu, r)
    except InvalidParameterError as e:
        assert e.parameter in ("mu", "r_obj")
    else:
        assert b["5-point"]["max"].R.shape == np.broadcast_shapes(np.shape(mu), np.shape(r))


@settings(max_examples=40)
@given(g=st.tuples(st.floats(0.02, 5.0), st.floats(0.02, 5.0), st.floats(0.02, 5.0)),
       mu=st.lists(st.floats(0.0, 3.0), min_size=1, max_size=4),
       r=st.lists(st.floats(1e-3, 20.0), min_size=1, max_size=4),
       variant=st.sampled_from(["derived", "printed"]))
def test_fuzz_no_nan_where_feasible(g, mu, r, variant):
    b = r_bounds(geom(*g), np.array(mu)[:, None], np.array(r)[None, :], variant)
    for gt in b:
        for w, x in b[gt].items():
            ok = x.feasible
            for k in ("R", "theta1", "theta2", "p2", "y_obj"):
                assert not np.isnan(getattr(x, k)[ok]).any(), (gt, w, k)
            if gt in ("5-point", "4-point"):
                assert not np.isnan(x.p1[ok]).any()
            assert (x.R[ok] >= 0).all()
            assert all(reason_ok(s, o) for s, o in zip(x.reason.flat, ok.flat))

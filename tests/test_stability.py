"""Stability regions and their area: the two independent methods against each
other and against closed forms; the mechanics of the direction of motion;
the Eq. (63) decomposition; error handling.

Measured agreement of the two methods (Table 1, modes 3/4/5-point, mu in
{0.2, 0.5, 1}, K in {0.5, 1, 2, 2.5, 3, 5}): max |S_a - S_b| = 9.5e-4 rad at a
100 x 100 grid (4.1 cell areas), 4.2e-4 at 200 x 200 (7.3 cells), 1.2e-4 at
400 x 400 (8.2 cells).  The tests use TOL_CELLS = 12 cell areas.
"""
from __future__ import annotations

import ast
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.equilibrium import equilibrium_curve, equilibrium_residual, trajectory
from springgrasp.kinematics import j2_entries, solve_linkage
from springgrasp.stability import (
    BASE,
    LIMIT_LOW,
    OUTSIDE,
    STABLE,
    TIP,
    GraspPlane,
    classify_states,
    in_stability_region,
    stability_area,
    stability_region,
)
from springgrasp.statics import contact_forces, joint_torques, spring_torque

TOL_CELLS = 12.0
N_GRID = 120


@pytest.fixture(scope="module")
def planes():
    return {m: GraspPlane(None, m) for m in ("3-point", "4-point", "5-point")}


# --------------------------------------------------------------------------- (a) vs (b)
@pytest.mark.parametrize(
    "grasp_type,mu,K",
    [
        ("3-point", 0.5, 1.0),
        ("3-point", 0.5, 2.5),  # truncated hump
        ("3-point", 0.5, 5.0),
        ("3-point", -0.5, 2.0),
        ("3-point", -0.2, 5.6),  # a pole of e next to the zero of G: a near-vertical branch of equilibria
        ("4-point", 0.5, 2.0),
        ("4-point", 0.5, 2.76),  # just after the hump touches L2: a pocket that slides off the tip
        ("4-point", 0.2, 4.0),
        ("5-point", 0.5, 1.0),
    ],
)
def test_boundary_integral_agrees_with_grid_classification(grasp_type, mu, K):
    plane = GraspPlane(None, grasp_type, mu)
    Sa = float(plane.area_boundary(K))
    Sb = float(plane.area_grid(K, n_theta=N_GRID))
    _, _, cell = plane.grid(N_GRID)
    assert abs(Sa - Sb) <= TOL_CELLS * cell, (Sa, Sb, (Sa - Sb) / cell)
    assert Sa > 0


def test_degenerate_vertical_equilibrium_line_is_no_outlier():
    """mu = -0.2, K = 5.575: T1 = T2 where G = 0, so A = B = 0 there and every p2
    is an equilibrium at that theta2 (e = B / A is 0/0).  Method (a) works with
    the residual, not with e, and gives no outlier there."""
    plane = GraspPlane(None, "3-point", -0.2)
    S = plane.area_boundary(np.array([5.57, 5.575, 5.58]))
    assert S[0] - 1e-6 <= S[1] <= S[2] + 1e-6


def test_agreement_improves_with_resolution(planes):
    plane = planes["4-point"]
    ks = np.array([1.0, 2.0, 2.5, 3.0, 4.0])
    Sa = plane.area_boundary(ks)
    d = [float(np.mean(np.abs(Sa - plane.area_grid(ks, n_theta=n)))) for n in (40, 160)]
    assert d[1] < 0.5 * d[0]


def test_boundary_integral_converged(planes):
    for grasp_type in ("3-point", "4-point"):
        fine = GraspPlane(None, grasp_type, n_table=8193)
        for K in (1.0, 2.5, 4.0):
            assert float(planes[grasp_type].area_boundary(K)) == pytest.approx(float(fine.area_boundary(K, n_gauss=48)), abs=2e-5)


# --------------------------------------------------------------------------- closed forms
def test_domain_area_closed_form(planes):
    L1, L2 = TABLE1.L1, TABLE1.L2
    te = math.acos(-L2 / (2 * L1))
    exact = te - 2 * L1 * (1 - math.sin(te)) / L2
    assert planes["3-point"].domain_area() == pytest.approx(exact, rel=1e-6)
    assert planes["3-point"].theta_top == pytest.approx(te)


def test_5point_area_closed_form(planes):
    """e = L1 - L0 is crossed upwards by every trajectory: the basin of a
    trajectory is all of it if it crosses the line inside D, i.e. the region is
    0 <= C <= C(0, L1 - L0)."""
    L1, L2 = TABLE1.L1, TABLE1.L2
    e = L1 - TABLE1.L0
    C5 = e * e + 2 * L1 * e
    t = np.linspace(0.0, planes["5-point"].theta_top, 200001)
    upper = np.minimum(trajectory(t, C5), L2)
    lower = np.minimum(np.maximum(0, -2 * L1 * np.cos(t)), L2)
    exact = np.trapezoid(np.maximum(upper - lower, 0), t) / L2
    for K in (0.1, 1.0, 10.0):
        assert float(planes["5-point"].area_boundary(K)) == pytest.approx(exact, abs=2e-6)


@pytest.mark.parametrize("grasp_type,K,kind", [("3-point", 1.0, "tangent"), ("3-point", 2.0, "tangent"),
                                         ("3-point", 2.5, "truncated"), ("3-point", 4.0, "truncated"),
                                         ("4-point", 2.0, "tangent"), ("4-point", 3.5, "truncated")])
def test_eq63_terms_sum_to_area_for_single_hump(planes, grasp_type, K, kind):
    reg = planes[grasp_type].region(K)
    assert reg.kind == kind
    assert reg.area_eq63 == pytest.approx(reg.area, abs=2e-4)
    # p_i of Eq. (64) is the equilibrium value at theta_i2, and the bounding
    # trajectory passes through (theta_i2, p_i)
    assert reg.p_i == pytest.approx(float(equilibrium_curve(reg.theta_i2, grasp_type=grasp_type, K=K)), rel=1e-3)
    assert float(trajectory(reg.theta_i2, reg.C_star)) == pytest.approx(reg.p_i, rel=2e-3)
    assert reg.theta_i1 < reg.theta_i2 < reg.theta_i3
    if kind == "tangent":
        # tangency: C(theta2, e(theta2)) is stationary along e at theta_i2
        h = 1e-4
        t = reg.theta_i2 + np.array([-h, 0.0, h])
        ee = equilibrium_curve(t, grasp_type=grasp_type, K=K)
        C = ee * ee + 2 * TABLE1.L1 * ee * np.cos(t)
        assert abs(C[2] - C[0]) / (2 * h) < 2e-2 * abs(C[1])
    else:
        # truncation: the bounding trajectory reaches L2 where the curve comes back below L2
        assert float(equilibrium_curve(reg.theta_i3, grasp_type=grasp_type, K=K)) == pytest.approx(TABLE1.L2, rel=2e-3)


def test_pocket_case_is_not_eq63(planes):
    """Just after the 4-point hump touches L2 the region is not the single-hump
    region of Eq. (63): the states under the part of the hump above L2 slide off
    the tip.  The general boundary integral (checked against method b) is smaller."""
    reg = planes["4-point"].region(2.76)
    assert reg.kind == "other"
    assert reg.area < reg.area_eq63 - 1e-3


# --------------------------------------------------------------------------- mechanics of the motion
@given(st.floats(0.3, 2.0), st.floats(0.2, 1.8), st.floats(0.2, 1.3), st.floats(0.0, 4.0))
def test_direction_from_virtual_work(theta2, p2, theta1, K):
    """With the contact point fixed in space, the joint torques do the work
    p1 F1 d(theta1) on the self-adaptive motion (mu = 0: the normal force does
    none), and p2 decreases when theta1 grows: F1 > 0 closes the proximal
    phalanx and moves the state to smaller p2 (and theta2, for C > 0)."""
    g = TABLE1
    L1 = g.L1
    P = L1 * np.exp(1j * theta1) + p2 * np.exp(1j * (theta1 + theta2))

    def moved(d):
        t1 = theta1 + d
        v = P - L1 * np.exp(1j * t1)
        return t1, float(np.angle(v) - t1), float(abs(v))

    h = 1e-6
    t1p, t2p, p2p = moved(h)
    t1m, t2m, p2m = moved(-h)
    dth2 = (t2p - t2m) / (2 * h)
    dp2 = (p2p - p2m) / (2 * h)
    assert dp2 < 0
    if p2 * p2 + 2 * L1 * p2 * math.cos(theta2) > 0:
        assert dth2 < 0
    pose = solve_linkage(theta1, theta2, g)
    X1, Y1, X2, Y2 = j2_entries(pose, g)
    if max(abs(X1), abs(Y1), abs(X2), abs(Y2)) > 1e3:
        return
    Tk = spring_torque(K, pose.gamma, g)
    T1, T2 = joint_torques(1.0, Tk, X1, Y1, X2, Y2)
    p1 = 0.7
    F1, _ = contact_forces(1.0, Tk, p1, p2, theta2, 0.0, X1, Y1, X2, Y2, g)
    work = T1 * 1.0 + T2 * dth2  # per unit d(theta1)
    assert work == pytest.approx(p1 * F1, rel=1e-5, abs=1e-7)
    Q = equilibrium_residual(theta2, p2, None, "3-point", K=K, Ta=1.0, mu=0.0)
    assert np.sign(Q) == np.sign(F1) or abs(F1) < 1e-9


def test_classify_outcomes(planes):
    plane = planes["3-point"]
    K = 2.0
    reg = plane.region(K)
    # a state on the equilibrium curve stays there
    t = 1.8
    e = float(equilibrium_curve(t, K=K))
    out, fin = plane.classify(t, e, K)
    assert out == STABLE and fin == pytest.approx(t)
    # states just above / below the curve converge onto it
    for dp in (+0.05, -0.05):
        out, fin = plane.classify(t, e + dp, K)
        assert out == STABLE
        pe = float(trajectory(fin, float(e + dp) ** 2 + 2 * TABLE1.L1 * (e + dp) * math.cos(t)))
        assert abs(float(equilibrium_residual(fin, pe, K=K))) < 1e-2
    # high on the left: F1 > 0, the finger straightens to the joint limit
    out, fin = plane.classify(0.5, 1.5, K)
    assert out == LIMIT_LOW and fin == pytest.approx(0.0)
    # just above the bounding trajectory C*, left of the region: with this soft spring the
    # distal joint opens to its lower limit (no state of this plane reaches the tip at K = 2)
    t3 = reg.theta_i2 + 0.3 * (reg.theta_i3 - reg.theta_i2)
    out, fin = plane.classify(t3, float(trajectory(t3, reg.C_star)) + 0.02, K)
    assert out == LIMIT_LOW and fin == pytest.approx(0.0)
    # C < 0 is outside the plane
    out, _ = plane.classify(2.2, 0.3, K)
    assert out == OUTSIDE


def test_stiff_spring_slides_off_the_tip(planes):
    """With a stiff spring (K = 10 N m/rad) the same kind of start, just above the bounding
    trajectory C* left of the region, closes the distal joint until the contact leaves the tip."""
    plane = planes["3-point"]
    K = 10.0
    reg = plane.region(K)
    t3 = reg.theta_i2 + 0.3 * (reg.theta_i3 - reg.theta_i2)
    for dp in (0.02, 0.05, 0.1):
        out, fin = plane.classify(t3, float(trajectory(t3, reg.C_star)) + dp, K)
        assert out == TIP and fin > t3


def test_c_zero_boundary():
    """On the C = 0 trajectory (the plane's edge, p1 = 0) above the curve: with a stiff spring
    (K = 10 N m/rad) every state is stable; with a soft one (K = 0.5) the outcome alternates
    between reaching the joint O2 and stable from one theta2 to the next (the edge runs along the
    lattice), a knife edge, so only the two are asserted there."""
    plane = GraspPlane(None, "3-point", 0.0)
    ts = np.linspace(1.6, 2.3, 8)
    p = -2 * TABLE1.L1 * np.cos(ts)
    out, _ = plane.classify(ts, p, 10.0)
    assert (out == STABLE).all()
    out, _ = plane.classify(ts, p, 0.5)
    assert set(out.tolist()) == {BASE, STABLE}


def test_in_region_matches_classification(planes):
    rng = np.random.default_rng(3)
    for grasp_type, K in (("3-point", 2.0), ("4-point", 3.0)):
        plane = planes[grasp_type]
        t = rng.uniform(0, plane.theta_top, 3000)
        p = rng.uniform(0, TABLE1.L2, 3000)
        a = plane.in_region(t, p, K)
        out, _ = plane.classify(t, p, K, n_steps=4000)
        b = out == STABLE
        assert np.mean(a == b) > 0.995
        assert a.any() and (~a).any()
    assert in_stability_region(1.8, 0.9, None, "3-point", 2.0).dtype == bool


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


# --------------------------------------------------------------------------- layout
PKG = Path(__file__).resolve().parents[1] / "src" / "springgrasp" / "stability"


def _imports(path: Path, top_level_only: bool) -> set[str]:
    tree = ast.parse(path.read_text())
    nodes = tree.body if top_level_only else list(ast.walk(tree))
    out: set[str] = set()
    for node in nodes:
        if isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:  # relative: resolve inside springgrasp.stability
                base = ["springgrasp", "stability"][: 3 - node.level] if node.level <= 2 else []
                mod = ".".join(base + ([mod] if mod else []))
                if not node.module:
                    out.update(f"{mod}.{a.name}" for a in node.names)
                    continue
            out.add(mod)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_method_b_imports_nothing_from_method_a():
    """motion.py (anywhere in the file) and everything it imports at module level
    inside the package (transitively) never reach boundary.py."""
    seen: set[str] = set()
    todo = ["springgrasp.stability.motion"]
    while todo:
        mod = todo.pop()
        if mod in seen:
            continue
        seen.add(mod)
        name = mod.rsplit(".", 1)[-1]
        path = PKG / f"{name}.py" if mod != "springgrasp.stability" else PKG / "__init__.py"
        imps = _imports(path, top_level_only=(mod != "springgrasp.stability.motion"))
        assert "springgrasp.stability.boundary" not in imps, (mod, imps)
        todo += [m for m in imps if m.startswith("springgrasp.stability")]
    assert "springgrasp.stability.plane" in seen
    code = ("import sys, numpy as np; import springgrasp.stability.motion as m; "
            "from springgrasp.stability import GraspPlane; p = GraspPlane(None, '3-point'); "
            "m.area_grid(p, np.array([2.0]), 20, 20, 80); "
            "print('springgrasp.stability.boundary' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "False"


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


def test_method_a_does_not_follow_the_motion():
    assert "springgrasp.stability.motion" not in _imports(PKG / "boundary.py", top_level_only=False)


# --------------------------------------------------------------------------- same answers as before
# tests/data/golden_baseline.json holds what the library gave before the stability engine was
# vectorised (benchmarks/make_golden.py, from the git revision it names).  Every comparison has a
# tolerance measured here: the spread of the current code's own answer when its input is moved by
# 4 ulp, times 10, on top of a floor (1e-12 rad for areas, the agreement the old and the new code
# had on the machine that stored the values).  An answer that changes by more is a change of the
# model or the code; a difference between CPUs at the ulp level is not.
GOLDEN = json.loads((Path(__file__).parent / "data" / "golden_baseline.json").read_text())
_IN = GOLDEN["inputs"]
ULP4 = 4 * np.finfo(float).eps
AREA_FLOOR = 1e-12


def _golden(values):
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def _assert_areas_equal_golden(plane, K, S, gold):
    """|S - golden| < 1e-12 + 10 x the spread of S over K (1 +- 4 ulp), NaN where the golden is NaN.

    The measured tolerance is capped at 1e-10 rad (its largest value here is about 1e-12): a change
    that made S sensitive at the ulp level would fail, not widen its own tolerance."""
    spread = np.maximum(np.abs(plane.area_boundary(K * (1 + ULP4)) - S), np.abs(plane.area_boundary(K * (1 - ULP4)) - S))
    tol = AREA_FLOOR + 10.0 * spread
    np.testing.assert_array_equal(np.isnan(S), np.isnan(gold))
    ok = ~np.isnan(gold)
    assert ok.any() and np.all(np.isfinite(tol[ok])) and tol[ok].max() < 1e-10
    np.testing.assert_array_less(np.abs(S - gold)[ok], tol[ok])


@pytest.mark.parametrize("key", list(GOLDEN["area"]))
def test_area_boundary_equals_baseline(key):
    grasp_type, mu = key.split("|")
    K = np.array(_IN["area_K"])
    plane = GraspPlane(None, grasp_type, float(mu))
    _assert_areas_equal_golden(plane, K, plane.area_boundary(K), _golden(GOLDEN["area"][key]))


@pytest.mark.parametrize("key", list(GOLDEN["area_dense"]))
def test_area_boundary_equals_baseline_on_a_dense_K_grid(key):
    """Dense in K (steps of 0.03 [1/rad], through the K where the curve leaves
    D or a pole of e appears) and off the nominal friction and object."""
    grasp_type, mu, r_obj = key.split("|")
    K = np.array(_IN["dense_K"])
    plane = GraspPlane(None, grasp_type, float(mu), float(r_obj))
    _assert_areas_equal_golden(plane, K, plane.area_boundary(K), _golden(GOLDEN["area_dense"][key]))


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_area_boundary_of_one_K_equals_its_value_among_many(grasp_type):
    """The K values are evaluated in blocks that share a window of the table:
    the area of a K alone (its own window) is the area of that K in a block."""
    plane = GraspPlane(None, grasp_type)
    K = np.linspace(0.05, 10.0, 300)
    S = plane.area_boundary(K)
    for i in [0, 1, 63, 64, 150, 201, 299]:
        assert float(plane.area_boundary(K[i])) == pytest.approx(float(S[i]), abs=1e-12)
    # the reverse order gives other blocks
    np.testing.assert_allclose(plane.area_boundary(K[::-1])[::-1], S, rtol=0, atol=1e-12)


@pytest.mark.parametrize("key", list(GOLDEN["motion"]))
def test_motion_equals_baseline(key):
    """Outcomes of the motion and where it ends (to 1e-9 rad; the lattice step is 1e-3 rad)
    equal the stored ones at the 1000 random states, none of which changes its outcome when
    moved by 4 ulp (asserted).  The last 30 states lie on C = 0 (the lower edge of D), where a
    4-ulp move can decide the outcome: there the stored outcome must be one of those the moved
    states give (a knife edge, reported, not pinned)."""
    grasp_type, mu, K = key.split("|")
    K = float(K)
    pn = GraspPlane(None, grasp_type, float(mu))
    t, p = np.array(_IN["motion_theta2"]), np.array(_IN["motion_p2"])
    gold = GOLDEN["motion"][key]
    o_old = np.array([int(c) for c in gold["outcome"]])
    f_old = _golden(gold["theta2_final"])
    o, f = pn.classify(t, p, K)
    same = lambda a, b: (np.isnan(a) & np.isnan(b)) | (np.abs(a - b) <= 1e-9)  # noqa: E731
    edge = np.zeros(t.shape, dtype=bool)
    seen = [o]
    for s in (1 + ULP4, 1 - ULP4):
        for tt, pp in ((t * s, p), (t, p * s)):
            oo, ff = pn.classify(tt, pp, K)
            edge |= (oo != o) | ~same(ff, f)
            seen.append(oo)
    rand = np.arange(t.size) < 1000
    assert not edge[rand].any()
    np.testing.assert_array_equal(o[rand], o_old[rand])
    assert np.all(same(f, f_old)[rand])
    c0 = ~rand
    assert np.all(same(f, f_old)[c0 & ~edge]) and np.all((o == o_old)[c0 & ~edge])
    assert np.all(np.any(np.stack(seen)[:, c0] == o_old[c0], axis=0))
    assert float(pn.area_grid(K, n_theta=60)) == pytest.approx(gold["area_grid_60"], abs=1e-12)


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


def test_design_equals_baseline_to_printed_digits():
    """K_opt and S_max to the 6 digits the book prints; S(K) as the areas above."""
    from springgrasp.design import design

    gold = GOLDEN["design"]
    b = design(None, 1.0, 0.5, 1.5, n_k=201)
    assert gold["best_grasp_type"] == b.best_grasp_type
    for gt, ma in gold["grasp_types"].items():
        mb = b.grasp_types[gt]
        assert f"{ma['K_opt']:.6g} {ma['S_max']:.6g}" == f"{mb.K_opt:.6g} {mb.S_max:.6g}"
        np.testing.assert_allclose(mb.S, _golden(ma["S"]), rtol=0, atol=1e-11)


def test_robust_design_equals_baseline_to_printed_digits():
    from springgrasp.design import robust_design

    gold = GOLDEN["robust_design"]
    kw = dict(gold["inputs"])
    kw["mu_range"], kw["r_obj_range"] = tuple(kw["mu_range"]), tuple(kw["r_obj_range"])
    b = robust_design(None, 1.0, 0.5, 1.5, **kw)
    assert gold["grasp_type"] == b.grasp_type and gold["grasp_type_mean"] == b.grasp_type_mean
    for gt, ra in gold["grasp_types"].items():
        rb = b.grasp_types[gt]
        for f in ("K_worst", "worst", "K_mean", "mean", "area_loss"):
            x = math.nan if ra[f] is None else ra[f]  # None: stored NaN (a grasp type with no range)
            assert f"{x:.4g}" == f"{getattr(rb, f):.4g}", (gt, f)
        np.testing.assert_allclose(rb.S_worst, _golden(ra["S_worst"]), rtol=0, atol=1e-11)


def test_bounded_search_matches_scipy():
    from scipy.optimize import minimize_scalar

    from springgrasp.design import _minimize_bounded

    for f, (a, b) in ((lambda x: (x - 0.3) ** 2, (0.0, 1.0)), (lambda x: -np.sin(3 * x) * np.exp(-x), (0.1, 2.0)),
                      (lambda x: abs(x - 1.7), (1.0, 3.0))):
        r = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-7})
        m = _minimize_bounded(lambda x: float(f(x)), a, b, 1e-7)
        assert m.x == r.x and m.fun == r.fun and m.success == r.success


def test_elliptic_integral_matches_scipy():
    from scipy.special import ellipkinc

    from springgrasp.stability.boundary import _ellip_f

    rng = np.random.default_rng(2)
    phi = rng.uniform(0.0, np.pi, 20000)
    m = rng.uniform(0.0, 0.999, 20000)
    np.testing.assert_allclose(_ellip_f(phi, m), ellipkinc(phi, m), rtol=2e-14, atol=0)


def test_validation_once_per_design_call(monkeypatch):
    """One design() call validates mu and loads the geometry once in the design
    and stability code (the K ranges of springgrasp.stiffness are a separate
    public call)."""
    import springgrasp._validation as V
    import springgrasp.design as D
    import springgrasp.equilibrium as E
    import springgrasp.stability.plane as PL

    calls = {"mu": 0, "geometry": 0}
    orig_scalar, orig_array, orig_load = V.real_scalar, V.real_array, D.load_geometry

    def count_mu(fn):
        def f(name, *a, **k):
            calls["mu"] += name == "mu"
            return fn(name, *a, **k)
        return f

    def load(g):
        calls["geometry"] += 1
        return orig_load(g)

    for mod in (D, E, PL):
        for name, fn in (("real_scalar", orig_scalar), ("real_array", orig_array)):
            if getattr(mod, name, None) is fn:
                monkeypatch.setattr(mod, name, count_mu(fn))
        if getattr(mod, "load_geometry", None) is orig_load:
            monkeypatch.setattr(mod, "load_geometry", load)
    ranges = D._k_ranges(orig_load(None), 0.5, 1.5, 1.0)
    D.design(None, 1.0, 0.5, 1.5, n_k=41, ranges=ranges)
    assert calls == {"mu": 1, "geometry": 1}


def test_range_search_walk_equals_stepping_walk():
    """The paper's walk by sparse-table search gives the outcomes of stepping
    through the lattice point by point (the general walker)."""
    from springgrasp.stability import motion

    for grasp_type, mu, K in (("3-point", 0.5, 2.5), ("4-point", 0.5, 2.76), ("3-point", -0.2, 5.6)):
        plane = GraspPlane(None, grasp_type, mu)
        rng = np.random.default_rng(11)
        t, p = rng.uniform(0.0, plane.theta_top, 5000), rng.uniform(0.0, 2.0, 5000)
        idx, C, Q0 = motion._start(plane, t, p, np.array([K]))
        act = np.isfinite(Q0[0]) & (Q0[0] != 0)
        st = idx[act]
        lat = motion._lattice(plane, np.array([K]), 800)
        row = np.zeros(st.size, np.intp)
        a = motion.walk(lat, plane.L1, plane.L2, row, t[st], C[st], np.sign(Q0[0, act]))
        b = motion._walk_paper(lat, plane.L1, plane.L2, row, t[st], C[st], np.sign(Q0[0, act]))
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_allclose(a[1], b[1], rtol=0, atol=1e-12)


def test_coulomb_metric_without_friction_on_a_thin_cylinder_is_the_paper_metric():
    from springgrasp.stability import stability_area

    for K in (1.0, 2.5):
        paper = stability_area(None, "3-point", K, mu=0.0, method="grid", n_theta=80)
        coulomb = stability_area(None, "3-point", K, mu=0.0, r_obj=1e-9, method="grid", metric="coulomb", n_theta=80)
        assert float(coulomb) == pytest.approx(float(paper), abs=2 * (2.3 / 80) * (1 / 80))
    # with friction the static-friction band holds states at rest: a different, larger region near the optimum
    a = stability_area(None, "3-point", 3.0, method="grid", metric="coulomb", n_theta=80)
    b = stability_area(None, "3-point", 3.0, method="grid", n_theta=80)
    assert float(a) > float(b)
    from springgrasp import InvalidParameterError

    with pytest.raises(InvalidParameterError) as ei:
        stability_area(None, "3-point", 1.0, metric="coulomb")
    assert ei.value.parameter == "metric"
    with pytest.raises(InvalidParameterError) as ei:
        stability_area(None, "5-point", 1.0, method="grid", metric="coulomb")
    assert ei.value.parameter == "grasp_type"

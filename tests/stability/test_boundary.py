"""springgrasp.stability.boundary (method b): the boundary integral of the stability region against the
grid classification, closed forms and the stored baseline."""
from __future__ import annotations

import ast
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from springgrasp import TABLE1
from springgrasp.equilibrium import equilibrium_curve, trajectory
from springgrasp.stability import GraspPlane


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


# --------------------------------------------------------------------------- layout
PKG = Path(__file__).resolve().parents[2] / "src" / "springgrasp" / "stability"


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


def test_elliptic_integral_matches_scipy():
    from scipy.special import ellipkinc

    from springgrasp.stability.boundary import _ellip_f

    rng = np.random.default_rng(2)
    phi = rng.uniform(0.0, np.pi, 20000)
    m = rng.uniform(0.0, 0.999, 20000)
    np.testing.assert_allclose(_ellip_f(phi, m), ellipkinc(phi, m), rtol=2e-14, atol=0)

"""The layout of :mod:`springgrasp.stability`: method (b) is independent of
method (a), and both reproduce the frozen copy of the module they replace.

``_baseline_stability`` / ``_baseline_design`` are the implementations before
the vectorisation over K (kept for these comparisons and the benchmarks only).
"""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import _baseline_stability as old
from springgrasp.stability import GraspPlane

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


def test_method_a_does_not_follow_the_motion():
    assert "springgrasp.stability.motion" not in _imports(PKG / "boundary.py", top_level_only=False)


# --------------------------------------------------------------------------- same answers as before
CASES = [("3-point", 0.5), ("3-point", -0.2), ("4-point", 0.5), ("4-point", 0.2), ("5-point", 0.5)]


@pytest.mark.parametrize("grasp_type,mu", CASES)
def test_area_boundary_equals_baseline(grasp_type, mu):
    K = np.concatenate([np.linspace(0.05, 10.0, 120), [2.5, 2.76, 5.575, 5.6]])
    a = old.GraspPlane(grasp_type, mu=mu).area_boundary(K)
    b = GraspPlane(None, grasp_type, mu).area_boundary(K)
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-12)


@pytest.mark.parametrize("grasp_type,mu,K", [("3-point", 0.5, 2.5), ("4-point", 0.5, 2.76), ("3-point", -0.2, 5.6),
                                             ("4-point", 0.2, 4.0), ("3-point", 0.0, 10.0)])
def test_motion_equals_baseline(grasp_type, mu, K):
    po, pn = old.GraspPlane(grasp_type, mu=mu), GraspPlane(None, grasp_type, mu)
    rng = np.random.default_rng(7)
    t = np.concatenate([rng.uniform(-0.1, 3.2, 6000), np.linspace(1.6, 2.2, 30)])
    p = np.concatenate([rng.uniform(-0.1, 2.1, 6000), -3.0 * np.cos(np.linspace(1.6, 2.2, 30))])  # + C = 0 states
    oa, fa = po.classify(t, p, K)
    ob, fb = pn.classify(t, p, K)
    np.testing.assert_array_equal(ob, oa)
    np.testing.assert_allclose(fb, fa, rtol=0, atol=1e-12)
    assert float(pn.area_grid(K, n_theta=60)) == pytest.approx(float(po.area_grid(K, n_theta=60)), abs=1e-12)


@pytest.mark.parametrize("grasp_type,K", [("3-point", 2.5), ("4-point", 2.76), ("4-point", 2.0), ("3-point", 1.0)])
def test_region_and_membership_equal_baseline(grasp_type, K):
    po, pn = old.GraspPlane(grasp_type), GraspPlane(None, grasp_type)
    T, P, _ = pn.grid(90)
    np.testing.assert_array_equal(pn.in_region(T, P, K), po.in_region(T, P, K))
    ra, rb = po.region(K), pn.region(K)
    assert rb.kind == ra.kind and rb.grasp_type == ra.mode
    for f in ("area", "C_star", "theta_i1", "theta_i2", "theta_i3", "p_i", "area_eq63"):
        x, y = getattr(ra, f), getattr(rb, f)
        assert (np.isnan(x) and np.isnan(y)) or abs(x - y) <= 1e-9 * max(1.0, abs(x)), (f, x, y)


def test_design_equals_baseline_to_printed_digits():
    import _baseline_design as old_design

    from springgrasp.design import design

    a = old_design.design(Ta=1.0, mu=0.5, r_obj=1.5, n_k=201)
    b = design(None, 1.0, 0.5, 1.5, n_k=201)
    assert a.best_mode == b.best_grasp_type
    for gt, ma in a.modes.items():
        mb = b.grasp_types[gt]
        assert f"{ma.K_opt:.6g} {ma.S_max:.6g}" == f"{mb.K_opt:.6g} {mb.S_max:.6g}"
        np.testing.assert_allclose(mb.S, ma.S, rtol=0, atol=1e-12)


def test_robust_design_equals_baseline_to_printed_digits():
    import _baseline_design as old_design

    from springgrasp.design import robust_design

    kw = dict(mu_range=(0.3, 0.7), r_obj_range=(1.2, 1.6), n_mu=3, n_r=3, n_k=61)
    a = old_design.robust_design(Ta=1.0, mu=0.5, r_obj=1.5, **kw)
    b = robust_design(None, 1.0, 0.5, 1.5, **kw)
    assert a.grasp_type == b.grasp_type and a.grasp_type_mean == b.grasp_type_mean
    for gt, ra in a.modes.items():
        rb = b.grasp_types[gt]
        for f in ("K_worst", "worst", "K_mean", "mean", "area_loss"):
            assert f"{getattr(ra, f):.4g}" == f"{getattr(rb, f):.4g}", (gt, f)
        np.testing.assert_allclose(rb.S_worst, ra.S_worst, rtol=0, atol=1e-12)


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
        stability_area(None, "4-point", 1.0, method="grid", metric="coulomb")
    assert ei.value.parameter == "grasp_type"

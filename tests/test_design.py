"""The design procedure of Section 5 and the robust design.

Paper values used as expected data only: the optimal K ranges of Section 5
(``paper_values.json``, ``k_optimum``: 4-point 2.5-3 and 3-point 2-2.5 at
Ta = 1 N m, Fig. 18; 1.25-1.5 and 1-1.25 at Ta = 0.5, Figs. 19-21; 3.5-4.5 and
3-3.5 at Ta = 1.5, Figs. 22-23)."""
from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.design import (
    COULOMB_GRID, COULOMB_N_K, COULOMB_ROUNDS, _best, _refine, design, optimal_stiffness, robust_design,
)
from springgrasp.stability import GraspPlane, motion, stability_area


def fake_ranges(Ta=1.0, shift=0.0):
    """K ranges proportional to Ta, as Eq. (11) gives (values chosen for the test)."""
    mk = lambda lo, hi, ok=True, why="": SimpleNamespace(K_min=np.float64(lo * Ta), K_max=np.float64(hi * Ta),  # noqa: E731
                                                         feasible=np.bool_(ok), reason=np.str_(why))
    return {"5-point": mk(0.8 + shift, 1.1 + shift), "4-point": mk(-1.0 + shift, 4.0 + shift),
            "3-point": mk(1.1 + shift, 5.4 + shift), "2-point": mk(np.nan, np.nan, False, "no")}


@pytest.fixture(scope="module")
def designs():
    return {Ta: design(Ta=Ta, n_k=81, ranges=fake_ranges(Ta)) for Ta in (0.5, 1.0, 1.5)}


def test_optimum_scales_exactly_with_Ta(designs):
    """Equilibria depend on K only through K / Ta and the ranges are proportional
    to Ta, so K_opt / Ta is the same for every Ta - to the sweep resolution."""
    d1 = designs[1.0]
    for Ta in (0.5, 1.5):
        for grasp_type in ("3-point", "4-point", "5-point"):
            a, b = designs[Ta].grasp_types[grasp_type], d1.grasp_types[grasp_type]
            assert a.K_opt / Ta == pytest.approx(b.K_opt, abs=b.resolution)
            assert a.S_max == pytest.approx(b.S_max, abs=1e-6)
            assert a.resolution == pytest.approx(Ta * b.resolution)


def test_optimum_maximises_sampled_curve(designs):
    for grasp_type in ("3-point", "4-point"):
        m = designs[1.0].grasp_types[grasp_type]
        assert m.feasible
        assert m.K_search[0] <= m.K_opt <= m.K_search[1]
        assert m.S_max >= m.S.max() - 1e-12
        assert m.K.size == 81


def test_negative_range_searched_from_zero(designs):
    m = designs[1.0].grasp_types["4-point"]
    assert m.K_min < 0 and m.K_search[0] == 0.0
    assert "K <= 0" in m.note


def test_5point_midpoint_and_constant_area(designs):
    m = designs[1.0].grasp_types["5-point"]
    assert m.K_opt == pytest.approx(0.5 * (0.8 + 1.1))
    assert np.ptp(m.S) < 1e-9
    assert "midpoint" in m.note


def test_infeasible_ranges_are_results_not_errors():
    rng = fake_ranges()
    rng["3-point"] = SimpleNamespace(K_min=np.float64(np.nan), K_max=np.float64(np.nan), feasible=np.bool_(False),
                                     reason=np.str_("the object is too large"))
    rng["4-point"] = SimpleNamespace(K_min=np.float64(-3.0), K_max=np.float64(-1.0), feasible=np.bool_(True),
                                     reason=np.str_(""))
    d = design(n_k=11, ranges=rng)
    assert not d.grasp_types["3-point"].feasible and "too large" in d.grasp_types["3-point"].reason
    assert not d.grasp_types["4-point"].feasible and "K <= 0" in d.grasp_types["4-point"].reason
    assert d.best_grasp_type == "5-point"
    assert math.isnan(d.grasp_types["3-point"].K_opt)


def test_optimal_stiffness_on_a_known_curve():
    plane = GraspPlane(None, "4-point")
    K, S, Ks, Ss = optimal_stiffness(None, "4-point", 2.0, 3.5, plane=plane, n_k=31)
    # the 4-point maximum is where the hump first touches L2 (K = 2.7407 Ta for Table 1, see test_stability)
    assert K == pytest.approx(2.7407, abs=2e-3)
    assert S >= Ss.max()


def test_robust_design_with_fake_ranges():
    def rf(g, mu, r, Ta):
        mu = np.asarray(mu, float)
        r = np.asarray(r, float)
        shp = np.broadcast_shapes(mu.shape, r.shape)
        sh = 0.5 * (r - 1.5) + 0.0 * mu  # ranges move with the object size

        def mk(lo, hi):
            return SimpleNamespace(K_min=np.broadcast_to(lo + sh, shp) * Ta, K_max=np.broadcast_to(hi + sh, shp) * Ta,
                                   feasible=np.ones(shp, bool), reason=np.full(shp, "", dtype=object))
        return {"5-point": mk(0.8, 1.1), "4-point": mk(0.5, 4.0), "3-point": mk(1.1, 5.4)}

    rd = robust_design(None, 1.0, 0.5, 1.5, mu_range=(0.3, 0.7), r_obj_range=(1.0, 2.0), n_mu=2, n_r=3, n_k=41, ranges_fn=rf)
    assert rd.mu_samples.size == 2 and rd.r_obj_samples.size == 3
    for grasp_type in ("3-point", "4-point"):
        m = rd.grasp_types[grasp_type]
        assert m.worst > 0
        lo, hi = m.robust_interval
        assert lo - 1e-9 <= m.K_worst <= hi + 1e-9
        assert m.worst >= m.worst_at_K_nominal - 1e-9
        assert m.area_loss >= -1e-9
        assert m.feasible_fraction == 1.0
    assert rd.grasp_type in ("3-point", "4-point", "5-point")


def test_robust_design_single_sample_equals_nominal():
    rf = lambda g, mu, r, Ta: fake_ranges(Ta)  # noqa: E731
    rd = robust_design(None, 1.0, 0.5, 1.5, mu_range=(0.5, 0.5), n_k=201, ranges_fn=rf)
    m = rd.grasp_types["4-point"]
    assert m.K_worst == pytest.approx(m.K_nominal, abs=0.02)
    assert m.area_loss == pytest.approx(0.0, abs=2e-3)


@pytest.mark.parametrize(
    "call,param",
    [
        (lambda: design(Ta=0.0, ranges=fake_ranges()), "Ta"),
        (lambda: design(mu=-0.1, ranges=fake_ranges()), "mu"),
        (lambda: design(r_obj=np.nan, ranges=fake_ranges()), "r_obj"),
        (lambda: design(n_k=1, ranges=fake_ranges()), "n_k"),
        (lambda: robust_design(None, 1.0), "mu_range"),
        (lambda: robust_design(None, 1.0, mu_range=(0.7, 0.3), ranges_fn=lambda *a: fake_ranges()), "mu_range"),
        (lambda: robust_design(None, 1.0, r_obj_range=(0.0, 1.0), ranges_fn=lambda *a: fake_ranges()), "r_obj_range"),
        (lambda: robust_design(None, 1.0, mu_range=(0.1, 0.2, 0.3), ranges_fn=lambda *a: fake_ranges()), "mu_range"),
        (lambda: optimal_stiffness(None, "3-point", 3.0, 2.0), "K_lo"),
    ],
)
def test_invalid_input_names_parameter(call, param):
    with pytest.raises(InvalidParameterError) as ei:
        call()
    assert ei.value.parameter == param


# --------------------------------------------------------------------------- with the real K ranges
def _reproduction():
    path = resources.files("springgrasp") / "data" / "reproduction_design.json"
    if not path.is_file():
        pytest.skip("reproduction_design.json not generated yet (scripts/make_design_table.py)")
    return json.loads(path.read_text())


def test_reproduction_rows_are_current():
    """The stored rows are what the code computes now (spot check: Ta = 1, 4-point)
    and carry the paper's ranges of paper_values.json."""
    rep = _reproduction()
    paper = json.loads((resources.files("springgrasp") / "data" / "paper_values.json").read_text())
    expected = {(r["Ta"], r["grasp_type"]): (r["low"], r["high"]) for r in paper["k_optimum"]}
    rows = {(r["Ta"], r["grasp_type"]): r for r in rep["rows"]}
    assert set(expected) <= set(rows)
    for key, (lo, hi) in expected.items():
        assert rows[key]["paper"] == [lo, hi]
        assert rows[key]["verdict"] in ("inside the paper's range", "close", "not reproduced")
    r = rows[(1.0, "4-point")]
    K, _, _, _ = optimal_stiffness(None, "4-point", r["K_search"][0], r["K_search"][1], Ta=1.0, n_k=201)
    assert K == pytest.approx(r["model"], abs=r["resolution"])
    # the stored optima scale with Ta
    for gt in ("3-point", "4-point"):
        k1 = rows[(1.0, gt)]["model_unconstrained"]
        for Ta in (0.5, 1.5):
            assert rows[(Ta, gt)]["model_unconstrained"] == pytest.approx(Ta * k1, rel=1e-4)


def test_design_searches_within_the_k_ranges():
    d = design(Ta=1.0, n_k=41)
    for grasp_type in ("3-point", "4-point", "5-point"):
        m = d.grasp_types[grasp_type]
        if m.feasible:
            assert m.K_search[0] <= m.K_opt <= m.K_search[1]
            assert math.isfinite(m.S_max)
    assert TABLE1.L2 == 2.0


def test_geometry_whose_linkage_never_closes_gives_infeasible_modes():
    g = TABLE1.replace(a=0.1, b=0.1)
    d = design(geometry=g, n_k=5, ranges=fake_ranges())
    for grasp_type in ("3-point", "4-point"):
        assert not d.grasp_types[grasp_type].feasible and "cannot close" in d.grasp_types[grasp_type].reason
    assert d.grasp_types["5-point"].feasible  # Eq. (15) needs no linkage


N_THETA, N_P, LEVELS, N_STEPS = COULOMB_GRID


GRID = {"n_theta": N_THETA, "n_p": N_P, "levels": LEVELS, "n_steps": N_STEPS}


def coulomb_area(grasp_type, K, **kw):
    """The Coulomb-aware area through the public API, on the design's grid unless told."""
    return stability_area(None, grasp_type, K, method="grid", metric="coulomb", **(GRID | kw))


@pytest.fixture(scope="module")
def both():
    return design(metric="paper"), design(metric="coulomb")


def test_default_is_the_papers_metric(both):
    paper, _ = both
    d = design(n_k=41)
    assert paper.metric == "paper" and d.metric == "paper"
    for gt in ("3-point", "4-point"):
        assert d.grasp_types[gt].K_opt == pytest.approx(paper.grasp_types[gt].K_opt, abs=2 * d.grasp_types[gt].resolution)
        assert np.isnan(paper.grasp_types[gt].K_opt_step)


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_coulomb_design_maximises_the_coulomb_area(both, grasp_type):
    """The sweep and S_max are the Coulomb-aware area recomputed through the public
    API; K_opt lies in the range and its area is at least the best of the sweep."""
    _, c = both
    gd = c.grasp_types[grasp_type]
    assert gd.feasible and gd.K_search[0] <= gd.K_opt <= gd.K_search[1]
    assert len(gd.K) == COULOMB_N_K[0]
    assert np.allclose(coulomb_area(grasp_type, gd.K), gd.S, rtol=0, atol=1e-12)
    assert gd.S_max == pytest.approx(float(coulomb_area(grasp_type, gd.K_opt)), abs=1e-12)
    assert gd.S_max >= gd.S.max()
    assert gd.K_opt_step == pytest.approx(gd.resolution / 2 ** COULOMB_ROUNDS[0])
    assert gd.S_peak >= gd.S_max


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_the_optimum_is_refined(both, grasp_type):
    """Table 1, mu 0.5, r_obj 1.5: the refined K_opt lies between the points of the
    sweep and gives more area than any of them (fails if the refinement is off)."""
    _, c = both
    gd = c.grasp_types[grasp_type]
    assert np.min(np.abs(gd.K - gd.K_opt)) > 0.1 * gd.resolution
    assert gd.S_max > gd.S.max()


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_the_design_area_is_resolved_to_1e_3(both, grasp_type):
    """The design's area against the plain count on 600 x 600 cells (lattice of 2400
    steps) at K_opt and at four points of the sweep: within 1e-3 rad (measured against
    800 x 800 cells over the whole sweep: at most 4.2e-4 rad)."""
    _, c = both
    gd = c.grasp_types[grasp_type]
    K = np.concatenate([[gd.K_opt], gd.K[[2, 7, 12, 17]]])
    S = np.concatenate([[gd.S_max], gd.S[[2, 7, 12, 17]]])
    fine = coulomb_area(grasp_type, K, n_theta=600, n_p=600, levels=0, n_steps=2400)
    assert np.max(np.abs(S - fine)) < 1e-3


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_the_refined_optimum_is_the_fine_grids(both, grasp_type):
    """Brute force: the plain count on 300 x 300 cells over 33 K around the optimum
    (the sweep's neighbours of K_opt): its best is within 1e-3 rad of its value at the
    design's K_opt."""
    _, c = both
    gd = c.grasp_types[grasp_type]
    K = np.linspace(max(gd.K_search[0], gd.K_opt - 2 * gd.resolution), min(gd.K_search[1], gd.K_opt + 2 * gd.resolution), 33)
    fine = coulomb_area(grasp_type, np.append(K, gd.K_opt), n_theta=300, n_p=300, levels=0, n_steps=1200)
    assert fine[-1] >= fine[:-1].max() - 1e-3


@pytest.mark.parametrize("grasp_type,K", [(g, K) for g in ("3-point", "4-point") for K in (3.0, 4.5, 6.0, 7.5)])
def test_the_refined_count_is_the_fine_grids(grasp_type, K):
    """With the last split into quarters too, the refined count is the plain count of the
    grid four times as fine, cell for cell: no cell away from the boundary changes
    (Table 1; for small regions, K near 0, a few isolated cells of the fine grid are missed)."""
    plane = GraspPlane(None, grasp_type)
    S, counts = motion._refined_area(plane, np.array([K]), 50, 25, 200, 2, rooks=False)
    fine = motion.area_grid_coulomb(plane, np.array([K]), 200, 100, 200)
    cell = (plane.theta_top - plane.theta_lo) / (200 * 100)
    assert abs(float(S[0] - fine[0])) < 0.5 * cell
    assert sum(counts) < 0.15 * 200 * 100  # the refinement classifies a small part of the fine grid


def test_the_last_split_resolves_a_boundary_along_a_grid_line():
    """mu 0.3, r_obj 1.2, K 8: an edge of the stuck band is almost a line theta2 = const;
    on 400 x 400 cells it falls beside a column of centres (1.3e-3 rad off the count on
    1600 x 1600 cells), the design's split into four of sixteen cells gets within 3e-4."""
    plane = GraspPlane(None, "3-point", 0.3, 1.2)
    k = np.array([8.0])
    fine = motion.area_grid_coulomb(plane, k, 1600, 1600, 1600)
    plain = motion.area_grid_coulomb(plane, k, 400, 400, 1600)
    rooks = motion.area_grid_coulomb(plane, k, 100, 100, 1600, levels=2)
    assert abs(float(plain[0] - fine[0])) > 1e-3
    assert abs(float(rooks[0] - fine[0])) < 3e-4


def test_refine_rules():
    """Ties go to the middle one; each round halves the spacing; a function with no
    positive value is not refined; the result is never worse than the sweep."""
    assert _best(np.array([0.0, 1.0, 2.0, 3.0, 4.0]), np.array([0.0, 1.0, 1.0, 1.0, 0.0])) == 2
    assert _best(np.array([3.0, 0.0, 1.0, 2.0]), np.array([1.0, 1.0, 0.0, 1.0])) == 3  # middle of K 0, 2, 3
    f = lambda K: np.atleast_2d(np.floor((2.0 - (K - 1.3) ** 2) * 1e3) / 1e3)  # noqa: E731  a step-like hump at 1.3
    K = np.linspace(0.0, 4.0, 5)
    Kb, Sb, Ka, Sa, h = _refine(f, K, f(K), 0.0, 4.0, 1.0, 6)
    assert h == pytest.approx(1.0 / 2 ** 6) and Ka.size == K.size + 12
    assert abs(Kb[0] - 1.3) <= h and Sb[0] >= f(K).max()
    Kb, Sb, Ka, _, _ = _refine(lambda K: np.zeros((1, K.size)), K, np.zeros((1, 5)), 0.0, 4.0, 1.0, 6)
    assert Ka.size == 5 and Sb[0] == 0.0


def test_the_metric_changes_the_spring(both):
    """Table 1, mu 0.5, r_obj 1.5: the Coulomb-aware optimum of the 3-point
    grasp lies well above the paper's (the simulated gripper grasps from no
    state at the paper's; book, simulation chapter)."""
    paper, c = both
    assert c.grasp_types["3-point"].K_opt > paper.grasp_types["3-point"].K_opt + 2.0
    # the 5-point area does not depend on K: the same under both metrics
    assert c.grasp_types["5-point"].S_max == pytest.approx(paper.grasp_types["5-point"].S_max)
    assert c.grasp_types["5-point"].K_opt == pytest.approx(paper.grasp_types["5-point"].K_opt)


def test_coulomb_design_scales_with_Ta():
    a, b = design(Ta=1.0, metric="coulomb", n_k=11), design(Ta=2.0, metric="coulomb", n_k=11)
    for gt in ("3-point", "4-point"):
        assert b.grasp_types[gt].K_opt == pytest.approx(2.0 * a.grasp_types[gt].K_opt, rel=1e-9)
        assert b.grasp_types[gt].S_max == pytest.approx(a.grasp_types[gt].S_max, abs=1e-12)


def test_robust_design_with_the_coulomb_metric():
    r = robust_design(mu_range=(0.4, 0.6), n_mu=2, metric="coulomb", n_k=11)
    assert r.nominal.metric == "coulomb"
    g4 = r.grasp_types["4-point"]
    assert len(g4.K) == 11
    # refined: between the candidates, and no worse than the best of them
    assert g4.K[0] <= g4.K_worst <= g4.K[-1] and g4.worst >= g4.S_worst.max() > 0
    assert np.min(np.abs(g4.K - g4.K_worst)) > 0 and g4.mean >= g4.S_mean.max()
    # the worst case is the smaller of the two samples' areas there, recomputed
    S = [float(coulomb_area("4-point", g4.K_worst, mu=mu)) for mu in (0.4, 0.6)]
    assert g4.worst == pytest.approx(min(S), abs=1e-12)
    assert g4.mean == pytest.approx(float(np.mean([float(coulomb_area("4-point", g4.K_mean, mu=mu)) for mu in (0.4, 0.6)])),
                                    abs=1e-12)


@pytest.mark.parametrize("call", [lambda: design(metric="viscous"), lambda: design(metric=1),
                                  lambda: robust_design(mu_range=(0.4, 0.6), metric="coulomb_feasible")])
def test_bad_metric_is_named(call):
    with pytest.raises(InvalidParameterError) as exc:
        call()
    assert exc.value.parameter == "metric"


@pytest.mark.parametrize("kw", [{"levels": 1}, {"levels": 2, "metric": "paper", "method": "grid"}, {"levels": 7, "metric": "coulomb", "method": "grid"}])
def test_bad_levels_are_named(kw):
    with pytest.raises(InvalidParameterError) as exc:
        stability_area(None, "3-point", 2.0, **kw)
    assert exc.value.parameter == "levels"


# --------------------------------------------------------------------------- same answers as before
# tests/data/golden_baseline.json holds what the library gave before the stability engine was
# vectorised (benchmarks/make_golden.py, from the git revision it names).  Every comparison has a
# tolerance measured here: the spread of the current code's own answer when its input is moved by
# 4 ulp, times 10, on top of a floor (1e-12 rad for areas, the agreement the old and the new code
# had on the machine that stored the values).  An answer that changes by more is a change of the
# model or the code; a difference between CPUs at the ulp level is not.
GOLDEN = json.loads((Path(__file__).parent / "data" / "golden_baseline.json").read_text())


def _golden(values):
    return np.array([np.nan if v is None else v for v in values], dtype=float)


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

"""The metric option of the design tool: design(..., metric="paper" | "coulomb"),
the robust design and ``springgrasp design --metric``; the Coulomb-aware area on
a grid refined at the region's boundary and the refinement of its optimum."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from springgrasp import InvalidParameterError
from springgrasp.design import COULOMB_GRID, COULOMB_N_K, COULOMB_ROUNDS, _best, _refine, design, robust_design
from springgrasp.stability import GraspPlane, stability_area
from springgrasp.stability import motion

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


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "springgrasp.cli", "design", *args], capture_output=True, text=True)


def test_cli_metric_option():
    out = _cli("--json", "--n-k", "21")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["metric"] == "paper"
    out = _cli("--json", "--n-k", "11", "--metric", "coulomb")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["metric"] == "coulomb" and "coulomb" in doc["method"]
    d = design(metric="coulomb", n_k=11)
    e = doc["grasp_types"]["3-point"]
    assert e["K_opt"] == pytest.approx(d.grasp_types["3-point"].K_opt) and e["K_opt_step"] == pytest.approx(d.grasp_types["3-point"].K_opt_step)
    bad = _cli("--metric", "viscous")
    assert bad.returncode == 2 and "--metric" in bad.stderr

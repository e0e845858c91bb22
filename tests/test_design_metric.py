"""The metric option of the design tool: design(..., metric="paper" | "coulomb"),
the robust design and ``springgrasp design --metric``."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from springgrasp import InvalidParameterError
from springgrasp.design import COULOMB_CELLS, design, robust_design
from springgrasp.stability import stability_area


@pytest.fixture(scope="module")
def both():
    return design(metric="paper"), design(metric="coulomb")


def test_default_is_the_papers_metric(both):
    paper, _ = both
    d = design(n_k=41)
    assert paper.metric == "paper" and d.metric == "paper"
    for gt in ("3-point", "4-point"):
        assert d.grasp_types[gt].K_opt == pytest.approx(paper.grasp_types[gt].K_opt, abs=2 * d.grasp_types[gt].resolution)


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_coulomb_design_maximises_the_coulomb_area(both, grasp_type):
    """K_opt is the best sample of the Coulomb-aware area over the K range, and
    S_max is that area (recomputed independently through the public API)."""
    _, c = both
    gd = c.grasp_types[grasp_type]
    assert gd.feasible and gd.K_search[0] <= gd.K_opt <= gd.K_search[1]
    assert len(gd.K) == 81
    S = stability_area(None, grasp_type, gd.K, method="grid", metric="coulomb", n_theta=COULOMB_CELLS)
    assert np.allclose(S, gd.S, atol=1e-12)
    assert gd.S_max == pytest.approx(float(S.max())) and gd.K_opt == pytest.approx(float(gd.K[int(np.argmax(S))]))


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
    a, b = design(Ta=1.0, metric="coulomb", n_k=21), design(Ta=2.0, metric="coulomb", n_k=21)
    for gt in ("3-point", "4-point"):
        assert b.grasp_types[gt].K_opt == pytest.approx(2.0 * a.grasp_types[gt].K_opt, rel=1e-9)
        assert b.grasp_types[gt].S_max == pytest.approx(a.grasp_types[gt].S_max, abs=1e-12)


def test_robust_design_with_the_coulomb_metric():
    r = robust_design(mu_range=(0.4, 0.6), n_mu=2, metric="coulomb", n_k=11)
    assert r.nominal.metric == "coulomb"
    g3 = r.grasp_types["3-point"]
    assert len(g3.K) == 11
    if np.isfinite(g3.K_worst):
        assert g3.K[0] <= g3.K_worst <= g3.K[-1]
        assert g3.worst == pytest.approx(float(g3.S_worst.max()))
    # the worst case over the samples is at most each sample's area
    for mu in (0.4, 0.6):
        d = design(mu=mu, metric="coulomb", n_k=11)
        gd = d.grasp_types["3-point"]
        if gd.feasible and np.isfinite(g3.K_worst) and gd.K_search[0] <= g3.K_worst <= gd.K_search[1]:
            S = stability_area(None, "3-point", g3.K_worst, mu=mu, method="grid", metric="coulomb", n_theta=COULOMB_CELLS)
            assert g3.worst <= float(S) + 1e-12


@pytest.mark.parametrize("call", [lambda: design(metric="viscous"), lambda: design(metric=1),
                                  lambda: robust_design(mu_range=(0.4, 0.6), metric="coulomb_feasible")])
def test_bad_metric_is_named(call):
    with pytest.raises(InvalidParameterError) as exc:
        call()
    assert exc.value.parameter == "metric"


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "springgrasp.cli", "design", *args], capture_output=True, text=True)


def test_cli_metric_option():
    out = _cli("--json", "--n-k", "21")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["metric"] == "paper"
    out = _cli("--json", "--n-k", "21", "--metric", "coulomb")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["metric"] == "coulomb" and "coulomb" in doc["method"]
    d = design(metric="coulomb", n_k=21)
    assert doc["grasp_types"]["3-point"]["K_opt"] == pytest.approx(d.grasp_types["3-point"].K_opt)
    bad = _cli("--metric", "viscous")
    assert bad.returncode == 2 and "--metric" in bad.stderr

"""Benchmarks of the Coulomb-aware design (disabled by default; run with
``--benchmark-enable``, e.g. ``bash tools/run_benchmarks.sh benchmarks/test_bench_design_coulomb.py``).
Each has the previous implementation as its baseline in the same run and group: the
library at ``baseline.COULOMB_BASELINE_REV`` (100 x 100 cells, the best of the sweep),
imported beside the current one, or its command line run from the extracted tree:

* ``springgrasp design --metric coulomb`` as a user runs it (a new process each round);
* the nominal design in process (Table 1, mu 0.5, r_obj 1.5, Ta 1);
* the robust design over 10 x 10 samples of mu in [0.3, 0.7] and r_obj in [1.2, 1.6];
* the area at one K resolved as the design resolves it: the plain count on 400 x 400
  cells (the baseline's way to get there) against 80 x 40 cells split twice at the boundary.
"""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from baseline import COULOMB_BASELINE_REV, ROOT, revision_tree, submodule
from springgrasp.design import COULOMB_GRID, design, robust_design
from springgrasp.stability import GraspPlane
from springgrasp.stability import motion

old_design = submodule(COULOMB_BASELINE_REV, "design")
ROBUST = dict(mu_range=(0.3, 0.7), r_obj_range=(1.2, 1.6), n_mu=10, n_r=10, metric="coulomb")


@pytest.mark.parametrize("impl", ["baseline", "new"])
def test_bench_cli_design_coulomb(benchmark, impl):
    benchmark.group = "springgrasp design --metric coulomb (a new process)"
    src = revision_tree(COULOMB_BASELINE_REV)[1] / "src" if impl == "baseline" else ROOT / "src"
    env = os.environ | {"PYTHONPATH": str(src)}
    cmd = [sys.executable, "-m", "springgrasp.cli", "design", "--metric", "coulomb"]
    out = benchmark.pedantic(lambda: subprocess.run(cmd, env=env, capture_output=True, text=True, check=True),
                             rounds=5, iterations=1)
    assert "3-point" in out.stdout


@pytest.mark.parametrize("impl", ["baseline", "new"])
def test_bench_design_coulomb_nominal(benchmark, impl):
    benchmark.group = "Coulomb-aware design, nominal (Table 1, mu 0.5, r_obj 1.5)"
    run = (lambda: old_design.design(metric="coulomb")) if impl == "baseline" else (lambda: design(metric="coulomb"))
    d = benchmark.pedantic(run, rounds=5, iterations=1)
    assert d.grasp_types["3-point"].feasible


@pytest.mark.parametrize("impl", ["baseline", "new"])
def test_bench_design_coulomb_robust_10x10(benchmark, impl):
    benchmark.group = "Coulomb-aware robust design, 10 x 10 samples"
    run = (lambda: old_design.robust_design(**ROBUST)) if impl == "baseline" else (lambda: robust_design(**ROBUST))
    rd = benchmark.pedantic(run, rounds=2, iterations=1)
    assert rd.grasp_types["4-point"].worst > 0


@pytest.mark.parametrize("impl", ["plain 400 x 400", "split 80 x 40"])
@pytest.mark.parametrize("grasp_type,K", [("3-point", 5.8), ("4-point", 5.5)])
def test_bench_resolved_area_one_K(benchmark, grasp_type, K, impl):
    benchmark.group = f"Coulomb-aware area of one K resolved, {grasp_type}"
    n_theta, n_p, levels, n_steps = COULOMB_GRID
    k = np.array([K])

    def area():  # a fresh plane per round: no cached columns or lattice
        plane = GraspPlane(None, grasp_type)
        if impl.startswith("plain"):
            return motion.area_grid_coulomb(plane, k, 400, 400, 1600)
        return motion.area_grid_coulomb(plane, k, n_theta, n_p, n_steps, levels)

    S = benchmark.pedantic(area, rounds=5, iterations=1)
    assert 0.6 < float(S[0]) < 0.7

"""Benchmarks of the palm-aware design (disabled by default; run with
``--benchmark-enable``, e.g. ``bash tools/run_benchmarks.sh benchmarks/test_bench_design_palm.py``).
Each has the Coulomb-aware design of the same library as its baseline in the same run and
group (the same cells, sweep and refinement, another motion):

* ``springgrasp design --metric palm`` as a user runs it (a new process each round);
* the nominal design in process (Table 1, mu 0.5, r_obj 1.5, Ta 1);
* the robust design over 10 x 10 samples of mu in [0.3, 0.7] and r_obj in [1.2, 1.6];
* the 3-point area at one K as the design resolves it (80 x 40 cells split twice).
"""
from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from baseline import ROOT
from springgrasp.design import COULOMB_GRID, design, robust_design
from springgrasp.stability import GraspPlane
from springgrasp.stability import motion, palm_motion

ROBUST = dict(mu_range=(0.3, 0.7), r_obj_range=(1.2, 1.6), n_mu=10, n_r=10)
METRICS = ["coulomb", "palm"]  # the baseline first


@pytest.mark.parametrize("metric", METRICS)
def test_bench_cli_design_palm(benchmark, metric):
    benchmark.group = "springgrasp design --metric palm (a new process); baseline --metric coulomb"
    env = os.environ | {"PYTHONPATH": str(ROOT / "src")}
    cmd = [sys.executable, "-m", "springgrasp.cli", "design", "--metric", metric]
    out = benchmark.pedantic(lambda: subprocess.run(cmd, env=env, capture_output=True, text=True, check=True),
                             rounds=3, iterations=1)
    assert "3-point" in out.stdout


@pytest.mark.parametrize("metric", METRICS)
def test_bench_design_palm_nominal(benchmark, metric):
    benchmark.group = "palm-aware design, nominal (Table 1, mu 0.5, r_obj 1.5); baseline Coulomb-aware"
    d = benchmark.pedantic(lambda: design(metric=metric), rounds=5, iterations=1)
    assert d.grasp_types["3-point"].S_max > 0


@pytest.mark.parametrize("metric", METRICS)
def test_bench_design_palm_robust_10x10(benchmark, metric):
    benchmark.group = "palm-aware robust design, 10 x 10 samples; baseline Coulomb-aware"
    rd = benchmark.pedantic(lambda: robust_design(metric=metric, **ROBUST), rounds=2, iterations=1)
    assert rd.grasp_types["3-point"].K.size > 1


@pytest.mark.parametrize("metric", METRICS)
def test_bench_palm_area_one_K(benchmark, metric):
    benchmark.group = "3-point area of one K resolved (80 x 40 cells split twice); baseline Coulomb-aware"
    n_theta, n_p, levels, n_steps = COULOMB_GRID
    k = np.array([6.0])

    def area():  # a fresh plane per round: nothing cached
        plane = GraspPlane(None, "3-point")
        if metric == "palm":
            return palm_motion.area_grid_palm(plane, k, n_theta, n_p, levels)
        return motion.area_grid_coulomb(plane, k, n_theta, n_p, n_steps, levels)

    S = benchmark.pedantic(area, rounds=5, iterations=1)
    assert float(S[0]) > 0

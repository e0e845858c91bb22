"""Benchmarks (pytest-benchmark; disabled by default, run with --benchmark-enable):
the K ranges of all grasp types over a 200 x 200 grid of (r_obj, mu), vectorised
and through a plain Python loop over scalars."""
from __future__ import annotations

import numpy as np
import pytest

from springgrasp import TABLE1
from springgrasp.stiffness import k_ranges

R_GRID = np.linspace(0.3, 3.0, 200)
MU_GRID = np.linspace(0.0, 1.0, 200)


def _vectorised():
    return k_ranges(TABLE1, mu=MU_GRID[None, :], r_obj=R_GRID[:, None], Ta=1.0)


def _loop(n_r: int, n_mu: int):
    out = np.empty((n_r, n_mu))
    for i in range(n_r):
        for j in range(n_mu):
            out[i, j] = float(k_ranges(TABLE1, mu=float(MU_GRID[j]), r_obj=float(R_GRID[i]), Ta=1.0)["4-point"].K_max)
    return out


@pytest.mark.benchmark(group="k_ranges 200x200")
def test_bench_vectorised(benchmark):
    res = benchmark(_vectorised)
    assert res["5-point"].K_min.shape == (200, 200)


@pytest.mark.benchmark(group="k_ranges 200x200")
def test_bench_python_loop(benchmark):
    # a 2 x 200 slice of the grid (400 scalar calls); x100 gives the full-grid time
    res = benchmark.pedantic(_loop, args=(2, 200), rounds=1, iterations=1)
    vec = _vectorised()["4-point"].K_max[:2]
    np.testing.assert_allclose(res, vec, equal_nan=True)

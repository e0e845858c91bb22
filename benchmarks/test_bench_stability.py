"""Benchmarks of the stability area S(K) and of the design (disabled by
default; run with ``--benchmark-enable``).  Every benchmark has the previous
implementation (the library at the git revision ``baseline.BASELINE_REV``, imported
beside the current one) as its baseline in the same run, in the same group:

* method (a), the boundary integral, for 500 K values, and its growth with the
  number of K values (50, 200, 500, 2000);
* method (b), grid classification by following the motion, one K on 200 x 200;
* the region of one K for drawing (mask on a 150 x 150 grid and the region's
  Eq. 63 decomposition, what an explorer redraws);
* the nominal design and the robust design over 10 x 10 samples, and its growth
  with the number of samples (2 x 2, 4 x 4, 7 x 7, 10 x 10).
"""
from __future__ import annotations

import numpy as np
import pytest

from baseline import BASELINE_REV, submodule
from springgrasp.design import design, robust_design
from springgrasp.stability import GraspPlane

old = submodule(BASELINE_REV, "stability")
old_design = submodule(BASELINE_REV, "design")

K500 = np.linspace(0.05, 10.0, 500)


def _rounds(impl: str, fast: int, slow: int = 1) -> int:
    return fast if impl == "new" else slow


@pytest.mark.parametrize("impl", ["baseline", "new"])
@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_bench_area_boundary_500_K(benchmark, grasp_type, impl):
    benchmark.group = f"(a) 500 K, {grasp_type}"
    plane = old.GraspPlane(grasp_type) if impl == "baseline" else GraspPlane(None, grasp_type)
    S = benchmark.pedantic(plane.area_boundary, args=(K500,), rounds=_rounds(impl, 10, 3), iterations=1)
    assert S.shape == (500,) and np.all(np.isfinite(S))


@pytest.mark.parametrize("impl", ["baseline", "new"])
@pytest.mark.parametrize("n_K", [50, 200, 500, 2000])
def test_bench_area_boundary_growth(benchmark, n_K, impl):
    benchmark.group = "(a) growth with n_K, 4-point"
    plane = old.GraspPlane("4-point") if impl == "baseline" else GraspPlane(None, "4-point")
    K = np.linspace(0.05, 10.0, n_K)
    S = benchmark.pedantic(plane.area_boundary, args=(K,), rounds=_rounds(impl, 5, 1), iterations=1)
    assert S.shape == (n_K,)


@pytest.mark.parametrize("impl", ["baseline", "new"])
def test_bench_plane_setup(benchmark, impl):
    benchmark.group = "plane set-up, 4-point"
    plane = benchmark(old.GraspPlane, "4-point") if impl == "baseline" else benchmark(GraspPlane, None, "4-point")
    assert plane.theta_top > 0


@pytest.mark.parametrize("impl", ["baseline", "new"])
@pytest.mark.parametrize("grasp_type,K", [("3-point", 2.5), ("4-point", 2.76)])
def test_bench_area_grid_one_K(benchmark, grasp_type, K, impl):
    benchmark.group = f"(b) one K on 200 x 200, {grasp_type}"
    plane = old.GraspPlane(grasp_type) if impl == "baseline" else GraspPlane(None, grasp_type)
    # a fresh plane per round: no cached lattice or grid residuals
    S = benchmark.pedantic(lambda: (old.GraspPlane(grasp_type) if impl == "baseline" else GraspPlane(None, grasp_type)
                                    ).area_grid(K, n_theta=200), rounds=_rounds(impl, 5, 2), iterations=1)
    assert abs(float(S) - float(plane.area_boundary(K))) < 1e-3


@pytest.mark.parametrize("impl", ["baseline", "new"])
@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_bench_region_for_drawing(benchmark, grasp_type, impl):
    benchmark.group = f"region of one K for drawing (150 x 150), {grasp_type}"
    plane = old.GraspPlane(grasp_type) if impl == "baseline" else GraspPlane(None, grasp_type)
    T, P, _ = plane.grid(150)

    def draw():
        inside = plane.in_region(T, P, 2.5)
        reg = plane.region(2.5)
        A, B = plane.table.at(2.5)  # the equilibrium curve as drawn
        return inside, reg, B / A

    inside, reg, _ = benchmark.pedantic(draw, rounds=_rounds(impl, 10, 2), iterations=1)
    assert inside.any() and reg.area > 0


@pytest.mark.parametrize("impl", ["baseline", "new"])
def test_bench_design_nominal(benchmark, impl):
    benchmark.group = "design, nominal (Ta = 1, mu = 0.5, r_obj = 1.5)"
    run = (lambda: old_design.design(Ta=1.0, mu=0.5, r_obj=1.5)) if impl == "baseline" else (lambda: design(None, 1.0, 0.5, 1.5))
    d = benchmark.pedantic(run, rounds=_rounds(impl, 5, 2), iterations=1)
    assert d is not None


@pytest.mark.parametrize("impl", ["baseline", "new"])
@pytest.mark.parametrize("n", [2, 4, 7, 10])
def test_bench_design_robust_growth(benchmark, n, impl):
    benchmark.group = "robust design, n x n samples"
    if impl == "baseline" and n > 4 and n != 10:
        pytest.skip("baseline timed at 2, 4 and 10 only (it takes about 25 s at 10 x 10)")
    kw = dict(mu_range=(0.3, 0.7), r_obj_range=(1.2, 1.6), n_mu=n, n_r=n)
    if impl == "baseline":
        run = lambda: old_design.robust_design(Ta=1.0, mu=0.5, r_obj=1.5, **kw)  # noqa: E731
    else:
        run = lambda: robust_design(None, 1.0, 0.5, 1.5, **kw)  # noqa: E731
    rd = benchmark.pedantic(run, rounds=1, iterations=1)
    assert rd is not None

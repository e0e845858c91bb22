"""The design procedure of Section 5 and the robust design.

Paper values used as expected data only: the optimal K ranges of Section 5
(``paper_values.json``, ``k_optimum``: 4-point 2.5-3 and 3-point 2-2.5 at
Ta = 1 N m, Fig. 18; 1.25-1.5 and 1-1.25 at Ta = 0.5, Figs. 19-21; 3.5-4.5 and
3-3.5 at Ta = 1.5, Figs. 22-23).
"""
from __future__ import annotations

import json
import math
from importlib import resources
from types import SimpleNamespace

import numpy as np
import pytest

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.design import design, optimal_stiffness, robust_design
from springgrasp.stability import GraspPlane
from independent import assert_no_nan as _no_nan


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


# --------------------------------------------------------------------------- command line
def _cli(argv, capsys):
    from springgrasp.cli import main

    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_design_json_contract(capsys):
    code, out, err = _cli(["design", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--json", "--n-k", "11"], capsys)
    assert code == 0 and err == ""
    res = json.loads(out)
    assert set(res["modes"]) == {"3-point", "4-point", "5-point"}
    for name, m in res["modes"].items():
        for key in ("K_min", "K_max", "K_opt", "S_max", "S_of_K"):
            assert key in m
        assert set(m["S_of_K"]) == {"K", "S"} and len(m["S_of_K"]["K"]) == len(m["S_of_K"]["S"])
        if m["feasible"]:
            assert m["K_search"][0] <= m["K_opt"] <= m["K_search"][1]
            assert len(m["S_of_K"]["K"]) == 11
        else:
            assert m["reason"]
    assert "midpoint" in res["modes"]["5-point"]["K_opt_rule"]
    assert "robust" not in res
    _no_nan(res)


def test_cli_design_robust_json(capsys):
    code, out, err = _cli(["design", "--json", "--mu-range", "0.4", "0.6", "--r-obj-range", "1.3", "1.5",
                           "--samples", "2", "--n-k", "21"], capsys)
    assert code == 0 and err == ""
    res = json.loads(out)
    rb = res["robust"]
    assert rb["mu_samples"] == [0.4, 0.6] and rb["r_obj_samples"] == [1.3, 1.5]
    for m in ("3-point", "4-point", "5-point"):
        assert {"K_worst", "S_worst", "K_mean", "S_mean", "area_loss"} <= set(rb["modes"][m])
    _no_nan(res)


def test_cli_design_table(capsys):
    code, out, err = _cli(["design", "--n-k", "11"], capsys)
    assert code == 0 and err == ""  # no progress bar when stderr is not a terminal
    assert "4-point" in out and "K_opt" in out


@pytest.mark.parametrize(
    "argv,flag",
    [
        (["design", "--ta", "0"], "--ta"),
        (["design", "--mu", "-0.5"], "--mu"),
        (["design", "--r-obj", "-1"], "--r-obj"),
        (["design", "--mu-range", "0.7", "0.3"], "--mu-range"),
        (["design", "--mu-range", "a", "0.3"], "--mu-range"),
        (["design", "--r-obj-range", "0", "1"], "--r-obj-range"),
        (["design", "--n-k", "1"], "--n-k"),
        (["design", "--n-k", "x"], "--n-k"),
        (["design", "--mu", "inf"], "--mu"),
    ],
)
def test_cli_design_bad_input(argv, flag, capsys):
    try:
        code, out, err = _cli(argv, capsys)
    except SystemExit as exc:  # argparse-level errors
        code = exc.code
        out, err = capsys.readouterr()
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and flag in lines[0]
    assert out == ""


def test_run_directly_returns_2_on_bad_input(capsys):
    from springgrasp.cli.design import run

    ns = SimpleNamespace(ta=1.0, mu=0.5, r_obj=1.5, geometry=None, json=True, mu_range=[0.9, 0.1], r_obj_range=None,
                         n_k=None, samples=5)
    assert run(ns) == 2
    _, err = capsys.readouterr()
    assert err.count("\n") == 1 and "--mu-range" in err


# --------------------------------------------------------------------------- figures (smoke tests)
def test_plotting_functions_return_axes_and_figures():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from springgrasp.plotting import stability as ps

    ax = ps.plot_equilibrium_curves(None, "3-point", K=(1.0, 2.5))
    assert ax.get_lines()
    ax = ps.plot_stability_region(None, "3-point", 2.0, n_grid=40, trajectories=2)
    assert "S =" in ax.get_title()
    fig = ps.plot_stability_regions(None, "4-point", panels=((2.0, 0.5), (3.0, -0.5)), n_grid=30)
    assert len([a for a in fig.axes if a.get_visible()]) == 2
    ax = ps.plot_area_vs_k(None, "3-point", np.linspace(0.1, 5, 20), mus=(0.5,))
    assert ax.get_lines()
    ax = ps.plot_area_curves(K=np.linspace(0.1, 5, 10))
    assert len(ax.get_lines()) == 3
    d = design(n_k=11, ranges=fake_ranges())
    assert ps.plot_design(d, paper={"4-point": (2.5, 3.0)}).get_lines()
    assert ps.plot_design_ranges(d).patches
    assert "disagree" in ps.plot_methods_agreement(None, "3-point", 2.5, n_grid=40).get_legend().get_texts()[0].get_text()
    with pytest.raises(InvalidParameterError):
        ps.paper_figure(17)
    plt.close("all")


def test_geometry_whose_linkage_never_closes_gives_infeasible_modes():
    g = TABLE1.replace(a=0.1, b=0.1)
    d = design(geometry=g, n_k=5, ranges=fake_ranges())
    for grasp_type in ("3-point", "4-point"):
        assert not d.grasp_types[grasp_type].feasible and "cannot close" in d.grasp_types[grasp_type].reason
    assert d.grasp_types["5-point"].feasible  # Eq. (15) needs no linkage

"""Tests of springgrasp.sim.area, .area_campaign and .compare: the adaptive area, the Coulomb walker, the
campaign's determinism and resuming, and the stored records (re-simulated)."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from springgrasp import InvalidParameterError  # noqa: E402
from springgrasp.sim import SimParams, simulate, theta2_limits  # noqa: E402
from springgrasp.sim.analytic import coulomb_outcomes, follow  # noqa: E402
from springgrasp.sim.area import BIT, adaptive_area, coulomb_labeler, plane_grid, record_label, sim_label  # noqa: E402
from springgrasp.sim.area_campaign import (  # noqa: E402
    STUDY_PARAMS, Case, default_records_path, read_records, record_key, resimulate, run_area_campaign,
)


@pytest.mark.parametrize("K, feasible_only", [(3.0, False), (6.0, False)])
def test_adaptive_area_against_a_fine_uniform_grid(K, feasible_only):
    """Two refinements of a 24 x 24 grid give the area of a 384 x 384 grid
    within three standard errors, and within the bound."""
    lab = coulomb_labeler(None, "3-point", K, feasible_only=feasible_only)
    ref = adaptive_area(plane_grid(n_theta=384, n_p=384), lab, levels=0).area["3-point"]
    coarse = adaptive_area(plane_grid(), lab, levels=0)
    fine = adaptive_area(plane_grid(), lab, levels=2)
    err = abs(fine.area["3-point"] - ref)
    assert err <= 3 * fine.std_error["3-point"] + 1e-12
    assert err <= fine.error["3-point"]
    assert fine.std_error["3-point"] < coarse.std_error["3-point"] / 3
    assert fine.area["4-point"] == 0.0


def test_adaptive_area_of_a_known_rectangle():
    """A region whose boundary lies on cell edges is measured exactly."""
    plane = plane_grid(n_theta=8, n_p=8)
    t_mid = plane.centre(0, 4, 0)[0] - 0.5 * (plane.theta_top - plane.theta_lo) / 8
    res = adaptive_area(plane, lambda cells: [int(c[3] >= t_mid and c[4] >= 1.0) for c in cells], levels=1)
    inside = [(i, j) for i in range(4, 8) for j in range(4, 8) if plane.in_domain(*plane.centre(0, i, j))]
    assert res.area["3-point"] == pytest.approx(len(inside) * plane.cell_area(0))


def test_coulomb_walker_agrees_with_follow_on_the_3point_plane():
    plane = plane_grid(n_theta=40, n_p=40)
    T = np.array([[plane.centre(0, i, j)[0] for j in range(40)] for i in range(40)])
    P = np.array([[plane.centre(0, i, j)[1] for j in range(40)] for i in range(40)])
    inD = P**2 + 2 * 1.5 * P * np.cos(T) >= 0
    for K in (2.0, 6.0):
        for metric, traj in (("coulomb", "cylinder"), ("paper", "fixed_point")):
            a = coulomb_outcomes(T, P, None, "3-point", K, trajectory=traj, metric=metric,
                                 theta2_range=theta2_limits(), tip="eject", n_steps=2000)
            b = follow(T, P, K=K, trajectory=traj, metric=metric, theta2_range=theta2_limits())["outcome"]
            assert np.mean((a == b)[inD]) > 0.995, (K, metric)


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_coulomb_walker_agrees_with_the_engine_area(grasp_type):
    """The adaptive area of this module's walker and the engine's Coulomb-aware
    area (springgrasp.stability, method b) agree within their sampling errors."""
    from springgrasp.stability import stability_area

    Ks = [2.5, 6.0]
    eng = stability_area(None, grasp_type, Ks, method="grid", metric="coulomb", n_theta=200)
    for K, e in zip(Ks, eng):
        r = adaptive_area(plane_grid(), coulomb_labeler(None, grasp_type, K), levels=2)
        assert abs(r.area[grasp_type] - e) <= 3 * r.std_error[grasp_type] + 0.003, (K, r.area[grasp_type], e)


def test_coulomb_walker_stuck_band():
    """A state between e(-mu) and e(+mu) is held by static friction; with mu = 0 nothing sticks."""
    from springgrasp.sim.analytic import equilibrium_3pt

    th, K = math.radians(85.0), 6.0
    ep, em = float(equilibrium_3pt(th, K, 1.0, 0.5)), float(equilibrium_3pt(th, K, 1.0, -0.5))
    p = 0.5 * (ep + em)
    assert str(coulomb_outcomes(th, p, None, "3-point", K)) == "stuck"
    assert str(coulomb_outcomes(th, p, None, "3-point", K, mu=0.0)) != "stuck"


@pytest.mark.parametrize("call, name", [
    (lambda: coulomb_outcomes(1.0, 1.0, None, "5-point", 2.0), "grasp_type"),
    (lambda: coulomb_outcomes(1.0, 1.0, None, "3-point", -2.0), "K"),
    (lambda: coulomb_outcomes(1.0, 1.0, None, "3-point", 2.0, metric="viscous"), "metric"),
    (lambda: plane_grid(n_theta=1), "n_theta"),
    (lambda: SimParams(decide=-1.0), "decide"),
])
def test_invalid_input_names_the_parameter(call, name):
    with pytest.raises(InvalidParameterError) as exc:
        call()
    assert exc.value.parameter == name


def test_sim_label():
    lim = theta2_limits()
    assert sim_label("3-point", 1.2, lim) == BIT["3-point"]
    assert sim_label("4-point", 1.2, lim) == BIT["4-point"]
    assert sim_label("3-point", lim[0] + 1e-3, lim) == 0  # on the stop
    assert sim_label("2-point", 1.2, lim) == 0
    assert sim_label("ejection", math.nan, lim) == 0
    # object held fixed: no palm, the distal phalanx alone is the 3-point plane's equilibrium
    assert sim_label("2-point", 1.2, lim, "fixed") == BIT["3-point"]
    assert sim_label("4-point", 1.2, lim, "fixed") == BIT["4-point"]


def test_decided_run_keeps_the_outcome():
    """Ending once the outcome is decided changes neither outcome nor label (two states)."""
    lim = theta2_limits()
    for t, p, K in ((math.radians(79.29), 1.375, 4.5), (math.radians(40.7), 1.6, 1.0)):
        full = simulate(t, p, None, K=K)
        short = simulate(t, p, None, K=K, params=STUDY_PARAMS)
        assert short.outcome == full.outcome
        assert sim_label(short.outcome, short.theta2, lim) == sim_label(full.outcome, full.theta2, lim)
        assert short.sim_time <= full.sim_time


def test_campaign_is_independent_of_workers_and_resumes(tmp_path):
    cases = [Case(0.5, 1.0, 6.0, "base", 1)]
    kw = {"n_theta": 4, "n_p": 4}
    one = run_area_campaign(cases, tmp_path / "a.jsonl", workers=1, **kw)
    part = run_area_campaign(cases, tmp_path / "b.jsonl", workers=2, max_new=3, **kw)
    assert not part["complete"] and part["n_new"] == 3
    rest = run_area_campaign(cases, tmp_path / "b.jsonl", workers=2, **kw)
    assert rest["complete"] and rest["n_reused"] == 3 and rest["n_new"] == one["n_new"] - 3
    _, ra = read_records(tmp_path / "a.jsonl")
    _, rb = read_records(tmp_path / "b.jsonl")
    strip = lambda recs: {k: {f: v for f, v in r.items() if f != "w"} for k, r in recs.items()}  # noqa: E731
    assert strip(ra) == strip(rb)
    tag = cases[0].tag()
    assert one["areas"][tag].area == rest["areas"][tag].area
    # a truncated last line (an interrupted write) is ignored
    with open(tmp_path / "b.jsonl", "a", encoding="utf-8") as fh:
        fh.write('{"key": "x", "o": "3-po')
    assert read_records(tmp_path / "b.jsonl")[1].keys() == rb.keys()
    # other settings are refused
    with pytest.raises(InvalidParameterError):
        run_area_campaign(cases, tmp_path / "a.jsonl", n_theta=5, n_p=4)


def _stored_sample():
    path = default_records_path()
    if not path.exists():
        return None, []
    header, recs = read_records(path)
    # the first stored record (in key order) of every (settings variant, outcome, label, level) found, at most twelve
    lim = theta2_limits()
    seen, pick = set(), []
    for key in sorted(recs):
        r = recs[key]
        variant, level = key.split("|")[3], key.split("|")[4]
        mode = "fixed" if variant == "fixed_object" else "free"
        kind = (variant, r["o"], record_label(r, lim, header["plane"]["L2"], mode), level)
        if kind not in seen:
            seen.add(kind)
            pick.append(r)
    return header, pick[:12]


def test_stored_records_are_regenerated_by_the_code():
    """CI subset: a few stored simulations run again give the stored outcome and end state."""
    header, sample = _stored_sample()
    if not sample:
        pytest.skip("no stored area campaign (scripts/sim_area_campaign.py)")
    assert len(sample) >= 8
    assert {"3-point", "2-point"} <= {r["o"] for r in sample}
    for rec in sample:
        new = resimulate(rec, header)
        assert new["o"] == rec["o"], rec["key"]
        assert new["s"] == rec["s"], rec["key"]
        for f in ("t1", "t2", "p2", "y"):
            if rec[f] is None:
                assert new[f] is None
            else:
                assert new[f] == pytest.approx(rec[f], abs=1e-6), (rec["key"], f)


def test_record_key_roundtrip():
    c = Case(0.5, 1.5, 4.5, "damping/2", 0, "checker")
    key = record_key(c, 1, 3, 7)
    assert key.startswith(c.tag()) and key.endswith("|1|3|7")
    json.dumps(key)


def _tiny_study():
    from springgrasp.sim.compare import compare_curves

    K = [1.0, 2.0, 3.0]
    sim = {"3-point": [0.0, 0.1, 0.2], "3-point_se": [0.0, 0.01, 0.01], "3-point_bound": [0.0, 0.02, 0.02],
           "4-point": [0.0, 0.0, 0.0], "4-point_se": [0.0] * 3, "4-point_bound": [0.0] * 3}
    an = {gt: {"paper": [0.3, 0.2, 0.1], "coulomb": [0.1, 0.2, 0.3]} for gt in ("3-point", "4-point")}
    cmp_ = {gt: compare_curves(K, sim[gt], an[gt]) for gt in an}
    return {"config": {"r_obj": 1.5}, "sweeps": {"main": {"mu": 0.5, "Ta": 1.0, "K": K, "sim": sim, "analytic": an,
                                                           "compare": cmp_}}}


def test_compare_curves_and_verdict():
    from springgrasp.sim.compare import verdict

    st = _tiny_study()
    c = st["sweeps"]["main"]["compare"]["3-point"]
    assert c["K_opt_sim"] == 3.0
    assert c["metrics"]["paper"]["K_opt"] == 1.0 and c["metrics"]["paper"]["regret"] == 0.0
    assert c["metrics"]["paper"]["spearman"] == pytest.approx(-1.0)
    assert c["metrics"]["coulomb"]["regret"] == 1.0 and c["metrics"]["coulomb"]["spearman"] == pytest.approx(1.0)
    se = st["sweeps"]["main"]["sim"]["3-point_se"]
    assert verdict(c, se, [1.0, 2.0, 3.0], "coulomb") == "yes"
    assert verdict(c, se, [1.0, 2.0, 3.0], "paper") == "no"
    c4 = st["sweeps"]["main"]["compare"]["4-point"]
    assert c4["metrics"]["paper"]["regret"] is None and c4["metrics"]["paper"]["spearman"] is None
    assert verdict(c4, [0.0] * 3, [1.0, 2.0, 3.0], "paper") == "untestable"


def test_area_figure_and_offline_animation():
    import matplotlib

    matplotlib.use("Agg")
    from springgrasp.sim.plotting import animate_closing, plot_simulated_areas

    fig = plot_simulated_areas(_tiny_study(), "3-point")
    assert len(fig.axes) == 1
    with pytest.raises(InvalidParameterError):
        plot_simulated_areas(_tiny_study(), "3-point", "nope")
    r = simulate(math.radians(85.0), 1.7, None, K=6.0, params=STUDY_PARAMS, record_every=25)
    html = animate_closing({"history": {k: v.tolist() for k, v in r.history.items()}, "title": "t"}, frames=4)
    assert "<img" in html and "http" not in html.replace("http://www.w3.org", "")
    with pytest.raises(InvalidParameterError):
        animate_closing({"title": "no history"})


def test_stored_study_areas_follow_from_the_stored_records():
    """The areas of the stored study (sim_area.json) are those the stored
    records give (no simulation: every cell needed is in the file)."""
    from springgrasp.sim.area_campaign import campaign_areas
    from springgrasp.sim.compare import default_study_path, load_study

    if not default_study_path().exists() or not default_records_path().exists():
        pytest.skip("no stored area campaign")
    study = load_study()
    sw = study["sweeps"]["main"]
    cfg = study["config"]["sweeps"]["main"]
    Ks = sw["K"][::4]
    cases = [Case(sw["mu"], sw["Ta"], K, cfg["variant"], cfg["levels"]) for K in Ks]
    areas = campaign_areas(default_records_path(), cases)
    for c, K in zip(cases, Ks):
        i = sw["K"].index(K)
        for gt in ("3-point", "4-point", "3-point+tip"):
            assert areas[c.tag()].area[gt] == pytest.approx(sw["sim"][gt][i], abs=1e-12), (K, gt)

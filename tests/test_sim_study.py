"""Tests of springgrasp.sim.area, .area_campaign and .compare: the adaptive area, the Coulomb walker, the
campaign's determinism and resuming, and the stored records (re-simulated)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from markers import requires_mujoco  # noqa: E402

try:
    import mujoco
except ModuleNotFoundError:  # the tests that simulate are skipped (requires_mujoco)
    mujoco = None

from springgrasp import InvalidParameterError  # noqa: E402
from springgrasp.sim import SimParams, simulate, theta2_limits  # noqa: E402
from springgrasp.sim.analytic import coulomb_outcomes, follow  # noqa: E402
from springgrasp.sim.area import BIT, adaptive_area, coulomb_labeler, plane_grid, record_label, sim_label  # noqa: E402
from springgrasp.sim.area_campaign import (  # noqa: E402
    STUDY_PARAMS, Case, default_records_path, read_records, record_key, run_area_campaign,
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


@requires_mujoco
def test_decided_run_keeps_the_outcome():
    """Ending once the outcome is decided changes neither outcome nor label (two states)."""
    lim = theta2_limits()
    for t, p, K in ((math.radians(79.29), 1.375, 4.5), (math.radians(40.7), 1.6, 1.0)):
        full = simulate(t, p, None, K=K)
        short = simulate(t, p, None, K=K, params=STUDY_PARAMS)
        assert short.outcome == full.outcome
        assert sim_label(short.outcome, short.theta2, lim) == sim_label(full.outcome, full.theta2, lim)
        assert short.sim_time <= full.sim_time


@requires_mujoco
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


CHECK = json.loads((Path(__file__).parent / "data" / "sim_check_ranges.json").read_text())


@requires_mujoco
def test_stored_records_are_regenerated_by_the_code():
    """CI subset: stored simulations, run again here, give what was stored.

    ``tests/data/sim_check_ranges.json`` (``scripts/regenerate_records.py
    --check-ranges``) holds, for a sample of every kind of stored record, the
    range of its closing over 32 starts 1e-12 away and K (1 +- 4 ulp) on the
    machine that stored it.  What each comparison guards, on any machine:

    * the outcome of a *decided* record (settled, away from every label
      threshold: :func:`~springgrasp.sim.regeneration.is_decided`) is compared
      exactly; any other record must give one of the outcomes of its range
      (it may sit on an edge between two: reported, not pinned);
    * the end state of a settled record must lie in its stored range widened
      by half its width and two stored digits on each side: another CPU's
      rounding acts like the perturbations that made the range, a drift of the
      model or the code moves the closing out of it;
    * so must a run from a start 1e-12 away in theta2 and p2 (one of the
      perturbations of the range): a change that makes the closing more
      sensitive fails here, since the stored width does not grow with the code
      under test;
    * an unsettled record's end state (still creeping) is not compared.
    """
    from springgrasp.sim.regeneration import END_STATE_FIELDS, is_decided, resimulate, stored_resolution

    header, recs = read_records()
    lim, L2 = theta2_limits(), header["plane"]["L2"]
    n_decided = 0
    for key, chk in CHECK["records"].items():
        rec = recs[key]
        assert rec == chk["record"], key  # the records file and the check file agree
        new = resimulate(rec, header)
        if is_decided(rec, lim, L2):
            n_decided += 1
            assert new["o"] == rec["o"], key
            assert new["s"], key
        else:
            assert new["o"] in chk["outcomes"], (key, new["o"], chk["outcomes"])
        if not rec["s"]:
            continue
        eps = CHECK["perturbation"]
        moved = resimulate(rec, header, dtheta2=eps, dp2=eps)
        for f in END_STATE_FIELDS:
            lo, hi = chk["min"][f], chk["max"][f]
            if lo is None:
                continue
            w, res = hi - lo, 2.0 * stored_resolution(max(abs(lo), abs(hi)))
            for run in (new, moved):
                assert lo - 0.5 * w - res <= run[f] <= hi + 0.5 * w + res, (key, f, run[f], lo, hi)
    assert n_decided >= 10 and len(CHECK["records"]) - n_decided >= 4


def test_check_sample_covers_the_kinds_of_record():
    """The CI sample is what check_sample picks from the stored records now."""
    from springgrasp.sim.regeneration import check_sample

    header, recs = read_records()
    assert check_sample(recs, header) == list(CHECK["records"])
    assert {"3-point", "2-point", "4-point", "ejection"} <= {c["record"]["o"] for c in CHECK["records"].values()}


def test_stored_resolution():
    from springgrasp.sim.regeneration import stored_resolution

    assert stored_resolution(1.23456789) == pytest.approx(1e-8)
    assert stored_resolution(-0.000654412249) == pytest.approx(1e-12)
    assert stored_resolution(0.0) == 0.0
    # two 9-digit values one step apart differ by more than the step after rounding, less than twice it
    assert 1e-8 < 1.2345679 - 1.23456789 < 2 * stored_resolution(1.2345679)


@requires_mujoco
def test_perturbed_range_holds_the_closing_from_its_own_start():
    """The range covers the run from the stored start, counts every run, and is 0 wide where
    the closing does not depend on the start at the 1e-12 level (a record stored with width 0)."""
    from springgrasp.sim.regeneration import END_STATE_FIELDS, perturbed_range, resimulate

    header, recs = read_records()
    rec = recs[next(iter(CHECK["records"]))]
    pr = perturbed_range(rec, header, n=2)
    assert pr["runs"] == 2 + 3  # the start, n perturbed starts, K (1 +- 4 ulp)
    new = resimulate(rec, header)
    assert new["o"] in pr["outcomes"]
    for f in END_STATE_FIELDS:
        if pr["min"][f] is not None:
            assert pr["min"][f] <= new[f] <= pr["max"][f]
    with pytest.raises(InvalidParameterError, match="n"):
        perturbed_range(rec, header, n=0)


def test_decided_records_are_away_from_the_label_thresholds():
    from springgrasp.sim.regeneration import DECISION_MARGIN, is_decided
    from springgrasp.sim.area import TIP_FRACTION

    lim = (0.0, 2.5)
    base = {"key": "k", "o": "3-point", "t1": 0.5, "t2": 1.0, "p2": 1.0, "y": 2.0, "s": True}
    assert is_decided(base, lim, 2.0)
    assert not is_decided(base | {"s": False}, lim, 2.0)
    assert not is_decided(base | {"p2": 2.0 * (TIP_FRACTION + 0.5 * DECISION_MARGIN)}, lim, 2.0)
    assert not is_decided(base | {"p2": 2.0 * 0.99999}, lim, 2.0)
    assert not is_decided(base | {"t2": math.radians(1.2)}, lim, 2.0)
    assert is_decided(base | {"o": "proximal-only", "p2": None}, lim, 2.0)  # no distal contact: no p2 threshold
    assert not is_decided(base | {"t2": None}, lim, 2.0)


def test_stored_regeneration_record_is_consistent():
    """data/sim_regeneration.json (scripts/regenerate_records.py --store): counts add up,
    the run from the stored starts regenerated every decided record on the machine that
    stored it, and the perturbed run is the one of PERTURBATION."""
    from springgrasp.sim.regeneration import PERTURBATION, load_regeneration

    doc = load_regeneration()
    base, pert = doc["runs"]
    assert base["perturbation"] == 0.0 and pert["perturbation"] == PERTURBATION
    for r in (base, pert):
        assert r["n"] == doc["sample"] >= 500
        assert r["n_decided_same_outcome"] <= r["n_decided"] <= r["n"]
        assert r["n_settled_same_end_state"] <= r["n_settled"] <= r["n"]
        assert r["n"] - r["n_same_outcome"] == len(r["differing"])
    assert base["n_decided_same_outcome"] == base["n_decided"]
    # the exact comparison of decided records rests on this: none changes its outcome from a perturbed start
    assert pert["n_decided_same_outcome"] == pert["n_decided"] > 0
    from springgrasp.sim.regeneration import is_decided

    header, recs = read_records()
    lim, L2 = theta2_limits(), header["plane"]["L2"]
    for d in base["differing"] + pert["differing"]:
        assert d["key"] in recs and not is_decided(recs[d["key"]], lim, L2), d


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


@requires_mujoco
def test_area_figure_and_offline_animation():
    import matplotlib

    matplotlib.use("Agg")
    from springgrasp.plotting.simulation import animate_closing, plot_simulated_areas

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

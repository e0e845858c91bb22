"""The design of experiments of the simulated areas: the campaign on any
executor (a Dask cluster gives the process pool's records), the seeds that
find islands, the shifted grid and the label settings."""
from __future__ import annotations

import math

import pytest

from markers import requires_mujoco
from springgrasp.errors import InvalidParameterError
from springgrasp.sim.area import AREA_MASKS, PlaneGrid, adaptive_area, plane_grid, seed_points, sim_label
from springgrasp.sim.area_campaign import Case, read_records, record_key, run_area_campaign
from springgrasp.sim.conditions import GROUPS, condition_cases, conditions


def _strip(recs):
    return {k: {f: v for f, v in r.items() if f != "w"} for k, r in recs.items()}


@requires_mujoco
def test_dask_cluster_gives_the_records_of_the_process_pool(tmp_path):
    """A campaign on a Dask LocalCluster (two worker processes) writes the same
    records, and the same areas, as on the local process pool; it resumes the same way."""
    distributed = pytest.importorskip("distributed")
    cases = [Case(0.5, 1.0, 6.0, "base", 1), Case(0.5, 1.0, 6.0, "base", 1, tip=0.97)]
    kw = {"n_theta": 4, "n_p": 4}
    pool = run_area_campaign(cases, tmp_path / "pool.jsonl", workers=2, **kw)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        ex = client.get_executor()
        part = run_area_campaign(cases, tmp_path / "dask.jsonl", executor=ex, max_new=3, **kw)
        assert not part["complete"] and part["n_new"] == 3
        rest = run_area_campaign(cases, tmp_path / "dask.jsonl", executor=ex, **kw)
    assert rest["complete"] and rest["n_reused"] >= 3 and rest["n_new"] == pool["n_new"] - 3
    h1, r1 = read_records(tmp_path / "pool.jsonl")
    h2, r2 = read_records(tmp_path / "dask.jsonl")
    assert h1 == h2 and _strip(r1) == _strip(r2)
    for c in cases:
        assert rest["areas"][c.tag()].area == pool["areas"][c.tag()].area
    with pytest.raises(InvalidParameterError, match="executor"):
        run_area_campaign(cases, tmp_path / "x.jsonl", executor=object(), **kw)


@requires_mujoco
def test_campaign_script_runs_on_a_dask_scheduler(tmp_path):
    """``scripts/sim_area_campaign.py --scheduler ADDRESS`` gives the records of the local pool."""
    distributed = pytest.importorskip("distributed")
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "sim_area_campaign", Path(__file__).resolve().parent.parent / "scripts" / "sim_area_campaign.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.main(["--quick", "--workers", "2", "--records", str(tmp_path / "pool.jsonl")]) == 0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        assert script.main(["--quick", "--scheduler", cl.scheduler_address, "--records", str(tmp_path / "dask.jsonl")]) == 0
    h1, r1 = read_records(tmp_path / "pool.jsonl")
    h2, r2 = read_records(tmp_path / "dask.jsonl")
    assert h1 == h2 and len(r1) > 10 and _strip(r1) == _strip(r2)


def test_label_settings_share_the_simulations():
    """Cases that differ only in the fingertip threshold or the seeds have one record key per closing."""
    a, b, c = Case(0.5, 1.0, 3.0), Case(0.5, 1.0, 3.0, tip=0.97), Case(0.5, 1.0, 3.0, seeds=8)
    assert len({a.tag(), b.tag(), c.tag()}) == 3
    assert record_key(a, 0, 1, 2) == record_key(b, 0, 1, 2) == record_key(c, 0, 1, 2)
    # the threshold moves a hold at p2 = 0.98 L2 between the phalanx and the fingertip
    lim = (0.0, 3.0)
    assert sim_label("3-point", 1.0, lim, p2_over_L2=0.98) == 1
    assert sim_label("3-point", 1.0, lim, p2_over_L2=0.98, tip_fraction=0.97) == 4
    with pytest.raises(InvalidParameterError, match="tip"):
        Case(0.5, 1.0, 3.0, tip=1.5)


def test_seeds_find_an_island_the_centres_miss():
    """An island smaller than a level-0 cell, between the centres, is invisible to the
    plain refinement and found (and resolved) once a seed falls into it."""
    plane = plane_grid(n_theta=6, n_p=6)
    pts = seed_points(plane, 200)
    assert pts[:50] == seed_points(plane, 50)  # a prefix of the same stream
    r = 0.2 * min((plane.theta_top - plane.theta_lo) / 6, plane.L2 / 6)

    def centre_of(t, p):
        return plane.centre(0, *plane.cell_of(0, t, p))

    # the first seed inside the domain whose cell's centre lies outside an island of radius r around it
    t0, p0 = next((t, p) for t, p in pts if plane.in_domain(t, p) and math.dist(centre_of(t, p), (t, p)) > 1.5 * r)

    def label(cells):
        return [int(math.hypot(t - t0, p - p0) < r) for *_k, t, p in cells]

    plain = adaptive_area(plane, label, levels=4)
    seeded = adaptive_area(plane, label, levels=4, seeds=200)
    assert plain.area["3-point"] == 0.0
    exact = math.pi * r * r / plane.L2
    assert seeded.area["3-point"] > 0.0
    assert abs(seeded.area["3-point"] - exact) < 0.5 * exact


def test_shifted_grid_samples_the_same_plane():
    """The half-cell-shifted grid puts its centres between those of the plain one along
    theta2; centres beyond theta_top count for nothing; a region away from the theta2
    edges has the same area."""
    plain = plane_grid(n_theta=8, n_p=8)
    shifted = plane_grid(n_theta=8, n_p=8, shift=0.5)
    t, p = shifted.centre(0, 0, 0)
    dt, dp = (plain.theta_top - plain.theta_lo) / 8, plain.L2 / 8
    assert t == pytest.approx(plain.theta_lo + dt) and p == pytest.approx(0.5 * dp)
    assert shifted.in_domain(*shifted.centre(0, 1, 7))
    assert not shifted.in_domain(*shifted.centre(2, 31, 3))  # beyond theta_top
    assert shifted.cell_of(0, t, p) == (0, 0) and shifted.cell_of(2, *shifted.centre(2, 5, 9)) == (5, 9)
    disc = lambda cells: [int(math.hypot(t - 1.1, p - 1.0) < 0.45) for *_k, t, p in cells]  # noqa: E731
    a = adaptive_area(plain, disc, levels=3)
    b = adaptive_area(shifted, disc, levels=3)
    exact = math.pi * 0.45 ** 2 / plain.L2
    for res in (a, b):
        assert abs(res.area["3-point"] - exact) <= 2.0 * res.error["3-point"]
    assert PlaneGrid(**plain.to_dict()) == plain and "shift" not in plain.to_dict()
    assert PlaneGrid(**shifted.to_dict()) == shifted
    with pytest.raises(InvalidParameterError, match="shift"):
        plane_grid(shift=1.0)


#: The setting each factor of the design changes (besides the sampling: K, levels, seeds, patch).
FACTOR_SETTINGS = {"r_obj": {"r_obj"}, "grid": {"shift"}, "set-up": {"variant", "setup"}, "settling": {"variant"},
                   "protocol": {"variant"}, "threshold": {"tip"}, "engine": {"params"}, "reading": {"geometry"}}


def _settings(c) -> dict:
    """What a condition runs under, apart from the sampling (K, levels, seeds, patch)."""
    g = GROUPS[c.group]
    return {"r_obj": g.r_obj, "shift": g.shift, "geometry": g.geometry, "params": g.params, "variant": c.variant,
            "tip": c.tip, "mu": c.mu, "Ta": c.Ta, "setup": c.setup}


def test_conditions_are_one_change_each():
    """Every condition names its records group; each changes exactly one setting of the reference,
    the one its factor names (the onset only samples the reference more finely); the reference's
    closings are the stored campaign's."""
    conds = conditions()
    assert set(AREA_MASKS) >= {"3-point", "4-point"}
    for name, c in conds.items():
        grp, cases = condition_cases(name)
        assert grp is GROUPS[c.group] and len(cases) == len(c.K)
    ref = conds["reference"]
    assert ref.variant == "base" and GROUPS[ref.group].r_obj == 1.5 and GROUPS[ref.group].shift == 0.0
    base = _settings(ref)
    for name, c in conds.items():
        changed = {k for k, v in _settings(c).items() if v != base[k]}
        if c.factor in ("reference", "onset"):
            assert not changed, name
        else:
            assert len(changed) == 1 and changed <= FACTOR_SETTINGS[c.factor], (name, changed)
    assert GROUPS["pymunk"].params == GROUPS["reference"].params.replace(engine="pymunk")
    with pytest.raises(InvalidParameterError, match="name"):
        condition_cases("nonsense")


def _curve(Ks, sim, paper, coulomb, se=None, rng=(0.0, 100.0)):
    se = [0.0] * len(Ks) if se is None else se
    return {"K": list(Ks), "sim": {"3-point": list(sim), "3-point_se": list(se)},
            "metrics": {"3-point": {"paper": list(paper), "coulomb": list(coulomb)}}, "K_range": {"3-point": rng}}


def test_judge_decides_with_the_combined_error():
    """A choice holds within two combined errors of the best and fails beyond; the range of
    Eq. (11) restricts the design's choice but not the area's own maximiser."""
    from springgrasp.sim.verdict import judge

    Ks = [1.0, 2.0, 3.0, 4.0]
    sim = [0.0, 0.10, 0.20, 0.30]
    paper = [0.5, 0.4, 0.3, 0.2]  # peaks at K = 1: S_sim 0 there
    coul = [0.1, 0.2, 0.3, 0.29]  # peaks at K = 3: 0.1 below the best
    no_spread = {"K": Ks, "S_ref": sim, "protocol": [0.0] * 4, "labels": [0.0] * 4, "spread": [0.0] * 4,
                 "n_variants": [1] * 4}
    j = judge(_curve(Ks, sim, paper, coul, se=[0.0, 0.01, 0.01, 0.01]), no_spread)
    assert j["K_opt_sim"] == 4.0 and j["metrics"]["paper"]["K_opt"] == 1.0
    assert j["metrics"]["paper"]["verdict"] == "fails" and j["metrics"]["paper"]["fraction"] == 0.0
    assert j["metrics"]["coulomb"]["verdict"] == "fails"
    assert j["metrics"]["coulomb"]["spearman"] == pytest.approx(0.8)
    # a protocol spread of 0.04 at the best K, scaled to each K's area: within the error bars
    wide = dict(no_spread, protocol=[0.04] * 4)
    assert judge(_curve(Ks, sim, paper, coul, se=[0.0, 0.01, 0.01, 0.01]), wide)["metrics"]["coulomb"]["verdict"] == "holds"
    # the range excludes K = 1 and 2: the paper's design picks K = 3, the area alone still K = 1
    j = judge(_curve(Ks, sim, paper, coul, rng=(2.5, 10.0)), no_spread)
    assert j["metrics"]["paper"]["K_opt"] == 3.0 and j["metrics"]["paper"]["K_opt_area"] == 1.0
    assert j["metrics"]["paper"]["verdict_area"] == "fails"
    # no K admitted, none of the range simulated, or nothing simulated
    assert judge(_curve(Ks, sim, paper, coul, rng=None), no_spread)["metrics"]["paper"]["verdict"] == "no choice"
    j = judge(_curve(Ks, sim, paper, coul, rng=(0.1, 0.5)), no_spread)
    assert j["metrics"]["paper"]["verdict"] == "not sampled" and j["metrics"]["paper"]["verdict_area"] == "fails"
    assert judge(_curve(Ks, [0.0] * 4, paper, coul), no_spread)["metrics"]["paper"]["verdict"] == "untestable"
    # the thresholds' spread of the condition's own closings widens its error bars
    c = _curve(Ks, sim, paper, coul, se=[0.0, 0.01, 0.01, 0.01])
    c["sim_tip"] = {"0.97": {"3-point": [0.0, 0.1, 0.2, 0.2]}}
    assert judge(c, no_spread)["error"][3] == pytest.approx(math.hypot(0.01, 0.05))


def test_systematic_spread_is_half_the_range_of_the_variants():
    from springgrasp.sim.verdict import systematic_spread

    curves = {"reference": {"K": [1.0, 2.0], "sim": {"3-point": [0.1, 0.2]},
                            "sim_tip": {"0.97": {"3-point": [0.05, 0.2]}}},
              "to rest": {"K": [2.0], "sim": {"3-point": [0.3]}},
              "Ta ramp": {"K": [1.0, 2.0], "sim": {"3-point": [0.1, 0.1]}}}
    sp = systematic_spread(curves)
    assert sp["protocol"] == pytest.approx([0.0, 0.1]) and sp["labels"] == pytest.approx([0.025, 0.0])
    assert sp["spread"] == pytest.approx([0.025, 0.1]) and sp["n_variants"] == [1, 2]
    with pytest.raises(InvalidParameterError, match="curves"):
        systematic_spread({"to rest": curves["to rest"]})


def test_settable_states_split_at_the_release_angle():
    """The settable states with F2 > 0 and F2 <= 0 add up to the settable area, which does not
    depend on K; the pressing part grows with K (the release angle falls)."""
    from springgrasp.sim.verdict import settable_release

    a, b = settable_release(1.0, levels=1), settable_release(3.0, levels=1)
    for x in (a, b):
        assert x["area_pressing"] + x["area_opening"] == pytest.approx(x["area_settable"], abs=1e-12)
    assert a["area_settable"] == pytest.approx(b["area_settable"], abs=1e-12)
    assert 0.0 < a["area_pressing"] < b["area_pressing"]


def test_stored_verdicts_follow_from_the_records():
    """The stored analysis is what the records give: the simulated areas of every condition
    exactly (sums of cell areas from stored labels), the paper's areas of two conditions to 1e-9,
    the Coulomb-aware ones to 5e-5 rad (about three cells of its 400-cell grid: a cell whose walk
    ends on a knife edge may flip on another CPU), and every verdict from the rule."""
    from springgrasp.sim.verdict import condition_curves, judge, load_conditions, patched, systematic_spread

    doc = load_conditions()
    assert not doc["missing"] and set(doc["conditions"]) == set(conditions())
    fresh = {n: condition_curves(n, metrics=False) for n in doc["conditions"]}
    for n, c in doc["conditions"].items():
        assert fresh[n]["K"] == c["K"] and fresh[n]["n_sims"] == c["n_sims"], n
        for k, v in c["sim"].items():
            assert fresh[n]["sim"][k] == v, (n, k)
    for n in ("r_obj 1.2", "on the palm"):
        m = condition_curves(n)["metrics"]
        for gt, cur in doc["conditions"][n]["metrics"].items():
            for metric, vals in cur.items():
                tol = 1e-9 if metric == "paper" else 5e-5
                assert m[gt][metric] == pytest.approx(vals, abs=tol), (n, gt, metric)
    # the verdicts follow from the stored curves by the stated rule
    for gt in ("3-point", "4-point"):
        sp = systematic_spread(doc["conditions"], gt)
        assert sp["spread"] == pytest.approx(doc["systematic"][gt]["spread"], abs=1e-15)
        for n, c in doc["conditions"].items():
            cur = patched(doc["conditions"]["reference"], c) if conditions()[n].patch else c
            again = judge(cur, sp, gt)
            assert {m: v["verdict"] for m, v in again["metrics"].items()} == \
                {m: v["verdict"] for m, v in c["judged"][gt]["metrics"].items()}, (n, gt)

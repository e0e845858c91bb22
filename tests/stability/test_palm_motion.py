"""The palm-aware motion of the 3-point plane (springgrasp.stability.palm_motion,
metric="palm"): its set-up against the simulation's, its statics against an
independent virtual-work computation, its invariants, bad input, and its
outcomes against stored MuJoCo closings."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from springgrasp import FingerGeometry, FourBarFinger, InvalidParameterError, TendonFinger
from springgrasp.equilibrium import transmission_torques
from springgrasp.geometry import TABLE1
from springgrasp.sim.area import TIP_FRACTION, plane_grid, record_label
from springgrasp.sim.model import theta2_limits
from springgrasp.sim.run import _initial_state
from springgrasp.stability import GraspPlane, stability_area
from springgrasp.stability import palm_motion as pm
from springgrasp._stored import stored_path

FOUR_BAR = FourBarFinger()


def _plane(g=None, mu=0.5, r=1.5):
    return GraspPlane(g, "3-point", mu, r)


def test_label_constants_are_the_simulation_s():
    assert pm._TIP_FRACTION == TIP_FRACTION
    assert pm.PALM_OUTCOME_NAMES[pm.PALM_GRASP] == "3-point"


@pytest.mark.parametrize("g", [TABLE1, FOUR_BAR], ids=["paper", "four-bar"])
def test_start_states_are_the_simulation_set_up(g):
    """The vectorised Eq. (20) places the object as sim.run.initial_state does, with the same feasibility."""
    rng = np.random.default_rng(3)
    t = rng.uniform(0.0, 2.3, 400)
    p = rng.uniform(1e-3, g.L2 - 1e-3, 400)
    t1, Y, feas = pm.start_states(g, 1.5, t, p)
    ref = [_initial_state(float(a), float(b), g, 1.5, False) for a, b in zip(t, p)]
    assert np.array_equal(feas, [s.feasible for s in ref])
    ok = np.array([math.isfinite(s.theta1) for s in ref])
    assert 50 < feas.sum() < 400
    np.testing.assert_allclose(t1[ok], [s.theta1 for s in np.array(ref)[ok]], atol=1e-12)
    np.testing.assert_allclose(Y[ok], [s.y_obj for s in np.array(ref)[ok]], atol=1e-12)


def test_palm_curve_rests_the_object_on_the_palm():
    """On the palm curve the object's centre (0, r_obj) is at r_obj from the distal line, at ``p2`` from O2."""
    cur = pm.palm_curve(_plane())
    f = cur.feasible
    assert f.sum() > 400  # 0.087 deg apart over 39 deg
    t1, phi, p2 = cur.theta1[f], cur.phi[f], cur.p2[f]
    O2 = np.stack([TABLE1.L0 + TABLE1.L1 * np.cos(t1), TABLE1.L1 * np.sin(t1)])
    c = np.array([0.0, 1.5])[:, None]
    tt = np.stack([np.cos(phi), np.sin(phi)])
    nn = np.stack([-np.sin(phi), np.cos(phi)])
    np.testing.assert_allclose(((c - O2) * nn).sum(0), 1.5, atol=1e-12)
    np.testing.assert_allclose(((c - O2) * tt).sum(0), p2, atol=1e-12)
    # the simulation's own set-up puts the object on the palm there
    for j in np.flatnonzero(f)[::97]:
        s = _initial_state(float(cur.theta2[j]), float(cur.p2[j]), TABLE1, 1.5, True)
        assert s.y_obj == pytest.approx(1.5, abs=1e-9)


def _contact_point(g, t1, t2, p2):
    phi = t1 + t2
    return np.array([g.L0 + g.L1 * math.cos(t1) + p2 * math.cos(phi), g.L1 * math.sin(t1) + p2 * math.sin(phi)])


@pytest.mark.parametrize("g", [TABLE1, FOUR_BAR], ids=["paper", "four-bar"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_statics_by_virtual_work(g, seed):
    """The force ``f = fn (n + lam_s t)`` with ``fn = T2 / p2`` and ``lam_s`` from ``Q(lam) =
    T2 L1 sin(theta2) (lam_s - lam)`` does the joint torques' virtual work on the contact point
    (finite differences), and ``W`` is ``p2 sin(phi)`` times the virtual work along the rolling
    descent (the finger rolling on the object without slip, the object on the symmetry line)."""
    rng = np.random.default_rng(seed)
    t2, p2, k = rng.uniform(0.6, 1.6), rng.uniform(0.3, 1.8), rng.uniform(1.0, 9.0)
    r = 1.5
    s = _initial_state(t2, p2, g, r, True)
    t1 = s.theta1
    m11, m12, m21, m22, dg, ok = (float(x) for x in transmission_torques(t1, t2, g))
    T1, T2 = m11 + k * m12 * dg, m21 + k * m22 * dg
    fn = T2 / p2
    Q = lambda lam: p2 * (T1 - T2) - g.L1 * (math.cos(t2) + lam * math.sin(t2)) * T2  # noqa: E731
    lam_s = Q(0.0) / (T2 * g.L1 * math.sin(t2))
    assert Q(lam_s) == pytest.approx(0.0, abs=1e-9)
    phi = t1 + t2
    f = fn * (np.array([-math.sin(phi), math.cos(phi)]) + lam_s * np.array([math.cos(phi), math.sin(phi)]))
    h = 1e-6
    dP1 = (_contact_point(g, t1 + h, t2, p2) - _contact_point(g, t1 - h, t2, p2)) / (2 * h)
    dP2 = (_contact_point(g, t1, t2 + h, p2) - _contact_point(g, t1, t2 - h, p2)) / (2 * h)
    assert f @ dP1 == pytest.approx(T1, rel=1e-7, abs=1e-9)
    assert f @ dP2 == pytest.approx(T2, rel=1e-7, abs=1e-9)

    # the rolling descent: p2 - r phi and the x row of Eq. (20) fixed; solve phi for theta1 + dt
    c0 = p2 - r * phi

    def pose(a):
        from scipy.optimize import brentq

        x = lambda ph: g.L0 + g.L1 * math.cos(a) + (c0 + r * ph) * math.cos(ph) - r * math.sin(ph)  # noqa: E731
        ph = brentq(x, phi - 0.2, phi + 0.2, xtol=1e-15)
        return a, ph - a, c0 + r * ph, ph

    (a1, b1, q1, f1), (a2, b2, q2, f2) = pose(t1 + h), pose(t1 - h)
    # no slip: the finger's material point at the contact moves with the object (along y only)
    mat = lambda a, b: _contact_point(g, a, b, p2)  # noqa: E731  (material point p2 of the finger)
    v = (mat(a1, b1) - mat(a2, b2)) / (2 * h)
    assert abs(v[0]) < 1e-6 * max(1.0, abs(v[1]))
    Y = lambda a, b, q, ph: g.L1 * math.sin(a) + q * math.sin(ph) + r * math.cos(ph)  # noqa: E731
    dY = (Y(a1, b1, q1, f1) - Y(a2, b2, q2, f2)) / (2 * h)
    assert dY == pytest.approx(v[1], rel=1e-6, abs=1e-9)  # the object moves with the material point
    assert dY == pytest.approx(g.L1 * math.sin(t2) / math.sin(phi), rel=1e-6)
    work = T1 + T2 * (b1 - b2) / (2 * h)  # per unit d theta1
    W = p2 * math.sin(phi) * T1 - (g.L1 * math.sin(t1) + p2 * math.sin(phi)) * T2
    assert W == pytest.approx(p2 * math.sin(phi) * work, rel=1e-6, abs=1e-9)


def test_rest_on_the_palm_stays_put():
    """A palm state at rest ends where it is, with its own label."""
    plane = _plane()
    cur = pm.palm_curve(plane)
    for k in (3.0, 6.0, 8.0):
        end, code = pm._palm_walk(cur, np.array([k]), 0.5, plane.L1, plane.L2)
        T1, T2 = cur.m1 + k * cur.m1k, cur.m2 + k * cur.m2k
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = (cur.p2 * (T1 - T2) - plane.L1 * np.cos(cur.theta2) * T2) / (T2 * plane.L1 * np.sin(cur.theta2))
            rest = cur.feasible & (T2 > 0) & (np.abs(lam) <= 0.5) & (lam <= -1 / np.tan(cur.phi))
        assert rest.sum() > 100
        i = np.flatnonzero(rest)
        assert np.array_equal(end[0, i], i)
        assert set(code[0, i]) <= {pm.PALM_GRASP, pm.PALM_TIP}
        # and a start already on the palm lands on itself
        o = pm.palm_outcomes(plane, cur.theta2[i], cur.p2[i] * (1 + 1e-12), k)
        assert np.array_equal(o, code[0, i])


def test_friction_band_shrinks_to_a_point():
    """The rest set on the palm grows with mu; at mu = 0 it is the crossing of the frictionless
    equilibrium that attracts the slide (one lattice point; K = 4: lam_s changes sign twice on
    the palm curve, the lower crossing repels)."""
    k = 4.0
    rests = {}
    for mu in (0.0, 0.1, 0.3, 0.5):
        plane = _plane(mu=mu)
        cur = pm.palm_curve(plane)
        end, code = pm._palm_walk(cur, np.array([k]), mu, plane.L1, plane.L2)
        at = (end[0] == np.arange(cur.theta2.size)) & np.isin(code[0], [pm.PALM_GRASP, pm.PALM_TIP, pm.AT_STOP])
        rests[mu] = set(np.flatnonzero(at))
    assert rests[0.0] <= rests[0.1] <= rests[0.3] <= rests[0.5]
    assert len(rests[0.0]) == 1
    assert len(rests[0.5]) > 100


def test_area_depends_on_K_over_Ta_and_is_the_grid_count():
    """stability_area(metric="palm") depends on K only through K / Ta, and equals the count of
    the outcomes on the cells of the plain grid."""
    S1 = stability_area(None, "3-point", [3.0, 6.0], 1.0, method="grid", metric="palm", n_theta=40, n_p=40)
    S2 = stability_area(None, "3-point", [6.0, 12.0], 2.0, method="grid", metric="palm", n_theta=40, n_p=40)
    assert np.array_equal(S1, S2) and np.all(S1 > 0)
    plane = _plane()
    T, P, cell = plane.grid(40, 40)
    dom = P * P + 2.0 * plane.L1 * P * np.cos(T) >= 0
    o = pm.palm_outcomes(plane, T, P, np.array([3.0, 6.0]))
    assert np.allclose(((o == pm.PALM_GRASP) & dom).sum(axis=(1, 2)) * cell, S1, rtol=0, atol=1e-15)


def test_refined_area_is_near_the_fine_grid():
    """The boundary refinement of the design's grid is within a few cells of a grid 8 times as fine."""
    plane = _plane()
    k = np.array([3.0, 6.0, 8.0])
    coarse = pm.area_grid_palm(plane, k, 80, 40, 2)
    fine = pm.area_grid_palm(plane, k, 640, 320, 0)
    np.testing.assert_allclose(coarse, fine, atol=2e-3)


@pytest.mark.parametrize("kw, name", [({"grasp_type": "4-point"}, "grasp_type"), ({"mu": float("nan")}, "mu"),
                                      ({"r_obj": -1.0}, "r_obj"), ({"K": -1.0}, "K"), ({"Ta": 0.0}, "Ta"),
                                      ({"levels": -1}, "levels"), ({"n_theta": 1}, "n_theta")])
def test_bad_input_names_the_parameter(kw, name):
    args = {"grasp_type": "3-point", "K": 6.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5}
    extra = {k: v for k, v in kw.items() if k not in args}
    args.update({k: v for k, v in kw.items() if k in args})
    with pytest.raises(InvalidParameterError) as e:
        stability_area(None, args["grasp_type"], args["K"], args["Ta"], args["mu"], args["r_obj"], method="grid",
                       metric="palm", **extra)
    assert e.value.parameter == name


def test_boundary_method_refuses_the_palm_metric():
    with pytest.raises(InvalidParameterError) as e:
        stability_area(None, "3-point", 6.0, metric="palm")
    assert e.value.parameter == "metric"


def _records(name):
    lines = stored_path(name).read_text().splitlines()
    head = json.loads(lines[0])
    return head, [json.loads(x) for x in lines[1:] if '"key"' in x]


def _palm_starts(g, r, n):
    """The starts of springgrasp.sim.start_curves.start_curve("palm", g, r, n=n) from the palm
    curve's closed form (the scan of 801 joint angles and the cells of its feasible span), each
    checked against the simulation's own set-up at the ends of the span and at a few starts."""
    from springgrasp.sim.start_curves import _SCAN, _start

    lo, hi = theta2_limits(g)
    scan = np.linspace(lo, hi, _SCAN)
    ok = pm._palm_points(g, r, scan, (lo, hi)).feasible
    i0, i1 = np.flatnonzero(ok)[[0, -1]]
    for i in (i0 - 1, i0, i1, i1 + 1):
        assert _start("palm", float(scan[i]), g, r)[1] == bool(ok[i])
    step = scan[1] - scan[0]
    a, b = max(lo, scan[i0] - 0.5 * step), min(hi, scan[i1] + 0.5 * step)
    th = a + (np.arange(n) + 0.5) * (b - a) / n
    pts = pm._palm_points(g, r, th, (lo, hi))
    for k in (0, n // 2, n - 1):
        p2, feas = _start("palm", float(th[k]), g, r)
        assert feas == bool(pts.feasible[k]) and p2 == pytest.approx(pts.p2[k], abs=1e-9)
    return th, pts.p2, pts.feasible


def test_palm_starts_agree_with_the_simulation():
    """The stored MuJoCo closings from the palm (the object resting on it, distal contact;
    13 K of Table 1): the motion ends in a 3-point grasp on the palm exactly where the
    simulation does in all but at most 2 of the 832 starts (1 measured), and at rest where
    the simulation rests (within 2.5 deg of theta2, the median within 0.05 deg)."""
    head, recs = _records("sim_conditions_setups.jsonl")
    g = TABLE1
    th, p2, feas = _palm_starts(g, head["r_obj"], head["n"])
    lim = theta2_limits(g)
    pc = pm.palm_curve(_plane())
    n = bad = 0
    dth = []
    by = {}
    for d in recs:
        pa = d["key"].split("|")
        if pa[0] == "palm" and pa[4] == "base":
            by.setdefault((float(pa[1][3:]), float(pa[2][3:]), float(pa[3][2:])), []).append((int(pa[5]), d))
    for (mu, Ta, K), rows in by.items():
        plane = _plane(mu=mu)
        idx = np.array([k for k, _ in rows])
        assert feas[idx].all()
        o = pm.palm_outcomes(plane, th[idx], p2[idx] * (1 + 1e-12), K / Ta)
        st = pm._starts(plane, th[idx], p2[idx] * (1 + 1e-12), mu)
        end, _ = pm._palm_walk(pc, np.array([K / Ta]), mu, plane.L1, plane.L2)
        for oo, (_, d), land in zip(o, rows, st.land):
            sim3 = record_label(d, lim, g.L2) == 1
            n += 1
            bad += (oo == pm.PALM_GRASP) != sim3
            if sim3 and oo == pm.PALM_GRASP:
                dth.append(pc.theta2[end[0, land]] - d["t2"])
    assert n == 832
    assert bad <= 2
    dth = np.degrees(np.abs(dth))
    assert dth.max() < 2.5 and np.median(dth) < 0.05  # measured 1.99 deg and 0.012 deg


@pytest.mark.parametrize("name, stored, sweep", [
    ("sim_area_records.jsonl", "sim_area.json", "main"), ("sim_area_records.jsonl", "sim_area.json", "mu"),
    ("sim_area_records.jsonl", "sim_area.json", "ta"), ("sim_area_fourbar_records.jsonl", "sim_area_fourbar.json", None)])
def test_area_follows_the_simulated_area(name, stored, sweep):
    """Over each stored sweep of S_sim (the paper's finger: the reference, mu = 0.2, Ta = 1.5; the
    four-bar) the palm-aware area ranks the stiffnesses as the simulation does: Spearman >= 0.9
    (measured 0.964-0.975)."""
    from scipy.stats import spearmanr

    doc = json.loads(stored_path(stored).read_text())
    head, _ = _records(name)
    from springgrasp.geometry import load_geometry

    g = load_geometry(head["geometry"])
    sw = doc["sweeps"][sweep] if sweep else doc
    plane = _plane(g, sw["mu"], head["r_obj"])
    S = pm.area_grid_palm(plane, np.array(sw["K"]) / sw["Ta"])
    assert spearmanr(S, sw["sim"]["3-point"]).statistic >= 0.9


def test_design_with_the_palm_metric():
    """design(metric="palm"): the 3-point K_opt lies in the K range, its S_max is the area there,
    and it scales with Ta (the area depends on K / Ta only)."""
    from springgrasp.design import design

    d1, d2 = design(metric="palm"), design(Ta=2.0, metric="palm")
    g1, g2 = d1.grasp_types["3-point"], d2.grasp_types["3-point"]
    assert d1.metric == "palm"
    assert g1.K_search[0] <= g1.K_opt <= g1.K_search[1] and g1.S_max > 0
    assert g1.S_max == float(stability_area(None, "3-point", g1.K_opt, method="grid", metric="palm", n_theta=80,
                                            n_p=40, levels=2))
    assert g2.K_opt == pytest.approx(2.0 * g1.K_opt, rel=1e-12) and g2.S_max == g1.S_max


def test_cli_offers_the_palm_metric(capsys):
    from springgrasp.cli import main

    assert main(["design", "--metric", "palm", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["metric"] == "palm" and "palm-aware" in out["method"]


def test_tip_fraction_moves_rests_between_the_labels():
    """A lower fingertip threshold turns 3-point rests near the tip into fingertip holds, never the reverse."""
    plane = _plane()
    T, P, _ = plane.grid(40, 40)
    a = pm.palm_outcomes(plane, T, P, 8.0)
    b = pm.palm_outcomes(plane, T, P, 8.0, tip_fraction=0.97)
    d = a != b
    assert d.any() and np.all((a[d] == pm.PALM_GRASP) & (b[d] == pm.PALM_TIP))



def test_stored_comparison_follows_from_the_library():
    """data/palm_metric.json (scripts/palm_metric_comparison.py) holds the library's S_palm of the
    reference sweep and of the four-bar (within three of the finest cells: knife-edge cells may
    flip between machines), and its rank correlations follow from its areas."""
    from scipy.stats import spearmanr

    doc = json.loads(stored_path("palm_metric.json").read_text())
    cell = (2.3005 / 80) * (1 / 40) / 16
    by = {e["name"]: e for e in doc["sweeps"]}
    for name, g in (("reference", None), ("four-bar", FOUR_BAR)):
        e = by[name]
        S = pm.area_grid_palm(_plane(g, e["mu"], e["r_obj"]), np.array(e["K"]) / e["Ta"])
        np.testing.assert_allclose(S, e["S_palm"], rtol=0, atol=3 * cell)
        assert e["spearman"] == pytest.approx(spearmanr(e["S_palm"], e["S_sim"]).statistic, abs=1e-12)


@pytest.mark.parametrize("g, K, codes", [
    (TABLE1, 6.0, (pm.PALM_GRASP, pm.LIFTED, pm.RELEASED)),
    (FOUR_BAR, 1.0, (pm.PALM_GRASP,)), (FOUR_BAR, 0.3, (pm.LIFTED, pm.RELEASED))], ids=["paper", "four-bar", "four-bar soft"])
def test_live_closings_end_as_the_motion_says(g, K, codes):
    """MuJoCo closings (the area campaign's settings) from a state deep inside each of the
    motion's main regions: it lands and rests on the palm, it lifts the object into a pinch,
    the spring releases the distal contact.  A state is deep inside when its four neighbours
    on the 48 x 48 grid share its outcome (the middle such state in raster order)."""
    from markers import MUJOCO_MISSING

    if MUJOCO_MISSING:
        pytest.skip(MUJOCO_MISSING)
    from springgrasp.sim.area import sim_label
    from springgrasp.sim.area_campaign import STUDY_PARAMS
    from springgrasp.sim.run import simulate

    plane = _plane(g)
    T, P, _ = plane.grid(48, 48)
    o = pm.palm_outcomes(plane, T, P, K)
    pad = np.pad(o, 1, constant_values=-1)
    deep = np.ones(o.shape, bool)
    for a, b in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        deep &= pad[1 + a:1 + a + 48, 1 + b:1 + b + 48] == o
    lim = theta2_limits(g)
    for code in codes:
        cells = np.argwhere(deep & (o == code))
        i, j = cells[len(cells) // 2]
        res = simulate(float(T[i, j]), float(P[i, j]), g, K, params=STUDY_PARAMS)
        got = sim_label(res.outcome, res.theta2, lim, "free", res.p2 / g.L2)
        assert got == (1 if code == pm.PALM_GRASP else 0), (pm.PALM_OUTCOME_NAMES[code], res.outcome, res.y_obj)
        if code == pm.PALM_GRASP:
            assert res.y_obj == pytest.approx(plane.r_obj, abs=1e-2)  # on the palm
        if code == pm.LIFTED:
            assert res.outcome == "2-point" and res.y_obj > plane.r_obj + 0.1  # a pinch above the palm


@pytest.mark.parametrize("g", [TABLE1, FOUR_BAR, TendonFinger(0.3, 0.15), FingerGeometry(branch=-1),
                               FingerGeometry(psi_deg=60.0)], ids=["paper", "four-bar", "tendon", "branch", "psi60"])
def test_joint_stops_are_the_simulation_s(g):
    """The model's copy of the simulated gripper's distal stops and linkage test (the model
    imports nothing from sim) is the simulation's own."""
    from springgrasp.sim.finger_models import has_linkage

    assert pm._joint_stops(g) == theta2_limits(g)
    assert pm._has_linkage(g) == has_linkage(g)

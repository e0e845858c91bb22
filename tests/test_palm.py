"""The 3-point grasp on the palm (springgrasp.palm): an independent statics, invariants,
the stored palm-start simulations and bad input."""
from __future__ import annotations

import json
import math
from collections import defaultdict

import numpy as np
import pytest
from scipy.optimize import brentq

import springgrasp as sg
from springgrasp._stored import stored_path
from springgrasp.errors import InvalidParameterError
from springgrasp.palm import TIP, palm_grasps, palm_k_interval, palm_window_measure, setup_arg

FINGERS = {"paper": sg.TABLE1, "four-bar": sg.FourBarFinger(), "tendon": sg.TendonFinger(r1=0.3, r2=0.15)}


# --------------------------------------------------------------------------- independent statics
def _torques_by_virtual_work(finger, t1: float, t2: float, K: float, Ta: float, h: float = 1e-6):
    """T_j = -dV/dtheta_j with V = -Ta q1 + K/2 dgamma^2, by central differences of the input
    coordinate q1 and the spring deflection (no torque code of the library is used)."""
    if isinstance(finger, sg.TendonFinger):
        def q(a, b):
            return a + finger.r2 / finger.r1 * b, b - math.radians(finger.theta2_rest_deg)
    elif isinstance(finger, sg.FourBarFinger):
        geo = sg.FingerGeometry(L0=finger.L0, L1=finger.L1, L2=finger.L2, a=finger.a, b=finger.b, c=finger.c,
                                d=0.0, psi_deg=finger.psi_deg, branch=finger.branch, psi_sign=finger.psi_sign)

        def q(a, b):
            pose = sg.solve_linkage(a, b, geo)
            return float(pose.phi1), b - math.radians(finger.theta2_rest_deg)
    else:
        def q(a, b):
            pose = sg.solve_linkage(a, b, finger)
            return float(pose.phi1), float(pose.gamma) - finger.gamma0

    def V(a, b):
        q1, dg = q(a, b)
        return -Ta * q1 + 0.5 * K * dg * dg

    T1 = -(V(t1 + h, t2) - V(t1 - h, t2)) / (2 * h)
    T2 = -(V(t1, t2 + h) - V(t1, t2 - h)) / (2 * h)
    return T1, T2


def _palm_pose(g, t2: float, r: float):
    """theta1 at which the distal line touches the object resting on the palm, by a root search on
    the signed distance of the centre (0, r) from the distal line (the far-side branch)."""
    def gap(t1):
        o2 = np.array([g.L0 + g.L1 * math.cos(t1), g.L1 * math.sin(t1)])
        phi = t1 + t2
        n = np.array([-math.sin(phi), math.cos(phi)])
        return float(np.dot(np.array([0.0, r]) - o2, n)) - r
    ts = np.linspace(-0.5, math.pi, 2001)
    vals = [gap(t) for t in ts]
    roots = [brentq(gap, a, b, xtol=1e-14) for a, b, va, vb in zip(ts[:-1], ts[1:], vals[:-1], vals[1:]) if va * vb < 0]
    return roots


def _forces_by_balance(g, t1, t2, r, T1, T2):
    """Solve the finger's moments about O2 and O1 and the object's y balance for (fn, ft, F_palm)."""
    o1 = np.array([g.L0, 0.0])
    o2 = o1 + g.L1 * np.array([math.cos(t1), math.sin(t1)])
    phi = t1 + t2
    t = np.array([math.cos(phi), math.sin(phi)])
    n = np.array([-math.sin(phi), math.cos(phi)])
    P = np.array([0.0, r]) - r * n
    cross = lambda u, v: u[0] * v[1] - u[1] * v[0]  # noqa: E731
    # T_j = (P - O_j) x f,  f = fn n + ft t ;  2 f_y + F_palm = 0
    A = np.array([[cross(P - o2, n), cross(P - o2, t), 0.0],
                  [cross(P - o1, n), cross(P - o1, t), 0.0],
                  [2 * n[1], 2 * t[1], 1.0]])
    fn, ft, Fp = np.linalg.solve(A, [T2, T1, 0.0])
    return fn, ft, Fp, float(np.dot(P - o2, t))


@pytest.mark.parametrize("name,K", [("paper", 4.0), ("paper", 8.0), ("four-bar", 0.8), ("tendon", 0.05)])
def test_statics_equal_an_independent_force_balance(name, K):
    finger = FINGERS[name]
    g = sg.load_geometry(finger)
    w = palm_grasps(finger, K=K, Ta=1.3, mu=0.5, r_obj=1.5, n=401)
    idx = np.flatnonzero(np.isfinite(w.fn))
    assert idx.size > 20
    for i in idx[:: max(1, idx.size // 9)]:
        t2 = float(w.theta2[i])
        roots = _palm_pose(g, t2, 1.5)
        t1 = min(roots, key=lambda x: abs(x - w.theta1[i]))
        assert t1 == pytest.approx(float(w.theta1[i]), abs=1e-9)
        T1, T2 = _torques_by_virtual_work(finger, t1, t2, K, 1.3)
        fn, ft, Fp, p2 = _forces_by_balance(g, t1, t2, 1.5, T1, T2)
        assert p2 == pytest.approx(float(w.p2[i]), abs=1e-9)
        scale = abs(fn) + abs(ft) + 1e-3
        assert float(w.fn[i]) == pytest.approx(fn, abs=1e-6 * scale)
        assert float(w.ft[i]) == pytest.approx(ft, abs=1e-6 * scale)
        assert float(w.F_palm[i]) == pytest.approx(Fp, abs=1e-6 * scale)


# --------------------------------------------------------------------------- invariants
def test_more_friction_never_shrinks_the_window():
    Ks = np.array([2.6, 3.0, 5.0, 8.0])
    prev = None
    for mu in (0.2, 0.3, 0.5, 0.8):
        ok = np.array([palm_grasps(None, K=K, mu=mu, n=501).ok for K in Ks])
        if prev is not None:
            assert np.all(ok[prev])  # every grasp at less friction is still one
        prev = ok


def test_frictionless_window_is_at_most_isolated_points():
    # with mu = 0 the band is the single value lam = 0, met only where the curve crosses it
    for K in (1.0, 3.0, 6.0):
        assert palm_grasps(None, K=K, mu=0.0, n=2001).measure <= 2 * math.pi / 2001 + 1e-15


def test_only_k_over_ta_matters_and_forces_scale_with_ta():
    a = palm_grasps(sg.FourBarFinger(), K=0.8, Ta=1.0)
    b = palm_grasps(sg.FourBarFinger(), K=2.4, Ta=3.0)
    assert a.intervals == b.intervals
    ok = np.isfinite(a.fn)
    np.testing.assert_allclose(b.fn[ok], 3.0 * a.fn[ok], rtol=1e-12)
    np.testing.assert_allclose(b.F_palm[ok], 3.0 * a.F_palm[ok], rtol=1e-12, atol=1e-14)


def test_every_grasp_of_the_window_meets_its_conditions():
    w = palm_grasps(None, K=5.0)
    assert w.measure > 0 and not w.reason
    ok = w.ok
    assert np.all(w.fn[ok] > 0)
    assert np.all(np.abs(w.ft[ok]) <= w.mu * w.fn[ok] * (1 + 1e-12))
    assert np.all(w.F_palm[ok] >= 0)
    assert np.all((w.p2[ok] > 0) & (w.p2[ok] < TIP * 2.0))
    assert np.all(w.lam[ok] <= w.lam_max[ok] + 1e-12)
    assert w.measure == pytest.approx(sum(b - a for a, b in w.intervals))


@pytest.mark.parametrize("name", ["paper", "four-bar", "tendon"])
def test_k_interval_agrees_with_the_measure(name):
    finger = FINGERS[name]
    ivs = palm_k_interval(finger)
    Ks = np.linspace(0.0, 25.0, 501)
    meas = palm_window_measure(finger, Ks)
    inside = np.zeros(Ks.shape, bool)
    for a, b in ivs:
        inside |= (Ks >= a) & (Ks <= b)
    # away from the interval ends (one K step) the two computations agree
    near = np.zeros(Ks.shape, bool)
    for a, b in ivs:
        near |= (np.abs(Ks - a) < 0.06) | (np.abs(Ks - b) < 0.06)
    assert np.array_equal(inside[~near], (meas > 0)[~near])


def test_the_paper_friction_sign_admits_no_palm_grasp():
    # Eq. 17 puts lam = +mu; on the palm curve phi lies between 90 deg + atan(mu / ...) and 116.6 deg,
    # so a state with lam = +mu would need the palm to pull (P3): the window never holds lam = +mu
    for K in (3.0, 5.0, 8.0):
        w = palm_grasps(None, K=K)
        ok = np.isfinite(w.lam)
        phi = w.theta1[ok] + w.theta2[ok]
        assert np.all(np.cos(phi) + w.mu * np.sin(phi) > 0)


# --------------------------------------------------------------------------- the stored simulations
def _palm_start_records():
    recs = [json.loads(line) for line in stored_path("sim_conditions_setups.jsonl").read_text().splitlines()[1:]]
    by_k = defaultdict(list)
    for r in recs:
        setup, mu, ta, k, variant, _ = r["key"].split("|")
        if setup == "palm" and variant == "base" and mu == "mu=0.5" and ta == "Ta=1.0":
            by_k[float(k[2:])].append(r)
    return by_k


def test_simulated_palm_grasps_end_inside_the_window():
    """Closings of the paper's finger started on the palm (MuJoCo, stored): every one that ends in a
    3-point grasp on a face of the distal phalanx (p2 < 0.99 L2) ends inside the window +- 1 deg; where
    the window is empty, none does."""
    by_k = _palm_start_records()
    assert len(by_k) >= 10
    tol = math.radians(1.0)
    n_face = 0
    for K, recs in by_k.items():
        w = palm_grasps(None, K=K)
        face = [r for r in recs if r["o"] == "3-point" and r["p2"] is not None and r["p2"] < TIP * 2.0]
        n_face += len(face)
        if w.empty:
            assert not face, K
        for r in face:
            assert abs(r["y"] - 1.5) < 1e-3  # on the palm
            assert any(a - tol <= r["t2"] <= b + tol for a, b in w.intervals), (K, r["t2"])
    assert n_face > 200


def test_the_window_opens_where_the_simulation_starts_to_grasp():
    """The stored palm-start closings grasp first at K = 3 (none at K <= 2.5); the window's K interval
    must open between them (the simulated onset from the plane, 2.60-2.65, is the book's)."""
    by_k = _palm_start_records()
    grasping = sorted(K for K, recs in by_k.items() if any(r["o"] == "3-point" for r in recs))
    dry = sorted(K for K, recs in by_k.items() if all(r["o"] != "3-point" for r in recs))
    (lo, hi), = palm_k_interval(None)
    assert max(K for K in dry if K < grasping[0]) < lo <= grasping[0]


# --------------------------------------------------------------------------- bad input and empty windows
def test_bad_setup_names_it():
    with pytest.raises(InvalidParameterError, match="setup"):
        setup_arg("table")
    assert setup_arg("palm") == "palm"


@pytest.mark.parametrize("kw,name", [({"K": -1.0}, "K"), ({"Ta": 0.0}, "Ta"), ({"mu": -0.1}, "mu"),
                                     ({"r_obj": 0.0}, "r_obj"), ({"K": float("nan")}, "K"), ({"mu": "x"}, "mu"),
                                     ({"n": 3}, "n"), ({"Ta": True}, "Ta")])
def test_bad_numbers_name_the_parameter(kw, name):
    with pytest.raises(InvalidParameterError, match=name):
        palm_grasps(None, **kw)


def test_an_object_that_cannot_rest_against_the_distal_phalanx_is_a_result():
    w = palm_grasps(None, K=3.0, r_obj=50.0)
    assert w.empty and w.measure == 0.0 and w.reason
    assert palm_k_interval(None, r_obj=50.0) == ()


def test_empty_window_says_why():
    w = palm_grasps(sg.FourBarFinger(), K=0.4)
    assert w.empty and "palm to pull" in w.reason
    assert "friction" in palm_grasps(None, K=1.0).reason


# --------------------------------------------------------------------------- k_ranges(setup=...)
def test_k_ranges_fixed_is_the_paper_default():
    a, b = sg.k_ranges(None), sg.k_ranges(None, setup="fixed")
    for gt in a:
        np.testing.assert_array_equal(a[gt].K_min, b[gt].K_min)
        np.testing.assert_array_equal(a[gt].K_max, b[gt].K_max)


@pytest.mark.parametrize("name", ["paper", "four-bar"])
def test_k_ranges_palm_is_the_hull_of_the_palm_interval(name):
    finger = FINGERS[name]
    kr = sg.k_ranges(finger, Ta=2.0, setup="palm")["3-point"]
    ivs = palm_k_interval(finger, Ta=2.0)
    assert bool(kr.feasible) and float(kr.K_min) == ivs[0][0] and float(kr.K_max) == ivs[-1][1]
    # at each limiting pose R = T2 / T1 of the transmission at that K
    for b, K in (("R_min", kr.K_at_R_min), ("R_max", kr.K_at_R_max)):
        p = kr.poses[b]
        m11, m12, m21, m22, dg, _ = sg.equilibrium.transmission_torques(float(p["theta1"]), float(p["theta2"]), finger)
        T1, T2 = 2.0 * m11 + m12 * float(K) * dg, 2.0 * m21 + m22 * float(K) * dg
        assert float(kr.__getattribute__(b)) == pytest.approx(float(T2 / T1), rel=1e-12)
    assert float(kr.R_min) <= float(kr.R_max)
    for gt in ("2-point", "4-point", "5-point"):
        other = sg.k_ranges(finger, setup="palm")[gt]
        assert not bool(other.feasible) and "not derived" in str(other.reason)


def test_k_ranges_palm_broadcasts_and_says_why():
    kr = sg.k_ranges(None, mu=[0.3, 0.5], r_obj=[[1.2], [50.0]], setup="palm")["3-point"]
    assert kr.K_min.shape == (2, 2)
    assert kr.feasible.tolist() == [[True, True], [False, False]]
    assert "palm" in str(kr.reason[1, 0]) and str(kr.reason[0, 0]) == ""
    tendon = sg.k_ranges(FINGERS["tendon"], setup="palm")["3-point"]
    assert not bool(tendon.feasible) and "no K >= 0" in str(tendon.reason)
    with pytest.raises(InvalidParameterError, match="setup"):
        sg.k_ranges(None, setup="held")

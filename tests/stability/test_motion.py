"""springgrasp.stability.motion: the direction of motion (virtual work), the outcome of a state, the
one walker of the Coulomb-aware motion and its options, against the stored baseline."""
from __future__ import annotations

import ast
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, strategies as st

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.equilibrium import equilibrium_curve, equilibrium_residual, trajectory
from springgrasp.kinematics import j2_entries, solve_linkage
from springgrasp.sim.analytic import coulomb_outcomes
from springgrasp.sim.area import adaptive_area, coulomb_labeler, plane_grid
from springgrasp.sim.model import theta2_limits
from springgrasp.stability import (
    BASE, LIMIT_LOW, OUTSIDE, STABLE, TIP, GraspPlane, in_stability_region, stability_area,
)
from springgrasp.statics import contact_forces, joint_torques, spring_torque


N = 60  # grid cells per side; the metric's lattice has 4 N steps


def _rest(outcomes):
    return np.isin(outcomes, ["stable", "stuck"])


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
@pytest.mark.parametrize("K", [2.5, 6.0, 15.0])
def test_coulomb_outcomes_are_the_metric_motion(grasp_type, K):
    """On the metric's grid the states that end at rest are counted exactly as
    stability_area(..., metric="coulomb") counts them."""
    plane = GraspPlane(None, grasp_type, 0.5, 1.5)
    T, P, cell = plane.grid(N)
    inD = plane.in_domain(T, P, P * P + 3.0 * P * np.cos(T), 1e-12 * (1.5**2 + 2.0**2))
    o = coulomb_outcomes(T, P, None, grasp_type, K, n_steps=4 * N)
    S = float(stability_area(None, grasp_type, K, method="grid", metric="coulomb", n_theta=N))
    assert np.count_nonzero(_rest(o) & inD) * cell == S > 0


@pytest.mark.parametrize("K", [6.0, 15.0])
def test_adaptive_curve_without_refinement_is_the_metric(K):
    """The adaptive area of the comparison's labeler (no refinement, no
    feasibility) counts the same cells as the metric."""
    res = adaptive_area(plane_grid(n_theta=N, n_p=N), coulomb_labeler(None, "3-point", K, n_steps=4 * N), levels=0)
    S = float(stability_area(None, "3-point", K, method="grid", metric="coulomb", n_theta=N))
    cell = plane_grid(n_theta=N, n_p=N).cell_area(0)
    assert round(res.area["3-point"] / cell) == round(S / cell) > 0


@pytest.mark.parametrize("K", [2.0, 6.0, 15.0])
def test_tip_rule_and_range_options(K):
    """``tip="eject"`` ends at the tip every walk that ``"sign"`` may call stable
    there and changes nothing else."""
    plane = plane_grid(n_theta=48, n_p=48)
    T = np.array([[plane.centre(0, i, j)[0] for j in range(48)] for i in range(48)])
    P = np.array([[plane.centre(0, i, j)[1] for j in range(48)] for i in range(48)])
    sign = coulomb_outcomes(T, P, None, "3-point", K)
    eject = coulomb_outcomes(T, P, None, "3-point", K, tip="eject")
    d = sign != eject
    assert np.all((sign[d] == "stable") & (eject[d] == "tip"))


def test_joint_limit_range():
    """With the simulated finger's joint limits as the lattice, states beyond
    the plane's theta_top are walked instead of being outside."""
    lo, hi = theta2_limits()
    t = np.array([2.4, 2.4])
    p = np.array([1.9, 1.95])
    assert np.all(coulomb_outcomes(t, p, None, "3-point", 6.0) == "outside")
    assert np.all(coulomb_outcomes(t, p, None, "3-point", 6.0, theta2_range=(lo, hi)) != "outside")


def test_option_validation():
    with pytest.raises(InvalidParameterError) as exc:
        coulomb_outcomes(1.0, 1.0, None, "3-point", 2.0, tip="bounce")
    assert exc.value.parameter == "tip"
    with pytest.raises(InvalidParameterError) as exc:
        coulomb_outcomes(1.0, 1.0, None, "3-point", 2.0, theta2_range=(1.0, 1.0))
    assert exc.value.parameter == "theta2_range"


def test_one_outcome_vocabulary():
    """Codes, names, the book's table and the comparison categories agree."""
    from pathlib import Path

    from springgrasp.sim.outcome_map import CATEGORY_OF_OUTCOME
    from springgrasp.stability import MOTION_OUTCOMES, OUTCOME_MEANINGS, OUTCOME_NAMES, outcome_names

    assert set(OUTCOME_NAMES) == set(OUTCOME_MEANINGS) == set(range(len(OUTCOME_NAMES)))
    assert set(OUTCOME_NAMES.values()) == set(MOTION_OUTCOMES) - {"stall"}
    assert set(CATEGORY_OF_OUTCOME) == set(MOTION_OUTCOMES) - {"singular", "stall", "outside"}
    assert list(outcome_names(np.array([0, 6]))) == [OUTCOME_NAMES[0], OUTCOME_NAMES[6]]
    table = (Path(__file__).resolve().parents[2] / "book" / "nomenclature.md").read_text(encoding="utf-8")
    for name in MOTION_OUTCOMES:
        assert f"| `{name}` |" in table, name
    plane = plane_grid(n_theta=12, n_p=12)
    T = np.array([[plane.centre(0, i, j)[0] for j in range(12)] for i in range(12)])
    P = np.array([[plane.centre(0, i, j)[1] for j in range(12)] for i in range(12)])
    for gt in ("3-point", "4-point"):
        assert set(np.unique(coulomb_outcomes(T, P, None, gt, 6.0))) <= set(MOTION_OUTCOMES)


@pytest.mark.parametrize("grasp_type", ["3-point", "4-point"])
def test_fast_walk_ends_every_state_as_the_stepping_walk(grasp_type):
    """motion._walk_fast (sparse tables, all K at once) against motion.walk
    (lattice point by lattice point), states inside and outside D, both
    trajectories, both metrics, both tip rules."""
    from springgrasp.equilibrium import _trajectory_invariant
    from springgrasp.geometry import TABLE1
    from springgrasp.stability import motion
    from springgrasp.stability.plane import PlaneSetup

    plane = PlaneSetup._trusted(TABLE1, grasp_type, 0.5, 1.5)
    T, P, _ = plane._grid(40, 40)
    t, p = T.ravel(), P.ravel()
    ks = np.array([2.0, 6.0, 15.0])
    lat = motion.coulomb_lattice(plane, ks, n_steps=240)
    cc, co = motion._signed_planes(plane)
    c0, o0 = cc.coefficients(t), co.coefficients(t)
    n = 0
    for traj, r in (("cylinder", plane.r_obj), ("fixed_point", 0.0)):
        for metric in ("coulomb", "paper"):
            rows, Cs, sgs, ts = [], [], [], []
            for i, k in enumerate(ks):
                Qc = (c0.A0 + c0.A1 * k) * p - (c0.B0 + c0.B1 * k)
                Qo = (o0.A0 + o0.A1 * k) * p - (o0.B0 + o0.B1 * k)
                sg = np.where(Qc > 0, 1.0, np.where(Qo < 0, -1.0, 0.0)) if metric == "coulomb" else np.sign(Qc)
                m = np.isfinite(Qc) & np.isfinite(Qo) & (sg != 0)
                rows.append(np.full(m.sum(), i))
                Cs.append(_trajectory_invariant(t[m], p[m], plane.L1, r))
                sgs.append(sg[m])
                ts.append(t[m])
            row, C, sg, th = (np.concatenate(x) for x in (rows, Cs, sgs, ts))
            for tip in ("sign", "eject"):
                a, _ = motion.walk(lat, plane.L1, plane.L2, row, th, C, sg, r_obj=r, release=True, metric=metric, tip=tip)
                b = motion._walk_fast(lat, plane.L1, plane.L2, row, th, C, sg, r_obj=r, metric=metric, tip=tip)
                assert np.array_equal(a, b), (traj, metric, tip, int(np.sum(a != b)))
                n += a.size
    assert n > 10_000


@pytest.fixture(scope="module")
def planes():
    return {m: GraspPlane(None, m) for m in ("3-point", "4-point", "5-point")}


# --------------------------------------------------------------------------- mechanics of the motion
@given(st.floats(0.3, 2.0), st.floats(0.2, 1.8), st.floats(0.2, 1.3), st.floats(0.0, 4.0))
def test_direction_from_virtual_work(theta2, p2, theta1, K):
    """With the contact point fixed in space, the joint torques do the work
    p1 F1 d(theta1) on the self-adaptive motion (mu = 0: the normal force does
    none), and p2 decreases when theta1 grows: F1 > 0 closes the proximal
    phalanx and moves the state to smaller p2 (and theta2, for C > 0)."""
    g = TABLE1
    L1 = g.L1
    P = L1 * np.exp(1j * theta1) + p2 * np.exp(1j * (theta1 + theta2))

    def moved(d):
        t1 = theta1 + d
        v = P - L1 * np.exp(1j * t1)
        return t1, float(np.angle(v) - t1), float(abs(v))

    h = 1e-6
    t1p, t2p, p2p = moved(h)
    t1m, t2m, p2m = moved(-h)
    dth2 = (t2p - t2m) / (2 * h)
    dp2 = (p2p - p2m) / (2 * h)
    assert dp2 < 0
    if p2 * p2 + 2 * L1 * p2 * math.cos(theta2) > 0:
        assert dth2 < 0
    pose = solve_linkage(theta1, theta2, g)
    X1, Y1, X2, Y2 = j2_entries(pose, g)
    if max(abs(X1), abs(Y1), abs(X2), abs(Y2)) > 1e3:
        return
    Tk = spring_torque(K, pose.gamma, g)
    T1, T2 = joint_torques(1.0, Tk, X1, Y1, X2, Y2)
    p1 = 0.7
    F1, _ = contact_forces(1.0, Tk, p1, p2, theta2, 0.0, X1, Y1, X2, Y2, g)
    work = T1 * 1.0 + T2 * dth2  # per unit d(theta1)
    assert work == pytest.approx(p1 * F1, rel=1e-5, abs=1e-7)
    Q = equilibrium_residual(theta2, p2, None, "3-point", K=K, Ta=1.0, mu=0.0)
    assert np.sign(Q) == np.sign(F1) or abs(F1) < 1e-9


def test_classify_outcomes(planes):
    plane = planes["3-point"]
    K = 2.0
    reg = plane.region(K)
    # a state on the equilibrium curve stays there
    t = 1.8
    e = float(equilibrium_curve(t, K=K))
    out, fin = plane.classify(t, e, K)
    assert out == STABLE and fin == pytest.approx(t)
    # states just above / below the curve converge onto it
    for dp in (+0.05, -0.05):
        out, fin = plane.classify(t, e + dp, K)
        assert out == STABLE
        pe = float(trajectory(fin, float(e + dp) ** 2 + 2 * TABLE1.L1 * (e + dp) * math.cos(t)))
        assert abs(float(equilibrium_residual(fin, pe, K=K))) < 1e-2
    # high on the left: F1 > 0, the finger straightens to the joint limit
    out, fin = plane.classify(0.5, 1.5, K)
    assert out == LIMIT_LOW and fin == pytest.approx(0.0)
    # just above the bounding trajectory C*, left of the region: with this soft spring the
    # distal joint opens to its lower limit (no state of this plane reaches the tip at K = 2)
    t3 = reg.theta_i2 + 0.3 * (reg.theta_i3 - reg.theta_i2)
    out, fin = plane.classify(t3, float(trajectory(t3, reg.C_star)) + 0.02, K)
    assert out == LIMIT_LOW and fin == pytest.approx(0.0)
    # C < 0 is outside the plane
    out, _ = plane.classify(2.2, 0.3, K)
    assert out == OUTSIDE


def test_stiff_spring_slides_off_the_tip(planes):
    """With a stiff spring (K = 10 N m/rad) the same kind of start, just above the bounding
    trajectory C* left of the region, closes the distal joint until the contact leaves the tip."""
    plane = planes["3-point"]
    K = 10.0
    reg = plane.region(K)
    t3 = reg.theta_i2 + 0.3 * (reg.theta_i3 - reg.theta_i2)
    for dp in (0.02, 0.05, 0.1):
        out, fin = plane.classify(t3, float(trajectory(t3, reg.C_star)) + dp, K)
        assert out == TIP and fin > t3


def test_c_zero_boundary():
    """On the C = 0 trajectory (the plane's edge, p1 = 0) above the curve: with a stiff spring
    (K = 10 N m/rad) every state is stable; with a soft one (K = 0.5) the outcome alternates
    between reaching the joint O2 and stable from one theta2 to the next (the edge runs along the
    lattice), a knife edge, so only the two are asserted there."""
    plane = GraspPlane(None, "3-point", 0.0)
    ts = np.linspace(1.6, 2.3, 8)
    p = -2 * TABLE1.L1 * np.cos(ts)
    out, _ = plane.classify(ts, p, 10.0)
    assert (out == STABLE).all()
    out, _ = plane.classify(ts, p, 0.5)
    assert set(out.tolist()) == {BASE, STABLE}


def test_in_region_matches_classification(planes):
    rng = np.random.default_rng(3)
    for grasp_type, K in (("3-point", 2.0), ("4-point", 3.0)):
        plane = planes[grasp_type]
        t = rng.uniform(0, plane.theta_top, 3000)
        p = rng.uniform(0, TABLE1.L2, 3000)
        a = plane.in_region(t, p, K)
        out, _ = plane.classify(t, p, K, n_steps=4000)
        b = out == STABLE
        assert np.mean(a == b) > 0.995
        assert a.any() and (~a).any()
    assert in_stability_region(1.8, 0.9, None, "3-point", 2.0).dtype == bool


# --------------------------------------------------------------------------- layout
PKG = Path(__file__).resolve().parents[2] / "src" / "springgrasp" / "stability"


def _imports(path: Path, top_level_only: bool) -> set[str]:
    tree = ast.parse(path.read_text())
    nodes = tree.body if top_level_only else list(ast.walk(tree))
    out: set[str] = set()
    for node in nodes:
        if isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:  # relative: resolve inside springgrasp.stability
                base = ["springgrasp", "stability"][: 3 - node.level] if node.level <= 2 else []
                mod = ".".join(base + ([mod] if mod else []))
                if not node.module:
                    out.update(f"{mod}.{a.name}" for a in node.names)
                    continue
            out.add(mod)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_method_a_does_not_follow_the_motion():
    assert "springgrasp.stability.motion" not in _imports(PKG / "boundary.py", top_level_only=False)


# --------------------------------------------------------------------------- same answers as before
# tests/data/golden_baseline.json holds what the library gave before the stability engine was
# vectorised (benchmarks/make_golden.py, from the git revision it names).  Every comparison has a
# tolerance measured here: the spread of the current code's own answer when its input is moved by
# 4 ulp, times 10, on top of a floor (1e-12 rad for areas, the agreement the old and the new code
# had on the machine that stored the values).  An answer that changes by more is a change of the
# model or the code; a difference between CPUs at the ulp level is not.
GOLDEN = json.loads((Path(__file__).resolve().parents[1] / "data" / "golden_baseline.json").read_text())


_IN = GOLDEN["inputs"]


ULP4 = 4 * np.finfo(float).eps


def _golden(values):
    return np.array([np.nan if v is None else v for v in values], dtype=float)


@pytest.mark.parametrize("key", list(GOLDEN["motion"]))
def test_motion_equals_baseline(key):
    """Outcomes of the motion and where it ends (to 1e-9 rad; the lattice step is 1e-3 rad)
    equal the stored ones at the 1000 random states, none of which changes its outcome when
    moved by 4 ulp (asserted).  The last 30 states lie on C = 0 (the lower edge of D), where a
    4-ulp move can decide the outcome: there the stored outcome must be one of those the moved
    states give (a knife edge, reported, not pinned)."""
    grasp_type, mu, K = key.split("|")
    K = float(K)
    pn = GraspPlane(None, grasp_type, float(mu))
    t, p = np.array(_IN["motion_theta2"]), np.array(_IN["motion_p2"])
    gold = GOLDEN["motion"][key]
    o_old = np.array([int(c) for c in gold["outcome"]])
    f_old = _golden(gold["theta2_final"])
    o, f = pn.classify(t, p, K)
    same = lambda a, b: (np.isnan(a) & np.isnan(b)) | (np.abs(a - b) <= 1e-9)  # noqa: E731
    edge = np.zeros(t.shape, dtype=bool)
    seen = [o]
    for s in (1 + ULP4, 1 - ULP4):
        for tt, pp in ((t * s, p), (t, p * s)):
            oo, ff = pn.classify(tt, pp, K)
            edge |= (oo != o) | ~same(ff, f)
            seen.append(oo)
    rand = np.arange(t.size) < 1000
    assert not edge[rand].any()
    np.testing.assert_array_equal(o[rand], o_old[rand])
    assert np.all(same(f, f_old)[rand])
    c0 = ~rand
    assert np.all(same(f, f_old)[c0 & ~edge]) and np.all((o == o_old)[c0 & ~edge])
    assert np.all(np.any(np.stack(seen)[:, c0] == o_old[c0], axis=0))
    assert float(pn.area_grid(K, n_theta=60)) == pytest.approx(gold["area_grid_60"], abs=1e-12)


def test_range_search_walk_equals_stepping_walk():
    """The paper's walk by sparse-table search gives the outcomes of stepping
    through the lattice point by point (the general walker)."""
    from springgrasp.stability import motion

    for grasp_type, mu, K in (("3-point", 0.5, 2.5), ("4-point", 0.5, 2.76), ("3-point", -0.2, 5.6)):
        plane = GraspPlane(None, grasp_type, mu)
        rng = np.random.default_rng(11)
        t, p = rng.uniform(0.0, plane.theta_top, 5000), rng.uniform(0.0, 2.0, 5000)
        idx, C, Q0 = motion._start(plane, t, p, np.array([K]))
        act = np.isfinite(Q0[0]) & (Q0[0] != 0)
        st = idx[act]
        lat = motion._lattice(plane, np.array([K]), 800)
        row = np.zeros(st.size, np.intp)
        a = motion.walk(lat, plane.L1, plane.L2, row, t[st], C[st], np.sign(Q0[0, act]))
        b = motion._walk_paper(lat, plane.L1, plane.L2, row, t[st], C[st], np.sign(Q0[0, act]))
        np.testing.assert_array_equal(a[0], b[0])
        np.testing.assert_allclose(a[1], b[1], rtol=0, atol=1e-12)


def test_coulomb_metric_without_friction_on_a_thin_cylinder_is_the_paper_metric():
    from springgrasp.stability import stability_area

    for K in (1.0, 2.5):
        paper = stability_area(None, "3-point", K, mu=0.0, method="grid", n_theta=80)
        coulomb = stability_area(None, "3-point", K, mu=0.0, r_obj=1e-9, method="grid", metric="coulomb", n_theta=80)
        assert float(coulomb) == pytest.approx(float(paper), abs=2 * (2.3 / 80) * (1 / 80))
    # with friction the static-friction band holds states at rest: a different, larger region near the optimum
    a = stability_area(None, "3-point", 3.0, method="grid", metric="coulomb", n_theta=80)
    b = stability_area(None, "3-point", 3.0, method="grid", n_theta=80)
    assert float(a) > float(b)
    from springgrasp import InvalidParameterError

    with pytest.raises(InvalidParameterError) as ei:
        stability_area(None, "3-point", 1.0, metric="coulomb")
    assert ei.value.parameter == "metric"
    with pytest.raises(InvalidParameterError) as ei:
        stability_area(None, "5-point", 1.0, method="grid", metric="coulomb")
    assert ei.value.parameter == "grasp_type"

"""One walker for the Coulomb-aware motion: the metric (springgrasp.stability,
method b, metric="coulomb") and the analytic curves of the simulated-area
comparison (springgrasp.sim.analytic.coulomb_outcomes) end every state alike."""
from __future__ import annotations

import numpy as np
import pytest

from springgrasp import InvalidParameterError
from springgrasp.sim.model import theta2_limits
from springgrasp.sim.analytic import coulomb_outcomes
from springgrasp.sim.area import adaptive_area, coulomb_labeler, plane_grid
from springgrasp.stability import GraspPlane, stability_area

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
    table = (Path(__file__).resolve().parent.parent / "book" / "nomenclature.md").read_text(encoding="utf-8")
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

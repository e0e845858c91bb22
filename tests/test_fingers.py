"""Fingers other than the paper's: checks that need no convention.

* the four-bar finger's transmission ratio is Birglen's ``R_B = 1 - L1 / s``
  (instantaneous centre of the four-bar), and with a negligible spring and no
  friction its 3-point equilibrium is ``p2 = (s - L1) cos theta2``;
* the tendon finger's 3-point equilibrium with a negligible spring is
  ``p2 = L1 G r2 / (r1 - r2)``;
* every kind against :class:`~springgrasp.fingers.NumericFinger` (central
  differences of an input coordinate solved here, independently of the library);
* virtual work: the joint torques are the derivatives of the work of the motor
  and of the spring, for the paper's, the four-bar and the tendon finger;
* the paper's finger gives exactly the numbers of the revision before fingers
  (``tests/data/golden_cli_paper.json``).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import springgrasp as sg
from springgrasp import FourBarFinger, NumericFinger, TendonFinger
from springgrasp.cli import main
from springgrasp.design import design
from springgrasp.equilibrium import equilibrium_curve, transmission_torques
from springgrasp.errors import InvalidParameterError
from springgrasp.geometry import load_geometry
from springgrasp.kinematics import solve_linkage, wrap_angle
from springgrasp.stability import stability_area
from springgrasp.statics import finger_statics, stiffness_for_ratio, stiffness_for_transmission
from springgrasp.stiffness import k_ranges

TH2 = np.radians(np.linspace(5.0, 150.0, 59))
TENDON = TendonFinger(0.3, 0.15)


# --------------------------------------------------------------------------- an independent loop closure
def dyad_phi1(g, t1, t2):
    """``phi1`` of link a (pivot at ``d e^{i alpha}``) for the loop of Eq. (4) at the pose, by bisection on
    ``|B - M - a e^{i phi1}| = b`` over the half-turn of the assembly branch (no library code)."""
    t1, t2 = np.broadcast_arrays(np.asarray(t1, float), np.asarray(t2, float))
    m = g.d * np.exp(1j * math.radians(g.alpha_deg))
    phi3 = t1 + t2 + g.psi_sign * math.radians(g.psi_deg) - math.pi
    bpt = g.L1 * np.exp(1j * t1) - g.c * np.exp(1j * phi3)
    v = bpt - m
    base = np.angle(v)
    # on the branch, phi1 = angle(B - M) - branch * beta, beta in [0, pi]: |B - A(beta)| grows with beta
    lo, hi = np.zeros(t1.shape), np.full(t1.shape, math.pi)
    f = lambda beta: np.abs(v - g.a * np.exp(1j * (base - g.branch * beta))) - g.b  # noqa: E731
    bad = (f(lo) > 0) | (f(hi) < 0)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        up = f(mid) > 0
        hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
    return np.where(bad, np.nan, base - g.branch * 0.5 * (lo + hi))


def gamma_of(g, t1, t2):
    """Spring angle of Eq. (6) of the paper's linkage from :func:`dyad_phi1` (no library code)."""
    phi1 = dyad_phi1(g, t1, t2)
    m = g.d * np.exp(1j * math.radians(g.alpha_deg))
    phi3 = t1 + t2 + g.psi_sign * math.radians(g.psi_deg) - math.pi
    bpt = g.L1 * np.exp(1j * t1) - g.c * np.exp(1j * phi3)
    apt = m + g.a * np.exp(1j * phi1)
    return g.gamma_sign * (np.angle(bpt - apt) - phi1) + math.radians(g.gamma_offset_deg)


def numeric_paper(g=sg.TABLE1):
    return NumericFinger(lambda t1, t2: dyad_phi1(g, t1, t2),
                         lambda t1, t2: np.angle(np.exp(1j * (gamma_of(g, t1, t2) - g.gamma0))), g.L0, g.L1, g.L2)


def numeric_four_bar(f: FourBarFinger):
    return NumericFinger(lambda t1, t2: dyad_phi1(f.linkage, t1, t2), lambda t1, t2: t2 - math.radians(f.theta2_rest_deg),
                         f.L0, f.L1, f.L2)


def numeric_tendon(f: TendonFinger):
    # tendon length r1 theta1 + r2 theta2 over the pulleys; the motor pulley turns by length / r1
    return NumericFinger(lambda t1, t2: (f.r1 * t1 + f.r2 * t2) / f.r1, lambda t1, t2: t2 - math.radians(f.theta2_rest_deg),
                         f.L0, f.L1, f.L2)


def instantaneous_centre(f: FourBarFinger, t1, t2):
    """``s``: signed distance from O1 along O1O2 of the point where line AB meets line O1O2."""
    g = f.linkage
    phi1 = dyad_phi1(g, t1, t2)
    apt = g.a * np.exp(1j * phi1)
    phi3 = t1 + t2 + g.psi_sign * g.psi - math.pi
    bpt = g.L1 * np.exp(1j * t1) - g.c * np.exp(1j * phi3)
    u, w = np.exp(1j * t1), bpt - apt
    cross = lambda p, q: (np.conj(p) * q).imag  # noqa: E731
    return cross(apt, w) / cross(u, w)


# --------------------------------------------------------------------------- four-bar
def test_four_bar_transmission_is_the_paper_linkage_input_and_a_joint_spring():
    f = FourBarFinger()
    t1 = 1.2
    m11, m12, m21, m22, dg, ok = transmission_torques(t1, TH2, f)
    p11, _, p21, _, _, pok = transmission_torques(t1, TH2, f.linkage)
    assert np.array_equal(ok, pok) and ok[(TH2 > 0.2) & (TH2 < 2.5)].all()
    np.testing.assert_array_equal(m11[ok], p11[ok])
    np.testing.assert_array_equal(m21[ok], p21[ok])
    assert np.all(m12[ok] == 0) and np.all(np.abs(m22[ok]) == 1)
    np.testing.assert_allclose(dg[ok], TH2[ok] - math.pi, rtol=0, atol=1e-15)


@pytest.mark.parametrize("t1", [0.6, 1.2, 2.0])
def test_four_bar_ratio_is_birglens_instantaneous_centre(t1):
    f = FourBarFinger()
    m11, _, m21, _, _, ok = transmission_torques(t1, TH2, f)
    s = instantaneous_centre(f, t1, TH2)
    np.testing.assert_allclose(m21[ok] / m11[ok], 1.0 - f.L1 / s[ok], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("params", [{}, {"a": 0.9, "b": 1.2, "c": 0.5, "psi_deg": 100.0}])
def test_four_bar_negligible_spring_frictionless_equilibrium_is_h_cos_theta2(params):
    f = FourBarFinger(**params)
    e = equilibrium_curve(TH2, f, "3-point", K=0.0, mu=0.0, strict=False)
    h = instantaneous_centre(f, 1.0, TH2) - f.L1  # independent of theta1: the four-bar's frame is phalanx 1
    good = np.isfinite(e) & np.isfinite(h) & (np.abs(e) < 1e3)
    assert good.sum() > 40
    np.testing.assert_allclose(e[good], h[good] * np.cos(TH2[good]), rtol=1e-8, atol=1e-10)


def test_four_bar_with_a_spring_that_resists_flexion_has_no_positive_range():
    """The default rest angle's reason (FourBarFinger docstring): with the links of Table 1 and rest 0,
    Eq. (11) generalised asks for K < 0 at both bounds of every grasp type."""
    kr = k_ranges(FourBarFinger(theta2_rest_deg=0.0))
    for gt in ("3-point", "4-point", "5-point"):
        assert kr[gt].feasible and not kr[gt].physical and kr[gt].K_max < 0
    kr = k_ranges(FourBarFinger())
    assert all(kr[gt].physical for gt in ("3-point", "4-point", "5-point"))


# --------------------------------------------------------------------------- tendon
@pytest.mark.parametrize("r1, r2, mu", [(0.3, 0.15, 0.0), (0.3, 0.15, 0.4), (0.5, 0.1, 0.2)])
def test_tendon_negligible_spring_equilibrium(r1, r2, mu):
    f = TendonFinger(r1, r2)
    e = equilibrium_curve(TH2, f, "3-point", K=0.0, mu=mu)
    np.testing.assert_allclose(e, f.L1 * (np.cos(TH2) + mu * np.sin(TH2)) * r2 / (r1 - r2), rtol=1e-13)


def test_tendon_transmission():
    m11, m12, m21, m22, dg, ok = transmission_torques(0.7, TH2, TENDON)
    assert ok.all() and np.all(m11 == 1) and np.all(m21 == 0.5) and np.all(m12 == 0) and np.all(m22 == -1)
    np.testing.assert_array_equal(dg, TH2)


# --------------------------------------------------------------------------- against the numeric transmission
CASES = [
    pytest.param(lambda: (sg.TABLE1, numeric_paper()), id="paper"),
    pytest.param(lambda: (FourBarFinger(), numeric_four_bar(FourBarFinger())), id="four-bar"),
    pytest.param(lambda: (FourBarFinger(theta2_rest_deg=150.0, a=0.9), numeric_four_bar(FourBarFinger(theta2_rest_deg=150.0, a=0.9))),
                 id="four-bar-2"),
    pytest.param(lambda: (TENDON, numeric_tendon(TENDON)), id="tendon"),
]


@pytest.mark.parametrize("case", CASES)
def test_transmission_against_numeric(case):
    finger, ref = case()
    T1, T2 = np.meshgrid(np.radians([40.0, 75.0, 110.0]), TH2, indexing="ij")
    got = transmission_torques(T1, T2, finger)
    want = transmission_torques(T1, T2, ref)
    ok = got[5] & want[5]
    assert ok.sum() > 0.8 * ok.size
    for a, b in zip(got[:5], want[:5]):
        np.testing.assert_allclose(a[ok], b[ok], rtol=0, atol=2e-8)


@pytest.mark.parametrize("case", CASES)
def test_k_ranges_and_curves_against_numeric(case):
    finger, ref = case()
    kr, kn = k_ranges(finger, 1.0, 0.5, 1.5), k_ranges(ref, 1.0, 0.5, 1.5)
    for gt in ("3-point", "4-point", "5-point"):
        assert bool(kr[gt].feasible) == bool(kn[gt].feasible)
        if kr[gt].feasible:
            np.testing.assert_allclose([kr[gt].K_min, kr[gt].K_max], [kn[gt].K_min, kn[gt].K_max], rtol=1e-6)
    K = float(kr["3-point"].K_max) if kr["3-point"].feasible else 0.5
    for gt in ("3-point", "4-point"):
        e = equilibrium_curve(TH2, finger, gt, K=K, strict=False)
        en = equilibrium_curve(TH2, ref, gt, K=K, strict=False)
        good = np.isfinite(e) & np.isfinite(en) & (np.abs(e) < 100)
        np.testing.assert_allclose(e[good], en[good], rtol=1e-6, atol=1e-7)
        S = stability_area(finger, gt, K=[0.3 * K, K])
        Sn = stability_area(ref, gt, K=[0.3 * K, K])
        np.testing.assert_allclose(S, Sn, rtol=1e-5, atol=1e-6)


def test_generalised_eq11_is_eq11_for_the_paper_linkage():
    from springgrasp.kinematics import j2_entries

    t1, t2 = 1.2, np.radians([20.0, 45.0, 80.0, 100.0, 130.0])
    m11, m12, m21, m22, dg, ok = transmission_torques(t1, t2, sg.TABLE1)
    pose = solve_linkage(t1, t2)
    for R in (0.2, 0.5, 0.9):
        np.testing.assert_allclose(stiffness_for_transmission(R, 2.0, dg, m11, m12, m21, m22),
                                   stiffness_for_ratio(R, 2.0, pose.gamma, *j2_entries(pose)), rtol=1e-10)


# --------------------------------------------------------------------------- virtual work
def _work(finger, Ta, K):
    """The work function ``W = Ta q1 - K Delta^2 / 2`` of each kind from its own definition
    (the paper's: ``q1 = phi1`` and ``Delta = gamma - gamma0`` of its loop; a distal spring:
    ``Delta = theta2 - theta2_rest``; the tendon: ``q1 = (r1 theta1 + r2 theta2) / r1``)."""
    if isinstance(finger, sg.FingerGeometry):
        q = lambda t1, t2: dyad_phi1(finger, t1, t2)  # noqa: E731
        D = lambda t1, t2: gamma_of(finger, t1, t2) - finger.gamma0  # noqa: E731
    elif isinstance(finger, FourBarFinger):
        q = lambda t1, t2: dyad_phi1(finger.linkage, t1, t2)  # noqa: E731
        D = lambda t1, t2: t2 - finger.theta2_rest  # noqa: E731
    else:
        q = lambda t1, t2: (finger.r1 * t1 + finger.r2 * t2) / finger.r1  # noqa: E731
        D = lambda t1, t2: t2 - finger.theta2_rest  # noqa: E731
    return lambda t1, t2: Ta * q(t1, t2) - 0.5 * K * D(t1, t2) ** 2


@pytest.mark.parametrize("finger", [sg.TABLE1, FourBarFinger(), TENDON], ids=["paper", "four-bar", "tendon"])
def test_joint_torques_are_derivatives_of_the_work(finger):
    Ta, K = 1.3, 0.7
    W = _work(finger, Ta, K)
    t1 = np.full(TH2.shape, 1.1)
    m11, m12, m21, m22, dg, ok = transmission_torques(t1, TH2, finger)
    T1 = m11 * Ta + m12 * K * dg
    T2 = m21 * Ta + m22 * K * dg
    h = 1e-5
    dW1 = (W(t1 + h, TH2) - W(t1 - h, TH2)) / (2 * h)
    dW2 = (W(t1, TH2 + h) - W(t1, TH2 - h)) / (2 * h)
    good = ok & np.isfinite(dW1) & np.isfinite(dW2)
    assert good.sum() > 40
    np.testing.assert_allclose(T1[good], dW1[good], rtol=0, atol=1e-7)
    np.testing.assert_allclose(T2[good], dW2[good], rtol=0, atol=1e-7)
    if not isinstance(finger, sg.FingerGeometry):  # finger_statics of a transmission finger: the same torques, Eq. 8
        st = finger_statics(t1, TH2, 0.6, 0.8, finger, K=K, Ta=Ta, mu=0.3)
        np.testing.assert_allclose(st["T1"][good], dW1[good], rtol=0, atol=1e-7)
        np.testing.assert_allclose(st["T2"][good], dW2[good], rtol=0, atol=1e-7)
        np.testing.assert_allclose(st["F2"], st["T2"] / 0.8, rtol=1e-14)
        G = np.cos(TH2) + 0.3 * np.sin(TH2)  # [T1, T2] = J0^T [F1, F2] (Eq. 2)
        np.testing.assert_allclose(0.6 * st["F1"] + (0.8 + finger.L1 * G) * st["F2"], st["T1"], rtol=1e-12, atol=1e-14)


# --------------------------------------------------------------------------- the paper's finger is unchanged
GOLDEN = json.loads((Path(__file__).parent / "data" / "golden_cli_paper.json").read_text())


def _close(a, b, path=""):
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _close(a[k], b[k], f"{path}/{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for x, y in zip(a, b):
            _close(x, y, path)
    elif isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= 1e-9, (path, a, b)
    else:
        assert a == b, (path, a, b)


def test_paper_finger_cli_numbers_unchanged(capsys):
    # keys added after the golden (the set-up and its outlook, the design's objective) are checked by their
    # own tests; every number of the golden must stay
    later = ("setup", "outlook", "objective")
    assert main(["ranges", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    _close({k: v for k, v in got.items() if k not in later}, GOLDEN["ranges"])
    assert main(["design", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--json"]) == 0
    got = {k: v for k, v in json.loads(capsys.readouterr().out).items() if k not in later}
    got.pop("modes")
    for e in got["grasp_types"].values():
        if "S_of_K" in e:
            e["S_of_K"] = {k: v[::25] for k, v in e["S_of_K"].items()}
    _close(got, GOLDEN["design"])


# --------------------------------------------------------------------------- loading
def test_load_geometry_by_type(tmp_path):
    assert load_geometry({"type": "paper"}) == sg.TABLE1
    assert load_geometry({"type": "four-bar", "theta2_rest_deg": 150}) == FourBarFinger(theta2_rest_deg=150.0)
    t = load_geometry({"type": "tendon", "r1": 0.3, "r2": 0.15})
    assert t == TENDON and load_geometry(t.to_dict()) == t
    p = tmp_path / "f.json"
    p.write_text(json.dumps(FourBarFinger(a=0.9).to_dict()))
    assert load_geometry(p) == FourBarFinger(a=0.9)
    with pytest.raises(InvalidParameterError) as exc:
        load_geometry({"type": "cable-car"})
    assert exc.value.parameter == "type" and "cable-car" in str(exc.value)
    with pytest.raises(InvalidParameterError) as exc:
        load_geometry({"type": "tendon", "r1": 0.3, "r2": 0.1, "a": 1.0})
    assert exc.value.parameter == "a"


def test_paper_only_formulas_reject_other_fingers():
    from springgrasp.equilibrium import eq17_3point

    with pytest.raises(InvalidParameterError) as exc:
        eq17_3point(1.0, 1.0, TENDON, K=1.0)
    assert exc.value.parameter == "geometry"
    with pytest.raises(InvalidParameterError):
        solve_linkage(1.0, 1.0, TENDON)
    assert np.isfinite(solve_linkage(1.0, 1.0, FourBarFinger()).phi1)


def test_design_of_each_kind_runs_and_the_range_is_respected():
    for f in (FourBarFinger(), TENDON):
        d = design(f, 1.0, 0.5, 1.5, n_k=41)
        assert d.best_grasp_type in ("3-point", "4-point", "5-point")
        for gd in d.grasp_types.values():
            if gd.feasible:
                assert gd.K_search[0] - 1e-12 <= gd.K_opt <= gd.K_search[1] + 1e-12
                assert gd.S_max >= np.max(gd.S) - 1e-12


@pytest.mark.parametrize("finger, Ks", [(FourBarFinger(), [0.40, 0.45]), (TENDON, [0.0, 0.1, 0.3])],
                         ids=["four-bar", "tendon"])
@pytest.mark.parametrize("gt", ["3-point", "4-point"])
def test_area_boundary_integral_agrees_with_following_the_motion(finger, Ks, gt):
    """Method (a), the boundary integral of Eq. (63), against method (b), the grid classified by
    following each state's motion, for fingers whose equilibrium curves are not the paper's."""
    a = stability_area(finger, gt, K=Ks)
    b = stability_area(finger, gt, K=Ks, method="grid", n_theta=200)
    np.testing.assert_allclose(a, b, rtol=0, atol=2e-3)


def test_rest_angle_at_a_bound_pose_is_reported_singular():
    """Delta = 0 at the pose of a bound: Eq. (T4) has no finite K there, and the reason says why."""
    t2 = float(k_ranges(TENDON)["5-point"].poses["R_min"]["theta2"])
    kr = k_ranges(TendonFinger(0.3, 0.15, theta2_rest_deg=math.degrees(t2)))
    assert not kr["5-point"].feasible
    assert "generalised is singular" in str(kr["5-point"].reason)

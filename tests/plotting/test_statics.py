"""springgrasp.plotting.statics: the finger, its forces, the R bounds and the K ranges drawn; the
mechanism figure (Fig. 1 re-derived) puts every labelled part where the kinematics does; the drawing
of any finger shows its transmission."""
from __future__ import annotations

import math

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest

import springgrasp as sg
from springgrasp import TABLE1, InvalidParameterError
from springgrasp import plotting as P
from springgrasp.kinematics import solve_linkage
from springgrasp.plotting import draw_any_finger


matplotlib.use("Agg")


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _kinematics_points(t1, t2, g):
    """O1, O2, the tip and the linkage's M, A, B from the phases of solve_linkage (Eq. 4), independently of
    the drawing code: B is reached from O2 along link c, A from M along link a."""
    pose = solve_linkage(t1, t2, g)
    o1 = g.L0 + 0j
    o2 = o1 + g.L1 * np.exp(1j * t1)
    tip = o2 + g.L2 * np.exp(1j * (t1 + t2))
    m = o1 + g.d * np.exp(1j * g.alpha)
    a = m + g.a * np.exp(1j * float(pose.phi1))
    b = o1 + g.L1 * np.exp(1j * float(pose.phi4)) - g.c * np.exp(1j * float(pose.phi3))
    return {k: np.array([v.real, v.imag]) for k, v in dict(O1=o1, O2=o2, tip=tip, M=m, A=a, B=b).items()}


def test_draw_finger_returns_lines_through_the_joint_points():
    t1, t2 = 1.1, 0.9
    art = P.draw_finger(t1, t2, TABLE1)
    k = _kinematics_points(t1, t2, TABLE1)
    for side in (1.0, -1.0):
        flip = np.array([side, 1.0])
        np.testing.assert_allclose(art.lines[("phalanges", side)].get_xydata(),
                                   [k["O1"] * flip, k["O2"] * flip, k["tip"] * flip], rtol=0, atol=1e-12)
        np.testing.assert_allclose(art.lines[("linkage", side)].get_xydata(),
                                   [k[n] * flip for n in ("O1", "M", "A", "B", "O2")], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(art.palm.get_xydata(), [[-TABLE1.L0, 0.0], [TABLE1.L0, 0.0]])
    assert art.obj is None and set(art.artists) == set(art.ax.lines)
    plt.close("all")


@pytest.mark.parametrize("gt, bound", [("5-point", "max"), ("3-point", "min")])
def test_draw_grasp_returns_the_gripper_at_the_bound_pose_and_the_forces(gt, bound):
    from springgrasp.rbounds import r_bounds

    b = r_bounds(TABLE1, 0.5, 1.5)[gt][bound]
    art = P.draw_grasp(TABLE1, gt, bound=bound, mu=0.5, r_obj=1.5)
    k = _kinematics_points(float(b.theta1), float(b.theta2), TABLE1)
    np.testing.assert_allclose(art.gripper.lines[("phalanges", 1.0)].get_xydata()[-1], k["tip"], rtol=0, atol=1e-12)
    assert art.gripper.obj.get_center() == pytest.approx((0.0, float(b.y_obj)), abs=1e-12)
    assert art.gripper.obj.get_radius() == 1.5 and art.gripper.obj in art.ax.patches
    n_contacts = 2 if np.isfinite(b.p1) else 1
    assert sum(a.get_visible() for a in art.forces.arrows) == 2 * n_contacts
    # the distal contact force starts on the distal phalanx, p2 from O2
    u2 = np.array([np.cos(float(b.theta1 + b.theta2)), np.sin(float(b.theta1 + b.theta2))])
    np.testing.assert_allclose(art.forces.arrows[n_contacts - 1].xyann, k["O2"] + float(b.p2) * u2, atol=1e-12)
    plt.close("all")


def test_draw_grasp_that_cannot_occur_returns_only_the_message():
    art = P.draw_grasp(TABLE1, "2-point", bound="max")
    assert art.gripper is None and art.artists == [art.message] and "2-point" in art.message.get_text()
    plt.close("all")


@pytest.mark.parametrize("gt,bound", [("5-point", "max"), ("4-point", "min"), ("3-point", "max")])
def test_draw_grasp(gt, bound):
    ax = P.draw_grasp(TABLE1, gt, bound=bound).ax
    assert gt in ax.get_title() and len(ax.lines) > 4


def test_draw_grasp_infeasible_says_why():
    ax = P.draw_grasp(TABLE1, "2-point", bound="max").ax
    assert any("2-point" in t.get_text() for t in ax.texts)


def test_figures_run():
    assert P.plot_r_bounds(TABLE1).get_xlabel()
    assert len(P.plot_k_vs_r_obj(TABLE1).axes) == 6
    ax = P.plot_k_ranges(TABLE1, paper={"5-point": (1.0, 2.0)})
    assert len(ax.patches) >= 4


def _lines(ax):
    return {ln.get_label(): ln for ln in ax.lines if not ln.get_label().startswith("_")}


def _length(line):
    x, y = line.get_data()
    return math.hypot(x[-1] - x[0], y[-1] - y[0])


def _arcs(ax):
    return {p.get_gid(): p for p in ax.patches if p.get_gid()}


def test_every_part_is_labelled():
    ax = P.plot_mechanism()
    texts = " ".join(t.get_text() for t in ax.texts)
    for label in ("$a$", "$b$", "$c$", "$d = 0$", "$L_0$", "$L_1$", "$L_2$", "$O_1$", "$O_2$", "$A$", "$B$",
                  r"$\psi$", r"$\gamma$", r"$\theta_1$", r"$\theta_2$", "$T_a$", "$T_k$"):
        assert label in texts, label
    assert {"palm", "L1", "L2", "link a", "link b", "link c", "link d"} <= set(_lines(ax))
    assert {"theta1", "theta2", "psi", "gamma"} <= set(_arcs(ax))


@pytest.mark.parametrize("th1_deg,th2_deg", [(36.87, 67.38), (20.0, 80.0), (45.0, 40.0)])
def test_drawn_links_have_the_geometry_lengths_and_close_the_loop(th1_deg, th2_deg):
    th1, th2 = math.radians(th1_deg), math.radians(th2_deg)
    ax = P.plot_mechanism(TABLE1, th1, th2)
    lines = _lines(ax)
    for name, length in (("L1", TABLE1.L1), ("L2", TABLE1.L2), ("link a", TABLE1.a), ("link b", TABLE1.b),
                         ("link c", TABLE1.c)):
        assert _length(lines[name]) == pytest.approx(length, rel=1e-9), name
    # link c ends at the distal joint O2 = end of L1: the drawn loop closes
    xc, yc = lines["link c"].get_data()
    x1, y1 = lines["L1"].get_data()
    assert (xc[-1], yc[-1]) == pytest.approx((x1[-1], y1[-1]), abs=1e-12)


@pytest.mark.parametrize("th1_deg,th2_deg", [(36.87, 67.38), (20.0, 80.0)])
def test_angle_arcs_measure_the_pose(th1_deg, th2_deg):
    th1, th2 = math.radians(th1_deg), math.radians(th2_deg)
    arcs = _arcs(P.plot_mechanism(TABLE1, th1, th2))
    span = {k: a.theta2 - a.theta1 for k, a in arcs.items()}
    assert span["theta1"] == pytest.approx(th1_deg)
    assert span["theta2"] == pytest.approx(th2_deg)
    # psi is measured from the drawn link c and phalanx L2: the constant angle of Table 1
    assert span["psi"] == pytest.approx(TABLE1.psi_deg, abs=1e-9)
    # gamma is measured from the drawn links a and b: the spring angle of the kinematics
    gamma = float(solve_linkage(th1, th2, TABLE1).gamma)
    assert span["gamma"] == pytest.approx(abs(math.degrees(gamma)), abs=1e-9)


def test_default_pose_is_the_5_point_pose():
    arcs = _arcs(P.plot_mechanism(r_obj=1.5))
    th1 = math.degrees(math.acos((1.5**2 - TABLE1.L0**2) / (1.5**2 + TABLE1.L0**2)))  # Eq. 22
    assert arcs["theta1"].theta2 - arcs["theta1"].theta1 == pytest.approx(th1)


def test_linkage_that_cannot_close_is_said_not_raised():
    g = TABLE1.replace(b=0.31, a=0.3)
    ax = P.plot_mechanism(g, 0.5, 1.0)
    assert "cannot close" in ax.get_title()
    assert "link a" not in _lines(ax) and "L2" in _lines(ax)


@pytest.mark.parametrize("kw,name", [({"theta1": float("nan")}, "theta1"), ({"theta2": "x"}, "theta2"),
                                     ({"r_obj": -1.0}, "r_obj")])
def test_bad_input_names_the_parameter(kw, name):
    with pytest.raises(InvalidParameterError, match=name):
        P.plot_mechanism(**kw)


def test_nonzero_d_draws_the_fixed_link():
    g = TABLE1.replace(d=0.2, alpha_deg=-30.0)
    ax = P.plot_mechanism(g, math.radians(30.0), math.radians(60.0))
    lines = _lines(ax)
    if "link d" in lines:
        assert _length(lines["link d"]) == pytest.approx(0.2)
    else:
        assert "cannot close" in ax.get_title()
    assert np.isfinite(_length(lines["L1"]))


@pytest.mark.parametrize("finger, n_links, n_pulleys", [(sg.TABLE1, 1, 0), (sg.FourBarFinger(), 1, 0),
                                                         (sg.TendonFinger(0.3, 0.15), 2, 2)])
def test_drawing_shows_the_transmission_and_the_spring(finger, n_links, n_pulleys):
    art = draw_any_finger(1.2, 1.0, finger, mirror=False)
    names = {name for name, _ in art.lines}
    assert art.sides == (1.0,) and "phalanges" in names and "spring" in names
    assert len(names & {"linkage", "tendon", "wrap"}) == n_links
    assert len(names & {"pulley 1", "pulley 2"}) == n_pulleys
    x, y = art.lines[("phalanges", 1.0)].get_data()
    np.testing.assert_allclose([x[1], y[1]], [finger.L0 + finger.L1 * np.cos(1.2), finger.L1 * np.sin(1.2)],
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose([x[2], y[2]], [finger.L0 + finger.L1 * np.cos(1.2) + finger.L2 * np.cos(2.2),
                                              finger.L1 * np.sin(1.2) + finger.L2 * np.sin(2.2)], rtol=0, atol=1e-12)
    spring = art.lines[("spring", 1.0)].get_xydata()
    centre = (np.array([x[1], y[1]]) if not isinstance(finger, sg.FingerGeometry)
              else art.lines[("linkage", 1.0)].get_xydata()[2])  # the paper's spring sits at the a-b joint A
    assert np.max(np.hypot(*(spring - centre).T)) < 0.5 * finger.L1

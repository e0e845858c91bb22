"""The shared drawing module: the finger's joint points, the gripper's artists
(one drawing, moved in place), and no figure module importing the explorers."""
from __future__ import annotations

import ast
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from springgrasp import TABLE1  # noqa: E402
from springgrasp import plotting  # noqa: E402
from springgrasp.plotting.artists import draw_gripper_artists, finger_points  # noqa: E402
from springgrasp.kinematics import solve_linkage  # noqa: E402

SRC = Path(__file__).resolve().parent.parent / "src" / "springgrasp"


def test_finger_points_close_the_linkage():
    """O1-O2 is L1, O2-tip is L2, and B (end of link b) lies on link c: |B - O2| = c."""
    t1, t2 = 1.0, 0.8
    p = finger_points(t1, t2, TABLE1)
    g = TABLE1
    assert np.linalg.norm(p["O2"] - p["O1"]) == pytest.approx(g.L1)
    assert np.linalg.norm(p["tip"] - p["O2"]) == pytest.approx(g.L2)
    assert np.linalg.norm(p["B"] - p["O2"]) == pytest.approx(g.c, abs=1e-9)
    assert np.linalg.norm(p["A"] - p["M"]) == pytest.approx(g.a)
    assert math.atan2(*(p["O2"] - p["O1"])[::-1]) == pytest.approx(t1)
    assert bool(solve_linkage(t1, t2, g, strict=False).closes)
    assert set(finger_points(t1, t2, g, linkage=False)) == {"O1", "O2", "tip"}


@pytest.mark.parametrize("style", ["figure", "explorer", "simulation", "mechanism"])
def test_gripper_artists_move_in_place(style):
    fig, ax = plt.subplots()
    g = TABLE1
    art = draw_gripper_artists(ax, style, None, obj=(2.0, 1.5))
    n = len(ax.lines)
    p = finger_points(1.0, 0.8, g, transmission=style == "mechanism")
    art.update(g, p, (2.5, 1.2))
    assert len(ax.lines) == n  # moved, not drawn again
    xs = np.concatenate([np.asarray(line.get_xdata(), float) for line in art.lines.values()])
    assert xs.size and np.isclose(np.abs(xs).max(), max(np.abs(np.atleast_2d(v)[:, 0]).max() for v in p.values()))
    assert art.obj.get_center() == (0.0, 2.5) and art.obj.get_radius() == 1.2
    plt.close(fig)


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
    art = plotting.draw_finger(t1, t2, TABLE1)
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
    art = plotting.draw_grasp(TABLE1, gt, bound=bound, mu=0.5, r_obj=1.5)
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
    art = plotting.draw_grasp(TABLE1, "2-point", bound="max")
    assert art.gripper is None and art.artists == [art.message] and "2-point" in art.message.get_text()
    plt.close("all")


def test_simulation_gripper_returns_its_artists():
    from springgrasp.plotting.simulation import draw_gripper

    fig, ax = plt.subplots()
    t1, t2 = 1.1, 1.3
    art = draw_gripper(ax, t1, t2, 2.2, r_obj=1.5)
    k = _kinematics_points(t1, t2, TABLE1)
    np.testing.assert_allclose(art.lines[("distal phalanx", -1.0)].get_xydata(),
                               [k["O2"] * [-1, 1], k["tip"] * [-1, 1]], rtol=0, atol=1e-12)
    assert art.obj.get_center() == (0.0, 2.2) and art.artists[0] is art.obj  # the object under the fingers
    plt.close(fig)


def _imports(path: Path) -> set[str]:
    mods = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            mods.add(("." * node.level) + (node.module or ""))
        elif isinstance(node, ast.Import):
            mods.update(a.name for a in node.names)
    return mods


@pytest.mark.parametrize("module", ["plotting/statics.py", "plotting/stability.py", "plotting/simulation.py", "plotting/artists.py"])
def test_figure_modules_do_not_import_the_explorers(module):
    assert not any("widgets" in m for m in _imports(SRC / module))

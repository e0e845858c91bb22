"""springgrasp.plotting.artists: the finger's joint points, the gripper's artists (one drawing, moved
in place), and no figure module importing the explorers."""
from __future__ import annotations

import ast
import math
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest

from springgrasp import TABLE1, plotting
from springgrasp.kinematics import solve_linkage
from springgrasp.plotting.artists import draw_gripper_artists, finger_points


matplotlib.use("Agg")


SRC = Path(__file__).resolve().parents[2] / "src" / "springgrasp"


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

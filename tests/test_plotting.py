"""Smoke tests of the figure functions the book calls (they must run and draw)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from springgrasp import TABLE1  # noqa: E402
from springgrasp import plotting as P  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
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

"""springgrasp.plotting.stability: the figures of the grasp-state plane and of the design return what
they drew on."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from springgrasp import InvalidParameterError
from springgrasp.design import design


def fake_ranges(Ta=1.0, shift=0.0):
    """K ranges proportional to Ta, as Eq. (11) gives (values chosen for the test)."""
    mk = lambda lo, hi, ok=True, why="": SimpleNamespace(K_min=np.float64(lo * Ta), K_max=np.float64(hi * Ta),  # noqa: E731
                                                         feasible=np.bool_(ok), reason=np.str_(why))
    return {"5-point": mk(0.8 + shift, 1.1 + shift), "4-point": mk(-1.0 + shift, 4.0 + shift),
            "3-point": mk(1.1 + shift, 5.4 + shift), "2-point": mk(np.nan, np.nan, False, "no")}


# --------------------------------------------------------------------------- figures (smoke tests)
def test_plotting_functions_return_axes_and_figures():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from springgrasp.plotting import stability as ps

    ax = ps.plot_equilibrium_curves(None, "3-point", K=(1.0, 2.5))
    assert ax.get_lines()
    ax = ps.plot_stability_region(None, "3-point", 2.0, n_grid=40, trajectories=2)
    assert "S =" in ax.get_title()
    fig = ps.plot_stability_regions(None, "4-point", panels=((2.0, 0.5), (3.0, -0.5)), n_grid=30)
    assert len([a for a in fig.axes if a.get_visible()]) == 2
    ax = ps.plot_area_vs_k(None, "3-point", np.linspace(0.1, 5, 20), mus=(0.5,))
    assert ax.get_lines()
    ax = ps.plot_area_curves(K=np.linspace(0.1, 5, 10))
    assert len(ax.get_lines()) == 3
    d = design(n_k=11, ranges=fake_ranges())
    assert ps.plot_design(d, paper={"4-point": (2.5, 3.0)}).get_lines()
    assert ps.plot_design_ranges(d).patches
    assert "disagree" in ps.plot_methods_agreement(None, "3-point", 2.5, n_grid=40).get_legend().get_texts()[0].get_text()
    with pytest.raises(InvalidParameterError):
        ps.paper_figure(17)
    plt.close("all")

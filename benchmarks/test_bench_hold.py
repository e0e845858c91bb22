"""Benchmarks of the ability to hold and to grasp (disabled by default; run with
``bash tools/run_benchmarks.sh benchmarks/test_bench_hold.py``).  Target: the analytic grasp map
of one finger (11 radii) within 10 s on the 2-core machine.  Baselines in the same run and group:

* the grasp map against the palm-aware area of each radius alone (``stability_area(...,
  metric="palm")``, the library's nearest path before the map: no pinch, no hold force);
* the pull-out curve at the default step (``r_obj / 400``) against the explorer's (``r_obj / 100``).
"""
from __future__ import annotations

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.grasp_map import grasp_map
from springgrasp.hold import pull_out_curve
from springgrasp.stability import stability_area

FINGERS = {"paper": (sg.TABLE1, 4.0), "four-bar": (sg.FourBarFinger(), 0.8), "tendon": (sg.TendonFinger(0.3, 0.15), 0.42)}
RADII = np.linspace(1.0, 2.0, 11)


@pytest.mark.parametrize("impl", ["baseline: palm-aware area per radius", "grasp_map"])
@pytest.mark.parametrize("name", list(FINGERS))
def test_bench_grasp_map(benchmark, name, impl):
    g, K = FINGERS[name]
    benchmark.group = f"ability to grasp, {name} finger, 11 radii"
    if impl == "grasp_map":
        m = benchmark.pedantic(lambda: grasp_map(g, K, r_range=(1.0, 2.0), n_r=11), rounds=3, iterations=1)
        assert m.radii.size == 11
    else:
        a = benchmark.pedantic(lambda: [stability_area(g, "3-point", K, 1.0, 0.5, float(r), metric="palm", method="grid") for r in RADII],
                               rounds=3, iterations=1)
        assert len(a) == 11


@pytest.mark.parametrize("step", [1.5 / 400, 1.5 / 100], ids=["default r/400", "explorer r/100"])
def test_bench_pull_out_curve(benchmark, step):
    benchmark.group = "pull-out curve, four-bar 3-point K 0.8"
    c = benchmark.pedantic(lambda: pull_out_curve(sg.FourBarFinger(), "3-point", 0.8, step=step), rounds=5, iterations=1)
    assert c.feasible


@pytest.mark.parametrize("impl", ["baseline: a new figure per change", "explorer"])
def test_bench_hold_explorer_change(benchmark, impl):
    """One change of K in the explorer (the curve computed, the artists moved, the PNG blitted)
    against drawing a new figure of the same curve and rendering it to PNG."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from springgrasp.plotting.hold import plot_pull_out
    from springgrasp.widgets import hold_explorer

    benchmark.group = "hold explorer, one change of K (four-bar, 3-point)"
    values = iter(np.tile([0.62, 0.7, 0.78, 0.86], 50))
    if impl == "explorer":
        e = hold_explorer().explorer

        def change():
            e.controls["K"].value = float(next(values))
            return e.msg.value
    else:
        def change():
            c = pull_out_curve(sg.FourBarFinger(), "3-point", float(next(values)), step=1.5 / 100)
            art = plot_pull_out(c)
            buf = io.BytesIO()
            art.ax.figure.savefig(buf, format="png", dpi=72)
            plt.close(art.ax.figure)
            return ""
    assert benchmark.pedantic(change, rounds=8, iterations=1) == ""

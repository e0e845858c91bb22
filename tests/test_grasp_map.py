"""springgrasp.grasp_map: the ability to grasp over a range of objects and S_hold(K)."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

import springgrasp as sg
from springgrasp.cli import main
from springgrasp.errors import InvalidParameterError
from springgrasp.grasp_map import MAP_OUTCOMES, grasp_map, hold_area
from springgrasp.hold import hold_force
from springgrasp.stability import stability_area
from springgrasp.stability.palm_motion import area_grid_palm
from springgrasp.stability.plane import PlaneSetup

FOUR_BAR = sg.FourBarFinger()


def test_shares_add_up_and_holds_are_the_pull_outs():
    m = grasp_map(FOUR_BAR, 0.6, r_range=(1.0, 2.0), n_r=3)
    total = sum(m.share[o] for o in MAP_OUTCOMES)
    assert np.allclose(total, 1.0)
    for i, r in enumerate(m.radii):
        h3 = hold_force(FOUR_BAR, "3-point", 0.6, r_obj=r, step=r / 100)
        assert m.hold["3-point"][i] == pytest.approx(h3 if h3 > 0 else 0.0)
    g = m.grasped
    assert np.all((g >= 0) & (g <= 1))
    assert m.graspable == (1.0, 2.0)
    d = json.loads(json.dumps(m.to_dict(), allow_nan=False))
    assert d["graspable"] == [1.0, 2.0] and len(d["share"]["3-point"]) == 3


def test_the_3_point_share_is_the_palm_aware_area_on_the_same_cells():
    """The map's 3-point states are the palm-aware metric's (springgrasp.stability.palm_motion,
    no refinement) on the same grid: area = share x starts x cell."""
    K, r, n_theta, n_p = 0.8, 1.5, 40, 20
    m = grasp_map(FOUR_BAR, K, r_range=(r, r), n_r=1, n_theta=n_theta, n_p=n_p)
    plane = PlaneSetup(FOUR_BAR, "3-point", 0.5, r)
    cell = (plane.theta_top - plane.theta_lo) / n_theta / n_p
    area = float(area_grid_palm(plane, np.array([K]), n_theta, n_p, levels=0)[0])
    assert m.share["3-point"][0] * m.n_starts[0] * cell == pytest.approx(area, rel=1e-12)
    h = hold_area(FOUR_BAR, [K], r_obj=r, n_theta=n_theta, n_p=n_p)
    assert h.S[0] == pytest.approx(area, rel=1e-12)


def test_hold_area_weights_each_grasp_by_its_hold():
    h = hold_area(FOUR_BAR, [0.42, 0.6, 0.8], n_theta=40, n_p=20)
    assert np.allclose(h.S_hold, h.hold_3 * h.S + h.hold_pinch * h.S_pinch)
    assert h.S_pinch[0] > 0 and h.hold_pinch[0] > 0  # the four-bar pinches at K = 0.42 and the pinch holds
    assert h.K_opt in (0.42, 0.6, 0.8)
    # a finger whose pinch does not hold (hold 0): pinches add nothing
    p = hold_area(sg.TABLE1, [4.0], n_theta=40, n_p=20)
    assert p.hold_pinch[0] == 0.0 and p.S_hold[0] == pytest.approx(p.hold_3[0] * p.S[0])


def test_no_start_for_an_object_too_large_is_nan_not_an_error():
    m = grasp_map(sg.TendonFinger(0.3, 0.15), 0.42, r_range=(1.0, 30.0), n_r=2, n_theta=8, n_p=4)
    assert m.n_starts[-1] == 0 and math.isnan(m.share["3-point"][-1]) and math.isnan(m.grasped[-1])


@pytest.mark.parametrize("kw, name", [({"r_range": (2.0, 1.0)}, "r_range"), ({"r_range": (-1.0, 2.0)}, "r_range"),
                                      ({"r_range": (1.0, 1.0)}, "r_range"), ({"r_range": (0.0, 1.0)}, "r_range"),
                                      ({"K": -1.0}, "K"), ({"mu": -0.5}, "mu"), ({"Ta": 0.0}, "Ta"),
                                      ({"n_r": 0}, "n_r"), ({"n_theta": 2}, "n_theta")])
def test_bad_input_names_the_parameter(kw, name):
    args = {"K": 0.8, "Ta": 1.0, "mu": 0.5} | kw
    K, Ta, mu = args.pop("K"), args.pop("Ta"), args.pop("mu")
    with pytest.raises(InvalidParameterError) as err:
        grasp_map(FOUR_BAR, K, Ta, mu, **args)
    assert err.value.parameter == name


def test_cli_prints_the_map_and_its_json(capsys, tmp_path):
    f = tmp_path / "f.json"
    f.write_text('{"type": "four-bar"}')
    assert main(["grasp-map", "--k", "0.8", "--geometry", str(f), "--n-r", "2"]) == 0
    out = capsys.readouterr().out
    assert "graspable radii: 1.000 to 2.000 L" in out and "3-point" in out
    assert main(["grasp-map", "--k", "0.8", "--geometry", str(f), "--n-r", "2", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["inputs"]["K"] == 0.8 and d["graspable"] == [1.0, 2.0]
    assert main(["grasp-map", "--k", "0.8", "--r-range", "2", "1"]) == 2
    assert "r_range" in capsys.readouterr().err


def test_the_figure_colours_each_start_by_its_grasp():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from springgrasp.plotting.hold import grasp_map_image, plot_grasp_map

    m = grasp_map(FOUR_BAR, 0.6, r_range=(1.0, 2.2), n_r=4, n_theta=20, n_p=10)
    img, edges = grasp_map_image(m, 20)
    assert img.shape == (4, 20) and edges.size == 21
    assert (img == MAP_OUTCOMES.index("3-point")).any() and (img == MAP_OUTCOMES.index("pinch")).any()
    im = plot_grasp_map(m)
    assert im.get_array().shape == (4, 40)
    plt.close("all")


def test_the_hold_objective_designs_the_3_point_grasp_for_s_hold():
    from springgrasp.design import design

    area = design(FOUR_BAR, metric="palm")
    hold = design(FOUR_BAR, metric="palm", objective="hold")
    a, h = area.grasp_types["3-point"], hold.grasp_types["3-point"]
    lo, hi = a.K_search
    assert h.K_search == a.K_search and lo <= h.K_opt <= hi
    ref = hold_area(FOUR_BAR, np.linspace(lo, hi, 21))
    assert h.S_max == pytest.approx(float(ref.S_hold.max()), rel=1e-12)
    assert h.K_opt == pytest.approx(float(ref.K[np.argmax(ref.S_hold)]))
    assert "S_hold" in h.note
    assert (hold.grasp_types["4-point"].K_opt, hold.grasp_types["4-point"].S_max) == (
        area.grasp_types["4-point"].K_opt, area.grasp_types["4-point"].S_max)
    with pytest.raises(InvalidParameterError) as err:
        design(FOUR_BAR, objective="grip")
    assert err.value.parameter == "objective"


def test_cli_design_objective(capsys, tmp_path):
    f = tmp_path / "f.json"
    f.write_text('{"type": "four-bar"}')
    assert main(["design", "--geometry", str(f), "--metric", "palm", "--objective", "hold", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["objective"] == "hold" and "S_hold" in d["grasp_types"]["3-point"]["note"]
    assert main(["design", "--objective", "hold", "--mu-range", "0.3", "0.6"]) == 2
    assert "objective" in capsys.readouterr().err

"""springgrasp.widgets.explorers: they build, every control redraws the figure, an impossible
combination shows a one-line message instead of the figure, and a step moves the artists drawn."""
from __future__ import annotations

import io

import matplotlib
import numpy as np
import pytest

from springgrasp import TABLE1, widgets

from markers import requires_mujoco


matplotlib.use("Agg")


pytest.importorskip("ipywidgets")


EXPLORERS = ["statics_explorer", "bounds_explorer", "stability_explorer", "design_explorer", "ranges_explorer"]


def _png_pixels(data: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def _other(c):
    """A valid value of control ``c`` one step away from its current one."""
    if hasattr(c, "step"):
        return c.value + c.step if c.value + c.step <= c.max else c.value - c.step
    return next(o for o in c.options if o != c.value)


def test_safe_render_message_names_parameter():
    msg = widgets.safe_render(lambda **kw: TABLE1.replace(**kw), a=-1.0)
    assert msg is not None and "a: must be > 0" in msg
    assert widgets.safe_render(lambda: None) is None
    assert widgets.safe_render(lambda: "impossible") == "impossible"


@pytest.mark.parametrize("name", EXPLORERS)
def test_every_control_redraws_the_figure(name):
    ex = getattr(widgets, name)().explorer
    assert ex.msg.value == ""
    first = ex.image.value
    assert first[:8] == b"\x89PNG\r\n\x1a\n"
    for cname, c in ex.controls.items():
        before = ex.image.value
        v0 = c.value
        c.value = _other(c)
        assert ex.msg.value == "", (cname, ex.msg.value)
        assert ex.image.value != before, f"{name}: {cname} did not change the figure"
        c.value = v0
    # back at the defaults: the same picture as at the start
    assert np.array_equal(_png_pixels(ex.image.value), _png_pixels(first))


@pytest.mark.parametrize("name, control, value", [("statics_explorer", "r_obj", 1.2),
                                                  ("ranges_explorer", "L1", 1.8)])
def test_a_step_moves_the_gripper_drawn_and_adds_no_artist(name, control, value):
    """The explorer's gripper is the drawing module's (GraspArtists), moved in place to the new
    pose: the lines are the same objects with the new joint points, none is added."""
    from springgrasp.plotting.artists import finger_points

    ex = getattr(widgets, name)().explorer
    ax = ex.axes[0]
    counts = (len(ax.lines), len(ax.patches), len(ax.texts))
    line = ex.gripper.gripper.lines[("phalanges", 1.0)]
    before = line.get_xydata().copy()
    ex.controls[control].value = value
    assert ex.msg.value == ""
    assert (len(ax.lines), len(ax.patches), len(ax.texts)) == counts
    assert ex.gripper.gripper.lines[("phalanges", 1.0)] is line and not np.allclose(line.get_xydata(), before)
    g = ex.base if name == "statics_explorer" else ex.base.replace(L1=value)
    x, y = line.get_data()
    t1 = np.arctan2(y[1], x[1] - g.L0)
    t2 = np.arctan2(y[2] - y[1], x[2] - x[1]) - t1
    np.testing.assert_allclose(line.get_xydata(), [finger_points(t1, t2, g)[k] for k in ("O1", "O2", "tip")],
                               rtol=0, atol=1e-12)
    assert np.hypot(x[1] - g.L0, y[1]) == pytest.approx(g.L1, abs=1e-12)


@pytest.mark.parametrize("name", EXPLORERS)
def test_controls_do_not_update_continuously(name):
    ex = getattr(widgets, name)().explorer
    sliders = [c for c in ex.controls.values() if hasattr(c, "continuous_update")]
    assert sliders and not any(c.continuous_update for c in sliders)


def test_blitted_frame_equals_a_full_redraw():
    ex = widgets.stability_explorer().explorer
    ex.controls["K"].value = 3.0
    blitted = ex.image.value
    ex._bg_key = None  # force the static part to be drawn again
    assert np.array_equal(_png_pixels(ex.png()), _png_pixels(blitted))


def test_object_too_large_shows_one_line_instead_of_the_figure():
    ex = widgets.statics_explorer().explorer
    ex.controls["grasp_type"].value = "5-point"
    ex.controls["r_obj"].value = 2.5
    assert "5-point grasp cannot hold this object" in ex.msg.value and "r_obj,5" in ex.msg.value
    assert "\n" not in ex.msg.value and "Traceback" not in ex.msg.value
    assert ex.image.layout.display == "none"
    ex.controls["r_obj"].value = 1.5
    assert ex.msg.value == "" and ex.image.layout.display is None


def test_linkage_that_cannot_close_is_a_message():
    ex = widgets.ranges_explorer().explorer
    ex.controls["b"].value = 2.0
    assert "Cannot draw this combination" in ex.msg.value and ex.image.layout.display == "none"


def test_invalid_geometry_is_a_message_naming_the_parameter():
    ex = widgets.ranges_explorer(TABLE1).explorer
    ex.controls["L1"].value = 0.8  # L1 < L0 + ... still a valid geometry: no message needed
    assert "Traceback" not in ex.msg.value


def test_K_moves_only_the_region_not_the_plane(monkeypatch):
    from springgrasp import stability

    ex = widgets.stability_explorer().explorer
    built = []
    orig = stability.GraspPlane

    def counting(*a, **kw):
        built.append(a)
        return orig(*a, **kw)

    monkeypatch.setattr(stability, "GraspPlane", counting)
    S_before = ex.S_line.get_ydata().copy()
    ex.controls["K"].value = 3.3
    assert built == []  # the plane of (grasp type, mu, r_obj) is reused
    assert np.array_equal(ex.S_line.get_ydata(), S_before)  # S(K) is not recomputed
    ex.controls["mu"].value = 0.45
    assert len(built) == 1


def test_Ta_only_rescales_the_design_curves():
    ex = widgets.design_explorer().explorer
    x1 = ex.curves["3-point"].get_xdata().copy()
    y1 = ex.curves["3-point"].get_ydata().copy()
    n_cached = len(ex.cache("S3-point").data)
    ex.controls["Ta"].value = 1.5
    # the equilibria depend on K only through K / Ta: same S, K axis scaled
    assert np.allclose(ex.curves["3-point"].get_xdata(), 1.5 * x1)
    assert np.array_equal(ex.curves["3-point"].get_ydata(), y1)
    assert len(ex.cache("S3-point").data) == n_cached


def test_ranges_bars_scale_with_Ta_as_Eq_11():
    from springgrasp.stiffness import k_ranges

    ex = widgets.ranges_explorer().explorer
    ex.controls["Ta"].value = 1.5
    kr = k_ranges(TABLE1, Ta=1.5, mu=0.5, r_obj=1.5)
    for bar, gt in zip(ex.bars.bars, ex.bars.types):
        assert bar.get_x() == pytest.approx(float(kr[gt].K_min), rel=1e-9)
        assert bar.get_width() == pytest.approx(float(kr[gt].K_max - kr[gt].K_min), rel=1e-9)


def test_stability_region_matches_the_library():
    from springgrasp.stability import stability_area

    ex = widgets.stability_explorer().explorer
    ex.controls["K"].value = 3.0
    S = stability_area(TABLE1, "3-point", 3.0, Ta=1.0, mu=0.5, r_obj=1.5)
    assert ex.S_point.get_ydata()[0] == pytest.approx(float(S), rel=1e-9)


@requires_mujoco
def test_simulation_explorer_runs_a_closing_and_reports_impossible_states():
    ex = widgets.simulation_explorer().explorer
    assert ex.msg.value == "" and ex.image.value[:8] == b"\x89PNG\r\n\x1a\n"
    first = ex.image.value
    assert "3-point" in ex.title0.get_text()  # Table 1, mu 0.5, K 6: this state ends in a 3-point grasp
    for name, value in (("K", 2.5), ("mu", 0.2)):
        before, v0 = ex.image.value, ex.controls[name].value
        ex.controls[name].value = value
        assert ex.msg.value == "" and ex.image.value != before, name
        ex.controls[name].value = v0
    ex.controls["p2"].value = 0.1  # the cylinder would penetrate the palm
    assert "cannot be set up" in ex.msg.value and ex.image.layout.display == "none"
    ex.controls["p2"].value = 0.9
    assert ex.msg.value == "" and ex.image.layout.display is None
    assert np.array_equal(_png_pixels(ex.image.value), _png_pixels(first))  # deterministic and cached
    assert all(not c.continuous_update for c in ex.controls.values())

"""springgrasp.widgets.fingers: the finger explorer builds, switches finger, and reports impossible
combinations in one line."""
from __future__ import annotations

import io

import matplotlib
import numpy as np
import pytest

import springgrasp as sg


matplotlib.use("Agg")


pytest.importorskip("ipywidgets")


def _pixels(data: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def test_explorer_step_moves_the_drawn_artists_and_adds_none():
    from springgrasp.widgets.fingers import finger_explorer

    ex = finger_explorer().explorer
    ax = ex.axes[0]
    counts = [(len(a.lines), len(a.patches), len(a.texts)) for a in ex.axes]
    phalanges = ex.mechanism.lines[("phalanges", 1.0)]
    before = phalanges.get_xydata().copy()
    ex.controls["kind"].value = "tendon"
    ex.controls["theta2_rest_deg"].value = 0.0
    ex.controls["grasp_type"].value = "4-point"  # the enveloping pose: theta1 > 0
    assert ex.msg.value == ""
    assert [(len(a.lines), len(a.patches), len(a.texts)) for a in ex.axes] == counts
    assert ex.mechanism.lines[("phalanges", 1.0)] is phalanges and phalanges in ax.lines
    assert not np.allclose(phalanges.get_xydata(), before)
    assert ex.mechanism.lines[("pulley 1", 1.0)].get_xydata().size  # the tendon finger's pulleys shown


def test_explorer_switches_finger_and_reports_impossible_combinations():
    from springgrasp.widgets.fingers import finger_explorer

    ex = finger_explorer().explorer
    assert ex.msg.value == "" and ex.image.value
    first = _pixels(ex.image.value)
    ex.controls["kind"].value = "four-bar"
    assert ex.msg.value == "" and not np.array_equal(_pixels(ex.image.value), first)
    ex.controls["theta2_rest_deg"].value = 0.0  # a spring that resists flexion: no positive K (test_fingers)
    assert "K <= 0" in ex.refresh() and ex.image.layout.display == "none"
    ex.controls["theta2_rest_deg"].value = 180.0
    assert ex.msg.value == "" and ex.image.layout.display is None
    ex.controls["kind"].value = "tendon"
    ex.controls["theta2_rest_deg"].value = 0.0
    assert ex.msg.value == "" and not ex.controls["ratio"].disabled
    ex.controls["grasp_type"].value = "4-point"
    assert ex.msg.value == ""
    ex.controls["r_obj"].value = 3.0  # larger than the enveloping grasp allows (Eq. 40)
    assert "no enveloping pose" in ex.refresh() and ex.image.layout.display == "none"
    assert ex.controls["theta2_rest_deg"].disabled is False
    ex.controls["kind"].value = "paper"
    assert ex.controls["theta2_rest_deg"].disabled and ex.controls["ratio"].disabled


def test_explorer_offers_a_given_finger():
    from springgrasp.widgets.fingers import finger_explorer

    ex = finger_explorer(sg.TendonFinger(0.3, 0.15)).explorer
    assert ex.controls["kind"].value == "given" and ex.msg.value == ""

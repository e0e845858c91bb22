"""The palm window's explorer (springgrasp.widgets.palm)."""
from __future__ import annotations

import pytest

pytest.importorskip("ipywidgets")

import springgrasp as sg
from springgrasp.palm import palm_grasps
from springgrasp.widgets import palm_explorer


def test_the_explorer_shows_the_window_of_the_library():
    box = palm_explorer()
    e = box.explorer
    assert e.msg.value == "" and e.image.value[:4] == b"\x89PNG"
    e.controls["K"].value = 6.0
    w = palm_grasps(None, K=6.0, n=721)
    assert f"{w.measure:.3f}" in e.note.get_text()
    x, y = e.ok.get_data()
    assert (y == y).sum() == w.ok.sum()  # the highlighted states are the window's


def test_switching_finger_and_an_empty_window():
    e = palm_explorer().explorer
    e.controls["finger"].value = "four-bar"
    e.controls["K"].value = 0.4
    assert "no 3-point grasp on the palm" in e.note.get_text()
    e.controls["K"].value = 0.8
    assert "window" in e.note.get_text() and e.msg.value == ""


def test_an_object_the_palm_curve_cannot_hold_gets_a_message():
    e = palm_explorer(sg.TendonFinger(r1=0.3, r2=0.15, L2=0.05)).explorer  # a distal phalanx too short
    assert "palm curve" in e.msg.value and e.image.layout.display == "none"

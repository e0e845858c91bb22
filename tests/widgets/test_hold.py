"""The explorer of the ability to hold (springgrasp.widgets.hold)."""
from __future__ import annotations

import pytest

pytest.importorskip("ipywidgets")

import springgrasp as sg  # noqa: E402
from springgrasp.hold import hold_force  # noqa: E402
from springgrasp.widgets import hold_explorer  # noqa: E402


def test_the_explorer_shows_the_hold_force_and_follows_its_controls():
    e = hold_explorer().explorer
    assert e.msg.value == "" and e.image.value
    assert f"{hold_force(sg.FourBarFinger(), '3-point', 0.8, step=1.5 / 100):.3f}" in e.note.get_text()
    before = e.image.value
    e.controls["K"].value = 0.6
    assert e.image.value != before and "hold force" in e.note.get_text()
    e.controls["finger"].value = "tendon"
    e.controls["grasp_type"].value = "4-point"
    e.controls["K"].value = 0.42
    assert e.msg.value == "" and "hold force" in e.note.get_text()


def test_a_grasp_without_equilibrium_gets_a_message_not_a_traceback():
    e = hold_explorer().explorer
    e.controls["finger"].value = "paper"
    e.controls["K"].value = 0.4
    assert "No 3-point grasp to pull" in e.msg.value and e.image.layout.display == "none"


def test_ones_own_finger():
    e = hold_explorer(sg.TendonFinger(r1=0.3, r2=0.15)).explorer
    assert "finger" not in e.controls
    e.controls["grasp_type"].value = "2-point"
    e.controls["K"].value = 0.42
    assert e.msg.value == ""

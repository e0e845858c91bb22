"""springgrasp.widgets.players: the kernel-free players are offline HTML with one frame per value."""
from __future__ import annotations

import matplotlib
import pytest

from springgrasp import widgets


matplotlib.use("Agg")


pytest.importorskip("ipywidgets")


def test_animation_html():
    html = widgets.k_ranges_animation(Ta_values=(0.5, 1.0))
    assert "<script" in html and "animation" in html.lower()
    # no stylesheet or script from the network (the book must work offline)
    assert "http://" not in html and "https://" not in html and "fa fa-" not in html


def test_stability_animation_is_offline_with_one_frame_per_K():
    html = widgets.stability_animation(K_values=(1.0, 2.5, 4.0))
    assert "<script" in html and "http://" not in html and "https://" not in html and "fa fa-" not in html
    assert html.count("data:image/png;base64") == 3

"""Benchmarks of the explorers' update path: kernel-side time from a control
change to the redrawn figure as PNG bytes (what the browser receives), per
explorer and per control, at the default settings.

``new``: the explorer (cached stages, artists updated in place, blitted onto a
cached background; the PNG is what the ``ipywidgets.Image`` sends).  Each round
sets the control to a value not seen before (one pass over distinct values next
to the default), so every cache keyed on that control misses; a toggle is
measured cold (every cache cleared before the round).
``old``: the render path of benchmarks/naive_render.py in the same run (a new
figure from the library's plotting functions for every change, inline-backend
PNG).

Run: bash tools/run_benchmarks.sh benchmarks/test_bench_widgets.py
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

from springgrasp import widgets  # noqa: E402

import naive_render as base  # noqa: E402

pytest.importorskip("ipywidgets")

CONTROLS = {
    "statics_explorer": ["grasp_type", "bound", "Ta", "mu", "r_obj"],
    "bounds_explorer": ["mu", "r_obj"],
    "stability_explorer": ["K", "Ta", "mu", "r_obj", "grasp_type"],
    "design_explorer": ["Ta", "mu", "r_obj"],
    "ranges_explorer": ["Ta", "mu", "r_obj", "L1", "L2", "a", "b", "c"],
}
CASES = [(e, c) for e, cs in CONTROLS.items() for c in cs]
N_SLIDER = 8


def _fresh_values(c, n=N_SLIDER):
    """n distinct valid values of a slider next to its default (not the default)."""
    out, k = [], 1
    while len(out) < n and k < 100:
        for v in (c.value + k * c.step, c.value - k * c.step):
            if c.min <= v <= c.max and len(out) < n:
                out.append(round(v, 10))
        k += 1
    return out


@pytest.mark.parametrize("explorer,control", CASES)
def test_new(benchmark, explorer, control):
    ex = getattr(widgets, explorer)().explorer
    c = ex.controls[control]
    benchmark.group = f"{explorer}:{control}"
    if hasattr(c, "step"):
        values = iter(_fresh_values(c))
        benchmark.pedantic(lambda: setattr(c, "value", next(values)), rounds=N_SLIDER, iterations=1)
    else:
        # the options that hold the default object (the 2-point grasp cannot: it shows its message)
        options = [o for o in c.options if o != c.value and o != "2-point"]
        state = {"i": 0}

        def setup():
            ex.clear_cache()

        def change():
            c.value = options[state["i"] % len(options)]
            state["i"] += 1

        benchmark.pedantic(change, setup=setup, rounds=2 * len(options), iterations=1)
    assert ex.msg.value == ""


@pytest.mark.parametrize("explorer,control", CASES)
def test_old(benchmark, explorer, control):
    render, defaults = base.DEFAULTS[explorer]
    benchmark.group = f"{explorer}:{control}"
    ex = getattr(widgets, explorer)().explorer
    c = ex.controls[control]
    if hasattr(c, "step"):
        values = iter(_fresh_values(c, 3))
    else:
        values = iter([o for o in c.options if o != c.value and o != "2-point"] * 3)
    benchmark.pedantic(lambda: render(**{**defaults, control: next(values)}), rounds=3, iterations=1)

"""Interactive explorers for the notebooks (ipywidgets), and kernel-free
players for the static HTML book (matplotlib ``to_jshtml``).

One explorer per section of the paper, each one figure that is updated in
place (``set_data``) and sent to the browser as a PNG (an ``ipywidgets.Image``):

* :func:`statics_explorer` - the finger at the pose of an R bound and its
  contact forces (Section 2, Eqs. 5, 11);
* :func:`bounds_explorer` - the R bounds and object-size limits against
  ``r_obj`` and ``mu`` (Section 3, Eqs. 21-62);
* :func:`stability_explorer` - the stability region against ``K`` and its
  area ``S(K)`` (Section 4, Eqs. 15-18, 63);
* :func:`design_explorer` - ``S(K)``, the ``K`` ranges and the optimum against
  ``Ta`` and ``mu`` (Section 5);
* :func:`ranges_explorer` - the ``K`` ranges of one's own finger (designer's guide);
* :func:`finger_explorer` - the finger switched (the paper's, four-bar, tendon), its
  ``K`` ranges and ``S(K)`` (fingers chapter);
* :func:`simulation_explorer` - one simulated closing from a chosen initial state (simulation chapter);
* :func:`palm_explorer` - the 3-point grasps on the palm against ``K``, ``mu`` and ``r_obj`` (palm chapter);
* :func:`hold_explorer` - the pull-out curve of a grasp and its hold force (chapter on grasping and holding).

A control change recomputes only what it affects: every stage is cached on
the values it depends on (the grasp-state plane on ``(grasp_type, mu, r_obj)``,
``S`` on ``K / Ta``, the K ranges at ``Ta = 1`` since Eq. (11) is exactly
proportional to ``Ta``), and the figure's artists are updated in place.  An
impossible combination (an object too large for the grasp type, a linkage that
cannot close, an invalid geometry) hides the figure and shows a one-line
message instead, never a traceback.

Units: the sliders set ``Ta`` [N m], ``K`` [N m/rad], ``mu`` [1] and ``r_obj`` [L].

The package: :mod:`~springgrasp.widgets.framework` (controls, the figure
updated in place, the cache), :mod:`~springgrasp.widgets.explorers` (one per
chapter), :mod:`~springgrasp.widgets.fingers` (the finger switched) and
:mod:`~springgrasp.widgets.players` (kernel-free players).
"""
from __future__ import annotations

from ..plotting.artists import offline_jshtml
from .explorers import (bounds_explorer, design_explorer, ranges_explorer, simulation_explorer, stability_explorer,
                        statics_explorer)
from .fingers import finger_explorer
from .framework import safe_render
from .hold import hold_explorer
from .palm import palm_explorer
from .players import k_ranges_animation, stability_animation

__all__ = [
    "safe_render", "statics_explorer", "bounds_explorer", "stability_explorer", "design_explorer",
    "ranges_explorer", "simulation_explorer", "finger_explorer", "palm_explorer", "hold_explorer", "k_ranges_animation", "stability_animation", "offline_jshtml",
]

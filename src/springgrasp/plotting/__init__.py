"""The figures: every function draws with the library and returns its artists
(or the axes it drew on), so the book and the explorers only call library code.

* :mod:`~springgrasp.plotting.artists` -- what every figure shares: the grasp-type
  colours, the axes helper, the finger's joint points, the artists of the gripper
  and of the contact forces, the offline (kernel-free) player;
* :mod:`~springgrasp.plotting.statics` -- the finger, its contact forces, the R
  bounds and the K ranges (Sections 2-4.1; Figs. 1-8, 17, 20, 22);
* :mod:`~springgrasp.plotting.stability` -- the grasp-state plane, the stability
  regions, ``S(K)`` and the design (Sections 4.2-5; Figs. 9-23);
* :mod:`~springgrasp.plotting.simulation` -- the simulated gripper, its outcome
  maps and ``S_sim(K)`` (the simulation chapter);
* :mod:`~springgrasp.plotting.hold` -- the pull-out curve and the hold force
  (:mod:`springgrasp.hold`).

The functions of ``statics`` and ``stability`` are also names of this package
(``springgrasp.plotting.plot_mechanism``).  Importing it imports matplotlib only
when a figure is drawn.
"""
from __future__ import annotations

from .stability import *  # noqa: F401,F403
from .stability import __all__ as _stability_all
from .statics import *  # noqa: F401,F403
from .statics import __all__ as _statics_all

__all__ = _statics_all + _stability_all

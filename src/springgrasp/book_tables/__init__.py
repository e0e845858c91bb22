"""The tables of results the book shows, one function per table.

Each function computes (with the library) or reads (from the stored data of
``springgrasp/data``) its values and returns a :class:`springgrasp.tables.Table`;
a notebook cell calls one of them.  Units are in the column headers: lengths in
the unit L of Table 1, angles in degrees where a header says so, torques in
N m, stiffnesses in N m/rad, areas of the grasp-state plane in rad.
"""
from __future__ import annotations

from ._fingers import *  # noqa: F401,F403
from ._fingers import __all__ as _fingers_all
from ._paper import *  # noqa: F401,F403
from ._paper import __all__ as _paper_all
from ._simulation import *  # noqa: F401,F403
from ._simulation import __all__ as _simulation_all

__all__ = _paper_all + _simulation_all + _fingers_all

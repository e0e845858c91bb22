"""What the book prints: its tables of results and the numbers its prose quotes.

This package is the book's, not the model's: it only calls the library (and reads
its stored documents), and nothing in the library imports it.

* :mod:`~springgrasp.book.table` -- :class:`Table` (typed, unit-carrying columns,
  rendered as HTML, MyST and fixed-format text) and :func:`quote` (glues a number
  into the prose);
* :mod:`~springgrasp.book.paper`, :mod:`~springgrasp.book.simulation`,
  :mod:`~springgrasp.book.fingers` -- one function per table of the chapters on
  the paper, the simulation and the other fingers, each returning a :class:`Table`;
* :mod:`~springgrasp.book.quotes` -- the numbers the prose of each chapter quotes,
  by name.

The table functions are also names of this package (``springgrasp.book.table1``).
Units are in the column headers: lengths in the unit L of Table 1, angles in
degrees where a header says so, torques in N m, stiffnesses in N m/rad, areas of
the grasp-state plane in rad.
"""
from __future__ import annotations

from .fingers import *  # noqa: F401,F403
from .fingers import __all__ as _fingers_all
from .palm import *  # noqa: F401,F403
from .palm import __all__ as _palm_all
from .paper import *  # noqa: F401,F403
from .paper import __all__ as _paper_all
from .simulation import *  # noqa: F401,F403
from .simulation import __all__ as _simulation_all
from .table import Column, Table, quote

__all__ = ["Column", "Table", "quote"] + _paper_all + _simulation_all + _fingers_all + _palm_all

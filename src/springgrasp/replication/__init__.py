"""Replication of Section 5: what did the paper compute?

Section 5 of the paper reports the spring-stiffness ranges of the Table 1
finger for ``mu = 0.5``, ``r_obj = 1.5`` and ``Ta = 1, 0.5, 1.5`` N m.  Those
numbers are the expected values in ``data/paper_values.json``; this package
never writes one of them as a result.  Its modules:

* :mod:`~springgrasp.replication.paper`: the paper's values
  (:func:`~springgrasp.replication.paper.paper_value`,
  :func:`~springgrasp.replication.paper.paper_values`) and the four
  *independent* quantities behind the ten printed K bounds
  (:data:`~springgrasp.replication.paper.QUANTITIES`): ``K(R5min)`` (shared by
  the 5- and 4-point ranges, because ``R4max = R5min``, Eq. 38), ``K(R5max)``
  (shared by the 5- and 3-point ranges, because ``R3min = R5max`` for
  ``r_obj <= r_obj,5``, Eq. 55), ``K(R4min)`` and ``K(R3max)``, all from
  Eq. (11) at the pose of each bound;
* :mod:`~springgrasp.replication.conventions`: one choice of every convention
  the paper leaves unstated (:class:`~springgrasp.replication.conventions.Reading`),
  their evaluation and systematic search, and the ratio test
  ``K(R5min) / K(R5max)``;
* :mod:`~springgrasp.replication.fits`: least-squares fits of ``d``,
  ``alpha`` and the ``phi3`` offset to the four numbers - fits, not
  reproductions;
* :mod:`~springgrasp.replication.report`: the comparison table that the book
  renders (``data/reproduction.json``).

Units: K in [N m/rad], Ta in [N m], lengths in the unit L of Table 1, angles
[rad] (degrees where a name ends in ``_deg``).
"""
from __future__ import annotations

from .conventions import (
    DEFAULT_READING,
    OFFSET_GEOMETRY,
    READING_REASONS,
    Reading,
    discrete_readings,
    discrete_search,
    evaluate_readings,
    input_scan,
    quantities,
    ratio_test,
    readings_searched,
    required_y2_over_y1,
    section5_bounds,
    solve_ratio_offsets,
)
from .fits import FitSpec, fit_hidden_parameters, fit_specs
from .paper import (
    PAPER_ROW_QUANTITY,
    QUANTITIES,
    QUANTITY_BOUNDS,
    jsonable,
    paper_optimum_ranges,
    paper_ranges,
    paper_ratio,
    paper_targets,
    paper_value,
    paper_values,
    read_data,
    printed_decimals,
    section5_inputs,
    within_printed_precision,
)
from .report import build_table, pose_diagnostics, range_deviation, stored_design_table, stored_table

__all__ = [
    "QUANTITIES", "QUANTITY_BOUNDS", "PAPER_ROW_QUANTITY", "paper_value", "paper_values", "paper_ranges", "paper_optimum_ranges", "paper_targets",
    "paper_ratio", "section5_inputs", "printed_decimals", "within_printed_precision", "jsonable",
    "Reading", "DEFAULT_READING", "READING_REASONS", "OFFSET_GEOMETRY", "readings_searched",
    "section5_bounds", "evaluate_readings", "quantities", "discrete_readings", "discrete_search",
    "ratio_test", "solve_ratio_offsets", "required_y2_over_y1", "input_scan",
    "FitSpec", "fit_specs", "fit_hidden_parameters",
    "pose_diagnostics", "build_table", "stored_table", "stored_design_table", "read_data", "range_deviation",
]

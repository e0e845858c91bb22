"""springgrasp.book.paper: each table of the chapters on the paper holds the library's values, with
units."""
from __future__ import annotations

import re

import pytest

import springgrasp as sg
from springgrasp import book as bt
from springgrasp.design import design
from springgrasp.replication import paper_value, stored_table


def test_headline_holds_the_paper_and_the_live_model():
    t = bt.headline()
    rows = {(r[0], r[1]): r for r in t.rows}
    r = rows[("K5 min", 1.0)]
    kr = sg.k_ranges(sg.TABLE1, Ta=1.0, mu=0.5, r_obj=1.5)["5-point"]
    assert r[3] == paper_value("K5_min_Ta1")
    assert r[4] == pytest.approx(float(kr.K_at_R_min))
    assert r[5] == pytest.approx(float(kr.K_at_R_min) / paper_value("K5_min_Ta1") - 1)
    assert len(t.rows) == len(stored_table()["rows"])


def test_design_table_holds_the_design():
    d = {Ta: design(Ta=Ta, mu=0.5, r_obj=1.5, n_k=51) for Ta in (1.0,)}
    t = bt.design_table(d)
    m = d[1.0].grasp_types["3-point"]
    row = next(r for r in t.rows if r[1] == "3-point")
    assert row[2:] == [m.K_min, m.K_max, m.K_opt, m.S_max]


def test_k_ranges_table_marks_the_negative_stiffness():
    t = bt.k_ranges_table()
    row = next(r for r in t.rows if r[0] == "4-point")
    assert row[1] < 0 and "not a spring" in row[3]
    assert next(r for r in t.rows if r[0] == "2-point")[1] is None


def test_every_book_table_has_units_or_is_text():
    """A numeric column names its unit unless it is a count, a ratio or a fraction."""
    for t in (bt.k_ranges_table(), bt.size_limits(), bt.r_bounds_table(), bt.consistency()):
        for c in t._cols:
            if c.align == "right" and isinstance(c.fmt, str) and c.fmt[-1] in "fg" and c.unit is None:
                assert re.search(r"R|ratio|/|error|K/Ta", c.name), c.name

"""springgrasp.book.table: the three renderings of a Table hold the same cells; quote rounds and glues."""
from __future__ import annotations

import pytest

from springgrasp.book.table import Column, Table, format_value, quote


def _table() -> Table:
    return Table([Column("grasp", align="left"), Column("K_min", "N m/rad", ".3f"), Column("rel", fmt="+.1%")],
                 [["3-point", 2.41147, -0.55], ["4-point", None, 0.1]], caption="c", notes="n")


def test_three_renderings_hold_the_same_cells():
    t = _table()
    assert t.cells == [["3-point", "2.411", "-55.0%"], ["4-point", "-", "+10.0%"]]
    text = repr(t)
    assert "K_min [N m/rad]" in text and "2.411" in text and text.splitlines()[0] == "c"
    html = t._repr_html_()
    assert "<table" in html and "K<sub>min</sub>" in html and "[N m/rad]" in html
    assert "\u221255.0%" in html  # typographic minus in numbers
    md = t._repr_markdown_()
    rows = [line for line in md.splitlines() if line.startswith("|")]
    # a unit does not break across lines: no-break spaces inside it
    assert rows[0] == "| grasp | $K_{min}$ [N\u00a0m/rad] | rel |"
    assert rows[1] == "|:---|---:|---:|"
    assert rows[2] == "| 3-point | 2.411 | -55.0% |"


def test_no_latex_repr():
    """myst-nb renders text/latex as a displayed equation: a table must offer Markdown instead."""
    assert not hasattr(_table(), "_repr_latex_")


def test_a_row_of_the_wrong_length_is_refused():
    with pytest.raises(ValueError, match="2 values for 3 columns"):
        Table([Column("a"), Column("b"), Column("c")], [[1, 2]])


def test_format_value():
    assert format_value(None) == "-"
    assert format_value(float("nan"), ".2f") == "-"
    assert format_value(True) == "yes"
    assert format_value(3, "d") == "3"
    assert format_value(0.12345, ".2%") == "12.35%"


def test_quote_rounds_lists_and_refuses_bad_names():
    q = quote({"a": 8.890908071028871, "n": 11520, "s": "x"}, {"a": ".2f", "n": ",d"})
    assert q == {"a": 8.89091, "n": 11520, "s": "x"}
    assert repr(q) == "a = 8.89\nn = 11,520\ns = x"
    with pytest.raises(ValueError, match="identifier"):
        quote({"a b": 1.0})
    with pytest.raises(TypeError):
        quote({"a": [1, 2]})

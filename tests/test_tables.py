"""springgrasp.book.table (the Table renderings, quote) and springgrasp.book
(each table the book shows holds the library's values)."""
from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

import springgrasp as sg
from springgrasp import book as bt
from springgrasp.design import design
from springgrasp.replication import paper_value, stored_table
from springgrasp.book.table import Column, Table, format_value, quote

ROOT = Path(__file__).resolve().parent.parent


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
    assert rows[0] == "| grasp | $K_{min}$ [N m/rad] | rel |"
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


# ------------------------------------------------------------------------------ the book's tables
def _rendered_tables() -> int:
    n = 0
    for path in sorted((ROOT / "book").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.cell_type == "code" and "remove-cell" not in cell.metadata.get("tags", []):
                n += sum("text/html" in o.get("data", {}) and "sg-table" in o["data"]["text/html"]
                         for o in cell.get("outputs", []))
    return n


def test_the_book_shows_at_least_twenty_tables_of_results():
    assert _rendered_tables() >= 20


def test_the_results_chapters_fold_their_code_and_the_guide_does_not():
    folded = {"intro", "statics", "bifurcations", "metric", "example", "fingers", "replication", "simulation"}
    for path in sorted((ROOT / "book").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        for i, cell in enumerate(nb.cells):
            if cell.cell_type != "code":
                continue
            tags = cell.metadata.get("tags", [])
            if "remove-cell" in tags:
                continue
            if path.stem in folded:
                assert "hide-input" in tags, f"{path.name} cell {i} is not folded"
            elif path.stem == "designer":
                assert "hide-input" not in tags, f"{path.name} cell {i} is folded"


# ------------------------------------------------------------------------------ the drift gate
def _small_notebook(tmp_path: Path) -> tuple[Path, int]:
    """The replication report cut to its first table (a copy in tmp_path) and that cell's index."""
    nb = nbformat.read(ROOT / "book" / "replication.ipynb", as_version=4)
    i = next(i for i, c in enumerate(nb.cells)
             if c.cell_type == "code" and "nbval-check-output" in c.metadata.get("tags", []))
    nb.cells = nb.cells[: i + 1]
    path = tmp_path / "gate.ipynb"
    nbformat.write(nb, path)
    return path, i


def _nbval(path: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval-lax",
                           "--nbval-current-env", str(path)], capture_output=True, text=True, cwd=path.parent,
                          timeout=300)


def test_the_drift_gate_passes_the_stored_table_and_fails_a_perturbed_digit(tmp_path):
    path, i = _small_notebook(tmp_path)
    ok = _nbval(path)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    nb = nbformat.read(path, as_version=4)
    out = next(o for o in nb.cells[i].outputs if "text/plain" in o.get("data", {}))
    text = out["data"]["text/plain"]
    assert "8.891" in text
    out["data"]["text/plain"] = text.replace("8.891", "8.892", 1)  # one stored digit of the model's K
    nbformat.write(nb, path)
    bad = _nbval(path)
    assert bad.returncode != 0, "a perturbed stored number passed the drift gate"
    assert "8.892" in bad.stdout or "mismatch" in bad.stdout.lower()


def test_the_latex_builder_gets_a_real_table(tmp_path):
    """myst-nb ranks text/markdown above text/plain for the latex builder (text/html is not
    among its types): with the book's nb_render_markdown_format a Table output becomes a LaTeX
    table, not a verbatim print-out."""
    t = Table([Column("grasp", align="left"), Column("K_opt", "N m/rad", ".3f")], [["3-point", 2.5806]])
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("t")
    cell.outputs = [nbformat.v4.new_output("execute_result", execution_count=1, data={
        "text/plain": repr(t), "text/html": t._repr_html_(), "text/markdown": t._repr_markdown_()})]
    nb.cells = [nbformat.v4.new_markdown_cell("# T"), cell]
    nbformat.write(nb, tmp_path / "index.ipynb")
    import yaml

    fmt = yaml.safe_load((ROOT / "_config.yml").read_text())["sphinx"]["config"]["nb_render_markdown_format"]
    assert fmt == "myst"  # CommonMark, myst-nb's default, has no tables
    (tmp_path / "conf.py").write_text(f'extensions = ["myst_nb"]\nnb_execution_mode = "off"\n'
                                      f'nb_render_markdown_format = "{fmt}"\n'
                                      f'myst_enable_extensions = ["dollarmath", "amsmath"]\n')
    run = subprocess.run([sys.executable, "-m", "sphinx", "-b", "latex", "-q", str(tmp_path), str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    tex = next((tmp_path / "out").glob("*.tex")).read_text()
    assert re.search(r"\\begin\{(tabulary|tabular|longtable)\}", tex), "no table environment"
    assert "2.581" in tex and "3\\sphinxhyphen{}point" in tex
    assert "sg-table" not in tex  # not the HTML

"""The book's notebooks: at least twenty tables of results, folded code in the results chapters, the
drift gate passes a stored table and fails a perturbed digit, the LaTeX builder gets a real table."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

import springgrasp as sg
from springgrasp.book.table import Column, Table


ROOT = Path(__file__).resolve().parent.parent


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


@pytest.mark.slow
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


@pytest.mark.slow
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

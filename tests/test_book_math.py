"""No control character inside the book's math.

A TeX command whose backslash Python or JSON reads as an escape (``\\theta`` as a tab
and ``heta``, ``\\nu`` as a newline, ``\\beta`` as a backspace, ``\\rho`` as a
carriage return, ``\\frac`` as a form feed) renders as a broken formula ("heta2").
This test scans the math of the sources (Markdown pages, Markdown cells and cell
captions of the notebooks, the library's table and caption texts are plain text)
and, when the book has been built, the math of the built HTML pages and of the
LaTeX source of the PDF.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
#: C0 control characters but the newline (a formula may span lines), and DEL.
CONTROL = re.compile(r"[\x00-\x09\x0b-\x1f\x7f]")
#: $...$, $$...$$ and the amsmath environments of the Markdown sources.
MATH_MD = re.compile(r"\$\$.+?\$\$|\$[^$\n]+?\$|\\begin\{(\w+\*?)\}.+?\\end\{\1\}", re.S)
#: MathJax delimiters of the HTML pages.
MATH_HTML = re.compile(r"\\\(.+?\\\)|\\\[.+?\\\]", re.S)


def _md_sources() -> list[tuple[str, str]]:
    out = [(p.name, p.read_text(encoding="utf-8")) for p in sorted(BOOK.glob("*.md"))]
    for path in sorted(BOOK.glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for i, cell in enumerate(nb["cells"]):
            if cell["cell_type"] == "markdown":
                out.append((f"{path.name} cell {i}", "".join(cell["source"])))
            fig = cell.get("metadata", {}).get("mystnb", {}).get("figure", {})
            if "caption" in fig:
                out.append((f"{path.name} cell {i} caption", fig["caption"]))
    return out


def _bad(pattern: re.Pattern, sources: list[tuple[str, str]]) -> list[str]:
    bad = []
    for where, text in sources:
        for m in pattern.finditer(text):
            c = CONTROL.search(m.group(0))
            if c:
                bad.append(f"{where}: {m.group(0)[:60]!r} (U+{ord(c.group(0)):04X})")
    return bad


def test_control_character_is_found() -> None:
    # the check itself: a \theta read as a tab is caught, a clean formula is not
    assert _bad(MATH_MD, [("x", "a $\theta_2$ b")])
    assert not _bad(MATH_MD, [("x", "a $\\theta_2$ b\tc")])
    assert _bad(MATH_HTML, [("x", "<span>\\(\theta_2\\)</span>")])


def test_no_control_character_in_source_math() -> None:
    assert _bad(MATH_MD, _md_sources()) == []


def test_no_control_character_in_built_math() -> None:
    pages = sorted((ROOT / "_build" / "html" / "book").glob("*.html"))
    tex = sorted((ROOT / "_build" / "pdf-src" / "_build" / "latex").glob("*.tex"))
    if not pages and not tex:
        pytest.skip("the book is not built (tools/build_book.sh, tools/build_pdf.sh)")
    sources = [(p.name, p.read_text(encoding="utf-8")) for p in pages]
    assert _bad(MATH_HTML, sources) == []
    tex_sources = [(p.name, p.read_text(encoding="utf-8")) for p in tex]
    assert _bad(re.compile(r"\\\(.+?\\\)|\\\[.+?\\\]|\\begin\{equation\*?\}.+?\\end\{equation\*?\}", re.S),
                tex_sources) == []


def test_tagged_equations_are_environments() -> None:
    # a \tag inside $$...$$ becomes \tag inside Sphinx's split in the PDF, which LaTeX refuses
    # ("\tag not allowed here"): a tagged equation is an amsmath environment (equation*)
    bad = [where for where, text in _md_sources()
           if re.search(r"\$\$(?:(?!\$\$).)*\\tag\{(?:(?!\$\$).)*\$\$", text, re.S)]
    assert bad == []

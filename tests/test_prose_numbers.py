"""No result is typed into the book's prose.

Every number the Markdown cells of ``book/*.ipynb`` quote as a result must be
pasted in by myst-nb's ``{glue:text}`` role from a value the notebook computed
or read from the library's stored data (so the drift gate sees it and a changed
result changes the sentence).  This test finds *result-like* numbers typed into
Markdown and fails on them.

Result-like: a number with a decimal point, a percentage, an integer of two or
more digits, or any number after ``=``, ``\\approx``, ``<``, ``>``, ``\\le``,
``\\ge``.  Not checked: displayed equations, inline code, roles (``{glue:text}``,
``{ref}``, ``{doc}``, ``{cite}``), link targets, and references to equations,
figures, sections and tables of the paper.

Allowed, because they are not results of this book: the values the paper prints
(:func:`springgrasp.replication.paper_values`), the parameters of Table 1
(:data:`springgrasp.TABLE1`), the inputs of Sections 4 and 5 (the paper's
``Ta``, ``mu``, ``r_obj``), and the small explicit list :data:`ALLOWED` below.
"""
from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import springgrasp as sg
from springgrasp.replication import paper_values, section5_inputs

BOOK = Path(__file__).resolve().parent.parent / "book"

#: Numbers that are neither results nor paper values, with why.
ALLOWED = {
    0.0: "zero (d = 0, theta1 = 0, ...)",
    1.0: "one (unit Ta, branch +1, ...)",
    2.0: "two (2-point grasp, factor 2, ...)",
    0.2: "the paper's other friction coefficient (Section 4.2, Fig. 10)",
    180.0: "half a turn (a gamma zero of 180 deg)",
    0.99: "the threshold of a near-optimal plateau (S >= 0.99 S_max)",
    12.0: "the variance factor of a uniform error (a sqrt(n/12))",
    200.0: "the resolution of the stored area grids (200 x 200)",
}
#: Percentages that are tolerances, not results.
ALLOWED_PERCENT = {2.0: "the closest tolerance of the convention search (within 2 %)"}

_REF = re.compile(
    r"(?:Eqs?\.|Equations?|Figs?\.|Figures?|Sections?|Tables?|Cases?)\s*"
    r"\(?[0-9]+[a-z']*\)?(?:\s*(?:-|–|,|and|to)\s*\(?[0-9]+[a-z']*\)?)*"
)
_NUMBER = re.compile(r"(?<![\w.])([-+−]?)(\d{1,3}(?:,\d{3})+|\d+)(\.\d+)?(\s*(?:\\?%|percent))?")
_AFTER_RELATION = re.compile(r"(?:=|\\approx|≈|<|>|\\le|\\ge|\\leq|\\geq|\\times)\s*\{?[-+−]?\s*$")


def allowed_values() -> set[float]:
    """The numbers that may be typed: paper values, Table 1, the paper's inputs, :data:`ALLOWED`."""
    vals: set[float] = set(ALLOWED)
    pv = paper_values()
    for row in pv["k_bounds"]:
        vals |= {abs(row["value"]), row["Ta"]}
    for row in pv["k_optimum"]:
        vals |= {row["low"], row["high"], row["Ta"]}
    vals |= {abs(float(v)) for v in section5_inputs().values()}
    vals |= {abs(float(v)) for v in sg.TABLE1.to_dict().values()}
    return vals


def _strip(md: str) -> str:
    md = re.sub(r"\\begin\{(equation\*?|align\*?)\}.*?\\end\{\1\}", " ", md, flags=re.S)
    md = re.sub(r"\$\$.*?\$\$", " ", md, flags=re.S)
    md = re.sub(r"```.*?```", " ", md, flags=re.S)
    md = re.sub(r"`[^`]*`", " ", md)                      # inline code and role contents
    md = re.sub(r"\]\([^)]*\)", "]", md)                   # link targets
    md = re.sub(r"^\([\w-]+\)=\s*$", " ", md, flags=re.M)  # labels
    md = re.sub(r"^:{3,}.*$", " ", md, flags=re.M)         # directive fences
    md = _REF.sub(" ", md)
    md = re.sub(r"\b[0-9]+-point\b", " ", md)              # grasp types
    md = re.sub(r"[A-Za-z_\\]+[0-9]+\b", " ", md)          # names like R5min, H3, f4
    md = re.sub(r"_\{?[0-9]+\}?|\^\{?[0-9]+\}?", " ", md)   # sub/superscripts
    return md


def typed_numbers(md: str, allowed: set[float] | None = None) -> list[str]:
    """The result-like numbers typed into one Markdown text (with a little context)."""
    allowed = allowed_values() if allowed is None else allowed
    text = _strip(md)
    found = []
    for m in _NUMBER.finditer(text):
        sign, whole, frac, pct = m.groups()
        value = float(whole.replace(",", "") + (frac or ""))
        before = text[max(0, m.start() - 12):m.start()]
        result_like = bool(frac or pct or "," in whole or len(whole) >= 2 or _AFTER_RELATION.search(before))
        if not result_like:
            continue
        if pct and value in ALLOWED_PERCENT:
            continue
        if not pct and not frac and "," not in whole and value in allowed:
            continue
        if frac and not pct and value in allowed:
            continue
        context = " ".join(text[max(0, m.start() - 30):m.end() + 20].split())
        found.append(f"{m.group(0).strip()!r} in '...{context}...'")
    return found


def offenders() -> dict[str, list[str]]:
    allowed = allowed_values()
    out: dict[str, list[str]] = {}
    for path in sorted(BOOK.glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for i, cell in enumerate(nb["cells"]):
            if cell["cell_type"] != "markdown":
                continue
            hits = typed_numbers("".join(cell["source"]), allowed)
            if hits:
                out[f"{path.name} cell {i}"] = hits
    return out


def test_the_detector_finds_typed_results():
    assert typed_numbers("the model gives 8.89-9.45 N m/rad") == [
        "'8.89' in '...the model gives 8.89-9.45 N m/rad...'",
        "'9.45' in '...the model gives 8.89-9.45 N m/rad...'",
    ]
    assert len(typed_numbers("picks $K = 6$, which keeps 0.91 of the best area")) == 2
    assert len(typed_numbers("3 % to 11 % above them; 11,520 readings")) == 3


def test_the_detector_allows_paper_values_references_and_glue():
    text = ("Eqs. (49)-(54) and Fig. 16 of Section 5 give 0.8097 at $T_a = 1.5$ N m, "
            "Table 1's $\\psi = 120°$ and $\\mu = 0.2$; the 5-point grasp; {glue:text}`k5_min:.2f`; "
            "\\begin{equation*}K = 42.5\\tag{11}\\end{equation*}")
    assert typed_numbers(text) == []


def test_no_result_is_typed_into_the_books_markdown():
    found = offenders()
    assert not found, "numbers typed into Markdown (glue them from computed values):\n" + "\n".join(
        f"{where}: {hit}" for where, hits in found.items() for hit in hits)


if __name__ == "__main__":
    for where, hits in offenders().items():
        for hit in hits:
            print(f"{where}: {hit}")
    sys.exit(0)

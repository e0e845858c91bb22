"""Tables of results for the book, and the numbers its prose quotes.

:class:`Table` holds rows of values with typed, unit-carrying columns and
renders them three ways: ``_repr_html_`` (the HTML book and JupyterLab),
``_repr_markdown_`` (a MyST pipe table: myst-nb renders it as a real table in
builders that rank ``text/markdown`` above ``text/html``, e.g. the LaTeX/PDF
builder) and a fixed-format plain-text repr (a terminal, and the reference the
notebook drift gate compares).  A table has no ``_repr_latex_`` on purpose:
myst-nb renders ``text/latex`` as a displayed equation, not as a table.

:func:`quote` pastes computed values into the prose: each value is glued
(myst-nb ``glue``) under its name, for a ``{glue:text}`name:.3f``` role in a
Markdown cell, and listed with a fixed format so that the drift gate sees it.

The tables the chapters show are built by the functions of
:mod:`springgrasp.book`.
"""
from __future__ import annotations

import html
import math
import numbers
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

__all__ = ["Column", "Table", "Quoted", "quote", "format_value"]

_GREEK = {
    "alpha": "α", "beta": "β", "gamma": "γ", "delta": "δ", "theta": "θ", "mu": "μ",
    "phi": "φ", "psi": "ψ", "tau": "τ", "Delta": "Δ",
}
_GREEK_TEX = {k: "\\" + k for k in _GREEK}


def format_value(value: Any, fmt: str | Callable[[Any], str] | None = None, missing: str = "-") -> str:
    """One cell's text: ``value`` formatted by ``fmt``; ``missing`` for None or NaN.

    Parameters
    ----------
    value : object
        A number, a string, a bool or None.
    fmt : str or callable, optional
        A format spec (``".4g"``, ``"+.1%"``) or a function of the value; strings
        and bools are shown as they are.
    missing : str
        Text for a missing value (None or NaN).
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return missing
    if isinstance(value, bool) or isinstance(value, str):
        return {True: "yes", False: "no"}.get(value, value) if isinstance(value, bool) else value
    if callable(fmt):
        return fmt(value)
    if isinstance(value, numbers.Number):
        return format(float(value) if not isinstance(value, numbers.Integral) else int(value), fmt or "")
    return str(value)


def _name_html(name: str) -> str:
    """``K_min`` -> K<sub>min</sub>, ``theta2`` -> θ<sub>2</sub>, ``mu`` -> μ."""
    out = []
    for word in re.split(r"(\s+|/|\(|\)|,)", name):
        m = re.fullmatch(r"([A-Za-z]+?)(\d*)(?:_\{?([\w.,+-]+)\}?)?", word)
        if not m or not word:
            out.append(html.escape(word))
            continue
        base, digits, sub = m.groups()
        base = _GREEK.get(base, base)
        sub = "".join(s for s in (digits, sub) if s)
        out.append(html.escape(base) + (f"<sub>{html.escape(sub)}</sub>" if sub else ""))
    return "".join(out)


def _name_tex(name: str) -> str:
    """``K_min`` -> $K_{min}$ for the Markdown/MyST table."""
    out = []
    for word in re.split(r"(\s+|/|\(|\)|,)", name):
        m = re.fullmatch(r"([A-Za-z]+?)(\d*)(?:_\{?([\w.,+-]+)\}?)?", word)
        if not m or not word:
            out.append(word)
            continue
        base, digits, sub = m.groups()
        sub = "".join(s for s in (digits, sub) if s)
        if base in _GREEK_TEX or sub:
            out.append(f"${_GREEK_TEX.get(base, base)}" + (f"_{{{sub}}}" if sub else "") + "$")
        else:
            out.append(word)
    return "".join(out)


@dataclass(frozen=True)
class Column:
    """One column: its name, its unit (None: dimensionless or text) and format.

    ``name`` is plain text; ``X_sub`` is shown with a subscript and the names of
    Greek letters (``theta2``, ``mu``) as the letters in HTML and Markdown.
    ``fmt`` is a format spec or a function of the value; ``align`` is ``"right"``
    (numbers, the default) or ``"left"``.
    """

    name: str
    unit: str | None = None
    fmt: str | Callable[[Any], str] | None = None
    align: str = "right"

    def header(self) -> str:
        return self.name + (f" [{self.unit}]" if self.unit else "")


def _minus(text: str) -> str:
    """Typographic minus signs for HTML (numbers only)."""
    return re.sub(r"(?<![\w.])-(?=\d|∞|inf)", "\u2212", text)


@dataclass
class Table:
    """Rows of values under :class:`Column` headers, for reading.

    Parameters
    ----------
    columns : sequence of Column or str
        The columns (a string is a left-aligned text column of that name).
    rows : iterable of sequences
        One value per column in each row (None: missing, shown as ``-``).
    caption : str, optional
        A sentence above the table.
    notes : str, optional
        A sentence below it (e.g. what a column means).
    """

    columns: Sequence[Column | str]
    rows: Iterable[Sequence[Any]]
    caption: str | None = None
    notes: str | None = None
    _cols: list[Column] = field(init=False, repr=False)
    _cells: list[list[str]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._cols = [c if isinstance(c, Column) else Column(c, align="left") for c in self.columns]
        self.rows = [list(r) for r in self.rows]
        for r in self.rows:
            if len(r) != len(self._cols):
                raise ValueError(f"a row has {len(r)} values for {len(self._cols)} columns: {r!r}")
        self._cells = [[format_value(v, c.fmt) for v, c in zip(r, self._cols)] for r in self.rows]

    @property
    def cells(self) -> list[list[str]]:
        """The formatted text of every cell, row by row."""
        return [list(r) for r in self._cells]

    def column(self, name: str) -> list[Any]:
        """The values of the column called ``name``.

        Parameters
        ----------
        name : str
            A column name as given.
        """
        i = [c.name for c in self._cols].index(name)
        return [r[i] for r in self.rows]

    # ------------------------------------------------------------------ renderings
    def to_text(self) -> str:
        """Fixed-width plain text (the drift gate's reference)."""
        heads = [c.header() for c in self._cols]
        widths = [max([len(h)] + [len(r[i]) for r in self._cells]) for i, h in enumerate(heads)]

        def line(cells: Sequence[str]) -> str:
            parts = [s.rjust(w) if c.align == "right" else s.ljust(w) for s, w, c in zip(cells, widths, self._cols)]
            return "  ".join(parts).rstrip()

        out = [self.caption] if self.caption else []
        out += [line(heads), "  ".join("-" * w for w in widths)]
        out += [line(r) for r in self._cells]
        if self.notes:
            out.append(self.notes)
        return "\n".join(out)

    def __repr__(self) -> str:
        return self.to_text()

    def _repr_pretty_(self, p: Any, cycle: bool) -> None:
        p.text(self.to_text())

    def _repr_html_(self) -> str:
        def th(c: Column) -> str:
            unit = f'<br><span class="sg-unit">[{html.escape(c.unit)}]</span>' if c.unit else ""
            return f'<th class="sg-{c.align}">{_name_html(c.name)}{unit}</th>'

        # Short text columns (labels) do not wrap; long ones (reasons, notes) do.
        short = [c.align == "right" or max([len(c.header())] + [len(r[i]) for r in self._cells]) <= 32
                 for i, c in enumerate(self._cols)]

        def cls(i: int) -> str:
            return f"sg-{self._cols[i].align}" + (" sg-nowrap" if short[i] else "")

        out = ['<div class="sg-table-wrap"><table class="sg-table">']
        if self.caption:
            out.append(f"<caption>{html.escape(self.caption)}</caption>")
        out.append("<thead><tr>" + "".join(th(c) for c in self._cols) + "</tr></thead><tbody>")
        for r in self._cells:
            out.append("<tr>" + "".join(
                f'<td class="{cls(i)}">{_minus(html.escape(s)) if c.align == "right" else html.escape(s)}</td>'
                for i, (s, c) in enumerate(zip(r, self._cols))) + "</tr>")
        out.append("</tbody></table>")
        if self.notes:
            out.append(f'<p class="sg-table-notes">{html.escape(self.notes)}</p>')
        out.append("</div>")
        return "\n".join(out)

    def _repr_markdown_(self) -> str:
        def esc(s: str) -> str:
            return s.replace("|", "\\|")

        # a unit never breaks across lines (no-break spaces inside it; the PDF's table headers)
        heads = [esc(_name_tex(c.name) + (f" [{c.unit.replace(' ', chr(0xA0))}]" if c.unit else "")) for c in self._cols]
        out = [f"**{esc(self.caption)}**", ""] if self.caption else []
        out.append("| " + " | ".join(heads) + " |")
        out.append("|" + "|".join("---:" if c.align == "right" else ":---" for c in self._cols) + "|")
        out += ["| " + " | ".join(esc(s) for s in r) + " |" for r in self._cells]
        if self.notes:
            out += ["", esc(self.notes)]
        return "\n".join(out)


class Quoted(dict):
    """The values :func:`quote` glued, by name; its repr lists them with fixed formats."""

    formats: dict[str, str]

    def __repr__(self) -> str:
        return "\n".join(f"{k} = {format_value(v, self.formats.get(k))}" for k, v in self.items())

    def _repr_pretty_(self, p: Any, cycle: bool) -> None:
        p.text(repr(self))


def _rounded(value: Any) -> Any:
    """Python scalars; floats rounded to 6 significant digits (stable stored text)."""
    if hasattr(value, "ndim") and getattr(value, "ndim") == 0:
        value = value.item()
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        v = float(value)
        return v if not math.isfinite(v) else float(f"{v:.6g}")
    raise TypeError(f"cannot quote {value!r}: a number, a string, a bool or None")


def quote(values: Mapping[str, Any], formats: Mapping[str, str] | None = None, display: bool = False) -> Quoted:
    """Glue computed values for ``{glue:text}`` roles in the prose, and list them.

    Each value is glued by :func:`myst_nb.glue` under its name (floats rounded
    to 6 significant digits, so that the stored record does not change with the
    last bits of a computation); the prose formats it (``{glue:text}`name:.2f```).
    The returned :class:`Quoted` shows every value with ``formats[name]`` (by
    default ``.6g``): a cell that ends with it and is tagged
    ``nbval-check-output`` puts every quoted number under the drift gate.

    Parameters
    ----------
    values : mapping
        Name -> value (a number or a short string); names are the glue keys.
    formats : mapping, optional
        Name -> format spec of the listing.
    display : bool
        Also display each value where glued (default: no).
    """
    try:
        from myst_nb import glue
    except ImportError:  # outside a book build: only the listing
        glue = None
    out = Quoted()
    out.formats = {k: ".6g" for k in values}
    out.formats.update(formats or {})
    for name, value in values.items():
        if not re.fullmatch(r"[A-Za-z_][\w-]*", name):
            raise ValueError(f"a glue name must be an identifier, got {name!r}")
        v = _rounded(value)
        out[name] = v
        if glue is not None:
            glue(name, v, display=display)
    return out

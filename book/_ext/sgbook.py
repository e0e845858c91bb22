"""Sphinx extension of the springgrasp book: the paper's numbering, numbered captions, lists.

* **Chapter numbers of the paper.** The chapters on the paper's sections are
  numbered as the paper's sections (2-5: the paper's Section 1 is its
  introduction, the book's root page); the chapters beyond the paper are
  lettered (A, B, ...). Section and figure numbers follow (Fig. 4.3 is the third
  figure of the chapter on the paper's Section 4). ``sgbook_chapter_offset``
  (default 1) is added to the numbers of the first numbered part;
  ``sgbook_lettered_from`` (default 5 before the offset) and higher are lettered.
  The PDF gets the same numbers (``\\setcounter{chapter}`` and ``\\Alph``, see
  ``latex_elements`` in ``_config.yml``).
* **Every output figure and table numbered and captioned.** A code cell's image
  output must carry a caption (cell metadata ``mystnb: figure: caption``); a
  table of :class:`springgrasp.tables.Table` takes the caption of its cell
  metadata or, if there is none, its own caption, and becomes a numbered
  *table* (``Table 4.1``), captioned above. An output figure or table without
  a caption is a build warning (the book is built with ``-W``). The image's
  alternative text is its caption.
* ``{list-of-figures}`` (a directive): the numbered figures and tables of the
  book, in reading order, linked; ``\\listoffigures`` and ``\\listoftables`` in
  the PDF.
* ``sgpaper``: a pybtex style that numbers the bibliography as the paper's
  reference list (the entry's ``paperref`` field), keeps the titles' case and
  prints an entry without a year without "n.d.".
"""
from __future__ import annotations

import html
import re
import string

from docutils import nodes
from docutils.parsers.rst import Directive
from sphinx.transforms import SphinxTransform
from sphinx.util import logging

logger = logging.getLogger(__name__)

SG_TABLE_CLASS = "sg-table"
_CAPTION_HTML = re.compile(r"<caption>(.*?)</caption>\s*", re.S)


class sg_table(nodes.General, nodes.Element):
    """A numbered, captioned table output (its content: the output's mime bundle)."""


class list_of_figures(nodes.General, nodes.Element):
    """Placeholder, filled in at doctree-resolved."""


def _has_sg_table(node: nodes.Element) -> bool:
    return any(isinstance(n, nodes.raw) and '<table class="sg-table">' in n.astext()
               for n in node.findall(nodes.raw))


def _has_image(node: nodes.Element) -> bool:
    return any(True for _ in node.findall(nodes.image))


def _strip_table_caption(bundle: nodes.Element) -> str | None:
    """Remove a Table's own caption from every rendering in ``bundle``; return its text."""
    found = None
    for raw in list(bundle.findall(nodes.raw)):
        text = raw.astext()
        m = _CAPTION_HTML.search(text)
        if m and '<table class="sg-table">' in text:
            found = html.unescape(m.group(1))
            new = _CAPTION_HTML.sub("", text, count=1)
            raw.parent.replace(raw, nodes.raw(new, new, format=raw.get("format", "html")))
    if found:
        # the Markdown rendering: a first paragraph that is the bold caption
        for container in bundle.findall(nodes.container):
            if container.get("mime_type") != "text/markdown":
                continue
            for para in list(container.findall(nodes.paragraph)):
                if (len(para.children) == 1 and isinstance(para[0], nodes.strong)
                        and para.astext().strip() == found.strip()):
                    para.parent.remove(para)
    return found


class NumberOutputs(SphinxTransform):
    """Wrap each table output in a numbered :class:`sg_table`; check that figures have captions."""

    default_priority = 700

    def apply(self) -> None:
        docname = self.env.docname
        count = 0
        for cell_out in list(self.document.findall(
                lambda n: isinstance(n, nodes.container) and n.get("nb_element") == "cell_code_output")):
            for child in list(cell_out.children):
                count += 1
                is_fig = isinstance(child, nodes.figure)
                bundle = child
                if _has_sg_table(bundle):
                    own = _strip_table_caption(bundle)
                    if is_fig:
                        caption = next(iter(child.findall(nodes.caption)), None)
                        node = sg_table("", classes=["sg-table-figure"], ids=list(child["ids"]),
                                        names=list(child["names"]))
                        for c in list(child.children):
                            if not isinstance(c, nodes.caption):
                                node += c
                        if caption is None and own:
                            caption = nodes.caption(own, own)
                    else:
                        node = sg_table("", bundle.deepcopy(), classes=["sg-table-figure"])
                        caption = nodes.caption(own, own) if own else None
                    if caption is None:
                        logger.warning("a table output without a caption (cell metadata mystnb.figure.caption)",
                                       location=child, type="sgbook", subtype="caption")
                        continue
                    node.insert(0, caption)
                    if not node["ids"]:
                        node["ids"].append(f"tab-{docname.split('/')[-1]}-{count}")
                    for fid in node["ids"]:
                        self.document.ids[fid] = node
                    node.source, node.line = child.source, child.line
                    cell_out.replace(child, node)
                elif _has_image(bundle):
                    if not is_fig or not any(True for _ in child.findall(nodes.caption)):
                        if not _is_widget(bundle):
                            logger.warning("a figure output without a caption (cell metadata mystnb.figure.caption)",
                                           location=child, type="sgbook", subtype="caption")
                        continue
                    caption = next(iter(child.findall(nodes.caption)))
                    if not child["ids"]:
                        child["ids"].append(f"fig-{docname.split('/')[-1]}-{count}")
                        self.document.ids[child["ids"][0]] = child
                    alt = re.sub(r"\s+", " ", caption.astext()).strip()
                    for img in child.findall(nodes.image):
                        img["alt"] = alt


def _is_widget(bundle: nodes.Element) -> bool:
    return any(c.get("mime_type") == "application/vnd.jupyter.widget-view+json"
               for c in bundle.findall(nodes.container))


# ---------------------------------------------------------------------- numbering
def _letter(n: int) -> str:
    return string.ascii_uppercase[n - 1]


def shift_numbers(app, env) -> list[str]:
    offset = app.config.sgbook_chapter_offset
    lettered = app.config.sgbook_lettered_from

    def new(first):
        return _letter(first - lettered + 1) if first >= lettered else first + offset

    changed = []
    for docname, secnums in env.toc_secnumbers.items():
        if not secnums:
            continue
        firsts = {v[0] for v in secnums.values() if v}
        if not firsts or not all(isinstance(f, int) for f in firsts):
            continue
        for anchor, num in list(secnums.items()):
            if num:
                secnums[anchor] = (new(num[0]), *num[1:])
        # the same numbers on the entries of the tables of contents (the sidebar)
        for ref in env.tocs[docname].findall(nodes.reference):
            num = ref.get("secnumber")
            if num and isinstance(num[0], int) and num[0] in firsts:
                ref["secnumber"] = (new(num[0]), *num[1:])
        title = env.titles.get(docname)
        num = title.get("secnumber") if title is not None else None
        if num and isinstance(num[0], int) and num[0] in firsts:
            title["secnumber"] = (new(num[0]), *num[1:])
        for figtype, figs in env.toc_fignumbers.get(docname, {}).items():
            for fid, num in list(figs.items()):
                if num and isinstance(num[0], int) and num[0] in firsts:
                    figs[fid] = (new(num[0]), *num[1:])
        changed.append(docname)
    return changed


# ---------------------------------------------------------------------- sg_table writers
def visit_sg_table_html(self, node):
    self.visit_figure(node)


def depart_sg_table_html(self, node):
    self.depart_figure(node)


def visit_sg_table_latex(self, node):
    caption = next(iter(node.findall(nodes.caption)), None)
    # a smaller type: the tables of results are wide, and their cells hold words that do not break
    self.body.append("\n\\par\\begingroup\\begin{sphinxuseclass}{sgtable}\\centering\n")
    if caption is not None:
        self.body.append("\\captionof{table}{")
        for c in caption.children:
            c.walkabout(self)
        self.body.append("}")
        for fid in node["ids"]:
            self.body.append(self.hypertarget(fid, anchor=False))
        self.body.append("\n")
    self.body.append("\\footnotesize\n")
    for c in node.children:
        if c is not caption:
            c.walkabout(self)
    self.body.append("\n\\end{sphinxuseclass}\\par\\endgroup\n")
    raise nodes.SkipNode


def _sg_table_title(node):
    cap = next(iter(node.findall(nodes.caption)), None)
    return cap.astext() if cap is not None else None


# ---------------------------------------------------------------------- list of figures
LATEX_LISTS = r"""
\makeatletter
\section*{Figures}\@starttoc{lof}
\section*{Tables}\@starttoc{lot}
\makeatother
"""


class ListOfFigures(Directive):
    has_content = False

    def run(self):
        return [list_of_figures("")]


def fill_list_of_figures(app, doctree, fromdocname):
    env = app.env
    for placeholder in list(doctree.findall(list_of_figures)):
        if app.builder.format == "latex":
            placeholder.replace_self(nodes.raw("", LATEX_LISTS, format="latex"))
            continue
        out = []
        for figtype, heading in (("figure", "Figures"), ("table", "Tables")):
            items = nodes.bullet_list(classes=["sg-list-of-figures"])
            for docname in _reading_order(env):
                doctree_d = env.get_doctree(docname)
                nums = env.toc_fignumbers.get(docname, {}).get(figtype, {})
                for node in doctree_d.findall(lambda n: isinstance(n, nodes.Element) and n.get("ids")
                                              and n["ids"][0] in nums):
                    if env.domains["std"].get_enumerable_node_type(node) != figtype:
                        continue
                    num = ".".join(map(str, nums[node["ids"][0]]))
                    cap = next(iter(node.findall(nodes.caption)), None)
                    text = cap.astext() if cap is not None else ""
                    text = re.sub(r"\s+", " ", text)
                    first = text if len(text) <= 160 else text[:160].rsplit(" ", 1)[0] + " ..."
                    label = ("Fig. " if figtype == "figure" else "Table ") + num
                    ref = nodes.reference("", "", internal=True,
                                          refuri=app.builder.get_relative_uri(fromdocname, docname)
                                          + "#" + node["ids"][0])
                    ref += nodes.strong(label, label)
                    para = nodes.paragraph()
                    para += ref
                    para += nodes.Text(" " + first)
                    items += nodes.list_item("", para)
            section = nodes.rubric(heading, heading)
            out += [section, items]
        placeholder.replace_self(out)


def _reading_order(env) -> list[str]:
    order: list[str] = []

    def walk(doc):
        if doc in order:
            return
        order.append(doc)
        for child in env.toctree_includes.get(doc, []):
            walk(child)

    walk(env.config.root_doc)
    return order


# ---------------------------------------------------------------------- re-exported names
def _import(dotted: str):
    import importlib
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except Exception:
            continue
        try:
            for attr in parts[i:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


def resolve_reexport(app, env, node, contnode):
    """A Python reference to a re-exported name (``springgrasp.k_ranges``) resolves to
    where the object is defined and documented (``springgrasp.stiffness.k_ranges``)."""
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"]
    candidates = [target]
    if node.get("py:module") and not target.startswith("springgrasp"):
        candidates.insert(0, f"{node['py:module']}.{target}")
    for name in candidates:
        if not name.startswith("springgrasp"):
            continue
        obj = _import(name)
        mod, qual = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
        if obj is None or not mod or not qual or f"{mod}.{qual}" == target:
            continue
        new = node.deepcopy()
        new["reftarget"] = f"{mod}.{qual}"
        found = env.get_domain("py").resolve_xref(env, node["refdoc"], app.builder, node["reftype"],
                                                  new["reftarget"], new, contnode)
        if found is not None:
            return found
    return None


# ---------------------------------------------------------------------- PDF title page
_TEX_ESCAPE = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
               "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}


def _tex(text: str) -> str:
    return "".join(_TEX_ESCAPE.get(ch, ch) for ch in str(text))


def _find_up(start, name):
    from pathlib import Path
    for d in [Path(start).resolve(), *Path(start).resolve().parents]:
        if (d / name).is_file():
            return d / name
    return None


def _names(people) -> str:
    out = []
    for a in people or []:
        out.append(a.get("name") or " ".join(x for x in (a.get("given-names"), a.get("family-names")) if x))
    return ", ".join(out)


def _release_date(cff_path) -> str:
    import datetime
    import subprocess
    try:
        out = subprocess.run(["git", "-C", str(cff_path.parent), "log", "-1", "--format=%cs"],
                             capture_output=True, text=True, timeout=20).stdout.strip()
    except Exception:
        out = ""
    return out or datetime.date.today().isoformat()


def title_page(cff_path) -> str:
    """The PDF's title page: title, authors, version, date, how to cite, from CITATION.cff."""
    import yaml
    cff = yaml.safe_load(cff_path.read_text(encoding="utf-8"))
    date = str(cff.get("date-released") or _release_date(cff_path))
    authors = _names(cff.get("authors"))
    version = cff.get("version", "")
    paper = (cff.get("references") or [{}])[0]
    cite = f"{authors} ({date[:4]}). {cff.get('title', '')}. Version {version}."
    if cff.get("doi"):
        cite += f" doi:{cff['doi']}."
    if cff.get("repository-code") or cff.get("url"):
        cite += f" {cff.get('repository-code') or cff.get('url')}"
    lic = cff.get("license", "")
    lic = ", ".join(lic) if isinstance(lic, list) else lic
    paper_cite = f"{_names(paper.get('authors'))}. {paper.get('title', '')}."
    return rf"""
\begin{{titlepage}}
\begin{{center}}
\vspace*{{2cm}}
{{\Huge\bfseries A metric to design spring stiffness of underactuated fingers: a replication\par}}
\vspace{{1.2cm}}
{{\Large {_tex(authors)}\par}}
\vspace{{0.8cm}}
{{\large springgrasp version {_tex(version)} \quad\textbullet\quad {_tex(date)}\par}}
\vspace{{1.2cm}}
{{\large A reproducible replication of\par}}
\vspace{{0.3cm}}
{{\large {_tex(paper_cite)}\par}}
\end{{center}}
\vfill
\noindent\textbf{{How to cite.}} {_tex(" ".join(str(cff.get("message", "")).split()))}\par
\vspace{{0.3cm}}
\noindent\hspace*{{1em}}\begin{{minipage}}{{0.92\linewidth}}\raggedright {_tex(cite)}\end{{minipage}}\par
\vspace{{0.3cm}}
\noindent\hspace*{{1em}}\begin{{minipage}}{{0.92\linewidth}}\raggedright {_tex(paper_cite)}\end{{minipage}}\par
\vspace{{0.5cm}}
\noindent{{\small License: {_tex(lic)}. The explorers and animations are live in the HTML
book and in the notebooks only; they are left out of this print.\par}}
\end{{titlepage}}
"""


def set_title_page(app, config):
    cff = _find_up(app.confdir, "CITATION.cff")
    if cff is None:
        return
    elements = dict(config.latex_elements or {})
    elements["maketitle"] = title_page(cff)
    config.latex_elements = elements


# ---------------------------------------------------------------------- bibliography
def _register_style() -> None:
    from pybtex.plugin import register_plugin
    from pybtex.style.formatting.plain import Style as Plain
    from pybtex.style.template import field, sentence

    class PaperOrder(Plain):
        """The paper's reference numbers (field ``paperref``); titles as written."""

        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            # BaseStyle binds the sorting and label styles' methods to the instance
            self.sort = self._paper_sort
            self.format_labels = self._paper_labels

        def _paper_sort(self, entries):
            def key(e):
                ref = e.fields.get("paperref", "")
                return (0, int(ref)) if ref.isdigit() else (-1, 0)
            return sorted(entries, key=key)

        def _paper_labels(self, sorted_entries):
            for e in sorted_entries:
                yield e.fields.get("paperref") or e.fields.get("label") or e.key

        def format_title(self, e, which_field, as_sentence=True):
            title = field(which_field)
            return sentence[title] if as_sentence else title

    try:
        register_plugin("pybtex.style.formatting", "sgpaper", PaperOrder)
    except Exception:  # already registered (a second build in one process)
        pass


def setup(app):
    _register_style()
    app.add_config_value("sgbook_chapter_offset", 1, "env")
    app.add_config_value("sgbook_lettered_from", 5, "env")
    app.add_enumerable_node(sg_table, "table", _sg_table_title,
                            html=(visit_sg_table_html, depart_sg_table_html),
                            latex=(visit_sg_table_latex, None),
                            text=(lambda s, n: None, lambda s, n: None))
    app.add_node(list_of_figures, html=(lambda s, n: None, lambda s, n: None),
                 latex=(lambda s, n: None, lambda s, n: None))
    app.add_directive("list-of-figures", ListOfFigures)
    app.add_transform(NumberOutputs)
    app.connect("env-get-updated", shift_numbers, priority=900)
    app.connect("doctree-resolved", fill_list_of_figures)
    app.connect("missing-reference", resolve_reexport)
    app.connect("config-inited", set_title_page)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}

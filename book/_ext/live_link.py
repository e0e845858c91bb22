"""A "run live in the browser" link at the top of each chapter whose notebook is in the live
book (tools/lite/notebooks.txt; the site is built into lite/ by tools/build_lite.sh).

The link is plain HTML added to the page body (HTML builders only: the PDF has none). It
points to lite/lab/index.html?path=NAME.ipynb, relative to the page; that path exists once
tools/build_lite.sh has run, and the link makes no Sphinx warning either way.
"""
from __future__ import annotations

from pathlib import Path

LISTING = Path(__file__).resolve().parents[2] / "tools" / "lite" / "notebooks.txt"


def live_notebooks() -> set[str]:
    """The docnames (``book/statics``) of the notebooks in the live book."""
    if not LISTING.is_file():
        return set()
    return {line.strip().removesuffix(".ipynb") for line in LISTING.read_text().splitlines()
            if line.strip() and not line.lstrip().startswith("#")}


def _add_link(app, pagename, templatename, context, doctree):
    if pagename not in app.config.live_notebooks or "body" not in context:
        return
    href = context["pathto"]("lite/lab/index.html", 1) + f"?path={Path(pagename).name}.ipynb"
    context["body"] = (
        f'<p class="live-link"><a class="reference external" href="{href}">'
        "Run this chapter live in the browser</a> (JupyterLite: Python and the explorers in this "
        "browser, nothing to install, no server; the first start loads Python and its packages "
        "(tens of megabytes) into the browser)</p>\n"
        + context["body"])


def setup(app):
    app.add_config_value("live_notebooks", live_notebooks(), "html")
    app.connect("html-page-context", _add_link)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}

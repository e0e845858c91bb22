"""Stage the book for its PDF build (tools/build_pdf.sh).

Writes a copy of the book into a staging directory (default _build/pdf-src/):
_toc.yml, book/ (without the offline JavaScript assets) with executed
notebooks, and a _config.yml that is the book's own with notebook execution
switched off (the staged notebooks already hold their outputs) and no
html_static_path (the offline JavaScript assets serve the HTML pages only).

Executed notebooks: the HTML build (tools/build_book.sh) executes every
notebook and myst-nb writes each executed notebook, with all its outputs, to
_build/jupyter_execute/. If every chapter's copy there is up to date (same
cells as the notebook in book/, newer than it and than every file of the
library under src/springgrasp/), those copies are staged; otherwise (or with --execute)
the notebooks of book/ are executed here, with the timeout of _config.yml.

Outputs that have no printed form are dropped from the staged notebooks:

* widget outputs (application/vnd.jupyter.widget-view+json): their figure lives
  in the widget state, their text/plain is a repr such as "VBox(children=...)";
* HTML outputs whose only other form is a default object repr such as
  "<IPython.core.display.HTML object>" (the JavaScript animation players).

Each is replaced by a line saying that it is live in the HTML book, after the first
frame of an animation (captioned, so that the print has every figure numbered).

Every other output (figures, printed numbers, tables, text/latex) is kept.

Usage: python tools/stage_pdf.py [--execute] [--out DIR]
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import sys
import time
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parent.parent
EXECUTED = ROOT / "_build" / "jupyter_execute"
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: The repr IPython prints for an object without a text form of its own.
DEFAULT_REPR = re.compile(r"^<[\w.]+ object( at 0x[0-9a-fA-F]+)?>$")


def _cells(nb: dict) -> list[tuple[str, str]]:
    return [(c["cell_type"], "".join(c["source"]) if isinstance(c["source"], list) else c["source"])
            for c in nb["cells"]]


def _read(path: Path) -> dict:
    return json.loads(path.read_text(encoding="utf-8"))


def _library_mtime() -> float:
    files = [p for p in (ROOT / "src" / "springgrasp").rglob("*") if p.is_file() and "__pycache__" not in p.parts]
    return max((p.stat().st_mtime for p in files), default=0.0)


def stale_reasons(notebooks: list[Path]) -> list[str]:
    """Why the executed copies of ``notebooks`` cannot be reused (empty: they can)."""
    reasons = []
    lib = _library_mtime()
    for nb in notebooks:
        rel = nb.relative_to(ROOT)
        done = EXECUTED / rel
        if not done.is_file():
            reasons.append(f"{rel}: no executed copy in {done.parent.relative_to(ROOT)}/")
        elif _cells(_read(done)) != _cells(_read(nb)):
            reasons.append(f"{rel}: cells differ from its executed copy")
        elif done.stat().st_mtime < max(nb.stat().st_mtime, lib):
            reasons.append(f"{rel}: executed copy is older than the notebook or the library")
        elif _uses_glue(_read(nb)) and not _has_glue(_read(done)):
            # myst-nb takes the glued values out of the notebooks it writes after executing them
            reasons.append(f"{rel}: its executed copy has lost the glued values its pages quote")
    return reasons


def _uses_glue(nb: dict) -> bool:
    return any(c["cell_type"] == "markdown" and "{glue" in "".join(c["source"]) for c in nb["cells"])


def _has_glue(nb: dict) -> bool:
    return any("scrapbook" in o.get("metadata", {}) for c in nb["cells"] if c["cell_type"] == "code"
               for o in c.get("outputs", []))


def _printable(output: dict) -> bool:
    """False for an output that would leave no content, only a repr, in the PDF."""
    data = output.get("data", {})
    if "scrapbook" in output.get("metadata", {}):
        return True  # a myst-nb glue value: pages refer to it by name
    if WIDGET_VIEW in data:
        return False
    plain = data.get("text/plain", "")
    plain = "".join(plain) if isinstance(plain, list) else plain
    others = set(data) - {"text/html", "text/plain"}
    if "text/html" in data and not others and DEFAULT_REPR.match(plain.strip()):
        return False
    return True


#: The first frame of a matplotlib ``to_jshtml`` player.
FIRST_FRAME = re.compile(r'frames\[0\] = "data:image/(png|jpeg);base64,([^"]+)"')
LIVE_EXPLORER = "*An explorer: it is live in the HTML book and in the notebook (JupyterLab), not in print.*"
LIVE_ANIMATION = "One frame of the animation: it plays in the HTML book and in the notebook."


def _markdown(text: str) -> dict:
    return {"output_type": "display_data", "metadata": {}, "data": {"text/markdown": text, "text/plain": text}}


def printed_form(output: dict) -> list[dict]:
    """What stands for an unprintable output in print: an animation's first frame (its caption,
    :data:`LIVE_ANIMATION`, says that it plays in the HTML book); for an explorer (a widget),
    a line saying that it is live there."""
    data = output.get("data", {})
    html = data.get("text/html", "")
    m = FIRST_FRAME.search("".join(html) if isinstance(html, list) else html)
    if m:
        frame = {"output_type": "display_data", "metadata": {},
                 "data": {f"image/{m.group(1)}": m.group(2), "text/plain": "<first frame>"}}
        return [frame]
    return [_markdown(LIVE_EXPLORER)]


def drop_unprintable(nb: dict) -> int:
    """Replace the outputs of ``nb`` that have no printed form by :func:`printed_form`; returns how many."""
    dropped = 0
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        keep = []
        for o in cell.get("outputs", []):
            if _printable(o):
                keep.append(o)
                continue
            dropped += 1
            form = printed_form(o)
            keep += form
            if any(k.startswith("image/") for f in form for k in f["data"]):
                fig = cell.setdefault("metadata", {}).setdefault("mystnb", {}).setdefault("figure", {})
                fig.setdefault("caption", LIVE_ANIMATION)
        cell["outputs"] = keep
    return dropped


def execute(path: Path, cwd: Path, timeout: int) -> dict:
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    # store_widget_state=True: with False, nbclient raises on an ipywidgets Output widget.
    NotebookClient(nb, timeout=timeout, kernel_name=nb.metadata.get("kernelspec", {}).get("name", "python3"),
                   resources={"metadata": {"path": str(cwd)}}, store_widget_state=True).execute()
    return json.loads(nbformat.writes(nb))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--execute", action="store_true", help="always execute the notebooks")
    ap.add_argument("--out", default=str(ROOT / "_build" / "pdf-src"), help="staging directory")
    args = ap.parse_args()
    out = Path(args.out)

    config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    notebooks = sorted((ROOT / "book").glob("*.ipynb"))
    reasons = ["--execute given"] if args.execute else stale_reasons(notebooks)
    if reasons:
        print("stage_pdf: executing the notebooks:", *reasons, sep="\n  ")
    else:
        print(f"stage_pdf: reusing the executed notebooks of the HTML build ({EXECUTED.relative_to(ROOT)}/)")

    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(ROOT / "book", out / "book",
                    ignore=shutil.ignore_patterns("_assets", ".ipynb_checkpoints", "__pycache__"))
    shutil.copy2(ROOT / "_toc.yml", out / "_toc.yml")
    timeout = int(config.get("execute", {}).get("timeout", 600))
    for path in notebooks:
        rel = path.relative_to(ROOT)
        t0 = time.monotonic()
        nb = execute(path, out / rel.parent, timeout) if reasons else _read(EXECUTED / rel)
        dropped = drop_unprintable(nb)
        (out / rel).write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
        took = f", executed in {time.monotonic() - t0:.1f} s" if reasons else ""
        print(f"stage_pdf: {rel}: {dropped} output(s) without a printed form replaced{took}")

    config.setdefault("execute", {})["execute_notebooks"] = "off"
    sphinx_config = config.setdefault("sphinx", {}).setdefault("config", {})
    sphinx_config["html_static_path"] = []
    # A stand-in for the bbm package that Jupyter Book's LaTeX class loads (tools/latex/bbm.sty).
    shutil.copytree(ROOT / "tools" / "latex", out / "latex")
    sphinx_config["latex_additional_files"] = [
        *sphinx_config.get("latex_additional_files", []),
        *(f"latex/{p.name}" for p in sorted((ROOT / "tools" / "latex").iterdir())),
    ]
    (out / "_config.yml").write_text(
        "# Generated by tools/stage_pdf.py from the book's _config.yml: do not edit.\n"
        + yaml.safe_dump(config, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

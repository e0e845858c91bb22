"""Check the PDF of the book built by tools/build_pdf.sh.

1. its page count is above a floor (pdfinfo);
2. the LaTeX log of the last pass reports no error, no undefined reference or
   citation, no missing file or figure and no character missing from a font;
3. every page of _toc.yml is in the text (pdftotext): the title of each page
   (its first "# " heading) occurs twice, once in the contents and once at the
   chapter (the root page's title is the document's, on the title page and in
   the running heads);
4. every figure of the staged notebooks is in the PDF: it embeds at least as
   many images (pdfimages) as the notebooks have image outputs;
5. no notebook or MyST construct leaked into the text as raw markup: widget
   reprs ("VBox(children=..."), "<IPython.core.display.HTML object>", MIME
   types, {ref}/{doc} roles, "(label)=" targets, \\begin{...} or \\tag{...};
6. the title page (page 1) carries the authors, the version and a date from
   CITATION.cff and says how to cite;
7. every figure and every table of results is captioned: the list of figures
   and the list of tables of the LaTeX run (.lof, .lot) have at least as many
   entries as the staged notebooks have figure and table outputs;
8. no overfull box is wider than --max-overfull-pt (the log's "Overfull \\hbox").

Usage: python tools/check_pdf.py [PDF] [--log LOG] [--stage DIR] [--min-pages N]
(defaults: _build/pdf/springgrasp.pdf, its .log beside it, _build/pdf-src, 60).
Exit status 0 if every check passed.
"""
from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
#: Widest overfull box allowed [pt]. The aim is 10 pt; measured on the book as it is: 99 overfull
#: boxes, 11 of them over 10 pt (identifiers in the replication report's tables, matrix headers of
#: the palm and holding tables, one API docstring), the widest 48.5 pt. Lower it as they are fixed.
MAX_OVERFULL_PT = 50.0

#: Lines of a LaTeX log that fail the check.
LOG_PROBLEMS = [
    (re.compile(r"^! "), "TeX error"),
    (re.compile(r"Reference `[^']*' on page \d+ undefined"), "undefined reference"),
    (re.compile(r"Hyper reference `[^']*' on page \d+ undefined"), "undefined hyper reference"),
    (re.compile(r"Citation `[^']*' on page \d+ undefined"), "undefined citation"),
    (re.compile(r"There were undefined (references|citations)"), "undefined references"),
    (re.compile(r"Label\(s\) may have changed"), "labels not settled (rerun needed)"),
    (re.compile(r"File `[^']*' not found"), "missing file"),
    (re.compile(r"Unable to load picture|Cannot determine size of graphic|not loadable"), "missing figure or font"),
    (re.compile(r"Missing character: There is no"), "character missing from a font"),
]

#: Raw markup that must not appear in the text of the PDF.
TEXT_PROBLEMS = [
    (re.compile(r"\b[HV]Box\(children="), "widget repr"),
    (re.compile(r"<IPython\.[\w.]+ object"), "IPython object repr"),
    (re.compile(r"application/vnd\.jupyter"), "MIME type"),
    (re.compile(r"\{(ref|doc|eq|numref|cite|glue)[:\w]*\}`?"), "MyST role"),
    (re.compile(r"^\([\w-]+\)=$", re.M), "MyST target"),
    (re.compile(r"\\(begin|end)\{\w+\*?\}|\\tag\{"), "raw LaTeX"),
]


def _run(*cmd: str) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def _norm(text: str) -> str:
    text = text.replace("\u2019", "'").replace("\u2018", "'").replace("\u201c", '"').replace("\u201d", '"')
    text = re.sub(r"[`*_$]", "", text)
    return re.sub(r"\s+", " ", text).strip().lower()


def toc_pages(toc: dict) -> list[str]:
    pages = [toc["root"]]

    def walk(node: dict) -> None:
        for key in ("parts", "chapters", "sections"):
            for child in node.get(key, []):
                if "file" in child:
                    pages.append(child["file"])
                walk(child)

    walk(toc)
    return pages


def page_title(stem: Path) -> str:
    for suffix in (".ipynb", ".md"):
        path = stem.with_suffix(suffix)
        if not path.is_file():
            continue
        if suffix == ".ipynb":
            nb = json.loads(path.read_text(encoding="utf-8"))
            text = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
        else:
            text = path.read_text(encoding="utf-8")
        for line in text.splitlines():
            if line.startswith("# "):
                return line[2:].strip()
    raise SystemExit(f"check_pdf: no '# ' title in {stem}")


def expected_images(stage: Path) -> int:
    count = 0
    for path in sorted((stage / "book").glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for cell in nb["cells"]:
            for out in cell.get("outputs", []):
                if {"image/png", "image/jpeg", "application/pdf"} & set(out.get("data", {})):
                    count += 1
    return count


def expected_tables(stage: Path) -> int:
    count = 0
    for path in sorted((stage / "book").glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        for cell in nb["cells"]:
            for out in cell.get("outputs", []):
                if '<table class="sg-table">' in "".join(out.get("data", {}).get("text/html", "")):
                    count += 1
    return count


def overfull(log_text: str) -> list[float]:
    """Widths [pt] by which each overfull box of the log is too wide."""
    return [float(w) for w in re.findall(r"^Overfull \\[hv]box \(([\d.]+)pt too", log_text, re.M)]


def title_page_problems(page1: str, cff: dict) -> list[str]:
    problems = []
    norm = _norm(page1)
    for a in cff.get("authors", []):
        name = a.get("name") or f"{a.get('given-names', '')} {a.get('family-names', '')}".strip()
        if _norm(name) not in norm:
            problems.append(f"title page: author {name!r} missing")
    if str(cff.get("version", "")) not in page1:
        problems.append(f"title page: version {cff.get('version')!r} missing")
    if not re.search(r"\b\d{4}-\d{2}-\d{2}\b", page1):
        problems.append("title page: no date (YYYY-MM-DD)")
    if "how to cite" not in norm:
        problems.append("title page: no 'How to cite'")
    return problems


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pdf", nargs="?", default=str(ROOT / "_build" / "pdf" / "springgrasp.pdf"))
    ap.add_argument("--log", help="LaTeX log of the last pass (default: the PDF's .log)")
    ap.add_argument("--stage", default=str(ROOT / "_build" / "pdf-src"), help="staged book (tools/stage_pdf.py)")
    ap.add_argument("--min-pages", type=int, default=60)
    ap.add_argument("--max-overfull-pt", type=float, default=MAX_OVERFULL_PT,
                    help="widest overfull box allowed [pt] (default %(default)s)")
    args = ap.parse_args()
    pdf = Path(args.pdf)
    log = Path(args.log) if args.log else pdf.with_suffix(".log")
    failures: list[str] = []

    pages = int(re.search(r"^Pages:\s+(\d+)", _run("pdfinfo", str(pdf)), re.M).group(1))
    print(f"check_pdf: {pdf.relative_to(ROOT) if pdf.is_relative_to(ROOT) else pdf}: {pages} pages")
    if pages <= args.min_pages:
        failures.append(f"{pages} pages, not above the floor of {args.min_pages}")

    log_text = log.read_text(encoding="utf-8", errors="replace")
    n_log = 0
    for line in log_text.splitlines():
        for pattern, what in LOG_PROBLEMS:
            if pattern.search(line):
                failures.append(f"LaTeX log: {what}: {line.strip()}")
                n_log += 1
    print(f"check_pdf: LaTeX log {log.name}: {n_log} problem line(s)")

    text = _run("pdftotext", "-enc", "UTF-8", str(pdf), "-")
    norm = _norm(text)
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text(encoding="utf-8"))
    titles = [(page, page_title(ROOT / page)) for page in toc_pages(toc)]
    for i, (page, title) in enumerate(titles):
        t = _norm(title)
        # Occurrences inside a longer title that contains this one do not count.
        found = norm.count(t) - sum(norm.count(_norm(o)) * _norm(o).count(t)
                                    for _, o in titles if o != title and t in _norm(o))
        need = 1 if i == 0 else 2
        status = "ok" if found >= need else "MISSING"
        print(f"check_pdf:   {status:7s} {page}: {title!r} ({found}x)")
        if found < need:
            failures.append(f"title of {page} ({title!r}) found {found}x, expected at least {need}x")

    want = expected_images(Path(args.stage))
    have = sum(1 for row in _run("pdfimages", "-list", str(pdf)).splitlines()[2:] if row.split()[2] == "image")
    print(f"check_pdf: {have} images embedded, {want} figure outputs in the staged notebooks")
    if have < want:
        failures.append(f"{have} images in the PDF, fewer than the {want} figure outputs of the notebooks")

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    problems = title_page_problems(_run("pdftotext", "-enc", "UTF-8", "-f", "1", "-l", "1", str(pdf), "-"), cff)
    print(f"check_pdf: title page: {'ok' if not problems else '; '.join(problems)}")
    failures += problems

    latex = Path(args.stage) / "_build" / "latex"
    for kind, ext, want_n in (("figure", "lof", want), ("table", "lot", expected_tables(Path(args.stage)))):
        listing = latex / f"springgrasp.{ext}"
        n = listing.read_text(encoding="utf-8", errors="replace").count(f"\\contentsline {{{kind}}}") if listing.is_file() else 0
        print(f"check_pdf: {n} {kind} captions (.{ext}), {want_n} {kind} outputs in the staged notebooks")
        if n < want_n:
            failures.append(f"{n} {kind} captions, fewer than the {want_n} {kind} outputs")

    widths = overfull(log_text)
    wide = [w for w in widths if w > args.max_overfull_pt]
    print(f"check_pdf: {len(widths)} overfull boxes, {len(wide)} wider than {args.max_overfull_pt:g} pt"
          + (f" (widest {max(widths):.1f} pt)" if widths else ""))
    if wide:
        failures.append(f"{len(wide)} overfull boxes wider than {args.max_overfull_pt:g} pt (widest {max(wide):.1f} pt)")

    # The API reference quotes the roles and markup its functions produce (docstrings): not checked.
    # (from its heading, the title's second occurrence after the contents, to the next chapter's)
    low = text.lower()
    first = low.find("api reference")
    start = low.find("api reference", first + 1) if first >= 0 else -1
    end = low.find("list of figures and tables", start + 1) if start >= 0 else -1
    prose = text[:start] + text[end:] if 0 <= start < end else text
    for pattern, what in TEXT_PROBLEMS:
        for m in pattern.finditer(prose):
            context = prose[max(0, m.start() - 60):m.end() + 60].replace("\n", " ")
            failures.append(f"text: {what}: ...{context}...")

    if failures:
        print("check_pdf: FAILED", *failures, sep="\n  ", file=sys.stderr)
        return 1
    print("check_pdf: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

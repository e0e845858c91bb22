"""Layout check of the built book: nothing a reader should see is cut off.

Opens every chapter of the built HTML (served on 127.0.0.1) in headless
Chromium at 1280 px wide, expands the folded code cells, and fails if any code
cell, output, output area or table overflows horizontally
(``scrollWidth > clientWidth + 1``, or a table wider than the text column), or
if a displayed equation is wider than its box (MathJax would clip it).
Every offender is named (page, cell, element, widths, first characters).
A full-page screenshot of every chapter goes to ``--shots``.

Usage (from the repository top level, with the book served, as .ci/run does):

    .venv/bin/python tools/check_layout.py --base http://127.0.0.1:PORT --html _build/html --shots .ci/screenshots
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

from playwright.sync_api import sync_playwright

WIDTH, HEIGHT = 1280, 900

# Runs in the page after the folded cells are opened. Returns the offenders.
_MEASURE = r"""
() => {
  const out = [];
  const article = document.querySelector('article.bd-article') || document.querySelector('main') || document.body;
  const colRight = article.getBoundingClientRect().right;
  const cells = Array.from(document.querySelectorAll('div.cell'));
  const where = (el) => {
    const cell = el.closest('div.cell');
    return cell ? 'cell ' + cells.indexOf(cell) : 'page';
  };
  const text = (el) => (el.innerText || '').replace(/\s+/g, ' ').trim().slice(0, 80);
  const seen = new Set();
  const selectors = [
    ['code', '.cell_input pre'],
    ['output', '.cell_output pre'],
    ['output area', '.cell_output .output'],
    ['output area', '.cell_output'],
    ['table', '.cell_output table'],
    ['table', '.sg-table-wrap'],
  ];
  for (const [kind, sel] of selectors) {
    for (const el of document.querySelectorAll(sel)) {
      if (el.offsetParent === null && getComputedStyle(el).position !== 'fixed') continue;  // not displayed
      const over = el.scrollWidth > el.clientWidth + 1;
      const right = el.getBoundingClientRect().right;
      const beyond = kind === 'table' && right > colRight + 1;
      if (!over && !beyond) continue;
      const key = where(el) + '|' + kind;
      if (seen.has(key)) continue;
      seen.add(key);
      out.push({where: where(el), kind, selector: sel, scrollWidth: el.scrollWidth, clientWidth: el.clientWidth,
                right: Math.round(right), column_right: Math.round(colRight), text: text(el)});
    }
  }
  // Displayed equations: MathJax centres a wide one and clips both sides, which no
  // scrollWidth shows; compare the typeset formula with the box that holds it.
  for (const el of document.querySelectorAll('mjx-container[display="true"]')) {
    if (el.offsetParent === null) continue;
    const holder = el.closest('div.math') || el.parentElement;
    const box = holder.getBoundingClientRect();
    const parts = Array.from(el.querySelectorAll('mjx-math, mjx-labels'));
    if (!parts.length) continue;
    const left = Math.min(...parts.map(p => p.getBoundingClientRect().left));
    const right = Math.max(...parts.map(p => p.getBoundingClientRect().right));
    if (left < box.left - 1 || right > box.right + 1 || right > colRight + 1
        || holder.scrollWidth > holder.clientWidth + 1) {
      out.push({where: where(el), kind: 'equation', selector: 'mjx-container[display]',
                scrollWidth: Math.round(right - left), clientWidth: Math.round(box.width),
                right: Math.round(right), column_right: Math.round(colRight),
                text: (el.closest('div.math') || el).id || text(el.parentElement).slice(0, 60)});
    }
  }
  return out;
}
"""

_EXPAND = r"""
() => {
  let n = 0;
  for (const d of document.querySelectorAll('details')) { if (!d.open) { d.open = true; n++; } }
  for (const b of document.querySelectorAll('.toggle-hidden, button.toggle-button')) { b.click && b.click(); }
  return n;
}
"""


def chapters(html: Path) -> list[str]:
    """The chapter pages of the built book (relative paths), in a stable order."""
    pages = sorted(p.relative_to(html).as_posix() for p in (html / "book").glob("*.html"))
    return pages


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", required=True, help="URL the built HTML is served at")
    ap.add_argument("--html", type=Path, default=Path("_build/html"))
    ap.add_argument("--shots", type=Path, default=Path(".ci/screenshots"))
    ap.add_argument("--json", type=Path, help="write the measurements here")
    args = ap.parse_args(argv)
    args.shots.mkdir(parents=True, exist_ok=True)
    exe = shutil.which("chromium") or "/usr/bin/chromium"
    pages = chapters(args.html)
    if not pages:
        print(f"check_layout: no chapters under {args.html}/book", file=sys.stderr)
        return 1
    report: dict[str, dict] = {}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=exe, args=["--no-sandbox"])
        ctx = browser.new_context(viewport={"width": WIDTH, "height": HEIGHT})
        host = args.base.split("//", 1)[-1].split("/", 1)[0]
        # Only the local server: any other request is refused (the book is offline).
        ctx.route("**/*", lambda route: route.continue_() if f"//{host}/" in route.request.url
                  or route.request.url.startswith(("data:", "blob:")) else route.abort())
        page = ctx.new_page()
        for rel in pages:
            page.goto(f"{args.base}/{rel}", wait_until="load")
            # MathJax typeset (and book.js fitted the wide equations), the widgets drawn.
            page.evaluate("() => window.MathJax && MathJax.startup && MathJax.startup.promise"
                          " ? MathJax.startup.promise.then(() => true) : true")
            page.wait_for_timeout(1000)
            opened = page.evaluate(_EXPAND)
            page.wait_for_timeout(300)
            found = page.evaluate(_MEASURE)
            n_input = page.evaluate("() => document.querySelectorAll('.cell_input').length")
            n_tables = page.evaluate("() => document.querySelectorAll('.cell_output table, article table').length")
            name = rel.replace("/", "_").removesuffix(".html")
            page.screenshot(path=str(args.shots / f"layout-{name}.png"), full_page=True)
            report[rel] = {"code_cells": n_input, "folded_opened": opened, "tables": n_tables, "overflow": found}
            status = "ok" if not found else f"{len(found)} cut off"
            print(f"{rel:28s} {n_input:3d} code cells ({opened} folded), {n_tables:3d} tables: {status}")
            for f in found:
                print(f"    {rel} {f['where']}: {f['kind']} ({f['selector']}) scrollWidth {f['scrollWidth']} > "
                      f"clientWidth {f['clientWidth']} (right edge {f['right']}, column {f['column_right']}): "
                      f"{f['text']!r}")
        browser.close()
    if args.json:
        args.json.write_text(json.dumps(report, indent=1))
    bad = sum(len(r["overflow"]) for r in report.values())
    total_tables = sum(r["tables"] for r in report.values())
    print(f"check_layout: {len(report)} chapters, {total_tables} tables, {bad} elements cut off; "
          f"screenshots in {args.shots}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

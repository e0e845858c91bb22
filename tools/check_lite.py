"""Browser check of the live book (the JupyterLite site of tools/build_lite.sh).

Serves the built HTML (with lite/) from 127.0.0.1, or uses ``--base``, and drives headless
Chromium (the Debian package, through Playwright) with every other host name unresolvable:

1. opens a chapter's live notebook (default: the metric chapter, whose explorer is the
   stability explorer, blitted), runs every cell and waits for the explorer's figure: the
   time from opening the page to that figure is the cold start (Pyodide, the packages and
   springgrasp loaded and installed in the browser);
2. moves the explorer's first enabled slider (K) a step at a time with the keyboard and times each
   redraw, from the key press to the new image in the page;
3. asks the notebook's kernel (Pyodide, matplotlib 3.8.4) whether the explorer's frame, as
   the reader sees it after the moves, equals a full redraw (the static part drawn anew);
4. asserts that no request left 127.0.0.1 and that no local file was missing.

Targets: site <= 80 MB (the check fails beyond it); cold start <= 30 s and a redraw <= 0.5 s
(reported against their targets with the machine's load average; they fail the check only with
``--strict-times``).
Results are printed and written as JSON (``--json``); screenshots go to ``--shots``.

Usage: .venv/bin/python tools/check_lite.py [--base URL] [--notebook NAME] [--json FILE]
"""
from __future__ import annotations

import argparse
import functools
import http.server
import json
import shutil
import socket
import statistics
import sys
import threading
import time
from pathlib import Path
from urllib.parse import urlparse

ROOT = Path(__file__).resolve().parent.parent
SITE_MB, COLD_START_S, REDRAW_S = 80.0, 30.0, 0.5
N_MOVES = 5

#: Asked in the notebook's kernel after the slider moves: the frame the reader sees against a
#: full redraw of the same state (as tests/test_widgets.py::test_blitted_frame_equals_a_full_redraw).
FRAME_CHECK = r'''
import gc, io
import numpy as np
import matplotlib
from PIL import Image
_px = lambda b: np.asarray(Image.open(io.BytesIO(bytes(b))).convert("RGB"))
# the explorers of the notebook (springgrasp.widgets): a figure blitted over a cached background
_live = [o for o in gc.get_objects() if type(o).__module__.startswith("springgrasp.widgets")
         and hasattr(o, "_bg_key") and hasattr(o, "png") and o.image.layout.display != "none"]
_ex = _live[0]
_shown = bytes(_ex.image.value)
_ex._bg_key = None
_full = _ex.png()
_d = (_px(_shown) != _px(_full)).any(-1)
print("FRAME", type(_ex).__name__, matplotlib.__version__, int(_d.sum()), bool(not _d.any()))
'''


def _say(msg: str) -> None:
    print(f"check_lite: {msg}", flush=True)


class _Quiet(http.server.SimpleHTTPRequestHandler):
    log_lines: list[str] = []

    def log_message(self, fmt, *args):  # noqa: D401 - recorded, not printed
        self.log_lines.append(fmt % args)


def serve(directory: Path):
    handler = functools.partial(_Quiet, directory=str(directory))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd, f"http://127.0.0.1:{httpd.server_address[1]}"


VISIBLE_IMG = ("([...el.querySelectorAll('.jp-OutputArea-output img')]"
               ".find(i => i.offsetParent !== null && i.getAttribute('src')) || null)")


def _src(cell):
    return cell.evaluate(f"(el) => {{ const i = {VISIBLE_IMG}; return i ? i.getAttribute('src') : null; }}")


def run(page, base: str, notebook: str, shots: Path, result: dict) -> bool:
    ok = True
    url = f"{base}/lite/lab/index.html?path={notebook}"
    t0 = time.monotonic()
    page.goto(url, wait_until="domcontentloaded", timeout=60_000)
    page.wait_for_selector(".jp-Notebook", timeout=90_000)
    page.wait_for_function(
        """() => {
            const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
            const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
            return !!k && k.status === 'idle';
        }""", timeout=120_000, polling=250)
    result["kernel_idle_s"] = round(time.monotonic() - t0, 2)
    _say(f"{notebook}: kernel idle after {result['kernel_idle_s']} s; running all cells")
    page.evaluate("""() => { window.__runAll = 'pending';
        window.jupyterapp.commands.execute('notebook:run-all-cells')
            .then(r => { window.__runAll = 'done ' + r; })
            .catch(e => { window.__runAll = 'error ' + e; }); }""")
    cells = page.locator(".jp-CodeCell:has(.noUi-handle)")
    cells.first.wait_for(state="attached", timeout=300_000)
    cell = cells.first
    page.wait_for_function(f"(el) => {VISIBLE_IMG} !== null", arg=cell.element_handle(), timeout=300_000)
    result["cold_start_s"] = round(time.monotonic() - t0, 2)
    _say(f"{notebook}: first explorer figure {result['cold_start_s']} s after opening the page")
    page.wait_for_function("() => window.__runAll !== 'pending'", timeout=600_000, polling=500)
    run_all = page.evaluate("() => window.__runAll")
    result["run_all_s"] = round(time.monotonic() - t0, 2)
    if run_all != "done true":
        _say(f"FAIL: run all cells: {run_all}")
        ok = False
    errors = page.locator('.jp-OutputArea-output:has-text("Traceback")')
    if errors.count():
        _say(f"FAIL: a cell raised: {errors.first.inner_text()[:400]}")
        ok = False
    cell.scroll_into_view_if_needed(timeout=10_000)
    cell.screenshot(path=str(shots / "lite-before.png"), timeout=20_000)

    # the explorer's first slider that is enabled (a control can be off for some settings)
    slider = cell.locator(".widget-slider").filter(has=page.locator(".noUi-target:not([disabled])")).first
    handle = slider.locator(".noUi-handle")
    readout = slider.locator(".widget-readout")
    times = []
    value0 = readout.inner_text(timeout=5_000)
    for _ in range(N_MOVES):
        before = _src(cell)
        handle.focus(timeout=5_000)
        t = time.monotonic()
        page.keyboard.press("ArrowRight")
        while time.monotonic() - t < 10.0:
            src = _src(cell)
            if src is not None and src != before:
                times.append(time.monotonic() - t)
                break
            page.wait_for_timeout(10)
        else:
            _say("FAIL: the figure did not change within 10 s of a slider step")
            ok = False
            break
        page.wait_for_timeout(200)
    value1 = readout.inner_text(timeout=5_000)
    result["slider"] = f"{value0} -> {value1}"
    result["redraw_s"] = [round(x, 3) for x in times]
    if times:
        _say(f"slider {value0} -> {value1} in {len(times)} steps: each redraw {min(times):.3f}-{max(times):.3f} s "
             f"(median {statistics.median(times):.3f} s)")
    cell.screenshot(path=str(shots / "lite-after.png"), timeout=20_000)
    if value0 == value1:
        _say("FAIL: the slider did not move (ArrowRight taken by a shortcut?)")
        ok = False

    out = page.evaluate("""async (code) => {
        const k = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
        let text = '';
        const f = k.requestExecute({code, store_history: false});
        f.onIOPub = (m) => { if (m.header.msg_type === 'stream') text += m.content.text;
                             if (m.header.msg_type === 'error') text += 'ERROR ' + m.content.evalue; };
        await f.done;
        return text; }""", FRAME_CHECK)
    line = next((x for x in out.splitlines() if x.startswith("FRAME ")), None)
    if line is None:
        _say(f"FAIL: the frame check did not answer: {out[-400:]!r}")
        return False
    _, kind, mpl, ndiff, equal = line.split()
    result["frame"] = {"explorer": kind, "matplotlib": mpl, "pixels_different": int(ndiff), "equal": equal == "True"}
    _say(f"the {kind}'s frame in the browser (matplotlib {mpl}) against a full redraw: "
         f"{'equal' if equal == 'True' else 'DIFFERENT'} ({ndiff} pixels differ)")
    return ok and equal == "True"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--html", type=Path, default=ROOT / "_build" / "html")
    ap.add_argument("--base", default=None, help="URL serving --html (default: a server started here)")
    ap.add_argument("--notebook", default="metric.ipynb")
    ap.add_argument("--shots", type=Path, default=ROOT / ".ci" / "screenshots")
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--strict-times", action="store_true", help="fail when a time is over its target")
    args = ap.parse_args(argv)
    site = args.html / "lite"
    if not (site / "jupyter-lite.json").is_file():
        print(f"check_lite: no live site in {site} (bash tools/build_lite.sh)", file=sys.stderr)
        return 1
    args.shots.mkdir(parents=True, exist_ok=True)
    size_mb = sum(p.stat().st_size for p in site.rglob("*") if p.is_file()) / 1e6
    result: dict = {"site_mb": round(size_mb, 1)}
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("check_lite: chromium not found (apt-get install chromium)", file=sys.stderr)
        return 1
    from playwright.sync_api import sync_playwright

    httpd = None
    base = args.base
    if base is None:
        httpd, base = serve(args.html)
    off_machine: list[str] = []
    failed: list[str] = []
    ok = True
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(
                executable_path=chromium, headless=True, timeout=60_000,
                args=["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
                      "--disable-background-networking", "--disable-component-update", "--disable-sync",
                      "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1"],
            )
            context = browser.new_context(viewport={"width": 1400, "height": 1100})

            def watch(request):
                if not request.url.startswith(("data:", "blob:")) and urlparse(request.url).hostname != "127.0.0.1":
                    off_machine.append(request.url)

            def answered(response):
                if response.status >= 400 and urlparse(response.url).hostname == "127.0.0.1":
                    failed.append(f"{response.status} {response.url}")

            context.on("request", watch)
            context.on("response", answered)
            page = context.new_page()
            try:
                ok = run(page, base, args.notebook, args.shots, result)
            except Exception as exc:  # noqa: BLE001 - reported, with a screenshot
                _say(f"FAIL: {type(exc).__name__}: {str(exc).splitlines()[0][:300]}")
                page.screenshot(path=str(args.shots / "lite-error.png"))
                ok = False
            browser.close()
    finally:
        if httpd is not None:
            httpd.shutdown()
    result["requests_off_machine"] = len(off_machine)
    result["missing_local_files"] = failed
    _say(f"site {size_mb:.1f} MB (target <= {SITE_MB:.0f} MB)")
    if size_mb > SITE_MB:
        _say("FAIL: the site is larger than its target")
        ok = False
    # The times depend on the machine and its load: over their targets they fail the check only
    # with --strict-times (a shared 2-core machine can be several times slower than when idle).
    slow = []
    if "cold_start_s" in result and result["cold_start_s"] > COLD_START_S:
        slow.append(f"cold start {result['cold_start_s']} s > {COLD_START_S:.0f} s")
    if result.get("redraw_s") and max(result["redraw_s"]) > REDRAW_S:
        slow.append(f"a redraw took {max(result['redraw_s'])} s > {REDRAW_S} s")
    with open("/proc/loadavg") as f:
        result["load_average_1min"] = float(f.read().split()[0])
    for msg in slow:
        _say(f"{'FAIL' if args.strict_times else 'over target'}: {msg} (load average {result['load_average_1min']})")
    ok &= not (slow and args.strict_times)
    if off_machine:
        _say(f"FAIL: {len(off_machine)} request(s) left 127.0.0.1: {sorted(set(off_machine))[:5]}")
        ok = False
    else:
        _say("0 requests left 127.0.0.1")
    # favicon probes aside, every local request must have been answered
    failed = [f for f in failed if "favicon" not in f]
    if failed:
        _say(f"FAIL: missing local files ({len(failed)}): {failed[:5]}")
        ok = False
    else:
        _say("no missing local file")
    if args.json:
        args.json.write_text(json.dumps(result, indent=1) + "\n")
    _say("all live-site checks passed" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

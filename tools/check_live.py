"""Live-kernel browser check of the book's explorers.

Starts JupyterLab from the project's .venv on 127.0.0.1 (random port, random
token, fresh config/data/runtime/settings directories, a copy of book/ so that
nothing in the repository is written), drives headless Chromium (the Debian
package, through Playwright) and, for each checked chapter:

1. opens the notebook, waits for the kernel to be idle, runs every cell and
   waits until all have run;
2. focuses a slider handle of an explorer (``.noUi-handle``), presses
   ArrowRight and asserts that the figure image changes within 2 s;
3. sets a control to an impossible combination and asserts that the explorer
   shows its one-line message instead of a figure;
4. saves screenshots (before, after, impossible) under .ci/screenshots/.

In the statics chapter it also asserts, before running, that a MyST ``{ref}``
renders as a link (an ``<a>`` in a rendered markdown cell, by jupyterlab-myst)
and, at the end, that no toast asks about Jupyter news (switched off by the
settings overrides of tools/lab-overrides.json, as in tools/lab.sh).

Every wait is bounded; JupyterLab is stopped at the end; every request to a
host other than 127.0.0.1 is blocked by the browser (host resolver rules), and any
such request fails the check.

Usage: .venv/bin/python tools/check_live.py [--shots DIR] [--only NAME ...]
Exit status 0 if every check passed.
"""
from __future__ import annotations

import argparse
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path
from urllib.parse import urlparse

ROOT = Path(__file__).resolve().parent.parent

#: One entry per checked explorer (one per chapter with an explorer).
#: ``explorer``: index of the explorer among the widget cells of the notebook
#: (cells with a slider); ``slider``: index of the slider moved by one step;
#: ``impossible``: (slider index, key, count): the key presses that make the
#: combination impossible (an object too large for the grasp type), or None;
#: ``message``: text the explorer then shows instead of its figure; ``ref`` (optional):
#: (text, href) of a MyST ``{ref}`` of the notebook that must render as a link
#: (jupyterlab-myst), or None.
CHECKS = [
    {"name": "statics", "notebook": "book/statics.ipynb", "explorer": 0, "slider": 0,
     "impossible": (2, "End", 1), "message": "cannot hold this object",
     "ref": ("Eq. (11)", "#statics-eq11")},
    {"name": "bifurcations", "notebook": "book/bifurcations.ipynb", "explorer": 0, "slider": 0, "impossible": None},
    {"name": "metric", "notebook": "book/metric.ipynb", "explorer": 0, "slider": 0, "impossible": None},
    {"name": "example", "notebook": "book/example.ipynb", "explorer": 0, "slider": 0, "impossible": None},
    {"name": "designer-ranges", "notebook": "book/designer.ipynb", "explorer": 0, "slider": 0,
     "impossible": (2, "End", 1), "message": "cannot hold this object"},
]

CHANGE_TIMEOUT_S = 2.0
RUN_TIMEOUT_S = 600


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_http(url: str, timeout: float) -> None:
    t_end = time.monotonic() + timeout
    last = None
    while time.monotonic() < t_end:
        try:
            with urllib.request.urlopen(url, timeout=2) as r:
                if r.status == 200:
                    return
        except Exception as exc:  # noqa: BLE001 - retried until the deadline
            last = exc
        time.sleep(0.3)
    raise RuntimeError(f"JupyterLab did not answer {url} within {timeout:.0f} s ({last})")


class Lab:
    """JupyterLab on loopback with a token and throw-away directories."""

    def __init__(self, workdir: Path, log: Path):
        self.port = _free_port()
        self.token = secrets.token_hex(16)
        self.base = f"http://127.0.0.1:{self.port}"
        tmp = Path(tempfile.mkdtemp(prefix="springgrasp-lab-"))
        self.tmp = tmp
        settings = tmp / "settings"
        # No news prompt, news or update checks (they would ask the network): the
        # defaults of tools/lab-overrides.json, as tools/lab.sh sets them.
        app_settings = tmp / "app-settings"
        app_settings.mkdir()
        shutil.copy(ROOT / "tools" / "lab-overrides.json", app_settings / "overrides.json")
        # No autosave.
        (settings / "@jupyterlab" / "docmanager-extension").mkdir(parents=True)
        (settings / "@jupyterlab" / "docmanager-extension" / "plugin.jupyterlab-settings").write_text(
            json.dumps({"autosave": False}))
        # Every cell in the DOM (no windowing), so every explorer can be found.
        (settings / "@jupyterlab" / "notebook-extension").mkdir(parents=True)
        (settings / "@jupyterlab" / "notebook-extension" / "tracker.jupyterlab-settings").write_text(
            json.dumps({"windowingMode": "none"}))
        env = dict(os.environ)
        env.update(
            JUPYTER_CONFIG_DIR=str(tmp / "config"),
            JUPYTER_DATA_DIR=str(tmp / "data"),
            JUPYTER_RUNTIME_DIR=str(tmp / "runtime"),
            IPYTHONDIR=str(tmp / "ipython"),
            JUPYTER_PREFER_ENV_PATH="1",
            MPLBACKEND="module://matplotlib_inline.backend_inline",
            JUPYTER_PLATFORM_DIRS="1",
        )
        venv = ROOT / ".venv"
        cmd = [
            str(venv / "bin" / "jupyter"), "lab", "--no-browser",
            "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={self.port}", "--ServerApp.port_retries=0",
            f"--IdentityProvider.token={self.token}", f"--ServerApp.root_dir={workdir}",
            "--ServerApp.open_browser=False", "--LabApp.expose_app_in_browser=True",
            f"--LabApp.user_settings_dir={settings}", f"--LabApp.app_settings_dir={app_settings}",
            f"--LabApp.workspaces_dir={tmp / 'workspaces'}",
            "--LabApp.news_url=", "--LabServerApp.extra_labextensions_path=[]",
        ]
        if hasattr(os, "geteuid") and os.geteuid() == 0:
            cmd.append("--allow-root")
        self.logf = open(log, "w")
        self.proc = subprocess.Popen(cmd, cwd=workdir, env=env, stdout=self.logf, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        _wait_http(f"{self.base}/api/status?token={self.token}", timeout=90)

    def stop(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(timeout=10)
        self.logf.close()
        shutil.rmtree(self.tmp, ignore_errors=True)


#: JavaScript: the first visible figure image inside the element ``el`` (or null).
VISIBLE_IMG = ("([...el.querySelectorAll('.jp-OutputArea-output img')]"
               ".find(i => i.offsetParent !== null && i.getAttribute('src')) || null)")


def _image_src(cell) -> str | None:
    return cell.evaluate(f"(el) => {{ const i = {VISIBLE_IMG}; return i ? i.getAttribute('src') : null; }}")


def _say(msg: str) -> None:
    print(f"check_live: {msg}", flush=True)


def check_ref(page, check: dict, shots: Path, report: list) -> bool:
    """A ``{ref}`` role renders as a link in a rendered markdown cell (MyST, not raw text)."""
    name, (text, href) = check["name"], check["ref"]
    rendered = ".jp-MarkdownCell.jp-mod-rendered"
    link = page.locator(f'{rendered} a[href="{href}"]', has_text=text).first
    # Rendered markdown cells whose visible text (not the hidden editor's) shows a raw role.
    count_raw = f"() => [...document.querySelectorAll('{rendered}')].filter(c => c.innerText.includes('{{ref}}')).length"
    try:
        link.wait_for(state="attached", timeout=30_000)
    except Exception as exc:  # noqa: BLE001 - reported as a failed check
        report.append(f"{name}: FAIL: no <a href={href!r}> {text!r} in a rendered markdown cell "
                      f"({page.evaluate(count_raw)} cell(s) show a raw {{ref}}; {type(exc).__name__})")
        return False
    raw = page.evaluate(count_raw)
    report.append(f"{name}: MyST {{ref}} rendered as a link: <a href={href!r}> {link.inner_text()!r}; "
                  f"{raw} rendered cell(s) with a raw {{ref}}")
    _say(report[-1])
    cell = link.locator("xpath=ancestor::div[contains(concat(' ', @class, ' '), ' jp-MarkdownCell ')]")
    cell.scroll_into_view_if_needed(timeout=10_000)
    cell.screenshot(path=str(shots / f"live-{name}-myst.png"), timeout=20_000)
    if raw:
        report.append(f"{name}: FAIL: {raw} rendered markdown cell(s) still show a raw {{ref}}")
        return False
    return True


def run_check(page, lab: Lab, check: dict, shots: Path, report: list) -> bool:
    name = check["name"]
    _say(f"{name}: opening {check['notebook']}")
    ok = True
    url = f"{lab.base}/lab/tree/{check['notebook']}?token={lab.token}&reset"
    page.goto(url, wait_until="domcontentloaded", timeout=60_000)
    page.wait_for_selector(".jp-Notebook", timeout=90_000)
    # the notebook is the current widget and its kernel is connected and idle
    page.wait_for_function(
        """() => {
            const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
            const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
            const ind = document.querySelector('.jp-Notebook-ExecutionIndicator');
            return !!k && k.connectionStatus === 'connected' && k.status === 'idle'
                && !!ind && ind.getAttribute('data-status') === 'idle';
        }""", timeout=120_000, polling=250)
    if check.get("ref") and not check_ref(page, check, shots, report):
        ok = False
    _say(f"{name}: kernel idle; running all cells")
    t0 = time.monotonic()
    # notebook:run-all-cells resolves when every cell has run; polled, bounded
    page.evaluate("""() => { window.__runAll = 'pending';
        window.jupyterapp.commands.execute('notebook:run-all-cells')
            .then(r => { window.__runAll = 'done ' + r; })
            .catch(e => { window.__runAll = 'error ' + e; }); }""")
    page.wait_for_function("() => window.__runAll !== 'pending'", timeout=RUN_TIMEOUT_S * 1000, polling=500)
    result = page.evaluate("() => window.__runAll")
    if result != "done true":
        report.append(f"{name}: FAIL: run all cells: {result}")
        return False
    page.wait_for_selector('.jp-Notebook-ExecutionIndicator[data-status="idle"]', timeout=120_000)
    report.append(f"{name}: ran all cells in {time.monotonic() - t0:.1f} s")
    _say(report[-1])
    errors = page.locator('.jp-OutputArea-output:has-text("Traceback")')
    if errors.count():
        report.append(f"{name}: FAIL: a cell raised: {errors.first.inner_text()[:300]}")
        return False
    cells = page.locator(".jp-CodeCell:has(.noUi-handle)")
    n = cells.count()
    if n <= check["explorer"]:
        report.append(f"{name}: FAIL: {n} explorer cells, wanted index {check['explorer']}")
        return False
    cell = cells.nth(check["explorer"])
    cell.scroll_into_view_if_needed(timeout=10_000)
    page.wait_for_function(f"(el) => {VISIBLE_IMG} !== null", arg=cell.element_handle(), timeout=60_000)
    before = _image_src(cell)
    cell.screenshot(path=str(shots / f"live-{name}-before.png"), timeout=20_000)

    handle = cell.locator(".noUi-handle").nth(check["slider"])
    readout = cell.locator(".widget-readout").nth(check["slider"])
    value0 = readout.inner_text(timeout=5_000)
    handle.focus(timeout=5_000)
    t0 = time.monotonic()
    page.keyboard.press("ArrowRight")
    changed = False
    while time.monotonic() - t0 < CHANGE_TIMEOUT_S:
        src = _image_src(cell)
        if src is not None and src != before:
            changed = True
            break
        page.wait_for_timeout(25)
    dt = time.monotonic() - t0
    value1 = readout.inner_text(timeout=5_000)
    if changed:
        report.append(f"{name}: slider {check['slider']} {value0} -> {value1}: figure changed after {dt * 1000:.0f} ms")
    else:
        report.append(f"{name}: FAIL: slider {check['slider']} {value0} -> {value1}: figure unchanged after "
                      f"{CHANGE_TIMEOUT_S:.0f} s")
        ok = False
    page.wait_for_timeout(300)
    cell.screenshot(path=str(shots / f"live-{name}-after.png"), timeout=20_000)

    if check["impossible"] is None:
        return ok
    idx, key, count = check["impossible"]
    handle = cell.locator(".noUi-handle").nth(idx)
    handle.focus(timeout=5_000)
    for _ in range(count):
        page.keyboard.press(key)
    msg = cell.locator(f".widget-html:has-text('{check['message']}')")
    try:
        msg.first.wait_for(state="visible", timeout=20_000)
        page.wait_for_function(f"(el) => {VISIBLE_IMG} === null", arg=cell.element_handle(), timeout=10_000)
        text = msg.first.inner_text().strip().splitlines()
        report.append(f"{name}: impossible combination (slider {idx}, {key} x{count}, "
                      f"{cell.locator('.widget-readout').nth(idx).inner_text()}): message shown, no figure: "
                      f"{' '.join(text)[:160]!r}")
        if len(text) != 1:
            report.append(f"{name}: FAIL: the message has {len(text)} lines")
            ok = False
    except Exception as exc:  # noqa: BLE001 - reported as a failed check
        report.append(f"{name}: FAIL: no one-line message instead of the figure ({type(exc).__name__})")
        ok = False
    cell.screenshot(path=str(shots / f"live-{name}-impossible.png"), timeout=20_000)
    return ok


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shots", type=Path, default=ROOT / ".ci" / "screenshots")
    ap.add_argument("--logs", type=Path, default=ROOT / ".ci" / "logs")
    ap.add_argument("--only", nargs="*", default=None, help="names of the checks to run")
    args = ap.parse_args(argv)
    # A SIGTERM (e.g. from `timeout`) unwinds like an exception, so JupyterLab is stopped below.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    args.shots.mkdir(parents=True, exist_ok=True)
    args.logs.mkdir(parents=True, exist_ok=True)
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("check_live: chromium not found (apt-get install chromium)", file=sys.stderr)
        return 1
    from playwright.sync_api import sync_playwright

    work = Path(tempfile.mkdtemp(prefix="springgrasp-live-"))
    shutil.copytree(ROOT / "book", work / "book", ignore=shutil.ignore_patterns("_assets", ".ipynb_checkpoints"))
    checks = [c for c in CHECKS if args.only is None or c["name"] in args.only]
    report: list[str] = []
    blocked: list[str] = []
    ok = True
    lab = Lab(work, args.logs / "jupyterlab.log")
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
                url = request.url
                if not url.startswith(("data:", "blob:")) and urlparse(url).hostname != "127.0.0.1":
                    blocked.append(url)

            context.on("request", watch)
            context.set_default_timeout(60_000)
            page = context.new_page()
            for check in checks:
                try:
                    ok &= run_check(page, lab, check, args.shots, report)
                except Exception as exc:  # noqa: BLE001 - one failed check must not hide the others
                    report.append(f"{check['name']}: FAIL: {type(exc).__name__}: {str(exc).splitlines()[0][:300]}")
                    try:
                        page.screenshot(path=str(args.shots / f"live-{check['name']}-error.png"))
                    except Exception:  # noqa: BLE001
                        pass
                    ok = False
            # The news prompt is switched off (tools/lab-overrides.json): no toast asks.
            try:
                news = page.locator(".Toastify__toast", has_text="news").count()
                report.append(f"news prompt: {'FAIL: shown' if news else 'not shown'}")
                ok &= not news
            except Exception as exc:  # noqa: BLE001 - reported as a failed check
                report.append(f"news prompt: FAIL: {type(exc).__name__}")
                ok = False
            browser.close()
    finally:
        lab.stop()
        shutil.rmtree(work, ignore_errors=True)
    for line in report:
        print("check_live:", line)
    if blocked:
        print(f"check_live: FAIL: {len(blocked)} request(s) to a host other than 127.0.0.1 (unresolvable by the "
              f"browser's host rules): {sorted(set(blocked))[:5]}")
        ok = False
    else:
        print("check_live: every browser request went to 127.0.0.1")
    print("check_live:", "all live checks passed" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

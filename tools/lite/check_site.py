"""Check a built JupyterLite site: the config that switches the PyPI fall-back off survived,
Pyodide is the local, verified copy, and the site's index has the wheels the notebooks install.

Usage: python tools/lite/check_site.py OUT_DIR   (one line and exit 1 on the first problem)
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

KERNEL = "@jupyterlite/pyodide-kernel-extension:kernel"


def fail(msg: str) -> None:
    print(f"build_lite: {msg}", file=sys.stderr)
    raise SystemExit(1)


def main(out: str) -> None:
    site = Path(out)
    config = json.loads((site / "jupyter-lite.json").read_text())["jupyter-config-data"]
    kernel = config.get("litePluginSettings", {}).get(KERNEL, {})
    if kernel.get("disablePyPIFallback") is not True:
        fail(f"{site}/jupyter-lite.json does not switch the PyPI fall-back off: {kernel}")
    if kernel.get("pyodideUrl") != "./static/pyodide/pyodide.js":
        fail(f"{site}/jupyter-lite.json does not use the local Pyodide: pyodideUrl = {kernel.get('pyodideUrl')!r}")
    index = json.loads((site / "pypi" / "all.json").read_text())
    for name in ("springgrasp", "ipywidgets", "comm", "jupyterlab-widgets"):
        if name not in index and name.replace("-", "_") not in index:
            fail(f"the site's package index {site}/pypi/all.json has no {name}")
    for url in kernel.get("pipliteUrls", []):
        if "://" in url:
            fail(f"the kernel would ask a package index off the site: {url}")
    print(f"build_lite: config checked: PyPI fall-back off, Pyodide local, index has {sorted(index)}")


if __name__ == "__main__":
    main(*sys.argv[1:])

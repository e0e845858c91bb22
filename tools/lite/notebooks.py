"""Copy the live book's notebooks into JupyterLite's contents, each with a first code cell that
installs springgrasp and ipywidgets from the site's own package index.

Usage: python tools/lite/notebooks.py FILES_DIR NOTEBOOKS_TXT
The kernel is JupyterLite's Pyodide kernel ("python"); outputs are cleared (the reader runs them).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

INSTALL = ("# Live in this browser (JupyterLite, Pyodide): springgrasp and ipywidgets come from this\n"
           "# site's own package index; nothing is fetched from elsewhere.\n"
           "%pip install -q springgrasp ipywidgets")


def notebooks(listing: Path) -> list[Path]:
    return [Path(line.strip()) for line in listing.read_text().splitlines()
            if line.strip() and not line.lstrip().startswith("#")]


def main(files_dir: str, listing: str) -> None:
    out = Path(files_dir)
    out.mkdir(parents=True, exist_ok=True)
    for path in notebooks(Path(listing)):
        nb = json.loads(path.read_text())
        for cell in nb["cells"]:
            if cell["cell_type"] == "code":
                cell["outputs"], cell["execution_count"] = [], None
        nb["cells"].insert(0, {"cell_type": "code", "execution_count": None, "id": "live-install",
                               "metadata": {"tags": ["live-install"]}, "outputs": [], "source": INSTALL})
        nb["metadata"]["kernelspec"] = {"display_name": "Python (Pyodide)", "language": "python", "name": "python"}
        (out / path.name).write_text(json.dumps(nb, indent=1) + "\n")
    print(f"build_lite: {len(notebooks(Path(listing)))} notebooks in {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])

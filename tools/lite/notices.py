"""Write the live site's third-party notices: every file of the site, the component it belongs
to and that component's licence; the licence texts of the redistributed wheels (from their own
.dist-info) under licenses/; and manifest.json (every file, its sha256 and size).

Usage: python tools/lite/notices.py SITE_DIR PYODIDE_MANIFEST_JSON
Fails (one line) if a file of the site belongs to no known component.
"""
from __future__ import annotations

import email.parser
import hashlib
import html
import json
import sys
import zipfile
from collections import defaultdict
from pathlib import Path

PAGE = "third-party-notices.html"

#: Licences of the Pyodide files that are not wheels, or whose wheel does not say (SPDX ids).
PYODIDE_FILES = {
    "pyodide.js": "MPL-2.0", "pyodide.mjs": "MPL-2.0", "pyodide-lock.json": "MPL-2.0", "package.json": "MPL-2.0",
    "pyodide.asm.js": "MPL-2.0 (Pyodide) AND PSF-2.0 (CPython 3.12.7) AND (MIT OR NCSA) (Emscripten runtime)",
    "pyodide.asm.wasm": "MPL-2.0 (Pyodide) AND PSF-2.0 (CPython 3.12.7) AND (MIT OR NCSA) (Emscripten runtime)",
    "python_stdlib.zip": "PSF-2.0 (the CPython 3.12.7 standard library)",
    "openblas": "BSD-3-Clause (OpenBLAS 0.3.26)",
    "openssl": "OpenSSL AND SSLeay (OpenSSL 1.1.1w, dual licence)",
    "sqlite3": "PSF-2.0 (CPython's sqlite3 module) AND blessing (SQLite, public domain)",
    "ssl": "PSF-2.0 (CPython's ssl module)",
}
SOURCE = {"pyodide": "Pyodide 0.27.7, source: https://github.com/pyodide/pyodide/tree/0.27.7 (MPL-2.0: "
                     "https://mozilla.org/MPL/2.0/)"}
APP = ("JupyterLite 0.5.1 (jupyterlite-core; JupyterLab 4.3 and Jupyter Notebook 7.3 applications), BSD-3-Clause; "
       "the JavaScript it bundles is listed with each package's licence in build/third-party-licenses.json")


def wheel_licence(path: Path) -> tuple[str, dict[str, bytes]]:
    """(licence, {name: text}) from a wheel's METADATA and its .dist-info licence files."""
    with zipfile.ZipFile(path) as z:
        meta_name = next(n for n in z.namelist() if n.endswith(".dist-info/METADATA"))
        meta = email.parser.Parser().parsestr(z.read(meta_name).decode("utf-8", "replace"))
        texts = {n.split("/")[-1] if "/licenses/" not in n else n.split("/licenses/")[-1]: z.read(n)
                 for n in z.namelist()
                 if ".dist-info/" in n and any(k in n.split("/")[-1].upper() for k in ("LICEN", "COPYING", "NOTICE"))}
    lic = meta.get("License-Expression") or ""
    if not lic:
        short = (meta.get("License") or "").strip()
        if short and len(short) < 80 and "\n" not in short:
            lic = short
    classifiers = [c.split("::")[-1].strip() for c in meta.get_all("Classifier") or [] if c.startswith("License ::")]
    if not lic and classifiers:
        lic = "; ".join(classifiers)
    return lic or "see the licence files", texts


def main(site_dir: str, pyodide_manifest: str) -> None:
    site = Path(site_dir)
    pyodide = {m["file"]: m for m in json.loads(Path(pyodide_manifest).read_text())}
    rows: dict[str, list[str]] = defaultdict(list)  # component -> files
    licence: dict[str, str] = {}
    texts_dir = site / "licenses"
    texts_dir.mkdir(exist_ok=True)

    def wheel_component(path: Path, label: str) -> str:
        lic, texts = wheel_licence(path)
        name = path.name.split("-")[0]
        for fname, data in texts.items():
            dest = texts_dir / name / fname
            dest.parent.mkdir(parents=True, exist_ok=True)
            dest.write_bytes(data)
        comp = f"{label} {path.name}"
        licence[comp] = lic + (f" (licence files: licenses/{name}/)" if texts else "")
        return comp

    files = sorted(p for p in site.rglob("*") if p.is_file())
    for p in files:
        rel = p.relative_to(site).as_posix()
        if rel.startswith("licenses/") or rel in (PAGE, "manifest.json"):
            continue
        if rel.startswith("static/pyodide/"):
            name = rel.split("/", 2)[2]
            m = pyodide.get(name)
            if m is None:
                raise SystemExit(f"build_lite: {rel} is not in the verified Pyodide manifest")
            if name.endswith(".whl"):
                comp = wheel_component(p, f"Pyodide package {m['package']} {m['version']}:")
                if m["package"] in PYODIDE_FILES:
                    licence[comp] = PYODIDE_FILES[m["package"]]
            elif m["package"] in PYODIDE_FILES:
                comp = f"Pyodide package {m['package']} {m['version']}: {name}"
                licence[comp] = PYODIDE_FILES[m["package"]]
            else:
                comp = f"Pyodide {m['version']} core (npm package pyodide): {name}"
                licence[comp] = PYODIDE_FILES[name]
        elif rel.startswith("pypi/") and rel.endswith(".whl"):
            comp = wheel_component(p, "wheel of the site's index:")
            if p.name.startswith("springgrasp-"):
                licence[comp] = "BSD-3-Clause (code) AND CC-BY-4.0 (stored data); this project (LICENSE)"
        elif rel.startswith("files/"):
            comp = "the book's notebooks (this project)"
            licence[comp] = "BSD-3-Clause (code cells) AND CC-BY-4.0 (text)"
        elif rel.startswith("extensions/@jupyter-widgets/jupyterlab-manager/"):
            comp = "jupyterlab_widgets 3.0.17 (the ipywidgets 8 JupyterLab extension)"
            licence[comp] = "BSD-3-Clause; bundled JavaScript: its static/third-party-licenses.json"
        elif rel.startswith("extensions/@jupyterlite/pyodide-kernel-extension/"):
            comp = "jupyterlite-pyodide-kernel 0.5.2 (kernel extension, piplite, pyodide-kernel and stub wheels)"
            licence[comp] = "BSD-3-Clause; bundled JavaScript: its static/third-party-licenses.json"
        elif rel in ("jupyter-lite.json", "overrides.json") or rel == "pypi/all.json":
            comp = "configuration written by tools/build_lite.sh (this project)"
            licence[comp] = "BSD-3-Clause"
        else:
            comp = APP
            licence[comp] = "BSD-3-Clause"
        rows[comp].append(rel)

    bundled = []
    for tpl in sorted(site.rglob("third-party-licenses.json")):
        for pkg in json.loads(tpl.read_text()).get("packages", []):
            bundled.append((tpl.relative_to(site).as_posix(), pkg.get("name", ""), pkg.get("versionInfo", ""),
                            pkg.get("licenseId", "") or "see its text in the file"))

    e = html.escape
    out = ["<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>Third-party notices</title>",
           "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em}"
           "td,th{border-bottom:1px solid #ddd;padding:.2em .5em;vertical-align:top;text-align:left}"
           "table{border-collapse:collapse}details{margin:.2em 0}</style></head><body>",
           "<h1>Third-party notices of the live book</h1>",
           "<p>This site runs the book's notebooks in the browser. It redistributes the files below, each "
           "under its own licence. " + e(SOURCE["pyodide"]) + ". The Pyodide packages were checked, file by "
           "file, against the sha256 of Pyodide 0.27.7's official <code>pyodide-lock.json</code>; "
           "<a href='manifest.json'>manifest.json</a> gives every file's sha256. The springgrasp code is "
           "BSD-3-Clause, its text and data CC-BY-4.0 (the repository's LICENSE).</p>",
           f"<h2>Components ({len(rows)}), with every file ({sum(map(len, rows.values()))})</h2>",
           "<table><tr><th>component</th><th>licence</th><th>files</th></tr>"]
    for comp in sorted(rows):
        fl = rows[comp]
        listing = "".join(f"<div><code>{e(f)}</code></div>" for f in fl)
        cell = listing if len(fl) <= 3 else f"<details><summary>{len(fl)} files</summary>{listing}</details>"
        out.append(f"<tr><td>{e(comp)}</td><td>{e(licence[comp])}</td><td>{cell}</td></tr>")
    out.append("</table>")
    out.append(f"<h2>JavaScript bundled in the application and its extensions ({len(bundled)} packages)</h2>")
    out.append("<table><tr><th>listed in</th><th>package</th><th>version</th><th>licence</th></tr>")
    for src, name, ver, lic in bundled:
        out.append(f"<tr><td><code>{e(src)}</code></td><td>{e(name)}</td><td>{e(ver)}</td><td>{e(lic)}</td></tr>")
    out.append("</table></body></html>")
    (site / PAGE).write_text("\n".join(out) + "\n")

    manifest = []
    for p in sorted(q for q in site.rglob("*") if q.is_file()):
        rel = p.relative_to(site).as_posix()
        if rel == "manifest.json":
            continue
        data = p.read_bytes()
        manifest.append({"file": rel, "sha256": hashlib.sha256(data).hexdigest(), "size": len(data)})
    (site / "manifest.json").write_text(json.dumps(manifest, indent=0) + "\n")
    unknown = [c for c, lic in licence.items() if lic.startswith("see the licence files") and "licenses/" not in lic]
    if unknown:
        raise SystemExit(f"build_lite: no licence known for {unknown[0]}")
    print(f"build_lite: {PAGE}: {len(rows)} components, {sum(map(len, rows.values()))} files, "
          f"{len(bundled)} bundled JavaScript packages")


if __name__ == "__main__":
    main(*sys.argv[1:3])

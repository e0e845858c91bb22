#!/usr/bin/env bash
# Fetch the JavaScript the built book needs, so that it works offline:
#   MathJax 3 (math), RequireJS and @jupyter-widgets/html-manager (ipywidgets).
# Installs the exact versions of package-lock.json with `npm ci` and copies the
# needed files into book/_assets/ (git-ignored, regenerated on every run).
# _config.yml points Sphinx at it (html_static_path, mathjax_path,
# nb_ipywidgets_js); Sphinx copies it into _build/html/_static/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

command -v npm >/dev/null || { echo "fetch_assets: npm not found" >&2; exit 1; }

npm ci --no-audit --no-fund --ignore-scripts --loglevel=error

dest=book/_assets
rm -rf "$dest"
mkdir -p "$dest/mathjax" "$dest/requirejs" "$dest/html-manager"

# MathJax 3: the whole es5 tree (components load extensions and fonts lazily,
# relative to tex-chtml.js).
cp -R node_modules/mathjax/es5/. "$dest/mathjax/"
cp node_modules/mathjax/LICENSE "$dest/mathjax/LICENSE"

cp node_modules/requirejs/require.js "$dest/requirejs/require.js"

# html-manager's AMD bundle includes @jupyter-widgets/base, controls and
# output; its webpack public path is the script's own directory, so the font
# files it references must sit next to it.
hm=node_modules/@jupyter-widgets/html-manager/dist
cp "$hm/embed-amd.js" "$dest/html-manager/"
find "$hm" -maxdepth 1 -type f \( -name '*.woff' -o -name '*.woff2' -o -name '*.ttf' -o -name '*.eot' -o -name '*.svg' \) \
  -exec cp {} "$dest/html-manager/" \;
cp tools/assets/require-config.js "$dest/html-manager/require-config.js"

# The book's own stylesheet and script (committed in tools/assets/).
cp tools/assets/book.css "$dest/book.css"
cp tools/assets/book.js "$dest/book.js"

for f in book.css book.js mathjax/tex-chtml.js requirejs/require.js html-manager/require-config.js html-manager/embed-amd.js; do
  [[ -s "$dest/$f" ]] || { echo "fetch_assets: missing $dest/$f" >&2; exit 1; }
done
echo "fetch_assets: offline assets in $dest ($(du -sh "$dest" | cut -f1))"

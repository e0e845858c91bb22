#!/usr/bin/env bash
# Build a PDF of the book, offline: _build/pdf/springgrasp.pdf (log: _build/build-pdf.log)
#   1. TeX Live from Debian when xelatex, latexmk, pdftotext or make is missing
#      (apt-get, as root or with sudo; fonts and LaTeX packages come from these
#      packages only, nothing is fetched at build time),
#   2. .venv from requirements-lock.txt + springgrasp (tools/setup_venv.sh),
#   3. tools/stage_pdf.py: a copy of the book in _build/pdf-src/ with executed
#      notebooks: those of the last HTML build (_build/jupyter_execute/) when
#      they are up to date, else the notebooks are executed (always with
#      --execute); widget outputs and HTML-only players are replaced by a line
#      saying they are live in the HTML (and an animation by its first frame),
#   4. jupyter-book build --builder pdflatex -W -n --keep-going: Sphinx's LaTeX
#      builder (any warning or broken reference fails), then latexmk with xelatex.
# Usage: bash tools/build_pdf.sh [--execute]
# Check the result with: .venv/bin/python tools/check_pdf.py  (CI does).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT="$PWD"

# TeX Live 2022 (Debian bookworm): texlive-xetex brings texlive-latex-extra,
# -latex-recommended, -pictures and fonts-lmodern (Latin Modern Math); Sphinx's
# xelatex set-up needs the GNU FreeFont (fonts-freefont-otf) and
# texlive-fonts-recommended (rsfs, zapfding metrics); poppler-utils for the check.
TEX_PACKAGES=(texlive-xetex latexmk texlive-fonts-recommended fonts-freefont-otf poppler-utils make)
missing=()
for tool in xelatex latexmk pdftotext make; do command -v "$tool" >/dev/null || missing+=("$tool"); done
[[ "$(fc-list : family 2>/dev/null)" == *FreeSerif* ]] || missing+=(FreeSerif)
kpsewhich rsfs10.tfm >/dev/null 2>&1 || missing+=(rsfs10.tfm)
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "build_pdf: missing ${missing[*]}: installing ${TEX_PACKAGES[*]} from Debian"
  SUDO=""
  [[ "$(id -u)" -eq 0 ]] || SUDO="sudo"
  start=$SECONDS
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -q --no-install-recommends \
    "${TEX_PACKAGES[@]}"
  echo "build_pdf: TeX Live installed in $((SECONDS - start)) s"
fi
xelatex --version | sed -n 1p

bash tools/setup_venv.sh

start=$SECONDS
STAGE="$ROOT/_build/pdf-src"
.venv/bin/python tools/stage_pdf.py --out "$STAGE" "$@"
rm -rf "$ROOT/_build/pdf"
mkdir -p "$ROOT/_build/pdf"
# LATEXOPTS: never wait for input on a TeX error; LATEXMKOPTS=-xelatex: one
# xdvipdfmx at the end instead of a PDF on every pass (Sphinx's Makefile).
(cd "$STAGE" && LATEXOPTS="-interaction=nonstopmode -halt-on-error" LATEXMKOPTS="-xelatex" \
  "$ROOT/.venv/bin/jupyter-book" build . --builder pdflatex -W -n --keep-going < /dev/null) \
  2>&1 | tee "$ROOT/_build/build-pdf.log"
LATEX="$STAGE/_build/latex"
cp "$LATEX/springgrasp.pdf" "$LATEX/springgrasp.log" "$ROOT/_build/pdf/"
# beside the HTML pages too: their footer links to it (../springgrasp.pdf from book/*.html)
if [[ -d "$ROOT/_build/html" ]]; then cp "$LATEX/springgrasp.pdf" "$ROOT/_build/html/springgrasp.pdf"; fi
echo "build_pdf: built _build/pdf/springgrasp.pdf ($(pdfinfo "$ROOT/_build/pdf/springgrasp.pdf" | awk '/^Pages:/ {print $2}') pages) in $((SECONDS - start)) s"

#!/usr/bin/env bash
# Open the book's notebooks live in JupyterLab, with the project's .venv:
#   bash tools/lab.sh [extra jupyter-lab options]
# Creates or reuses .venv (tools/setup_venv.sh: requirements-lock.txt, which
# pins JupyterLab and the ipywidgets lab extension, + springgrasp editable),
# then starts JupyterLab on 127.0.0.1 in book/. Markdown cells are rendered as
# MyST by jupyterlab-myst ({ref}/{doc} links, admonitions, as in the book). The
# kernel "python3" is the venv's own (JUPYTER_PREFER_ENV_PATH puts its
# kernelspec before any kernel of the same name registered for the user). As
# root JupyterLab needs --allow-root, which is added then.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash tools/setup_venv.sh
export JUPYTER_PREFER_ENV_PATH=1
# No news prompt, news or update checks for this server: the defaults of
# tools/lab-overrides.json, in a throw-away settings directory (the user's own
# settings still win).
app_settings="$(mktemp -d)"
trap 'rm -rf "$app_settings"' EXIT
cp tools/lab-overrides.json "$app_settings/overrides.json"
args=(--ServerApp.ip=127.0.0.1 --ServerApp.root_dir="$PWD" --LabApp.app_settings_dir="$app_settings")
[[ "$(id -u)" -eq 0 ]] && args+=(--allow-root)
echo "lab: JupyterLab from .venv; open a chapter under book/ and run it (Run > Run All Cells)"
.venv/bin/jupyter lab "${args[@]}" "$@" book/

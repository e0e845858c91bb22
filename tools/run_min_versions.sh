#!/usr/bin/env bash
# The library's tests on the oldest dependency versions that pyproject.toml allows.
#
#   bash tools/run_min_versions.sh                 # oldest numpy/scipy/matplotlib allowed, python3.11
#   bash tools/run_min_versions.sh --set pyodide   # the versions of the live book (Pyodide 0.27.7)
#   bash tools/run_min_versions.sh --python python3.12 [pytest args...]
#
# A throw-away venv (.venv-min-SET-PYVER, rebuilt on every run) gets:
#   * numpy, scipy and matplotlib at exactly the lower bounds of pyproject.toml's
#     `dependencies` (--set oldest), or at the versions Pyodide 0.27.7 carries
#     (--set pyodide: numpy 2.0.2, scipy 1.14.1, matplotlib 3.8.4), binary wheels only;
#   * the test tools (pytest, hypothesis, ipywidgets, nbval, ...) and everything else at
#     the versions of requirements-lock.txt (used as constraints), and pymunk (a small
#     extra whose tests do not skip without it);
#   * springgrasp itself, editable, --no-deps.
# Then pytest runs tests/ (not the notebooks). MuJoCo and distributed are not installed,
# so the tests that simulate with MuJoCo skip themselves;
# tests/test_optional_dependencies.py, which counts those skips against an install
# that has the extras, is left out, and so is the one test that runs Sphinx's LaTeX
# builder (book tooling, not the library). Extra arguments go to pytest (default: -n 2).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

SET=oldest
PYTHON="${PYTHON:-python3.11}"
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --set) SET="$2"; shift 2 ;;
    --python) PYTHON="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
[[ ${#args[@]} -gt 0 ]] || args=(-n 2)
command -v "$PYTHON" >/dev/null && "$PYTHON" -c 'import sys' 2>/dev/null \
  || { echo "run_min_versions: $PYTHON not found" >&2; exit 2; }
pyver="$("$PYTHON" -c 'import sys; print("%d.%d" % sys.version_info[:2])')"

case "$SET" in
  oldest)
    # name==lower-bound for each run-time dependency of pyproject.toml
    mapfile -t pins < <("$PYTHON" - <<'EOF'
import re, tomllib
deps = tomllib.load(open("pyproject.toml", "rb"))["project"]["dependencies"]
for d in deps:
    m = re.fullmatch(r"\s*([A-Za-z0-9_.-]+)\s*>=\s*([0-9][0-9.]*)\s*", d)
    if not m:
        raise SystemExit(f"run_min_versions: no lower bound to test in dependency {d!r}")
    print(f"{m[1]}=={m[2]}")
EOF
    ) ;;
  pyodide) pins=(numpy==2.0.2 scipy==1.14.1 matplotlib==3.8.4) ;;
  *) echo "run_min_versions: --set must be oldest or pyodide, not $SET" >&2; exit 2 ;;
esac

VENV=".venv-min-$SET-$pyver"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# The lock as constraints, without the packages pinned above.
names="$(printf '%s\n' "${pins[@]}" | cut -d= -f1 | tr 'A-Z_' 'a-z-')"
while IFS= read -r line; do
  name="$(echo "${line%%==*}" | tr 'A-Z_' 'a-z-')"
  grep -qxF "$name" <<<"$names" || echo "$line"
done < <(grep -E '^[A-Za-z0-9_.-]+==' requirements-lock.txt) > "$tmp/constraints.txt"

start=$SECONDS
rm -rf "$VENV"
"$PYTHON" -m venv "$VENV"
export PIP_DISABLE_PIP_VERSION_CHECK=1
echo "run_min_versions: $VENV ($("$PYTHON" --version)): ${pins[*]}"
"$VENV/bin/python" -m pip install --quiet --only-binary :all: -c "$tmp/constraints.txt" "${pins[@]}" \
  pytest pytest-xdist hypothesis pytest-benchmark ipywidgets nbval nbformat PyYAML pillow setuptools wheel pymunk \
  2>&1 | grep -v "is ignored" || true
"$VENV/bin/python" -m pip install --quiet --no-deps --no-build-isolation -e .
"$VENV/bin/python" -m pip check
"$VENV/bin/python" -c 'import numpy, scipy, matplotlib, springgrasp
print("run_min_versions: numpy", numpy.__version__, "scipy", scipy.__version__,
      "matplotlib", matplotlib.__version__, "springgrasp", springgrasp.__version__)'
echo "run_min_versions: venv ready in $((SECONDS - start)) s"

set +e
"$VENV/bin/python" -m pytest tests -p no:cacheprovider --ignore=tests/test_optional_dependencies.py \
  --deselect tests/test_tables.py::test_the_latex_builder_gets_a_real_table \
  -W "ignore::DeprecationWarning" "${args[@]}"
rc=$?
set -e
echo "run_min_versions: $SET versions on Python $pyver: pytest exit $rc in $((SECONDS - start)) s"
exit $rc

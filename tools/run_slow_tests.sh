#!/usr/bin/env bash
# The slow tests, a CI stage of their own: the whole recomputations that the default run
# (bash tools/run_tests.sh) samples, the builds (wheel, LaTeX) and the nested pytest runs
# (optional dependencies hidden, the drift gate on a perturbed notebook): pytest -m slow.
# Extra arguments are passed to pytest (e.g. -k name; -n 0 runs in one process).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash tools/setup_venv.sh

set +e
.venv/bin/python -m pytest tests -m slow -n auto "$@"
rc=$?
set -e
if [[ $rc -eq 5 ]]; then
  echo "run_slow_tests: ERROR: no slow tests collected" >&2
  exit 1
fi
exit $rc

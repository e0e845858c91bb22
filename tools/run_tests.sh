#!/usr/bin/env bash
# Run all checks: the library tests (tests/) and the notebook drift gate
# (pytest --nbval-lax over book/*.ipynb), in one pytest session, in .venv.
# Extra arguments are passed to pytest (e.g. -x, -k name; -n 0 runs in one process).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash tools/setup_venv.sh

# Say so loudly if tests/ has no tests yet (the notebooks still run below).
set +e
.venv/bin/python -m pytest --collect-only -q tests >/dev/null 2>&1
collect_rc=$?
set -e
if [[ $collect_rc -eq 5 ]]; then
  echo "run_tests: WARNING: no tests collected under tests/" >&2
elif [[ $collect_rc -ne 0 ]]; then
  echo "run_tests: collecting tests/ failed (exit $collect_rc); the run below shows why" >&2
fi

shopt -s nullglob
notebooks=(book/*.ipynb)
if [[ ${#notebooks[@]} -eq 0 ]]; then
  echo "run_tests: ERROR: no notebooks under book/" >&2
  exit 1
fi

set +e
# -n auto --dist loadfile: one worker per core (pytest-xdist); a test file, or a notebook with its
# kernel, stays on one worker.
.venv/bin/python -m pytest tests "${notebooks[@]}" -n auto --dist loadfile \
  --nbval-lax --nbval-current-env --nbval-cell-timeout=600 "$@"
rc=$?
set -e
if [[ $rc -eq 5 ]]; then
  echo "run_tests: ERROR: pytest collected no tests at all" >&2
  exit 1
fi
exit $rc

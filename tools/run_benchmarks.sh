#!/usr/bin/env bash
# Run the benchmarks (benchmarks/, pytest-benchmark) in .venv: every benchmark beside its
# baseline (the library at an earlier git revision, or the full re-render of a figure) in the
# same run. Not part of the default test run (bash tools/run_tests.sh). Needs the git history
# (the baseline revision is read with git archive). Extra arguments go to pytest, e.g.
#   bash tools/run_benchmarks.sh benchmarks/test_bench_stability.py -k design
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup_venv.sh >/dev/null
args=("$@")
[[ ${#args[@]} -gt 0 && "${args[0]}" != -* ]] || args=(benchmarks "${args[@]}")
exec .venv/bin/python -m pytest -p no:cacheprovider --benchmark-enable --benchmark-columns=min,median,mean,rounds \
  --benchmark-group-by=group "${args[@]}"

"""Benchmarks (pytest-benchmark), outside the default test run: ``bash tools/run_benchmarks.sh``.

Each benchmark has the old path as its baseline in the same run and the same group: the
library at an earlier git revision (:mod:`baseline`), or the full re-render of a figure
(:mod:`naive_render`) for the explorers.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

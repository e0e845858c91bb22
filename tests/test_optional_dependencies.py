"""Without MuJoCo, only the tests that simulate with it are skipped: the analytic walkers, the
adaptive area, the labels, the comparison of springgrasp.sim and the pymunk engine still run;
without pymunk, only the tests that simulate with pymunk are skipped."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_without_mujoco_only_the_simulating_tests_skip(tmp_path):
    (tmp_path / "hide_mujoco.py").write_text('import sys\nsys.modules["mujoco"] = None  # import mujoco fails\n')
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    files = ["tests/sim/test_model.py", "tests/sim/test_run.py", "tests/sim/test_analytic.py",
             "tests/sim/test_outcome_map.py", "tests/sim/test_area.py", "tests/sim/test_regeneration.py",
             "tests/sim/test_compare.py", "tests/sim/test_pymunk_gripper.py", "tests/sim/test_engines.py",
             "tests/plotting/test_simulation.py"]
    # the slow analytic tests (fine grids, walker against walker) run in the main pytest run already
    slow = "not fine_uniform_grid and not agrees_with_follow and not stored_study_areas"
    run = subprocess.run([sys.executable, "-m", "pytest", "-p", "hide_mujoco", "-p", "no:cacheprovider", "-q", "-rs",
                          "-k", slow, *files], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-3000:]
    passed = int(re.search(r"(\d+) passed", out).group(1))
    # -rs lists each skipped test function once (its parametrizations counted together)
    skips = re.findall(r"^SKIPPED \[\d+\] ([^:]+:\d+): (.*)$", out, re.M)
    marked = sum(Path(ROOT, f).read_text().count("@requires_mujoco\n") for f in files)
    assert all("requires mujoco" in reason for _, reason in skips), out[-3000:]
    assert len({loc for loc, _ in skips}) == marked and passed >= 20, out[-3000:]
    assert out.count("requires mujoco") >= 1


@pytest.mark.slow
def test_without_pymunk_only_the_pymunk_tests_skip(tmp_path):
    (tmp_path / "hide_pymunk.py").write_text('import sys\nsys.modules["pymunk"] = None  # import pymunk fails\n')
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    files = ["tests/sim/test_pymunk_gripper.py", "tests/sim/test_engines.py"]
    run = subprocess.run([sys.executable, "-m", "pytest", "-p", "hide_pymunk", "-p", "no:cacheprovider", "-q", "-rs",
                          *files], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-3000:]
    passed = int(re.search(r"(\d+) passed", out).group(1))
    # -rs lists each skipped test function once (its parametrizations counted together)
    skips = re.findall(r"^SKIPPED \[\d+\] ([^:]+:\d+): (.*)$", out, re.M)
    marked = sum(Path(ROOT, f).read_text().count("@requires_pymunk\n") for f in files)
    assert all("requires pymunk" in reason for _, reason in skips), out[-3000:]
    # what needs no pymunk still runs: the bad engine settings and the stored comparison of the engines
    assert len({loc for loc, _ in skips}) == marked and passed >= 4, out[-3000:]
    assert out.count("requires pymunk") >= 1

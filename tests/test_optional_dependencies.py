"""Without MuJoCo, only the tests that simulate with it are skipped: the analytic walkers, the
adaptive area, the labels, the comparison of springgrasp.sim and the pymunk engine still run;
without pymunk, only the tests that simulate with pymunk are skipped."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_without_mujoco_only_the_simulating_tests_skip(tmp_path):
    (tmp_path / "hide_mujoco.py").write_text('import sys\nsys.modules["mujoco"] = None  # import mujoco fails\n')
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    files = ["tests/test_sim.py", "tests/test_sim_study.py", "tests/test_sim_pymunk.py"]
    # the slow analytic tests (fine grids, walker against walker) run in the main pytest run already
    slow = "not fine_uniform_grid and not agrees_with_follow and not stored_study_areas"
    run = subprocess.run([sys.executable, "-m", "pytest", "-p", "hide_mujoco", "-p", "no:cacheprovider", "-q", "-rs",
                          "-k", slow, *files], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-3000:]
    passed = int(re.search(r"(\d+) passed", out).group(1))
    skipped = int(re.search(r"(\d+) skipped", out).group(1))
    marked = sum(Path(ROOT, f).read_text().count("@requires_mujoco\n") for f in files)
    assert skipped == marked and passed >= 20, out[-3000:]
    assert out.count("requires mujoco") >= 1


def test_without_pymunk_only_the_pymunk_tests_skip(tmp_path):
    (tmp_path / "hide_pymunk.py").write_text('import sys\nsys.modules["pymunk"] = None  # import pymunk fails\n')
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    files = ["tests/test_sim_pymunk.py"]
    run = subprocess.run([sys.executable, "-m", "pytest", "-p", "hide_pymunk", "-p", "no:cacheprovider", "-q", "-rs",
                          *files], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-3000:]
    passed = int(re.search(r"(\d+) passed", out).group(1))
    skipped = int(re.search(r"(\d+) skipped", out).group(1))
    marked = sum(Path(ROOT, f).read_text().count("@requires_pymunk\n") for f in files)
    assert skipped == marked and passed >= 5, out[-3000:]
    assert out.count("requires pymunk") >= 1

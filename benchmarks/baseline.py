"""The baseline of the benchmarks: the library at an earlier git revision, imported
beside the current one under another name.

``load_revision(rev)`` extracts ``src/springgrasp`` at ``rev`` (``git archive``) into a
cache folder and imports it as the package ``springgrasp_<rev>``; the package uses
relative imports only, so the old modules import each other, not the current ones.
"""
from __future__ import annotations

import importlib.util
import io
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[1]

#: The last revision before the stability engine was vectorised over K and the design over
#: its samples: the baseline of the stability and design benchmarks.
BASELINE_REV = "1d8ed23"
#: The last revision whose Coulomb-aware design counted 100 x 100 cells and took the best
#: of its K sweep: the baseline of the Coulomb-aware design benchmarks.
COULOMB_BASELINE_REV = "eefd90a"


def revision_tree(rev: str) -> tuple[str, Path]:
    """``src/springgrasp`` at git revision ``rev`` extracted (``git archive``) into a cache
    folder: the full commit hash and the folder holding ``src``."""
    sha = subprocess.run(["git", "rev-parse", "--verify", f"{rev}^{{commit}}"], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout.strip()
    dest = Path(tempfile.gettempdir()) / f"springgrasp-baseline-{sha}"
    if not (dest / "src" / "springgrasp" / "__init__.py").exists():
        tar = subprocess.run(["git", "archive", sha, "src/springgrasp"], cwd=ROOT, check=True,
                             capture_output=True).stdout
        with tarfile.open(fileobj=io.BytesIO(tar)) as tf:
            tf.extractall(dest, filter="data")
    return sha, dest


def load_revision(rev: str = BASELINE_REV) -> ModuleType:
    """The package ``springgrasp`` as it was at git revision ``rev``, named ``springgrasp_<rev>``."""
    sha, dest = revision_tree(rev)
    name = f"springgrasp_{sha[:7]}"
    if name in sys.modules:
        return sys.modules[name]
    pkg = dest / "src" / "springgrasp"
    spec = importlib.util.spec_from_file_location(name, pkg / "__init__.py", submodule_search_locations=[str(pkg)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def submodule(rev: str, mod: str) -> ModuleType:
    """``springgrasp.<mod>`` at revision ``rev``."""
    pkg = load_revision(rev)
    return importlib.import_module(f"{pkg.__name__}.{mod}")

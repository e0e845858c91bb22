"""The wheel holds the inputs and the documents the public loaders return; the raw campaign
records (JSON lines) stay in the repository's ``data/records``.

The wheel is built from a copy of the checkout (``pip wheel --no-deps
--no-build-isolation --no-index``: offline, with the venv's setuptools and
wheel), installed non-editable into a temporary directory, and imported in a
fresh interpreter that sees that directory first and neither ``src/`` nor the
editable install of the venv (``python -I -S``: no ``site``, so no ``.pth``
finder; the venv's site-packages are appended for NumPy and the rest).  There
every stored result is loaded through the public loaders and must be
non-empty and equal to what the same loaders give from the source tree; then
stored files are deleted from the installation and the loaders must name the
missing path and the command that regenerates it; the records reader, given no file,
must say where the records are and which command regenerates them.
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import io
import json
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest

import springgrasp
from springgrasp._stored import DATA_DIR, RECORDS, RECORDS_DIR, STORED

ROOT = Path(__file__).resolve().parents[1]

#: Loads every stored result through the public loaders; prints {name: [sha256, size]} as JSON.
LOAD = r'''
import hashlib, json, sys
import springgrasp
from springgrasp.replication import paper_values, read_data, stored_design_table, stored_table
from springgrasp.sim.outcome_map import load_campaign
from springgrasp.sim.compare import load_study
from springgrasp.sim.regeneration import load_regeneration
from springgrasp.sim.engines import load_engine_comparison

def digest(obj):
    text = json.dumps(obj, sort_keys=True, default=str)
    return [hashlib.sha256(text.encode()).hexdigest(), len(obj)]

out = {"__file__": springgrasp.__file__}
for name in NAMES:
    out["read_data:" + name] = digest(read_data(name))
out["paper_values"] = digest(paper_values())
out["stored_table"] = digest(stored_table())
out["stored_design_table"] = digest(stored_design_table())
out["load_campaign"] = digest(load_campaign())
out["load_study"] = digest(load_study())
out["load_regeneration"] = digest(load_regeneration())
out["load_engine_comparison"] = digest(load_engine_comparison())
print(json.dumps(out))
'''

#: Deletes stored files of the installation and prints the loaders' errors as JSON.
MISSING = r'''
import json, os, sys
import springgrasp
from springgrasp._stored import DATA_DIR
from springgrasp.replication import read_data
from springgrasp.sim.outcome_map import load_campaign
from springgrasp.sim.compare import load_study
from springgrasp.sim.area_campaign import read_records
from springgrasp.sim.regeneration import load_regeneration
from springgrasp.sim.engines import load_engine_comparison

calls = {"sim_area_records.jsonl": read_records, "sim_campaign.json": load_campaign, "sim_area.json": load_study,
         "sim_regeneration.json": load_regeneration, "sim_engines.json": load_engine_comparison,
         "reproduction.json": lambda: read_data("reproduction")}
out = {}
for name, call in calls.items():
    if name.endswith(".json"):
        os.remove(DATA_DIR / name)  # the records are not installed at all
    try:
        call()
        out[name] = None
    except FileNotFoundError as exc:
        out[name] = str(exc)
print(json.dumps(out))
'''

NAMES = sorted(n[:-5] for n in STORED if n.endswith(".json"))


def _run(code: str, target: Path, cwd: Path) -> dict:
    """Run ``code`` in ``python -I -S`` with ``target`` first on ``sys.path`` and check where springgrasp came from."""
    paths = [str(target)] + site.getsitepackages()
    prelude = (f"import sys\nsys.path[:0] = {paths!r}\nNAMES = {NAMES!r}\n"
               "import springgrasp, pathlib\n"
               f"assert pathlib.Path(springgrasp.__file__).resolve().is_relative_to(pathlib.Path({str(target)!r}).resolve()), "
               "springgrasp.__file__\n")
    proc = subprocess.run([sys.executable, "-I", "-S", "-c", prelude + code], capture_output=True, text=True, cwd=cwd,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _digests_here() -> dict:
    ns: dict = {"NAMES": NAMES}
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        exec(LOAD, ns)  # the same loaders, in this interpreter (the source tree)
    return json.loads(buf.getvalue().strip().splitlines()[-1])


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """The wheel built from a copy of the checkout, installed (not editable) into a temporary directory."""
    for mod in ("setuptools", "wheel"):
        assert importlib.util.find_spec(mod) is not None, f"{mod} must be in the venv (pinned in requirements-lock.txt)"
    tmp = tmp_path_factory.mktemp("wheel")
    src = tmp / "checkout"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    shutil.copytree(ROOT / "src", src / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", "*.pyc"))
    dist, target = tmp / "dist", tmp / "site"
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input"]
    proc = subprocess.run(pip + ["wheel", "--no-deps", "--no-build-isolation", "--no-index", "-q", str(src), "-w", str(dist)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    wheels = list(dist.glob("springgrasp-*.whl"))
    assert len(wheels) == 1, wheels
    proc = subprocess.run(pip + ["install", "--no-deps", "--no-index", "-q", "--target", str(target), str(wheels[0])],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return target


def test_every_stored_file_is_listed_with_its_command():
    """Each file in ``springgrasp/data`` is one the library knows how to load and to regenerate."""
    on_disk = {p.name for p in DATA_DIR.iterdir() if p.is_file()} | {p.name for p in RECORDS_DIR.iterdir() if p.is_file()}
    assert on_disk == set(STORED), (sorted(on_disk - set(STORED)), sorted(set(STORED) - on_disk))
    assert {p.name for p in RECORDS_DIR.iterdir() if p.is_file()} == RECORDS


@pytest.mark.slow
def test_wheel_ships_the_stored_files(installed):
    shipped = {p.name for p in (installed / "springgrasp" / "data").iterdir()}
    assert shipped == set(STORED) - RECORDS
    for name in shipped:
        a, b = installed / "springgrasp" / "data" / name, DATA_DIR / name
        assert hashlib.sha256(a.read_bytes()).digest() == hashlib.sha256(b.read_bytes()).digest(), name


@pytest.mark.slow
def test_installed_loaders_give_the_source_tree_results(installed, tmp_path):
    there = _run(LOAD, installed, tmp_path)
    here = _digests_here()
    assert Path(there.pop("__file__")).resolve().is_relative_to(installed.resolve())
    assert Path(here.pop("__file__")).resolve().is_relative_to(Path(springgrasp.__file__).resolve().parent)
    assert there.keys() == here.keys()
    for key, (sha, size) in there.items():
        assert size > 0, f"{key} is empty in the installed package"
        assert [sha, size] == here[key], key


@pytest.mark.slow
def test_installed_loaders_name_a_missing_file_and_its_command(installed, tmp_path):
    broken = tmp_path / "site"
    shutil.copytree(installed, broken)
    errors = _run(MISSING, broken, tmp_path)
    for name, msg in errors.items():
        assert msg is not None, f"loading a missing {name} did not fail"
        # the records directory of an installation is beside its site directory: absent
        where = broken.parent / "data" / "records" if name in RECORDS else broken / "springgrasp" / "data"
        assert str((where / name).resolve()) in msg, msg
        assert STORED[name] in msg, msg
        assert (f"data/records/{name}" in msg) == (name in RECORDS), msg


def test_a_missing_records_file_is_an_error_not_an_empty_campaign(tmp_path):
    """Only the campaign itself starts from a missing records file; a reader refuses it."""
    from springgrasp.errors import InvalidParameterError
    from springgrasp.sim.area_campaign import read_records

    with pytest.raises(InvalidParameterError, match="no such file") as exc:
        read_records(tmp_path / "none.jsonl")
    assert exc.value.parameter == "path"
    assert read_records()[1], "the stored records are empty"

#!/usr/bin/env python
"""Re-simulate a random sample of the stored S_sim records and say how many regenerate.

For each record of the sample the closing is run again (from its stored start, and with
``--perturb EPS`` from a start EPS away in theta2 and p2) and compared with the stored
outcome and end state (springgrasp.sim.regeneration).  Prints the fractions; with ``--out``
also writes them as JSON (the book's simulation chapter reads ``data/sim_regeneration.json``).

Usage::

    python scripts/regenerate_records.py --sample 500 [--perturb 1e-12] [--workers 2] [--seed 0]
    python scripts/regenerate_records.py --sample 500 --store   # both runs, into data/sim_regeneration.json
    python scripts/regenerate_records.py --check-ranges         # tests/data/sim_check_ranges.json
    python scripts/regenerate_records.py --all-files --sample 100 --store   # every records file

``--all-files --knife-edges --store`` re-simulates every stored knife-edge record of the files and adds
them to each file's entry.  ``--all-files`` re-simulates a random sample of ``--sample`` records of every stored records file
(``--files NAME ...`` only those, replacing their entries in the stored document) from the stored
starts and, with ``--store``, writes ``data/sim_regeneration_files.json``: per file the counts of
springgrasp.sim.regeneration.RegenerationReport, the knife edges (a distal contact within
KNIFE_EDGE_P2 = 1e-3 L of the distal joint, stored or new) counted apart, and every changed outcome.

``--check-ranges`` stores, for the small sample the tests re-simulate in CI
(springgrasp.sim.regeneration.check_sample), the range of every closing over 32 perturbed
starts and K (1 +- 4 ulp): what a run on another machine is compared with.
"""
from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from springgrasp.sim.regeneration import PERTURBATION, check_sample, perturbed_range, regenerate_sample
from springgrasp.sim.area_campaign import read_records

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "src" / "springgrasp" / "data"


def machine() -> dict:
    """What the numbers depend on: the CPU and the numeric libraries."""
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import mujoco

    return {"machine": platform.machine(), "cpu": cpu, "python": platform.python_version(),
            "numpy": np.__version__, "mujoco": mujoco.__version__}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sample", type=int, default=100, help="number of records (default 100)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--perturb", type=float, default=0.0, help="start this far from the stored start [rad, L]")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--check-ranges", action="store_true",
                    help="store the perturbed ranges of the CI sample in tests/data/sim_check_ranges.json")
    ap.add_argument("--store", action="store_true",
                    help=f"run from the stored starts and from starts {PERTURBATION:g} away; write data/sim_regeneration.json")
    ap.add_argument("--all-files", action="store_true", help="a sample of every stored records file")
    ap.add_argument("--files", nargs="+", default=None, metavar="NAME", help="with --all-files: only these files")
    ap.add_argument("--knife-edges", action="store_true",
                    help="with --all-files: re-simulate every stored knife-edge record of the files instead of a sample")
    args = ap.parse_args(argv)
    if args.all_files and args.knife_edges:
        return knife_edges(args)
    if args.all_files:
        return all_files(args)
    if args.check_ranges:
        header, recs = read_records()
        keys = check_sample(recs, header)
        t0 = time.time()
        out = {"_about": "Written by scripts/regenerate_records.py --check-ranges: for the stored S_sim records that "
                         "tests/sim/test_regeneration.py re-simulates, the range of each closing over 32 starts 1e-12 away "
                         "and K (1 +- 4 ulp) (springgrasp.sim.regeneration.perturbed_range).",
               "machine": machine(), "perturbation": PERTURBATION,
               "records": {k: {"record": recs[k], **perturbed_range(recs[k], header)} for k in keys}}
        path = ROOT / "tests" / "data" / "sim_check_ranges.json"
        path.write_text(json.dumps(out, indent=1) + "\n")
        print(f"wrote {path} ({len(keys)} records, {time.time() - t0:.0f} s)", file=sys.stderr)
        return 0
    runs = [0.0, PERTURBATION] if args.store else [args.perturb]
    out = {"_about": "Written by scripts/regenerate_records.py: stored S_sim records (sim_area_records.jsonl) "
                     "re-simulated from their stored starts and from perturbed starts (springgrasp.sim.regeneration).",
           "machine": machine(),
           "sample": args.sample, "seed": args.seed, "runs": []}
    with ProcessPoolExecutor(args.workers) if args.workers > 1 else _Serial() as ex:
        for eps in runs:
            t0 = time.time()
            rep = regenerate_sample(args.sample, seed=args.seed, perturbation=eps,
                                    executor=ex if args.workers > 1 else None)
            print(f"--- starts {eps:g} from the stored ones ({time.time() - t0:.0f} s)\n{rep.summary()}")
            for d in rep.differing:
                print(f"    {d['key']}: {d['stored']} -> {d['new']} (settled {d['settled']}, p2/L2 {d['p2_over_L2']})")
            out["runs"].append(rep.to_dict())
    if args.store:
        path = DATA / "sim_regeneration.json"
        path.write_text(json.dumps(out, indent=1) + "\n")
        print(f"wrote {path}", file=sys.stderr)
    return 0


def all_files(args) -> int:
    from springgrasp.sim.regeneration import KNIFE_EDGE_P2, records_files, regenerate_files

    path = DATA / "sim_regeneration_files.json"
    names = args.files or records_files()
    t0 = time.time()

    def progress(name, rep):
        print(f"--- {name} ({time.time() - t0:.0f} s)\n{rep.summary()}\n"
              f"knife edges: {rep.n_knife_edge_same_outcome}/{rep.n_knife_edge} same outcome; decided off the "
              f"edges: {rep.n_decided_off_edge_same_outcome}/{rep.n_decided_off_edge}", flush=True)
        for d in rep.differing:
            print(f"    {d['key']}: {d['stored']} -> {d['new']} (settled {d['settled']}, p2/L2 {d['p2_over_L2']}, "
                  f"knife edge {d['knife_edge']}, decided {d['decided']})", flush=True)

    with ProcessPoolExecutor(args.workers) if args.workers > 1 else _Serial() as ex:
        res = regenerate_files(args.sample, seed=args.seed, names=names, executor=ex if args.workers > 1 else None,
                               progress=progress)
    if not args.store:
        return 0
    doc = json.loads(path.read_text()) if args.files and path.exists() else {"files": {}}
    for d in doc["files"].values():  # the sample size of each file's run
        d.setdefault("sample", doc.get("sample"))
    for d in res["files"].values():
        d["sample"] = args.sample
    doc.update({"_about": "Written by scripts/regenerate_records.py --all-files --store: a random sample of every "
                          "stored records file re-simulated from its stored starts (springgrasp.sim.regeneration."
                          "regenerate_files); a knife edge is a record whose distal contact, stored or new, lies "
                          "within knife_edge_p2 of the distal joint.",
                "machine": machine(), "seed": args.seed, "knife_edge_p2": KNIFE_EDGE_P2})
    doc["files"].update(res["files"])
    doc.pop("sample", None)
    tot = {}
    for d in doc["files"].values():
        for k, v in d.items():
            if k.startswith("n_") and k != "n_records":
                tot[k] = tot.get(k, 0) + v
    doc["total"] = tot
    path.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {path}", file=sys.stderr)
    return 0


def knife_edges(args) -> int:
    """Every stored knife-edge record of the files re-simulated, into each file's entry of the document."""
    from springgrasp._stored import stored_path
    from springgrasp.sim.regeneration import is_knife_edge, records_files

    path = DATA / "sim_regeneration_files.json"
    doc = json.loads(path.read_text())
    for name in args.files or records_files():
        _, recs = read_records(stored_path(name))
        keys = sorted(k for k, r in recs.items() if is_knife_edge(r))
        if not keys:
            continue
        rep = regenerate_sample(len(keys), path=stored_path(name), keys=keys)
        print(f"--- {name}: the {len(keys)} stored knife edges\n{rep.summary()}", flush=True)
        for d in rep.differing:
            print(f"    {d['key']}: {d['stored']} -> {d['new']} (p2/L2 {d['p2_over_L2']} -> {d['new_p2_over_L2']})")
        doc["files"][name]["knife_edge_records"] = rep.to_dict()
    if args.store:
        path.write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote {path}", file=sys.stderr)
    return 0


class _Serial:
    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False


if __name__ == "__main__":
    raise SystemExit(main())

"""Simulate the design of experiments of the simulated areas (springgrasp.sim.conditions).

Every closing is appended to the records file of its group (the package's
``data/records/sim_area_records.jsonl`` and ``data/records/sim_conditions_*.jsonl``) as soon
as it finishes; running the same command again after an interruption
continues where it stopped.  ``--scheduler ADDRESS`` runs the closings on a
Dask cluster (``distributed``) instead of the local process pool; the records
are the same.  A progress bar is drawn on stderr when it is a terminal; the
run's figures (closings, wall and CPU time, load average) are printed as JSON
and appended to ``--log PATH``.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time


def main(argv=None) -> int:
    from springgrasp.sim.conditions import conditions, run_conditions
    from springgrasp.sim.documents import terminal_progress

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--conditions", nargs="+", default=None, choices=sorted(conditions()), metavar="NAME",
                    help="conditions to run (default: all): " + ", ".join(conditions()))
    ap.add_argument("--workers", type=int, default=2, help="processes of the local pool")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run on the Dask cluster at ADDRESS (e.g. tcp://127.0.0.1:8786)")
    ap.add_argument("--log", default=None, help="append the run's figures (JSON lines) to this file")
    ap.add_argument("--analyse", metavar="OUT", default=None,
                    help="do not simulate: write the curves, error bars and verdicts of the stored records to OUT")
    ap.add_argument("--runs", default=None, help="with --analyse: the --log file of the campaign, stored with it")
    ap.add_argument("--records-dir", default=None, metavar="DIR",
                    help="simulate into the records files of the same names in DIR instead of the package's")
    a = ap.parse_args(argv)
    if a.analyse:
        from springgrasp._json import write
        from springgrasp.sim.verdict import analyse_conditions

        runs = []
        if a.runs:
            with open(a.runs, encoding="utf-8") as fh:
                runs = [json.loads(line) for line in fh if line.strip()]
        doc = analyse_conditions(a.conditions, runs=runs)
        write(a.analyse, doc)
        print(f"wrote {a.analyse}; missing: {sorted(doc['missing'])}", file=sys.stderr)
        return 0
    names = a.conditions or list(conditions())
    load0, t0 = os.getloadavg(), time.perf_counter()
    client = None
    executor = None
    if a.scheduler:
        from distributed import Client

        client = Client(a.scheduler)
        executor = client.get_executor()
    try:
        out = {}
        for n in names:
            t1 = time.perf_counter()
            records = None
            if a.records_dir:
                from pathlib import Path

                from springgrasp.sim.conditions import GROUPS

                records = {g.name: Path(a.records_dir) / g.records for g in GROUPS.values()}
            res = run_conditions([n], workers=a.workers, executor=executor, progress=terminal_progress(),
                                 records=records)[n]
            res["wall_time_s"] = time.perf_counter() - t1
            res["loadavg_end"] = os.getloadavg()
            out[n] = res
            line = {"condition": n, **res, "workers": a.workers, "scheduler": a.scheduler}
            print(json.dumps(line), flush=True)
            if a.log:
                with open(a.log, "a", encoding="utf-8") as fh:
                    fh.write(json.dumps(line) + "\n")
    finally:
        if client is not None:
            client.close()
    print(json.dumps({"total_wall_s": time.perf_counter() - t0, "loadavg_start": load0, "loadavg_end": os.getloadavg(),
                      "n_new": sum(r["n_new"] for r in out.values())}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

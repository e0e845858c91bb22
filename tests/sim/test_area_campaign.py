"""springgrasp.sim.area_campaign: the campaign is independent of the workers and the executor (a Dask
cluster gives the process pool's records), resumes, and shares simulations between label settings."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from springgrasp import InvalidParameterError
from springgrasp.errors import InvalidParameterError
from springgrasp.sim import simulate
from springgrasp.sim.area import sim_label
from springgrasp.sim.area_campaign import Case, read_records, record_key, run_area_campaign

from markers import requires_mujoco


@requires_mujoco
def test_campaign_is_independent_of_workers_and_resumes(tmp_path):
    cases = [Case(0.5, 1.0, 6.0, "base", 1)]
    kw = {"n_theta": 4, "n_p": 4}
    one = run_area_campaign(cases, tmp_path / "a.jsonl", workers=1, **kw)
    part = run_area_campaign(cases, tmp_path / "b.jsonl", workers=2, max_new=3, **kw)
    assert not part["complete"] and part["n_new"] == 3
    rest = run_area_campaign(cases, tmp_path / "b.jsonl", workers=2, **kw)
    assert rest["complete"] and rest["n_reused"] == 3 and rest["n_new"] == one["n_new"] - 3
    _, ra = read_records(tmp_path / "a.jsonl")
    _, rb = read_records(tmp_path / "b.jsonl")
    strip = lambda recs: {k: {f: v for f, v in r.items() if f != "w"} for k, r in recs.items()}  # noqa: E731
    assert strip(ra) == strip(rb)
    tag = cases[0].tag()
    assert one["areas"][tag].area == rest["areas"][tag].area
    # a truncated last line (an interrupted write) is ignored
    with open(tmp_path / "b.jsonl", "a", encoding="utf-8") as fh:
        fh.write('{"key": "x", "o": "3-po')
    assert read_records(tmp_path / "b.jsonl")[1].keys() == rb.keys()
    # other settings are refused
    with pytest.raises(InvalidParameterError):
        run_area_campaign(cases, tmp_path / "a.jsonl", n_theta=5, n_p=4)


def test_record_key_roundtrip():
    c = Case(0.5, 1.5, 4.5, "damping/2", 0, "checker")
    key = record_key(c, 1, 3, 7)
    assert key.startswith(c.tag()) and key.endswith("|1|3|7")
    json.dumps(key)


def _strip(recs):
    return {k: {f: v for f, v in r.items() if f != "w"} for k, r in recs.items()}


@pytest.mark.slow
@requires_mujoco
def test_dask_cluster_gives_the_records_of_the_process_pool(tmp_path):
    """A campaign on a Dask LocalCluster (two worker processes) writes the same
    records, and the same areas, as on the local process pool; it resumes the same way."""
    distributed = pytest.importorskip("distributed")
    cases = [Case(0.5, 1.0, 6.0, "base", 1), Case(0.5, 1.0, 6.0, "base", 1, tip=0.97)]
    kw = {"n_theta": 4, "n_p": 4}
    pool = run_area_campaign(cases, tmp_path / "pool.jsonl", workers=2, **kw)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        ex = client.get_executor()
        part = run_area_campaign(cases, tmp_path / "dask.jsonl", executor=ex, max_new=3, **kw)
        assert not part["complete"] and part["n_new"] == 3
        rest = run_area_campaign(cases, tmp_path / "dask.jsonl", executor=ex, **kw)
    assert rest["complete"] and rest["n_reused"] >= 3 and rest["n_new"] == pool["n_new"] - 3
    h1, r1 = read_records(tmp_path / "pool.jsonl")
    h2, r2 = read_records(tmp_path / "dask.jsonl")
    assert h1 == h2 and _strip(r1) == _strip(r2)
    for c in cases:
        assert rest["areas"][c.tag()].area == pool["areas"][c.tag()].area
    with pytest.raises(InvalidParameterError, match="executor"):
        run_area_campaign(cases, tmp_path / "x.jsonl", executor=object(), **kw)


@pytest.mark.slow
@requires_mujoco
def test_campaign_script_runs_on_a_dask_scheduler(tmp_path):
    """``scripts/sim_area_campaign.py --scheduler ADDRESS`` gives the records of the local pool."""
    distributed = pytest.importorskip("distributed")
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(
        "sim_area_campaign", Path(__file__).resolve().parents[2] / "scripts" / "sim_area_campaign.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.main(["--quick", "--workers", "2", "--records", str(tmp_path / "pool.jsonl")]) == 0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        assert script.main(["--quick", "--scheduler", cl.scheduler_address, "--records", str(tmp_path / "dask.jsonl")]) == 0
    h1, r1 = read_records(tmp_path / "pool.jsonl")
    h2, r2 = read_records(tmp_path / "dask.jsonl")
    assert h1 == h2 and len(r1) > 10 and _strip(r1) == _strip(r2)


def test_label_settings_share_the_simulations():
    """Cases that differ only in the fingertip threshold or the seeds have one record key per closing."""
    a, b, c = Case(0.5, 1.0, 3.0), Case(0.5, 1.0, 3.0, tip=0.97), Case(0.5, 1.0, 3.0, seeds=8)
    assert len({a.tag(), b.tag(), c.tag()}) == 3
    assert record_key(a, 0, 1, 2) == record_key(b, 0, 1, 2) == record_key(c, 0, 1, 2)
    # the threshold moves a hold at p2 = 0.98 L2 between the phalanx and the fingertip
    lim = (0.0, 3.0)
    assert sim_label("3-point", 1.0, lim, p2_over_L2=0.98) == 1
    assert sim_label("3-point", 1.0, lim, p2_over_L2=0.98, tip_fraction=0.97) == 4
    with pytest.raises(InvalidParameterError, match="tip"):
        Case(0.5, 1.0, 3.0, tip=1.5)

"""The command ``springgrasp design`` (springgrasp.cli.design): its JSON contract, the robust design,
the metric option and its error behaviour."""
from __future__ import annotations

import json
import subprocess
import sys
from types import SimpleNamespace

import pytest

from springgrasp.design import design

from independent import assert_no_nan as _no_nan


# --------------------------------------------------------------------------- command line
def _cli(argv, capsys):
    from springgrasp.cli import main

    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_design_json_contract(capsys):
    code, out, err = _cli(["design", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--json", "--n-k", "11"], capsys)
    assert code == 0 and err == ""
    res = json.loads(out)
    assert set(res["modes"]) == {"3-point", "4-point", "5-point"}
    for name, m in res["modes"].items():
        for key in ("K_min", "K_max", "K_opt", "S_max", "S_of_K"):
            assert key in m
        assert set(m["S_of_K"]) == {"K", "S"} and len(m["S_of_K"]["K"]) == len(m["S_of_K"]["S"])
        if m["feasible"]:
            assert m["K_search"][0] <= m["K_opt"] <= m["K_search"][1]
            assert len(m["S_of_K"]["K"]) == 11
        else:
            assert m["reason"]
    assert "midpoint" in res["modes"]["5-point"]["K_opt_rule"]
    assert "robust" not in res
    _no_nan(res)


def test_cli_design_robust_json(capsys):
    code, out, err = _cli(["design", "--json", "--mu-range", "0.4", "0.6", "--r-obj-range", "1.3", "1.5",
                           "--samples", "2", "--n-k", "21"], capsys)
    assert code == 0 and err == ""
    res = json.loads(out)
    rb = res["robust"]
    assert rb["mu_samples"] == [0.4, 0.6] and rb["r_obj_samples"] == [1.3, 1.5]
    for m in ("3-point", "4-point", "5-point"):
        assert {"K_worst", "S_worst", "K_mean", "S_mean", "area_loss"} <= set(rb["modes"][m])
    _no_nan(res)


def test_cli_design_table(capsys):
    code, out, err = _cli(["design", "--n-k", "11"], capsys)
    assert code == 0 and err == ""  # no progress bar when stderr is not a terminal
    assert "4-point" in out and "K_opt" in out


@pytest.mark.parametrize(
    "argv,flag",
    [
        (["design", "--ta", "0"], "--ta"),
        (["design", "--mu", "-0.5"], "--mu"),
        (["design", "--r-obj", "-1"], "--r-obj"),
        (["design", "--mu-range", "0.7", "0.3"], "--mu-range"),
        (["design", "--mu-range", "a", "0.3"], "--mu-range"),
        (["design", "--r-obj-range", "0", "1"], "--r-obj-range"),
        (["design", "--n-k", "1"], "--n-k"),
        (["design", "--n-k", "x"], "--n-k"),
        (["design", "--mu", "inf"], "--mu"),
    ],
)
def test_cli_design_bad_input(argv, flag, capsys):
    try:
        code, out, err = _cli(argv, capsys)
    except SystemExit as exc:  # argparse-level errors
        code = exc.code
        out, err = capsys.readouterr()
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and flag in lines[0]
    assert out == ""


def test_run_directly_returns_2_on_bad_input(capsys):
    from springgrasp.cli.design import run

    ns = SimpleNamespace(ta=1.0, mu=0.5, r_obj=1.5, geometry=None, json=True, mu_range=[0.9, 0.1], r_obj_range=None,
                         n_k=None, samples=5)
    assert run(ns) == 2
    _, err = capsys.readouterr()
    assert err.count("\n") == 1 and "--mu-range" in err


def _cli_process(*args):
    return subprocess.run([sys.executable, "-m", "springgrasp.cli", "design", *args], capture_output=True, text=True)


def test_cli_metric_option():
    out = _cli_process("--json", "--n-k", "21")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["metric"] == "paper"
    out = _cli_process("--json", "--n-k", "11", "--metric", "coulomb")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["metric"] == "coulomb" and "coulomb" in doc["method"]
    d = design(metric="coulomb", n_k=11)
    e = doc["grasp_types"]["3-point"]
    assert e["K_opt"] == pytest.approx(d.grasp_types["3-point"].K_opt) and e["K_opt_step"] == pytest.approx(d.grasp_types["3-point"].K_opt_step)
    bad = _cli_process("--metric", "viscous")
    assert bad.returncode == 2 and "--metric" in bad.stderr

"""The command line: contract of ``springgrasp ranges`` (springgrasp.cli.ranges) and its error
behaviour."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
from hypothesis import given, strategies as st

from springgrasp.cli import main

from independent import assert_no_nan as _no_nan


MODES = ("2-point", "3-point", "4-point", "5-point")


def run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_ranges_json_contract(capsys):
    code, out, err = run(["ranges", "--ta", "1", "--mu", "0.5", "--r-obj", "1.5", "--json"], capsys)
    assert code == 0 and err == ""
    res = json.loads(out)
    assert set(res["modes"]) == set(MODES)
    for name, m in res["modes"].items():
        assert isinstance(m["feasible"], bool)
        for key in ("R_min", "R_max", "K_min", "K_max"):
            assert key in m
            assert (m[key] is None) or isinstance(m[key], float)
        if m["feasible"]:
            assert m["K_min"] <= m["K_max"] and m["R_min"] <= m["R_max"]
            for bound in ("R_min", "R_max"):
                pose = m["poses"][bound]
                assert set(pose) == {"theta1_deg", "theta2_deg", "p1", "p2"}
        else:
            assert isinstance(m["reason"], str) and m["reason"]
            assert m["K_min"] is None and m["K_max"] is None
    _no_nan(res)
    # the 5-point grasp can occur for Table 1 and r_obj = 1.5 (Eq. 24: r_obj,5 = 1.5 (1 + sqrt(...))/2)
    assert res["modes"]["5-point"]["feasible"]


def test_ranges_table(capsys):
    code, out, err = run(["ranges"], capsys)
    assert code == 0
    assert "5-point" in out and "K_min" in out


def test_geometry_file(tmp_path, capsys):
    path = tmp_path / "g.json"
    path.write_text(json.dumps({"L1": 1.6}))
    code, out, _ = run(["ranges", "--geometry", str(path), "--json"], capsys)
    assert code == 0 and json.loads(out)["geometry"]["L1"] == 1.6


@pytest.mark.parametrize("argv,name", [
    (["ranges", "--mu", "-1"], "--mu"),
    (["ranges", "--mu", "nan"], "--mu"),
    (["ranges", "--ta", "0"], "--ta"),
    (["ranges", "--ta", "abc"], "--ta"),
    (["ranges", "--r-obj", "-2"], "--r-obj"),
    (["ranges", "--r-obj", "inf"], "--r-obj"),
    (["ranges", "--geometry", "/nonexistent/g.json"], "geometry"),
    (["ranges", "--bogus"], "--bogus"),
])
def test_bad_input_exit_2_one_line(argv, name, capsys):
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1 and name in err and "Traceback" not in err


def test_bad_geometry_value(tmp_path, capsys):
    path = tmp_path / "g.json"
    path.write_text(json.dumps({"a": -0.8}))
    code, out, err = run(["ranges", "--geometry", str(path)], capsys)
    assert code == 2 and "a: must be > 0" in err and err.count("\n") == 1


def test_console_script_runs():
    proc = subprocess.run([sys.executable, "-m", "springgrasp.cli", "ranges", "--json"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "modes" in json.loads(proc.stdout)


numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10, 10)).map(str)


@given(ta=numbers, mu=numbers, r=numbers)
def test_fuzz_cli_never_crashes(ta, mu, r):
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(["ranges", "--ta", ta, "--mu", mu, "--r-obj", r, "--json"])
        except SystemExit as exc:
            code = exc.code
    assert code in (0, 2)
    if code == 0:
        _no_nan(json.loads(out.getvalue()))
    else:
        assert err.getvalue().count("\n") == 1 and "Traceback" not in err.getvalue()


def test_grasp_types_key_and_its_copy(capsys):
    # "grasp_types" is the key; "modes" is printed as a copy for one release (README)
    code, out, _ = run(["ranges", "--json"], capsys)
    res = json.loads(out)
    assert code == 0 and res["grasp_types"] == res["modes"] and set(res["grasp_types"]) == set(MODES)


@pytest.mark.parametrize("finger", [{"type": "paper", "L1": 1.6}, {"type": "four-bar", "theta2_rest_deg": 150},
                                    {"type": "tendon", "r1": 0.3, "r2": 0.15}])
def test_geometry_file_of_each_finger_type(finger, tmp_path, capsys):
    import springgrasp as sg

    path = tmp_path / "g.json"
    path.write_text(json.dumps(finger))
    code, out, _ = run(["ranges", "--geometry", str(path), "--json"], capsys)
    assert code == 0
    got = json.loads(out)
    want = sg.k_ranges(sg.load_geometry(finger))
    for gt in MODES:
        if want[gt].feasible:
            assert got["grasp_types"][gt]["K_min"] == float(want[gt].K_min)
    assert got["geometry"].get("type", "paper") == finger["type"]


@pytest.mark.parametrize("command", ["ranges", "design"])
def test_unknown_finger_type_exit_2_one_line(command, tmp_path, capsys):
    path = tmp_path / "g.json"
    path.write_text(json.dumps({"type": "cable-car", "r1": 0.3}))
    code, out, err = run([command, "--geometry", str(path)], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1 and "'cable-car'" in err and "type" in err

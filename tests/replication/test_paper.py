"""springgrasp.replication.paper: the paper's values as printed (expected values only, never in the
library's source) and their internal consistency."""
from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

from springgrasp import replication as rp


DATA = resources.files("springgrasp").joinpath("data")


TABLE = json.loads(DATA.joinpath("reproduction.json").read_text())


def test_no_paper_number_in_library_source():
    src = Path(rp.__file__).parent.parent
    pattern = re.compile(r"0\.8097|3\.099|5\.355|0\.4068")
    for py in src.rglob("*.py"):
        assert not pattern.search(py.read_text(encoding="utf-8")), py


def test_printed_precision():
    assert rp.printed_decimals(0.8097) == 4 and rp.printed_decimals(1.093) == 3
    assert rp.within_printed_precision(0.80974, 0.8097)
    assert not rp.within_printed_precision(0.80976, 0.8097)
    assert not rp.within_printed_precision(float("nan"), 0.8097)


def test_paper_internal_inconsistency_of_Ta_half():
    cons = {c["id"]: c for c in TABLE["consistency"]}
    assert cons["K5_min_Ta0.5"]["consistent_with_eq11_scaling"] is False
    for k in ("K5_max_Ta0.5", "K5_min_Ta1.5", "K5_max_Ta1.5"):
        assert cons[k]["consistent_with_eq11_scaling"] is True
    for c in cons.values():
        assert c["model_scale_factor"] in (0.5, 1.5)

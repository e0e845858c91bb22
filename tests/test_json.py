"""Stored JSON is written for review (one member per line) and reads back unchanged."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from springgrasp._json import dumps

DATA = Path(__file__).resolve().parent.parent / "src" / "springgrasp" / "data"


def test_dumps_reads_back_and_puts_one_member_per_line():
    doc = {"a": [1, 2.5, None, "x"], "b": {"c": [[1, 2], [3, 4]], "d": {}}, 3: True, "e": [], "nan": math.nan}
    text = dumps(doc)
    back = json.loads(text)
    assert json.dumps(back) == json.dumps({str(k): v for k, v in doc.items()})
    lines = text.splitlines()
    assert '  "c": [' in lines and "   [1, 2]," in lines and ' "a": [1, 2.5, null, "x"],' in lines


@pytest.mark.parametrize("name", ["convention_search.json", "sim_campaign.json", "sim_area.json"])
def test_stored_documents_are_reviewable(name):
    """The stored documents are written by dumps (a regeneration is a line diff)."""
    path = DATA / name
    if not path.exists():
        pytest.skip(f"{name} not stored")
    text = path.read_text(encoding="utf-8")
    assert text == dumps(json.loads(text))
    assert text.count("\n") > 100

"""The numbers the paper reports in Section 5 (expected values, never results).

They are stored in ``data/paper_values.json``; :func:`paper_values` gives the
whole file, :func:`paper_value` one K bound by its id.  Also here: which of
the four independent quantities (:data:`QUANTITIES`) each printed K bound is,
the printed precision of a number, and :func:`jsonable` for writing results.

Units: K in [N m/rad], Ta in [N m], lengths in the unit L of Table 1.
"""
from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._stored import STORED, read_document, stored_path
from .._validation import real_scalar
from ..errors import InvalidParameterError

__all__ = [
    "QUANTITIES",
    "QUANTITY_BOUNDS",
    "PAPER_ROW_QUANTITY",
    "paper_values",
    "paper_targets",
    "section5_inputs",
    "paper_ratio",
    "printed_decimals",
    "jsonable",
    "within_printed_precision",
    "paper_value",
    "read_data",
    "paper_ranges",
    "paper_optimum_ranges",
]

#: The four independent quantities behind the ten K bounds of Section 5.
QUANTITIES = ("K(R5min)", "K(R5max)", "K(R4min)", "K(R3max)")
#: (grasp type, end) of the R bound of :mod:`springgrasp.rbounds` behind each quantity.
QUANTITY_BOUNDS = {
    "K(R5min)": ("5-point", "min"),
    "K(R5max)": ("5-point", "max"),
    "K(R4min)": ("4-point", "min"),
    "K(R3max)": ("3-point", "max"),
}
#: Which quantity each printed K bound of Section 5 is (by the structure of the
#: paper's ranges: the shared ends identify R4max = R5min and R3min = R5max).
PAPER_ROW_QUANTITY = {
    "K5_min_Ta1": "K(R5min)",
    "K5_max_Ta1": "K(R5max)",
    "K4_min_Ta1": "K(R5min)",
    "K4_max_Ta1": "K(R4min)",
    "K3_min_Ta1": "K(R5max)",
    "K3_max_Ta1": "K(R3max)",
    "K5_min_Ta0.5": "K(R5min)",
    "K5_max_Ta0.5": "K(R5max)",
    "K5_min_Ta1.5": "K(R5min)",
    "K5_max_Ta1.5": "K(R5max)",
}
#: The paper's row that defines each independent quantity at Ta = 1.
_QUANTITY_ROW = {"K(R5min)": "K5_min_Ta1", "K(R5max)": "K5_max_Ta1", "K(R4min)": "K4_max_Ta1", "K(R3max)": "K3_max_Ta1"}

def jsonable(x: Any) -> Any:
    """Recursively convert to JSON-safe Python objects: NaN/inf -> None, numpy scalars -> Python.

    Parameters
    ----------
    x : object
        dict, list, tuple, numpy array or scalar, or anything JSON can hold.
    """
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if math.isfinite(x) else None
    return x


# --------------------------------------------------------------------------- paper data
def read_data(name: str) -> dict[str, Any]:
    """A JSON file stored with the package, ``springgrasp/data/<name>.json``, parsed.

    Parameters
    ----------
    name : str
        File name without ``.json``, e.g. ``"paper_values"``, ``"reproduction"``.

    Returns
    -------
    dict

    Raises
    ------
    InvalidParameterError
        If ``name`` is not a JSON file stored with the package.
    FileNotFoundError
        If it is one but is missing (the message names the path and the
        command that regenerates it).
    """
    files = sorted(n[:-5] for n in STORED if n.endswith(".json"))
    if name not in files:
        raise InvalidParameterError("name", f"must be one of {', '.join(files)}, got {name!r}")
    return read_document(stored_path(f"{name}.json"), (), "a JSON object")


def paper_values() -> dict[str, Any]:
    """``data/paper_values.json``: every number Section 5 reports (expected values)."""
    return read_data("paper_values")


def _paper_rows() -> dict[str, dict[str, Any]]:
    return {row["id"]: row for row in paper_values()["k_bounds"]}


def paper_value(key: str) -> float:
    """One K bound the paper prints in Section 5, by its id (e.g. ``"K5_min_Ta1"``) [N m/rad].

    Parameters
    ----------
    key : str
        Row id of ``data/paper_values.json``'s ``k_bounds``.

    Returns
    -------
    float
        The printed value (an expected value, never a result).
    """
    rows = _paper_rows()
    if key not in rows:
        raise InvalidParameterError("key", f"must be one of {', '.join(rows)}, got {key!r}")
    return float(rows[key]["value"])


def paper_ranges(Ta: float = 1.0) -> dict[str, tuple[float, float]]:
    """The K range of each grasp type printed in Section 5 at motor torque ``Ta`` [N m/rad].

    Parameters
    ----------
    Ta : float
        Motor torque [N m]: 1, 0.5 or 1.5 (the torques of Section 5).

    Returns
    -------
    dict of str to (float, float)
        ``{grasp_type: (K_min, K_max)}`` for the grasp types the paper gives at that ``Ta``.
    """
    Ta = real_scalar("Ta", Ta, positive=True)
    out: dict[str, dict[str, float]] = {}
    for row in paper_values()["k_bounds"]:
        if row["Ta"] == Ta:
            out.setdefault(row["grasp_type"], {})[row["end"]] = float(row["value"])
    return {gt: (e["min"], e["max"]) for gt, e in out.items() if set(e) == {"min", "max"}}


def paper_optimum_ranges(Ta: float = 1.0) -> dict[str, tuple[float, float]]:
    """The range of the optimal K of each grasp type that Section 5 gives at ``Ta`` [N m/rad].

    Parameters
    ----------
    Ta : float
        Motor torque [N m].

    Returns
    -------
    dict of str to (float, float)
        ``{grasp_type: (low, high)}``.
    """
    Ta = real_scalar("Ta", Ta, positive=True)
    return {r["grasp_type"]: (r["low"], r["high"]) for r in paper_values()["k_optimum"] if r["Ta"] == Ta}


def paper_targets() -> NDArray[np.float64]:
    """The paper's values of :data:`QUANTITIES` at ``Ta = 1`` (from ``paper_values.json``)."""
    rows = _paper_rows()
    return np.array([rows[_QUANTITY_ROW[q]]["value"] for q in QUANTITIES], dtype=float)


def section5_inputs() -> dict[str, float]:
    """``mu``, ``r_obj`` of Section 5 (stated in ``paper_values.json``'s ``_about`` and the text)."""
    return {"mu": 0.5, "r_obj": 1.5}


def printed_decimals(value: float) -> int:
    """Number of decimals with which ``value`` is printed (from its shortest repr).

    Parameters
    ----------
    value : float
        A number as typed from the paper.
    """
    value = real_scalar("value", value)
    s = repr(float(value))
    return len(s.split(".")[1]) if "." in s and "e" not in s else 0


def within_printed_precision(model: float, paper: float) -> bool:
    """``|model - paper|`` at most half a unit in the paper's last printed digit.

    Parameters
    ----------
    model : float
        Computed value (NaN or None is never within precision).
    paper : float
        The paper's printed value.
    """
    paper = real_scalar("paper", paper)
    if model is None or not math.isfinite(model):
        return False
    return abs(model - paper) <= 0.5 * 10.0 ** (-printed_decimals(paper)) * (1 + 1e-9)

def paper_ratio() -> dict[str, float]:
    """The paper's ``K(R5min) / K(R5max)`` with its rounding interval (from the printed digits)."""
    rows = _paper_rows()
    a, b = rows["K5_min_Ta1"]["value"], rows["K5_max_Ta1"]["value"]
    ha, hb = 0.5 * 10.0 ** -printed_decimals(a), 0.5 * 10.0 ** -printed_decimals(b)
    return {"value": a / b, "low": (a - ha) / (b + hb), "high": (a + ha) / (b - hb)}

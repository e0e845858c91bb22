"""Regeneration of the stored simulation records on the machine at hand.

A stored record (``data/records/sim_area_records.jsonl``, written by
:func:`springgrasp.sim.area_campaign.run_area_campaign`) is one simulated closing:
its outcome, its end state and whether it had settled.  Run again on another
CPU, the same closing differs at the ulp level from the first step on (BLAS
kernels, fused multiply-adds, vectorised transcendental functions), and the
simulation amplifies that: from starts 1e-12 apart (or 1e-15: the spread is
the same) a closing that was still creeping ends up to 0.1 apart, one that
ended on the edge between two labels (a hold at ``p2 = 0.99999 L2`` against
an ejection) may change its outcome, and even a settled one may stop
elsewhere in a continuum of frictional holds (up to 0.14 in ``p2``).  This
module says which records are *decided* (settled, and away from every label
threshold by a stated margin), measures the range of a closing's end state
over perturbed starts and forces, and re-simulates a random sample of any
size to give the fraction of outcomes and end states that regenerate.

Units: angles [rad], ``p2`` and ``y`` [L] (Table 1's length unit).
"""
from __future__ import annotations

import math
import random
from concurrent.futures import Executor
from dataclasses import asdict, dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any, Sequence

from .._stored import document_loader, stored_path
from .._validation import int_arg, real_scalar
from .run import SimParams, theta2_limits
from ..geometry import load_geometry
from .area import _LIMIT_TOL, TIP_FRACTION, PlaneGrid, record_label, seed_points
from .area_campaign import VARIANTS, _sim_task, default_records_path, read_records

__all__ = ["DECISION_MARGIN", "THETA_MARGIN", "PERTURBATION", "END_STATE_FIELDS", "END_STATE_FLOOR",
           "KNIFE_EDGE_P2", "stored_resolution", "is_decided", "is_knife_edge", "record_start", "resimulate", "perturbed_range", "check_sample",
           "RegenerationReport", "regenerate_sample",
           "default_regeneration_path", "load_regeneration"]

#: Margin of ``p2 / L2`` about every label threshold of the distal contact (the fingertip
#: fraction :data:`~springgrasp.sim.area.TIP_FRACTION` and the tip ``p2 = L2``) inside which
#: a record's outcome is not compared exactly [dimensionless].  A chosen margin, checked by the
#: stored measurement (``data/sim_regeneration.json``): every decided record of a 500-record
#: sample keeps its outcome from starts :data:`PERTURBATION` away (a test asserts it).
DECISION_MARGIN = 0.005
#: Margin of ``theta2`` about the joint-limit band of the labels (1 deg from a stop) [rad].
THETA_MARGIN = math.radians(0.5)
#: Size of the perturbations of the initial state ``(theta2, p2)`` whose spread measures an
#: end state's sensitivity [rad, L].
PERTURBATION = 1e-12
#: End-state fields of a record.
END_STATE_FIELDS = ("t1", "t2", "p2", "y")
#: A closing that ends with the distal contact closer than this to the distal joint [L] is a knife
#: edge between a 4-point grasp and a pinch: a contact on the proximal phalanx as well or not
#: depends on the last ulp (a record of ``sim_conditions_r1.2.jsonl`` stored 4-point with
#: ``p2 = 7.8e-5`` regenerates as 2-point).  Such records are counted apart.
KNIFE_EDGE_P2 = 1e-3
#: Resolution of a stored end state of order 1: records keep 9 significant digits
#: (:func:`stored_resolution` gives it for any value) [rad, L].
END_STATE_FLOOR = 1e-8


def stored_resolution(x: float) -> float:
    """One step of the 9 significant digits a record keeps of ``x`` (0 for ``x = 0``).

    Two runs a few ulp apart can be stored one step apart (when their values
    straddle a rounding point), and the difference of two stored values one
    step apart can exceed the step by rounding of the difference itself.

    Parameters
    ----------
    x : float
        A stored value.

    Returns
    -------
    float
    """
    x = real_scalar("x", x)
    return 0.0 if x == 0.0 else 10.0 ** (math.floor(math.log10(abs(x))) - 8)


def is_decided(record: dict[str, Any], theta2_range: tuple[float, float], L2: float) -> bool:
    """Whether a record's outcome is decided away from a label threshold.

    A record is decided when the run had settled (``s``) and its end state
    lies outside :data:`DECISION_MARGIN` of the fingertip fraction and of the
    tip, and outside :data:`THETA_MARGIN` of the edges of the joint-limit
    band (1 deg from a stop).  Only decided records are expected to give the
    same outcome, bit for bit, on any machine.

    Parameters
    ----------
    record : dict
        A record of :func:`~springgrasp.sim.area_campaign.read_records`.
    theta2_range : (float, float)
        Joint limits [rad].
    L2 : float
        Distal phalanx length [L].

    Returns
    -------
    bool
    """
    if not record.get("s") or record.get("t2") is None:
        return False
    if record.get("p2") is not None:  # no distal contact (proximal-only): no p2 threshold to be near
        q = record["p2"] / L2
        if abs(q - TIP_FRACTION) < DECISION_MARGIN or q > 1.0 - DECISION_MARGIN:
            return False
    t2 = record["t2"]
    for edge in (theta2_range[0] + _LIMIT_TOL, theta2_range[1] - _LIMIT_TOL):
        if abs(t2 - edge) < THETA_MARGIN:
            return False
    return True


def record_start(key: str, header: dict[str, Any]) -> tuple[float, float, float, float, float, str]:
    """The start and the case of a stored closing, from its key and its file's header.

    A key of the area campaign (:func:`~springgrasp.sim.area_campaign.record_key`) names a cell
    of the header's plane (its ``shift`` included) or, at level -1, a seed of
    :func:`~springgrasp.sim.area.seed_points`; a key of the start curves
    (:func:`~springgrasp.sim.start_curves.run_start_curves`) names a start of the curve of its
    set-up.

    Parameters
    ----------
    key : str
        The record's key.
    header : dict
        The header of its file.

    Returns
    -------
    (theta2, p2, mu, Ta, K, variant)
        Initial distal angle [rad], contact [L], friction, motor torque [N m], stiffness
        [N m/rad] and settings variant.
    """
    parts = key.split("|")
    if header.get("kind") == "start curves":
        from .start_curves import start_curve

        setup, k = parts[0], int(parts[5])
        mu, Ta, K = (float(s.split("=")[1]) for s in parts[1:4])
        cur = start_curve(setup, load_geometry(header["geometry"]), header["r_obj"], n=header["n"])
        return float(cur.theta2[k]), float(cur.p2[k]), mu, Ta, K, parts[4]
    mu, Ta, K = (float(s.split("=")[1]) for s in parts[:3])
    lev, i, j = (int(s) for s in parts[4:7])
    plane = PlaneGrid(**header["plane"])
    t, p = seed_points(plane, i + 1)[i] if lev == -1 else plane.centre(lev, i, j)
    return t, p, mu, Ta, K, parts[3]


def is_knife_edge(record: dict[str, Any]) -> bool:
    """Whether a record ends with its distal contact within :data:`KNIFE_EDGE_P2` of the distal joint.

    Parameters
    ----------
    record : dict
        A record of :func:`~springgrasp.sim.area_campaign.read_records` (or of a re-simulation).

    Returns
    -------
    bool
    """
    return record.get("p2") is not None and record["p2"] < KNIFE_EDGE_P2


def _task(record: dict[str, Any], header: dict[str, Any], dt: float = 0.0, dp: float = 0.0,
          k_scale: float = 1.0) -> tuple:
    t, p, mu, Ta, K, variant = record_start(record["key"], header)
    pdict = SimParams(**header["params"]).replace(**VARIANTS[variant]).to_dict()
    return (record["key"], t + dt, p + dp, K * k_scale, Ta, mu, header["r_obj"], header["geometry"], pdict)


def resimulate(record: dict[str, Any], header: dict[str, Any], *, dtheta2: float = 0.0,
               dp2: float = 0.0) -> dict[str, Any]:
    """Run the closing of one stored record again, optionally from a perturbed start.

    Parameters
    ----------
    record : dict
        A record of :func:`~springgrasp.sim.area_campaign.read_records`.
    header : dict
        The header of its file.
    dtheta2, dp2 : float
        Added to the record's initial ``theta2`` [rad] and ``p2`` [L].

    Returns
    -------
    dict
        A record of the same form.
    """
    dtheta2 = real_scalar("dtheta2", dtheta2)
    dp2 = real_scalar("dp2", dp2)
    return _sim_task(_task(record, header, dtheta2, dp2))


def perturbed_range(record: dict[str, Any], header: dict[str, Any], *, n: int = 32,
                    eps: float = PERTURBATION) -> dict[str, Any]:
    """Range of a closing's outcome and end state over perturbed starts and forces.

    The closing is run from its start, from ``n`` starts moved by ``eps`` in
    ``theta2`` and ``p2`` (signs from a fixed sequence), and with the spring
    ``K (1 +- 4 ulp)``, which moves every step's forces as another CPU's
    rounding does.  Stored beside a record, the range is what a later run on
    any machine is compared with (its width cannot grow with the code under
    test).

    Parameters
    ----------
    record, header : dict
        As for :func:`resimulate`.
    n : int
        Number of perturbed starts.
    eps : float
        Perturbation of the start [rad, L].

    Returns
    -------
    dict
        ``outcomes`` (sorted list), ``min`` and ``max`` (field -> value, or
        ``None`` where an end state is undefined in some run), ``runs`` (count).
    """
    n = int_arg("n", n, 1)
    eps = real_scalar("eps", eps, positive=True)
    rng = random.Random(0)
    starts = [(0.0, 0.0, 1.0)] + [(rng.choice((-eps, eps)), rng.choice((-eps, eps)), 1.0) for _ in range(n)]
    ulp4 = 4.0 * 2.0 ** -52
    starts += [(0.0, 0.0, 1.0 + ulp4), (0.0, 0.0, 1.0 - ulp4)]
    runs = [_sim_task(_task(record, header, dt, dp, ks)) for dt, dp, ks in starts]
    lo: dict[str, float | None] = {}
    hi: dict[str, float | None] = {}
    for f in END_STATE_FIELDS:
        v = [r[f] for r in runs]
        lo[f], hi[f] = (None, None) if any(x is None for x in v) else (min(v), max(v))
    return {"outcomes": sorted({r["o"] for r in runs}), "min": lo, "max": hi, "runs": len(runs)}


#: The settings variants whose records :func:`check_sample` draws from: those of the area study
#: (the later conditions of :mod:`springgrasp.sim.conditions` add records of other variants, and seeds).
CHECK_VARIANTS = ("base", "timestep/2", "damping/2", "closing_rate/2", "fixed_object")


def check_sample(records: dict[str, dict[str, Any]], header: dict[str, Any], limit: int = 18) -> list[str]:
    """Keys of a small sample covering every kind of stored record, for a check in CI.

    The first record (in key order) of every combination of settings variant
    (of :data:`CHECK_VARIANTS`), outcome, label, refinement level and
    :func:`is_decided`: at most ``limit`` of them, two thirds decided and one
    third not.

    Parameters
    ----------
    records : dict
        Records by key (:func:`~springgrasp.sim.area_campaign.read_records`).
    header : dict
        Their file's header.
    limit : int
        Largest sample.

    Returns
    -------
    list of str
    """
    limit = int_arg("limit", limit, 1)
    lim, L2 = theta2_limits(), header["plane"]["L2"]
    seen: set = set()
    decided, other = [], []
    for key in sorted(records):
        r = records[key]
        parts = key.split("|")
        if parts[3] not in CHECK_VARIANTS or parts[4] == "-1":
            continue
        mode = "fixed" if parts[3] == "fixed_object" else "free"
        d = is_decided(r, lim, L2)
        kind = (parts[3], r["o"], record_label(r, lim, L2, mode), parts[4], d)
        if kind not in seen:
            seen.add(kind)
            (decided if d else other).append(key)
    n_other = min(len(other), limit // 3)
    return decided[:limit - n_other] + other[:n_other]


@dataclass
class RegenerationReport:
    """Result of :func:`regenerate_sample`.

    Attributes
    ----------
    n : int
        Records re-simulated.
    n_same_outcome : int
        Of them, those that gave the stored outcome.
    n_decided, n_decided_same_outcome : int
        Decided records (:func:`is_decided`) and those of them that gave the stored outcome.
    n_settled, n_settled_same_end_state : int
        Settled records, and those whose end state lies within ``tolerance`` of the stored one.
    n_same_end_state : int
        Records (settled or not) whose end state lies within ``tolerance`` of the stored one.
    tolerance : float
        End-state tolerance [rad, L] (:data:`END_STATE_FLOOR` unless given).
    perturbation : float
        Distance of the starts from the stored ones [rad, L] (0: the stored starts).
    max_difference : dict
        Field -> largest ``|new - stored|`` over the sample (settled runs only, and all runs).
    differing : list of dict
        The records whose outcome changed: key, stored and new outcome, settled, ``p2 / L2``,
        whether stored or new is a knife edge (:func:`is_knife_edge`) and whether it was decided.
    n_knife_edge, n_knife_edge_same_outcome : int
        Records whose stored or new end state is a knife edge, and those of them that gave the
        stored outcome.
    n_decided_off_edge, n_decided_off_edge_same_outcome : int
        Decided records that are not knife edges, and those of them that gave the stored outcome.
    """

    n: int
    n_same_outcome: int
    n_decided: int
    n_decided_same_outcome: int
    n_settled: int
    n_settled_same_end_state: int
    n_same_end_state: int
    tolerance: float
    perturbation: float
    max_difference: dict[str, dict[str, float]] = field(default_factory=dict)
    differing: list[dict[str, Any]] = field(default_factory=list)
    n_knife_edge: int = 0
    n_knife_edge_same_outcome: int = 0
    n_decided_off_edge: int = 0
    n_decided_off_edge_same_outcome: int = 0

    def to_dict(self) -> dict[str, Any]:
        """The report as JSON-ready data."""
        return asdict(self)

    def summary(self) -> str:
        """Three lines for a terminal."""
        pct = lambda a, b: f"{a}/{b} ({100.0 * a / b:.1f} %)" if b else f"{a}/{b}"  # noqa: E731
        return (f"outcomes regenerated: {pct(self.n_same_outcome, self.n)}; "
                f"of the decided records: {pct(self.n_decided_same_outcome, self.n_decided)}\n"
                f"end states within {self.tolerance:g}: {pct(self.n_same_end_state, self.n)}; "
                f"of the settled records: {pct(self.n_settled_same_end_state, self.n_settled)}\n"
                f"largest difference (settled / all): " + ", ".join(
                    f"{f} {d['settled']:.2g} / {d['all']:.2g}" for f, d in self.max_difference.items()))


def regenerate_sample(n: int, *, seed: int = 0, path: str | PathLike[str] | None = None,
                      tolerance: float = END_STATE_FLOOR, perturbation: float = 0.0,
                      executor: Executor | None = None, keys: Sequence[str] | None = None) -> RegenerationReport:
    """Re-simulate a random sample of stored records and compare.

    Parameters
    ----------
    n : int
        Sample size (at most the number of records).
    seed : int
        Seed of the sample (:class:`random.Random`, over the sorted keys).
    path : path-like, optional
        Records file; default :func:`~springgrasp.sim.area_campaign.default_records_path`.
    tolerance : float
        End-state tolerance [rad, L].
    perturbation : float
        Start each closing ``perturbation`` away from the stored start, in
        ``theta2`` [rad] and ``p2`` [L] (0: the stored start).  With
        :data:`PERTURBATION` this measures, on any one machine, how much of the
        stored study regenerates under differences far larger than the ulp.
    executor : concurrent.futures.Executor, optional
        Where to run the simulations (default: here, one after another).
    keys : sequence of str, optional
        Re-simulate these records instead of a random sample.

    Returns
    -------
    RegenerationReport
    """
    n = int_arg("n", n, 1)
    seed = int_arg("seed", seed, 0)
    tolerance = real_scalar("tolerance", tolerance, positive=True)
    perturbation = real_scalar("perturbation", perturbation, nonnegative=True)
    path = default_records_path() if path is None else path
    header, recs = read_records(path)
    if header is None or not recs:
        raise FileNotFoundError(f"no stored records in {path} (python scripts/sim_area_campaign.py writes them)")
    if keys is None:
        keys = random.Random(seed).sample(sorted(recs), min(n, len(recs)))
    sample = [recs[k] for k in keys]
    tasks = [_task(r, header, perturbation, perturbation) for r in sample]
    new = list(executor.map(_sim_task, tasks)) if executor is not None else [_sim_task(t) for t in tasks]
    g = load_geometry(header["geometry"])
    lim, L2 = theta2_limits(g), g.L2
    rep = RegenerationReport(len(sample), 0, 0, 0, 0, 0, 0, tolerance, perturbation,
                             {f: {"settled": 0.0, "all": 0.0} for f in END_STATE_FIELDS})
    for old, nw in zip(sample, new):
        same = old["o"] == nw["o"]
        rep.n_same_outcome += same
        decided, edge = is_decided(old, lim, L2), is_knife_edge(old) or is_knife_edge(nw)
        if decided:
            rep.n_decided += 1
            rep.n_decided_same_outcome += same
        if edge:
            rep.n_knife_edge += 1
            rep.n_knife_edge_same_outcome += same
        elif decided:
            rep.n_decided_off_edge += 1
            rep.n_decided_off_edge_same_outcome += same
        if not same:
            rep.differing.append({"key": old["key"], "stored": old["o"], "new": nw["o"], "settled": old["s"],
                                  "p2_over_L2": None if old["p2"] is None else old["p2"] / L2,
                                  "new_p2_over_L2": None if nw["p2"] is None else nw["p2"] / L2,
                                  "knife_edge": edge, "decided": decided})
        d = {f: (0.0 if old[f] is None and nw[f] is None else
                 math.inf if old[f] is None or nw[f] is None else abs(nw[f] - old[f])) for f in END_STATE_FIELDS}
        within = all(v <= tolerance for v in d.values())
        rep.n_same_end_state += within
        for f, v in d.items():
            rep.max_difference[f]["all"] = max(rep.max_difference[f]["all"], v)
        if old["s"]:
            rep.n_settled += 1
            rep.n_settled_same_end_state += within
            for f, v in d.items():
                rep.max_difference[f]["settled"] = max(rep.max_difference[f]["settled"], v)
    return rep


def records_files() -> list[str]:
    """Names of every stored records file (the JSON-lines files of the package's data)."""
    from .._stored import STORED

    return sorted(n for n in STORED if n.endswith(".jsonl"))


def regenerate_files(n: int, *, seed: int = 0, names: Sequence[str] | None = None,
                     executor: Executor | None = None, progress: Any = None) -> dict[str, Any]:
    """Re-simulate a random sample of ``n`` records of every stored records file.

    Parameters
    ----------
    n : int
        Sample size per file (at most its number of records).
    seed : int
        Seed of each file's sample.
    names : sequence of str, optional
        File names (default :func:`records_files`).
    executor : concurrent.futures.Executor, optional
        Where to run the simulations.
    progress : callable, optional
        ``progress(name, report)`` after each file.

    Returns
    -------
    dict
        ``"files"``: file name -> ``{"n_records": int, "n_records_knife_edge": int (stored records
        that are knife edges, :func:`is_knife_edge`), **RegenerationReport.to_dict()}``, and
        ``"total"``: the counts summed over the files.
    """
    n = int_arg("n", n, 1)
    seed = int_arg("seed", seed, 0)
    names = records_files() if names is None else list(names)
    out: dict[str, Any] = {"files": {}}
    tot: dict[str, int] = {}
    for name in names:
        path = stored_path(name)
        _, recs = read_records(path)
        rep = regenerate_sample(n, seed=seed, path=path, executor=executor)
        d = {"n_records": len(recs), "n_records_knife_edge": sum(is_knife_edge(r) for r in recs.values()),
             **rep.to_dict()}
        out["files"][name] = d
        for k, v in d.items():
            if k.startswith("n_") and k != "n_records":
                tot[k] = tot.get(k, 0) + v
        if progress is not None:
            progress(name, rep)
    out["total"] = tot
    return out


def default_regeneration_path() -> Path:
    """``springgrasp/data/sim_regeneration.json`` inside the package."""
    return stored_path("sim_regeneration.json")


load_regeneration = document_loader(
    "load_regeneration", __name__, default_regeneration_path, ":func:`default_regeneration_path`",
    ("sample", "runs"), "a regeneration measurement",
    "The stored regeneration measurement (``scripts/regenerate_records.py --store``).",
    "``sample``, ``seed``, ``machine`` and ``runs``: the :meth:`RegenerationReport.to_dict` of the run from "
    "the stored starts and of the run from starts :data:`PERTURBATION` away.")

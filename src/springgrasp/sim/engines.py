"""The gripper simulated by two physics engines, MuJoCo (:mod:`springgrasp.sim.model`) and pymunk
(:mod:`springgrasp.sim.pymunk_gripper`): the stored comparison.

``springgrasp/data/sim_engines.json`` (``scripts/sim_engines.py``) holds, for the study's settings
(:data:`~springgrasp.sim.area_campaign.STUDY_PARAMS`, mu 0.5, Ta 1, r_obj 1.5, object free), the
cell-by-cell agreement of the two engines on the level-0 cells of the grasp-state plane, pymunk's
``S_sim(K)`` beside MuJoCo's, pymunk's halving checks, the throughput of both engines and notes on
the cells where they disagree.  pymunk's simulations are stored in
``springgrasp/data/sim_area_pymunk_records.jsonl``
(:func:`~springgrasp.sim.area_campaign.read_records`).
"""
from __future__ import annotations

from os import PathLike
from pathlib import Path
from typing import Any

from .._stored import stored_path
from .documents import read_document

__all__ = ["default_engines_path", "default_pymunk_records_path", "load_engine_comparison"]


def default_engines_path() -> Path:
    """``springgrasp/data/sim_engines.json`` inside the package."""
    return stored_path("sim_engines.json")


def default_pymunk_records_path() -> Path:
    """``springgrasp/data/sim_area_pymunk_records.jsonl`` inside the package (pymunk's records)."""
    return stored_path("sim_area_pymunk_records.jsonl")


def load_engine_comparison(path: str | PathLike[str] | None = None) -> dict[str, Any]:
    """Read the comparison of the two physics engines (``scripts/sim_engines.py --summary``).

    Parameters
    ----------
    path : path-like, optional
        Default :func:`default_engines_path`.

    Returns
    -------
    dict
        ``config`` (settings, pymunk's solver settings :data:`~springgrasp.sim.pymunk_gripper.SOLVER`),
        ``agreement`` (K -> ``n`` level-0 cells, ``same_outcome``, ``same_label``, ``label_confusion``
        ``"mujoco->pymunk"`` -> count of the label bits of :func:`~springgrasp.sim.area.sim_label`,
        ``outcome_confusion``), ``S_sim`` (K -> pymunk's and MuJoCo's areas [rad] of the 3- and
        4-point planes with and without fingertip holds and their standard errors, at the same
        refinement), ``halving`` (variant -> K -> cells, changed labels and outcomes),
        ``decide_check`` (pymunk without the early decision: K -> cells, changed labels and outcomes),
        ``link_mass_check`` (pymunk with links of other masses), ``throughput`` (sims per second
        per core of each engine, with the load average) and ``notes`` (the model's choices, and why
        the engines disagree where they do).

    Raises
    ------
    InvalidParameterError
        If the file cannot be read or is not an engine comparison.
    FileNotFoundError
        If the stored file is missing (the message names the command that writes it).
    """
    return read_document(default_engines_path() if path is None else path,
                         ("config", "agreement", "S_sim", "halving", "throughput", "notes"), "an engine comparison")

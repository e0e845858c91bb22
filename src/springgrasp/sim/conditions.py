"""The design of experiments of the simulated areas: the conditions under
which ``S_sim(K)`` is measured and compared with the metrics' ``S(K)``.

A :class:`Condition` is one way of running the closings of the area campaign
(:mod:`springgrasp.sim.area_campaign`): the engine, the set-up of the object,
its radius, the load protocol, the fingertip threshold of the labels, the
sampling grid and the reading of the linkage, each changed alone from the
reference condition (:data:`REFERENCE`: MuJoCo, the object free on the
symmetry line, ``r_obj = 1.5``, the joint ramp, threshold 0.99, the 24 x 24
grid, the paper's linkage as the library reads it).  :data:`CONDITIONS` is
the whole design; :func:`run_conditions` simulates it (resumable: every
closing is a record of the records file of its :class:`Group`), and
:mod:`springgrasp.sim.verdict` turns the records into the verdict per
condition.

Units: lengths in L, K in N m/rad, torques in N m, areas in rad (the plane
``theta2 x p2 / L2``).
"""
from __future__ import annotations

import math
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

from .._stored import stored_path
from .._validation import choice_arg, real_list, real_scalar
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from .area import TIP_FRACTION
from .area_campaign import STUDY_PARAMS, Case, run_area_campaign
from .model import SimParams
from .start_curves import SETUPS, run_start_curves

#: Starts per curve of the set-ups on curves.
N_CURVE = 64

__all__ = ["Group", "Condition", "GROUPS", "CONDITIONS", "REFERENCE", "K_REFERENCE", "K_FIXED", "K_ONSET",
           "conditions", "condition_cases", "run_conditions"]

#: The stiffnesses of the onset of 3-point grasps: 2.40 to 3.00 in steps of
#: 0.05, and the library's ``K_opt`` of the 3-point grasp (Table 1, mu 0.5,
#: r_obj 1.5, Ta 1: 2.5806...).
K_ONSET = tuple(round(2.40 + 0.05 * k, 2) for k in range(13))
#: The stiffnesses of the reference (the main sweep of the stored area campaign, scripts/sim_area_campaign.py).
K_REFERENCE = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0, 6.5, 7.0, 7.5, 8.0, 8.5, 9.0, 10.0,
               12.0, 15.0, 20.0)
#: The stiffnesses of the object held fixed (the campaign's ``fixed`` sweep).
K_FIXED = (1.0, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0, 15.0)
#: The stiffnesses of the conditions that change one setting of the reference.
K_CONDITION = (1.0, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0, 10.0)
#: The stiffnesses added to the small radii (r_obj 1.0 and 1.2), whose S_sim still rises at K 10.
K_SMALL_RADII = (12.0, 15.0, 20.0)
#: The stiffnesses of the set-ups on curves.
K_SETUP = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0)


@dataclass(frozen=True)
class Group:
    """A records file and what its header fixes: the plane, the object, the
    finger and the base settings.

    Attributes
    ----------
    name : str
        Key of :data:`GROUPS`.
    records : str
        File name of the records, stored in the repository's ``data/records``.
    r_obj : float
        Object radius [L].
    shift : float
        Grid shift (fraction of a level-0 cell).
    geometry : dict or None
        Finger (``FingerGeometry`` fields); None takes Table 1.
    params : SimParams
        Base settings; a condition's variant changes them.
    """

    name: str
    records: str
    r_obj: float = 1.5
    shift: float = 0.0
    geometry: dict[str, Any] | None = None
    params: SimParams = STUDY_PARAMS

    def __post_init__(self) -> None:
        object.__setattr__(self, "r_obj", real_scalar("r_obj", self.r_obj, positive=True))
        object.__setattr__(self, "shift", real_scalar("shift", self.shift, nonnegative=True))
        if not isinstance(self.params, SimParams):
            raise InvalidParameterError("params", f"must be a SimParams, got {type(self.params).__name__}")

    def finger(self) -> FingerGeometry:
        """The group's :class:`FingerGeometry`."""
        return load_geometry(self.geometry)

    def path(self) -> Path:
        """Path of the stored records file."""
        return stored_path(self.records)


#: The records files of the design.
GROUPS = {
    "reference": Group("reference", "sim_area_records.jsonl"),
    "r_obj=1.0": Group("r_obj=1.0", "sim_conditions_r1.0.jsonl", r_obj=1.0),
    "r_obj=1.2": Group("r_obj=1.2", "sim_conditions_r1.2.jsonl", r_obj=1.2),
    "r_obj=1.8": Group("r_obj=1.8", "sim_conditions_r1.8.jsonl", r_obj=1.8),
    "shifted": Group("shifted", "sim_conditions_shifted.jsonl", shift=0.5),
    "set-ups": Group("set-ups", "sim_conditions_setups.jsonl"),
    # two readings of the linkage that the text allows and under which it closes on the whole plane
    # (springgrasp.replication.conventions.READING_REASONS: "branch" and "phi3_offset_deg")
    "branch=-1": Group("branch=-1", "sim_conditions_branch.jsonl", geometry={"branch": -1}),
    "psi=60": Group("psi=60", "sim_conditions_psi60.jsonl", geometry={"psi_deg": 60.0}),
    # the second engine (springgrasp.sim.pymunk_gripper), run by scripts/sim_engines.py
    "pymunk": Group("pymunk", "sim_area_pymunk_records.jsonl", params=STUDY_PARAMS.replace(engine="pymunk")),
}


@dataclass(frozen=True)
class Condition:
    """One condition of the design: a sweep of K under one set of choices.

    Attributes
    ----------
    name : str
        Key of :data:`CONDITIONS`.
    factor : str
        What it changes from the reference (``"reference"``, ``"onset"``,
        ``"set-up"``, ``"r_obj"``, ``"protocol"``, ``"threshold"``,
        ``"settling"``, ``"grid"``, ``"reading"``, ``"engine"``).
    group : str
        Key of :data:`GROUPS` (the records file).
    K : tuple of float
        Stiffnesses [N m/rad].
    variant : str
        Key of :data:`springgrasp.sim.area_campaign.VARIANTS`.
    levels : int
        Refinements of the adaptive area.
    tip : float
        Fingertip threshold of the labels.
    seeds : int
        Random states beside the level-0 cells (islands smaller than a cell).
    mu, Ta : float
        Friction coefficient and motor torque [N m].
    setup : str
        ``"plane"`` (the grasp-state plane, object free on the symmetry line
        where Eq. 20 puts it, or fixed with the ``fixed_object`` variant), or
        a set-up of :data:`springgrasp.sim.start_curves.SETUPS` (starts on a
        curve: the object on the palm, or touching both phalanges).
    patch : bool
        The condition re-runs some K of the reference only: it is judged on
        the reference's sweep with its K put in
        (:func:`springgrasp.sim.verdict.patched`).
    """

    name: str
    factor: str
    group: str
    K: tuple[float, ...]
    variant: str = "base"
    levels: int = 1
    tip: float = TIP_FRACTION
    seeds: int = 0
    mu: float = 0.5
    Ta: float = 1.0
    setup: str = "plane"
    patch: bool = False
    label: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "K", tuple(real_list("K", self.K, nonnegative=True).tolist()))
        choice_arg("setup", self.setup, ("plane",) + SETUPS)
        # the cases validate variant, levels, tip, seeds, mu and Ta
        self.cases()

    def cases(self) -> list[Case]:
        """The :class:`~springgrasp.sim.area_campaign.Case` of every K."""
        return [Case(self.mu, self.Ta, float(K), self.variant, self.levels, "all", self.tip, self.seeds) for K in self.K]


def _k_opts(r_obj: float) -> tuple[float, ...]:
    """The library's ``K_opt`` of the 3- and 4-point grasps for ``r_obj`` (the
    finite ones), rounded to 4 decimals so that they name a case."""
    from ..design import design

    d = design(r_obj=r_obj)
    return tuple(round(float(d.grasp_types[gt].K_opt), 4) for gt in ("3-point", "4-point")
                 if math.isfinite(d.grasp_types[gt].K_opt))


def _conditions() -> dict[str, Condition]:
    c = [
        Condition("reference", "reference", "reference", K_REFERENCE, levels=2,
                  label="MuJoCo, object free, r_obj 1.5, joint ramp, threshold 0.99"),
        Condition("onset", "onset", "reference", tuple(sorted(set(K_ONSET + _k_opts(1.5)[:1]))), levels=2, seeds=64,
                  patch=True,
                  label="K 2.40-3.00 by 0.05 and the library's K_opt, 64 random seeds per K"),
        Condition("shifted grid", "grid", "shifted", (2.5, 2.75), levels=2, seeds=64, patch=True,
                  label="the grid shifted by half a cell"),
        Condition("fixed object", "set-up", "reference",
                  K_FIXED, variant="fixed_object",
                  label="object held fixed in space (Eq. 18's assumption)"),
        Condition("on the palm", "set-up", "set-ups", K_SETUP, setup="palm",
                  label="object resting on the palm, distal phalanx touching (3-point start)"),
        Condition("both phalanges", "set-up", "set-ups", K_SETUP, setup="four_point",
                  label="object touching both phalanges (4-point start)"),
        Condition("to rest", "settling", "reference", (7.0, 7.5, 8.0, 8.5, 9.0, 9.5), variant="to_rest", levels=2,
                  patch=True,
                  label="every closing run to rest (no early decision)"),
        Condition("Ta ramp", "protocol", "reference", K_CONDITION, variant="ta_ramp",
                  label="spring at full K, only Ta ramped"),
        Condition("step", "protocol", "reference", K_CONDITION, variant="step", label="K and Ta as steps"),
        Condition("threshold 0.97", "threshold", "reference", K_REFERENCE, levels=2, tip=0.97,
                  label="fingertip threshold 0.97 L2"),
        Condition("threshold 0.999", "threshold", "reference", K_REFERENCE, levels=2, tip=0.999,
                  label="fingertip threshold 0.999 L2"),
    ]
    c.append(Condition("pymunk", "engine", "pymunk", K_CONDITION,
                       label="the same gripper in pymunk (hard contacts, impulse solver)"))
    c.append(Condition("a-b branch -1", "reading", "branch=-1", K_CONDITION,
                       label="the other assembly branch of the a-b dyad"))
    c.append(Condition("psi 60 deg", "reading", "psi=60", K_CONDITION,
                       label="psi measured from the other end of link c (phi3 offset -120 deg)"))
    for r in (1.0, 1.2, 1.8):
        ks = tuple(sorted(set(K_CONDITION + _k_opts(r) + (K_SMALL_RADII if r < 1.5 else ()))))
        c.append(Condition(f"r_obj {r:g}", "r_obj", f"r_obj={r:.1f}", ks, label=f"object radius {r:g} L"))
    return {x.name: x for x in c}


#: The conditions of the design, filled on the first call of :func:`conditions` (it calls the design
#: tool); read them through that function.
CONDITIONS: dict[str, Condition] = {}
#: Name of the reference condition.
REFERENCE = "reference"


def conditions() -> dict[str, Condition]:
    """:data:`CONDITIONS`, built on first use."""
    if not CONDITIONS:
        CONDITIONS.update(_conditions())
    return CONDITIONS


def condition_cases(name: str) -> tuple[Group, list[Case]]:
    """The group and cases of the condition ``name``.

    Parameters
    ----------
    name : str
        Key of :data:`CONDITIONS`.

    Returns
    -------
    (Group, list of Case)
    """
    cond = conditions()[choice_arg("name", name, tuple(conditions()))]
    return GROUPS[cond.group], cond.cases()


def run_conditions(names: Iterable[str] | None = None, *, workers: int = 1, executor: Executor | None = None,
                   progress: Callable[[int, int, str], None] | None = None,
                   records: dict[str, str | Path] | None = None) -> dict[str, dict[str, Any]]:
    """Simulate the conditions (resumable: finished closings are reused).

    Parameters
    ----------
    names : iterable of str, optional
        Keys of :data:`CONDITIONS`; default all of them.
    workers : int
        Processes of the local pool.
    executor : concurrent.futures.Executor, optional
        Run on this executor instead (e.g. a Dask cluster's).
    progress : callable, optional
        ``progress(done, total, label)``.
    records : dict, optional
        Group name -> records path, instead of the stored files.

    Returns
    -------
    dict
        Condition name -> the summary of
        :func:`~springgrasp.sim.area_campaign.run_area_campaign` (without the areas).
    """
    allc = conditions()
    names = list(allc) if names is None else [choice_arg("names", n, tuple(allc)) for n in names]
    records = {} if records is None else dict(records)
    out = {}
    for n in names:
        cond = allc[n]
        grp = GROUPS[cond.group]
        path = records.get(grp.name, grp.path())
        if cond.setup != "plane":
            out[n] = run_start_curves([cond.setup], cond.cases(), path, geometry=grp.finger(), r_obj=grp.r_obj, n=N_CURVE,
                                      params=grp.params, workers=workers, executor=executor, progress=progress)
            continue
        res = run_area_campaign(cond.cases(), path, geometry=grp.finger(), r_obj=grp.r_obj, shift=grp.shift,
                                params=grp.params, workers=workers, executor=executor,
                                progress=None if progress is None else (lambda d, t, lab, n=n: progress(d, t, f"{n}: {lab}")))
        res.pop("areas")
        out[n] = res
    return out


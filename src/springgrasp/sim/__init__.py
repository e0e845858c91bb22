"""Simulations of the gripper in MuJoCo (optional extra ``sim``: ``pip install springgrasp[sim]``) or pymunk.

* :mod:`springgrasp.sim.model` -- the MJCF of the symmetric two-finger gripper;
* :mod:`springgrasp.sim.pymunk_gripper` -- the same gripper in pymunk (hard contacts, impulse solver);
* :mod:`springgrasp.sim.run` -- quasi-static closing from an initial contact state (either engine);
* :mod:`springgrasp.sim.engines` -- the stored comparison of the two engines;
* :mod:`springgrasp.sim.analytic` -- the analytic outcome (Eqs. 17-18) to compare with;
* :mod:`springgrasp.sim.outcome_map` -- the outcome maps of a grid of initial states and their saved data;
* :mod:`springgrasp.sim.area` -- areas of labelled regions of the plane by adaptive refinement;
* :mod:`springgrasp.sim.area_campaign` -- the resumable campaign of simulated areas ``S_sim(K)``;
* :mod:`springgrasp.sim.compare` -- ``S_sim(K)`` against the analytic ``S(K)`` (the stored analysis);
* :mod:`springgrasp.sim.documents` -- reading the stored documents.

The figures of the simulation chapter are :mod:`springgrasp.plotting.simulation`; this package
draws nothing.

Importing this package does not import :mod:`mujoco` or :mod:`pymunk`; building or running a
model does (and raises :class:`ImportError` with a hint if it is missing).
"""
from .model import SimParams, build_mjcf, spring_reference, theta2_limits
from .run import OUTCOMES, InitialState, SimResult, initial_state, simulate

__all__ = ["SimParams", "build_mjcf", "spring_reference", "theta2_limits", "OUTCOMES", "InitialState", "SimResult",
           "initial_state", "simulate"]

"""One rule for bad numeric input, at every public function.

Every public function of the package that takes a numeric parameter receives
the same bad values in that parameter (the others valid) and must raise
:class:`~springgrasp.errors.InvalidParameterError` whose ``parameter`` is the
parameter's name and whose message is the one of
:mod:`springgrasp._validation` for that value.  :data:`SPECS` lists the
functions; :func:`test_specs_cover_every_public_function` checks the list
against the ``__all__`` of every public module of the package (found by
walking it, as ``tests/test_imports.py`` does), so a new public function or
input class without a spec fails.  MuJoCo is blocked while a bad argument is
passed: it must be rejected before any simulation is built.
"""
from __future__ import annotations

import importlib
import inspect
import math
import os
import pkgutil
import sys
from dataclasses import dataclass, field
from typing import Any, Callable

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import springgrasp  # noqa: E402
from springgrasp import TABLE1  # noqa: E402
from springgrasp._validation import int_arg, range_arg, real_array  # noqa: E402
from springgrasp.errors import InvalidParameterError  # noqa: E402

#: Values that are not real numbers: rejected by the type rule everywhere.
NOT_REAL = ["0.5", b"1", True, None, 1 + 2j]
#: Real but not finite.
NOT_FINITE = [math.nan, math.inf, -math.inf]


def _public_modules() -> list[str]:
    """The package and every module of it with no private component (``_name``), ``__main__`` excluded."""
    walked = (m.name for m in pkgutil.walk_packages(springgrasp.__path__, "springgrasp."))
    return ["springgrasp"] + sorted(n for n in walked if not any(part.startswith("_") for part in n.split(".")))


#: Modules whose ``__all__`` is checked.
MODULES = _public_modules()
#: Modules whose functions are written against the shared signatures (geometry, grasp_type, K, Ta, mu, r_obj).
ENGINE = ("springgrasp.stability", "springgrasp.design", "springgrasp.equilibrium", "springgrasp.sim.analytic")



@dataclass
class Spec:
    """A public function, valid arguments and the rule of each numeric parameter.

    ``rules`` maps a parameter name to ``"real"``, ``"nonneg"``, ``"positive"``,
    ``"pose"`` (a computed quantity that is NaN or infinite by definition at some
    poses: type rule only), ``"int>=N"`` or ``"range"``, optionally with the
    suffix ``"|None"`` where None is a documented value (the default).
    """

    qualname: str
    kwargs: dict[str, Any]
    rules: dict[str, str]
    args: tuple = ()
    lazy: Callable[[], dict[str, Any]] | None = field(default=None, repr=False)

    @property
    def module(self) -> str:
        return self.qualname.rsplit(".", 1)[0]

    def function(self) -> Callable:
        mod, name = self.qualname.rsplit(".", 1)
        return getattr(importlib.import_module(mod), name)


def _bound():
    from springgrasp.rbounds import r_bounds

    return r_bounds(TABLE1, 0.5, 1.5)["4-point"]["min"]


G = {"geometry": None}
POSE = {"X1": 0.3, "Y1": 0.7, "X2": 0.4, "Y2": 0.6}
SPECS: list[Spec] = [
    Spec("springgrasp.geometry.FingerGeometry", {},
         {n: "positive" for n in ("L0", "L1", "L2", "a", "b", "c")} | {"d": "nonneg"}
         | {n: "real" for n in ("psi_deg", "alpha_deg", "gamma0_deg", "gamma_offset_deg")}),
    Spec("springgrasp.fingers.FourBarFinger", {},
         {n: "positive" for n in ("L0", "L1", "L2", "a", "b", "c")} | {"psi_deg": "real", "theta2_rest_deg": "real"}),
    Spec("springgrasp.fingers.TendonFinger", {"r1": 0.3, "r2": 0.15},
         {n: "positive" for n in ("r1", "r2", "L0", "L1", "L2")} | {"theta2_rest_deg": "real"}),
    Spec("springgrasp.fingers.NumericFinger", {"input_angle": lambda t1, t2: t1, "deflection": lambda t1, t2: t2},
         {n: "positive" for n in ("L0", "L1", "L2", "step")}),
    Spec("springgrasp.kinematics.solve_linkage", {"theta1": 1.2, "theta2": 0.5}, {"theta1": "real", "theta2": "real"}),
    Spec("springgrasp.kinematics.f3", {"phi1": 0.1, "phi2": 0.2, "phi3": 0.3}, {p: "real" for p in ("phi1", "phi2", "phi3")}),
    Spec("springgrasp.kinematics.f4", {"phi1": 0.1, "phi2": 0.2, "phi4": 0.3}, {p: "real" for p in ("phi1", "phi2", "phi4")}),
    Spec("springgrasp.kinematics.wrap_angle", {"x": 4.0}, {"x": "pose"}),
    Spec("springgrasp.statics.friction_lever", {"theta2": 0.5, "mu": 0.5}, {"theta2": "real", "mu": "real"}),
    Spec("springgrasp.statics.c_f1", {"theta1": 1.2, "mu": 0.5}, {"theta1": "real", "mu": "real"}),
    Spec("springgrasp.statics.c_f2", {"theta1": 1.2, "theta2": 0.5, "mu": 0.5},
         {"theta1": "real", "theta2": "real", "mu": "real"}),
    Spec("springgrasp.statics.j0_matrix", {"p1": 0.5, "p2": 1.0, "theta2": 0.5, "mu": 0.5},
         {"p1": "real", "p2": "real", "theta2": "real", "mu": "nonneg"}),
    Spec("springgrasp.statics.spring_torque", {"K": 1.0, "gamma": 1.0}, {"K": "real", "gamma": "pose"}),
    Spec("springgrasp.statics.joint_torques", {"Ta": 1.0, "Tk": 0.2} | POSE,
         {"Ta": "real", "Tk": "real"} | {p: "pose" for p in POSE}),
    Spec("springgrasp.statics.torque_ratio", {"T1": 1.0, "T2": 0.5}, {"T1": "pose", "T2": "pose"}),
    Spec("springgrasp.statics.contact_forces", {"Ta": 1.0, "Tk": 0.2, "p1": 0.5, "p2": 1.0, "theta2": 0.5, "mu": 0.5} | POSE,
         {"Ta": "real", "Tk": "real", "p1": "real", "p2": "real", "theta2": "real", "mu": "nonneg"}
         | {p: "pose" for p in POSE}),
    Spec("springgrasp.statics.contact_forces_chain",
         {"Ta": 1.0, "Tk": 0.2, "p1": 0.5, "p2": 1.0, "theta2": 0.5, "mu": 0.5, "J2": [[0.3, 0.7], [0.4, 0.6]]},
         {"Ta": "real", "Tk": "real", "p1": "real", "p2": "real", "theta2": "real", "mu": "nonneg", "J2": "pose"}),
    Spec("springgrasp.statics.stiffness_for_ratio", {"R": 0.3, "Ta": 1.0, "gamma": 1.0} | POSE,
         {"R": "real", "Ta": "real", "gamma": "pose"} | {p: "pose" for p in POSE}),
    Spec("springgrasp.statics.stiffness_for_transmission",
         {"R": 0.3, "Ta": 1.0, "dgamma": 0.5, "m11": 1.0, "m12": 0.0, "m21": 0.5, "m22": -1.0},
         {"R": "real", "Ta": "real"} | {p: "pose" for p in ("dgamma", "m11", "m12", "m21", "m22")}),
    Spec("springgrasp.statics.finger_statics",
         {"theta1": 1.2, "theta2": 0.5, "Ta": 1.0, "K": 1.0, "p1": 0.5, "p2": 1.0, "mu": 0.5},
         {"theta1": "real", "theta2": "real", "Ta": "real", "K": "real", "p1": "real", "p2": "real", "mu": "nonneg"}),
    *[Spec(f"springgrasp.grasptypes.{f}", {"geometry": TABLE1, "r_obj": 1.5}, {"r_obj": "positive"})
      for f in ("grasp_feasibility", "five_point_pose", "enveloping_pose", "three_point_max_pose")],
    *[Spec(f"springgrasp.rbounds.{f}", {"geometry": TABLE1, "mu": 0.5, "r_obj": 1.5}, {"mu": "nonneg", "r_obj": "positive"})
      for f in ("r5_max", "r5_min", "r4_max", "r4_min", "r3_max", "r3_min", "r2_max", "r2_min", "r_bounds")],
    Spec("springgrasp.stiffness.k_ranges", {"geometry": None, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"Ta": "positive", "mu": "nonneg", "r_obj": "positive"}),
    Spec("springgrasp.stiffness.k_at_bound", {"Ta": 1.0}, {"Ta": "positive"}, lazy=lambda: {"bound": _bound()}),
    Spec("springgrasp.replication.paper.paper_ranges", {"Ta": 1.0}, {"Ta": "positive"}),
    Spec("springgrasp.replication.paper.paper_optimum_ranges", {"Ta": 1.0}, {"Ta": "positive"}),
    Spec("springgrasp.replication.report.range_deviation", {"model": 1.0, "lo": 0.5, "hi": 2.0},
         {"model": "real", "lo": "real", "hi": "real"}),
    Spec("springgrasp.replication.paper.printed_decimals", {"value": 0.25}, {"value": "real"}),
    Spec("springgrasp.replication.paper.within_printed_precision", {"model": 0.25, "paper": 0.25}, {"paper": "real"}),
    Spec("springgrasp.replication.conventions.section5_bounds", {"mu": 0.5, "r_obj": 1.5}, {"mu": "real", "r_obj": "positive"}),
    Spec("springgrasp.replication.conventions.evaluate_readings", {"Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"Ta": "positive", "mu": "real|None", "r_obj": "positive|None"},
         lazy=lambda: {"readings": [importlib.import_module("springgrasp.replication").DEFAULT_READING]}),
    Spec("springgrasp.replication.conventions.quantities", {"Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"Ta": "positive", "mu": "real|None", "r_obj": "positive|None"}),
    Spec("springgrasp.replication.conventions.required_y2_over_y1", {"ratio": 0.3, "mu": 0.5, "r_obj": 1.5},
         {"ratio": "real|None", "mu": "real|None", "r_obj": "positive|None"}),
    Spec("springgrasp.replication.conventions.ratio_test", {"offsets_deg": (-60.0,)}, {"offsets_deg": "real"}),
    Spec("springgrasp.replication.conventions.solve_ratio_offsets", {"step_deg": 1.0}, {"step_deg": "positive"}),
    Spec("springgrasp.replication.conventions.input_scan", {"mus": [0.5], "r_objs": [1.5]},
         {"mus": "nonneg|None", "r_objs": "positive|None"}),
    Spec("springgrasp.replication.conventions.discrete_search", {"top": 1}, {"top": "int>=1"},
         lazy=lambda: {"readings": [importlib.import_module("springgrasp.replication").DEFAULT_READING]}),
    Spec("springgrasp.replication.fits.fit_hidden_parameters", {"n_starts": 1, "seed": 1, "d_max": 1.0, "match_tol": 0.02},
         {"n_starts": "int>=1", "seed": "int>=0", "d_max": "positive", "match_tol": "positive"}),
    Spec("springgrasp.cli.ranges.ranges_result", G | {"Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"Ta": "positive", "mu": "nonneg", "r_obj": "positive"}),
    Spec("springgrasp.cli.design.design_result", G | {"Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "mu_range": None,
                                                      "r_obj_range": None, "n_k": 5, "samples": 1},
         {"Ta": "positive", "mu": "nonneg", "r_obj": "positive", "mu_range": "range>=0|None",
          "r_obj_range": "range>0|None", "n_k": "int>=2|None", "samples": "int>=1"}),
    Spec("springgrasp.plotting.draw_finger", {"theta1": 1.2, "theta2": 0.5}, {"theta1": "real", "theta2": "real"}),
    Spec("springgrasp.plotting.draw_any_finger", {"theta1": 1.2, "theta2": 0.5}, {"theta1": "real", "theta2": "real"}),
    Spec("springgrasp.plotting.plot_mechanism", {"theta1": 1.2, "theta2": 0.5, "r_obj": 1.5},
         {"theta1": "real|None", "theta2": "real|None", "r_obj": "positive"}),
    Spec("springgrasp.plotting.draw_grasp", {"grasp_type": "4-point", "mu": 0.5, "r_obj": 1.5, "Ta": 1.0, "K": 1.0,
                                             "force_scale": 0.5},
         {"mu": "nonneg", "r_obj": "positive", "Ta": "positive", "K": "real|None", "force_scale": "positive"}),
    Spec("springgrasp.plotting.plot_r_bounds", {"mu": 0.5, "r_obj": [1.0, 1.5]}, {"mu": "nonneg", "r_obj": "positive|None"}),
    Spec("springgrasp.plotting.plot_k_vs_r_obj", {"mu_values": [0.5], "r_obj": [1.0, 1.5], "Ta": 1.0},
         {"mu_values": "nonneg", "r_obj": "positive|None", "Ta": "positive"}),
    Spec("springgrasp.plotting.plot_k_ranges", {"mu": 0.5, "r_obj": 1.5, "Ta": 1.0},
         {"mu": "nonneg", "r_obj": "positive", "Ta": "positive"}),
    Spec("springgrasp.widgets.k_ranges_animation", {"Ta_values": [1.0], "mu": 0.5, "r_obj": 1.5},
         {"Ta_values": "positive", "mu": "nonneg", "r_obj": "positive"}),
    Spec("springgrasp.widgets.stability_animation", {"grasp_type": "3-point", "K_values": [1.0], "Ta": 1.0, "mu": 0.5,
                                                     "r_obj": 1.5},
         {"K_values": "positive", "Ta": "positive", "mu": "real", "r_obj": "positive"}),
    # figures of the stability analysis
    Spec("springgrasp.plotting.stability.plot_equilibrium_curves",
         {"grasp_type": "3-point", "K": [1.0], "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"K": "positive", "Ta": "positive", "mu": "real", "r_obj": "positive"}),
    Spec("springgrasp.plotting.stability.plot_stability_region",
         {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"K": "positive", "Ta": "positive", "mu": "real", "r_obj": "positive"}),
    Spec("springgrasp.plotting.stability.plot_area_vs_k",
         {"grasp_type": "3-point", "mus": [0.5], "K": [1.0], "Ta": 1.0, "r_obj": 1.5},
         {"mus": "real", "K": "positive|None", "Ta": "positive", "r_obj": "positive"}),
    Spec("springgrasp.plotting.stability.plot_area_curves", {"Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "K": [1.0]},
         {"Ta": "positive", "mu": "real", "r_obj": "positive", "K": "positive|None"}),
    Spec("springgrasp.plotting.stability.plot_methods_agreement",
         {"K": 1.0, "grasp_type": "3-point", "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"K": "positive", "Ta": "positive", "mu": "real", "r_obj": "positive"}),
    # the engine, written against the shared signatures
    Spec("springgrasp.stability.grasp_plane", G | {"grasp_type": "3-point", "mu": 0.5, "r_obj": 1.5},
         {"mu": "real", "r_obj": "positive"}),
    *[Spec(f"springgrasp.stability.{f}", G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
           {"K": "nonneg", "Ta": "positive", "mu": "real", "r_obj": "positive"} | extra)
      for f, extra in (("stability_area", {"levels": "int>=0"}), ("stability_region", {}))],
    *[Spec(f"springgrasp.stability.{f}",
           G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "theta2": 0.5, "p2": 1.0},
           {"K": "nonneg", "Ta": "positive", "mu": "real", "r_obj": "positive", "theta2": "real", "p2": "real"})
      for f in ("classify_states", "in_stability_region")],
    Spec("springgrasp.design.optimal_stiffness",
         G | {"grasp_type": "3-point", "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "K_lo": 1.0, "K_hi": 2.0, "n_k": 5},
         {"Ta": "positive", "mu": "real", "r_obj": "positive", "K_lo": "nonneg", "K_hi": "nonneg", "n_k": "int>=2"}),
    Spec("springgrasp.design.design", G | {"Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "n_k": 5},
         {"Ta": "positive", "mu": "nonneg", "r_obj": "positive", "n_k": "int>=2|None"}),
    Spec("springgrasp.design.robust_design", G | {"Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "n_k": 5},
         {"Ta": "positive", "mu": "nonneg", "r_obj": "positive", "n_k": "int>=2|None"}),
    *[Spec(f"springgrasp.equilibrium.{f}", G | {"r_obj": 1.5, "theta2": 0.5}, {"r_obj": "positive", "theta2": "real"})
      for f in ("theta1_palm_contact", "theta1_two_phalanges")],
    Spec("springgrasp.equilibrium.grasp_theta1", G | {"grasp_type": "3-point", "r_obj": 1.5, "theta2": 0.5},
         {"r_obj": "positive", "theta2": "real"}),
    Spec("springgrasp.equilibrium.transmission_torques", G | {"theta1": 1.2, "theta2": 0.5}, {"theta1": "real", "theta2": "real"}),
    Spec("springgrasp.equilibrium.residual_coefficients", G | {"grasp_type": "3-point", "mu": 0.5, "r_obj": 1.5, "theta2": 0.5},
         {"mu": "real", "r_obj": "positive", "theta2": "real"}),
    Spec("springgrasp.equilibrium.equilibrium_residual",
         G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "theta2": 0.5, "p2": 1.0},
         {"K": "nonneg", "Ta": "positive", "mu": "real", "r_obj": "positive", "theta2": "real", "p2": "real"}),
    Spec("springgrasp.equilibrium.equilibrium_curve",
         G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "theta2": 0.5},
         {"K": "nonneg", "Ta": "positive", "mu": "real", "r_obj": "positive", "theta2": "real"}),
    *[Spec(f"springgrasp.equilibrium.{f}", G | {"K": 1.0, "Ta": 1.0, "mu": 0.5, "theta1": 1.2, "theta2": 0.5},
           {"K": "nonneg", "Ta": "positive", "mu": "real", "theta1": "real", "theta2": "real"})
      for f in ("eq16_4point", "eq17_3point")],
    Spec("springgrasp.equilibrium.trajectory_invariant", G | {"theta2": 0.5, "p2": 1.0}, {"theta2": "real", "p2": "real"}),
    Spec("springgrasp.equilibrium.trajectory", G | {"theta2": 0.5, "C": 1.0}, {"theta2": "real", "C": "real"}),
    Spec("springgrasp.equilibrium.trajectory_through", G | {"theta2_i": 0.5, "p2_i": 1.0, "theta2": 0.6},
         {"theta2_i": "real", "p2_i": "real", "theta2": "real"}),
    Spec("springgrasp.equilibrium.trajectory_theta2_at", G | {"p2": 1.0, "C": 1.0}, {"p2": "real", "C": "real"}),
    Spec("springgrasp.equilibrium.c_zero_trajectory", G | {"theta2": 0.5}, {"theta2": "real"}),
    *[Spec(f"springgrasp.sim.analytic.{f}", G | {"K": 1.0, "Ta": 1.0, "mu": 0.5, "theta2": 0.5} | ({"p2": 1.0} if p2 else {}),
           {"K": "nonneg", "Ta": "positive", "mu": "real", "theta2": "real"} | ({"p2": "real"} if p2 else {}))
      for f, p2 in (("equilibrium_3pt", False), ("proximal_force_sign", True))],
    Spec("springgrasp.sim.analytic.distal_force_sign", G | {"K": 1.0, "Ta": 1.0, "theta2": 0.5},
         {"K": "nonneg", "Ta": "positive", "theta2": "real"}),
    Spec("springgrasp.sim.analytic.follow", G | {"K": 1.0, "Ta": 1.0, "mu": 0.5, "theta2": 0.5, "p2": 1.0},
         {"K": "nonneg", "Ta": "positive", "mu": "real", "r_obj": "positive", "theta2": "real", "p2": "real",
          "theta2_range": "range", "step": "positive", "max_steps": "int>=1"}),
    Spec("springgrasp.sim.analytic.coulomb_outcomes",
         G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "theta2": 0.5, "p2": 1.0},
         {"K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive", "theta2": "real", "p2": "real",
          "theta2_range": "range|None", "n_steps": "int>=4"}),
    # input classes of the stability engine
    *[Spec(f"springgrasp.stability.{c}", {"mu": 0.5, "r_obj": 1.5},
           {"mu": "real", "r_obj": "positive", "n_table": "int>=17", "theta2_limits": "real"})
      for c in ("GraspPlane", "plane.PlaneSetup")],
    # the simulation (springgrasp.sim): every bad value is rejected before MuJoCo is imported
    Spec("springgrasp.sim.model.SimParams", {},
         {n: "positive" for n in ("timestep", "damping", "ramp", "lost", "settle_speed", "settle_window", "thickness",
                                  "density", "object_mass", "contact_timeconst", "impratio")}
         | {"hold": "nonneg", "decide": "nonneg", "substeps": "int>=1"}),
    Spec("springgrasp.sim.model.theta2_limits", {"lower": 0.0}, {"lower": "real"}),
    Spec("springgrasp.sim.model.build_mjcf", G | {"K": 1.0, "mu": 0.5, "r_obj": 1.5, "object_pos": (0.0, 2.0)},
         {"K": "nonneg", "mu": "nonneg", "r_obj": "positive", "object_pos": "real", "theta2_range": "range|None"}),
    Spec("springgrasp.sim.run.initial_state", G | {"theta2": 0.5, "p2": 1.0, "r_obj": 1.5},
         {"theta2": "real", "p2": "real", "r_obj": "positive"}),
    # an initial state that cannot be set up (the object would overlap the proximal phalanx): valid arguments
    # are answered without a simulation
    Spec("springgrasp.sim.run.simulate", G | {"theta2": 0.5, "p2": 0.1, "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"theta2": "real", "p2": "real", "K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive",
          "record_every": "int>=1"}),
    Spec("springgrasp.sim.outcome_map.sim_category", {"outcome": "3-point", "theta2": 0.5, "theta2_range": (0.0, 3.0)},
         {"theta2": "pose", "theta2_range": "range"}),
    Spec("springgrasp.sim.outcome_map.setup_bound", G | {"theta2": 0.5, "r_obj": 1.5, "tol": 1e-3},
         {"theta2": "real", "r_obj": "positive", "tol": "positive"}),
    Spec("springgrasp.sim.outcome_map.run_campaign",
         G | {"K_values": [1.0], "theta2_deg": [30.0], "p2_frac": [0.5], "Ta": 1.0, "mu": 0.5, "r_obj": 1.5,
              "halving": False, "object_modes": ("fixed",), "fine_shape": (2, 2)},
         {"K_values": "nonneg", "theta2_deg": "real", "p2_frac": "real", "Ta": "positive", "mu": "nonneg",
          "r_obj": "positive", "halving_stride": "int>=1", "workers": "int>=1"}),
    Spec("springgrasp.sim.area.PlaneGrid",
         {"theta_lo": 0.0, "theta_top": 2.0, "L1": 1.0, "L2": 1.0, "n_theta": 2, "n_p": 2},
         {"theta_lo": "real", "theta_top": "real", "L1": "positive", "L2": "positive", "n_theta": "int>=1",
          "n_p": "int>=1", "shift": "nonneg"}),
    Spec("springgrasp.sim.area_campaign.Case", {"mu": 0.5, "Ta": 1.0, "K": 1.0},
         {"mu": "nonneg", "Ta": "positive", "K": "nonneg", "levels": "int>=0", "tip": "positive", "seeds": "int>=0"}),
    Spec("springgrasp.sim.area.plane_grid", G | {"mu": 0.5, "r_obj": 1.5, "n_theta": 2, "n_p": 2},
         {"mu": "real", "r_obj": "positive", "n_theta": "int>=2", "n_p": "int>=2", "shift": "nonneg"}),
    Spec("springgrasp.sim.area.sim_label", {"outcome": "3-point", "theta2": 0.5, "theta2_range": (0.0, 3.0)},
         {"theta2": "pose", "theta2_range": "range", "p2_over_L2": "pose", "tip_fraction": "positive"}),
    Spec("springgrasp.sim.area.record_label",
         {"record": {"o": "3-point", "t2": 0.5, "p2": 1.0}, "theta2_range": (0.0, 3.0), "L2": 2.0},
         {"theta2_range": "range", "L2": "positive", "tip_fraction": "positive"}),
    Spec("springgrasp.sim.area.outcome_kind",
         {"record": {"o": "3-point", "t2": 0.5, "p2": 1.0}, "theta2_range": (0.0, 3.0), "L2": 2.0},
         {"theta2_range": "range", "L2": "positive", "tip_fraction": "positive"}),
    Spec("springgrasp.sim.area.adaptive_area", {"label_fn": lambda cells: [0] * len(cells), "levels": 0},
         {"levels": "int>=0", "seeds": "int>=0"}, lazy=lambda: {"plane": _plane()}),
    Spec("springgrasp.sim.area.seed_points", {"n": 2}, {"n": "int>=0"}, lazy=lambda: {"plane": _plane()}),
    Spec("springgrasp.sim.conditions.Group", {"name": "g", "records": "r.jsonl"},
         {"r_obj": "positive", "shift": "nonneg"}),
    Spec("springgrasp.sim.conditions.Condition", {"name": "c", "factor": "f", "group": "reference", "K": (1.0,)},
         {"K": "nonneg", "levels": "int>=0", "tip": "positive", "seeds": "int>=0", "mu": "nonneg", "Ta": "positive"}),
    Spec("springgrasp.sim.conditions.run_conditions", {"names": ["reference"]}, {"workers": "int>=1"}),
    Spec("springgrasp.sim.start_curves.start_curve", G | {"setup": "four_point", "r_obj": 1.5, "n": 4},
         {"r_obj": "positive", "n": "int>=2"}),
    Spec("springgrasp.sim.start_curves.run_start_curves",
         G | {"setups": ["four_point"], "cases": [], "path": os.devnull, "r_obj": 1.5, "n": 4},
         {"r_obj": "positive", "n": "int>=2", "workers": "int>=1"}),
    Spec("springgrasp.sim.start_curves.metric_curve_measure",
         G | {"setup": "four_point", "grasp_type": "4-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "n": 4},
         {"K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive", "n": "int>=2"}),
    Spec("springgrasp.sim.verdict.settable_release", G | {"K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "levels": 0},
         {"K": "nonneg", "Ta": "positive", "mu": "real", "r_obj": "positive", "levels": "int>=0"}),
    Spec("springgrasp.sim.area.coulomb_labeler", G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive"}),
    Spec("springgrasp.sim.area_campaign.run_area_campaign", G | {"cases": [], "path": os.devnull, "r_obj": 1.5, "n_theta": 2, "n_p": 2},
         {"r_obj": "positive", "n_theta": "int>=2", "n_p": "int>=2", "workers": "int>=1", "max_new": "int>=0|None",
          "shift": "nonneg"}),
    Spec("springgrasp.sim.compare.analytic_curves", G | {"K_values": [1.0], "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "levels": 0},
         {"K_values": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive", "levels": "int>=0"}),
    Spec("springgrasp.sim.compare.compare_curves", {"K_values": [1.0, 2.0], "S_sim": [0.1, 0.2], "curves": {"paper": [0.1, 0.3]}},
         {"K_values": "real", "S_sim": "real"}),
    Spec("springgrasp.sim.compare.verdict", {"S_sim_se": [0.01, 0.01], "K_values": [1.0, 2.0], "metric": "paper"},
         {"S_sim_se": "nonneg", "K_values": "real"},
         lazy=lambda: {"compare": {"K_opt_sim": 2.0, "S_sim_max": 0.2, "metrics": {  # as compare_curves gives it
             "paper": {"K_opt": 2.0, "S_sim_at_K_opt": 0.2, "regret": 1.0, "spearman": 1.0}}}}),
    Spec("springgrasp.sim.regeneration.resimulate", {"dtheta2": 0.0, "dp2": 0.0}, {"dtheta2": "real", "dp2": "real"},
         lazy=lambda: _stored_record()),
    Spec("springgrasp.sim.regeneration.perturbed_range", {"n": 1, "eps": 1e-12}, {"n": "int>=1", "eps": "positive"},
         lazy=lambda: _stored_record()),
    Spec("springgrasp.sim.regeneration.stored_resolution", {"x": 1.0}, {"x": "real"}),
    Spec("springgrasp.sim.regeneration.check_sample", {"limit": 3}, {"limit": "int>=1"},
         lazy=lambda: dict(zip(("header", "records"), __import__("springgrasp.sim.area_campaign", fromlist=["x"]).read_records()))),
    Spec("springgrasp.sim.regeneration.regenerate_sample", {"n": 1, "seed": 0},
         {"n": "int>=1", "seed": "int>=0", "tolerance": "positive", "perturbation": "nonneg"}),
    # the book's quoted numbers for another friction or object
    *[Spec(f"springgrasp.book.quotes.{f}", {"mu": 0.5, "r_obj": 1.5}, {"mu": "nonneg", "r_obj": "positive"})
      for f in ("at_a_glance", "replication_quotes")],
    # drawing: the axes are not touched before the numbers are checked
    Spec("springgrasp.plotting.simulation.draw_gripper", {"theta1": 1.2, "theta2": 0.5, "y_obj": 2.0, "r_obj": 1.5},
         {"theta1": "real", "theta2": "real", "y_obj": "real", "r_obj": "positive"}, args=(None,)),
    Spec("springgrasp.plotting.simulation.animate_closing", {"example": {"history": {}}, "r_obj": 1.5, "frames": 4},
         {"r_obj": "positive", "frames": "int>=2", "figsize": "positive", "dpi": "int>=1"}),
    Spec("springgrasp.hold.pull_out_curve", G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive", "step": "positive|None",
          "span": "positive|None"}),
    Spec("springgrasp.grasp_map.grasp_map", G | {"K": 4.0, "Ta": 1.0, "mu": 0.5, "r_range": (1.4, 1.6), "n_r": 2,
                                                 "n_theta": 4, "n_p": 4},
         {"K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_range": "range>0", "n_r": "int>=1",
          "n_theta": "int>=4", "n_p": "int>=4"}),
    Spec("springgrasp.grasp_map.hold_area", G | {"K": 4.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5, "n_theta": 4, "n_p": 4},
         {"Ta": "positive", "mu": "nonneg", "r_obj": "positive", "n_theta": "int>=4", "n_p": "int>=4"}),
    Spec("springgrasp.sim.pull.simulate_pull", G | {"theta1": 1.2, "theta2": 1.8, "y_obj": 1.5, "K": 4.0, "Ta": 1.0,
                                                    "mu": 0.5, "r_obj": 1.5},
         {"theta1": "real", "theta2": "real", "y_obj": "real", "K": "nonneg", "Ta": "positive", "mu": "nonneg",
          "r_obj": "positive", "speed": "positive", "settle": "nonneg", "window": "positive", "span": "positive",
          "lost": "positive", "stiffness": "positive"}),
    Spec("springgrasp.sim.pull.pull_case", {"name": "paper", "grasp_type": "3-point", "K": 1.0},
         {"K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive"}),
    Spec("springgrasp.hold.hold_force", G | {"grasp_type": "3-point", "K": 1.0, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5},
         {"K": "nonneg", "Ta": "positive", "mu": "nonneg", "r_obj": "positive", "step": "positive|None",
          "span": "positive|None"}),
]


def _stored_record():
    from springgrasp.sim.area_campaign import read_records

    header, recs = read_records()
    return {"record": recs[min(recs)], "header": header}


def _plane():
    from springgrasp.sim.area import PlaneGrid

    return PlaneGrid(0.0, 2.0, 1.0, 1.0, 2, 2)


#: Public functions that run simulations or long computations with valid arguments, or need a drawing surface:
#: their rejections are tested, their valid arguments are not run here (tests/test_sim*.py run them).
EXPENSIVE = ("simulate_pull", "pull_case", "run_campaign", "run_area_campaign", "run_conditions", "run_start_curves", "analytic_curves", "draw_gripper", "animate_closing", "setup_bound",
             "resimulate", "regenerate_sample", "perturbed_range", "at_a_glance",
             "replication_quotes")

#: Public classes that are results of the library (records it returns), not input, with what makes them.
RESULT_TYPES = {
    "GraspTypeDesign": "design", "Design": "design", "RobustGraspType": "robust_design", "RobustDesign": "robust_design",
    "ResidualCoefficients": "residual_coefficients", "SizeRange": "object_size_limits", "Pose": "the grasp poses",
    "GraspFeasibility": "grasp_feasibility", "LinkagePose": "solve_linkage", "BoundPose": "the R bounds",
    "KRange": "k_ranges", "Reading": "a convention reading of the replication (its fields are labels)",
    "FitSpec": "fit_specs", "StabilityRegion": "stability_region", "CurveSegments": "the equilibrium curve",
    "Lattice": "the residual tabulated by a GraspPlane", "InitialState": "initial_state", "SimResult": "simulate",
    "AreaResult": "adaptive_area", "RegenerationReport": "regenerate_sample", "StartCurve": "start_curve",
    "GripperArtists": "draw_finger, draw_any_finger, plotting.simulation.draw_gripper", "GraspArtists": "draw_grasp",
    "ForceArrows": "draw_grasp",
    "PullOutCurve": "pull_out_curve", "PullOutArtists": "plot_pull_out", "HoldArea": "hold_area", "SimPull": "simulate_pull",
    "GraspMap": "grasp_map",
}

#: Public functions whose parameters are not numbers (or are results of other
#: functions, not user input), with the reason.
NOT_NUMERIC = {
    "plot_pull_out": "a PullOutCurve (a result of pull_out_curve)",
    "compare_pull": "a PullOutCurve and a SimPull (results)", "default_pull_path": "no parameters",
    "compare_records": "stored summaries of two pulls", "within_targets": "a comparison (compare_records)",
    "plot_grasp_map": "a GraspMap (a result of grasp_map)", "hold_objective": "a Design (a result of design)", "plot_hold_area": "HoldArea results (hold_area)",
    "plot_pull_comparison": "a stored document of pull-outs and case labels", "hold_explorer": "a finger (validated by load_geometry)", "grasp_map_image": "a GraspMap (a result of grasp_map)",
    "Finger": "the base class of the finger kinds (no parameters; the kinds have specs)",
    "load_geometry": "a geometry source (FingerGeometry, mapping or path); its values go through FingerGeometry",
    "loop_closure_residual": "takes a LinkagePose (a result of solve_linkage)",
    "j2_entries": "takes a LinkagePose (a result of solve_linkage)",
    "j2_matrix": "takes a LinkagePose (a result of solve_linkage)",
    "r_obj5_max": "geometry only", "r_obj4_max": "geometry and variant only", "r_obj3_max": "geometry only",
    "r_obj2_limits": "geometry and variant only", "object_size_limits": "geometry and variant only",
    "paper_values": "no parameters", "paper_targets": "no parameters", "section5_inputs": "no parameters",
    "paper_ratio": "no parameters", "paper_value": "a row id (str)", "jsonable": "any object, converted for JSON",
    "readings_searched": "no parameters", "discrete_readings": "a flag", "fit_specs": "no parameters",
    "pose_diagnostics": "a Reading", "read_data": "a file name (str)", "stored_table": "no parameters",
    "stored_design_table": "no parameters", "build_table": "results of the search and the fits",
    "main": "command-line words (str)", "condition_cases": "a condition name (str)", "conditions": "no parameters",
    "curve_measure": "a set-up name, a Case (validated) and a records path",
    "condition_curves": "a condition name (str)", "systematic_spread": "results of condition_curves",
    "judge": "results of condition_curves and systematic_spread", "analyse_conditions": "condition names (str)",
    "load_conditions": "a path", "label_changes": "condition names (str)", "patched": "results of condition_curves", "build_parser": "no parameters",
    "add_parser": "an argparse subparsers object", "run": "parsed command-line arguments (validated by the parser)",
    "ranges_explorer": "geometry only", "finger_explorer": "geometry only", "has_linkage": "geometry only", "spring_joint": "geometry only", "stability_explorer": "geometry only", "statics_explorer": "geometry only",
    "bounds_explorer": "geometry only", "design_explorer": "geometry only", "simulation_explorer": "geometry only",
    "safe_render": "a callable and its keyword arguments", "offline_jshtml": "an HTML string",
    "plot_design": "a design result", "plot_design_ranges": "a design result",
    "plot_stability_regions": "(K, mu) panels of a figure of the paper", "paper_figure": "a figure number of the paper",
    "eq15_5point": "geometry only", "Theta1Rule": "a type alias", "outcome_names": "outcome codes (results of the motion)", "area_sweep": "removed (the same as stability.stability_area)",
    # springgrasp.sim: stored documents and their figures, labels, file paths
    "spring_reference": "geometry only", "analytic_category": "an outcome label (str)",
    "default_data_path": "no parameters", "default_records_path": "no parameters", "default_study_path": "no parameters",
    "load_campaign": "a file path", "load_study": "a file path", "load_finger_study": "a file path", "read_records": "a file path",
    "read_document": "a file path, keys and a description (str)", "save_campaign": "a campaign document and a file path",
    "summarize": "a campaign document (run_campaign)", "terminal_progress": "a stream",
    "campaign_areas": "a records file and Cases (validated by Case); its keywords go through run_area_campaign",
    "is_decided": "a stored record, and the joint limits and L2 of its file",
    "default_regeneration_path": "no parameters", "load_regeneration": "a file path",
    "default_engines_path": "no parameters", "default_pymunk_records_path": "no parameters",
    "load_engine_comparison": "a file path", "record_key": "a Case and the cell indices of adaptive_area",
    "plot_outcome_maps": "a campaign document and labels", "plot_agreement": "a campaign document",
    "plot_history": "a stored closing", "plot_simulated_areas": "a study document and labels",
    # springgrasp.stability's method modules: kernels that take a PlaneSetup/GraspPlane (validated there)
    "area_rows": "kernel of method (a) on validated planes", "area": "kernel of method (a) on a validated plane",
    "curve_segments": "kernel of method (a) on a validated plane", "basins": "kernel of method (a) on a validated plane",
    "in_region": "kernel of method (a) on a validated plane", "region": "kernel of method (a) on a validated plane",
    "walk": "kernel of method (b) on a Lattice",
    "coulomb_lattice": "kernel of the Coulomb-aware motion on a validated plane (trusted input)",
    "coulomb_motion": "kernel of the Coulomb-aware motion on a validated plane (trusted input)",
    "area_grid_coulomb": "kernel of the Coulomb-aware area on a validated plane (trusted input)",
    # springgrasp.plotting.artists: the shared figure elements, called by the figure functions after they validated
    "axes": "matplotlib axes or pyplot keywords", "figure_axes": "matplotlib axes or pyplot keywords",
    "finger_points": "kernel of the drawings (trusted pose and finger)",
    "draw_gripper_artists": "a drawing of trusted poses (the figure functions validate)",
    "draw_force_arrows": "hidden arrows on given axes (moved by the figure functions)", "classify": "kernel of method (b) on a validated plane",
    "area_grid": "kernel of method (b) on a validated plane", "trajectory_ends": "kernel on a validated plane",
}


# The palm (springgrasp.palm), what a design will do (springgrasp.outlook), their figure and explorer.
_PALM = {"Ta": "positive", "mu": "nonneg", "r_obj": "positive", "n": "int>=8"}
SPECS += [
    Spec("springgrasp.palm.palm_grasps", {"geometry": None, "K": 3.0, "n": 64}, {"K": "nonneg"} | _PALM),
    Spec("springgrasp.palm.palm_window_measure", {"geometry": None, "K": [1.0, 3.0], "n": 64}, {"K": "nonneg"} | _PALM),
    Spec("springgrasp.palm.palm_window_map", {"geometry": None, "K": [1.0, 3.0], "n": 64}, {"K": "nonneg"} | _PALM),
    Spec("springgrasp.palm.palm_k_interval", {"geometry": None, "n": 64}, dict(_PALM)),
    Spec("springgrasp.plotting.palm.plot_palm_window", {"geometry": None, "K": [1.0, 3.0]},
         {"Ta": "positive", "mu": "nonneg", "r_obj": "positive"}),
]
SPECS += [Spec("springgrasp.robust.converged_robust_design", {"mu_range": [0.4, 0.6]},
               {"Ta": "positive", "mu": "nonneg", "r_obj": "positive"})]
EXPENSIVE += ("converged_robust_design",)
RESULT_TYPES |= {"ConvergedRobustDesign": "converged_robust_design", "PalmWindow": "palm_grasps", "PickOutlook": "design_outlook", "Outlook": "design_outlook",
                 "PalmCurve": "palm_curve (of a validated plane)"}
NOT_NUMERIC |= {"setup_arg": "a set-up name (str)", "design_outlook": "a Design (a result of design)",
                "palm_explorer": "geometry only",
                # springgrasp.stability.palm_motion: kernels of the palm-aware area on a validated plane
                "palm_curve": "kernel of the palm-aware motion on a validated plane",
                "start_states": "kernel of the palm-aware motion (trusted arrays of a validated plane)",
                "palm_outcomes": "kernel of the palm-aware motion on a validated plane (trusted input)",
                "area_grid_palm": "kernel of the palm-aware area on a validated plane (trusted input)",
                # springgrasp.sim: stored records and their comparison
                "end_state_comparison": "stored records of the two engines",
                "is_knife_edge": "a stored record", "record_start": "a stored record's key and its file's header"}


def _bad_values(rule: str) -> list[Any]:
    base = rule.split("|")[0]
    values = NOT_REAL + NOT_FINITE if base != "pose" else list(NOT_REAL)
    if rule.endswith("|None"):
        values = [v for v in values if v is not None]
    if base == "nonneg" or base == "range>=0":
        values += [-1.0]
    if base == "positive" or base == "range>0":
        values += [0.0, -1.0]
    if base.startswith("int>="):
        values += [int(base[5:]) - 1]
    return values


def _expected(name: str, rule: str, value: Any) -> str:
    """The message of the one rule for ``value`` in parameter ``name``."""
    base = rule.split("|")[0]
    with pytest.raises(InvalidParameterError) as exc:
        if base.startswith("int>="):
            int_arg(name, value, int(base[5:]))
        elif base.startswith("range"):
            range_arg(name, [value, 1.0] if not isinstance(value, (str, bytes)) and value is not None else value,
                      positive=base == "range>0", nonnegative=base == "range>=0")
        else:
            real_array(name, value, positive=base == "positive", nonnegative=base == "nonneg", finite=base != "pose")
    return str(exc.value)


def _bad_argument(rule: str, value: Any) -> Any:
    """A range parameter receives the bad value as its lower end."""
    if rule.startswith("range") and not isinstance(value, (str, bytes)) and value is not None:
        return [value, 1.0]
    return value


def _cases():
    for spec in SPECS:
        for name, rule in spec.rules.items():
            for value in _bad_values(rule):
                yield pytest.param(spec, name, rule, value, id=f"{spec.qualname.split('springgrasp.')[-1]}-{name}-{value!r}")


@pytest.fixture
def no_mujoco(monkeypatch):
    """``import mujoco`` fails: any simulation started raises ImportError, not InvalidParameterError."""
    monkeypatch.setitem(sys.modules, "mujoco", None)


@pytest.mark.parametrize("spec,name,rule,value", list(_cases()))
def test_uniform_rejection(spec: Spec, name: str, rule: str, value: Any, no_mujoco):
    kwargs = dict(spec.kwargs)
    if spec.lazy is not None:
        kwargs.update(spec.lazy())
    kwargs[name] = _bad_argument(rule, value)
    with pytest.raises(InvalidParameterError) as exc:
        spec.function()(*spec.args, **kwargs)
    assert exc.value.parameter == name
    assert str(exc.value) == _expected(name, rule, value)


#: Modules that present the library's results in the book (tables, glued numbers): their functions take
#: results of the library or its stored documents; those that take user numbers have a spec in SPECS.
PRESENTATION = {
    "springgrasp.book": "a table of the book from results of the library or its stored documents",
    "springgrasp.book.table": "formatting of computed values (tables, glued numbers)",
    "springgrasp.book.quotes": "the numbers the book's prose quotes, from results of the library",
    "springgrasp.book.paper": "the tables of the chapters on the paper",
    "springgrasp.book.simulation": "the tables of the simulation chapter",
    "springgrasp.book.fingers": "the tables of the fingers chapter",
    "springgrasp.book.palm": "the tables and quoted numbers of the palm chapter",
    "springgrasp.book.holding": "the tables and quoted numbers of the chapter on grasping and holding",
}


def test_specs_cover_every_public_function():
    """Every function or class in the ``__all__`` of a public module is in :data:`SPECS`, or in
    :data:`NOT_NUMERIC` with a reason, or is an exception or a result type (:data:`RESULT_TYPES`),
    or presents results (:data:`PRESENTATION`)."""
    listed = {s.qualname.rsplit(".", 1)[1] for s in SPECS}
    missing = []
    for modname in MODULES:
        mod = importlib.import_module(modname)
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            presents = modname in PRESENTATION or modname.startswith("springgrasp.book.")  # the book's wing
            if presents and f"{modname}.{name}" not in {s.qualname for s in SPECS}:
                continue
            if not callable(obj) or name in listed or name in NOT_NUMERIC:
                continue
            if inspect.isclass(obj) and (issubclass(obj, Exception) or name in RESULT_TYPES):
                continue
            missing.append(f"{modname}.{name}")
    assert not missing, f"public functions without a validation spec: {missing}"


def test_walk_finds_the_simulation_and_every_module_declares_all():
    """The walk reaches ``springgrasp.sim.*`` (the guard is not vacuous there), and every
    public module says what it exports."""
    assert {"springgrasp.sim", "springgrasp.sim.model", "springgrasp.sim.run", "springgrasp.sim.outcome_map",
            "springgrasp.sim.area", "springgrasp.sim.area_campaign", "springgrasp.sim.compare",
            "springgrasp.sim.regeneration", "springgrasp.sim.analytic", "springgrasp.plotting.simulation",
            "springgrasp.sim.pymunk_gripper", "springgrasp.sim.engines"} <= set(MODULES)
    assert not [m for m in MODULES if not hasattr(importlib.import_module(m), "__all__")]
    assert not [k for k in RESULT_TYPES if k in {s.qualname.rsplit(".", 1)[1] for s in SPECS}]


def test_specs_name_real_parameters():
    """Each rule names a parameter of the function's signature (no stale entries)."""
    stale = []
    for spec in SPECS:
        params = inspect.signature(spec.function()).parameters
        if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
            continue  # forwards its keywords (quantities -> evaluate_readings)
        stale += [f"{spec.qualname}({n})" for n in list(spec.rules) + list(spec.kwargs) if n not in params]
    assert not stale, stale


def test_valid_arguments_are_accepted(no_mujoco):
    """The base arguments of the specs are valid (so each rejection is caused by the bad value alone)."""
    cheap = [s for s in SPECS if s.module not in ENGINE and s.module != "springgrasp.plotting.stability"
             and not s.qualname.endswith(("fit_hidden_parameters", "k_ranges_animation", "stability_animation", "solve_ratio_offsets",
                                          "design_result", "input_scan") + EXPENSIVE)]
    import matplotlib.pyplot as plt

    for spec in cheap:
        kwargs = dict(spec.kwargs)
        if spec.lazy is not None:
            kwargs.update(spec.lazy())
        spec.function()(*spec.args, **kwargs)
    plt.close("all")


def test_obsolete_keywords_are_gone():
    """No caller in the package passes the keywords the rule once had (``strings=``, ``strict=``) to it."""
    import re
    from pathlib import Path

    import springgrasp

    pattern = re.compile(r"real_array\([^)]*\b(strings|strict)=")
    hits = [str(p) for p in Path(springgrasp.__file__).parent.rglob("*.py")
            if p.name not in {"equilibrium.py", "stability.py", "design.py"} and pattern.search(p.read_text())]
    assert not hits, hits
    assert np.isfinite(real_array("x", 1.0))


def test_helpers_reject_unknown_keywords():
    """A misspelled keyword of a helper is an error, not silently ignored."""
    import springgrasp._validation as v

    for name in v.__all__:
        params = inspect.signature(getattr(v, name)).parameters.values()
        assert not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params), name
    with pytest.raises(TypeError):
        real_array("x", 1.0, postive=True)
    with pytest.raises(TypeError):
        range_arg("x", (0.0, 1.0), nonnegtive=True)

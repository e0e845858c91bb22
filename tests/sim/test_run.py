"""springgrasp.sim.run: initial states, closings in MuJoCo (a few simulations), early decision and bad
input."""
from __future__ import annotations

import math

import numpy as np
import pytest

from springgrasp import TABLE1, InvalidParameterError
from springgrasp.sim import SimParams, build_mjcf, initial_state, simulate, theta2_limits
from springgrasp.sim.analytic import equilibrium_3pt, follow
from springgrasp.sim.area import sim_label
from springgrasp.sim.area_campaign import STUDY_PARAMS
from springgrasp.sim.outcome_map import analytic_category, run_campaign, sim_category

from markers import requires_mujoco


try:
    import mujoco
except ModuleNotFoundError:  # the tests that simulate are skipped (requires_mujoco)
    mujoco = None


# a state that settles in a 3-point grasp held by static friction (K = 4.5)
T3, Q3, K3 = math.radians(79.2857142857), 0.6875, 4.5


def _model(K=2.0, **kw):
    return mujoco.MjModel.from_xml_string(build_mjcf(K=K, mu=0.5, r_obj=1.5, params=SimParams(**kw)))


@requires_mujoco
def test_initial_state_geometry_and_loop_closure():
    s = initial_state(T3, Q3 * 2.0, None, 1.5)
    assert s.feasible
    # the object centre (0, y_obj) lies r_obj from the distal line, on its inner side, at p2
    g = TABLE1
    o2 = np.array([g.L0 + g.L1 * math.cos(s.theta1), g.L1 * math.sin(s.theta1)])
    u = np.array([math.cos(s.theta1 + s.theta2), math.sin(s.theta1 + s.theta2)])
    n = np.array([-u[1], u[0]])
    c = np.array([0.0, s.y_obj])
    assert np.dot(c - o2, n) == pytest.approx(1.5)
    assert np.dot(c - o2, u) == pytest.approx(Q3 * 2.0)
    # the MuJoCo loop closes at that pose
    m = _model()
    d = mujoco.MjData(m)
    adr = lambda name: m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)]  # noqa: E731
    for side in ("R", "L"):
        d.qpos[adr(f"{side}_theta1")] = s.theta1
        d.qpos[adr(f"{side}_theta2")] = s.theta2
        d.qpos[adr(f"{side}_phi1")] = s.phi1
        d.qpos[adr(f"{side}_gamma")] = s.gamma
    mujoco.mj_kinematics(m, d)
    for side in ("R", "L"):
        a = d.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{side}_Bb")]
        b = d.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{side}_Bc")]
        assert np.linalg.norm(a - b) < 1e-9


def test_infeasible_states_are_reported():
    s = initial_state(math.radians(100), 0.4, None, 1.5)
    assert not s.feasible and s.reason
    r = simulate(math.radians(100), 0.4, None, K=2.0)
    assert r.outcome == "infeasible" and r.wall_time == 0.0


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: build_mjcf(K=-1, mu=0.5, r_obj=1.5), "K"),
        (lambda: build_mjcf(K=1, mu=-0.1, r_obj=1.5), "mu"),
        (lambda: build_mjcf(K=1, mu=0.5, r_obj=0.0), "r_obj"),
        (lambda: build_mjcf(K=1, mu=0.5, r_obj=1.5, params="fast"), "params"),
        (lambda: SimParams(timestep=0), "timestep"),
        (lambda: SimParams(object_shape="cube"), "object_shape"),
        (lambda: SimParams(substeps=0), "substeps"),
        (lambda: SimParams(timestep=0.01), "contact_timeconst"),
        (lambda: initial_state(1.0, 2.5, None, 1.5), "p2"),
        (lambda: initial_state(float("nan"), 1.0, None, 1.5), "theta2"),
        (lambda: simulate(1.0, 1.0, None, K=1.0, Ta=0.0), "Ta"),
        (lambda: simulate(1.0, 1.0, None, K=1.0, record_every=0), "record_every"),
        (lambda: follow(1.0, 1.0, K=1.0, metric="viscous"), "metric"),
        (lambda: run_campaign([], object_modes=("free",)), "K_values"),
        (lambda: run_campaign([1.0], object_modes=("floating",)), "object_modes"),
    ],
)
def test_invalid_input_names_the_parameter(call, name):
    with pytest.raises(InvalidParameterError) as exc:
        call()
    assert exc.value.parameter == name


@requires_mujoco
def test_three_point_grasp_and_halving():
    """One closing that settles in a 3-point grasp (palm + distal phalanges);
    the outcome and the final contact point do not change when the time step,
    the damping or the closing rate is halved."""
    base = simulate(T3, Q3 * 2.0, None, K=K3)
    assert base.outcome == "3-point" and base.settled
    assert base.contacts["palm"] > 0 and base.contacts["distal"] > 0 and base.contacts["proximal"] == 0
    # the settled contact point lies in the static-friction band of Eq. 17
    ep = float(equilibrium_3pt(base.theta2, K3, 1.0, 0.5))
    em = float(equilibrium_3pt(base.theta2, K3, 1.0, -0.5))
    assert min(ep, em) - 0.02 <= base.p2 <= max(ep, em) + 0.02 or ep > TABLE1.L2
    # the Coulomb variant of the analytic model predicts a distal equilibrium there
    a = follow(T3, Q3 * 2.0, K=K3, trajectory="cylinder", metric="coulomb", theta2_range=theta2_limits())
    assert analytic_category(str(a["outcome"])) == "distal"
    p = SimParams()
    for change in ({"timestep": p.timestep / 2}, {"damping": p.damping / 2}, {"ramp": p.ramp * 2}):
        r = simulate(T3, Q3 * 2.0, None, K=K3, params=p.replace(**change))
        assert r.outcome == base.outcome, change
        assert abs(r.p2 - base.p2) < 0.02 * TABLE1.L2, change
    assert len(base.history["t"]) > 5 and np.all(np.diff(base.history["t"]) > 0)


@requires_mujoco
def test_release_to_the_stop():
    """Where the spring opens the distal phalanx (F2 < 0) the analytic model
    predicts a release onto the joint stop; the simulated finger ends there."""
    t, p2 = math.radians(40.714), 0.3125 * 2.0
    a = follow(t, p2, K=1.0, theta2_range=theta2_limits())
    assert str(a["outcome"]) == "release"
    r = simulate(t, p2, None, K=1.0)
    assert sim_category(r.outcome, r.theta2, theta2_limits()) == analytic_category("release") == "limit"


try:
    import mujoco
except ModuleNotFoundError:  # the tests that simulate are skipped (requires_mujoco)
    mujoco = None


@requires_mujoco
def test_decided_run_keeps_the_outcome():
    """Ending once the outcome is decided changes neither outcome nor label (two states)."""
    lim = theta2_limits()
    for t, p, K in ((math.radians(79.29), 1.375, 4.5), (math.radians(40.7), 1.6, 1.0)):
        full = simulate(t, p, None, K=K)
        short = simulate(t, p, None, K=K, params=STUDY_PARAMS)
        assert short.outcome == full.outcome
        assert sim_label(short.outcome, short.theta2, lim) == sim_label(full.outcome, full.theta2, lim)
        assert short.sim_time <= full.sim_time

"""springgrasp.sim.model: the MJCF of the gripper and the sign of its spring (Eq. 6)."""
from __future__ import annotations

import numpy as np
import pytest

from springgrasp import TABLE1
from springgrasp.sim import SimParams, build_mjcf, simulate, spring_reference

from markers import requires_mujoco


try:
    import mujoco
except ModuleNotFoundError:  # the tests that simulate are skipped (requires_mujoco)
    mujoco = None


def _model(K=2.0, **kw):
    return mujoco.MjModel.from_xml_string(build_mjcf(K=K, mu=0.5, r_obj=1.5, params=SimParams(**kw)))


@requires_mujoco
def test_model_structure_and_spring():
    m = _model(K=2.0)
    assert (m.nq, m.nv, m.neq, m.nu) == (10, 10, 2, 2)
    j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "R_gamma")
    assert m.jnt_stiffness[j] == pytest.approx(2.0)
    assert m.qpos_spring[m.jnt_qposadr[j]] == pytest.approx(spring_reference(TABLE1)) == pytest.approx(TABLE1.gamma0)
    assert np.allclose(m.opt.gravity, 0.0)


@requires_mujoco
def test_spring_torque_sign_matches_eq6():
    """The hinge force on q = phi2 - phi1 = gamma is -K (gamma - gamma0): the
    generalised force conjugate to q2 = phi1 - phi2 is +K (gamma - gamma0) = Tk (Eq. 6)."""
    m = _model(K=3.0)
    d = mujoco.MjData(m)
    j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "R_gamma")
    d.qpos[m.jnt_qposadr[j]] = TABLE1.gamma0 + 0.1
    mujoco.mj_forward(m, d)
    assert d.qfrc_spring[m.jnt_dofadr[j]] == pytest.approx(-0.3)

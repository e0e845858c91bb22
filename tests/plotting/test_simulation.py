"""springgrasp.plotting.simulation: the simulation chapter's figures draw from stored documents and
return their artists."""
from __future__ import annotations

import math

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest

from springgrasp import TABLE1, InvalidParameterError, plotting
from springgrasp.kinematics import solve_linkage
from springgrasp.sim import simulate
from springgrasp.sim.area_campaign import STUDY_PARAMS

from markers import requires_mujoco


def _tiny_study():
    from springgrasp.sim.compare import compare_curves

    K = [1.0, 2.0, 3.0]
    sim = {"3-point": [0.0, 0.1, 0.2], "3-point_se": [0.0, 0.01, 0.01], "3-point_bound": [0.0, 0.02, 0.02],
           "4-point": [0.0, 0.0, 0.0], "4-point_se": [0.0] * 3, "4-point_bound": [0.0] * 3}
    an = {gt: {"paper": [0.3, 0.2, 0.1], "coulomb": [0.1, 0.2, 0.3]} for gt in ("3-point", "4-point")}
    cmp_ = {gt: compare_curves(K, sim[gt], an[gt]) for gt in an}
    return {"config": {"r_obj": 1.5}, "sweeps": {"main": {"mu": 0.5, "Ta": 1.0, "K": K, "sim": sim, "analytic": an,
                                                           "compare": cmp_}}}


@requires_mujoco
def test_area_figure_and_offline_animation():
    import matplotlib

    matplotlib.use("Agg")
    from springgrasp.plotting.simulation import animate_closing, plot_simulated_areas

    fig = plot_simulated_areas(_tiny_study(), "3-point")
    assert len(fig.axes) == 1
    with pytest.raises(InvalidParameterError):
        plot_simulated_areas(_tiny_study(), "3-point", "nope")
    r = simulate(math.radians(85.0), 1.7, None, K=6.0, params=STUDY_PARAMS, record_every=25)
    html = animate_closing({"history": {k: v.tolist() for k, v in r.history.items()}, "title": "t"}, frames=4)
    assert "<img" in html and "http" not in html.replace("http://www.w3.org", "")
    with pytest.raises(InvalidParameterError):
        animate_closing({"title": "no history"})


matplotlib.use("Agg")


def _kinematics_points(t1, t2, g):
    """O1, O2, the tip and the linkage's M, A, B from the phases of solve_linkage (Eq. 4), independently of
    the drawing code: B is reached from O2 along link c, A from M along link a."""
    pose = solve_linkage(t1, t2, g)
    o1 = g.L0 + 0j
    o2 = o1 + g.L1 * np.exp(1j * t1)
    tip = o2 + g.L2 * np.exp(1j * (t1 + t2))
    m = o1 + g.d * np.exp(1j * g.alpha)
    a = m + g.a * np.exp(1j * float(pose.phi1))
    b = o1 + g.L1 * np.exp(1j * float(pose.phi4)) - g.c * np.exp(1j * float(pose.phi3))
    return {k: np.array([v.real, v.imag]) for k, v in dict(O1=o1, O2=o2, tip=tip, M=m, A=a, B=b).items()}


def test_simulation_gripper_returns_its_artists():
    from springgrasp.plotting.simulation import draw_gripper

    fig, ax = plt.subplots()
    t1, t2 = 1.1, 1.3
    art = draw_gripper(ax, t1, t2, 2.2, r_obj=1.5)
    k = _kinematics_points(t1, t2, TABLE1)
    np.testing.assert_allclose(art.lines[("distal phalanx", -1.0)].get_xydata(),
                               [k["O2"] * [-1, 1], k["tip"] * [-1, 1]], rtol=0, atol=1e-12)
    assert art.obj.get_center() == (0.0, 2.2) and art.artists[0] is art.obj  # the object under the fingers
    plt.close(fig)

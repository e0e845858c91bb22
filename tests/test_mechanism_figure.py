"""The mechanism figure (Fig. 1 re-derived): every labelled part is drawn where
the kinematics puts it (link lengths, the constant angle psi, the spring angle
gamma), and bad input is reported by name."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from springgrasp import TABLE1, InvalidParameterError  # noqa: E402
from springgrasp import plotting as P  # noqa: E402
from springgrasp.kinematics import solve_linkage  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _lines(ax):
    return {ln.get_label(): ln for ln in ax.lines if not ln.get_label().startswith("_")}


def _length(line):
    x, y = line.get_data()
    return math.hypot(x[-1] - x[0], y[-1] - y[0])


def _arcs(ax):
    return {p.get_gid(): p for p in ax.patches if p.get_gid()}


def test_every_part_is_labelled():
    ax = P.plot_mechanism()
    texts = " ".join(t.get_text() for t in ax.texts)
    for label in ("$a$", "$b$", "$c$", "$d = 0$", "$L_0$", "$L_1$", "$L_2$", "$O_1$", "$O_2$", "$A$", "$B$",
                  r"$\psi$", r"$\gamma$", r"$\theta_1$", r"$\theta_2$", "$T_a$", "$T_k$"):
        assert label in texts, label
    assert {"palm", "L1", "L2", "link a", "link b", "link c", "link d"} <= set(_lines(ax))
    assert {"theta1", "theta2", "psi", "gamma"} <= set(_arcs(ax))


@pytest.mark.parametrize("th1_deg,th2_deg", [(36.87, 67.38), (20.0, 80.0), (45.0, 40.0)])
def test_drawn_links_have_the_geometry_lengths_and_close_the_loop(th1_deg, th2_deg):
    th1, th2 = math.radians(th1_deg), math.radians(th2_deg)
    ax = P.plot_mechanism(TABLE1, th1, th2)
    lines = _lines(ax)
    for name, length in (("L1", TABLE1.L1), ("L2", TABLE1.L2), ("link a", TABLE1.a), ("link b", TABLE1.b),
                         ("link c", TABLE1.c)):
        assert _length(lines[name]) == pytest.approx(length, rel=1e-9), name
    # link c ends at the distal joint O2 = end of L1: the drawn loop closes
    xc, yc = lines["link c"].get_data()
    x1, y1 = lines["L1"].get_data()
    assert (xc[-1], yc[-1]) == pytest.approx((x1[-1], y1[-1]), abs=1e-12)


@pytest.mark.parametrize("th1_deg,th2_deg", [(36.87, 67.38), (20.0, 80.0)])
def test_angle_arcs_measure_the_pose(th1_deg, th2_deg):
    th1, th2 = math.radians(th1_deg), math.radians(th2_deg)
    arcs = _arcs(P.plot_mechanism(TABLE1, th1, th2))
    span = {k: a.theta2 - a.theta1 for k, a in arcs.items()}
    assert span["theta1"] == pytest.approx(th1_deg)
    assert span["theta2"] == pytest.approx(th2_deg)
    # psi is measured from the drawn link c and phalanx L2: the constant angle of Table 1
    assert span["psi"] == pytest.approx(TABLE1.psi_deg, abs=1e-9)
    # gamma is measured from the drawn links a and b: the spring angle of the kinematics
    gamma = float(solve_linkage(th1, th2, TABLE1).gamma)
    assert span["gamma"] == pytest.approx(abs(math.degrees(gamma)), abs=1e-9)


def test_default_pose_is_the_5_point_pose():
    arcs = _arcs(P.plot_mechanism(r_obj=1.5))
    th1 = math.degrees(math.acos((1.5**2 - TABLE1.L0**2) / (1.5**2 + TABLE1.L0**2)))  # Eq. 22
    assert arcs["theta1"].theta2 - arcs["theta1"].theta1 == pytest.approx(th1)


def test_linkage_that_cannot_close_is_said_not_raised():
    g = TABLE1.replace(b=0.31, a=0.3)
    ax = P.plot_mechanism(g, 0.5, 1.0)
    assert "cannot close" in ax.get_title()
    assert "link a" not in _lines(ax) and "L2" in _lines(ax)


@pytest.mark.parametrize("kw,name", [({"theta1": float("nan")}, "theta1"), ({"theta2": "x"}, "theta2"),
                                     ({"r_obj": -1.0}, "r_obj")])
def test_bad_input_names_the_parameter(kw, name):
    with pytest.raises(InvalidParameterError, match=name):
        P.plot_mechanism(**kw)


def test_nonzero_d_draws_the_fixed_link():
    g = TABLE1.replace(d=0.2, alpha_deg=-30.0)
    ax = P.plot_mechanism(g, math.radians(30.0), math.radians(60.0))
    lines = _lines(ax)
    if "link d" in lines:
        assert _length(lines["link d"]) == pytest.approx(0.2)
    else:
        assert "cannot close" in ax.get_title()
    assert np.isfinite(_length(lines["L1"]))

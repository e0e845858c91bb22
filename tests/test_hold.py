"""springgrasp.hold: the pull-out curve and the hold force.

The virtual-work check computes the finger's potential ``U = -Ta q1 + K Delta^2 / 2`` from its own
input coordinate ``q1`` and spring deflection ``Delta`` (not from the transmission's derivatives
that the library uses) and the finger's pose from its own tangency conditions (solved numerically,
not from the library's closed forms); at mu = 0 the pull force must be ``F = 2 dU/dY``."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import springgrasp as sg
from springgrasp.errors import InvalidParameterError
from springgrasp.hold import HOLD_GRASP_TYPES, THETA2_RANGE, PullOutCurve, hold_force, pull_out_curve
from springgrasp.kinematics import solve_linkage, wrap_angle


def _numeric():
    return sg.NumericFinger(lambda t1, t2: t1 + 0.5 * t2 + 0.05 * np.sin(t1), lambda t1, t2: t2 - 0.1 * t1)


FINGERS = {
    "paper": sg.TABLE1,
    "four-bar": sg.FourBarFinger(),
    "tendon": sg.TendonFinger(0.3, 0.15),
    "numeric": _numeric(),
}


def _potential(g, t1: float, t2: float, K: float, Ta: float) -> float:
    """``U = -Ta q1 + K Delta^2 / 2`` [N m] of one finger, from its own q1 and Delta."""
    if isinstance(g, sg.TendonFinger):
        q1, D = t1 + g.r2 / g.r1 * t2, t2 - math.radians(g.theta2_rest_deg)
    elif isinstance(g, sg.FourBarFinger):
        q1, D = float(solve_linkage(t1, t2, g.linkage).phi1), t2 - math.radians(g.theta2_rest_deg)
    elif isinstance(g, sg.FingerGeometry):
        pose = solve_linkage(t1, t2, g)
        q1, D = float(pose.phi1), float(wrap_angle(pose.gamma - g.gamma0))
    else:
        q1, D = float(g.input_angle(t1, t2)), float(g.deflection(t1, t2))
    return -Ta * q1 + 0.5 * K * D * D


def _gaps(g, t1: float, t2: float, Y: float, r: float) -> tuple[float, float]:
    """Signed distances minus r of the object's centre (-L0, Y) from the proximal and the distal
    phalanx lines (the object on their inner side)."""
    C = np.array([-g.L0, Y])
    O2 = g.L1 * np.array([math.cos(t1), math.sin(t1)])
    n1 = np.array([-math.sin(t1), math.cos(t1)])
    phi = t1 + t2
    n2 = np.array([-math.sin(phi), math.cos(phi)])
    return float(C @ n1) - r, float((C - O2) @ n2) - r


def _theta1_touching(g, t2: float, Y: float, r: float, near: float) -> float:
    """theta1 at which the distal phalanx at theta2 touches the object at height Y (own root)."""
    return brentq(lambda t1: _gaps(g, t1, t2, Y, r)[1], near - 0.2, near + 0.2, xtol=1e-15, rtol=1e-15)


def _touching_both(g, Y: float, r: float, t1: float, t2: float) -> tuple[float, float]:
    """The pose at which both phalanges touch the object at height Y (own Newton iteration)."""
    x = np.array([t1, t2])
    for _ in range(50):
        res = np.array(_gaps(g, x[0], x[1], Y, r))
        J = np.empty((2, 2))
        for j in range(2):
            e = np.zeros(2)
            e[j] = 1e-7
            J[:, j] = (np.array(_gaps(g, *(x + e), Y, r)) - np.array(_gaps(g, *(x - e), Y, r))) / 2e-7
        dx = np.linalg.solve(J, -res)
        x = x + dx
        if np.max(np.abs(dx)) < 1e-15:
            break
    return float(x[0]), float(x[1])


def _virtual_work_force(g, grasp: str, t1: float, t2: float, Y: float, K: float, Ta: float, r: float,
                        h: float = 1e-5) -> float:
    """``F = 2 dU/dY`` along the constraint of the grasp at ``(theta1, theta2, Y)``."""
    U = []
    for y in (Y - h, Y + h):
        if grasp == "4-point":
            a1, a2 = _touching_both(g, y, r, t1, t2)
        else:  # one contact: theta2 stationary (envelope theorem), theta1 from the tangency
            a1, a2 = _theta1_touching(g, t2, y, r, t1), t2
        U.append(_potential(g, a1, a2, K, Ta))
    return 2.0 * (U[1] - U[0]) / (2.0 * h)


# at mu = 0: the grasps of each finger kind, from its equilibrium or from a given start
# (theta2 [rad], y_obj [L]); each curve passes through the grasps named
CASES = [
    ("tendon", "4-point", 0.1, None, ("4-point", "2-point")),
    ("tendon", "2-point", 0.1, None, ("2-point",)),
    ("four-bar", "2-point", 0.6, None, ("2-point",)),
    ("four-bar", "4-point", 0.3, (0.0, 1.5), ("4-point",)),
    ("paper", "3-point", 5.0, (1.3524809964, 1.5), ("3-point", "2-point")),
    ("paper", "2-point", 8.0, (1.2333301983, 2.2062139422), ("2-point",)),
    ("numeric", "4-point", 1.0, (0.0, 1.8), ("4-point", "2-point")),
]


def _check_virtual_work(g, curve: PullOutCurve, K: float, Ta: float, r: float, n: int = 12) -> float:
    """Largest relative difference between the curve and 2 dU/dY at n points of each grasp."""
    worst = 0.0
    s = 1.0 if curve.direction == "away" else -1.0
    for grasp in ("4-point", "2-point"):
        idx = [i for i in range(1, curve.y_obj.size - 1) if curve.grasp[i] == grasp == curve.grasp[i - 1] == curve.grasp[i + 1]]
        for i in idx[:: max(1, len(idx) // n)]:
            F = s * _virtual_work_force(g, grasp, curve.theta1[i], curve.theta2[i], curve.y_obj[i], K, Ta, r)
            scale = max(abs(F), 1e-2 * Ta / r)
            worst = max(worst, abs(curve.force[i] - F) / scale)
    return worst


@pytest.mark.parametrize("name, grasp_type, K, start, grasps", CASES)
def test_virtual_work_at_zero_friction(name, grasp_type, K, start, grasps):
    """F = 2 dU/dY (relative to |F|, or to 1 % of Ta / r_obj where F is smaller), 1e-6."""
    g = FINGERS[name]
    curve = pull_out_curve(g, grasp_type, K, Ta=1.0, mu=0.0, r_obj=1.5, start=start, follow_unstable=True)
    assert curve.feasible and curve.y_obj.size >= 8, curve.reason
    assert set(grasps) <= set(curve.grasp)
    assert _check_virtual_work(g, curve, K, 1.0, 1.5) < 1e-6


def test_virtual_work_pushed_towards_the_palm():
    g = FINGERS["tendon"]
    away = pull_out_curve(g, "2-point", 0.1, mu=0.0)
    back = pull_out_curve(g, "2-point", 0.1, mu=0.0, direction="towards")
    assert back.feasible and back.y_obj.size > 10 and back.end == "palm"
    assert math.isinf(back.hold_force)
    assert _check_virtual_work(g, back, 0.1, 1.0, 1.5) < 1e-6
    # without friction the push retraces the pull: from a state of the pull, the same forces reversed
    i = away.y_obj.size // 2
    down = pull_out_curve(g, "2-point", 0.1, mu=0.0, direction="towards", start=(away.theta2[i], away.y_obj[i]))
    j = np.arange(1, i - 1)
    assert np.allclose(down.y_obj[j], away.y_obj[i - j], atol=1e-9)
    assert np.allclose(down.force[j], -away.force[i - j], rtol=1e-7, atol=1e-9)


def _report():  # pragma: no cover - a helper for measuring
    for name, gt, K, start, _ in CASES:
        g = FINGERS[name]
        c = pull_out_curve(g, gt, K, Ta=1.0, mu=0.0, r_obj=1.5, start=start)
        print(name, gt, K, c.y_obj.size, c.changes, _check_virtual_work(g, c, K, 1.0, 1.5))


# --------------------------------------------------------------------------- invariants
def test_force_scales_with_the_motor_torque_at_fixed_k_over_ta():
    g = FINGERS["four-bar"]
    a = pull_out_curve(g, "3-point", 0.8, Ta=1.0)
    b = pull_out_curve(g, "3-point", 2.4, Ta=3.0)
    assert a.grasp == b.grasp
    assert np.allclose(b.y_obj, a.y_obj, atol=1e-12)
    assert np.allclose(b.force, 3.0 * a.force, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("name, grasp_type, K", [("four-bar", "3-point", 0.8), ("four-bar", "2-point", 0.42),
                                                 ("four-bar", "4-point", 0.42), ("tendon", "4-point", 0.2),
                                                 ("paper", "3-point", 5.0)])
def test_every_point_touches_and_keeps_friction_inside_the_cone(name, grasp_type, K):
    """Each point: the phalanges in contact touch the object; the distal friction that the
    finger's statics (springgrasp.finger_statics) need lies in the cone; the pull balances it."""
    g, mu, r = FINGERS[name], 0.5, 1.5
    c = pull_out_curve(g, grasp_type, K, mu=mu, r_obj=r)
    assert c.feasible, c.reason
    assert c.hold_force == pytest.approx(float(np.max(c.force)))
    assert c.hold_force == hold_force(g, grasp_type, K, mu=mu, r_obj=r)
    assert c.hold_force > 0
    for i in range(c.y_obj.size):
        t1, t2, y = c.theta1[i], c.theta2[i], c.y_obj[i]
        g1, g2 = _gaps(g, t1, t2, y, r)
        assert abs(g2) < 1e-9
        if c.grasp[i] == "4-point":
            assert abs(g1) < 1e-9
        elif t2 == THETA2_RANGE[0]:  # on the distal stop: the first row of (H1), slipping, the stop pushes
            st = sg.finger_statics(t1, t2, 1.0, c.p2[i], g, K=K, Ta=1.0, mu=0.0)
            phi = t1 + t2
            ok = []
            for lam in (-mu, mu):
                F2 = float(st["T1"]) / (c.p2[i] + g.L1 * (math.cos(t2) + lam * math.sin(t2)))
                F = -2 * F2 * (math.cos(phi) + lam * math.sin(phi))
                ok.append(F2 > 0 and c.p2[i] * F2 >= float(st["T2"]) and abs(F - c.force[i]) < 1e-9)
            assert any(ok)
        else:
            assert g1 > -1e-9
            st = sg.finger_statics(t1, t2, 1.0, c.p2[i], g, K=K, Ta=1.0, mu=0.0)
            F2 = float(st["T2"]) / c.p2[i]
            f2 = (float(st["T1"]) - F2 * (c.p2[i] + g.L1 * math.cos(t2))) / (g.L1 * math.sin(t2))
            assert F2 > 0 and abs(f2) <= mu * F2 * (1 + 1e-9)
            if c.grasp[i] == "2-point" and i > 1:
                phi = t1 + t2
                assert c.force[i] == pytest.approx(-2 * (F2 * math.cos(phi) + f2 * math.sin(phi)), rel=1e-9, abs=1e-12)
    if grasp_type == "3-point":
        assert c.y_obj[0] == c.y_obj[1] == r and c.force[0] == 0.0 and c.force[1] >= 0.0  # lift-off at y = r_obj
        assert c.changes[0]["from"] == "3-point" and c.changes[0]["to"] == "2-point"


def test_pushed_towards_the_palm_from_the_palm_never_lets_go():
    c = pull_out_curve(FINGERS["four-bar"], "3-point", 0.8, direction="towards")
    assert c.end == "palm" and not c.released and math.isinf(c.hold_force)


def test_no_equilibrium_is_a_result_that_says_why():
    c = pull_out_curve(sg.TABLE1, "3-point", 0.42)
    assert not c.feasible and c.end == "no equilibrium" and "equilibrium" in c.reason
    assert c.y_obj.size == 0 and math.isnan(c.hold_force)
    assert math.isnan(hold_force(sg.TABLE1, "3-point", 0.42))
    assert json.loads(json.dumps(c.to_dict()))["hold_force"] is None


def test_round_trip_through_json():
    c = pull_out_curve(FINGERS["tendon"], "4-point", 0.2)
    d = json.loads(json.dumps(c.to_dict(), allow_nan=False))
    back = PullOutCurve.from_dict(d)
    assert back.grasp == c.grasp and back.end == c.end and back.hold_force == c.hold_force
    assert np.array_equal(back.force, c.force) and np.array_equal(np.isnan(back.p1), np.isnan(c.p1))
    assert d["finger"]["type"] == "tendon"


@pytest.mark.parametrize("kw, name", [
    ({"direction": "up"}, "direction"), ({"direction": None}, "direction"),
    ({"grasp_type": "6-point"}, "grasp_type"), ({"grasp_type": 3}, "grasp_type"),
    ({"K": -1.0}, "K"), ({"K": "1"}, "K"), ({"K": math.nan}, "K"), ({"Ta": 0.0}, "Ta"),
    ({"mu": -0.1}, "mu"), ({"mu": True}, "mu"), ({"r_obj": 0.0}, "r_obj"), ({"r_obj": -1.0}, "r_obj"),
    ({"start": (1.0,)}, "start"), ({"start": "a"}, "start"), ({"step": 0.0}, "step"), ({"span": -1.0}, "span"),
    ({"geometry": "finger"}, "geometry"),
])
@pytest.mark.parametrize("fn", [pull_out_curve, hold_force])
def test_bad_input_names_the_parameter(fn, kw, name):
    args = {"geometry": FINGERS["four-bar"], "grasp_type": "3-point", "K": 0.8, "Ta": 1.0, "mu": 0.5, "r_obj": 1.5}
    args.update(kw)
    geometry, grasp_type, K, Ta, mu, r_obj = (args.pop(k) for k in ("geometry", "grasp_type", "K", "Ta", "mu", "r_obj"))
    with pytest.raises(InvalidParameterError) as err:
        fn(geometry, grasp_type, K, Ta, mu, r_obj, **args)
    assert err.value.parameter == name


def test_every_grasp_type_and_finger_gives_a_curve_or_a_reason():
    for g in FINGERS.values():
        for grasp_type in HOLD_GRASP_TYPES:
            c = pull_out_curve(g, grasp_type, 0.8, span=1.0)
            assert c.feasible or c.reason
            if c.feasible:
                assert c.end in ("tip", "open", "snap", "reach", "joint", "range") and np.all(np.isfinite(c.force))


def test_plot_draws_each_grasp_and_the_hold_force_and_updates():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from springgrasp.plotting.hold import plot_pull_out

    c = pull_out_curve(FINGERS["four-bar"], "4-point", 0.42)
    art = plot_pull_out(c)
    assert np.isfinite(art.lines["4-point"].get_ydata()).any() and np.isfinite(art.lines["2-point"].get_ydata()).any()
    assert art.hold.get_ydata()[0] == pytest.approx(c.hold_force)
    art.update(pull_out_curve(sg.TABLE1, "3-point", 0.42))
    assert "equilibrium" in art.message.get_text() and len(art.hold.get_ydata()) == 0
    plt.close("all")


@pytest.mark.parametrize("name, K", [("paper", 3.0), ("paper", 5.0), ("paper", 2.0), ("four-bar", 0.42),
                                     ("four-bar", 0.8), ("four-bar", 1.5), ("tendon", 0.42)])
def test_the_3_point_start_lies_in_the_palm_window(name, K):
    """The start of a 3-point pull is a state of springgrasp.palm.palm_grasps's window (computed
    there on its own curve), and there is none where that window is empty."""
    from springgrasp.palm import palm_grasps

    g = FINGERS[name]
    c = pull_out_curve(g, "3-point", K)
    w = palm_grasps(g, K)
    if not w.intervals:
        assert not c.feasible
        return
    assert c.feasible, c.reason
    tol = math.pi / w.theta2.size  # one cell of the window's curve
    assert any(a - tol <= c.theta2[0] <= b + tol for a, b in w.intervals)

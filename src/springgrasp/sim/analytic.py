"""The analytic prediction the simulations are compared with (Eqs. 5, 17, 18).

The 3-point analysis of the paper: with only the distal phalanx touching,
the proximal contact force ``F1`` of Eq. (5) says where the state moves --
``F1 > 0`` closes the proximal phalanx onto the object (``theta2`` and ``p2``
decrease along the contact trajectory), ``F1 < 0`` opens it and the contact
slides towards the tip -- and the equilibrium is ``F1 = 0``, i.e. ``p2 = e``
of Eq. (17).  The state follows a contact trajectory, a level curve of

    C_r(theta2, p2) = p2^2 + 2 L1 p2 cos theta2 - 2 L1 r sin theta2,

which is Eq. (18) for ``r = 0`` (the contact point fixed in space, the
paper's assumption) and the exact trajectory of a distal phalanx sliding on
a *fixed cylinder* of radius ``r`` (the distance from O1 to the cylinder's
centre is invariant).  :func:`follow` walks the trajectory in the direction
given by the sign of ``F1`` until

* ``F1`` changes sign: the state reached the equilibrium curve (``"stable"``);
* ``p2 <= 0``: the contact reaches the distal joint, the proximal phalanx
  touches (``"joint"``; the grasp leaves the 3-point type);
* ``p2 >= L2``: the contact leaves the tip (``"tip"``, ejection);
* ``theta2`` leaves the joint limits (``"limit"``);
* the distal contact force ``F2 = T2 / p2`` of Eq. (8) is not positive: the
  distal phalanx cannot press on the object and leaves it (``"release"``).
  The paper's construction does not test this; without it, states where the
  spring opens the distal phalanx (``T2 < 0``) would be followed along a
  contact that physically does not exist.

Friction: ``metric="paper"`` is Eq. (2) as printed (``G = cos theta2 + mu sin
theta2``, the friction of a closing motion); ``metric="coulomb"`` is the
book's rule (C1) (the simulation chapter), with ``"stuck"`` where static
friction holds the state.  The outcome names are the library's one vocabulary
(:data:`springgrasp.stability.MOTION_OUTCOMES`).

With ``d = 0`` (Table 1 default) nothing here depends on ``theta1``.

Why :func:`follow` has a walker of its own
------------------------------------------
It is the prediction the stored outcome-map campaign
(:mod:`springgrasp.sim.outcome_map`) was scored with: a continuous walk along
the trajectory that evaluates the printed kinematics (Eqs. 3b, 5) afresh at
every step and reports the poses where Eq. (3b) is 0/0 as ``"singular"``.
Every other motion of the library ends on the lattice of
:func:`springgrasp.stability.motion.walk` (the residual tabulated by virtual
work, regular there); moving :func:`follow` onto it would change the stored
outcomes at the lattice resolution and their singular set.
"""
from __future__ import annotations

import math

from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._docstrings import with_parameters
from .._validation import choice_arg, int_arg, range_arg, real_array, real_scalar
from ..equilibrium import _trajectory_invariant
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry
from ..kinematics import j2_entries, solve_linkage
from ..statics import _friction_lever, spring_torque

__all__ = ["equilibrium_3pt", "proximal_force_sign", "distal_force_sign", "follow", "coulomb_outcomes"]


def _trajectories() -> tuple[str, ...]:
    from ..stability.motion import TRAJECTORIES

    return TRAJECTORIES


def _terms(theta2: NDArray, K: float, Ta: float, g: FingerGeometry):
    bad = ~np.isfinite(theta2)
    th = np.where(bad, 0.0, theta2)
    if not g.spring_between_links:  # any other finger: its transmission (Eqs. T0-T3), det -> 1
        m11, m12, m21, m22, dg, ok = g._transmission(np.zeros_like(th), th)
        T1, T2 = m11 * Ta + m12 * K * dg, m21 * Ta + m22 * K * dg
        nan = np.where(bad | ~ok, np.nan, 1.0)
        return -T2 * nan, (T1 - T2) * nan, nan  # num1 = -T2 det, num2 = (T1 - T2) det (Eqs. 9-10)
    pose = solve_linkage(np.zeros_like(th), th, g, strict=False)
    X1, Y1, X2, Y2 = j2_entries(pose, g)
    Tk = spring_torque(K, pose.gamma, g)
    with np.errstate(invalid="ignore"):
        num1 = np.where(bad, np.nan, Y1 * Ta + (X1 + Y1) * Tk)
        num2 = np.where(bad, np.nan, Y2 * Ta + (X2 + Y2) * Tk)
        det = np.where(bad, np.nan, X1 * Y2 - X2 * Y1)
    return num1, num2, det


@with_parameters
def equilibrium_3pt(theta2: ArrayLike, K: float, Ta: float = 1.0, mu: float = 0.5,
                    geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Equilibrium contact point of the 3-point grasp, Eq. (17) [length]:
    :func:`springgrasp.equilibrium.eq17_3point` at ``theta1 = 0`` (with ``d = 0``
    the printed Eq. 17 does not depend on ``theta1``).  NaN where the linkage
    does not close.

    Parameters
    ----------
    <<theta2, K, Ta>>
    mu : float
        Friction coefficient; pass it negative for the opening-friction
        curve ``e(-mu)``.
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        ``e`` [length].
    """
    from ..equilibrium import _eq17_3point

    g = load_geometry(geometry)
    th = real_array("theta2", theta2)
    K, Ta, mu = _K(K), _Ta(Ta), real_scalar("mu", mu)
    if g.spring_between_links:  # the paper's finger: Eq. 17 as printed
        return _eq17_3point(np.zeros_like(th), th, K, Ta, mu, g)
    num1, num2, _ = _terms(th, K, Ta, g)  # any other finger: F1 = 0 of Eq. 8 with its transmission
    with np.errstate(divide="ignore", invalid="ignore"):
        return -g.L1 * _friction_lever(th, mu) * num1 / num2


@with_parameters
def proximal_force_sign(theta2: ArrayLike, p2: ArrayLike, K: float, Ta: float = 1.0, mu: float = 0.5,
                        geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Sign of the proximal contact force ``F1`` of Eq. (5) with ``p1 > 0``
    (+1 closes, -1 opens, 0 at the equilibrium, NaN where singular).

    Parameters
    ----------
    theta2, p2 : array_like
        Contact state [rad], [length].
    K : float
        Spring stiffness [N m / rad].
    Ta : float
        Motor torque [N m].
    mu : float or array_like
        Friction coefficient in ``G`` (negative for opening friction).
    <<geometry>>

    Returns
    -------
    ndarray
    """
    g = load_geometry(geometry)
    return _proximal_force_sign(real_array("theta2", theta2), real_array("p2", p2), _K(K), _Ta(Ta),
                                real_array("mu", mu), g)


def _proximal_force_sign(th: NDArray, p2: NDArray, K: float, Ta: float, mu: ArrayLike,
                         g: FingerGeometry) -> NDArray[np.float64]:
    """Kernel of :func:`proximal_force_sign` (trusts its input)."""
    num1, num2, det = _terms(th, K, Ta, g)
    G = _friction_lever(th, np.asarray(mu, dtype=float))  # below Eq. 5
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sign((p2 * num2 + g.L1 * G * num1) / (p2 * det))  # numerator of F1, Eq. 5 (F1 p1)


@with_parameters
def distal_force_sign(theta2: ArrayLike, K: float, Ta: float = 1.0,
                      geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Sign of the distal contact force ``F2 = T2 / p2`` (Eqs. 5, 10); it does
    not depend on ``p2`` or ``mu``.

    Parameters
    ----------
    <<theta2, K, Ta, geometry>>

    Returns
    -------
    ndarray
        +1 where the distal phalanx presses, -1 where it would pull.
    """
    g = load_geometry(geometry)
    return _distal_force_sign(real_array("theta2", theta2), _K(K), _Ta(Ta), g)


def _distal_force_sign(th: NDArray, K: float, Ta: float, g: FingerGeometry) -> NDArray[np.float64]:
    """Kernel of :func:`distal_force_sign` (trusts its input)."""
    num1, _, det = _terms(th, K, Ta, g)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sign(-num1 / det)  # Eq. 10: T2 = -[Y1 Ta + (X1 + Y1) Tk] / det


def _K(K: Any) -> float:
    return real_scalar("K", K, nonnegative=True)


def _Ta(Ta: Any) -> float:
    return real_scalar("Ta", Ta, positive=True)


def follow(
    theta2: ArrayLike,
    p2: ArrayLike,
    *,
    K: float,
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    trajectory: str = "fixed_point",
    geometry: FingerGeometry | None = None,
    theta2_range: tuple[float, float] = (0.0, math.radians(178.0)),
    metric: str = "paper",
    step: float = 2e-3,
    max_steps: int = 4000,
) -> dict[str, NDArray]:
    """Follow the self-adaptive motion from initial contact states (vectorised).

    Parameters
    ----------
    theta2, p2 : array_like
        Initial states [rad], [length] (broadcast together).
    K, Ta, mu : float
        Stiffness [N m/rad] (>= 0), motor torque [N m] (> 0), friction (>= 0).
    r_obj : float
        Object radius [L] (> 0; the cylinder of ``trajectory="cylinder"``).
    trajectory : {"fixed_point", "cylinder"}
        The contact point fixed in space (Eq. 18) or the distal phalanx
        sliding on the fixed cylinder of radius ``r_obj`` (module docstring).
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    theta2_range : (float, float)
        Joint limits of ``theta2`` [rad].
    metric : {"paper", "coulomb"}
        Sign rule of the friction (module docstring).
    step : float
        Step along the trajectory in the plane ``(theta2 [rad], p2 / L2)``.
    max_steps : int
        Give up (``"stall"``) after this many steps.

    Returns
    -------
    dict
        ``outcome`` (array of str, :data:`springgrasp.stability.MOTION_OUTCOMES`), ``theta2`` and
        ``p2`` (final state; at ``"stable"`` the equilibrium point).
    """
    g = load_geometry(geometry)
    K = _K(K)
    Ta = _Ta(Ta)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    metric = choice_arg("metric", metric, ("paper", "coulomb"))
    r = r_obj if choice_arg("trajectory", trajectory, _trajectories()) == "cylinder" else 0.0
    theta2_range = range_arg("theta2_range", theta2_range)
    step = real_scalar("step", step, positive=True)
    max_steps = int_arg("max_steps", max_steps, 1)
    th, pp = np.broadcast_arrays(real_array("theta2", theta2), real_array("p2", p2))
    th = th.ravel().copy()
    pp = pp.ravel().copy()
    L1, L2 = g.L1, g.L2
    n = th.size
    out = np.full(n, "", dtype=object)
    s_close = _proximal_force_sign(th, pp, K, Ta, mu, g)
    if metric == "paper":
        direction = s_close.copy()  # +1 close, -1 open
        mu_run = np.full(n, mu)
    else:
        s_open = _proximal_force_sign(th, pp, K, Ta, -mu, g)
        direction = np.where(s_close > 0, 1.0, np.where(s_open < 0, -1.0, 0.0))
        direction[np.isnan(s_close) | np.isnan(s_open)] = np.nan
        mu_run = np.where(direction > 0, mu, -mu)
        out[direction == 0] = "stuck"
    out[np.isnan(direction)] = "singular"
    out[(out == "") & (_distal_force_sign(th, K, Ta, g) <= 0)] = "release"
    active = out == ""
    out[active & (pp <= 0)] = "joint"
    out[active & (pp >= L2)] = "tip"
    active = out == ""
    C0 = _trajectory_invariant(th, pp, L1, r)
    for _ in range(max_steps):
        if not active.any():
            break
        i = np.flatnonzero(active)
        t, p = th[i], pp[i]
        dC_dp = 2 * p + 2 * L1 * np.cos(t)
        dC_dt = -2 * L1 * p * np.sin(t) - 2 * L1 * r * np.cos(t)
        # tangent in (theta2, p2/L2) coordinates
        vt, vq = dC_dp * L2, -dC_dt / L2
        nv = np.hypot(vt, vq)
        nv[nv == 0] = 1.0
        vt, vq = vt / nv, vq / nv
        # lambda = angle of the cylinder centre (or contact point) seen from O1 in the proximal frame
        yy = p * np.sin(t) + r * np.cos(t)
        xx = L1 + p * np.cos(t) - r * np.sin(t)
        den = xx**2 + yy**2
        dl_dt = (xx * (p * np.cos(t) - r * np.sin(t)) - yy * (-p * np.sin(t) - r * np.cos(t))) / den
        dl_dp = (xx * np.sin(t) - yy * np.cos(t)) / den
        dl = dl_dt * vt + dl_dp * vq * L2
        sgn = np.where(dl * direction[i] > 0, -1.0, 1.0)  # closing (direction +1) makes lambda decrease
        t_new = t + sgn * vt * step
        p_new = p + sgn * vq * step * L2
        # project back onto the level curve C = C0 (Newton along p2)
        for _k in range(2):
            Cn = _trajectory_invariant(t_new, p_new, L1, r) - C0[i]
            dcp = 2 * p_new + 2 * L1 * np.cos(t_new)
            ok = np.abs(dcp) > 1e-9
            p_new = np.where(ok, p_new - Cn / np.where(ok, dcp, 1.0), p_new)
        th[i], pp[i] = t_new, p_new
        sgn_now = _proximal_force_sign(t_new, np.clip(p_new, 1e-9, None), K, Ta, mu_run[i], g)
        res = np.full(i.size, "", dtype=object)
        res[p_new <= 0] = "joint"
        res[(res == "") & (p_new >= L2)] = "tip"
        res[(res == "") & ((t_new < theta2_range[0]) | (t_new > theta2_range[1]))] = "limit"
        res[(res == "") & np.isnan(sgn_now)] = "singular"
        res[(res == "") & (_distal_force_sign(t_new, K, Ta, g) <= 0)] = "release"
        res[(res == "") & (sgn_now != direction[i])] = "stable"
        out[i] = np.where(res == "", out[i], res)
        active = out == ""
    out[active] = "stall"
    shape = np.broadcast_shapes(np.shape(theta2), np.shape(p2))
    return {"outcome": out.reshape(shape).astype(str), "theta2": th.reshape(shape), "p2": pp.reshape(shape)}


@with_parameters
def coulomb_outcomes(theta2: Any, p2: Any, geometry: FingerGeometry | None, grasp_type: str, K: float, Ta: float = 1.0,
                     mu: float = 0.5, r_obj: float = 1.5, *, trajectory: str = "cylinder",
                     metric: str = "coulomb", theta2_range: Sequence[float] | None = None, tip: str = "sign",
                     n_steps: int = 1600) -> np.ndarray:
    """End of the self-adaptive motion with Coulomb friction, for the 3- or
    4-point plane (vectorised over the states): the names of the outcomes of
    :func:`springgrasp.stability.motion.coulomb_motion`, the motion of the
    Coulomb-aware metric (``stability_area(..., method="grid", metric="coulomb")``;
    the book's rules (C1)-(C3)).

    With the defaults (the plane's ``theta2`` range, the tip rule ``"sign"``,
    1600 lattice steps) the states of a 400 x 400 grid of the plane end
    exactly as in that metric (tested).

    Parameters
    ----------
    theta2, p2 : array_like
        Initial states [rad], [L].
    <<geometry, grasp_type, K, Ta, mu, r_obj>>
    trajectory : {"cylinder", "fixed_point"}
        The distal phalanx sliding on the fixed cylinder of radius ``r_obj``
        (C2), or the contact point fixed in space (Eq. 18).
    metric : {"coulomb", "paper"}
        Sign rule of the friction.
    theta2_range : (float, float), optional
        Lattice of the motion [rad]; default the plane's ``[theta_lo,
        theta_top]``; :func:`springgrasp.sim.model.theta2_limits` gives the
        simulated finger's joint limits.  States with ``theta2`` outside are ``"outside"``.
    tip : {"sign", "eject"}
        At the tip the walk ends stable if the residual has changed sign there
        (``"sign"``, the metric's rule), else, or always (``"eject"``), ``"tip"``.
    n_steps : int
        Lattice steps over ``theta2_range``.

    Returns
    -------
    ndarray of str
        One of :data:`springgrasp.stability.MOTION_OUTCOMES` per state (not ``"stall"``).
    """
    from ..stability.motion import COULOMB_GRASP_TYPES, TIP_RULES, coulomb_motion
    from ..stability.plane import PlaneSetup
    from ..stability.results import outcome_names

    grasp_type = choice_arg("grasp_type", grasp_type, COULOMB_GRASP_TYPES)
    metric = choice_arg("metric", metric, ("coulomb", "paper"))
    trajectory = choice_arg("trajectory", trajectory, _trajectories())
    tip = choice_arg("tip", tip, TIP_RULES)
    g = load_geometry(geometry)
    K = real_scalar("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    n_steps = int_arg("n_steps", n_steps, 4)
    rng = None if theta2_range is None else range_arg("theta2_range", theta2_range)
    if rng is not None and not rng[0] < rng[1]:
        raise InvalidParameterError("theta2_range", "must be two angles [rad] lo < hi")
    t0, q0 = np.broadcast_arrays(real_array("theta2", theta2), real_array("p2", p2))
    plane = PlaneSetup._trusted(g, grasp_type, mu, r_obj)
    codes = coulomb_motion(plane, t0.ravel(), q0.ravel(), K / Ta, metric=metric, trajectory=trajectory,
                           theta2_range=rng, tip=tip, n_steps=n_steps)
    return outcome_names(codes).reshape(t0.shape)

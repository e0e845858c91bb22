"""The ability to grasp over a set of objects, and the hold-weighted area ``S_hold(K)``.

Both count the closings of the palm-aware motion (:mod:`springgrasp.stability.palm_motion`: the
object free on the symmetry line, the palm present, Coulomb friction; the analytic twin of the
simulated area) from the states of the 3-point grasp-state plane, on a grid of its cells (the
paper's domain ``C >= 0`` only; a state that cannot be set up counts for nothing):

* a closing that ends at rest on the palm is a **3-point grasp**; one that lifts the object
  into the distal contacts alone, a **pinch** (2-point grasp); the others lose the object
  (at the fingertip, squeezed out, released, slid off the palm curve, on a stop);
* each grasp type holds its hold force (:func:`springgrasp.hold.hold_force`, at its
  equilibrium of least friction demand, pulled away from the palm): the grasp of a state
  is weighted by the hold force of the *type* it ends in, not of its own end state.

``S_hold(K) = H3(K) S_3(K) + H2(K) S_2(K)`` [rad N m / L], with ``S_3``, ``S_2`` the areas [rad]
(``theta2`` [rad] times ``p2 / L2``) of the states ending in each, ``H3``, ``H2`` the hold forces
[N m / L]: the area that counts pinches with their hold.  The *ability to grasp* of Kragten and
Herder (2010) is, here, the share of the starting states of an object that end in a grasp that
holds (hold force > 0), for each radius of a range of objects; the radii at which that share is
positive are the *graspable range*.  The grid, the weighting by type and the palm-aware motion are
this project's choices, not Kragten and Herder's.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validation import int_arg, range_arg, real_list, real_scalar
from .errors import InvalidParameterError
from .geometry import load_geometry
from .hold import hold_force

__all__ = ["MAP_OUTCOMES", "HoldArea", "hold_area", "GraspMap", "grasp_map", "hold_objective"]

#: The end of a closing, as the map names it.
MAP_OUTCOMES = ("3-point", "pinch", "tip", "ejected", "released", "other")
_HOLD_STEPS = 100  # pull step r_obj / 100 in the hold forces of the map and of S_hold


def _codes_to_names():
    from .stability.palm_motion import (AT_STOP, EJECTED, LIFTED, NO_LANDING, PALM_GRASP, PALM_TIP, RELEASED,
                                        SLID_OFF)

    return {PALM_GRASP: "3-point", LIFTED: "pinch", PALM_TIP: "tip", EJECTED: "ejected", RELEASED: "released",
            SLID_OFF: "other", AT_STOP: "other", NO_LANDING: "other"}


def _cells(g, mu: float, r: float, n_theta: int, n_p: int):
    """The plane, its cell centres ``(theta2, p2)`` in the domain, the cell area [rad] and the
    starting height of the object at each centre."""
    from .stability.palm_motion import start_states
    from .stability.plane import PlaneSetup

    plane = PlaneSetup._trusted(g, "3-point", mu, r)
    dt = (plane.theta_top - plane.theta_lo) / n_theta
    t = plane.theta_lo + (np.arange(n_theta) + 0.5) * dt
    p = (np.arange(n_p) + 0.5) * (g.L2 / n_p)
    T, P = np.meshgrid(t, p, indexing="ij")
    dom = P * P + 2.0 * g.L1 * P * np.cos(T) >= 0.0
    _, Y, feas = start_states(g, r, T, P)
    keep = dom & feas
    return plane, T[keep], P[keep], Y[keep], dt / n_p


def _holds(g, K: float, Ta: float, mu: float, r: float) -> tuple[float, float]:
    """Hold forces of the 3-point grasp and of the pinch [N m / L] (0 where there is none, or where
    the curve never rises above its start by more than round-off, 1e-9 Ta / r_obj)."""
    out = []
    for gt in ("3-point", "2-point"):
        h = hold_force(g, gt, K, Ta, mu, r, step=r / _HOLD_STEPS)
        out.append(h if math.isfinite(h) and h > 1e-9 * Ta / r else 0.0)
    return out[0], out[1]


def _inputs(geometry, K, Ta, mu):
    g = load_geometry(geometry)
    Ks = real_list("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    return g, Ks, Ta, mu


@dataclass(frozen=True)
class HoldArea:
    """The hold-weighted area of the 3-point plane (:func:`hold_area`).

    Attributes
    ----------
    K : ndarray
        Spring stiffnesses [N m/rad].
    S : ndarray
        Area of the states ending in a 3-point grasp on the palm [rad] (the palm-aware area on
        this grid, without refinement).
    S_pinch : ndarray
        Area of the states ending in a pinch [rad].
    hold_3, hold_pinch : ndarray
        Hold forces of the 3-point grasp and of the pinch [N m / L] (0 where there is none).
    S_hold : ndarray
        ``hold_3 S + hold_pinch S_pinch`` [rad N m / L].
    Ta, mu, r_obj : float
    """

    K: NDArray[np.float64]
    S: NDArray[np.float64]
    S_pinch: NDArray[np.float64]
    hold_3: NDArray[np.float64]
    hold_pinch: NDArray[np.float64]
    S_hold: NDArray[np.float64]
    Ta: float
    mu: float
    r_obj: float

    @property
    def K_opt(self) -> float:
        """The sampled ``K`` of the largest ``S_hold`` [N m/rad] (the first of equal ones)."""
        return float(self.K[int(np.argmax(self.S_hold))])

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable."""
        return {"K": self.K.tolist(), "S": self.S.tolist(), "S_pinch": self.S_pinch.tolist(),
                "hold_3": self.hold_3.tolist(), "hold_pinch": self.hold_pinch.tolist(),
                "S_hold": self.S_hold.tolist(), "Ta": self.Ta, "mu": self.mu, "r_obj": self.r_obj}


def hold_area(geometry, K, Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5, *, n_theta: int = 80,
              n_p: int = 40) -> HoldArea:
    """``S_hold(K)``: the area of the 3-point plane weighted by the hold force of the grasp each
    state's closing ends in (see the module docstring).

    Parameters
    ----------
    geometry : Finger or None
        Any finger; ``None`` takes :data:`springgrasp.TABLE1`.
    K : float or sequence of float
        Spring stiffnesses [N m/rad], >= 0.
    Ta : float
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient, >= 0.
    r_obj : float
        Object radius [L], > 0.
    n_theta, n_p : int
        Cells of the grid of the plane (>= 4 each).

    Returns
    -------
    HoldArea
    """
    from .stability.palm_motion import LIFTED, PALM_GRASP, palm_outcomes

    g, Ks, Ta, mu = _inputs(geometry, K, Ta, mu)
    r = real_scalar("r_obj", r_obj, positive=True)
    n_theta, n_p = int_arg("n_theta", n_theta, 4), int_arg("n_p", n_p, 4)
    plane, t, p, _, cell = _cells(g, mu, r, n_theta, n_p)
    codes = palm_outcomes(plane, t, p, Ks / Ta) if t.size else np.zeros((Ks.size, 0), np.int8)
    codes = codes.reshape(Ks.size, -1)
    S = (codes == PALM_GRASP).sum(axis=1) * cell
    S2 = (codes == LIFTED).sum(axis=1) * cell
    H = np.array([_holds(g, float(k), Ta, mu, r) for k in Ks]).reshape(-1, 2)
    return HoldArea(Ks, S, S2, H[:, 0], H[:, 1], H[:, 0] * S + H[:, 1] * S2, Ta, mu, r)


@dataclass(frozen=True)
class GraspMap:
    """The ability to grasp of a finger over a range of objects (:func:`grasp_map`).

    Attributes
    ----------
    radii : ndarray (n_r,)
        Object radii [L].
    K, Ta, mu : float
        Spring stiffness [N m/rad], motor torque [N m], friction coefficient.
    share : dict of str to ndarray (n_r,)
        Per outcome of :data:`MAP_OUTCOMES`, the share of the starting states of each radius
        that end in it [1] (NaN where an object of that radius has no starting state).
    hold : dict of str to ndarray (n_r,)
        Hold force of the ``"3-point"`` grasp and of the ``"pinch"`` at each radius [N m / L]
        (0 where there is none).
    n_starts : ndarray of int (n_r,)
        Starting states of each radius (cells of the plane that can be set up).
    y_start : list of ndarray
        Per radius, the starting height of the object's centre above the palm at each state [L].
    outcome : list of ndarray of str
        Per radius, the outcome of each state.
    finger : dict
    """

    radii: NDArray[np.float64]
    K: float
    Ta: float
    mu: float
    share: dict
    hold: dict
    n_starts: NDArray[np.int64]
    y_start: list = field(repr=False)
    outcome: list = field(repr=False)
    finger: dict = field(default_factory=dict)

    @property
    def grasped(self) -> NDArray[np.float64]:
        """Share of the starts of each radius that end in a grasp that holds (hold force > 0) [1]."""
        out = np.zeros(self.radii.size)
        for name in ("3-point", "pinch"):
            out = out + np.where(self.hold[name] > 0, np.nan_to_num(self.share[name]), 0.0)
        return np.where(self.n_starts > 0, out, np.nan)

    @property
    def graspable(self) -> tuple[float, float] | None:
        """The smallest and the largest sampled radius with a positive :attr:`grasped` share [L]
        (None if there is none; the radii between need not all be graspable)."""
        ok = np.flatnonzero(np.nan_to_num(self.grasped) > 0)
        return None if ok.size == 0 else (float(self.radii[ok[0]]), float(self.radii[ok[-1]]))

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable (without the per-state arrays)."""
        def lst(a):
            return [None if not math.isfinite(v) else float(v) for v in np.asarray(a, dtype=float)]
        return {"finger": dict(self.finger), "K": self.K, "Ta": self.Ta, "mu": self.mu, "radii": lst(self.radii),
                "n_starts": [int(n) for n in self.n_starts], "share": {k: lst(v) for k, v in self.share.items()},
                "hold": {k: lst(v) for k, v in self.hold.items()}, "grasped": lst(self.grasped),
                "graspable": None if self.graspable is None else list(self.graspable)}

    def text(self) -> str:
        """A fixed-format table: per radius the shares of the grasps, their hold forces and the
        share grasped."""
        head = f"{'r_obj':>6} {'starts':>6} {'3-point':>8} {'hold':>7} {'pinch':>7} {'hold':>7} {'grasped':>8}"
        rows = [head]
        for i, r in enumerate(self.radii):
            s3, s2, g_ = self.share["3-point"][i], self.share["pinch"][i], self.grasped[i]
            rows.append(f"{r:6.3f} {int(self.n_starts[i]):6d} {s3:8.3f} {self.hold['3-point'][i]:7.3f} "
                        f"{s2:7.3f} {self.hold['pinch'][i]:7.3f} {g_:8.3f}")
        gr = self.graspable
        rows.append("graspable radii: " + ("none" if gr is None else f"{gr[0]:.3f} to {gr[1]:.3f} L (sampled)"))
        return "\n".join(rows)


def grasp_map(geometry, K: float, Ta: float = 1.0, mu: float = 0.5, r_range=(1.0, 2.0), *, n_r: int = 11,
              n_theta: int = 40, n_p: int = 20) -> GraspMap:
    """The ability to grasp over a range of objects: for each radius, the share of the starting
    states of the 3-point plane ending in each outcome, and the hold forces of the grasps (see the
    module docstring).

    Parameters
    ----------
    geometry : Finger or None
        Any finger; ``None`` takes :data:`springgrasp.TABLE1`.
    K : float
        Spring stiffness [N m/rad], >= 0.
    Ta : float
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient, >= 0.
    r_range : (float, float)
        Smallest and largest object radius [L], 0 < r_min <= r_max.
    n_r : int
        Radii, equally spaced (>= 1; 1 takes r_min).
    n_theta, n_p : int
        Cells of the grid of each plane (>= 4 each).

    Returns
    -------
    GraspMap

    Raises
    ------
    InvalidParameterError
        On invalid input, naming the parameter (an empty or negative radius range included).
    """
    from .stability.palm_motion import palm_outcomes

    g = load_geometry(geometry)
    K = real_scalar("K", K, nonnegative=True)
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu, nonnegative=True)
    lo, hi = range_arg("r_range", r_range, positive=True)
    n_r = int_arg("n_r", n_r, 1)
    if n_r > 1 and not hi > lo:
        raise InvalidParameterError("r_range", f"must be an interval r_min < r_max for n_r > 1, got {lo:g}, {hi:g}")
    n_theta, n_p = int_arg("n_theta", n_theta, 4), int_arg("n_p", n_p, 4)
    radii = np.linspace(lo, hi, n_r) if n_r > 1 else np.array([lo])
    names = _codes_to_names()
    share = {o: np.full(n_r, np.nan) for o in MAP_OUTCOMES}
    hold = {"3-point": np.zeros(n_r), "pinch": np.zeros(n_r)}
    n_starts = np.zeros(n_r, dtype=np.int64)
    ys, outs = [], []
    for i, r in enumerate(radii):
        try:
            plane, t, p, Y, _ = _cells(g, mu, float(r), n_theta, n_p)
        except InvalidParameterError:  # no plane for this object (the domain is empty)
            t = np.zeros(0)
        if t.size:
            codes = palm_outcomes(plane, t, p, K / Ta)
            out = np.array([names.get(int(c), "other") for c in codes], dtype=object)
        else:
            Y, out = np.zeros(0), np.zeros(0, dtype=object)
        n_starts[i] = t.size
        for o in MAP_OUTCOMES:
            share[o][i] = float(np.mean(out == o)) if t.size else math.nan
        hold["3-point"][i], hold["pinch"][i] = _holds(g, K, Ta, mu, float(r))
        ys.append(np.asarray(Y, float))
        outs.append(out)
    finger = g.to_dict() if hasattr(g, "to_dict") else {"type": g.kind}
    return GraspMap(radii, K, Ta, mu, share, hold, n_starts, ys, outs, finger)


def hold_objective(d, n_k: int = 21):
    """A design (:class:`springgrasp.design.Design`) with its 3-point grasp type designed for
    ``S_hold`` instead of its area: ``S_hold(K)`` (:func:`hold_area`) sampled at ``n_k`` points of
    the searched range ``K_search``, ``K_opt`` the first largest, ``S_max`` its value
    [rad N m / L] (``K``, ``S`` the sampled curve); ``K_peak``, ``S_peak`` NaN (no wide sweep).
    The other grasp types and ``best_grasp_type`` stay those of the area.

    Parameters
    ----------
    d : springgrasp.design.Design
    n_k : int
        Samples of ``S_hold`` over the range (>= 2).

    Returns
    -------
    springgrasp.design.Design
    """
    import dataclasses

    n_k = int_arg("n_k", n_k, 2)
    gtd = d.grasp_types.get("3-point")
    if gtd is None or not gtd.feasible:
        return d
    lo, hi = gtd.K_search
    Ks = np.linspace(lo, hi, n_k) if hi > lo else np.array([lo])
    h = hold_area(d.geometry, Ks, d.Ta, d.mu, d.r_obj)
    i = int(np.argmax(h.S_hold))
    step = (hi - lo) / (n_k - 1) if hi > lo else math.nan
    note = ("objective hold: K_opt maximises S_hold = H3 S_3 + H2 S_2 [rad N m / L] over "
            f"{Ks.size} samples of the range (springgrasp.grasp_map.hold_area)")
    new = dataclasses.replace(gtd, K_opt=float(Ks[i]), S_max=float(h.S_hold[i]), K=Ks, S=h.S_hold, resolution=step,
                              K_peak=math.nan, S_peak=math.nan, note=(gtd.note + "; " if gtd.note else "") + note,
                              K_opt_step=step)
    return dataclasses.replace(d, grasp_types={**d.grasp_types, "3-point": new})

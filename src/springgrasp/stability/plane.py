"""The grasp-state plane of one grasp type: its domain D and the tabulated
residual of the equilibrium on it (shared by both methods).

A grasp state is ``(theta2, p2)``: distal joint angle [rad] and distal contact
position [L].  The admissible domain is::

    D = { theta_lo <= theta2 <= theta_top,  0 <= p2 <= L2,  C >= 0 }

with the Eq. (18) invariant ``C = p2^2 + 2 L1 p2 cos theta2``.  The joint
limits are ``theta_lo = 0`` (no hyperextension) and ``theta_hi = pi``
(folded), narrowed to the longest interval on which the linkage closes and
the transmission is regular; ``theta_top = min(theta_hi, arccos(-L2 / (2
L1)))`` is the largest ``theta2`` in D.

The residual ``Q = A p2 - B`` with ``A = A0 + A1 K / Ta`` and ``B = B0 + B1 K /
Ta`` (:func:`springgrasp.equilibrium.residual_coefficients`) is tabulated once
per plane on ``n_table`` points of ``[theta_lo, theta_top]`` (method a) and,
on demand, on the lattice of the motion (method b).  Nothing here depends on
``K``.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import int_arg, real_array, real_scalar
from ..equilibrium import (
    EQUILIBRIUM_GRASP_TYPES,
    MAX_MU,
    ResidualCoefficients,
    Theta1Rule,
    _grasp_type,
    _residual_coefficients,
    _theta1_rule,
    _traj,
)
from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry

__all__ = ["PlaneSetup", "trajectory_ends", "STABILITY_GRASP_TYPES"]

#: Grasp types with a stability region (those with an equilibrium curve).
STABILITY_GRASP_TYPES = EQUILIBRIUM_GRASP_TYPES


class PlaneSetup:
    """The set-up of the grasp-state plane of one grasp type for one finger,
    friction and object, shared by both area methods.

    Everything that does not depend on ``K / Ta`` is computed once here: the
    domain D, the joint limits and the tabulated equilibrium residual.  The
    two methods (:mod:`springgrasp.stability.boundary`,
    :mod:`springgrasp.stability.motion`) take a plane and evaluate the region
    for any number of stiffnesses; :class:`springgrasp.stability.GraspPlane`
    is this set-up with both methods attached.

    Parameters
    ----------
    geometry : FingerGeometry or None
        ``None`` takes :data:`springgrasp.TABLE1`.
    grasp_type : {"3-point", "4-point", "5-point"}
    mu : float
        Friction coefficient [dimensionless], any sign (see
        :func:`springgrasp.statics.friction_lever`), ``|mu| <= 100``.
    r_obj : float
        Object radius [L], > 0 (enters through ``theta1``).
    theta1_rule : see :func:`springgrasp.equilibrium.grasp_theta1`
    n_table : int
        Points of the ``theta2`` table used by method (a) (default 1025; the
        area changes by < 1e-6 rad from 1025 to 8193 points for Table 1).
    theta2_limits : (float, float)
        Joint limits of ``theta2`` [rad] (default ``(0, pi)``).
    """

    def __init__(
        self,
        geometry: FingerGeometry | None = None,
        grasp_type: str = "3-point",
        mu: float = 0.5,
        r_obj: float = 1.5,
        *,
        theta1_rule: Theta1Rule = None,
        n_table: int = 1025,
        theta2_limits: tuple[float, float] = (0.0, np.pi),
    ) -> None:
        g = load_geometry(geometry)
        grasp_type = _grasp_type(grasp_type)
        mu = real_scalar("mu", mu)
        if not abs(mu) <= MAX_MU:
            raise InvalidParameterError("mu", f"must satisfy |mu| <= {MAX_MU:g}")
        r_obj = real_scalar("r_obj", r_obj, positive=True)
        rule = _theta1_rule(theta1_rule)
        n_table = int_arg("n_table", n_table, 17)
        lim = real_array("theta2_limits", theta2_limits)
        if lim.shape != (2,) or not (lim[0] < lim[1]):
            raise InvalidParameterError("theta2_limits", "must be two angles [rad] lo < hi")
        self._setup(g, grasp_type, mu, r_obj, rule, n_table, (float(lim[0]), float(lim[1])))

    @classmethod
    def _trusted(cls, g: FingerGeometry, grasp_type: str, mu: float, r_obj: float, theta1_rule: Theta1Rule = None,
                 n_table: int = 1025, theta2_limits: tuple[float, float] = (0.0, np.pi)) -> "PlaneSetup":
        """A plane from validated input (private kernels call this)."""
        self = cls.__new__(cls)
        self._setup(g, grasp_type, mu, r_obj, theta1_rule, n_table, theta2_limits)
        return self

    def _setup(self, g: FingerGeometry, grasp_type: str, mu: float, r_obj: float, theta1_rule: Theta1Rule,
               n_table: int, lim: tuple[float, float]) -> None:
        self.grasp_type = grasp_type
        self.geometry = g
        self.mu = float(mu)
        self.r_obj = float(r_obj)
        self.theta1_rule = theta1_rule
        self.L1, self.L2 = g.L1, g.L2
        theta_end = float(np.arccos(-g.L2 / (2.0 * g.L1))) if g.L2 < 2.0 * g.L1 else np.pi
        # joint limits narrowed to the longest run where the linkage closes
        probe = np.linspace(lim[0], lim[1], int(min(4097, max(513, 2 * n_table))))
        co = self.coefficients(probe)
        good = co.ok & np.isfinite(co.A0) & np.isfinite(co.A1) & np.isfinite(co.B0) & np.isfinite(co.B1)
        if not good.any():
            raise InvalidParameterError("geometry", "the linkage cannot close anywhere in the theta2 range of the grasp-state plane")
        i0, i1 = _longest_run(good)
        self.theta_lo = float(probe[i0])
        self.theta_hi = float(probe[i1])
        self.theta_top = min(self.theta_hi, theta_end)
        if not self.theta_top > self.theta_lo:
            raise InvalidParameterError("geometry", "the grasp-state domain is empty (no theta2 with 0 <= p2 <= L2 and C >= 0 where the linkage closes)")
        self.C_max = g.L2**2 + 2.0 * g.L1 * g.L2 * np.cos(self.theta_lo)
        self.table = self.coefficients(np.linspace(self.theta_lo, self.theta_top, n_table))
        self._lattices: dict[int, ResidualCoefficients] = {}

    # ------------------------------------------------------------------ set-up helpers
    def coefficients(self, theta2: NDArray[np.float64]) -> ResidualCoefficients:
        """The K-independent residual coefficients of this plane at ``theta2`` [rad]
        (trusted input: a float array)."""
        return _residual_coefficients(theta2, self.grasp_type, self.geometry, self.mu, self.r_obj, self.theta1_rule)

    def lattice(self, n_steps: int) -> ResidualCoefficients:
        """The residual tabulated on ``n_steps + 1`` equidistant ``theta2`` of the
        domain (the lattice of the motion, method b; cached)."""
        if n_steps not in self._lattices:
            self._lattices[n_steps] = self.coefficients(np.linspace(self.theta_lo, self.theta_top, n_steps + 1))
        return self._lattices[n_steps]

    def domain_area(self) -> float:
        """Area of D in the plane ``(theta2, p2 / L2)`` [rad]."""
        t = np.linspace(self.theta_lo, self.theta_top, 20001)
        low = np.maximum(0.0, -2.0 * self.L1 * np.cos(t))
        return float(np.trapezoid(self.L2 - np.minimum(low, self.L2), t) / self.L2)

    def grid(self, n_theta: int = 400, n_p: int | None = None) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        """Cell centres ``(theta2, p2)`` of an ``n_theta x n_p`` grid over
        ``[theta_lo, theta_top] x [0, L2]`` and the cell area in the plane
        ``(theta2, p2 / L2)`` [rad].

        Parameters
        ----------
        n_theta, n_p : int
            Cells in ``theta2`` and ``p2`` (``n_p`` defaults to ``n_theta``).
        """
        n_theta = int_arg("n_theta", n_theta, 2)
        n_p = n_theta if n_p is None else int_arg("n_p", n_p, 2)
        return self._grid(n_theta, n_p)

    def _grid(self, n_theta: int, n_p: int) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        ht = (self.theta_top - self.theta_lo) / n_theta
        hp = self.L2 / n_p
        tc = self.theta_lo + (np.arange(n_theta) + 0.5) * ht
        pc = (np.arange(n_p) + 0.5) * hp
        T, P = np.meshgrid(tc, pc, indexing="ij")
        return T, P, ht * hp / self.L2

    def in_domain(self, t: NDArray[np.float64], p: NDArray[np.float64], C: NDArray[np.float64],
                  tol: float = 0.0) -> NDArray[np.bool_]:
        """States of D (``C >= -tol``) [trusted float arrays]."""
        return (t >= self.theta_lo) & (t <= self.theta_top) & (p >= 0) & (p <= self.L2) & (C >= -tol)


def trajectory_ends(plane: PlaneSetup, C: NDArray[np.float64]):
    """Left and right ends of the trajectories ``C > 0`` inside D and their ``p2``:
    ``(thL, pL, thR, pR, tip)`` (``tip``: the right end is at ``p2 = L2``).

    Parameters
    ----------
    plane : PlaneSetup
        The grasp-state plane.
    C : ndarray of float
        Invariants of the motion (Eq. 18) [L^2], positive.

    Returns
    -------
    tuple of ndarray
        ``theta2`` [rad] and ``p2`` [L] of the left and right ends, and ``tip``.
    """
    L1, L2 = plane.L1, plane.L2
    thL = np.full_like(C, plane.theta_lo)
    pL = _traj(L1 * np.cos(thL), C)
    cosR = (C - L2 * L2) / (2.0 * L1 * L2)
    thR_tip = np.where(cosR >= -1.0, np.arccos(np.clip(cosR, -1.0, 1.0)), np.pi)
    tip = thR_tip <= plane.theta_top
    thR = np.where(tip, thR_tip, plane.theta_top)
    pR = np.where(tip, L2, _traj(L1 * np.cos(thR), C))
    return thL, pL, thR, pR, tip


def _longest_run(mask: NDArray[np.bool_]) -> tuple[int, int]:
    m = np.concatenate([[False], np.asarray(mask, bool), [False]])
    d = np.diff(m.astype(np.int8))
    starts = np.flatnonzero(d == 1)
    ends = np.flatnonzero(d == -1) - 1
    if starts.size == 0:
        return 0, -1
    j = int(np.argmax(ends - starts))  # first of the longest runs
    return int(starts[j]), int(ends[j])

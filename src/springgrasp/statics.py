"""Statics of the finger: Jacobians J0-J3 (Eqs. 2-3), contact forces (Eqs. 1, 5, 8),
joint torques T1, T2 (Eqs. 9-10), torque ratio R (Eq. 7), spring torque (Eq. 6)
and the stiffness K that realises a given R at a pose (Eq. 11).

Sign conventions: ``f = [F1, F2]`` are the normal forces the phalanges exert
on the object (positive = pressing); the friction force on the object at the
distal contact points towards the tip of the distal phalanx, which is what
gives ``G = cos theta2 + mu sin theta2`` in J0 (Eq. 2).  ``t = [Ta, Tk]`` are
the generalised forces conjugate to the inputs ``q1 = phi1`` and ``q2 = phi1 -
phi2`` of J3 (Eq. 3c), and ``t = J3^T J2^T J1^T J0^T f`` (Eq. 1) is the
principle of virtual work.

Units: ``p1, p2, L1`` [L]; angles [rad]; ``Ta, Tk, T1, T2`` [N m]; ``K`` [N m/rad]; contact
forces ``F1, F2`` [N m / L] (N when L is the metre); ``R, G, C_F1, C_F2`` [1].
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import real_array
from .geometry import FingerGeometry, load_geometry
from .kinematics import _j2_entries, _solve_linkage, wrap_angle

__all__ = [
    "J1",
    "J3",
    "j0_matrix",
    "friction_lever",
    "c_f1",
    "c_f2",
    "spring_torque",
    "joint_torques",
    "torque_ratio",
    "contact_forces",
    "contact_forces_chain",
    "stiffness_for_ratio",
    "stiffness_for_transmission",
    "finger_statics",
]

#: J1 of Eq. (3a): ``(d phi4, d phi3) -> (d theta1, d theta2)``.
J1 = np.array([[1.0, 0.0], [-1.0, 1.0]])
#: J3 of Eq. (3c): ``(d q1, d q2) -> (d phi1, d phi2)`` with ``q1 = phi1``, ``q2 = phi1 - phi2``.
J3 = np.array([[1.0, 0.0], [1.0, -1.0]])


def _friction_lever(theta2: NDArray[np.float64], mu: NDArray[np.float64] | float) -> NDArray[np.float64]:
    """Kernel of :func:`friction_lever`: trusts its input (any sign of ``mu``)."""
    return _friction_lever_cs(np.cos(theta2), np.sin(theta2), mu)


def _friction_lever_cs(cos_theta2, sin_theta2, mu):
    """``G = cos theta2 + mu sin theta2`` (below Eq. 5) from ``cos theta2`` and ``sin theta2``
    (the closed forms of some poses give those, not the angle); trusts its input."""
    return cos_theta2 + mu * sin_theta2  # G, below Eq. 5


def _c_f1(theta1: NDArray[np.float64], mu: NDArray[np.float64] | float) -> NDArray[np.float64]:
    """Kernel of :func:`c_f1`: trusts its input."""
    return np.cos(theta1) + mu * np.sin(theta1)  # Eq. 13


def _c_f2(theta1: NDArray[np.float64], theta2: NDArray[np.float64], mu: NDArray[np.float64] | float) -> NDArray[np.float64]:
    """Kernel of :func:`c_f2`: trusts its input."""
    th12 = theta1 + theta2
    return np.cos(th12) - mu * np.sin(th12)  # Eq. 14


def friction_lever(theta2: ArrayLike, mu: ArrayLike) -> NDArray[np.float64]:
    """Friction lever ``G = cos theta2 + mu sin theta2`` (below Eq. 5) [dimensionless].

    Parameters
    ----------
    theta2 : array_like
        Distal joint angle [rad].
    mu : array_like
        Friction coefficient [dimensionless], any sign: the sign is the direction
        of the friction on the object (``mu > 0``: towards the tip, as in the
        closing motion; the paper's Figs. 10 and 13 use ``mu = +-0.2, +-0.5``).

    Returns
    -------
    ndarray
        Lever ``G`` of the distal force about O1 per unit ``L1`` [dimensionless].
    """
    return _friction_lever(real_array("theta2", theta2), real_array("mu", mu))


def c_f1(theta1: ArrayLike, mu: ArrayLike) -> NDArray[np.float64]:
    """``C_F1 = cos theta1 + mu sin theta1`` (Eq. 13) [dimensionless].

    Parameters
    ----------
    theta1 : array_like
        Proximal phalanx angle from the palm [rad].
    mu : array_like
        Friction coefficient [dimensionless], any sign: the sign is the direction
        of the friction on the object (``mu > 0``: towards the tip, as in the
        closing motion; the paper's Figs. 10 and 13 use ``mu = +-0.2, +-0.5``).

    Returns
    -------
    ndarray
        Projection factor of ``F1`` on the symmetry axis (Eq. 12) [dimensionless].
    """
    return _c_f1(real_array("theta1", theta1), real_array("mu", mu))


def c_f2(theta1: ArrayLike, theta2: ArrayLike, mu: ArrayLike) -> NDArray[np.float64]:
    """``C_F2 = cos(theta1 + theta2) - mu sin(theta1 + theta2)`` (Eq. 14) [dimensionless].

    Parameters
    ----------
    theta1, theta2 : array_like
        Proximal phalanx angle from the palm and distal joint angle [rad].
    mu : array_like
        Friction coefficient [dimensionless], any sign: the sign is the direction
        of the friction on the object (``mu > 0``: towards the tip, as in the
        closing motion; the paper's Figs. 10 and 13 use ``mu = +-0.2, +-0.5``).

    Returns
    -------
    ndarray
        Projection factor of ``F2`` on the symmetry axis (Eq. 12) [dimensionless].
    """
    return _c_f2(real_array("theta1", theta1), real_array("theta2", theta2), real_array("mu", mu))


def j0_matrix(p1: ArrayLike, p2: ArrayLike, theta2: ArrayLike, mu: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Grasp Jacobian J0 of Eq. (2), shape ``broadcast + (2, 2)`` [L].

    ``J0 = [[p1, 0], [p2 + L1 G, p2]]`` so that the joint torques are
    ``[T1, T2] = J0^T f``.

    Parameters
    ----------
    p1, p2 : array_like
        Contact locations on the proximal and distal phalanx [L].
    theta2 : array_like
        Distal joint angle [rad].
    mu : array_like
        Static friction coefficient [dimensionless], >= 0.
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        J0 (Eq. 2) [L], shape ``broadcast + (2, 2)``.
    """
    g = load_geometry(geometry)
    return _j0_matrix(real_array("p1", p1), real_array("p2", p2), real_array("theta2", theta2),
                      real_array("mu", mu, nonnegative=True), g)


def _j0_matrix(p1, p2, theta2, mu, g: FingerGeometry) -> NDArray[np.float64]:
    """Kernel of :func:`j0_matrix`: trusts its input."""
    p1, p2, G = np.broadcast_arrays(p1, p2, _friction_lever(theta2, mu))
    zero = np.zeros_like(p1)
    return np.stack([np.stack([p1, zero], -1), np.stack([p2 + g.L1 * G, p2], -1)], -2)  # Eq. 2


def spring_torque(K: ArrayLike, gamma: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Spring torque ``T_k = K (gamma - gamma0)`` (Eq. 6) [N m].

    Parameters
    ----------
    K : array_like
        Spring stiffness [N m / rad].
    gamma : array_like
        Spring angle [rad]; ``gamma - gamma0`` is wrapped to ``(-pi, pi]``.
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        Spring torque ``T_k`` (Eq. 6) [N m].
    """
    g = load_geometry(geometry)
    return _spring_torque(*_reals(K=K, gamma=gamma), g)


def _spring_torque(K, gamma, g: FingerGeometry) -> NDArray[np.float64]:
    """Kernel of :func:`spring_torque`: trusts its input."""
    return K * wrap_angle(gamma - g.gamma0)  # Eq. 6


def joint_torques(
    Ta: ArrayLike, Tk: ArrayLike, X1: ArrayLike, Y1: ArrayLike, X2: ArrayLike, Y2: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Equivalent joint torques ``T1`` (proximal) and ``T2`` (distal), Eqs. (9)-(10) [N m].

    ``T1 = [(Y2 - Y1) Ta + (X2 + Y2 - X1 - Y1) Tk] / (X1 Y2 - X2 Y1)`` and
    ``T2 = -[Y1 Ta + (X1 + Y1) Tk] / (X1 Y2 - X2 Y1)``.  Evaluated with the
    entries of Eq. (3b) they lose accuracy at the pole of J2 where link c is
    parallel to the proximal phalanx (see :func:`springgrasp.kinematics.j2_entries`).

    Parameters
    ----------
    Ta, Tk : array_like
        Motor torque and spring torque (Eq. 6) [N m].
    X1, Y1, X2, Y2 : array_like
        Entries of J2 (Eq. 3b) [dimensionless], e.g. from :func:`springgrasp.kinematics.j2_entries`.

    Returns
    -------
    T1, T2 : ndarray
        Proximal and distal joint torques (Eqs. 9-10) [N m]; infinite or NaN where J2 is singular.
    """
    return _joint_torques(*_reals(Ta=Ta, Tk=Tk, X1=X1, Y1=Y1, X2=X2, Y2=Y2))


#: Quantities the library computes that are NaN or infinite by definition at some poses
#: (linkage not closing, pole of J2): the type rule applies, NaN and infinities pass.
POSE_QUANTITIES = frozenset({"gamma", "X1", "Y1", "X2", "Y2", "J2", "T1", "T2", "m11", "m12", "m21", "m22", "dgamma"})


def _reals(**values: ArrayLike) -> list[NDArray[np.float64]]:
    """Each keyword's value through :func:`~springgrasp._validation.real_array`, in order
    (NaN and infinities allowed for :data:`POSE_QUANTITIES` only)."""
    return [real_array(name, v, finite=name not in POSE_QUANTITIES) for name, v in values.items()]


def _joint_torques(Ta, Tk, X1, Y1, X2, Y2) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Kernel of :func:`joint_torques`: trusts its input."""
    det = X1 * Y2 - X2 * Y1
    with np.errstate(divide="ignore", invalid="ignore"):
        T1 = ((Y2 - Y1) * Ta + (X2 + Y2 - X1 - Y1) * Tk) / det  # Eq. 9
        T2 = -(Y1 * Ta + (X1 + Y1) * Tk) / det  # Eq. 10
    return T1, T2


def torque_ratio(T1: ArrayLike, T2: ArrayLike) -> NDArray[np.float64]:
    """``R = T2 / T1`` (Eq. 7) [dimensionless].

    Parameters
    ----------
    T1, T2 : array_like
        Proximal and distal joint torques (Eqs. 9-10) [N m].

    Returns
    -------
    ndarray
        Torque ratio ``R`` (Eq. 7) [dimensionless]; infinite or NaN where ``T1 = 0``.
    """
    return _torque_ratio(*_reals(T1=T1, T2=T2))


def _torque_ratio(T1, T2) -> NDArray[np.float64]:
    """Kernel of :func:`torque_ratio`: trusts its input."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return T2 / T1  # Eq. 7


def contact_forces(
    Ta: ArrayLike,
    Tk: ArrayLike,
    p1: ArrayLike,
    p2: ArrayLike,
    theta2: ArrayLike,
    mu: ArrayLike,
    X1: ArrayLike,
    Y1: ArrayLike,
    X2: ArrayLike,
    Y2: ArrayLike,
    geometry: FingerGeometry | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Contact forces ``F1`` (proximal) and ``F2`` (distal) in closed form, Eq. (5) [N m / L].

    Parameters
    ----------
    Ta, Tk : array_like
        Motor torque and spring torque [N m].
    p1, p2 : array_like
        Contact locations on the proximal and distal phalanx [L].
    theta2 : array_like
        Distal joint angle [rad].
    mu : array_like
        Static friction coefficient [dimensionless].
    X1, Y1, X2, Y2 : array_like
        Entries of J2 (Eq. 3b) [dimensionless].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    F1, F2 : ndarray
        Normal contact forces on the proximal and distal phalanx (Eq. 5) [N m / L].
    """
    g = load_geometry(geometry)
    Ta, Tk, p1, p2, theta2 = _reals(Ta=Ta, Tk=Tk, p1=p1, p2=p2, theta2=theta2)
    return _contact_forces(Ta, Tk, p1, p2, theta2, real_array("mu", mu, nonnegative=True),
                           *_reals(X1=X1, Y1=Y1, X2=X2, Y2=Y2), g)


def _contact_forces(Ta, Tk, p1, p2, theta2, mu, X1, Y1, X2, Y2, g: FingerGeometry):
    """Kernel of :func:`contact_forces`: trusts its input."""
    G = _friction_lever(theta2, mu)
    det = X1 * Y2 - X2 * Y1
    with np.errstate(divide="ignore", invalid="ignore"):
        F1 = ((p2 * Y2 + g.L1 * Y1 * G) * Ta + (p2 * (X2 + Y2) + g.L1 * (X1 + Y1) * G) * Tk) / (p1 * p2 * det)  # Eq. 5
        F2 = -(Y1 * Ta + (X1 + Y1) * Tk) / (p2 * det)  # Eq. 5
    return F1, F2


def contact_forces_chain(
    Ta: ArrayLike,
    Tk: ArrayLike,
    p1: ArrayLike,
    p2: ArrayLike,
    theta2: ArrayLike,
    mu: ArrayLike,
    J2: ArrayLike,
    geometry: FingerGeometry | None = None,
) -> NDArray[np.float64]:
    """Contact forces by the matrix chain of Eq. (1):
    ``f = J0^{-T} J1^{-T} J2^{-T} J3^{-T} t`` [N m / L], shape ``broadcast + (2,)``.

    ``J2`` is an array of shape ``(..., 2, 2)`` (see
    :func:`springgrasp.kinematics.j2_matrix`).

    Parameters
    ----------
    Ta, Tk : array_like
        Motor torque and spring torque (Eq. 6) [N m].
    p1, p2 : array_like
        Contact locations on the proximal and distal phalanx [L].
    theta2 : array_like
        Distal joint angle [rad].
    mu : array_like
        Static friction coefficient [dimensionless], >= 0.
    J2 : array_like
        Jacobian J2 of Eq. (3b) [dimensionless], shape ``(..., 2, 2)``.
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        ``[F1, F2]`` (Eq. 1) [N m / L], shape ``broadcast + (2,)``.
    """
    J0 = j0_matrix(p1, p2, theta2, mu, geometry)
    Ta, Tk, J2 = _reals(Ta=Ta, Tk=Tk, J2=J2)
    t = np.stack(np.broadcast_arrays(Ta, Tk), -1)
    shape = np.broadcast_shapes(J0.shape[:-2], J2.shape[:-2], t.shape[:-1])
    J0 = np.broadcast_to(J0, shape + (2, 2))
    J2 = np.broadcast_to(J2, shape + (2, 2))
    t = np.broadcast_to(t, shape + (2,))
    total_T = np.swapaxes(J0 @ J1 @ J2 @ J3, -1, -2)  # J3^T J2^T J1^T J0^T
    return np.linalg.solve(total_T, t[..., None])[..., 0]  # Eq. 1


def stiffness_for_ratio(
    R: ArrayLike,
    Ta: ArrayLike,
    gamma: ArrayLike,
    X1: ArrayLike,
    Y1: ArrayLike,
    X2: ArrayLike,
    Y2: ArrayLike,
    geometry: FingerGeometry | None = None,
) -> NDArray[np.float64]:
    """Spring stiffness that realises the torque ratio ``R`` at a pose, Eq. (11) [N m / rad].

    ``K = -[R (Y2 - Y1) + Y1] Ta / ([R (X2 + Y2 - X1 - Y1) + X1 + Y1] (gamma - gamma0))``.
    ``K`` is exactly proportional to ``Ta``.  Where the denominator vanishes
    (``gamma = gamma0`` or a singular transmission) the result is infinite or NaN;
    :mod:`springgrasp.stiffness` reports those poses as infeasible.

    Parameters
    ----------
    R : array_like
        Torque ratio ``T2 / T1`` to realise (Eq. 7) [dimensionless].
    Ta : array_like
        Motor torque [N m].
    gamma : array_like
        Spring angle at the pose (Eq. 6) [rad]; ``gamma - gamma0`` is wrapped to ``(-pi, pi]``.
    X1, Y1, X2, Y2 : array_like
        Entries of J2 (Eq. 3b) [dimensionless], e.g. from :func:`springgrasp.kinematics.j2_entries`.
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        Spring stiffness ``K`` (Eq. 11) [N m / rad].
    """
    g = load_geometry(geometry)
    R, Ta, gamma, X1, Y1, X2, Y2 = _reals(R=R, Ta=Ta, gamma=gamma, X1=X1, Y1=Y1, X2=X2, Y2=Y2)
    return _stiffness_for_ratio(R, Ta, wrap_angle(gamma - g.gamma0), X1, Y1, X2, Y2)


def _stiffness_for_ratio(R, Ta, dgamma, X1, Y1, X2, Y2) -> NDArray[np.float64]:
    """Kernel of :func:`stiffness_for_ratio` with ``dgamma = gamma - gamma0`` (wrapped): trusts its input."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return -(R * (Y2 - Y1) + Y1) * Ta / ((R * (X2 + Y2 - X1 - Y1) + X1 + Y1) * dgamma)  # Eq. 11


def stiffness_for_transmission(
    R: ArrayLike,
    Ta: ArrayLike,
    dgamma: ArrayLike,
    m11: ArrayLike,
    m12: ArrayLike,
    m21: ArrayLike,
    m22: ArrayLike,
) -> NDArray[np.float64]:
    """Spring stiffness that realises the torque ratio ``R`` with any transmission:
    Eq. (11) generalised (Eq. T4) [N m / rad].

    With ``T1 = m11 Ta + m12 K Delta`` and ``T2 = m21 Ta + m22 K Delta`` (Eq. 6),
    ``R = T2 / T1`` (Eq. 7) gives ``K = Ta (m21 - R m11) / (Delta (R m12 - m22))``.
    For the paper's linkage it is Eq. (11) (tested); infinite or NaN where the
    denominator vanishes (``Delta = 0`` or a singular transmission).

    Parameters
    ----------
    R : array_like
        Torque ratio ``T2 / T1`` to realise (Eq. 7) [dimensionless].
    Ta : array_like
        Motor torque [N m].
    dgamma : array_like
        Spring deflection ``Delta`` at the pose [rad] (Eq. 6: ``gamma - gamma0``).
    m11, m12, m21, m22 : array_like
        Joint torques per unit input [dimensionless], e.g. from
        :func:`springgrasp.equilibrium.transmission_torques`.

    Returns
    -------
    ndarray
        Spring stiffness ``K`` (Eq. T4) [N m / rad].
    """
    R, Ta, dgamma, m11, m12, m21, m22 = _reals(R=R, Ta=Ta, dgamma=dgamma, m11=m11, m12=m12, m21=m21, m22=m22)
    return _stiffness_for_transmission(R, Ta, dgamma, m11, m12, m21, m22)


def _stiffness_for_transmission(R, Ta, dgamma, m11, m12, m21, m22) -> NDArray[np.float64]:
    """Kernel of :func:`stiffness_for_transmission`: trusts its input."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return Ta * (m21 - R * m11) / (dgamma * (R * m12 - m22))  # Eq. T4 (Eq. 11 generalised)


def finger_statics(
    theta1: ArrayLike,
    theta2: ArrayLike,
    p1: ArrayLike,
    p2: ArrayLike,
    geometry: FingerGeometry | None = None,
    *,
    K: ArrayLike,
    Ta: ArrayLike = 1.0,
    mu: ArrayLike = 0.5,
) -> dict[str, NDArray[np.float64]]:
    """Everything the statics give at a pose: a convenience wrapper.

    Returns a dict with ``gamma, X1, Y1, X2, Y2, Tk, T1, T2, R, F1, F2``
    (angles [rad], torques [N m], forces [N m / L]).

    Parameters
    ----------
    theta1, theta2 : array_like
        Proximal phalanx angle from the palm and distal joint angle [rad].
    Ta : array_like
        Motor torque [N m].
    K : array_like
        Spring stiffness (Eq. 6) [N m / rad].
    p1, p2 : array_like
        Contact locations on the proximal and distal phalanx [L].
    mu : array_like
        Static friction coefficient [dimensionless], >= 0.
    geometry : Finger, optional
        Any finger (:class:`springgrasp.geometry.Finger`); default :data:`springgrasp.TABLE1`.

    Returns
    -------
    dict of str to ndarray
        Linkage (Eqs. 3b, 4, 6), joint torques (Eqs. 9-10), ``R`` (Eq. 7) and
        contact forces (Eq. 5), keyed as above.  For a finger other than the
        paper's (:mod:`springgrasp.fingers`) ``X1 .. Y2`` are replaced by the
        transmission ``m11, m12, m21, m22`` and ``gamma`` is the spring angle.

    Raises
    ------
    LinkageError
        If the linkage cannot close at the pose.
    """
    g = load_geometry(geometry)
    Ta, K, p1, p2 = _reals(Ta=Ta, K=K, p1=p1, p2=p2)
    mu = real_array("mu", mu, nonnegative=True)
    if not g.spring_between_links:
        return _transmission_statics(real_array("theta1", theta1), real_array("theta2", theta2), p1, p2, g, K, Ta, mu)
    pose = _solve_linkage(real_array("theta1", theta1), real_array("theta2", theta2), g)
    X1, Y1, X2, Y2 = _j2_entries(pose, g)
    Tk = _spring_torque(K, pose.gamma, g)
    T1, T2 = _joint_torques(Ta, Tk, X1, Y1, X2, Y2)
    F1, F2 = _contact_forces(Ta, Tk, p1, p2, pose.theta2, mu, X1, Y1, X2, Y2, g)
    return {
        "gamma": pose.gamma, "X1": X1, "Y1": Y1, "X2": X2, "Y2": Y2,
        "Tk": Tk, "T1": T1, "T2": T2, "R": _torque_ratio(T1, T2), "F1": F1, "F2": F2,
    }


def _transmission_statics(t1, t2, p1, p2, g, K, Ta, mu) -> dict[str, NDArray[np.float64]]:
    """:func:`finger_statics` of a finger given by its transmission (trusts its input)."""
    m11, m12, m21, m22, dgamma, ok = g._transmission(*np.broadcast_arrays(t1, t2))
    if not np.all(ok):
        from .errors import LinkageError

        raise LinkageError("theta1, theta2", "the transmission is singular or cannot be assembled at some pose")
    Tk = K * dgamma  # Eq. 6
    T1 = m11 * Ta + m12 * Tk  # Eq. T1-T3
    T2 = m21 * Ta + m22 * Tk
    G = _friction_lever(t2, mu)
    with np.errstate(divide="ignore", invalid="ignore"):
        F2 = T2 / p2  # Eq. 8
        F1 = (p2 * (T1 - T2) - g.L1 * G * T2) / (p1 * p2)  # [T1, T2] = J0^T f (Eq. 2)
    return {"gamma": dgamma + g.gamma0, "m11": m11, "m12": m12, "m21": m21, "m22": m22,
            "Tk": Tk, "T1": T1, "T2": T2, "R": _torque_ratio(T1, T2), "F1": F1, "F2": F2}

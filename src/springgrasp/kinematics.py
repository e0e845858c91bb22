"""Kinematics of the linkage-driven finger: loop closure (Eq. 4) and J2 (Eq. 3b).

The actuation mechanism closes the loop (Fig. 1)::

    d e^{i alpha} + a e^{i phi1} + b e^{i phi2} + c e^{i phi3} = L1 e^{i phi4}

starting at the proximal joint O1: the fixed link d leads to the pivot M of
the motor link a, link a to the a-b joint A, link b to the b-c joint B and
link c to the distal joint O2 = L1 e^{i theta1}.  The squared moduli of this
loop with ``phi4`` and with ``phi3`` eliminated are exactly the paper's
``f4`` (Eq. 4b) and ``f3`` (Eq. 4a).  Link c is rigid with the distal
phalanx, so ``phi3 = theta1 + theta2 + psi_sign * psi - pi`` and ``phi4 =
theta1`` (see :mod:`springgrasp.geometry` for the conventions).

Given the finger pose ``(theta1, theta2)``, B is known; A is the
intersection of the circle of radius ``a`` about M with the circle of radius
``b`` about B, on the branch selected by ``FingerGeometry.branch`` (the sign of
``(A - M) x (B - A)``).

Units: angles ``theta1, theta2, phi1..phi4, gamma`` [rad]; lengths [L]; the entries of J2 [1];
``f3``, ``f4`` [L^2].
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import real_array
from .errors import InvalidParameterError, LinkageError
from .geometry import FingerGeometry, load_geometry

__all__ = [
    "LinkagePose",
    "solve_linkage",
    "loop_closure_residual",
    "f3",
    "f4",
    "j2_entries",
    "j2_matrix",
    "wrap_angle",
]


def wrap_angle(x: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles to ``(-pi, pi]`` [rad].

    Parameters
    ----------
    x : array_like
        Angles [rad], any shape; NaN (e.g. where a linkage does not close) stays NaN.

    Returns
    -------
    ndarray
        ``x`` wrapped to ``(-pi, pi]`` [rad], same shape.
    """
    x = real_array("x", x, finite=False)
    y = np.pi - x
    # np.mod(y, 2 pi) is y itself for 0 <= y < 2 pi: reduce only the others
    outside = ~((y >= 0.0) & (y < 2.0 * np.pi))
    if outside.any():
        if y.ndim == 0:
            y = np.mod(y, 2.0 * np.pi)
        else:
            y[outside] = np.mod(y[outside], 2.0 * np.pi)
    return np.pi - y


@dataclass(frozen=True)
class LinkagePose:
    """Angles of the closed linkage at a finger pose (all [rad], arrays broadcast
    to the shape of ``theta1`` and ``theta2``).

    Attributes
    ----------
    theta1, theta2 : ndarray
        Finger pose: proximal phalanx angle from the palm, distal joint angle.
    phi1, phi2, phi3, phi4 : ndarray
        Absolute directions of links a, b, c and of the proximal phalanx L1
        (Eq. 4).  ``phi4 = theta1``.
    gamma : ndarray
        Spring angle between links a and b, wrapped to ``(-pi, pi]`` (Eq. 6).
    closes : ndarray of bool
        Where the loop can be assembled (``|a - b| <= |B - M| <= a + b``).
        Elsewhere the angles are NaN.
    """

    theta1: NDArray[np.float64]
    theta2: NDArray[np.float64]
    phi1: NDArray[np.float64]
    phi2: NDArray[np.float64]
    phi3: NDArray[np.float64]
    phi4: NDArray[np.float64]
    gamma: NDArray[np.float64]
    closes: NDArray[np.bool_]


def solve_linkage(
    theta1: ArrayLike,
    theta2: ArrayLike,
    geometry: FingerGeometry | None = None,
    *,
    strict: bool = True,
) -> LinkagePose:
    """Inverse kinematics: finger pose (theta1, theta2) to phi1..phi4 and gamma.

    Parameters
    ----------
    theta1, theta2 : array_like
        Proximal phalanx angle from the palm and distal joint angle [rad].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    strict : bool, default True
        If True, raise :class:`LinkageError` where the loop cannot close.
        If False, return NaN there and mark it in ``closes``.

    Returns
    -------
    LinkagePose

    Raises
    ------
    InvalidParameterError
        If ``theta1`` or ``theta2`` is not finite.
    LinkageError
        If ``strict`` and the linkage cannot be assembled at some pose.

    Notes
    -----
    Implements the loop closure of Eq. (4): ``phi4 = theta1``, ``phi3 =
    theta1 + theta2 + psi_sign psi - pi``, B = O2 - c e^{i phi3}; A solves the
    a-b dyad.  ``gamma = gamma_sign (phi2 - phi1) + gamma_offset`` (Eq. 6).
    """
    g = _linkage_of(load_geometry(geometry))
    return _solve_linkage(real_array("theta1", theta1), real_array("theta2", theta2), g, strict=bool(strict))


def _linkage_of(finger) -> FingerGeometry:
    """The linkage of a finger: the paper's itself, a four-bar finger's ``linkage`` (``d = 0``)."""
    if finger.linkage is None:
        raise InvalidParameterError("geometry", f"a {finger.kind} finger has no a-b-c linkage")
    return finger.linkage


def _solve_linkage(t1: NDArray[np.float64], t2: NDArray[np.float64], g: FingerGeometry, *, strict: bool = True) -> LinkagePose:
    """Kernel of :func:`solve_linkage`: trusts its input."""
    t1, t2 = np.broadcast_arrays(t1, t2)
    phi4 = t1.astype(float, copy=True)
    phi3 = t1 + t2 + g.phi3_offset
    m = g.d * np.exp(1j * g.alpha)
    o2 = g.L1 * np.exp(1j * phi4)
    bpt = o2 - g.c * np.exp(1j * phi3)
    dvec = bpt - m
    dist = np.abs(dvec)
    cos_beta = (g.a**2 + dist**2 - g.b**2) / (2.0 * g.a * np.where(dist > 0, dist, 1.0))
    closes = (dist > 0) & (np.abs(cos_beta) <= 1.0 + 1e-12)
    if strict and not np.all(closes):
        idx = np.flatnonzero(~np.ravel(closes))[0]
        th1 = np.degrees(np.ravel(t1)[idx])
        th2 = np.degrees(np.ravel(t2)[idx])
        raise LinkageError(
            "theta1, theta2",
            f"the a-b-c linkage cannot close at theta1 = {th1:.6g} deg, theta2 = {th2:.6g} deg "
            f"(|B - M| = {np.ravel(dist)[idx]:.6g} must lie in [|a - b|, a + b] = [{abs(g.a - g.b):.6g}, {g.a + g.b:.6g}])",
        )
    beta = np.arccos(np.clip(cos_beta, -1.0, 1.0))
    phi1 = np.angle(dvec) - g.branch * beta
    apt = m + g.a * np.exp(1j * phi1)
    phi2 = np.angle(bpt - apt)
    gamma = wrap_angle(g.gamma_sign * (phi2 - phi1) + g.gamma_offset)
    nan = np.where(closes, 1.0, np.nan)
    return LinkagePose(
        theta1=t1.astype(float, copy=True),
        theta2=t2.astype(float, copy=True),
        phi1=wrap_angle(phi1) * nan,
        phi2=wrap_angle(phi2) * nan,
        phi3=wrap_angle(phi3) * nan,
        phi4=wrap_angle(phi4) * nan,
        gamma=gamma * nan,
        closes=np.asarray(closes),
    )


def loop_closure_residual(pose: LinkagePose, geometry: FingerGeometry | None = None) -> NDArray[np.complex128]:
    """Residual of the loop closure ``d e^{i alpha} + a e^{i phi1} + b e^{i phi2}
    + c e^{i phi3} - L1 e^{i phi4}`` (Eq. 4 before squaring) [L].

    Parameters
    ----------
    pose : LinkagePose
        Closed linkage at the finger pose (from :func:`solve_linkage`); angles [rad].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray of complex
        Residual [L]; zero (to rounding) where the loop closes.
    """
    g = load_geometry(geometry)
    return (
        g.d * np.exp(1j * g.alpha)
        + g.a * np.exp(1j * pose.phi1)
        + g.b * np.exp(1j * pose.phi2)
        + g.c * np.exp(1j * pose.phi3)
        - g.L1 * np.exp(1j * pose.phi4)
    )


def f3(phi1: ArrayLike, phi2: ArrayLike, phi3: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Constraint ``f3`` of Eq. (4a) (``phi4`` eliminated) [L^2]; zero on the closed loop.

    Parameters
    ----------
    phi1, phi2, phi3 : array_like
        Absolute directions of links a, b and c (Eq. 4) [rad]; broadcast together.
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        ``f3`` (Eq. 4a) [L^2].
    """
    g = load_geometry(geometry)
    p1, p2, p3 = (real_array(n, v) for n, v in (("phi1", phi1), ("phi2", phi2), ("phi3", phi3)))
    d, a, b, c, L1, al = g.d, g.a, g.b, g.c, g.L1, g.alpha
    return (
        d**2 + a**2 + b**2 + c**2 - L1**2
        + 2 * d * a * np.cos(al - p1) + 2 * d * b * np.cos(al - p2) + 2 * d * c * np.cos(al - p3)
        + 2 * a * b * np.cos(p1 - p2) + 2 * a * c * np.cos(p1 - p3) + 2 * b * c * np.cos(p2 - p3)
    )  # Eq. 4a


def f4(phi1: ArrayLike, phi2: ArrayLike, phi4: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Constraint ``f4`` of Eq. (4b) (``phi3`` eliminated) [L^2]; zero on the closed loop.

    Parameters
    ----------
    phi1, phi2 : array_like
        Absolute directions of links a and b (Eq. 4) [rad].
    phi4 : array_like
        Absolute direction of the proximal phalanx L1, ``phi4 = theta1`` (Eq. 4) [rad].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        ``f4`` (Eq. 4b) [L^2].
    """
    g = load_geometry(geometry)
    p1, p2, p4 = (real_array(n, v) for n, v in (("phi1", phi1), ("phi2", phi2), ("phi4", phi4)))
    d, a, b, c, L1, al = g.d, g.a, g.b, g.c, g.L1, g.alpha
    return (
        d**2 + a**2 + b**2 + L1**2 - c**2
        + 2 * d * a * np.cos(al - p1) + 2 * d * b * np.cos(al - p2) - 2 * d * L1 * np.cos(al - p4)
        + 2 * a * b * np.cos(p1 - p2) - 2 * a * L1 * np.cos(p1 - p4) - 2 * b * L1 * np.cos(p2 - p4)
    )  # Eq. 4b


def j2_entries(
    pose: LinkagePose, geometry: FingerGeometry | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Entries ``X1, Y1, X2, Y2`` of the Jacobian J2 (Eq. 3b) [dimensionless].

    ``X1 = -(df4/dphi1)/(df4/dphi4)``, ``Y1 = -(df4/dphi2)/(df4/dphi4)``,
    ``X2 = -(df3/dphi1)/(df3/dphi3)``, ``Y2 = -(df3/dphi2)/(df3/dphi3)``:
    ``d phi4 = X1 d phi1 + Y1 d phi2`` and ``d phi3 = X2 d phi1 + Y2 d phi2``
    on the closed loop.  At a dead point of the loop (a denominator equal to
    zero) the entries are infinite.  Where link c is parallel to the proximal
    phalanx (Table 1: ``theta2 = 60 deg``) J2 has a pole (Table 1: entries
    about +-300 at 60 +- 0.1 deg, round-off of order 1e15 at exactly 60 deg)
    while the joint torques of Eqs. (9)-(10) have finite limits;
    :func:`springgrasp.equilibrium.transmission_torques` computes them from the
    loop before squaring, regular there.

    Parameters
    ----------
    pose : LinkagePose
        Closed linkage at the finger pose (from :func:`solve_linkage`); angles [rad].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    X1, Y1, X2, Y2 : ndarray
        Entries of J2 (Eq. 3b) [dimensionless], shape of the pose.
    """
    return _j2_entries(pose, load_geometry(geometry))


def _j2_entries(
    pose: LinkagePose, g: FingerGeometry
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Kernel of :func:`j2_entries`: trusts its input."""
    return _j2_of_angles(pose.phi1, pose.phi2, pose.phi3, pose.phi4, g.d, g.a, g.b, g.c, g.L1, g.alpha)


def _j2_of_angles(p1, p2, p3, p4, d: float, a: float, b: float, c: float, L1: float, al: float):
    """``X1, Y1, X2, Y2`` of Eq. (3b) from the link directions ``phi1..phi4`` [rad] and the
    linkage lengths [L] and ``alpha`` [rad]; trusts its input."""
    # the nine distinct sines of the partial derivatives (each used twice)
    s_a1, s_a2, s_a3, s_a4 = np.sin(al - p1), np.sin(al - p2), np.sin(al - p3), np.sin(al - p4)
    s12, s13, s23, s14, s24 = np.sin(p1 - p2), np.sin(p1 - p3), np.sin(p2 - p3), np.sin(p1 - p4), np.sin(p2 - p4)
    # partial derivatives of Eq. 4a
    f3_1 = 2 * d * a * s_a1 - 2 * a * b * s12 - 2 * a * c * s13
    f3_2 = 2 * d * b * s_a2 + 2 * a * b * s12 - 2 * b * c * s23
    f3_3 = 2 * d * c * s_a3 + 2 * a * c * s13 + 2 * b * c * s23
    # partial derivatives of Eq. 4b
    f4_1 = 2 * d * a * s_a1 - 2 * a * b * s12 + 2 * a * L1 * s14
    f4_2 = 2 * d * b * s_a2 + 2 * a * b * s12 + 2 * b * L1 * s24
    f4_4 = -2 * d * L1 * s_a4 - 2 * a * L1 * s14 - 2 * b * L1 * s24
    with np.errstate(divide="ignore", invalid="ignore"):
        X1 = -f4_1 / f4_4  # Eq. 3b
        Y1 = -f4_2 / f4_4
        X2 = -f3_1 / f3_3
        Y2 = -f3_2 / f3_3
    return X1, Y1, X2, Y2


def j2_matrix(pose: LinkagePose, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """J2 of Eq. (3b) as an array of shape ``pose.shape + (2, 2)``:
    ``[[X1, Y1], [X2, Y2]]``, mapping ``(d phi1, d phi2)`` to ``(d phi4, d phi3)``.

    Parameters
    ----------
    pose : LinkagePose
        Closed linkage at the finger pose (from :func:`solve_linkage`); angles [rad].
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ndarray
        J2 (Eq. 3b) [dimensionless], shape ``pose.shape + (2, 2)``.
    """
    X1, Y1, X2, Y2 = j2_entries(pose, geometry)
    return np.stack([np.stack([X1, Y1], -1), np.stack([X2, Y2], -1)], -2)


# --------------------------------------------------------------------------- transmission
def _cross(p: NDArray[np.complex128], q: NDArray[np.complex128]) -> NDArray[np.float64]:
    """2-D cross product of complex numbers seen as vectors, ``Im(conj(p) q)``."""
    return (np.conj(p) * q).imag


def _linkage_transmission(t1: NDArray[np.float64], t2: NDArray[np.float64], g: FingerGeometry):
    """The transmission of the paper's linkage (trusts its input): ``m11, m12, m21, m22, dgamma, ok``
    at the poses ``(t1, t2)`` [rad], by differentiating the loop closure (Eqs. 3-4, T1): ``q1 = phi1``
    is the input coordinate and the spring's deflection is ``gamma - gamma0`` (Eq. 6); see
    :func:`springgrasp.equilibrium.transmission_torques`.  :meth:`FingerGeometry._transmission`."""
    t1, t2 = np.broadcast_arrays(t1, t2)
    pose = _solve_linkage(t1, t2, g, strict=False)
    closes = np.asarray(pose.closes)
    z = lambda ang: np.exp(1j * np.where(closes, ang, 0.0))  # noqa: E731
    P = g.a * z(pose.phi1)
    Qv = g.b * z(pose.phi2)
    u3, u4 = z(pose.phi3), z(pose.phi4)
    R1 = g.L1 * u4 - g.c * u3  # coefficient of dtheta1
    R2 = -g.c * u3  # coefficient of dtheta2
    det = _cross(P, Qv)  # a b sin(phi2 - phi1)
    ok = closes & (np.abs(det) > 1e-9 * g.a * g.b)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), np.nan)
        dphi1_1, dphi1_2 = _cross(R1, Qv) * inv, _cross(R2, Qv) * inv
        dphi2_1, dphi2_2 = _cross(P, R1) * inv, _cross(P, R2) * inv
    m11, m21 = dphi1_1, dphi1_2  # dq1/dtheta_j
    m12, m22 = dphi1_1 - dphi2_1, dphi1_2 - dphi2_2  # dq2/dtheta_j
    nan = np.where(ok, 1.0, np.nan)
    dgamma = wrap_angle(np.where(ok, pose.gamma, 0.0) - g.gamma0) * nan
    return m11, m12, m21, m22, dgamma, ok


def _finger_geometry_transmission(self: FingerGeometry, t1: NDArray[np.float64], t2: NDArray[np.float64]):
    """:meth:`Finger._transmission` of the paper's finger: :func:`_linkage_transmission`."""
    return _linkage_transmission(t1, t2, self)


# The paper's finger's transmission is its linkage's kinematics: set here, beside the kinematics it
# differentiates (springgrasp.geometry sits below this module and does not import it).
FingerGeometry._transmission = _finger_geometry_transmission

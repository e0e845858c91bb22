"""Equilibrium curves of the 5-, 4- and 3-point grasps (Eqs. 15-17) and the
contact trajectories of the self-adaptive motion (Eq. 18).

The grasp-state plane
---------------------
A grasp state is the pair ``(theta2, p2)``: the distal joint angle [rad] and
the distance of the distal contact point from the distal joint O2 [length
unit].  The paper plots ``p2 / L2`` against ``theta2`` (Figs. 9-15).

Equilibrium curves as zero sets of residuals
--------------------------------------------
Every equilibrium curve ``p2 = e(theta2)`` is written here as the zero set
of a residual that is *linear* in ``p2``::

    Q(theta2, p2) = A(theta2) * p2 - B(theta2)            e = B / A

with ``A`` and ``B`` smooth (no poles).  ``Q`` carries the mechanics:

* **3-point grasp** (Eq. 17).  ``Q3 = p2 (T1 - T2) - L1 G T2`` with the joint
  torques of Eqs. (9)-(10) and ``G = cos theta2 + mu sin theta2``.  With
  ``F1`` from Eq. (5), ``Q3 = p1 p2 F1`` identically, so ``Q3 = 0`` is exactly
  ``F1(p2) = 0``, i.e. Eq. (17).  Its sign is the sign of the proximal
  contact force.
* **4-point grasp** (Eq. 16).  ``Q4 = p1 p2 (F1 C_F1 + F2 C_F2)`` with
  ``p1 = L1 - p2`` (a circle tangent to both phalanges has equal tangent
  lengths from O2, ``L1 - p1 = p2``) and ``C_F1, C_F2`` of Eqs. (13)-(14):
  ``Q4 = C_F1 Q3 + (L1 - p2) C_F2 T2``.  ``Q4 = 0`` is the object's force
  balance with ``F_palm = 0`` (Eq. 12) and is exactly Eq. (16).  Eq. (16)
  depends on ``theta1`` through ``C_F1, C_F2``; the paper gives no rule for
  it along the plane, see :func:`grasp_theta1`.
* **5-point grasp** (Eq. 15).  ``Q5 = p2 - (L1 - L0)``: the equilibrium is
  fixed by the geometry (equal tangent lengths from O1 and O2).

Joint torques
-------------
``T1, T2`` are computed by virtual work from the loop of Eq. (4) differentiated
before squaring (:func:`transmission_torques`).  They equal Eqs. (9)-(10)
everywhere those are defined (tested), and stay regular where links L1 and c
are parallel (``theta2 = 60 deg`` for Table 1): there ``X1 .. Y2`` of Eq. (3b)
are 0/0 and Eqs. (9)-(10) return noise although the mechanism is regular.
Because ``T = M^T [Ta, Tk]`` with ``Tk = K (gamma - gamma0)`` (Eq. 6), ``Q``
is ``Ta`` times a function of ``K / Ta``: the equilibria depend on ``K`` only
through ``K / Ta``.

Contact trajectories (Eq. 18)
-----------------------------
With the contact point fixed in space, the distance from O1 to it is
invariant, so ``C = p2^2 + 2 L1 p2 cos theta2`` is constant along the
motion (Eq. 18: ``C(theta2, p2) = C(theta2i, p2i)``); ``C = |O1 P|^2 - L1^2``
[length^2].  For ``C >= 0`` the trajectory is the graph
``p2 = -L1 cos theta2 + sqrt(L1^2 cos^2 theta2 + C)`` (Eq. 64), increasing in
``theta2``; ``C = 0`` is ``p2 = -2 L1 cos theta2``, which leaves ``p2 = 0`` at
``theta2 = pi/2`` and reaches ``p2 = L2`` at ``arccos(-L2 / (2 L1))``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import choice_arg, real_array
from .errors import InvalidParameterError, LinkageError
from .statics import _c_f1, _c_f2, _friction_lever
from .geometry import Finger, FingerGeometry, load_geometry
from .grasptypes import GRASP_TYPES
from .kinematics import _j2_entries, _solve_linkage, wrap_angle

__all__ = [
    "EQUILIBRIUM_GRASP_TYPES",
    "Theta1Rule",
    "theta1_palm_contact",
    "theta1_two_phalanges",
    "grasp_theta1",
    "transmission_torques",
    "ResidualCoefficients",
    "residual_coefficients",
    "equilibrium_residual",
    "equilibrium_curve",
    "eq15_5point",
    "eq16_4point",
    "eq17_3point",
    "trajectory_invariant",
    "trajectory",
    "trajectory_through",
    "trajectory_theta2_at",
    "c_zero_trajectory",
]

#: Grasp types that have an equilibrium curve in the grasp-state plane (all of
#: :data:`springgrasp.grasptypes.GRASP_TYPES` but the 2-point grasp, Section 4.2).
EQUILIBRIUM_GRASP_TYPES = tuple(sorted(t for t in GRASP_TYPES if t != "2-point"))

#: ``None``, ``"palm"``, ``"tangent"``, a constant ``theta1`` [rad] or a callable ``theta2 -> theta1``.
Theta1Rule = Union[None, str, float, Callable[[NDArray[np.float64]], ArrayLike]]


# --------------------------------------------------------------------------- validation
def _arr(name: str, value: ArrayLike, *, positive: bool = False, nonnegative: bool = False) -> NDArray[np.float64]:
    return real_array(name, value, positive=positive, nonnegative=nonnegative)


#: Largest admissible ``|mu|`` [dimensionless].
MAX_MU = 100.0


def _mu(value: ArrayLike) -> NDArray[np.float64]:
    mu = _arr("mu", value)
    if not np.all(np.abs(mu) <= MAX_MU):
        raise InvalidParameterError("mu", f"must satisfy |mu| <= {MAX_MU:g}")
    return mu


def _grasp_type(grasp_type: str) -> str:
    return choice_arg("grasp_type", grasp_type, EQUILIBRIUM_GRASP_TYPES)


# --------------------------------------------------------------------------- friction terms
# --------------------------------------------------------------------------- theta1 rules
def theta1_palm_contact(theta2: ArrayLike, geometry: FingerGeometry | None = None, r_obj: float = 1.5) -> NDArray[np.float64]:
    """``theta1`` of the 3-point grasp: the object, centred on the symmetry line
    and resting on the palm (``Y_obj = r_obj``), touches the line of the distal
    phalanx (Eq. 20 with ``Y_obj = r_obj``) [rad].

    With ``phi = theta1 + theta2`` the tangency condition is
    ``L0 sin phi + r cos phi = r - L1 sin theta2``, so
    ``phi = atan2(L0, r) + arccos((r - L1 sin theta2) / sqrt(L0^2 + r^2))``
    (the branch with the finger on the far side of the object from the
    symmetry line).  Where the arccos argument leaves ``[-1, 1]`` it is
    clipped (the distal line cannot reach the object; the nearest pose is
    used).  For ``d = 0`` the 3-point equilibrium does not depend on
    ``theta1`` at all.

    Parameters
    ----------
    theta2 : array_like
        Distal joint angle [rad].
    geometry : FingerGeometry, optional
        Default :data:`springgrasp.TABLE1`.
    r_obj : float
        Object radius [L], > 0.

    Returns
    -------
    ndarray
        ``theta1`` [rad].
    """
    return _theta1_palm(_arr("theta2", theta2), load_geometry(geometry), float(_arr("r_obj", r_obj, positive=True)))


def _theta1_palm(t2: NDArray[np.float64], g: FingerGeometry, r: float) -> NDArray[np.float64]:
    """Kernel of :func:`theta1_palm_contact` (trusts its input)."""
    arg = np.clip((r - g.L1 * np.sin(t2)) / np.hypot(g.L0, r), -1.0, 1.0)
    phi = np.arctan2(g.L0, r) + np.arccos(arg)
    return phi - t2


def theta1_two_phalanges(theta2: ArrayLike, geometry: FingerGeometry | None = None, r_obj: float = 1.5) -> NDArray[np.float64]:
    """``theta1`` of the 4-point grasp: the object of radius ``r_obj``, centred
    on the symmetry line, is tangent to the lines of both phalanges
    (Eqs. 19-20 with ``Y_obj`` free) [rad].

    The tangent lengths from O2 are equal, ``p2 = r tan(theta2 / 2)`` and
    ``p1 = L1 - r tan(theta2 / 2)`` (cf. Eq. 41), and the x component of Eq. (19),
    ``L0 + p1 cos theta1 = r sin theta1``, gives
    ``theta1 = atan2(p1, r) + arcsin(L0 / sqrt(r^2 + p1^2))``.
    For ``theta2 > 2 atan(L1 / r)`` the proximal tangent point lies beyond O1
    (``p1 < 0``): the rule is still defined (tangency to the phalanx *lines*)
    but no physical 4-point grasp of this object exists there; the paper's
    construction uses Eq. (16) there anyway.  Where ``sqrt(r^2 + p1^2) < L0``
    the object cannot reach the proximal line from the symmetry line; the
    arcsin argument is clipped (nearest pose).

    Parameters
    ----------
    theta2 : array_like
        Distal joint angle [rad].
    geometry : FingerGeometry, optional
        Default :data:`springgrasp.TABLE1`.
    r_obj : float
        Object radius [L], > 0.

    Returns
    -------
    ndarray
        ``theta1`` [rad].
    """
    return _theta1_tangent(_arr("theta2", theta2), load_geometry(geometry), float(_arr("r_obj", r_obj, positive=True)))


def _theta1_tangent(t2: NDArray[np.float64], g: FingerGeometry, r: float) -> NDArray[np.float64]:
    """Kernel of :func:`theta1_two_phalanges` (trusts its input)."""
    with np.errstate(over="ignore", invalid="ignore"):
        p1 = g.L1 - r * np.tan(0.5 * np.clip(t2, -np.pi + 1e-9, np.pi - 1e-9))
        return np.arctan2(p1, r) + np.arcsin(np.clip(g.L0 / np.hypot(r, p1), -1.0, 1.0))


def grasp_theta1(
    theta2: ArrayLike,
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    *,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
) -> NDArray[np.float64]:
    """``theta1`` along the grasp-state plane for a grasp type [rad].

    Parameters
    ----------
    grasp_type : {"3-point", "4-point", "5-point"}
    theta2 : array_like
        Distal joint angle [rad].
    geometry : FingerGeometry, optional
    r_obj : float
        Object radius [L].
    theta1_rule : None, "palm", "tangent", float or callable
        ``None`` takes ``"palm"`` (:func:`theta1_palm_contact`) for the 3-point
        and 5-point grasps and ``"tangent"`` (:func:`theta1_two_phalanges`) for
        the 4-point grasp.  A float is a constant ``theta1`` [rad]; a callable
        maps ``theta2`` [rad] to ``theta1`` [rad].
    """
    grasp_type = _grasp_type(grasp_type)
    t2 = _arr("theta2", theta2)
    g = load_geometry(geometry)
    r = float(_arr("r_obj", r_obj, positive=True))
    return _grasp_theta1(grasp_type, t2, g, r, _theta1_rule(theta1_rule))


def _theta1_rule(rule: Theta1Rule) -> Theta1Rule:
    """Validate a ``theta1_rule`` once (a callable is checked where it is called)."""
    if rule is None or callable(rule):
        return rule
    if isinstance(rule, str):
        if rule in ("palm", "tangent"):
            return rule
        raise InvalidParameterError("theta1_rule", f"must be 'palm', 'tangent', a number [rad] or a callable, got {rule!r}")
    val = _arr("theta1_rule", rule)
    if val.ndim != 0:
        raise InvalidParameterError("theta1_rule", "a constant theta1 must be a scalar [rad]")
    return float(val)


def _grasp_theta1(grasp_type: str, t2: NDArray[np.float64], g: FingerGeometry, r: float,
                  rule: Theta1Rule) -> NDArray[np.float64]:
    """Kernel of :func:`grasp_theta1` (trusts its input; ``rule`` from :func:`_theta1_rule`)."""
    if rule is None:
        rule = "tangent" if grasp_type == "4-point" else "palm"
    if isinstance(rule, str):
        if rule == "palm":
            return _theta1_palm(t2, g, r)
        if rule == "tangent":
            return _theta1_tangent(t2, g, r)
        raise InvalidParameterError("theta1_rule", f"must be 'palm', 'tangent', a number [rad] or a callable, got {rule!r}")
    if callable(rule):
        try:
            out = np.broadcast_to(np.asarray(rule(t2), dtype=float), t2.shape).astype(float)
        except (TypeError, ValueError) as exc:
            raise InvalidParameterError("theta1_rule", f"callable must return real numbers broadcastable to theta2 ({exc})") from None
        if not np.all(np.isfinite(out)):
            raise InvalidParameterError("theta1_rule", "callable returned NaN or infinity")
        return out
    return np.full(t2.shape, float(rule))


# --------------------------------------------------------------------------- torques
def transmission_torques(
    theta1: ArrayLike, theta2: ArrayLike, geometry: FingerGeometry | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """Joint torques per unit input: ``T1 = m11 Ta + m12 Tk``, ``T2 = m21 Ta + m22 Tk``.

    By virtual work (Eq. 1), ``T_j = Ta dq1/dtheta_j + Tk dq2/dtheta_j`` with
    the inputs ``q1 = phi1``, ``q2 = phi1 - phi2`` of J3 (Eq. 3c).  The
    derivatives come from differentiating the loop of Eq. (4) *before*
    squaring, ``a e^{i phi1} dphi1 + b e^{i phi2} dphi2 = (L1 e^{i phi4} -
    c e^{i phi3}) dtheta1 - c e^{i phi3} dtheta2``, solved by Cramer's rule.
    This equals Eqs. (9)-(10) wherever those are defined (tested), but stays
    regular where links L1 and c are parallel (``phi3 = phi4``, ``theta2 =
    60 deg`` for Table 1): there the squared constraints f3, f4 of Eq. (4)
    have vanishing gradients, ``X1 .. Y2`` of Eq. (3b) are 0/0 and Eqs.
    (9)-(10) return noise, although the mechanism itself is regular.  The only
    singularity left is the genuine one of the input dyad (links a and b
    parallel).

    Any other finger (:mod:`springgrasp.fingers`) gives its own transmission
    (Eqs. T1-T3 of the book's chapter on other fingers).

    Parameters
    ----------
    theta1, theta2 : array_like
        Finger pose [rad].
    geometry : Finger, optional
        Any finger (:class:`springgrasp.geometry.Finger`); default :data:`springgrasp.TABLE1`.

    Returns
    -------
    m11, m12, m21, m22 : ndarray
        [dimensionless].
    dgamma : ndarray
        Spring deflection: ``gamma - gamma0`` wrapped to ``(-pi, pi]`` [rad] (Eq. 6);
        ``theta2 - theta2_rest`` for a spring at the distal joint.
    ok : ndarray of bool
        The transmission is regular (the paper's: the linkage closes and links a
        and b are not parallel).  Elsewhere the other outputs are NaN.
    """
    return _transmission_torques(_arr("theta1", theta1), _arr("theta2", theta2), load_geometry(geometry))


def _transmission_torques(t1: NDArray[np.float64], t2: NDArray[np.float64], g: Finger):
    """Kernel of :func:`transmission_torques` (trusts its input): the finger's transmission."""
    return g._transmission(*np.broadcast_arrays(t1, t2))


# --------------------------------------------------------------------------- residual coefficients
@dataclass(frozen=True)
class ResidualCoefficients:
    """K-independent coefficients of the equilibrium residual along ``theta2``.

    ``Q / Ta = (A0 + A1 k) p2 - (B0 + B1 k)`` with ``k = K / Ta`` [rad / 1]:
    ``A`` [dimensionless], ``B`` [L].  ``e = B / A``.

    Attributes
    ----------
    grasp_type : str
    theta2, theta1 : ndarray
        Grid [rad] and the ``theta1`` used there (:func:`grasp_theta1`).
    A0, A1, B0, B1 : ndarray
    ok : ndarray of bool
        Linkage closes and the transmission is regular; elsewhere NaN.
    """

    grasp_type: str
    theta2: NDArray[np.float64]
    theta1: NDArray[np.float64]
    A0: NDArray[np.float64]
    A1: NDArray[np.float64]
    B0: NDArray[np.float64]
    B1: NDArray[np.float64]
    ok: NDArray[np.bool_]

    def at(self, k: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(A, B)`` at ``k = K / Ta``, broadcasting ``k[..., None]`` against the grid.

        Parameters
        ----------
        k : array_like
            ``K / Ta`` [1 / rad].
        """
        k = np.asarray(k, dtype=float)[..., None]
        return self.A0 + self.A1 * k, self.B0 + self.B1 * k


def residual_coefficients(
    theta2: ArrayLike,
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    *,
    mu: float = 0.5,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
) -> ResidualCoefficients:
    """Coefficients of ``Q = A p2 - B`` per unit ``Ta`` (see the module docstring).

    3-point (Eq. 17): ``A = T1 - T2``, ``B = L1 G T2``.
    4-point (Eq. 16): ``A = C_F1 (T1 - T2) - C_F2 T2``, ``B = L1 T2 (C_F1 G - C_F2)``.
    5-point (Eq. 15): ``A = 1``, ``B = L1 - L0``.
    Each torque is ``T = m_a Ta + m_k K dgamma`` (Eqs. 6, 9, 10), hence
    ``A = Ta (A0 + A1 K / Ta)`` and likewise ``B``.

    Parameters
    ----------
    theta2 : array_like
        Distal joint angles [rad].
    grasp_type : {"3-point", "4-point", "5-point"}
    geometry : FingerGeometry, optional
    mu : float
        Friction coefficient [dimensionless]; any sign (see :func:`springgrasp.statics.friction_lever`),
        ``|mu| <= 100``.
    r_obj : float
        Object radius [L] (enters through ``theta1``).
    theta1_rule : see :func:`grasp_theta1`
    """
    g = load_geometry(geometry)
    grasp_type = _grasp_type(grasp_type)
    t2 = _arr("theta2", theta2)
    mu_v = _mu(mu)
    if mu_v.ndim != 0:
        raise InvalidParameterError("mu", "must be a scalar here")
    r = float(_arr("r_obj", r_obj, positive=True))
    return _residual_coefficients(t2, grasp_type, g, float(mu_v), r, _theta1_rule(theta1_rule))


def _residual_coefficients(t2: NDArray[np.float64], grasp_type: str, g: FingerGeometry, mu_v: float, r: float,
                           theta1_rule: Theta1Rule) -> ResidualCoefficients:
    """Kernel of :func:`residual_coefficients` (trusts its input)."""
    t1 = _grasp_theta1(grasp_type, t2, g, r, theta1_rule)
    if grasp_type == "5-point":
        one = np.ones_like(t2)
        zero = np.zeros_like(t2)
        return ResidualCoefficients(grasp_type, t2, t1, one, zero, (g.L1 - g.L0) * one, zero.copy(), np.ones(t2.shape, bool))  # Eq. 15
    m11, m12, m21, m22, dg, ok = _transmission_torques(t1, t2, g)
    # T1 = m11 Ta + m12 K dg,  T2 = m21 Ta + m22 K dg   (per unit Ta, k = K / Ta)
    T1a, T1k = m11, m12 * dg
    T2a, T2k = m21, m22 * dg
    G = _friction_lever(t2, mu_v)  # below Eq. 5
    if grasp_type == "3-point":
        A0, A1 = T1a - T2a, T1k - T2k  # Eq. 17: p2 (T1 - T2) - L1 G T2
        B0, B1 = g.L1 * G * T2a, g.L1 * G * T2k
    else:
        C1 = _c_f1(t1, mu_v)
        C2 = _c_f2(t1, t2, mu_v)
        A0, A1 = C1 * (T1a - T2a) - C2 * T2a, C1 * (T1k - T2k) - C2 * T2k  # Eq. 16
        B0, B1 = g.L1 * T2a * (C1 * G - C2), g.L1 * T2k * (C1 * G - C2)
    return ResidualCoefficients(grasp_type, t2, t1, A0, A1, B0, B1, ok)


#: Largest admissible magnitude of ``K / Ta`` [1 / rad], of ``p2`` [L] and of ``Ta`` [N m]
#: (beyond it the products in the residual overflow; physically meaningless anyway).
MAX_MAGNITUDE = 1e12


def _k_over_ta(K: ArrayLike, Ta: ArrayLike) -> NDArray[np.float64]:
    K = _arr("K", K, nonnegative=True)
    Ta = _arr("Ta", Ta, positive=True)
    with np.errstate(over="ignore"):
        k = K / Ta
    if not np.all(np.abs(k) <= MAX_MAGNITUDE):
        raise InvalidParameterError("K", f"K / Ta must not exceed {MAX_MAGNITUDE:g} in magnitude")
    return k


def equilibrium_residual(
    theta2: ArrayLike,
    p2: ArrayLike,
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    *,
    K: ArrayLike,
    Ta: ArrayLike = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
    strict: bool = True,
) -> NDArray[np.float64]:
    """Equilibrium residual ``Q(theta2, p2)`` [N m L].

    3-point: ``Q3 = p2 (T1 - T2) - L1 G T2 = p1 p2 F1`` (Eqs. 5, 9, 10, 17).
    4-point: ``Q4 = p1 p2 (F1 C_F1 + F2 C_F2)`` with ``p1 = L1 - p2`` (Eqs. 12-14, 16).
    5-point: ``Q5 = Ta (p2 - (L1 - L0))`` (Eq. 15).
    ``Q > 0`` moves the state towards smaller ``p2`` along its Eq. (18)
    trajectory (see :mod:`springgrasp.stability`).

    Parameters
    ----------
    theta2, p2 : array_like
        Grasp state [rad], [L]; broadcast together and with ``K``.
    K : array_like
        Spring stiffness [N m / rad].
    Ta : array_like
        Motor torque [N m], > 0.
    mu, grasp_type, geometry, r_obj, theta1_rule :
        See :func:`residual_coefficients`.
    strict : bool
        If True (default) raise :class:`~springgrasp.errors.LinkageError` where
        the linkage cannot close (or links a and b are parallel) at
        ``(theta1, theta2)``; if False return NaN there.

    Raises
    ------
    InvalidParameterError
        On invalid input (names the parameter).
    """
    t2 = _arr("theta2", theta2)
    p2 = _arr("p2", p2)
    if not np.all(np.abs(p2) <= MAX_MAGNITUDE):
        raise InvalidParameterError("p2", f"must not exceed {MAX_MAGNITUDE:g} in magnitude")
    k = _k_over_ta(K, Ta)
    Ta_a = _arr("Ta", Ta, positive=True)
    if not np.all(Ta_a <= MAX_MAGNITUDE):
        raise InvalidParameterError("Ta", f"must not exceed {MAX_MAGNITUDE:g} N m (the residual would overflow)")
    t2b, p2b, kb, Tab = np.broadcast_arrays(t2, p2, k, Ta_a)
    co = residual_coefficients(t2b.ravel(), geometry, grasp_type, mu=mu, r_obj=r_obj, theta1_rule=theta1_rule)
    if strict:
        _check_ok(co)
    A = co.A0 + co.A1 * kb.ravel()
    B = co.B0 + co.B1 * kb.ravel()
    return (Tab.ravel() * (A * p2b.ravel() - B)).reshape(t2b.shape)


def _check_ok(co: ResidualCoefficients) -> None:
    if not np.all(co.ok):
        j = int(np.flatnonzero(~co.ok)[0])
        raise LinkageError(
            "theta2",
            f"the linkage cannot close (or links a and b are parallel) at theta1 = {np.degrees(co.theta1[j]):.6g} deg, "
            f"theta2 = {np.degrees(co.theta2[j]):.6g} deg",
        )


def equilibrium_curve(
    theta2: ArrayLike,
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    *,
    K: ArrayLike,
    Ta: ArrayLike = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
    theta1_rule: Theta1Rule = None,
    strict: bool = True,
) -> NDArray[np.float64]:
    """Equilibrium position ``e(theta2)`` of the distal contact [L]
    (Eq. 15, 16 or 17), vectorised over ``theta2`` and ``K``.

    ``e = B / A`` from :func:`residual_coefficients`; ``+-inf`` where ``A = 0``
    (3-point: ``T1 = T2``, R = 1).  Where the linkage cannot close, raises
    :class:`~springgrasp.errors.LinkageError` (``strict=True``, default) or
    returns NaN (``strict=False``).

    Parameters
    ----------
    theta2 : array_like
        Distal joint angle [rad].
    K : array_like
        Spring stiffness [N m / rad]; broadcasts against ``theta2``.
    Ta : array_like
        Motor torque [N m], > 0.
    mu : float
        Friction coefficient (any sign, ``|mu| <= 100``).
    grasp_type : {"3-point", "4-point", "5-point"}
    geometry : FingerGeometry, optional
    r_obj : float
        Object radius [L] (enters through ``theta1``).
    theta1_rule : see :func:`grasp_theta1`
    strict : bool
        Raise :class:`~springgrasp.errors.LinkageError` where the linkage cannot close.
    Values outside ``[0, L2]`` are returned as computed; divide by ``L2`` for
    the paper's ``e / L2``.
    """
    t2 = _arr("theta2", theta2)
    k = _k_over_ta(K, Ta)
    t2b, kb = np.broadcast_arrays(t2, k)
    co = residual_coefficients(t2b.ravel(), geometry, grasp_type, mu=mu, r_obj=r_obj, theta1_rule=theta1_rule)
    if strict:
        _check_ok(co)
    A = co.A0 + co.A1 * kb.ravel()
    B = co.B0 + co.B1 * kb.ravel()
    with np.errstate(divide="ignore", invalid="ignore"):
        e = B / A
    e = np.where((A == 0) & (B == 0) & co.ok, 0.0, e)
    return e.reshape(t2b.shape)


# --------------------------------------------------------------------------- the paper's closed forms
def eq15_5point(geometry: FingerGeometry | None = None) -> float:
    """``e = L1 - L0`` (Eq. 15) [L].

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Default :data:`springgrasp.TABLE1`.
    """
    g = load_geometry(geometry)
    return g.L1 - g.L0  # Eq. 15


def _xy_tk(theta1, theta2, K, Ta, g):
    if not isinstance(g, FingerGeometry):
        raise InvalidParameterError("geometry", "Eqs. (16)-(17) as printed need the paper's linkage (J2 of Eq. 3b); "
                                                "use equilibrium_curve for any finger")
    pose = _solve_linkage(theta1, theta2, g, strict=False)
    X1, Y1, X2, Y2 = _j2_entries(pose, g)
    Tk = K * wrap_angle(pose.gamma - g.gamma0)  # Eq. 6
    return X1, Y1, X2, Y2, Tk


def eq16_4point(theta1: ArrayLike, theta2: ArrayLike, geometry: FingerGeometry | None = None, *, K: ArrayLike,
                Ta: ArrayLike = 1.0, mu: ArrayLike = 0.5) -> NDArray[np.float64]:
    """Eq. (16) as printed, with ``X1 .. Y2`` of Eq. (3b) [L]::

        e = L1 (C_F2 - C_F1 G) [Y1 Ta + (X1 + Y1) Tk]
            / ((Y2 C_F1 + Y1 C_F2) Ta + [(X2 + Y2) C_F1 + (X1 + Y1) C_F2] Tk)

    0/0 where links L1 and c are parallel (``theta2 = 60 deg`` for Table 1);
    use :func:`equilibrium_curve` for computation.

    Parameters
    ----------
    theta1, theta2 : array_like
        Finger pose [rad].
    K : array_like
        Spring stiffness [N m / rad].
    Ta : array_like
        Motor torque [N m], > 0.
    mu : array_like
        Friction coefficient.
    geometry : FingerGeometry, optional
    """
    g = load_geometry(geometry)
    t1, t2 = _arr("theta1", theta1), _arr("theta2", theta2)
    K, Ta, mu = _arr("K", K, nonnegative=True), _arr("Ta", Ta, positive=True), _arr("mu", mu)
    return _eq16_4point(t1, t2, K, Ta, mu, g)


def _eq16_4point(t1, t2, K, Ta, mu, g: FingerGeometry) -> NDArray[np.float64]:
    """Kernel of :func:`eq16_4point` (trusts its input)."""
    X1, Y1, X2, Y2, Tk = _xy_tk(t1, t2, K, Ta, g)
    G = _friction_lever(t2, mu)  # below Eq. 5
    C1 = _c_f1(t1, mu)  # Eq. 13
    C2 = _c_f2(t1, t2, mu)  # Eq. 14
    with np.errstate(divide="ignore", invalid="ignore"):
        return (g.L1 * (C2 - C1 * G) * (Y1 * Ta + (X1 + Y1) * Tk)
                / ((Y2 * C1 + Y1 * C2) * Ta + ((X2 + Y2) * C1 + (X1 + Y1) * C2) * Tk))  # Eq. 16


def eq17_3point(theta1: ArrayLike, theta2: ArrayLike, geometry: FingerGeometry | None = None, *, K: ArrayLike,
                Ta: ArrayLike = 1.0, mu: ArrayLike = 0.5) -> NDArray[np.float64]:
    """Eq. (17) as printed, with ``X1 .. Y2`` of Eq. (3b) [L]::

        e = -(L1 Y1 Ta + L1 (X1 + Y1) Tk) / (Y2 Ta + (X2 + Y2) Tk) * G

    Parameters
    ----------
    theta1, theta2 : array_like
        Finger pose [rad].
    K : array_like
        Spring stiffness [N m / rad].
    Ta : array_like
        Motor torque [N m], > 0.
    mu : array_like
        Friction coefficient.
    geometry : FingerGeometry, optional
    """
    g = load_geometry(geometry)
    t1, t2 = _arr("theta1", theta1), _arr("theta2", theta2)
    K, Ta, mu = _arr("K", K, nonnegative=True), _arr("Ta", Ta, positive=True), _arr("mu", mu)
    return _eq17_3point(t1, t2, K, Ta, mu, g)


def _eq17_3point(t1, t2, K, Ta, mu, g: FingerGeometry) -> NDArray[np.float64]:
    """Kernel of :func:`eq17_3point` (trusts its input)."""
    X1, Y1, X2, Y2, Tk = _xy_tk(t1, t2, K, Ta, g)
    G = _friction_lever(t2, mu)  # below Eq. 5
    with np.errstate(divide="ignore", invalid="ignore"):
        return -(g.L1 * Y1 * Ta + g.L1 * (X1 + Y1) * Tk) / (Y2 * Ta + (X2 + Y2) * Tk) * G  # Eq. 17


# --------------------------------------------------------------------------- trajectories (Eq. 18)
def trajectory_invariant(theta2: ArrayLike, p2: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Invariant of the self-adaptive motion ``C = p2^2 + 2 L1 p2 cos theta2``
    (Eq. 18) [L^2]; ``C = |O1 P|^2 - L1^2``.

    Parameters
    ----------
    theta2 : array_like
        Distal joint angle [rad].
    p2 : array_like
        Distal contact position [L].
    geometry : FingerGeometry, optional
    """
    g = load_geometry(geometry)
    t2 = _arr("theta2", theta2)
    p2 = _arr("p2", p2)
    return _trajectory_invariant(t2, p2, g.L1)


def _trajectory_invariant(t2: NDArray[np.float64], p2: NDArray[np.float64], L1: float, r: float = 0.0):
    """Kernel of :func:`trajectory_invariant` (trusts its input) [L^2].  With
    ``r > 0`` the invariant ``C_r = C - 2 L1 r sin theta2`` of a distal
    phalanx sliding on a fixed cylinder of radius ``r`` (the distance from O1
    to the cylinder's centre is constant); ``r = 0`` is Eq. (18)."""
    C = p2 * p2 + 2.0 * L1 * p2 * np.cos(t2)  # Eq. 18
    return C if r == 0.0 else C - 2.0 * L1 * r * np.sin(t2)


def trajectory(theta2: ArrayLike, C: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """Contact trajectory ``p2(theta2)`` with invariant ``C >= 0`` (Eq. 64 with
    ``C = p_i^2 + 2 p_i L1 cos theta_i``) [L]::

        p2 = -L1 cos theta2 + sqrt(L1^2 cos^2 theta2 + C)

    the branch with ``p2 >= 0``.  Increasing in ``theta2`` on ``[0, pi]``.

    Parameters
    ----------
    theta2 : array_like
        Distal joint angle [rad].
    C : array_like
        Invariant of the trajectory [L^2], >= 0.
    geometry : FingerGeometry, optional
    """
    g = load_geometry(geometry)
    t2 = _arr("theta2", theta2)
    C = _arr("C", C, nonnegative=True)
    c = g.L1 * np.cos(t2)
    return _traj(c, C)


def _traj(c: NDArray[np.float64], C: NDArray[np.float64]) -> NDArray[np.float64]:
    """``-c + sqrt(c^2 + C)`` without cancellation (``c = L1 cos theta2``)."""
    s = np.sqrt(c * c + C)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(c > 0, C / np.where(c > 0, c + s, 1.0), s - c)
    return out


def trajectory_through(theta2_i: ArrayLike, p2_i: ArrayLike, theta2: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """The trajectory through the initial state ``(theta2_i, p2_i)`` evaluated
    at ``theta2``: Eq. (18) solved for ``p2`` [L].

    Parameters
    ----------
    theta2_i, p2_i : array_like
        Initial state [rad], [L].
    theta2 : array_like
        Where to evaluate the trajectory [rad].
    geometry : FingerGeometry, optional

    Raises
    ------
    InvalidParameterError
        If the initial state has ``C < 0`` (outside the grasp-state domain, see
        :mod:`springgrasp.stability`).
    """
    theta2_i, p2_i = _arr("theta2_i", theta2_i), _arr("p2_i", p2_i)
    C = trajectory_invariant(theta2_i, p2_i, geometry)
    if np.any(C < 0):
        raise InvalidParameterError("p2_i", "initial state has C = p2^2 + 2 L1 p2 cos theta2 < 0 (contact nearer to O1 than O2 is)")
    return trajectory(theta2, C, geometry)


def trajectory_theta2_at(p2: ArrayLike, C: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """``theta2`` at which the trajectory ``C`` passes through ``p2 > 0`` [rad]:
    ``cos theta2 = (C - p2^2) / (2 L1 p2)``; NaN where it does not (``|cos theta2| > 1``).

    Parameters
    ----------
    p2 : array_like
        Distal contact position [L], > 0.
    C : array_like
        Invariant of the trajectory [L^2].
    geometry : FingerGeometry, optional
    """
    g = load_geometry(geometry)
    p2 = _arr("p2", p2, positive=True)
    C = _arr("C", C)
    cos = (C - p2 * p2) / (2.0 * g.L1 * p2)
    with np.errstate(invalid="ignore"):
        return np.where(np.abs(cos) <= 1.0, np.arccos(np.clip(cos, -1.0, 1.0)), np.nan)


def c_zero_trajectory(theta2: ArrayLike, geometry: FingerGeometry | None = None) -> NDArray[np.float64]:
    """The ``C = 0`` trajectory ``p2 = -2 L1 cos theta2`` (the last integral
    of Eq. 63), clipped below at 0 [L].

    Parameters
    ----------
    theta2 : array_like
        Distal joint angle [rad].
    geometry : FingerGeometry, optional
    """
    g = load_geometry(geometry)
    t2 = _arr("theta2", theta2)
    return np.maximum(0.0, -2.0 * g.L1 * np.cos(t2))

"""Fingers other than the paper's: the classic four-bar finger, a tendon finger and a
numeric transmission.

A finger is its phalanges ``L0, L1, L2`` [L], a transmission and a spring
(:class:`springgrasp.geometry.Finger`).  The metric of the paper needs of the
transmission only the joint torques per unit input,
``T1 = m11 Ta + m12 Tk`` and ``T2 = m21 Ta + m22 Tk`` with ``Tk = K Delta``
(Eq. 6), ``Delta`` the spring deflection.  By virtual work ``m_1j = dq1/dtheta_j``
(``q1`` the input coordinate conjugate to ``Ta``) and ``m_2j = -dDelta/dtheta_j``.
Eq. (11) becomes ``K = Ta (m21 - R m11) / (Delta (R m12 - m22))``
(:func:`springgrasp.statics.stiffness_for_transmission`).

* :class:`FourBarFinger`: the paper's linkage with ``d = 0`` (link a turns
  about the proximal joint O1; with phalanx 1 as frame, links a, b and c form a
  four-bar) and a torsion spring at the distal joint, ``Delta = theta2 -
  theta2_rest``: ``m11, m21`` are the paper's linkage's, ``m12 = 0``,
  ``m22 = -1``.  This is the classic finger of Birglen, Laliberte and Gosselin
  (2008).
* :class:`TendonFinger`: a tendon over a pulley of radius ``r1`` at the
  proximal joint and ``r2`` at the distal joint, the motor torque ``Ta`` on the
  proximal pulley (tendon tension ``Ta / r1``), a torsion spring at the distal
  joint: ``q1 = theta1 + (r2 / r1) theta2``, ``m11 = 1``, ``m21 = r2 / r1``,
  ``m12 = 0``, ``m22 = -1``.
* :class:`NumericFinger`: any transmission given by its input coordinate
  ``q1(theta1, theta2)`` and spring deflection ``Delta(theta1, theta2)``,
  differentiated by central differences; the reference of the tests.

Units: lengths [L]; angles [rad] (degrees where a name ends in ``_deg``); ``m_ij`` [1].
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np
from numpy.typing import NDArray

from ._validation import real_scalar
from .errors import InvalidParameterError
from .geometry import TABLE1, Finger, FingerGeometry, _fields_of, _Radians

__all__ = ["FourBarFinger", "TendonFinger", "NumericFinger"]


class _Record(Finger):
    """``replace``, ``to_dict`` and ``from_dict`` of a frozen dataclass finger."""

    def replace(self, **changes: Any) -> Any:
        """Return a copy with some fields changed (validated again)."""
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise InvalidParameterError(sorted(unknown)[0], f"is not a parameter of a {self.kind} finger")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """All fields and ``"type"`` as a JSON-serialisable ``dict`` (the keys of :meth:`from_dict`)."""
        return {"type": self.kind, **dataclasses.asdict(self)}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Any:
        """Build from a mapping of the fields (``"type"``, if present, must be this kind).

        Raises
        ------
        InvalidParameterError
            On an unknown key or an invalid value.
        """
        return cls(**_fields_of(cls, data, f"a parameter of a {cls.kind} finger", cls.kind))

    theta2_rest = _Radians("Rest angle of the distal-joint spring [rad].")

    @property
    def gamma0(self) -> float:
        """Rest angle of the spring [rad]; the spring angle of a distal-joint spring is ``theta2``."""
        return self.theta2_rest

    @property
    def _theta1_free(self) -> bool:
        return True


def _phalanges(obj: Any) -> None:
    for name in ("L0", "L1", "L2"):
        object.__setattr__(obj, name, real_scalar(name, getattr(obj, name), positive=True))


def _distal_spring(t2: NDArray[np.float64], rest: float, ok: NDArray[np.bool_]):
    """``m12 = 0``, ``m22 = -1`` and ``Delta = theta2 - theta2_rest`` of a torsion spring at the
    distal joint (NaN where not ``ok``)."""
    nan = np.where(ok, 1.0, np.nan)
    return np.zeros(t2.shape) * nan, -np.ones(t2.shape) * nan, (t2 - rest) * nan  # Eq. T3


@dataclass(frozen=True)
class FourBarFinger(_Record):
    """The classic four-bar finger: the paper's linkage with ``d = 0`` and a torsion spring
    at the distal joint.

    Parameters
    ----------
    L0, L1, L2 : float
        Palm half-width and phalanx lengths [L] (Table 1: 0.5, 1.5, 2).
    a, b, c : float
        Links of the four-bar: a (input, about O1), b (coupler), c (rigid with the
        distal phalanx, about O2) [L] (Table 1: 0.8, 1.1, 0.6).
    psi_deg : float
        Angle between link c and the distal phalanx [deg] (Table 1: 120).
    branch, psi_sign : {+1, -1}
        Assembly branch and side of link c, as in :class:`springgrasp.geometry.FingerGeometry`.
    theta2_rest_deg : float
        Rest angle of the distal spring, ``Tk = K (theta2 - theta2_rest)`` [deg].
        Default 180: the spring closes the distal joint at every grasp pose.  With
        the links of Table 1 the input alone gives ``m21 = T2 / T1`` below every
        R bound of Section 3.2 at the bounds' poses (``m21 < 0`` for ``theta2`` below
        about 88 deg), so a spring that resists flexion (rest 0) needs ``K < 0`` for
        every grasp type (tested); the paper's spring between links a and b
        closes the distal joint there too.

    Raises
    ------
    InvalidParameterError
        If a length is not finite and positive, an angle not finite, a sign not +-1.

    Notes
    -----
    ``m11, m21`` (Eq. T1) are those of the paper's linkage
    (:func:`springgrasp.equilibrium.transmission_torques` of :attr:`linkage`):
    with ``d = 0``, ``m11 = 1`` and ``m21 = 1 - L1 / s`` with ``s`` the signed
    distance from O1 along O1O2 of the point where line AB meets line O1O2
    (Birglen's transmission ratio, tested).  The spring (Eq. T3) gives
    ``m12 = 0``, ``m22 = -1``.
    """

    L0: float = TABLE1.L0
    L1: float = TABLE1.L1
    L2: float = TABLE1.L2
    a: float = TABLE1.a
    b: float = TABLE1.b
    c: float = TABLE1.c
    psi_deg: float = TABLE1.psi_deg
    branch: int = TABLE1.branch
    psi_sign: int = TABLE1.psi_sign
    theta2_rest_deg: float = 180.0

    kind = "four-bar"
    loadable = True

    def __post_init__(self) -> None:
        _phalanges(self)
        object.__setattr__(self, "theta2_rest_deg", real_scalar("theta2_rest_deg", self.theta2_rest_deg))
        object.__setattr__(self, "linkage", FingerGeometry(
            L0=self.L0, L1=self.L1, L2=self.L2, a=self.a, b=self.b, c=self.c, d=0.0, psi_deg=self.psi_deg,
            branch=self.branch, psi_sign=self.psi_sign))
        # the linkage validated a, b, c, psi_deg and the signs
        for name in ("a", "b", "c", "psi_deg", "branch", "psi_sign"):
            object.__setattr__(self, name, getattr(self.linkage, name))

    def _transmission(self, t1, t2):
        from .kinematics import _linkage_transmission

        m11, _, m21, _, _, ok = _linkage_transmission(t1, t2, self.linkage)  # Eq. T1
        m12, m22, dgamma = _distal_spring(np.broadcast_to(t2, ok.shape), self.theta2_rest, ok)
        return m11, m12, m21, m22, dgamma, ok


@dataclass(frozen=True)
class TendonFinger(_Record):
    """A tendon finger: one tendon over pulleys at both joints and a torsion spring at the
    distal joint.

    Parameters
    ----------
    r1, r2 : float
        Pulley radii at the proximal and the distal joint [L].  The motor torque
        ``Ta`` acts on the proximal pulley (tension ``Ta / r1``).
    L0, L1, L2 : float
        Palm half-width and phalanx lengths [L] (Table 1: 0.5, 1.5, 2).
    theta2_rest_deg : float
        Rest angle of the distal spring, ``Tk = K (theta2 - theta2_rest)`` [deg]; default 0.

    Raises
    ------
    InvalidParameterError
        If a length or radius is not finite and positive, or the rest angle is not finite.

    Notes
    -----
    The tendon's length changes by ``r1 dtheta1 + r2 dtheta2``, so the input
    coordinate is ``q1 = theta1 + (r2 / r1) theta2`` and (Eq. T2)
    ``m11 = 1``, ``m21 = r2 / r1``; the spring (Eq. T3) gives ``m12 = 0``,
    ``m22 = -1``.  Regular at every pose.  With a negligible spring the
    3-point equilibrium (Eq. 17) is ``p2 = L1 G r2 / (r1 - r2)``.
    """

    r1: float
    r2: float
    L0: float = TABLE1.L0
    L1: float = TABLE1.L1
    L2: float = TABLE1.L2
    theta2_rest_deg: float = 0.0

    kind = "tendon"
    loadable = True

    def __post_init__(self) -> None:
        for name in ("r1", "r2"):
            object.__setattr__(self, name, real_scalar(name, getattr(self, name), positive=True))
        _phalanges(self)
        object.__setattr__(self, "theta2_rest_deg", real_scalar("theta2_rest_deg", self.theta2_rest_deg))

    def _transmission(self, t1, t2):
        ok = np.isfinite(t1) & np.isfinite(t2)
        nan = np.where(ok, 1.0, np.nan)
        m11 = np.ones(ok.shape) * nan  # Eq. T2
        m21 = np.full(ok.shape, self.r2 / self.r1) * nan  # Eq. T2
        m12, m22, dgamma = _distal_spring(np.broadcast_to(t2, ok.shape), self.theta2_rest, ok)
        return m11, m12, m21, m22, dgamma, ok


@dataclass(frozen=True)
class NumericFinger(Finger):
    """A finger given by its input coordinate and spring deflection as functions of the pose,
    differentiated numerically: the reference transmission of the tests.

    Parameters
    ----------
    input_angle : callable
        ``q1(theta1, theta2)`` [rad], vectorised over float arrays: the input
        coordinate conjugate to the motor torque ``Ta`` (e.g. ``phi1`` of a loop
        closure, or ``theta1 + (r2 / r1) theta2`` of a tendon).  NaN where the
        transmission cannot be assembled.
    deflection : callable
        ``Delta(theta1, theta2)`` [rad], vectorised: the spring deflection,
        ``Tk = K Delta`` (Eq. 6).
    L0, L1, L2 : float
        Palm half-width and phalanx lengths [L] (Table 1: 0.5, 1.5, 2).
    step : float
        Step of the central differences [rad], default 1e-6.

    Raises
    ------
    InvalidParameterError
        If a callable is not callable, a length not finite and positive, or the
        step not finite and positive.

    Notes
    -----
    ``m_1j = (q1(theta + h e_j) - q1(theta - h e_j)) / (2 h)`` and
    ``m_2j = -(Delta(theta + h e_j) - Delta(theta - h e_j)) / (2 h)``
    (virtual work), truncation error of order ``h^2``, round-off of order
    ``eps / h``.
    """

    input_angle: Callable[[NDArray[np.float64], NDArray[np.float64]], Any]
    deflection: Callable[[NDArray[np.float64], NDArray[np.float64]], Any]
    L0: float = TABLE1.L0
    L1: float = TABLE1.L1
    L2: float = TABLE1.L2
    step: float = 1e-6

    kind = "numeric"

    def __post_init__(self) -> None:
        for name in ("input_angle", "deflection"):
            if not callable(getattr(self, name)):
                raise InvalidParameterError(name, "must be a callable (theta1, theta2) -> angle [rad]")
        _phalanges(self)
        object.__setattr__(self, "step", real_scalar("step", self.step, positive=True))

    gamma0 = 0.0

    def to_dict(self) -> dict[str, Any]:
        """``type``, the phalanges, the step and the names of the two callables."""
        return {"type": self.kind, "L0": self.L0, "L1": self.L1, "L2": self.L2, "step": self.step,
                "input_angle": getattr(self.input_angle, "__name__", repr(self.input_angle)),
                "deflection": getattr(self.deflection, "__name__", repr(self.deflection))}

    def _call(self, fn, t1, t2) -> NDArray[np.float64]:
        return np.broadcast_to(np.asarray(fn(t1, t2), dtype=float), t1.shape)

    def _transmission(self, t1, t2):
        t1, t2 = np.broadcast_arrays(np.asarray(t1, dtype=float), np.asarray(t2, dtype=float))
        h = self.step
        q, D = self.input_angle, self.deflection
        with np.errstate(invalid="ignore"):
            m11 = (self._call(q, t1 + h, t2) - self._call(q, t1 - h, t2)) / (2 * h)
            m21 = (self._call(q, t1, t2 + h) - self._call(q, t1, t2 - h)) / (2 * h)
            m12 = -(self._call(D, t1 + h, t2) - self._call(D, t1 - h, t2)) / (2 * h)
            m22 = -(self._call(D, t1, t2 + h) - self._call(D, t1, t2 - h)) / (2 * h)
            dgamma = self._call(D, t1, t2)
        ok = np.isfinite(m11) & np.isfinite(m12) & np.isfinite(m21) & np.isfinite(m22) & np.isfinite(dgamma)
        nan = np.where(ok, 1.0, np.nan)
        return m11 * nan, m12 * nan, m21 * nan, m22 * nan, dgamma * nan, ok

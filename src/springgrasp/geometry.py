"""Finger geometry: Table 1 of the paper plus every parameter it leaves unstated.

The paper (Section 2, Fig. 1, Table 1) gives the palm half-width ``L0``, the
phalanx lengths ``L1`` and ``L2``, the links ``a``, ``b``, ``c``, the constant
angle ``psi`` between link ``c`` and the distal phalanx and the spring's rest
angle ``gamma0``.  It does not give the fixed link ``d`` and its angle
``alpha``, the assembly branch of the a-b dyad, how ``psi`` enters the
absolute angle ``phi3`` of link ``c``, nor the zero and sign of ``gamma``.
Each of those is an explicit field of :class:`FingerGeometry` with a default
that is justified in its description below.

Conventions (all angles in the finger's frame, origin at the proximal joint
O1, x axis along the palm pointing away from the symmetry line, angles
counter-clockwise):

* ``theta1`` is the angle of the proximal phalanx from the x axis, so
  ``phi4 = theta1`` (the vector L1 of Eq. 4 runs from O1 to the distal joint
  O2).
* ``phi3 = theta1 + theta2 + psi_sign * psi - pi``: the vector
  ``c e^{i phi3}`` of the loop ``d e^{i alpha} + a e^{i phi1} + b e^{i phi2}
  + c e^{i phi3} = L1 e^{i phi4}`` ends at O2, so the arm of link c seen from
  O2 points along ``phi3 + pi``; it makes the angle ``psi`` with the distal
  phalanx (Fig. 1: "link c and phalange L2 are bounded together with a
  constant angle psi").  ``psi_sign`` says on which side.
* ``gamma = gamma_sign * (phi2 - phi1) + gamma_offset``, wrapped to
  ``(-pi, pi]``.  With ``gamma_sign = +1`` the paper's ``T_k = K (gamma -
  gamma0)`` (Eq. 6) is a restoring torque: the input ``q2 = phi1 - phi2`` of
  ``J3`` (Eq. 3c) is conjugate to ``T_k``, and ``-dV/dq2 = +K (gamma -
  gamma0)`` for ``V = K (gamma - gamma0)^2 / 2``.

Units: the lengths ``L0, L1, L2, a, b, c, d`` are in one unit L of the user's choice (Table 1 uses it);
the fields ending in ``_deg`` are in degrees, the derived angles (``psi``, ``alpha``, ``gamma0``) in rad.
"""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from os import PathLike
from typing import Any, Mapping

from ._validation import real_scalar
from .errors import InvalidParameterError

__all__ = ["Finger", "FingerGeometry", "TABLE1", "load_geometry"]

_LENGTHS = ("L0", "L1", "L2", "a", "b", "c")


#: Finger kinds that a geometry file names by its ``"type"``, registered by their classes.
_KINDS: dict[str, type] = {}


class Finger:
    """A two-phalanx underactuated finger: phalanges, transmission and spring.

    Everything downstream of the joint torques (the R bounds, the equilibrium
    residuals of Eqs. 15-17, the stability area of Eq. 63, the design) needs
    of a finger only its phalanges ``L0, L1, L2`` [L] and its transmission:
    the joint torques per unit input at a pose,

    ``T1 = m11 Ta + m12 Tk``, ``T2 = m21 Ta + m22 Tk`` with ``Tk = K Delta``,

    ``Delta`` the spring deflection [rad] (Eq. 6 for the paper's finger).  By
    virtual work ``m_1j = dq1/dtheta_j`` for the input coordinate ``q1``
    conjugate to ``Ta`` and ``m_2j = -dDelta/dtheta_j`` (the spring torque
    ``Tk`` opposes the deflection).  Subclasses implement
    :meth:`_transmission`; the kinds are :class:`FingerGeometry` (the paper's),
    :class:`springgrasp.fingers.FourBarFinger`,
    :class:`springgrasp.fingers.TendonFinger` and
    :class:`springgrasp.fingers.NumericFinger`.
    """

    #: Name of the kind in a geometry file (``"type"`` key).
    kind: str = ""
    #: The paper's a-b-c linkage of the finger (a :class:`FingerGeometry`), or None: the paper's
    #: finger is its own, a four-bar finger's has ``d = 0``, a tendon finger has none.
    linkage: "FingerGeometry | None" = None
    #: The spring sits between links a and b (the paper's, Eq. 6, its deflection ``gamma - gamma0``);
    #: else at the distal joint (Eq. T3, its deflection ``theta2 - theta2_rest``).
    spring_between_links: bool = False
    L0: float
    L1: float
    L2: float

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if cls.__dict__.get("loadable", False):  # a kind that a geometry file can name by "type"
            _KINDS[cls.kind] = cls

    def _transmission(self, t1: Any, t2: Any) -> tuple:
        """``m11, m12, m21, m22, dgamma, ok`` at the poses ``(t1, t2)`` [rad] (float arrays,
        broadcast together; trusted input): the joint torques per unit input [1], the
        spring deflection ``Delta`` [rad] and where the transmission is regular (NaN elsewhere);
        public as :func:`springgrasp.equilibrium.transmission_torques`."""
        raise NotImplementedError

    @property
    def _theta1_free(self) -> bool:
        """The transmission does not depend on ``theta1`` (then neither does the 3-point residual)."""
        return False
_ANGLES = ("psi_deg", "alpha_deg", "gamma0_deg", "gamma_offset_deg")


class _Radians:
    """A read-only attribute ``name``: the field ``name_deg`` [deg] in [rad]."""

    def __init__(self, doc: str | None = None):
        self.doc = doc

    def __set_name__(self, owner: type, name: str) -> None:
        self.field = f"{name}_deg"
        self.__doc__ = self.doc or f"``{name}`` [rad]."

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        return self if obj is None else math.radians(getattr(obj, self.field))
_SIGNS = ("branch", "psi_sign", "gamma_sign")


@dataclass(frozen=True)
class FingerGeometry(Finger):
    """Immutable, validated geometry of the paper's finger (Fig. 1, Table 1).

    The spring sits between links a and b (Eq. 6); its transmission (``_transmission``, public
    as :func:`springgrasp.equilibrium.transmission_torques`) is the linkage's kinematics
    differentiated: :mod:`springgrasp.kinematics` defines it and sets it on this class, since
    the kinematics is built on the geometry and not the other way round.

    Parameters
    ----------
    L0 : float
        Palm half-width: distance from the symmetry line to the proximal joint
        O1 [L].  Table 1: 0.5.
    L1 : float
        Proximal phalanx length O1-O2 [L].  Table 1: 1.5.
    L2 : float
        Distal phalanx length [L].  Table 1: 2.
    a, b, c : float
        Link lengths of the actuation mechanism (Fig. 1) [L].
        Table 1: 0.8, 1.1, 0.6.
    d : float
        Fixed link from O1 to the pivot of link ``a`` [L].  Not in
        the paper.  Default 0 (link ``a`` coaxial with the proximal joint): the
        paper's statement that ``gamma`` is a function of ``theta2`` alone
        (end of Section 3) holds only then, and then ``X1 + Y1 = X2 + Y2 = 1``
        and ``T1 = Ta``.
    psi_deg : float
        Constant angle between link ``c`` and the distal phalanx [deg].
        Table 1: 120.
    alpha_deg : float
        Direction of the fixed link ``d`` from the x axis [deg].  Not in the
        paper; irrelevant when ``d = 0``.  Default 0.
    gamma0_deg : float
        Rest angle of the spring, ``T_k = K (gamma - gamma0)`` (Eq. 6) [deg].
        Table 1: 90.
    branch : {+1, -1}
        Assembly branch of the a-b dyad: sign of the cross product
        ``(A - M) x (B - A)`` of links a and b.  Not in the paper.  Default
        +1, the branch on which the Table 1 linkage closes at every pose that
        Section 5 uses (see :mod:`springgrasp.kinematics`).
    psi_sign : {+1, -1}
        Side on which link c leaves the distal phalanx:
        ``phi3 = theta1 + theta2 + psi_sign * psi - 180 deg``.  Not in the
        paper.  Default +1.
    gamma_sign : {+1, -1}
        ``gamma = gamma_sign * (phi2 - phi1) + gamma_offset``.  Default +1
        (restoring spring for positive ``K``; see the module docstring).
    gamma_offset_deg : float
        Zero of ``gamma`` [deg].  Default 0: ``gamma`` is the direction of
        link b measured from link a.

    Raises
    ------
    InvalidParameterError
        If a length is not finite and positive (``d`` may be 0), an angle is
        not finite, or a sign is not +1 or -1.
    """

    L0: float = 0.5
    L1: float = 1.5
    L2: float = 2.0
    a: float = 0.8
    b: float = 1.1
    c: float = 0.6
    d: float = 0.0
    psi_deg: float = 120.0
    alpha_deg: float = 0.0
    gamma0_deg: float = 90.0
    branch: int = 1
    psi_sign: int = 1
    gamma_sign: int = 1
    gamma_offset_deg: float = 0.0

    def __post_init__(self) -> None:
        for name in _LENGTHS:
            object.__setattr__(self, name, real_scalar(name, getattr(self, name), positive=True))
        object.__setattr__(self, "d", real_scalar("d", self.d, nonnegative=True))
        for name in _ANGLES:
            object.__setattr__(self, name, real_scalar(name, getattr(self, name)))
        for name in _SIGNS:
            v = getattr(self, name)
            if isinstance(v, bool) or v not in (1, -1):
                raise InvalidParameterError(name, f"must be +1 or -1, got {v!r}")
            object.__setattr__(self, name, int(v))

    kind = "paper"
    loadable = True
    spring_between_links = True

    @property
    def linkage(self) -> "FingerGeometry":
        """The finger's own linkage (Fig. 1)."""
        return self

    @property
    def _theta1_free(self) -> bool:
        return self.d == 0

    # ------------------------------------------------------------------ angles
    psi = _Radians()
    alpha = _Radians()
    gamma0 = _Radians()
    gamma_offset = _Radians()

    @property
    def phi3_offset(self) -> float:
        """Constant ``phi3 - (theta1 + theta2) = psi_sign * psi - pi`` [rad]."""
        return self.psi_sign * self.psi - math.pi

    # ------------------------------------------------------------------ I/O
    def replace(self, **changes: Any) -> "FingerGeometry":
        """Return a copy with some fields changed (validated again)."""
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            name = sorted(unknown)[0]
            raise InvalidParameterError(name, "is not a geometry parameter")
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, float | int]:
        """All fields as a JSON-serialisable ``dict`` (the keys of :meth:`from_dict`)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "FingerGeometry":
        """Build from a mapping with the keys ``L0, L1, L2, a, b, c, d, psi_deg,
        alpha_deg, gamma0_deg`` and optionally the convention keys ``branch,
        psi_sign, gamma_sign, gamma_offset_deg``.  Missing keys take the
        defaults (Table 1 and the documented conventions).

        Raises
        ------
        InvalidParameterError
            On an unknown key or an invalid value.
        """
        return cls(**_fields_of(cls, data, "a geometry parameter"))

    @classmethod
    def from_json(cls, path: str | PathLike[str]) -> "FingerGeometry":
        """Load from a JSON file (see :meth:`from_dict` for the keys).

        Raises
        ------
        InvalidParameterError
            If the file cannot be read, is not valid JSON, or holds invalid values.
        """
        return cls.from_dict(_read_json(path))


def _fields_of(cls: type, data: Any, what: str, kind: str | None = None) -> dict[str, Any]:
    """``data``, a mapping of the fields of the dataclass ``cls``, as a dict; with ``kind`` its
    ``"type"`` (if given) must be ``kind`` and is dropped.  Raises InvalidParameterError naming an
    unknown key (``"is not {what}"``)."""
    if not isinstance(data, Mapping):
        raise InvalidParameterError("geometry", "must be a JSON object (mapping of names to numbers)")
    data = dict(data)
    if kind is not None and data.pop("type", kind) != kind:
        raise InvalidParameterError("type", f"must be {kind!r} for a {cls.__name__}")
    names = {f.name for f in dataclasses.fields(cls)}
    for key in data:
        if key not in names:
            raise InvalidParameterError(str(key), f"is not {what} (known: {', '.join(sorted(names))})")
    return data


def _read_json(path: "str | PathLike[str]") -> Any:
    """The JSON value in the file ``path``; an unreadable or invalid file names ``geometry``."""
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except OSError as exc:
        raise InvalidParameterError("geometry", f"cannot read file {str(path)!r}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise InvalidParameterError("geometry", f"file {str(path)!r} is not valid JSON: {exc.msg} (line {exc.lineno})") from None


#: Table 1 of the paper with the documented defaults for the unstated parameters.
TABLE1 = FingerGeometry()


def _finger_class(kind: Any) -> type:
    if kind not in _KINDS:
        raise InvalidParameterError("type", f"unknown finger type {kind!r} (known: {', '.join(_KINDS)})")
    return _KINDS[kind]


def _from_mapping(data: Mapping[str, Any]) -> Finger:
    data = dict(data)
    kind = data.pop("type", "paper")
    return _finger_class(kind).from_dict(data)


def load_geometry(source: "Finger | Mapping[str, Any] | str | PathLike[str] | None" = None) -> Finger:
    """Coerce ``source`` to a finger (:class:`Finger`).

    ``None`` gives :data:`TABLE1`; a finger is returned as it is; a mapping (or
    the JSON object of a file) is built by its ``"type"``: ``"paper"`` (the
    default when there is no ``"type"``) through :meth:`FingerGeometry.from_dict`,
    ``"four-bar"`` through :meth:`springgrasp.fingers.FourBarFinger.from_dict`,
    ``"tendon"`` through :meth:`springgrasp.fingers.TendonFinger.from_dict`.

    Parameters
    ----------
    source : Finger, mapping, str, path-like or None, optional
        A finger itself, a mapping of its fields (lengths [L], angles [deg],
        optionally ``"type"``), or the path of a JSON file with those keys;
        None gives :data:`TABLE1`.

    Returns
    -------
    Finger

    Raises
    ------
    InvalidParameterError
        If ``source`` has another type, names an unknown finger ``"type"`` or
        holds invalid values.
    """
    if source is None:
        return TABLE1
    if isinstance(source, Finger):
        return source
    if isinstance(source, Mapping):
        return _from_mapping(source)
    if isinstance(source, (str, PathLike)):
        data = _read_json(source)
        if not isinstance(data, Mapping):
            raise InvalidParameterError("geometry", "must be a JSON object (mapping of names to numbers)")
        return _from_mapping(data)
    raise InvalidParameterError("geometry", f"must be a finger (FingerGeometry, FourBarFinger, TendonFinger, ...), "
                                            f"a mapping or a JSON path, got {type(source).__name__}")

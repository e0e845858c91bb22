"""Input validation at the public boundary (private).

One rule for the whole library: a numeric parameter is a real number or an
array of real numbers (Python ``int``/``float``, NumPy integer or floating
scalars and arrays, or sequences of those).  Everything else -- strings,
bytes, booleans, complex numbers, ``None`` -- is rejected, and so are NaN and
infinities, always with the same :class:`~springgrasp.errors.InvalidParameterError`
message naming the parameter.  Public functions call these once on entry and
hand the normalised values to private kernels that trust them.

Messages (``<name>: <condition>``):

* ``must be a real number or array of real numbers, got <repr>``
* ``must be finite (got NaN or infinity)``
* ``must be > 0, got <element>`` / ``must be >= 0, got <element>``
* ``must be a scalar`` (:func:`real_scalar`)
* ``must be a non-empty list of numbers`` (:func:`real_list`)
* ``must be an integer >= <lo>, got <repr>`` (:func:`int_arg`)
* ``must be one of <a>, <b>, ..., got <repr>`` (:func:`choice_arg`)
* ``must be two numbers LO HI`` / ``LO must not exceed HI, got ...`` (:func:`range_arg`)
"""
from __future__ import annotations

from typing import Any, Iterable, Sequence

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidParameterError

__all__ = ["real_array", "real_scalar", "real_list", "int_arg", "choice_arg", "range_arg"]


def _not_real(name: str, value: Any) -> InvalidParameterError:
    return InvalidParameterError(name, f"must be a real number or array of real numbers, got {value!r}")


def real_array(
    name: str,
    value: Any,
    *,
    positive: bool = False,
    nonnegative: bool = False,
    finite: bool = True,
) -> NDArray[np.float64]:
    """``value`` as a finite float array, or an error naming ``name``.

    Parameters
    ----------
    name : str
        Parameter name used in the error.
    value : array_like
        Real number(s): int, float, NumPy integer/floating scalars or arrays,
        or (nested) sequences of them.
    positive, nonnegative : bool
        Require every element ``> 0`` / ``>= 0``.
    finite : bool, default True
        Reject NaN and infinities.  Only quantities computed by the library
        that are NaN or infinite by definition at some poses (the spring angle
        where the linkage does not close, the entries of J2 at its pole, the
        joint torques there) pass ``finite=False``; the type rule is the same.

    Returns
    -------
    ndarray of float64

    Raises
    ------
    InvalidParameterError
        See the module docstring for the messages.
    """
    if isinstance(value, (str, bytes, bool, np.bool_)) or value is None:
        raise _not_real(name, value)
    try:
        raw = np.asarray(value)
    except Exception:  # ragged sequences and exotic array-likes
        raise _not_real(name, value) from None
    kind = raw.dtype.kind
    if isinstance(value, (list, tuple)) and kind in "iuf" and any(
            isinstance(v, (bool, np.bool_)) for v in np.asarray(value, dtype=object).flat):
        raise _not_real(name, value)  # NumPy would read True as 1.0
    if kind == "O":
        if not all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))
                   for v in raw.flat):
            raise _not_real(name, value)
        raw = raw.astype(float)
    elif kind not in "iuf":
        raise _not_real(name, value)
    arr = raw.astype(np.float64, copy=False)
    if finite and not np.all(np.isfinite(arr)):
        raise InvalidParameterError(name, "must be finite (got NaN or infinity)")
    if positive and not np.all(arr > 0):
        raise InvalidParameterError(name, f"must be > 0, got {float(arr[arr <= 0].flat[0])!r}")
    if nonnegative and not np.all(arr >= 0):
        raise InvalidParameterError(name, f"must be >= 0, got {float(arr[arr < 0].flat[0])!r}")
    return arr


def real_scalar(name: str, value: Any, *, positive: bool = False, nonnegative: bool = False,
                finite: bool = True) -> float:
    """``value`` as a finite Python float (a 0-d input), or an error naming ``name``.

    Parameters
    ----------
    name : str
        Parameter name used in the error.
    value : float
        A real number (see :func:`real_array`).
    positive, nonnegative : bool
        Require ``> 0`` / ``>= 0``.
    finite : bool, default True
        Reject NaN and infinities (see :func:`real_array`).

    Returns
    -------
    float
    """
    arr = real_array(name, value, positive=positive, nonnegative=nonnegative, finite=finite)
    if arr.ndim != 0:
        raise InvalidParameterError(name, "must be a scalar")
    return float(arr)


def real_list(name: str, value: Any, *, positive: bool = False, nonnegative: bool = False) -> NDArray[np.float64]:
    """``value`` (any iterable of real numbers, e.g. a generator) as a non-empty 1-D float array.

    Parameters
    ----------
    name : str
        Parameter name used in the error.
    value : iterable of float
        Real numbers (see :func:`real_array`); a single number counts as a list of one.
    positive, nonnegative : bool
        Require every element ``> 0`` / ``>= 0``.

    Returns
    -------
    ndarray of float64, shape (n,), n >= 1

    Raises
    ------
    InvalidParameterError
        As :func:`real_array`, or ``must be a non-empty list of numbers``.
    """
    if not isinstance(value, (str, bytes, np.ndarray, list, tuple)) and isinstance(value, Iterable):
        value = list(value)  # generators, dict views, ranges
    arr = np.atleast_1d(real_array(name, value, positive=positive, nonnegative=nonnegative))
    if arr.ndim != 1 or arr.size == 0:
        raise InvalidParameterError(name, "must be a non-empty list of numbers")
    return arr


def int_arg(name: str, value: Any, lo: int) -> int:
    """``value`` as an ``int >= lo`` (booleans and floats rejected).

    Parameters
    ----------
    name : str
        Parameter name used in the error.
    value : int
        The value to check.
    lo : int
        Smallest admissible value.

    Returns
    -------
    int
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < lo:
        raise InvalidParameterError(name, f"must be an integer >= {lo}, got {value!r}")
    return int(value)


def choice_arg(name: str, value: Any, choices: Sequence[str]) -> str:
    """``value`` if it is one of ``choices``.

    Parameters
    ----------
    name : str
        Parameter name used in the error.
    value : str
        The value to check.
    choices : sequence of str
        The admissible values.

    Returns
    -------
    str
    """
    if not isinstance(value, str) or value not in choices:
        raise InvalidParameterError(name, f"must be one of {', '.join(choices)}, got {value!r}")
    return value


def range_arg(name: str, value: Any, *, positive: bool = False, nonnegative: bool = False) -> tuple[float, float]:
    """``value`` as a pair ``(lo, hi)`` with ``lo <= hi``.

    Parameters
    ----------
    name : str
        Parameter name used in the error.
    value : sequence of two floats
        The range.
    positive, nonnegative : bool
        Require ``lo > 0`` / ``lo >= 0``.

    Returns
    -------
    (float, float)
    """
    arr = real_array(name, value)
    if arr.shape != (2,):
        raise InvalidParameterError(name, "must be two numbers LO HI")
    lo, hi = float(arr[0]), float(arr[1])
    if lo > hi:
        raise InvalidParameterError(name, f"LO must not exceed HI, got {lo:g} > {hi:g}")
    if positive and not lo > 0:
        raise InvalidParameterError(name, f"must be > 0, got {lo:g}")
    if nonnegative and not lo >= 0:
        raise InvalidParameterError(name, f"must be >= 0, got {lo:g}")
    return lo, hi

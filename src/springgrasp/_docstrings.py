"""Numpydoc sections that several public functions share (their parameters, their result), written
once and appended to each function's docstring, so that ``help()`` and the documentation show the
whole docstring of every function."""
from __future__ import annotations

import inspect
import re
import textwrap
from typing import Callable, TypeVar

__all__ = ["with_sections", "with_parameters", "PARAMETERS"]

F = TypeVar("F", bound=Callable)


def with_sections(*sections: str) -> Callable[[F], F]:
    """A decorator appending ``sections`` (numpydoc text, any common indentation) to the docstring.

    Parameters
    ----------
    *sections : str
        E.g. a ``Parameters`` and a ``Returns`` section.

    Returns
    -------
    callable
        The decorator; it returns the function itself.
    """
    text = "\n\n".join(textwrap.dedent(s).strip("\n") for s in sections)

    def decorate(fn: F) -> F:
        fn.__doc__ = inspect.cleandoc(fn.__doc__ or "") + "\n\n" + text + "\n"
        return fn

    return decorate


#: The numpydoc entries of the parameters that many public functions share, written once.
PARAMETERS: dict[str, str] = {
    "geometry": "geometry : FingerGeometry or None\n    ``None`` takes :data:`springgrasp.TABLE1`.",
    "finger": "geometry : Finger\n    Any finger.",
    "grasp_type": 'grasp_type : {"3-point", "4-point"}\n    Plane.',
    "theta2": "theta2 : array_like\n    Distal joint angle [rad].",
    "K": "K : float\n    Spring stiffness [N m/rad].",
    "Ta": "Ta : float\n    Motor torque [N m].",
    "mu": "mu : float\n    Friction coefficient.",
    "r_obj": "r_obj : float\n    Object radius [L].",
}

_MARK = re.compile(r"^(?P<indent>[ \t]*)<<(?P<names>[\w, ]+)>>[ \t]*$", re.M)


def with_parameters(fn: F) -> F:
    """A decorator filling the lines ``<<name, name, ...>>`` of the docstring with the shared
    :data:`PARAMETERS` entries of those names (at the line's indentation).

    Parameters
    ----------
    fn : callable
        A function or class whose docstring holds such lines.

    Returns
    -------
    callable
        ``fn`` itself, its docstring filled.

    Raises
    ------
    KeyError
        If a name has no shared entry.
    """
    def fill(m: re.Match) -> str:
        ind = m.group("indent")
        entries = [PARAMETERS[n.strip()] for n in m.group("names").split(",")]
        return "\n".join(ind + line if line else line for e in entries for line in e.split("\n"))

    fn.__doc__ = _MARK.sub(fill, fn.__doc__ or "")
    return fn

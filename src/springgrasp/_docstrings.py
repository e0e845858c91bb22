"""Numpydoc sections that several public functions share (their parameters, their result), written
once and appended to each function's docstring, so that ``help()`` and the documentation show the
whole docstring of every function."""
from __future__ import annotations

import inspect
import textwrap
from typing import Callable, TypeVar

__all__ = ["with_sections"]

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

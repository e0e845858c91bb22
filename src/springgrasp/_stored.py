"""The files stored with the package in ``springgrasp/data``, and the raw campaign records
stored in the repository's ``data/records`` (private).

Every file the library reads is listed in :data:`STORED` with the command that
writes it.  The wheel ships the inputs and the documents the public loaders
return (``springgrasp/data``; ``pyproject.toml``, package-data); the records of
the simulated campaigns (JSON lines, :data:`RECORDS`) stay in a checkout of the
repository (:data:`RECORDS_DIR`), from which the documents were written.  A
loader that finds one missing raises
:func:`missing_file`: a :class:`FileNotFoundError` naming the path and that
command, never an empty result.  Every JSON document is read by
:func:`read_document`; the loaders of the documents are made by
:func:`document_loader`.
"""
from __future__ import annotations

import json
import textwrap
from os import PathLike
from pathlib import Path
from typing import Any, Callable

__all__ = ["DATA_DIR", "RECORDS_DIR", "STORED", "RECORDS", "stored_path", "is_stored", "missing_file", "read_document", "document_loader"]

#: Directory of the stored files inside the installed package.
DATA_DIR = Path(__file__).resolve().parent / "data"
#: Directory of the campaign records in a checkout of the repository (``data/records``; not in the wheel).
RECORDS_DIR = Path(__file__).resolve().parents[2] / "data" / "records"

#: File name -> command (run from the repository's top level) that regenerates it.
STORED = {
    "paper_values.json": "none: the values are typed from the paper (Section 5); restore the file with "
                         "`git checkout -- src/springgrasp/data/paper_values.json`",
    "reproduction.json": "python scripts/search_conventions.py",
    "convention_search.json": "python scripts/search_conventions.py",
    "reproduction_design.json": "python scripts/make_design_table.py",
    "sim_campaign.json": "python scripts/sim_campaign.py",
    "sim_area_records.jsonl": "python scripts/sim_area_campaign.py",
    "sim_area_fourbar_records.jsonl": "python scripts/fingers_sim_area.py --finger four-bar --setup free fixed",
    "sim_area_fourbar_setups.jsonl": "python scripts/fingers_sim_area.py --finger four-bar --setup palm",
    "sim_area_fourbar_pymunk_records.jsonl": "python scripts/fingers_sim_area.py --finger four-bar --setup pymunk",
    "sim_area_fourbar.json": "python scripts/fingers_sim_area.py --finger four-bar --analyse",
    "sim_area_tendon_records.jsonl": "python scripts/fingers_sim_area.py --finger tendon --setup free fixed",
    "sim_area_tendon_setups.jsonl": "python scripts/fingers_sim_area.py --finger tendon --setup palm",
    "sim_area_tendon.json": "python scripts/fingers_sim_area.py --finger tendon --analyse",
    "sim_area_pymunk_records.jsonl": "python scripts/sim_engines.py --campaign",
    "sim_area_pymunk_nodecide_records.jsonl": "python scripts/sim_engines.py --nodecide",
    "sim_engines.json": "python scripts/sim_engines.py --throughput BENCH.json --link-mass LINKS.json, then python "
                        "scripts/sim_engines.py --summary --throughput-file BENCH.json --link-mass-file LINKS.json",
    "sim_regeneration.json": "python scripts/regenerate_records.py --sample 500 --store",
    "sim_pull.json": "python scripts/sim_pull.py",
    "sim_regeneration_files.json": "python scripts/regenerate_records.py --all-files --sample 100 --store",
    **{f"sim_conditions_{g}.jsonl": "python scripts/sim_conditions.py" for g in ("r1.0", "r1.2", "r1.8", "shifted", "setups", "branch", "psi60")},
    "sim_conditions.json": "python scripts/sim_conditions.py --analyse src/springgrasp/data/sim_conditions.json "
                           "--runs LOG (after the campaign, python scripts/sim_conditions.py --log LOG)",
    "palm_metric.json": "python scripts/palm_metric_comparison.py",
    **{f"sim_palm_design{f}_records.jsonl": "python scripts/palm_design_closings.py" for f in ("", "_fourbar")},
    "sim_area.json": "python scripts/sim_area_campaign.py --analyse src/springgrasp/data/sim_area.json "
                     "--runs SUMMARIES (after the campaign, python scripts/sim_area_campaign.py --summary SUMMARY)",
}


#: The raw campaign records (JSON lines): in :data:`RECORDS_DIR`, not in the package.
RECORDS = frozenset(n for n in STORED if n.endswith(".jsonl"))


def stored_path(name: str) -> Path:
    """Path of the stored file ``name`` (a key of :data:`STORED`).

    Parameters
    ----------
    name : str
        File name, e.g. ``"sim_area_records.jsonl"``.

    Returns
    -------
    pathlib.Path
    """
    if name not in STORED:
        raise KeyError(f"{name!r} is not a file stored with springgrasp (see springgrasp._stored.STORED)")
    return (RECORDS_DIR if name in RECORDS else DATA_DIR) / name


def is_stored(path: str | Path) -> bool:
    """Whether ``path`` is one of the package's stored files.

    Parameters
    ----------
    path : path-like
        Any path.

    Returns
    -------
    bool
    """
    p = Path(path)
    return p.name in STORED and p.resolve().parent == stored_path(p.name).parent


def missing_file(path: str | Path) -> FileNotFoundError:
    """The error for a stored file that is not there: names the path and the command that regenerates it.

    Parameters
    ----------
    path : path-like
        The missing file (one of :data:`STORED` in :data:`DATA_DIR`).

    Returns
    -------
    FileNotFoundError
        To be raised.
    """
    p = Path(path)
    how = STORED.get(p.name, "the script that wrote it (see scripts/)")
    if p.name in RECORDS:
        return FileNotFoundError(f"campaign records {str(p)!r} are missing: the records are not installed with the "
                                 f"package, they are in a checkout of the repository, data/records/{p.name} (pass "
                                 f"that file); regenerate them with: {how}")
    return FileNotFoundError(f"stored file {str(p)!r} of springgrasp is missing (an incomplete installation or "
                             f"checkout); regenerate it with: {how}")


def read_document(path: str | PathLike[str], keys: tuple[str, ...], what: str) -> dict[str, Any]:
    """Read a JSON document that must be an object with ``keys``.

    Parameters
    ----------
    path : path-like
        The file.
    keys : tuple of str
        Keys the document must have.
    what : str
        What it is, for the error message.

    Returns
    -------
    dict
        The document, with every key of ``keys``.

    Raises
    ------
    InvalidParameterError
        (``path``) if the file cannot be read, is not JSON or lacks a key.
    FileNotFoundError
        If ``path`` is a file stored with the package and is missing (the
        message names the command that regenerates it).
    """
    from .errors import InvalidParameterError

    path = Path(path)
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except FileNotFoundError as exc:
        if is_stored(path):
            raise missing_file(path) from None
        raise InvalidParameterError("path", f"cannot read {str(path)!r}: {exc.strerror}") from None
    except OSError as exc:
        raise InvalidParameterError("path", f"cannot read {str(path)!r}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise InvalidParameterError("path", f"{str(path)!r} is not valid JSON: {exc.msg}") from None
    if not isinstance(doc, dict) or any(k not in doc for k in keys):
        raise InvalidParameterError("path", f"{str(path)!r} is not {what}")
    return doc


_LOADER_DOC = """{summary}

Parameters
----------
path : path-like, optional
    Default {default_doc}.

Returns
-------
dict
    {returns}

Raises
------
InvalidParameterError
    (``path``) if the file cannot be read, is not JSON or is not {what}.
FileNotFoundError
    If the file stored with the package is missing (the message names the
    command that regenerates it).
"""


def document_loader(name: str, module: str, default: Callable[[], Path], default_doc: str, keys: tuple[str, ...],
                    what: str, summary: str, returns: str) -> Callable[..., dict[str, Any]]:
    """A public loader ``name(path=None)`` of one kind of JSON document: :func:`read_document` of
    ``path``, by default of ``default()``, with its numpydoc docstring.

    Parameters
    ----------
    name, module : str
        The loader's name and the module it is public in.
    default : callable
        The default path (called on every load).
    default_doc : str
        The default path, as the docstring names it.
    keys : tuple of str
        Keys the document must have.
    what : str
        What the document is ("a study document"), for the error message.
    summary, returns : str
        The docstring's first line and its description of the document's members.

    Returns
    -------
    callable
    """

    def load(path: str | PathLike[str] | None = None) -> dict[str, Any]:
        return read_document(default() if path is None else path, keys, what)

    load.__name__ = load.__qualname__ = name
    load.__module__ = module
    load.__doc__ = _LOADER_DOC.format(summary=summary, default_doc=default_doc, what=what,
                                      returns=textwrap.fill(returns, 88, subsequent_indent="    "))
    return load

"""The fuzzy inference engine: description, membership functions, evaluation, .fis and .fll files.

Example:
    >>> from fuzzypass import fuzzy
    >>> s = fuzzy.load_system("paper")
    >>> round(float(fuzzy.evaluate(s, [[11, 3, 2, 3]])[0, 0]), 4)
    14.6374
"""

from __future__ import annotations

import os
from importlib import resources
from typing import TypeAlias

from fuzzypass.fuzzy import fis, fll
from fuzzypass.fuzzy.engine import (
    COMPAT_MODES,
    Compat,
    Explanation,
    Inference,
    evaluate,
    explain,
    infer,
    output_samples,
)
from fuzzypass.fuzzy.fis import FisFormatError
from fuzzypass.fuzzy.membership import MEMBERSHIP, MEMBERSHIP_KINDS, MembershipKind, evaluate_term
from fuzzypass.fuzzy.norms import NORMS, Norm
from fuzzypass.fuzzy.system import FuzzySystem, Rule, SystemError_, Term, Variable
from fuzzypass.fuzzy.type2 import Type2System

#: A system that can rate passes: type-1 or MATLAB's interval type-2 (what the planner takes).
PassSystem: TypeAlias = FuzzySystem | Type2System

__all__ = [
    "BUILTIN_SYSTEMS",
    "COMPAT_MODES",
    "FORMATS",
    "MEMBERSHIP",
    "MEMBERSHIP_KINDS",
    "NORMS",
    "PASS_SYSTEMS",
    "TYPE2_SYSTEMS",
    "Compat",
    "Explanation",
    "FisFormatError",
    "FuzzySystem",
    "Inference",
    "MembershipKind",
    "Norm",
    "PassSystem",
    "Rule",
    "SystemError_",
    "Term",
    "Variable",
    "builtin_path",
    "dump",
    "dumps",
    "evaluate",
    "evaluate_term",
    "explain",
    "format_of",
    "infer",
    "load",
    "load_pass_system",
    "load_system",
    "loads",
    "output_samples",
]

#: The type-1 systems shipped with the package: the name the CLI, the page and ``load_system`` take,
#: and the file in ``fuzzypass/data/``. The command line's help, ``GET /api/system``'s
#: ``available``, ``POST /api/system/choose`` and the tests read it (``tests/test_registry.py``).
BUILTIN_SYSTEMS: dict[str, str] = {
    "paper": "pass.fis",
    "tuned": "pass_tuned.fis",
    "tuned-realistic": "pass_tuned_realistic.fis",
    "tuned-range": "pass_tuned_range.fis",
}

#: The interval type-2 systems shipped with the package (MATLAB's Version=3.0 ``.fis``), by name:
#: ``load_pass_system`` reads them, ``load_system`` (type-1 only) does not.
TYPE2_SYSTEMS: dict[str, str] = {"paper-type2": "pass_type2.fis"}

#: Every shipped pass system, type-1 and type-2: every ``.fis`` in ``fuzzypass/data/`` is in it.
PASS_SYSTEMS: dict[str, str] = {**BUILTIN_SYSTEMS, **TYPE2_SYSTEMS}

#: The file formats :func:`load` and :func:`dump` read and write: MATLAB's and fuzzylite's.
FORMATS: tuple[str, ...] = ("fis", "fll")

_LOADED: dict[tuple[str, str], FuzzySystem] = {}
_LOADED_TYPE2: dict[str, Type2System] = {}
_TYPE2_LOADER = "load_system reads type-1 systems; read it with fuzzypass.fuzzy.load_pass_system"


def builtin_path(name: str) -> str:
    """File path of a shipped system, by its name in :data:`PASS_SYSTEMS` (``"paper"``, ...).

    Example:
        >>> os.path.basename(builtin_path("paper-type2"))
        'pass_type2.fis'
    """
    try:
        filename = PASS_SYSTEMS[name]
    except KeyError:
        raise ValueError(
            f"unknown built-in system {name!r} (expected one of {', '.join(PASS_SYSTEMS)})"
        ) from None
    return str(resources.files("fuzzypass").joinpath("data", filename))


def format_of(path: str | os.PathLike[str], format: str | None = None) -> str:
    """The format of a file: ``format`` if given, else ``"fll"`` for a ``.fll`` name and ``"fis"`` otherwise.

    Raises:
        ValueError: ``format`` is not one of :data:`FORMATS`.

    Example:
        >>> format_of("tipper.FLL"), format_of("pass.fis"), format_of("x", "fll")
        ('fll', 'fis', 'fll')
    """
    if format is None:
        return "fll" if os.fspath(path).lower().endswith(".fll") else "fis"
    if format not in FORMATS:
        raise ValueError(f"format must be one of {FORMATS}, got {format!r}")
    return format


def load(path: str | os.PathLike[str], *, compat: str = "matlab", format: str | None = None) -> FuzzySystem:
    """Read a system from a ``.fis`` or ``.fll`` file (the format by extension unless ``format`` is given).

    See :func:`fuzzypass.fuzzy.fis.load` and :func:`fuzzypass.fuzzy.fll.load`.

    Raises:
        FisFormatError: Naming the file, the line and what was expected.
        OSError: The file cannot be read.
        ValueError: ``format`` or ``compat`` is unknown.

    Example:
        >>> load(builtin_path("paper")).name
        'pass'
    """
    if format_of(path, format) == "fll":
        return fll.load(path, compat=compat)
    return fis.load(path, compat=compat)


def loads(
    text: str, *, compat: str = "matlab", source: str | None = None, format: str | None = None
) -> FuzzySystem:
    """Read a system from the text of a ``.fis`` (``format="fis"``) or ``.fll`` (``"fll"``) file.

    Without ``format``, a ``source`` ending in ``.fll`` means FLL, anything else ``.fis``
    (so an upload named ``tipper.fll`` is read as FLL).

    Raises:
        FisFormatError: Naming the line and what was expected.
        ValueError: ``format`` or ``compat`` is unknown.

    Example:
        >>> loads(dumps(load_system("paper"), format="fll"), format="fll").n_inputs
        4
    """
    if format_of(source or "", format) == "fll":
        return fll.loads(text, compat=compat, source=source)
    return fis.loads(text, compat=compat, source=source)


def dumps(system: FuzzySystem, *, format: str = "fis") -> str:
    """The ``.fis`` (``format="fis"``) or ``.fll`` (``"fll"``) text of a system.

    Example:
        >>> dumps(load_system("paper"), format="fll").splitlines()[0]
        'Engine: pass'
    """
    return fll.dumps(system) if format_of("", format) == "fll" else fis.dumps(system)


def dump(system: FuzzySystem, path: str | os.PathLike[str], *, format: str | None = None) -> None:
    """Write a system to a ``.fis`` or ``.fll`` file, atomically (the format by extension by default)."""
    if format_of(path, format) == "fll":
        fll.dump(system, path)
    else:
        fis.dump(system, path)


def load_system(name_or_path: str | os.PathLike[str] = "paper", *, compat: str = "matlab") -> FuzzySystem:
    """Load a shipped system by name (``"paper"``, ...) or a ``.fis`` / ``.fll`` path (by its extension).

    The shipped systems are ordinary ``.fis`` files read by the same parser as
    user files; they are read once and then shared (the description is immutable).

    Args:
        name_or_path: A built-in name or a path.
        compat: Parser mode (``"octave"`` and ``"fuzzylite"`` accept hedges).

    Returns:
        The system.

    Raises:
        FisFormatError: The file is not a valid ``.fis`` (or ``.fll``) file.
        OSError: The file cannot be read.

    Example:
        >>> load_system("paper").n_inputs
        4
    """
    key = str(name_or_path)
    if key in TYPE2_SYSTEMS:
        raise FisFormatError(f"an interval type-2 system: {_TYPE2_LOADER}", None, key)
    if key in BUILTIN_SYSTEMS:
        cached = _LOADED.get((key, compat))
        if cached is None:
            cached = _LOADED[(key, compat)] = load(builtin_path(key), compat=compat)
        return cached
    return load(name_or_path, compat=compat)


def load_pass_system(name_or_path: str | os.PathLike[str] = "paper", *, compat: str = "matlab") -> PassSystem:
    """A pass system of either type: a shipped one by name (:data:`PASS_SYSTEMS`) or a file.

    A ``.fis`` file is read as type-1 or as MATLAB's interval type-2 (Version=3.0), whichever
    it describes (:func:`fuzzypass.fuzzy.type2_fis.load_any`); a ``.fll`` file is type-1. A
    type-2 system is read in MATLAB's terms only. Shipped systems are read once, then shared.

    Raises:
        FisFormatError: The file is not a valid ``.fis`` / ``.fll`` file (naming the line), or
            ``compat`` is not ``"matlab"`` for a type-2 system.
        OSError: The file cannot be read.

    Example:
        >>> t2 = load_pass_system("paper-type2")
        >>> type(t2).__name__, t2.n_inputs, t2.type_reduction
        ('Type2System', 4, 'karnikmendel')
        >>> load_pass_system("paper") is load_system("paper")
        True
    """
    from fuzzypass.fuzzy import type2_fis

    key = str(name_or_path)
    if key in BUILTIN_SYSTEMS:
        return load_system(key, compat=compat)
    if key in TYPE2_SYSTEMS:
        if compat != "matlab":
            raise FisFormatError(
                f"a type-2 system is evaluated as MATLAB does: compat {compat!r} is refused", None, key
            )
        cached = _LOADED_TYPE2.get(key)
        if cached is None:
            cached = _LOADED_TYPE2[key] = type2_fis.load(builtin_path(key))
        return cached
    if format_of(name_or_path) == "fll":
        return fll.load(name_or_path, compat=compat)
    return type2_fis.load_any(name_or_path, compat=compat)

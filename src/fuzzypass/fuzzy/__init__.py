"""The fuzzy inference engine: description, membership functions, evaluation, .fis files.

Example:
    >>> from fuzzypass import fuzzy
    >>> s = fuzzy.load_system("paper")
    >>> round(float(fuzzy.evaluate(s, [[11, 3, 2, 3]])[0, 0]), 4)
    14.6374
"""

from __future__ import annotations

import os
from importlib import resources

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
from fuzzypass.fuzzy.fis import FisFormatError, dump, dumps, load, loads
from fuzzypass.fuzzy.membership import MEMBERSHIP, MEMBERSHIP_KINDS, MembershipKind, evaluate_term
from fuzzypass.fuzzy.norms import NORMS, Norm
from fuzzypass.fuzzy.system import FuzzySystem, Rule, SystemError_, Term, Variable

__all__ = [
    "BUILTIN_SYSTEMS",
    "COMPAT_MODES",
    "MEMBERSHIP",
    "MEMBERSHIP_KINDS",
    "NORMS",
    "Compat",
    "Explanation",
    "FisFormatError",
    "FuzzySystem",
    "Inference",
    "MembershipKind",
    "Norm",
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
    "infer",
    "load",
    "load_system",
    "loads",
    "output_samples",
]

#: Systems shipped with the package, by the name the CLI and the page use.
BUILTIN_SYSTEMS: dict[str, str] = {
    "paper": "pass.fis",
    "tuned": "pass_tuned.fis",
    "tuned-realistic": "pass_tuned_realistic.fis",
}

_LOADED: dict[tuple[str, str], FuzzySystem] = {}


def builtin_path(name: str) -> str:
    """File path of a shipped system (``"paper"``, ``"tuned"`` or ``"tuned-realistic"``)."""
    try:
        filename = BUILTIN_SYSTEMS[name]
    except KeyError:
        raise ValueError(
            f"unknown built-in system {name!r} (expected one of {', '.join(BUILTIN_SYSTEMS)})"
        ) from None
    return str(resources.files("fuzzypass").joinpath("data", filename))


def load_system(name_or_path: str | os.PathLike[str] = "paper", *, compat: str = "matlab") -> FuzzySystem:
    """Load a shipped system by name (``"paper"``, ``"tuned"``, ``"tuned-realistic"``) or a ``.fis`` path.

    The shipped systems are ordinary ``.fis`` files read by the same parser as
    user files; they are read once and then shared (the description is immutable).

    Args:
        name_or_path: A built-in name or a path.
        compat: Parser mode (``"octave"`` accepts hedges).

    Returns:
        The system.

    Raises:
        FisFormatError: The file is not a valid ``.fis`` file.
        OSError: The file cannot be read.

    Example:
        >>> load_system("paper").n_inputs
        4
    """
    key = str(name_or_path)
    if key in BUILTIN_SYSTEMS:
        cached = _LOADED.get((key, compat))
        if cached is None:
            cached = _LOADED[(key, compat)] = load(builtin_path(key), compat=compat)
        return cached
    return load(name_or_path, compat=compat)

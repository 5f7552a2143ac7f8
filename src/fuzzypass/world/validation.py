"""Checks of user data: :class:`ScenarioError` and the validation of JSON values.

Every check names the JSON path of the value it refuses, so a user sees which
field of which file is wrong.

Example:
    >>> number(3, "team[0].x"), positive(2.5, "speeds.ball")
    (3.0, 2.5)
    >>> number(True, "team[0].x")
    Traceback (most recent call last):
    ...
    fuzzypass.world.ScenarioError: team[0].x: expected a number, got true
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

__all__ = [
    "MAX_ID",
    "MAX_MAGNITUDE",
    "ScenarioError",
    "integer",
    "json_object",
    "no_duplicate_keys",
    "number",
    "positive",
    "prefixed",
    "show",
]

_T = TypeVar("_T")

MAX_ID = 2**31 - 1
"""Largest robot id (ids are non-negative 32-bit integers)."""


class ScenarioError(ValueError):
    """An invalid scenario: ``str(error)`` is ``"<path>: <problem>"``.

    Attributes:
        path: JSON path of the offending field, e.g. ``"team[2].x"``; ``"json"``
            for unparsable text.
        problem: What is wrong, quoting the value.

    Example:
        >>> str(ScenarioError("team[2].x", "nan is not a finite number"))
        'team[2].x: nan is not a finite number'
    """

    def __init__(self, path: str, problem: str) -> None:
        super().__init__(path, problem)
        self.path = path
        self.problem = problem

    def __str__(self) -> str:
        return f"{self.path}: {self.problem}"


ScenarioError.__module__ = "fuzzypass.world"  # its public home


def show(value: object) -> str:
    """A value as it would appear in the JSON file (``true``, ``"3"``, ``NaN``)."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def number(value: object, path: str) -> float:
    """A finite JSON number (int or float, not bool) as a float."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ScenarioError(path, f"expected a number, got {show(value)}")
    x = float(value)
    if not math.isfinite(x):
        raise ScenarioError(path, f"{x} is not a finite number")
    return x


#: Largest accepted field size (m) and speed (m/s): beyond this a value is a typo.
MAX_MAGNITUDE = 1000.0


def positive(value: object, path: str) -> float:
    """A positive JSON number no larger than :data:`MAX_MAGNITUDE`, as a float."""
    x = number(value, path)
    if x <= 0.0:
        raise ScenarioError(path, f"{x} must be positive")
    if x > MAX_MAGNITUDE:
        raise ScenarioError(path, f"{x} is too large (at most {MAX_MAGNITUDE:g})")
    return x


def integer(value: object, path: str) -> int:
    """A JSON integer that is a robot id (``0..MAX_ID``)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ScenarioError(path, f"expected an integer, got {show(value)}")
    i = int(value)
    if not 0 <= i <= MAX_ID:
        raise ScenarioError(path, f"{i} is not an id in [0, {MAX_ID}]")
    return i


def no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """A ``json.loads`` object hook that refuses a key given twice."""
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ScenarioError("json", f"key {show(key)} appears twice in an object")
        out[key] = value
    return out


def json_object(
    obj: object, path: str, required: tuple[str, ...] = (), optional: tuple[str, ...] = ()
) -> dict[str, Any]:
    """Check a JSON object's keys: every required key present, no unknown key."""
    if not isinstance(obj, dict):
        raise ScenarioError(path, f"expected an object, got {show(obj)}")
    prefix = "" if path == "scenario" else f"{path}."
    for key in obj:
        if key not in required and key not in optional:
            allowed = ", ".join((*required, *optional))
            raise ScenarioError(f"{prefix}{key}", f"unknown key (allowed: {allowed})")
    for key in required:
        if key not in obj:
            raise ScenarioError(f"{prefix}{key}", "missing")
    return obj


def prefixed(path: str, build: Callable[[], _T]) -> _T:
    """Run ``build()``, putting ``path.`` in front of a :class:`ScenarioError`'s path."""
    try:
        return build()
    except ScenarioError as e:
        raise ScenarioError(f"{path}.{e.path}", e.problem) from None

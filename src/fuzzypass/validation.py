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
import re
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

__all__ = [
    "MAX_ID",
    "MAX_JSON_DEPTH",
    "MAX_MAGNITUDE",
    "MAX_NUMBER_DIGITS",
    "ScenarioError",
    "at_least_zero",
    "integer",
    "json_object",
    "no_duplicate_keys",
    "number",
    "parse_json",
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


def _int_text(i: int) -> str:
    """An integer as text; one too long for ``str()`` (Python's 4,300-digit limit) by its size."""
    if i.bit_length() <= 1000:
        return str(i)
    return f"an integer of about {int(i.bit_length() * math.log10(2)) + 1} digits"


def show(value: object) -> str:
    """A value as it would appear in the JSON file (``true``, ``"3"``, ``NaN``), cut short if long.

    Any value can be shown: a huge integer by its size, a deeply nested list cut short.

    Example:
        >>> show(True), show("3"), show(10**5000), show([[[[[[1]]]]]] * 20)[:12]
        ('true', '"3"', 'an integer of about 5001 digits', '[[[[[[1]]]]]')
    """
    if isinstance(value, int) and not isinstance(value, bool):
        return _int_text(value)
    try:
        text = json.dumps(value)
    except (TypeError, ValueError, RecursionError):
        try:
            text = repr(value)
        except (ValueError, RecursionError):
            text = f"a {type(value).__name__}"
    return text if len(text) <= 60 else text[:57] + "..."


def number(value: object, path: str) -> float:
    """A finite JSON number (int or float, not bool) as a float."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ScenarioError(path, f"expected a number, got {show(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise ScenarioError(path, f"{show(value)} is too large for a number") from None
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


def at_least_zero(value: object, path: str) -> float:
    """A JSON number in ``[0, MAX_MAGNITUDE]`` as a float (``-0.0`` is 0).

    Example:
        >>> at_least_zero(0, "x"), at_least_zero(-0.0, "x")
        (0.0, 0.0)
        >>> at_least_zero(-1, "field.defense_width")
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: field.defense_width: -1.0 must be at least 0
    """
    x = number(value, path)
    if x < 0.0:
        raise ScenarioError(path, f"{x} must be at least 0")
    if x > MAX_MAGNITUDE:
        raise ScenarioError(path, f"{x} is too large (at most {MAX_MAGNITUDE:g})")
    return x + 0.0


def integer(value: object, path: str) -> int:
    """A JSON integer that is a robot id (``0..MAX_ID``)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ScenarioError(path, f"expected an integer, got {show(value)}")
    i = int(value)
    if not 0 <= i <= MAX_ID:
        raise ScenarioError(path, f"{_int_text(i)} is not an id in [0, {MAX_ID}]")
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


MAX_JSON_DEPTH = 64
"""Deepest nesting of arrays and objects :func:`parse_json` reads (a scene file needs 3)."""

MAX_NUMBER_DIGITS = 400
"""Most digits of a JSON integer :func:`parse_json` reads (a float holds at most 309 before the point)."""

# A JSON string (no raw newline in it: that is invalid JSON, left for json.loads to name).
_STRING = re.compile(r'"[^"\\\n]*(?:\\.[^"\\\n]*)*"')
_BRACKET_OR_STRING = re.compile(_STRING.pattern + r"|[\[\]{}]")
_OPEN, _CLOSE = np.zeros(256, dtype=np.int8), np.zeros(256, dtype=np.int8)
_OPEN[[ord("["), ord("{")]] = 1
_CLOSE[[ord("]"), ord("}")]] = 1


def _where(text: str, offset: int) -> str:
    """``line L, column C`` (both from 1) of a character offset, as ``json`` writes them."""
    line = text.count("\n", 0, offset) + 1
    column = offset - text.rfind("\n", 0, offset)
    return f"line {line}, column {column}"


def _too_deep(text: str, limit: int) -> int | None:
    """Offset of the first bracket nested deeper than ``limit`` outside strings, or ``None``.

    A linear scan: strings are blanked, then the depth is a cumulative sum of
    opening minus closing brackets (numpy); the offset is found by a second
    scan only when the text is too deep.
    """
    if text.count("[") + text.count("{") <= limit:
        return None
    code = np.frombuffer(_STRING.sub('""', text).encode("ascii", "replace"), dtype=np.uint8)
    step = _OPEN[code].astype(np.int64) - _CLOSE[code]
    if np.cumsum(step).max(initial=0) <= limit:
        return None
    depth = 0
    for m in _BRACKET_OR_STRING.finditer(text):
        mark = m.group()
        if mark in "[{":
            depth += 1
            if depth > limit:
                return m.start()
        elif mark in "]}":
            depth -= 1
    return 0  # pragma: no cover - both scans read the same strings


class _BadToken(Exception):
    """Raised by a parse hook; :func:`parse_json` adds where the token is."""

    def __init__(self, token: str, problem: str) -> None:
        super().__init__(token, problem)
        self.token = token
        self.problem = problem


def _find_token(text: str, token: str) -> int:
    """Offset of the first ``token`` outside strings that is a whole JSON value (0 if none)."""
    pattern = re.compile(_STRING.pattern + r"|(?<![\w.+-])(" + re.escape(token) + r")(?![\w.])")
    for m in pattern.finditer(text):
        if m.group(1) is not None:
            return m.start(1)
    return 0  # pragma: no cover - the hook saw the token


def _parse_int(token: str) -> int:
    digits = len(token) - token.startswith("-")
    if digits > MAX_NUMBER_DIGITS:
        problem = f"an integer of {digits} digits is too large (at most {MAX_NUMBER_DIGITS} digits)"
        raise _BadToken(token, problem)
    return int(token)


def parse_json(text: str, max_depth: int = MAX_JSON_DEPTH) -> Any:
    r"""Parse JSON text, raising only :class:`ScenarioError` (path ``json``, with line and column).

    Refused beyond what ``json.loads`` refuses: nesting deeper than
    ``max_depth`` (checked before parsing, so a deep file never reaches the
    recursion limit), integers of more than :data:`MAX_NUMBER_DIGITS` digits
    (Python's ``int`` stops at 4,300) and an object key given twice. ``NaN``,
    ``Infinity`` and ``1e400`` (infinite) are read as floats, for
    :func:`number` to refuse with the path of the field that holds them.

    Args:
        text: The JSON text.
        max_depth: Deepest nesting of arrays and objects.

    Returns:
        The parsed value.

    Raises:
        ScenarioError: Naming the line, the column and the problem.

    Example:
        >>> parse_json('{"x": [1, 2.5]}')
        {'x': [1, 2.5]}
        >>> try:
        ...     parse_json("[1,\n " + "9" * 500 + "]")
        ... except ScenarioError as e:
        ...     print(e)
        json: line 2, column 2: an integer of 500 digits is too large (at most 400 digits)
        >>> parse_json("[" * 100 + "]" * 100)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: json: line 1, column 65: nested deeper than 64 levels
    """
    deep = _too_deep(text, max_depth)
    if deep is not None:
        raise ScenarioError("json", f"{_where(text, deep)}: nested deeper than {max_depth} levels")
    try:
        return json.loads(
            text,
            object_pairs_hook=no_duplicate_keys,
            parse_int=_parse_int,
        )
    except json.JSONDecodeError as e:
        raise ScenarioError("json", f"line {e.lineno}, column {e.colno}: {e.msg}") from None
    except _BadToken as e:
        raise ScenarioError("json", f"{_where(text, _find_token(text, e.token))}: {e.problem}") from None
    except RecursionError:  # pragma: no cover - the depth is checked first
        raise ScenarioError("json", f"nested deeper than {max_depth} levels") from None

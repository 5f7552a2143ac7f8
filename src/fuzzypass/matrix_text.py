r"""Matrices as text, fast: the reader and writer of ``fuzzypass fis eval``.

The reader takes the text the way Octave's ``load`` does (``%`` and ``#``
start comments, commas separate values too, blank lines are skipped) and
parses it in numpy's C reader, with no Python loop over rows; only text it
refuses (a bad token, a wrong column count, an unusual character) goes
through the slow path that names the offending line. The writer prints each
value as Python's ``repr`` (the shortest text that reads back to the same
float), values separated by a space, one row a line.

Example:
    >>> x = read_matrix("1 2\n% a comment\n3,4\n", 2)
    >>> x
    array([[1., 2.],
           [3., 4.]])
    >>> print(format_matrix(x / 3), end="")
    0.3333333333333333 0.6666666666666666
    1.0 1.3333333333333333
"""

from __future__ import annotations

import io
import re
from collections.abc import Iterator
from typing import TextIO

import numpy as np
from numpy.typing import NDArray

__all__ = ["CHUNK_CHARS", "MatrixError", "format_matrix", "matrix_chunks", "read_matrix"]

CHUNK_CHARS = 1 << 20
""":func:`matrix_chunks` reads about this many characters (whole lines) at a time."""

_COMMENT = re.compile(r"[%#][^\n]*")


class MatrixError(ValueError):
    """Text that is not a matrix of the expected width; the message names the source and the line."""


def _clean(text: str) -> str:
    """``text`` without comments and with commas as spaces (unchanged when it has neither)."""
    if "%" not in text and "#" not in text and "," not in text:
        return text
    # Every line break of str.splitlines ends a comment; the lines are joined by "\n".
    return _COMMENT.sub("", "\n".join(text.splitlines())).replace(",", " ")


def _fast(cleaned: str, columns: int) -> NDArray[np.float64] | None:
    """The matrix by numpy's C reader, or ``None`` for whatever it does not take as the slow path would.

    numpy converts each value with the same C function as Python's ``float``,
    so a matrix it reads is the one :func:`_slow` reads, bit for bit. Text
    with a carriage return that does not end a line goes the slow way (numpy
    would take it for a line break, the slow path for a space).
    """
    if not cleaned or cleaned.isspace():
        return np.empty((0, columns))
    if "\r" in cleaned and cleaned.count("\r") != cleaned.count("\r\n"):
        return None
    try:
        x = np.loadtxt(io.StringIO(cleaned), dtype=np.float64, comments=None, ndmin=2)
    except ValueError:
        return None
    return x if x.shape[1] == columns else None


def _slow(cleaned: str, columns: int, source: str, first_line: int) -> NDArray[np.float64]:
    """The reference reader: Python's ``float`` on every token; on a problem, the line that has it."""
    lines = cleaned.split("\n")
    tokens = cleaned.split()
    try:
        flat = np.array(tokens, dtype=float)
    except ValueError:
        flat = None
    if flat is not None and flat.size % columns == 0:
        counts_ok = all(len(line.split()) in (0, columns) for line in lines) if columns > 1 else True
        if counts_ok:
            return flat.reshape(-1, columns)
    for no, line in enumerate(lines, start=first_line):
        parts = line.split()
        if not parts:
            continue
        for p in parts:
            try:
                float(p)
            except ValueError:
                raise MatrixError(f"{source}, line {no}: {p!r} is not a number") from None
        if len(parts) != columns:
            raise MatrixError(
                f"{source}, line {no}: expected {columns} values (one per input), got {len(parts)}"
            )
    raise MatrixError(f"{source}: could not read the matrix")


def read_matrix(text: str, columns: int, source: str = "<input>", first_line: int = 1) -> NDArray[np.float64]:
    r"""Parse a whitespace-separated matrix the way Octave's ``load`` reads one.

    ``%`` and ``#`` start comments; commas also separate values; blank lines
    are skipped. Every row must have ``columns`` values (with ``columns == 1``
    the values may also share lines).

    Args:
        text: The matrix text.
        columns: Expected values per row.
        source: Name for error messages.
        first_line: Number of the text's first line in its file (for messages).

    Returns:
        (N, columns) array.

    Raises:
        MatrixError: Naming the line and the problem.

    Example:
        >>> read_matrix("1 2\n# note\n3 4 5\n", 2, "rows.txt", first_line=10)
        Traceback (most recent call last):
        ...
        fuzzypass.matrix_text.MatrixError: rows.txt, line 12: expected 2 values (one per input), got 3
    """
    cleaned = _clean(text)
    x = _fast(cleaned, columns)
    return x if x is not None else _slow(cleaned, columns, source, first_line)


def format_matrix(y: NDArray[np.float64]) -> str:
    r"""Rows (N, M) as text: ``repr`` of each value, a space between values, ``\n`` after every row.

    No rows (or no columns) give ``""``.

    Example:
        >>> format_matrix(np.array([[0.1, -0.0], [np.nan, 1e300]]))
        '0.1 -0.0\nnan 1e+300\n'
    """
    if y.ndim != 2:
        raise ValueError(f"expected a 2-D array, got shape {y.shape}")
    if not y.size:
        return ""
    texts = map(repr, y.ravel().tolist())
    if y.shape[1] == 1:
        return "\n".join(texts) + "\n"
    return "\n".join(map(" ".join, zip(*[iter(texts)] * y.shape[1], strict=True))) + "\n"


def matrix_chunks(stream: TextIO, source: str, chunk: int = CHUNK_CHARS) -> Iterator[tuple[str, int]]:
    r"""The text of ``stream`` in pieces of whole lines, about ``chunk`` characters each.

    Yields ``(text, first_line)``: the piece and the number of its first line
    in the stream, for :func:`read_matrix`'s messages.

    Raises:
        MatrixError: A line is longer than ``chunk`` characters.

    Example:
        >>> list(matrix_chunks(io.StringIO("1 2\n3 4\n5 6"), "<stdin>", chunk=5))
        [('1 2\n', 1), ('3 4\n', 2), ('5 6', 3)]
    """
    line, rest = 1, ""
    while True:
        block = stream.read(chunk)
        text = rest + block
        if not block:
            if text.strip():
                yield text, line
            return
        cut = text.rfind("\n") + 1
        if cut == 0:
            if len(text) > chunk:
                raise MatrixError(f"{source}, line {line}: line is longer than {chunk} characters")
            rest = text
            continue
        piece, rest = text[:cut], text[cut:]
        yield piece, line
        line += piece.count("\n")

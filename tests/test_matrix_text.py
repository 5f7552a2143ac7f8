"""The matrix text of ``fis eval``: the fast reader reads what the reference reader reads, bit for bit,
refuses what it refuses with the same message, and the writer prints ``repr`` of every value."""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzypass.matrix_text import MatrixError, _clean, _slow, format_matrix, matrix_chunks, read_matrix


def reference(text: str, columns: int) -> np.ndarray | str:
    """The slow reader alone (the reader before the fast path): the matrix, or its error message."""
    try:
        return _slow(_clean(text), columns, "<t>", 1)
    except MatrixError as exc:
        return str(exc)


def fast(text: str, columns: int) -> np.ndarray | str:
    try:
        return read_matrix(text, columns, "<t>")
    except MatrixError as exc:
        return str(exc)


def same(a: np.ndarray | str, b: np.ndarray | str) -> bool:
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    return a.shape == b.shape and a.tobytes() == b.tobytes()  # bits: NaN, -0.0 too


@pytest.mark.parametrize(
    ("text", "columns"),
    [
        ("1 2 3 4\n5 6 7 8\n", 4),
        ("1 2 3 4\r\n5 6 7 8\r\n", 4),  # Windows line ends
        ("1 2 3 4\r5 6 7 8\n", 4),  # a lone carriage return is a space, as before: 8 values
        ("1 2\r3 4\n", 4),
        ("  1\t2  \n\n\n3 4   \n", 2),
        ("1,2\n3 , 4 % note\n# all comment\n", 2),
        ("nan inf -inf -0.0\n1e308 1e-320 1e500 +.5\n", 4),
        ("1_0 2\n", 2),  # Python's float takes underscores; numpy's reader does not: same result
        ("\u0661 2\n", 2),  # an Arabic-Indic digit: Python's float takes it
        ("1\u00a02\n", 2),  # a no-break space separates values, as str.split says
        ("1 2 3\n4 5\n", 1),  # one column: values may share lines
        ("1 2\n3\n", 2),
        ("1 2\n3 x\n", 2),
        ("1 0x10\n", 2),
        ("", 3),
        ("   \n\n", 3),
        ("% only a comment", 3),
        ("1 2 3\x0b4\n", 4),  # a vertical tab is a space within a line
        ("1 2\x0c3 4 % c\n", 2),  # ... but a line break where comments are cut
    ],
)
def test_the_fast_reader_reads_what_the_reference_reads(text: str, columns: int) -> None:
    assert same(fast(text, columns), reference(text, columns)), (text, fast(text, columns))


_token = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**20), 10**20).map(str),
    st.sampled_from(["nan", "-inf", "x", "1e", ".", "1.5e-3", "+2", "1_0", "--1", "0x1", "\u0662"]),
)
_sep = st.sampled_from([" ", "  ", "\t", ",", " , ", "\xa0"])
_end = st.sampled_from(["\n", "\r\n", "\r", " % c\n", "#\n", "\n\n"])


@st.composite
def _matrices(draw: st.DrawFn) -> tuple[str, int]:
    columns = draw(st.integers(1, 4))
    lines = []
    for _ in range(draw(st.integers(0, 6))):
        width = draw(st.sampled_from([columns, columns, columns, max(0, columns - 1), columns + 1]))
        tokens = draw(st.lists(_token, min_size=width, max_size=width))
        sep = draw(_sep)
        lines.append(sep.join(tokens) + draw(_end))
    return "".join(lines), columns


@given(_matrices())
def test_any_text_reads_the_same_fast_as_slow(case: tuple[str, int]) -> None:
    text, columns = case
    assert same(fast(text, columns), reference(text, columns)), repr(text)


def test_errors_name_the_line_in_the_file() -> None:
    with pytest.raises(MatrixError, match=r"^f.txt, line 12: 'x' is not a number$"):
        read_matrix("1 2\n\n3 x\n", 2, "f.txt", first_line=10)
    with pytest.raises(MatrixError, match=r"^f.txt, line 2: expected 2 values \(one per input\), got 3$"):
        read_matrix("1 2\n3 4 5\n", 2, "f.txt")


def test_the_writer_prints_the_shortest_repr_of_every_value() -> None:
    y = np.array([[0.1, 1 / 3, -0.0], [np.nan, np.inf, 1e-310], [1e16, 123456789.125, -2.5]])
    text = format_matrix(y)
    assert text == "\n".join(" ".join(repr(float(v)) for v in row) for row in y) + "\n"
    back = np.array([[float(v) for v in line.split()] for line in text.splitlines()])
    assert back.tobytes() == y.tobytes()
    assert format_matrix(y[:, :1]) == "0.1\nnan\n1e+16\n"
    assert format_matrix(np.empty((0, 3))) == "" and format_matrix(np.empty((3, 0))) == ""
    with pytest.raises(ValueError, match="2-D"):
        format_matrix(np.zeros(3))


def test_chunks_are_whole_lines_numbered_from_the_stream() -> None:
    text = "".join(f"{i} {i}\n" for i in range(1, 400))
    pieces = list(matrix_chunks(io.StringIO(text), "<s>", chunk=64))
    assert "".join(p for p, _ in pieces) == text
    assert all(p.endswith("\n") for p, _ in pieces)
    starts = [first for _, first in pieces]
    assert starts == [1 + sum(p.count("\n") for p, _ in pieces[:i]) for i in range(len(pieces))]
    assert read_matrix(pieces[3][0], 2, first_line=pieces[3][1])[0, 0] == starts[3]
    with pytest.raises(MatrixError, match="line 2: line is longer than 10 characters"):
        list(matrix_chunks(io.StringIO("1 2\n" + "3 " * 20), "<s>", chunk=10))

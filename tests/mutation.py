"""Hypothesis strategies of damaged bytes: valid packets or files with a few edits (the fuzz tests' input).

Imported as ``mutation`` (``tests/conftest.py`` puts this folder on the path), by the decoder
tests (``test_ssl_wire.py``) and the log reader tests (``test_ssl_log.py``).

Example:
    >>> from hypothesis import given
    >>> @given(mutated([b"abcdef"], ops=("cut",), edits=1))
    ... def cut_short(data: bytes) -> None:
    ...     assert b"abcdef".startswith(data)
    >>> cut_short()
"""

from __future__ import annotations

from collections.abc import Sequence

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

__all__ = ["FUZZ", "OPS", "mutated"]

#: The fuzz tests' settings: 300 examples, no deadline (a busy machine is slow, not wrong).
FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])

#: The edits :func:`mutated` knows: overwrite a byte, delete a run, insert random bytes,
#: copy a run of the data elsewhere, cut the rest off.
OPS = ("flip", "delete", "insert", "copy", "cut")


def mutated(
    valid: Sequence[bytes],
    *,
    ops: Sequence[str] = ("flip", "delete", "insert", "copy"),
    edits: int = 6,
    insert_max: int = 9,
) -> st.SearchStrategy[bytes]:
    """One of ``valid`` with 1 to ``edits`` edits drawn from ``ops`` (see :data:`OPS`) at random places.

    Args:
        valid: The undamaged inputs.
        ops: The kinds of edit to draw from.
        edits: The most edits made.
        insert_max: The most random bytes one ``insert`` adds.
    """
    unknown = set(ops) - set(OPS)
    if unknown:
        raise ValueError(f"ops: {sorted(unknown)} are not in {OPS}")

    @st.composite
    def strategy(draw: st.DrawFn) -> bytes:
        data = bytearray(draw(st.sampled_from(list(valid))))
        for _ in range(draw(st.integers(1, edits))):
            at = draw(st.integers(0, len(data)))
            op = draw(st.sampled_from(list(ops)))
            if op == "flip" and at < len(data):
                data[at] = draw(st.integers(0, 255))
            elif op == "delete":
                del data[at : at + draw(st.integers(1, 16))]
            elif op == "insert":
                data[at:at] = draw(st.binary(min_size=1, max_size=insert_max))
            elif op == "copy" and data:
                start = draw(st.integers(0, len(data) - 1))
                data[at:at] = data[start : start + draw(st.integers(1, 60))]
            elif op == "cut":
                del data[at:]
        return bytes(data)

    return strategy()

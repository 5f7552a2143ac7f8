"""Small helpers every module shares: array aliases, seeds, atomic writes and JSON numbers.

Example:
    >>> rng = generator(7)
    >>> generator(rng) is rng, finite_or_none(float("inf")), finite_or_none(2.5)
    (True, None, 2.5)
"""

from __future__ import annotations

import contextlib
import math
import os
import secrets
import stat
from collections.abc import Iterator
from pathlib import Path
from typing import IO

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "BoolArray",
    "FloatArray",
    "IndexArray",
    "IntArray",
    "atomic_open",
    "atomic_write",
    "finite_or_none",
    "fresh_seed",
    "generator",
    "json_default",
    "rounded_or_none",
]

FloatArray = NDArray[np.float64]
"""Real numbers: positions, inputs, grades."""
IntArray = NDArray[np.int64]
"""Robot ids and other integer data that travels (JSON, files)."""
IndexArray = NDArray[np.intp]
"""Positions into other arrays (what ``argmax`` and ``nonzero`` return)."""
BoolArray = NDArray[np.bool_]
"""Masks."""


def generator(seed_or_rng: int | np.integer | np.random.Generator) -> np.random.Generator:
    """The numpy Generator of a seed, or the Generator itself.

    Randomness is always explicit: ``None`` (and ``True``/``False``) is refused, so
    that no result depends on a hidden global state.

    Args:
        seed_or_rng: A non-negative int seed or a :class:`numpy.random.Generator`.

    Returns:
        The generator (the same object when one was given).

    Raises:
        TypeError: For anything else.

    Example:
        >>> float(generator(1).uniform()) == float(generator(1).uniform())
        True
        >>> generator(None)
        Traceback (most recent call last):
        ...
        TypeError: pass an int seed or a numpy Generator, got None (randomness is always explicit)
    """
    if isinstance(seed_or_rng, np.random.Generator):
        return seed_or_rng
    if isinstance(seed_or_rng, int | np.integer) and not isinstance(seed_or_rng, bool):
        return np.random.default_rng(int(seed_or_rng))
    raise TypeError(
        f"pass an int seed or a numpy Generator, got {seed_or_rng!r} (randomness is always explicit)"
    )


def fresh_seed() -> int:
    """A new seed from the operating system's entropy, to be printed or returned so a run can be repeated.

    Example:
        >>> 0 <= fresh_seed() < 2**32
        True
    """
    return int(np.random.SeedSequence().generate_state(1)[0])


def finite_or_none(value: float) -> float | None:
    """``value`` as a float, or ``None`` where JSON has no number for it (``inf``, ``nan``).

    Example:
        >>> [finite_or_none(v) for v in (1, float("nan"), -float("inf"))]
        [1.0, None, None]
    """
    v = float(value)
    return v if math.isfinite(v) else None


def json_default(x: object) -> object:
    """The ``default=`` of :func:`json.dumps` for numpy values (the one numpy-to-JSON rule of fuzzypass).

    A numpy integer becomes an int, a numpy float a float (``None`` where not finite: JSON has
    no number for it), an array its ``tolist()`` (Python numbers, nested; a NaN in an array
    stays a float, which ``allow_nan=False`` refuses); anything else is refused as
    :func:`json.dumps` refuses it.

    Raises:
        TypeError: For a value that is not a numpy number or array.

    Example:
        >>> import json
        >>> json.dumps({"a": np.float32("nan"), "b": np.int64(3), "c": np.arange(2)}, default=json_default)
        '{"a": null, "b": 3, "c": [0, 1]}'
        >>> json_default({1})
        Traceback (most recent call last):
        ...
        TypeError: not JSON: set
    """
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.floating):
        return finite_or_none(float(x))
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON: {type(x).__name__}")


def rounded_or_none(values: NDArray[np.float64], digits: int = 6) -> list[float | None]:
    """Every value of an array, flattened, rounded to ``digits`` (``None`` where not finite).

    Example:
        >>> rounded_or_none(np.array([[1 / 3, np.inf]]), 3)
        [0.333, None]
    """
    return [None if not math.isfinite(v) else round(v, digits) for v in np.ravel(values).tolist()]


def atomic_open(path: str | os.PathLike[str]) -> contextlib.AbstractContextManager[IO[bytes]]:
    """Open ``path`` for writing bytes so that readers see the old file or the whole new one.

    The data goes to a hidden temporary file in the same folder, is flushed to
    disk and then renamed over ``path``. If the block raises, the temporary file
    is removed and ``path`` is untouched.

    The one permission rule of fuzzypass: a file that already exists keeps its
    permissions; a new one gets the usual ``0666`` less the umask, as a plain
    ``open()`` would give it.

    Args:
        path: The file to write.

    Returns:
        A context manager giving the open binary file.

    Example:
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     with atomic_open(Path(d) / "a.txt") as fh:
        ...         _ = fh.write(b"hello")
        ...     (Path(d) / "a.txt").read_text(), len(list(Path(d).iterdir()))
        ('hello', 1)
    """
    return _atomic(Path(path))


@contextlib.contextmanager
def _atomic(target: Path) -> Iterator[IO[bytes]]:
    try:
        keep: int | None = stat.S_IMODE(target.stat().st_mode)
    except FileNotFoundError:
        keep = None
    tmp = target.with_name(f".{target.name}.{secrets.token_hex(6)}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "wb") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        if keep is not None:
            os.chmod(tmp, keep)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write(path: str | os.PathLike[str], data: str | bytes) -> None:
    """Write ``data`` (text as UTF-8) to ``path`` atomically (see :func:`atomic_open`).

    Example:
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     atomic_write(Path(d) / "b.txt", "grade 14.6")
        ...     (Path(d) / "b.txt").read_bytes()
        b'grade 14.6'
    """
    raw = data.encode("utf-8") if isinstance(data, str) else data
    with atomic_open(path) as fh:
        fh.write(raw)

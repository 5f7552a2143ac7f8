"""The shared helpers: explicit randomness, atomic writes with one permission rule, JSON numbers."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import numpy as np
import pytest

from fuzzypass.util import atomic_open, atomic_write, finite_or_none, fresh_seed, generator, rounded_or_none


def test_generator_is_explicit() -> None:
    g = np.random.default_rng(3)
    assert generator(g) is g
    assert generator(5).integers(1 << 30) == np.random.default_rng(5).integers(1 << 30)
    assert generator(np.int64(5)).integers(1 << 30) == np.random.default_rng(5).integers(1 << 30)
    for bad in (None, True, 1.5, "3"):
        with pytest.raises(TypeError, match="randomness is always explicit"):
            generator(bad)  # type: ignore[arg-type]


def test_fresh_seeds_differ() -> None:
    seeds = {fresh_seed() for _ in range(20)}
    assert len(seeds) > 15 and all(0 <= s < 2**32 for s in seeds)


def test_json_numbers() -> None:
    assert [finite_or_none(v) for v in (0, -1.5, np.float64(2), np.inf, -np.inf, np.nan)] == [
        0.0,
        -1.5,
        2.0,
        None,
        None,
        None,
    ]
    assert rounded_or_none(np.array([[1 / 3, np.nan], [np.inf, 2.0]]), 2) == [0.33, None, None, 2.0]


def test_atomic_write_new_file_gets_the_umask_mode(tmp_path: Path) -> None:
    old = os.umask(0o027)
    try:
        atomic_write(tmp_path / "a.txt", "hello")
    finally:
        os.umask(old)
    assert (tmp_path / "a.txt").read_text() == "hello"
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_atomic_write_keeps_an_existing_files_mode(tmp_path: Path) -> None:
    target = tmp_path / "b.bin"
    target.write_bytes(b"old")
    target.chmod(0o600)
    atomic_write(target, b"new")
    assert target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o600


def test_atomic_open_failure_leaves_the_old_file(tmp_path: Path) -> None:
    target = tmp_path / "c.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_open(target) as fh:
        fh.write(b"half")
        raise RuntimeError("disk on fire")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.txt"]

"""The fuzzylite CLI on given rows: the one helper of the tests that compare fuzzypass with it live.

``fuzzylite`` comes from Debian's package of that name (``make test`` installs it); without it the
tests that need it skip.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np

from fuzzypass.fuzzy.system import FuzzySystem


def need_fuzzylite() -> str:
    """The CLI's path, or skip the calling test."""
    import pytest

    exe = shutil.which("fuzzylite")
    if exe is None:
        pytest.skip("the fuzzylite CLI is not on PATH (make test installs the Debian package fuzzylite)")
    return exe


def run_fuzzylite(path: Path, system: FuzzySystem, x: np.ndarray, tmp_path: Path) -> np.ndarray:
    """Outputs (N, n_out) of the CLI for the system in ``path`` (``.fis`` or ``.fll``) on rows ``x`` (N, n_in).

    The rows go in as an ``.fld`` file with ``repr`` precision, the outputs come back with 15
    decimals; the inputs the CLI echoes must be ours, so the rows line up.
    """
    exe = need_fuzzylite()
    rows, out = tmp_path / "rows.fld", tmp_path / "out.fld"
    header = " ".join(v.name for v in system.inputs)
    rows.write_text(header + "\n" + "\n".join(" ".join(repr(float(v)) for v in row) for row in x) + "\n")
    fmt = "fll" if path.suffix.lower() == ".fll" else "fis"
    cmd = [exe, "-i", str(path), "-if", fmt, "-of", "fld", "-d", str(rows), "-dheader", "true",
           "-dinputs", "true", "-decimals", "15", "-o", str(out)]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0 and out.exists(), f"fuzzylite failed on {path}: {r.stderr}"
    table = np.array(
        [[float(v) for v in ln.split()] for ln in out.read_text().splitlines()[1:] if ln.strip()]
    )
    assert table.shape == (len(x), system.n_inputs + system.n_outputs), f"fuzzylite output of {path}"
    np.testing.assert_allclose(table[:, : system.n_inputs], x, rtol=0, atol=1e-12 * (1 + np.abs(x).max()))
    return table[:, system.n_inputs :]

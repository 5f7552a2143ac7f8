"""The gaps that real-world ``.fis`` files showed (issue 15, sections 1 to 4).

1. fuzzylite's ``som`` / ``mom`` / ``lom``: its sequential scan with a running
   value and a tolerance of 1e-6, which drifts on sets that peak very low.
2. Big grid-partition Sugeno systems: an output may have as many sets as the
   system may have rules.
3. Clearer refusals: type-2 systems, and one rule line more than ``NumRules``.
4. Names that fuzzylite's importer would merge: a warning from ``fis show``
   and ``dumps``.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fuzzypass.fuzzy import explain, infer, load

SYSTEMS = Path(__file__).parent / "systems"
LOW = SYSTEMS / "mom_low_plateau.fis"


def _fuzzylite() -> str:
    exe = shutil.which("fuzzylite")
    if exe is None:
        pytest.skip("the fuzzylite CLI is not on PATH (make test installs the Debian package fuzzylite)")
    return exe


def _run_fuzzylite(path: Path, names: list[str], x: np.ndarray, tmp_path: Path) -> np.ndarray:
    """Outputs (N, n_out) of the fuzzylite CLI on the rows ``x`` (N, n_in), with 15 decimals."""
    rows, out = tmp_path / "rows.fld", tmp_path / "out.fld"
    rows.write_text(" ".join(names) + "\n" + "\n".join(" ".join(repr(float(v)) for v in r) for r in x) + "\n")
    cmd = [_fuzzylite(), "-i", str(path), "-if", "fis", "-of", "fld", "-d", str(rows), "-dheader", "true",
           "-dinputs", "true", "-decimals", "15", "-o", str(out)]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
    assert r.returncode == 0, r.stderr
    table = np.array(
        [[float(v) for v in ln.split()] for ln in out.read_text().splitlines()[1:] if ln.strip()]
    )
    np.testing.assert_allclose(table[:, : x.shape[1]], x, rtol=0, atol=1e-12)
    return table[:, x.shape[1] :]


def _scan_reference(method: str, y: np.ndarray, agg: np.ndarray) -> float:
    """fuzzylite's som / mom / lom of one sampled set, as a plain loop (the test's own reading of it)."""
    top, lo, hi, open_plateau = -1.0, 0, 0, False
    for i, v in enumerate(agg):
        equal = abs(v - top) < 1e-6
        if method == "som":
            if v > top and not equal:
                top, lo = v, i
        elif method == "lom":
            if v > top or equal:
                top, hi = v, i
        elif v > top and not equal:
            top, lo, hi, open_plateau = v, i, i, True
        elif equal and open_plateau:
            hi = i
        elif v < top:
            open_plateau = False
    return float(y[lo] if method == "som" else y[hi] if method == "lom" else (y[lo] + y[hi]) / 2)


def _with_defuzz(method: str, tmp_path: Path) -> Path:
    path = tmp_path / f"low_{method}.fis"
    path.write_text(LOW.read_text().replace("DefuzzMethod='mom'", f"DefuzzMethod='{method}'"))
    return path


def _low_rows() -> np.ndarray:
    """Seeded rows (1200, 2): most of them fire only the two low-weight rules, or those first."""
    rng = np.random.default_rng(15)
    x = rng.uniform(0.0, 1.0, size=(1200, 2))
    x[::3, 0] = rng.uniform(0.9, 1.0, size=400)  # 'x is down' barely fires: the low sets peak
    return x


@pytest.mark.parametrize("method", ["som", "mom", "lom"])
def test_fuzzylite_scan_matches_a_plain_loop(method: str, tmp_path: Path) -> None:
    system = load(_with_defuzz(method, tmp_path))
    x = _low_rows()
    res = infer(system, x, compat="fuzzylite")
    for i in range(0, len(x), 37):
        e = explain(system, x[i], compat="fuzzylite")
        want = _scan_reference(method, e.samples[0], e.aggregated[0])
        assert res.outputs[i, 0] == pytest.approx(want, abs=1e-12), (i, x[i])


@pytest.mark.parametrize("method", ["som", "mom", "lom"])
def test_low_plateau_live_against_the_cli(method: str, tmp_path: Path) -> None:
    _fuzzylite()
    path = _with_defuzz(method, tmp_path)
    system = load(path)
    x = _low_rows()
    ref = _run_fuzzylite(path, [v.name for v in system.inputs], x, tmp_path)
    ours = infer(system, x, compat="fuzzylite").outputs
    assert np.array_equal(np.isnan(ours), np.isnan(ref))
    ok = ~np.isnan(ref)
    err = np.abs(ours[ok] - ref[ok]) / 10.0
    assert err.max() <= 1e-9, (method, err.max(), x[ok[:, 0]][np.argmax(err)])
    # The rows that matter: those where comparing each sample with the true maximum is off by
    # more than 1 % of the range (the drift of fuzzylite's running value).
    off = 0
    for i in np.flatnonzero(ok[:, 0]):
        e = explain(system, x[i], compat="fuzzylite")
        agg, y = e.aggregated[0], e.samples[0]
        near = np.flatnonzero(np.abs(agg - agg.max()) < 1e-6)
        naive = {"som": y[near[0]], "lom": y[near[-1]], "mom": (y[near[0]] + y[near[-1]]) / 2}[method]
        off += abs(naive - ref[i, 0]) > 0.1
    assert off >= 50, off

"""The engine against the tools themselves: the fuzzylite CLI and GNU Octave's fuzzy-logic-toolkit.

(a) fuzzylite, live: every fuzzylite test system (``tests/systems``, the
    paper's ``pass.fis``) on 1200 seeded rows (1000 random, inside and 10 %
    outside the input ranges, and 200 on the sets' breakpoints), through
    ``fuzzylite -i sys.fis -if fis -of fld -d rows.fld ...``, against
    ``evaluate(..., compat="fuzzylite")``.
(b) Octave: every Octave test system against the outputs committed in
    ``tests/data/octave`` (made by ``scripts/octave_expected.py``), always; and
    a live rerun of 40 rows per system when ``octave-cli`` is on PATH.
(c) The tools' own installed example systems (fuzzylite's examples and the
    toolkit's), where our parser reads them, live.

Agreement means: within 1e-6 of each output's range, and NaN exactly where the
tool gives NaN. Rows where Octave's evalfis stops with an error (a Sugeno
output with no rule left) must be rows where the engine reports an output
that nothing fired (and gives NaN there).
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

from fuzzylite_cli import need_fuzzylite, run_fuzzylite
from fuzzypass.fuzzy.engine import explain, infer
from fuzzypass.fuzzy.fis import FisFormatError, dump, load
from fuzzypass.fuzzy.norms import NORMS, Norm
from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable

ROOT = Path(__file__).resolve().parents[1]
OCTAVE_DATA = ROOT / "tests" / "data" / "octave"
TOLERANCE = 1e-6  # of each output's range
LIVE_OCTAVE_ROWS = 40  # per system: 30 random rows and 10 on breakpoints

FUZZYLITE_EXAMPLES = Path("/usr/share/doc/fuzzylite/examples")
OCTAVE_TOOLKIT = Path("/usr/share/octave/packages/fuzzy-logic-toolkit-0.4.6")


def _script() -> ModuleType:
    """``scripts/octave_expected.py``: the list of systems, their rows and the Octave runner."""
    name = "fuzzypass_octave_expected"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / "octave_expected.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


OE = _script()
FL_SYSTEMS = [s for s in OE.all_systems() if "fuzzylite" in s.tools]
OCTAVE_SYSTEMS = OE.octave_systems()


def _ids(items: list[Any]) -> list[str]:
    return [getattr(s, "name", None) or Path(s).stem for s in items]


def agreement(
    system: FuzzySystem, ours: np.ndarray, ref: np.ndarray, x: np.ndarray, what: str, compat: str
) -> float:
    """Assert ``ours`` matches ``ref`` (N, n_out) within TOLERANCE of the output ranges; the worst error.

    For ``mom`` / ``som`` / ``lom`` a row may differ where the maximum of the
    aggregated set is reached, up to the last bits, at several samples (see
    :func:`is_rounding_tie`); at most 1 % of the rows.
    """
    assert ours.shape == ref.shape, what
    span = np.array([hi - lo for lo, hi in (v.range for v in system.outputs)])
    nan_ours, nan_ref = np.isnan(ours), np.isnan(ref)
    mismatch = np.flatnonzero((nan_ours != nan_ref).any(axis=1))
    assert mismatch.size == 0, (
        f"{what}: NaN differs on {mismatch.size} rows, e.g. x={x[mismatch[0]].tolist()} "
        f"ours={ours[mismatch[0]].tolist()} tool={ref[mismatch[0]].tolist()}"
    )
    both = nan_ours | nan_ref
    err = np.where(both, 0.0, np.abs(np.where(both, 0.0, ours - ref))) / span
    off = err > TOLERANCE
    if system.defuzz_method in ("mom", "som", "lom"):
        ties = 0
        for i, o in zip(*np.nonzero(off), strict=True):
            if is_rounding_tie(system, x[i], int(o), float(ref[i, o]), compat):
                off[i, o], err[i, o] = False, 0.0
                ties += 1
        assert ties <= max(1, len(x) // 100), f"{what}: {ties} rows differ by rounding ties"
    worst = int(np.argmax(err.max(axis=1))) if err.size else 0
    max_err = float(err.max(initial=0.0))
    assert not off.any(), (
        f"{what}: error {max_err:.3g} of the range at x={x[worst].tolist()}: "
        f"ours={ours[worst].tolist()} tool={ref[worst].tolist()}"
    )
    return max_err


def is_rounding_tie(system: FuzzySystem, row: np.ndarray, o: int, tool: float, compat: str) -> bool:
    """The tool's ``mom`` / ``som`` / ``lom`` answer is ours if samples within 1e-12 of the maximum tie.

    Where the aggregated set has plateaus that are equal only in exact
    arithmetic, which sample is "the" maximum depends on the last bit of each
    degree: numpy's SIMD ``exp`` differs from glibc's (which Octave and
    fuzzylite use) in the last bit for about 5 % of arguments, enough to move
    ``som`` along such a plateau. Such a row agrees if the tool's answer is a
    sample (``som`` / ``lom``) or lies between the samples (``mom``) within
    1e-12 of the maximum.
    """
    e = explain(system, row, compat=compat)
    agg, y = e.aggregated[o], e.samples[o]
    near = y[agg >= agg.max() - 1e-12]
    if near.size < 2:
        return False
    if system.defuzz_method == "mom":
        return bool(near.min() <= tool <= near.max())
    return bool(
        np.min(np.abs(near - tool)) <= TOLERANCE * (system.outputs[o].range[1] - system.outputs[o].range[0])
    )


# ---------------------------------------------------------------------------
# (a) fuzzylite, live.


@pytest.mark.parametrize("sf", FL_SYSTEMS, ids=_ids(FL_SYSTEMS))
def test_fuzzylite_live(sf: Any, tmp_path: Path) -> None:
    system = load(sf.path, compat=sf.compat_for_loading)
    x = OE.input_rows(system)
    assert len(x) >= 1000
    ref = run_fuzzylite(sf.path, system, x, tmp_path)
    ours = infer(system, x, compat="fuzzylite")
    agreement(system, ours.outputs, ref, x, f"{sf.name} (fuzzylite)", "fuzzylite")
    # fuzzylite's NaN: no rule triggered, or a defuzzifier divided 0 by 0 (an all-zero set).
    assert np.all(ours.nothing_fired[np.isnan(ref)])


@pytest.mark.parametrize("norm", list(NORMS.values()), ids=lambda n: n.name)
def test_fuzzylite_reads_norm_names_as_recorded(norm: Norm, tmp_path: Path) -> None:
    """fuzzylite's .fis importer maps each name to the norm ``NORMS`` records, or rejects it."""
    exe = need_fuzzylite()
    v = Variable("x", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.5, 1.0)),))
    t_norm = norm.kind == "t"
    system = FuzzySystem(
        "n", "mamdani", (v,), (v,), (Rule((1,), (1,)),),
        and_method=norm.name if t_norm else "min", agg_method="max" if t_norm else norm.name,
    )  # fmt: skip
    dump(system, tmp_path / "n.fis")
    r = subprocess.run([exe, "n.fis", "n.fll"], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    fll = (tmp_path / "n.fll").read_text()
    if norm.fuzzylite is None:
        assert "not registered" in r.stdout + r.stderr and not fll
    else:
        assert f"{'conjunction' if t_norm else 'aggregation'}: {norm.fuzzylite}\n" in fll, fll


@pytest.mark.parametrize("sf", OE.all_systems(), ids=_ids(OE.all_systems()))
def test_tools_lines_agree_with_the_norm_registry(sf: Any) -> None:
    """A test system names a tool only if that tool takes each of its operator names (see ``NORMS``)."""
    system = load(sf.path, compat=sf.compat_for_loading)
    for name in (system.and_method, system.or_method, system.imp_method, system.agg_method):
        norm = NORMS[name]
        assert norm.matlab or "matlab" not in sf.tools, name
        assert norm.octave or "octave" not in sf.tools, name
        assert norm.fuzzylite is not None or "fuzzylite" not in sf.tools, name


# ---------------------------------------------------------------------------
# (b) Octave: the committed outputs, and a live rerun.


def _octave_data(name: str) -> dict[str, np.ndarray]:
    f = OCTAVE_DATA / f"{name}.npz"
    if not f.exists():
        pytest.fail(f"{f} is missing: run .venv/bin/python scripts/octave_expected.py {name}")
    with np.load(f, allow_pickle=False) as data:
        return {k: data[k] for k in data.files}


def check_octave(sf: Any, x: np.ndarray, y: np.ndarray, failed: np.ndarray, what: str) -> float:
    system = load(sf.path, compat="octave")
    ours = infer(system, x, compat="octave")
    ok = ~failed
    err = agreement(system, ours.outputs[ok], y[ok], x[ok], what, "octave")
    # evalfis stopped with an error there: some Sugeno output had no rule left.
    assert system.type == "sugeno" or not failed.any()
    assert np.all(ours.nothing_fired[failed].any(axis=1)), f"{what}: Octave failed where rules fired"
    assert np.all(np.isnan(ours.outputs[failed][ours.nothing_fired[failed]]))
    return err


@pytest.mark.parametrize("sf", OCTAVE_SYSTEMS, ids=_ids(OCTAVE_SYSTEMS))
def test_octave_committed(sf: Any) -> None:
    data = _octave_data(sf.name)
    assert len(data["x"]) >= 1000 and int(data["points"]) == 101
    check_octave(sf, data["x"], data["y"], data["failed"], f"{sf.name} (committed Octave outputs)")


def test_every_octave_system_has_committed_outputs() -> None:
    names = {s.name for s in OCTAVE_SYSTEMS}
    assert names == {f.stem for f in OCTAVE_DATA.glob("*.npz")}
    assert {"shoulders_probor"} <= {s.name for s in FL_SYSTEMS} - names  # Octave rejects shoulders


def _octave_examples() -> list[Path]:
    return sorted(OCTAVE_TOOLKIT.glob("*.fis")) if OCTAVE_TOOLKIT.is_dir() else []


@pytest.fixture(scope="module")
def octave_live() -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """One octave-cli run for every live job: ``name -> (x, y, failed)``."""
    if not OE.octave_available():
        pytest.skip("octave-cli is not on PATH (the committed Octave outputs are still checked)")
    jobs: dict[str, tuple[Path, np.ndarray]] = {}
    for sf in OCTAVE_SYSTEMS:
        x = _octave_data(sf.name)["x"]
        n_random = OE.RANDOM_ROWS
        pick = np.r_[0 : LIVE_OCTAVE_ROWS * 3 // 4, n_random : n_random + LIVE_OCTAVE_ROWS // 4]
        jobs[sf.name] = (sf.path, x[pick[pick < len(x)]])
    for path in _octave_examples():
        try:
            system = load(path, compat="octave")
        except FisFormatError:
            continue
        jobs[f"example:{path.stem}"] = (path, OE.input_rows(system, 40, seed=7))
    results, _version = OE.run_octave(list(jobs.values()), timeout=120)
    return {name: (x, y, failed) for (name, (_, x)), (y, failed) in zip(jobs.items(), results, strict=True)}


@pytest.mark.parametrize("sf", OCTAVE_SYSTEMS, ids=_ids(OCTAVE_SYSTEMS))
def test_octave_live(sf: Any, octave_live: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]) -> None:
    x, y, failed = octave_live[sf.name]
    check_octave(sf, x, y, failed, f"{sf.name} (live Octave)")
    # The committed outputs are what this Octave gives.
    data = _octave_data(sf.name)
    idx = np.array([np.flatnonzero((data["x"] == row).all(axis=1))[0] for row in x])
    np.testing.assert_array_equal(failed, data["failed"][idx])
    span = np.array([hi - lo for lo, hi in (v.range for v in load(sf.path, compat="octave").outputs)])
    np.testing.assert_allclose(
        y, data["y"][idx], rtol=0, atol=1e-12 * span.min(), err_msg=f"{sf.name}: live vs committed"
    )


# ---------------------------------------------------------------------------
# (c) The tools' own example systems.


def _fuzzylite_examples() -> list[Path]:
    found = sorted(FUZZYLITE_EXAMPLES.rglob("*.fis")) if FUZZYLITE_EXAMPLES.is_dir() else []
    return found + _octave_examples()


def _load_or_skip(path: Path, compat: str) -> FuzzySystem:
    try:
        return load(path, compat=compat)
    except FisFormatError as e:
        pytest.skip(f"our parser does not read it: {e}")


FL_EXAMPLES = _fuzzylite_examples()


@pytest.mark.parametrize("path", FL_EXAMPLES or [None], ids=_ids(FL_EXAMPLES) or ["none"])
def test_fuzzylite_examples(path: Path | None, tmp_path: Path) -> None:
    if path is None:
        pytest.skip("no example systems of fuzzylite or of Octave's toolkit are installed")
    system = _load_or_skip(path, "fuzzylite")  # its own kinds, hedges and Tsukamoto are read
    x = OE.input_rows(system, 1000, seed=11)
    ref = run_fuzzylite(path, system, x, tmp_path)
    agreement(
        system, infer(system, x, compat="fuzzylite").outputs, ref, x, f"{path} (fuzzylite)", "fuzzylite"
    )


OCTAVE_EXAMPLES = _octave_examples()


@pytest.mark.parametrize("path", OCTAVE_EXAMPLES or [None], ids=_ids(OCTAVE_EXAMPLES) or ["none"])
def test_octave_examples(
    path: Path | None, octave_live: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]
) -> None:
    if path is None:
        pytest.skip("Octave's fuzzy-logic-toolkit examples are not installed")
    system = _load_or_skip(path, "octave")
    x, y, failed = octave_live[f"example:{path.stem}"]
    sf = OE.SystemFile(path.stem, path, frozenset({"octave"}))
    check_octave(sf, x, y, failed, f"{path} (live Octave)")
    assert system.n_inputs == x.shape[1]

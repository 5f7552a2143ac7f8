"""The fast form of a system (fuzzypass.fuzzy.kernels) gives the general path's bits, everywhere."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fuzzypass
from fuzzypass.fuzzy import BUILTIN_SYSTEMS, engine, inference, kernels
from fuzzypass.fuzzy.compiler import compiled
from fuzzypass.fuzzy.fis import load
from fuzzypass.fuzzy.membership import MEMBERSHIP_KINDS
from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable

MODES = ("matlab", "octave", "fuzzylite")
SYSTEMS_DIR = Path(__file__).parent / "systems"
# every MATLAB set kind an input may use (the Sugeno-only output kinds left out)
KINDS = tuple(name for name, kind in MEMBERSHIP_KINDS.items() if not kind.sugeno and kind.fuzzylite is None)
# fuzzylite's own kinds, evaluated in compat="fuzzylite" only
FL_KINDS = tuple(name for name, kind in MEMBERSHIP_KINDS.items() if kind.fuzzylite is not None)


def reference(system: FuzzySystem, x: np.ndarray, compat: str) -> tuple[np.ndarray, np.ndarray]:
    """The general path (what the engine did before the fast form), one chunk."""
    cp = compiled(system, compat, None)
    return inference.infer_chunk(cp, np.asarray(x, dtype=float))


def bits(a: np.ndarray) -> np.ndarray:
    """The bit patterns, every NaN the same (NaN payloads are not results)."""
    return np.where(np.isnan(a), np.nan, a).view(np.int64)


def assert_same_bits(system: FuzzySystem, x: np.ndarray, compat: str) -> None:
    got = engine.infer(system, x, compat=compat)
    want_y, want_none = reference(system, x, compat)
    np.testing.assert_array_equal(bits(got.outputs), bits(want_y))
    np.testing.assert_array_equal(got.nothing_fired, want_none)


def random_term(rng: np.random.Generator, lo: float, hi: float, kind: str) -> Term:
    pts = np.sort(rng.uniform(lo - 2, hi + 2, 4))
    if rng.random() < 0.3:  # round breakpoints, shoulders and equal points
        pts = np.sort(np.round(pts))
    width = float(rng.uniform(0.1, hi - lo))
    slope = float(rng.choice([-1, 1]) * rng.uniform(0.05, 5))
    params = {
        "trimf": pts[:3], "trapmf": pts, "pimf": pts, "smf": pts[:2], "zmf": pts[:2],
        "gaussmf": [width, pts[1]], "gauss2mf": [width, pts[1], width, pts[2]],
        "gbellmf": [width, 2.0, pts[1]], "sigmf": [slope, pts[1]],
        "dsigmf": [abs(slope), pts[1], abs(slope), pts[2]],
        "psigmf": [abs(slope), pts[1], -abs(slope), pts[2]],
        "concavemf": pts[:2] if rng.random() < 0.5 else pts[1::-1], "cosinemf": [pts[1], width],
        "spikemf": [pts[1], width], "semiellipsemf": pts[:2],
        "discretemf": np.ravel(np.c_[np.unique(pts), rng.random(np.unique(pts).size)]),
    }[kind]  # fmt: skip
    return Term(f"t{rng.integers(100)}", kind, tuple(float(p) for p in params))


def random_system(seed: int, fuzzylite: bool = False) -> FuzzySystem:
    """A Mamdani system the fast form covers most of the time (max aggregation, min / max norms).

    With ``fuzzylite``, its sets are of fuzzylite's own kinds and triangles, its consequents positive.
    """
    rng = np.random.default_rng(seed)
    n_in, n_out = int(rng.integers(1, 5)), int(rng.integers(1, 3))
    kinds = ("trimf", "trapmf") if rng.random() < 0.6 else KINDS
    if fuzzylite:
        kinds = (*FL_KINDS, "trimf")
    variables = []
    for i in range(n_in + n_out):
        lo = float(rng.uniform(-10, 10)) if rng.random() < 0.7 else 0.0
        hi = lo + float(rng.uniform(0.5, 20))
        n_terms = int(rng.integers(1, 6))
        ts = tuple(random_term(rng, lo, hi, str(rng.choice(kinds))) for _ in range(n_terms))
        variables.append(Variable(f"v{i}", (lo, hi), ts))
    ins, outs = variables[:n_in], variables[n_in:]
    rules = []
    for _ in range(int(rng.integers(1, 25))):
        ante = tuple(int(rng.integers(-len(v.terms), len(v.terms) + 1)) for v in ins)
        cons = tuple(int(rng.integers(-len(v.terms), len(v.terms) + 1)) for v in outs)
        if rng.random() < 0.7 or fuzzylite:  # fuzzylite: NOT on the degree keeps the general path
            cons = tuple(abs(c) for c in cons)
        weight = 1.0 if rng.random() < 0.7 else float(rng.choice([0.5, 0.25, 0.0, 0.9]))
        rules.append(Rule(ante, cons, weight, int(rng.choice([1, 1, 2]))))
    return FuzzySystem(
        "r", "mamdani", tuple(ins), tuple(outs), tuple(rules),
        and_method="min" if rng.random() < 0.9 else "prod",
        or_method="max" if rng.random() < 0.9 else "probor",
        imp_method=str(rng.choice(["min", "min", "prod"])),
        agg_method="max" if rng.random() < 0.9 else str(rng.choice(["sum", "probor"])),
        defuzz_method=str(rng.choice(["centroid", "centroid", "centroid", "bisector", "mom", "som", "lom"])),
    )  # fmt: skip


def edge_rows(system: FuzzySystem, rng: np.random.Generator, n: int) -> np.ndarray:
    """Rows mixing random values, set breakpoints exactly, values outside the ranges, NaN, inf and -0."""
    lo = np.array([v.range[0] for v in system.inputs])
    hi = np.array([v.range[1] for v in system.inputs])
    x = rng.uniform(lo - 1, hi + 1, size=(n, system.n_inputs))
    for i, var in enumerate(system.inputs):
        points = np.array(
            [p for t in var.terms for p in t.params] + [var.range[0], var.range[1]], dtype=float
        )
        pick = rng.random(n) < 0.4
        x[pick, i] = rng.choice(points, size=int(pick.sum()))
        special = rng.random(n) < 0.06
        x[special, i] = rng.choice([np.nan, np.inf, -np.inf, -0.0, 0.0, 1e300], size=int(special.sum()))
    return x


@pytest.mark.parametrize("name", list(BUILTIN_SYSTEMS))
@pytest.mark.parametrize("compat", MODES)
def test_shipped_systems_take_the_fast_path_with_the_same_bits(name: str, compat: str) -> None:
    system = fuzzypass.load_system(name)
    assert compiled(system, compat, None).fast is not None
    rng = np.random.default_rng(7)
    x = edge_rows(system, rng, 3000)
    x[:500] = np.round(x[:500] * 4) / 4  # on the breakpoints of the shipped sets
    assert_same_bits(system, x, compat)


@pytest.mark.parametrize("path", sorted(SYSTEMS_DIR.glob("*.fis")), ids=lambda p: p.stem)
@pytest.mark.parametrize("compat", MODES)
def test_interop_systems_same_bits(path: Path, compat: str) -> None:
    system = load(path, compat="octave")
    try:
        compiled(system, compat, None)
    except ValueError:
        pytest.skip("not valid in this mode")
    assert_same_bits(system, edge_rows(system, np.random.default_rng(3), 400), compat)


@pytest.mark.parametrize("chunk", range(12))
def test_generated_systems_same_bits(chunk: int) -> None:
    fast = 0
    for seed in range(chunk * 40, chunk * 40 + 40):
        system = random_system(seed)
        rng = np.random.default_rng(seed)
        x = edge_rows(system, rng, 200)
        for compat in MODES:
            fast += compiled(system, compat, None).fast is not None
            assert_same_bits(system, x, compat)
    assert fast >= 40  # most generated systems exercise the fast form, not only the fallback


@pytest.mark.parametrize("chunk", range(3))
def test_generated_systems_with_fuzzylites_kinds_same_bits(chunk: int) -> None:
    fast = 0
    for seed in range(chunk * 20, chunk * 20 + 20):
        system = random_system(1000 + seed, fuzzylite=True)
        assert {t.kind for v in system.inputs for t in v.terms} - {"trimf", *FL_KINDS} == set()
        x = edge_rows(system, np.random.default_rng(seed), 200)
        fast += compiled(system, "fuzzylite", None).fast is not None
        assert_same_bits(system, x, "fuzzylite")
    assert fast >= 10


def test_points_other_than_the_default() -> None:
    system = fuzzypass.load_system("paper")
    x = edge_rows(system, np.random.default_rng(1), 500)
    for compat in MODES:
        for points in (2, 3, 57, 400):
            cp = compiled(system, compat, points)
            assert cp.fast is not None
            got = engine.infer(system, x, compat=compat, points=points)
            want = inference.infer_chunk(cp, x)
            np.testing.assert_array_equal(bits(got.outputs), bits(want[0]))


@pytest.mark.parametrize("compat", MODES)
def test_a_row_gives_the_same_bits_alone_and_in_any_batch(compat: str) -> None:
    system = fuzzypass.load_system("paper")
    x = edge_rows(system, np.random.default_rng(5), 1500)
    whole = engine.evaluate(system, x, compat=compat)
    for start, stop in ((0, 1), (7, 8), (3, 5), (10, 523), (100, 1500)):
        np.testing.assert_array_equal(
            bits(engine.evaluate(system, x[start:stop], compat=compat)), bits(whole[start:stop])
        )


def test_systems_outside_the_fast_form_keep_the_general_path() -> None:
    paper = fuzzypass.load_system("paper")
    assert compiled(paper.with_(agg_method="sum"), "matlab", None).fast is None
    assert compiled(paper.with_(and_method="prod"), "matlab", None).fast is None
    x = np.random.default_rng(0).uniform(0, [18, 6, 6, 18], size=(50, 4))
    s = paper.with_(agg_method="probor")
    np.testing.assert_array_equal(engine.evaluate(s, x), reference(s, x, "matlab")[0])


def test_threads_share_a_compiled_system() -> None:
    # The page server evaluates from several threads: the fast form's cached arrays are read-only.
    import concurrent.futures

    system = fuzzypass.load_system("paper")
    batches = [
        edge_rows(system, np.random.default_rng(i), n) for i, n in enumerate((1, 37, 264, 660, 1500) * 4)
    ]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda x: bits(engine.evaluate(system, x)), batches))
    want = [bits(reference(system, x, "matlab")[0]) for x in batches]
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)


@pytest.mark.parametrize("compat", MODES)
def test_big_batches_sorted_into_windows_same_bits(compat: str) -> None:
    system = fuzzypass.load_system("paper")
    x = edge_rows(system, np.random.default_rng(11), 9000)  # above the size from which rows are sorted
    assert x.shape[0] >= inference.SORT_MIN
    assert_same_bits(system, x, compat)


def test_sorted_windows_on_generated_systems(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(inference, "SORT_MIN", 2)
    monkeypatch.setattr(inference, "SORT_BLOCK", 97)  # several blocks, odd sizes
    sorted_runs = 0
    for seed in range(300):
        system = random_system(seed)
        x = edge_rows(system, np.random.default_rng(seed), 300)
        for compat in MODES:
            plan = compiled(system, compat, None).fast
            if plan is not None and plan.sortable:
                sorted_runs += kernels.sort_order(plan, np.ascontiguousarray(x.T)) is not None
            assert_same_bits(system, x, compat)
    assert sorted_runs >= 30  # the sorted path ran, not only the fallbacks


def _compiled_then_alive(base: FuzzySystem, count: int) -> tuple[list[int], FuzzySystem | None]:
    """Compile ``count`` renamed copies of ``base``, dropping each: which copies are still alive, and the last."""
    import gc
    import weakref

    refs = []
    for i in range(count):
        system = base.with_(name=f"upload{i}")
        compiled(system, "matlab", None)
        refs.append(weakref.ref(system))
        del system
    gc.collect()
    return [i for i, r in enumerate(refs) if r() is not None], refs[-1]()


def test_compiled_systems_do_not_outlive_the_cache() -> None:
    """A server compiles every uploaded system: the cache keeps the MAX_COMPILED latest, not all."""
    from fuzzypass.fuzzy.compiler import MAX_COMPILED

    count = MAX_COMPILED + 40
    alive, latest = _compiled_then_alive(fuzzypass.load_system("paper"), count)
    assert len(alive) <= MAX_COMPILED
    assert alive == list(range(count - len(alive), count))  # the latest ones
    assert latest is not None and compiled(latest, "matlab", None).system is latest


def test_compiled_cache_is_bounded_by_rules_too() -> None:
    """Large systems count by their rules: a few of them fill the cache, the latest always stays."""
    from fuzzypass.fuzzy.compiler import MAX_COMPILED_RULES

    paper = fuzzypass.load_system("paper")
    per = MAX_COMPILED_RULES // 4 + 1  # four of them are over the budget
    big = paper.with_(rules=(paper.rules * (per // len(paper.rules) + 1))[:per])
    alive, _ = _compiled_then_alive(big, 8)
    assert alive == [5, 6, 7]
    huge = paper.with_(rules=paper.rules * (MAX_COMPILED_RULES // len(paper.rules) + 1))
    cp = compiled(huge, "matlab", None)
    assert compiled(huge, "matlab", None) is cp  # over the budget alone, and still cached

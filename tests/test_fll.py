"""fuzzylite's FLL format: reading, writing, round trips, and the Debian examples against the fuzzylite CLI.

The live checks run the fuzzylite CLI (Debian package ``fuzzylite``) and skip
without it: its own ``.fis`` -> FLL export must read back as the ``.fis``
system, and every FLL example it ships that fuzzypass reads must evaluate in
``compat="fuzzylite"`` as the CLI does, within 1e-9 of each output's range on
1,000 seeded rows. The examples fuzzypass refuses are printed with the reason.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from fuzzylite_cli import need_fuzzylite, run_fuzzylite
from fuzzypass import fuzzy
from fuzzypass.fuzzy import fis, fll, membership
from fuzzypass.fuzzy.engine import infer
from fuzzypass.fuzzy.fis import FisFormatError
from fuzzypass.fuzzy.system import FuzzySystem, Rule, SystemError_, Term, Variable

ROOT = Path(__file__).resolve().parents[1]
SYSTEMS = sorted((ROOT / "tests" / "systems").glob("*.fis"))
EXAMPLES = Path("/usr/share/doc/fuzzylite/examples")
EXAMPLE_FILES = sorted(EXAMPLES.glob("**/*.fll"))
ROWS = 1000
TOLERANCE = 1e-9  # of each output's range

DIMMER = """Engine: dimmer
InputVariable: ambient
  enabled: true
  range: 0.000 1.000
  lock-range: false
  term: DARK Triangle 0.000 0.250 0.500
  term: BRIGHT Trapezoid 0.500 0.750 1.000 1.000
OutputVariable: power
  enabled: true
  range: 0.000 1.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  lock-previous: false
  term: LOW Gaussian 0.250 0.100
  term: HIGH Bell 0.750 0.200 2.000
RuleBlock:
  enabled: true
  conjunction: none
  disjunction: none
  implication: Minimum
  activation: General
  rule: if ambient is DARK then power is HIGH
  rule: if ambient is not DARK then power is LOW with 0.5
"""


def _fis_systems() -> list[Path]:
    # The Octave-only systems use hedges or names fuzzylite does not know.
    return [p for p in SYSTEMS if "octave" not in p.stem]


def test_reads_terms_in_fuzzylites_parameter_order() -> None:
    engine = fll.read(DIMMER)
    s = engine.system
    assert engine.resolution == 200
    assert (s.type, s.imp_method, s.agg_method, s.defuzz_method) == ("mamdani", "min", "max", "centroid")
    assert s.outputs[0].terms == (
        Term("LOW", "gaussmf", (0.1, 0.25)),
        Term("HIGH", "gbellmf", (0.2, 2.0, 0.75)),
    )
    assert s.rules == (Rule((1,), (2,)), Rule((-1,), (1,), 0.5))


@pytest.mark.parametrize("path", [*SYSTEMS, Path(fuzzy.builtin_path("paper"))], ids=lambda p: p.stem)
def test_round_trip_fis_fll_fis(path: Path) -> None:
    """.fis -> FLL -> system is the .fis system (FLL keeps no Version), and its .fis text is the same."""
    compat = "octave" if "octave" in path.stem else "matlab"
    system = fis.load(path, compat=compat)
    try:
        text = fll.dumps(system)
    except FisFormatError as exc:  # hedges: FLL has other ones
        assert "hedge" in str(exc)
        return
    back = fll.loads(text)
    # FLL has one name for each norm: Octave's aliases come back as MATLAB's names.
    alias = {"algebraic_product": "prod", "algebraic_sum": "probor"}
    methods = ("and_method", "or_method", "imp_method", "agg_method")
    system = system.with_(**{m: alias.get(getattr(system, m), getattr(system, m)) for m in methods})
    assert back == system.with_(version=None)
    assert fis.dumps(back) == fis.dumps(system.with_(version=None))
    assert fll.dumps(back) == text  # FLL -> system -> FLL


def test_round_trip_fll_system_fll() -> None:
    s = fll.loads(DIMMER)
    assert fll.loads(fll.dumps(s)) == s
    assert fll.loads(fll.dumps(s, resolution=200)) == s
    assert fll.read(fll.dumps(s, resolution=200)).resolution == 200


@pytest.mark.parametrize("path", _fis_systems(), ids=lambda p: p.stem)
def test_fuzzylites_own_export_reads_as_the_fis(path: Path) -> None:
    """fuzzylite's .fis importer and FLL exporter agree with our reader on every term, norm and rule."""
    exe = need_fuzzylite()
    r = subprocess.run(
        # 15 decimals: at its default of 3 the exporter would write a weight of 2e-5 as 0.000
        [exe, "-i", str(path), "-if", "fis", "-of", "fll", "-decimals", "15"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    system = fis.load(path, compat="fuzzylite")
    if "factory error" in r.stdout + r.stderr:  # a norm name fuzzylite's importer lacks (algebraic_sum)
        pytest.skip(f"fuzzylite cannot import {path.name}")
    assert fll.loads(r.stdout, source=path.name) == system.with_(version=None)


RULE = "rule: if ambient is DARK then power is HIGH"


@pytest.mark.parametrize(
    ("old", "new", "line", "message"),
    [
        (
            "Triangle 0.000 0.250 0.500",
            "Triangle 0.000 0.250",
            6,
            "expected 3 parameters for Triangle, got 2",
        ),
        (
            "Triangle 0.000 0.250 0.500",
            "Triangle 0 0.25 0.5 0.5",
            6,
            "a height other than 1 is not supported",
        ),
        (
            "Triangle 0.000 0.250 0.500",
            "Triangle 0 0.25 0.5 1 1",
            6,
            "expected 3 parameters for Triangle, got 5",
        ),
        ("Triangle 0.000 0.250 0.500", "Triangle 0 0.25 x", 6, "Triangle parameter: 'x' is not a number"),
        ("Triangle 0.000 0.250 0.500", "Discrete 0 0 0.5", 6, "term 'DARK': a height other than 1 is not"),
        (
            "Triangle 0.000 0.250 0.500",
            "Discrete 0 0 0.5 1 0.2 0",
            6,
            "term 'DARK': the x values of discretemf must increase, got [0 0.5 0.2]",
        ),
        (
            "power is HIGH\n",
            "power is HIGH\n  rule: if power is LOW then power is HIGH\n",
            25,
            "an output in an antecedent (chained rules): this engine is no single fuzzy system",
        ),
        ("Triangle 0.000 0.250 0.500", "Function 0.25*x", 6, "Function terms are not supported in inputs"),
        ("Triangle 0.000 0.250 0.500", "Wobble 1", 6, "unknown term kind 'Wobble'"),
        ("aggregation: Maximum", "aggregation: Minimum", 12, "unknown aggregation 'Minimum'"),
        ("Centroid 200", "Centre 200", 13, "unknown defuzzifier 'Centre 200'"),
        ("Centroid 200", "Centroid 1.5", 13, "resolution must be a whole number in 2..100000, got 1.5"),
        ("default: nan", "default: 0", 14, "default: 0: this engine is no single fuzzy system"),
        ("default: nan", "default: zero", 14, "default: 'zero' is not a number"),
        ("lock-range: false", "lock-range: true", 5, "lock-range: true: this engine is no single fuzzy"),
        ("lock-range: false", "lock-range: yes", 5, "lock-range: expected true or false, got 'yes'"),
        ("lock-previous: false", "lock-previous: true", 15, "lock-previous: true: this engine is no single"),
        ("enabled: true", "enabled: false", 3, "enabled: false"),
        ("is DARK then", "is any then", 24, "a clause 'is any': this engine is no single fuzzy system"),
        (
            "is DARK then",
            "is very any then",
            24,
            "'any' (fuzzylite's Any hedge) is read alone only",
        ),
        ("is DARK then", "is very not DARK then", 24, "'very not' (a hedge before 'not') is not supported"),
        ("is DARK then", "is somewhat very DARK then", 24, "hedges 'somewhat very' are not supported"),
        ("is DARK then", "is DIM then", 24, "input 'ambient' has no term 'DIM'"),
        ("if ambient is DARK", "if light is DARK", 24, "unknown input variable 'light'"),
        ("if ambient is DARK", "if (ambient is DARK)", 24, "rules with parentheses are not supported"),
        ("power is HIGH\n", "power is HIGH with 2\n", 24, "rule weight must be in [0, 1], got 2"),
        (
            "if ambient is DARK",
            "if ambient are DARK",
            24,
            "expected 'is' after 'ambient' in the antecedent, got 'are'",
        ),
        ("power is HIGH\n", "power\n", 24, "incomplete consequent"),
        ("if ambient is DARK", "when ambient is DARK", 24, "expected 'if ... then ...'"),
        ("conjunction: none", "conjunction: Maximum", 20, "unknown conjunction 'Maximum'"),
        ("conjunction: none", "weird: 1", 20, "unknown key 'weird' in RuleBlock"),
        (
            "  enabled: true\n  range: 0.000 1.000",
            "  enabled: true\n  range: 0 1 2",
            4,
            "range needs 2 numbers",
        ),
        ("Engine: dimmer", "Engine: dimmer\nnonsense", 2, "expected 'key: value'"),
    ],
)
def test_errors_name_the_line(old: str, new: str, line: int, message: str) -> None:
    text = DIMMER.replace(old, new, 1)
    assert text != DIMMER
    with pytest.raises(FisFormatError) as err:
        fll.loads(text, source="d.fll")
    assert message in str(err.value)
    assert err.value.line == line
    assert str(err.value).startswith(f"d.fll, line {line}: ")


def test_refuses_what_fuzzypass_cannot_evaluate() -> None:
    hybrid = (
        DIMMER + "RuleBlock: second\n  implication: Minimum\n  rule: if ambient is DARK then power is LOW\n"
    )
    no_implication = DIMMER + "RuleBlock: second\n  rule: if ambient is DARK then power is LOW\n"
    with pytest.raises(
        FisFormatError, match="line 26: a rule block with rules on a Mamdani output needs an impl"
    ):
        fll.read(no_implication)
    # An engine of rule blocks reads (tests/test_fll_network.py), but as no single system.
    assert fll.read(hybrid).network is not None
    with pytest.raises(
        FisFormatError, match=r"line 26: a second RuleBlock \(an engine of several rule blocks\)"
    ):
        fll.loads(hybrid)
    locked = hybrid.replace("lock-range: false", "lock-range: true", 1)
    with pytest.raises(FisFormatError, match="line 26: a second RuleBlock"):  # the blocks first
        fll.loads(locked)
    tsukamoto = DIMMER.replace("Centroid 200", "WeightedAverage Tsukamoto")
    with pytest.raises(
        FisFormatError,
        match=r"line 13: .* over term 'LOW' is not supported \(Tsukamoto inference takes monotonic",
    ):
        fll.loads(tsukamoto)
    sugeno = DIMMER.replace("Centroid 200", "WeightedAverage TakagiSugeno")
    with pytest.raises(FisFormatError, match=r"line 13: .*not supported \(Takagi-Sugeno takes Constant"):
        fll.loads(sugeno)
    mixed = DIMMER.replace(
        "then power is HIGH\n", "or ambient is BRIGHT and ambient is DARK then power is HIGH\n"
    )
    with pytest.raises(FisFormatError, match="line 24: rules mixing 'and' and 'or' are not supported"):
        fll.loads(mixed)


def test_writer_refuses_what_fll_cannot_say() -> None:
    x = Variable("pass grade", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.5, 1.0)),))
    y = Variable("y", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.5, 1.0)),))
    s = FuzzySystem("s", "mamdani", (x,), (y,), (Rule((1,), (1,)),))
    with pytest.raises(FisFormatError, match="input name 'pass grade' cannot be written to an FLL file"):
        fll.dumps(s)
    s = s.with_(inputs=(x.__class__("x", x.range, x.terms),), rules=(Rule((0,), (1,)),))
    with pytest.raises(FisFormatError, match="rule 1: a rule without antecedent"):
        fll.dumps(s)


def test_format_by_extension(tmp_path: Path) -> None:
    s = fll.loads(DIMMER)
    fuzzy.dump(s, tmp_path / "d.fll")
    fuzzy.dump(s, tmp_path / "d.fis")
    assert (tmp_path / "d.fll").read_text().startswith("Engine: dimmer\n")
    assert (tmp_path / "d.fis").read_text().startswith("[System]\n")
    assert fuzzy.load(tmp_path / "d.fll") == s
    assert fuzzy.load_system(tmp_path / "d.fll") == s
    assert fuzzy.load(tmp_path / "d.fis") == s.with_(version="2.0")
    assert fuzzy.loads(DIMMER, source="up.fll") == s
    assert fuzzy.loads(fuzzy.dumps(s, format="fll"), format="fll") == s
    with pytest.raises(FisFormatError, match=r"up\.fis, line 1"):
        fuzzy.loads(DIMMER, source="up.fis")
    with pytest.raises(ValueError, match="format must be one of"):
        fuzzy.dumps(s, format="json")


# ---------------------------------------------------------------------------
# The Debian package's examples, live.


def _example_id(p: Path) -> str:
    return str(p.relative_to(EXAMPLES))


def _rows(system: FuzzySystem, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo = np.array([v.range[0] for v in system.inputs])
    hi = np.array([v.range[1] for v in system.inputs])
    return lo + rng.random((ROWS, system.n_inputs)) * (hi - lo)


def test_examples_are_there() -> None:
    if not EXAMPLES.is_dir():
        pytest.skip("the Debian package fuzzylite is not installed")
    assert len(EXAMPLE_FILES) >= 31
    read, refused = [], []
    for path in EXAMPLE_FILES:
        try:
            fll.read(path.read_text(), source=_example_id(path))
            read.append(_example_id(path))
        except FisFormatError as exc:
            refused.append(str(exc))
    print(f"{len(read)} of {len(EXAMPLE_FILES)} read; refused:", *refused, sep="\n  ")
    # All of them: the two approximation.fll with their Function terms (sin(inputX)/inputX) and 'is any'.
    assert refused == [] and len(read) == len(EXAMPLE_FILES)


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=_example_id)
def test_debian_example_against_the_cli(path: Path, tmp_path: Path) -> None:
    need_fuzzylite()
    try:
        engine = fll.read(path.read_text(), source=_example_id(path))
    except FisFormatError as exc:
        print(f"refused: {exc}")
        # The reason is one fuzzypass states (never a parse slip on a valid file).
        assert "not supported" in str(exc)
        return
    # The plain engines as one system, the others as fuzzylite's engine of rule blocks.
    system = engine.system or _network_system(engine)
    x = _rows(system, seed=sum(path.name.encode()))
    ref = run_fuzzylite(path, system, x, tmp_path)
    ours = engine.evaluate(x)
    if engine.system is not None:
        assert np.array_equal(ours, infer(system, x, compat="fuzzylite", points=engine.resolution).outputs)
    span = np.array([hi - lo for lo, hi in (v.range for v in system.outputs)])
    assert np.array_equal(np.isnan(ours), np.isnan(ref)), f"{path}: NaN differs"
    err = np.where(np.isnan(ref), 0.0, np.abs(np.nan_to_num(ours - ref))) / span
    worst = np.unravel_index(int(np.argmax(err)), err.shape)
    assert err.max() <= TOLERANCE, (
        f"{path}: error {err.max():.3g} of the range at x={x[worst[0]].tolist()}: "
        f"ours={ours[worst[0]].tolist()} fuzzylite={ref[worst[0]].tolist()}"
    )


def _network_system(engine: fll.FllEngine) -> FuzzySystem:
    """A system with the network's variables (for the row sampler and the CLI's columns)."""
    assert engine.network is not None
    return FuzzySystem(engine.network.name, "mamdani", engine.network.inputs, engine.network.outputs, ())


_HEDGED_INPUTS = """Engine: hedged
InputVariable: a
  range: 0.0 1.0
  term: lo Triangle 0.0 0.0 1.0
  term: hi Triangle 0.0 1.0 1.0
InputVariable: b
  range: 0.0 1.0
  term: lo Ramp 1.0 0.0
  term: mid Gaussian 0.5 0.2
"""
_HEDGED_RULES = """RuleBlock:
  conjunction: Minimum
  disjunction: Maximum
  implication: {implication}
  rule: if a is seldom lo and b is mid then y is lo and z is very hi
  rule: if a is somewhat hi or b is not extremely lo then y is not mid and z is mid
  rule: if a is very very hi and b is not seldom mid then y is extremely hi and z is not somewhat lo
  rule: if a is not very lo then y is somewhat mid with 0.7
  rule: if b is extremely mid then y is not very lo and z is seldom hi
  rule: if a is hi and b is not lo then z is lo and y is hi
"""
_MAMDANI_Y = """OutputVariable: y
  range: 0.0 1.0
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: lo Triangle 0.0 0.2 0.5
  term: mid Triangle 0.2 0.5 0.8
  term: hi Triangle 0.5 0.8 1.0
"""
_HEDGED_OUTPUTS = {
    "mamdani": _MAMDANI_Y + _MAMDANI_Y.replace("OutputVariable: y", "OutputVariable: z"),
    "sugeno": """OutputVariable: y
  range: 0.0 1.0
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: lo Constant 0.1
  term: mid Linear 0.5 -0.2 0.3
  term: hi Constant 0.9
OutputVariable: z
  range: 0.0 1.0
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  term: lo Constant 0.1
  term: mid Constant 0.5
  term: hi Linear 0.25 0.25 0.25
""",
}


@pytest.mark.parametrize("kind", ["mamdani", "sugeno"])
def test_fuzzylite_hedges_against_the_cli(kind: str, tmp_path: Path) -> None:
    """Every hedge fuzzypass reads, after NOT, in antecedents and in consequents, where
    fuzzylite applies them to the degree and carries them over to the outputs after."""
    need_fuzzylite()
    text = _HEDGED_INPUTS + _HEDGED_OUTPUTS[kind]
    text += _HEDGED_RULES.format(implication="AlgebraicProduct" if kind == "mamdani" else "none")
    if kind == "sugeno":
        text = text.replace("  implication: none\n", "")
    path = tmp_path / "hedged.fll"
    path.write_text(text)
    engine = fll.read(text)
    system = engine.system
    assert system.rules[2].antecedent == (2.4, -2.01) and system.rules[2].consequent == (3.3, -1.05)
    corners = np.array([[0.5, 0.5], [0.0, 1.0], [1.0, 0.0], [0.5000005, 0.25], [0.4999995, 0.75]])
    x = np.vstack([_rows(system, seed=5), corners])
    ref = run_fuzzylite(path, system, x, tmp_path)
    ours = infer(system, x, compat="fuzzylite", points=engine.resolution).outputs
    assert np.array_equal(np.isnan(ours), np.isnan(ref))
    assert np.nanmax(np.abs(ours - ref)) <= TOLERANCE
    assert fll.loads(fll.dumps(system)) == system
    assert fis.loads(fis.dumps(system), compat="fuzzylite").with_(version=None) == system
    # fuzzylite carries a consequent's NOT and hedges on in the order they are written.
    swapped = text.replace(
        "then y is not very lo and z is seldom hi", "then z is seldom hi and y is not very lo"
    )
    with pytest.raises(FisFormatError, match="reaches output 'z' in another order"):
        fll.read(swapped)
    assert system.rules[5].consequent == (3, 1)  # clauses without NOT or hedges: any order


# ---------------------------------------------------------------------------
# The CLI and the page pick the format by the file's name.


def test_cli_reads_fll_by_extension(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzypass.cli import main

    path = tmp_path / "dimmer.fll"
    path.write_text(DIMMER)
    rows = tmp_path / "rows.txt"
    rows.write_text("0.3\n0.8\n")
    assert main(["fis", "eval", str(path), str(rows), "--compat", "fuzzylite"]) == 0
    out = np.array([float(v) for v in capsys.readouterr().out.split()])
    engine = fll.read(DIMMER)
    want = infer(engine.system, [[0.3], [0.8]], compat="fuzzylite", points=200).outputs[:, 0]
    np.testing.assert_array_equal(out, want)  # the file's resolution, 200, not the mode's 100
    assert not np.array_equal(want, infer(engine.system, [[0.3], [0.8]], compat="fuzzylite").outputs[:, 0])
    assert main(["fis", "show", str(path)]) == 0
    assert "System 'dimmer': mamdani, 2 rules" in capsys.readouterr().out
    assert main(["fis", "explain", str(path), "0.3"]) == 0
    assert "compat=fuzzylite" in capsys.readouterr().out  # a .fll file: fuzzylite's mode by default
    assert main(["fis", "eval", str(path), str(rows)]) == 0
    np.testing.assert_array_equal([float(v) for v in capsys.readouterr().out.split()], want)
    # a hedge is fuzzylite's (or Octave's): in MATLAB's mode a usage error naming the rule
    path.write_text(DIMMER.replace("is DARK then", "is very DARK then"))
    assert main(["fis", "eval", str(path), str(rows), "--compat", "matlab"]) == 2
    err = capsys.readouterr().err
    assert "dimmer.fll: rule 1: fractional index 1.2 for input 'ambient'" in err and "internal" not in err
    path.write_text(DIMMER.replace("Bell 0.750 0.200 2.000", "Function 0.5"))
    assert main(["fis", "show", str(path)]) == 2
    assert (
        "dimmer.fll, line 17: term 'HIGH': Function terms are read in Takagi-Sugeno outputs only"
        in capsys.readouterr().err
    )


def test_page_uploads_and_downloads_fll() -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web.app import create_app

    client = TestClient(create_app())
    text = fll.dumps(fuzzy.load_system("paper")).replace("Engine: pass", "Engine: mine")
    r = client.post("/api/system/upload?name=mine.fll", content=text.encode())
    assert r.status_code == 200 and r.json()["name"] == "mine" and r.json()["rules"] == 42
    down = client.get("/api/system/download?format=fll")
    assert down.status_code == 200 and down.text == text
    assert 'filename="mine.fll"' in down.headers["content-disposition"]
    assert client.get("/api/system/download").text.startswith("[System]\nName='mine'")
    assert client.get("/api/system/download?format=json").status_code == 400
    r = client.post(
        "/api/system/upload?name=bad.fll", content=text.replace("Trapezoid", "Function", 1).encode()
    )
    assert r.status_code == 400 and r.json()["line"] == 6
    assert r.json()["detail"].startswith(
        "bad.fll, line 6: term 'near': Function terms are not supported in inputs"
    )


# ---------------------------------------------------------------------------
# Each term kind against the CLI: a Takagi-Sugeno engine whose output is the degree of one term.

TERMS = [
    "Triangle -0.2 0.3 0.9",
    "Triangle 0.2 0.2 0.9",
    "Trapezoid -0.2 0.3 0.5 0.9",
    "Gaussian 0.4 0.15",
    "GaussianProduct 0.3 0.1 0.6 0.2",
    "Bell 0.5 0.2 3.0",
    "Sigmoid 0.4 12.0",
    "SigmoidDifference 0.25 20.0 15.0 0.7",
    "SigmoidProduct 0.25 20.0 -15.0 0.7",
    "SShape 0.2 0.8",
    "ZShape 0.2 0.8",
    "PiShape 0.1 0.4 0.6 0.95",
    "Ramp 0.2 0.7",
    "Ramp 0.7 0.2",
    "Rectangle 0.25 0.65",
    "Binary 0.4 inf",
    "Binary 0.4 -inf",
    # fuzzylite's own kinds (compat="fuzzylite" only)
    "Concave 0.4 0.8",
    "Concave 0.6 0.2",
    "Cosine 0.5 0.6",
    "Spike 0.4 0.5",
    "Discrete 0.0 0.0 0.3 1.0 0.5 0.4 0.9 0.0",
    "Discrete 0.2 1.0 0.6 0.0",
]


def _degree_engine(term: str) -> str:
    return (
        "Engine: degree\nInputVariable: x\n  range: 0.000 1.000\n"
        f"  term: t {term}\n"
        "OutputVariable: y\n  range: 0.000 1.000\n  aggregation: none\n"
        "  defuzzifier: WeightedSum TakagiSugeno\n  default: nan\n  term: one Constant 1.000\n"
        "RuleBlock: \n  conjunction: none\n  disjunction: none\n  implication: none\n"
        "  activation: General\n  rule: if x is t then y is one\n"
    )


@pytest.mark.parametrize("term", TERMS)
def test_term_kind_against_the_cli(term: str, tmp_path: Path) -> None:
    need_fuzzylite()
    text = _degree_engine(term)
    path = tmp_path / "degree.fll"
    path.write_text(text)
    system = fll.loads(text)
    assert fll.loads(fll.dumps(system)) == system
    rng = np.random.default_rng(15)
    breakpoints = [float(v) for v in term.split()[1:] if np.isfinite(float(v))]
    x = np.concatenate([rng.uniform(-0.5, 1.5, 1000), breakpoints, [-1e300, 1e300]])[:, None]
    ref = run_fuzzylite(path, system, x, tmp_path)
    ours = infer(system, x, compat="fuzzylite").outputs
    # fuzzylite's NaN: the rule did not trigger (a degree of 0, or within its 1e-6 of 0).
    assert np.array_equal(np.isnan(ours), np.isnan(ref)), (
        f"{term}: NaN at {x[np.isnan(ours) != np.isnan(ref)]}"
    )
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12, equal_nan=True, err_msg=term)
    assert np.nanmax(ref) > 0.9  # the rows reach the set


def test_ramps_steps_and_rectangles_are_exact_trapezoids() -> None:
    s = fll.loads(_degree_engine("Ramp 0.7 0.2"))
    assert s.inputs[0].terms[0].kind == "trapmf"
    assert "term: t Ramp 0.7 0.2\n" in fll.dumps(s)
    assert "term: t Binary 0.4 -inf\n" in fll.dumps(fll.loads(_degree_engine("Binary 0.4 -inf")))
    with pytest.raises(
        FisFormatError, match="line 4: term 't': a Ramp whose start is its end is 0 everywhere"
    ):
        fll.loads(_degree_engine("Ramp 0.5 0.5"))
    with pytest.raises(FisFormatError, match="line 4: term 't': Binary needs a direction"):
        fll.loads(_degree_engine("Binary 0.5 0.5"))


def test_a_function_term_of_a_mamdani_output_is_refused_in_engines_of_blocks_too() -> None:
    text = DIMMER.replace("Bell 0.750 0.200 2.000", "Function 0.5")
    hybrid = text + "RuleBlock: second\n  rule: if ambient is DARK then power is LOW\n"
    for t in (text, hybrid):
        with pytest.raises(
            FisFormatError, match="line 17: term 'HIGH': Function terms are read in Takagi-Sugeno"
        ):
            fll.read(t)


@pytest.mark.parametrize(
    ("term", "kind", "function", "params"),
    [
        ("Concave 0.4 0.8", "concavemf", membership.concave, (0.4, 0.8)),
        ("Concave 0.6 0.2", "concavemf", membership.concave, (0.6, 0.2)),
        ("Cosine 0.5 0.6", "cosinemf", membership.cosine, (0.5, 0.6)),
        ("Spike 0.4 0.5", "spikemf", membership.spike, (0.4, 0.5)),
        (
            "Discrete 0.0 0.0 0.3 1.0 0.5 0.4 0.9 0.0",
            "discretemf",
            membership.discrete,
            (0, 0, 0.3, 1, 0.5, 0.4, 0.9, 0),
        ),
    ],
    ids=lambda v: v if isinstance(v, str) and " " in v else "",
)
def test_fuzzylite_only_functions_against_the_cli(
    term: str, kind: str, function: membership.MembershipFunction, params: tuple[float, ...], tmp_path: Path
) -> None:
    """fuzzylite's other shapes as :mod:`fuzzypass.fuzzy.membership` computes them, and as FLL reads them."""
    need_fuzzylite()
    path = tmp_path / "degree.fll"
    path.write_text(_degree_engine(term))
    x = np.concatenate([np.random.default_rng(15).uniform(-0.5, 1.5, 1000), params[0::2]])
    one = Variable("x", (0.0, 1.0), (Term("t", "trimf", (0.0, 0.5, 1.0)),))
    ref = run_fuzzylite(path, FuzzySystem("d", "sugeno", (one,), (one,), ()), x[:, None], tmp_path)[:, 0]
    ours = function(x, params)
    fired = ~np.isnan(ref)  # fuzzylite triggers the rule on a degree above its 1e-6
    np.testing.assert_allclose(ours[fired], ref[fired], rtol=0, atol=1e-12, err_msg=term)
    assert np.all(ours[~fired] <= 1e-6) and fired.sum() > 100
    assert fll.loads(_degree_engine(term)).inputs[0].terms[0] == Term(
        "t", kind, tuple(float(p) for p in params)
    )


def test_fuzzylite_kinds_are_refused_in_the_other_modes() -> None:
    system = fll.loads(_degree_engine("Cosine 0.5 0.6"))
    for compat in ("matlab", "octave"):
        with pytest.raises(SystemError_, match="'cosinemf' is fuzzylite's Cosine term: it is only read and"):
            infer(system, [[0.5]], compat=compat)
    text = fis.dumps(system)
    assert "MF1='t':'cosinemf',[0.5 0.6]" in text
    with pytest.raises(
        FisFormatError, match=r"line 18: 'cosinemf' is fuzzylite's Cosine term.*compat='fuzzylite'"
    ):
        fis.loads(text)
    assert fis.loads(text, compat="fuzzylite") == system.with_(version="2.0")


def test_semi_ellipse_follows_fuzzylites_documented_formula() -> None:
    """SemiEllipse is fuzzylite 7's (the installed 6.0 CLI lacks it): h sqrt(r^2 - (x - c)^2) / r on [s, e]."""
    system = fll.loads(_degree_engine("SemiEllipse 0.7 0.2"))
    assert system.inputs[0].terms[0] == Term("t", "semiellipsemf", (0.7, 0.2))
    assert fll.loads(fll.dumps(system)) == system
    x = np.array([-1.0, 0.2, 0.3, 0.45, 0.6, 0.7, 0.71, np.nan])
    c, r = 0.45, 0.25
    want = np.where((x >= 0.2) & (x <= 0.7), np.sqrt(np.clip(1 - ((x - c) / r) ** 2, 0, None)), 0.0)
    got = membership.semi_ellipse(x, (0.7, 0.2))
    # the square root turns a last-bit difference at the ends into about 1e-8
    np.testing.assert_allclose(got[:-1], want[:-1], rtol=0, atol=1e-7)
    assert got[1] == want[1] == 0.0 or got[1] < 1e-7
    assert np.isnan(got[-1]) and got[3] == 1.0
    y = infer(system, np.array([[0.3], [0.45], [0.9]]), compat="fuzzylite").outputs[:, 0]
    np.testing.assert_allclose(y[:2], [np.sqrt(1 - 0.36), 1.0], rtol=0, atol=1e-15)
    assert np.isnan(y[2])  # degree 0: the rule does not trigger


def test_fuzzylites_fis_names_of_its_ramps_and_steps_are_exact_trapezoids() -> None:
    fis_text = fis.dumps(fll.loads(_degree_engine("Ramp 0.2 0.7")))
    rampmf = fis_text.replace(
        "'trapmf',[0.2 0.7 1.7976931348623157e+308 1.7976931348623157e+308]", "'rampmf',[0.2 0.7]"
    )
    assert rampmf != fis_text
    assert fis.loads(rampmf, compat="fuzzylite") == fis.loads(fis_text)
    for fl_name, fis_name, args in (("Rectangle", "rectmf", "0.6 0.2"), ("Binary", "binarymf", "0.4 0.0")):
        text = rampmf.replace("'rampmf',[0.2 0.7]", f"'{fis_name}',[{args}]")
        assert fis.loads(text, compat="fuzzylite") == fis.loads(
            fis.dumps(fll.loads(_degree_engine(f"{fl_name} {args}")))
        )
    with pytest.raises(
        FisFormatError, match=r"line 18: unknown membership function 'rampmf'.*read with compat='fuzzylite'"
    ):
        fis.loads(rampmf)
    with pytest.raises(
        FisFormatError, match="line 18: set 't': a Ramp whose start is its end is 0 everywhere"
    ):
        fis.loads(rampmf.replace("[0.2 0.7]", "[0.2 0.2]"), compat="fuzzylite")


def test_page_refuses_fuzzylites_kinds_it_cannot_plan_with() -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web.app import create_app

    client = TestClient(create_app())
    text = fll.dumps(fuzzy.load_system("paper")).replace("Trapezoid -1.0 0.0 2.0 5.0", "Cosine 0.0 4.0", 1)
    r = client.post("/api/system/upload?name=cos.fll", content=text.encode())
    assert r.status_code == 400
    assert r.json()["detail"] == (
        "cos.fll: input 'distance', set 'near': 'cosinemf' is fuzzylite's Cosine term: it is only read and "
        "evaluated with compat='fuzzylite'; the page plans with compat='matlab'"
    )


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=_example_id)
def test_debian_examples_round_trip(path: Path) -> None:
    """FLL -> system -> FLL, and system -> .fis -> system in fuzzylite mode (its kinds and Tsukamoto too)."""
    engine = fll.read(path.read_text(), source=_example_id(path))  # all 31 are read
    if engine.system is None:  # an engine of rule blocks: written by dumps_engine, read back equal
        text = fll.dumps_engine(engine)
        assert repr(fll.read(text).network) == repr(engine.network)  # repr: a default of NaN
        assert fll.dumps_engine(fll.read(text)) == text
        return
    s = engine.system
    text = fll.dumps(s, resolution=engine.resolution or 100)
    assert fll.read(text) == engine
    assert fll.dumps(fll.loads(text), resolution=engine.resolution or 100) == text
    assert fis.loads(fis.dumps(s), compat="fuzzylite") == s.with_(version="2.0")

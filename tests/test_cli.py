"""The command line: output format, errors with exit status 2, no tracebacks."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import fuzzypass
from fuzzypass.cli import main
from fuzzypass.fuzzy import builtin_path


def run(*argv: str, stdin: str = "") -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(stdin))
    return code, out.getvalue(), err.getvalue()


def test_eval_prints_full_precision(tmp_path: Path) -> None:
    x = np.random.default_rng(0).uniform(0, [18, 6, 6, 18], size=(50, 4))
    f = tmp_path / "in.txt"
    f.write_text("% a comment\n" + "\n".join(" ".join(repr(v) for v in row) for row in x.tolist()) + "\n")
    code, out, err = run("fis", "eval", builtin_path("paper"), str(f))
    assert code == 0 and err == ""
    got = np.array([float(line) for line in out.splitlines()])
    np.testing.assert_array_equal(got, fuzzypass.evaluate(fuzzypass.load_system("paper"), x)[:, 0])


def test_eval_modes_points_and_nan() -> None:
    code, out, _ = run("fis", "eval", "paper", "-", "--compat", "fuzzylite", stdin="11 3 2 3\n")
    assert code == 0 and abs(float(out) - 14.635869565) < 1e-9  # the fuzzylite CLI's answer
    code, out, _ = run("fis", "eval", "paper", "-", "--points", "1001", stdin="11 3 2 3\n")
    assert code == 0 and abs(float(out) - 14.6374) < 0.01


def test_eval_nothing_fired_is_nan_in_octave_mode(tmp_path: Path) -> None:
    f = tmp_path / "sparse.fis"
    f.write_text(
        "[System]\nName='s'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=1\n"
        "AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n"
        "[Input1]\nName='x'\nRange=[0 10]\nNumMFs=1\nMF1='low':'trimf',[0 1 2]\n"
        "[Output1]\nName='y'\nRange=[0 10]\nNumMFs=1\nMF1='a':'trimf',[0 5 10]\n"
        "[Rules]\n1, 1 (1) : 1\n"
    )
    code, out, _ = run("fis", "eval", str(f), "-", "--compat", "octave", stdin="1\n8\n")
    assert code == 0
    assert out.splitlines()[1] == "nan"
    code, out, _ = run("fis", "eval", str(f), "-", stdin="8\n")
    assert out.strip() == "5.0"  # MATLAB: the middle of the range


def test_eval_200k_rows(tmp_path: Path) -> None:
    x = np.random.default_rng(3).uniform(0, [18, 6, 6, 18], size=(200_000, 4))
    f = tmp_path / "big.txt"
    np.savetxt(f, x, fmt="%.6f")
    code, out, err = run("fis", "eval", "paper", str(f))
    assert code == 0 and err == ""
    assert len(out.splitlines()) == 200_000


def test_show_lists_rules_in_words() -> None:
    code, out, _ = run("fis", "show", "paper")
    assert code == 0
    assert (
        "IF distance IS medium AND line_danger IS low AND receiver_danger IS low AND goal_distance IS near THEN pass_grade IS g20 (weight 1)"
        in out
    )
    assert out.count(" IF ") == 42


def test_explain_table() -> None:
    code, out, _ = run("fis", "explain", "paper", "11", "3", "2", "3")
    assert code == 0
    assert "Rules that fired (2 of 42)" in out
    value = fuzzypass.evaluate(fuzzypass.load_system("paper"), [[11, 3, 2, 3]])[0, 0]
    assert f"pass_grade = {float(value)!r}" in out


@pytest.mark.parametrize(
    ("argv", "stdin", "message"),
    [
        (("fis", "eval", "missing.fis", "-"), "", "missing.fis: cannot read"),
        (("fis", "eval", "paper", "-"), "1 2 3\n", "<stdin>, line 1: expected 4 values"),
        (
            ("fis", "eval", "paper", "-"),
            "1 2 3 4\n1 x 3 4\n",
            "<stdin>, line 2: 'x' is not a number",
        ),
        (("fis", "eval", "paper", "-", "--compat", "excel"), "", "invalid choice: 'excel'"),
        (("fis", "eval", "paper", "-", "--points", "1"), "", "argument --points: must be in 2..100000"),
        (("fis", "explain", "paper", "1", "2"), "", "expected 4 input values"),
        (("fis", "explain", "paper", "1", "2", "3", "x"), "", "must be numbers"),
        (("fis", "frobnicate"), "", "invalid choice"),
    ],
)
def test_errors_exit_2_with_one_line(argv: tuple[str, ...], stdin: str, message: str) -> None:
    code, out, err = run(*argv, stdin=stdin)
    assert code == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert out == ""


def test_bad_fis_names_file_and_line(tmp_path: Path) -> None:
    text = (
        Path(builtin_path("paper"))
        .read_text()
        .replace("MF2='medium':'trapmf',[2 5 8 11]", "MF2='medium':'trapmf',[2 5 8]")
    )
    f = tmp_path / "broken.fis"
    f.write_text(text)
    code, _, err = run("fis", "show", str(f))
    lineno = text.splitlines().index("MF2='medium':'trapmf',[2 5 8]") + 1
    assert code == 2
    assert f"broken.fis, line {lineno}:" in err


def test_console_script_runs_without_traceback(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzypass.cli", "fis", "eval", str(tmp_path / "nope.fis"), "-"],
        capture_output=True,
        text=True,
        input="",
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "nope.fis" in proc.stderr


# ---------------------------------------------------------------------------
# plan and random


def write_scene(tmp_path: Path, name: str, seed: int, preset: str = "paper") -> Path:
    f = tmp_path / name
    f.write_text(fuzzypass.random_scenario(seed, preset).to_json())
    return f


def test_random_is_reproducible_and_valid() -> None:
    code, a, _ = run("random", "--seed", "9", "--preset", "ssl-b", "--players", "6")
    _, b, _ = run("random", "--seed", "9", "--preset", "ssl-b", "--players", "6")
    assert code == 0 and a == b
    s = fuzzypass.Scenario.from_json(a)
    assert len(s.team_ids) == 6 and s.preset == "ssl-b"
    assert s == fuzzypass.random_scenario(9, "ssl-b", 6)


def test_random_errors() -> None:
    code, _, err = run("random", "--seed", "1", "--players", "12")
    assert code == 2 and "12" in err
    code, _, err = run("random", "--seed", "1", "--preset", "rugby")
    assert code == 2 and "rugby" in err


def test_plan_json_one_line_per_scene_in_order(tmp_path: Path) -> None:
    files = [write_scene(tmp_path, f"s{i}.json", i) for i in range(3)]
    code, out, err = run("plan", "--json", *map(str, files))
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert len(lines) == 3
    for f, line in zip(files, lines, strict=True):
        want = fuzzypass.plan(fuzzypass.Scenario.from_json(f.read_text())).to_dict()
        assert json.loads(line) == want


def test_plan_static_fis_and_candidates(tmp_path: Path) -> None:
    f = write_scene(tmp_path, "s.json", 4)
    s = fuzzypass.Scenario.from_json(f.read_text())
    code, out, _ = run("plan", "--json", "--static", "--fis", builtin_path("paper"), str(f))
    assert code == 0 and json.loads(out) == fuzzypass.plan(s, dynamic=False).to_dict()
    code, out, _ = run("plan", "--json", "--radii", "2", "--angles", "5", str(f))
    assert code == 0 and json.loads(out) == fuzzypass.plan(s, radii=2, angles=5).to_dict()


def test_plan_table(tmp_path: Path) -> None:
    f = write_scene(tmp_path, "s.json", 2)
    code, out, _ = run("plan", str(f))
    p = fuzzypass.plan(fuzzypass.Scenario.from_json(f.read_text()))
    assert code == 0
    assert f"best pass: to {p.best.receiver}" in out
    assert out.count("\n") == 2 + len(p.options) + 1


def test_bad_scene_does_not_stop_the_others(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = write_scene(tmp_path, "good.json", 1)
    bad = tmp_path / "bad.json"
    bad.write_text(
        '{"team": [{"id": 1, "x": 99, "y": 0}, {"id": 2, "x": 0, "y": 0}], "opponents": [], "possessor": 1}'
    )
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    out = io.StringIO()
    code = main(
        ["plan", "--json", str(bad), str(good), str(broken), str(tmp_path / "missing.json")],
        stdout=out,
    )
    err = capsys.readouterr().err
    assert code == 2
    assert len(out.getvalue().splitlines()) == 1
    lines = err.splitlines()
    assert len(lines) == 3 and "Traceback" not in err
    assert "bad.json: team[0].x: 99" in lines[0]
    assert "broken.json" in lines[1] and "missing.json" in lines[2]


def test_plan_plot_writes_png(tmp_path: Path) -> None:
    f = write_scene(tmp_path, "s.json", 3)
    g = write_scene(tmp_path, "t.json", 4)
    code, _, _ = run("plan", str(f), "--plot", str(tmp_path / "one.png"))
    assert code == 0 and (tmp_path / "one.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, _, _ = run("plan", str(f), str(g), "--plot", str(tmp_path / "many.png"))
    assert (tmp_path / "many-1.png").exists() and (tmp_path / "many-2.png").exists()
    assert not list(tmp_path.glob(".fuzzypass-*"))


def test_commands_write_only_to_the_streams_main_was_given(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    code, out, err = run("plan", "--json", str(bad), str(write_scene(tmp_path, "good.json", 2)))
    assert code == 2 and len(out.splitlines()) == 1 and "bad.json" in err
    code, out, err = run("random")
    assert code == 0 and err.startswith("fuzzypass: seed ")
    seed = int(err.split()[-1])
    assert fuzzypass.Scenario.from_json(out) == fuzzypass.random_scenario(seed)
    code, out, err = run("evaluate", "--help")
    assert code == 0 and "--policies" in out and err == ""
    code, out, err = run("--version")
    assert code == 0 and out.startswith("fuzzypass ")
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


def test_unknown_policy_and_model_are_usage_errors() -> None:
    code, _, err = run("evaluate", "--scenarios", "5", "--policies", "nearest,best")
    assert code == 2 and "--policies: unknown policy 'best'" in err
    code, _, err = run("plan", "--model", "nope", "x.json")
    assert code == 2 and "--model" in err and "invalid choice" in err


def test_item15_a_renamed_input_is_a_warning_on_stderr(tmp_path: Path) -> None:
    fis = tmp_path / "speed.fis"
    fis.write_text(Path(builtin_path("paper")).read_text().replace("Name='distance'", "Name='speed'", 1))
    scene = write_scene(tmp_path, "s.json", 1)
    code, out, err = run("plan", "--json", "--fis", str(fis), str(scene))
    assert code == 0 and json.loads(out)["best"]
    assert (
        err
        == f"fuzzypass: warning: {fis}: input 1 is called 'speed', but the model feeds it distance (pass distance |AC| (m))\n"
    )
    code, _, err = run("plan", "--json", str(scene))
    assert code == 0 and err == ""


def _deep_scene(tmp_path: Path, name: str, text: str) -> str:
    f = tmp_path / name
    f.write_text(text)
    return str(f)


def _hostile_cases(tmp_path: Path) -> list[tuple[str, ...]]:
    base = fuzzypass.random_scenario(3).to_json(indent=None)
    x = json.dumps(json.loads(base)["team"][0]["x"])
    many = tmp_path / "many.fis"  # 200 rules x 100,000 samples is more than the curves may hold
    many.write_text(
        "[System]\nName='m'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=200\n"
        "AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='sum'\nDefuzzMethod='centroid'\n"
        "[Input1]\nName='x'\nRange=[0 10]\nNumMFs=1\nMF1='a':'trimf',[0 5 10]\n"
        "[Output1]\nName='y'\nRange=[0 10]\nNumMFs=1\nMF1='a':'trimf',[0 5 10]\n"
        "[Rules]\n" + "1, 1 (1) : 1\n" * 200
    )
    return [
        ("plan", _deep_scene(tmp_path, "good.json", base), "--plot", str(tmp_path / "out.xyz")),
        ("fis", "eval", str(many), "-", "--points", "100000"),
        ("fis", "explain", str(many), "--points", "100000", "1"),
        ("plan", _deep_scene(tmp_path, "deep.json", "[" * 100_000 + "]" * 100_000)),
        ("plan", _deep_scene(tmp_path, "big.json", base.replace(x, str(10**400), 1))),
        ("plan", _deep_scene(tmp_path, "digits.json", base.replace(x, "9" * 5000, 1))),
        ("fis", "explain", "paper", "--points", "10000000", "11", "3", "2", "3"),
        ("fis", "eval", "paper", "-", "--points", "99999999999999999999"),
        ("fis", "eval", "paper", "-", "--points", "1000000000"),
        ("plan", "--radii", "100000", "--angles", "100000", "-"),
        ("evaluate", "--kicks", "1000000000"),
        ("evaluate", "--scenarios", "1000000000000"),
        ("evaluate", "--kick-sigma", "nan"),
        ("evaluate", "--penalty", "inf"),
        ("random", "--seed", "-1"),
        ("random", "--players", "100000"),
        ("tune", "--out", str(tmp_path)),
        ("tune", "--out", str(tmp_path / "t.fis"), "--holdout", "-1"),
        ("tune", "--out", str(tmp_path / "t.fis"), "--popsize", "0"),
        ("tune", "--out", str(tmp_path / "t.fis"), "--popsize", "-3"),
        ("tune", "--out", str(tmp_path / "t.fis"), "--workers", "0"),
        ("tune", "--out", str(tmp_path / "t.fis"), "--workers", "-2"),
        ("tune", "--out", str(tmp_path / "t.fis"), "--resume"),
        ("tune", "--out", str(tmp_path / "t.fis"), "--seed", str(2**40)),
    ]


def test_item10_5_hostile_arguments_and_files_are_one_line_and_exit_2(tmp_path: Path) -> None:
    for argv in _hostile_cases(tmp_path):
        code, _, err = run(*argv, stdin="11 3 2 3\n")
        assert code == 2, (argv, err)
        assert err.count("\n") == 1 and err.startswith("fuzzypass: error: "), (argv, err)
        assert "internal error" not in err and "Traceback" not in err, argv
    assert not (tmp_path / "t.fis").exists()  # nothing ran, nothing half-written


def test_item10_5_fis_explain_with_a_nan_input_draws_its_curve() -> None:
    code, out, err = run("fis", "explain", "paper", "--", "nan", "3", "2", "3")
    assert code == 0 and err == ""
    assert "pass_grade = nan" in out
    assert "?" in out.split("aggregated set:")[1]  # NaN samples drawn as '?'


def test_item10_5_the_last_resort_handler_prints_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    import fuzzypass.cli as cli
    from fuzzypass.cli import planning

    def broken(args: object, io: object) -> int:
        raise KeyError("a bug")

    monkeypatch.setattr(planning, "_cmd_random", broken)
    code, _, err = run("random", "--seed", "1")
    assert code == 70
    assert err == f"fuzzypass: internal error: KeyError: 'a bug' ({cli.ISSUES_HINT})\n"


def test_item10_5_third_party_warnings_do_not_reach_the_user(monkeypatch: pytest.MonkeyPatch) -> None:
    import warnings

    import fuzzypass.cli as cli
    from fuzzypass.cli import planning

    def noisy(args: object, io: cli.Streams) -> int:
        warnings.warn("a library's complaint", UserWarning, stacklevel=1)  # attributed to this test module
        np.log(np.zeros(1))  # numpy's RuntimeWarning
        io.out.write("done\n")
        return 0

    monkeypatch.setattr(planning, "_cmd_random", noisy)
    assert run("random") == (0, "done\n", "")


ESC_FIS = (
    "[System]\nName='s\x1b]0;pwned\x07'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=1\n"
    "AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n"
    "[Input1]\nName='x\x1b[2J'\nRange=[0 10]\nNumMFs=1\nMF1='lo\x9b31m':'trimf',[0 1 2]\n"
    "[Output1]\nName='y\x1b[31m'\nRange=[0 10]\nNumMFs=1\nMF1='a\u202e':'trimf',[0 5 10]\n"
    "[Rules]\n1, 1 (1) : 1\n"
)


def test_item10_11_control_characters_from_files_are_escaped_on_the_terminal(tmp_path: Path) -> None:
    f = tmp_path / "esc.fis"
    f.write_text(ESC_FIS, encoding="utf-8")
    for argv in (("fis", "show", str(f)), ("fis", "explain", str(f), "1")):
        code, out, err = run(*argv)
        assert code == 0, err
        assert not any(c in out for c in "\x1b\x07\x9b\u202e"), argv
        assert "x\\x1b[2J" in out and "\\u202e" in out, argv
    # And in a warning or an error naming the file.
    bad = tmp_path / "bad\x1b[31m.json"
    bad.write_text("{")
    code, _, err = run("plan", str(bad))
    assert code == 2 and "\x1b" not in err and "bad\\x1b[31m.json" in err
    code, _, err = run("plan", str(tmp_path / "two\nlines.json"))  # an error is one line
    assert code == 2 and err.count("\n") == 1 and "two\\x0alines.json" in err


class _Sink(io.TextIOBase):
    """A stream that forgets what it is given (so only the command's own memory is measured)."""

    def write(self, text: str) -> int:
        return len(text)


def _eval_peak(rows: int) -> int:
    import tracemalloc

    line = "11 3 2 3\n"
    stdin = io.StringIO(line * rows)
    tracemalloc.start()
    try:
        code = main(["fis", "eval", "paper", "-"], stdout=_Sink(), stderr=io.StringIO(), stdin=stdin)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert code == 0
    return peak


def test_item10_6_fis_eval_streams_so_memory_does_not_grow_with_the_input(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from fuzzypass.cli import fis_commands

    monkeypatch.setattr(fis_commands, "EVAL_CHUNK_CHARS", 1 << 16)
    chunk_rows = (1 << 16) // len("11 3 2 3\n")
    _eval_peak(10)  # compile and cache the system first
    one = _eval_peak(chunk_rows)
    ten = _eval_peak(10 * chunk_rows)
    # Reading all of it at once would need about 10x; streamed, a chunk is all that is held.
    assert ten < 2 * one, (one, ten)


def test_item10_6_fis_eval_errors_name_the_line_across_chunks(monkeypatch: pytest.MonkeyPatch) -> None:
    from fuzzypass.cli import fis_commands

    monkeypatch.setattr(fis_commands, "EVAL_CHUNK_CHARS", 100)
    text = "11 3 2 3\n" * 50 + "11 3 x 3\n"
    code, out, err = run("fis", "eval", "paper", "-", stdin=text)
    assert code == 2 and err == "fuzzypass: error: <stdin>, line 51: 'x' is not a number\n"
    assert out.count("\n") >= 40  # the rows before it were written as they were read
    code, out, err = run("fis", "eval", "paper", "-", stdin="11 3 2 3\n" + "1 " * 100 + "\n")
    assert code == 2 and err == "fuzzypass: error: <stdin>, line 2: line is longer than 100 characters\n"
    code, out, _ = run("fis", "eval", "paper", "-", stdin="11 3 2 3\n" * 30 + "11 3 2 3")  # no final newline
    assert code == 0 and out.count("\n") == 31


@pytest.mark.parametrize(
    ("physics", "message"),
    [
        ({"model": "realistic", "ball": {"acc_slide": 3.0}}, "physics.ball.acc_slide: 3.0 must be negative"),
        ({"model": "realistic", "ball": {"k_switch": 1.5}}, "physics.ball.k_switch: 1.5 must be in (0, 1]"),
        ({"model": "realistic", "robot": {"a_max": 0}}, "physics.robot.a_max: 0.0 must be positive"),
        ({"model": "realistic", "v_receive": 9}, "physics.v_receive: 9.0 is faster than the fastest kick"),
        ({"model": "realistic", "delay_opponent": -0.2}, "physics.delay_opponent: -0.2 must not be negative"),
        ({"model": "realistic", "spin": 1}, "physics.spin: unknown key"),
        ({"model": "rolling"}, 'physics.model: unknown model "rolling"'),
    ],
)
def test_plan_names_the_bad_physics_field_and_exits_2(
    tmp_path: Path, physics: dict[str, object], message: str
) -> None:
    obj = fuzzypass.random_scenario(5).to_dict()
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**obj, "physics": physics}))
    code, out, err = run("plan", str(bad))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"bad.json: {message}" in err


def test_plan_reads_a_scene_with_a_physics_object(tmp_path: Path) -> None:
    obj = fuzzypass.random_scenario(5).to_dict()
    good = tmp_path / "good.json"
    good.write_text(json.dumps({**obj, "physics": {"model": "realistic", "robot": {"v_max": 3}}}))
    code, out, err = run("plan", "--json", str(good))
    assert code == 0 and err == "" and len(out.splitlines()) == 1

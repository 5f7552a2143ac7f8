"""The command line: output format, errors with exit status 2, no tracebacks."""

from __future__ import annotations

import io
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
    assert "IF distance IS medium AND line_danger IS low AND receiver_danger IS low AND goal_distance IS near THEN pass_grade IS g20 (weight 1)" in out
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
        (("fis", "eval", "paper", "-"), "1 2 3 4\n1 x 3 4\n", "<stdin>, line 2: 'x' is not a number"),
        (("fis", "eval", "paper", "-", "--compat", "excel"), "", "invalid choice: 'excel'"),
        (("fis", "eval", "paper", "-", "--points", "1"), "", "--points must be at least 2"),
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
    text = Path(builtin_path("paper")).read_text().replace("MF2='medium':'trapmf',[2 5 8 11]", "MF2='medium':'trapmf',[2 5 8]")
    f = tmp_path / "broken.fis"
    f.write_text(text)
    code, _, err = run("fis", "show", str(f))
    lineno = text.splitlines().index("MF2='medium':'trapmf',[2 5 8]") + 1
    assert code == 2
    assert f"broken.fis, line {lineno}:" in err


def test_console_script_runs_without_traceback(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzypass.cli", "fis", "eval", str(tmp_path / "nope.fis"), "-"],
        capture_output=True, text=True, input="", check=False,
    )  # fmt: skip
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "nope.fis" in proc.stderr

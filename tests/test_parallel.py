"""Both cores for big jobs: whatever the number of jobs, the same results, in input order, and the same
errors at the same place."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

import fuzzypass
import fuzzypass.parallel as par
from fuzzypass.cli import fis_commands, main, planning
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.policies import POLICIES, Policy, Situation


def run(*argv: str, stdin: str = "") -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(stdin))
    return code, out.getvalue(), err.getvalue()


def _pid(_: object) -> int:
    return os.getpid()


def _square_or_fail(i: int) -> int:
    if i == 13:
        raise ValueError("thirteen")
    return i * i


def _items_then_fail(n: int):  # type: ignore[no-untyped-def]
    yield from range(n)
    raise OSError("the input broke")


def test_ordered_map_keeps_the_order_and_uses_workers_only_when_it_pays() -> None:
    assert list(par.ordered_map(_square_or_fail, range(12), jobs=2, min_items=2)) == [
        i * i for i in range(12)
    ]
    pids = set(par.ordered_map(_pid, range(8), jobs=2, min_items=2))
    assert os.getpid() not in pids and 1 <= len(pids) <= 2  # the work ran in the workers
    assert set(par.ordered_map(_pid, range(3), jobs=2, min_items=4)) == {os.getpid()}  # too few: here
    assert set(par.ordered_map(_pid, range(8), jobs=1)) == {os.getpid()}


@pytest.mark.parametrize("jobs", [1, 2])
def test_an_error_arrives_in_its_turn_after_every_result_before_it(jobs: int) -> None:
    got: list[int] = []
    with pytest.raises(ValueError, match="thirteen"):
        got.extend(par.ordered_map(_square_or_fail, range(40), jobs=jobs, min_items=2, ahead=6))
    assert got == [i * i for i in range(13)]
    got = []
    with pytest.raises(OSError, match="the input broke"):  # the items' own error comes after their results
        got.extend(par.ordered_map(_square_or_fail, _items_then_fail(10), jobs=jobs, min_items=2))
    assert got == [i * i for i in range(10)]


def test_jobs_are_checked_and_a_worker_never_starts_a_pool() -> None:
    assert par.resolve_jobs(None) == par.cpu_count() and par.resolve_jobs(3) == 3
    for bad in (0, -1, par.MAX_JOBS + 1, 1.5, True, "2"):
        with pytest.raises(ValueError, match="jobs must be an integer"):
            par.resolve_jobs(bad)  # type: ignore[arg-type]
    assert list(par.ordered_map(_jobs_inside, range(4), jobs=2, min_items=2)) == [1, 1, 1, 1]


def _jobs_inside(_: int) -> int:
    return par.resolve_jobs(None) if par.in_worker() else -1


def test_worker_pool_maps_in_order_and_runs_here_with_one_job() -> None:
    with par.WorkerPool(2) as pool:
        assert pool.map(_square_or_fail, range(10)) == [i * i for i in range(10)]
        assert os.getpid() not in set(pool.map(_pid, range(4)))
        with pytest.raises(ValueError, match="thirteen"):
            pool.map(_square_or_fail, range(20))
        assert pool.map(_square_or_fail, [2]) == [4]  # still usable
    with par.WorkerPool(1) as pool:
        assert pool.map(_pid, range(3)) == [os.getpid()] * 3


def test_evaluate_rows_on_threads_gives_the_same_bits(monkeypatch: pytest.MonkeyPatch) -> None:
    system = fuzzypass.load_system("paper")
    x = np.random.default_rng(3).uniform([-1, -1, -1, -1], [19, 7, 7, 19], size=(5000, 4))
    x[7] = np.nan
    monkeypatch.setattr(par, "MIN_THREAD_ROWS", 1000)
    one = par.evaluate_rows(system, x, jobs=1)
    for compat in ("matlab", "octave", "fuzzylite"):
        ref = fuzzypass.infer(system, x, compat=compat).outputs
        assert par.evaluate_rows(system, x, jobs=3, compat=compat).tobytes() == ref.tobytes()
    assert one.tobytes() == fuzzypass.infer(system, x).outputs.tobytes()


def test_grade_map_is_the_same_whatever_the_jobs(monkeypatch: pytest.MonkeyPatch) -> None:
    import fuzzypass.analysis as analysis

    monkeypatch.setattr(analysis, "MIN_THREAD_ROWS", 100)
    monkeypatch.setattr(par, "MIN_THREAD_ROWS", 100)
    scene = fuzzypass.random_scenario(4)
    a = fuzzypass.grade_map(scene, 60, 40, jobs=1).grades
    b = fuzzypass.grade_map(scene, 60, 40, jobs=2).grades
    assert a.tobytes() == b.tobytes()


def _report(jobs: int, **kw: object) -> str:
    r = evaluate_policies(320, 11, kicks=3, jobs=jobs, **kw)  # type: ignore[arg-type]
    return json.dumps(r.to_dict())


@pytest.mark.parametrize(
    "kw",
    [
        {},  # every policy (random draws from the policy stream), the calibration
        {"policies": ["fuzzy-dynamic"], "calibration": False},
        {"physics": "realistic", "policies": ["fuzzy-dynamic", "oracle", "random"]},
        {"preset": "ssl-a", "policies": ["fuzzy-static", "open-line"]},
    ],
)
def test_evaluate_gives_the_same_report_whatever_the_jobs(kw: dict[str, object]) -> None:
    one = _report(1, **kw)
    assert _report(2, **kw) == one
    assert _report(3, **kw) == one


def _stay(sit: Situation) -> tuple[np.ndarray, np.ndarray]:
    return sit.at_receiver(np.zeros(len(sit.a), dtype=np.intp))


def test_evaluate_with_own_and_random_policies_draws_the_same_numbers_whatever_the_jobs() -> None:
    # A policy of the caller runs in the calling process, in chunk order; the shipped ones in workers.
    chooser = {
        "stay": Policy("stay", _stay),
        "random": POLICIES["random"],
        "fuzzy-dynamic": POLICIES["fuzzy-dynamic"],
    }
    a = evaluate_policies(400, 2, kicks=2, policies=chooser, jobs=1).to_dict()
    b = evaluate_policies(400, 2, kicks=2, policies=chooser, jobs=2).to_dict()
    assert a == b and list(a["policies"]) == ["stay", "random", "fuzzy-dynamic"]


def test_cli_evaluate_json_is_the_same_with_one_or_two_jobs() -> None:
    args = ("evaluate", "--scenarios", "400", "--kicks", "2", "--seed", "5", "--json")
    code1, out1, _ = run(*args, "--jobs", "1")
    code2, out2, _ = run(*args, "--jobs", "2")
    assert code1 == code2 == 0 and out1 == out2
    assert json.loads(out1)["settings"]["scenarios"] == 400


def _rows_text(n: int, seed: int = 0) -> tuple[np.ndarray, str]:
    x = np.random.default_rng(seed).uniform([0, 0, 0, 0], [18, 6, 6, 18], size=(n, 4))
    return x, "\n".join(" ".join(repr(v) for v in row) for row in x.tolist()) + "\n"


def test_fis_eval_in_pieces_on_workers_prints_the_same_bytes(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(fis_commands, "EVAL_CHUNK_CHARS", 4096)
    x, text = _rows_text(3000)
    code1, out1, _ = run("fis", "eval", "paper", "-", "--jobs", "1", stdin=text)
    code2, out2, _ = run("fis", "eval", "paper", "-", "--jobs", "2", stdin=text)
    assert code1 == code2 == 0 and out1 == out2
    want = fuzzypass.evaluate(fuzzypass.load_system("paper"), x)[:, 0]
    assert out1 == "".join(repr(float(v)) + "\n" for v in want)


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_fis_eval_errors_on_workers_name_the_line_after_the_rows_before(
    monkeypatch: pytest.MonkeyPatch, jobs: str
) -> None:
    monkeypatch.setattr(fis_commands, "EVAL_CHUNK_CHARS", 200)
    _, text = _rows_text(400)
    lines = text.splitlines(keepends=True)
    lines[300] = "1 2 three 4\n"
    code, out, err = run("fis", "eval", "paper", "-", "--jobs", jobs, stdin="".join(lines))
    assert code == 2 and err == "fuzzypass: error: <stdin>, line 301: 'three' is not a number\n"
    assert 250 <= out.count("\n") <= 300  # the pieces before the bad one, whole
    lines[300] = "1 2 3\n"
    code, _, err = run("fis", "eval", "paper", "-", "--jobs", jobs, stdin="".join(lines))
    assert (
        code == 2 and err == "fuzzypass: error: <stdin>, line 301: expected 4 values (one per input), got 3\n"
    )


def test_fis_eval_rejects_bad_jobs() -> None:
    for bad in ("0", "-1", "x", str(par.MAX_JOBS + 1)):
        code, _, err = run("fis", "eval", "paper", "-", "--jobs", bad, stdin="11 3 2 3\n")
        assert code == 2 and err.startswith("fuzzypass: error: ") and err.count("\n") == 1


def test_plan_many_files_on_workers_prints_what_one_job_prints(tmp_path: Path) -> None:
    paths = []
    for i in range(planning.MIN_PARALLEL_FILES + 5):
        p = tmp_path / f"s{i:03d}.json"
        p.write_text(fuzzypass.random_scenario(i).to_json() if i != 7 else "{not json")
        paths.append(str(p))
    for extra in ((), ("--json",)):
        code1, out1, err1 = run("plan", *paths, *extra, "--jobs", "1")
        code2, out2, err2 = run("plan", *paths, *extra, "--jobs", "2")
        assert code1 == code2 == 2 and out1 == out2 and err1 == err2
        assert err1.count("\n") == 1 and "s007.json" in err1
    assert out1.count("\n") == len(paths) - 1


def test_tune_takes_jobs_and_the_old_workers_name(tmp_path: Path) -> None:
    for flag in ("--jobs", "--workers"):
        out = tmp_path / f"t{flag}.fis"
        code, text, err = run(
            "tune", "--out", str(out), "--scenarios", "4", "--generations", "1", "--popsize", "2",
            "--kicks", "2", "--holdout", "4", flag, "2",
        )  # fmt: skip
        assert code == 0 and out.exists(), err
        assert "held-out" in text


def test_the_cli_imports_neither_the_planner_nor_the_simulator_for_fis_eval() -> None:
    code = (
        "import sys, io; from fuzzypass.cli import main; "
        "sys.stdin = io.StringIO('11 3 2 3\\n'); main(['fis', 'eval', 'paper', '-']); "
        "heavy = sorted(m for m in ('fuzzypass.planner', 'fuzzypass.simulate', 'fuzzypass.evaluation', "
        "'fuzzypass.world', 'fuzzypass.model', 'fuzzypass.physics') if m in sys.modules); print(heavy)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert r.stdout.splitlines() == ["14.637362637362637", "[]"]


def test_the_package_names_load_on_first_use() -> None:
    code = (
        "import sys, fuzzypass; before = 'fuzzypass.planner' in sys.modules; "
        "from fuzzypass import plan, tune, Scenario; import fuzzypass.tune; "
        "print(before, callable(fuzzypass.tune), fuzzypass.plan is plan, 'grade_map' in dir(fuzzypass))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=True)
    assert r.stdout.split() == ["False", "True", "True", "True"]
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        fuzzypass.nope  # type: ignore[attr-defined]  # noqa: B018


def test_evaluate_tallies_chunk_by_chunk_whatever_the_jobs() -> None:
    # The progress of each chunk is reported as it is done, not once everything has been played.
    for jobs in (1, 2):
        log: list[str] = []

        def mine(sit: Situation, log: list[str] = log) -> tuple[np.ndarray, np.ndarray]:
            log.append("play")
            return _stay(sit)

        policies = {"mine": Policy("mine", mine), "fuzzy-dynamic": POLICIES["fuzzy-dynamic"]}
        evaluate_policies(
            400, 0, kicks=40, policies=policies, jobs=jobs, progress=lambda n, log=log: log.append("done")
        )
        assert log.count("play") == log.count("done") >= 3
        if jobs == 1:
            assert log == ["play", "done"] * log.count("play")
        else:  # the chunks are drawn a few ahead of the workers, never all of them first
            assert log.index("done") < len(log) - log[::-1].index("play") - 1


def test_results_of_a_slow_stream_come_back_as_they_are_done() -> None:
    import time

    log: list[str] = []

    def slow() -> Iterator[int]:
        for i in range(10):
            time.sleep(0.05)
            log.append(f"item {i}")
            yield i

    for r in par.ordered_map(_square_or_fail, slow(), jobs=2, min_items=2, ahead=100):
        log.append(f"result {r}")
    assert log.index("result 0") < log.index("item 9")  # not held back until the stream ends
    assert [x for x in log if x.startswith("result")] == [f"result {i * i}" for i in range(10)]

"""Tuning with shots: ``tune(..., shots=True)`` and ``fuzzypass tune --shots``.

The objective's ``fuzzy-dynamic`` policy plans the shot too and shoots when it grades at least as
well as the best pass, so the system is tuned for the shot it rates; a run is seed-deterministic,
its objective is not the one without shots, and Ray's tasks score it as the local processes do.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

import pytest

import fuzzypass
from fuzzypass import cluster
from fuzzypass.cli import main
from fuzzypass.model import PAPER
from fuzzypass.physics import get_physics
from fuzzypass.search_space import SearchSpace
from fuzzypass.tune import tune
from fuzzypass.tune_objective import RayScorer, score

pytest.importorskip("cma")

TINY: dict[str, Any] = {"scenes": 12, "generations": 2, "popsize": 3, "kicks": 2, "jobs": 1, "seed": 5}


def run(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(args), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


def test_a_tiny_run_with_shots_is_seed_deterministic_and_not_the_run_without(tmp_path: Path) -> None:
    first = tune(tmp_path / "a.fis", shots=True, **TINY)
    again = tune(tmp_path / "b.fis", shots=True, **TINY)
    plain = tune(tmp_path / "c.fis", **TINY)
    assert first.generations == 2 and len(first.history) == 2
    assert (first.start_gain, first.history, first.system) == (again.start_gain, again.history, again.system)
    assert (tmp_path / "a.fis").read_text() == (tmp_path / "b.fis").read_text()
    assert first.start_gain != plain.start_gain  # the same scenes and kicks, another objective
    paper = fuzzypass.load_system("paper")
    assert first.start_gain == score(paper, scenes=12, seed=5, kicks=2, shots=True)


def test_the_goal_gain_is_part_of_the_objective() -> None:
    paper = fuzzypass.load_system("paper")
    common: dict[str, Any] = {"scenes": 12, "seed": 5, "kicks": 2, "shots": True}
    assert score(paper, **common, goal_gain=0.0) < score(paper, **common)  # a goal worth nothing
    with pytest.raises(ValueError, match="goal_gain: takes shots"):
        tune("never.fis", goal_gain=5.0, **TINY)


def test_a_checkpoint_without_shots_does_not_resume_a_run_with_them(tmp_path: Path) -> None:
    out = tmp_path / "t.fis"
    tune(out, **{**TINY, "generations": 1})
    with pytest.raises(ValueError, match="other settings"):
        tune(out, resume=True, shots=True, **TINY)


def _in_process(fn: Callable[[Any, Any], Any], items: Iterable[Any], *, shared: Any) -> Iterator[Any]:
    """:func:`fuzzypass.cluster.ray_map` played here, in order (each task as a Ray worker runs it)."""
    return (fn(shared, item) for item in items)


def test_ray_tasks_score_a_run_with_shots_as_the_local_objective(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cluster, "connect", lambda address: None)
    monkeypatch.setattr(cluster, "cluster_cpus", lambda: 3)
    monkeypatch.setattr(cluster, "share", lambda value: value)
    monkeypatch.setattr(cluster, "ray_map", _in_process)
    paper = fuzzypass.load_system("paper")
    args: dict[str, Any] = {
        "scenes": 12, "seed": 5, "preset": ("ssl-a", "ssl-b"), "kicks": 2, "penalty": 3.0,
        "model": PAPER, "physics": get_physics("paper"), "shots": True, "goal_gain": 7.0,
    }  # fmt: skip
    on_ray = RayScorer("local", SearchSpace(paper), args).gains([None])[0]
    assert on_ray == score(paper, **args)
    assert on_ray != score(paper, **{**args, "shots": False, "goal_gain": None})


def test_tune_cli_with_shots_reports_them_held_out(tmp_path: Path) -> None:
    out = tmp_path / "t.fis"
    code, text, err = run(
        "tune", "--out", str(out), "--scenarios", "12", "--generations", "1", "--popsize", "3", "--kicks", "2",
        "--jobs", "1", "--shots", "--goal-gain", "8",
    )  # fmt: skip
    assert code == 0, err
    assert "shots: on, a goal worth 8 m\n" in text
    rows = [ln for ln in text.splitlines() if ln.startswith(("start: ", "tuned: "))]
    assert len(rows) == 2 and all(" shots of 24 kicks " in ln and " goals (" in ln for ln in rows)
    assert out.exists()
    code, text, _ = run(
        "tune", "--out", str(tmp_path / "p.fis"), "--scenarios", "12", "--generations", "1", "--popsize", "3",
        "--kicks", "2", "--jobs", "1",
    )  # fmt: skip
    assert code == 0 and "shots: on" not in text and " shots of " not in text


def test_tune_cli_refuses_a_goal_gain_without_shots(tmp_path: Path) -> None:
    code, _, err = run("tune", "--out", str(tmp_path / "t.fis"), "--goal-gain", "3")
    assert code == 2 and "--goal-gain: takes --shots" in err and "Traceback" not in err

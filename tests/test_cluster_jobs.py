"""evaluate and tune on a local Ray instance with 2 CPUs: the same numbers as the local runs.

The Ray tests use the session's ``ray_local`` fixture (they skip without the ``cluster`` extra);
the command-line checks of ``--ray`` that need no cluster run everywhere.
"""

from __future__ import annotations

import functools
import io
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fuzzypass
from fuzzypass import cluster
from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.tune import Generation, tune


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


def _report(**kwargs: Any) -> str:
    return json.dumps(evaluate_policies(**kwargs).to_dict(), allow_nan=False)


@pytest.mark.parametrize("cpus", [2, 1, 7])
def test_evaluation_on_ray_is_the_local_report_whatever_the_cpus(
    ray_local: Any, monkeypatch: pytest.MonkeyPatch, cpus: int
) -> None:
    # every policy (random draws in the driver), the calibration: chunks of 79, 79 and 12 scenes
    settings: dict[str, Any] = {"scenes": 170, "seed": 11, "kicks": 20}
    local = _report(**settings, jobs=1)
    monkeypatch.setattr(cluster, "cluster_cpus", lambda: cpus)  # each chunk in 2, 1 or 5 shares
    assert _report(**settings, ray="local") == local


def test_evaluation_on_ray_under_realistic_physics_is_the_local_report(ray_local: Any) -> None:
    settings: dict[str, Any] = {
        "scenes": 90,
        "seed": 4,
        "kicks": 4,
        "physics": "realistic",
        "policies": ["fuzzy-dynamic", "nearest", "random"],
    }
    got = evaluate_policies(**settings, ray="local")
    assert json.dumps(got.to_dict()) == _report(**settings, jobs=1)
    assert got.policies["fuzzy-dynamic"].stopped_rate is not None


def _stay_and_log(log: Path, sit: Any) -> Any:
    with open(log, "a") as fh:
        fh.write(f"{os.getpid()}\n")
    return sit.at_receiver(np.zeros(len(sit.a), dtype=np.intp))


def test_a_pure_policy_of_the_caller_plays_on_ray_and_gives_the_local_report(
    ray_local: Any, tmp_path: Path
) -> None:
    from fuzzypass.policies import POLICIES, Policy

    log = tmp_path / "pids"
    stay = Policy("stay", functools.partial(_stay_and_log, log), pure=True)
    settings: dict[str, Any] = {"scenes": 60, "seed": 2, "kicks": 3, "calibration": False}
    settings["policies"] = {"stay": stay, "random": POLICIES["random"]}
    local = _report(**settings, jobs=1)
    log.unlink()
    assert _report(**settings, ray="local") == local
    assert str(os.getpid()) not in set(log.read_text().split())  # Ray's workers played it


def test_evaluation_takes_jobs_or_ray_not_both() -> None:
    with pytest.raises(ValueError, match="jobs and ray"):
        evaluate_policies(10, 0, jobs=2, ray="local")


_TUNE: dict[str, Any] = {"scenes": 150, "seed": 3, "popsize": 6}


def _fis(path: Path) -> str:
    return path.read_text()


def test_tuning_on_ray_is_the_local_run(ray_local: Any, tmp_path: Path) -> None:
    local = tune(tmp_path / "local.fis", **_TUNE, generations=2, jobs=1)
    seen: list[Generation] = []
    on_ray = tune(tmp_path / "ray.fis", **_TUNE, generations=2, ray="local", progress=seen.append)
    assert on_ray.start_gain == local.start_gain
    assert on_ray.history == local.history and len(on_ray.history) == 2
    assert on_ray.system == local.system
    assert _fis(tmp_path / "ray.fis") == _fis(tmp_path / "local.fis")
    assert [g.generation for g in seen] == [1, 2]
    assert [g.best_gain for g in seen] == on_ray.history
    assert all(g.scenes == 6 * 150 and g.scenes_per_second > 0 for g in seen)


def test_tuning_on_two_presets_on_ray_is_the_local_run(ray_local: Any, tmp_path: Path) -> None:
    both = {"scenes": 40, "seed": 5, "popsize": 4, "preset": ("ssl-a", "ssl-b")}
    local = tune(tmp_path / "local.fis", **both, generations=1, jobs=1)
    on_ray = tune(tmp_path / "ray.fis", **both, generations=1, ray="local")
    assert on_ray.start_gain == local.start_gain and on_ray.history == local.history
    assert _fis(tmp_path / "ray.fis") == _fis(tmp_path / "local.fis")


def test_tuning_against_two_judges_on_ray_is_the_local_run(ray_local: Any, tmp_path: Path) -> None:
    import dataclasses

    from fuzzypass.physics import RealisticPhysics, RobotModel

    plan_with = RealisticPhysics()
    judges = [plan_with, dataclasses.replace(plan_with, opponent=RobotModel(v_max=2.2, a_max=1.5))]
    args = {"scenes": 30, "seed": 5, "popsize": 3, "kicks": 2, "physics": plan_with, "judges": judges}
    local = tune(tmp_path / "local.fis", **args, generations=1, jobs=1)
    on_ray = tune(tmp_path / "ray.fis", **args, generations=1, ray="local")
    assert on_ray.start_gain == local.start_gain and on_ray.history == local.history
    assert _fis(tmp_path / "ray.fis") == _fis(tmp_path / "local.fis")


def test_tuning_on_ray_resumed_after_a_generation_is_the_unbroken_run(ray_local: Any, tmp_path: Path) -> None:
    whole = tune(tmp_path / "whole.fis", **_TUNE, generations=2, ray="local")
    ckpt = tmp_path / "shared" / "run.ckpt"
    ckpt.parent.mkdir()
    first = tune(tmp_path / "part.fis", **_TUNE, generations=1, ray="local", checkpoint=ckpt)
    assert first.generations == 1 and ckpt.exists()
    resumed = tune(tmp_path / "part.fis", **_TUNE, generations=1, ray="local", checkpoint=ckpt, resume=True)
    assert resumed.generations == 2
    assert resumed.history == whole.history
    assert resumed.system == whole.system and resumed.start_gain == whole.start_gain
    assert not (tmp_path / "part.fis.ckpt").exists()  # the checkpoint went where it was told


def _descends_from(pid: int, ancestor: int) -> bool:
    while pid > 1:
        try:
            stat = Path(f"/proc/{pid}/stat").read_text()
        except OSError:
            return False
        pid = int(stat.rsplit(")", 1)[1].split()[1])  # the parent's pid
        if pid == ancestor:
            return True
    return False


def _running_task_of_this_session() -> int | None:
    """A Ray worker process of this session's instance (a child of it) while it runs a task."""
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        if cmdline.startswith(b"ray::_task") and _descends_from(int(entry.name), os.getpid()):
            return int(entry.name)
    return None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="finds the worker through /proc")
def test_a_worker_killed_in_the_middle_of_a_generation_changes_nothing(
    ray_local: Any, tmp_path: Path
) -> None:
    settings: dict[str, Any] = {**_TUNE, "scenes": 300, "generations": 3}
    unbroken = tune(tmp_path / "unbroken.fis", **settings, ray="local")
    second_generation, finished = threading.Event(), threading.Event()
    killed: list[int] = []

    def killer() -> None:
        second_generation.wait(120)
        while not killed and not finished.is_set():
            pid = _running_task_of_this_session()
            if pid is not None:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            time.sleep(0.002)

    def progress(gen: Generation) -> None:
        if gen.generation == 1:
            second_generation.set()  # the killer looks for a scoring task of generation 2

    thread = threading.Thread(target=killer, daemon=True)
    thread.start()
    try:
        broken = tune(tmp_path / "broken.fis", **settings, ray="local", progress=progress)
    finally:
        finished.set()
        second_generation.set()
    thread.join(120)
    assert killed, "no scoring task was seen running: nothing was killed"
    assert broken.history == unbroken.history and broken.system == unbroken.system


def test_cli_evaluate_on_ray_prints_the_local_json(ray_local: Any) -> None:
    args = ("evaluate", "--scenarios", "40", "--kicks", "3", "--seed", "8", "--json")
    code, local, err = run(*args)
    assert code == 0, err
    code, on_ray, err = run(*args, "--ray", "local")
    assert code == 0, err
    assert on_ray == local
    assert json.loads(on_ray)["settings"]["scenarios"] == 40


def test_cli_tune_on_ray_reports_progress_and_writes_the_checkpoint(ray_local: Any, tmp_path: Path) -> None:
    out, ckpt = tmp_path / "t.fis", tmp_path / "ckpt" / "t.ckpt"
    ckpt.parent.mkdir()
    common = ("tune", "--out", str(out), "--scenarios", "60", "--popsize", "4", "--holdout", "30")
    code, stdout, err = run(*common, "--generations", "2", "--checkpoint", str(ckpt), "--ray", "local")
    assert code == 0, err
    lines = err.splitlines()
    assert [line.split(":")[0] for line in lines] == ["generation 1", "generation 2"]
    assert all("best training gain" in line and line.endswith(" scenes/s") for line in lines)
    assert ckpt.exists() and not Path(str(out) + ".ckpt").exists()
    assert "after 2 generations" in stdout
    code, _, err = run(*common, "--generations", "1", "--checkpoint", str(ckpt), "--resume", "--ray", "local")
    assert code == 0, err
    assert err.startswith("generation 3:")
    fuzzypass.load_system(str(out)).validate()


@pytest.mark.parametrize("command", [("evaluate",), ("tune", "--out", "never.fis")])
def test_cli_ray_with_jobs_is_a_usage_error(command: tuple[str, ...], tmp_path: Path) -> None:
    code, out, err = run(*command, "--ray", "local", "--jobs", "2")
    assert code == 2 and out == ""
    assert err.startswith("fuzzypass: error: --ray and --jobs: give one") and err.count("\n") == 1
    assert not Path("never.fis").exists()


@pytest.mark.parametrize("command", [("evaluate",), ("tune", "--out", "never.fis")])
def test_cli_ray_without_ray_installed_says_what_to_install(
    command: tuple[str, ...], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` fails as if it were not installed
    code, out, err = run(*command, "--ray", "auto")
    assert code == 2 and out == ""
    assert "pip install 'fuzzypass[cluster]'" in err and err.count("\n") == 1
    assert "Traceback" not in err


def test_cli_tune_refuses_a_checkpoint_in_a_missing_folder_before_any_work(tmp_path: Path) -> None:
    ckpt = tmp_path / "not-there" / "t.ckpt"
    code, out, err = run("tune", "--out", str(tmp_path / "t.fis"), "--checkpoint", str(ckpt))
    assert code == 2 and out == ""
    assert err.startswith(f"fuzzypass: error: --checkpoint {ckpt}: folder ") and err.count("\n") == 1
    assert not (tmp_path / "t.fis").exists()


@pytest.mark.parametrize("command", [("evaluate", "--scenarios", "20"), ("tune", "--scenarios", "10")])
def test_cli_unreachable_cluster_exits_2_and_a_cluster_failing_mid_run_exits_1(
    command: tuple[str, ...], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    extra = ("--out", str(tmp_path / "t.fis"), "--generations", "1") if command[0] == "tune" else ()

    def unreachable(address: str, **kw: Any) -> None:
        raise cluster.ClusterError(f"cannot join the Ray cluster at {address!r}: no answer within 5 s")

    monkeypatch.setattr(cluster, "connect", unreachable)
    code, out, err = run(*command, *extra, "--ray", "127.0.0.1:1")
    assert code == 2 and out == "" and "--ray 127.0.0.1:1: cannot join" in err and err.count("\n") == 1

    def fails(*args: Any, **kw: Any) -> Any:
        raise cluster.ClusterError("a task failed on every try: NodeDiedError")

    monkeypatch.setattr(cluster, "connect", lambda address, **kw: None)
    monkeypatch.setattr(cluster, "cluster_cpus", lambda: 2)
    monkeypatch.setattr(cluster, "share", lambda value: value)
    monkeypatch.setattr(cluster, "ray_map", fails)
    code, out, err = run(*command, *extra, "--ray", "127.0.0.1:1")
    assert code == 1 and "Traceback" not in err
    assert (
        err.splitlines()[-1]
        == "fuzzypass: error: the Ray cluster failed: a task failed on every try: NodeDiedError"
    )

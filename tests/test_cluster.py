"""fuzzypass.cluster on a local Ray instance with 2 CPUs: order, errors, retries, the shared object."""

from __future__ import annotations

import os
import socket
import time
from pathlib import Path
from typing import Any

import pytest

from fuzzypass import cluster


def _scaled(shared: int, item: int) -> int:
    return shared * item


def test_results_come_back_in_input_order_with_few_in_flight(ray_local: Any) -> None:
    items = list(range(50))
    assert list(cluster.ray_map(_scaled, iter(items), shared=3, ahead=3)) == [3 * i for i in items]
    assert cluster.cluster_cpus() == 2


def _fails_on_zero(shared: int, item: int) -> float:
    return shared / item


def test_an_exception_of_the_task_reaches_the_caller_as_itself(ray_local: Any) -> None:
    got = []
    with pytest.raises(ZeroDivisionError):
        for value in cluster.ray_map(_fails_on_zero, [1, 2, 0, 4], shared=1):
            got.append(value)
    assert got == [1.0, 0.5]  # the results before it are delivered


def _dies_once(marker_dir: str, item: int) -> tuple[int, int]:
    marker = Path(marker_dir) / f"{item}"
    if item % 2 == 0 and not marker.exists():
        marker.write_text("tried")
        os._exit(1)  # the worker process dies in the middle of the task
    return item, os.getpid()


def test_a_task_whose_worker_dies_is_run_again_and_counted_once(ray_local: Any, tmp_path: Path) -> None:
    got = list(cluster.ray_map(_dies_once, range(6), shared=str(tmp_path)))
    assert [item for item, _ in got] == list(range(6))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["0", "2", "4"]


def test_a_task_that_dies_on_every_try_is_a_cluster_error(ray_local: Any, tmp_path: Path) -> None:
    with pytest.raises(cluster.ClusterError, match="failed on every try"):
        list(cluster.ray_map(_dies_once, [0], shared=str(tmp_path), retries=0))


def _pid_and_shared_id(shared: dict[str, int], item: int) -> tuple[int, int]:
    return os.getpid(), id(shared)


def test_each_worker_reads_the_shared_object_once_per_run(ray_local: Any) -> None:
    got = list(cluster.ray_map(_pid_and_shared_id, range(40), shared={"big": 1}))
    by_pid: dict[int, set[int]] = {}
    for pid, ident in got:
        by_pid.setdefault(pid, set()).add(ident)
    assert all(len(ids) == 1 for ids in by_pid.values())  # one object per worker process


def test_connect_without_a_cluster_names_the_address(monkeypatch: pytest.MonkeyPatch) -> None:
    ray = pytest.importorskip("ray")
    monkeypatch.setattr(ray, "is_initialized", lambda: False)

    def refuse(**kwargs: Any) -> None:
        raise ConnectionError("Could not find any running Ray instance")

    monkeypatch.setattr(ray, "init", refuse)
    monkeypatch.setattr(cluster, "_probe", lambda address, timeout=0: None)  # as if the port answered
    with pytest.raises(cluster.ClusterError, match=r"cannot join the Ray cluster at '10\.9\.9\.9:6379'"):
        cluster.connect("10.9.9.9:6379")


def test_a_shared_object_is_put_once_for_many_maps_and_read_once_per_worker(ray_local: Any) -> None:
    data = cluster.share({"big": 1})
    got = [p for _ in range(3) for p in cluster.ray_map(_pid_and_shared_id, range(20), shared=data)]
    by_pid: dict[int, set[int]] = {}
    for pid, ident in got:
        by_pid.setdefault(pid, set()).add(ident)
    assert len(got) == 60 and all(len(ids) == 1 for ids in by_pid.values())  # kept across the maps


def test_connect_to_a_port_nobody_listens_on_fails_fast_naming_it(monkeypatch: pytest.MonkeyPatch) -> None:
    ray = pytest.importorskip("ray")
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setattr(ray, "init", lambda **kwargs: pytest.fail("Ray was asked to join a dead address"))
    with socket.socket() as sock:  # a free port, closed again: connections to it are refused
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    started = time.monotonic()
    with pytest.raises(cluster.ClusterError, match=rf"cannot join the Ray cluster at '127\.0\.0\.1:{port}'"):
        cluster.connect(f"127.0.0.1:{port}")
    assert time.monotonic() - started < cluster.PROBE_SECONDS


def test_connect_ships_the_package_folder_to_a_remote_cluster(monkeypatch: pytest.MonkeyPatch) -> None:
    # The folder is found without importing the package (cluster sits below the public API).
    import fuzzypass

    ray = pytest.importorskip("ray")
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    seen: dict[str, Any] = {}
    monkeypatch.setattr(ray, "init", lambda **kwargs: seen.update(kwargs))
    monkeypatch.setattr(cluster, "_probe", lambda address, timeout=0: None)
    cluster.connect("10.9.9.9:6379")
    assert seen["runtime_env"] == {"py_modules": [os.path.dirname(fuzzypass.__file__)]}
    seen.clear()
    monkeypatch.setenv("RAY_USAGE_STATS_ENABLED", "0")  # what connect("local") sets, undone after the test
    cluster.connect("local")
    assert "runtime_env" not in seen

"""Evaluation on a local Ray instance with 2 CPUs against one process (issue 16), run by ``make bench``.

Both runs evaluate the same scenes with the same seed (every policy, calibration on: the default
chunk size), and their reports must be equal. Printed: the times, the speed-up and the per-task
overhead, each with its target and its ratio to it, all measured in this run.

- **Speed-up**: best time of one process (``jobs=1``) over best time on Ray, the runs interleaved
  (A, B, C, A, B, C, ...) because the machine is shared; C is two worker processes (``--jobs 2``),
  for comparison. The Ray workers are started (and warmed up)
  before the timing: a cluster starts them once, not once per run.
- **Per-task overhead** (the target): what Ray adds to a task, timed with no-op tasks that carry
  the same shares (scenes and kick errors) and send back a result of the size of a real one,
  two at a time on the 2 CPUs, relative to the mean body of a real task (in an instrumented Ray
  run every task times its own body: playing its share of a chunk).
- **Everything that is not a task body** (printed beside it): (wall time x CPUs - sum of the
  bodies) / tasks. Besides Ray's cost it counts the driver's own work (drawing the scenes, the
  random policy, the tallies, which a one-process run does too) where it keeps a CPU from the
  tasks, and idle CPUs at the end.

    python benchmarks/cluster.py                 # 4,000 scenes, 3 rounds
    python benchmarks/cluster.py --scenes 1000 --rounds 1
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np

from fuzzypass import chunks, cluster
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.memory import keep_freed_memory

keep_freed_memory()  # as the fuzzypass command does (its Ray workers do it too): the same for every run

SPEEDUP_TARGET = 1.6
OVERHEAD_TARGET = 0.05
CPUS = 2


def _timed_share(shared: Any, task: Any) -> Any:
    """A Ray task that plays its share as evaluate_policies' own task does, and times itself."""
    start, cpu = time.perf_counter(), time.process_time()
    piece = chunks.play_share(shared, task)
    piece.body_seconds = time.perf_counter() - start  # travels back with the piece
    piece.body_cpu = time.process_time() - cpu
    return piece


def _nothing(size: int, task: Any) -> bytes:
    """A no-op task: takes a share, sends back ``size`` bytes (a real result's size)."""
    return bytes(size)


def instrumented(run: Callable[[], object]) -> tuple[float, float, list[float], list[float], list[Any]]:
    """Wall and driver CPU time of ``run`` (an evaluation on Ray), the wall and CPU time of each task's
    body, and the results."""
    bodies: list[float] = []
    cpus: list[float] = []
    pieces: list[Any] = []
    real = cluster.ray_map

    def recording(fn: Any, items: Any, **kwargs: Any) -> Iterator[Any]:
        for piece in real(_timed_share, items, **kwargs):
            bodies.append(piece.body_seconds)
            cpus.append(piece.body_cpu)
            pieces.append(piece)
            yield piece

    cluster.ray_map = recording  # type: ignore[assignment]
    try:
        start, cpu = time.perf_counter(), time.process_time()
        run()
        wall, driver = time.perf_counter() - start, time.process_time() - cpu
    finally:
        cluster.ray_map = real
    return wall, driver, bodies, cpus, pieces


def same_shares(scenes: int, seed: int) -> list[Any]:
    """The shares the Ray run sends (scenes and kick errors), for the no-op tasks."""
    from fuzzypass.fuzzy import load_system
    from fuzzypass.model import get_model
    from fuzzypass.physics import get_physics
    from fuzzypass.world import DEFAULT_PRESET

    m = get_model(None)
    judge = get_physics(None)
    batch, kick_rng, policy_rng = chunks.run_streams(seed, scenes, DEFAULT_PRESET, None, m)
    players = max(batch.team_xy.shape[1], batch.opponent_xy.shape[1])
    chunk = chunks.chunk_size(players, m.candidate_count(), 20, True)
    system = load_system(m.default_system)
    per_chunk = chunks.cuts_per_chunk(CPUS, -(-scenes // chunk))
    shares = []
    for part, sit in chunks.chunk_situations(
        batch, chunk, system, 20, kick_rng, policy_rng, m.kick_sigma_deg, m, judge, judge
    ):
        shares += [(part[lo:hi], sit.errors[lo:hi]) for lo, hi in chunks.share_ranges(len(part), per_chunk)]
    return shares


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenes", type=int, default=4000, help="scenes per evaluation (default 4000)")
    ap.add_argument("--rounds", type=int, default=3, help="timed runs of each (default 3)")
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()
    try:
        import ray
    except ImportError:
        print("cluster: Ray is not installed (pip install 'fuzzypass[cluster]'): benchmark skipped")
        return 0
    from parallel import free_cores

    print(
        f"cluster: {os.cpu_count()} cores, about {free_cores():.2f} free just now (2.00 on an idle machine)"
    )
    ray.init(num_cpus=CPUS, include_dashboard=False, log_to_driver=False)
    try:
        cluster.connect("local")  # keeps the instance above
        settings: dict[str, Any] = {"scenes": args.scenes, "seed": args.seed}
        evaluate_policies(200, 0, ray="local")  # starts the workers and their imports
        evaluate_policies(200, 0, jobs=1)

        reports: dict[str, str] = {}

        def case(name: str, **how: Any) -> Callable[[], None]:
            def go() -> None:
                reports[name] = json.dumps(evaluate_policies(**settings, **how).to_dict())

            return go

        cases = {
            "one process": case("one process", jobs=1),
            "Ray, 2 CPUs": case("Ray, 2 CPUs", ray="local"),
            "2 processes": case("2 processes", jobs=2),  # --jobs 2, for comparison
        }
        times: dict[str, list[float]] = {k: [] for k in cases}
        for _ in range(args.rounds):
            for name, fn in cases.items():
                start = time.perf_counter()
                fn()
                times[name].append(time.perf_counter() - start)
        equal = reports["one process"] == reports["Ray, 2 CPUs"] == reports["2 processes"]
        for name, v in times.items():
            v.sort()
            print(
                f"  evaluate {args.scenes} scenes, {name:12s} best {v[0]:7.3f} s  median {v[len(v) // 2]:7.3f} s"
                f"  ({args.scenes / v[0]:,.0f} scenes/s)"
            )
        speedup = times["one process"][0] / times["Ray, 2 CPUs"][0]
        print(f"  reports equal: {'yes' if equal else 'NO'}")
        print(f"  (--jobs 2 over one process: {times['one process'][0] / times['2 processes'][0]:.2f}x)")
        print(
            f"speed-up of evaluate on local Ray with {CPUS} CPUs over one process: {speedup:.2f}x "
            f"(target >= {SPEEDUP_TARGET}x, ratio {speedup / SPEEDUP_TARGET:.2f})"
        )

        wall, driver, bodies, body_cpu, pieces = instrumented(
            lambda: evaluate_policies(**settings, ray="local")
        )
        tasks = len(bodies)
        mean = float(np.mean(bodies))
        size = round(float(np.mean([len(pickle.dumps(p)) for p in pieces])))
        shares = same_shares(args.scenes, args.seed)
        list(cluster.ray_map(_nothing, shares[: 4 * CPUS], shared=size))
        start = time.perf_counter()
        list(cluster.ray_map(_nothing, shares, shared=size))
        noop = (time.perf_counter() - start) * CPUS / len(shares)
        print(
            f"per-task overhead at the default chunk size: {noop * 1e3:.2f} ms = {noop / mean:.1%} of a task "
            f"(target < {OVERHEAD_TARGET:.0%}, ratio {noop / mean / OVERHEAD_TARGET:.2f}; Ray's cost of a task: "
            f"no-op tasks carrying the same {len(shares)} shares and sending back {size / 1e3:,.0f} kB each, "
            f"against the mean body of a real task, {mean * 1e3:.1f} ms)"
        )
        rest = (wall * CPUS - sum(bodies)) / tasks
        print(
            f"  everything that is not a task body, in the real run ({tasks} tasks): {rest * 1e3:.2f} ms "
            f"= {rest / mean:.1%} of a task ((wall x CPUs - sum of task bodies) / tasks), of which the "
            f"driver's own CPU time (drawing, the random policy, the tallies, which one process does "
            f"too, and Ray's client) is {driver / tasks * 1e3:.2f} ms = {driver / tasks / mean:.1%}"
        )
        print(
            f"  the task bodies got {sum(body_cpu) / sum(bodies):.0%} of a core while they ran "
            "(CPU / wall time: under 100%, other programs took the cores and the figures above count it)"
        )
        return 0 if equal else 1
    finally:
        ray.shutdown()


if __name__ == "__main__":
    sys.exit(main())

"""The physics estimator's cost per frame: fuzzypass.estimation.PhysicsEstimator on an 11 v 11 game.

A synthetic game with known physics (world.sources.ssl_kicks: Division A, 11 v 11, 4 cameras at
60 Hz, about 40 kicks) is decoded once; then every camera frame is fed to a fresh estimator, as
``live`` or ``replay`` would (the arrays fill, the older part is analysed when they are full), and
the time is divided by the world frames (one frame number, 4 camera packets). The lazy analysis
of ``estimate()`` is timed apart, and so is feeding with one ``estimate()`` a second of the game
(and one ``estimate(newest=False)``, which pools only what was analysed already).
Run alone (``python benchmarks/estimation.py``) or from ``make bench``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time

from fuzzypass.estimation import PhysicsEstimator
from fuzzypass.physics import BallModel, RobotModel
from fuzzypass.world.sources.ssl_decode import decode_vision
from fuzzypass.world.sources.ssl_kicks import write_physics_log
from fuzzypass.world.sources.ssl_log import LogReader

#: The target: the estimator's average cost per 11 v 11 world frame, s.
FRAME_TARGET = 1e-4
CAMERAS = 4


def _frames(kicks: int) -> tuple[list, float]:
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "game.log")
        log = write_physics_log(
            path, ball=BallModel(-3.3, -0.32, 0.67), ours=RobotModel(2.8, 3.0), theirs=RobotModel(2.2, 2.6),
            delay_opponent=0.2, seed=1, kicks=kicks, chips=2, preset="ssl-a", cameras=CAMERAS,
        )  # fmt: skip
        decoded = [decode_vision(r.payload) for r in LogReader(path)]
    return decoded, log.seconds


def _feed(decoded: list, every: float | None, newest: bool = True) -> tuple[float, PhysicsEstimator, int]:
    est = PhysicsEstimator(team="yellow", preset="ssl-a")
    calls, next_at = 0, None
    start = time.perf_counter()
    for frame, geometry in decoded:
        if geometry is not None:
            est.on_geometry(geometry)
        if frame is not None:
            est.on_vision(frame)
            if every is not None:
                next_at = frame.t_capture if next_at is None else next_at
                if frame.t_capture >= next_at:
                    est.estimate(newest)
                    calls, next_at = calls + 1, next_at + every
    return time.perf_counter() - start, est, calls


def bench_estimator(kicks: int = 40, repeat: int = 3) -> None:
    """Print the estimator's cost per 11 v 11 world frame against its target."""
    decoded, seconds = _frames(kicks)
    cameras = sum(f is not None for f, _ in decoded)
    world = cameras / CAMERAS
    feeds = [_feed(decoded, None) for _ in range(repeat)]
    per_frame = statistics.median(t for t, _, _ in feeds) / world
    est = feeds[-1][1]
    analyses = est.counters["analyses"]
    start = time.perf_counter()
    result = est.estimate()
    lazy = time.perf_counter() - start
    with_estimates, _, calls = _feed(decoded, 1.0)
    with_pooling, _, _ = _feed(decoded, 1.0, newest=False)
    print(
        f"estimate 11v11, {CAMERAS} cameras, {seconds:.0f} s of game ({world:,.0f} world frames, "
        f"{result.samples['kicks']} kicks): {per_frame * 1e3:.4f} ms per world frame fed, its "
        f"{analyses} analyses of the older data included (target {FRAME_TARGET * 1e3:.1f} ms, ratio "
        f"{per_frame / FRAME_TARGET:.2f}: {'met' if per_frame <= FRAME_TARGET else 'NOT met'}); "
        f"estimate() at the end {lazy * 1e3:.0f} ms; with estimate() once a second of the game "
        f"({calls} calls) {with_estimates / world * 1e3:.4f} ms per world frame, with "
        f"estimate(newest=False) {with_pooling / world * 1e3:.4f} ms"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--kicks", type=int, default=40, help="kicks in the synthetic game (about 4 s each)")
    ap.add_argument("--repeat", type=int, default=3, help="timed feeds (the median is printed)")
    args = ap.parse_args()
    bench_estimator(args.kicks, args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The planner's time per scene with the paper's type-1 pass system and its type-2 form (paper-type2).

Plans the same seeded random scenes (``fuzzypass.random_scenario``, dynamic analysis, 66
candidates per receiver) one scene per ``fuzzypass.plan`` call, as a game's frame is planned,
with ``paper`` and with ``paper-type2`` (``src/fuzzypass/data/pass_type2.fis``). The runs are
interleaved and each figure is the fastest of its rounds, so that a machine shared with other
work slows both alike. Prints milliseconds per scene and the ratio.

Run: ``.venv/bin/python benchmarks/type2_plan.py [--scenes N] [--repeats R] [--physics NAME]``
"""

from __future__ import annotations

import argparse
import time

import fuzzypass
from fuzzypass.fuzzy import load_pass_system


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--physics", default="paper", choices=("paper", "realistic"))
    args = parser.parse_args()
    scenes = [fuzzypass.random_scenario(seed) for seed in range(args.scenes)]
    systems = {name: load_pass_system(name) for name in ("paper", "paper-type2")}
    for system in systems.values():  # compile both forms before timing
        fuzzypass.plan(scenes[0], system, physics=args.physics)
    best = dict.fromkeys(systems, float("inf"))
    for _ in range(args.repeats):
        for name, system in systems.items():
            start = time.perf_counter()
            for scene in scenes:  # one call per scene: each is planned on its own, as a frame is
                fuzzypass.plan(scene, system, physics=args.physics)
            best[name] = min(best[name], time.perf_counter() - start)
    per = {name: 1e3 * t / args.scenes for name, t in best.items()}
    print(f"{args.scenes} scenes, {args.physics} physics, fastest of {args.repeats} interleaved rounds")
    for name, ms in per.items():
        print(f"  {name:12s} {ms:7.3f} ms/scene")
    print(f"  ratio        {per['paper-type2'] / per['paper']:7.2f}x")


if __name__ == "__main__":
    main()

"""Compare the speed of this checkout with another revision, interleaved, best of N.

On a shared machine single benchmark runs swing by tens of percent. This script
checks out ``--base`` (a git revision) into a temporary worktree and runs the
same measurements alternately in both trees (separate processes, the same
Python and numpy), ``--rounds`` times, and prints the best figure of each side
and their ratio. Only the stable public API is timed, so old revisions work.

With ``--instructions`` it counts CPU instructions under valgrind's callgrind
instead of timing: each operation is run once and then ``k`` more times, and the
difference divided by ``k`` is its cost, start-up excluded. The counts repeat
from run to run whatever else the machine does (it takes a few minutes).

    python benchmarks/ab.py --base 55af331 --rounds 4
    python benchmarks/ab.py --base 55af331 --instructions
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

MEASURE = r"""
import json, time
import numpy as np
import fuzzypass
from fuzzypass.memory import keep_freed_memory
from fuzzypass.evaluation import evaluate_policies

keep_freed_memory()
S = fuzzypass.load_system("paper")

def best(fn, n):
    b = float("inf")
    for _ in range(n):
        t = time.perf_counter()
        fn()
        b = min(b, time.perf_counter() - t)
    return b

out = {}
for preset in ("paper", "ssl-a"):
    scenes = [fuzzypass.random_scenario(i, preset) for i in range(200)]
    def run():
        for s in scenes:
            fuzzypass.plan(s, S)
    run()
    out[f"plan() {preset}, ms"] = best(run, 5) / 200 * 1e3
scene = fuzzypass.random_scenario(1)
out["grade_map() 120x80, ms"] = best(lambda: fuzzypass.grade_map(scene, 120, 80, S), 20) * 1e3
x = np.random.default_rng(0).uniform([0, 0, 0, 0], [18, 6, 6, 18], size=(200_000, 4))
for mode in ("matlab", "octave", "fuzzylite"):
    out[f"engine {mode}, us/row"] = best(lambda: fuzzypass.evaluate(S, x, compat=mode), 5) / 200_000 * 1e6
out["evaluate fuzzy-dynamic, us/scene"] = (
    best(lambda: evaluate_policies(2000, 1, policies=["fuzzy-dynamic"], calibration=False), 3) / 2000 * 1e6
)
print(json.dumps(out))
"""


#: Operations counted with --instructions: name -> (set-up code, one operation, extra repetitions).
OPERATIONS: dict[str, tuple[str, str, int]] = {
    "plan() paper, M instructions": (
        "scenes = [fuzzypass.random_scenario(i) for i in range(50)]",
        "for s in scenes: fuzzypass.plan(s, S)",
        4,
    ),
    "plan() ssl-a, M instructions": (
        "scenes = [fuzzypass.random_scenario(i, 'ssl-a') for i in range(50)]",
        "for s in scenes: fuzzypass.plan(s, S)",
        4,
    ),
    "grade_map() 120x80, M instructions": (
        "scene = fuzzypass.random_scenario(1)",
        "fuzzypass.grade_map(scene, 120, 80, S)",
        5,
    ),
    "engine matlab 20k rows, M instructions": (
        "x = np.random.default_rng(0).uniform([0, 0, 0, 0], [18, 6, 6, 18], size=(20_000, 4))",
        "fuzzypass.evaluate(S, x)",
        3,
    ),
    "evaluate 200 scenes, M instructions": (
        "from fuzzypass.evaluation import evaluate_policies",
        "evaluate_policies(200, 1, policies=['fuzzy-dynamic'], calibration=False)",
        2,
    ),
}

COUNT = """
import sys
import numpy as np
import fuzzypass
S = fuzzypass.load_system("paper")
{setup}
for _ in range(int(sys.argv[1])):
    {op}
"""


def instructions(src: Path, setup: str, op: str, reps: int) -> float:
    """Instructions (millions) of one ``op`` under callgrind, start-up excluded."""
    env = dict(os.environ, PYTHONPATH=str(src), PYTHONHASHSEED="0")
    code = COUNT.format(setup=setup, op=op)
    counts = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in (1, 1 + reps):
            done = subprocess.run(
                [
                    "valgrind",
                    "--tool=callgrind",
                    f"--callgrind-out-file={tmp}/out",
                    sys.executable,
                    "-c",
                    code,
                    str(n),
                ],
                env=env,
                capture_output=True,
                text=True,
                check=True,
            )
            line = next(x for x in done.stderr.splitlines() if "Collected" in x)
            counts.append(int(line.split(":")[-1]))
    return (counts[1] - counts[0]) / reps / 1e6


def measure(src: Path) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(src))
    done = subprocess.run(
        [sys.executable, "-c", MEASURE], env=env, capture_output=True, text=True, check=True
    )
    result: dict[str, float] = json.loads(done.stdout)
    return result


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base", required=True, help="git revision to compare with")
    ap.add_argument("--rounds", type=int, default=4, help="alternations (default 4)")
    ap.add_argument("--instructions", action="store_true", help="count instructions (valgrind) instead")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="fuzzypass-ab-") as tmp:
        base = Path(tmp) / "base"
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(base), args.base],
            check=True,
            capture_output=True,
        )
        try:
            best: dict[str, dict[str, float]] = {"base": {}, "this": {}}
            if args.instructions:
                for k, (setup, op, reps) in OPERATIONS.items():
                    for side, src in (("base", base / "src"), ("this", ROOT / "src")):
                        best[side][k] = instructions(src, setup, op, reps)
            for _ in range(0 if args.instructions else args.rounds):
                for side, src in (("base", base / "src"), ("this", ROOT / "src")):
                    for k, v in measure(src).items():
                        best[side][k] = min(v, best[side].get(k, float("inf")))
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], check=False)
    how = "instructions under callgrind" if args.instructions else f"best of {args.rounds} interleaved rounds"
    print(f"{how}; ratio = this / {args.base} (below 1: faster)")
    print(f"| measure | {args.base} | this | ratio |\n|---|---|---|---|")
    for k, b in best["base"].items():
        t = best["this"][k]
        print(f"| {k} | {b:.3f} | {t:.3f} | {t / b:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

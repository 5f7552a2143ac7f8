"""Both cores for big jobs (issue 14): fis eval against the fuzzylite CLI, evaluate and grade_map with
1 and 2 jobs, the CLI's start-up, and the memory of 1M rows through fis eval.

Every comparison is interleaved (A, B, A, B, ...) and reports best and median, because the machine
is shared. It first says how many cores were free: two busy loops in two processes against one.

    python benchmarks/parallel.py            # everything (a few minutes)
    python benchmarks/parallel.py --only fis evaluate
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable


def _burn(n: int) -> int:
    s = 0
    for i in range(n):
        s += i
    return s


def free_cores() -> float:
    """About how many cores this process got just now (2 on an idle 2-core machine)."""
    from fuzzypass.parallel import WorkerPool

    with WorkerPool(2) as pool:
        pool.map(_burn, [1, 1])
        t = time.perf_counter()
        _burn(3_000_000)
        one = time.perf_counter() - t
        t = time.perf_counter()
        pool.map(_burn, [3_000_000, 3_000_000])
        two = time.perf_counter() - t
    return 2 * one / two


def interleaved(cases: dict[str, Callable[[], object]], rounds: int) -> dict[str, list[float]]:
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(rounds):
        for name, fn in cases.items():
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
    return {k: sorted(v) for k, v in times.items()}


def show(times: dict[str, list[float]], unit: str = "s", scale: float = 1.0) -> None:
    for name, v in times.items():
        print(f"  {name:34s} best {v[0] * scale:8.3f} {unit}  median {v[len(v) // 2] * scale:8.3f} {unit}")


def bench_fis(rows: int, rounds: int) -> None:
    exe = shutil.which("fuzzylite")
    fis = ROOT / "src/fuzzypass/data/pass.fis"
    x = np.random.default_rng(0).uniform([0, 0, 0, 0], [18, 6, 6, 18], size=(rows, 4))
    body = "\n".join(" ".join(repr(v) for v in row) for row in x.tolist()) + "\n"
    with tempfile.TemporaryDirectory() as tmp:
        txt, fld, out = Path(tmp, "rows.txt"), Path(tmp, "rows.fld"), Path(tmp, "out.fld")
        txt.write_text(body)
        fld.write_text("distance line_danger receiver_danger goal_distance\n" + body)

        def ours(jobs: str) -> Callable[[], object]:
            cmd = [PY, "-m", "fuzzypass.cli", "fis", "eval", "paper", str(txt), "--jobs", jobs]
            return lambda: subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)

        cases = {"fuzzypass fis eval --jobs 1": ours("1"), "fuzzypass fis eval --jobs 2": ours("2")}
        if exe:
            cmd = [exe, "-i", str(fis), "-if", "fis", "-of", "fld", "-d", str(fld), "-dheader", "true",
                   "-dinputs", "true", "-o", str(out)]  # fmt: skip
            cases["fuzzylite CLI"] = lambda: subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
        t = interleaved(cases, rounds)
    print(f"fis eval, {rows:,} rows of the paper's system, whole process:")
    show(t)
    if exe:
        fl = t["fuzzylite CLI"][len(t["fuzzylite CLI"]) // 2]
        for k in ("fuzzypass fis eval --jobs 1", "fuzzypass fis eval --jobs 2"):
            med = t[k][len(t[k]) // 2]
            print(f"  {k}: {fl / med:.1f}x faster than fuzzylite (medians; target 6x)")


def bench_evaluate(scenes: int, rounds: int) -> None:
    from fuzzypass.evaluation import evaluate_policies

    def run(jobs: int) -> Callable[[], object]:
        return lambda: evaluate_policies(scenes, 1, policies=["fuzzy-dynamic"], calibration=False, jobs=jobs)

    run(2)()
    t = interleaved({"jobs=1": run(1), "jobs=2": run(2)}, rounds)
    print(f"evaluate fuzzy-dynamic, paper 5v5, 20 kicks, {scenes:,} scenes (scenes/s from the best run):")
    for k, v in t.items():
        print(f"  {k}: {scenes / v[0]:,.0f} scenes/s (median {scenes / v[len(v) // 2]:,.0f}; target 10,000)")
    print(f"  jobs=2 / jobs=1: {t['jobs=1'][0] / t['jobs=2'][0]:.2f}x")


def bench_grade_map(rounds: int) -> None:
    import fuzzypass

    scene = fuzzypass.random_scenario(0)
    system = fuzzypass.load_system("paper")
    for nx, ny in ((120, 80), (1200, 800)):
        t = interleaved(
            {
                f"grade_map {nx}x{ny} jobs=1": lambda: fuzzypass.grade_map(scene, nx, ny, system, jobs=1),  # noqa: B023
                f"grade_map {nx}x{ny} jobs=2": lambda: fuzzypass.grade_map(scene, nx, ny, system, jobs=2),  # noqa: B023
            },
            rounds,
        )
        show(t, "ms", 1e3)


def bench_startup(rounds: int) -> None:
    cases = {
        "python -c pass": lambda: subprocess.run([PY, "-c", "pass"], check=True),
        "import numpy": lambda: subprocess.run([PY, "-c", "import numpy"], check=True),
        "import fuzzypass.cli": lambda: subprocess.run([PY, "-c", "import fuzzypass.cli"], check=True),
    }
    print("start-up (whole process):")
    show(interleaved(cases, rounds), "ms", 1e3)


def bench_memory(rows: int) -> None:
    code = (
        "import resource, sys; from fuzzypass.cli import main; code = main(['fis', 'eval', 'paper', '-'] + "
        "sys.argv[1:]); hwm = [ln for ln in open('/proc/self/status') if ln.startswith('VmHWM:')][0].split()[1]; "
        "kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss; "
        "print(hwm, kids, file=sys.stderr); sys.exit(code)"
    )
    block = b"11 3 2 3\n" * 100_000
    for jobs in ("1", "2"):
        p = subprocess.Popen(
            [PY, "-c", code, "--jobs", jobs],
            stdin=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        assert p.stdin is not None and p.stderr is not None
        for _ in range(rows // 100_000):
            p.stdin.write(block)
        p.stdin.close()
        hwm, kids = (int(v) for v in p.stderr.read().split()[-2:])
        p.wait()
        n = int(jobs)
        total = hwm + (n * kids if n > 1 else 0)
        print(
            f"fis eval {rows:,} rows on stdin, --jobs {jobs}: peak RSS {hwm / 1024:.0f} MB (process)"
            + (f", each worker at most {kids / 1024:.0f} MB, {total / 1024:.0f} MB in all" if n > 1 else "")
            + " (target 300 MB)"
        )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--only", nargs="*", default=["startup", "fis", "evaluate", "map", "memory"])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--rows", type=int, default=200_000)
    ap.add_argument("--scenes", type=int, default=10_000)
    args = ap.parse_args()
    from fuzzypass.memory import keep_freed_memory

    keep_freed_memory()
    print(f"{os.cpu_count()} cores; free just now: about {free_cores():.1f}")
    if "startup" in args.only:
        bench_startup(args.rounds * 2)
    if "fis" in args.only:
        bench_fis(args.rows, args.rounds)
    if "evaluate" in args.only:
        bench_evaluate(args.scenes, args.rounds)
    if "map" in args.only:
        bench_grade_map(args.rounds)
    if "memory" in args.only:
        bench_memory(1_000_000)
    print(f"free cores at the end: about {free_cores():.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

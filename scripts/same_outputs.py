"""Check that a refactoring changed no output: this tree against a commit, on the same inputs, byte for byte.

Runs ``plan --json`` (300 random scenes of every preset and size, both physics, static and dynamic,
three systems), ``evaluate --json`` (both physics, every policy), and on three synthetic game logs
``replay``, ``replay --moments`` and ``replay --team both`` through this checkout and through
``REV`` (``git archive`` into ``build/same/REV``, run with this environment's packages), then
compares the outputs. Timing fields (``latency_ms``, ``elapsed``, ...) are dropped before comparing.

    python scripts/same_outputs.py --rev 1349a6e          # exit 1 and the first difference if any
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
TIMING_KEYS = {"latency_ms", "elapsed", "elapsed_s", "seconds", "wall_s", "plan_ms", "took_ms", "time_ms"}


def tree_of(rev: str) -> Path:
    out = ROOT / "build" / "same" / rev
    if not (out / "src" / "fuzzypass").is_dir():
        out.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "archive", rev], cwd=ROOT, check=True, capture_output=True).stdout
        with tempfile.TemporaryFile() as f:
            f.write(archive)
            f.seek(0)
            with tarfile.open(fileobj=f) as tar:
                tar.extractall(out, filter="data")
    return out / "src"


def run(src: Path, argv: list[str], stdin: bytes = b"") -> bytes:
    env = dict(os.environ, PYTHONPATH=str(src))
    code = "import sys; from fuzzypass.cli import main; sys.exit(main(sys.argv[1:]))"
    done = subprocess.run(
        [sys.executable, "-c", code, *argv], input=stdin, env=env, capture_output=True, timeout=1800
    )
    if done.returncode != 0:
        raise SystemExit(f"{src}: fuzzypass {' '.join(argv)} failed:\n{done.stderr.decode()[-2000:]}")
    return done.stdout


def scrub(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: scrub(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [scrub(v) for v in value]
    return value


def normal(text: bytes) -> list[str]:
    lines = []
    for line in text.decode().splitlines():
        try:
            lines.append(json.dumps(scrub(json.loads(line)), sort_keys=False))
        except ValueError:
            lines.append(line)
    return lines


def make_inputs(work: Path) -> tuple[list[Path], list[Path]]:
    """300 scene files and 3 game logs, made with this checkout's generators (seeded)."""
    sys.path.insert(0, str(ROOT / "src"))
    from fuzzypass import random_scenario
    from fuzzypass.world.sources.ssl_game import write_game_log

    scenes = []
    kinds = [("paper", None), ("ssl-a", None), ("ssl-b", None), ("ssl-a", 5), ("ssl-b", 3), ("paper", 8)]
    for i in range(300):
        preset, players = kinds[i % len(kinds)]
        scene = random_scenario(1000 + i, preset, players) if players else random_scenario(1000 + i, preset)
        path = work / f"scene{i:03d}.json"
        path.write_text(json.dumps(scene.to_dict()))
        scenes.append(path)
    logs = []
    # The scenes' team is yellow in two logs and blue in one, so that both colours hold the ball.
    for i, (seconds, colour) in enumerate(((20.0, "yellow"), (30.0, "blue"), (45.0, "yellow"))):
        path = work / f"game{i}.log"
        write_game_log(path, seconds=seconds, seed=40 + i, our_color=colour)
        logs.append(path)
    return scenes, logs


def commands(scenes: list[Path], logs: list[Path], out: Path) -> list[list[str]]:
    files = [str(p) for p in scenes]
    cmds = [
        ["plan", "--json", *files],
        ["plan", "--json", "--static", *files[:100]],
        ["plan", "--json", "--physics", "realistic", *files],
        ["plan", "--json", "--fis", "tuned", *files[:100]],
        ["plan", "--json", "--fis", "tuned-realistic", "--physics", "realistic", *files[:100]],
        ["plan", "--json", "--radii", "2", "--angles", "8", *files[:50]],
        ["evaluate", "--json", "--scenarios", "300", "--seed", "5"],
        ["evaluate", "--json", "--scenarios", "150", "--seed", "6", "--physics", "both", "--kicks", "5"],
        ["evaluate", "--json", "--scenarios", "200", "--seed", "8", "--preset", "ssl-b"],
    ]
    for log, colour in zip(logs, ("yellow", "blue", "yellow"), strict=True):
        cmds.append(["replay", str(log), "--team", colour])
        cmds.append(["replay", str(log), "--team", colour, "--physics", "realistic", "--moments", "10"])
    many = [*(str(p) for p in logs), "--team", "both", "--moments", "5"]
    cmds.append(["replay", *many, "--summary", str(out / "summary.json"), "--out-dir", str(out / "dec")])
    return cmds


def outputs(src: Path, argv: list[str], out: Path) -> list[str]:
    """The command's standard output, then every file it wrote into ``out``, as normal lines."""
    for old in out.rglob("*"):
        if old.is_file():
            old.unlink()
    lines = normal(run(src, argv))
    for path in sorted(p for p in out.rglob("*") if p.is_file()):
        lines.append(f"== {path.relative_to(out)}")
        lines += normal(path.read_bytes())
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rev", default="1349a6e", help="the commit to compare with (default 1349a6e)")
    ap.add_argument("--only", type=int, default=None, help="run only the command with this index")
    args = ap.parse_args()
    base = tree_of(args.rev)
    ours = ROOT / "src"
    with tempfile.TemporaryDirectory(prefix="fuzzypass-same-") as tmp:
        work = Path(tmp)
        scenes, logs = make_inputs(work)
        out = work / "out"
        out.mkdir()
        failed = 0
        for i, argv in enumerate(commands(scenes, logs, out)):
            if args.only is not None and i != args.only:
                continue
            a, b = outputs(base, argv, out), outputs(ours, argv, out)
            label = " ".join(x if not x.startswith(tmp) else Path(x).name for x in argv[:6])
            if a == b:
                if not a:
                    failed += 1
                    print(f"[{i}] EMPTY on both sides (nothing compared): {label}")
                    continue
                print(f"[{i}] same ({len(a)} lines): {label}")
                continue
            failed += 1
            first = next(
                (k for k, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), min(len(a), len(b))
            )
            print(f"[{i}] DIFFERENT at line {first} ({len(a)} against {len(b)} lines): {label}")
            print(f"  {args.rev}: {a[first][:400] if first < len(a) else '<end>'}")
            print(f"  this:    {b[first][:400] if first < len(b) else '<end>'}")
    print("same outputs" if not failed else f"{failed} command(s) differ")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Held-out comparison of the shipped systems under both physics (docs/evaluation/physics-comparison.md).

Every shipped system plans with each physics and is judged with each, on the
held-out scenes of the tuning runs (seed ``2026 + HOLDOUT_SEED_OFFSET``: no
scene of either tuning run), with the ``fuzzy-dynamic`` policy. The question it
answers: on the realistic judge, does planning with realistic physics and a
system tuned for it gain more ground than the paper's planner and system?

    python scripts/physics_comparison.py --scenarios 2000 --out docs/evaluation/physics-comparison.md
"""

from __future__ import annotations

import argparse
import sys
import time

import fuzzypass
from fuzzypass.evaluation import PolicyStats, evaluate_policies
from fuzzypass.tune import HOLDOUT_SEED_OFFSET
from fuzzypass.util import atomic_write

SYSTEMS = ("paper", "tuned", "tuned-realistic")
RUNS = (("paper", "paper"), ("realistic", "realistic"), ("paper", "realistic"), ("realistic", "paper"))


def compare(scenes: int, seed: int, kicks: int) -> dict[tuple[str, str, str], PolicyStats]:
    """``fuzzy-dynamic`` of each (system, planned with, judged with) on the same scenes and kicks."""
    out = {}
    for name in SYSTEMS:
        system = fuzzypass.load_system(name)
        for planned, judged in RUNS:
            report = evaluate_policies(
                scenes,
                seed,
                system=system,
                kicks=kicks,
                policies=["fuzzy-dynamic"],
                calibration=False,
                physics=judged,
                planned_with=planned,
            )
            out[(name, planned, judged)] = report.policies["fuzzy-dynamic"]
            print(f"{name:>16} planned {planned:<9} judged {judged:<9} done", file=sys.stderr)
    return out


def markdown(rows: dict[tuple[str, str, str], PolicyStats], scenes: int, seed: int, kicks: int) -> str:
    """The tables of docs/evaluation/physics-comparison.md."""
    lines = [
        "# The shipped systems under both physics (held-out scenes)",
        "",
        f"{scenes} held-out scenes (paper field, 5 per side), seed {seed}, {kicks} kicks per pass, "
        "policy fuzzy-dynamic.",
        f"Written by `python scripts/physics_comparison.py --scenarios {scenes} --kicks {kicks}`.",
        "",
        "With the rules of the game: a pass a standing teammate stops is blocked (the paper's field "
        "has no defense areas, so nothing is illegal here).",
        "",
        "| system | planned with | judged with | completed | intercepted | out | blocked | stopped | "
        "mean progress (m) | expected gain (m) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for (name, planned, judged), r in rows.items():
        stopped = "" if r.stopped_rate is None else f"{100 * r.stopped_rate:.1f}%"
        lines.append(
            f"| {name} | {planned} | {judged} | {100 * r.completion_rate:.1f}% | "
            f"{100 * r.interception_rate:.1f}% | {100 * r.out_rate:.1f}% | {100 * r.blocked_rate:.1f}% | "
            f"{stopped} | "
            f"{r.mean_progress:.3f} | {r.expected_gain:.3f} |"
        )
    target = rows[("tuned-realistic", "realistic", "realistic")].expected_gain
    base = rows[("paper", "paper", "realistic")].expected_gain
    tuned = rows[("tuned", "paper", "realistic")].expected_gain
    met_base = "met" if target - base >= 0.5 else "NOT met"
    met_tuned = "met" if target > tuned else "NOT met"
    lines += [
        "",
        "## On the realistic judge",
        "",
        f"- realistic planner with `pass_tuned_realistic.fis`: {target:.3f} m per pass",
        f"- the paper's planner with the paper's system: {base:.3f} m "
        f"(difference {target - base:+.3f} m; target at least +0.5 m: {met_base})",
        f"- the paper's planner with `pass_tuned.fis`: {tuned:.3f} m "
        f"(difference {target - tuned:+.3f} m; target above 0: {met_tuned})",
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", type=int, default=2000)
    parser.add_argument("--kicks", type=int, default=20)
    parser.add_argument("--seed", type=int, default=2026 + HOLDOUT_SEED_OFFSET)
    parser.add_argument("--out", default=None, help="write the Markdown here (default: print it)")
    args = parser.parse_args()
    start = time.perf_counter()
    text = markdown(compare(args.scenarios, args.seed, args.kicks), args.scenarios, args.seed, args.kicks)
    print(f"{time.perf_counter() - start:.0f} s", file=sys.stderr)
    if args.out:
        atomic_write(args.out, text.encode())
    else:
        print(text)


if __name__ == "__main__":
    main()

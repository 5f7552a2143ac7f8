"""The judge with the game's rules, Division A and B: the fuzzy systems against the rivals (README table).

Every policy plans and is judged with one physics (realistic by default) and the rules (a pass
a standing teammate stops is ``blocked``, one received in a defense area ``illegal``, both
failed), on the same held-out
scenes and kicks: ``fuzzy-dynamic`` with each system given, and ``thunderbots``, ``tigers`` and
``nearest`` once (they do not depend on the system). Completion and expected gain come with their
95% intervals over scenes.

    python scripts/rules_comparison.py --scenarios 1000 --system paper --system tuned-realistic \\
        --system old=docs/evaluation/pass_tuned_realistic.before-rules.fis --out docs/evaluation/rules.md
"""

from __future__ import annotations

import argparse
import sys
import time

import fuzzypass
from fuzzypass.evaluation import PolicyStats, evaluate_policies
from fuzzypass.util import atomic_write

PRESETS = ("ssl-a", "ssl-b")
RIVALS = ("thunderbots", "tigers", "nearest")


def row(label: str, s: PolicyStats) -> str:
    """One Markdown row: completion (interval), blocked, illegal, intercepted, gain (interval)."""
    lo, hi = s.ci95
    glo, ghi = s.ci95_gain
    return (
        f"| {label} | {s.completion_rate:.1%} ({lo:.1%} to {hi:.1%}) | {s.blocked_rate:.1%} | "
        f"{s.illegal_rate:.1%} | {s.interception_rate:.1%} | "
        f"{s.expected_gain:.3f} ({glo:.3f} to {ghi:.3f}) |"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=7070)
    ap.add_argument("--kicks", type=int, default=20)
    ap.add_argument("--system", action="append", default=[], help="NAME or LABEL=PATH (repeatable)")
    ap.add_argument("--physics", choices=("paper", "realistic"), default="realistic", help="plans and judges")
    ap.add_argument("--out", default=None, help="also write the tables to this Markdown file")
    args = ap.parse_args()
    systems = [s.split("=", 1) if "=" in s else (s, s) for s in args.system or ["paper"]]
    lines = [
        f"Planned and judged with {args.physics} physics and the rules, {args.scenarios} scenes a division "
        f"(seed {args.seed}), {args.kicks} kicks a pass; in brackets the 95% intervals over scenes.",
        "",
    ]
    for preset in PRESETS:
        started = time.perf_counter()
        lines += [
            f"**{preset}**",
            "",
            "| policy | completed | blocked | illegal | intercepted | expected gain (m) |",
            "|---|---|---|---|---|---|",
        ]
        for label, name in systems:
            report = evaluate_policies(
                args.scenarios,
                args.seed,
                preset=preset,
                system=fuzzypass.load_system(name),
                kicks=args.kicks,
                policies=["fuzzy-dynamic"],
                calibration=False,
                physics=args.physics,
            )
            lines.append(row(f"fuzzy-dynamic, `{label}`", report.policies["fuzzy-dynamic"]))
        report = evaluate_policies(
            args.scenarios,
            args.seed,
            preset=preset,
            kicks=args.kicks,
            policies=list(RIVALS),
            calibration=False,
            physics=args.physics,
        )
        lines += [row(f"`{name}`", report.policies[name]) for name in RIVALS]
        lines.append("")
        print(f"{preset}: {time.perf_counter() - started:.0f} s", file=sys.stderr)
    text = "\n".join(lines)
    print(text)
    if args.out:
        atomic_write(args.out, text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

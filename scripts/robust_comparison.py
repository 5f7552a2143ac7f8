"""Planning while the physics is uncertain: each planner judged at both ends of the league's range.

The README's "Planning while the physics is uncertain" table. Two realistic judges at opposite
ends of the range of fields and opponents (judge 1: the slowest carpet and the fastest, most
alert opponents; judge 2: the fastest carpet and the slowest opponents) judge, on the same
Division A scenes and kicks, ``fuzzy-dynamic`` planned

- (a) with realistic physics and its defaults,
- (b) with the whole range as an interval (:class:`fuzzypass.physics.PhysicsRange`, robust) and
  ``pass_tuned_range.fis``, the system tuned so (what ``--physics measured`` plans with),
- (b') the same with ``pass_tuned_realistic.fis``,
- (c) with the paper's physics and ``pass_tuned.fis``,
- (d) with realistic physics told the judge's exact parameters,
- (e) with the range's middle as a point (the nominal of (b) without its corners),

every other realistic row with ``pass_tuned_realistic.fis``. The same runs from the command line:
``fuzzypass evaluate --preset ssl-a --physics realistic --fis tuned-realistic --policies
fuzzy-dynamic --physics-param ball.acc_roll=-0.40:-0.26 ... --judge-param ball.acc_roll=-0.40 ...``
(its calibration, off here, does not change the policy's figures). ``--corners`` counts which
physics gives the robust grade (the figures of ``fuzzypass.physics.ranges``). The planning cost
of the range is ``make bench``'s (``python benchmarks/run.py --range-only``).

    python scripts/robust_comparison.py --scenarios 500 --seed 2027
"""

from __future__ import annotations

import argparse
import sys
import time

import fuzzypass
from fuzzypass.evaluation import PolicyStats, evaluate_policies
from fuzzypass.physics import PhysicsRange, RealisticPhysics
from fuzzypass.physics.ranges import LEAGUE_RANGE, with_values

RANGE = LEAGUE_RANGE

JUDGES: dict[str, dict[str, float]] = {
    "judge 1 (slow carpet, fast opponents)": {
        "ball.acc_roll": -0.40,
        "ball.acc_slide": -3.9,
        "ball.k_switch": 0.64,
        "opponent.v_max": 3.2,
        "opponent.a_max": 3.5,
        "delay_opponent": 0.15,
    },
    "judge 2 (fast carpet, slow opponents)": {
        "ball.acc_roll": -0.26,
        "ball.acc_slide": -2.8,
        "ball.k_switch": 0.70,
        "opponent.v_max": 2.2,
        "opponent.a_max": 1.5,
        "delay_opponent": 0.25,
    },
}
"""The two judges: every key of :data:`RANGE` at one end (``k_switch`` at the end of its carpet)."""


def planners(judge: RealisticPhysics) -> dict[str, tuple[str, object]]:
    """The rows: label -> (system, planning physics)."""
    whole = PhysicsRange.from_params({}, RANGE)
    return {
        "(a) realistic, defaults": ("tuned-realistic", RealisticPhysics()),
        "(b) realistic, the range as an interval (robust), `pass_tuned_range.fis`": ("tuned-range", whole),
        "(b') the same with `pass_tuned_realistic.fis`": ("tuned-realistic", whole),
        "(c) paper physics, `pass_tuned.fis`": ("tuned", "paper"),
        "(d) realistic, told the judge's parameters": ("tuned-realistic", judge),
        "(e) realistic, the range's middle as a point": ("tuned-realistic", whole.nominal),
    }


def compare(scenes: int, seed: int, kicks: int) -> dict[tuple[str, str], PolicyStats]:
    """``fuzzy-dynamic`` of every row under every judge, on the same scenes and kicks."""
    out = {}
    for jname, values in JUDGES.items():
        judge = with_values(RealisticPhysics(), values)
        for row, (system, planned) in planners(judge).items():
            start = time.perf_counter()
            report = evaluate_policies(
                scenes,
                seed,
                preset="ssl-a",
                system=fuzzypass.load_system(system),
                kicks=kicks,
                policies=["fuzzy-dynamic"],
                calibration=False,
                physics=judge,
                planned_with=planned,  # type: ignore[arg-type]
            )
            out[(jname, row)] = report.policies["fuzzy-dynamic"]
            print(f"{jname}: {row} ({time.perf_counter() - start:.0f} s)", file=sys.stderr)
    return out


def markdown(rows: dict[tuple[str, str], PolicyStats]) -> str:
    """One table: a row per planner, completion and gain under each judge."""
    judges = list(JUDGES)
    head = "| planned with | " + " | ".join(f"{j}: completed, gain (m)" for j in judges) + " |"
    lines = [head, "|---|" + "---|" * len(judges)]
    for row in dict.fromkeys(r for _, r in rows):
        cells = []
        for j in judges:
            st = rows[(j, row)]
            lo, hi = st.ci95
            cells.append(
                f"{100 * st.completion_rate:.1f}% ({100 * lo:.1f} to {100 * hi:.1f}), {st.expected_gain:.3f}"
            )
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def corner_counts(scenes: int = 200) -> None:
    """Which physics gives the robust grade, and how often slower opponents would grade a pass lower.

    Every candidate of the range's nominal physics (Division A, 11 v 11, seeds ``0..scenes-1``) is
    rated at the nominal physics and with each ball end against the fast opponents (the robust
    rating's corners) and against the slow ones (which it leaves out; ``fuzzypass.physics.ranges``).
    """
    import numpy as np

    from fuzzypass.analysis import robust_pick
    from fuzzypass.model import PAPER
    from fuzzypass.planner import _passers_and_receivers
    from fuzzypass.world import SceneBatch

    nominal = PhysicsRange.from_params({}, RANGE).nominal
    ends = {"fast": JUDGES_FAST, "slow": JUDGES_SLOW}
    ball = [k for k in RANGE if k.startswith("ball.")]
    corners = {
        f"{e}-{side}": with_values(nominal, {**opp, **{k: RANGE[k][i] for k in ball}})
        for i, e in enumerate(("slow carpet", "fast carpet"))
        for side, opp in ends.items()
    }
    for name in ("paper", "tuned", "tuned-realistic", "tuned-range"):
        settings = PAPER.settings(fuzzypass.load_system(name), physics=nominal)
        grades: dict[str, list[np.ndarray]] = {k: [] for k in ("nominal", *corners)}
        for seed in range(scenes):
            batch = SceneBatch.one(fuzzypass.random_scenario(seed, "ssl-a"))
            a, b, _, _ = _passers_and_receivers(batch)
            cands = PAPER.candidates(a, b, batch.field, batch.speeds, settings)
            for key, physics in (("nominal", nominal), *corners.items()):
                at = settings._replace(physics=physics)
                _, g = PAPER.rate(a, batch.opponent_xy, cands, batch.field, batch.speeds, at)
                grades[key].append(g[cands.valid])
        g = {k: np.concatenate(v) for k, v in grades.items()}
        print(f"{name}: {g['nominal'].size} rated candidates")
        for e in ("slow carpet", "fast carpet"):
            d = g[f"{e}-fast"] - g[f"{e}-slow"]
            share = 100 * np.mean(d > 0)
            print(f"  {e}: the slow opponents grade lower for {share:.2f}% (by at most {d.max():.2f})")
        three = np.stack([g["nominal"], g["slow carpet-fast"], g["fast carpet-fast"]])
        kept = np.bincount(robust_pick(three), minlength=3) / three.shape[1]
        least = np.min(three, axis=0)
        robust = np.take_along_axis(three, robust_pick(three)[None], axis=0)[0]
        print(
            f"  robust grade: nominal or a tie {100 * kept[0]:.1f}%, slow carpet {100 * kept[1]:.1f}%, "
            f"fast carpet {100 * kept[2]:.1f}%; above the least of the three for "
            f"{100 * np.mean(robust > least):.1f}% (by {np.mean(robust - least):.2f} on average)"
        )


JUDGES_FAST = {"opponent.v_max": 3.2, "opponent.a_max": 3.5, "delay_opponent": 0.15}
JUDGES_SLOW = {"opponent.v_max": 2.2, "opponent.a_max": 1.5, "delay_opponent": 0.25}


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scenarios", type=int, default=500)
    p.add_argument("--seed", type=int, default=2027)
    p.add_argument("--kicks", type=int, default=20)
    p.add_argument("--corners", action="store_true", help="only count which corner grades least (200 scenes)")
    args = p.parse_args()
    if args.corners:
        corner_counts()
        return 0
    print(
        f"{args.scenarios} scenes of ssl-a (11 v 11), seed {args.seed}, {args.kicks} kicks a pass, "
        "fuzzy-dynamic; 95% intervals over scenes\n"
    )
    print(markdown(compare(args.scenarios, args.seed, args.kicks)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

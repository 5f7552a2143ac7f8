"""Planning with measured physics against planning with the truth (the README's measured-physics table).

For two fields at opposite ends of the league's range, a synthetic log with known physics
(:func:`fuzzypass.world.sources.ssl_kicks.write_physics_log`, 20 kicks, Division A) is measured
(:func:`fuzzypass.estimation.estimate_logs`), and ``fuzzy-dynamic`` with ``--fis`` (default
``tuned-range``, what ``--physics measured`` plans with when no system is given) is judged by
the true physics on the same held-out scenes, planned with the true parameters, with the
estimate as a :class:`~fuzzypass.physics.PhysicsRange` over its intervals (what ``--physics
measured`` plans with), and with the estimate's values as a point.

    python scripts/measured_comparison.py --scenarios 500 --seed 2027
    python scripts/measured_comparison.py --scenarios 500 --seed 2027 --fis tuned-realistic
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile

import fuzzypass
from fuzzypass.estimation import estimate_logs
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.physics import BallModel, PhysicsRange, RealisticPhysics, RobotModel
from fuzzypass.world.sources.ssl_kicks import write_physics_log

FIELDS = {
    "slow carpet, fast opponents": {
        "ball": BallModel(-3.9, -0.40, 0.64),
        "ours": RobotModel(a_max=3.0, v_max=3.0),
        "theirs": RobotModel(a_max=3.5, v_max=3.2),
        "delay_opponent": 0.15,
    },
    "fast carpet, slow opponents": {
        "ball": BallModel(-2.8, -0.26, 0.70),
        "ours": RobotModel(a_max=3.0, v_max=3.0),
        "theirs": RobotModel(a_max=1.5, v_max=2.2),
        "delay_opponent": 0.25,
    },
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenarios", type=int, default=500)
    ap.add_argument("--seed", type=int, default=2027)
    ap.add_argument("--log-seed", type=int, default=11)
    ap.add_argument("--fis", default="tuned-range", help="the system planned with (a shipped name or a path)")
    args = ap.parse_args()
    system = fuzzypass.load_system(args.fis)
    print("| field | planned with | completed | expected gain (m) |\n|---|---|---|---|")
    for name, truth in FIELDS.items():
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "k.log")
            log = write_physics_log(path, **truth, seed=args.log_seed, preset="ssl-a")
            est = estimate_logs([log.path], team="yellow")
        true = dataclasses.replace(
            RealisticPhysics(),
            ball=truth["ball"],
            robot=truth["ours"],
            opponent=truth["theirs"],
            delay_opponent=truth["delay_opponent"],
        )
        plans = {
            "the true parameters": true,
            f"the estimate as a range ({est.samples.get('kicks', 0)} kicks)": PhysicsRange.from_params(
                est.params, est.interval
            ),
            "the estimate's values": est.physics(),
        }
        for label, planned in plans.items():
            r = evaluate_policies(
                args.scenarios,
                args.seed,
                preset="ssl-a",
                system=system,
                policies=["fuzzy-dynamic"],
                calibration=False,
                physics=true,
                planned_with=planned,
            ).policies["fuzzy-dynamic"]
            print(f"| {name} | {label} | {r.completion_rate:.1%} | {r.expected_gain:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

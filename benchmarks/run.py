"""fuzzypass benchmarks: figures and ratios, printed (``make bench``).

Timings are medians of repeated runs on this machine; nothing here asserts a
speed. The issue-14 targets (engine, plan, grade_map, evaluate, fis eval) and
their ratios to the baseline commit are in ``benchmarks/speed.py``, which
``make bench`` runs first. Run ``python benchmarks/run.py --help`` for options.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import fuzzypass
from fuzzypass.memory import keep_freed_memory
from fuzzypass.model import PAPER as MODEL


def median_time(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def bench_plan(preset: str, scenes: int) -> float:
    sc = [fuzzypass.random_scenario(i, preset) for i in range(scenes)]
    fuzzypass.plan(sc[0])
    times = []
    for s in sc:
        t = time.perf_counter()
        fuzzypass.plan(s)
        times.append(time.perf_counter() - t)
    med = statistics.median(times)
    p95 = float(np.percentile(times, 95))
    n_recv = len(sc[0].team_ids) - 1
    print(
        f"plan    {preset:<6} {len(sc[0].team_ids)}v{len(sc[0].opponent_ids)} ({n_recv} receivers x 66 candidates, dynamic): "
        f"median {med * 1e3:.3f} ms, p95 {p95 * 1e3:.3f} ms over {scenes} scenes"
    )
    return med


def bench_plan_physics(preset: str, scenes: int) -> None:
    """plan() under realistic physics against the paper's, on the same scenes (target: at most 2x)."""
    sc = [fuzzypass.random_scenario(i, preset) for i in range(scenes)]
    for physics in ("paper", "realistic"):
        fuzzypass.plan(sc[0], physics=physics)
    times: dict[str, list[float]] = {"paper": [], "realistic": []}
    for s in sc:  # interleaved, so that both see the same machine state
        for physics, out in times.items():
            t = time.perf_counter()
            fuzzypass.plan(s, physics=physics)
            out.append(time.perf_counter() - t)
    paper, realistic = statistics.median(times["paper"]), statistics.median(times["realistic"])
    ratio = realistic / paper
    print(
        f"plan    {preset:<6} physics: paper median {paper * 1e3:.3f} ms, realistic median "
        f"{realistic * 1e3:.3f} ms, ratio {ratio:.2f}x (target <= 2x: {'met' if ratio <= 2.0 else 'NOT met'}) "
        f"over {scenes} scenes"
    )


def best_interleaved(scenes: list, ways: dict[str, Callable[[Any], Any]], rounds: int) -> dict[str, float]:
    """Each way's best round's mean time per scene: every round runs every way on every scene, interleaved.

    ``ways`` maps a name to a call on one scene; each is run once on the first scene first (warm-up).
    """
    for call in ways.values():
        call(scenes[0])
    best = dict.fromkeys(ways, float("inf"))
    for _ in range(rounds):
        total = dict.fromkeys(ways, 0.0)
        for s in scenes:
            for name, call in ways.items():
                t = time.perf_counter()
                call(s)
                total[name] += time.perf_counter() - t
        best = {name: min(best[name], total[name] / len(scenes)) for name in ways}
    return best


def bench_plan_range(scenes: int = 200, rounds: int = 5, system: str = "paper") -> float:
    """Realistic plan() 11 v 11 (ssl-a, seeds 0..scenes-1) without and with an interval (target: < 2x).

    Each round plans every scene with each physics (interleaved by scene); a figure is the best
    round's mean time per plan. ``system``: the fuzzy system planned with (a shipped name).
    """
    from fuzzypass.physics import PhysicsRange, RealisticPhysics
    from fuzzypass.physics.ranges import LEAGUE_RANGE

    sc = [fuzzypass.random_scenario(i, "ssl-a") for i in range(scenes)]
    physics = {
        "realistic": RealisticPhysics(),
        "with the interval": PhysicsRange.from_params({}, LEAGUE_RANGE),
    }
    fis = fuzzypass.load_system(system)
    best = best_interleaved(
        sc,
        {name: (lambda s, ph=ph: fuzzypass.plan(s, fis, physics=ph)) for name, ph in physics.items()},
        rounds,
    )
    plain, robust = best["realistic"], best["with the interval"]
    ratio = robust / plain
    print(
        f"plan    ssl-a  11v11 {system}: realistic {plain * 1e3:.3f} ms, with the league's range as an interval "
        f"(robust: 2 corners) {robust * 1e3:.3f} ms, ratio {ratio:.2f}x (target < 2x: "
        f"{'met' if ratio < 2.0 else 'NOT met'}), best of {rounds} rounds of {scenes} scenes"
    )
    return ratio


def bench_plan_chips(scenes: int = 300, rounds: int = 5) -> float:
    """Realistic plan() 11 v 11 with the shot and chips against the plain plan (the issue's target: < 1.5x).

    Seeds 0..scenes-1 of ssl-a; each round plans every scene three ways (plain, with the shot,
    with the shot and chips; interleaved by scene); a figure is the best round's mean time per
    plan. The target compares the decision with chips and the shot to the same decision without
    them; the shot-only figure says how much of it is the chips'.
    """
    sc = [fuzzypass.random_scenario(i, "ssl-a") for i in range(scenes)]
    ways = {"plain": (False, False), "with the shot": (True, False), "with the shot and chips": (True, True)}
    best = best_interleaved(
        sc,
        {
            name: (lambda s, sh=sh, ch=ch: fuzzypass.plan(s, physics="realistic", shots=sh, chips=ch))
            for name, (sh, ch) in ways.items()
        },
        rounds,
    )
    plain, shot, chip = best["plain"], best["with the shot"], best["with the shot and chips"]
    ratio = chip / plain
    print(
        f"plan    ssl-a  11v11 realistic: plain {plain * 1e3:.3f} ms, with the shot {shot * 1e3:.3f} ms, "
        f"with the shot and chips {chip * 1e3:.3f} ms, ratio to plain {ratio:.2f}x (target < 1.5x: "
        f"{'met' if ratio < 1.5 else 'NOT met'}; the chips alone {chip / shot:.2f}x), "
        f"best of {rounds} rounds of {scenes} scenes"
    )
    return ratio


def bench_plan_shots(scenes: int = 300, rounds: int = 5) -> float:
    """Realistic plan() 11 v 11 (ssl-a, seeds 0..scenes-1) with and without the shot (target: < 1.5x).

    Each round plans every scene both ways (interleaved by scene); a figure is the best round's
    mean time per plan.
    """
    sc = [fuzzypass.random_scenario(i, "ssl-a") for i in range(scenes)]
    ways = {"passes": False, "with the shot": True}
    best = best_interleaved(
        sc,
        {
            name: (lambda s, sh=sh: fuzzypass.plan(s, physics="realistic", shots=sh))
            for name, sh in ways.items()
        },
        rounds,
    )
    plain, shot = best["passes"], best["with the shot"]
    ratio = shot / plain
    print(
        f"plan    ssl-a  11v11 realistic: passes {plain * 1e3:.3f} ms, with the shot {shot * 1e3:.3f} ms, "
        f"ratio {ratio:.2f}x (target < 1.5x: {'met' if ratio < 1.5 else 'NOT met'}), "
        f"best of {rounds} rounds of {scenes} scenes"
    )
    return ratio


def bench_decide_physics(scenes: int) -> None:
    """decide() over one batch under both physics (the planner part of an evaluation)."""
    batch = fuzzypass.random_scenes(0, scenes)
    for physics in ("paper", "realistic"):
        fuzzypass.decide(batch[:10], physics=physics)
    t = {
        ph: median_time(lambda ph=ph: fuzzypass.decide(batch, physics=ph), 3) for ph in ("paper", "realistic")
    }
    print(
        f"decide  paper  {scenes} scenes in one batch: paper {scenes / t['paper']:,.0f} scenes/s, "
        f"realistic {scenes / t['realistic']:,.0f} scenes/s (ratio {t['realistic'] / t['paper']:.2f}x)"
    )


def skfuzzy_evaluator() -> Callable[[np.ndarray], np.ndarray]:
    """The paper's system built with scikit-fuzzy's control API, one compute() per row."""
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    system = fuzzypass.load_system("paper")
    ants = []
    for var in system.inputs:
        lo, hi = var.range
        a = ctrl.Antecedent(np.linspace(lo, hi, 181), var.name)
        for t in var.terms:
            fn = fuzz.trapmf if t.kind == "trapmf" else fuzz.trimf
            a[t.name] = fn(a.universe, list(t.params))
        ants.append(a)
    out_var = system.outputs[0]
    cons = ctrl.Consequent(np.linspace(*out_var.range, 101), out_var.name, defuzzify_method="centroid")
    for t in out_var.terms:
        cons[t.name] = fuzz.trimf(cons.universe, list(t.params))
    rules = []
    for r in system.rules:
        expr = None
        for a, idx, var in zip(ants, r.antecedent, system.inputs, strict=True):
            if idx == 0:
                continue
            term = a[var.terms[int(idx) - 1].name]
            expr = term if expr is None else expr & term
        rules.append(ctrl.Rule(expr, cons[out_var.terms[int(r.consequent[0]) - 1].name]))
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)

    def evaluate(x: np.ndarray) -> np.ndarray:
        out = np.empty(len(x))
        for i, row in enumerate(x):  # what a scikit-fuzzy user writes: one compute() per pass
            for name, v in zip(MODEL.input_names, row, strict=True):
                sim.input[name] = float(v)
            sim.compute()
            out[i] = sim.output[out_var.name]
        return out

    return evaluate


def bench_vs_skfuzzy(preset: str, scenes: int, ours: float) -> None:
    try:
        sk = skfuzzy_evaluator()
    except ImportError:
        print("scikit-fuzzy not installed (pip install 'fuzzypass[bench]'): comparison skipped")
        return
    from fuzzypass.geometry import candidate_points, clip_inputs, pass_inputs

    times = []
    for i in range(scenes):
        s = fuzzypass.random_scenario(i, preset)
        t = time.perf_counter()
        a = s.possessor_xy
        _, b = s.receivers
        cand = candidate_points(a, b, s.speeds.k, MODEL.radii, MODEL.angles)
        valid = s.field.contains(cand)
        valid[:, 0] = True
        x = clip_inputs(pass_inputs(a, cand[valid], s.opponent_xy, s.field.goal, s.speeds.k), MODEL.universes)
        grades = np.full(valid.shape, -np.inf)
        grades[valid] = sk(x)
        grades.max(axis=1).argmax()
        times.append(time.perf_counter() - t)
    med = statistics.median(times)
    print(
        f"plan    {preset:<6} same decisions with scikit-fuzzy as the evaluator: median {med * 1e3:.0f} ms "
        f"over {scenes} scenes -> fuzzypass is {med / ours:,.0f}x faster"
    )


def bench_evaluate(scenes: int) -> None:
    from fuzzypass.evaluation import evaluate_policies
    from fuzzypass.simulate import simulate_kicks
    from fuzzypass.world import Field, Speeds

    rng = np.random.default_rng(0)
    n = 20_000
    a = rng.uniform([-7, -4.5], [7, 4.5], size=(n, 2))
    b = rng.uniform([-7, -4.5], [7, 4.5], size=(n, 2))
    o = rng.uniform([-7, -4.5], [7, 4.5], size=(n, 5, 2))
    e = rng.normal(0, np.radians(2), size=(n, 20))
    f, sp = Field(15, 10, 1.8), Speeds()
    t = median_time(lambda: simulate_kicks(a, b, b, o, f, sp, e), 5)
    print(f"kick simulations (5 opponents each): {n * 20 / t / 1e6:.2f} million kicks/s")
    # issue 11: the same under realistic physics (target: evaluate at 1,000 scenes/s or more)
    target = 1000.0
    evaluate_policies(200, 0, policies=["fuzzy-dynamic"], calibration=False, physics="realistic")
    t = median_time(
        lambda: evaluate_policies(
            scenes, 1, policies=["fuzzy-dynamic"], calibration=False, physics="realistic"
        ),
        3,
    )
    print(
        f"evaluate fuzzy-dynamic, realistic 5v5, 20 kicks a pass: {scenes / t:,.0f} scenes/s "
        f"({scenes} scenes in {t:.2f} s; target {target:,.0f} scenes/s, ratio {scenes / t / target:.2f})"
    )
    t = median_time(lambda: simulate_kicks(a, b, b, o, f, sp, e, physics="realistic"), 3)
    print(f"kick simulations, realistic (5 opponents each): {n * 20 / t / 1e6:.2f} million kicks/s")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenes", type=int, default=1000, help="scenes per planner benchmark")
    ap.add_argument("--sk-scenes", type=int, default=3, help="scenes for the scikit-fuzzy comparison")
    ap.add_argument("--eval-scenes", type=int, default=10_000, help="scenes for the evaluate benchmark")
    ap.add_argument("--live-seconds", type=float, default=10.0, help="length of the live latency run")
    ap.add_argument("--no-tuning", action="store_true", help="leave glibc's malloc settings alone")
    ap.add_argument("--range-only", action="store_true", help="only the robust plan's cost (an interval)")
    ap.add_argument("--shots-only", action="store_true", help="only the shot's cost (plan --shots)")
    ap.add_argument("--chips-only", action="store_true", help="only the chips' cost (plan --shots --chips)")
    args = ap.parse_args()
    if args.shots_only:
        bench_plan_shots()
        return 0
    if args.chips_only:
        bench_plan_chips()
        return 0
    if args.range_only:
        bench_plan_range()
        bench_plan_range(system="tuned-realistic")
        return 0
    tuned = False if args.no_tuning else keep_freed_memory()
    print(
        f"fuzzypass {fuzzypass.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
        f"{platform.machine()}, malloc tuning {'on' if tuned else 'off'}"
    )
    for preset in ("paper", "ssl-a"):
        ours = bench_plan(preset, args.scenes)
        if args.sk_scenes > 0:
            bench_vs_skfuzzy(preset, args.sk_scenes, ours)
        bench_plan_physics(preset, args.scenes)
    bench_plan_range()
    bench_plan_range(system="tuned-realistic")
    bench_plan_shots()
    bench_plan_chips()
    bench_decide_physics(2000)
    bench_evaluate(args.eval_scenes)
    # issue 12: live games (loopback only)
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import live

    live.bench_replay()
    live.bench_live(args.live_seconds)
    live.bench_floods()  # issue 28: floods beside the game
    # issue 13: the games page's server side (seeking in a recorded game, the live stream)
    live.bench_seek()
    live.bench_stream(6, 2)  # the live game of the page tests (tests/loopback.py)
    live.bench_stream()
    return 0


if __name__ == "__main__":
    sys.exit(main())

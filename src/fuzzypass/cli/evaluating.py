"""``fuzzypass evaluate``: pass policies compared on random scenes (completion, gain, calibration).

One physics plans and judges every pass, or ``--physics both`` runs each, and
each planned with the other's, and prints the cross table. The results are a
table (or JSON) with each policy's completed, intercepted, out, blocked and
illegal shares (stopped too under realistic physics), and ``--report DIR``
writes the Markdown report with plots.

Example:
    >>> from fuzzypass.cli.options import CommandParser
    >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    >>> add_evaluate_parser(sub)
    >>> sub.choices["evaluate"].parse_args([]).scenarios
    1000
"""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TextIO

from fuzzypass.cli.game_options import require_ssl
from fuzzypass.cli.options import (
    MAX_KICKS,
    MAX_SCENES,
    MAX_SEED,
    Streams,
    UsageError,
    add_jobs,
    add_model,
    add_physics_params,
    add_ray,
    check_ray,
    cluster_failed,
    float_in,
    given_params,
    int_in,
    join_ray,
    model_of,
    physics_file,
    physics_params,
    presets_text,
    with_params,
)
from fuzzypass.cli.pass_systems import plan_system
from fuzzypass.fuzzy import PASS_SYSTEMS

if TYPE_CHECKING:
    from fuzzypass.evaluation import EvaluationReport
    from fuzzypass.physics import Physics

__all__ = ["add_evaluate_parser"]

MAX_KICK_SIGMA = 45.0
"""Largest kick direction error of ``evaluate``, degrees."""


def _progress(total: int, what: str, err: TextIO) -> tuple[Callable[[int], None], Callable[[], None]]:
    """A progress bar on ``err`` that shows itself after a second, on a terminal only (tqdm)."""
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm ships with the tune extra
        return (lambda n: None), (lambda: None)
    quiet = not (hasattr(err, "isatty") and err.isatty())  # no bar in logs and pipes
    bar = tqdm(total=total, desc=what, unit="scene", delay=1.0, file=err, leave=False, disable=quiet)
    return bar.update, bar.close


def _policy_names(text: str | None) -> list[str] | None:
    """The policies of ``--policies a,b`` (``None``: every one)."""
    from fuzzypass.policies import select_policies

    if not text:
        return None
    try:
        return list(select_policies([n.strip() for n in text.split(",") if n.strip()]))
    except ValueError as exc:
        raise UsageError(f"--policies: {exc}") from None


def _runs(args: argparse.Namespace) -> list[tuple[str, str]]:
    """The runs as (planned with, judged with): one physics, or both and the cross table."""
    if args.physics != "both":
        return [(args.physics, args.physics)]
    if args.report:
        raise UsageError("--report: takes one physics (--physics paper or realistic), not both")
    # each model on its own, then the cross table
    return [("paper", "paper"), ("realistic", "realistic"), ("paper", "realistic"), ("realistic", "paper")]


def _named_physics(args: argparse.Namespace) -> dict[str, Physics]:
    """Every physics by name, the realistic one with the ``--physics-param`` values."""
    from fuzzypass.physics import PHYSICS

    params = given_params(args)
    if params and args.physics == "paper":
        with_params(PHYSICS["paper"], params)
    return {name: with_params(ph, params) if name != "paper" else ph for name, ph in PHYSICS.items()}


def _judge(args: argparse.Namespace, named: dict[str, Physics]) -> Physics | None:
    """The judge of ``--judge-param``: realistic physics, the planner's nominal values with these set.

    ``None`` without ``--judge-param`` (each run's own physics judges). Planning with the paper's
    physics, the values are set on the realistic defaults (``--physics-param`` is refused there).

    Raises:
        UsageError: With ``--physics both``, an interval (a judge plays one physics), or a bad key
            or value, naming it.
    """
    from fuzzypass.physics import PHYSICS, PhysicsRange

    if not args.judge_param:
        return None
    if args.physics == "both":
        raise UsageError("--judge-param: takes one planning physics (--physics paper or realistic), not both")
    params = physics_params(args.judge_param, "--judge-param")
    for key, value in params.items():
        if isinstance(value, tuple):
            raise UsageError(
                f"--judge-param {key}: a judge plays one physics: give KEY=VALUE, not an interval"
            )
    planned = named[args.physics]
    base = planned.nominal if isinstance(planned, PhysicsRange) else planned
    if base.name == "paper":
        base = PHYSICS["realistic"]
    return with_params(base, params, "--judge-param")


def _planner(args: argparse.Namespace) -> Physics | None:
    """The planner's physics of ``--plan-from``: realistic, the file's values; ``None`` without it.

    Raises:
        UsageError: With ``--physics both`` or ``paper``, or a file ``--physics-from`` would refuse.
    """
    from fuzzypass.physics import PHYSICS

    if args.plan_from is None:
        return None
    if args.physics != "realistic":
        raise UsageError(
            f"--plan-from: plans with realistic physics: add --physics realistic (got {args.physics})"
        )
    return with_params(PHYSICS["realistic"], physics_file(args.plan_from, "--plan-from"), "--plan-from")


def _tracks_checked(args: argparse.Namespace, runs: list[tuple[str, str]]) -> list[Any] | None:
    """The list ``--tracks`` gathers the rSim judge's tracks in, or ``None`` without it.

    Raises:
        UsageError: Without ``--judge rsim``, with ``--physics both``, without the ``ssl`` extra,
            or a folder that does not exist, naming it.
    """
    if args.tracks is None:
        return None
    if args.judge != "rsim":
        raise UsageError("--tracks: records what rSim played: add --judge rsim")
    if len(runs) > 1:
        raise UsageError("--tracks: takes one physics (--physics paper or realistic), not both")
    require_ssl()
    folder = os.path.dirname(os.path.abspath(args.tracks))
    if not os.path.isdir(folder):
        raise UsageError(f"--tracks {args.tracks}: no such folder: {folder}")
    return []


def _write_tracks(args: argparse.Namespace, tracks: list[Any], judged: Physics) -> None:
    """Write the rSim judge's tracks to ``--tracks`` (atomically), each team's sprints first.

    Raises:
        UsageError: The file cannot be written, naming it.
    """
    from fuzzypass.rsim_judge import STEP_MS, sprints
    from fuzzypass.rsim_tracks import write_tracks
    from fuzzypass.world import FIELD_PRESETS, Speeds

    preset = FIELD_PRESETS[args.preset]
    runs = sprints(judged, preset.field, Speeds())
    try:
        write_tracks(args.tracks, [runs, *tracks], preset.field, STEP_MS, seed=args.seed)
    except OSError as exc:
        raise UsageError(f"--tracks {args.tracks}: cannot write ({exc.strerror or exc})") from None


def _cmd_evaluate(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.cluster import ClusterError
    from fuzzypass.evaluation import evaluate_policies
    from fuzzypass.rsim_judge import RsimMissing
    from fuzzypass.world import ScenarioError

    check_ray(args)
    model = model_of(args)
    system = plan_system(args.fis, model, io)
    names = _policy_names(args.policies)
    runs = _runs(args)
    named = _named_physics(args)
    judge = _judge(args, named)
    plan = _planner(args)
    tracks = _tracks_checked(args, runs)
    join_ray(args)
    update, close = _progress(args.scenarios * len(runs), "evaluate", io.err)
    common: dict[str, Any] = {
        "preset": args.preset,
        "players": args.players,
        "system": system,
        "kicks": args.kicks,
        "penalty": args.penalty,
        "kick_sigma_deg": args.kick_sigma,
        "policies": names,
        "progress": update,
        "model": model,
        "judge": args.judge,
    }
    if args.shots:
        common.update(shots=True, goal_gain=args.goal_gain)
    elif args.goal_gain is not None:
        raise UsageError("--goal-gain: takes --shots (without shots nothing scores)")
    if args.chips:
        if args.physics != "realistic":
            raise UsageError(
                "--chips: needs --physics realistic "
                f"(the paper's physics has no chip; got --physics {args.physics})"
            )
        common.update(chips=True)
    try:
        reports = [
            evaluate_policies(
                args.scenarios,
                args.seed,
                **common,
                physics=named[judged] if judge is None else judge,
                planned_with=named[planned] if plan is None else plan,
                jobs=args.jobs,
                ray=args.ray,
                tracks=tracks,
            )
            for planned, judged in runs
        ]
    except RsimMissing as exc:
        raise UsageError(f"--judge rsim: {exc}") from None
    except (ScenarioError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    except ClusterError as exc:
        return cluster_failed(exc, io)
    finally:
        close()
    if tracks is not None:
        _write_tracks(args, tracks, named[runs[0][1]] if judge is None else judge)
    if len(reports) > 1:
        _write_evaluations(reports, args.json, io.out)
        return 0
    _write_evaluation(reports[0], args.json, io.out)
    if args.report:
        _write_report(reports[0], args)
    return 0


def _write_evaluation(report: EvaluationReport, as_json: bool, out: TextIO) -> None:
    """One run's results: its JSON, or the header, the policy table, stopped balls and calibration."""
    if as_json:
        out.write(json.dumps(report.to_dict(), allow_nan=False) + "\n")
        return
    from fuzzypass.report import policy_table

    st = report.settings
    out.write(
        f"{st['scenarios']} scenes ({st['preset']}, {st['players']} per side), {st['kicks']} kicks "
        f"per pass, seed {st['seed']}, system {st['system']!r}{_physics_note(st)}\n\n"
        f"{policy_table(report)}\n"
    )
    _write_stopped(report, out)
    if report.calibration:
        out.write("\ncalibration (grade bin: candidates, completion):\n")
        for b in report.calibration:
            if b.count:
                out.write(f"  {b.low:>4g}-{b.high:<4g} {b.count:>9} {100 * b.completion:6.1f}%\n")


def _write_report(report: EvaluationReport, args: argparse.Namespace) -> None:
    """``--report DIR``: the Markdown report with plots, naming the command that made it."""
    from fuzzypass.report import write_report

    command = "fuzzypass " + " ".join(args.argv) if args.argv[:1] == ["evaluate"] else "fuzzypass evaluate"
    try:
        write_report(report, args.report, command=command)
    except OSError as exc:
        raise UsageError(f"{args.report}: cannot write the report ({exc.strerror or exc})") from None


def _physics_note(settings: dict[str, Any]) -> str:
    """``, physics ...`` of an evaluation's header line ("" under the paper's physics)."""
    if settings.get("judge") == "rsim":
        limits, kicks = settings.get("physics", "paper"), settings.get("planned_with", "paper")
        return (
            f", judged in rSim ({settings['rsim_step_ms']} ms steps, {limits} physics' robots, "
            f"kicked at the {kicks} planner's speeds)"
        )
    if "physics" not in settings:
        return ""
    note = f", judged with {settings['physics']} physics"
    if settings["planned_with"] != settings["physics"]:
        note += f", planned with {settings['planned_with']} physics"
    elif "planned_parameters" in settings:  # the same model, other parameters (--judge-param)
        over = " over an interval" if "interval" in settings["planned_parameters"] else ""
        note += f", planned with other {settings['planned_with']} parameters{over}"
    return note


def _write_stopped(report: EvaluationReport, out: TextIO) -> None:
    """The share of balls that stopped untouched, per policy (realistic physics only)."""
    stopped = {n: s.stopped_rate for n, s in report.policies.items() if s.stopped_rate is not None}
    if stopped:
        out.write("stopped untouched: " + ", ".join(f"{n} {100 * r:.1f}%" for n, r in stopped.items()) + "\n")


def _judged(report: EvaluationReport) -> str:
    physics = str(report.settings.get("physics", "paper"))
    return f"rSim ({physics} limits)" if report.settings.get("judge") == "rsim" else physics


def _planned(report: EvaluationReport) -> str:
    return str(report.settings.get("planned_with", "paper"))


def _write_evaluations(reports: list[EvaluationReport], as_json: bool, out: TextIO) -> None:
    """``evaluate --physics both``: each model's table, then the cross table.

    The cross table has every run: planned and judged with the same physics,
    and planned with one and judged with the other.
    """
    from fuzzypass.report import policy_table

    if as_json:
        out.write(json.dumps({"runs": [r.to_dict() for r in reports]}, allow_nan=False) + "\n")
        return
    st = reports[0].settings
    out.write(
        f"{st['scenarios']} scenes ({st['preset']}, {st['players']} per side), {st['kicks']} kicks "
        f"per pass, seed {st['seed']}, system {st['system']!r}\n"
    )
    for r in reports[:2]:
        out.write(f"\nplanned with {_planned(r)} physics, judged with {_judged(r)}\n{policy_table(r)}\n")
        _write_stopped(r, out)
    out.write("\ncross table: completed / expected gain (m), by planning and judging physics\n")
    heads = [f"planned {_planned(r)}, judged {_judged(r)}" for r in reports]
    out.write("| policy | " + " | ".join(heads) + " |\n|---|" + "---|" * len(reports) + "\n")
    for name in reports[0].policies:
        stats = [r.policies[name] for r in reports]
        cells = [f"{100 * st.completion_rate:.1f}% / {st.expected_gain:.2f}" for st in stats]
        out.write(f"| {name} | " + " | ".join(cells) + " |\n")
    planned = {_planned(r) for r in reports}
    if planned == {"paper"}:
        out.write("(the planner has no realistic physics yet: every run was planned with the paper's)\n")


def _add_shot_options(p: argparse.ArgumentParser) -> None:
    """``--shots`` and ``--goal-gain``."""
    from fuzzypass.world import MAX_MAGNITUDE

    p.add_argument(
        "--shots",
        action="store_true",
        help="the fuzzy policies plan with shots and shoot when the shot grades at least as well as "
        "the best pass; the table adds shots, goals, shot share and goal rate",
    )
    p.add_argument(
        "--goal-gain",
        type=float_in(0.0, MAX_MAGNITUDE),
        default=None,
        help="what a goal is worth in metres of progress, with --shots (default: the field's length)",
    )


def _add_chip_option(p: argparse.ArgumentParser) -> None:
    """``--chips``."""
    p.add_argument(
        "--chips",
        action="store_true",
        help="the fuzzy policies plan with chips and chip when a chip grades better than the best pass "
        "(and the shot); realistic physics only; the table adds chips, chip share and chip completion",
    )


def _add_judge_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--judge",
        choices=("fuzzypass", "rsim"),
        default="fuzzypass",
        help="who plays the kicks: fuzzypass's simulator, or rSim (the sim extra: pip install "
        "'fuzzypass[sim]'; --preset ssl-a or ssl-b, passes only, no calibration) (default fuzzypass)",
    )
    p.add_argument(
        "--plan-from",
        metavar="FILE",
        default=None,
        help='plan with the physics fuzzypass physics --json measured (its "params" on realistic '
        "physics), while --physics and --physics-param judge: e.g. rSim's ball measured from --tracks",
    )
    p.add_argument(
        "--tracks",
        metavar="LOG",
        default=None,
        help="with --judge rsim: write every kick rSim played (the ball and the robots, step by step) "
        "as a league log (.log or .log.gz), for fuzzypass physics LOG --team blue",
    )


def add_evaluate_parser(sub: Any) -> None:
    """Add ``evaluate`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_evaluate_parser(sub)
        >>> sub.choices["evaluate"].parse_args(["--physics", "both"]).physics
        'both'
    """
    from fuzzypass.model import PAPER
    from fuzzypass.world import CUSTOM_MAX_PLAYERS, DEFAULT_PRESET, MAX_MAGNITUDE, MIN_PLAYERS

    p = sub.add_parser(
        "evaluate", help="compare pass policies on random scenes (completion, gain, calibration)"
    )
    p.add_argument(
        "--scenarios",
        type=int_in(1, MAX_SCENES),
        default=1000,
        help=f"random scenes, 1..{MAX_SCENES} (default 1000)",
    )
    p.add_argument("--seed", type=int_in(0, MAX_SEED), default=0, help="seed of scenes and kicks (default 0)")
    p.add_argument("--preset", default=DEFAULT_PRESET, help=f"field preset: {presets_text()}")
    p.add_argument(
        "--players",
        type=int_in(MIN_PLAYERS, CUSTOM_MAX_PLAYERS),
        default=None,
        help="players per side (default: the preset's)",
    )
    p.add_argument(
        "--fis",
        default=None,
        help=f"system of the fuzzy policies (default: the model's): {', '.join(PASS_SYSTEMS)} or a path "
        "(a .fis may be interval type-2)",
    )
    p.add_argument(
        "--kicks", type=int_in(1, MAX_KICKS), default=20, help=f"kicks per pass, 1..{MAX_KICKS} (default 20)"
    )
    p.add_argument(
        "--penalty",
        type=float_in(-MAX_MAGNITUDE, MAX_MAGNITUDE),
        default=3.0,
        help="turnover penalty in metres (default 3)",
    )
    p.add_argument(
        "--kick-sigma",
        type=float_in(0.0, MAX_KICK_SIGMA),
        default=None,
        help=f"kick direction error, degrees (default {PAPER.kick_sigma_deg:g})",
    )
    p.add_argument("--policies", default=None, help="comma-separated subset (default: all)")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--report", metavar="DIR", help="write a Markdown report with plots into DIR")
    p.add_argument(
        "--physics",
        choices=("paper", "realistic", "both"),
        default="paper",
        help="physics that plans and judges the passes; both: each, and the cross table (default paper)",
    )
    _add_shot_options(p)
    _add_chip_option(p)
    add_physics_params(p)
    p.add_argument(
        "--judge-param",
        action="append",
        metavar="KEY=VALUE",
        default=None,
        help="judge with realistic physics whose KEY is VALUE (repeatable; the keys of --physics-param): "
        "the planner's nominal values with these set, while the planner plans with --physics and "
        "--physics-param, e.g. an interval of them; not with --physics both",
    )
    _add_judge_option(p)
    add_model(p)
    add_jobs(p, "runs of 300 scenes or more (the same report whatever N)")
    add_ray(p, "play the scene chunks")
    p.set_defaults(handler=_cmd_evaluate)

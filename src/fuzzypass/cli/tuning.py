"""``fuzzypass tune``: the membership functions (and rules) tuned with CMA-ES on simulated passes.

Every file option is checked before any work: ``--out`` names a ``.fis`` file
in a writable folder, and the checkpoint (``--checkpoint``, by default
``OUT.ckpt``) is a file in one too. The best system so far is in ``--out``
after every generation; Ctrl-C says so (exit status 130). After training, the
start and the tuned system are compared on held-out scenes. With ``--shots`` the
policy the objective plays may shoot (a goal worth ``--goal-gain``, the field's length by
default), in training and on the held-out scenes, whose rows then say how often each
system shot and scored.

Example:
    >>> from fuzzypass.cli.options import CommandParser
    >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    >>> add_tune_parser(sub)
    >>> sub.choices["tune"].parse_args(["--out", "t.fis"]).generations
    30
"""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING, Any

from fuzzypass.cli.options import (
    MAX_KICKS,
    MAX_SCENES,
    Streams,
    UsageError,
    add_model,
    add_physics_params,
    add_ray,
    check_ray,
    cluster_failed,
    float_in,
    int_in,
    join_ray,
    model_of,
    physics_of,
    physics_params,
    presets_text,
    with_params,
)
from fuzzypass.cli.pass_systems import plan_system
from fuzzypass.fuzzy.text import printable
from fuzzypass.parallel import MAX_JOBS

if TYPE_CHECKING:
    from fuzzypass.physics import Physics
    from fuzzypass.tallies import PolicyStats
    from fuzzypass.tune import Generation

__all__ = ["add_tune_parser"]

MAX_GENERATIONS = 10_000
"""Most CMA-ES generations."""
MAX_POPSIZE = 1_000
"""Largest CMA-ES population."""
MAX_WORKERS = MAX_JOBS
"""Most ``--jobs`` (``--workers``) of ``tune``."""
MAX_TUNE_SEED = 2**32 - 2
"""CMA-ES seeds numpy's legacy generator with ``seed + 1``, which stops at 2**32 - 1."""


def _check_out(out: str) -> None:
    """``--out``: a file (not a folder) in a folder that exists and is writable."""
    folder = os.path.dirname(os.path.abspath(out))
    if os.path.isdir(out):
        raise UsageError(f"{out}: is a folder; --out names the .fis file to write")
    if not os.path.isdir(folder):
        raise UsageError(f"{out}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise UsageError(f"{out}: folder {folder} is not writable")


def _checkpoint_of(args: argparse.Namespace) -> str:
    """The checkpoint file (``--checkpoint``, else ``OUT.ckpt``), checked; with ``--resume`` it exists."""
    checkpoint: str = args.checkpoint or args.out + ".ckpt"
    if args.resume and not os.path.isfile(checkpoint):
        raise UsageError(f"--resume: there is no checkpoint {checkpoint} to resume from")
    if os.path.isdir(checkpoint):
        raise UsageError(f"--checkpoint {checkpoint}: is a folder; it names the checkpoint file")
    ckpt_folder = os.path.dirname(os.path.abspath(checkpoint))
    if not os.path.isdir(ckpt_folder) or not os.access(ckpt_folder, os.W_OK):
        raise UsageError(f"--checkpoint {checkpoint}: folder {ckpt_folder} does not exist or is not writable")
    return checkpoint


_JUDGE_HELP = (
    "a judge that kicks every training and held-out pass (repeatable): the planning physics' "
    "values with these set, as --physics-param takes them; the objective is the mean over the judges"
)
_PRESET_HELP = (
    "field preset of the scenes ({}), or several separated by commas: "
    "the objective is then the mean of their gains, on --scenarios scenes of each"
)


def _presets_of(text: str) -> str | tuple[str, ...]:
    """``--preset``: one preset's name, or several separated by commas (each named, none twice).

    Example:
        >>> _presets_of("ssl-a"), _presets_of("ssl-a,ssl-b")
        ('ssl-a', ('ssl-a', 'ssl-b'))
    """
    from fuzzypass.world import FIELD_PRESETS

    names = [n.strip() for n in text.split(",")]
    for n in names:
        if n not in FIELD_PRESETS:
            raise UsageError(f"--preset: unknown field preset {n!r} (known: {presets_text()})")
    if len(set(names)) < len(names):
        raise UsageError(f"--preset {text}: a preset is named twice")
    return names[0] if len(names) == 1 else tuple(names)


def _judges_of(args: argparse.Namespace, physics: Physics) -> list[Physics] | None:
    """``--judge`` (repeatable): each a realistic judge, the planning values with its ``KEY=VALUE``s set.

    Raises:
        UsageError: A judge with the paper's physics planning, an interval, or a bad key or value.
    """
    from fuzzypass.physics import PhysicsRange

    if not args.judge:
        return None
    if physics.name == "paper":
        raise UsageError("--judge: needs realistic physics to plan with (--physics realistic)")
    base = physics.nominal if isinstance(physics, PhysicsRange) else physics
    judges = []
    for text in args.judge:
        params = physics_params([p for p in text.split(",") if p.strip()], "--judge")
        for key, value in params.items():
            if isinstance(value, tuple):
                raise UsageError(f"--judge {key}: a judge plays one physics: give KEY=VALUE, not an interval")
        judges.append(with_params(base, params, "--judge"))
    return judges


def _shots_of(args: argparse.Namespace, model: Any) -> dict[str, Any]:
    """``--shots`` and ``--goal-gain`` as keywords of the objective (none without ``--shots``).

    Raises:
        UsageError: ``--goal-gain`` without ``--shots``, or a model that cannot rate shots.
    """
    if not args.shots:
        if args.goal_gain is not None:
            raise UsageError("--goal-gain: takes --shots (without shots nothing scores)")
        return {}
    from fuzzypass import shots

    try:
        shots.check_model(model)
    except ValueError as exc:
        raise UsageError(f"--shots: {str(exc).split(': ', 1)[1]}") from None
    return {"shots": True, "goal_gain": args.goal_gain}


def _shot_lines(rows: dict[str, PolicyStats]) -> str:
    """The held-out rows' shots and goals (``--shots``): one line per row, none without shots.

    Example:
        >>> from fuzzypass.tallies import Tally
        >>> _shot_lines({"start": Tally().stats()})
        ''
    """
    return "".join(
        f"{label}: {r.shots} shots of {r.passes} kicks ({100 * (r.shot_share or 0.0):.1f}%), "
        f"{r.goals} goals ({100 * r.goal_rate:.1f}% of the shots)\n"
        for label, r in rows.items()
        if r.shots is not None and r.goal_rate is not None
    )


def _goal_words(goal_gain: float | None) -> str:
    """What a goal is worth, in words (``--goal-gain``; the field's length by default)."""
    return "the field's length" if goal_gain is None else f"{goal_gain:g} m"


def _cmd_tune(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.cluster import ClusterError
    from fuzzypass.report import holdout_table
    from fuzzypass.tune import HOLDOUT_SEED_OFFSET, holdout_comparison, tune
    from fuzzypass.world import ScenarioError

    check_ray(args)
    model = model_of(args)
    base = plan_system(args.fis, model, io)
    _check_out(args.out)
    checkpoint = _checkpoint_of(args)
    physics = physics_of(args)
    common: dict[str, Any] = {
        "seed": args.seed,
        "preset": _presets_of(args.preset),
        "kicks": args.kicks,
        "penalty": args.penalty,
        "model": model,
        "physics": physics,
        "jobs": args.jobs,
        "ray": args.ray,
        "judges": _judges_of(args, physics),
    } | _shots_of(args, model)

    def report(gen: Generation) -> None:
        io.err.write(
            f"generation {gen.generation}: best training gain {gen.best_gain:.4f} m per pass, "
            f"{gen.scenes_per_second:,.0f} scenes/s\n"
        )

    join_ray(args)
    try:
        result = tune(
            args.out,
            scenes=args.scenarios,
            generations=args.generations,
            rules=args.rules,
            base=base,
            popsize=args.popsize,
            checkpoint=checkpoint,
            resume=args.resume,
            progress=report,
            **common,
        )
    except KeyboardInterrupt:
        line = f"fuzzypass: interrupted; the best system so far is in {args.out}"
        io.err.write(printable(line, one_line=True) + "\n")
        return 130
    except (ScenarioError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"{exc.filename or args.out}: cannot write ({exc.strerror or exc})") from None
    except ClusterError as exc:
        return cluster_failed(exc, io)
    holdout = args.holdout or args.scenarios
    try:
        rows = holdout_comparison({"start": base, "tuned": result.system}, scenes=holdout, **common)
    except ClusterError as exc:
        return cluster_failed(exc, io)
    io.out.write(
        (f"physics: {physics.name}\n" if physics.name != "paper" else "")
        + "".join(f"judge {k + 1}: {' '.join(text.split(','))}\n" for k, text in enumerate(args.judge or []))
        + (f"shots: on, a goal worth {_goal_words(args.goal_gain)}\n" if args.shots else "")
        + f"training: {args.scenarios} scenes, seed {args.seed}; gain {result.start_gain:.4f} -> "
        f"{result.train_gain:.4f} m per pass after {result.generations} generations\n"
        f"held-out: {holdout} scenes, seed {args.seed + HOLDOUT_SEED_OFFSET}\n"
        f"{holdout_table(rows)}\n"
        f"{_shot_lines(rows)}"
        f"written: {args.out}\n"
    )
    return 0


def _add_objective_options(p: argparse.ArgumentParser) -> None:
    """``--judge``, ``--shots`` and ``--goal-gain``: who kicks the objective's passes, whether it shoots."""
    from fuzzypass.world import MAX_MAGNITUDE

    p.add_argument("--judge", action="append", metavar="KEY=VALUE,...", help=_JUDGE_HELP)
    p.add_argument(
        "--shots",
        action="store_true",
        help="the objective's policy plans the shot too and shoots when it grades at least as well as the "
        "best pass (a goal gains --goal-gain, a missed shot loses the penalty), in training and held out: "
        "the system, which rates the shot too, is tuned for shooting",
    )
    p.add_argument(
        "--goal-gain",
        type=float_in(0.0, MAX_MAGNITUDE),
        default=None,
        help="what a goal is worth in metres of progress, with --shots (default: the field's length)",
    )


def add_tune_parser(sub: Any) -> None:
    """Add ``tune`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_tune_parser(sub)
        >>> sub.choices["tune"].parse_args(["--out", "t.fis"]).kicks
        20
    """
    from fuzzypass.physics import PHYSICS
    from fuzzypass.world import DEFAULT_PRESET, MAX_MAGNITUDE

    p = sub.add_parser(
        "tune", help="tune the membership functions (and rules) with CMA-ES on simulated passes"
    )
    p.add_argument(
        "--scenarios",
        type=int_in(1, MAX_SCENES),
        default=1000,
        help=f"training scenes, 1..{MAX_SCENES} (default 1000)",
    )
    p.add_argument(
        "--seed",
        type=int_in(0, MAX_TUNE_SEED),
        default=0,
        help="seed of scenes, kicks and CMA-ES (default 0)",
    )
    p.add_argument(
        "--out", required=True, help="where the tuned .fis goes (rewritten after every generation)"
    )
    p.add_argument(
        "--generations", type=int_in(1, MAX_GENERATIONS), default=30, help="CMA-ES generations (default 30)"
    )
    p.add_argument("--rules", action="store_true", help="also tune the rule consequents")
    p.add_argument("--fis", default=None, help="starting system (default: the model's)")
    p.add_argument("--preset", default=DEFAULT_PRESET, help=_PRESET_HELP.format(presets_text()))
    p.add_argument("--kicks", type=int_in(1, MAX_KICKS), default=20, help="kicks per pass (default 20)")
    p.add_argument(
        "--penalty",
        type=float_in(-MAX_MAGNITUDE, MAX_MAGNITUDE),
        default=3.0,
        help="turnover penalty in metres of a pass not completed, in the objective (default 3)",
    )
    p.add_argument(
        "--popsize", type=int_in(2, MAX_POPSIZE), default=None, help="CMA-ES population (default: CMA-ES's)"
    )
    p.add_argument(
        "--holdout",
        type=int_in(1, MAX_SCENES),
        default=None,
        help="held-out scenes (default: as many as training)",
    )
    p.add_argument(
        "--jobs",
        "--workers",
        dest="jobs",
        type=int_in(1, MAX_WORKERS),
        default=None,
        metavar="N",
        help="worker processes scoring the candidates (default: every core; 1: none)",
    )
    p.add_argument(
        "--checkpoint",
        metavar="PATH",
        default=None,
        help="checkpoint file, rewritten after every generation (default OUT.ckpt; may be on shared storage)",
    )
    p.add_argument("--resume", action="store_true", help="continue from the checkpoint")
    add_ray(p, "score every generation's candidates")
    p.add_argument(
        "--physics",
        choices=sorted(PHYSICS),
        default="paper",
        help="physics that plans and judges every training and held-out pass (default paper)",
    )
    add_physics_params(p)
    _add_objective_options(p)
    add_model(p)
    p.set_defaults(handler=_cmd_tune)

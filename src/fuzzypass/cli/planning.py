"""``fuzzypass plan`` (the best pass of scene files) and ``fuzzypass random`` (a random scene file).

``plan`` reads each file, plans it and writes a table or a JSON line; many files
go to worker processes in batches, their texts written here in order. A file
that cannot be read or planned is one error line, and the others still run
(exit status 2 at the end).

Example:
    >>> import io, sys
    >>> from fuzzypass.cli.options import CommandParser, Streams
    >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    >>> add_random_parser(sub)
    >>> args = sub.choices["random"].parse_args(["--seed", "1"])
    >>> out = io.StringIO()
    >>> args.handler(args, Streams(out, sys.stderr, io.StringIO())), out.getvalue()[:1]
    (0, '{')
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
from typing import TYPE_CHECKING, Any, TextIO

from fuzzypass.cli.options import (
    MAX_SEED,
    Streams,
    UsageError,
    add_jobs,
    add_model,
    add_physics_params,
    given_params,
    int_in,
    model_of,
    presets_text,
    with_params,
)
from fuzzypass.cli.pass_systems import plan_system
from fuzzypass.fuzzy import PASS_SYSTEMS
from fuzzypass.fuzzy.text import printable
from fuzzypass.parallel import ordered_map

if TYPE_CHECKING:
    from fuzzypass.model import PassModel
    from fuzzypass.planner import Plan
    from fuzzypass.world import Scenario

__all__ = ["add_plan_parser", "add_random_parser", "open_text"]

MAX_SCENE_BYTES = 16 << 20
"""Largest scene file (or standard input) ``plan`` reads."""
MIN_PARALLEL_FILES = 64
"""Fewest scene files ``plan`` shares among worker processes (fewer: planned in-process)."""
PLAN_BATCH = 16
"""Files a ``plan`` worker takes at a time (one file is too little work to send to a process)."""


def open_text(path: str, stdin: TextIO, limit: int = MAX_SCENE_BYTES) -> str:
    """The text of a file (``-``: standard input) of at most ``limit`` characters.

    Raises:
        UsageError: The file is too large, not UTF-8 text, or cannot be read, naming it.

    Example:
        >>> import io
        >>> open_text("-", io.StringIO("{}"))
        '{}'
    """
    try:
        if path == "-":
            text = stdin.read(limit + 1)
            if len(text) > limit:
                raise UsageError(f"<stdin>: input is too large (more than {limit} characters)")
            return text
        size = os.path.getsize(path)
        if size > limit:
            raise UsageError(f"{path}: file is too large ({size} bytes, at most {limit})")
        with open(path, encoding="utf-8", errors="strict") as fh:
            return fh.read()
    except UnicodeDecodeError as exc:
        raise UsageError(f"{'<stdin>' if path == '-' else path}: not a text file ({exc.reason})") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read ({exc.strerror or exc})") from None


def _plan_table(name: str, result: Plan, model: PassModel) -> str:
    realistic = result.physics.name != "paper"
    head = (
        f"{name}: possessor {result.possessor}, {len(result.options)} receivers, "
        f"{'dynamic' if result.dynamic else 'static'} analysis"
    )
    if realistic:
        head += f", {result.physics.name} physics"
        if getattr(result.physics, "interval", ()):  # a PhysicsRange: graded at its ends too
            head += " over an interval (each grade the least at its nominal values and ends)"
    cols = f"  {'rank':>4} {'receiver':>8} {'grade':>7} {'static':>7} {'pass point':>15} {'move':>6}"
    cols += "".join(f" {i.short:>6}" for i in model.inputs)
    if realistic:  # the kick: speed (m/s), ball travel time (s), speed on arrival (m/s)
        cols += f" {'kick':>6} {'t_ball':>6} {'v_recv':>6}"
    cols += "  refused"  # candidates the game's rules refused, by rule
    lines = [head, cols]
    for rank, o in enumerate(result.options, start=1):
        point = f"({o.pass_point[0]:.2f}, {o.pass_point[1]:.2f})"
        values = "".join(f" {o.inputs[name]:>6.2f}" for name in model.input_names)
        if realistic:
            values += f" {o.kick_speed:>6.2f} {o.ball_time:>6.2f} {o.receive_speed:>6.2f}"
        refused = ", ".join(f"{_RULE_WORDS[k]} {n}" for k, n in o.refused.items()) or "-"
        lines.append(
            f"  {rank:>4} {o.receiver:>8} {o.grade:>7.3f} {o.static_grade:>7.3f} {point:>15} "
            f"{o.move:>6.2f}{values}  {refused}"
        )
    if result.shots:
        lines.append(_shot_line(result))
    if result.chips:
        lines += _chip_lines(result)
    b = result.best
    if not math.isfinite(b.grade):
        lines.append("  best pass: none (no candidate the rules allow was rated)")
        lines += [_best_action(result)] if result.best_action is not b else []
        return "\n".join(lines) + "\n"
    kick = f", kick {b.kick_speed:.2f} m/s, ball {b.ball_time:.2f} s" if realistic else ""
    lines.append(
        f"  best pass: to {b.receiver} at ({b.pass_point[0]:.2f}, {b.pass_point[1]:.2f}), "
        f"grade {b.grade:.3f}{kick}"
    )
    if result.shots or result.chips:
        lines.append(_best_action(result))
    return "\n".join(lines) + "\n"


def _best_action(result: Plan) -> str:
    """The text table's ``best action`` line (``plan --shots`` or ``--chips``)."""
    best = result.best_action
    what = (
        "the pass"
        if best is result.best
        else "the shot"
        if best is result.shot
        else f"the chip to {best.receiver}"
    )
    return f"  best action: {what}"


def _chip_lines(result: Plan) -> list[str]:
    """The text table's chip lines (``plan --chips``)."""
    if not result.chip_options:
        why = "the paper's physics has none" if result.physics.name == "paper" else "none can be taken"
        return [f"  chips: none ({why})"]
    return [
        f"  chip to {c.receiver} at ({c.pass_point[0]:.2f}, {c.pass_point[1]:.2f}): "
        + (f"grade {c.grade:.3f}" if math.isfinite(c.grade) else "refused (a teammate where the ball is low)")
        + f", {c.kick_speed:.2f} m/s at {c.angle:g} deg, lands at {c.landing:.2f} m, ball {c.ball_time:.2f} s"
        for c in result.chip_options
    ]


def _shot_line(result: Plan) -> str:
    """The text table's shot line (``plan --shots``)."""
    sh = result.shot
    if sh is None:
        return "  shot: none (no open interval of the goal mouth)"
    where = f"at ({sh.pass_point[0]:.2f}, {sh.pass_point[1]:.2f}), open {sh.open_angle:.1f} deg"
    if sh.refused:
        return f"  shot: {where}, refused (a teammate on its line)"
    line = (
        f"  shot: {where}, grade {sh.grade:.3f}, length {sh.length:.2f} m, "
        f"line danger {sh.inputs['line_danger']:.2f}, kick {sh.kick_speed:.2f} m/s"
    )
    return line


#: The refusal counts' short words in the text table (``plan``'s "refused" column).
_RULE_WORDS = {"defense_area": "area", "defense_area_run": "run", "teammate": "teammate"}


def _plot_name(base: str, index: int, count: int) -> str:
    if count == 1:
        return base
    stem, ext = os.path.splitext(base)
    return f"{stem}-{index + 1}{ext or '.png'}"


def _check_plot(target: str) -> None:
    """``--plot``: matplotlib is installed and knows the picture format of the file's extension."""
    from fuzzypass.plot import pyplot

    try:
        plt = pyplot()
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    ext = os.path.splitext(target)[1].lstrip(".").lower() or "png"
    formats = plt.figure().canvas.get_supported_filetypes()
    plt.close("all")
    if ext not in formats:
        raise UsageError(f"--plot {target}: unknown picture format {ext!r} (known: {', '.join(formats)})")


def _plan_settings(args: argparse.Namespace, io: Streams) -> dict[str, Any]:
    """What every file of a ``plan`` run shares, every option checked (before any file is read)."""
    from fuzzypass.physics import PHYSICS

    model = model_of(args)
    radii = model.radii if args.radii is None else args.radii
    angles = model.angles if args.angles is None else args.angles
    if radii > model.max_radii or angles > model.max_angles:
        raise UsageError(
            f"--radii must be in 0..{model.max_radii} and --angles in 0..{model.max_angles} "
            f"(model {model.name!r}), got {radii} and {angles}"
        )
    system = plan_system(args.fis, model, io)
    params = given_params(args)
    if params and args.physics == "paper":
        with_params(PHYSICS["paper"], params)  # the paper's physics has no parameters: say so now
    if args.plot:
        _check_plot(args.plot)
    for flag, asked in (("--shots", args.shots), ("--chips", args.chips)):
        if asked:
            from fuzzypass import chips, shots

            try:
                (shots if flag == "--shots" else chips).check_model(model)
            except ValueError as exc:
                raise UsageError(f"{flag}: {str(exc).split(': ', 1)[1]}") from None
    return {
        "system": system,
        "model": model,
        "radii": radii,
        "angles": angles,
        "dynamic": not args.static,
        "json": args.json,
        "physics": args.physics,
        "params": params,
        "shots": args.shots,
        "chips": args.chips,
    }


def _cmd_plan(args: argparse.Namespace, io: Streams) -> int:
    settings = _plan_settings(args, io)
    status = 0
    paths: list[str] = args.scenarios
    if not args.plot and "-" not in paths and len(paths) >= MIN_PARALLEL_FILES:
        # Many files: the workers read, plan and print them; the texts are written here, in order.
        batches = [paths[i : i + PLAN_BATCH] for i in range(0, len(paths), PLAN_BATCH)]
        results = ordered_map(
            _plan_files, batches, jobs=args.jobs, initializer=_plan_setup, initargs=(settings,), min_items=2
        )
        with contextlib.closing(results):
            for batch in results:
                for out, err in batch:
                    io.out.write(out)
                    io.err.write(err)
                    status = 2 if err else status
        return status
    for index, path in enumerate(paths):
        out, err, scene, result = _plan_one(path, settings, io.inp)
        io.out.write(out)
        io.err.write(err)
        if err:
            status = 2
            continue
        if args.plot and scene is not None and result is not None:
            from fuzzypass.plot import plot_plan, save_figure

            target = _plot_name(args.plot, index, len(paths))
            try:
                save_figure(plot_plan(scene, result), target)
            except OSError as exc:
                raise UsageError(f"{target}: cannot write ({exc.strerror or exc})") from None
        io.out.flush()
    return status


_PLAN: dict[str, Any] = {}
"""What every file of a ``plan`` run shares (set in each worker by :func:`_plan_setup`)."""


def _plan_setup(settings: dict[str, Any]) -> None:
    _PLAN.clear()
    _PLAN.update(settings)


def _plan_files(paths: list[str]) -> list[tuple[str, str]]:
    """A worker's ``plan`` of some files: each one's output text and error line ("" when none)."""
    return [_plan_one(path, _PLAN, sys.stdin)[:2] for path in paths]


def _plan_one(
    path: str, settings: dict[str, Any], stdin: TextIO
) -> tuple[str, str, Scenario | None, Plan | None]:
    """Plan one scene file: (output text, error line or "", the scene, the plan)."""
    from fuzzypass.physics import resolve_physics
    from fuzzypass.planner import plan
    from fuzzypass.world import Scenario, ScenarioError

    name = "<stdin>" if path == "-" else path
    try:
        scene = Scenario.from_json(open_text(path, stdin))
    except (UsageError, ScenarioError) as exc:
        msg = str(exc) if isinstance(exc, UsageError) else f"{name}: {exc}"
        return "", printable(f"fuzzypass: error: {msg}", one_line=True) + "\n", None, None
    params = settings["params"]
    try:
        own = resolve_physics(settings["physics"], scene.physics)
        physics = with_params(own, params) if params else settings["physics"]
    except UsageError as exc:
        return "", printable(f"fuzzypass: error: {name}: {exc}", one_line=True) + "\n", None, None
    model = settings["model"]
    result = plan(
        scene,
        settings["system"],
        dynamic=settings["dynamic"],
        radii=settings["radii"],
        angles=settings["angles"],
        model=model,
        physics=physics,
        shots=settings["shots"],
        chips=settings["chips"],
    )
    if settings["json"]:
        out = json.dumps(result.to_dict(), allow_nan=False) + "\n"
    else:
        out = _plan_table(name, result, model)
    return out, "", scene, result


def _cmd_random(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.util import fresh_seed
    from fuzzypass.world import ScenarioError, random_scenario

    seed = args.seed
    if seed is None:
        seed = fresh_seed()
        io.err.write(f"fuzzypass: seed {seed}\n")
    try:
        scene = random_scenario(seed, args.preset, args.players)
    except (ScenarioError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    io.out.write(scene.to_json() + "\n")
    return 0


def add_plan_parser(sub: Any) -> None:
    """Add ``plan`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_plan_parser(sub)
        >>> sub.choices["plan"].parse_args(["a.json", "--json"]).json
        True
    """
    from fuzzypass.model import PAPER, PASS_MODELS
    from fuzzypass.physics import PHYSICS

    p = sub.add_parser("plan", help="plan the best pass of one or more scenario files")
    p.add_argument("scenarios", nargs="+", help="scenario JSON files (- for standard input)")
    p.add_argument("--json", action="store_true", help="one JSON object per scene, one per line")
    p.add_argument("--static", action="store_true", help="static analysis only (no receiver motion)")
    p.add_argument(
        "--fis",
        default=None,
        help=f"the fuzzy system: {', '.join(PASS_SYSTEMS)} or a .fis (type-1 or interval type-2) / .fll path "
        "(default: the model's)",
    )
    p.add_argument(
        "--radii",
        type=int_in(0, max(m.max_radii for m in PASS_MODELS.values())),
        default=None,
        help=f"candidate rings per receiver, 0..{PAPER.max_radii} (default {PAPER.radii})",
    )
    p.add_argument(
        "--angles",
        type=int_in(0, max(m.max_angles for m in PASS_MODELS.values())),
        default=None,
        help=f"candidates per ring, 0..{PAPER.max_angles} (default {PAPER.angles})",
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        help="draw the planned scene (OUT-2.png, ... for more scenes); with --shots or --chips the shot "
        "and chips too, the best action drawn thickest",
    )
    p.add_argument(
        "--physics",
        choices=sorted(PHYSICS),
        default=None,
        help="the pass physics: paper (constant-speed ball) or realistic (rolling ball, accelerating "
        "robots, a chosen kick speed) with the scene file's parameters if it names the same model, else "
        'the defaults; default: the scene file\'s "physics", else paper',
    )
    p.add_argument(
        "--shots",
        action="store_true",
        help='rate a shot on goal too (each JSON option gains "action": pass or shot; best: the best action)',
    )
    p.add_argument(
        "--chips",
        action="store_true",
        help="rate a chip to each receiver too, realistic physics only (the paper has none; each JSON option "
        'gains "action": pass or chip; best: the best action)',
    )
    add_physics_params(p)
    add_model(p)
    add_jobs(p, f"{MIN_PARALLEL_FILES} files or more (without --plot or -)")
    p.set_defaults(handler=_cmd_plan)


def add_random_parser(sub: Any) -> None:
    """Add ``random`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_random_parser(sub)
        >>> sub.choices["random"].parse_args(["--seed", "3"]).seed
        3
    """
    from fuzzypass.world import CUSTOM_MAX_PLAYERS, DEFAULT_PRESET, MIN_PLAYERS

    p = sub.add_parser("random", help="print a random scenario file (the paper's Random Positioning)")
    p.add_argument("--preset", default=DEFAULT_PRESET, help=f"field preset: {presets_text()}")
    p.add_argument(
        "--players",
        type=int_in(MIN_PLAYERS, CUSTOM_MAX_PLAYERS),
        default=None,
        help="players per side (default: the preset's)",
    )
    p.add_argument(
        "--seed",
        type=int_in(0, MAX_SEED),
        default=None,
        help="random seed (default: a fresh one, printed on stderr)",
    )
    p.set_defaults(handler=_cmd_random)

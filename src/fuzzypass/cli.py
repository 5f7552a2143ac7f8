r"""The ``fuzzypass`` command line.

Every user error (a bad file, a bad value) ends with one line on standard
error naming the file, the line where there is one, and the problem, and exit
status 2; never a traceback.

Example:
    >>> import io
    >>> main(["fis", "eval", "paper", "-"], stdin=io.StringIO("11 3 2 3\n"))
    14.637362637362637
    0
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np
from numpy.typing import NDArray

# Only the fuzzy engine is imported up front (every command but ``random`` needs it); the rest
# is imported by the commands that use it, so that ``fis eval`` starts fast.
from fuzzypass.fuzzy import (
    BUILTIN_SYSTEMS,
    COMPAT_MODES,
    FisFormatError,
    FuzzySystem,
    SystemError_,
    explain,
    infer,
    load_system,
)
from fuzzypass.fuzzy.system import compat_problem
from fuzzypass.fuzzy.text import printable, show_text
from fuzzypass.matrix_text import MatrixError, format_matrix, matrix_chunks
from fuzzypass.matrix_text import read_matrix as _read_matrix
from fuzzypass.parallel import MAX_JOBS, WorkerError, ordered_map

if TYPE_CHECKING:
    from fuzzypass.budget import Limits
    from fuzzypass.evaluation import EvaluationReport
    from fuzzypass.model import PassModel
    from fuzzypass.physics import Physics
    from fuzzypass.planner import Plan
    from fuzzypass.world import Scenario

__all__ = ["Streams", "UsageError", "main", "read_matrix"]

# The ranges of the arguments, checked before any work starts (the same as the API's where
# they overlap: seeds, players, kick error, candidate rings and angles).
MAX_SCENE_BYTES = 16 << 20
"""Largest scene file (or standard input) ``plan`` reads."""
EVAL_CHUNK_CHARS = 1 << 20
"""``fis eval`` reads, evaluates and writes its input in pieces of about this many characters."""
EVAL_PARALLEL_PIECES = 4
"""Fewest pieces of ``fis eval`` input worth the worker processes (about 50,000 rows of 4 values)."""
MIN_PARALLEL_FILES = 64
"""Fewest scene files ``plan`` shares among worker processes (fewer: planned in-process)."""
PLAN_BATCH = 16
"""Files a ``plan`` worker takes at a time (one file is too little work to send to a process)."""
MAX_SCENES = 50_000
"""Most random scenes of ``evaluate`` and ``tune`` (and held-out scenes)."""
MAX_KICKS = 200
"""Most simulated kicks per pass."""
MAX_GENERATIONS = 10_000
MAX_POPSIZE = 1_000
MAX_WORKERS = MAX_JOBS
"""Most ``--jobs`` (``--workers``) of ``tune``."""
MAX_POINTS = 100_000
"""Most output samples of ``fis eval`` / ``fis explain``."""
MAX_RULE_SAMPLES = 10_000_000
"""Most rules x output samples (the size of the curves ``fis`` computes)."""
MAX_SEED = 2**63 - 1
MAX_TUNE_SEED = 2**32 - 2
"""CMA-ES seeds numpy's legacy generator with ``seed + 1``, which stops at 2**32 - 1."""
MAX_KICK_SIGMA = 45.0
ISSUES_HINT = "please report it, with the command that caused it, to the fuzzypass issue tracker"


class UsageError(Exception):
    """A user error: printed as one line, exit status 2."""


@dataclass(frozen=True)
class Streams:
    """The streams a command reads and writes: those :func:`main` was given."""

    out: TextIO
    err: TextIO
    inp: TextIO


def _int_in(lo: int, hi: int) -> Callable[[str], int]:
    """An argparse ``type=``: an integer in ``lo..hi``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected an integer in {lo}..{hi}, got {show_text(text)}"
            ) from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"must be in {lo}..{hi}, got {show_text(text)}")
        return value

    return parse


def _float_in(lo: float, hi: float) -> Callable[[str], float]:
    """An argparse ``type=``: a finite number in ``[lo, hi]`` (``-0`` is 0)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected a number in {lo:g}..{hi:g}, got {show_text(text)}"
            ) from None
        if not (math.isfinite(value) and lo <= value <= hi):
            raise argparse.ArgumentTypeError(f"must be a number in {lo:g}..{hi:g}, got {show_text(text)}")
        return value + 0.0

    return parse


def _open_text(path: str, stdin: TextIO, limit: int = MAX_SCENE_BYTES) -> str:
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


def read_matrix(text: str, columns: int, source: str = "<input>", first_line: int = 1) -> NDArray[np.float64]:
    r""":func:`fuzzypass.matrix_text.read_matrix`, its errors as a :class:`UsageError` (exit status 2).

    Example:
        >>> read_matrix("1 2\n% note\n3,4\n", 2)
        array([[1., 2.],
               [3., 4.]])
    """
    try:
        return _read_matrix(text, columns, source, first_line)
    except MatrixError as exc:
        raise UsageError(str(exc)) from None


def _compat_of(args: argparse.Namespace) -> str:
    """``--compat``, or by the file: fuzzylite's conventions for a ``.fll`` file, MATLAB's otherwise."""
    if args.compat is None:
        from fuzzypass.fuzzy import format_of

        args.compat = "fuzzylite" if format_of(args.system) == "fll" else "matlab"
    return str(args.compat)


def _system(arg: str, compat: str = "matlab") -> FuzzySystem:
    try:
        system = load_system(arg, compat=compat)
        problem = compat_problem(system, compat)  # fuzzylite's own kinds and Tsukamoto in another mode
        if problem is not None:
            raise SystemError_(problem)
        return system
    except FisFormatError as exc:
        raise UsageError(str(exc)) from None
    except SystemError_ as exc:
        raise UsageError(f"{arg}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{arg}: cannot read ({exc.strerror or exc})") from None


def _fmt(v: float) -> str:
    return repr(float(v))


def _points(arg: str, points: int | None) -> int | None:
    """``--points``, or else a ``.fll`` file's defuzzifier resolution (``None``: the mode's default)."""
    if points is not None or not arg.lower().endswith(".fll"):
        return points
    from fuzzypass.fuzzy import fll

    try:
        return fll.read(fll.load_text(arg), source=arg).resolution
    except (FisFormatError, OSError) as exc:  # read once already: only a file changed since
        raise UsageError(f"{arg}: {exc}") from None


def _check_samples(name: str, system: FuzzySystem, points: int | None) -> None:
    samples = points if points is not None else 101
    if system.type == "mamdani" and len(system.rules) * samples > MAX_RULE_SAMPLES:
        raise UsageError(
            f"{name}: {len(system.rules)} rules x {samples} output samples is more than {MAX_RULE_SAMPLES}; "
            "use fewer --points"
        )


_EVAL: dict[str, Any] = {}
"""What every piece of a ``fis eval`` run shares (set in each worker by :func:`_eval_setup`)."""


def _eval_setup(settings: dict[str, Any]) -> None:
    _EVAL.clear()
    _EVAL.update(settings)


def _eval_piece(piece: tuple[str, int]) -> str:
    """The output text of one piece of a ``fis eval`` input (its text and its first line number)."""
    text, first_line = piece
    s = _EVAL
    x = _read_matrix(text, s["system"].n_inputs, s["source"], first_line)
    return format_matrix(infer(s["system"], x, compat=s["compat"], points=s["points"]).outputs)


def _cmd_fis_eval(args: argparse.Namespace, io: Streams) -> int:
    system = _system(args.system, _compat_of(args))
    points = _points(args.system, args.points)
    _check_samples(args.system, system, points)
    name = "<stdin>" if args.inputs == "-" else args.inputs
    settings = {"system": system, "compat": args.compat, "points": points, "source": name}
    with contextlib.ExitStack() as stack:
        try:
            stream = (
                io.inp if args.inputs == "-" else stack.enter_context(open(args.inputs, encoding="utf-8"))
            )
            # Pieces of about EVAL_CHUNK_CHARS characters: an input of EVAL_PARALLEL_PIECES or more goes
            # to the workers, which parse, evaluate and print it; the texts come back in order. (Starting
            # the pool costs about 40 ms: multiprocessing's import and the forks.)
            outputs = ordered_map(
                _eval_piece,
                matrix_chunks(stream, name, EVAL_CHUNK_CHARS),
                jobs=args.jobs,
                initializer=_eval_setup,
                initargs=(settings,),
                min_items=EVAL_PARALLEL_PIECES,
            )
            for text in stack.enter_context(contextlib.closing(outputs)):
                if text:
                    io.out.write(text)
        except MatrixError as exc:
            raise UsageError(str(exc)) from None
        except WorkerError as exc:
            raise UsageError(f"{name}: {exc}") from None
        except UnicodeDecodeError as exc:
            raise UsageError(f"{name}: not a text file ({exc.reason})") from None
        except OSError as exc:
            if isinstance(exc, BrokenPipeError):
                raise
            raise UsageError(f"{name}: cannot read ({exc.strerror or exc})") from None
    return 0


def _cmd_fis_show(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.fuzzy.system import fuzzylite_name_warnings

    system = _system(args.system, _compat_of(args))
    io.out.write(printable(system.describe()) + "\n")
    for warning in fuzzylite_name_warnings(system):
        io.err.write(printable(f"fuzzypass: warning: {args.system}: {warning}", one_line=True) + "\n")
    return 0


def _bar(v: float, width: int = 20) -> str:
    n = round(max(0.0, min(1.0, v)) * width)
    return "#" * n + "." * (width - n)


def _cmd_fis_explain(args: argparse.Namespace, io: Streams) -> int:
    system = _system(args.system, _compat_of(args))
    if len(args.values) != system.n_inputs:
        names = ", ".join(v.name for v in system.inputs)
        raise UsageError(
            f"{args.system}: expected {system.n_inputs} input values ({names}), got {len(args.values)}"
        )
    try:
        row = np.array([float(v) for v in args.values])
    except ValueError:
        raise UsageError(f"input values must be numbers, got {' '.join(args.values)}") from None
    points = _points(args.system, args.points)
    _check_samples(args.system, system, points)
    e = explain(system, row, compat=args.compat, points=points)
    lines: list[str] = []
    w = lines.append
    w(f"System {system.name!r} ({system.type}, {len(system.rules)} rules, compat={args.compat})\n\n")
    w("Inputs and membership degrees:\n")
    for var, value, deg in zip(system.inputs, e.inputs, e.degrees, strict=True):
        sets = "  ".join(f"{t.name}={d:.4f}" for t, d in zip(var.terms, deg, strict=True))
        w(f"  {var.name:<18} {value:>10.4g}   {sets}\n")
    fired = np.flatnonzero(e.firing > 0)
    w(f"\nRules that fired ({fired.size} of {len(system.rules)}):\n")
    for r in fired[np.argsort(-e.firing[fired], kind="stable")]:
        w(f"  {r + 1:>3}. {e.firing[r]:.4f} {_bar(e.firing[r])}  {system.rules[r].describe(system)}\n")
    w("\nOutputs:\n")
    for o, var in enumerate(system.outputs):
        note = "  (no rule fired)" if e.nothing_fired[o] else ""
        w(f"  {var.name} = {_fmt(e.outputs[o])}{note}\n")
        if e.aggregated[o].size:
            w(f"  aggregated set: {_sparkline(e.aggregated[o])}  [{var.range[0]:g} .. {var.range[1]:g}]\n")
    io.out.write(printable("".join(lines)))
    return 0


def _sparkline(curve: NDArray[np.float64], width: int = 50) -> str:
    marks = " .:-=+*#%@"
    idx = np.linspace(0, curve.size - 1, width).round().astype(int)
    vals = curve[idx]
    level = np.round(np.clip(np.nan_to_num(vals, nan=0.0), 0.0, 1.0) * (len(marks) - 1)).astype(int)
    return "".join("?" if np.isnan(v) else marks[i] for v, i in zip(vals, level, strict=True))


def _plan_table(name: str, result: Plan, model: PassModel) -> str:
    realistic = result.physics.name != "paper"
    head = (
        f"{name}: possessor {result.possessor}, {len(result.options)} receivers, "
        f"{'dynamic' if result.dynamic else 'static'} analysis"
    )
    if realistic:
        head += f", {result.physics.name} physics"
    cols = f"  {'rank':>4} {'receiver':>8} {'grade':>7} {'static':>7} {'pass point':>15} {'move':>6}"
    cols += "".join(f" {i.short:>6}" for i in model.inputs)
    if realistic:  # the kick: speed (m/s), ball travel time (s), speed on arrival (m/s)
        cols += f" {'kick':>6} {'t_ball':>6} {'v_recv':>6}"
    lines = [head, cols]
    for rank, o in enumerate(result.options, start=1):
        point = f"({o.pass_point[0]:.2f}, {o.pass_point[1]:.2f})"
        values = "".join(f" {o.inputs[name]:>6.2f}" for name in model.input_names)
        if realistic:
            values += f" {o.kick_speed:>6.2f} {o.ball_time:>6.2f} {o.receive_speed:>6.2f}"
        lines.append(
            f"  {rank:>4} {o.receiver:>8} {o.grade:>7.3f} {o.static_grade:>7.3f} {point:>15} "
            f"{o.move:>6.2f}{values}"
        )
    b = result.best
    kick = f", kick {b.kick_speed:.2f} m/s, ball {b.ball_time:.2f} s" if realistic else ""
    lines.append(
        f"  best pass: to {b.receiver} at ({b.pass_point[0]:.2f}, {b.pass_point[1]:.2f}), "
        f"grade {b.grade:.3f}{kick}"
    )
    return "\n".join(lines) + "\n"


def _model(args: argparse.Namespace) -> PassModel:
    from fuzzypass.model import PASS_MODELS

    return PASS_MODELS[args.model]


def _pass_system(arg: str | None, model: PassModel, io: Streams) -> FuzzySystem:
    """A system for the planner (the model's default for ``None``): its inputs in order, a grade output.

    What looks wrong but is valid (a renamed input, a set out of order) is a warning on ``io.err``.
    """
    from fuzzypass.model import ModelError

    arg = model.default_system if arg is None else arg
    system = _system(arg)
    try:
        model.check(system)
    except ModelError as exc:
        raise UsageError(f"{arg}: {exc}") from None
    for warning in model.warnings(system):
        io.err.write(printable(f"fuzzypass: warning: {arg}: {warning}", one_line=True) + "\n")
    return system


def _plot_name(base: str, index: int, count: int) -> str:
    if count == 1:
        return base
    stem, ext = os.path.splitext(base)
    return f"{stem}-{index + 1}{ext or '.png'}"


def _cmd_plan(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.physics import PHYSICS

    model = _model(args)
    radii = model.radii if args.radii is None else args.radii
    angles = model.angles if args.angles is None else args.angles
    if radii > model.max_radii or angles > model.max_angles:
        raise UsageError(
            f"--radii must be in 0..{model.max_radii} and --angles in 0..{model.max_angles} "
            f"(model {model.name!r}), got {radii} and {angles}"
        )
    system = _pass_system(args.fis, model, io)
    params = _physics_params(args.physics_param)
    if params and args.physics == "paper":
        _with_params(PHYSICS["paper"], params)  # the paper's physics has no parameters: say so now
    if args.plot:
        from fuzzypass.plot import _pyplot

        try:
            pyplot = _pyplot()
        except ImportError as exc:
            raise UsageError(str(exc)) from None
        ext = os.path.splitext(args.plot)[1].lstrip(".").lower() or "png"
        formats = pyplot.figure().canvas.get_supported_filetypes()
        pyplot.close("all")
        if ext not in formats:
            raise UsageError(
                f"--plot {args.plot}: unknown picture format {ext!r} (known: {', '.join(formats)})"
            )
    settings = {
        "system": system,
        "model": model,
        "radii": radii,
        "angles": angles,
        "dynamic": not args.static,
        "json": args.json,
        "physics": args.physics,
        "params": params,
    }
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
        scene = Scenario.from_json(_open_text(path, stdin))
    except (UsageError, ScenarioError) as exc:
        msg = str(exc) if isinstance(exc, UsageError) else f"{name}: {exc}"
        return "", printable(f"fuzzypass: error: {msg}", one_line=True) + "\n", None, None
    params = settings["params"]
    try:
        own = resolve_physics(settings["physics"], scene.physics)
        physics = _with_params(own, params) if params else settings["physics"]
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


def _progress(total: int, what: str, err: TextIO) -> tuple[Callable[[int], None], Callable[[], None]]:
    """A progress bar on ``err`` that shows itself after a second, on a terminal only (tqdm)."""
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm ships with the tune extra
        return (lambda n: None), (lambda: None)
    quiet = not (hasattr(err, "isatty") and err.isatty())  # no bar in logs and pipes
    bar = tqdm(total=total, desc=what, unit="scene", delay=1.0, file=err, leave=False, disable=quiet)
    return bar.update, bar.close


def _cmd_evaluate(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.cluster import ClusterError
    from fuzzypass.evaluation import evaluate_policies
    from fuzzypass.physics import PHYSICS
    from fuzzypass.policies import select_policies
    from fuzzypass.world import ScenarioError

    _check_ray(args)
    model = _model(args)
    system = _pass_system(args.fis, model, io)
    names = None
    if args.policies:
        try:
            names = list(select_policies([n.strip() for n in args.policies.split(",") if n.strip()]))
        except ValueError as exc:
            raise UsageError(f"--policies: {exc}") from None
    if args.physics == "both":
        if args.report:
            raise UsageError("--report: takes one physics (--physics paper or realistic), not both")
        # (planned with, judged with): each model on its own, then the cross table
        runs = [
            ("paper", "paper"),
            ("realistic", "realistic"),
            ("paper", "realistic"),
            ("realistic", "paper"),
        ]
    else:
        runs = [(args.physics, args.physics)]
    params = _physics_params(args.physics_param)
    if params and args.physics == "paper":
        _with_params(PHYSICS["paper"], params)
    named = {name: _with_params(ph, params) if name != "paper" else ph for name, ph in PHYSICS.items()}
    _join_ray(args)
    update, close = _progress(args.scenarios * len(runs), "evaluate", io.err)
    reports = []
    try:
        for planned, judged in runs:
            reports.append(
                evaluate_policies(
                    args.scenarios,
                    args.seed,
                    preset=args.preset,
                    players=args.players,
                    system=system,
                    kicks=args.kicks,
                    penalty=args.penalty,
                    kick_sigma_deg=args.kick_sigma,
                    policies=names,
                    progress=update,
                    model=model,
                    physics=named[judged],
                    planned_with=named[planned],
                    jobs=args.jobs,
                    ray=args.ray,
                )
            )
    except (ScenarioError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    except ClusterError as exc:
        return _cluster_failed(exc, io)
    finally:
        close()
    if len(reports) > 1:
        _write_evaluations(reports, args.json, io.out)
        return 0
    report = reports[0]
    out = io.out
    if args.json:
        out.write(json.dumps(report.to_dict(), allow_nan=False) + "\n")
    else:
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
    if args.report:
        from fuzzypass.report import write_report

        command = (
            "fuzzypass " + " ".join(args.argv) if args.argv[:1] == ["evaluate"] else "fuzzypass evaluate"
        )
        try:
            write_report(report, args.report, command=command)
        except OSError as exc:
            raise UsageError(f"{args.report}: cannot write the report ({exc.strerror or exc})") from None
    return 0


def _physics_note(settings: dict[str, Any]) -> str:
    """``, physics ...`` of an evaluation's header line ("" under the paper's physics)."""
    if "physics" not in settings:
        return ""
    note = f", judged with {settings['physics']} physics"
    if settings["planned_with"] != settings["physics"]:
        note += f", planned with {settings['planned_with']} physics"
    return note


def _write_stopped(report: EvaluationReport, out: TextIO) -> None:
    """The share of balls that stopped untouched, per policy (realistic physics only)."""
    stopped = {n: s.stopped_rate for n, s in report.policies.items() if s.stopped_rate is not None}
    if stopped:
        out.write("stopped untouched: " + ", ".join(f"{n} {100 * r:.1f}%" for n, r in stopped.items()) + "\n")


def _judged(report: EvaluationReport) -> str:
    return str(report.settings.get("physics", "paper"))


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


def _cmd_tune(args: argparse.Namespace, io: Streams) -> int:
    from fuzzypass.cluster import ClusterError
    from fuzzypass.physics import PHYSICS
    from fuzzypass.report import holdout_table
    from fuzzypass.tune import HOLDOUT_SEED_OFFSET, Generation, holdout_comparison, tune
    from fuzzypass.world import ScenarioError

    _check_ray(args)
    model = _model(args)
    base = _pass_system(args.fis, model, io)
    folder = os.path.dirname(os.path.abspath(args.out))
    if os.path.isdir(args.out):
        raise UsageError(f"{args.out}: is a folder; --out names the .fis file to write")
    if not os.path.isdir(folder):
        raise UsageError(f"{args.out}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise UsageError(f"{args.out}: folder {folder} is not writable")
    checkpoint = args.checkpoint or args.out + ".ckpt"
    if args.resume and not os.path.isfile(checkpoint):
        raise UsageError(f"--resume: there is no checkpoint {checkpoint} to resume from")
    if os.path.isdir(checkpoint):
        raise UsageError(f"--checkpoint {checkpoint}: is a folder; it names the checkpoint file")
    ckpt_folder = os.path.dirname(os.path.abspath(checkpoint))
    if not os.path.isdir(ckpt_folder) or not os.access(ckpt_folder, os.W_OK):
        raise UsageError(f"--checkpoint {checkpoint}: folder {ckpt_folder} does not exist or is not writable")

    physics = _with_params(PHYSICS[args.physics], _physics_params(args.physics_param))

    def report(gen: Generation) -> None:
        io.err.write(
            f"generation {gen.generation}: best training gain {gen.best_gain:.4f} m per pass, "
            f"{gen.scenes_per_second:,.0f} scenes/s\n"
        )

    _join_ray(args)
    try:
        result = tune(
            args.out,
            scenes=args.scenarios,
            seed=args.seed,
            generations=args.generations,
            rules=args.rules,
            base=base,
            preset=args.preset,
            kicks=args.kicks,
            popsize=args.popsize,
            jobs=args.jobs,
            checkpoint=checkpoint,
            resume=args.resume,
            progress=report,
            model=model,
            physics=physics,
            ray=args.ray,
        )
    except KeyboardInterrupt:
        io.err.write(
            printable(f"fuzzypass: interrupted; the best system so far is in {args.out}", one_line=True)
            + "\n"
        )
        return 130
    except (ScenarioError, ValueError) as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"{exc.filename or args.out}: cannot write ({exc.strerror or exc})") from None
    except ClusterError as exc:
        return _cluster_failed(exc, io)
    holdout = args.holdout or args.scenarios
    try:
        rows = holdout_comparison(
            {"start": base, "tuned": result.system},
            scenes=holdout,
            seed=args.seed,
            preset=args.preset,
            kicks=args.kicks,
            model=model,
            physics=physics,
            jobs=args.jobs,
            ray=args.ray,
        )
    except ClusterError as exc:
        return _cluster_failed(exc, io)
    io.out.write(
        (f"physics: {physics.name}\n" if physics.name != "paper" else "")
        + f"training: {args.scenarios} scenes, seed {args.seed}; gain {result.start_gain:.4f} -> "
        f"{result.train_gain:.4f} m per pass after {result.generations} generations\n"
        f"held-out: {holdout} scenes, seed {args.seed + HOLDOUT_SEED_OFFSET}\n"
        f"{holdout_table(rows)}\n"
        f"written: {args.out}\n"
    )
    return 0


def _check_ray(args: argparse.Namespace) -> None:
    """``--ray``: not with ``--jobs``, and Ray must be installed (checked before any work)."""
    if args.ray is None:
        return
    if args.jobs is not None:
        raise UsageError(
            "--ray and --jobs: give one (--jobs: worker processes here; --ray: tasks on a Ray cluster)"
        )
    from fuzzypass.cluster import ray_available

    if not ray_available():
        raise UsageError("--ray needs Ray: pip install 'fuzzypass[cluster]'")


def _join_ray(args: argparse.Namespace) -> None:
    """Join the cluster of ``--ray`` once the other options are checked, before any work.

    A cluster that cannot be reached is a usage error (exit 2); one that fails later, in
    the middle of the work, is an error of the run (exit 1).
    """
    if args.ray is None:
        return
    from fuzzypass.cluster import ClusterError, connect

    try:
        connect(args.ray)
    except ClusterError as exc:
        raise UsageError(f"--ray {args.ray}: {exc}") from None


def _cluster_failed(exc: Exception, io: Streams) -> int:
    """A cluster that failed in the middle of the work: one line on stderr, exit status 1."""
    io.err.write(printable(f"fuzzypass: error: the Ray cluster failed: {exc}", one_line=True) + "\n")
    return 1


def _add_ray(p: argparse.ArgumentParser | argparse._ArgumentGroup, what: str) -> None:
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        default=None,
        help=f"{what} as tasks on a Ray cluster: local (a Ray instance on this machine), auto (the "
        "cluster this machine joined with ray start) or HOST:PORT of its head; the same results "
        "as without it; not with --jobs (needs fuzzypass[cluster])",
    )


def _loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address (127.0.0.0/8, ::1) or ``localhost``.

    Example:
        >>> _loopback("127.0.0.2"), _loopback("::1"), _loopback("localhost"), _loopback("0.0.0.0")
        (True, True, True, False)
    """
    import ipaddress

    if host.strip().lower() in ("localhost", "localhost."):
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _serve_limits(args: argparse.Namespace) -> Limits:
    """The work budget of ``serve`` from its options, each checked against its range."""
    from fuzzypass.budget import Limits

    values = {
        "in_process": ("--in-process-cost", args.in_process_cost, 1.0),
        "max_cost": ("--max-cost", args.max_cost, 1.0),
        "time_limit": ("--time-limit", args.time_limit, 1.0),
        "workers": ("--workers", args.workers, 1.0),
        "upload_memory": ("--upload-memory", args.upload_memory, float(1 << 20)),
    }
    fields: dict[str, float] = {}
    for name, (option, value, scale) in values.items():
        lo, hi = Limits.RANGES[name]
        if value is None:
            continue
        if not (lo <= value * scale <= hi):  # NaN fails too
            raise UsageError(f"{option} must be in [{lo / scale:.10g}, {hi / scale:.10g}], got {value:g}")
        fields[name] = value * scale
    if fields.get("in_process", Limits.in_process) > fields.get("max_cost", Limits.max_cost):
        raise UsageError("--in-process-cost must not be over --max-cost")
    return Limits(
        in_process=int(fields.get("in_process", Limits.in_process)),
        max_cost=int(fields.get("max_cost", Limits.max_cost)),
        time_limit=float(fields.get("time_limit", Limits.time_limit)),
        workers=int(fields.get("workers", Limits.workers)),
        upload_memory=int(fields.get("upload_memory", Limits.upload_memory)),
    )


def _cmd_serve(args: argparse.Namespace, io: Streams) -> int:
    if not 0 < args.port < 65536:
        raise UsageError(f"--port must be in 1..65535, got {args.port}")
    limits = _serve_limits(args)
    model = _model(args)
    system = _pass_system(args.fis, model, io) if args.fis is not None else None
    try:
        from fuzzypass.web import serve
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    import socket

    try:  # fail early, with one line, when the port is taken
        with socket.create_server((args.host, args.port)):
            pass
    except OSError as exc:
        raise UsageError(f"cannot listen on {args.host}:{args.port} ({exc.strerror or exc})") from None
    if not _loopback(args.host):
        io.err.write(
            f"fuzzypass: warning: listening on {args.host}, beyond this machine: anyone who can reach "
            "it can use the page and its API (the default, 127.0.0.1, is this machine only)\n"
        )
        io.err.flush()
    live, log, factory = _serve_games(args, io, model, system)
    host = f"[{args.host}]" if ":" in args.host else args.host
    io.out.write(f"fuzzypass simulator: http://{host}:{args.port}/  (Ctrl-C to stop)\n")
    io.out.flush()
    try:
        serve(
            args.host,
            args.port,
            model=model,
            system=system,
            source=args.fis,
            limits=limits,
            allowed_hosts=args.allow_host,
            live=live,
            log=log,
            replay_decider=factory,
        )
    finally:
        if live is not None:
            live.close()
        if log is not None:
            log.close()
    return 0


def _serve_games(
    args: argparse.Namespace, io: Streams, model: PassModel, system: FuzzySystem | None
) -> tuple[Any, Any, Any]:
    """``serve --live`` and ``--log``: the live feed (sockets open), the indexed log, the replay decider."""
    stream_options = ("vision", "tracker", "interface")
    if not args.live and any(getattr(args, o) is not None for o in stream_options):
        raise UsageError("--vision, --tracker and --interface need --live")
    if not (args.live or args.log):
        return None, None, None
    from fuzzypass.cli_live import DEFAULT_VISION, _address, _ssl
    from fuzzypass.physics import PHYSICS

    _ssl()

    if args.live and args.team is None:
        raise UsageError("--live needs --team yellow|blue (our colour)")
    team: Any = args.team or "yellow"
    plan_system = system if system is not None else _pass_system(None, model, io)
    physics = _with_params(PHYSICS[args.physics], _physics_params(args.physics_param))

    from fuzzypass.games import DeciderSpec

    decider = DeciderSpec(
        team=team, side=args.side, preset=args.field, system=plan_system, model=model, physics=physics,
        dynamic=not args.static,
    )  # fmt: skip

    try:
        decider()
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    log = None
    if args.log:
        from fuzzypass.games import GameLog
        from fuzzypass.world.sources.ssl_log import LogFormatError

        try:
            log = GameLog.open(args.log, tracker=args.tracker is not None and not args.live)
        except LogFormatError as exc:
            raise UsageError(f"{args.log}: {exc}") from None
        except OSError as exc:
            raise UsageError(f"{args.log}: cannot read ({exc.strerror or exc})") from None
        io.err.write(f"fuzzypass: replaying {log.name} ({log.duration:.1f} s, {log.frames} frames)\n")
    live = None
    if args.live:
        from fuzzypass.web.live_feed import LiveFeed

        streams: dict[str, Any] = {}
        if args.tracker is not None:
            streams["tracker"] = _address("--tracker", args.tracker)
            if args.vision is not None:
                streams["vision"] = _address("--vision", args.vision)
        else:
            streams["vision"] = _address("--vision", args.vision or DEFAULT_VISION)
        if not args.no_referee:
            streams["referee"] = _address("--referee", args.referee)
        try:
            live = LiveFeed(streams, decider(), interface=args.interface)
        except OSError as exc:
            if log is not None:
                log.close()
            raise UsageError(str(exc.strerror or exc)) from None
        listening = ", ".join(f"{name} {address}" for name, address in streams.items())
        io.err.write(f"fuzzypass: live, {team}, listening to {listening}\n")
    io.err.flush()
    return live, log, decider


def _physics_params(pairs: Sequence[str] | None) -> dict[str, float]:
    """``--physics-param KEY=VALUE`` options as ``{"robot.v_max": 3.0, ...}``, each checked for form.

    Example:
        >>> _physics_params(["robot.v_max=3", "delay_opponent=0.1"])
        {'robot.v_max': 3.0, 'delay_opponent': 0.1}
    """
    out: dict[str, float] = {}
    for pair in pairs or ():
        key, sep, value = pair.partition("=")
        key = key.strip()
        if not sep or not key:
            raise UsageError(f"--physics-param {pair!r}: expected KEY=VALUE, e.g. robot.v_max=3")
        try:
            number = float(value)
        except ValueError:
            raise UsageError(f"--physics-param {key}: expected a number, got {value.strip()!r}") from None
        out[key] = number
    return out


def _with_params(physics: Physics, params: dict[str, float]) -> Physics:
    """``physics`` with the ``--physics-param`` values set; each value and key checked by the model.

    Raises:
        UsageError: Under the paper's physics (it has no parameters), or for a bad key or value,
            naming it.

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> _with_params(PHYSICS["realistic"], {"robot.v_max": 3.0}).robot.v_max
        3.0
        >>> _with_params(PHYSICS["realistic"], {"robot.a_max": -1.0})
        Traceback (most recent call last):
        ...
        fuzzypass.cli.UsageError: --physics-param robot.a_max: -1.0 must be positive
    """
    from fuzzypass.physics import physics_from_dict
    from fuzzypass.world import ScenarioError

    if not params:
        return physics
    if physics.name == "paper":
        raise UsageError(
            f"--physics-param {next(iter(params))}: the paper's physics has no parameters; "
            "add --physics realistic"
        )
    obj: dict[str, Any] = physics.to_dict()
    for key, value in params.items():
        *parents, leaf = key.split(".")
        node = obj
        for part in parents:
            child = node.get(part)
            if not isinstance(child, dict):
                known = ", ".join(k for k in obj if k != "model")
                raise UsageError(f"--physics-param {key}: unknown key (known: {known})")
            node = child
        node[leaf] = value
    try:
        return physics_from_dict(obj)
    except ScenarioError as exc:
        raise UsageError(f"--physics-param {str(exc).removeprefix('physics.')}") from None


def _add_physics_params(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--physics-param",
        action="append",
        metavar="KEY=VALUE",
        default=None,
        help="set one realistic-physics parameter (repeatable): ball.acc_slide, ball.acc_roll, "
        "ball.k_switch, robot.a_max, robot.v_max, v_receive, v_kick_max, delay_receiver, "
        "delay_opponent, ball_radius, robot_radius (SI units: m, s, m/s, m/s^2)",
    )


def _add_serve_games(p: argparse.ArgumentParser) -> None:
    """``serve``'s options of watched games: ``--live`` with the stream options of ``live``, ``--log``."""
    from fuzzypass.cli_live import add_stream_options
    from fuzzypass.physics import PHYSICS
    from fuzzypass.world import DEFAULT_PRESET, FIELD_PRESETS

    g = p.add_argument_group("watched games (need the ssl extra)")
    g.add_argument("--live", action="store_true", help="watch a running game on the page (the options below)")
    g.add_argument("--log", metavar="FILE", default=None, help="a recorded log (.log or .log.gz) to replay")
    add_stream_options(g, None)
    g.add_argument(
        "--team",
        choices=("yellow", "blue"),
        default=None,
        help="our colour (needed by --live; --log: yellow)",
    )
    g.add_argument(
        "--side",
        choices=("auto", "positive", "negative"),
        default="auto",
        help="the half we defend (as `live`: auto follows the referee)",
    )
    g.add_argument(
        "--field",
        default=DEFAULT_PRESET,
        choices=sorted(FIELD_PRESETS),
        help=f"field preset until a geometry packet arrives (default {DEFAULT_PRESET})",
    )
    g.add_argument(
        "--physics", choices=sorted(PHYSICS), default="paper", help="the pass physics of the games"
    )
    g.add_argument("--static", action="store_true", help="no dynamic analysis in the games' decisions")
    _add_physics_params(g)  # type: ignore[arg-type]


def _add_model(p: argparse.ArgumentParser) -> None:
    from fuzzypass.model import PAPER, PASS_MODELS

    p.add_argument(
        "--model",
        choices=sorted(PASS_MODELS),
        default=PAPER.name,
        help=f"the pass model: its inputs and defaults (default: {PAPER.name})",
    )


def _add_compat(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--compat",
        choices=sorted(COMPAT_MODES),
        default=None,
        help="whose conventions to follow (default: fuzzylite for a .fll file, else matlab)",
    )
    p.add_argument(
        "--points",
        type=_int_in(2, MAX_POINTS),
        default=None,
        help=f"output samples, 2..{MAX_POINTS} (default: a .fll file's resolution, else the mode's)",
    )


def _add_jobs(p: argparse.ArgumentParser, what: str) -> None:
    p.add_argument(
        "--jobs",
        type=_int_in(1, MAX_JOBS),
        default=None,
        metavar="N",
        help=f"worker processes for {what} (default: every core; 1: none; smaller jobs run in-process)",
    )


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{self.prog}: {message}")


Handler = Callable[[argparse.Namespace, Streams], int]


def _presets() -> str:
    from fuzzypass.world import FIELD_PRESETS

    names = list(FIELD_PRESETS)
    return ", ".join(names[:-1]) + f" or {names[-1]}"


def _add_fis_parser(sub: Any) -> None:
    fis = sub.add_parser("fis", help="evaluate, show and explain MATLAB .fis and fuzzylite .fll systems")
    fis_sub = fis.add_subparsers(dest="fis_command", required=True, parser_class=_Parser)
    system_help = f"a .fis or .fll file (by its extension), or a shipped system: {', '.join(BUILTIN_SYSTEMS)}"

    p = fis_sub.add_parser("eval", help="evaluate a matrix of inputs, one row per line")
    p.add_argument("system", help=system_help)
    p.add_argument("inputs", help="whitespace-separated matrix file, or - for standard input")
    _add_compat(p)
    _add_jobs(p, "inputs over 4 MB")
    p.set_defaults(handler=_cmd_fis_eval)

    p = fis_sub.add_parser("show", help="variables, sets and rules in words")
    p.add_argument("system", help=system_help)
    p.add_argument(
        "--compat",
        choices=sorted(COMPAT_MODES),
        default=None,
        help="the reader's mode (default: fuzzylite for a .fll file, else matlab)",
    )
    p.set_defaults(handler=_cmd_fis_show)

    p = fis_sub.add_parser("explain", help="which rules fire for one input row, and why")
    p.add_argument("system", help=system_help)
    p.add_argument("values", nargs="+", help="one value per input")
    _add_compat(p)
    p.set_defaults(handler=_cmd_fis_explain)


def _add_plan_parser(sub: Any) -> None:
    from fuzzypass.model import PAPER, PASS_MODELS
    from fuzzypass.physics import PHYSICS

    p = sub.add_parser("plan", help="plan the best pass of one or more scenario files")
    p.add_argument("scenarios", nargs="+", help="scenario JSON files (- for standard input)")
    p.add_argument("--json", action="store_true", help="one JSON object per scene, one per line")
    p.add_argument("--static", action="store_true", help="static analysis only (no receiver motion)")
    p.add_argument(
        "--fis",
        default=None,
        help=f"the fuzzy system: {', '.join(BUILTIN_SYSTEMS)} or a .fis / .fll path (default: the model's)",
    )
    p.add_argument(
        "--radii",
        type=_int_in(0, max(m.max_radii for m in PASS_MODELS.values())),
        default=None,
        help=f"candidate rings per receiver, 0..{PAPER.max_radii} (default {PAPER.radii})",
    )
    p.add_argument(
        "--angles",
        type=_int_in(0, max(m.max_angles for m in PASS_MODELS.values())),
        default=None,
        help=f"candidates per ring, 0..{PAPER.max_angles} (default {PAPER.angles})",
    )
    p.add_argument(
        "--plot", metavar="OUT.png", help="draw the planned scene (OUT-2.png, ... for more scenes)"
    )
    p.add_argument(
        "--physics",
        choices=sorted(PHYSICS),
        default=None,
        help="the pass physics: paper (constant-speed ball) or realistic (rolling ball, accelerating "
        "robots, a chosen kick speed) with the scene file's parameters if it names the same model, else "
        'the defaults; default: the scene file\'s "physics", else paper',
    )
    _add_physics_params(p)
    _add_model(p)
    _add_jobs(p, f"{MIN_PARALLEL_FILES} files or more (without --plot or -)")
    p.set_defaults(handler=_cmd_plan)


def _add_random_parser(sub: Any) -> None:
    from fuzzypass.world import CUSTOM_MAX_PLAYERS, DEFAULT_PRESET, MIN_PLAYERS

    p = sub.add_parser("random", help="print a random scenario file (the paper's Random Positioning)")
    p.add_argument("--preset", default=DEFAULT_PRESET, help=f"field preset: {_presets()}")
    p.add_argument(
        "--players",
        type=_int_in(MIN_PLAYERS, CUSTOM_MAX_PLAYERS),
        default=None,
        help="players per side (default: the preset's)",
    )
    p.add_argument(
        "--seed",
        type=_int_in(0, MAX_SEED),
        default=None,
        help="random seed (default: a fresh one, printed on stderr)",
    )
    p.set_defaults(handler=_cmd_random)


def _add_evaluate_parser(sub: Any) -> None:
    from fuzzypass.model import PAPER
    from fuzzypass.world import CUSTOM_MAX_PLAYERS, DEFAULT_PRESET, MAX_MAGNITUDE, MIN_PLAYERS

    p = sub.add_parser(
        "evaluate", help="compare pass policies on random scenes (completion, gain, calibration)"
    )
    p.add_argument(
        "--scenarios",
        type=_int_in(1, MAX_SCENES),
        default=1000,
        help=f"random scenes, 1..{MAX_SCENES} (default 1000)",
    )
    p.add_argument(
        "--seed", type=_int_in(0, MAX_SEED), default=0, help="seed of scenes and kicks (default 0)"
    )
    p.add_argument("--preset", default=DEFAULT_PRESET, help=f"field preset: {_presets()}")
    p.add_argument(
        "--players",
        type=_int_in(MIN_PLAYERS, CUSTOM_MAX_PLAYERS),
        default=None,
        help="players per side (default: the preset's)",
    )
    p.add_argument(
        "--fis",
        default=None,
        help=f"system of the fuzzy policies (default: the model's): {', '.join(BUILTIN_SYSTEMS)} or a path",
    )
    p.add_argument(
        "--kicks", type=_int_in(1, MAX_KICKS), default=20, help=f"kicks per pass, 1..{MAX_KICKS} (default 20)"
    )
    p.add_argument(
        "--penalty",
        type=_float_in(-MAX_MAGNITUDE, MAX_MAGNITUDE),
        default=3.0,
        help="turnover penalty in metres (default 3)",
    )
    p.add_argument(
        "--kick-sigma",
        type=_float_in(0.0, MAX_KICK_SIGMA),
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
    _add_physics_params(p)
    _add_model(p)
    _add_jobs(p, "runs of 300 scenes or more (the same report whatever N)")
    _add_ray(p, "play the scene chunks")
    p.set_defaults(handler=_cmd_evaluate)


def _add_tune_parser(sub: Any) -> None:
    from fuzzypass.physics import PHYSICS
    from fuzzypass.world import DEFAULT_PRESET

    p = sub.add_parser(
        "tune", help="tune the membership functions (and rules) with CMA-ES on simulated passes"
    )
    p.add_argument(
        "--scenarios",
        type=_int_in(1, MAX_SCENES),
        default=1000,
        help=f"training scenes, 1..{MAX_SCENES} (default 1000)",
    )
    p.add_argument(
        "--seed",
        type=_int_in(0, MAX_TUNE_SEED),
        default=0,
        help="seed of scenes, kicks and CMA-ES (default 0)",
    )
    p.add_argument(
        "--out", required=True, help="where the tuned .fis goes (rewritten after every generation)"
    )
    p.add_argument(
        "--generations", type=_int_in(1, MAX_GENERATIONS), default=30, help="CMA-ES generations (default 30)"
    )
    p.add_argument("--rules", action="store_true", help="also tune the rule consequents")
    p.add_argument("--fis", default=None, help="starting system (default: the model's)")
    p.add_argument("--preset", default=DEFAULT_PRESET, help="field preset of the scenes")
    p.add_argument("--kicks", type=_int_in(1, MAX_KICKS), default=20, help="kicks per pass (default 20)")
    p.add_argument(
        "--popsize", type=_int_in(2, MAX_POPSIZE), default=None, help="CMA-ES population (default: CMA-ES's)"
    )
    p.add_argument(
        "--holdout",
        type=_int_in(1, MAX_SCENES),
        default=None,
        help="held-out scenes (default: as many as training)",
    )
    p.add_argument(
        "--jobs",
        "--workers",
        dest="jobs",
        type=_int_in(1, MAX_JOBS),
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
    _add_ray(p, "score every generation's candidates")
    p.add_argument(
        "--physics",
        choices=sorted(PHYSICS),
        default="paper",
        help="physics that plans and judges every training and held-out pass (default paper)",
    )
    _add_physics_params(p)
    _add_model(p)
    p.set_defaults(handler=_cmd_tune)


def _add_live_parsers(sub: Any) -> None:
    from fuzzypass.cli_live import add_parsers

    add_parsers(sub)


def _add_serve_parser(sub: Any) -> None:
    from fuzzypass.budget import Limits

    p = sub.add_parser("serve", help="the simulation page in the browser (needs the web extra)")
    p.add_argument("--host", default="127.0.0.1", help="interface to listen on (default: loopback only)")
    p.add_argument("--port", type=int, default=8000, help="port (default 8000)")
    p.add_argument(
        "--allow-host",
        action="append",
        default=[],
        metavar="NAME",
        help="a Host name the server answers besides the bound address, localhost, 127.0.0.1 and [::1] "
        "(repeatable; requests naming any other host get 400, against DNS rebinding)",
    )
    p.add_argument(
        "--fis", default=None, help="the system a new browser session starts with (default: the model's)"
    )
    d = Limits()
    p.add_argument(
        "--max-cost",
        type=float,
        default=None,
        metavar="UNITS",
        help=f"refuse a request estimated over this many cost units (default {d.max_cost:.0e})",
    )
    p.add_argument(
        "--in-process-cost",
        type=float,
        default=None,
        metavar="UNITS",
        help=f"run requests up to this cost in the server, others in workers (default {d.in_process:.0e})",
    )
    p.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="SECONDS",
        help=f"stop a worker's request after this long, with a 503 (default {d.time_limit:g})",
    )
    p.add_argument(
        "--workers", type=int, default=None, help=f"worker processes for dear requests (default {d.workers})"
    )
    p.add_argument(
        "--upload-memory",
        type=float,
        default=None,
        metavar="MB",
        help=f"memory for uploaded systems over all sessions, MiB (default {d.upload_memory >> 20})",
    )
    _add_model(p)
    _add_serve_games(p)
    p.set_defaults(handler=_cmd_serve)


#: The commands, in the order of ``fuzzypass --help``; each adds its own parser(s).
_COMMANDS: dict[str, Callable[[Any], None]] = {
    "fis": _add_fis_parser,
    "plan": _add_plan_parser,
    "random": _add_random_parser,
    "evaluate": _add_evaluate_parser,
    "tune": _add_tune_parser,
    "live": _add_live_parsers,
    "replay": _add_live_parsers,
    "record": _add_live_parsers,
    "serve": _add_serve_parser,
}


def _build_parser(words: Sequence[str] | None = None) -> _Parser:
    """The parser of ``words``: only the named command's options when the first word is one.

    Each command imports what its options need (presets, models, physics), so
    ``fis eval`` does not wait for the planner and the simulator to load.
    """
    parser = _Parser(prog="fuzzypass", description="Pass decisions for robot soccer with fuzzy logic.")
    from fuzzypass import __version__

    parser.add_argument("--version", action="version", version=f"fuzzypass {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    first = words[0] if words else None
    if first in _COMMANDS:
        _COMMANDS[first](sub)
    else:  # help, a mistake, or no command: all of them
        for add in dict.fromkeys(_COMMANDS.values()):
            add(sub)
    return parser


def main(
    argv: Sequence[str] | None = None,
    *,
    stdout: TextIO | None = None,
    stderr: TextIO | None = None,
    stdin: TextIO | None = None,
) -> int:
    """Run the command line; returns the exit status (0 ok, 2 user error).

    Args:
        argv: Arguments without the program name (default: ``sys.argv[1:]``).
        stdout: Output stream (default: the process's).
        stderr: Error stream (default: the process's).
        stdin: Input stream (default: the process's).
    """
    from fuzzypass.memory import keep_freed_memory

    keep_freed_memory()
    io = Streams(out=stdout or sys.stdout, err=stderr or sys.stderr, inp=stdin or sys.stdin)
    err = io.err
    words = list(sys.argv[1:] if argv is None else argv)
    try:
        with warnings.catch_warnings():
            # Third-party warnings (numpy, cma, ...) are not for the user; ours still show.
            warnings.simplefilter("ignore")
            warnings.filterwarnings("default", module=r"fuzzypass(\.|$)")
            with contextlib.redirect_stdout(io.out):  # --help and --version
                args = _build_parser(words).parse_args(words)
            args.argv = words
            handler: Handler = args.handler
            return handler(args, io)
    except UsageError as exc:
        err.write(printable(f"fuzzypass: error: {exc}", one_line=True) + "\n")
        return 2
    except KeyboardInterrupt:
        err.write("fuzzypass: interrupted\n")
        return 130
    except BrokenPipeError:
        return 0
    except SystemExit as exc:  # --help / --version
        return int(exc.code or 0)
    except MemoryError:
        err.write("fuzzypass: error: out of memory; try a smaller input\n")
        return 1
    except Exception as exc:  # the last resort: a bug, never a user's mistake
        err.write(
            printable(f"fuzzypass: internal error: {_describe(exc)} ({ISSUES_HINT})", one_line=True) + "\n"
        )
        return 70


def _describe(exc: BaseException) -> str:
    try:
        text = str(exc)
    except Exception:  # a message that cannot be written is still an error
        text = ""
    first = text.splitlines()[0] if text else ""
    return f"{type(exc).__name__}: {first}" if first else type(exc).__name__


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

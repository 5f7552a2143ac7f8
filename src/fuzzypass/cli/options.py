"""The options and checks that several ``fuzzypass`` commands share.

The user's error (:class:`UsageError`), the streams a command writes to
(:class:`Streams`), the parser that turns argparse's complaints into usage
errors, the range-checked argument types, and the options of the pass model,
the fuzzy system, the physics, worker processes and the Ray cluster with the
checks that go with them. Every check runs before any work starts; a failed
one is a :class:`UsageError` (one line, exit status 2).

Only the standard library and the fuzzy engine are imported here; what an
option needs beyond them (models, physics, presets, Ray) is imported when the
option is added or checked, so that ``fis eval`` starts fast.

Example:
    >>> parse = int_in(1, 3)
    >>> parse("2")
    2
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TextIO

from fuzzypass.fuzzy.text import printable, show_text
from fuzzypass.parallel import MAX_JOBS

if TYPE_CHECKING:
    from fuzzypass.model import PassModel
    from fuzzypass.physics import Physics

__all__ = [
    "MAX_KICKS",
    "MAX_SCENES",
    "MAX_SEED",
    "CommandParser",
    "Handler",
    "ParamValue",
    "Streams",
    "UsageError",
    "add_jobs",
    "add_model",
    "add_physics_params",
    "add_ray",
    "check_ray",
    "cluster_failed",
    "float_in",
    "int_in",
    "join_ray",
    "model_of",
    "physics_of",
    "physics_params",
    "presets_text",
    "with_params",
]

# The ranges of the arguments several commands take, checked before any work starts (the same
# as the API's where they overlap: seeds, players, kick error, candidate rings and angles).
MAX_SCENES = 50_000
"""Most random scenes of ``evaluate`` and ``tune`` (and held-out scenes)."""
MAX_KICKS = 200
"""Most simulated kicks per pass."""
MAX_SEED = 2**63 - 1
"""Largest seed of ``random`` and ``evaluate``."""


class UsageError(Exception):
    """A user error: printed as one line, exit status 2."""


@dataclass(frozen=True)
class Streams:
    """The streams a command reads and writes: those :func:`fuzzypass.cli.main` was given."""

    out: TextIO
    err: TextIO
    inp: TextIO


Handler = Callable[[argparse.Namespace, Streams], int]
"""A command: its parsed arguments and streams in, its exit status out."""


class CommandParser(argparse.ArgumentParser):
    """An argument parser whose errors are :class:`UsageError` (one line, exit 2), not argparse's exit.

    Example:
        >>> CommandParser(prog="fuzzypass x").parse_args(["--nope"])
        Traceback (most recent call last):
        ...
        fuzzypass.cli.options.UsageError: fuzzypass x: unrecognized arguments: --nope
    """

    def error(self, message: str) -> None:  # type: ignore[override]
        """Raise the message as a :class:`UsageError` naming the command."""
        raise UsageError(f"{self.prog}: {message}")


def int_in(lo: int, hi: int) -> Callable[[str], int]:
    """An argparse ``type=``: an integer in ``lo..hi``.

    Example:
        >>> int_in(0, 9)("7")
        7
        >>> int_in(0, 9)("10")
        Traceback (most recent call last):
        ...
        argparse.ArgumentTypeError: must be in 0..9, got '10'
    """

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


def float_in(lo: float, hi: float) -> Callable[[str], float]:
    """An argparse ``type=``: a finite number in ``[lo, hi]`` (``-0`` is 0).

    Example:
        >>> float_in(-1.0, 1.0)("-0")
        0.0
    """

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


def add_model(p: argparse.ArgumentParser) -> None:
    """Add ``--model``: the pass model, by name (default: the paper's).

    Example:
        >>> p = CommandParser()
        >>> add_model(p)
        >>> p.parse_args([]).model
        'paper'
    """
    from fuzzypass.model import PAPER, PASS_MODELS

    p.add_argument(
        "--model",
        choices=sorted(PASS_MODELS),
        default=PAPER.name,
        help=f"the pass model: its inputs and defaults (default: {PAPER.name})",
    )


def model_of(args: argparse.Namespace) -> PassModel:
    """The pass model of ``--model``.

    Example:
        >>> model_of(argparse.Namespace(model="paper")).name
        'paper'
    """
    from fuzzypass.model import PASS_MODELS

    return PASS_MODELS[args.model]


def add_physics_params(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--physics-param KEY=VALUE`` or ``KEY=LOW:HIGH`` (repeatable): one realistic parameter each.

    Example:
        >>> p = CommandParser()
        >>> add_physics_params(p)
        >>> p.parse_args(["--physics-param", "robot.v_max=3", "--physics-param", "v_receive=2"]).physics_param
        ['robot.v_max=3', 'v_receive=2']
    """
    p.add_argument(
        "--physics-param",
        action="append",
        metavar="KEY=VALUE",
        default=None,
        help="set one realistic-physics parameter (repeatable): ball.acc_slide, ball.acc_roll, "
        "ball.k_switch, robot.a_max, robot.v_max (our robots), opponent.a_max, opponent.v_max "
        "(the opponents'; unset: the same as ours), v_receive, v_kick_max, delay_receiver, "
        "delay_opponent, ball_radius, robot_radius (SI units: m, s, m/s, m/s^2); KEY=LOW:HIGH "
        "gives an interval (its middle is the nominal value): the planner then grades every pass "
        "at the interval's ends too (the kinder carpet against the fastest opponents, never above "
        "the middle's grade)",
    )
    p.add_argument(
        "--physics-from",
        metavar="FILE",
        default=None,
        help='take the realistic-physics parameters measured by fuzzypass physics --json (its "params"); '
        "--physics-param values go over them",
    )


ParamValue = float | tuple[float, float]
"""A ``--physics-param`` value: a number, or an interval ``(low, high)`` (``KEY=LOW:HIGH``)."""

#: The largest ``--physics-from`` file read, bytes.
MAX_PHYSICS_FILE = 1 << 20


def physics_file(path: str, option: str = "--physics-from") -> dict[str, ParamValue]:
    """The parameters of ``--physics-from FILE``: the ``params`` of ``fuzzypass physics --json``.

    The file is the JSON object ``fuzzypass physics --json`` writes (its ``"params"``, by the keys
    of ``--physics-param``), or that ``"params"`` object alone.

    Raises:
        UsageError: The file cannot be read, is larger than :data:`MAX_PHYSICS_FILE`, is not such
            JSON, or holds a bad key or value, naming the file and the problem.

    Example:
        >>> import json, os, tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     path = os.path.join(d, "physics.json")
        ...     with open(path, "w") as f:
        ...         _ = f.write(json.dumps({"params": {"ball.acc_roll": -0.7, "robot.a_max": 2.9}}))
        ...     physics_file(path)
        {'ball.acc_roll': -0.7, 'robot.a_max': 2.9}
    """
    from fuzzypass.physics import PHYSICS
    from fuzzypass.validation import parse_json
    from fuzzypass.world import ScenarioError

    where = f"{option} {path}"
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_PHYSICS_FILE + 1)
    except OSError as exc:
        raise UsageError(f"{where}: cannot read ({exc.strerror or exc})") from None
    if len(data) > MAX_PHYSICS_FILE:
        raise UsageError(f"{where}: larger than {MAX_PHYSICS_FILE} bytes")
    try:
        obj = parse_json(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise UsageError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    except ScenarioError as exc:
        raise UsageError(f"{where}: {exc}") from None
    params = obj.get("params", obj) if isinstance(obj, dict) else None
    if not isinstance(params, dict) or not params:
        raise UsageError(f'{where}: expected the JSON object of fuzzypass physics --json (with "params")')
    out: dict[str, ParamValue] = {}
    for key, value in params.items():
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise UsageError(f"{where}: params.{key}: expected a finite number, got {json.dumps(value)[:40]}")
        out[key] = float(value)
    with_params(PHYSICS["realistic"], out, where)  # every key and value checked, naming the file
    return out


def given_params(args: argparse.Namespace) -> dict[str, ParamValue]:
    """The physics parameters a command was given: ``--physics-from``'s, then ``--physics-param``'s over them.

    Example:
        >>> given_params(argparse.Namespace(physics_from=None, physics_param=["robot.v_max=3"]))
        {'robot.v_max': 3.0}
    """
    params = physics_file(args.physics_from) if getattr(args, "physics_from", None) else {}
    return {**params, **physics_params(args.physics_param)}


def physics_params(pairs: Sequence[str] | None, option: str = "--physics-param") -> dict[str, ParamValue]:
    """``--physics-param`` options as ``{"robot.v_max": 3.0, "ball.acc_roll": (-0.4, -0.26), ...}``.

    ``KEY=VALUE`` is a number, ``KEY=LOW:HIGH`` an interval (a pair), each checked for form here
    (finite numbers); the values themselves are checked by :func:`with_params`.

    Raises:
        UsageError: A pair that is not ``KEY=VALUE`` or ``KEY=LOW:HIGH``, or a value that is not a
            finite number, naming the key.

    Example:
        >>> physics_params(["robot.v_max=3", "delay_opponent=0.1", "ball.acc_roll=-0.40:-0.26"])
        {'robot.v_max': 3.0, 'delay_opponent': 0.1, 'ball.acc_roll': (-0.4, -0.26)}
        >>> physics_params(["ball.acc_roll=-0.4:x"])
        Traceback (most recent call last):
        ...
        fuzzypass.cli.options.UsageError: --physics-param ball.acc_roll: expected a number, got 'x'
    """
    out: dict[str, ParamValue] = {}
    for pair in pairs or ():
        key, sep, value = pair.partition("=")
        key = key.strip()
        if not sep or not key:
            raise UsageError(f"{option} {pair!r}: expected KEY=VALUE or KEY=LOW:HIGH, e.g. robot.v_max=3")
        parts = value.split(":")
        if len(parts) > 2:
            raise UsageError(f"{option} {key}: expected VALUE or LOW:HIGH, got {value.strip()!r}")
        numbers = []
        for part in parts:
            try:
                number = float(part)
            except ValueError:
                raise UsageError(f"{option} {key}: expected a number, got {part.strip()!r}") from None
            if not math.isfinite(number):
                raise UsageError(f"{option} {key}: {number} is not a finite number")
            numbers.append(number)
        out[key] = numbers[0] if len(numbers) == 1 else (numbers[0], numbers[1])
    return out


def with_params(physics: Physics, params: dict[str, ParamValue], option: str = "--physics-param") -> Physics:
    """``physics`` with the ``--physics-param`` values set; each value and key checked by the model.

    ``opponent.a_max`` and ``opponent.v_max`` set the opponents' limits; one left unset is the
    same as ours (``robot.*``, after this call's values), as in the scene file. An interval
    ``(low, high)`` makes the answer a :class:`~fuzzypass.physics.PhysicsRange` whose nominal
    value for that key is the interval's middle; a scene's own intervals stay, but for the keys
    set here (a number makes its key a point again).

    Raises:
        UsageError: Under the paper's physics (it has no parameters), or for a bad key, value or
            interval, naming it.

    Example:
        >>> from fuzzypass.physics import PHYSICS
        >>> with_params(PHYSICS["realistic"], {"robot.v_max": 3.0}).robot.v_max
        3.0
        >>> with_params(PHYSICS["realistic"], {"robot.a_max": 2.0, "opponent.v_max": 2.2}).opponent
        RobotModel(a_max=2.0, v_max=2.2)
        >>> r = with_params(PHYSICS["realistic"], {"ball.acc_roll": (-0.40, -0.26)})
        >>> r.ball.acc_roll, r.intervals
        (-0.33, {'ball.acc_roll': (-0.4, -0.26)})
        >>> with_params(PHYSICS["realistic"], {"robot.a_max": -1.0})
        Traceback (most recent call last):
        ...
        fuzzypass.cli.options.UsageError: --physics-param robot.a_max: -1.0 must be positive
        >>> with_params(PHYSICS["realistic"], {"ball.acc_roll": (0.26, 0.40)})  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        fuzzypass.cli.options.UsageError: --physics-param ball.acc_roll: 0.26 must be negative ...
    """
    from fuzzypass.physics import PhysicsRange, RealisticPhysics, physics_from_dict
    from fuzzypass.world import ScenarioError

    if not params:
        return physics
    if not isinstance(physics, RealisticPhysics):
        raise UsageError(
            f"{option} {next(iter(params))}: the paper's physics has no parameters; add --physics realistic"
        )
    points = {k: v for k, v in params.items() if not isinstance(v, tuple)}
    ranges = {k: v for k, v in params.items() if isinstance(v, tuple)}
    obj: dict[str, Any] = RealisticPhysics.to_dict(physics)  # the nominal values (a range's too)
    keys = [k for k in obj if k != "model"]
    if "opponent" not in keys:
        keys.insert(keys.index("robot") + 1, "opponent")
    known = ", ".join(keys)
    for key, value in points.items():
        *parents, leaf = key.split(".")
        if parents[:1] == ["opponent"]:
            obj.setdefault("opponent", {})  # the same as ours until set: what is unset stays ours
        node = obj
        for part in parents:
            child = node.get(part)
            if not isinstance(child, dict):
                raise UsageError(f"{option} {key}: unknown key (known: {known})")
            node = child
        node[leaf] = value
    try:
        point = physics_from_dict(obj)
    except ScenarioError as exc:
        raise UsageError(f"{option} {str(exc).removeprefix('physics.')}") from None
    assert isinstance(point, RealisticPhysics)
    kept = physics.intervals if isinstance(physics, PhysicsRange) else {}
    kept = {k: v for k, v in kept.items() if k not in params}  # a number makes its key a point again
    if not ranges and not kept:
        return point
    try:
        nominal = PhysicsRange.from_params({}, ranges, base=point)  # the new keys at their middles
        return PhysicsRange.of(nominal, {**kept, **nominal.intervals}) if kept else nominal
    except ScenarioError as exc:
        key = exc.path.removeprefix("interval.").partition("[")[0]
        raise UsageError(f"{option} {key}: {exc.problem}") from None


def physics_of(args: argparse.Namespace, *, intervals: bool = True) -> Physics:
    """The physics of ``--physics NAME`` with its ``--physics-param`` values.

    ``intervals=False``: a command that plans live games refuses ``KEY=LOW:HIGH`` (the geometry
    packet gives their ball, so a range of ball values would not hold it).

    Raises:
        UsageError: A bad parameter, or an interval where ``intervals`` is off.

    Example:
        >>> physics_of(argparse.Namespace(physics="realistic", physics_param=["robot.v_max=2"])).robot.v_max
        2.0
    """
    from fuzzypass.physics import PHYSICS, PhysicsRange

    physics = with_params(PHYSICS[args.physics], given_params(args))
    if not intervals and isinstance(physics, PhysicsRange):
        raise UsageError(
            f"--physics-param {physics.interval[0][0]}: an interval (LOW:HIGH) is for plan, evaluate "
            "and tune; give one value"
        )
    return physics


def add_jobs(p: argparse.ArgumentParser, what: str) -> None:
    """Add ``--jobs N``: worker processes for ``what`` (default: every core).

    Example:
        >>> p = CommandParser()
        >>> add_jobs(p, "big inputs")
        >>> p.parse_args([]).jobs, p.parse_args(["--jobs", "2"]).jobs
        (None, 2)
    """
    p.add_argument(
        "--jobs",
        type=int_in(1, MAX_JOBS),
        default=None,
        metavar="N",
        help=f"worker processes for {what} (default: every core; 1: none; smaller jobs run in-process)",
    )


def presets_text() -> str:
    """The field presets' names for a help text: ``a, b or c``.

    Example:
        >>> presets_text()
        'paper, ssl-a or ssl-b'
    """
    from fuzzypass.world import FIELD_PRESETS

    names = list(FIELD_PRESETS)
    return ", ".join(names[:-1]) + f" or {names[-1]}"


def add_ray(p: argparse.ArgumentParser | argparse._ArgumentGroup, what: str) -> None:
    """Add ``--ray ADDRESS``: do ``what`` as tasks on a Ray cluster.

    Example:
        >>> p = CommandParser()
        >>> add_ray(p, "play the scenes")
        >>> p.parse_args(["--ray", "local"]).ray, p.parse_args(["--ray-timeout", "2"]).ray_timeout
        ('local', 2.0)
    """
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        default=None,
        help=f"{what} as tasks on a Ray cluster: local (a Ray instance on this machine), auto (the "
        "cluster this machine joined with ray start) or HOST:PORT of its head; the same results "
        "as without it; not with --jobs (needs fuzzypass[cluster])",
    )
    p.add_argument(
        "--ray-timeout",
        type=float_in(0.1, 600.0),
        default=10.0,
        metavar="SECONDS",
        help="how long --ray's HOST:PORT has to answer before the command gives up, exit 2 (default 10)",
    )


def check_ray(args: argparse.Namespace) -> None:
    """``--ray``: not with ``--jobs``, and Ray must be installed (checked before any work).

    Raises:
        UsageError: Both options are given, or Ray is not installed.

    Example:
        >>> try:
        ...     check_ray(argparse.Namespace(ray="local", jobs=2))
        ... except UsageError as exc:
        ...     print(str(exc)[:30])
        --ray and --jobs: give one (--
    """
    if args.ray is None:
        return
    if args.jobs is not None:
        raise UsageError(
            "--ray and --jobs: give one (--jobs: worker processes here; --ray: tasks on a Ray cluster)"
        )
    from fuzzypass.cluster import ray_available

    if not ray_available():
        raise UsageError("--ray needs Ray: pip install 'fuzzypass[cluster]'")


def join_ray(args: argparse.Namespace) -> None:
    """Join the cluster of ``--ray`` once the other options are checked, before any work.

    A cluster that cannot be reached, or does not answer within ``--ray-timeout`` seconds,
    is a usage error (exit 2); one that fails later, in the middle of the work, is an error
    of the run (exit 1, :func:`cluster_failed`).

    Raises:
        UsageError: The cluster cannot be reached, naming its address.

    Example:
        >>> join_ray(argparse.Namespace(ray=None))  # no --ray: nothing to join
    """
    if args.ray is None:
        return
    from fuzzypass.cluster import ClusterError, connect

    try:
        connect(args.ray, timeout=getattr(args, "ray_timeout", None) or 10.0)
    except ClusterError as exc:
        raise UsageError(f"--ray {args.ray}: {exc}") from None


def cluster_failed(exc: Exception, io: Streams) -> int:
    """A cluster that failed in the middle of the work: one line on stderr, exit status 1.

    Example:
        >>> import io as _io, sys
        >>> cluster_failed(RuntimeError("node lost"), Streams(sys.stdout, sys.stdout, _io.StringIO()))
        fuzzypass: error: the Ray cluster failed: node lost
        1
    """
    io.err.write(printable(f"fuzzypass: error: the Ray cluster failed: {exc}", one_line=True) + "\n")
    return 1

"""What the commands of games share: ``live``, ``record``, ``replay`` and ``serve --live`` / ``--log``.

The ``ssl`` extra check, the stream addresses (one parser for every address
option; the streams, their default addresses and log record types are the
table :data:`fuzzypass.world.sources.streams.STREAMS`), the check that a sender
stays on this machine, the decider of the world options, SIGTERM as Ctrl-C,
the decision loop's summary line, and the argparse builders of the world
options and the stream options.

Nothing here imports the world, the network or protobuf code at import time:
the commands that need them import them when they run, so the other commands
never load them.

Example:
    >>> address("--vision", "127.0.0.1:10006")
    Address(host='127.0.0.1', port=10006)
"""

from __future__ import annotations

import argparse
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from fuzzypass.cli.options import (
    Streams,
    UsageError,
    add_model,
    add_physics_params,
    float_in,
    int_in,
    model_of,
    physics_of,
)
from fuzzypass.cli.pass_systems import plan_system
from fuzzypass.fuzzy.text import printable

if TYPE_CHECKING:
    from fuzzypass.decisions import Decider, DecisionStats
    from fuzzypass.physics import Physics
    from fuzzypass.world.sources.streams import Address

__all__ = [
    "add_actions",
    "add_field",
    "add_hold",
    "add_stream_options",
    "add_world",
    "address",
    "decider_of",
    "default_address",
    "game_physics",
    "listen_addresses",
    "log_reader",
    "loopback_only",
    "require_ssl",
    "stop_on_sigterm",
    "write_summary",
]


def require_ssl() -> None:
    """Games need the ``ssl`` extra (protobuf): a usage error naming it when it is not installed.

    Raises:
        UsageError: protobuf is not installed.

    Example:
        >>> require_ssl()  # the test environment has the ssl extra
    """
    import importlib.util

    try:
        found = importlib.util.find_spec("google.protobuf") is not None
    except ImportError:  # no "google" package at all
        found = False
    if not found:
        raise UsageError("live games need the ssl extra: pip install 'fuzzypass[ssl]'")


def default_address(stream: str) -> str:
    """The league's address of a stream, as the command line writes it (``HOST:PORT``).

    Example:
        >>> default_address("vision"), default_address("referee")
        ('224.5.23.2:10006', '224.5.23.1:10003')
    """
    from fuzzypass.world.sources.streams import STREAMS

    return str(STREAMS[stream].address)


def address(option: str, text: str) -> Address:
    """The ``HOST:PORT`` of an address option, a usage error naming the option if it does not parse.

    Example:
        >>> address("--referee", "224.5.23.1")
        Traceback (most recent call last):
        ...
        fuzzypass.cli.options.UsageError: --referee: '224.5.23.1': expected HOST:PORT, e.g. 224.5.23.2:10006
    """
    from fuzzypass.world.sources.streams import parse_address

    try:
        return parse_address(text)
    except ValueError as exc:
        raise UsageError(f"{option}: {exc}") from None


def listen_addresses(args: argparse.Namespace) -> dict[str, Address]:
    """The streams ``live`` and ``serve --live`` listen to, by name, from the stream options.

    The table's rule (:func:`~fuzzypass.world.sources.streams.stream_addresses`): with
    ``--tracker``, the tracker, and vision if ``--vision`` is given (for the geometry only);
    else vision (the league's address when not given). Then the referee unless
    ``--no-referee``.

    Raises:
        UsageError: An address that does not parse, naming its option.

    Example:
        >>> ns = argparse.Namespace(tracker="127.0.0.1:10010", vision=None, referee="", no_referee=True)
        >>> listen_addresses(ns)
        {'tracker': Address(host='127.0.0.1', port=10010)}
    """
    from fuzzypass.world.sources.streams import StreamAddressError, stream_addresses

    # Without a tracker an empty --vision is the league's address, as it always was.
    vision = args.vision if args.tracker is not None else (args.vision or None)
    try:
        return stream_addresses(vision, args.tracker, None if args.no_referee else args.referee)
    except StreamAddressError as exc:
        raise UsageError(f"--{exc.stream}: {exc}") from None


def loopback_only(option: str, target: Address, allow: bool) -> None:
    """A sender's address stays on this machine unless ``allow`` (``--allow-remote``).

    Raises:
        UsageError: The address is beyond this machine and ``allow`` is false.

    Example:
        >>> loopback_only("--out", address("--out", "127.0.0.1:9"), False)
    """
    from fuzzypass.world.sources.udp import is_loopback

    if not allow and not is_loopback(target.host):
        raise UsageError(
            f"{option} {target}: sends beyond this machine; give --allow-remote to do that "
            "(the default allows loopback addresses only)"
        )


def decider_of(args: argparse.Namespace, io: Streams) -> Decider:
    """The decision loop of the world options (team, side, field, system, physics, model).

    Raises:
        UsageError: A bad system, physics parameter or world option.

    Example:
        >>> import io as _io, sys
        >>> from fuzzypass.cli.options import CommandParser
        >>> p = CommandParser()
        >>> add_world(p)
        >>> io = Streams(sys.stdout, sys.stderr, _io.StringIO())
        >>> decider_of(p.parse_args(["--team", "blue"]), io).world.team
        'blue'
    """
    from fuzzypass.decisions import Decider
    from fuzzypass.world.live import WorldModel

    model = model_of(args)
    physics = game_physics(args)
    system = plan_system(args.fis, model, io, measured=physics == "measured")
    try:
        world = WorldModel(team=args.team, side=args.side, preset=args.field)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    hold = getattr(args, "hold", None)
    try:
        return Decider(
            world, system, dynamic=not args.static, physics=physics, model=model,
            shots=getattr(args, "shots", False), chips=getattr(args, "chips", False),
            **({} if hold is None else {"hold": hold}),
        )  # fmt: skip
    except ValueError as exc:  # shots or chips with a model that cannot rate them
        raise UsageError(str(exc)) from None


def add_field(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--field PRESET``: the field until a geometry packet arrives.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> p = CommandParser()
        >>> add_field(p)
        >>> p.parse_args(["--field", "ssl-b"]).field
        'ssl-b'
    """
    from fuzzypass.world import DEFAULT_PRESET, FIELD_PRESETS

    p.add_argument(
        "--field",
        default=DEFAULT_PRESET,
        choices=sorted(FIELD_PRESETS),
        help=f"field preset used until a geometry packet arrives (default {DEFAULT_PRESET})",
    )


def log_reader(path: str) -> Any:
    """A :class:`~fuzzypass.world.sources.ssl_log.LogReader` of ``path``.

    Raises:
        UsageError: A file that is not a league log (naming the byte offset), or one that cannot be read.
    """
    from fuzzypass.world.sources.ssl_log import LogFormatError, LogReader

    try:
        return LogReader(path)
    except LogFormatError as exc:
        raise UsageError(f"{path}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read ({exc.strerror or exc})") from None


def game_physics(args: argparse.Namespace) -> Physics | str:
    """The physics a game is planned with: ``--physics``, or ``"measured"`` (learned from the stream).

    Raises:
        UsageError: ``--physics-param`` or ``--physics-from`` with ``measured`` (the stream gives the
            values), or a bad one.
    """
    from fuzzypass.decisions import MEASURED

    if args.physics == MEASURED:
        given = "--physics-from" if getattr(args, "physics_from", None) else "--physics-param"
        if args.physics_param or given == "--physics-from":
            raise UsageError(f"{given}: with --physics measured the stream gives the values")
        return MEASURED
    return physics_of(args, intervals=False)


@contextmanager
def stop_on_sigterm() -> Iterator[None]:
    """SIGTERM ends a run like Ctrl-C (with its summary).

    Example:
        >>> with stop_on_sigterm():
        ...     pass
    """

    def stop(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    try:
        old = signal.signal(signal.SIGTERM, stop)
    except ValueError:  # not the main thread (tests calling main() from a thread)
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def write_summary(stats: DecisionStats, io: Streams, extra: str = "") -> None:
    """The decision loop's counts on ``io.err``, then ``extra`` (a note, or nothing).

    Example:
        >>> import io as _io, sys
        >>> from fuzzypass.decisions import DecisionStats
        >>> err = _io.StringIO()
        >>> write_summary(DecisionStats(), Streams(sys.stdout, err, _io.StringIO()))
        >>> err.getvalue().startswith("fuzzypass: ")
        True
    """
    io.err.write(printable("fuzzypass: " + stats.text().rstrip("\n"), one_line=False) + "\n" + extra)
    io.err.flush()


def add_world(p: argparse.ArgumentParser, both: bool = False) -> None:
    """Add the world options of ``live`` and ``replay`` (``both``: ``--team both`` too, replay's).

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> p = CommandParser()
        >>> add_world(p, both=True)
        >>> args = p.parse_args(["--team", "both"])
        >>> args.team, args.side, args.physics
        ('both', 'auto', 'paper')
    """
    from fuzzypass.physics import PHYSICS

    if both:
        p.add_argument(
            "--team",
            choices=("yellow", "blue", "both"),
            required=True,
            help="our colour; both: plan for each team (the many-logs mode: NAME.TEAM.decisions.jsonl, "
            "each team's passing chances in the summary; a fixed --side is yellow's half)",
        )
    else:
        p.add_argument("--team", choices=("yellow", "blue"), required=True, help="our colour")
    p.add_argument(
        "--side",
        choices=("auto", "positive", "negative"),
        default="auto",
        help="the half we defend: positive (our goal on +x), negative, or auto: the referee's "
        "blue_team_on_positive_half, else negative (we attack +x)",
    )
    add_field(p)
    p.add_argument("--fis", default=None, help="the fuzzy system (default: the model's)")
    p.add_argument("--static", action="store_true", help="no dynamic analysis (the receiver does not move)")
    p.add_argument(
        "--physics",
        choices=[*sorted(PHYSICS), "measured"],
        default="paper",
        help="the pass physics (realistic: the geometry's two-phase ball model when it has one; "
        "measured: realistic, with the ball and both teams' robots measured from the stream as it goes)",
    )
    add_physics_params(p)
    add_model(p)
    add_hold(p)
    add_actions(p)
    p.add_argument("--max-frames", type=int_in(1, 10**9), default=None, help="stop after this many frames")


def add_hold(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--hold MARGIN``: the hysteresis of the decision lines' ``choice`` (0: none).

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> p = CommandParser()
        >>> add_hold(p)
        >>> p.parse_args([]).hold, p.parse_args(["--hold", "0"]).hold
        (None, 0.0)
    """
    from fuzzypass.hysteresis import HOLD

    p.add_argument(
        "--hold",
        type=float_in(0.0, 10.0),
        default=None,
        metavar="MARGIN",
        help=f"keep the chosen pass over frames unless another is better by this fraction of its grade "
        f"or it is no longer feasible (default {HOLD}; 0: the best of each frame)",
    )


def add_actions(p: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--shots`` and ``--chips``: the actions planned beside the flat passes (default: passes only).

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> p = CommandParser()
        >>> add_actions(p)
        >>> a = p.parse_args(["--shots"])
        >>> a.shots, a.chips
        (True, False)
    """
    p.add_argument(
        "--shots",
        action="store_true",
        help="plan the shot on goal too: the plan's options carry their action and the held choice "
        "may be a shot (choice kind 'shot')",
    )
    p.add_argument(
        "--chips",
        action="store_true",
        help="plan chip passes too (realistic physics only: under the paper's physics the plan has "
        "no chip, as the planner's); the held choice may be a chip (choice kind 'chip')",
    )


def add_stream_options(p: argparse.ArgumentParser | argparse._ArgumentGroup, vision_default: bool) -> None:
    """Add the stream options of ``live``, ``record`` and ``serve --live`` to a parser or group.

    They are ``--vision``, ``--tracker``, ``--referee``, ``--no-referee`` and ``--interface``;
    ``--vision`` defaults to the league's address with ``vision_default`` (``record``), else
    to ``None`` (``live`` and ``serve``: the address then depends on ``--tracker``).

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> p = CommandParser()
        >>> add_stream_options(p, False)
        >>> args = p.parse_args(["--tracker"])
        >>> args.vision, args.tracker, args.referee
        (None, '224.5.23.2:10010', '224.5.23.1:10003')
    """
    vision, tracker, referee = (default_address(s) for s in ("vision", "tracker", "referee"))
    p.add_argument(
        "--vision",
        metavar="HOST:PORT",
        default=vision if vision_default else None,
        help=f"SSL-Vision (or grSim) detections (default {vision}); a unicast or loopback "
        "address binds that address",
    )
    p.add_argument(
        "--tracker",
        metavar="HOST:PORT",
        nargs="?",
        const=tracker,
        default=None,
        help=f"use a tracker's frames instead of vision (default {tracker})",
    )
    p.add_argument(
        "--referee",
        metavar="HOST:PORT",
        default=referee,
        help=f"the game controller ({referee})",
    )
    p.add_argument("--no-referee", action="store_true", help="do not listen to the referee")
    p.add_argument(
        "--interface", metavar="ADDRESS", default=None, help="local address of the interface that joins"
    )

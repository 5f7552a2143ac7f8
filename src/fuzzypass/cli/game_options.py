"""What the commands of games share: ``live``, ``record``, ``replay`` and ``serve --live`` / ``--log``.

The ``ssl`` extra check, the stream addresses (one parser for every address
option), the check that a sender stays on this machine, the decider of the
world options, SIGTERM as Ctrl-C, the decision loop's summary line, and the
argparse builders of the world options and the stream options.

Nothing here imports the network or protobuf code at import time: the
commands that need them import them when they run, so the other commands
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
    int_in,
    model_of,
    pass_system,
    physics_of,
)
from fuzzypass.fuzzy.text import printable

if TYPE_CHECKING:
    from fuzzypass.decisions import Decider, DecisionStats
    from fuzzypass.world.sources.udp import Address

__all__ = [
    "DEFAULT_REFEREE",
    "DEFAULT_TRACKER",
    "DEFAULT_VISION",
    "LOG_KIND",
    "STREAM_OF_KIND",
    "add_stream_options",
    "add_world",
    "address",
    "decider_of",
    "listen_addresses",
    "loopback_only",
    "require_ssl",
    "stop_on_sigterm",
    "write_summary",
]

#: The league's addresses (ssl-wire: vision, tracker, referee).
DEFAULT_VISION = "224.5.23.2:10006"
DEFAULT_TRACKER = "224.5.23.2:10010"
DEFAULT_REFEREE = "224.5.23.1:10003"

#: Log message types of the streams (the league's log format).
LOG_KIND = {"referee": 3, "vision": 4, "tracker": 5}
STREAM_OF_KIND = {v: k for k, v in LOG_KIND.items()}


def require_ssl() -> None:
    """Games need the ``ssl`` extra (protobuf): a usage error naming it when it is not installed.

    Raises:
        UsageError: protobuf is not installed.
    """
    import importlib.util

    try:
        found = importlib.util.find_spec("google.protobuf") is not None
    except ImportError:  # no "google" package at all
        found = False
    if not found:
        raise UsageError("live games need the ssl extra: pip install 'fuzzypass[ssl]'")


def address(option: str, text: str) -> Address:
    """The ``HOST:PORT`` of an address option, a usage error naming the option if it does not parse.

    Example:
        >>> address("--referee", "224.5.23.1")
        Traceback (most recent call last):
        ...
        fuzzypass.cli.options.UsageError: --referee: '224.5.23.1': expected HOST:PORT, e.g. 224.5.23.2:10006
    """
    from fuzzypass.world.sources.udp import parse_address

    try:
        return parse_address(text)
    except ValueError as exc:
        raise UsageError(f"{option}: {exc}") from None


def listen_addresses(args: argparse.Namespace) -> dict[str, Address]:
    """The streams ``live`` and ``serve --live`` listen to, by name, from the stream options.

    With ``--tracker``: the tracker, and vision if ``--vision`` is given (for the geometry
    only); else vision (the league's address by default). Then the referee unless
    ``--no-referee``.

    Example:
        >>> ns = argparse.Namespace(tracker="127.0.0.1:10010", vision=None, referee="", no_referee=True)
        >>> listen_addresses(ns)
        {'tracker': Address(host='127.0.0.1', port=10010)}
    """
    streams: dict[str, Any] = {}
    if args.tracker is not None:
        streams["tracker"] = address("--tracker", args.tracker)
        if args.vision is not None:  # then vision gives the geometry only
            streams["vision"] = address("--vision", args.vision)
    else:
        streams["vision"] = address("--vision", args.vision or DEFAULT_VISION)
    if not args.no_referee:
        streams["referee"] = address("--referee", args.referee)
    return streams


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
    """
    from fuzzypass.decisions import Decider
    from fuzzypass.world.live import WorldModel

    model = model_of(args)
    system = pass_system(args.fis, model, io)
    physics = physics_of(args)
    try:
        world = WorldModel(team=args.team, side=args.side, preset=args.field)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    return Decider(world, system, dynamic=not args.static, physics=physics, model=model)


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
    """The decision loop's counts on ``io.err``, then ``extra`` (a note, or nothing)."""
    io.err.write(printable("fuzzypass: " + stats.text().rstrip("\n"), one_line=False) + "\n" + extra)
    io.err.flush()


def add_world(p: argparse.ArgumentParser, both: bool = False) -> None:
    """Add the world options of ``live`` and ``replay`` (``both``: ``--team both`` too, replay's)."""
    from fuzzypass.physics import PHYSICS
    from fuzzypass.world import DEFAULT_PRESET, FIELD_PRESETS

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
    p.add_argument(
        "--field",
        default=DEFAULT_PRESET,
        choices=sorted(FIELD_PRESETS),
        help=f"field preset used until a geometry packet arrives (default {DEFAULT_PRESET})",
    )
    p.add_argument("--fis", default=None, help="the fuzzy system (default: the model's)")
    p.add_argument("--static", action="store_true", help="no dynamic analysis (the receiver does not move)")
    p.add_argument(
        "--physics",
        choices=sorted(PHYSICS),
        default="paper",
        help="the pass physics (realistic: the geometry's two-phase ball model when it has one)",
    )
    add_physics_params(p)
    add_model(p)
    p.add_argument("--max-frames", type=int_in(1, 10**9), default=None, help="stop after this many frames")


def add_stream_options(
    p: argparse.ArgumentParser | argparse._ArgumentGroup, vision_default: str | None
) -> None:
    """Add the stream options of ``live``, ``record`` and ``serve --live`` to a parser or group.

    They are ``--vision``, ``--tracker``, ``--referee``, ``--no-referee`` and ``--interface``.
    """
    p.add_argument(
        "--vision",
        metavar="HOST:PORT",
        default=vision_default,
        help=f"SSL-Vision (or grSim) detections (default {DEFAULT_VISION}); a unicast or loopback "
        "address binds that address",
    )
    p.add_argument(
        "--tracker",
        metavar="HOST:PORT",
        nargs="?",
        const=DEFAULT_TRACKER,
        default=None,
        help=f"use a tracker's frames instead of vision (default {DEFAULT_TRACKER})",
    )
    p.add_argument(
        "--referee",
        metavar="HOST:PORT",
        default=DEFAULT_REFEREE,
        help=f"the game controller ({DEFAULT_REFEREE})",
    )
    p.add_argument("--no-referee", action="store_true", help="do not listen to the referee")
    p.add_argument(
        "--interface", metavar="ADDRESS", default=None, help="local address of the interface that joins"
    )

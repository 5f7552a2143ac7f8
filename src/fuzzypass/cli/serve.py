"""``fuzzypass serve``: the simulation page and its API in the browser (needs the ``web`` extra).

Every option is checked before the server starts: the port (and that it is
free), the work budget (:class:`~fuzzypass.budget.Limits`), the system, and the
watched games: ``--live`` (the streams of ``live``, opened now) and ``--log``
(a recorded game, indexed now). Listening beyond this machine is a warning.

Example:
    >>> from fuzzypass.cli.options import CommandParser
    >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    >>> add_serve_parser(sub)
    >>> sub.choices["serve"].parse_args([]).port
    8000
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from fuzzypass.cli.game_options import (
    add_actions,
    add_field,
    add_hold,
    add_stream_options,
    game_physics,
    listen_addresses,
    require_ssl,
)
from fuzzypass.cli.options import (
    Streams,
    UsageError,
    add_model,
    add_physics_params,
    model_of,
)
from fuzzypass.cli.pass_systems import pass_system, plan_system

if TYPE_CHECKING:
    from fuzzypass.budget import Limits
    from fuzzypass.fuzzy import PassSystem
    from fuzzypass.games import DeciderSpec, GameLog
    from fuzzypass.model import PassModel
    from fuzzypass.web.live_feed import LiveFeed

__all__ = ["add_serve_parser", "is_loopback_host"]


def is_loopback_host(host: str) -> bool:
    """Whether ``host`` is a loopback address (127.0.0.0/8, ::1) or ``localhost``.

    Example:
        >>> [is_loopback_host(h) for h in ("127.0.0.2", "::1", "[::1]", "localhost", "0.0.0.0")]
        [True, True, True, True, False]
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


def _check_port(args: argparse.Namespace, io: Streams) -> None:
    """Fail early, with one line, when the port is taken; warn when listening beyond this machine."""
    import socket

    try:
        with socket.create_server((args.host, args.port)):
            pass
    except OSError as exc:
        raise UsageError(f"cannot listen on {args.host}:{args.port} ({exc.strerror or exc})") from None
    if not is_loopback_host(args.host):
        io.err.write(
            f"fuzzypass: warning: listening on {args.host}, beyond this machine: anyone who can reach "
            "it can use the page and its API (the default, 127.0.0.1, is this machine only)\n"
        )
        io.err.flush()


def _cmd_serve(args: argparse.Namespace, io: Streams) -> int:
    if not 0 < args.port < 65536:
        raise UsageError(f"--port must be in 1..65535, got {args.port}")
    limits = _serve_limits(args)
    model = model_of(args)
    system = plan_system(args.fis, model, io) if args.fis is not None else None
    try:
        from fuzzypass.web import serve
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    _check_port(args, io)
    live, log, factory = _serve_games(args, io, model, system)
    host = f"[{args.host}]" if ":" in args.host else args.host
    # the page opens in the game named on the command line: the log's replay, else the live game
    opens = "replay" if log is not None else "live" if live is not None else None
    where = f"the page opens in the replay of {log.name}; " if log is not None else ""
    where = "the page opens in the live game; " if opens == "live" else where
    io.out.write(f"fuzzypass simulator: http://{host}:{args.port}/  ({where}Ctrl-C to stop)\n")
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
            opens=opens,
        )
    finally:
        if live is not None:
            live.close()
        if log is not None:
            log.close()
    return 0


def _serve_games(
    args: argparse.Namespace, io: Streams, model: PassModel, system: PassSystem | None
) -> tuple[LiveFeed | None, GameLog | None, DeciderSpec | None]:
    """``serve --live`` and ``--log``: the live feed (sockets open), the indexed log, the replay decider."""
    stream_options = ("vision", "tracker", "interface")
    if not args.live and any(getattr(args, o) is not None for o in stream_options):
        raise UsageError("--vision, --tracker and --interface need --live")
    if not (args.live or args.log):
        return None, None, None
    require_ssl()
    if args.live and args.team is None:
        raise UsageError("--live needs --team yellow|blue (our colour)")
    decider = _game_decider(args, io, model, system)
    log = _open_log(args, io) if args.log else None
    live = _live_feed(args, io, decider, log) if args.live else None
    io.err.flush()
    return live, log, decider


def _game_decider(
    args: argparse.Namespace, io: Streams, model: PassModel, system: PassSystem | None
) -> DeciderSpec:
    """The decider of the watched games (the server's system, else the model's), checked now.

    Without ``--fis`` a measured game plans with the model's ``measured_system``, as ``replay`` does.
    """
    from fuzzypass.games import DeciderSpec
    from fuzzypass.hysteresis import HOLD

    physics = game_physics(args)
    measured = physics == "measured"
    plan_system = system if system is not None else pass_system(None, model, io, measured=measured)
    decider = DeciderSpec(
        team=args.team or "yellow", side=args.side, preset=args.field, system=plan_system, model=model,
        physics=physics, dynamic=not args.static, hold=HOLD if args.hold is None else args.hold,
        shots=args.shots, chips=args.chips,
    )  # fmt: skip
    try:
        decider()
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    return decider


def _open_log(args: argparse.Namespace, io: Streams) -> GameLog:
    """``--log``: the recorded game, opened and indexed."""
    from fuzzypass.games import GameLog
    from fuzzypass.world.sources.ssl_log import LogFormatError

    try:
        log = GameLog.open(args.log, tracker=args.tracker is not None and not args.live)
    except LogFormatError as exc:
        raise UsageError(f"{args.log}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{args.log}: cannot read ({exc.strerror or exc})") from None
    io.err.write(f"fuzzypass: replaying {log.name} ({log.duration:.1f} s, {log.frames} frames)\n")
    return log


def _live_feed(args: argparse.Namespace, io: Streams, decider: DeciderSpec, log: GameLog | None) -> LiveFeed:
    """``--live``: the decision loop on the stream sockets (opened now); the log closed if they fail."""
    from fuzzypass.web.live_feed import LiveFeed

    streams = listen_addresses(args)
    try:
        live = LiveFeed(streams, decider(), interface=args.interface)
    except OSError as exc:
        if log is not None:
            log.close()
        raise UsageError(str(exc.strerror or exc)) from None
    listening = ", ".join(f"{name} {where}" for name, where in streams.items())
    io.err.write(f"fuzzypass: live, {args.team}, listening to {listening}\n")
    return live


def _add_serve_games(p: argparse.ArgumentParser) -> None:
    """``serve``'s options of watched games: ``--live`` with the stream options of ``live``, ``--log``."""
    from fuzzypass.physics import PHYSICS

    g = p.add_argument_group("watched games (need the ssl extra)")
    g.add_argument("--live", action="store_true", help="watch a running game on the page (the options below)")
    g.add_argument("--log", metavar="FILE", default=None, help="a recorded log (.log or .log.gz) to replay")
    add_stream_options(g, False)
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
    add_field(g)
    g.add_argument(
        "--physics",
        choices=[*sorted(PHYSICS), "measured"],
        default="paper",
        help="the pass physics of the games (measured: learned from the stream as it goes; a --log's "
        "frames plan with what a replay had learned by then, from one pass over the log)",
    )
    g.add_argument("--static", action="store_true", help="no dynamic analysis in the games' decisions")
    add_physics_params(g)
    add_hold(g)
    add_actions(g)


def add_serve_parser(sub: Any) -> None:
    """Add ``serve`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_serve_parser(sub)
        >>> sub.choices["serve"].parse_args(["--port", "8080"]).port
        8080
    """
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
    add_model(p)
    _add_serve_games(p)
    p.set_defaults(handler=_cmd_serve)

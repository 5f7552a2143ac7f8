"""``fuzzypass live`` (a pass planned on every frame of a running game) and ``fuzzypass record``.

Both listen to the league's streams (vision or a tracker, and the referee) and
need the ``ssl`` extra; ``live`` writes one decision line per planned frame
(and may send it as a datagram), ``record`` writes what it receives to a log
file. Ctrl-C or SIGTERM ends either with its summary on standard error.

``live``'s summary gives the decisions a second, the p99 age of the decided frames
(``latency``: from the kernel's arrival time of their datagrams), the datagrams
dropped by kind (``unknown_source``: refused senders; ``kernel``: dropped by the
kernel, its buffer full), those read but superseded unread, and, for a stream that
two senders sent its packets to at once, one line naming both.

Example:
    >>> from fuzzypass.cli.options import CommandParser
    >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    >>> add_live_parser(sub)
    >>> sub.choices["live"].parse_args(["--team", "blue"]).referee
    '224.5.23.1:10003'
"""

from __future__ import annotations

import argparse
import time
from typing import Any

from fuzzypass.cli.game_options import (
    add_stream_options,
    add_world,
    address,
    decider_of,
    listen_addresses,
    loopback_only,
    require_ssl,
    stop_on_sigterm,
    write_summary,
)
from fuzzypass.cli.options import Streams, UsageError, int_in

__all__ = ["add_live_parser", "add_record_parser"]


def _cmd_live(args: argparse.Namespace, io: Streams) -> int:
    require_ssl()
    from fuzzypass.decisions import run_loop, write_line
    from fuzzypass.world.sources.streams import frame_streams
    from fuzzypass.world.sources.udp import Receiver, Sender

    streams = listen_addresses(args)
    out = None
    if args.out is not None:
        out = address("--out", args.out)
        loopback_only("--out", out, args.allow_remote)
    decider = decider_of(args, io)
    decider.frame_streams = frame_streams(streams)  # with the tracker, vision for the geometry only
    try:
        receiver = Receiver(streams, interface=args.interface)
    except OSError as exc:
        raise UsageError(str(exc.strerror or exc)) from None
    stats = decider.stats
    sender = Sender()

    def poll(timeout: float) -> list[tuple[str, bytes, int]]:
        got = [(d.stream, d.data, d.t_recv_ns) for d in receiver.poll(timeout)]
        stats.dropped.update(receiver.take_dropped())  # refused senders, the kernel's drops
        return got

    def emit(line: dict[str, Any]) -> None:
        text = write_line(line, io.out)
        io.out.flush()
        if out is not None:
            sender.send(text.encode(), out)

    listening = ", ".join(f"{name} {where}" for name, where in streams.items())
    io.err.write(f"fuzzypass live: {args.team}, listening to {listening} (Ctrl-C to stop)\n")
    io.err.flush()
    try:
        with stop_on_sigterm():
            run_loop(poll, decider, emit, max_frames=args.max_frames, duration=args.duration)
    except KeyboardInterrupt:
        pass
    finally:
        stats.dropped.update(receiver.take_dropped())
        receiver.close()
        sender.close()
        write_summary(stats, io, receiver.senders_text())
    return 0


def _cmd_record(args: argparse.Namespace, io: Streams) -> int:
    require_ssl()
    from fuzzypass.world.sources.ssl_log import LogWriter
    from fuzzypass.world.sources.streams import STREAMS
    from fuzzypass.world.sources.udp import Receiver

    # Everything `live` could listen to: vision always, the tracker when asked, the referee unless not.
    wanted = ["vision"]
    if args.tracker is not None:
        wanted.append("tracker")
    if not args.no_referee:
        wanted.append("referee")
    streams = {name: address(f"--{name}", getattr(args, name)) for name in wanted}
    try:
        receiver = Receiver(streams, interface=args.interface)
    except OSError as exc:
        raise UsageError(str(exc.strerror or exc)) from None
    counts: dict[str, int] = {}
    io.err.write(f"fuzzypass record: writing {args.out} (Ctrl-C to stop)\n")
    io.err.flush()
    end = None if args.duration is None else time.monotonic() + args.duration
    try:
        with LogWriter(args.out) as writer, stop_on_sigterm():
            try:
                while end is None or time.monotonic() < end:
                    timeout = 0.1 if end is None else max(0.0, min(0.1, end - time.monotonic()))
                    for d in receiver.poll(timeout):
                        writer.write(d.t_recv_ns, STREAMS[d.stream].log_type, d.data)
                        counts[d.stream] = counts.get(d.stream, 0) + 1
                    if args.max_packets is not None and sum(counts.values()) >= args.max_packets:
                        break
            except KeyboardInterrupt:
                pass
    except OSError as exc:
        raise UsageError(f"{args.out}: cannot write ({exc.strerror or exc})") from None
    finally:
        receiver.close()
    summary = ", ".join(f"{k} {v}" for k, v in counts.items()) or "nothing"
    io.err.write(f"fuzzypass: recorded {summary}; unknown source {receiver.counts['unknown_source']}\n")
    return 0


def _add_sockets(p: argparse.ArgumentParser, vision_default: bool) -> None:
    add_stream_options(p, vision_default)
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")


def add_live_parser(sub: Any) -> None:
    """Add ``live`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_live_parser(sub)
        >>> sub.choices["live"].parse_args(["--team", "yellow", "--out", "127.0.0.1:9"]).out
        '127.0.0.1:9'
    """
    p = sub.add_parser("live", help="plan a pass on every frame of a live game (vision, tracker, referee)")
    _add_sockets(p, False)
    add_world(p)
    p.add_argument(
        "--out", metavar="HOST:PORT", default=None, help="also send each decision as a JSON datagram"
    )
    p.add_argument("--allow-remote", action="store_true", help="let --out send beyond this machine")
    p.set_defaults(handler=_cmd_live)


def add_record_parser(sub: Any) -> None:
    """Add ``record`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_record_parser(sub)
        >>> sub.choices["record"].parse_args(["game.log"]).vision
        '224.5.23.2:10006'
    """
    p = sub.add_parser("record", help="write what `live` would receive to an SSL log file")
    p.add_argument("out", metavar="OUT.log", help="the log file to write (.gz: compressed)")
    _add_sockets(p, True)
    p.add_argument("--max-packets", type=int_in(1, 10**9), default=None, help="stop after this many packets")
    p.set_defaults(handler=_cmd_record)

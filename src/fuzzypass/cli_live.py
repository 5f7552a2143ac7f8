"""The command line of live games: ``fuzzypass live``, ``replay`` and ``record`` (needs the ``ssl`` extra).

Kept apart from :mod:`fuzzypass.cli` so that the other commands never import
the network and protobuf code; :func:`add_parsers` is called by its parser.
"""

from __future__ import annotations

import argparse
import signal
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from fuzzypass.cli import (
    Streams,
    UsageError,
    _add_model,
    _add_physics_params,
    _add_ray,
    _check_ray,
    _float_in,
    _int_in,
    _join_ray,
    _model,
    _pass_system,
    _physics_params,
    _with_params,
)
from fuzzypass.decisions import Decider, DecisionStats, run_loop, write_line
from fuzzypass.fuzzy.text import printable
from fuzzypass.physics import PHYSICS
from fuzzypass.world import DEFAULT_PRESET, FIELD_PRESETS

__all__ = ["add_parsers"]

#: The league's addresses (ssl-wire: vision, tracker, referee).
DEFAULT_VISION = "224.5.23.2:10006"
DEFAULT_TRACKER = "224.5.23.2:10010"
DEFAULT_REFEREE = "224.5.23.1:10003"

#: Frames planned together by a replay that runs as fast as it can.
REPLAY_BATCH = 16

#: Log message types of the streams (the league's log format).
_LOG_KIND = {"referee": 3, "vision": 4, "tracker": 5}
_STREAM_OF_KIND = {v: k for k, v in _LOG_KIND.items()}


def _ssl() -> None:
    import importlib.util

    try:
        found = importlib.util.find_spec("google.protobuf") is not None
    except ImportError:  # no "google" package at all
        found = False
    if not found:
        raise UsageError("live games need the ssl extra: pip install 'fuzzypass[ssl]'")


def _address(option: str, text: str) -> Any:
    from fuzzypass.world.sources.udp import parse_address

    try:
        return parse_address(text)
    except ValueError as exc:
        raise UsageError(f"{option}: {exc}") from None


def _loopback_only(option: str, address: Any, allow: bool) -> None:
    from fuzzypass.world.sources.udp import is_loopback

    if not allow and not is_loopback(address.host):
        raise UsageError(
            f"{option} {address}: sends beyond this machine; give --allow-remote to do that "
            "(the default allows loopback addresses only)"
        )


def _decider(args: argparse.Namespace, io: Streams) -> Decider:
    from fuzzypass.world.live import WorldModel

    model = _model(args)
    system = _pass_system(args.fis, model, io)
    physics = _with_params(PHYSICS[args.physics], _physics_params(args.physics_param))
    try:
        world = WorldModel(team=args.team, side=args.side, preset=args.field)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    return Decider(world, system, dynamic=not args.static, physics=physics, model=model)


@contextmanager
def _stop_on_sigterm() -> Iterator[None]:
    """SIGTERM ends a run like Ctrl-C (with its summary)."""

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


def _summary(stats: DecisionStats, io: Streams, extra: str = "") -> None:
    io.err.write(printable("fuzzypass: " + stats.text().rstrip("\n"), one_line=False) + "\n" + extra)
    io.err.flush()


def _cmd_live(args: argparse.Namespace, io: Streams) -> int:
    _ssl()
    from fuzzypass.world.sources.udp import Receiver, Sender

    streams: dict[str, Any] = {}
    if args.tracker is not None:
        streams["tracker"] = _address("--tracker", args.tracker)
        if args.vision is not None:  # then vision gives the geometry only
            streams["vision"] = _address("--vision", args.vision)
    else:
        streams["vision"] = _address("--vision", args.vision or DEFAULT_VISION)
    if not args.no_referee:
        streams["referee"] = _address("--referee", args.referee)
    out = None
    if args.out is not None:
        out = _address("--out", args.out)
        _loopback_only("--out", out, args.allow_remote)
    decider = _decider(args, io)
    if "tracker" in streams:
        decider.frame_streams = ("tracker",)  # vision, when given, for the geometry only
    try:
        receiver = Receiver(streams, interface=args.interface)
    except OSError as exc:
        raise UsageError(str(exc.strerror or exc)) from None
    stats = decider.stats
    sender = Sender()

    def poll(timeout: float) -> list[tuple[str, bytes, int]]:
        got = [(d.stream, d.data, d.t_recv_ns) for d in receiver.poll(timeout)]
        stats.dropped["unknown_source"] = receiver.counts["unknown_source"]
        return got

    def emit(line: dict[str, Any]) -> None:
        text = write_line(line, io.out)
        io.out.flush()
        if out is not None:
            sender.send(text.encode(), out)

    listening = ", ".join(f"{name} {address}" for name, address in streams.items())
    io.err.write(f"fuzzypass live: {args.team}, listening to {listening} (Ctrl-C to stop)\n")
    io.err.flush()
    try:
        with _stop_on_sigterm():
            run_loop(poll, decider, emit, max_frames=args.max_frames, duration=args.duration)
    except KeyboardInterrupt:
        pass
    finally:
        receiver.close()
        sender.close()
        _summary(stats, io)
    return 0


def _reader(path: str) -> Any:
    from fuzzypass.world.sources.ssl_log import LogFormatError, LogReader

    try:
        return LogReader(path)
    except LogFormatError as exc:
        raise UsageError(f"{path}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read ({exc.strerror or exc})") from None


def _records(reader: Any, path: str) -> Iterator[Any]:
    from fuzzypass.world.sources.ssl_log import LogFormatError

    try:
        yield from reader
    except LogFormatError as exc:
        raise UsageError(f"{path}: {exc}") from None
    except OSError as exc:  # e.g. a corrupt .gz stream
        raise UsageError(f"{path}: cannot read ({exc})") from None


def _many(args: argparse.Namespace) -> bool:
    """Whether ``replay`` runs the many-logs mode (several files, or one of its options)."""
    options = (args.summary, args.out_dir, args.ray, args.jobs, args.part_seconds, args.chance_grade)
    return len(args.files) > 1 or args.team == "both" or any(v is not None for v in options)


def _cmd_replay(args: argparse.Namespace, io: Streams) -> int:
    _ssl()
    args.file = args.files[0]
    if _many(args):
        return _replay_many(args, io)
    if len(args.files) > 1:
        raise UsageError("replay: one log file (several need --summary)")
    if args.moments is not None:
        return _moments(args, io)
    with _reader(args.file) as reader:
        return _replay(args, reader, io)


def _moments(args: argparse.Namespace, io: Streams) -> int:
    """``replay --moments N``: the N best passing chances of the log, one JSON line each, best first."""
    import json

    from fuzzypass.games import GameLog, moments
    from fuzzypass.world.sources.ssl_log import LogFormatError

    _decider(args, io)  # bad options fail before the log is read
    try:
        game = GameLog.open(args.file, tracker=args.tracker)
    except LogFormatError as exc:
        raise UsageError(f"{args.file}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{args.file}: cannot read ({exc.strerror or exc})") from None
    with game:
        samples = game.strip(lambda: _decider(args, io), args.samples_per_second)
        for m in moments(samples, args.moments, args.min_gap):
            io.out.write(json.dumps(m, allow_nan=False) + "\n")
    io.out.flush()
    if game.truncated:
        io.err.write(f"fuzzypass: note: {game.truncated}; the log ends there\n")
    return 0


def _replay_many(args: argparse.Namespace, io: Streams) -> int:
    """``replay LOG... --summary out.json``: the decision files of the logs and the tournament summary."""
    import os

    from fuzzypass.games import DeciderSpec
    from fuzzypass.replay_many import CHANCE_GRADE, ReplayJob, check_log, replay_logs, write_summary

    for option in (
        "realtime",
        "no_plan",
        "send",
        "send_vision",
        "send_tracker",
        "send_referee",
        "max_frames",
    ):
        if getattr(args, option):
            raise UsageError(f"--{option.replace('_', '-')} replays one log (not with several or --summary)")
    if args.summary is not None:
        folder = os.path.dirname(os.path.abspath(args.summary))
        if not os.path.isdir(folder):
            raise UsageError(f"--summary {args.summary}: the folder {folder} does not exist")
    if args.out_dir is not None and os.path.exists(args.out_dir) and not os.path.isdir(args.out_dir):
        raise UsageError(f"--out-dir {args.out_dir}: not a folder")
    _check_ray(args)
    model = _model(args)
    physics = _with_params(PHYSICS[args.physics], _physics_params(args.physics_param))
    both = args.team == "both"
    spec = DeciderSpec(
        team="yellow" if both else args.team, side=args.side, preset=args.field,
        system=_pass_system(args.fis, model, io), model=model, physics=physics, dynamic=not args.static,
    )  # fmt: skip
    try:
        spec()
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    paths = list(dict.fromkeys(args.files))  # a log given twice is replayed once
    for path in paths:
        try:
            check_log(path)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
    job = ReplayJob(
        spec,
        tracker=args.tracker,
        moments=args.moments,
        samples_per_second=args.samples_per_second,
        min_gap=args.min_gap,
        chance_grade=CHANCE_GRADE if args.chance_grade is None else args.chance_grade,
        teams=("yellow", "blue") if both else (),
    )
    from fuzzypass.cluster import ClusterError
    from fuzzypass.parallel import WorkerError

    mapper = _mapper(args, job)
    try:
        summary = replay_logs(paths, job, out_dir=args.out_dir, part_seconds=args.part_seconds, mapper=mapper)
    except (ClusterError, WorkerError) as exc:
        io.err.write(printable(f"fuzzypass: error: {exc}", one_line=True) + "\n")
        return 1
    if args.summary is not None:
        try:
            write_summary(args.summary, summary)
        except OSError as exc:
            raise UsageError(f"--summary {args.summary}: cannot write ({exc.strerror or exc})") from None
    import json

    for m in summary.get("moments", []):
        io.out.write(json.dumps(m, allow_nan=False) + "\n")
    io.out.flush()
    t = summary["totals"]
    per_team = "; ".join(
        f"{team}: {t['teams'][team]['decisions']} decisions, {t['teams'][team]['plans']} with a plan, "
        f"{t['teams'][team]['passing_chances']} passing chances"
        for team in summary["teams"]
    )
    io.err.write(f"fuzzypass: {t['logs']} logs, {t['duration']:.1f} s ({per_team})\n")
    for entry in summary["logs"]:
        for note in entry["notes"]:
            io.err.write(printable(f"fuzzypass: note: {entry['file']}: {note}", one_line=True) + "\n")
    return 0


def _mapper(args: argparse.Namespace, job: Any) -> Any:
    """Where the tasks run: the Ray cluster of ``--ray``, else here or on ``--jobs`` processes."""
    from fuzzypass.replay_many import local_mapper, ray_mapper

    if args.ray is None:
        return local_mapper(job, 1 if args.jobs is None else args.jobs)
    _join_ray(args)
    return ray_mapper(job)


def _replay(args: argparse.Namespace, reader: Any, io: Streams) -> int:
    if args.send or args.send_vision or args.send_referee or args.send_tracker:
        return _send(args, reader, io)
    decider = _decider(args, io)
    if args.tracker:
        decider.frame_streams = ("tracker",)  # the log's vision for the geometry only
    stats = decider.stats
    use = {"vision", "referee"} | ({"tracker"} if args.tracker else set())
    pace: tuple[int, float] | None = None
    # As fast as it can, frames are planned in batches (the same plans, less fixed cost per frame);
    # at the recorded pace each frame is planned when it comes.
    batch = 1 if args.realtime else REPLAY_BATCH
    taken: list[Any] = []

    def flush() -> None:
        for line in decider.finish(taken):
            write_line(line, io.out)
        taken.clear()

    try:
        for rec in _records(reader, args.file):
            stream = _STREAM_OF_KIND.get(rec.kind)
            if stream is None or stream not in use:
                stats.packets[f"ignored {stream or rec.kind}"] += 1
                continue
            if args.realtime:
                pace = _wait(pace, rec.t_ns)
            if decider.feed(stream, rec.payload, time.time_ns()):
                if args.no_plan:
                    decider.discard()
                else:
                    frame = decider.take()
                    if frame is not None:
                        taken.append(frame)
                    if len(taken) >= batch:
                        flush()
            if args.max_frames is not None and stats.frames >= args.max_frames:
                break
    except KeyboardInterrupt:
        pass
    finally:
        flush()
    io.out.flush()
    note = f"fuzzypass: note: {reader.truncated}; the replay ends there\n" if reader.truncated else ""
    _summary(stats, io, note)
    return 0


def _wait(pace: tuple[int, float] | None, t_ns: int) -> tuple[int, float]:
    """Sleep until a record's time at the recorded pace; ``(first record's t_ns, its wall time)``."""
    if pace is None:
        return t_ns, time.monotonic()
    start_ns, start = pace
    delay = start + (t_ns - start_ns) * 1e-9 - time.monotonic()
    if delay > 0:
        time.sleep(delay)
    return pace


def _send(args: argparse.Namespace, reader: Any, io: Streams) -> int:
    from fuzzypass.world.sources.udp import Sender

    targets: dict[str, Any] = {}
    if args.send:
        host = args.send
        for stream, default in (
            ("vision", DEFAULT_VISION),
            ("tracker", DEFAULT_TRACKER),
            ("referee", DEFAULT_REFEREE),
        ):
            port = default.rsplit(":", 1)[1]
            targets[stream] = _address("--send", f"{host}:{port}")
    for stream in ("vision", "tracker", "referee"):
        text = getattr(args, f"send_{stream}")
        if text:
            targets[stream] = _address(f"--send-{stream}", text)
    for stream, address in targets.items():
        _loopback_only(f"--send-{stream}" if not args.send else "--send", address, args.allow_remote)
    sent: dict[str, int] = {}
    pace: tuple[int, float] | None = None
    with Sender() as sender:
        try:
            for rec in _records(reader, args.file):
                kind = _STREAM_OF_KIND.get(rec.kind)
                if kind is None or kind not in targets:
                    continue
                stream = kind
                if args.speed > 0:
                    pace = _wait_scaled(pace, rec.t_ns, args.speed)
                sender.send(rec.payload, targets[stream])
                sent[stream] = sent.get(stream, 0) + 1
                if args.max_frames is not None and sum(sent.values()) >= args.max_frames:
                    break
        except KeyboardInterrupt:
            pass
        errors = sender.errors
    summary = ", ".join(f"{k} {v}" for k, v in sent.items()) or "nothing"
    io.err.write(f"fuzzypass: sent {summary}; send errors {errors}\n")
    if reader.truncated:
        io.err.write(f"fuzzypass: note: {reader.truncated}; the replay ends there\n")
    return 0


def _wait_scaled(pace: tuple[int, float] | None, t_ns: int, speed: float) -> tuple[int, float]:
    if pace is None:
        return t_ns, time.monotonic()
    start_ns, start = pace
    delay = start + (t_ns - start_ns) * 1e-9 / speed - time.monotonic()
    if delay > 0:
        time.sleep(delay)
    return pace


def _cmd_record(args: argparse.Namespace, io: Streams) -> int:
    _ssl()
    from fuzzypass.world.sources.ssl_log import LogWriter
    from fuzzypass.world.sources.udp import Receiver

    streams: dict[str, Any] = {"vision": _address("--vision", args.vision)}
    if args.tracker is not None:
        streams["tracker"] = _address("--tracker", args.tracker)
    if not args.no_referee:
        streams["referee"] = _address("--referee", args.referee)
    try:
        receiver = Receiver(streams, interface=args.interface)
    except OSError as exc:
        raise UsageError(str(exc.strerror or exc)) from None
    counts: dict[str, int] = {}
    io.err.write(f"fuzzypass record: writing {args.out} (Ctrl-C to stop)\n")
    io.err.flush()
    end = None if args.duration is None else time.monotonic() + args.duration
    try:
        with LogWriter(args.out) as writer, _stop_on_sigterm():
            try:
                while end is None or time.monotonic() < end:
                    timeout = 0.1 if end is None else max(0.0, min(0.1, end - time.monotonic()))
                    for d in receiver.poll(timeout):
                        writer.write(d.t_recv_ns, _LOG_KIND[d.stream], d.data)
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


def _add_world(p: argparse.ArgumentParser, both: bool = False) -> None:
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
    _add_physics_params(p)
    _add_model(p)
    p.add_argument("--max-frames", type=_int_in(1, 10**9), default=None, help="stop after this many frames")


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


def _add_sockets(p: argparse.ArgumentParser, vision_default: str | None) -> None:
    add_stream_options(p, vision_default)
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")


def _add_many(p: argparse.ArgumentParser) -> None:
    from fuzzypass.parallel import MAX_JOBS

    g = p.add_argument_group("many logs (a tournament)")
    g.add_argument(
        "--summary", metavar="OUT.json", default=None, help="write the tournament summary there (JSON)"
    )
    g.add_argument(
        "--out-dir", metavar="DIR", default=None, help="the decision files go there, not beside each log"
    )
    _add_ray(g, "replay the logs (one task per log, or per --part-seconds)")
    g.add_argument(
        "--jobs",
        type=_int_in(1, MAX_JOBS),
        default=None,
        metavar="N",
        help="local worker processes (default 1)",
    )
    g.add_argument(
        "--part-seconds",
        type=_float_in(10.0, 86_400.0),
        default=None,
        metavar="S",
        help="split each log into tasks of S seconds (the same decisions; default: one task a log)",
    )
    g.add_argument(
        "--chance-grade",
        type=_float_in(-1e6, 1e6),
        default=None,
        metavar="G",
        help="a decision whose best grade is at least G is a passing chance (default 18)",
    )


def add_parsers(sub: Any) -> None:
    """Add ``live``, ``replay`` and ``record`` to the CLI's subparsers."""
    p = sub.add_parser("live", help="plan a pass on every frame of a live game (vision, tracker, referee)")
    _add_sockets(p, None)
    _add_world(p)
    p.add_argument(
        "--out", metavar="HOST:PORT", default=None, help="also send each decision as a JSON datagram"
    )
    p.add_argument("--allow-remote", action="store_true", help="let --out send beyond this machine")
    p.set_defaults(handler=_cmd_live)

    p = sub.add_parser("replay", help="plan every frame of a recorded SSL log (.log or .log.gz)")
    p.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="the log file; several (or --summary) replay each one into NAME.decisions.jsonl beside it",
    )
    _add_world(p, both=True)
    p.add_argument("--tracker", action="store_true", help="plan on the log's tracker frames, not vision")
    p.add_argument("--realtime", action="store_true", help="keep the recorded pace")
    p.add_argument("--no-plan", action="store_true", help="decode and track only (no decisions)")
    p.add_argument(
        "--send", metavar="HOST", default=None, help="send the raw packets to HOST on the league's ports"
    )
    p.add_argument("--send-vision", metavar="HOST:PORT", default=None, help="send vision packets there")
    p.add_argument("--send-tracker", metavar="HOST:PORT", default=None, help="send tracker packets there")
    p.add_argument("--send-referee", metavar="HOST:PORT", default=None, help="send referee packets there")
    p.add_argument(
        "--speed", type=float, default=1.0, help="with --send: pace factor (1: recorded pace; 0: at once)"
    )
    p.add_argument("--allow-remote", action="store_true", help="let --send go beyond this machine")
    p.add_argument(
        "--moments",
        type=_int_in(1, 10_000),
        default=None,
        metavar="N",
        help="print the N best passing chances of the log instead (JSON lines: t, possessor, receiver, "
        "grade, pass_point; best first)",
    )
    p.add_argument(
        "--samples-per-second",
        type=_float_in(0.1, 60.0),
        default=4.0,
        help="with --moments: decisions sampled per second of the log (default 4)",
    )
    p.add_argument(
        "--min-gap",
        type=_float_in(0.0, 3600.0),
        default=3.0,
        help="with --moments: seconds between two (default 3)",
    )
    _add_many(p)
    p.set_defaults(handler=_cmd_replay)

    p = sub.add_parser("record", help="write what `live` would receive to an SSL log file")
    p.add_argument("out", metavar="OUT.log", help="the log file to write (.gz: compressed)")
    _add_sockets(p, DEFAULT_VISION)
    p.add_argument("--max-packets", type=_int_in(1, 10**9), default=None, help="stop after this many packets")
    p.set_defaults(handler=_cmd_record)


if __name__ == "__main__":  # pragma: no cover
    sys.exit("run: fuzzypass live|replay|record")

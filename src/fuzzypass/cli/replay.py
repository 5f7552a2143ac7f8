"""``fuzzypass replay``: every frame of a recorded SSL log planned, as ``live`` would have (``ssl`` extra).

One log: its decision lines on standard output, as fast as it can (frames
planned in batches of :data:`REPLAY_BATCH`, each line's held ``choice`` of
``--hold`` made in frame order after planning, so batching changes nothing)
or at the recorded pace (``--realtime``); ``--send`` sends the raw packets instead; ``--moments N``
prints the log's N best passing chances. Several logs (or ``--summary``,
``--team both``, ``--ray``, ...) are the many-logs mode of
:mod:`fuzzypass.replay_many`: a decision file per log and team, and the
tournament summary.

Example:
    >>> from fuzzypass.cli.options import CommandParser
    >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    >>> add_replay_parser(sub)
    >>> sub.choices["replay"].parse_args(["a.log", "--team", "both"]).samples_per_second
    4.0
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from fuzzypass.cli.game_options import (
    add_world,
    address,
    decider_of,
    game_physics,
    log_reader,
    loopback_only,
    require_ssl,
    write_summary,
)
from fuzzypass.cli.options import (
    Streams,
    UsageError,
    add_ray,
    check_ray,
    float_in,
    int_in,
    join_ray,
    model_of,
)
from fuzzypass.cli.pass_systems import plan_system
from fuzzypass.fuzzy.text import printable

if TYPE_CHECKING:
    from fuzzypass.replay_many import ReplayJob

__all__ = ["REPLAY_BATCH", "add_replay_parser"]

#: Frames planned together by a replay that runs as fast as it can.
REPLAY_BATCH = 16

#: The options of a one-log replay (not with several logs or ``--summary``).
ONE_LOG_OPTIONS = ("realtime", "no_plan", "send", "send_vision", "send_tracker", "send_referee", "max_frames")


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
    require_ssl()
    args.file = args.files[0]
    if _many(args):
        return _replay_many(args, io)
    if len(args.files) > 1:
        raise UsageError("replay: one log file (several need --summary)")
    if args.moments is not None:
        return _moments(args, io)
    with log_reader(args.file) as reader:
        return _replay(args, reader, io)


def _moments(args: argparse.Namespace, io: Streams) -> int:
    """``replay --moments N``: the N best passing chances of the log, one JSON line each, best first.

    With ``--shots`` or ``--chips`` each names its best action (``"action"``, from the samples:
    :func:`fuzzypass.games.moments`), as the summary's moments do.
    """
    from fuzzypass.games import GameLog, moments
    from fuzzypass.world.sources.ssl_log import LogFormatError

    decider_of(args, io)  # bad options fail before the log is read
    try:
        game = GameLog.open(args.file, tracker=args.tracker)
    except LogFormatError as exc:
        raise UsageError(f"{args.file}: {exc}") from None
    except OSError as exc:
        raise UsageError(f"{args.file}: cannot read ({exc.strerror or exc})") from None
    with game:
        samples = game.strip(lambda: decider_of(args, io), args.samples_per_second)
        for m in moments(samples, args.moments, args.min_gap):
            io.out.write(json.dumps(m, allow_nan=False) + "\n")
    io.out.flush()
    io.err.write(_damaged(game.index))
    if game.truncated:
        io.err.write(f"fuzzypass: note: {game.truncated}; the log ends there\n")
    return 0


def _check_many_options(args: argparse.Namespace) -> None:
    """The many-logs mode's options: none of a one-log replay's, and folders that can be written."""
    for option in ONE_LOG_OPTIONS:
        if getattr(args, option):
            raise UsageError(f"--{option.replace('_', '-')} replays one log (not with several or --summary)")
    if args.summary is not None:
        folder = os.path.dirname(os.path.abspath(args.summary))
        if not os.path.isdir(folder):
            raise UsageError(f"--summary {args.summary}: the folder {folder} does not exist")
    if args.out_dir is not None and os.path.exists(args.out_dir) and not os.path.isdir(args.out_dir):
        raise UsageError(f"--out-dir {args.out_dir}: not a folder")


def _replay_job(args: argparse.Namespace, io: Streams) -> ReplayJob:
    """The many-logs replay's task description: the decider (checked here) and what to collect."""
    from fuzzypass.games import DeciderSpec
    from fuzzypass.hysteresis import HOLD
    from fuzzypass.replay_many import CHANCE_GRADE, ReplayJob

    model = model_of(args)
    physics = game_physics(args)
    both = args.team == "both"
    if physics == "measured" and args.part_seconds is not None:
        raise UsageError("--part-seconds: --physics measured learns from whole logs; a part starts again")
    spec = DeciderSpec(
        team="yellow" if both else args.team, side=args.side, preset=args.field,
        system=plan_system(args.fis, model, io, measured=physics == "measured"), model=model,
        physics=physics, dynamic=not args.static, hold=HOLD if args.hold is None else args.hold,
        shots=args.shots, chips=args.chips,
    )  # fmt: skip
    try:
        spec()
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    return ReplayJob(
        spec,
        tracker=args.tracker,
        moments=args.moments,
        samples_per_second=args.samples_per_second,
        min_gap=args.min_gap,
        chance_grade=CHANCE_GRADE if args.chance_grade is None else args.chance_grade,
        teams=("yellow", "blue") if both else (),
    )


def _replay_many(args: argparse.Namespace, io: Streams) -> int:
    """``replay LOG... --summary out.json``: the decision files of the logs and the tournament summary."""
    from fuzzypass.cluster import ClusterError
    from fuzzypass.parallel import WorkerError
    from fuzzypass.replay_many import check_log, replay_logs, write_summary

    _check_many_options(args)
    check_ray(args)
    job = _replay_job(args, io)
    paths = list(dict.fromkeys(args.files))  # a log given twice is replayed once
    for path in paths:
        try:
            check_log(path)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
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
    _write_many(summary, io)
    return 0


def _write_many(summary: dict[str, Any], io: Streams) -> None:
    """The best moments across the logs (standard output), the totals per team and each log's notes."""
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


def _mapper(args: argparse.Namespace, job: Any) -> Any:
    """Where the tasks run: the Ray cluster of ``--ray``, else here or on ``--jobs`` processes."""
    from fuzzypass.replay_many import local_mapper, ray_mapper

    if args.ray is None:
        return local_mapper(job, 1 if args.jobs is None else args.jobs)
    join_ray(args)
    return ray_mapper(job)


def _replay(args: argparse.Namespace, reader: Any, io: Streams) -> int:
    from fuzzypass.decisions import write_line
    from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE, frame_streams

    if args.send or args.send_vision or args.send_referee or args.send_tracker:
        return _send(args, reader, io)
    decider = decider_of(args, io)
    use = {"vision", "referee"} | ({"tracker"} if args.tracker else set())
    decider.frame_streams = frame_streams(use)  # with the tracker, the log's vision for the geometry only
    stats = decider.stats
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
            stream = STREAM_OF_LOG_TYPE.get(rec.kind)
            if stream is None or stream not in use:
                stats.packets[f"ignored {stream or rec.kind}"] += 1
                continue
            if args.realtime:
                pace = _wait(pace, rec.t_ns)
            if decider.feed(stream, rec.payload, rec.t_ns, time.time_ns()):  # the log's clock, not ours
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
    write_summary(stats, io, _damaged(reader) + note)
    return 0


def _damaged(reader: Any) -> str:
    """The note on the records a reader (or an index) skipped for a time out of line (empty when none)."""
    from fuzzypass.games.index import damaged_note

    said = damaged_note(reader.damaged, reader.first_damaged)
    return f"fuzzypass: note: {said}\n" if said else ""


def _wait(pace: tuple[int, float] | None, t_ns: int, speed: float = 1.0) -> tuple[int, float]:
    """Sleep until a record's time at the recorded pace (over ``speed``).

    Returns ``(the first record's t_ns, its wall time)``: the ``pace`` of the next call.
    """
    if pace is None:
        return t_ns, time.monotonic()
    start_ns, start = pace
    delay = start + (t_ns - start_ns) * 1e-9 / speed - time.monotonic()
    if delay > 0:
        time.sleep(delay)
    return pace


def _send_targets(args: argparse.Namespace) -> dict[str, Any]:
    """Where ``--send HOST`` (the league's ports) and ``--send-STREAM HOST:PORT`` send, each checked."""
    from fuzzypass.world.sources.streams import STREAMS, WIRES

    targets: dict[str, Any] = {}
    if args.send:
        for stream in WIRES:
            targets[stream] = address("--send", f"{args.send}:{STREAMS[stream].address.port}")
    for stream in WIRES:
        text = getattr(args, f"send_{stream}")
        if text:
            targets[stream] = address(f"--send-{stream}", text)
    for stream, target in targets.items():
        loopback_only(f"--send-{stream}" if not args.send else "--send", target, args.allow_remote)
    return targets


def _send(args: argparse.Namespace, reader: Any, io: Streams) -> int:
    from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE
    from fuzzypass.world.sources.udp import Sender

    targets = _send_targets(args)
    sent: dict[str, int] = {}
    pace: tuple[int, float] | None = None
    with Sender() as sender:
        try:
            for rec in _records(reader, args.file):
                stream = STREAM_OF_LOG_TYPE.get(rec.kind)
                if stream is None or stream not in targets:
                    continue
                if args.speed > 0:
                    pace = _wait(pace, rec.t_ns, args.speed)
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


def _add_many(p: argparse.ArgumentParser) -> None:
    from fuzzypass.parallel import MAX_JOBS

    g = p.add_argument_group("many logs (a tournament)")
    g.add_argument(
        "--summary", metavar="OUT.json", default=None, help="write the tournament summary there (JSON)"
    )
    g.add_argument(
        "--out-dir", metavar="DIR", default=None, help="the decision files go there, not beside each log"
    )
    add_ray(g, "replay the logs (one task per log, or per --part-seconds)")
    g.add_argument(
        "--jobs",
        type=int_in(1, MAX_JOBS),
        default=None,
        metavar="N",
        help="local worker processes (default 1)",
    )
    g.add_argument(
        "--part-seconds",
        type=float_in(10.0, 86_400.0),
        default=None,
        metavar="S",
        help="split each log into tasks of S seconds (the same decisions; default: one task a log)",
    )
    g.add_argument(
        "--chance-grade",
        type=float_in(-1e6, 1e6),
        default=None,
        metavar="G",
        help="a decision whose best grade is at least G is a passing chance (default 18)",
    )


def add_replay_parser(sub: Any) -> None:
    """Add ``replay`` to the CLI's subparsers.

    Example:
        >>> from fuzzypass.cli.options import CommandParser
        >>> sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        >>> add_replay_parser(sub)
        >>> sub.choices["replay"].parse_args(["a.log", "--team", "blue"]).min_gap
        3.0
    """
    p = sub.add_parser("replay", help="plan every frame of a recorded SSL log (.log or .log.gz)")
    p.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="the log file; several (or --summary) replay each one into NAME.decisions.jsonl beside it",
    )
    add_world(p, both=True)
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
        type=int_in(1, 10_000),
        default=None,
        metavar="N",
        help="print the N best passing chances of the log instead (JSON lines: t, possessor, receiver, "
        "grade, pass_point; with --shots or --chips action too: pass, shot or chip; best first)",
    )
    p.add_argument(
        "--samples-per-second",
        type=float_in(0.1, 60.0),
        default=4.0,
        help="with --moments: decisions sampled per second of the log (default 4)",
    )
    p.add_argument(
        "--min-gap",
        type=float_in(0.0, 3600.0),
        default=3.0,
        help="with --moments: seconds between two (default 3)",
    )
    _add_many(p)
    p.set_defaults(handler=_cmd_replay)

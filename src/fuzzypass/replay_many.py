"""Replay of many logs at once (a tournament): ``fuzzypass replay logs/*.log.gz --summary out.json``.

Each log is one task, or with ``part_seconds`` one task per part of that many
seconds of the log. The tasks run in this process, on worker processes
(:func:`fuzzypass.parallel.ordered_map`) or on a Ray cluster
(:func:`fuzzypass.cluster.ray_map`); a task gets the log's *path* and reads the
log itself (shared storage), so the results do not depend on where it ran.

**Decisions.** A task plans every world frame of its log (or part) as
``fuzzypass replay FILE`` does and writes the decision lines to
``NAME.decisions.jsonl`` beside the log or in an output folder, atomically
(the file is whole or absent; the parts of a log are joined by the driver).
Two things differ from ``replay FILE``, so that a file is the same bytes
wherever and however fast it was computed: the world model is fed the
receive times *recorded in the log* (as the page's seek and grade strip are),
not the time the replay reads a record; and the lines have no ``latency_ms``.

**Parts.** A part plans the frames whose record time (from the log's first
record) is in ``[start, end)``. Before its first frame it warms up a fresh
world model without planning: every referee and geometry record before the
warm-up, then every record of the last :data:`PART_WARMUP` seconds before
``start``, each frame taken as a replay takes it (possession counts it). When
the last referee command before the warm-up is a restart of the other team
that waits for the ball to move (their free kick, or ``NORMAL_START`` after
their kick-off), the warm-up starts at that command instead, so the
"ball moved" rule sees the same ball. The world model forgets cameras after
0.25 s, the ball after 1 s and needs 3 frames for possession, all well inside
the warm-up, so a part's decisions are those of a run from the start except in
two cases, which the tests' games do not contain:

- an opponent is nearer the ball than our possessor during the whole warm-up
  (a tackle of 2 s or more): from the start our robot keeps the ball through it
  and has it again at the first frame after the opponent leaves; the part gives
  it to him at the third (the world model's ``hold_frames``), so the two
  decisions before say ``nobody has the ball yet``;
- several ball candidates in every frame of the warm-up: the ball chosen
  follows the previous choice, which the part does not know.

**One bad log is a note.** A log cut or damaged after its header is used up to
the damage; records whose time is out of line
(:class:`~fuzzypass.world.sources.ssl_log.LogReader`) are skipped, so the duration
and the grade samples (at most :data:`~fuzzypass.games.samples.MAX_SAMPLES`) span
the times that make sense; a log that cannot be replayed at all (past the caps of a
``.gz`` stream, or any error in its task) gets no decision file and the note
``not replayed: ...``. Each is a note in its entry and counted in the totals'
``logs_with_notes``; the other logs' decisions and the summary are written, and the
CLI exits 0. Exit 2: a missing file or one that is not a log (its header), before any
work; exit 1: a worker or the cluster failed.

**Summary.** Per log: its file, duration, frame packets and notes, and per team: for a team
planned for, its decision file, decisions, plans, decisions in possession,
passing chances (decisions whose best grade is at least ``chance_grade``,
:data:`CHANCE_GRADE` by default, on the shipped systems' 0-20 scale), a
histogram of the best grades in :data:`GRADE_BINS` (grades outside go to the
end bins) and with ``moments`` its best moments; for a team not planned for,
the decisions in which it had the ball as the planned team saw it (passing
chances ``None``). Then the totals across logs, and the best moments across all
logs and planned teams, each with its file and team. The moments are those of
``replay FILE --moments N``: the grade sampled ``samples_per_second`` times a
second (the decision on the newest frame at or before the sample time), its
local maxima ``min_gap`` s apart. Each moment also carries ``peers``: what the
rival policies (``thunderbots``, ``tigers``; :mod:`fuzzypass.peers`) would have
chosen in the same scene, ``{name: {"receiver", "pass_point"}}``, computed at
the sample times only; with shots or chips (``DeciderSpec(shots=True)``) it
carries ``action`` too, the best action's kind (``"shot"``: the receiver is
``null`` and the point is the aim). ``ReplayJob(teams=("yellow", "blue"))`` (the
CLI's ``--team both``) plans for both teams, into ``NAME.TEAM.decisions.jsonl``.

Example:
    >>> import os, tempfile
    >>> from fuzzypass.games import DeciderSpec
    >>> from fuzzypass.world.sources.ssl_game import write_game_log
    >>> with tempfile.TemporaryDirectory() as d:
    ...     log = os.path.join(d, "final.log")
    ...     _ = write_game_log(log, 2.0, players=4, cameras=1, hz=10)
    ...     job = ReplayJob(DeciderSpec(team="yellow", preset="ssl-a"))
    ...     summary = replay_logs([log], job)
    ...     sorted(os.listdir(d)), summary["totals"]["teams"]["yellow"]["decisions"]
    (['final.decisions.jsonl', 'final.log'], 20)
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import json
import math
import os
import secrets
import shutil
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzypass.games import DeciderSpec, GameLog, sample_of
from fuzzypass.games.index import damaged_note
from fuzzypass.games.samples import sample_times
from fuzzypass.peers.choices import peer_choices
from fuzzypass.replay_summary import (
    CHANCE_GRADE,
    GRADE_BINS,
    PartResult,
    count_line,
    grade_histogram,
    summarize,
    write_summary,
)
from fuzzypass.util import atomic_open

__all__ = [
    "CHANCE_GRADE",
    "GRADE_BINS",
    "MAX_PARTS",
    "PART_WARMUP",
    "LogPart",
    "PartResult",
    "ReplayJob",
    "decisions_paths",
    "plan_parts",
    "replay_logs",
    "run_part",
    "write_summary",
]

#: Seconds of records a part of a log is warmed up with before its first frame.
PART_WARMUP = 2.0
#: The most parts a log is split into (the last one runs to the log's end).
MAX_PARTS = 10_000

_NS = 1_000_000_000
_NO_FRAME = {"plan": None, "possessor": None, "reason": "no frame yet"}


@dataclass(frozen=True)
class ReplayJob:
    """What every task of a run needs (sent to each worker once).

    Attributes:
        spec: The decider's settings (team, side, field, system, model, physics).
        tracker: Plan on the log's tracker frames, not vision.
        teams: Plan for each of these teams (``("yellow", "blue")``: both), each into its own
            decision files; empty: for ``spec.team`` alone. A fixed ``spec.side`` is the half of
            ``spec.team``; the other team defends the other half.
        moments: How many best moments (per log and across logs), or ``None``.
        samples_per_second: The grade samples per second the moments are picked from.
        min_gap: Seconds between two moments of a log.
        chance_grade: The best grade from which a decision is a passing chance.
        batch: Frames planned together (the decisions do not depend on it).
    """

    spec: DeciderSpec
    tracker: bool = False
    moments: int | None = None
    samples_per_second: float = 4.0
    min_gap: float = 3.0
    chance_grade: float = CHANCE_GRADE
    batch: int = 16
    teams: tuple[str, ...] = ()

    @property
    def planned(self) -> tuple[str, ...]:
        """The teams planned for: ``teams``, or the spec's team alone when it is empty."""
        return self.teams or (self.spec.team,)

    def spec_for(self, team: str) -> DeciderSpec:
        """The decider settings for ``team``: the spec's, with the other team's half when it is fixed."""
        if team == self.spec.team:
            return self.spec
        side = {"positive": "negative", "negative": "positive"}.get(self.spec.side, self.spec.side)
        return dataclasses.replace(self.spec, team=team, side=side)


@dataclass(frozen=True)
class LogPart:
    """One task: the frames of ``path`` whose time is in ``[start, end)`` s from its first record.

    Attributes:
        path: The log (read by the worker).
        out: Where the decision lines go (for a part of several: a hidden part file beside it).
        index: The part's number in its log (0 first).
        count: The log's number of parts.
        start: Seconds from the log's first record (0 for the first part).
        end: The end, exclusive (``math.inf`` for the last part).
        team: The team planned for (empty: the job's ``spec.team``).
    """

    path: str
    out: str
    index: int = 0
    count: int = 1
    start: float = 0.0
    end: float = math.inf
    team: str = ""


def decisions_paths(paths: Sequence[str], out_dir: str | None = None, team: str | None = None) -> list[str]:
    """The decision file of each log: ``NAME.decisions.jsonl`` beside it or in ``out_dir``, all distinct.

    ``NAME`` is the file name less ``.gz`` and ``.log``; a name taken by an earlier log gets
    ``~2``, ``~3``, ... in input order. With ``team`` (a run for both teams) the file is
    ``NAME.TEAM.decisions.jsonl``.

    Example:
        >>> decisions_paths(["a/game.log.gz", "b/game.log", "b/x.log"], "out")
        ['out/game.decisions.jsonl', 'out/game~2.decisions.jsonl', 'out/x.decisions.jsonl']
        >>> decisions_paths(["a/game.log.gz"], team="blue")
        ['a/game.blue.decisions.jsonl']
    """
    suffix = f".{team}.decisions.jsonl" if team else ".decisions.jsonl"
    taken: set[str] = set()
    out: list[str] = []
    for path in paths:
        name = os.path.basename(path)
        for ext in (".gz", ".log"):
            if name.endswith(ext) and len(name) > len(ext):
                name = name[: -len(ext)]
        folder = out_dir if out_dir is not None else os.path.dirname(path)
        target = os.path.join(folder, f"{name}{suffix}")
        k = 1
        while os.path.realpath(target) in taken:
            k += 1
            target = os.path.join(folder, f"{name}~{k}{suffix}")
        taken.add(os.path.realpath(target))
        out.append(target)
    return out


def _part_file(out: str, index: int, token: str) -> str:
    head, name = os.path.split(out)
    return os.path.join(head, f".{name}.part{index}.{token}")


def _duration(path: str) -> float:
    """A log's duration (s), from its index (a task: the worker reads the log); 0 when unreadable.

    A log that cannot be read is then one part, whose task says why in its notes.
    """
    from fuzzypass.world.sources.ssl_log import LogFormatError

    try:
        with GameLog.open(path, damaged_ok=True) as game:
            return float(game.duration)
    except (LogFormatError, OSError, ValueError, MemoryError):
        return 0.0


def plan_parts(
    paths: Sequence[str],
    outs: Sequence[str],
    part_seconds: float | None = None,
    durations: Sequence[float] | None = None,
    token: str = "",
    team: str = "",
) -> list[LogPart]:
    """The tasks: one per log, or with ``part_seconds`` one per ``part_seconds`` of each log.

    Args:
        paths: The logs.
        outs: Their decision files (:func:`decisions_paths`).
        part_seconds: The length of a part (``None``: whole logs); at most :data:`MAX_PARTS` a log.
        durations: The logs' durations (needed with ``part_seconds``).
        token: Names the part files of this run.
        team: The team the parts plan for (empty: the job's).

    Example:
        >>> [(p.index, p.start, p.end) for p in plan_parts(["g.log"], ["g.jsonl"], 10.0, [25.0])]
        [(0, 0.0, 10.0), (1, 10.0, 20.0), (2, 20.0, inf)]
    """
    parts: list[LogPart] = []
    for i, (path, out) in enumerate(zip(paths, outs, strict=True)):
        n = 1
        if part_seconds is not None and durations is not None:
            n = min(max(1, math.ceil(durations[i] / part_seconds - 1e-9)), MAX_PARTS)
        for k in range(n):
            start = 0.0 if k == 0 else k * float(part_seconds or 0.0)
            end = math.inf if k == n - 1 else (k + 1) * float(part_seconds or 0.0)
            parts.append(LogPart(path, out if n == 1 else _part_file(out, k, token), k, n, start, end, team))
    return parts


def _waits_for_ball(name: str, previous: str | None, them: str) -> bool:
    """Whether a referee command is a restart of ``them`` that waits for the ball to move."""
    if name.startswith(("DIRECT_FREE_", "INDIRECT_FREE_")):
        return name.endswith("_" + them.upper())
    return name == "NORMAL_START" and previous == f"PREPARE_KICKOFF_{them.upper()}"


def _warm_start_ns(game: GameLog, start_ns: int, them: str) -> int:
    """Where a part's warm-up begins (ns from the log's start)."""
    warm = start_ns - round(PART_WARMUP * _NS)
    previous: str | None = None
    last: tuple[int, str, str | None] | None = None
    for c in game.commands:
        t = round(c["t"] * _NS)
        if t > warm:
            break
        last = (t, c["command"], previous)
        previous = c["command"]
    if last is not None and _waits_for_ball(last[1], last[2], them):
        warm = min(warm, last[0])
    return warm


def run_part(job: ReplayJob, part: LogPart) -> PartResult:
    """Plan one part of a log and write its decision lines (the task of every run).

    A log that cannot be read gives a result with a note and no decisions.

    Example:
        >>> import os, tempfile
        >>> from fuzzypass.world.sources.ssl_game import write_game_log
        >>> with tempfile.TemporaryDirectory() as d:
        ...     log = os.path.join(d, "g.log")
        ...     _ = write_game_log(log, 1.0, players=4, cameras=1, hz=10)
        ...     r = run_part(ReplayJob(DeciderSpec(team="yellow")), LogPart(log, log + ".jsonl"))
        ...     with open(log + ".jsonl") as fh:
        ...         r.decisions == len(fh.readlines()) == 10
        True
    """
    from fuzzypass.world.sources.ssl_log import LogFormatError

    result = PartResult(part.path, part.index)
    try:
        with (
            GameLog.open(part.path, tracker=job.tracker, damaged_ok=True) as game,
            atomic_open(part.out) as fh,
        ):
            _PartReplay(job, part, game, fh, result).run()
    except (LogFormatError, OSError, ValueError) as exc:
        result.notes.append(f"not replayed: {exc}")
    except Exception as exc:  # one log never ends the run: its note says what went wrong
        result.notes.append(f"not replayed: {type(exc).__name__}: {exc}")
    return result


class _PartReplay:
    """One task's pass over its part of a log: the warm-up, the decisions, the samples and the figures."""

    def __init__(self, job: ReplayJob, part: LogPart, game: GameLog, fh: Any, result: PartResult) -> None:
        self.job, self.part, self.game, self.fh, self.result = job, part, game, fh, result
        spec = job.spec_for(part.team or job.spec.team)
        self.decider = spec()
        if job.tracker:
            self.decider.frame_streams = ("tracker",)
        self.us = spec.team
        self.them = "blue" if self.us == "yellow" else "yellow"
        # sample times: the decision on the newest frame at or before each (as ``replay --moments``)
        self.times = sample_times(game.duration, job.samples_per_second)  # bounded: MAX_SAMPLES
        self.count = int(self.times.size)
        self.at_ns = np.round(self.times * _NS).astype(np.int64)
        self.j: int | None = 0 if part.index == 0 else None  # a later part: from its first frame on
        self.last_line: dict[str, Any] = _NO_FRAME
        self.last_taken: Any = None  # the frame of the last line (its scene, for the peers)
        self.peers: dict[str, Any] | None = None  # the peers' choices on it, once asked
        self.taken: list[tuple[int, Any]] = []
        self.grades: list[float] = []

    def run(self) -> None:
        """Warm up, plan the part's frames, write their lines and fill the result."""
        game, part, result = self.game, self.part, self.result
        result.possession = {self.us: 0, self.them: 0}
        result.duration = float(game.duration)
        if part.index == part.count - 1:
            damaged = damaged_note(game.index.damaged, game.index.first_damaged)
            result.notes += [str(n) for n in (damaged, game.truncated) if n]
        ix = game.index
        rel = ix.t_search - game.t_start_ns
        start_ns = round(part.start * _NS)
        end_ns = round(part.end * _NS) if math.isfinite(part.end) else None
        first = int(np.searchsorted(rel, start_ns, side="left"))
        stop = int(rel.size if end_ns is None else np.searchsorted(rel, end_ns, side="left"))
        frame_t = rel[ix.frames]
        result.frames = int(
            np.count_nonzero((frame_t >= start_ns) & (frame_t < (end_ns or np.iinfo(np.int64).max)))
        )
        warm = first
        if part.index > 0:
            warm = int(np.searchsorted(rel, _warm_start_ns(game, start_ns, self.them), side="left"))
            self._history(warm)
        next_frame = self._frames(warm, first, stop)
        self._flush()
        self._samples_until(next_frame)
        if self.grades:
            result.histogram = grade_histogram(self.grades)

    def _history(self, warm: int) -> None:
        """Every referee and geometry record before the warm-up, fed without planning."""
        ix = self.game.index
        history = np.union1d(ix.referee[ix.referee < warm], ix.geometry[ix.geometry < warm])
        for i in history.tolist():
            for _, stream, payload, tn in self.game.records(i, i + 1):
                self.decider.feed(stream, payload, tn)
        self.decider.discard()

    def _frames(self, warm: int, first: int, stop: int) -> int | None:
        """Feed the records from ``warm`` on; plan the frames of rows ``[first, stop)``.

        Returns:
            The time of the next part's first frame (ns from the log's start), ``None`` at the log's end.
        """
        decider, t_start = self.decider, self.game.t_start_ns
        feed, snapshot = decider.feed, decider.world.snapshot
        for i, stream, payload, tn in self.game.records(warm, int(self.game.index.t.size)):
            if not feed(stream, payload, tn):
                continue
            if i < first:
                snapshot()  # warm-up: every frame counts for possession, as in a replay
                decider.discard()
            elif i < stop:
                self.taken.append((tn - t_start, decider.take()))
                if len(self.taken) >= self.job.batch:
                    self._flush()
            else:
                return tn - t_start  # the next part's first frame: this part's samples end there
        return None

    def _flush(self) -> None:
        """Plan the frames taken, write their lines, count them and sample the grade up to each."""
        if not self.taken:
            return
        lines = self.decider.finish([tk for _, tk in self.taken])
        for (t, taken), line in zip(self.taken, lines, strict=True):
            line.pop("latency_ms", None)
            self.fh.write((json.dumps(line, allow_nan=False) + "\n").encode())
            if self.j is None:
                self.j = int(np.searchsorted(self.at_ns, t, side="left"))
            self._samples_until(t)
            self.last_line, self.last_taken, self.peers = line, taken, None
            count_line(line, self.result, self.us, self.them, self.grades, chance_grade=self.job.chance_grade)
        self.taken.clear()

    def _samples_until(self, t: int | None) -> None:
        """The samples before time ``t`` (ns from the log's start; ``None``: to the end): the last line's."""
        while self.j is not None and self.j < self.count and (t is None or self.at_ns[self.j] < t):
            sample = sample_of(float(self.times[self.j]), self.last_line)
            if self.job.moments is not None and sample.grade is not None:
                sample = dataclasses.replace(sample, peers=self._peers())
                kind = _best_action(self.last_line)
                if kind is not None:  # a decider with shots or chips: the moment says which
                    self.result.actions[sample.t] = kind
            self.result.samples.append(sample)
            self.j += 1

    def _peers(self) -> dict[str, Any] | None:
        """The rivals' choices on the last line's scene (computed once per line; at sample times only)."""
        if self.peers is None and self.last_taken is not None and self.last_taken.scene is not None:
            d = self.decider
            self.peers = peer_choices(
                self.last_taken.scene, d.system, model=d.model, physics=self.last_taken.physics
            )
        return self.peers


def _best_action(line: dict[str, Any]) -> str | None:
    """The kind of a decision line's best action when its plan names one (shots or chips on), else ``None``.

    Example:
        >>> _best_action({"plan": {"best": {"action": "shot"}}}), _best_action({"plan": None})
        ('shot', None)
    """
    plan = line.get("plan")
    best = plan.get("best") if isinstance(plan, dict) else None
    kind = best.get("action") if isinstance(best, dict) else None
    return None if kind is None else str(kind)


def check_log(path: str) -> None:
    """Refuse, before any work, a path that is missing or not a log (its header is read).

    Raises:
        ValueError: ``"PATH: why"``.

    Example:
        >>> check_log("/nonexistent/game.log")
        Traceback (most recent call last):
        ...
        ValueError: /nonexistent/game.log: cannot read (No such file or directory)
    """
    from fuzzypass.world.sources.ssl_log import LogFormatError, LogReader

    if os.path.isdir(path):
        raise ValueError(f"{path}: is a folder, not a log file")
    try:
        LogReader(path).close()
    except LogFormatError as exc:
        raise ValueError(f"{path}: {exc}") from None
    except (OSError, EOFError) as exc:
        why = getattr(exc, "strerror", None) or exc
        raise ValueError(f"{path}: cannot read ({why})") from None


def _duration_task(job: ReplayJob, path: str) -> float:
    return _duration(path)


Mapper = Callable[[Callable[[ReplayJob, Any], Any], Iterable[Any]], Iterator[Any]]


def local_mapper(job: ReplayJob, jobs: int | None = 1) -> Mapper:
    """Tasks in this process (``jobs=1``) or on worker processes, results in input order."""
    from fuzzypass.parallel import ordered_map

    def run(fn: Callable[[ReplayJob, Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        return ordered_map(functools.partial(fn, job), items, jobs=jobs, min_items=2)

    return run


def ray_mapper(job: ReplayJob) -> Mapper:
    """Tasks on the connected Ray cluster (:func:`fuzzypass.cluster.ray_map`), results in input order."""
    from fuzzypass.cluster import ray_map

    def run(fn: Callable[[ReplayJob, Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        return ray_map(fn, items, shared=job)

    return run


def replay_logs(
    paths: Sequence[str],
    job: ReplayJob,
    *,
    out_dir: str | None = None,
    part_seconds: float | None = None,
    mapper: Mapper | None = None,
) -> dict[str, Any]:
    """Replay many logs: write each one's decision lines and give the tournament summary.

    Args:
        paths: The logs (checked first: see :func:`check_log`).
        job: The settings of every task.
        out_dir: Where the decision files go (created if missing); beside each log when ``None``.
        part_seconds: Split each log into parts of this many seconds (``None``: one task per log).
        mapper: Runs the tasks (:func:`local_mapper`, the default, or :func:`ray_mapper`).

    Returns:
        The summary (JSON-ready; see the module docstring).

    Raises:
        ValueError: A path is missing or not a log (before any work).
    """
    for path in paths:
        check_log(path)
    run = mapper if mapper is not None else local_mapper(job)
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
    full = [os.path.abspath(p) for p in paths]
    folder = None if out_dir is None else os.path.abspath(out_dir)
    both = len(job.planned) > 1
    outs = {team: decisions_paths(full, folder, team if both else None) for team in job.planned}
    durations = list(run(_duration_task, full)) if part_seconds is not None else None
    token = secrets.token_hex(6)
    parts = [
        part
        for team in job.planned
        for part in plan_parts(full, outs[team], part_seconds, durations, token, team)
    ]
    results: dict[tuple[str, int], list[PartResult]] = {}
    which = {p: i for i, p in enumerate(full)}
    try:
        for part, result in zip(parts, run(run_part, parts), strict=True):
            i = which[part.path]
            results.setdefault((part.team, i), []).append(result)
            if part.count > 1 and part.index == part.count - 1:
                pieces = [q.out for q in parts if q.path == part.path and q.team == part.team]
                _join(pieces, outs[part.team][i])
    finally:
        for q in parts:
            if q.count > 1:
                with contextlib.suppress(OSError):
                    os.unlink(q.out)
    return summarize(
        paths,
        outs,
        results,
        job.planned,
        n_moments=job.moments,
        min_gap=job.min_gap,
        chance_grade=job.chance_grade,
    )


def _join(pieces: Sequence[str], out: str) -> None:
    """The part files of a log, in order, as its decision file (atomically)."""
    with atomic_open(out) as dst:
        for piece in pieces:
            with open(piece, "rb") as src:
                shutil.copyfileobj(src, dst, 1 << 20)

"""Decisions on a stream: the loop behind ``fuzzypass live``, ``replay`` and ``record``.

A :class:`Decider` takes raw datagrams (or log records) of the league's
streams, decodes them (:mod:`fuzzypass.world.sources.ssl_decode`), updates the
world model (:class:`fuzzypass.world.live.WorldModel`) and, for a new world
frame, plans the pass and writes one JSON object: the decision line.

A decision line holds ``timestamp`` (the frame's capture time, Unix s),
``frame`` (its frame number), ``source`` (``"vision:<camera>"`` or
``"tracker"``), ``possessor`` (our robot with the ball, or ``null``),
``reason`` (why there is no plan, else ``null``), ``plan`` (the JSON of
``fuzzypass plan --json``, or ``null``), ``ball`` (``[x, y]`` in our frame:
we attack ``+x``), ``clipped`` (robots moved onto the field lines for
planning), ``skipped`` (frames that arrived while this one waited and were
superseded by it), ``choice`` (the action held over frames,
:mod:`fuzzypass.hysteresis`: ``kind``, ``receiver``, ``pass_point``,
``grade``, ``kept``, and when kept although the plan's best graded higher
``best_receiver`` and ``best_grade``; ``null`` without a plan) and
``latency_ms``: the decided frame's age, from the kernel's arrival time of the
datagram that made it (:class:`fuzzypass.world.sources.udp.Receiver`: the time it
waited in the socket's buffer counts) to the decision; in a replay, from when the
record was read. With
``physics="measured"`` it also holds ``physics``: where the numbers planned
with come from (``source``: ``"default"``, ``"geometry"`` or ``"measured"``),
the parameters in use (``params``, keyed as ``--physics-param``), their 95%
intervals (``interval``) and the kicks measured so far (``kicks``).
With ``shots`` (``chips``) the plan's options carry ``"action"`` and the
``choice``'s ``kind`` may be ``"shot"`` (``"chip"``); without them every
line is what it was before shots and chips existed.

**Measured physics.** A decider made with ``physics="measured"`` feeds every
camera frame and geometry packet to a
:class:`~fuzzypass.estimation.PhysicsEstimator` as well as to the world
model (vision must be the frame stream: the tracker's frames are filtered
already) and plans with realistic physics at what it measured, as a
:class:`~fuzzypass.physics.PhysicsRange` over the estimate's intervals: each
pass is rated at the interval's ends as well as at its middle (the planner's
robust rating), so while few kicks are measured the plans are safe, and as the
intervals tighten they become the plans of the measured values. The estimate
is renewed once every :data:`ESTIMATE_EVERY` seconds of the stream's time.

Bad input never stops the loop: every datagram that cannot be used is counted
by kind (``malformed``, ``missing``, ``bad_value``, ``wrong_type``, ``stale``,
``unknown_source``; ``kernel``: dropped by the kernel, its buffer full) and skipped.

**Bounded work.** The loop never queues work. Each poll reads a bounded batch of
the datagrams waiting (:class:`~fuzzypass.world.sources.udp.Receiver`), keeps the
newest of each kind (:func:`newest_only`: a camera's detections, geometry, a
tracker frame, a referee state, garbage; told apart from the bytes by
:func:`~fuzzypass.world.sources.ssl_peek.datagram_key`, no decoding), counts the
others as ``unread`` and decodes only the kept ones; the decoder reads at most the
league's number of robots a frame (``capped`` counts the rest); the planner runs
once, on the newest frame. So a flood costs microseconds a datagram and the
decisions go on at the stream's pace.
"""

from __future__ import annotations

import dataclasses
import gc
import json
import time
from array import array
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import IO, TYPE_CHECKING, Any

import numpy as np

from fuzzypass.chips import check_model as check_chip_model
from fuzzypass.fuzzy import PassSystem, load_system
from fuzzypass.hysteresis import HOLD, Choice, HoldRule, hold_choice
from fuzzypass.model import PassModel, get_model
from fuzzypass.physics import Physics, RealisticPhysics, get_physics
from fuzzypass.planner import plan_many
from fuzzypass.shots import check_model as check_shot_model
from fuzzypass.util import json_default
from fuzzypass.world.sources.ssl_peek import datagram_key
from fuzzypass.world.sources.streams import STREAMS as STREAMS_TABLE
from fuzzypass.world.sources.streams import WIRES, Stream, carried_by

if TYPE_CHECKING:
    from fuzzypass.estimation import PhysicsEstimate, PhysicsEstimator
    from fuzzypass.world.live import LiveFrame, WorldModel
    from fuzzypass.world.scenario import Scenario

__all__ = ["DROP_KINDS", "ESTIMATE_EVERY", "MEASURED", "STREAMS", "Decider", "DecisionStats", "newest_only"]

#: The physics name that plans with what the stream measures.
MEASURED = "measured"
#: Seconds of stream time between two estimates of the physics (an estimate costs milliseconds).
ESTIMATE_EVERY = 1.0

#: The streams a decider reads, by the name used on the command line and in counts (the table's wires).
STREAMS = WIRES

#: Why a datagram was not used (the summary's ``dropped`` keys).
DROP_KINDS = ("malformed", "missing", "bad_value", "wrong_type", "stale", "unknown_source")


@dataclass
class DecisionStats:
    """What a run did: frames, decisions, drops by kind and decision latencies.

    ``unread`` counts datagrams superseded in their poll by a newer one of their kind and
    never decoded, ``capped`` the robots and balls a decoder left unread beyond its caps,
    ``seconds`` the run's length (set by :func:`run_loop`; ``decisions_per_s`` in the summary).

    Example:
        >>> s = DecisionStats()
        >>> s.latency(1.0); s.latency(3.0); s.frames = 2
        >>> s.summary()["latency_ms"]
        {'p50': 2.0, 'p99': 2.98, 'max': 3.0}
    """

    frames: int = 0
    decisions: int = 0
    plans: int = 0
    skipped: int = 0
    unread: int = 0
    capped: int = 0
    seconds: float = 0.0
    packets: Counter[str] = field(default_factory=Counter)
    dropped: Counter[str] = field(default_factory=Counter)
    _latencies: array[float] = field(default_factory=lambda: array("d"))

    def latency(self, ms: float) -> None:
        """Record one decision's latency."""
        self._latencies.append(ms)

    def summary(self) -> dict[str, Any]:
        """The figures of the summary (JSON-ready)."""
        lat = np.frombuffer(self._latencies, dtype=np.float64) if len(self._latencies) else None
        figures = (
            {
                "p50": round(float(np.percentile(lat, 50)), 3),
                "p99": round(float(np.percentile(lat, 99)), 3),
                "max": round(float(lat.max()), 3),
            }
            if lat is not None
            else {"p50": None, "p99": None, "max": None}
        )
        return {
            "frames": self.frames,
            "decisions": self.decisions,
            "plans": self.plans,
            "skipped": self.skipped,
            "unread": self.unread,
            "capped": self.capped,
            "decisions_per_s": round(self.decisions / self.seconds, 2) if self.seconds > 0 else None,
            "packets": dict(self.packets),
            "dropped": {k: self.dropped.get(k, 0) for k in DROP_KINDS}
            | {k: v for k, v in self.dropped.items() if k not in DROP_KINDS},
            "latency_ms": figures,
        }

    def text(self) -> str:
        """The summary in a few lines for people (stderr at the end of a run)."""
        s = self.summary()
        lat = s["latency_ms"]
        drops = ", ".join(f"{k} {v}" for k, v in s["dropped"].items())
        p = "n/a" if lat["p50"] is None else f"p50 {lat['p50']:.3f} ms, p99 {lat['p99']:.3f} ms"
        rate = "" if s["decisions_per_s"] is None else f", {s['decisions_per_s']:.1f} decisions/s"
        return (
            f"frames {s['frames']}, decisions {s['decisions']} ({s['plans']} with a plan), "
            f"skipped {s['skipped']}\n"
            f"packets: {', '.join(f'{k} {v}' for k, v in s['packets'].items()) or 'none'}; "
            f"unread {s['unread']} (superseded in their poll); robots over the cap {s['capped']}\n"
            f"dropped: {drops}\n"
            f"latency: {p} (frame age since the kernel's arrival){rate}\n"
        )


class Decider:
    """Datagrams in, decision lines out.

    Args:
        world: The world model (:class:`fuzzypass.world.live.WorldModel`).
        system: The fuzzy system (the model's when ``None``; under :data:`MEASURED` the
            model's ``measured_system``, when it has one).
        dynamic: Plan with the dynamic analysis.
        physics: ``"paper"``, ``"realistic"``, :data:`MEASURED` or a physics model. Under
            realistic physics the geometry's two-phase ball model replaces the given one's
            ball when a geometry packet carried it; measured, see the module docstring.
        model: The pass model.
        stats: Where the counts go (a new :class:`DecisionStats` when ``None``).
        frame_streams: The streams whose frames are world frames: ``("vision",)``, or
            ``("tracker",)`` (vision then gives the geometry only).
        hold: The hysteresis' margin (:mod:`fuzzypass.hysteresis`; 0 or ``None``: none, each
            line's choice is its plan's best), applied line by line in frame order.
        shots: Plan the shot on goal too (``plan_many(..., shots=True)``): each plan's options
            carry ``"action"`` and the held choice may be a shot (``kind`` ``"shot"``).
        chips: Plan chip passes too (realistic physics only: under the paper's the plan has
            none, as the planner's); the held choice may be a chip (``kind`` ``"chip"``).

    Raises:
        ValueError: A bad hold margin, or shots or chips with a model that cannot rate them.

    Example:
        >>> from fuzzypass.world.live import WorldModel
        >>> d = Decider(WorldModel(team="blue"), shots=True)
        >>> d.shots, d.chips
        (True, False)
    """

    def __init__(
        self,
        world: WorldModel,
        system: PassSystem | None = None,
        *,
        dynamic: bool = True,
        physics: Physics | str | None = None,
        model: PassModel | str | None = None,
        stats: DecisionStats | None = None,
        frame_streams: tuple[str, ...] = ("vision",),
        hold: float | None = HOLD,
        shots: bool = False,
        chips: bool = False,
    ) -> None:
        from fuzzypass.world.sources import ssl_decode

        if hold is not None:
            HoldRule(margin=hold)  # checked now, not at the first plan

        self.world: WorldModel = world
        self.model = get_model(model)
        self.shots, self.chips = bool(shots), bool(chips)
        if shots:
            check_shot_model(self.model)  # checked now, not at the first plan
        if chips:
            check_chip_model(self.model)
        measured = isinstance(physics, str) and physics == MEASURED
        if system is None and measured and self.model.measured_system:
            system = load_system(self.model.measured_system)  # the system tuned across the range
        self.system = system
        self.dynamic = dynamic
        self.estimator: PhysicsEstimator | None = None
        self._estimate: PhysicsEstimate | None = None
        self._estimated_at = -float("inf")
        self._measured: Physics | None = None  # the range of the current estimate, built once
        taps: dict[str, Callable[..., Any]] = {}
        if measured:
            from fuzzypass.estimation import PhysicsEstimator

            physics = "realistic"
            self.estimator = PhysicsEstimator(team=world.team, preset=world.preset or "ssl-a")
            taps = {"on_vision": self.estimator.on_vision, "on_geometry": self.estimator.on_geometry}
        self.physics = get_physics(physics)
        self._taps = taps
        self.stats = stats if stats is not None else DecisionStats()
        self._packet_error = ssl_decode.PacketError
        # per stream of the table: its decoder, and what its datagrams carry with the world's handler
        self._routes = {
            wire: (
                STREAMS_TABLE[wire].decode_function(),
                tuple((s, getattr(world, s.handler)) for s in carried_by(wire)),
            )
            for wire in STREAMS
        }
        self.frame_streams = frame_streams
        self._used: dict[tuple[str, tuple[str, ...]], Any] = {}  # _route by stream and frame_streams
        self._t_frame_ns: int | None = None
        self._pending = 0
        self.hold = hold or 0.0
        self._rules: dict[tuple[float, float], HoldRule] = {}  # by grade range
        self._choice: Choice | None = None

    def feed(self, stream: str, data: bytes, t_recv_ns: int, t_wall_ns: int | None = None) -> bool:
        """Take one datagram; whether it made a new world frame (a decision is due).

        The datagram is decoded by its stream's decoder and each frame it carries goes to its
        handler on the world model (geometry before detections); world frames count only from
        :attr:`frame_streams`. A datagram that cannot be used is counted in ``stats.dropped``
        by kind (``unknown_stream``: a stream that is not in the table, or whose frames are not used).

        Args:
            stream: The stream's name (:data:`STREAMS`).
            data: The datagram.
            t_recv_ns: When it was received, ns: the world model's clock (silent cameras, the
                estimator), so a log replays with its records' times whatever the machine's pace.
            t_wall_ns: When it came to this decider by the wall clock, ns, which a decision's
                ``latency_ms`` is measured from (``None``: ``t_recv_ns``, as in a live game).
        """
        self.stats.packets[stream] += 1
        key = (stream, self.frame_streams)
        route = self._used.get(key)
        if route is None:
            route = self._used[key] = self._route(stream)
        decode, used = route
        if decode is None:
            self.stats.dropped["unknown_stream"] += 1
            return False
        try:
            decoded = decode(data)
        except self._packet_error as exc:
            self.stats.dropped[exc.kind] += 1
            return False
        made = False
        for s, handle in used:
            frame = decoded if s.part is None else decoded[s.part]
            if frame is None:
                continue
            self.stats.capped += getattr(frame, "capped", 0)
            tap = self._taps.get(s.handler)
            if tap is not None and s.frame_rank:
                tap(frame, t_recv_ns * 1e-9)
            elif tap is not None:
                tap(frame)
            if not s.frame_rank:
                handle(frame)
            elif handle(frame, t_recv_ns * 1e-9):
                made = True
            else:
                self.stats.dropped["stale"] += 1
                return False
        if not made:
            return False
        self.stats.frames += 1
        self._pending += 1
        self._t_frame_ns = t_recv_ns if t_wall_ns is None else t_wall_ns
        return True

    def _route(self, stream: str) -> tuple[Callable[[bytes], Any] | None, tuple[tuple[Stream, Any], ...]]:
        """A stream's decoder and what of its datagrams is used, with the handlers (``None``: nothing)."""
        route = self._routes.get(stream)
        if route is None:
            return None, ()
        used = tuple(
            (s, handle) for s, handle in route[1] if not s.frame_rank or s.name in self.frame_streams
        )
        return (route[0] if used else None), used

    def discard(self) -> None:
        """Forget the frames that came since the last decision (decode-and-track-only runs)."""
        self._pending = 0

    def estimate(self, now: float) -> PhysicsEstimate | None:
        """The estimate of the physics (``None`` unless the decider measures).

        It is renewed when :data:`ESTIMATE_EVERY` s of stream time (``now``, s) passed since the last.
        """
        if self.estimator is None:
            return None
        if self._estimate is None or not (0.0 <= now - self._estimated_at < ESTIMATE_EVERY):
            self._estimate, self._estimated_at = self.estimator.estimate(), now
            self._measured = None
        return self._estimate

    def _physics_for(self, frame: LiveFrame) -> Physics:
        if self.estimator is not None:
            from fuzzypass.physics import PhysicsRange

            est = self.estimate(frame.timestamp)
            if self._measured is None and est is not None:
                base = self.physics if isinstance(self.physics, RealisticPhysics) else None
                self._measured = PhysicsRange.from_params(est.params, est.interval, base=base)
            assert self._measured is not None
            return self._measured
        own = getattr(frame, "physics", None)
        if isinstance(self.physics, RealisticPhysics) and isinstance(own, RealisticPhysics):
            return dataclasses.replace(self.physics, ball=own.ball)  # the league's ball, our settings
        return self.physics

    def decide(self) -> dict[str, Any] | None:
        """The decision on the newest world frame (``None`` when no frame came since the last one)."""
        taken = self.take()
        return None if taken is None else self.finish([taken])[0]

    def take(self) -> _Taken | None:
        """The newest world frame, to be planned by :meth:`finish` (``None`` if none came since)."""
        if not self._pending or self._t_frame_ns is None:
            return None
        skipped = self._pending - 1
        self.stats.skipped += skipped
        self._pending = 0
        frame = self.world.snapshot()
        scene, reason = frame.scene, frame.reason or None
        if scene is not None and scene.team_ids.shape[0] < 2:
            scene, reason = None, "no teammate to pass to"
        physics = self._physics_for(frame)  # renews the estimate when it is due
        return _Taken(frame, scene, reason, skipped, self._t_frame_ns, physics, self._estimate)

    def finish(self, taken: list[_Taken]) -> list[dict[str, Any]]:
        """The decision lines of frames from :meth:`take`, planned together (a replay plans in batches).

        Each plan is what :func:`fuzzypass.plan` gives for its frame's scene.
        """
        todo = [t for t in taken if t.scene is not None]
        plans: dict[int, dict[str, Any]] = {}
        ranges: dict[int, tuple[float, float]] = {}
        errors: dict[int, str] = {}
        if todo:
            try:
                results = plan_many(
                    [t.scene for t in todo if t.scene is not None],
                    self.system,
                    dynamic=self.dynamic,
                    model=self.model,
                    physics=[t.physics for t in todo],
                    shots=self.shots,
                    chips=self.chips,
                )
                plans = {id(t): r.to_dict() for t, r in zip(todo, results, strict=True)}
                ranges = {id(t): r.grade_range for t, r in zip(todo, results, strict=True)}
            except ValueError as exc:  # a scene the planner cannot rate: say so, keep going
                errors = {id(t): f"no plan: {exc}" for t in todo}
        lines = []
        for t in taken:
            plan_json = plans.get(id(t))
            frame, ball = t.frame, t.frame.ball_xy
            line = {
                "timestamp": frame.timestamp,
                "frame": frame.frame_number,
                "source": frame.source,
                "possessor": frame.possessor,
                "reason": errors.get(id(t), t.reason),
                "plan": plan_json,
                "ball": None if ball is None else [round(float(ball[0]), 4), round(float(ball[1]), 4)],
                "clipped": int(frame.clipped),
                "skipped": t.skipped,
                "choice": self._hold(plan_json, ranges.get(id(t))),
            }
            if t.estimate is not None:  # the frame's own estimate, also in a batch that straddles a renewal
                line["physics"] = _physics_line(t.estimate)
            latency = (time.time_ns() - t.t_recv_ns) / 1e6
            line["latency_ms"] = round(latency, 3)
            self.stats.decisions += 1
            self.stats.plans += plan_json is not None
            self.stats.latency(latency)
            lines.append(line)
        return lines

    def _hold(self, plan: dict[str, Any] | None, grade_range: tuple[float, float] | None) -> Any:
        """The line's ``choice``: the previous frame's held or switched by this plan (frame order)."""
        rule = None
        if grade_range is not None and self.hold > 0.0:
            rule = self._rules.get(grade_range)
            if rule is None:
                rule = self._rules[grade_range] = HoldRule.for_range(grade_range, self.hold)
        self._choice = hold_choice(self._choice, plan, rule)
        return None if self._choice is None else self._choice.to_dict()


def _physics_line(est: PhysicsEstimate) -> dict[str, Any]:
    """A decision line's ``physics`` object: the source, the values, their intervals and the kicks."""
    return {
        "source": est.source,
        "params": {k: round(v, 5) for k, v in est.params.items()},
        "interval": {k: [round(lo, 5), round(hi, 5)] for k, (lo, hi) in est.interval.items()},
        "kicks": int(est.samples.get("kicks", 0)),
    }


@dataclass(frozen=True)
class _Taken:
    """A world frame taken for a decision: its scene (or why none), when it came, and its physics.

    ``estimate`` is the estimate behind ``physics`` when the decider measures.
    """

    frame: LiveFrame
    scene: Scenario | None
    reason: str | None
    skipped: int
    t_recv_ns: int
    physics: Physics
    estimate: PhysicsEstimate | None = None


def write_line(line: dict[str, Any], out: IO[str]) -> str:
    """Write one decision as a JSON line (no NaN: ``null``); the text written."""
    text = json.dumps(line, allow_nan=False, default=json_default) + "\n"
    out.write(text)
    return text


def run_loop(
    poll: Callable[[float], Iterable[tuple[str, bytes, int]]],
    decider: Decider,
    emit: Callable[[dict[str, Any]], None],
    *,
    max_frames: int | None = None,
    duration: float | None = None,
    should_stop: Callable[[], bool] = lambda: False,
) -> None:
    """Read, feed and decide until told to stop (``max_frames`` decisions, ``duration`` s, ``should_stop``).

    Args:
        poll: Gives the datagrams waiting, as ``(stream, data, t_recv_ns)``, waiting up to its argument (s).
        decider: The decider.
        emit: Called with each decision line.
        max_frames: Stop after this many decisions.
        duration: Stop after this many seconds.
        should_stop: Polled between reads.
    """
    began = time.monotonic()
    end = None if duration is None else began + duration
    # What exists now (modules, the system, the world model) lives for the whole run: out of the
    # garbage collector's sight, so that its full collections do not stall a decision.
    gc.collect()
    gc.freeze()
    stats = decider.stats
    try:
        while not should_stop():
            timeout = 0.1 if end is None else max(0.0, min(0.1, end - time.monotonic()))
            kept, stats.unread = newest_only(list(poll(timeout)), stats.unread)
            for stream, data, t_ns in kept:
                decider.feed(stream, data, t_ns)
            line = decider.decide()
            if line is not None:
                emit(line)
                if max_frames is not None and stats.decisions >= max_frames:
                    return
            if end is not None and time.monotonic() >= end:
                return
    finally:
        stats.seconds = time.monotonic() - began


def newest_only(
    batch: list[tuple[str, bytes, int]], unread: int = 0
) -> tuple[list[tuple[str, bytes, int]], int]:
    """The newest datagram of each kind in ``batch`` (in batch order), and ``unread`` plus the others.

    A kind is a stream with :func:`~fuzzypass.world.sources.ssl_peek.datagram_key`'s key: one
    camera's detections, geometry, a tracker frame, a referee state, or bytes that are none of
    these (the newest of those is decoded, to be counted by its fault). The bytes' top-level
    fields are walked, nothing is decoded.

    Example:
        >>> det = lambda camera, n: bytes([0x0A, 0x04, 0x08, n, 0x20, camera])
        >>> batch = [("vision", det(0, 1), 1), ("vision", det(1, 1), 2), ("vision", det(0, 2), 3),
        ...          ("vision", b"junk", 4), ("vision", b"more junk", 5)]
        >>> kept, unread = newest_only(batch)
        >>> [t for _, _, t in kept], unread
        ([2, 3, 5], 2)
    """
    if len(batch) < 2:
        return batch, unread
    newest: dict[tuple[str, tuple[str, int]], int] = {}
    for i, (stream, data, _) in enumerate(batch):
        newest[(stream, datagram_key(stream, data))] = i
    if len(newest) == len(batch):
        return batch, unread
    keep = sorted(newest.values())
    return [batch[i] for i in keep], unread + len(batch) - len(keep)

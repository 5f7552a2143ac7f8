"""The live game behind the page: the decision loop on the league's streams, the newest frame kept.

A :class:`LiveFeed` opens the stream sockets (a
:class:`~fuzzypass.world.sources.udp.Receiver`) when it is made and, once
started, runs :func:`fuzzypass.decisions.run_loop` in a background thread: all
datagrams waiting are fed to the world model and the newest frame is planned.
Each decision replaces the feed's newest frame (the frame JSON of
:func:`fuzzypass.games.frame_json`, with ``stats``: frames per second over the
last second, the decision's latency, frames skipped and datagrams dropped by
kind). Nothing is queued: a viewer that is slow sees the newest frame when it
is ready for one, never a backlog.

Viewers (``GET /api/live/stream``) are limited to :data:`MAX_VIEWERS`
(:class:`Viewers`): one whose writes have been stuck for :data:`IDLE_AFTER`
seconds (it stopped reading) gives way to a new viewer, and one stuck for
:data:`WRITE_TIMEOUT` seconds loses its place in any case.

Example:
    >>> from fuzzypass.decisions import Decider
    >>> from fuzzypass.world.live import WorldModel
    >>> from fuzzypass.world.sources.udp import Address
    >>> feed = LiveFeed({"vision": Address("127.0.0.1", 0)}, Decider(WorldModel(team="yellow")))
    >>> feed.latest() is None, feed.receiver.bound("vision").port > 0
    (True, True)
    >>> feed.close()
"""

from __future__ import annotations

import threading
import time
from collections import deque
from typing import Any

from fuzzypass.decisions import DROP_KINDS, Decider, run_loop
from fuzzypass.games import dumps, frame_json
from fuzzypass.world.sources.streams import STREAMS, frame_streams

__all__ = ["IDLE_AFTER", "MAX_VIEWERS", "WRITE_TIMEOUT", "LiveFeed", "Viewer", "Viewers"]

#: Viewers of the stream at once (more get 503, unless one of them is idle).
MAX_VIEWERS = 16
#: Seconds a viewer's write may take before its place is given to a new viewer.
IDLE_AFTER = 2.0
#: Seconds a viewer's write may take before it loses its place anyway.
WRITE_TIMEOUT = 10.0


class Viewer:
    """One viewer's place: when its last write ended, and whether it lost its place.

    The stream calls :meth:`wrote` after every write that went through; a viewer that
    stops reading stops doing so once the buffers between it and the server are full.
    """

    __slots__ = ("dropped", "since")

    def __init__(self, now: float) -> None:
        self.since = now
        self.dropped = False

    def wrote(self, now: float | None = None) -> None:
        """A write went through at ``now`` (monotonic seconds)."""
        self.since = time.monotonic() if now is None else now


class Viewers:
    """The places of the live stream's viewers: at most ``limit``; the idle give way.

    Args:
        limit: Most viewers at once.
        idle_after: Seconds without a write after which a viewer gives way to a new one.
        write_timeout: Seconds without a write after which a viewer loses its place anyway.

    Example:
        >>> v = Viewers(limit=1, idle_after=2.0, write_timeout=10.0)
        >>> first = v.admit(0.0)
        >>> v.admit(1.0) is None  # the first wrote a second ago: still reading
        True
        >>> second = v.admit(3.0)  # the first has been stuck for 3 s: it gives way
        >>> first.dropped, second.dropped, len(v)
        (True, False, 1)
    """

    def __init__(
        self, limit: int = MAX_VIEWERS, idle_after: float = IDLE_AFTER, write_timeout: float = WRITE_TIMEOUT
    ) -> None:
        self.limit, self.idle_after, self.write_timeout = limit, idle_after, write_timeout
        self._lock = threading.Lock()
        self._places: list[Viewer] = []
        #: Viewers that lost their place: to a new viewer, or at the write timeout.
        self.dropped = 0

    def __len__(self) -> int:
        with self._lock:
            return len(self._places)

    def _drop(self, viewer: Viewer) -> None:
        viewer.dropped = True
        self._places.remove(viewer)
        self.dropped += 1

    def admit(self, now: float) -> Viewer | None:
        """A place for a new viewer at ``now``, or ``None`` when every place is taken and none is idle."""
        with self._lock:
            for stuck in [v for v in self._places if now - v.since >= self.write_timeout]:
                self._drop(stuck)
            if len(self._places) >= self.limit:
                oldest = min(self._places, key=lambda v: v.since)
                if now - oldest.since < self.idle_after:
                    return None
                self._drop(oldest)
            viewer = Viewer(now)
            self._places.append(viewer)
            return viewer

    def leave(self, viewer: Viewer) -> None:
        """Give ``viewer``'s place back (nothing when it lost it already)."""
        with self._lock:
            if viewer in self._places:
                self._places.remove(viewer)


class LiveFeed:
    """The decision loop of a live game in a background thread, its newest frame for the page.

    Args:
        streams: Stream name (``"vision"``, ``"tracker"``, ``"referee"``) to its address.
        decider: The decider (its world model sets the team and side; ``frame_streams`` as ``live``).
        interface: The interface that joins multicast groups.

    Raises:
        OSError: A socket cannot be opened (the address is taken, say).
    """

    def __init__(self, streams: dict[str, Any], decider: Decider, *, interface: str | None = None) -> None:
        from fuzzypass.world.sources.ssl_decode import PacketError
        from fuzzypass.world.sources.ssl_frames import STAGE_NAMES
        from fuzzypass.world.sources.udp import Receiver

        self.streams = dict(streams)
        self.decider = decider
        decider.frame_streams = frame_streams(streams)  # with the tracker, vision for the geometry only
        self.receiver = Receiver(self.streams, interface=interface)
        self._decode_referee = STREAMS["referee"].decode_function()
        self._packet_error = PacketError
        self._stage_names: dict[int, str] = dict(STAGE_NAMES)
        self._stage: str | None = None
        self._lock = threading.Lock()
        self._seq = 0
        self._frame: dict[str, Any] | None = None
        self._text = ""
        self._world: Any = None
        self._times: deque[float] = deque(maxlen=256)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.viewers = Viewers()
        self.error: str | None = None

    # -- the loop ----------------------------------------------------------------------

    def _poll(self, timeout: float) -> list[tuple[str, bytes, int]]:
        got = []
        for d in self.receiver.poll(timeout):
            if d.stream == "referee":
                try:
                    state = self._decode_referee(d.data)
                    self._stage = self._stage_names.get(state.stage, f"UNKNOWN_{state.stage}")
                except self._packet_error:
                    pass  # the decider counts it
            got.append((d.stream, d.data, d.t_recv_ns))
        # refused senders, the kernel's drops and what failed before a stream locked, as `live` counts them
        self.decider.stats.dropped.update(self.receiver.take_dropped())
        return got

    def _emit(self, line: dict[str, Any]) -> None:
        world = self.decider.world.snapshot()  # the frame just planned (the world has not moved since)
        now = time.monotonic()
        self._times.append(now)
        while self._times and now - self._times[0] > 1.0:
            self._times.popleft()
        dropped = self.decider.stats.dropped
        stats = {
            "fps": float(len(self._times)),
            "latency_ms": line.get("latency_ms"),
            "skipped": int(line.get("skipped", 0)),
            "dropped": {k: int(dropped.get(k, 0)) for k in DROP_KINDS}
            | {k: int(v) for k, v in dropped.items() if k not in DROP_KINDS},
        }
        frame = frame_json(world.timestamp, world, line, stage=self._stage, stats=stats)
        text = dumps(frame)
        with self._lock:
            self._seq += 1
            self._frame, self._text, self._world = frame, text, world

    def _run(self) -> None:
        try:
            run_loop(self._poll, self.decider, self._emit, should_stop=self._stop.is_set)
        except Exception as exc:  # the page says so; the server goes on
            self.error = f"the live loop stopped: {exc}"

    def start(self) -> None:
        """Start the loop (once)."""
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name="fuzzypass-live", daemon=True)
            self._thread.start()

    def close(self) -> None:
        """Stop the loop and close the sockets."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)
        self.receiver.close()

    # -- the newest frame --------------------------------------------------------------

    def latest(self) -> tuple[int, str] | None:
        """``(sequence number, frame JSON text)`` of the newest frame, ``None`` before the first."""
        with self._lock:
            return None if self._frame is None else (self._seq, self._text)

    def frame(self) -> dict[str, Any] | None:
        """The newest frame JSON with ``"scenario"``: its scene file, or ``None`` when it has none."""
        with self._lock:
            frame, world = self._frame, self._world
        if frame is None:
            return None
        return frame | {"scenario": None if world.scene is None else world.scene.to_dict()}

    def subscribe(self, now: float | None = None) -> Viewer | None:
        """A new viewer's place (``None``: :data:`MAX_VIEWERS` viewers, none of them idle).

        Viewers stuck on a write for :data:`WRITE_TIMEOUT` lose their place first; when every
        place is still taken, the viewer idle longest (:data:`IDLE_AFTER` at least) gives way.
        """
        return self.viewers.admit(time.monotonic() if now is None else now)

    def unsubscribe(self, viewer: Viewer) -> None:
        """Give a viewer's place back."""
        self.viewers.leave(viewer)

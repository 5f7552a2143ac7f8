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

Viewers (``GET /api/live/stream``) are limited to :data:`MAX_VIEWERS`.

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

__all__ = ["MAX_VIEWERS", "LiveFeed"]

#: Viewers of the stream at once (more get 503).
MAX_VIEWERS = 16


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
        self._viewers = 0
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
        self.decider.stats.dropped["unknown_source"] = self.receiver.counts["unknown_source"]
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
            "dropped": {k: int(dropped.get(k, 0)) for k in DROP_KINDS},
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

    def subscribe(self) -> bool:
        """Count a viewer in (``False``: already :data:`MAX_VIEWERS`)."""
        with self._lock:
            if self._viewers >= MAX_VIEWERS:
                return False
            self._viewers += 1
            return True

    def unsubscribe(self) -> None:
        """Count a viewer out."""
        with self._lock:
            self._viewers = max(0, self._viewers - 1)

"""The cameras of a running game: each one's latest frame; stale frames, restarts, silent cameras forgotten.

:class:`Cameras` keeps, per camera id, the newest detection frame it sent, cleaned
(:func:`~fuzzypass.world.detections.clean_detections`: unsure and impossible robots left
out; ball candidates off the field or unsure left out). A frame that is not newer than
the camera's last one is stale; one far older is a restart of the source. A camera not
heard from for ``stale_after`` seconds of receive time is forgotten. :meth:`Cameras.merged`
gives the robots of all live cameras merged by id and all their ball candidates: what
:class:`fuzzypass.world.live.WorldModel` builds its frame from. Every event is counted in
the world model's counters (``stale``, ``restarts``, ``forgotten``, ``low_confidence``,
``invalid``, ``balls_ignored``).

Example:
    >>> from fuzzypass.world.sources.ssl_frames import RobotDetections, VisionFrame
    >>> from collections import Counter
    >>> counters = Counter()
    >>> cams = Cameras(counters, stale_after=0.25, restart_frames=100, restart_seconds=1.0,
    ...                min_confidence=0.1)
    >>> yellow = RobotDetections.of([1], [[1.0, 0.0]])
    >>> def frame(camera, n):
    ...     return VisionFrame(camera, n, n / 60, n / 60, np.zeros((0, 2)), np.zeros(0), yellow,
    ...                        RobotDetections.empty())
    >>> limit = np.array([4.8, 3.3])
    >>> [cams.take(frame(cam, n), t, limit) for cam, n, t in ((0, 5, 0.0), (0, 5, 0.01), (1, 2, 0.5))]
    [True, False, True]
    >>> counters["stale"], counters["forgotten"], cams.merged()[0].ids.tolist()
    (1, 1, [1])
"""

from __future__ import annotations

import math
from collections.abc import MutableMapping
from dataclasses import dataclass

import numpy as np

from fuzzypass.util import FloatArray
from fuzzypass.world.detections import RobotSet, clean_detections, merge_sets
from fuzzypass.world.sources.ssl_frames import VisionFrame

__all__ = ["Cameras"]


@dataclass
class _Camera:
    """One camera's latest frame: its number and times, its robots by colour and its ball candidates."""

    frame_number: int
    t_capture: float
    t_recv: float
    yellow: RobotSet
    blue: RobotSet
    balls_xy: FloatArray
    balls_conf: FloatArray


class Cameras:
    """Each camera's latest frame, by camera id.

    Args:
        counters: Where the events are counted (the world model's counters: every key there).
        stale_after: A camera silent this long (receive time) is forgotten, s.
        restart_frames: A camera's ``frame_number`` going back by more is a restart.
        restart_seconds: A camera's ``t_capture`` going back by more is a restart, s.
        min_confidence: Robots and balls less confident than this are left out.

    Attributes:
        now: The newest receive time seen, s (``-inf`` before any).
    """

    def __init__(
        self,
        counters: MutableMapping[str, int],
        *,
        stale_after: float,
        restart_frames: int,
        restart_seconds: float,
        min_confidence: float,
    ) -> None:
        self.counters = counters
        self.stale_after = stale_after
        self.restart_frames = restart_frames
        self.restart_seconds = restart_seconds
        self.min_confidence = min_confidence
        self.now = -math.inf
        self._cameras: dict[int, _Camera] = {}

    def forget(self, t_recv: float) -> None:
        """Advance the clock to ``t_recv`` (s; a non-finite time does not) and forget the silent cameras."""
        if math.isfinite(t_recv):
            self.now = max(self.now, t_recv)
        old = [k for k, cam in self._cameras.items() if self.now - cam.t_recv > self.stale_after]
        for k in old:
            del self._cameras[k]
        self.counters["forgotten"] += len(old)

    def _stale(self, frame: VisionFrame) -> bool:
        """Whether ``frame`` is not newer than its camera's last one (a restart is counted, not stale)."""
        cam = self._cameras.get(frame.camera_id)
        if cam is None:
            return False
        c = self.counters
        if (
            cam.frame_number - frame.frame_number > self.restart_frames
            or cam.t_capture - frame.t_capture > self.restart_seconds
        ):
            c["restarts"] += 1
        elif frame.frame_number <= cam.frame_number or frame.t_capture < cam.t_capture:
            c["stale"] += 1
            return True
        return False

    def take(self, frame: VisionFrame, t_recv: float, ball_limit: FloatArray) -> bool:
        """Take one camera's frame received at ``t_recv`` (s); ``False`` when it was stale.

        Args:
            frame: The decoded frame (league coordinates, m).
            t_recv: When it was received, s.
            ball_limit: ``(2,)`` the largest ``|x|, |y|`` of a ball candidate (the field and its boundary).
        """
        c = self.counters
        self.forget(t_recv)
        if self._stale(frame):
            return False
        yellow, low_y, bad_y = clean_detections(frame.yellow, self.min_confidence)
        blue, low_b, bad_b = clean_detections(frame.blue, self.min_confidence)
        c["low_confidence"] += low_y + low_b
        c["invalid"] += bad_y + bad_b
        bxy = np.asarray(frame.balls_xy, dtype=np.float64).reshape(-1, 2)
        bconf = np.asarray(frame.balls_confidence, dtype=np.float64).reshape(-1)
        if bconf.shape[0] != bxy.shape[0]:
            c["invalid"] += bxy.shape[0]
            bxy, bconf = bxy[:0], bconf[:0]
        keep = np.isfinite(bxy).all(axis=1) & (np.abs(bxy) <= ball_limit).all(axis=1)
        keep &= bconf >= self.min_confidence
        if not keep.all():
            c["balls_ignored"] += int(keep.shape[0] - np.count_nonzero(keep))
            bxy, bconf = bxy[keep], bconf[keep]
        self._cameras[frame.camera_id] = _Camera(
            frame.frame_number, frame.t_capture, t_recv, yellow, blue, bxy, bconf
        )
        return True

    def merged(self) -> tuple[RobotSet, RobotSet, FloatArray, FloatArray]:
        """The live cameras' yellow and blue robots merged by id, and all their ball candidates.

        Returns:
            Yellow, blue, the candidates ``(k, 2)`` m and their confidences ``(k,)``.
        """
        self.forget(self.now)
        cams = list(self._cameras.values())
        yellow = merge_sets([c.yellow for c in cams])
        blue = merge_sets([c.blue for c in cams])
        bxy = np.concatenate([c.balls_xy for c in cams]) if cams else np.zeros((0, 2))
        bconf = np.concatenate([c.balls_conf for c in cams]) if cams else np.zeros(0)
        return yellow, blue, bxy, bconf

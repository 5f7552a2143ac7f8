"""A moving game sent to loopback ports from a thread, for the live-feed tests (bounded in time)."""

from __future__ import annotations

import dataclasses
import socket
import threading
import time

import numpy as np

from fuzzypass import random_scenario


class LoopbackSender:
    """A 6 v 6 game at 60 Hz on 127.0.0.1: two scenes in turn, a second each, the team sliding along x.

    Args:
        vision: The vision port.
        referee: The referee port (FORCE_START ten times a second).
        seconds: Stop after this long even if nobody stops it.
        step: How far (m) the team moves each frame within a scene's second.
    """

    def __init__(self, vision: int, referee: int, seconds: float = 60.0, step: float = 0.003) -> None:
        self.ports = (vision, referee)
        self.scenes = [random_scenario(seed, "ssl-a", 6) for seed in (3, 4)]
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.stop = threading.Event()
        self.seconds = seconds
        self.step = step
        self.thread = threading.Thread(target=self.run, daemon=True)

    def run(self) -> None:
        from fuzzypass.world.sources.ssl_synthetic import referee_packet, vision_packets

        began = time.monotonic()
        i = 0
        while not self.stop.is_set() and time.monotonic() - began < self.seconds:
            scene = self.scenes[(i // 60) % 2]  # another scene every second
            moved = dataclasses.replace(scene, team_xy=scene.team_xy + np.array([self.step * (i % 60), 0.0]))
            now = time.time()
            if i % 6 == 0:
                self.sock.sendto(referee_packet("FORCE_START", timestamp=now), ("127.0.0.1", self.ports[1]))
            for p in vision_packets(moved, cameras=2, frame_number=i, t_capture=now):
                self.sock.sendto(p, ("127.0.0.1", self.ports[0]))
            i += 1
            time.sleep(max(0.0, began + i / 60 - time.monotonic()))

    def __enter__(self) -> LoopbackSender:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop.set()
        self.thread.join(timeout=5)
        self.sock.close()

"""A whole synthetic game as a league log: for the replay tests, the seek measurement and demos.

:func:`write_game_log` writes ``seconds`` of a game: vision from ``cameras``
cameras at ``hz`` frames per second, a geometry packet every 3 s, and the
referee at 10 Hz (``NORMAL_START``, a ``STOP`` of 4 s every 40 s then
``FORCE_START``, the second half after half the game). The play is a few random
scenes (``players`` a side, seeded), each held for ``segment`` seconds while
its robots sway a little every frame, so the best pass changes over time.

A few hundred distinct packets are built from scenes once; every other one is
a copy with its frame number and capture times rewritten, so a 10-minute,
11 v 11, 60 Hz, 4-camera log (144,000 vision packets) takes seconds to write.
Everything is deterministic given the seed. Needs the ``ssl`` extra.

Example:
    >>> import os, tempfile
    >>> from fuzzypass.world.sources.ssl_log import LogReader
    >>> with tempfile.TemporaryDirectory() as d:
    ...     info = write_game_log(os.path.join(d, "g.log"), 2.0, players=3, cameras=2, hz=10)
    ...     kinds = [r.kind for r in LogReader(os.path.join(d, "g.log"))]
    >>> info["vision"], kinds.count(4) == 2 * 20 + 1
    (40, True)
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from fuzzypass.util import generator
from fuzzypass.world.fields import FIELD_PRESETS
from fuzzypass.world.sampling import random_scenario
from fuzzypass.world.scenario import Scenario
from fuzzypass.world.sources.ssl_log import MSG_REFEREE, MSG_VISION_2014, LogWriter
from fuzzypass.world.sources.ssl_schema import WrapperPacket
from fuzzypass.world.sources.ssl_synthetic import geometry_packet, referee_packet, vision_packets

__all__ = ["T0", "write_game_log"]

T0 = 1_700_000_000.0
"""The game's first capture time, Unix s."""

_VARIANTS = 12  # distinct poses per scene (the sway cycles through them)


def _sway(scene: Scenario, k: int, amplitude: float) -> Scenario:
    """The scene with every robot moved on a small circle (phase ``k`` of :data:`_VARIANTS`)."""
    a = 2.0 * np.pi * k / _VARIANTS
    hl, hw = scene.field.half_length - 0.1, scene.field.half_width - 0.1
    n_team, n_opp = scene.team_ids.shape[0], scene.opponent_ids.shape[0]
    phase_t = np.arange(n_team) * 0.7 + a
    phase_o = np.arange(n_opp) * 1.3 + a
    team = scene.team_xy + amplitude * np.stack([np.cos(phase_t), np.sin(phase_t)], 1)
    opp = scene.opponent_xy + amplitude * np.stack([np.cos(phase_o), np.sin(phase_o)], 1)
    clip = np.array([hl, hw])
    return dataclasses.replace(
        scene, team_xy=np.clip(team, -clip, clip), opponent_xy=np.clip(opp, -clip, clip)
    )


def write_game_log(
    path: str,
    seconds: float,
    *,
    players: int = 11,
    cameras: int = 4,
    hz: float = 60.0,
    preset: str = "ssl-a",
    seed: int = 0,
    scenes: int = 6,
    segment: float = 5.0,
    our_color: str = "yellow",
) -> dict[str, Any]:
    """Write a synthetic game of ``seconds`` to ``path`` (``.gz``: compressed); what was written.

    Args:
        path: The log file.
        seconds: The game's length.
        players: Robots a side (ids 1..players).
        cameras: 1, 2 or 4.
        hz: Vision frames per second.
        preset: The field preset.
        seed: The scenes' seed.
        scenes: Distinct scenes played in turn.
        segment: Seconds each scene is held.
        our_color: The colour the scenes' team plays in.

    Returns:
        ``{"vision": packets, "referee": packets, "geometry": packets, "frames": frames, "seconds"}``.
    """
    if seconds <= 0 or hz <= 0 or scenes < 1 or segment <= 0:
        raise ValueError("seconds, hz, scenes and segment must be positive")
    rng = generator(seed)
    field = FIELD_PRESETS[preset].field
    base = [random_scenario(rng, preset, players) for _ in range(scenes)]
    templates: list[list[list[Any]]] = []  # [scene][variant][camera] -> parsed WrapperPacket
    for scene in base:
        rows = []
        for k in range(_VARIANTS):
            packets = vision_packets(_sway(scene, k, 0.08), cameras=cameras, our_color=our_color)  # type: ignore[arg-type]
            rows.append([WrapperPacket.FromString(p) for p in packets])
        templates.append(rows)
    frames = int(seconds * hz)
    counts = {"vision": 0, "referee": 0, "geometry": 0}
    geometry = geometry_packet(field)
    with LogWriter(path) as w:
        next_ref = next_geo = 0.0
        counter, command = 0, "NORMAL_START"
        for i in range(frames):
            t = i / hz
            while next_geo <= t:
                w.write(int((T0 + next_geo) * 1e9), MSG_VISION_2014, geometry)
                counts["geometry"] += 1
                next_geo += 3.0
            while next_ref <= t:
                stopped = 30.0 <= next_ref % 40.0 < 34.0
                want = "STOP" if stopped else ("FORCE_START" if next_ref >= 34.0 else "NORMAL_START")
                if want != command:
                    command, counter = want, counter + 1
                stage = 1 if next_ref < seconds / 2 else 4
                ref = referee_packet(command, counter=counter, stage=stage, timestamp=T0 + next_ref)
                w.write(int((T0 + next_ref) * 1e9), MSG_REFEREE, ref)
                counts["referee"] += 1
                next_ref += 0.1
            row = templates[int(t // segment) % scenes][i % _VARIANTS]
            t_capture = T0 + t
            for cam, msg in enumerate(row):
                det = msg.detection
                det.frame_number, det.t_capture, det.t_sent = i, t_capture, t_capture + 0.004
                w.write(int((t_capture + 0.005 + cam * 1e-4) * 1e9), MSG_VISION_2014, msg.SerializeToString())
                counts["vision"] += 1
    return counts | {"frames": frames, "seconds": seconds}

"""Recorded games for the page: an index of a log, the world at any time, the grade strip and the moments.

:class:`GameLog` opens a league log (``.log``, or ``.log.gz`` by its magic bytes:
decompressed once to a temporary file, deleted on :meth:`GameLog.close`) and indexes it
in one sequential pass: numpy arrays of the time, payload offset, size and type of
every vision, tracker and referee record, which vision records carry geometry, and the
referee's timeline (stages and commands). The file is never held in memory: records are
read by offset (``os.pread``).

:meth:`GameLog.state_at` rebuilds the world at a time ``t`` (seconds from the first
record) from a fresh :class:`~fuzzypass.decisions.Decider`: the last geometry and the
last referee record before a short window, then the records of the last :data:`WARMUP`
seconds up to the newest frame at ``t``; its decision is the one ``fuzzypass replay``
writes for that frame (the same world model, the same planner). Deterministic, and
cheap: a seek reads and decodes about a quarter of a second of the log.

:meth:`GameLog.strip` runs the log once from the start (as ``replay`` does) and takes
the decision at a few sample times per second: the best grade and the possessor;
:func:`moments` picks the best local maxima of it, at least a few seconds apart.
:func:`frame_json` is the frame JSON the page draws, shared with the live feed
(:mod:`fuzzypass.web.live_feed`).

With a measured decider (``DeciderSpec(physics="measured")``) a seek plans with the
estimate ``replay --physics measured`` used at that frame: :class:`PhysicsTimeline`, one
pass over the log in the background (:meth:`GameLog.start_physics`).

The modules: :mod:`.index` (the log on disk and its index), :mod:`.log` (``GameLog``:
seeks and the strip), :mod:`.strip` (the strip's pass, in the background),
:mod:`.physics_timeline` (the measured physics at every frame), :mod:`.samples`
(``Sample``, moments, possession), :mod:`.frames` (the page's frame JSON), :mod:`.spec`
(``DeciderSpec``: deciders as data).

Needs the ``ssl`` extra (the decoder) for :meth:`GameLog.state_at` and
:meth:`GameLog.strip`; the index itself decodes only referee records.
"""

from __future__ import annotations

from fuzzypass.games.frames import dumps, frame_json
from fuzzypass.games.index import LogFile, LogIndex
from fuzzypass.games.log import WARMUP, GameLog
from fuzzypass.games.physics_timeline import PhysicsTimeline
from fuzzypass.games.samples import Sample, moments, possession, sample_of
from fuzzypass.games.spec import DeciderFactory, DeciderSpec

__all__ = [
    "WARMUP",
    "DeciderFactory",
    "DeciderSpec",
    "GameLog",
    "LogFile",
    "LogIndex",
    "PhysicsTimeline",
    "Sample",
    "dumps",
    "frame_json",
    "moments",
    "possession",
    "sample_of",
]

"""The grade strip's samples and what is read from them: the best moments and the spans of possession.

A :class:`Sample` is the decision at one sample time of a log (:func:`sample_of` makes
one from a decision line); :func:`moments` picks the best passing chances (local maxima
of the grade, a few seconds apart) and :func:`possession` the spans where a side had the
ball. The page's strip, ``replay --moments`` and the tournament summary of
:mod:`fuzzypass.replay_many` all read them. A decider that plans shots or chips names its
best action's kind on every plan (``"action"``: ``"pass"``, ``"shot"``, ``"chip"``); a sample
keeps it and a moment, and the strip's JSON sample, say it, so the one log's moments, the
page's and the summary's name it alike. Without shots or chips there is no ``"action"``.

Example:
    >>> line = {"possessor": 4, "reason": None, "plan": {"best": {"grade": 17.5, "receiver": 2,
    ...         "pass_point": [1.0, 0.5]}}}
    >>> sample_of(2.25, line)
    Sample(t=2.25, grade=17.5, possessor=4, receiver=2, pass_point=[1.0, 0.5], ours=True, action=None)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["MAX_SAMPLES", "Sample", "moments", "possession", "sample_of", "sample_times"]

#: The most sample times a strip has (every array sized by a log's duration is bounded by it).
MAX_SAMPLES = 1_000_000


@dataclass(frozen=True)
class Sample:
    """The decision at one sample time of the strip.

    Attributes:
        t: Seconds from the log's start.
        grade: The best pass's grade, or ``None`` (no plan).
        possessor: Our robot with the ball, or ``None``.
        receiver: The best pass's receiver, or ``None``.
        pass_point: The best pass's point ``[x, y]`` (our frame), or ``None``.
        ours: ``True`` when we have the ball, ``False`` when an opponent has it, ``None`` otherwise.
        action: The best action's kind (``"pass"``, ``"shot"``, ``"chip"``) when the plan names
            it (a decider with shots or chips), else ``None``.
        peers: The rival policies' choices in the same scene
            (:func:`fuzzypass.peers.choices.peer_choices`), where they were asked for.
    """

    t: float
    grade: float | None
    possessor: int | None
    receiver: int | None = None
    pass_point: list[float] | None = None
    ours: bool | None = None
    action: str | None = None
    peers: dict[str, Any] | None = field(default=None, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """The strip's JSON sample: ``{"t", "grade", "possessor"}`` (and ``"action"`` where named)."""
        out: dict[str, Any] = {"t": self.t, "grade": self.grade, "possessor": self.possessor}
        if self.action is not None:
            out["action"] = self.action
        return out


def sample_times(duration: float, samples_per_second: float) -> NDArray[np.float64]:
    """The strip's sample times, s: ``k / samples_per_second`` to ``duration``, at most :data:`MAX_SAMPLES`.

    A log of more than ``MAX_SAMPLES / samples_per_second`` s (a clock that stepped by years,
    say) has its samples over that much of its start only.

    Example:
        >>> sample_times(1.0, 4.0).tolist(), sample_times(1.7e9, 4.0).size == MAX_SAMPLES
        ([0.0, 0.25, 0.5, 0.75, 1.0], True)
    """
    count = min(math.floor(max(duration, 0.0) * samples_per_second + 1e-9) + 1, MAX_SAMPLES)
    out: NDArray[np.float64] = np.arange(count) / samples_per_second
    return out


def sample_of(t: float, line: dict[str, Any]) -> Sample:
    """The sample at ``t`` s of a decision line (:mod:`fuzzypass.decisions`): its best action and possessor.

    Example:
        >>> sample_of(1.0, {"plan": None, "possessor": None, "reason": "opponent has the ball (blue 3)"})
        Sample(t=1.0, grade=None, possessor=None, receiver=None, pass_point=None, ours=False, action=None)
        >>> shot = {"action": "shot", "receiver": None, "grade": 19.0, "pass_point": [6.0, 0.1]}
        >>> sample_of(2.0, {"possessor": 4, "plan": {"best": shot}}).action
        'shot'
    """
    plan = line.get("plan")
    best = plan.get("best") if isinstance(plan, dict) else None
    reason = line.get("reason") or ""
    ours = True if line.get("possessor") is not None else (False if reason.startswith("opponent") else None)
    if not isinstance(best, dict):
        return Sample(round(t, 6), None, line.get("possessor"), ours=ours)
    grade, kind = best.get("grade"), best.get("action")
    return Sample(
        round(t, 6),
        None if grade is None else float(grade),
        line.get("possessor"),
        best.get("receiver"),
        [float(v) for v in best["pass_point"]] if best.get("pass_point") is not None else None,
        ours,
        None if kind is None else str(kind),
    )


def moments(samples: Sequence[Sample], n: int, min_gap: float = 3.0) -> list[dict[str, Any]]:
    """The ``n`` best passing chances: local maxima of the strip's grade, at least ``min_gap`` s apart.

    Args:
        samples: The strip (ascending times).
        n: How many (at most).
        min_gap: Seconds between two moments, at least.

    Returns:
        ``[{"t", "possessor", "receiver", "grade", "pass_point"}]``, best first (ties: earlier first),
        with ``"peers"`` too where the samples carry the rivals' choices, and last ``"action"``
        (the best action's kind, a shot's receiver ``None``) where they name it.

    Example:
        >>> grades = [(0.0, 1.0), (1.0, 5.0), (2.0, 4.0), (3.0, 4.5), (8.0, 1.0), (9.0, 3.0), (10.0, 2.0)]
        >>> s = [Sample(t, g, 1, 2) for t, g in grades]
        >>> [(m["t"], m["grade"]) for m in moments(s, 5, min_gap=3.0)]
        [(1.0, 5.0), (9.0, 3.0)]
        >>> moments([Sample(0.0, 19.0, 1, None, [6.0, 0.0], True, "shot")], 1)[0]["action"]
        'shot'

    """
    grades = np.array([np.nan if s.grade is None else s.grade for s in samples], dtype=np.float64)
    if grades.size == 0 or n <= 0:
        return []
    padded = np.concatenate([[-np.inf], np.where(np.isnan(grades), -np.inf, grades), [-np.inf]])
    peak = ~np.isnan(grades) & (padded[1:-1] >= padded[:-2]) & (padded[1:-1] >= padded[2:])
    idx = np.flatnonzero(peak)
    order = idx[np.lexsort((idx, -grades[idx]))]
    times = np.array([s.t for s in samples])
    chosen: list[int] = []
    for i in order.tolist():
        if all(abs(times[i] - times[j]) >= min_gap for j in chosen):
            chosen.append(i)
            if len(chosen) >= n:
                break
    found = []
    for i in chosen:
        m: dict[str, Any] = {
            "t": samples[i].t,
            "possessor": samples[i].possessor,
            "receiver": samples[i].receiver,
            "grade": samples[i].grade,
            "pass_point": samples[i].pass_point,
        }
        if samples[i].peers is not None:
            m["peers"] = samples[i].peers
        if samples[i].action is not None:
            m["action"] = samples[i].action
        found.append(m)
    return found


def possession(samples: Sequence[Sample], duration: float) -> list[dict[str, Any]]:
    """Spans where a side had the ball: ``[{"t0", "t1", "ours"}]`` from the strip's samples.

    Example:
        >>> s = [Sample(0.0, None, 1, ours=True), Sample(1.0, None, None, ours=False)]
        >>> s.append(Sample(2.0, None, None))
        >>> possession(s, 3.0)
        [{'t0': 0.0, 't1': 1.0, 'ours': True}, {'t0': 1.0, 't1': 2.0, 'ours': False}]
    """
    spans: list[dict[str, Any]] = []
    for i, s in enumerate(samples):
        end = samples[i + 1].t if i + 1 < len(samples) else duration
        if s.ours is None:
            continue
        if spans and spans[-1]["ours"] == s.ours and spans[-1]["t1"] == s.t:
            spans[-1]["t1"] = end
        else:
            spans.append({"t0": s.t, "t1": end, "ours": s.ours})
    return spans

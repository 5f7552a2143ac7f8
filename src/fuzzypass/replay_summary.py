"""The figures of a tournament replay: one part's tallies, line by line, and the summary across logs.

:class:`PartResult` is what one task of :mod:`fuzzypass.replay_many` found in its part
of a log; :func:`count_line` adds one decision line to it (decisions, plans, possession
by team, passing chances, the grades for the histogram). :func:`summarize` adds the
parts up per log and team, then across logs, with the best moments across all logs and
planned teams; :func:`write_summary` writes it. The summary's fields are described in
the module docstring of :mod:`fuzzypass.replay_many`.

Example:
    >>> r = PartResult("g.log", 0, possession={"yellow": 0, "blue": 0})
    >>> grades = []
    >>> line = {"possessor": 3, "plan": {"best": {"grade": 18.5}}}
    >>> count_line(line, r, "yellow", "blue", grades, chance_grade=CHANCE_GRADE)
    >>> r.decisions, r.plans, r.possession, r.chances, grades
    (1, 1, {'yellow': 1, 'blue': 0}, 1, [18.5])
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzypass.games import Sample, moments
from fuzzypass.util import atomic_write

__all__ = [
    "CHANCE_GRADE",
    "GRADE_BINS",
    "PartResult",
    "count_line",
    "grade_histogram",
    "summarize",
    "write_summary",
]

#: The best grade from which a decision counts as a passing chance (the shipped systems grade 0 to 20).
CHANCE_GRADE = 18.0

#: Edges of the grade histogram: 20 bins of 1 from 0 to 20 (the last one closed).
GRADE_BINS = tuple(float(v) for v in range(21))

_COLOURS = ("yellow", "blue")


@dataclass
class PartResult:
    """What one task found (added up per log by :func:`summarize`).

    Attributes:
        path: The log.
        index: The part's number in its log.
        duration: The log's duration, s.
        frames: Frame packets in the part.
        decisions: Decision lines written.
        plans: Those with a plan.
        possession: Decisions in which each team had the ball, by colour.
        chances: Decisions whose best grade is a passing chance.
        histogram: Counts of the best grades in :data:`GRADE_BINS`.
        samples: The grade samples the moments are picked from.
        notes: What went wrong or was cut short.
        physics: The last decision line's ``physics`` object (``--physics measured``: what was
            measured by the end of the part), else ``None``.
        actions: The best action's kind (``"pass"``, ``"shot"``, ``"chip"``) by sample time, for
            the samples whose plan names it (a decider with shots or chips); a moment at such
            a time carries it as ``"action"``.
    """

    path: str
    index: int
    duration: float = 0.0
    frames: int = 0
    decisions: int = 0
    plans: int = 0
    possession: dict[str, int] = field(default_factory=dict)
    chances: int = 0
    histogram: list[int] = field(default_factory=lambda: [0] * (len(GRADE_BINS) - 1))
    samples: list[Sample] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    physics: dict[str, Any] | None = None
    actions: dict[float, str] = field(default_factory=dict)


def count_line(
    line: dict[str, Any], result: PartResult, us: str, them: str, grades: list[float], *, chance_grade: float
) -> None:
    """Add one decision line to a part's figures (its best grade, if any, to ``grades``)."""
    result.decisions += 1
    if isinstance(line.get("physics"), dict):
        result.physics = line["physics"]
    if line.get("possessor") is not None:
        result.possession[us] += 1
    elif str(line.get("reason") or "").startswith("opponent has the ball"):
        result.possession[them] += 1
    plan = line.get("plan")
    if not isinstance(plan, dict):
        return
    result.plans += 1
    best = plan.get("best")
    grade = best.get("grade") if isinstance(best, dict) else None
    if grade is not None and math.isfinite(float(grade)):
        grades.append(float(grade))
        result.chances += float(grade) >= chance_grade


def grade_histogram(grades: Sequence[float]) -> list[int]:
    """Counts of ``grades`` in :data:`GRADE_BINS`, grades outside in the end bins.

    Example:
        >>> h = grade_histogram([-1.0, 0.5, 19.5, 20.0, 25.0])
        >>> h[0], h[-1], sum(h)
        (2, 3, 5)
    """
    g = np.clip(np.asarray(grades), GRADE_BINS[0], GRADE_BINS[-1])
    counts: list[int] = np.histogram(g, bins=np.asarray(GRADE_BINS))[0].tolist()
    return counts


def _team_entry(results: Sequence[PartResult], team: str, out: str) -> dict[str, Any]:
    """One planned team's figures in one log."""
    return {
        "decisions_file": out,
        "decisions": sum(r.decisions for r in results),
        "plans": sum(r.plans for r in results),
        "in_possession": sum(r.possession.get(team, 0) for r in results),
        "passing_chances": sum(r.chances for r in results),
        "grade_histogram": np.sum([r.histogram for r in results], axis=0, dtype=np.int64).tolist(),
    } | _measured(results)


def _measured(results: Sequence[PartResult]) -> dict[str, Any]:
    """``{"physics": ...}``: what was measured by the end of the log (the last part that says), or ``{}``."""
    said = [r.physics for r in results if r.physics is not None]
    return {"physics": said[-1]} if said else {}


def _log_entry(
    path: str,
    i: int,
    planned: Sequence[str],
    outs: dict[str, list[str]],
    results: dict[tuple[str, int], list[PartResult]],
) -> dict[str, Any]:
    """One log's entry: its file, duration, frames, notes and each team's figures (moments aside)."""
    first = results[(planned[0], i)]
    teams: dict[str, dict[str, Any]] = {}
    for team in _COLOURS:
        if team in planned:
            teams[team] = _team_entry(results[(team, i)], team, outs[team][i])
        else:  # not planned for: its possession as the planned team saw it
            teams[team] = {
                "in_possession": sum(r.possession.get(team, 0) for r in first),
                "passing_chances": None,
            }
    return {
        "file": path,
        "duration": max(r.duration for r in first),
        "frames": sum(r.frames for r in first),
        "teams": teams,
        "notes": [n for r in first for n in r.notes],
    }


def _totals(logs: Sequence[dict[str, Any]], planned: Sequence[str]) -> dict[str, dict[str, Any]]:
    """Each team's figures added up across the logs."""
    totals: dict[str, dict[str, Any]] = {}
    for team in _COLOURS:
        entries = [e["teams"][team] for e in logs]
        if team in planned:
            totals[team] = {
                key: sum(e[key] for e in entries)
                for key in ("decisions", "plans", "in_possession", "passing_chances")
            }
            totals[team]["grade_histogram"] = np.sum(
                [e["grade_histogram"] for e in entries], axis=0, dtype=np.int64
            ).tolist()
        else:
            totals[team] = {
                "in_possession": sum(e["in_possession"] for e in entries),
                "passing_chances": None,
            }
    return totals


def summarize(
    paths: Sequence[str],
    outs: dict[str, list[str]],
    results: dict[tuple[str, int], list[PartResult]],
    planned: Sequence[str],
    *,
    n_moments: int | None = None,
    min_gap: float = 3.0,
    chance_grade: float = CHANCE_GRADE,
) -> dict[str, Any]:
    """The tournament summary (JSON-ready; its fields in :mod:`fuzzypass.replay_many`).

    Args:
        paths: The logs, as given.
        outs: Each planned team's decision files, one per log.
        results: The parts' results by ``(team, log number)``, in part order.
        planned: The teams planned for.
        n_moments: How many best moments per log and across logs (``None``: none).
        min_gap: Seconds between two moments of a log.
        chance_grade: The best grade from which a decision is a passing chance.
    """
    logs: list[dict[str, Any]] = []
    best: list[tuple[float, int, int, float, dict[str, Any]]] = []
    for i, path in enumerate(paths):
        entry = _log_entry(path, i, planned, outs, results)
        if n_moments is not None:
            for k, team in enumerate(planned):
                samples = [s for r in results[(team, i)] for s in r.samples]
                actions = {t: a for r in results[(team, i)] for t, a in r.actions.items()}
                found = [_with_action(m, actions) for m in moments(samples, n_moments, min_gap)]
                entry["teams"][team]["moments"] = found
                best += [(-float(m["grade"]), i, k, float(m["t"]), {"team": team, **m}) for m in found]
        logs.append(entry)
    summary: dict[str, Any] = {
        "teams": list(planned),
        "chance_grade": chance_grade,
        "grade_bins": list(GRADE_BINS),
        "logs": logs,
        "totals": {
            "logs": len(logs),
            "duration": round(sum(e["duration"] for e in logs), 9),
            "frames": sum(e["frames"] for e in logs),
            "teams": _totals(logs, planned),
            "logs_with_notes": sum(bool(e["notes"]) for e in logs),
        },
    }
    if n_moments is not None:
        best.sort(key=lambda b: b[:4])
        summary["moments"] = [{"file": paths[i], **m} for _, i, _, _, m in best[:n_moments]]
    return summary


def _with_action(moment: dict[str, Any], actions: dict[float, str]) -> dict[str, Any]:
    """A moment with its best action's kind (``"action"``) when its sample's plan named one.

    Example:
        >>> _with_action({"t": 1.5, "receiver": None}, {1.5: "shot"})
        {'t': 1.5, 'receiver': None, 'action': 'shot'}
        >>> _with_action({"t": 2.0}, {1.5: "shot"})
        {'t': 2.0}
    """
    kind = actions.get(moment["t"])
    return moment if kind is None else {**moment, "action": kind}


def write_summary(path: str, summary: dict[str, Any]) -> None:
    """Write the summary as JSON, atomically."""
    atomic_write(path, json.dumps(summary, indent=1, allow_nan=False) + "\n")

"""What an evaluation counts: each policy's outcomes, progress and gain, and the grade calibration.

A run is played chunk by chunk (:mod:`fuzzypass.chunks`). A :class:`Tally` keeps, for one policy,
the share of each scene's kicks that ended in each of the six outcomes and the sums of progress and
gain, and turns them into :class:`PolicyStats` (95% intervals over scenes); a
:class:`CalibrationTally` bins the grade of every candidate pass against its completion rate.
Evaluation and tuning both count with these, so a tuning run's gain is the number an evaluation of
the same system reports. Only a legal completion is completed: a pass a standing teammate blocked
and one received in a defense area (:mod:`fuzzypass.judge_rules`) fail, with the turnover penalty.

Example:
    >>> t = Tally()
    >>> t.add(np.array([[0, 0, 1], [2, 4, 5]], dtype=np.int8), np.ones((2, 3)), penalty=3.0)
    >>> s = t.stats()
    >>> round(s.completion_rate, 4), round(s.out_rate, 4), round(s.expected_gain, 4), s.passes
    (0.3333, 0.1667, -1.6667, 6)
    >>> round(s.blocked_rate, 4), round(s.illegal_rate, 4)  # a blocked and an illegal pass: failed
    (0.1667, 0.1667)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzypass.judge_rules import BLOCKED, COMPLETED, GOAL, ILLEGAL, INTERCEPTED, OUT, STOPPED
from fuzzypass.util import FloatArray, finite_or_none

__all__ = ["CALIBRATION_BINS", "CalibrationBin", "CalibrationTally", "PolicyStats", "Tally"]

#: Number of equal grade bins of the calibration table, over the system's grade range.
CALIBRATION_BINS = 10


@dataclass(frozen=True)
class PolicyStats:
    """One policy's results.

    The rates (with ``stopped_rate`` under realistic physics) sum to 1; with shots, they and
    ``goals / passes`` do (a goal is none of the six outcomes of a pass).

    Attributes:
        completion_rate: Share of kicks completed (legally: the receiver's touch outside the
            defense areas).
        interception_rate: Share intercepted.
        out_rate: Share that went out.
        ci95: 95% interval of the completion rate (over scenes).
        ci95_interception: 95% interval of the interception rate.
        ci95_out: 95% interval of the out rate.
        mean_progress: Mean forward progress of completed passes (m): goal
            distance of the ball holder minus that of the receive point.
        expected_gain: Mean over all kicks of progress when completed, minus
            the turnover penalty otherwise (m).
        passes: Number of kicks.
        stopped_rate: Share that stopped on the field untouched (``None`` under
            the paper's physics, where the ball never stops).
        ci95_stopped: 95% interval of the stopped rate (``None`` likewise).
        blocked_rate: Share a standing teammate stopped before anyone touched it.
        illegal_rate: Share the receiver touched in a defense area (grown by a robot radius).
        ci95_blocked: 95% interval of the blocked rate.
        ci95_illegal: 95% interval of the illegal rate.
        ci95_gain: 95% interval of the expected gain (over scenes, m).
        shots: Kicks that were shots (``None``: the run had no shots; then none of the four
            shot fields is in the JSON).
        goals: Shots that scored.
        shot_share: ``shots / passes``, the share of decisions that were shots.
        goal_rate: ``goals / shots`` (NaN: no shot).
        chips: Kicks that were chips (``None``: the run had no chips; then none of the three
            chip fields is in the JSON).
        chip_share: ``chips / passes``, the share of decisions that were chips.
        chip_completion_rate: Completed chips per chip (NaN: no chip).
    """

    completion_rate: float
    interception_rate: float
    out_rate: float
    ci95: tuple[float, float]
    ci95_interception: tuple[float, float]
    ci95_out: tuple[float, float]
    mean_progress: float
    expected_gain: float
    passes: int
    stopped_rate: float | None = None
    ci95_stopped: tuple[float, float] | None = None
    blocked_rate: float = 0.0
    illegal_rate: float = 0.0
    ci95_blocked: tuple[float, float] = (0.0, 0.0)
    ci95_illegal: tuple[float, float] = (0.0, 0.0)
    ci95_gain: tuple[float, float] = (math.nan, math.nan)
    shots: int | None = None
    goals: int | None = None
    shot_share: float | None = None
    goal_rate: float | None = None
    chips: int | None = None
    chip_share: float | None = None
    chip_completion_rate: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON object of ``fuzzypass evaluate --json`` (NaN, e.g. no completed pass, is ``null``).

        The rates first (completed, intercepted, out, blocked, illegal), then their intervals in
        that order, progress, gain and its interval, and passes; ``stopped_rate`` and
        ``ci95_stopped`` last, when they are not ``None``; with shots, ``shots``, ``goals``,
        ``shot_share`` and ``goal_rate`` after ``passes``; with chips, ``chips``, ``chip_share``
        and ``chip_completion_rate`` after those.
        """
        stopped: dict[str, Any] = {}
        if self.stopped_rate is not None and self.ci95_stopped is not None:
            stopped = {
                "stopped_rate": finite_or_none(self.stopped_rate),
                "ci95_stopped": [finite_or_none(v) for v in self.ci95_stopped],
            }
        shot: dict[str, Any] = {}
        if self.shots is not None:
            shot = {
                "shots": self.shots,
                "goals": self.goals,
                "shot_share": finite_or_none(math.nan if self.shot_share is None else self.shot_share),
                "goal_rate": finite_or_none(math.nan if self.goal_rate is None else self.goal_rate),
            }
        if self.chips is not None:
            shot |= {
                "chips": self.chips,
                "chip_share": finite_or_none(math.nan if self.chip_share is None else self.chip_share),
                "chip_completion_rate": finite_or_none(
                    math.nan if self.chip_completion_rate is None else self.chip_completion_rate
                ),
            }
        return {
            "completion_rate": finite_or_none(self.completion_rate),
            "interception_rate": finite_or_none(self.interception_rate),
            "out_rate": finite_or_none(self.out_rate),
            "blocked_rate": finite_or_none(self.blocked_rate),
            "illegal_rate": finite_or_none(self.illegal_rate),
            "ci95": [finite_or_none(v) for v in self.ci95],
            "ci95_interception": [finite_or_none(v) for v in self.ci95_interception],
            "ci95_out": [finite_or_none(v) for v in self.ci95_out],
            "ci95_blocked": [finite_or_none(v) for v in self.ci95_blocked],
            "ci95_illegal": [finite_or_none(v) for v in self.ci95_illegal],
            "mean_progress": finite_or_none(self.mean_progress),
            "expected_gain": finite_or_none(self.expected_gain),
            "ci95_gain": [finite_or_none(v) for v in self.ci95_gain],
            "passes": self.passes,
            **shot,
            **stopped,
        }


@dataclass(frozen=True)
class CalibrationBin:
    """Candidate passes with grades in ``[low, high)`` (the last bin includes the top grade)."""

    low: float
    high: float
    count: int
    mean_grade: float
    completion: float

    def to_dict(self) -> dict[str, Any]:
        """JSON object."""
        return {
            "grade_low": self.low,
            "grade_high": self.high,
            "count": self.count,
            "mean_grade": self.mean_grade if self.count else None,
            "completion": self.completion if self.count else None,
        }


class Tally:
    """One policy's per-scene outcome shares and its progress and gain sums, over the chunks of a run.

    Args:
        stops: The ball can stop (realistic physics): the stats carry the stopped rate.
        shots: The policy may shoot: the stats carry the shots, goals and their shares.
        chips: The policy may chip: the stats carry the chips, their share and completion.
    """

    def __init__(self, stops: bool = False, shots: bool = False, chips: bool = False) -> None:
        self.stops = stops
        self.shots = shots
        self.chips = chips
        self.chip_kicks = 0
        self.chips_completed = 0
        self.shot_kicks = 0
        self.goals = 0
        self.rates: list[FloatArray] = []  # per chunk, (S, 6) each scene's shares of the six outcomes
        self.gains: list[FloatArray] = []  # per chunk, (S,) each scene's mean gain
        self.progress_sum = 0.0
        self.completed = 0
        self.gain_sum = 0.0
        self.kicks = 0

    def add(
        self,
        outcome: NDArray[np.int8],
        progress: FloatArray,
        penalty: float,
        shots: NDArray[np.bool_] | None = None,
        chips: NDArray[np.bool_] | None = None,
    ) -> None:
        """Count a chunk: ``outcome`` (S, K) codes and ``progress`` (S, K) m of each kick.

        A completed kick gains its progress, and so does a goal (its progress is what a goal is
        worth); any other (blocked and illegal too, a missed shot too) loses ``penalty`` (m).
        ``shots`` (S,): the scenes whose kicks were shots; ``chips`` (S,): those that were chips.
        """
        done = outcome == COMPLETED
        scored = outcome == GOAL
        if shots is not None:
            self.shot_kicks += int(shots.sum()) * outcome.shape[1]
            self.goals += int(scored.sum())
        if chips is not None:
            self.chip_kicks += int(chips.sum()) * outcome.shape[1]
            self.chips_completed += int(done[chips].sum())
        codes = (COMPLETED, INTERCEPTED, OUT, STOPPED, BLOCKED, ILLEGAL)  # the columns of ``rates``
        self.rates.append(np.stack([(outcome == code).mean(1) for code in codes], axis=1))
        self.progress_sum += float(progress[done].sum())
        self.completed += int(done.sum())
        gained = np.where(done | scored, progress, -penalty)
        self.gains.append(gained.mean(1))
        self.gain_sum += float(gained.sum())
        self.kicks += outcome.size

    def stats(self) -> PolicyStats:
        """The :class:`PolicyStats` of what was counted (NaN where nothing was: no scene, no completion)."""
        rates = np.concatenate(self.rates) if self.rates else np.zeros((0, 6))
        n = rates.shape[0]
        mean = rates.mean(axis=0) if n else np.full(6, math.nan)
        half = 1.96 * rates.std(axis=0, ddof=1) / math.sqrt(n) if n > 1 else np.full(6, math.nan)
        ci = [(max(0.0, float(m - h)), min(1.0, float(m + h))) for m, h in zip(mean, half, strict=True)]
        gains = np.concatenate(self.gains) if self.gains else np.zeros(0)
        g_half = 1.96 * float(gains.std(ddof=1)) / math.sqrt(n) if n > 1 else math.nan
        return PolicyStats(
            completion_rate=float(mean[0]),
            interception_rate=float(mean[1]),
            out_rate=float(mean[2]),
            ci95=ci[0],
            ci95_interception=ci[1],
            ci95_out=ci[2],
            mean_progress=self.progress_sum / self.completed if self.completed else math.nan,
            expected_gain=self.gain_sum / self.kicks if self.kicks else math.nan,
            passes=self.kicks,
            stopped_rate=float(mean[3]) if self.stops else None,
            ci95_stopped=ci[3] if self.stops else None,
            blocked_rate=float(mean[4]),
            illegal_rate=float(mean[5]),
            ci95_blocked=ci[4],
            ci95_illegal=ci[5],
            ci95_gain=(self.gain_sum / self.kicks - g_half, self.gain_sum / self.kicks + g_half)
            if self.kicks
            else (math.nan, math.nan),
            **self._shot_stats(),
        )

    def _shot_stats(self) -> dict[str, Any]:
        """The shot and chip fields of :class:`PolicyStats` (none without shots and chips)."""
        chip: dict[str, Any] = {}
        if self.chips:
            chip = {
                "chips": self.chip_kicks,
                "chip_share": self.chip_kicks / self.kicks if self.kicks else math.nan,
                "chip_completion_rate": self.chips_completed / self.chip_kicks
                if self.chip_kicks
                else math.nan,
            }
        if not self.shots:
            return chip
        return chip | {
            "shots": self.shot_kicks,
            "goals": self.goals,
            "shot_share": self.shot_kicks / self.kicks if self.kicks else math.nan,
            "goal_rate": self.goals / self.shot_kicks if self.shot_kicks else math.nan,
        }


class CalibrationTally:
    """Candidate grades against their completion rates, in :data:`CALIBRATION_BINS` equal grade bins.

    Args:
        low: The system's lowest grade.
        high: Its highest grade.

    Example:
        >>> c = CalibrationTally(0.0, 20.0)
        >>> c.add(np.array([1.0, 19.0, 20.0]), np.array([0.2, 0.9, 1.0]))
        >>> [(b.count, round(b.completion, 2)) for b in c.bins() if b.count]
        [(1, 0.2), (2, 0.95)]
    """

    def __init__(self, low: float, high: float) -> None:
        self.edges = np.linspace(low, high, CALIBRATION_BINS + 1)
        self.count = np.zeros(CALIBRATION_BINS, dtype=np.int64)
        self.grade = np.zeros(CALIBRATION_BINS)
        self.done = np.zeros(CALIBRATION_BINS)

    def add(self, grades: FloatArray, completion: FloatArray) -> None:
        """Count candidates: ``grades`` (n,) and completion rates (n,); the top grade goes in the last bin."""
        n_bins = CALIBRATION_BINS
        which = np.clip(np.searchsorted(self.edges, grades, side="right") - 1, 0, n_bins - 1)
        self.count += np.bincount(which, minlength=n_bins)
        self.grade += np.bincount(which, weights=grades, minlength=n_bins)
        self.done += np.bincount(which, weights=completion, minlength=n_bins)

    def bins(self) -> tuple[CalibrationBin, ...]:
        """The bins, lowest grades first (NaN means where a bin is empty)."""
        return tuple(
            CalibrationBin(
                low=float(self.edges[i]),
                high=float(self.edges[i + 1]),
                count=int(self.count[i]),
                mean_grade=float(self.grade[i] / self.count[i]) if self.count[i] else math.nan,
                completion=float(self.done[i] / self.count[i]) if self.count[i] else math.nan,
            )
            for i in range(CALIBRATION_BINS)
        )

"""A choice that holds from frame to frame: the hysteresis over the planner's per-frame answers.

The planner answers each frame on its own, so two passes of nearly the same
grade can swap places every frame and a robot that followed the plan would
turn to and fro. :func:`hold_choice` is a small pure state machine over plans:
given the previous frame's :class:`Choice` (or ``None``) and this frame's plan
(the JSON dict of :meth:`fuzzypass.plans.Plan.to_dict`, as decision lines
carry it), it returns this frame's choice.

**The rule** (:class:`HoldRule`). The current action is kept, with this
frame's option for its receiver (its pass point and grade as planned now),
while it is still *feasible* and the best is not better by more than the
margin: the best takes over when ``best - low > (1 + margin) * (kept - low)``,
grades measured above the grade scale's low end (``low``, 0 on the shipped
0-20 scale, where it is simply 10% more grade by default, :data:`HOLD`). A
margin of 0 (or a rule of ``None``) turns the hold off: the choice is the
plan's best every frame.

**Feasible.** The kept receiver is still a teammate with a rated option in
this plan: a receiver the plan no longer names, or whose every candidate is
refused (a teammate on the line, a defense area: its grade is ``-inf``,
``null`` in JSON), is infeasible; and its grade is at least ``floor``. The
floor is the middle of the system's grade scale (10 on 0-20, see
:meth:`HoldRule.for_range`): a pass graded under the middle is rated more
bad than good (the line or the receiver is in danger), so it is not worth
holding when anything better is there. It is far below
:data:`fuzzypass.replay_summary.CHANCE_GRADE` (18), which marks the very best
moments, not the passes that are still playable. And the pass held must
still be there: when this frame's pass point for the receiver is more than
``jump`` (:data:`JUMP`, 0.5 m) from the one held and its grade fell by more
than the margin in that frame, the held point was refused or its line
blocked (a teammate stepped onto it, an opponent into it) and the planner
fell back to a worse point: the hold ends at once. (A point that jumps
between two spots of nearly the same grade, a near-tie of the receiver's own
candidates, is still the same pass; a held point that stays good drifts by
centimetres a frame, the receivers move well under a metre a second.) The choice says why
it replaced the one held (``switched``: ``"infeasible"`` or ``"better"``).

**Resets.** No plan (no possessor, the referee's stop or restart, no
teammate), or a plan of another possessor, starts again: the next plan's best
is the choice.

**Identity.** A choice is an action kind and a receiver (:attr:`Choice.key`),
the option's ``"action"`` (a ``"pass"`` when the plan has none): a plan with
shots holds the shot as ``("shot", None)``, another key, so holding it or
switching from it follows the same rule as a pass (a later kind, a chip, too).
A shot held is infeasible when this frame's plan has no shot.

Example:
    >>> plan = {"possessor": 1, "options": [
    ...     {"receiver": 2, "grade": 15.0, "pass_point": [1.0, 0.0]},
    ...     {"receiver": 3, "grade": 14.0, "pass_point": [0.0, 1.0]}]}
    >>> rule = HoldRule()
    >>> first = hold_choice(None, plan, rule)
    >>> first.receiver, first.kept
    (2, False)
    >>> swapped = {"possessor": 1, "options": plan["options"][::-1]}
    >>> swapped["options"][0]["grade"], swapped["options"][1]["grade"] = 15.5, 14.8
    >>> second = hold_choice(first, swapped, rule)  # 3 leads by less than 10%: 2 holds
    >>> second.receiver, second.kept, second.to_dict()["best_grade"]
    (2, True, 15.5)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any

__all__ = [
    "BETTER",
    "HOLD",
    "INFEASIBLE",
    "JUMP",
    "PASS",
    "SHOT",
    "Choice",
    "HoldRule",
    "hold_choice",
    "hold_choices",
]

#: The default margin: the best takes over when it is 10% better than the kept choice.
HOLD = 0.1
#: The action kind of a pass (every option of a plan without shots).
PASS = "pass"
#: The kind of a shot on goal (a plan with shots, ``"action": "shot"``): its receiver is ``None``.
SHOT = "shot"
#: Metres the held pass point may move in one frame; farther, the pass held is gone (refused, blocked).
JUMP = 0.5
#: Why a choice replaced the one held (:attr:`Choice.switched`): it was no longer feasible ...
INFEASIBLE = "infeasible"
#: ... or another was better by more than the margin.
BETTER = "better"


@dataclass(frozen=True)
class HoldRule:
    """The hysteresis' settings.

    Attributes:
        margin: How much better (a fraction of the kept grade above ``low``) the best must be
            to take over; 0 keeps nothing (the per-frame best).
        floor: The kept choice is infeasible under this grade.
        low: The low end of the grade scale (grades are measured above it).
        jump: The held pass is infeasible when this frame's pass point for its receiver is
            farther than this from the last one, m, and its grade fell by more than the margin
            (the pass held was refused or blocked, e.g. a teammate stepped onto its line).

    Example:
        >>> HoldRule.for_range((0.0, 20.0), 0.1)
        HoldRule(margin=0.1, floor=10.0, low=0.0, jump=0.5)
        >>> HoldRule(margin=-1.0)
        Traceback (most recent call last):
        ...
        ValueError: hold margin must be a finite number >= 0, got -1.0
    """

    margin: float = HOLD
    floor: float = 10.0
    low: float = 0.0
    jump: float = JUMP

    def __post_init__(self) -> None:
        if not (math.isfinite(self.margin) and self.margin >= 0.0):
            raise ValueError(f"hold margin must be a finite number >= 0, got {self.margin}")

    @classmethod
    def for_range(cls, grade_range: tuple[float, float], margin: float = HOLD) -> HoldRule:
        """The rule of a system's grade range: the floor at its middle, grades above its low end."""
        low, high = float(grade_range[0]), float(grade_range[1])
        return cls(margin=margin, floor=low + 0.5 * (high - low), low=low)


@dataclass(frozen=True)
class Choice:
    """This frame's action: what the robot does, held over frames.

    Attributes:
        possessor: The ball holder it was chosen for.
        receiver: The receiver's id (``None``: a shot).
        pass_point: Where the ball is played (this frame's plan for the receiver).
        grade: Its grade in this frame's plan (``None``: not rated).
        kept: Whether it was kept although the plan's best graded higher.
        best_receiver: When kept, the plan's best receiver.
        best_grade: When kept, the plan's best grade.
        kind: The action's kind (:data:`PASS`, or :data:`SHOT` in a plan with shots: a held shot
            and a pass compare by the same rule, identity ``("shot", None)``).
        switched: Why it replaced the choice held until this frame (:data:`INFEASIBLE`,
            :data:`BETTER`), ``None`` when it is held or there was none to replace.
    """

    possessor: int
    receiver: int | None
    pass_point: tuple[float, float]
    grade: float | None
    kept: bool = False
    best_receiver: int | None = None
    best_grade: float | None = None
    kind: str = PASS
    switched: str | None = None

    @property
    def key(self) -> tuple[str, int | None]:
        """The choice's identity: ``(kind, receiver)``."""
        return self.kind, self.receiver

    def to_dict(self) -> dict[str, Any]:
        """The decision line's ``"choice"`` object (``best_receiver`` and ``best_grade`` when kept)."""
        out: dict[str, Any] = {
            "kind": self.kind,
            "receiver": self.receiver,
            "pass_point": [self.pass_point[0], self.pass_point[1]],
            "grade": self.grade,
            "kept": self.kept,
            "switched": self.switched,
        }
        if self.kept:
            out["best_receiver"] = self.best_receiver
            out["best_grade"] = self.best_grade
        return out


def _grade(option: dict[str, Any]) -> float | None:
    g = option.get("grade")
    return None if g is None or not math.isfinite(g) else float(g)


def _key(option: dict[str, Any]) -> tuple[str, int | None]:
    """An option's identity: its ``action`` (a pass when the plan has none) and receiver."""
    kind = str(option.get("action", PASS))
    return kind, None if kind == SHOT or option["receiver"] is None else int(option["receiver"])


def _choice(possessor: int, option: dict[str, Any]) -> Choice:
    x, y = option["pass_point"]
    kind, receiver = _key(option)
    return Choice(possessor, receiver, (float(x), float(y)), _grade(option), kind=kind)


def _gone(previous: Choice, now: Choice, rule: HoldRule) -> bool:
    """Whether the pass held is gone: its point moved more than ``jump`` and it lost more than the margin."""
    if previous.grade is None or now.grade is None:
        return previous.grade is not None
    fell = now.grade - rule.low < (previous.grade - rule.low) / (1.0 + rule.margin)
    return fell and math.dist(now.pass_point, previous.pass_point) > rule.jump


def hold_choice(previous: Choice | None, plan: dict[str, Any] | None, rule: HoldRule | None) -> Choice | None:
    """This frame's choice from the previous one and this frame's plan JSON (``None``: no plan).

    Args:
        previous: The previous frame's choice (``None``: none, or the hold was reset).
        plan: This frame's plan (``possessor``, ``options`` best first), or ``None``.
        rule: The hysteresis (``None`` or a margin of 0: the plan's best).

    Returns:
        The choice (``None`` when there is no plan or it has no option).

    Example:
        >>> plan = {"possessor": 1, "options": [
        ...     {"receiver": 3, "grade": 16.0, "pass_point": [0.0, 1.0]},
        ...     {"receiver": 2, "grade": None, "pass_point": [1.0, 0.0]}]}
        >>> kept = Choice(1, 2, (1.0, 0.0), 15.0)
        >>> hold_choice(kept, plan, HoldRule()).receiver  # 2's line is blocked: switch at once
        3
    """
    if plan is None or not plan.get("options"):
        return None
    options = plan["options"]
    possessor = int(plan["possessor"])
    best = _choice(possessor, options[0])
    if rule is None or rule.margin == 0.0 or previous is None or previous.possessor != possessor:
        return best
    mine = next((o for o in options if _key(o) == previous.key), None)
    if mine is None:  # gone (a receiver the plan does not name, a shot a plan without shots has not)
        return dataclasses.replace(best, switched=INFEASIBLE)
    kept = _choice(possessor, mine)
    if kept.key == best.key:
        return best
    if kept.grade is None or kept.grade < rule.floor or _gone(previous, kept, rule):
        return dataclasses.replace(best, switched=INFEASIBLE)
    if best.grade is not None and best.grade - rule.low > (1.0 + rule.margin) * (kept.grade - rule.low):
        return dataclasses.replace(best, switched=BETTER)
    if best.grade is None or best.grade <= kept.grade:
        return kept
    return dataclasses.replace(kept, kept=True, best_receiver=best.receiver, best_grade=best.grade)


def hold_choices(
    plans: Iterable[dict[str, Any] | None], rule: HoldRule | None, previous: Choice | None = None
) -> Iterator[Choice | None]:
    """The choices over a sequence of plans (frame order), one per plan.

    Example:
        >>> a = {"possessor": 1, "options": [{"receiver": 2, "grade": 15.0, "pass_point": [1.0, 0.0]}]}
        >>> [c and c.receiver for c in hold_choices([a, None, a], HoldRule())]
        [2, None, 2]
    """
    for plan in plans:
        previous = hold_choice(previous, plan, rule)
        yield previous

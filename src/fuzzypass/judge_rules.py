"""The rules of the game in the judge: the outcome codes, passes a teammate blocks, illegal receptions.

The simulator (:mod:`fuzzypass.simulate`) plays the ball and the robots that go for it, the
receiver and the opponents. Two rules of the game then say what the pass came to, under
either physics:

* **Blocked** (:data:`BLOCKED`). The passer's other teammates (everyone but the passer and
  the receiver) are not trying to play the ball: they stand still. A flat ball stops at the
  first robot it meets, and it meets a standing teammate at ``T`` when it comes within the
  capture distance ``r`` of its centre (robot radius + ball radius: ``capture`` under the
  paper's physics, :attr:`~fuzzypass.physics.RealisticPhysics.touch` under realistic physics).
  Along the ball's line from ``A`` with unit direction ``u`` that is the smallest ``s >= 0``
  with ``|A + s u - T| <= r`` (:func:`line_entries`: a ray meeting a disk, in closed form;
  ``s = 0`` if the ball starts inside the disk, never if the disk is behind ``A`` or off the
  line). The ball gets there at ``s / Vb`` (paper) or ``ball.time_to(v0, s)`` (realistic;
  never if ``s`` is beyond the ball's reach), and only a meeting no later than the ball
  leaves the field, or stops, counts. If a standing teammate is met strictly before the
  receiver touches the ball and strictly before every opponent does, the pass is blocked:
  its ``time`` and ``point`` are the meeting, its ``blocker`` that teammate. A tie goes to
  the robot that runs (the receiver's or the opponent's touch).
* **Illegal** (:data:`ILLEGAL`). Only the goalkeeper may be in a defense area, and a robot is
  in one as soon as any part of it is. A pass the receiver would complete (not blocked, not
  intercepted) is illegal when the ball, as the receiver touches it (the reception point,
  the pass's ``point``), is within a robot radius of either defense area:
  ``field.in_defense_area(point, robot_radius)`` (:data:`~fuzzypass.world.ROBOT_RADIUS` under
  the paper's physics, the physics' ``robot_radius`` under realistic physics). A field
  without defense areas (the paper's) has no illegal pass.

So a kick is blocked, else intercepted, else completed or illegal, else out (or stopped, under
realistic physics). Only :data:`COMPLETED` is a completed pass: an evaluation counts blocked
and illegal passes as failed, with the turnover penalty.

Example:
    >>> line_entries([0.0, 0.0], [[1.0, 0.0]], [[2.0, 0.05], [-1.0, 0.0], [1.0, 0.5]], 0.1).round(4)
    array([[1.9134,    inf,    inf]])
    >>> import fuzzypass
    >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 0, "y": 0}, {"id": 2, "x": 4, "y": 0},
    ...   {"id": 3, "x": 2, "y": 0.05}], "opponents": [], "possessor": 1}''')
    >>> r = fuzzypass.simulate_pass(s, 2, (4, 0), rng=0)   # teammate 3 stands on the line
    >>> r.outcome, r.blocker
    ('blocked', 3)
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass.util import FloatArray, IndexArray, IntArray
from fuzzypass.world import Field

__all__ = [
    "BLOCKED",
    "COMPLETED",
    "GOAL",
    "ILLEGAL",
    "INTERCEPTED",
    "OUT",
    "OUTCOME_NAMES",
    "STOPPED",
    "apply_rules",
    "first_robot",
    "illegal_receptions",
    "line_entries",
    "other_teammates",
    "standing_blocker",
]

#: Outcome codes of :class:`~fuzzypass.simulate.KickOutcomes`: :data:`STOPPED` only under realistic
#: physics (the ball came to rest on the field before any robot touched it), :data:`BLOCKED` a
#: standing teammate stopped the ball, :data:`ILLEGAL` received in a defense area, :data:`GOAL` a
#: shot that crossed the goal line between the posts untouched (only a shot scores:
#: :mod:`fuzzypass.shot_judge`).
COMPLETED, INTERCEPTED, OUT, STOPPED, BLOCKED, ILLEGAL, GOAL = 0, 1, 2, 3, 4, 5, 6
#: The outcomes' names, by code.
OUTCOME_NAMES = ("completed", "intercepted", "out", "stopped", "blocked", "illegal", "goal")


def line_entries(a: ArrayLike, u: ArrayLike, robots: ArrayLike, radius: float) -> FloatArray:
    """How far each ball runs along its line before it comes within ``radius`` of each robot.

    The smallest ``s >= 0`` with ``|A + s u - T| <= radius``: with ``D = T - A``,
    ``s^2 - 2 (D.u) s + |D|^2 - radius^2 = 0``, the smaller root written without cancellation
    (``c / (D.u + sqrt((D.u)^2 - c))``, ``c = |D|^2 - radius^2``).

    Args:
        a: (..., 2) where the balls start.
        u: (..., K, 2) their unit directions.
        robots: (..., t, 2) robots standing still (NaN rows: absent).
        radius: The distance from a robot's centre at which the ball meets it.

    Returns:
        (..., K, t) distances: 0 for a ball that starts within reach, ``inf`` where the line
        misses the disk, where it lies behind ``A``, and for absent robots.

    Example:
        >>> line_entries([0.0, 0.0], [[0.0, 1.0]], [[0.0, 3.0], [0.0, 0.05], [0.2, 1.0]], 0.1).tolist()
        [[2.9, 0.0, inf]]
    """
    r = np.asarray(robots, dtype=float)
    a_ = np.asarray(a, dtype=float)
    u_ = np.asarray(u, dtype=float)
    dx = (r[..., 0] - a_[..., 0, None])[..., None, :]  # (..., 1, t)
    dy = (r[..., 1] - a_[..., 1, None])[..., None, :]
    along = dx * u_[..., 0, None] + dy * u_[..., 1, None]  # (..., K, t)
    c = dx * dx + dy * dy - radius * radius  # (..., 1, t)
    disc = along * along - c
    with np.errstate(invalid="ignore", divide="ignore"):
        s = c / (along + np.sqrt(np.maximum(disc, 0.0)))
    s = np.where((disc >= 0.0) & (along > 0.0), s, np.inf)
    s = np.where(c <= 0.0, 0.0, s)  # the ball starts within reach
    return np.asarray(np.where(np.isnan(c), np.inf, s), dtype=float)


def first_robot(times: FloatArray) -> tuple[IntArray, FloatArray]:
    """Which robot comes first (..., K) and when (``-1`` and ``inf`` with no robots).

    Args:
        times: (..., K, m) when (or how far along) each robot meets the ball.

    Example:
        >>> first_robot(np.array([[[3.0, 1.0, 2.0]]]))
        (array([[1]]), array([[1.]]))
    """
    if times.shape[-1]:
        who = np.argmin(times, axis=-1)
        return who, np.take_along_axis(times, who[..., None], axis=-1)[..., 0]
    return np.full(times.shape[:-1], -1), np.full(times.shape[:-1], np.inf)


def standing_blocker(
    a: FloatArray,
    u: FloatArray,
    teammates: FloatArray,
    radius: float,
    time_at: Callable[[FloatArray], FloatArray],
) -> tuple[IntArray, FloatArray]:
    """The first standing teammate each ball meets, and when: (..., K) each (``inf``: none).

    Args:
        a: (..., 2) where the balls start.
        u: (..., K, 2) their unit directions.
        teammates: (..., t, 2) the teammates standing still (NaN rows: absent).
        radius: The capture distance.
        time_at: The physics' time at which the ball has run a distance (..., K), ``inf``
            for one it never runs (past the field's edge or its reach).

    Example:
        >>> standing_blocker(np.zeros(2), np.array([[1.0, 0.0]]), np.array([[3.0, 0.0], [2.0, 0.1]]),
        ...                  0.11, lambda s: s / 5.0)
        (array([1]), array([0.39083485]))
    """
    who, s = first_robot(line_entries(a, u, teammates, radius))
    return who, time_at(s)


def apply_rules(
    outcome: NDArray[np.int8],
    time: FloatArray,
    interceptor: IntArray,
    block: tuple[IntArray, FloatArray] | None,
    first_opponent: FloatArray,
    receiver_time: FloatArray,
    limit: FloatArray | float,
) -> tuple[NDArray[np.int8], FloatArray, IntArray, IntArray]:
    """The simulator's outcomes with the blocking rule: outcome, time, interceptor and blocker.

    Args:
        outcome: (..., K) outcomes of the race of the receiver and the opponents.
        time: (..., K) when each pass ended.
        interceptor: (..., K) the intercepting opponent (-1: none).
        block: The first standing teammate and when (:func:`standing_blocker`); ``None``: no
            teammates (the arrays come back as they are).
        first_opponent: (..., K) when the first opponent touches the ball.
        receiver_time: (..., K) when the receiver does.
        limit: The last time a meeting counts (the ball leaves the field; ``inf`` when the
            times are already ``inf`` past the ball's end).

    Example:
        >>> out = np.array([0, 1], dtype=np.int8)
        >>> block = (np.array([2, 2]), np.array([0.5, 0.5]))
        >>> apply_rules(out, np.array([1.0, 0.4]), np.array([-1, 3]), block, np.array([9.0, 0.4]),
        ...             np.array([1.0, 2.0]), 5.0)[0].tolist()
        [4, 1]
    """
    blocker = np.full(outcome.shape, -1, dtype=np.int64)
    if block is None:
        return outcome, time, interceptor, blocker
    who, t_block = block
    blocked = (t_block < receiver_time) & (t_block < first_opponent) & (t_block <= limit)
    return (
        np.where(blocked, BLOCKED, outcome).astype(np.int8),
        np.where(blocked, t_block, time),
        np.where(blocked, -1, interceptor).astype(np.int64),
        np.where(blocked, who, blocker).astype(np.int64),
    )


def illegal_receptions(
    outcome: NDArray[np.int8], point: FloatArray, field: Field, robot_radius: float
) -> NDArray[np.int8]:
    """The outcomes with every completed pass received in a defense area made :data:`ILLEGAL`.

    ``outcome`` (..., K) and the reception ``point`` (..., K, 2); a point within ``robot_radius``
    of either area is in. A field without defense areas leaves the outcomes as they are.

    Example:
        >>> f = Field(12.0, 9.0, 1.8, defense_width=3.6, defense_depth=1.8)
        >>> pts = np.array([[4.11, 0.0], [4.0, 0.0], [5.0, 0.0]])
        >>> illegal_receptions(np.array([0, 0, 1], dtype=np.int8), pts, f, 0.09).tolist()
        [5, 0, 1]
    """
    if not field.has_defense_areas:
        return outcome
    inside = field.in_defense_area(point, robot_radius)
    return np.where((outcome == COMPLETED) & inside, ILLEGAL, outcome).astype(np.int8)


def other_teammates(team_xy: FloatArray, passer: IndexArray, receivers: IndexArray) -> FloatArray:
    """Each scene's team as seen by a pass to each receiver: the passer's and that receiver's rows NaN.

    Args:
        team_xy: (S, n, 2) the teams.
        passer: (S,) the passer's row in each team.
        receivers: (S, R) the receivers' rows.

    Returns:
        (S, R, n, 2) the teammates who stand still during a pass to each receiver (padding rows
        stay NaN).

    Example:
        >>> team = np.array([[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]])
        >>> other_teammates(team, np.array([0]), np.array([[1, 2]]))[0, :, :, 0].tolist()
        [[nan, nan, 2.0], [nan, 1.0, nan]]
    """
    rows = np.arange(team_xy.shape[1])
    gone = (rows == passer[:, None, None]) | (rows == receivers[:, :, None])  # (S, R, n)
    return np.asarray(np.where(gone[..., None], np.nan, team_xy[:, None, :, :]), dtype=float)

"""How the rSim judge drives its robots: a bounded-acceleration velocity controller and its targets.

rSim (:mod:`fuzzypass.rsim_judge`) moves a robot by the velocity it is told, in the robot's own
frame (``x`` along its heading, ``y`` to its left), through its wheels and motors. The judge
never lets rSim's robots go faster or speed up harder than their team's limits: it tells each
robot a velocity of its own choosing (:func:`command`), which heads for a target point at no
more than ``v_max``, slows down to arrive (at most ``sqrt(2 a_max d)`` at ``d`` from it), and
changes by at most ``a_max dt`` a step. The targets (:func:`earliest_points`) are the earliest
points of the ball's predicted path (:func:`ball_path`: straight on from where the ball is, with
its velocity, slowing at rSim's rolling deceleration) that each robot can reach from rest at its
limits (:func:`run_times`). Everything is an array over the robots: no loop over them.

Example:
    >>> xy = np.array([[0.0, 0.0], [1.0, 1.0]])
    >>> path, times = ball_path(np.array([2.0, 0.0]), np.array([-2.0, 0.0]), 2.0, 0.1)
    >>> earliest_points(xy, np.array([2.0, 2.0]), np.array([3.0, 3.0]), path, times, 0.11).round(2).tolist()
    [[0.77, 0.0], [0.48, 0.0]]
    >>> v, local = command(xy, np.array([0.0, np.pi / 2]), np.array([[1.0, 0.0], [1.0, 1.0]]),
    ...                    np.zeros((2, 2)), np.array([2.0, 2.0]), np.array([3.0, 3.0]), 0.01)
    >>> v.round(3).tolist(), local.round(3).tolist()   # 3 m/s^2 for 10 ms; the second is there
    ([[0.03, 0.0], [0.0, 0.0]], [[0.03, 0.0], [0.0, 0.0]])
"""

from __future__ import annotations

import numpy as np

from fuzzypass.util import FloatArray

__all__ = ["RSIM_ROLL", "ball_path", "command", "earliest_points", "run_times"]

#: rSim's rolling deceleration, m/s^2 (README, "rSim, built from the registries"): the prediction's.
RSIM_ROLL = 0.7


def ball_path(
    ball: FloatArray, velocity: FloatArray, horizon: float, step: float, decel: float = RSIM_ROLL
) -> tuple[FloatArray, FloatArray]:
    """The ball's predicted path: straight on at ``velocity``, slowing at ``decel`` until it stops.

    Args:
        ball: (2,) where the ball is.
        velocity: (2,) its velocity, m/s.
        horizon: How far ahead, s.
        step: Seconds between the path's points.
        decel: Deceleration, m/s^2, positive.

    Returns:
        (J, 2) the path's points and (J,) their times from now, ``J = horizon / step + 1``; after
        the stop the points stay where the ball stops.

    Example:
        >>> p, t = ball_path(np.zeros(2), np.array([1.0, 0.0]), 2.0, 0.5, decel=1.0)
        >>> p[:, 0].tolist(), t.tolist()
        ([0.0, 0.375, 0.5, 0.5, 0.5], [0.0, 0.5, 1.0, 1.5, 2.0])
    """
    times: FloatArray = np.arange(round(horizon / step) + 1, dtype=float) * step
    speed = float(np.hypot(velocity[0], velocity[1]))
    if speed <= 0.0:
        return np.broadcast_to(ball, (len(times), 2)).copy(), times
    tau = np.minimum(times, speed / decel)
    s = speed * tau - 0.5 * decel * tau * tau
    return ball + np.outer(s, velocity / speed), times


def run_times(d: FloatArray, v_max: FloatArray, a_max: FloatArray) -> FloatArray:
    """Time to cover ``d`` from rest, accelerating at ``a_max`` up to ``v_max``, s (``d <= 0``: 0).

    ``d``, ``v_max`` and ``a_max`` broadcast against each other.

    Example:
        >>> run_times(np.array([0.5, 2.0, -1.0]), np.array(2.0), np.array(2.0)).tolist()
        [0.7071067811865476, 1.5, 0.0]
    """
    d = np.maximum(d, 0.0)
    d_acc = 0.5 * v_max * v_max / a_max
    accel = np.sqrt(2.0 * np.minimum(d, d_acc) / a_max)
    out: FloatArray = np.where(d <= d_acc, accel, v_max / a_max + (d - d_acc) / v_max)
    return out


def earliest_points(
    robots: FloatArray,
    v_max: FloatArray,
    a_max: FloatArray,
    path: FloatArray,
    times: FloatArray,
    touch: float,
    slack: float = 0.0,
    velocity: FloatArray | None = None,
) -> FloatArray:
    """Each robot's target: the earliest point of ``path`` it can touch in time, else the path's last.

    Args:
        robots: (n, 2) where the robots are.
        v_max: (n,) their top speeds, m/s.
        a_max: (n,) their accelerations, m/s^2.
        path: (J, 2) the ball's predicted points (:func:`ball_path`).
        times: (J,) when the ball is there, s from now.
        touch: A robot touches the ball this far from its centre, m.
        slack: Seconds early a robot must be able to get there (so it waits for the ball
            rather than chasing it).
        velocity: (n, 2) the robots' velocities, m/s (``None``: at rest). A robot already
            running toward a point is that much nearer to it in time (its speed toward the point is
            a head start), and one running across has to cancel that speed first.

    Returns:
        (n, 2) the target points: where a robot, running from rest now, gets within ``touch`` of
        the ball no later than the ball gets there (the ball's point itself, so the robot meets
        it), or the path's last point when it cannot.
    """
    delta = path[None, :, :] - robots[:, None, :]  # (n, J, 2)
    dist = np.hypot(delta[..., 0], delta[..., 1])
    d = dist - touch
    v_m, a_m = v_max[:, None], a_max[:, None]
    if velocity is None:
        t = run_times(d, v_m, a_m)
    else:
        e = delta / np.maximum(dist, 1e-9)[..., None]
        along = np.clip(np.einsum("njk,nk->nj", e, velocity), 0.0, v_m)
        across = np.abs(e[..., 0] * velocity[:, None, 1] - e[..., 1] * velocity[:, None, 0])
        t = run_times(d + along * along / (2.0 * a_m), v_m, a_m) - along / a_m + across / a_m
    ok = t + slack <= times[None, :]
    first = np.where(ok.any(axis=1), ok.argmax(axis=1), len(times) - 1)
    out: FloatArray = path[first]
    return out


def command(
    xy: FloatArray,
    heading: FloatArray,
    target: FloatArray,
    v_prev: FloatArray,
    v_max: FloatArray,
    a_max: FloatArray,
    dt: float,
) -> tuple[FloatArray, FloatArray]:
    """The next velocity of each robot toward its target, in the field's frame and in its own.

    The wanted velocity heads for the target at ``min(v_max, sqrt(2 a_max d))`` (so a robot
    slows to arrive); the new velocity is the last one moved toward it by at most ``a_max dt``.
    A robot that should stand has its target where it is.

    Args:
        xy: (n, 2) where the robots are.
        heading: (n,) where each faces, radians.
        target: (n, 2) where each goes.
        v_prev: (n, 2) the velocities told last step, field frame.
        v_max: (n,) top speeds, m/s.
        a_max: (n,) accelerations, m/s^2.
        dt: The step, s.

    Returns:
        (n, 2) the new velocities in the field's frame (the next ``v_prev``) and (n, 2) the same in
        each robot's frame (forward, left): what rSim is told.
    """
    delta = target - xy
    dist = np.hypot(delta[:, 0], delta[:, 1])
    speed = np.minimum(v_max, np.sqrt(2.0 * a_max * dist))
    want = np.where(dist[:, None] > 1e-4, delta * (speed / np.maximum(dist, 1e-12))[:, None], 0.0)
    dv = want - v_prev
    size = np.hypot(dv[:, 0], dv[:, 1])
    scale = np.minimum(1.0, a_max * dt / np.maximum(size, 1e-12))
    v = v_prev + dv * scale[:, None]
    c, s = np.cos(heading), np.sin(heading)
    local = np.stack([c * v[:, 0] + s * v[:, 1], c * v[:, 1] - s * v[:, 0]], axis=1)
    return v, local

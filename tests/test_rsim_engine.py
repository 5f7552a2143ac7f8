"""rSim (the ``sim`` extra: rc-robosim, built from its sdist by ``make``) runs here, kicks as the judge needs, and is deterministic.

The figures below are the facts about rSim's ball that an rSim judge and its calibration rest on
(README, "rSim"): a kick only leaves the kicker when the ball touches it, 0.1025 m in front of the
robot's centre; the ball then slides, losing speed fast, to about 0.7 of its speed, and rolls on
slowly.
"""

from __future__ import annotations

import numpy as np
import pytest

robosim = pytest.importorskip("robosim", reason="the sim extra (rc-robosim) is not installed")

KICKER = 0.1025  # m in front of the robot's centre: the kicker's face plus the ball's radius
STEP_MS = 1


def _kick(speed: float, steps: int = 1500) -> np.ndarray:
    """A robot at the origin facing +x kicks a ball lying on its kicker: (steps, 5) ball x, y, z, vx, vy."""
    sim = robosim.SSL(0, 1, 0, STEP_MS, [KICKER, 0.0, 0.0, 0.0, 0.0, 0.0], [[0.0, 0.0, 0.0]], [])
    states = []
    for k in range(steps):
        kick = speed if k < 3 else 0.0
        sim.step([[0, 0.0, 0.0, 0.0, 0.0, kick, 0.0, 0.0]])
        states.append(sim.get_state()[:5])
    return np.array(states)


def test_rsim_kicks_a_ball_that_slides_then_rolls_along_the_robots_heading() -> None:
    ball = _kick(4.0)
    speed = np.hypot(ball[:, 3], ball[:, 4])
    assert np.all(np.abs(ball[:, 1]) < 1e-6)  # straight ahead, along +x
    assert ball[-1, 0] > 2.0  # about 3 m in 1.5 s
    v0 = speed[5]
    assert 2.5 < v0 <= 4.0  # the kicker loses a little
    t = np.arange(len(speed)) * STEP_MS / 1000
    sliding = (t > 0.01) & (t < 0.05)
    rolling = (t > 0.2) & (t < 1.4)
    slide_decel = -np.polyfit(t[sliding], speed[sliding], 1)[0]
    roll_decel = -np.polyfit(t[rolling], speed[rolling], 1)[0]
    assert 5.0 < slide_decel < 20.0, slide_decel
    assert 0.3 < roll_decel < 1.5, roll_decel
    assert 0.6 < speed[200] / v0 < 0.8  # where it started to roll


def test_rsim_does_not_kick_a_ball_off_the_kicker() -> None:
    sim = robosim.SSL(0, 1, 0, STEP_MS, [0.5, 0.0, 0.0, 0.0, 0.0, 0.0], [[0.0, 0.0, 0.0]], [])
    for _ in range(50):
        sim.step([[0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0, 0.0]])
    x, y = sim.get_state()[:2]
    assert abs(x - 0.5) < 1e-6 and abs(y) < 1e-6


def test_rsim_gives_the_same_states_for_the_same_commands() -> None:
    assert np.array_equal(_kick(3.0, 300), _kick(3.0, 300))

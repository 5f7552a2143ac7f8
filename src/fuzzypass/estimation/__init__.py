"""Measuring the physics from the game's own vision stream: the ball's two-phase model and the robots' limits.

Real fields and opponents differ: how fast a rolling ball slows depends on the
carpet, how fast robots run and accelerate on the team. Every kick in the
vision stream is a ball decelerating on this carpet, and every robot's track
shows how fast it goes and accelerates; this package measures them
(docs/physics-estimation.md):

- :mod:`~fuzzypass.estimation.estimator`: :class:`PhysicsEstimator` (fed camera
  frames and geometry, live or from logs; cheap per frame), :func:`estimate_logs`.
- :mod:`~fuzzypass.estimation.estimate`: :class:`PhysicsEstimate` (``params`` by
  the keys of ``--physics-param``, ``interval``, ``samples``, ``notes``,
  ``source``; ``physics()`` builds :class:`~fuzzypass.physics.RealisticPhysics`),
  the priors and the blend.
- :mod:`~fuzzypass.estimation.segments`: the ball's track, kicks and their
  free-rolling segments.
- :mod:`~fuzzypass.estimation.ball`: the fit of ``acc_slide``, ``acc_roll`` and
  ``k_switch`` to each segment, and their pooling; chips left out.
- :mod:`~fuzzypass.estimation.robots`: robot tracks, their cruises and
  accelerations, each team's ``v_max`` and ``a_max``, the opponents' reaction delay.
- :mod:`~fuzzypass.estimation.stats`: pooling measurements with a robust
  random-effects mean and its interval.

It sits above :mod:`fuzzypass.world` and :mod:`fuzzypass.physics` and below the
decisions, games and the command line (``fuzzypass physics LOG...``).

Example:
    >>> est = PhysicsEstimator(team="yellow").estimate()
    >>> est.source, est.params["ball.k_switch"], est.params["delay_opponent"]
    ('default', 0.6, 0.2)
"""

from __future__ import annotations

from fuzzypass.estimation.estimate import KEYS, PRIOR_SD, PhysicsEstimate
from fuzzypass.estimation.estimator import PhysicsEstimator, estimate_logs

__all__ = ["KEYS", "PRIOR_SD", "PhysicsEstimate", "PhysicsEstimator", "estimate_logs"]

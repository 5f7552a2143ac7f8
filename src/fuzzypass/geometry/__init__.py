"""Pass geometry over arrays: the inputs of passes, and the paper's reach region with its candidates.

- :mod:`~fuzzypass.geometry.batch`: :class:`PassBatch` (passes of many scenes as
  coordinate-major arrays, the products every danger kernel reads) and the shape checks.
- :mod:`~fuzzypass.geometry.inputs`: pass-line projections, line and receiver danger,
  goal distance and angle, the paper's four inputs of one scene or many
  (:func:`pass_inputs`, :func:`pass_inputs_many`), their clipping and column layouts.
- :mod:`~fuzzypass.geometry.disks`: Apollonius disks, the candidate pass points inside them,
  the ring offsets and the field tests.
- :mod:`~fuzzypass.geometry.rules`: the game's rules as distances: the defense areas, and how
  close robots stand to a pass line.

Every function is a pure function over numpy arrays, following the formulas of
``docs/pass-model.md``; nothing loops over pass points or opponents in Python.

Example:
    >>> import numpy as np
    >>> a, b = np.zeros(2), np.array([4.0, 0.0])
    >>> c = candidate_points(a, b, k=3, radii=4, angles=16)
    >>> x = pass_inputs(a, c, [[4.0, 1.0]], goal=(7.5, 0.0))
    >>> c.shape, x.shape, bool(inside_field(c, 15, 10).all())
    ((66, 2), (66, 4), True)
"""

from __future__ import annotations

from fuzzypass.geometry.batch import CHUNK_PAIRS, PassBatch, as_opponents, as_point, as_points, checked_many
from fuzzypass.geometry.disks import (
    apollonius_disk,
    candidate_points,
    check_apollonius_k,
    disk_candidates,
    inside_by_axis,
    inside_field,
    ring_offsets,
)
from fuzzypass.geometry.inputs import (
    clip_inputs,
    goal_angle,
    goal_distance,
    input_columns,
    inputs_by_pass,
    line_danger,
    pass_inputs,
    pass_inputs_many,
    project_on_lines,
    receiver_danger,
)
from fuzzypass.geometry.rules import (
    defense_area_gap,
    in_defense_area,
    segment_defense_gap,
    segment_gap,
    segment_near_defense_area,
    segments_blocked,
)

__all__ = [
    "CHUNK_PAIRS",
    "PassBatch",
    "apollonius_disk",
    "as_opponents",
    "as_point",
    "as_points",
    "candidate_points",
    "check_apollonius_k",
    "checked_many",
    "clip_inputs",
    "defense_area_gap",
    "disk_candidates",
    "goal_angle",
    "goal_distance",
    "in_defense_area",
    "input_columns",
    "inputs_by_pass",
    "inside_by_axis",
    "inside_field",
    "line_danger",
    "pass_inputs",
    "pass_inputs_many",
    "project_on_lines",
    "receiver_danger",
    "ring_offsets",
    "segment_defense_gap",
    "segment_gap",
    "segment_near_defense_area",
    "segments_blocked",
]

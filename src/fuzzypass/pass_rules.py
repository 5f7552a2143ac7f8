"""The rules of the game a candidate pass must keep, and why a candidate was refused.

The analysis rates a candidate pass point only if the game allows the pass:

- **defense areas**: only the goalkeeper may be in either one, and a robot is in it as soon
  as any part of it is. A field player cannot take a pass there, so a pass point within a
  robot radius of either area is refused (:data:`DEFENSE_AREA`), and so is one the receiver
  reaches only by running through an area (:data:`AREA_RUN`: its straight run from where it
  stands comes within a robot radius of an area), and every pass to a receiver that stands in
  an area (:data:`AREA_RUN` too: it would take the ball as early as it can, in the area).
  The sizes are the field's (:attr:`fuzzypass.world.Field.defense_width`, ``defense_depth``:
  the presets', the scene file's, or the geometry packet's penalty area).
- **teammates on the line**: a flat ball stops at any robot. A teammate other than the
  receiver stands still for the pass (it is not trying to play the ball), so a pass whose
  line from the passer to the pass point comes within the touch distance (robot radius plus
  ball radius) of one is refused (:data:`TEAMMATE`). This is a feasibility check, not a
  change to the line danger: a teammate cannot be outrun or beaten to the ball (the line
  danger compares arrival times, which a robot standing on the line always loses), the
  fuzzy systems' rules were written for opponents, and the check is exact where a danger
  would be a matter of tuning.

The planner keeps a safety margin beyond the rules' own distances, because the judge (and a
real game) plays passes with kick errors and receivers that take the ball where they meet it,
not at the pass point: pass points and runs keep :data:`AREA_MARGIN` more from the areas, and
pass lines :data:`TEAMMATE_MARGIN` more from teammates. Measured on 300 Division A scenes under
realistic physics with ``tuned-realistic`` (``scripts/rules_comparison.py``'s judge): without
margins 6.4% of the fuzzy policy's passes were illegal and 2.4% blocked (gain 1.41 m a pass);
with these, 1.3% and 0.4% (gain 1.50 m).

The radii are the physics' (:class:`~fuzzypass.physics.RealisticPhysics`' ``robot_radius``
and ``touch``) or, under the paper's physics, the league's (:data:`~fuzzypass.physics.ROBOT_RADIUS`
and :data:`~fuzzypass.physics.BALL_RADIUS`). A refused candidate is not valid: it gets no
inputs and a grade of ``-inf``, so it is never a best pass.

Example:
    >>> import numpy as np
    >>> from fuzzypass.world import FIELD_PRESETS
    >>> a = np.array([[0.0, 0.0]])                       # the passer
    >>> b = np.array([[[3.0, 0.0], [1.5, 0.05]]])        # two receivers, the second on the first's line
    >>> pts = np.array([[[[3.0, 0.0], [5.0, 0.0]], [[1.5, 0.05], [1.5, 1.0]]]])
    >>> codes = refusals(a, b, pts, np.ones((1, 2, 2), bool), FIELD_PRESETS["ssl-a"].field, "paper")
    >>> [[REFUSALS[c] for c in row] for row in codes[0]]
    [['blocked by a teammate', 'in a defense area'], ['rated', 'rated']]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fuzzypass.geometry import segment_near_defense_area, segments_blocked
from fuzzypass.physics import BALL_RADIUS, ROBOT_RADIUS, Physics, RealisticPhysics, get_physics
from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.world import Field

__all__ = [
    "AREA_MARGIN",
    "AREA_RUN",
    "DEFENSE_AREA",
    "RATED",
    "REFUSALS",
    "REFUSAL_KEYS",
    "RULE_KEYS",
    "TEAMMATE",
    "TEAMMATE_MARGIN",
    "UNREACHABLE",
    "radii",
    "refusals",
]

#: Extra distance (m) a pass point, and a receiver's run, keeps from the defense areas.
AREA_MARGIN = 0.4
#: Extra distance (m) a pass line keeps from teammates (about a 2 degree kick error at 3 m).
TEAMMATE_MARGIN = 0.1
#: Refusal codes of a candidate (int8): rated, or why not.
RATED, UNREACHABLE, DEFENSE_AREA, AREA_RUN, TEAMMATE = 0, 1, 2, 3, 4
#: Each code in words (what the page and the docs say).
REFUSALS = (
    "rated",
    "off the field or out of reach",
    "in a defense area",
    "run from or through a defense area",
    "blocked by a teammate",
)
#: The rules' codes by their key in a plan option's ``"refused"`` counts.
RULE_KEYS = {"defense_area": DEFENSE_AREA, "defense_area_run": AREA_RUN, "teammate": TEAMMATE}
#: The other way round: a rule's key by its code.
REFUSAL_KEYS = {code: key for key, code in RULE_KEYS.items()}


def radii(physics: Physics | str | None) -> tuple[float, float]:
    """``(robot radius, touch distance)`` of a physics: how far a robot's body and its touch reach.

    Example:
        >>> radii("paper") == (ROBOT_RADIUS, ROBOT_RADIUS + BALL_RADIUS)
        True
    """
    phys = get_physics(physics)
    if isinstance(phys, RealisticPhysics):
        return phys.robot_radius, phys.touch
    return ROBOT_RADIUS, ROBOT_RADIUS + BALL_RADIUS


def refusals(
    a: FloatArray,
    b: FloatArray,
    points: FloatArray,
    valid: BoolArray,
    field: Field,
    physics: Physics | str | None,
) -> NDArray[np.int8]:
    """Why each candidate is refused (:data:`RATED` if it is not), for every receiver at once.

    The receivers ``b`` are every teammate but the passer, so the teammates that may block
    receiver ``i``'s pass are the other rows of ``b``. The first rule broken is reported, in
    the order of the codes. The distances include the planner's margins (:data:`AREA_MARGIN`,
    :data:`TEAMMATE_MARGIN`).

    Args:
        a: (S, 2) passers.
        b: (S, n, 2) receivers (NaN rows: absent).
        points: (S, n, n_c, 2) candidate pass points.
        valid: (S, n, n_c) the candidates the analysis can rate (on the field, in time).
        field: The field (its defense areas).
        physics: The physics planned with (its radii).

    Returns:
        (S, n, n_c) int8 codes.
    """
    robot, touch = radii(physics)
    robot, touch = robot + AREA_MARGIN, touch + TEAMMATE_MARGIN
    codes = np.where(valid, RATED, UNREACHABLE).astype(np.int8)
    if field.has_defense_areas:
        hl, w, d = field.half_length, field.defense_width, field.defense_depth
        inside = field.in_defense_area(points, robot)
        standing = field.in_defense_area(b, robot)[..., None]
        run = standing | segment_near_defense_area(b[:, :, None, :], points, hl, w, d, robot)
        codes = np.where(
            codes == RATED, np.where(inside, DEFENSE_AREA, np.where(run, AREA_RUN, RATED)), codes
        )
    if b.shape[1] > 1:
        codes[(codes == RATED) & segments_blocked(a, points, b, touch)] = TEAMMATE
    return codes

"""The analysis a plan runs: its settings, and the candidate pass points they give.

:class:`PlanSettings` is every knob of a plan in one frozen value: the fuzzy
system (and its grade range), the static or dynamic analysis, the physics, the
engine's conventions and the candidate grid (rings and angles). A pass model
builds it from the planner's keyword arguments
(:meth:`fuzzypass.model.PassModel.settings`) and the planner hands it on.

:func:`candidates` gives the pass points the analysis rates, for every
receiver of every scene at once: under the static analysis the receiver's own
spot; under the dynamic one the receiver's spot, the centre of its reach region
and rings of points inside the region (the Apollonius disk of the paper's
physics, :func:`fuzzypass.geometry.disk_candidates`; the region found along
rays under realistic physics, :func:`fuzzypass.timing.reach_candidates`),
marked valid on the field (and, under realistic physics, in time) and where the game's rules
allow the pass (:mod:`fuzzypass.pass_rules`: not in or through a defense area, no teammate on
the line).

A plan's system is a :data:`~fuzzypass.fuzzy.PassSystem`, type-1 or interval type-2; the one
place the two are told apart is here: :func:`system_outputs` (the outputs of clipped rows, by
the type-1 engine or :func:`fuzzypass.fuzzy.type2.evaluate`), :func:`compat_refusal` (type-2 is
evaluated in MATLAB's conventions only) and :func:`type1_form` (the type-1 system whose sets a
type-2 system's are the upper ones of).

Example:
    >>> import fuzzypass
    >>> from fuzzypass.model import PAPER
    >>> s = fuzzypass.random_scenario(7)
    >>> settings = PAPER.settings(radii=2, angles=8)
    >>> c = candidates(s.possessor_xy[None], s.receivers[1][None], s.field, s.speeds, settings)
    >>> c.points.shape[2], c.every, c.regions is None
    (18, False, True)
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from fuzzypass.fuzzy import FuzzySystem, PassSystem, infer
from fuzzypass.fuzzy.type2 import Type2System, evaluate_threaded
from fuzzypass.geometry import (
    apollonius_disk,
    check_apollonius_k,
    disk_candidates,
    input_columns,
    inputs_by_pass,
    inside_by_axis,
)
from fuzzypass.parallel import MIN_THREAD_ROWS, evaluate_rows, resolve_jobs
from fuzzypass.pass_rules import RATED, refusals
from fuzzypass.physics import Physics, RealisticPhysics, resolve_physics
from fuzzypass.timing import reach_candidates
from fuzzypass.util import BoolArray, FloatArray, IndexArray
from fuzzypass.world import Field, Speeds

__all__ = [
    "Candidates",
    "Pending",
    "PlanSettings",
    "candidates",
    "compat_refusal",
    "grade_pending",
    "input_ranges",
    "rate_candidates",
    "robust_pick",
    "system_outputs",
    "type1_form",
]


class PlanSettings(NamedTuple):
    """Every knob of a plan: what :func:`fuzzypass.planner.plan` and its siblings were asked for.

    A named tuple: immutable, and built once per call at the cost of a tuple (the planner's
    fixed cost per frame counts).

    Attributes:
        system: The fuzzy system, type-1 or interval type-2 (checked against the model).
        grade_range: Its grade range ``(low, high)``.
        dynamic: Run the dynamic analysis (candidates in the reach region); else only the
            receivers' spots.
        physics: The physics planned with.
        compat: The engine's conventions (``"matlab"``, ...).
        radii: Candidate rings ``n_r`` (checked by the planner: ``>= 0``).
        angles: Candidates per ring ``n_a`` (checked by the planner: ``>= 0``).

    Example:
        >>> from fuzzypass.model import PAPER
        >>> s = PAPER.settings(physics="realistic")
        >>> s.physics.name, s.radii, s.angles, s.grade_range
        ('realistic', 4, 16, (0.0, 20.0))
    """

    system: PassSystem
    grade_range: tuple[float, float]
    dynamic: bool
    physics: Physics
    compat: str
    radii: int
    angles: int

    def for_scene(self, physics: Physics | str | None, own: Physics | None) -> PlanSettings:
        """These settings with the physics a scene is planned with (:func:`~.physics.resolve_physics`).

        ``physics`` as the planner was given it (``None``: the scene's own, else the
        paper's), ``own`` the scene's own (its file's ``"physics"``).

        Example:
            >>> from fuzzypass.model import PAPER
            >>> s = PAPER.settings()
            >>> s.for_scene(None, None) is s, s.for_scene("realistic", None).physics.name
            (True, 'realistic')
        """
        wanted = resolve_physics(physics, own)
        return self if wanted is self.physics else self._replace(physics=wanted)


class Candidates(NamedTuple):
    """The candidate pass points of ``S`` scenes' ``n`` receivers, ``n_c`` each (index 0: the receiver).

    Attributes:
        points: (S, n, n_c, 2) the points.
        xy: (2, S, n, n_c) the same, coordinate-major (what the feature kernels read; one of
            ``points`` and ``xy`` is a view of the other).
        valid: (S, n, n_c) the points the analysis rates (on the field; realistic: in time).
        every: Whether every point is valid (the static analysis).
        disks: (S, n, 3) each receiver's reach region as a circle: centre x, centre y, radius
            (realistic physics: about the mean of the region's edge points, through the farthest).
        regions: (S, n, n_a, 2) the edge points of the realistic reach regions, else ``None``.
        refused: (S, n, n_c) int8: why each candidate is not rated (:data:`~.pass_rules.RATED`,
            0, where it is; :data:`~.pass_rules.REFUSALS` in words): off the field or out of
            reach, or a rule of the game (:mod:`fuzzypass.pass_rules`).
    """

    points: FloatArray
    xy: FloatArray
    valid: BoolArray
    every: bool
    disks: FloatArray
    regions: FloatArray | None
    refused: NDArray[np.int8]


def candidates(
    a: FloatArray, b: FloatArray, field: Field, speeds: Speeds, settings: PlanSettings
) -> Candidates:
    """The candidate pass points of every receiver (static, paper's disk, or realistic region).

    Args:
        a: (S, 2) the passers.
        b: (S, n, 2) the receivers.
        field: The field of every scene.
        speeds: The speeds of every scene (the paper's ``k``).
        settings: The analysis (``dynamic``, ``physics``, ``radii``, ``angles``).

    Returns:
        The :class:`Candidates`.
    """
    physics = settings.physics
    if settings.dynamic and isinstance(physics, RealisticPhysics):
        return _reach_region(a, b, field, physics, settings)
    n_s, n = b.shape[:2]
    if settings.dynamic:
        k = check_apollonius_k(speeds.k)
        c2, centre, radius = disk_candidates(a[:, None, :], b, k, settings.radii, settings.angles)
        valid = inside_by_axis(c2, field.length, field.width)  # (S, n, n_c)
        valid[:, :, 0] = True  # B itself: robots stand on the field
    else:
        c2 = np.ascontiguousarray(b.transpose(2, 0, 1))[..., None]
        valid = np.ones((n_s, n, 1), dtype=bool)
        centre, radius = apollonius_disk(a[:, None, :], b, speeds.k)
    points = np.ascontiguousarray(c2.transpose(1, 2, 3, 0))  # (S, n, n_c, 2)
    refused = refusals(a, b, points, valid, field, physics)
    valid = refused == RATED
    every = not settings.dynamic and bool(valid.all())
    return Candidates(points, c2, valid, every, _disks(centre, radius), None, refused)


def _reach_region(
    a: FloatArray, b: FloatArray, field: Field, physics: RealisticPhysics, settings: PlanSettings
) -> Candidates:
    """:func:`candidates` of the dynamic analysis under realistic physics."""
    points, regions, valid = reach_candidates(a[:, None, :], b, physics, settings.radii, settings.angles)
    c2 = points.transpose(3, 0, 1, 2)
    valid &= inside_by_axis(c2, field.length, field.width)  # in time (the ball gets there) and on the field
    valid[:, :, 0] = True
    refused = refusals(a, b, points, valid, field, physics)
    centre = points[:, :, 1]  # the mean of the edge points; the circle about it through the farthest
    reach = np.hypot(regions[..., 0] - centre[:, :, None, 0], regions[..., 1] - centre[:, :, None, 1])
    disks = _disks(centre, reach.max(axis=2, initial=0.0))
    return Candidates(points, c2, refused == RATED, False, disks, regions, refused)


def rate_candidates(
    cands: Candidates,
    features: Callable[[FloatArray], FloatArray],
    grades: Callable[[FloatArray], FloatArray],
    corners: Sequence[Callable[[FloatArray], FloatArray]] = (),
) -> tuple[FloatArray, FloatArray]:
    """Inputs and grades of the valid candidates, in one evaluation (what a model's ``rate`` runs).

    Args:
        cands: The candidates of ``S`` scenes.
        features: Unclipped inputs ``(S, ..., n_inputs)`` of pass points ``(S, ..., 2)``.
        grades: Grades ``(N,)`` of unclipped input rows ``(N, n_inputs)``.
        corners: More feature functions like ``features`` (the robust rating's corner physics,
            :class:`~fuzzypass.physics.PhysicsRange`): each candidate's grade is then the
            highest of its grades under these, but never above its grade under ``features``
            (:mod:`fuzzypass.physics.ranges`, "The robust rating"), all rows in one evaluation,
            and its inputs are those that gave it (``features``' on a tie).
            None: the plain rating, unchanged.

    Returns:
        ``(inputs (S, n, n_c, n_inputs), grades (S, n, n_c))``: NaN inputs and ``-inf`` grades
        where a candidate is not valid; ``-inf`` too where nothing fired.
    """
    if corners:
        return _rate_robust(cands, (features, *corners), grades)
    batch = cands.valid.shape
    c2 = cands.xy
    if cands.every:
        inputs = features(c2.transpose(1, 2, 3, 0))
        cols = input_columns(inputs)  # (n_inputs, N), one row per input
        return inputs, np.fmax(grades(cols.T), -np.inf).reshape(batch)
    ok = cands.valid.reshape(-1)
    at = np.flatnonzero(ok)
    if batch[0] == 1:
        # One frame: the features of the valid candidates only (a quarter are off the field).
        pts = c2.reshape(2, 1, -1).take(at, axis=2).transpose(1, 2, 0)  # (1, N_valid, 2), x then y
        sel = input_columns(features(pts))
        g = grades(sel.T)  # one evaluation for every valid candidate
        cols = np.full((sel.shape[0], ok.shape[0]), np.nan)
        cols[:, at] = sel
    else:
        cols = input_columns(features(c2.transpose(1, 2, 3, 0)))  # the coordinate-major view: no copy
        g = grades(cols.take(at, axis=1).T)  # one evaluation for every valid candidate
        cols = np.where(ok, cols, np.nan)
    flat = np.full(ok.shape, -np.inf)
    flat[at] = np.fmax(g, -np.inf)  # NaN (nothing fired) is -inf
    return inputs_by_pass(cols, batch), flat.reshape(batch)


def _rate_robust(
    cands: Candidates,
    features: Sequence[Callable[[FloatArray], FloatArray]],
    grades: Callable[[FloatArray], FloatArray],
) -> tuple[FloatArray, FloatArray]:
    """:func:`rate_candidates` with corners: ``K`` feature functions, each candidate's robust grade.

    The valid candidates' inputs under each function are stacked into one ``(K N, n_inputs)``
    evaluation (one call of the engine whatever ``K``); a loop over the ``K`` functions only,
    each a batched feature call.
    """
    batch = cands.valid.shape
    ok = cands.valid.reshape(-1)
    at = ok.nonzero()[0]
    n_valid = at.shape[0]
    if batch[0] == 1:
        pts = cands.xy.reshape(2, 1, -1).take(at, axis=2).transpose(1, 2, 0)  # (1, N_valid, 2)
        sel = [input_columns(f(pts)) for f in features]  # K x (n_inputs, N_valid)
    else:
        pts = cands.xy.transpose(1, 2, 3, 0)
        sel = [input_columns(f(pts)).take(at, axis=1) for f in features]
    stacked = np.concatenate(sel, axis=1)  # (n_inputs, K N_valid)
    g = np.fmax(grades(stacked.T), -np.inf).reshape(len(features), n_valid)  # NaN (nothing fired) is -inf
    pick = robust_pick(g) * n_valid + np.arange(n_valid)
    cols = np.full((stacked.shape[0], ok.shape[0]), np.nan)
    cols[:, at] = stacked.take(pick, axis=1)
    flat = np.full(ok.shape, -np.inf)
    flat[at] = g.reshape(-1).take(pick)
    return inputs_by_pass(cols, batch), flat.reshape(batch)


class Pending(NamedTuple):
    """Input rows waiting for their grades, and what makes the answer of them.

    What a rater that is not a pass (the shot, the chips) hands :func:`grade_pending`, so that
    several raters share one evaluation of the system.

    Attributes:
        rows: (N, n_inputs) unclipped input rows to grade (N may be 0).
        finish: The answer from the rows' grades (N,) (NaN where nothing fired).
    """

    rows: FloatArray
    finish: Callable[[FloatArray], Any]


def grade_pending(pending: Sequence[Pending], grades: Callable[[FloatArray], FloatArray]) -> list[Any]:
    """Each pending rater's answer, every row graded in one evaluation (none when there is no row).

    Rows are graded independently, so the answers are those of one evaluation each.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.model import PAPER
        >>> paper = fuzzypass.load_system("paper")
        >>> rows = np.array([[11.0, 3, 2, 3], [5.0, 0, 0, 0]])
        >>> out = lambda g: g.tolist()
        >>> grade_pending([Pending(rows[:1], out), Pending(rows[1:], out), Pending(rows[:0], out)],
        ...               lambda x: PAPER.grades(paper, x).round(2))
        [[14.64], [19.73], []]
    """
    if not pending:
        return []
    sizes = [p.rows.shape[0] for p in pending]
    g = grades(np.concatenate([p.rows for p in pending])) if sum(sizes) else np.empty(0)
    ends = np.cumsum([0, *sizes]).tolist()
    return [p.finish(g[lo:hi]) for p, lo, hi in zip(pending, ends, ends[1:], strict=False)]


def robust_pick(g: FloatArray) -> IndexArray:
    """(N,) the row of grades ``g`` ``(K, N)`` that gives each candidate's robust grade.

    Row 0 is the nominal physics, rows ``1..K-1`` (``K >= 2``) the corners: the grade is the
    better corner's, never above the nominal one (row 0 on a tie, else the first better corner).
    The robust rating of :mod:`fuzzypass.physics.ranges`; ``g`` holds no NaN (``-inf`` for
    nothing fired).

    Example:
        >>> robust_pick(np.array([[5.0, 5.0, 2.0], [3.0, 6.0, 1.0], [4.0, 7.0, 3.0]]))
        array([2, 0, 0])
    """
    best = 1 + np.argmax(g[1:], axis=0)  # the kinder corner, the first on a tie
    kept = g[0] <= np.take_along_axis(g, best[None], axis=0)[0]
    return np.where(kept, 0, best)


def _disks(centre: FloatArray, radius: FloatArray) -> FloatArray:
    """(S, n, 3): centre x, centre y, radius."""
    disks = np.empty((*radius.shape, 3))
    disks[..., :2] = centre
    disks[..., 2] = radius
    return disks


_RANGES: dict[int, tuple[weakref.ref[PassSystem], FloatArray]] = {}
_RANGES_LOCK = threading.Lock()


def input_ranges(system: PassSystem) -> FloatArray:
    """(n_inputs, 2) the universes of a system's inputs, read once per system (a read-only array).

    A type-2 system's universes are those of its inputs (the upper sets' variables).

    A system is immutable, so its ranges are kept by its identity while it lives (every plan
    clips its candidates' inputs to them).

    Example:
        >>> import fuzzypass
        >>> paper = fuzzypass.load_system("paper")
        >>> input_ranges(paper).tolist(), input_ranges(paper) is input_ranges(paper)
        ([[0.0, 18.0], [0.0, 6.0], [0.0, 6.0], [0.0, 18.0]], True)
    """
    item = _RANGES.get(id(system))
    if item is not None and item[0]() is system:
        return item[1]
    ranges = np.array([v.range for v in system.inputs], dtype=float)
    ranges.flags.writeable = False
    with _RANGES_LOCK:  # the server plans on threads
        if len(_RANGES) > 256:
            for key in [k for k, (ref, _) in _RANGES.items() if ref() is None]:
                del _RANGES[key]
        _RANGES[id(system)] = (weakref.ref(system), ranges)
    return ranges


def compat_refusal(system: PassSystem, compat: str) -> str | None:
    """Why ``system`` cannot be evaluated in the ``compat`` conventions (``None``: it can).

    Example:
        >>> from fuzzypass.fuzzy import load_pass_system
        >>> compat_refusal(load_pass_system("paper"), "octave") is None
        True
        >>> print(compat_refusal(load_pass_system("paper-type2"), "octave"))  # doctest: +ELLIPSIS
        'pass_type2' is an interval type-2 system, evaluated in MATLAB's conventions only: compat 'octave' ...
    """
    if isinstance(system, Type2System) and compat != "matlab":
        return (
            f"{system.name!r} is an interval type-2 system, evaluated in MATLAB's conventions only: "
            f"compat {compat!r} is refused"
        )
    return None


def type1_form(system: PassSystem) -> FuzzySystem:
    """The system itself (type-1), or the system of a type-2 system's upper sets (its rules and operators).

    Example:
        >>> from fuzzypass.fuzzy import load_pass_system
        >>> type1_form(load_pass_system("paper-type2")).rules == load_pass_system("paper").rules
        True
    """
    return system.upper if isinstance(system, Type2System) else system


def system_outputs(
    system: PassSystem, rows: FloatArray, compat: str = "matlab", jobs: int | None = None
) -> FloatArray:
    """The outputs (N, n_outputs) of ``system`` for input rows (N, n_inputs), in one evaluation.

    Type-1: :func:`fuzzypass.fuzzy.infer` (a batch of :data:`~fuzzypass.parallel.MIN_THREAD_ROWS`
    rows or more on ``jobs`` threads, :func:`~fuzzypass.parallel.evaluate_rows`); type-2: the
    crisp outputs of :func:`fuzzypass.fuzzy.type2.evaluate` (big batches on threads,
    :func:`~fuzzypass.fuzzy.type2.evaluate_threaded`). A row gets the same bits alone, in any
    batch and on threads (the type reduction sums in point order:
    :func:`~fuzzypass.fuzzy.type_reduction.interval_ends`), so plans do not depend on batching.

    Raises:
        ValueError: A type-2 system with ``compat`` other than ``"matlab"``.

    Example:
        >>> from fuzzypass.fuzzy import load_pass_system
        >>> x = np.array([[11.0, 3, 2, 3]])
        >>> [system_outputs(load_pass_system(n), x).round(4).tolist() for n in ("paper", "paper-type2")]
        [[[14.6374]], [[14.6936]]]
    """
    threaded = rows.shape[0] >= MIN_THREAD_ROWS and jobs != 1
    if isinstance(system, Type2System):
        problem = compat_refusal(system, compat)
        if problem is not None:
            raise ValueError(problem)
        return evaluate_threaded(system, rows, resolve_jobs(jobs) if threaded else 1)
    if threaded:
        return evaluate_rows(system, rows, compat=compat, jobs=jobs)
    out: FloatArray = infer(system, rows, compat=compat).outputs
    return out

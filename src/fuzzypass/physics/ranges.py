"""Physics given as an interval: the nominal realistic physics, and ``[low, high]`` for some parameters.

Real fields and opponents differ: the rolling deceleration is 0.26-0.40 m/s^2 from carpet to
carpet, sliding 2.8-3.9, ``k_switch`` 0.64-0.70; the league's robots reach 2.2-3.2 m/s and
accelerate at 1.5-3.5 m/s^2. A :class:`PhysicsRange` says so: it *is* a
:class:`~fuzzypass.physics.RealisticPhysics` (its fields are the nominal, middle values, and
everything that is not told about intervals - the judge, the simulator, the reach region, the
kick - runs with them) and it carries an interval for any of the keys ``--physics-param`` takes
(:data:`KEYS`). The planner rates each candidate pass at the nominal physics and at the
interval's :attr:`~PhysicsRange.corners`, and keeps the better corner's grade, never above the
nominal one (:mod:`fuzzypass.model`'s ``rate``); see "The robust rating" below.

The scene file's ``"physics"`` object takes it as ``"interval"``, keyed like ``--physics-param``
(:func:`physics_from_dict`)::

    "physics": {"model": "realistic", "ball": {"acc_roll": -0.33},
                "interval": {"ball.acc_roll": [-0.40, -0.26], "opponent.v_max": [2.2, 3.2]}}

Each end is checked as the parameter itself is (a deceleration is negative, a speed positive,
...), ``low <= high``, and the nominal value must lie inside; a key with an interval that the
object does not set takes the interval's middle as its nominal value.

The robust rating
-----------------
Under a range a candidate is rated at the nominal physics and at (at most) two *corners*, each a
plain :class:`~fuzzypass.physics.RealisticPhysics`:

- the slowest carpet and the fastest one: every ball key (:data:`BALL_KEYS`: the two
  decelerations, ``k_switch``, ``v_receive``, ``v_kick_max``) at its low end, and every one at
  its high end. Each corner rates a pass as the judge plays it there: the passer kicks for the
  ball it has (that corner's kick speed). A carpet's effect on a pass goes either way: on a
  faster-rolling carpet the kick that arrives at ``v_receive`` is softer and slower on the way
  (short passes are more dangerous there), while a capped long kick is slower on the slow one;
- with the opponents at their fast end in both: the highest ``opponent.v_max`` and
  ``opponent.a_max`` (and ``robot.*``, which time the opponents when they have no limits of their
  own), the largest radii (a robot touches sooner) and the lowest ``delay_opponent``.

The candidate's grade is its grade at the *kinder* corner (the higher of the two), but never
above its nominal grade: ``min(nominal, max(corners))`` (:func:`fuzzypass.analysis.robust_pick`;
with one corner, when no ball key has an interval, the lower of the two). So a range never makes
a pass look better than the middle of it, the opponents count at their worst, and the carpet at
the end that suits the pass.

Why the opponents' fast end: an opponent's time to any point only shrinks as it gets faster,
reacts sooner or touches sooner, so every danger ``3 t_ball / t_opponent`` is at least as high at
the fast end, for every candidate (a test checks it with the paper's system). Why the kinder
carpet rather than the least of all three grades: the least punishes every pass for two opposite
worst cases that cannot both hold on one field, and it gives away gain where the opponents are
slow. Measured with the system tuned across the range under each rule on 1,000 Division A scenes
(seed 3033), judged at both ends of the range (the README's judges): the least of the three with
its system completed 88.2% and 96.5% of the passes and gained 0.906 and 1.249 m a pass; this rule
with ``pass_tuned_range.fis`` 82.1% and 95.7%, 0.719 and 1.347 m; the paper's physics with
``pass_tuned.fis`` 79.0% and 92.5%, 0.543 and 1.281 m (the README has fresh scenes). On 200
random Division A scenes (58,068 rated candidates) the robust grade of ``pass_tuned_range.fis``
is the nominal one (or a tie) for 54.3% of them, the slow carpet's for 43.1% and the fast
carpet's for 2.6%, and above the least of the three for 41.1% (``python
scripts/robust_comparison.py --corners`` counts these for every shipped system).

Why each corner kicks for its own ball rather than at the nominal kick speed: that is how the
judge plays a pass, and it rates better. Measured while the rating was the least of the three
grades, with ``pass_tuned_realistic.fis`` on the README's 500 scenes: rating the corners with
the nominal kick running on the corner's carpet instead completed 91.0% and 97.2% of the passes
and gained 0.632 and 0.865 m a pass, against 91.3% and 97.3%, 0.712 and 0.942 m with each
corner's own kick.

What stays nominal: the kick the plan gives (its speed is chosen for the nominal ball: the
plan's ``kick_speed``, ``ball_time`` and ``receive_speed`` are the nominal's) and the reach
region: the receiver assumes the nominal ball, and runs to a pass point it reaches in time for
the nominal kick (the region is not searched again at the corners: that search is most of a
realistic plan's cost). ``delay_receiver`` (and
``robot.*`` once the opponents have their own limits) only move the receiver, so an interval on
them is carried but does not change the grades. A range whose intervals are all points has no
corners, and its plans are its nominal physics' bit for bit.

Example:
    >>> r = PhysicsRange.from_params({}, {"ball.acc_roll": [-0.40, -0.26], "opponent.v_max": [2.2, 3.2]})
    >>> r.ball.acc_roll, r.opponent_robot.v_max, r.intervals["ball.acc_roll"]
    (-0.33, 2.7, (-0.4, -0.26))
    >>> [(c.ball.acc_roll, c.opponent_robot.v_max) for c in r.corners]
    [(-0.4, 3.2), (-0.26, 3.2)]
    >>> r.to_dict()["interval"]
    {'ball.acc_roll': [-0.4, -0.26], 'opponent.v_max': [2.2, 3.2]}
    >>> PhysicsRange.from_params({}, {"ball.acc_roll": [0.26, 0.40]})
    Traceback (most recent call last):
    ...
    fuzzypass.world.ScenarioError: interval.ball.acc_roll[0]: 0.26 must be negative (a deceleration in m/s^2)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

from fuzzypass.physics.models import Physics, RealisticPhysics
from fuzzypass.physics.models import physics_from_dict as _point_physics_from_dict
from fuzzypass.physics.motion import BallModel, RobotModel
from fuzzypass.validation import ScenarioError, json_object, number, show

__all__ = [
    "BALL_KEYS",
    "KEYS",
    "LEAGUE_RANGE",
    "PhysicsRange",
    "corners_of",
    "physics_from_dict",
    "value_of",
    "with_values",
]

KEYS: tuple[str, ...] = (
    *(f"ball.{k}" for k in BallModel.FIELDS),
    *(f"robot.{k}" for k in RobotModel.FIELDS),
    *(f"opponent.{k}" for k in RobotModel.FIELDS),
    *RealisticPhysics.SCALARS,
)
"""The keys a parameter (and an interval) is named by: those of ``--physics-param``."""

BALL_KEYS: tuple[str, ...] = ("ball.acc_slide", "ball.acc_roll", "ball.k_switch", "v_receive", "v_kick_max")
"""The ball's and the kick's keys: all at their low ends in one corner, all at their high ends in another."""

LEAGUE_RANGE: Mapping[str, tuple[float, float]] = MappingProxyType(
    {
        "ball.acc_roll": (-0.40, -0.26),
        "ball.acc_slide": (-3.9, -2.8),
        "ball.k_switch": (0.64, 0.70),
        "opponent.v_max": (2.2, 3.2),
        "opponent.a_max": (1.5, 3.5),
        "delay_opponent": (0.15, 0.25),
    }
)
"""The league's spread of fields and opponents (teams' configuration files and TIGERs' bot-parameter
database, 2025; README, "Planning while the physics is uncertain"): ``PhysicsRange.from_params({},
LEAGUE_RANGE)`` plans across it."""

_FAST_LOW = ("delay_opponent",)
"""Keys whose low end is the opponents' fast end (every other key but the receiver's: the high end)."""
_RECEIVER = ("delay_receiver",)
"""Keys that only move the receiver: nominal at the corners (the reach region is the nominal's)."""


def value_of(physics: RealisticPhysics, key: str) -> float:
    """The value of parameter ``key`` (:data:`KEYS`) in ``physics`` (``opponent.*``: the opponents' robot).

    Example:
        >>> value_of(RealisticPhysics(), "ball.acc_roll"), value_of(RealisticPhysics(), "opponent.v_max")
        (-0.35, 2.0)
    """
    group, _, leaf = key.rpartition(".")
    if group == "ball":
        return float(getattr(physics.ball, leaf))
    if group == "robot":
        return float(getattr(physics.robot, leaf))
    if group == "opponent":
        return float(getattr(physics.opponent_robot, leaf))
    return float(getattr(physics, leaf))


def with_values(
    physics: RealisticPhysics, values: Mapping[str, object], path: str = "physics"
) -> RealisticPhysics:
    """``physics`` (its nominal values) with parameters set by key; a plain :class:`RealisticPhysics`.

    An ``opponent.*`` key makes the opponents' limits their own; one left unset is then ours (as
    in the scene file and ``--physics-param``).

    Raises:
        ScenarioError: An unknown key or a bad value, its path under ``path``.

    Example:
        >>> p = with_values(RealisticPhysics(), {"robot.a_max": 2.0, "opponent.v_max": 3.2})
        >>> p.robot, p.opponent
        (RobotModel(a_max=2.0, v_max=2.0), RobotModel(a_max=2.0, v_max=3.2))
    """
    obj: dict[str, Any] = RealisticPhysics.to_dict(physics)
    for key, value in values.items():
        if key not in KEYS:
            raise ScenarioError(f"{path}.{key}".lstrip("."), f"unknown key (known: {', '.join(KEYS)})")
        group, _, leaf = key.rpartition(".")
        node = obj if not group else obj.setdefault(group, {})
        node[leaf] = value
    try:
        return RealisticPhysics.from_dict(obj, path or "physics")
    except ScenarioError as exc:
        if path:
            raise
        raise ScenarioError(exc.path.removeprefix("physics."), exc.problem) from None


def _explicit(obj: Mapping[str, Any], key: str) -> bool:
    """Whether the scene file's physics object sets ``key`` itself."""
    group, _, leaf = key.rpartition(".")
    if not group:
        return key in obj
    node = obj.get(group)
    return isinstance(node, Mapping) and leaf in node


def _end(value: object, path: str) -> float:
    return number(value, path) + 0.0


def _middle(low: float, high: float) -> float:
    """The middle of ``[low, high]`` to 12 digits (``-3.35``, not ``-3.3499999999999996``), inside it."""
    return min(max(float(f"{(low + high) / 2.0:.12g}"), low), high)


def _pairs(interval: Mapping[str, object], path: str) -> dict[str, tuple[float, float]]:
    """``{key: [low, high]}`` as finite pairs of known keys, ``low <= high``; errors name the key."""
    out: dict[str, tuple[float, float]] = {}
    for key, pair in interval.items():
        where = f"{path}.{key}"
        if key not in KEYS:
            raise ScenarioError(where, f"unknown key (known: {', '.join(KEYS)})")
        if isinstance(pair, str | bytes) or not isinstance(pair, Sequence) or len(pair) != 2:
            raise ScenarioError(where, f"expected [low, high], got {show(pair)}")
        low, high = _end(pair[0], f"{where}[0]"), _end(pair[1], f"{where}[1]")
        if not low <= high:
            raise ScenarioError(where, f"the low end {low:g} is above the high end {high:g}")
        out[key] = (low, high)
    return out


def _check_ends(physics: RealisticPhysics, pairs: Mapping[str, tuple[float, float]]) -> None:
    """Each end a valid value of its parameter (set alone on ``physics``), errors as ``interval.KEY[i]``."""
    for key, ends in pairs.items():
        for i, end in enumerate(ends):
            try:
                with_values(physics, {key: end}, "")
            except ScenarioError as exc:
                raise ScenarioError(f"interval.{key}[{i}]", exc.problem) from None


@dataclasses.dataclass(frozen=True)
class PhysicsRange(RealisticPhysics):
    """Realistic physics with intervals: its fields are the nominal values, :attr:`interval` the ranges.

    Build one with :meth:`of` (a nominal physics and intervals by key), :meth:`from_params`
    (``--physics-param``'s values and intervals by key, as an estimator writes them) or the scene
    file's object (:func:`physics_from_dict`). Used where a plain
    :class:`~fuzzypass.physics.RealisticPhysics` is expected it is its nominal physics.

    Attributes:
        interval: ``(key, low, high)`` for each key with an interval, in the order of :data:`KEYS`
            (checked: a known key once, finite ends, ``low <= high``, each end a valid value of
            its parameter, the nominal value inside).

    Raises:
        ScenarioError: Naming the key (``interval.ball.acc_roll: ...``).

    Example:
        >>> r = PhysicsRange.of(RealisticPhysics(), {"delay_opponent": (0.15, 0.25)})
        >>> [c.delay_opponent for c in r.corners], r.nominal == RealisticPhysics()
        ([0.15], True)
        >>> PhysicsRange.of(RealisticPhysics(), {"delay_opponent": (0.25, 0.3)})  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: interval.delay_opponent: [0.25, 0.3] does not hold the nominal ... 0.2
    """

    interval: tuple[tuple[str, float, float], ...] = ()

    def __post_init__(self) -> None:
        super().__post_init__()
        given: dict[str, object] = {}
        for item in self.interval:
            if not (isinstance(item, tuple | list) and len(item) == 3 and isinstance(item[0], str)):
                raise ScenarioError("interval", f"expected (key, low, high) triples, got {item!r}")
            if item[0] in given:
                raise ScenarioError(f"interval.{item[0]}", "given twice")
            given[item[0]] = item[1:]
        pairs = _pairs(given, "interval")
        nominal = self.nominal
        _check_ends(nominal, pairs)
        checked = []
        for key in KEYS:
            if key not in pairs:
                continue
            low, high = pairs[key]
            v = value_of(nominal, key)
            if not low <= v <= high:
                raise ScenarioError(
                    f"interval.{key}", f"[{low:g}, {high:g}] does not hold the nominal value {v:g}"
                )
            checked.append((key, low, high))
        object.__setattr__(self, "interval", tuple(checked))
        try:
            corners = self._ends()
        except ScenarioError as exc:
            raise ScenarioError("interval", f"the ends together are no physics: {exc}") from None
        object.__setattr__(self, "_corners", corners)

    @property
    def nominal(self) -> RealisticPhysics:
        """The nominal physics alone: a plain :class:`~fuzzypass.physics.RealisticPhysics` of these values."""
        names = [f.name for f in dataclasses.fields(RealisticPhysics)]
        return RealisticPhysics(**{n: getattr(self, n) for n in names})

    @property
    def intervals(self) -> dict[str, tuple[float, float]]:
        """The intervals by key: ``{"ball.acc_roll": (-0.4, -0.26), ...}``."""
        return {key: (low, high) for key, low, high in self.interval}

    @property
    def corners(self) -> tuple[RealisticPhysics, ...]:
        """The ends the robust rating grades at besides the nominal physics (module docstring).

        At most two, each a plain :class:`~fuzzypass.physics.RealisticPhysics`, none equal to the
        nominal physics or to each other: none when every interval is a point.
        """
        corners: tuple[RealisticPhysics, ...] = self.__dict__["_corners"]
        return corners

    def _ends(self) -> tuple[RealisticPhysics, ...]:
        ranges = self.intervals
        fast = {
            k: (lo if k in _FAST_LOW else hi)
            for k, (lo, hi) in ranges.items()
            if k not in BALL_KEYS and k not in _RECEIVER
        }
        ball = [k for k in ranges if k in BALL_KEYS]
        nominal = self.nominal
        out: list[RealisticPhysics] = []
        for end in (0, 1) if ball else (0,):
            corner = with_values(nominal, {**fast, **{k: ranges[k][end] for k in ball}}, "")
            if corner != nominal and corner not in out:
                out.append(corner)
        return tuple(out)

    @classmethod
    def of(cls, nominal: RealisticPhysics, interval: Mapping[str, Sequence[float]]) -> PhysicsRange:
        """The nominal physics ``nominal`` with intervals ``{key: (low, high)}`` (:data:`KEYS`).

        Raises:
            ScenarioError: A bad key or interval, naming it.
        """
        names = [f.name for f in dataclasses.fields(RealisticPhysics)]
        items = [(key, low, high) for key, (low, high) in _pairs(interval, "interval").items()]
        return cls(**{n: getattr(nominal, n) for n in names}, interval=tuple(items))

    @classmethod
    def from_params(
        cls,
        params: Mapping[str, float],
        interval: Mapping[str, Sequence[float]],
        base: RealisticPhysics | None = None,
    ) -> PhysicsRange:
        """A range from values and intervals keyed like ``--physics-param`` (an estimator's two dicts).

        Args:
            params: Nominal values by key, on top of ``base``; a key with an interval that is not
                here takes the interval's middle.
            interval: ``{key: [low, high]}``.
            base: The physics the values are set on (the defaults when ``None``; a range's own
                intervals are dropped: only ``interval`` counts).

        Raises:
            ScenarioError: A bad key, value or interval, naming it.

        Example:
            >>> r = PhysicsRange.from_params({"opponent.v_max": 3.0}, {"opponent.v_max": [2.2, 3.2],
            ...                               "delay_opponent": [0.15, 0.25]})
            >>> r.opponent_robot.v_max, r.delay_opponent, len(r.corners)
            (3.0, 0.2, 1)
        """
        start = RealisticPhysics() if base is None else base
        pairs = _pairs(interval, "interval")
        _check_ends(start, pairs)
        values: dict[str, object] = {k: _middle(lo, hi) for k, (lo, hi) in pairs.items() if k not in params}
        nominal = with_values(start, {**params, **values}, "")
        return cls.of(nominal, interval)

    def to_dict(self) -> dict[str, Any]:
        """The scene file's ``physics`` object: every nominal parameter and ``"interval"``.

        Example:
            >>> PhysicsRange.of(RealisticPhysics(), {"delay_opponent": [0.15, 0.25]}).to_dict()["interval"]
            {'delay_opponent': [0.15, 0.25]}
        """
        return {**super().to_dict(), "interval": {key: [low, high] for key, low, high in self.interval}}

    @classmethod
    def from_dict(cls, obj: object, path: str = "physics") -> PhysicsRange:
        """Read a realistic ``physics`` object with an ``"interval"`` object (keys as :data:`KEYS`).

        Raises:
            ScenarioError: A bad parameter or interval, by its path (``physics.interval.robot.v_max``).

        Example:
            >>> r = PhysicsRange.from_dict({"interval": {"ball.k_switch": [0.64, 0.70]}})
            >>> r.ball.k_switch, [c.ball.k_switch for c in r.corners]
            (0.67, [0.64, 0.7])
        """
        top = dict(
            json_object(obj, path, optional=("model", "ball", "robot", *cls.SCALARS, "opponent", "interval"))
        )
        raw = json_object(top.pop("interval", {}), f"{path}.interval", optional=KEYS)
        nominal = RealisticPhysics.from_dict(top, path)
        try:
            pairs = _pairs(raw, "interval")
            _check_ends(nominal, pairs)
            middles = {k: _middle(lo, hi) for k, (lo, hi) in pairs.items() if not _explicit(top, k)}
            if middles:
                nominal = with_values(nominal, middles, "")
            return cls.of(nominal, pairs)
        except ScenarioError as exc:
            raise ScenarioError(f"{path}.{exc.path}", exc.problem) from None


def corners_of(physics: Physics) -> tuple[RealisticPhysics, ...]:
    """The corners a plan under ``physics`` also rates at: :attr:`PhysicsRange.corners`, else none.

    Example:
        >>> r = PhysicsRange.from_params({}, {"robot.v_max": [2, 3]})
        >>> corners_of(RealisticPhysics()), len(corners_of(r))
        ((), 1)
    """
    return physics.corners if isinstance(physics, PhysicsRange) else ()


def physics_from_dict(obj: object, path: str = "physics") -> Physics:
    """Read the scene file's ``physics`` object; a realistic one with ``"interval"``: a :class:`PhysicsRange`.

    Without ``"interval"`` it is :func:`fuzzypass.physics.models.physics_from_dict`'s answer.

    Raises:
        ScenarioError: For a missing or unknown ``model``, an unknown key or a bad value, naming it.

    Example:
        >>> type(physics_from_dict({"model": "realistic"})).__name__
        'RealisticPhysics'
        >>> physics_from_dict({"model": "realistic", "interval": {"robot.v_max": [2, 3]}}).intervals
        {'robot.v_max': (2.0, 3.0)}
        >>> physics_from_dict({"model": "paper", "interval": {}})
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: physics.interval: unknown key (allowed: model)
    """
    if isinstance(obj, dict) and "interval" in obj and obj.get("model") == RealisticPhysics.name:
        return PhysicsRange.from_dict(obj, path)
    return _point_physics_from_dict(obj, path)

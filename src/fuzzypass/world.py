"""The world: fields, speeds, scenarios (who stands where) and random positions.

Units are metres and seconds; the origin is the centre of the field and ``+x``
points at the opponent goal, centred at ``(length / 2, 0)``. "Our" team attacks
``+x``; the other team is the opponents. See ``docs/pass-model.md`` ("World"
and "Scenario file").

A :class:`Scenario` is immutable and always valid: every way of building one
(the constructor, :meth:`Scenario.from_json`, :meth:`Scenario.with_position`, ...)
checks it and raises :class:`ScenarioError`, whose message starts with the
JSON path of the offending field.

    >>> s = Scenario.from_json('''
    ... {"field": "paper",
    ...  "team": [{"id": 1, "x": -4.0, "y": 0.5}, {"id": 2, "x": 1.0, "y": 2.0}],
    ...  "opponents": [{"id": 1, "x": 3.0, "y": -1.0}],
    ...  "possessor": 1}''')
    >>> s.possessor_xy, s.speeds.k, s.field.goal
    (array([-4. ,  0.5]), 3.0, array([7.5, 0. ]))
    >>> s.with_position("team", 2, 9.0, 0.0)
    Traceback (most recent call last):
    ...
    fuzzypass.world.ScenarioError: team[1].x: 9.0 is outside the field (|x| <= 7.5)
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, Literal, TypeAlias, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzypass.geometry import inside_field

__all__ = [
    "BALL_RADIUS",
    "CUSTOM_MAX_PLAYERS",
    "DEFAULT_PRESET",
    "FIELD_PRESETS",
    "MIN_PLAYERS",
    "ROBOT_RADIUS",
    "Field",
    "Preset",
    "Scenario",
    "ScenarioError",
    "SceneBatch",
    "Side",
    "Speeds",
    "get_preset",
    "random_scenario",
    "random_scenes",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]
Side: TypeAlias = Literal["team", "opponents"]
_T = TypeVar("_T")

ROBOT_RADIUS = 0.09
"""Robot radius in metres (SSL maximum robot diameter 0.18 m)."""
BALL_RADIUS = 0.0215
"""Ball radius in metres (SSL golf ball)."""
CUSTOM_MAX_PLAYERS = 11
"""Maximum players per side on a custom (non-preset) field."""
MIN_PLAYERS = 2
"""Fewest players per side :func:`random_scenario` places (a passer and a receiver)."""
DEFAULT_PRESET = "paper"
"""The field used when a scenario file names none."""

_MAX_ID = 2**31 - 1


class ScenarioError(ValueError):
    """An invalid scenario: ``str(error)`` is ``"<path>: <problem>"``.

    Attributes:
        path: JSON path of the offending field, e.g. ``"team[2].x"``; ``"json"``
            for unparsable text.
        problem: What is wrong, quoting the value.

    Example:
        >>> str(ScenarioError("team[2].x", "nan is not a finite number"))
        'team[2].x: nan is not a finite number'
    """

    def __init__(self, path: str, problem: str) -> None:
        super().__init__(path, problem)
        self.path = path
        self.problem = problem

    def __str__(self) -> str:
        return f"{self.path}: {self.problem}"


def _show(value: object) -> str:
    """A value as it would appear in the JSON file (``true``, ``"3"``, ``NaN``)."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _number(value: object, path: str) -> float:
    """A finite JSON number (int or float, not bool) as a float."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise ScenarioError(path, f"expected a number, got {_show(value)}")
    x = float(value)
    if not math.isfinite(x):
        raise ScenarioError(path, f"{x} is not a finite number")
    return x


#: Largest accepted field size (m) and speed (m/s): beyond this a value is a typo.
MAX_MAGNITUDE = 1000.0


def _positive(value: object, path: str) -> float:
    x = _number(value, path)
    if x <= 0.0:
        raise ScenarioError(path, f"{x} must be positive")
    if x > MAX_MAGNITUDE:
        raise ScenarioError(path, f"{x} is too large (at most {MAX_MAGNITUDE:g})")
    return x


def _integer(value: object, path: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ScenarioError(path, f"expected an integer, got {_show(value)}")
    i = int(value)
    if not 0 <= i <= _MAX_ID:
        raise ScenarioError(path, f"{i} is not an id in [0, {_MAX_ID}]")
    return i


@dataclasses.dataclass(frozen=True)
class Field:
    """A rectangular field centred at the origin, goal centred at ``(length / 2, 0)``.

    Attributes:
        length: Extent along ``x`` (towards the opponent goal), metres.
        width: Extent along ``y``, metres.
        goal_width: Width of the goal mouth, ``<= width``.

    Example:
        >>> f = Field(15, 10, 1.8)
        >>> f.goal, f.half_length, f.half_width
        (array([7.5, 0. ]), 7.5, 5.0)
        >>> f.contains([[7.5, -5.0], [7.6, 0.0]])
        array([ True, False])
        >>> Field(15, -1, 1.8)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: width: -1.0 must be positive
    """

    length: float
    width: float
    goal_width: float

    def __post_init__(self) -> None:
        for name in ("length", "width", "goal_width"):
            object.__setattr__(self, name, _positive(getattr(self, name), name))
        if self.goal_width > self.width:
            raise ScenarioError("goal_width", f"{self.goal_width} is wider than the field ({self.width})")

    @property
    def goal(self) -> FloatArray:
        """Centre of the opponent goal ``G = (length / 2, 0)``, shape ``(2,)``."""
        return np.array([0.5 * self.length, 0.0])

    @property
    def half_length(self) -> float:
        """``length / 2``: the goal lines are at ``x = +-half_length``."""
        return 0.5 * self.length

    @property
    def half_width(self) -> float:
        """``width / 2``: the touch lines are at ``y = +-half_width``."""
        return 0.5 * self.width

    def contains(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Whether points ``(..., 2)`` are on the field, keeping ``margin`` from the lines.

        The boundary is inside. Returns booleans of shape ``(...,)``.
        """
        return inside_field(points, self.length, self.width, margin)

    def to_dict(self) -> dict[str, float]:
        """The scenario file's custom-field object."""
        return {"length": self.length, "width": self.width, "goal_width": self.goal_width}


@dataclasses.dataclass(frozen=True)
class Preset:
    """A named field with its default and maximum number of players per side.

    Example:
        >>> p = FIELD_PRESETS["ssl-b"]
        >>> p.field, p.default_players, p.max_players
        (Field(length=9.0, width=6.0, goal_width=1.0), 6, 6)
    """

    name: str
    field: Field
    default_players: int
    max_players: int


FIELD_PRESETS: Mapping[str, Preset] = MappingProxyType(
    {
        p.name: p
        for p in (
            Preset("paper", Field(15.0, 10.0, 1.8), 5, 11),
            Preset("ssl-a", Field(12.0, 9.0, 1.8), 11, 11),
            Preset("ssl-b", Field(9.0, 6.0, 1.0), 6, 6),
        )
    }
)
"""The field presets of the pass model, by name (read-only)."""


def get_preset(name: str, path: str = "field") -> Preset:
    """The preset called ``name``.

    Raises:
        ScenarioError: At ``path``, for an unknown name.

    Example:
        >>> get_preset("ssl-a").field.length
        12.0
        >>> get_preset("ssl-c")
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: field: unknown preset "ssl-c" (known: paper, ssl-a, ssl-b)
    """
    try:
        return FIELD_PRESETS[name]
    except (KeyError, TypeError):
        known = ", ".join(FIELD_PRESETS)
        raise ScenarioError(path, f"unknown preset {_show(name)} (known: {known})") from None


@dataclasses.dataclass(frozen=True)
class Speeds:
    """Ball and robot speeds in m/s; the ball must be faster (``k > 1``).

    Example:
        >>> Speeds().k, Speeds(6.5, 2.0).k
        (3.0, 3.25)
        >>> Speeds(2.0, 2.0)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: ball: 2.0 is not faster than the robot (2.0), k must be > 1
    """

    ball: float = 6.0
    robot: float = 2.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "ball", _positive(self.ball, "ball"))
        object.__setattr__(self, "robot", _positive(self.robot, "robot"))
        if self.ball <= self.robot:
            raise ScenarioError(
                "ball",
                f"{self.ball} is not faster than the robot ({self.robot}), k must be > 1",
            )

    @property
    def k(self) -> float:
        """Ball speed over robot speed, ``Vb / Vp`` (the paper's 3)."""
        return self.ball / self.robot

    def to_dict(self) -> dict[str, float]:
        """The scenario file's ``speeds`` object."""
        return {"ball": self.ball, "robot": self.robot}


def _readonly_ids(value: ArrayLike, path: str) -> IntArray:
    arr = np.asarray(value)
    if arr.size == 0:
        arr = arr.reshape(0)
    elif arr.dtype.kind not in "iu" or arr.ndim != 1:
        raise ScenarioError(path, f"ids must be a 1-D integer array, got {arr.dtype} {arr.shape}")
    out = np.array(arr, dtype=np.int64)
    out.flags.writeable = False
    return out


def _readonly_xy(value: ArrayLike, n: int, path: str) -> FloatArray:
    arr = np.array(value, dtype=np.float64)
    if arr.size == 0:
        arr = arr.reshape(0, 2)
    if arr.shape != (n, 2):
        raise ScenarioError(path, f"positions must have shape ({n}, 2), got {arr.shape}")
    arr.flags.writeable = False
    return arr


def _check_side(side: str, ids: IntArray, xy: FloatArray, fld: Field, limit: int, why: str) -> None:
    if len(ids) > limit:
        raise ScenarioError(side, f"{len(ids)} players, more than the maximum {limit} {why}")
    seen: dict[int, int] = {}
    for i, rid in enumerate(ids.tolist()):
        if not 0 <= rid <= _MAX_ID:
            raise ScenarioError(f"{side}[{i}].id", f"{rid} is not an id in [0, {_MAX_ID}]")
        if rid in seen:
            raise ScenarioError(f"{side}[{i}].id", f"duplicate id {rid} (also {side}[{seen[rid]}].id)")
        seen[rid] = i
    bounds = (fld.half_length, fld.half_width)
    for axis, name in enumerate("xy"):
        col = xy[:, axis]
        bad = ~np.isfinite(col) | (np.abs(col) > bounds[axis])
        if bad.any():
            i = int(np.argmax(bad))
            v = float(col[i])
            problem = (
                f"{v} is not a finite number"
                if not math.isfinite(v)
                else f"{v} is outside the field (|{name}| <= {bounds[axis]:g})"
            )
            raise ScenarioError(f"{side}[{i}].{name}", problem)


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class Scenario:
    """Who stands where: a field, speeds, both teams and the ball holder.

    Arrays are copied and made read-only, so a scenario never changes; the
    ``with_*`` methods return new ones. Construction validates everything
    (see :class:`ScenarioError`); paths name rows in ``team`` / ``opponents``
    in array order, as in the scenario file.

    Attributes:
        field: The field.
        team_ids: Our robots' ids, int array ``(n,)``, unique.
        team_xy: Our robots' positions, float array ``(n, 2)``, on the field.
        opponent_ids: Opponents' ids, ``(m,)`` (``m`` may be 0), unique.
        opponent_xy: Opponents' positions, ``(m, 2)``, on the field.
        possessor: Id of our robot holding the ball.
        speeds: Ball and robot speeds.
        preset: Name of the field preset, or ``None`` for a custom field
            (then at most :data:`CUSTOM_MAX_PLAYERS` per side).
        robot_radius: Robot radius in metres (not part of the file format).

    Example:
        >>> s = Scenario(field=Field(9, 6, 1), team_ids=[1, 2], team_xy=[[0, 0], [1, 1]],
        ...              opponent_ids=[], opponent_xy=[], possessor=2)
        >>> s.possessor_xy, s.receivers
        (array([1., 1.]), (array([1]), array([[0., 0.]])))
        >>> s.with_possessor(1).with_position("opponents", 7, 0, 0)
        Traceback (most recent call last):
        ...
        fuzzypass.world.ScenarioError: opponents: no robot with id 7
    """

    field: Field
    team_ids: IntArray
    team_xy: FloatArray
    opponent_ids: IntArray
    opponent_xy: FloatArray
    possessor: int
    speeds: Speeds = Speeds()
    preset: str | None = None
    robot_radius: float = ROBOT_RADIUS

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if not isinstance(self.field, Field):
            raise ScenarioError("field", f"expected a Field, got {self.field!r}")
        if not isinstance(self.speeds, Speeds):
            raise ScenarioError("speeds", f"expected Speeds, got {self.speeds!r}")
        set_(self, "robot_radius", _positive(self.robot_radius, "robot_radius"))
        if self.preset is None:
            limit, why = CUSTOM_MAX_PLAYERS, "on a custom field"
        else:
            p = get_preset(self.preset, "preset")
            if p.field != self.field:
                raise ScenarioError("field", f"{self.field} is not preset {self.preset!r}")
            limit, why = p.max_players, f"for field {self.preset!r}"
        team_ids = _readonly_ids(self.team_ids, "team")
        opp_ids = _readonly_ids(self.opponent_ids, "opponents")
        set_(self, "team_ids", team_ids)
        set_(self, "opponent_ids", opp_ids)
        set_(self, "team_xy", _readonly_xy(self.team_xy, len(team_ids), "team"))
        set_(self, "opponent_xy", _readonly_xy(self.opponent_xy, len(opp_ids), "opponents"))
        _check_side("team", team_ids, self.team_xy, self.field, limit, why)
        _check_side("opponents", opp_ids, self.opponent_xy, self.field, limit, why)
        possessor = _integer(self.possessor, "possessor")
        set_(self, "possessor", possessor)
        if possessor not in team_ids.tolist():
            raise ScenarioError("possessor", f"{possessor} is not the id of a team robot {team_ids.tolist()}")
        if len(team_ids) < 2:
            raise ScenarioError("team", f"no teammate to pass to (only the possessor {possessor})")

    # -- equality: arrays compare by value --------------------------------------------

    def _key(self) -> tuple[object, ...]:
        return (
            self.field,
            self.speeds,
            tuple(self.team_ids.tolist()),
            tuple(self.team_xy.ravel().tolist()),
            tuple(self.opponent_ids.tolist()),
            tuple(self.opponent_xy.ravel().tolist()),
            self.possessor,
            self.preset,
            self.robot_radius,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    # -- convenience ---------------------------------------------------------------------

    @property
    def max_players(self) -> int:
        """Most players allowed per side on this field."""
        if self.preset is None:
            return CUSTOM_MAX_PLAYERS
        return FIELD_PRESETS[self.preset].max_players

    @property
    def possessor_index(self) -> int:
        """Row of the possessor in ``team_ids`` / ``team_xy``."""
        return int(np.flatnonzero(self.team_ids == self.possessor)[0])

    @property
    def possessor_xy(self) -> FloatArray:
        """Position of the ball holder ``A``, shape ``(2,)`` (read-only)."""
        xy: FloatArray = self.team_xy[self.possessor_index]
        return xy

    @property
    def receivers(self) -> tuple[IntArray, FloatArray]:
        """Ids ``(n - 1,)`` and positions ``(n - 1, 2)`` of the teammates but the possessor."""
        mask = self.team_ids != self.possessor
        return self.team_ids[mask], self.team_xy[mask]

    def with_position(self, side: Side, robot_id: int, x: float, y: float) -> Scenario:
        """A copy with robot ``robot_id`` of ``side`` moved to ``(x, y)``.

        Raises:
            ScenarioError: For an unknown side or id, or a position off the field.
        """
        if side == "team":
            ids, xy = self.team_ids, self.team_xy
        elif side == "opponents":
            ids, xy = self.opponent_ids, self.opponent_xy
        else:
            raise ScenarioError("side", f"expected 'team' or 'opponents', got {side!r}")
        rows = np.flatnonzero(ids == robot_id)
        if len(rows) == 0:
            raise ScenarioError(side, f"no robot with id {_show(robot_id)}")
        new_xy = xy.copy()
        i = int(rows[0])
        new_xy[i, 0] = _number(x, f"{side}[{i}].x")
        new_xy[i, 1] = _number(y, f"{side}[{i}].y")
        if side == "team":
            return dataclasses.replace(self, team_xy=new_xy)
        return dataclasses.replace(self, opponent_xy=new_xy)

    def with_possessor(self, robot_id: int) -> Scenario:
        """A copy where team robot ``robot_id`` holds the ball."""
        return dataclasses.replace(self, possessor=robot_id)

    # -- scenario file ---------------------------------------------------------------

    @classmethod
    def from_json(cls, text: str) -> Scenario:
        """Parse a scenario file (see :meth:`from_dict`).

        Raises:
            ScenarioError: At path ``json`` for text that is not JSON (with line
                and column) or has a repeated key; else as :meth:`from_dict`.

        Example:
            >>> Scenario.from_json('{"team": [}')
            Traceback (most recent call last):
            ...
            fuzzypass.world.ScenarioError: json: line 1, column 11: Expecting value
        """
        try:
            obj = json.loads(text, object_pairs_hook=_no_duplicate_keys)
        except json.JSONDecodeError as e:
            raise ScenarioError("json", f"line {e.lineno}, column {e.colno}: {e.msg}") from None
        return cls.from_dict(obj)

    @classmethod
    def from_dict(cls, obj: object) -> Scenario:
        """Build a scenario from the parsed scenario file.

        The object has ``team``, ``opponents`` (lists of ``{"id", "x", "y"}``)
        and ``possessor``; ``field`` (a preset name or ``{"length", "width",
        "goal_width"}``, default ``"paper"``) and ``speeds`` (``{"ball",
        "robot"}``, each defaulting to :class:`Speeds`') are optional. Unknown
        keys are errors.

        Raises:
            ScenarioError: Naming the first problem found, by JSON path.

        Example:
            >>> Scenario.from_dict({"team": [{"id": 1, "x": 0, "y": True}],
            ...                     "opponents": [], "possessor": 1})
            Traceback (most recent call last):
            ...
            fuzzypass.world.ScenarioError: team[0].y: expected a number, got true
        """
        top = _object(
            obj,
            "scenario",
            required=("team", "opponents", "possessor"),
            optional=("field", "speeds"),
        )
        preset: str | None
        if "field" not in top:
            preset, fld = DEFAULT_PRESET, FIELD_PRESETS[DEFAULT_PRESET].field
        elif isinstance(top["field"], str):
            preset, fld = top["field"], get_preset(top["field"]).field
        elif isinstance(top["field"], dict):
            spec = _object(top["field"], "field", required=("length", "width", "goal_width"))
            preset, fld = None, _prefixed("field", lambda: Field(**spec))
        else:
            raise ScenarioError("field", f"expected a preset name or an object, got {_show(top['field'])}")
        speeds = Speeds()
        if "speeds" in top:
            spec = _object(top["speeds"], "speeds", optional=("ball", "robot"))
            speeds = _prefixed("speeds", lambda: Speeds(**spec))
        team_ids, team_xy = _players(top["team"], "team")
        opp_ids, opp_xy = _players(top["opponents"], "opponents")
        if isinstance(top["possessor"], bool) or not isinstance(top["possessor"], int):
            raise ScenarioError("possessor", f"expected an integer, got {_show(top['possessor'])}")
        return cls(
            field=fld,
            speeds=speeds,
            team_ids=np.array(team_ids, dtype=np.int64),
            team_xy=np.array(team_xy, dtype=np.float64),
            opponent_ids=np.array(opp_ids, dtype=np.int64),
            opponent_xy=np.array(opp_xy, dtype=np.float64),
            possessor=top["possessor"],
            preset=preset,
        )

    def to_dict(self) -> dict[str, Any]:
        """The scenario file as plain Python objects (``speeds`` always written).

        Example:
            >>> random_scenario(0, "ssl-b", players=2).to_dict()["field"]
            'ssl-b'
        """
        return {
            "field": self.preset if self.preset is not None else self.field.to_dict(),
            "speeds": self.speeds.to_dict(),
            "team": _rows(self.team_ids, self.team_xy),
            "opponents": _rows(self.opponent_ids, self.opponent_xy),
            "possessor": self.possessor,
        }

    def to_json(self, indent: int | None = 2) -> str:
        """The scenario file; ``Scenario.from_json(s.to_json()) == s``."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def _no_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ScenarioError("json", f"key {_show(key)} appears twice in an object")
        out[key] = value
    return out


def _object(
    obj: object, path: str, required: tuple[str, ...] = (), optional: tuple[str, ...] = ()
) -> dict[str, Any]:
    """Check a JSON object's keys: every required key present, no unknown key."""
    if not isinstance(obj, dict):
        raise ScenarioError(path, f"expected an object, got {_show(obj)}")
    prefix = "" if path == "scenario" else f"{path}."
    for key in obj:
        if key not in required and key not in optional:
            allowed = ", ".join((*required, *optional))
            raise ScenarioError(f"{prefix}{key}", f"unknown key (allowed: {allowed})")
    for key in required:
        if key not in obj:
            raise ScenarioError(f"{prefix}{key}", "missing")
    return obj


def _prefixed(path: str, build: Callable[[], _T]) -> _T:
    """Run ``build()``, putting ``path.`` in front of a :class:`ScenarioError`'s path."""
    try:
        return build()
    except ScenarioError as e:
        raise ScenarioError(f"{path}.{e.path}", e.problem) from None


def _players(obj: object, side: str) -> tuple[list[int], list[list[float]]]:
    if not isinstance(obj, list):
        raise ScenarioError(side, f"expected a list of players, got {_show(obj)}")
    ids: list[int] = []
    xy: list[list[float]] = []
    for i, entry in enumerate(obj):
        path = f"{side}[{i}]"
        player = _object(entry, path, required=("id", "x", "y"))
        ids.append(_integer(player["id"], f"{path}.id"))
        xy.append([_number(player["x"], f"{path}.x"), _number(player["y"], f"{path}.y")])
    return ids, xy


def _rows(ids: IntArray, xy: FloatArray) -> list[dict[str, float | int]]:
    return [{"id": i, "x": x, "y": y} for i, (x, y) in zip(ids.tolist(), xy.tolist(), strict=True)]


def random_scenario(
    seed_or_rng: int | np.random.Generator,
    preset: str | Field = DEFAULT_PRESET,
    players: int | None = None,
    *,
    speeds: Speeds | None = None,
) -> Scenario:
    """The paper's "Random positioning": both teams at uniformly random spots.

    Each side gets ``players`` robots with ids ``1..players``, all inside the
    field with a robot radius to spare, every pair at least two robot radii
    apart; the possessor is drawn uniformly from our team. Positions are drawn
    by rejection of whole configurations (batches of candidate scenes at once),
    so the result is exactly uniform over the non-overlapping configurations.

    Args:
        seed_or_rng: An int seed or a :class:`numpy.random.Generator`. The same
            seed gives the same scene.
        preset: A preset name, or a custom :class:`Field` (default 5, at most
            :data:`CUSTOM_MAX_PLAYERS` players per side).
        players: Robots per side, from :data:`MIN_PLAYERS` to the preset's
            maximum; the preset's default when ``None``.
        speeds: Ball and robot speeds (default :class:`Speeds`).

    Returns:
        A valid scenario.

    Raises:
        ScenarioError: For an unknown preset, a bad ``players``, or a field too
            small to hold the robots.

    Example:
        >>> s = random_scenario(7)
        >>> s.team_ids, s.opponent_ids.shape, s.possessor in s.team_ids
        (array([1, 2, 3, 4, 5]), (5,), True)
        >>> random_scenario(7) == s, random_scenario(8) == s
        (True, False)
    """
    if isinstance(seed_or_rng, np.random.Generator):
        rng = seed_or_rng
    elif isinstance(seed_or_rng, int | np.integer) and not isinstance(seed_or_rng, bool):
        rng = np.random.default_rng(int(seed_or_rng))
    else:
        raise TypeError(f"seed_or_rng must be an int or a numpy Generator, got {seed_or_rng!r}")
    name: str | None
    if isinstance(preset, Field):
        name, fld = None, preset
        default, limit = FIELD_PRESETS[DEFAULT_PRESET].default_players, CUSTOM_MAX_PLAYERS
    else:
        p = get_preset(preset, "preset")
        name, fld, default, limit = p.name, p.field, p.default_players, p.max_players
    n = default if players is None else players
    if isinstance(n, bool) or not isinstance(n, int | np.integer):
        raise ScenarioError("players", f"expected an integer, got {n!r}")
    if not MIN_PLAYERS <= n <= limit:
        raise ScenarioError("players", f"{n} is not in [{MIN_PLAYERS}, {limit}] for this field")
    n = int(n)
    xy = _non_overlapping(rng, fld, 2 * n, ROBOT_RADIUS)
    ids = np.arange(1, n + 1)
    return Scenario(
        field=fld,
        speeds=Speeds() if speeds is None else speeds,
        team_ids=ids,
        team_xy=xy[:n],
        opponent_ids=ids,
        opponent_xy=xy[n:],
        possessor=int(rng.integers(1, n + 1)),
        preset=name,
    )


_BATCH = 16
_MAX_BATCHES = 10_000


def _overlap_free(scenes: FloatArray, radius: float) -> BoolArray:
    """(B,) whether every pair of the (B, count, 2) robot layouts is at least ``2 radius`` apart."""
    i, j = np.triu_indices(scenes.shape[1], 1)
    gap = scenes[:, i] - scenes[:, j]
    ok: BoolArray = (np.einsum("bpk,bpk->bp", gap, gap) >= (2.0 * radius) ** 2).all(axis=1)
    return ok


def _non_overlapping(rng: np.random.Generator, fld: Field, count: int, radius: float) -> FloatArray:
    """``(count, 2)`` points on the field, ``radius`` from the lines and ``2 radius`` apart.

    Draws ``_BATCH`` whole configurations at a time and keeps the first one
    without an overlapping pair (vectorised over the batch and the pairs).
    """
    hx, hy = fld.half_length - radius, fld.half_width - radius
    if hx < 0.0 or hy < 0.0:
        raise ScenarioError("field", f"{fld} is too small for robots of radius {radius}")
    if count * math.pi * radius**2 > 0.9069 * fld.length * fld.width:  # densest disk packing
        raise ScenarioError("players", f"{count} robots cannot fit on {fld} without overlaps")
    high = np.array([hx, hy])
    for _ in range(_MAX_BATCHES):
        scenes = rng.uniform(-high, high, size=(_BATCH, count, 2))
        ok = _overlap_free(scenes, radius)
        if ok.any():
            result: FloatArray = scenes[int(np.argmax(ok))]
            return result
    raise ScenarioError("players", f"could not place {count} robots on {fld} without overlaps; use fewer")


@dataclasses.dataclass(frozen=True, eq=False)
class SceneBatch:
    """Many random scenes of the same shape, as stacked arrays (for simulation).

    Our robots have ids ``1..n`` and the opponents ``1..m`` in every scene.

    Attributes:
        field: The field of every scene.
        speeds: The speeds of every scene.
        preset: Preset name, or ``None`` for a custom field.
        team_xy: (S, n, 2) our robots.
        opponent_xy: (S, m, 2) opponents.
        possessor: (S,) index (0-based) of the ball holder in ``team_xy``.
    """

    field: Field
    speeds: Speeds
    preset: str | None
    team_xy: FloatArray
    opponent_xy: FloatArray
    possessor: IntArray

    def __len__(self) -> int:
        return int(self.team_xy.shape[0])

    def __getitem__(self, index: slice) -> SceneBatch:
        """Scenes ``index`` (a slice) as a smaller batch."""
        return dataclasses.replace(
            self,
            team_xy=self.team_xy[index],
            opponent_xy=self.opponent_xy[index],
            possessor=self.possessor[index],
        )

    def receivers(self) -> tuple[IntArray, IntArray]:
        """(S, n - 1) indices of every scene's receivers into ``team_xy``, and their ids."""
        n = self.team_xy.shape[1]
        base = np.arange(n - 1)[None, :]
        idx = base + (base >= self.possessor[:, None])
        return idx, idx + 1

    def scenario(self, i: int) -> Scenario:
        """Scene ``i`` as a :class:`Scenario`."""
        ids = np.arange(1, self.team_xy.shape[1] + 1)
        return Scenario(
            field=self.field,
            speeds=self.speeds,
            team_ids=ids,
            team_xy=self.team_xy[i],
            opponent_ids=np.arange(1, self.opponent_xy.shape[1] + 1),
            opponent_xy=self.opponent_xy[i],
            possessor=int(self.possessor[i]) + 1,
            preset=self.preset,
        )


def random_scenes(
    seed_or_rng: int | np.random.Generator,
    count: int,
    preset: str = DEFAULT_PRESET,
    players: int | None = None,
    *,
    speeds: Speeds | None = None,
) -> SceneBatch:
    """``count`` scenes of :func:`random_scenario`'s distribution, drawn together.

    Whole configurations are drawn in batches and those with an overlapping
    pair rejected, so every scene is uniform over the valid layouts, as in
    :func:`random_scenario` (the two draw in a different order, so the same seed
    gives different scenes).

    Example:
        >>> b = random_scenes(1, 100, "ssl-a")
        >>> b.team_xy.shape, b.opponent_xy.shape, len(b)
        ((100, 11, 2), (100, 11, 2), 100)
        >>> bool((random_scenes(1, 100, "ssl-a").team_xy == b.team_xy).all())
        True
    """
    rng = seed_or_rng if isinstance(seed_or_rng, np.random.Generator) else np.random.default_rng(seed_or_rng)
    p = get_preset(preset, "preset")
    n = p.default_players if players is None else int(players)
    if not MIN_PLAYERS <= n <= p.max_players:
        raise ScenarioError("players", f"{n} is not in [{MIN_PLAYERS}, {p.max_players}] for this field")
    if count < 0:
        raise ValueError(f"count must be >= 0, got {count}")
    fld = p.field
    radius = ROBOT_RADIUS
    high = np.array([fld.half_length - radius, fld.half_width - radius])
    kept: list[FloatArray] = []
    have = 0
    for _ in range(_MAX_BATCHES):
        if have >= count:
            break
        want = max(16, int((count - have) * 1.3))
        scenes = rng.uniform(-high, high, size=(want, 2 * n, 2))
        ok = _overlap_free(scenes, radius)
        kept.append(scenes[ok])
        have += int(ok.sum())
    else:  # pragma: no cover - only for fields far too small
        raise ScenarioError("players", f"could not place {2 * n} robots on {fld} without overlaps")
    xy = np.concatenate(kept)[:count] if kept else np.zeros((0, 2 * n, 2))
    return SceneBatch(
        field=fld,
        speeds=Speeds() if speeds is None else speeds,
        preset=p.name,
        team_xy=xy[:, :n].copy(),
        opponent_xy=xy[:, n:].copy(),
        possessor=rng.integers(0, n, size=count),
    )

"""Scenes: :class:`Scenario` (one scene, with its JSON file) and :class:`SceneBatch` (many).

Units are metres and seconds; the origin is the centre of the field and ``+x``
points at the opponent goal, centred at ``(length / 2, 0)``. "Our" team attacks
``+x``; the other team is the opponents. See ``docs/pass-model.md`` ("World"
and "Scenario file").

Both types follow one convention: robots have explicit ids, the possessor is
named by its id, and arrays keep the order of the scenario file.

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
from collections.abc import Sequence
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.physics import PaperPhysics, Physics, RealisticPhysics, physics_from_dict
from fuzzypass.util import FloatArray, IndexArray, IntArray
from fuzzypass.validation import (
    MAX_ID,
    ScenarioError,
    integer,
    json_object,
    number,
    parse_json,
    positive,
    prefixed,
    show,
)
from fuzzypass.world.fields import (
    CUSTOM_MAX_PLAYERS,
    DEFAULT_PRESET,
    FIELD_PRESETS,
    ROBOT_RADIUS,
    Field,
    Speeds,
    get_preset,
)

__all__ = ["Scenario", "SceneBatch", "Side"]

Side: TypeAlias = Literal["team", "opponents"]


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
        if not 0 <= rid <= MAX_ID:
            raise ScenarioError(f"{side}[{i}].id", f"{rid} is not an id in [0, {MAX_ID}]")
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
        physics: The pass physics the file asks for (its ``"physics"`` object,
            see :mod:`fuzzypass.physics`), or ``None`` when it names none (the
            paper's; such a file is written without the key).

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
    speeds: Speeds = Speeds()  # noqa: RUF009 - frozen, shared safely
    preset: str | None = None
    robot_radius: float = ROBOT_RADIUS
    physics: Physics | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        _check_physics(self.physics)
        if not isinstance(self.field, Field):
            raise ScenarioError("field", f"expected a Field, got {self.field!r}")
        if not isinstance(self.speeds, Speeds):
            raise ScenarioError("speeds", f"expected Speeds, got {self.speeds!r}")
        set_(self, "robot_radius", positive(self.robot_radius, "robot_radius"))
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
        possessor = integer(self.possessor, "possessor")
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
            self.physics,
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
            raise ScenarioError(side, f"no robot with id {show(robot_id)}")
        new_xy = xy.copy()
        i = int(rows[0])
        new_xy[i, 0] = number(x, f"{side}[{i}].x")
        new_xy[i, 1] = number(y, f"{side}[{i}].y")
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
            ScenarioError: At path ``json`` for text that is not JSON, has a
                repeated key, nests deeper than 64 levels or has an integer of
                more than 400 digits (all with line and column, see
                :func:`~fuzzypass.validation.parse_json`); else as
                :meth:`from_dict`.

        Example:
            >>> Scenario.from_json('{"team": [}')
            Traceback (most recent call last):
            ...
            fuzzypass.world.ScenarioError: json: line 1, column 11: Expecting value
        """
        return cls.from_dict(parse_json(text))

    @classmethod
    def from_dict(cls, obj: object) -> Scenario:
        """Build a scenario from the parsed scenario file.

        The object has ``team``, ``opponents`` (lists of ``{"id", "x", "y"}``)
        and ``possessor``; ``field`` (a preset name or ``{"length", "width",
        "goal_width"}``, default ``"paper"``) and ``speeds`` (``{"ball",
        "robot"}``, each defaulting to :class:`Speeds`') and ``physics``
        (``{"model": "paper"}`` or ``{"model": "realistic", ...}``, see
        :func:`fuzzypass.physics.physics_from_dict`) are optional. Unknown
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
        top = json_object(
            obj,
            "scenario",
            required=("team", "opponents", "possessor"),
            optional=("field", "speeds", "physics"),
        )
        preset: str | None
        if "field" not in top:
            preset, fld = DEFAULT_PRESET, FIELD_PRESETS[DEFAULT_PRESET].field
        elif isinstance(top["field"], str):
            preset, fld = top["field"], get_preset(top["field"]).field
        elif isinstance(top["field"], dict):
            spec = json_object(
                top["field"],
                "field",
                required=("length", "width", "goal_width"),
                optional=("defense_width", "defense_depth"),
            )
            preset, fld = None, prefixed("field", lambda: Field(**spec))
        else:
            raise ScenarioError("field", f"expected a preset name or an object, got {show(top['field'])}")
        speeds = Speeds()
        if "speeds" in top:
            spec = json_object(top["speeds"], "speeds", optional=("ball", "robot"))
            speeds = prefixed("speeds", lambda: Speeds(**spec))
        physics = None
        if "physics" in top:
            physics = physics_from_dict(top["physics"], "physics")
        team_ids, team_xy = _players(top["team"], "team")
        opp_ids, opp_xy = _players(top["opponents"], "opponents")
        if isinstance(top["possessor"], bool) or not isinstance(top["possessor"], int):
            raise ScenarioError("possessor", f"expected an integer, got {show(top['possessor'])}")
        return cls(
            field=fld,
            speeds=speeds,
            team_ids=np.array(team_ids, dtype=np.int64),
            team_xy=np.array(team_xy, dtype=np.float64),
            opponent_ids=np.array(opp_ids, dtype=np.int64),
            opponent_xy=np.array(opp_xy, dtype=np.float64),
            possessor=top["possessor"],
            preset=preset,
            physics=physics,
        )

    def to_dict(self) -> dict[str, Any]:
        """The scenario file as plain Python objects (``speeds`` always written, ``physics`` if set).

        Example:
            >>> from fuzzypass.world import random_scenario
            >>> random_scenario(0, "ssl-b", players=2).to_dict()["field"]
            'ssl-b'
        """
        out: dict[str, Any] = {
            "field": self.preset if self.preset is not None else self.field.to_dict(),
            "speeds": self.speeds.to_dict(),
        }
        if self.physics is not None:
            out["physics"] = self.physics.to_dict()
        out["team"] = _rows(self.team_ids, self.team_xy)
        out["opponents"] = _rows(self.opponent_ids, self.opponent_xy)
        out["possessor"] = self.possessor
        return out

    def to_json(self, indent: int | None = 2) -> str:
        """The scenario file; ``Scenario.from_json(s.to_json()) == s``."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def _check_physics(physics: object) -> None:
    if physics is None:
        return
    if not isinstance(physics, PaperPhysics | RealisticPhysics):
        raise ScenarioError("physics", f"expected a physics model or None, got {physics!r}")


def _players(obj: object, side: str) -> tuple[list[int], list[list[float]]]:
    if not isinstance(obj, list):
        raise ScenarioError(side, f"expected a list of players, got {show(obj)}")
    ids: list[int] = []
    xy: list[list[float]] = []
    for i, entry in enumerate(obj):
        path = f"{side}[{i}]"
        player = json_object(entry, path, required=("id", "x", "y"))
        ids.append(integer(player["id"], f"{path}.id"))
        xy.append([number(player["x"], f"{path}.x"), number(player["y"], f"{path}.y")])
    return ids, xy


def _rows(ids: IntArray, xy: FloatArray) -> list[dict[str, float | int]]:
    return [{"id": i, "x": x, "y": y} for i, (x, y) in zip(ids.tolist(), xy.tolist(), strict=True)]


@dataclasses.dataclass(frozen=True, eq=False)
class SceneBatch:
    """Many scenes of the same shape as stacked arrays: the batch form of :class:`Scenario`.

    The conventions are :class:`Scenario`'s: every robot has an explicit id, the
    possessor is named by its id, and rows keep their order. All scenes share a
    field and speeds. An opponent row with NaN coordinates is absent (scenes with
    fewer opponents are padded so; its id is then ignored, ``-1`` by convention).

    Attributes:
        field: The field of every scene.
        speeds: The speeds of every scene.
        preset: Preset name, or ``None`` for a custom field.
        team_ids: (S, n) our robots' ids, unique within a scene.
        team_xy: (S, n, 2) our robots.
        opponent_ids: (S, m) the opponents' ids.
        opponent_xy: (S, m, 2) opponents (NaN rows: absent).
        possessor: (S,) id of each scene's ball holder, one of its ``team_ids``.
        physics: The physics of every scene (:attr:`Scenario.physics`), ``None`` if they name none.

    Example:
        >>> s = Scenario.from_json('''{"team": [{"id": 4, "x": 0, "y": 0},
        ...   {"id": 9, "x": 1, "y": 1}], "opponents": [], "possessor": 9}''')
        >>> b = SceneBatch.of([s, s.with_possessor(4)])
        >>> b.possessor.tolist(), b.possessor_index.tolist(), b.receivers()[1].tolist()
        ([9, 4], [1, 0], [[4], [9]])
        >>> b.scenario(1) == s.with_possessor(4)
        True
    """

    field: Field
    speeds: Speeds
    preset: str | None
    team_ids: IntArray
    team_xy: FloatArray
    opponent_ids: IntArray
    opponent_xy: FloatArray
    possessor: IntArray
    physics: Physics | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        _check_physics(self.physics)
        team_xy = np.asarray(self.team_xy, dtype=np.float64)
        opp_xy = np.asarray(self.opponent_xy, dtype=np.float64)
        if team_xy.ndim != 3 or team_xy.shape[2] != 2:
            raise ValueError(f"team_xy must have shape (S, n, 2), got {team_xy.shape}")
        n_s, n = team_xy.shape[:2]
        if opp_xy.size == 0:
            opp_xy = opp_xy.reshape(n_s, 0, 2)
        if opp_xy.ndim != 3 or opp_xy.shape[0] != n_s or opp_xy.shape[2] != 2:
            raise ValueError(f"opponent_xy must have shape ({n_s}, m, 2), got {opp_xy.shape}")
        team_ids = np.asarray(self.team_ids, dtype=np.int64).reshape(n_s, n)
        opp_ids = np.asarray(self.opponent_ids, dtype=np.int64).reshape(n_s, opp_xy.shape[1])
        possessor = np.asarray(self.possessor, dtype=np.int64).reshape(n_s)
        holds = team_ids == possessor[:, None]
        if not holds.any(axis=1).all():
            bad = int(np.argmin(holds.any(axis=1)))
            raise ValueError(f"scene {bad}: possessor {int(possessor[bad])} is not one of its team ids")
        set_(self, "team_xy", team_xy)
        set_(self, "opponent_xy", opp_xy)
        set_(self, "team_ids", team_ids)
        set_(self, "opponent_ids", opp_ids)
        set_(self, "possessor", possessor)

    @classmethod
    def of(cls, scenarios: Sequence[Scenario]) -> SceneBatch:
        """Stack scenes that share a field, speeds, physics and team sizes.

        Raises:
            ValueError: For no scenes, or scenes that differ in field, speeds, physics or sizes.
        """
        if not scenarios:
            raise ValueError("a batch needs at least one scene")
        first = scenarios[0]
        for i, s in enumerate(scenarios):
            if (s.field, s.speeds, s.preset) != (first.field, first.speeds, first.preset):
                raise ValueError(f"scene {i}: field or speeds differ from scene 0")
            if s.physics != first.physics:
                raise ValueError(f"scene {i}: physics differ from scene 0")
            if s.team_ids.shape != first.team_ids.shape or s.opponent_ids.shape != first.opponent_ids.shape:
                raise ValueError(f"scene {i}: team sizes differ from scene 0")
        return cls(
            field=first.field,
            speeds=first.speeds,
            preset=first.preset,
            team_ids=np.stack([s.team_ids for s in scenarios]),
            team_xy=np.stack([s.team_xy for s in scenarios]),
            opponent_ids=np.stack([s.opponent_ids for s in scenarios]),
            opponent_xy=np.stack([s.opponent_xy for s in scenarios]),
            possessor=np.array([s.possessor for s in scenarios], dtype=np.int64),
            physics=first.physics,
        )

    @classmethod
    def one(cls, scenario: Scenario) -> SceneBatch:
        """A batch of the one scene ``scenario`` (views of its arrays, no copies, no checks).

        A :class:`Scenario` is valid by construction, so this skips the batch's
        checks: the fixed cost of planning a single frame stays small.

        Example:
            >>> from fuzzypass.world import random_scenario
            >>> s = random_scenario(3)
            >>> SceneBatch.one(s).scenario(0) == s
            True
        """
        batch = cls.__new__(cls)
        set_ = object.__setattr__
        set_(batch, "field", scenario.field)
        set_(batch, "speeds", scenario.speeds)
        set_(batch, "preset", scenario.preset)
        set_(batch, "team_ids", scenario.team_ids[None])
        set_(batch, "team_xy", scenario.team_xy[None])
        set_(batch, "opponent_ids", scenario.opponent_ids[None])
        set_(batch, "opponent_xy", scenario.opponent_xy.reshape(1, -1, 2))
        set_(batch, "possessor", np.array([scenario.possessor], dtype=np.int64))
        set_(batch, "physics", scenario.physics)
        return batch

    def __len__(self) -> int:
        return int(self.team_xy.shape[0])

    def __getitem__(self, index: slice) -> SceneBatch:
        """Scenes ``index`` (a slice) as a smaller batch."""
        return dataclasses.replace(
            self,
            team_ids=self.team_ids[index],
            team_xy=self.team_xy[index],
            opponent_ids=self.opponent_ids[index],
            opponent_xy=self.opponent_xy[index],
            possessor=self.possessor[index],
        )

    @property
    def possessor_index(self) -> IndexArray:
        """(S,) row of each scene's possessor in ``team_ids`` / ``team_xy``."""
        index: IndexArray = np.argmax(self.team_ids == self.possessor[:, None], axis=1)
        return index

    @property
    def possessor_xy(self) -> FloatArray:
        """(S, 2) each scene's ball holder ``A``."""
        xy: FloatArray = self.team_xy[np.arange(len(self)), self.possessor_index]
        return xy

    def receivers(self) -> tuple[IndexArray, IntArray]:
        """(S, n - 1) rows of every scene's receivers in ``team_xy`` (file order), and their ids."""
        n = self.team_xy.shape[1]
        base = np.arange(n - 1)[None, :]
        idx: IndexArray = base + (base >= self.possessor_index[:, None])
        ids: IntArray = self.team_ids[np.arange(len(self))[:, None], idx]
        return idx, ids

    def receiver_xy(self) -> FloatArray:
        """(S, n - 1, 2) the receivers' positions, in :meth:`receivers` order."""
        idx, _ = self.receivers()
        xy: FloatArray = self.team_xy[np.arange(len(self))[:, None], idx]
        return xy

    def scenario(self, i: int) -> Scenario:
        """Scene ``i`` as a :class:`Scenario` (absent opponents dropped; validated)."""
        present = ~np.isnan(self.opponent_xy[i]).any(axis=1)
        return Scenario(
            field=self.field,
            speeds=self.speeds,
            team_ids=self.team_ids[i],
            team_xy=self.team_xy[i],
            opponent_ids=self.opponent_ids[i][present],
            opponent_xy=self.opponent_xy[i][present],
            possessor=int(self.possessor[i]),
            preset=self.preset,
            physics=self.physics,
        )

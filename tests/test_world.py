from __future__ import annotations

import contextlib
import copy
import dataclasses
import json
import math
import pickle
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzypass.world import (
    BALL_RADIUS,
    CUSTOM_MAX_PLAYERS,
    FIELD_PRESETS,
    ROBOT_RADIUS,
    Field,
    Scenario,
    ScenarioError,
    SceneBatch,
    Speeds,
    get_preset,
    random_scenario,
    random_scenes,
)

BASE: dict[str, Any] = {
    "field": "paper",
    "speeds": {"ball": 6.0, "robot": 2.0},
    "team": [{"id": 1, "x": -4.0, "y": 0.5}, {"id": 2, "x": 1.0, "y": 2.0}],
    "opponents": [{"id": 1, "x": 3.0, "y": -1.0}],
    "possessor": 1,
}


def scenario(**changes: Any) -> dict[str, Any]:
    obj = copy.deepcopy(BASE)
    for key, value in changes.items():
        if value is ...:
            del obj[key]
        else:
            obj[key] = value
    return obj


def players(n: int, side_x: float = 0.0) -> list[dict[str, Any]]:
    return [{"id": i + 1, "x": side_x, "y": -2.0 + 0.3 * i} for i in range(n)]


# -- constants and small types -----------------------------------------------------------


def test_presets() -> None:
    table = {
        name: (p.field.length, p.field.width, p.field.goal_width, p.default_players, p.max_players)
        for name, p in FIELD_PRESETS.items()
    }
    assert table == {
        "paper": (15.0, 10.0, 1.8, 5, 11),
        "ssl-a": (12.0, 9.0, 1.8, 11, 11),
        "ssl-b": (9.0, 6.0, 1.0, 6, 6),
    }
    assert all(p.name == name for name, p in FIELD_PRESETS.items())
    with pytest.raises(TypeError):
        FIELD_PRESETS["mine"] = FIELD_PRESETS["paper"]  # type: ignore[index]
    assert get_preset("ssl-a") is FIELD_PRESETS["ssl-a"]
    assert ROBOT_RADIUS == 0.09
    assert BALL_RADIUS == 0.0215
    assert CUSTOM_MAX_PLAYERS == 11


def test_field() -> None:
    f = Field(15, 10, 1.8)
    assert f == FIELD_PRESETS["paper"].field
    assert isinstance(f.length, float)
    assert f.goal.tolist() == [7.5, 0.0]
    assert (f.half_length, f.half_width) == (7.5, 5.0)
    pts = np.array([[7.5, 5.0], [-7.5, -5.0], [7.51, 0.0], [0.0, -5.01], [7.45, 0.0]])
    assert f.contains(pts).tolist() == [True, True, False, False, True]
    assert f.contains(pts, margin=0.09).tolist() == [False, False, False, False, False]
    assert f.contains(np.zeros((3, 4, 2))).shape == (3, 4)
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.length = 3.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((0, 10, 1), "length: 0.0 must be positive"),
        ((15, -10, 1), "width: -10.0 must be positive"),
        ((15, 10, math.inf), "goal_width: inf is not a finite number"),
        ((15, 10, 11), "goal_width: 11.0 is wider than the field (10.0)"),
        ((True, 10, 1), "length: expected a number, got true"),
    ],
)
def test_field_errors(args: tuple[Any, ...], message: str) -> None:
    with pytest.raises(ScenarioError) as e:
        Field(*args)
    assert str(e.value) == message


def test_speeds() -> None:
    assert Speeds().k == 3.0
    assert Speeds(6.5, 2.0).k == 3.25
    with pytest.raises(ScenarioError, match=r"^ball: 2\.0 is not faster than the robot \(2\.0\)"):
        Speeds(2.0, 2.0)
    with pytest.raises(ScenarioError, match=r"^robot: 0\.0 must be positive"):
        Speeds(6.0, 0.0)


def test_scenario_error() -> None:
    e = ScenarioError("team[2].x", "nan is not a finite number")
    assert isinstance(e, ValueError)
    assert (e.path, e.problem) == ("team[2].x", "nan is not a finite number")
    assert str(e) == "team[2].x: nan is not a finite number"
    again = pickle.loads(pickle.dumps(e))
    assert str(again) == str(e)


# -- scenario file: valid input ------------------------------------------------------------


def test_from_dict_reads_the_documented_example() -> None:
    s = Scenario.from_dict(BASE)
    assert s.preset == "paper"
    assert s.field == FIELD_PRESETS["paper"].field
    assert s.speeds == Speeds(6.0, 2.0)
    assert s.team_ids.tolist() == [1, 2]
    assert s.team_xy.tolist() == [[-4.0, 0.5], [1.0, 2.0]]
    assert s.opponent_ids.tolist() == [1]
    assert s.opponent_xy.tolist() == [[3.0, -1.0]]
    assert s.possessor == 1
    assert s.robot_radius == ROBOT_RADIUS
    assert s.team_ids.dtype == np.int64
    assert s.team_xy.dtype == np.float64
    assert s.possessor_xy.tolist() == [-4.0, 0.5]
    ids, xy = s.receivers
    assert ids.tolist() == [2]
    assert xy.tolist() == [[1.0, 2.0]]
    assert s.max_players == 11


def test_optional_parts() -> None:
    s = Scenario.from_dict(scenario(field=..., speeds=...))
    assert s.preset == "paper"
    assert s.speeds == Speeds()
    s = Scenario.from_dict(scenario(speeds={"ball": 6.5}))
    assert s.speeds == Speeds(6.5, 2.0)
    s = Scenario.from_dict(scenario(opponents=[]))
    assert s.opponent_ids.shape == (0,)
    assert s.opponent_xy.shape == (0, 2)
    custom = {"length": 20, "width": 12, "goal_width": 2}
    s = Scenario.from_dict(scenario(field=custom))
    assert s.preset is None
    assert s.field == Field(20.0, 12.0, 2.0)
    assert s.max_players == CUSTOM_MAX_PLAYERS
    # Same ids on both sides are fine; ints are accepted as coordinates.
    s = Scenario.from_dict(scenario(opponents=[{"id": 2, "x": 0, "y": 0}]))
    assert s.opponent_xy.tolist() == [[0.0, 0.0]]


def test_boundary_is_inside() -> None:
    team = [{"id": 1, "x": 7.5, "y": -5.0}, {"id": 2, "x": -7.5, "y": 5.0}]
    s = Scenario.from_dict(scenario(team=team))
    assert s.team_xy.tolist() == [[7.5, -5.0], [-7.5, 5.0]]


# -- scenario file: every error ------------------------------------------------------------

ERRORS: list[tuple[str, Any, str]] = [
    # (case, scenario dict or JSON text, exact message)
    ("invalid JSON", '{"team": [}', "json: line 1, column 11: Expecting value"),
    (
        "invalid JSON, later line",
        '{\n  "team": [],\n  "possessor": 1,\n}',
        "json: line 4, column 1: Expecting property name enclosed in double quotes",
    ),
    ("repeated key", '{"team": [], "team": []}', 'json: key "team" appears twice in an object'),
    ("not an object", [1, 2], "scenario: expected an object, got [1, 2]"),
    ("missing team", scenario(team=...), "team: missing"),
    ("missing opponents", scenario(opponents=...), "opponents: missing"),
    ("missing possessor", scenario(possessor=...), "possessor: missing"),
    ("unknown key", scenario(colour="blue"), "colour: unknown key (allowed: "),
    (
        "team not a list",
        scenario(team={"id": 1}),
        'team: expected a list of players, got {"id": 1}',
    ),
    ("player not an object", scenario(team=[3]), "team[0]: expected an object, got 3"),
    (
        "missing coordinate",
        scenario(team=[{"id": 1, "x": 0.0, "y": 0.0}, {"id": 2, "x": 1.0}]),
        "team[1].y: missing",
    ),
    (
        "missing id",
        scenario(opponents=[{"x": 1.0, "y": 0.0}]),
        "opponents[0].id: missing",
    ),
    (
        "unknown player key",
        scenario(team=[{"id": 1, "x": 0, "y": 0, "z": 1}]),
        "team[0].z: unknown key (allowed: id, x, y)",
    ),
    (
        "string coordinate",
        scenario(team=[{"id": 1, "x": "3", "y": 0}]),
        'team[0].x: expected a number, got "3"',
    ),
    (
        "bool coordinate",
        scenario(opponents=[{"id": 1, "x": 1.0, "y": False}]),
        "opponents[0].y: expected a number, got false",
    ),
    ("null coordinate", scenario(team=[{"id": 1, "x": None, "y": 0}]), "team[0].x: expected a"),
    ("float id", scenario(team=[{"id": 1.5, "x": 0, "y": 0}]), "team[0].id: expected an integer"),
    ("bool id", scenario(team=[{"id": True, "x": 0, "y": 0}]), "team[0].id: expected an integer"),
    ("negative id", scenario(team=[{"id": -1, "x": 0, "y": 0}]), "team[0].id: -1 is not an id"),
    ("string possessor", scenario(possessor="1"), 'possessor: expected an integer, got "1"'),
    ("bool possessor", scenario(possessor=True), "possessor: expected an integer, got true"),
    (
        "unknown possessor",
        scenario(possessor=9),
        "possessor: 9 is not the id of a team robot [1, 2]",
    ),
    (
        "duplicate team id",
        scenario(team=[{"id": 1, "x": 0, "y": 0}, {"id": 1, "x": 1, "y": 1}]),
        "team[1].id: duplicate id 1 (also team[0].id)",
    ),
    (
        "duplicate opponent id",
        scenario(opponents=[{"id": 4, "x": 0, "y": 0}] * 3),
        "opponents[1].id: duplicate id 4 (also opponents[0].id)",
    ),
    ("NaN coordinate", '"x": NaN', "team[0].x: nan is not a finite number"),
    ("infinite coordinate", '"x": -Infinity', "team[0].x: -inf is not a finite number"),
    ("huge coordinate", '"x": 1e400', "team[0].x: inf is not a finite number"),
    (
        "x off the field",
        scenario(team=[{"id": 1, "x": 7.6, "y": 0}, {"id": 2, "x": 0, "y": 0}]),
        "team[0].x: 7.6 is outside the field (|x| <= 7.5)",
    ),
    (
        "y off the field",
        scenario(opponents=[{"id": 1, "x": 0, "y": -5.25}]),
        "opponents[0].y: -5.25 is outside the field (|y| <= 5)",
    ),
    (
        "off a custom field",
        scenario(field={"length": 4, "width": 3, "goal_width": 1}),
        "team[0].x: -4.0 is outside the field (|x| <= 2)",
    ),
    (
        "no teammate",
        scenario(team=[{"id": 1, "x": 0, "y": 0}]),
        "team: no teammate to pass to (only the possessor 1)",
    ),
    ("empty team", scenario(team=[]), "possessor: 1 is not the id of a team robot []"),
    (
        "ball as slow as robot",
        scenario(speeds={"ball": 2.0, "robot": 2.0}),
        "speeds.ball: 2.0 is not faster than the robot (2.0), k must be > 1",
    ),
    (
        "ball slower than robot",
        scenario(speeds={"robot": 7}),
        "speeds.ball: 6.0 is not faster than the robot (7.0), k must be > 1",
    ),
    ("zero robot speed", scenario(speeds={"robot": 0}), "speeds.robot: 0.0 must be positive"),
    ("negative ball speed", scenario(speeds={"ball": -6}), "speeds.ball: -6.0 must be positive"),
    (
        "string speed",
        scenario(speeds={"ball": "fast"}),
        'speeds.ball: expected a number, got "fast"',
    ),
    ("unknown speeds key", scenario(speeds={"spin": 1}), "speeds.spin: unknown key"),
    ("speeds not an object", scenario(speeds=6), "speeds: expected an object, got 6"),
    (
        "unknown preset",
        scenario(field="ssl-c"),
        'field: unknown preset "ssl-c" (known: paper, ssl-a, ssl-b)',
    ),
    ("field wrong type", scenario(field=15), "field: expected a preset name or an object, got 15"),
    (
        "field missing size",
        scenario(field={"length": 15, "width": 10}),
        "field.goal_width: missing",
    ),
    (
        "unknown field key",
        scenario(field={"length": 15, "width": 10, "goal_width": 1, "depth": 1}),
        "field.depth: unknown key (allowed: length, width, goal_width, defense_width, defense_depth)",
    ),
    (
        "zero field length",
        scenario(field={"length": 0, "width": 10, "goal_width": 1}),
        "field.length: 0.0 must be positive",
    ),
    (
        "negative field width",
        scenario(field={"length": 15, "width": -10, "goal_width": 1}),
        "field.width: -10.0 must be positive",
    ),
    (
        "goal wider than the field",
        scenario(field={"length": 15, "width": 10, "goal_width": 12}),
        "field.goal_width: 12.0 is wider than the field (10.0)",
    ),
    (
        "too many on a preset",
        scenario(field="ssl-b", team=players(7)),
        "team: 7 players, more than the maximum 6 for field 'ssl-b'",
    ),
    (
        "too many opponents",
        scenario(opponents=players(12)),
        "opponents: 12 players, more than the maximum 11 for field 'paper'",
    ),
    (
        "too many on a custom field",
        scenario(field={"length": 15, "width": 10, "goal_width": 1}, team=players(12)),
        "team: 12 players, more than the maximum 11 on a custom field",
    ),
]


def _as_text(case: Any) -> str:
    if isinstance(case, str) and case.startswith('"x"'):
        # A JSON-only value (NaN, Infinity, overflow) put in team[0].x.
        return json.dumps(BASE).replace('"x": -4.0', case)
    return case if isinstance(case, str) else json.dumps(case)


@pytest.mark.parametrize(("case", "given_", "message"), ERRORS, ids=[e[0] for e in ERRORS])
def test_scenario_errors(case: str, given_: Any, message: str) -> None:
    with pytest.raises(ScenarioError) as e:
        Scenario.from_json(_as_text(given_))
    assert str(e.value).startswith(message), case
    assert str(e.value).startswith(e.value.path + ": ")
    if not isinstance(given_, str):
        with pytest.raises(ScenarioError) as e2:
            Scenario.from_dict(given_)
        assert str(e2.value) == str(e.value)


def test_error_paths_are_json_paths() -> None:
    obj = scenario(team=[*BASE["team"], {"id": 3, "x": 0.0, "y": 9.0}])
    with pytest.raises(ScenarioError) as e:
        Scenario.from_dict(obj)
    assert e.value.path == "team[2].y"
    assert "9.0" in e.value.problem


def test_a_maximal_team_is_accepted() -> None:
    s = Scenario.from_dict(scenario(field="ssl-b", team=players(6), opponents=players(6, 1.0)))
    assert len(s.team_ids) == len(s.opponent_ids) == 6


# -- the Scenario object ---------------------------------------------------------------------


def test_scenario_is_immutable_and_owns_its_arrays() -> None:
    ids = np.array([1, 2])
    xy = np.array([[0.0, 0.0], [1.0, 1.0]])
    s = Scenario(
        field=Field(9, 6, 1),
        team_ids=ids,
        team_xy=xy,
        opponent_ids=np.array([], dtype=np.int64),
        opponent_xy=np.empty((0, 2)),
        possessor=1,
    )
    xy[0, 0] = 3.0
    ids[0] = 7
    assert s.team_xy[0, 0] == 0.0
    assert s.team_ids[0] == 1
    for arr in (s.team_ids, s.team_xy, s.opponent_ids, s.opponent_xy, s.possessor_xy):
        assert not arr.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            arr[...] = 0
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.possessor = 2  # type: ignore[misc]


def test_constructor_validates() -> None:
    good: dict[str, Any] = {
        "field": FIELD_PRESETS["ssl-b"].field,
        "team_ids": np.array([1, 2]),
        "team_xy": np.zeros((2, 2)),
        "opponent_ids": np.array([5]),
        "opponent_xy": np.zeros((1, 2)),
        "possessor": 2,
        "preset": "ssl-b",
    }
    Scenario(**good)
    bad = [
        ({"preset": "paper"}, "field: "),
        ({"preset": "nope"}, 'preset: unknown preset "nope"'),
        ({"team_xy": np.zeros((3, 2))}, "team: positions must have shape (2, 2), got (3, 2)"),
        ({"team_ids": np.array([1.0, 2.0])}, "team: ids must be a 1-D integer array"),
        ({"possessor": np.int64(5)}, "possessor: 5 is not the id of a team robot [1, 2]"),
        ({"robot_radius": 0.0}, "robot_radius: 0.0 must be positive"),
        ({"opponent_xy": np.full((1, 2), np.nan)}, "opponents[0].x: nan is not a finite number"),
    ]
    for change, message in bad:
        with pytest.raises(ScenarioError) as e:
            Scenario(**{**good, **change})
        assert str(e.value).startswith(message), change


def test_equality_and_hash() -> None:
    a = Scenario.from_dict(BASE)
    b = Scenario.from_dict(copy.deepcopy(BASE))
    assert a == b
    assert hash(a) == hash(b)
    assert a != a.with_position("team", 2, 1.0, 2.5)
    assert a != a.with_possessor(2)
    assert a != "scenario"
    zero = a.with_position("opponents", 1, 0.0, 0.0)
    negative_zero = a.with_position("opponents", 1, -0.0, -0.0)
    assert zero == negative_zero
    assert hash(zero) == hash(negative_zero)


def test_with_position_and_possessor() -> None:
    s = Scenario.from_dict(BASE)
    moved = s.with_position("team", 2, 5.0, -1.0)
    assert moved.team_xy.tolist() == [[-4.0, 0.5], [5.0, -1.0]]
    assert s.team_xy.tolist() == [[-4.0, 0.5], [1.0, 2.0]]  # unchanged
    assert not moved.team_xy.flags.writeable
    assert s.with_position("opponents", 1, 7.5, 5.0).opponent_xy.tolist() == [[7.5, 5.0]]
    passer = s.with_possessor(2)
    assert passer.possessor == 2
    assert passer.possessor_xy.tolist() == [1.0, 2.0]
    assert passer.receivers[0].tolist() == [1]
    with pytest.raises(ScenarioError, match=r"^team\[1\]\.x: 9\.0 is outside the field"):
        s.with_position("team", 2, 9.0, 0.0)
    with pytest.raises(ScenarioError, match=r"^opponents\[0\]\.y: nan is not a finite number"):
        s.with_position("opponents", 1, 0.0, math.nan)
    with pytest.raises(ScenarioError, match=r"^team: no robot with id 3"):
        s.with_position("team", 3, 0.0, 0.0)
    with pytest.raises(ScenarioError, match=r"^side: expected 'team' or 'opponents'"):
        s.with_position("rivals", 1, 0.0, 0.0)  # type: ignore[arg-type]
    with pytest.raises(ScenarioError, match=r"^possessor: 5 is not the id"):
        s.with_possessor(5)


def test_json_round_trip_of_the_example() -> None:
    s = Scenario.from_dict(BASE)
    assert s.to_dict() == BASE
    assert Scenario.from_json(s.to_json()) == s
    assert json.loads(s.to_json(indent=None)) == BASE
    custom = Scenario.from_dict(scenario(field={"length": 20, "width": 12, "goal_width": 2}))
    assert custom.to_dict()["field"] == {"length": 20.0, "width": 12.0, "goal_width": 2.0}
    assert Scenario.from_json(custom.to_json()) == custom


@given(
    seed=st.integers(0, 2**32),
    preset=st.sampled_from(sorted(FIELD_PRESETS)),
    extra=st.integers(0, 9),
)
def test_json_round_trip_of_random_scenarios(seed: int, preset: str, extra: int) -> None:
    p = FIELD_PRESETS[preset]
    s = random_scenario(seed, preset, players=min(p.max_players, 2 + extra))
    again = Scenario.from_json(s.to_json())
    assert again == s
    np.testing.assert_array_equal(again.team_xy, s.team_xy)  # floats survive exactly
    assert again.to_json() == s.to_json()


# -- random positioning ----------------------------------------------------------------------


def _check_random(s: Scenario, n: int) -> None:
    assert s.team_ids.tolist() == list(range(1, n + 1))
    assert s.opponent_ids.tolist() == list(range(1, n + 1))
    assert s.possessor in s.team_ids.tolist()
    xy = np.concatenate([s.team_xy, s.opponent_xy])
    assert xy.shape == (2 * n, 2)
    assert s.field.contains(xy, margin=ROBOT_RADIUS).all()
    gaps = np.linalg.norm(xy[:, None] - xy[None, :], axis=-1)
    gaps[np.diag_indices(2 * n)] = np.inf
    assert gaps.min() >= 2 * ROBOT_RADIUS - 1e-12


@pytest.mark.parametrize("preset", sorted(FIELD_PRESETS))
def test_random_scenario_all_sizes(preset: str) -> None:
    p = FIELD_PRESETS[preset]
    s = random_scenario(0, preset)
    assert s.preset == preset
    assert s.field == p.field
    _check_random(s, p.default_players)
    for n in range(2, p.max_players + 1):
        for seed in range(5):
            _check_random(random_scenario(seed, preset, players=n), n)


@given(seed=st.integers(0, 2**64 - 1), preset=st.sampled_from(sorted(FIELD_PRESETS)))
def test_random_scenario_same_seed_same_scene(seed: int, preset: str) -> None:
    s = random_scenario(seed, preset)
    assert random_scenario(seed, preset) == s
    assert random_scenario(np.random.default_rng(seed), preset) == s
    _check_random(s, FIELD_PRESETS[preset].default_players)


def test_random_scenario_generators_advance() -> None:
    rng = np.random.default_rng(3)
    first, second = random_scenario(rng), random_scenario(rng)
    assert first != second
    assert random_scenario(3) == first


def test_random_possessor_is_uniform() -> None:
    counts = np.bincount([random_scenario(seed, players=3).possessor for seed in range(600)])
    assert counts[0] == 0
    assert all(150 <= c <= 250 for c in counts[1:]), counts


def test_random_positions_cover_the_field() -> None:
    xy = np.concatenate([random_scenario(seed).team_xy for seed in range(200)])
    assert xy[:, 0].min() < -6.5 and xy[:, 0].max() > 6.5
    assert xy[:, 1].min() < -4.0 and xy[:, 1].max() > 4.0


def test_random_scenario_custom_field_and_speeds() -> None:
    f = Field(6.0, 4.0, 1.0)
    s = random_scenario(1, f, speeds=Speeds(6.5, 2.0))
    assert s.preset is None
    assert s.field == f
    assert s.speeds.k == 3.25
    _check_random(s, 5)
    _check_random(random_scenario(2, f, players=11), 11)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"players": 12}, "players: 12 is not in [2, 11] for this field"),
        ({"preset": "ssl-b", "players": 7}, "players: 7 is not in [2, 6] for this field"),
        ({"players": 1}, "players: 1 is not in [2, 11] for this field"),
        ({"players": 2.0}, "players: expected an integer, got 2.0"),
        ({"preset": "ssl-c"}, 'preset: unknown preset "ssl-c"'),
        ({"preset": Field(0.1, 0.1, 0.1)}, "field: Field(length=0.1"),
        ({"preset": Field(0.5, 0.4, 0.1), "players": 11}, "players: 22 robots cannot fit on"),
        ({"preset": Field(0.6, 0.5, 0.1), "players": 3}, "players: could not place 6 robots"),
    ],
)
def test_random_scenario_errors(kwargs: dict[str, Any], message: str) -> None:
    with pytest.raises(ScenarioError) as e:
        random_scenario(0, **kwargs)
    assert str(e.value).startswith(message)


def test_random_scenario_seed_type() -> None:
    with pytest.raises(TypeError, match="seed_or_rng"):
        random_scenario(True)
    with pytest.raises(TypeError, match="seed_or_rng"):
        random_scenario(1.5)  # type: ignore[arg-type]


# -- one world contract: SceneBatch follows Scenario's ids and possessor -------------------


def test_scene_batch_of_scenarios_round_trips() -> None:
    scenes = [random_scenario(s, "ssl-b", 4) for s in range(5)]
    batch = SceneBatch.of(scenes)
    assert len(batch) == 5
    assert batch.possessor.tolist() == [s.possessor for s in scenes]
    assert all(batch.scenario(i) == s for i, s in enumerate(scenes))
    _, ids = batch.receivers()
    for i, s in enumerate(scenes):
        want_ids, want_xy = s.receivers
        assert ids[i].tolist() == want_ids.tolist()
        np.testing.assert_array_equal(batch.receiver_xy()[i], want_xy)
        np.testing.assert_array_equal(batch.possessor_xy[i], s.possessor_xy)
    assert batch[1:3].scenario(0) == scenes[1]


def test_scene_batch_keeps_explicit_ids() -> None:
    s = Scenario(
        field=Field(9, 6, 1),
        team_ids=[7, 3, 12],
        team_xy=[[0, 0], [1, 1], [-1, 2]],
        opponent_ids=[40],
        opponent_xy=[[2, 0]],
        possessor=12,
    )
    b = SceneBatch.of([s])
    assert b.possessor_index.tolist() == [2]
    assert b.receivers()[1].tolist() == [[7, 3]]
    assert b.scenario(0) == s


def test_scene_batch_refuses_inconsistent_scenes() -> None:
    with pytest.raises(ValueError, match="at least one"):
        SceneBatch.of([])
    with pytest.raises(ValueError, match="team sizes"):
        SceneBatch.of([random_scenario(1, players=3), random_scenario(1, players=4)])
    with pytest.raises(ValueError, match="field or speeds"):
        SceneBatch.of([random_scenario(1), random_scenario(1, "ssl-b", 5)])
    b = random_scenes(0, 3)
    with pytest.raises(ValueError, match="scene 1: possessor 9"):
        dataclasses.replace(b, possessor=np.array([1, 9, 2]))


def test_absent_opponents_are_dropped_from_a_scenario() -> None:
    b = random_scenes(2, 2, players=3)
    opp = b.opponent_xy.copy()
    opp[0, 1] = np.nan
    s = dataclasses.replace(b, opponent_xy=opp).scenario(0)
    assert s.opponent_ids.tolist() == [1, 3]


def test_one_sampler_for_one_scene_and_many() -> None:
    for seed, preset, players in [(0, "paper", 5), (3, "ssl-b", 6), (5, "ssl-a", 11)]:
        assert random_scenario(seed, preset, players) == random_scenes(seed, 4, preset, players).scenario(0)
    custom = Field(6.0, 4.0, 1.0)
    b = random_scenes(1, 10, custom, 3)
    assert b.preset is None and b.field == custom
    assert random_scenario(1, custom, 3) == b.scenario(0)


def test_batched_sampler_has_the_packing_rule() -> None:
    tiny = Field(0.5, 0.5, 0.2)
    with pytest.raises(ScenarioError, match="cannot fit"):
        random_scenes(0, 10, tiny, 11)
    with pytest.raises(ScenarioError, match="cannot fit"):
        random_scenario(0, tiny, 11)


HOSTILE_TEXTS = [
    # (case, text, message start)
    (
        "100k levels deep",
        "[" * 100_000 + "]" * 100_000,
        "json: line 1, column 65: nested deeper than 64 levels",
    ),
    (
        "deep inside a scene",
        json.dumps(BASE).replace("-4.0", "[" * 2000 + "]" * 2000),
        "json: line 1, column",
    ),
    ("10**400 as a coordinate", json.dumps(BASE).replace("-4.0", str(10**400)), "json: line 1, column"),
    ("5,000 digits", json.dumps(BASE).replace("-4.0", "9" * 5000), "json: line 1, column"),
    (
        "10**400 as the possessor",
        json.dumps(BASE).replace('"possessor": 1', f'"possessor": {10**400}'),
        "json",
    ),
]


@pytest.mark.parametrize(("case", "text", "message"), HOSTILE_TEXTS, ids=[c[0] for c in HOSTILE_TEXTS])
def test_item10_4_hostile_scene_files_raise_scenario_error(case: str, text: str, message: str) -> None:
    with pytest.raises(ScenarioError) as e:
        Scenario.from_json(text)
    assert str(e.value).startswith(message), (case, str(e.value))


def test_item10_4_depth_and_digit_limits_are_exact() -> None:
    from fuzzypass.validation import MAX_JSON_DEPTH, MAX_NUMBER_DIGITS, parse_json

    ok = "[" * MAX_JSON_DEPTH + "]" * MAX_JSON_DEPTH
    assert parse_json(ok) is not None
    with pytest.raises(ScenarioError, match="nested deeper than 64 levels"):
        parse_json("[" + ok + "]")
    # Brackets inside strings (with escaped quotes) are not nesting.
    assert parse_json(json.dumps(["[" * 200 + '\\"{' * 100])) == ["[" * 200 + '\\"{' * 100]
    assert parse_json("-" + "9" * MAX_NUMBER_DIGITS) == -int("9" * MAX_NUMBER_DIGITS)
    with pytest.raises(ScenarioError, match=r"line 2, column 6: an integer of 401 digits"):
        parse_json('{"a": "9999",\n "b":' + "9" * (MAX_NUMBER_DIGITS + 1) + "}")


def test_item10_4_scenario_from_dict_refuses_python_ints_too_large_for_a_float() -> None:
    for value in (10**400, -(10**5000)):
        obj = copy.deepcopy(BASE)
        obj["team"][0]["x"] = value
        with pytest.raises(
            ScenarioError, match=r"^team\[0\]\.x: an integer of about \d+ digits is too large"
        ):
            Scenario.from_dict(obj)
    obj = copy.deepcopy(BASE)
    obj["possessor"] = 10**5000
    with pytest.raises(ScenarioError, match=r"^possessor: an integer of about 5001 digits is not an id"):
        Scenario.from_dict(obj)


def _json_containers(inner: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    return st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=3), inner, max_size=3)


_JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=5),
    _json_containers,
    max_leaves=20,
)


@given(_JSON)
def test_item10_4_parse_json_reads_what_json_reads(value: Any) -> None:
    from fuzzypass.validation import parse_json

    text = json.dumps(value)
    assert parse_json(text) == json.loads(text)


@given(st.text(alphabet='[]{}"\\:,0123456789-eE.aNInfinty \n', max_size=200))
def test_item10_4_parse_json_raises_only_scenario_error(text: str) -> None:
    from fuzzypass.validation import parse_json

    with contextlib.suppress(ScenarioError):  # any other exception fails the test
        parse_json(text)

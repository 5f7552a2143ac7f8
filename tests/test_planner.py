"""The planner: the contract of pass-model.md, hand-checked scenes and invariants."""

from __future__ import annotations

import json
import math
from typing import Any

import jsonschema
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzypass
from fuzzypass import Scenario, evaluate_pass, grade_map, plan, random_scenario
from fuzzypass.geometry import clip_inputs, pass_inputs
from fuzzypass.model import PAPER as MODEL

PAPER = fuzzypass.load_system("paper")


def scene(
    team: list[tuple[float, float]],
    opponents: list[tuple[float, float]],
    possessor: int = 1,
    field: str = "paper",
) -> Scenario:
    return Scenario.from_dict(
        {
            "field": field,
            "team": [{"id": i + 1, "x": x, "y": y} for i, (x, y) in enumerate(team)],
            "opponents": [{"id": i + 1, "x": x, "y": y} for i, (x, y) in enumerate(opponents)],
            "possessor": possessor,
        }
    )


NUMBER = {"type": "number"}
INPUTS = {
    "type": "object",
    "required": ["distance", "line_danger", "receiver_danger", "goal_distance"],
    "additionalProperties": False,
    "properties": {
        k: {"type": ["number", "null"]}
        for k in ["distance", "line_danger", "receiver_danger", "goal_distance"]
    },
}
OPTION = {
    "type": "object",
    "required": ["receiver", "grade", "static_grade", "pass_point", "move", "inputs", "refused"],
    "additionalProperties": False,
    "properties": {
        "receiver": {"type": "integer"},
        "grade": {"type": ["number", "null"]},
        "static_grade": {"type": ["number", "null"]},
        "pass_point": {"type": "array", "items": NUMBER, "minItems": 2, "maxItems": 2},
        "move": {"type": "number", "minimum": 0},
        "inputs": INPUTS,
        "refused": {
            "type": "object",
            "additionalProperties": False,
            "properties": {
                k: {"type": "integer", "minimum": 1} for k in ("defense_area", "defense_area_run", "teammate")
            },
        },
    },
}
PLAN_SCHEMA: dict[str, Any] = {
    "type": "object",
    "required": ["possessor", "best", "options"],
    "additionalProperties": False,
    "properties": {
        "possessor": {"type": "integer"},
        "best": OPTION,
        "options": {"type": "array", "items": OPTION, "minItems": 1},
    },
}


def test_static_grade_is_the_pass_to_the_receiver() -> None:
    s = scene([(-4, 0.5), (1, 2), (3, -3)], [(3, -1)])
    p = plan(s)
    for opt in p.options:
        b = s.team_xy[list(s.team_ids).index(opt.receiver)]
        raw = pass_inputs(s.possessor_xy, b[None], s.opponent_xy, s.field.goal)
        want = fuzzypass.evaluate(PAPER, clip_inputs(raw, MODEL.universes))[0, 0]
        assert opt.static_grade == want


def test_static_plan_keeps_receivers_in_place() -> None:
    s = random_scenario(5)
    p = plan(s, dynamic=False)
    for opt in p.options:
        assert opt.move == 0.0 and opt.grade == opt.static_grade
        assert opt.pass_point == tuple(s.team_xy[list(s.team_ids).index(opt.receiver)])


def test_open_receiver_beats_marked_receiver() -> None:
    # Receiver 2 has an opponent on the pass line; receiver 3 is just as far and open.
    s = scene([(0, 0), (4, 2), (4, -2)], [(2, 1.02)])
    p = plan(s, dynamic=False)
    assert p.best.receiver == 3
    assert p.option(2).inputs["line_danger"] > 3


def test_ties_go_to_the_lower_id() -> None:
    s = scene([(0, 0), (3, 2), (3, -2)], [])  # mirror images: equal grades
    p = plan(s, dynamic=False)
    assert p.option(2).grade == p.option(3).grade
    assert p.best.receiver == 2


def test_infinite_danger_is_clipped_and_reported_as_null() -> None:
    s = scene([(0, 0), (4, 0)], [(2, 0)])  # opponent exactly on the line
    p = plan(s, dynamic=False)
    assert p.best.inputs["line_danger"] == float("inf")
    d = p.to_dict()
    assert d["best"]["inputs"]["line_danger"] is None
    json.dumps(d, allow_nan=False)


def test_plan_json_validates_and_is_ordered() -> None:
    for seed in range(20):
        d = plan(random_scenario(seed, "ssl-a")).to_dict()
        jsonschema.validate(d, PLAN_SCHEMA)
        grades = [-math.inf if o["grade"] is None else o["grade"] for o in d["options"]]
        assert grades == sorted(grades, reverse=True)
        assert d["best"] == d["options"][0]
        assert len(d["options"]) == 10


def test_candidates_and_disks() -> None:
    s = random_scenario(11)
    p = plan(s, radii=3, angles=8)
    assert p.candidates.shape == (4, 26, 2)
    k = s.speeds.k
    a = s.possessor_xy
    d = np.hypot(*(s.receivers[1] - a).T)
    np.testing.assert_allclose(p.disks[:, 2], k * d / (k * k - 1))
    assert np.all(p.candidate_grades[~p.valid] == -np.inf)


def test_evaluate_pass_and_errors() -> None:
    s = scene([(-4, 0.5), (1, 2)], [(3, -1)])
    e = evaluate_pass(s, 2, (1.5, 2.5))
    assert e.reachable and e.move == pytest.approx(np.hypot(0.5, 0.5))
    assert e.clipped["distance"] == e.inputs["distance"]
    far = evaluate_pass(s, 2, (7, 4.9))
    assert not far.reachable
    with pytest.raises(ValueError, match="receiver: 1 is not a teammate"):
        evaluate_pass(s, 1)
    with pytest.raises(ValueError, match="4 inputs"):
        plan(s, fuzzypass.FuzzySystem("x", "mamdani", PAPER.inputs[:3], PAPER.outputs, ()))


def test_grade_map_matches_evaluate_pass() -> None:
    s = random_scenario(4)
    m = grade_map(s, nx=30, ny=20)
    assert m.grades.shape == (20, 30)
    rid = int(s.receivers[0][0])
    for i, j in [(0, 0), (7, 19), (19, 29)]:
        assert m.grades[i, j] == pytest.approx(evaluate_pass(s, rid, (m.x[j], m.y[i])).grade, abs=1e-12)


# ---------------------------------------------------------------------------
# Invariants over random scenes.

scenes = st.builds(
    random_scenario,
    st.integers(0, 2**32 - 1),
    st.sampled_from(["paper", "ssl-a", "ssl-b"]),
)


@settings(max_examples=60, deadline=None)
@given(s=scenes)
def test_dynamic_never_below_static_and_best_is_highest(s: Scenario) -> None:
    p = plan(s)
    for opt in p.options:
        assert opt.grade >= opt.static_grade
    assert p.best.grade == max(o.grade for o in p.options)
    assert len({o.receiver for o in p.options}) == len(s.team_ids) - 1


@settings(max_examples=60, deadline=None)
@given(s=scenes)
def test_pass_points_are_reachable_and_on_the_field(s: Scenario) -> None:
    p = plan(s)
    a = s.possessor_xy
    k = s.speeds.k
    for opt in p.options:
        b = s.team_xy[list(s.team_ids).index(opt.receiver)]
        c = np.array(opt.pass_point)
        assert k * np.hypot(*(c - b)) <= np.hypot(*(c - a)) + 1e-9
        assert bool(s.field.contains(c))


@settings(max_examples=60, deadline=None)
@given(s=scenes)
def test_batch_planning_equals_one_by_one(s: Scenario) -> None:
    p = plan(s)
    for opt in p.options:
        one = evaluate_pass(s, opt.receiver, opt.pass_point)
        if math.isfinite(opt.grade):  # a receiver with no legal candidate keeps its spot, refused
            assert one.grade == opt.grade and one.refused is None
            assert one.inputs == opt.inputs
        spot = evaluate_pass(s, opt.receiver)
        if spot.refused is None:
            assert spot.grade == opt.static_grade
        else:  # the rules refuse the pass to the receiver's spot: never rated by the plan
            assert opt.static_grade == -math.inf


def mirrored(s: Scenario) -> Scenario:
    d = s.to_dict()
    for side in ("team", "opponents"):
        for r in d[side]:
            r["y"] = -r["y"] + 0.0
    return Scenario.from_dict(d)


@settings(max_examples=60, deadline=None)
@given(s=scenes)
def test_mirroring_in_y_changes_nothing(s: Scenario) -> None:
    q_scene = mirrored(s)
    p, q = plan(s), plan(q_scene)
    for a in p.options:
        b = q.option(a.receiver)
        assert b.static_grade == a.static_grade
        assert b.grade == pytest.approx(a.grade, abs=1e-9)
        # Several candidates may share the top grade, so compare the inputs of the static pass.
        ia = evaluate_pass(s, a.receiver).inputs
        ib = evaluate_pass(q_scene, a.receiver).inputs
        for name, v in ia.items():
            assert ib[name] == pytest.approx(v, rel=1e-9, abs=1e-12)


def test_plan_many_gives_each_scenes_own_plan_whatever_the_mix() -> None:
    scenes = [
        fuzzypass.random_scenario(i, preset) for i, preset in enumerate(["paper", "ssl-a", "paper", "ssl-b"])
    ]
    scenes.append(fuzzypass.random_scenario(9, "paper", players=3))  # other team sizes
    physics = ["paper", "realistic", "realistic", None, "paper"]
    got = fuzzypass.plan_many(scenes, physics=physics)
    assert [p.to_dict() for p in got] == [
        fuzzypass.plan(s, physics=ph).to_dict() for s, ph in zip(scenes, physics, strict=True)
    ]
    assert [p.to_dict() for p in fuzzypass.plan_many(scenes, dynamic=False)] == [
        fuzzypass.plan(s, dynamic=False).to_dict() for s in scenes
    ]
    with pytest.raises(ValueError, match="physics: 2 given for 5 scenes"):
        fuzzypass.plan_many(scenes, physics=["paper", "paper"])


@pytest.mark.parametrize("physics", ["paper", "realistic"])
def test_a_batch_decides_each_scene_as_alone(physics: str) -> None:
    # A batch runs the chunked kernels, one scene the one-scene ones: the same numbers.
    import dataclasses

    from fuzzypass.planner import Decision, decide
    from fuzzypass.world import SceneBatch

    scenes = [random_scenario(i, "ssl-a") for i in range(12)]
    both = decide(SceneBatch.of(scenes), physics=physics)
    for i, s in enumerate(scenes):
        one = decide(SceneBatch.one(s), physics=physics)
        for f in dataclasses.fields(Decision):
            x, y = getattr(both, f.name), getattr(one, f.name)
            if x is None:
                assert y is None
                continue
            np.testing.assert_array_equal(x[i], y[0], err_msg=f.name)


def test_plans_are_ordinary_dataclasses() -> None:
    import dataclasses

    p = plan(random_scenario(4, "ssl-a"))
    for o in p.options:
        assert fuzzypass.PassOption(**{f.name: getattr(o, f.name) for f in dataclasses.fields(o)}) == o
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.best.grade = 0.0  # type: ignore[misc]
    again = dataclasses.replace(p)
    assert again.options == p.options and again.to_dict() == p.to_dict()
    assert p.candidates.flags.c_contiguous and p.candidates.shape == (10, 66, 2)

"""The live world model: cameras, merging, the ball, geometry, sides, clipping, possession, referee."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fuzzypass.world as world
from fuzzypass.physics import BallModel, RealisticPhysics
from fuzzypass.world import FIELD_PRESETS, Field, LiveFrame, WorldModel
from fuzzypass.world.live import turn_half
from fuzzypass.world.sources.ssl_frames import (
    COMMAND_NAMES,
    FieldGeometry,
    RefereeState,
    RobotDetections,
    TrackedFrame,
    VisionFrame,
)

COMMANDS = {name: value for value, name in COMMAND_NAMES.items()}
EMPTY = RobotDetections.empty()


def det(ids, xy, ori=None, conf=None):
    return RobotDetections.of(ids, xy, ori, conf)


def vframe(cam, n, *, yellow=EMPTY, blue=EMPTY, balls=(), ball_conf=None, t=None):
    balls_xy = np.array(balls, dtype=float).reshape(-1, 2)
    conf = np.full(len(balls_xy), 0.9) if ball_conf is None else np.array(ball_conf, dtype=float)
    tc = n / 60.0 if t is None else t
    return VisionFrame(cam, n, tc, tc, balls_xy, conf, yellow, blue)


def referee(command, counter, *, blue_on_positive=None):
    return RefereeState(0.0, 1, COMMANDS[command], counter, blue_on_positive=blue_on_positive)


def quadrant_frames(n, yellow_ids, yellow_xy, blue_ids, blue_xy, ball, overlap=0.2, conf=None):
    """Four cameras in a 2x2 grid; each sees its quadrant plus the overlap, so overlap robots repeat."""
    frames = []
    for cam, (sx, sy) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1))):

        def sees(xy, sx=sx, sy=sy):
            xy = np.asarray(xy, dtype=float).reshape(-1, 2)
            return (sx * xy[:, 0] >= -overlap) & (sy * xy[:, 1] >= -overlap)

        ky, kb = sees(yellow_xy), sees(blue_xy)
        cy = None if conf is None else np.asarray(conf[0])[ky]
        cb = None if conf is None else np.asarray(conf[1])[kb]
        yellow = det(np.asarray(yellow_ids)[ky], np.asarray(yellow_xy)[ky], conf=cy)
        blue = det(np.asarray(blue_ids)[kb], np.asarray(blue_xy)[kb], conf=cb)
        balls = [ball] if ball is not None and sees(ball)[0] else []
        frames.append(vframe(cam, n, yellow=yellow, blue=blue, balls=balls))
    return frames


def feed(wm, frames, t_recv=0.0):
    return [wm.on_vision(f, t_recv) for f in frames]


def held(wm, frame_fn, count, t0=0.0):
    """Feed ``count`` frames from ``frame_fn(i)`` and return the snapshots."""
    out = []
    for i in range(count):
        wm.on_vision(frame_fn(i), t0 + i / 60)
        out.append(wm.snapshot())
    return out


# a simple world: yellow 1 on the ball, yellow 2 open, blue 3 further away (league coordinates)
Y_IDS, Y_XY = [1, 2], [[-1.0, 0.5], [2.0, 2.0]]
B_IDS, B_XY = [3], [[3.0, -1.0]]
BALL = [-0.9, 0.5]


def simple(cam, n, **kw):
    kw.setdefault("yellow", det(Y_IDS, Y_XY))
    kw.setdefault("blue", det(B_IDS, B_XY))
    kw.setdefault("balls", [BALL])
    return vframe(cam, n, **kw)


# -- exports ------------------------------------------------------------------------------


def test_world_package_exports_the_live_model():
    assert "WorldModel" in world.__all__ and "LiveFrame" in world.__all__
    assert world.WorldModel is WorldModel and world.LiveFrame is LiveFrame
    with pytest.raises(AttributeError, match="no attribute 'Nope'"):
        _ = world.Nope  # type: ignore[attr-defined]


def test_importing_physics_first_does_not_hit_an_import_cycle():
    code = "import fuzzypass.physics; from fuzzypass.world import WorldModel; print(WorldModel.__name__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "WorldModel"


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"team": "red"}, "team"), ({"side": "left"}, "side"), ({"hold_frames": 0}, "hold_frames"),
     ({"margin": -1.0}, "margin"), ({"stale_after": math.nan}, "stale_after")],
)  # fmt: skip
def test_bad_arguments_name_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        WorldModel(**{"team": "yellow", **kwargs})


# -- cameras and merging ------------------------------------------------------------------


def test_overlap_duplicates_merge_to_one_robot_at_the_confidence_weighted_mean():
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    a = det([1, 2], [[1.0, 0.1], [3.0, 3.0]], ori=[3.1, 0.0], conf=[0.9, 0.8])
    b = det([1], [[1.1, 0.2]], ori=[-3.1], conf=[0.3])
    assert feed(wm, [vframe(0, 1, yellow=a, balls=[[1.05, 0.1]]), vframe(1, 1, yellow=b)]) == [True, True]
    f = wm.snapshot()
    assert f.team.ids.tolist() == [1, 2]
    np.testing.assert_allclose(f.team.xy[0], [(0.9 * 1.0 + 0.3 * 1.1) / 1.2, (0.9 * 0.1 + 0.3 * 0.2) / 1.2])
    # the circular mean of 3.1 and -3.1 is near pi, not the arithmetic mean 0
    assert abs(abs(f.team.orientation[0]) - math.pi) < 0.05
    assert f.team.confidence[0] == pytest.approx(0.9)
    assert f.scene is not None and f.scene.team_ids.tolist() == [1, 2]


def test_four_cameras_with_overlaps_give_each_robot_once_where_it_is():
    rng = np.random.default_rng(3)
    y_xy = rng.uniform([-5.5, -4.0], [5.5, 4.0], (11, 2))
    b_xy = rng.uniform([-5.5, -4.0], [5.5, 4.0], (11, 2))
    y_xy[0] = [0.1, -0.05]  # in the overlap of all four cameras, next to the ball
    y_xy[1] = [0.15, 3.0]  # in the overlap of two
    ball = [0.1 + 0.1, -0.05]
    wm = WorldModel(team="yellow", side="negative", preset="ssl-a", hold_frames=1)
    frames = quadrant_frames(1, range(11), y_xy, range(11), b_xy, ball)
    assert sum(len(f.yellow) for f in frames) > 11  # duplicates on the wire
    feed(wm, frames)
    f = wm.snapshot()
    assert f.team.ids.tolist() == list(range(11)) and f.opponents.ids.tolist() == list(range(11))
    np.testing.assert_allclose(f.team.xy, y_xy, atol=1e-12)
    np.testing.assert_allclose(f.opponents.xy, b_xy, atol=1e-12)
    np.testing.assert_allclose(f.ball_xy, ball, atol=1e-12)
    assert f.possessor == 0 and f.scene is not None and f.scene.preset == "ssl-a"


def test_low_confidence_robots_are_left_out_and_counted():
    wm = WorldModel(team="yellow", side="negative", min_confidence=0.2)
    wm.on_vision(simple(0, 1, yellow=det([1, 2, 7], [[-1, 0.5], [2, 2], [0, 0]], conf=[0.9, 0.9, 0.05])), 0.0)
    f = wm.snapshot()
    assert f.team.ids.tolist() == [1, 2]
    assert wm.counters["low_confidence"] == 1


def test_a_stale_frame_of_one_camera_is_dropped_but_other_cameras_are_independent():
    wm = WorldModel(team="yellow")
    assert wm.on_vision(simple(0, 50), 0.0)
    assert not wm.on_vision(simple(0, 49), 0.01)
    assert not wm.on_vision(simple(0, 50), 0.02)  # the same frame again
    assert wm.on_vision(simple(1, 3), 0.03)  # camera 1 counts on its own
    assert wm.counters["stale"] == 2
    assert wm.snapshot().source == "vision:1"


@pytest.mark.parametrize(("n", "t"), [(10, 50 / 60), (500, 50 / 60 - 1.5)], ids=["frame_number", "t_capture"])
def test_a_source_restart_resets_the_camera(n, t):
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_vision(simple(0, 500, t=500 / 60), 0.0)
    moved = det([1, 2], [[-2.0, 0.5], [2.0, 2.0]])
    # going back by a lot: accepted as the camera's new first frame
    assert wm.on_vision(simple(0, n, t=t, yellow=moved, balls=[[-1.9, 0.5]]), 0.01)
    assert wm.counters["restarts"] == 1 and wm.counters["stale"] == 0
    f = wm.snapshot()
    np.testing.assert_allclose(f.team.xy[0], [-2.0, 0.5])
    # and the camera goes on from there: the next frame is newer than the restart
    assert wm.on_vision(simple(0, n + 1, t=t + 1 / 60), 0.02)
    assert not wm.on_vision(simple(0, n, t=t), 0.03)


def test_a_camera_not_heard_from_is_forgotten():
    wm = WorldModel(team="yellow", side="negative", stale_after=0.25)
    wm.on_vision(vframe(0, 1, yellow=det([1], [[-1.0, 0.0]])), 0.0)
    wm.on_vision(vframe(1, 1, yellow=det([2], [[2.0, 0.0]])), 0.1)
    assert wm.snapshot().team.ids.tolist() == [1, 2]
    wm.on_vision(vframe(1, 2, yellow=det([2], [[2.0, 0.0]])), 0.3)  # camera 0 silent for 0.3 s
    assert wm.snapshot().team.ids.tolist() == [2]
    assert wm.counters["forgotten"] == 1


# -- the ball -----------------------------------------------------------------------------


def test_no_ball_gives_no_decision():
    wm = WorldModel(team="yellow")
    wm.on_vision(simple(0, 1, balls=[]), 0.0)
    f = wm.snapshot()
    assert f.scene is None and f.reason == "no ball" and f.ball_xy is None


def test_a_false_ball_far_away_does_not_win_over_the_tracked_one():
    wm = WorldModel(team="yellow", side="negative", ball_jump=1.0, jump_confidence=0.2)
    wm.on_vision(simple(0, 1, balls=[[0.0, 0.0]], ball_conf=[0.9]), 0.0)
    assert wm.snapshot().ball_xy.tolist() == [0.0, 0.0]
    # a slightly more confident detection 5 m away: not clearly higher, the near one stays
    wm.on_vision(simple(0, 2, balls=[[4.0, 3.0], [0.05, 0.0]], ball_conf=[0.95, 0.9]), 0.02)
    np.testing.assert_allclose(wm.snapshot().ball_xy, [0.05, 0.0])
    # a clearly more confident one far away wins (the ball was kicked far)
    wm.on_vision(simple(0, 3, balls=[[4.0, 3.0], [0.05, 0.0]], ball_conf=[0.9, 0.5]), 0.04)
    np.testing.assert_allclose(wm.snapshot().ball_xy, [4.0, 3.0])
    # nothing near the last ball: the most confident candidate
    wm.on_vision(simple(0, 4, balls=[[-3.0, 0.0], [-4.0, 1.0]], ball_conf=[0.4, 0.6]), 0.06)
    np.testing.assert_allclose(wm.snapshot().ball_xy, [-4.0, 1.0])


def test_without_a_last_ball_the_most_confident_wins_and_overlap_copies_are_averaged():
    wm = WorldModel(team="yellow", side="negative")
    wm.on_vision(simple(0, 1, balls=[[3.0, 0.0], [1.0, 1.0]], ball_conf=[0.5, 0.8]), 0.0)
    wm.on_vision(simple(1, 1, balls=[[1.04, 1.0]], ball_conf=[0.4]), 0.0)
    np.testing.assert_allclose(wm.snapshot().ball_xy, [(0.8 * 1.0 + 0.4 * 1.04) / 1.2, 1.0])


# -- geometry -----------------------------------------------------------------------------


def test_the_preset_is_used_until_geometry_arrives_then_the_geometry_and_its_ball_model():
    wm = WorldModel(team="yellow", side="negative", preset="ssl-b", hold_frames=1)
    wm.on_vision(simple(0, 1), 0.0)
    f = wm.snapshot()
    assert f.scene is not None and f.scene.field == FIELD_PRESETS["ssl-b"].field
    assert f.scene.preset == "ssl-b" and f.physics is None
    model = BallModel(acc_slide=-4.0, acc_roll=-0.4, k_switch=0.7)
    wm.on_geometry(
        FieldGeometry(12.0, 9.0, 1.8, 0.3, ball_radius=0.0215, robot_radius=0.085, ball_model=model)
    )
    f = wm.snapshot()
    # no penalty area in the packet: the preset's defense areas stay (they fit)
    assert f.scene is not None and f.scene.field == Field(12.0, 9.0, 1.8, 2.0, 1.0) and f.scene.preset is None
    assert f.scene.robot_radius == 0.085
    assert isinstance(f.physics, RealisticPhysics) and f.physics.ball == model
    assert f.physics.robot_radius == 0.085 and f.physics.v_receive == RealisticPhysics().v_receive
    # geometry without a ball model: the latest geometry decides, so no physics
    wm.on_geometry(FieldGeometry(12.0, 9.0, 1.8, 0.3, defense_width=3.6, defense_depth=1.8))
    assert wm.snapshot().physics is None
    assert wm.field == Field(12.0, 9.0, 1.8, 3.6, 1.8)  # the packet's penalty area


def test_geometry_packets_carry_the_defense_areas_and_refuse_bad_ones():
    from fuzzypass.world.sources.ssl_decode import PacketError, decode_vision
    from fuzzypass.world.sources.ssl_schema import WrapperPacket
    from fuzzypass.world.sources.ssl_synthetic import geometry_packet

    packet = geometry_packet(FIELD_PRESETS["ssl-b"].field)
    geo = decode_vision(packet)[1]
    assert geo is not None and (geo.defense_width, geo.defense_depth) == (2.0, 1.0)
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_geometry(geo)
    assert wm.field == FIELD_PRESETS["ssl-b"].field
    msg = WrapperPacket.FromString(packet)
    msg.geometry.field.penalty_area_width = -5
    with pytest.raises(PacketError, match=r"geometry.field.penalty_area_width: -5 mm must be in \[0, "):
        decode_vision(msg.SerializeToString())
    msg.geometry.field.penalty_area_width = 20000  # wider than the 9 m field: refused by the world model
    geo = decode_vision(msg.SerializeToString())[1]
    wm.on_geometry(geo)
    assert wm.counters["geometry_refused"] == 1 and "defense_width" in (wm.geometry_error or "")
    assert wm.field == FIELD_PRESETS["ssl-b"].field


@pytest.mark.parametrize(
    "bad",
    [FieldGeometry(12.0, 9.0, 10.0, 0.3), FieldGeometry(-12.0, 9.0, 1.8, 0.3), FieldGeometry(12.0, 9.0, 1.8, -1.0),
     FieldGeometry(12.0, 9.0, 1.8, 0.3, robot_radius=0.0), FieldGeometry(math.nan, 9.0, 1.8, 0.3)],
)  # fmt: skip
def test_refused_geometry_keeps_the_previous_field_and_is_counted(bad):
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_geometry(FieldGeometry(12.0, 9.0, 1.8, 0.3))
    wm.on_geometry(bad)
    assert wm.counters["geometry_refused"] == 1 and wm.geometry_error
    wm.on_vision(simple(0, 1), 0.0)
    f = wm.snapshot()
    assert f.scene is not None and f.scene.field == Field(12.0, 9.0, 1.8)


# -- sides --------------------------------------------------------------------------------


def test_defending_the_positive_half_turns_the_world_by_180_degrees():
    frames = [simple(0, 1, yellow=det(Y_IDS, Y_XY, ori=[0.5, -3.0]))]
    kept, turned = WorldModel(team="yellow", side="negative"), WorldModel(team="yellow", side="positive")
    for wm in (kept, turned):
        feed(wm, frames)
    a, b = kept.snapshot(), turned.snapshot()
    assert a.attack_positive and not b.attack_positive
    np.testing.assert_allclose(b.team.xy, -a.team.xy)
    np.testing.assert_allclose(b.opponents.xy, -a.opponents.xy)
    np.testing.assert_allclose(b.ball_xy, -a.ball_xy)
    np.testing.assert_allclose(b.team.orientation, [0.5 - math.pi, -3.0 + math.pi])
    # not a mirror: y changes sign as well
    assert b.team.xy[1].tolist() == [-2.0, -2.0]


@pytest.mark.parametrize(
    ("team", "blue_on_positive", "attack_positive"),
    [("blue", True, False), ("blue", False, True), ("yellow", True, True), ("yellow", False, False)],
)
def test_auto_side_follows_the_referee(team, blue_on_positive, attack_positive):
    wm = WorldModel(team=team, side="auto", attack_positive_default=not attack_positive)
    assert wm.attack_positive is (not attack_positive)  # the default before the referee says
    wm.on_referee(referee("FORCE_START", 1, blue_on_positive=blue_on_positive))
    assert wm.attack_positive is attack_positive
    wm.on_referee(referee("FORCE_START", 1, blue_on_positive=None))  # a packet without it: the last said
    assert wm.attack_positive is attack_positive


def test_the_side_can_change_with_the_same_frames():
    wm = WorldModel(team="blue", side="auto")
    wm.on_vision(simple(0, 1), 0.0)
    wm.on_referee(referee("FORCE_START", 1, blue_on_positive=False))
    first = wm.snapshot().opponents.xy.copy()
    wm.on_referee(referee("FORCE_START", 1, blue_on_positive=True))
    np.testing.assert_allclose(wm.snapshot().opponents.xy, -first)


@given(
    xy=st.lists(st.tuples(st.floats(-20, 20), st.floats(-20, 20)), min_size=1, max_size=30),
    ori=st.floats(-10, 10),
)
def test_turning_twice_is_the_identity(xy, ori):
    once_xy, once_o = turn_half(xy, [ori] * len(xy))
    twice_xy, twice_o = turn_half(once_xy, once_o)
    np.testing.assert_array_equal(twice_xy, np.asarray(xy, dtype=float))
    diff = np.angle(np.exp(1j * (twice_o - ori)))
    assert np.all(np.abs(diff) < 1e-9) and np.all((once_o >= -math.pi) & (once_o < math.pi))


# -- off the field ------------------------------------------------------------------------


def test_robots_past_the_lines_are_clipped_and_past_the_boundary_dropped():
    wm = WorldModel(team="yellow", side="negative", preset="paper", hold_frames=1)  # 15 x 10, boundary 0.3
    yellow = det([1, 2, 4], [[-1.0, 0.5], [7.7, 1.0], [0.0, 5.2]])
    blue = det([3, 5], [[7.9, 0.0], [0.0, -5.1]])
    wm.on_vision(simple(0, 1, yellow=yellow, blue=blue), 0.0)
    f = wm.snapshot()
    assert (f.clipped, f.dropped) == (3, 1)
    assert f.scene is not None
    assert f.scene.team_ids.tolist() == [1, 2, 4] and f.scene.opponent_ids.tolist() == [5]
    np.testing.assert_allclose(f.scene.team_xy, [[-1.0, 0.5], [7.5, 1.0], [0.0, 5.0]])
    np.testing.assert_allclose(f.scene.opponent_xy, [[0.0, -5.0]])
    np.testing.assert_allclose(f.team.xy[1], [7.7, 1.0])  # the frame keeps where it really is
    wm.on_vision(simple(0, 2, yellow=yellow, blue=blue), 0.02)
    wm.snapshot()
    wm.snapshot()  # a repeated snapshot is not a new frame
    assert (wm.counters["clipped"], wm.counters["dropped"]) == (6, 2)


def test_a_scene_the_scenario_refuses_gives_a_reason_not_an_exception():
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_vision(simple(0, 1, yellow=det([1], [[-1.0, 0.5]])), 0.0)  # the possessor has no teammate
    f = wm.snapshot()
    assert f.scene is None and f.possessor == 1
    assert f.reason.startswith("scene refused: team: no teammate")
    wm.on_vision(
        simple(0, 2, yellow=det(range(12), [[-1.0, 0.5]] + [[0.2 * i, 3.0] for i in range(11)])), 0.02
    )
    assert wm.snapshot().reason.startswith("scene refused: team: 12 players")


def test_no_robots_of_ours():
    wm = WorldModel(team="blue", side="negative")
    wm.on_vision(simple(0, 1, blue=EMPTY), 0.0)
    assert wm.snapshot().reason == "no robots of ours"


# -- possession ---------------------------------------------------------------------------


def test_possession_needs_hold_frames_and_hands_over_only_after_hold_frames():
    wm = WorldModel(team="yellow", side="negative", hold_frames=3)
    y = det([1, 2], [[-1.0, 0.5], [-0.8, 0.5]])  # both 0.1 m from the ball, within 0.09 + 0.0215 + 0.05

    def frame(i, ball):
        return simple(0, i + 1, yellow=y, balls=[ball])

    snaps = held(wm, lambda i: frame(i, [-0.99, 0.5]), 3)
    assert [s.possessor for s in snaps] == [None, None, 1]
    assert snaps[0].reason == "nobody has the ball yet (yellow 1 near it for 1 of 3 frames)"
    # robots 1 and 2 equally close, the nearest alternating with noise: no flicker
    snaps = held(wm, lambda i: frame(3 + i, [-0.9 + (1e-4 if i % 2 else -1e-4), 0.5]), 9, t0=0.1)
    assert {s.possessor for s in snaps} == {1}
    # robot 2 clearly nearest: it takes over on the hold_frames-th frame, not before
    snaps = held(wm, lambda i: frame(13 + i, [-0.82, 0.5]), 3, t0=0.3)
    assert [s.possessor for s in snaps] == [1, 1, 2]
    assert all(s.scene is not None and s.scene.possessor == s.possessor for s in snaps)


def test_possession_is_kept_for_hold_frames_out_of_range_then_lost():
    wm = WorldModel(team="yellow", side="negative", hold_frames=3)
    held(wm, lambda i: simple(0, i + 1), 3)
    assert wm.snapshot().possessor == 1
    snaps = held(wm, lambda i: simple(0, 10 + i, balls=[[0.0, -2.0]]), 3, t0=0.1)
    assert [s.possessor for s in snaps] == [1, 1, None]
    assert snaps[-1].reason == "nobody has the ball" and snaps[-1].scene is None


def test_repeated_snapshots_are_not_frames_for_the_hysteresis():
    wm = WorldModel(team="yellow", side="negative", hold_frames=3)
    wm.on_vision(simple(0, 1), 0.0)
    first = wm.snapshot()
    assert all(wm.snapshot() is first for _ in range(5)) and first.possessor is None
    wm.on_referee(referee("FORCE_START", 1))  # a referee change recomputes, but is not a frame
    assert wm.snapshot().possessor is None


def test_an_opponent_nearer_the_ball_has_it():
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_vision(simple(0, 1, blue=det([3], [[-0.86, 0.5]])), 0.0)  # 0.04 m from the ball, ours 0.1 m
    f = wm.snapshot()
    assert f.possessor is None and f.scene is None
    assert f.reason == "opponent has the ball (blue 3)"
    wm.on_vision(simple(0, 2, blue=det([3], [[-0.5, 0.5]])), 0.02)  # it left: ours again
    assert wm.snapshot().possessor == 1


# -- referee ------------------------------------------------------------------------------

GATE = [
    ("HALT", "referee: HALT"),
    ("STOP", "referee: STOP"),
    ("NORMAL_START", ""),
    ("FORCE_START", ""),
    ("DIRECT_FREE_YELLOW", ""),
    ("INDIRECT_FREE_YELLOW", ""),
    ("DIRECT_FREE_BLUE", "referee: DIRECT_FREE_BLUE (theirs)"),
    ("INDIRECT_FREE_BLUE", "referee: INDIRECT_FREE_BLUE (theirs)"),
    ("PREPARE_KICKOFF_YELLOW", ""),
    ("PREPARE_KICKOFF_BLUE", "referee: PREPARE_KICKOFF_BLUE (theirs)"),
    ("PREPARE_PENALTY_YELLOW", "referee: PREPARE_PENALTY_YELLOW"),
    ("PREPARE_PENALTY_BLUE", "referee: PREPARE_PENALTY_BLUE"),
    ("TIMEOUT_YELLOW", "referee: TIMEOUT_YELLOW"),
    ("TIMEOUT_BLUE", "referee: TIMEOUT_BLUE"),
    ("GOAL_YELLOW", "referee: GOAL_YELLOW"),
    ("GOAL_BLUE", "referee: GOAL_BLUE"),
    ("BALL_PLACEMENT_YELLOW", "referee: BALL_PLACEMENT_YELLOW"),
    ("BALL_PLACEMENT_BLUE", "referee: BALL_PLACEMENT_BLUE"),
]


@pytest.mark.parametrize(("command", "reason"), GATE)
def test_each_referee_command_allows_a_pass_or_says_why_not(command, reason):
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_referee(referee(command, 5))
    wm.on_vision(simple(0, 1), 0.0)
    f = wm.snapshot()
    assert f.reason == reason and f.command == command
    assert (f.scene is not None) is (reason == "")
    assert f.possessor == 1  # known even when the referee stops the pass


def test_their_free_kick_is_not_ours_until_the_ball_moved():
    wm = WorldModel(team="blue", side="negative", hold_frames=1)  # blue 3 near the ball
    wm.on_referee(referee("DIRECT_FREE_YELLOW", 1))
    blue = det([3, 4], [[-1.0, 0.5], [2.0, 2.0]])
    wm.on_vision(simple(0, 1, blue=blue, yellow=det([1], [[3.0, 3.0]])), 0.0)
    assert wm.snapshot().reason == "referee: DIRECT_FREE_YELLOW (theirs)"
    wm.on_vision(simple(0, 2, blue=blue, yellow=det([1], [[3.0, 3.0]]), balls=[[-0.88, 0.5]]), 0.02)
    assert wm.snapshot().reason == "referee: DIRECT_FREE_YELLOW (theirs)"  # 0.02 m: not moved yet
    wm.on_referee(referee("DIRECT_FREE_YELLOW", 1))  # the same command repeated changes nothing
    wm.on_vision(simple(0, 3, blue=blue, yellow=det([1], [[3.0, 3.0]]), balls=[[-0.97, 0.5]]), 0.04)
    f = wm.snapshot()
    assert f.reason == "" and f.scene is not None and f.possessor == 3


def test_normal_start_after_their_kickoff_waits_for_the_ball_and_after_ours_does_not():
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_referee(referee("PREPARE_KICKOFF_BLUE", 1))
    wm.on_vision(simple(0, 1), 0.0)
    assert wm.snapshot().reason == "referee: PREPARE_KICKOFF_BLUE (theirs)"
    wm.on_referee(referee("NORMAL_START", 2))
    wm.on_vision(simple(0, 2), 0.02)
    assert wm.snapshot().reason.startswith("referee: NORMAL_START after PREPARE_KICKOFF_BLUE")
    wm.on_vision(simple(0, 3, balls=[[-0.98, 0.5]]), 0.04)  # moved 0.08 m
    assert wm.snapshot().reason == ""
    wm.on_vision(simple(0, 4), 0.06)  # stays in play
    assert wm.snapshot().reason == ""

    ours = WorldModel(team="yellow", side="negative", hold_frames=1)
    ours.on_referee(referee("PREPARE_KICKOFF_YELLOW", 1))
    ours.on_referee(referee("NORMAL_START", 2))
    ours.on_vision(simple(0, 1), 0.0)
    assert ours.snapshot().reason == ""


def test_normal_start_of_a_penalty_is_no_pass():
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_referee(referee("PREPARE_PENALTY_YELLOW", 1))
    wm.on_referee(referee("NORMAL_START", 2))
    wm.on_vision(simple(0, 1), 0.0)
    assert wm.snapshot().reason == "referee: NORMAL_START after PREPARE_PENALTY_YELLOW (penalty)"


def test_before_any_referee_packet_a_pass_is_allowed_unless_configured_otherwise():
    for allow, reason in ((True, ""), (False, "referee: none seen yet")):
        wm = WorldModel(team="yellow", side="negative", hold_frames=1, allow_without_referee=allow)
        wm.on_vision(simple(0, 1), 0.0)
        f = wm.snapshot()
        assert f.reason == reason and f.command is None


def test_an_unknown_command_is_no_pass():
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_referee(RefereeState(0.0, 1, 42, 1))
    wm.on_vision(simple(0, 1), 0.0)
    assert wm.snapshot().reason == "referee: UNKNOWN_42"


# -- tracker ------------------------------------------------------------------------------


def tframe(n, ball=BALL, *, uuid="a", yellow=None, blue=None):
    return TrackedFrame(
        n, n / 60, None if ball is None else np.array(ball, dtype=float), None,
        det(Y_IDS, Y_XY) if yellow is None else yellow, det(B_IDS, B_XY) if blue is None else blue, uuid=uuid,
    )  # fmt: skip


def test_tracker_frames_are_used_directly_with_the_same_rules():
    wm = WorldModel(team="yellow", side="positive", hold_frames=1)
    assert wm.on_tracker(tframe(10), 0.0)
    f = wm.snapshot()
    assert f.source == "tracker" and f.frame_number == 10 and f.possessor == 1
    np.testing.assert_allclose(f.team.xy, -np.array(Y_XY))
    np.testing.assert_allclose(f.ball_xy, -np.array(BALL))
    assert f.scene is not None and f.scene.opponent_ids.tolist() == [3]
    assert not wm.on_tracker(tframe(9), 0.01) and wm.counters["stale"] == 1
    assert wm.on_tracker(tframe(3, uuid="b"), 0.02) and wm.counters["restarts"] == 1
    assert wm.on_tracker(tframe(4, ball=None, uuid="b"), 0.03)
    assert wm.snapshot().reason == "no ball"


def test_the_newest_input_kind_decides():
    wm = WorldModel(team="yellow", side="negative", hold_frames=1)
    wm.on_tracker(tframe(1), 0.0)
    wm.on_vision(simple(2, 7, yellow=det([1, 2, 6], [[-1.0, 0.5], [2.0, 2.0], [1.0, 1.0]])), 0.01)
    f = wm.snapshot()
    assert f.source == "vision:2" and f.team.ids.tolist() == [1, 2, 6]


# -- properties ---------------------------------------------------------------------------

robots = st.lists(
    st.tuples(
        st.integers(0, 15),
        st.floats(-12, 12),
        st.floats(-9, 9),
        st.one_of(st.floats(-4, 4), st.just(math.nan)),
        st.floats(0, 1),
        st.integers(0, 3),
    ),
    max_size=40,
)


def _frames(yellow, blue, balls, n=1):
    out = []
    for cam in range(4):
        ys = [r for r in yellow if r[5] == cam]
        bs = [r for r in blue if r[5] == cam]
        y = det([r[0] for r in ys], [r[1:3] for r in ys], [r[3] for r in ys], [r[4] for r in ys])
        b = det([r[0] for r in bs], [r[1:3] for r in bs], [r[3] for r in bs], [r[4] for r in bs])
        cb = [p for p in balls if p[3] == cam]
        out.append(vframe(cam, n, yellow=y, blue=b, balls=[p[:2] for p in cb], ball_conf=[p[2] for p in cb]))
    return out


@settings(max_examples=60, deadline=None)
@given(
    yellow=robots,
    blue=robots,
    balls=st.lists(
        st.tuples(st.floats(-10, 10), st.floats(-7, 7), st.floats(0, 1), st.integers(0, 3)), max_size=4
    ),
    side=st.sampled_from(["positive", "negative"]),
    team=st.sampled_from(["yellow", "blue"]),
    hold=st.integers(1, 3),
)
def test_random_robot_sets_never_raise_and_scenes_are_on_the_field(yellow, blue, balls, side, team, hold):
    wm = WorldModel(team=team, side=side, hold_frames=hold, preset="ssl-a")
    for n in range(1, hold + 1):
        feed(wm, _frames(yellow, blue, balls, n), n / 60)
        f = wm.snapshot()
        assert isinstance(f.reason, str) and (f.scene is None) is (f.reason != "")
        if f.scene is not None:
            s = f.scene
            assert s.field.contains(s.team_xy).all() and s.field.contains(s.opponent_xy).all()
            assert f.possessor in s.team_ids.tolist()
        assert len(np.unique(f.team.ids)) == len(f.team)
        assert len(np.unique(f.opponents.ids)) == len(f.opponents)


@settings(max_examples=40, deadline=None)
@given(yellow=robots, blue=robots)
def test_the_two_sides_see_the_same_world_turned(yellow, blue):
    frames = _frames(yellow, blue, [(0.0, 0.0, 0.9, 0)])
    neg, pos = WorldModel(team="yellow", side="negative"), WorldModel(team="yellow", side="positive")
    feed(neg, frames)
    feed(pos, frames)
    a, b = neg.snapshot(), pos.snapshot()
    assert a.team.ids.tolist() == b.team.ids.tolist() and (a.clipped, a.dropped) == (b.clipped, b.dropped)
    np.testing.assert_allclose(b.team.xy, -a.team.xy)
    np.testing.assert_allclose(b.opponents.xy, -a.opponents.xy)

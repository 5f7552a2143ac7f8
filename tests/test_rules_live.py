"""The game's rules hold for live decisions: a synthetic Division A game through the decision loop."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("google.protobuf")

from fuzzypass.decisions import Decider
from fuzzypass.geometry import segment_gap
from fuzzypass.pass_rules import radii
from fuzzypass.world.live import WorldModel
from fuzzypass.world.sources.ssl_game import write_game_log
from fuzzypass.world.sources.ssl_log import LogReader
from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE


@pytest.mark.parametrize("physics", ["paper", "realistic"])
def test_no_live_best_pass_breaks_a_rule(tmp_path, physics):
    log = tmp_path / "game.log"
    write_game_log(str(log), seconds=6.0, seed=5, preset="ssl-a", scenes=6, segment=1.0)
    decider = Decider(WorldModel(team="yellow", preset="paper"), physics=physics)
    checked = 0
    robot, touch = radii(physics if physics == "paper" else decider.physics)
    with LogReader(str(log)) as reader:
        for k, record in enumerate(reader):
            stream = STREAM_OF_LOG_TYPE.get(record.kind)
            if stream is None or not decider.feed(stream, record.payload, record.t_ns):
                continue
            if k % 7:  # every seventh frame is plenty (the scenes change every second)
                decider.discard()
                continue
            taken = decider.take()
            assert taken is not None
            line = decider.finish([taken])[0]
            scene, plan = taken.scene, line["plan"]
            if scene is None or plan is None or plan["best"]["grade"] is None:
                continue
            # the geometry packet's penalty area replaced the paper preset's none
            assert scene.field.has_defense_areas
            best = plan["best"]
            point = np.array(best["pass_point"])
            assert not scene.field.in_defense_area(point, robot)
            others = (scene.team_ids != best["receiver"]) & (scene.team_ids != scene.possessor)
            gap = segment_gap(scene.possessor_xy, point, scene.team_xy[others])
            assert (gap > touch).all()
            checked += 1
    assert checked >= 30


@pytest.mark.parametrize("physics", ["paper", "realistic"])
def test_no_best_pass_of_a_thousand_scenes_breaks_a_rule(physics):
    import fuzzypass
    from fuzzypass.world import random_scenes

    robot, touch = radii(physics)
    for preset, seed in (("ssl-a", 11), ("ssl-b", 12)):
        scenes = random_scenes(seed, 500, preset)
        d = fuzzypass.decide(scenes, physics=None if physics == "paper" else physics)
        rows = np.arange(len(scenes))
        point = d.pass_points()[rows, d.best]
        legal = np.isfinite(d.grade[rows, d.best])
        assert legal.all()
        assert not (scenes.field.in_defense_area(point, robot) & legal).any()
        n = scenes.team_xy.shape[1]
        receiver = d.receiver_index[rows, d.best]
        passer = (scenes.team_ids == scenes.possessor[:, None]).argmax(axis=1)
        others = (np.arange(n) != receiver[:, None]) & (np.arange(n) != passer[:, None])
        gap = segment_gap(scenes.possessor_xy, point, scenes.team_xy)  # (S, n)
        assert not ((gap <= touch) & others).any()

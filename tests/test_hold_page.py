"""The held choice everywhere a decision is shown (issue 27): the spec, the many-logs replay, serve, the page.

The smooth synthetic game of :mod:`test_hysteresis` (one robot holds the ball the whole time) is
replayed with ``replay --hold`` and walked through with :class:`fuzzypass.games.follow.Follower`
and the page's frame route; the choices must be the same frame for frame.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import pytest

from fuzzypass.cli import main
from fuzzypass.games import DeciderSpec, GameLog
from fuzzypass.games.follow import Follower
from test_hysteresis import replay, write_smooth_game

pytest.importorskip("google.protobuf")

SPEC = DeciderSpec(team="yellow")


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def smooth(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("holdpage") / "smooth.log"
    write_smooth_game(path, 12.0)
    return path


@pytest.fixture(scope="module")
def replayed(smooth: Path) -> dict[int, Any]:
    """``replay --hold 0.1``'s choice by frame number."""
    return {ln["frame"]: ln["choice"] for ln in replay(smooth, "--hold", "0.1")}


def test_the_spec_carries_the_hold_to_its_deciders() -> None:
    assert SPEC.hold == 0.1 and SPEC().hold == 0.1
    assert DeciderSpec(hold=0.4)().hold == 0.4 and DeciderSpec(hold=0.0)().hold == 0.0
    with pytest.raises(ValueError, match="hold margin"):
        DeciderSpec(hold=-1.0)()


def test_many_logs_and_parts_take_any_hold(smooth: Path, tmp_path: Path) -> None:
    one = {ln["frame"]: ln["choice"] for ln in replay(smooth, "--hold", "0.3")}
    code, _, err = run("replay", str(smooth), "--team", "yellow", "--hold", "0.3", "--out-dir", str(tmp_path))
    assert code == 0, err
    lines = [json.loads(x) for x in (tmp_path / "smooth.decisions.jsonl").read_text().splitlines()]
    assert [ln["choice"] for ln in lines] == [one[ln["frame"]] for ln in lines]
    assert any(ln["choice"] and ln["choice"]["kept"] for ln in lines)
    parts = tmp_path / "parts"
    code, _, err = run(
        "replay",
        str(smooth),
        "--team",
        "yellow",
        "--hold",
        "0.3",
        "--part-seconds",
        "10",
        "--out-dir",
        str(parts),
    )
    assert code == 0, err
    lines = [json.loads(x) for x in (parts / "smooth.decisions.jsonl").read_text().splitlines()]
    head = [ln for ln in lines if ln["timestamp"] < lines[0]["timestamp"] + 9.9]  # the first part's
    assert len(head) > 500 and [ln["choice"] for ln in head] == [one[ln["frame"]] for ln in head]
    code, _, err = run(
        "replay", str(smooth), "--team", "yellow", "--hold", "0", "--out-dir", str(tmp_path / "off")
    )
    assert code == 0, err
    lines = [json.loads(x) for x in (tmp_path / "off" / "smooth.decisions.jsonl").read_text().splitlines()]
    assert lines and not any(ln["choice"] and ln["choice"]["kept"] for ln in lines)
    code, _, err = run("replay", str(smooth), "--team", "both", "--hold", "-1", "--out-dir", str(parts))
    assert code == 2 and "--hold" in err and "Traceback" not in err


def test_serve_takes_hold_for_its_games(smooth: Path) -> None:
    from fuzzypass.cli.options import CommandParser, Streams
    from fuzzypass.cli.serve import _game_decider, add_serve_parser
    from fuzzypass.model import get_model

    for bad in ("-0.1", "nan", "wide"):
        code, _, err = run("serve", "--log", str(smooth), "--hold", bad)
        assert code == 2 and "--hold" in err and "Traceback" not in err
    sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
    add_serve_parser(sub)
    streams = Streams(io.StringIO(), io.StringIO(), io.StringIO(""))
    for argv, want in ((["--log", "g.log"], 0.1), (["--log", "g.log", "--hold", "0.25"], 0.25)):
        args = sub.choices["serve"].parse_args(argv)
        spec = _game_decider(args, streams, get_model(None), None)
        assert spec.hold == want and spec().hold == want


def test_stepping_forward_holds_as_replay_does_and_a_seek_starts_fresh(
    smooth: Path, replayed: dict[int, Any]
) -> None:
    with GameLog.open(smooth) as game:
        walk = Follower(game, SPEC)
        line, _ = walk.frame_at(0.0)
        got = [line]
        for _ in range(90):  # 1.5 s frame by frame, from the log's start (where replay's hold begins)
            line, _ = walk.frame_at(game.step(line["t"], 1))
            got.append(line)
        assert got[0]["hold"] == {"fresh": True, "since": got[0]["t"]}
        assert all(g["hold"] == {"fresh": False, "since": got[0]["t"]} for g in got[1:])
        assert [g["choice"] for g in got] == [replayed[g["frame"]] for g in got]
        kept = [g for g in got if g["choice"] and g["choice"]["kept"]]
        assert kept  # the stretch holds a pass that another outgrades ...
        seeks = [game.state_at(g["t"], SPEC)[0]["choice"] for g in kept[:3]]
        assert all(not c["kept"] for c in seeks)  # ... which a fresh seek there would not
        played, _ = walk.frame_at(line["t"] + 0.75)  # playing: every frame between is planned
        assert not played["hold"]["fresh"] and played["choice"] == replayed[played["frame"]]
        back, _ = walk.frame_at(1.0)
        assert back["hold"] == {"fresh": True, "since": back["t"]}
        far, _ = walk.frame_at(back["t"] + 3.0)  # more than a second on: a seek
        assert far["hold"]["fresh"] and far["choice"] == game.state_at(far["t"], SPEC)[0]["choice"]
        assert walk.frame_at(far["t"])[0] is far  # the same frame again: as shown


def test_the_frame_route_walks_per_browser(smooth: Path, replayed: dict[int, Any]) -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web import create_app

    with TestClient(create_app(log=smooth, replay_decider=SPEC)) as a, TestClient(a.app) as b:
        frame = a.get("/api/replay/frame", params={"t": 0.0}).json()
        assert frame["decision"]["hold"]["fresh"] is True
        for _ in range(40):
            frame = a.get("/api/replay/frame", params={"t": frame["t"], "step": 1}).json()
            assert frame["decision"]["hold"]["fresh"] is False
            assert frame["decision"]["choice"] == replayed[frame["frame"]]
        other = b.get("/api/replay/frame", params={"t": frame["t"], "step": 1}).json()
        assert other["decision"]["hold"]["fresh"] is True  # another browser: its own walk
        seek = a.get("/api/replay/frame", params={"t": 0.5}).json()
        assert seek["decision"]["hold"] == {"fresh": True, "since": seek["t"]}


def test_a_log_whose_clock_steps_back_walks_on(smooth: Path, tmp_path: Path) -> None:
    """Frames after the receive clock stepped back are named by the time seeks search (its running maximum).

    Play asks for times from the frame shown on; a frame named by its own earlier time would be
    found before the frame shown, and every such step would be a seek that starts the choice afresh.
    """
    from fuzzypass.world.sources.ssl_log import LogReader, LogWriter

    stepped = tmp_path / "stepped.log"
    with LogReader(smooth) as r, LogWriter(stepped) as w:
        records = list(r)
        t0 = records[0].t_ns
        for rec in records:
            late = rec.t_ns - t0 > 2_000_000_000
            w.write(rec.t_ns - (12_000_000 if late else 0), rec.kind, rec.payload)
    with GameLog.open(stepped) as game:
        assert (game.index.t_search > game.index.t)[game.index.frames].any()  # frames in the step
        walk = Follower(game, SPEC)
        line, _ = walk.frame_at(1.9)
        got = []
        for _ in range(12):  # over the step, frame by frame, and as Play asks: just after the frame shown
            line, _ = walk.frame_at(game.step(line["t"], 1))
            got.append(line)
            line, _ = walk.frame_at(line["t"] + 1e-4)
            got.append(line)
        assert all(g["hold"]["fresh"] is False for g in got), [g["hold"] for g in got]
        assert [g["t"] for g in got] == sorted(g["t"] for g in got)

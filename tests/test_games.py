"""Recorded and live games for the page: the log index, seeking, the strip, moments and their routes.

Logs are written by :func:`fuzzypass.world.sources.ssl_game.write_game_log`
(11 v 11, 4 cameras, 60 Hz unless a test says otherwise); the live feed is fed
over loopback UDP only.
"""

from __future__ import annotations

import gzip
import io
import json
import os
import random
import time
from pathlib import Path
from typing import Any

import pytest

from fuzzypass.cli import main
from fuzzypass.decisions import Decider
from fuzzypass.games import GameLog, moments
from fuzzypass.world.live import WorldModel
from fuzzypass.world.sources.ssl_game import write_game_log
from fuzzypass.world.sources.ssl_log import LogFormatError

pytest.importorskip("google.protobuf")


def factory() -> Decider:
    return Decider(WorldModel(team="yellow", preset="ssl-a"))


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def short_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 36 s game: two halves, a STOP at 30 s, six scenes of 5 s."""
    path = tmp_path_factory.mktemp("games") / "short.log"
    write_game_log(str(path), 36.0)
    return path


@pytest.fixture(scope="module")
def short_game(short_log: Path) -> Any:
    with GameLog.open(short_log) as game:
        yield game


def test_the_index_counts_frames_and_reads_the_referee_timeline(short_log: Path, short_game: Any) -> None:
    g = short_game
    assert g.frames == 36 * 60 * 4  # every camera packet; the geometry-only packets are not frames
    assert g.duration == pytest.approx(36.0, abs=0.02)
    assert [s["stage"] for s in g.stages] == ["NORMAL_FIRST_HALF", "NORMAL_SECOND_HALF"]
    assert g.stages[1]["t"] == pytest.approx(18.0, abs=0.11)
    assert [c["command"] for c in g.commands] == ["NORMAL_START", "STOP", "FORCE_START"]
    assert g.commands[1]["t"] == pytest.approx(30.0, abs=0.11)
    ticks = g.frame_times()  # one world frame = the four cameras of one frame number
    assert ticks.size == 36 * 60
    assert float(ticks[1] - ticks[0]) == pytest.approx(1 / 60, abs=1e-6)


def test_a_gz_log_is_decompressed_once_and_its_temporary_file_removed(
    tmp_path: Path, short_log: Path
) -> None:
    gz = tmp_path / "short.log.gz"
    with open(short_log, "rb") as src, gzip.open(gz, "wb") as dst:
        dst.write(src.read())
    game = GameLog.open(gz)
    try:
        assert game.name == "short.log.gz" and game.path != str(gz) and os.path.exists(game.path)
        assert game.frames == 36 * 60 * 4
        a, _ = game.state_at(12.0, factory)
    finally:
        game.close()
    assert not os.path.exists(game.path) and gz.exists()
    with GameLog.open(short_log) as plain:
        b, _ = plain.state_at(12.0, factory)
    assert a["plan"] == b["plan"]


def test_a_file_that_is_not_a_log_names_the_byte(tmp_path: Path) -> None:
    bad = tmp_path / "bad.log"
    bad.write_bytes(b"SSL_LOG_FILE\x00\x00\x00\x09" + b"\x00" * 20)
    with pytest.raises(LogFormatError, match="byte 12: unknown format version 9"):
        GameLog.open(bad)


def test_a_seek_gives_the_decision_replay_made_for_that_frame(short_log: Path, short_game: Any) -> None:
    code, out, _ = run("replay", str(short_log), "--team", "yellow", "--field", "ssl-a")
    assert code == 0
    by_frame: dict[int, dict[str, Any]] = {}
    for text in out.splitlines():
        line = json.loads(text)
        by_frame[line["frame"]] = line  # the last camera's decision of each frame
    seen_plans = 0
    for t in (0.9, 7.3, 16.1, 24.5, 31.0, 35.0):
        line, world = short_game.state_at(t, factory)
        want = by_frame[line["frame"]]
        # the newest frame at t (each is sent 5 ms after its capture)
        assert line["frame"] == world.frame_number == int((t - 0.0053) * 60)
        assert line["possessor"] == want["possessor"] and line["reason"] == want["reason"]
        assert (line["plan"] is None) == (want["plan"] is None)
        if line["plan"] is not None:
            seen_plans += 1
            assert line["plan"]["best"]["receiver"] == want["plan"]["best"]["receiver"]
            assert line["plan"]["best"]["grade"] == pytest.approx(want["plan"]["best"]["grade"], abs=1e-9)
    assert seen_plans >= 4  # the STOP at 31 s has none
    again, _ = short_game.state_at(24.5, factory)
    assert again["plan"] == short_game.state_at(24.5, factory)[0]["plan"]  # deterministic


def test_step_goes_to_the_previous_and_next_frame(short_game: Any) -> None:
    t = short_game.state_at(10.0, factory)[0]["t"]
    nxt, prev = short_game.step(t, 1), short_game.step(t, -1)
    assert nxt - t == pytest.approx(1 / 60, abs=1e-6) and t - prev == pytest.approx(1 / 60, abs=1e-6)
    assert short_game.state_at(nxt, factory)[0]["frame"] == short_game.state_at(t, factory)[0]["frame"] + 1
    assert short_game.step(-5.0, -1) == short_game.frame_times()[0]
    assert short_game.step(1e6, 1) == short_game.frame_times()[-1]
    with pytest.raises(ValueError, match="t: nan"):
        short_game.state_at(float("nan"), factory)


def test_seek_on_a_ten_minute_game_takes_under_200_ms(tmp_path: Path) -> None:
    path = tmp_path / "ten.log"
    began = time.perf_counter()
    info = write_game_log(str(path), 600.0)
    wrote = time.perf_counter() - began
    assert info["vision"] == 600 * 60 * 4
    began = time.perf_counter()
    with GameLog.open(path) as game:
        indexed = time.perf_counter() - began
        rng = random.Random(13)
        times = []
        for _ in range(30):
            t0 = time.perf_counter()
            line, _ = game.state_at(rng.uniform(0.0, 600.0), factory)
            times.append((time.perf_counter() - t0) * 1e3)
            assert line["frame"] >= 0
    times.sort()
    print(
        f"\n10-minute 11v11 60 Hz 4-camera log ({path.stat().st_size / 1e6:.0f} MB, {info['vision']} packets): "
        f"written in {wrote:.1f} s, indexed in {indexed:.2f} s; seek median {times[15]:.1f} ms, "
        f"max {times[-1]:.1f} ms over 30 seeks"
    )
    assert times[-1] < 200.0


def test_the_strip_and_its_moments_agree_with_seeking(short_game: Any) -> None:
    samples = short_game.strip(factory, 4.0)
    assert len(samples) == int(short_game.duration * 4) + 1
    assert [s.t for s in samples[:3]] == [0.0, 0.25, 0.5]
    graded = [s for s in samples if s.grade is not None]
    assert len(graded) > len(samples) // 2
    assert all(s.grade is None for s in samples if 30.1 < s.t < 34.0)  # STOP: no plan
    best = moments(samples, 5, min_gap=3.0)
    assert 1 <= len(best) <= 5
    grades = [m["grade"] for m in best]
    assert grades == sorted(grades, reverse=True) and grades[0] == max(s.grade for s in graded)
    ts = [m["t"] for m in best]
    assert all(abs(a - b) >= 3.0 for i, a in enumerate(ts) for b in ts[i + 1 :])
    for m in best:  # clicking a moment shows that pass
        line, _ = short_game.state_at(m["t"], factory)
        assert line["plan"]["best"]["grade"] == pytest.approx(m["grade"], abs=1e-9)
        assert line["plan"]["best"]["receiver"] == m["receiver"] and line["possessor"] == m["possessor"]


def test_replay_moments_prints_the_moments_as_json_lines(short_log: Path, short_game: Any) -> None:
    code, out, err = run("replay", str(short_log), "--team", "yellow", "--field", "ssl-a", "--moments", "3")
    assert code == 0, err
    got = [json.loads(line) for line in out.splitlines()]
    want = moments(short_game.strip(factory, 4.0), 3)
    assert got == json.loads(json.dumps(want))
    assert [set(m) for m in got] == [{"t", "possessor", "receiver", "grade", "pass_point"}] * 3
    code, out, err = run("replay", str(short_log), "--team", "yellow", "--moments", "0")
    assert code == 2 and out == "" and "--moments" in err


def test_replay_moments_on_a_bad_file_says_where(tmp_path: Path) -> None:
    bad = tmp_path / "x.log"
    bad.write_bytes(b"hello")
    code, out, err = run("replay", str(bad), "--team", "yellow", "--moments", "3")
    assert code == 2 and out == "" and "byte 0: not an SSL log file" in err

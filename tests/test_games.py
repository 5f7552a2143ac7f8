"""Recorded and live games for the page: the log index, seeking, the strip, moments and their routes.

Logs are written by :func:`fuzzypass.world.sources.ssl_game.write_game_log`
(11 v 11, 4 cameras, 60 Hz unless a test says otherwise); the live feed is fed
over loopback UDP only.
"""

from __future__ import annotations

import bisect
import gzip
import io
import json
import os
import random
import time
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzypass.cli import main
from fuzzypass.decisions import Decider
from fuzzypass.games import GameLog, moments
from fuzzypass.world.live import WorldModel
from fuzzypass.world.sources.ssl_game import write_game_log
from fuzzypass.world.sources.ssl_log import LogFormatError
from loopback import LoopbackSender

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


@pytest.fixture(scope="module")
def short_strip(short_game: Any) -> list[Any]:
    """The short game's strip at 4 samples a second (one pass: a few seconds)."""
    return list(short_game.strip(factory, 4.0))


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
    # the first 17.5 s (4200 camera packets) of the replay
    code, out, _ = run(
        "replay", str(short_log), "--team", "yellow", "--field", "ssl-a", "--max-frames", "4200"
    )
    assert code == 0
    by_frame: dict[int, dict[str, Any]] = {}
    for text in out.splitlines():
        line = json.loads(text)
        by_frame[line["frame"]] = line  # the last camera's decision of each frame
    seen_plans = 0
    for t in (0.9, 5.0, 7.3, 12.2, 16.1, 17.4):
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
    assert seen_plans >= 4
    again, _ = short_game.state_at(12.2, factory)
    assert again["plan"] == short_game.state_at(12.2, factory)[0]["plan"]  # deterministic


def test_step_goes_to_the_previous_and_next_frame(short_game: Any) -> None:
    t = short_game.state_at(10.0, factory)[0]["t"]
    nxt, prev = short_game.step(t, 1), short_game.step(t, -1)
    assert nxt - t == pytest.approx(1 / 60, abs=1e-6) and t - prev == pytest.approx(1 / 60, abs=1e-6)
    assert short_game.state_at(nxt, factory)[0]["frame"] == short_game.state_at(t, factory)[0]["frame"] + 1
    assert short_game.step(-5.0, -1) == short_game.frame_times()[0]
    assert short_game.step(1e6, 1) == short_game.frame_times()[-1]
    with pytest.raises(ValueError, match="t: nan"):
        short_game.state_at(float("nan"), factory)


def test_seek_on_a_ten_minute_game_finds_the_newest_frame_at_or_before_any_time(tmp_path: Path) -> None:
    """A seek anywhere in a 10-minute 11 v 11 log shows the frame at or just before that time.

    How fast it is (target: 200 ms at most) is measured by ``make bench`` (``benchmarks/live.py``,
    ``bench_seek``), not asserted here.
    """
    path = tmp_path / "ten.log"
    info = write_game_log(str(path), 600.0)
    assert info["vision"] == 600 * 60 * 4
    with GameLog.open(path) as game:
        frame_times = game.frame_times()
        assert len(frame_times) == 600 * 60 and game.duration == pytest.approx(600.0, abs=0.02)
        rng = random.Random(13)
        for t in [rng.uniform(0.0, 600.0) for _ in range(30)] + [0.0, 599.999]:
            line, world = game.state_at(t, factory)
            j = bisect.bisect_right(frame_times, t) - 1  # the last whole world frame at or before t
            if j < 0:  # before the first frame: the first one
                assert line["t"] <= frame_times[0] + 1e-6 and line["frame"] == 0, (t, line["t"])
            else:  # that frame, or a camera of the next one that came before t
                assert frame_times[j] - 1e-6 <= line["t"] <= t + 1e-6, (t, line["t"])
            assert j == len(frame_times) - 1 or game.step(line["t"], 1) > t
            assert world.possessor == line["possessor"]


def test_the_strip_and_its_moments_agree_with_seeking(short_game: Any, short_strip: list[Any]) -> None:
    samples = short_strip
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


def test_replay_moments_prints_the_moments_as_json_lines(short_log: Path, short_strip: list[Any]) -> None:
    code, out, err = run("replay", str(short_log), "--team", "yellow", "--field", "ssl-a", "--moments", "3")
    assert code == 0, err
    got = [json.loads(line) for line in out.splitlines()]
    want = moments(short_strip, 3)
    assert got == json.loads(json.dumps(want))
    assert [set(m) for m in got] == [{"t", "possessor", "receiver", "grade", "pass_point"}] * 3
    code, out, err = run("replay", str(short_log), "--team", "yellow", "--moments", "0")
    assert code == 2 and out == "" and "--moments" in err


def test_replay_moments_on_a_bad_file_says_where(tmp_path: Path) -> None:
    bad = tmp_path / "x.log"
    bad.write_bytes(b"hello")
    code, out, err = run("replay", str(bad), "--team", "yellow", "--moments", "3")
    assert code == 2 and out == "" and "byte 0: not an SSL log file" in err


# -- the routes ----------------------------------------------------------------------------


def wait_strip(client: Any, limit: float = 300.0) -> dict[str, Any]:
    """The replay's strip once it is whole (or as far as it got in ``limit`` s: a few s when idle)."""
    deadline = time.monotonic() + limit
    while True:
        strip: dict[str, Any] = client.get("/api/replay/strip").json()
        if strip["done"] >= 1.0 or time.monotonic() > deadline:
            return strip
        time.sleep(0.1)


def test_without_a_game_the_routes_say_what_to_do() -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web import create_app

    client = TestClient(create_app())
    assert client.get("/api/games").json() == {
        "live": False,
        "log": None,
        "opens": None,  # the page opens in the sandbox
        "team": {"live": None, "replay": "yellow"},
    }
    for path in ("/api/replay/info", "/api/replay/frame?t=1", "/api/replay/strip", "/api/replay/moments"):
        r = client.get(path)
        assert r.status_code == 404 and "serve --log" in r.json()["detail"], path
    for path in ("/api/live/frame", "/api/live/stream"):
        r = client.get(path)
        assert r.status_code == 404 and "serve --live" in r.json()["detail"], path


def test_the_replay_routes_serve_the_timeline_frames_strip_and_moments(
    short_log: Path, short_game: Any, short_strip: list[Any]
) -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web import create_app
    from fuzzypass.world import Scenario

    with TestClient(create_app(log=short_log, replay_decider=factory)) as client:
        assert client.get("/api/games").json()["log"] == {
            "name": "short.log",
            "duration": short_game.duration,
            "frames": short_game.frames,
        }
        strip = wait_strip(client)
        assert strip["done"] == 1.0
        assert strip["samples"] == [s.to_dict() for s in short_strip]
        info = client.get("/api/replay/info").json()
        assert info["commands"] == short_game.commands and info["stages"] == short_game.stages
        assert (
            info["t_start"] == pytest.approx(1_700_000_000.0, abs=0.01)
            and info["frames"] == short_game.frames
        )
        ours = [p for p in info["possession"] if p["ours"]]
        assert ours and all(p["t0"] < p["t1"] for p in info["possession"])

        frame = client.get("/api/replay/frame", params={"t": 12.0}).json()
        line, _ = short_game.state_at(12.0, factory)
        assert frame["t"] == line["t"] and frame["frame"] == line["frame"]
        assert frame["decision"]["plan"] == json.loads(json.dumps(line["plan"]))
        w = frame["world"]
        assert [r["id"] for r in w["team"]] == list(range(1, 12)) and len(w["opponents"]) == 11
        assert w["possessor"] == line["possessor"] and w["command"] == "NORMAL_START"
        assert w["stage"] == "NORMAL_FIRST_HALF" and w["field"] == {
            "length": 12.0,
            "width": 9.0,
            "goal_width": 1.8,
            "defense_width": 3.6,  # the geometry packet's penalty area
            "defense_depth": 1.8,
        }
        scene = Scenario.from_dict(frame["scenario"])  # pause: the page edits this scene
        assert scene.possessor == line["possessor"]
        seek_ms = frame["stats"]["seek_ms"]  # the seek's own time (how fast: make bench, benchmarks/live.py)
        assert isinstance(seek_ms, float) and seek_ms >= 0.0

        nxt = client.get("/api/replay/frame", params={"t": frame["t"], "step": 1}).json()
        prev = client.get("/api/replay/frame", params={"t": frame["t"], "step": -1}).json()
        assert (prev["frame"], nxt["frame"]) == (frame["frame"] - 1, frame["frame"] + 1)
        assert nxt["t"] - frame["t"] == pytest.approx(1 / 60, abs=1e-6)
        late = client.get("/api/replay/frame", params={"t": 31.0}).json()
        assert (
            late["decision"]["reason"] == "referee: STOP" and late["world"]["stage"] == "NORMAL_SECOND_HALF"
        )

        best = client.get("/api/replay/moments", params={"n": 3}).json()
        assert best == json.loads(json.dumps(moments(short_strip, 3)))
        r = client.get("/api/replay/moments", params={"n": 3, "format": "jsonl"})
        assert r.headers["content-disposition"] == 'attachment; filename="short-moments.jsonl"'
        assert [json.loads(x) for x in r.text.splitlines()] == best

        for params, field in (({"t": "soon"}, "t"), ({"t": 1, "step": 2}, "step")):
            r = client.get("/api/replay/frame", params=params)
            assert r.status_code == 422 and r.json()["field"].endswith(field)
        r = client.get("/api/replay/moments", params={"n": 0})
        assert r.status_code == 422 and r.json()["field"].endswith("n")


def test_uploading_a_log_streams_it_and_opens_it(tmp_path: Path) -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web import create_app

    small = tmp_path / "small.log.gz"
    write_game_log(str(small), 3.0, players=4, cameras=2, hz=30)
    data = small.read_bytes()
    with TestClient(create_app(replay_decider=factory, max_upload=len(data) + 4096)) as client:
        r = client.post("/api/replay/open", params={"name": "small.log.gz"}, content=data)
        assert r.status_code == 200, r.text
        assert r.json()["name"] == "small.log.gz" and r.json()["frames"] == 3 * 30 * 2
        assert client.get("/api/replay/frame", params={"t": 2.0}).json()["frame"] == 59
        r = client.post("/api/replay/open", files={"file": ("form.log.gz", data, "application/octet-stream")})
        assert r.status_code == 200, r.text
        assert client.get("/api/games").json()["log"]["name"] == "form.log.gz"
        r = client.post("/api/replay/open", params={"name": "notes.txt"}, content=b"hello, not a log")
        assert r.status_code == 400 and r.json()["detail"].startswith("notes.txt: byte 0: not an SSL log")
        r = client.post("/api/replay/open", content=data + b"\x00" * 8192)
        assert r.status_code == 413 and "larger than" in r.json()["detail"]
        assert client.post("/api/replay/open", content=b"").status_code == 400
        assert (
            client.get("/api/games").json()["log"]["name"] == "form.log.gz"
        )  # the refused ones changed nothing
        held = client.app.state.games.log.path  # type: ignore[attr-defined]
        assert os.path.exists(held)
    assert not os.path.exists(held)  # the server deletes its copy when it stops


# -- live ------------------------------------------------------------------------------------


def sse_frames(text: str) -> list[dict[str, Any]]:
    return [json.loads(line[6:]) for line in text.splitlines() if line.startswith("data: ")]


def test_the_live_stream_shows_the_moving_game_frame_after_frame() -> None:
    """The stream sends the newest frames in order while the game moves.

    Its rate against the target of 30 world frames a second is measured by ``make bench``
    (``benchmarks/live.py``, ``bench_stream``); here it only has to keep coming.
    """
    from fastapi.testclient import TestClient

    from fuzzypass.web import create_app
    from fuzzypass.web.live_feed import LiveFeed
    from fuzzypass.world import Scenario
    from fuzzypass.world.sources.udp import Address

    streams = {"vision": Address("127.0.0.1", 0), "referee": Address("127.0.0.1", 0)}
    feed = LiveFeed(streams, factory())
    ports = feed.receiver.bound("vision").port, feed.receiver.bound("referee").port
    # the sender stops when the block ends; its 120 s only bound a stream that never ends
    with TestClient(create_app(live=feed)) as client, LoopbackSender(*ports, seconds=120.0, step=0.002):
        assert client.get("/api/games").json() == {
            "live": True,
            "log": None,
            "opens": None,
            "team": {"live": "yellow", "replay": "yellow"},
        }
        deadline = time.monotonic() + 60
        while client.get("/api/live/frame").status_code == 404:
            assert time.monotonic() < deadline, "no live frame in 60 s"
            time.sleep(0.05)
        with client.stream("GET", "/api/live/stream", params={"max_events": 90}) as r:
            assert r.headers["content-type"].startswith("text/event-stream")
            frames = sse_frames(r.read().decode())
        paused = client.get("/api/live/frame").json()
    assert len(frames) == 90
    numbers = [f["frame"] for f in frames]
    assert numbers == sorted(numbers)  # never an older frame (two cameras may share a frame number)
    span = frames[-1]["t"] - frames[0]["t"]
    rate = (len(set(numbers)) - 1) / span  # world frames shown per second of the game
    print(
        f"\nlive stream: {rate:.0f} frames/s over {span:.2f} s, latency {frames[-1]['stats']['latency_ms']} ms"
    )
    # About 50 on an idle machine (the sender sends 60); a stream that shows only some of the
    # frames, or sends one frame again and again, has far fewer new frames per second of the game.
    assert rate >= 5.0
    xs = {round(f["world"]["team"][0]["x"], 3) for f in frames}
    assert len(xs) > 10  # the robots move
    bests = {
        (f["decision"]["possessor"], (f["decision"]["plan"] or {}).get("best", {}).get("receiver"))
        for f in frames
    }
    assert len(bests) >= 2  # the best pass changes with the scene
    last = frames[-1]
    assert last["world"]["command"] == "FORCE_START" and last["stats"]["fps"] > 0
    assert set(last["stats"]["dropped"]) >= {"malformed", "stale"}
    scene = Scenario.from_dict(paused["scenario"])
    assert scene.team_ids.tolist() == [r["id"] for r in paused["world"]["team"]]


# -- fuzzypass serve --live / --log ----------------------------------------------------------


def free_port(kind: int) -> int:
    import socket

    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_serve_refuses_stream_options_without_live_and_a_bad_log(tmp_path: Path) -> None:
    port = str(free_port(1))
    code, _, err = run("serve", "--port", port, "--vision", "127.0.0.1:1")
    assert code == 2 and "need --live" in err
    code, _, err = run("serve", "--port", port, "--live")
    assert code == 2 and "--live needs --team" in err
    bad = tmp_path / "bad.log"
    bad.write_bytes(b"SSL_LOG_FILE\x00\x00\x00\x02")
    code, _, err = run("serve", "--port", port, "--log", str(bad))
    assert code == 2 and "byte 12: unknown format version 2" in err and "Traceback" not in err


def test_serve_live_and_log_in_a_process(short_log: Path) -> None:
    import subprocess
    import sys
    import urllib.request

    http, vision, referee = free_port(1), free_port(2), free_port(2)
    cmd = [sys.executable, "-c", "from fuzzypass.cli import main; main()", "serve", "--port", str(http)]
    cmd += [
        "--live",
        "--team",
        "yellow",
        "--vision",
        f"127.0.0.1:{vision}",
        "--referee",
        f"127.0.0.1:{referee}",
    ]
    cmd += ["--log", str(short_log), "--field", "ssl-a"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{http}"

    def get(path: str) -> Any:
        with urllib.request.urlopen(url + path, timeout=30) as r:
            return json.load(r)

    try:
        deadline = time.monotonic() + 120  # the server comes up in about 2 s on an idle machine
        while True:
            try:
                assert get("/api/games") == {
                    "live": True,
                    "log": {"name": "short.log", "duration": pytest.approx(36.0, abs=0.02), "frames": 8640},
                    "opens": "replay",  # the page opens in the log named on the command line
                    "team": {"live": "yellow", "replay": "yellow"},
                }
                break
            except OSError:
                assert proc.poll() is None and time.monotonic() < deadline
                time.sleep(0.2)
        with LoopbackSender(vision, referee, seconds=120.0, step=0.002):  # stopped when the block ends
            with urllib.request.urlopen(url + "/api/live/stream?max_events=40", timeout=30) as r:
                frames = sse_frames(r.read().decode())
            assert len(frames) == 40 and frames[-1]["world"]["command"] == "FORCE_START"
            assert get("/api/live/frame")["scenario"]["possessor"] in range(1, 7)
        assert get("/api/replay/frame?t=31")["decision"]["reason"] == "referee: STOP"
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _form(boundary: bytes, fields: list[tuple[str, bytes]], filename: str, data: bytes) -> bytes:
    body = b""
    for name, value in fields:
        body += (
            b"--" + boundary + b'\r\nContent-Disposition: form-data; name="' + name.encode() + b'"\r\n\r\n'
        )
        body += value + b"\r\n"
    body += b"--" + boundary + b'\r\nContent-Disposition: form-data; name="file"; filename="'
    body += filename.encode() + b'"\r\nContent-Type: application/octet-stream\r\n\r\n' + data + b"\r\n"
    return body + b"--" + boundary + b"--\r\n"


@settings(max_examples=200, deadline=None)
@given(
    data=st.binary(max_size=3000),
    fields=st.lists(st.tuples(st.sampled_from(["a", "name", "x y"]), st.binary(max_size=50)), max_size=3),
    cuts=st.lists(st.integers(min_value=1, max_value=97), min_size=1, max_size=40),
)
def test_the_upload_form_reader_gives_the_files_bytes_however_the_body_is_cut(
    data: bytes, fields: list[tuple[str, bytes]], cuts: list[int]
) -> None:
    from fuzzypass.web.routers.games import _FilePart

    boundary = b"----fuzzypassBoundary7MA4YWxk"
    if boundary in data or any(boundary in v for _, v in fields):
        return
    body = _form(boundary, fields, "game.log", data)
    reader = _FilePart(boundary)
    got, i, k = b"", 0, 0
    while i < len(body):
        step = cuts[k % len(cuts)]
        got += reader.feed(body[i : i + step])
        i, k = i + step, k + 1
    assert got == data and reader.filename == "game.log" and reader.found and reader.done


@settings(max_examples=300, deadline=None)
@given(body=st.binary(max_size=4000), boundary=st.binary(min_size=1, max_size=70))
def test_the_upload_form_reader_takes_any_bytes_without_crashing(body: bytes, boundary: bytes) -> None:
    from fuzzypass.web.routers.games import _FilePart

    reader = _FilePart(boundary)
    try:
        for i in range(0, len(body), 64):
            reader.feed(body[i : i + 64])
    except ValueError:
        pass  # a header too long: said to the user as a 400

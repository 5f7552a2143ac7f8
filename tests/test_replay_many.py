"""Replay of many logs (``fuzzypass replay LOG... --summary``): locally, on worker processes and on Ray.

The logs are small games written by :func:`fuzzypass.world.sources.ssl_game.write_game_log`
(5 v 5, 2 cameras, 30 Hz); the Ray tests use the session's local instance with 2 CPUs
(``ray_local``) and skip without the ``cluster`` extra.
"""

from __future__ import annotations

import gzip
import io
import json
import shutil
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fuzzypass.cli import main
from fuzzypass.games import DeciderSpec
from fuzzypass.replay_many import GRADE_BINS, ReplayJob, replay_logs
from fuzzypass.world import FIELD_PRESETS
from fuzzypass.world.sources.ssl_game import write_game_log
from fuzzypass.world.sources.ssl_log import LogReader

pytest.importorskip("google.protobuf")

TEAM = ("--team", "yellow", "--field", "ssl-a")


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


def small_game(path: Path, seconds: float, seed: int) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_game_log(str(path), seconds, players=5, cameras=2, hz=30, seed=seed)
    return path


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """Three games: two share the base name ``game`` (one compressed), one is 21 s long."""
    root = tmp_path_factory.mktemp("tournament")
    return [
        small_game(root / "day1" / "game.log", 8.0, 1),
        small_game(root / "day2" / "game.log.gz", 6.0, 2),
        small_game(root / "day2" / "final.log", 21.0, 3),
    ]


@pytest.fixture(scope="module")
def local(logs: list[Path], tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The local run in this process: its summary, decision files and the moments it printed."""
    out = tmp_path_factory.mktemp("local")
    summary = out / "summary.json"
    code, stdout, err = run(
        "replay",
        *map(str, logs),
        *TEAM,
        "--moments",
        "4",
        "--summary",
        str(summary),
        "--out-dir",
        str(out / "d"),
    )
    assert code == 0, err
    return {"summary": json.loads(summary.read_text()), "dir": out / "d", "stdout": stdout, "err": err}


def decision_files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def without_paths(summary: dict[str, Any]) -> dict[str, Any]:
    """The summary less where the decision files went (runs into different folders)."""
    s = json.loads(json.dumps(summary))
    for entry in s["logs"]:
        for team in entry["teams"].values():
            team.pop("decisions_file", None)
    return s


def ours(entry: dict[str, Any], team: str = "yellow") -> dict[str, Any]:
    """A log's figures for a team that was planned for."""
    return entry["teams"][team]


def best_grade(line: dict[str, Any]) -> float | None:
    plan = line["plan"]
    return None if plan is None or plan["best"] is None else float(plan["best"]["grade"])


def test_each_log_gets_its_decision_file_with_distinct_names_and_nothing_half_written(
    local: dict[str, Any], logs: list[Path]
) -> None:
    files = decision_files(local["dir"])
    assert sorted(files) == ["final.decisions.jsonl", "game.decisions.jsonl", "game~2.decisions.jsonl"]
    s = local["summary"]
    assert [e["file"] for e in s["logs"]] == [str(p) for p in logs]
    assert [Path(ours(e)["decisions_file"]).name for e in s["logs"]] == [
        "game.decisions.jsonl",
        "game~2.decisions.jsonl",
        "final.decisions.jsonl",
    ]
    for entry in s["logs"]:
        lines = [json.loads(t) for t in Path(ours(entry)["decisions_file"]).read_text().splitlines()]
        assert len(lines) == ours(entry)["decisions"] > 0
        assert all("latency_ms" not in line and {"frame", "possessor", "plan"} <= set(line) for line in lines)


def test_the_lines_are_those_replay_file_writes_less_the_latency(tmp_path: Path) -> None:
    # one camera: ``replay FILE`` feeds the time it reads a record, the summary run the recorded
    # one; with several cameras a stall of this machine over 0.25 s would make replay FILE forget one
    log = tmp_path / "one.log"
    write_game_log(str(log), 6.0, players=5, cameras=1, hz=30, seed=4)
    code, out, err = run("replay", str(log), *TEAM)
    assert code == 0, err
    want = [json.loads(t) for t in out.splitlines()]
    for line in want:
        line.pop("latency_ms")
    code, _, err = run("replay", str(log), *TEAM, "--out-dir", str(tmp_path / "d"))
    assert code == 0, err
    got = [json.loads(t) for t in (tmp_path / "d" / "one.decisions.jsonl").read_text().splitlines()]
    assert got == want and sum(line["plan"] is not None for line in got) > 100


def test_the_summary_counts_decisions_chances_and_grades_per_log_and_in_total(local: dict[str, Any]) -> None:
    s = local["summary"]
    assert s["teams"] == ["yellow"] and s["grade_bins"] == list(GRADE_BINS) and s["chance_grade"] == 18.0
    chances: list[int] = []
    counted: list[int] = []
    for entry in s["logs"]:
        yellow = ours(entry)
        lines = [json.loads(t) for t in Path(yellow["decisions_file"]).read_text().splitlines()]
        grades = [g for g in map(best_grade, lines) if g is not None]
        assert yellow["plans"] == sum(line["plan"] is not None for line in lines)
        assert sum(yellow["grade_histogram"]) == len(grades)
        assert yellow["passing_chances"] == sum(g >= 18.0 for g in grades)
        chances.append(yellow["passing_chances"])
        counted.append(len(grades))
        assert yellow["in_possession"] == sum(line["possessor"] is not None for line in lines)
        assert entry["teams"]["blue"]["passing_chances"] is None
        assert entry["teams"]["blue"]["in_possession"] == sum(
            str(line["reason"]).startswith("opponent has the ball") for line in lines
        )
        assert entry["frames"] >= yellow["decisions"] and entry["notes"] == []
    assert 0 < sum(chances) < sum(counted)  # the threshold separates these games' grades
    assert [e["duration"] for e in s["logs"]] == pytest.approx([8.0, 6.0, 21.0], abs=0.05)
    t = s["totals"]
    assert t["logs"] == 3 and t["logs_with_notes"] == 0
    assert t["frames"] == sum(e["frames"] for e in s["logs"])
    for key in ("decisions", "plans", "in_possession", "passing_chances"):
        assert t["teams"]["yellow"][key] == sum(ours(e)[key] for e in s["logs"])
    columns = zip(*(ours(e)["grade_histogram"] for e in s["logs"]), strict=True)
    assert t["teams"]["yellow"]["grade_histogram"] == [sum(col) for col in columns]
    assert t["teams"]["blue"]["passing_chances"] is None


def test_the_moments_are_those_of_replay_moments_and_the_best_across_logs(
    local: dict[str, Any], logs: list[Path]
) -> None:
    s = local["summary"]
    for path, entry in zip(logs, s["logs"], strict=True):
        code, out, err = run("replay", str(path), *TEAM, "--moments", "4")
        assert code == 0, err
        alone = [json.loads(t) for t in out.splitlines()]
        assert [{k: v for k, v in m.items() if k != "peers"} for m in ours(entry)["moments"]] == alone
    every = [{"file": e["file"], "team": "yellow", **m} for e in s["logs"] for m in ours(e)["moments"]]
    best = sorted(every, key=lambda m: -m["grade"])[:4]
    assert [m["grade"] for m in s["moments"]] == [m["grade"] for m in best]
    assert all(m in every for m in s["moments"])
    assert [set(m) for m in s["moments"]] == [
        {"file", "team", "t", "possessor", "receiver", "grade", "pass_point", "peers"}
    ] * 4
    assert [json.loads(t) for t in local["stdout"].splitlines()] == s["moments"]  # also printed


def test_each_moment_says_what_the_rivals_would_have_chosen(local: dict[str, Any]) -> None:
    field = FIELD_PRESETS["ssl-a"].field
    for m in local["summary"]["moments"]:
        assert set(m["peers"]) == {"thunderbots", "tigers"}
        for choice in m["peers"].values():
            assert choice["receiver"] != m["possessor"] and 1 <= choice["receiver"] <= 11
            point = np.array(choice["pass_point"])
            assert field.contains(point) and not field.in_defense_area(point, 0.09)


def test_both_teams_are_each_the_run_for_that_team(
    local: dict[str, Any], logs: list[Path], tmp_path: Path
) -> None:
    """``--team both``: each team's decision files and figures are those of a run for it alone."""

    def summary_of(team: str, folder: Path) -> dict[str, Any]:
        out = tmp_path / f"{team}.json"
        code, _, err = run(
            "replay", *map(str, logs), "--team", team, "--field", "ssl-a", "--moments", "4",
            "--summary", str(out), "--out-dir", str(folder),
        )  # fmt: skip
        assert code == 0, err
        return dict(json.loads(out.read_text()))

    both = summary_of("both", tmp_path / "both")
    blue = summary_of("blue", tmp_path / "blue")
    yellow = local["summary"]
    assert both["teams"] == ["yellow", "blue"]
    files = decision_files(tmp_path / "both")
    for team, alone, folder in (("yellow", yellow, local["dir"]), ("blue", blue, tmp_path / "blue")):
        mine = {name.replace(f".{team}.", "."): data for name, data in files.items() if f".{team}." in name}
        assert mine == decision_files(folder)
        for e_both, e_alone in zip(both["logs"], alone["logs"], strict=True):
            got, want = (
                without_paths({"logs": [e_both]})["logs"][0],
                without_paths({"logs": [e_alone]})["logs"][0],
            )
            assert got["teams"][team] == want["teams"][team]
        assert both["totals"]["teams"][team] == alone["totals"]["teams"][team]
    assert all(isinstance(t["passing_chances"], int) for t in both["totals"]["teams"].values())
    # the best moments across logs and teams: the best of either run, each with its team
    every = [m for alone in (yellow, blue) for m in alone["moments"]]
    assert [m["grade"] for m in both["moments"]] == sorted((m["grade"] for m in every), reverse=True)[:4]
    assert all(m in every for m in both["moments"])


def test_worker_processes_and_parts_of_logs_give_the_same_outputs(
    local: dict[str, Any], logs: list[Path], tmp_path: Path
) -> None:
    summary = tmp_path / "s.json"
    code, out, err = run(
        "replay", *map(str, logs), *TEAM, "--moments", "4", "--summary", str(summary),
        "--out-dir", str(tmp_path / "d"), "--jobs", "2", "--part-seconds", "10",
    )  # fmt: skip
    assert code == 0, err
    assert without_paths(json.loads(summary.read_text())) == without_paths(local["summary"])
    assert decision_files(tmp_path / "d") == decision_files(local["dir"])  # no part file left behind
    assert out == local["stdout"]


def test_parts_warm_up_from_their_restarts_and_match_a_whole_run_for_either_team(tmp_path: Path) -> None:
    # the warm-up of a part starts at a restart of theirs that waits for the ball to move
    from fuzzypass.replay_many import _waits_for_ball

    assert _waits_for_ball("NORMAL_START", "PREPARE_KICKOFF_BLUE", "blue")
    assert _waits_for_ball("DIRECT_FREE_BLUE", "STOP", "blue")
    assert not _waits_for_ball("DIRECT_FREE_YELLOW", "STOP", "blue")
    assert not _waits_for_ball("NORMAL_START", "PREPARE_KICKOFF_YELLOW", "blue")
    log = small_game(tmp_path / "g.log", 25.0, 5)
    job = ReplayJob(DeciderSpec(team="blue", preset="ssl-a"), moments=3)  # the game's scenes are yellow's
    whole = replay_logs([str(log)], job, out_dir=str(tmp_path / "a"))
    parts = replay_logs([str(log)], job, out_dir=str(tmp_path / "b"), part_seconds=10.0)
    assert without_paths(parts) == without_paths(whole)
    assert decision_files(tmp_path / "a") == decision_files(tmp_path / "b")


def kick_off_game(path: Path, seconds: float = 12.0) -> Path:
    """Their kick-off, then NORMAL_START; the ball rolls 0.5 m to our possessor at 1.5 s and stays there."""
    import fuzzypass
    from fuzzypass.world.sources.ssl_log import MSG_REFEREE, MSG_VISION_2014, LogWriter
    from fuzzypass.world.sources.ssl_synthetic import _ball_of, referee_packet, vision_packets

    scene = fuzzypass.random_scenario(5, "ssl-a")
    t0 = 1_700_000_000.0
    with LogWriter(path) as w:
        w.write(int((t0 - 1.0) * 1e9), MSG_REFEREE, referee_packet("PREPARE_KICKOFF_BLUE", timestamp=t0 - 1))
        w.write(int((t0 - 0.5) * 1e9), MSG_REFEREE, referee_packet("NORMAL_START", counter=1, timestamp=t0))
        for i in range(int(seconds * 30)):
            t = t0 + i / 30
            ball = _ball_of(scene) + (0.5 if t < t0 + 1.5 else 0.0)
            for j, packet in enumerate(
                vision_packets(scene, cameras=2, frame_number=i, t_capture=t, ball_xy=ball)
            ):
                w.write(int((t + 0.005 + j * 1e-4) * 1e9), MSG_VISION_2014, packet)
    return path


def test_a_part_after_their_kick_off_knows_the_ball_was_kicked(tmp_path: Path, monkeypatch: Any) -> None:
    import fuzzypass.replay_many as rm

    log = kick_off_game(tmp_path / "kick.log")
    job = ReplayJob(DeciderSpec(team="yellow", preset="ssl-a"))
    whole = replay_logs([str(log)], job, out_dir=str(tmp_path / "a"))
    lines = [json.loads(t) for t in (tmp_path / "a" / "kick.decisions.jsonl").read_text().splitlines()]
    assert lines[0]["reason"].startswith("referee: NORMAL_START after PREPARE_KICKOFF_BLUE")
    assert lines[-1]["plan"] is not None  # in play since the ball rolled, for the rest of the game
    parts = replay_logs([str(log)], job, out_dir=str(tmp_path / "b"), part_seconds=10.0)
    assert without_paths(parts) == without_paths(whole)
    assert decision_files(tmp_path / "a") == decision_files(tmp_path / "b")
    # warmed up over the last 2 s only, the part would wait for a kick that happened long before
    monkeypatch.setattr(rm, "_waits_for_ball", lambda *a: False)
    short = replay_logs([str(log)], job, out_dir=str(tmp_path / "c"), part_seconds=10.0)
    assert ours(short["logs"][0])["plans"] < ours(whole["logs"][0])["plans"]


def tackle_game(path: Path) -> Path:
    """Our possessor has the ball; from 4 s to 9 s a nearer opponent challenges it, then leaves."""
    import dataclasses

    import fuzzypass
    from fuzzypass.world.sources.ssl_log import MSG_REFEREE, MSG_VISION_2014, LogWriter
    from fuzzypass.world.sources.ssl_synthetic import _ball_of, referee_packet, vision_packets

    scene = fuzzypass.random_scenario(5, "ssl-a")
    ball = _ball_of(scene)
    challenger = scene.opponent_xy.copy()
    challenger[0] = ball + np.array([0.10, 0.0])  # nearer the ball than our robot (0.11 m), within reach
    tackle = dataclasses.replace(scene, opponent_xy=challenger)
    t0 = 1_700_000_000.0
    with LogWriter(path) as w:
        w.write(int((t0 - 0.5) * 1e9), MSG_REFEREE, referee_packet("FORCE_START", timestamp=t0))
        for i in range(14 * 30):
            t = t0 + i / 30
            now = tackle if 4.0 <= i / 30 < 9.0 else scene
            for j, packet in enumerate(vision_packets(now, cameras=2, frame_number=i, t_capture=t)):
                w.write(int((t + 0.005 + j * 1e-4) * 1e9), MSG_VISION_2014, packet)
    return path


def test_a_part_cut_inside_a_long_tackle_gives_the_ball_back_three_frames_late(tmp_path: Path) -> None:
    # the one documented difference the tests can build: our possessor kept the ball through
    # the whole warm-up only because it stayed in range while an opponent was nearer
    log = tackle_game(tmp_path / "tackle.log")
    job = ReplayJob(DeciderSpec(team="yellow", preset="ssl-a"))
    replay_logs([str(log)], job, out_dir=str(tmp_path / "a"))
    replay_logs([str(log)], job, out_dir=str(tmp_path / "b"), part_seconds=8.0)
    whole, parts = (
        [json.loads(t) for t in (tmp_path / d / "tackle.decisions.jsonl").read_text().splitlines()]
        for d in ("a", "b")
    )
    assert len(whole) == len(parts) == 14 * 30 * 2
    differ = [i for i, (a, b) in enumerate(zip(whole, parts, strict=True)) if a != b]
    back = 9 * 30 * 2  # the first decision after the opponent left
    assert differ == [back, back + 1]
    assert whole[back]["possessor"] is not None and whole[back]["plan"] is not None
    assert parts[back]["reason"].endswith("near it for 1 of 3 frames)") and parts[back + 2] == whole[back + 2]


def test_ray_gives_the_local_outputs(
    ray_local: Any, local: dict[str, Any], logs: list[Path], tmp_path: Path
) -> None:
    for extra in ((), ("--part-seconds", "10")):
        out_dir = tmp_path / f"ray{len(extra)}"
        summary = out_dir / "s.json"
        out_dir.mkdir()
        code, out, err = run(
            "replay", *map(str, logs), *TEAM, "--moments", "4", "--summary", str(summary),
            "--out-dir", str(out_dir / "d"), "--ray", "auto", *extra,
        )  # fmt: skip
        assert code == 0, err
        assert without_paths(json.loads(summary.read_text())) == without_paths(local["summary"])
        assert decision_files(out_dir / "d") == decision_files(local["dir"])
        assert out == local["stdout"]


def test_without_out_dir_the_decisions_go_beside_each_log(tmp_path: Path) -> None:
    a = small_game(tmp_path / "x" / "a.log", 2.0, 7)
    b = small_game(tmp_path / "y" / "a.log.gz", 2.0, 8)
    code, _, err = run("replay", str(a), str(b), *TEAM)
    assert code == 0, err
    assert (tmp_path / "x" / "a.decisions.jsonl").stat().st_size > 0
    assert (tmp_path / "y" / "a.decisions.jsonl").stat().st_size > 0
    assert "2 logs" in err


def test_bad_input_fails_before_any_work(tmp_path: Path, logs: list[Path]) -> None:
    not_log = tmp_path / "notes.log"
    not_log.write_bytes(b"hello, not a log")
    out_dir = tmp_path / "d"
    cases = [
        ((str(logs[0]), str(tmp_path / "missing.log")), "missing.log: cannot read"),
        ((str(logs[0]), str(not_log)), "notes.log: byte 0: not an SSL log file"),
        ((str(logs[0]), str(tmp_path)), "is a folder"),
    ]
    for files, message in cases:
        code, out, err = run(
            "replay", *files, *TEAM, "--out-dir", str(out_dir), "--summary", str(tmp_path / "s")
        )
        assert code == 2 and out == "" and message in err and "Traceback" not in err
        assert not out_dir.exists() and not (tmp_path / "s").exists()
    code, _, err = run("replay", str(logs[0]), *TEAM, "--summary", str(tmp_path / "nowhere" / "s.json"))
    assert code == 2 and "nowhere" in err and "does not exist" in err
    assert not (logs[0].parent / "game.decisions.jsonl").exists()
    code, _, err = run("replay", str(logs[0]), str(logs[1]), *TEAM, "--realtime")
    assert code == 2 and "--realtime" in err


def test_a_cut_or_damaged_log_is_replayed_up_to_the_damage_and_noted(
    tmp_path: Path, logs: list[Path]
) -> None:
    data = logs[0].read_bytes()
    cut = tmp_path / "cut.log"
    cut.write_bytes(data[: len(data) * 2 // 3])
    with LogReader(logs[0]) as reader:
        offsets = [rec.offset for rec in reader]
    broken = bytearray(data)
    middle = offsets[len(offsets) // 2]
    broken[middle + 12 : middle + 16] = struct.pack(">i", 2**31 - 1)  # a payload size no log has
    damaged = tmp_path / "damaged.log"
    damaged.write_bytes(bytes(broken))
    bad_gz = tmp_path / "bad.log.gz"
    packed = bytearray(gzip.compress(data))
    packed[len(packed) // 2 : len(packed) // 2 + 64] = bytes(64)
    bad_gz.write_bytes(bytes(packed))
    summary = tmp_path / "s.json"
    code, _, err = run(
        "replay", str(logs[0]), str(cut), str(damaged), str(bad_gz), *TEAM, "--summary", str(summary)
    )
    assert code == 0 and "Traceback" not in err
    whole, *rest = json.loads(summary.read_text())["logs"]
    assert whole["notes"] == []
    for entry in rest:
        assert len(entry["notes"]) == 1, entry["notes"]
        assert 0 < ours(entry)["decisions"] < ours(whole)["decisions"]
        assert ours(entry)["decisions"] == len(Path(ours(entry)["decisions_file"]).read_text().splitlines())
    assert "cut short" in rest[0]["notes"][0] and "damaged at byte" in rest[1]["notes"][0]
    assert err.count("note:") == 3
    # cut in parts, the same decisions and the same note (on the last part only)
    parts = replay_logs([str(cut)], ReplayJob(DeciderSpec(team="yellow", preset="ssl-a")), part_seconds=3.0)
    assert without_paths(parts)["logs"][0] == without_paths({"logs": rest})["logs"][0]


def test_one_file_without_the_new_options_keeps_its_behaviour(tmp_path: Path, logs: list[Path]) -> None:
    log = tmp_path / "one.log"
    shutil.copy(logs[0], log)
    code, out, err = run("replay", str(log), *TEAM, "--max-frames", "5")
    assert code == 0 and len(out.splitlines()) == 5 and "latency_ms" in out and "frames 5" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one.log"]


def test_ray_that_cannot_start_fails_before_any_work(
    tmp_path: Path, logs: list[Path], monkeypatch: Any
) -> None:
    import fuzzypass.cluster as cluster

    def refuse(address: str, **kw: Any) -> None:
        raise cluster.ClusterError("--ray needs Ray: pip install 'fuzzypass[cluster]'")

    monkeypatch.setattr(cluster, "connect", refuse)
    out_dir = tmp_path / "d"
    code, out, err = run("replay", str(logs[0]), *TEAM, "--ray", "auto", "--out-dir", str(out_dir))
    assert code == 2 and out == "" and "fuzzypass[cluster]" in err and not out_dir.exists()
    code, _, err = run("replay", str(logs[0]), *TEAM, "--ray", "auto", "--jobs", "2")
    assert code == 2 and "--jobs" in err

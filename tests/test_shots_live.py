"""Shots and chips in the decision loop: ``Decider(shots=, chips=)``, ``DeciderSpec``, and the flags.

``live``, ``replay`` and ``serve`` take ``--shots`` and ``--chips``; off (the default) every
decision line is what it was before.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import fuzzypass
from action_scenes import HL, OPEN_GOAL, scene
from fuzzypass.cli import main

pytest.importorskip("google.protobuf")

HZ = 60.0
T0 = 1_700_000_000.0


def open_goal() -> fuzzypass.Scenario:
    """The holder 2 m in front of an open goal; teammates and opponents far away (tests/test_shots.py)."""
    return scene(*OPEN_GOAL)


def chip_scene() -> fuzzypass.Scenario:
    """A receiver 4 m away, an opponent 0.6 m in front of the passer on the line (tests/test_chips.py)."""
    return scene([(-3.0, 0.0), (1.0, 0.0)], [(-2.4, 0.0)])


def write_game(path: Path, base: fuzzypass.Scenario, seconds: float, seed: int = 1) -> None:
    """A log of ``base``: the holder still, the others swaying under 0.3 m/s, the referee's FORCE_START."""
    from fuzzypass.world.sources.ssl_log import MSG_REFEREE, MSG_VISION_2014, LogWriter
    from fuzzypass.world.sources.ssl_synthetic import geometry_packet, referee_packet, vision_packets

    rng = np.random.default_rng(seed)
    n_t = base.team_ids.shape[0]
    xy0 = np.concatenate([base.team_xy, base.opponent_xy])
    amp, freq = rng.uniform(0.05, 0.15, xy0.shape), rng.uniform(0.1, 0.3, xy0.shape)
    phase = rng.uniform(0.0, 2.0 * np.pi, xy0.shape)
    with LogWriter(str(path)) as w:
        w.write(int(T0 * 1e9), MSG_VISION_2014, geometry_packet(base.field))
        for i in range(int(seconds * HZ)):
            t = T0 + i / HZ
            if i % 6 == 0:
                w.write(
                    int(t * 1e9), MSG_REFEREE, referee_packet("FORCE_START", counter=1, stage=1, timestamp=t)
                )
            xy = xy0 + amp * np.sin(2.0 * np.pi * freq * (i / HZ) + phase)
            xy[0] = xy0[0]
            s = dataclasses.replace(base, team_xy=xy[:n_t], opponent_xy=xy[n_t:])
            (packet,) = vision_packets(s, cameras=1, frame_number=i, t_capture=t)
            w.write(int((t + 0.005) * 1e9), MSG_VISION_2014, packet)


def run(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(args), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


def replay(path: Path, *options: str) -> list[dict[str, Any]]:
    code, out, err = run("replay", str(path), "--team", "yellow", *options)
    assert code == 0, err
    return [json.loads(line) for line in out.splitlines()]


def stable(lines: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The lines without their latency (the only field that differs from run to run)."""
    return [{k: v for k, v in ln.items() if k != "latency_ms"} for ln in lines]


@pytest.fixture(scope="module")
def goal_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("shots") / "open_goal.log"
    write_game(path, open_goal(), 3.0)
    return path


@pytest.fixture(scope="module")
def chip_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("chips") / "chip.log"
    write_game(path, chip_scene(), 2.0)
    return path


def test_replay_with_shots_holds_the_shot(goal_log: Path) -> None:
    lines = replay(goal_log, "--shots")
    planned = [ln for ln in lines if ln["plan"] is not None]
    assert len(planned) >= 0.9 * len(lines) > 100
    kinds = [ln["choice"]["kind"] for ln in planned]
    assert kinds.count("shot") == len(kinds)  # before an open goal every frame shoots
    first = planned[0]
    assert first["choice"]["receiver"] is None and first["plan"]["best"]["action"] == "shot"
    assert first["choice"]["pass_point"][0] == pytest.approx(HL, abs=0.05)
    assert all("action" in o for ln in planned for o in ln["plan"]["options"])


#: sha256 of the lines (latency aside) that HEAD before this change wrote for the two logs
#: (``git archive`` of 6b0f7ff's src on PYTHONPATH, the same script): without the flags, bit for bit.
GOLDEN = {
    "goal": (180, "03eac68262201107ce3086ee3753fa7df4bc225cbfb20fba64ed5fbfaf862bd4"),
    "chip": (120, "de6fd91a5c270a4ff33afe9f9ed968984973d449c580c9363d8d6711c0bc88f8"),
}


def digest(lines: list[dict[str, Any]]) -> tuple[int, str]:
    return len(lines), hashlib.sha256(json.dumps(stable(lines), sort_keys=True).encode()).hexdigest()


def test_without_flags_lines_are_todays(goal_log: Path, chip_log: Path) -> None:
    plain = replay(goal_log)
    assert digest(plain) == GOLDEN["goal"]
    assert digest(replay(chip_log, "--physics", "realistic")) == GOLDEN["chip"]
    assert all(ln["choice"] is None or ln["choice"]["kind"] == "pass" for ln in plain)
    assert all("action" not in o for ln in plain if ln["plan"] for o in ln["plan"]["options"])
    with_shots = replay(goal_log, "--shots")
    assert [ln["frame"] for ln in with_shots] == [ln["frame"] for ln in plain]


def _lines(path: Path, batch: int, **kwargs: Any) -> list[Any]:
    from fuzzypass.games import DeciderSpec
    from fuzzypass.world.sources.ssl_log import LogReader
    from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE

    decider = DeciderSpec(**kwargs)()
    taken: list[Any] = []
    got: list[dict[str, Any]] = []
    for rec in LogReader(str(path)):
        stream = STREAM_OF_LOG_TYPE.get(rec.kind)
        if stream in ("vision", "referee") and decider.feed(stream, rec.payload, rec.t_ns):
            t = decider.take()
            taken += [] if t is None else [t]
            if len(taken) >= batch:
                got += decider.finish(taken)
                taken = []
    got += decider.finish(taken)
    return [(ln["frame"], ln["plan"], ln["choice"]) for ln in got]


def test_batching_changes_nothing_with_shots(goal_log: Path, chip_log: Path) -> None:
    one, sixteen = _lines(goal_log, 1, shots=True), _lines(goal_log, 16, shots=True)
    assert one == sixteen and any(c and c["kind"] == "shot" for _, _, c in one)
    spec = {"shots": True, "chips": True, "physics": "realistic"}
    one, sixteen = _lines(chip_log, 1, **spec), _lines(chip_log, 16, **spec)
    assert one == sixteen


def test_chips_with_realistic_physics(chip_log: Path) -> None:
    lines = replay(chip_log, "--chips", "--physics", "realistic", "--static")
    planned = [ln for ln in lines if ln["plan"] is not None]
    assert planned
    assert any(o["action"] == "chip" for ln in planned for o in ln["plan"]["options"])
    assert any(ln["choice"]["kind"] == "chip" for ln in planned)
    paper = replay(chip_log, "--chips", "--static")  # the paper's physics has no chip: passes only
    assert all(o["action"] == "pass" for ln in paper if ln["plan"] for o in ln["plan"]["options"])


def test_many_logs_mode_takes_the_flags(goal_log: Path, tmp_path: Path) -> None:
    summary = tmp_path / "summary.json"
    code, _, err = run(
        "replay", str(goal_log), "--team", "yellow", "--shots", "--summary", str(summary),
        "--out-dir", str(tmp_path),
    )  # fmt: skip
    assert code == 0, err
    lines = [json.loads(x) for x in (tmp_path / "open_goal.decisions.jsonl").read_text().splitlines()]
    assert any(ln["choice"] and ln["choice"]["kind"] == "shot" for ln in lines)


@pytest.mark.parametrize("shots", [True, False])
def test_summary_moments_say_shot(goal_log: Path, tmp_path: Path, shots: bool) -> None:
    summary = tmp_path / "summary.json"
    code, _, err = run(
        "replay", str(goal_log), "--team", "yellow", "--summary", str(summary), "--out-dir", str(tmp_path),
        "--moments", "2", *(["--shots"] if shots else []),
    )  # fmt: skip
    assert code == 0, err
    found = json.loads(summary.read_text())["moments"]
    assert found
    if shots:
        assert all(m["action"] == "shot" and m["receiver"] is None for m in found)
    else:
        assert all("action" not in m and m["receiver"] is not None for m in found)


@pytest.mark.parametrize(
    "args",
    [
        ["replay", "x.log", "--team", "yellow", "--shots=yes"],
        ["replay", "x.log", "--team", "yellow", "--chips", "1"],
        ["live", "--team", "yellow", "--shots=1"],
        ["serve", "--chips=on"],
    ],
)
def test_bad_flags_exit_2(args: list[str]) -> None:
    code, _, err = run(*args)
    assert code == 2 and ("--shots" in err or "--chips" in err or "unrecognized" in err)


def test_flags_parse_on_every_command() -> None:
    from fuzzypass.cli.game_commands import add_live_parser
    from fuzzypass.cli.options import CommandParser
    from fuzzypass.cli.replay import add_replay_parser
    from fuzzypass.cli.serve import add_serve_parser

    for add, argv in (
        (add_live_parser, ["live", "--team", "blue", "--shots", "--chips"]),
        (add_replay_parser, ["replay", "a.log", "--team", "blue", "--shots", "--chips"]),
        (add_serve_parser, ["serve", "--shots", "--chips"]),
    ):
        sub = CommandParser(prog="fuzzypass").add_subparsers(dest="command")
        add(sub)
        a = sub.choices[argv[0]].parse_args(argv[1:])
        assert a.shots and a.chips


def test_spec_and_decider_defaults() -> None:
    from fuzzypass.games import DeciderSpec

    d = DeciderSpec()()
    assert (d.shots, d.chips) == (False, False)
    d = DeciderSpec(shots=True, chips=True, physics="realistic")()
    assert (d.shots, d.chips) == (True, True)

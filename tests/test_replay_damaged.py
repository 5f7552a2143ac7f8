"""One bad timestamp never kills a replay (issue 28, case 4).

Before, one record stamped 0 ns made a log's duration about 1.7e9 s; the grade samples
then asked for 50.7 GiB and ``replay LOG... --summary`` ended "out of memory" with no
summary for any log. Now such a record is counted as damaged and skipped, every array
sized by a duration is bounded, and a log that still fails is a note in the summary.
"""

from __future__ import annotations

import io
import json
import struct
from pathlib import Path
from typing import Any

import pytest

from fuzzypass.cli import main
from fuzzypass.games import DeciderSpec, GameLog
from fuzzypass.world.sources.ssl_log import MSG_REFEREE, LogReader, LogWriter

pytest.importorskip("google.protobuf")

from fuzzypass.world.sources.ssl_game import write_game_log

TEAM = ("--team", "yellow", "--field", "ssl-a")


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


def restamp(src: Path, dst: Path, rows: dict[int, int]) -> list[int]:
    """``src`` with record ``row`` stamped ``t_ns`` for each item of ``rows``; those records' offsets."""
    data = bytearray(src.read_bytes())
    offsets = [rec.offset for rec in LogReader(src)]
    for row, t_ns in rows.items():
        data[offsets[row] : offsets[row] + 8] = struct.pack(">q", t_ns)
    dst.write_bytes(bytes(data))
    return [offsets[row] for row in rows]


@pytest.fixture(scope="module")
def game(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("damaged") / "game.log"
    write_game_log(str(path), 4.0, players=5, cameras=2, hz=30)
    return path


def test_a_record_stamped_zero_or_years_ahead_is_skipped_and_the_duration_stays_the_games(
    game: Path, tmp_path: Path
) -> None:
    with GameLog.open(game) as clean:
        duration, rows = clean.duration, int(clean.index.t.size)
    for rows_stamped in ({0: 0}, {rows // 2: 0}, {rows // 2: 2**62}, {rows - 1: 2**62}, {3: 0, 4: 0}):
        bad = tmp_path / "bad.log"
        offsets = restamp(game, bad, rows_stamped)
        with GameLog.open(bad) as log:
            assert log.duration == pytest.approx(duration, abs=0.1), rows_stamped
            assert log.damaged == len(rows_stamped) and log.index.first_damaged == offsets[0]
            assert int(log.index.t.size) == rows - len(rows_stamped)


def test_a_clock_that_steps_once_is_kept_and_the_strip_stays_bounded(
    tmp_path: Path, monkeypatch: Any
) -> None:
    import fuzzypass.games.samples as samples

    log = tmp_path / "step.log"
    with LogWriter(str(log)) as w:
        for k in range(40):  # 2 s at 1970's clock, then the clock is set: 40 more at 2023's
            t = k * 50_000_000 if k < 20 else 1_700_000_000 * 10**9 + k * 50_000_000
            w.write(t, MSG_REFEREE, b"")
    with GameLog.open(log) as game:
        assert game.damaged == 0 and game.duration > 1.6e9  # a step, not damage: nothing skipped
        monkeypatch.setattr(samples, "MAX_SAMPLES", 1000)
        strip = game.strip(DeciderSpec(team="yellow"), 4.0)
    assert len(strip) == 1000 and strip[-1].t == pytest.approx(999 / 4)


def test_a_many_log_replay_with_one_damaged_log_writes_the_others_and_names_it(
    game: Path, tmp_path: Path
) -> None:
    other = tmp_path / "other.log"
    write_game_log(str(other), 3.0, players=5, cameras=2, hz=30, seed=4)
    stamped = tmp_path / "stamped.log"
    restamp(game, stamped, {0: 0})  # the first record at 0 ns: the case of the issue
    cut = tmp_path / "cut.log"
    cut.write_bytes(b"SSL_LOG_FILE\x00\x00\x00\x01" + b"\xff" * 40)  # a header, then damage at once
    clean = tmp_path / "clean"
    code, _, err = run(
        "replay", str(game), str(other), *TEAM, "--out-dir", str(clean), "--summary", "/dev/null"
    )
    assert code == 0, err
    summary = tmp_path / "s.json"
    out = tmp_path / "d"
    code, _, err = run(
        "replay", str(game), str(stamped), str(cut), str(other), *TEAM,
        "--moments", "3", "--out-dir", str(out), "--summary", str(summary),
    )  # fmt: skip
    assert code == 0 and "Traceback" not in err
    s = json.loads(summary.read_text())
    by_name = {Path(e["file"]).name: e for e in s["logs"]}
    assert by_name["game.log"]["notes"] == [] and by_name["other.log"]["notes"] == []
    assert by_name["stamped.log"]["notes"] == [
        "1 record with a time out of line skipped (the first at byte 16)"
    ]
    assert by_name["cut.log"]["notes"] and by_name["cut.log"]["teams"]["yellow"]["decisions"] == 0
    assert s["totals"]["logs_with_notes"] == 2 and f"note: {cut}" in err
    assert by_name["stamped.log"]["duration"] == pytest.approx(by_name["game.log"]["duration"], abs=0.1)
    for name in ("game", "other"):  # the others' decisions are the ones a run without the bad logs writes
        got = (out / f"{name}.decisions.jsonl").read_bytes()
        assert got == (clean / f"{name}.decisions.jsonl").read_bytes() and got


def test_a_log_whose_task_fails_is_a_note_not_the_end_of_the_run(
    game: Path, tmp_path: Path, monkeypatch: Any
) -> None:
    import fuzzypass.replay_many as many

    doomed = tmp_path / "doomed.log"
    doomed.write_bytes(game.read_bytes())
    real_run = many._PartReplay.run

    def run_or_fail(self: Any) -> None:
        if self.part.path.endswith("doomed.log"):
            raise MemoryError("Unable to allocate 50.7 GiB")
        real_run(self)

    monkeypatch.setattr(many._PartReplay, "run", run_or_fail)
    summary = tmp_path / "s.json"
    code, _, err = run("replay", str(game), str(doomed), *TEAM, "--out-dir", str(tmp_path / "d"),
                       "--summary", str(summary))  # fmt: skip
    assert code == 0, err
    first, second = json.loads(summary.read_text())["logs"]
    assert first["notes"] == [] and first["teams"]["yellow"]["decisions"] > 0
    assert second["notes"] == ["not replayed: MemoryError: Unable to allocate 50.7 GiB"]
    assert not (tmp_path / "d" / "doomed.decisions.jsonl").exists()  # nothing half-written


def test_one_bad_log_alone_says_what_was_skipped_or_exits_2(game: Path, tmp_path: Path) -> None:
    stamped = tmp_path / "stamped.log"
    restamp(game, stamped, {5: 0})
    code, out, err = run("replay", str(stamped), *TEAM)
    assert code == 0 and "1 record with a time out of line skipped" in err and out.count("\n") > 100
    code, out, err = run("replay", str(stamped), *TEAM, "--moments", "2")
    assert code == 0 and "time out of line" in err and 1 <= len(out.splitlines()) <= 2
    broken = tmp_path / "broken.log"
    broken.write_bytes(b"SSL_LOG_FILE\x00\x00\x00\x01" + struct.pack(">qii", 1, 3, -5))
    code, out, err = run("replay", str(broken), *TEAM)
    assert code == 2 and "broken.log: byte 16: record of type 3: payload size -5" in err
    assert "Traceback" not in err

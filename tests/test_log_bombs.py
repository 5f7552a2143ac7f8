"""Gzip bombs given as logs (issue 28, case 3): refused at the cap, on disk and in time, everywhere.

A bomb here is a ``.gz`` file of 1,024 gzip members, each 1 MiB of zeros (the first one
after a valid log header): about 1 MB that decompresses to 1 GiB, written member by
member so that the test never holds more than one member. Before the caps, an upload
of such a file became a 1 GiB temporary file before its header was checked.
"""

from __future__ import annotations

import gzip
import io
import json
import os
import tempfile
import time
import zlib
from pathlib import Path
from typing import Any

import pytest

from fuzzypass.cli import main
from fuzzypass.games import GameLog
from fuzzypass.games.index import PlainSink, gunzip
from fuzzypass.world.sources.ssl_log import (
    HEADER,
    MAX_RATIO,
    RATIO_FROM,
    Inflater,
    LogFormatError,
    LogReader,
    LogTooLarge,
)

MIB = 1 << 20
HEAD = HEADER + b"\x00\x00\x00\x01"


def write_bomb(path: Path, members: int = 1024, header: bool = True) -> int:
    """A bomb of ``members`` MiB of zeros (the first one led by a log header); its size, bytes."""
    zeros = gzip.compress(bytes(MIB), compresslevel=9)
    with open(path, "wb") as fh:
        fh.write(gzip.compress((HEAD if header else b"") + bytes(MIB - len(HEAD)), compresslevel=9))
        for _ in range(members - 1):
            fh.write(zeros)
    return path.stat().st_size


@pytest.fixture(scope="module")
def bomb(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("bomb") / "final.log.gz"
    size = write_bomb(path)
    assert size < 1.1 * MIB  # about 1 MB for 1 GiB
    return path


class Counted(io.RawIOBase):
    """A sink file that only counts what is written to it (the disk a bomb would cost)."""

    def __init__(self) -> None:
        self.size = 0

    def writable(self) -> bool:
        return True

    def write(self, data: Any) -> int:
        self.size += len(data)
        return len(data)


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


def leftovers() -> set[str]:
    return {n for n in os.listdir(tempfile.gettempdir()) if n.startswith("fuzzypass-")}


def test_a_bomb_costs_at_most_the_size_cap_on_disk_and_stops_at_the_piece_past_it(bomb: Path) -> None:
    for cap in (8 * MIB, 100 * MIB + 12345):
        out = Counted()
        sink = PlainSink(out, max_bytes=cap, max_ratio=1e9)  # the size cap alone
        with open(bomb, "rb") as fh, pytest.raises(LogTooLarge, match=f"more than {cap} bytes"):
            while chunk := fh.read(64 * 1024):
                sink.write(chunk)
        assert cap - MIB < out.size <= cap


def test_a_bomb_past_the_ratio_is_refused_after_the_ratio_s_first_bytes(bomb: Path) -> None:
    out = Counted()
    sink = PlainSink(out)  # the defaults: 16 GiB, 200 times from 4 MiB on
    with open(bomb, "rb") as fh, pytest.raises(LogTooLarge, match=f"more than {MAX_RATIO} times") as err:
        while chunk := fh.read(64 * 1024):
            sink.write(chunk)
    assert out.size <= RATIO_FROM + MIB and err.value.offset == out.size
    # one member, not many: the same refusal
    single = zlib.compressobj(9, zlib.DEFLATED, 31)
    packed = single.compress(HEAD) + b"".join(single.compress(bytes(MIB)) for _ in range(40)) + single.flush()
    with pytest.raises(LogTooLarge, match="times its compressed size"):
        for _ in Inflater().inflate(packed):
            pass


def test_a_log_that_compresses_as_logs_do_passes_the_caps(tmp_path: Path) -> None:
    pytest.importorskip("google.protobuf")
    from fuzzypass.world.sources.ssl_game import write_game_log

    log = tmp_path / "game.log.gz"
    write_game_log(str(log), 30.0, players=11, cameras=4, hz=60)
    inflater = Inflater(ratio_from=MIB)  # the ratio judged from the first MiB on
    given = sum(len(piece) for piece in inflater.inflate(log.read_bytes()))
    assert given == len(gzip.decompress(log.read_bytes())) and not inflater.cut
    assert (
        given / inflater.read < MAX_RATIO / 5
    )  # measured: 15 times (synthetic logs repeat more than real ones)
    plain, note = gunzip(str(log))
    try:
        assert note is None and os.path.getsize(plain) == given
    finally:
        os.unlink(plain)


def test_a_gzipped_file_that_is_not_a_log_is_refused_on_its_first_piece(tmp_path: Path) -> None:
    zeros = tmp_path / "zeros.log.gz"
    write_bomb(zeros, members=64, header=False)
    out = Counted()
    sink = PlainSink(out)
    with open(zeros, "rb") as fh, pytest.raises(LogFormatError, match=r"^byte 0: not an SSL log file"):
        sink.write(fh.read(4096))
    assert out.size == 0
    with pytest.raises(LogFormatError, match=r"^byte 0: not an SSL log file"):
        LogReader(zeros)
    before = leftovers()
    with pytest.raises(LogFormatError, match=r"^byte 0: not an SSL log file"):
        GameLog.open(zeros)
    assert leftovers() == before


def test_the_upload_answers_a_bomb_with_413_at_once_and_keeps_nothing(bomb: Path) -> None:
    from fastapi.testclient import TestClient

    from fuzzypass.web import create_app

    data = bomb.read_bytes()
    before = leftovers()
    with TestClient(create_app()) as client:
        start = time.perf_counter()
        r = client.post("/api/replay/open", params={"name": "final.log.gz"}, content=data)
        took = time.perf_counter() - start
        assert r.status_code == 413, r.text
        assert r.json()["detail"].startswith("final.log.gz: byte ") and "gzip bomb" in r.json()["detail"]
        # the size cap, as a server states it (a small one here, the ratio out of the way)
        games = client.app.state.games  # type: ignore[attr-defined]
        games.max_log_bytes, games.max_ratio = 32 * MIB, 1e9
        r = client.post("/api/replay/open", files={"file": ("f.log.gz", data, "application/octet-stream")})
        assert r.status_code == 413 and f"more than {32 * MIB} bytes" in r.json()["detail"]
        zeros = gzip.compress(bytes(MIB))
        r = client.post("/api/replay/open", params={"name": "z.log.gz"}, content=zeros)
        assert r.status_code == 400 and r.json()["detail"].startswith("z.log.gz: byte 0: not an SSL log")
        assert client.get("/api/games").json()["log"] is None
        assert leftovers() == before
    # measured: 0.1 s from the upload to the answer (1 MB sent, 16 MiB decompressed and written)
    assert took < 5.0


def test_replay_and_serve_exit_2_naming_the_cap_and_the_workers_note_it(bomb: Path, tmp_path: Path) -> None:
    pytest.importorskip("google.protobuf")
    from fuzzypass.world.sources.ssl_game import write_game_log

    code, _, err = run("replay", str(bomb), "--team", "yellow")
    assert code == 2 and "final.log.gz: byte " in err and "gzip bomb" in err and "Traceback" not in err
    code, _, err = run("replay", str(bomb), "--team", "yellow", "--moments", "3")
    assert code == 2 and "gzip bomb" in err and "Traceback" not in err
    good = tmp_path / "good.log"
    write_game_log(str(good), 2.0, players=4, cameras=1, hz=10)
    summary = tmp_path / "s.json"
    before = leftovers()
    code, _, err = run("replay", str(good), str(bomb), "--team", "yellow", "--summary", str(summary))
    assert code == 0 and "Traceback" not in err
    logs = json.loads(summary.read_text())["logs"]
    assert logs[0]["notes"] == [] and logs[0]["teams"]["yellow"]["decisions"] == 20
    assert (
        logs[1]["teams"]["yellow"]["decisions"] == 0 and not (bomb.parent / "final.decisions.jsonl").exists()
    )
    assert len(logs[1]["notes"]) == 1 and logs[1]["notes"][0].startswith("not replayed: byte ")
    assert "gzip bomb" in logs[1]["notes"][0] and leftovers() == before


def test_serve_log_refuses_a_bomb_with_exit_2(bomb: Path) -> None:
    pytest.importorskip("google.protobuf")
    before = leftovers()
    code, _, err = run("serve", "--log", str(bomb), "--port", "18765")  # refused before it listens
    assert code == 2 and "gzip bomb" in err and "Traceback" not in err
    assert leftovers() == before

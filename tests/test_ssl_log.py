"""The league's log files: writing and reading them back, plain and gzip, and every broken file."""

from __future__ import annotations

import gzip
import io
import struct
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzypass.world import random_scenario
from fuzzypass.world.sources.ssl_decode import decode_referee, decode_tracker, decode_vision
from fuzzypass.world.sources.ssl_log import (
    HEADER,
    MAX_PAYLOAD,
    MSG_INDEX,
    MSG_REFEREE,
    MSG_TRACKER_2020,
    MSG_VISION_2014,
    LogFormatError,
    LogReader,
    LogRecord,
    LogWriter,
)
from fuzzypass.world.sources.ssl_synthetic import referee_packet, tracker_packet, vision_packets
from mutation import FUZZ, mutated

SCENE = random_scenario(5, "ssl-a", 11)


def _records() -> list[tuple[int, int, bytes]]:
    out: list[tuple[int, int, bytes]] = [(1_000, MSG_REFEREE, referee_packet("STOP", timestamp=0.001))]
    for frame in range(3):
        t = 1_000_000 + frame * 16_666_667
        out += [
            (t + cam, MSG_VISION_2014, p) for cam, p in enumerate(vision_packets(SCENE, frame_number=frame))
        ]
        out.append((t + 10, MSG_TRACKER_2020, tracker_packet(SCENE, frame_number=frame)))
    return out


def _write(path: Path, records: list[tuple[int, int, bytes]], **kwargs: bool) -> None:
    with LogWriter(path, **kwargs) as w:
        for rec in records:
            w.write(*rec)


def _header(version: int = 1) -> bytes:
    return HEADER + struct.pack(">i", version)


def _record(t: int, kind: int, payload: bytes) -> bytes:
    return struct.pack(">qii", t, kind, len(payload)) + payload


@pytest.mark.parametrize("name", ["game.log", "game.log.gz"])
def test_written_log_reads_back_record_for_record_and_decodes(tmp_path: Path, name: str) -> None:
    records = _records()
    _write(tmp_path / name, records)
    raw = (tmp_path / name).read_bytes()
    assert raw[:2] == b"\x1f\x8b" if name.endswith(".gz") else raw.startswith(_header())
    with LogReader(tmp_path / name) as reader:
        got = list(reader)
    assert [(r.t_ns, r.kind, r.payload) for r in got] == records
    assert reader.truncated is None and reader.skipped == {} and reader.version == 1
    plain = gzip.decompress(raw) if name.endswith(".gz") else raw
    for r in got:  # offsets point at the records in the uncompressed stream
        assert plain[r.offset : r.offset + 16] == struct.pack(">qii", r.t_ns, r.kind, len(r.payload))
    decoders = {MSG_REFEREE: decode_referee, MSG_VISION_2014: decode_vision, MSG_TRACKER_2020: decode_tracker}
    for r in got:
        decoders[r.kind](r.payload)
    assert list(tmp_path.iterdir()) == [tmp_path / name]  # nothing left behind by the atomic write


def test_a_file_object_and_a_gzip_stream_without_the_name_are_read(tmp_path: Path) -> None:
    records = _records()
    _write(tmp_path / "a.log.gz", records)
    data = (tmp_path / "a.log.gz").read_bytes()
    assert [r.payload for r in LogReader(io.BytesIO(data))] == [p for _, _, p in records]
    (tmp_path / "renamed.log").write_bytes(data)  # gzip found by its magic bytes, not the name
    assert len(list(LogReader(tmp_path / "renamed.log"))) == len(records)


def test_failed_write_leaves_the_old_file(tmp_path: Path) -> None:
    target = tmp_path / "game.log"
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError), LogWriter(target) as w:
        w.write(1, MSG_REFEREE, b"x")
        raise RuntimeError("stop")
    assert target.read_bytes() == b"old" and list(tmp_path.iterdir()) == [target]


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"NOT_A_LOG_FILE..", "byte 0: not an SSL log file (starts with b'NOT_A_LOG_FI')"),
        (b"", "byte 0: not an SSL log file (starts with b'')"),
        (_header(7), "byte 12: unknown format version 7 (this reader knows 1)"),
        (_header(-1), "byte 12: unknown format version -1"),
        (HEADER + b"\x00\x00", "byte 12: the file ends inside its format version"),
        (gzip.compress(b"PK\x03\x04 a zip file", mtime=0), "byte 0: not an SSL log file"),
    ],
)
def test_wrong_header_names_the_byte_offset(data: bytes, message: str) -> None:
    with pytest.raises(LogFormatError, match="^" + message.replace("(", r"\(").replace(")", r"\)")) as info:
        LogReader(io.BytesIO(data))
    assert info.value.offset == int(message.split()[1].rstrip(":"))


@pytest.mark.parametrize("size", [-1, MAX_PAYLOAD + 1, -(2**31)])
def test_impossible_payload_size_is_refused_at_its_record(size: int) -> None:
    data = _header() + _record(1, MSG_REFEREE, b"ok") + struct.pack(">qii", 2, MSG_REFEREE, size) + b"xx"
    reader = LogReader(io.BytesIO(data))
    it = iter(reader)
    assert next(it).payload == b"ok"
    with pytest.raises(LogFormatError, match=f"^byte 34: record of type 3: payload size {size} is not in"):
        next(it)


@pytest.mark.parametrize("gz", [False, True])
def test_a_file_cut_short_ends_with_a_note_naming_the_record(tmp_path: Path, gz: bool) -> None:
    body = _header() + _record(5, MSG_REFEREE, b"a" * 10) + _record(6, MSG_VISION_2014, b"b" * 100)
    for cut, note in (
        (len(body) - 40, "record at byte 42 cut short: its payload has 60 of 100 bytes"),
        (42 + 7, "record at byte 42 cut short: its header has 7 of 16 bytes"),
    ):
        data = body[:cut]
        if gz:
            data = gzip.compress(data)[:-9]  # also the gzip stream itself cut short
        reader = LogReader(io.BytesIO(data))
        got = list(reader)
        if not gz:
            assert [r.payload for r in got] == [b"a" * 10]
            assert reader.truncated == note
        else:
            assert reader.truncated is not None and "cut short" in reader.truncated


def test_index_records_and_the_trailer_are_skipped(tmp_path: Path) -> None:
    records = _records()
    _write(tmp_path / "indexed.log", records, index=True)
    raw = (tmp_path / "indexed.log").read_bytes()
    assert raw.endswith(b"INDEXED")
    reader = LogReader(tmp_path / "indexed.log")
    got = list(reader)
    reader.close()
    assert [(r.t_ns, r.kind, r.payload) for r in got] == records
    assert reader.skipped == {"index": 2} and reader.truncated is None  # the index record and its trailer
    # the index holds each record's offset
    (start,) = struct.unpack(">q", raw[-15:-7])
    index_at = len(raw) - 15 - start
    count = struct.unpack(">i", raw[index_at + 12 : index_at + 16])[0] // 8
    offsets = struct.unpack(f">{count}q", raw[index_at + 16 : index_at + 16 + 8 * count])
    assert list(offsets) == [r.offset for r in got]


def test_unknown_types_are_skipped_and_counted_and_known_ones_pass() -> None:
    data = (
        _header()
        + _record(1, 9, b"?")
        + _record(2, MSG_REFEREE, b"r")
        + _record(3, 9, b"")
        + _record(4, -2, b"")
    )
    data += _record(5, 0, b"") + _record(6, 2, b"old vision") + _record(7, MSG_INDEX, b"\x00" * 8)
    reader = LogReader(io.BytesIO(data))
    assert [(r.t_ns, r.kind) for r in reader] == [(2, MSG_REFEREE), (5, 0), (6, 2)]
    assert reader.skipped == {"unknown type 9": 2, "unknown type -2": 1, "index": 1}


def test_large_payloads_cross_the_read_chunks() -> None:
    big = [bytes([i]) * (700_000 + i) for i in range(5)]
    buf = io.BytesIO()
    with LogWriter(buf) as w:
        for i, p in enumerate(big):
            w.write(i, MSG_VISION_2014, p)
    assert [r.payload for r in LogReader(io.BytesIO(buf.getvalue()))] == big


def test_log_record_is_a_plain_tuple() -> None:
    assert LogRecord(1, 3, b"x", 16) == (1, 3, b"x", 16)


# -- fuzzing: only LogFormatError escapes ---------------------------------------------------------------

_buf = io.BytesIO()
with LogWriter(_buf, index=True) as _w:
    for _rec in _records()[:4]:
        _w.write(*_rec)
VALID_LOG = _buf.getvalue()
VALID_GZ = gzip.compress(VALID_LOG, mtime=0)


def _read_all(data: bytes) -> None:
    try:
        reader = LogReader(io.BytesIO(data))
        for rec in reader:
            assert 0 <= rec.kind < MSG_INDEX and len(rec.payload) <= MAX_PAYLOAD and rec.offset >= 16
    except LogFormatError as e:
        assert str(e).startswith(f"byte {e.offset}: ")


@FUZZ
@given(st.binary(max_size=300))
def test_reader_raises_only_log_format_errors_for_random_bytes(data: bytes) -> None:
    _read_all(data)
    _read_all(_header() + data)


@FUZZ
@given(mutated([VALID_LOG, VALID_GZ], ops=("flip", "cut", "insert"), edits=5, insert_max=12))
def test_reader_raises_only_log_format_errors_for_mutated_logs(data: bytes) -> None:
    _read_all(data)

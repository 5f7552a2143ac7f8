"""The fuzz targets of ``make fuzz`` (tests/fuzz/targets.py), run briefly under Hypothesis on every run.

Each target returns normally for an input its reader accepts (and that reads back the same after
writing) or refuses with the project's own error; anything else escapes and fails the test. The inputs
are random bytes, random edits of the seed corpus, and structured text (``.fis`` lines recombined,
JSON values), integers far beyond a float's range included; the hostile scene files of issue 10
(huge integers, deep nesting) are explicit cases at the end, and seeds of the corpus. The SSL target
gets random bytes, edited packets and logs, and packets spliced from pieces of the seeds.
"""

from __future__ import annotations

import importlib.util
import io
import json
import sys
from pathlib import Path
from types import ModuleType

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzypass.fuzzy import FisFormatError, fll, loads
from fuzzypass.world import Scenario, ScenarioError
from fuzzypass.world.sources.ssl_decode import PacketError
from fuzzypass.world.sources.ssl_log import LogFormatError, LogReader


def _load_targets() -> ModuleType:
    path = Path(__file__).resolve().parent / "fuzz" / "targets.py"
    spec = importlib.util.spec_from_file_location("fuzzypass_fuzz_targets", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


targets = _load_targets()
FIS_CORPUS = targets.corpus("fis")
SCENE_CORPUS = targets.corpus("scene")
SSL_CORPUS = targets.corpus("ssl")
FIS_LINES = sorted({line for data in FIS_CORPUS for line in data.splitlines()})
FLL_CORPUS = targets.corpus("fll")
FLL_LINES = sorted({line for data in FLL_CORPUS for line in data.splitlines()})

SHORT = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def edited(draw: st.DrawFn, corpus: list[bytes]) -> bytes:
    """A corpus file with up to 8 random edits: bytes replaced, deleted, inserted or copied."""
    data = bytearray(draw(st.sampled_from(corpus)))
    for _ in range(draw(st.integers(1, 8))):
        at = draw(st.integers(0, len(data)))
        op = draw(st.sampled_from(("replace", "delete", "insert", "copy")))
        if op == "replace" and at < len(data):
            data[at] = draw(st.integers(0, 255))
        elif op == "delete":
            del data[at : at + draw(st.integers(1, 40))]
        elif op == "insert":
            data[at:at] = draw(st.binary(min_size=1, max_size=12))
        elif op == "copy" and data:
            start = draw(st.integers(0, len(data) - 1))
            data[at:at] = data[start : start + draw(st.integers(1, 80))]
    return bytes(data)


# -- the seeds ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(targets.TARGETS))
def test_seed_corpus_passes_its_target_and_holds_accepted_and_refused_inputs(name: str) -> None:
    """Every seed goes through its target, and the corpus has both inputs its reader accepts and refuses."""
    accepted = refused = 0
    for data in targets.corpus(name):
        targets.TARGETS[name](data)
        if _accepted(name, data):
            accepted += 1
        else:
            refused += 1
    assert accepted >= 3 and refused >= 3, (accepted, refused)


def _accepted(name: str, data: bytes) -> bool:
    """Whether the target's reader takes ``data`` (for ``ssl``: one decoder, or the log reader in full)."""
    try:
        if name == "fis":
            loads(targets.decode_fis(data))
        elif name == "fll":
            fll.read(targets.decode_fis(data))
        elif name == "scene":
            Scenario.from_json(data.decode("utf-8"))
        else:
            return any(_decodes(decode, data) for decode in targets.SSL_DECODERS) or _whole_log(data)
    except (FisFormatError, ScenarioError):
        return False
    return True


def _decodes(decode: object, data: bytes) -> bool:
    try:
        decode(data)  # type: ignore[operator]
    except PacketError:
        return False
    return True


def _whole_log(data: bytes) -> bool:
    try:
        reader = LogReader(io.BytesIO(data))
        return bool(list(reader)) and reader.truncated is None
    except LogFormatError:
        return False


def test_fis_target_lets_an_unexpected_exception_escape(monkeypatch: pytest.MonkeyPatch) -> None:
    """A reader failing with anything but FisFormatError is reported, not swallowed."""

    def broken(text: str, **kwargs: object) -> None:
        raise IndexError("out of range")

    monkeypatch.setattr(targets, "loads", broken)
    with pytest.raises(IndexError):
        targets.fis_target(FIS_CORPUS[0])


def test_scene_target_lets_a_plain_value_error_escape(monkeypatch: pytest.MonkeyPatch) -> None:
    """ScenarioError is a ValueError, but a plain ValueError from the reader is a finding."""

    class Broken:
        @staticmethod
        def from_json(text: str) -> None:
            raise ValueError("not the project's error")

    monkeypatch.setattr(targets, "Scenario", Broken)
    with pytest.raises(ValueError, match="not the project's error"):
        targets.scene_target(SCENE_CORPUS[0])


def test_ssl_target_lets_an_unexpected_decoder_exception_escape(monkeypatch: pytest.MonkeyPatch) -> None:
    """A decoder failing with anything but PacketError is reported, not swallowed."""

    def broken(data: bytes) -> None:
        raise KeyError("robots_blue")

    monkeypatch.setattr(targets, "SSL_DECODERS", (broken,))
    with pytest.raises(KeyError):
        targets.ssl_target(SSL_CORPUS[0])


def test_ssl_target_refuses_a_decoded_frame_that_breaks_its_promises(monkeypatch: pytest.MonkeyPatch) -> None:
    """A decoder that lets a robot 500 m away through (or a duplicate id) is a finding."""
    from fuzzypass.world.sources.ssl_frames import RobotDetections, TrackedFrame

    far = TrackedFrame(1, 0.0, None, None, RobotDetections.of([1], [[500.0, 0.0]]), RobotDetections.empty())
    twice = TrackedFrame(
        1, 0.0, None, None, RobotDetections.empty(), RobotDetections.of([2, 2], [[0, 0], [1, 1]])
    )
    for frame in (far, twice):
        monkeypatch.setattr(targets, "SSL_DECODERS", (lambda data, frame=frame: frame,))
        with pytest.raises(AssertionError, match="beyond 100 m or a duplicate id"):
            targets.ssl_target(b"")


# -- the .fis reader ---------------------------------------------------------------------------------


@SHORT
@given(st.binary(max_size=3000))
def test_fis_reader_raises_only_its_own_error_for_random_bytes(data: bytes) -> None:
    targets.fis_target(data)


@SHORT
@given(edited(FIS_CORPUS))
def test_fis_reader_raises_only_its_own_error_for_edited_corpus_files(data: bytes) -> None:
    targets.fis_target(data)


@SHORT
@given(st.lists(st.sampled_from(FIS_LINES), max_size=80))
def test_fis_reader_raises_only_its_own_error_for_recombined_corpus_lines(lines: list[bytes]) -> None:
    targets.fis_target(b"\n".join(lines))


# -- the FLL reader ---------------------------------------------------------------------------------


@SHORT
@given(st.binary(max_size=3000))
def test_fll_reader_raises_only_its_own_error_for_random_bytes(data: bytes) -> None:
    targets.fll_target(data)


@SHORT
@given(edited(FLL_CORPUS))
def test_fll_reader_raises_only_its_own_error_for_edited_corpus_files(data: bytes) -> None:
    targets.fll_target(data)


@SHORT
@given(st.lists(st.sampled_from(FLL_LINES), max_size=80))
def test_fll_reader_raises_only_its_own_error_for_recombined_corpus_lines(lines: list[bytes]) -> None:
    targets.fll_target(b"\n".join(lines))


def test_fll_target_lets_an_unexpected_exception_escape(monkeypatch: pytest.MonkeyPatch) -> None:
    """An FLL reader failing with anything but FisFormatError is reported, not swallowed."""

    def broken(text: str, **kwargs: object) -> None:
        raise KeyError("term")

    monkeypatch.setattr(targets.fll, "read", broken)
    with pytest.raises(KeyError):
        targets.fll_target(FLL_CORPUS[0])


# -- the scene reader --------------------------------------------------------------------------------

SCENE_KEYS = ("team", "opponents", "possessor", "field", "speeds", "id", "x", "y", "ball", "robot", "length")
SCALARS = (
    st.none()
    | st.booleans()
    | st.integers(-(10**450), 10**450)  # beyond float range too: refused with ScenarioError
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12)
    | st.sampled_from(("paper", "ssl-a", "ssl-b"))
)
JSON_VALUES = st.recursive(
    SCALARS,
    lambda inner: (
        st.lists(inner, max_size=6)
        | st.dictionaries(st.sampled_from(SCENE_KEYS) | st.text(max_size=6), inner, max_size=6)
    ),
    max_leaves=30,
)
NUMBERS = st.integers(-20, 2**31) | st.floats(-20, 20) | SCALARS
ROBOT = st.fixed_dictionaries({"id": NUMBERS, "x": NUMBERS, "y": NUMBERS})
SCENE_LIKE = st.fixed_dictionaries(
    {"team": st.lists(ROBOT, max_size=12), "opponents": st.lists(ROBOT, max_size=12), "possessor": NUMBERS},
    optional={
        "field": st.sampled_from(("paper", "ssl-a", "ssl-b"))
        | st.fixed_dictionaries({"length": NUMBERS, "width": NUMBERS, "goal_width": NUMBERS})
        | SCALARS,
        "speeds": st.fixed_dictionaries({}, optional={"ball": NUMBERS, "robot": NUMBERS}),
    },
)


@SHORT
@given(st.binary(max_size=2000))
def test_scene_reader_raises_only_its_own_error_for_random_bytes(data: bytes) -> None:
    targets.scene_target(data)


@SHORT
@given(edited(SCENE_CORPUS))
def test_scene_reader_raises_only_its_own_error_for_edited_corpus_files(data: bytes) -> None:
    targets.scene_target(data)


@SHORT
@given(JSON_VALUES)
def test_scene_reader_raises_only_its_own_error_for_json_values(value: object) -> None:
    targets.scene_target(json.dumps(value).encode())


@SHORT
@given(SCENE_LIKE)
def test_scene_reader_raises_only_its_own_error_for_scene_shaped_objects(value: object) -> None:
    targets.scene_target(json.dumps(value).encode())


# -- known hostile scene files -----------------------------------------------------------------------

_SCENE = '{"team": [{"id": 1, "x": %s, "y": 0}, {"id": 2, "x": 1, "y": 1}], "opponents": [], "possessor": 1}'
HOSTILE_SCENES = {
    "integer 10**400": _SCENE % ("1" + "0" * 400),
    "5,000-digit integer": _SCENE % ("7" * 5000),
    "arrays 100k deep": "[" * 100_000 + "]" * 100_000,
    "objects 100k deep": '{"team": ' * 100_000 + "1" + "}" * 100_000,
}


@pytest.mark.parametrize("text", list(HOSTILE_SCENES.values()), ids=list(HOSTILE_SCENES))
def test_scene_reader_raises_only_its_own_error_for_huge_integers_and_deep_nesting(text: str) -> None:
    targets.scene_target(text.encode())


# -- the SSL packets and logs ------------------------------------------------------------------------

#: Pieces of the seed packets split at every byte that could start a protobuf field.
SSL_PIECES = sorted(
    {data[i : i + n] for data in SSL_CORPUS for i in range(0, len(data), 7) for n in (2, 5, 11)}
)


@SHORT
@given(st.binary(max_size=1500))
def test_ssl_decoders_and_log_reader_raise_only_their_own_errors_for_random_bytes(data: bytes) -> None:
    targets.ssl_target(data)
    targets.ssl_target(b"SSL_LOG_FILE\x00\x00\x00\x01" + data)


@SHORT
@given(edited(SSL_CORPUS))
def test_ssl_decoders_and_log_reader_raise_only_their_own_errors_for_edited_seeds(data: bytes) -> None:
    targets.ssl_target(data)


@SHORT
@given(st.lists(st.sampled_from(SSL_PIECES), min_size=1, max_size=40))
def test_ssl_decoders_raise_only_their_own_errors_for_spliced_seed_pieces(pieces: list[bytes]) -> None:
    targets.ssl_target(b"".join(pieces))

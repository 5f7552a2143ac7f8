"""The bodies of the fuzz targets, shared by the atheris scripts and the Hypothesis tests.

Each target takes the raw bytes of one input, hands them to a reader the way the
command line and the server do, and returns normally when the reader either
accepts the input or refuses it with the project's own error. Any other
exception escapes: that is a finding. An accepted input must also survive its
writer: what was read is written and read back to the same value.

The module is loaded by path (``tests/`` is not a package), so it imports only
``fuzzypass`` and the standard library.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from fuzzypass.fuzzy import FisFormatError, dumps, loads
from fuzzypass.world import Scenario, ScenarioError

#: The seed corpus of each target, one folder per target.
CORPUS = Path(__file__).resolve().parent / "corpus"

#: The reader modes a ``.fis`` input is read in (``fuzzylite`` reads as ``matlab`` does).
FIS_MODES = ("matlab", "octave")


def decode_fis(data: bytes) -> str:
    """Bytes to text as ``fuzzypass.fuzzy.load`` and the upload route do: UTF-8 (BOM dropped), else Latin-1."""
    data = data.removeprefix(b"\xef\xbb\xbf")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def fis_target(data: bytes) -> None:
    """Read ``data`` as a ``.fis`` file in each mode; only :class:`FisFormatError` may come out."""
    text = decode_fis(data)
    for compat in FIS_MODES:
        try:
            system = loads(text, compat=compat, source="fuzz.fis")
        except FisFormatError:
            continue
        try:
            written = dumps(system)
        except FisFormatError:  # a name the writer cannot quote: refused by name, documented
            continue
        again = loads(written, compat=compat, source="written.fis")
        expected = system if system.version is not None else dataclasses.replace(system, version="2.0")
        if again != expected:
            raise AssertionError(f"{compat}: loads(dumps(s)) != s for input {data[:200]!r}")


def scene_target(data: bytes) -> None:
    """Read ``data`` as a scenario file; only :class:`ScenarioError` may come out."""
    text = data.decode("utf-8", errors="replace")
    try:
        scene = Scenario.from_json(text)
    except ScenarioError:
        return
    again = Scenario.from_json(scene.to_json())
    if again != scene:
        raise AssertionError(f"Scenario.from_json(s.to_json()) != s for input {data[:200]!r}")


#: Each target by the name of its corpus folder (and of its ``fuzz_<name>.py`` script).
TARGETS = {"fis": fis_target, "scene": scene_target}


def corpus(name: str) -> list[bytes]:
    """The seed inputs of target ``name``, in file-name order."""
    return [p.read_bytes() for p in sorted((CORPUS / name).iterdir()) if p.is_file()]

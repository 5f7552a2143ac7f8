"""The chunks of an evaluation run: shares, chunk sizes, the play of a share, and where each policy plays."""

from __future__ import annotations

import functools
import json
import os
from pathlib import Path

import numpy as np

import fuzzypass
from fuzzypass.chunks import (
    ShareSettings,
    chunk_situations,
    chunk_size,
    play,
    play_share,
    run_streams,
    share_ranges,
)
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.policies import POLICIES, Choice, Policy, Situation, select_policies


def _stay_and_log(log: Path, sit: Situation) -> Choice:
    """Pass to the first receiver, where it stands; write down the process that chose."""
    with open(log, "a") as fh:
        fh.write(f"{os.getpid()}\n")
    return sit.at_receiver(np.zeros(len(sit.a), dtype=np.intp))


def test_the_shipped_policies_say_whether_they_are_pure_and_a_plain_function_is_not() -> None:
    assert [name for name, p in POLICIES.items() if not p.pure] == ["random"]  # it draws from sit.rng
    assert not Policy("mine", POLICIES["nearest"].choose).pure
    assert not select_policies({"mine": POLICIES["nearest"].choose})["mine"].pure


def test_a_pure_policy_of_the_caller_plays_on_the_workers_and_one_not_marked_plays_here(
    tmp_path: Path,
) -> None:
    pure_log, here_log = tmp_path / "pure", tmp_path / "here"
    policies = {
        "pure": Policy("pure", functools.partial(_stay_and_log, pure_log), pure=True),
        "here": Policy("here", functools.partial(_stay_and_log, here_log)),
    }
    kw = {"kicks": 2, "policies": policies, "calibration": False}
    one = evaluate_policies(400, 3, jobs=1, **kw)  # type: ignore[arg-type]
    assert set(pure_log.read_text().split()) == set(here_log.read_text().split()) == {str(os.getpid())}
    pure_log.unlink()
    here_log.unlink()
    two = evaluate_policies(400, 3, jobs=2, **kw)  # type: ignore[arg-type]
    assert json.dumps(two.to_dict()) == json.dumps(one.to_dict())
    workers = set(pure_log.read_text().split())
    assert workers and str(os.getpid()) not in workers  # played by the worker processes only
    assert set(here_log.read_text().split()) == {str(os.getpid())}  # played here, chunk by chunk


def test_share_ranges_cover_every_scene_once_in_order() -> None:
    for n in (1, 2, 7, 79, 2000):
        for parts in (1, 2, 3, 64):
            ranges = share_ranges(n, parts)
            assert len(ranges) == min(n, parts)
            assert [lo for lo, _ in ranges] == [0] + [hi for _, hi in ranges[:-1]]
            assert ranges[-1][1] == n and all(hi > lo for lo, hi in ranges)
            sizes = [hi - lo for lo, hi in ranges]
            assert max(sizes) - min(sizes) <= 1


def test_a_chunk_that_simulates_every_candidate_holds_at_most_the_values_it_may() -> None:
    from fuzzypass.chunks import CHUNK_VALUES, MAX_CHUNK

    assert chunk_size(11, 66, 20, False) == MAX_CHUNK
    size = chunk_size(11, 66, 20, True)
    assert size * 10 * 66 * 20 * 11 <= CHUNK_VALUES < (size + 1) * 10 * 66 * 20 * 11
    assert chunk_size(11, 66, 10_000, True) == 4  # never fewer than 4 scenes


def test_shares_of_a_chunk_played_apart_are_the_chunk_played_whole() -> None:
    m = fuzzypass.PAPER
    system = fuzzypass.load_system("paper")
    batch, kick_rng, policy_rng = run_streams(4, 30, "paper", None, m)
    ((part, sit),) = chunk_situations(batch, 30, system, 3, kick_rng, policy_rng, m.kick_sigma_deg, m)
    chosen = {n: POLICIES[n] for n in ("fuzzy-dynamic", "open-line", "oracle")}
    whole = play(sit, chosen, calibrate=True)
    settings = ShareSettings(system, m, sit.physics, sit.planned_with, chosen, True)
    pieces = [play_share(settings, (part[lo:hi], sit.errors[lo:hi])) for lo, hi in share_ranges(30, 4)]
    for name in chosen:
        for k in range(2):  # outcomes, progress
            joined = np.concatenate([p.kicks[name][k] for p in pieces])
            assert joined.tobytes() == whole.kicks[name][k].tobytes()
    grades = np.concatenate([p.grades for p in pieces if p.grades is not None])
    assert whole.grades is not None and grades.tobytes() == whole.grades.tobytes()

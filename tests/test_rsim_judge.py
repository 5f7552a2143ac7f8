"""The rSim judge (``evaluate --judge rsim``, :mod:`fuzzypass.rsim_judge`): passes played in rSim.

Each test but the last needs the ``sim`` extra (rc-robosim, built by ``make``) and is skipped
without it; the last checks what a user without it is told.
"""

from __future__ import annotations

import importlib.util
import io
import sys

import numpy as np
import pytest

from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.judge_rules import OUTCOME_NAMES
from fuzzypass.world import FIELD_PRESETS, Speeds

needs_rsim = pytest.mark.skipif(
    importlib.util.find_spec("robosim") is None, reason="the sim extra (rc-robosim) is not installed"
)
FIELD = FIELD_PRESETS["ssl-a"].field
NONE = np.full((1, 1, 2), np.nan)


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(argv, stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def judged(a, receiver, target, opponents=NONE, teammates=None, errors=((0.0, 0.02),)):  # type: ignore[no-untyped-def]
    from fuzzypass.rsim_judge import rsim_kicks

    return rsim_kicks(
        [a],
        [receiver],
        [target],
        opponents,
        FIELD,
        Speeds(),
        errors,
        physics="realistic",
        teammates=teammates,
    )


@needs_rsim
def test_a_pass_to_a_free_teammate_is_completed_near_the_planned_point() -> None:
    o = judged((-2.0, 0.0), (1.0, 0.5), (1.0, 0.5))
    assert [OUTCOME_NAMES[x] for x in o.outcome[0]] == ["completed", "completed"]
    assert np.all(np.hypot(*(o.point[0] - [1.0, 0.5]).T) < 1.0)
    assert np.all(np.isfinite(o.receiver_time[0]))


@needs_rsim
def test_a_pass_straight_through_an_opponent_on_the_line_is_intercepted_by_it() -> None:
    o = judged((-2.0, 0.0), (2.0, 0.0), (2.0, 0.0), opponents=[[[5.0, 4.0], [0.0, 0.03]]])
    assert [OUTCOME_NAMES[x] for x in o.outcome[0]] == ["intercepted", "intercepted"]
    assert o.interceptor[0].tolist() == [1, 1]
    assert np.all(o.point[0, :, 0] < 0.0)  # before it got to the receiver


@needs_rsim
def test_a_standing_teammate_on_the_line_blocks_the_pass() -> None:
    o = judged((-2.0, 0.0), (2.0, 0.0), (2.0, 0.0), teammates=[[[np.nan, np.nan], [0.0, 0.0]]])
    assert [OUTCOME_NAMES[x] for x in o.outcome[0]] == ["blocked", "blocked"]
    assert o.blocker[0].tolist() == [1, 1]


@needs_rsim
def test_a_pass_off_the_field_that_no_one_reaches_is_out() -> None:
    o = judged((4.0, 3.0), (-4.0, -3.0), (7.0, 5.0))
    assert [OUTCOME_NAMES[x] for x in o.outcome[0]] == ["out", "out"]
    assert np.all((np.abs(o.point[0, :, 0]) > 5.9) | (np.abs(o.point[0, :, 1]) > 4.4))


@needs_rsim
def test_the_same_seed_gives_the_same_outcomes_here_and_on_two_workers() -> None:
    kw = {"preset": "ssl-b", "kicks": 2, "policies": ["nearest", "most-advanced"], "physics": "realistic"}
    first = evaluate_policies(4, 3, judge="rsim", jobs=1, **kw).to_dict()
    again = evaluate_policies(4, 3, judge="rsim", jobs=2, **kw).to_dict()
    assert first == again
    assert first["settings"]["judge"] == "rsim" and first["calibration"] == []
    other = evaluate_policies(4, 3, **kw).to_dict()["policies"]  # the other judge, the same passes
    assert set(other) == set(first["policies"])


@needs_rsim
def test_evaluate_judge_rsim_prints_the_report() -> None:
    code, out, err = run(
        ["evaluate", "--scenarios", "3", "--kicks", "1", "--preset", "ssl-b", "--physics", "realistic",
         "--judge", "rsim", "--policies", "nearest,fuzzy-dynamic", "--jobs", "1"]
    )  # fmt: skip
    assert code == 0, err
    assert "judged in rSim" in out
    assert "| nearest |" in out and "| fuzzy-dynamic |" in out
    assert "calibration" not in out


@needs_rsim
def test_the_rsim_judge_refuses_fields_and_actions_it_does_not_play() -> None:
    code, _, err = run(["evaluate", "--scenarios", "2", "--judge", "rsim"])  # the paper's 15 x 10 m field
    assert code == 2 and "ssl-a or ssl-b" in err and "Traceback" not in err
    code, _, err = run(["evaluate", "--scenarios", "2", "--judge", "rsim", "--preset", "ssl-a", "--shots"])
    assert code == 2 and "shots" in err


def test_without_the_sim_extra_judge_rsim_exits_2_naming_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "robosim", None)  # import robosim raises ImportError
    code, out, err = run(["evaluate", "--scenarios", "2", "--preset", "ssl-a", "--judge", "rsim"])
    assert code == 2
    assert "pip install 'fuzzypass[sim]'" in err and "sim extra" in err
    assert "Traceback" not in err and out == ""

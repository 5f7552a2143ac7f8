"""``evaluate`` under both physics models: the judge switches, the cross table, the CLI."""

from __future__ import annotations

import io
import json

import pytest

from fuzzypass.cli import main
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.physics import RealisticPhysics


def run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(argv, stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_the_realistic_judge_gives_other_results_with_a_stopped_rate() -> None:
    kw = dict(kicks=5, policies=["nearest", "fuzzy-dynamic"], calibration=False)
    paper = evaluate_policies(60, 4, **kw)  # type: ignore[arg-type]
    real = evaluate_policies(60, 4, physics="realistic", **kw)  # type: ignore[arg-type]
    assert "physics" not in paper.settings and paper.policies["nearest"].stopped_rate is None
    assert real.settings["physics"] == "realistic"
    assert real.settings["judge_parameters"] == {**RealisticPhysics().to_dict()}
    assert real.settings["planned_with"] == "realistic"
    st = real.policies["nearest"]
    assert st.stopped_rate is not None
    total = st.completion_rate + st.interception_rate + st.out_rate + st.stopped_rate
    total += st.blocked_rate + st.illegal_rate
    assert abs(total - 1.0) < 1e-12
    assert paper.policies["nearest"].to_dict() != st.to_dict()
    assert "stopped_rate" in st.to_dict() and "stopped_rate" not in paper.policies["nearest"].to_dict()


def test_the_same_seed_gives_the_same_realistic_evaluation() -> None:
    kw = dict(kicks=3, policies=["open-line", "oracle"], physics="realistic")
    a = evaluate_policies(12, 9, **kw)  # type: ignore[arg-type]
    b = evaluate_policies(12, 9, **kw)  # type: ignore[arg-type]
    assert a.to_dict() == b.to_dict()


def test_evaluate_physics_both_prints_each_model_and_the_cross_table() -> None:
    argv = ["evaluate", "--scenarios", "20", "--kicks", "3", "--policies", "nearest,fuzzy-dynamic"]
    code, text, err = run([*argv, "--physics", "both"])
    assert code == 0, err
    assert "planned with paper physics, judged with paper" in text
    assert "planned with realistic physics, judged with realistic" in text
    assert "planned paper, judged realistic | planned realistic, judged paper |" in text
    assert text.count("| nearest |") == 3  # two model tables and the cross table
    code, text, err = run([*argv, "--physics", "both", "--json"])
    assert code == 0, err
    runs = json.loads(text)["runs"]
    assert [r["settings"].get("physics", "paper") for r in runs] == [
        "paper",
        "realistic",
        "realistic",
        "paper",
    ]


def test_evaluate_physics_paper_is_todays_output() -> None:
    argv = ["evaluate", "--scenarios", "15", "--kicks", "2", "--policies", "nearest"]
    assert run(argv) == run([*argv, "--physics", "paper"])
    code, text, _ = run([*argv, "--physics", "realistic"])
    assert code == 0 and "judged with realistic physics" in text and "stopped untouched: nearest" in text


def test_evaluate_physics_refuses_unknown_models_and_both_with_a_report(tmp_path: object) -> None:
    code, _, err = run(["evaluate", "--physics", "fast"])
    assert code == 2 and "--physics" in err and "Traceback" not in err
    code, _, err = run(["evaluate", "--physics", "both", "--report", str(tmp_path)])
    assert code == 2 and err.count("\n") == 1 and "--report" in err


def test_planned_with_reaches_the_planner(monkeypatch: pytest.MonkeyPatch) -> None:
    import fuzzypass.policies as policies

    seen: list[str] = []
    real_decide = policies.decide

    def decide_with_physics(scenes, system=None, *, physics=None, **kw):  # type: ignore[no-untyped-def]
        seen.append(getattr(physics, "name", "none"))
        return real_decide(scenes, system, physics=physics, **kw)

    monkeypatch.setattr(policies, "decide", decide_with_physics)
    r = evaluate_policies(
        10, 1, kicks=2, policies=["fuzzy-dynamic"], calibration=False, planned_with="realistic"
    )
    assert seen == ["realistic"]
    assert (r.settings["physics"], r.settings["planned_with"]) == ("paper", "realistic")

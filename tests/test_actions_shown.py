"""Shots and chips shown where a decision is: ``plan --plot``, one log's ``replay --moments``, the strip.

A plan asked for shots or chips draws them and marks its best action; a moment and a strip
sample whose best action is a shot or a chip say so. Without the flags every picture, moment
and strip sample is what it was (digests made with the code before shots and chips were shown).
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path
from typing import Any

import pytest

import fuzzypass
from action_scenes import CHIP, HL, OPEN_GOAL, scene, scene_dict
from fuzzypass.cli import main

pytest.importorskip("matplotlib")


def run(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(args), stdout=out, stderr=err, stdin=io.StringIO(""))
    return code, out.getvalue(), err.getvalue()


def artists(fig: Any) -> list[Any]:
    """What a figure draws, as plain values: its lines, patches, texts and arrows (rounded to 1e-6)."""
    ax = fig.axes[0]

    def r(values: Any) -> list[float]:
        return [round(float(v), 6) for v in values]

    out: list[Any] = [ax.get_title()]
    for line in ax.lines:
        x, y = line.get_data()
        out.append(["line", r(x), r(y), line.get_linewidth(), line.get_linestyle(), line.get_marker()])
    for p in ax.patches:
        points = p.get_patch_transform().transform(p.get_path().vertices)  # data coordinates
        out.append(["patch", type(p).__name__, r(points.ravel()), p.get_linewidth()])
    for t in ax.texts:
        arrow = getattr(t, "arrow_patch", None)
        width = None if arrow is None else arrow.get_linewidth()
        out.append(["text", t.get_text(), r(t.get_position()), r(getattr(t, "xy", ())), width])
    out.append(["scatter", len(ax.collections)])
    return out


def digest(value: Any) -> str:
    return hashlib.sha256(json.dumps(value).encode()).hexdigest()


def gids(fig: Any) -> dict[str, Any]:
    return {line.get_gid(): line for line in fig.axes[0].lines if line.get_gid()}


def test_plot_draws_the_shot_and_marks_it_best() -> None:
    from fuzzypass.plot import plot_plan, pyplot

    s = scene(*OPEN_GOAL)
    p = fuzzypass.plan(s, shots=True)
    assert p.best_action is p.shot
    fig = plot_plan(s, p)
    found = gids(fig)
    assert {"shot-line", "shot-aim", "shot-open"} <= set(found)
    line = found["shot-line"]
    assert list(line.get_xdata()) == pytest.approx([s.possessor_xy[0], HL])
    assert found["shot-aim"].get_xdata()[0] == pytest.approx(HL)  # the aim, in the goal mouth
    open_y = sorted(found["shot-open"].get_ydata())
    assert (
        -s.field.goal_width / 2 - 1e-9
        <= open_y[0]
        < p.shot.pass_point[1]
        < open_y[1]
        <= s.field.goal_width / 2 + 1e-9
    )
    assert line.get_linewidth() == 3.5  # the best action drawn thickest
    arrows = [t for t in fig.axes[0].texts if getattr(t, "arrow_patch", None) is not None]
    assert arrows and all(a.arrow_patch.get_linewidth() < 3.5 for a in arrows)  # no pass drawn as the best
    assert fig.axes[0].get_title().startswith(f"possessor {p.possessor} -> shot at (")
    pyplot().close(fig)


def test_plot_draws_chips_dashed_in_the_air_solid_after() -> None:
    from fuzzypass.plot import plot_plan, pyplot

    s = scene(*CHIP)
    p = fuzzypass.plan(s, chips=True, physics="realistic")
    (chip,) = p.chip_options
    fig = plot_plan(s, p)
    found = gids(fig)
    r = chip.receiver
    air, ground, landing = found[f"chip-air-{r}"], found[f"chip-ground-{r}"], found[f"chip-landing-{r}"]
    assert air.get_linestyle() == "--" and ground.get_linestyle() == "-"
    a = s.possessor_xy
    land = (air.get_xdata()[1], air.get_ydata()[1])
    assert float(((land[0] - a[0]) ** 2 + (land[1] - a[1]) ** 2) ** 0.5) == pytest.approx(chip.landing)
    assert (ground.get_xdata()[1], ground.get_ydata()[1]) == pytest.approx(chip.pass_point)
    assert (landing.get_xdata()[0], landing.get_ydata()[0]) == pytest.approx(land)
    best_is_chip = p.best_action is chip
    assert (air.get_linewidth() == 3.5) == best_is_chip
    pyplot().close(fig)


#: sha256 of :func:`artists` of the plot of random scenes 3 and 11 (paper and realistic physics)
#: as the code before shots and chips were drawn wrote them.
PLOT_GOLDEN = {
    "paper": "9dff143f10387d1b7ca865f15d4c290950570d5a6e9773b47b842105ce13518a",
    "realistic": "2209cb10cf136cb7cdbce09b745497df15644882f8c84114e6036e2fbe5b27e4",
}


def plain_figures() -> dict[str, Any]:
    from fuzzypass.plot import plot_plan

    out = {}
    for physics, seed in (("paper", 3), ("realistic", 11)):
        s = fuzzypass.random_scenario(seed)
        out[physics] = plot_plan(s, fuzzypass.plan(s, physics=physics))
    return out


def test_plot_without_the_flags_is_unchanged() -> None:
    from fuzzypass.plot import pyplot

    for physics, fig in plain_figures().items():
        assert digest(artists(fig)) == PLOT_GOLDEN[physics], physics
        assert not gids(fig)
        pyplot().close(fig)


def test_plan_plot_writes_the_picture_with_shots_and_chips(tmp_path: Path) -> None:
    path = tmp_path / "chip.json"
    path.write_text(json.dumps(scene_dict(*CHIP)))
    out = tmp_path / "plan.png"
    code, text, err = run(
        "plan", str(path), "--plot", str(out), "--shots", "--chips", "--physics", "realistic"
    )
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "best action:" in text


# --- one log's moments and the page's strip -------------------------------------------------


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The open-goal and the chip logs of tests/test_shots_live.py (3 s and 2 s at 60 Hz)."""
    pytest.importorskip("google.protobuf")
    from test_shots_live import chip_scene, open_goal, write_game

    folder = tmp_path_factory.mktemp("shown")
    paths = {"goal": folder / "open_goal.log", "chip": folder / "chip.log"}
    write_game(paths["goal"], open_goal(), 3.0)
    write_game(paths["chip"], chip_scene(), 2.0)
    return paths


def moments_of(path: Path, *options: str) -> list[dict[str, Any]]:
    code, out, err = run(
        "replay", str(path), "--team", "yellow", "--moments", "3", "--min-gap", "0.5", *options
    )
    assert code == 0, err
    return [json.loads(line) for line in out.splitlines()]


def test_one_log_moments_name_the_shot(logs: dict[str, Path]) -> None:
    found = moments_of(logs["goal"], "--shots")
    assert len(found) == 3
    assert all(m["action"] == "shot" and m["receiver"] is None for m in found)
    assert all(m["pass_point"][0] == pytest.approx(HL, abs=0.05) for m in found)
    assert all(list(m)[-1] == "action" for m in found)  # last, as the summary's moments have it


def test_one_log_moments_name_what_the_summary_names(logs: dict[str, Path], tmp_path: Path) -> None:
    flags = ("--shots", "--chips", "--physics", "realistic", "--static")
    one = moments_of(logs["chip"], *flags)
    assert one and all(m["action"] in ("pass", "chip", "shot") for m in one)
    summary = tmp_path / "summary.json"
    code, _, err = run(
        "replay", str(logs["chip"]), "--team", "yellow", "--summary", str(summary), "--out-dir", str(tmp_path),
        "--moments", "3", "--min-gap", "0.5", *flags,
    )  # fmt: skip
    assert code == 0, err
    many = json.loads(summary.read_text())["logs"][0]["teams"]["yellow"]["moments"]
    assert [(m["t"], m["action"], m["receiver"]) for m in many] == [
        (m["t"], m["action"], m["receiver"]) for m in one
    ]


def strip_of(path: Path, **spec: Any) -> list[dict[str, Any]]:
    from fuzzypass.games import DeciderSpec, LogFile
    from fuzzypass.games.strip import strip_samples

    with LogFile(str(path), path.name) as log:
        return [s.to_dict() for s in strip_samples(log, DeciderSpec(team="yellow", **spec), 4.0)]


def test_strip_samples_carry_the_best_action(logs: dict[str, Path]) -> None:
    samples = strip_of(logs["goal"], shots=True)
    graded = [s for s in samples if s["grade"] is not None]
    assert graded and all(s["action"] == "shot" for s in graded)
    assert all("action" not in s for s in samples if s["grade"] is None and s["possessor"] is None)


#: sha256 of ``replay LOG --moments 3 --min-gap 0.5`` (the goal log; the chip log with
#: ``--physics realistic``) and of the strip's JSON samples of the goal log, as the code before
#: the moments named the action wrote them: without the flags, bit for bit.
MOMENTS_GOLDEN = {
    "goal": "b2a26ced933bc8047c5e7b97a6a105fd848b2b40381bad7851e8d5c1ea231f3d",
    "chip": "f453f437b6f017cb079df989e0bf4b9b0547e2b0063d8fbd88d5efdc2478739a",
    "strip": "b68972d3c304144402b365f05619a4b822169ef1c279016292e4793f295e1dda",
}


def plain_outputs(logs: dict[str, Path]) -> dict[str, str]:
    return {
        "goal": digest(moments_of(logs["goal"])),
        "chip": digest(moments_of(logs["chip"], "--physics", "realistic")),
        "strip": digest(strip_of(logs["goal"])),
    }


def test_without_the_flags_moments_and_strip_are_unchanged(logs: dict[str, Path]) -> None:
    assert plain_outputs(logs) == MOMENTS_GOLDEN
    assert all("action" not in m for m in moments_of(logs["goal"]))

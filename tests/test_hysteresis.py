"""A choice that holds from frame to frame (fuzzypass.hysteresis, the decision line's ``choice``).

Scripted plan sequences for the rule; a smooth synthetic 11 v 11 game replayed with and without
the hold for the acceptance figures (``pytest -s`` prints them).
"""

from __future__ import annotations

import dataclasses
import io
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fuzzypass.cli import main
from fuzzypass.hysteresis import BETTER, INFEASIBLE, Choice, HoldRule, hold_choice, hold_choices

pytest.importorskip("google.protobuf")

T0 = 1_700_000_000.0
HZ = 60.0


def plan(*options: tuple[int, float | None, tuple[float, float]], possessor: int = 1) -> dict[str, Any]:
    """A plan JSON of (receiver, grade, pass point) options, sorted best first as the planner does."""
    rows = sorted(options, key=lambda o: (-(o[1] if o[1] is not None else -np.inf), o[0]))
    return {
        "possessor": possessor,
        "options": [{"receiver": r, "grade": g, "pass_point": list(p)} for r, g, p in rows],
    }


RULE = HoldRule.for_range((0.0, 20.0), 0.1)


def receivers(plans: list[dict[str, Any] | None], rule: HoldRule | None = RULE) -> list[int | None]:
    return [None if c is None else c.receiver for c in hold_choices(plans, rule)]


def test_near_tie_alternating_every_frame_gives_one_choice() -> None:
    seq = [plan((2, 15.0 + 0.3 * (k % 2), (1, 0)), (3, 15.3 - 0.3 * (k % 2), (0, 1))) for k in range(60)]
    assert len({p["options"][0]["receiver"] for p in seq}) == 2  # the planner's best alternates
    choices = list(hold_choices(seq, RULE))
    assert {c.receiver for c in choices if c is not None} == {choices[0].receiver}
    kept = [c for c in choices if c is not None and c.kept]
    assert kept and all(
        c.best_grade is not None and c.grade is not None and c.best_grade > c.grade for c in kept
    )
    line = kept[0].to_dict()
    assert line["kept"] is True and line["best_grade"] == pytest.approx(15.3) and line["grade"] == 15.0
    assert receivers(seq, None)[:4] == [3, 2, 3, 2]  # without the hold: the flicker
    assert receivers(seq, HoldRule(margin=0.0))[:4] == [3, 2, 3, 2]


def test_clear_overtake_switches_within_one_frame() -> None:
    seq = [plan((2, 15.0, (1, 0)), (3, 14.0, (0, 1)))] * 5
    seq += [plan((2, 15.0, (1, 0)), (3, 15.0 + 0.2 * k, (0, 1))) for k in range(1, 20)]
    got = receivers(seq)
    first = next(i for i, r in enumerate(got) if r == 3)
    overtake = next(i for i, p in enumerate(seq) if p["options"][0]["grade"] > 1.1 * 15.0)
    assert first == overtake  # the first frame past the margin, not one later
    assert list(hold_choices(seq, RULE))[first].switched == BETTER  # type: ignore[union-attr]
    assert set(got[first:]) == {3}


@pytest.mark.parametrize(
    "after",
    [
        plan((2, None, (1, 0)), (3, 14.0, (0, 1))),  # every candidate refused: a teammate on the line
        plan((3, 14.0, (0, 1))),  # no longer a receiver
        plan((2, 9.0, (1, 0)), (3, 9.5, (0, 1))),  # under the floor (the scale's middle)
        plan((2, 12.0, (2.5, 1.5)), (3, 13.0, (0, 1))),  # its point refused: moved 1.8 m, lost 20%
    ],
)
def test_blocked_or_infeasible_switches_at_once(after: dict[str, Any]) -> None:
    seq = [plan((2, 15.0, (1, 0)), (3, 14.0, (0, 1)))] * 3 + [after]
    choices = list(hold_choices(seq, RULE))
    assert choices[2] is not None and choices[2].receiver == 2
    assert choices[3] is not None and choices[3].receiver == 3 and choices[3].switched == INFEASIBLE


def test_a_point_that_jumps_in_a_near_tie_is_still_held() -> None:
    seq = [plan((2, 15.0, (1, 0)), (3, 14.0, (0, 1))), plan((2, 14.8, (2.5, 1.5)), (3, 15.2, (0, 1)))]
    assert receivers(seq) == [2, 2]


def test_resets_no_plan_and_new_possessor() -> None:
    a = plan((2, 15.0, (1, 0)), (3, 14.0, (0, 1)))
    b = plan((2, 15.0, (1, 0)), (3, 15.5, (0, 1)))
    assert receivers([a, b]) == [2, 2]
    assert receivers([a, None, b]) == [2, None, 3]  # a stop, a restart: start again
    other = plan((2, 15.0, (1, 0)), (3, 15.5, (0, 1)), possessor=4)
    assert receivers([a, other]) == [2, 3]
    assert hold_choice(None, {"possessor": 1, "options": []}, RULE) is None
    with pytest.raises(ValueError, match="hold margin"):
        HoldRule(margin=float("nan"))
    shot = Choice(1, 2, (1.0, 0.0), 15.0, kind="shot")  # another kind of action: not in a plan of passes
    assert hold_choice(shot, b, RULE).key == ("pass", 3)  # type: ignore[union-attr]


# --- a smooth synthetic game ---------------------------------------------------------------


def write_smooth_game(path: Path, seconds: float, seed: int = 3) -> None:
    """11 v 11, one robot holds the ball the whole time, the other 21 sway sinusoidally under 1 m/s."""
    from fuzzypass.world.sampling import random_scenario
    from fuzzypass.world.sources.ssl_log import MSG_REFEREE, MSG_VISION_2014, LogWriter
    from fuzzypass.world.sources.ssl_synthetic import geometry_packet, referee_packet, vision_packets

    base = random_scenario(seed, "ssl-a", 11)
    rng = np.random.default_rng(seed)
    n_t = base.team_ids.shape[0]
    xy0 = np.concatenate([base.team_xy, base.opponent_xy])
    amp, freq = rng.uniform(0.2, 0.45, xy0.shape), rng.uniform(0.1, 0.3, xy0.shape)
    phase = rng.uniform(0.0, 2.0 * np.pi, xy0.shape)
    assert np.hypot(*(amp * 2.0 * np.pi * freq).T).max() < 1.0  # every mover under 1 m/s
    holder = int(np.flatnonzero(base.team_ids == base.possessor)[0])
    clip = np.array([base.field.half_length - 0.1, base.field.half_width - 0.1])
    with LogWriter(str(path)) as w:
        w.write(int(T0 * 1e9), MSG_VISION_2014, geometry_packet(base.field))
        for i in range(int(seconds * HZ)):
            t = T0 + i / HZ
            if i % 6 == 0:
                w.write(
                    int(t * 1e9), MSG_REFEREE, referee_packet("FORCE_START", counter=1, stage=1, timestamp=t)
                )
            xy = xy0 + amp * np.sin(2.0 * np.pi * freq * (i / HZ) + phase)
            xy[holder] = xy0[holder]
            xy = np.clip(xy, -clip, clip)
            scene = dataclasses.replace(base, team_xy=xy[:n_t], opponent_xy=xy[n_t:])
            (packet,) = vision_packets(scene, cameras=1, frame_number=i, t_capture=t)
            w.write(int((t + 0.005) * 1e9), MSG_VISION_2014, packet)


def replay(path: Path, *options: str) -> list[dict[str, Any]]:
    out, err = io.StringIO(), io.StringIO()
    code = main(
        ["replay", str(path), "--team", "yellow", *options], stdout=out, stderr=err, stdin=io.StringIO("")
    )
    assert code == 0, err.getvalue()
    return [json.loads(line) for line in out.getvalue().splitlines()]


def runs(lines: list[dict[str, Any]]) -> list[tuple[int, float, str | None]]:
    """Each choice's (receiver, seconds, why the next one replaced it: switched, "end" or None)."""
    keys = [None if ln["choice"] is None else (ln["possessor"], ln["choice"]["receiver"]) for ln in lines]
    starts = [0] + [i for i in range(1, len(keys)) if keys[i] != keys[i - 1]]
    out = []
    for s, e in zip(starts, [*starts[1:], len(keys)], strict=True):
        key = keys[s]
        if key is not None:
            why = "end" if e == len(keys) else (lines[e]["choice"] or {}).get("switched")
            out.append((key[1], lines[e - 1]["timestamp"] - lines[s]["timestamp"] + 1.0 / HZ, why))
    return out


@pytest.fixture(scope="module")
def smooth_game(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("hold") / "smooth.log"
    write_smooth_game(path, 60.0)
    return path


def test_smooth_game_acceptance(smooth_game: Path) -> None:
    free = replay(smooth_game, "--hold", "0")
    held = replay(smooth_game)
    assert [ln["plan"] for ln in free] == [ln["plan"] for ln in held]  # the planner's answer is unchanged
    assert all(ln["choice"] is None or not ln["choice"]["kept"] for ln in free)
    r_free, r_held = runs(free), runs(held)
    short_free = [r for r in r_free if r[1] < 0.2]
    short_held = [r for r in r_held if r[1] < 0.2]
    graded = [ln for ln in held if ln["plan"] is not None and ln["plan"]["best"]["grade"] is not None]
    best = np.array([ln["plan"]["best"]["grade"] for ln in graded])
    chosen = np.array([ln["choice"]["grade"] or 0.0 for ln in graded])
    kept = sum(bool(ln["choice"] and ln["choice"]["kept"]) for ln in held)
    print(
        f"\nsmooth 11 v 11, {len(held)} frames: without the hold {len(r_free)} choices, "
        f"{len(short_free)} under 0.2 s; with --hold 0.1 {len(r_held)} choices, {len(short_held)} under 0.2 s "
        f"({[r[2] for r in short_held]}), {kept} frames kept; mean chosen grade {chosen.mean():.3f} "
        f"vs per-frame best {best.mean():.3f} ({chosen.mean() / best.mean():.4f})"
    )
    assert len(short_free) >= 10  # the flicker is there to remove
    assert all(why in (INFEASIBLE, "end") for _, _, why in short_held)
    assert len(r_held) < len(r_free) / 2 and kept > 0
    assert chosen.mean() >= 0.95 * best.mean()


def test_batching_changes_nothing(tmp_path: Path) -> None:
    from fuzzypass.decisions import Decider
    from fuzzypass.world.live import WorldModel
    from fuzzypass.world.sources.ssl_log import LogReader
    from fuzzypass.world.sources.streams import STREAM_OF_LOG_TYPE

    path = tmp_path / "short.log"
    write_smooth_game(path, 12.0, seed=5)

    def lines(batch: int) -> list[Any]:
        decider, taken, got = Decider(WorldModel(team="yellow")), [], []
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

    one, sixteen = lines(1), lines(16)
    assert one == sixteen
    assert any(c is not None and c["kept"] for _, _, c in one)


def test_cli_hold_option(smooth_game: Path) -> None:
    for bad in ("-0.5", "nan", "x"):
        out, err = io.StringIO(), io.StringIO()
        code = main(["replay", str(smooth_game), "--team", "yellow", "--hold", bad], stdout=out, stderr=err)
        assert code == 2 and "--hold" in err.getvalue()
    out, err = io.StringIO(), io.StringIO()
    code = main(["replay", str(smooth_game), "--team", "both", "--hold", "-0.3"], stdout=out, stderr=err)
    assert code == 2 and "--hold" in err.getvalue()  # the many-logs mode takes any margin (test_hold_page)
    lines = replay(smooth_game, "--hold", "0.5", "--max-frames", "200")
    assert lines and any(ln["choice"] and ln["choice"]["kept"] for ln in lines)

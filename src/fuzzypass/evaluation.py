"""Does the fuzzy passer pass well? Completion, progress and calibration of pass policies.

:func:`evaluate_policies` draws random scenes (the paper's Random positioning),
lets every policy choose a pass, kicks each chosen pass ``K`` times with the
same kick errors for every policy, and measures completion, interception, out,
blocked and illegal rates (95% confidence intervals over scenes; the stopped
rate too under realistic physics), the forward progress of completed passes and
the expected gain (progress when completed, minus a turnover penalty otherwise).
The judge applies the rules of :mod:`fuzzypass.judge_rules`: the passer's other
teammates stand and block the ball, and a reception in a defense area is
illegal; only a legal completion is completed. It also measures calibration:
the grade of every candidate pass against its (legal) completion rate.

The run is played chunk by chunk (:mod:`fuzzypass.chunks`) and counted as it
goes (:mod:`fuzzypass.tallies`). The pure policies
(:attr:`~fuzzypass.policies.Policy.pure`) may be played on worker processes
or Ray tasks, on shares of each chunk; the others, and every random draw, stay
in the calling process, so the report is the same wherever the work is done.

Example:
    >>> r = evaluate_policies(scenes=40, seed=1, kicks=5)
    >>> sorted(r.policies)[:3]
    ['fuzzy-dynamic', 'fuzzy-static', 'most-advanced']
    >>> r.policies["oracle"].completion_rate >= r.policies["random"].completion_rate
    True
"""

from __future__ import annotations

import contextlib
import math
from collections import deque
from collections.abc import Callable, Generator, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzypass.chunks import (
    Piece,
    ShareSettings,
    chunk_situations,
    chunk_size,
    cuts_per_chunk,
    play,
    play_share,
    run_streams,
    share_ranges,
)
from fuzzypass.fuzzy import PassSystem, load_system
from fuzzypass.model import PassModel, get_model
from fuzzypass.parallel import ordered_map, resolve_jobs
from fuzzypass.physics import Physics, PhysicsRange, RealisticPhysics, get_physics
from fuzzypass.policies import Choice, Policy, Situation, select_policies
from fuzzypass.tallies import CALIBRATION_BINS, CalibrationBin, CalibrationTally, PolicyStats, Tally
from fuzzypass.util import FloatArray
from fuzzypass.world import DEFAULT_PRESET, Field, SceneBatch

__all__ = [
    "CALIBRATION_BINS",
    "JUDGES",
    "MIN_PARALLEL_SCENES",
    "CalibrationBin",
    "EvaluationReport",
    "PolicyStats",
    "evaluate_policies",
    "goal_value",
]

#: Fewest scenes worth starting worker processes for (about 0.1 s of work on one core).
MIN_PARALLEL_SCENES = 300


@dataclass(frozen=True)
class EvaluationReport:
    """The result of :func:`evaluate_policies`.

    Attributes:
        policies: Each policy's results, by name.
        calibration: The grade bins (empty when calibration was off).
        grade_range: The system's grade range (for plots; not in the JSON).
        settings: What was run (written to JSON).
    """

    policies: dict[str, PolicyStats]
    calibration: tuple[CalibrationBin, ...]
    grade_range: tuple[float, float]
    settings: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``fuzzypass evaluate --json``."""
        return {
            "policies": {k: v.to_dict() for k, v in self.policies.items()},
            "calibration": [b.to_dict() for b in self.calibration],
            "settings": dict(self.settings),
        }


def evaluate_policies(
    scenes: int,
    seed: int,
    *,
    preset: str = DEFAULT_PRESET,
    players: int | None = None,
    system: PassSystem | None = None,
    kicks: int = 20,
    penalty: float = 3.0,
    kick_sigma_deg: float | None = None,
    policies: Mapping[str, Policy | Callable[[Situation], Choice]] | Sequence[str] | None = None,
    calibration: bool = True,
    progress: Callable[[int], None] | None = None,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    planned_with: Physics | str | None = None,
    jobs: int | None = None,
    ray: str | None = None,
    shots: bool = False,
    goal_gain: float | None = None,
    chips: bool = False,
    judge: str = "fuzzypass",
    tracks: list[Any] | None = None,
) -> EvaluationReport:
    """Compare pass policies on random scenes with Monte Carlo kicks.

    Every pass is judged (kicked) with ``physics``; the fuzzy policies plan with ``planned_with``, so a
    cross run (planned with one model, judged with the other) says whether a plan holds up under the
    other model. The same seed gives the same scenes and kick errors whatever the physics, and the same
    report, bit for bit, whatever ``jobs`` or ``ray``: every random draw is made here, in order.

    Args:
        scenes: Number of random scenes.
        seed: Seed of everything random (scenes, kicks, random policy).
        preset: Field preset.
        players: Players per side (the preset's default when ``None``).
        system: Fuzzy system of the fuzzy policies (the paper's by default).
        kicks: Kicks per chosen pass.
        penalty: Turnover penalty (m) of a pass that is not completed.
        kick_sigma_deg: Kick direction error (standard deviation, degrees; the model's default for ``None``).
        policies: Names from :data:`~fuzzypass.policies.POLICIES` (all by default), or a mapping of names
            to policies. Pure ones (:attr:`~fuzzypass.policies.Policy.pure`) may play on workers.
        calibration: Also measure the grade/completion calibration of every candidate.
        progress: Called with the number of scenes finished after each chunk.
        model: The pass model (:data:`~fuzzypass.model.PAPER` when ``None``).
        physics: The judging physics (the paper's when ``None``) or its name; a range: its nominal one.
        planned_with: The planner's physics (``physics`` when ``None``), or its name; a range plans robustly.
        jobs: Worker processes (:func:`fuzzypass.parallel.resolve_jobs`: ``None`` is every core, 1 this
            process only); runs under :data:`MIN_PARALLEL_SCENES` scenes stay here. Not with ``ray``.
        ray: Play on the Ray cluster at this address (``"local"``, ``"auto"`` or ``HOST:PORT``, joined
            on first use) instead: a task is a chunk, or a share when chunks are few. Not with ``jobs``.
        shots: The fuzzy policies may shoot (:mod:`fuzzypass.shot_judge`); a miss loses ``penalty``.
        goal_gain: A goal's worth, m of progress (:func:`goal_value`; ``None``: the field's length).
        chips: The fuzzy policies may chip (:mod:`fuzzypass.chip_judge`; realistic physics only).
        judge: Who plays the kicks: ``"fuzzypass"`` or ``"rsim"`` (:mod:`fuzzypass.rsim_judge`).
        tracks: With rSim, each kick's :class:`~fuzzypass.rsim_tracks.Track` is appended here.

    Returns:
        The :class:`EvaluationReport` (``physics``, ``planned_with``, ``stopped_rate``: not the paper's).

    Example:
        >>> r = evaluate_policies(20, 3, kicks=4, policies=["nearest"], physics="realistic")
        >>> r.settings["physics"], r.policies["nearest"].stopped_rate is not None
        ('realistic', True)

    Raises:
        ValueError: For an unknown policy or bad counts, both ``jobs`` and ``ray``, chips and paper physics.
        fuzzypass.cluster.ClusterError: Ray is not installed, or the cluster cannot be reached.
    """
    chosen, m, sigma = _checked(policies, model, scenes, kicks, penalty, kick_sigma_deg, jobs, ray)
    args = (chosen, m, system, physics, planned_with, scenes, seed, preset, players, kicks, sigma)
    run = _Run.draw(*args, calibration)
    run.with_actions(shots, goal_gain, chips, judge)
    tallies = {name: Tally(stops=run.stops, shots=shots, chips=chips) for name in chosen}
    bins = CalibrationTally(*run.grade_range) if run.calibration else None
    for size, here, pieces in _plays(run, jobs, ray, tracks):
        _count(here, pieces, tallies, bins, penalty)
        if progress is not None:
            progress(size)
    return run.report(tallies, bins, scenes, seed, penalty)


#: Who may play an evaluation's kicks (``evaluate_policies(judge=...)``).
JUDGES = ("fuzzypass", "rsim")


def _rsim_checked(judge: str, field: Field, shots: bool, chips: bool) -> bool:
    """Whether the rSim judge plays the kicks, checked: rSim importable, its field, no shots or chips.

    Raises:
        ValueError: An unknown judge; rSim with shots, chips or a field it does not have.
        fuzzypass.rsim_judge.RsimMissing: rSim is not installed.
    """
    if judge not in JUDGES:
        raise ValueError(f"judge: {judge!r} is not one of {', '.join(JUDGES)}")
    if judge == "fuzzypass":
        return False
    from fuzzypass.rsim_judge import field_type, load_robosim

    load_robosim()
    if shots or chips:
        raise ValueError("the rSim judge plays passes only: not with shots or chips (yet)")
    field_type(field)
    return True


def _plays(
    run: _Run, jobs: int | None, ray: str | None, tracks: list[Any] | None = None
) -> Iterator[tuple[int, Piece, list[Piece]]]:
    """The chunks played: in rSim (:func:`_in_rsim`), else by :func:`_played` on its workers."""
    return _in_rsim(run, jobs, ray, tracks) if run.rsim else _played(run, _workers(run, jobs, ray), ray)


def _in_rsim(
    run: _Run, jobs: int | None, ray: str | None, tracks: list[Any] | None
) -> Iterator[tuple[int, Piece, list[Piece]]]:
    """Each chunk, in order, with every kick played in rSim (on ``jobs`` workers or ``ray``)."""
    from fuzzypass.rsim_judge import play_rsim

    for part, sit in run.situations():
        yield len(part), play_rsim(sit, run.policies, jobs, ray, tracks), []


def goal_value(field_length: float, goal_gain: float | None = None) -> float:
    """What a goal is worth in metres of progress: ``goal_gain``, or the field's length.

    The default says a goal is worth the ball carried from our goal line to theirs: more than any
    pass can gain (a pass gains at most the passer's distance to the goal), and a shot that
    scores ends the move with the best result a move can have.

    Raises:
        ValueError: ``goal_gain`` not finite.

    Example:
        >>> goal_value(12.0), goal_value(12.0, 5.0)
        (12.0, 5.0)
    """
    if goal_gain is None:
        return float(field_length)
    if not math.isfinite(goal_gain):
        raise ValueError(f"goal_gain: must be finite, not {goal_gain!r}")
    return float(goal_gain)


def _checked(
    policies: Mapping[str, Policy | Callable[[Situation], Choice]] | Sequence[str] | None,
    model: PassModel | str | None,
    scenes: int,
    kicks: int,
    penalty: float,
    kick_sigma_deg: float | None,
    jobs: int | None = None,
    ray: str | None = None,
) -> tuple[dict[str, Policy], PassModel, float]:
    """The policies, the model and the kick error (degrees) of :func:`evaluate_policies`, checked.

    Raises:
        ValueError: An unknown policy, no scene or kick, a penalty or kick error not finite, a
            negative kick error, both ``jobs`` and ``ray``.
    """
    if ray is not None and jobs is not None:
        raise ValueError("jobs and ray: give one (worker processes here, or tasks on a Ray cluster)")
    chosen = select_policies(policies)
    m = get_model(model)
    sigma = m.kick_sigma_deg if kick_sigma_deg is None else kick_sigma_deg
    if scenes < 1 or kicks < 1:
        raise ValueError(f"scenes and kicks must be >= 1, got {scenes} and {kicks}")
    if not (math.isfinite(penalty) and math.isfinite(sigma) and sigma >= 0):
        raise ValueError("penalty and kick_sigma_deg must be finite, sigma >= 0")
    return chosen, m, float(sigma) + 0.0  # -0.0 is 0


@dataclass
class _Run:
    """What an evaluation plays: its policies, system and physics, its scenes and streams, its chunks."""

    policies: dict[str, Policy]
    model: PassModel
    system: PassSystem
    grade_range: tuple[float, float]
    judge: Physics
    planned_with: Physics
    kicks: int
    sigma: float
    calibration: bool
    batch: SceneBatch
    kick_rng: np.random.Generator
    policy_rng: np.random.Generator
    chunk: int
    shots: bool = False
    goal_gain: float = 0.0
    chips: bool = False
    rsim: bool = False

    @classmethod
    def draw(
        cls,
        chosen: dict[str, Policy],
        m: PassModel,
        system: PassSystem | None,
        physics: Physics | str | None,
        planned_with: Physics | str | None,
        scenes: int,
        seed: int,
        preset: str,
        players: int | None,
        kicks: int,
        sigma: float,
        calibration: bool,
    ) -> _Run:
        """The physics and system resolved, the scenes and streams of ``seed`` drawn, the chunk size chosen.

        Chunks are smaller when every candidate pass is simulated (the calibration, or a policy
        such as the oracle that needs it).
        """
        judge = get_physics(physics)
        planner = get_physics(judge if planned_with is None else planned_with)
        if isinstance(judge, PhysicsRange):
            judge = judge.nominal  # a judge plays one physics: a range's nominal one
        sys_ = load_system(m.default_system) if system is None else system
        low, high = m.check(sys_)
        batch, kick_rng, policy_rng = run_streams(seed, scenes, preset, players, m)
        simulates = calibration or any(p.simulates_candidates for p in chosen.values())
        players_most = max(batch.team_xy.shape[1], batch.opponent_xy.shape[1])
        chunk = chunk_size(players_most, m.candidate_count(), kicks, simulates)
        return cls(
            chosen,
            m,
            sys_,
            (low, high),
            judge,
            planner,
            kicks,
            sigma,
            calibration,
            batch,
            kick_rng,
            policy_rng,
            chunk,
        )

    def report(
        self, tallies: dict[str, Tally], bins: CalibrationTally | None, scenes: int, seed: int, penalty: float
    ) -> EvaluationReport:
        """The report of what ``tallies`` and ``bins`` counted."""
        stats = {name: tally.stats() for name, tally in tallies.items()}
        binned = bins.bins() if bins is not None else ()
        return EvaluationReport(stats, binned, self.grade_range, self.settings(scenes, seed, penalty))

    def with_actions(
        self, shots: bool, goal_gain: float | None, chips: bool, judge: str = "fuzzypass"
    ) -> None:
        """Let the fuzzy policies shoot (a goal worth ``goal_gain``, :func:`goal_value`) and chip; the judge.

        ``judge`` ``"rsim"`` plays the kicks in rSim (:func:`fuzzypass.rsim_judge.play_rsim`; ``jobs``
        and ``ray`` share out its kicks): passes only, on its fields, and no calibration.

        Raises:
            ValueError: Chips without realistic physics in both the judge and the planner, naming
                the physics: the paper's has no chip. An unknown judge; rSim with shots, chips or
                a field it does not have.
            fuzzypass.rsim_judge.RsimMissing: The rSim judge without the ``sim`` extra.
        """
        self.rsim = _rsim_checked(judge, self.batch.field, shots, chips)
        self.calibration = self.calibration and not self.rsim
        self.shots, self.goal_gain = shots, goal_value(self.batch.field.length, goal_gain) if shots else 0.0
        for what, ph in (("physics", self.judge), ("planned_with", self.planned_with)):
            if chips and not isinstance(ph, RealisticPhysics):
                raise ValueError(
                    f"chips: need realistic physics ({what} is {ph.name}; the paper's physics has no chip)"
                )
        self.chips = chips

    @property
    def stops(self) -> bool:
        """Whether a ball may stop untouched: under realistic physics, or in rSim."""
        return self.rsim or self.judge.name != "paper"

    def situations(self) -> Iterator[tuple[SceneBatch, Situation]]:
        """The chunks in order, each with its kick errors drawn (the run's one stream of them)."""
        return chunk_situations(
            self.batch,
            self.chunk,
            self.system,
            self.kicks,
            self.kick_rng,
            self.policy_rng,
            self.sigma,
            self.model,
            self.judge,
            self.planned_with,
            self.shots,
            self.goal_gain,
            self.chips,
        )

    def settings(self, scenes: int, seed: int, penalty: float) -> dict[str, Any]:
        """The report's ``settings``: what was run (the physics only when either is not the paper's)."""
        settings = {
            "scenarios": scenes,
            "seed": seed,
            "preset": self.batch.preset,
            "players": self.batch.team_xy.shape[1],
            "system": self.system.name,
            "kicks": self.kicks,
            "penalty": penalty,
            "kick_sigma_deg": self.sigma,
            "ball_speed": self.batch.speeds.ball,
            "robot_speed": self.batch.speeds.robot,
        }
        if self.shots:
            settings["shots"] = True
            settings["goal_gain"] = self.goal_gain
        if self.chips:
            settings["chips"] = True
        if self.rsim:
            from fuzzypass.rsim_judge import STEP_MS

            settings.update(judge="rsim", rsim_step_ms=STEP_MS)
        if self.judge.name != "paper" or self.planned_with.name != "paper":
            settings["physics"] = self.judge.name
            settings["planned_with"] = self.planned_with.name
            settings["judge_parameters"] = self.judge.to_dict()  # ball_speed and robot_speed are the paper's
            if self.planned_with.name == self.judge.name == "realistic" and self.planned_with != self.judge:
                settings["planned_parameters"] = self.planned_with.to_dict()  # a range, or other values
        return settings


def _workers(run: _Run, jobs: int | None, ray: str | None) -> int:
    """Shares to cut each chunk into: on Ray, by the cluster's CPUs; else the worker processes.

    Runs under :data:`MIN_PARALLEL_SCENES` scenes stay in this process (1).
    """
    if ray is not None:
        from fuzzypass import cluster

        cluster.connect(ray)
        return cuts_per_chunk(cluster.cluster_cpus(), -(-len(run.batch) // run.chunk))
    return resolve_jobs(jobs) if len(run.batch) >= MIN_PARALLEL_SCENES else 1


def _played(run: _Run, n_jobs: int, ray: str | None) -> Iterator[tuple[int, Piece, list[Piece]]]:
    """Each chunk, in order: its size, what this process played of it, and the workers' pieces of it.

    With workers (``n_jobs`` shares a chunk, or Ray) the pure policies go to them, shares of each
    chunk, and this process plays the others on each chunk as it draws it; without workers, or
    with no pure policy, everything is played here, the calibration too, one chunk at a time.
    """
    remote = n_jobs > 1 or ray is not None
    pure = {name: p for name, p in run.policies.items() if p.pure} if remote else {}
    local = {name: p for name, p in run.policies.items() if name not in pure}
    if not pure:
        for part, sit in run.situations():
            yield len(part), play(sit, local, run.calibration), []
        return
    settings = ShareSettings(
        run.system,
        run.model,
        run.judge,
        run.planned_with,
        pure,
        run.calibration,
        run.shots,
        run.goal_gain,
        run.chips,
    )
    waiting: deque[tuple[int, Piece, int]] = deque()  # each chunk on its way: size, its piece here, shares
    results = _on_workers(settings, _shares(run, local, n_jobs, waiting), n_jobs, ray)
    with contextlib.closing(results):
        got: list[Piece] = []
        for piece in results:
            got.append(piece)
            while waiting and len(got) >= waiting[0][2]:
                size, here, count = waiting.popleft()
                yield size, here, got[:count]
                got = got[count:]


def _shares(
    run: _Run, local: Mapping[str, Policy], n_jobs: int, waiting: deque[tuple[int, Piece, int]]
) -> Iterator[tuple[SceneBatch, FloatArray]]:
    """The workers' shares of the chunks (scenes, kick errors); this process plays ``local`` on each chunk.

    Each chunk, as it is drawn, goes on ``waiting`` with its size, the piece played here and how
    many shares it was cut into.
    """
    for part, sit in run.situations():
        cuts = share_ranges(len(part), n_jobs)
        waiting.append((len(part), play(sit, local), len(cuts)))
        for lo, hi in cuts:
            yield part[lo:hi], sit.errors[lo:hi]


def _on_workers(
    settings: ShareSettings, tasks: Iterator[tuple[SceneBatch, FloatArray]], n_jobs: int, ray: str | None
) -> Generator[Piece, None, None]:
    """The pieces of ``tasks`` in order: Ray tasks at ``ray``, else ``n_jobs`` forked worker processes."""
    if ray is not None:
        from fuzzypass import cluster

        return cluster.ray_map(play_share, tasks, shared=settings)
    return ordered_map(
        _play_shared, tasks, jobs=n_jobs, initializer=_share_settings, initargs=(settings,), min_items=2
    )


_SHARED: dict[str, ShareSettings] = {}
"""The settings of the run a worker process serves (set in each worker by :func:`_share_settings`)."""


def _share_settings(settings: ShareSettings) -> None:
    _SHARED["settings"] = settings


def _play_shared(task: tuple[SceneBatch, FloatArray]) -> Piece:
    """A worker process's share of a chunk, played with the settings :func:`_share_settings` gave it."""
    return play_share(_SHARED["settings"], task)


def _count(
    here: Piece,
    pieces: list[Piece],
    tallies: dict[str, Tally],
    bins: CalibrationTally | None,
    penalty: float,
) -> None:
    """Count a chunk: each policy's kicks (played here or joined from the workers' pieces), its bins."""
    for name, tally in tallies.items():
        if name in here.kicks:
            outcome, gained = here.kicks[name]
            shots = here.shots.get(name)
            chips = here.chips.get(name)
        else:
            outcome = np.concatenate([p.kicks[name][0] for p in pieces])
            gained = np.concatenate([p.kicks[name][1] for p in pieces])
            shots = np.concatenate([p.shots[name] for p in pieces]) if pieces[0].shots else None
            chips = np.concatenate([p.chips[name] for p in pieces]) if pieces[0].chips else None
        tally.add(outcome, gained, penalty, shots, chips)
    if bins is not None:
        done = [here] if here.grades is not None else pieces
        grades = np.concatenate([p.grades for p in done if p.grades is not None])
        completion = np.concatenate([p.completion for p in done if p.completion is not None])
        bins.add(grades, completion)

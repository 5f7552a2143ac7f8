"""Does the fuzzy passer pass well? Completion, progress and calibration of pass policies.

:func:`evaluate_policies` draws random scenes (the paper's Random positioning),
lets every policy choose a pass, kicks each chosen pass ``K`` times with the
same kick errors for every policy, and measures completion, interception and
out rates (95% confidence intervals over scenes), the forward progress of
completed passes and the expected gain (progress when completed, minus a
turnover penalty otherwise). It also measures calibration: the grade of every
candidate pass against its completion rate.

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
from numpy.typing import NDArray

from fuzzypass.fuzzy import FuzzySystem, load_system
from fuzzypass.model import PassModel, get_model
from fuzzypass.parallel import ordered_map, resolve_jobs
from fuzzypass.physics import Physics, get_physics
from fuzzypass.policies import POLICIES, Choice, Policy, Situation, planning_physics, select_policies
from fuzzypass.simulate import COMPLETED, INTERCEPTED, OUT, STOPPED, simulate_kicks
from fuzzypass.util import FloatArray, finite_or_none
from fuzzypass.world import DEFAULT_PRESET, SceneBatch, random_scenes

__all__ = [
    "CALIBRATION_BINS",
    "MIN_PARALLEL_SCENES",
    "CalibrationBin",
    "EvaluationReport",
    "PolicyStats",
    "evaluate_policies",
]

#: Number of equal grade bins of the calibration table, over the system's grade range.
CALIBRATION_BINS = 10


@dataclass(frozen=True)
class PolicyStats:
    """One policy's results.

    Attributes:
        completion_rate: Share of kicks completed.
        interception_rate: Share intercepted.
        out_rate: Share that went out.
        ci95: 95% interval of the completion rate (over scenes).
        ci95_interception: 95% interval of the interception rate.
        ci95_out: 95% interval of the out rate.
        mean_progress: Mean forward progress of completed passes (m): goal
            distance of the ball holder minus that of the receive point.
        expected_gain: Mean over all kicks of progress when completed, minus
            the turnover penalty otherwise (m).
        passes: Number of kicks.
        stopped_rate: Share that stopped on the field untouched (``None`` under
            the paper's physics, where the ball never stops).
        ci95_stopped: 95% interval of the stopped rate (``None`` likewise).
    """

    completion_rate: float
    interception_rate: float
    out_rate: float
    ci95: tuple[float, float]
    ci95_interception: tuple[float, float]
    ci95_out: tuple[float, float]
    mean_progress: float
    expected_gain: float
    passes: int
    stopped_rate: float | None = None
    ci95_stopped: tuple[float, float] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON object of ``fuzzypass evaluate --json`` (NaN, e.g. no completed pass, is ``null``).

        ``stopped_rate`` and ``ci95_stopped`` are written when they are not ``None``.
        """
        stopped: dict[str, Any] = {}
        if self.stopped_rate is not None and self.ci95_stopped is not None:
            stopped = {
                "stopped_rate": finite_or_none(self.stopped_rate),
                "ci95_stopped": [finite_or_none(v) for v in self.ci95_stopped],
            }
        return {
            "completion_rate": finite_or_none(self.completion_rate),
            "interception_rate": finite_or_none(self.interception_rate),
            "out_rate": finite_or_none(self.out_rate),
            "ci95": [finite_or_none(v) for v in self.ci95],
            "ci95_interception": [finite_or_none(v) for v in self.ci95_interception],
            "ci95_out": [finite_or_none(v) for v in self.ci95_out],
            "mean_progress": finite_or_none(self.mean_progress),
            "expected_gain": finite_or_none(self.expected_gain),
            "passes": self.passes,
            **stopped,
        }


@dataclass(frozen=True)
class CalibrationBin:
    """Candidate passes with grades in ``[low, high)`` (the last bin includes the top grade)."""

    low: float
    high: float
    count: int
    mean_grade: float
    completion: float

    def to_dict(self) -> dict[str, Any]:
        """JSON object."""
        return {
            "grade_low": self.low,
            "grade_high": self.high,
            "count": self.count,
            "mean_grade": self.mean_grade if self.count else None,
            "completion": self.completion if self.count else None,
        }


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


class _Tally:
    """Per-scene sums of one policy, over chunks."""

    def __init__(self, stops: bool = False) -> None:
        self.stops = stops  # the ball can stop (realistic physics): tally a fourth outcome
        self.rates: list[FloatArray] = []  # (S, 4) per-scene shares of the four outcomes
        self.progress_sum = 0.0
        self.completed = 0
        self.gain_sum = 0.0
        self.kicks = 0

    def add(self, outcome: NDArray[np.int8], progress: FloatArray, penalty: float) -> None:
        done = outcome == COMPLETED
        self.rates.append(
            np.stack(
                [
                    done.mean(1),
                    (outcome == INTERCEPTED).mean(1),
                    (outcome == OUT).mean(1),
                    (outcome == STOPPED).mean(1),
                ],
                axis=1,
            )
        )
        self.progress_sum += float(progress[done].sum())
        self.completed += int(done.sum())
        self.gain_sum += float(np.where(done, progress, -penalty).sum())
        self.kicks += outcome.size

    def stats(self) -> PolicyStats:
        rates = np.concatenate(self.rates) if self.rates else np.zeros((0, 4))
        n = rates.shape[0]
        mean = rates.mean(axis=0) if n else np.full(4, math.nan)
        half = 1.96 * rates.std(axis=0, ddof=1) / math.sqrt(n) if n > 1 else np.full(4, math.nan)
        ci = [(max(0.0, float(m - h)), min(1.0, float(m + h))) for m, h in zip(mean, half, strict=True)]
        return PolicyStats(
            completion_rate=float(mean[0]),
            interception_rate=float(mean[1]),
            out_rate=float(mean[2]),
            ci95=ci[0],
            ci95_interception=ci[1],
            ci95_out=ci[2],
            mean_progress=self.progress_sum / self.completed if self.completed else math.nan,
            expected_gain=self.gain_sum / self.kicks if self.kicks else math.nan,
            passes=self.kicks,
            stopped_rate=float(mean[3]) if self.stops else None,
            ci95_stopped=ci[3] if self.stops else None,
        )


def _chunk_size(players: int, candidates: int, kicks: int, calibrate: bool) -> int:
    if not calibrate:
        return 2000
    # Candidate simulation (calibration, the oracle) is S x R x n_c x K x m values.
    per_scene = max(1, (players - 1) * candidates * kicks * players)
    return max(4, min(2000, (1 << 21) // per_scene))


#: The shipped policies that draw nothing from :attr:`Situation.rng`: a worker process can play
#: them on its share of a chunk. Any other policy plays in the calling process, in chunk order,
#: so every random draw comes from the same stream whatever the number of jobs.
_PURE_POLICIES = frozenset(
    {"fuzzy-dynamic", "fuzzy-static", "nearest", "most-advanced", "open-line", "oracle"}
)

#: Fewest scenes worth starting worker processes for (about 0.1 s of work on one core).
MIN_PARALLEL_SCENES = 300

_SHARED: dict[str, Any] = {}
"""What every piece of an evaluation shares (set in each worker by :func:`_setup`)."""


def _setup(settings: dict[str, Any]) -> None:
    _SHARED.clear()
    _SHARED.update(settings)


@dataclass
class _Piece:
    """What the policies played on some scenes: per policy (outcome, progress), and the calibration."""

    kicks: dict[str, tuple[NDArray[np.int8], FloatArray]]
    grades: FloatArray | None = None  # (n,) grades of the candidates on the field, in scene order
    completion: FloatArray | None = None  # (n,) their completion rates


def _play(
    sit: Situation, names: Sequence[str], policies: Mapping[str, Policy], calibrate: bool, judge: Physics
) -> _Piece:
    """Play ``names`` on ``sit`` and kick each choice (with ``judge``); the calibration when asked."""
    goal = sit.scenes.field.goal
    before = np.hypot(*(sit.a - goal).T)  # (S,)
    rows = np.arange(len(sit.a))
    kicks = {}
    for name in names:
        r, point = policies[name](sit)
        out = simulate_kicks(
            sit.a,
            sit.receiver_xy[rows, r],
            point,
            sit.opponents,
            sit.scenes.field,
            sit.scenes.speeds,
            sit.errors,
            physics=judge,
        )
        after = np.hypot(out.point[..., 0] - goal[0], out.point[..., 1] - goal[1])
        kicks[name] = (out.outcome, before[:, None] - after)
    piece = _Piece(kicks)
    if calibrate:
        comp = sit.completion()
        grades = sit.decision(True).grades
        ok = comp >= 0.0
        piece.grades, piece.completion = grades[ok], comp[ok]
    return piece


def _play_share(task: tuple[SceneBatch, FloatArray]) -> _Piece:
    """A worker process's share of a chunk (the settings :func:`_setup` gave it)."""
    return _play_part(_SHARED, task)


def _play_part(s: Mapping[str, Any], task: tuple[SceneBatch, FloatArray]) -> _Piece:
    """A share of a chunk, its scenes and their kick errors: the policies that draw nothing.

    ``s`` holds the system, model, judging and planning physics, the policies
    to play (``pure``) and whether to measure the calibration; a process-pool
    worker and a Ray task get the same pieces for the same share.
    """
    scenes, errors = task
    sit = Situation.draw(
        scenes,
        s["system"],
        kicks=errors.shape[1],
        rng=0,  # the errors are the parent's: these are replaced
        kick_sigma_deg=0.0,
        model=s["model"],
        physics=s["judge"],
        planned_with=s["planned_with"],
    )
    sit.errors = errors
    return _play(sit, s["pure"], POLICIES, s["calibrate"], s["judge"])


def _streams(
    seed: int, scenes: int, preset: str, players: int | None, m: PassModel
) -> tuple[SceneBatch, np.random.Generator, np.random.Generator]:
    """The scenes of a run with ``seed``, and its streams of kick errors and random-policy choices.

    All three are spawned from one ``SeedSequence(seed)``: a run draws the same
    scenes and kicks wherever its chunks are played.
    """
    scene_seq, kick_seq, policy_seq = np.random.SeedSequence(seed).spawn(3)
    batch = random_scenes(np.random.default_rng(scene_seq), scenes, preset, players, speeds=m.speeds)
    return batch, np.random.default_rng(kick_seq), np.random.default_rng(policy_seq)


def _situations(
    batch: SceneBatch,
    chunk: int,
    system: FuzzySystem,
    kicks: int,
    kick_rng: np.random.Generator,
    policy_rng: np.random.Generator,
    sigma: float,
    m: PassModel,
    judge: Physics,
    planned_with: Physics,
) -> Iterator[tuple[SceneBatch, Situation]]:
    """The chunks of ``batch`` in order, each with its kick errors drawn (the one stream of kick errors)."""
    for start in range(0, len(batch), chunk):
        part = batch[start : start + chunk]
        sit = Situation.draw(
            part,
            system,
            kicks=kicks,
            rng=kick_rng,
            kick_sigma_deg=sigma,
            model=m,
            physics=judge,
            planned_with=planned_with,
        )
        sit.rng = policy_rng
        yield part, sit


def _cuts_per_chunk(cpus: int, chunks: int) -> int:
    """Shares to cut each of ``chunks`` chunks into on a Ray cluster with ``cpus`` CPUs.

    As few as give every CPU two tasks (a chunk is already a worker's worth of
    memory, and each task costs the same to send): a long run sends whole
    chunks, a short one (or a big cluster) cuts them, at most into ``cpus`` shares.

    Example:
        >>> _cuts_per_chunk(2, 26), _cuts_per_chunk(2, 1), _cuts_per_chunk(64, 10)
        (1, 2, 13)
    """
    return max(1, min(cpus, -(-2 * cpus // max(1, chunks))))


def _shares(n: int, jobs: int) -> list[tuple[int, int]]:
    """``jobs`` near-equal consecutive ranges of ``0..n`` (fewer when ``n`` is small)."""
    k = max(1, min(jobs, n))
    edges = [round(i * n / k) for i in range(k + 1)]
    return [(edges[i], edges[i + 1]) for i in range(k) if edges[i + 1] > edges[i]]


def evaluate_policies(
    scenes: int,
    seed: int,
    *,
    preset: str = DEFAULT_PRESET,
    players: int | None = None,
    system: FuzzySystem | None = None,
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
) -> EvaluationReport:
    """Compare pass policies on random scenes with Monte Carlo kicks.

    Every pass is judged (kicked) with ``physics``; the planner of the fuzzy
    policies plans with ``planned_with`` (``physics`` when ``None``), so a
    cross run (planned with one model, judged with the other) says whether a
    plan holds up under the other model. The same seed gives the same scenes
    and kick errors whatever the physics.

    Args:
        scenes: Number of random scenes.
        seed: Seed of everything random (scenes, kicks, random policy).
        preset: Field preset.
        players: Players per side (the preset's default when ``None``).
        system: Fuzzy system of the fuzzy policies (the paper's by default).
        kicks: Kicks per chosen pass.
        penalty: Turnover penalty (m) of a pass that is not completed.
        kick_sigma_deg: Kick direction error (standard deviation, degrees; the
            model's default when ``None``).
        policies: Names from :data:`~fuzzypass.policies.POLICIES`, or a
            mapping of names to policies (all of :data:`POLICIES` by default).
        calibration: Also measure the grade/completion calibration of every
            candidate.
        progress: Called with the number of scenes finished after each chunk.
        model: The pass model (:data:`~fuzzypass.model.PAPER` when ``None``).
        physics: The physics that judges the passes (the paper's when ``None``), or its name.
        planned_with: The physics the planner plans with (``physics`` when
            ``None``). HOOK: until :func:`~fuzzypass.planner.decide` takes
            ``physics=``, the planner plans with the paper's physics
            (:func:`~fuzzypass.policies.planning_physics`); the report's
            settings name the physics it actually planned with.
        jobs: Worker processes (:func:`fuzzypass.parallel.resolve_jobs`: ``None`` is every
            core, 1 this process only); runs under :data:`MIN_PARALLEL_SCENES` scenes
            stay in this process. The report is the same, bit for bit, whatever ``jobs``:
            the scenes, kick errors and random choices are all drawn here, in order.
            Not with ``ray``.
        ray: Play the chunks as tasks on the Ray cluster at this address
            (:func:`fuzzypass.cluster.connect`: ``"local"``, ``"auto"`` or
            ``HOST:PORT``; joined on first use) instead of worker processes:
            a task is a chunk, or a share of one when there are fewer than two
            chunks per CPU of the cluster. The report is the same as the local
            run's, as with ``jobs``, whatever the cluster. Not with ``jobs``.

    Returns:
        The :class:`EvaluationReport`; the same seed gives the same report.
        Under physics other than the paper's its settings hold ``physics``
        and ``planned_with``, and each policy its ``stopped_rate``.

    Example:
        >>> r = evaluate_policies(20, 3, kicks=4, policies=["nearest"], physics="realistic")
        >>> r.settings["physics"], r.policies["nearest"].stopped_rate is not None
        ('realistic', True)

    Raises:
        ValueError: For an unknown policy or bad counts, or both ``jobs`` and ``ray``.
        fuzzypass.cluster.ClusterError: Ray is not installed, or the cluster cannot be reached.
    """
    if ray is not None and jobs is not None:
        raise ValueError("jobs and ray: give one (worker processes here, or tasks on a Ray cluster)")
    chosen = select_policies(policies)
    names = list(chosen)
    m = get_model(model)
    sigma = m.kick_sigma_deg if kick_sigma_deg is None else kick_sigma_deg
    if scenes < 1 or kicks < 1:
        raise ValueError(f"scenes and kicks must be >= 1, got {scenes} and {kicks}")
    if not (math.isfinite(penalty) and math.isfinite(sigma) and sigma >= 0):
        raise ValueError("penalty and kick_sigma_deg must be finite, sigma >= 0")
    sigma = float(sigma) + 0.0  # -0.0 is 0
    judge = get_physics(physics)
    planner_physics = planning_physics(judge if planned_with is None else planned_with)
    sys_ = load_system(m.default_system) if system is None else system
    low, high = m.check(sys_)
    edges = np.linspace(low, high, CALIBRATION_BINS + 1)
    batch, kick_rng, policy_rng = _streams(seed, scenes, preset, players, m)
    n_players = batch.team_xy.shape[1]
    calibrate = calibration or any(p.simulates_candidates for p in chosen.values())
    chunk = _chunk_size(max(n_players, batch.opponent_xy.shape[1]), m.candidate_count(), kicks, calibrate)
    tallies = {n: _Tally(stops=judge.name != "paper") for n in names}
    n_bins = CALIBRATION_BINS
    bin_count = np.zeros(n_bins, dtype=np.int64)
    bin_grade = np.zeros(n_bins)
    bin_done = np.zeros(n_bins)
    if ray is not None:
        from fuzzypass import cluster

        cluster.connect(ray)
        n_jobs = _cuts_per_chunk(cluster.cluster_cpus(), -(-scenes // chunk))
    else:
        n_jobs = resolve_jobs(jobs) if scenes >= MIN_PARALLEL_SCENES else 1
    remote = n_jobs > 1 or ray is not None
    pure = [n for n in names if n in _PURE_POLICIES and chosen[n] is POLICIES[n]] if remote else []
    local = [n for n in names if n not in pure]
    shared = {
        "system": sys_,
        "model": m,
        "judge": judge,
        "planned_with": planner_physics,
        "pure": pure,
        "calibrate": calibration,
    }

    def drawn() -> Iterator[tuple[SceneBatch, Situation]]:
        return _situations(batch, chunk, sys_, kicks, kick_rng, policy_rng, sigma, m, judge, planner_physics)

    # Each chunk on its way: (its size, the policies played here, how many shares went to the workers).
    chunks: deque[tuple[int, _Piece, int]] = deque()

    def shares() -> Iterator[tuple[SceneBatch, FloatArray]]:
        """The workers' shares of the chunks; this process plays its own policies as it draws each."""
        for part, sit in drawn():
            cuts = _shares(len(part), n_jobs)
            chunks.append((len(part), _play(sit, local, chosen, False, judge), len(cuts)))
            for lo, hi in cuts:
                yield part[lo:hi], sit.errors[lo:hi]

    def finished() -> Iterator[tuple[int, _Piece, list[_Piece]]]:
        """Each chunk, in order: its size, what was played here, and the workers' pieces."""
        if not pure:  # everything here, the calibration too, one chunk at a time
            for part, sit in drawn():
                yield len(part), _play(sit, local, chosen, calibration, judge), []
            return
        results: Generator[_Piece, None, None]
        if ray is not None:
            from fuzzypass import cluster

            results = cluster.ray_map(_play_part, shares(), shared=shared)
        else:
            results = ordered_map(
                _play_share, shares(), jobs=n_jobs, initializer=_setup, initargs=(shared,), min_items=2
            )
        with contextlib.closing(results):
            got: list[_Piece] = []
            for piece in results:
                got.append(piece)
                while chunks and len(got) >= chunks[0][2]:
                    size, here, count = chunks.popleft()
                    yield size, here, got[:count]
                    got = got[count:]

    for size, here, pieces in finished():
        for name in names:
            if name in here.kicks:
                outcome, gained = here.kicks[name]
            else:
                outcome = np.concatenate([p.kicks[name][0] for p in pieces])
                gained = np.concatenate([p.kicks[name][1] for p in pieces])
            tallies[name].add(outcome, gained, penalty)
        if calibration:
            done = [here] if here.grades is not None else pieces
            g = np.concatenate([p.grades for p in done if p.grades is not None])
            comp = np.concatenate([p.completion for p in done if p.completion is not None])
            which = np.clip(np.searchsorted(edges, g, side="right") - 1, 0, n_bins - 1)
            bin_count += np.bincount(which, minlength=n_bins)
            bin_grade += np.bincount(which, weights=g, minlength=n_bins)
            bin_done += np.bincount(which, weights=comp, minlength=n_bins)
        if progress is not None:
            progress(size)
    bins = (
        tuple(
            CalibrationBin(
                low=float(edges[i]),
                high=float(edges[i + 1]),
                count=int(bin_count[i]),
                mean_grade=float(bin_grade[i] / bin_count[i]) if bin_count[i] else math.nan,
                completion=float(bin_done[i] / bin_count[i]) if bin_count[i] else math.nan,
            )
            for i in range(n_bins)
        )
        if calibration
        else ()
    )
    settings = {
        "scenarios": scenes,
        "seed": seed,
        "preset": batch.preset,
        "players": n_players,
        "system": sys_.name,
        "kicks": kicks,
        "penalty": penalty,
        "kick_sigma_deg": sigma,
        "ball_speed": batch.speeds.ball,
        "robot_speed": batch.speeds.robot,
    }
    if judge.name != "paper" or planner_physics.name != "paper":
        settings["physics"] = judge.name
        settings["planned_with"] = planner_physics.name
        settings["judge_parameters"] = judge.to_dict()  # ball_speed and robot_speed are the paper's
    return EvaluationReport({n: tallies[n].stats() for n in names}, bins, (low, high), settings)

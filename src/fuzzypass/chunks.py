"""The chunks of an evaluation run: its scenes and random streams, chunks and shares of them, and their play.

An evaluation, and every candidate a tuning run scores, draws its scenes, its kick errors and the
random policy's choices from one seed (:func:`run_streams`), cuts the scenes into chunks that fit a
worker's memory (:func:`chunk_size`) and draws each chunk's kick errors in order, in the calling
process (:func:`chunk_situations`). The policies are then played on each chunk (:func:`play`), or on
shares of it (:func:`share_ranges`, :func:`cuts_per_chunk`) in worker processes or Ray tasks
(:func:`play_share`, with :class:`ShareSettings`). Every random draw stays in the calling process, so a
run gives the same numbers wherever its shares are played.

Example:
    >>> import fuzzypass
    >>> from fuzzypass.policies import POLICIES
    >>> batch, kick_rng, policy_rng = run_streams(1, 30, "paper", None, fuzzypass.PAPER)
    >>> paper = fuzzypass.load_system("paper")
    >>> chunks = chunk_situations(batch, 20, paper, 4, kick_rng, policy_rng, 2.0, fuzzypass.PAPER)
    >>> pieces = [play(sit, {"nearest": POLICIES["nearest"]}) for _, sit in chunks]
    >>> [p.kicks["nearest"][0].shape for p in pieces]  # (scenes, kicks) outcomes of each chunk
    [(20, 4), (10, 4)]
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from fuzzypass.chip_judge import simulate_chips
from fuzzypass.fuzzy import PassSystem
from fuzzypass.judge_rules import GOAL
from fuzzypass.model import PassModel
from fuzzypass.physics import Physics
from fuzzypass.policies import SHOT, Policy, Situation
from fuzzypass.shot_judge import simulate_shots
from fuzzypass.simulate import simulate_kicks
from fuzzypass.util import FloatArray
from fuzzypass.world import SceneBatch, random_scenes

__all__ = [
    "CHUNK_VALUES",
    "MAX_CHUNK",
    "Piece",
    "ShareSettings",
    "chunk_situations",
    "chunk_size",
    "cuts_per_chunk",
    "play",
    "play_share",
    "run_streams",
    "share_ranges",
]

#: Most scenes in a chunk.
MAX_CHUNK = 2000
#: Values a chunk that simulates every candidate pass may hold (about 16 MB per array of floats).
CHUNK_VALUES = 1 << 21


def run_streams(
    seed: int, scenes: int, preset: str, players: int | None, model: PassModel
) -> tuple[SceneBatch, np.random.Generator, np.random.Generator]:
    """The scenes of a run with ``seed``, and its streams of kick errors and random-policy choices.

    All three are spawned from one ``SeedSequence(seed)``: a run draws the same scenes and kicks
    wherever its chunks are played, and the same scenes whatever its physics.
    """
    scene_seq, kick_seq, policy_seq = np.random.SeedSequence(seed).spawn(3)
    batch = random_scenes(np.random.default_rng(scene_seq), scenes, preset, players, speeds=model.speeds)
    return batch, np.random.default_rng(kick_seq), np.random.default_rng(policy_seq)


def chunk_size(players: int, candidates: int, kicks: int, simulates_candidates: bool) -> int:
    """Scenes per chunk: :data:`MAX_CHUNK`, fewer when every candidate pass is simulated.

    Simulating the candidates (the calibration, the oracle) holds ``(players - 1) x candidates x
    kicks x players`` values per scene; a chunk holds at most :data:`CHUNK_VALUES` of them (and at
    least 4 scenes).

    Example:
        >>> chunk_size(5, 66, 20, False), chunk_size(5, 66, 20, True), chunk_size(11, 66, 20, True)
        (2000, 79, 14)
    """
    if not simulates_candidates:
        return MAX_CHUNK
    per_scene = max(1, (players - 1) * candidates * kicks * players)
    return max(4, min(MAX_CHUNK, CHUNK_VALUES // per_scene))


def chunk_situations(
    batch: SceneBatch,
    chunk: int,
    system: PassSystem,
    kicks: int,
    kick_rng: np.random.Generator,
    policy_rng: np.random.Generator,
    sigma: float,
    model: PassModel,
    judge: Physics | None = None,
    planned_with: Physics | None = None,
    shots: bool = False,
    goal_gain: float = 0.0,
    chips: bool = False,
) -> Iterator[tuple[SceneBatch, Situation]]:
    """The chunks of ``batch`` in order, each with its :class:`~fuzzypass.policies.Situation`.

    Each chunk's kick errors (``kicks`` per scene, ``sigma`` degrees) are drawn from ``kick_rng``
    as the chunk is reached, the one stream of kick errors of the run; the random policy draws
    from ``policy_rng``. ``judge`` kicks the passes (the paper's physics when ``None``) and the
    planner plans with ``planned_with`` (``judge`` when ``None``); with ``shots`` the fuzzy
    policies may shoot, a goal worth ``goal_gain`` m; with ``chips`` they may chip.
    """
    for start in range(0, len(batch), chunk):
        part = batch[start : start + chunk]
        sit = Situation.draw(
            part,
            system,
            kicks=kicks,
            rng=kick_rng,
            kick_sigma_deg=sigma,
            model=model,
            physics=judge,
            planned_with=planned_with,
            shots=shots,
            goal_gain=goal_gain,
            chips=chips,
        )
        sit.rng = policy_rng
        yield part, sit


def cuts_per_chunk(cpus: int, chunks: int) -> int:
    """Shares to cut each of ``chunks`` chunks into on a Ray cluster with ``cpus`` CPUs.

    As few as give every CPU two tasks (a chunk is already a worker's worth of memory, and each
    task costs the same to send): a long run sends whole chunks, a short one (or a big cluster)
    cuts them, at most into ``cpus`` shares.

    Example:
        >>> cuts_per_chunk(2, 26), cuts_per_chunk(2, 1), cuts_per_chunk(64, 10)
        (1, 2, 13)
    """
    return max(1, min(cpus, -(-2 * cpus // max(1, chunks))))


def share_ranges(n: int, parts: int) -> list[tuple[int, int]]:
    """``parts`` near-equal consecutive ranges ``(start, stop)`` of ``0..n`` (fewer when ``n`` is small).

    Example:
        >>> share_ranges(10, 3), share_ranges(2, 4)
        ([(0, 3), (3, 7), (7, 10)], [(0, 1), (1, 2)])
    """
    k = max(1, min(parts, n))
    edges = [round(i * n / k) for i in range(k + 1)]
    return [(edges[i], edges[i + 1]) for i in range(k) if edges[i + 1] > edges[i]]


@dataclass
class Piece:
    """What the policies played on some scenes.

    Attributes:
        kicks: Per policy, the (S, K) outcome codes and (S, K) forward progress (m) of its kicks.
        grades: (n,) grades of the candidates on the field, in scene order (``None``: no calibration).
        completion: (n,) their completion rates.
        shots: Per policy, (S,) which scenes it shot in (only when the situation allows shots).
        chips: Per policy, (S,) which scenes it chipped in (only when the situation allows chips).
    """

    kicks: dict[str, tuple[NDArray[np.int8], FloatArray]]
    grades: FloatArray | None = None
    completion: FloatArray | None = None
    shots: dict[str, NDArray[np.bool_]] = field(default_factory=dict)
    chips: dict[str, NDArray[np.bool_]] = field(default_factory=dict)


def play(sit: Situation, policies: Mapping[str, Policy], calibrate: bool = False) -> Piece:
    """Play ``policies`` on ``sit`` in order, kick each choice (with ``sit.physics``), and calibrate if asked.

    Every kick is judged with the scene's other teammates standing (:attr:`Situation.teammates`).
    The progress of a kick is how much nearer the goal the ball ends than the passer stands. A
    shot (receiver :data:`~fuzzypass.policies.SHOT`, with ``sit.shots``) is judged by
    :func:`~fuzzypass.shot_judge.simulate_shots`; a goal's progress is ``sit.goal_gain``. A chip
    (a choice's third array, its speed, finite; with ``sit.chips``) is judged by
    :func:`~fuzzypass.chip_judge.simulate_chips`.
    """
    goal = sit.scenes.field.goal
    before = np.hypot(*(sit.a - goal).T)  # (S,)
    rows = np.arange(len(sit.a))
    kicks = {}
    shots = {}
    chips = {}
    for name, policy in policies.items():
        choice = policy(sit)
        r, point = choice[0], choice[1]
        speed = choice[2] if len(choice) == 3 else None
        shot = r == SHOT
        r = np.where(shot, 0, r) if sit.shots else r
        out = simulate_kicks(
            sit.a,
            sit.receiver_xy[rows, r],
            point,
            sit.opponents,
            sit.scenes.field,
            sit.scenes.speeds,
            sit.errors,
            physics=sit.physics,
            teammates=sit.teammates[rows, r],
        )
        after = np.hypot(out.point[..., 0] - goal[0], out.point[..., 1] - goal[1])
        outcome, progress = out.outcome, before[:, None] - after
        if sit.shots:
            outcome, progress = _with_shots(sit, shot, point, outcome, progress)
            shots[name] = shot
        if sit.chips:
            chip = np.zeros(len(r), dtype=bool) if speed is None else np.isfinite(speed)
            outcome, progress = _with_chips(sit, chip, r, point, speed, outcome, progress)
            chips[name] = chip
        kicks[name] = (outcome, progress)
    piece = Piece(kicks, shots=shots, chips=chips)
    if calibrate:
        comp = sit.completion()
        grades = sit.decision(True).grades
        ok = comp >= 0.0
        piece.grades, piece.completion = grades[ok], comp[ok]
    return piece


def _with_shots(
    sit: Situation, shot: NDArray[np.bool_], aim: FloatArray, outcome: NDArray[np.int8], progress: FloatArray
) -> tuple[NDArray[np.int8], FloatArray]:
    """The kicks' outcomes and progress with the shots' rows judged as shots (a goal gains ``goal_gain``)."""
    if not shot.any():
        return outcome, progress
    res = simulate_shots(
        sit.a[shot],
        aim[shot],
        sit.opponents[shot],
        sit.scenes.field,
        sit.scenes.speeds,
        sit.errors[shot],
        physics=sit.physics,
        teammates=sit.shooter_mates[shot],
    )
    outcome, progress = outcome.copy(), progress.copy()
    outcome[shot] = res.outcome
    progress[shot] = np.where(res.outcome == GOAL, sit.goal_gain, 0.0)
    return outcome, progress


def _with_chips(
    sit: Situation,
    chip: NDArray[np.bool_],
    r: NDArray[np.intp],
    point: FloatArray,
    speed: FloatArray | None,
    outcome: NDArray[np.int8],
    progress: FloatArray,
) -> tuple[NDArray[np.int8], FloatArray]:
    """The kicks' outcomes and progress with the chips' rows judged as chips (progress as a pass's)."""
    if speed is None or not chip.any():
        return outcome, progress
    rows = np.flatnonzero(chip)
    res = simulate_chips(
        sit.a[rows],
        point[rows],
        speed[rows],
        sit.receiver_xy[rows, r[rows]],
        sit.opponents[rows],
        sit.scenes.field,
        sit.errors[rows],
        physics=sit.physics,
        teammates=sit.teammates[rows, r[rows]],
    )
    goal = sit.scenes.field.goal
    before = np.hypot(sit.a[rows, 0] - goal[0], sit.a[rows, 1] - goal[1])
    after = np.hypot(res.point[..., 0] - goal[0], res.point[..., 1] - goal[1])
    outcome, progress = outcome.copy(), progress.copy()
    outcome[rows], progress[rows] = res.outcome, before[:, None] - after
    return outcome, progress


@dataclass(frozen=True)
class ShareSettings:
    """What every share of a run is played with (sent once to each worker process or Ray worker).

    Attributes:
        system: The fuzzy system of the fuzzy policies.
        model: The pass model.
        judge: The physics that kicks the passes.
        planned_with: The physics the planner plans with.
        policies: The policies played on the shares (pure ones: :attr:`~fuzzypass.policies.Policy.pure`).
        calibrate: Whether the shares measure the calibration.
        shots: Whether the fuzzy policies may shoot.
        goal_gain: What a goal is worth, m.
        chips: Whether the fuzzy policies may chip.
    """

    system: PassSystem
    model: PassModel
    judge: Physics
    planned_with: Physics
    policies: Mapping[str, Policy]
    calibrate: bool
    shots: bool = False
    goal_gain: float = 0.0
    chips: bool = False


def play_share(settings: ShareSettings, task: tuple[SceneBatch, FloatArray]) -> Piece:
    """Play a share of a chunk, its scenes and their (S, K) kick errors, with ``settings``.

    A worker process and a Ray task get the same piece for the same share: the kick errors are
    the calling process's, and a pure policy draws nothing.
    """
    scenes, errors = task
    sit = Situation.draw(
        scenes,
        settings.system,
        kicks=errors.shape[1],
        rng=0,  # the errors are the caller's: these are replaced
        kick_sigma_deg=0.0,
        model=settings.model,
        physics=settings.judge,
        planned_with=settings.planned_with,
        shots=settings.shots,
        goal_gain=settings.goal_gain,
        chips=settings.chips,
    )
    sit.errors = errors
    return play(sit, settings.policies, settings.calibrate)

"""What a tuning run scores a candidate system by, and where: the objective and its scorers.

The objective (:func:`score`) is the expected gain of the ``fuzzy-dynamic`` policy on fixed
training scenes and kicks (common random numbers: candidates are compared on the same passes),
the mean over every preset and judge; :func:`holdout_comparison` plays the same policy on the
held-out scenes of a run. With ``shots`` the fuzzy policy plans the shot too and shoots when it
grades at least as well as the best pass (a goal worth ``goal_gain`` m, the field's length by
default; a missed shot loses the penalty), so the system, which rates the shot as it rates a
pass, is tuned for shooting too. The candidates of a generation are scored on worker processes
started once a run (:class:`PoolScorer`) or as tasks on a Ray cluster (:class:`RayScorer`: a task
per candidate and share of a training chunk), the same number either way. :mod:`fuzzypass.tune`
runs the search.

Example:
    >>> import fuzzypass
    >>> paper = fuzzypass.load_system("paper")
    >>> score(paper, scenes=8, seed=2, kicks=2) != score(paper, scenes=8, seed=2, kicks=2, shots=True)
    True
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
from typing import Any

import numpy as np

from fuzzypass.chunks import (
    ShareSettings,
    chunk_situations,
    chunk_size,
    cuts_per_chunk,
    play_share,
    run_streams,
    share_ranges,
)
from fuzzypass.evaluation import evaluate_policies, goal_value
from fuzzypass.fuzzy import PassSystem
from fuzzypass.model import PassModel
from fuzzypass.parallel import WorkerPool
from fuzzypass.physics import Physics, get_physics
from fuzzypass.policies import POLICIES
from fuzzypass.search_space import SearchSpace
from fuzzypass.tallies import PolicyStats, Tally
from fuzzypass.util import FloatArray
from fuzzypass.world import DEFAULT_PRESET

__all__ = [
    "HOLDOUT_SEED_OFFSET",
    "PoolScorer",
    "Presets",
    "RayScorer",
    "holdout_comparison",
    "presets_of",
    "score",
]

#: One field preset, or several that a run trains on together.
Presets = str | Sequence[str]


def presets_of(preset: Presets) -> tuple[str, ...]:
    """The presets of ``preset`` as a tuple (one name: a tuple of one).

    Example:
        >>> presets_of("ssl-a"), presets_of(["ssl-a", "ssl-b"])
        (('ssl-a',), ('ssl-a', 'ssl-b'))
    """
    return (preset,) if isinstance(preset, str) else tuple(preset)


#: The held-out scenes of a tuning run with seed ``s`` are drawn with seed ``s + HOLDOUT_SEED_OFFSET``.
HOLDOUT_SEED_OFFSET = 1_000_003


_WORKER: dict[str, Any] = {}


def _init_worker(settings: dict[str, Any]) -> None:
    # In a worker Ctrl-C is ignored (fuzzypass.parallel): the parent stops the run, keeping the best.
    _WORKER.update(settings)


def score(
    system: PassSystem,
    *,
    scenes: int,
    seed: int,
    preset: Presets = DEFAULT_PRESET,
    kicks: int = 20,
    penalty: float = 3.0,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    jobs: int | None = None,
    ray: str | None = None,
    judges: Sequence[Physics] | None = None,
    shots: bool = False,
    goal_gain: float | None = None,
) -> float:
    """Expected gain (m per pass) of the ``fuzzy-dynamic`` policy with ``system``.

    With several presets, the mean of the expected gains on ``scenes`` scenes of each; with
    ``judges``, the passes are planned with ``physics`` and kicked by each judge, and the score is
    the mean over every preset and judge.
    Else the passes are planned and judged with ``physics`` (the paper's when ``None``),
    on up to ``jobs`` processes or on the Ray cluster at ``ray`` (as
    :func:`~fuzzypass.evaluation.evaluate_policies`: the same number either way). With ``shots``
    the policy may shoot, a goal worth ``goal_gain`` m (``None``: the field's length), as
    ``evaluate_policies(..., shots=True)`` plays it.

    Example:
        >>> import fuzzypass
        >>> gain = score(fuzzypass.load_system("paper"), scenes=8, seed=2, kicks=2)
        >>> gain == score(fuzzypass.load_system("paper"), scenes=8, seed=2, kicks=2, jobs=1)
        True
    """
    gains = [
        _fuzzy_dynamic(
            system,
            scenes,
            seed,
            p,
            kicks,
            penalty,
            model,
            j,
            jobs,
            ray,
            physics,
            shots=shots,
            goal_gain=goal_gain,
        ).expected_gain
        for p in presets_of(preset)
        for j in _judges(physics, judges)
    ]
    return float(np.mean(gains))


def _judges(physics: Physics | str | None, judges: Sequence[Physics] | None) -> tuple[Physics, ...]:
    """The physics that kick the passes: ``judges``, or the planner's own."""
    return (get_physics(physics),) if not judges else tuple(judges)


def _fuzzy_dynamic(
    system: PassSystem,
    scenes: int,
    seed: int,
    preset: str,
    kicks: int,
    penalty: float,
    model: PassModel | str | None,
    physics: Physics | str | None = None,
    jobs: int | None = None,
    ray: str | None = None,
    planned_with: Physics | str | None = None,
    *,
    shots: bool = False,
    goal_gain: float | None = None,
) -> PolicyStats:
    """The ``fuzzy-dynamic`` policy's stats on one preset's scenes, kicked by one judge."""
    r = evaluate_policies(
        scenes,
        seed,
        preset=preset,
        system=system,
        kicks=kicks,
        penalty=penalty,
        policies=["fuzzy-dynamic"],
        calibration=False,
        model=model,
        physics=get_physics(physics),
        planned_with=None if planned_with is None else get_physics(planned_with),
        jobs=jobs,
        ray=ray,
        shots=shots,
        goal_gain=goal_gain if shots else None,
    )
    return r.policies["fuzzy-dynamic"]


def holdout_comparison(
    systems: dict[str, PassSystem],
    *,
    scenes: int,
    seed: int,
    preset: Presets = DEFAULT_PRESET,
    kicks: int = 20,
    penalty: float = 3.0,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    jobs: int | None = None,
    ray: str | None = None,
    judges: Sequence[Physics] | None = None,
    shots: bool = False,
    goal_gain: float | None = None,
) -> dict[str, PolicyStats]:
    """The ``fuzzy-dynamic`` results of each system on held-out scenes of a run with ``seed``.

    With several presets, a row per system and preset, labelled ``"LABEL, PRESET"``; with several
    ``judges``, a row per judge too (``"LABEL, judge K"``, K from 1, in the order given).
    The scenes are drawn with seed ``seed + HOLDOUT_SEED_OFFSET``: none of them is a
    training scene of that run. Each pass is planned and judged with ``physics``, on up
    to ``jobs`` processes or on the Ray cluster at ``ray``; with ``shots`` the policy may shoot
    (as in :func:`score`) and each row counts its shots and goals.

    Example:
        >>> import fuzzypass
        >>> rows = holdout_comparison({"start": fuzzypass.load_system("paper")}, scenes=5, seed=0, kicks=2)
        >>> list(rows), rows["start"].passes
        (['start'], 10)
    """
    held = seed + HOLDOUT_SEED_OFFSET
    presets = presets_of(preset)
    kickers = _judges(physics, judges)

    def name(label: str, p: str, k: int) -> str:
        parts = [label] + ([p] if len(presets) > 1 else []) + ([f"judge {k + 1}"] if len(kickers) > 1 else [])
        return ", ".join(parts)

    return {
        name(label, p, k): _fuzzy_dynamic(
            system,
            scenes,
            held,
            p,
            kicks,
            penalty,
            model,
            judge,
            jobs,
            ray,
            physics,
            shots=shots,
            goal_gain=goal_gain,
        )
        for label, system in systems.items()
        for p in presets
        for k, judge in enumerate(kickers)
    }


def _score_vector(x: FloatArray) -> float:
    space: SearchSpace = _WORKER["space"]
    return score(space.decode(x), **_WORKER["score"], jobs=1)  # the candidates share the cores


# A candidate on Ray: its vector (None: the starting system), a training chunk and a share of it.
_Item = tuple[FloatArray | None, int, int, int]


def _training_data(space: SearchSpace, score_args: dict[str, Any]) -> dict[str, Any]:
    """The training chunks (scenes and kick errors), drawn as :func:`score` draws them, and the settings.

    What every Ray task of a run reads: put in the object store once per run. ``"groups"`` is the
    number of chunks of each preset, in order (the parts are every preset's chunks, one after another).
    """
    m: PassModel = score_args["model"]
    planner: Physics = score_args["physics"]
    shots = bool(score_args.get("shots"))
    parts, groups = [], []
    seed, scenes, kicks = score_args["seed"], score_args["scenes"], score_args["kicks"]
    for preset in presets_of(score_args["preset"]):
        for judge in _judges(planner, score_args.get("judges")):
            batch, kick_rng, policy_rng = run_streams(seed, scenes, preset, None, m)
            players = max(batch.team_xy.shape[1], batch.opponent_xy.shape[1])
            chunk = chunk_size(players, m.candidate_count(), kicks, False)
            chunks = chunk_situations(
                batch, chunk, space.base, kicks, kick_rng, policy_rng, m.kick_sigma_deg, m, judge
            )
            goal = goal_value(batch.field.length, score_args.get("goal_gain")) if shots else 0.0
            mine = [(part, sit.errors, judge, goal) for part, sit in chunks]
            parts += mine
            groups.append(len(mine))
    return {"space": space, "parts": parts, "groups": groups, "model": m, "planner": planner, "shots": shots}


def _score_part(data: dict[str, Any], item: _Item) -> tuple[Any, FloatArray]:
    """One Ray task: the ``fuzzy-dynamic`` kicks (outcomes, progress) of a candidate on a share of a chunk."""
    x, c, lo, hi = item
    space: SearchSpace = data["space"]
    part, errors, judge, goal = data["parts"][c]
    settings = ShareSettings(
        system=space.base if x is None else space.decode(x),
        model=data["model"],
        judge=judge,
        planned_with=data["planner"],
        policies={"fuzzy-dynamic": POLICIES["fuzzy-dynamic"]},
        calibrate=False,
        shots=data["shots"],
        goal_gain=goal,
    )
    return play_share(settings, (part[lo:hi], errors[lo:hi])).kicks["fuzzy-dynamic"]


class RayScorer:
    """Scores candidates on a Ray cluster: (candidate, share) tasks, each candidate's shares put together.

    The training chunks go to the object store once (:func:`fuzzypass.cluster.share`). A
    candidate's shares are joined chunk by chunk in chunk order and tallied as
    :func:`score` tallies them, so its gain is the same number as the local score.
    """

    def __init__(self, address: str, space: SearchSpace, score_args: dict[str, Any]) -> None:
        from fuzzypass import cluster

        cluster.connect(address)
        self._cluster = cluster
        self._penalty = float(score_args["penalty"])
        data = _training_data(space, score_args)
        self._sizes = [len(part) for part, *_ in data["parts"]]
        self._groups: list[int] = data["groups"]
        self._data = cluster.share(data)

    def gains(self, xs: Sequence[FloatArray | None]) -> list[float]:
        """The training gain of each candidate (``None``: the starting system), in order."""
        cpus = self._cluster.cluster_cpus()
        per_chunk = cuts_per_chunk(cpus, len(xs) * len(self._sizes))  # the gains do not depend on it
        cuts = [share_ranges(n, per_chunk) for n in self._sizes]
        items: list[_Item] = [(x, c, lo, hi) for x in xs for c, cut in enumerate(cuts) for lo, hi in cut]
        results = self._cluster.ray_map(_score_part, items, shared=self._data)
        gains = []
        with contextlib.closing(results):  # Ctrl-C or a failed task: the tasks in flight are cancelled
            for _ in xs:
                per_preset, chunk = [], 0
                for n_chunks in self._groups:
                    tally = Tally()
                    for cut in cuts[chunk : chunk + n_chunks]:
                        got = [next(results) for _ in cut]
                        tally.add(
                            np.concatenate([outcome for outcome, _ in got]),
                            np.concatenate([gained for _, gained in got]),
                            self._penalty,
                        )
                    per_preset.append(tally.stats().expected_gain)
                    chunk += n_chunks
                gains.append(float(np.mean(per_preset)))
        return gains

    def close(self) -> None:
        """Nothing to stop: the cluster stays for the process."""


class PoolScorer:
    """Scores candidates on worker processes started once a run (:class:`~fuzzypass.parallel.WorkerPool`).

    Each worker scores whole candidates in its one process (``jobs=1``): the candidates share the cores.
    """

    def __init__(self, jobs: int | None, space: SearchSpace, score_args: dict[str, Any]) -> None:
        self._pool = WorkerPool(
            jobs, initializer=_init_worker, initargs=({"space": space, "score": score_args},)
        )

    def gains(self, xs: Sequence[FloatArray]) -> list[float]:
        """The training gain of each candidate, in order."""
        return self._pool.map(_score_vector, xs)

    def close(self) -> None:
        """Stop the workers."""
        self._pool.close()

"""Tune the fuzzy passer on what happens: CMA-ES over membership functions (and rules).

The search (:class:`~fuzzypass.search_space.SearchSpace`) moves every
membership-function breakpoint of the four inputs that lies inside its universe
(points on or beyond the universe's ends are shoulders and stay), keeping each
set's points in order; with ``rules=True`` it also moves every rule's
consequent grade. A candidate system is scored by
the expected gain of the ``fuzzy-dynamic`` policy on fixed training scenes and
kicks (common random numbers, so candidates are compared on the same passes),
judged by the evaluation's rules: a pass a standing teammate blocks, or one
received in a defense area, loses the turnover penalty like any pass not completed.
Tuned on several field presets at once (``preset=("ssl-a", "ssl-b")``), a candidate's
score is the mean of its expected gains on each preset's scenes (as many of each,
drawn with the run's seed), so one system is trained for every field it will play on.
The calling process keeps the optimiser state; the candidates are scored on worker processes
(``jobs``) or as tasks on a Ray cluster (``ray``: a task per candidate and share of a training
chunk; one whose worker died runs again), with the same result either way: the same seed gives
the same run. The checkpoint is written atomically after every generation; on shared storage a
run whose driver died resumes from it on any machine.
Tuned against several judges (``judges=``: physics that kick every training pass, for
example the two ends of a range of real fields and opponents), the planner plans with
``physics`` and the score is the mean over every preset and judge.

Example:
    >>> import fuzzypass
    >>> space = SearchSpace(fuzzypass.load_system("paper"))
    >>> space.size, space.decode(space.x0) == fuzzypass.load_system("paper")
    (29, True)
"""

from __future__ import annotations

import contextlib
import os
import pickle
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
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
from fuzzypass.evaluation import evaluate_policies
from fuzzypass.fuzzy import FuzzySystem, dump, load_system
from fuzzypass.model import PassModel, get_model
from fuzzypass.parallel import WorkerPool
from fuzzypass.physics import Physics, get_physics
from fuzzypass.policies import POLICIES
from fuzzypass.search_space import SearchSpace
from fuzzypass.tallies import PolicyStats, Tally
from fuzzypass.util import FloatArray, atomic_write
from fuzzypass.world import DEFAULT_PRESET

__all__ = [
    "HOLDOUT_SEED_OFFSET",
    "Generation",
    "SearchSpace",
    "TuneResult",
    "holdout_comparison",
    "presets_of",
    "score",
    "tune",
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
    system: FuzzySystem,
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
) -> float:
    """Expected gain (m per pass) of the ``fuzzy-dynamic`` policy with ``system``.

    With several presets, the mean of the expected gains on ``scenes`` scenes of each; with
    ``judges``, the passes are planned with ``physics`` and kicked by each judge, and the score is
    the mean over every preset and judge.
    Else the passes are planned and judged with ``physics`` (the paper's when ``None``),
    on up to ``jobs`` processes or on the Ray cluster at ``ray`` (as
    :func:`~fuzzypass.evaluation.evaluate_policies`: the same number either way).

    Example:
        >>> import fuzzypass
        >>> gain = score(fuzzypass.load_system("paper"), scenes=8, seed=2, kicks=2)
        >>> gain == score(fuzzypass.load_system("paper"), scenes=8, seed=2, kicks=2, jobs=1)
        True
    """
    gains = [
        _fuzzy_dynamic(system, scenes, seed, p, kicks, penalty, model, j, jobs, ray, physics).expected_gain
        for p in presets_of(preset)
        for j in _judges(physics, judges)
    ]
    return float(np.mean(gains))


def _judges(physics: Physics | str | None, judges: Sequence[Physics] | None) -> tuple[Physics, ...]:
    """The physics that kick the passes: ``judges``, or the planner's own."""
    return (get_physics(physics),) if not judges else tuple(judges)


def _fuzzy_dynamic(
    system: FuzzySystem,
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
) -> PolicyStats:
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
    )
    return r.policies["fuzzy-dynamic"]


def holdout_comparison(
    systems: dict[str, FuzzySystem],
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
) -> dict[str, PolicyStats]:
    """The ``fuzzy-dynamic`` results of each system on held-out scenes of a run with ``seed``.

    With several presets, a row per system and preset, labelled ``"LABEL, PRESET"``; with several
    ``judges``, a row per judge too (``"LABEL, judge K"``, K from 1, in the order given).
    The scenes are drawn with seed ``seed + HOLDOUT_SEED_OFFSET``: none of them is a
    training scene of that run. Each pass is planned and judged with ``physics``, on up
    to ``jobs`` processes or on the Ray cluster at ``ray``.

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
            system, scenes, held, p, kicks, penalty, model, judge, jobs, ray, physics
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
            mine = [(part, sit.errors, judge) for part, sit in chunks]
            parts += mine
            groups.append(len(mine))
    return {"space": space, "parts": parts, "groups": groups, "model": m, "planner": planner}


def _score_part(data: dict[str, Any], item: _Item) -> tuple[Any, FloatArray]:
    """One Ray task: the ``fuzzy-dynamic`` kicks (outcomes, progress) of a candidate on a share of a chunk."""
    x, c, lo, hi = item
    space: SearchSpace = data["space"]
    part, errors, judge = data["parts"][c]
    settings = ShareSettings(
        system=space.base if x is None else space.decode(x),
        model=data["model"],
        judge=judge,
        planned_with=data["planner"],
        policies={"fuzzy-dynamic": POLICIES["fuzzy-dynamic"]},
        calibrate=False,
    )
    return play_share(settings, (part[lo:hi], errors[lo:hi])).kicks["fuzzy-dynamic"]


class _RayScorer:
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
        self._sizes = [len(part) for part, _, _ in data["parts"]]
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


class _PoolScorer:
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


@dataclass(frozen=True)
class Generation:
    """Progress of a tuning run after one generation.

    Attributes:
        generation: Generations run in total (across resumes).
        best_gain: Best training gain so far (m per pass).
        scenes: Training scenes played in this generation (candidates x scenes).
        seconds: Wall time of the generation.
    """

    generation: int
    best_gain: float
    scenes: int
    seconds: float

    @property
    def scenes_per_second(self) -> float:
        """Scenes played per second, across every process or machine that played them.

        Example:
            >>> Generation(1, 0.5, scenes=6000, seconds=2.0).scenes_per_second
            3000.0
        """
        return self.scenes / self.seconds if self.seconds > 0 else float("inf")


@dataclass
class TuneResult:
    """What a tuning run found.

    Attributes:
        system: The best system.
        train_gain: Its expected gain on the training scenes.
        start_gain: The starting system's expected gain on them.
        generations: Generations run in total (across resumes).
        history: Best training gain after each generation.
    """

    system: FuzzySystem
    train_gain: float
    start_gain: float
    generations: int
    history: list[float] = field(default_factory=list)


def tune(
    out: str | os.PathLike[str],
    *,
    scenes: int = 1000,
    seed: int = 0,
    generations: int = 30,
    rules: bool = False,
    base: FuzzySystem | None = None,
    preset: Presets = DEFAULT_PRESET,
    kicks: int = 20,
    penalty: float = 3.0,
    popsize: int | None = None,
    sigma0: float = 0.3,
    jobs: int | None = None,
    workers: int | None = None,
    checkpoint: str | os.PathLike[str] | None = None,
    resume: bool = False,
    on_generation: Callable[[int, float], None] | None = None,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    ray: str | None = None,
    progress: Callable[[Generation], None] | None = None,
    judges: Sequence[Physics] | None = None,
) -> TuneResult:
    """Run CMA-ES; write the best system to ``out`` after every generation (the module docstring says how).

    Args:
        out: Where the best ``.fis`` so far is kept (written atomically).
        scenes: Training scenes (of each preset).
        seed: Seed of the training scenes, kicks and CMA-ES.
        generations: Generations to run (in this call).
        rules: Also search the rule consequents.
        base: Starting system (the paper's by default).
        preset: Field preset of the training scenes, or several (the score is the mean of theirs).
        kicks: Kicks per pass.
        penalty: Turnover penalty (m).
        popsize: CMA-ES population (its default when ``None``).
        sigma0: Initial step, in tenths of each input's universe.
        jobs: Processes scoring candidates (:func:`fuzzypass.parallel.resolve_jobs`), started once a run.
        workers: The former name of ``jobs`` (used when ``jobs`` is ``None``).
        checkpoint: Checkpoint file (default: ``out`` + ``.ckpt``), written after every generation.
        resume: Continue from the checkpoint if it exists; the run goes on as if it had not stopped.
        on_generation: Called with (generation, best gain so far).
        model: The pass model (:data:`~fuzzypass.model.PAPER` when ``None``).
        physics: The physics that plans and judges every training pass (the paper's when ``None``).
        ray: Score on the Ray cluster at this address (:func:`fuzzypass.cluster.connect`), not with ``jobs``.
        progress: Called after every generation with its :class:`Generation` (scenes per second too).
        judges: Physics that each kick every training pass (``physics`` plans); ``None``: ``physics``.

    Returns:
        The :class:`TuneResult`. On Ctrl-C the best system so far is on disk and the interrupt propagates.

    Raises:
        ValueError: The checkpoint was made with other settings, or both ``jobs`` and ``ray``.
        fuzzypass.cluster.ClusterError: No Ray, no cluster, or a task's worker died on every try.

    Example:
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     tune(f"{d}/t.fis", scenes=10, generations=1, popsize=3, kicks=2, jobs=1).generations
        1
    """
    cma = _cma()
    n_jobs = jobs if jobs is not None else workers
    if ray is not None and n_jobs is not None:
        raise ValueError("jobs and ray: give one (worker processes here, or tasks on a Ray cluster)")
    space, score_args = _setup(base, model, rules, scenes, seed, preset, kicks, penalty, physics, judges)
    out_path, ckpt = _paths(out, checkpoint)
    on_ray = _RayScorer(ray, space, score_args) if ray is not None else None
    state = _start(cma, ckpt, resume, space, score_args, popsize, sigma0, on_ray, n_jobs)
    scorer = on_ray if on_ray is not None else _PoolScorer(n_jobs, space, score_args)
    try:
        _generations(state, space, scorer.gains, generations, out_path, ckpt, on_generation, progress)
    finally:
        scorer.close()
        dump(space.decode(state["best_x"]), out_path)
    return _result(space, state)


def _paths(out: str | os.PathLike[str], checkpoint: str | os.PathLike[str] | None) -> tuple[Path, Path]:
    """Where the best system and the checkpoint go (by default ``out`` + ``.ckpt``)."""
    out_path = Path(out)
    ckpt = Path(checkpoint) if checkpoint is not None else out_path.with_name(out_path.name + ".ckpt")
    return out_path, ckpt


def _cma() -> Any:
    """The ``cma`` package (the ``tune`` extra).

    Raises:
        ImportError: It is not installed (the message says how to install it).
    """
    try:
        import cma
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("tuning needs the cma package: pip install 'fuzzypass[tune]'") from None
    return cma


def _setup(
    base: FuzzySystem | None,
    model: PassModel | str | None,
    rules: bool,
    scenes: int,
    seed: int,
    preset: Presets,
    kicks: int,
    penalty: float,
    physics: Physics | str | None,
    judges: Sequence[Physics] | None = None,
) -> tuple[SearchSpace, dict[str, Any]]:
    """The search space around ``base`` (checked against the model), and :func:`score`'s settings.

    The settings are what a checkpoint is checked against on resume.
    """
    m = get_model(model)
    base_sys = load_system(m.default_system) if base is None else base
    m.check(base_sys)
    score_args: dict[str, Any] = {
        "scenes": scenes,
        "seed": seed,
        "preset": preset if isinstance(preset, str) else presets_of(preset),
        "kicks": kicks,
        "penalty": penalty,
        "model": m,
        "physics": get_physics(physics),
    }
    if judges:
        score_args["judges"] = tuple(get_physics(j) for j in judges)
    return SearchSpace(base_sys, rules=rules), score_args


def _start(
    cma: Any,
    ckpt: Path,
    resume: bool,
    space: SearchSpace,
    score_args: dict[str, Any],
    popsize: int | None,
    sigma0: float,
    on_ray: _RayScorer | None,
    jobs: int | None,
) -> dict[str, Any]:
    """The run's state: the checkpoint's when resuming from one, else a new CMA-ES and the start gain.

    The state (the checkpoint) holds the CMA-ES with its generator's state, the best vector and
    gain so far, the start gain, the generations run, the best gain after each, and the settings.

    Raises:
        ValueError: The checkpoint was made with other settings.
    """
    if resume and ckpt.exists():
        with open(ckpt, "rb") as fh:
            state: dict[str, Any] = pickle.load(fh)  # our own checkpoint file
        if state.get("score") != score_args or state.get("rules") != space.rules:
            raise ValueError(f"{ckpt}: checkpoint was made with other settings; remove it or match them")
        return state  # with its CMA-ES's generator: the run goes on as if it had not stopped
    opts = {"seed": score_args["seed"] + 1, "verbose": -9, "bounds": [-10.0, 10.0]}
    if popsize:
        opts["popsize"] = popsize
    es = cma.CMAEvolutionStrategy(space.x0, sigma0, opts)
    gain = on_ray.gains([None])[0] if on_ray is not None else score(space.base, **score_args, jobs=jobs)
    return {
        "es": es,
        "best_x": space.x0.copy(),
        "best_f": gain,
        "start_gain": gain,
        "generation": 0,
        "history": [],
        "score": score_args,
        "rules": space.rules,
    }


def _generations(
    state: dict[str, Any],
    space: SearchSpace,
    gains_of: Callable[[list[FloatArray]], list[float]],
    generations: int,
    out: Path,
    ckpt: Path,
    on_generation: Callable[[int, float], None] | None,
    progress: Callable[[Generation], None] | None,
) -> None:
    """Run ``generations`` more generations of ``state``; save the best system and checkpoint after each."""
    es = state["es"]
    for _ in range(generations):
        started = time.perf_counter()
        xs = es.ask()
        gains = gains_of(xs)
        es.tell(xs, [-g for g in gains])
        i = int(np.argmax(gains))
        if gains[i] > state["best_f"]:
            state["best_f"] = float(gains[i])
            state["best_x"] = np.array(xs[i])
        state["generation"] += 1
        state["history"].append(state["best_f"])
        dump(space.decode(state["best_x"]), out)
        atomic_write(ckpt, pickle.dumps(state))
        if on_generation is not None:
            on_generation(state["generation"], state["best_f"])
        if progress is not None:
            seconds = time.perf_counter() - started
            groups = len(presets_of(state["score"]["preset"])) * len(state["score"].get("judges") or (None,))
            scenes = len(xs) * state["score"]["scenes"] * groups
            progress(Generation(state["generation"], state["best_f"], scenes, seconds))


def _result(space: SearchSpace, state: dict[str, Any]) -> TuneResult:
    """The :class:`TuneResult` of a run's state."""
    return TuneResult(
        space.decode(state["best_x"]),
        float(state["best_f"]),
        float(state["start_gain"]),
        int(state["generation"]),
        list(state["history"]),
    )

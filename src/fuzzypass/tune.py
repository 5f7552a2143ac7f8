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
``physics`` and the score is the mean over every preset and judge. With ``shots=True`` the
policy scored may shoot (a goal worth ``goal_gain``), so the system is tuned for the shot it
rates too. The objective and its scorers are :mod:`fuzzypass.tune_objective`'s.

Example:
    >>> import fuzzypass
    >>> space = SearchSpace(fuzzypass.load_system("paper"))
    >>> space.size, space.decode(space.x0) == fuzzypass.load_system("paper")
    (29, True)
"""

from __future__ import annotations

import os
import pickle
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fuzzypass.fuzzy import PassSystem, dump, load_system, type2_fis
from fuzzypass.fuzzy.type2 import Type2System
from fuzzypass.model import PassModel, get_model
from fuzzypass.physics import Physics, get_physics
from fuzzypass.search_space import SearchSpace
from fuzzypass.tune_objective import (
    HOLDOUT_SEED_OFFSET,
    PoolScorer,
    Presets,
    RayScorer,
    holdout_comparison,
    presets_of,
    score,
)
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

    system: PassSystem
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
    base: PassSystem | None = None,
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
    shots: bool = False,
    goal_gain: float | None = None,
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
        shots: The policy scored may shoot (:func:`~fuzzypass.tune_objective.score`).
        goal_gain: A goal's worth with ``shots``, m (``None``: the field's length).

    Returns:
        The :class:`TuneResult`. On Ctrl-C the best system so far is on disk and the interrupt propagates.

    Raises:
        ValueError: Other settings in the checkpoint, ``jobs`` and ``ray``, ``goal_gain`` without ``shots``.
        fuzzypass.cluster.ClusterError: No Ray, no cluster, or a task's worker died on every try.

    Example:
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as d:
        ...     tune(f"{d}/t.fis", scenes=10, generations=1, popsize=3, kicks=2, jobs=1).generations
        1
    """
    n_jobs = _jobs(jobs, workers, ray)
    setup = (base, model, rules, scenes, seed, preset, kicks, penalty, physics, judges, (shots, goal_gain))
    space, score_args = _setup(*setup)
    out_path, ckpt = _paths(out, checkpoint)
    on_ray = RayScorer(ray, space, score_args) if ray is not None else None
    state = _start(ckpt, resume, space, score_args, popsize, sigma0, on_ray, n_jobs)
    scorer = on_ray if on_ray is not None else PoolScorer(n_jobs, space, score_args)
    try:
        _generations(state, space, scorer.gains, generations, out_path, ckpt, on_generation, progress)
    finally:
        scorer.close()
        _dump(space.decode(state["best_x"]), out_path)
    return _result(space, state)


def _dump(system: PassSystem, path: str | os.PathLike[str]) -> None:
    """Write the system as ``.fis``, atomically: MATLAB's Version=3.0 form for an interval type-2 one."""
    if isinstance(system, Type2System):
        type2_fis.dump(system, path)
    else:
        dump(system, path)


def _jobs(jobs: int | None, workers: int | None, ray: str | None) -> int | None:
    """The worker processes of a run (``jobs``, else its former name ``workers``), none with ``ray``.

    Raises:
        ValueError: Both processes and ``ray``.
    """
    n_jobs = jobs if jobs is not None else workers
    if ray is not None and n_jobs is not None:
        raise ValueError("jobs and ray: give one (worker processes here, or tasks on a Ray cluster)")
    return n_jobs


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
    base: PassSystem | None,
    model: PassModel | str | None,
    rules: bool,
    scenes: int,
    seed: int,
    preset: Presets,
    kicks: int,
    penalty: float,
    physics: Physics | str | None,
    judges: Sequence[Physics] | None = None,
    aims: tuple[bool, float | None] = (False, None),
) -> tuple[SearchSpace, dict[str, Any]]:
    """The search space around ``base`` (checked against the model), and :func:`score`'s settings.

    The settings are what a checkpoint is checked against on resume; ``aims`` is ``(shots,
    goal_gain)``, in the settings only with shots, so a checkpoint made before shots still resumes.

    Raises:
        ValueError: ``goal_gain`` without shots.
    """
    shots, goal_gain = aims
    if goal_gain is not None and not shots:
        raise ValueError("goal_gain: takes shots (without shots nothing scores)")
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
    if shots:
        score_args |= {"shots": True, "goal_gain": goal_gain}
    return SearchSpace(base_sys, rules=rules), score_args


def _start(
    ckpt: Path,
    resume: bool,
    space: SearchSpace,
    score_args: dict[str, Any],
    popsize: int | None,
    sigma0: float,
    on_ray: RayScorer | None,
    jobs: int | None,
) -> dict[str, Any]:
    """The run's state: the checkpoint's when resuming from one, else a new CMA-ES and the start gain.

    The state (the checkpoint) holds the CMA-ES with its generator's state, the best vector and
    gain so far, the start gain, the generations run, the best gain after each, and the settings.

    Raises:
        ValueError: The checkpoint was made with other settings.
        ImportError: No ``cma`` package.
    """
    cma = _cma()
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
        _dump(space.decode(state["best_x"]), out)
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

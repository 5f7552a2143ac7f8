"""Tune the fuzzy passer on what happens: CMA-ES over membership functions (and rules).

The search moves every membership-function breakpoint of the four inputs that
lies inside its universe (points on or beyond the universe's ends are
shoulders and stay), keeping each set's points in order; with ``rules=True``
it also moves every rule's consequent grade. A candidate system is scored by
the expected gain of the ``fuzzy-dynamic`` policy on fixed training scenes and
kicks (common random numbers, so candidates are compared on the same passes).

Example:
    >>> import fuzzypass
    >>> space = SearchSpace(fuzzypass.load_system("paper"))
    >>> space.size, space.decode(space.x0) == fuzzypass.load_system("paper")
    (29, True)
"""

from __future__ import annotations

import os
import pickle
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from fuzzypass.evaluation import PolicyStats, evaluate_policies
from fuzzypass.fuzzy import FuzzySystem, Rule, dump, load_system
from fuzzypass.model import PassModel, get_model
from fuzzypass.parallel import WorkerPool
from fuzzypass.physics import Physics, get_physics
from fuzzypass.util import FloatArray, atomic_write
from fuzzypass.world import DEFAULT_PRESET

__all__ = ["HOLDOUT_SEED_OFFSET", "SearchSpace", "TuneResult", "holdout_comparison", "score", "tune"]

#: The held-out scenes of a tuning run with seed ``s`` are drawn with seed ``s + HOLDOUT_SEED_OFFSET``.
HOLDOUT_SEED_OFFSET = 1_000_003


@dataclass(frozen=True)
class _Slot:
    var: int
    term: int
    param: int
    scale: float


class SearchSpace:
    """Maps a real vector to a valid pass system around a starting one.

    Attributes:
        base: The starting system.
        rules: Whether rule consequents are searched too.
        x0: The starting vector (all zeros: the base system).
        size: Number of dimensions.
    """

    def __init__(self, base: FuzzySystem, *, rules: bool = False) -> None:
        self.base = base
        self.rules = rules
        slots = []
        for vi, var in enumerate(base.inputs):
            lo, hi = var.range
            for ti, t in enumerate(var.terms):
                if t.kind not in ("trimf", "trapmf"):
                    continue
                for pi, p in enumerate(t.params):
                    if lo < p < hi:
                        slots.append(_Slot(vi, ti, pi, (hi - lo) / 10.0))
        self._slots = tuple(slots)
        out = base.outputs[0]
        self._n_out = len(out.terms)
        self._rule_slots = tuple(
            i
            for i, r in enumerate(base.rules)
            if rules and float(r.consequent[0]).is_integer() and r.consequent[0] > 0
        )
        self.size = len(self._slots) + len(self._rule_slots)
        self.x0 = np.zeros(self.size)

    def decode(self, x: FloatArray) -> FuzzySystem:
        """The system of vector ``x`` (breakpoints clipped to the universe, each set sorted)."""
        x = np.asarray(x, dtype=float)
        params = [[list(t.params) for t in var.terms] for var in self.base.inputs]
        for z, s in zip(x, self._slots, strict=False):
            lo, hi = self.base.inputs[s.var].range
            start = self.base.inputs[s.var].terms[s.term].params[s.param]
            params[s.var][s.term][s.param] = float(np.clip(start + z * s.scale, lo, hi))
        inputs = tuple(
            replace(
                var,
                terms=tuple(replace(t, params=tuple(sorted(p))) for t, p in zip(var.terms, ps, strict=True)),
            )
            for var, ps in zip(self.base.inputs, params, strict=True)
        )
        rules = list(self.base.rules)
        for z, ri in zip(x[len(self._slots) :], self._rule_slots, strict=True):
            r = rules[ri]
            grade = int(np.clip(round(r.consequent[0] + 2.0 * z), 1, self._n_out))
            rules[ri] = Rule(r.antecedent, (grade, *r.consequent[1:]), r.weight, r.connection)
        return self.base.with_(inputs=inputs, rules=tuple(rules))


_WORKER: dict[str, Any] = {}


def _init_worker(settings: dict[str, Any]) -> None:
    # In a worker Ctrl-C is ignored (fuzzypass.parallel): the parent stops the run, keeping the best.
    _WORKER.update(settings)


def score(
    system: FuzzySystem,
    *,
    scenes: int,
    seed: int,
    preset: str = DEFAULT_PRESET,
    kicks: int = 20,
    penalty: float = 3.0,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    jobs: int | None = None,
) -> float:
    """Expected gain (m per pass) of the ``fuzzy-dynamic`` policy with ``system``.

    The passes are planned and judged with ``physics`` (the paper's when ``None``),
    on up to ``jobs`` processes (as :func:`~fuzzypass.evaluation.evaluate_policies`).
    """
    return _fuzzy_dynamic(system, scenes, seed, preset, kicks, penalty, model, physics, jobs).expected_gain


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
        jobs=jobs,
    )
    return r.policies["fuzzy-dynamic"]


def holdout_comparison(
    systems: dict[str, FuzzySystem],
    *,
    scenes: int,
    seed: int,
    preset: str = DEFAULT_PRESET,
    kicks: int = 20,
    penalty: float = 3.0,
    model: PassModel | str | None = None,
    physics: Physics | str | None = None,
    jobs: int | None = None,
) -> dict[str, PolicyStats]:
    """The ``fuzzy-dynamic`` results of each system on held-out scenes of a run with ``seed``.

    The scenes are drawn with seed ``seed + HOLDOUT_SEED_OFFSET``: none of them is a
    training scene of that run. Each pass is planned and judged with ``physics``, on up
    to ``jobs`` processes.

    Example:
        >>> import fuzzypass
        >>> rows = holdout_comparison({"start": fuzzypass.load_system("paper")}, scenes=5, seed=0, kicks=2)
        >>> list(rows), rows["start"].passes
        (['start'], 10)
    """
    held = seed + HOLDOUT_SEED_OFFSET
    return {
        label: _fuzzy_dynamic(system, scenes, held, preset, kicks, penalty, model, physics, jobs)
        for label, system in systems.items()
    }


def _score_vector(x: FloatArray) -> float:
    space: SearchSpace = _WORKER["space"]
    return score(space.decode(x), **_WORKER["score"], jobs=1)  # the candidates share the cores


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
    preset: str = DEFAULT_PRESET,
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
) -> TuneResult:
    """Run CMA-ES; write the best system to ``out`` after every generation.

    Args:
        out: Where the best ``.fis`` so far is kept (written atomically).
        scenes: Training scenes.
        seed: Seed of the training scenes, kicks and CMA-ES.
        generations: Generations to run (in this call).
        rules: Also search the rule consequents.
        base: Starting system (the paper's by default).
        preset: Field preset of the training scenes.
        kicks: Kicks per pass.
        penalty: Turnover penalty (m).
        popsize: CMA-ES population (its default when ``None``).
        sigma0: Initial step, in tenths of each input's universe.
        jobs: Processes evaluating candidates (:func:`fuzzypass.parallel.resolve_jobs`:
            every core when ``None``, 1 for this process only); started once for the run.
        workers: The former name of ``jobs`` (used when ``jobs`` is ``None``).
        checkpoint: Checkpoint file (default: ``out`` + ``.ckpt``), written
            after every generation.
        resume: Continue from the checkpoint if it exists.
        on_generation: Called with (generation, best gain so far).
        model: The pass model (:data:`~fuzzypass.model.PAPER` when ``None``).
        physics: The physics that plans and judges every training pass (the
            paper's when ``None``).

    Returns:
        The :class:`TuneResult`. On Ctrl-C the best system so far is already on
        disk and the ``KeyboardInterrupt`` propagates.
    """
    try:
        import cma
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("tuning needs the cma package: pip install 'fuzzypass[tune]'") from None
    m = get_model(model)
    base_sys = load_system(m.default_system) if base is None else base
    m.check(base_sys)
    out_path = Path(out)
    ckpt = Path(checkpoint) if checkpoint is not None else out_path.with_name(out_path.name + ".ckpt")
    score_args: dict[str, Any] = {
        "scenes": scenes,
        "seed": seed,
        "preset": preset,
        "kicks": kicks,
        "penalty": penalty,
        "model": m,
        "physics": get_physics(physics),
    }
    space = SearchSpace(base_sys, rules=rules)
    state: dict[str, Any]
    if resume and ckpt.exists():
        with open(ckpt, "rb") as fh:
            state = pickle.load(fh)  # our own checkpoint file
        if state.get("score") != score_args or state.get("rules") != rules:
            raise ValueError(f"{ckpt}: checkpoint was made with other settings; remove it or match them")
        es = state["es"]
    else:
        opts = {"seed": seed + 1, "verbose": -9, "bounds": [-10.0, 10.0]}
        if popsize:
            opts["popsize"] = popsize
        es = cma.CMAEvolutionStrategy(space.x0, sigma0, opts)
        start_gain = score(base_sys, **score_args, jobs=jobs if jobs is not None else workers)
        state = {
            "es": es,
            "best_x": space.x0.copy(),
            "best_f": start_gain,
            "start_gain": start_gain,
            "generation": 0,
            "history": [],
            "score": score_args,
            "rules": rules,
        }
    pool = WorkerPool(
        jobs if jobs is not None else workers,
        initializer=_init_worker,
        initargs=({"space": space, "score": score_args},),
    )
    try:
        for _ in range(generations):
            xs = es.ask()
            gains = pool.map(_score_vector, xs)
            es.tell(xs, [-g for g in gains])
            i = int(np.argmax(gains))
            if gains[i] > state["best_f"]:
                state["best_f"] = float(gains[i])
                state["best_x"] = np.array(xs[i])
            state["generation"] += 1
            state["history"].append(state["best_f"])
            dump(space.decode(state["best_x"]), out_path)
            atomic_write(ckpt, pickle.dumps(state))
            if on_generation is not None:
                on_generation(state["generation"], state["best_f"])
    finally:
        pool.close()
        dump(space.decode(state["best_x"]), out_path)
    best = space.decode(state["best_x"])
    return TuneResult(
        best,
        float(state["best_f"]),
        float(state["start_gain"]),
        int(state["generation"]),
        list(state["history"]),
    )

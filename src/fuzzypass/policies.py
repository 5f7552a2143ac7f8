"""Pass policies: the fuzzy passer and the simple rules a team would use otherwise.

A :class:`Policy` is a value: a name, a function of a :class:`Situation` (a
chunk of scenes with their kicks) returning, per scene, the index of the chosen
receiver and the pass point, whether it needs every candidate pass simulated
(as the Monte Carlo oracle does), and whether it is pure (draws nothing at
random, so an evaluation may play it on worker processes). Adding one is a few
lines::

    def longest(sit: Situation) -> Choice:
        d = np.hypot(*(sit.receiver_xy - sit.a[:, None, :]).transpose(2, 0, 1))
        r = d.argmax(axis=1)
        return r, sit.receiver_xy[np.arange(len(r)), r]

    evaluate_policies(1000, 1, policies={**POLICIES, "longest": Policy("longest", longest, pure=True)})

Example:
    >>> import fuzzypass
    >>> from fuzzypass.world import random_scenes
    >>> sit = Situation.draw(random_scenes(0, 8), fuzzypass.load_system("paper"), kicks=4, rng=1)
    >>> r, point = POLICIES["nearest"](sit)
    >>> r.shape, point.shape
    ((8,), (8, 2))
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from fuzzypass.fuzzy import PassSystem
from fuzzypass.judge_rules import other_teammates
from fuzzypass.model import PassModel, get_model
from fuzzypass.peers import thunderbots as thunderbots_peer
from fuzzypass.peers import tigers as tigers_peer
from fuzzypass.physics import Physics, get_physics
from fuzzypass.planner import Decision, decide
from fuzzypass.simulate import COMPLETED, simulate_kicks
from fuzzypass.util import FloatArray, IndexArray, generator
from fuzzypass.world import SceneBatch

__all__ = [
    "POLICIES",
    "SHOT",
    "Action",
    "Choice",
    "Policy",
    "Situation",
    "best_action",
    "select_policies",
    "shot_or",
]

#: A policy's choice: the receivers (S,) and pass points (S, 2).
Choice = tuple[IndexArray, FloatArray]
#: What a policy returns: a :data:`Choice`, or with chips a third array, (S,) the chip speeds
#: (NaN: a flat kick; :func:`best_action`).
Action = Choice | tuple[IndexArray, FloatArray, FloatArray]
#: The receiver index of a choice that is a shot (its point is the aim).
SHOT = -1


@dataclass
class Situation:
    """A chunk of scenes, their kick errors and shared, lazily computed analyses.

    Attributes:
        scenes: The scenes.
        system: The fuzzy system of the fuzzy policies.
        a: (S, 2) ball holders.
        receiver_index: (S, R) receivers' indices into ``scenes.team_xy``.
        receiver_xy: (S, R, 2) receivers.
        opponents: (S, m, 2) opponents.
        errors: (S, K) kick direction errors (radians), the same for every policy.
        rng: Randomness for randomised policies.
        model: The pass model of the fuzzy policies.
        physics: The physics that judges the passes (:meth:`completion` kicks with it).
        planned_with: The physics the planner plans with.
        shots: The fuzzy policies may shoot (:func:`fuzzypass.planner.decide` rates each
            scene's shot; a shot that grades at least as well as the best pass is the choice,
            as :attr:`fuzzypass.Plan.best_action` is). A shot is chosen as receiver ``-1``
            (:data:`SHOT`) with its aim as the point.
        chips: The fuzzy policies may chip (``decide(..., chips=True)``, realistic physics): a
            chip that grades better than the best pass (and the shot) is the choice, its
            receiver and point with its speed as the choice's third array (:func:`best_action`).
        goal_gain: What a goal is worth, m of progress (:func:`fuzzypass.chunks.play` credits it).
    """

    scenes: SceneBatch
    system: PassSystem
    a: FloatArray
    receiver_index: IndexArray
    receiver_xy: FloatArray
    opponents: FloatArray
    errors: FloatArray
    rng: np.random.Generator
    model: PassModel = field(default_factory=lambda: get_model(None))
    physics: Physics = field(default_factory=lambda: get_physics(None))
    planned_with: Physics = field(default_factory=lambda: get_physics(None))
    shots: bool = False
    goal_gain: float = 0.0
    chips: bool = False
    _cache: dict[str, object] = field(default_factory=dict, repr=False)

    @classmethod
    def draw(
        cls,
        scenes: SceneBatch,
        system: PassSystem,
        *,
        kicks: int,
        rng: int | np.random.Generator,
        kick_sigma_deg: float | None = None,
        model: PassModel | str | None = None,
        physics: Physics | str | None = None,
        planned_with: Physics | str | None = None,
        shots: bool = False,
        goal_gain: float = 0.0,
        chips: bool = False,
    ) -> Situation:
        """Set up ``scenes`` with ``kicks`` kick errors each, drawn from ``rng``.

        The kick error is the model's default when ``kick_sigma_deg`` is ``None``.
        ``physics`` judges the passes (the paper's when ``None``); the planner
        plans with ``planned_with`` (``physics`` when ``None``); ``shots`` lets the fuzzy
        policies shoot, a goal worth ``goal_gain`` m; ``chips`` lets them chip.

        Raises:
            ValueError: ``kick_sigma_deg`` is negative or not finite (``-0.0`` is 0).
        """
        m = get_model(model)
        gen = generator(rng)
        n_s = len(scenes)
        idx, _ = scenes.receivers()
        sigma = m.kick_sigma_deg if kick_sigma_deg is None else kick_sigma_deg
        if not (math.isfinite(sigma) and sigma >= 0):
            raise ValueError(f"kick_sigma_deg: must be finite and at least 0, not {sigma!r}")
        sigma = float(sigma) + 0.0  # -0.0 is 0 (numpy would refuse it as a negative scale)
        errors = gen.normal(0.0, math.radians(sigma), size=(n_s, kicks))
        return cls(
            scenes=scenes,
            system=system,
            a=scenes.possessor_xy,
            receiver_index=idx,
            receiver_xy=scenes.receiver_xy(),
            opponents=scenes.opponent_xy,
            errors=errors,
            rng=gen,
            model=m,
            physics=get_physics(physics),
            planned_with=get_physics(physics if planned_with is None else planned_with),
            shots=shots,
            goal_gain=goal_gain,
            chips=chips,
        )

    @property
    def goal(self) -> FloatArray:
        """(2,) the goal attacked."""
        return self.scenes.field.goal

    def decision(self, dynamic: bool = True) -> Decision:
        """The planner's :class:`~fuzzypass.planner.Decision` for every scene (cached).

        It plans with :attr:`planned_with`; for the paper's physics it asks for the planner's
        default, which is the batch's own physics where the batch names one.
        """
        key = f"decision-{dynamic}"
        if key not in self._cache:
            physics = None if self.planned_with.name == "paper" else self.planned_with
            self._cache[key] = decide(
                self.scenes,
                self.system,
                model=self.model,
                dynamic=dynamic,
                physics=physics,
                shots=self.shots,
                chips=self.chips,
            )
        d = self._cache[key]
        assert isinstance(d, Decision)
        return d

    @property
    def teammates(self) -> FloatArray:
        """(S, R, n, 2) the teammates who stand still during a pass to each receiver (cached).

        ``scenes.team_xy`` with NaN rows for the passer and for that receiver: what the judge
        gives :func:`~fuzzypass.simulate.simulate_kicks` as ``teammates``.
        """
        if "teammates" not in self._cache:
            passer = self.scenes.possessor_index
            self._cache["teammates"] = other_teammates(self.scenes.team_xy, passer, self.receiver_index)
        t = self._cache["teammates"]
        assert isinstance(t, np.ndarray)
        return t

    @property
    def shooter_mates(self) -> FloatArray:
        """(S, n, 2) the teammates who stand during a shot: ``scenes.team_xy``, the shooter's row NaN."""
        rows = np.arange(self.scenes.team_xy.shape[1])
        gone = rows == self.scenes.possessor_index[:, None]
        return np.asarray(np.where(gone[..., None], np.nan, self.scenes.team_xy), dtype=float)

    def completion(self) -> FloatArray:
        """(S, R, n_c) share of this situation's kicks that complete (by :attr:`physics`), per candidate.

        Only a legal completion counts (a blocked or illegal pass is not completed). ``-1`` for
        candidates off the field. Cached.
        """
        if "completion" not in self._cache:
            d = self.decision(True)
            out = simulate_kicks(
                self.a[:, None, None, :],
                self.receiver_xy[:, :, None, :],
                d.candidates,
                self.opponents[:, None, None, :, :],
                self.scenes.field,
                self.scenes.speeds,
                self.errors[:, None, None, :],
                physics=self.physics,
                teammates=self.teammates[:, :, None, :, :],
            )
            rate = (out.outcome == COMPLETED).mean(axis=-1)
            self._cache["completion"] = np.where(d.valid, rate, -1.0)
        c = self._cache["completion"]
        assert isinstance(c, np.ndarray)
        return c

    def at_receiver(self, r: IndexArray) -> Choice:
        """A choice of receivers ``r`` (S,) with the pass played to where they stand."""
        return r, self.receiver_xy[np.arange(r.shape[0]), r]


@dataclass(frozen=True)
class Policy:
    """A pass policy as a value.

    Attributes:
        name: Its name in tables and JSON.
        choose: The policy: a :class:`Situation` to the chosen receivers (S,)
            (indices into ``receiver_xy``) and pass points (S, 2).
        simulates_candidates: Whether it needs every candidate pass simulated
            (:meth:`Situation.completion`); an evaluation sizes its chunks by it.
        description: One line for people.
        pure: Whether it draws nothing from :attr:`Situation.rng` (nor from any
            other random source) and keeps nothing between calls, so that its
            choice in a scene depends on that scene and its kicks alone. An
            evaluation may then play it on worker processes or Ray tasks, on
            shares of each chunk (on Ray it must pickle: a module-level
            function pickles by name). A policy that is not pure plays in the
            calling process, chunk by chunk, so that its random draws come
            from the run's one stream whatever the number of jobs. Off by
            default: a new policy runs in one process until it says otherwise.

    Example:
        >>> Policy("stay", lambda sit: sit.at_receiver(np.zeros(len(sit.a), dtype=np.intp))).name
        'stay'
    """

    name: str
    choose: Callable[[Situation], Action]
    simulates_candidates: bool = False
    description: str = ""
    pure: bool = False

    def __call__(self, sit: Situation) -> Action:
        """The choice of this policy in ``sit``."""
        return self.choose(sit)


def shot_or(d: Decision, choice: Choice) -> Choice:
    """``choice``, or the shot (:data:`SHOT` and its aim) where the decision's shot grades at least as well.

    The rule of :attr:`fuzzypass.Plan.best_action`: a rated shot (finite grade) at least as good
    as the best pass is the best action. A decision without shots leaves ``choice`` as it is.

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.world import SceneBatch
        >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 5.5, "y": 0},
        ...   {"id": 2, "x": -3, "y": 2}], "opponents": [{"id": 1, "x": -5, "y": -3}], "possessor": 1}''')
        >>> d = decide(SceneBatch.one(s), shots=True)
        >>> r, point = shot_or(d, (d.best, d.pass_points()[[0], d.best]))
        >>> r.tolist(), point.round(2).tolist()
        ([-1], [[7.5, 0.0]])
    """
    if d.shots is None:
        return choice
    r, point = choice
    best = d.grade[np.arange(r.shape[0]), d.best]
    shoot = np.isfinite(d.shots.grade) & (d.shots.grade >= best)
    return np.where(shoot, SHOT, r).astype(np.intp), np.where(shoot[:, None], d.shots.aim, point)


def best_action(d: Decision, choice: Choice) -> Action:
    """The best action of each scene: ``choice`` (the best pass), the shot or the best chip.

    The rule of :attr:`fuzzypass.Plan.best_action`: the shot where it grades at least as well as
    the best pass (:func:`shot_or`), a chip where it grades better than both (a tie goes to what
    is not a chip; among chips of one grade, the lower receiver id). Without chips in ``d`` this is
    :func:`shot_or`; with them the choice has a third array, the chip speed (NaN: no chip).

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.world import SceneBatch
        >>> s = fuzzypass.Scenario.from_json('''{"team": [{"id": 1, "x": 0, "y": 0},
        ...   {"id": 2, "x": 4, "y": 0}], "opponents": [{"id": 1, "x": 0.6, "y": 0}], "possessor": 1}''')
        >>> d = decide(SceneBatch.one(s), physics="realistic", chips=True, dynamic=False)
        >>> r, point, speed = best_action(d, (d.best, d.pass_points()[[0], d.best]))
        >>> r.tolist(), point.tolist(), speed.round(3).tolist()
        ([0], [[4.0, 0.0]], [5.156])
    """
    r, point = shot_or(d, choice)
    if d.chips is None:
        return r, point
    rows = np.arange(r.shape[0])
    top = d.grade[rows, choice[0]]
    if d.shots is not None:
        top = np.fmax(top, np.where(np.isfinite(d.shots.grade), d.shots.grade, -np.inf))
    g = d.chips.grade
    best = g.max(axis=1, initial=-np.inf)
    tied = (g == best[:, None]) & np.isfinite(g)
    j = np.argmin(np.where(tied, d.receivers, np.iinfo(np.int64).max), axis=1)  # the lower id
    chip = np.isfinite(best) & (best > top)
    r = np.where(chip, j, r).astype(np.intp)
    point = np.where(chip[:, None], d.chips.point[rows, j], point)
    return r, point, np.where(chip, d.chips.kick_speed[rows, j], np.nan)


def fuzzy_dynamic(sit: Situation) -> Action:
    """The planner with the dynamic analysis: its best pass (or its shot or chip, with them)."""
    d = sit.decision(True)
    rows = np.arange(d.best.shape[0])
    return best_action(d, (d.best, d.pass_points()[rows, d.best]))


def fuzzy_static(sit: Situation) -> Action:
    """The planner without receiver motion: its best receiver, at its spot (or its shot or chip, if asked)."""
    d = sit.decision(False)
    return best_action(d, sit.at_receiver(d.best))


def nearest(sit: Situation) -> Choice:
    """The nearest teammate."""
    d = sit.receiver_xy - sit.a[:, None, :]
    return sit.at_receiver(np.argmin(np.hypot(d[..., 0], d[..., 1]), axis=1))


def most_advanced(sit: Situation) -> Choice:
    """The teammate nearest the opponent goal."""
    d = sit.receiver_xy - sit.goal
    return sit.at_receiver(np.argmin(np.hypot(d[..., 0], d[..., 1]), axis=1))


def open_line(sit: Situation) -> Choice:
    """The teammate whose pass line (segment) is farthest from every opponent."""
    a = sit.a[:, None, None, :]
    ab = sit.receiver_xy[:, :, None, :] - a  # (S, R, 1, 2)
    ao = sit.opponents[:, None, :, :] - a  # (S, 1, m, 2)
    l2 = np.maximum((ab * ab).sum(-1), 1e-300)
    t = np.clip((ao * ab).sum(-1) / l2, 0.0, 1.0)  # (S, R, m)
    gap = ao - t[..., None] * ab
    dist = np.hypot(gap[..., 0], gap[..., 1])
    clearance = np.fmin.reduce(dist, axis=2, initial=np.inf)  # (S, R); inf with no opponents
    return sit.at_receiver(np.argmax(clearance, axis=1))


def thunderbots(sit: Situation) -> Choice:
    """UBC Thunderbots' cost_function.cpp (our re-implementation): its best of the candidates.

    :mod:`fuzzypass.peers.thunderbots` rates every valid candidate of the dynamic planner's
    (:meth:`Situation.decision`); the judge kicks the chosen pass with its own kick rule.
    """
    d = sit.decision(True)
    return thunderbots_peer.choose(sit.scenes, d.candidates, d.valid)


def tigers(sit: Situation) -> Choice:
    """TIGERs Mannheim's Sumatra pass raters and phases (our re-implementation): its choice of the candidates.

    :mod:`fuzzypass.peers.tigers` rates every valid candidate of the dynamic planner's
    (:meth:`Situation.decision`); the judge kicks the chosen pass with its own kick rule.
    """
    d = sit.decision(True)
    return tigers_peer.choose(sit.scenes, d.candidates, d.valid)


def random_teammate(sit: Situation) -> Choice:
    """A teammate drawn uniformly."""
    n_s, n_r = sit.receiver_index.shape
    return sit.at_receiver(np.asarray(sit.rng.integers(0, n_r, size=n_s), dtype=np.intp))


def oracle(sit: Situation) -> Choice:
    """Among every candidate point of every receiver, the one that completes most often.

    The completion rate is measured on the same kicks that evaluate every
    policy, so on those kicks no policy choosing among the candidates (all of
    the above do) completes more often: an upper bound.
    """
    comp = sit.completion()
    n_s, _, n_c = comp.shape
    flat = np.argmax(comp.reshape(n_s, -1), axis=1)
    r, j = np.divmod(flat, n_c)
    points = sit.decision(True).candidates[np.arange(n_s), r, j]
    return r, points


def _policy(
    fn: Callable[[Situation], Action], name: str, *, simulates: bool = False, pure: bool = True
) -> Policy:
    return Policy(name, fn, simulates, (fn.__doc__ or "").strip().split("\n")[0], pure)


#: The policies ``fuzzypass evaluate`` compares, by name (read-only).
POLICIES: Mapping[str, Policy] = MappingProxyType(
    {
        p.name: p
        for p in (
            _policy(fuzzy_dynamic, "fuzzy-dynamic"),
            _policy(fuzzy_static, "fuzzy-static"),
            _policy(nearest, "nearest"),
            _policy(most_advanced, "most-advanced"),
            _policy(open_line, "open-line"),
            _policy(thunderbots, "thunderbots"),
            _policy(tigers, "tigers"),
            _policy(random_teammate, "random", pure=False),  # draws from Situation.rng
            _policy(oracle, "oracle", simulates=True),
        )
    }
)


def select_policies(
    policies: Mapping[str, Policy | Callable[[Situation], Action]] | Sequence[str] | None,
) -> dict[str, Policy]:
    """Policies by name: all of :data:`POLICIES` (``None``), some of them by name, or your own.

    A plain function in a mapping becomes a :class:`Policy` that needs no
    candidate simulation and is not pure (it plays in the calling process).

    Raises:
        ValueError: For an unknown name.

    Example:
        >>> list(select_policies(["nearest", "oracle"]))
        ['nearest', 'oracle']
        >>> select_policies(["best"])  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: unknown policy 'best' (choose from fuzzy-dynamic, fuzzy-static, ..., oracle)
    """
    if policies is None:
        return dict(POLICIES)
    if isinstance(policies, Mapping):
        return {name: p if isinstance(p, Policy) else Policy(name, p) for name, p in policies.items()}
    chosen: dict[str, Policy] = {}
    for name in policies:
        if name not in POLICIES:
            raise ValueError(f"unknown policy {name!r} (choose from {', '.join(POLICIES)})")
        chosen[name] = POLICIES[name]
    return chosen

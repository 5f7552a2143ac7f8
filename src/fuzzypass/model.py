"""The pass model: the one door to what a pass is rated on, and every default that goes with it.

A :class:`PassModel` owns the contract between the world, the fuzzy system and everything that shows a
plan: the inputs (names, labels, units, default universes), a feature function for each physics it
supports (the kernels live in :mod:`fuzzypass.geometry` and :mod:`fuzzypass.timing`), which output of a
system is the grade and its range, the candidate pass points of the dynamic analysis, and the default
speeds and kick error. The planner asks a model for everything about a pass: the settings of a plan
(:meth:`PassModel.settings`), the candidates (:meth:`~PassModel.candidates`), their inputs and grades
(:meth:`~PassModel.rate`, :meth:`~PassModel.features_one`, :meth:`~PassModel.grades`), the kick
(:meth:`~PassModel.kick`). The simulator, evaluation, CLI, plots and the page read the same facts, so a
new input is a new model (plus its kernel and its ``.fis``), not an edit across modules
(``docs/layout.md``, "Adding an input to the pass model").

A model is checked when it is built: it names every physics of :data:`~fuzzypass.physics.PHYSICS`, with
a feature function for each one it supports and ``None`` for each one it does not, and every feature
function computes the model's inputs, in order. :data:`PAPER` is the paper's model and the default
everywhere.

Example:
    >>> import fuzzypass
    >>> PAPER.input_names, PAPER.candidate_count()
    (('distance', 'line_danger', 'receiver_danger', 'goal_distance'), 66)
    >>> PAPER.check(fuzzypass.load_system("paper"))
    (0.0, 20.0)
    >>> dataclasses.replace(PAPER, inputs=PAPER.inputs[:3])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    fuzzypass.model.ModelError: model 'paper': the feature function for paper physics computes ...
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.analysis import (
    Candidates,
    PlanSettings,
    candidates,
    compat_refusal,
    input_ranges,
    rate_candidates,
    system_outputs,
    type1_form,
)
from fuzzypass.features import PAPER_GEOMETRY, PAPER_INPUTS, PAPER_TIMES, FeatureFunction, Kernel, PassInput
from fuzzypass.fuzzy import PassSystem, load_system
from fuzzypass.geometry import clip_inputs
from fuzzypass.physics import PHYSICS, Physics, RealisticPhysics, corners_of, resolve_physics
from fuzzypass.timing import kick_of, reaches
from fuzzypass.util import BoolArray, FloatArray
from fuzzypass.world import (
    BALL_RADIUS,
    CUSTOM_MAX_PLAYERS,
    DEFAULT_PRESET,
    FIELD_PRESETS,
    MIN_PLAYERS,
    ROBOT_RADIUS,
    Field,
    Speeds,
)

__all__ = [
    "GRADE_RAMP",
    "KICK_SIGMA_DEG",
    "PAPER",
    "PASS_MODELS",
    "FeatureFunction",
    "Kernel",
    "ModelError",
    "PassInput",
    "PassModel",
    "PlanSettings",
    "get_model",
]

#: Default standard deviation of the kick direction error, degrees (95% within 4).
KICK_SIGMA_DEG = 2.0

#: The grade colours, low to high, spread evenly over the grade range (viridis at 0, .25, .5, .75, 1).
GRADE_RAMP: tuple[tuple[int, int, int], ...] = (
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
)


class ModelError(ValueError):
    """A fuzzy system does not fit a pass model (wrong inputs, no grade output), or a model is ill-formed."""


def _floats(x: ArrayLike) -> FloatArray:
    """``x`` as a float64 array (itself when it already is one: the hot path makes no copies)."""
    if isinstance(x, np.ndarray) and x.dtype == np.float64:
        return x
    return np.asarray(x, dtype=np.float64)


@dataclasses.dataclass(frozen=True)
class PassModel:
    """What a pass is rated on, and the defaults of planning and simulating with it.

    Attributes:
        name: The model's name (``"paper"``).
        description: One sentence for people.
        inputs: The inputs, in the order of the feature functions' last axis and of the
            system's inputs.
        features: For every physics of :data:`~fuzzypass.physics.PHYSICS`, by name, the
            :class:`~fuzzypass.features.FeatureFunction` that computes the inputs under it,
            or ``None`` if the model does not support that physics. Checked when the model
            is built (:class:`ModelError` naming what is wrong).
        grade_output: Which output of the system is the grade.
        grade_label: What the grade is called.
        radii: Default candidate rings of the dynamic analysis.
        angles: Default candidates per ring.
        max_radii: Most rings a request may ask for.
        max_angles: Most angles per ring a request may ask for.
        speeds: Default ball and robot speeds.
        kick_sigma_deg: Default kick direction error (standard deviation, degrees).
        default_system: The system planned with by default: a shipped system's name
            (:data:`fuzzypass.fuzzy.BUILTIN_SYSTEMS`) or a ``.fis`` / ``.fll`` path.
        measured_system: The system a game planned with measured physics uses when none is
            given (``live``, ``replay`` and ``serve`` with ``--physics measured``,
            :class:`fuzzypass.decisions.Decider`): one tuned to plan robustly across the
            league's range; ``None``: ``default_system``.

    Example:
        >>> m = dataclasses.replace(PAPER, radii=2, angles=8)
        >>> m.candidate_count(), m.candidate_count(0, 0)
        (18, 2)
        >>> dataclasses.replace(PAPER, features={"paper": PAPER.features["paper"]})  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        fuzzypass.model.ModelError: model 'paper' says nothing of realistic physics: give a ...
    """

    name: str
    description: str
    inputs: tuple[PassInput, ...]
    features: Mapping[str, FeatureFunction | None]
    grade_output: int = 0
    grade_label: str = "grade"
    radii: int = 4
    angles: int = 16
    max_radii: int = 12
    max_angles: int = 64
    speeds: Speeds = Speeds()  # noqa: RUF009 - frozen, shared safely
    kick_sigma_deg: float = KICK_SIGMA_DEG
    default_system: str = "paper"
    measured_system: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.features, Mapping):
            raise ModelError(
                f"model {self.name!r}: features must map each physics name to a FeatureFunction "
                f"or None, got {self.features!r}"
            )
        features = dict(self.features)
        unknown = [p for p in features if p not in PHYSICS]
        if unknown:
            raise ModelError(
                f"model {self.name!r}: no physics called {unknown[0]!r} (known: {', '.join(PHYSICS)})"
            )
        silent = [p for p in PHYSICS if p not in features]
        if silent:
            raise ModelError(
                f"model {self.name!r} says nothing of {' and '.join(silent)} physics: give a "
                "feature function for each physics it supports and None for each it does not"
            )
        for physics, f in features.items():
            if f is not None and not isinstance(f, FeatureFunction):
                raise ModelError(
                    f"model {self.name!r}: expected a FeatureFunction or None for {physics}, got {f!r}"
                )
            if f is not None and tuple(f.computes) != self.input_names:
                raise ModelError(
                    f"model {self.name!r}: the feature function for {physics} physics computes "
                    f"({', '.join(f.computes)}), not the model's inputs ({', '.join(self.input_names)})"
                )
        if all(f is None for f in features.values()):
            raise ModelError(f"model {self.name!r} supports no physics (every feature function is None)")
        object.__setattr__(self, "features", features)  # a copy: the caller's mapping may change

    def __hash__(self) -> int:
        return hash((self.name, self.inputs))

    @functools.cached_property
    def input_names(self) -> tuple[str, ...]:
        """The input names, in order."""
        return tuple(i.name for i in self.inputs)

    @functools.cached_property
    def n_inputs(self) -> int:
        """Number of inputs."""
        return len(self.inputs)

    @property
    def universes(self) -> FloatArray:
        """(n_inputs, 2) default universes."""
        return np.array([i.universe for i in self.inputs], dtype=np.float64)

    def candidate_count(self, radii: int | None = None, angles: int | None = None) -> int:
        """Candidates per receiver: the receiver's spot, the disk centre and ``radii x angles`` more."""
        r = self.radii if radii is None else radii
        n = self.angles if angles is None else angles
        return 2 + r * n

    def check(self, system: PassSystem) -> tuple[float, float]:
        """Check that a type-1 or type-2 ``system`` can rate this model's passes; return its grade range.

        Raises:
            ModelError: Naming what is wrong.

        Example:
            >>> import fuzzypass
            >>> two = fuzzypass.load_system("paper").with_(inputs=fuzzypass.load_system("paper").inputs[:2])
            >>> PAPER.check(two)  # doctest: +ELLIPSIS
            Traceback (most recent call last):
            ...
            fuzzypass.model.ModelError: a pass system needs 4 inputs ... 'pass' has 2 inputs and 1 outputs
        """
        if system.n_inputs != self.n_inputs or system.n_outputs <= self.grade_output:
            raise ModelError(
                f"a pass system needs {self.n_inputs} inputs ({', '.join(self.input_names)}) and "
                f"{'an output' if self.grade_output == 0 else f'{self.grade_output + 1} outputs'}; "
                f"{system.name!r} has {system.n_inputs} inputs and {system.n_outputs} outputs"
            )
        lo, hi = system.outputs[self.grade_output].range
        return float(lo), float(hi)

    def warnings(self, system: PassSystem) -> list[str]:
        """What looks wrong in a system that :meth:`check` accepts: renamed inputs, sets out of order.

        The planner feeds the model's inputs in order whatever the system calls
        them, so an input named differently is most likely a different quantity.

        Example:
            >>> import fuzzypass
            >>> paper = fuzzypass.load_system("paper")
            >>> PAPER.warnings(paper)
            []
            >>> renamed = (dataclasses.replace(paper.inputs[0], name="speed"), *paper.inputs[1:])
            >>> PAPER.warnings(paper.with_(inputs=renamed))
            ["input 1 is called 'speed', but the model feeds it distance (pass distance |AC| (m))"]
        """
        from fuzzypass.fuzzy.system import octave_warnings, order_warnings

        out = [
            f"input {i + 1} is called {v.name!r}, but the model feeds it {inp.name} ({inp.description})"
            for i, (v, inp) in enumerate(zip(system.inputs, self.inputs, strict=False))
            if v.name.casefold() != inp.name.casefold()
        ]
        upper = type1_form(system)  # a type-2 system's upper sets
        return out + order_warnings(upper) + octave_warnings(upper)

    def feature_function(self, physics: Physics | None) -> FeatureFunction:
        """The feature function under ``physics`` (the paper's when ``None``).

        Raises:
            ModelError: The model does not support that physics.

        Example:
            >>> PAPER.feature_function(None).computes == PAPER.input_names
            True
        """
        name = "paper" if physics is None else physics.name
        f = self.features.get(name)
        if f is None:
            raise ModelError(f"model {self.name!r} has no feature function for {name} physics")
        return f

    def features_many(
        self,
        a: ArrayLike,
        c: ArrayLike,
        o: ArrayLike,
        field: Field,
        speeds: Speeds,
        physics: Physics | None = None,
    ) -> FloatArray:
        """Unclipped inputs of passes in many scenes.

        Args:
            a: (S, 2) passers.
            c: (S, ..., 2) pass points.
            o: (S, m, 2) opponents (NaN rows: absent).
            field: The field of every scene.
            speeds: The speeds of every scene.
            physics: The pass physics (the paper's when ``None``).

        Returns:
            (S, ..., n_inputs) inputs.

        Raises:
            ModelError: A physics the model does not support, or a feature function that
                returns the wrong shape.

        Example:
            >>> a, c, o = np.zeros((1, 2)), np.array([[[3.0, 4.0]]]), np.array([[[1.5, 2.0]]])
            >>> PAPER.features_many(a, c, o, Field(15, 10, 1.8), Speeds())
            array([[[5.        ,        inf, 2.        , 6.02079729]]])
        """
        f = self.feature_function(physics)
        a_, c_, o_ = _floats(a), _floats(c), _floats(o)
        out = f.many(a_, c_, o_, field, speeds, PHYSICS["paper"] if physics is None else physics)
        return self._shaped(out, c_.shape[:-1])

    def features_one(
        self,
        a: ArrayLike,
        c: ArrayLike,
        o: ArrayLike,
        field: Field,
        speeds: Speeds,
        physics: Physics | None = None,
    ) -> FloatArray:
        """Unclipped inputs of passes in one scene: ``a`` (2,), ``c`` (..., 2), ``o`` (m, 2) to (..., n).

        ``physics`` as in :meth:`features_many`.

        Example:
            >>> PAPER.features_one([0, 0], [3, 4], [[1.5, 2.0]], Field(15, 10, 1.8), Speeds())
            array([5.        ,        inf, 2.        , 6.02079729])
        """
        f = self.feature_function(physics)
        ph = PHYSICS["paper"] if physics is None else physics
        a_ = np.asarray(a, dtype=np.float64)
        c_ = np.asarray(c, dtype=np.float64)
        o_ = np.asarray(o, dtype=np.float64)
        if f.one is not None:
            out = f.one(a_, c_, o_, field, speeds, ph)
        else:
            o3 = o_.reshape(1, -1, 2) if o_.size else np.zeros((1, 0, 2))
            out = f.many(a_[None], c_[None], o3, field, speeds, ph)[0]
        return self._shaped(out, c_.shape[:-1])

    def _shaped(self, out: FloatArray, batch: tuple[int, ...]) -> FloatArray:
        arr = _floats(out)
        if arr.shape != (*batch, self.n_inputs):
            raise ModelError(
                f"model {self.name!r}: the feature function returned shape {arr.shape}, "
                f"expected {(*batch, self.n_inputs)}"
            )
        return arr

    def clip(self, system: PassSystem, inputs: ArrayLike) -> FloatArray:
        """Inputs ``(..., n_inputs)`` clipped to the system's universes, as the system sees them.

        Example:
            >>> import fuzzypass
            >>> PAPER.clip(fuzzypass.load_system("paper"), [[20.0, np.inf, 2.0, 3.0]])
            array([[18.,  6.,  2.,  3.]])
        """
        return clip_inputs(inputs, input_ranges(system))

    def grades(
        self, system: PassSystem, inputs: FloatArray, compat: str = "matlab", *, jobs: int | None = None
    ) -> FloatArray:
        """Grades (N,) of unclipped inputs (N, n_inputs): clipped to the system's universes, one batch.

        A type-2 system's grade is its crisp output; ``jobs``: threads of a big batch (same bits).

        Example:
            >>> import fuzzypass
            >>> PAPER.grades(fuzzypass.load_system("paper"), np.array([[11.0, 3, 2, 3]])).round(4)
            array([14.6374])
        """
        clipped = clip_inputs(inputs, input_ranges(system))  # self.clip, one call less on the hot path
        return system_outputs(system, clipped, compat, jobs)[:, self.grade_output]

    def settings(
        self,
        system: PassSystem | None = None,
        *,
        dynamic: bool = True,
        radii: int | None = None,
        angles: int | None = None,
        compat: str = "matlab",
        physics: Physics | str | None = None,
        scene_physics: Physics | None = None,
    ) -> PlanSettings:
        """The settings of a plan with this model: the planner's keyword arguments as one value.

        Args:
            system: The fuzzy system (this model's default when ``None``), checked.
            dynamic: Run the dynamic analysis.
            radii: Candidate rings (the model's default when ``None``).
            angles: Candidates per ring (the model's default when ``None``).
            compat: The engine's conventions.
            physics: The physics or its name; ``None``: ``scene_physics``, else the paper's.
            scene_physics: The scene's own physics (its file's ``"physics"``), if any.

        Raises:
            ModelError: The system does not fit the model (or is type-2 and ``compat`` not matlab).
            ValueError: An unknown physics name.

        Example:
            >>> s = PAPER.settings(dynamic=False, radii=2)
            >>> s.system.name, s.dynamic, s.radii, s.angles, s.physics.name
            ('pass', False, 2, 16, 'paper')
        """
        s = load_system(self.default_system) if system is None else system
        grade_range = self.check(s)
        refused = compat_refusal(s, compat)
        if refused is not None:
            raise ModelError(refused)
        return PlanSettings(
            system=s,
            grade_range=grade_range,
            dynamic=dynamic,
            physics=resolve_physics(physics, scene_physics),
            compat=compat,
            radii=self.radii if radii is None else radii,
            angles=self.angles if angles is None else angles,
        )

    def candidates(
        self, a: FloatArray, b: FloatArray, field: Field, speeds: Speeds, settings: PlanSettings
    ) -> Candidates:
        """The candidate pass points of receivers ``b`` (S, n, 2) of passers ``a`` (S, 2).

        :func:`fuzzypass.analysis.candidates`: the receivers' spots (static analysis), or
        points in each receiver's reach region under the settings' physics (dynamic).
        """
        return candidates(a, b, field, speeds, settings)

    def rate(
        self,
        a: FloatArray,
        o: FloatArray,
        cands: Candidates,
        field: Field,
        speeds: Speeds,
        settings: PlanSettings,
    ) -> tuple[FloatArray, FloatArray]:
        """Inputs and grades of the valid candidates, in one evaluation of the settings' system.

        Args:
            a: (S, 2) passers.
            o: (S, m, 2) opponents (NaN rows: absent).
            cands: The candidates (:meth:`candidates`).
            field: The field of every scene.
            speeds: The speeds of every scene.
            settings: The system, compat and physics.

        Under a :class:`~fuzzypass.physics.PhysicsRange` each candidate is rated at the nominal physics and
        at the range's corners, and keeps the robust grade (the better corner's, never above the nominal
        one: :mod:`fuzzypass.physics.ranges`) and the inputs that gave it, all in one evaluation.

        Returns:
            ``(inputs (S, n, n_c, n_inputs), grades (S, n, n_c))``: unclipped inputs (NaN where
            a candidate is not valid) and grades (``-inf`` where not valid or nothing fired).
        """
        features = functools.partial(
            self.features_many, a, o=o, field=field, speeds=speeds, physics=settings.physics
        )
        grades = functools.partial(self.grades, settings.system, compat=settings.compat)
        corners = [
            functools.partial(self.features_many, a, o=o, field=field, speeds=speeds, physics=corner)
            for corner in corners_of(settings.physics)
        ]
        return rate_candidates(cands, features, grades, corners)

    def kick(
        self, physics: Physics, distance: ArrayLike, speeds: Speeds
    ) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
        """The kick of passes over ``distance``: speed, ball time, receive speed, whether it gets there.

        :func:`fuzzypass.timing.kick_of` (the paper's physics: the constant ball speed of ``speeds``).
        """
        return kick_of(physics, distance, speeds)

    def in_reach(self, a: FloatArray, b: FloatArray, c: FloatArray, speeds: Speeds, physics: Physics) -> bool:
        """Whether the receiver at ``b`` (2,) gets to ``c`` (2,) no later than the ball from ``a`` (2,).

        The paper's physics: ``k |BC| <= |AC|`` (to 1e-12); realistic physics: its times,
        and the ball gets there at all (:func:`fuzzypass.timing.reaches`).

        Example:
            >>> from fuzzypass.physics import PHYSICS
            >>> a, b, c = np.zeros(2), np.array([4.0, 0.0]), np.array([5.0, 0.0])
            >>> [PAPER.in_reach(a, b, c, Speeds(), PHYSICS[p]) for p in ("paper", "realistic")]
            [True, True]
        """
        if isinstance(physics, RealisticPhysics):
            return bool(reaches(a, b, c, physics))
        return bool(speeds.k * float(np.hypot(*(c - b))) <= float(np.hypot(*(c - a))) + 1e-12)

    def with_input(
        self,
        new: PassInput,
        column: Kernel,
        *,
        name: str,
        description: str,
        default_system: str | None = None,
    ) -> PassModel:
        """This model with one more input, last, computed by ``column`` under every physics it supports.

        ``column`` takes a feature kernel's batch arguments (:data:`~fuzzypass.features.Kernel`) and returns
        one value per pass, ``(S, ...)``. A physics this model does not support stays unsupported.
        ``default_system`` (this model's when ``None``) must have the new input too for the model to plan
        without a system given.

        Example:
            >>> def x(a, c, o, field, speeds, physics):
            ...     return c[..., 0]
            >>> five = PAPER.with_input(PassInput("x", "x", "x", "m", (-9.0, 9.0), "C.x (m)"), x,
            ...                         name="x", description="The paper's inputs and C.x.")
            >>> five.input_names[-1], [f.computes[-1] for f in five.features.values()]
            ('x', ['x', 'x'])
        """
        features = {p: None if f is None else f.then(new.name, column) for p, f in self.features.items()}
        return dataclasses.replace(
            self,
            name=name,
            description=description,
            inputs=(*self.inputs, new),
            features=features,
            default_system=self.default_system if default_system is None else default_system,
            measured_system=None,  # a shipped system has none of the new input
        )

    def to_dict(self, grade_range: tuple[float, float] | None = None) -> dict[str, Any]:
        """The JSON of ``GET /api/model``: inputs, grade, candidates, defaults and the field presets.

        Args:
            grade_range: The grade range to report (the default system's when ``None``).
        """
        if grade_range is None:
            grade_range = self.check(load_system(self.default_system))
        return {
            "name": self.name,
            "description": self.description,
            "inputs": [i.to_dict() for i in self.inputs],
            "grade": {
                "label": self.grade_label,
                "output": self.grade_output,
                "range": [float(grade_range[0]), float(grade_range[1])],
                "ramp": [list(c) for c in GRADE_RAMP],
            },
            "candidates": {
                "radii": self.radii,
                "angles": self.angles,
                "count": self.candidate_count(),
                "max_radii": self.max_radii,
                "max_angles": self.max_angles,
            },
            "speeds": self.speeds.to_dict(),
            "kick_sigma_deg": self.kick_sigma_deg,
            "robot_radius": ROBOT_RADIUS,
            "ball_radius": BALL_RADIUS,
            "min_players": MIN_PLAYERS,
            "custom_max_players": CUSTOM_MAX_PLAYERS,
            "default_preset": DEFAULT_PRESET,
            "presets": {
                n: {**p.field.to_dict(), "default_players": p.default_players, "max_players": p.max_players}
                for n, p in FIELD_PRESETS.items()
            },
        }


PAPER = PassModel(
    name="paper",
    description="The paper's four inputs, a constant-speed ball and robots at full speed at once.",
    inputs=PAPER_INPUTS,
    features={"paper": PAPER_GEOMETRY, "realistic": PAPER_TIMES},
    measured_system="tuned-range",
)
"""The paper's pass model: the default of every planner, simulator and page call."""

#: The pass models by name (the CLI's ``--model`` and the server's choice).
PASS_MODELS: dict[str, PassModel] = {PAPER.name: PAPER}


def get_model(model: str | PassModel | None) -> PassModel:
    """A model by name, the model itself, or :data:`PAPER` for ``None``.

    Raises:
        ModelError: For an unknown name.

    Example:
        >>> get_model(None) is PAPER, get_model("paper") is PAPER
        (True, True)
    """
    if model is None:
        return PAPER
    if isinstance(model, PassModel):
        return model
    try:
        return PASS_MODELS[model]
    except KeyError:
        raise ModelError(f"unknown pass model {model!r} (known: {', '.join(PASS_MODELS)})") from None

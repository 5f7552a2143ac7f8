"""The pass model: what a pass is rated on, and every default that goes with it.

A :class:`PassModel` owns the contract between the world, the fuzzy system and
everything that shows a plan: the inputs (names, labels, units, default
universes), the feature function that computes them for one scene or a batch
(the kernels live in :mod:`fuzzypass.geometry`), which output of a system is
the grade and its range, the candidate pass points of the dynamic analysis,
and the default speeds and kick error. The planner, simulator, evaluation,
CLI, plots and the page all read these facts from a model, so a new input is
a new model (plus its kernel and its ``.fis``), not an edit across modules.

:data:`PAPER` is the paper's model and the default everywhere.

Example:
    >>> import fuzzypass
    >>> PAPER.input_names, PAPER.candidate_count()
    (('distance', 'line_danger', 'receiver_danger', 'goal_distance'), 66)
    >>> PAPER.check(fuzzypass.load_system("paper"))
    (0.0, 20.0)
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.fuzzy import FuzzySystem, infer
from fuzzypass.geometry import clip_inputs, goal_distance, pass_inputs, pass_inputs_many
from fuzzypass.parallel import MIN_THREAD_ROWS, evaluate_rows
from fuzzypass.physics import Physics, RealisticPhysics
from fuzzypass.timing import time_dangers_many
from fuzzypass.util import FloatArray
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
    "Features",
    "ModelError",
    "PassInput",
    "PassModel",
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

Features = Callable[[FloatArray, FloatArray, FloatArray, Field, Speeds], FloatArray]
"""A feature function: passers ``a`` (S, 2), pass points ``c`` (S, ..., 2),
opponents ``o`` (S, m, 2) (NaN rows absent), the field and the speeds, to the
unclipped inputs (S, ..., n_inputs)."""

SceneFeatures = Callable[[FloatArray, FloatArray, FloatArray, Field, Speeds], FloatArray]
"""The same for one scene: ``a`` (2,), ``c`` (..., 2), ``o`` (m, 2) to (..., n_inputs)."""

PhysicsFeatures = Callable[[FloatArray, FloatArray, FloatArray, Field, Speeds, RealisticPhysics], FloatArray]
"""A feature function over a batch under realistic physics: :data:`Features` and the physics last."""


class ModelError(ValueError):
    """A fuzzy system does not fit a pass model (wrong inputs, no grade output)."""


@dataclasses.dataclass(frozen=True)
class PassInput:
    """One input of a pass model.

    Attributes:
        name: The name in plans and JSON, e.g. ``"line_danger"``.
        label: Words for people, e.g. ``"line danger"``.
        short: A column header of at most 6 characters, e.g. ``"line"``.
        unit: ``"m"``, ``"s"``, or ``""`` for a ratio.
        universe: Default ``(min, max)`` of the input in a ``.fis``.
        description: One sentence: what the input measures.
    """

    name: str
    label: str
    short: str
    unit: str
    universe: tuple[float, float]
    description: str

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``GET /api/model``."""
        return {
            "name": self.name,
            "label": self.label,
            "short": self.short,
            "unit": self.unit,
            "universe": [float(self.universe[0]), float(self.universe[1])],
            "description": self.description,
        }


def _floats(x: ArrayLike) -> FloatArray:
    """``x`` as a float64 array (itself when it already is one: the hot path makes no copies)."""
    if isinstance(x, np.ndarray) and x.dtype == np.float64:
        return x
    return np.asarray(x, dtype=np.float64)


def _paper_features(a: FloatArray, c: FloatArray, o: FloatArray, field: Field, speeds: Speeds) -> FloatArray:
    return pass_inputs_many(a, c, o, field.goal, speeds.k)


def _paper_realistic_features(
    a: FloatArray, c: FloatArray, o: FloatArray, field: Field, speeds: Speeds, physics: RealisticPhysics
) -> FloatArray:
    ac = c - a.reshape(a.shape[0], *([1] * (c.ndim - 2)), 2)
    out = np.empty((*c.shape[:-1], 4))
    out[..., 0] = np.sqrt(ac[..., 0] * ac[..., 0] + ac[..., 1] * ac[..., 1])
    out[..., 1], out[..., 2] = time_dangers_many(a, c, o, physics, speeds)
    out[..., 3] = goal_distance(c, field.goal)
    return out


def _paper_scene_features(
    a: FloatArray, c: FloatArray, o: FloatArray, field: Field, speeds: Speeds
) -> FloatArray:
    return pass_inputs(a, c, o, field.goal, speeds.k)


@dataclasses.dataclass(frozen=True)
class PassModel:
    """What a pass is rated on, and the defaults of planning and simulating with it.

    Attributes:
        name: The model's name (``"paper"``).
        description: One sentence for people.
        inputs: The inputs, in the order of the feature function's last axis
            and of the system's inputs.
        features: The feature function over a batch of scenes (:data:`Features`).
        scene_features: The same for one scene; derived from ``features`` when
            ``None``. Give it when a one-scene kernel is faster.
        realistic_features: The feature function under
            :class:`~fuzzypass.physics.RealisticPhysics` (:data:`PhysicsFeatures`),
            or ``None`` if the model has none. The paper's physics always uses
            ``features`` (so its answers stay bit for bit); the physics is a
            parameter of :meth:`features_many` and :meth:`features_one`, not a
            second model.
        grade_output: Which output of the system is the grade.
        grade_label: What the grade is called.
        radii: Default candidate rings of the dynamic analysis.
        angles: Default candidates per ring.
        max_radii: Most rings a request may ask for.
        max_angles: Most angles per ring a request may ask for.
        speeds: Default ball and robot speeds.
        kick_sigma_deg: Default kick direction error (standard deviation, degrees).
        default_system: The shipped system planned with by default.

    Example:
        >>> m = dataclasses.replace(PAPER, radii=2, angles=8)
        >>> m.candidate_count(), m.candidate_count(0, 0)
        (18, 2)
    """

    name: str
    description: str
    inputs: tuple[PassInput, ...]
    features: Features
    scene_features: SceneFeatures | None = None
    realistic_features: PhysicsFeatures | None = None
    grade_output: int = 0
    grade_label: str = "grade"
    radii: int = 4
    angles: int = 16
    max_radii: int = 12
    max_angles: int = 64
    speeds: Speeds = Speeds()  # noqa: RUF009 - frozen, shared safely
    kick_sigma_deg: float = KICK_SIGMA_DEG
    default_system: str = "paper"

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

    def check(self, system: FuzzySystem) -> tuple[float, float]:
        """Check that ``system`` can rate passes of this model; return its grade range.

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

    def warnings(self, system: FuzzySystem) -> list[str]:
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
        from fuzzypass.fuzzy.system import order_warnings

        out = [
            f"input {i + 1} is called {v.name!r}, but the model feeds it {inp.name} ({inp.description})"
            for i, (v, inp) in enumerate(zip(system.inputs, self.inputs, strict=False))
            if v.name.casefold() != inp.name.casefold()
        ]
        return out + order_warnings(system)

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
            ModelError: Realistic physics for a model without :attr:`realistic_features`.

        Example:
            >>> a, c, o = np.zeros((1, 2)), np.array([[[3.0, 4.0]]]), np.array([[[1.5, 2.0]]])
            >>> PAPER.features_many(a, c, o, Field(15, 10, 1.8), Speeds())
            array([[[5.        ,        inf, 2.        , 6.02079729]]])
        """
        a_, c_, o_ = _floats(a), _floats(c), _floats(o)
        realistic = self._realistic(physics)
        if realistic is not None:
            assert self.realistic_features is not None
            return self._shaped(self.realistic_features(a_, c_, o_, field, speeds, realistic), c_.shape[:-1])
        return self._shaped(self.features(a_, c_, o_, field, speeds), c_.shape[:-1])

    def _realistic(self, physics: Physics | None) -> RealisticPhysics | None:
        """``physics`` if it is realistic (checking that the model has features for it), else ``None``."""
        if physics is None or physics.name == "paper":
            return None
        if self.realistic_features is None or not isinstance(physics, RealisticPhysics):
            raise ModelError(f"model {self.name!r} has no feature function for {physics.name} physics")
        return physics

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
        a_ = np.asarray(a, dtype=np.float64)
        c_ = np.asarray(c, dtype=np.float64)
        o_ = np.asarray(o, dtype=np.float64)
        if self._realistic(physics) is not None:
            o3 = o_.reshape(1, -1, 2) if o_.size else np.zeros((1, 0, 2))
            many: FloatArray = self.features_many(a_[None], c_[None], o3, field, speeds, physics)[0]
            return many
        if self.scene_features is not None:
            out = self.scene_features(a_, c_, o_, field, speeds)
        else:
            o3 = o_.reshape(1, -1, 2) if o_.size else np.zeros((1, 0, 2))
            out = self.features(a_[None], c_[None], o3, field, speeds)[0]
        return self._shaped(out, c_.shape[:-1])

    def _shaped(self, out: FloatArray, batch: tuple[int, ...]) -> FloatArray:
        arr = _floats(out)
        if arr.shape != (*batch, self.n_inputs):
            raise ModelError(
                f"model {self.name!r}: the feature function returned shape {arr.shape}, "
                f"expected {(*batch, self.n_inputs)}"
            )
        return arr

    def grades(
        self, system: FuzzySystem, inputs: FloatArray, compat: str = "matlab", *, jobs: int | None = None
    ) -> FloatArray:
        """Grades (N,) of unclipped inputs (N, n_inputs): clipped to the system's universes, one batch.

        ``jobs``: threads of a big batch (:func:`fuzzypass.parallel.evaluate_rows`; same bits).

        Example:
            >>> import fuzzypass
            >>> PAPER.grades(fuzzypass.load_system("paper"), np.array([[11.0, 3, 2, 3]])).round(4)
            array([14.6374])
        """
        ranges = np.array([v.range for v in system.inputs], dtype=float)
        clipped = clip_inputs(inputs, ranges)
        if clipped.shape[0] >= MIN_THREAD_ROWS and jobs != 1:  # a big batch: on threads (same bits)
            big: FloatArray = evaluate_rows(system, clipped, compat=compat, jobs=jobs)[:, self.grade_output]
            return big
        grades: FloatArray = infer(system, clipped, compat=compat).outputs[:, self.grade_output]
        return grades

    def to_dict(self, grade_range: tuple[float, float] | None = None) -> dict[str, Any]:
        """The JSON of ``GET /api/model``: inputs, grade, candidates, defaults and the field presets.

        Args:
            grade_range: The grade range to report (the default system's when ``None``).
        """
        if grade_range is None:
            from fuzzypass.fuzzy import load_system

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
    inputs=(
        PassInput("distance", "distance", "dist", "m", (0.0, 18.0), "pass distance |AC| (m)"),
        PassInput(
            "line_danger",
            "line danger",
            "line",
            "",
            (0.0, 6.0),
            "danger of an opponent on the pass line: the largest AM/h, scaled by 3/k",
        ),
        PassInput(
            "receiver_danger",
            "receiver danger",
            "recv",
            "",
            (0.0, 6.0),
            "danger of an opponent near the pass point: the largest |AC|/|CO|, scaled by 3/k",
        ),
        PassInput(
            "goal_distance",
            "goal distance",
            "goal",
            "m",
            (0.0, 18.0),
            "distance from the pass point to the goal centre (m)",
        ),
    ),
    features=_paper_features,
    scene_features=_paper_scene_features,
    realistic_features=_paper_realistic_features,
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

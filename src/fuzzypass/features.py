"""What a pass is rated on: the inputs, and the feature functions that compute them under each physics.

A :class:`PassInput` says what one input is called and how it is shown; a
:class:`FeatureFunction` computes a model's inputs, in order, under one pass
physics, and names the inputs it computes, so that a model can check, when it
is built, that every feature function it has computes its inputs
(:class:`~fuzzypass.model.PassModel`). A kernel takes the passers, the pass
points, the opponents, the field, the speeds and the physics (:data:`Kernel`).

The paper's inputs (:data:`PAPER_INPUTS`) have two feature functions: under the
paper's physics the geometric ratios of :mod:`fuzzypass.geometry`
(:data:`PAPER_GEOMETRY`), under realistic physics the same ratios as times
(:data:`PAPER_TIMES`, :func:`fuzzypass.timing.time_dangers_many`).

Example:
    >>> from fuzzypass.physics import PHYSICS
    >>> from fuzzypass.world import Field, Speeds
    >>> a, c, o = np.zeros((1, 2)), np.array([[[4.0, 0.0]]]), np.array([[[2.0, 0.5]]])
    >>> args = (a, c, o, Field(15, 10, 1.8), Speeds())
    >>> PAPER_GEOMETRY.many(*args, PHYSICS["paper"]).round(3).tolist()
    [[[4.0, 4.0, 1.94, 3.5]]]
    >>> PAPER_TIMES.many(*args, PHYSICS["realistic"]).round(3).tolist()
    [[[4.0, 2.247, 2.561, 3.5]]]
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

from fuzzypass.geometry import goal_distance, pass_inputs, pass_inputs_many
from fuzzypass.physics import Physics
from fuzzypass.timing import time_dangers_many
from fuzzypass.util import FloatArray
from fuzzypass.world import Field, Speeds

__all__ = [
    "PAPER_GEOMETRY",
    "PAPER_INPUTS",
    "PAPER_TIMES",
    "FeatureFunction",
    "Kernel",
    "PassInput",
    "WithColumn",
    "require_paper_inputs",
]

Kernel = Callable[[FloatArray, FloatArray, FloatArray, Field, Speeds, Physics], FloatArray]
"""A feature kernel: passers ``a`` (S, 2), pass points ``c`` (S, ..., 2), opponents ``o``
(S, m, 2) (NaN rows absent), the field, the speeds and the physics, to the unclipped
inputs (S, ..., n_inputs); for one scene (a one-scene kernel) ``a`` (2,), ``c`` (..., 2),
``o`` (m, 2) to (..., n_inputs)."""


@dataclasses.dataclass(frozen=True)
class PassInput:
    """One input of a pass model.

    Attributes:
        name: The name in plans and JSON, e.g. ``"line_danger"``.
        label: Words for people, e.g. ``"line danger"``.
        short: A column header of at most 6 characters, e.g. ``"line"``.
        unit: ``"m"``, ``"s"``, ``"deg"``, or ``""`` for a ratio.
        universe: Default ``(min, max)`` of the input in a ``.fis``.
        description: One sentence: what the input measures.

    Example:
        >>> PAPER_INPUTS[0].to_dict()["universe"]
        [0.0, 18.0]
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


@dataclasses.dataclass(frozen=True)
class WithColumn:
    """A kernel followed by one more column: ``first``'s inputs, then ``column``'s values.

    A value rather than a closure, so that a model built with it can be sent to
    worker processes (they get it by pickling) when its kernels are module-level functions.

    Attributes:
        first: The kernel of the inputs before (``(S, ..., n)``).
        column: A kernel of one value per pass (``(S, ...)``).
    """

    first: Kernel
    column: Kernel

    def __call__(
        self, a: FloatArray, c: FloatArray, o: FloatArray, field: Field, speeds: Speeds, physics: Physics
    ) -> FloatArray:
        """The ``n + 1`` inputs, shape ``(S, ..., n + 1)``."""
        before = self.first(a, c, o, field, speeds, physics)
        extra = np.asarray(self.column(a, c, o, field, speeds, physics), dtype=np.float64)
        return np.concatenate([before, extra[..., None]], axis=-1)


@dataclasses.dataclass(frozen=True)
class FeatureFunction:
    """A pass model's feature function under one physics: the inputs it computes and its kernels.

    Attributes:
        computes: The names of the inputs it computes, in the order of its last axis (a
            model checks that they are its own inputs).
        many: The kernel over a batch of scenes (:data:`Kernel`).
        one: The same for one scene, when a one-scene kernel is faster; ``None``: ``many``
            on a batch of one.

    Example:
        >>> five = PAPER_GEOMETRY.then("x", lambda a, c, o, field, speeds, physics: c[..., 0])
        >>> five.computes[-2:], five.one is None
        (('goal_distance', 'x'), True)
    """

    computes: tuple[str, ...]
    many: Kernel
    one: Kernel | None = None

    def then(self, name: str, column: Kernel) -> FeatureFunction:
        """This function and one more input ``name`` after its own, computed by ``column``.

        ``column`` takes the batch arguments of :data:`Kernel` and returns one value per
        pass, ``(S, ...)``; the new function has no one-scene kernel (its batch kernel runs
        on a batch of one).
        """
        return FeatureFunction((*self.computes, name), WithColumn(self.many, column))


def geometric_inputs(
    a: FloatArray, c: FloatArray, o: FloatArray, field: Field, speeds: Speeds, physics: Physics
) -> FloatArray:
    """The paper's four inputs of a batch under its own physics (:func:`~.geometry.pass_inputs_many`)."""
    del physics  # constant speeds: the ratios are geometric
    return pass_inputs_many(a, c, o, field.goal, speeds.k)


def geometric_inputs_one(
    a: FloatArray, c: FloatArray, o: FloatArray, field: Field, speeds: Speeds, physics: Physics
) -> FloatArray:
    """:func:`geometric_inputs` of one scene (:func:`fuzzypass.geometry.pass_inputs`, in chunks)."""
    del physics
    return pass_inputs(a, c, o, field.goal, speeds.k)


def time_inputs(
    a: FloatArray, c: FloatArray, o: FloatArray, field: Field, speeds: Speeds, physics: Physics
) -> FloatArray:
    """The paper's four inputs with the dangers as times under ``physics`` (distances stay geometric)."""
    ac = c - a.reshape(a.shape[0], *([1] * (c.ndim - 2)), 2)
    out = np.empty((*c.shape[:-1], 4))
    out[..., 0] = np.sqrt(ac[..., 0] * ac[..., 0] + ac[..., 1] * ac[..., 1])
    out[..., 1], out[..., 2] = time_dangers_many(a, c, o, physics, speeds)
    out[..., 3] = goal_distance(c, field.goal)
    return out


PAPER_INPUTS: tuple[PassInput, ...] = (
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
)
"""The paper's four inputs, in the order of its ``.fis`` files."""

_PAPER_NAMES = tuple(i.name for i in PAPER_INPUTS)

PAPER_GEOMETRY = FeatureFunction(_PAPER_NAMES, geometric_inputs, geometric_inputs_one)
"""The paper's inputs under its own physics: distances and geometric danger ratios."""

PAPER_TIMES = FeatureFunction(_PAPER_NAMES, time_inputs)
"""The paper's inputs under realistic physics: the dangers as ``3 * t_ball / t_opponent``."""


def require_paper_inputs(model_name: str, input_names: tuple[str, ...], what: str) -> None:
    """Refuse a model whose inputs are not the paper's four, for ``what`` (shots, chips) defined on them.

    Args:
        model_name: The model's name.
        input_names: Its inputs' names, in order.
        what: What is rated on the paper's inputs (``"shots"``, ``"chips"``), for the message.

    Raises:
        ValueError: Naming ``what``, the model and its inputs.

    Example:
        >>> require_paper_inputs("paper", tuple(i.name for i in PAPER_INPUTS), "shots")
        >>> require_paper_inputs("x", ("distance",), "chips")  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: chips: model 'x' has inputs distance; chips are rated on distance, line_danger, ...
    """
    names = tuple(i.name for i in PAPER_INPUTS)
    if input_names != names:
        raise ValueError(
            f"{what}: model {model_name!r} has inputs {', '.join(input_names)}; "
            f"{what} are rated on {', '.join(names)}"
        )

"""What the page shows of an interval type-2 system: lower curves, one pass's intervals, costs, shipped ones.

The page holds either kind of system (:data:`AnySystem`). For a
:class:`~fuzzypass.fuzzy.type2.Type2System` it draws each set's footprint of
uncertainty (the region between its upper and lower membership functions,
:func:`lower_curve`), and its Rule Viewer shows one pass's intervals
(:func:`explain_type2`): the lower and upper degree of every set, each rule's
firing interval, the lower and upper aggregated curves and the type-reduced
``[y_l, y_r]`` beside the crisp output, all from one evaluation of the row
(:func:`~fuzzypass.fuzzy.type2.input_degrees`,
:func:`~fuzzypass.fuzzy.type2.firing_interval`,
:func:`~fuzzypass.fuzzy.type2.evaluate_interval`).

Example:
    >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
    >>> e = explain_type2(loads(EXAMPLE), [29.0])
    >>> e.firing_lower.tolist(), e.firing_upper.tolist()
    ([0.375, 0.0], [0.5, 0.0])
    >>> bool(e.y_l[0] <= e.outputs[0] <= e.y_r[0])
    True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeAlias, TypeGuard

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.fuzzy import (
    PASS_SYSTEMS,
    FuzzySystem,
    PassSystem,
    Term,
    Variable,
    load_pass_system,
    output_samples,
)
from fuzzypass.fuzzy.norms import binary_norm, reduce_norm
from fuzzypass.fuzzy.type2 import (
    LowerMF,
    Type2System,
    clause_intervals,
    evaluate_interval,
    fast_plan,
    firing_interval,
    input_degrees,
    output_curves,
    set_curves,
)
from fuzzypass.util import BoolArray, FloatArray

__all__ = [
    "FAST_COST_FACTOR",
    "GENERAL_COST_FACTOR",
    "AnySystem",
    "Type2Explanation",
    "builtin_system",
    "cost_system",
    "explain_type2",
    "is_type2",
    "lower_curve",
    "upper_of",
]

#: A system the page plans with: type-1 or interval type-2 (:data:`fuzzypass.fuzzy.PassSystem`).
AnySystem: TypeAlias = PassSystem

#: A type-2 row's cost over its upper system's, through the fast form (docs/type2.md: 3.0-4.5x).
FAST_COST_FACTOR = 5
#: The same on the general path (docs/type2.md: about 40-50x).
GENERAL_COST_FACTOR = 60


def is_type2(system: object) -> TypeGuard[Type2System]:
    """Whether ``system`` is an interval type-2 system.

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> is_type2(load_system("paper"))
        False
    """
    return isinstance(system, Type2System)


def upper_of(system: AnySystem) -> FuzzySystem:
    """The type-1 system of a system's variables and rules (a type-2 system's upper one; else itself).

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> upper_of(load_system("paper")).name
        'pass'
    """
    return system.upper if isinstance(system, Type2System) else system


def cost_system(system: AnySystem) -> tuple[FuzzySystem, int]:
    """The type-1 system whose cost :mod:`fuzzypass.budget` estimates, and what to multiply it by.

    A type-2 system costs its upper system's units times :data:`FAST_COST_FACTOR` where it has
    the fast form (:func:`~fuzzypass.fuzzy.type2.fast_plan`), else :data:`GENERAL_COST_FACTOR`.

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> from fuzzypass.fuzzy.type2_fis import EXAMPLE, loads
        >>> cost_system(load_system("paper"))[1], cost_system(loads(EXAMPLE))[1]
        (1, 5)
    """
    if not isinstance(system, Type2System):
        return system, 1
    return system.upper, FAST_COST_FACTOR if fast_plan(system) is not None else GENERAL_COST_FACTOR


def lower_curve(term: Term, lower: LowerMF, x: FloatArray) -> FloatArray:
    """A set's lower membership degrees on ``x`` (P,), never above its upper ones.

    Example:
        >>> t = Term("lw", "trimf", (0.0, 58.0, 78.0))
        >>> lower_curve(t, LowerMF(0.8, (0.2, 0.2)), np.array([11.6, 58.0])).round(12).tolist()
        [0.0, 0.8]
    """
    lower_degrees: FloatArray = set_curves(Variable("", (0.0, 0.0), (term,)), (lower,), x)[0][0]
    return lower_degrees


def builtin_system(name: str) -> AnySystem:
    """A shipped system by name (:data:`~fuzzypass.fuzzy.PASS_SYSTEMS`), type-1 or type-2, read once.

    Raises:
        ValueError: ``name`` is not a shipped system.
        OSError: Its file is not installed.
        FisFormatError: Its file is broken.

    Example:
        >>> from fuzzypass.fuzzy import load_system
        >>> builtin_system("paper") is load_system("paper"), is_type2(builtin_system("paper-type2"))
        (True, True)
    """
    if name not in PASS_SYSTEMS:
        raise ValueError(f"unknown built-in system {name!r} (expected one of {', '.join(PASS_SYSTEMS)})")
    return load_pass_system(name)


@dataclass(frozen=True)
class Type2Explanation:
    """What the Rule Viewer draws for one input row of a type-2 system.

    Attributes:
        inputs: (n_inputs,) the row.
        degrees_lower: Per input, (n_terms,) lower degree of every set.
        degrees_upper: Per input, (n_terms,) upper degree of every set.
        antecedents_lower: (R, n_inputs) lower degree of each rule's clause (NaN = don't care).
        antecedents_upper: (R, n_inputs) upper degree of each rule's clause (NaN = don't care).
        firing_lower: (R,) each rule's firing interval's lower end (weights applied).
        firing_upper: (R,) its upper end.
        samples: Per output, (P,) output samples (Mamdani; empty for Sugeno).
        aggregated_lower: Per output, (P,) the lower aggregated curve.
        aggregated_upper: Per output, (P,) the upper aggregated curve.
        outputs: (n_outputs,) crisp outputs, ``(y_l + y_r) / 2``.
        y_l: (n_outputs,) the type-reduced intervals' left ends.
        y_r: (n_outputs,) their right ends.
        nothing_fired: (n_outputs,) no rule fired (the output is its range's middle).
    """

    inputs: FloatArray
    degrees_lower: tuple[FloatArray, ...]
    degrees_upper: tuple[FloatArray, ...]
    antecedents_lower: FloatArray
    antecedents_upper: FloatArray
    firing_lower: FloatArray
    firing_upper: FloatArray
    samples: tuple[FloatArray, ...]
    aggregated_lower: tuple[FloatArray, ...]
    aggregated_upper: tuple[FloatArray, ...]
    outputs: FloatArray
    y_l: FloatArray
    y_r: FloatArray
    nothing_fired: BoolArray


def _aggregated(
    system: Type2System, j: int, f_lo: FloatArray, f_up: FloatArray, points: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Output ``j``'s samples (P,), lower and upper aggregated curves (P,) of one row's firing (R,)."""
    s = system.upper
    v = s.outputs[j]
    y = output_samples(v.range[0], v.range[1], points, "matlab")
    cons = np.array([r.consequent[j] for r in s.rules], dtype=np.intp)
    active = np.flatnonzero(cons != 0)
    if active.size == 0:
        return y, np.zeros_like(y), np.zeros_like(y)
    c_lo, c_up = output_curves(system, j, y)
    idx = np.abs(cons[active]) - 1
    neg = (cons[active] < 0)[:, None]
    curve_lo = np.where(neg, 1.0 - c_up[idx], c_lo[idx])  # (A, P)
    curve_up = np.where(neg, 1.0 - c_lo[idx], c_up[idx])
    agg_lo = reduce_norm(s.agg_method, binary_norm(s.imp_method, f_lo[active, None], curve_lo), axis=0)
    agg_up = reduce_norm(s.agg_method, binary_norm(s.imp_method, f_up[active, None], curve_up), axis=0)
    return y, np.minimum(agg_lo, agg_up), agg_up


def explain_type2(system: Type2System, row: ArrayLike, *, points: int = 101) -> Type2Explanation:
    """Lower and upper degrees, firing intervals, aggregated curves and the type-reduced interval of one row.

    Args:
        system: A valid type-2 system.
        row: (n_inputs,) one input row.
        points: Samples of a Mamdani output's range (as :func:`~fuzzypass.fuzzy.type2.evaluate_interval`).

    Returns:
        The :class:`Type2Explanation`; its ``outputs``, ``y_l`` and ``y_r`` are
        :func:`~fuzzypass.fuzzy.type2.evaluate_interval`'s on the row.
    """
    x = np.asarray(row, dtype=np.float64).reshape(1, -1)
    degrees = input_degrees(system, x)
    f_lo, f_up = (f[:, 0] for f in firing_interval(system, x))
    res = evaluate_interval(system, x, points=points)
    a_lo, a_up = (a[:, :, 0] for a in clause_intervals(system, degrees, fill=np.nan))
    samples, agg_lo, agg_up, nothing = [], [], [], []
    for j in range(system.n_outputs):  # a loop over outputs
        cons = np.array([r.consequent[j] != 0 for r in system.rules], dtype=bool)
        nothing.append(not bool((f_up[cons] > 0).any()))
        if system.type == "mamdani":
            y, lo, up = _aggregated(system, j, f_lo, f_up, points)
        else:
            y = lo = up = np.zeros(0)
        samples.append(y)
        agg_lo.append(lo)
        agg_up.append(up)
    return Type2Explanation(
        inputs=x[0].copy(),
        degrees_lower=tuple(lo[:, 0] for lo, _ in degrees),
        degrees_upper=tuple(up[:, 0] for _, up in degrees),
        antecedents_lower=a_lo,
        antecedents_upper=a_up,
        firing_lower=f_lo,
        firing_upper=f_up,
        samples=tuple(samples),
        aggregated_lower=tuple(agg_lo),
        aggregated_upper=tuple(agg_up),
        outputs=res.y[0],
        y_l=res.y_l[0],
        y_r=res.y_r[0],
        nothing_fired=np.array(nothing, dtype=bool),
    )

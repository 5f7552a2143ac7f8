"""Evaluating batches of input rows: :func:`infer` and :func:`evaluate`, in chunks of bounded memory.

Rows go through the system's compiled form (:func:`~fuzzypass.fuzzy.compiler.compiled`)
a chunk at a time, with no Python loop over rows or output samples: through
the fast form (:mod:`fuzzypass.fuzzy.kernels`) where the system has one, big
batches sorted by the window of samples their curves can be positive in, else
through the general path (:func:`infer_chunk`). Both give the same bits.

Example:
    >>> import fuzzypass
    >>> r = infer(fuzzypass.load_system("paper"), [[11, 3, 2, 3], [30, 3, 2, 3]])
    >>> r.outputs.round(4).tolist(), r.nothing_fired.tolist()
    ([[14.6374], [10.0]], [[False], [True]])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.fuzzy.compat import Compat
from fuzzypass.fuzzy.compiled_form import Compiled
from fuzzypass.fuzzy.compiler import compiled
from fuzzypass.fuzzy.defuzz import defuzz
from fuzzypass.fuzzy.general import aggregate_mamdani, firing, memberships
from fuzzypass.fuzzy.kernels import (
    CHUNK,
    FastPlan,
    aggregate,
    centroid,
    centroid_window,
    sort_order,
    strengths,
    window,
)
from fuzzypass.fuzzy.sugeno import sugeno
from fuzzypass.fuzzy.system import FuzzySystem
from fuzzypass.util import BoolArray, FloatArray

__all__ = [
    "CHUNK_ELEMENTS",
    "SORT_BLOCK",
    "SORT_MIN",
    "Inference",
    "as_rows",
    "evaluate",
    "infer",
    "infer_chunk",
]

#: Elements of the largest temporary array of one chunk on the general path (2 MB of
#: floats: measured fastest on large batches, 1.1 us/row against 3.1 us/row at 32 MB).
CHUNK_ELEMENTS = 1 << 18


@dataclass(frozen=True)
class Inference:
    """Result of :func:`infer`.

    Attributes:
        outputs: (N, n_outputs) crisp outputs.
        nothing_fired: (N, n_outputs) True where no rule contributed to the
            output (the aggregated set is empty, or the Sugeno weights sum to 0).
    """

    outputs: FloatArray
    nothing_fired: BoolArray


def as_rows(system: FuzzySystem, x: ArrayLike) -> FloatArray:
    """The input rows (N, n_inputs) of ``x``: a 1-D array is one row, or one column for one input.

    Raises:
        ValueError: ``x`` has another shape.

    Example:
        >>> import fuzzypass
        >>> as_rows(fuzzypass.load_system("paper"), [11, 3, 2, 3]).shape
        (1, 4)
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :] if system.n_inputs > 1 or arr.size == 0 else arr[:, None]
    if arr.ndim != 2 or arr.shape[1] != system.n_inputs:
        raise ValueError(
            f"inputs must have shape (N, {system.n_inputs}) for system {system.name!r}, got {np.shape(x)}"
        )
    return arr


def infer_chunk(cp: Compiled, x: FloatArray) -> tuple[FloatArray, BoolArray]:
    """Outputs and nothing-fired mask, both (n, n_outputs), of rows ``x`` (n, n_inputs) by the general path.

    Every system can go this way; the fast form gives the same bits
    (``tests/test_engine_compiled.py`` compares the two).

    Example:
        >>> import fuzzypass
        >>> from fuzzypass.fuzzy.compiler import compiled
        >>> cp = compiled(fuzzypass.load_system("paper"), "matlab", None)
        >>> y, none = infer_chunk(cp, np.array([[11.0, 3.0, 2.0, 3.0]]))
        >>> round(float(y[0, 0]), 4), bool(none[0, 0])
        (14.6374, False)
    """
    # Degenerate user parameters may overflow or divide by zero; the results
    # (inf, NaN) are handled explicitly, so floating-point warnings are noise.
    with np.errstate(all="ignore"):
        return _infer_chunk_raw(cp, x)


def _infer_chunk_raw(cp: Compiled, x: FloatArray) -> tuple[FloatArray, BoolArray]:
    system = cp.system
    m = memberships(cp, x)
    _, w = firing(cp, m)
    n = x.shape[0]
    y_out = np.empty((n, system.n_outputs))
    none = np.empty((n, system.n_outputs), dtype=bool)
    for o, var in enumerate(system.outputs):
        c = cp.compat
        if system.type == "mamdani":
            out = cp.mamdani[o]
            agg = aggregate_mamdani(cp, out, w)
            value = defuzz(cp, out.y, agg)
            empty = ~(agg.sum(axis=1) > 0.0)
            active = out.active
        else:
            s_out = cp.sugeno[o]
            value, total = sugeno(cp, s_out, x, w.T)
            empty = ~(np.abs(total) > 0.0)
            active = s_out.active
            if c.nothing_fired == "nan" and c.tolerance == 0.0:
                # Octave's evalfis stops with an error ("out of bound; value 1 out of bound
                # 0") when no Sugeno rule is left (all heights 0): we give NaN there.
                value = np.where(empty, np.nan, value)
        if c.nothing_fired == "midrange":
            value = np.where(empty, (var.range[0] + var.range[1]) / 2.0, value)
        elif c.tolerance > 0.0:
            # fuzzylite: an output no rule triggered is NaN whatever the defuzzifier. If a rule
            # triggered with degree 0 (NOT of w = 1), the defuzzifier sees the all-zero set:
            # centroid, bisector and wtaver give NaN (0 / 0), wtsum 0, mom the middle of the
            # range, som / lom its first / last sample (all established with its CLI).
            fired = ((w >= c.tolerance) & active[:, None]).any(axis=0)
            value = np.where(fired, value, np.nan)
            empty |= ~fired
        y_out[:, o] = value
        none[:, o] = empty
    bad = np.isnan(x).any(axis=1)
    if bad.any():
        y_out[bad] = np.nan
        none[bad] = False
    return y_out, none


def _infer_chunk_fast(
    cp: Compiled, plan: FastPlan, x: FloatArray, windowed: bool = False
) -> tuple[FloatArray, BoolArray]:
    """:func:`infer_chunk` through the fast form: the same bits (``fuzzypass.fuzzy.kernels``).

    ``windowed`` (sortable plans): aggregate only over the samples where some row's curve
    is not 0, which pays when the rows were sorted by their windows (:func:`_infer_sorted`).
    """
    system = cp.system
    c = cp.compat
    n = x.shape[0]
    # The sums over samples add whole rows in order only with at least 2 columns.
    xt = np.ascontiguousarray(x.T) if n >= 2 else np.repeat(x.T, 2, axis=1)
    values: list[FloatArray] = []
    empties: list[BoolArray] = []
    with np.errstate(all="ignore"):
        m = strengths(plan, xt)
        for o, out in enumerate(plan.outputs):
            if windowed:
                value, total, wg = centroid_window(plan, out, m, *window(plan, out, m))
                empty = total > 0.0
            elif plan.centroid:
                agg, wg = aggregate(plan, out, m)
                value, total = centroid(out, agg)
                empty = total > 0.0
            else:
                agg, wg = aggregate(plan, out, m)
                value = defuzz(cp, cp.mamdani[o].y, agg.T)
                empty = agg.T.sum(axis=1) > 0.0
            np.logical_not(empty, out=empty)
            if c.nothing_fired == "midrange":
                lo, hi = system.outputs[o].range
                np.copyto(value, (lo + hi) / 2.0, where=empty)
            elif wg is not None:
                fired = (wg > 0.0).any(axis=0)  # strengths under the threshold are 0 already
                np.copyto(value, np.nan, where=~fired)
                empty |= ~fired
            values.append(value)
            empties.append(empty)
        some_nan = np.isnan(np.add.reduce(xt, axis=None))  # a NaN somewhere, or inf - inf
    y_out = values[0][:, None] if len(values) == 1 else np.stack(values, axis=1)
    none = empties[0][:, None] if len(empties) == 1 else np.stack(empties, axis=1)
    if some_nan:
        bad = np.isnan(xt).any(axis=0)
        y_out[bad] = np.nan
        none[bad] = False
    return y_out[:n], none[:n]


#: Batches from this size on are sorted (in blocks of :data:`SORT_BLOCK` rows) so that each chunk
#: of ``_SORT_CHUNK`` rows has its aggregated curves in a narrow window of samples (measured:
#: sorting pays from about 2000 rows of the paper system on).
SORT_MIN = 2048
_SORT_CHUNK = CHUNK
#: Rows sorted together (the sort's memory is bounded by a block).
SORT_BLOCK = 1 << 16


def _infer_sorted(cp: Compiled, plan: FastPlan, x: FloatArray) -> tuple[FloatArray, BoolArray] | None:
    """A big batch through the fast form with rows grouped by window; ``None``: not possible here.

    Sorting only groups rows: each chunk aggregates over the samples where one of its rows
    has a non-zero curve, and the others would add zeros, so every row gets the bits it gets
    alone.
    """
    n = x.shape[0]
    y = np.empty((n, 1))
    none = np.empty((n, 1), dtype=bool)
    for b0 in range(0, n, SORT_BLOCK):
        block = x[b0 : b0 + SORT_BLOCK]
        order = sort_order(plan, np.ascontiguousarray(block.T))
        if order is None:
            return None
        sorted_rows = block[order]
        nb = block.shape[0]
        chunk = -(-nb // -(-nb // _SORT_CHUNK))
        for s in range(0, nb, chunk):
            sel = order[s : s + chunk] + b0
            y[sel], none[sel] = _infer_chunk_fast(cp, plan, sorted_rows[s : s + chunk], windowed=True)
    return y, none


def infer(
    system: FuzzySystem,
    x: ArrayLike,
    *,
    compat: str | Compat = "matlab",
    points: int | None = None,
) -> Inference:
    """Evaluate a batch and report where no rule fired.

    Args:
        system: The fuzzy system.
        x: (N, n_inputs) input rows (a 1-D array is one row, or one column
            for a single-input system). Values outside the input ranges are
            evaluated as given, as every tool does. A row with a NaN gives NaN.
        compat: ``"matlab"`` (default), ``"octave"`` or ``"fuzzylite"``.
        points: Output samples (Mamdani); the mode's default when ``None``.

    Returns:
        The outputs and the nothing-fired mask, both (N, n_outputs).

    Example:
        >>> import numpy as np
        >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
        >>> v = Variable("v", (0.0, 1.0), (Term("a", "trimf", (0.0, 0.0, 0.5)),))
        >>> s = FuzzySystem("s", "mamdani", (v,), (v,), (Rule((1,), (1,)),))
        >>> r = infer(s, np.array([[0.0], [0.9]]), compat="octave")
        >>> r.nothing_fired[:, 0], np.isnan(r.outputs[1, 0])
        (array([False,  True]), np.True_)
    """
    rows = as_rows(system, x)
    cp = compiled(system, compat, points)
    n = rows.shape[0]
    plan = cp.fast
    if plan is not None and plan.sortable and n >= SORT_MIN:
        done = _infer_sorted(cp, plan, rows)
        if done is not None:
            return Inference(*done)
    if plan is not None:
        chunk = -(-n // -(-n // CHUNK)) if n else 1  # equal chunks of at most CHUNK rows
        if n <= chunk:
            return Inference(*_infer_chunk_fast(cp, plan, rows))
    else:
        chunk = max(16, CHUNK_ELEMENTS // cp.per_row)
        if n <= chunk:
            return Inference(*infer_chunk(cp, rows))
    y = np.empty((n, system.n_outputs))
    none = np.empty((n, system.n_outputs), dtype=bool)
    for start in range(0, n, chunk):  # bounded memory: one chunk of rows at a time
        part = rows[start : start + chunk]
        y_part, none_part = infer_chunk(cp, part) if plan is None else _infer_chunk_fast(cp, plan, part)
        y[start : start + chunk], none[start : start + chunk] = y_part, none_part
    return Inference(y, none)


def evaluate(
    system: FuzzySystem,
    x: ArrayLike,
    *,
    compat: str | Compat = "matlab",
    points: int | None = None,
) -> FloatArray:
    """Crisp outputs (N, n_outputs) of a batch of input rows (N, n_inputs).

    See :func:`infer` for the arguments; this drops the nothing-fired mask.

    Example:
        >>> import fuzzypass
        >>> s = fuzzypass.load_system("paper")
        >>> float(evaluate(s, [[11, 3, 2, 3]])[0, 0]).__round__(4)
        14.6374
    """
    return infer(system, x, compat=compat, points=points).outputs


# ---------------------------------------------------------------------------
# Explanation (the Rule Viewer).

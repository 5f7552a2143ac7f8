"""What a Rule Viewer draws for one input row: :func:`explain` and its :class:`Explanation`.

Example:
    >>> import fuzzypass
    >>> e = explain(fuzzypass.load_system("paper"), [11, 3, 2, 3])
    >>> [d.size for d in e.degrees], e.implied[0].shape
    ([3, 3, 3, 3], (42, 101))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from fuzzypass.fuzzy.compat import Compat
from fuzzypass.fuzzy.compiler import compiled, set_curve
from fuzzypass.fuzzy.general import aggregate_mamdani, consequent_degrees, firing, memberships
from fuzzypass.fuzzy.inference import as_rows, infer
from fuzzypass.fuzzy.norms import binary_norm
from fuzzypass.fuzzy.system import FuzzySystem
from fuzzypass.util import BoolArray, FloatArray

__all__ = ["Explanation", "explain"]


@dataclass(frozen=True)
class Explanation:
    """Everything a Rule Viewer draws for one input row.

    Attributes:
        inputs: (n_inputs,) the row.
        degrees: Per input, (n_terms,) membership degree of every set.
        antecedents: (R, n_inputs) degree of each rule's clause (NaN = don't care).
        firing: (R,) firing strength of every rule (weights applied).
        samples: Per output, (P,) output samples (Mamdani; empty for Sugeno).
        implied: Per output, (R, P) each rule's implied output curve.
        aggregated: Per output, (P,) the aggregated curve.
        outputs: (n_outputs,) crisp outputs.
        nothing_fired: (n_outputs,) no rule contributed.
    """

    inputs: FloatArray
    degrees: tuple[FloatArray, ...]
    antecedents: FloatArray
    firing: FloatArray
    samples: tuple[FloatArray, ...]
    implied: tuple[FloatArray, ...]
    aggregated: tuple[FloatArray, ...]
    outputs: FloatArray
    nothing_fired: BoolArray


def explain(
    system: FuzzySystem,
    row: ArrayLike,
    *,
    compat: str | Compat = "matlab",
    points: int | None = None,
) -> Explanation:
    """Membership degrees, rule strengths, implied and aggregated curves of one row.

    Args:
        system: The fuzzy system.
        row: (n_inputs,) one input row.
        compat: Compatibility mode.
        points: Output samples.

    Returns:
        The :class:`Explanation`; its ``outputs`` equal :func:`evaluate` on the row.

    Example:
        >>> import fuzzypass
        >>> e = explain(fuzzypass.load_system("paper"), [11, 3, 2, 3])
        >>> int((e.firing > 0).sum()), round(float(e.outputs[0]), 4)
        (2, 14.6374)
    """
    x = as_rows(system, np.asarray(row, dtype=float).reshape(1, -1))
    cp = compiled(system, compat, points)
    with np.errstate(all="ignore"):
        m = memberships(cp, x)
        a, w = firing(cp, m)
    degrees = []
    col = 0
    for var in system.inputs:
        degrees.append(m[col : col + len(var.terms), 0].copy())
        col += len(var.terms)
    dont_care = np.array([[idx == 0 for idx in r.antecedent] for r in system.rules], dtype=bool)
    ante = np.where(dont_care, np.nan, a[:, :, 0]) if system.rules else np.zeros((0, system.n_inputs))
    res = infer(system, x, compat=cp.compat, points=cp.points)
    samples, implied, aggregated = [], [], []
    if system.type == "mamdani":
        for o in range(system.n_outputs):
            out = cp.mamdani[o]
            wo = consequent_degrees(cp.compat, out.chains, w)[:, 0]
            curves = np.zeros((len(system.rules), out.y.size))
            for r, rule in enumerate(system.rules):
                if rule.consequent[o] != 0:
                    curves[r] = set_curve(system, o, rule.consequent[o], out.y, cp.compat)
            imp = binary_norm(system.imp_method, wo[:, None], curves, tolerance=cp.compat.tolerance)
            imp = np.where(out.active[:, None], imp, 0.0)
            samples.append(out.y.copy())
            implied.append(imp)
            aggregated.append(aggregate_mamdani(cp, out, w)[0])
    else:
        for _ in system.outputs:
            samples.append(np.zeros(0))
            implied.append(np.zeros((len(system.rules), 0)))
            aggregated.append(np.zeros(0))
    return Explanation(
        inputs=x[0].copy(),
        degrees=tuple(degrees),
        antecedents=ante,
        firing=w[:, 0].copy(),
        samples=tuple(samples),
        implied=tuple(implied),
        aggregated=tuple(aggregated),
        outputs=res.outputs[0],
        nothing_fired=res.nothing_fired[0],
    )

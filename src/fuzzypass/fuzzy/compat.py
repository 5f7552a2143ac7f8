"""The conventions of the three compatibility modes: what MATLAB, GNU Octave and fuzzylite each do.

A :class:`Compat` record says, for every place the tools disagree, what a mode
does (output samples, integration rule, what "nothing fired" gives, hedges,
norms' tolerance, ...); :data:`COMPAT_MODES` holds the three. The engine's
modules read these flags and nothing else to tell the modes apart (the
overview table is in :mod:`fuzzypass.fuzzy.engine`).

Example:
    >>> resolve_compat("octave").trapezoid, COMPAT_MODES["fuzzylite"].points
    (True, 100)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from fuzzypass.fuzzy.membership import MEMBERSHIP_KINDS, MembershipFunction
from fuzzypass.util import FloatArray

__all__ = [
    "COMPAT_MODES",
    "FL_EPS",
    "Compat",
    "CompatName",
    "mf_function",
    "output_samples",
    "resolve_compat",
]

#: The names of the three modes.
CompatName = Literal["matlab", "octave", "fuzzylite"]


@dataclass(frozen=True)
class Compat:
    """What a tool does where tools disagree.

    Attributes:
        name: ``matlab``, ``octave`` or ``fuzzylite``.
        points: Default number of output samples.
        midpoints: Sample the centres of ``points`` equal cells instead of a
            ``linspace`` that includes both ends.
        trapezoid: Integrate with the trapezoid rule (else a plain sum).
        nothing_fired: ``"midrange"`` (MATLAB: the middle of the output
            range) or ``"nan"``. With ``"nan"`` an output no rule triggered
            is NaN for Sugeno systems (Octave's ``evalfis`` raises an error
            there) and, when ``tolerance`` is set, for every defuzzifier
            (fuzzylite); otherwise a Mamdani output is what the defuzzifier
            makes of the all-zero set (Octave: ``centroid`` NaN, ``mom`` the
            middle, ``som`` / ``lom`` the ends, ``bisector`` an index).
        hedges: Fractional rule indices are hedges: Octave's powers, or with
            ``not_on_degree`` fuzzylite's hedges (:data:`FUZZYLITE_HEDGES`).
        sugeno_merge: Merge Sugeno rules with the same output value with
            ``AggMethod`` before averaging (Octave).
        not_on_degree: A NOT or a hedge in a consequent changes the firing
            degree, not the set, and the change carries over to the outputs
            after it in the rule (fuzzylite 6.0, see :func:`~fuzzypass.fuzzy.compiler.degree_chains`).
        abs_som_lom: ``som`` / ``lom`` pick by absolute value (MATLAB).
        octave_bisector: ``bisector`` returns Octave's sample index.
        plateau_mom: ``mom`` / ``som`` / ``lom`` scan the samples in order
            as fuzzylite does, with a running value and its tolerance: ``som``
            moves on a sample greater by 1e-6 or more, ``lom`` on every sample
            not smaller by 1e-6 or more, ``mom`` takes the middle of the last
            plateau that started (see :func:`~fuzzypass.fuzzy.defuzz.fuzzylite_mom`). On sets that
            peak below about 1e-5 the answer drifts along the slopes.
        symmetric_samples: Compute the ``linspace`` samples as Octave 7 does,
            ``lo + i * step`` for the first half and ``hi - (P - 1 - i) * step``
            for the second, so they are bit-identical to Octave's (``mom`` /
            ``som`` / ``lom`` compare maxima that are equal in exact
            arithmetic; a last-bit difference moves them).
        octave_mf: Membership functions as Octave computes them (the
            ``octave_function`` of each
            :data:`~fuzzypass.fuzzy.membership.MEMBERSHIP_KINDS` record:
            ``dsigmf`` is ``s1 - s2`` clipped to ``[0, 1]``, not ``|s1 - s2|``).
        tolerance: fuzzylite's comparison tolerance (1e-6; 0 = exact). A rule
            whose firing strength is below it is not triggered: it adds no
            term, so a NOT consequent does not turn its 0 into 1, and an
            output that no rule triggered has no value (fuzzylite triggers on
            ``w > 0`` beyond its tolerance). The drastic and Hamacher norms
            take values within it of 0 or 1 as 0 or 1.
    """

    name: str
    points: int
    midpoints: bool
    trapezoid: bool
    nothing_fired: Literal["midrange", "nan"]
    hedges: bool = False
    sugeno_merge: bool = False
    not_on_degree: bool = False
    abs_som_lom: bool = False
    octave_bisector: bool = False
    plateau_mom: bool = False
    symmetric_samples: bool = False
    octave_mf: bool = False
    tolerance: float = 0.0


#: The three supported conventions.
COMPAT_MODES: dict[str, Compat] = {
    "matlab": Compat("matlab", 101, False, False, "midrange", abs_som_lom=True),
    "octave": Compat(
        "octave", 101, False, True, "nan", hedges=True, sugeno_merge=True, octave_bisector=True,
        symmetric_samples=True, octave_mf=True,
    ),
    "fuzzylite": Compat(
        "fuzzylite", 100, True, False, "nan", hedges=True, not_on_degree=True, plateau_mom=True,
        tolerance=1e-6,
    ),
}  # fmt: skip

#: fuzzylite compares memberships with this tolerance (``fl::fuzzylite::macheps``): its
#: ``Op::isEq(a, b)`` is ``|a - b| < 1e-6``, and the CLI triggers a rule only if
#: ``Op::isGt(w, 0)``, i.e. ``w >= 1e-6`` (established against the fuzzylite 6.0 CLI: a
#: rule firing 9.8e-7 adds nothing, one firing 1.0001e-6 does).
FL_EPS = 1e-6


def resolve_compat(compat: str | Compat) -> Compat:
    """The :class:`Compat` of a mode given by name (a :class:`Compat` is returned as it is).

    Raises:
        ValueError: No mode has that name.

    Example:
        >>> resolve_compat("matlab") is COMPAT_MODES["matlab"]
        True
        >>> resolve_compat("scilab")
        Traceback (most recent call last):
            ...
        ValueError: unknown compat mode 'scilab' (expected one of matlab, octave, fuzzylite)
    """
    if isinstance(compat, Compat):
        return compat
    try:
        return COMPAT_MODES[compat]
    except KeyError:
        raise ValueError(
            f"unknown compat mode {compat!r} (expected one of {', '.join(COMPAT_MODES)})"
        ) from None


def output_samples(lo: float, hi: float, points: int, compat: str | Compat = "matlab") -> FloatArray:
    """The points where a mode samples an output universe.

    Example:
        >>> output_samples(0.0, 1.0, 5)
        array([0.  , 0.25, 0.5 , 0.75, 1.  ])
        >>> output_samples(0.0, 1.0, 4, "fuzzylite")
        array([0.125, 0.375, 0.625, 0.875])
    """
    c = resolve_compat(compat)
    if points < 2:
        raise ValueError(f"points must be at least 2, got {points}")
    if c.midpoints:
        return np.asarray(lo + (np.arange(points) + 0.5) * ((hi - lo) / points), dtype=np.float64)
    if c.symmetric_samples:
        # Octave 7.3's linspace, checked bit for bit against it (numpy's differs in the
        # last bit of about a quarter of the samples of the second half).
        i = np.arange(points)
        step = (hi - lo) / (points - 1)
        return np.where(i < points // 2, lo + i * step, hi - (points - 1 - i) * step)
    return np.linspace(lo, hi, points)


def mf_function(kind: str, c: Compat) -> MembershipFunction:
    """The function of the membership kind ``kind`` as the mode ``c`` computes it.

    Octave computes some kinds its own way (the ``octave_function`` of the kind's
    :data:`~fuzzypass.fuzzy.membership.MEMBERSHIP_KINDS` record); the other modes
    use the kind's ``function``.

    Example:
        >>> mf_function("dsigmf", COMPAT_MODES["octave"]) is MEMBERSHIP_KINDS["dsigmf"].octave_function
        True
    """
    spec = MEMBERSHIP_KINDS[kind]
    return spec.octave_function if c.octave_mf else spec.function

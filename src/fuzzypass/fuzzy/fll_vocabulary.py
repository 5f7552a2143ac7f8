"""fuzzylite's vocabulary, as the ``.fll`` reader and writer share it: term kinds, defuzzifiers, names.

Example:
    >>> FLL_TERMS["Gaussian"], FLL_DEFUZZIFIERS["MeanOfMaximum"]
    (('gaussmf', (1, 0)), 'mom')
    >>> bool(NAME.fullmatch("pass_grade.1")), "very" in KEYWORDS
    (True, True)
"""

from __future__ import annotations

import re

__all__ = ["FLL_AS_TRAPEZOID", "FLL_DEFUZZIFIERS", "FLL_TERMS", "HEDGE_WORDS", "KEYWORDS", "NAME"]

#: fuzzylite term name -> (``.fis`` kind, order: for each ``.fis`` parameter, the
#: index of the FLL parameter it is; ``None``: as many as the system needs, same order).
FLL_TERMS: dict[str, tuple[str, tuple[int, ...] | None]] = {
    "Triangle": ("trimf", (0, 1, 2)),
    "Trapezoid": ("trapmf", (0, 1, 2, 3)),
    "Gaussian": ("gaussmf", (1, 0)),  # mean sd -> [sigma c]
    "GaussianProduct": ("gauss2mf", (1, 0, 3, 2)),  # meanA sdA meanB sdB -> [s1 c1 s2 c2]
    "Bell": ("gbellmf", (1, 2, 0)),  # center width slope -> [a b c]
    "Sigmoid": ("sigmf", (1, 0)),  # inflection slope -> [a c]
    "SigmoidDifference": ("dsigmf", (1, 0, 2, 3)),  # left rising falling right -> [a1 c1 a2 c2]
    "SigmoidProduct": ("psigmf", (1, 0, 2, 3)),
    "SShape": ("smf", (0, 1)),
    "ZShape": ("zmf", (0, 1)),
    "PiShape": ("pimf", (0, 1, 2, 3)),
    "Constant": ("constant", (0,)),
    "Linear": ("linear", None),
    # fuzzylite's own kinds, evaluated in compat="fuzzylite" only
    "Concave": ("concavemf", (0, 1)),  # inflection end
    "Cosine": ("cosinemf", (0, 1)),  # center width
    "Spike": ("spikemf", (0, 1)),  # center width
    "Discrete": ("discretemf", None),  # x1 y1 x2 y2 ...
    "SemiEllipse": ("semiellipsemf", (0, 1)),  # start end (fuzzylite 7)
}

#: fuzzylite terms read as an exact ``trapmf`` (for every finite input): Ramp, Rectangle, Binary.
FLL_AS_TRAPEZOID: tuple[str, ...] = ("Ramp", "Rectangle", "Binary")

#: fuzzylite defuzzifier name -> ``.fis`` ``DefuzzMethod``.
FLL_DEFUZZIFIERS: dict[str, str] = {
    "Centroid": "centroid",
    "Bisector": "bisector",
    "MeanOfMaximum": "mom",
    "SmallestOfMaximum": "som",
    "LargestOfMaximum": "lom",
    "WeightedAverage": "wtaver",
    "WeightedSum": "wtsum",
}

#: The hedge words of fuzzylite's rules (``any`` is refused when read).
HEDGE_WORDS: tuple[str, ...] = ("any", "very", "somewhat", "extremely", "seldom")
#: The words of fuzzylite's rules, which no variable or term may be called.
KEYWORDS: frozenset[str] = frozenset({"if", "is", "and", "or", "then", "with", "not", *HEDGE_WORDS})
#: A name fuzzylite's rules can use (of a variable or a term).
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.]*", re.ASCII)

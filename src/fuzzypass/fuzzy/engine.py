"""Vectorised evaluation of fuzzy systems, in MATLAB, GNU Octave or fuzzylite conventions.

:func:`evaluate` maps a batch of input rows ``x`` of shape (N, n_inputs) to
outputs of shape (N, n_outputs); :func:`infer` also returns the mask of rows
where no rule fired; :func:`explain` gives everything a Rule Viewer draws for
one row. There is no Python loop over rows or output samples: all rows of a
chunk (bounded memory) go through the same array operations.

A system is compiled once per (system, compat mode, points) and cached
(:mod:`fuzzypass.fuzzy.compiler`). Where a Mamdani system has the structure real
systems have (max aggregation, min / max norms: the shipped systems do), the
compiled form includes a fast form (:mod:`fuzzypass.fuzzy.kernels`, planned by
:mod:`fuzzypass.fuzzy.fast_planner`) that evaluates chunks in a few whole-array
steps with the same bits as the general path, which every other system uses.

This module is the engine's public face; the work is done by the modules it
imports from:

* :mod:`~fuzzypass.fuzzy.compat`: the modes (:class:`Compat`, :data:`COMPAT_MODES`,
  :func:`output_samples`); :mod:`~fuzzypass.fuzzy.hedges`: Octave's and fuzzylite's hedges;
* :mod:`~fuzzypass.fuzzy.compiled_form` and :mod:`~fuzzypass.fuzzy.compiler`: the
  compiled form of a system and its cache;
* :mod:`~fuzzypass.fuzzy.general` (memberships, firing, Mamdani aggregation),
  :mod:`~fuzzypass.fuzzy.defuzz` (defuzzification) and :mod:`~fuzzypass.fuzzy.sugeno`
  (Sugeno and Tsukamoto outputs): the general path;
* :mod:`~fuzzypass.fuzzy.inference`: :func:`infer` and :func:`evaluate` over chunks of
  rows; :mod:`~fuzzypass.fuzzy.explain`: :func:`explain`.

The three compatibility modes differ as ``docs`` describe (output samples,
integration rule, what "nothing fired" gives, ...):

==============  ==========================  =================  ====================================
mode            output samples              centroid           nothing fired
==============  ==========================  =================  ====================================
``matlab``      101, endpoints included     plain sum          middle of range
``octave``      101, endpoints included     trapezoid rule     NaN for centroid and Sugeno; others
                (Octave 7's ``linspace``)                      defuzzify the all-zero set
``fuzzylite``   100 cell midpoints          midpoint rule      NaN (no rule with w >= 1e-6)
==============  ==========================  =================  ====================================

``compat="fuzzylite"`` also evaluates fuzzylite's own set kinds (``concavemf``,
``cosinemf``, ``spikemf``, ``discretemf``, ``semiellipsemf``) and its Tsukamoto
inference (system type ``tsukamoto``: each rule's output value is its term's
inverse at the rule's degree, :mod:`fuzzypass.fuzzy.tsukamoto`); the other
modes refuse them with a :class:`~fuzzypass.fuzzy.system.SystemError_`.

The ``octave`` and ``fuzzylite`` modes were checked against GNU Octave 7.3
with fuzzy-logic-toolkit 0.4.6 and the fuzzylite 6.0 CLI on the systems of
``tests/systems`` (``tests/test_interop.py``); :class:`Compat` lists what each
mode does and the comments where it is implemented say what was established.

Example:
    >>> import numpy as np
    >>> from fuzzypass.fuzzy.system import FuzzySystem, Rule, Term, Variable
    >>> x = Variable("x", (0.0, 10.0), (Term("low", "trimf", (-10.0, 0.0, 10.0)),
    ...                                  Term("high", "trimf", (0.0, 10.0, 20.0))))
    >>> y = Variable("y", (0.0, 10.0), (Term("small", "trimf", (-10.0, 0.0, 10.0)),
    ...                                 Term("big", "trimf", (0.0, 10.0, 20.0))))
    >>> s = FuzzySystem("demo", "mamdani", (x,), (y,), (Rule((1,), (1,)), Rule((2,), (2,))))
    >>> evaluate(s, np.array([[0.0], [5.0], [10.0]])).round(4)
    array([[3.3],
           [5. ],
           [6.7]])
"""

from __future__ import annotations

from fuzzypass.fuzzy.compat import COMPAT_MODES, Compat, output_samples
from fuzzypass.fuzzy.explain import Explanation, explain
from fuzzypass.fuzzy.inference import Inference, evaluate, infer

__all__ = [
    "COMPAT_MODES",
    "Compat",
    "Explanation",
    "Inference",
    "evaluate",
    "explain",
    "infer",
    "output_samples",
]

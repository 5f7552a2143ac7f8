"""Membership functions against hand-computed values, edges and NaN."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzypass.fuzzy.membership import MEMBERSHIP, MEMBERSHIP_KINDS, evaluate_term

NAN = float("nan")

# (kind, params, x, expected) -- values worked out by hand from the MATLAB definitions.
CASES = [
    ("trimf", (0, 5, 10), [-1, 0, 2.5, 5, 7.5, 10, 11], [0, 0, 0.5, 1, 0.5, 0, 0]),
    ("trimf", (0, 0, 4), [-0.1, 0, 1, 4, 5], [0, 1, 0.75, 0, 0]),  # left shoulder
    ("trimf", (0, 4, 4), [0, 2, 4, 4.1], [0, 0.5, 1, 0]),  # right shoulder
    ("trimf", (3, 3, 3), [2.9, 3, 3.1], [0, 1, 0]),  # a spike
    ("trapmf", (0, 1, 3, 5), [-1, 0, 0.5, 1, 2, 3, 4, 5, 6], [0, 0, 0.5, 1, 1, 1, 0.5, 0, 0]),
    ("trapmf", (0, 0, 1, 3), [-0.5, 0, 1, 2, 3], [0, 1, 1, 0.5, 0]),
    ("trapmf", (-1, 0, 2, 5), [0, 2, 3.5, 5], [1, 1, 0.5, 0]),  # the paper system's "near"
    ("trapmf", (8, 11, 18, 18), [9.5, 18, 18.5], [0.5, 1, 0]),
    ("gaussmf", (2, 1), [1, 3, -1], [1, math.exp(-0.5), math.exp(-0.5)]),
    ("gauss2mf", (1, 2, 1, 4), [2, 3, 4, 1, 5], [1, 1, 1, math.exp(-0.5), math.exp(-0.5)]),
    ("gbellmf", (2, 1, 0), [0, 2, 4], [1, 0.5, 0.2]),
    ("sigmf", (1, 2), [2, 3], [0.5, 1 / (1 + math.exp(-1))]),
    ("dsigmf", (5, 2, 5, 7), [2], [abs(0.5 - 1 / (1 + math.exp(25)))]),
    ("psigmf", (1, 0, -1, 0), [0], [0.25]),
    ("smf", (1, 3), [0, 1, 1.5, 2, 2.5, 3, 4], [0, 0, 0.125, 0.5, 0.875, 1, 1]),
    ("smf", (3, 1), [1.9, 2, 2.1], [0, 1, 1]),  # a >= b: a step at the midpoint
    ("zmf", (1, 3), [0, 1, 1.5, 2, 2.5, 3, 4], [1, 1, 0.875, 0.5, 0.125, 0, 0]),
    ("pimf", (0, 2, 4, 6), [-1, 1, 3, 5, 7], [0, 0.5, 1, 0.5, 0]),
    # fuzzylite's own kinds, from its definitions (and checked against its CLI in tests/test_fll.py)
    ("concavemf", (0.5, 1.0), [0, 0.5, 1, 2], [1 / 3, 0.5, 1, 1]),
    ("concavemf", (1.0, 0.5), [0, 0.5, 0.75, 1], [1, 1, 2 / 3, 0.5]),  # falling
    ("cosinemf", (0.5, 1.0), [-1, 0, 0.25, 0.5, 0.75, 2], [0, 0, 0.5, 1, 0.5, 0]),
    ("spikemf", (0.5, 1.0), [0.5, 0.6, 0.4], [1, math.exp(-1), math.exp(-1)]),
    ("discretemf", (0, 0, 1, 1), [-1, 0, 0.5, 1, 2], [0, 0, 0.5, 1, 1]),
    ("discretemf", (2, 1, 4, 0), [1, 3, 5], [1, 0.5, 0]),
    ("semiellipsemf", (0, 2), [-1, 0, 0.5, 1, 2, 3], [0, 0, math.sqrt(0.75), 1, 0, 0]),
    ("semiellipsemf", (3, 3), [2.9, 3, 3.1], [0, 1, 0]),  # start == end: a spike
]


def test_cases_cover_every_membership_function() -> None:
    assert {k for k, _, _, _ in CASES} == {k.name for k in MEMBERSHIP_KINDS.values() if not k.sugeno}
    for kind, params, _, _ in CASES:
        spec = MEMBERSHIP_KINDS[kind]
        assert len(params) == spec.params or (spec.pairs and len(params) % 2 == 0), kind


@pytest.mark.parametrize(("kind", "params", "x", "expected"), CASES)
def test_hand_values(kind: str, params: tuple[float, ...], x: list[float], expected: list[float]) -> None:
    got = MEMBERSHIP[kind](np.array(x, dtype=float), params)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", sorted(MEMBERSHIP))
def test_nan_in_nan_out_and_shape(kind: str) -> None:
    params = {k: p for k, p, _, _ in CASES}[kind]
    x = np.array([[NAN, 1.0], [2.0, NAN]])
    y = MEMBERSHIP[kind](x, params)
    assert y.shape == (2, 2)
    assert np.isnan(y[0, 0]) and np.isnan(y[1, 1])
    assert np.isfinite(y[0, 1]) and np.isfinite(y[1, 0])


@pytest.mark.parametrize("kind", sorted(MEMBERSHIP))
def test_array_parameters_match_scalar_parameters(kind: str) -> None:
    """The engine evaluates all sets of a kind at once with (T, 1) parameter columns."""
    params = [p for k, p, _, _ in CASES if k == kind]
    x = np.linspace(-2, 12, 57)
    stacked = MEMBERSHIP[kind](
        np.broadcast_to(x, (len(params), x.size)),
        tuple(np.array(col, dtype=float)[:, None] for col in zip(*params, strict=True)),
    )
    for i, p in enumerate(params):
        np.testing.assert_array_equal(stacked[i], MEMBERSHIP[kind](x, p))


@given(
    kind=st.sampled_from(sorted(MEMBERSHIP)),
    raw=st.lists(st.floats(-50, 50), min_size=4, max_size=4),
    x=st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=20),
)
def test_degrees_are_in_unit_interval(kind: str, raw: list[float], x: list[float]) -> None:
    count = MEMBERSHIP_KINDS[kind].param_count(n_inputs=1)
    params = sorted(raw)[:count] if kind in ("trimf", "trapmf", "pimf") else raw[:count]
    if kind in ("gaussmf", "gbellmf") and params[0] == 0:
        params[0] = 1.0
    if kind in ("cosinemf", "spikemf") and abs(params[1]) < 1e-300:  # 2 / width overflows, as in fuzzylite
        params[1] = 1.0
    if kind == "discretemf":
        params[1] = abs(params[1]) / 50
    if kind == "gauss2mf":
        params = [
            params[0] or 1.0,
            min(params[1], params[3]),
            params[2] or 1.0,
            max(params[1], params[3]),
        ]
    y = MEMBERSHIP[kind](np.array(x), params)
    assert np.all((y >= 0) & (y <= 1))


def test_sugeno_terms() -> None:
    x = np.array([[1.0, 2.0], [0.0, -1.0]])
    np.testing.assert_array_equal(evaluate_term("constant", (7.5,), x[:, 0]), [7.5, 7.5])
    np.testing.assert_array_equal(evaluate_term("linear", (2, 3, 1), x), [9.0, -2.0])
    with pytest.raises(ValueError, match="unknown membership function 'bogus'"):
        evaluate_term("bogus", (1,), x)


@given(
    a=st.floats(-10, 10),
    b=st.floats(-10, 10),
    x=st.lists(st.floats(-20, 20), min_size=1, max_size=20),
)
def test_zmf_mirrors_smf(a: float, b: float, x: list[float]) -> None:
    """zmf(a, b) at x is smf(-b, -a) at -x (they share one spline)."""
    xs = np.array(x)
    np.testing.assert_allclose(MEMBERSHIP["zmf"](xs, (a, b)), MEMBERSHIP["smf"](-xs, (-b, -a)), atol=1e-12)

"""The registries of set kinds (membership.MEMBERSHIP_KINDS), norms (norms.NORMS) and shipped systems (BUILTIN_SYSTEMS)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fuzzypass
from fuzzypass.fuzzy import (
    BUILTIN_SYSTEMS,
    PASS_SYSTEMS,
    TYPE2_SYSTEMS,
    FisFormatError,
    builtin_path,
    load_pass_system,
    load_system,
    membership,
    norms,
    system,
)
from fuzzypass.fuzzy.membership import MEMBERSHIP, MEMBERSHIP_KINDS, MembershipKind, evaluate_term
from fuzzypass.fuzzy.norms import NORMS, T_NORM_NAMES, Norm, binary_norm, identity, reduce_norm

MATLAB_MFS = {
    "trimf",
    "trapmf",
    "gaussmf",
    "gauss2mf",
    "gbellmf",
    "sigmf",
    "dsigmf",
    "psigmf",
    "smf",
    "zmf",
    "pimf",
}
KINDS = list(MEMBERSHIP_KINDS.values())
NORM_LIST = list(NORMS.values())


def kind_id(k: MembershipKind) -> str:
    return k.name


def norm_id(n: Norm) -> str:
    return n.name


# --------------------------------------------------------------------------- set kinds


def test_kinds_are_matlabs_the_sugeno_outputs_and_fuzzylites() -> None:
    fuzzylite = {
        "concavemf",
        "cosinemf",
        "spikemf",
        "discretemf",
        "semiellipsemf",
    }  # its .fis exporter's names
    assert set(MEMBERSHIP_KINDS) == MATLAB_MFS | {"constant", "linear"} | fuzzylite
    assert {k.name for k in KINDS if k.fuzzylite is not None} == fuzzylite
    assert {k.name for k in KINDS if k.sugeno} == {"constant", "linear"}
    assert all(name == k.name for name, k in MEMBERSHIP_KINDS.items())


def test_membership_view_is_derived_and_read_only() -> None:
    assert dict(MEMBERSHIP) == {k.name: k.function for k in KINDS if not k.sugeno}
    with pytest.raises(TypeError):
        MEMBERSHIP_KINDS["rampmf"] = MEMBERSHIP_KINDS["trimf"]  # type: ignore[index]
    with pytest.raises(TypeError):
        MEMBERSHIP["rampmf"] = membership.trimf  # type: ignore[index]


@pytest.mark.parametrize("kind", KINDS, ids=kind_id)
def test_every_kind_has_functions_of_its_parameter_count(kind: MembershipKind) -> None:
    n_inputs = 3
    count = kind.param_count(n_inputs)
    assert count == (n_inputs + 1 if kind.params is None else kind.params)
    assert kind.on_rows == (kind.params is None)
    params = tuple(np.linspace(0.5, 4.0, count))
    if kind.pairs:  # x y pairs: the y values are degrees
        params = (0.5, 0.25, 4.0, 1.0)
    x = np.random.default_rng(0).uniform(-1, 5, size=(7, n_inputs) if kind.on_rows else (7, 2))
    for fn in (kind.function, kind.octave_function):
        y = fn(x, params)
        assert y.dtype == np.float64
        assert y.shape == (x.shape[:-1] if kind.on_rows else x.shape)
        if not kind.sugeno:
            assert np.all((y >= 0.0) & (y <= 1.0))
    np.testing.assert_array_equal(evaluate_term(kind.name, params, x), kind.function(x, params))
    assert kind.description


@pytest.mark.parametrize("kind", KINDS, ids=kind_id)
def test_octave_variant_differs_only_for_dsigmf(kind: MembershipKind) -> None:
    if kind.name == "dsigmf":
        assert kind.octave_function is membership.dsigmf_clipped
    else:
        assert kind.octave_function is kind.function


@pytest.mark.parametrize("kind", KINDS, ids=kind_id)
def test_every_kind_is_in_the_system_checks(kind: MembershipKind) -> None:
    n_inputs = 2
    good = tuple(float(i) for i in range(kind.param_count(n_inputs)))
    assert system.params_problem(kind.name, good, n_inputs) is None
    assert system.params_problem(kind.name, (*good, 1.0), n_inputs) == (
        f"expected x y pairs for {kind.name}, got {len(good) + 1} parameters"
        if kind.pairs
        else f"expected {len(good)} parameters for {kind.name}, got {len(good) + 1}"
    )
    where = ("output", "sugeno") if kind.sugeno else ("input", "mamdani")
    assert system.kind_problem(kind.name, *where) is None


# --------------------------------------------------------------------------- norms


def test_norm_names_and_derived_method_lists() -> None:
    assert list(NORMS)[:2] == ["min", "prod"]
    assert all(name == n.name for name, n in NORMS.items())
    assert {n.name for n in NORM_LIST if n.kind == "t"} == T_NORM_NAMES
    assert system.AND_METHODS == system.IMP_METHODS == tuple(n.name for n in NORM_LIST if n.kind == "t")
    assert tuple(n.name for n in NORM_LIST if n.kind == "s") == system.OR_METHODS
    assert (*system.OR_METHODS, "sum") == system.AGG_METHODS
    assert {n.name for n in NORM_LIST if n.matlab} == {"min", "prod", "max", "probor", "sum"}
    with pytest.raises(TypeError):
        NORMS["nilpotent_min"] = NORMS["min"]  # type: ignore[index]


def degrees(seed: int, shape: tuple[int, ...]) -> np.ndarray:
    """Random degrees with exact 0s and 1s and values within fuzzylite's tolerance of them."""
    x = np.random.default_rng(seed).uniform(0.0, 1.0, size=shape)
    flat = x.reshape(-1)
    flat[::7] = 1.0
    flat[3::11] = 0.0
    flat[5::13] = 1.0 - 1e-8
    flat[6::17] = 1e-8
    return x


@pytest.mark.parametrize("norm", NORM_LIST, ids=norm_id)
def test_identity_element(norm: Norm) -> None:
    a = degrees(1, (200,))
    assert identity(norm.name) == norm.identity == (1.0 if norm.name in T_NORM_NAMES else 0.0)
    for tol in (0.0, 1e-6):
        np.testing.assert_allclose(
            binary_norm(norm.name, a, np.full_like(a, norm.identity), tolerance=tol), a
        )


@pytest.mark.parametrize("norm", NORM_LIST, ids=norm_id)
def test_commutative_and_in_unit_interval(norm: Norm) -> None:
    a, b = degrees(2, (500,)), degrees(3, (500,))
    for tol in (0.0, 1e-6):
        ab = binary_norm(norm.name, a, b, tolerance=tol)
        np.testing.assert_allclose(ab, binary_norm(norm.name, b, a, tolerance=tol), rtol=0, atol=1e-15)
        if norm.kind != "sum":
            assert np.all((ab >= 0.0) & (ab <= 1.0))
    if norm.kind == "t":
        assert np.all(binary_norm(norm.name, a, b) <= np.minimum(a, b) + 1e-15)
    elif norm.kind == "s":
        assert np.all(binary_norm(norm.name, a, b) >= np.maximum(a, b) - 1e-15)


@pytest.mark.parametrize("norm", NORM_LIST, ids=norm_id)
@pytest.mark.parametrize("axis", [0, 1, 2])
def test_fold_agrees_with_reduction(norm: Norm, axis: int) -> None:
    x = degrees(4, (4, 5, 6))
    moved = np.moveaxis(x, axis, 0)
    fold = np.full(moved.shape[1:], norm.identity)
    for sl in moved:
        fold = norm.pairwise(fold, sl)
    np.testing.assert_allclose(reduce_norm(norm.name, x, axis), fold, rtol=0, atol=1e-12)
    if norm.reduction is not None:
        np.testing.assert_array_equal(reduce_norm(norm.name, x, axis), norm.reduction(x, axis))
    empty = reduce_norm(norm.name, np.zeros((0, 3)), 0)
    np.testing.assert_array_equal(empty, np.full(3, norm.identity))


@pytest.mark.parametrize("norm", NORM_LIST, ids=norm_id)
def test_tolerant_form_is_within_tolerance_of_0_and_1(norm: Norm) -> None:
    """fuzzylite's form differs from the exact one only where an operand is within 1e-6 of 0 or 1."""
    a, b = degrees(5, (300,)), degrees(6, (300,))
    exact = binary_norm(norm.name, a, b)
    tolerant = binary_norm(norm.name, a, b, tolerance=1e-6)
    if norm.tolerant is None:
        np.testing.assert_array_equal(tolerant, exact)
        return
    near = (np.minimum(a, b) < 1e-6) | (np.maximum(a, b) > 1 - 1e-6) | (np.abs(a + b) < 1e-6)
    np.testing.assert_array_equal(tolerant[~near], exact[~near])


@pytest.mark.parametrize("norm", [n for n in NORM_LIST if n.octave_reduction is not None], ids=norm_id)
def test_octave_drastic_reduction(norm: Norm) -> None:
    """Octave's drastic norms look at a vector's extremes at once (NaN: a missing operand), unlike a fold."""
    x = np.array([[0.5, 1.0, 0.5], [0.3, 0.6, 0.2], [0.0, 0.4, 0.7], [np.nan, 0.4, np.nan]])
    got = reduce_norm(norm.name, x, axis=1, octave_drastic=True)
    if norm.kind == "t":  # the minimum where the maximum is 1, else 0
        np.testing.assert_array_equal(got, [0.5, 0.0, 0.0, 0.0])
        assert reduce_norm(norm.name, x[:1], axis=1)[0] == 0.0  # the fold: drastic(drastic(0.5, 1), 0.5)
    else:  # the maximum where the minimum is 0, else 1 (a lone 0.4 too)
        np.testing.assert_array_equal(got, [1.0, 1.0, 0.7, 1.0])
    np.testing.assert_array_equal(
        reduce_norm(norm.name, np.full((2, 0), np.nan), axis=1, octave_drastic=True), [norm.identity] * 2
    )


def test_unknown_norm_is_value_error() -> None:
    for call in (
        lambda: identity("nilpotent_min"),
        lambda: binary_norm("nilpotent_min", np.zeros(1), np.zeros(1)),
        lambda: reduce_norm("nilpotent_min", np.zeros((0, 1)), 0),
    ):
        with pytest.raises(ValueError, match="unknown norm 'nilpotent_min'"):
            call()
    assert norms.NORMS is NORMS


# --------------------------------------------------------------------------- shipped systems

DATA = Path(fuzzypass.__file__).parent / "data"


def test_the_shipped_systems_are_the_data_folders_files() -> None:
    assert sorted(PASS_SYSTEMS.values()) == sorted(p.name for p in DATA.glob("*.fis"))
    assert len(set(PASS_SYSTEMS.values())) == len(PASS_SYSTEMS)
    assert PASS_SYSTEMS == {**BUILTIN_SYSTEMS, **TYPE2_SYSTEMS} and not set(BUILTIN_SYSTEMS) & set(
        TYPE2_SYSTEMS
    )
    assert fuzzypass.PAPER.default_system in BUILTIN_SYSTEMS
    for name in TYPE2_SYSTEMS:  # type-2: read by load_pass_system, fitting the paper's model
        assert fuzzypass.PAPER.check(load_pass_system(name)) == (0.0, 20.0)
        with pytest.raises(FisFormatError, match="load_pass_system"):
            load_system(name)


@pytest.mark.parametrize("name", list(BUILTIN_SYSTEMS))
def test_every_shipped_system_loads_and_fits_the_papers_model(name: str) -> None:
    assert Path(builtin_path(name)) == DATA / BUILTIN_SYSTEMS[name]
    shipped = load_system(name)
    assert shipped is load_system(name)  # read once, then shared
    assert fuzzypass.PAPER.check(shipped) == (0.0, 20.0) and fuzzypass.PAPER.warnings(shipped) == []


def test_an_unknown_shipped_system_names_the_registry() -> None:
    with pytest.raises(ValueError, match="expected one of " + ", ".join(BUILTIN_SYSTEMS)):
        builtin_path("nope")

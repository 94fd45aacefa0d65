"""Definitive screening designs: the properties Jones & Nachtsheim (2011) prove for them and
the conference-matrix identity of Xiao, Lin & Bai (2012)'s construction."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from panto_doe.doe.designs.definitive_screening import (
    conference_matrix,
    conference_order,
    definitive_screening,
)
from panto_doe.doe.factors import Factor
from panto_doe.errors import InputError

FACTOR_COUNTS = (3, 4, 5, 6, 7, 8, 9, 10, 12, 13, 14, 18)


def _coded(k: int) -> np.ndarray:
    factors = [Factor(f"X{i}", low=1.0, high=3.0) for i in range(k)]
    design = definitive_screening(factors, seed=0)
    return design.coded[design.factor_names].to_numpy(dtype=float)


@pytest.mark.parametrize("m", [4, 6, 8, 10, 12, 14, 18, 20, 24, 26, 30])
def test_conference_matrix_identity(m: int) -> None:
    c = conference_matrix(m)
    assert np.all(np.diag(c) == 0)
    assert np.all(np.abs(c[~np.eye(m, dtype=bool)]) == 1)
    assert np.array_equal(c.T @ c, (m - 1) * np.eye(m))


@pytest.mark.parametrize("k", [4, 6, 8, 10, 12, 14, 18])
def test_two_m_plus_one_runs_for_an_even_number_of_factors(k: int) -> None:
    assert len(_coded(k)) == 2 * k + 1


@pytest.mark.parametrize("k", [3, 5, 7, 9, 13])
def test_odd_factor_counts_take_the_next_order(k: int) -> None:
    assert len(_coded(k)) == 2 * (k + 1) + 1


@pytest.mark.parametrize("k", FACTOR_COUNTS)
def test_three_levels_and_three_zeros_per_column(k: int) -> None:
    x = _coded(k)
    assert set(np.unique(x)) == {-1.0, 0.0, 1.0}
    assert np.all((x == 0).sum(axis=0) == 3)  # one in C, one in −C, the centre run


@pytest.mark.parametrize("k", FACTOR_COUNTS)
def test_main_effects_orthogonal_to_each_other_interactions_and_quadratics(k: int) -> None:
    x = _coded(k)
    gram = x.T @ x
    assert np.array_equal(gram, np.diag(np.diag(gram)))
    second_order = [
        x[:, i] * x[:, j] for i, j in itertools.combinations_with_replacement(range(k), 2)
    ]
    assert np.array_equal(x.T @ np.column_stack(second_order), np.zeros((k, len(second_order))))
    assert np.array_equal(x.sum(axis=0), np.zeros(k))  # and to the intercept


@pytest.mark.parametrize("k", [4, 6, 8, 10, 12, 14])
def test_quadratics_estimable_and_not_confounded_with_interactions(k: int) -> None:
    x = _coded(k)
    model = np.column_stack([np.ones(len(x)), x, x**2])
    assert np.linalg.matrix_rank(model) == 1 + 2 * k
    quadratics = x**2 - (x**2).mean(axis=0)
    for i, j in itertools.combinations(range(k), 2):
        interaction = x[:, i] * x[:, j]
        r = np.corrcoef(np.column_stack([quadratics, interaction]).T)[-1, :-1]
        assert np.max(np.abs(r)) < 1 - 1e-9  # partial aliasing at most, never complete


@pytest.mark.parametrize("k", [6, 8, 10, 12])
def test_full_quadratic_in_any_three_factors(k: int) -> None:
    x = _coded(k)
    for cols in itertools.combinations(range(k), 3):
        sub = x[:, cols]
        terms = [np.ones(len(x)), *sub.T, *(sub**2).T]
        terms += [sub[:, i] * sub[:, j] for i, j in itertools.combinations(range(3), 2)]
        assert np.linalg.matrix_rank(np.column_stack(terms)) == 10, cols


def test_natural_levels_low_centre_high() -> None:
    factors = [Factor(f"X{i}", low=10.0, high=20.0) for i in range(4)]
    natural = definitive_screening(factors, center_points=3, seed=1).natural
    assert set(natural["X0"]) == {10.0, 15.0, 20.0}
    assert natural["center"].sum() == 3


def test_too_few_factors_refused() -> None:
    with pytest.raises(InputError, match="at least three factors"):
        definitive_screening([Factor("A", low=0.0, high=1.0), Factor("B", low=0.0, high=1.0)])


def test_orders_without_a_paley_matrix_are_skipped() -> None:
    assert conference_order(16) == 18  # q = 15 is not a prime power
    assert conference_order(22) == 24  # no conference matrix of order 22 exists
    with pytest.raises(InputError, match="no Paley conference matrix"):
        conference_matrix(16)

"""``model.roots.find_root`` (Brent's method) against ``scipy.optimize.brentq``, which the
model build used before: the same root to the shared stopping rule, on textbook functions
and on the model's own static solves."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.optimize import brentq

import panto_doe.model.forces as forces
import panto_doe.model.pantograph.wbl88 as pantograph
import panto_doe.model.pantograph.wbl88_geometry as geometry
from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.roots import RELATIVE_TOLERANCE, find_root

#: (f, a, b): smooth, flat then steep, exponential, a square-root kink, a root at a bracket
#: end. (A multiple root such as (x − 1)³ is left out: brentq itself does not reach 1e-12
#: there in its 100 iterations.)
CASES: list[tuple[Callable[[float], float], float, float]] = [
    (lambda x: x**3 - 2.0 * x - 5.0, 2.0, 3.0),  # Wallis' cubic
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: x**10 - 0.5, 0.0, 1.2),  # flat, then steep: interpolation overshoots
    (lambda x: math.exp(20.0 * x) - 1e5, 0.0, 1.0),
    (lambda x: math.copysign(abs(x - 0.3) ** 0.5, x - 0.3), 0.0, 1.0),
    (lambda x: x - 0.25, 0.25, 1.0),
]


def _within(x: float, reference: float, xtol: float) -> bool:
    """Both roots meet the rule |x − root| ≤ xtol + 4ε|x|, so they differ by at most twice."""
    return abs(x - reference) <= 2.0 * (xtol + RELATIVE_TOLERANCE * abs(reference))


@pytest.mark.parametrize("xtol", [1e-6, 1e-12, 1e-15])
@pytest.mark.parametrize(("f", "a", "b"), CASES)
def test_find_root_agrees_with_brentq(
    f: Callable[[float], float], a: float, b: float, xtol: float
) -> None:
    assert _within(find_root(f, a, b, xtol), brentq(f, a, b, xtol=xtol), xtol)


def test_find_root_refuses_a_bracket_without_a_sign_change() -> None:
    with pytest.raises(ValueError, match="same sign"):
        find_root(lambda x: x * x + 1.0, -1.0, 1.0, 1e-12)


def test_find_root_stops_when_the_iterations_run_out() -> None:
    with pytest.raises(RuntimeError, match="no root"):
        find_root(lambda x: (x - 1.0) ** 5, 0.0, 3.0, 1e-15, max_iterations=3)


def test_the_model_build_finds_the_roots_brentq_finds(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every static solve of a WBL88 build on the lumped line (four-bar angle, rod base,
    suspension compression, contact penetration) gives brentq's root to its tolerance."""
    checked: list[tuple[float, float, float]] = []

    def both(f: Callable[[float], float], a: float, b: float, xtol: float) -> float:
        root = find_root(f, a, b, xtol)
        checked.append((root, brentq(f, a, b, xtol=xtol), xtol))
        return root

    for module in (geometry, pantograph, forces):
        assert module.find_root is find_root
        monkeypatch.setattr(module, "find_root", both)
    build_model(load_parameter_set("larsson_drugge_table1"), RunConditions(speed_kmh=220))
    assert len(checked) > 4
    assert all(_within(*case) for case in checked), np.array(checked)

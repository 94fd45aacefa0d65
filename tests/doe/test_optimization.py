"""Ridge analysis and desirability on cases with known answers: an analytic ridge (including
the trust-region "hard case"), a brute-force search on circles, and Myers & Montgomery's
two-response reaction with its published desirability optimum."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest

from panto_doe.doe.analysis import fit_response_surface
from panto_doe.doe.analysis.desirability import Goal, optimize_desirability
from panto_doe.doe.analysis.ridge import ridge_path, ridge_point
from panto_doe.errors import InputError


def surface_of(function, levels=(-1.0, 0.0, 1.0), k=2, bounds=None):
    """Fit a quadratic to noise-free runs of ``function`` on a 3^k grid (exact recovery)."""
    names = [f"x{i + 1}" for i in range(k)]
    frame = pd.DataFrame(list(itertools.product(levels, repeat=k)), columns=names)
    frame["y"] = function(*(frame[n].to_numpy() for n in names))
    return fit_response_surface(frame, names, "y", bounds=bounds)


def test_ridge_of_the_hard_case_follows_the_analytic_path():
    # y = x1² − x2² + 2 x2: on the circle of radius R the maximum is at x2 = min(R, 1/2),
    # with ŷ = 2R − R² below R = 1/2 and R² + 1/2 beyond; b has no component along the
    # eigenvector of the largest eigenvalue (x1), the trust-region "hard case".
    surface = surface_of(lambda x1, x2: x1**2 - x2**2 + 2 * x2)
    path = ridge_path(surface, [0.0, 0.25, 0.5, 0.75, 1.0], "maximum")
    radius = path["radius_coded"].to_numpy()
    expected = np.where(radius < 0.5, 2 * radius - radius**2, radius**2 + 0.5)
    np.testing.assert_allclose(path["predicted"], expected, atol=1e-9)  # exact fit, bisection
    np.testing.assert_allclose(path["x2_coded"], np.minimum(radius, 0.5), atol=1e-9)
    np.testing.assert_allclose(np.hypot(path["x1_coded"], path["x2_coded"]), radius, atol=1e-9)


@pytest.mark.parametrize("sense", ["maximum", "minimum"])
def test_ridge_point_is_the_extreme_on_its_circle(sense):
    # a saddle with a cross term: compare with 20 000 points on each circle
    surface = surface_of(lambda x1, x2: 3 + x1 - 2 * x2 + 1.5 * x1**2 - x2**2 + 0.8 * x1 * x2)
    angles = np.linspace(0, 2 * np.pi, 20_000, endpoint=False)
    for radius in (0.3, 0.9, 1.4):
        x = ridge_point(surface.b, surface.B, radius, sense)
        assert np.linalg.norm(x) == pytest.approx(radius, abs=1e-9)
        circle = radius * np.column_stack([np.cos(angles), np.sin(angles)])
        values = surface.predict(circle)
        best = values.max() if sense == "maximum" else values.min()
        # the sampled circle misses the true extreme by at most ~(2π R / 20 000)² × |ŷ''|
        assert float(surface.predict(x)[0]) == pytest.approx(best, abs=1e-6)
        found = float(surface.predict(x)[0])
        # no sampled point of the circle beats it (1e-9: rounding of the prediction)
        assert (
            (values.max() <= found + 1e-9) if sense == "maximum" else (values.min() >= found - 1e-9)
        )


def conversion(t, temp, cat):
    return (81.09 + 1.0284 * t + 4.043 * temp + 6.2037 * cat - 1.8366 * t**2
            + 2.9382 * temp**2 - 5.1915 * cat**2 + 2.2150 * t * temp + 11.375 * t * cat
            - 3.875 * temp * cat)  # fmt: skip


def activity(t, temp, cat):
    return (59.85 + 3.583 * t + 0.2546 * temp + 2.2298 * cat + 0.83479 * t**2
            + 0.07484 * temp**2 + 0.05716 * cat**2 - 0.3875 * t * temp - 0.375 * t * cat
            + 0.3125 * temp * cat)  # fmt: skip


def test_desirability_optimum_of_the_published_two_response_reaction():
    """Myers & Montgomery's reaction (time, temperature, catalyst; conversion to maximise
    between 80 and 97 %, thermal activity on target 57.5 within 55-60), as fitted in their
    text and transcribed in the vignette of the R package desirability (Kuhn, "desirability:
    Function Optimization and Ranking via Desirability Functions", CRAN), which follows
    Derringer & Suich (1980). Within the cube of the axial points (±1.682) the vignette
    reports D = 0.9425 at time −0.512, temperature 1.682, catalyst −0.586 (coded), with
    conversion 95.1 and activity 57.5.

    The fitted equations are recreated from noise-free runs of a rotatable CCD (8 corners,
    6 axial points at ±1.682, centre), so the fit is exact; the factors are coded with the
    axial points as the bounds, so the region is the coded cube."""
    axial = 1.682
    points = list(itertools.product([-1.0, 1.0], repeat=3))
    points += [tuple(s * axial * (j == i) for j in range(3)) for i in range(3) for s in (-1, 1)]
    points += [(0.0, 0.0, 0.0)]
    frame = pd.DataFrame(points, columns=["time", "temperature", "catalyst"])
    frame["conversion"] = conversion(*frame[["time", "temperature", "catalyst"]].to_numpy().T)
    frame["activity"] = activity(*frame[["time", "temperature", "catalyst"]].to_numpy().T)
    bounds = {f: (-axial, axial) for f in ("time", "temperature", "catalyst")}
    factors = list(bounds)
    surfaces = {
        r: fit_response_surface(frame, factors, r, bounds=bounds)
        for r in ("conversion", "activity")
    }
    goals = [
        Goal("conversion", "maximize", 80.0, 97.0),
        Goal("activity", "target", 55.0, 60.0, target=57.5),
    ]
    best = optimize_desirability(surfaces, goals)
    # tolerances: half a unit of the last digit the vignette prints (D to 4 decimals, the
    # point to 3, the responses to 1)
    assert best["desirability"] == pytest.approx(0.9425, abs=5e-5)
    natural = best["natural"]
    assert natural["temperature"] == pytest.approx(1.682, abs=1e-6)  # on the cube's face
    assert natural["time"] == pytest.approx(-0.512, abs=5e-4)
    assert natural["catalyst"] == pytest.approx(-0.586, abs=5e-4)
    assert best["responses"]["conversion"]["predicted"] == pytest.approx(95.1, abs=0.05)
    assert best["responses"]["activity"]["predicted"] == pytest.approx(57.5, abs=0.05)


def test_desirability_shapes_follow_derringer_and_suich():
    up = Goal("y", "maximize", 10.0, 20.0, weight=2.0)
    np.testing.assert_allclose(up.desirability(np.array([5, 10, 15, 20, 25])), [0, 0, 0.25, 1, 1])
    down = Goal("y", "minimize", 10.0, 20.0)
    np.testing.assert_allclose(down.desirability(np.array([5, 15, 25])), [1, 0.5, 0])
    two = Goal("y", "target", 10.0, 20.0, target=12.0)
    np.testing.assert_allclose(two.desirability(np.array([9, 11, 12, 16, 21])), [0, 0.5, 1, 0.5, 0])


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"goal": "largest", "low": 0.0, "high": 1.0}, "goal"),
        ({"goal": "maximize", "low": 1.0, "high": 1.0}, "high"),
        ({"goal": "target", "low": 0.0, "high": 1.0}, "target"),
        ({"goal": "target", "low": 0.0, "high": 1.0, "target": 2.0}, "target"),
        ({"goal": "minimize", "low": 0.0, "high": 1.0, "target": 0.5}, "target"),
        ({"goal": "minimize", "low": 0.0, "high": 1.0, "weight": 0.0}, "weight"),
    ],
)
def test_bad_goal_names_its_field(kwargs, field):
    with pytest.raises(InputError) as error:
        Goal("y", **kwargs)
    assert error.value.field == field

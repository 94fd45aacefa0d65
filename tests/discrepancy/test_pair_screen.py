"""The pair screen of forward selection (search._linearised_pair, ``screen_pairs``): a pair
is fitted only where a Gauss–Newton step from the singles' estimates says each partner can
pay for itself.

Toy problems: effects linear (or bilinear) in their parameters, so the linearised pair is
the fitted pair up to the fit's tolerance, and the screen must change no verdict.
"""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy import search as search_module
from panto_doe.discrepancy.effects import Effect, ParamSpec
from panto_doe.discrepancy.fitting import Problem

T_S = np.linspace(0.0, 10.0, 2000)
F1 = np.sin(2 * np.pi * 0.7 * T_S)
F2 = np.cos(2 * np.pi * 3.1 * T_S)
F3 = np.sin(2 * np.pi * 5.3 * T_S)
SIGMA = 0.05


def _library(names: str) -> tuple[Effect, ...]:
    def spec(name: str) -> ParamSpec:
        return ParamSpec(name, -10.0, 10.0, 1.0, (0.5, 2.0), "toy")

    return tuple(Effect(f"{n}_effect", ("toy",), (spec(n),), n) for n in names)


def _counted_search(y: np.ndarray, predict, names: str, screen: bool, monkeypatch):
    """The search on a toy record: the outcome, its predictions, and those made inside
    full pair fits (search._fit_pair) and how many such fits."""
    calls: list[dict[str, float]] = []
    inside = [0, 0]
    fit_pair = search_module._fit_pair

    def counted_fit_pair(*args, **kwargs):
        before = len(calls)
        out = fit_pair(*args, **kwargs)
        inside[0] += len(calls) - before
        inside[1] += 1
        return out

    monkeypatch.setattr(search_module, "_fit_pair", counted_fit_pair)

    def counted(v: dict[str, float]) -> np.ndarray:
        calls.append(dict(v))
        return predict(v)

    problem = Problem(
        kind="toy",
        base=dict.fromkeys(names, 0.0),
        t=T_S,
        y=y,
        channel=np.zeros(T_S.size, int),
        predict=counted,
        bias_fraction=0.01,
        drift_fraction=0.01,
    )
    outcome = search_module.search(
        problem,
        _library(names),
        lambda eff: [{eff.params[0].name: 1.25}],
        (),
        all_pairs=False,
        n_pair_finalists=2,
        screen_pairs=screen,
    )
    return outcome, len(calls), inside


def test_a_masked_partner_passes_the_screen(monkeypatch):
    """y = a f₁ + a b f₂: b alone (a at 0) does nothing, so its own fit's Jacobian is zero;
    the screen differences b at the pair's start, where a acts, and the pair is named."""
    rng = np.random.default_rng(11)
    y = 1.5 * F1 + 1.5 * 0.8 * F2 + rng.normal(0.0, SIGMA, T_S.size)

    def predict(v: dict[str, float]) -> np.ndarray:
        return v["a"] * F1 + v["a"] * v["b"] * F2 + v["c"] * (F2 + F3) + v["d"] * (F2 - F3)

    outcome, _, _ = _counted_search(y, predict, "abcd", True, monkeypatch)
    assert outcome.verdict == "explained"
    assert outcome.chosen.name == "a_effect+b_effect"
    # standard error of a, b ≈ 0.002 (noise 0.05, 2000 samples): 0.01 is 5 SE
    assert abs(outcome.chosen.result.values["b"] - 0.8) < 0.01


def test_a_pair_that_cannot_pay_is_not_fitted_and_the_verdict_stands(monkeypatch):
    """y = a f₁ + a structure no effect has: pairs are sought (the best single leaves it),
    but no partner removes it. Screened, no pair is fitted, each costs its start and one
    difference, and the outcome is the unscreened search's."""
    rng = np.random.default_rng(3)
    g = 0.2 * np.sin(2 * np.pi * 0.23 * T_S)  # 2.8 σ RMS: far above the noise resolution
    y = 1.5 * F1 + g + rng.normal(0.0, SIGMA, T_S.size)

    def predict(v: dict[str, float]) -> np.ndarray:
        return v["a"] * F1 + v["b"] * F2 + v["c"] * F3

    full, n_full, (in_pairs, n_pairs) = _counted_search(y, predict, "abc", False, monkeypatch)
    screened, n_screened, (_, n_fitted) = _counted_search(y, predict, "abc", True, monkeypatch)
    pairs = [c for c in full.candidates if "+" in c.name]
    assert len(pairs) == n_pairs > 0 and not any(np.isfinite(c.delta_bic) for c in pairs)
    assert n_fitted == 0
    assert (screened.verdict, screened.chosen.name) == (full.verdict, full.chosen.name)
    assert n_screened <= n_full - in_pairs + 2 * n_pairs < n_full

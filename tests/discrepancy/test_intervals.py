"""95 % intervals of fitted parameters under coloured noise (discrepancy/intervals.py).

A problem whose answer is known exactly: y = a sin(2π f_a t) + b sin(2π f_b t) + e, with e
an AR(1) process (ρ = 0.9, integrated autocorrelation time 19 samples), drawn 200 times.
The intervals must cover the true (a, b) in 90–99 % of the draws — and the textbook white-
noise interval, which ignores the colour, must not (so the check can fail).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from generators.driven_generator import TrueSystem, generate, multisine
from scipy.stats import norm

from panto_doe.cli import build_parser
from panto_doe.discrepancy.effects import ParamSpec
from panto_doe.discrepancy.fitting import Problem, fit, initial_positive_lag
from panto_doe.discrepancy.intervals import (
    NARROW_WIDTH,
    NUISANCE,
    RELATIVE_STEP,
    Z95,
    _column,
    jacobian,
    lag_window,
    parameter_intervals,
    summary_entries,
)
from panto_doe.discrepancy.outputs import _identified_cell, verdict_sentence
from panto_doe.discrepancy.workflow import run_discrepancy

N, DT, RHO = 2000, 0.01, 0.9
F_SLOW_HZ, F_FAST_HZ = 0.35, 12.0  # AR(1) spectrum at f_fast: 1/80 of that at f_slow
TRUE = {"a": 1.0, "b": 0.2}
SPECS = tuple(ParamSpec(n, -10.0, 10.0, 1.0, (-10.0, 10.0), "test") for n in ("a", "b"))
T = np.arange(N) * DT
COLUMNS = {
    "a": np.sin(2 * np.pi * F_SLOW_HZ * T),
    "b": np.sin(2 * np.pi * F_FAST_HZ * T),
}


def _ar1(rng: np.random.Generator, sigma: float) -> np.ndarray:
    e = rng.normal(0.0, sigma * np.sqrt(1 - RHO**2), N)
    for i in range(1, N):
        e[i] += RHO * e[i - 1]
    return e


def _problem(y: np.ndarray, columns=COLUMNS) -> Problem:
    def predict(values: dict[str, float]) -> np.ndarray:
        return sum(values[k] * col for k, col in columns.items())

    return Problem("test", dict(TRUE), T, y, np.zeros(N, int), predict, 0.0, 0.0)


def _draw(seed: int) -> tuple[Problem, object]:
    rng = np.random.default_rng(seed)
    problem = _problem(_problem(np.zeros(N)).predict(TRUE) + _ar1(rng, 0.3))
    return problem, fit(problem, SPECS, [TRUE])


@pytest.fixture(scope="module")
def draws():
    return [_draw(seed) for seed in range(200)]


def test_intervals_cover_the_truth_under_coloured_noise(draws):
    hits = np.zeros(2)
    for problem, result in draws:
        unc = parameter_intervals(problem, SPECS, result, {}, {"a": "effect", "b": "effect"})
        hits += [p.lo <= TRUE[p.name] <= p.hi for p in unc.parameters]
    coverage = hits / len(draws)
    # 200 draws: a standard error of 1.5 % at 95 %; 0.90 and 0.99 are > 3 of them away
    assert np.all(coverage >= 0.90) and np.all(coverage <= 0.99), coverage


def test_the_quantile_is_the_normal_distributions():
    assert Z95 == pytest.approx(norm.ppf(0.975), rel=1e-12)  # rel 1e-12: written to 16 digits


def test_the_white_noise_interval_fails_the_same_check(draws):
    """The textbook interval 1.96 √(s² (JᵀJ)⁻¹) under-covers the slow sine's amplitude:
    the coverage check above can fail."""
    jac = np.column_stack(list(COLUMNS.values()))
    inv = np.linalg.inv(jac.T @ jac)
    hits = 0
    for _, result in draws:
        s2 = result.rss / (N - 2)
        half = Z95 * np.sqrt(s2 * inv[0, 0])
        hits += abs(result.values["a"] - TRUE["a"]) <= half
    assert hits / len(draws) < 0.6


def test_a_fast_parameter_is_not_widened_by_the_slow_noise(draws):
    """The fast sine sits where the AR(1) spectrum is low: its interval is narrower than
    the white one widened by √τ_int (the effective-sample-size interval)."""
    problem, result = draws[0]
    unc = parameter_intervals(problem, SPECS, result, {}, {"a": "effect", "b": "effect"})
    fast = unc.parameters[1]
    white = Z95 * np.sqrt(result.rss / (N - 2) / np.sum(COLUMNS["b"] ** 2))
    tau = (1 + RHO) / (1 - RHO)
    assert fast.hi - fast.lo < 0.5 * 2 * white * np.sqrt(tau)


S_SPEC = ParamSpec("s", -1.0, 1.0, 1.0, (-1.0, 1.0), "test")  # first step ±1e-3 at s = 0


def _one_parameter(model) -> Problem:
    """A problem of one parameter ``s`` whose prediction is ``model(s)``, fitted at s = 0."""
    return Problem(
        "test", {"s": 0.0}, T, np.zeros(N), np.zeros(N, int), lambda v: model(v["s"]), 0.0, 0.0
    )


def test_a_secant_coarser_than_the_cost_is_refined_to_the_derivative():
    """A feature of width 10⁻³ in s (a motion lingering beside a rounded kink): the first
    step's secant (±10⁻³) is not the derivative; the column is the refined one's."""
    width = RELATIVE_STEP
    d = np.linspace(-2.0, 2.0, N) * width
    problem = _one_parameter(lambda s: np.tanh((d - s) / width))
    exact = 1.0 / (width * np.cosh(d / width) ** 2)  # ∂(y − tanh((d − s)/w))/∂s at s = 0
    coarse = _column(problem, S_SPEC, {"s": 0.0}, RELATIVE_STEP, 1)
    col = jacobian(problem, [S_SPEC], {"s": 0.0})[:, 0]
    # the premise: the first step's column is off by more than 10 % of the derivative
    assert np.linalg.norm(coarse - exact) > 0.1 * np.linalg.norm(exact)
    # a tenth of the first step: central-difference error (h/w)²/3 ≈ 0.3 %; 1 % allows it
    assert np.linalg.norm(col - exact) < 0.01 * np.linalg.norm(exact)


def test_a_resolved_or_rough_column_is_the_first_steps():
    """Smooth (the two sines: every step agrees) and rough (a ripple whose secant error
    grows tenfold with each refinement, so no two steps agree): the first step's column,
    bit for bit."""
    ripple = np.arange(N)
    smooth = _one_parameter(lambda s: s * COLUMNS["a"])
    rough = _one_parameter(lambda s: s * COLUMNS["a"] + 1e-5 * np.sin(s / 1e-7 + ripple))
    for problem in (smooth, rough):
        first = _column(problem, S_SPEC, {"s": 0.0}, RELATIVE_STEP, 1)
        assert np.array_equal(jacobian(problem, [S_SPEC], {"s": 0.0})[:, 0], first)
    finer = _column(rough, S_SPEC, {"s": 0.0}, RELATIVE_STEP / 10, 1)
    # the premise: refining the rough one's step changes its column by more than 2 %
    assert np.linalg.norm(finer - first) > 0.02 * np.linalg.norm(finer)


def test_a_score_correlated_longer_than_the_residual_widens_the_window():
    """Resonant noise (AR(2), poles 0.97 e^{±iω₀}, period 10 samples; correlation time
    ≈ 33 samples) and a sine at ω₀: the residual's initial positive sequence ends within half
    a period, the score's (residual × sine) keeps its sign. The intervals cover the sine's
    amplitude in 90–99 % of 200 draws; with the window of the residual's lag alone they do
    not (so the check can fail)."""
    omega, pole = 2 * np.pi / 10, 0.97
    col = np.sin(omega * np.arange(N))
    spec = ParamSpec("c", -10.0, 10.0, 1.0, (-10.0, 10.0), "test")
    hits = old_hits = 0
    for seed in range(200):
        w = np.random.default_rng(seed).normal(0.0, 0.05, N + 200)
        e = np.zeros(N + 200)
        for i in range(2, e.size):
            e[i] = 2 * pole * np.cos(omega) * e[i - 1] - pole**2 * e[i - 2] + w[i]
        problem = _problem(0.5 * col + e[200:], {"c": col})
        result = fit(problem, [spec], [{"c": 0.5}])
        (c,) = parameter_intervals(problem, [spec], result, {}, {"c": "effect"}).parameters
        hits += c.lo <= 0.5 <= c.hi
        r = result.residual - np.mean(result.residual)
        gamma = np.correlate(r, r, "full")[N - 1 :] / N
        window = lag_window(N, initial_positive_lag(gamma / gamma[0]))
        s = np.array([col[: N - h] @ col[h:] for h in range(window.size)])
        b = window[0] * gamma[0] * s[0] + 2 * np.sum(window[1:] * gamma[1 : window.size] * s[1:])
        old_hits += abs(result.values["c"] - 0.5) <= Z95 * np.sqrt(b * N / (N - 1)) / s[0]
    # 200 draws: a standard error of 1.5 % at 95 %; 0.90 and 0.99 are > 3 of them away
    assert 0.90 <= hits / 200 <= 0.99, hits
    assert old_hits / 200 < 0.90, old_hits


def test_collinear_pair_and_absent_term_are_not_identifiable():
    rng = np.random.default_rng(7)
    twin = COLUMNS["a"] + 0.02 * np.cos(2 * np.pi * F_SLOW_HZ * T)
    columns = {"a": COLUMNS["a"], "b": twin}
    problem = _problem(COLUMNS["a"] + _ar1(rng, 0.3), columns)
    result = fit(problem, SPECS, [{"a": 1.0, "b": 0.0}])
    unc = parameter_intervals(problem, SPECS, result, {}, {"a": "effect", "b": NUISANCE})
    assert abs(unc.correlation[0, 1]) > 0.95
    # wide as well as correlated: each interval is wider than NARROW_WIDTH of its value
    assert all(p.hi - p.lo > NARROW_WIDTH * abs(p.value) for p in unc.parameters)
    assert [p.identifiable for p in unc.parameters] == [False, False]
    assert "correlated beyond 0.95 with b" in unc.parameters[0].why
    # b's interval contains 0, but a nuisance parameter is judged by correlation only
    assert "contains 0" not in unc.parameters[1].why

    same = _problem(COLUMNS["a"] + _ar1(rng, 0.3), {"a": COLUMNS["a"], "b": COLUMNS["a"]})
    res = fit(same, SPECS, [{"a": 0.5, "b": 0.5}])
    unc = parameter_intervals(same, SPECS, res, {}, {"a": "effect", "b": NUISANCE})
    # one column twice: only a + b is fixed, each alone anywhere within the fit's bounds
    assert [(p.lo, p.hi) for p in unc.parameters] == [(-10.0, 10.0)] * 2
    assert all("fills the fit's bounds" in p.why for p in unc.parameters)

    alone = _problem(COLUMNS["a"] + _ar1(rng, 0.3), {"a": COLUMNS["a"], "b": COLUMNS["b"]})
    res = fit(alone, SPECS, [TRUE])
    unc = parameter_intervals(alone, SPECS, res, {}, {"a": "effect", "b": "effect"})
    assert unc.parameters[0].identifiable
    assert "contains 0 (the term absent)" in unc.parameters[1].why  # the true b is 0


def test_a_correlated_pair_with_narrow_intervals_is_identified_jointly():
    """The same near-collinear pair as above on a record 300 × less noisy: the correlation
    (the columns' alone, as in any linear model) is unchanged beyond 0.95, but each
    marginal interval is narrow (≤ NARROW_WIDTH of its value), so each is identified and
    the correlation is reported beside it; the same record with the noise back is not."""
    twin = COLUMNS["a"] + 0.02 * np.cos(2 * np.pi * F_SLOW_HZ * T)
    columns = {"a": COLUMNS["a"], "b": twin}
    truth = {"a": 1.0, "b": 1.0}
    noise = _ar1(np.random.default_rng(11), 0.3)
    flags = {}
    for share in (1.0 / 300.0, 1.0):
        problem = _problem(_problem(np.zeros(N), columns).predict(truth) + share * noise, columns)
        result = fit(problem, SPECS, [truth])
        unc = parameter_intervals(problem, SPECS, result, {}, {"a": "effect", "b": "effect"})
        assert abs(unc.correlation[0, 1]) > 0.95
        flags[share] = [
            (p.identifiable, p.hi - p.lo <= NARROW_WIDTH * abs(p.value)) for p in unc.parameters
        ]
        if share < 1.0:
            assert [p.correlated_with for p in unc.parameters] == [("b",), ("a",)]
            assert unc.parameters[0].as_dict()["correlated_with"] == ["b"]
            cell = _identified_cell(unc.parameters[0].as_dict())  # the report's column
            assert cell.startswith("yes (correlated beyond 0.95 with b")
    assert flags[1.0 / 300.0] == [(True, True)] * 2
    assert flags[1.0] == [(False, False)] * 2


def test_summary_entries_and_the_verdict_say_when_the_effect_is_not_identifiable():
    class Effect:  # the two attributes summary_entries reads of an effect
        params = (SPECS[1],)

    rng = np.random.default_rng(3)
    problem = _problem(COLUMNS["a"] + _ar1(rng, 0.3))
    result = fit(problem, SPECS, [TRUE])
    entries = summary_entries(problem, (Effect,), (SPECS[0],), result, ("a",), {"a": "V"})
    assert [(e["name"], e["role"], e["unit"]) for e in entries["parameters"]] == [
        ("b", "effect", ""),
        ("a", "refit", "V"),
    ]
    assert entries["parameter_correlation"]["names"] == ["b", "a"]
    summary = {
        "verdict": "explained",
        "named_effect": "fast_sine",
        "category": "missing_physics",
        "kind": "test",
        "fitted": result.values,
        "candidates": [{"delta_bic": -20.0}],
        "gap_before": 0.1,
        "gap_after": 0.01,
        "gap_before_raw": 0.1,
        "gap_after_raw": 0.01,
        **entries,
    }
    text = verdict_sentence(summary)
    assert text.startswith("Explained, but not with confidence: fast_sine")
    assert "not identifiable from this record: b (its 95 % interval contains 0" in text
    assert "a = " in text and "V (95 %: " in text


def _driven_experiment(tmp_path: Path) -> Path:
    """A driven record (independent generator) hiding a cubic spring, 4 s at 500 Hz; the
    experiment offers that one candidate (the search over all is the score tables')."""
    system = {"mass_kg": 2.0, "stiffness_N_per_m": 2000.0, "viscous_damping_Ns_per_m": 20.0}
    rng = np.random.default_rng(5)
    u = multisine(rng, 0.5, 15.0, 50.0)
    truth = TrueSystem(**system, progressive_stiffness_N_per_m3=K3_TRUE)
    rec = generate(truth, u, 4.0, 500.0, rng, 0.003, 0.0005, 0.01, 0.005)
    pd.DataFrame({"time_s": rec.t, "force_N": rec.u, "position_m": rec.x}).to_csv(
        tmp_path / "drive.csv", index=False
    )
    doc = {
        "kind": "driven",
        "data": "drive.csv",
        "system": {**system, "friction_N": 0.0},
        "refit": ["mass_kg"],
        "sensor": {"bias_fraction": 0.01, "drift_fraction": 0.005},
        "candidates": ["progressive_stiffness"],
    }
    (tmp_path / "drive.yaml").write_text(yaml.safe_dump(doc), "utf-8")
    return tmp_path / "drive.yaml"


K3_TRUE = 8e4  # N/m³: 0.26 × K / x² at the record's ≈ 0.1 m travel, a clear hardening


def test_the_workflow_writes_intervals_and_skips_them_on_request(tmp_path: Path):
    path = _driven_experiment(tmp_path)
    summary = run_discrepancy(path, tmp_path / "with")
    assert summary["named_effect"] == "progressive_stiffness"
    # the effect's and the refit's parameters first; the nuisance (the force channel's bias
    # and timing the inverse-dynamics fit refits) after them
    k3, mass, *nuisance = summary["parameters"]
    assert {p["role"] for p in nuisance} <= {"nuisance"}
    assert (k3["name"], k3["role"], k3["unit"]) == (
        "progressive_stiffness_N_per_m3",
        "effect",
        "N/m^3",
    )
    assert k3["ci95"][0] <= K3_TRUE <= k3["ci95"][1] and k3["identifiable"]
    assert mass["ci95"][0] <= 2.0 <= mass["ci95"][1]
    written = json.loads((tmp_path / "with" / "discrepancy.json").read_text())
    assert written["parameters"][0]["ci95"] == k3["ci95"]
    names = written["parameter_correlation"]["names"]
    assert names == [k3["name"], "mass_kg", *(p["name"] for p in nuisance)]
    page = (tmp_path / "with" / "report.html").read_text()
    assert "Fitted parameters: 95 % intervals" in page and "(95 %: " in page
    skipped = run_discrepancy(path, tmp_path / "without", intervals=False)
    assert "parameters" not in skipped and skipped["fitted"] == summary["fitted"]
    assert "95 % intervals" not in (tmp_path / "without" / "report.html").read_text()


def test_the_cli_flag_skips_the_intervals():
    args = build_parser().parse_args(["discrepancy", "x.yaml", "--out", "o"])
    assert args.intervals
    args = build_parser().parse_args(["discrepancy", "x.yaml", "--out", "o", "--no-intervals"])
    assert not args.intervals

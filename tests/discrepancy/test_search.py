"""Pair guard of the search: each partner of a pair must pay for itself against its single
refitted from the pair's own estimate (search._converge_single, search._partners_pay).

Toy problem with a known answer, y = a·f₁(t) + b·f₂(t) + white noise, linear in both
parameters, so a fit from the right start converges in one Gauss–Newton step.
"""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy.effects import Effect, ParamSpec
from panto_doe.discrepancy.fitting import Problem, evaluate, fit
from panto_doe.discrepancy.search import (
    DELTA_BIC_MARGIN,
    Candidate,
    _converge_single,
    _partners_pay,
    _plausible_best,
    delta_bic,
    search,
)

T_S = np.linspace(0.0, 10.0, 2000)
F1 = np.sin(2 * np.pi * 0.7 * T_S)
F2 = np.cos(2 * np.pi * 3.1 * T_S)
A = Effect("a_effect", ("toy",), (ParamSpec("a", -10.0, 10.0, 1.0, (0.5, 2.0), "toy"),), "a")
B = Effect("b_effect", ("toy",), (ParamSpec("b", -10.0, 10.0, 1.0, (0.5, 2.0), "toy"),), "b")


def _problem(a: float, b: float) -> Problem:
    rng = np.random.default_rng(7)
    y = a * F1 + b * F2 + rng.normal(0.0, 0.05, T_S.size)
    return Problem(
        kind="toy",
        base={"a": 0.0, "b": 0.0},
        t=T_S,
        y=y,
        channel=np.zeros(T_S.size, int),
        predict=lambda v: v["a"] * F1 + v["b"] * F2,
        bias_fraction=0.01,
        drift_fraction=0.01,
    )


def _candidates(problem: Problem, a_single: float):
    null = evaluate(problem, {}, 0)
    single_a = evaluate(problem, {"a": a_single}, 1)  # stopped half-way: not converged
    single_b = fit(problem, B.params, [{"b": 0.0}])
    pair = fit(problem, A.params + B.params, [{"a": 1.5, "b": 0.0}])
    cands = [
        Candidate(n, e, r, delta_bic(r, null), 0.0, "missing_physics")
        for n, e, r in (("a", (A,), single_a), ("b", (B,), single_b), ("a+b", (A, B), pair))
    ]
    return null, cands


def test_pair_does_not_win_on_an_unconverged_single():
    problem = _problem(a=1.5, b=0.0)  # only a is hidden
    null, (a, b, pair) = _candidates(problem, a_single=0.75)
    assert _partners_pay(pair, (a, b))  # the old rule: the pair beats both singles
    a, b = (_converge_single(problem, s, pair, (), null, max_nfev=30, tol=1e-8) for s in (a, b))
    # refitted from the pair's start the single reaches the truth (noise 0.05 on 2000
    # samples of a unit sine: standard error of a ≈ 0.002, 0.01 is 5 SE) ...
    assert abs(a.result.values["a"] - 1.5) < 0.01
    # ... and b no longer pays for itself
    assert not _partners_pay(pair, (a, b))


def test_pair_with_both_effects_still_pays():
    problem = _problem(a=1.5, b=0.8)
    null, (a, b, pair) = _candidates(problem, a_single=0.75)
    a, b = (_converge_single(problem, s, pair, (), null, max_nfev=30, tol=1e-8) for s in (a, b))
    assert _partners_pay(pair, (a, b))


def test_forward_selection_pairs_a_masked_effect_with_the_best_single():
    """y = a f₁ + a b f₂: b alone (a at its base 0) does nothing and ranks last among the
    singles, below two distractors that each fit half of the f₂ term. Pairing only the best
    singles fits a with the distractors; forward selection pairs a with b and names it."""
    f3 = np.sin(2 * np.pi * 5.3 * T_S)
    rng = np.random.default_rng(11)

    def spec(name: str) -> ParamSpec:
        return ParamSpec(name, -10.0, 10.0, 1.0, (0.5, 2.0), "toy")

    library = tuple(Effect(f"{n}_effect", ("toy",), (spec(n),), n) for n in "abcd")

    def predict(v: dict[str, float]) -> np.ndarray:
        return v["a"] * F1 + v["a"] * v["b"] * F2 + v["c"] * (F2 + f3) + v["d"] * (F2 - f3)

    problem = Problem(
        kind="toy",
        base=dict.fromkeys("abcd", 0.0),
        t=T_S,
        y=1.5 * F1 + 1.5 * 0.8 * F2 + rng.normal(0.0, 0.05, T_S.size),
        channel=np.zeros(T_S.size, int),
        predict=predict,
        bias_fraction=0.01,
        drift_fraction=0.01,
    )
    outcome = search(
        problem,
        library,
        lambda eff: [{eff.params[0].name: 1.25}],
        (),
        all_pairs=False,
        n_pair_finalists=2,
    )
    singles = sorted(
        (c for c in outcome.candidates if "+" not in c.name), key=lambda c: c.delta_bic
    )
    assert [c.name for c in singles] == ["a_effect", "c_effect", "d_effect", "b_effect"]
    assert outcome.verdict == "explained"
    assert outcome.chosen.name == "a_effect+b_effect"
    # standard error of a, b ≈ 0.002 (noise 0.05, 2000 samples): 0.01 is 5 SE
    assert abs(outcome.chosen.result.values["a"] - 1.5) < 0.01
    assert abs(outcome.chosen.result.values["b"] - 0.8) < 0.01


SIGMA = 0.05
#: a sine of 0.3 σ RMS: below the 0.52 σ the noise estimate resolves on 2000 samples
#: (search.noise_resolution)
G_AMPLITUDE = np.sqrt(2) * 0.3 * SIGMA
G_SHAPE = np.sin(2 * np.pi * 0.3 * T_S)


def _below_resolution_outcome(b_direction: np.ndarray, sigma_read: float = SIGMA):
    """A structured residual G_AMPLITUDE · G_SHAPE below the noise-estimate resolution,
    which effect a reproduces exactly. The noise level is given (``sigma_read``, default
    the true σ, not estimated), so the closure is exact and only the rival rule acts."""
    rng = np.random.default_rng(5)
    sigma = SIGMA
    g = G_AMPLITUDE * G_SHAPE
    library = (A, B)
    problem = Problem(
        kind="toy",
        base={"a": 0.0, "b": 0.0},
        t=T_S,
        y=g + rng.normal(0.0, sigma, T_S.size),
        channel=np.zeros(T_S.size, int),
        predict=lambda v: v["a"] * g + v["b"] * b_direction,
        bias_fraction=0.0,
        drift_fraction=0.0,
        sigma=np.array([sigma_read]),
    )
    return search(problem, library, lambda eff: [{eff.params[0].name: 1.0}], ())


def test_below_resolution_gap_named_only_when_one_effect_has_its_signature():
    outcome = _below_resolution_outcome(np.cos(2 * np.pi * 4.3 * T_S))  # b: another shape
    assert outcome.verdict == "explained" and outcome.chosen.name == "a_effect"


def test_no_gap_is_nothing_missing_whatever_delta_bic_says():
    """The same record with the noise read 1.5 × too high (as above a closed-loop drive's
    band, where the controller's response to encoder steps adds to the sensor's noise): the
    base model's mean square, 1.09 σ², is below the σ̂² = 2.25 σ² read, so its gap is 0.
    Effect a still pays by ΔBIC, but a gap of 0 has no share to close (before: 0/0 counted
    as all of it, and a was named beside a gap of 0)."""
    outcome = _below_resolution_outcome(np.cos(2 * np.pi * 4.3 * T_S), sigma_read=1.5 * SIGMA)
    assert outcome.gap_before == 0.0
    assert outcome.verdict == "nothing_missing"
    assert "a_effect passed ΔBIC" in outcome.notes[0] and "(gap 0)" in outcome.notes[0]


def test_below_resolution_gap_absorbed_by_two_effects_is_nothing_missing():
    # b's shape is a's with 2 % of another shape mixed in: both absorb the residual about
    # equally (ΔBIC within the margin), as any parameter absorbs a small simulator mismatch
    g_like = G_SHAPE + 0.02 * np.cos(2 * np.pi * 4.3 * T_S)
    outcome = _below_resolution_outcome(G_AMPLITUDE * g_like)
    assert outcome.verdict == "nothing_missing"
    assert "nearly as well" in outcome.notes[0]


def _unpaid_outcome(residual: np.ndarray, noise_above_band: bool = False):
    """Base model y₀ = sin(2π·5 t); the record is y₀ + ``residual`` + white noise, which the
    only effect (a 3.1 Hz cosine, orthogonal to it) cannot absorb: no candidate pays.
    ``noise_above_band``: the noise level is given (its true value), as a kind that reads
    it above the record's band states it."""
    rng = np.random.default_rng(9)
    base = np.sin(2 * np.pi * 5.0 * T_S)
    given = {"sigma": np.array([0.005]), "noise_above_band": True} if noise_above_band else {}
    problem = Problem(
        kind="toy",
        base={"b": 0.0},
        t=T_S,
        y=base + residual + rng.normal(0.0, 0.005, T_S.size),
        channel=np.zeros(T_S.size, int),
        predict=lambda v: base + v["b"] * F2,
        bias_fraction=0.0,
        drift_fraction=0.0,
        **given,
    )
    return search(problem, (B,), lambda eff: [{"b": 0.1}], ())


def test_slow_misfit_above_a_noise_read_above_the_band_is_not_nothing_missing():
    """A 0.3 Hz misfit of 7 × the noise has no structure at the dominant frequency: with a
    fourth-difference noise estimate it stays nothing_missing (coloured noise could be it);
    with the noise read above the record's band it is unexplained, as its note says."""
    misfit = 0.05 * np.sin(2 * np.pi * 0.3 * T_S)
    assert _unpaid_outcome(misfit).verdict == "nothing_missing"
    outcome = _unpaid_outcome(misfit, noise_above_band=True)
    assert outcome.verdict == "unexplained"
    assert "estimated above the record's band" in outcome.notes[0]
    assert _unpaid_outcome(0.0 * T_S, noise_above_band=True).verdict == "nothing_missing"


def test_residual_far_above_the_noise_at_the_dominant_frequency_is_not_nothing_missing():
    """A motion at 5.2 Hz against a 5 Hz model (a stiffness drifting during the record
    leaves such a beat): 7 × the noise, structured at f0 — unexplained, with the reason."""
    outcome = _unpaid_outcome(0.05 * np.sin(2 * np.pi * 5.2 * T_S))
    assert outcome.verdict == "unexplained"
    assert "not nothing_missing" in outcome.notes[0]
    assert "dominant frequency" in outcome.notes[0]


def test_coloured_noise_far_above_its_estimate_stays_nothing_missing():
    """AR(1) noise (ρ = 0.9, the negative controls' colour): the fourth-difference estimate
    sees a fraction of its variance, so its 'systematic' part is several σ̂, but it is
    smooth across the octave around f0 — no structure, nothing missing."""
    rng = np.random.default_rng(10)
    white = rng.normal(0.0, 0.02, T_S.size)
    coloured = np.empty_like(white)
    coloured[0] = white[0]
    for i in range(1, white.size):
        coloured[i] = 0.9 * coloured[i - 1] + np.sqrt(1 - 0.9**2) * white[i]
    outcome = _unpaid_outcome(coloured)
    assert outcome.verdict == "nothing_missing"


def _scored(name: str, effects: tuple[Effect, ...], dbic: float, objection: str = ""):
    null = evaluate(_problem(a=0.0, b=0.0), {}, 0)
    return Candidate(name, effects, null, dbic, 0.0, "missing_physics", objection=objection)


def test_an_implausible_best_blocks_a_plausible_rival_unless_it_degenerates_to_it():
    """An implausible fit that beats the plausible one by the ΔBIC margin leaves the gap
    unexplained — unless, where it is implausible, it is the plausible effect itself (a
    Stribeck curve the record never sees fall is a constant friction)."""
    a_like = Effect("a_curve", ("toy",), A.params, "a with a shape", degenerates_to="a_effect")
    other = Effect("c_effect", ("toy",), A.params, "c")
    plausible = _scored("a", (A,), -100.0)
    degenerate = _scored("a_curve", (a_like,), -100.0 - 4 * DELTA_BIC_MARGIN, "flat here")
    blocker = _scored("c", (other,), -100.0 - 4 * DELTA_BIC_MARGIN, "too large")
    chosen, notes = _plausible_best([degenerate, plausible])
    assert chosen is plausible and "within the record it is a" in notes[0]
    assert _plausible_best([blocker, plausible]) is None
    pair_form = _scored("a_curve+b", (a_like, B), -200.0, "flat here")
    pair = _scored("a+b", (A, B), -150.0)
    assert _plausible_best([pair_form, pair])[0] is pair
    assert _plausible_best([pair_form, plausible]) is None  # degenerates to a+b, not to a

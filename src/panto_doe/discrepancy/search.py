"""Fit every candidate effect, score it, and decide the verdict.

Decision rule, with the margins derived from principle rather than tuned on our own data:

1. "Nothing missing" is the base model with the sensor nuisance (and the allowed refits)
   fitted. Each candidate adds its own parameters and is fitted by least squares from seeds
   derived from the measured fingerprint plus a few fixed starts (multi-start; end stops
   have local minima).
2. Evidence: ΔBIC in effective samples (fitting.delta_bic). A candidate must reach
   ``ΔBIC ≤ −10`` ("very strong", posterior odds > 150:1, Kass & Raftery 1995).
3. Held-back segments: the record is cut into ten blocks; the candidate and the null are
   refitted on the even blocks and must predict the odd blocks better (lower RSS).
4. Pairs are sought when the best single leaves structure: a resolvable systematic
   residual (see 5) or a residual that is not white (fewer than half its samples
   effective) — a small second effect may hide in the sensor drift or in the first
   effect's estimate and leave no variance excess above the noise (friction's ±F step over
   one loading cycle is 75 % a linear drift). Where the comparison filters the record
   (inverse dynamics), "white" is measured against the share the noise alone has through
   that filter (``Problem.white_n_eff_share``). On the rigs every pair of library effects is
   fitted; on line tests, where an evaluation is a full-model run, forward selection: the
   best single with every other effect, and the pairs among the two best singles (three
   when the best closes less than 80 % of the gap). Pairs are
   fitted from the singles' estimates and from the fingerprint seeds. Each partner must
   pay for itself: a pair ``a+b`` is ranked only when it beats each of its two singles by
   ΔBIC ≤ −10 (effective samples), the singles being first refitted from the pair's own
   estimate of their parameters (a single kept when that fit is better) — so a pair never
   wins on a single that did not converge, only on what the second effect adds. A pair is
   named when it is then the best candidate. On line tests a pair is first screened by
   the same rule at one Gauss–Newton step (``screen_pairs``, :func:`_linearised_pair`):
   evaluated at the singles' estimates combined (its fit's first start), its residual
   moved along the Jacobian of its parameters (the partner's differenced there, where it
   acts beside the other), and fitted only when that linearised pair lets each partner
   pay; otherwise it is not ranked, like a fitted pair whose partner does not pay. Its
   limit: a pair whose gain lies beyond the linear range of its parameters about that
   start is not fitted.
5. Unexplained: the systematic gap (RMS of the residual above the white-noise level) must
   shrink by ≥ 80 % — the success criterion — or the best candidate is not named
   and the verdict is ``unexplained`` (with the fingerprint) — unless what is left is below
   the resolution of the noise estimate itself (:func:`noise_resolution`): a gap that small
   cannot be called unclosed. Where the model is driven by a measured input
   (output_error), the expected response to the input's noise is no gap a model could
   close, and the share is measured without it (:func:`_named_closure`). When the gap was
   below that resolution to begin with, the verdict is ``nothing_missing`` unless the
   candidate closes ≥ 80 % of it (the plain share) and beats every
   candidate of other effects by ΔBIC ≤ −10: its ΔBIC then rests on differences the noise
   estimate cannot tell from noise, and only a signature specific to one effect says which
   (:func:`_unresolved_gap_objection`). A gap of 0 (the base model's residual no larger
   than the white-noise level) has no share to close: ``nothing_missing``, whatever ΔBIC
   says: the share closed would be 0/0, and a candidate fitting what the noise estimate
   calls noise is no missing effect.
6. Never "nothing missing" for a residual far above the noise: when no candidate pays (or
   the best fails the held-back check) but the base model's systematic residual is above
   the resolution of the noise estimate and not white at the record's dominant frequency,
   the verdict is ``unexplained`` with that reason (:func:`_structured_gap`). ΔBIC counts
   effective samples, and a residual with strong structure has few of them, so a large
   misfit that no library effect removes can fail to pay although something is missing
   (a stiffness drifting during a free decay: 13–29 × the noise). Coloured noise, which the
   fourth-difference estimate under-reads, is smooth across the octave around f0 and keeps
   ``nothing_missing``. Not applied when the model is driven by a measured input
   (``Problem.measured_input``, output_error): the response to the input's noise peaks at
   the resonance by construction (at 500 Hz it alone is 1.1 × the position noise on the
   driven generator's records), so structure there is no evidence of a missing effect.

References
----------
R. E. Kass, A. E. Raftery, "Bayes factors", J. Am. Stat. Assoc. 90 (1995) 773–795.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from panto_doe.discrepancy.case import DEFAULT_TOLERANCE
from panto_doe.discrepancy.effects import DRIFT, MEASUREMENT, Effect, ParamSpec, category
from panto_doe.discrepancy.fitting import (
    FitResult,
    Problem,
    delta_bic,
    effective_sample_size,
    evaluate,
    fit,
)
from panto_doe.discrepancy.plausibility import structure_at_dominant_frequency

DELTA_BIC_MARGIN = 10.0
MIN_SYSTEMATIC_CLOSURE = 0.8


def noise_resolution(n: int) -> float:
    """Smallest systematic RMS (in units of σ̂) the noise estimate can resolve on n samples.

    The MAD estimate of σ from overlapping fourth differences has a relative standard
    error of about √(4/n) (MAD efficiency 37 %, overlap ≈ ×3); three standard errors in σ̂
    are 6√(4/n) in σ̂², hence a systematic RMS of √(6√(4/n)) σ (0.52 σ at n = 2000).
    """
    return float(np.sqrt(6.0 * np.sqrt(4.0 / max(n, 1))))


N_PAIR_FINALISTS = 3
#: A residual with fewer effective samples than this share of its samples (integrated
#: autocorrelation time > 2; white noise gives ≈ 1) still has structure to model.
STRUCTURED_NEFF_SHARE = 0.5
MAX_PAIR_STARTS = 40


@dataclass
class Candidate:
    """One scored candidate (single effect or pair)."""

    name: str
    effects: tuple[Effect, ...]
    result: FitResult
    delta_bic: float
    gap_after: float
    category: str
    held_back_ratio: float | None = None
    #: why its fitted values are physically implausible ("" when they are plausible)
    objection: str = ""
    #: base values changed within their declared accuracy, reported beside the named effect
    drift: dict = field(default_factory=dict)


@dataclass
class SearchOutcome:
    """Verdict, the null fit, all candidates, and the chosen one (or None)."""

    verdict: str
    null: FitResult
    candidates: list[Candidate]
    chosen: Candidate | None
    gap_before: float
    systematic_closure: float | None
    notes: list[str] = field(default_factory=list)


def nrmse(problem: Problem, result: FitResult) -> float:
    """Gap: RMS of the model error over the range of the measurement (NRMSE).

    The model error is measured − model with the sensor bias and drift removed (within the
    declared accuracy, the same for every model); its mean square, less the white-noise
    variance σ̂² no model can remove, estimates the mean square of (true signal − model):
    ``√max(RSS/n − σ̂², 0) / range(y)``. The raw NRMSE (noise and sensor error left in) is
    :func:`raw_nrmse`; it cannot fall below ≈ σ̂ / range, so its shrink measures the
    signal-to-noise ratio of the test as much as the model.
    """
    return systematic(problem, result) / max(float(np.ptp(problem.y)), 1e-12)


def raw_nrmse(problem: Problem, result: FitResult) -> float:
    """RMS of measured − model (nothing removed) over the range of the measurement."""
    return result.raw_rms / max(float(np.ptp(problem.y)), 1e-12)


def _noise(problem: Problem) -> float:
    return float(np.sqrt(np.mean(problem.sigma**2)))


def systematic(problem: Problem, result: FitResult) -> float:
    """RMS of the residual (sensor bias and drift removed) above the white-noise level."""
    return float(np.sqrt(max(result.rss / result.n - _noise(problem) ** 2, 0.0)))


def _specs(effects: tuple[Effect, ...], refit: tuple[ParamSpec, ...]) -> list[ParamSpec]:
    own = [p for e in effects for p in e.params]
    names = {p.name for p in own}
    return own + [p for p in refit if p.name not in names]


def _starts(specs: list[ParamSpec], seeds: list[dict[str, float]], base: dict[str, float]):
    """Start dicts: the base model itself (so a fit never ends worse than nothing missing)
    and each seed, missing names filled from the base model."""
    starts = [{s.name: base.get(s.name, s.scale) for s in specs}]
    for seed in seeds:
        starts.append({s.name: seed.get(s.name, base.get(s.name, s.scale)) for s in specs})
    return starts


def _held_back(
    problem: Problem, specs, start, null_specs, null_start, max_nfev: int, tol: float
) -> float:
    train = problem.block % 2 == 0
    test = ~train
    cand = fit(problem, specs, [start], mask=train, max_nfev=max_nfev, tol=tol)
    null = fit(problem, null_specs, [null_start], mask=train, max_nfev=max_nfev, tol=tol)
    c = evaluate(problem, cand.values, cand.k, mask=test)
    n = evaluate(problem, null.values, null.k, mask=test)
    return float(c.rss / n.rss)


def _pair_pool(
    singles: list[Candidate], all_pairs: bool, n_final: int
) -> list[tuple[Candidate, Candidate]]:
    """The pairs to fit, from the singles ranked best first.

    Every pair when ``all_pairs`` (rigs: the two effects bias each other's singles);
    otherwise forward selection — the best single with every other effect — and the pairs
    among the ``n_final`` best singles. A partner whose effect alone is masked by the
    other's (a dropper term beside missing catenary damping fits to nearly nothing alone)
    ranks anywhere among the singles, so it is only found by pairing it with the best.

    The measurement chain enters pairs through its best element only (the chain's effects
    are near-alternative descriptions of one lag, and one names the sensor), and only with
    the ``n_final`` best physical singles: a sensor beside a physical effect.
    """
    finite = [c for c in singles if np.isfinite(c.delta_bic)]
    pool = [c for c in finite if c.category != MEASUREMENT]
    if all_pairs:
        chosen = list(itertools.combinations(pool, 2))
    else:
        chosen = list(itertools.combinations(pool[:n_final], 2))
        chosen += [(pool[0], c) for c in pool[n_final:]]
    sensors = [c for c in finite if c.category == MEASUREMENT]
    return chosen + [(sensors[0], c) for c in pool[:n_final] if sensors]


def _partners_pay(pair: Candidate, partners: tuple[Candidate, Candidate]) -> bool:
    """Each partner pays for itself: the pair beats each single by the ΔBIC margin."""
    return all(delta_bic(pair.result, s.result) <= -DELTA_BIC_MARGIN for s in partners)


@dataclass(frozen=True)
class Settings:
    """How the search fits: ``max_nfev`` and ``tol`` of each fit (fitting.fit), every pair
    or forward selection (``all_pairs``), finalists of forward selection, and whether a
    pair is fitted only where its linearised fit says it can pay (``screen_pairs``,
    :func:`_linearised_pair`)."""

    max_nfev: int = 30
    all_pairs: bool = True
    n_pair_finalists: int = N_PAIR_FINALISTS
    tol: float = 1e-8
    screen_pairs: bool = False


def _candidate(problem: Problem, name, effects, result: FitResult, null: FitResult, cat: str):
    return Candidate(name, effects, result, delta_bic(result, null), nrmse(problem, result), cat)


def _converge_single(
    problem: Problem,
    single: Candidate,
    pair: Candidate,
    refit: tuple[ParamSpec, ...],
    null: FitResult,
    max_nfev: int,
    tol: float,
) -> Candidate:
    """The single refitted from the pair's estimate of its parameters, when that is better.

    A pair's fit starts from several combinations and may converge where the single did
    not; the pair's estimate of the single's own parameters is then the better start.
    Returns a new candidate (or ``single`` itself when the refit is not better).
    """
    specs = _specs(single.effects, refit)
    start = {s.name: pair.result.values[s.name] for s in specs}
    res = fit(problem, specs, [start], max_nfev=max_nfev, tol=tol)
    if res.rss >= single.result.rss:
        return single
    return dataclasses.replace(
        single, result=res, delta_bic=delta_bic(res, null), gap_after=nrmse(problem, res)
    )


def _fit_singles(problem, library, seeds_of, refit, null, opt: Settings) -> list[Candidate]:
    """Every effect of the library fitted alone (with the refits), best first."""
    out = []
    for eff in library:
        specs = _specs((eff,), refit)
        starts = _starts(specs, [*seeds_of(eff), *eff.seeds], problem.base)
        res = fit(problem, specs, starts, max_nfev=opt.max_nfev, tol=opt.tol)
        out.append(_candidate(problem, eff.name, (eff,), res, null, category(eff, problem.base)))
    return sorted(out, key=lambda c: c.delta_bic)


def _fit_pair(problem, a, b, seeds_of, refit, null_start, null, opt: Settings) -> Candidate:
    """A pair fitted from each single's estimate and seeds combined with the other's (every
    combination costs one evaluation, the fit descends from the best two)."""
    effs = a.effects + b.effects
    specs = _specs(effs, refit)
    own_a = [a.result.values, *seeds_of(a.effects[0]), *a.effects[0].seeds]
    own_b = [b.result.values, *seeds_of(b.effects[0]), *b.effects[0].seeds]
    combos = [{**null_start, **sa, **sb} for sa in own_a for sb in own_b]
    starts = _starts(specs, combos[:MAX_PAIR_STARTS], problem.base)
    res = fit(problem, specs, starts, max_nfev=opt.max_nfev, tol=opt.tol)
    cat = "+".join(sorted({a.category, b.category}))
    return _candidate(problem, f"{a.name}+{b.name}", effs, res, null, cat)


#: Forward-difference step of :func:`_linearised_pair`, in units of a parameter's scale:
#: the fits' own finite-difference step (fitting.fit).
LINEARISED_STEP = 1e-3


def _linearised_pair(problem: Problem, a: Candidate, b: Candidate, refit, null_start):
    """The pair ``a+b`` as a Gauss–Newton step from its fit's first start predicts it.

    The pair is evaluated at the singles' estimates combined (that start), and its residual
    there is moved along the Jacobian of the pair's parameters: ``b``'s own parameters
    differenced forward at that start (b may act only beside a: a masked partner), ``a``'s
    and the refits' the columns ``a``'s own fit ended with (``FitResult.jacobian``; every
    column differenced when it has none) — the least-squares optimum of the residual linear
    in the pair's parameters, their bounds ignored (which can only lower the predicted sum
    of squares). 1 + (b's parameters) evaluations. Its effective samples are the predicted
    residual's. Returns the candidate with that predicted result (ΔBIC not set).
    """
    effs = a.effects + b.effects
    specs = _specs(effs, refit)
    start = _starts(specs, [{**null_start, **a.result.values, **b.result.values}], problem.base)
    at = evaluate(problem, start[1], len(specs))
    sigma = problem.sample_sigma()
    weighted = at.residual / sigma
    own_b = {p.name for p in b.effects[0].params}
    jac_a = a.result.jacobian
    kept = {} if jac_a is None else dict(zip(a.result.values, jac_a.T, strict=True))
    columns = []
    for spec in specs:
        if spec.name in kept and spec.name not in own_b:
            columns.append(kept[spec.name])
            continue
        value = start[1][spec.name]
        step = LINEARISED_STEP * spec.scale * max(1.0, abs(value) / spec.scale)
        step = step if value + step <= spec.upper else -step
        moved = evaluate(problem, {**start[1], spec.name: value + step}, len(specs))
        columns.append((moved.residual / sigma - weighted) / step)
    jac = np.column_stack(columns)
    residual = (weighted - jac @ np.linalg.lstsq(jac, weighted, rcond=None)[0]) * sigma
    n_eff = sum(
        effective_sample_size(residual[problem.channel == c]) for c in np.unique(problem.channel)
    )
    predicted = dataclasses.replace(
        at, rss=float(residual @ residual), n_eff=n_eff, residual=residual, jacobian=None
    )
    cat = "+".join(sorted({a.category, b.category}))
    return Candidate(f"{a.name}+{b.name}", effs, predicted, np.nan, np.nan, cat)


def _fit_pairs(problem, singles, seeds_of, refit, null_start, null, opt: Settings):
    """Pairs of the pool (:func:`_pair_pool`), each ranked only when each partner pays for
    itself against the final singles (a single is refitted from a paying pair's estimate,
    :func:`_converge_single`). Returns (singles, pairs), new candidates, inputs untouched.
    """
    n_final = opt.n_pair_finalists + (
        1 if _closure(problem, null, singles[0].result) < MIN_SYSTEMATIC_CLOSURE else 0
    )
    current = {c.name: c for c in singles}
    fitted, screened = [], []
    for a, b in _pair_pool(singles, opt.all_pairs, n_final):
        partners = (current[a.name], current[b.name])
        if opt.screen_pairs:
            predicted = _linearised_pair(problem, *partners, refit, null_start)
            if not _partners_pay(predicted, partners):
                screened.append(predicted)  # not ranked, as a pair whose partner does not pay
                continue
        pair = _fit_pair(problem, *partners, seeds_of, refit, null_start, null, opt)
        if _partners_pay(pair, (current[a.name], current[b.name])):
            for name in (a.name, b.name):
                current[name] = _converge_single(
                    problem, current[name], pair, refit, null, opt.max_nfev, opt.tol
                )
        fitted.append((pair, a.name, b.name))
    pairs = [
        p
        if _partners_pay(p, (current[x], current[y]))
        else dataclasses.replace(
            p,
            delta_bic=float("nan"),  # a partner does not pay for itself: not ranked
        )
        for p, x, y in fitted
    ]
    return sorted(current.values(), key=lambda c: c.delta_bic), pairs + screened


def _closure(problem: Problem, null: FitResult, result: FitResult) -> float:
    """Share of the null's systematic residual a fit removes."""
    return 1.0 - systematic(problem, result) / max(systematic(problem, null), 1e-300)


def _named_closure(
    problem: Problem,
    null: FitResult,
    best: FitResult,
    response: tuple[np.ndarray, np.ndarray] | None,
) -> tuple[float, str]:
    """(share of the systematic gap the best candidate closes, for rule 5; a note, or "").

    Where the model is driven by a measured input, ``response`` (``Problem.input_noise`` of
    the candidate's values: a realisation δu of the input's noise and the model's response
    δy) says what part of every model's residual the input's noise alone leaves: its mean
    square ``e = mean((δy − mean δy)²)`` (demeaned: a constant the force bias absorbs).
    Fourth differences do not see it (it lies in the motion's band), so it counts as
    systematic gap in the null and in the candidate alike, and no model closes it (at
    500 Hz on the driven generator's preload records it was 99 % of what the true effect,
    fitted, left). The share is then ``1 − √((B − e)/(N − e))`` of the null's and the
    candidate's systematic mean squares N and B — the gap a model could close — and the
    larger of that and the plain share is used: with e ≥ 0 and B ≤ N it is never smaller,
    so this only relaxes rule 5 for a candidate that has already passed ΔBIC and the
    held-back check: the verdict can move from ``unexplained`` to ``explained``, never to
    or from ``nothing_missing`` (controls cannot change). When ``N ≤ e`` there is no gap a
    model could close and the plain share stands. Realisation scatter of ``e`` and of the
    record's own noise response (one draw each of a band-limited process) enters B − e in
    both directions; the few fitted parameters absorb a share ≈ k/n_eff of e, negligible
    beside the 4 % of N − e the 80 % rule leaves in power.
    """
    plain = _closure(problem, null, best)
    if response is None:
        return plain, ""
    dy = np.asarray(response[1], float)
    e = float(np.mean((dy - np.mean(dy)) ** 2))
    closable = systematic(problem, null) ** 2 - e
    if closable <= 0.0:
        return plain, ""
    left = max(systematic(problem, best) ** 2 - e, 0.0)
    closed = max(plain, 1.0 - float(np.sqrt(left / closable)))
    note = (
        f"closes {closed:.0%} of the systematic gap a model could close (needs "
        f"{MIN_SYSTEMATIC_CLOSURE:.0%}; {plain:.0%} of the whole): the expected response to "
        f"the measured input's noise, RMS {np.sqrt(e) / _noise(problem):.2f} × the white-noise "
        "level, removed from the base model's and the candidate's"
    )
    return closed, note


def _unresolved_gap_objection(best: Candidate, ranked: list[Candidate], closed: float) -> str:
    """Why a candidate for a gap below the noise-estimate resolution is not named, or "".

    Below that resolution the candidate must close ≥ 80 % of the gap and beat every
    plausible candidate of other effects by the ΔBIC margin: an effect that is really
    missing leaves a signature no other effect has, whereas a tiny model–simulator mismatch
    is absorbed about equally by any parameter (measured: a white control whose six best
    effects, from C + 0.07 % to K − 0.006 %, lay between ΔBIC −30 and −25; another whose
    best closed 11 %).
    """
    if closed < MIN_SYSTEMATIC_CLOSURE:
        return f"closes {closed:.0%} of a gap that is below the resolution of the noise estimate"
    own = {e.name for e in best.effects}
    # a rival with implausible values (plausibility.py) is no other explanation
    rivals = [c for c in ranked if not own & {e.name for e in c.effects} and not c.objection]
    if rivals and rivals[0].delta_bic - best.delta_bic < DELTA_BIC_MARGIN:
        return (
            f"{rivals[0].name} explains the gap, which is below the resolution of the noise "
            f"estimate, nearly as well (ΔBIC {rivals[0].delta_bic:.1f} against "
            f"{best.delta_bic:.1f})"
        )
    return ""


def _seek_pairs(problem: Problem, best: FitResult) -> bool:
    """Structure left by the best single: a resolvable systematic residual, or one that is
    not white (τ_int > 2 × the noise's own, ``Problem.white_n_eff_share``: a filtered
    comparison's noise is itself correlated) even when its variance excess is below what
    the noise estimate resolves."""
    floor = noise_resolution(problem.y.size) * _noise(problem)
    white = STRUCTURED_NEFF_SHARE * problem.white_n_eff_share
    return systematic(problem, best) > floor or best.n_eff < white * best.n


def _is_physical(c: Candidate) -> bool:
    return any(e.change != MEASUREMENT for e in c.effects)


def _with_objection(c: Candidate, plausible: Callable[[dict[str, float]], str]) -> Candidate:
    """The candidate with the reason its fitted values are implausible (physical ones)."""
    why = plausible(c.result.values) if _is_physical(c) else ""
    return dataclasses.replace(c, objection=why) if why else c


def _drift_partner(c: Candidate, base: dict[str, float], tolerance: dict[str, float]):
    """A pair whose one partner changes a declared value within its declared accuracy — a
    base value (a ``drift`` effect, :data:`DEFAULT_TOLERANCE` unless the experiment file
    says) or the sensor's gain (the sensor's declared accuracy) — the other effect, named,
    with that change reported as ``drift`` beside it (None otherwise). A small difference
    between two simulators of one rig is absorbed by such a change; it is no second effect.
    """
    if len(c.effects) != 2:
        return None

    def declared(p: ParamSpec) -> float:
        return base.get(p.name, p.off)

    def within(p: ParamSpec) -> bool:
        tol = tolerance.get(p.name, DEFAULT_TOLERANCE)
        b = declared(p)
        return b != 0.0 and abs(c.result.values[p.name] - b) <= tol * abs(b)

    small = [
        e for e in c.effects if e.change in (DRIFT, MEASUREMENT) and all(map(within, e.params))
    ]
    if len(small) != 1:
        return None
    named = next(e for e in c.effects if e is not small[0])
    changes = {
        p.name: {
            "base": declared(p),
            "fitted": c.result.values[p.name],
            "relative_change": c.result.values[p.name] / declared(p) - 1.0,
            "tolerance": tolerance.get(p.name, DEFAULT_TOLERANCE),
        }
        for p in small[0].params
    }
    return dataclasses.replace(c, name=named.name, category=category(named, base), drift=changes)


def search(
    problem: Problem,
    library: tuple[Effect, ...],
    seeds_of: Callable[[Effect], list[dict[str, float]]],
    refit: tuple[ParamSpec, ...],
    max_nfev: int = 30,
    all_pairs: bool = True,
    n_pair_finalists: int = N_PAIR_FINALISTS,
    tol: float = 1e-8,
    plausible: Callable[[dict[str, float]], str] = lambda values: "",
    tolerance: dict[str, float] | None = None,
    screen_pairs: bool = False,
) -> SearchOutcome:
    """Run the decision rule of the module docstring on one problem.

    ``seeds_of(effect)`` returns start dicts for the effect's parameters (added to the
    effect's own :attr:`Effect.seeds`); ``max_nfev`` bounds each fit and ``tol`` is its
    relative tolerance (fitting.fit); ``all_pairs`` fits every pair of singles when pairs
    are sought, not only those of forward selection (:func:`_pair_pool`; line tests, where
    one evaluation is a full-model run, switch it off). ``plausible(values)`` says why
    fitted values are physically implausible (or ""); ``tolerance`` is the declared
    accuracy of base values (:func:`_drift_partner`); ``screen_pairs`` fits a pair only
    where its linearised fit says each partner can pay (:func:`_linearised_pair`; line
    tests).
    """
    opt = Settings(max_nfev, all_pairs, n_pair_finalists, tol, screen_pairs)
    null_start = {p.name: problem.base[p.name] for p in refit}
    null = fit(problem, list(refit), [null_start], max_nfev=max_nfev, tol=tol)
    singles = _fit_singles(problem, library, seeds_of, refit, null, opt)
    pairs: list[Candidate] = []
    if _seek_pairs(problem, singles[0].result):
        singles, pairs = _fit_pairs(problem, singles, seeds_of, refit, null_start, null, opt)
    candidates = [_with_objection(c, plausible) for c in singles + pairs]
    outcome = _decide(problem, null, candidates, refit, null_start, opt)
    if outcome.verdict == "explained":
        named = _drift_partner(outcome.chosen, problem.base, tolerance or {})
        if named is not None:
            outcome = dataclasses.replace(outcome, chosen=named)
    return outcome


def _structured_gap(problem: Problem, null: FitResult) -> str:
    """Why the base model's residual is no "nothing missing", or "": its systematic part is
    above the resolution of the noise estimate and it is not white at the record's dominant
    frequency (:func:`structure_at_dominant_frequency`, first channel) — a deterministic
    misfit of the motion itself, which coloured sensor noise, smooth across the octave
    around f0, does not have."""
    if problem.measured_input:  # the input noise's response is structured (rule 6)
        return ""
    noise = _noise(problem)
    before = systematic(problem, null)
    floor = noise_resolution(problem.y.size) * noise
    first = problem.channel == problem.channel[0]
    if before <= floor:
        return ""
    if problem.noise_above_band:  # no in-band residual entered the noise estimate
        return (
            f"not nothing_missing: the base model's residual has a systematic part of "
            f"{before / noise:.1f} × the white-noise level estimated above the record's band "
            f"(resolution {floor / noise:.2f} ×), which no noise within the band explains"
        )
    why = structure_at_dominant_frequency(problem.t[first], null.residual[first], problem.y[first])
    if not why:
        return ""
    return (
        f"not nothing_missing: the base model's residual has a systematic part of "
        f"{before / noise:.1f} × the white-noise level (resolution {floor / noise:.2f} ×) and "
        f"{why}"
    )


def _ranked(candidates: list[Candidate]) -> list[Candidate]:
    """The scored candidates (finite ΔBIC), best first."""
    return sorted((c for c in candidates if np.isfinite(c.delta_bic)), key=lambda c: c.delta_bic)


def _nothing_missing(problem: Problem, null: FitResult, candidates, notes=None) -> SearchOutcome:
    """``nothing_missing`` — or ``unexplained`` with the reason and the best candidate
    reported, not named, when the base model's residual is far above the noise and
    structured (:func:`_structured_gap`): no candidate paid, yet something is missing."""
    notes = list(notes or [])
    why = _structured_gap(problem, null)
    if why:
        ranked = _ranked(candidates)
        best = ranked[0] if ranked else None
        closed = _closure(problem, null, best.result) if best else None
        return SearchOutcome(
            "unexplained", null, candidates, best, nrmse(problem, null), closed, [why, *notes]
        )
    sys_before = systematic(problem, null)
    if not notes and sys_before > _noise(problem):
        notes.append(
            f"no candidate pays, yet the residual has a systematic part of "
            f"{sys_before / _noise(problem):.1f} × the white-noise level: if the "
            "sensor noise is white, something outside the library is missing"
        )
    return SearchOutcome(
        "nothing_missing", null, candidates, None, nrmse(problem, null), None, notes
    )


def _plausible_best(ranked: list[Candidate]) -> tuple[Candidate, list[str]] | None:
    """The best candidate with plausible values, unless an implausible one beats it by the
    ΔBIC margin (the data then prefer a description no real mechanism has: None) — except
    an implausible one that degenerates to the plausible one where it is implausible
    (``Effect.degenerates_to``: the same mechanism with a parameter the record cannot fix)."""
    best = ranked[0]
    if not best.objection:
        return best, []
    alt = next((c for c in ranked if not c.objection), None)
    if alt is None:
        return None
    note = f"{best.name} set aside (implausible: {best.objection})"
    if _degenerate_form(best) == {e.name for e in alt.effects}:
        return alt, [f"{note}; within the record it is {alt.name}"]
    if alt.delta_bic - best.delta_bic >= DELTA_BIC_MARGIN:
        return None
    return alt, [note]


def _degenerate_form(c: Candidate) -> set[str]:
    """The effects ``c`` reduces to where its implausible effects degenerate."""
    return {e.degenerates_to or e.name for e in c.effects}


def _decide(problem, null, candidates, refit, null_start, opt: Settings) -> SearchOutcome:
    """The verdict from the scored candidates (module docstring, rules 2, 3, 5 and the
    plausibility checks of :mod:`panto_doe.discrepancy.plausibility`)."""
    ranked = _ranked(candidates)
    if not ranked or ranked[0].delta_bic > -DELTA_BIC_MARGIN:
        return _nothing_missing(problem, null, candidates)
    if systematic(problem, null) == 0.0:  # no gap: nothing a candidate could close
        why = "the base model's residual is no larger than the white-noise level (gap 0)"
        return _nothing_missing(
            problem, null, candidates, [f"{ranked[0].name} passed ΔBIC but {why}"]
        )
    gap_before = nrmse(problem, null)
    picked = _plausible_best(ranked)
    if picked is None:
        best = ranked[0]
        note = f"{best.name} fits best but is physically implausible: {best.objection}"
        closed = _closure(problem, null, best.result)
        return SearchOutcome("unexplained", null, candidates, best, gap_before, closed, [note])
    best, notes = picked
    ratio = _held_back(
        problem,
        _specs(best.effects, refit),
        best.result.values,
        list(refit),
        null_start,
        opt.max_nfev,
        opt.tol,
    )
    best = dataclasses.replace(best, held_back_ratio=ratio)
    candidates = [best if c.name == best.name else c for c in candidates]
    if ratio >= 1.0:
        return _nothing_missing(
            problem,
            null,
            candidates,
            [f"{best.name} passed ΔBIC but did not predict held-back blocks"],
        )
    floor = noise_resolution(problem.y.size) * _noise(problem)
    if systematic(problem, null) <= floor:
        # no resolvable gap to begin with: the evidence must also say which effect
        why = _unresolved_gap_objection(best, ranked, _closure(problem, null, best.result))
        if why:
            return _nothing_missing(
                problem, null, candidates, [f"{best.name} passed ΔBIC but {why}"]
            )
    response = problem.input_noise(best.result.values) if problem.input_noise else None
    closed, closure_note = _named_closure(problem, null, best.result, response)
    resolved = systematic(problem, best.result) <= floor
    verdict = "explained" if closed >= MIN_SYSTEMATIC_CLOSURE or resolved else "unexplained"
    if verdict == "explained" and _is_physical(best):
        why = structure_at_dominant_frequency(
            problem.t,
            best.result.residual,
            problem.y,
            base_residual=null.residual,
            max_left=1.0 - MIN_SYSTEMATIC_CLOSURE,
            input_response=response,
        )
        if why:
            verdict = "unexplained"
            notes.append(f"{best.name} is not named: {why}")
    if closure_note:
        notes.append(f"{best.name} {closure_note}")
    return SearchOutcome(verdict, null, candidates, best, gap_before, float(closed), notes)

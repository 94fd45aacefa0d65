"""95 % intervals, correlations and identifiability of a fit's parameters.

Asymptotic (sandwich) intervals at the optimum, for any problem of any kind: the residual
of :func:`panto_doe.discrepancy.fitting.evaluate` (sensor bias and drift projected out, as
in the fit) is differentiated by central differences in each fitted parameter, and

    Cov(θ̂) = A⁻¹ B A⁻¹,   A = GᵀG,   B = Σ_h w_h γ̂(h) Σ_t g_t g_{t+h}ᵀ,

per channel, G the Jacobian of the residual weighted as the fit weights it (1/σ̂ of each
channel), γ̂ the autocovariance of the weighted residual and w_h a Bartlett lag window
(:func:`lag_window`, as long as the slowest of the residual's and the parameters' scores'
correlations, :func:`meat`). For white noise B = σ² A and the interval is the textbook
``1.96 √diag(σ² A⁻¹)``; for a sensitivity constant in time (a bias) it is that interval
widened by √τ_int, τ_int the residual's integrated autocorrelation time — the effective
sample size of the ΔBIC (:func:`panto_doe.discrepancy.fitting.effective_sample_size`).
In between, each parameter is counted in the effective samples of its own sensitivity: a
parameter acting at the motion's frequencies is widened by the noise spectrum there, not
at zero frequency.

Why not a block bootstrap or a profile likelihood: both refit the model tens to hundreds of
times, and on a line test every evaluation is a full-model run; this needs 4k evaluations
for k parameters (:func:`jacobian`), a few per cent of a search.

A parameter is *not identifiable from this record* when its interval contains the value at
which its term is absent (``ParamSpec.off``: 0, a sensor gain 1; tested for the named
effect's parameters and the declared refits, not for the nuisance every model carries:
sensor bias, initial state), when it is correlated beyond :data:`MAX_CORRELATION` with
another fitted parameter *and* its own interval is wide (wider than :data:`NARROW_WIDTH` of
its value), or when its interval fills the fit's bounds (a direction the record does not
fix: a preload beside the force sensor's bias, one constant force). A narrow interval is
identified whatever its correlations: the marginal interval is the projection of the joint
confidence region, so a partner's freedom is already in it; such a correlation is reported
beside the interval (``correlated_with``), not as a failure.

References
----------
H. White, "A heteroskedasticity-consistent covariance matrix estimator", Econometrica 48
(1980) 817–838; W. K. Newey, K. D. West, "A simple, positive semi-definite,
heteroskedasticity and autocorrelation consistent covariance matrix", Econometrica 55 (1987)
703–708; L. Ljung, "System Identification", 2nd ed. (1999), §9.3.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass

import numpy as np

from panto_doe.discrepancy.effects import ParamSpec
from panto_doe.discrepancy.fitting import (
    FitResult,
    Problem,
    evaluate,
    initial_positive_lag,
)
from panto_doe.units import unit_of

#: Two-sided 95 % quantile of the normal distribution, scipy.stats.norm.ppf(0.975)
#: (asymptotic interval; written out: scipy.stats costs half a second to import).
Z95 = 1.959963984540054
#: A pair correlated beyond this is fixed by the record mostly as a combination of the two:
#: a parameter of such a pair is not identifiable unless its own interval is narrow
#: (:data:`NARROW_WIDTH`).
MAX_CORRELATION = 0.95
#: An interval (hi − lo) at most this share of |value| fixes the value on its own, however
#: the parameter correlates with others: the non-vacuous width of the coverage target (the
#: median 95 % width ≤ 20 % of the value, scripts/interval_coverage.py), i.e. the value
#: known to ±10 %.
NARROW_WIDTH = 0.2
#: First central-difference step as a share of max(scale, |value|): the fit's own step
#: (fitting.fit, diff_step 1e-3 of the scaled parameter) — smaller steps differentiate the
#: tabulated simulation's interpolation noise, so a finer one is taken only where this one
#: does not resolve the cost (:func:`jacobian`).
RELATIVE_STEP = 1e-3
#: Each refinement divides the step by this (central differences: the error ∝ step², so a
#: converged column changes by ≲ 1 % of its own error when refined).
STEP_REFINEMENT = 10
#: Two steps agree when their columns differ by at most this share of the finer one's
#: norm: the interval's width is set by the column, so it is then right to about this share
#: (a tenth of the coverage target's margin, z 1.96 against 1.64 for 95 % and 90 %).
RESOLVED_CHANGE = 0.02
#: Steps tried: the first and up to this many refinements (down to 10⁻⁵ of the scale).
MAX_REFINEMENTS = 2
#: Bartlett window length as a multiple of the lag where the correlation has died out
#: (Geyer's initial positive sequence of the residual's or a score's autocorrelation,
#: :func:`meat`): the window's weights are then ≥ 2/3 over the correlated lags (an AR(1) of
#: τ_int 19 is under-read by ≈ 4 % in variance).
WINDOW_PER_CORRELATION_LAG = 3
#: An eigenvalue of JᵀJ (scaled parameters) below this share of the largest is a direction
#: the record does not fix: its sensitivity is under 10⁻⁶ of the largest, the accuracy of
#: the central differences (step 10⁻³, error ∝ step²).
UNFIXED_EIGENVALUE = 1e-12
#: A parameter is involved in such a direction when its component there exceeds this.
UNFIXED_SHARE = 1e-3
#: Roles of a fitted parameter (:attr:`ParameterInterval.role`).
EFFECT, REFIT, NUISANCE = "effect", "refit", "nuisance"


@dataclass(frozen=True)
class ParameterInterval:
    """One fitted parameter with its 95 % interval and whether the record identifies it."""

    name: str
    value: float
    unit: str
    lo: float
    hi: float
    identifiable: bool
    #: "effect" (the named effect's), "refit" (a declared base value) or "nuisance" (fitted
    #: in every model by the kind: sensor bias and drift, initial state)
    role: str
    why: str = ""
    #: parameters correlated beyond :data:`MAX_CORRELATION` with this one whose correlation
    #: leaves this interval narrow (:data:`NARROW_WIDTH`): reported, not a failure
    correlated_with: tuple[str, ...] = ()

    def as_dict(self) -> dict:
        """The ``discrepancy.json`` entry: name, value, unit, ci95, identifiable (and why)."""
        out = {
            "name": self.name,
            "value": self.value,
            "unit": self.unit,
            "ci95": [self.lo, self.hi],
            "identifiable": self.identifiable,
            "role": self.role,
        }
        if self.why:
            out["why"] = self.why
        if self.correlated_with:
            out["correlated_with"] = list(self.correlated_with)
        return out


@dataclass(frozen=True)
class Uncertainty:
    """Intervals of every fitted parameter and their correlation matrix (same order)."""

    parameters: tuple[ParameterInterval, ...]
    correlation: np.ndarray


def lag_window(n: int, corr_lag: int) -> np.ndarray:
    """Bartlett weights w_h, h = 0 … H−1, H = :data:`WINDOW_PER_CORRELATION_LAG` × the
    correlation lag (where Geyer's initial positive sequence ends; H at most n/2); Bartlett
    keeps the estimate positive semi-definite."""
    length = int(min(WINDOW_PER_CORRELATION_LAG * corr_lag + 1, max(n // 2, 1)))
    return 1.0 - np.arange(length) / length


def _cross(a: np.ndarray, b: np.ndarray, length: int) -> np.ndarray:
    """Σ_t a_t b_{t+h} for h = 0 … length−1 (columns of a and b pairwise: shape (length,
    k, k)), by FFT."""
    n = a.shape[0]
    size = 1 << int(np.ceil(np.log2(2 * n)))
    fa, fb = np.fft.rfft(a, size, axis=0), np.fft.rfft(b, size, axis=0)
    prod = np.conj(fa)[:, :, None] * fb[:, None, :]
    return np.fft.irfft(prod, size, axis=0)[:length]


def meat(residual: np.ndarray, jac: np.ndarray) -> np.ndarray:
    """B = Σ_{|h|<H} w_h γ̂(h) Σ_t g_t g_{t+h}ᵀ of one channel (weighted residual and
    Jacobian, samples in rows), with the lag window of :func:`lag_window`.

    The window spans the correlation of every parameter's score g_j r: its length is set by
    the longest of the lags where the initial positive sequences of the residual's
    autocorrelation and of each score's, γ̂(h) Σ_t g_jt g_j,t+h, end. The residual's alone
    is too short where both oscillate — an output-error residual of a noisy force filtered
    by the resonance, a sensitivity at the motion's upper band (the driven mass): their
    pairs of lags turn negative within half a period while the product keeps its sign.
    """
    n, k = jac.shape
    r = residual - np.mean(residual)
    lags = max(n // 2, 1)
    gamma = _cross(r[:, None], r[:, None], lags)[:, 0, 0] / n
    s = _cross(jac, jac, lags)
    corr = [gamma, *(gamma * s[:, j, j] for j in range(k))]
    w = lag_window(n, max(initial_positive_lag(c / c[0]) for c in corr if c[0] > 0))
    out = w[0] * gamma[0] * s[0]
    for h in range(1, w.size):
        out = out + w[h] * gamma[h] * (s[h] + s[h].T)
    return out * n / max(n - k, 1)


def _column(
    problem: Problem, spec: ParamSpec, values: dict[str, float], h: float, k: int
) -> np.ndarray:
    """Central difference of the residual in ``spec`` over ±``h`` (one-sided at a bound)."""
    x = values[spec.name]
    up, down = min(x + h, spec.upper), max(x - h, spec.lower)
    r_up = evaluate(problem, {**values, spec.name: up}, k).residual
    r_down = evaluate(problem, {**values, spec.name: down}, k).residual
    return (r_up - r_down) / max(up - down, 1e-300)


def jacobian(problem: Problem, specs: Sequence[ParamSpec], values: dict[str, float]) -> np.ndarray:
    """∂(residual)/∂θ at ``values`` by central differences (one-sided at a bound), the
    residual that of :func:`evaluate` (sensor bias and drift projected out): n × k.

    The interval is the local linearisation of the cost, and a secant coarser than the
    cost's curvature is not its derivative: a free decay that ends resting beside its
    end-stop kink, where ±:data:`RELATIVE_STEP` of S is ±40 µm and the law rounds the kink
    over σ̂/5, about 1 µm (:func:`panto_doe.discrepancy.rig_problem.kink_smoothing_m`).
    Each column is therefore the secant of the largest step that agrees
    (:data:`RESOLVED_CHANGE`) with the secant of a :data:`STEP_REFINEMENT` times smaller
    one, trying :data:`RELATIVE_STEP` and up to :data:`MAX_REFINEMENTS` refinements; when
    no two agree — a cost that is rough at every step tried (stick–slip events, the
    tabulation's interpolation noise) — the first step's, the fit's own. A column resolved
    at the first step is what it was without the check. Cost: 4 evaluations per parameter,
    2 more for each step that does not agree.
    """
    cols = []
    for spec in specs:
        h = RELATIVE_STEP * max(spec.scale, abs(values[spec.name]))
        first = coarse = _column(problem, spec, values, h, len(specs))
        chosen = first
        for _ in range(MAX_REFINEMENTS):
            h /= STEP_REFINEMENT
            fine = _column(problem, spec, values, h, len(specs))
            if np.linalg.norm(coarse - fine) <= RESOLVED_CHANGE * np.linalg.norm(fine):
                chosen = coarse
                break
            coarse = fine
        cols.append(chosen)
    return np.column_stack(cols)


def covariance(
    problem: Problem, residual: np.ndarray, jac: np.ndarray, scale: np.ndarray
) -> np.ndarray:
    """Sandwich covariance A⁻¹ B A⁻¹ of the module docstring, channels independent.

    Computed in the parameters divided by ``scale`` (their typical sizes, as the fit scales
    them), so that the inverse is not set by the units (k3 in N/m³ beside a mass in kg). A
    direction the record does not fix (:data:`UNFIXED_EIGENVALUE` of A) gives every
    parameter it involves an infinite variance.
    """
    weight = 1.0 / problem.sample_sigma()
    r, g = residual * weight, jac * weight[:, None] * scale
    lam, vec = np.linalg.eigh(g.T @ g)
    fixed = lam > UNFIXED_EIGENVALUE * max(float(lam[-1]), 1e-300)
    inv = (vec[:, fixed] / lam[fixed]) @ vec[:, fixed].T
    filling = sum(
        meat(r[problem.channel == c], g[problem.channel == c]) for c in np.unique(problem.channel)
    )
    cov = (inv @ filling @ inv) * np.outer(scale, scale)
    unfixed = np.any(np.abs(vec[:, ~fixed]) > UNFIXED_SHARE, axis=1)
    bad = unfixed | ~(np.diag(cov) > 0.0)  # numerically negative: nothing is fixed either
    cov[bad, :] = cov[:, bad] = np.inf
    return cov


def _why_not(spec: ParamSpec, lo: float, hi: float, tested: bool, partners: list[str]) -> str:
    reasons = []
    if lo <= spec.lower and hi >= spec.upper:
        reasons.append("its 95 % interval fills the fit's bounds")
    elif tested and lo <= spec.off <= hi:
        reasons.append(f"its 95 % interval contains {spec.off:g} (the term absent)")
    if partners:
        reasons.append(
            f"correlated beyond {MAX_CORRELATION:g} with {', '.join(partners)} and its "
            f"interval wider than {NARROW_WIDTH:.0%} of its value"
        )
    return "; ".join(reasons)


def parameter_intervals(
    problem: Problem,
    specs: Sequence[ParamSpec],
    result: FitResult,
    units: dict[str, str],
    roles: dict[str, str],
) -> Uncertainty:
    """Intervals, correlations and identifiability of the fitted ``specs`` of ``result``.

    ``units`` and ``roles`` (:attr:`ParameterInterval.role`) by name; every role but
    "nuisance" has its interval checked against the value at which its term is absent
    (nuisance only by correlation). The intervals are clipped to the fit's bounds.
    """
    jac = jacobian(problem, specs, result.values)
    cov = covariance(problem, result.residual, jac, np.array([s.scale for s in specs]))
    sd = np.sqrt(np.diag(cov))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = np.nan_to_num(cov / np.outer(sd, sd))
    np.fill_diagonal(corr, 1.0)
    out = []
    for i, spec in enumerate(specs):
        value = result.values[spec.name]
        lo = max(value - Z95 * sd[i], spec.lower)
        hi = min(value + Z95 * sd[i], spec.upper)
        partners = [
            specs[j].name for j in range(len(specs)) if j != i and abs(corr[i, j]) > MAX_CORRELATION
        ]
        narrow = hi - lo <= NARROW_WIDTH * abs(value)
        role = roles[spec.name]
        why = _why_not(spec, lo, hi, role != NUISANCE, [] if narrow else partners)
        unit = units.get(spec.name, "")
        joint = tuple(partners) if narrow else ()
        out.append(ParameterInterval(spec.name, value, unit, lo, hi, not why, role, why, joint))
    return Uncertainty(tuple(out), corr)


#: How the intervals are computed, written beside them in ``discrepancy.json``.
METHOD = (
    "asymptotic sandwich A^-1 B A^-1 at the optimum: A = J'J of the residual's Jacobian "
    "(central differences), B with the residual's autocovariance under a Bartlett lag window "
    "(3 x the lag where its autocorrelation dies out); 95 % = estimate +- 1.96 sd, clipped to "
    "the fit's bounds; not identifiable: the interval holds the value where the term is "
    f"absent, fills the fit's bounds, or is wider than {NARROW_WIDTH:.0%} of the value and "
    f"correlated beyond {MAX_CORRELATION:g} with another parameter"
)


def summary_entries(
    problem: Problem,
    effects: Sequence,
    refit: Sequence[ParamSpec],
    result: FitResult,
    declared: Collection[str],
    units: dict[str, str],
) -> dict:
    """``parameters``, ``parameter_correlation`` and ``interval_method`` of
    ``discrepancy.json`` for the chosen explanation: its ``effects``' parameters and the
    ``refit`` specs, fitted in ``result``; the zero test (:func:`parameter_intervals`) for
    the effects' parameters and the ``declared`` refits (the other refits are the kind's
    nuisance)."""
    own = {p.name: p for e in effects for p in e.params}
    specs = [*own.values(), *(p for p in refit if p.name not in own)]
    roles = {
        s.name: EFFECT if s.name in own else REFIT if s.name in declared else NUISANCE
        for s in specs
    }
    units = {s.name: units.get(s.name) or unit_of(s.name) for s in specs}
    unc = parameter_intervals(problem, specs, result, units, roles)
    return {
        "parameters": [p.as_dict() for p in unc.parameters],
        "parameter_correlation": {
            "names": [s.name for s in specs],
            "matrix": unc.correlation.tolist(),
        },
        "interval_method": METHOD,
    }

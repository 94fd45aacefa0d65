"""Output-error least squares with sensor nuisance, noise level and effective sample size.

Measurement model of one channel c: ``y = model(θ) + b_c + d_c τ + e``, τ = (t − t̄)/T ∈
[−½, ½] over the whole record; the sensor bias b_c and drift d_c are bounded by the
declared accuracy, ``|b_c| ≤ bias_fraction · R_c`` and ``|d_c| ≤ drift_fraction · R_c``
(R_c = range of the record of channel c):
an accuracy is a maximum permissible error, so the prior is uniform inside the bounds. They
enter linearly and are solved exactly for every θ (variable projection, a two-variable
box-constrained least squares per channel), so every model — "nothing missing" and each
candidate — carries the same nuisance, and none can hide more than the sensor's stated error
in it.

Output-error residuals are strongly autocorrelated; the evidence is counted in effective
samples, ``n_eff = n / τ_int`` with τ_int from Geyer's initial positive sequence of the
residual autocorrelation.

References
----------
G. H. Golub, V. Pereyra, "Separable nonlinear least squares: the variable projection method
and its applications", Inverse Problems 19 (2003) R1–R26.
C. J. Geyer, "Practical Markov chain Monte Carlo", Statistical Science 7 (1992) 473–483.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from panto_doe.discrepancy import measurement
from panto_doe.discrepancy.effects import ParamSpec


@dataclass
class Problem:
    """Measured channels and a prediction function of the full parameter dict.

    ``predict(values)`` returns the model output at every sample (same shape as ``y``);
    ``channel`` numbers the channels; ``block`` numbers ten contiguous blocks per channel
    (the held-back check fits on even blocks and scores odd ones). When ``y`` keeps only a
    window of the measured record, ``record_range`` (each channel's range) and
    ``record_time`` (rows: mean time, duration) describe the whole record: the sensor's
    declared accuracy refers to its range, and its drift to its time axis (default: ``y``).
    ``coarse`` is the same problem with a cheaper, less accurate ``predict`` (a coarser
    integration step): :func:`fit` ranks its starts and descends on it, then finishes the
    descent on this problem, so every reported fit is of the accurate prediction.
    ``measured_input`` is True when the model is driven by a measured, noisy input (the
    driven kind's output_error): the input's noise then passes through the model's dynamics
    and leaves a residual peaked at the resonance, whatever the model. ``input_noise``
    (None: unknown) returns, for fitted values, a realisation δu of the measured input's
    noise at its estimated level (at every sample) and the model's response δy to it: the
    plausibility check allows the peak that response is expected to leave
    (:func:`panto_doe.discrepancy.plausibility.input_noise_peak`), and the closure rule does
    not count its mean square as gap (:func:`panto_doe.discrepancy.search._named_closure`).
    ``sensed_mass_kg`` (None: no such sensor) is the mass a force record's sensor carries,
    and ``acceleration(values)`` the model's acceleration of it at every sample: the inputs
    of the ``sensor_inertia`` effect (:mod:`.measurement`; line tests).
    ``noise_above_band`` is True when ``sigma`` was estimated from the spectrum above the
    record's band, which no in-band systematic residual reaches (driven inverse dynamics):
    a systematic part above the resolution of that estimate is then a misfit, not coloured
    noise (:func:`panto_doe.discrepancy.search._structured_gap`). ``linear_step(values,
    names, mask)`` (None: none) returns ``values`` with the fitted ``names`` that enter the
    prediction linearly solved by least squares on ``mask`` given the others; :func:`fit`
    applies it to every start, so such parameters reach their optimum from any start.
    ``white_n_eff_share`` is the share n_eff/n a residual of the white noise alone has (1;
    less where the comparison filters the record, as inverse dynamics does): a residual is
    structured when it has far fewer effective samples than that
    (:func:`panto_doe.discrepancy.search._seek_pairs`).
    """

    kind: str
    base: dict[str, float]
    t: np.ndarray
    y: np.ndarray
    channel: np.ndarray
    predict: Callable[[dict[str, float]], np.ndarray]
    bias_fraction: float
    drift_fraction: float
    block: np.ndarray | None = None
    sigma: np.ndarray | None = None
    record_range: np.ndarray | None = None
    record_time: np.ndarray | None = None
    coarse: Problem | None = None
    measured_input: bool = False
    input_noise: Callable[[dict[str, float]], tuple[np.ndarray, np.ndarray]] | None = None
    sensed_mass_kg: float | None = None
    acceleration: Callable[[dict[str, float]], np.ndarray] | None = None
    noise_above_band: bool = False
    white_n_eff_share: float = 1.0
    linear_step: Callable[[dict[str, float], list[str], np.ndarray], dict[str, float]] | None = None

    def __post_init__(self) -> None:
        if self.block is None:
            self.block = np.zeros(self.y.size, int)
            for c in np.unique(self.channel):
                idx = np.flatnonzero(self.channel == c)
                self.block[idx] = (np.arange(idx.size) * 10) // idx.size
        if self.sigma is None:
            self.sigma = np.array(
                [noise_std(self.y[self.channel == c]) for c in np.unique(self.channel)]
            )
        if self.record_range is None:
            self.record_range = np.array(
                [np.ptp(self.y[self.channel == c]) for c in np.unique(self.channel)]
            )
        if self.record_time is None:
            t_of = [self.t[self.channel == c] for c in np.unique(self.channel)]
            self.record_time = np.array([(np.mean(tc), np.ptp(tc)) for tc in t_of])
        self._last: tuple[tuple, np.ndarray] | None = None
        self._layout: tuple[np.ndarray, list[tuple]] | None = None

    def sample_sigma(self) -> np.ndarray:
        """σ̂ of each sample's channel (``sigma`` spread over the samples)."""
        return self.sigma[np.searchsorted(np.unique(self.channel), self.channel)]

    def output(self, values: dict[str, float]) -> np.ndarray:
        """The record the model predicts: ``predict`` of the base values updated by
        ``values``, seen through the measurement chain (:mod:`.measurement`).

        The last prediction is kept: a measurement-chain fit changes no simulated value.
        """
        own, chain = measurement.split({**self.base, **values})
        key = tuple(sorted(own.items()))
        if self._last is None or self._last[0] != key:
            self._last = (key, self.predict(own))
        inertia = measurement.INERTIA in chain and self.acceleration is not None
        a = self.acceleration(own) if inertia else None
        return measurement.apply_chain(chain, self.t, self._last[1], self.channel, a)


def noise_std(y: np.ndarray) -> float:
    """White-noise level from fourth differences, robust (MAD): var(Δ⁴e) = 70 σ².

    Smooth signal content is suppressed by Δ⁴ when sampled well above its frequencies;
    jumps (friction reversals) are outliers the median ignores.
    """
    d4 = np.diff(np.asarray(y, float), 4)
    mad = np.median(np.abs(d4 - np.median(d4)))
    floor = 1e-12 * max(np.ptp(y), 1e-12)
    return max(mad / 0.6745 / np.sqrt(70.0), floor)


def initial_positive_sequence(residual: np.ndarray) -> tuple[float, int]:
    """Geyer's initial positive sequence of the residual's autocorrelation: (τ_int ≥ 1, the
    lag where it ends — the first pair of lags whose sum is not positive — ≥ 1); (1, 1) for
    fewer than 4 samples or a zero residual."""
    r = np.asarray(residual, float) - np.mean(residual)
    n = r.size
    if n < 4 or not np.any(r):
        return 1.0, 1
    f = np.fft.rfft(r, 2 * n)
    acov = np.fft.irfft(f * np.conj(f))[:n] / n
    return _sequence(acov / acov[0])


def integrated_time(rho: np.ndarray) -> float:
    """τ_int (≥ 1) of an autocorrelation ``rho`` (lags 0, 1, …) by Geyer's initial positive
    sequence: ``−1 + 2 Σ (ρ₂ₘ + ρ₂ₘ₊₁)`` over the pairs before the first non-positive one."""
    return _sequence(rho)[0]


def initial_positive_lag(rho: np.ndarray) -> int:
    """The lag (≥ 1) where Geyer's initial positive sequence of ``rho`` ends."""
    return _sequence(rho)[1]


def _sequence(rho: np.ndarray) -> tuple[float, int]:
    """(τ_int ≥ 1, the lag where the initial positive sequence ends ≥ 1) of ``rho``."""
    tau = -1.0
    for m in range(rho.size // 2):
        pair = rho[2 * m] + rho[2 * m + 1]
        if pair <= 0:
            return max(tau, 1.0), max(2 * m, 1)
        tau += 2.0 * pair
    return max(tau, 1.0), max(rho.size // 2, 1)


def effective_sample_size(residual: np.ndarray) -> float:
    """n / τ_int with Geyer's initial positive sequence estimate of τ_int (≥ 1)."""
    return float(np.size(residual) / initial_positive_sequence(residual)[0])


@dataclass
class FitResult:
    """Fitted values of the free parameters and the quality of the fit."""

    values: dict[str, float]
    rss: float
    n: int
    n_eff: float
    k: int
    residual: np.ndarray
    nuisance: dict[int, tuple[float, float]]
    raw_rms: float = np.inf
    #: d(residual / σ̂)/d(value) on the fit's samples, one column per fitted value in the
    #: order of ``values``: the Jacobian the descent ended with (None: no descent, or one
    #: finished on a coarse prediction)
    jacobian: np.ndarray | None = None

    @property
    def rms(self) -> float:
        """RMS of the residual (data units, nuisance removed)."""
        return float(np.sqrt(np.mean(self.residual**2)))


def _box_lsq(a: np.ndarray, r: np.ndarray, bound: np.ndarray) -> np.ndarray:
    """argmin ‖r − a c‖² subject to |c_j| ≤ bound_j, for two columns (exact).

    The unconstrained solution when it is inside the box; otherwise the optimum lies on an
    edge: each coefficient fixed at each bound, the other solved and clipped.
    """
    if bound[1] == 0.0:  # no drift allowed: the edge c₁ = 0, c₀ solved and clipped
        c0 = np.clip(a[:, 0] @ r / max(a[:, 0] @ a[:, 0], 1e-300), -bound[0], bound[0])
        return np.array([c0, 0.0])
    coef = np.linalg.lstsq(a, r, rcond=None)[0]
    if np.all(np.abs(coef) <= bound):
        return coef
    best, best_cost = None, np.inf
    for j in (0, 1):
        o = 1 - j
        for sign in (-1.0, 1.0):
            c = np.empty(2)
            c[j] = sign * bound[j]
            rest = r - a[:, j] * c[j]
            c[o] = np.clip(a[:, o] @ rest / max(a[:, o] @ a[:, o], 1e-300), -bound[o], bound[o])
            cost = float(np.sum((r - a @ c) ** 2))
            if best is None or cost < best_cost:  # an overflowing (inf) cost still answers
                best, best_cost = c, cost
    return best


def _layout(problem: Problem, mask: np.ndarray) -> list[tuple]:
    """Per channel: its masked and all sample indices, the bias–drift columns on the masked
    ones, the scaled time of all, the sensor bounds — kept for the last ``mask`` object
    (every evaluation of one fit uses the same mask)."""
    if problem._layout is not None and problem._layout[0] is mask:
        return problem._layout[1]
    out = []
    for i, c in enumerate(np.unique(problem.channel)):
        idx = np.flatnonzero((problem.channel == c) & mask)
        all_idx = np.flatnonzero(problem.channel == c)
        centre, span = problem.record_time[i][0], max(float(problem.record_time[i][1]), 1e-12)
        a = np.column_stack([np.ones(idx.size), (problem.t[idx] - centre) / span])
        rng = max(float(problem.record_range[i]), 1e-12)
        bound = np.array([problem.bias_fraction * rng, problem.drift_fraction * rng])
        out.append((int(c), idx, all_idx, a, (problem.t[all_idx] - centre) / span, bound))
    problem._layout = (mask, out)
    return out


def _project(problem: Problem, r: np.ndarray, mask: np.ndarray):
    """Remove bias and drift per channel within the sensor bounds; residual and estimates."""
    out = np.empty_like(r)
    estimates = {}
    for c, idx, all_idx, a, tau_all, bound in _layout(problem, mask):
        coef = _box_lsq(a, r[idx], bound)
        out[all_idx] = r[all_idx] - coef[0] - coef[1] * tau_all
        estimates[c] = (float(coef[0]), float(coef[1]))
    return out, estimates


def _residual_vector(problem, values, mask):
    pred = problem.output(values)
    if not np.all(np.isfinite(pred)):
        return None
    raw = problem.y - pred
    r, est = _project(problem, raw, mask)
    return r, est, raw


def evaluate(
    problem: Problem, values: dict[str, float], k: int, mask: np.ndarray | None = None
) -> FitResult:
    """Quality of fixed parameter values on the samples in ``mask`` (default all)."""
    mask = np.ones(problem.y.size, bool) if mask is None else mask
    out = _residual_vector(problem, values, mask)
    if out is None:
        res = np.full(int(mask.sum()), np.inf)
        return FitResult(dict(values), np.inf, int(mask.sum()), 1.0, k, res, {})
    r, est, raw = out
    res = r[mask]
    rss = float(np.sum(res**2))
    n_eff = sum(
        effective_sample_size(r[mask & (problem.channel == c)]) for c in np.unique(problem.channel)
    )
    raw_rms = float(np.sqrt(np.mean(raw[mask] ** 2)))
    return FitResult(dict(values), rss, int(mask.sum()), n_eff, k, res, est, raw_rms)


def fit(
    problem: Problem,
    specs: Sequence[ParamSpec],
    starts: Sequence[dict[str, float]],
    mask: np.ndarray | None = None,
    max_nfev: int = 30,
    tol: float = 1e-8,
) -> FitResult:
    """Least squares (scipy TRF) of the parameters ``specs``, descending from the best start.

    Multi-start: every start (fingerprint seeds, fixed starts across the range) costs one
    evaluation; the descent starts from the one with the lowest cost (the two lowest for
    several parameters).

    Parameters are scaled by their ``scale``; the finite-difference step is 10⁻³ of it
    (the simulation is tabulated, smaller steps would differentiate interpolation noise).
    ``tol`` is the relative cost and step tolerance of the descent (scipy's ``ftol`` and
    ``xtol``; its default is scipy's).

    With a ``problem.coarse`` the starts are ranked and the descents run on the coarse
    prediction, and each descent is finished on the accurate one by chord steps
    (:func:`_finish`); the result is evaluated on the accurate prediction.
    """
    mask = np.ones(problem.y.size, bool) if mask is None else mask
    if not specs:
        return evaluate(problem, {}, 0, mask)
    scale = np.array([s.scale for s in specs])
    lo = np.array([s.lower for s in specs]) / scale
    hi = np.array([s.upper for s in specs]) / scale
    names = [s.name for s in specs]
    fun = _objective(problem, names, scale, mask)
    rough = fun if problem.coarse is None else _objective(problem.coarse, names, scale, mask)

    def solve(f, u0):
        return least_squares(
            f,
            u0,
            bounds=(lo, hi),
            diff_step=1e-3,
            max_nfev=max_nfev,
            x_scale=1.0,
            method="trf",
            ftol=tol,
            xtol=tol,
        )

    inner_lo, inner_hi = lo + 1e-6 * (hi - lo), hi - 1e-6 * (hi - lo)
    if problem.linear_step is not None:  # the parameters linear in the model, solved exactly
        starts = [problem.linear_step(dict(st), names, mask) for st in starts]
    u_starts = [
        np.clip(np.array([st[n] for n in names]) / scale, inner_lo, inner_hi) for st in starts
    ]
    # multi-start: one evaluation per start, descend from the best one (the best two for
    # effects with several parameters, whose non-smooth costs have local minima)
    n_descents = 2 if len(names) >= 2 and len(u_starts) > 2 else 1
    u_starts = sorted(u_starts, key=lambda u: float(np.sum(rough(u) ** 2)))[:n_descents]
    jacobian = None
    if problem.coarse is None:
        sol = min((solve(fun, u) for u in u_starts), key=lambda sol: sol.cost)
        best, jacobian = sol.x, sol.jac / scale
    else:  # descend on the cheap prediction, finish on this one
        finished = [_finish(fun, solve(rough, u), lo, hi) for u in u_starts]
        best = min(finished, key=lambda xc: xc[1])[0]
    values = dict(zip(names, (best * scale).tolist(), strict=True))
    return dataclasses.replace(evaluate(problem, values, len(specs), mask), jacobian=jacobian)


#: Chord steps of :func:`_finish` stop when the cost falls by less than this (cost = ½ χ²
#: in units of σ̂²: a ΔBIC changes by at most 2 × this, far inside the naming margin of 10).
FINISH_COST_TOL = 0.01
MAX_FINISH_STEPS = 10
#: Step lengths a chord step tries, longest first (backtracking).
FINISH_STEP_LENGTHS = (1.0, 0.5, 0.25)


def _finish(fun, rough, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, float]:
    """Gauss–Newton chord steps on ``fun`` from the coarse solution ``rough``, reusing its
    Jacobian (the coarse and accurate predictions differ by a small numerical error, so their
    Jacobians nearly agree), each backtracked over :data:`FINISH_STEP_LENGTHS`; ``(x, cost)``.

    It stops when no step length lowers the cost or the cost falls by less than
    :data:`FINISH_COST_TOL`: the point is then stationary for the accurate prediction to
    within what changes a verdict.
    """
    x = np.clip(rough.x, lo, hi)
    r = fun(x)
    cost = 0.5 * float(r @ r)
    for _ in range(MAX_FINISH_STEPS):
        step = np.linalg.lstsq(rough.jac, -r, rcond=None)[0]
        for length in FINISH_STEP_LENGTHS:
            x_new = np.clip(x + length * step, lo, hi)
            r_new = fun(x_new)
            cost_new = 0.5 * float(r_new @ r_new)
            if cost_new < cost:
                break
        else:
            return x, cost
        x, r, cost, gain = x_new, r_new, cost_new, cost - cost_new
        if gain < FINISH_COST_TOL:
            break
    return x, cost


def _objective(problem: Problem, names: list[str], scale: np.ndarray, mask: np.ndarray):
    """Residuals in units of σ̂ on ``mask`` as a function of the scaled parameters ``u``."""
    sig_of = problem.sample_sigma()

    def fun(u: np.ndarray) -> np.ndarray:
        vals = dict(zip(names, u * scale, strict=True))
        out = _residual_vector(problem, vals, mask)
        if out is None:
            return np.full(int(mask.sum()), 1e6)
        return out[0][mask] / sig_of[mask]

    return fun


def delta_bic(candidate: FitResult, null: FitResult) -> float:
    """ΔBIC of a candidate against the null, counted in the candidate's effective samples.

    ``n_eff ln(RSS_c / RSS_0) + (k_c − k_0) ln n_eff`` (negative favours the candidate).
    """
    n_eff = max(candidate.n_eff, 2.0)
    if not np.isfinite(candidate.rss):
        return np.inf
    return float(n_eff * np.log(candidate.rss / null.rss) + (candidate.k - null.k) * np.log(n_eff))

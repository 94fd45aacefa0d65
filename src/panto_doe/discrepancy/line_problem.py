"""Line tests (contact forces at one or more speeds) as fitting problems of the full model.

The base model is a parameter set plus overrides; every candidate is a dotted parameter
path of :mod:`panto_doe.model` (effects.py). The model is run once per speed under the
experiment's ``conditions`` (default: the spans the record covers, statistics window all
whole spans after the first, the measured record's sampling); the simulated contact forces
are aligned to the measured ones by position along the line. Channels: (speed, strip).
The strips' accelerations of the same runs, aligned the same way, are the input of the
load cells' inertia effect (``sensor_inertia``, :mod:`.measurement`), whose scale is the
parameter set's strip mass (a pantograph without strips has no such effect).
Every evaluation is a full-model run per speed (three spans), so each fit must converge in a few
Gauss–Newton steps: it starts from a fingerprint seed where one exists (aerodynamic uplift:
the mean-force residual against v², on which the uplift acts one to one, so the seed is
nearly the answer) and stops as soon as a step changes the cost by less than ``LINE_TOL``
(far below one BIC unit), within ``LINE_MAX_NFEV``. Pairs are sought by forward
selection, each screened by one Gauss–Newton step before it is fitted
(:func:`panto_doe.discrepancy.search._linearised_pair`): a pair whose partners cannot pay
at that step costs two evaluations instead of a fit.

The library is the line-test effects whose parameters the base model has
(:func:`line_library`): the lumped line's catenary effects on a lumped line, the FE line's on
an FE line (``fe`` or the reduced ``fe_modal``, whose modes then carry the band of the
record's sampling: ``fe_modal.band_hz``).

Fingerprints: mean total force against v² (aerodynamic uplift), σ against speed, and the
amplitude of the residual at the span and dropper wavelengths.

Residual structure (:func:`span_structure`): a line repeats every span, so a model error of
the line (the catenary's model form, not a pantograph effect) leaves a residual periodic in
the span — power at the harmonics k·v/L of the span-passing frequency. The test sums the
periodogram of the residual at those harmonics in 0–:data:`SPAN_BAND_HZ` against the
white-noise level; an ``unexplained`` line test says when that power is far beyond noise
(:func:`review_line_outcome`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from panto_doe.discrepancy.case import Case, refit_specs
from panto_doe.discrepancy.effects import Effect, effects_for
from panto_doe.discrepancy.experiment import Experiment
from panto_doe.discrepancy.fitting import Problem
from panto_doe.discrepancy.search import SearchOutcome, noise_resolution, systematic
from panto_doe.errors import InputError
from panto_doe.model import RunConditions, load_parameter_set, simulate
from panto_doe.model.pantograph.wbl88 import strip_acceleration_column

#: A line test is compared sample by sample up to its record's Nyquist frequency, not in the
#: 0–20 Hz band of the statistics: its runs read the unfiltered band, and so take the step
#: verified for it (:mod:`panto_doe.model.time_steps`).
LINE_RECORD_LOWPASS_HZ = 0.0

STRIPS = ("front", "rear")
#: Function evaluations per candidate fit (each = one full-model run per speed); with the
#: tolerance below a converging one-parameter fit stops after two to four.
LINE_MAX_NFEV = 12
#: Relative cost (and step) tolerance of a line-test fit: a relative cost change δ moves
#: ΔBIC by ≈ n_eff·δ, and n_eff ≤ n ≈ 5000 samples here, so 10⁻⁵ moves it by < 0.05 —
#: far below the naming margin of 10.
LINE_TOL = 1e-5
AERO_PATH = "frame.aero_uplift_coefficient_N_per_kmh2"
#: The mass above a strip's load cells (the sensor_inertia effect's scale): the strip's.
STRIP_MASS_PATH = "head.strip_mass_kg"
#: Positions within this fraction of a span of a span boundary count as on it.
SPAN_TOLERANCE = 0.02
#: Span harmonics are tested up to this frequency: the 0–20 Hz band of the contact force
#: that EN 50318 evaluates (the FE line's statistics, README), where a catenary's model form
#: shows (span and dropper passing); above it lie the strips' own modes.
SPAN_BAND_HZ = 20.0
#: False-alarm probability of the span-structure test on a white residual: it is one test a
#: record, and it names the catenary's model form as the suspect, so only strong evidence.
SPAN_STRUCTURE_P = 1e-3


def spans_of_record(position_m: np.ndarray, span_m: float) -> dict[str, object]:
    """Run conditions a record implies when the experiment file gives none.

    ``panto-doe simulate`` writes the whole run, so the record's last position is the
    run's length: ``n_spans`` spans. The statistics window is every whole span the record
    covers after the first, which carries the start transient (the first span alone when
    the run has one).
    """
    first = float(np.min(position_m)) / span_m
    last = float(np.max(position_m)) / span_m
    n_spans = max(1, int(np.ceil(last - SPAN_TOLERANCE)))
    start = max(1, int(np.ceil(first - SPAN_TOLERANCE))) if n_spans > 1 else 0
    return {"n_spans": n_spans, "eval_spans": (min(start, n_spans - 1), n_spans)}


def run_conditions(exp: Experiment, index: int, span_m: float) -> RunConditions:
    """Run conditions of one measured run: the experiment's ``conditions`` over those the
    record implies (:func:`spans_of_record`), at the run's speed and sampling."""
    run = exp.runs[index]
    values = {
        **spans_of_record(run.table["position_m"].to_numpy(), span_m),
        **exp.conditions,
        "speed_kmh": run.speed_kmh,
    }
    n = exp.conditions.get("n_spans")
    if isinstance(n, int) and "eval_spans" not in exp.conditions:
        values["eval_spans"] = (1, n) if n > 1 else (0, 1)
    values.setdefault("output_period_s", float(np.median(np.diff(run.table["time_s"].to_numpy()))))
    values.setdefault("lowpass_hz", LINE_RECORD_LOWPASS_HZ)
    try:
        return RunConditions.from_dict(values)
    except InputError as exc:
        raise InputError(str(exc), file=str(exp.path), field="conditions") from exc


def _channels(exp: Experiment, span_m: float, conditions: list[RunConditions]):
    """Measured samples inside each run's evaluation window (the first span is a start
    transient)."""
    t, y, ch, pos = [], [], [], []
    for i, (run, rc) in enumerate(zip(exp.runs, conditions, strict=True)):
        x = run.table["position_m"].to_numpy()
        lo, hi = rc.eval_spans[0] * span_m, rc.eval_spans[1] * span_m
        keep = (x >= lo) & (x <= hi)
        if keep.sum() < 20:
            raise InputError(
                "too few samples inside the evaluation spans",
                file=str(exp.path),
                field=f"runs[{i}].data",
                value=str(run.data_path.name),
                allowed=f"positions within {lo:g}–{hi:g} m",
            )
        pos.append(x[keep])
        for j, strip in enumerate(STRIPS):
            t.append(run.table["time_s"].to_numpy()[keep])
            y.append(run.table[f"contact_force_{strip}_N"].to_numpy()[keep])
            ch.append(np.full(int(keep.sum()), 2 * i + j))
    return np.concatenate(t), np.concatenate(y), np.concatenate(ch), pos


def line_problem(exp: Experiment) -> Problem:
    """Fitting problem of a line test; parameters are dotted paths of the parameter set."""
    base_params = load_parameter_set(exp.parameter_set).with_overrides(exp.overrides)
    span = base_params.catenary.span_length_m
    runs = [run_conditions(exp, i, span) for i in range(len(exp.runs))]
    t, y, ch, positions = _channels(exp, span, runs)

    base = base_params.to_dict()
    sensed_mass_kg = base.get(STRIP_MASS_PATH)

    @lru_cache(maxsize=256)
    def simulate_all(key: tuple[tuple[str, float], ...]) -> np.ndarray:
        """Rows: the contact forces (and the strips' accelerations) at every sample."""
        params = base_params.with_overrides(dict(key))
        out: list[list[np.ndarray]] = [[], []] if sensed_mass_kg is not None else [[]]
        for i, rc in enumerate(runs):
            columns = simulate(params, rc).columns
            for strip in STRIPS:
                names = (f"contact_force_{strip}_N", strip_acceleration_column(strip))
                for row, name in zip(out, names, strict=False):
                    row.append(np.interp(positions[i], columns["position_m"], columns[name]))
        return np.array([np.concatenate(row) for row in out])

    def run_of(values: dict[str, float]) -> np.ndarray:
        changed = tuple(
            sorted((k, round(float(v), 12)) for k, v in values.items() if v != base.get(k))
        )
        return simulate_all(changed)

    record_range = np.array(
        [np.ptp(run.table[f"contact_force_{strip}_N"]) for run in exp.runs for strip in STRIPS]
    )
    times = [run.table["time_s"].to_numpy() for run in exp.runs for _ in STRIPS]
    record_time = np.array([(np.mean(tc), np.ptp(tc)) for tc in times])
    return Problem(
        kind="line_test",
        base=base,
        t=t,
        y=y,
        channel=ch,
        predict=lambda values: run_of(values)[0],
        bias_fraction=exp.sensor.bias_fraction,
        drift_fraction=exp.sensor.drift_fraction,
        record_range=record_range,
        record_time=record_time,
        sensed_mass_kg=sensed_mass_kg,
        acceleration=None if sensed_mass_kg is None else (lambda values: run_of(values)[1]),
    )


def line_library(base: dict[str, object]) -> tuple[Effect, ...]:
    """The line-test effects a base model can take: those whose parameters it has (the
    lumped line's catenary effects on a lumped line, the FE line's on an FE line)."""
    return tuple(e for e in effects_for("line_test") if all(p.name in base for p in e.params))


def dropper_spacing_m(base: dict[str, object]) -> float:
    """The line's dropper spacing: the lumped line's field, the FE line's median gap."""
    if "catenary.dropper_spacing_m" in base:
        return float(base["catenary.dropper_spacing_m"])
    return float(np.median(np.diff(np.asarray(base["catenary.dropper_positions_m"], float))))


def harmonics(r: np.ndarray, x: np.ndarray, wavelengths_m: np.ndarray) -> np.ndarray:
    """Complex amplitudes a = mean((r − r̄) e^{−2πi x/λ}) of a residual along the line at
    each wavelength λ (a cosine of amplitude A there gives |a| = A/2)."""
    phase = np.exp(-2j * np.pi * np.outer(1.0 / np.asarray(wavelengths_m), x))
    return phase @ (r - r.mean()) / r.size


def line_fingerprint(
    exp: Experiment, problem: Problem, residual: np.ndarray | None = None
) -> dict[str, float]:
    """Mean force vs v², σ vs speed and span/dropper-periodic residual amplitudes."""
    base = problem.base
    span = base["catenary.span_length_m"]
    dropper = dropper_spacing_m(base)
    speeds, means, stds = [], [], []
    out: dict[str, float] = {}
    for i, run in enumerate(exp.runs):
        total = (run.table["contact_force_front_N"] + run.table["contact_force_rear_N"]).to_numpy()
        speeds.append(run.speed_kmh)
        means.append(float(np.mean(total)))
        stds.append(
            float(
                np.std(run.table["contact_force_front_N"])
                + np.std(run.table["contact_force_rear_N"])
            )
        )
        out[f"mean_total_N@{run.speed_kmh:g}"] = means[-1]
        out[f"sum_std_N@{run.speed_kmh:g}"] = stds[-1]
        if residual is not None:
            r = residual[problem.channel == 2 * i]
            x = problem.t[problem.channel == 2 * i] * run.speed_kmh / 3.6
            a = harmonics(r, x, np.array([span, dropper]))
            for name, amplitude in zip(("span", "dropper"), 2 * np.abs(a), strict=True):
                out[f"residual_{name}_amplitude_N@{run.speed_kmh:g}"] = float(amplitude)
    if len(speeds) >= 2:
        v2 = np.array(speeds) ** 2
        out["mean_total_slope_N_per_kmh2"] = float(np.polyfit(v2, means, 1)[0])
        out["sum_std_slope_N_per_kmh"] = float(np.polyfit(speeds, stds, 1)[0])
    return out


def aero_uplift_seed(exp: Experiment, problem: Problem) -> float:
    """Uplift coefficient from the base model's mean total-force residual against v².

    The aerodynamic uplift c·v² reaches the strips through the frame's static balance one
    to one (Larsson & Drugge: static plus aerodynamic uplift), so the least-squares line through the
    origin of the mean total residual against v² is the missing change of c.
    """
    residual = problem.y - problem.predict({})
    v2 = np.array([run.speed_kmh**2 for run in exp.runs])
    total = np.array(
        [sum(residual[problem.channel == 2 * i + j].mean() for j in (0, 1)) for i in range(v2.size)]
    )
    return float(problem.base[AERO_PATH] + np.dot(total, v2) / np.dot(v2, v2))


def line_case(exp: Experiment) -> Case:
    """The workflow's Case for a line test."""
    problem = line_problem(exp)
    library = line_library(problem.base)
    fp = line_fingerprint(exp, problem)
    fp["aero_uplift_seed_N_per_kmh2"] = aero_uplift_seed(exp, problem)

    def seeds_of(eff):
        mid = {p.name: 0.5 * (p.physical[0] + p.physical[1]) for p in eff.params}
        if eff.name == "aero_uplift":
            spec = eff.params[0]
            return [
                {
                    spec.name: float(
                        np.clip(fp["aero_uplift_seed_N_per_kmh2"], spec.lower, spec.upper)
                    )
                },
                mid,
            ]
        return [mid]

    return Case(
        problem,
        library,
        seeds_of,
        refit_specs(exp.path, exp.refit),
        fp,
        {name: name for name in problem.base},
        max_nfev=LINE_MAX_NFEV,
        all_pairs=False,
        n_pair_finalists=2,
        tol=LINE_TOL,
        screen_pairs=True,
    )


@dataclass(frozen=True)
class SpanStructure:
    """How much of a line-test residual is periodic in the span (:func:`span_structure`).

    Attributes
    ----------
    p_value : float
        Probability of at least this much power at the span harmonics if the residual were
        white at the estimated noise level.
    share : float
        Variance at the span harmonics over the residual's variance above the noise (≤ 1).
    peak_amplitude_N, peak_wavelength_m, peak_speed_kmh : float
        The largest harmonic: its amplitude, wavelength L/k and the run it is in.
    """

    p_value: float
    share: float
    peak_amplitude_N: float
    peak_wavelength_m: float
    peak_speed_kmh: float

    @property
    def structured(self) -> bool:
        """Power at the span harmonics beyond white noise at :data:`SPAN_STRUCTURE_P`."""
        return self.p_value < SPAN_STRUCTURE_P


def span_structure(
    problem: Problem, residual: np.ndarray, speeds_kmh: list[float]
) -> SpanStructure:
    """Test a residual (channels ``2 i + strip`` of run i) for power at k·v/L, 0–20 Hz.

    Per channel, a_k = mean(r e^{−2πi k x / L}) (x = v t, r less its mean); for white noise
    of level σ, n|a_k|²/σ² is exponential with mean 1 (independent over k and channels: the
    window is whole spans), so their sum S over all K tested harmonics is Gamma(K, 1) and
    ``p = Q(K, S)``. A harmonic carries the variance 2|a_k|².
    """
    from scipy.special import gammaincc

    span = problem.base["catenary.span_length_m"]
    stat, dof, periodic, excess = 0.0, 0, 0.0, 0.0
    peak = (0.0, float("nan"), float("nan"))
    for c, sigma in zip(np.unique(problem.channel), problem.sigma, strict=True):
        idx = problem.channel == c
        speed = speeds_kmh[int(c) // 2]
        x = problem.t[idx] * speed / 3.6
        r = residual[idx]
        k = np.arange(1, int(SPAN_BAND_HZ * span / (speed / 3.6)) + 1)
        power = np.abs(harmonics(r, x, span / k)) ** 2
        stat += r.size * float(power.sum()) / sigma**2
        dof += k.size
        periodic += 2.0 * float(power.sum()) * r.size
        excess += max(float(np.sum((r - r.mean()) ** 2)) - r.size * sigma**2, 0.0)
        j = int(np.argmax(power))
        if 2.0 * np.sqrt(power[j]) > peak[0]:
            peak = (2.0 * float(np.sqrt(power[j])), span / float(k[j]), speed)
    return SpanStructure(
        float(gammaincc(dof, stat)),
        min(periodic / excess, 1.0) if excess > 0 else 0.0,
        *peak,
    )


def outcome_structure(exp: Experiment, problem: Problem, outcome: SearchOutcome) -> SpanStructure:
    """Span structure of what the search leaves: the best candidate's residual (the null's
    when there is none)."""
    result = outcome.chosen.result if outcome.chosen else outcome.null
    return span_structure(problem, result.residual, [run.speed_kmh for run in exp.runs])


def review_line_outcome(exp: Experiment, problem: Problem, outcome: SearchOutcome) -> None:
    """Say whether an ``unexplained`` line test's residual is periodic in the span (in place).

    A line-periodic residual that no library effect removes points at the line model (the
    catenary's model form, its stiffness and dropper pattern), not at a missing pantograph
    effect; the note gives the test's numbers either way. A ``nothing_missing`` whose
    base-model residual is above the resolution of the noise estimate
    (:func:`~panto_doe.discrepancy.search.noise_resolution`) and span-structured becomes
    ``unexplained`` with the best candidate reported, not named: a residual far above its
    noise that no candidate explains is not "nothing missing".
    """
    if outcome.verdict == "nothing_missing":
        _refuse_nothing_missing(exp, problem, outcome)
    if outcome.verdict != "unexplained":
        return
    s = outcome_structure(exp, problem, outcome)
    numbers = (
        f"{s.share:.0%} of the variance above noise lies at harmonics of the span-passing "
        f"frequency v/L in 0–{SPAN_BAND_HZ:g} Hz (p = {s.p_value:.1e} for a white residual; "
        f"largest {s.peak_amplitude_N:.3g} N at wavelength {s.peak_wavelength_m:.3g} m, "
        f"{s.peak_speed_kmh:g} km/h)"
    )
    if s.structured:
        outcome.notes.append(
            f"the residual is structured, periodic along the line: {numbers} — a model "
            "error of the line (catenary model form) that no pantograph effect of the "
            "library explains"
        )
    else:
        outcome.notes.append(f"no span-periodic structure beyond noise: {numbers}")


def _refuse_nothing_missing(exp: Experiment, problem: Problem, outcome: SearchOutcome) -> None:
    """``nothing_missing`` → ``unexplained`` when the base model leaves a resolvable,
    span-structured residual (see :func:`review_line_outcome`)."""
    noise = float(np.sqrt(np.mean(problem.sigma**2)))
    before = systematic(problem, outcome.null)
    ranked = sorted(
        (c for c in outcome.candidates if np.isfinite(c.delta_bic)), key=lambda c: c.delta_bic
    )
    floor = noise_resolution(problem.y.size) * noise
    if before <= floor or not ranked or not outcome_structure(exp, problem, outcome).structured:
        return
    outcome.verdict = "unexplained"
    outcome.chosen = ranked[0]
    outcome.systematic_closure = 1.0 - systematic(problem, ranked[0].result) / before
    outcome.notes.append(
        f"not nothing_missing: the base model's residual is {before / noise:.1f} × the noise "
        f"level (resolution {floor / noise:.2f} ×) and periodic in the span"
    )

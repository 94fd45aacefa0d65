"""``run_discrepancy``: measurement vs model → named missing effect → corrected model.

Python API::

    from panto_doe.discrepancy import run_discrepancy, load_experiment
    summary = run_discrepancy("data/experiments/free_decay_friction.yaml", "results/fd")

writes ``discrepancy.json``, ``corrected_model.yaml``, ``comparison.png``,
``residual_fingerprint.png``, ``candidate_ranking.png`` and ``report.html`` into the
output folder and returns the JSON content.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from panto_doe.discrepancy import outputs
from panto_doe.discrepancy.candidates import restrict
from panto_doe.discrepancy.case import Case
from panto_doe.discrepancy.effects import PARAMETER_DRIFT, category
from panto_doe.discrepancy.fingerprints import dominant_frequency_hz, residual_fingerprint
from panto_doe.discrepancy.fitting import Problem
from panto_doe.discrepancy.intervals import summary_entries
from panto_doe.discrepancy.kind import KindExperiment
from panto_doe.discrepancy.kinds import EXPERIMENT_KINDS
from panto_doe.discrepancy.loading import load_experiment
from panto_doe.discrepancy.measurement import GAIN, measurement_effects
from panto_doe.discrepancy.search import (
    DELTA_BIC_MARGIN,
    MIN_SYSTEMATIC_CLOSURE,
    SearchOutcome,
    raw_nrmse,
    search,
)
from panto_doe.errors import InputError
from panto_doe.io import write_json

GAP_DEFINITION = (
    "nrmse: sqrt(max(mean(r^2) - sigma^2, 0)) / range(measured), r = measured - model with "
    "the sensor bias and drift removed within the declared accuracy, sigma the white-noise "
    "level estimated from the record (noise no model removes); gap_*_raw: RMS(measured - "
    "model) / range(measured), nothing removed"
)
HEAD_VS_FRAME_FRICTION = (
    "A free decay of a mounted head cannot tell head-suspension friction from frame (hinge) "
    "friction: both remove energy at a constant force. A force–displacement loop of the head "
    "suspension alone (hysteresis half-width = head friction), a quasi-static raise/lower of "
    "the frame with the head blocked (frame friction), or line tests at several speeds "
    "(head friction acts on the strip mode near the dropper-passing frequency, frame friction "
    "on the span-frequency motion of the whole head) separate them."
)


def _candidate_rows(problem: Problem, outcome: SearchOutcome) -> list[dict]:
    rows = []
    for c in sorted(
        outcome.candidates, key=lambda c: c.delta_bic if np.isfinite(c.delta_bic) else np.inf
    ):
        rows.append(
            {
                "name": c.name,
                "gap_after": c.gap_after,
                "gap_after_raw": raw_nrmse(problem, c.result),
                "delta_bic": c.delta_bic if np.isfinite(c.delta_bic) else None,
                "fitted": c.result.values,
                "category": c.category,
                "n_eff": c.result.n_eff,
                "held_back_ratio": c.held_back_ratio,
            }
        )
    return rows


def _corrected_values(case: Case, outcome: SearchOutcome) -> dict[str, float]:
    values = dict(case.problem.base)
    values.update(outcome.null.values)
    if outcome.verdict == "explained":
        values.update(outcome.chosen.result.values)
    return values


def diagnose(exp: KindExperiment) -> tuple[Case, SearchOutcome]:
    """The decision part alone (no files): the case and the search outcome.

    Every kind's library is extended by the measurement-chain effects
    (:mod:`panto_doe.discrepancy.measurement`), scaled by the record's dominant period, and
    by the force sensor's inertia where the problem states the sensed mass (line tests),
    then cut to the experiment's ``candidates:`` when it names some.
    """
    kind = EXPERIMENT_KINDS[exp.kind]
    case = kind.build_case(exp)
    p = case.problem
    first = p.channel == p.channel[0]
    period = 1.0 / max(dominant_frequency_hz(p.t[first], p.y[first]), 1e-9)
    library = case.library + measurement_effects((p.kind,), period, p.sensed_mass_kg)
    inapplicable = sorted(set(exp.candidates) - {e.name for e in library})
    if inapplicable:  # e.g. an FE-line effect on a lumped line, sensor_inertia without strips
        raise InputError(
            "these candidates do not apply to this record's model (it has not their parameters)",
            file=str(exp.path),
            field="candidates",
            value=inapplicable,
            allowed=", ".join(e.name for e in library),
        )
    library = restrict(library, exp.candidates)  # the experiment's candidates: (default all)
    outcome = search(
        p,
        library,
        case.seeds_of,
        case.refit,
        max_nfev=case.max_nfev,
        all_pairs=case.all_pairs,
        n_pair_finalists=case.n_pair_finalists,
        tol=case.tol,
        screen_pairs=case.screen_pairs,
        plausible=case.plausible,
        # a gain error within the sensor's declared accuracy (of its range) is no effect
        tolerance={GAIN: exp.sensor.bias_fraction, **case.tolerance},
    )
    kind.review(exp, case.problem, outcome)
    return case, outcome


def run_discrepancy(
    experiment_yaml_path: str | Path, out_dir: str | Path, intervals: bool = True
) -> dict:
    """Run the whole workflow on one experiment file; write the artefacts; return the summary.

    ``intervals``: the named effect's 95 % intervals and correlations
    (:mod:`panto_doe.discrepancy.intervals`; False skips them).
    """
    exp = load_experiment(experiment_yaml_path)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    case, outcome = diagnose(exp)
    chosen = outcome.chosen if outcome.verdict == "explained" else None
    after = chosen.result if chosen else outcome.null
    summary = {
        "verdict": outcome.verdict,
        "named_effect": chosen.name if chosen else None,
        "category": chosen.category if chosen else None,
        "fitted": dict(after.values) if chosen else {},
        "gap_metric": "nrmse",
        "gap_before": outcome.gap_before,
        "gap_after": chosen.gap_after if chosen else outcome.gap_before,
        "gap_definition": GAP_DEFINITION,
        "gap_before_raw": raw_nrmse(case.problem, outcome.null),
        "gap_after_raw": raw_nrmse(case.problem, after),
        "candidates": _candidate_rows(case.problem, outcome),
        "kind": exp.kind,
        "experiment": str(exp.path),
        "best_candidate": outcome.chosen.name if outcome.chosen else None,
        "systematic_closure": outcome.systematic_closure,
        "margins": {
            "delta_bic": DELTA_BIC_MARGIN,
            "systematic_closure": MIN_SYSTEMATIC_CLOSURE,
            "held_back_rss_ratio": 1.0,
        },
        "noise_std": case.problem.sigma.tolist(),
        "sensor_nuisance": {
            str(k): {"bias": b, "drift": d} for k, (b, d) in after.nuisance.items()
        },
        "fingerprint": {
            "measured": case.fingerprint,
            "residual_before": residual_fingerprint(
                case.problem.t, outcome.null.residual, case.problem.y
            ),
        },
        "notes": list(outcome.notes),
        "parameter_drift": dict(chosen.drift) if chosen else {},
        "objections": {c.name: c.objection for c in outcome.candidates if c.objection},
    }
    if outcome.verdict == "unexplained" and not outcome.notes:
        summary["notes"].append(
            f"best candidate {outcome.chosen.name} closes only "
            f"{outcome.systematic_closure:.0%} of the systematic gap (needs "
            f"{MIN_SYSTEMATIC_CLOSURE:.0%}); see fingerprint.residual_before"
        )
    if chosen and any("friction" in e.name for e in chosen.effects):
        summary["notes"].append(HEAD_VS_FRAME_FRICTION)
    if chosen and chosen.drift:
        summary["notes"].append(
            f"{' and '.join(chosen.drift)} changed within the declared accuracy of the base "
            f"value (tolerance): parameter_drift beside {chosen.name}, not a second effect"
        )
    base = case.problem.base
    drifted = (
        [e.name for e in chosen.effects if category(e, base) == PARAMETER_DRIFT] if chosen else []
    )
    if drifted:  # per effect: in a pair the other partner may well be missing physics
        summary["notes"].append(
            f"{' and '.join(drifted)}: parameter drift (a value of the base model "
            "changed), not missing physics"
        )
    values = _corrected_values(case, outcome)
    p = case.problem
    base_pred = p.output(outcome.null.values)
    corr_pred = p.output(values)
    kind_outputs = case.outputs
    extra = kind_outputs.summary(
        p, {**p.base, **outcome.null.values}, values, summary["named_effect"]
    )
    summary["notes"] = extra.pop("notes") + summary["notes"]
    summary.update(extra)
    doc = kind_outputs.corrected_doc(values, summary)
    curves = kind_outputs.curves(p, base_pred, corr_pred)
    if intervals and chosen:
        units = summary.get("parameter_units", {})
        summary.update(
            summary_entries(p, chosen.effects, case.refit, chosen.result, exp.refit, units)
        )
    outputs.write_parameter_set(doc, out / "corrected_model.yaml")
    outputs.comparison_figure(curves, out / "comparison.png")
    outputs.fingerprint_figure(
        p.t,
        outcome.null.residual,
        after.residual,
        kind_outputs.unit,
        out / "residual_fingerprint.png",
    )
    outputs.ranking_figure(summary["candidates"], DELTA_BIC_MARGIN, out / "candidate_ranking.png")
    write_json(out / "discrepancy.json", summary)
    outputs.write_report(summary, out)
    return summary

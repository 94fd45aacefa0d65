"""Start values of the driven fits: the equation-error estimate of the parameters linear
in the law, and fixed starts across the record's ranges."""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy.driven.filtering import InverseDynamics
from panto_doe.discrepancy.driven.library import driven_effects
from panto_doe.discrepancy.driven.schema import OPTIONAL_SYSTEM_FIELDS, SYSTEM_FIELDS
from panto_doe.discrepancy.fitting import Problem, fit


def _linear_estimate(inv: InverseDynamics, names: list[str], problem_values: dict) -> dict:
    """Equation-error least squares of the parameters linear in the law (mass, K, C, P, k3,
    c2, F with the sign of ẋ) from the filtered record ``inv``: the classic start of an
    output-error fit. Other names (S, K_B) keep their values."""
    regressors = inv.regressors()
    free = [n for n in names if n in regressors]
    if not free:
        return {}
    fixed = {**problem_values, **{n: 0.0 for n in free}}
    target = inv.y - inv.predict(fixed)
    coef = np.linalg.lstsq(np.column_stack([regressors[n] for n in free]), target, rcond=None)[0]
    return dict(zip(free, coef.tolist(), strict=True))


def driven_seeds(inv: InverseDynamics, problem: Problem, scales, refit):
    """Start values per effect: the equation-error estimate of the effect's (and refits')
    linear parameters, the base values, and fixed starts across the range."""
    refit_names = [p.name for p in refit]
    seeds: dict[str, list[dict[str, float]]] = {}
    for eff in driven_effects(scales):
        own = list(eff.names)
        lin = _linear_estimate(inv, own + refit_names, problem.base)
        starts = [lin] if lin else []
        if eff.name == "end_stop":
            for s in np.linspace(scales["x_min"], scales["x_max"], 8)[1:-1]:
                for kb in (3.0, 10.0):
                    k = max(problem.base["stiffness_N_per_m"], scales["force"] / scales["position"])
                    starts.append(
                        {
                            "end_stop_distance_m": float(s),
                            "end_stop_stiffness_N_per_m": kb * k,
                            **{n: lin[n] for n in refit_names if n in lin},
                        }
                    )
        else:
            p = eff.params[0]
            for v in np.geomspace(p.scale * 0.05, p.scale * 20, 6):
                starts.append({p.name: float(v)})
        seeds[eff.name] = starts
    return lambda eff: seeds.get(eff.name, [])


def null_start(inv: InverseDynamics, problem: Problem, refit) -> dict[str, float]:
    """Start of the base-model fit: declared values or their equation-error estimate."""
    names = [p.name for p in refit if p.name in SYSTEM_FIELDS + OPTIONAL_SYSTEM_FIELDS]
    lin = _linear_estimate(inv, names, problem.base)
    declared = {p.name: problem.base[p.name] for p in refit}
    if not lin:
        return declared
    candidate = {**declared, **lin}
    specs = list(refit)
    trial = [fit(problem, specs, [s], max_nfev=1) for s in (declared, candidate)]
    return candidate if trial[1].rss < trial[0].rss else declared

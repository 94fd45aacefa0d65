"""A fit that descends on a coarse prediction and finishes on the accurate one:
it must end where a fit on the accurate prediction alone ends (fitting.Problem.coarse,
fitting._finish), on a toy problem and on free decays with sticking friction and an end
stop crossed, the cases where the fast rig's numerical error is largest."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest
import yaml
from generators.rig_generator import Sensor, TrueRig, experiment_blocks, record

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.effects import LIBRARY, ParamSpec
from panto_doe.discrepancy.fitting import FINISH_COST_TOL, Problem, fit
from panto_doe.discrepancy.rig_problem import COARSE_STEP_S, rig_problem

T_S = np.linspace(0.0, 10.0, 2000)
F1 = np.sin(2 * np.pi * 0.7 * T_S)
F2 = np.cos(2 * np.pi * 3.1 * T_S)
SPECS = (
    ParamSpec("a", -10.0, 10.0, 1.0, (0.5, 2.0), "toy"),
    ParamSpec("b", -10.0, 10.0, 1.0, (0.5, 2.0), "toy"),
)


def _exact(v: dict[str, float]) -> np.ndarray:
    return v["a"] * F1 + v["b"] * F2


def _toy(coarse_error: float) -> Problem:
    """y = a f₁ + b f₂ + noise; the coarse prediction is off by ``coarse_error`` of f₁ in a
    and carries a smooth error of its own, as a coarser integration step would."""
    rng = np.random.default_rng(5)
    y = 1.5 * F1 + 0.8 * F2 + rng.normal(0.0, 0.05, T_S.size)
    problem = Problem(
        "toy", {"a": 0.0, "b": 0.0}, T_S, y, np.zeros(T_S.size, int), _exact, 0.01, 0.01
    )
    wrong = np.sin(2 * np.pi * 0.35 * T_S)
    rough = dataclasses.replace(
        problem,
        predict=lambda v: v["a"] * (1 + coarse_error) * F1 + v["b"] * F2 + 0.02 * wrong,
    )
    return dataclasses.replace(problem, coarse=rough)


def test_toy_fit_finishes_where_the_accurate_fit_ends():
    problem = _toy(coarse_error=0.02)
    direct = fit(dataclasses.replace(problem, coarse=None), SPECS, [{"a": 0.0, "b": 0.0}])
    two_level = fit(problem, SPECS, [{"a": 0.0, "b": 0.0}])
    on_coarse = fit(problem.coarse, SPECS, [{"a": 0.0, "b": 0.0}])
    # the coarse optimum alone is 2 % off in a (≈ 15 standard errors of 0.002) ...
    assert abs(on_coarse.values["a"] - direct.values["a"]) > 0.02
    # ... the finished fit is the accurate optimum: its χ² within the finish tolerance
    chi2 = (two_level.rss - direct.rss) / 0.05**2
    assert chi2 <= 2 * FINISH_COST_TOL
    assert two_level.values["a"] == pytest.approx(direct.values["a"], abs=2e-4)


def _decay(tmp_path, rig: TrueRig, base: TrueRig):
    t, y = record(rig, Sensor(), np.random.default_rng(8), duration_s=2.0)
    pd.DataFrame({"time_s": t, "displacement_m": y}).to_csv(tmp_path / "m.csv", index=False)
    doc = {"kind": "free_decay", "data": "m.csv", **experiment_blocks(base)}
    (tmp_path / "e.yaml").write_text(yaml.safe_dump(doc))
    return rig_problem(load_experiment(tmp_path / "e.yaml"))


SPEC = {p.name: p for e in LIBRARY for p in e.params}


@pytest.mark.parametrize(
    ("rig", "base", "names"),
    [
        (TrueRig(coulomb_N=0.6), TrueRig(), ("friction_N", "viscous_damping_Ns_per_m")),
        (  # crossed every cycle (25 → 5 mm), the base model's stop stiffer
            TrueRig(stop_at_m=0.02),
            TrueRig(stop_at_m=0.02, stop_stiffness_N_per_m=9000.0),
            ("end_stop_distance_m", "end_stop_stiffness_N_per_m"),
        ),
    ],
    ids=["sticking_friction", "end_stop_crossed"],
)
def test_rig_fit_finishes_where_the_accurate_fit_ends(tmp_path, rig, base, names):
    """Sticking and the kink make the fast rig first order; its coarse step's error is then
    largest. Both fits start from the base values; the two-level one must end no worse than
    the accurate one beyond the finish tolerance (in χ² = RSS/σ̂²)."""
    problem = _decay(tmp_path, rig, base)
    assert problem.coarse is not None and COARSE_STEP_S > 0
    specs = [SPEC[n] for n in names]
    start = [{n: problem.base[n] for n in names}]
    direct = fit(dataclasses.replace(problem, coarse=None), specs, start)
    two_level = fit(problem, specs, start)
    sigma2 = float(problem.sigma[0]) ** 2
    assert (two_level.rss - direct.rss) / sigma2 <= 2 * FINISH_COST_TOL

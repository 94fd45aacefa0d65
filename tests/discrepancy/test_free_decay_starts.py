"""The free decay's friction start finds the narrow basin of the stick-slip cost."""

from __future__ import annotations

import numpy as np
import pytest
from interval_coverage import Case, free_decay_record

from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.effects import effect
from panto_doe.discrepancy.fitting import evaluate, fit
from panto_doe.discrepancy.rig_problem import rig_problem, zoomed_start


def test_zoomed_friction_start_reaches_the_basin_the_fixed_starts_miss(tmp_path) -> None:
    """Record 8005 of scripts/interval_coverage.py (friction 0.94 N, sticking after a few
    cycles): the best of the effect's fixed starts lies in another basin (0.75 N; the
    descent from it ended at 0.76 N, a local minimum), the zoomed start within 3 % of the
    truth (the basin's half-width, measured) and the descent from it within 1 % (the
    interval's half-width is 0.3 %)."""
    seed = 8005
    path, truth = free_decay_record(
        tmp_path, Case("free_decay", "friction", seed), np.random.default_rng(seed)
    )
    problem = rig_problem(load_experiment(path))
    friction = effect("friction", "free_decay")
    fixed = [start["friction_N"] for start in friction.seeds]
    mask = np.ones(problem.y.size, bool)
    best_fixed = min(fixed, key=lambda f: evaluate(problem.coarse, {"friction_N": f}, 1, mask).rss)
    true = truth["friction_N"]
    assert abs(best_fixed / true - 1) > 0.1
    start = zoomed_start(problem, "friction_N", min(fixed), max(fixed))
    assert start["friction_N"] == pytest.approx(true, rel=0.03)
    fitted = fit(problem, list(friction.params), [start]).values["friction_N"]
    assert fitted == pytest.approx(true, rel=0.01)


#: (hidden effect, record, its parameter) of scripts/interval_coverage.py's free decays
RECORDS = [
    ("stiffness", 8201, "stiffness_N_per_m"),
    ("preload", 8301, "preload_N"),
    ("progressive_stiffness", 8503, "progressive_stiffness_N_per_m3"),
]


@pytest.mark.slow
@pytest.mark.parametrize(("hidden", "seed", "name"), RECORDS)
def test_zoomed_start_reaches_the_basins_of_the_frequency_effects(
    tmp_path, hidden, seed, name
) -> None:
    """Records 8201 (K 1219 N/m), 8301 (P 13.66 N) and 8503 (k3 2.134e5 N/m³): the descent
    from the base model's value ends in another minimum (the search's K 1119, P 12.37,
    k3 1.88e5), the one from the zoom over the effect's physical range within 0.1 % (the
    intervals' half-widths are ≤ 0.1 % on these cells, and the other minima 5–12 % off)."""
    path, truth = free_decay_record(
        tmp_path, Case("free_decay", hidden, seed), np.random.default_rng(seed)
    )
    problem = rig_problem(load_experiment(path))
    spec = effect(hidden, "free_decay").params[0]
    from_base = fit(problem, [spec], [{name: problem.base[name]}]).values[name]
    assert abs(from_base / truth[name] - 1) > 0.05
    start = zoomed_start(problem, name, *spec.physical)
    assert fit(problem, [spec], [start]).values[name] == pytest.approx(truth[name], rel=1e-3)

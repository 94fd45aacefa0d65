"""Sobol' indices and Morris screening through the project's own path — the sobol / morris
design (SALib's samples), the runner, the analysis — on test functions with analytic
indices (Ishigami, Sobol's g-function): the indices lie within their confidence intervals
of the analytic values, and Morris ranks the g-function's inputs in the order of their
coefficients."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from analytic_functions import G_COEFFICIENTS, g_function, g_indices, ishigami, ishigami_indices

from panto_doe.doe.analysis import SAMPLE_ANALYSES, morris_indices, sobol_indices
from panto_doe.doe.designs.design import Design
from panto_doe.doe.designs.morris_design import morris_sample
from panto_doe.doe.designs.registry import DESIGN_TYPES, SAMPLE_ANALYSIS_NAMES
from panto_doe.doe.designs.sobol_design import sobol_sample
from panto_doe.doe.factors import Factor
from panto_doe.doe.runner import run_batch
from panto_doe.errors import InputError

ISHIGAMI_FACTORS = [Factor(f"x{i}", low=-math.pi, high=math.pi) for i in (1, 2, 3)]
G_FACTORS = [Factor(f"x{i + 1}", low=0.0, high=1.0) for i in range(len(G_COEFFICIENTS))]


def _evaluated(design: Design, fn: object) -> pd.DataFrame:
    """The design's runs through the runner (in run order), joined to its rows."""
    table = design.natural
    ordered = design.in_run_order()
    runs = ordered[design.factor_names].to_dict("records")
    ids = [f"r{i:05d}" for i in ordered["std_order"]]
    batch = run_batch(fn, runs, run_ids=ids, backend="serial", progress=False)
    assert (batch["status"] == "ok").all()
    table = table.assign(run_id=[f"r{i:05d}" for i in table["std_order"]])
    return table.merge(batch[["run_id", "y"]], on="run_id")


def _sobol(factors: list[Factor], fn: object, n: int, second_order: bool = False) -> tuple:
    design = sobol_sample(factors, n, second_order=second_order, seed=1)
    data = _evaluated(design, fn).sample(frac=1.0, random_state=0)  # rows in any order
    tables = sobol_indices(data, "y", design.info, seed=1)
    return tables["sensitivity"], tables.get("sensitivity_s2")


def _within_intervals(table: pd.DataFrame, analytic: dict[str, tuple[float, float]]) -> None:
    for row in table.itertuples():
        s1, st = analytic[row.factor]
        assert abs(row.S1 - s1) <= row.S1_conf, (row.factor, row.S1, s1, row.S1_conf)
        assert abs(row.ST - st) <= row.ST_conf, (row.factor, row.ST, st, row.ST_conf)


def test_ishigami_indices_within_their_intervals_of_the_analytic_values() -> None:
    # N = 1024 as in SALib's Ishigami example; second order gives S13 too
    table, second = _sobol(ISHIGAMI_FACTORS, ishigami, 1024, second_order=True)
    _within_intervals(table, ishigami_indices())
    # the intervals are informative: narrower than 0.1 of the variance at N = 1024 (the
    # largest bootstrap half-width here is 0.085, of ST of x1), so a wrong ordering of the
    # responses (indices of noise) cannot hide inside them
    assert table[["S1_conf", "ST_conf"]].to_numpy().max() < 0.1
    s13 = second.set_index(["factor_1", "factor_2"]).loc[("x1", "x3")]
    analytic_s13 = ishigami_indices()["x3"][1]  # x3 acts only through its pair with x1
    assert abs(s13["S2"] - analytic_s13) <= s13["S2_conf"]


def test_g_function_indices_within_their_intervals_of_the_analytic_values() -> None:
    table, second = _sobol(G_FACTORS, g_function, 512)
    assert second is None
    _within_intervals(table, g_indices())
    assert table["ST_conf"].max() < 0.1  # informative intervals (as above; largest 0.094)


def test_morris_ranks_the_g_function_inputs_by_their_coefficients() -> None:
    design = morris_sample(G_FACTORS, 20, levels=4, seed=1)
    data = _evaluated(design, g_function)
    table = morris_indices(data, "y", design.info, seed=1)["sensitivity"]
    assert list(table.columns) == ["factor", "mu_star", "mu_star_conf", "sigma"]
    mu = table.set_index("factor")["mu_star"]
    # a = 0, 0.5, 3, 9 in that order of importance; the two a = 99 inputs least of all
    assert mu["x1"] > mu["x2"] > mu["x3"] > mu["x4"] > max(mu["x5"], mu["x6"])
    assert (table["mu_star_conf"] >= 0).all() and (table["sigma"] > 0).all()


def test_sample_sizes_and_order_are_saltellis_and_morriss() -> None:
    sobol = sobol_sample(ISHIGAMI_FACTORS, 8, seed=3)
    assert sobol.n_runs == 8 * (3 + 2)
    assert sobol_sample(ISHIGAMI_FACTORS, 8, second_order=True, seed=3).n_runs == 8 * (2 * 3 + 2)
    x = sobol.natural.sort_values("std_order")[sobol.factor_names].to_numpy()
    a, ab1 = x[0::5], x[1::5]  # A and A with column 1 from B: only column 1 differs
    assert np.all(a[:, 1:] == ab1[:, 1:]) and np.all(a[:, 0] != ab1[:, 0])
    morris = morris_sample(ISHIGAMI_FACTORS, 5, levels=4, seed=3)
    assert morris.n_runs == 5 * (3 + 1)
    steps = np.diff(morris.natural.sort_values("std_order")[morris.factor_names].to_numpy(), axis=0)
    within = np.delete(steps, np.s_[3::4], axis=0)  # steps inside each trajectory of 4 points
    assert np.all(np.count_nonzero(within, axis=1) == 1)  # one factor moves per step
    assert sorted(sobol.natural["run_order"]) == list(range(1, sobol.n_runs + 1))


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: sobol_sample(ISHIGAMI_FACTORS, 100), "base_samples"),
        (lambda: morris_sample(ISHIGAMI_FACTORS, 1), "trajectories"),
        (lambda: morris_sample(ISHIGAMI_FACTORS, 4, levels=5), "levels"),
        (
            lambda: sobol_sample([Factor("x", low=0.0, high=1.0, distribution="normal")], 8),
            "x.distribution",
        ),
    ],
)
def test_samples_salib_would_misuse_are_refused(build: object, field: str) -> None:
    with pytest.raises(InputError) as error:
        build()
    assert error.value.field == field and error.value.allowed


def test_analysis_refuses_an_incomplete_sample() -> None:
    design = sobol_sample(ISHIGAMI_FACTORS, 8, seed=1)
    data = _evaluated(design, ishigami)
    lost = data.assign(y=np.where(data["std_order"] == 7, np.nan, data["y"]))
    with pytest.raises(InputError, match="1 of 40 have none"):
        sobol_indices(lost, "y", design.info, seed=1)
    with pytest.raises(InputError, match="whole sample"):
        sobol_indices(data.iloc[:-1], "y", design.info, seed=1)
    with pytest.raises(InputError, match="same in every run"):
        sobol_indices(data.assign(y=1.0), "y", design.info, seed=1)


def test_every_sample_analysis_is_registered_with_its_design() -> None:
    assert set(SAMPLE_ANALYSES) == set(SAMPLE_ANALYSIS_NAMES)
    for name in SAMPLE_ANALYSIS_NAMES:
        assert DESIGN_TYPES[name].analyses == (name,)

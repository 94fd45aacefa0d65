"""Analysis: published effects and Lenth statistics, pooling, lost runs, surfaces, sensitivity."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import statsmodels.formula.api as smf

from panto_doe.doe import (
    Factor,
    central_composite,
    factorial_anova,
    factorial_effects,
    fit_response_surface,
    full_factorial_2level,
    latin_hypercube,
    lenth,
    lhs_sensitivity,
)
from panto_doe.doe.analysis import LostRunsWarning
from panto_doe.errors import InputError

DATA = Path(__file__).parent / "data"


def read(name: str) -> pd.DataFrame:
    return pd.read_csv(DATA / name, comment="#")


@pytest.fixture(scope="module")
def montgomery():
    data = read("montgomery_example_6_2.csv")
    return factorial_effects(data, list("ABCD"), "filtration_rate_gal_per_h")


def test_montgomery_example_6_2_effects(montgomery):
    # Published effects (Montgomery 2013, Example 6.2); exact in binary floating point up to
    # the rounding of a 16-run least-squares solve.
    assert montgomery.effect("A") == pytest.approx(21.625, abs=1e-9)
    assert montgomery.effect("A:C") == pytest.approx(-18.125, abs=1e-9)
    assert montgomery.effect("A:D") == pytest.approx(16.625, abs=1e-9)
    assert montgomery.intercept == pytest.approx(70.0625, abs=1e-9)


def test_montgomery_example_6_2_active_set_by_lenth(montgomery):
    stats = lenth(montgomery.table["effect"])
    active = set(montgomery.table.loc[montgomery.table["abs_effect"] > stats.me, "term"])
    assert active == {"A", "C", "D", "A:C", "A:D"}
    # the half-normal view: the five active effects are the five largest
    largest = set(montgomery.table.nlargest(5, "abs_effect")["term"])
    assert largest == active


def test_montgomery_pooled_anova_matches_the_reduced_model(montgomery):
    result = factorial_anova(montgomery, pooling="lenth")
    assert result.model_terms == ["A", "C", "D", "A:C", "A:D"]
    assert result.pooling_rule.startswith("lenth")
    table = result.table.set_index("term")
    # SS = N * effect^2 / 4 for a 2^4 (Montgomery eq. 6.12): A 1870.5625, error 10 df
    assert table.loc["A", "sum_sq"] == pytest.approx(16 * 21.625**2 / 4)
    assert table.loc["Residual", "df"] == 10


@pytest.mark.parametrize(
    ("response", "pse", "me", "sme"),
    [
        ("tensile_strength", 0.225, 0.58, 1.17),  # Lenth (1989) Example II
        ("isatin_yield", 0.114, 0.29, 0.60),  # Lenth (1989) Example IV
    ],
)
def test_lenth_1989_examples(response, pse, me, sme):
    # compared to the published precision: PSE to 3 decimals, ME and SME to 2
    stats = lenth(contrast_effects(read("box_meyer_1986.csv"), response))
    assert round(stats.pse, 3) == pse
    assert round(stats.me, 2) == me
    assert round(stats.sme, 2) == sme


def contrast_effects(data: pd.DataFrame, response: str) -> np.ndarray:
    """Effects of the 15 contrasts X1..X15 (the 2^4 in X1, X2, X4, X8, all interactions)."""
    base = ["X1", "X2", "X4", "X8"]
    effects = factorial_effects(data, base, response)
    return effects.table["effect"].to_numpy()


def test_box_meyer_contrast_columns_are_the_yates_products():
    # Checks the transcription: X_j is the product of the base columns of j's binary digits.
    data = read("box_meyer_1986.csv")
    base = {1: "X1", 2: "X2", 4: "X4", 8: "X8"}
    for j in range(1, 16):
        product = np.prod([data[base[b]] for b in base if j & b], axis=0)
        assert np.array_equal(data[f"X{j}"], product), j


def test_seed_table_3_effects_reproduce_the_printed_effects():
    data = read("larsson_drugge_table3.csv")
    printed = read("larsson_drugge_table3_effects.csv").set_index("term")["printed_effect_N"]
    for term in printed.index:  # the printed sign columns are the products of C, K, F, S
        product = np.prod([data[f] for f in term.split(":")], axis=0)
        assert np.array_equal(data[term], product), term
    effects = factorial_effects(data, ["C", "K", "F", "S"], "sum_std_N")
    computed = effects.table.set_index("term")["effect"]
    # The paper prints effects rounded to whole newtons, its halves rounded either way
    # (S 6.5 -> 6, C:K -2.5 -> -3), so "published precision" is |computed - printed| <= 0.5
    # (+1e-9 for the floating-point error of the least-squares solve).
    half = 0.5 + 1e-9
    for term in ("C", "K", "F", "S", "C:F"):
        assert abs(computed[term] - printed[term]) <= half, term
    # the paper's C:S (+4) does not follow from its values: they give -3.75
    assert computed["C:S"] == pytest.approx(-3.75)
    others = printed.drop("C:S")
    # every other printed effect is the computed one to whole newtons
    assert np.all(np.abs(computed[others.index] - others) <= half)


def test_unreplicated_anova_needs_a_pooling_rule(montgomery):
    with pytest.raises(InputError, match="no residual degrees of freedom"):
        factorial_anova(montgomery, pooling="none")
    pooled = factorial_anova(montgomery, pooling="order", pool_order=3)
    assert pooled.df_resid == 5
    assert set(pooled.pooled_terms) == {"A:B:C", "A:B:D", "A:C:D", "B:C:D", "A:B:C:D"}
    assert "order >= 3" in pooled.pooling_rule


def test_replicated_design_uses_pure_error_without_pooling():
    d = full_factorial_2level([Factor(n, 0, 1) for n in "ABC"], replicates=2, seed=3)
    rng = np.random.default_rng(0)
    data = d.coded.copy()
    data["y"] = 10 + 3 * data["A"] - 2 * data["B"] * data["C"] + rng.normal(0, 0.5, len(data))
    result = factorial_anova(factorial_effects(data, list("ABC"), "y"), pooling="auto")
    assert result.pooling_rule.startswith("none")
    assert result.df_resid == 8
    # statsmodels on the same full model gives the same residual mean square
    fit = smf.ols("y ~ A*B*C", data=data).fit()
    assert result.table.set_index("term").loc["Residual", "mean_sq"] == pytest.approx(fit.scale)


def test_predicted_r2_equals_leave_one_out_refits(montgomery):
    result = factorial_anova(montgomery, pooling="lenth")
    data = montgomery.data
    formula = "y ~ A + C + D + A:C + A:D"
    frame = data.rename(columns={"filtration_rate_gal_per_h": "y"})
    press = 0.0
    for i in range(len(frame)):
        fit = smf.ols(formula, data=frame.drop(index=i)).fit()
        press += float((frame.loc[i, "y"] - fit.predict(frame.loc[[i]]).iloc[0]) ** 2)
    assert result.press == pytest.approx(press, rel=1e-9)
    total = float(((frame["y"] - frame["y"].mean()) ** 2).sum())
    assert result.pred_r2 == pytest.approx(1 - press / total, rel=1e-9)


def test_lost_run_is_named_and_effects_come_from_the_remaining_runs():
    d = full_factorial_2level([Factor(n, 0, 1) for n in "ABCD"], seed=0)
    data = d.coded.copy()
    # noise-free response with main effects and two-factor interactions only
    data["y"] = (
        50 + 4 * data["A"] - 3 * data["B"] + 2 * data["A"] * data["C"] - data["C"] * data["D"]
    )
    data.loc[data["std_order"] == 6, "y"] = np.nan
    with pytest.warns(LostRunsWarning, match="std_order: 6"):
        effects = factorial_effects(data, list("ABCD"), "y", max_order=2)
    assert effects.lost_runs == [6]
    e = effects.table.set_index("term")["effect"]
    assert e["A"] == pytest.approx(8.0) and e["B"] == pytest.approx(-6.0)
    assert e["A:C"] == pytest.approx(4.0) and e["C:D"] == pytest.approx(-2.0)
    assert abs(e["B:D"]) < 1e-9
    # Type II and III differ in general but both run on the unbalanced data
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LostRunsWarning)
        for typ in (2, 3):
            assert factorial_anova(effects, pooling="order", pool_order=2, typ=typ).df_resid == 10


def test_missing_rows_count_as_lost_runs():
    d = full_factorial_2level([Factor(n, 0, 1) for n in "ABC"], seed=0)
    data = d.coded.copy()
    data["y"] = 1.0 + data["A"]
    present = data[data["std_order"] != 3]
    with pytest.warns(LostRunsWarning, match="std_order: 3"):
        effects = factorial_effects(
            present, list("ABC"), "y", max_order=1, expected_ids=list(range(1, 9))
        )
    assert effects.lost_runs == [3]


def test_fractional_design_estimates_each_alias_chain_once():
    from panto_doe.doe import fractional_factorial

    d = fractional_factorial([Factor(n, 0, 1) for n in "ABCD"], generators=["D=-ABC"], seed=0)
    data = d.coded.copy()
    data["y"] = 3 * data["A"] + data["D"]
    effects = factorial_effects(data, list("ABCD"), "y")
    table = effects.table.set_index("term")
    assert len(table) == 7
    assert table.loc["A:B", "aliases"] == "-C:D"
    assert table.loc["D", "effect"] == pytest.approx(2.0)


def test_response_surface_recovers_the_stationary_point_and_lack_of_fit():
    factors = [Factor("T_degC", 100.0, 200.0), Factor("t_min", 10.0, 30.0)]
    d = central_composite(factors, center_points=5, seed=2)
    x1, x2 = d.coded["T_degC"], d.coded["t_min"]
    rng = np.random.default_rng(1)
    data = d.natural.copy()
    # maximum at coded (0.3, -0.2): y = 90 - 5(x1-0.3)^2 - 3(x2+0.2)^2 + (x1-0.3)(x2+0.2)
    u, v = x1 - 0.3, x2 + 0.2
    data["y"] = 90 - 5 * u**2 - 3 * v**2 + u * v + rng.normal(0, 1e-6, len(data))
    rs = fit_response_surface(
        data, ["T_degC", "t_min"], "y", bounds={"T_degC": (100, 200), "t_min": (10, 30)}
    )
    assert rs.nature == "maximum"
    assert np.allclose(rs.stationary_coded, [0.3, -0.2], atol=1e-5)
    assert np.allclose(rs.stationary_natural, [165.0, 18.0], atol=1e-3)
    assert rs.stationary_response == pytest.approx(90.0, abs=1e-4)
    assert np.all(rs.eigenvalues < 0)
    assert {"Lack of fit", "Pure error"} <= set(rs.anova.table["term"])


def test_response_surface_saddle():
    d = central_composite([Factor("a", -1, 1), Factor("b", -1, 1)], center_points=3, seed=0)
    data = d.coded.copy()
    data["y"] = data["a"] ** 2 - data["b"] ** 2
    rs = fit_response_surface(data, ["a", "b"], "y")
    assert rs.nature == "saddle"
    assert np.allclose(sorted(rs.eigenvalues), [-1.0, 1.0])


def test_lhs_sensitivity_orders_inputs():
    factors = [Factor("a", 0, 1), Factor("b", 0, 1), Factor("c", 0, 1)]
    d = latin_hypercube(factors, 60, seed=5)
    data = d.natural.copy()
    rng = np.random.default_rng(2)
    data["y"] = 4 * data["a"] + np.exp(3 * data["b"]) + rng.normal(0, 0.05, len(data))
    table = lhs_sensitivity(data, ["a", "b", "c"], "y").set_index("term")
    assert table.loc["b", "prcc"] > 0.95 and table.loc["a", "prcc"] > 0.8
    assert abs(table.loc["c", "prcc"]) < 0.4  # inert input: |PRCC| small (60 runs)
    assert table.loc["c", "prcc_p"] > 0.01
    assert 0.0 < table.attrs["r2"] <= 1.0


def test_response_surface_on_lhs_data_and_its_plots(tmp_path):
    from panto_doe.doe.plots import contour_plot, residual_plots

    factors = [Factor("C_Ns_per_m", 1.0, 10.0), Factor("F_N", 0.1, 1.0)]
    d = latin_hypercube(factors, 30, seed=4)
    data = d.natural.copy()
    c, f = d.coded["C_Ns_per_m"], d.coded["F_N"]
    data["sum_std_N"] = 20 - 3 * c - 2 * f + 1.5 * c * f + 2 * c**2 + f**2  # minimum inside
    bounds = {"C_Ns_per_m": (1.0, 10.0), "F_N": (0.1, 1.0)}
    rs = fit_response_surface(data, ["C_Ns_per_m", "F_N"], "sum_std_N", bounds=bounds)
    coefficients = rs.anova.coefficients.set_index("term")["coefficient"]
    expected = {
        "Intercept": 20,
        "C_Ns_per_m": -3,
        "F_N": -2,
        "C_Ns_per_m:F_N": 1.5,
        "C_Ns_per_m^2": 2,
        "F_N^2": 1,
    }
    for term, value in expected.items():  # noise-free: exact up to solver rounding
        assert coefficients[term] == pytest.approx(value, abs=1e-9), term
    assert rs.nature == "minimum"
    written = contour_plot(rs, tmp_path / "contour") + residual_plots(rs.anova, tmp_path / "res")
    assert sorted(p.name for p in written) == [
        "contour.png",
        "contour.svg",
        "res.png",
        "res.svg",
    ]
    assert all(p.stat().st_size > 1000 for p in written)


def test_lack_of_fit_splits_the_residual_and_detects_a_cubic_term():
    d = central_composite([Factor("a", -1, 1), Factor("b", -1, 1)], center_points=5, seed=0)
    data = d.coded.copy()
    rng = np.random.default_rng(7)
    data["y"] = 3 * data["a"] ** 3 + rng.normal(0, 0.05, len(data))  # not quadratic
    table = fit_response_surface(data, ["a", "b"], "y").anova.table.set_index("term")
    centre = data.loc[data["center"] == 1, "y"]
    assert table.loc["Pure error", "sum_sq"] == pytest.approx(((centre - centre.mean()) ** 2).sum())
    assert table.loc["Pure error", "df"] == 4
    assert table.loc["Lack of fit", "sum_sq"] + table.loc["Pure error", "sum_sq"] == pytest.approx(
        table.loc["Residual", "sum_sq"]
    )
    assert table.loc["Lack of fit", "p"] < 1e-3  # 3 a^3 against noise sd 0.05


def test_residual_histogram_of_a_nine_run_ccd_shows_its_shape():
    from panto_doe.doe.plots import residual_bins

    # residuals of the shipped ccd_C_F_220kmh study (sum_std_N, N, to 0.01): ⌊√9⌋ = 3 bins held
    # 3 residuals each, one flat block
    resid = np.array([1.19, 0.55, -0.08, -0.72, -0.69, 0.22, -1.13, 0.66, 0.0])
    assert residual_bins(9) == 5  # Sturges: ⌈log₂ 9⌉ + 1
    counts, _ = np.histogram(resid, bins=residual_bins(len(resid)))
    assert len(set(counts)) > 1
    assert len(set(np.histogram(resid, bins=3)[0])) == 1  # the old rule's single block


def test_residuals_are_plotted_against_the_run_order_of_the_table(tmp_path, monkeypatch):
    """The 'residuals vs run order' panel uses the table's run_order column (the order the
    runs were made in), not the row order: a time trend shows only in run order."""
    from panto_doe.doe.analysis import factorial, factorial_files

    d = full_factorial_2level([Factor(n, -1.0, 1.0) for n in "ABC"], seed=3)
    data = d.natural.copy()
    data["y"] = 10 + 2 * d.coded["A"] - d.coded["B"] + 0.1 * data["run_order"]  # a drift
    seen: dict[str, object] = {}

    def record(anova, stem, run_order=None, **kwargs):
        seen["run_order"] = run_order
        return []

    monkeypatch.setattr(factorial_files, "residual_plots", record)
    result = factorial.analyze_factorial(data, list("ABC"), "y", pooling="order", pool_order=2)
    factorial_files.write_analysis(result, tmp_path)
    used = result.effects.data
    assert list(seen["run_order"]) == list(used["run_order"].astype(float))
    assert list(used["run_order"]) != sorted(used["run_order"])  # randomised: rows differ

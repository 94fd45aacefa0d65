"""One verdict per term: the rule on textbook cases, the pooling check, effect sparsity,
Minitab-style alias chains, strict JSON, estimable interaction panels and label placement."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from panto_doe.doe import (
    Factor,
    analyze_table,
    factorial_anova,
    factorial_effects,
    full_factorial_2level,
    lenth,
)
from panto_doe.doe.analysis.factorial import estimable_pairs
from panto_doe.doe.analysis.verdict import pooling_check, short_aliases, term_verdicts
from panto_doe.doe.designs import fold_over, fractional_factorial
from panto_doe.doe.plots import place_labels
from panto_doe.figure_files import new_figure
from panto_doe.io import dumps_strict

DATA = Path(__file__).parent / "data"


def read(name: str) -> pd.DataFrame:
    return pd.read_csv(DATA / name, comment="#")


def strict_load(path: Path) -> object:
    """json.loads that refuses NaN and Infinity (Python's parser accepts them by default)."""

    def refuse(token: str) -> None:
        raise ValueError(f"{path.name}: non-JSON constant {token}")

    return json.loads(path.read_text(encoding="utf-8"), parse_constant=refuse)


def verdicts_of(data, factors, response, anova=True, **options):
    effects = factorial_effects(data, factors, response)
    stats = lenth(effects.table["effect"].to_numpy())
    fitted = factorial_anova(effects, **options) if anova else None
    return term_verdicts(effects, stats, fitted)


def test_montgomery_6_2_lenth_verdict_names_the_five_active_terms():
    result = verdicts_of(
        read("montgomery_example_6_2.csv"), list("ABCD"), "filtration_rate_gal_per_h"
    )
    assert result.rule == "lenth"  # unreplicated and saturated: 'auto' pools by Lenth
    assert set(result.active) == {"A", "C", "D", "A:C", "A:D"}
    assert not result.sparsity_fails
    table = result.table.set_index("term")
    assert table.loc["A", "verdict"] == "active (beyond SME)"
    assert table.loc["B", "verdict"] == "not shown active"
    assert table.loc["A:C", "effect"] == pytest.approx(-18.125)
    # Lenth's t = |effect| / PSE (PSE = 2.625 for this example, lenth's doctest)
    assert table.loc["A", "lenth_t"] == pytest.approx(21.625 / 2.625)


@pytest.mark.parametrize(
    ("response", "me"),
    [("tensile_strength", 0.58), ("isatin_yield", 0.29)],  # Lenth (1989) Examples II, IV
)
def test_lenth_1989_examples_verdict_uses_the_published_margin(response, me):
    # saturated, and Lenth's active set pulls in every term by hierarchy: no ANOVA at all
    result = verdicts_of(read("box_meyer_1986.csv"), ["X1", "X2", "X4", "X8"], response, False)
    assert result.rule == "lenth"
    stated = float(re.search(r"ME = ([0-9.]+)", result.rule_text).group(1))
    assert round(stated, 2) == me  # to the published precision
    table = result.table
    active = set(table.loc[table["abs_effect"] > me + 0.005, "term"])
    assert active <= set(result.active) <= set(table.loc[table["abs_effect"] > me - 0.005, "term"])


def test_replicated_design_verdict_comes_from_pure_error():
    d = full_factorial_2level([Factor(n, 0, 1) for n in "ABC"], replicates=2, seed=3)
    rng = np.random.default_rng(0)
    data = d.coded.copy()
    data["y"] = 10 + 3 * data["A"] - 2 * data["B"] * data["C"] + rng.normal(0, 0.5, len(data))
    result = verdicts_of(data, list("ABC"), "y", pooling="auto")
    assert result.rule == "anova"
    assert set(result.active) == {"A", "B:C"}
    assert "8 df" in result.rule_text


def seed_table3():
    return read("larsson_drugge_table3.csv")[["C", "K", "F", "S", "sum_std_N"]]


def test_pooled_term_that_is_not_noise_is_flagged_and_the_verdict_falls_back_to_lenth():
    data = seed_table3()
    # a large C:F:S on top of the paper's values: pooled by the order rule, it is not noise
    data["sum_std_N"] = data["sum_std_N"] + 6.0 * data["C"] * data["F"] * data["S"]
    effects = factorial_effects(data, list("CKFS"), "sum_std_N")
    anova = factorial_anova(effects, pooling="order", pool_order=3)
    check = {c["term"]: c for c in pooling_check(effects, anova)}
    assert check["C:F:S"]["flagged"]
    assert not any(c["flagged"] for t, c in check.items() if t != "C:F:S")
    result = term_verdicts(effects, lenth(effects.table["effect"].to_numpy()), anova)
    assert result.rule == "lenth"
    assert [f["term"] for f in result.flagged_pooled] == ["C:F:S"]
    assert any("C:F:S" in s and "bimodal" in s for s in result.sentences)


def test_pooled_anova_gives_the_verdict_when_the_pooled_terms_are_noise():
    rng = np.random.default_rng(4)
    d = full_factorial_2level([Factor(n, 0, 1) for n in "ABCD"], seed=1)
    data = d.coded.copy()
    data["y"] = 5 + 4 * data["A"] + 3 * data["B"] * data["C"] + rng.normal(0, 0.3, 16)
    result = verdicts_of(data, list("ABCD"), "y", pooling="order", pool_order=3)
    assert result.rule == "pooled anova"
    assert {"A", "B:C"} <= set(result.active)


def test_effect_sparsity_failure_is_stated():
    # the paper's own Table 3 values: ME (11.6 N) exceeds even C and F
    result = verdicts_of(seed_table3(), list("CKFS"), "sum_std_N", pooling="lenth")
    stats = lenth(result.table["effect"].to_numpy())
    assert stats.me > result.table["abs_effect"].max()
    assert result.sparsity_fails
    assert result.sentences[0].startswith("Effect sparsity fails")
    assert result.rule == "lenth"
    assert result.active == []
    # pooling the 3- and 4-factor interactions instead: they pass the check (noise), so the
    # pooled ANOVA gives the verdict, and it says why it differs from Lenth's
    pooled = verdicts_of(seed_table3(), list("CKFS"), "sum_std_N", pooling="order")
    assert pooled.rule == "pooled anova"
    assert {"C", "F"} <= set(pooled.active)
    assert set(pooled.table["lenth"]) == {"not shown active"}
    assert any("They differ because" in s for s in pooled.sentences)


def test_lenth_pooling_with_nothing_active_shows_a_main_effects_anova():
    data = seed_table3()
    effects = factorial_effects(data, list("CKFS"), "sum_std_N")
    anova = factorial_anova(effects, pooling="lenth")
    assert anova.model_terms == ["C", "K", "F", "S"]
    assert anova.df_resid == 11
    assert "main effects" in anova.pooling_rule


def test_alias_chains_cut_to_three_factor_words():
    text = "+K:F:m_c; -K:S; +C:K:F:S:C_F; +C:K:F:P:C_c"
    assert short_aliases(text, 3) == "+K:F:m_c; -K:S; (+2 longer)"
    assert short_aliases(text, None) == text
    assert short_aliases("", 3) == ""


def fractional_8_4(tmp_path: Path) -> tuple[Path, list[str]]:
    names = ["C", "K", "F", "S", "C_F", "P", "m_c", "C_c"]
    design = fractional_factorial([Factor(n, 0, 1) for n in names], resolution_min=4, seed=8)
    data = design.coded[names].copy()
    rng = np.random.default_rng(8)
    data["y_N"] = 20 - 6 * data["C"] + 5 * data["C"] * data["F"] + rng.normal(0, 0.5, 16)
    path = tmp_path / "frac.csv"
    data.to_csv(path, index=False)
    return path, names


def test_fractional_design_outputs(tmp_path: Path):
    path, names = fractional_8_4(tmp_path)
    out = tmp_path / "out"
    result = analyze_table(path, names, "y_N", out, response_unit="N", plots=False)
    summary = strict_load(out / "summary.json")
    assert summary["resolution"] == 4 and summary["resolution_roman"] == "IV"
    assert summary["defining_relation"].startswith("I = ")
    aliases = pd.read_csv(out / "alias_structure.csv").set_index("term")
    assert len(aliases) == 15  # 8 main effects + 7 two-factor chains
    # Minitab's default: words up to 3 factors in the chain, the rest counted
    for chain in aliases["chain"]:
        assert all(len(w.split(":")) <= 3 for w in chain.replace("-", "+").split(" + "))
    assert (aliases.loc["C", "longer_words_left_out"]) == 8
    effects = pd.read_csv(out / "effects.csv")
    assert effects["aliases"].fillna("").str.count(r"\w+:\w+:\w+:\w+").sum() == 0
    pairs, titles = estimable_pairs(result.effects)
    assert len(pairs) == 7  # not 28: one panel per estimable two-factor contrast
    assert all(titles[p].count(" = ") == 3 for p in pairs)  # each names its 3 aliases
    verdict = strict_load(out / "verdict.json")
    assert "C" in verdict["active"]


def test_every_json_file_is_strict(tmp_path: Path):
    path, names = fractional_8_4(tmp_path)
    out = tmp_path / "out"
    analyze_table(path, names, "y_N", out, plots=False)
    files = sorted(out.glob("*.json"))
    assert {f.name for f in files} >= {"lenth.json", "summary.json", "verdict.json"}
    for file in files:
        strict_load(file)
    assert json.loads(dumps_strict({"a": math.nan, "b": [np.float64("inf"), 1]})) == {
        "a": None,
        "b": [None, 1],
    }


def test_place_labels_never_overlap():
    fig = new_figure((4, 3))
    ax = fig.subplots()
    x = np.linspace(0, 1, 40)
    ax.plot(x, x * 0.01, "o")
    placed = place_labels(ax, list(zip(x, x * 0.01, strict=True)), [f"t{i}" for i in range(40)])
    assert 0 < len(placed) < 40  # a crowded row: some labels are left out
    renderer = fig.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in ax.texts]
    assert len(boxes) == len(placed)
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not a.overlaps(b)


def _fold_case(names: list[str], generators: list[str], truth, seed: int):
    """A fraction with a known response (truth of the coded columns) and small noise."""
    design = fractional_factorial([Factor(n, 0, 1) for n in names], generators=generators)
    data = design.coded[names].copy()
    data["y"] = truth(data) + np.random.default_rng(seed).normal(0, 0.1, len(data))
    return design, data


def _low_order_aliases(data: pd.DataFrame, names: list[str], term: str) -> list[str]:
    table = factorial_effects(data, names, "y").table.set_index("term")
    words = short_aliases(str(table.loc[term, "aliases"]) if term in table.index else "", 2)
    return [w for w in words.split("; ") if w and "longer" not in w]


def test_resolution_iii_active_main_effect_suggests_the_full_fold_over_that_frees_it():
    names = list("ABCDE")  # 2^(5-2), D = AB, E = AC: A is aliased with B:D and C:E
    design, data = _fold_case(names, ["D=AB", "E=AC"], lambda d: 10 + 5 * d["A"], seed=3)
    result = verdicts_of(data, names, "y", anova=False)
    assert "A" in result.active
    text = next(s for s in result.sentences if s.startswith("Active contrasts"))
    assert "full fold-over" in text
    assert _low_order_aliases(data, names, "A")  # aliased before
    folded = fold_over(design)
    both = folded.coded[names].assign(y=lambda d: 10 + 5 * d["A"])
    assert _low_order_aliases(both, names, "A") == []  # the suggested runs free A


def test_resolution_iv_aliased_interaction_suggests_folding_on_one_factor():
    names = list("ABCDEF")  # 2^(6-2), E = ABC, F = BCD: A:B = C:E, ...
    truth = lambda d: 10 + 4 * d["A"] + 3 * d["A"] * d["B"]  # noqa: E731
    design, data = _fold_case(names, ["E=ABC", "F=BCD"], truth, seed=4)
    result = verdicts_of(data, names, "y", anova=False)
    assert "A:B" in result.active
    text = next(s for s in result.sentences if s.startswith("Active contrasts"))
    factor = re.search(r"folding on (\w+) ", text).group(1)
    assert _low_order_aliases(data, names, "A:B")
    full = fold_over(design).coded[names].assign(y=truth)
    # a full fold-over leaves a resolution IV design's interaction chains as they were
    assert _low_order_aliases(full, names, "A:B") == _low_order_aliases(data, names, "A:B")
    folded = fold_over(design, factor).coded[names].assign(y=truth)
    assert _low_order_aliases(folded, names, "A:B") == []


def test_no_fold_over_suggestion_for_a_full_factorial():
    data = read("montgomery_example_6_2.csv")
    result = verdicts_of(data, list("ABCD"), "filtration_rate_gal_per_h")
    assert not any(s.startswith("Active contrasts") for s in result.sentences)

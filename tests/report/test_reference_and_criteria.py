"""The transcription of the paper's Table 3 and the current-collection criteria."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from panto_doe.report.criteria import en50367_target_mean_force_N
from panto_doe.report.reference import (
    TABLE3_PRINTED_EFFECTS_N,
    compare_effects,
    effects_from_values,
    normalise_term,
)
from panto_doe.study.criteria import criteria_table


def test_table3_values_reproduce_the_printed_effects() -> None:
    """The 16 transcribed values give the printed effects (rounded to whole newtons by the
    paper, so within 0.5 N plus the paper's rounding of .5 values: 0.75 N), except C:S,
    which the paper prints as +4 although its values give −3.75."""
    recomputed = effects_from_values()
    for term, printed in TABLE3_PRINTED_EFFECTS_N.items():
        if term == "C:S":
            assert recomputed[term] == pytest.approx(-3.75)
        else:
            assert abs(recomputed[term] - printed) <= 0.75, term


def test_compare_effects_lines_up_terms() -> None:
    ours = pd.DataFrame({"term": ["K:C", "C", "F*S"], "effect": [1.0, -2.0, 0.5]})
    table = compare_effects(ours).set_index("term")
    assert table.loc["C:K", "same_sign"] is False
    assert table.loc["C", "same_sign"] and bool(table.loc["F:S", "same_sign"]) is False
    assert pd.isna(table.loc["K", "effect_N"])
    assert normalise_term("S:F:C") == "C:F:S"


def test_en50367_target_and_criteria() -> None:
    assert en50367_target_mean_force_N(200.0) == pytest.approx(108.8)  # 0.00097·200² + 70
    runs = pd.DataFrame(
        {"run_id": ["a", "b"], "total.mean_N": [100.0, 100.0], "total.std_N": [30.0, 40.0]}
    )
    table = criteria_table(runs)
    assert table["no_contact_loss_risk"].tolist() == [True, False]  # 100 − 3·40 < 0
    assert table["std_within_0.3_mean"].tolist() == [True, False]


def test_reference_report_on_the_seed_values(tmp_path: Path) -> None:
    """The reference study's folder filled with the paper's own Table 3 values: the report
    finds every printed sign except C:S, which the paper's values contradict."""
    from panto_doe.report import build_report
    from panto_doe.report.reference import TABLE3_VALUES_N
    from panto_doe.study import design, validate
    from panto_doe.study.analysis import analyse

    study_file = Path(__file__).parents[2] / "studies" / "larsson_drugge_table3.yaml"
    out = design(study_file, tmp_path / "r")
    runs = pd.read_csv(out / "design.csv").sort_values("std_order")
    values = pd.Series(TABLE3_VALUES_N, index=runs.index, dtype=float)
    runs["sum_std_N"] = values  # standard order = the paper's run order
    runs["total.mean_N"] = 100.0 + values
    runs["total.std_N"] = values / 2.0
    runs["status"] = "ok"
    runs.to_csv(out / "runs.csv", index=False)
    loaded, table = validate(study_file)
    analyse(loaded, out, runs, table)
    text = build_report(out).read_text()
    assert "Signs as in the paper&#x27;s Table 3: 14 of 15 effects" in text
    comparison = pd.read_csv(out / "table3_comparison.csv").set_index("term")
    assert comparison.loc["C", "effect_N"] == pytest.approx(-10.25)

"""``panto-doe analyze --levels FACTOR=LOW,HIGH``: the order of a text factor's levels is
the user's (alphabetical only by default), so hi/lo and new/worn get the signs they mean."""

from __future__ import annotations

import itertools
from pathlib import Path

import pandas as pd
import pytest
from cli_helpers import run_cli

from panto_doe.cli import EXIT_BAD_INPUT
from panto_doe.doe.analysis import analyze_table


def _table(path: Path) -> None:
    """A 2^2 in a text factor with levels lo/hi (alphabetically hi < lo) and a number."""
    rows = [
        {"speed": s, "C": c, "y_N": 20 + (5 if s == "hi" else 0) + c}
        for s, c in itertools.product(["lo", "hi"], [1.0, 10.0])
    ]
    pd.DataFrame(rows).to_csv(path, index=False)


def _effects(table: Path, out: Path, levels=None) -> tuple[pd.Series, dict]:
    result = analyze_table(table, ["speed", "C"], "y_N", out, plots=False, text_levels=levels)
    return result.effects.table.set_index("term")["effect"], result.coding


def test_levels_set_the_sign_of_a_text_factor(tmp_path):
    table = tmp_path / "t.csv"
    _table(table)
    alphabetical, coding = _effects(table, tmp_path / "a")
    assert coding["speed"]["levels"] == ["hi", "lo"]  # hi is low: the sign flips
    assert alphabetical["speed"] == pytest.approx(-5.0)
    ordered, coding = _effects(table, tmp_path / "b", {"speed": ("lo", "hi")})
    assert coding["speed"]["levels"] == ["lo", "hi"]
    assert ordered["speed"] == pytest.approx(5.0)
    assert ordered["C"] == pytest.approx(alphabetical["C"])


@pytest.mark.parametrize(
    ("levels", "needle"),
    [
        ("speed=lo,fast", "not the column's two levels"),
        ("C=1,10", "C is numeric"),
        ("K=lo,hi", "not a factor"),
        ("speed=lo", "FACTOR=LOW,HIGH"),
        ("speed=lo,lo", "FACTOR=LOW,HIGH"),
    ],
)
def test_bad_levels_exit_2_and_say_why(tmp_path, levels, needle):
    table = tmp_path / "t.csv"
    _table(table)
    argv = ["analyze", str(table), "--factors", "speed,C", "--response", "y_N"]
    code, _, err = run_cli([*argv, "--levels", levels, "--out", str(tmp_path / "o")])
    assert code == EXIT_BAD_INPUT
    assert needle in err, err

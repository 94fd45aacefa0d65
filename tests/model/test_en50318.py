"""The EN 50318:2002 reference model against its acceptance ranges (slow: two 10-span runs).

The inputs of the reference set are not all confirmed (docs/en50318_reference_sources.md);
they were fixed before the first comparison and are not tuned. The quantities this model
misses, with their values when recorded, are read from ``en50318_recorded_misses.yaml``
(their verdicts: docs/validation.md): the test fails if any other quantity leaves its
range, if a recorded miss comes inside (then the file, the docs and the README must be
updated, not left stale) and if a miss grows beyond its recorded size.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import yaml

from panto_doe.cli import main
from panto_doe.study.en50318 import RESULT_FILE, load_ranges

pytestmark = pytest.mark.slow

RECORDED = yaml.safe_load(
    (Path(__file__).parent / "en50318_recorded_misses.yaml").read_text(encoding="utf-8")
)["misses"]
RESOLUTION = 0.05  # the recorded values are rounded to 0.1: half of it


def _miss(value: float, low: float, high: float) -> float:
    """How far outside [low, high] the value lies (0 inside)."""
    return max(low - value, value - high, 0.0)


@pytest.fixture(scope="module")
def validation(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, pd.DataFrame]:
    out = tmp_path_factory.mktemp("en50318")
    code = main(["--quiet", "en50318", "--out", str(out)])
    return code, pd.read_csv(out / RESULT_FILE)


def test_every_quantity_inside_except_the_recorded_misses(validation):
    code, rows = validation
    assert list(rows.columns) == ["speed_kmh", "quantity", "value", "low", "high", "inside"]
    assert len(rows) == 16
    outside = {(int(r.speed_kmh), r.quantity) for r in rows.itertuples() if not r.inside}
    assert outside == {(m["speed_kmh"], m["quantity"]) for m in RECORDED}, rows.to_string()
    assert code == (0 if not outside else 1)  # exit 0 only when every row is inside


def test_no_miss_grows_beyond_its_recorded_size(validation):
    _, rows = validation
    table = rows.set_index(["speed_kmh", "quantity"])
    quantities = load_ranges()["quantities"]
    for m in RECORDED:
        low, high = quantities[m["quantity"]][m["speed_kmh"]]
        now = table.loc[(m["speed_kmh"], m["quantity"]), "value"]
        recorded = _miss(m["value"], low, high)
        assert recorded > 0, m  # a recorded miss lies outside its range
        assert _miss(now, low, high) <= recorded + RESOLUTION, (m, now)


def test_no_contact_loss_and_mean_force_is_the_static_force(validation):
    _, rows = validation
    table = rows.set_index(["speed_kmh", "quantity"])["value"]
    assert table[(250, "loss_percent")] == 0.0 and table[(300, "loss_percent")] == 0.0
    # F_m equals the 115 N static force up to the frame's ground spring (50 N/m) times its
    # mean drift (a few cm): within 3 N
    assert abs(table[(250, "mean_N")] - 115.0) < 3.0
    assert abs(table[(300, "mean_N")] - 115.0) < 3.0

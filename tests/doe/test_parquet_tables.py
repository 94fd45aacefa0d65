"""Results tables also as Parquet when pyarrow is installed; CSV always."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from panto_doe import io as pio


def _frame() -> pd.DataFrame:
    return pd.DataFrame(
        {"run_id": ["r0001", "r0002"], "y_N": [1.5, float("nan")], "error": [None, "boom"]}
    )


def test_csv_and_parquet_hold_the_same_table(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    written = pio.write_table(tmp_path / "runs.csv", _frame())
    assert [p.name for p in written] == ["runs.csv", "runs.parquet"]
    back = pd.read_parquet(tmp_path / "runs.parquet")
    pd.testing.assert_frame_equal(
        back.astype(object), pd.read_csv(tmp_path / "runs.csv").astype(object), check_dtype=False
    )


def test_mixed_object_columns_are_stored_as_text(tmp_path: Path) -> None:
    pytest.importorskip("pyarrow")
    frame = pd.DataFrame({"term": ["A", "B"], "value": [1.0, "n/a"]})
    pio.write_table(tmp_path / "t.csv", frame)
    assert pd.read_parquet(tmp_path / "t.parquet")["value"].tolist() == ["1.0", "n/a"]


def test_without_pyarrow_only_the_csv(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(pio, "parquet_available", lambda: False)
    written = pio.write_table(tmp_path / "runs.csv", _frame())
    assert [p.name for p in written] == ["runs.csv"]
    assert not (tmp_path / "runs.parquet").exists()

"""The paper's 2^4 on the finite-element line: the blind test of its argument.

Runs ``studies/larsson_drugge_table3_fe.yaml`` (the WBL88 pantograph of
larsson_drugge_table1, unchanged, on the EN 50318 reference FE catenary; nothing fitted to
Table 3) through the study pipeline and asserts the signs the paper's conclusions rest on:
more head damping C and more friction F lower σ_front + σ_rear. If the FE line contradicted
them, this test would fail.
"""

from __future__ import annotations

import pandas as pd
import pytest

from panto_doe import study

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def effects(tmp_path_factory: pytest.TempPathFactory) -> dict[str, float]:
    out = tmp_path_factory.mktemp("t3fe")
    summary = study.run("larsson_drugge_table3_fe", out, workers=2, quiet=True)
    assert not summary.failed, summary.failed
    table = pd.read_csv(out / "effects.csv")
    return dict(zip(table["term"], table["effect"], strict=True))


@pytest.mark.parametrize("term", ["C", "F"])
def test_damping_and_friction_still_lower_the_contact_force_scatter(effects, term):
    assert effects[term] < 0.0, effects

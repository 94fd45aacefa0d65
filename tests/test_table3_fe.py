"""The paper's 2^4 on the finite-element line: the blind test of its argument.

Runs ``studies/larsson_drugge_table3_fe.yaml`` (the WBL88 pantograph of
larsson_drugge_table1, unchanged, on the EN 50318 reference FE catenary; nothing fitted to
Table 3) through the study pipeline, on the reduced FE line
(``larsson_drugge_table1_fe_modal``: the same line's values, its modes; verified against the
full line in tests/model/test_fe_modal.py and docs/fe_modal.md), and asserts the signs the
paper's conclusions rest on: more head damping C and more friction F lower σ_front + σ_rear.
If the FE line contradicted them, this test would fail. It also guards the README's reading
of the blind table: the two largest effects are C and K×S.
"""

from __future__ import annotations

import pandas as pd
import pytest

from panto_doe import study

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def effects(tmp_path_factory: pytest.TempPathFactory) -> dict[str, float]:
    out = tmp_path_factory.mktemp("t3fe")
    summary = study.run(
        "larsson_drugge_table3_fe",
        out,
        workers=2,
        quiet=True,
        parameter_set="larsson_drugge_table1_fe_modal",
    )
    assert not summary.failed, summary.failed
    table = pd.read_csv(out / "effects.csv")
    return dict(zip(table["term"], table["effect"], strict=True))


@pytest.mark.parametrize("term", ["C", "F"])
def test_damping_and_friction_still_lower_the_contact_force_scatter(effects, term):
    assert effects[term] < 0.0, effects


def test_the_two_largest_effects_are_damping_and_k_by_s(effects):
    ranked = sorted(effects, key=lambda term: abs(effects[term]), reverse=True)
    assert set(ranked[:2]) == {"C", "K:S"}, ranked

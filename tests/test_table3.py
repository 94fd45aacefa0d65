"""The paper's Table 3 from the shipped parameter set.

Runs the 2^4 design of the paper's Table 2 at 220 km/h, 12 spans, statistics over the two
intermediate spans, response σ_front + σ_rear, through the model and the project's own DOE
runner and factorial analysis — nothing cached, so a change of the model or of the
parameter set that loses the paper's trends makes it fail. Expected (its Table 3, last row):
C −, K +, F −, S +, C×F + and |C|, |F| the two largest main effects. Signs only, no tolerance:
the paper's magnitudes are not reproduced (see data/calibration/README.md).
"""

from __future__ import annotations

import numpy as np
import pytest

from panto_doe.doe.analysis import analyze_factorial
from panto_doe.doe.runner import run_batch
from panto_doe.model import evaluate
from panto_doe.report.reference import FACTORS, REFERENCE_NAME, TABLE3_RESPONSE
from panto_doe.study import validate
from panto_doe.study.binding import DesignTable, run_inputs


@pytest.fixture(scope="module")
def design() -> DesignTable:
    return validate(REFERENCE_NAME)[1]  # the shipped reference study, standard order


@pytest.fixture(scope="module")
def table3_values(design: DesignTable) -> np.ndarray:
    loaded, _ = validate(REFERENCE_NAME)
    runs = run_inputs(loaded, design)  # shipped values, the paper's 12 spans, the default step
    table = run_batch(evaluate, runs, workers=2, timeout_s=300.0, progress=False)
    assert (table["status"] == "ok").all(), table.loc[table["status"] != "ok", "error"].tolist()
    values = table[TABLE3_RESPONSE].to_numpy(float)
    assert np.isfinite(values).all()
    return values


@pytest.fixture(scope="module")
def table3_effects(design: DesignTable, table3_values: np.ndarray) -> dict[str, float]:
    data = design.coded[["std_order", *FACTORS]].copy()
    data[TABLE3_RESPONSE] = table3_values
    effects = analyze_factorial(data, list(FACTORS), TABLE3_RESPONSE, coded=True).effects.table
    return dict(zip(effects["term"], effects["effect"].astype(float), strict=True))


@pytest.mark.slow
def test_lumped_calibration_still_matches_table3(table3_values: np.ndarray) -> None:
    """The calibration's regression: r >= 0.9 against the 16 values (0.945 when calibrated)
    and the mean level within 10 % of the paper's 21.5 N (21.54 N when calibrated); the
    bounds leave room for solver-level changes, not for losing the calibration."""
    from panto_doe.report.reference import TABLE3_VALUES_N

    seed = np.asarray(TABLE3_VALUES_N, float)
    assert np.corrcoef(seed, table3_values)[0, 1] >= 0.9
    assert abs(table3_values.mean() - seed.mean()) <= 0.1 * seed.mean()


@pytest.mark.slow
@pytest.mark.parametrize(("term", "sign"), [("C", -1), ("K", 1), ("F", -1), ("S", 1), ("C:F", 1)])
def test_effect_sign_as_in_table3(table3_effects: dict[str, float], term: str, sign: int) -> None:
    assert np.sign(table3_effects[term]) == sign, table3_effects


@pytest.mark.slow
def test_damping_and_friction_are_the_two_largest_main_effects(
    table3_effects: dict[str, float],
) -> None:
    main = {t: abs(table3_effects[t]) for t in FACTORS}
    assert sorted(main, key=main.get, reverse=True)[:2] in (["C", "F"], ["F", "C"]), main

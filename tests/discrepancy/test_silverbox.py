"""The one real-data result: the Silverbox benchmark (Wigren & Schoukens 2013, an electronic
Duffing oscillator) diagnosed from the linear base model (data/experiments/silverbox.yaml).

Claim guarded (the README's results table; docs/discrepancy.md, "Silverbox"): the verdict
is ``explained`` with the cubic spring (``progressive_stiffness``) named; k3/K = 3.95 V⁻²;
on the held-out "arrow" block the RMS output error falls from 14.4 mV (linear base,
refitted) to 0.46 mV (with the named effect).

The expected numbers are the README's; the physics behind them is outside the code: the
Silverbox is built as a Duffing oscillator (Wigren & Schoukens 2013), so a cubic restoring
force is what a correct diagnosis must name. The tolerances are the printed precision, half
a unit of the last figure: the claim is the number as printed, and a change that moves it
must change the README with it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from panto_doe.discrepancy.workflow import run_discrepancy

EXPERIMENT = Path(__file__).parents[2] / "data" / "experiments" / "silverbox.yaml"
K3_OVER_K_PER_V2 = 3.95  # docs/discrepancy.md: k3 = 3.914 V/V³ beside K = 0.9910 V/V
RMS_BEFORE_V = 14.4e-3  # README: held-out RMS of the refitted linear base
RMS_AFTER_V = 0.46e-3  # README: held-out RMS with the named effect
K3_CI95 = [3.908, 3.919]  # README: the 95 % interval of k3 [V/V³]
M_K_CORRELATION = 0.94  # docs/discrepancy.md: the correlation of m and K


def check_silverbox(summary: dict[str, Any]) -> None:
    """Assert the README's Silverbox claim on a ``discrepancy.json`` summary."""
    assert summary["verdict"] == "explained", summary["verdict"]
    named = summary["named_effect"].split("+")
    assert named[0] == "progressive_stiffness", summary["named_effect"]  # the cubic, first
    fitted = summary["fitted"]
    k3_over_k = fitted["progressive_stiffness_N_per_m3"] / fitted["stiffness_N_per_m"]
    # abs 0.005 V⁻²: half a unit of the printed 3.95 (three figures)
    assert k3_over_k == pytest.approx(K3_OVER_K_PER_V2, abs=0.005)
    gap = summary["validation_gap"]
    assert gap["unit"] == "V"
    # abs 0.05 mV: half a unit of the printed 14.4 mV (three figures)
    assert gap["rms_before"] == pytest.approx(RMS_BEFORE_V, abs=0.05e-3)
    # abs 0.005 mV: half a unit of the printed 0.46 mV (two figures)
    assert gap["rms_after"] == pytest.approx(RMS_AFTER_V, abs=0.005e-3)
    entries = {e["name"]: e for e in summary["parameters"]}
    k3 = entries["progressive_stiffness_N_per_m3"]
    # abs 0.0005 V/V³: half a unit of the printed 3.908–3.919 (four figures)
    assert k3["ci95"] == pytest.approx(K3_CI95, abs=0.0005) and k3["identifiable"]
    assert not entries["preload_N"]["identifiable"]  # README: beside the input offset
    # docs/discrepancy.md: m and K correlated 0.94, each interval narrow: identified
    corr = summary["parameter_correlation"]
    names = corr["names"]
    rho = corr["matrix"][names.index("mass_kg")][names.index("stiffness_N_per_m")]
    assert rho == pytest.approx(M_K_CORRELATION, abs=0.005)  # half a unit of the printed 0.94
    for name in ("mass_kg", "stiffness_N_per_m"):
        assert entries[name]["identifiable"], entries[name]


# the whole diagnosis on 86 750 samples, output_error with 11 sub-steps: 10–15 min
# (docs/discrepancy.md)
@pytest.mark.slow
def test_silverbox_cubic_named_and_held_out_error_as_the_readme_states(tmp_path: Path) -> None:
    check_silverbox(run_discrepancy(EXPERIMENT, tmp_path / "out"))

"""(c) Mean total contact force = static + aerodynamic uplift (the paper's Table 1)."""

from __future__ import annotations

import pytest

from panto_doe.model import RunConditions, load_parameter_set, simulate

PARAMS = load_parameter_set("larsson_drugge_table1")


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh", [150.0, 220.0, 300.0])
def test_mean_total_contact_force_equals_uplift(speed_kmh):
    # the identity "time-mean contact force = uplift" holds for any window up to the momentum
    # change over the window divided by its length; the paper's two-span window (5, 7) leaves
    # 1.5-2.4 % of it at 220-300 km/h with the default set, so the test averages over spans
    # 2-12 (after the start transient), where the residue is < 0.5 %
    result = simulate(PARAMS, RunConditions(speed_kmh=speed_kmh, eval_spans=(2, 12)))
    total = result.metrics["total"]
    expected = 50.0 + 0.00105 * speed_kmh**2  # the paper's Table 1
    print(
        f"{speed_kmh} km/h: F_m {total['mean_N']:.3f} N, expected {expected:.3f} N "
        f"({100 * (total['mean_N'] / expected - 1):+.3f} %), loss {total['loss_share']}"
    )
    # no assertion on contact loss: the time-mean identity also holds while a strip is in
    # flight (the default set loses contact 0.8 % of the time on the rear strip at 300 km/h)
    # 2 %: the brief's tolerance
    assert total["mean_N"] == pytest.approx(expected, rel=0.02)

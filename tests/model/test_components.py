"""Any pantograph on either catenary, and several pantographs on one FE line."""

from __future__ import annotations

import dataclasses

import pytest

from panto_doe.model import RunConditions, load_parameter_set, simulate

FE_SET = load_parameter_set("en50318_2002_reference")
WBL88_SET = load_parameter_set("larsson_drugge_table1")


def _swap_catenary(pantograph_set, catenary_set):
    """``pantograph_set``'s pantograph on ``catenary_set``'s line."""
    sources = {k: v for k, v in pantograph_set.sources.items() if not k.startswith("catenary.")}
    sources.update({k: v for k, v in catenary_set.sources.items() if k.startswith("catenary.")})
    groups = {k: v for k, v in pantograph_set.groups.items() if k != "catenary"}
    return dataclasses.replace(
        pantograph_set, groups={**groups, "catenary": catenary_set.catenary}, sources=sources
    )


def test_wbl88_on_the_fe_line_carries_its_static_and_aerodynamic_uplift():
    params = _swap_catenary(WBL88_SET, FE_SET)
    assert params.pantograph_kind == "wbl88" and params.catenary_kind == "fe"
    result = simulate(params, RunConditions.from_dict({"speed_kmh": 200.0, "n_spans": 4}))
    expected = 50.0 + 0.00105 * 200.0**2  # the paper's Table 1: static + aerodynamic uplift
    # mean over two spans of a stiff-point-excited force: within 5 % (the window holds
    # whole spans, the head's slow drift and the 20 Hz filter move the mean by a few N)
    assert result.metrics["total"]["mean_N"] == pytest.approx(expected, rel=0.05)
    assert {"contact_force_front_N", "contact_force_rear_N"} <= set(result.timeseries.columns)
    assert result.metrics["total"]["loss_share"] == 0.0


def test_lumped_mass_pantograph_on_the_lumped_line():
    params = _swap_catenary(FE_SET, WBL88_SET)
    assert params.pantograph_kind == "lumped_mass" and params.catenary_kind == "lumped"
    result = simulate(params, RunConditions.from_dict({"speed_kmh": 200.0, "n_spans": 4}))
    # the mean contact force is the static force (115 N) up to the ground spring's share
    assert result.metrics["head"]["mean_N"] == pytest.approx(115.0, abs=3.0)
    assert "catenary_w_head_m" in result.timeseries.columns


def test_double_pantograph_each_evaluated_under_its_own_head():
    run = RunConditions.from_dict(
        {"speed_kmh": 250.0, "n_spans": 6, "trailing_pantographs_m": [100.0]}
    )
    result = simulate(FE_SET, run)
    m = result.metrics
    assert {"p1_head", "p2_head"} <= set(m)
    for name in ("p1_head", "p2_head"):
        assert m[name]["mean_N"] == pytest.approx(115.0, abs=3.0)  # static force, see above
    # evaluated under its own head, an uncoupled trailing pantograph would see exactly what
    # a single one sees over the same spans; it runs in the waves the leading one leaves
    # and fluctuates more: measured
    # 38.7 N against 30.7 N alone, asserted with a margin of 3 N
    single = simulate(FE_SET, RunConditions.from_dict({"speed_kmh": 250.0, "n_spans": 6}))
    assert m["p2_head"]["std_N"] > single.metrics["head"]["std_N"] + 3.0
    ts = result.timeseries
    assert (ts["contact_force_total_N"] == ts["contact_force_p1_head_N"]
            + ts["contact_force_p2_head_N"]).all()  # fmt: skip

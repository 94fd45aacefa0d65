"""(b) Convergence in the time step and in the friction regularisation (full model)."""

from __future__ import annotations

import dataclasses

import pytest

from panto_doe.model import RunConditions, load_parameter_set, load_table2_ranges, simulate

PARAMS = load_parameter_set("larsson_drugge_table1")


def _stats(result):
    return {k: (result.metrics[k]["mean_N"], result.metrics[k]["std_N"]) for k in ("front", "rear")}


@pytest.mark.slow
@pytest.mark.parametrize("speed_kmh", [220.0, 300.0])
def test_time_step_halving_changes_mean_and_sigma_by_less_than_1_percent(speed_kmh):
    h = RunConditions(speed_kmh=speed_kmh).resolved("lumped").time_step_s
    coarse = _stats(simulate(PARAMS, RunConditions(speed_kmh=speed_kmh, time_step_s=h)))
    fine = _stats(simulate(PARAMS, RunConditions(speed_kmh=speed_kmh, time_step_s=h / 2)))
    for strip in coarse:
        (m1, s1), (m2, s2) = coarse[strip], fine[strip]
        print(
            f"{speed_kmh} km/h {strip}: F_m {m1:.4f}/{m2:.4f} ({100 * (m1 / m2 - 1):+.3f} %), "
            f"sigma {s1:.4f}/{s2:.4f} ({100 * (s1 / s2 - 1):+.3f} %)"
        )
        # 1 %: the brief's convergence criterion for F_m and σ at h and h/2
        assert m1 == pytest.approx(m2, rel=0.01)
        assert s1 == pytest.approx(s2, rel=0.01)


@pytest.mark.slow
def test_friction_regularisation_halving_changes_sigma_by_less_than_1_percent():
    # strongest friction of the paper's Table 2 (F = 1 N): where the regularisation matters most
    base = PARAMS.with_overrides({"head_suspension.friction_N": 1.0})
    v_reg = base.head_suspension.friction_regularisation_velocity_m_per_s
    half = base.with_overrides(
        {"head_suspension.friction_regularisation_velocity_m_per_s": v_reg / 2}
    )
    run = RunConditions(speed_kmh=220.0)
    a, b = _stats(simulate(base, run)), _stats(simulate(half, run))
    for strip in a:
        (m1, s1), (m2, s2) = a[strip], b[strip]
        change = 100 * (s1 / s2 - 1)
        print(f"v_reg {v_reg} vs {v_reg / 2} {strip}: sigma {s1:.4f}/{s2:.4f} ({change:+.3f} %)")
        # 1 %: same criterion as for the time step; friction is the least smooth force law
        assert m1 == pytest.approx(m2, rel=0.01)
        assert s1 == pytest.approx(s2, rel=0.01)


def test_default_step_is_converged_where_a_strip_loses_contact():
    """The unfiltered band's default step against a quarter of it at a least-damped Table 2
    corner (C−K−F−S−, every factor at its low level of data/table2_ranges.yaml) at 300 km/h,
    where the rear strip loses contact (~5.6 % of the window; the unfiltered force is the one
    that reaches zero). Six spans, window spans 4–6 (the contact losses begin in span 4).
    The error at coarser steps lies in the 45–60 Hz strip modes on the penalty contact
    (benchmarks/contact_loss_probe.py)."""
    params = PARAMS.with_overrides({r.path: r.low for r in load_table2_ranges().values()})
    run = RunConditions(speed_kmh=300.0, n_spans=6, eval_spans=(4, 6), lowpass_hz=0.0)
    run = run.resolved("lumped")
    coarse = simulate(params, run)
    fine = simulate(params, dataclasses.replace(run, time_step_s=run.time_step_s / 4))
    assert fine.metrics["rear"]["loss_share"] > 0.0  # the case this test is about
    for strip in ("front", "rear"):
        (m1, s1), (m2, s2) = _stats(coarse)[strip], _stats(fine)[strip]
        print(f"{strip}: F_m {m1:.4f}/{m2:.4f}, sigma {s1:.4f}/{s2:.4f}")
        # 1 %: the convergence goal for F_m and σ at the default step against h/4
        assert m1 == pytest.approx(m2, rel=0.01)
        assert s1 == pytest.approx(s2, rel=0.01)

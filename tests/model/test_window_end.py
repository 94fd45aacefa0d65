"""The run ends after the evaluation window (panto_doe.model.assembly.window_travel_m).

The state inside the window depends only on the motion before it, so stopping the run once
the last head has passed the window (plus the tail the filter and the FE line's support
uplift read) must leave the window's statistics as they are when the head runs to the end
of the line. benchmarks/bench_window_end.py measures the saving beside the deviation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from panto_doe.model import RunConditions, build_model, load_parameter_set
from panto_doe.model.assembly import FILTER_TAIL_TIME_CONSTANTS
from panto_doe.model.simulate import end_time_s, solve_and_evaluate

STATISTICS = ("mean_N", "std_N", "max_N", "min_N", "loss_share")


def _solve(params, run: RunConditions, to_line_end: bool) -> tuple[dict, dict]:
    """Time series and metrics of one run, to the window's end (default) or the line's."""
    model = build_model(params, run)
    assert model.travel_m <= model.line_travel_m
    if to_line_end:
        model.travel_m = model.line_travel_m
    return solve_and_evaluate(model)


def _assert_same_statistics(window: dict, line: dict, rtol: float) -> None:
    # abs=1e-9 N (or share): for statistics that are exactly 0 (no contact loss: loss share
    # 0), where a relative tolerance has no scale
    for key, values in line.items():
        if isinstance(values, dict):
            for name in STATISTICS:
                assert window[key][name] == pytest.approx(values[name], rel=rtol, abs=1e-9), (
                    key,
                    name,
                )
        else:
            assert window[key] == pytest.approx(values, rel=rtol), key


def test_lumped_run_ends_after_the_window_with_the_same_statistics() -> None:
    params = load_parameter_set("larsson_drugge_table1")
    run = RunConditions(speed_kmh=300.0, n_spans=6, eval_spans=(1, 3), lowpass_hz=0.0)
    ts_window, window = _solve(params, run, to_line_end=False)
    ts_line, line = _solve(params, run, to_line_end=True)
    span = params.catenary.span_length_m
    # unfiltered statistics on the lumped line: nothing is read past the window, so the run ends
    # within one output sample of the last contact point (the rear strip, half the strip
    # spacing behind the head centre) reaching it: 3 of the 6 spans
    half_spacing_m = params.head.strip_spacing_m / 2
    last_m = ts_window["position_m"][-1] - half_spacing_m
    assert last_m == pytest.approx(3 * span, abs=run.speed_m_per_s * 1e-3)
    assert ts_line["position_m"][-1] == pytest.approx(6 * span, abs=run.speed_m_per_s * 1e-3)
    # the same steps up to the window's end: equal to round-off
    _assert_same_statistics(window, line, rtol=1e-12)


def test_trailing_head_and_filter_tail_extend_the_run() -> None:
    params = load_parameter_set("larsson_drugge_table1")
    behind_m, corner_hz = 20.0, 20.0
    run = RunConditions(
        speed_kmh=300.0,
        n_spans=6,
        eval_spans=(1, 3),
        trailing_pantographs_m=(behind_m,),
        lowpass_hz=corner_hz,
    )
    model = build_model(params, run)
    try:
        tail_m = (
            run.speed_m_per_s
            * FILTER_TAIL_TIME_CONSTANTS
            * math.sqrt(2)
            / (2 * math.pi * corner_hz)
        )
        rear_strip_m = max(model.start_position_m - c.x0_m for c in model.contacts)
        assert rear_strip_m > behind_m  # the trailing head's rear strip is the last point
        expected = 3 * params.catenary.span_length_m + rear_strip_m + tail_m
        assert model.travel_m == pytest.approx(expected, rel=1e-12)
        assert end_time_s(model) >= model.travel_m / run.speed_m_per_s
    finally:
        model.reset()
    _, window = _solve(params, run, to_line_end=False)
    _, line = _solve(params, run, to_line_end=True)
    # the zero-phase filter's start-up at the record's end decays to e^-20 of itself over
    # the tail: 1e-7 relative is well above that and far below any statistic's meaning
    _assert_same_statistics(window, line, rtol=1e-7)


def test_window_at_the_line_end_runs_the_whole_line() -> None:
    params = load_parameter_set("larsson_drugge_table1")
    run = RunConditions(speed_kmh=300.0, n_spans=4, eval_spans=(1, 4))
    model = build_model(params, run)
    try:
        assert model.travel_m == pytest.approx(4 * params.catenary.span_length_m)
    finally:
        model.reset()


@pytest.mark.slow
def test_fe_line_support_uplift_and_filtered_statistics_unchanged() -> None:
    params = load_parameter_set("en50318_2002_reference")
    run = RunConditions(speed_kmh=300.0, n_spans=6, eval_spans=(2, 3))
    ts_window, window = _solve(params, run, to_line_end=False)
    _, line = _solve(params, run, to_line_end=True)
    assert np.max(ts_window["position_m"]) < 5 * params.catenary.span_length_m
    assert "uplift_at_support_max_mm" in line
    # the FE kind's tail (one span) and the filter's (20 decay constants): see above
    _assert_same_statistics(window, line, rtol=1e-7)

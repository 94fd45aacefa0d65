"""One rule for run lengths, evaluation windows and time steps: the API (``RunConditions``),
``RunConditions.from_dict``, study files and ``panto-doe simulate`` agree."""

from __future__ import annotations

import contextlib
import importlib
import io
from pathlib import Path
from unittest import mock

import pytest

from panto_doe.cli import EXIT_BAD_INPUT, main
from panto_doe.errors import InputError
from panto_doe.model.run import (
    MAX_SPANS,
    MIN_SPANS,
    TIME_STEP_RANGE_S,
    RunConditions,
    check_spans,
    middle_spans,
)
from panto_doe.study import parse_study

STUDY = """\
name: rules
model: {parameter_set: larsson_drugge_table1}
run:
  speed_kmh: 220
RUN
factors:
  - {name: C, path: head_suspension.viscous_damping_Ns_per_m, low: 1.0, high: 10.0, unit: Ns/m}
design: {type: full_factorial_2level}
responses: [sum_std_N]
"""


def _study(run_lines: str):
    return parse_study(STUDY.replace("RUN", run_lines), "rules.yaml")


@pytest.mark.parametrize("n_spans", [3, 4, 5, 10, 12, 13, 200])
def test_the_default_window_is_the_two_middle_spans_after_the_start_up(n_spans):
    first, last = middle_spans(n_spans)
    assert last - first == 2 and first >= 1 and last <= n_spans
    assert RunConditions(speed_kmh=200, n_spans=n_spans).eval_spans == (first, last)
    assert RunConditions.from_dict({"speed_kmh": 200, "n_spans": n_spans}).eval_spans == (
        first,
        last,
    )
    assert list(_study(f"  n_spans: {n_spans}").study.run.eval_spans) == [first, last]


def test_defaults_agree_between_api_dict_and_study():
    assert RunConditions(speed_kmh=200).eval_spans == (5, 7)  # the paper's 12 spans
    study = _study("").study.run
    assert (study.n_spans, list(study.eval_spans)) == (12, [5, 7])


@pytest.mark.parametrize(
    ("n_spans", "eval_spans", "field"),
    [
        (1, None, "run.n_spans"),
        (2, None, "run.n_spans"),
        (MAX_SPANS + 1, None, "run.n_spans"),
        (3, (0, 2), "run.eval_spans"),  # the start-up span evaluated
        (12, (5, 13), "run.eval_spans"),
        (12, (7, 5), "run.eval_spans"),
    ],
)
def test_bad_spans_are_refused_alike(n_spans, eval_spans, field):
    with pytest.raises(InputError) as api:
        RunConditions(speed_kmh=200, n_spans=n_spans, eval_spans=eval_spans)
    assert api.value.field == field and api.value.allowed
    lines = f"  n_spans: {n_spans}" + (
        f"\n  eval_spans: {list(eval_spans)}" if eval_spans is not None else ""
    )
    with pytest.raises(InputError) as study:
        _study(lines)
    assert study.value.field == field and study.value.line is not None
    assert study.value.file == "rules.yaml"


@pytest.mark.parametrize("step", [0.0, -1e-3, 1e-5, 0.0011, 0.01, 0.5])
def test_time_steps_outside_the_verified_range_are_refused_alike(step):
    with pytest.raises(InputError, match=r"run\.time_step_s") as api:
        RunConditions(speed_kmh=200, time_step_s=step)
    assert "0.001" in str(api.value.allowed)
    with pytest.raises(InputError) as study:
        _study(f"  time_step_s: {step}")
    assert study.value.field == "run.time_step_s" and study.value.line == 5


@pytest.mark.parametrize("step", TIME_STEP_RANGE_S)
def test_the_ends_of_the_range_are_allowed(step):
    assert RunConditions(speed_kmh=200, time_step_s=step).time_step_s == step
    assert _study(f"  time_step_s: {step}").study.run.time_step_s == step


def test_min_spans_with_its_window():
    assert check_spans(MIN_SPANS) == (1, 3)


@pytest.mark.parametrize(
    ("options", "option"),
    [
        (["--spans", "1"], "--spans"),
        (["--spans", "3", "--eval-spans", "0", "2"], "--eval-spans"),
        (["--time-step", "0.5"], "--time-step"),
        (["--time-step", "0.01"], "--time-step"),
    ],
)
def test_simulate_refuses_before_running(tmp_path: Path, options, option):
    err = io.StringIO()
    # refused before any model is built (a build raises here; not timed: wall time flakes)
    module = importlib.import_module("panto_doe.model.simulate")  # the module, not the name
    built = AssertionError("a model was built")
    with (
        contextlib.redirect_stderr(err),
        mock.patch.object(module, "build_model", side_effect=built),
    ):
        code = main(["simulate", "--speed", "220", *options, "--out", str(tmp_path / "o")])
    assert code == EXIT_BAD_INPUT
    assert option in err.getvalue() and "Traceback" not in err.getvalue()
    assert not (tmp_path / "o").exists()

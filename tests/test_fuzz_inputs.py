"""Fuzz every kind of user input in-process: study files, experiment files,
measurement CSVs and command-line arguments.

Each generated input must give exit code 2 (bad input, with a message and no traceback) or
one of the documented verdicts named per test: 0 (a valid study or table), or — where the
model or the discrepancy workflow would run — the stub's verdict, never exit 4. No
simulation runs: ``panto_doe.model.simulate`` is replaced by a stub that raises
``SimulationError`` (exit 1, "the run failed") and the discrepancy workflow by one that only
loads the experiment. ``tests/study/test_fuzz_studies.py`` fuzzes study files as raw text.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import shutil
import tempfile
from pathlib import Path
from unittest import mock

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from panto_doe.cli import EXIT_BAD_INPUT, EXIT_OK, EXIT_RUNS_FAILED, main
from panto_doe.discrepancy import load_experiment
from panto_doe.discrepancy.experiment import _TOP_KEYS
from panto_doe.doe.designs.design import DesignType
from panto_doe.doe.designs.registry import DESIGN_TYPES
from panto_doe.model import load_parameter_set
from panto_doe.model.run import MAX_SPANS, MIN_SPANS, TIME_STEP_RANGE_S
from panto_doe.model.simulate import SimulationError
from panto_doe.study.checks import MAX_RUNS

ROOT = Path(__file__).parents[1]
STUDY = yaml.safe_load((ROOT / "studies" / "larsson_drugge_table3.yaml").read_text())
EXPERIMENT = ROOT / "data" / "experiments" / "free_decay_friction.yaml"
MEASUREMENT = ROOT / "data" / "measurements" / "free_decay_friction.csv"
VALUES = load_parameter_set("larsson_drugge_table1").to_dict()
POSITIVE_PATHS = [p for p, v in VALUES.items() if v > 0]
FUZZ = settings(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

NUMBERS = st.one_of(
    st.integers(min_value=-(10**6), max_value=10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 1, 2, 3, 0.0, 1e-4, 1e-3, 1.1e-3, 0.01, 0.5, -1, 200, 201, 1e300]),
)
JUNK = st.one_of(
    st.none(),
    st.booleans(),
    NUMBERS,
    st.text(max_size=12),
    st.sampled_from(["a\x00b.csv", "a\x00.yaml", "/", ".", "..", "~", "*"]),
    st.lists(NUMBERS, max_size=3),
    st.dictionaries(st.text(max_size=6), NUMBERS, max_size=2),
)


def _cli(argv: list[str], allowed: tuple[int, ...] = (EXIT_BAD_INPUT,)) -> tuple[int, str]:
    """Run ``panto-doe argv`` in-process; its exit code must be in ``allowed``."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    text = err.getvalue()
    assert code in allowed, f"{argv}: exit {code}\n{text}"
    assert "Traceback" not in text, text
    if code == EXIT_BAD_INPUT:
        assert text.strip(), "exit 2 without a message"
    return code, text


def _fresh(tmp_path: Path) -> Path:
    """A new folder for one example (hypothesis runs every example in the same tmp_path)."""
    return Path(tempfile.mkdtemp(dir=tmp_path))


def _no_simulation(*_args: object, **_kwargs: object) -> None:
    raise SimulationError("fuzz: not simulated")


# -- study files: run block, design sizes ---------------------------------------------------


def _run_is_valid(run: dict) -> bool:
    """The model's rule (panto_doe.model.run) restated, as the oracle of the fuzz."""
    n = 12 if run.get("n_spans") is None else run["n_spans"]
    if isinstance(n, bool) or not isinstance(n, int) or not MIN_SPANS <= n <= MAX_SPANS:
        return False
    window = run.get("eval_spans")
    if window is not None and not (
        isinstance(window, list)
        and len(window) == 2
        and all(isinstance(s, int) and not isinstance(s, bool) for s in window)
        and 1 <= window[0] < window[1] <= n
    ):
        return False
    h = run.get("time_step_s")
    if h is None:
        return True
    low, high = TIME_STEP_RANGE_S
    return isinstance(h, int | float) and not isinstance(h, bool) and low <= h <= high


@settings(FUZZ, max_examples=250)
@given(
    n_spans=st.one_of(st.integers(min_value=-3, max_value=250), JUNK),
    eval_spans=st.one_of(st.none(), st.lists(st.integers(-2, 15), max_size=3), JUNK),
    time_step_s=st.one_of(st.none(), st.floats(-1e-3, 2e-3), JUNK),
    drop=st.sets(st.sampled_from(["n_spans", "eval_spans", "time_step_s"])),
)
def test_study_run_blocks(tmp_path: Path, n_spans, eval_spans, time_step_s, drop) -> None:
    tmp_path = _fresh(tmp_path)
    given_run = {"n_spans": n_spans, "eval_spans": eval_spans, "time_step_s": time_step_s}
    run = {"speed_kmh": 220, **{k: v for k, v in given_run.items() if k not in drop}}
    path = tmp_path / "run.yaml"
    path.write_text(yaml.safe_dump({**STUDY, "run": run}, allow_unicode=True))
    code, err = _cli(["validate", str(path)], (EXIT_OK, EXIT_BAD_INPUT))
    if not _run_is_valid(run):
        assert code == EXIT_BAD_INPUT and "run.yaml:" in err
    else:
        assert code == EXIT_OK, err


def _points(kind: str, k: int, options: dict) -> float:
    """Design points (upper bound) of the fuzzed designs, as the oracle of the size check."""
    centre = options.get("center_points", 0)
    return {
        "full_factorial_2level": 2**k + centre,
        "ccd": 2**k + 2 * k + centre,
        "plackett_burman": 4 * (k // 4 + 1) + centre,
        "lhs": options.get("samples", 0),
    }.get(kind, 0)


def _size_study(path: Path, k: int, kind: str, options: dict, speeds: list[float]) -> Path:
    """Write a study of the first ``k`` positive factors (±10 %) and this design to ``path``."""
    factors = [
        {"name": f"X{i}", "path": p, "unit": "u", "low": VALUES[p] * 0.9, "high": VALUES[p] * 1.1}
        for i, p in enumerate(POSITIVE_PATHS[:k])
    ]
    study = {
        "name": "fuzz_size",
        "model": {"parameter_set": "larsson_drugge_table1"},
        "run": {"speed_kmh": speeds[0]} if len(speeds) == 1 else {"speeds_kmh": speeds},
        "factors": factors,
        "design": {"type": kind, "options": options},
        "responses": ["sum_std_N"],
    }
    path.write_text(yaml.safe_dump(study))
    return path


@settings(FUZZ, max_examples=150)
@given(
    k=st.integers(min_value=1, max_value=len(POSITIVE_PATHS)),
    kind=st.sampled_from(
        ["full_factorial_2level", "fractional_factorial", "plackett_burman", "ccd", "lhs"]
    ),
    options=st.fixed_dictionaries(
        {},
        optional={
            "center_points": st.integers(-1, 120),
            "resolution": st.integers(2, 7),
            "samples": st.integers(-1, 200_000),
            "replicates": st.integers(0, 25),
        },
    ),
    speeds=st.lists(st.floats(1, 600), min_size=1, max_size=4),
)
def test_study_design_sizes(tmp_path: Path, k, kind, options, speeds) -> None:
    path = _size_study(_fresh(tmp_path) / "size.yaml", k, kind, options, speeds)
    # counted, not built: an enumeration of a huge design takes seconds to hours of CPU, so a
    # study over the run limit must be refused before any builder runs — recorded here by
    # wrapping every builder (not timed: a CPU-time bound flaked under CI's load, 1.04 s)
    built: list[int] = []

    def recording(design_type: DesignType) -> DesignType:
        def build(factors, opts, seed):
            design = design_type.build(factors, opts, seed)
            built.append(len(design.coded))
            return design

        return dataclasses.replace(design_type, build=build)

    with pytest.MonkeyPatch.context() as patch:
        for name, design_type in DESIGN_TYPES.items():
            if design_type.build is not None:
                patch.setitem(DESIGN_TYPES, name, recording(design_type))
        code, _ = _cli(["validate", str(path)], (EXIT_OK, EXIT_BAD_INPUT))
    assert bool(built) == (code == EXIT_OK)  # a valid study's design is built: the wrapper is live
    assert all(points <= MAX_RUNS for points in built)
    if _points(kind, k, options) > MAX_RUNS:
        assert code == EXIT_BAD_INPUT and not built
    if len(speeds) > 1:
        assert code == EXIT_BAD_INPUT


# -- experiment files -------------------------------------------------------------------------


def _experiment_doc() -> dict:
    doc = yaml.safe_load(EXPERIMENT.read_text())
    doc["data"] = str(MEASUREMENT)
    return doc


EXPERIMENT_DOC = _experiment_doc()
EXPERIMENT_FIELDS = [
    (block, key) for block, value in EXPERIMENT_DOC.items() if isinstance(value, dict)
    for key in value
] + [(key, None) for key in EXPERIMENT_DOC]  # fmt: skip


def _fake_workflow(experiment: Path, _out: Path, intervals: bool = True) -> dict:
    """The workflow up to its first heavy step: loading and checking the experiment."""
    load_experiment(experiment)
    gaps = ("gap_before", "gap_after", "gap_before_raw", "gap_after_raw")
    return {"verdict": "not run (fuzz)", **dict.fromkeys(gaps, 0.0)}


@settings(FUZZ, max_examples=250)
@given(
    field=st.sampled_from(EXPERIMENT_FIELDS),
    value=JUNK,
    extra=st.one_of(st.none(), st.text(min_size=1, max_size=8), st.sampled_from(sorted(_TOP_KEYS))),
)
def test_experiment_files(tmp_path: Path, field, value, extra) -> None:
    tmp_path = _fresh(tmp_path)
    doc = yaml.safe_load(yaml.safe_dump(EXPERIMENT_DOC))
    block, key = field
    if key is None:
        doc[block] = value
    else:
        doc[block][key] = value
    if extra is not None:
        doc[extra] = value
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(doc, allow_unicode=True))
    with mock.patch("panto_doe.discrepancy.run_discrepancy", _fake_workflow):
        code, err = _cli(
            ["discrepancy", str(path), "--out", str(tmp_path / "o")], (EXIT_OK, EXIT_BAD_INPUT)
        )
    if code == EXIT_BAD_INPUT:
        assert "exp.yaml" in err


@settings(FUZZ, max_examples=50)
@given(fraction=st.one_of(st.floats(allow_nan=True, allow_infinity=True), JUNK))
def test_sensor_accuracy(tmp_path: Path, fraction) -> None:
    tmp_path = _fresh(tmp_path)
    doc = yaml.safe_load(yaml.safe_dump(EXPERIMENT_DOC))
    doc["sensor"]["bias_fraction"] = fraction
    path = tmp_path / "exp.yaml"
    path.write_text(yaml.safe_dump(doc, allow_unicode=True))
    valid = (
        isinstance(fraction, int | float)
        and not isinstance(fraction, bool)
        and math.isfinite(fraction)
        and 1e-6 <= fraction <= 0.2
    )
    with mock.patch("panto_doe.discrepancy.run_discrepancy", _fake_workflow):
        code, err = _cli(
            ["discrepancy", str(path), "--out", str(tmp_path / "o")], (EXIT_OK, EXIT_BAD_INPUT)
        )
    assert code == (EXIT_OK if valid else EXIT_BAD_INPUT), err
    if not valid:
        assert "exp.yaml:" in err and "sensor.bias_fraction" in err


# -- measurement CSVs -------------------------------------------------------------------------

CSV_LINES = MEASUREMENT.read_text().splitlines()
BAD_CELLS = st.one_of(
    st.sampled_from(["nan", "NaN", "inf", "-inf", "", " ", "abc", "1e400", "0x10", "1,5", "--"]),
    st.text(alphabet=st.characters(blacklist_characters=",\n\r\"'"), min_size=1, max_size=6),
)


def _is_finite_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


@settings(FUZZ, max_examples=200)
@given(
    row=st.integers(min_value=1, max_value=len(CSV_LINES) - 1),
    column=st.integers(0, 1),
    cell=BAD_CELLS,
    swap_time=st.booleans(),
)
def test_measurement_csvs(tmp_path: Path, row, column, cell, swap_time) -> None:
    tmp_path = _fresh(tmp_path)
    lines = list(CSV_LINES)
    fields = lines[row].split(",")
    if swap_time and row + 1 < len(lines):
        lines[row], lines[row + 1] = lines[row + 1], lines[row]
        bad = True
    else:
        fields[column] = cell
        lines[row] = ",".join(fields)
        bad = not _is_finite_number(cell) or column == 0
    shutil.copy(EXPERIMENT, tmp_path / "exp.yaml")
    csv = tmp_path / "m.csv"
    csv.write_text("\n".join(lines) + "\n")
    doc = {**EXPERIMENT_DOC, "data": str(csv)}
    (tmp_path / "exp.yaml").write_text(yaml.safe_dump(doc))
    with mock.patch("panto_doe.discrepancy.run_discrepancy", _fake_workflow):
        code, err = _cli(
            ["discrepancy", str(tmp_path / "exp.yaml"), "--out", str(tmp_path / "o")],
            (EXIT_OK, EXIT_BAD_INPUT),
        )
    if bad and not (column == 0 and _is_finite_number(cell)):
        assert code == EXIT_BAD_INPUT
    if code == EXIT_BAD_INPUT and not swap_time and not _is_finite_number(cell):
        assert f"m.csv:{row + 1}" in err  # the file's line: header is line 1, row r is r + 1


# -- command-line arguments -------------------------------------------------------------------

OPTION_VALUES = st.one_of(
    st.sampled_from(["0", "1", "2", "3", "-1", "0.5", "0.01", "1e-3", "nan", "inf", "", "x"]),
    st.text(max_size=8),
)
SIMULATE_OPTIONS = st.lists(
    st.one_of(
        st.tuples(st.just("--speed"), OPTION_VALUES),
        st.tuples(st.just("--spans"), OPTION_VALUES),
        st.tuples(st.just("--time-step"), OPTION_VALUES),
        st.tuples(st.just("--eval-spans"), OPTION_VALUES, OPTION_VALUES),
        st.tuples(st.just("--set"), st.sampled_from(["head.mass_kg=", "x=1", "frame=", "="])),
        st.tuples(st.just("--param-set"), st.sampled_from(["nope", "/", ".", "a.yaml", ""])),
    ),
    max_size=4,
)


@settings(FUZZ, max_examples=200)
@given(options=SIMULATE_OPTIONS, speed=OPTION_VALUES, out_is_file=st.booleans())
def test_simulate_arguments(tmp_path: Path, options, speed, out_is_file) -> None:
    tmp_path = _fresh(tmp_path)
    argv = ["simulate", "--speed", speed, *[part for option in options for part in option]]
    out = tmp_path / "out"
    if out_is_file:
        out.write_text("x")
    with mock.patch("panto_doe.model.simulate", _no_simulation):
        code, _ = _cli([*argv, "--out", str(out)], (EXIT_BAD_INPUT, EXIT_RUNS_FAILED))
    if out_is_file:
        assert code == EXIT_BAD_INPUT


TABLE = "T,U,y\n-1,-1,2\n1,-1,3\n-1,1,4\n1,1,5\n1,1,x\n"


@settings(FUZZ, max_examples=80)
@given(
    command=st.sampled_from(["analyze", "validate", "design", "report", "run"]),
    target=st.sampled_from(["table", "folder", "missing", "study_name", "empty"]),
    factors=st.lists(st.sampled_from(["T", "U", "y", "V", "", " "]), max_size=3),
    response=st.sampled_from(["y", "T", "z", ""]),
)
def test_other_arguments(tmp_path: Path, command, target, factors, response) -> None:
    tmp_path = _fresh(tmp_path)
    (tmp_path / "t.csv").write_text(TABLE)
    (tmp_path / "empty").write_text("")
    path = {
        "table": str(tmp_path / "t.csv"),
        "folder": str(tmp_path),
        "missing": str(tmp_path / "missing.yaml"),
        "study_name": "no_such_study",
        "empty": str(tmp_path / "empty"),
    }[target]
    argv = [command, path]
    if command == "analyze":
        argv += ["--factors", ",".join(factors), "--response", response]
    if command in ("analyze", "design", "run"):
        argv += ["--out", str(tmp_path / "o")]
    table_analysis = command == "analyze" and target == "table"
    _cli(argv, (EXIT_OK, EXIT_BAD_INPUT) if table_analysis else (EXIT_BAD_INPUT,))


# -- what the fuzz found (kept as fixed cases) ------------------------------------------------

FOUND_IN_EXPERIMENTS = [
    ("kind", []),  # TypeError: unhashable list (exit 4)
    ("parameter_set", None),  # TypeError in the parameter-set loader (exit 4)
    ("parameter_set", ""),  # error without the experiment file
    ("parameter_set", "x\x00.yaml"),  # ValueError: embedded null byte (exit 4)
    ("data", "a\x00b.csv"),  # ValueError: embedded null byte (exit 4)
    ("units", {"displacement_m": ["mm"]}),  # TypeError: unhashable list (exit 4)
    ("columns", {"time_s": ["t"]}),
]


def test_found_experiment_inputs(tmp_path: Path) -> None:
    for key, value in FOUND_IN_EXPERIMENTS:
        path = tmp_path / "exp.yaml"
        path.write_text(yaml.safe_dump({**EXPERIMENT_DOC, key: value}))
        with mock.patch("panto_doe.discrepancy.run_discrepancy", _fake_workflow):
            _, err = _cli(["discrepancy", str(path), "--out", str(tmp_path / "o")])
        assert f"{path}:" in err and f"'{key}" in err, (key, err)


def test_found_csv_rows_of_the_wrong_width(tmp_path: Path) -> None:
    # a row with an extra field made pandas take the first column as the index and shift
    # every value one column; a short row was padded with an empty cell
    for row, line in ((1, "0,0.038,9"), (40, "0.5"), (60, "")):
        lines = list(CSV_LINES)
        lines[row] = line
        csv = tmp_path / "m.csv"
        csv.write_text("\n".join(lines) + "\n")
        path = tmp_path / "exp.yaml"
        path.write_text(yaml.safe_dump({**EXPERIMENT_DOC, "data": str(csv)}))
        with mock.patch("panto_doe.discrepancy.run_discrepancy", _fake_workflow):
            _, err = _cli(["discrepancy", str(path), "--out", str(tmp_path / "o")])
        assert f"m.csv:{row + 1}" in err and "field(s)" in err, err


def test_found_study_parameter_set_with_a_null_byte(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({**STUDY, "model": {"parameter_set": "a\x00.yaml"}}))
    _, err = _cli(["validate", str(path)])
    assert "model.parameter_set" in err
